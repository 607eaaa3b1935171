/* The Lee et al. pitch-plunge airfoil (Dimitriadis 2008 appendix; models/lee_airfoil.lua) for the C
 * tests: the 8-state section with Wagner aerodynamics, and the relative cubic pitch spring of
 * Dimitriadis 2008 Sec. V (beta_alpha = k3). */
#ifndef WG_LEE_H
#define WG_LEE_H

#include "wagner/nl.h"
#include "wagner/section.h"

static inline wg_model *wg_test_lee_model(wg_err *err) {
  wg_section_params p;
  wg_section_defaults(&p);
  p.mu = 100, p.a = -0.5, p.x_alpha = 0.25, p.r_alpha = 0.5, p.omega_ratio = 0.2;
  p.aero = WG_SECTION_WAGNER;
  return wg_section_new(&p, err);
}

/* k3 (alpha^3) relative to the linear pitch stiffness, on a 2-DOF section (h, alpha). */
static inline wg_nl *wg_test_cubic_alpha(double k3, wg_err *err) {
  wg_nl *e = wg_nl_new(WG_NL_POLY, 2, err);
  if (e != NULL) e->a[1] = 1.0, e->order = 3, e->k[3] = k3, e->relative = 1;
  return e;
}

#endif
