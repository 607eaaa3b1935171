/* Equilibria, their continuation and their Hopf points (cont.h; Dimitriadis 2008, Sec. II, Eqs. 12-13).
 *
 * Equilibrium (wg_equilibrium). Newton on f(x; p) = 0 at fixed p:
 *     J(x_k) dx = -f(x_k),  x_{k+1} = x_k + dx          (xGETRF + xGETRS)
 * converged when the scaled step max_i |dx_i| / (1 + |x_i|) <= tol and the residual at the new
 * point ||f||_inf <= tol max(1, ||J||_inf (1 + ||x||_inf)) (the size of f's linear terms).
 *
 * Continuation (wg_cont_equilibria). y = (x, p) in R^{n+1}, Euclidean arclength. Tangent tau at
 * a converged point from the bordered system
 *     [ J    f_p ] tau' = [ 0 ]      tau = tau' / |tau'|
 *     [ tau_prev^T ]      [ 1 ]
 * (so tau . tau_prev > 0: the direction is kept through folds; the first tau_prev is
 * (0, ..., 0, dir)). Predictor y_pred = y_k + ds tau_k; corrector Newton on
 *     f(x, p) = 0,   tau_k . (y - y_k) - ds = 0
 * (natural-parameter continuation, o->natural: the second equation is p - p_k - ds sign(tau_p)
 * = 0). Convergence on the scaled correction max_i |du_i| / (1 + |y_i|) <= newton_tol.
 * Step control by the contraction rate of the corrector (Dimitriadis 2008 Eqs. 18-19):
 *     theta = |du_2| / |du_1|,  ds <- ds min(fac_max, max(fac_min, sqrt(kappa / theta)))
 * (fac_max when the corrector converged in one iteration), ds <= dsmax; a failed corrector
 * halves ds, and the branch ends (status WG_ENOCONV) once ds < dsmin.
 *
 * At every point: the eigenvalues of J (xGEEV) sorted by decreasing real part (a conjugate
 * pair: positive imaginary part first), stable = 1 when every real part is < 0, else 0.
 * Special points, inserted between the two points that bracket them:
 *   LP  tau_p changes sign. Located by the secant (Illinois regula falsi) on the arclength
 *       sigma from the earlier point: g(sigma) = tau_p at the point corrected onto
 *       tau_k . (y - y_k) = sigma; stopped at |g| <= 1e-13 or after 40 iterations.
 *   HB  the number of eigenvalues with Re > 0 among complex pairs (xGEEV's wi != 0) changes,
 *       and the total number with Re > 0 changes by the same amount (so a real eigenvalue
 *       crossing, or a pair turning real on one side, is not taken for a Hopf point). Located by
 *       wg_hopf_locate from the linear interpolation of the two points at the zero of the
 *       critical real part; if that fails, the interpolated estimate is inserted instead.
 *   UZ  p crosses one of o->uz: corrected at that p by wg_equilibrium.
 *   EP  the first point, and the last: p leaving [pmin, pmax] (the point is recomputed at the
 *       bound), max_steps, or a stop.
 * The located LP and HB points have stable = -1 (they sit on the stability boundary).
 *
 * Hopf points (wg_hopf_locate). Unknowns z = (x, vr, vi, omega, p), 3 n + 2 of them:
 *     G = ( f(x, p),  J vr + omega vi,  J vi - omega vr,  c . vr - 1,  c . vi ) = 0,
 * i.e. J v = i omega v for v = vr + i vi, with c = vr0 / |vr0|^2 (vr0 the start's vr, so the
 * start satisfies the normalisation). Newton's matrix
 *     [ J           0        0        0     f_p      ]
 *     [ D_vr J      J        omega I  vi    J_p vr   ]
 *     [ D_vi J      -omega I J        -vr   J_p vi   ]
 *     [ 0           c^T      0        0     0        ]
 *     [ 0           0        c^T      0     0        ]
 * with d(J v)/dx = D_v J, the directional derivative of the Jacobian along v (entry (i, j) =
 * sum_k d2f_i/dx_j dx_k v_k), by central differences
 *     D_v J = (J(x + h v) - J(x - h v)) / 2h,  h = eps^(1/3) (1 + |x|_inf) / |v|_inf,
 * and J_p = (J(p + h_p) - J(p - h_p)) / 2 h_p, h_p = eps^(1/3) max(1, |p|); f_p from
 * wg_system_dfdp. Cost per iteration: 1 f, 5 Jacobians (1 + 2 + 2), 1 df/dp and one LU of
 * the (3 n + 2)-square matrix: O(n^3), fine for the small systems of aeroelasticity (the
 * residual is exact, so the differenced blocks affect the rate of convergence, not the point
 * it converges to). Converged when the scaled step (x / (1 + |x|), v, omega / (1 + omega),
 * p / (1 + |p|)) is <= 1e-12, or the residual is at rounding level. At the end v is rescaled to
 * |v| = 1 and rotated by a complex phase to vr . vi = 0 (|vr| >= |vi|), and omega > 0.
 *
 * First Lyapunov coefficient (Kuznetsov, Elements of Applied Bifurcation Theory, 3rd ed.,
 * Eq. 3.21; the n-dimensional form of Sec. 5.4): with A = J at the Hopf point, A q = i omega q,
 * |q| = 1, A^T p = -i omega p, <p, q> = conj(p) . q = 1, and the multilinear forms B, C of the
 * Taylor expansion of f,
 *     l1 = Re[ <p, C(q,q,qb)> - 2 <p, B(q, A^-1 B(q,qb))> + <p, B(qb, (2 i omega - A)^-1 B(q,q))> ]
 *          / (2 omega) = Re c1 / omega,
 * c1 the cubic coefficient of the normal form w' = (i omega) w + c1 w |w|^2 on the center
 * manifold x = x_E + w q + conj(w q) + .... Computed by the kernel shared with the normal forms
 * of engine/nform (wagner/deriv.h: fourth-order central differences of J for B and C,
 * dgeev's left vector for p). The normal form z' = (mu + i omega) z + sigma z |z|^2, z = x + i y,
 * gives w = z / sqrt(2), c1 = 2 sigma and l1 = 2 sigma / omega. Negative: supercritical.
 * NaN when any step fails.
 */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wagner/cont.h"
#include "wagner/mat.h"
#include "iter.h"
#include "wagner/deriv.h"

#define COL LAPACK_COL_MAJOR

static const double EPS = DBL_EPSILON;

/* {====================================================================== helpers */

static double norm_inf(int n, const double *v) {
  double m = 0.0;
  for (int i = 0; i < n; i++) m = fmax(m, fabs(v[i]));
  return m;
}

