/* The Hopf normal form to fifth order at the system's current parameters (nform5.h has the
 * equations; docs/methods/normal-forms.md the derivation). Not a hot path: allocates. */
#include "nform5.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wagner/deriv.h"

#define COL LAPACK_COL_MAJOR
#define NF5_M 32 /* angles */
#define NF5_L 7  /* radii */
#define NF5_H 5  /* harmonics kept: 0 .. 4 */
#define NF5_PI 3.14159265358979323846

wg_status wg_nform5_init(wg_nform5 *o, int n, wg_err *err) {
  memset(o, 0, sizeof *o);
  o->n = n;
  o->q = calloc((size_t)7 * (size_t)n, sizeof *o->q);
  o->H11 = calloc((size_t)2 * (size_t)n, sizeof *o->H11);
  if (!o->q || !o->H11) {
    wg_nform5_free(o);
    return wg_err_set(err, WG_ENOMEM, "nform: out of memory (%d states)", n);
  }
  o->p = o->q + n, o->H20 = o->p + n, o->H30 = o->H20 + n, o->H21 = o->H30 + n;
  o->H40 = o->H21 + n, o->H31 = o->H40 + n, o->H22 = o->H11 + n;
  return WG_OK;
}

void wg_nform5_free(wg_nform5 *o) {
  if (!o) return;
  free(o->q);
  free(o->H11);
  o->q = NULL, o->H11 = NULL;
}

typedef struct work {
  int n;
  const double *x, *A, *f0, *g0;
  double *y, *fx, *g;
  double complex *Nt; /* NF5_L x NF5_H x n: the harmonics of N on each circle */
} work;

/* the harmonics 0..4 of N(H_{<=K}(rho_i e^{i theta})) on the L circles */
static wg_status sample(wg_system *s, const wg_nform5 *o, int K, double rho0, work *w,
                        wg_err *err) {
  int n = w->n;
  struct {
    int j, l;
    const double complex *h;
    const double *hr;
  } t[8] = {{1, 0, o->q, NULL},   {2, 0, o->H20, NULL}, {1, 1, NULL, o->H11},
            {3, 0, o->H30, NULL}, {2, 1, o->H21, NULL}, {4, 0, o->H40, NULL},
            {3, 1, o->H31, NULL}, {2, 2, NULL, o->H22}};
  int nt = K >= 4 ? 8 : K >= 3 ? 5 : K >= 2 ? 3 : 1;
  memset(w->Nt, 0, sizeof(double complex) * (size_t)NF5_L * NF5_H * (size_t)n);
  double *xt = w->fx + n; /* fx has 2n */
  for (int i = 0; i < NF5_L; i++) {
    double rho = rho0 * sqrt((double)(i + 1) / NF5_L);
    for (int k = 0; k < NF5_M; k++) {
      double th = 2.0 * NF5_PI * k / NF5_M;
      for (int c = 0; c < n; c++) w->y[c] = 0.0;
      for (int e = 0; e < nt; e++) {
        double rp = pow(rho, t[e].j + t[e].l);
        if (t[e].hr) {
          for (int c = 0; c < n; c++) w->y[c] += rp * t[e].hr[c];
        } else {
          double complex ph = cexp(I * (double)(t[e].j - t[e].l) * th);
          for (int c = 0; c < n; c++) w->y[c] += 2.0 * rp * creal(t[e].h[c] * ph);
        }
      }
      for (int c = 0; c < n; c++) xt[c] = w->x[c] + w->y[c];
      wg_status st = wg_system_f(s, 0.0, xt, w->fx, err);
      if (st != WG_OK) return st;
      if (s->nsw > 0 && s->sw) {
        if ((st = wg_system_sw(s, 0.0, xt, w->g, err)) != WG_OK) return st;
        for (int c = 0; c < s->nsw; c++)
          if ((w->g[c] > 0) != (w->g0[c] > 0))
            return wg_err_set(err, WG_EUNSUPPORTED, "nform: switching surface %d crosses the "
                              "circles of the fifth-order normal form (radius %.3g)", c + 1, rho);
      }
      /* N = f(x + y) - f(x) - A y */
      for (int c = 0; c < n; c++) {
        double ay = 0.0;
        for (int d = 0; d < n; d++) ay += w->A[c + (size_t)n * d] * w->y[d];
        w->fx[c] -= w->f0[c] + ay;
      }
      for (int m = 0; m < NF5_H; m++) {
        double complex ph = cexp(-I * (double)m * th) / NF5_M;
        double complex *dst = w->Nt + ((size_t)i * NF5_H + (size_t)m) * (size_t)n;
        for (int c = 0; c < n; c++) dst[c] += w->fx[c] * ph;
      }
    }
  }
  return WG_OK;
}

/* N_jl (m = j - l, k = j + l) from the samples: on the first nl radii, the m-th harmonic is
 * fitted by sum_{u < nl} e_u rho^(m + 2u) (all powers unknown, the lower ones too: they carry,
 * besides the known N of lower order, the error of a difference Jacobian times H, which would
 * otherwise be amplified by rho^-(k - d)); out = the coefficient of rho^k. */
