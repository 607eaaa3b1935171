/* Incremental numerical continuation (engine/cont/inc.c, Dimitriadis 2008 Sec. III) against
 * independent answers.
 *
 *  1. The Hopf normal form in polar form r' = g(r^2) r, theta' = w + b r^2, with
 *     g = mu + c3 r^2 + c5 r^4, whose cycles are known in closed form: r^2 = rho* with
 *     g(rho*) = 0, period 2 pi / (w + b rho*), nontrivial multiplier exp(2 rho* g'(rho*) T) and
 *     the integral of div f over a period = 2 rho* g'(rho*) T (= log of the multiplier).
 *     Supercritical (c3 = -1, c5 = 0): from the exact cycle at mu = 0.2 to mu = 0.6, natural
 *     steps; the errors of amplitude, period and multiplier against sqrt(mu), 2 pi/(w + b mu),
 *     exp(-2 mu T) for m = 50, 100, 200, 400 must fall at the first order of the forward
 *     differences (observed order in [0.8, 1.2]), with the step's own O(dmu) error far below.
 *     The same with pseudo-arclength steps and a scaled parameter (Sec. VI.B), and from
 *     (x0, T0) through the sampling integration.
 *  2. The fold of the subcritical form (c3 = +1, c5 = -1: mu = rho^2 - rho, fold at rho = 1/2,
 *     mu = -1/4): pseudo-arclength INC goes round it from the stable outer branch to the
 *     unstable inner one, marks LP near mu = -1/4 and the change of stability there, and lands
 *     on mu = -0.16 at rho = 0.2.
 *  3. The Lee airfoil (Dimitriadis 2008 Sec. V) with cubic pitch stiffness beta = 80: the LCO at
 *     U / U_L = 1.2 obtained by integrating to convergence (DOP853 with a Poincare section),
 *     INC to 1.6 U_L against a converged integration there (LCO extraction of lco.h): the
 *     relative error of the pitch amplitude and of the period falls as m grows (the trend of
 *     seed Figs. 9-10).
 *  4. Bad input. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wagner/cont.h"
#include "wagner/lco.h"
#include "wagner/mat.h"
#include "wagner/nl.h"
#include "wagner/ode.h"
#include "wagner/section.h"
#include "wg_lee.h"
#include "wg_test.h"

static const double PI = 3.14159265358979323846;

/* ---- the normal form ------------------------------------------------------------------ */
/* parameters: 0 mu, 1 w, 2 b, 3 c3, 4 c5 */
static wg_status nf_f(wg_system *s, double t, const double *x, double *dx, wg_err *e) {
  (void)t, (void)e;
  const double *p = s->p;
  double rho = x[0] * x[0] + x[1] * x[1];
  double g = p[0] + p[3] * rho + p[4] * rho * rho, W = p[1] + p[2] * rho;
  dx[0] = g * x[0] - W * x[1];
  dx[1] = W * x[0] + g * x[1];
  return WG_OK;
}
static wg_status nf_jac(wg_system *s, double t, const double *x, double *J, wg_err *e) {
  (void)t, (void)e;
  const double *p = s->p;
  double X = x[0], Y = x[1], rho = X * X + Y * Y;
  double g = p[0] + p[3] * rho + p[4] * rho * rho, gp = p[3] + 2 * p[4] * rho;
  double W = p[1] + p[2] * rho, b = p[2];
  J[0] = g + 2 * X * X * gp - 2 * X * Y * b; /* df1/dx */
  J[1] = W + 2 * X * X * b + 2 * X * Y * gp; /* df2/dx */
  J[2] = 2 * X * Y * gp - W - 2 * Y * Y * b; /* df1/dy */
  J[3] = 2 * X * Y * b + g + 2 * Y * Y * gp; /* df2/dy */
  return WG_OK;
}
static wg_status nf_dfdp(wg_system *s, double t, const double *x, int ip, double *out,
                         wg_err *e) {
  if (ip != 0) return wg_system_dfdp_fd(s, t, x, ip, out, e);
  out[0] = x[0], out[1] = x[1];
  return WG_OK;
}
static wg_system *nf_new(double mu, double w, double b, double c3, double c5) {
  wg_err e;
  wg_system *s = wg_system_new(2, "hopf normal form", &e);
  if (!s) return NULL;
  s->f = nf_f, s->jac = nf_jac, s->dfdp = nf_dfdp;
  wg_system_add_param(s, "mu", mu);
  wg_system_add_param(s, "w", w);
  wg_system_add_param(s, "b", b);
  wg_system_add_param(s, "c3", c3);
  wg_system_add_param(s, "c5", c5);
  return s;
}
/* the exact cycle at rho = r^2 sampled at m points */
static double *nf_orbit(double rho, double W, int m) {
  double *X = malloc((size_t)m * 2 * sizeof *X);
  for (int j = 0; j < m; j++) {
    double th = 2 * PI * j / m;
    X[2 * j] = sqrt(rho) * cos(th), X[2 * j + 1] = sqrt(rho) * sin(th);
  }
  (void)W;
  return X;
}

