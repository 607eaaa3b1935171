/* Equilibria, their continuation and Hopf points (engine/cont/equil.c) against independent
 * values:
 *  1. the Hopf normal form x' = mu x - w y + sigma x r^2, y' = w x + mu y + sigma y r^2 written
 *     in shifted coordinates (X, Y) = (x + x0, y + y0) so the equilibrium is off the origin:
 *     the equilibrium is (x0, y0), the Hopf point mu = 0 with omega = w and J v = i w v; the
 *     first Lyapunov coefficient in the normalisation of equil.c (|q| = 1, <p, q> = 1,
 *     x = w q + conj(w q)): z = x + i y = sqrt(2) w, so w' = (mu + i w) w + 2 sigma w |w|^2,
 *     g21 = 4 sigma, l1 = g21 / (2 w) = 2 sigma / w (negative: supercritical, sigma = -1;
 *     positive: subcritical, sigma = +1). Continuation in mu through the HB.
 *  2. a fold of equilibria x' = p - x^2, y' = -y: the branch x = +-sqrt(p) through the LP at
 *     p = 0, x = 0; x > 0 stable (eigenvalues -2x, -1), x < 0 unstable.
 *  3. the Lee et al. airfoil (mu = 100, a = -1/2, x_alpha = 1/4, r_alpha = 1/2,
 *     omega_h/omega_alpha = 0.2, Wagner aerodynamics, 8 states) with a cubic pitch spring
 *     (80 times the linear one): equilibrium x = 0 at every U*, the HB at the published linear
 *     flutter speed U* = 6.2851 (Lee, Jiang & Wong 1999; tests/regression/lee_linear_spec.lua)
 *     to 1e-4 relative, omega = the p-method flutter frequency 0.528225 omega_alpha printed by
 *     scripts/flutter/lee.lua (0.52822536621811 from --json) to 1e-4 relative; equilibrium
 *     continuation U* = 2 .. 8 meets exactly one HB there. l1 < 0: the hardening cubic gives
 *     the stable LCOs of Dimitriadis 2008 (a sign check only).
 *  4. NATA (Abdelkefi & Ghommem 2013) with its cubic pitch spring k_alpha2 =
 *     667.685 N m/rad^3: HB of the zero equilibrium at the published 9.12 m/s (+-0.005: the
 *     two-decimal figure) at rho = 1.225.
 *  5. bad inputs and non-convergence: statuses and messages. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wagner/cont.h"
#include "wagner/mat.h"
#include "wagner/nata.h"
#include "wagner/nl.h"
#include "wagner/section.h"
#include "wg_lee.h"
#include "wg_test.h"

static const double X0 = 0.7, Y0 = -0.3;

/* ---- test systems -------------------------------------------------------------------------- */

typedef struct nf_par {
  double sigma;
} nf_par;

/* normal form, p = (mu, w), shifted by (X0, Y0) */
static wg_status f_nf(wg_system *s, double t, const double *X, double *dx, wg_err *e) {
  (void)t, (void)e;
  double sg = ((nf_par *)s->impl)->sigma, mu = s->p[0], w = s->p[1];
  double x = X[0] - X0, y = X[1] - Y0, r2 = x * x + y * y;
  dx[0] = mu * x - w * y + sg * x * r2;
  dx[1] = w * x + mu * y + sg * y * r2;
  return WG_OK;
}
static wg_status j_nf(wg_system *s, double t, const double *X, double *J, wg_err *e) {
  (void)t, (void)e;
  double sg = ((nf_par *)s->impl)->sigma, mu = s->p[0], w = s->p[1];
  double x = X[0] - X0, y = X[1] - Y0, r2 = x * x + y * y;
  J[0] = mu + sg * (r2 + 2 * x * x);
  J[1] = w + sg * 2 * x * y;
  J[2] = -w + sg * 2 * x * y;
  J[3] = mu + sg * (r2 + 2 * y * y);
  return WG_OK;
}

static wg_system *make_nf(double sigma, double mu, double w) {
  wg_err e;
  wg_system *s = wg_system_new(2, "hopf normal form", &e);
  nf_par *p = calloc(1, sizeof *p);
  p->sigma = sigma;
  s->impl = p;
  s->free_impl = free;
  s->f = f_nf;
  s->jac = j_nf;
  wg_system_add_param(s, "mu", mu);
  wg_system_add_param(s, "w", w);
  return s;
}

