/* Limit cycles by shooting, with pseudo-arclength continuation (seed 000, Sec. II).
 *
 * Unknowns u = (x0[nx], T, p), N = nx + 2 of them. Equations (seed Eqs. 8-10, 14-15):
 *
 *   F(u)  = phi(x0, T; p) - x0 = 0                    (nx)  shooting, Eq. 9
 *   phase   ph . x0 - ph_ref = 0                      (1)   x0[k] fixed (Sec. II, after Eq. 10:
 *                                                           "set one element of x0"), or the
 *                                                           Poincare condition f_prev.(x0 - x0_prev)
 *                                                           = 0 (Eq. 36) with phase_integral = 1
 *   last    lr . u - lr_ref = 0                       (1)   pseudo-arclength (Eq. 14 as a row:
 *                                                           t_prev^T W^2 (u - u_prev) = ds), or
 *                                                           p fixed (natural continuation and
 *                                                           wg_lco_correct), or the amplitude
 *                                                           along vr (the Hopf start)
 *
 * Newton (Eqs. 10, 15) with the full Jacobian [Phi - I, f(phi), dphi/dp; ph^T 0 0; lr^T] solved
 * by LAPACK dgesv, where Phi = dphi/dx0 is the monodromy matrix and dphi/dT = f(phi(T)).
 * Phi and S = dphi/dp come from the variational equations integrated with the orbit over
 * [0, T] from (x0, I, 0):
 *
 *   x' = f(x; p),   Phi' = J(x) Phi,   S' = J(x) S + df/dp(x)
 *
 * (or forward differences of the flow map, Eq. 11, or Broyden updates after one exact
 * Jacobian per step).
 *
 * Scaled norm (weights W): states by the orbit's amplitude scale A = max_i (max x_i - min x_i)/2
 * (floored at 1e-10 max(1, |x0|)), T by T, p by max(|p|, 1). All step lengths, the corrector's
 * convergence test and the tangent normalisation (Eq. 17) use it. The tangent t = du/ds solves
 * [DF; t_prev^T W^2] t = [0; 1] (Eq. 16) and is normalised to |W t| = 1 (Eq. 17).
 *
 * Step control (Eqs. 18-19): kappa = |W du2| / |W du1| of the first two corrections,
 * ds_new = ds sqrt(kappa_target / kappa) clipped to [fac_min, fac_max] ds and [dsmin, dsmax];
 * a failed corrector halves ds and retries from the previous point.
 *
 * Floquet stability: the eigenvalues of Phi(T) (LAPACK dgeev); the trivial multiplier is the
 * one closest to 1.
 *
 * Bifurcations between consecutive points (test functions):
 *   LP  dp/ds changes sign (the tangent's p component)
 *   PD  psi = prod_i (mu_i + 1) / (1 + |mu_i|) changes sign (= sign of det(Phi + I))
 *   NS  the number of non-real nontrivial multipliers outside |mu| = 1 changes; located on
 *       |mu| - 1 of the non-real pair nearest the circle
 *   BP  det [DF; r^T] (r the step's arclength row, DF with the step's phase row) changes sign:
 *       for a full-rank DF this determinant keeps its sign through folds and changes it only
 *       where the kernel of DF turns two-dimensional (a branch point)
 *   UZ  p - uz_j changes sign;  EP  p leaves [pmin, pmax] (the point is located on the bound)
 * Each is located by the Illinois variant of regula falsi on the arclength s, every trial a
 * corrector solve from the previous point at arclength s. A located BP is then refined by Newton
 * on a minimally augmented branch-point system (bp_refine below: the trials cannot reach it,
 * the corrector being singular there).
 *
 * Nonsmooth systems (s->nsw > 0): every flow is integrated with events on, so the kinks of f
 * are step points located to the integrator's event tolerance. The state-only flow (samples,
 * finite differences) uses the system's own event-locating stepper. The variational flow runs
 * in two passes: the state alone with events on gives the event times t_k and the functions
 * that switch there; then the augmented system (x, Phi, S) is integrated segment by segment,
 * [t_k, t_{k+1}] with the modes frozen at the segment's (the augmented system forwards the
 * user system's switching functions and modes, x part only: aug->mode is s->mode), and at
 * each t_k the saltation matrix is applied (Leine & Nijmeijer 2004, Sec. 3.5):
 *
 *   Phi+ = (I + (f+ - f-) n^T / (n . f-)) Phi-,
 *   S+   = (I + (f+ - f-) n^T / (n . f-)) S- + (f+ - f-) (dg/dp) / (n . f-),
 *
 * n = dg/dx (central differences of the switching function, which is linear in x for every
 * element of nl.h), f- / f+ the field with the modes before / after the event, dg/dp by
 * central differences when f jumps (a switching function of a rate channel d eta'/U depends on
 * U). For a continuous f (freeplay, piecewise-linear stiffness, Bouc-Wen) f+ = f- and the
 * saltation is the identity (it is skipped when |f+ - f-| <= 1e-13 |f|); the events still
 * matter: without them an adaptive step straddles each kink and the flow map (and so the
 * shooting residual) is smooth only to the integration tolerance. Friction (F_c sign v) has a
 * jump in f and a nontrivial saltation. Sliding (Filippov) motion is not treated.
 *
 * Multiple shooting (opts.segments = m > 1), for long-period or strongly unstable orbits: the
 * period is cut into m segments [t_j, t_{j+1}], t_j = j T / m, and the unknowns are the
 * segment starts, U = (x_0, ..., x_{m-1}, T, p), N = nx m + 2 of them. Equations:
 *
 *   phi(x_j, T / m; p) - x_{(j+1) mod m} = 0,  j = 0 .. m-1        (nx m)
 *   the phase row on x_0, the last row on U as above                (2)
 *
 * The Jacobian is block-cyclic: block row j holds Phi_j = dphi/dx(x_j, T/m) in column block j,
 * -I in column block j+1 (mod m; for m = 1 the two add to Phi - I), f(phi_j) / m in the T
 * column and S_j = dphi_j/dp in the p column; the bordered matrix is solved densely by dgesv
 * (no condensation: the product of the Phi_j is never formed for the Newton step, which is
 * what keeps a strongly unstable orbit tractable). Every segment is integrated from its own
 * start with the variational equations (events and saltations per segment, as above). The
 * monodromy is Phi_{m-1} ... Phi_0 (its eigenvalues the multipliers); the extremes come from
 * the samples of all segments (the tout grid k T / ns split between them). The scaled norm
 * weighs the states of all segments by 1 / (A sqrt(m)), so it is the RMS over the segments and
 * ds, dsmax and newton_tol keep their single-shooting meaning; tangents, predictors and
 * corrections move every x_j. The kernel vector of a shift along the orbit is (f(x_0), ...,
 * f(x_{m-1}), 0, 0), with f(x_j) = f(phi_{j-1}) read from the T column. A guess (x_0, T) is
 * made into segment starts by integrating it, x_j = phi(x_0, t_j), unless the caller gives
 * them (opts.segment_starts, m x nx row-major: x_j = x(j T0 / m), e.g. samples of a computed
 * orbit; the only way into a strongly unstable orbit, whose unstable direction amplifies every
 * error of the integration from x_0 by up to its multiplier); the Hopf start uses the
 * guess of seed Eq. 13 at every t_j. Broyden's update acts on each block row's own columns
 * (x_j, T, p: the -I blocks are exact). Branch switching works on the same unknowns (the
 * kernel of the block-cyclic Jacobian). Branch rows keep x_0 only. m = 1 is the single
 * shooting above, operation for operation.
 *
 * Workspaces (steppers, trajectories, matrices, point records) are allocated once per call.
 */
#include <cblas.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wagner/cont.h"
#include "iter.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define COL LAPACK_COL_MAJOR

enum { FLOW_X = 0, FLOW_VAR = 1, FLOW_VAR_S = 2 };
enum { T_LP = 0, T_PD, T_NS, T_BP, T_UZ, T_EP };

/* ---- the augmented (variational) system -------------------------------------------------- */

typedef struct aug_impl {
  wg_system *s;
  int nx, ip, with_S;
  double *J, *dfp;
} aug_impl;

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
static wg_status aug_f(wg_system *a, double t, const double *y, double *dy, wg_err *err) {
  aug_impl *q = a->impl;
  if (a->nsw <= 0) return aug_f_body(a, t, y, dy, err);
  int saved = q->s->use_modes;
  q->s->use_modes = a->use_modes;
  wg_status st = aug_f_body(a, t, y, dy, err);
  q->s->use_modes = saved;
  return st;
}

/* The user system's switching functions of the x part. */
static wg_status aug_sw(wg_system *a, double t, const double *y, double *g, wg_err *err) {
  aug_impl *q = a->impl;
  return wg_system_sw(q->s, t, y, g, err);
}

static void aug_free(void *p) {
  aug_impl *q = p;
  if (!q) return;
  free(q->J);
  free(q->dfp);
  free(q);
}

/* ---- workspace ---------------------------------------------------------------------------- */

typedef struct pt {
  double *u;        /* (x_0 .. x_{m-1}, T, p) */
  double *tz;       /* predictor direction du/ds (|W tz| = 1; natural: dp = dir) */
  double *J;        /* nx m x N block at the point (single shooting: [Phi - I, f(phi(T)), S];
                       multiple: block-cyclic, see the head of the file) */
  double *xmax, *xmin;
  double complex *mu;
  double mu_err, amp, tp, ds, kappa;
  int stable, iters, itriv;
  double psi_pd, psi_ns;
  int nout_ns;
} pt;

typedef struct shoot {
  wg_system *s;
  int nx, N, ip;
  int m, nm, iT, iP;   /* segments, nx m, the indices of T and p in u */
  double wamp;         /* the amplitude scale of the current weights */
  double *PS;          /* [Phi S] of one segment (nx x (nx + 1)) */
  double *mono, *mtmp; /* the monodromy product (nx x nx each) */
  double *fx;          /* the shift vector (f(x_0) .. f(x_{m-1})) (nx m) */
  double *xq;          /* the segment ends of a perturbed flow (nx m) */
  wg_cont_opts o;
  wg_system *aug;
  aug_impl *ai;
  wg_ode *oa, *ox;
  wg_traj *tx;
  const wg_traj *samp; /* the trajectory holding the samples of the last base integration */
  double *tout;
  long ns;
  double *y0, *xT, *xp, *r, *rold, *A, *b, *w, *z, *col;
  lapack_int *ipiv;
  double *eA, *wr, *wi, *ework;
  lapack_int elwork;
  double *ph, *lr;
  double ph_ref, lr_ref;
  pt P, Q, X, Y; /* Y: the trial of locate (X keeps its last converged one) */
  long flows, newton_its;
  char *failmsg;
  /* nonsmooth systems (nsw > 0): the event pre-pass and the saltation */
  int nsw;
  wg_traj *te;            /* the pre-pass: its events (and the tout samples) */
  double *ysv;            /* the augmented state at an event */
  double *fm, *fpl, *nv;  /* f-, f+, n = dg/dx (nx each) */
  double *gs, *gs2;       /* switching functions (nsw each) */
  long saltations;        /* events with a nontrivial saltation applied */
} shoot;

static void pt_free(pt *q) {
  free(q->u);
  free(q->tz);
  free(q->J);
  free(q->xmax);
  free(q->xmin);
  free(q->mu);
}

static int pt_alloc(pt *q, int nx, int nm) {
  int N = nm + 2;
  memset(q, 0, sizeof *q);
  q->u = calloc((size_t)N, sizeof(double));
  q->tz = calloc((size_t)N, sizeof(double));
  q->J = calloc((size_t)nm * N, sizeof(double));
  q->xmax = calloc((size_t)nx, sizeof(double));
  q->xmin = calloc((size_t)nx, sizeof(double));
  q->mu = calloc((size_t)nx, sizeof(double complex));
  return q->u && q->tz && q->J && q->xmax && q->xmin && q->mu;
}