static double dot(int n, const double *a, const double *b) {
  double s = 0.0;
  for (int i = 0; i < n; i++) s += a[i] * b[i];
  return s;
}

static double nrm2(int n, const double *a) { return sqrt(dot(n, a, a)); }

/* "U = 6.2851, rho = 1" for the first (up to 3) parameters; "no parameters" otherwise. */
static const char *pstr(const wg_system *s, char *buf, size_t len) {
  if (s->np <= 0) {
    snprintf(buf, len, "(no parameters)");
    return buf;
  }
  size_t used = 0;
  buf[0] = '\0';
  for (int i = 0; i < s->np && i < 3 && used < len; i++) {
    int w = snprintf(buf + used, len - used, "%s%s = %.10g", i ? ", " : "", s->pname[i], s->p[i]);
    if (w < 0) break;
    used += (size_t)w;
  }
  return buf;
}

/* The Jacobian with the error message prefixed by `who`. */
static wg_status jac_at(wg_system *s, const double *x, double *J, wg_err *err) {
  return wg_system_jac(s, 0.0, x, J, err);
}

/* Comparison for sorting eigenvalues: decreasing real part, then decreasing imaginary part. */
static int cmp_eig(const void *a, const void *b) {
  double complex x = *(const double complex *)a, y = *(const double complex *)b;
  if (creal(x) > creal(y)) return -1;
  if (creal(x) < creal(y)) return 1;
  if (cimag(x) > cimag(y)) return -1;
  if (cimag(x) < cimag(y)) return 1;
  return 0;
}

/* Eigenvalues only, with a workspace sized once. */
typedef struct eigws {
  int n;
  double *A, *wr, *wi, *work;
  lapack_int lwork;
} eigws;

static void eigws_free(eigws *e) {
  free(e->A);
  free(e->wr);
  free(e->wi);
  free(e->work);
  memset(e, 0, sizeof *e);
}

static wg_status eigws_init(eigws *e, int n, wg_err *err) {
  memset(e, 0, sizeof *e);
  e->n = n;
  e->A = malloc((size_t)n * (size_t)n * sizeof(double));
  e->wr = malloc((size_t)n * sizeof(double));
  e->wi = malloc((size_t)n * sizeof(double));
  if (!e->A || !e->wr || !e->wi) goto nomem;
  double q = 0.0, dummy = 0.0;
  lapack_int info = LAPACKE_dgeev_work(COL, 'N', 'N', n, e->A, n, e->wr, e->wi, &dummy, 1,
                                       &dummy, 1, &q, -1);
  if (info != 0) return wg_err_set(err, WG_ELAPACK, "dgeev workspace query failed (info %d)",
                                   (int)info);
  e->lwork = (lapack_int)q > 3 * n ? (lapack_int)q : 3 * n + 1;
  e->work = malloc((size_t)e->lwork * sizeof(double));
  if (!e->work) goto nomem;
  return WG_OK;
nomem:
  eigws_free(e);
  return wg_err_set(err, WG_ENOMEM, "out of memory for the eigenvalues of a %d-state system", n);
}

/* mu = eigenvalues of J (n x n), sorted; J is not modified. */
static wg_status eig_sorted(eigws *e, const double *J, double complex *mu, wg_err *err) {
  int n = e->n;
  double dummy = 0.0;
  memcpy(e->A, J, (size_t)n * (size_t)n * sizeof(double));
  lapack_int info = LAPACKE_dgeev_work(COL, 'N', 'N', n, e->A, n, e->wr, e->wi, &dummy, 1, &dummy,
                                       1, e->work, e->lwork);
  if (info != 0)
    return wg_err_set(err, info > 0 ? WG_ENOCONV : WG_ELAPACK,
                      "the eigenvalues (dgeev) of the Jacobian failed (info %d)", (int)info);
  for (int i = 0; i < n; i++) mu[i] = CMPLX(e->wr[i], e->wi[i]);
  qsort(mu, (size_t)n, sizeof *mu, cmp_eig);
  return WG_OK;
}

/* Counts of eigenvalues with Re > 0: all of them, and those of complex pairs (Im != 0). */
static void count_unstable(int n, const double complex *mu, int *nall, int *ncx) {
  *nall = *ncx = 0;
  for (int i = 0; i < n; i++)
    if (creal(mu[i]) > 0) {
      (*nall)++;
      if (cimag(mu[i]) != 0.0) (*ncx)++;
    }
}

static int all_stable(int n, const double complex *mu) {
  for (int i = 0; i < n; i++)
    if (!(creal(mu[i]) < 0)) return 0;
  return 1;
}

/* }====================================================================== */

/* {====================================================================== equilibrium */

wg_status wg_equilibrium(wg_system *s, double *x, int max_iter, double tol, int *iters,
                         wg_err *err) {
  if (iters) *iters = 0;
  if (s == NULL || x == NULL || s->f == NULL)
    return wg_err_set(err, WG_EARG, "equilibrium: NULL system, vector field or state");
  int n = s->nx;
  if (max_iter <= 0) max_iter = 50;
  if (!(tol > 0)) tol = 1e-10;
  char pb[160];
  for (int i = 0; i < n; i++)
    if (!isfinite(x[i]))
      return wg_err_set(err, WG_EARG, "equilibrium: the initial guess is not finite (x[%d] = %g)",
                        i + 1, x[i]);
  double *J = malloc(((size_t)n * (size_t)n + 2 * (size_t)n) * sizeof(double));
  lapack_int *ipiv = malloc((size_t)n * sizeof *ipiv);
  if (!J || !ipiv) {
    free(J);
    free(ipiv);
    return wg_err_set(err, WG_ENOMEM, "equilibrium: out of memory (%d states)", n);
  }
  double *F = J + (size_t)n * (size_t)n, *dx = F + n;
  wg_status st = WG_OK;
  double fn = NAN, step = NAN;
  int it;
  if ((st = wg_system_f(s, 0.0, x, F, err)) != WG_OK) goto done;
  fn = norm_inf(n, F);
  for (it = 0; it < max_iter; it++) {
    if ((st = jac_at(s, x, J, err)) != WG_OK) goto done;
    double jn = 0.0; /* ||J||_inf: largest row sum */
    for (int i = 0; i < n; i++) {
      double r = 0.0;
      for (int j = 0; j < n; j++) r += fabs(J[i + (size_t)n * j]);
      jn = fmax(jn, r);
    }
    lapack_int info = LAPACKE_dgetrf_work(COL, n, n, J, n, ipiv);
    if (info > 0) {
      st = wg_err_set(err, WG_ESINGULAR,
                      "equilibrium: singular Jacobian at %s (iteration %d, zero pivot %d, "
                      "|f| = %.3g): a fold or a degenerate equilibrium",
                      pstr(s, pb, sizeof pb), it + 1, (int)info, fn);
      goto done;
    }
    for (int i = 0; i < n; i++) dx[i] = -F[i];
    LAPACKE_dgetrs_work(COL, 'N', n, 1, J, n, ipiv, dx, n);
    step = 0.0;
    for (int i = 0; i < n; i++) {
      x[i] += dx[i];
      step = fmax(step, fabs(dx[i]) / (1.0 + fabs(x[i])));
    }
    if (!isfinite(step)) {
      st = wg_err_set(err, WG_ENONFINITE, "equilibrium: the Newton step is not finite at %s "
                      "(iteration %d)", pstr(s, pb, sizeof pb), it + 1);
      goto done;
    }
    if ((st = wg_system_f(s, 0.0, x, F, err)) != WG_OK) goto done;
    fn = norm_inf(n, F);
    if (step <= tol && fn <= tol * fmax(1.0, jn * (1.0 + norm_inf(n, x)))) {
      if (iters) *iters = it + 1;
      goto done;
    }
  }
  if (iters) *iters = max_iter;
  st = wg_err_set(err, WG_ENOCONV,
                  "equilibrium: no convergence after %d iterations at %s, |f| = %.3g "
                  "(last scaled step %.3g, tolerance %.3g)",
                  max_iter, pstr(s, pb, sizeof pb), fn, step, tol);
done:
  free(J);
  free(ipiv);
  return st;
}

