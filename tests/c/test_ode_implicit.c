/* NEWMARK, HLMS, HLMS_PC (engine/ode/implicit.c) and CVODE_BDF / CVODE_ADAMS (engine/ode/cvode.c)
 * through the public stepper (wg_ode_new / init / advance), against closed forms:
 *
 *  - observed order 2 (slope of log error vs log h, halving h four times, 2 +- 0.2) for
 *    Newmark (beta 1/4, gamma 1/2), HLMS and HLMS_PC on the damped linear oscillator with its
 *    exact solution (Newmark's with an extra first-order state z' = -c z + eta, whose exact
 *    solution is a convolution in closed form, so the trapezoidal z path is covered too);
 *  - Newmark's average-acceleration method is the trapezoidal rule on (eta, v): on the
 *    undamped oscillator it is a rotation of y = v + i omega eta by exactly
 *    theta = 2 atan(omega h / 2) per step, so amplitude (energy) is conserved and the period
 *    is T_num = 2 pi h / theta (period elongation ~ (omega h)^2 / 12); both checked, and
 *    omega h = 100 on a stiff oscillator stays bounded (unconditional stability);
 *  - Newton with the chain-rule Jacobian solves a linear step in one iteration: on a linear
 *    system with two-way coupling between eta and z, every step costs exactly 2 f evaluations
 *    (the correction and the convergence check), which a wrong Jacobian block would break;
 *  - HLMS and HLMS_PC against a direct evaluation of Zhang et al. 2012 Eq. (7) and Eq. (10) (Heun
 *    first step) on a forced linear system with Alin = A, so the load r is the forcing;
 *  - CVODE BDF and Adams on a 4x4 linear system x' = Q B Q^T x (B two damped rotations, Q a
 *    rotation) against Q exp(B t) Q^T x0 in closed form; a stiff system with eigenvalues -1
 *    and -1e4, where BDF takes far fewer steps than the explicit stability limit allows and
 *    uses the Jacobian; restart and truncate paths;
 *  - off-grid dense output, a truncated last step and a run advanced in uneven pieces stay
 *    within twice the grid error of the fixed-step methods;
 *  - events through the driver (truncate + restart of every method) on
 *    eta'' = -eta - D sign(eta), whose crossing times are known in closed form;
 *  - errors: Newmark on a first-order system, CVODE on the finite-time blow-up y' = y^2,
 *    y(0) = 1 (blows up at t = 1) reported with the time reached. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../engine/ode/ode_impl.h"
#include "wagner/ode.h"
#include "wg_test.h"

static const double PI = 3.14159265358979323846;

/* ---- a linear system with optional forcing: f = A x + g(t), g_i = F_i sin(W t) ---------- */

typedef struct lin_sys {
  int nx;
  double A[36], Al[36]; /* up to 6 states */
  double F[6], W;
} lin_sys;

static wg_status lin_f(wg_system *s, double t, const double *x, double *dx, wg_err *err) {
  (void)err;
  const lin_sys *L = s->impl;
  for (int i = 0; i < L->nx; i++) {
    double v = L->F[i] * sin(L->W * t);
    for (int j = 0; j < L->nx; j++) v += L->A[i + L->nx * j] * x[j];
    dx[i] = v;
  }
  return WG_OK;
}

static wg_status lin_jac(wg_system *s, double t, const double *x, double *J, wg_err *err) {
  (void)t, (void)x, (void)err;
  const lin_sys *L = s->impl;
  memcpy(J, L->A, (size_t)(L->nx * L->nx) * sizeof *J);
  return WG_OK;
}

/* A system owning a copy of A (row-major input, for readability); Alin = A when alin. */
static wg_system *make_lin(int nx, int n2, const double *Arow, int alin, const double *F, double W) {
  wg_err err;
  wg_system *s = wg_system_new(nx, "linear test system", &err);
  lin_sys *L = calloc(1, sizeof *L);
  if (s == NULL || L == NULL) abort();
  L->nx = nx;
  for (int i = 0; i < nx; i++)
    for (int j = 0; j < nx; j++) L->A[i + nx * j] = Arow[nx * i + j];
  memcpy(L->Al, L->A, sizeof L->A);
  if (F != NULL) memcpy(L->F, F, (size_t)nx * sizeof *F);
  L->W = W;
  s->impl = L;
  s->free_impl = free;
  s->n2 = n2;
  s->f = lin_f;
  s->jac = lin_jac;
  if (alin) s->Alin = L->Al;
  return s;
}

/* Integrates from (0, x0) to t1 with method m, step h (fixed-step) or rtol/atol; the final
 * state in x. Returns the status; stats copied to *st when not NULL. */
