/* Rational function approximation of Q(ik): Roger, matrix Pade, minimum state, and their
 * state-space models. See wagner/rfa.h and docs/methods/rfa.md. */
#include "wagner/rfa.h"

#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void wg_rfa_opts_default(wg_rfa_opts *o) {
  o->nlags = 2;
  o->lags = NULL;
  o->optimize = 0;
  o->exact_k0 = 0;
  o->weights = NULL;
  o->max_iter = 0; /* 0: 200 minimum-state iterations, 400 optimiser evaluations */
  o->relax = 0.5;
  o->tol = 1e-10;
}

/* {====================================================================== the data */

typedef struct fitdata {
  int n, nk, nl;
  const double *k;
  double *qr, *qi;  /* n x n x nk, element (i,j) at k index l: [(l*n + j)*n + i] */
  double *norm;     /* n x n: max_k |Q_ij| (1 when the element is identically zero) */
  double *w;        /* nk: sqrt of the weights */
  int exact_k0;
  int iter_budget;
  double relax, tol;
  wg_err *err;
  wg_status st;     /* failure inside an optimiser callback */
} fitdata;

#define QR(F, i, j, l) ((F)->qr[((size_t)(l) * (F)->n + (j)) * (F)->n + (i)])
#define QI(F, i, j, l) ((F)->qi[((size_t)(l) * (F)->n + (j)) * (F)->n + (i)])

/* ik / (ik + b): real and imaginary parts */
static inline void lagterm(double k, double b, double *re, double *im) {
  double d = k * k + b * b;
  *re = d > 0.0 ? k * k / d : 0.0;
  *im = d > 0.0 ? k * b / d : 0.0;
}

/* Weighted least squares min |W (X c - y)| for several right-hand sides: X is rows x p
 * (column-major), Y rows x nrhs, solution into C (p x nrhs). X and Y are overwritten. */
static wg_status lsq(int rows, int p, int nrhs, double *X, double *Y, double *C, wg_err *err) {
  wg_mat Xm, Ym, Cm;
  wg_mat_init(&Xm, rows, p, WG_REAL, X);
  wg_mat_init(&Ym, rows, nrhs, WG_REAL, Y);
  wg_mat_init(&Cm, p, nrhs, WG_REAL, C);
  return wg_la_lstsq(&Cm, &Xm, &Ym, -1.0, NULL, err);
}

/* }====================================================================== */

/* {====================================================================== Roger and Pade */

/* Least squares of the elements listed in cols (columns of Q; all n rows each) with lags b[nl].
 * Writes the coefficients of those columns into A0, A1, A2, Aj. Returns the weighted sum of
 * squared normalised errors of those elements in *obj. */
static wg_status roger_ls(fitdata *F, const double *b, const int *cols, int ncols, wg_mat *A0,
                          wg_mat *A1, wg_mat *A2, wg_mat **Aj, double *obj) {
  int n = F->n, nk = F->nk, nl = F->nl;
  int fix0 = F->exact_k0;
  int p = (fix0 ? 2 : 3) + nl, rows = 2 * nk, nrhs = n * ncols;
  double *X = malloc(sizeof(double) * ((size_t)rows * p + (size_t)rows * nrhs + (size_t)p * nrhs) + 64);
  if (X == NULL) return wg_err_set(F->err, WG_ENOMEM, "out of memory in the RFA least squares");
  double *Y = X + (size_t)rows * p, *C = Y + (size_t)rows * nrhs;
  for (int l = 0; l < nk; l++) {
    double k = F->k[l], w = F->w[l];
    int re = 2 * l, im = 2 * l + 1, c = 0;
#define XS(r, cc) X[(size_t)(cc) * rows + (r)]
    if (!fix0) {
      XS(re, c) = w, XS(im, c) = 0.0;
      c++;
    }
    XS(re, c) = 0.0, XS(im, c) = w * k; /* A1 */
    c++;
    XS(re, c) = -w * k * k, XS(im, c) = 0.0; /* A2 */
    c++;
    for (int j = 0; j < nl; j++, c++) {
      double tr, ti;
      lagterm(k, b[j], &tr, &ti);
      XS(re, c) = w * tr, XS(im, c) = w * ti;
    }
#undef XS
    for (int cc = 0; cc < ncols; cc++)
      for (int i = 0; i < n; i++) {
        int col = cols[cc];
        double yr = QR(F, i, col, l), yi = QI(F, i, col, l);
        if (fix0) yr -= QR(F, i, col, 0);
        Y[(size_t)(cc * n + i) * rows + re] = w * yr;
        Y[(size_t)(cc * n + i) * rows + im] = w * yi;
      }
  }
  wg_status st = lsq(rows, p, nrhs, X, Y, C, F->err);
  if (st != WG_OK) {
    free(X);
    return st;
  }
  double total = 0.0;
  for (int cc = 0; cc < ncols; cc++)
    for (int i = 0; i < n; i++) {
      int col = cols[cc];
      const double *cf = C + (size_t)(cc * n + i) * p;
      int c = 0;
      double a0 = fix0 ? QR(F, i, col, 0) : cf[c++];
      double a1 = cf[c++], a2 = cf[c++];
      if (A0) WG_AT(A0, i, col) = a0;
      if (A1) WG_AT(A1, i, col) = a1;
      if (A2) WG_AT(A2, i, col) = a2;
      for (int j = 0; j < nl; j++)
        if (Aj) WG_AT(Aj[j], i, col) = cf[c + j];
      double nrm = F->norm[(size_t)col * n + i];
      for (int l = 0; l < nk; l++) {
        double k = F->k[l], fr = a0 - a2 * k * k, fi = a1 * k;
        for (int j = 0; j < nl; j++) {
          double tr, ti;
          lagterm(k, b[j], &tr, &ti);
          fr += cf[c + j] * tr, fi += cf[c + j] * ti;
        }
        double er = (fr - QR(F, i, col, l)) / nrm, ei = (fi - QI(F, i, col, l)) / nrm;
        total += F->w[l] * F->w[l] * (er * er + ei * ei);
      }
    }
  free(X);
  *obj = total;
  return WG_OK;
}

