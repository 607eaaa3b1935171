/* Hopf normal forms (engine/nform/nform.c) against closed forms and independent methods.
 *
 * Normalisation (nform.h): |q| = 1, <p, q> = 1, x = x_E + w q + conj(w q) + ...,
 * w' = lambda w + c1 w |w|^2.
 *
 *  1. The Hopf normal form  x' = mu x - w y + (a x - b y)(x^2 + y^2),
 *                           y' = w x + mu y + (b x + a y)(x^2 + y^2),
 *     i.e. z' = (mu + i w) z + (a + i b) z |z|^2 for z = x + i y. A q = i w q gives q = (1, -i)
 *     / sqrt 2 (up to a phase), so x = w q + conj(w q) reads z = sqrt 2 w and
 *         w' = (mu + i w) w + 2 (a + i b) w |w|^2:   c1 = 2 (a + i b),  dlambda/dmu = 1,
 *     l1 = 2 a / w (c1 = a + i b holds for |q| = 1/sqrt 2 instead). The cycle: |z|^2 = -mu / a,
 *     so r^2 = -mu / (2 a) = -Re dlambda mu / Re c1 and the per-state amplitude 2 r |q_i| =
 *     sqrt(-mu / a) exactly; its frequency w + b |z|^2 = w - b mu / a = w + (Im dlambda - Re
 *     dlambda Im c1 / Re c1) mu. Analytic Jacobian and f alone (the fourth-order difference
 *     Jacobian of deriv.c).
 *  2. The same after the near-identity change of variables v = y + k x^2 and a translation
 *     X = (x, v) + X0 + mu d that moves the equilibrium with mu: quadratic terms appear (the
 *     center-manifold terms h20, h11 of c1 and the shift term B(q, x_p) of dlambda are no
 *     longer zero), but c1 (real and imaginary parts) and dlambda are invariants of the smooth
 *     conjugacy with the same linear part: still 2 (a + i b) and 1.
 *  3. A three-state system whose center manifold is curved by a stable mode:
 *         x' = mu x - w y + (a x - b y) r^2 + s x z,  y' = w x + mu y + (b x + a y) r^2,
 *         z' = -g z + x^2.
 *     With q = (1, -i, 0)/sqrt 2 = p: B(q, conj q) = (0, 0, 1), h11 = (0, 0, 1/g);
 *     B(q, q) = (0, 0, 1), h20 = (0, 0, 1/(g + 2 i w)); <p, B(q, h11)> = s / (2 g),
 *     <p, B(conj q, h20)> = s / (2 (g + 2 i w)), so
 *         c1 = 2 (a + i b) + s / (2 g) + s / (4 (g + 2 i w))
 *     (the averaging of z = R^2/(2g) + (R^2/2) Re(e^{2 i w t}/(g + 2 i w)) over the cycle
 *     gives the same real part).
 *  4. The Lee et al. airfoil (Dimitriadis 2008; 8 states, Wagner aerodynamics, cubic pitch spring 80
 *     times the linear one): l1 against the value -0.565654 that equil.c printed with its
 *     former second-order differences (a different stencil: 1e-4), dlambda/dU* against central
 *     differences of the critical eigenvalue of J(U*) (independent: eigenvalues only), kind
 *     supercritical.
 *  5. Bad inputs.
 *  6. The fifth order (wg_nform_cycle): the quintic normal form z' = (mu + i w) z + (a + i b) z|z|^2
 *     + (c + i d) z|z|^4, whose cycle is exact: |z|^2 = R^2 the root of mu + a R^2 + c R^4 = 0 next
 *     to -mu/a, frequency w + b R^2 + d R^4, amplitude R in x and y. With z = sqrt 2 w,
 *     c2 = 4 (c + i d) and every h_jl (j + l >= 2) is 0. After v = y + k x^2 (quadratic terms,
 *     a curved invariant manifold) the cycle is the same circle in (x, y): x = R cos, v = R sin +
 *     k R^2 cos^2, whose half peak-to-peak is computed here by dense sampling; the fifth-order
 *     prediction must match it to O(R^5) (the leading order is off at O(R^2) relative). */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wagner/cont.h"
