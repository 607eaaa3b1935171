/* LCO extraction and amplitude spectra against signals whose answers are known in closed form
 * (or, for the two-harmonic signal, by Newton's method on the exact signal in the test).
 *
 * Records are sampled coarsely (about 20 points per period) at non-uniform times
 * t_{k+1} = t_k + (T / 20)(1 + 0.4 u_k), u_k pseudo-random in [-1, 1], so that no result can
 * come from a lucky alignment of samples with peaks or crossings. The tolerances are what the
 * method promises for such records: 1e-6 relative for period, amplitude, extremes and mean of a
 * converged LCO (phase folding makes ~40 cycles at 20 points per period act like 800 points
 * per period); the FFT's log-parabolic peak refinement with the Hann window to 1e-4 relative
 * on a record of ~200 periods; a bin-centred sine's amplitude exactly (1e-12). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wagner/lco.h"
#include "wg_test.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* A small deterministic generator (Knuth's MMIX LCG): u in [-1, 1]. */
static unsigned long long lcg_state = 12345;
static double urand(void) {
  lcg_state = lcg_state * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(lcg_state >> 11) / 9007199254740992.0 * 2 - 1;
}

typedef void (*signal_fn)(double t, const void *p, double *x);

/* Samples signal f (nx states) at non-uniform times with mean step h up to t_end. */
static long sample(signal_fn f, const void *p, int nx, double h, double t_end, double **tp,
                   double **xp) {
  long cap = (long)(t_end / (0.6 * h)) + 8, n = 0;
  double *t = malloc((size_t)cap * sizeof *t), *x = malloc((size_t)cap * nx * sizeof *x);
  double tk = 0;
  while (tk <= t_end && n < cap) {
    t[n] = tk;
    f(tk, p, x + n * nx);
    n++;
    tk += h * (1 + 0.4 * urand());
  }
  *tp = t, *xp = x;
  return n;
}

/* x0 = A (1 - e^{-t/tau}) sin(w t + phi) + c, x1 = 0.2 A (1 - e^{-t/tau}) cos(w t + phi) - 1 */
typedef struct { double A, w, phi, c, tau; } saturating;
static void sat_fn(double t, const void *pv, double *x) {
  const saturating *p = pv;
  double env = p->A * (1 - exp(-t / p->tau));
  x[0] = env * sin(p->w * t + p->phi) + p->c;
  x[1] = 0.2 * env * cos(p->w * t + p->phi) - 1;
}

/* x = a1 sin(w t) + a2 sin(2 w t + psi) + c */
typedef struct { double a1, a2, w, psi, c; } twoharm;
static double th_val(const twoharm *p, double t) {
  return p->a1 * sin(p->w * t) + p->a2 * sin(2 * p->w * t + p->psi) + p->c;
}
static double th_d1(const twoharm *p, double t) {
  return p->a1 * p->w * cos(p->w * t) + 2 * p->w * p->a2 * cos(2 * p->w * t + p->psi);
}
static double th_d2(const twoharm *p, double t) {
  return -p->a1 * p->w * p->w * sin(p->w * t) - 4 * p->w * p->w * p->a2 * sin(2 * p->w * t + p->psi);
}
static void th_fn(double t, const void *pv, double *x) { x[0] = th_val(pv, t); }

/* x = e^{sigma t} sin(w t) (+ c) */
typedef struct { double sigma, w, c; } expsin;
static void es_fn(double t, const void *pv, double *x) {
  const expsin *p = pv;
  x[0] = exp(p->sigma * t) * sin(p->w * t) + p->c;
}

/* x = sin(w1 t) + b sin(w2 t), w2 / w1 irrational */
typedef struct { double w1, w2, b; } quasi;
static void qp_fn(double t, const void *pv, double *x) {
  const quasi *p = pv;
  x[0] = sin(p->w1 * t) + p->b * sin(p->w2 * t);
}

