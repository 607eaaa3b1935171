/* Incremental numerical continuation (INC) of periodic orbits: Dimitriadis 2008 (Dimitriadis 2008)
 * Sec. III, Eqs. 22-46, and the scaled parameter of Sec. VI.B.
 *
 * The equations as read here (the extracted text is garbled; rebuilt from the context and
 * from first principles, and stated so that every step can be checked).
 *
 *   Time is scaled by the period, tau = t / T in [0, 1], so x' = dx/dtau = T f(x; mu) (Eq. 4).
 *   A periodic solution x0(tau) with period T0 at mu0 is known (Eq. 22). A small change Delta mu
 *   gives x = x0 + Delta x, T = T0 + Delta T (Eq. 23); substituting (Eq. 24), expanding f to
 *   first order about (x0, mu0) (Eq. 25) with
 *       A = df/dx, B = df/dmu, C = f(x0; mu0)                                    (Eq. 26)
 *   and dropping the products Delta T Delta x, Delta T Delta mu, gives the linear periodic
 *   problem
 *       Delta x' = T0 A Delta x + T0 B Delta mu + C Delta T,                        (Eq. 27)
 *       Delta x(0) = Delta x(1)                                                     (Eq. 28)
 *   (n equations, n + 1 unknowns Delta x_0, Delta T for a given Delta mu).
 *
 *   Discretisation. The orbit is known at m time instances; the derivative is the first-order
 *   forward difference Delta x'_j = (Delta x_{j+1} - Delta x_j) / (tau_{j+1} - tau_j) (Eq. 29)
 *   with tau_j = j / m, so the step is h = 1/m in tau, i.e. T0 / m in time: the time step IS
 *   T / m (Dimitriadis 2008's "I + T0 A_j" carries the 1/m of Eq. 29; the m intervals close the period,
 *   x_m = x_0). Eq. 30 is forward Euler on Eq. 27:
 *       Delta x_{j+1} = (I + h T0 A_j) Delta x_j + h (T0 B_j Delta mu + C_j Delta T).  (Eq. 30)
 *   Unrolled from j = 0 (Eq. 31) it is
 *       Delta x_{j+1} = P_j Delta x_0 + Q_j Delta T + R_j Delta mu                     (Eq. 33)
 *   with the ordered products (later factors on the left)
 *       P_j = prod_{i=0}^{j} (I + h T0 A_{j-i}),
 *       Q_j = sum_{i=0}^{j-1} [prod_{k=0}^{j-i-1} (I + h T0 A_{j-k})] h C_i + h C_j,    (Eq. 32)
 *       R_j = the same with h T0 B_i in place of h C_i,
 *   computed here by the recursions P_j = M_j P_{j-1}, Q_j = M_j Q_{j-1} + h C_j,
 *   R_j = M_j R_{j-1} + h T0 B_j, M_j = I + h T0 A_j, from P_{-1} = I, Q_{-1} = R_{-1} = 0.
 *   For j = m - 1 (Eq. 34) and periodicity Delta x_m = Delta x_0 (Eq. 28):
 *       (I - P_{m-1}) Delta x_0 - Q_{m-1} Delta T = R_{m-1} Delta mu.                (Eq. 35)
 *   Phase: the Poincare condition (Delta x_0)^T x0'(0) = 0 (Eq. 36), x0'(0) = T0 C_0:
 *       T0 C_0^T Delta x_0 = 0,                                                       (Eq. 37)
 *   closing the natural INC system
 *       [ I - P_{m-1}   -Q_{m-1} ] [Delta x_0]   [ R_{m-1} Delta mu ]
 *       [ T0 C_0^T         0     ] [Delta T  ] = [        0         ]                (Eq. 38)
 *   (the phase row is used normalised, C_0^T / |C_0|, which is the same condition).
 *   Algorithm (Sec. III, steps 1-4): from the sampled orbit, at every step compute A_j, B_j,
 *   C_j on the current points, solve Eq. 38, move every point by Delta x_j from Eq. 30, and
 *   set mu += Delta mu, T += Delta T. No Newton iteration: each point is only as exact as the
 *   linearisation, and errors accumulate along the branch (O(Delta mu) from the truncated Taylor
 *   series, O(1/m) from the forward differences: Sec. VI.B, "accurate to O(Delta tau)").
 *
 *   Pseudo-arclength (Sec. III.A, Eq. 39): Delta mu joins the unknowns and the arclength row
 *       (dx_0/ds)^T Delta x_0 + (dT/ds) Delta T + (dmu/ds) Delta mu = Delta s
 *   (Eq. 14 with the increments) closes
 *       [ I - P   -Q   -R    ] [Delta x_0]   [   0     ]
 *       [ T0 C_0^T  0    0    ] [Delta T  ] = [   0     ]                              (Eq. 39)
 *       [ dx_0/ds^T dT/ds dmu/ds ] [Delta mu ]   [ Delta s ]
 *   The new direction is (Delta x_0, Delta T, Delta mu) / Delta s (Eq. 40), rescaled to unit
 *   length (Eq. 17). The first direction is the solution of Eq. 38 for Delta mu = 1, (v, v_T,
 *   1), normalised, with the sign of o->dir. The norm is the plain Euclidean one in
 *   (x_0, T, mu) as in Dimitriadis 2008: the parameter's scale below is what weights it.
 *
 *   Scaled parameter (Sec. VI.B): Eq. 27 is only valid for small increments, "therefore mu
 *   cannot be chosen to be the airspeed ... mu can be chosen as a scaled airspeed mu = V / r,
 *   where r is a scale factor" (r = 100 for the GTA, with a constant Delta s = 8 and
 *   m = 501 ... 10001). Here lambda = p / r: B = df/dlambda = r df/dp, Delta p = r Delta lambda,
 *   ds and the arclength are in lambda. For natural steps this only changes the unit of ds (the
 *   linearisation error depends on Delta p, not on its name); in pseudo-arclength it sets the
 *   weight of the parameter against the states and the period in the arclength, i.e. how an
 *   arclength step is shared between moving p and moving the orbit.
 *
 *   Stability (Sec. III.B). Poincare's condition (Eq. 20) with div f = trace A (Eq. 21):
 *       sum_j trace A_j < 0,                                                          (Eq. 41)
 *   reported as (T / m) sum_j trace A_j, the Riemann sum of the integral of div f over the
 *   period (which equals log |det M| for the exact monodromy matrix M). Eqs. 42-45: a
 *   perturbation eps of x_0 (with Delta T = Delta mu = 0) is mapped by Eq. 44 to P_{m-1} eps
 *   after one period; the orbit is taken as stable when
 *       eps^T P^T P eps < eps^T eps,  eps = 0.1 x_0                                   (Eq. 45)
 *   (reported as growth = |P eps| / |eps|). Eq. 46 calls the monodromy matrix of the discrete
 *   representation "exp(...sum A_i...)"; the only discrete monodromy matrix consistent with
 *   Eqs. 30-34 is P_{m-1} itself, the Euler product of the transition matrices (exp of the
 *   sum is exact only when the A_j commute), so the multipliers are the eigenvalues of
 *   P_{m-1} (LAPACK dgeev), sorted by decreasing modulus. The trivial multiplier (the one
 *   nearest +1) measures the discretisation error: mu_err = |mu_triv - 1| = O(1/m). The point
 *   is stable (1) when every other multiplier has modulus below 1, unstable (0) otherwise,
 *   undecided (-1) when mu_err > io->mu_err_max or when the largest other |mu| is within mu_err
 *   of 1. The Euler product's trivial multiplier is poor: for a cycle that turns once, its
 *   error is about (2 pi)^2 / (2 m) from the rotation alone (11/m to 13/m measured on the Hopf
 *   normal form), hence the default mu_err_max = 0.25 (m >~ 80) rather than shooting's 1e-3.
 *   P is also forward Euler's transition matrix: a mode with |h T lambda| > 2 (stiff states,
 *   m < T |lambda| / 2) makes it blow up, so m must resolve the fastest decay rate too.
 *
 * Storage: the m points and the A_j, B_j, C_j of the current orbit, m (nx^2 + 3 nx) doubles,
 * allocated once; a step costs m Jacobians, m df/dp, m f and m matrix products (BLAS dgemm).
 */