#include "wagner/mat.h"
#include "wagner/nform.h"
#include "wagner/nl.h"
#include "wagner/section.h"
#include "wg_lee.h"
#include "wg_test.h"

/* ---- 1, 2: the (transformed) normal form. Parameters: mu, w, a, b, k, d1, d2, X1, X2 ---- */

enum { P_MU, P_W, P_A, P_B, P_K, P_D1, P_D2, P_X1, P_X2 };

static void nf_F(const double *p, double x, double y, double *F) {
  double r2 = x * x + y * y;
  F[0] = p[P_MU] * x - p[P_W] * y + (p[P_A] * x - p[P_B] * y) * r2;
  F[1] = p[P_W] * x + p[P_MU] * y + (p[P_B] * x + p[P_A] * y) * r2;
}

/* X = (x, y + k x^2) + X0 + mu d */
static wg_status f_tnf(wg_system *s, double t, const double *X, double *dx, wg_err *e) {
  (void)t, (void)e;
  const double *p = s->p;
  double u = X[0] - p[P_X1] - p[P_MU] * p[P_D1], v = X[1] - p[P_X2] - p[P_MU] * p[P_D2];
  double x = u, y = v - p[P_K] * u * u, F[2];
  nf_F(p, x, y, F);
  dx[0] = F[0];
  dx[1] = F[1] + 2.0 * p[P_K] * x * F[0];
  return WG_OK;
}

/* analytic Jacobian of the untransformed form (k = 0, d = 0) */
static wg_status j_nf(wg_system *s, double t, const double *X, double *J, wg_err *e) {
  (void)t, (void)e;
  const double *p = s->p;
  double x = X[0] - p[P_X1], y = X[1] - p[P_X2], r2 = x * x + y * y, a = p[P_A], b = p[P_B];
  J[0] = p[P_MU] + a * r2 + 2 * x * (a * x - b * y);
  J[1] = p[P_W] + b * r2 + 2 * x * (b * x + a * y);
  J[2] = -p[P_W] - b * r2 + 2 * y * (a * x - b * y);
  J[3] = p[P_MU] + a * r2 + 2 * y * (b * x + a * y);
  return WG_OK;
}

static wg_system *make_tnf(double w, double a, double b, double k, double d1, double d2,
                           double X1, double X2, int analytic) {
  wg_err e;
  wg_system *s = wg_system_new(2, "transformed hopf normal form", &e);
  s->f = f_tnf;
  if (analytic) s->jac = j_nf;
  const char *nm[9] = {"mu", "w", "a", "b", "k", "d1", "d2", "X1", "X2"};
  double v[9] = {0.0, w, a, b, k, d1, d2, X1, X2};
  for (int i = 0; i < 9; i++) wg_system_add_param(s, nm[i], v[i]);
  return s;
}

/* With an analytic Jacobian the Hopf point is located (wg_hopf_locate); for f alone it is
 * filled in by hand (wg_hopf_locate's forward-difference Jacobian puts it only to ~1e-8). */