static void test_saturating(void) {
  saturating p = {1.7, 2.3, 0.4, 0.35, 2.0};
  double T = 2 * M_PI / p.w, *t, *x;
  long n = sample(sat_fn, &p, 2, T / 20, 80 * T, &t, &x);
  wg_err err;
  wg_lco_opts o;
  wg_lco_opts_default(&o);
  wg_lco_result *r = NULL;
  WG_CHECK_STATUS(wg_lco_analyze(n, t, 2, x, &o, &r, &err), WG_OK);
  if (r == NULL) return;
  fprintf(stderr, "saturating (%ld samples): %s, %s\n  T = %.15g (exact %.15g), cycles %ld (fit %ld), "
          "max %.15g min %.15g amp %.15g mean %.15g; state 1 amp %.15g mean %.15g\n",
          n, wg_lco_kind_name(r->kind), r->reason, r->period, T, r->ncycles, r->ncycles_fit,
          r->xmax[0], r->xmin[0], r->amp[0], r->mean[0], r->amp[1], r->mean[1]);
  WG_CHECK_INT(r->kind, WG_LCO_LCO);
  WG_CHECK_INT(r->state, 0);
  WG_CHECK(r->folded);
  WG_CHECK(r->ncycles >= 38);
  WG_CHECK_NEAR(r->period, T, 1e-6 * T);
  WG_CHECK_NEAR(r->freq, 1 / T, 1e-6 / T);
  WG_CHECK_NEAR(r->omega, p.w, 1e-6 * p.w);
  WG_CHECK_NEAR(r->amp[0], p.A, 1e-6 * p.A);
  WG_CHECK_NEAR(r->xmax[0], p.c + p.A, 1e-6 * p.A);
  WG_CHECK_NEAR(r->xmin[0], p.c - p.A, 1e-6 * p.A);
  WG_CHECK_NEAR(r->mean[0], p.c, 1e-6 * p.c);
  WG_CHECK_NEAR(r->amp[1], 0.2 * p.A, 1e-6 * 0.2 * p.A);
  WG_CHECK_NEAR(r->mean[1], -1.0, 1e-6);
  /* the per-cycle peaks are quintic interpolations on the raw record (~2e-5 of A measured) */
  WG_CHECK_INT(r->npeaks, 4);
  for (int j = 0; j < r->npeaks; j++) {
    WG_CHECK_NEAR(r->peaks[j], p.c + p.A, 2e-4 * p.A);
    WG_CHECK_NEAR(r->troughs[j], p.c - p.A, 2e-4 * p.A);
  }
  WG_CHECK(r->rel_change <= 1e-3);
  wg_lco_result_free(r);

  /* the same with the exact Poincare times (upward crossings of c: w t + phi = 2 pi j) */
  double ev[200];
  long ne = 0;
  for (int j = 1; j < 200; j++) {
    double te = (2 * M_PI * j - p.phi) / p.w;
    if (te <= t[n - 1]) ev[ne++] = te;
  }
  o.events = ev, o.nevents = ne;
  WG_CHECK_STATUS(wg_lco_analyze(n, t, 2, x, &o, &r, &err), WG_OK);
  if (r) {
    fprintf(stderr, "  with events: T = %.15g, amp %.15g, mean %.15g\n", r->period, r->amp[0], r->mean[0]);
    WG_CHECK_INT(r->kind, WG_LCO_LCO);
    WG_CHECK_NEAR(r->period, T, 1e-12 * T);
    WG_CHECK_NEAR(r->amp[0], p.A, 1e-6 * p.A);
    WG_CHECK_NEAR(r->mean[0], p.c, 1e-6 * p.c);
    wg_lco_result_free(r);
  }
  /* choosing state 1 as reference gives the same period */
  wg_lco_opts_default(&o);
  o.state = 1;
  WG_CHECK_STATUS(wg_lco_analyze(n, t, 2, x, &o, &r, &err), WG_OK);
  if (r) {
    WG_CHECK_INT(r->state, 1);
    WG_CHECK_INT(r->kind, WG_LCO_LCO);
    WG_CHECK_NEAR(r->period, T, 1e-6 * T);
    wg_lco_result_free(r);
  }
  free(t), free(x);
}

/* Exact extremes of the two-harmonic signal over one period: scan densely, then Newton on x'. */
static void th_extremes(const twoharm *p, double *xmax, double *xmin) {
  double T = 2 * M_PI / p->w;
  *xmax = -INFINITY, *xmin = INFINITY;
  int m = 2000;
  for (int j = 0; j < m; j++) {
    double a = T * j / m, b = T * (j + 1) / m;
    if ((th_d1(p, a) > 0) == (th_d1(p, b) > 0)) continue;
    double s = 0.5 * (a + b);
    for (int it = 0; it < 50; it++) s -= th_d1(p, s) / th_d2(p, s);
    double v = th_val(p, s);
    if (v > *xmax) *xmax = v;
    if (v < *xmin) *xmin = v;
  }
}

