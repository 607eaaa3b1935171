/* Flutter solvers with root following. See wagner/flutter.h and docs/methods/flutter.md. */
#include "wagner/flutter.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void wg_flutter_opts_default(wg_flutter_opts *o) {
  o->nmodes = 0;
  o->max_iter = 60;
  o->tol = 1e-10;
  o->k_min = 1e-6;
  o->corr_min = 0.9;
  o->max_refine = 24;
  o->cross_tol = 1e-12;
  o->rho = WG_RHO_SEA_LEVEL;
  o->mach = 0.0;
  o->drop_lost = 0;
  o->progress = NULL;
  o->progress_ctx = NULL;
}

/* {====================================================================== workspace */

typedef struct tracker {
  const wg_model *m;
  wg_flutter_method method;
  const wg_flutter_opts *o;
  const wg_flight_point *pts;
  const double *ks;
  int npath; /* points of the path */
  int n;     /* coordinates */
  int nv;    /* length of the eigenvectors followed (state vector, or eta for the k-method) */
  /* scratch, sized once */
  wg_mat *Minv;    /* p-k: M^-1 (n x n) */
  wg_mat *Kinv;    /* k-method: K^-1 */
  wg_mat *Q;       /* n x n complex */
  wg_mat *Ar;      /* nv x nv real state matrix (p, p-k) */
  wg_mat *T1, *T2; /* n x n real */
  double complex *Az;   /* nv x nv complex: the matrix whose eigenpair is sought */
  double complex *F;    /* nv x nv complex: the shifted, factored copy */
  double complex *y;    /* nv */
  lapack_int *ipiv;
  int iterations;       /* corrector iterations of the last call */
} tracker;

static void tracker_free(tracker *T) {
  wg_mat_free(T->Minv);
  wg_mat_free(T->Kinv);
  wg_mat_free(T->Q);
  wg_mat_free(T->Ar);
  wg_mat_free(T->T1);
  wg_mat_free(T->T2);
  free(T->Az);
  free(T->F);
  free(T->y);
  free(T->ipiv);
}

static wg_status tracker_init(tracker *T, wg_err *err) {
  int n = T->n, nv = T->nv;
  size_t nn = (size_t)nv * (size_t)nv;
  T->Q = wg_mat_new(n, n, WG_COMPLEX, err);
  T->T1 = wg_mat_new(n, n, WG_REAL, err);
  T->T2 = wg_mat_new(n, n, WG_REAL, err);
  T->Ar = wg_mat_new(nv, nv, WG_REAL, err);
  T->Az = malloc(nn * sizeof *T->Az + 64);
  T->F = malloc(nn * sizeof *T->F + 64);
  T->y = malloc((size_t)nv * sizeof *T->y + 64);
  T->ipiv = malloc((size_t)nv * sizeof *T->ipiv + 16);
  if (!T->Q || !T->T1 || !T->T2 || !T->Ar || !T->Az || !T->F || !T->y || !T->ipiv)
    return wg_err_set(err, WG_ENOMEM, "out of memory for the flutter solver (%d states)", nv);
  if (T->method == WG_FLUTTER_PK) {
    if ((T->Minv = wg_mat_new(n, n, WG_REAL, err)) == NULL) return WG_ENOMEM;
    wg_status st = wg_la_inv(T->Minv, T->m->M, err);
    if (st != WG_OK) return wg_err_set(err, st, "the mass matrix cannot be inverted: %s", err->msg);
  }
  if (T->method == WG_FLUTTER_K) {
    if ((T->Kinv = wg_mat_new(n, n, WG_REAL, err)) == NULL) return WG_ENOMEM;
    wg_status st = wg_la_inv(T->Kinv, T->m->K, err);
    if (st != WG_OK)
      return wg_err_set(err, st, "the k-method needs an invertible stiffness matrix: %s", err->msg);
  }
  return WG_OK;
}

/* The flight condition at path position t (linear between the points). */
static void path_at(const tracker *T, double t, double *V, double *rho, double *mach) {
  if (T->method == WG_FLUTTER_K) {
    *V = 0.0;
    *rho = T->o->rho;
    *mach = T->o->mach;
    return;
  }
  int i = (int)floor(t);
  if (i >= T->npath - 1) i = T->npath - 2;
  if (i < 0) i = 0;
  double f = T->npath > 1 ? t - i : 0.0;
  const wg_flight_point *a = &T->pts[i], *b = &T->pts[T->npath > 1 ? i + 1 : i];
  *V = a->V + f * (b->V - a->V);
  *rho = a->rho + f * (b->rho - a->rho);
  *mach = a->mach + f * (b->mach - a->mach);
}

static double k_at(const tracker *T, double t) {
  int i = (int)floor(t);
  if (i >= T->npath - 1) i = T->npath - 2;
  if (i < 0) i = 0;
  if (T->npath == 1) return T->ks[0];
  double f = t - i;
  return T->ks[i] + f * (T->ks[i + 1] - T->ks[i]);
}

/* }====================================================================== */

/* {====================================================================== the matrices */

/* Fills T->Az with the matrix whose eigenpairs are followed, at path position t and (p-k only)
 * reduced frequency k. */