/* monitor: the last point's Poincare integral, growth and the radius error of every point */
typedef struct mon {
  double div, growth, rad_err, rho_ref;
  long calls;
} mon;
static void monitor(void *ud, const wg_inc_info *in) {
  mon *M = ud;
  M->calls++;
  M->div = in->div_integral, M->growth = in->growth;
  if (M->rho_ref > 0) {
    double e = 0;
    for (int j = 0; j < in->m; j++) {
      double x = in->orbit[2 * j], y = in->orbit[2 * j + 1];
      e = fmax(e, fabs(sqrt(x * x + y * y) - sqrt(M->rho_ref)));
    }
    M->rad_err = e;
  }
}

/* the nontrivial multiplier: the one farther from 1 */
static double complex nontrivial(const wg_branch *b, long k) {
  double complex a = b->mu[k * 2], c = b->mu[k * 2 + 1];
  return cabs(a - 1) > cabs(c - 1) ? a : c;
}

static void test_supercritical(void) {
  const double mu0 = 0.2, mu1 = 0.6, w = 1.0, bb = 0.5;
  const int ms[4] = {50, 100, 200, 400};
  double ea[4], eT[4], emu[4], ediv[4];
  double Tex = 2 * PI / (w + bb * mu1), aex = sqrt(mu1);
  double muex = exp(-2 * mu1 * Tex);
  for (int q = 0; q < 4; q++) {
    int m = ms[q];
    wg_system *s = nf_new(mu0, w, bb, -1.0, 0.0);
    double *X = nf_orbit(mu0, w + bb * mu0, m);
    wg_cont_opts o;
    wg_cont_opts_default(&o);
    o.natural = 1, o.ds = 1e-3, o.pmax = mu1, o.max_steps = 10000;
    wg_inc_opts io;
    wg_inc_opts_default(&io);
    mon M = {0};
    M.rho_ref = mu1;
    io.monitor = monitor, io.monitor_ud = &M;
    wg_branch *b = NULL;
    wg_err err;
    WG_CHECK_STATUS(wg_cont_inc_orbit(s, m, X, 2 * PI / (w + bb * mu0), &io, &o, &b, &err),
                    WG_OK);
    if (!b) {
      free(X), wg_system_free(s);
      continue;
    }
    long k = b->n - 1;
    WG_CHECK_INT(b->n, 401);
    WG_CHECK_INT(b->label[0], WG_LB_EP);
    WG_CHECK_INT(b->label[k], WG_LB_EP);
    WG_CHECK_NEAR(b->p[k], mu1, 1e-15);
    WG_CHECK_NEAR(s->p[0], mu1, 1e-15);
    WG_CHECK_INT(b->iters[k], 0);
    WG_CHECK_INT(M.calls, b->n);
    double amp = 0.5 * (b->xmax[k * 2] - b->xmin[k * 2]);
    ea[q] = fabs(amp - aex) / aex;
    eT[q] = fabs(b->T[k] - Tex) / Tex;
    emu[q] = b->mu_err[k];
    ediv[q] = fabs(M.div - (-2 * mu1 * Tex)) / (2 * mu1 * Tex);
    fprintf(stderr,
            "  supercritical m = %3d: amp %.8f (exact %.8f, rel err %.3e), max radius err %.3e, "
            "T %.8f (exact %.8f, rel err %.3e)\n"
            "    multipliers %.6f, %.6f (exact 1, %.6f), mu_err %.3e, stable %d; "
            "Eq. 41 integral %.6f (exact %.6f), Eq. 45 growth %.4f\n",
            m, amp, aex, ea[q], M.rad_err, b->T[k], Tex, eT[q], creal(b->mu[2 * k]),
            creal(b->mu[2 * k + 1]), muex, b->mu_err[k], b->stable[k], M.div, -2 * mu1 * Tex,
            M.growth);
    /* the Euler product's trivial multiplier is off by ~13/m: undecided at m = 50 */
    WG_CHECK_INT(b->stable[k], m >= 100 ? 1 : -1);
    /* the nontrivial multiplier is tiny; its relative error stays below 6 % (its Euler error
       and the orbit's partly cancel, so it has no clean order) */
    WG_CHECK_NEAR(cabs(nontrivial(b, k)) / muex, 1.0, 0.06);
    WG_CHECK(M.div < 0);
    WG_CHECK(M.growth < 1);
    /* the start is the exact cycle: only the Euler error of the multipliers there */
    WG_CHECK_NEAR(cabs(nontrivial(b, 0)), exp(-2 * mu0 * 2 * PI / (w + bb * mu0)), 20.0 / m);
    wg_branch_free(b);
    free(X);
    wg_system_free(s);
  }
  for (int q = 0; q + 1 < 4; q++) {
    double pa = log2(ea[q] / ea[q + 1]), pT = log2(eT[q] / eT[q + 1]);
    double pm = log2(emu[q] / emu[q + 1]);
    fprintf(stderr, "  observed order m = %d -> %d: amplitude %.3f, period %.3f, trivial multiplier "
            "%.3f, Eq. 41 integral %.3f\n", ms[q], ms[q + 1], pa, pT, pm,
            log2(ediv[q] / ediv[q + 1]));
    WG_CHECK(pa > 0.8 && pa < 1.2);
    WG_CHECK(pT > 0.8 && pT < 1.2);
    WG_CHECK(pm > 0.8 && pm < 1.2);
    WG_CHECK(log2(ediv[q] / ediv[q + 1]) > 0.8 && log2(ediv[q] / ediv[q + 1]) < 1.2);
  }
  /* the error constants (errors * m): first order means these are ~constant */
  WG_CHECK(ea[3] < 0.02);
  WG_CHECK(eT[3] < 0.02);
  WG_CHECK(ediv[3] < 0.02);
}