static void test_two_harmonic(void) {
  /* a2 / a1 = 0.6 with this phase gives two local maxima per cycle of different height */
  twoharm p = {1.0, 0.6, 1.3, 0.9, -0.4};
  double T = 2 * M_PI / p.w, *t, *x, xmax, xmin;
  th_extremes(&p, &xmax, &xmin);
  /* 40 points per period: 20 per period of the second harmonic, as coarse as the sine above */
  long n = sample(th_fn, &p, 1, T / 40, 80 * T, &t, &x);
  int nloc = 0; /* local maxima of the dense signal in one period */
  for (int j = 0; j < 100000; j++) {
    double a = T * j / 1e5, b = T * (j + 1) / 1e5;
    if (th_d1(&p, a) > 0 && th_d1(&p, b) <= 0) nloc++;
  }
  WG_CHECK_INT(nloc, 2);
  wg_err err;
  wg_lco_result *r = NULL;
  WG_CHECK_STATUS(wg_lco_analyze(n, t, 1, x, NULL, &r, &err), WG_OK);
  if (r) {
    fprintf(stderr, "two harmonics: %s, %s\n  T = %.15g (exact %.15g), max %.15g (exact %.15g), "
            "min %.15g (exact %.15g), mean %.15g\n", wg_lco_kind_name(r->kind), r->reason,
            r->period, T, r->xmax[0], xmax, r->xmin[0], xmin, r->mean[0]);
    double A = 0.5 * (xmax - xmin);
    WG_CHECK_INT(r->kind, WG_LCO_LCO);
    WG_CHECK_NEAR(r->period, T, 1e-6 * T);
    WG_CHECK_NEAR(r->xmax[0], xmax, 1e-6 * A);
    WG_CHECK_NEAR(r->xmin[0], xmin, 1e-6 * A);
    WG_CHECK_NEAR(r->amp[0], A, 1e-6 * A);
    WG_CHECK_NEAR(r->mean[0], p.c, 1e-6 * fabs(p.c));
    wg_lco_result_free(r);
  }
  free(t), free(x);
}

static void test_decay_growth_quasi(void) {
  wg_err err;
  wg_lco_result *r = NULL;
  double *t, *x, w = 1.9, T = 2 * M_PI / w;
  /* a decaying oscillation still well above decay_tol: settling, monotone */
  expsin d = {-0.02, w, 0.5};
  long n = sample(es_fn, &d, 1, T / 20, 60 * T, &t, &x);
  WG_CHECK_STATUS(wg_lco_analyze(n, t, 1, x, NULL, &r, &err), WG_OK);
  if (r) {
    fprintf(stderr, "decaying: %s, %s\n", wg_lco_kind_name(r->kind), r->reason);
    WG_CHECK_INT(r->kind, WG_LCO_DECAYED);
    WG_CHECK(r->ncycles >= 25);
    WG_CHECK(r->rel_change > 1e-3);
    WG_CHECK_NEAR(r->period, T, 1e-3 * T); /* a damped sine's crossings of a level are not periodic */
    wg_lco_result_free(r);
  }
  free(t), free(x);
  /* decayed below decay_tol: settled */
  expsin d2 = {-1.0, w, 0.5};
  n = sample(es_fn, &d2, 1, T / 20, 60 * T, &t, &x);
  WG_CHECK_STATUS(wg_lco_analyze(n, t, 1, x, NULL, &r, &err), WG_OK);
  if (r) {
    fprintf(stderr, "decayed: %s, %s\n", wg_lco_kind_name(r->kind), r->reason);
    WG_CHECK_INT(r->kind, WG_LCO_DECAYED);
    WG_CHECK_INT(r->ncycles, 0);
    WG_CHECK(isnan(r->period));
    WG_CHECK_NEAR(r->mean[0], 0.5, 1e-12);
    wg_lco_result_free(r);
  }
  free(t), free(x);
  /* growing */
  expsin g = {0.02, w, 0.0};
  n = sample(es_fn, &g, 1, T / 20, 60 * T, &t, &x);
  WG_CHECK_STATUS(wg_lco_analyze(n, t, 1, x, NULL, &r, &err), WG_OK);
  if (r) {
    fprintf(stderr, "growing: %s, %s\n", wg_lco_kind_name(r->kind), r->reason);
    WG_CHECK_INT(r->kind, WG_LCO_GROWING);
    /* the last two peaks differ by (1 - e^{-sigma T}) of the last */
    WG_CHECK_NEAR(r->rel_change, 1 - exp(-g.sigma * T), 0.02 * (1 - exp(-g.sigma * T)));
    wg_lco_result_free(r);
  }
  free(t), free(x);
  /* quasi-periodic: w2 / w1 = golden ratio */
  quasi qp = {w, w * 0.5 * (1 + sqrt(5.0)), 0.45};
  n = sample(qp_fn, &qp, 1, T / 20, 120 * T, &t, &x);
  WG_CHECK_STATUS(wg_lco_analyze(n, t, 1, x, NULL, &r, &err), WG_OK);
  if (r) {
    fprintf(stderr, "quasi-periodic: %s, %s\n", wg_lco_kind_name(r->kind), r->reason);
    WG_CHECK_INT(r->kind, WG_LCO_UNSETTLED);
    wg_lco_result_free(r);
  }
  free(t), free(x);
  /* non-oscillatory approach to an equilibrium, and a non-oscillatory divergence */
  {
    double tt[200], xx[200];
    for (int k = 0; k < 200; k++) tt[k] = 0.1 * k, xx[k] = 2 + exp(-0.3 * tt[k]);
    WG_CHECK_STATUS(wg_lco_analyze(200, tt, 1, xx, NULL, &r, &err), WG_OK);
    if (r) {
      WG_CHECK_INT(r->kind, WG_LCO_DECAYED);
      WG_CHECK_INT(r->ncycles, 0);
      wg_lco_result_free(r);
    }
    for (int k = 0; k < 200; k++) xx[k] = exp(0.3 * tt[k]);
    WG_CHECK_STATUS(wg_lco_analyze(200, tt, 1, xx, NULL, &r, &err), WG_OK);
    if (r) {
      WG_CHECK_INT(r->kind, WG_LCO_GROWING);
      wg_lco_result_free(r);
    }
  }
  /* too few cycles to judge: unsettled */
  {
    double tt[60], xx[60];
    for (int k = 0; k < 60; k++) tt[k] = 0.1 * k, xx[k] = sin(2 * M_PI * tt[k] / 1.2);
    WG_CHECK_STATUS(wg_lco_analyze(60, tt, 1, xx, NULL, &r, &err), WG_OK);
    if (r) {
      WG_CHECK_INT(r->kind, WG_LCO_UNSETTLED);
      WG_CHECK(strstr(r->reason, "cycles") != NULL);
      wg_lco_result_free(r);
    }
  }
}