typedef struct lagopt {
  fitdata *F;
  const int *cols;
  int ncols;
} lagopt;

static double lag_objective(unsigned dim, const double *x, double *grad, void *data) {
  (void)grad;
  lagopt *L = data;
  double b[64];
  for (unsigned j = 0; j < dim && j < 64; j++) b[j] = exp(x[j]);
  double obj = HUGE_VAL;
  wg_status st = roger_ls(L->F, b, L->cols, L->ncols, NULL, NULL, NULL, NULL, &obj);
  if (st != WG_OK) L->F->st = st;
  return st == WG_OK ? obj : HUGE_VAL;
}

/* Optimises lags b[nl] (in place) for the listed columns with BOBYQA on log b, within
 * [1e-3, 1e2] x k_max. Returns the evaluations used. */
static int optimise_lags(fitdata *F, double *b, const int *cols, int ncols, double (*objf)(unsigned, const double *, double *, void *), void *data) {
  int nl = F->nl;
  double kmax = F->k[F->nk - 1] > 0.0 ? F->k[F->nk - 1] : 1.0;
  nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, (unsigned)nl);
  if (opt == NULL) return 0;
  double lo[64], hi[64], x[64];
  for (int j = 0; j < nl; j++) {
    lo[j] = log(1e-3 * kmax);
    hi[j] = log(1e2 * kmax);
    x[j] = log(b[j]);
    if (x[j] < lo[j]) x[j] = lo[j];
    if (x[j] > hi[j]) x[j] = hi[j];
  }
  nlopt_set_lower_bounds(opt, lo);
  nlopt_set_upper_bounds(opt, hi);
  nlopt_set_min_objective(opt, objf, data);
  nlopt_set_ftol_rel(opt, 1e-12);
  nlopt_set_xtol_rel(opt, 1e-8);
  nlopt_set_maxeval(opt, F->iter_budget > 0 ? F->iter_budget : 400);
  double minf;
  (void)cols, (void)ncols;
  nlopt_result r = nlopt_optimize(opt, x, &minf);
  int evals = nlopt_get_numevals(opt);
  nlopt_destroy(opt);
  if (r > 0 || r == NLOPT_MAXEVAL_REACHED)
    for (int j = 0; j < nl; j++) b[j] = exp(x[j]);
  return evals;
}

/* }====================================================================== */

/* {====================================================================== minimum state */

/* One least-squares half-step. fix_d: solve A-columns and E with D fixed; else A-rows and D
 * with E fixed. Returns the objective in *obj. */