static void check_nf(wg_system *s, double w, double a, double b, const char *what, double tol) {
  wg_err err;
  wg_hopf *h = wg_hopf_new(2, &err);
  wg_nform *nf = wg_nform_new(2, &err);
  double z[2] = {0.1, -0.2};
  if (s->jac) {
    WG_CHECK_STATUS(wg_hopf_locate(s, P_MU, z, 0.05, w, h, &err), WG_OK);
    WG_CHECK_NEAR(h->p, 0.0, 1e-12);
  } else {
    h->p = 0.0, h->omega = w * (1 + 1e-3), h->x[0] = s->p[P_X1] + 1e-3, h->x[1] = s->p[P_X2];
  }
  wg_status st = wg_nform_hopf(s, P_MU, h, nf, &err);
  WG_CHECK_STATUS(st, WG_OK);
  if (st != WG_OK) fprintf(stderr, "  %s: %s\n", what, err.msg);
  double complex c1 = 2.0 * CMPLX(a, b);
  fprintf(stderr, "  %s: c1 = %.14g%+.14gi (exact %.14g%+.14gi, est. err %.2g), dlambda = "
          "%.14g%+.14gi (shift part %.3g%+.3gi), l1 = %.12g\n", what, creal(nf->c1),
          cimag(nf->c1), creal(c1), cimag(c1), nf->c1_err, creal(nf->dlambda),
          cimag(nf->dlambda), creal(nf->dlambda - nf->dlambda_J),
          cimag(nf->dlambda - nf->dlambda_J), nf->l1);
  WG_CHECK_CNEAR(nf->c1, c1, tol);
  WG_CHECK_CNEAR(nf->Ne, nf->c1, 0.0);
  WG_CHECK(nf->c1_err < 1e3 * tol);
  WG_CHECK_CNEAR(nf->dlambda, 1.0, tol);
  WG_CHECK_NEAR(nf->l1, 2.0 * a / w, tol);
  WG_CHECK_NEAR(nf->omega, w, 1e-10);
  WG_CHECK_INT(nf->kind, a < 0 ? WG_NFORM_SUPERCRITICAL : WG_NFORM_SUBCRITICAL);
  WG_CHECK_NEAR(cabs(nf->q[0]), sqrt(0.5), 1e-10);
  WG_CHECK_NEAR(cabs(nf->q[1]), sqrt(0.5), 1e-10);
  /* A q = i w q: q[1] = -i q[0] */
  WG_CHECK_CNEAR(nf->q[1], -I * nf->q[0], 1e-10);
  double complex pq = conj(nf->padj[0]) * nf->q[0] + conj(nf->padj[1]) * nf->q[1];
  WG_CHECK_CNEAR(pq, 1.0, 1e-13);
  WG_CHECK_NEAR(nf->x[0], s->p[P_X1], 1e-12);
  WG_CHECK_NEAR(nf->x[1], s->p[P_X2], 1e-12);
  WG_CHECK_NEAR(nf->p_c, 0.0, 1e-12);
  WG_CHECK_NEAR(nf->xp[0], s->p[P_D1], 1e-8);
  WG_CHECK_NEAR(nf->xp[1], s->p[P_D2], 1e-8);
  /* the predicted cycle on its side of mu = 0 */
  double mu = a < 0 ? 0.01 : -0.01, r, om, amp[2];
  WG_CHECK_STATUS(wg_nform_lco(nf, mu, &r, &om, amp, &err), WG_OK);
  WG_CHECK_NEAR(amp[0], sqrt(-mu / a), tol);
  WG_CHECK_NEAR(amp[1], sqrt(-mu / a), tol);
  WG_CHECK_NEAR(r * r, -mu / (2 * a), tol);
  WG_CHECK_NEAR(om, w - b * mu / a, tol);
  WG_CHECK_STATUS(wg_nform_lco(nf, -mu, &r, &om, amp, &err), WG_ERANGE);
  WG_CHECK_MSG(&err, "no cycle");
  WG_CHECK_STATUS(wg_nform_lco(nf, nf->p_c, &r, &om, NULL, &err), WG_OK);
  WG_CHECK_NEAR(r, 0.0, 0.0);
  /* the parameter is restored */
  wg_nform_free(nf);
  wg_hopf_free(h);
}

