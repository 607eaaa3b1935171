/* Shooting: the flow map (see shoot.h and the head of shoot.c). */
#include <cblas.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wagner/cont.h"
#include "shoot.h"


/* y = (x, Phi, S): Phi and S stored together as the nx x (nx + 1) matrix [Phi S], so that
 * d[Phi S]/dt = J [Phi S] + [0 df/dp] is one gemm. */
static wg_status aug_f_body(wg_system *a, double t, const double *y, double *dy, wg_err *err) {
  aug_impl *q = a->impl;
  int n = q->nx;
  wg_status st = wg_system_f(q->s, t, y, dy, err);
  if (st != WG_OK) return st;
  if ((st = wg_system_jac(q->s, t, y, q->J, err)) != WG_OK) return st;
  int ncol = q->with_S ? n + 1 : n;
  cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, ncol, n, 1.0, q->J, n, y + n, n,
              0.0, dy + n, n);
  double *dS = dy + n + (size_t)n * n;
  if (q->with_S) {
    if ((st = wg_system_dfdp(q->s, t, y, q->ip, q->dfp, err)) != WG_OK) return st;
    for (int i = 0; i < n; i++) dS[i] += q->dfp[i];
  } else {
    for (int i = 0; i < n; i++) dS[i] = 0.0;
  }
  return WG_OK;
}

/* The user system sees the augmented system's use_modes (its mode array is the user's). */
wg_status wg_sh_aug_f(wg_system *a, double t, const double *y, double *dy, wg_err *err) {
  aug_impl *q = a->impl;
  if (a->nsw <= 0) return aug_f_body(a, t, y, dy, err);
  int saved = q->s->use_modes;
  q->s->use_modes = a->use_modes;
  wg_status st = aug_f_body(a, t, y, dy, err);
  q->s->use_modes = saved;
  return st;
}

/* The user system's switching functions of the x part. */
wg_status wg_sh_aug_sw(wg_system *a, double t, const double *y, double *g, wg_err *err) {
  aug_impl *q = a->impl;
  return wg_system_sw(q->s, t, y, g, err);
}

void wg_sh_aug_free(void *p) {
  aug_impl *q = p;
  if (!q) return;
  free(q->J);
  free(q->dfp);
  free(q);
}

/* ---- flow map ----------------------------------------------------------------------------- */

wg_status wg_sh_set_p(shoot *sh, double p, wg_err *err) {
  if (sh->s->p[sh->ip] == p) return WG_OK;
  return wg_system_set_param(sh->s, sh->ip, p, err);
}

/* The saltation at an event at x (the augmented state y = (x, Phi, S) in place): f- with the
 * modes as they stand, the modes of the functions that switch flipped (ev[k0 .. k1)), f+.
 * Only applied when f jumps. */