static wg_status build(tracker *T, double t, double k, wg_err *err) {
  const wg_model *m = T->m;
  int n = T->n, nv = T->nv;
  double V, rho, mach;
  path_at(T, t, &V, &rho, &mach);
  wg_status st;
  if (T->method == WG_FLUTTER_P) {
    if ((st = wg_model_a(m, V, rho, mach, T->Ar, err)) != WG_OK) return st;
    for (size_t p = 0; p < (size_t)nv * nv; p++) T->Az[p] = WG_RE(T->Ar)[p];
    return WG_OK;
  }
  if (T->method == WG_FLUTTER_PK) {
    /* A = [0 I; -M^-1 (K - q Q_R), -M^-1 (B - q bref Q_I / (V k))] */
    double q = 0.5 * rho * V * V;
    if ((st = wg_model_q(m, k, mach, T->Q, err)) != WG_OK) return st;
    double kk = k > T->o->k_min ? k : T->o->k_min;
    double damp = V > 0.0 ? q * m->bref / (V * kk) : 0.0;
    for (int j = 0; j < n; j++)
      for (int i = 0; i < n; i++) {
        double complex qq = WG_CAT(T->Q, i, j);
        WG_AT(T->T1, i, j) = WG_AT(m->K, i, j) - q * creal(qq);
        WG_AT(T->T2, i, j) = WG_AT(m->B, i, j) - damp * cimag(qq);
      }
    memset(T->Az, 0, (size_t)nv * nv * sizeof *T->Az);
    for (int i = 0; i < n; i++) T->Az[(size_t)(n + i) * nv + i] = 1.0;
    for (int j = 0; j < n; j++)
      for (int i = 0; i < n; i++) {
        double a = 0.0, b = 0.0;
        for (int l = 0; l < n; l++) {
          a += WG_AT(T->Minv, i, l) * WG_AT(T->T1, l, j);
          b += WG_AT(T->Minv, i, l) * WG_AT(T->T2, l, j);
        }
        T->Az[(size_t)j * nv + (n + i)] = -a;
        T->Az[(size_t)(n + j) * nv + (n + i)] = -b;
      }
    return WG_OK;
  }
  /* k-method: C = K^-1 (M + rho bref^2 Q(k) / (2 k^2)), eigenvalue lambda = (1 + i g)/omega^2 */
  if ((st = wg_model_q(m, k, mach, T->Q, err)) != WG_OK) return st;
  double f = rho * m->bref * m->bref / (2.0 * k * k);
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      double complex c = 0.0;
      for (int l = 0; l < n; l++)
        c += WG_AT(T->Kinv, i, l) * (WG_AT(m->M, l, j) + f * WG_CAT(T->Q, l, j));
      T->Az[(size_t)j * nv + i] = c;
    }
  return WG_OK;
}

/* }====================================================================== */

/* {====================================================================== the corrector */

static double vnorm(const double complex *v, int n) {
  double s = 0.0;
  for (int i = 0; i < n; i++) s += creal(v[i] * conj(v[i]));
  return sqrt(s);
}

/* |a^H b| / (|a| |b|) */
static double correlation(const double complex *a, const double complex *b, int n) {
  double complex d = 0.0;
  for (int i = 0; i < n; i++) d += conj(a[i]) * b[i];
  double na = vnorm(a, n), nb = vnorm(b, n);
  return (na > 0.0 && nb > 0.0) ? cabs(d) / (na * nb) : 0.0;
}

/* Rayleigh-quotient inverse iteration on T->Az from (lambda, v): converges to the eigenpair
 * nearest the shift. Each step: LU of Az - lambda I (zgetrf), solve (zgetrs), normalise, new
 * Rayleigh quotient. Returns WG_ENOCONV after max_iter steps. */
static wg_status rqi(tracker *T, double complex *lambda, double complex *v, int *iters) {
  int nv = T->nv;
  double complex lam = *lambda;
  double nrm = vnorm(v, nv);
  if (nrm == 0.0) return WG_EARG;
  for (int i = 0; i < nv; i++) v[i] /= nrm;
  for (int it = 1; it <= T->o->max_iter; it++) {
    memcpy(T->F, T->Az, (size_t)nv * nv * sizeof *T->F);
    for (int i = 0; i < nv; i++) T->F[(size_t)i * nv + i] -= lam;
    lapack_int info = LAPACKE_zgetrf_work(LAPACK_COL_MAJOR, nv, nv, T->F, nv, T->ipiv);
    if (info > 0) { /* lam is an eigenvalue to machine precision: perturb the shift */
      lam += (1e-13 * (cabs(lam) + 1.0)) * (1.0 + 0.5 * I);
      continue;
    }
    if (info < 0) return WG_ELAPACK;
    memcpy(T->y, v, (size_t)nv * sizeof *T->y);
    info = LAPACKE_zgetrs_work(LAPACK_COL_MAJOR, 'N', nv, 1, T->F, nv, T->ipiv, T->y, nv);
    if (info != 0) return WG_ELAPACK;
    double ny = vnorm(T->y, nv);
    if (!(ny > 0.0) || !isfinite(ny)) return WG_ENOCONV;
    for (int i = 0; i < nv; i++) v[i] = T->y[i] / ny;
    /* Rayleigh quotient v^H Az v (v has unit norm) */
    double complex rq = 0.0;
    for (int j = 0; j < nv; j++) {
      double complex col = 0.0;
      for (int i = 0; i < nv; i++) col += conj(v[i]) * T->Az[(size_t)j * nv + i];
      rq += col * v[j];
    }
    double change = cabs(rq - lam);
    lam = rq;
    /* residual |Az v - lam v| decides convergence */
    double res = 0.0;
    for (int i = 0; i < nv; i++) {
      double complex r = -lam * v[i];
      for (int j = 0; j < nv; j++) r += T->Az[(size_t)j * nv + i] * v[j];
      res += creal(r * conj(r));
    }
    res = sqrt(res);
    double scale = cabs(lam) + 1e-300;
    for (int j = 0; j < nv; j++) scale = fmax(scale, cabs(T->Az[(size_t)j * nv + j]));
    if (res <= T->o->tol * scale && change <= 1e3 * T->o->tol * scale) {
      *lambda = lam;
      *iters = it;
      return WG_OK;
    }
  }
  *lambda = lam;
  *iters = T->o->max_iter;
  return WG_ENOCONV;
}