static void test_normal_form(void) {
  const double w = 1.7;
  wg_system *s = make_tnf(w, -1.0, 0.3, 0.0, 0.0, 0.0, 0.7, -0.3, 1);
  check_nf(s, w, -1.0, 0.3, "normal form (analytic J)", 1e-9);
  wg_system_set_param(s, P_MU, 0.123, NULL);
  {
    wg_err err;
    wg_hopf *h = wg_hopf_new(2, &err);
    wg_nform *nf = wg_nform_new(2, &err);
    h->p = 0.0, h->omega = w, h->x[0] = 0.7, h->x[1] = -0.3;
    WG_CHECK_STATUS(wg_nform_hopf(s, P_MU, h, nf, &err), WG_OK);
    WG_CHECK_NEAR(s->p[P_MU], 0.123, 0.0); /* restored */
    WG_CHECK_CNEAR(nf->c1, CMPLX(-2.0, 0.6), 1e-9);
    wg_nform_free(nf);
    wg_hopf_free(h);
  }
  wg_system_free(s);
  s = make_tnf(w, -1.0, 0.3, 0.0, 0.0, 0.0, 0.7, -0.3, 0);
  check_nf(s, w, -1.0, 0.3, "normal form (f only)", 1e-8);
  wg_system_free(s);
  s = make_tnf(w, 0.8, -0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 1);
  check_nf(s, w, 0.8, -0.5, "subcritical normal form", 1e-9);
  wg_system_free(s);
}

static void test_transformed(void) {
  const double w = 1.3;
  wg_system *s = make_tnf(w, -0.7, 0.4, 2.5, 0.6, -1.1, 0.2, 0.5, 0);
  check_nf(s, w, -0.7, 0.4, "y -> y + 2.5 x^2, moving equilibrium", 1e-8);
  wg_system_free(s);
  s = make_tnf(w, 0.5, 1.0, -4.0, 0.0, 0.0, 0.0, 0.0, 0);
  check_nf(s, w, 0.5, 1.0, "y -> y - 4 x^2, subcritical", 1e-8);
  wg_system_free(s);
}

/* ---- 3: a curved center manifold. Parameters: mu, w, a, b, s, g ---- */

static wg_status f_cm(wg_system *s, double t, const double *X, double *dx, wg_err *e) {
  (void)t, (void)e;
  const double *p = s->p;
  double F[2];
  nf_F(p, X[0], X[1], F);
  dx[0] = F[0] + p[4] * X[0] * X[2];
  dx[1] = F[1];
  dx[2] = -p[5] * X[2] + X[0] * X[0];
  return WG_OK;
}

static void test_center_manifold(void) {
  wg_err err;
  const double w = 0.9, a = -0.2, b = 0.35, sg = 1.5, g = 0.8;
  wg_system *s = wg_system_new(3, "curved center manifold", &err);
  s->f = f_cm;
  const char *nm[6] = {"mu", "w", "a", "b", "s", "g"};
  double v[6] = {0.0, w, a, b, sg, g};
  for (int i = 0; i < 6; i++) wg_system_add_param(s, nm[i], v[i]);
  wg_hopf *h = wg_hopf_new(3, &err);
  wg_nform *nf = wg_nform_new(3, &err);
  h->p = 0.0, h->omega = w;
  h->x[0] = h->x[1] = h->x[2] = 0.0;
  WG_CHECK_STATUS(wg_nform_hopf(s, 0, h, nf, &err), WG_OK);
  double complex c1 = 2.0 * CMPLX(a, b) + sg / (2 * g) + sg / (4.0 * CMPLX(g, 2 * w));
  fprintf(stderr, "  center manifold: c1 = %.14g%+.14gi (exact %.14g%+.14gi; cubic part "
          "%.6g%+.6gi), h11 = (%.3g, %.3g, %.10g)\n", creal(nf->c1), cimag(nf->c1), creal(c1),
          cimag(c1), creal(nf->c1_cubic), cimag(nf->c1_cubic), nf->h11[0], nf->h11[1],
          nf->h11[2]);
  WG_CHECK_CNEAR(nf->c1, c1, 1e-8);
  WG_CHECK_CNEAR(nf->c1_cubic, 2.0 * CMPLX(a, b), 1e-8);
  WG_CHECK_NEAR(nf->h11[2], 1.0 / g, 1e-8);
  WG_CHECK_CNEAR(nf->h20[2], 1.0 / CMPLX(g, 2 * w), 1e-8);
  WG_CHECK_CNEAR(nf->dlambda, 1.0, 1e-8);
  /* Re c1 = -0.4 + 0.9375 + 0.0453: subcritical although the cubic part is supercritical */
  WG_CHECK_INT(nf->kind, WG_NFORM_SUBCRITICAL);
  wg_nform_free(nf);
  wg_hopf_free(h);
  wg_system_free(s);
}

