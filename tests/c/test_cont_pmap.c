/* Fixed points of a Poincare map continued in a parameter (engine/cont/pmap.c) against closed
 * form: the Hopf normal form x' = mu x - w y - x r^2, y' = w x + mu y - y r^2 (r^2 = x^2 + y^2)
 * has, for mu > 0, the cycle r = sqrt(mu) with angular speed w. On the section y = 0 crossed
 * upwards (at x > 0 for w > 0) the return map's fixed point is x = sqrt(mu), the return time
 * 2 pi / w (pi for w = 2), and its multiplier that of r' = mu r - r^3 linearised at sqrt(mu),
 * r' = -2 mu (r - sqrt(mu)), over one return: exp(-2 mu 2 pi / w) = exp(-2 pi mu) for w = 2.
 * Continued in mu from 0.1 to the bound pmax = 0.5 (the last point located on it), and the
 * other way to pmin = 0.05. Bad arguments: statuses. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>

#include "wagner/cont.h"
#include "wg_test.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static wg_status f_nf(wg_system *s, double t, const double *x, double *dx, wg_err *e) {
  (void)t, (void)e;
  double mu = s->p[0], w = s->p[1], r2 = x[0] * x[0] + x[1] * x[1];
  dx[0] = mu * x[0] - w * x[1] - x[0] * r2;
  dx[1] = w * x[0] + mu * x[1] - x[1] * r2;
  return WG_OK;
}

static void check_branch(const wg_branch *b, double pend) {
  WG_CHECK(b->n >= 3);
  double ex = 0, eT = 0, emu = 0;
  for (long k = 0; k < b->n; k++) {
    double mu = b->p[k];
    ex = fmax(ex, fabs(b->x[k * 2] - sqrt(mu)) + fabs(b->x[k * 2 + 1]));
    eT = fmax(eT, fabs(b->T[k] - M_PI));
    /* mu[0] is the trivial 1, mu[1] the map's own multiplier */
    emu = fmax(emu, cabs(b->mu[k * 2 + 1] - exp(-2 * M_PI * mu)) + fabs(cabs(b->mu[k * 2]) - 1));
    WG_CHECK_INT(b->stable[k], 1);
  }
  fprintf(stderr, "  %ld points to mu = %.6f: max errors x %.2e, T %.2e, multiplier %.2e\n", b->n,
          b->p[b->n - 1], ex, eT, emu);
  WG_CHECK(ex < 1e-8);
  WG_CHECK(eT < 1e-8);
  WG_CHECK(emu < 1e-6);
  WG_CHECK_NEAR(b->p[b->n - 1], pend, 1e-14);
  WG_CHECK_INT(b->label[b->n - 1], WG_LB_EP);
  WG_CHECK_INT(b->label[0], WG_LB_EP);
}

int main(void) {
  wg_err err;
  wg_system *s = wg_system_new(2, "hopf normal form", &err);
  s->f = f_nf;
  wg_system_add_param(s, "mu", 0.1);
  wg_system_add_param(s, "w", 2.0);
  wg_cont_opts o;
  wg_cont_opts_default(&o);
  o.pmin = 0.05, o.pmax = 0.5, o.ds = 0.05, o.dsmax = 0.1;
  double x0[2] = {0.3, 0.0};
  wg_branch *b = NULL;
  WG_CHECK_STATUS(wg_cont_pmap(s, x0, 1, 0.0, 1, 20.0, &o, &b, &err), WG_OK);
  if (b) {
    WG_CHECK_INT(b->status, WG_OK);
    check_branch(b, 0.5);
    wg_branch_free(b);
  }
  WG_CHECK_NEAR(s->p[0], 0.5, 1e-14); /* left at the last point */
  /* the other way, from mu = 0.3 */
  wg_system_set_param(s, 0, 0.3, &err);
  o.dir = -1;
  WG_CHECK_STATUS(wg_cont_pmap(s, x0, 1, 0.0, 1, 20.0, &o, &b, &err), WG_OK);
  if (b) {
    check_branch(b, 0.05);
    wg_branch_free(b);
  }
  /* max_steps = 0: the corrected start alone */
  o.max_steps = 0;
  WG_CHECK_STATUS(wg_cont_pmap(s, x0, 1, 0.0, 1, 20.0, &o, &b, &err), WG_OK);
  if (b) {
    WG_CHECK_INT(b->n, 1);
    WG_CHECK_NEAR(b->x[0], sqrt(s->p[0]), 1e-8);
    wg_branch_free(b);
  }
  /* bad arguments */
  wg_cont_opts_default(&o);
  WG_CHECK_STATUS(wg_cont_pmap(s, x0, 2, 0.0, 1, 20.0, &o, &b, &err), WG_EARG);
  WG_CHECK(b == NULL);
  WG_CHECK_STATUS(wg_cont_pmap(s, x0, 1, 0.0, 0, 20.0, &o, &b, &err), WG_EARG);
  o.ds = 10;
  WG_CHECK_STATUS(wg_cont_pmap(s, x0, 1, 0.0, 1, 20.0, &o, &b, &err), WG_EARG);
  WG_CHECK_MSG(&err, "ds = 10");
  /* no return within tmax: the start fails, an error and no branch */
  wg_cont_opts_default(&o);
  WG_CHECK_STATUS(wg_cont_pmap(s, x0, 1, 0.0, 1, 1.0, &o, &b, &err), WG_ENOCONV);
  WG_CHECK_MSG(&err, "no return to the section");
  WG_CHECK(b == NULL);
  wg_system_free(s);
  return wg_test_report("test_cont_pmap");
}