/* The root followed at path position t from the guess (s, v): s is the flutter eigenvalue
 * (rad/s) for p and p-k, lambda = (1 + i g)/omega^2 for the k-method; v the state vector.
 * For p-k the reduced frequency is iterated to k = Im(s) bref / V. */
static wg_status correct(tracker *T, double t, double complex *s, double complex *v, double *k_out,
                         wg_err *err) {
  wg_status st;
  int iters = 0;
  T->iterations = 0;
  if (T->method == WG_FLUTTER_P) {
    if ((st = build(T, t, 0.0, err)) != WG_OK) return st;
    st = rqi(T, s, v, &iters);
    T->iterations = iters;
    *k_out = 0.0;
    return st;
  }
  if (T->method == WG_FLUTTER_K) {
    double k = k_at(T, t);
    if ((st = build(T, t, k, err)) != WG_OK) return st;
    st = rqi(T, s, v, &iters);
    T->iterations = iters;
    *k_out = k;
    return st;
  }
  double V, rho, mach;
  path_at(T, t, &V, &rho, &mach);
  /* Solve f(k) = |Im s(k)| bref / V - k = 0: fixed-point steps k <- k + f, switching to the
   * secant method once two values of f are known (the fixed point alone converges slowly, or
   * oscillates, for heavily damped low-frequency roots). */
  double k = V > 0.0 ? fabs(cimag(*s)) * T->m->bref / V : 0.0;
  double kprev = 0.0, fprev = 0.0;
  int have_prev = 0;
  for (int it = 1; it <= T->o->max_iter; it++) {
    if ((st = build(T, t, k, err)) != WG_OK) return st;
    st = rqi(T, s, v, &iters);
    T->iterations += iters;
    if (st != WG_OK) return st;
    double f = (V > 0.0 ? fabs(cimag(*s)) * T->m->bref / V : 0.0) - k;
    if (fabs(f) <= T->o->tol * fmax(k, T->o->k_min)) {
      *k_out = k + f;
      return WG_OK;
    }
    double knew = k + f;
    if (have_prev && fabs(f - fprev) > 1e-300) {
      double ks = k - f * (k - kprev) / (f - fprev);
      if (isfinite(ks) && ks >= 0.0) knew = ks;
    }
    kprev = k, fprev = f, have_prev = 1;
    k = knew > 0.0 ? knew : 0.0;
  }
  *k_out = k;
  return WG_ENOCONV;
}

/* }====================================================================== */

/* {====================================================================== results */

/* The damping g of a root: g = 2 sigma / omega for p and p-k (a real root gets 2 sigma/|s|, so
 * that the sign still says stable or not), Im(lambda)/Re(lambda) for the k-method. */
static double damping(const tracker *T, double complex s) {
  if (T->method == WG_FLUTTER_K) return creal(s) > 0.0 ? cimag(s) / creal(s) : HUGE_VAL;
  double w = fabs(cimag(s));
  if (w > 1e-12 * cabs(s)) return 2.0 * creal(s) / w;
  double a = cabs(s);
  return a > 0.0 ? 2.0 * creal(s) / a : 0.0;
}

/* The sign function whose zero is a flutter crossing. */
static double crossing_fn(const tracker *T, double complex s) {
  if (T->method == WG_FLUTTER_K) return damping(T, s) - T->m->g;
  return creal(s);
}

/* The sign of crossing_fn, with values at rounding level taken as neutral (0): a conservative
 * system's roots sit on the imaginary axis with real parts of order 1e-16 |s|, whose random
 * signs must not count as crossings. */
static int crossing_class(const tracker *T, double complex s) {
  double f = crossing_fn(T, s);
  double thr = T->method == WG_FLUTTER_K ? 1e-9 : 1e-9 * cabs(s);
  return f > thr ? 1 : f < -thr ? -1 : 0;
}

static void fill_root(const tracker *T, double t, double complex s, double k, wg_flutter_root *r) {
  double V, rho, mach;
  path_at(T, t, &V, &rho, &mach);
  r->iterations = T->iterations;
  if (T->method == WG_FLUTTER_K) {
    double lr = creal(s);
    double w = lr > 0.0 ? 1.0 / sqrt(lr) : NAN; /* Re(lambda) <= 0: no real frequency */
    r->g = lr > 0.0 ? damping(T, s) : NAN;
    r->k = k;
    r->V = w * T->m->bref / k;
    r->rho = rho;
    r->mach = mach;
    r->s = CMPLX(0.5 * r->g * w, w); /* the equivalent root on the V-g diagram */
    return;
  }
  r->s = s;
  r->V = V;
  r->rho = rho;
  r->mach = mach;
  r->k = T->method == WG_FLUTTER_PK ? k : (V > 0.0 ? fabs(cimag(s)) * T->m->bref / V : 0.0);
  r->g = damping(T, s);
}

/* eta part of v, scaled so the largest |entry| is 1 and real positive */
static void shape_of(const double complex *v, int n, double complex *out) {
  int imax = 0;
  for (int i = 1; i < n; i++)
    if (cabs(v[i]) > cabs(v[imax])) imax = i;
  double complex d = v[imax];
  for (int i = 0; i < n; i++) out[i] = d != 0.0 ? v[i] / d : v[i];
}

static wg_status add_crossing(wg_flutter_result *R, const wg_flutter_crossing *c, wg_err *err) {
  if (R->ncross == R->cap_cross) {
    int cap = R->cap_cross ? 2 * R->cap_cross : 8;
    wg_flutter_crossing *p = realloc(R->cross, (size_t)cap * sizeof *p);
    if (p == NULL) return wg_err_set(err, WG_ENOMEM, "out of memory recording a flutter crossing");
    R->cross = p;
    R->cap_cross = cap;
  }
  R->cross[R->ncross++] = *c;
  return WG_OK;
}