static void pt_copy(pt *d, const pt *a, int nx, int nm) {
  int N = nm + 2;
  memcpy(d->u, a->u, (size_t)N * sizeof(double));
  memcpy(d->tz, a->tz, (size_t)N * sizeof(double));
  memcpy(d->J, a->J, (size_t)nm * N * sizeof(double));
  memcpy(d->xmax, a->xmax, (size_t)nx * sizeof(double));
  memcpy(d->xmin, a->xmin, (size_t)nx * sizeof(double));
  memcpy(d->mu, a->mu, (size_t)nx * sizeof(double complex));
  d->mu_err = a->mu_err, d->amp = a->amp, d->tp = a->tp, d->ds = a->ds, d->kappa = a->kappa;
  d->stable = a->stable, d->iters = a->iters, d->itriv = a->itriv;
  d->psi_pd = a->psi_pd, d->psi_ns = a->psi_ns, d->nout_ns = a->nout_ns;
}

static void pt_swap(pt *a, pt *b) {
  pt t = *a;
  *a = *b;
  *b = t;
}

static void shoot_free(shoot *sh) {
  if (!sh) return;
  wg_ode_free(sh->oa);
  wg_ode_free(sh->ox);
  wg_system_free(sh->aug);
  wg_traj_free(sh->tx);
  wg_traj_free(sh->te);
  free(sh->ysv);
  free(sh->fm);
  free(sh->fpl);
  free(sh->nv);
  free(sh->gs);
  free(sh->gs2);
  free(sh->tout);
  free(sh->y0);
  free(sh->xT);
  free(sh->xp);
  free(sh->r);
  free(sh->rold);
  free(sh->A);
  free(sh->b);
  free(sh->w);
  free(sh->z);
  free(sh->PS);
  free(sh->mono);
  free(sh->mtmp);
  free(sh->fx);
  free(sh->xq);
  free(sh->col);
  free(sh->ipiv);
  free(sh->eA);
  free(sh->wr);
  free(sh->wi);
  free(sh->ework);
  free(sh->ph);
  free(sh->lr);
  pt_free(&sh->P);
  pt_free(&sh->Q);
  pt_free(&sh->X);
  pt_free(&sh->Y);
  free(sh);
}

/* Checks the options against the system; WG_EARG names the field. */
static wg_status check_opts(const wg_system *s, const wg_cont_opts *o, wg_err *err) {
  if (!s) return wg_err_set(err, WG_EARG, "cont: no system");
  if (!o) return wg_err_set(err, WG_EARG, "cont: no options");
  if (s->nx <= 0) return wg_err_set(err, WG_EARG, "cont: the system has %d states", s->nx);
  if (o->ip < 0 || o->ip >= s->np)
    return wg_err_set(err, WG_EARG, "cont: ip = %d is not a parameter of %s (it has %d)",
                      o->ip, s->name, s->np);
  if (!(o->pmin < o->pmax) || isnan(o->pmin) || isnan(o->pmax))
    return wg_err_set(err, WG_EARG, "cont: pmin = %g must be below pmax = %g", o->pmin,
                      o->pmax);
  if (!(o->dsmin > 0) || !isfinite(o->dsmin))
    return wg_err_set(err, WG_EARG, "cont: dsmin must be positive and finite, got %g",
                      o->dsmin);
  if (!(o->dsmax >= o->dsmin) || !isfinite(o->dsmax))
    return wg_err_set(err, WG_EARG, "cont: dsmax = %g must be finite and >= dsmin = %g",
                      o->dsmax, o->dsmin);
  if (!(o->ds >= o->dsmin && o->ds <= o->dsmax))
    return wg_err_set(err, WG_EARG, "cont: ds = %g must lie in [dsmin, dsmax] = [%g, %g]",
                      o->ds, o->dsmin, o->dsmax);
  if (o->dir != 1 && o->dir != -1)
    return wg_err_set(err, WG_EARG, "cont: dir must be +1 or -1, got %d", o->dir);
  if (o->max_steps < 1)
    return wg_err_set(err, WG_EARG, "cont: max_steps must be >= 1, got %ld", o->max_steps);
  if (o->max_newton < 1)
    return wg_err_set(err, WG_EARG, "cont: max_newton must be >= 1, got %d", o->max_newton);
  if (!(o->newton_tol > 0) || !isfinite(o->newton_tol))
    return wg_err_set(err, WG_EARG, "cont: newton_tol must be positive, got %g",
                      o->newton_tol);
  if (!(o->kappa > 0 && o->kappa < 1))
    return wg_err_set(err, WG_EARG, "cont: kappa must lie in (0, 1), got %g", o->kappa);
  if (!(o->fac_min > 0 && o->fac_min <= 1))
    return wg_err_set(err, WG_EARG, "cont: fac_min must lie in (0, 1], got %g", o->fac_min);
  if (!(o->fac_max >= 1) || !isfinite(o->fac_max))
    return wg_err_set(err, WG_EARG, "cont: fac_max must be >= 1, got %g", o->fac_max);
  if (o->phase_index < -1 || o->phase_index >= s->nx)
    return wg_err_set(err, WG_EARG, "cont: phase_index must be -1 or in [0, %d), got %d",
                      s->nx, o->phase_index);
  if ((int)o->jac < 0 || o->jac > WG_SHOOT_BROYDEN)
    return wg_err_set(err, WG_EARG, "cont: jac = %d is not a wg_shoot_jac", (int)o->jac);
  if (o->segments < 1)
    return wg_err_set(err, WG_EARG, "cont: segments must be >= 1, got %d", o->segments);
  if ((int)o->method < 0 || o->method >= WG_ODE_METHOD_COUNT)
    return wg_err_set(err, WG_EARG, "cont: method = %d is not a wg_ode_method", (int)o->method);
  if (!(o->rtol > 0) || !(o->atol > 0))
    return wg_err_set(err, WG_EARG, "cont: rtol and atol must be positive, got %g, %g",
                      o->rtol, o->atol);
  if (o->nsamples < 8)
    return wg_err_set(err, WG_EARG, "cont: nsamples must be >= 8, got %d", o->nsamples);
  if (o->segments > o->nsamples)
    return wg_err_set(err, WG_EARG,
                      "cont: segments = %d must not exceed nsamples = %d (every segment "
                      "contributes samples of the orbit)",
                      o->segments, o->nsamples);
  if (!(o->mu_err_max > 0))
    return wg_err_set(err, WG_EARG, "cont: mu_err_max must be positive, got %g",
                      o->mu_err_max);
  if (o->nuz < 0 || (o->nuz > 0 && !o->uz))
    return wg_err_set(err, WG_EARG, "cont: nuz = %d with uz %s", o->nuz,
                      o->uz ? "given" : "NULL");
  for (int j = 0; j < o->nuz; j++)
    if (!isfinite(o->uz[j]))
      return wg_err_set(err, WG_EARG, "cont: uz[%d] is not finite", j);
  return WG_OK;
}

/* The caller's segment starts (o->segment_starts): m = segments rows of nx finite values, row 0
 * equal to x0 when x0 is given (NULL: x_0 is row 0). fn names the entry point. */
static wg_status check_segment_starts(const wg_system *s, const wg_cont_opts *o,
                                      const double *x0, const char *fn, wg_err *err) {
  if (!o->segment_starts) {
    if (o->nsegment_starts != 0)
      return wg_err_set(err, WG_EARG, "%s: nsegment_starts = %d with segment_starts NULL", fn,
                        o->nsegment_starts);
    return WG_OK;
  }
  int n = s->nx, m = o->segments;
  if (o->nsegment_starts != m)
    return wg_err_set(err, WG_EARG,
                      "%s: %d segment starts given for segments = %d (one start per segment: "
                      "segment_starts must be %d x %d)",
                      fn, o->nsegment_starts, m, m, n);
  const double *X = o->segment_starts;
  for (int j = 0; j < m; j++)
    for (int i = 0; i < n; i++)
      if (!isfinite(X[(size_t)j * n + i]))
        return wg_err_set(err, WG_EARG,
                          "%s: segment start %d (0-based), state %d is not finite (%g)", fn, j,
                          i, X[(size_t)j * n + i]);
  if (x0)
    for (int i = 0; i < n; i++)
      if (fabs(x0[i] - X[i]) > 1e-12 * fmax(1.0, fabs(X[i])))
        return wg_err_set(err, WG_EARG,
                          "%s: x0[%d] = %.17g differs from segment start 0's %.17g (x0 is the "
                          "first segment start; pass NULL or the same state)",
                          fn, i, x0[i], X[i]);
  return WG_OK;
}

/* segment_starts only for the starts from an orbit (wg_cont_lco, wg_lco_correct). */
static wg_status no_segment_starts(const wg_cont_opts *o, const char *fn, wg_err *err) {
  if (o->segment_starts || o->nsegment_starts)
    return wg_err_set(err, WG_EARG,
                      "%s: segment_starts is for a start from an orbit (wg_cont_lco, "
                      "wg_lco_correct), not for this start",
                      fn);
  return WG_OK;
}

