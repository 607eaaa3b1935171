/* The Texas A&M Nonlinear Aeroelastic Test Apparatus (NATA): a rigid pitch-plunge wing on a
 * carriage, with quasi-steady aerodynamics on the effective angle of attack, linearised
 * (Abdelkefi & Ghommem 2013, Eqs. 1-9, after Strganac, Ko & Thompson 2000). See
 * docs/methods/bact_nata.md for the equations as implemented and models/nata.lua for the
 * numbers, their sources and the nonlinear coefficients kept for a later issue.
 *
 * Coordinates eta = (h, alpha): plunge h (m, positive down), pitch alpha (rad, nose up)
 * about the elastic axis, which lies a b aft of mid-chord.
 *
 *   m_T h'' + m_W x_a b alpha'' + c_h h' + k_h h = -L
 *   m_W x_a b h'' + I_a alpha'' + c_a alpha' + k_a alpha = M
 *   L = rho U^2 b s c_l_alpha alpha_eff,  M = rho U^2 b^2 s c_m_alpha alpha_eff
 *   alpha_eff = alpha + h'/U + (1/2 - a) b alpha'/U
 *
 * s is the span factor: 1 (the default) as in Abdelkefi & Ghommem's Eqs. 2-3, which give the
 * loads of the whole apparatus with no span; Strganac et al. write the span s = 0.6 m.
 *
 * As a wg_model: bref = b, q = rho U^2 / 2, and with A0, A1 the coefficients of eta and eta'/U
 * in (-L, M) / (rho U^2 s):  Q(ik) = 2 s (A0 + (ik/b) A1);
 *   x' = A(U, rho) x: M eta'' + (B - rho U s A1) eta' + (K - rho U^2 s A0) eta = 0.
 */
#ifndef WAGNER_NATA_H
#define WAGNER_NATA_H

#include "wagner/model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wg_nata_params {
  double b;          /* semi-chord (m) */
  double a;          /* elastic axis aft of mid-chord, in semi-chords */
  double m_W;        /* wing mass (kg) */
  double m_T;        /* total plunging mass, wing and carriage (kg) */
  double x_alpha;    /* centre of mass aft of the elastic axis, in semi-chords */
  double I_alpha;    /* pitch inertia about the elastic axis (kg m^2) */
  double I_cg;       /* pitch inertia about the centre of mass (kg m^2): what the apparatus's
                        identification gives; I_alpha = I_cg + m_W (x_alpha b)^2 */
  double c_h;        /* plunge damping (kg/s) */
  double c_alpha;    /* pitch damping (kg m^2/s) */
  double k_h;        /* linear plunge stiffness k_h0 (N/m) */
  double k_alpha;    /* linear pitch stiffness k_alpha0 (N m/rad) */
  double c_l_alpha;  /* lift-curve slope (per rad) */
  double c_m_alpha;  /* moment slope about the elastic axis (per rad) */
  double span;       /* span factor s of the aerodynamic loads (m; 1 = none) */
} wg_nata_params;

/* Abdelkefi & Ghommem 2013's Table 1 with I_alpha, c_l_alpha, c_m_alpha = (1/2 + a) c_l_alpha from Strganac
 * et al. (models/nata.lua gives the sources), span 1. */
void wg_nata_defaults(wg_nata_params *p);

/* The derived fields from the ones they derive from, where derive_* is set:
 * I_alpha = I_cg + m_W (x_alpha b)^2 and c_m_alpha = (1/2 + a) c_l_alpha (the moment of the
 * lift at the quarter chord about the elastic axis). */
void wg_nata_derive(wg_nata_params *p, int derive_I_alpha, int derive_c_m_alpha);

/* Builds the model; NULL on failure with err naming the parameter and its value (every
 * parameter finite; b, m_W, m_T, I_alpha, k_h, k_alpha, span > 0; c_h, c_alpha >= 0;
 * m_T I_alpha - (m_W x_alpha b)^2 > 0). */
wg_model *wg_nata_new(const wg_nata_params *p, wg_err *err);

/* The parameters a NATA model was built from (NULL if m is not a NATA model). */
const wg_nata_params *wg_nata_params_of(const wg_model *m);

#ifdef __cplusplus
}
#endif
#endif