static wg_status run(wg_system *s, wg_ode_method m, double h, double rtol, double atol,
                     const double *x0, double t1, double *x, wg_ode_stats *st, wg_err *err) {
  wg_ode_opts op;
  wg_ode_opts_default(&op);
  op.method = m;
  op.h = h;
  op.rtol = rtol;
  op.atol = atol;
  wg_ode *o = wg_ode_new(s, &op, err);
  if (o == NULL) return err->status;
  wg_status r = wg_ode_init(o, 0.0, x0, err);
  if (r == WG_OK) r = wg_ode_advance(o, t1, NULL, err);
  memcpy(x, wg_ode_state(o), (size_t)s->nx * sizeof *x);
  if (st != NULL) *st = *wg_ode_get_stats(o);
  wg_ode_free(o);
  return r;
}

static double maxdiff(const double *a, const double *b, int n) {
  double d = 0;
  for (int i = 0; i < n; i++) d = fmax(d, fabs(a[i] - b[i]));
  return d;
}

/* ---- damped oscillator eta'' + 2 zeta w eta' + w^2 eta = 0, eta(0) = 1, eta'(0) = 0, with
 * z' = -c z + eta, z(0) = z0 (nx = 3) ----------------------------------------------------- */

static const double OW = 2.0, OZ = 0.1, OC = 0.7, OZ0 = 0.5;

/* eta = Re(K e^{lam t}), lam = -alpha + i wd, K = 1 - i alpha / wd; v = Re(K lam e^{lam t});
 * z = e^{-c t} z0 + Re(K (e^{lam t} - e^{-c t}) / (lam + c)). */
static void osc_exact(double t, double *x) {
  double al = OZ * OW, wd = OW * sqrt(1 - OZ * OZ);
  double complex lam = -al + I * wd, K = 1 - I * al / wd, e = cexp(lam * t);
  x[0] = creal(K * e);
  x[1] = creal(K * lam * e);
  x[2] = exp(-OC * t) * OZ0 + creal(K * (e - exp(-OC * t)) / (lam + OC));
}

static wg_system *make_osc(int nx, int split) {
  double A3[9] = {0, 1, 0, -OW * OW, -2 * OZ * OW, 0, 1, 0, -OC};
  double A2[4] = {0, 1, -OW * OW, -2 * OZ * OW};
  wg_system *s = make_lin(nx, 1, nx == 3 ? A3 : A2, 0, NULL, 0);
  if (split) {
    /* Alin = the undamped oscillator, so the damping is the load r = f - Alin x */
    lin_sys *L = s->impl;
    L->Al[nx * 1 + 1] = 0.0;
    s->Alin = L->Al;
  }
  return s;
}

static void test_order(wg_ode_method m, int nx, int split, const char *label) {
  wg_system *s = make_osc(nx, split);
  double x0[3] = {1, 0, OZ0}, x[3], xe[3], e[5], T = 4.0;
  osc_exact(T, xe);
  wg_err err;
  for (int k = 0; k < 5; k++) {
    double h = 0.04 / pow(2, k);
    WG_CHECK_STATUS(run(s, m, h, 1e-12, 1e-14, x0, T, x, NULL, &err), WG_OK);
    e[k] = maxdiff(x, xe, nx);
  }
  fprintf(stderr, "%-22s errors at t=4 (h = 0.04 / 2^k):", label);
  for (int k = 0; k < 5; k++) fprintf(stderr, " %.3e", e[k]);
  fprintf(stderr, "\n%-22s observed orders:", "");
  for (int k = 0; k < 4; k++) {
    double p = log2(e[k] / e[k + 1]);
    fprintf(stderr, " %.3f", p);
    WG_CHECK_NEAR(p, 2.0, 0.2);
  }
  fprintf(stderr, "\n");
  wg_system_free(s);
}

/* ---- Newmark: stability, energy and period on the undamped oscillator -------------------- */