/* ---- window edges on peaks ------------------------------------------------------------------
 * Records built so that the discrete maxima are as poor as they can be while a window edge
 * sits on or next to a peak: uniform steps h = T / N (N = 10 to 50 points per period), every
 * interior peak of the reference state midway between two samples, two cycles of record before
 * the window, and three edge variants: (0) an extra sample on t_skip = a peak and the record's
 * last sample on a later peak; (1) the window's first sample 0.1 h after a peak; (2) the
 * record's last sample 0.1 h before a peak (as an integrator's final short step puts it).
 *
 * Signals, theta = w (t - tp) + pi / 2 with tp a peak time:
 *   sine:      x0 = c + A sin theta, x1 = B cos theta (x1's extremes sit on x0's upward
 *              crossings, i.e. on the ends of the whole-cycle span);
 *   harmonics: x0 = c + A (sin theta + a2 cos 2 theta + a3 sin 3 theta), x1 = B cos theta.
 *              x0' = A w cos theta (1 + 3 a3 - 4 a2 s - 12 a3 s^2), s = sin theta, and the bracket
 *              stays > 0 on [-1, 1] when 1 - 9 a3 - 4 a2 > 0, so the only extremes are at
 *              theta = +-pi/2: max c + A (1 - a2 - a3), min c - A (1 + a2 - a3), amp A (1 - a3),
 *              mean c (asymmetric: a2 = 0.1, a3 = 0.04 give max c + 0.86 A, min c - 1.06 A).
 * Two paths: (1) 3 whole reference cycles with npeaks = 8: UNSETTLED, extremes over the whole
 * cycles of the raw record; (2) 39 cycles with a step within 1e-5 of T / N: LCO, folded (the
 * phases of successive cycles drift by 1e-5 of a period, so the fold bunches them into N tight
 * clusters, no denser than the raw record).
 *
 * Accuracy expected: the extremes are the quintic through the 6 samples about the discrete
 * extreme, whose error is the interpolation remainder f^(6)(xi) / 6! prod (s - s_i); with the
 * peak midway between two samples prod = (h/2)^2 (3h/2)^2 (5h/2)^2 = (225/64) h^6, so a
 * harmonic a_k sin(k w t) contributes (225/46080) a_k (2 pi k / N)^6: for the sine 2.99e-4 A at
 * N = 10, 4.67e-6 A at 20, 1.96e-8 A at 50 (measured: 2.82e-4, 4.62e-6, 1.92e-8, on both paths).
 * The tests allow twice the sum over the harmonics (amp_tol). The mean (the septic integral over
 * whole cycles) is far better (measured <= 1e-8 A) and is held to the same tolerance.
 *
 * The old lco.c on these records (printed by this test when linked with it):
 *   path 1, edge 2: the window max was the last sample itself, A (1 - cos(2 pi 0.1 / N)) low:
 *     sine max 1.97e-3 A low at N = 10, 4.93e-4 at 20, 7.90e-5 at 50 (amp 1.13e-3, 2.49e-4,
 *     3.95e-5 low); harmonics max 1.19e-4, 5.27e-5, 1.90e-5 low at N = 20, 30, 50. Edges 0 and 1
 *     passed: the old refinement reached over t_skip into the samples before it, and an edge
 *     sample on the peak is the peak.
 *   path 2: the old fold's cubic through 4 nodes of one cluster failed its overshoot safeguard
 *     and fell back to the discrete extreme, or (few distinct phases) was the cubic on N
 *     points: sine amp 3.53e-3 A low at N = 10, 2.26e-4 at 20, 1.84e-3 at 50; harmonics amp
 *     4.6e-4 A high (max 8.1e-4 high) at N = 20, 1.18e-3 low at 50 (min 1.9e-3 off). Such a
 *     step is what a fixed output step close to T / N gives (the delay-ROM DDE records of
 *     delay_rom_spec.lua: amp 9.7e-4 low before, 6e-8 of the raw record's after).
 */