static shoot *shoot_new(wg_system *s, const wg_cont_opts *o, wg_err *err) {
  shoot *sh = calloc(1, sizeof *sh);
  if (!sh) {
    wg_err_set(err, WG_ENOMEM, "cont: out of memory");
    return NULL;
  }
  int n = s->nx, m = o->segments > 1 ? o->segments : 1, nm = n * m, N = nm + 2;
  sh->s = s, sh->nx = n, sh->N = N, sh->ip = o->ip, sh->o = *o;
  sh->m = m, sh->nm = nm, sh->iT = nm, sh->iP = nm + 1, sh->wamp = 1.0;
  sh->ns = o->nsamples;
  int ny = n + n * n + n;
  sh->aug = wg_system_new(ny, "shooting variational system", err);
  if (!sh->aug) goto fail_quiet;
  sh->ai = calloc(1, sizeof *sh->ai);
  if (!sh->ai) goto fail;
  sh->aug->impl = sh->ai;
  sh->aug->free_impl = aug_free;
  sh->aug->f = aug_f;
  sh->ai->s = s, sh->ai->nx = n, sh->ai->ip = o->ip;
  sh->nsw = s->nsw > 0 && s->sw != NULL && s->mode != NULL ? s->nsw : 0;
  if (sh->nsw > 0) { /* forward the switching functions and modes (x part only) */
    sh->aug->nsw = sh->nsw;
    sh->aug->mode = s->mode;
    sh->aug->sw = aug_sw;
    sh->ysv = calloc((size_t)ny, sizeof(double));
    sh->fm = calloc((size_t)n, sizeof(double));
    sh->fpl = calloc((size_t)n, sizeof(double));
    sh->nv = calloc((size_t)n, sizeof(double));
    sh->gs = calloc((size_t)sh->nsw, sizeof(double));
    sh->gs2 = calloc((size_t)sh->nsw, sizeof(double));
    if (!sh->ysv || !sh->fm || !sh->fpl || !sh->nv || !sh->gs || !sh->gs2) goto fail;
  }
  sh->ai->J = calloc((size_t)n * n, sizeof(double));
  sh->ai->dfp = calloc((size_t)n, sizeof(double));
  sh->tout = calloc((size_t)sh->ns + 1, sizeof(double));
  sh->y0 = calloc((size_t)ny, sizeof(double));
  sh->xT = calloc((size_t)nm, sizeof(double));
  sh->xp = calloc((size_t)n, sizeof(double));
  sh->xq = calloc((size_t)nm, sizeof(double));
  sh->fx = calloc((size_t)nm, sizeof(double));
  sh->PS = calloc((size_t)n * (n + 1), sizeof(double));
  sh->mono = calloc((size_t)n * n, sizeof(double));
  sh->mtmp = calloc((size_t)n * n, sizeof(double));
  sh->r = calloc((size_t)N, sizeof(double));
  sh->rold = calloc((size_t)N, sizeof(double));
  sh->A = calloc((size_t)N * N, sizeof(double));
  sh->b = calloc((size_t)N, sizeof(double));
  sh->w = calloc((size_t)N, sizeof(double));
  sh->z = calloc((size_t)N, sizeof(double));
  sh->col = calloc((size_t)nm, sizeof(double));
  sh->ipiv = calloc((size_t)N, sizeof(lapack_int));
  sh->eA = calloc((size_t)n * n, sizeof(double));
  sh->wr = calloc((size_t)n, sizeof(double));
  sh->wi = calloc((size_t)n, sizeof(double));
  sh->ph = calloc((size_t)n, sizeof(double));
  sh->lr = calloc((size_t)N, sizeof(double));
  if (!sh->ai->J || !sh->ai->dfp || !sh->tout || !sh->y0 || !sh->xT || !sh->xp || !sh->r ||
      !sh->rold || !sh->A || !sh->b || !sh->w || !sh->z || !sh->col || !sh->ipiv ||
      !sh->eA || !sh->wr || !sh->wi || !sh->ph || !sh->lr || !sh->xq || !sh->fx || !sh->PS ||
      !sh->mono || !sh->mtmp)
    goto fail;
  if (!pt_alloc(&sh->P, n, nm) || !pt_alloc(&sh->Q, n, nm) || !pt_alloc(&sh->X, n, nm) ||
      !pt_alloc(&sh->Y, n, nm))
    goto fail;
  /* dgeev workspace, queried once */
  {
    double q = 0, dummy = 0;
    lapack_int info = LAPACKE_dgeev_work(COL, 'N', 'N', n, sh->eA, n, sh->wr, sh->wi, &dummy,
                                         1, &dummy, 1, &q, -1);
    if (info != 0) {
      wg_err_set(err, WG_ELAPACK, "cont: dgeev workspace query failed (info %d)", (int)info);
      goto fail_quiet;
    }
    sh->elwork = q >= 1 ? (lapack_int)q : 4 * n;
    if (sh->elwork < 4 * n) sh->elwork = 4 * n;
    sh->ework = calloc((size_t)sh->elwork, sizeof(double));
    if (!sh->ework) goto fail;
  }
  for (long k = 0; k <= sh->ns; k++) sh->tout[k] = (double)k / (double)sh->ns;
  wg_ode_opts oo;
  wg_ode_opts_default(&oo);
  oo.method = o->method;
  oo.rtol = o->rtol, oo.atol = o->atol;
  oo.events = sh->nsw > 0; /* the state alone: kinks located by the stepper's events */
  oo.tout = sh->tout, oo.ntout = sh->ns + 1;
  if (!(sh->ox = wg_ode_new(s, &oo, err))) goto fail_quiet;
  /* the augmented flow: modes are frozen per segment by flow_var_events, not by the stepper */
  oo.events = 0;
  /* the variational flow keeps no output: the dense output of DOP853 costs three more
   * evaluations of the (nx + 1) nx augmented field per step, so the samples of a converged
   * orbit come from one integration of the state alone (sample_orbit) */
  oo.tout = NULL, oo.ntout = 0;
  if (!(sh->oa = wg_ode_new(sh->aug, &oo, err))) goto fail_quiet;
  if (!(sh->tx = wg_traj_new(n, err))) goto fail_quiet;
  if (sh->nsw > 0 && !(sh->te = wg_traj_new(n, err))) goto fail_quiet;
  return sh;
fail:
  wg_err_set(err, WG_ENOMEM,
             "cont: out of memory for the shooting workspace (nx = %d, %d segments)", n, m);
fail_quiet:
  shoot_free(sh);
  return NULL;
}

/* ---- flow map ----------------------------------------------------------------------------- */