static wg_status saltation(shoot *sh, double t, double *y, const wg_ode_event *ev, long k0,
                           long k1, int with_S, wg_err *err) {
  wg_system *s = sh->s;
  int n = sh->nx;
  wg_status st = wg_system_f(s, t, y, sh->fm, err);
  if (st != WG_OK) return st;
  for (long k = k0; k < k1; k++)
    if (ev[k].index >= 0 && ev[k].index < sh->nsw) s->mode[ev[k].index] = -s->mode[ev[k].index];
  if ((st = wg_system_f(s, t, y, sh->fpl, err)) != WG_OK) return st;
  double dn = 0, fn = 0;
  for (int i = 0; i < n; i++) {
    sh->fpl[i] -= sh->fm[i]; /* the jump d = f+ - f- */
    dn += sh->fpl[i] * sh->fpl[i];
    fn += sh->fm[i] * sh->fm[i];
  }
  if (!(dn > 1e-26 * fn)) return WG_OK; /* continuous f: the identity */
  int isw = -1;
  for (long k = k0; k < k1 && isw < 0; k++)
    if (ev[k].index >= 0 && ev[k].index < sh->nsw) isw = ev[k].index;
  if (isw < 0) return WG_OK;
  /* n = dg/dx by central differences (the switching functions see x only) */
  for (int j = 0; j < n; j++) {
    double xj = y[j], h = 1e-7 * fmax(1.0, fabs(xj));
    y[j] = xj + h;
    st = wg_system_sw(s, t, y, sh->gs, err);
    y[j] = xj - h;
    if (st == WG_OK) st = wg_system_sw(s, t, y, sh->gs2, err);
    y[j] = xj;
    if (st != WG_OK) return st;
    sh->nv[j] = (sh->gs[isw] - sh->gs2[isw]) / (2 * h);
  }
  double nf = 0;
  for (int i = 0; i < n; i++) nf += sh->nv[i] * sh->fm[i];
  if (!(fabs(nf) > 1e-12 * sqrt(fn)))
    return wg_err_set(err, WG_ENOCONV,
                      "shooting: a grazing event at t = %.10g (n . f = %.3g): the saltation "
                      "is singular",
                      t, nf);
  /* Phi+ = Phi- + d (n^T Phi-) / nf, the same for S with the dg/dp term */
  double *Phi = y + n;
  int ncol = with_S ? n + 1 : n;
  for (int j = 0; j < ncol; j++) {
    double *c = Phi + (size_t)n * j, a = 0;
    for (int i = 0; i < n; i++) a += sh->nv[i] * c[i];
    if (j == n) { /* dg/dp: nonzero for a channel with a rate term d eta' / U */
      double p = sh->s->p[sh->ip], h = 1e-6 * fmax(1.0, fabs(p));
      if ((st = wg_system_set_param(s, sh->ip, p + h, err)) != WG_OK) return st;
      st = wg_system_sw(s, t, y, sh->gs, err);
      wg_status st2 = wg_system_set_param(s, sh->ip, p - h, err);
      if (st == WG_OK && st2 == WG_OK) st = wg_system_sw(s, t, y, sh->gs2, err);
      st2 = wg_system_set_param(s, sh->ip, p, err);
      if (st != WG_OK) return st;
      if (st2 != WG_OK) return st2;
      a += (sh->gs[isw] - sh->gs2[isw]) / (2 * h);
    }
    a /= nf;
    for (int i = 0; i < n; i++) c[i] += sh->fpl[i] * a;
  }
  sh->saltations++;
  return WG_OK;
}

/* The start of segment j (0 .. m) of a period T: t_j = j T / m, t_0 = 0, t_m = T exactly. */
double wg_sh_seg_time(const shoot *sh, double T, int j) {
  if (j <= 0) return 0.0;
  if (j >= sh->m) return T;
  return T * (double)j / (double)sh->m;
}

/* The output times of the state-only stepper for an integration over [t0, t1]: with samples,
 * those of the grid k T / ns (k = 0 .. ns) in [t_j, t_{j+1}) of segment j (the last segment
 * also takes t = T), so that the segments together give the ns + 1 samples of one period once
 * each; the rest of the array lies past t1 (never reached, no dense output wasted). */
static void set_tout(shoot *sh, double T, int j, int samples, double t1) {
  long ns = sh->ns, m = sh->m, c = 0;
  if (samples) {
    double t0 = wg_sh_seg_time(sh, T, j);
    long k0 = ((long)j * ns + m - 1) / m;
    long k1 = j >= m - 1 ? ns + 1 : ((long)(j + 1) * ns + m - 1) / m;
    for (long k = k0; k < k1; k++) {
      double t = k == ns ? T : T * (double)k / (double)ns;
      sh->tout[c++] = fmin(fmax(t, t0), t1);
    }
  }
  for (; c <= ns; c++) sh->tout[c] = t1 + 1.0 + (double)c;
}

/* The variational flow of a nonsmooth system (see the head of the file) over [t0, t1] from x:
 * the event times from a state-only pass with events on, then the augmented system piece by
 * piece with frozen modes and the saltation at each event. Leaves the augmented end state in
 * sh->ysv. The caller has set the state stepper's tout for [t0, t1]. */