static double amp_tol(int N, const double *ak, int nk) {
  double s = 0;
  for (int k = 1; k <= nk; k++) s += fabs(ak[k - 1]) * pow(2 * M_PI * k / N, 6);
  return 2 * 225.0 / 46080.0 * s;
}

typedef struct {
  double c, A, B, a2, a3, w, tp;
} edge_sig;

static void edge_fn(double t, const edge_sig *p, double *x) {
  double th = p->w * (t - p->tp) + M_PI / 2;
  x[0] = p->c + p->A * (sin(th) + p->a2 * cos(2 * th) + p->a3 * sin(3 * th));
  x[1] = p->B * cos(th);
}

/* Uniform samples k h from 0, except: none within 0.3 h of ts or after te - 0.3 h, plus samples
 * at ts and te (the last). */
static long edge_record(const edge_sig *p, double h, double ts, double te, double **tp, double **xp) {
  long cap = (long)(te / h) + 4, n = 0;
  double *t = malloc((size_t)cap * sizeof *t), *x = malloc((size_t)cap * 2 * sizeof *x);
  int put_ts = 0;
  for (long k = 0;; k++) {
    double tk = k * h;
    if (tk > te - 0.3 * h) break;
    if (!put_ts && tk > ts - 0.3 * h) {
      t[n++] = ts, put_ts = 1;
      if (tk < ts + 0.3 * h) continue;
    }
    t[n++] = tk;
  }
  t[n++] = te;
  for (long k = 0; k < n; k++) edge_fn(t[k], p, x + 2 * k);
  *tp = t, *xp = x;
  return n;
}

