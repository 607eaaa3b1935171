/* The recursive (NARX) RBF network of Zhang et al. 2012 Eq. (4) and its use as a load solver.
 * See wagner/rom.h. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wagner/rom.h"

struct wg_narx {
  wg_rbf *net;
  int nu, ny, m, n, dim;
  double ds;
  long nsamples;
  double *lin; /* (dim + 1) x ny or NULL; allocated with the struct */
  int rates;   /* inputs are (q, q') */
};

static int dmax_of(int m, int n) { return m > n ? m : n; }

static wg_status check_orders(int m, int n, wg_err *err) {
  if (m < 0 || m > 64) return wg_err_set(err, WG_EARG, "input delay order m must be in 0..64, got %d", m);
  if (n < 0 || n > 64) return wg_err_set(err, WG_EARG, "output delay order n must be in 0..64, got %d", n);
  return WG_OK;
}

/* row k of the regressor from U, Y (any row-indexable column-major matrices) */
static void regressor_row(const wg_mat *U, const wg_mat *Y, long k, int m, int n, double *x) {
  int nu = U->n, ny = Y->n, p = 0;
  for (int d = 0; d <= m; d++)
    for (int i = 0; i < nu; i++) x[p++] = WG_AT(U, k - d, i);
  for (int d = 1; d <= n; d++)
    for (int j = 0; j < ny; j++) x[p++] = WG_AT(Y, k - d, j);
}

wg_status wg_narx_regressors(const wg_mat *U, const wg_mat *Y, int m, int n, wg_mat *X, wg_mat *T,
                             wg_err *err) {
  if (check_orders(m, n, err) != WG_OK) return WG_EARG;
  if (U->kind != WG_REAL || Y->kind != WG_REAL)
    return wg_err_set(err, WG_EARG, "inputs and outputs must be real matrices");
  if (U->m != Y->m)
    return wg_err_set(err, WG_EDIM, "inputs have %d rows, outputs %d", U->m, Y->m);
  int d = dmax_of(m, n), dim = U->n * (m + 1) + Y->n * n;
  long rows = (long)U->m - d;
  if (rows < 1)
    return wg_err_set(err, WG_EARG, "a record of %d samples is too short for delays m = %d, n = %d",
                      U->m, m, n);
  if (X->m != rows || X->n != dim || T->m != rows || T->n != Y->n)
    return wg_err_set(err, WG_EDIM, "regressor matrices must be %ldx%d and %ldx%d", rows, dim, rows,
                      Y->n);
  double *x = malloc(sizeof(double) * (size_t)dim);
  if (x == NULL) return wg_err_set(err, WG_ENOMEM, "out of memory");
  for (long r = 0; r < rows; r++) {
    regressor_row(U, Y, r + d, m, n, x);
    for (int c = 0; c < dim; c++) WG_AT(X, r, c) = x[c];
    for (int j = 0; j < Y->n; j++) WG_AT(T, r, j) = WG_AT(Y, r + d, j);
  }
  free(x);
  return WG_OK;
}