/* fold: x' = p - x^2, y' = -y */
static wg_status f_fold(wg_system *s, double t, const double *x, double *dx, wg_err *e) {
  (void)t, (void)e;
  dx[0] = s->p[0] - x[0] * x[0];
  dx[1] = -x[1];
  return WG_OK;
}
static wg_status j_fold(wg_system *s, double t, const double *x, double *J, wg_err *e) {
  (void)s, (void)t, (void)e;
  J[0] = -2 * x[0], J[1] = 0, J[2] = 0, J[3] = -1;
  return WG_OK;
}
static wg_status dp_fold(wg_system *s, double t, const double *x, int ip, double *out,
                         wg_err *e) {
  (void)s, (void)t, (void)x, (void)ip, (void)e;
  out[0] = 1, out[1] = 0;
  return WG_OK;
}

/* no equilibrium: x' = x^2 + 1 + p, y' = -y */
static wg_status f_none(wg_system *s, double t, const double *x, double *dx, wg_err *e) {
  (void)t, (void)e;
  dx[0] = x[0] * x[0] + 1.0 + s->p[0];
  dx[1] = -x[1];
  return WG_OK;
}
/* singular Jacobian: x' = 1 + p (J = [0 0; 0 -1]), y' = -y */
static wg_status f_sing(wg_system *s, double t, const double *x, double *dx, wg_err *e) {
  (void)t, (void)e;
  dx[0] = 1.0 + s->p[0];
  dx[1] = -x[1];
  return WG_OK;
}
/* a damped oscillator with a parameter it does not depend on: no Hopf point */
static wg_status f_damped(wg_system *s, double t, const double *x, double *dx, wg_err *e) {
  (void)s, (void)t, (void)e;
  dx[0] = -0.1 * x[0] - x[1];
  dx[1] = x[0] - 0.1 * x[1];
  return WG_OK;
}

static wg_system *make_plain(const char *name, wg_sys_f_fn f) {
  wg_err e;
  wg_system *s = wg_system_new(2, name, &e);
  s->f = f;
  wg_system_add_param(s, "p", 0.0);
  return s;
}

static int count_label(const wg_branch *b, wg_label l, long *first) {
  int c = 0;
  for (long k = 0; k < b->n; k++)
    if (b->label[k] == (int)l) {
      if (c == 0 && first) *first = k;
      c++;
    }
  return c;
}

/* max |J v - i omega v| at the Hopf point */
static double eig_residual(wg_system *s, const wg_hopf *h) {
  int n = s->nx;
  double *J = malloc((size_t)n * n * sizeof *J), r = 0.0;
  wg_err e;
  if (wg_system_jac(s, 0.0, h->x, J, &e) != WG_OK) r = NAN;
  for (int i = 0; i < n && !isnan(r); i++) {
    double complex acc = 0.0;
    for (int k = 0; k < n; k++) acc += J[i + n * k] * CMPLX(h->vr[k], h->vi[k]);
    acc -= CMPLX(0.0, h->omega) * CMPLX(h->vr[i], h->vi[i]);
    r = fmax(r, cabs(acc));
  }
  free(J);
  return r;
}

static void check_unit_pair(const wg_hopf *h) {
  double vv = 0.0, ri = 0.0;
  for (int i = 0; i < h->nx; i++) vv += h->vr[i] * h->vr[i] + h->vi[i] * h->vi[i], ri += h->vr[i] * h->vi[i];
  WG_CHECK_NEAR(vv, 1.0, 1e-12);
  WG_CHECK_NEAR(ri, 0.0, 1e-12);
}

/* ---- 1. normal form ------------------------------------------------------------------------- */

