/* Limit-cycle extraction and amplitude spectra (wagner/lco.h has the method in full).
 *
 * Everything local is done with one tool: the polynomial through a few neighbouring samples
 * (4 to 8), written in monomial form about a nearby sample so that its extrema, roots and
 * integral are exact closed forms. It serves for crossings (root), peaks (maximum), the mean
 * (integral) and the resampling of the spectrum (value). */
#include "wagner/lco.h"

#include <fftw3.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Stencil sizes (interpolation nodes) of the local polynomials on the raw record, chosen by
 * measurement on sines sampled at 20 non-uniform points per period (spacing +-40 %), over 16
 * random samplings:
 *   crossings   6 (quintic): period errors <= 4e-8 relative (the cubic: 2.4e-7)
 *   peaks       6 (quintic): single-peak errors 2e-5 of the amplitude (the cubic: 7e-4,
 *               which alone would defeat the default tol = 1e-3 at 15 points per period)
 *   means       8 (septic):  errors 5e-8 of the amplitude over whole cycles (quintic: 5e-7)
 * The folded phase of an LCO uses the quintic too (fold_extreme): a step that nearly divides
 * the period folds the cycles onto few distinct phases, no denser than the raw record, where
 * the cubic was measured 3.5e-3 low at 10 points per period (the quintic: 2.8e-4, as on the
 * raw record). Stencils shrink near the ends of a short record. */
#define LCO_CROSS_NODES 6
#define LCO_PEAK_NODES 6
#define LCO_MEAN_NODES 8

/* ---- local interpolating polynomials ------------------------------------------------------ */

/* p(t) = a[0] + a[1] s + ... + a[m-1] s^(m-1), s = t - t0, through (tt[i], yy[i]), i < m <= 8:
 * Newton divided differences on the shifted nodes, then expanded by nested multiplication.
 * The nodes lie within a few steps of t0, so the expansion loses nothing to cancellation. */
#define WG_MAXNODES 8
static void poly_fit(int m, const double *tt, const double *yy, double t0, double *a) {
  double sv[WG_MAXNODES] = {0}, c[WG_MAXNODES] = {0};
  for (int i = 0; i < m; i++) {
    sv[i] = tt[i] - t0;
    c[i] = yy[i];
  }
  for (int j = 1; j < m; j++)
    for (int i = m - 1; i >= j; i--) c[i] = (c[i] - c[i - 1]) / (sv[i] - sv[i - j]);
  for (int i = 0; i < m; i++) a[i] = 0;
  a[0] = c[m - 1];
  for (int j = m - 2, deg = 0; j >= 0; j--, deg++) { /* a <- a (s - s_j) + c_j */
    for (int i = deg + 1; i >= 1; i--) a[i] = a[i - 1] - sv[j] * a[i];
    a[0] = -sv[j] * a[0] + c[j];
  }
}

static double poly_val(int m, const double *a, double s) {
  double v = 0;
  for (int i = m - 1; i >= 0; i--) v = v * s + a[i];
  return v;
}

static double poly_der(int m, const double *a, double s) {
  double v = 0;
  for (int i = m - 1; i >= 1; i--) v = v * s + i * a[i];
  return v;
}

/* Antiderivative of p, zero at s = 0. */
static double poly_prim(int m, const double *a, double s) {
  double v = 0;
  for (int i = m - 1; i >= 0; i--) v = v * s + a[i] / (i + 1);
  return v * s;
}

/* The largest of sg * p over [lo, hi] (sg = +1: maximum, -1: minimum), returned as p's value:
 * the endpoints, s = 0, and every stationary point where sg p' turns from + to - on a scan of
 * 8 subintervals, each bisected to machine precision (robust for any degree used here). */
static double poly_extreme(int m, const double *a, double lo, double hi, double sg) {
  double best = poly_val(m, a, 0), v;
  v = poly_val(m, a, lo);
  if (sg * v > sg * best) best = v;
  v = poly_val(m, a, hi);
  if (sg * v > sg * best) best = v;
  const int nscan = 8;
  double sa = lo, da = sg * poly_der(m, a, lo);
  for (int j = 1; j <= nscan; j++) {
    double sb = lo + (hi - lo) * j / nscan, db = sg * poly_der(m, a, sb);
    if (da > 0 && db <= 0) {
      double l = sa, h = sb;
      for (int it = 0; it < 200 && h - l > 2 * DBL_EPSILON * (fabs(l) + fabs(h)); it++) {
        double mid = 0.5 * (l + h);
        if (sg * poly_der(m, a, mid) > 0) l = mid; else h = mid;
      }
      v = poly_val(m, a, 0.5 * (l + h));
      if (sg * v > sg * best) best = v;
    }
    sa = sb, da = db;
  }
  return best;
}

/* A sampled sequence: n points tt[k], values y[k * stride]. */
typedef struct seq {
  const double *tt, *y;
  long n, stride;
} seq;

static double sy(const seq *q, long k) { return q->y[k * q->stride]; }