static wg_status extract(const work *w, int m, int k, double rho0, int nl, double complex *out,
                         wg_err *err) {
  int n = w->n, u = (k - m) / 2;
  double complex V[NF5_L * NF5_L], R[NF5_L * 64];
  lapack_int ipiv[NF5_L];
  double complex *rhs = n <= 64 ? R : malloc(sizeof(double complex) * (size_t)nl * (size_t)n);
  if (!rhs) return wg_err_set(err, WG_ENOMEM, "nform: out of memory");
  for (int i = 0; i < nl; i++) {
    double si = sqrt((double)(i + 1) / NF5_L); /* rho_i / rho0 */
    for (int e = 0; e < nl; e++) V[i + nl * e] = pow(si, m + 2 * e);
    const double complex *src = w->Nt + ((size_t)i * NF5_H + (size_t)m) * (size_t)n;
    for (int c = 0; c < n; c++) rhs[i + (size_t)nl * c] = src[c];
  }
  wg_status st = WG_OK;
  if (LAPACKE_zgesv_work(COL, nl, n, V, nl, ipiv, rhs, nl) != 0)
    st = wg_err_set(err, WG_ESINGULAR, "nform: the radius fit is singular");
  else
    for (int c = 0; c < n; c++) out[c] = rhs[u + (size_t)nl * c] / pow(rho0, k);
  if (rhs != R) free(rhs);
  return st;
}

/* (z I - A) h = r (zgesv; M n x n scratch) */
static wg_status hsolve(int n, const double *A, double complex z, const double complex *r,
                        double complex *h, double complex *M, lapack_int *ipiv, const char *what,
                        wg_err *err) {
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) M[i + (size_t)n * j] = (i == j ? z : 0.0) - A[i + (size_t)n * j];
  memcpy(h, r, (size_t)n * sizeof *h);
  if (LAPACKE_zgesv_work(COL, n, 1, M, n, ipiv, h, n) != 0)
    return wg_err_set(err, WG_ESINGULAR, "nform: the homological operator of %s is singular",
                      what);
  return WG_OK;
}