wg_status wg_narx_wrap(wg_narx **out, wg_rbf *net, const double *lin, int rates, int nu, int ny,
                       int m, int n, double ds, long nsamples, wg_err *err) {
  *out = NULL;
  if (net == NULL) return wg_err_set(err, WG_EARG, "no network");
  wg_status st = check_orders(m, n, err);
  wg_rbf_info in;
  wg_rbf_get_info(net, &in);
  if (st == WG_OK && (nu < 1 || ny < 1))
    st = wg_err_set(err, WG_EARG, "need at least one input and one output, got nu = %d, ny = %d", nu, ny);
  if (st == WG_OK && in.s != nu * (m + 1) + ny * n)
    st = wg_err_set(err, WG_EDIM,
                    "the network takes %d inputs but nu (m + 1) + ny n = %d (m + 1) + %d n = %d", in.s,
                    nu, ny, nu * (m + 1) + ny * n);
  if (st == WG_OK && in.l != ny)
    st = wg_err_set(err, WG_EDIM, "the network has %d outputs, ny = %d", in.l, ny);
  if (st == WG_OK && !(ds > 0.0 && isfinite(ds)))
    st = wg_err_set(err, WG_EARG, "time step ds must be finite and > 0, got %g", ds);
  if (st == WG_OK && rates && nu % 2 != 0)
    st = wg_err_set(err, WG_EARG, "with rates the inputs are (q, q'): their count must be even, got %d", nu);
  size_t nl = lin ? (size_t)(in.s + 1) * (size_t)ny : 0;
  if (st == WG_OK && lin && !wg_all_finite(lin, nl))
    st = wg_err_set(err, WG_ENONFINITE, "the linear part is not finite");
  if (st != WG_OK) {
    wg_rbf_free(net);
    return st;
  }
  wg_narx *r = malloc(sizeof *r + sizeof(double) * nl);
  if (r == NULL) {
    wg_rbf_free(net);
    return wg_err_set(err, WG_ENOMEM, "out of memory");
  }
  *r = (wg_narx){net, nu, ny, m, n, in.s, ds, nsamples, NULL, rates != 0};
  if (lin) {
    r->lin = (double *)(r + 1);
    memcpy(r->lin, lin, sizeof(double) * nl);
  }
  *out = r;
  return WG_OK;
}

const double *wg_narx_linear(const wg_narx *r) { return r->lin; }

wg_status wg_narx_eval(const wg_narx *r, const double *x, double *y, double *work, wg_err *err) {
  wg_status st = wg_rbf_eval(r->net, x, y, work, err);
  if (st != WG_OK || r->lin == NULL) return st;
  for (int j = 0; j < r->ny; j++) {
    const double *c = r->lin + (size_t)j * (r->dim + 1);
    double v = c[r->dim];
    for (int i = 0; i < r->dim; i++) v += c[i] * x[i];
    y[j] += v;
  }
  return WG_OK;
}

