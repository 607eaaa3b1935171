/* Load solvers, the section structure on aerodynamic time, the Eq. (10) coupling and the
 * recursive RBF network (wagner/rom.h). Independent references: Theodorsen's frequency-domain
 * loads with Jones' C(k); the Lee airfoil's flutter speed from the eigenvalues of the
 * continuous Wagner model (U*_L = 6.285092, tests/regression/lee_linear_spec.lua); a known
 * nonlinear ARX system. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>

#include "wagner/couple.h"
#include "wagner/rom.h"
#include "wagner/section.h"
#include "wg_test.h"

#define PI 3.14159265358979323846
static const double A1 = 0.165, B1 = 0.0455, A2 = 0.335, B2 = 0.3; /* Jones */

static double complex jones_C(double k) {
  double complex ik = I * k;
  return 1.0 - A1 * ik / (ik + B1) - A2 * ik / (ik + B2);
}

/* Harmonic motion q = Re(qbar e^{iks}) through the Wagner load solver; after the transient the
 * loads must be Re(Fbar e^{iks}) with Theodorsen's Fbar (Jones' C). */
static void test_wagner_harmonic(void) {
  double a = -0.5, k = 0.2, ds = 2.0 * PI / k / 400.0;
  for (int dof = 0; dof < 2; dof++) {
    double complex qb[2] = {dof == 0 ? 0.1 : 0.0, dof == 1 ? 0.05 : 0.0};
    double complex C = jones_C(k), ik = I * k;
    double complex w = ik * qb[0] + qb[1] + (0.5 - a) * ik * qb[1];
    double complex acc0 = -k * k * qb[0], acc1 = -k * k * qb[1];
    double complex Cl = PI * (acc0 + ik * qb[1] - a * acc1) + 2.0 * PI * C * w;
    double complex Cm = 0.5 * PI * (a * acc0 - (0.5 - a) * ik * qb[1] - (0.125 + a * a) * acc1) +
                        PI * (a + 0.5) * C * w;
    wg_loads_wagner wl;
    wg_loads ld;
    wg_err err;
    WG_CHECK_STATUS(wg_loads_wagner_init(&wl, &ld, a, A1, B1, A2, B2, ds, &err), WG_OK);
    double q0[2] = {creal(qb[0]), creal(qb[1])};
    ld.reset(ld.ctx, q0, &err);
    long n = 400L * 60; /* 60 cycles: exp(-b1 s) has decayed to 1e-7 */
    double emax = 0.0, fmax_ = 0.0;
    for (long j = 0; j <= n; j++) {
      double s = (double)j * ds;
      double complex e = cexp(I * k * s);
      double q[2] = {creal(qb[0] * e), creal(qb[1] * e)};
      double qd[2] = {creal(ik * qb[0] * e), creal(ik * qb[1] * e)};
      double f[2];
      ld.step(ld.ctx, q, qd, f, &err);
      if (j > n - 400) {
        emax = fmax(emax, fmax(fabs(f[0] - creal(Cl * e)), fabs(f[1] - creal(Cm * e))));
        fmax_ = fmax(fmax_, fabs(creal(Cl * e)));
      }
    }
    /* second-order differences at 400 steps per cycle: relative error ~ (k ds)^2 ~ 2.5e-4 */
    WG_CHECK(emax <= 1e-3 * fmax_);
    if (!(emax <= 1e-3 * fmax_)) fprintf(stderr, "dof %d: max error %g of %g\n", dof, emax, fmax_);
  }
}

/* The Lee section (wagner/section.h) with mu = 100, a = -0.5, x_alpha = 0.25, r_alpha = 0.5,
 * omega_ratio = 0.2, b = 1: the nondimensional structure of the coupling */
static wg_model *lee_section(double mu, double a, double xa, wg_err *err) {
  wg_section_params p;
  wg_section_defaults(&p);
  p.mu = mu, p.a = a, p.x_alpha = xa, p.r_alpha = 0.5, p.omega_ratio = 0.2;
  return wg_section_new(&p, err);
}

