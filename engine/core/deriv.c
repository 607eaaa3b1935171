/* The core's derivative family and the eigenvectors its users share (see wagner/deriv.h for
 * the formulas and the step choices). */
#include "wagner/deriv.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define COL LAPACK_COL_MAJOR

static double ninf(int n, const double *v) {
  double m = 0.0;
  for (int i = 0; i < n; i++) m = fmax(m, fabs(v[i]));
  return m;
}

wg_status wg_deriv_reserve(wg_system *s, wg_err *err) {
  if (s->dwork != NULL) return WG_OK;
  size_t n = (size_t)s->nx;
  s->dwork = malloc((n * n + n) * sizeof *s->dwork);
  if (s->dwork == NULL)
    return wg_err_set(err, WG_ENOMEM, "jacobian: out of memory (%d states)", s->nx);
  return WG_OK;
}

wg_status wg_deriv_jac_fd(wg_system *s, double t, const double *x, const double *f0, double *J,
                          wg_err *err) {
  int nx = s->nx;
  double *fx = s->work, *xp = s->work + nx, *f1 = s->work + 2 * nx;
  wg_status st = WG_OK;
  if (f0 == NULL) {
    if ((st = wg_system_f(s, t, x, fx, err)) != WG_OK) return st;
    f0 = fx;
  }
  memcpy(xp, x, (size_t)nx * sizeof *xp);
  const double sq = sqrt(DBL_EPSILON);
  for (int j = 0; j < nx; j++) {
    double h = sq * fmax(fabs(x[j]), 1.0);
    xp[j] = x[j] + h;
    h = xp[j] - x[j]; /* the step actually taken */
    st = wg_system_f(s, t, xp, f1, err);
    xp[j] = x[j];
    if (st != WG_OK) return st;
    for (int i = 0; i < nx; i++) J[i + (size_t)nx * j] = (f1[i] - f0[i]) / h;
  }
  return WG_OK;
}

wg_status wg_deriv_jac_fd4(wg_system *s, double t, const double *x, double *J, wg_err *err) {
  int n = s->nx;
  /* s->work holds 8 nx doubles: the forward differences use the first three, this the rest */
  double *xt = s->work + 3 * n, *f1 = xt + n, *f2 = f1 + n, *f3 = f2 + n, *f4 = f3 + n;
  wg_status st = WG_OK;
  memcpy(xt, x, (size_t)n * sizeof *xt);
  double h0 = pow(DBL_EPSILON, 0.2);
  for (int j = 0; j < n && st == WG_OK; j++) {
    double h = h0 * fmax(1.0, fabs(x[j]));
    const double d[4] = {h, -h, 2 * h, -2 * h};
    double *fo[4] = {f1, f2, f3, f4};
    for (int k = 0; k < 4 && st == WG_OK; k++) {
      xt[j] = x[j] + d[k];
      st = wg_system_f(s, t, xt, fo[k], err);
    }
    xt[j] = x[j];
    for (int i = 0; i < n; i++)
      J[i + (size_t)n * j] = (8.0 * (f1[i] - f2[i]) - (f3[i] - f4[i])) / (12.0 * h);
  }
  s->njev++;
  return st;
}

wg_status wg_deriv_jac(wg_system *s, const double *x, double *J, wg_err *err) {
  if (s->jac) return wg_system_jac(s, 0.0, x, J, err);
  return wg_deriv_jac_fd4(s, 0.0, x, J, err);
}

