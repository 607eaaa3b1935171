/* Modal models with tabulated Q(ik): construction, checks and interpolation.
 * See wagner/modal.h for the model and docs/methods/modal.md for the equations. */
#include "wagner/modal.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct modal_impl {
  wg_modal_table t;
  double *k, *mach;
  double complex *Q;  /* nmach * nk blocks of n*n */
  double complex *D2; /* spline second derivatives, same layout (NULL for linear) */
  char (*names)[WG_MODAL_NAMELEN];
} modal_impl;

static void modal_free(void *p) {
  modal_impl *m = (modal_impl *)p;
  if (m == NULL) return;
  free(m->k);
  free(m->mach);
  free(m->Q);
  free(m->D2);
  free(m->names);
  free(m);
}

void wg_modal_spec_init(wg_modal_spec *s) {
  memset(s, 0, sizeof *s);
  s->bref = 1.0;
  s->interp = WG_MODAL_SPLINE;
  s->mach_interp = WG_MODAL_MACH_LINEAR;
}

const wg_modal_table *wg_modal_get_table(const wg_model *m) {
  if (m == NULL || m->free_impl != modal_free || m->impl == NULL) return NULL;
  return &((const modal_impl *)m->impl)->t;
}

/* {====================================================================== checks */

static const char *nonfinite_word(double x) { return isnan(x) ? "NaN" : "infinite"; }

/* Every entry of the real n x n matrix A finite. */
static wg_status check_finite_real(const wg_mat *A, const char *what, wg_err *err) {
  for (int j = 0; j < A->n; j++)
    for (int i = 0; i < A->m; i++) {
      double x = WG_AT(A, i, j);
      if (!isfinite(x))
        return wg_err_set(err, WG_ENONFINITE, "%s(%d,%d) is %s", what, i + 1, j + 1,
                          nonfinite_word(x));
    }
  return WG_OK;
}

static double maxabs_real(const wg_mat *A) {
  double a = 0.0;
  for (size_t p = 0; p < wg_mat_numel(A); p++)
    if (fabs(WG_RE(A)[p]) > a) a = fabs(WG_RE(A)[p]);
  return a;
}

/* A symmetric to tol * max|a_ij|; names the worst pair. */
static wg_status check_symmetric(const wg_mat *A, const char *what, double tol, wg_err *err) {
  double amax = maxabs_real(A), dmax = 0.0;
  int bi = 0, bj = 0;
  for (int j = 0; j < A->n; j++)
    for (int i = j + 1; i < A->n; i++) {
      double d = fabs(WG_AT(A, i, j) - WG_AT(A, j, i));
      if (d > dmax) {
        dmax = d;
        bi = i;
        bj = j;
      }
    }
  if (dmax > tol * amax)
    return wg_err_set(err, WG_EARG,
                      "%s is not symmetric: %s(%d,%d) = %.10g but %s(%d,%d) = %.10g (difference "
                      "%.3g exceeds %.3g * max|%s(i,j)| = %.3g)",
                      what, what, bi + 1, bj + 1, WG_AT(A, bi, bj), what, bj + 1, bi + 1,
                      WG_AT(A, bj, bi), dmax, tol, what, tol * amax);
  return WG_OK;
}

/* Off-diagonal entries of A at most tol * max|a_ii|. */
static wg_status check_diagonal(const wg_mat *A, const char *what, double tol, wg_err *err) {
  double dmax = 0.0;
  for (int i = 0; i < A->n; i++)
    if (fabs(WG_AT(A, i, i)) > dmax) dmax = fabs(WG_AT(A, i, i));
  for (int j = 0; j < A->n; j++)
    for (int i = 0; i < A->n; i++)
      if (i != j && fabs(WG_AT(A, i, j)) > tol * dmax)
        return wg_err_set(err, WG_EARG,
                          "modal damping ratios (zeta) need a diagonal %s, but %s(%d,%d) = %.6g "
                          "(more than %.3g * max|%s(i,i)| = %.3g); give B instead",
                          what, what, i + 1, j + 1, WG_AT(A, i, j), tol, what, tol * dmax);
  return WG_OK;
}

