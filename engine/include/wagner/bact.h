/* The BACT (Benchmark Active Controls Technology) wind-tunnel model of NASA Langley as a
 * plunge-pitch section with quasi-steady stability-derivative aerodynamics and a prescribed
 * trailing-edge control deflection (Looye 1998, after Waszak 1996). See
 * docs/methods/bact_nata.md for the equations as implemented and models/bact.lua for the
 * numbers and their sources.
 *
 * Coordinates eta = (h, theta): plunge h (m, positive down) and pitch theta (rad, nose up)
 * about the pitch axis. Equations of motion (SI units):
 *
 *   Ms eta'' + Ds eta' + Ks eta = (-L, M) ,  Ms = [m s_ht; s_ht I_theta], Ks = diag(K_h, K_theta)
 *   Ds = Ms diag(2 zeta_h omega_h, 2 zeta_theta omega_theta),  omega_h^2 = K_h/m,
 *                                                            omega_theta^2 = K_theta/I_theta
 *   L = q S [CL_a alpha + CL_d delta + c/(2V) (CL_ad alpha' + CL_q theta')]       (lift, up)
 *   M = q S c [CM_a alpha + CM_d delta + c/(2V) (CM_ad alpha' + CM_q theta')]     (about the pitch axis)
 *   alpha = theta + h'/V + l theta'/V
 *
 * As a wg_model (model.h): bref = c/2, and with A0, A1, A2 the coefficients of eta, eta'/V,
 * eta''/V^2 in (-L, M)/q at delta = 0,
 *
 *   Q(ik) = A0 + (ik/bref) A1 + (ik/bref)^2 A2        (a polynomial in ik: no lag states)
 *   x' = A(V, rho) x,  x = (eta, eta'):
 *     (Ms - rho/2 A2) eta'' + (Ds - rho V/2 A1) eta' + (Ks - rho V^2/2 A0) eta = 0
 *
 * The model carries a wg_control (wagner/control.h, m->ctl): input "delta" (rad), outputs "lift" (N)
 * and "moment" (N m about the pitch axis). The derivatives are those of one Mach number; the
 * Mach argument of Q and A is ignored.
 */
#ifndef WAGNER_BACT_H
#define WAGNER_BACT_H

#include "wagner/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* US customary units in SI (exact by definition). */
#define WG_FT 0.3048                          /* m */
#define WG_LBF 4.4482216152605                /* N */
#define WG_SLUG (WG_LBF / WG_FT)              /* kg (lbf s^2 / ft) */
#define WG_PSF (WG_LBF / (WG_FT * WG_FT))     /* Pa */

typedef struct wg_bact_params {
  double m;           /* plunging mass (kg) */
  double I_theta;     /* pitch inertia about the pitch axis (kg m^2) */
  double s_htheta;    /* static imbalance (kg m), positive with the centre of mass aft */
  double K_h;         /* plunge stiffness (N/m) */
  double K_theta;     /* pitch stiffness (N m/rad) */
  double zeta_h;      /* in-vacuo damping ratios */
  double zeta_theta;
  double S;           /* reference area (m^2) */
  double c;           /* reference chord (m) */
  double l;           /* distance aft of the pitch axis of the point whose downwash defines
                         alpha (m): alpha = theta + h'/V + l theta'/V */
  double CL_alpha, CM_alpha;         /* per rad; moments about the pitch axis */
  double CL_alphadot, CM_alphadot;   /* per unit alpha' c/(2V) */
  double CL_q, CM_q;                 /* per unit theta' c/(2V) */
  double CL_delta, CM_delta;         /* per rad of trailing-edge deflection (down positive) */
} wg_bact_params;

/* The defaults: Looye's (1998) numbers (K_theta, S, c, CM_alpha) and the Waszak (1996) values
 * recorded with their provenance in models/bact.lua, converted to SI. */
void wg_bact_defaults(wg_bact_params *p);

/* Builds the model; NULL on failure with err naming the offending parameter and its value
 * (every parameter finite; m, I_theta, K_h, K_theta, S, c > 0; zeta >= 0;
 * m I_theta - s_htheta^2 > 0). */
wg_model *wg_bact_new(const wg_bact_params *p, wg_err *err);

/* The parameters a BACT model was built from (NULL if m is not a BACT model). */
const wg_bact_params *wg_bact_params_of(const wg_model *m);

#ifdef __cplusplus
}
#endif
#endif