/* The polynomial through the m samples k0..k0+m-1 (shifted to lie inside the sequence, and
 * m reduced to n if the sequence is shorter), about t0 = tt[kc]. Returns the m used. */
static int seq_poly(const seq *q, int m, long k0, long kc, double *a) {
  if (m > q->n) m = (int)q->n;
  if (k0 > q->n - m) k0 = q->n - m;
  if (k0 < 0) k0 = 0;
  double tt[WG_MAXNODES] = {0}, yy[WG_MAXNODES] = {0};
  for (int i = 0; i < m; i++) {
    tt[i] = q->tt[k0 + i];
    yy[i] = sy(q, k0 + i);
  }
  poly_fit(m, tt, yy, q->tt[kc], a);
  return m;
}

/* The centred polynomial of order m (m nodes, m even) for interval [tt[k], tt[k+1]]:
 * nodes k - m/2 + 1 .. k + m/2, about tt[k]. */
static int seq_interval_poly(const seq *q, int m, long k, double *a) {
  return seq_poly(q, m, k - m / 2 + 1, k, a);
}

/* The interval holding tq: tt[lo] <= tq < tt[lo + 1] (clamped to the first and last). */
static long seq_find(const seq *q, double tq) {
  long lo = 0, hi = q->n - 1;
  while (hi - lo > 1) {
    long mid = lo + (hi - lo) / 2;
    if (q->tt[mid] <= tq) lo = mid; else hi = mid;
  }
  return lo;
}

/* Value at tq (inside the sequence's span) by the interval cubic. */
static double seq_interp(const seq *q, double tq) {
  double a[WG_MAXNODES];
  long k = seq_find(q, tq);
  int m = seq_interval_poly(q, 4, k, a);
  return poly_val(m, a, tq - q->tt[k]);
}

/* How far a smooth extreme near sample k (sg = +1 maximum, -1 minimum) can stand beyond x_k:
 * the spread of the 4 samples k-1..k+2 (right = 1, when the neighbour after k is the larger
 * in sg) or k-2..k+1 (right = 0) nearest it, clipped to the sequence. */
static double seq_reach(const seq *q, long k, double sg, int *right) {
  double yk = sy(q, k);
  *right = k + 1 < q->n && (k == 0 || sg * sy(q, k + 1) > sg * sy(q, k - 1));
  double lo = yk, hi = yk;
  for (long j = *right ? k - 1 : k - 2; j <= (*right ? k + 2 : k + 1); j++)
    if (j >= 0 && j < q->n) lo = fmin(lo, sy(q, j)), hi = fmax(hi, sy(q, j));
  return hi - lo;
}

/* Refines a discrete extreme at sample k (sg = +1 maximum, -1 minimum) with the polynomial
 * through m samples around it (m = 4: cubic, m = 6: quintic), the stencil shifted towards
 * the larger neighbour so that the true extreme lies in its middle, extremised over the two
 * intervals beside the sample, [tt[k-1], tt[k+1]], clipped to [ta, tb] (which holds tt[k];
 * pass -INFINITY, INFINITY for no clipping) and to the sequence. A safeguard against
 * overshoot at a kink (non-smooth data): a refinement may pass x_k by no more than
 * seq_reach (a smooth extreme cannot stand further out than that), else the cubic is tried,
 * else x_k is kept. So the result never passes x_k by more than seq_reach in sg. */
static double seq_refine_extreme(const seq *q, long k, double sg, int m, double ta, double tb) {
  double yk = sy(q, k);
  if (q->n < 2) return yk;
  int right;
  double lim = seq_reach(q, k, sg, &right);
  double slo = (k > 0 ? fmax(q->tt[k - 1], ta) : q->tt[k]) - q->tt[k];
  double shi = (k + 1 < q->n ? fmin(q->tt[k + 1], tb) : q->tt[k]) - q->tt[k];
  for (; m >= 4; m -= 2) {
    double a[WG_MAXNODES];
    long k0 = right ? k - m / 2 + 1 : k - m / 2;
    int mu = seq_poly(q, m, k0, k, a);
    double v = poly_extreme(mu, a, slo, shi, sg);
    if (sg * (v - yk) <= lim) return sg * v > sg * yk ? v : yk;
  }
  return yk;
}

/* The extreme (sg = +1 maximum, -1 minimum) over [ta, tb] of the local interpolant of the
 * samples, where ka..kb (ka <= kb) are the samples inside [ta, tb]. Candidates: every sample
 * of ka..kb that is a discrete local extreme (neighbours outside the span included), and the
 * span's first and last samples, whose local extreme may lie beyond the span's edge; each is
 * refined by seq_refine_extreme clipped to [ta, tb], and the largest in sg is returned. A
 * candidate that cannot beat the best so far by its reach (seq_reach bounds every
 * refinement) is skipped, so the cost is about one refinement per cycle. The discrete
 * extreme of the span is refined first. */