static wg_status set_p(shoot *sh, double p, wg_err *err) {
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
static double seg_time(const shoot *sh, double T, int j) {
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
    double t0 = seg_time(sh, T, j);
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
static wg_status flow_var_events(shoot *sh, const double *x, double t0, double t1, int with_S,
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
    if ((st = flow_var_events(sh, x, t0, t1, with_S, err)) != WG_OK) return st;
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
static wg_status flow(shoot *sh, const double *u, int mode, wg_traj *tr, double *xT, double *J,
                      wg_err *err) {
  int n = sh->nx, m = sh->m, nm = sh->nm;
  double T = u[sh->iT], p = u[sh->iP];
  if (!(T > 0) || !isfinite(T))
    return wg_err_set(err, WG_ENOCONV, "shooting: period T = %g is not positive", T);
  for (int i = 0; i < nm; i++)
    if (!isfinite(u[i]))
      return wg_err_set(err, WG_ENONFINITE, "shooting: %s is not finite",
                        m > 1 ? "a segment start" : "x0");
  wg_status st = set_p(sh, p, err);
  if (st != WG_OK) return st;
  if (tr) tr->n = 0, tr->nev = 0;
  sh->flows++;
  if (mode != FLOW_X) memset(J, 0, (size_t)nm * sh->N * sizeof(double));
  for (int j = 0; j < m; j++) {
    double t0 = seg_time(sh, T, j), t1 = seg_time(sh, T, j + 1);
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
static wg_status flow_fd(shoot *sh, const double *u, const double *xT, double *J, int want_S,
                         double amp, wg_err *err) {
  int n = sh->nx, m = sh->m, nm = sh->nm, N = sh->N;
  double sq = sqrt(fmax(sh->o.rtol, DBL_EPSILON)), T = u[sh->iT];
  wg_status st;
  memset(J, 0, (size_t)nm * N * sizeof(double));
  for (int c = 0; c < n; c++) {
    sh->flows++;
    for (int j = 0; j < m; j++) {
      const double *xj = u + (size_t)j * n;
      double t0 = seg_time(sh, T, j), t1 = seg_time(sh, T, j + 1);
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
  if ((st = set_p(sh, u[sh->iP], err)) != WG_OK) return st;
  for (int j = 0; j < m; j++) {
    double *fc = J + (size_t)j * n + (size_t)nm * nm;
    if ((st = wg_system_f(sh->s, seg_time(sh, T, j + 1), xT + (size_t)j * n, fc, err)) != WG_OK)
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
    st = flow(sh, sh->z, FLOW_X, NULL, sh->xq, NULL, err);
    wg_status st2 = set_p(sh, p, err);
    if (st != WG_OK) return st;
    if (st2 != WG_OK) return st2;
    for (int i = 0; i < nm; i++) S[i] = (sh->xq[i] - xT[i]) / h;
  }
  return WG_OK;
}

/* The segment starts of the orbit through u's x_0: x_j = phi(x_{j-1}) over segment j - 1,
 * j = 1 .. m-1, at u's T and p (a guess (x_0, T) made into the unknowns of multiple shooting;
 * nothing to do for m = 1). */
static wg_status init_segments(shoot *sh, double *u, wg_err *err) {
  int n = sh->nx, m = sh->m;
  if (m == 1) return WG_OK;
  double T = u[sh->iT];
  if (!(T > 0) || !isfinite(T))
    return wg_err_set(err, WG_EARG, "shooting: period T = %g is not positive", T);
  wg_status st = set_p(sh, u[sh->iP], err);
  if (st != WG_OK) return st;
  for (int j = 0; j + 1 < m; j++) {
    double t0 = seg_time(sh, T, j), t1 = seg_time(sh, T, j + 1);
    set_tout(sh, T, j, 0, t1);
    st = seg_flow(sh, u + (size_t)j * n, t0, t1, FLOW_X, NULL, u + (size_t)(j + 1) * n, NULL,
                  err);
    if (st != WG_OK) return st;
  }
  return WG_OK;
}

/* The shift vector (f(x_0), ..., f(x_{m-1})) of a point into sh->fx (the kernel direction of
 * a shift along the orbit), f(x_j) = f(phi_{j-1}) = m times the T column's block j - 1. */
static void shift_vec(shoot *sh, const pt *q) {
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
static wg_status solve(shoot *sh, const double *J, double *b, wg_err *err) {
  assemble(sh, J, sh->A);
  lapack_int info = LAPACKE_dgesv_work(COL, sh->N, 1, sh->A, sh->N, sh->ipiv, b, sh->N);
  if (info > 0)
    return wg_err_set(err, WG_ESINGULAR, "shooting: the Newton matrix is singular (pivot %d)",
                      (int)info);
  if (info < 0) return wg_err_set(err, WG_ELAPACK, "shooting: dgesv info %d", (int)info);
  return WG_OK;
}

/* det [J; ph; lr] normalised by the row norms (a test function; only its sign matters). */
static double det_norm(shoot *sh, const double *J) {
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

static double wnorm(const shoot *sh, const double *v) {
  double s = 0;
  for (int i = 0; i < sh->N; i++) s += (sh->w[i] * v[i]) * (sh->w[i] * v[i]);
  return sqrt(s);
}

/* Weights of the scaled norm at (amp, T, p): the states of all segments by 1 / (a sqrt(m)) (an
 * RMS over the segments: single shooting's 1 / a for m = 1). */
static void set_weights(shoot *sh, const double *u, double amp) {
  int nm = sh->nm;
  double xm = 0;
  for (int i = 0; i < nm; i++) xm = fmax(xm, fabs(u[i]));
  double a = fmax(amp, 1e-10 * fmax(1.0, xm));
  double ws = sh->m > 1 ? 1.0 / (a * sqrt((double)sh->m)) : 1.0 / a;
  sh->wamp = a;
  for (int i = 0; i < nm; i++) sh->w[i] = ws;
  sh->w[sh->iT] = 1.0 / fabs(u[sh->iT]);
  sh->w[sh->iP] = 1.0 / fmax(fabs(u[sh->iP]), 1.0);
}

/* Per-state extremes over the samples of the last base integration (ns + 1 samples over one
 * period, uniform in t), refined by the parabola through the three samples around each
 * discrete extreme; returns the amplitude scale max_i (max - min) / 2. */
static double extremes(shoot *sh, double *xmax, double *xmin) {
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
static void monodromy(shoot *sh, const pt *q) {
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
static wg_status floquet(shoot *sh, pt *q, wg_err *err) {
  int n = sh->nx;
  monodromy(sh, q);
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

/* ---- the corrector ------------------------------------------------------------------------ */

/* Newton from q->u (the predictor) on the shooting equations with the current phase and last
 * rows (sh->ph, ph_ref, sh->lr, lr_ref). want_S: the Jacobian's p column is wanted (p free or
 * a tangent to compute); cont: a continuation step (strict divergence tests). On success q->J
 * holds the Jacobian at (or within the tolerance of) the solution. */
static wg_status newton(shoot *sh, pt *q, int want_S, int cont, wg_err *err) {
  int n = sh->nx, N = sh->N, m = sh->m, nm = sh->nm, iT = sh->iT, iP = sh->iP;
  const wg_cont_opts *o = &sh->o;
  double nrm_prev = 0, nrm1 = 0, nrm2 = 0;
  int vmode = want_S ? FLOW_VAR_S : FLOW_VAR;
  wg_status st = WG_OK;
  int conv = 0, it;
  double nrm = 0;
  for (it = 1; it <= o->max_newton; it++) {
    if (o->jac == WG_SHOOT_VARIATIONAL || (o->jac == WG_SHOOT_BROYDEN && it == 1)) {
      st = flow(sh, q->u, vmode, NULL, sh->xT, q->J, err);
    } else {
      st = flow(sh, q->u, FLOW_X, sh->tx, sh->xT, NULL, err);
      sh->samp = sh->tx;
      if (st == WG_OK && o->jac == WG_SHOOT_FD)
        st = flow_fd(sh, q->u, sh->xT, q->J, want_S, sh->wamp, err);
    }
    if (st != WG_OK) break;
    for (int j = 0; j < m; j++) { /* phi_j - x_{j+1 mod m} */
      const double *xn = q->u + (size_t)((j + 1) % m) * n;
      for (int i = 0; i < n; i++) sh->r[(size_t)j * n + i] = sh->xT[(size_t)j * n + i] - xn[i];
    }
    double s1 = 0, s2 = 0;
    for (int i = 0; i < n; i++) s1 += sh->ph[i] * q->u[i];
    for (int i = 0; i < N; i++) s2 += sh->lr[i] * q->u[i];
    sh->r[nm] = s1 - sh->ph_ref;
    sh->r[nm + 1] = s2 - sh->lr_ref;
    if (o->jac == WG_SHOOT_BROYDEN && it > 1) {
      /* Broyden's update of the shooting block: B += (dF - B du) du^T / (du^T du), row block
       * j on its own unknowns dv_j = (dx_j, dT, dp) (the -I blocks are exact; for m = 1 dv is
       * all of du) */
      for (int j = 0; j < m; j++) {
        const double *bj = sh->b + (size_t)j * n;
        double dd = sh->b[iT] * sh->b[iT] + sh->b[iP] * sh->b[iP];
        for (int c = 0; c < n; c++) dd += bj[c] * bj[c];
        if (!(dd > 0)) continue;
        for (int i = j * n; i < (j + 1) * n; i++) {
          double bd = 0;
          for (int c = 0; c < N; c++) bd += q->J[i + (size_t)nm * c] * sh->b[c];
          sh->col[i] = (sh->r[i] - sh->rold[i] - bd) / dd;
        }
        for (int c = 0; c < N; c++) {
          if (c < nm && (c < j * n || c >= (j + 1) * n)) continue;
          for (int i = j * n; i < (j + 1) * n; i++)
            q->J[i + (size_t)nm * c] += sh->col[i] * sh->b[c];
        }
      }
    }
    memcpy(sh->rold, sh->r, (size_t)N * sizeof(double));
    for (int i = 0; i < N; i++) sh->b[i] = -sh->r[i];
    if ((st = solve(sh, q->J, sh->b, err)) != WG_OK) break;
    nrm = wnorm(sh, sh->b);
    if (!isfinite(nrm)) {
      st = wg_err_set(err, WG_ENONFINITE, "shooting: the Newton correction is not finite");
      break;
    }
    for (int i = 0; i < N; i++) q->u[i] += sh->b[i];
    sh->newton_its++;
    if (it == 1) nrm1 = nrm;
    if (it == 2) nrm2 = nrm;
    if (nrm <= o->newton_tol) {
      conv = 1;
      break;
    }
    if (it >= 2 && nrm > (cont ? 1.0 : 2.0) * nrm_prev) {
      st = wg_err_set(err, WG_ENOCONV,
                      "shooting: Newton diverges at p = %.10g (correction %.3g after %.3g)",
                      q->u[iP], nrm, nrm_prev);
      break;
    }
    if (cont && nrm > 1.0) {
      st = wg_err_set(err, WG_ENOCONV,
                      "shooting: Newton correction %.3g too large at p = %.10g", nrm,
                      q->u[iP]);
      break;
    }
    if (it >= 3 && nrm < 100 * o->newton_tol && nrm > 0.5 * nrm_prev) { /* noise floor */
      conv = 1;
      break;
    }
    if (!(q->u[iT] > 0)) {
      st = wg_err_set(err, WG_ENOCONV, "shooting: the period went negative (T = %g)", q->u[iT]);
      break;
    }
    nrm_prev = nrm;
  }
  if (st != WG_OK) return st;
  if (!conv)
    return wg_err_set(err, WG_ENOCONV,
                      "shooting: no convergence in %d Newton iterations at p = %.10g, T = "
                      "%.10g (last scaled correction %.3g, tolerance %.3g)",
                      o->max_newton, q->u[iP], q->u[iT], nrm, o->newton_tol);
  q->iters = it;
  q->kappa = it >= 2 && nrm1 > 0 ? nrm2 / nrm1 : 0.0;
  if (o->jac == WG_SHOOT_BROYDEN && it > 1) {
    /* the exact Jacobian at the solution, for the tangent and the multipliers */
    if ((st = flow(sh, q->u, vmode, NULL, sh->xT, q->J, err)) != WG_OK) return st;
  }
  return WG_OK;
}

/* Extremes, multipliers, stability of a converged point. */
static wg_status finish_point(shoot *sh, pt *q, wg_err *err) {
  /* the samples: one integration of the state alone at the converged u (the finite-difference
   * corrector's last base flow is one already) */
  if (sh->o.jac != WG_SHOOT_FD) {
    wg_status st = flow(sh, q->u, FLOW_X, sh->tx, sh->xT, NULL, err);
    if (st != WG_OK) return st;
    sh->samp = sh->tx;
  }
  q->amp = extremes(sh, q->xmax, q->xmin);
  return floquet(sh, q, err);
}

/* The tangent at q with the current phase row and last row lr (Eq. 16): [J; ph; lr] z = e_N,
 * then normalised (Eq. 17) in q's own weights; sets q->tz and q->tp (dp/ds). For natural
 * continuation (lr = e_p) the direction is kept with dp = dir. */
static wg_status tangent(shoot *sh, pt *q, int natural, int dir, wg_err *err) {
  int N = sh->N;
  memset(sh->z, 0, (size_t)N * sizeof(double));
  sh->z[N - 1] = natural ? (double)dir : 1.0;
  wg_status st = solve(sh, q->J, sh->z, err);
  if (st != WG_OK) return st;
  double *wsave = sh->b, wamp = sh->wamp; /* the weights of q, temporarily */
  memcpy(wsave, sh->w, (size_t)N * sizeof(double));
  set_weights(sh, q->u, q->amp);
  double a = wnorm(sh, sh->z);
  memcpy(sh->w, wsave, (size_t)N * sizeof(double));
  sh->wamp = wamp;
  if (!(a > 0) || !isfinite(a))
    return wg_err_set(err, WG_ESINGULAR, "shooting: degenerate tangent at p = %.10g",
                      q->u[N - 1]);
  for (int i = 0; i < N; i++) q->tz[i] = natural ? sh->z[i] : sh->z[i] / a;
  q->tp = sh->z[N - 1] / a;
  return WG_OK;
}

/* The phase row from a reference orbit (x0, f(x0), extremes): x0[k] fixed with k the component
 * of f largest relative to its amplitude (or opts.phase_index), or the Poincare condition. */
static void set_phase(shoot *sh, const double *x0, const double *f0, const double *xmax,
                      const double *xmin) {
  int n = sh->nx;
  memset(sh->ph, 0, (size_t)n * sizeof(double));
  if (sh->o.phase_integral) {
    double s = 0;
    for (int i = 0; i < n; i++) s += f0[i] * f0[i];
    s = sqrt(s);
    if (s > 0) {
      double ref = 0;
      for (int i = 0; i < n; i++) sh->ph[i] = f0[i] / s, ref += sh->ph[i] * x0[i];
      sh->ph_ref = ref;
      return;
    }
  }
  int k = sh->o.phase_index;
  if (k < 0) {
    double am = 0;
    for (int i = 0; i < n; i++) am = fmax(am, 0.5 * (xmax[i] - xmin[i]));
    double best = -1;
    k = 0;
    for (int i = 0; i < n; i++) {
      double sc = fmax(0.5 * (xmax[i] - xmin[i]), 1e-3 * am);
      double v = sc > 0 ? fabs(f0[i]) / sc : fabs(f0[i]);
      if (v > best) best = v, k = i;
    }
  }
  sh->ph[k] = 1.0;
  sh->ph_ref = x0[k];
}

static void set_last_fixed_p(shoot *sh, double p) {
  memset(sh->lr, 0, (size_t)sh->N * sizeof(double));
  sh->lr[sh->N - 1] = 1.0;
  sh->lr_ref = p;
}

/* ---- branch output ------------------------------------------------------------------------ */

static long push_pt(shoot *sh, wg_branch *b, long at, const pt *q, wg_label lab, wg_err *err) {
  return wg_branch_insert(b, at, q->u[sh->iP], q->u[sh->iT], q->u, q->xmax, q->xmin, q->mu,
                          q->mu_err, q->stable, q->iters, q->ds, q->tp, lab, err);
}

/* ---- the continuation loop ---------------------------------------------------------------- */

/* A corrector solve at arclength s from P along the step's rows (sh->ph, sh->lr; r . tz_P = 1
 * for pseudo-arclength, e_p . tz_P = dir for natural) into q, with its tangent. */
static wg_status correct_at(shoot *sh, const pt *P, double s, pt *q, int natural, wg_err *err) {
  int N = sh->N;
  double ref = 0;
  for (int i = 0; i < N; i++) {
    q->u[i] = P->u[i] + s * P->tz[i];
    ref += sh->lr[i] * q->u[i];
  }
  sh->lr_ref = ref;
  wg_status st = newton(sh, q, 1, 1, err);
  if (st != WG_OK) return st;
  if ((st = finish_point(sh, q, err)) != WG_OK) return st;
  if ((st = tangent(sh, q, natural, sh->o.dir, err)) != WG_OK) return st;
  q->ds = s;
  return WG_OK;
}

typedef struct step_ctx {
  int natural;
  double bp_P; /* det test at P with the step's rows */
} step_ctx;

static double test_value(shoot *sh, const pt *q, int type, double target) {
  switch (type) {
  case T_LP: return q->tp;
  case T_PD: return q->psi_pd;
  case T_NS: return q->psi_ns;
  case T_BP: return det_norm(sh, q->J);
  default: return q->u[sh->N - 1] - target;
  }
}

static int off_branch(const shoot *sh, const pt *P, double s, const pt *X, double devQ,
                      double sb) {
  double sq = 0;
  for (int i = 0; i < sh->N; i++) {
    double d = sh->w[i] * (X->u[i] - P->u[i] - s * P->tz[i]);
    sq += d * d;
  }
  return sqrt(sq) > 2.0 * devQ + 0.05 * fabs(sb);
}

/* Locates a zero of test `type` between P (s = 0, fa) and s = sb (fb) by Illinois regula falsi,
 * result in sh->X. */
static wg_status locate(shoot *sh, const pt *P, double sb, double fa, double fb, int type,
                        double target, int natural, wg_err *err) {
  double sa = 0, ftol = 0;
  int side = 0;
  if (type == T_UZ || type == T_EP) ftol = 1e-12 * fmax(1.0, fabs(target));
  wg_status st = WG_ENOCONV;
  int have = 0;
  /* a trial must stay on the branch: its distance from the predictor P + s tz at most that of
   * the step's end Q from its own predictor plus 5 % of the step (near a branch point the
   * nearly singular corrector can land on the other branch) */
  const pt *Qe = &sh->Q;
  double devQ = 0;
  {
    double sq = 0;
    for (int i = 0; i < sh->N; i++) {
      double d = sh->w[i] * (Qe->u[i] - P->u[i] - sb * P->tz[i]);
      sq += d * d;
    }
    devQ = sqrt(sq);
  }
  for (int it = 0; it < 40; it++) {
    double s = (fb != fa) ? sb - fb * (sb - sa) / (fb - fa) : 0.5 * (sa + sb);
    if (!(s > fmin(sa, sb) && s < fmax(sa, sb))) s = 0.5 * (sa + sb);
    wg_err e2;
    st = correct_at(sh, P, s, &sh->Y, natural, &e2);
    if (st == WG_OK && !natural && off_branch(sh, P, s, &sh->Y, devQ, sb)) st = WG_ENOCONV;
    if (st == WG_EINTR) {
      if (err) *err = e2;
      return st;
    }
    if (st != WG_OK) { /* try the midpoint once */
      s = 0.5 * (sa + sb);
      st = correct_at(sh, P, s, &sh->Y, natural, &e2);
      if (st == WG_OK && !natural && off_branch(sh, P, s, &sh->Y, devQ, sb)) st = WG_ENOCONV;
      if (st != WG_OK) {
        if (err) *err = e2;
        return have ? WG_OK : st; /* X: the last converged trial */
      }
    }
    pt_copy(&sh->X, &sh->Y, sh->nx, sh->nm);
    have = 1;
    double f = test_value(sh, &sh->X, type, target);
    if (!isfinite(f)) break;
    if (f == 0 || fabs(f) <= ftol) break;
    if ((f > 0) == (fb > 0)) {
      sb = s, fb = f;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      sa = s, fa = f;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
    if (fabs(sb - sa) <= 1e-9 * (1.0 + fabs(sb)) && type != T_UZ && type != T_EP) break;
    if (fabs(sb - sa) <= 1e-13 * (1.0 + fabs(sb))) break;
  }
  return have ? WG_OK : st;
}

/* ---- the branch point, exactly ------------------------------------------------------------
 *
 * The BP test function det [DG; lr] is located by locate() like the others, but its trials
 * cannot reach the branch point: there the bordered matrix is singular, and near it the
 * corrector's basin shrinks and trials land on the crossing branch (they are rejected; the last
 * converged trial stayed ~ 1e-3 of a multiplier away). The located trial is therefore refined by
 * Newton on a minimally augmented branch-point system (bordered test functions as in Govaerts,
 * Numerical Methods for Bifurcations of Dynamical Equilibria, SIAM 2000, with an unfolding
 * parameter beta), with G(u) = (shooting residuals, phase row) : R^N -> R^(N-1), DG its
 * (N-1) x N Jacobian:
 *
 *   G(u) + beta b = 0,  g_1(u) = 0,  g_2(u) = 0        (N + 1 equations in u, beta)
 *
 * where g = (g_1, g_2) solves the bordered system
 *
 *   [DG(u)  b] [V]   [0   ]
 *   [C^T    0] [g] = [I_2 ],   V = (v_1, v_2) (N x 2),
 *
 * and vanishes exactly where DG has a two-dimensional kernel (rank N - 2). The borders are fixed
 * at the start from the SVD of w_0 DG W^-1 at the trial: b is the left singular vector of the
 * smallest singular value (approximately spanning the complement of the range of DG at the
 * branch point), C = W (z_{N-1}, z_N) the right singular vectors of the two smallest (the
 * kernel plane: the branch tangent and the new branch's direction). The derivatives of g come
 * from the adjoint: with [w; h] solving [DG b; C^T 0]^T [w; h] = e_{N+1},
 *
 *   dg_k/du_i = -w^T (d DG / du_i) v_k = -w^T D^2G[v_k, e_i]
 *            ~= -w^T (DG(u + e v_k) - DG(u)) e_i / e,    e |W v_k| = 1e-6,
 *
 * i.e. one more variational flow per k (the second derivatives in the direction v_k for all
 * columns at once; the phase row is linear and drops out). The Newton matrix is
 *
 *   [DG       b]
 *   [dg_1/du  0]
 *   [dg_2/du  0]
 *
 * nonsingular at a nondegenerate branch point (beta unfolds it). At the solution beta is the
 * size of the numerical symmetry breaking of the integration (w_0 |beta| ~ 1e-13 on the Lee
 * airfoil cases): the point is accepted when w_0 |beta| <= 10 newton_tol, the corrections have
 * fallen below newton_tol, and its arclength lr . (u - u_P) lies inside the step (0, s_Q);
 * otherwise the located trial is kept, as before. The point's tangent is the last trial's
 * projected (in the scaled norm) on the kernel plane span(v_1, v_2). Cost: three variational
 * flows per iteration (2-3 iterations), once per branch point. */

/* The bordered system of bp_refine at J: M = [DG b; C^T 0] factored; V (L x 2) solves
 * M [V; g] = [0; I_2] (g in V[N], V[N + L]), wv solves M^T [w; h] = e_L; K (may be NULL) gets
 * [DG b] in its first N - 1 rows. */
static wg_status bp_bordered(shoot *sh, const double *J, const double *bb, const double *C,
                             double *M, double *K, lapack_int *ipiv, double *V, double *wv,
                             wg_err *err) {
  int n = sh->nx, N = sh->N, nm = sh->nm, L = N + 1, R = N - 1;
  memset(M, 0, (size_t)L * L * sizeof(double));
  for (int j = 0; j < N; j++) {
    for (int i = 0; i < nm; i++) M[i + (size_t)L * j] = J[i + (size_t)nm * j];
    M[nm + (size_t)L * j] = j < n ? sh->ph[j] : 0.0;
  }
  for (int i = 0; i < R; i++) M[i + (size_t)L * N] = bb[i];
  if (K) memcpy(K, M, (size_t)L * L * sizeof(double));
  for (int j = 0; j < N; j++) M[R + (size_t)L * j] = C[j], M[R + 1 + (size_t)L * j] = C[j + N];
  lapack_int info = LAPACKE_dgetrf_work(COL, L, L, M, L, ipiv);
  if (info != 0)
    return wg_err_set(err, WG_ESINGULAR,
                      "shooting: the bordered branch-point matrix is singular (info %d)",
                      (int)info);
  memset(V, 0, (size_t)2 * L * sizeof(double));
  V[R] = 1.0, V[R + 1 + (size_t)L] = 1.0;
  LAPACKE_dgetrs_work(COL, 'N', L, 2, M, L, ipiv, V, L);
  memset(wv, 0, (size_t)L * sizeof(double));
  wv[N] = 1.0;
  LAPACKE_dgetrs_work(COL, 'T', L, 1, M, L, ipiv, wv, L);
  return WG_OK;
}

/* Newton on the branch-point system above from the located trial q (in place; on failure q->u
 * is restored and the status returned). P is the step's start, sQ the step's arclength; beta_out
 * and g_out get w_0 |beta| and max |g_k| at the point. */
static wg_status bp_refine(shoot *sh, const pt *P, double sQ, pt *q, double *beta_out,
                           double *g_out, wg_err *err) {
  int n = sh->nx, N = sh->N, nm = sh->nm, m = sh->m, L = N + 1, R = N - 1;
  const wg_cont_opts *o = &sh->o;
  wg_status st = WG_OK;
  size_t nd = (size_t)N + (size_t)R * N + (size_t)R * R + (size_t)N * N + 2 * (size_t)N +
              (size_t)R + 2 * (size_t)N + 2 * (size_t)L * L + 3 * (size_t)L +
              (size_t)nm * N + (size_t)N + (size_t)L + (size_t)R + (size_t)nm;
  double *wk = calloc(nd, sizeof(double));
  lapack_int *ipiv = calloc((size_t)L, sizeof(lapack_int));
  if (!wk || !ipiv) {
    free(wk), free(ipiv);
    return wg_err_set(err, WG_ENOMEM, "shooting: out of memory for the branch-point system");
  }
  double *u0 = wk, *Ds = u0 + N, *U = Ds + (size_t)R * N, *VT = U + (size_t)R * R;
  double *sv = VT + (size_t)N * N, *sup = sv + N, *bb = sup + N, *C = bb + R;
  double *M = C + 2 * (size_t)N, *K = M + (size_t)L * L, *V = K + (size_t)L * L;
  double *wv = V + 2 * (size_t)L, *J1 = wv + L, *ue = J1 + (size_t)nm * N, *rhs = ue + N;
  double *G = rhs + L, *xe = G + R;
  memcpy(u0, q->u, (size_t)N * sizeof(double));
  double w0 = sh->w[0];
  for (int j = 0; j < N; j++) {
    for (int i = 0; i < nm; i++) Ds[i + (size_t)R * j] = w0 * q->J[i + (size_t)nm * j] / sh->w[j];
    Ds[nm + (size_t)R * j] = (j < n ? w0 * sh->ph[j] : 0.0) / sh->w[j];
  }
  lapack_int info = LAPACKE_dgesvd(COL, 'A', 'A', R, N, Ds, R, sv, U, R, VT, N, sup);
  if (info != 0) {
    st = wg_err_set(err, WG_ELAPACK, "shooting: dgesvd failed (info %d)", (int)info);
    goto done;
  }
  for (int i = 0; i < R; i++) bb[i] = U[i + (size_t)R * (R - 1)];
  for (int k = 0; k < 2; k++)
    for (int j = 0; j < N; j++) C[j + (size_t)N * k] = VT[(N - 2 + k) + (size_t)N * j] * sh->w[j];
  double beta = 0, nrm = 0, gmax;
  int conv = 0, it;
  for (it = 1; it <= o->max_newton && !conv; it++) {
    if ((st = flow(sh, q->u, FLOW_VAR_S, NULL, sh->xT, q->J, err)) != WG_OK) goto done;
    for (int j = 0; j < m; j++) {
      const double *xn = q->u + (size_t)((j + 1) % m) * n;
      for (int i = 0; i < n; i++) G[(size_t)j * n + i] = sh->xT[(size_t)j * n + i] - xn[i];
    }
    G[nm] = -sh->ph_ref;
    for (int i = 0; i < n; i++) G[nm] += sh->ph[i] * q->u[i];
    /* M = [DG b; C^T 0] into V, g, w; K = [DG b; dg/du 0] (its last two rows below) */
    if ((st = bp_bordered(sh, q->J, bb, C, M, K, ipiv, V, wv, err)) != WG_OK) goto done;
    for (int k = 0; k < 2; k++) {
      const double *Vk = V + (size_t)L * k;
      double e = 1e-6 / fmax(wnorm(sh, Vk), 1e-300);
      for (int i = 0; i < N; i++) ue[i] = q->u[i] + e * Vk[i];
      if ((st = flow(sh, ue, FLOW_VAR_S, NULL, xe, J1, err)) != WG_OK) goto done;
      for (int j = 0; j < N; j++) {
        double d = 0;
        for (int i = 0; i < nm; i++)
          d += wv[i] * (J1[i + (size_t)nm * j] - q->J[i + (size_t)nm * j]);
        K[R + k + (size_t)L * j] = -d / e;
      }
      rhs[R + k] = -Vk[N];
    }
    for (int i = 0; i < R; i++) rhs[i] = -(G[i] + beta * bb[i]);
    info = LAPACKE_dgesv_work(COL, L, 1, K, L, ipiv, rhs, L);
    if (info != 0) {
      st = wg_err_set(err, WG_ESINGULAR, "shooting: the branch-point system is singular");
      goto done;
    }
    nrm = wnorm(sh, rhs);
    if (!isfinite(nrm) || nrm > 0.5) {
      st = wg_err_set(err, WG_ENOCONV, "shooting: the branch-point Newton diverges (%.3g)", nrm);
      goto done;
    }
    for (int i = 0; i < N; i++) q->u[i] += rhs[i];
    beta += rhs[N];
    sh->newton_its++;
    conv = nrm <= o->newton_tol;
  }
  double s = 0;
  for (int i = 0; i < N; i++) s += sh->lr[i] * (q->u[i] - P->u[i]);
  if (!conv || !(w0 * fabs(beta) <= 10 * o->newton_tol) || !(s > 0 && s < sQ)) {
    st = wg_err_set(err, WG_ENOCONV,
                    "shooting: no branch point (converged %d, |beta| %.3g, s %.3g of %.3g)", conv,
                    w0 * fabs(beta), s, sQ);
    goto done;
  }
  /* the point: its Jacobian, extremes, multipliers; the tangent projected on span(v_1, v_2)
   * (V from the last iteration) */
  if ((st = flow(sh, q->u, FLOW_VAR_S, NULL, sh->xT, q->J, err)) != WG_OK) goto done;
  if ((st = bp_bordered(sh, q->J, bb, C, M, NULL, ipiv, V, wv, err)) != WG_OK) goto done;
  gmax = fmax(fabs(V[N]), fabs(V[N + (size_t)L]));
  if ((st = finish_point(sh, q, err)) != WG_OK) goto done;
  {
    double a11 = 0, a12 = 0, a22 = 0, r1 = 0, r2 = 0;
    for (int i = 0; i < N; i++) {
      double w2 = sh->w[i] * sh->w[i], v1 = V[i], v2 = V[i + (size_t)L];
      a11 += w2 * v1 * v1, a12 += w2 * v1 * v2, a22 += w2 * v2 * v2;
      r1 += w2 * v1 * q->tz[i], r2 += w2 * v2 * q->tz[i];
    }
    double det = a11 * a22 - a12 * a12;
    if (det > 0) {
      double c1 = (a22 * r1 - a12 * r2) / det, c2 = (a11 * r2 - a12 * r1) / det;
      for (int i = 0; i < N; i++) ue[i] = c1 * V[i] + c2 * V[i + (size_t)L];
      double a = wnorm(sh, ue);
      if (a > 0 && isfinite(a)) {
        for (int i = 0; i < N; i++) q->tz[i] = ue[i] / a;
        q->tp = q->tz[N - 1];
      }
    }
  }
  q->ds = s;
  q->iters = it - 1;
  *beta_out = w0 * fabs(beta);
  *g_out = gmax;
done:
  if (st != WG_OK) memcpy(q->u, u0, (size_t)N * sizeof(double));
  free(wk), free(ipiv);
  return st;
}

static int sgn_change(double a, double b) {
  return isfinite(a) && isfinite(b) && ((a > 0 && b < 0) || (a < 0 && b > 0));
}

typedef struct found {
  double s;
  int lab;
} found;

/* Finds and inserts the special points between P (already in the branch) and Q (not yet);
 * EP handled by the caller. k0 is the index where Q will go. */
static wg_status specials(shoot *sh, wg_branch *b, step_ctx *c, int *ns_on_q, wg_err *err) {
  pt *P = &sh->P, *Q = &sh->Q;
  const wg_cont_opts *o = &sh->o;
  int N = sh->N;
  long k0 = b->n;
  found fl[64];
  int nf = 0;
  double sQ = Q->ds;
  for (int type = T_LP; type <= T_UZ; type++) {
    int nt = type == T_UZ ? o->nuz : 1;
    for (int j = 0; j < nt; j++) {
      double fa, fb, target = 0;
      wg_label lab;
      if (type == T_UZ) {
        target = o->uz[j];
        fa = P->u[N - 1] - target, fb = Q->u[N - 1] - target, lab = WG_LB_UZ;
        if (fa == 0 || !sgn_change(fa, fb)) continue;
      } else {
        if (!o->detect) continue;
        if (type == T_LP) {
          if (c->natural) continue;
          fa = P->tp, fb = Q->tp, lab = WG_LB_LP;
          if (!sgn_change(fa, fb)) continue;
        } else if (type == T_PD) {
          fa = P->psi_pd, fb = Q->psi_pd, lab = WG_LB_PD;
          if (!sgn_change(fa, fb)) continue;
        } else if (type == T_NS) {
          lab = WG_LB_NS;
          if (P->nout_ns == Q->nout_ns) continue;
          fa = P->psi_ns, fb = Q->psi_ns;
          if (!sgn_change(fa, fb)) { /* not bracketed: mark the new point's side */
            if (nf < 64) fl[nf].s = sQ, fl[nf].lab = -lab, nf++;
            continue;
          }
        } else { /* BP */
          if (c->natural) continue;
          lab = WG_LB_BP;
          fa = c->bp_P, fb = det_norm(sh, Q->J);
          if (!sgn_change(fa, fb)) continue;
          if (sgn_change(P->tp, Q->tp)) continue;
        }
      }
      wg_status st = locate(sh, P, sQ, fa, fb, type, target, c->natural, err);
      if (st == WG_EINTR) return st;
      if (st != WG_OK) continue; /* not located: skip the label */
      if (type == T_BP) { /* the exact branch point from the located trial (kept on failure) */
        double beta = 0, g = 0;
        wg_err e3;
        pt_copy(&sh->Y, &sh->X, sh->nx, sh->nm);
        st = bp_refine(sh, P, sQ, &sh->Y, &beta, &g, &e3);
        if (st == WG_EINTR) {
          if (err) *err = e3;
          return st;
        }
        if (st == WG_OK) pt_copy(&sh->X, &sh->Y, sh->nx, sh->nm);
      }
      double s = sh->X.ds;
      int pos = 0;
      for (int i = 0; i < nf; i++)
        if (fl[i].lab > 0 && fl[i].s < s) pos++;
      if (push_pt(sh, b, k0 + pos, &sh->X, lab, err) < 0) return err ? err->status : WG_ENOMEM;
      if (nf < 64) fl[nf].s = s, fl[nf].lab = lab, nf++;
    }
  }
  /* an NS whose test function does not bracket (a pair formed on the real axis in between):
   * the label goes on Q itself */
  *ns_on_q = 0;
  for (int i = 0; i < nf; i++)
    if (fl[i].lab < 0) *ns_on_q = 1;
  return WG_OK;
}

/* The shooting problem run by the continuation iterator (iter.h): the current point sh->P, the
 * trial sh->Q. */
typedef struct shprob {
  shoot *sh;
  step_ctx c;
  double amp_max;  /* the largest amplitude on the branch so far */
} shprob;

/* The step's rows from P: phase, weights, the arclength row (or p fixed). */
static void sh_begin(void *ctx) {
  shprob *q = ctx;
  shoot *sh = q->sh;
  const wg_cont_opts *o = &sh->o;
  int n = sh->nx, N = sh->N;
  pt *P = &sh->P;
  shift_vec(sh, P);
  set_phase(sh, P->u, sh->fx, P->xmax, P->xmin);
  set_weights(sh, P->u, P->amp);
  {
    /* P's tangent solves P's old phase row; (f(x0), 0, 0) is in the kernel of the shooting
     * Jacobian (a shift along the orbit), so adding the multiple of it that satisfies the
     * new row keeps a tangent. Without this, a change of the phase row (another state
     * fixed) leaves the new tangent's orientation to its f component, which the arclength
     * row then reads as the direction of travel: the branch can turn back on itself at a
     * regular point (seen on the freeplay branch near U* = 0.99). */
    const double *fP = sh->fx; /* (f(x_0), ..., f(x_{m-1})) */
    double pf = 0, ptz = 0;
    for (int i = 0; i < n; i++) pf += sh->ph[i] * fP[i], ptz += sh->ph[i] * P->tz[i];
    if (fabs(pf) > 0)
      for (int i = 0; i < sh->nm; i++) P->tz[i] -= ptz / pf * fP[i];
  }
  if (q->c.natural) {
    memset(sh->lr, 0, (size_t)N * sizeof(double));
    sh->lr[N - 1] = 1.0;
  } else {
    double a = wnorm(sh, P->tz);
    for (int i = 0; i < N; i++) P->tz[i] /= a;
    for (int i = 0; i < N; i++) sh->lr[i] = sh->w[i] * sh->w[i] * P->tz[i];
    if (o->detect) q->c.bp_P = det_norm(sh, P->J);
  }
}

static wg_status sh_correct(void *ctx, double ds, double *kappa, int *fatal, wg_err *err) {
  shprob *q = ctx;
  shoot *sh = q->sh;
  int N = sh->N;
  pt *P = &sh->P, *Q = &sh->Q;
  wg_status st = correct_at(sh, P, ds, Q, q->c.natural, err);
  if (st == WG_OK && !q->c.natural) {
    /* reject steps that turn the tangent by more than ~25 degrees */
    double d = 0, qa = 0;
    for (int i = 0; i < N; i++) {
      d += sh->w[i] * P->tz[i] * sh->w[i] * Q->tz[i];
      qa += sh->w[i] * Q->tz[i] * sh->w[i] * Q->tz[i];
    }
    if (d < 0.9 * sqrt(qa) && ds > 2 * sh->o.dsmin)
      return wg_err_set(err, WG_ENOCONV, "the tangent turned by %.0f degrees",
                        acos(fmax(-1.0, fmin(1.0, d / sqrt(qa)))) * 180 / M_PI);
  }
  if (st == WG_EINTR) *fatal = 1;
  *kappa = Q->kappa;
  return st;
}

static double sh_param(void *ctx, int trial) {
  const shoot *sh = ((shprob *)ctx)->sh;
  return trial ? sh->Q.u[sh->N - 1] : sh->P.u[sh->N - 1];
}

static double sh_period(void *ctx, int trial) {
  const shoot *sh = ((shprob *)ctx)->sh;
  return trial ? sh->Q.u[sh->iT] : sh->P.u[sh->iT];
}

/* The point on the bound by regula falsi on p - bound (kept off it if that fails). */
static wg_status sh_bound(void *ctx, double bound, wg_err *err) {
  shprob *q = ctx;
  shoot *sh = q->sh;
  int N = sh->N;
  pt *P = &sh->P;
  wg_status st = locate(sh, P, sh->Q.ds, P->u[N - 1] - bound, sh->Q.u[N - 1] - bound, T_EP,
                        bound, q->c.natural, err);
  if (st == WG_EINTR) return st;
  if (st == WG_OK) pt_swap(&sh->Q, &sh->X);
  return WG_OK;
}

static wg_status sh_events(void *ctx, wg_branch *b, wg_label *lab, wg_err *err) {
  shprob *q = ctx;
  int ns_on_q = 0;
  wg_status st = specials(q->sh, b, &q->c, &ns_on_q, err);
  *lab = ns_on_q ? WG_LB_NS : WG_LB_NONE;
  return st;
}

static wg_status sh_push(void *ctx, wg_branch *b, wg_label lab, wg_err *err) {
  shoot *sh = ((shprob *)ctx)->sh;
  if (push_pt(sh, b, b->n, &sh->Q, lab, err) < 0) return err->status;
  return WG_OK;
}

/* The cycle has shrunk onto an equilibrium: the branch ends at a Hopf point (going on would
 * only trace the mirror image of the branch through zero amplitude). */
static int sh_stop(void *ctx, wg_branch *b, char *reason, size_t len) {
  shprob *q = ctx;
  shoot *sh = q->sh;
  const pt *Q = &sh->Q;
  q->amp_max = fmax(q->amp_max, Q->amp);
  if (!(Q->amp < 1e-6 * q->amp_max)) return 0;
  b->label[b->n - 1] = WG_LB_EP;
  snprintf(reason, len,
           "the cycle shrank onto an equilibrium (a Hopf point) at p = %.10g: amplitude "
           "%.3g, %.3g at most on the branch",
           Q->u[sh->N - 1], Q->amp, q->amp_max);
  return 1;
}

static void sh_advance(void *ctx) {
  shoot *sh = ((shprob *)ctx)->sh;
  pt_swap(&sh->P, &sh->Q);
}

/* Follows the branch from sh->P (converged, with tangent), appending to b. */
static void run(shoot *sh, wg_branch *b, wg_err *err) {
  shprob q = {.sh = sh, .c = {.natural = sh->o.natural, .bp_P = NAN}, .amp_max = sh->P.amp};
  wg_cont_problem pb = {.ctx = &q, .begin = sh_begin, .correct = sh_correct,
                        .param = sh_param, .period = sh_period, .bound = sh_bound,
                        .events = sh_events, .push = sh_push, .stop = sh_stop,
                        .advance = sh_advance, .label_last_ep = 0};
  wg_cont_par par;
  wg_cont_par_from_opts(&sh->o, &par);
  wg_err e2;
  wg_err_clear(&e2);
  (void)wg_cont_iterate(&pb, &par, b, &e2);
  /* the system is left at the last point's parameter */
  if (b->n > 0) set_p(sh, b->p[b->n - 1], &e2);
  (void)err;
}

/* ---- public entry points ------------------------------------------------------------------- */

/* One plain integration of the guess: its samples choose the phase row and the weights. */
static wg_status probe(shoot *sh, const double *u, pt *q, wg_err *err) {
  wg_status st = flow(sh, u, FLOW_X, sh->tx, sh->xT, NULL, err);
  if (st != WG_OK) return st;
  sh->samp = sh->tx;
  q->amp = extremes(sh, q->xmax, q->xmin);
  return WG_OK;
}

/* The fixed-p corrector from the guess (x0, T) at the system's p into sh->P. */
static wg_status correct_start(shoot *sh, const double *x0, double T, int want_S, wg_err *err) {
  int n = sh->nx, N = sh->N;
  pt *q = &sh->P;
  q->u[sh->iT] = T;
  q->u[sh->iP] = sh->s->p[sh->ip];
  wg_status st = WG_OK;
  if (sh->o.segment_starts) { /* the caller's (checked by check_segment_starts) */
    memcpy(q->u, sh->o.segment_starts, (size_t)sh->nm * sizeof(double));
  } else {
    memcpy(q->u, x0, (size_t)n * sizeof(double));
    st = init_segments(sh, q->u, err);
  }
  if (st != WG_OK) return st;
  if ((st = probe(sh, q->u, q, err)) != WG_OK) return st;
  if ((st = wg_system_f(sh->s, 0.0, q->u, sh->col, err)) != WG_OK) return st;
  set_phase(sh, q->u, sh->col, q->xmax, q->xmin);
  set_weights(sh, q->u, q->amp);
  set_last_fixed_p(sh, q->u[N - 1]);
  if ((st = newton(sh, q, want_S, 0, err)) != WG_OK) {
    if (sh->o.segment_starts && err) { /* say where the failing guess came from */
      size_t l = strlen(err->msg);
      snprintf(err->msg + l, sizeof err->msg - l,
               " (from the caller's %d segment starts: are they x(j T0 / m) of one orbit?)",
               sh->m);
    }
    return st;
  }
  if ((st = finish_point(sh, q, err)) != WG_OK) return st;
  double xm = 0;
  for (int i = 0; i < n; i++) xm = fmax(xm, fabs(q->u[i]));
  if (q->amp <= 1e-9 * fmax(1.0, xm))
    return wg_err_set(err, WG_ENOCONV,
                      "shooting: the orbit collapsed onto an equilibrium (amplitude %.3g) at p "
                      "= %.10g",
                      q->amp, q->u[N - 1]);
  q->ds = 0;
  return WG_OK;
}

static wg_status check_guess(const wg_system *s, const double *x0, double T, wg_err *err) {
  if (!x0) return wg_err_set(err, WG_EARG, "cont: no initial state x0");
  for (int i = 0; i < s->nx; i++)
    if (!isfinite(x0[i]))
      return wg_err_set(err, WG_EARG, "cont: x0[%d] = %g is not finite", i, x0[i]);
  if (!(T > 0) || !isfinite(T))
    return wg_err_set(err, WG_EARG, "cont: the period guess T0 = %g must be positive", T);
  return WG_OK;
}

wg_status wg_lco_correct(wg_system *s, double *x0, double *T, const wg_cont_opts *o,
                         double complex *mu, int *iters, wg_err *err) {
  wg_status st = check_opts(s, o, err);
  if (st != WG_OK) return st;
  if (!T) return wg_err_set(err, WG_EARG, "cont: no period T");
  if ((st = check_guess(s, x0, *T, err)) != WG_OK) return st;
  if ((st = check_segment_starts(s, o, x0, "wg_lco_correct", err)) != WG_OK) return st;
  shoot *sh = shoot_new(s, o, err);
  if (!sh) return err ? err->status : WG_ENOMEM;
  st = correct_start(sh, x0, *T, 0, err);
  if (st == WG_OK) {
    memcpy(x0, sh->P.u, (size_t)s->nx * sizeof(double));
    *T = sh->P.u[sh->iT];
    if (mu) memcpy(mu, sh->P.mu, (size_t)s->nx * sizeof(double complex));
    if (iters) *iters = sh->P.iters;
  }
  shoot_free(sh);
  return st;
}

static void fill_stats(shoot *sh, wg_branch *b, long nfev0) {
  b->newton_iterations = sh->newton_its;
  b->flows = sh->flows;
  b->rhs_evals = sh->s->nfev - nfev0;
}

/* The common end of every branch start: the first point q inserted at row `at` with label lab,
 * the continuation run, the statistics. WG_OK, or the insertion's error (nothing run). */
static wg_status push_and_run(shoot *sh, wg_branch *b, long at, const pt *q, wg_label lab,
                              long nfev0, wg_err *err) {
  if (push_pt(sh, b, at, q, lab, err) < 0) return err ? err->status : WG_ENOMEM;
  run(sh, b, err);
  fill_stats(sh, b, nfev0);
  return WG_OK;
}

wg_status wg_cont_lco(wg_system *s, const double *x0, double T0, const wg_cont_opts *o,
                      wg_branch **out, wg_err *err) {
  if (!out) return wg_err_set(err, WG_EARG, "cont: no output branch pointer");
  *out = NULL;
  wg_status st = check_opts(s, o, err);
  if (st != WG_OK) return st;
  if ((st = check_segment_starts(s, o, x0, "wg_cont_lco", err)) != WG_OK) return st;
  if (!x0 && o->segment_starts) x0 = o->segment_starts; /* x_0 is row 0 */
  if ((st = check_guess(s, x0, T0, err)) != WG_OK) return st;
  double p0 = s->p[o->ip];
  if (p0 < o->pmin || p0 > o->pmax)
    return wg_err_set(err, WG_EARG, "cont: the start p = %g lies outside [pmin, pmax] = [%g, %g]",
                      p0, o->pmin, o->pmax);
  shoot *sh = shoot_new(s, o, err);
  if (!sh) return err ? err->status : WG_ENOMEM;
  long nfev0 = s->nfev;
  wg_branch *b = wg_branch_new(WG_BRANCH_LCO, s->nx, s->pname[o->ip], err);
  if (!b) {
    shoot_free(sh);
    return err ? err->status : WG_ENOMEM;
  }
  if ((st = correct_start(sh, x0, T0, 1, err)) != WG_OK) goto fail;
  /* the first tangent: [J; ph; e_p] t = [0; 0; dir] (the branch starts in direction dir) */
  set_last_fixed_p(sh, sh->P.u[sh->iP]);
  if ((st = tangent(sh, &sh->P, o->natural, o->dir, err)) != WG_OK) goto fail;
  if (!o->natural && o->dir < 0)
    for (int i = 0; i < sh->N; i++) sh->P.tz[i] = -sh->P.tz[i];
  if (!o->natural) sh->P.tp = o->dir * fabs(sh->P.tp);
  if ((st = push_and_run(sh, b, 0, &sh->P, WG_LB_EP, nfev0, err)) != WG_OK) goto fail;
  shoot_free(sh);
  *out = b;
  return WG_OK;
fail:
  shoot_free(sh);
  wg_branch_free(b);
  return st;
}

wg_status wg_cont_lco_from_hopf(wg_system *s, const wg_hopf *h, double eps,
                                const wg_cont_opts *o, wg_branch **out, wg_err *err) {
  if (!out) return wg_err_set(err, WG_EARG, "cont: no output branch pointer");
  *out = NULL;
  wg_status st = check_opts(s, o, err);
  if (st != WG_OK) return st;
  if ((st = no_segment_starts(o, "wg_cont_lco_from_hopf", err)) != WG_OK) return st;
  if (!h || !h->x || !h->vr || !h->vi)
    return wg_err_set(err, WG_EARG, "cont: no Hopf point (or no eigenvector)");
  if (h->nx != s->nx)
    return wg_err_set(err, WG_EDIM, "cont: the Hopf point has %d states, the system %d", h->nx,
                      s->nx);
  if (!(h->omega > 0) || !isfinite(h->omega) || !isfinite(h->p))
    return wg_err_set(err, WG_EARG, "cont: the Hopf point's omega = %g must be positive",
                      h->omega);
  if (!(eps >= 0) || !isfinite(eps))
    return wg_err_set(err, WG_EARG, "cont: eps = %g must be >= 0", eps);
  int n = s->nx, N = n + 2;
  double vr2 = 0, vi2 = 0, xm = 0;
  for (int i = 0; i < n; i++) {
    vr2 += h->vr[i] * h->vr[i], vi2 += h->vi[i] * h->vi[i];
    xm = fmax(xm, fabs(h->x[i]));
  }
  if (!(vr2 > 0) || !(vi2 > 0))
    return wg_err_set(err, WG_EARG, "cont: the Hopf eigenvector's real or imaginary part is 0");
  if (eps == 0) eps = 1e-3 * fmax(1.0, xm) / sqrt(vr2 + vi2);
  shoot *sh = shoot_new(s, o, err);
  if (!sh) return err ? err->status : WG_ENOMEM;
  N = sh->N;
  long nfev0 = s->nfev;
  wg_branch *b = wg_branch_new(WG_BRANCH_LCO, n, s->pname[o->ip], err);
  if (!b) {
    shoot_free(sh);
    return err ? err->status : WG_ENOMEM;
  }
  double TH = 2 * M_PI / h->omega;
  /* point 0: the Hopf point itself (amplitude 0) */
  if (wg_branch_push(b, h->p, TH, h->x, h->x, h->x, NULL, NAN, -1, 0, 0.0, 0.0, WG_LB_HB, err) <
      0) {
    st = err ? err->status : WG_ENOMEM;
    goto fail;
  }
  /* The first cycle: seed Eq. 13, x(t) = x_H + eps (vr cos wt - vi sin wt), T = 2 pi / w, at
   * t = 0. Newton on (x0, T, p) with the Poincare phase row vi . (x0 - x_guess) = 0 (vi is
   * the guess's velocity direction at t = 0) and the amplitude row
   * vr . (x0 - x_H) = eps |vr|^2: a pseudo-arclength step of length eps from the Hopf point
   * along its tangent (vr, dT = 0, dp = 0). The side of p is the one where the cycle exists
   * (the sign of the first Lyapunov coefficient): opts.dir does not choose it. */
  pt *q = &sh->P;
  double ref = 0, lref = 0, vin = sqrt(vi2);
  memset(sh->lr, 0, (size_t)N * sizeof(double));
  for (int i = 0; i < n; i++) {
    q->u[i] = h->x[i] + eps * h->vr[i];
    sh->ph[i] = h->vi[i] / vin;
    ref += sh->ph[i] * q->u[i];
    sh->lr[i] = h->vr[i] / sqrt(vr2);
    lref += sh->lr[i] * q->u[i];
  }
  /* multiple shooting: the segment starts from the same guess at t_j */
  for (int j = 1; j < sh->m; j++) {
    double wt = h->omega * seg_time(sh, TH, j), c = cos(wt), sn = sin(wt);
    for (int i = 0; i < n; i++)
      q->u[(size_t)j * n + i] = h->x[i] + eps * (h->vr[i] * c - h->vi[i] * sn);
  }
  sh->ph_ref = ref;
  sh->lr_ref = lref;
  q->u[sh->iT] = TH;
  q->u[sh->iP] = h->p;
  if ((st = set_p(sh, h->p, err)) != WG_OK) goto fail;
  q->amp = eps * sqrt(vr2 + vi2);
  set_weights(sh, q->u, q->amp);
  {
    wg_err e2;
    wg_err_clear(&e2);
    if ((st = newton(sh, q, 1, 0, &e2)) != WG_OK) {
      wg_err_set(err, st,
                 "cont: the first cycle from the Hopf point at p = %.10g did not converge "
                 "(eps = %.3g): %.160s",
                 h->p, eps, e2.msg);
      goto fail;
    }
  }
  if ((st = finish_point(sh, q, err)) != WG_OK) goto fail;
  /* its tangent, increasing amplitude: [J; e_k; vr] t = [0; 0; 1] with the regular phase
   * row of the continuation */
  shift_vec(sh, q);
  set_phase(sh, q->u, sh->fx, q->xmax, q->xmin);
  if (o->natural) {
    set_last_fixed_p(sh, q->u[N - 1]);
    int dir = q->u[N - 1] >= h->p ? 1 : -1;
    sh->o.dir = dir;
    if ((st = tangent(sh, q, 1, dir, err)) != WG_OK) goto fail;
  } else {
    if ((st = tangent(sh, q, 0, 1, err)) != WG_OK) goto fail;
  }
  q->ds = eps;
  if ((st = push_and_run(sh, b, b->n, q, WG_LB_NONE, nfev0, err)) != WG_OK) goto fail;
  shoot_free(sh);
  *out = b;
  return WG_OK;
fail:
  shoot_free(sh);
  wg_branch_free(b);
  return st;
}

wg_status wg_lco_flow(wg_system *s, const double *x0, double T, const wg_cont_opts *o,
                      double *xT, double *Phi, double *S, wg_err *err) {
  wg_status st = check_opts(s, o, err);
  if (st != WG_OK) return st;
  if ((st = check_guess(s, x0, T, err)) != WG_OK) return st;
  if (!xT) return wg_err_set(err, WG_EARG, "cont: no output xT");
  wg_cont_opts o1 = *o;
  o1.segments = 1; /* the flow map over the whole of [0, T], whatever the segments */
  o1.segment_starts = NULL, o1.nsegment_starts = 0;
  shoot *sh = shoot_new(s, &o1, err);
  if (!sh) return err ? err->status : WG_ENOMEM;
  int n = s->nx;
  memcpy(sh->P.u, x0, (size_t)n * sizeof(double));
  sh->P.u[n] = T;
  sh->P.u[n + 1] = s->p[o->ip];
  int mode = S ? FLOW_VAR_S : (Phi ? FLOW_VAR : FLOW_X);
  st = flow(sh, sh->P.u, mode, NULL, xT, sh->P.J, err);
  if (st == WG_OK && Phi) {
    memcpy(Phi, sh->P.J, (size_t)n * n * sizeof(double));
    for (int i = 0; i < n; i++) Phi[i + (size_t)n * i] += 1.0;
  }
  if (st == WG_OK && S) memcpy(S, sh->P.J + (size_t)n * (n + 1), (size_t)n * sizeof(double));
  shoot_free(sh);
  return st;
}

/* ---- branch switching at BP and PD points ---------------------------------------------------
 *
 * At a branch point the kernel of the shooting Jacobian with its phase row, DF = [Phi - I,
 * f(x0), S; ph^T 0 0] ((nx + 1) x (nx + 2)), is two-dimensional: the old branch's tangent t1 and
 * the new branch's t2. Both are taken from the SVD of DF W^-1 (W the weights of the scaled
 * norm): the two right singular vectors of the smallest singular values span the kernel; t1 is
 * the secant of the old branch through the neighbouring points (projected on that plane) and t2
 * the unit vector of the plane orthogonal to it (AUTO's choice; exact for a symmetric pitchfork,
 * whose new branch leaves perpendicularly). At a period doubling the same is done for the
 * doubled period: the orbit traversed twice solves the shooting equations over 2T, and the
 * kernel over 2T holds the old branch's tangent (dx0, 2 dT, dp) and (v, 0, 0), v the
 * eigenvector of the monodromy for -1 (plus a shift along f). The first point of the new branch
 * solves the shooting equations with the phase row and the row t2^T W^2 (u - u_B) = ds, from
 * the predictor u_B + ds t2 (o->dir = -1: -ds, the other half-branch). */
wg_status wg_cont_lco_switch(wg_system *s, const wg_branch *br, long k, const wg_cont_opts *o,
                             wg_branch **out, wg_err *err) {
  if (!out) return wg_err_set(err, WG_EARG, "cont: no output branch pointer");
  *out = NULL;
  wg_status st = check_opts(s, o, err);
  if (st != WG_OK) return st;
  if ((st = no_segment_starts(o, "wg_cont_lco_switch", err)) != WG_OK) return st;
  if (!br || br->kind != WG_BRANCH_LCO)
    return wg_err_set(err, WG_EARG, "cont: switching needs a branch of limit cycles");
  if (br->nx != s->nx)
    return wg_err_set(err, WG_EDIM, "cont: the branch has %d states, the system %d", br->nx,
                      s->nx);
  if (k < 0 || k >= br->n)
    return wg_err_set(err, WG_EARG, "cont: point %ld is not on the branch (0 .. %ld)", k,
                      br->n - 1);
  if (strcmp(br->param, s->pname[o->ip]) != 0)
    return wg_err_set(err, WG_EARG, "cont: the branch is in %s, the options' parameter is %s",
                      br->param, s->pname[o->ip]);
  int n = s->nx, N = n + 2;
  if (!(br->T[k] > 0) || br->label[k] == WG_LB_HB)
    return wg_err_set(err, WG_EARG, "cont: point %ld is not a cycle", k);
  /* BP or PD: the label, else the nontrivial real multiplier nearest +-1 */
  int pd = br->label[k] == WG_LB_PD;
  if (br->label[k] != WG_LB_PD && br->label[k] != WG_LB_BP) {
    const double complex *mu = br->mu + (size_t)k * n;
    double dm = INFINITY, dp = INFINITY;
    int it = 0;
    for (int i = 1; i < n; i++)
      if (cabs(mu[i] - 1.0) < cabs(mu[it] - 1.0)) it = i;
    for (int i = 0; i < n; i++) {
      if (fabs(cimag(mu[i])) > 1e-8) continue;
      dm = fmin(dm, fabs(creal(mu[i]) + 1));
      if (i != it) dp = fmin(dp, fabs(creal(mu[i]) - 1));
    }
    if (!(fmin(dm, dp) < 0.1))
      return wg_err_set(err, WG_EARG,
                        "cont: point %ld has no real multiplier near +1 or -1 (label '%s'): "
                        "not a branch point or period doubling",
                        k, wg_label_name((wg_label)br->label[k]));
    pd = dm < dp;
  }
  double p0 = s->p[o->ip];
  shoot *sh = shoot_new(s, o, err);
  if (!sh) return err ? err->status : WG_ENOMEM;
  N = sh->N;
  int nm = sh->nm, iT = sh->iT, iP = sh->iP;
  long nfev0 = s->nfev;
  wg_branch *b = wg_branch_new(WG_BRANCH_LCO, n, s->pname[o->ip], err);
  double *M = calloc((size_t)(nm + 1) * N, sizeof(double));
  double *sv = calloc((size_t)N, sizeof(double));
  double *VT = calloc((size_t)N * N, sizeof(double)), *sup = calloc((size_t)N, sizeof(double));
  double *t1 = calloc((size_t)N, sizeof(double)), *t2 = calloc((size_t)N, sizeof(double));
  double *ua = calloc((size_t)N, sizeof(double)), *ub = calloc((size_t)N, sizeof(double));
  if (!b || !M || !sv || !VT || !sup || !t1 || !t2 || !ua || !ub) {
    if (b) wg_err_set(err, WG_ENOMEM, "cont: out of memory for branch switching");
    st = err ? err->status : WG_ENOMEM;
    goto done;
  }
  pt *B = &sh->X, *q = &sh->P;
  double fac = pd ? 2.0 : 1.0;
  /* the old branch's secant through the neighbours (multiple shooting: each neighbour's
   * segment starts by integration from its x_0, over the doubled period for a PD) */
  {
    long ka = k > 0 ? k - 1 : k, kb = k + 1 < br->n ? k + 1 : k;
    if (ka == kb) {
      st = wg_err_set(err, WG_EARG, "cont: a branch of one point has no direction");
      goto done;
    }
    memcpy(ua, br->x + (size_t)ka * n, (size_t)n * sizeof(double));
    memcpy(ub, br->x + (size_t)kb * n, (size_t)n * sizeof(double));
    ua[iT] = fac * br->T[ka], ua[iP] = br->p[ka];
    ub[iT] = fac * br->T[kb], ub[iP] = br->p[kb];
    if ((st = init_segments(sh, ua, err)) != WG_OK) goto done;
    if ((st = init_segments(sh, ub, err)) != WG_OK) goto done;
    for (int i = 0; i < N; i++) t1[i] = ub[i] - ua[i];
  }
  memcpy(B->u, br->x + (size_t)k * n, (size_t)n * sizeof(double));
  B->u[iT] = fac * br->T[k];
  B->u[iP] = br->p[k];
  if ((st = init_segments(sh, B->u, err)) != WG_OK) goto done;
  /* the Jacobian, extremes and multipliers at the branch point (over 2T for a PD) */
  if ((st = flow(sh, B->u, FLOW_VAR_S, NULL, sh->xT, B->J, err)) != WG_OK) goto done;
  if ((st = finish_point(sh, B, err)) != WG_OK) goto done;
  shift_vec(sh, B);
  set_phase(sh, B->u, sh->fx, B->xmax, B->xmin);
  set_weights(sh, B->u, B->amp);
  /* M = [J; ph 0 0] W^-1 */
  for (int j = 0; j < N; j++) {
    for (int i = 0; i < nm; i++)
      M[i + (size_t)(nm + 1) * j] = B->J[i + (size_t)nm * j] / sh->w[j];
    M[nm + (size_t)(nm + 1) * j] = j < n ? sh->ph[j] / sh->w[j] : 0.0;
  }
  lapack_int info =
      LAPACKE_dgesvd(COL, 'N', 'A', nm + 1, N, M, nm + 1, sv, NULL, 1, VT, N, sup);
  if (info != 0) {
    st = wg_err_set(err, WG_ELAPACK, "cont: dgesvd of the shooting Jacobian failed (info %d)",
                    (int)info);
    goto done;
  }
  {
    /* the kernel plane: rows N-2, N-1 of VT; z1 = W t1 projected on it, z2 orthogonal */
    double a1 = 0, a2 = 0, nz = 0;
    for (int i = 0; i < N; i++) {
      double z = sh->w[i] * t1[i];
      a1 += VT[(N - 2) + (size_t)N * i] * z;
      a2 += VT[(N - 1) + (size_t)N * i] * z;
    }
    nz = sqrt(a1 * a1 + a2 * a2);
    if (!(nz > 0)) a1 = 1, a2 = 0, nz = 1;
    double c1 = -a2 / nz, c2 = a1 / nz, big = 0;
    for (int i = 0; i < N; i++) {
      t2[i] = c1 * VT[(N - 2) + (size_t)N * i] + c2 * VT[(N - 1) + (size_t)N * i];
      /* the sign from the components single shooting has (x_0, T, p) */
      if ((i < n || i >= nm) && fabs(t2[i]) > fabs(big)) big = t2[i];
    }
    double sg = (big < 0 ? -1.0 : 1.0) * o->dir; /* largest scaled component positive */
    for (int i = 0; i < N; i++) t2[i] = sg * t2[i] / sh->w[i];
  }
  /* point 0: the branch point (PD: the doubled orbit) */
  B->ds = 0, B->tp = 0;
  if (push_pt(sh, b, 0, B, pd ? WG_LB_PD : WG_LB_BP, err) < 0) {
    st = err ? err->status : WG_ENOMEM;
    goto done;
  }
  /* the first point of the new branch */
  {
    double ref = 0;
    for (int i = 0; i < N; i++) {
      q->u[i] = B->u[i] + o->ds * t2[i];
      sh->lr[i] = sh->w[i] * sh->w[i] * t2[i];
      ref += sh->lr[i] * q->u[i];
    }
    sh->lr_ref = ref;
    wg_err e2;
    wg_err_clear(&e2);
    if ((st = newton(sh, q, 1, 0, &e2)) != WG_OK) {
      wg_err_set(err, st,
                 "cont: no cycle on the new branch at distance ds = %g from the %s point at "
                 "p = %.10g: %.160s",
                 o->ds, pd ? "PD" : "BP", B->u[N - 1], e2.msg);
      goto done;
    }
    if ((st = finish_point(sh, q, err)) != WG_OK) goto done;
    /* its tangent, along t2: [J; ph; W^2 t2] z = e_N */
    shift_vec(sh, q);
    set_phase(sh, q->u, sh->fx, q->xmax, q->xmin);
    if ((st = tangent(sh, q, 0, 1, err)) != WG_OK) goto done;
    q->ds = o->ds;
    if (push_pt(sh, b, b->n, q, WG_LB_NONE, err) < 0) {
      st = err ? err->status : WG_ENOMEM;
      goto done;
    }
  }
  run(sh, b, err);
  fill_stats(sh, b, nfev0);
  *out = b;
  b = NULL;
  st = WG_OK;
done:
  if (st != WG_OK) set_p(sh, p0, NULL);
  shoot_free(sh);
  wg_branch_free(b);
  free(M), free(sv), free(VT), free(sup), free(t1), free(t2), free(ua), free(ub);
  return st;
}