/* Natural steps in a scaled parameter give the same branch as unscaled ones (ds / r); pseudo-
 * arclength steps (Eq. 39) reach mu1 with the natural run's accuracy; the sampling integration
 * of wg_cont_inc reproduces the run from the exact samples; a halved step changes little
 * (the error is the discretisation's, not the step's). */
static void test_variants(void) {
  const double mu0 = 0.2, mu1 = 0.6, w = 1.0, bb = 0.5, T0 = 2 * PI / (w + bb * mu0);
  const int m = 200;
  double aex = sqrt(mu1), Tex = 2 * PI / (w + bb * mu1);
  double *X = nf_orbit(mu0, w + bb * mu0, m);
  wg_err err;
  double amp[6], T[6];
  long n[6];
  const char *what[6] = {"natural ds 1e-3", "natural r = 0.1, ds 1e-2", "natural ds 5e-4",
                         "arclength ds 1e-3", "arclength r = 0.1, ds 1e-3",
                         "natural from (x0, T0)"};
  for (int c = 0; c < 6; c++) {
    wg_system *s = nf_new(mu0, w, bb, -1.0, 0.0);
    wg_cont_opts o;
    wg_cont_opts_default(&o);
    o.natural = c < 3 || c == 5, o.ds = 1e-3, o.pmax = mu1, o.max_steps = 100000;
    wg_inc_opts io;
    wg_inc_opts_default(&io);
    if (c == 1) io.r = 0.1, o.ds = 1e-2;
    if (c == 2) o.ds = 5e-4;
    if (c == 4) io.r = 0.1;
    wg_branch *b = NULL;
    wg_status st;
    if (c == 5) {
      double x0[2] = {sqrt(mu0), 0.0};
      st = wg_cont_inc(s, x0, T0, m, &io, &o, &b, &err);
    } else {
      st = wg_cont_inc_orbit(s, m, X, T0, &io, &o, &b, &err);
    }
    WG_CHECK_STATUS(st, WG_OK);
    if (!b) {
      wg_system_free(s);
      amp[c] = T[c] = NAN, n[c] = 0;
      continue;
    }
    long k = b->n - 1;
    n[c] = b->n;
    amp[c] = 0.5 * (b->xmax[2 * k] - b->xmin[2 * k]);
    T[c] = b->T[k];
    WG_CHECK_NEAR(b->p[k], mu1, 1e-14);
    WG_CHECK_INT(b->label[k], WG_LB_EP);
    if (c == 5) WG_CHECK_INT(b->flows, 1);
    if (c == 3 || c == 4) {
      /* constant arclength: every step but the last has the same length in (x0, T, lambda) */
      WG_CHECK(b->tangent_p[k] > 0);
      WG_CHECK_NEAR(b->ds[1], o.ds, 1e-15);
    }
    fprintf(stderr, "  %-28s: %5ld points, amp %.8f (rel err %.3e), T %.8f (rel err %.3e), %s\n",
            what[c], n[c], amp[c], fabs(amp[c] - aex) / aex, T[c], fabs(T[c] - Tex) / Tex,
            b->reason);
    wg_branch_free(b);
    wg_system_free(s);
  }
  /* scaling: the same steps, the same branch */
  WG_CHECK_INT(n[1], n[0]);
  WG_CHECK_NEAR(amp[1], amp[0], 1e-12);
  WG_CHECK_NEAR(T[1], T[0], 1e-12);
  /* the step's own error is small against the 1/m error (7.5e-3 at m = 200) */
  WG_CHECK_NEAR(amp[2], amp[0], 2e-4);
  /* pseudo-arclength, scaled or not, as accurate as natural steps */
  for (int c = 3; c < 5; c++) {
    WG_CHECK_NEAR(amp[c], amp[0], 5e-4);
    WG_CHECK_NEAR(T[c], T[0], 5e-3);
  }
  /* r = 0.1 weights the parameter 10x more in the arclength: more steps for the same ds */
  WG_CHECK(n[4] > 2 * n[3]);
  /* sampling by DOP853 (rtol 1e-10) against the exact samples */
  WG_CHECK_NEAR(amp[5], amp[0], 1e-7);
  WG_CHECK_NEAR(T[5], T[0], 1e-7);
  free(X);
}