/* }====================================================================== */

/* {====================================================================== following a root */

typedef struct follow {
  double t, t_old;
  double complex s, s_old;
  int have_old;
  double k;
  double complex *v; /* nv */
  int sig;           /* the last non-neutral crossing class along the path (0: none yet) */
} follow;

static const char *method_name(wg_flutter_method m) {
  return m == WG_FLUTTER_P ? "p-method" : m == WG_FLUTTER_PK ? "p-k" : "k-method";
}

/* Describes path position t for messages: "V=212 m/s" or "k=0.35". */
static void where(const tracker *T, double t, char *buf, size_t len) {
  if (T->method == WG_FLUTTER_K) {
    snprintf(buf, len, "k=%.6g", k_at(T, t));
  } else {
    double V, rho, mach;
    path_at(T, t, &V, &rho, &mach);
    snprintf(buf, len, "V=%.6g m/s (rho=%.6g kg/m^3, Mach %.3g)", V, rho, mach);
  }
}

/* Records the crossing of root `mode` found at path position t (root s, reduced frequency k). */
static wg_status record_crossing(tracker *T, int mode, int direction, double t, double complex s,
                                 double k, wg_flutter_result *R, wg_err *err) {
  wg_flutter_crossing c;
  memset(&c, 0, sizeof c);
  c.mode = mode;
  c.direction = direction;
  c.t = t;
  wg_flutter_root r;
  fill_root(T, t, s, k, &r);
  c.V = r.V;
  c.rho = r.rho;
  c.mach = r.mach;
  c.q = 0.5 * r.rho * r.V * r.V;
  c.k = r.k;
  c.omega = T->method == WG_FLUTTER_K ? cimag(r.s) : fabs(cimag(s));
  if (T->method == WG_FLUTTER_P) c.k = r.V > 0.0 ? c.omega * T->m->bref / r.V : 0.0;
  return add_crossing(R, &c, err);
}

/* Locates the zero of crossing_fn between (ta, sa, va) and (tb, sb) by the Illinois variant of
 * regula falsi in t, each evaluation a corrector run from the bracketing root. */
static wg_status locate(tracker *T, int mode, double ta, double complex sa, const double complex *va,
                        double tb, double complex sb, double complex *vwork, int direction,
                        int neutral_start, wg_flutter_result *R, wg_err *err) {
  double fa = crossing_fn(T, sa), fb = crossing_fn(T, sb);
  if (neutral_start) {
    /* from a neutral stretch (a conservative system) into a definite sign: the onset is where
     * the class changes, found by bisection on the class (regula falsi would wander in the
     * neutral stretch, where the function is rounding noise) */
    double lo = ta, hi = tb;
    double complex slo = sa, shi = sb, sbest = sb;
    double kbest = 0.0, tbest = tb;
    int target = crossing_class(T, sb);
    for (int it = 0; it < 200 && hi - lo > T->o->cross_tol * fmax(1.0, fabs(hi)); it++) {
      double t = 0.5 * (lo + hi);
      double complex s = slo + (shi - slo) * ((t - lo) / (hi - lo));
      memcpy(vwork, va, (size_t)T->nv * sizeof *vwork);
      double k;
      if (correct(T, t, &s, vwork, &k, err) != WG_OK) break;
      if (crossing_class(T, s) == target) hi = t, shi = s, sbest = s, kbest = k, tbest = t;
      else lo = t, slo = s;
    }
    return record_crossing(T, mode, direction, tbest, sbest, kbest, R, err);
  }
  double lo = ta, hi = tb, flo = fa, fhi = fb;
  double complex slo = sa, shi = sb, sbest = sa;
  double tbest = ta, kbest = 0.0;
  int side = 0;
  for (int it = 0; it < 200; it++) {
    double t = (flo * hi - fhi * lo) / (flo - fhi);
    if (!(t > lo && t < hi)) t = 0.5 * (lo + hi);
    double complex s = slo + (shi - slo) * ((t - lo) / (hi - lo));
    memcpy(vwork, va, (size_t)T->nv * sizeof *vwork);
    double k;
    wg_status st = correct(T, t, &s, vwork, &k, err);
    if (st != WG_OK) break; /* keep the best bracket found so far */
    double f = crossing_fn(T, s);
    tbest = t, sbest = s, kbest = k;
    if (f == 0.0) break;
    if ((f > 0.0) == (fhi > 0.0)) {
      hi = t, fhi = f, shi = s;
      if (side == 1) flo *= 0.5;
      side = 1;
    } else {
      lo = t, flo = f, slo = s;
      if (side == -1) fhi *= 0.5;
      side = -1;
    }
    if (hi - lo <= T->o->cross_tol * fmax(1.0, fabs(t))) break;
  }
  return record_crossing(T, mode, direction, tbest, sbest, kbest, R, err);
}

/* Advances root `mode` from F->t to tb, refining the step where the eigenvector correlation
 * fails or the eigenvalue is already held by another root (given in others at tb). */