#include <cblas.h>
#include <lapacke.h>
#include <complex.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "wagner/cont.h"
#include "wagner/mat.h"
#include "iter.h"

void wg_inc_opts_default(wg_inc_opts *io) {
  if (!io) return;
  memset(io, 0, sizeof *io);
  io->r = 1.0;
  io->mu_err_max = 0.25;
  io->monitor = NULL;
  io->monitor_ud = NULL;
}

/* ---- workspace -------------------------------------------------------------------------- */

typedef struct inc_ws {
  int nx, m;
  double *X;      /* m * nx points */
  double *A;      /* m * nx * nx Jacobians */
  double *B;      /* m * nx df/dlambda */
  double *C;      /* m * nx f */
  double *P, *Pt; /* nx * nx product and scratch */
  double *Q, *R, *v; /* nx each */
  double *K, *rhs; /* (nx + 2)^2, nx + 2: the INC system */
  lapack_int *ipiv;
  double *tan;    /* nx + 2: (dx0/ds, dT/ds, dlambda/ds) */
  double *d;      /* nx: the running increment Delta x_j */
  double *xmax, *xmin;
  double complex *mu;
  double trsum;   /* sum_j trace A_j */
} inc_ws;

static void ws_free(inc_ws *w) {
  free(w->X);
  free(w->A);
  free(w->B);
  free(w->C);
  free(w->P);
  free(w->Pt);
  free(w->Q);
  free(w->R);
  free(w->v);
  free(w->K);
  free(w->ipiv);
  free(w->rhs);
  free(w->tan);
  free(w->d);
  free(w->xmax);
  free(w->xmin);
  free(w->mu);
}