wg_status wg_nform5_at(wg_system *s, const double *x, double omega, const double complex *qref,
                       double rho0, int order, wg_nform5 *o, wg_err *err) {
  int n = s->nx;
  size_t nn = (size_t)n * (size_t)n, n1 = (size_t)n + 1;
  if (o->n != n) return wg_err_set(err, WG_EDIM, "nform: %d states, workspace for %d", n, o->n);
  if (!(rho0 > 0.0) || !isfinite(rho0))
    return wg_err_set(err, WG_EARG, "nform: sampling radius %g", rho0);
  wg_status st = WG_OK;
  int nsw = s->nsw > 0 ? s->nsw : 0;
  double *buf = malloc((3 * nn + 6 * (size_t)n + 2 * (size_t)nsw + 2) * sizeof(double));
  double complex *zb = malloc((n1 * n1 + (size_t)(NF5_L * NF5_H + 8) * (size_t)n + 1) *
                              sizeof(double complex));
  lapack_int *ipiv = malloc(n1 * sizeof *ipiv);
  if (!buf || !zb || !ipiv) {
    st = wg_err_set(err, WG_ENOMEM, "nform: out of memory (%d states)", n);
    goto done;
  }
  double *A = buf, *VR = A + nn, *VL = VR + nn, *wr = VL + nn, *wi = wr + n, *f0 = wi + n,
         *y = f0 + n, *fx = y + n /* 2n */, *g0 = fx + 2 * n, *g = g0 + nsw;
  double complex *M = zb, *Nt = M + n1 * n1, *N1 = Nt + (size_t)NF5_L * NF5_H * n, *N2 = N1 + n,
                 *r = N2 + n, *hb = r + n;
  work w = {n, x, A, f0, g0, y, fx, g, Nt};
  if ((st = wg_deriv_jac(s, x, A, err)) != WG_OK) goto done;
  if ((st = wg_system_f(s, 0.0, x, f0, err)) != WG_OK) goto done;
  if (nsw && s->sw && (st = wg_system_sw(s, 0.0, x, g0, err)) != WG_OK) goto done;
  if ((st = wg_deriv_eig(n, A, wr, wi, VR, VL, err)) != WG_OK) goto done;
  int j = wg_deriv_pick_pair(n, wr, wi, omega);
  if (j < 0 || j + 1 >= n) {
    st = wg_err_set(err, WG_EARG, "nform: the Jacobian has no complex pair of eigenvalues");
    goto done;
  }
  double complex lam = CMPLX(wr[j], wi[j]), lb = conj(lam);
  o->lambda = lam;
  if ((st = wg_deriv_critical_vectors(n, VR, VL, j, qref, y, fx, o->q, o->p, "nform", err)) != WG_OK)
    goto done;
  /* order 2 */
  if ((st = sample(s, o, 1, rho0, &w, err)) != WG_OK) goto done;
  if ((st = extract(&w, 2, 2, rho0, NF5_L, N1, err)) != WG_OK) goto done;
  if ((st = extract(&w, 0, 2, rho0, NF5_L, N2, err)) != WG_OK) goto done;
  if ((st = hsolve(n, A, 2.0 * lam, N1, o->H20, M, ipiv, "w^2 (a 1:2 resonance)", err)) != WG_OK) goto done;
  if ((st = hsolve(n, A, 2.0 * creal(lam), N2, r, M, ipiv, "|w|^2 (a zero eigenvalue)", err)) !=
      WG_OK)
    goto done;
  for (int i = 0; i < n; i++) o->H11[i] = creal(r[i]);
  /* order 3 */
  double complex *N21 = hb, *N31 = hb + n, *N22 = hb + 2 * n;
  if ((st = sample(s, o, 2, rho0, &w, err)) != WG_OK) goto done;
  if ((st = extract(&w, 3, 3, rho0, NF5_L, N1, err)) != WG_OK) goto done;
  if ((st = hsolve(n, A, 3.0 * lam, N1, o->H30, M, ipiv, "w^3 (a 1:3 resonance)", err)) != WG_OK) goto done;
  if ((st = extract(&w, 1, 3, rho0, NF5_L, N21, err)) != WG_OK) goto done;
  {
    double complex c1 = 0.0;
    for (int i = 0; i < n; i++) c1 += conj(o->p[i]) * N21[i];
    o->c1 = c1;
    /* bordered: [(2 lam + lb) I - A, q; p^H, 0] [H21; s] = [N21 - c1 q; 0] */
    for (size_t e = 0; e < n1 * n1; e++) M[e] = 0.0;
    for (int jj = 0; jj < n; jj++) {
      for (int i = 0; i < n; i++)
        M[i + n1 * jj] = (i == jj ? 2.0 * lam + lb : 0.0) - A[i + (size_t)n * jj];
      M[(size_t)n + n1 * jj] = conj(o->p[jj]);
      M[jj + n1 * n] = o->q[jj];
    }
  }
  {
    double complex *rr = Nt; /* the samples are consumed (sample() refills Nt): n + 1 room */
    for (int i = 0; i < n; i++) rr[i] = N21[i] - o->c1 * o->q[i];
    rr[n] = 0.0;
    if (LAPACKE_zgesv_work(COL, (lapack_int)n1, 1, M, (lapack_int)n1, ipiv, rr,
                           (lapack_int)n1) != 0) {
      st = wg_err_set(err, WG_ESINGULAR, "nform: the bordered operator of w^2 conj w is singular");
      goto done;
    }
    memcpy(o->H21, rr, (size_t)n * sizeof *rr);
  }
  if (order < 5) goto done;
  /* order 4 */
  if ((st = sample(s, o, 3, rho0, &w, err)) != WG_OK) goto done;
  if ((st = extract(&w, 4, 4, rho0, NF5_L, N1, err)) != WG_OK) goto done;
  if ((st = hsolve(n, A, 4.0 * lam, N1, o->H40, M, ipiv, "w^4 (a 1:4 resonance)", err)) != WG_OK) goto done;
  if ((st = extract(&w, 2, 4, rho0, NF5_L, N31, err)) != WG_OK) goto done;
  if ((st = extract(&w, 0, 4, rho0, NF5_L, N22, err)) != WG_OK) goto done;
  for (int i = 0; i < n; i++) r[i] = N31[i] - 2.0 * o->c1 * o->H20[i];
  if ((st = hsolve(n, A, 3.0 * lam + lb, r, N1, M, ipiv, "w^3 conj w", err)) != WG_OK) goto done;
  memcpy(o->H31, N1, (size_t)n * sizeof *N1);
  for (int i = 0; i < n; i++) r[i] = N22[i] - 2.0 * creal(o->c1) * o->H11[i];
  if ((st = hsolve(n, A, 4.0 * creal(lam), r, N1, M, ipiv, "|w|^4", err)) != WG_OK) goto done;
  for (int i = 0; i < n; i++) o->H22[i] = creal(N1[i]);
  /* order 5: c2 = p^H N32 */
  if ((st = sample(s, o, 4, rho0, &w, err)) != WG_OK) goto done;
  {
    double complex c2a = 0.0, c2b = 0.0;
    if ((st = extract(&w, 1, 5, rho0, NF5_L, N1, err)) != WG_OK) goto done;
    if ((st = extract(&w, 1, 5, rho0, NF5_L - 1, N2, err)) != WG_OK) goto done;
    for (int i = 0; i < n; i++) c2a += conj(o->p[i]) * N1[i], c2b += conj(o->p[i]) * N2[i];
    o->c2 = c2a;
    o->c2_err = cabs(c2a - c2b);
  }
done:
  free(buf);
  free(zb);
  free(ipiv);
  return st;
}