wg_status wg_narx_train(wg_narx **out, int nrec, const wg_mat *const *U, const wg_mat *const *Y,
                        int m, int n, double ds, int linear, int rates, const wg_rbf_opts *opts,
                        wg_err *err) {
  *out = NULL;
  if (check_orders(m, n, err) != WG_OK) return WG_EARG;
  if (nrec < 1) return wg_err_set(err, WG_EARG, "no training records");
  if (!(ds > 0.0 && isfinite(ds)))
    return wg_err_set(err, WG_EARG, "time step ds must be finite and > 0, got %g", ds);
  int nu = U[0]->n, ny = Y[0]->n, d = dmax_of(m, n);
  long rows = 0;
  for (int r = 0; r < nrec; r++) {
    if (U[r]->kind != WG_REAL || Y[r]->kind != WG_REAL)
      return wg_err_set(err, WG_EARG, "record %d: inputs and outputs must be real", r + 1);
    if (U[r]->n != nu || Y[r]->n != ny)
      return wg_err_set(err, WG_EDIM, "record %d has %d inputs and %d outputs, record 1 %d and %d",
                        r + 1, U[r]->n, Y[r]->n, nu, ny);
    if (U[r]->m != Y[r]->m)
      return wg_err_set(err, WG_EDIM, "record %d: inputs have %d rows, outputs %d", r + 1, U[r]->m,
                        Y[r]->m);
    if (U[r]->m <= d)
      return wg_err_set(err, WG_EARG,
                        "record %d has %d samples, too few for delays m = %d, n = %d", r + 1,
                        U[r]->m, m, n);
    if (wg_mat_check_finite(U[r], "inputs", err) != WG_OK) return err ? err->status : WG_ENONFINITE;
    if (wg_mat_check_finite(Y[r], "outputs", err) != WG_OK) return err ? err->status : WG_ENONFINITE;
    rows += U[r]->m - d;
  }
  if (nu < 1 || ny < 1) return wg_err_set(err, WG_EARG, "records need inputs and outputs");
  int dim = nu * (m + 1) + ny * n;
  if (rows > WG_MAT_MAXDIM) return wg_err_set(err, WG_EARG, "too many samples (%ld)", rows);
  wg_mat X = {0}, T = {0};
  size_t bx = sizeof(double) * (size_t)rows * (size_t)dim, bt = sizeof(double) * (size_t)rows * ny;
  double *px = malloc(bx), *pt = malloc(bt), *x = malloc(sizeof(double) * (size_t)dim);
  if (px == NULL || pt == NULL || x == NULL) {
    free(px), free(pt), free(x);
    return wg_err_set(err, WG_ENOMEM, "out of memory for %ld x %d regressors", rows, dim);
  }
  wg_mat_init(&X, (int)rows, dim, WG_REAL, px);
  wg_mat_init(&T, (int)rows, ny, WG_REAL, pt);
  long row = 0;
  for (int r = 0; r < nrec; r++)
    for (long k = d; k < U[r]->m; k++, row++) {
      regressor_row(U[r], Y[r], k, m, n, x);
      for (int c = 0; c < dim; c++) WG_AT(&X, row, c) = x[c];
      for (int j = 0; j < ny; j++) WG_AT(&T, row, j) = WG_AT(Y[r], k, j);
    }
  free(x);
  double *lin = NULL;
  wg_status st = WG_OK;
  if (linear) {
    /* stage 1: least-squares ARX fit [X 1] L = T, columns scaled to unit RMS for conditioning */
    size_t nl = (size_t)(dim + 1) * ny;
    double *pa = malloc(sizeof(double) * (size_t)rows * (dim + 1)), *sc = malloc(sizeof(double) * (dim + 1));
    lin = malloc(sizeof(double) * nl);
    if (pa == NULL || sc == NULL || lin == NULL) {
      free(pa), free(sc), free(lin), free(px), free(pt);
      return wg_err_set(err, WG_ENOMEM, "out of memory for the linear part");
    }
    wg_mat Aa, Lm;
    wg_mat_init(&Aa, (int)rows, dim + 1, WG_REAL, pa);
    wg_mat_init(&Lm, dim + 1, ny, WG_REAL, lin);
    for (int c = 0; c <= dim; c++) {
      double ss = 0.0;
      for (long i = 0; i < rows; i++) {
        double v = c < dim ? WG_AT(&X, i, c) : 1.0;
        WG_AT(&Aa, i, c) = v;
        ss += v * v;
      }
      sc[c] = ss > 0.0 ? sqrt(ss / (double)rows) : 1.0;
      for (long i = 0; i < rows; i++) WG_AT(&Aa, i, c) /= sc[c];
    }
    st = wg_la_lstsq(&Lm, &Aa, &T, 1e-12, NULL, err);
    if (st == WG_OK) {
      for (int j = 0; j < ny; j++)
        for (int c = 0; c <= dim; c++) WG_AT(&Lm, c, j) /= sc[c];
      /* stage 2 targets: what the linear model leaves */
      for (long i = 0; i < rows; i++)
        for (int j = 0; j < ny; j++) {
          double v = WG_AT(&Lm, dim, j);
          for (int c = 0; c < dim; c++) v += WG_AT(&Lm, c, j) * WG_AT(&X, i, c);
          WG_AT(&T, i, j) -= v;
        }
    }
    free(pa), free(sc);
  }
  wg_rbf *net = NULL;
  if (st == WG_OK) st = wg_rbf_train(&net, &X, &T, opts, err);
  free(px), free(pt);
  if (st != WG_OK) {
    free(lin);
    return st;
  }
  st = wg_narx_wrap(out, net, lin, rates, nu, ny, m, n, ds, rows, err);
  free(lin);
  return st;
}