static wg_status ws_alloc(inc_ws *w, int nx, int m, wg_err *err) {
  memset(w, 0, sizeof *w);
  w->nx = nx, w->m = m;
  size_t n = (size_t)nx, M = (size_t)m, n2 = n + 2;
  if (M > SIZE_MAX / sizeof(double) / (n * n + 3 * n))
    return wg_err_set(err, WG_ENOMEM, "INC: m = %d points of %d states is too large", m, nx);
  w->X = malloc(M * n * sizeof(double));
  w->A = malloc(M * n * n * sizeof(double));
  w->B = malloc(M * n * sizeof(double));
  w->C = malloc(M * n * sizeof(double));
  w->P = malloc(n * n * sizeof(double));
  w->Pt = malloc(n * n * sizeof(double));
  w->Q = malloc(n * sizeof(double));
  w->R = malloc(n * sizeof(double));
  w->v = malloc(n * sizeof(double));
  w->K = malloc(n2 * n2 * sizeof(double));
  w->rhs = malloc(n2 * sizeof(double));
  w->ipiv = malloc(n2 * sizeof(lapack_int));
  w->tan = malloc(n2 * sizeof(double));
  w->d = malloc(n * sizeof(double));
  w->xmax = malloc(n * sizeof(double));
  w->xmin = malloc(n * sizeof(double));
  w->mu = malloc(n * sizeof(double complex));
  if (!w->X || !w->A || !w->B || !w->C || !w->P || !w->Pt || !w->Q || !w->R || !w->v || !w->K ||
      !w->ipiv || !w->rhs || !w->tan || !w->d || !w->xmax || !w->xmin || !w->mu) {
    ws_free(w);
    return wg_err_set(err, WG_ENOMEM,
                      "INC: out of memory for m = %d points of %d states (%.3g MB)", m, nx,
                      (double)(M * (n * n + 3 * n)) * 8e-6);
  }
  return WG_OK;
}

/* ---- the products of Eqs. 31-33 on the current orbit ------------------------------------ */

/* A_j, B_j (= r df/dp), C_j at every point, and P_{m-1}, Q_{m-1}, R_{m-1}, sum trace A_j. */
static wg_status products(wg_system *s, inc_ws *w, int ip, double r, double T, wg_err *err) {
  int nx = w->nx, m = w->m;
  size_t n = (size_t)nx;
  double h = 1.0 / m;
  wg_status st;
  memset(w->P, 0, n * n * sizeof(double));
  for (int i = 0; i < nx; i++) w->P[i + n * i] = 1.0;
  memset(w->Q, 0, n * sizeof(double));
  memset(w->R, 0, n * sizeof(double));
  w->trsum = 0.0;
  for (int j = 0; j < m; j++) {
    const double *xj = w->X + (size_t)j * n;
    double *Aj = w->A + (size_t)j * n * n, *Bj = w->B + (size_t)j * n, *Cj = w->C + (size_t)j * n;
    double tj = T * j * h;
    if ((st = wg_system_jac(s, tj, xj, Aj, err)) != WG_OK) return st;
    if ((st = wg_system_f(s, tj, xj, Cj, err)) != WG_OK) return st;
    if ((st = wg_system_dfdp(s, tj, xj, ip, Bj, err)) != WG_OK) return st;
    if (!wg_all_finite(Aj, n * n) || !wg_all_finite(Bj, n))
      return wg_err_set(err, WG_ENONFINITE,
                        "INC: the Jacobian or df/d%s is not finite at orbit point %d", s->pname[ip],
                        j);
    for (int i = 0; i < nx; i++) {
      Bj[i] *= r;
      w->trsum += Aj[i + n * i];
    }
    /* M_j = I + h T A_j applied to P, Q, R: X <- X + h T A_j X */
    double hT = h * T;
    memcpy(w->Pt, w->P, n * n * sizeof(double));
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, nx, nx, nx, hT, Aj, nx, w->Pt, nx, 1.0,
                w->P, nx);
    memcpy(w->v, w->Q, n * sizeof(double));
    cblas_dgemv(CblasColMajor, CblasNoTrans, nx, nx, hT, Aj, nx, w->v, 1, 1.0, w->Q, 1);
    memcpy(w->v, w->R, n * sizeof(double));
    cblas_dgemv(CblasColMajor, CblasNoTrans, nx, nx, hT, Aj, nx, w->v, 1, 1.0, w->R, 1);
    for (int i = 0; i < nx; i++) {
      w->Q[i] += h * Cj[i];
      w->R[i] += hT * Bj[i];
    }
  }
  if (!wg_all_finite(w->P, n * n))
    return wg_err_set(err, WG_ENONFINITE, "INC: the product P of Eq. 32 overflowed (T = %g, m = %d)",
                      T, m);
  return WG_OK;
}