static void test_newmark_period(void) {
  double w = 2 * PI; /* T = 1 */
  double Arow[4] = {0, 1, -w * w, 0};
  wg_system *s = make_lin(2, 1, Arow, 0, NULL, 0);
  double x0[2] = {1, 0};
  wg_err err;
  double rel[2];
  for (int k = 0; k < 2; k++) {
    double h = 0.05 / (1 + k);
    long N = 400 * (1 + k);
    wg_ode_opts op;
    wg_ode_opts_default(&op);
    op.method = WG_ODE_NEWMARK;
    op.h = h;
    op.rtol = 1e-12;
    op.atol = 1e-14;
    wg_ode *o = wg_ode_new(s, &op, &err);
    wg_traj *tr = wg_traj_new(2, &err);
    WG_CHECK(o != NULL && tr != NULL);
    if (o == NULL || tr == NULL) return;
    WG_CHECK_STATUS(wg_ode_init(o, 0, x0, &err), WG_OK);
    WG_CHECK_STATUS(wg_ode_advance(o, N * h, tr, &err), WG_OK);
    WG_CHECK_INT(tr->n, N + 1); /* t0 and every step */
    /* y = v + i w eta rotates by theta per step: accumulate arg(y_{n+1} / y_n) */
    double complex yp = x0[1] + I * w * x0[0];
    double phase = 0, amp = 0;
    for (long n = 1; n < tr->n; n++) {
      double complex y = tr->x[2 * n + 1] + I * w * tr->x[2 * n];
      phase += carg(y / yp);
      amp = fmax(amp, fabs(cabs(y) / w - 1.0));
      yp = y;
    }
    double theta = phase / (double)N, wnum = theta / h, wcl = 2 * atan(w * h / 2) / h;
    double Tnum = 2 * PI / wnum, Tcl = PI * h / atan(w * h / 2);
    rel[k] = (Tnum - 1.0) / 1.0;
    fprintf(stderr, "newmark period h=%.3f: T_num = %.12f, closed form %.12f, elongation %.5f"
            " ((wh)^2/12 = %.5f), max |amplitude - 1| = %.2e\n",
            h, Tnum, Tcl, rel[k], w * w * h * h / 12, amp);
    WG_CHECK_NEAR(wnum, wcl, 1e-10 * wcl);
    WG_CHECK_NEAR(Tnum, Tcl, 1e-10);
    WG_CHECK_NEAR(rel[k], w * w * h * h / 12, 0.05 * w * w * h * h / 12);
    WG_CHECK(amp < 1e-11);
    wg_traj_free(tr);
    wg_ode_free(o);
  }
  /* O(h^2) period error: halving h divides it by ~4 */
  WG_CHECK_NEAR(rel[0] / rel[1], 4.0, 0.1);
  wg_system_free(s);

  /* stiff: w = 1000, h = 0.1 (w h = 100), 2000 steps: explicit methods would explode; the
   * average-acceleration method keeps the energy 1/2 (v^2 + w^2 eta^2) */
  double ws = 1000;
  double As[4] = {0, 1, -ws * ws, 0};
  s = make_lin(2, 1, As, 0, NULL, 0);
  double x[2];
  WG_CHECK_STATUS(run(s, WG_ODE_NEWMARK, 0.1, 1e-12, 1e-14, x0, 200.0, x, NULL, &err), WG_OK);
  double E0 = 0.5 * ws * ws, E = 0.5 * (x[1] * x[1] + ws * ws * x[0] * x[0]);
  fprintf(stderr, "newmark stiff w h = 100, 2000 steps: E/E0 - 1 = %.2e, eta = %.6f\n",
          E / E0 - 1, x[0]);
  WG_CHECK(isfinite(E) && fabs(E / E0 - 1) < 1e-9);
  wg_system_free(s);
}

/* Newton on a linear system with two-way eta-z coupling: one correction, one check. */
static void test_newmark_newton(void) {
  /* x = (eta1, eta2, v1, v2, z): eta'' = -K eta - C v + k z, z' = -c z + eta1 - eta2 */
  double A[25] = {0, 0, 1, 0, 0,            /* */
                  0, 0, 0, 1, 0,            /* */
                  -4, 1, -0.1, 0.05, 0.8,   /* */
                  1, -9, 0.02, -0.3, -0.5,  /* */
                  1, -1, 0, 0, -2};
  wg_system *s = make_lin(5, 2, A, 0, NULL, 0);
  double x0[5] = {1, -0.5, 0, 0.3, 0.2}, x[5];
  wg_err err;
  long nf0 = s->nfev, nj0 = s->njev;
  wg_ode_stats st;
  WG_CHECK_STATUS(run(s, WG_ODE_NEWMARK, 0.01, 1e-10, 1e-12, x0, 1.0, x, &st, &err), WG_OK);
  long nf = s->nfev - nf0, nj = s->njev - nj0;
  fprintf(stderr, "newmark on a coupled linear system, 100 steps: %ld f evaluations, %ld "
          "Jacobians, %ld LU, steps %ld\n", nf, nj, st.lu, st.steps);
  WG_CHECK_INT(st.steps, 100);
  WG_CHECK_INT(nf, 1 + 2 * 100); /* restart's f(t0), then 2 per step */
  WG_CHECK_INT(nj, 100);
  WG_CHECK_INT(st.lu, 100);
  WG_CHECK(isfinite(x[0]));
  wg_system_free(s);
}

/* Dense output, truncate and advancing in pieces for the fixed-step methods, on the damped
 * oscillator (with the z state for Newmark): off-grid outputs, a truncated last step and a
 * run advanced in uneven pieces (short steps at each piece's end, HLMS variable-step history)
 * stay within a small multiple of the grid error of the plain run. */