static double seq_span_extreme(const seq *q, long ka, long kb, double ta, double tb, double sg) {
  long kx = ka;
  for (long k = ka + 1; k <= kb; k++)
    if (sg * sy(q, k) > sg * sy(q, kx)) kx = k;
  double best = seq_refine_extreme(q, kx, sg, LCO_PEAK_NODES, ta, tb);
  for (long k = ka; k <= kb; k++) {
    double yk = sy(q, k);
    if (k == kx) continue;
    if (k != ka && k != kb &&
        !((k == 0 || sg * yk >= sg * sy(q, k - 1)) && (k + 1 >= q->n || sg * yk >= sg * sy(q, k + 1))))
      continue;
    int right;
    if (sg * yk + seq_reach(q, k, sg, &right) <= sg * best) continue;
    double v = seq_refine_extreme(q, k, sg, LCO_PEAK_NODES, ta, tb);
    if (sg * v > sg * best) best = v;
  }
  return best;
}

/* The samples inside [ta, tb]: *ka = the first with tt >= ta, *kb = the last with tt <= tb.
 * Returns 0 if there is none. */
static int seq_span(const seq *q, double ta, double tb, long *ka, long *kb) {
  long a = seq_find(q, ta);
  if (q->tt[a] < ta) a++;
  long b = seq_find(q, tb);
  if (b + 1 < q->n && q->tt[b + 1] <= tb) b++;
  if (q->tt[b] > tb) b--;
  *ka = a, *kb = b;
  return a <= b && a < q->n && b >= 0;
}

/* Integral over [ta, tb] (inside the span) of the piecewise centred polynomial with m nodes
 * (each interval integrated with its own centred stencil). */
static double seq_integral(const seq *q, int m, double ta, double tb) {
  double sum = 0, a[WG_MAXNODES];
  for (long k = seq_find(q, ta); k < q->n - 1 && q->tt[k] < tb; k++) {
    double s0 = fmax(ta, q->tt[k]) - q->tt[k], s1 = fmin(tb, q->tt[k + 1]) - q->tt[k];
    if (s1 <= s0) continue;
    int mu = seq_interval_poly(q, m, k, a);
    sum += poly_prim(mu, a, s1) - poly_prim(mu, a, s0);
  }
  return sum;
}

/* The upward crossing of `level` inside [tt[k], tt[k+1]], where y_k < level <= y_{k+1}: the
 * root of the centred interpolating polynomial of the interval (LCO_CROSS_NODES samples), by
 * Newton's method safeguarded with bisection on the bracket (the polynomial keeps the
 * samples' values at the interval's ends, so a root is always inside). */
static double seq_crossing(const seq *q, long k, double level) {
  double a[WG_MAXNODES];
  int m = seq_interval_poly(q, LCO_CROSS_NODES, k, a);
  a[0] -= level;
  double h = q->tt[k + 1] - q->tt[k], lo = 0, hi = h;
  double y0 = sy(q, k) - level, y1 = sy(q, k + 1) - level;
  double s = h * (-y0) / (y1 - y0); /* the chord's root, inside since y0 < 0 <= y1 */
  double tiny = 4 * DBL_EPSILON * (fabs(q->tt[k]) + h);
  for (int it = 0; it < 100; it++) {
    double f = poly_val(m, a, s);
    if (f == 0) break;
    if (f < 0) lo = s; else hi = s;
    double d = poly_der(m, a, s), sn = d != 0 ? s - f / d : 0.5 * (lo + hi);
    if (!(sn > lo && sn < hi)) sn = 0.5 * (lo + hi);
    double step = fabs(sn - s);
    s = sn;
    if (step <= tiny || hi - lo <= tiny) break;
  }
  return q->tt[k] + s;
}

/* ---- limit cycles ------------------------------------------------------------------------- */

const char *wg_lco_kind_name(wg_lco_kind k) {
  switch (k) {
  case WG_LCO_DECAYED: return "decayed";
  case WG_LCO_LCO: return "lco";
  case WG_LCO_GROWING: return "growing";
  case WG_LCO_UNSETTLED: return "unsettled";
  }
  return "unknown";
}

void wg_lco_opts_default(wg_lco_opts *o) {
  memset(o, 0, sizeof *o);
  o->t_skip = NAN;
  o->state = -1;
  o->tol = 1e-3;
  o->npeaks = 4;
  o->decay_tol = NAN;
  o->events = NULL;
  o->nevents = 0;
}

void wg_lco_result_free(wg_lco_result *r) { free(r); }

/* Checks t (finite, strictly increasing). */
static wg_status check_times(long n, const double *t, wg_err *err) {
  for (long k = 0; k < n; k++) {
    if (!isfinite(t[k])) return wg_err_set(err, WG_ENONFINITE, "t[%ld] is %g", k, t[k]);
    if (k > 0 && !(t[k] > t[k - 1]))
      return wg_err_set(err, WG_EARG, "times must increase strictly: t[%ld] = %.17g <= t[%ld] = %.17g",
                        k, t[k], k - 1, t[k - 1]);
  }
  return WG_OK;
}