wg_status wg_sh_flow_var_events(shoot *sh, const double *x, double t0, double t1, int with_S,
                                 wg_err *err) {
  wg_system *s = sh->s;
  int n = sh->nx;
  size_t ny = (size_t)n + (size_t)n * n + n;
  wg_traj *te = sh->te;
  te->n = 0, te->nev = 0;
  wg_status st = wg_ode_init(sh->ox, t0, x, err);
  if (st == WG_OK) st = wg_ode_advance(sh->ox, t1, te, err);
  if (st != WG_OK) return st;
  /* the pieces, with the modes synced at x as the pre-pass had them */
  if ((st = wg_system_sync_modes(s, t0, x, err)) != WG_OK) return st;
  int saved = s->use_modes;
  sh->aug->use_modes = 1;
  memset(sh->ysv, 0, ny * sizeof(double));
  memcpy(sh->ysv, x, (size_t)n * sizeof(double));
  for (int i = 0; i < n; i++) sh->ysv[n + i + (size_t)n * i] = 1.0;
  double t = t0;
  long k = 0, nev = te->nev;
  st = wg_ode_init(sh->oa, t0, sh->ysv, err);
  while (st == WG_OK) {
    while (k < nev && te->ev[k].index < 0) k++; /* (no Poincare section here) */
    double tn = k < nev ? te->ev[k].t : t1;
    if (tn > t1) tn = t1;
    if (tn > t && (st = wg_ode_advance(sh->oa, tn, NULL, err)) != WG_OK) break;
    memcpy(sh->ysv, wg_ode_state(sh->oa), ny * sizeof(double));
    if (k >= nev || tn >= t1) break;
    long k1 = k;
    while (k1 < nev && te->ev[k1].t == te->ev[k].t) k1++;
    s->use_modes = 1;
    st = saltation(sh, tn, sh->ysv, te->ev, k, k1, with_S, err);
    s->use_modes = saved;
    if (st != WG_OK) break;
    k = k1;
    t = tn;
    st = wg_ode_init(sh->oa, t, sh->ysv, err);
  }
  sh->aug->use_modes = 0;
  s->use_modes = saved;
  return st;
}

/* One integration over [t0, t1] from x at the system's current p (the caller has set the
 * state stepper's tout). FLOW_X: the state alone into xe, the tout samples and events into tr.
 * FLOW_VAR(_S): with the variational equations; PS (nx x (nx + 1)) gets [Phi S] (S = 0 for
 * FLOW_VAR). */
static wg_status seg_flow(shoot *sh, const double *x, double t0, double t1, int mode,
                          wg_traj *tr, double *xe, double *PS, wg_err *err) {
  int n = sh->nx;
  wg_status st;
  if (mode == FLOW_X) {
    if ((st = wg_ode_init(sh->ox, t0, x, err)) != WG_OK) return st;
    if ((st = wg_ode_advance(sh->ox, t1, tr, err)) != WG_OK) return st;
    memcpy(xe, wg_ode_state(sh->ox), (size_t)n * sizeof(double));
    return WG_OK;
  }
  int with_S = mode == FLOW_VAR_S;
  sh->ai->with_S = with_S;
  size_t ny = (size_t)n + (size_t)n * n + n;
  const double *y;
  if (sh->nsw > 0) {
    if ((st = wg_sh_flow_var_events(sh, x, t0, t1, with_S, err)) != WG_OK) return st;
    y = sh->ysv;
  } else {
    memset(sh->y0, 0, ny * sizeof(double));
    memcpy(sh->y0, x, (size_t)n * sizeof(double));
    for (int i = 0; i < n; i++) sh->y0[n + i + (size_t)n * i] = 1.0;
    if ((st = wg_ode_init(sh->oa, t0, sh->y0, err)) != WG_OK) return st;
    if ((st = wg_ode_advance(sh->oa, t1, NULL, err)) != WG_OK) return st;
    y = wg_ode_state(sh->oa);
  }
  memcpy(xe, y, (size_t)n * sizeof(double));
  memcpy(PS, y + n, (size_t)n * n * sizeof(double));
  if (with_S)
    memcpy(PS + (size_t)n * n, y + n + (size_t)n * n, (size_t)n * sizeof(double));
  else
    memset(PS + (size_t)n * n, 0, (size_t)n * sizeof(double));
  return WG_OK;
}

/* The segments' identity and -I blocks of J (nm x N, zeroed by the caller): -I in block row j,
 * column block j + 1 (mod m). */
static void minus_identity(const shoot *sh, double *J) {
  int n = sh->nx, m = sh->m, nm = sh->nm;
  for (int j = 0; j < m; j++) {
    int jn = (j + 1) % m;
    for (int i = 0; i < n; i++) J[(size_t)j * n + i + (size_t)nm * ((size_t)jn * n + i)] -= 1.0;
  }
}