static wg_status ms_half(fitdata *F, const double *b, int fix_d, wg_mat *A0, wg_mat *A1,
                         wg_mat *A2, wg_mat *D, wg_mat *E, double relax, double *obj) {
  int n = F->n, nk = F->nk, nl = F->nl, fix0 = F->exact_k0;
  int na = fix0 ? 2 : 3, p = na * n + nl, rows = 2 * nk * n;
  double *X = malloc(sizeof(double) * ((size_t)rows * p + rows + p) + 64);
  if (X == NULL) return wg_err_set(F->err, WG_ENOMEM, "out of memory in the minimum-state fit");
  double *Y = X + (size_t)rows * p, *C = Y + rows;
  double *gr = malloc(sizeof(double) * 2 * (size_t)nk * nl + 16);
  if (gr == NULL) {
    free(X);
    return wg_err_set(F->err, WG_ENOMEM, "out of memory in the minimum-state fit");
  }
  double *gi = gr + (size_t)nk * nl;
  for (int l = 0; l < nk; l++)
    for (int j = 0; j < nl; j++) lagterm(F->k[l], b[j], &gr[l * nl + j], &gi[l * nl + j]);
  wg_status st = WG_OK;
  for (int line = 0; line < n && st == WG_OK; line++) { /* a column (fix_d) or a row of Q */
    memset(X, 0, sizeof(double) * (size_t)rows * p);
    int r = 0;
    for (int l = 0; l < nk; l++) {
      double k = F->k[l], w = F->w[l];
      for (int o = 0; o < n; o++) { /* the other index: row i (fix_d) or column j */
        int i = fix_d ? o : line, j = fix_d ? line : o;
        double s = w / F->norm[(size_t)j * n + i];
        int re = r++, im = r++;
#define XS(rr, cc) X[(size_t)(cc) * rows + (rr)]
        int c = o; /* unknowns: A0 (if free), A1, A2 entries indexed by o, then the nl lag unknowns */
        if (!fix0) {
          XS(re, c) = s;
          c += n;
        }
        XS(im, c) = s * k;
        c += n;
        XS(re, c) = -s * k * k;
        int lag0 = na * n;
        for (int q = 0; q < nl; q++) {
          double cr = gr[l * nl + q], ci = gi[l * nl + q];
          double f = fix_d ? WG_AT(D, i, q) : WG_AT(E, q, j);
          XS(re, lag0 + q) += s * cr * f;
          XS(im, lag0 + q) += s * ci * f;
        }
#undef XS
        double yr = QR(F, i, j, l), yi = QI(F, i, j, l);
        if (fix0) yr -= QR(F, i, j, 0);
        Y[re] = s * yr;
        Y[im] = s * yi;
      }
    }
    if ((st = lsq(rows, p, 1, X, Y, C, F->err)) != WG_OK) break;
    for (int o = 0; o < n; o++) {
      int i = fix_d ? o : line, j = fix_d ? line : o;
      int c = o;
      WG_AT(A0, i, j) = fix0 ? QR(F, i, j, 0) : C[c];
      if (!fix0) c += n;
      WG_AT(A1, i, j) = C[c];
      c += n;
      WG_AT(A2, i, j) = C[c];
    }
    for (int q = 0; q < nl; q++) {
      double v = C[na * n + q];
      if (fix_d) WG_AT(E, q, line) = relax * v + (1.0 - relax) * WG_AT(E, q, line);
      else WG_AT(D, line, q) = relax * v + (1.0 - relax) * WG_AT(D, line, q);
    }
  }
  free(X);
  free(gr);
  if (st != WG_OK) return st;
  /* objective with the current coefficients */
  double total = 0.0;
  for (int l = 0; l < nk; l++) {
    double k = F->k[l];
    for (int j = 0; j < n; j++)
      for (int i = 0; i < n; i++) {
        double fr = WG_AT(A0, i, j) - WG_AT(A2, i, j) * k * k, fi = WG_AT(A1, i, j) * k;
        for (int q = 0; q < nl; q++) {
          double tr, ti;
          lagterm(k, b[q], &tr, &ti);
          double de = WG_AT(D, i, q) * WG_AT(E, q, j);
          fr += de * tr, fi += de * ti;
        }
        double nrm = F->norm[(size_t)j * n + i];
        double er = (fr - QR(F, i, j, l)) / nrm, ei = (fi - QI(F, i, j, l)) / nrm;
        total += F->w[l] * F->w[l] * (er * er + ei * ei);
      }
  }
  *obj = total;
  return WG_OK;
}