/* }====================================================================== */

/* {====================================================================== Hopf points */

wg_hopf *wg_hopf_new(int nx, wg_err *err) {
  if (nx < 2) {
    wg_err_set(err, WG_EARG, "hopf: a Hopf point needs at least 2 states, got %d", nx);
    return NULL;
  }
  wg_hopf *h = calloc(1, sizeof *h);
  double *w = calloc((size_t)3 * (size_t)nx, sizeof *w);
  if (!h || !w) {
    free(h);
    free(w);
    wg_err_set(err, WG_ENOMEM, "hopf: out of memory (%d states)", nx);
    return NULL;
  }
  h->nx = nx;
  h->x = w, h->vr = w + nx, h->vi = w + 2 * nx;
  h->p = h->omega = NAN;
  h->l1 = NAN;
  return h;
}

void wg_hopf_free(wg_hopf *h) {
  if (!h) return;
  free(h->x);
  free(h);
}

/* D = (J(x + h v) - J(x - h v)) / 2h (n x n); xt is n doubles of scratch, Jt n*n. */
static wg_status dir_jac(wg_system *s, const double *x, const double *v, double *D, double *xt,
                         double *Jt, wg_err *err) {
  int n = s->nx;
  size_t nn = (size_t)n * (size_t)n;
  double vn = norm_inf(n, v);
  if (vn == 0.0) {
    memset(D, 0, nn * sizeof *D);
    return WG_OK;
  }
  double h = cbrt(EPS) * (1.0 + norm_inf(n, x)) / vn;
  wg_status st;
  for (int i = 0; i < n; i++) xt[i] = x[i] + h * v[i];
  if ((st = jac_at(s, xt, D, err)) != WG_OK) return st;
  for (int i = 0; i < n; i++) xt[i] = x[i] - h * v[i];
  if ((st = jac_at(s, xt, Jt, err)) != WG_OK) return st;
  for (size_t k = 0; k < nn; k++) D[k] = (D[k] - Jt[k]) / (2.0 * h);
  return WG_OK;
}

/* First Lyapunov coefficient at the located Hopf point h (system at h->p): Re c1 / omega with
 * c1 from the shared kernel (deriv.h; the same coefficient wg_nform_hopf reports). */
static double hopf_l1(wg_system *s, const wg_hopf *h, wg_err *err) {
  wg_deriv_hopf c;
  double l1 = NAN;
  if (wg_deriv_hopf_init(&c, s->nx, err) != WG_OK) return NAN;
  if (wg_deriv_hopf_coef(s, h->x, h->omega, &c, err) == WG_OK) l1 = creal(c.c1) / c.omega;
  wg_deriv_hopf_free(&c);
  return l1;
}