/* Integrates every segment from its start x_j (u's first nx m entries) over [t_j, t_{j+1}] at
 * u's p. xT (nx m) gets the segment ends phi_j. FLOW_X: the state alone, samples of the whole
 * period (all segments, in order) in tr. FLOW_VAR(_S): with the variational equations; J
 * (nx m x N) gets the block-cyclic Jacobian (single shooting: [Phi - I, f(xT), S]; S = 0 for
 * FLOW_VAR). */
wg_status wg_sh_flow(shoot *sh, const double *u, int mode, wg_traj *tr, double *xT, double *J,
                      wg_err *err) {
  int n = sh->nx, m = sh->m, nm = sh->nm;
  double T = u[sh->iT], p = u[sh->iP];
  if (!(T > 0) || !isfinite(T))
    return wg_err_set(err, WG_ENOCONV, "shooting: period T = %g is not positive", T);
  for (int i = 0; i < nm; i++)
    if (!isfinite(u[i]))
      return wg_err_set(err, WG_ENONFINITE, "shooting: %s is not finite",
                        m > 1 ? "a segment start" : "x0");
  wg_status st = wg_sh_set_p(sh, p, err);
  if (st != WG_OK) return st;
  if (tr) tr->n = 0, tr->nev = 0;
  sh->flows++;
  if (mode != FLOW_X) memset(J, 0, (size_t)nm * sh->N * sizeof(double));
  for (int j = 0; j < m; j++) {
    double t0 = wg_sh_seg_time(sh, T, j), t1 = wg_sh_seg_time(sh, T, j + 1);
    set_tout(sh, T, j, mode == FLOW_X && tr != NULL, t1);
    double *xe = xT + (size_t)j * n;
    if ((st = seg_flow(sh, u + (size_t)j * n, t0, t1, mode, tr, xe, sh->PS, err)) != WG_OK)
      return st;
    if (mode == FLOW_X) continue;
    /* block row j: Phi_j in column block j, f(phi_j) / m, S_j */
    for (int c = 0; c < n; c++)
      memcpy(J + (size_t)j * n + (size_t)nm * ((size_t)j * n + c), sh->PS + (size_t)n * c,
             (size_t)n * sizeof(double));
    /* dphi_j/dT = f(phi_j-) / m: with the modes of the segment's last piece for a nonsmooth
     * system */
    double *fc = J + (size_t)j * n + (size_t)nm * nm;
    int um = sh->s->use_modes;
    if (sh->nsw > 0) sh->s->use_modes = 1;
    st = wg_system_f(sh->s, t1, xe, fc, err);
    sh->s->use_modes = um;
    if (st != WG_OK) return st;
    if (m > 1)
      for (int i = 0; i < n; i++) fc[i] /= (double)m;
    memcpy(J + (size_t)j * n + (size_t)nm * (nm + 1), sh->PS + (size_t)n * n,
           (size_t)n * sizeof(double));
  }
  if (mode != FLOW_X) minus_identity(sh, J);
  return WG_OK;
}

/* Forward differences of the flow map (Eq. 11) into J, segment by segment (a perturbation of
 * x_j moves phi_j only); xT holds the base flow's segment ends at u. */