/* Round the fold of the subcritical normal form, mu = rho^2 - rho. */
typedef struct fold_mon {
  double rho_min_err; /* largest |rho - rho(mu)| ... */
  double mu_at_min;   /* smallest mu seen */
} fold_mon;

static void test_fold(void) {
  const double rho0 = 0.8, w = 1.0, bb = 0.5, mu0 = rho0 * rho0 - rho0; /* -0.16 */
  const int m = 400;
  wg_system *s = nf_new(mu0, w, bb, 1.0, -1.0);
  double *X = nf_orbit(rho0, w + bb * rho0, m);
  wg_cont_opts o;
  wg_cont_opts_default(&o);
  o.natural = 0, o.ds = 2e-3, o.dir = -1, o.pmin = -1.0, o.pmax = mu0, o.max_steps = 5000;
  wg_branch *b = NULL;
  wg_err err;
  WG_CHECK_STATUS(wg_cont_inc_orbit(s, m, X, 2 * PI / (w + bb * rho0), NULL, &o, &b, &err),
                  WG_OK);
  free(X);
  if (!b) {
    wg_system_free(s);
    return;
  }
  long k = b->n - 1, nlp = 0, klp = -1, nchange = 0;
  double emax = 0.0;
  for (long i = 0; i < b->n; i++) {
    if (b->label[i] == WG_LB_LP) nlp++, klp = i;
    if (i > 0 && b->stable[i] >= 0 && b->stable[i - 1] >= 0 && b->stable[i] != b->stable[i - 1])
      nchange++;
    /* the cycle's rho from its x extremes against the exact branch mu = rho^2 - rho */
    double r = 0.5 * (b->xmax[2 * i] - b->xmin[2 * i]), rho = r * r;
    emax = fmax(emax, fabs(b->p[i] - (rho * rho - rho)));
  }
  double rlp = 0.5 * (b->xmax[2 * klp] - b->xmin[2 * klp]);
  double rend = 0.5 * (b->xmax[2 * k] - b->xmin[2 * k]);
  fprintf(stderr,
          "  fold (m = %d, ds = %g): %ld points, %s; LP at mu = %.6f, rho = %.6f (exact -0.25, "
          "0.5); end mu = %.6f rho = %.6f (exact 0.2), T = %.6f (exact %.6f);\n"
          "    max |mu - (rho^2 - rho)| = %.3e; stability %d -> %d (%ld change), end multiplier "
          "|%.4f| (exact %.4f)\n",
          m, o.ds, b->n, b->reason, klp >= 0 ? b->p[klp] : NAN, rlp * rlp, b->p[k], rend * rend,
          b->T[k], 2 * PI / (w + bb * 0.2), emax, b->stable[0], b->stable[k], nchange,
          cabs(b->mu[2 * k]), exp(2 * 0.2 * (1 - 2 * 0.2) * 2 * PI / (w + bb * 0.2)));
  WG_CHECK_INT(nlp, 1);
  WG_CHECK_NEAR(b->p[klp], -0.25, 5e-3);
  WG_CHECK_NEAR(rlp * rlp, 0.5, 0.02);
  WG_CHECK_NEAR(b->p[k], mu0, 1e-14);
  WG_CHECK_NEAR(rend * rend, 0.2, 0.02);
  WG_CHECK_NEAR(b->T[k], 2 * PI / (w + bb * 0.2), 0.05);
  WG_CHECK(emax < 0.01);
  WG_CHECK_INT(b->stable[0], 1);
  WG_CHECK_INT(b->stable[k], 0);
  WG_CHECK_INT(nchange, 1);
  /* its exponent (the Poincare integral of the end orbit) to 0.2, the orbit being off by
     0.013 in rho (0.02 in the exponent) and the Euler product by O(1/m) */
  WG_CHECK_NEAR(log(cabs(b->mu[2 * k])), 2 * 0.2 * (1 - 2 * 0.2) * 2 * PI / (w + bb * 0.2), 0.2);
  wg_branch_free(b);
  wg_system_free(s);
}