wg_status wg_deriv_dirjac(wg_system *s, const double *x, const double *v, double sc, double *D,
                          wg_err *err) {
  int n = s->nx;
  size_t nn = (size_t)n * (size_t)n;
  double vn = ninf(n, v);
  if (vn == 0.0) {
    memset(D, 0, nn * sizeof *D);
    return WG_OK;
  }
  double h = sc * pow(DBL_EPSILON, 0.2) * (1.0 + ninf(n, x)) / vn;
  wg_status st = wg_deriv_reserve(s, err);
  if (st != WG_OK) return st;
  double *Jt = s->dwork, *xt = s->dwork + nn;
  const double d[4] = {1, -1, 2, -2}, w[4] = {8, -8, -1, 1};
  memset(D, 0, nn * sizeof *D);
  for (int k = 0; k < 4 && st == WG_OK; k++) {
    for (int i = 0; i < n; i++) xt[i] = x[i] + d[k] * h * v[i];
    if ((st = wg_deriv_jac(s, xt, Jt, err)) != WG_OK) break;
    for (size_t q = 0; q < nn; q++) D[q] += w[k] * Jt[q];
  }
  for (size_t q = 0; q < nn; q++) D[q] /= 12.0 * h;
  return st;
}

wg_status wg_deriv_dir2jac(wg_system *s, const double *x, const double *v, const double *J0,
                           double sc, double *D, wg_err *err) {
  int n = s->nx;
  size_t nn = (size_t)n * (size_t)n;
  double vn = ninf(n, v);
  if (vn == 0.0) {
    memset(D, 0, nn * sizeof *D);
    return WG_OK;
  }
  double k = sc * pow(DBL_EPSILON, 1.0 / 6.0) * (1.0 + ninf(n, x)) / vn;
  wg_status st = wg_deriv_reserve(s, err);
  if (st != WG_OK) return st;
  double *Jt = s->dwork, *xt = s->dwork + nn;
  const double d[4] = {1, -1, 2, -2}, w[4] = {16, 16, -1, -1};
  for (size_t q = 0; q < nn; q++) D[q] = -30.0 * J0[q];
  for (int c = 0; c < 4 && st == WG_OK; c++) {
    for (int i = 0; i < n; i++) xt[i] = x[i] + d[c] * k * v[i];
    if ((st = wg_deriv_jac(s, xt, Jt, err)) != WG_OK) break;
    for (size_t q = 0; q < nn; q++) D[q] += w[c] * Jt[q];
  }
  for (size_t q = 0; q < nn; q++) D[q] /= 12.0 * k * k;
  return st;
}

wg_status wg_deriv_jac_p(wg_system *s, int ip, const double *x, double *Jp, wg_err *err) {
  int n = s->nx;
  size_t nn = (size_t)n * (size_t)n;
  double p0 = s->p[ip], h = pow(DBL_EPSILON, 0.2) * fmax(1.0, fabs(p0));
  wg_status st = wg_deriv_reserve(s, err);
  if (st != WG_OK) return st;
  double *Jt = s->dwork;
  const double d[4] = {1, -1, 2, -2}, w[4] = {8, -8, -1, 1};
  memset(Jp, 0, nn * sizeof *Jp);
  for (int k = 0; k < 4 && st == WG_OK; k++) {
    if ((st = wg_system_set_param(s, ip, p0 + d[k] * h, err)) != WG_OK) break;
    if ((st = wg_deriv_jac(s, x, Jt, err)) != WG_OK) break;
    for (size_t q = 0; q < nn; q++) Jp[q] += w[k] * Jt[q];
  }
  for (size_t q = 0; q < nn; q++) Jp[q] /= 12.0 * h;
  return wg_system_restore_param(s, ip, p0, st, err);
}