static wg_status advance(tracker *T, int mode, follow *Fw, double tb, const double complex *others,
                         int nothers, wg_flutter_result *R, double complex *vtry,
                         double complex *vloc, double complex *vwork, wg_err *err) {
  double h = tb - Fw->t;
  int refine = 0;
  while (Fw->t < tb) {
    if (wg_interrupted()) return wg_err_set(err, WG_EINTR, "interrupted");
    double tt = Fw->t + h > tb ? tb : Fw->t + h;
    double complex s = Fw->s;
    if (Fw->have_old && Fw->t > Fw->t_old)
      s += (Fw->s - Fw->s_old) * ((tt - Fw->t) / (Fw->t - Fw->t_old));
    memcpy(vtry, Fw->v, (size_t)T->nv * sizeof *vtry);
    double k = Fw->k;
    wg_status st = correct(T, tt, &s, vtry, &k, err);
    int ok = st == WG_OK && correlation(vtry, Fw->v, T->nv) >= T->o->corr_min;
    if (ok && tt == tb)
      for (int j = 0; j < nothers; j++)
        if (cabs(others[j] - s) <= 1e-7 * (cabs(s) + 1e-300)) ok = 0;
    if (!ok) {
      if (st == WG_ELAPACK || st == WG_ENOMEM || st == WG_EUNSUPPORTED || st == WG_EDIM ||
          st == WG_EARG)
        return st;
      if (st == WG_ERANGE) { /* the model cannot give Q at the k the root needs: say so */
        char buf[160];
        where(T, tt, buf, sizeof buf);
        return wg_err_set(err, WG_ERANGE, "%s cannot follow mode %d at %s: %s",
                          method_name(T->method), mode + 1, buf, err ? err->msg : "");
      }
      if (++refine > T->o->max_refine) {
        char buf[160];
        where(T, tt, buf, sizeof buf);
        if (st == WG_ENOCONV)
          return wg_err_set(err, WG_ENOCONV, "%s did not converge at %s, mode %d, after %d "
                            "iterations", method_name(T->method), buf, mode + 1, T->o->max_iter);
        return wg_err_set(err, WG_ENOCONV, "%s cannot follow mode %d at %s: the step was halved "
                          "%d times and the eigenvector still does not correlate (or the root "
                          "merges with another)", method_name(T->method), mode + 1, buf,
                          T->o->max_refine);
      }
      h *= 0.5;
      continue;
    }
    /* A crossing is a change between the signs of two non-neutral values (neutral: rounding
     * level, see crossing_class), or the first definite positive value after a neutral stretch
     * (flutter onset of a conservative system). k-method: a root with Re(lambda) <= 0 has no
     * real frequency (no point on the V-g plot); no crossing is looked for across it. */
    int valid = T->method != WG_FLUTTER_K || (creal(Fw->s) > 0.0 && creal(s) > 0.0);
    int ca = crossing_class(T, Fw->s), cb = crossing_class(T, s);
    if (valid && cb != 0 && cb != Fw->sig && (Fw->sig != 0 || cb > 0)) {
      memcpy(vloc, Fw->v, (size_t)T->nv * sizeof *vloc);
      int neutral = ca == 0; /* the bracket starts on a neutral value */
      if ((st = locate(T, mode, Fw->t, Fw->s, vloc, tt, s, vwork, cb, neutral, R, err)) != WG_OK)
        return st;
    }
    if (cb != 0) Fw->sig = cb;
    Fw->t_old = Fw->t, Fw->s_old = Fw->s, Fw->have_old = 1;
    Fw->t = tt, Fw->s = s, Fw->k = k;
    memcpy(Fw->v, vtry, (size_t)T->nv * sizeof *vtry);
    if (refine > 0) h *= 2.0; /* grow back after a refined step */
  }
  return WG_OK;
}

/* }====================================================================== */

/* {====================================================================== starting roots */

/* In-vacuo modes: K phi = w^2 M phi by LAPACK's generalized eigensolver; the nm lowest
 * (ascending w) into w[] and phi (n x nm). */
static wg_status invacuo(const wg_model *m, int nm, double *w, double complex *phi, wg_err *err) {
  int n = m->n;
  wg_status st;
  wg_mat *ev = wg_mat_new(n, 1, WG_COMPLEX, err), *VR = wg_mat_new(n, n, WG_COMPLEX, err);
  if (ev == NULL || VR == NULL) {
    wg_mat_free(ev);
    wg_mat_free(VR);
    return WG_ENOMEM;
  }
  st = wg_la_geig(ev, NULL, NULL, VR, NULL, m->K, m->M, err);
  if (st == WG_OK) {
    int *order = malloc((size_t)n * sizeof *order);
    if (order == NULL) st = wg_err_set(err, WG_ENOMEM, "out of memory");
    for (int i = 0; st == WG_OK && i < n; i++) order[i] = i;
    for (int i = 1; st == WG_OK && i < n; i++) /* insertion sort by Re(w^2) */
      for (int j = i; j > 0 && creal(WG_CX(ev)[order[j]]) < creal(WG_CX(ev)[order[j - 1]]); j--) {
        int x = order[j];
        order[j] = order[j - 1];
        order[j - 1] = x;
      }
    for (int i = 0; st == WG_OK && i < nm; i++) {
      double w2 = creal(WG_CX(ev)[order[i]]);
      if (!(w2 >= 0.0) || !isfinite(w2)) {
        st = wg_err_set(err, WG_EARG, "in-vacuo mode %d has omega^2 = %g: K and M must give "
                        "non-negative finite frequencies", i + 1, w2);
        break;
      }
      w[i] = sqrt(w2);
      for (int r = 0; r < n; r++) phi[(size_t)i * n + r] = WG_CAT(VR, r, order[i]);
    }
    free(order);
  }
  wg_mat_free(ev);
  wg_mat_free(VR);
  return st;
}

/* }====================================================================== */

void wg_flutter_result_free(wg_flutter_result *r) {
  if (r == NULL) return;
  free(r->roots);
  free(r->shapes);
  free(r->invacuo);
  free(r->cross);
  free(r->lost_at);
  free(r->lost_why);
  free(r);
}