/* ---- the Lee airfoil ------------------------------------------------------------------ */

typedef struct lee {
  wg_model *m;
  wg_nl *cub;
  wg_system *s;
} lee;

static int lee_new(lee *L, double U) {
  wg_err err;
  memset(L, 0, sizeof *L);
  if ((L->m = wg_test_lee_model(&err)) == NULL) return 0;
  if ((L->cub = wg_test_cubic_alpha(80.0, &err)) == NULL) return 0;
  const wg_nl *el[1] = {L->cub};
  L->s = wg_system_model(L->m, 1, el, U, 1.0, 0.0, &err);
  if (!L->s) fprintf(stderr, "lee: %s\n", err.msg);
  return L->s != NULL;
}
static void lee_free(lee *L) {
  wg_system_free(L->s);
  wg_nl_free(L->cub);
  wg_model_free(L->m);
}

/* largest real part of the eigenvalues of the Jacobian at the origin */
static double lee_growth(wg_system *s, double U) {
  wg_err err;
  wg_system_set_param(s, 0, U, &err);
  double x[8] = {0}, J[64];
  wg_system_jac(s, 0.0, x, J, &err);
  wg_mat A, wv;
  double complex ev[8];
  wg_mat_init(&A, 8, 8, WG_REAL, J);
  wg_mat_init(&wv, 8, 1, WG_COMPLEX, ev);
  wg_la_eig(&wv, NULL, NULL, &A, &err);
  double g = -HUGE_VAL;
  for (int i = 0; i < 8; i++) g = fmax(g, creal(ev[i]));
  return g;
}

/* Integrates to convergence at U from x (updated: the state at the last upward crossing of
 * alpha = 0); *T the last period, *amp the pitch amplitude from the LCO extraction. */