wg_status wg_deriv_eig(int n, const double *J, double *wr, double *wi, double *VR, double *VL,
                       wg_err *err) {
  double *A = malloc((size_t)n * (size_t)n * sizeof *A), q = 0.0, dummy = 0.0;
  if (!A) return wg_err_set(err, WG_ENOMEM, "hopf: out of memory for the eigenvectors");
  memcpy(A, J, (size_t)n * (size_t)n * sizeof *A);
  char jl = VL ? 'V' : 'N';
  lapack_int info = LAPACKE_dgeev_work(COL, jl, 'V', n, A, n, wr, wi, VL ? VL : &dummy,
                                       VL ? n : 1, VR, n, &q, -1);
  double *work = NULL;
  if (info == 0) {
    lapack_int lw = (lapack_int)q > 4 * n ? (lapack_int)q : 4 * n + 1;
    work = malloc((size_t)lw * sizeof *work);
    if (!work) {
      free(A);
      return wg_err_set(err, WG_ENOMEM, "hopf: out of memory for the eigenvectors");
    }
    info = LAPACKE_dgeev_work(COL, jl, 'V', n, A, n, wr, wi, VL ? VL : &dummy, VL ? n : 1, VR,
                              n, work, lw);
  }
  free(A);
  free(work);
  if (info != 0)
    return wg_err_set(err, info > 0 ? WG_ENOCONV : WG_ELAPACK,
                      "hopf: the eigenvectors (dgeev) failed (info %d)", (int)info);
  return WG_OK;
}

int wg_deriv_pick_pair(int n, const double *wr, const double *wi, double omega) {
  int best = -1;
  double bv = 0.0;
  for (int j = 0; j < n; j++) {
    if (!(wi[j] > 0)) continue;
    double v = omega > 0 ? -hypot(wr[j], wi[j] - omega) : wr[j];
    if (best < 0 || v > bv) best = j, bv = v;
  }
  return best;
}

void wg_deriv_normalise_pair(int n, double *vr, double *vi) {
  double rr = 0.0, ii = 0.0, ri = 0.0;
  for (int i = 0; i < n; i++) rr += vr[i] * vr[i], ii += vi[i] * vi[i], ri += vr[i] * vi[i];
  double th = 0.5 * atan2(-2.0 * ri, rr - ii), c = cos(th), sn = sin(th);
  double nv = sqrt(rr + ii);
  if (nv == 0.0) return;
  for (int i = 0; i < n; i++) {
    double a = vr[i], b = vi[i];
    vr[i] = (c * a - sn * b) / nv;
    vi[i] = (sn * a + c * b) / nv;
  }
}

wg_status wg_deriv_critical_vectors(int n, const double *VR, const double *VL, int j,
                                    const double complex *qref, double *a, double *b,
                                    double complex *q, double complex *p, const char *who,
                                    wg_err *err) {
  for (int i = 0; i < n; i++) a[i] = VR[i + (size_t)n * j], b[i] = VR[i + (size_t)n * (j + 1)];
  wg_deriv_normalise_pair(n, a, b);
  for (int i = 0; i < n; i++) q[i] = CMPLX(a[i], b[i]);
  if (qref) {
    double complex sg = 0.0;
    for (int i = 0; i < n; i++) sg += conj(qref[i]) * q[i];
    if (creal(sg) < 0)
      for (int i = 0; i < n; i++) q[i] = -q[i];
  }
  double complex pq = 0.0;
  for (int i = 0; i < n; i++) {
    p[i] = CMPLX(VL[i + (size_t)n * j], VL[i + (size_t)n * (j + 1)]);
    pq += conj(p[i]) * q[i];
  }
  if (!(cabs(pq) > 0.0))
    return wg_err_set(err, WG_ESINGULAR, "%s: <p, q> = 0 (a defective critical eigenvalue)", who);
  for (int i = 0; i < n; i++) p[i] /= conj(pq); /* <p, q> = 1 */
  return WG_OK;
}

/* {====================================================================== the Hopf coefficient */

wg_status wg_deriv_hopf_init(wg_deriv_hopf *c, int n, wg_err *err) {
  memset(c, 0, sizeof *c);
  size_t nn = (size_t)n * (size_t)n;
  c->n = n;
  c->A = malloc((3 * nn + (size_t)n) * sizeof(double));
  c->q = malloc((size_t)3 * (size_t)n * sizeof(double complex));
  if (!c->A || !c->q) {
    wg_deriv_hopf_free(c);
    return wg_err_set(err, WG_ENOMEM, "hopf: out of memory (%d states)", n);
  }
  c->Da = c->A + nn, c->Db = c->Da + nn, c->h11 = c->Db + nn;
  c->p = c->q + n, c->h20 = c->p + n;
  c->c1 = NAN, c->c1_err = NAN, c->omega = NAN;
  return WG_OK;
}