/* growth rate per unit s of alpha in a coupled free response (log of successive maxima) */
static double growth_rate(const wg_model *m, double vstar, double ds, long nsteps) {
  wg_err err;
  double Td[4], Pd[4];
  wg_mat T, P;
  wg_mat_init(&T, 2, 2, WG_REAL, Td);
  wg_mat_init(&P, 2, 2, WG_REAL, Pd);
  if (wg_block_section_maps(2, m->bref, &T, &P, &err) != WG_OK) return NAN;
  wg_loads_wagner wl;
  wg_loads ld;
  wg_loads_wagner_init(&wl, &ld, -0.5, A1, B1, A2, B2, ds, &err);
  wg_aero_block blk = {&ld, &T, &P};
  wg_coupled *c = wg_coupled_new(m, 0, NULL, &blk, vstar, 1.0, &err);
  if (c == NULL) return NAN;
  double x0[4] = {0.0, 0.01, 0.0, 0.0};
  double *X = malloc(sizeof(double) * 4 * (size_t)(nsteps + 1));
  long done;
  wg_status st = wg_coupled_run(c, x0, nsteps, X, NULL, &done, NULL, NULL, &err);
  wg_coupled_free(c);
  if (st != WG_OK) {
    free(X);
    return NAN;
  }
  /* maxima of alpha in the second half; least-squares slope of log(max) against s */
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int np = 0;
  for (long k = nsteps / 2; k < nsteps; k++) {
    double am = X[4 * (k - 1) + 1], a0 = X[4 * k + 1], ap = X[4 * (k + 1) + 1];
    if (a0 > am && a0 >= ap && a0 > 0) {
      double s = (double)k * ds, y = log(a0);
      sx += s, sy += y, sxx += s * s, sxy += s * y, np++;
    }
  }
  free(X);
  if (np < 3) return NAN;
  return (np * sxy - sx * sy) / (np * sxx - sx * sx);
}

static void test_lee_flutter(void) {
  wg_err err;
  wg_model *m = lee_section(100.0, -0.5, 0.25, &err);
  WG_CHECK(m != NULL);
  if (m == NULL) return;
  double ds = 0.25;
  long nsteps = 16000;
  double lo = 6.0, hi = 6.6;
  double glo = growth_rate(m, lo, ds, nsteps), ghi = growth_rate(m, hi, ds, nsteps);
  WG_CHECK(glo < 0 && ghi > 0);
  for (int it = 0; it < 30 && hi - lo > 1e-5; it++) {
    double mid = 0.5 * (lo + hi);
    if (growth_rate(m, mid, ds, nsteps) > 0) hi = mid;
    else lo = mid;
  }
  wg_model_free(m);
  /* the continuous system's flutter speed, from its eigenvalues; the discrete scheme at about
   * 260 steps per cycle is second-order accurate: 1e-3 relative covers it with margin */
  fprintf(stderr, "coupled Wagner section flutters at V* = %.6f (continuous 6.285092)\n", 0.5 * (lo + hi));
  WG_CHECK_NEAR(0.5 * (lo + hi), 6.285092, 6.285092 * 1e-3);
}