/* ---- 4: the Lee airfoil ---- */

static double complex crit_eig(wg_system *s, int iU, double U, double omega) {
  wg_err err;
  int n = s->nx;
  double x[8] = {0}, J[64];
  wg_system_set_param(s, iU, U, &err);
  wg_system_jac(s, 0.0, x, J, &err);
  double wr[8], wi[8], vl[1], vr[1];
  if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', n, J, n, wr, wi, vl, 1, vr, 1) != 0) return NAN;
  double complex ev[8];
  for (int i = 0; i < n; i++) ev[i] = CMPLX(wr[i], wi[i]);
  int best = 0;
  for (int i = 1; i < n; i++)
    if (cabs(ev[i] - I * omega) < cabs(ev[best] - I * omega)) best = i;
  return ev[best];
}

static void test_lee(void) {
  wg_err err;
  wg_model *m = wg_test_lee_model(&err);
  WG_CHECK(m != NULL);
  if (!m) return;
  wg_nl *cub = wg_test_cubic_alpha(80.0, &err);
  const wg_nl *el[1] = {cub};
  wg_system *s = wg_system_model(m, 1, el, 6.0, 1.0, 0.0, &err);
  WG_CHECK(s != NULL);
  if (!s) return;
  int iU = wg_system_param_index(s, "U");
  wg_hopf *h = wg_hopf_new(8, &err);
  wg_nform *nf = wg_nform_new(8, &err);
  double z[8] = {0};
  WG_CHECK_STATUS(wg_hopf_locate(s, iU, z, 6.0, 0.0, h, &err), WG_OK);
  wg_status st = wg_nform_hopf(s, iU, h, nf, &err);
  WG_CHECK_STATUS(st, WG_OK);
  if (st != WG_OK) fprintf(stderr, "  lee: %s\n", err.msg);
  double dU = 5e-6 * h->p; /* lambda(U) bends sharply: a short step (see the log) */
  double complex dl = (crit_eig(s, iU, h->p + dU, h->omega) - crit_eig(s, iU, h->p - dU, h->omega)) / (2 * dU);
  double complex dl2 = (crit_eig(s, iU, h->p + 2 * dU, h->omega) - crit_eig(s, iU, h->p - 2 * dU, h->omega)) / (4 * dU);
  dl = (4.0 * dl - dl2) / 3.0; /* Richardson: fourth order */
  fprintf(stderr, "  lee: U*_L = %.10g, omega = %.10g, l1 = %.8g (equil.c before: -0.565654), "
          "c1 = %.8g%+.8gi (err %.2g), dlambda = %.10g%+.10gi (eigenvalue differences "
          "%.10g%+.10gi), Re lambda = %.2g\n", nf->p_c, nf->omega, nf->l1, creal(nf->c1),
          cimag(nf->c1), nf->c1_err, creal(nf->dlambda), cimag(nf->dlambda), creal(dl),
          cimag(dl), nf->re_lambda);
  WG_CHECK_NEAR(nf->l1, -0.565654, 1e-4 * 0.565654);
  WG_CHECK_NEAR(nf->l1, h->l1, 1e-12);
  WG_CHECK_CNEAR(nf->dlambda, dl, 1e-8 * cabs(dl));
  WG_CHECK(creal(nf->dlambda) > 0);
  WG_CHECK_INT(nf->kind, WG_NFORM_SUPERCRITICAL);
  WG_CHECK(fabs(nf->re_lambda) < 1e-9);
  WG_CHECK(nf->c1_err < 1e-6 * cabs(nf->c1));
  wg_nform_free(nf);
  wg_hopf_free(h);
  wg_system_free(s);
  wg_nl_free(cub);
  wg_model_free(m);
}