/* Alternating least squares for D and E with lags b fixed. */
static wg_status ms_fit(fitdata *F, const double *b, wg_mat *A0, wg_mat *A1, wg_mat *A2,
                        wg_mat *D, wg_mat *E, int maxit, double *obj, int *iters) {
  int n = F->n, nl = F->nl;
  /* start: each lag state driven by one coordinate and felt by one, in turn */
  memset(D->data, 0, sizeof(double) * (size_t)n * nl);
  memset(E->data, 0, sizeof(double) * (size_t)n * nl);
  for (int q = 0; q < nl; q++) WG_AT(D, q % n, q) = 1.0;
  double prev = HUGE_VAL;
  wg_status st = WG_OK;
  int it;
  for (it = 1; it <= maxit; it++) {
    double o1, o2;
    double relax = it == 1 ? 1.0 : F->relax;
    if ((st = ms_half(F, b, 1, A0, A1, A2, D, E, relax, &o1)) != WG_OK) break;
    if ((st = ms_half(F, b, 0, A0, A1, A2, D, E, relax, &o2)) != WG_OK) break;
    /* keep D's columns of unit size (D E is unchanged) */
    for (int q = 0; q < nl; q++) {
      double s = 0.0;
      for (int i = 0; i < n; i++) s = fmax(s, fabs(WG_AT(D, i, q)));
      if (s > 0.0)
        for (int i = 0; i < n; i++) WG_AT(D, i, q) /= s;
      for (int j = 0; j < n; j++) WG_AT(E, q, j) *= s;
    }
    *obj = o2;
    if (fabs(prev - o2) <= F->tol * fmax(o2, 1e-300) || o2 < 1e-28) break;
    prev = o2;
    if (wg_interrupted()) {
      st = wg_err_set(F->err, WG_EINTR, "interrupted");
      break;
    }
  }
  *iters = it > maxit ? maxit : it;
  return st;
}

typedef struct msopt {
  fitdata *F;
  wg_mat *A0, *A1, *A2, *D, *E;
} msopt;

static double ms_objective(unsigned dim, const double *x, double *grad, void *data) {
  (void)grad;
  msopt *S = data;
  double b[64], obj = HUGE_VAL;
  for (unsigned j = 0; j < dim && j < 64; j++) b[j] = exp(x[j]);
  int it;
  wg_status st = ms_fit(S->F, b, S->A0, S->A1, S->A2, S->D, S->E, 60, &obj, &it);
  if (st != WG_OK) S->F->st = st;
  return st == WG_OK ? obj : HUGE_VAL;
}

/* }====================================================================== */

/* {====================================================================== fit, eval, free */

void wg_rfa_free(wg_rfa *r) {
  if (r == NULL) return;
  wg_mat_free(r->A0);
  wg_mat_free(r->A1);
  wg_mat_free(r->A2);
  if (r->Aj)
    for (int j = 0; j < r->nl; j++) wg_mat_free(r->Aj[j]);
  free(r->Aj);
  free(r->b);
  wg_mat_free(r->D);
  wg_mat_free(r->E);
  free(r->k);
  free(r->err);
  free(r);
}

wg_status wg_rfa_eval(const wg_rfa *r, double k, wg_mat *Q, wg_err *err) {
  int n = r->n;
  if (Q->m != n || Q->n != n || Q->kind != WG_COMPLEX)
    return wg_err_set(err, WG_EDIM, "Q must be %dx%d complex, got %dx%d", n, n, Q->m, Q->n);
  if (!(k >= 0.0) || !isfinite(k))
    return wg_err_set(err, WG_EARG, "reduced frequency must be finite and >= 0, got %g", k);
  double complex ik = CMPLX(0.0, k);
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      double complex z = WG_AT(r->A0, i, j) + ik * WG_AT(r->A1, i, j) + ik * ik * WG_AT(r->A2, i, j);
      for (int l = 0; l < r->nl; l++) {
        if (r->kind == WG_RFA_MINSTATE) {
          z += WG_AT(r->D, i, l) * (ik / (ik + r->b[l])) * WG_AT(r->E, l, j);
        } else {
          double b = r->kind == WG_RFA_PADE ? r->b[l + r->nl * j] : r->b[l];
          z += WG_AT(r->Aj[l], i, j) * (ik / (ik + b));
        }
      }
      WG_CAT(Q, i, j) = z;
    }
  return WG_OK;
}

static void fitdata_free(fitdata *F) {
  free(F->qr);
  free(F->norm);
}