/* Multipliers (eigenvalues of P, by decreasing modulus), mu_err, stability; growth (Eq. 45). */
static wg_status multipliers(inc_ws *w, double mu_err_max, double *mu_err, int *stable,
                             double *growth, wg_err *err) {
  int nx = w->nx;
  size_t n = (size_t)nx;
  wg_mat Pm, wm;
  wg_mat_init(&Pm, nx, nx, WG_REAL, w->P);
  wg_mat_init(&wm, nx, 1, WG_COMPLEX, w->mu);
  wg_status st = wg_la_eig(&wm, NULL, NULL, &Pm, err);
  if (st != WG_OK) return st;
  /* insertion sort by decreasing modulus (nx is small) */
  for (int i = 1; i < nx; i++) {
    double complex z = w->mu[i];
    int k = i - 1;
    while (k >= 0 && cabs(w->mu[k]) < cabs(z)) {
      w->mu[k + 1] = w->mu[k];
      k--;
    }
    w->mu[k + 1] = z;
  }
  int itriv = 0;
  for (int i = 1; i < nx; i++)
    if (cabs(w->mu[i] - 1.0) < cabs(w->mu[itriv] - 1.0)) itriv = i;
  *mu_err = cabs(w->mu[itriv] - 1.0);
  double big = 0.0;
  for (int i = 0; i < nx; i++)
    if (i != itriv) big = fmax(big, cabs(w->mu[i]));
  if (nx == 1) big = 0.0;
  if (*mu_err > mu_err_max || fabs(big - 1.0) <= *mu_err)
    *stable = -1;
  else
    *stable = big < 1.0;
  /* Eq. 45 with eps = 0.1 x_0 (ones when x_0 = 0) */
  double e2 = 0.0, g2 = 0.0;
  for (int i = 0; i < nx; i++) {
    w->v[i] = 0.1 * w->X[i];
    e2 += w->v[i] * w->v[i];
  }
  if (!(e2 > 0.0)) {
    for (int i = 0; i < nx; i++) w->v[i] = 1.0;
    e2 = (double)nx;
  }
  for (int i = 0; i < nx; i++) {
    double y = 0.0;
    for (int k = 0; k < nx; k++) y += w->P[i + n * k] * w->v[k];
    g2 += y * y;
  }
  *growth = sqrt(g2 / e2);
  return WG_OK;
}

/* Solves the INC system: natural (Eq. 38, Delta lambda = dl given) or pseudo-arclength
 * (Eq. 39, step ds along w->tan). Result in rhs: Delta x_0 (nx), Delta T, [Delta lambda]. */
static wg_status solve(inc_ws *w, int natural, double dl, double ds, double T, wg_err *err) {
  int nx = w->nx, N = natural ? nx + 1 : nx + 2;
  size_t n = (size_t)nx, ld = (size_t)N;
  double *K = w->K, *rhs = w->rhs;
  memset(K, 0, ld * ld * sizeof(double));
  for (int j = 0; j < nx; j++)
    for (int i = 0; i < nx; i++) K[i + ld * j] = (i == j) - w->P[i + n * j];
  double c = 0.0;
  for (int i = 0; i < nx; i++) c += w->C[i] * w->C[i];
  c = sqrt(c);
  if (!(c > 0.0))
    return wg_err_set(err, WG_ESINGULAR,
                      "INC: f(x_0) = 0: the orbit's start is an equilibrium, no phase condition");
  for (int i = 0; i < nx; i++) {
    K[i + ld * (size_t)nx] = -w->Q[i];
    K[(size_t)nx + ld * i] = w->C[i] / c; /* Eq. 37, normalised */
  }
  if (natural) {
    for (int i = 0; i < nx; i++) rhs[i] = w->R[i] * dl;
    rhs[nx] = 0.0;
  } else {
    for (int i = 0; i < nx; i++) {
      K[i + ld * (n + 1)] = -w->R[i];
      K[(n + 1) + ld * i] = w->tan[i];
      rhs[i] = 0.0;
    }
    K[(n + 1) + ld * n] = w->tan[nx];
    K[(n + 1) + ld * (n + 1)] = w->tan[nx + 1];
    rhs[nx] = 0.0;
    rhs[nx + 1] = ds;
  }
  lapack_int info = LAPACKE_dgesv_work(LAPACK_COL_MAJOR, N, 1, K, N, w->ipiv, rhs, N);
  if (info < 0)
    return wg_err_set(err, WG_ELAPACK, "LAPACKE_dgesv_work: argument %d had an illegal value",
                      (int)-info);
  if (info > 0)
    return wg_err_set(err, WG_ESINGULAR,
                      "INC: the %s system (Eq. %s) is singular (zero pivot %d) at T = %g",
                      natural ? "natural" : "pseudo-arclength", natural ? "38" : "39", (int)info,
                      T);
  if (!wg_all_finite(rhs, (size_t)N))
    return wg_err_set(err, WG_ENONFINITE, "INC: the increments are not finite (a fold of the "
                      "natural continuation?) at T = %g", T);
  return WG_OK;
}