static void test_normal_form(void) {
  wg_err err;
  const double w = 1.7;
  wg_system *s = make_nf(-1.0, -0.3, w);
  double x[2] = {0.6, -0.2};
  int it = 0;
  WG_CHECK_STATUS(wg_equilibrium(s, x, 50, 1e-12, &it, &err), WG_OK);
  WG_CHECK_NEAR(x[0], X0, 1e-12);
  WG_CHECK_NEAR(x[1], Y0, 1e-12);
  WG_CHECK(it >= 1 && it < 50);

  wg_hopf *h = wg_hopf_new(2, &err);
  WG_CHECK(h != NULL);
  double xs[2] = {X0 + 0.01, Y0 - 0.02};
  wg_status st = wg_hopf_locate(s, 0, xs, -0.3, 0.0, h, &err);
  WG_CHECK_STATUS(st, WG_OK);
  if (st != WG_OK) fprintf(stderr, "  %s\n", err.msg);
  WG_CHECK_NEAR(h->p, 0.0, 1e-10);
  WG_CHECK_NEAR(h->omega, w, 1e-10);
  WG_CHECK_NEAR(h->x[0], X0, 1e-10);
  WG_CHECK_NEAR(h->x[1], Y0, 1e-10);
  WG_CHECK_NEAR(s->p[0], h->p, 0.0); /* the system left at h->p */
  WG_CHECK(eig_residual(s, h) <= 1e-10);
  check_unit_pair(h);
  fprintf(stderr, "  normal form: HB mu = %.3g, omega = %.15g, l1 = %.12g (expected %.12g)\n",
          h->p, h->omega, h->l1, -2.0 / w);
  WG_CHECK_NEAR(h->l1, -2.0 / w, 1e-6);

  /* nearest i omega: same point from the other side of mu */
  st = wg_hopf_locate(s, 0, xs, 0.4, 1.5, h, &err);
  WG_CHECK_STATUS(st, WG_OK);
  WG_CHECK_NEAR(h->p, 0.0, 1e-10);
  WG_CHECK_NEAR(h->omega, w, 1e-10);

  /* continuation in mu through the Hopf point */
  wg_cont_opts o;
  wg_cont_opts_default(&o);
  o.ip = 0, o.pmin = -0.5, o.pmax = 0.5, o.ds = 0.05, o.dsmax = 0.1;
  wg_system_set_param(s, 0, -0.5, &err);
  double xg[2] = {X0, Y0};
  wg_branch *b = NULL;
  WG_CHECK_STATUS(wg_cont_equilibria(s, xg, &o, &b, &err), WG_OK);
  if (b) {
    long k = -1;
    WG_CHECK_INT(count_label(b, WG_LB_HB, &k), 1);
    if (k >= 0) {
      WG_CHECK_NEAR(b->p[k], 0.0, 1e-10);
      WG_CHECK_NEAR(cimag(b->mu[k * 2]), w, 1e-9);
    }
    WG_CHECK_INT(b->label[0], WG_LB_EP);
    WG_CHECK_INT(b->label[b->n - 1], WG_LB_EP);
    WG_CHECK_NEAR(b->p[b->n - 1], 0.5, 1e-14);
    WG_CHECK_INT(b->status, WG_OK);
    WG_CHECK(strstr(b->reason, "pmax") != NULL);
    for (long j = 0; j < b->n; j++) {
      WG_CHECK_NEAR(b->x[2 * j], X0, 1e-9);
      WG_CHECK_NEAR(creal(b->mu[2 * j]), b->p[j], 1e-9); /* eigenvalues mu +- i w */
      if (b->label[j] == WG_LB_NONE) WG_CHECK_INT(b->stable[j], b->p[j] < 0);
    }
    fprintf(stderr, "  normal form branch: %ld points, %ld steps, HB at mu = %.3g (%s)\n", b->n,
            b->steps, k >= 0 ? b->p[k] : NAN, b->reason);
  }
  wg_branch_free(b);
  wg_system_free(s);

  /* subcritical: sigma = +1 */
  s = make_nf(1.0, -0.2, w);
  st = wg_hopf_locate(s, 0, xs, -0.2, 0.0, h, &err);
  WG_CHECK_STATUS(st, WG_OK);
  WG_CHECK_NEAR(h->p, 0.0, 1e-10);
  fprintf(stderr, "  subcritical normal form: l1 = %.12g (expected %.12g)\n", h->l1, 2.0 / w);
  WG_CHECK_NEAR(h->l1, 2.0 / w, 1e-6);
  wg_system_free(s);
  wg_hopf_free(h);
}

/* ---- 2. fold -------------------------------------------------------------------------------- */