static void test_coupler_checks(void) {
  wg_err err;
  double Td[4], Pd[4];
  wg_mat T, P, T3;
  wg_mat_init(&T, 2, 2, WG_REAL, Td);
  wg_mat_init(&P, 2, 2, WG_REAL, Pd);
  wg_mat_init(&T3, 2, 1, WG_REAL, Td);
  WG_CHECK_STATUS(wg_block_section_maps(2, 1.0, &T, &P, &err), WG_OK);
  WG_CHECK_STATUS(wg_block_section_maps(2, -1.0, &T, &P, &err), WG_EARG);
  WG_CHECK_MSG(&err, "semi-chord");
  WG_CHECK_STATUS(wg_block_section_maps(2, 1.0, &T, &P, &err), WG_OK);
  wg_loads_wagner wl;
  wg_loads ld;
  wg_loads_wagner_init(&wl, &ld, 0.0, A1, B1, A2, B2, 0.1, &err);
  /* in the vacuum-like limit (huge mu) the structure alone: omega_h, omega_alpha on s = V* tau */
  wg_model *m = lee_section(1e300, 0.0, 0.0, &err);
  WG_CHECK(m != NULL);
  if (m == NULL) return;
  wg_aero_block blk = {&ld, &T, &P};
  WG_CHECK(wg_coupled_new(m, 0, NULL, &blk, -1.0, 1.0, &err) == NULL);
  WG_CHECK_MSG(&err, "speed V");
  wg_aero_block bad = {&ld, &T3, &P};
  WG_CHECK(wg_coupled_new(m, 0, NULL, &bad, 4.0, 1.0, &err) == NULL);
  WG_CHECK_MSG(&err, "motion map must be 2x2");
  wg_coupled *c = wg_coupled_new(m, 0, NULL, &blk, 4.0, 1.0, &err);
  WG_CHECK(c != NULL);
  if (c != NULL) {
    const wg_mat *A, *B, *N;
    wg_coupled_matrices(c, &A, &B, &N);
    WG_CHECK_NEAR(WG_AT(A, 2, 0), -0.04 / 16.0, 1e-15);
    WG_CHECK_NEAR(WG_AT(A, 3, 1), -1.0 / 16.0, 1e-15);
    WG_CHECK_NEAR(WG_AT(A, 0, 2), 1.0, 0.0);
    wg_coupled_free(c);
  }
  /* an element with internal states is refused */
  wg_nl *bw = wg_nl_new(WG_NL_BOUCWEN, 2, &err);
  bw->a[1] = 1.0, bw->bw_k = 1.0;
  const wg_nl *els[1] = {bw};
  WG_CHECK(wg_coupled_new(m, 1, els, &blk, 4.0, 1.0, &err) == NULL);
  WG_CHECK_STATUS(err.status, WG_EUNSUPPORTED);
  wg_nl_free(bw);
  wg_model_free(m);
}

/* A relative cubic spring on alpha through the element path equals the same force written by
 * hand as an extra load: the coupled Lee section (Wagner loads, beta = 3) against the raw march
 * (wg_couple_run) of the same matrices with the spring added to the loads by a wrapping solver. */
typedef struct spring_loads {
  wg_loads *inner;
  double beta, c; /* c = K_aa / (rho b^2 / 2 * 4 b^2) converts the moment into a C_m */
} spring_loads;
static wg_status sl_reset(void *ctx, const double *q0, wg_err *err) {
  spring_loads *s = ctx;
  return s->inner->reset(s->inner->ctx, q0, err);
}
static wg_status sl_step(void *ctx, const double *q, const double *qd, double *f, wg_err *err) {
  spring_loads *s = ctx;
  wg_status st = s->inner->step(s->inner->ctx, q, qd, f, err);
  f[1] -= s->c * s->beta * q[1] * q[1] * q[1];
  return st;
}