void wg_narx_free(wg_narx *r) {
  if (r == NULL) return;
  wg_rbf_free(r->net);
  free(r);
}

void wg_narx_get_info(const wg_narx *r, wg_narx_info *info) {
  *info = (wg_narx_info){r->nu, r->ny, r->m, r->n, r->dim, r->ds, r->nsamples, r->lin != NULL, r->rates};
}

const wg_rbf *wg_narx_net(const wg_narx *r) { return r->net; }

wg_status wg_narx_predict(const wg_narx *r, const wg_mat *U, const wg_mat *Y0, int onestep,
                          wg_mat *Yp, wg_err *err) {
  int d = dmax_of(r->m, r->n);
  if (U->kind != WG_REAL || Y0->kind != WG_REAL || Yp->kind != WG_REAL)
    return wg_err_set(err, WG_EARG, "matrices must be real");
  if (U->n != r->nu) return wg_err_set(err, WG_EDIM, "inputs have %d columns, the network %d", U->n, r->nu);
  if (Y0->n != r->ny) return wg_err_set(err, WG_EDIM, "outputs have %d columns, the network %d", Y0->n, r->ny);
  if (Yp->m != U->m || Yp->n != r->ny)
    return wg_err_set(err, WG_EDIM, "the prediction must be %dx%d", U->m, r->ny);
  long need = onestep ? U->m : d;
  if (Y0->m < need)
    return wg_err_set(err, WG_EDIM, "the outputs have %d rows, %s needs %ld", Y0->m,
                      onestep ? "one-step prediction" : "the initial history", need);
  if (U->m <= d)
    return wg_err_set(err, WG_EARG, "a record of %d samples is too short for delays m = %d, n = %d",
                      U->m, r->m, r->n);
  if (wg_mat_check_finite(U, "inputs", err) != WG_OK) return err ? err->status : WG_ENONFINITE;
  size_t nw = wg_rbf_work_size(r->net);
  double *x = malloc(sizeof(double) * ((size_t)r->dim + nw + (size_t)r->ny));
  if (x == NULL) return wg_err_set(err, WG_ENOMEM, "out of memory");
  double *work = x + r->dim, *yv = work + nw;
  for (long k = 0; k < d; k++)
    for (int j = 0; j < r->ny; j++) WG_AT(Yp, k, j) = WG_AT(Y0, k, j);
  wg_status st = WG_OK;
  for (long k = d; k < U->m && st == WG_OK; k++) {
    regressor_row(U, onestep ? Y0 : Yp, k, r->m, r->n, x);
    st = wg_narx_eval(r, x, yv, work, err);
    for (int j = 0; j < r->ny && st == WG_OK; j++) {
      if (!isfinite(yv[j]))
        st = wg_err_set(err, WG_ENONFINITE, "the prediction is not finite at sample %ld", k + 1);
      WG_AT(Yp, k, j) = yv[j];
    }
  }
  free(x);
  return st;
}

/* ---- the network as a load solver --------------------------------------------------------- */

struct wg_narx_run {
  const wg_narx *r;
  double *uh; /* (m + 1) x nu ring: row 0 = newest */
  double *yh; /* n x ny ring: row 0 = y_{k-1} */
  double *x, *work, *y;
  int converged;
};