static void test_fixed_dense_truncate(wg_ode_method m, int nx, const char *label) {
  wg_system *s = make_osc(nx, m == WG_ODE_HLMS_PC);
  double x0[3] = {1, 0, OZ0}, xe[3], h = 0.01, T = 4.0;
  wg_err err;
  /* the grid error: max over every step of the plain run */
  wg_ode_opts op;
  wg_ode_opts_default(&op);
  op.method = m;
  op.h = h;
  op.rtol = 1e-12;
  op.atol = 1e-14;
  wg_ode *o = wg_ode_new(s, &op, &err);
  wg_traj *tr = wg_traj_new(nx, &err);
  WG_CHECK(o != NULL && tr != NULL);
  if (o == NULL || tr == NULL) return;
  WG_CHECK_STATUS(wg_ode_init(o, 0, x0, &err), WG_OK);
  WG_CHECK_STATUS(wg_ode_advance(o, T, tr, &err), WG_OK);
  double egrid = 0;
  for (long k = 0; k < tr->n; k++) {
    osc_exact(tr->t[k], xe);
    egrid = fmax(egrid, maxdiff(&tr->x[(size_t)nx * k], xe, nx));
  }
  wg_traj_free(tr);
  wg_ode_free(o);
  enum { NT = 41 };
  double tout[NT];
  for (int k = 0; k < NT; k++) tout[k] = 0.0037 + 0.0987 * k; /* off the grid */
  op.tout = tout;
  op.ntout = NT;
  o = wg_ode_new(s, &op, &err);
  tr = wg_traj_new(nx, &err);
  WG_CHECK(o != NULL && tr != NULL);
  if (o == NULL || tr == NULL) return;
  WG_CHECK_STATUS(wg_ode_init(o, 0, x0, &err), WG_OK);
  WG_CHECK_STATUS(wg_ode_advance(o, T, tr, &err), WG_OK);
  WG_CHECK_INT(tr->n, NT);
  double edense = 0;
  for (long k = 0; k < tr->n; k++) {
    osc_exact(tr->t[k], xe);
    edense = fmax(edense, maxdiff(&tr->x[(size_t)nx * k], xe, nx));
  }
  /* truncate the last step at 40 % of it: the state is the restep's */
  double te = o->told + 0.4 * (o->t - o->told);
  WG_CHECK_STATUS(o->m->truncate(o, te, &err), WG_OK);
  osc_exact(te, xe);
  double etrunc = maxdiff(o->x, xe, nx);
  WG_CHECK_NEAR(wg_ode_time(o), te, 0);
  wg_traj_free(tr);
  wg_ode_free(o);
  /* in uneven pieces: 0.333, 0.666, ... */
  op.tout = NULL;
  op.ntout = 0;
  o = wg_ode_new(s, &op, &err);
  WG_CHECK(o != NULL);
  if (o == NULL) return;
  WG_CHECK_STATUS(wg_ode_init(o, 0, x0, &err), WG_OK);
  for (int k = 1; k <= 12; k++) WG_CHECK_STATUS(wg_ode_advance(o, k * T / 12, NULL, &err), WG_OK);
  osc_exact(T, xe);
  double epieces = maxdiff(wg_ode_state(o), xe, nx);
  WG_CHECK_NEAR(wg_ode_time(o), T, 0);
  wg_ode_free(o);
  fprintf(stderr, "%-22s h = 0.01: grid error %.2e, off-grid dense %.2e, truncated step %.2e,"
          " in 12 pieces %.2e\n", label, egrid, edense, etrunc, epieces);
  WG_CHECK(edense < 2 * egrid);
  WG_CHECK(etrunc < 2 * egrid);
  WG_CHECK(epieces < 2 * egrid);
  wg_system_free(s);
}

/* ---- HLMS / HLMS_PC against Zhang et al. 2012 Eq. (7) and Eq. (10) evaluated directly ------------- */

static void mv2(const double *Arow, const double *x, double *y) {
  y[0] = Arow[0] * x[0] + Arow[1] * x[1];
  y[1] = Arow[2] * x[0] + Arow[3] * x[1];
}