static void test_window_edges(void) {
  const double T = 2.3;
  struct { int harm, N; double eps; int ncyc, npeaks; } cases[] = {
      /* path 1: 4 peaks apart (3 whole reference cycles), npeaks 8: UNSETTLED, no folding */
      {0, 10, 0, 4, 8}, {0, 20, 0, 4, 8}, {0, 50, 0, 4, 8},
      {1, 20, 0, 4, 8}, {1, 30, 0, 4, 8}, {1, 50, 0, 4, 8},
      /* path 2: 40 cycles, a step within 1e-5 of T / N: LCO, folded */
      {0, 10, 1e-5, 40, 4}, {0, 20, 1e-5, 40, 4}, {0, 50, 1e-5, 40, 4},
      {1, 20, 1e-5, 40, 4}, {1, 50, 1e-5, 40, 4},
  };
  for (size_t ci = 0; ci < sizeof cases / sizeof *cases; ci++) {
    /* the edges: 0 both exactly on a peak; 1 the window's first sample 0.1 h after a peak (the
     * record ends elsewhere); 2 the record's last sample 0.1 h before a peak (the window starts
     * elsewhere) */
    for (int di = 0; di < 3; di++) {
      int N = cases[ci].N, harm = cases[ci].harm;
      double h = T / N * (1 + cases[ci].eps);
      edge_sig p = {0.25, 1.3, 0.7, harm ? 0.1 : 0, harm ? 0.04 : 0, 2 * M_PI / T, 0};
      /* peaks at tp + j T; tp midway between samples 2N and 2N + 1 (two cycles of transient) */
      p.tp = (2 * N + 0.5) * h;
      double ts = p.tp + (di == 1 ? 0.1 * h : di == 2 ? 0.37 * T : 0);
      double te = p.tp + cases[ci].ncyc * T + (di == 1 ? 0.37 * T : di == 2 ? -0.1 * h : 0);
      double *t, *x;
      long n = edge_record(&p, h, ts, te, &t, &x);
      double ak[3] = {1, p.a2, p.a3}, one = 1;
      double xmax = p.c + p.A * (1 - p.a2 - p.a3), xmin = p.c - p.A * (1 + p.a2 - p.a3);
      /* relative to A (x0) and B (x1) */
      double amp = p.A * (1 - p.a3), tol = amp_tol(N, ak, harm ? 3 : 1), tol1 = amp_tol(N, &one, 1);
      wg_lco_opts o;
      wg_lco_opts_default(&o);
      o.t_skip = ts;
      o.npeaks = cases[ci].npeaks;
      wg_lco_result *r = NULL;
      wg_err err;
      WG_CHECK_STATUS(wg_lco_analyze(n, t, 2, x, &o, &r, &err), WG_OK);
      if (r) {
        fprintf(stderr, "edges %s N %d eps %g edge %d: %s fold %d ncyc %ld | x0 max %+.2e min %+.2e "
                "amp %+.2e mean %+.2e (tol %.2e) | x1 amp %+.2e (tol %.2e)\n", harm ? "harm" : "sine", N,
                cases[ci].eps, di, wg_lco_kind_name(r->kind), r->folded, r->ncycles,
                (r->xmax[0] - xmax) / p.A, (r->xmin[0] - xmin) / p.A, (r->amp[0] - amp) / p.A,
                (r->mean[0] - p.c) / p.A, tol, (r->amp[1] - p.B) / p.B, tol1);
        int fold = cases[ci].eps > 0;
        WG_CHECK_INT(r->kind, fold ? WG_LCO_LCO : WG_LCO_UNSETTLED);
        WG_CHECK_INT(r->folded, fold);
        WG_CHECK_INT(r->state, 0);
        WG_CHECK_NEAR(r->xmax[0], xmax, tol * p.A);
        WG_CHECK_NEAR(r->xmin[0], xmin, tol * p.A);
        WG_CHECK_NEAR(r->amp[0], amp, tol * p.A);
        WG_CHECK_NEAR(r->mean[0], p.c, tol * p.A);
        WG_CHECK_NEAR(r->amp[1], p.B, tol1 * p.B);
        WG_CHECK_NEAR(r->mean[1], 0.0, tol1 * p.B);
        wg_lco_result_free(r);
      }
      free(t), free(x);
    }
  }
}