wg_status wg_sh_flow_fd(shoot *sh, const double *u, const double *xT, double *J, int want_S,
                         double amp, wg_err *err) {
  int n = sh->nx, m = sh->m, nm = sh->nm, N = sh->N;
  double sq = sqrt(fmax(sh->o.rtol, DBL_EPSILON)), T = u[sh->iT];
  wg_status st;
  memset(J, 0, (size_t)nm * N * sizeof(double));
  for (int c = 0; c < n; c++) {
    sh->flows++;
    for (int j = 0; j < m; j++) {
      const double *xj = u + (size_t)j * n;
      double t0 = wg_sh_seg_time(sh, T, j), t1 = wg_sh_seg_time(sh, T, j + 1);
      memcpy(sh->z, xj, (size_t)n * sizeof(double));
      double h = sq * fmax(fmax(fabs(xj[c]), amp), 1e-8);
      sh->z[c] = xj[c] + h;
      h = sh->z[c] - xj[c];
      set_tout(sh, T, j, 0, t1);
      if ((st = seg_flow(sh, sh->z, t0, t1, FLOW_X, NULL, sh->xp, NULL, err)) != WG_OK)
        return st;
      double *col = J + (size_t)j * n + (size_t)nm * ((size_t)j * n + c);
      for (int i = 0; i < n; i++) col[i] = (sh->xp[i] - xT[(size_t)j * n + i]) / h;
    }
  }
  minus_identity(sh, J);
  if ((st = wg_sh_set_p(sh, u[sh->iP], err)) != WG_OK) return st;
  for (int j = 0; j < m; j++) {
    double *fc = J + (size_t)j * n + (size_t)nm * nm;
    if ((st = wg_system_f(sh->s, wg_sh_seg_time(sh, T, j + 1), xT + (size_t)j * n, fc, err)) != WG_OK)
      return st;
    if (m > 1)
      for (int i = 0; i < n; i++) fc[i] /= (double)m;
  }
  double *S = J + (size_t)nm * (nm + 1);
  if (want_S) {
    memcpy(sh->z, u, (size_t)N * sizeof(double));
    double p = u[sh->iP], h = sq * fmax(fabs(p), 1.0);
    sh->z[sh->iP] = p + h;
    h = sh->z[sh->iP] - p;
    st = wg_sh_flow(sh, sh->z, FLOW_X, NULL, sh->xq, NULL, err);
    wg_status st2 = wg_sh_set_p(sh, p, err);
    if (st != WG_OK) return st;
    if (st2 != WG_OK) return st2;
    for (int i = 0; i < nm; i++) S[i] = (sh->xq[i] - xT[i]) / h;
  }
  return WG_OK;
}

/* The segment starts of the orbit through u's x_0: x_j = phi(x_{j-1}) over segment j - 1,
 * j = 1 .. m-1, at u's T and p (a guess (x_0, T) made into the unknowns of multiple shooting;
 * nothing to do for m = 1). */
wg_status wg_sh_init_segments(shoot *sh, double *u, wg_err *err) {
  int n = sh->nx, m = sh->m;
  if (m == 1) return WG_OK;
  double T = u[sh->iT];
  if (!(T > 0) || !isfinite(T))
    return wg_err_set(err, WG_EARG, "shooting: period T = %g is not positive", T);
  wg_status st = wg_sh_set_p(sh, u[sh->iP], err);
  if (st != WG_OK) return st;
  for (int j = 0; j + 1 < m; j++) {
    double t0 = wg_sh_seg_time(sh, T, j), t1 = wg_sh_seg_time(sh, T, j + 1);
    set_tout(sh, T, j, 0, t1);
    st = seg_flow(sh, u + (size_t)j * n, t0, t1, FLOW_X, NULL, u + (size_t)(j + 1) * n, NULL,
                  err);
    if (st != WG_OK) return st;
  }
  return WG_OK;
}

/* The shift vector (f(x_0), ..., f(x_{m-1})) of a point into sh->fx (the kernel direction of
 * a shift along the orbit), f(x_j) = f(phi_{j-1}) = m times the T column's block j - 1. */
void wg_sh_shift_vec(shoot *sh, const pt *q) {
  int n = sh->nx, m = sh->m, nm = sh->nm;
  const double *c = q->J + (size_t)nm * nm;
  for (int j = 0; j < m; j++) {
    int jp = (j + m - 1) % m;
    for (int i = 0; i < n; i++) sh->fx[(size_t)j * n + i] = (double)m * c[(size_t)jp * n + i];
  }
}

/* ---- linear algebra helpers ---------------------------------------------------------------- */

/* A = [J; ph^T 0 0; lr^T] (N x N, column-major; the phase row acts on x_0). */
static void assemble(shoot *sh, const double *J, double *A) {
  int n = sh->nx, nm = sh->nm, N = sh->N;
  for (int j = 0; j < N; j++) {
    memcpy(A + (size_t)N * j, J + (size_t)nm * j, (size_t)nm * sizeof(double));
    A[nm + (size_t)N * j] = j < n ? sh->ph[j] : 0.0;
    A[nm + 1 + (size_t)N * j] = sh->lr[j];
  }
}

/* Solves [J; ph; lr] x = b in place (b has N entries). */
wg_status wg_sh_solve(shoot *sh, const double *J, double *b, wg_err *err) {
  assemble(sh, J, sh->A);
  lapack_int info = LAPACKE_dgesv_work(COL, sh->N, 1, sh->A, sh->N, sh->ipiv, b, sh->N);
  if (info > 0)
    return wg_err_set(err, WG_ESINGULAR, "shooting: the Newton matrix is singular (pivot %d)",
                      (int)info);
  if (info < 0) return wg_err_set(err, WG_ELAPACK, "shooting: dgesv info %d", (int)info);
  return WG_OK;
}