static void test_fold(void) {
  wg_err err;
  wg_system *s = make_plain("fold", f_fold);
  s->jac = j_fold, s->dfdp = dp_fold;
  wg_system_set_param(s, 0, 1.0, &err);
  wg_cont_opts o;
  wg_cont_opts_default(&o);
  o.ip = 0, o.pmin = -1.0, o.pmax = 2.0, o.dir = -1, o.ds = 0.05, o.dsmax = 0.2;
  double x0[2] = {0.9, 0.1};
  wg_branch *b = NULL;
  WG_CHECK_STATUS(wg_cont_equilibria(s, x0, &o, &b, &err), WG_OK);
  if (!b) {
    fprintf(stderr, "  fold: %s\n", err.msg);
    wg_system_free(s);
    return;
  }
  long k = -1;
  WG_CHECK_INT(count_label(b, WG_LB_LP, &k), 1);
  WG_CHECK_INT(count_label(b, WG_LB_HB, NULL), 0);
  if (k >= 0) {
    WG_CHECK_NEAR(b->p[k], 0.0, 1e-8);
    WG_CHECK_NEAR(b->x[2 * k], 0.0, 1e-8);
    fprintf(stderr, "  fold: LP at p = %.3g, x = %.3g (point %ld of %ld)\n", b->p[k],
            b->x[2 * k], k, b->n);
  }
  /* the branch ends at pmax on the lower half, x = -sqrt(2) */
  WG_CHECK_NEAR(b->p[b->n - 1], 2.0, 1e-14);
  WG_CHECK_NEAR(b->x[2 * (b->n - 1)], -sqrt(2.0), 1e-9);
  WG_CHECK(strstr(b->reason, "pmax") != NULL);
  int nst = 0, nun = 0;
  for (long j = 0; j < b->n; j++) {
    double xj = b->x[2 * j];
    WG_CHECK_NEAR(xj * xj, b->p[j], 1e-9);
    WG_CHECK_NEAR(b->x[2 * j + 1], 0.0, 1e-12);
    if (b->label[j] == WG_LB_LP) continue;
    if (xj > 0) {
      WG_CHECK_INT(b->stable[j], 1);
      nst++;
    }
    if (xj < 0) {
      WG_CHECK_INT(b->stable[j], 0);
      nun++;
    }
    WG_CHECK_NEAR(creal(b->mu[2 * j + (xj > 0.5 ? 1 : 0)]), xj > 0.5 ? -2 * xj : fmax(-2 * xj, -1),
                  1e-9);
  }
  WG_CHECK(nst > 2 && nun > 2);
  /* tangent_p changes sign at the fold */
  WG_CHECK(b->tangent_p[0] < 0 && b->tangent_p[b->n - 1] > 0);
  wg_branch_free(b);

  /* natural-parameter continuation cannot pass the fold: graceful stop */
  o.natural = 1;
  wg_system_set_param(s, 0, 1.0, &err);
  WG_CHECK_STATUS(wg_cont_equilibria(s, x0, &o, &b, &err), WG_OK);
  if (b) {
    WG_CHECK(b->status != WG_OK);
    WG_CHECK(b->n > 3);
    WG_CHECK(b->p[b->n - 1] > 0 && b->p[b->n - 1] < 0.1);
    WG_CHECK_INT(b->label[b->n - 1], WG_LB_EP);
    fprintf(stderr, "  natural: %ld points, stopped (%s): %s\n", b->n, wg_status_name(b->status),
            b->reason);
  }
  wg_branch_free(b);

  /* max_steps */
  o.natural = 0;
  o.max_steps = 3;
  wg_system_set_param(s, 0, 1.0, &err);
  WG_CHECK_STATUS(wg_cont_equilibria(s, x0, &o, &b, &err), WG_OK);
  if (b) {
    WG_CHECK_INT(b->status, WG_OK);
    WG_CHECK_INT(b->steps, 3);
    WG_CHECK(strstr(b->reason, "max_steps") != NULL);
  }
  wg_branch_free(b);

  /* UZ points */
  o.max_steps = 500;
  double uz[2] = {0.5, 1.5};
  o.uz = uz, o.nuz = 2;
  wg_system_set_param(s, 0, 1.0, &err);
  WG_CHECK_STATUS(wg_cont_equilibria(s, x0, &o, &b, &err), WG_OK);
  if (b) {
    WG_CHECK_INT(count_label(b, WG_LB_UZ, NULL), 3); /* 0.5 on both halves, 1.5 below */
    for (long j = 0; j < b->n; j++)
      if (b->label[j] == WG_LB_UZ) WG_CHECK(fabs(b->p[j] - 0.5) < 1e-14 || fabs(b->p[j] - 1.5) < 1e-14);
  }
  wg_branch_free(b);
  wg_system_free(s);
}