/* Moves every point by Delta x_j of Eq. 30 (A, B, C of the old orbit). */
static void advance(inc_ws *w, double T, double dT, double dl) {
  int nx = w->nx, m = w->m;
  size_t n = (size_t)nx;
  double h = 1.0 / m, hT = h * T;
  memcpy(w->d, w->rhs, n * sizeof(double));
  for (int j = 0; j < m; j++) {
    double *xj = w->X + (size_t)j * n;
    const double *Aj = w->A + (size_t)j * n * n, *Bj = w->B + (size_t)j * n,
                 *Cj = w->C + (size_t)j * n;
    for (int i = 0; i < nx; i++) {
      xj[i] += w->d[i];
      w->v[i] = w->d[i];
    }
    cblas_dgemv(CblasColMajor, CblasNoTrans, nx, nx, hT, Aj, nx, w->v, 1, 1.0, w->d, 1);
    for (int i = 0; i < nx; i++) w->d[i] += hT * Bj[i] * dl + h * Cj[i] * dT;
  }
}

static void extremes(inc_ws *w) {
  int nx = w->nx;
  for (int i = 0; i < nx; i++) w->xmax[i] = w->xmin[i] = w->X[i];
  for (int j = 1; j < w->m; j++)
    for (int i = 0; i < nx; i++) {
      double v = w->X[(size_t)j * (size_t)nx + (size_t)i];
      if (v > w->xmax[i]) w->xmax[i] = v;
      if (v < w->xmin[i]) w->xmin[i] = v;
    }
}

/* ---- the continuation ------------------------------------------------------------------- */

static wg_status check_common(const wg_system *s, int m, double T0, const wg_inc_opts *io,
                              const wg_cont_opts *o, wg_err *err) {
  if (!s) return wg_err_set(err, WG_EARG, "INC: the system is NULL");
  if (m < 3) return wg_err_set(err, WG_EARG, "INC: m = %d points per period, need m >= 3", m);
  if (!(T0 > 0.0) || !isfinite(T0))
    return wg_err_set(err, WG_EARG, "INC: the period T0 = %g must be positive and finite", T0);
  if (o->ip < 0 || o->ip >= s->np)
    return wg_err_set(err, WG_EARG, "INC: parameter index ip = %d outside [0, %d)", o->ip, s->np);
  if (!(io->r > 0.0) || !isfinite(io->r))
    return wg_err_set(err, WG_EARG, "INC: the parameter scale r = %g must be positive", io->r);
  wg_status st = wg_cont_par_check(o, 1, "INC", err);
  if (st != WG_OK) return st;
  if (!(io->mu_err_max > 0.0))
    return wg_err_set(err, WG_EARG, "INC: mu_err_max = %g must be positive", io->mu_err_max);
  return WG_OK;
}

/* Pushes the current point (pass 1 must have run on it). */
static wg_status push_point(wg_branch *b, inc_ws *w, wg_system *s, const wg_inc_opts *io,
                            double p, double T, double ds, double tp, wg_label lb, int *stable,
                            wg_err *err) {
  double mu_err, growth;
  wg_status st = multipliers(w, io->mu_err_max, &mu_err, stable, &growth, err);
  if (st != WG_OK) return st;
  extremes(w);
  long k = wg_branch_push(b, p, T, w->X, w->xmax, w->xmin, w->mu, mu_err, *stable, 0, ds, tp,
                          lb, err);
  if (k < 0) return err ? err->status : WG_ENOMEM;
  if (io->monitor) {
    wg_inc_info info;
    info.k = k, info.p = p, info.T = T, info.m = w->m, info.orbit = w->X;
    info.div_integral = T / w->m * w->trsum;
    info.growth = growth;
    (void)s;
    io->monitor(io->monitor_ud, &info);
  }
  return WG_OK;
}

/* Label for a change of stability between two points: PD (a real multiplier near -1 left the
 * unit circle or came in), NS (a complex pair), else none. */
static wg_label stability_label(const inc_ws *w) {
  /* the nontrivial multiplier nearest the unit circle decides */
  int best = -1, itriv = 0;
  for (int i = 1; i < w->nx; i++)
    if (cabs(w->mu[i] - 1.0) < cabs(w->mu[itriv] - 1.0)) itriv = i;
  for (int i = 0; i < w->nx; i++) {
    if (i == itriv) continue;
    if (best < 0 || fabs(cabs(w->mu[i]) - 1.0) < fabs(cabs(w->mu[best]) - 1.0)) best = i;
  }
  if (best < 0) return WG_LB_NONE;
  double complex z = w->mu[best];
  if (fabs(cimag(z)) > 1e-8 * cabs(z)) return WG_LB_NS;
  if (creal(z) < 0.0) return WG_LB_PD;
  return WG_LB_NONE; /* real positive: a fold (LP, marked from dlambda/ds) or a branch point */
}