static void test_hlms_formulas(void) {
  double Arow[4] = {0, 1, -4, -0.4}, F[2] = {0, 1.5}, W = 1.3, h = 0.1;
  wg_system *s = make_lin(2, 1, Arow, 1, F, W); /* Alin = A: r = g(t) = F sin(W t) */
  enum { NS = 6 };
  double x0[2] = {1, -0.5};
  wg_err err;
  for (int pc = 0; pc < 2; pc++) {
    wg_ode_opts op;
    wg_ode_opts_default(&op);
    op.method = pc ? WG_ODE_HLMS_PC : WG_ODE_HLMS;
    op.h = h;
    wg_ode *o = wg_ode_new(s, &op, &err);
    wg_traj *tr = wg_traj_new(2, &err);
    WG_CHECK(o != NULL && tr != NULL);
    if (o == NULL || tr == NULL) return;
    WG_CHECK_STATUS(wg_ode_init(o, 0, x0, &err), WG_OK);
    WG_CHECK_STATUS(wg_ode_advance(o, NS * h, tr, &err), WG_OK);
    WG_CHECK_INT(tr->n, NS + 1); /* t0 and every step */
    /* reference: x[n] with Heun first, then Eq. 7 (AB2 on f) or Eq. 10 */
    double X[NS + 1][2], g[NS + 1][2];
    for (int n = 0; n <= NS; n++) {
      g[n][0] = F[0] * sin(W * n * h);
      g[n][1] = F[1] * sin(W * n * h);
    }
    memcpy(X[0], x0, sizeof x0);
    double k1[2], k2[2], xe[2];
    mv2(Arow, X[0], k1);
    k1[0] += g[0][0], k1[1] += g[0][1];
    for (int i = 0; i < 2; i++) xe[i] = X[0][i] + h * k1[i];
    mv2(Arow, xe, k2);
    k2[0] += g[1][0], k2[1] += g[1][1];
    for (int i = 0; i < 2; i++) X[1][i] = X[0][i] + h / 2 * (k1[i] + k2[i]);
    for (int n = 1; n < NS; n++) {
      double d[2], Ad[2], Axn[2], Axp[2], xp[2];
      for (int i = 0; i < 2; i++) d[i] = 3 * X[n][i] - X[n - 1][i];
      mv2(Arow, d, Ad);
      for (int i = 0; i < 2; i++)
        xp[i] = X[n][i] + h / 2 * Ad[i] + h / 2 * (3 * g[n][i] - g[n - 1][i]);
      if (!pc) {
        memcpy(X[n + 1], xp, sizeof xp); /* Eq. 7 */
      } else {
        mv2(Arow, X[n], Axn);
        mv2(Arow, xp, Axp);
        for (int i = 0; i < 2; i++)
          X[n + 1][i] = X[n][i] + h / 2 * (Axn[i] + Axp[i]) + h / 2 * (3 * g[n][i] - g[n - 1][i]);
      }
    }
    double dmax = 0;
    for (int n = 1; n <= NS; n++) {
      dmax = fmax(dmax, maxdiff(&tr->x[2 * n], X[n], 2));
      WG_CHECK_NEAR(tr->t[n], n * h, 1e-15);
    }
    fprintf(stderr, "%s vs Eq. (%s) evaluated directly, %d steps: max diff %.2e\n",
            pc ? "hlms_pc" : "hlms", pc ? "10" : "7", NS, dmax);
    WG_CHECK(dmax < 1e-14);
    /* the schemes differ (the linear part is really corrected): */
    if (pc) {
      double Y[2];
      WG_CHECK_STATUS(run(s, WG_ODE_HLMS, h, 1e-6, 1e-9, x0, NS * h, Y, NULL, &err), WG_OK);
      fprintf(stderr, "hlms_pc - hlms after %d steps: %.3e\n", NS, maxdiff(Y, X[NS], 2));
      WG_CHECK(maxdiff(Y, X[NS], 2) > 1e-4);
    }
    wg_traj_free(tr);
    wg_ode_free(o);
  }
  wg_system_free(s);
}

/* ---- CVODE ------------------------------------------------------------------------------- */

/* x' = Q B Q^T x, B = diag of the blocks [[-s1, w1], [-w1, -s1]], [[-s2, w2], [-w2, -s2]],
 * Q a rotation in the (1, 3) and (2, 4) planes: x(t) = Q exp(B t) Q^T x0, exp of a block
 * e^{-s t} [[cos wt, sin wt], [-sin wt, cos wt]]. */
static const double S1 = 0.5, W1 = 2.0, S2 = 0.3, W2 = 3.0, QC = 0.8, QS = 0.6;

static void qmul(int transpose, const double *x, double *y) {
  double s = transpose ? -QS : QS; /* Q = [[c, 0, -s, 0], [0, c, 0, -s], [s, 0, c, 0], [0, s, 0, c]] */
  y[0] = QC * x[0] - s * x[2];
  y[1] = QC * x[1] - s * x[3];
  y[2] = s * x[0] + QC * x[2];
  y[3] = s * x[1] + QC * x[3];
}

static void rot_exact(double t, const double *x0, double *x) {
  double u[4], v[4];
  qmul(1, x0, u);
  double e1 = exp(-S1 * t), e2 = exp(-S2 * t);
  v[0] = e1 * (cos(W1 * t) * u[0] + sin(W1 * t) * u[1]);
  v[1] = e1 * (-sin(W1 * t) * u[0] + cos(W1 * t) * u[1]);
  v[2] = e2 * (cos(W2 * t) * u[2] + sin(W2 * t) * u[3]);
  v[3] = e2 * (-sin(W2 * t) * u[2] + cos(W2 * t) * u[3]);
  qmul(0, v, x);
}