/* A list of values finite, >= 0 and strictly increasing. */
static wg_status check_list(const double *x, int n, const char *what, wg_err *err) {
  if (n < 1) return wg_err_set(err, WG_EARG, "at least one %s value is needed, got %d", what, n);
  for (int i = 0; i < n; i++) {
    if (!isfinite(x[i]))
      return wg_err_set(err, WG_ENONFINITE, "%s[%d] is %s", what, i + 1, nonfinite_word(x[i]));
    if (x[i] < 0.0) return wg_err_set(err, WG_EARG, "%s[%d] = %g is negative", what, i + 1, x[i]);
    if (i > 0 && !(x[i] > x[i - 1]))
      return wg_err_set(err, WG_EARG,
                        "%s must be strictly increasing, but %s[%d] = %.10g follows %s[%d] = %.10g",
                        what, what, i + 1, x[i], what, i, x[i - 1]);
  }
  return WG_OK;
}

/* M positive definite, by LAPACK Cholesky; on failure the smallest eigenvalue is reported. */
static wg_status check_pd(const wg_mat *M, wg_err *err) {
  int n = M->n;
  wg_err e2;
  wg_err_clear(&e2);
  wg_mat *R = wg_mat_new(n, n, WG_REAL, err);
  if (R == NULL) return err ? err->status : WG_ENOMEM;
  wg_status st = wg_la_chol(R, M, &e2);
  if (st == WG_ENOTPD) {
    double lmin = NAN;
    wg_mat *w = wg_mat_new(n, 1, WG_REAL, NULL);
    if (w != NULL && wg_la_eigh(w, NULL, M, NULL) == WG_OK) lmin = WG_RE(w)[0];
    wg_mat_free(w);
    const char *p = strstr(e2.msg, "(leading");
    st = wg_err_set(err, WG_ENOTPD,
                    "M (the generalized mass) is not positive definite %s; its smallest "
                    "eigenvalue is %.6g",
                    p != NULL ? p : "", lmin);
  } else if (st != WG_OK) {
    st = wg_err_set(err, st, "M: %s", e2.msg);
  }
  wg_mat_free(R);
  return st;
}

/* }====================================================================== */

/* {====================================================================== splines */

/* Not-a-knot cubic spline second derivatives of the nser series y (m x nser, column-major,
 * y[c * m + j] = value of series c at x[j]) into s (same layout), by LAPACK dgtsv.
 * m >= 4. Scratch: work of 3 * m + (m - 2) * nser doubles. */
static wg_status spline_notaknot(int m, int nser, const double *x, const double *y, double *s,
                                 double *work, wg_err *err) {
  int N = m - 2;
  double *dl = work, *d = dl + m, *du = d + m, *b = du + m;
#define H(j) (x[(j) + 1] - x[(j)])
  for (int r = 0; r < N; r++) {
    int j = r + 1;
    d[r] = 2.0 * (H(j - 1) + H(j));
    if (r > 0) dl[r - 1] = H(j - 1);
    if (r < N - 1) du[r] = H(j);
  }
  {
    double a = H(0), c = H(1);
    d[0] = (a + c) * (a + 2.0 * c) / c;
    if (N > 1) du[0] = (c * c - a * a) / c;
  }
  {
    double a = H(m - 3), c = H(m - 2);
    d[N - 1] = (a + c) * (2.0 * a + c) / a;
    if (N > 1) dl[N - 2] = (a * a - c * c) / a;
  }
  for (int c = 0; c < nser; c++) {
    const double *yc = y + (size_t)c * m;
    for (int r = 0; r < N; r++) {
      int j = r + 1;
      double dj = (yc[j + 1] - yc[j]) / H(j), dj1 = (yc[j] - yc[j - 1]) / H(j - 1);
      b[(size_t)c * N + r] = 6.0 * (dj - dj1);
    }
  }
  lapack_int info = LAPACKE_dgtsv_work(LAPACK_COL_MAJOR, N, nser, dl, d, du, b, N);
  if (info != 0)
    return wg_err_set(err, info > 0 ? WG_ESINGULAR : WG_ELAPACK,
                      "the spline system for Q is singular (LAPACK dgtsv info %d)", (int)info);
  for (int c = 0; c < nser; c++) {
    double *sc = s + (size_t)c * m;
    const double *bc = b + (size_t)c * N;
    for (int r = 0; r < N; r++) sc[r + 1] = bc[r];
    sc[0] = ((H(0) + H(1)) * sc[1] - H(0) * sc[2]) / H(1);
    sc[m - 1] = ((H(m - 3) + H(m - 2)) * sc[m - 2] - H(m - 2) * sc[m - 3]) / H(m - 3);
  }
#undef H
  return WG_OK;
}