/* The INC problem run by the continuation iterator (iter.h). One INC step is one linear solve
 * that moves the orbit in place (no corrector iterations, nothing to reject: every failure
 * ends the branch), with a constant step; a step that would pass a bound is redone as a
 * natural step landing on it (also when it would stop short of the bound by rounding, 1e-9 of
 * the step), and the branch ends there. */
typedef struct incprob {
  wg_system *s;
  inc_ws *w;
  const wg_inc_opts *io;
  const wg_cont_opts *o;
  int ip, natural, stable, prev_stable, last, up;
  double r, T, lam, p, dl, prev_dl;
  wg_err e; /* the error that ended the branch */
} incprob;

static wg_status inc_correct(void *ctx, double ds, double *kappa, int *fatal, wg_err *err) {
  incprob *q = ctx;
  inc_ws *wp = q->w;
  const wg_cont_opts *o = q->o;
  wg_system *s = q->s;
  int nx = s->nx, ip = q->ip;
  double r = q->r, lam = q->lam, T = q->T;
  wg_status fail;
  *kappa = 0, *fatal = 1;
  int last = 0;
  double dl, dT;
  wg_err_clear(&q->e);
  if (q->natural) {
    dl = o->dir * ds;
    if ((fail = solve(wp, 1, dl, 0.0, T, &q->e)) != WG_OK) goto fail;
  } else {
    if ((fail = solve(wp, 0, 0.0, ds, T, &q->e)) != WG_OK) goto fail;
    dl = wp->rhs[nx + 1];
  }
  double pn = r * (lam + dl), slack = 1e-9 * r * fabs(dl);
  if (pn > o->pmax - slack || pn < o->pmin + slack) {
    int up = pn > o->pmax - slack;
    double pb = up ? o->pmax : o->pmin;
    dl = pb / r - lam;
    if ((fail = solve(wp, 1, dl, 0.0, T, &q->e)) != WG_OK) goto fail;
    last = 1, q->up = up;
    pn = pb;
  }
  dT = wp->rhs[nx];
  double stepnorm = dl * dl;
  for (int i = 0; i <= nx; i++) stepnorm += wp->rhs[i] * wp->rhs[i];
  stepnorm = sqrt(stepnorm);
  if (!q->natural && !last) {
    /* Eq. 40 with the rescaling of Eq. 17 */
    for (int i = 0; i <= nx; i++) wp->tan[i] = wp->rhs[i] / stepnorm;
    wp->tan[nx + 1] = dl / stepnorm;
  }
  advance(wp, T, dT, dl);
  T += dT;
  lam += dl;
  double p = last ? pn : r * lam;
  if (last) lam = p / r;
  q->T = T, q->lam = lam, q->p = p, q->dl = dl, q->last = last;
  if (!(T > 0.0)) {
    fail = wg_err_set(&q->e, WG_ERANGE, "INC: the period became %g at %s = %g", T,
                      s->pname[ip], p);
    goto fail;
  }
  if ((fail = wg_system_set_param(s, ip, p, &q->e)) != WG_OK) goto fail;
  if ((fail = products(s, wp, ip, r, T, &q->e)) != WG_OK) goto fail;
  return WG_OK;
fail:
  if (err) *err = q->e;
  return fail;
}

static double inc_param(void *ctx, int trial) {
  (void)trial; /* the orbit moves in place: the trial is the current point once computed */
  return ((incprob *)ctx)->p;
}

static double inc_period(void *ctx, int trial) {
  (void)trial;
  return ((incprob *)ctx)->T;
}

static wg_status inc_bound(void *ctx, double bound, wg_err *err) {
  (void)ctx; /* not reached: inc_correct lands on the bounds itself */
  return wg_err_set(err, WG_ERANGE, "INC: the step passed the bound %g", bound);
}

static wg_status inc_events(void *ctx, wg_branch *b, wg_label *lab, wg_err *err) {
  incprob *q = ctx;
  (void)err;
  *lab = WG_LB_NONE;
  if (q->o->detect && !q->natural && q->prev_dl != 0.0 && q->dl * q->prev_dl < 0.0 && b->n > 1)
    b->label[b->n - 1] = WG_LB_LP; /* the previous point is the extreme of p */
  return WG_OK;
}