static wg_system *make_rot(void) {
  /* A = Q B Q^T column by column: A e_j */
  double Arow[16];
  for (int j = 0; j < 4; j++) {
    double e[4] = {0, 0, 0, 0}, u[4], v[4], a[4];
    e[j] = 1;
    qmul(1, e, u);
    v[0] = -S1 * u[0] + W1 * u[1];
    v[1] = -W1 * u[0] - S1 * u[1];
    v[2] = -S2 * u[2] + W2 * u[3];
    v[3] = -W2 * u[2] - S2 * u[3];
    qmul(0, v, a);
    for (int i = 0; i < 4; i++) Arow[4 * i + j] = a[i];
  }
  return make_lin(4, 0, Arow, 0, NULL, 0);
}

static void test_cvode_linear(wg_ode_method m, const char *label) {
  wg_system *s = make_rot();
  double x0[4] = {1, 0, -0.5, 0.25}, xe[4], rtol = 1e-7, atol = 1e-12;
  enum { NT = 101 };
  double tout[NT];
  for (int k = 0; k < NT; k++) tout[k] = 0.05 * k;
  wg_ode_opts op;
  wg_ode_opts_default(&op);
  op.method = m;
  op.rtol = rtol;
  op.atol = atol;
  op.tout = tout;
  op.ntout = NT;
  wg_err err;
  wg_ode *o = wg_ode_new(s, &op, &err);
  wg_traj *tr = wg_traj_new(4, &err);
  WG_CHECK(o != NULL && tr != NULL);
  if (o == NULL || tr == NULL) {
    fprintf(stderr, "%s: %s\n", label, err.msg);
    return;
  }
  long nj0 = s->njev;
  WG_CHECK_STATUS(wg_ode_init(o, 0, x0, &err), WG_OK);
  WG_CHECK_STATUS(wg_ode_advance(o, 5.0, tr, &err), WG_OK);
  WG_CHECK_INT(tr->n, NT);
  /* |x| <= |x0| = 1.146: the error relative to the solution's scale */
  double emax = 0;
  for (long k = 0; k < tr->n; k++) {
    rot_exact(tr->t[k], x0, xe);
    emax = fmax(emax, maxdiff(&tr->x[4 * k], xe, 4));
  }
  const wg_ode_stats *st = wg_ode_get_stats(o);
  fprintf(stderr, "%-12s linear 4x4 to t=5, rtol %g: max error on 101 dense outputs %.2e "
          "(%.1f rtol), %ld steps, %ld rejected, %ld f, %ld Jacobians, %ld LU\n",
          label, rtol, emax, emax / rtol, st->steps, st->rejected, st->fevals,
          s->njev - nj0, st->lu);
  /* BDF's global error on lightly damped oscillations accumulates over the cycles (measured
   * 8.7 rtol here, and the same growth with SUNDIALS' own dense solver), so it gets 20 rtol */
  double lim = (m == WG_ODE_CVODE_BDF ? 20 : 10) * rtol;
  WG_CHECK(emax < lim);
  WG_CHECK(s->njev - nj0 > 0);
  WG_CHECK(st->lu > 0);

  /* truncate inside the last step, then continue: CVODE restarts from (te, x(te)) */
  WG_CHECK_STATUS(wg_ode_advance(o, 6.0, NULL, &err), WG_OK);
  double te = 0.5 * (o->told + o->t);
  WG_CHECK_STATUS(o->m->truncate(o, te, &err), WG_OK);
  rot_exact(te, x0, xe);
  WG_CHECK_NEAR(o->t, te, 0);
  WG_CHECK(maxdiff(o->x, xe, 4) < lim);
  WG_CHECK_STATUS(wg_ode_advance(o, 7.0, NULL, &err), WG_OK);
  rot_exact(7.0, x0, xe);
  fprintf(stderr, "%-12s after truncate at %.4f and on to 7: error %.2e\n", label, te,
          maxdiff(wg_ode_state(o), xe, 4));
  WG_CHECK_NEAR(wg_ode_time(o), 7.0, 0);
  WG_CHECK(maxdiff(wg_ode_state(o), xe, 4) < lim);
  /* restart (wg_ode_init) at the exact state at 14 and go on */
  WG_CHECK_STATUS(wg_ode_init(o, 7.0, xe, &err), WG_OK);
  WG_CHECK_STATUS(wg_ode_advance(o, 8.0, NULL, &err), WG_OK);
  rot_exact(8.0, x0, xe);
  WG_CHECK(maxdiff(wg_ode_state(o), xe, 4) < lim);
  wg_traj_free(tr);
  wg_ode_free(o);
  wg_system_free(s);
}