/* Second derivatives for every element (real and imaginary parts) of one Mach's table. */
static wg_status build_spline(modal_impl *p, int im, wg_err *err) {
  const wg_modal_table *t = &p->t;
  int m = t->nk, nn = t->n * t->n, nser = 2 * nn;
  size_t blk = (size_t)nn;
  const double complex *Q = p->Q + (size_t)im * m * blk;
  double complex *D = p->D2 + (size_t)im * m * blk;
  if (m <= 2) { /* constant or straight line: zero curvature */
    for (size_t q = 0; q < (size_t)m * blk; q++) D[q] = 0.0;
    return WG_OK;
  }
  if (m == 3) { /* the parabola through the three points: constant second derivative */
    const double *x = t->k;
    for (size_t q = 0; q < blk; q++) {
      double complex d1 = (Q[blk + q] - Q[q]) / (x[1] - x[0]);
      double complex d2 = (Q[2 * blk + q] - Q[blk + q]) / (x[2] - x[1]);
      double complex c = 2.0 * (d2 - d1) / (x[2] - x[0]);
      D[q] = D[blk + q] = D[2 * blk + q] = c;
    }
    return WG_OK;
  }
  size_t ny = (size_t)m * nser;
  double *y = malloc(ny * sizeof *y), *s = malloc(ny * sizeof *s);
  double *work = malloc(((size_t)3 * m + (size_t)(m - 2) * nser) * sizeof *work);
  wg_status st = WG_OK;
  if (y == NULL || s == NULL || work == NULL) {
    st =
        wg_err_set(err, WG_ENOMEM, "out of memory building the Q spline (%d x %d series)", m, nser);
  } else {
    for (int j = 0; j < m; j++)
      for (size_t q = 0; q < blk; q++) {
        y[(2 * q) * m + j] = creal(Q[j * blk + q]);
        y[(2 * q + 1) * m + j] = cimag(Q[j * blk + q]);
      }
    st = spline_notaknot(m, nser, t->k, y, s, work, err);
    if (st == WG_OK)
      for (int j = 0; j < m; j++)
        for (size_t q = 0; q < blk; q++)
          D[j * blk + q] = CMPLX(s[(2 * q) * m + j], s[(2 * q + 1) * m + j]);
  }
  free(y);
  free(s);
  free(work);
  return st;
}

/* }====================================================================== */

/* {====================================================================== evaluation */