static wg_status check_inputs(const wg_model *m, wg_flutter_method method,
                              const wg_flight_point *pts, int npts, const double *ks, int nk,
                              const wg_flutter_opts *o, wg_err *err) {
  if (method == WG_FLUTTER_P && (m->A == NULL || m->nx <= 0))
    return wg_err_set(err, WG_EUNSUPPORTED, "the p-method needs a time-domain state-space model "
                      "(the %s model has none: use p-k or k, or an RFA of its Q(ik))", m->name);
  if (method != WG_FLUTTER_P && m->Q == NULL)
    return wg_err_set(err, WG_EUNSUPPORTED, "%s needs frequency-domain aerodynamics Q(ik) (the "
                      "%s model has none)", method_name(method), m->name);
  if (method == WG_FLUTTER_K) {
    if (nk < 1) return wg_err_set(err, WG_EARG, "the k-method needs at least one reduced frequency");
    for (int i = 0; i < nk; i++)
      if (!(ks[i] > 0.0) || !isfinite(ks[i]))
        return wg_err_set(err, WG_EARG, "reduced frequency %d is %g; the k-method needs k > 0", i + 1, ks[i]);
    if (!(o->rho > 0.0)) return wg_err_set(err, WG_EARG, "density must be > 0, got %g", o->rho);
  } else {
    if (npts < 1) return wg_err_set(err, WG_EARG, "at least one flight point is needed");
    for (int i = 0; i < npts; i++) {
      if (!(pts[i].V >= 0.0) || !isfinite(pts[i].V))
        return wg_err_set(err, WG_EARG, "point %d: speed must be >= 0, got %g", i + 1, pts[i].V);
      if (!(pts[i].rho > 0.0) || !isfinite(pts[i].rho))
        return wg_err_set(err, WG_EARG, "point %d: density must be > 0, got %g", i + 1, pts[i].rho);
      if (!(pts[i].mach >= 0.0) || !isfinite(pts[i].mach))
        return wg_err_set(err, WG_EARG, "point %d: Mach must be >= 0, got %g", i + 1, pts[i].mach);
    }
  }
  if (o->nmodes < 0 || o->nmodes > m->n)
    return wg_err_set(err, WG_EARG, "nmodes must be in [0, %d], got %d", m->n, o->nmodes);
  if (!(o->corr_min > 0.0 && o->corr_min < 1.0))
    return wg_err_set(err, WG_EARG, "corr_min must be in (0, 1), got %g", o->corr_min);
  if (o->max_iter < 1) return wg_err_set(err, WG_EARG, "max_iter must be >= 1, got %d", o->max_iter);
  return WG_OK;
}