wg_status wg_hopf_locate(wg_system *s, int ip, const double *x, double p, double omega,
                         wg_hopf *h, wg_err *err) {
  if (s == NULL || x == NULL || h == NULL)
    return wg_err_set(err, WG_EARG, "hopf: NULL system, state or result");
  int n = s->nx;
  if (h->nx != n)
    return wg_err_set(err, WG_EDIM, "hopf: the result is for %d states, the system has %d",
                      h->nx, n);
  if (n < 2) return wg_err_set(err, WG_EARG, "hopf: a Hopf point needs at least 2 states");
  if (ip < 0 || ip >= s->np)
    return wg_err_set(err, WG_ERANGE, "hopf: parameter index %d outside [0, %d) of %s", ip,
                      s->np, s->name);
  if (!isfinite(p) || !isfinite(omega))
    return wg_err_set(err, WG_EARG, "hopf: the start p = %g, omega = %g is not finite", p, omega);
  for (int i = 0; i < n; i++)
    if (!isfinite(x[i]))
      return wg_err_set(err, WG_EARG, "hopf: the start x[%d] = %g is not finite", i + 1, x[i]);
  const char *pn = s->pname[ip];
  double p_save = s->p[ip];
  int N = 3 * n + 2;
  size_t nn = (size_t)n * (size_t)n, NN = (size_t)N * (size_t)N;
  double *buf = malloc((NN + 6 * nn + 6 * (size_t)N + 4 * (size_t)n) * sizeof(double));
  lapack_int *ipiv = malloc((size_t)N * sizeof *ipiv);
  if (!buf || !ipiv) {
    free(buf);
    free(ipiv);
    return wg_err_set(err, WG_ENOMEM, "hopf: out of memory (%d states)", n);
  }
  double *E = buf, *J = E + NN, *Dr = J + nn, *Di = Dr + nn, *Jp = Di + nn, *Jm = Jp + nn,
         *VR = Jm + nn, *z = VR + nn, *G = z + N, *dz = G + N, *c = dz + N, *fp = c + N,
         *wr = fp + N, *wi = wr + n, *xt = wi + n;
  double *zx = z, *vr = z + n, *vi = z + 2 * n;
  wg_status st;
  char msg[WG_ERR_MSGLEN];
  int it = 0, maxit = 40;
  double step = NAN, gn = NAN;

  /* the start: the equilibrium at p, its critical pair and eigenvector */
  memcpy(zx, x, (size_t)n * sizeof *zx);
  if ((st = wg_system_set_param(s, ip, p, err)) != WG_OK) goto fail;
  if ((st = wg_equilibrium(s, zx, 50, 1e-12, NULL, err)) != WG_OK) {
    snprintf(msg, sizeof msg, "%s", err ? err->msg : "");
    st = wg_err_set(err, st, "hopf: start: %s", msg);
    goto fail;
  }
  if ((st = jac_at(s, zx, J, err)) != WG_OK) goto fail;
  if ((st = wg_deriv_eig(n, J, wr, wi, VR, NULL, err)) != WG_OK) goto fail;
  int j = wg_deriv_pick_pair(n, wr, wi, omega);
  if (j < 0 || j + 1 >= n) {
    st = wg_err_set(err, WG_EARG, "hopf: no complex pair of eigenvalues at %s = %.10g (all "
                    "eigenvalues are real): no Hopf point to start from", pn, p);
    goto fail;
  }
  for (int i = 0; i < n; i++) vr[i] = VR[i + (size_t)n * j], vi[i] = VR[i + (size_t)n * (j + 1)];
  wg_deriv_normalise_pair(n, vr, vi);
  z[3 * n] = wi[j];
  z[3 * n + 1] = p;
  double vr2 = dot(n, vr, vr);
  for (int i = 0; i < n; i++) c[i] = vr[i] / vr2; /* c . vr = 1 at the start */

  for (it = 0; it < maxit; it++) {
    double om = z[3 * n], pp = z[3 * n + 1];
    if ((st = wg_system_set_param(s, ip, pp, err)) != WG_OK) goto fail;
    /* residual */
    if ((st = wg_system_f(s, 0.0, zx, G, err)) != WG_OK) goto fail;
    if ((st = jac_at(s, zx, J, err)) != WG_OK) goto fail;
    for (int i = 0; i < n; i++) {
      double r1 = 0.0, r2 = 0.0;
      for (int k = 0; k < n; k++) {
        r1 += J[i + (size_t)n * k] * vr[k];
        r2 += J[i + (size_t)n * k] * vi[k];
      }
      G[n + i] = r1 + om * vi[i];
      G[2 * n + i] = r2 - om * vr[i];
    }
    G[3 * n] = dot(n, c, vr) - 1.0;
    G[3 * n + 1] = dot(n, c, vi);
    gn = norm_inf(N, G);
    /* Newton's matrix */
    if ((st = dir_jac(s, zx, vr, Dr, xt, Jp, err)) != WG_OK) goto fail;
    if ((st = dir_jac(s, zx, vi, Di, xt, Jp, err)) != WG_OK) goto fail;
    if ((st = wg_system_dfdp(s, 0.0, zx, ip, fp, err)) != WG_OK) goto fail;
    double hp = cbrt(EPS) * fmax(1.0, fabs(pp));
    if ((st = wg_system_set_param(s, ip, pp + hp, err)) != WG_OK) goto fail;
    if ((st = jac_at(s, zx, Jp, err)) != WG_OK) goto fail;
    if ((st = wg_system_set_param(s, ip, pp - hp, err)) != WG_OK) goto fail;
    if ((st = jac_at(s, zx, Jm, err)) != WG_OK) goto fail;
    if ((st = wg_system_set_param(s, ip, pp, err)) != WG_OK) goto fail;
    for (size_t q = 0; q < nn; q++) Jp[q] = (Jp[q] - Jm[q]) / (2.0 * hp);
    memset(E, 0, NN * sizeof *E);
#define EX(r, cc) E[(size_t)(r) + (size_t)N * (size_t)(cc)]
    for (int i = 0; i < n; i++) {
      double jr = 0.0, ji = 0.0;
      for (int k = 0; k < n; k++) {
        double Jik = J[i + (size_t)n * k];
        EX(i, k) = Jik;
        EX(n + i, k) = Dr[i + (size_t)n * k];
        EX(n + i, n + k) = Jik;
        EX(2 * n + i, k) = Di[i + (size_t)n * k];
        EX(2 * n + i, 2 * n + k) = Jik;
        jr += Jp[i + (size_t)n * k] * vr[k];
        ji += Jp[i + (size_t)n * k] * vi[k];
      }
      EX(i, 3 * n + 1) = fp[i];
      EX(n + i, 2 * n + i) = om;
      EX(n + i, 3 * n) = vi[i];
      EX(n + i, 3 * n + 1) = jr;
      EX(2 * n + i, n + i) = -om;
      EX(2 * n + i, 3 * n) = -vr[i];
      EX(2 * n + i, 3 * n + 1) = ji;
      EX(3 * n, n + i) = c[i];
      EX(3 * n + 1, 2 * n + i) = c[i];
    }
#undef EX
    lapack_int info = LAPACKE_dgetrf_work(COL, N, N, E, N, ipiv);
    if (info > 0) {
      st = wg_err_set(err, WG_ESINGULAR,
                      "hopf: singular extended system at %s = %.10g, omega = %.10g (iteration "
                      "%d): not a regular Hopf point (the parameter does not move the critical pair, or "
                      "a double eigenvalue)",
                      pn, pp, om, it + 1);
      goto fail;
    }
    for (int i = 0; i < N; i++) dz[i] = -G[i];
    LAPACKE_dgetrs_work(COL, 'N', N, 1, E, N, ipiv, dz, N);
    step = 0.0;
    double vn = fmax(norm_inf(n, vr), norm_inf(n, vi));
    for (int i = 0; i < N; i++) {
      z[i] += dz[i];
      double sc = i < n ? 1.0 + fabs(z[i]) : i < 3 * n ? vn : 1.0 + fabs(z[i]);
      step = fmax(step, fabs(dz[i]) / sc);
    }
    if (!isfinite(step)) {
      st = wg_err_set(err, WG_ENONFINITE, "hopf: the Newton step is not finite at %s = %.10g "
                      "(iteration %d)", pn, pp, it + 1);
      goto fail;
    }
    if (step <= 1e-12) break;
  }
  if (it == maxit) {
    st = wg_err_set(err, WG_ENOCONV,
                    "hopf: no convergence after %d iterations, at %s = %.10g, omega = %.10g, "
                    "|G| = %.3g (last scaled step %.3g)",
                    maxit, pn, z[3 * n + 1], z[3 * n], gn, step);
    goto fail;
  }
  if (!(fabs(z[3 * n]) > 1e-9)) {
    st = wg_err_set(err, WG_ENOCONV,
                    "hopf: converged to omega = %.3g at %s = %.10g: a double zero eigenvalue "
                    "(Bogdanov-Takens), not a Hopf point", z[3 * n], pn, z[3 * n + 1]);
    goto fail;
  }
  if (z[3 * n] < 0) { /* the conjugate: v -> conj(v), omega -> -omega */
    z[3 * n] = -z[3 * n];
    for (int i = 0; i < n; i++) vi[i] = -vi[i];
  }
  if ((st = wg_system_set_param(s, ip, z[3 * n + 1], err)) != WG_OK) goto fail;
  wg_deriv_normalise_pair(n, vr, vi);
  h->p = z[3 * n + 1];
  h->omega = z[3 * n];
  memcpy(h->x, zx, (size_t)n * sizeof *zx);
  memcpy(h->vr, vr, (size_t)n * sizeof *vr);
  memcpy(h->vi, vi, (size_t)n * sizeof *vi);
  free(buf);
  free(ipiv);
  {
    wg_err e2;
    wg_err_clear(&e2);
    h->l1 = hopf_l1(s, h, &e2);
  }
  return WG_OK;
fail:
  free(buf);
  free(ipiv);
  {
    wg_err e2;
    wg_system_set_param(s, ip, p_save, &e2);
  }
  return st;
}