/* ---- 3. Lee airfoil ------------------------------------------------------------------------- */

static void test_lee(void) {
  wg_err err;
  wg_model *m = wg_test_lee_model(&err);
  WG_CHECK(m != NULL);
  if (!m) return;
  wg_nl *cub = wg_test_cubic_alpha(80.0, &err);
  const wg_nl *el[1] = {cub};
  wg_system *s = wg_system_model(m, 1, el, 5.0, 1.0, 0.0, &err);
  WG_CHECK(s != NULL);
  if (!s) {
    fprintf(stderr, "  lee: %s\n", err.msg);
    return;
  }
  int iU = wg_system_param_index(s, "U");
  WG_CHECK(iU >= 0);
  WG_CHECK_INT(s->nx, 8);
  double x[8] = {0.01, -0.02, 0.003, 0.0, 0.001, 0.0, 0.0, 0.0};
  WG_CHECK_STATUS(wg_equilibrium(s, x, 50, 1e-12, NULL, &err), WG_OK);
  for (int i = 0; i < 8; i++) WG_CHECK_NEAR(x[i], 0.0, 1e-12);

  wg_hopf *h = wg_hopf_new(8, &err);
  double z[8] = {0};
  wg_status st = wg_hopf_locate(s, iU, z, 6.0, 0.0, h, &err);
  WG_CHECK_STATUS(st, WG_OK);
  if (st != WG_OK) fprintf(stderr, "  lee hopf: %s\n", err.msg);
  const double Upub = 6.2851, wpm = 0.52822536621811;
  WG_CHECK(fabs(h->p - Upub) <= 1e-4 * Upub);
  WG_CHECK(fabs(h->omega - wpm) <= 1e-4 * wpm);
  WG_CHECK(eig_residual(s, h) <= 1e-9);
  check_unit_pair(h);
  for (int i = 0; i < 8; i++) WG_CHECK_NEAR(h->x[i], 0.0, 1e-12);
  WG_CHECK(h->l1 < 0);
  fprintf(stderr, "  lee: HB U* = %.10g (published 6.2851, rel %.2g), omega = %.10g (p-method "
          "%.10g, rel %.2g), l1 = %.6g\n", h->p, (h->p - Upub) / Upub, h->omega, wpm,
          (h->omega - wpm) / wpm, h->l1);

  wg_cont_opts o;
  wg_cont_opts_default(&o);
  o.ip = iU, o.pmin = 2.0, o.pmax = 8.0, o.ds = 0.1, o.dsmax = 0.25;
  wg_system_set_param(s, iU, 2.0, &err);
  wg_branch *b = NULL;
  WG_CHECK_STATUS(wg_cont_equilibria(s, z, &o, &b, &err), WG_OK);
  if (b) {
    long k = -1;
    WG_CHECK_INT(count_label(b, WG_LB_HB, &k), 1);
    if (k >= 0) {
      WG_CHECK(fabs(b->p[k] - Upub) <= 1e-4 * Upub);
      WG_CHECK_NEAR(b->p[k], h->p, 1e-8);
    }
    WG_CHECK_INT(count_label(b, WG_LB_LP, NULL), 0);
    WG_CHECK_NEAR(b->p[b->n - 1], 8.0, 1e-14);
    for (long j = 0; j < b->n; j++) {
      for (int i = 0; i < 8; i++) WG_CHECK_NEAR(b->x[8 * j + i], 0.0, 1e-12);
      if (b->label[j] != WG_LB_HB) WG_CHECK_INT(b->stable[j], b->p[j] < Upub);
    }
    fprintf(stderr, "  lee branch: %ld points, %ld steps, %ld rejected, %ld f evaluations, HB "
            "at U* = %.10g; %s\n", b->n, b->steps, b->rejected, b->rhs_evals,
            k >= 0 ? b->p[k] : NAN, b->reason);
  } else {
    fprintf(stderr, "  lee branch: %s\n", err.msg);
  }
  wg_branch_free(b);
  wg_hopf_free(h);
  wg_system_free(s);
  wg_nl_free(cub);
  wg_model_free(m);
}