wg_status wg_flutter_solve(const wg_model *m, wg_flutter_method method,
                           const wg_flight_point *pts, int npts, const double *ks, int nk,
                           const wg_flutter_opts *opts, wg_flutter_result **res, wg_err *err) {
  *res = NULL;
  wg_flutter_opts o;
  if (opts != NULL) o = *opts;
  else wg_flutter_opts_default(&o);
  wg_status st = check_inputs(m, method, pts, npts, ks, nk, &o, err);
  if (st != WG_OK) return st;
  int n = m->n, nm = o.nmodes > 0 ? o.nmodes : n;
  int npath = method == WG_FLUTTER_K ? nk : npts;

  tracker T;
  memset(&T, 0, sizeof T);
  T.m = m, T.method = method, T.o = &o, T.pts = pts, T.ks = ks, T.npath = npath, T.n = n;
  T.nv = method == WG_FLUTTER_P ? m->nx : method == WG_FLUTTER_PK ? 2 * n : n;
  int nv = T.nv;

  wg_flutter_result *R = calloc(1, sizeof *R);
  follow *Fw = calloc((size_t)nm, sizeof *Fw);
  double complex *vbuf = malloc(((size_t)nm + 3) * (size_t)nv * sizeof *vbuf + 64);
  double complex *phi = malloc((size_t)n * (size_t)nm * sizeof *phi + 64);
  double complex *held = malloc((size_t)nm * sizeof *held + 16);
  if (R == NULL || Fw == NULL || vbuf == NULL || phi == NULL || held == NULL) {
    st = wg_err_set(err, WG_ENOMEM, "out of memory for the flutter result");
    goto fail;
  }
  R->method = method, R->n = n, R->nmodes = nm, R->npts_requested = npath;
  R->roots = calloc((size_t)npath * nm, sizeof *R->roots);
  R->shapes = calloc((size_t)npath * nm * n + 1, sizeof *R->shapes);
  R->invacuo = calloc((size_t)nm, sizeof *R->invacuo);
  R->lost_at = malloc((size_t)nm * sizeof *R->lost_at + 16);
  R->lost_why = calloc((size_t)nm, sizeof *R->lost_why);
  if (R->roots == NULL || R->shapes == NULL || R->invacuo == NULL || R->lost_at == NULL ||
      R->lost_why == NULL) {
    st = wg_err_set(err, WG_ENOMEM, "out of memory for %d points x %d modes", npath, nm);
    goto fail;
  }
  for (int j = 0; j < nm; j++) R->lost_at[j] = -1;
  if ((st = tracker_init(&T, err)) != WG_OK) goto fail;
  if ((st = invacuo(m, nm, R->invacuo, phi, err)) != WG_OK) goto fail;
  for (int j = 0; j < nm; j++) Fw[j].v = vbuf + (size_t)j * nv;
  double complex *vtry = vbuf + (size_t)nm * nv, *vloc = vtry + nv, *vtmp = vloc + nv;

  /* ---- starting roots at the first point ---- */
  if (method == WG_FLUTTER_P) {
    /* full eigen-decomposition, each in-vacuo mode takes the nearest unclaimed upper root */
    if ((st = build(&T, 0.0, 0.0, err)) != WG_OK) goto fail;
    wg_mat *w = wg_mat_new(nv, 1, WG_COMPLEX, err), *VR = wg_mat_new(nv, nv, WG_COMPLEX, err);
    int *taken = calloc((size_t)nv, sizeof *taken);
    if (w == NULL || VR == NULL || taken == NULL) st = wg_err_set(err, WG_ENOMEM, "out of memory");
    if (st == WG_OK) st = wg_la_eig(w, VR, NULL, T.Ar, err);
    for (int j = 0; st == WG_OK && j < nm; j++) {
      int best = -1;
      double bd = HUGE_VAL;
      for (int i = 0; i < nv; i++) {
        double complex z = WG_CX(w)[i];
        if (taken[i] || cimag(z) < 0.0) continue;
        double d = cabs(z - I * R->invacuo[j]);
        if (d < bd) bd = d, best = i;
      }
      if (best < 0) {
        st = wg_err_set(err, WG_ENOCONV, "p-method: no root near in-vacuo mode %d (%.6g rad/s) "
                        "at the first point", j + 1, R->invacuo[j]);
        break;
      }
      taken[best] = 1;
      Fw[j].s = WG_CX(w)[best];
      for (int i = 0; i < nv; i++) Fw[j].v[i] = WG_CAT(VR, i, best);
    }
    free(taken);
    wg_mat_free(w);
    wg_mat_free(VR);
    if (st != WG_OK) goto fail;
    for (int j = 0; j < nm; j++) {
      double k;
      if ((st = correct(&T, 0.0, &Fw[j].s, Fw[j].v, &k, err)) != WG_OK) goto fail;
      Fw[j].k = k;
    }
  } else if (method == WG_FLUTTER_PK) {
    /* Each in-vacuo mode j starts from the eigenpair of the p-k matrix at its own k_j =
     * omega_j bref / V0 (a full xgeev) nearest i omega_j and not held by an earlier mode; this
     * keeps strongly coupled modes apart at the first point. The corrector then matches k. */
    wg_mat *Aj = wg_mat_new(nv, nv, WG_REAL, err), *wj_ = wg_mat_new(nv, 1, WG_COMPLEX, err);
    wg_mat *VRj = wg_mat_new(nv, nv, WG_COMPLEX, err);
    if (Aj == NULL || wj_ == NULL || VRj == NULL) {
      wg_mat_free(Aj), wg_mat_free(wj_), wg_mat_free(VRj);
      st = wg_err_set(err, WG_ENOMEM, "out of memory");
      goto fail;
    }
    double V0 = pts[0].V;
    for (int j = 0; j < nm; j++) {
      double wj = R->invacuo[j];
      Fw[j].s = CMPLX(-1e-6 * (wj + 1.0), wj);
      for (int i = 0; i < n; i++) {
        Fw[j].v[i] = phi[(size_t)j * n + i];
        Fw[j].v[n + i] = Fw[j].s * phi[(size_t)j * n + i];
      }
      double kj = V0 > 0.0 ? wj * m->bref / V0 : 0.0;
      if (V0 > 0.0 && build(&T, 0.0, kj, err) == WG_OK) {
        for (size_t q = 0; q < (size_t)nv * nv; q++) WG_RE(Aj)[q] = creal(T.Az[q]);
        if (wg_la_eig(wj_, VRj, NULL, Aj, err) == WG_OK) {
          int best = -1;
          double bd = HUGE_VAL;
          for (int i = 0; i < nv; i++) {
            double complex z = WG_CX(wj_)[i];
            if (cimag(z) < 0.0) continue;
            int held_before = 0;
            for (int l = 0; l < j; l++)
              if (cabs(Fw[l].s - z) <= 1e-6 * (cabs(z) + 1e-300)) held_before = 1;
            double d = cabs(z - I * wj);
            if (!held_before && d < bd) bd = d, best = i;
          }
          if (best >= 0) {
            Fw[j].s = WG_CX(wj_)[best];
            for (int i = 0; i < nv; i++) Fw[j].v[i] = WG_CAT(VRj, i, best);
          }
        }
      }
      double k;
      st = correct(&T, 0.0, &Fw[j].s, Fw[j].v, &k, err);
      if (st != WG_OK) {
        char buf[160];
        where(&T, 0.0, buf, sizeof buf);
        if (st == WG_ERANGE) /* the cause is the table, not the iteration */
          st = wg_err_set(err, st, "p-k cannot start mode %d at %s: %s", j + 1, buf, err ? err->msg : "");
        else
          st = wg_err_set(err, st, "p-k did not converge at %s, mode %d, after %d iterations", buf,
                          j + 1, o.max_iter);
        wg_mat_free(Aj), wg_mat_free(wj_), wg_mat_free(VRj);
        goto fail;
      }
      Fw[j].k = k;
    }
    wg_mat_free(Aj), wg_mat_free(wj_), wg_mat_free(VRj);
  } else { /* k-method: lambda = 1/omega^2 at the first k, from the in-vacuo guess */
    for (int j = 0; j < nm; j++) {
      double wj = R->invacuo[j];
      Fw[j].s = wj > 0.0 ? 1.0 / (wj * wj) : 1.0;
      for (int i = 0; i < n; i++) Fw[j].v[i] = phi[(size_t)j * n + i];
      double k;
      if ((st = correct(&T, 0.0, &Fw[j].s, Fw[j].v, &k, err)) != WG_OK) {
        st = wg_err_set(err, st, "k-method did not converge at k=%.6g, mode %d", ks[0], j + 1);
        goto fail;
      }
      Fw[j].k = k;
    }
  }
  for (int j = 0; j < nm; j++)
    for (int i = 0; i < j; i++)
      if (R->lost_at[i] < 0 && R->lost_at[j] < 0 && cabs(Fw[i].s - Fw[j].s) <= 1e-7 * cabs(Fw[j].s)) {
        st = wg_err_set(err, WG_ENOCONV, "%s: modes %d and %d start on the same root at the first "
                        "point (%.6g%+.6gi)", method_name(method), i + 1, j + 1, creal(Fw[j].s),
                        cimag(Fw[j].s));
        if (!o.drop_lost) goto fail;
        /* the later mode is not followed: past a coalescence there are fewer distinct roots */
        R->lost_at[j] = 0;
        snprintf(R->lost_why[j], WG_ERR_MSGLEN, "%s", err->msg);
        st = WG_OK;
      }
  for (int j = 0; j < nm; j++) {
    T.iterations = 0;
    Fw[j].sig = crossing_class(&T, Fw[j].s);
    if (R->lost_at[j] == 0) {
      wg_flutter_root *rt = &R->roots[j];
      double V, rho, mach;
      path_at(&T, 0.0, &V, &rho, &mach);
      rt->s = CMPLX(NAN, NAN);
      rt->V = method == WG_FLUTTER_K ? NAN : V, rt->rho = rho, rt->mach = mach;
      rt->k = NAN, rt->g = NAN, rt->iterations = 0;
      for (int i = 0; i < n; i++) R->shapes[(size_t)j * n + i] = CMPLX(NAN, NAN);
      continue;
    }
    fill_root(&T, 0.0, Fw[j].s, Fw[j].k, &R->roots[j]);
    shape_of(Fw[j].v, n, R->shapes + (size_t)j * n);
  }
  R->npts = 1;

  /* ---- along the path ---- */
  for (int p = 1; p < npath; p++) {
    int alive = 0;
    for (int j = 0; j < nm; j++) {
      wg_flutter_root *rt = &R->roots[(size_t)p * nm + j];
      if (R->lost_at[j] < 0) {
        st = advance(&T, j, &Fw[j], (double)p, held, j, R, vtry, vloc, vtmp, err);
        if (st != WG_OK && (!o.drop_lost || st == WG_EINTR || st == WG_ENOMEM)) goto partial;
        if (st != WG_OK) { /* drop this root from here on */
          R->lost_at[j] = p;
          snprintf(R->lost_why[j], WG_ERR_MSGLEN, "%s", err->msg);
          st = WG_OK;
        }
      }
      if (R->lost_at[j] >= 0) {
        double V, rho, mach;
        path_at(&T, (double)p, &V, &rho, &mach);
        rt->s = CMPLX(NAN, NAN);
        rt->V = method == WG_FLUTTER_K ? NAN : V, rt->rho = rho, rt->mach = mach;
        rt->k = NAN, rt->g = NAN, rt->iterations = 0;
        for (int i = 0; i < n; i++) R->shapes[((size_t)p * nm + j) * n + i] = CMPLX(NAN, NAN);
        held[j] = CMPLX(NAN, NAN);
        continue;
      }
      alive++;
      held[j] = Fw[j].s;
      fill_root(&T, (double)p, Fw[j].s, Fw[j].k, rt);
      shape_of(Fw[j].v, n, R->shapes + ((size_t)p * nm + j) * n);
    }
    R->npts = p + 1;
    if (o.progress != NULL) o.progress(o.progress_ctx, p + 1, npath);
    if (alive == 0) {
      char last[WG_ERR_MSGLEN];
      snprintf(last, sizeof last, "%s", err->msg);
      st = wg_err_set(err, WG_ENOCONV, "%s; no root is left to follow", last);
      goto partial;
    }
  }
  /* crossings in path order */
  for (int a = 1; a < R->ncross; a++)
    for (int b = a; b > 0 && R->cross[b].t < R->cross[b - 1].t; b--) {
      wg_flutter_crossing x = R->cross[b];
      R->cross[b] = R->cross[b - 1];
      R->cross[b - 1] = x;
    }
  R->status = WG_OK;
  tracker_free(&T);
  free(Fw);
  free(vbuf);
  free(phi);
  free(held);
  *res = R;
  return WG_OK;

partial:
  R->status = st;
  snprintf(R->message, sizeof R->message, "%s", err->msg);
  tracker_free(&T);
  free(Fw);
  free(vbuf);
  free(phi);
  free(held);
  *res = R;
  return st;

fail:
  tracker_free(&T);
  free(Fw);
  free(vbuf);
  free(phi);
  free(held);
  wg_flutter_result_free(R);
  return st;
}