void wg_deriv_hopf_free(wg_deriv_hopf *c) {
  if (!c) return;
  free(c->A);
  free(c->q);
  c->A = c->Da = c->Db = c->h11 = NULL;
  c->q = c->p = c->h20 = NULL;
}

/* c1 and its terms with derivative steps of scale sc; Da, Db (n x n) and h11, h20 are written;
 * W is 2 n*n + n doubles of scratch, M2 n*n complex, ipiv n. */
static wg_status c1_at(wg_system *s, const double *x, const double *A, const double *a,
                       const double *b, const double complex *q, const double complex *p,
                       double om, double sc, double *Da, double *Db, double *h11,
                       double complex *h20, double complex term[3], double *W,
                       double complex *M2, lapack_int *ipiv, wg_err *err) {
  int n = s->nx;
  size_t nn = (size_t)n * (size_t)n;
  double *D2 = W, *LU = W + nn;
  wg_status st;
  if ((st = wg_deriv_dirjac(s, x, a, sc, Da, err)) != WG_OK) return st;
  if ((st = wg_deriv_dirjac(s, x, b, sc, Db, err)) != WG_OK) return st;
  /* C(q, q, qb) = (D_a^2 J + D_b^2 J) q: accumulate the two second derivatives in LU */
  if ((st = wg_deriv_dir2jac(s, x, a, A, sc, LU, err)) != WG_OK) return st;
  if ((st = wg_deriv_dir2jac(s, x, b, A, sc, D2, err)) != WG_OK) return st;
  double complex t0 = 0.0;
  for (int i = 0; i < n; i++) {
    double complex r = 0.0;
    for (int k = 0; k < n; k++) r += (LU[i + (size_t)n * k] + D2[i + (size_t)n * k]) * q[k];
    t0 += conj(p[i]) * r;
  }
  /* h11 = -A^-1 B(q, qb), B(q, qb) = Da a + Db b */
  for (int i = 0; i < n; i++) {
    double r = 0.0;
    for (int k = 0; k < n; k++) r += Da[i + (size_t)n * k] * a[k] + Db[i + (size_t)n * k] * b[k];
    h11[i] = -r;
  }
  memcpy(LU, A, nn * sizeof *LU);
  if (LAPACKE_dgesv_work(COL, n, 1, LU, n, ipiv, h11, n) != 0)
    return wg_err_set(err, WG_ESINGULAR, "hopf: the Jacobian is singular at the Hopf point "
                      "(a zero eigenvalue besides the critical pair: not a simple Hopf point)");
  /* <p, B(q, h11)>, B(q, y) = (Da + i Db) y */
  double complex t2 = 0.0;
  for (int i = 0; i < n; i++) {
    double re = 0.0, im = 0.0;
    for (int k = 0; k < n; k++) {
      re += Da[i + (size_t)n * k] * h11[k];
      im += Db[i + (size_t)n * k] * h11[k];
    }
    t2 += conj(p[i]) * CMPLX(re, im);
  }
  /* h20 = (2 i omega - A)^-1 B(q, q), B(q, q) = Da a - Db b + i (Da b + Db a) */
  for (int i = 0; i < n; i++) {
    double re = 0.0, im = 0.0;
    for (int k = 0; k < n; k++) {
      size_t ik = i + (size_t)n * k;
      re += Da[ik] * a[k] - Db[ik] * b[k];
      im += Da[ik] * b[k] + Db[ik] * a[k];
    }
    h20[i] = CMPLX(re, im);
  }
  for (size_t k = 0; k < nn; k++) M2[k] = -A[k];
  for (int i = 0; i < n; i++) M2[i + (size_t)n * i] += CMPLX(0.0, 2.0 * om);
  if (LAPACKE_zgesv_work(COL, n, 1, M2, n, ipiv, h20, n) != 0)
    return wg_err_set(err, WG_ESINGULAR, "hopf: 2 i omega - A is singular (an eigenvalue at "
                      "2 i omega = %.6g i: a 1:2 resonance, not a simple Hopf point)", 2 * om);
  /* <p, B(qb, h20)>, B(qb, y) = (Da - i Db) y */
  double complex t1 = 0.0;
  for (int i = 0; i < n; i++) {
    double complex r = 0.0;
    for (int k = 0; k < n; k++) r += CMPLX(Da[i + (size_t)n * k], -Db[i + (size_t)n * k]) * h20[k];
    t1 += conj(p[i]) * r;
  }
  term[0] = 0.5 * t0, term[1] = 0.5 * t1, term[2] = t2;
  return WG_OK;
}