/* Least-squares slope of tc[j] against j, j = 0..m-1 (m >= 2). */
static double ls_slope(const double *tc, long m) {
  double jb = 0.5 * (double)(m - 1), tb = 0, num = 0, den = 0;
  for (long j = 0; j < m; j++) tb += tc[j];
  tb /= (double)m;
  for (long j = 0; j < m; j++) {
    num += ((double)j - jb) * (tc[j] - tb);
    den += ((double)j - jb) * ((double)j - jb);
  }
  return num / den;
}

typedef struct phase_pt {
  double th;
  long k;
} phase_pt;

static int phase_cmp(const void *pa, const void *pb) {
  double a = ((const phase_pt *)pa)->th, b = ((const phase_pt *)pb)->th;
  return (a > b) - (a < b);
}

/* The phase of folded node j, extended periodically: node j mod m, plus the c whole cycles
 * by which j lies outside 0..m-1. */
static double fold_th(const phase_pt *pp, long m, long j) {
  long c = j >= 0 ? j / m : -((-j + m - 1) / m);
  return pp[j - c * m].th + (double)c;
}

/* Refines the extreme (sg) of the folded sequence at its discrete extreme j (pp[0..m-1]
 * sorted by phase, values y[pp[.].k * nx]): the quintic (cubic fallback, safeguard as on the
 * raw record) through the nodes around j picked at least g apart in phase, g half the
 * largest gap between consecutive folded phases within 3 raw steps (d, in phase) of j.
 * Where the cycles' phases interleave densely, g is about a folded spacing and the
 * stencil is dense; where they bunch up in clusters (a sampling step nearly commensurate
 * with the period: the phases of successive cycles then drift by little), g skips the
 * near-duplicates of a cluster, which would otherwise amplify the cycles' differences
 * into the extreme, and the stencil is no worse than the raw record's. */
static double fold_extreme(const phase_pt *pp, long m, const double *x, int nx, long j,
                           double d, double sg) {
  double th0 = pp[j].th, gmax = 0;
  for (long i = j; i > j - m && fold_th(pp, m, i) > th0 - 3 * d; i--)
    gmax = fmax(gmax, fold_th(pp, m, i) - fold_th(pp, m, i - 1));
  for (long i = j; i < j + m && fold_th(pp, m, i) < th0 + 3 * d; i++)
    gmax = fmax(gmax, fold_th(pp, m, i + 1) - fold_th(pp, m, i));
  double g = 0.5 * gmax, tt[7], yy[7];
  tt[3] = th0, yy[3] = x[pp[j].k * nx];
  long il = j, ir = j;
  for (int e = 1; e <= 3; e++) {
    do il--; while (il > j - m && fold_th(pp, m, il) > tt[3 - e + 1] - g);
    do ir++; while (ir < j + m && fold_th(pp, m, ir) < tt[3 + e - 1] + g);
    if (il <= j - m || ir >= j + m) return yy[3]; /* too few distinct phases: keep the node */
    long cl = ((il % m) + m) % m, cr = ir % m;
    tt[3 - e] = fold_th(pp, m, il), yy[3 - e] = x[pp[cl].k * nx];
    tt[3 + e] = fold_th(pp, m, ir), yy[3 + e] = x[pp[cr].k * nx];
  }
  seq q = {tt, yy, 7, 1};
  return seq_refine_extreme(&q, 3, sg, LCO_PEAK_NODES, -INFINITY, INFINITY);
}

/* Phase folding of the samples with ta <= t < tb (period T) into max/min/amp of every state,
 * written into r: the discrete extreme of the folded sequence, refined by fold_extreme.
 * Returns 1 if done, 0 if too few distinct phases (r untouched), -1 on allocation failure.
 * Phases closer than 0.3 of the mean spacing are thinned out first (exact repeats, as when
 * the step divides the period). */
static int fold_refine(long n, const double *t, int nx, const double *x, double ta, double tb,
                       double T, wg_lco_result *r) {
  long k0 = 0;
  while (k0 < n && t[k0] < ta) k0++;
  long nf = 0;
  while (k0 + nf < n && t[k0 + nf] < tb) nf++;
  if (nf < 8) return 0;
  phase_pt *pp = malloc((size_t)nf * sizeof *pp);
  if (!pp) return -1;
  for (long j = 0; j < nf; j++) {
    double p = (t[k0 + j] - ta) / T;
    pp[j].th = p - floor(p);
    pp[j].k = k0 + j;
  }
  qsort(pp, (size_t)nf, sizeof *pp, phase_cmp);
  double gmin = 0.3 / (double)nf;
  long m = 0; /* kept, compacted in place */
  for (long j = 0; j < nf; j++)
    if (m == 0 || pp[j].th - pp[m - 1].th >= gmin) pp[m++] = pp[j];
  while (m > 1 && pp[0].th + 1 - pp[m - 1].th < gmin) m--; /* the wrap-around gap */
  if (m < 8) {
    free(pp);
    return 0;
  }
  for (int i = 0; i < nx; i++) {
    long jmax = 0, jmin = 0;
    for (long j = 1; j < m; j++) {
      if (x[pp[j].k * nx + i] > x[pp[jmax].k * nx + i]) jmax = j;
      if (x[pp[j].k * nx + i] < x[pp[jmin].k * nx + i]) jmin = j;
    }
    for (int e = 0; e < 2; e++) {
      long j = e ? jmin : jmax, k = pp[j].k;
      /* the raw step about the node, in phase */
      double d = (t[k + 1 < n ? k + 1 : k] - t[k > 0 ? k - 1 : k]) / ((k > 0 && k + 1 < n ? 2 : 1) * T);
      double v = fold_extreme(pp, m, x + i, nx, j, d, e ? -1 : +1);
      if (e) r->xmin[i] = v; else r->xmax[i] = v;
    }
    r->amp[i] = 0.5 * (r->xmax[i] - r->xmin[i]);
  }
  free(pp);
  return 1;
}