wg_status wg_rfa_fit(wg_rfa_kind kind, int nk, const double *k, const wg_mat *const *Q,
                     const wg_rfa_opts *opts, wg_rfa **out, wg_err *err) {
  *out = NULL;
  wg_rfa_opts o;
  if (opts) o = *opts;
  else wg_rfa_opts_default(&o);
  if (nk < 1) return wg_err_set(err, WG_EARG, "at least one tabulated reduced frequency is needed");
  int n = Q[0]->m;
  for (int l = 0; l < nk; l++) {
    if (Q[l]->m != n || Q[l]->n != n || Q[l]->kind != WG_COMPLEX)
      return wg_err_set(err, WG_EDIM, "Q[%d] is %dx%d%s; every Q must be %dx%d complex", l + 1,
                        Q[l]->m, Q[l]->n, Q[l]->kind == WG_COMPLEX ? "" : " real", n, n);
    if (wg_mat_check_finite(Q[l], "Q", err) != WG_OK) return err->status;
    if (!(k[l] >= 0.0) || !isfinite(k[l]))
      return wg_err_set(err, WG_EARG, "k[%d] = %g; reduced frequencies must be >= 0", l + 1, k[l]);
    if (l > 0 && !(k[l] > k[l - 1]))
      return wg_err_set(err, WG_EARG, "reduced frequencies must increase: k[%d] = %g after k[%d] = %g",
                        l + 1, k[l], l, k[l - 1]);
  }
  int nl = o.nlags;
  if (nl < (kind == WG_RFA_MINSTATE ? 1 : 0) || nl > 64)
    return wg_err_set(err, WG_EARG, "nlags must be in [%d, 64], got %d", kind == WG_RFA_MINSTATE ? 1 : 0, nl);
  if (o.exact_k0 && k[0] != 0.0)
    return wg_err_set(err, WG_EARG, "exact_k0 needs k = 0 in the table (the first k is %g)", k[0]);
  int na = o.exact_k0 ? 2 : 3;
  int unknowns = kind == WG_RFA_MINSTATE ? na * n + nl : na + nl;
  int eqs = kind == WG_RFA_MINSTATE ? 2 * nk * n : 2 * nk;
  if (eqs < unknowns)
    return wg_err_set(err, WG_EARG, "%d tabulated frequencies give %d equations for %d unknowns "
                      "per least-squares problem: tabulate more k or use fewer lags", nk, eqs, unknowns);
  if (o.weights)
    for (int l = 0; l < nk; l++)
      if (!(o.weights[l] >= 0.0) || !isfinite(o.weights[l]))
        return wg_err_set(err, WG_EARG, "weight %d is %g; weights must be >= 0", l + 1, o.weights[l]);
  if (!(o.relax > 0.0 && o.relax <= 1.0))
    return wg_err_set(err, WG_EARG, "relax must be in (0, 1], got %g", o.relax);
  double kmax = k[nk - 1] > 0.0 ? k[nk - 1] : 1.0;
  if (o.lags)
    for (int j = 0; j < nl; j++)
      if (!(o.lags[j] > 0.0) || !isfinite(o.lags[j]))
        return wg_err_set(err, WG_EARG, "lag %d is %g; lags must be > 0", j + 1, o.lags[j]);

  fitdata F;
  memset(&F, 0, sizeof F);
  F.n = n, F.nk = nk, F.nl = nl, F.k = k, F.exact_k0 = o.exact_k0, F.err = err;
  F.relax = o.relax, F.tol = o.tol, F.iter_budget = o.max_iter;
  size_t nn = (size_t)n * n;
  F.qr = malloc(sizeof(double) * (2 * nn * nk + nk) + 64);
  F.norm = malloc(sizeof(double) * nn + 64);
  wg_rfa *R = calloc(1, sizeof *R);
  wg_status st = WG_OK;
  if (F.qr == NULL || F.norm == NULL || R == NULL) {
    st = wg_err_set(err, WG_ENOMEM, "out of memory for the RFA of a %dx%d Q at %d frequencies", n, n, nk);
    goto fail;
  }
  F.qi = F.qr + nn * nk;
  F.w = F.qi + nn * nk;
  double gmax = 0.0;
  for (size_t e = 0; e < nn; e++) F.norm[e] = 0.0;
  for (int l = 0; l < nk; l++) {
    F.w[l] = sqrt(o.weights ? o.weights[l] : 1.0);
    for (int j = 0; j < n; j++)
      for (int i = 0; i < n; i++) {
        double complex z = WG_CAT(Q[l], i, j);
        QR(&F, i, j, l) = creal(z);
        QI(&F, i, j, l) = cimag(z);
        F.norm[(size_t)j * n + i] = fmax(F.norm[(size_t)j * n + i], cabs(z));
        gmax = fmax(gmax, cabs(z));
      }
  }
  for (size_t e = 0; e < nn; e++)
    if (F.norm[e] <= 1e-12 * gmax || F.norm[e] == 0.0) F.norm[e] = gmax > 0.0 ? gmax : 1.0;

  R->kind = kind, R->n = n, R->nl = nl, R->nk = nk;
  R->A0 = wg_mat_new(n, n, WG_REAL, err);
  R->A1 = wg_mat_new(n, n, WG_REAL, err);
  R->A2 = wg_mat_new(n, n, WG_REAL, err);
  R->k = malloc(sizeof(double) * nk + 16);
  R->err = malloc(sizeof(double) * nn * nk + 16);
  size_t nb = kind == WG_RFA_PADE ? (size_t)nl * n : (size_t)nl;
  R->b = malloc(sizeof(double) * (nb + 1));
  if (!R->A0 || !R->A1 || !R->A2 || !R->k || !R->err || !R->b) {
    st = wg_err_set(err, WG_ENOMEM, "out of memory for the RFA coefficients");
    goto fail;
  }
  memcpy(R->k, k, sizeof(double) * nk);
  double b0[64];
  for (int j = 0; j < nl; j++)
    b0[j] = o.lags ? o.lags[j] : 1.7 * kmax * ((j + 1.0) / (nl + 1.0)) * ((j + 1.0) / (nl + 1.0));

  if (kind == WG_RFA_MINSTATE) {
    R->D = wg_mat_new(n, nl, WG_REAL, err);
    R->E = wg_mat_new(nl, n, WG_REAL, err);
    if (!R->D || !R->E) {
      st = wg_err_set(err, WG_ENOMEM, "out of memory for D and E");
      goto fail;
    }
    if (o.optimize) {
      msopt S = {&F, R->A0, R->A1, R->A2, R->D, R->E};
      R->iterations = optimise_lags(&F, b0, NULL, 0, ms_objective, &S);
      if (F.st != WG_OK) { st = F.st; goto fail; }
    }
    double obj;
    int it;
    st = ms_fit(&F, b0, R->A0, R->A1, R->A2, R->D, R->E, o.max_iter > 0 ? o.max_iter : 200, &obj, &it);
    if (st != WG_OK) goto fail;
    R->iterations += it;
    memcpy(R->b, b0, sizeof(double) * nl);
    R->states = nl;
  } else {
    R->Aj = calloc((size_t)(nl > 0 ? nl : 1), sizeof *R->Aj);
    if (R->Aj == NULL) {
      st = wg_err_set(err, WG_ENOMEM, "out of memory");
      goto fail;
    }
    for (int j = 0; j < nl; j++)
      if ((R->Aj[j] = wg_mat_new(n, n, WG_REAL, err)) == NULL) {
        st = WG_ENOMEM;
        goto fail;
      }
    int *cols = malloc(sizeof(int) * n + 16);
    if (cols == NULL) {
      st = wg_err_set(err, WG_ENOMEM, "out of memory");
      goto fail;
    }
    for (int c = 0; c < n; c++) cols[c] = c;
    double obj;
    if (kind == WG_RFA_ROGER) {
      if (o.optimize && nl > 0) {
        lagopt Lo = {&F, cols, n};
        R->iterations = optimise_lags(&F, b0, cols, n, lag_objective, &Lo);
      }
      if (F.st == WG_OK) st = roger_ls(&F, b0, cols, n, R->A0, R->A1, R->A2, R->Aj, &obj);
      else st = F.st;
      memcpy(R->b, b0, sizeof(double) * nl);
    } else { /* matrix Pade: every column its own lags */
      for (int c = 0; c < n && st == WG_OK; c++) {
        double bc[64];
        memcpy(bc, b0, sizeof(double) * nl);
        if (o.optimize && nl > 0) {
          lagopt Lo = {&F, &cols[c], 1};
          R->iterations += optimise_lags(&F, bc, &cols[c], 1, lag_objective, &Lo);
          if (F.st != WG_OK) st = F.st;
        }
        if (st == WG_OK) st = roger_ls(&F, bc, &cols[c], 1, R->A0, R->A1, R->A2, R->Aj, &obj);
        for (int l = 0; l < nl; l++) R->b[l + nl * c] = bc[l];
      }
    }
    free(cols);
    if (st != WG_OK) goto fail;
    R->states = nl * n;
  }
  /* the error report */
  {
    wg_mat *Qf = wg_mat_new(n, n, WG_COMPLEX, err);
    if (Qf == NULL) {
      st = WG_ENOMEM;
      goto fail;
    }
    double ss = 0.0, ws = 0.0;
    R->max_err = 0.0;
    for (int l = 0; l < nk; l++) {
      wg_rfa_eval(R, k[l], Qf, NULL);
      for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
          double e = cabs(WG_CAT(Qf, i, j) - WG_CAT(Q[l], i, j)) / F.norm[(size_t)j * n + i];
          R->err[((size_t)l * n + j) * n + i] = e;
          R->max_err = fmax(R->max_err, e);
          ss += F.w[l] * F.w[l] * e * e;
          ws += F.w[l] * F.w[l];
        }
    }
    R->rms = ws > 0.0 ? sqrt(ss / ws) : 0.0;
    wg_mat_free(Qf);
  }
  fitdata_free(&F);
  *out = R;
  return WG_OK;