/* Index i in [0, n-2] of the interval [x_i, x_{i+1}] holding v (clamped at both ends). */
static int find_interval(const double *x, int n, double v) {
  int lo = 0, hi = n - 1;
  if (v <= x[0]) return 0;
  if (v >= x[n - 1]) return n - 2;
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (x[mid] <= v)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

/* out (+)= w * Q_im(k), k already range-checked. */
static void eval_k(const modal_impl *p, int im, double k, double w, int accumulate,
                   double complex *out) {
  const wg_modal_table *t = &p->t;
  size_t blk = (size_t)t->n * t->n;
  const double complex *Q = p->Q + (size_t)im * t->nk * blk;
  int m = t->nk;
  const double complex *exact = NULL;
  if (m == 1) exact = Q;
  for (int j = 0; exact == NULL && j < m; j++)
    if (t->k[j] == k) exact = Q + (size_t)j * blk;
  if (exact != NULL) {
    for (size_t q = 0; q < blk; q++) out[q] = accumulate ? out[q] + w * exact[q] : w * exact[q];
    return;
  }
  int i = find_interval(t->k, m, k);
  double h = t->k[i + 1] - t->k[i];
  double A = (t->k[i + 1] - k) / h, B = (k - t->k[i]) / h;
  const double complex *y0 = Q + (size_t)i * blk, *y1 = y0 + blk;
  if (p->D2 == NULL) {
    for (size_t q = 0; q < blk; q++) {
      double complex v = A * y0[q] + B * y1[q];
      out[q] = accumulate ? out[q] + w * v : w * v;
    }
    return;
  }
  const double complex *s0 = p->D2 + (size_t)im * m * blk + (size_t)i * blk, *s1 = s0 + blk;
  double ca = (A * A * A - A) * h * h / 6.0, cb = (B * B * B - B) * h * h / 6.0;
  for (size_t q = 0; q < blk; q++) {
    double complex v = A * y0[q] + B * y1[q] + ca * s0[q] + cb * s1[q];
    out[q] = accumulate ? out[q] + w * v : w * v;
  }
}

wg_status wg_modal_eval(const wg_model *m, double k, double mach, wg_mat *Qout, wg_err *err) {
  const wg_modal_table *t = wg_modal_get_table(m);
  if (t == NULL) return wg_err_set(err, WG_EARG, "not a modal model");
  const modal_impl *p = (const modal_impl *)m->impl;
  if (Qout->m != t->n || Qout->n != t->n || Qout->kind != WG_COMPLEX)
    return wg_err_set(err, WG_EDIM, "Q must be %dx%d complex, got %dx%d", t->n, t->n, Qout->m,
                      Qout->n);
  if (!isfinite(k) || k < 0.0)
    return wg_err_set(err, WG_EARG, "reduced frequency must be finite and >= 0, got %g", k);
  if (!isfinite(mach) || mach < 0.0)
    return wg_err_set(err, WG_EARG, "Mach number must be finite and >= 0, got %g", mach);
  /* range in k, with a slack of a few ulps so a k computed as k_m - (rounding) is accepted */
  double k0 = t->k[0], k1 = t->k[t->nk - 1], slack = 8.0 * DBL_EPSILON * (k1 > 1.0 ? k1 : 1.0);
  if (!t->extrapolate) {
    if (k < k0 - slack)
      return wg_err_set(err, WG_ERANGE,
                        "reduced frequency k = %.10g is below the first tabulated k = %.10g "
                        "(tabulate k = 0 to cover k -> 0, or set extrapolate = true)",
                        k, k0);
    if (k > k1 + slack)
      return wg_err_set(err, WG_ERANGE,
                        "reduced frequency k = %.10g is above the last tabulated k = %.10g "
                        "(set extrapolate = true to continue the end %s)",
                        k, k1, p->D2 ? "cubic" : "segment");
    if (k < k0) k = k0;
    if (k > k1) k = k1;
  }
  /* Mach: never extrapolated */
  double m0 = t->mach[0], m1 = t->mach[t->nmach - 1];
  double mslack = 8.0 * DBL_EPSILON * (m1 > 1.0 ? m1 : 1.0);
  if (mach < m0 - mslack || mach > m1 + mslack) {
    if (t->nmach == 1)
      return wg_err_set(err, WG_ERANGE, "Q is tabulated only at Mach %.6g, got Mach %.6g", m0,
                        mach);
    return wg_err_set(err, WG_ERANGE,
                      "Mach %.6g is outside the tabulated range [%.6g, %.6g] (Mach numbers are "
                      "never extrapolated)",
                      mach, m0, m1);
  }
  if (mach < m0) mach = m0;
  if (mach > m1) mach = m1;
  double complex *out = WG_CX(Qout);
  if (t->nmach == 1) {
    eval_k(p, 0, k, 1.0, 0, out);
    return WG_OK;
  }
  int i = find_interval(t->mach, t->nmach, mach);
  double a = t->mach[i], b = t->mach[i + 1];
  if (t->mach_interp == WG_MODAL_MACH_NEAREST) {
    eval_k(p, (mach - a <= b - mach) ? i : i + 1, k, 1.0, 0, out);
    return WG_OK;
  }
  if (mach == a) {
    eval_k(p, i, k, 1.0, 0, out);
  } else if (mach == b) {
    eval_k(p, i + 1, k, 1.0, 0, out);
  } else {
    double s = (mach - a) / (b - a);
    eval_k(p, i, k, 1.0 - s, 0, out);
    eval_k(p, i + 1, k, s, 1, out);
  }
  return WG_OK;
}

static wg_status modal_q(const wg_model *m, double k, double mach, wg_mat *Q, wg_err *err) {
  return wg_modal_eval(m, k, mach, Q, err);
}

/* }====================================================================== */

/* {====================================================================== construction */

static void describe_entry(const wg_modal_spec *s, int im, int ik, char *buf, size_t len) {
  snprintf(buf, len, "Q at Mach %.6g, k = %.6g (Mach %d of %d, k %d of %d)", s->mach[im], s->k[ik],
           im + 1, s->nmach, ik + 1, s->nk);
}

static wg_status check_spec(const wg_modal_spec *s, wg_err *err) {
  wg_status st;
  if (s->M == NULL || s->K == NULL) return wg_err_set(err, WG_EARG, "M and K are required");
  const wg_mat *mats[3] = {s->M, s->K, s->B};
  const char *mname[3] = {"M", "K", "B"};
  int n = s->M->m;
  if (n < 1) return wg_err_set(err, WG_EDIM, "M is empty (%dx%d)", s->M->m, s->M->n);
  for (int i = 0; i < 3; i++) {
    const wg_mat *A = mats[i];
    if (A == NULL) continue;
    if (A->kind != WG_REAL) return wg_err_set(err, WG_EARG, "%s must be real", mname[i]);
    if (A->m != n || A->n != n)
      return wg_err_set(err, WG_EDIM, "%s is %dx%d, but M is %dx%d: all must be n x n (n = %d)",
                        mname[i], A->m, A->n, s->M->m, s->M->n, n);
    if ((st = check_finite_real(A, mname[i], err)) != WG_OK) return st;
  }
  if (s->B != NULL && s->zeta != NULL)
    return wg_err_set(err, WG_EARG, "give either B or zeta (modal damping ratios), not both");
  if (!isfinite(s->g)) return wg_err_set(err, WG_ENONFINITE, "g is %s", nonfinite_word(s->g));
  if (!(s->bref > 0.0) || !isfinite(s->bref))
    return wg_err_set(err, WG_EARG,
                      "bref (the reference semi-chord) must be finite and > 0, got %g", s->bref);
  if (s->zeta != NULL)
    for (int i = 0; i < n; i++)
      if (!isfinite(s->zeta[i]))
        return wg_err_set(err, WG_ENONFINITE, "zeta[%d] is %s", i + 1, nonfinite_word(s->zeta[i]));
  if ((st = check_list(s->k, s->nk, "k", err)) != WG_OK) return st;
  if ((st = check_list(s->mach, s->nmach, "mach", err)) != WG_OK) return st;
  if (s->Q == NULL) return wg_err_set(err, WG_EARG, "the Q table is missing");
  if (s->interp != WG_MODAL_SPLINE && s->interp != WG_MODAL_LINEAR)
    return wg_err_set(err, WG_EARG, "unknown k interpolation %d", (int)s->interp);
  if (s->mach_interp != WG_MODAL_MACH_LINEAR && s->mach_interp != WG_MODAL_MACH_NEAREST)
    return wg_err_set(err, WG_EARG, "unknown Mach interpolation %d", (int)s->mach_interp);
  char what[120];
  for (int im = 0; im < s->nmach; im++)
    for (int ik = 0; ik < s->nk; ik++) {
      const wg_modal_block *b = &s->Q[im * s->nk + ik];
      describe_entry(s, im, ik, what, sizeof what);
      if (b->A == NULL) return wg_err_set(err, WG_EARG, "%s is missing", what);
      if (b->i0 < 0 || b->j0 < 0 || b->i0 + n > b->A->m || b->j0 + n > b->A->n)
        return wg_err_set(err, WG_EDIM,
                          "%s: a %dx%d block at (%d,%d) does not fit in a %dx%d matrix", what, n, n,
                          b->i0 + 1, b->j0 + 1, b->A->m, b->A->n);
      for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
          double complex z = wg_mat_getz(b->A, (size_t)(b->j0 + j) * b->A->m + (b->i0 + i));
          if (!isfinite(creal(z)) || !isfinite(cimag(z)))
            return wg_err_set(err, WG_ENONFINITE, "%s: element (%d,%d) is %s", what, i + 1, j + 1,
                              isnan(creal(z)) || isnan(cimag(z)) ? "NaN" : "infinite");
        }
    }
  if (s->names != NULL)
    for (int i = 0; i < n; i++) {
      if (s->names[i] == NULL) return wg_err_set(err, WG_EARG, "names[%d] is missing", i + 1);
      if (strlen(s->names[i]) >= WG_MODAL_NAMELEN)
        return wg_err_set(err, WG_EARG, "names[%d] is longer than %d characters", i + 1,
                          WG_MODAL_NAMELEN - 1);
    }
  return WG_OK;
}