/* det [J; ph; lr] normalised by the row norms (a test function; only its sign matters). */
double wg_sh_det_norm(shoot *sh, const double *J) {
  int N = sh->N;
  assemble(sh, J, sh->A);
  double lsum = 0;
  for (int i = 0; i < N; i++) {
    double s = 0;
    for (int j = 0; j < N; j++) s += sh->A[i + (size_t)N * j] * sh->A[i + (size_t)N * j];
    if (s > 0) lsum -= 0.5 * log(s);
  }
  lapack_int info = LAPACKE_dgetrf_work(COL, N, N, sh->A, N, sh->ipiv);
  if (info < 0) return NAN;
  if (info > 0) return 0.0;
  int sign = 1;
  for (int i = 0; i < N; i++) {
    double d = sh->A[i + (size_t)N * i];
    if (d < 0) sign = -sign;
    if (sh->ipiv[i] != i + 1) sign = -sign;
    lsum += log(fabs(d));
  }
  return sign * exp(fmin(lsum, 700.0));
}

double wg_sh_wnorm(const shoot *sh, const double *v) {
  double s = 0;
  for (int i = 0; i < sh->N; i++) s += (sh->w[i] * v[i]) * (sh->w[i] * v[i]);
  return sqrt(s);
}

/* Weights of the scaled norm at (amp, T, p): the states of all segments by 1 / (a sqrt(m)) (an
 * RMS over the segments: single shooting's 1 / a for m = 1). */
void wg_sh_set_weights(shoot *sh, const double *u, double amp) {
  int nm = sh->nm;
  double xm = 0;
  for (int i = 0; i < nm; i++) xm = fmax(xm, fabs(u[i]));
  double a = fmax(fmax(amp, sh->o.amp_floor), 1e-10 * fmax(1.0, xm));
  double ws = sh->m > 1 ? 1.0 / (a * sqrt((double)sh->m)) : 1.0 / a;
  sh->wamp = a;
  for (int i = 0; i < nm; i++) sh->w[i] = ws;
  sh->w[sh->iT] = 1.0 / fabs(u[sh->iT]);
  sh->w[sh->iP] = 1.0 / fmax(fabs(u[sh->iP]), 1.0);
}

/* Per-state extremes over the samples of the last base integration (ns + 1 samples over one
 * period, uniform in t), refined by the parabola through the three samples around each
 * discrete extreme; returns the amplitude scale max_i (max - min) / 2. */
double wg_sh_extremes(shoot *sh, double *xmax, double *xmin) {
  const wg_traj *tr = sh->samp;
  int n = sh->nx, ld = tr->nx;
  long m = tr->n - 1; /* the last sample repeats the first */
  if (m < 3) m = tr->n;
  double amp = 0;
  for (int i = 0; i < n; i++) {
    long kmax = 0, kmin = 0;
    for (long k = 1; k < m; k++) {
      double v = tr->x[(size_t)k * ld + i];
      if (v > tr->x[(size_t)kmax * ld + i]) kmax = k;
      if (v < tr->x[(size_t)kmin * ld + i]) kmin = k;
    }
    for (int pass = 0; pass < 2; pass++) {
      long k = pass ? kmin : kmax;
      double y0 = tr->x[(size_t)((k - 1 + m) % m) * ld + i], y1 = tr->x[(size_t)k * ld + i],
             y2 = tr->x[(size_t)((k + 1) % m) * ld + i];
      double den = y0 - 2 * y1 + y2, v = y1;
      if (den != 0) {
        double d = 0.5 * (y0 - y2) / den;
        if (fabs(d) <= 1) v = y1 - 0.25 * (y0 - y2) * d;
      }
      if (pass)
        xmin[i] = fmin(v, y1);
      else
        xmax[i] = fmax(v, y1);
    }
    /* a nonsmooth system: the states at the events are samples too (an extreme that sits on
     * a switching surface, e.g. x at v = 0 under friction, where the parabola is not exact) */
    for (long e = 0; e < tr->nev; e++) {
      if (tr->ev[e].index < 0) continue;
      double v = tr->ex[(size_t)e * ld + i];
      xmax[i] = fmax(xmax[i], v), xmin[i] = fmin(xmin[i], v);
    }
    amp = fmax(amp, 0.5 * (xmax[i] - xmin[i]));
  }
  return amp;
}