wg_status wg_lco_analyze(long n, const double *t, int nx, const double *x,
                         const wg_lco_opts *opts, wg_lco_result **out, wg_err *err) {
  if (out == NULL) return wg_err_set(err, WG_EARG, "out (the result pointer) is NULL");
  *out = NULL;
  wg_lco_opts def;
  if (opts == NULL) {
    wg_lco_opts_default(&def);
    opts = &def;
  }
  if (nx < 1) return wg_err_set(err, WG_EARG, "nx = %d: need at least 1 state", nx);
  if (n < 4) return wg_err_set(err, WG_EARG, "n = %ld samples: need at least 4", n);
  if (t == NULL || x == NULL) return wg_err_set(err, WG_EARG, "t or x is NULL");
  wg_status st = check_times(n, t, err);
  if (st != WG_OK) return st;
  for (long k = 0; k < n; k++)
    for (int i = 0; i < nx; i++)
      if (!isfinite(x[k * nx + i]))
        return wg_err_set(err, WG_ENONFINITE, "x[%ld] (sample %ld, state %d, t = %.17g) is %g",
                          k * nx + i, k, i, t[k], x[k * nx + i]);
  if (opts->state < -1 || opts->state >= nx)
    return wg_err_set(err, WG_EARG, "state = %d is out of range (nx = %d; -1 for automatic)",
                      opts->state, nx);
  if (!(opts->tol > 0) || !isfinite(opts->tol))
    return wg_err_set(err, WG_EARG, "tol = %g: must be finite and > 0", opts->tol);
  if (opts->npeaks < 2) return wg_err_set(err, WG_EARG, "npeaks = %d: must be >= 2", opts->npeaks);
  if (!isnan(opts->decay_tol) && !(opts->decay_tol >= 0 && isfinite(opts->decay_tol)))
    return wg_err_set(err, WG_EARG, "decay_tol = %g: must be >= 0 (NaN for the default)",
                      opts->decay_tol);
  if (opts->nevents < 0 || (opts->nevents > 0 && opts->events == NULL))
    return wg_err_set(err, WG_EARG, "nevents = %ld with events %s", opts->nevents,
                      opts->events ? "given" : "NULL");
  for (long e = 0; e < opts->nevents; e++) {
    if (!isfinite(opts->events[e]))
      return wg_err_set(err, WG_ENONFINITE, "events[%ld] is %g", e, opts->events[e]);
    if (e > 0 && !(opts->events[e] > opts->events[e - 1]))
      return wg_err_set(err, WG_EARG, "event times must increase: events[%ld] = %.17g <= events[%ld] = %.17g",
                        e, opts->events[e], e - 1, opts->events[e - 1]);
  }
  double t_skip = opts->t_skip;
  if (isnan(t_skip)) t_skip = t[0] + 0.5 * (t[n - 1] - t[0]);
  if (!isfinite(t_skip)) return wg_err_set(err, WG_EARG, "t_skip = %g: must be finite", t_skip);
  long kw = 0;
  while (kw < n && t[kw] < t_skip) kw++;
  long nw = n - kw;
  if (nw < 4)
    return wg_err_set(err, WG_EARG,
                      "only %ld samples at t >= t_skip = %.17g (record ends at t = %.17g): need at least 4",
                      nw, t_skip, t[n - 1]);

  int np = opts->npeaks;
  size_t bytes = sizeof(wg_lco_result) + (size_t)(4 * nx + 2 * np) * sizeof(double);
  wg_lco_result *r = calloc(1, bytes);
  /* scratch: crossing times, cycle maxima and minima (at most one crossing per sample or
   * per event) */
  long maxc = (opts->nevents > 0 ? opts->nevents : nw) + 1;
  double *tc = malloc((size_t)maxc * 3 * sizeof *tc);
  if (r == NULL || tc == NULL) {
    free(r), free(tc);
    return wg_err_set(err, WG_ENOMEM, "out of memory for the LCO analysis (%ld samples, %d states)",
                      n, nx);
  }
  double *P = tc + maxc, *Q = P + maxc;
  r->nx = nx;
  r->xmax = (double *)(r + 1);
  r->xmin = r->xmax + nx;
  r->amp = r->xmin + nx;
  r->mean = r->amp + nx;
  r->peaks = r->mean + nx;
  r->troughs = r->peaks + np;
  r->t_skip = t_skip;
  r->nwindow = nw;
  r->period = r->freq = r->omega = NAN;
  r->rel_change = NAN;

  /* step 2: extremes and mean of each state over the window (replaced in step 6 by those
   * over the window's whole cycles, when there are any) */
  double scale = 0;
  for (long k = 0; k < n * nx; k++) scale = fmax(scale, fabs(x[k]));
  double tw0 = t[kw], tw1 = t[n - 1];
  for (int i = 0; i < nx; i++) {
    seq q = {t, x + i, n, nx};
    r->xmax[i] = seq_span_extreme(&q, kw, n - 1, tw0, tw1, +1);
    r->xmin[i] = seq_span_extreme(&q, kw, n - 1, tw0, tw1, -1);
    r->amp[i] = 0.5 * (r->xmax[i] - r->xmin[i]);
    r->mean[i] = seq_integral(&q, LCO_MEAN_NODES, tw0, tw1) / (tw1 - tw0);
  }
  int s = opts->state;
  if (s < 0 && opts->ncoord > 0 && opts->ncoord <= nx && n >= 4) {
    double best = -1.0;
    for (int i = 0; i < opts->ncoord; i++) {
      double lo = INFINITY, hi = -INFINITY;
      for (long k = n / 2; k < n; k++) {
        double v = x[k * nx + i];
        lo = fmin(lo, v), hi = fmax(hi, v);
      }
      if (hi - lo > best) best = hi - lo, s = i;
    }
  } else if (s < 0) {
    s = 0;
    for (int i = 1; i < nx; i++)
      if (r->amp[i] > r->amp[s]) s = i;
  }
  r->state = s;
  double amax = 0;
  for (int i = 0; i < nx; i++) amax = fmax(amax, r->amp[i]);

  /* step 3: settled */
  r->decay_tol = isnan(opts->decay_tol) ? 1e-8 * scale : opts->decay_tol;
  if (amax <= r->decay_tol) {
    r->kind = WG_LCO_DECAYED;
    snprintf(r->reason, sizeof r->reason, "settled: largest amplitude %.3g <= decay_tol %.3g",
             amax, r->decay_tol);
    free(tc);
    *out = r;
    return WG_OK;
  }

  /* step 4: crossings and cycles of the reference state */
  seq q = {t, x + s, n, nx};
  double level = r->mean[s];
  long nc = 0;
  if (opts->nevents > 0) {
    for (long e = 0; e < opts->nevents; e++)
      if (opts->events[e] >= tw0 && opts->events[e] <= tw1) tc[nc++] = opts->events[e];
  } else {
    for (long k = kw; k < n - 1; k++)
      if (sy(&q, k) < level && sy(&q, k + 1) >= level) tc[nc++] = seq_crossing(&q, k, level);
  }
  long ncyc = nc > 1 ? nc - 1 : 0;
  r->ncycles = ncyc;
  for (long j = 0; j < ncyc; j++) {
    long ka, kb;
    if (!seq_span(&q, tc[j], tc[j + 1], &ka, &kb)) {
      /* a cycle shorter than the sampling step: its ends are all we know */
      P[j] = Q[j] = seq_interp(&q, tc[j]);
    } else {
      P[j] = seq_span_extreme(&q, ka, kb, tc[j], tc[j + 1], +1);
      Q[j] = seq_span_extreme(&q, ka, kb, tc[j], tc[j + 1], -1);
    }
  }

  /* step 5: classification */
  if (ncyc == 0) {
    double tm = 0.5 * (tw0 + tw1);
    double x0 = sy(&q, kw), xm = seq_interp(&q, tm), x1 = sy(&q, n - 1);
    double d1 = fabs(xm - x0), d2 = fabs(x1 - xm);
    r->kind = d2 < d1 ? WG_LCO_DECAYED : d2 > d1 ? WG_LCO_GROWING : WG_LCO_UNSETTLED;
    snprintf(r->reason, sizeof r->reason,
             "no complete cycle of state %d in the window: change %.3g over its second half vs %.3g over its first",
             s + 1, d2, d1);
  } else {
    long m = ncyc < np ? ncyc : np;
    r->npeaks = (int)m;
    for (long j = 0; j < m; j++) {
      r->peaks[j] = P[ncyc - m + j];
      r->troughs[j] = Q[ncyc - m + j];
    }
    double hlast = 0.5 * (P[ncyc - 1] - Q[ncyc - 1]);
    if (m >= 2) {
      double d = 0;
      for (long j = ncyc - m; j < ncyc - 1; j++)
        d = fmax(d, fmax(fabs(P[j + 1] - P[j]), fabs(Q[j + 1] - Q[j])));
      r->rel_change = hlast > 0 ? d / hlast : INFINITY;
    }
    /* monotone trend of the half-ranges over every cycle of the window, allowing a jitter of
     * tol/2 of the largest per step (the interpolated peaks of a coarse record wobble) */
    double hmax = 0;
    for (long j = 0; j < ncyc; j++) hmax = fmax(hmax, 0.5 * (P[j] - Q[j]));
    int up = ncyc >= 2, down = ncyc >= 2;
    for (long j = 0; j + 1 < ncyc; j++) {
      double dh = 0.5 * ((P[j + 1] - Q[j + 1]) - (P[j] - Q[j]));
      if (dh < -0.5 * opts->tol * hmax) up = 0;
      if (dh > 0.5 * opts->tol * hmax) down = 0;
    }
    double h0 = 0.5 * (P[0] - Q[0]), dtot = hlast - h0;
    if (ncyc >= np && r->rel_change <= opts->tol) {
      r->kind = WG_LCO_LCO;
      snprintf(r->reason, sizeof r->reason,
               "converged: peaks of state %d change by %.3g (relative) over the last %ld cycles, tol %.3g",
               s + 1, r->rel_change, m, opts->tol);
    } else if (up && dtot > opts->tol * hmax) {
      r->kind = WG_LCO_GROWING;
      snprintf(r->reason, sizeof r->reason,
               "growing: half-range of state %d rises from %.6g to %.6g over %ld cycles", s + 1, h0,
               hlast, ncyc);
    } else if (down && -dtot > opts->tol * hmax) {
      r->kind = WG_LCO_DECAYED;
      snprintf(r->reason, sizeof r->reason,
               "decaying: half-range of state %d falls from %.6g to %.6g over %ld cycles", s + 1, h0,
               hlast, ncyc);
    } else {
      r->kind = WG_LCO_UNSETTLED;
      if (ncyc < np)
        snprintf(r->reason, sizeof r->reason,
                 "unsettled: only %ld cycles of state %d in the window, %d needed to judge convergence",
                 ncyc, s + 1, np);
      else
        snprintf(r->reason, sizeof r->reason,
                 "unsettled: peaks of state %d change by %.3g (relative) over the last %ld cycles, tol %.3g, with no monotone trend",
                 s + 1, r->rel_change, m, opts->tol);
    }
  }

  /* step 6: period, and the LCO's extremes and means by phase folding */
  if (ncyc >= 1) {
    long j0 = 0;
    if (r->kind == WG_LCO_LCO) {
      double hl = 0.5 * (P[ncyc - 1] - Q[ncyc - 1]), lim = opts->tol * hl;
      j0 = ncyc - 1;
      while (j0 > 0 && fabs(P[j0 - 1] - P[ncyc - 1]) <= lim && fabs(Q[j0 - 1] - Q[ncyc - 1]) <= lim)
        j0--;
    }
    r->ncycles_fit = ncyc - j0;
    double T = ls_slope(tc + j0, nc - j0);
    r->period = T;
    r->freq = 1.0 / T;
    r->omega = 2 * M_PI / T;
    int done = 0;
    if (r->kind == WG_LCO_LCO) {
      done = fold_refine(n, t, nx, x, tc[j0], tc[nc - 1], T, r);
      if (done < 0) {
        free(r), free(tc);
        return wg_err_set(err, WG_ENOMEM, "out of memory folding %ld samples", nw);
      }
      r->folded = done;
    }
    /* the mean over whole cycles (a partial cycle would bias it), on the raw record: it needs
     * no phase consistency between cycles, unlike the folded extremes; and, unless folded,
     * the extremes over the same whole cycles: a window edge that cuts a peak would bias
     * them low (the state's own peak next to the cut lies outside, but the same peak one
     * period further in is whole) */
    double ta = tc[j0], tb = tc[nc - 1];
    for (int i = 0; i < nx; i++) {
      seq qi = {t, x + i, n, nx};
      r->mean[i] = seq_integral(&qi, LCO_MEAN_NODES, ta, tb) / (tb - ta);
      long ka, kb;
      if (!done && seq_span(&qi, ta, tb, &ka, &kb)) {
        r->xmax[i] = seq_span_extreme(&qi, ka, kb, ta, tb, +1);
        r->xmin[i] = seq_span_extreme(&qi, ka, kb, ta, tb, -1);
        r->amp[i] = 0.5 * (r->xmax[i] - r->xmin[i]);
      }
    }
  }
  free(tc);
  *out = r;
  return WG_OK;
}