/* x' = A x, A = V diag(-1, -1e4) V^{-1} with V = [[1, 1], [0, 1]] (non-normal, so a transposed
 * Jacobian would show): A = [[-1, 1 - 1e4], [0, -1e4]]; x0 = (2, 1) = V (1, 1) gives
 * x = e^{-t} (1, 0) + e^{-1e4 t} (1, 1). */
static void test_cvode_stiff(void) {
  double l2 = -1e4;
  double Arow[4] = {-1, 1 + l2, 0, l2};
  wg_system *s = make_lin(2, 0, Arow, 0, NULL, 0);
  double x0[2] = {2, 1}, x[2], T = 10, rtol = 1e-6, atol = 1e-10;
  double xe[2] = {exp(-T) + exp(l2 * T), exp(l2 * T)};
  wg_err err;
  wg_ode_stats st;
  long nj0 = s->njev;
  WG_CHECK_STATUS(run(s, WG_ODE_CVODE_BDF, 0, rtol, atol, x0, T, x, &st, &err), WG_OK);
  /* an explicit Runge-Kutta method is stable only for h |lambda| <~ 3 (DOPRI5: 3.3), so it
   * needs at least T * 1e4 / 3.3 ~ 30000 steps whatever the tolerance */
  double explicit_min = T * 1e4 / 3.3;
  fprintf(stderr, "cvode_bdf stiff (-1, -1e4) to t=10: %ld steps (explicit >= %.0f), %ld "
          "Jacobians, %ld LU, %ld Newton failures, error %.2e (|x| = %.2e)\n",
          st.steps, explicit_min, s->njev - nj0, st.lu, st.newton_fails, maxdiff(x, xe, 2), fabs(xe[0]));
  WG_CHECK(st.steps > 0 && st.steps * 50 < explicit_min);
  WG_CHECK(st.newton_fails * 10 < st.steps); /* the Jacobian is right: Newton converges */
  WG_CHECK(s->njev - nj0 > 0);
  WG_CHECK(maxdiff(x, xe, 2) < 100 * (rtol * fabs(xe[0]) + atol));
  wg_system_free(s);
}

/* y' = y^2, y(0) = 1: y = 1 / (1 - t) blows up at t = 1. */
static wg_status blow_f(wg_system *s, double t, const double *x, double *dx, wg_err *err) {
  (void)s, (void)t, (void)err;
  dx[0] = x[0] * x[0];
  return WG_OK;
}
static wg_status blow_jac(wg_system *s, double t, const double *x, double *J, wg_err *err) {
  (void)s, (void)t, (void)err;
  J[0] = 2 * x[0];
  return WG_OK;
}

static void test_errors(void) {
  wg_err err;
  /* Newmark needs the second-order structure */
  double Arow[4] = {0, 1, -1, 0};
  wg_system *s = make_lin(2, 0, Arow, 0, NULL, 0);
  wg_ode_opts op;
  wg_ode_opts_default(&op);
  op.method = WG_ODE_NEWMARK;
  op.h = 0.1;
  wg_err_clear(&err);
  wg_ode *o = wg_ode_new(s, &op, &err);
  WG_CHECK(o == NULL);
  WG_CHECK_INT(err.status, WG_EARG);
  WG_CHECK_MSG(&err, "newmark needs a second-order system");
  fprintf(stderr, "newmark on n2 = 0: %s\n", err.msg);
  wg_ode_free(o);
  wg_system_free(s);

  /* CVODE on a finite-time blow-up */
  s = wg_system_new(1, "blow-up", &err);
  s->f = blow_f;
  s->jac = blow_jac;
  for (int k = 0; k < 2; k++) {
    wg_ode_method m = k == 0 ? WG_ODE_CVODE_BDF : WG_ODE_CVODE_ADAMS;
    double x0[1] = {1}, x[1];
    wg_err_clear(&err);
    wg_status r = run(s, m, 0, 1e-6, 1e-9, x0, 2.0, x, NULL, &err);
    fprintf(stderr, "%s on y' = y^2 to t = 2: %s: %s\n", wg_ode_method_name(m),
            wg_status_name(r), err.msg);
    WG_CHECK(r != WG_OK);
    const char *p = strstr(err.msg, "t = ");
    WG_CHECK(p != NULL);
    if (p != NULL) {
      double tf = strtod(p + 4, NULL);
      WG_CHECK(tf > 0.99 && tf <= 1.0 + 1e-6);
    }
    WG_CHECK_MSG(&err, wg_ode_method_name(m));
  }
  wg_system_free(s);
}

/* ---- events through the driver: truncate and restart of each method ---------------------
 * eta'' = -eta - D sign(eta) (a restoring force with a dry-friction-like jump), g = eta.
 * From (1, 0): eta = -D + (1 + D) cos t crosses 0 at t1 = acos(D / (1 + D)) with velocity
 * v1 = -(1 + D) sin t1; then eta = D (1 - cos s) + v1 sin s (s = t - t1) is 0 again at
 * tan(s / 2) = -v1 / D: t2 = t1 + 2 atan(-v1 / D). */