/* }====================================================================== */

/* {====================================================================== continuation */

/* Workspace of the continuation: sized once. */
typedef struct eqw {
  int n, N;               /* states, n + 1 */
  double *J, *M, *fp, *r, *tau, *tnew, *y, *yp, *ytry, *bw;
  double *yprev, *tprev;  /* the previous point and its tangent */
  double complex *mu, *muprev;
  lapack_int *ipiv;
  eigws eig;
} eqw;

static void eqw_free(eqw *w) {
  free(w->J);
  free(w->mu);
  free(w->ipiv);
  eigws_free(&w->eig);
}

static wg_status eqw_init(eqw *w, int n, wg_err *err) {
  memset(w, 0, sizeof *w);
  w->n = n, w->N = n + 1;
  size_t N = (size_t)n + 1;
  w->J = malloc(((size_t)n * n + N * N + 11 * N) * sizeof(double));
  w->mu = malloc(2 * (size_t)n * sizeof(double complex));
  w->ipiv = malloc(N * sizeof *w->ipiv);
  if (!w->J || !w->mu || !w->ipiv) {
    eqw_free(w);
    return wg_err_set(err, WG_ENOMEM, "equilibria: out of memory (%d states)", n);
  }
  w->M = w->J + (size_t)n * n;
  double *q = w->M + N * N;
  w->fp = q, q += N;
  w->r = q, q += N;
  w->tau = q, q += N;
  w->tnew = q, q += N;
  w->y = q, q += N;
  w->yp = q, q += N;
  w->ytry = q, q += N;
  w->bw = q, q += N;
  w->yprev = q, q += N;
  w->tprev = q, q += N;
  w->muprev = w->mu + n;
  return eigws_init(&w->eig, n, err);
}

/* J, f_p at y (system parameter set to y[n]) into w->J, w->fp; M = [J f_p; bw^T] factored. */
static wg_status bordered(wg_system *s, int ip, eqw *w, const double *y, const double *bw,
                          int *singular, wg_err *err) {
  int n = w->n, N = w->N;
  wg_status st;
  *singular = 0;
  if ((st = wg_system_set_param(s, ip, y[n], err)) != WG_OK) return st;
  if ((st = jac_at(s, y, w->J, err)) != WG_OK) return st;
  if ((st = wg_system_dfdp(s, 0.0, y, ip, w->fp, err)) != WG_OK) return st;
  for (int j = 0; j < n; j++) {
    for (int i = 0; i < n; i++) w->M[i + (size_t)N * j] = w->J[i + (size_t)n * j];
    w->M[n + (size_t)N * j] = bw[j];
  }
  for (int i = 0; i < n; i++) w->M[i + (size_t)N * n] = w->fp[i];
  w->M[n + (size_t)N * n] = bw[n];
  lapack_int info = LAPACKE_dgetrf_work(COL, N, N, w->M, N, w->ipiv);
  if (info > 0) *singular = (int)info;
  return WG_OK;
}

/* The unit tangent at y (converged) bordered by tprev, into tout; J at y left in w->J. */
static wg_status tangent(wg_system *s, int ip, eqw *w, const double *y, const double *tprev,
                         double *tout, wg_err *err) {
  int n = w->n, N = w->N, sing;
  wg_status st = bordered(s, ip, w, y, tprev, &sing, err);
  if (st != WG_OK) return st;
  char pb[160];
  if (sing)
    return wg_err_set(err, WG_ESINGULAR,
                      "equilibria: singular bordered Jacobian at %s (a branch point?)",
                      pstr(s, pb, sizeof pb));
  memset(tout, 0, (size_t)N * sizeof *tout);
  tout[n] = 1.0;
  LAPACKE_dgetrs_work(COL, 'N', N, 1, w->M, N, w->ipiv, tout, N);
  double nt = nrm2(N, tout);
  if (!(nt > 0) || !isfinite(nt))
    return wg_err_set(err, WG_ENONFINITE, "equilibria: the tangent is not finite at %s",
                      pstr(s, pb, sizeof pb));
  for (int i = 0; i < N; i++) tout[i] /= nt;
  return WG_OK;
}

/* Newton on f(x, p) = 0, bw . y = cval from y (updated). Returns WG_OK with *iters and the
 * contraction rate *theta, or WG_ENOCONV (err set quietly: the caller retries). */