/* ---- 5: bad inputs ---- */

static void test_bad(void) {
  wg_err err;
  WG_CHECK(wg_nform_new(1, &err) == NULL);
  WG_CHECK_MSG(&err, "at least 2 states");
  wg_system *s = make_tnf(1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1);
  wg_hopf *h = wg_hopf_new(2, &err);
  wg_nform *nf = wg_nform_new(2, &err), *nf3 = wg_nform_new(3, &err);
  h->p = 0.0, h->omega = -1.0, h->x[0] = h->x[1] = 0.0;
  WG_CHECK_STATUS(wg_nform_hopf(s, 0, h, nf, &err), WG_EARG);
  h->omega = 1.0;
  WG_CHECK_STATUS(wg_nform_hopf(s, 42, h, nf, &err), WG_ERANGE);
  WG_CHECK_STATUS(wg_nform_hopf(s, 0, h, nf3, &err), WG_EDIM);
  WG_CHECK_STATUS(wg_nform_lco(nf, 0.1, NULL, NULL, NULL, &err), WG_EARG); /* not computed */
  WG_CHECK_MSG(&err, "not been computed");
  /* a linear system: c1 = 0 exactly, degenerate, no cycle predicted */
  wg_system_set_param(s, P_A, 0.0, &err);
  WG_CHECK_STATUS(wg_nform_hopf(s, 0, h, nf, &err), WG_OK);
  WG_CHECK_INT(nf->kind, WG_NFORM_DEGENERATE);
  WG_CHECK_STATUS(wg_nform_lco(nf, 0.1, NULL, NULL, NULL, &err), WG_EARG);
  WG_CHECK_MSG(&err, "degenerate");
  WG_CHECK(strcmp(wg_nform_kind_name(WG_NFORM_SUBCRITICAL), "subcritical") == 0);
  wg_nform_free(nf);
  wg_nform_free(nf3);
  wg_hopf_free(h);
  wg_system_free(s);
}

/* ---- 6: the quintic normal form (f only). Parameters: mu, w, a, b, c, d, k ---- */

static wg_status f_q5(wg_system *s, double t, const double *X, double *dx, wg_err *e) {
  (void)t, (void)e;
  const double *p = s->p;
  double x = X[0], y = X[1] - p[6] * X[0] * X[0], r2 = x * x + y * y, r4 = r2 * r2;
  double F0 = p[0] * x - p[1] * y + (p[2] * x - p[3] * y) * r2 + (p[4] * x - p[5] * y) * r4;
  double F1 = p[1] * x + p[0] * y + (p[3] * x + p[2] * y) * r2 + (p[5] * x + p[4] * y) * r4;
  dx[0] = F0;
  dx[1] = F1 + 2.0 * p[6] * x * F0;
  return WG_OK;
}