fail:
  fitdata_free(&F);
  wg_rfa_free(R);
  return st;
}

/* }====================================================================== */

/* {====================================================================== the state-space model */

typedef struct rfa_impl {
  wg_rfa *r;
  wg_mat *Me, *Rhs, *X; /* scratch: effective mass, [K_e B_e F], solution */
  wg_mat *Id, *Y;       /* scratch for G: the identity, Me^-1 */
} rfa_impl;

static void rfa_impl_free(void *p) {
  rfa_impl *P = p;
  wg_rfa_free(P->r);
  wg_mat_free(P->Me);
  wg_mat_free(P->Rhs);
  wg_mat_free(P->X);
  wg_mat_free(P->Id);
  wg_mat_free(P->Y);
  free(P);
}

static wg_status rfa_q(const wg_model *m, double k, double mach, wg_mat *Q, wg_err *err) {
  (void)mach;
  return wg_rfa_eval(((const rfa_impl *)m->impl)->r, k, Q, err);
}

/* x = (eta, eta', lag states). With q = rho V^2/2 and b = bref, no division by V:
 *   (M - (rho b^2/2) A2) eta'' + (B - (rho V b/2) A1) eta' + (K - q A0) eta = q F x_lag
 * Roger:    x_j' = eta' - (V/b) b_j x_j               (x_j in R^n, F = [A_3 ... A_{2+nl}])
 * Pade:     x_lc' = eta_c' - (V/b) b_lc x_lc           (scalar per lag and column)
 * min state: x' = E eta' - (V/b) diag(b) x              (F = D) */