static void test_cubic_element(void) {
  wg_err err;
  wg_model *m = lee_section(100.0, -0.5, 0.25, &err);
  if (m == NULL) return;
  double Td[4], Pd[4];
  wg_mat T, P;
  wg_mat_init(&T, 2, 2, WG_REAL, Td);
  wg_mat_init(&P, 2, 2, WG_REAL, Pd);
  wg_block_section_maps(2, 1.0, &T, &P, &err);
  double V = 6.6, ds = 0.25, beta = 3.0;
  long ns = 4000;
  wg_loads_wagner w1, w2;
  wg_loads l1, l2;
  wg_loads_wagner_init(&w1, &l1, -0.5, A1, B1, A2, B2, ds, &err);
  wg_loads_wagner_init(&w2, &l2, -0.5, A1, B1, A2, B2, ds, &err);
  wg_nl *cub = wg_nl_new(WG_NL_POLY, 2, &err);
  cub->a[1] = 1.0, cub->order = 3, cub->k[3] = beta, cub->relative = 1;
  const wg_nl *els[1] = {cub};
  wg_aero_block blk = {&l1, &T, &P};
  wg_coupled *c = wg_coupled_new(m, 1, els, &blk, V, 1.0, &err);
  WG_CHECK(c != NULL);
  wg_aero_block blk0 = {&l2, &T, &P};
  wg_coupled *c0 = wg_coupled_new(m, 0, NULL, &blk0, V, 1.0, &err);
  double *X1 = malloc(sizeof(double) * 4 * (size_t)(ns + 1)), *X2 = malloc(sizeof(double) * 4 * (size_t)(ns + 1));
  double x0[4] = {0.0, 0.2, 0.0, 0.0};
  long done;
  if (c != NULL && c0 != NULL) {
    WG_CHECK_STATUS(wg_coupled_run(c, x0, ns, X1, NULL, &done, NULL, NULL, &err), WG_OK);
    const wg_mat *A, *B, *N;
    wg_coupled_matrices(c0, &A, &B, &N);
    /* K_aa = pi mu r_a^2 (b = 1, rho = 1, omega_alpha = 1): the spring moment as a C_m is
     * -beta K_aa alpha^3 / (rho V^2 b^2 / 2 * 4 b^2) */
    spring_loads sl = {&l2, beta, PI * 100.0 * 0.25 / (2.0 * V * V)};
    wg_loads ls = {2, 2, ds, &sl, sl_reset, sl_step};
    WG_CHECK_STATUS(wg_couple_run(A, B, &ls, x0, ns, X2, NULL, &done, NULL, NULL, &err), WG_OK);
    double e = 0.0, amax = 0.0;
    for (long k = 0; k <= ns; k++) e = fmax(e, fabs(X1[4 * k + 1] - X2[4 * k + 1])), amax = fmax(amax, fabs(X2[4 * k + 1]));
    WG_CHECK(e <= 1e-12 * amax);
    WG_CHECK(amax > 0.05); /* the spring limits the growth above flutter: an oscillation remains */
  }
  free(X1), free(X2);
  wg_coupled_free(c), wg_coupled_free(c0);
  wg_nl_free(cub);
  wg_model_free(m);
}

/* A known nonlinear ARX system y_k = 0.5 y_{k-1} - 0.2 y_{k-2} + tanh(u_k) - 0.3 u_{k-1}^2 */
static double arx_true(double y1, double y2, double u0, double u1) {
  return 0.5 * y1 - 0.2 * y2 + tanh(u0) - 0.3 * u1 * u1;
}

static void make_record(long N, unsigned seed, double *u, double *y) {
  srand(seed);
  double lev = 0.0;
  for (long k = 0; k < N; k++) {
    if (k % 7 == 0) lev = 2.0 * ((double)rand() / RAND_MAX) - 1.0; /* multilevel input */
    u[k] = lev;
  }
  y[0] = y[1] = 0.0;
  for (long k = 2; k < N; k++) y[k] = arx_true(y[k - 1], y[k - 2], u[k], u[k - 1]);
}