static const double FD = 0.3;

static wg_status sgn_f(wg_system *s, double t, const double *x, double *dx, wg_err *err) {
  (void)t, (void)err;
  int side = s->use_modes ? s->mode[0] : (x[0] >= 0 ? 1 : -1);
  dx[0] = x[1];
  dx[1] = -x[0] - FD * side;
  return WG_OK;
}
static wg_status sgn_jac(wg_system *s, double t, const double *x, double *J, wg_err *err) {
  (void)s, (void)t, (void)x, (void)err;
  J[0] = 0, J[1] = -1, J[2] = 1, J[3] = 0;
  return WG_OK;
}
static wg_status sgn_sw(wg_system *s, double t, const double *x, double *g, wg_err *err) {
  (void)s, (void)t, (void)err;
  g[0] = x[0];
  return WG_OK;
}

static void test_events(wg_ode_method m, double h, double rtol, double tol) {
  wg_err err;
  static int mode[1];
  wg_system *s = wg_system_new(2, "signum oscillator", &err);
  s->n2 = 1;
  s->nsw = 1;
  s->mode = mode;
  s->f = sgn_f;
  s->jac = sgn_jac;
  s->sw = sgn_sw;
  double t1 = acos(FD / (1 + FD)), v1 = -(1 + FD) * sin(t1), t2 = t1 + 2 * atan(-v1 / FD);
  wg_ode_opts op;
  wg_ode_opts_default(&op);
  op.method = m;
  op.h = h;
  op.rtol = rtol;
  op.atol = rtol * 1e-3;
  wg_ode *o = wg_ode_new(s, &op, &err);
  wg_traj *tr = wg_traj_new(2, &err);
  WG_CHECK(o != NULL && tr != NULL);
  if (o == NULL || tr == NULL) return;
  double x0[2] = {1, 0};
  WG_CHECK_STATUS(wg_ode_init(o, 0, x0, &err), WG_OK);
  WG_CHECK_STATUS(wg_ode_advance(o, 4.5, tr, &err), WG_OK);
  WG_CHECK_INT(tr->nev, 2);
  if (tr->nev == 2) {
    fprintf(stderr, "%-12s events at %.10f (exact %.10f, dir %+d), %.10f (exact %.10f, dir %+d)"
            "\n", wg_ode_method_name(m), tr->ev[0].t, t1, tr->ev[0].dir, tr->ev[1].t, t2,
            tr->ev[1].dir);
    WG_CHECK_NEAR(tr->ev[0].t, t1, tol);
    WG_CHECK_NEAR(tr->ev[1].t, t2, tol);
    WG_CHECK_INT(tr->ev[0].dir, -1);
    WG_CHECK_INT(tr->ev[1].dir, +1);
    WG_CHECK_NEAR(tr->ex[1], v1, 10 * tol); /* the velocity at the first event */
  }
  wg_traj_free(tr);
  wg_ode_free(o);
  s->mode = NULL;
  wg_system_free(s);
}

int main(void) {
  test_order(WG_ODE_NEWMARK, 3, 0, "newmark (z state)");
  test_order(WG_ODE_NEWMARK, 2, 0, "newmark");
  test_order(WG_ODE_HLMS, 2, 0, "hlms");
  test_order(WG_ODE_HLMS_PC, 2, 0, "hlms_pc (Alin = 0)");
  test_order(WG_ODE_HLMS_PC, 2, 1, "hlms_pc (Alin split)");
  test_newmark_period();
  test_newmark_newton();
  test_hlms_formulas();
  test_fixed_dense_truncate(WG_ODE_NEWMARK, 3, "newmark (z state)");
  test_fixed_dense_truncate(WG_ODE_HLMS, 2, "hlms");
  test_fixed_dense_truncate(WG_ODE_HLMS_PC, 2, "hlms_pc (Alin split)");
  test_cvode_linear(WG_ODE_CVODE_BDF, "cvode_bdf");
  test_cvode_linear(WG_ODE_CVODE_ADAMS, "cvode_adams");
  test_cvode_stiff();
  test_events(WG_ODE_NEWMARK, 1e-3, 1e-10, 1e-5);
  test_events(WG_ODE_HLMS, 1e-3, 1e-6, 1e-5);
  test_events(WG_ODE_HLMS_PC, 1e-3, 1e-6, 1e-5);
  test_events(WG_ODE_CVODE_BDF, 0, 1e-9, 1e-6);
  test_events(WG_ODE_CVODE_ADAMS, 0, 1e-9, 1e-6);
  test_errors();
  return wg_test_report("test_ode_implicit");
}
