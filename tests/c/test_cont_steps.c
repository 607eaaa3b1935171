/* The resumable continuation (wg_cont_lco_begin / wg_cont_run_step, the C side of
 * wagner.cont.steps) on the Hopf normal form x' = mu x - w y - x r^2, y' = w x + mu y - y r^2:
 * the stepped branch equals the one-call branch bit for bit (every p, T, x and label), from a
 * Hopf point and from an orbit with UZ points; the cycles have the closed-form radius sqrt(mu)
 * and period pi (w = 2); a run freed part-way leaves its branch (disowned) intact, and an
 * owned branch is freed with the run (checked under ASan). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
static wg_status j_nf(wg_system *s, double t, const double *x, double *J, wg_err *e) {
  (void)t, (void)e;
  double mu = s->p[0], w = s->p[1], a = x[0], b = x[1], r2 = a * a + b * b;
  J[0] = mu - r2 - 2 * a * a, J[1] = w - 2 * a * b;
  J[2] = -w - 2 * a * b, J[3] = mu - r2 - 2 * b * b;
  return WG_OK;
}
static wg_status p_nf(wg_system *s, double t, const double *x, int ip, double *o, wg_err *e) {
  (void)s, (void)t, (void)e;
  o[0] = ip == 0 ? x[0] : -x[1];
  o[1] = ip == 0 ? x[1] : x[0];
  return WG_OK;
}

static wg_system *make(void) {
  wg_err e;
  wg_system *s = wg_system_new(2, "hopf normal form", &e);
  if (!s) {
    fprintf(stderr, "wg_system_new: %s\n", e.msg);
    exit(1);
  }
  s->f = f_nf, s->jac = j_nf, s->dfdp = p_nf;
  wg_system_add_param(s, "mu", 0.0);
  wg_system_add_param(s, "w", 2.0);
  return s;
}

/* rows [0, n) of a and b the same bit for bit */
static void check_same_rows(const wg_branch *a, const wg_branch *b, long n) {
  WG_CHECK(a->n >= n && b->n >= n);
  if (a->n < n || b->n < n) return;
  for (long k = 0; k < n; k++) {
    WG_CHECK(a->p[k] == b->p[k] && a->T[k] == b->T[k]);
    WG_CHECK(memcmp(a->x + 2 * k, b->x + 2 * k, 2 * sizeof(double)) == 0);
    WG_CHECK_INT(a->label[k], b->label[k]);
    WG_CHECK_INT(a->iters[k], b->iters[k]);
  }
}

static void check_closed_form(const wg_branch *b, long from) {
  for (long k = from; k < b->n; k++) {
    double r = hypot(b->x[2 * k], b->x[2 * k + 1]);
    WG_CHECK_NEAR(r, sqrt(b->p[k]), 1e-6);
    WG_CHECK_NEAR(b->T[k], M_PI, 1e-8);
  }
}

static void run_case(int from_hopf) {
  wg_err err;
  wg_system *s = make();
  wg_cont_opts o;
  wg_cont_opts_default(&o);
  o.pmax = 1.0;
  double uz[2] = {0.25, 0.64};
  o.uz = uz, o.nuz = 2;
  double xh[2] = {0, 0}, vr[2] = {1 / sqrt(2.0), 0}, vi[2] = {0, -1 / sqrt(2.0)};
  wg_hopf h = {.nx = 2, .p = 0.0, .omega = 2.0, .x = xh, .vr = vr, .vi = vi, .l1 = NAN};
  double g[2] = {0.1, 0.0}, p0 = from_hopf ? 0.0 : 0.01;

  wg_branch *ref = NULL;
  wg_system_set_param(s, 0, p0, &err);
  if (from_hopf) WG_CHECK_STATUS(wg_cont_lco_from_hopf(s, &h, 0, &o, &ref, &err), WG_OK);
  else WG_CHECK_STATUS(wg_cont_lco(s, g, M_PI, &o, &ref, &err), WG_OK);
  if (!ref) return;

  /* the whole branch a step at a time */
  wg_system_set_param(s, 0, p0, &err);
  wg_cont_run *r = NULL;
  WG_CHECK_STATUS(wg_cont_lco_begin(s, g, M_PI, from_hopf ? &h : NULL, 0, &o, &r, &err), WG_OK);
  if (!r) return;
  const wg_branch *b = wg_cont_run_branch(r);
  WG_CHECK_INT(b->n, from_hopf ? 2 : 1);
  long steps = 0, prev = b->n;
  while (wg_cont_run_step(r, &err)) {
    steps++;
    WG_CHECK(b->n > prev); /* every step adds its point (and the special points inside it) */
    prev = b->n;
    WG_CHECK_INT(b->steps, steps);
  }
  WG_CHECK(wg_cont_run_done(r));
  WG_CHECK_INT(wg_cont_run_step(r, &err), 0); /* ended stays ended */
  WG_CHECK_INT(b->n, ref->n);
  WG_CHECK_INT(b->steps, ref->steps);
  WG_CHECK_INT(b->newton_iterations, ref->newton_iterations);
  WG_CHECK(strcmp(b->reason, ref->reason) == 0);
  check_same_rows(b, ref, ref->n);
  check_closed_form(b, from_hopf ? 1 : 0);
  WG_CHECK_NEAR(s->p[0], 1.0, 1e-9); /* left at the last point, as the one-call form */
  wg_cont_run_free(r);               /* owns its branch: freed with it */

  /* three steps, then the run freed: the disowned branch keeps the start and three steps */
  wg_system_set_param(s, 0, p0, &err);
  r = NULL;
  WG_CHECK_STATUS(wg_cont_lco_begin(s, g, M_PI, from_hopf ? &h : NULL, 0, &o, &r, &err), WG_OK);
  if (r) {
    wg_branch *b3 = wg_cont_run_branch(r);
    wg_cont_run_disown(r);
    for (int k = 0; k < 3; k++) WG_CHECK_INT(wg_cont_run_step(r, &err), 1);
    wg_cont_run_free(r);
    WG_CHECK_INT(b3->steps, 3);
    check_same_rows(b3, ref, b3->n);
    check_closed_form(b3, from_hopf ? 1 : 0);
    wg_branch_free(b3);
  }
  /* a bad option: the one-call form's error, no run */
  o.ds = -1;
  r = (wg_cont_run *)&err; /* must be reset */
  WG_CHECK_STATUS(wg_cont_lco_begin(s, g, M_PI, from_hopf ? &h : NULL, 0, &o, &r, &err), WG_EARG);
  WG_CHECK(r == NULL);
  wg_branch_free(ref);
  wg_system_free(s);
}

int main(void) {
  run_case(1);
  run_case(0);
  return wg_test_report("test_cont_steps");
}