static wg_status run_reset(void *ctx, const double *q0, wg_err *err) {
  wg_narx_run *u = ctx;
  const wg_narx *r = u->r;
  int nq = r->rates ? r->nu / 2 : r->nu;
  /* at rest: the coordinates at q0, the rates (if inputs) zero */
  for (int d = 0; d <= r->m; d++) {
    double *row = u->uh + (size_t)d * r->nu;
    for (int i = 0; i < r->nu; i++) row[i] = i < nq ? q0[i] : 0.0;
  }
  for (int j = 0; j < r->n * r->ny; j++) u->yh[j] = 0.0;
  u->converged = 1;
  if (r->n == 0) return WG_OK;
  /* fixed point y = net(q0, ..., q0, y, ..., y) by damped iteration (relaxation 1/2) */
  double scale = 0.0, res = INFINITY;
  u->converged = 0;
  for (int it = 0; it < 500; it++) {
    int p = 0;
    for (int d = 0; d <= r->m; d++)
      for (int i = 0; i < r->nu; i++) u->x[p++] = u->uh[i];
    for (int d = 1; d <= r->n; d++)
      for (int j = 0; j < r->ny; j++) u->x[p++] = u->yh[j];
    wg_status st = wg_narx_eval(r, u->x, u->y, u->work, err);
    if (st != WG_OK) return st;
    res = 0.0;
    for (int j = 0; j < r->ny; j++) {
      res = fmax(res, fabs(u->y[j] - u->yh[j]));
      scale = fmax(scale, fabs(u->y[j]));
      u->yh[j] = u->yh[j] + 0.5 * (u->y[j] - u->yh[j]);
    }
    if (res <= 1e-10 * fmax(scale, 1e-3)) {
      u->converged = 1;
      break;
    }
  }
  for (int d = 1; d < r->n; d++) memcpy(u->yh + (size_t)d * r->ny, u->yh, sizeof(double) * r->ny);
  return WG_OK;
}

static wg_status run_step(void *ctx, const double *q, const double *qd, double *f, wg_err *err) {
  wg_narx_run *u = ctx;
  const wg_narx *r = u->r;
  /* shift the input history and put (q [, q']) in front */
  memmove(u->uh + r->nu, u->uh, sizeof(double) * (size_t)r->m * r->nu);
  if (r->rates) {
    int nq = r->nu / 2;
    memcpy(u->uh, q, sizeof(double) * nq);
    memcpy(u->uh + nq, qd, sizeof(double) * nq);
  } else {
    memcpy(u->uh, q, sizeof(double) * r->nu);
  }
  memcpy(u->x, u->uh, sizeof(double) * (size_t)(r->m + 1) * r->nu);
  memcpy(u->x + (size_t)(r->m + 1) * r->nu, u->yh, sizeof(double) * (size_t)r->n * r->ny);
  wg_status st = wg_narx_eval(r, u->x, f, u->work, err);
  if (st != WG_OK) return st;
  if (r->n > 0) {
    memmove(u->yh + r->ny, u->yh, sizeof(double) * (size_t)(r->n - 1) * r->ny);
    memcpy(u->yh, f, sizeof(double) * r->ny);
  }
  return WG_OK;
}

wg_status wg_narx_run_new(const wg_narx *r, wg_narx_run **out, wg_loads *ld, wg_err *err) {
  *out = NULL;
  size_t nw = wg_rbf_work_size(r->net);
  size_t nd = (size_t)(r->m + 1) * r->nu + (size_t)r->n * r->ny + (size_t)r->dim + nw + r->ny;
  wg_narx_run *u = malloc(sizeof *u + sizeof(double) * nd);
  if (u == NULL) return wg_err_set(err, WG_ENOMEM, "out of memory");
  double *p = (double *)(u + 1);
  u->r = r;
  u->uh = p, p += (size_t)(r->m + 1) * r->nu;
  u->yh = p, p += (size_t)r->n * r->ny;
  u->x = p, p += r->dim;
  u->work = p, p += nw;
  u->y = p;
  u->converged = 0;
  memset(u->uh, 0, sizeof(double) * nd);
  *ld = (wg_loads){r->rates ? r->nu / 2 : r->nu, r->ny, r->ds, u, run_reset, run_step};
  *out = u;
  return WG_OK;
}

void wg_narx_run_free(wg_narx_run *run) { free(run); }

int wg_narx_run_converged(const wg_narx_run *run) { return run->converged; }