static void test_spectrum(void) {
  wg_err err;
  wg_spectrum_opts o;
  wg_spectrum *sp = NULL;
  long N = 4096;
  double dt = 0.01, *t = malloc((size_t)N * sizeof *t), *x = malloc((size_t)N * 2 * sizeof *x);
  /* a non-integer number of periods: 200.37 in the record */
  double f0 = 200.37 / (N * dt);
  for (long k = 0; k < N; k++) {
    t[k] = k * dt;
    x[2 * k] = 0.3;                                   /* state 0: a constant (ignored) */
    x[2 * k + 1] = 0.8 * sin(2 * M_PI * f0 * t[k] + 0.3) + 5; /* state 1, with an offset */
  }
  wg_spectrum_opts_default(&o);
  WG_CHECK_STATUS(wg_spectrum_compute(N, t, x + 1, 2, &o, &sp, &err), WG_OK);
  if (sp) {
    fprintf(stderr, "spectrum (Hann): f_peak %.10g (exact %.10g, rel err %.2e), amp_peak %.6g, bin %ld\n",
            sp->freq_peak, f0, fabs(sp->freq_peak - f0) / f0, sp->amp_peak, sp->kpeak);
    WG_CHECK_INT(sp->nf, N / 2 + 1);
    WG_CHECK_NEAR(sp->df, 1.0 / (N * dt), 1e-15);
    WG_CHECK_INT(sp->kpeak, 200);
    WG_CHECK_NEAR(sp->freq_peak, f0, 1e-4 * f0);
    WG_CHECK_NEAR(sp->amp_peak, 0.8, 1e-2 * 0.8);
    WG_CHECK(sp->amp[0] < 1e-2); /* the offset of 5 was removed (what is left is the partial period) */
    wg_spectrum_free(sp);
  }
  /* bin-centred sine: exact amplitude with and without the window */
  double fb = 50.0 / (N * dt);
  for (long k = 0; k < N; k++) x[2 * k + 1] = 1.3 * sin(2 * M_PI * fb * t[k] + 0.7);
  for (int hann = 0; hann <= 1; hann++) {
    o.hann = hann;
    WG_CHECK_STATUS(wg_spectrum_compute(N, t, x + 1, 2, &o, &sp, &err), WG_OK);
    if (sp) {
      fprintf(stderr, "bin-centred (hann %d): amp[50] = %.17g, amp[49] = %.3g, f_peak %.17g\n", hann,
              sp->amp[50], sp->amp[49], sp->freq_peak);
      WG_CHECK_INT(sp->kpeak, 50);
      WG_CHECK_NEAR(sp->amp[50], 1.3, 1e-12);
      WG_CHECK_NEAR(sp->amp[49], hann ? 0.65 : 0.0, 1e-12); /* Hann: half in each neighbour */
      WG_CHECK_NEAR(sp->amp[48], 0.0, 1e-12);
      WG_CHECK_NEAR(sp->freq[50], fb, 1e-13);
      wg_spectrum_free(sp);
    }
  }
  /* non-uniform record: refused unless resampled; resampled, the frequency is found */
  long n2 = 0;
  double *t2 = malloc(8000 * sizeof *t2), *x2 = malloc(8000 * sizeof *x2), tk = 0;
  double f2 = 1.37, h2 = 1.0 / (f2 * 25);
  while (tk < 150 / f2 && n2 < 8000) {
    t2[n2] = tk;
    x2[n2] = cos(2 * M_PI * f2 * tk);
    n2++;
    tk += h2 * (1 + 0.3 * urand());
  }
  wg_spectrum_opts_default(&o);
  WG_CHECK_STATUS(wg_spectrum_compute(n2, t2, x2, 1, &o, &sp, &err), WG_EARG);
  WG_CHECK_MSG(&err, "times are not uniform");
  WG_CHECK(sp == NULL);
  o.resample = 1;
  o.nresample = 4096;
  WG_CHECK_STATUS(wg_spectrum_compute(n2, t2, x2, 1, &o, &sp, &err), WG_OK);
  if (sp) {
    fprintf(stderr, "resampled: f_peak %.10g (exact %.10g, rel err %.2e), amp_peak %.6g\n", sp->freq_peak,
            f2, fabs(sp->freq_peak - f2) / f2, sp->amp_peak);
    WG_CHECK_INT(sp->nsamples, 4096);
    WG_CHECK_NEAR(sp->freq_peak, f2, 2e-4 * f2);
    wg_spectrum_free(sp);
  }
  /* bad input */
  WG_CHECK_STATUS(wg_spectrum_compute(3, t, x, 1, &o, &sp, &err), WG_EARG);
  WG_CHECK_MSG(&err, "n = 3 samples: need at least 4");
  WG_CHECK_STATUS(wg_spectrum_compute(N, t, x, 0, &o, &sp, &err), WG_EARG);
  WG_CHECK_MSG(&err, "stride = 0");
  x[2 * 7] = NAN;
  WG_CHECK_STATUS(wg_spectrum_compute(N, t, x, 2, &o, &sp, &err), WG_ENONFINITE);
  WG_CHECK_MSG(&err, "x sample 7");
  o.nresample = 2;
  WG_CHECK_STATUS(wg_spectrum_compute(n2, t2, x2, 1, &o, &sp, &err), WG_EARG);
  WG_CHECK_MSG(&err, "nresample = 2");
  free(t), free(x), free(t2), free(x2);
}