static void check_q5(double w, double a, double b, double c, double d, double k) {
  wg_err err;
  wg_system *s = wg_system_new(2, "quintic hopf normal form", &err);
  s->f = f_q5;
  const char *nm[7] = {"mu", "w", "a", "b", "c", "d", "k"};
  double v[7] = {0.0, w, a, b, c, d, k};
  for (int i = 0; i < 7; i++) wg_system_add_param(s, nm[i], v[i]);
  wg_hopf *h = wg_hopf_new(2, &err);
  wg_nform *nf = wg_nform_new(2, &err);
  h->p = 0.0, h->omega = w, h->x[0] = 1e-3, h->x[1] = 0.0;
  WG_CHECK_STATUS(wg_nform_hopf(s, 0, h, nf, &err), WG_OK);
  WG_CHECK_INT(nf->has5, 1);
  WG_CHECK_CNEAR(nf->c1, 2.0 * CMPLX(a, b), 1e-8);
  WG_CHECK_CNEAR(nf->d2lambda, 0.0, 1e-6);
  if (k == 0.0) {
    WG_CHECK_CNEAR(nf->c2, 4.0 * CMPLX(c, d), 1e-7);
    WG_CHECK_CNEAR(nf->dc1, 0.0, 1e-6);
    for (int i = 0; i < 2; i++) {
      WG_CHECK(cabs(nf->h20[i]) + fabs(nf->h11[i]) + cabs(nf->h30[i]) + cabs(nf->h21[i]) < 1e-8);
      WG_CHECK(cabs(nf->h40[i]) + cabs(nf->h31[i]) + fabs(nf->h22[i]) < 1e-6);
      WG_CHECK(cabs(nf->dq[i]) < 1e-8);
    }
  }
  double worst3 = 0, worst5 = 0;
  for (int m = 1; m <= 3; m++) {
    double mu = (a < 0 ? 0.01 : -0.01) * m;
    /* the exact cycle */
    double R2 = -2.0 * mu / (a + copysign(sqrt(a * a - 4.0 * c * mu), a)), R = sqrt(R2);
    double vmax = -INFINITY, vmin = INFINITY;
    for (int j = 0; j < 200000; j++) {
      double th = 2.0 * 3.14159265358979323846 * j / 200000.0;
      double vv = R * sin(th) + k * R2 * cos(th) * cos(th);
      vmax = fmax(vmax, vv), vmin = fmin(vmin, vv);
    }
    double ex[2] = {R, 0.5 * (vmax - vmin)}, r, om, amp[2], amp3[2];
    WG_CHECK_STATUS(wg_nform_cycle(nf, mu, &r, &om, amp, &err), WG_OK);
    WG_CHECK_STATUS(wg_nform_lco(nf, mu, NULL, NULL, amp3, &err), WG_OK);
    for (int i = 0; i < 2; i++) {
      worst5 = fmax(worst5, fabs(amp[i] / ex[i] - 1));
      worst3 = fmax(worst3, fabs(amp3[i] / ex[i] - 1));
      /* relative O(R^4) left (the terms of order 5 of the map), leading order O(R^2) */
      WG_CHECK(fabs(amp[i] / ex[i] - 1) < 2.0 * (1.0 + fabs(k)) * R2 * R2);
    }
    if (k == 0.0) {
      WG_CHECK_NEAR(r * r, R2 / 2.0, 1e-9);
      WG_CHECK_NEAR(om, w + b * R2 + d * R2 * R2, 1e-9);
    } else {
      WG_CHECK_NEAR(om, w + b * R2 + d * R2 * R2, 1e-6 * R2);
    }
    WG_CHECK_STATUS(wg_nform_cycle(nf, -mu, &r, &om, amp, &err), WG_ERANGE);
  }
  fprintf(stderr, "  quintic normal form (k = %g): c2 = %.10g%+.10gi (exact w/o k: %g%+gi, est. "
          "err %.2g); cycle amplitude errors: fifth order %.2e, leading %.2e\n", k,
          creal(nf->c2), cimag(nf->c2), 4 * c, 4 * d, nf->c2_err, worst5, worst3);
  WG_CHECK(worst5 < 0.05 * worst3);
  wg_nform_free(nf);
  wg_hopf_free(h);
  wg_system_free(s);
}

static void test_fifth(void) {
  check_q5(1.4, -1.0, 0.3, 0.6, -0.4, 0.0);
  check_q5(1.4, -1.0, 0.3, 0.6, -0.4, 1.5);
  check_q5(0.9, 0.7, -0.2, -2.0, 0.5, -0.8); /* subcritical, with its fold */
}

int main(void) {
  test_normal_form();
  test_transformed();
  test_center_manifold();
  test_lee();
  test_bad();
  test_fifth();
  return wg_test_report("test_nform");
}