static wg_status correct(wg_system *s, int ip, eqw *w, double *y, const double *bw, double cval,
                         int max_newton, double tol, int *iters, double *theta, wg_err *err) {
  int n = w->n, N = w->N, sing;
  wg_status st;
  double du1 = 0.0, du2 = 0.0, prev = HUGE_VAL;
  *iters = 0;
  *theta = 0.0;
  for (int it = 0; it < max_newton; it++) {
    if ((st = bordered(s, ip, w, y, bw, &sing, err)) != WG_OK) return st;
    if (sing) return wg_err_set(err, WG_ESINGULAR, "singular bordered Jacobian");
    if ((st = wg_system_f(s, 0.0, y, w->r, err)) != WG_OK) return st;
    for (int i = 0; i < n; i++) w->r[i] = -w->r[i];
    w->r[n] = cval - dot(N, bw, y);
    LAPACKE_dgetrs_work(COL, 'N', N, 1, w->M, N, w->ipiv, w->r, N);
    double sc = 0.0, l2 = nrm2(N, w->r);
    for (int i = 0; i < N; i++) {
      y[i] += w->r[i];
      sc = fmax(sc, fabs(w->r[i]) / (1.0 + fabs(y[i])));
    }
    *iters = it + 1;
    if (!isfinite(sc)) return wg_err_set(err, WG_ENONFINITE, "the correction is not finite");
    if (it == 0) du1 = l2;
    if (it == 1) du2 = l2, *theta = du1 > 0 ? du2 / du1 : 0.0;
    if (sc <= tol) {
      if ((st = wg_system_set_param(s, ip, y[n], err)) != WG_OK) return st;
      return WG_OK;
    }
    if (it >= 2 && sc > 2.0 * prev)
      return wg_err_set(err, WG_ENOCONV, "the corrector diverges (step %.3g)", sc);
    prev = sc;
  }
  return wg_err_set(err, WG_ENOCONV, "no convergence in %d corrector iterations", max_newton);
}

typedef struct special {
  double frac;    /* position along the step, for ordering */
  double p, ds, tp;
  int stable;
  wg_label lb;
  double *x;            /* n (storage in the continuation's scratch) */
  double complex *mu;   /* n */
} special;

static int cmp_special(const void *a, const void *b) {
  double x = ((const special *)a)->frac, y = ((const special *)b)->frac;
  return x < y ? -1 : x > y;
}

/* The LP between yprev (tangent tprev) and the point at arclength sig1 (tangent_p g1): Illinois
 * regula falsi on g(sigma) = tau_p. Result in yout (n + 1), *sig at it. */
static wg_status locate_lp(wg_system *s, int ip, eqw *w, const wg_cont_opts *o, double sig1,
                           double g0, double g1, double *yout, double *sig, wg_err *err) {
  int n = w->n, N = w->N, it_n;
  double a = 0.0, b = sig1, ga = g0, gb = g1, th;
  int side = 0;
  double *tt = w->tnew; /* scratch: restored by the caller */
  wg_status st = WG_OK;
  double cbase = dot(N, w->tprev, w->yprev);
  *sig = NAN;
  for (int it = 0; it < 40; it++) {
    double m = b - gb * (b - a) / (gb - ga);
    if (!(m > fmin(a, b) && m < fmax(a, b))) m = 0.5 * (a + b);
    for (int i = 0; i < N; i++) yout[i] = w->yprev[i] + m * w->tprev[i];
    if ((st = correct(s, ip, w, yout, w->tprev, cbase + m, o->max_newton + 4, o->newton_tol,
                      &it_n, &th, err)) != WG_OK)
      return st;
    if ((st = tangent(s, ip, w, yout, w->tprev, tt, err)) != WG_OK) return st;
    double gm = tt[n];
    *sig = m;
    if (fabs(gm) <= 1e-13 || fabs(b - a) <= 1e-15 * (1.0 + fabs(sig1))) return WG_OK;
    if ((gm > 0) == (gb > 0)) {
      b = m, gb = gm;
      if (side == -1) ga *= 0.5;
      side = -1;
    } else {
      a = m, ga = gm;
      if (side == 1) gb *= 0.5;
      side = 1;
    }
  }
  return WG_OK; /* the best estimate after 40 iterations */
}

/* The equilibrium problem run by the continuation iterator (iter.h): the current point y, tau
 * (mu its eigenvalues), the trial ytry, tnew; begin saves the current point as yprev, tprev. */
typedef struct eqprob {
  wg_system *s;
  const wg_cont_opts *o;
  int ip, nuz, maxsp;
  eqw w;
  special *sp;
  wg_hopf *hb;
  int iters;       /* the trial's corrector iterations */
  double dsused;   /* the arclength that reached the trial */
  long newton;     /* corrector iterations of every trial, rejected ones included */
} eqprob;

static void eq_begin(void *ctx) {
  eqprob *q = ctx;
  eqw *w = &q->w;
  memcpy(w->yprev, w->y, (size_t)w->N * sizeof *w->y);
  memcpy(w->tprev, w->tau, (size_t)w->N * sizeof *w->tau);
  memcpy(w->muprev, w->mu, (size_t)w->n * sizeof *w->mu);
}

static wg_status eq_correct(void *ctx, double ds, double *kappa, int *fatal, wg_err *err) {
  eqprob *q = ctx;
  eqw *w = &q->w;
  const wg_cont_opts *o = q->o;
  int n = w->n, N = w->N;
  double cval;
  if (o->natural) {
    double tp = w->tprev[n];
    if (fabs(tp) < 1e-12) {
      *fatal = 1;
      return wg_err_set(err, WG_ENOCONV,
                        "natural-parameter continuation stopped at a fold near %s = %.10g",
                        q->s->pname[q->ip], w->y[n]);
    }
    memset(w->bw, 0, (size_t)N * sizeof *w->bw);
    w->bw[n] = 1.0;
    double sg = tp > 0 ? 1.0 : -1.0;
    cval = w->yprev[n] + sg * ds;
    for (int i = 0; i < N; i++) w->ytry[i] = w->yprev[i] + (ds / fabs(tp)) * w->tprev[i];
  } else {
    memcpy(w->bw, w->tprev, (size_t)N * sizeof *w->bw);
    cval = dot(N, w->tprev, w->yprev) + ds;
    for (int i = 0; i < N; i++) w->ytry[i] = w->yprev[i] + ds * w->tprev[i];
  }
  int iters = 0;
  wg_status st = correct(q->s, q->ip, w, w->ytry, w->bw, cval, o->max_newton, o->newton_tol,
                         &iters, kappa, err);
  q->iters = iters;
  q->newton += iters;
  q->dsused = ds;
  if (st == WG_OK) st = tangent(q->s, q->ip, w, w->ytry, w->tprev, w->tnew, err);
  if (st == WG_EINTR || st == WG_ECALLBACK) *fatal = 1;
  if (st == WG_OK && o->natural)
    q->dsused = dot(N, w->tprev, w->ytry) - dot(N, w->tprev, w->yprev);
  return st;
}

static void eq_reject(void *ctx) {
  eqprob *q = ctx;
  wg_err e2;
  wg_system_set_param(q->s, q->ip, q->w.yprev[q->w.n], &e2);
}

static double eq_param(void *ctx, int trial) {
  const eqw *w = &((eqprob *)ctx)->w;
  return trial ? w->ytry[w->n] : w->y[w->n];
}