wg_status wg_deriv_hopf_coef(wg_system *s, const double *x, double omega, wg_deriv_hopf *c,
                             wg_err *err) {
  int n = s->nx;
  if (c->n != n) return wg_err_set(err, WG_EDIM, "hopf: workspace for %d states, system has %d", c->n, n);
  size_t nn = (size_t)n * (size_t)n;
  wg_status st;
  double *buf = malloc((4 * nn + 4 * (size_t)n) * sizeof(double));
  double complex *zb = malloc((nn + (size_t)n) * sizeof(double complex));
  lapack_int *ipiv = malloc((size_t)n * sizeof *ipiv);
  if (!buf || !zb || !ipiv) {
    st = wg_err_set(err, WG_ENOMEM, "hopf: out of memory (%d states)", n);
    goto done;
  }
  double *VR = buf, *VL = VR + nn, *W = VL + nn, *wr = W + 2 * nn, *wi = wr + n, *a = wi + n,
         *b = a + n;
  double complex *M2 = zb, *h20b = zb + nn;
  if ((st = wg_deriv_jac(s, x, c->A, err)) != WG_OK) goto done;
  if ((st = wg_deriv_eig(n, c->A, wr, wi, VR, VL, err)) != WG_OK) goto done;
  int j = wg_deriv_pick_pair(n, wr, wi, omega);
  if (j < 0 || j + 1 >= n) {
    st = wg_err_set(err, WG_EARG, "hopf: the Jacobian has no complex pair of eigenvalues");
    goto done;
  }
  c->lambda = CMPLX(wr[j], wi[j]);
  c->omega = wi[j];
  if ((st = wg_deriv_critical_vectors(n, VR, VL, j, NULL, a, b, c->q, c->p, "hopf", err)) != WG_OK)
    goto done;
  /* scale 2 first (its Da, Db, h11, h20 are overwritten by scale 1) */
  double complex t2[3];
  if ((st = c1_at(s, x, c->A, a, b, c->q, c->p, c->omega, 2.0, c->Da, c->Db, c->h11, h20b, t2,
                  W, M2, ipiv, err)) != WG_OK)
    goto done;
  if ((st = c1_at(s, x, c->A, a, b, c->q, c->p, c->omega, 1.0, c->Da, c->Db, c->h11, c->h20,
                  c->term, W, M2, ipiv, err)) != WG_OK)
    goto done;
  /* Richardson: the truncation errors of both stencils are O(h^4), so (16 c1(h) - c1(2h)) / 15
   * cancels their leading term; each term is extrapolated alike (they sum to c1) */
  {
    double complex c1h = c->term[0] + c->term[1] + c->term[2], c2h = t2[0] + t2[1] + t2[2];
    for (int k = 0; k < 3; k++) c->term[k] = (16.0 * c->term[k] - t2[k]) / 15.0;
    c->c1 = c->term[0] + c->term[1] + c->term[2];
    c->c1_err = cabs(c1h - c2h);
  }
done:
  free(buf);
  free(zb);
  free(ipiv);
  return st;
}

/* }====================================================================== */