static int lee_settle(wg_system *s, double U, double *x, double tend, double *T, double *amp) {
  wg_err err;
  wg_system_set_param(s, 0, U, &err);
  wg_ode_opts oo;
  wg_ode_opts_default(&oo);
  oo.method = WG_ODE_DOP853, oo.rtol = 1e-11, oo.atol = 1e-13;
  oo.poincare_index = 1, oo.poincare_value = 0.0, oo.poincare_dir = 1;
  wg_ode *ode = wg_ode_new(s, &oo, &err);
  wg_traj *tr = wg_traj_new(8, &err);
  int ok = ode && tr && wg_ode_init(ode, 0.0, x, &err) == WG_OK &&
           wg_ode_advance(ode, tend, tr, &err) == WG_OK;
  if (!ok) fprintf(stderr, "lee_settle: %s\n", err.msg);
  double ev[4096];
  long ne = 0;
  for (long e = 0; ok && e < tr->nev && ne < 4096; e++)
    if (tr->ev[e].index == -1) {
      ev[ne] = tr->ev[e].t;
      if (ne == 0 || ev[ne] > ev[ne - 1]) ne++;
    }
  ok = ok && ne >= 10;
  if (ok) {
    long last = -1;
    for (long e = 0; e < tr->nev; e++)
      if (tr->ev[e].index == -1) last = e;
    memcpy(x, tr->ex + last * 8, 8 * sizeof(double));
    x[1] = 0.0;
    *T = ev[ne - 1] - ev[ne - 2];
    double Tprev = ev[ne - 2] - ev[ne - 3];
    wg_lco_opts lo;
    wg_lco_opts_default(&lo);
    lo.t_skip = ev[ne - 1] - 0.25 * (ev[ne - 1] - ev[0]);
    lo.state = 1;
    wg_lco_result *r = NULL;
    ok = wg_lco_analyze(tr->n, tr->t, 8, tr->x, &lo, &r, &err) == WG_OK && r->kind == WG_LCO_LCO;
    if (ok) {
      *amp = r->amp[1];
      fprintf(stderr, "    settled at U = %.6f: T = %.10f (previous %.10f, lco %.10f), alpha amp "
              "%.10f, %s\n", U, *T, Tprev, r->period, *amp, r->reason);
    } else {
      fprintf(stderr, "lee_settle: %s\n", r ? r->reason : err.msg);
    }
    wg_lco_result_free(r);
  }
  wg_traj_free(tr);
  wg_ode_free(ode);
  return ok;
}