static wg_status rfa_a(const wg_model *m, double V, double rho, double mach, wg_mat *A, wg_err *err) {
  (void)mach;
  const rfa_impl *P = m->impl;
  const wg_rfa *r = P->r;
  int n = m->n, nl = r->nl, ns = r->states, nx = 2 * n + ns;
  double b = m->bref, q = 0.5 * rho * V * V, qb = 0.5 * rho * V * b, qbb = 0.5 * rho * b * b;
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      WG_AT(P->Me, i, j) = WG_AT(m->M, i, j) - qbb * WG_AT(r->A2, i, j);
      WG_AT(P->Rhs, i, j) = WG_AT(m->K, i, j) - q * WG_AT(r->A0, i, j);
      WG_AT(P->Rhs, i, n + j) = WG_AT(m->B, i, j) - qb * WG_AT(r->A1, i, j);
    }
  for (int s = 0; s < ns; s++) /* -q F: the lag-state forces, with the sign of the stiffness */
    for (int i = 0; i < n; i++) {
      double f;
      if (r->kind == WG_RFA_MINSTATE) f = WG_AT(r->D, i, s);
      else if (r->kind == WG_RFA_ROGER) f = WG_AT(r->Aj[s / n], i, s % n);
      else f = WG_AT(r->Aj[s % nl], i, s / nl); /* Pade: state s = (lag s % nl, column s / nl) */
      WG_AT(P->Rhs, i, 2 * n + s) = -q * f;
    }
  wg_model_clear_ss(A, n, 1);
  wg_status st = wg_model_solve_rows(P->Me, P->Rhs, P->X, A, n, -1.0, err);
  if (st != WG_OK)
    return wg_err_set(err, st, "the effective mass M - (rho bref^2/2) A2 is singular (%s)", err->msg);
  double vb = V / b;
  for (int s = 0; s < ns; s++) {
    int row = 2 * n + s;
    if (r->kind == WG_RFA_MINSTATE) {
      for (int j = 0; j < n; j++) WG_AT(A, row, n + j) = WG_AT(r->E, s, j);
      WG_AT(A, row, row) = -vb * r->b[s];
    } else if (r->kind == WG_RFA_ROGER) {
      WG_AT(A, row, n + s % n) = 1.0;
      WG_AT(A, row, row) = -vb * r->b[s / n];
    } else {
      int lag = s % nl, col = s / nl;
      WG_AT(A, row, n + col) = 1.0;
      WG_AT(A, row, row) = -vb * r->b[lag + nl * col];
    }
  }
  (void)nx;
  return WG_OK;
}

/* The force input matrix: (M - (rho b^2/2) A2) eta'' = ... + f, so G = [0; Me^-1; 0]. */
static wg_status rfa_g(const wg_model *m, double V, double rho, double mach, wg_mat *G, wg_err *err) {
  (void)V, (void)mach;
  const rfa_impl *P = m->impl;
  int n = m->n;
  double qbb = 0.5 * rho * m->bref * m->bref;
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) WG_AT(P->Me, i, j) = WG_AT(m->M, i, j) - qbb * WG_AT(P->r->A2, i, j);
  wg_model_clear_ss(G, n, 0);
  wg_status st = wg_model_solve_rows(P->Me, P->Id, P->Y, G, n, 1.0, err);
  if (st != WG_OK)
    return wg_err_set(err, st, "the effective mass M - (rho bref^2/2) A2 is singular (%s)", err->msg);
  return WG_OK;
}