/* ---- amplitude spectrum ------------------------------------------------------------------- */

void wg_spectrum_opts_default(wg_spectrum_opts *o) {
  memset(o, 0, sizeof *o);
  o->hann = 1;
  o->remove_mean = 1;
  o->resample = 0;
  o->nresample = 0;
}

void wg_spectrum_free(wg_spectrum *s) { free(s); }

wg_status wg_spectrum_compute(long n, const double *t, const double *x, long stride,
                              const wg_spectrum_opts *opts, wg_spectrum **out, wg_err *err) {
  if (out == NULL) return wg_err_set(err, WG_EARG, "out (the result pointer) is NULL");
  *out = NULL;
  wg_spectrum_opts def;
  if (opts == NULL) {
    wg_spectrum_opts_default(&def);
    opts = &def;
  }
  if (n < 4) return wg_err_set(err, WG_EARG, "n = %ld samples: need at least 4", n);
  if (t == NULL || x == NULL) return wg_err_set(err, WG_EARG, "t or x is NULL");
  if (stride < 1) return wg_err_set(err, WG_EARG, "stride = %ld: must be >= 1", stride);
  wg_status st = check_times(n, t, err);
  if (st != WG_OK) return st;
  for (long k = 0; k < n; k++)
    if (!isfinite(x[k * stride]))
      return wg_err_set(err, WG_ENONFINITE, "x sample %ld (t = %.17g) is %g", k, t[k], x[k * stride]);
  double dtm = (t[n - 1] - t[0]) / (double)(n - 1);
  long N = n;
  if (opts->resample) {
    N = opts->nresample > 0 ? opts->nresample : n;
    if (N < 4) return wg_err_set(err, WG_EARG, "nresample = %ld: need at least 4", opts->nresample);
  } else {
    for (long k = 1; k < n; k++)
      if (fabs((t[k] - t[k - 1]) - dtm) > 1e-6 * dtm)
        return wg_err_set(err, WG_EARG,
                          "times are not uniform (step %.17g at t[%ld] vs mean step %.17g): set resample",
                          t[k] - t[k - 1], k - 1, dtm);
  }
  long nf = N / 2 + 1;
  wg_spectrum *sp = calloc(1, sizeof *sp + 2 * (size_t)nf * sizeof(double));
  double *in = fftw_malloc((size_t)N * sizeof *in);
  fftw_complex *X = fftw_malloc((size_t)nf * sizeof *X);
  fftw_plan plan = NULL;
  if (sp && in && X) /* ESTIMATE plans never touch the arrays, so fill them afterwards */
    plan = fftw_plan_dft_r2c_1d((int)N, in, X, FFTW_ESTIMATE);
  if (!sp || !in || !X || !plan) {
    if (plan) fftw_destroy_plan(plan);
    free(sp), fftw_free(in), fftw_free(X);
    return wg_err_set(err, WG_ENOMEM, "out of memory for a %ld-point FFT", N);
  }
  sp->nsamples = N;
  sp->nf = nf;
  sp->freq = (double *)(sp + 1);
  sp->amp = sp->freq + nf;
  double dt = opts->resample ? (t[n - 1] - t[0]) / (double)(N - 1) : dtm;
  sp->dt = dt;
  sp->df = 1.0 / ((double)N * dt);
  if (opts->resample) {
    seq q = {t, x, n, stride};
    for (long j = 0; j < N; j++)
      in[j] = j == N - 1 ? x[(n - 1) * stride] : seq_interp(&q, t[0] + (double)j * dt);
  } else {
    for (long j = 0; j < N; j++) in[j] = x[j * stride];
  }
  if (opts->remove_mean) {
    double mu = 0;
    for (long j = 0; j < N; j++) mu += in[j];
    mu /= (double)N;
    for (long j = 0; j < N; j++) in[j] -= mu;
  }
  double gain = 0;
  for (long j = 0; j < N; j++) {
    double w = opts->hann ? 0.5 * (1 - cos(2 * M_PI * (double)j / (double)N)) : 1.0;
    in[j] *= w;
    gain += w;
  }
  fftw_execute(plan);
  for (long k = 0; k < nf; k++) {
    double c = (k == 0 || (N % 2 == 0 && k == N / 2)) ? 1.0 : 2.0;
    sp->freq[k] = (double)k * sp->df;
    sp->amp[k] = c * hypot(X[k][0], X[k][1]) / gain;
  }
  fftw_destroy_plan(plan);
  fftw_free(in);
  fftw_free(X);

  /* dominant frequency: the largest bin above DC, refined on the log-amplitudes */
  long kp = 0;
  for (long k = 1; k < nf; k++)
    if (sp->amp[k] > (kp ? sp->amp[kp] : 0)) kp = k;
  sp->kpeak = kp;
  sp->freq_peak = (double)kp * sp->df;
  sp->amp_peak = sp->amp[kp];
  if (kp >= 1 && kp + 1 < nf && sp->amp[kp - 1] > 0 && sp->amp[kp + 1] > 0) {
    double la = log(sp->amp[kp - 1]), lb = log(sp->amp[kp]), lc = log(sp->amp[kp + 1]);
    double den = la - 2 * lb + lc;
    if (den < 0) {
      double d = 0.5 * (la - lc) / den;
      if (d > 0.5) d = 0.5;
      if (d < -0.5) d = -0.5;
      sp->freq_peak = ((double)kp + d) * sp->df;
      /* a tone d bins off the bin centre reads W(d) / W(0) of its amplitude there: sinc(d)
       * for the rectangular window, sinc(d) / (1 - d^2) for Hann (large-N kernels) */
      double kern = d == 0 ? 1.0 : sin(M_PI * d) / (M_PI * d);
      if (opts->hann) kern /= 1 - d * d;
      sp->amp_peak = sp->amp[kp] / kern;
    }
  }
  *out = sp;
  return WG_OK;
}