static void test_lee(void) {
  lee L;
  if (!lee_new(&L, 6.0)) {
    WG_CHECK(0);
    return;
  }
  wg_system *s = L.s;
  /* the linear flutter speed by bisection on the growth rate */
  double lo = 5.0, hi = 7.5;
  for (int it = 0; it < 60; it++) {
    double mid = 0.5 * (lo + hi);
    if (lee_growth(s, mid) > 0) hi = mid;
    else lo = mid;
  }
  double UL = 0.5 * (lo + hi);
  fprintf(stderr, "  Lee airfoil, beta = 80: U*_L = %.6f\n", UL);
  WG_CHECK_NEAR(UL, 6.285, 0.01); /* Dimitriadis 2008 Sec. V / DESIGN.md */
  double x[8] = {0.0, 0.1, 0, 0, 0, 0, 0, 0}, T0 = 0, amp0 = 0, T1 = 0, amp1 = 0;
  int ok = lee_settle(s, 1.2 * UL, x, 4000.0, &T0, &amp0);
  double x1[8];
  memcpy(x1, x, sizeof x1);
  ok = ok && lee_settle(s, 1.6 * UL, x1, 4000.0, &T1, &amp1);
  WG_CHECK(ok);
  if (!ok) {
    lee_free(&L);
    return;
  }
  const int ms[5] = {100, 200, 400, 800, 800};
  double ea[5], eT[5];
  for (int q = 0; q < 5; q++) {
    wg_err err;
    wg_system_set_param(s, 0, 1.2 * UL, &err);
    wg_cont_opts o;
    wg_cont_opts_default(&o);
    o.ip = 0, o.natural = 1, o.ds = (q == 4 ? 0.0025 : 0.005) * UL, o.pmax = 1.6 * UL;
    o.max_steps = 1000;
    wg_branch *b = NULL;
    WG_CHECK_STATUS(wg_cont_inc(s, x, T0, ms[q], NULL, &o, &b, &err), WG_OK);
    if (!b) {
      fprintf(stderr, "inc: %s\n", err.msg);
      ea[q] = eT[q] = NAN;
      continue;
    }
    long k = b->n - 1;
    double amp = 0.5 * (b->xmax[8 * k + 1] - b->xmin[8 * k + 1]);
    double amps = 0.5 * (b->xmax[1] - b->xmin[1]);
    ea[q] = fabs(amp - amp1) / amp1;
    eT[q] = fabs(b->T[k] - T1) / T1;
    WG_CHECK_NEAR(b->p[k], 1.6 * UL, 1e-12);
    WG_CHECK_INT(b->n, q == 4 ? 161 : 81);
    /* the start's sampled amplitude is the integration's (m points miss the peak by
       O(1/m^2)) */
    WG_CHECK_NEAR(amps, amp0, 0.02 * amp0);
    fprintf(stderr,
            "  Lee INC m = %3d: %ld points to U/U_L = %.3f: alpha amp %.6f (integration %.6f, rel "
            "err %.3e), T %.6f (integration %.6f, rel err %.3e); |mu|max %.4f mu_err %.3e "
            "stable %d, %ld f evals\n",
            ms[q], b->n, b->p[k] / UL, amp, amp1, ea[q], b->T[k], T1, eT[q],
            cabs(b->mu[8 * k + (cabs(b->mu[8 * k] - 1) < 1e-1 ? 1 : 0)]), b->mu_err[k],
            b->stable[k], b->rhs_evals);
    if (ms[q] >= 200) WG_CHECK_INT(b->stable[k], 1);
    wg_branch_free(b);
  }
  for (int q = 0; q + 1 < 4; q++) { /* the four ds = 0.005 U_L runs */
    fprintf(stderr, "  Lee observed order m = %d -> %d: amplitude %.3f, period %.3f\n", ms[q],
            ms[q + 1], log2(ea[q] / ea[q + 1]), log2(eT[q] / eT[q + 1]));
    WG_CHECK(ea[q + 1] < ea[q]);
    WG_CHECK(eT[q + 1] < eT[q]);
  }
  /* half the step at m = 800: the O(dU) part of the error (1.5e-3 of 3.4e-3) halves */
  WG_CHECK(ea[4] < ea[3]);
  WG_CHECK(ea[3] < 0.05);
  WG_CHECK(eT[3] < 0.05);
  lee_free(&L);
}

/* ---- bad input -------------------------------------------------------------------------- */

