/* Typical-section models: a rigid airfoil on springs in incompressible flow, with plunge h
 * (positive down), pitch alpha (nose up) about the elastic axis and, optionally, a
 * trailing-edge flap rotation beta (trailing edge down) about a hinge.
 *
 * Parameters are nondimensional (Theodorsen's / Lee et al.'s / Hodges & Pierce's convention),
 * positions in semi-chords b from mid-chord, masses relative to the section mass m:
 *   mu = m / (pi rho b^2), a (elastic axis), x_alpha (centre of mass aft of the elastic axis),
 *   r_alpha (radius of gyration about the elastic axis), omega_ratio = omega_h / omega_alpha,
 *   zeta_h, zeta_alpha (viscous damping ratios); flap: c (hinge), x_beta (flap centre of mass
 *   aft of the hinge), r_beta (flap radius of gyration about the hinge), omega_beta_ratio =
 *   omega_beta / omega_alpha, zeta_beta;
 * and three dimensional scales: the semi-chord b (m), omega_alpha (rad/s) and the density rho
 * (kg/m^3) the mass ratio refers to (defaults 1, 1, 1: speeds in m/s are then U* = V/(b
 * omega_alpha), frequencies in rad/s are omega/omega_alpha).
 *
 * The model (wagner/model.h) has eta = (h [m], alpha [rad] [, beta [rad]]), per unit span:
 *   M = m [1, b x_a, b x_b; b x_a, b^2 r_a^2, b^2 (r_b^2 + (c - a) x_b); b x_b, ., b^2 r_b^2],
 *   K = m diag(omega_h^2, b^2 r_a^2 omega_a^2, b^2 r_b^2 omega_b^2),
 *   B = m diag(2 zeta_h omega_h, 2 b^2 r_a^2 zeta_a omega_a, 2 b^2 r_b^2 zeta_b omega_b),
 * bref = b, and Q(ik) from Theodorsen's theory (with C(k) = 1 for "quasi-steady", the exact
 * C(k) for "theodorsen", the lag approximation of C(k) for "wagner", so that the frequency- and
 * time-domain forms of one model agree). The time-domain state is
 *   x = (eta, eta', w),  w = the 2n Wagner lag states (aero = "wagner", none for quasi-steady),
 *   w = (w1, w2) of pitch, (w3, w4) of plunge as in Lee et al., then (w5, w6) of the flap,
 *   w_j,l(t) = int_0^s exp(-b_l (s - s')) etahat_j(s') ds',  s = V t / b, etahat = (h/b, alpha, beta),
 * so that in the nondimensional time s the 2-DOF Wagner model is the 8-state system of
 * Lee, Jiang & Wong (1999) (Dimitriadis 2008 appendix). aero = "theodorsen" has no time-domain form.
 * The aerodynamics is incompressible: Mach must be 0.
 */
#ifndef WAGNER_SECTION_H
#define WAGNER_SECTION_H

#include "wagner/aero.h"
#include "wagner/model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wg_section_dofs {
  WG_SECTION_PITCH_PLUNGE = 2,     /* (h, alpha) */
  WG_SECTION_PITCH_PLUNGE_FLAP = 3 /* (h, alpha, beta) */
} wg_section_dofs;

typedef enum wg_section_aero {
  WG_SECTION_QUASI_STEADY = 0, /* Theodorsen with C(k) = 1 */
  WG_SECTION_THEODORSEN = 1,   /* exact C(k); frequency domain only */
  WG_SECTION_WAGNER = 2        /* indicial Wagner function, two-lag approximation */
} wg_section_aero;

typedef struct wg_section_params {
  wg_section_dofs dofs;
  wg_section_aero aero;
  double mu, a, x_alpha, r_alpha, omega_ratio, zeta_h, zeta_alpha;
  double c, x_beta, r_beta, omega_beta_ratio, zeta_beta; /* flap (dofs = 3 only) */
  double b, omega_alpha, rho;                            /* dimensional scales */
  double g;                  /* uniform hysteretic structural damping (k-method only) */
  wg_wagner_coeffs wagner;   /* aero = WAGNER only */
} wg_section_params;

/* The defaults: pitch-plunge, Wagner aerodynamics with Jones' coefficients, a = x_alpha = 0,
 * zetas = 0, g = 0, x_beta = 0, b = omega_alpha = rho = 1; the parameters without a default
 * (mu, r_alpha, omega_ratio; for the flap c, r_beta, omega_beta_ratio) are NaN, which
 * wg_section_check reports as missing. */
void wg_section_defaults(wg_section_params *p);

/* Checks every parameter (no allocation): WG_EARG with a message naming the field and the
 * numbers ("field 'mu' must be > 0, got -3"), or WG_ENOTPD when the structural mass matrix is
 * not positive definite. */
wg_status wg_section_check(const wg_section_params *p, wg_err *err);

/* Builds the model (checks first). NULL on failure (err says why). */
wg_model *wg_section_new(const wg_section_params *p, wg_err *err);

/* The nondimensional ("hatted") aerodynamic matrix at reduced frequency k with the given
 * circulation function value Ck, for the coordinates etahat = (h/b, alpha [, beta]) and the
 * forces Fhat = (b F_h, F_alpha [, F_beta]) = rho V^2 b^2 Qhat etahat:
 *   Qhat = -k^2 A2 + ik A1 + A0 + 2 pi Ck r (e + ik f)^T;   Q(ik) = 2 b^2 S Qhat S,
 * S = diag(1/b, 1, 1). Qhat is n x n complex (preallocated). Only the geometry is checked
 * (dofs, a finite, and for the flap -1 <= c <= 1, so the limiting hinges are allowed), and
 * k >= 0. Exposed for tests and for other models built on the same theory. */
wg_status wg_section_qhat(const wg_section_params *p, double k, double complex Ck, wg_mat *Qhat,
                          wg_err *err);

#ifdef __cplusplus
}
#endif
#endif