/* {====================================================================== ISA */

wg_status wg_isa(double h, double *T, double *p, double *rho, double *a, wg_err *err) {
  /* base geopotential altitude (m), lapse rate (K/m) of the layers of ISO 2533 / USSA 1976 */
  static const double hb[] = {0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0, 84852.0};
  static const double lapse[] = {-0.0065, 0.0, 0.001, 0.0028, 0.0, -0.0028, -0.002};
  const double g0 = 9.80665, Rair = 287.05287, gamma = 1.4;
  if (!(h >= -2000.0 && h <= 84852.0))
    return wg_err_set(err, WG_ERANGE, "altitude %g m is outside the standard atmosphere's range "
                      "[-2000, 84852] m", h);
  double Tb = 288.15, pb = 101325.0;
  int layer = 0;
  for (; layer < 6 && h > hb[layer + 1]; layer++) { /* base values of the next layer */
    double dh = hb[layer + 1] - hb[layer], L = lapse[layer];
    double Tn = Tb + L * dh;
    pb = L == 0.0 ? pb * exp(-g0 * dh / (Rair * Tb)) : pb * pow(Tn / Tb, -g0 / (L * Rair));
    Tb = Tn;
  }
  double dh = h - hb[layer], L = lapse[layer];
  double Th = Tb + L * dh;
  double ph = L == 0.0 ? pb * exp(-g0 * dh / (Rair * Tb)) : pb * pow(Th / Tb, -g0 / (L * Rair));
  *T = Th;
  *p = ph;
  *rho = ph / (Rair * Th);
  *a = sqrt(gamma * Rair * Th);
  return WG_OK;
}

/* }====================================================================== */