static wg_rfa *rfa_copy(const wg_rfa *r, wg_err *err) {
  wg_rfa *c = calloc(1, sizeof *c);
  if (c == NULL) return NULL;
  *c = *r;
  c->A0 = c->A1 = c->A2 = c->D = c->E = NULL;
  c->Aj = NULL, c->b = NULL, c->k = NULL, c->err = NULL;
  int n = r->n, nl = r->nl;
  size_t nb = r->kind == WG_RFA_PADE ? (size_t)nl * n : (size_t)nl;
  c->A0 = wg_mat_new(n, n, WG_REAL, err);
  c->A1 = wg_mat_new(n, n, WG_REAL, err);
  c->A2 = wg_mat_new(n, n, WG_REAL, err);
  c->b = malloc(sizeof(double) * (nb + 1));
  c->k = malloc(sizeof(double) * (size_t)r->nk + 16);
  c->err = malloc(sizeof(double) * (size_t)n * n * r->nk + 16);
  if (!c->A0 || !c->A1 || !c->A2 || !c->b || !c->k || !c->err) goto fail;
  wg_mat_copy(c->A0, r->A0, NULL);
  wg_mat_copy(c->A1, r->A1, NULL);
  wg_mat_copy(c->A2, r->A2, NULL);
  memcpy(c->b, r->b, sizeof(double) * nb);
  memcpy(c->k, r->k, sizeof(double) * r->nk);
  memcpy(c->err, r->err, sizeof(double) * (size_t)n * n * r->nk);
  if (r->kind == WG_RFA_MINSTATE) {
    c->D = wg_mat_new(n, nl, WG_REAL, err);
    c->E = wg_mat_new(nl, n, WG_REAL, err);
    if (!c->D || !c->E) goto fail;
    wg_mat_copy(c->D, r->D, NULL);
    wg_mat_copy(c->E, r->E, NULL);
  } else {
    c->Aj = calloc((size_t)(nl > 0 ? nl : 1), sizeof *c->Aj);
    if (c->Aj == NULL) goto fail;
    for (int j = 0; j < nl; j++) {
      if ((c->Aj[j] = wg_mat_new(n, n, WG_REAL, err)) == NULL) goto fail;
      wg_mat_copy(c->Aj[j], r->Aj[j], NULL);
    }
  }
  return c;
fail:
  wg_rfa_free(c);
  return NULL;
}

wg_model *wg_rfa_model(const wg_model *base, const wg_rfa *r, wg_err *err) {
  int n = base->n;
  if (r->n != n) {
    wg_err_set(err, WG_EDIM, "the RFA is of a %dx%d Q but the model has %d coordinates", r->n, r->n, n);
    return NULL;
  }
  wg_model *m = wg_model_new(n, "rfa", err);
  if (m == NULL) return NULL;
  rfa_impl *P = calloc(1, sizeof *P);
  if (P == NULL) goto nomem;
  m->impl = P;
  m->free_impl = rfa_impl_free;
  if ((P->r = rfa_copy(r, err)) == NULL) goto nomem;
  int ns = r->states;
  if ((P->Me = wg_mat_new(n, n, WG_REAL, err)) == NULL ||
      (P->Rhs = wg_mat_new(n, 2 * n + ns, WG_REAL, err)) == NULL ||
      (P->X = wg_mat_new(n, 2 * n + ns, WG_REAL, err)) == NULL ||
      (P->Id = wg_mat_new(n, n, WG_REAL, err)) == NULL ||
      (P->Y = wg_mat_new(n, n, WG_REAL, err)) == NULL)
    goto nomem;
  wg_mat_eye(P->Id);
  wg_mat_copy(m->M, base->M, NULL);
  wg_mat_copy(m->B, base->B, NULL);
  wg_mat_copy(m->K, base->K, NULL);
  m->g = base->g;
  m->bref = base->bref;
  m->rho = base->rho;
  m->Q = rfa_q;
  m->A = rfa_a;
  m->G = rfa_g;
  if (wg_model_copy_coord_names(m, base, err) != WG_OK || wg_model_set_nx(m, 2 * n + ns, err) != WG_OK) {
    wg_model_free(m);
    return NULL;
  }
  snprintf(m->name, sizeof m->name, "rfa-%s",
           r->kind == WG_RFA_ROGER ? "roger" : r->kind == WG_RFA_PADE ? "pade" : "minstate");
  return m;
nomem:
  wg_err_set(err, WG_ENOMEM, "out of memory building the RFA state-space model");
  wg_model_free(m);
  return NULL;
}

/* }====================================================================== */