/* The monodromy matrix of q into sh->eA: Phi = J[:, :nx] + I (single shooting), or the product
 * Phi_{m-1} ... Phi_0 of the diagonal blocks of the block-cyclic J. */
void wg_sh_monodromy(shoot *sh, const pt *q) {
  int n = sh->nx, m = sh->m, nm = sh->nm;
  if (m == 1) {
    memcpy(sh->eA, q->J, (size_t)n * n * sizeof(double));
    for (int i = 0; i < n; i++) sh->eA[i + (size_t)n * i] += 1.0;
    return;
  }
  for (int c = 0; c < n; c++) /* Phi_0 */
    memcpy(sh->mono + (size_t)n * c, q->J + (size_t)nm * c, (size_t)n * sizeof(double));
  for (int j = 1; j < m; j++) {
    const double *Pj = q->J + (size_t)j * n + (size_t)nm * ((size_t)j * n);
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0, Pj, nm, sh->mono, n,
                0.0, sh->mtmp, n);
    double *t = sh->mono;
    sh->mono = sh->mtmp, sh->mtmp = t;
  }
  memcpy(sh->eA, sh->mono, (size_t)n * n * sizeof(double));
}

/* Floquet multipliers of q's monodromy, sorted by decreasing |mu|; the trivial one, mu_err,
 * stability and the PD / NS test functions. */
wg_status wg_sh_floquet(shoot *sh, pt *q, wg_err *err) {
  int n = sh->nx;
  wg_sh_monodromy(sh, q);
  double dummy = 0;
  lapack_int info = LAPACKE_dgeev_work(COL, 'N', 'N', n, sh->eA, n, sh->wr, sh->wi, &dummy, 1,
                                       &dummy, 1, sh->ework, sh->elwork);
  if (info != 0)
    return wg_err_set(err, info > 0 ? WG_ENOCONV : WG_ELAPACK,
                      "shooting: dgeev of the monodromy matrix failed (info %d)", (int)info);
  for (int i = 0; i < n; i++) q->mu[i] = CMPLX(sh->wr[i], sh->wi[i]);
  for (int i = 1; i < n; i++) { /* insertion sort by decreasing |mu| (then by Im desc.) */
    double complex v = q->mu[i];
    int j = i - 1;
    while (j >= 0 && (cabs(q->mu[j]) < cabs(v) ||
                      (cabs(q->mu[j]) == cabs(v) && cimag(q->mu[j]) < cimag(v)))) {
      q->mu[j + 1] = q->mu[j];
      j--;
    }
    q->mu[j + 1] = v;
  }
  int it = 0;
  for (int i = 1; i < n; i++)
    if (cabs(q->mu[i] - 1.0) < cabs(q->mu[it] - 1.0)) it = i;
  q->itriv = it;
  q->mu_err = cabs(q->mu[it] - 1.0);
  double mx = 0, psi, nsd = INFINITY;
  int nout = 0;
  for (int i = 0; i < n; i++) {
    if (i == it) continue;
    double a = cabs(q->mu[i]);
    mx = fmax(mx, a);
    if (fabs(cimag(q->mu[i])) > 1e-8 * fmax(a, 1e-300)) {
      if (a > 1) nout++;
      if (fabs(a - 1) < fabs(nsd)) nsd = a - 1;
    }
  }
  /* det(Phi + I) / prod(1 + |mu|): real (conjugate pairs give |mu + 1|^2 > 0), its sign the
   * parity of the real multipliers below -1 */
  {
    double complex pr = 1;
    for (int i = 0; i < n; i++) pr *= (q->mu[i] + 1.0) / (1.0 + cabs(q->mu[i]));
    psi = creal(pr);
  }
  q->psi_pd = psi;
  q->psi_ns = isfinite(nsd) ? nsd : NAN;
  q->nout_ns = nout;
  q->stable = q->mu_err > sh->o.mu_err_max ? -1 : (mx < 1.0 ? 1 : 0);
  return WG_OK;
}

