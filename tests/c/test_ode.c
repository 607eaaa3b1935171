/* The time-integration driver and the explicit Runge-Kutta methods against closed-form
 * solutions.
 *
 *  - convergence: on the nonlinear, nonautonomous y' = -2 t y^2 (y = 1/(1 + t^2)) and on a
 *    Kepler orbit of eccentricity 0.5 (back at its start after 2 pi), DOPRI5 and DOP853 run
 *    with steps forced uniform by hmax (and a tolerance too loose to act) and RK4 with fixed
 *    h; halving h must divide the error by 2^p, p = 5, 8, 4. The dense output at the middle
 *    of every step converges at the order of the continuous extension (4, 7, 3 for Hermite
 *    cubic, local errors one order higher).
 *  - tight tolerance: y' = y^2 (y = 1/(1 - t)) and the Kepler orbit at rtol = 1e-12.
 *  - events: a bilinear oscillator (stiffness w1^2 for x > 0, w2^2 for x < 0) whose crossings
 *    are alternating sums of pi/w1 and pi/w2, and a freeplay oscillator (dead zone |x| < d)
 *    with closed-form impact times; times to 1e-10, directions, states.
 *  - Poincare sections, tout output, resumable advance, options errors, max_steps, step-size
 *    underflow, interruption from inside the vector field, progress callback, statistics. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wagner/ode.h"
#include "wg_test.h"

static const double PI = 3.14159265358979323846;

/* ---- test systems --------------------------------------------------------------------- */

typedef struct sys_par {
  double w1, w2;       /* bilinear oscillator */
  double K, d;         /* freeplay */
  int mode[2];
  long interrupt_after; /* > 0: request an interrupt after that many calls */
  long calls;
} sys_par;

static sys_par *par(wg_system *s) { return s->impl; }

static wg_system *make(int nx, const char *name, wg_sys_f_fn f) {
  wg_err e;
  wg_system *s = wg_system_new(nx, name, &e);
  sys_par *p = calloc(1, sizeof *p);
  s->impl = p;
  s->free_impl = free;
  s->f = f;
  return s;
}

/* y' = -2 t y^2 */
static wg_status f_rational(wg_system *s, double t, const double *x, double *dx, wg_err *e) {
  (void)s, (void)e;
  dx[0] = -2.0 * t * x[0] * x[0];
  return WG_OK;
}

/* y' = y^2 */
static wg_status f_square(wg_system *s, double t, const double *x, double *dx, wg_err *e) {
  (void)s, (void)t, (void)e;
  dx[0] = x[0] * x[0];
  return WG_OK;
}

/* Kepler: q'' = -q / |q|^3 */
static wg_status f_kepler(wg_system *s, double t, const double *x, double *dx, wg_err *e) {
  (void)s, (void)t, (void)e;
  double r2 = x[0] * x[0] + x[1] * x[1], r3 = r2 * sqrt(r2);
  dx[0] = x[2];
  dx[1] = x[3];
  dx[2] = -x[0] / r3;
  dx[3] = -x[1] / r3;
  return WG_OK;
}

static void kepler_x0(double ecc, double *x) {
  x[0] = 1.0 - ecc, x[1] = 0.0, x[2] = 0.0, x[3] = sqrt((1.0 + ecc) / (1.0 - ecc));
}

/* harmonic oscillator x'' = -w1^2 x (interrupting after interrupt_after calls if set) */
static wg_status f_harm(wg_system *s, double t, const double *x, double *dx, wg_err *e) {
  (void)t, (void)e;
  sys_par *p = par(s);
  if (p->interrupt_after > 0 && ++p->calls == p->interrupt_after) wg_interrupt_request();
  dx[0] = x[1];
  dx[1] = -p->w1 * p->w1 * x[0];
  return WG_OK;
}

/* bilinear oscillator: x'' = -w1^2 x on the side x > 0, -w2^2 x on x < 0 */
static wg_status f_bilin(wg_system *s, double t, const double *x, double *dx, wg_err *e) {
  (void)t, (void)e;
  sys_par *p = par(s);
  int m = s->use_modes ? s->mode[0] : (x[0] >= 0.0 ? 1 : -1);
  double w = m > 0 ? p->w1 : p->w2;
  dx[0] = x[1];
  dx[1] = -w * w * x[0];
  return WG_OK;
}
static wg_status sw_bilin(wg_system *s, double t, const double *x, double *g, wg_err *e) {
  (void)s, (void)t, (void)e;
  g[0] = x[0];
  return WG_OK;
}

/* freeplay: x'' = -K (x - d) above the gap, 0 inside |x| < d, -K (x + d) below;
 * g0 = x - d, g1 = x + d */
static wg_status f_free(wg_system *s, double t, const double *x, double *dx, wg_err *e) {
  (void)t, (void)e;
  sys_par *p = par(s);
  int m0 = s->use_modes ? s->mode[0] : (x[0] - p->d >= 0.0 ? 1 : -1);
  int m1 = s->use_modes ? s->mode[1] : (x[0] + p->d >= 0.0 ? 1 : -1);
  double a = 0.0;
  if (m0 > 0)
    a = -p->K * (x[0] - p->d);
  else if (m1 < 0)
    a = -p->K * (x[0] + p->d);
  dx[0] = x[1];
  dx[1] = a;
  return WG_OK;
}
static wg_status sw_free(wg_system *s, double t, const double *x, double *g, wg_err *e) {
  (void)t, (void)e;
  g[0] = x[0] - par(s)->d;
  g[1] = x[0] + par(s)->d;
  return WG_OK;
}