static double eq_period(void *ctx, int trial) {
  (void)ctx, (void)trial;
  return 0.0;
}

/* The trial recomputed at p = bound from the linear interpolation of the step. */
static wg_status eq_bound(void *ctx, double pb_, wg_err *err) {
  eqprob *q = ctx;
  eqw *w = &q->w;
  int n = w->n, N = w->N;
  double t = (pb_ - w->yprev[n]) / (w->ytry[n] - w->yprev[n]);
  for (int i = 0; i < N; i++) w->yp[i] = w->yprev[i] + t * (w->ytry[i] - w->yprev[i]);
  w->yp[n] = pb_;
  memset(w->bw, 0, (size_t)N * sizeof *w->bw);
  w->bw[n] = 1.0;
  int itb;
  double thb;
  wg_status st = correct(q->s, q->ip, w, w->yp, w->bw, pb_, q->o->max_newton + 4,
                         q->o->newton_tol, &itb, &thb, err);
  if (st == WG_OK) st = tangent(q->s, q->ip, w, w->yp, w->tprev, w->tnew, err);
  if (st != WG_OK) return st;
  memcpy(w->ytry, w->yp, (size_t)N * sizeof *w->yp);
  q->iters = itb;
  q->dsused = dot(N, w->tprev, w->ytry) - dot(N, w->tprev, w->yprev);
  return WG_OK;
}

/* The trial's eigenvalues, then LP, HB and UZ between yprev and it (inserted in order). */
static wg_status eq_events(void *ctx, wg_branch *b, wg_label *lab, wg_err *err) {
  eqprob *q = ctx;
  eqw *w = &q->w;
  wg_system *s = q->s;
  const wg_cont_opts *o = q->o;
  int n = w->n, N = w->N, ip = q->ip, nuz = q->nuz, maxsp = q->maxsp;
  special *sp = q->sp;
  wg_hopf *hb = q->hb;
  double dsused = q->dsused;
  wg_err e2;
  wg_status st;
  *lab = WG_LB_NONE;
  /* the new point: eigenvalues (w->J is at ytry after tangent()) */
  if ((st = eig_sorted(&w->eig, w->J, w->mu, err)) != WG_OK) return st;
  memcpy(w->y, w->ytry, (size_t)N * sizeof *w->y);
  memcpy(w->tau, w->tnew, (size_t)N * sizeof *w->tau);
  double complex *munew = w->mu;
  int nsp = 0;
  if (o->detect) {
    /* LP */
    if ((w->tprev[n] > 0) != (w->tau[n] > 0) && w->tprev[n] != 0.0 && !o->natural) {
      special *z = &sp[nsp];
      double sig;
      /* locate_lp uses w->tnew and w->J, w->M as scratch: y's data is already copied */
      wg_err_clear(&e2);
      wg_status sl = locate_lp(s, ip, w, o, dsused, w->tprev[n], w->tau[n], z->x, &sig, &e2);
      if (sl == WG_OK && isfinite(sig)) {
        z->frac = sig / dsused;
        z->p = z->x[n], z->ds = sig, z->tp = 0.0, z->stable = -1, z->lb = WG_LB_LP;
        /* eigenvalues at the LP: w->J is at the LP after the last tangent() */
        if (eig_sorted(&w->eig, w->J, z->mu, &e2) == WG_OK) nsp++;
      }
    }
    /* HB */
    int na0, nc0, na1, nc1;
    count_unstable(n, w->muprev, &na0, &nc0);
    count_unstable(n, munew, &na1, &nc1);
    if (nc0 != nc1 && na1 - na0 == nc1 - nc0 && hb != NULL) {
      /* the critical pair: the Im > 0 eigenvalue of least |Re| at each end */
      double complex la = 0, lb = 0;
      double ba = HUGE_VAL, bb = HUGE_VAL;
      for (int i = 0; i < n; i++) {
        if (cimag(w->muprev[i]) > 0 && fabs(creal(w->muprev[i])) < ba)
          ba = fabs(creal(w->muprev[i])), la = w->muprev[i];
        if (cimag(munew[i]) > 0 && fabs(creal(munew[i])) < bb)
          bb = fabs(creal(munew[i])), lb = munew[i];
      }
      double t = 0.5;
      if ((creal(la) > 0) != (creal(lb) > 0) && creal(la) != creal(lb))
        t = creal(la) / (creal(la) - creal(lb));
      special *z = &sp[nsp];
      for (int i = 0; i < N; i++) z->x[i] = w->yprev[i] + t * (w->y[i] - w->yprev[i]);
      double omg = (1 - t) * cimag(la) + t * cimag(lb);
      wg_err_clear(&e2);
      wg_status sh = wg_hopf_locate(s, ip, z->x, z->x[n], omg, hb, &e2);
      double lo = fmin(w->yprev[n], w->y[n]), hi = fmax(w->yprev[n], w->y[n]),
             sl = 0.5 * (hi - lo) + 1e-12 * (1 + fabs(hi));
      if (sh == WG_OK && hb->p >= lo - sl && hb->p <= hi + sl) {
        memcpy(z->x, hb->x, (size_t)n * sizeof *z->x);
        z->x[n] = hb->p;
        t = (hi > lo) ? (hb->p - w->yprev[n]) / (w->y[n] - w->yprev[n]) : t;
      }
      z->p = z->x[n];
      z->frac = t;
      z->ds = t * dsused;
      z->tp = (1 - t) * w->tprev[n] + t * w->tau[n];
      z->stable = -1;
      z->lb = WG_LB_HB;
      /* eigenvalues at the Hopf point */
      if (wg_system_set_param(s, ip, z->p, &e2) == WG_OK && jac_at(s, z->x, w->J, &e2) == WG_OK &&
          eig_sorted(&w->eig, w->J, z->mu, &e2) == WG_OK)
        nsp++;
    }
    /* UZ */
    for (int u = 0; u < nuz && nsp < maxsp; u++) {
      double pu = o->uz[u], pa = w->yprev[n], pz = w->y[n];
      if (!((pa < pu && pu <= pz) || (pz <= pu && pu < pa))) continue;
      special *z = &sp[nsp];
      double t = (pu - pa) / (pz - pa);
      for (int i = 0; i < N; i++) z->x[i] = w->yprev[i] + t * (w->y[i] - w->yprev[i]);
      int itu;
      if (wg_system_set_param(s, ip, pu, &e2) != WG_OK ||
          wg_equilibrium(s, z->x, 50, 1e-12, &itu, &e2) != WG_OK ||
          jac_at(s, z->x, w->J, &e2) != WG_OK || eig_sorted(&w->eig, w->J, z->mu, &e2) != WG_OK)
        continue;
      z->x[n] = pu;
      z->p = pu, z->frac = t, z->ds = t * dsused;
      z->tp = (1 - t) * w->tprev[n] + t * w->tau[n];
      z->stable = all_stable(n, z->mu);
      z->lb = WG_LB_UZ;
      nsp++;
    }
    /* back to the new point */
    wg_system_set_param(s, ip, w->y[n], &e2);
  }
  qsort(sp, (size_t)nsp, sizeof *sp, cmp_special);
  for (int k = 0; k < nsp; k++)
    if (wg_branch_push(b, sp[k].p, 0.0, sp[k].x, NULL, NULL, sp[k].mu, NAN, sp[k].stable, 0,
                       sp[k].ds, sp[k].tp, sp[k].lb, err) < 0)
      return WG_ENOMEM;
  return WG_OK;
}