static wg_status inc_push(void *ctx, wg_branch *b, wg_label lab, wg_err *err) {
  incprob *q = ctx;
  const wg_cont_opts *o = q->o;
  int nx = q->s->nx;
  (void)lab;
  wg_status st = push_point(b, q->w, q->s, q->io, q->p, q->T, q->natural ? q->dl : o->ds,
                            q->natural ? o->dir : q->w->tan[nx + 1],
                            q->last ? WG_LB_EP : WG_LB_NONE, &q->stable, &q->e);
  if (st != WG_OK) {
    if (err) *err = q->e;
    return st;
  }
  if (o->detect && !q->last && q->stable >= 0 && q->prev_stable >= 0 &&
      q->stable != q->prev_stable && b->label[b->n - 2] != WG_LB_LP)
    b->label[b->n - 1] = stability_label(q->w);
  if (q->stable >= 0) q->prev_stable = q->stable;
  q->prev_dl = q->dl;
  return WG_OK;
}

static int inc_stop(void *ctx, wg_branch *b, char *reason, size_t len) {
  incprob *q = ctx;
  (void)b;
  if (!q->last) return 0;
  snprintf(reason, len, "reached %s = %g", q->up ? "pmax" : "pmin", q->p);
  return 1;
}

static void inc_advance(void *ctx) { (void)ctx; }

wg_status wg_cont_inc_orbit(wg_system *s, int m, const double *X, double T0,
                            const wg_inc_opts *io_in, const wg_cont_opts *o_in, wg_branch **out,
                            wg_err *err) {
  wg_inc_opts iod;
  wg_cont_opts od;
  if (!io_in) wg_inc_opts_default(&iod);
  if (!o_in) wg_cont_opts_default(&od);
  const wg_inc_opts *io = io_in ? io_in : &iod;
  const wg_cont_opts *o = o_in ? o_in : &od;
  if (out) *out = NULL;
  if (!out) return wg_err_set(err, WG_EARG, "INC: out is NULL");
  wg_status st = check_common(s, m, T0, io, o, err);
  if (st != WG_OK) return st;
  if (!X) return wg_err_set(err, WG_EARG, "INC: the orbit is NULL");
  int nx = s->nx, ip = o->ip;
  if (!wg_all_finite(X, (size_t)m * (size_t)nx))
    return wg_err_set(err, WG_EARG, "INC: the orbit's %d points hold a NaN or Inf", m);
  double p = s->p[ip];
  if (!isfinite(p))
    return wg_err_set(err, WG_EARG, "INC: parameter %s = %g is not finite", s->pname[ip], p);

  inc_ws w;
  if ((st = ws_alloc(&w, nx, m, err)) != WG_OK) return st;
  wg_branch *b = wg_branch_new(WG_BRANCH_LCO, nx, s->pname[ip], err);
  if (!b) {
    ws_free(&w);
    return err ? err->status : WG_ENOMEM;
  }
  memcpy(w.X, X, (size_t)m * (size_t)nx * sizeof(double));
  long nfev0 = s->nfev;
  double r = io->r, T = T0;
  double lam = p / r;
  int natural = o->natural != 0, stable = -1, prev_stable = -1;
  wg_err e;
  wg_err_clear(&e);
  wg_status fail = WG_OK;
  snprintf(b->reason, sizeof b->reason, "max_steps = %ld reached", o->max_steps);

  /* the first point: pass 1 on the start orbit, the first direction */
  if ((fail = products(s, &w, ip, r, T, &e)) != WG_OK) goto done;
  if ((fail = push_point(b, &w, s, io, p, T, 0.0, o->dir, WG_LB_EP, &stable, &e)) != WG_OK)
    goto done;
  prev_stable = stable;
  if (!natural) {
    if ((fail = solve(&w, 1, 1.0, 0.0, T, &e)) != WG_OK) goto done;
    double nrm = 1.0;
    for (int i = 0; i <= nx; i++) nrm += w.rhs[i] * w.rhs[i];
    nrm = sqrt(nrm);
    for (int i = 0; i <= nx; i++) w.tan[i] = o->dir * w.rhs[i] / nrm;
    w.tan[nx + 1] = o->dir / nrm;
    b->tangent_p[0] = w.tan[nx + 1];
  }
  if (p >= o->pmax && o->dir > 0) {
    snprintf(b->reason, sizeof b->reason, "the start p = %g is at pmax", p);
    goto done;
  }
  if (p <= o->pmin && o->dir < 0) {
    snprintf(b->reason, sizeof b->reason, "the start p = %g is at pmin", p);
    goto done;
  }

  {
    incprob q = {.s = s, .w = &w, .io = io, .o = o, .ip = ip, .r = r, .T = T, .lam = lam,
                 .p = p, .natural = natural, .stable = stable, .prev_stable = prev_stable,
                 .prev_dl = 0.0};
    wg_err_clear(&q.e);
    wg_cont_problem pb = {.ctx = &q, .correct = inc_correct, .param = inc_param,
                          .period = inc_period, .bound = inc_bound, .events = inc_events,
                          .push = inc_push, .stop = inc_stop, .advance = inc_advance,
                          .label_last_ep = 0};
    wg_cont_par par;
    wg_cont_par_from_opts(o, &par);
    par.fixed_step = 1; /* INC: the constant step of Dimitriadis 2008, Sec. III */
    if ((fail = wg_cont_iterate(&pb, &par, b, &e)) == WG_OK && b->status != WG_OK) {
      fail = b->status;
      if (q.e.status == b->status) e = q.e;
      else wg_err_set(&e, b->status, "INC: %s", b->reason);
    }
  }

done:
  if (fail != WG_OK) {
    b->status = fail;
    snprintf(b->reason, sizeof b->reason, "%s", e.msg);
    if (b->n > 0) b->label[b->n - 1] = WG_LB_EP;
    if (err) *err = e;
  }
  b->rhs_evals += s->nfev - nfev0;
  ws_free(&w);
  if (b->n == 0) {
    wg_branch_free(b);
    return fail != WG_OK ? fail : wg_err_set(err, WG_ENOMEM, "INC: no point was produced");
  }
  *out = b;
  return fail;
}