/* ---- 4. NATA -------------------------------------------------------------------------------- */

static void test_nata(void) {
  wg_err err;
  wg_nata_params np;
  wg_nata_defaults(&np);
  wg_model *m = wg_nata_new(&np, &err);
  WG_CHECK(m != NULL);
  if (!m) return;
  wg_nl *cub = wg_nl_new(WG_NL_POLY, 2, &err);
  cub->a[1] = 1.0, cub->order = 3, cub->k[3] = 667.685, cub->relative = 0, cub->k_lin = 0.0;
  const wg_nl *el[1] = {cub};
  wg_system *s = wg_system_model(m, 1, el, 8.0, 1.225, 0.0, &err);
  WG_CHECK(s != NULL);
  if (!s) {
    fprintf(stderr, "  nata: %s\n", err.msg);
    return;
  }
  int iU = wg_system_param_index(s, "U");
  double z[4] = {0};
  wg_hopf *h = wg_hopf_new(s->nx, &err);
  wg_status st = wg_hopf_locate(s, iU, z, 8.0, 0.0, h, &err);
  WG_CHECK_STATUS(st, WG_OK);
  if (st != WG_OK) fprintf(stderr, "  nata hopf: %s\n", err.msg);
  WG_CHECK_NEAR(h->p, 9.12, 0.005);
  WG_CHECK(eig_residual(s, h) <= 1e-8 * (1 + h->omega));
  fprintf(stderr, "  nata: HB U = %.8g m/s (published 9.12), omega = %.8g rad/s, l1 = %.6g\n",
          h->p, h->omega, h->l1);

  /* The sign of l1, independently: to first order in the amplitude A the cubic spring acts
   * as the pitch stiffness k_alpha + (3/4) k3 A^2 (harmonic balance), so the LCO born at the
   * HB lives at U = U_F(k_alpha + (3/4) k3 A^2): above U_F (supercritical, l1 < 0) when
   * dU_F/dk_alpha > 0, below it (subcritical, l1 > 0) when dU_F/dk_alpha < 0. NATA's plunge
   * frequency lies above its pitch frequency (15.2 vs 11.1 rad/s), so stiffening the pitch
   * spring lowers the flutter speed. */
  {
    wg_nata_params np2 = np;
    np2.k_alpha *= 1.01;
    wg_model *m2 = wg_nata_new(&np2, &err);
    wg_system *s2 = m2 ? wg_system_model(m2, 1, el, 8.0, 1.225, 0.0, &err) : NULL;
    wg_hopf *h2 = wg_hopf_new(4, &err);
    WG_CHECK(s2 != NULL && h2 != NULL);
    if (s2 && h2 && wg_hopf_locate(s2, iU, z, 8.0, 0.0, h2, &err) == WG_OK) {
      double dUdk = (h2->p - h->p) / (0.01 * np.k_alpha);
      fprintf(stderr, "  nata: dU_F/dk_alpha = %.4g (m/s)/(N m/rad): l1 should be %s\n", dUdk,
              dUdk < 0 ? "> 0" : "< 0");
      WG_CHECK((h->l1 > 0) == (dUdk < 0));
    } else {
      WG_CHECK(0);
    }
    wg_hopf_free(h2);
    wg_system_free(s2);
    wg_model_free(m2);
  }

  wg_cont_opts o;
  wg_cont_opts_default(&o);
  o.ip = iU, o.pmin = 5.0, o.pmax = 12.0, o.ds = 0.2, o.dsmax = 0.5;
  wg_system_set_param(s, iU, 5.0, &err);
  wg_branch *b = NULL;
  WG_CHECK_STATUS(wg_cont_equilibria(s, z, &o, &b, &err), WG_OK);
  if (b) {
    long k = -1;
    WG_CHECK_INT(count_label(b, WG_LB_HB, &k), 1);
    if (k >= 0) WG_CHECK_NEAR(b->p[k], 9.12, 0.005);
  }
  wg_branch_free(b);
  wg_hopf_free(h);
  wg_system_free(s);
  wg_nl_free(cub);
  wg_model_free(m);
}

/* ---- 5. errors ------------------------------------------------------------------------------ */