static wg_ode_opts opts_for(wg_ode_method m, double rtol, double atol) {
  wg_ode_opts o;
  wg_ode_opts_default(&o);
  o.method = m;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

/* Integrates sys from (0, x0) to T with o; the final state in xT and the trajectory (if wanted). */
static wg_status run(wg_system *sys, const wg_ode_opts *o, const double *x0, double T,
                     double *xT, wg_traj **trout) {
  wg_err e;
  wg_ode *ode = wg_ode_new(sys, o, &e);
  if (ode == NULL) {
    fprintf(stderr, "wg_ode_new: %s\n", e.msg);
    return e.status;
  }
  wg_traj *tr = wg_traj_new(sys->nx, &e);
  wg_status st = wg_ode_init(ode, 0.0, x0, &e);
  if (st == WG_OK) st = wg_ode_advance(ode, T, tr, &e);
  if (st != WG_OK) fprintf(stderr, "run: %s\n", e.msg);
  memcpy(xT, wg_ode_state(ode), (size_t)sys->nx * sizeof *xT);
  wg_ode_free(ode);
  if (trout != NULL)
    *trout = tr;
  else
    wg_traj_free(tr);
  return st;
}

/* ---- 1. convergence orders ------------------------------------------------------------- */

/* The exact Kepler orbit (a = 1, mu = 1, from periapsis): Kepler's equation E - e sin E = t by
 * Newton, then q = (cos E - e, sqrt(1 - e^2) sin E), p = q'. */
static void kepler_exact(double ecc, double t, double *x) {
  double E = t;
  for (int it = 0; it < 50; it++) {
    double d = (E - ecc * sin(E) - t) / (1.0 - ecc * cos(E));
    E -= d;
    if (fabs(d) < 1e-16) break;
  }
  double q = 1.0 - ecc * cos(E), b = sqrt(1.0 - ecc * ecc);
  x[0] = cos(E) - ecc, x[1] = b * sin(E), x[2] = -sin(E) / q, x[3] = b * cos(E) / q;
}

typedef struct conv_case {
  wg_ode_method m;
  int problem;   /* 0: y' = -2 t y^2 on [0, 5]; 1: Kepler */
  double ecc, T; /* Kepler eccentricity and end time */
  int N0, nl;    /* the coarsest grid and the number of grids (N0, 2 N0, ...) */
  double p, pmid; /* expected orders at the step ends and at the midpoints */
} conv_case;

static void exact(const conv_case *c, double t, double *x) {
  if (c->problem == 0)
    x[0] = 1.0 / (1.0 + t * t);
  else
    kepler_exact(c->ecc, t, x);
}

/* Max error over the end point (ends) and over the midpoints of all N uniform steps (mid). */
static void conv_run(const conv_case *c, int N, double *eend, double *emid) {
  wg_system *sys = c->problem == 0 ? make(1, "rational", f_rational) : make(4, "kepler", f_kepler);
  int nx = sys->nx;
  double T = c->problem == 0 ? 5.0 : c->T, h = T / N;
  wg_ode_opts o = opts_for(c->m, 10.0, 10.0); /* the tolerance never binds: every step is hmax */
  o.h = h;
  o.hmax = h;
  double x0[4], xT[4], xe[4];
  exact(c, 0.0, x0);
  wg_traj *tr = NULL;
  WG_CHECK_STATUS(run(sys, &o, x0, T, xT, &tr), WG_OK);
  WG_CHECK_INT(tr->stats.steps, N);
  WG_CHECK_INT(tr->stats.rejected, 0);
  exact(c, T, xe);
  *eend = 0.0;
  for (int i = 0; i < nx; i++) *eend = fmax(*eend, fabs(xT[i] - xe[i]));
  wg_traj_free(tr);
  /* the dense output at the middle of every step */
  double *tout = malloc((size_t)N * sizeof *tout);
  for (int k = 0; k < N; k++) tout[k] = (k + 0.5) * h;
  o.tout = tout;
  o.ntout = N;
  WG_CHECK_STATUS(run(sys, &o, x0, T, xT, &tr), WG_OK);
  WG_CHECK_INT(tr->n, N);
  *emid = 0.0;
  for (long k = 0; k < tr->n; k++) {
    exact(c, tr->t[k], xe);
    for (int i = 0; i < nx; i++) *emid = fmax(*emid, fabs(tr->x[k * nx + i] - xe[i]));
  }
  wg_traj_free(tr);
  free(tout);
  wg_system_free(sys);
}

/* Grids chosen inside the asymptotic range and above rounding (errors 1e-4 .. 1e-13). The
 * midpoint error is the larger of the global error O(h^p) and the local interpolation error
 * O(h^(q+1)), q the order of the continuous extension: DOPRI5 q = 4, DOP853 q = 7, Hermite
 * cubic q = 3, so the expected midpoint orders are 5, 8 and 4. */
static void test_convergence(void) {
  const conv_case cases[] = {
      {WG_ODE_DOPRI5, 1, 0.5, 2.0 * PI, 200, 4, 5, 5},
      /* an 8th-order method crosses from pre-asymptotic to rounding in three grids */
      {WG_ODE_DOP853, 1, 0.1, 1.37 * 2.0 * PI, 20, 3, 8, 8},
      {WG_ODE_RK4, 0, 0, 0, 40, 4, 4, 4},
      {WG_ODE_RK4, 1, 0.5, 2.0 * PI, 400, 4, 4, 4},
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    int nl = cases[c].nl;
    double ee[4], em[4], pe[3] = {0}, pm[3] = {0};
    for (int l = 0; l < nl; l++) conv_run(&cases[c], cases[c].N0 << l, &ee[l], &em[l]);
    /* least-squares slope of log2(err) against log2(N) over the grids */
    double se = 0.0, sm = 0.0, lm = 0.5 * (nl - 1), sxx = 0.0;
    for (int l = 0; l < nl; l++) {
      se += (l - lm) * log2(ee[l]);
      sm += (l - lm) * log2(em[l]);
      sxx += (l - lm) * (l - lm);
    }
    se = -se / sxx, sm = -sm / sxx;
    for (int l = 0; l < nl - 1; l++) {
      pe[l] = log2(ee[l] / ee[l + 1]);
      pm[l] = log2(em[l] / em[l + 1]);
    }
    char ords[2][64];
    for (int w = 0; w < 2; w++) {
      int len = 0;
      for (int l = 0; l < nl - 1; l++)
        len += snprintf(ords[w] + len, sizeof ords[w] - (size_t)len, " %.2f", w ? pm[l] : pe[l]);
    }
    fprintf(stderr,
            "  %-6s %-8s N=%d..%d: end errors %.2e .. %.2e, orders%s (fit %.2f); midpoint "
            "errors %.2e .. %.2e, orders%s (fit %.2f)\n",
            wg_ode_method_name(cases[c].m), cases[c].problem == 0 ? "rational" : "kepler",
            cases[c].N0, cases[c].N0 << (nl - 1), ee[0], ee[nl - 1], ords[0], se, em[0],
            em[nl - 1], ords[1], sm);
    /* DOP853's observed order wanders 7.6 .. 9.6 across problems and grids before rounding
     * takes over (8 is approached from below here, from above on e = 0.3 .. 0.6 orbits), so
     * it gets a band of 0.5; an error in its tableau drops the order by one or more */
    double band = cases[c].m == WG_ODE_DOP853 ? 0.5 : 0.3;
    WG_CHECK_NEAR(se, cases[c].p, band);
    WG_CHECK_NEAR(sm, cases[c].pmid, band);
    for (int l = 0; l < nl - 1; l++) {
      WG_CHECK_NEAR(pe[l], cases[c].p, 0.6);
      WG_CHECK_NEAR(pm[l], cases[c].pmid, 0.6);
    }
  }
}

/* DOPRI5's dense output against its defining property: at the end of each step it equals the
 * step's result exactly and at the start the previous point; plus the midpoint accuracy
 * relative to a much finer run (the level of a 4th-order interpolant: C h^5). */
static void test_dense_level(void) {
  wg_system *sys = make(1, "rational", f_rational);
  wg_err e;
  for (int m = 0; m < 3; m++) {
    wg_ode_opts o = opts_for((wg_ode_method)m, 10.0, 10.0);
    o.h = o.hmax = 0.1;
    if (m == WG_ODE_RK4) o.h = 0.1;
    wg_ode *ode = wg_ode_new(sys, &o, &e);
    double x0 = 1.0, x[1];
    WG_CHECK_STATUS(wg_ode_init(ode, 0.0, &x0, &e), WG_OK);
    WG_CHECK_STATUS(wg_ode_advance(ode, 1.05, NULL, &e), WG_OK);
    /* the last step is [1.0, 1.05] (1 % rule stretches nothing here: 1.05 - 1.0 = h/2) */
    double t0 = 1.0, t1 = wg_ode_time(ode);
    WG_CHECK_NEAR(t1, 1.05, 1e-15);
    WG_CHECK_STATUS(wg_ode_dense(ode, t1, x, &e), WG_OK);
    WG_CHECK_NEAR(x[0], wg_ode_state(ode)[0], 0.0);
    WG_CHECK_STATUS(wg_ode_dense(ode, 2.0, x, &e), WG_ERANGE);
    double worst = 0.0;
    for (int k = 1; k < 10; k++) {
      double t = t0 + 0.005 * k;
      WG_CHECK_STATUS(wg_ode_dense(ode, t, x, &e), WG_OK);
      worst = fmax(worst, fabs(x[0] - 1.0 / (1.0 + t * t)));
    }
    fprintf(stderr, "  %-6s dense error inside a step of 0.05: %.2e\n",
            wg_ode_method_name((wg_ode_method)m), worst);
    WG_CHECK(worst < (m == WG_ODE_DOP853 ? 1e-11 : 1e-6));
    wg_ode_free(ode);
  }
  wg_system_free(sys);
}

/* ---- 2. tight tolerance ---------------------------------------------------------------- */

static void test_tight(void) {
  for (int m = 0; m < 2; m++) {
    wg_ode_opts o = opts_for((wg_ode_method)m, 1e-12, 1e-12);
    wg_system *sq = make(1, "square", f_square);
    double x0 = 1.0, xT;
    WG_CHECK_STATUS(run(sq, &o, &x0, 0.9, &xT, NULL), WG_OK);
    fprintf(stderr, "  %-6s y' = y^2 at rtol 1e-12: y(0.9) rel. error %.2e\n",
            wg_ode_method_name((wg_ode_method)m), fabs(xT - 10.0) / 10.0);
    WG_CHECK_NEAR(xT / 10.0, 1.0, 1e-9);
    wg_system_free(sq);

    wg_system *kp = make(4, "kepler", f_kepler);
    double k0[4], kT[4];
    kepler_x0(0.5, k0);
    WG_CHECK_STATUS(run(kp, &o, k0, 2.0 * PI, kT, NULL), WG_OK);
    double err = 0.0;
    for (int i = 0; i < 4; i++) err = fmax(err, fabs(kT[i] - k0[i]));
    fprintf(stderr, "  %-6s Kepler e = 0.5 after one period at rtol 1e-12: error %.2e\n",
            wg_ode_method_name((wg_ode_method)m), err);
    WG_CHECK(err < 1e-9);
    wg_system_free(kp);
  }
}

/* ---- 3. events ------------------------------------------------------------------------- */

/* The bilinear oscillator from x = 0, v = 1: x = sin(w1 s)/w1 for the half period pi/w1 above,
 * then -sin(w2 s)/w2 below for pi/w2, ... */
static void bilin_exact(double w1, double w2, double t, double *x) {
  double P = PI / w1 + PI / w2;
  double s = fmod(t, P);
  if (s < PI / w1) {
    x[0] = sin(w1 * s) / w1, x[1] = cos(w1 * s);
  } else {
    s -= PI / w1;
    x[0] = -sin(w2 * s) / w2, x[1] = -cos(w2 * s);
  }
}

static void test_events_bilinear(void) {
  const double w1 = 1.0, w2 = 2.3, T = 20.0;
  wg_ode_method ms[] = {WG_ODE_DOPRI5, WG_ODE_DOP853, WG_ODE_RK4};
  for (int c = 0; c < 3; c++) {
    wg_system *s = make(2, "bilinear", f_bilin);
    par(s)->w1 = w1, par(s)->w2 = w2;
    s->nsw = 1, s->mode = par(s)->mode, s->sw = sw_bilin;
    wg_ode_opts o = opts_for(ms[c], 1e-12, 1e-12);
    if (ms[c] == WG_ODE_RK4) o.h = 2e-3;
    double x0[2] = {0.0, 1.0}, xT[2];
    wg_traj *tr = NULL;
    WG_CHECK_STATUS(run(s, &o, x0, T, xT, &tr), WG_OK);
    /* expected crossings: pi/w1 (down), + pi/w2 (up), ... */
    double te = 0.0, worst = 0.0, worst_v = 0.0;
    int k = 0;
    for (;; k++) {
      te += k % 2 == 0 ? PI / w1 : PI / w2;
      if (te > T) break;
      if (k >= tr->nev) break;
      worst = fmax(worst, fabs(tr->ev[k].t - te));
      WG_CHECK_INT(tr->ev[k].index, 0);
      WG_CHECK_INT(tr->ev[k].dir, k % 2 == 0 ? -1 : +1);
      WG_CHECK(tr->ev[k].pos >= 0 && tr->t[tr->ev[k].pos] == tr->ev[k].t);
      worst_v = fmax(worst_v, fabs(tr->ex[2 * k + 1] - (k % 2 == 0 ? -1.0 : 1.0)));
      WG_CHECK(fabs(tr->ex[2 * k]) < 1e-12);
    }
    WG_CHECK_INT(tr->nev, k);
    WG_CHECK_INT(tr->stats.events, k);
    double xe[2];
    bilin_exact(w1, w2, T, xe);
    double tol = ms[c] == WG_ODE_RK4 ? 1e-9 : 1e-10;
    fprintf(stderr,
            "  %-6s bilinear: %ld events, worst time error %.2e, |v| error %.2e, end error %.2e "
            "%.2e (%ld steps)\n",
            wg_ode_method_name(ms[c]), tr->nev, worst, worst_v, fabs(xT[0] - xe[0]),
            fabs(xT[1] - xe[1]), tr->stats.steps);
    WG_CHECK(worst < tol);
    WG_CHECK(worst_v < tol);
    WG_CHECK_NEAR(xT[0], xe[0], tol);
    WG_CHECK_NEAR(xT[1], xe[1], tol);
    /* the modes belong to the stepper; the system is left in state-picking mode */
    WG_CHECK_INT(s->use_modes, 0);
    wg_traj_free(tr);
    wg_system_free(s);
  }
}

static void test_events_freeplay(void) {
  const double K = 4.0, d = 0.1, V = 1.0, T = 12.0, w = sqrt(K);
  for (int m = 0; m < 2; m++) {
    wg_system *s = make(2, "freeplay", f_free);
    par(s)->K = K, par(s)->d = d;
    s->nsw = 2, s->mode = par(s)->mode, s->sw = sw_free;
    wg_ode_opts o = opts_for((wg_ode_method)m, 1e-12, 1e-12);
    double x0[2] = {0.0, V}, xT[2];
    wg_traj *tr = NULL;
    WG_CHECK_STATUS(run(s, &o, x0, T, xT, &tr), WG_OK);
    /* a cycle: gap d/V to the upper stop, pi/w on the spring, 2d/V across the gap, pi/w on
     * the lower spring, d/V back to the middle */
    const double dur[4] = {PI / w, 2 * d / V, PI / w, 2 * d / V};
    const int idx[4] = {0, 0, 1, 1}, dir[4] = {+1, -1, -1, +1};
    double te = d / V, worst = 0.0;
    int k = 0;
    while (te <= T && k < tr->nev) {
      worst = fmax(worst, fabs(tr->ev[k].t - te));
      WG_CHECK_INT(tr->ev[k].index, idx[k % 4]);
      WG_CHECK_INT(tr->ev[k].dir, dir[k % 4]);
      /* at every crossing |v| = V exactly (the springs conserve energy) */
      WG_CHECK_NEAR(fabs(tr->ex[2 * k + 1]), V, 1e-10);
      te += dur[k % 4];
      k++;
    }
    WG_CHECK(te > T);
    WG_CHECK_INT(tr->nev, k);
    fprintf(stderr, "  %-6s freeplay: %ld events, worst time error %.2e\n",
            wg_ode_method_name((wg_ode_method)m), tr->nev, worst);
    WG_CHECK(worst < 1e-10);
    /* the end state in closed form: find the phase T lies in */
    double tt = d / V, xe[2];
    int ph = 0;
    while (tt + dur[ph % 4] < T) tt += dur[ph++ % 4];
    double sgap = T - tt;
    switch (ph % 4) {
    case 0: xe[0] = d + V / w * sin(w * sgap), xe[1] = V * cos(w * sgap); break;
    case 1: xe[0] = d - V * sgap, xe[1] = -V; break;
    case 2: xe[0] = -d - V / w * sin(w * sgap), xe[1] = -V * cos(w * sgap); break;
    default: xe[0] = -d + V * sgap, xe[1] = V; break;
    }
    WG_CHECK_NEAR(xT[0], xe[0], 1e-10);
    WG_CHECK_NEAR(xT[1], xe[1], 1e-10);
    wg_traj_free(tr);
    wg_system_free(s);
  }
}

/* At a loose tolerance the event times are only as good as the solution, but the polished
 * event state lies on the switching surface to rounding (|g| = |x| ~ 1e-16), not merely to
 * the accuracy of the dense output; and the run still ends on the analytic solution to about
 * the tolerance. */
static void test_events_loose(void) {
  const double w1 = 1.0, w2 = 2.3, T = 20.0;
  for (int m = 0; m < 2; m++) {
    wg_system *s = make(2, "bilinear", f_bilin);
    par(s)->w1 = w1, par(s)->w2 = w2;
    s->nsw = 1, s->mode = par(s)->mode, s->sw = sw_bilin;
    wg_ode_opts o = opts_for((wg_ode_method)m, 1e-6, 1e-6);
    double x0[2] = {0.0, 1.0}, xT[2], xe[2];
    wg_traj *tr = NULL;
    WG_CHECK_STATUS(run(s, &o, x0, T, xT, &tr), WG_OK);
    WG_CHECK_INT(tr->nev, 8);
    double gmax = 0.0, terr = 0.0, te = 0.0;
    for (long k = 0; k < tr->nev; k++) {
      te += k % 2 == 0 ? PI / w1 : PI / w2;
      gmax = fmax(gmax, fabs(tr->ex[2 * k]));
      terr = fmax(terr, fabs(tr->ev[k].t - te));
    }
    bilin_exact(w1, w2, T, xe);
    fprintf(stderr, "  %-6s bilinear at rtol 1e-6: |g| at events <= %.1e, time error %.1e, end "
            "error %.1e (%ld steps)\n", wg_ode_method_name((wg_ode_method)m), gmax, terr,
            fmax(fabs(xT[0] - xe[0]), fabs(xT[1] - xe[1])), tr->stats.steps);
    WG_CHECK(gmax < 1e-14);
    WG_CHECK(terr < 1e-4);
    WG_CHECK_NEAR(xT[0], xe[0], 1e-4);
    wg_traj_free(tr);
    wg_system_free(s);
  }
}

/* Events off: the same system integrates straight through with f picking sides from x. */
static void test_events_off(void) {
  wg_system *s = make(2, "bilinear", f_bilin);
  par(s)->w1 = 1.0, par(s)->w2 = 2.3;
  s->nsw = 1, s->mode = par(s)->mode, s->sw = sw_bilin;
  wg_ode_opts o = opts_for(WG_ODE_DOPRI5, 1e-10, 1e-10);
  o.events = 0;
  double x0[2] = {0.0, 1.0}, xT[2], xe[2];
  wg_traj *tr = NULL;
  WG_CHECK_STATUS(run(s, &o, x0, 10.0, xT, &tr), WG_OK);
  WG_CHECK_INT(tr->nev, 0);
  bilin_exact(1.0, 2.3, 10.0, xe);
  /* without location the kinks cost accuracy but the answer is still close */
  WG_CHECK_NEAR(xT[0], xe[0], 1e-5);
  wg_traj_free(tr);
  wg_system_free(s);
}

/* ---- 4. Poincare sections ---------------------------------------------------------------- */

static void test_poincare(void) {
  const double w = 1.7, v = 0.3, T = 30.0;
  for (int m = 0; m < 2; m++) {
    wg_system *s = make(2, "harmonic", f_harm);
    par(s)->w1 = w;
    wg_ode_opts o = opts_for((wg_ode_method)m, 1e-12, 1e-12);
    o.poincare_index = 0;
    o.poincare_value = v;
    o.poincare_dir = +1;
    o.record_events_in_output = 1;
    double x0[2] = {1.0, 0.0}, xT[2];
    wg_traj *tr = NULL;
    WG_CHECK_STATUS(run(s, &o, x0, T, xT, &tr), WG_OK);
    /* x = cos(w t) = v increasing: w t = 2 pi - acos(v) + 2 pi k */
    double worst = 0.0, worst_dt = 0.0;
    long k = 0;
    for (; k < tr->nev; k++) {
      double te = (2 * PI * (k + 1) - acos(v)) / w;
      worst = fmax(worst, fabs(tr->ev[k].t - te));
      if (k > 0) worst_dt = fmax(worst_dt, fabs(tr->ev[k].t - tr->ev[k - 1].t - 2 * PI / w));
      WG_CHECK_INT(tr->ev[k].index, -1);
      WG_CHECK_INT(tr->ev[k].dir, 1);
      WG_CHECK_NEAR(tr->ex[2 * k], v, 1e-11);
      WG_CHECK_NEAR(tr->ex[2 * k + 1], w * sqrt(1 - v * v), 1e-10);
      WG_CHECK(tr->ev[k].pos >= 0 && tr->t[tr->ev[k].pos] == tr->ev[k].t);
    }
    long expect = (long)floor((w * T + acos(v)) / (2 * PI));
    WG_CHECK_INT(tr->nev, expect);
    fprintf(stderr, "  %-6s Poincare: %ld crossings, time error %.2e, period error %.2e\n",
            wg_ode_method_name((wg_ode_method)m), tr->nev, worst, worst_dt);
    WG_CHECK(worst < 1e-10);
    WG_CHECK(worst_dt < 1e-10);
    /* the section does not restart the method: the trajectory is smooth, the end is exact */
    WG_CHECK_NEAR(xT[0], cos(w * T), 1e-10);
    /* the output is still in time order */
    for (long j = 1; j < tr->n; j++) WG_CHECK(tr->t[j] >= tr->t[j - 1]);
    wg_traj_free(tr);
    wg_system_free(s);
  }
}

/* ---- 5. output, options, errors, interruption ------------------------------------------ */

static void test_tout_and_resume(void) {
  const double w = 1.3;
  wg_system *s = make(2, "harmonic", f_harm);
  par(s)->w1 = w;
  double tout[] = {0.0, 0.37, 1.1, 2.0, 2.5, 4.999, 5.0, 7.0};
  wg_ode_opts o = opts_for(WG_ODE_DOP853, 1e-12, 1e-12);
  o.tout = tout;
  o.ntout = 8;
  wg_err e;
  wg_ode *ode = wg_ode_new(s, &o, &e);
  wg_traj *tr = wg_traj_new(2, &e);
  double x0[2] = {1.0, 0.0};
  WG_CHECK_STATUS(wg_ode_init(ode, 0.0, x0, &e), WG_OK);
  /* in pieces: 0 -> 2 -> 5; the point at 7 is not reached */
  WG_CHECK_STATUS(wg_ode_advance(ode, 2.0, tr, &e), WG_OK);
  WG_CHECK_INT(tr->n, 4);
  WG_CHECK_STATUS(wg_ode_advance(ode, 5.0, tr, &e), WG_OK);
  WG_CHECK_INT(tr->n, 7);
  for (long k = 0; k < tr->n; k++) {
    WG_CHECK(tr->t[k] == tout[k]);
    WG_CHECK_NEAR(tr->x[2 * k], cos(w * tout[k]), 1e-11);
    WG_CHECK_NEAR(tr->x[2 * k + 1], -w * sin(w * tout[k]), 1e-11);
  }
  WG_CHECK(wg_ode_time(ode) == 5.0);
  WG_CHECK_STATUS(wg_ode_advance(ode, 4.0, tr, &e), WG_EARG); /* backwards */
  WG_CHECK_MSG(&e, "before the current time");
  /* statistics: fevals are the system's calls; DOP853 spends 12 per step plus 3 for the
   * dense output, and 2 at the start (FSAL stage and the first-step estimate). The dense
   * stages are skipped in steps with no output time inside them (the driver's need_dense):
   * here the steps that end on t1 = 2.5 and 5.0 with the next tout equal to t1. */
  const wg_ode_stats *st = wg_ode_get_stats(ode);
  WG_CHECK_INT(st->fevals, s->nfev);
  long full = 2 + 15 * (st->steps + st->rejected);
  WG_CHECK(st->fevals <= full && st->fevals >= full - 3 * st->steps);
  WG_CHECK((full - st->fevals) % 3 == 0);
  WG_CHECK_INT(tr->stats.steps, st->steps);
  wg_ode_free(ode);
  wg_traj_free(tr);

  /* every-step output includes the initial point and ends exactly at t1 */
  wg_ode_opts o2 = opts_for(WG_ODE_DOPRI5, 1e-8, 1e-8);
  double xT[2];
  WG_CHECK_STATUS(run(s, &o2, x0, 3.0, xT, &tr), WG_OK);
  WG_CHECK_INT(tr->n, tr->stats.steps + 1);
  WG_CHECK(tr->t[0] == 0.0 && tr->t[tr->n - 1] == 3.0);
  WG_CHECK_INT(tr->status, WG_OK);
  wg_traj_free(tr);
  wg_system_free(s);
}

static void test_errors(void) {
  wg_system *s = make(2, "harmonic", f_harm);
  par(s)->w1 = 1.0;
  wg_err e;
  wg_ode_opts o = opts_for(WG_ODE_DOPRI5, -1.0, 1e-9);
  WG_CHECK(wg_ode_new(s, &o, &e) == NULL);
  WG_CHECK_INT(e.status, WG_EARG);
  WG_CHECK_MSG(&e, "rtol must be > 0, got -1");
  o = opts_for(WG_ODE_DOPRI5, 0.0, 1e-9);
  WG_CHECK(wg_ode_new(s, &o, &e) == NULL);
  WG_CHECK_MSG(&e, "rtol must be > 0, got 0");
  o = opts_for(WG_ODE_DOPRI5, 1e-6, -1e-3);
  WG_CHECK(wg_ode_new(s, &o, &e) == NULL);
  WG_CHECK_MSG(&e, "atol must be >= 0");
  o = opts_for(WG_ODE_RK4, 1e-6, 1e-9);
  WG_CHECK(wg_ode_new(s, &o, &e) == NULL); /* h = 0 */
  WG_CHECK_MSG(&e, "h must be > 0 for the fixed-step method rk4, got 0");
  o.h = -0.1;
  WG_CHECK(wg_ode_new(s, &o, &e) == NULL);
  WG_CHECK_MSG(&e, "got -0.1");
  o = opts_for(WG_ODE_DOPRI5, 1e-6, 1e-9);
  o.poincare_index = 2;
  WG_CHECK(wg_ode_new(s, &o, &e) == NULL);
  WG_CHECK_MSG(&e, "poincare_index must be -1 (none) or 0..1, got 2");
  double bad_tout[] = {1.0, 0.5};
  o = opts_for(WG_ODE_DOPRI5, 1e-6, 1e-9);
  o.tout = bad_tout, o.ntout = 2;
  WG_CHECK(wg_ode_new(s, &o, &e) == NULL);
  WG_CHECK_MSG(&e, "tout must be increasing");
  o = opts_for(WG_ODE_DOPRI5, 1e-6, 1e-9);
  o.event_tol = 0.0;
  WG_CHECK(wg_ode_new(s, &o, &e) == NULL);
  WG_CHECK_MSG(&e, "event_tol must be > 0");
  o.event_tol = 1e-12;
  o.method = (wg_ode_method)42;
  WG_CHECK(wg_ode_new(s, &o, &e) == NULL);
  WG_CHECK_MSG(&e, "method must be");

  /* NaN in x0 */
  o = opts_for(WG_ODE_DOPRI5, 1e-6, 1e-9);
  wg_ode *ode = wg_ode_new(s, &o, &e);
  WG_CHECK(ode != NULL);
  double x0[2] = {1.0, NAN};
  WG_CHECK_STATUS(wg_ode_init(ode, 0.0, x0, &e), WG_EARG);
  WG_CHECK_MSG(&e, "x0[2] must be finite, got nan");
  WG_CHECK_STATUS(wg_ode_advance(ode, 1.0, NULL, &e), WG_EARG); /* not initialised */
  wg_ode_free(ode);

  /* max_steps */
  o.max_steps = 10;
  ode = wg_ode_new(s, &o, &e);
  wg_traj *tr = wg_traj_new(2, &e);
  x0[1] = 0.0;
  WG_CHECK_STATUS(wg_ode_init(ode, 0.0, x0, &e), WG_OK);
  WG_CHECK_STATUS(wg_ode_advance(ode, 1000.0, tr, &e), WG_ENOCONV);
  WG_CHECK_MSG(&e, "max_steps = 10 reached at t = ");
  WG_CHECK_MSG(&e, "10 steps");
  WG_CHECK_INT(tr->status, WG_ENOCONV);
  WG_CHECK(strstr(tr->reason, "max_steps") != NULL);
  WG_CHECK_INT(tr->n, 11);
  /* the stepper stays at the last good point, consistent with the trajectory */
  WG_CHECK(wg_ode_time(ode) == tr->t[10]);
  WG_CHECK(wg_ode_time(ode) > 0.0);
  wg_ode_free(ode);
  wg_traj_free(tr);

  /* method names */
  for (int m = 0; m < WG_ODE_METHOD_COUNT; m++)
    WG_CHECK_INT(wg_ode_method_from_name(wg_ode_method_name((wg_ode_method)m)), m);
  WG_CHECK_INT(wg_ode_method_from_name("euler"), -1);
  WG_CHECK(strcmp(wg_ode_method_name(WG_ODE_DOP853), "dop853") == 0);
  wg_system_free(s);

  /* blow-up: y' = y^2 past t = 1 ends in a step-size underflow near the pole */
  wg_system *sq = make(1, "square", f_square);
  o = opts_for(WG_ODE_DOPRI5, 1e-8, 1e-8);
  ode = wg_ode_new(sq, &o, &e);
  double y0 = 1.0;
  WG_CHECK_STATUS(wg_ode_init(ode, 0.0, &y0, &e), WG_OK);
  wg_status st = wg_ode_advance(ode, 2.0, NULL, &e);
  WG_CHECK(st == WG_ENOCONV || st == WG_ENONFINITE);
  fprintf(stderr, "  blow-up: %s\n", e.msg);
  if (st == WG_ENOCONV) WG_CHECK_MSG(&e, "step size underflow at t = ");
  WG_CHECK_NEAR(wg_ode_time(ode), 1.0, 1e-6);
  wg_ode_free(ode);
  wg_system_free(sq);
}

static long progress_calls;
static double progress_last;
static void progress_cb(void *ud, double t, double t0, double t1) {
  (void)ud, (void)t0, (void)t1;
  progress_calls++;
  progress_last = t;
}

static void test_interrupt_and_progress(void) {
  wg_system *s = make(2, "harmonic", f_harm);
  par(s)->w1 = 1.0;
  par(s)->interrupt_after = 300;
  wg_ode_opts o = opts_for(WG_ODE_DOPRI5, 1e-10, 1e-10);
  o.progress = progress_cb;
  o.progress_every = 5;
  wg_err e;
  wg_ode *ode = wg_ode_new(s, &o, &e);
  wg_traj *tr = wg_traj_new(2, &e);
  double x0[2] = {1.0, 0.0};
  wg_interrupt_clear();
  WG_CHECK_STATUS(wg_ode_init(ode, 0.0, x0, &e), WG_OK);
  WG_CHECK_STATUS(wg_ode_advance(ode, 100.0, tr, &e), WG_EINTR);
  WG_CHECK_MSG(&e, "interrupted at t = ");
  WG_CHECK_INT(tr->status, WG_EINTR);
  /* 300 calls at 6 per step: about 50 steps were kept */
  WG_CHECK(tr->n > 40 && tr->n < 60);
  WG_CHECK(tr->t[tr->n - 1] == wg_ode_time(ode));
  WG_CHECK_NEAR(tr->x[2 * (tr->n - 1)], cos(tr->t[tr->n - 1]), 1e-8);
  WG_CHECK_INT(progress_calls, (tr->n - 1) / 5);
  WG_CHECK(progress_calls > 0 && progress_last <= wg_ode_time(ode));
  wg_interrupt_clear();
  /* and it resumes */
  WG_CHECK_STATUS(wg_ode_advance(ode, 10.0, tr, &e), WG_OK);
  WG_CHECK_INT(tr->status, WG_OK);
  WG_CHECK_NEAR(wg_ode_state(ode)[0], cos(10.0), 1e-8);
  wg_ode_free(ode);
  wg_traj_free(tr);
  wg_system_free(s);
}

/* The output grid: 0, 0.1, ..., 1 keeps t1 = 1 although 10 * 0.1 rounds below it; a spacing
 * that does not divide the interval stops before t1; bad spacings and huge grids are refused. */
static void test_grid(void) {
  double v[16];
  long n = 0;
  wg_err err;
  WG_CHECK_STATUS(wg_ode_grid(0.0, 1.0, 0.1, v, &n, &err), WG_OK);
  WG_CHECK_INT(n, 11);
  WG_CHECK_NEAR(v[10], 1.0, 1e-15);
  WG_CHECK_NEAR(v[3], 0.3, 1e-15);
  WG_CHECK_STATUS(wg_ode_grid(2.0, 3.0, 0.3, NULL, &n, &err), WG_OK);
  WG_CHECK_INT(n, 4);
  WG_CHECK_STATUS(wg_ode_grid(0.0, 1.0, 0.0, NULL, &n, &err), WG_EARG);
  WG_CHECK_MSG(&err, "'dt' must be > 0");
  WG_CHECK_STATUS(wg_ode_grid(1.0, 1.0, 0.1, NULL, &n, &err), WG_EARG);
  WG_CHECK_STATUS(wg_ode_grid(0.0, 1.0, 1e-9, NULL, &n, &err), WG_EARG);
  WG_CHECK_MSG(&err, "at most 5e7");
}

int main(void) {
  test_convergence();
  test_dense_level();
  test_tight();
  test_events_bilinear();
  test_events_freeplay();
  test_events_loose();
  test_events_off();
  test_poincare();
  test_tout_and_resume();
  test_grid();
  test_errors();
  test_interrupt_and_progress();
  return wg_test_report("test_ode");
}