static void test_narx(void) {
  wg_err err;
  long N = 600;
  double *u = malloc(sizeof(double) * N * 4), *y = u + N, *uv = y + N, *yv = uv + N;
  make_record(N, 3, u, y);
  make_record(N, 11, uv, yv);
  wg_mat U, Y, Uv, Yv;
  wg_mat_init(&U, (int)N, 1, WG_REAL, u);
  wg_mat_init(&Y, (int)N, 1, WG_REAL, y);
  wg_mat_init(&Uv, (int)N, 1, WG_REAL, uv);
  wg_mat_init(&Yv, (int)N, 1, WG_REAL, yv);
  /* regressor layout */
  double xd[5 * 5], td[5];
  wg_mat X, T;
  wg_mat_init(&X, 5, 5, WG_REAL, xd);
  wg_mat_init(&T, 5, 1, WG_REAL, td);
  wg_mat U7, Y7;
  wg_mat_init(&U7, 7, 1, WG_REAL, u);
  wg_mat_init(&Y7, 7, 1, WG_REAL, y);
  /* row 0 is k = 2: u2, u1, y1, y0, so 1 + 1 + 2 = 4 columns: a 5x5 X is refused */
  WG_CHECK_STATUS(wg_narx_regressors(&U7, &Y7, 1, 3, &X, &T, &err), WG_EDIM);
  wg_mat X4;
  wg_mat_init(&X4, 5, 4, WG_REAL, xd);
  WG_CHECK_STATUS(wg_narx_regressors(&U7, &Y7, 1, 2, &X4, &T, &err), WG_OK);
  WG_CHECK(WG_AT(&X4, 0, 0) == u[2] && WG_AT(&X4, 0, 1) == u[1] && WG_AT(&X4, 0, 2) == y[1] &&
           WG_AT(&X4, 0, 3) == y[0] && WG_AT(&T, 0, 0) == y[2]);

  wg_rbf_opts o;
  wg_rbf_opts_default(&o);
  /* The seed's spread d_max / sqrt(2 m) is far too narrow for a free run off the training
   * record (relative error 0.98 here: docs/methods/rbf-roms.md); a spread of 2 in normalised
   * units generalises (8e-4 at lambda 1e-10, 4e-3 at 1e-6). */
  o.sigma = 2.0;
  o.lambda = 1e-8;
  const wg_mat *Us[1] = {&U}, *Ys[1] = {&Y};
  wg_narx *r = NULL;
  WG_CHECK_STATUS(wg_narx_train(&r, 1, Us, Ys, 1, 2, 1.0, 0, 0, &o, &err), WG_OK);
  if (r == NULL) {
    fprintf(stderr, "%s\n", err.msg);
    free(u);
    return;
  }
  double pd[600];
  wg_mat Yp;
  wg_mat_init(&Yp, (int)N, 1, WG_REAL, pd);
  WG_CHECK_STATUS(wg_narx_predict(r, &Uv, &Yv, 0, &Yp, &err), WG_OK);
  double e2 = 0, s2 = 0;
  for (long k = 2; k < N; k++) e2 += (pd[k] - yv[k]) * (pd[k] - yv[k]), s2 += yv[k] * yv[k];
  /* free run on a held-out record: the true system is smooth and the training input covers
   * the same range; 5% relative RMS is a loose bound on what the network must achieve */
  fprintf(stderr, "NARX free-run relative RMS error on held-out data: %.3g\n", sqrt(e2 / s2));
  WG_CHECK(sqrt(e2 / s2) < 0.05);

  /* the load-solver face gives the same free run */
  wg_narx_run *run = NULL;
  wg_loads ld;
  WG_CHECK_STATUS(wg_narx_run_new(r, &run, &ld, &err), WG_OK);
  double q0 = 0.0;
  ld.reset(ld.ctx, &q0, &err);
  WG_CHECK(wg_narx_run_converged(run));
  /* from rest the steady output of the true system at u = 0 is 0 */
  double f, qd = 0.0;
  ld.step(ld.ctx, &q0, &qd, &f, &err);
  WG_CHECK_NEAR(f, 0.0, 0.02);
  wg_narx_run_free(run);
  wg_narx_free(r);

  /* bad arguments */
  WG_CHECK_STATUS(wg_narx_train(&r, 1, Us, Ys, -1, 2, 1.0, 0, 0, &o, &err), WG_EARG);
  WG_CHECK_MSG(&err, "m must be");
  WG_CHECK_STATUS(wg_narx_train(&r, 1, Us, Ys, 1, 2, 0.0, 0, 0, &o, &err), WG_EARG);
  WG_CHECK_MSG(&err, "ds");
  u[5] = NAN;
  WG_CHECK(wg_narx_train(&r, 1, Us, Ys, 1, 2, 1.0, 0, 0, &o, &err) != WG_OK);
  WG_CHECK(r == NULL);
  free(u);
}

int main(void) {
  test_wagner_harmonic();
  test_coupler_checks();
  test_cubic_element();
  test_lee_flutter();
  test_narx();
  return wg_test_report("test_rom");
}