static wg_status eq_push(void *ctx, wg_branch *b, wg_label lab, wg_err *err) {
  eqprob *q = ctx;
  eqw *w = &q->w;
  int n = w->n;
  if (wg_branch_push(b, w->y[n], 0.0, w->y, NULL, NULL, w->mu, NAN, all_stable(n, w->mu),
                     q->iters, q->dsused, w->tau[n], lab, err) < 0)
    return WG_ENOMEM;
  return WG_OK;
}

static void eq_advance(void *ctx) { (void)ctx; /* the trial is y already (eq_events) */ }

wg_status wg_cont_equilibria(wg_system *s, const double *x0, const wg_cont_opts *o,
                             wg_branch **out, wg_err *err) {
  if (out) *out = NULL;
  if (s == NULL || x0 == NULL || o == NULL || out == NULL)
    return wg_err_set(err, WG_EARG, "equilibria: NULL system, start, options or result");
  int n = s->nx, N = n + 1, ip = o->ip;
  if (ip < 0 || ip >= s->np)
    return wg_err_set(err, WG_ERANGE, "equilibria: parameter index %d outside [0, %d) of %s",
                      ip, s->np, s->name);
  const char *pn = s->pname[ip];
  double p0 = s->p[ip];
  wg_status st = wg_cont_par_check(o, 0, "equilibria", err);
  if (st != WG_OK) return st;
  if (!(p0 >= o->pmin && p0 <= o->pmax))
    return wg_err_set(err, WG_EARG, "equilibria: the start %s = %g is outside [%g, %g]", pn, p0,
                      o->pmin, o->pmax);
  for (int i = 0; i < n; i++)
    if (!isfinite(x0[i]))
      return wg_err_set(err, WG_EARG, "equilibria: the start x0[%d] = %g is not finite", i + 1,
                        x0[i]);

  eqprob q;
  memset(&q, 0, sizeof q);
  q.s = s, q.o = o, q.ip = ip;
  eqw *wp = &q.w;
  st = eqw_init(wp, n, err);
  if (st != WG_OK) return st;
  int nuz = o->nuz > 0 ? o->nuz : 0, maxsp = 4 + nuz;
  q.nuz = nuz, q.maxsp = maxsp;
  special *sp = q.sp = calloc((size_t)maxsp, sizeof *sp);
  double *spx = malloc((size_t)maxsp * (size_t)N * sizeof *spx);
  double complex *spmu = malloc((size_t)maxsp * (size_t)n * sizeof *spmu);
  wg_hopf *hb = q.hb = n >= 2 ? wg_hopf_new(n, err) : NULL;
  wg_branch *b = wg_branch_new(WG_BRANCH_EQ, n, pn, err);
  if (!sp || !spx || !spmu || (n >= 2 && !hb) || !b) {
    st = (err && err->status != WG_OK) ? err->status : WG_ENOMEM;
    if (st == WG_ENOMEM) wg_err_set(err, st, "equilibria: out of memory");
    goto cleanup;
  }
  for (int k = 0; k < maxsp; k++) sp[k].x = spx + (size_t)k * N, sp[k].mu = spmu + (size_t)k * n;
  long nfev0 = s->nfev;
  char why[WG_ERR_MSGLEN];
  wg_err e2;

  /* the first point */
  int it0 = 0;
  memcpy(wp->y, x0, (size_t)n * sizeof *wp->y);
  wp->y[n] = p0;
  if ((st = wg_equilibrium(s, wp->y, 50, fmin(o->newton_tol, 1e-10), &it0, err)) != WG_OK) {
    snprintf(why, sizeof why, "%s", err ? err->msg : "");
    st = wg_err_set(err, st, "equilibria: the start at %s = %.10g: %s", pn, p0, why);
    goto cleanup;
  }
  memset(wp->tprev, 0, (size_t)N * sizeof *wp->tprev);
  wp->tprev[n] = (double)o->dir;
  if ((st = tangent(s, ip, wp, wp->y, wp->tprev, wp->tau, err)) != WG_OK) goto cleanup;
  if ((st = eig_sorted(&wp->eig, wp->J, wp->mu, err)) != WG_OK) goto cleanup;
  b->newton_iterations += it0;
  if (wg_branch_push(b, p0, 0.0, wp->y, NULL, NULL, wp->mu, NAN, all_stable(n, wp->mu), it0, 0.0,
                     wp->tau[n], WG_LB_EP, err) < 0) {
    st = WG_ENOMEM;
    goto cleanup;
  }

  /* the branch, by the iterator */
  wg_cont_problem pb = {.ctx = &q, .begin = eq_begin, .correct = eq_correct,
                        .reject = eq_reject, .param = eq_param, .period = eq_period,
                        .bound = eq_bound, .events = eq_events, .push = eq_push,
                        .advance = eq_advance, .label_last_ep = 1};
  wg_cont_par par;
  wg_cont_par_from_opts(o, &par);
  st = wg_cont_iterate(&pb, &par, b, err);
  b->newton_iterations += q.newton;
  if (st != WG_OK) goto cleanup;
  /* leave the system at the last converged point */
  wg_system_set_param(s, ip, b->p[b->n - 1], &e2);
  b->rhs_evals = s->nfev - nfev0;
  *out = b;
  b = NULL;
  st = WG_OK;
cleanup:
  if (st != WG_OK) {
    wg_system_set_param(s, ip, p0, &e2);
  }
  wg_branch_free(b);
  wg_hopf_free(hb);
  free(sp);
  free(spx);
  free(spmu);
  eqw_free(wp);
  return st;
}

/* }====================================================================== */