/* dst = (src + src^T) / 2 */
static void symmetrize(wg_mat *dst, const wg_mat *src) {
  int n = src->n;
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) WG_AT(dst, i, j) = 0.5 * (WG_AT(src, i, j) + WG_AT(src, j, i));
}

wg_model *wg_modal_new(const wg_modal_spec *s, wg_err *err) {
  if (s == NULL) {
    wg_err_set(err, WG_EARG, "no specification given");
    return NULL;
  }
  if (check_spec(s, err) != WG_OK) return NULL;
  int n = s->M->n;
  double tol = s->sym_tol > 0.0 ? s->sym_tol : 1e-6;
  if (check_symmetric(s->M, "M", tol, err) != WG_OK) return NULL;
  if (check_symmetric(s->K, "K", tol, err) != WG_OK) return NULL;
  if (s->zeta != NULL) {
    if (check_diagonal(s->M, "M", tol, err) != WG_OK) return NULL;
    if (check_diagonal(s->K, "K", tol, err) != WG_OK) return NULL;
    for (int i = 0; i < n; i++)
      if (WG_AT(s->K, i, i) < 0.0) {
        wg_err_set(err, WG_EARG,
                   "zeta needs K(i,i) >= 0 for omega_i = sqrt(K(i,i)/M(i,i)), but K(%d,%d) = %g",
                   i + 1, i + 1, WG_AT(s->K, i, i));
        return NULL;
      }
  }
  wg_model *m = wg_model_new(n, "modal", err);
  if (m == NULL) return NULL;
  symmetrize(m->M, s->M);
  symmetrize(m->K, s->K);
  if (check_pd(m->M, err) != WG_OK) {
    wg_model_free(m);
    return NULL;
  }
  if (s->B != NULL) wg_mat_copy(m->B, s->B, NULL);
  if (s->zeta != NULL)
    for (int i = 0; i < n; i++)
      WG_AT(m->B, i, i) = 2.0 * s->zeta[i] * sqrt(WG_AT(m->K, i, i) * WG_AT(m->M, i, i));
  m->g = s->g;
  m->bref = s->bref;

  modal_impl *p = calloc(1, sizeof *p);
  if (p == NULL) {
    wg_err_set(err, WG_ENOMEM, "out of memory creating a modal model");
    wg_model_free(m);
    return NULL;
  }
  m->impl = p;
  m->free_impl = modal_free;
  size_t blk = (size_t)n * n, nq = (size_t)s->nk * s->nmach * blk;
  p->k = malloc((size_t)s->nk * sizeof *p->k);
  p->mach = malloc((size_t)s->nmach * sizeof *p->mach);
  p->Q = malloc(nq * sizeof *p->Q);
  p->names = calloc((size_t)n, sizeof *p->names);
  if (s->interp == WG_MODAL_SPLINE) p->D2 = malloc(nq * sizeof *p->D2);
  if (p->k == NULL || p->mach == NULL || p->Q == NULL || p->names == NULL ||
      (s->interp == WG_MODAL_SPLINE && p->D2 == NULL)) {
    wg_err_set(err, WG_ENOMEM, "out of memory storing a %dx%dx%dx%d Q table", n, n, s->nk,
               s->nmach);
    wg_model_free(m);
    return NULL;
  }
  memcpy(p->k, s->k, (size_t)s->nk * sizeof *p->k);
  memcpy(p->mach, s->mach, (size_t)s->nmach * sizeof *p->mach);
  for (int e = 0; e < s->nk * s->nmach; e++) {
    const wg_modal_block *b = &s->Q[e];
    for (int j = 0; j < n; j++)
      for (int i = 0; i < n; i++)
        p->Q[(size_t)e * blk + (size_t)j * n + i] =
            wg_mat_getz(b->A, (size_t)(b->j0 + j) * b->A->m + (b->i0 + i));
  }
  for (int i = 0; i < n; i++)
    if (s->names != NULL) {
      snprintf(p->names[i], WG_MODAL_NAMELEN, "%s", s->names[i]);
      /* the model's coordinate names: the mode names given ("q1", ... for the unnamed) */
      if (s->names[i][0] != '\0' && wg_model_set_coord_name(m, i, s->names[i], err) != WG_OK) {
        wg_model_free(m);
        return NULL;
      }
    }
  p->t.n = n;
  p->t.nk = s->nk;
  p->t.nmach = s->nmach;
  p->t.k = p->k;
  p->t.mach = p->mach;
  p->t.Q = p->Q;
  p->t.interp = s->interp;
  p->t.mach_interp = s->mach_interp;
  p->t.extrapolate = s->extrapolate != 0;
  p->t.names = (const char(*)[WG_MODAL_NAMELEN])p->names;
  if (p->D2 != NULL)
    for (int im = 0; im < s->nmach; im++)
      if (build_spline(p, im, err) != WG_OK) {
        wg_model_free(m);
        return NULL;
      }
  m->Q = modal_q;
  return m;
}

/* }====================================================================== */