static void test_errors(void) {
  wg_system *s = nf_new(0.2, 1.0, 0.0, -1.0, 0.0);
  double *X = nf_orbit(0.2, 1.0, 10), T0 = 2 * PI, x0[2] = {sqrt(0.2), 0.0};
  wg_cont_opts o;
  wg_cont_opts_default(&o);
  wg_inc_opts io;
  wg_inc_opts_default(&io);
  wg_branch *b = (wg_branch *)&o; /* must be reset to NULL on failure */
  wg_err err;
  WG_CHECK_STATUS(wg_cont_inc_orbit(s, 2, X, T0, &io, &o, &b, &err), WG_EARG);
  WG_CHECK_MSG(&err, "m = 2");
  WG_CHECK(b == NULL);
  WG_CHECK_STATUS(wg_cont_inc(s, x0, T0, -5, &io, &o, &b, &err), WG_EARG);
  WG_CHECK_MSG(&err, "m >= 3");
  WG_CHECK_STATUS(wg_cont_inc_orbit(s, 10, X, 0.0, &io, &o, &b, &err), WG_EARG);
  WG_CHECK_MSG(&err, "T0");
  WG_CHECK_STATUS(wg_cont_inc_orbit(s, 10, X, NAN, &io, &o, &b, &err), WG_EARG);
  WG_CHECK_STATUS(wg_cont_inc_orbit(s, 10, NULL, T0, &io, &o, &b, &err), WG_EARG);
  WG_CHECK_STATUS(wg_cont_inc_orbit(NULL, 10, X, T0, &io, &o, &b, &err), WG_EARG);
  WG_CHECK_STATUS(wg_cont_inc_orbit(s, 10, X, T0, &io, &o, NULL, &err), WG_EARG);
  io.r = 0.0;
  WG_CHECK_STATUS(wg_cont_inc_orbit(s, 10, X, T0, &io, &o, &b, &err), WG_EARG);
  WG_CHECK_MSG(&err, "scale r");
  io.r = 1.0;
  o.ds = -1e-3;
  WG_CHECK_STATUS(wg_cont_inc_orbit(s, 10, X, T0, &io, &o, &b, &err), WG_EARG);
  WG_CHECK_MSG(&err, "ds");
  o.ds = 1e-2, o.ip = 7;
  WG_CHECK_STATUS(wg_cont_inc_orbit(s, 10, X, T0, &io, &o, &b, &err), WG_EARG);
  WG_CHECK_MSG(&err, "ip = 7");
  o.ip = 0, o.dir = 0;
  WG_CHECK_STATUS(wg_cont_inc_orbit(s, 10, X, T0, &io, &o, &b, &err), WG_EARG);
  o.dir = 1, o.pmin = 1, o.pmax = 0;
  WG_CHECK_STATUS(wg_cont_inc_orbit(s, 10, X, T0, &io, &o, &b, &err), WG_EARG);
  o.pmin = -HUGE_VAL, o.pmax = HUGE_VAL;
  X[3] = NAN;
  WG_CHECK_STATUS(wg_cont_inc_orbit(s, 10, X, T0, &io, &o, &b, &err), WG_EARG);
  WG_CHECK_MSG(&err, "NaN");
  x0[1] = INFINITY;
  WG_CHECK_STATUS(wg_cont_inc(s, x0, T0, 10, &io, &o, &b, &err), WG_EARG);
  x0[1] = 0.0;
  /* not a periodic orbit: half the period */
  WG_CHECK_STATUS(wg_cont_inc(s, x0, 0.5 * T0, 100, &io, &o, &b, &err), WG_EARG);
  WG_CHECK_MSG(&err, "not close to a periodic orbit");
  WG_CHECK(b == NULL);
  /* an equilibrium: no phase condition; the branch ends at once with the reason */
  double Z[20] = {0};
  o.max_steps = 5;
  WG_CHECK_STATUS(wg_cont_inc_orbit(s, 10, Z, T0, &io, &o, &b, &err), WG_ESINGULAR);
  WG_CHECK(b != NULL);
  if (b) {
    WG_CHECK_INT(b->n, 0 + 1);
    WG_CHECK_INT(b->status, WG_ESINGULAR);
    WG_CHECK(strstr(b->reason, "equilibrium") != NULL);
    wg_branch_free(b);
  }
  /* max_steps ends gracefully */
  free(X);
  X = nf_orbit(0.2, 1.0, 50);
  o.max_steps = 3, o.natural = 1;
  WG_CHECK_STATUS(wg_cont_inc_orbit(s, 50, X, T0, NULL, &o, &b, &err), WG_OK);
  if (b) {
    WG_CHECK_INT(b->n, 4);
    WG_CHECK(strstr(b->reason, "max_steps") != NULL);
    WG_CHECK_NEAR(b->p[3], 0.2 + 3 * o.ds, 1e-15);
    wg_branch_free(b);
  }
  /* interruption */
  wg_system_set_param(s, 0, 0.2, &err);
  o.max_steps = 100;
  wg_interrupt_request();
  WG_CHECK_STATUS(wg_cont_inc_orbit(s, 50, X, T0, NULL, &o, &b, &err), WG_EINTR);
  wg_interrupt_clear();
  if (b) {
    WG_CHECK_INT(b->n, 1);
    WG_CHECK_INT(b->status, WG_EINTR);
    wg_branch_free(b);
  }
  free(X);
  wg_system_free(s);
}

int main(void) {
  test_supercritical();
  test_variants();
  test_fold();
  test_lee();
  test_errors();
  return wg_test_report("test_cont_inc");
}