static void test_bad_input(void) {
  wg_err err;
  wg_lco_result *r = (wg_lco_result *)&err; /* must be reset to NULL on failure */
  wg_lco_opts o;
  wg_lco_opts_default(&o);
  double t[10], x[20];
  for (int k = 0; k < 10; k++) t[k] = k, x[2 * k] = sin(k), x[2 * k + 1] = cos(k);
  WG_CHECK_STATUS(wg_lco_analyze(3, t, 2, x, &o, &r, &err), WG_EARG);
  WG_CHECK_MSG(&err, "n = 3 samples: need at least 4");
  WG_CHECK(r == NULL);
  WG_CHECK_STATUS(wg_lco_analyze(10, t, 0, x, &o, &r, &err), WG_EARG);
  WG_CHECK_MSG(&err, "nx = 0");
  t[5] = t[4];
  WG_CHECK_STATUS(wg_lco_analyze(10, t, 2, x, &o, &r, &err), WG_EARG);
  WG_CHECK_MSG(&err, "times must increase strictly: t[5] = 4 <= t[4] = 4");
  t[5] = NAN;
  WG_CHECK_STATUS(wg_lco_analyze(10, t, 2, x, &o, &r, &err), WG_ENONFINITE);
  WG_CHECK_MSG(&err, "t[5] is nan");
  t[5] = 5;
  x[2 * 6 + 1] = NAN;
  WG_CHECK_STATUS(wg_lco_analyze(10, t, 2, x, &o, &r, &err), WG_ENONFINITE);
  WG_CHECK_MSG(&err, "x[13] (sample 6, state 1, t = 6) is nan");
  x[2 * 6 + 1] = cos(6);
  o.state = 2;
  WG_CHECK_STATUS(wg_lco_analyze(10, t, 2, x, &o, &r, &err), WG_EARG);
  WG_CHECK_MSG(&err, "state = 2 is out of range (nx = 2");
  wg_lco_opts_default(&o);
  o.t_skip = 7.5;
  WG_CHECK_STATUS(wg_lco_analyze(10, t, 2, x, &o, &r, &err), WG_EARG);
  WG_CHECK_MSG(&err, "only 2 samples at t >= t_skip = 7.5");
  wg_lco_opts_default(&o);
  o.tol = 0;
  WG_CHECK_STATUS(wg_lco_analyze(10, t, 2, x, &o, &r, &err), WG_EARG);
  WG_CHECK_MSG(&err, "tol = 0");
  wg_lco_opts_default(&o);
  o.npeaks = 1;
  WG_CHECK_STATUS(wg_lco_analyze(10, t, 2, x, &o, &r, &err), WG_EARG);
  WG_CHECK_MSG(&err, "npeaks = 1");
  wg_lco_opts_default(&o);
  o.decay_tol = -1;
  WG_CHECK_STATUS(wg_lco_analyze(10, t, 2, x, &o, &r, &err), WG_EARG);
  WG_CHECK_MSG(&err, "decay_tol = -1");
  wg_lco_opts_default(&o);
  double ev[3] = {1, 3, 2};
  o.events = ev, o.nevents = 3;
  WG_CHECK_STATUS(wg_lco_analyze(10, t, 2, x, &o, &r, &err), WG_EARG);
  WG_CHECK_MSG(&err, "events[2] = 2 <= events[1] = 3");
  WG_CHECK(r == NULL);
  WG_CHECK_STATUS(wg_lco_analyze(10, t, 2, x, NULL, NULL, &err), WG_EARG);
  WG_CHECK(strcmp(wg_lco_kind_name(WG_LCO_LCO), "lco") == 0);
  WG_CHECK(strcmp(wg_lco_kind_name(WG_LCO_UNSETTLED), "unsettled") == 0);
}

/* The reference state among the coordinates (ncoord): state 1 swings ten times more than the
 * coordinate state 0, so the automatic choice takes state 1 and ncoord = 1 takes state 0; both
 * give the period of the sine, 2 pi. */
static void test_reference_coordinate(void) {
  long n = 2000;
  double *t = malloc(sizeof(double) * (size_t)n), *x = malloc(sizeof(double) * 2 * (size_t)n);
  for (long k = 0; k < n; k++) {
    t[k] = 0.05 * (double)k;
    x[2 * k] = sin(t[k]);
    x[2 * k + 1] = 10.0 * cos(t[k]);
  }
  wg_lco_opts o;
  wg_lco_opts_default(&o);
  wg_err err;
  wg_lco_result *r = NULL;
  WG_CHECK_STATUS(wg_lco_analyze(n, t, 2, x, &o, &r, &err), WG_OK);
  if (r) WG_CHECK_INT(r->state, 1);
  wg_lco_result_free(r);
  o.ncoord = 1;
  r = NULL;
  WG_CHECK_STATUS(wg_lco_analyze(n, t, 2, x, &o, &r, &err), WG_OK);
  if (r) {
    WG_CHECK_INT(r->state, 0);
    WG_CHECK_NEAR(r->period, 2 * M_PI, 1e-6);
  }
  wg_lco_result_free(r);
  free(t), free(x);
}

int main(void) {
  test_saturating();
  test_two_harmonic();
  test_decay_growth_quasi();
  test_window_edges();
  test_spectrum();
  test_bad_input();
  test_reference_coordinate();
  return wg_test_report("test_lco");
}