static void test_errors(void) {
  wg_err err;
  wg_system *s = make_plain("no equilibrium", f_none);
  double x[2] = {0.3, 0.0};
  int it = -1;
  WG_CHECK_STATUS(wg_equilibrium(s, x, 20, 1e-10, &it, &err), WG_ENOCONV);
  WG_CHECK_MSG(&err, "no convergence after 20 iterations at p = 0");
  WG_CHECK_MSG(&err, "|f| =");
  WG_CHECK_INT(it, 20);
  double xn[2] = {NAN, 0.0};
  WG_CHECK_STATUS(wg_equilibrium(s, xn, 20, 1e-10, NULL, &err), WG_EARG);
  WG_CHECK_MSG(&err, "not finite");
  WG_CHECK_STATUS(wg_equilibrium(NULL, x, 20, 1e-10, NULL, &err), WG_EARG);

  /* continuation from a start that does not converge: an error, no branch */
  wg_cont_opts o;
  wg_cont_opts_default(&o);
  wg_branch *b = (wg_branch *)&o; /* must be reset to NULL */
  double x0[2] = {0.3, 0.0};
  WG_CHECK_STATUS(wg_cont_equilibria(s, x0, &o, &b, &err), WG_ENOCONV);
  WG_CHECK(b == NULL);
  WG_CHECK_MSG(&err, "equilibria: the start at p = 0");
  wg_system_free(s);

  s = make_plain("singular", f_sing);
  WG_CHECK_STATUS(wg_equilibrium(s, x, 20, 1e-10, NULL, &err), WG_ESINGULAR);
  WG_CHECK_MSG(&err, "singular Jacobian at p = 0");
  wg_system_free(s);

  /* bad options */
  s = make_plain("fold", f_fold);
  s->jac = j_fold;
  wg_system_set_param(s, 0, 1.0, &err);
  double xf[2] = {1.0, 0.0};
  wg_cont_opts_default(&o);
  o.ds = -1.0;
  WG_CHECK_STATUS(wg_cont_equilibria(s, xf, &o, &b, &err), WG_EARG);
  WG_CHECK_MSG(&err, "ds = -1");
  wg_cont_opts_default(&o);
  o.ip = 3;
  WG_CHECK_STATUS(wg_cont_equilibria(s, xf, &o, &b, &err), WG_ERANGE);
  wg_cont_opts_default(&o);
  o.pmin = 2.0, o.pmax = 3.0;
  WG_CHECK_STATUS(wg_cont_equilibria(s, xf, &o, &b, &err), WG_EARG);
  WG_CHECK_MSG(&err, "outside [2, 3]");
  wg_cont_opts_default(&o);
  o.dir = 0;
  WG_CHECK_STATUS(wg_cont_equilibria(s, xf, &o, &b, &err), WG_EARG);
  WG_CHECK_STATUS(wg_cont_equilibria(s, xf, NULL, &b, &err), WG_EARG);

  /* Hopf: no complex pair, wrong sizes and indices, no Hopf point */
  wg_hopf *h = wg_hopf_new(2, &err);
  WG_CHECK_STATUS(wg_hopf_locate(s, 0, xf, 1.0, 0.0, h, &err), WG_EARG);
  WG_CHECK_MSG(&err, "no complex pair");
  WG_CHECK_NEAR(s->p[0], 1.0, 0.0); /* restored on failure */
  WG_CHECK_STATUS(wg_hopf_locate(s, 5, xf, 1.0, 0.0, h, &err), WG_ERANGE);
  wg_hopf *h3 = wg_hopf_new(3, &err);
  WG_CHECK_STATUS(wg_hopf_locate(s, 0, xf, 1.0, 0.0, h3, &err), WG_EDIM);
  wg_hopf_free(h3);
  WG_CHECK(wg_hopf_new(1, &err) == NULL);
  WG_CHECK_INT(err.status, WG_EARG);
  wg_system_free(s);

  s = make_plain("damped", f_damped);
  double xd[2] = {0.0, 0.0};
  wg_status st = wg_hopf_locate(s, 0, xd, 0.0, 0.0, h, &err);
  WG_CHECK(st == WG_ESINGULAR || st == WG_ENOCONV);
  fprintf(stderr, "  no Hopf point: %s: %s\n", wg_status_name(st), err.msg);
  wg_system_free(s);
  wg_hopf_free(h);
}

int main(void) {
  test_normal_form();
  test_fold();
  test_lee();
  test_nata();
  test_errors();
  return wg_test_report("test_cont_eq");
}