wg_status wg_cont_inc(wg_system *s, const double *x0, double T0, int m, const wg_inc_opts *io_in,
                      const wg_cont_opts *o_in, wg_branch **out, wg_err *err) {
  wg_inc_opts iod;
  wg_cont_opts od;
  if (!io_in) wg_inc_opts_default(&iod);
  if (!o_in) wg_cont_opts_default(&od);
  const wg_inc_opts *io = io_in ? io_in : &iod;
  const wg_cont_opts *o = o_in ? o_in : &od;
  if (out) *out = NULL;
  if (!out) return wg_err_set(err, WG_EARG, "INC: out is NULL");
  wg_status st = check_common(s, m, T0, io, o, err);
  if (st != WG_OK) return st;
  int nx = s->nx;
  if (!x0 || !wg_all_finite(x0, (size_t)nx))
    return wg_err_set(err, WG_EARG, "INC: x0 is NULL or not finite");

  /* steps 1-2 of Dimitriadis 2008's algorithm: one period of data at t_j = j T0 / m */
  size_t n = (size_t)nx;
  double *X = malloc((size_t)m * n * sizeof(double)), *tout = malloc((size_t)m * sizeof(double));
  wg_traj *tr = wg_traj_new(nx, err);
  wg_ode *ode = NULL;
  if (!X || !tout || !tr) {
    st = wg_err_set(err, WG_ENOMEM, "INC: out of memory sampling the orbit at m = %d points", m);
    goto out;
  }
  for (int j = 1; j < m; j++) tout[j - 1] = T0 * j / m;
  tout[m - 1] = T0;
  wg_ode_opts oo;
  wg_ode_opts_default(&oo);
  oo.method = o->method;
  oo.rtol = o->rtol;
  oo.atol = o->atol;
  oo.tout = tout;
  oo.ntout = m;
  oo.record_events_in_output = 0;
  if ((ode = wg_ode_new(s, &oo, err)) == NULL) {
    st = err ? err->status : WG_ENOMEM;
    goto out;
  }
  if ((st = wg_ode_init(ode, 0.0, x0, err)) != WG_OK) goto out;
  if ((st = wg_ode_advance(ode, T0, tr, err)) != WG_OK) goto out;
  if (tr->n != m) {
    st = wg_err_set(err, WG_ERANGE, "INC: sampling the orbit gave %ld points, expected %d", tr->n,
                    m);
    goto out;
  }
  memcpy(X, x0, n * sizeof(double));
  memcpy(X + n, tr->x, (size_t)(m - 1) * n * sizeof(double));
  {
    /* the orbit must close: |x(T0) - x0| within 0.1 of the orbit's size */
    const double *xe = tr->x + (size_t)(m - 1) * n;
    double gap = 0.0, size = 0.0;
    for (int i = 0; i < nx; i++) {
      double lo = X[i], hi = X[i];
      for (int j = 1; j < m; j++) {
        double v = X[(size_t)j * n + (size_t)i];
        lo = fmin(lo, v), hi = fmax(hi, v);
      }
      size = fmax(size, hi - lo);
      gap = fmax(gap, fabs(xe[i] - x0[i]));
    }
    if (!(gap <= 0.1 * size)) {
      st = wg_err_set(err, WG_EARG,
                      "INC: (x0, T0 = %g) is not close to a periodic orbit: max |x(T0) - x0| = "
                      "%.3g, orbit size %.3g", T0, gap, size);
      goto out;
    }
  }
  st = wg_cont_inc_orbit(s, m, X, T0, io, o, out, err);
  if (*out) (*out)->flows = 1;
out:
  wg_ode_free(ode);
  wg_traj_free(tr);
  free(X);
  free(tout);
  return st;
}
