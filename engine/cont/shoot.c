/* Limit cycles by shooting, with pseudo-arclength continuation (Dimitriadis 2008, Sec. II).
 *
 * Unknowns u = (x0[nx], T, p), N = nx + 2 of them. Equations (Dimitriadis 2008 Eqs. 8-10, 14-15):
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
 * guess of Dimitriadis 2008 Eq. 13 at every t_j. Broyden's update acts on each block row's own columns
 * (x_j, T, p: the -I blocks are exact). Branch switching works on the same unknowns (the
 * kernel of the block-cyclic Jacobian). Branch rows keep x_0 only. m = 1 is the single
 * shooting above, operation for operation.
 *
 * Workspaces (steppers, trajectories, matrices, point records) are allocated once per call.
 *
 * The code is in three files (shoot.h): this one (the problem, its corrector, the entry
 * points), shoot_flow.c (the flow map and the Floquet multipliers), shoot_bif.c (event
 * location, the branch point, branch switching).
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
#include "shoot.h"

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

void wg_sh_pt_copy(pt *d, const pt *a, int nx, int nm) {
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

void wg_sh_shoot_free(shoot *sh) {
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
wg_status wg_sh_check_opts(const wg_system *s, const wg_cont_opts *o, wg_err *err) {
  if (!s) return wg_err_set(err, WG_EARG, "cont: no system");
  if (!o) return wg_err_set(err, WG_EARG, "cont: no options");
  if (s->nx <= 0) return wg_err_set(err, WG_EARG, "cont: the system has %d states", s->nx);
  if (o->ip < 0 || o->ip >= s->np)
    return wg_err_set(err, WG_EARG, "cont: ip = %d is not a parameter of %s (it has %d)",
                      o->ip, s->name, s->np);
  wg_status st = wg_cont_par_check(o, 0, "cont", err);
  if (st != WG_OK) return st;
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
wg_status wg_sh_no_segment_starts(const wg_cont_opts *o, const char *fn, wg_err *err) {
  if (o->segment_starts || o->nsegment_starts)
    return wg_err_set(err, WG_EARG,
                      "%s: segment_starts is for a start from an orbit (wg_cont_lco, "
                      "wg_lco_correct), not for this start",
                      fn);
  return WG_OK;
}

shoot *wg_sh_shoot_new(wg_system *s, const wg_cont_opts *o, wg_err *err) {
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
  sh->aug->free_impl = wg_sh_aug_free;
  sh->aug->f = wg_sh_aug_f;
  sh->ai->s = s, sh->ai->nx = n, sh->ai->ip = o->ip;
  sh->nsw = s->nsw > 0 && s->sw != NULL && s->mode != NULL ? s->nsw : 0;
  if (sh->nsw > 0) { /* forward the switching functions and modes (x part only) */
    sh->aug->nsw = sh->nsw;
    sh->aug->mode = s->mode;
    sh->aug->sw = wg_sh_aug_sw;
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
  wg_sh_shoot_free(sh);
  return NULL;
}

/* ---- the corrector ------------------------------------------------------------------------ */

/* Newton from q->u (the predictor) on the shooting equations with the current phase and last
 * rows (sh->ph, ph_ref, sh->lr, lr_ref). want_S: the Jacobian's p column is wanted (p free or
 * a tangent to compute); cont: a continuation step (strict divergence tests). On success q->J
 * holds the Jacobian at (or within the tolerance of) the solution. */
wg_status wg_sh_newton(shoot *sh, pt *q, int want_S, int cont, wg_err *err) {
  int n = sh->nx, N = sh->N, m = sh->m, nm = sh->nm, iT = sh->iT, iP = sh->iP;
  const wg_cont_opts *o = &sh->o;
  double nrm_prev = 0, nrm1 = 0, nrm2 = 0;
  int vmode = want_S ? FLOW_VAR_S : FLOW_VAR;
  wg_status st = WG_OK;
  int conv = 0, it;
  double nrm = 0;
  for (it = 1; it <= o->max_newton; it++) {
    if (o->jac == WG_SHOOT_VARIATIONAL || (o->jac == WG_SHOOT_BROYDEN && it == 1)) {
      st = wg_sh_flow(sh, q->u, vmode, NULL, sh->xT, q->J, err);
    } else {
      st = wg_sh_flow(sh, q->u, FLOW_X, sh->tx, sh->xT, NULL, err);
      sh->samp = sh->tx;
      if (st == WG_OK && o->jac == WG_SHOOT_FD)
        st = wg_sh_flow_fd(sh, q->u, sh->xT, q->J, want_S, sh->wamp, err);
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
    if ((st = wg_sh_solve(sh, q->J, sh->b, err)) != WG_OK) break;
    nrm = wg_sh_wnorm(sh, sh->b);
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
    if ((st = wg_sh_flow(sh, q->u, vmode, NULL, sh->xT, q->J, err)) != WG_OK) return st;
  }
  return WG_OK;
}

/* Extremes, multipliers, stability of a converged point. */
wg_status wg_sh_finish_point(shoot *sh, pt *q, wg_err *err) {
  /* the samples: one integration of the state alone at the converged u (the finite-difference
   * corrector's last base flow is one already) */
  if (sh->o.jac != WG_SHOOT_FD) {
    wg_status st = wg_sh_flow(sh, q->u, FLOW_X, sh->tx, sh->xT, NULL, err);
    if (st != WG_OK) return st;
    sh->samp = sh->tx;
  }
  q->amp = wg_sh_extremes(sh, q->xmax, q->xmin);
  return wg_sh_floquet(sh, q, err);
}

/* The tangent at q with the current phase row and last row lr (Eq. 16): [J; ph; lr] z = e_N,
 * then normalised (Eq. 17) in q's own weights; sets q->tz and q->tp (dp/ds). For natural
 * continuation (lr = e_p) the direction is kept with dp = dir. */
wg_status wg_sh_tangent(shoot *sh, pt *q, int natural, int dir, wg_err *err) {
  int N = sh->N;
  memset(sh->z, 0, (size_t)N * sizeof(double));
  sh->z[N - 1] = natural ? (double)dir : 1.0;
  wg_status st = wg_sh_solve(sh, q->J, sh->z, err);
  if (st != WG_OK) return st;
  double *wsave = sh->b, wamp = sh->wamp; /* the weights of q, temporarily */
  memcpy(wsave, sh->w, (size_t)N * sizeof(double));
  wg_sh_set_weights(sh, q->u, q->amp);
  double a = wg_sh_wnorm(sh, sh->z);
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
void wg_sh_set_phase(shoot *sh, const double *x0, const double *f0, const double *xmax,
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

long wg_sh_push_pt(shoot *sh, wg_branch *b, long at, const pt *q, wg_label lab, wg_err *err) {
  return wg_branch_insert(b, at, q->u[sh->iP], q->u[sh->iT], q->u, q->xmax, q->xmin, q->mu,
                          q->mu_err, q->stable, q->iters, q->ds, q->tp, lab, err);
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
  wg_sh_shift_vec(sh, P);
  wg_sh_set_phase(sh, P->u, sh->fx, P->xmax, P->xmin);
  wg_sh_set_weights(sh, P->u, P->amp);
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
    double a = wg_sh_wnorm(sh, P->tz);
    for (int i = 0; i < N; i++) P->tz[i] /= a;
    for (int i = 0; i < N; i++) sh->lr[i] = sh->w[i] * sh->w[i] * P->tz[i];
    if (o->detect) q->c.bp_P = wg_sh_det_norm(sh, P->J);
  }
}

static wg_status sh_correct(void *ctx, double ds, double *kappa, int *fatal, wg_err *err) {
  shprob *q = ctx;
  shoot *sh = q->sh;
  int N = sh->N;
  pt *P = &sh->P, *Q = &sh->Q;
  wg_status st = wg_sh_correct_at(sh, P, ds, Q, q->c.natural, err);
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
  wg_status st = wg_sh_locate(sh, P, sh->Q.ds, P->u[N - 1] - bound, sh->Q.u[N - 1] - bound, T_EP,
                        bound, q->c.natural, err);
  if (st == WG_EINTR) return st;
  if (st == WG_OK) pt_swap(&sh->Q, &sh->X);
  return WG_OK;
}

static wg_status sh_events(void *ctx, wg_branch *b, wg_label *lab, wg_err *err) {
  shprob *q = ctx;
  int ns_on_q = 0;
  wg_status st = wg_sh_specials(q->sh, b, &q->c, &ns_on_q, err);
  *lab = ns_on_q ? WG_LB_NS : WG_LB_NONE;
  return st;
}

static wg_status sh_push(void *ctx, wg_branch *b, wg_label lab, wg_err *err) {
  shoot *sh = ((shprob *)ctx)->sh;
  if (wg_sh_push_pt(sh, b, b->n, &sh->Q, lab, err) < 0) return err->status;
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

static void sh_problem(shprob *q, wg_cont_problem *pb) {
  shoot *sh = q->sh;
  *q = (shprob){.sh = sh, .c = {.natural = sh->o.natural, .bp_P = NAN}, .amp_max = sh->P.amp};
  *pb = (wg_cont_problem){.ctx = q, .begin = sh_begin, .correct = sh_correct,
                          .param = sh_param, .period = sh_period, .bound = sh_bound,
                          .events = sh_events, .push = sh_push, .stop = sh_stop,
                          .advance = sh_advance, .label_last_ep = 0};
}

/* Follows the branch from sh->P (converged, with tangent), appending to b. */
void wg_sh_run(shoot *sh, wg_branch *b, wg_err *err) {
  shprob q = {.sh = sh};
  wg_cont_problem pb;
  sh_problem(&q, &pb);
  wg_cont_par par;
  wg_cont_par_from_opts(&sh->o, &par);
  wg_err e2;
  wg_err_clear(&e2);
  (void)wg_cont_iterate(&pb, &par, b, &e2);
  /* the system is left at the last point's parameter */
  if (b->n > 0) wg_sh_set_p(sh, b->p[b->n - 1], &e2);
  (void)err;
}

/* ---- public entry points ------------------------------------------------------------------- */

/* One plain integration of the guess: its samples choose the phase row and the weights. */
static wg_status probe(shoot *sh, const double *u, pt *q, wg_err *err) {
  wg_status st = wg_sh_flow(sh, u, FLOW_X, sh->tx, sh->xT, NULL, err);
  if (st != WG_OK) return st;
  sh->samp = sh->tx;
  q->amp = wg_sh_extremes(sh, q->xmax, q->xmin);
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
    st = wg_sh_init_segments(sh, q->u, err);
  }
  if (st != WG_OK) return st;
  if ((st = probe(sh, q->u, q, err)) != WG_OK) return st;
  if ((st = wg_system_f(sh->s, 0.0, q->u, sh->col, err)) != WG_OK) return st;
  wg_sh_set_phase(sh, q->u, sh->col, q->xmax, q->xmin);
  wg_sh_set_weights(sh, q->u, q->amp);
  set_last_fixed_p(sh, q->u[N - 1]);
  if ((st = wg_sh_newton(sh, q, want_S, 0, err)) != WG_OK) {
    if (sh->o.segment_starts && err) { /* say where the failing guess came from */
      size_t l = strlen(err->msg);
      snprintf(err->msg + l, sizeof err->msg - l,
               " (from the caller's %d segment starts: are they x(j T0 / m) of one orbit?)",
               sh->m);
    }
    return st;
  }
  if ((st = wg_sh_finish_point(sh, q, err)) != WG_OK) return st;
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
  wg_status st = wg_sh_check_opts(s, o, err);
  if (st != WG_OK) return st;
  if (!T) return wg_err_set(err, WG_EARG, "cont: no period T");
  if ((st = check_guess(s, x0, *T, err)) != WG_OK) return st;
  if ((st = check_segment_starts(s, o, x0, "wg_lco_correct", err)) != WG_OK) return st;
  shoot *sh = wg_sh_shoot_new(s, o, err);
  if (!sh) return err ? err->status : WG_ENOMEM;
  st = correct_start(sh, x0, *T, 0, err);
  if (st == WG_OK) {
    memcpy(x0, sh->P.u, (size_t)s->nx * sizeof(double));
    *T = sh->P.u[sh->iT];
    if (mu) memcpy(mu, sh->P.mu, (size_t)s->nx * sizeof(double complex));
    if (iters) *iters = sh->P.iters;
  }
  wg_sh_shoot_free(sh);
  return st;
}

void wg_sh_fill_stats(shoot *sh, wg_branch *b, long nfev0) {
  b->newton_iterations = sh->newton_its;
  b->flows = sh->flows;
  b->rhs_evals = sh->s->nfev - nfev0;
}

/* The start of a branch from an orbit: *shp, *bp with the first point pushed (and nothing run),
 * or an error with both NULL. */
static wg_status lco_setup(wg_system *s, const double *x0, double T0, const wg_cont_opts *o,
                           shoot **shp, wg_branch **bp, long *nfev, wg_err *err) {
  *shp = NULL, *bp = NULL;
  wg_status st = wg_sh_check_opts(s, o, err);
  if (st != WG_OK) return st;
  if ((st = check_segment_starts(s, o, x0, "wg_cont_lco", err)) != WG_OK) return st;
  if (!x0 && o->segment_starts) x0 = o->segment_starts; /* x_0 is row 0 */
  if ((st = check_guess(s, x0, T0, err)) != WG_OK) return st;
  double p0 = s->p[o->ip];
  if (p0 < o->pmin || p0 > o->pmax)
    return wg_err_set(err, WG_EARG, "cont: the start p = %g lies outside [pmin, pmax] = [%g, %g]",
                      p0, o->pmin, o->pmax);
  shoot *sh = wg_sh_shoot_new(s, o, err);
  if (!sh) return err ? err->status : WG_ENOMEM;
  long nfev0 = s->nfev;
  wg_branch *b = wg_branch_new(WG_BRANCH_LCO, s->nx, s->pname[o->ip], err);
  if (!b) {
    wg_sh_shoot_free(sh);
    return err ? err->status : WG_ENOMEM;
  }
  if ((st = correct_start(sh, x0, T0, 1, err)) != WG_OK) goto fail;
  /* the first tangent: [J; ph; e_p] t = [0; 0; dir] (the branch starts in direction dir) */
  set_last_fixed_p(sh, sh->P.u[sh->iP]);
  if ((st = wg_sh_tangent(sh, &sh->P, o->natural, o->dir, err)) != WG_OK) goto fail;
  if (!o->natural && o->dir < 0)
    for (int i = 0; i < sh->N; i++) sh->P.tz[i] = -sh->P.tz[i];
  if (!o->natural) sh->P.tp = o->dir * fabs(sh->P.tp);
  if (wg_sh_push_pt(sh, b, 0, &sh->P, WG_LB_EP, err) < 0) {
    st = err ? err->status : WG_ENOMEM;
    goto fail;
  }
  *shp = sh, *bp = b, *nfev = nfev0;
  return WG_OK;
fail:
  wg_sh_shoot_free(sh);
  wg_branch_free(b);
  return st;
}

/* The start of a branch from a Hopf point, as lco_setup. */
static wg_status hopf_setup(wg_system *s, const wg_hopf *h, double eps, const wg_cont_opts *o,
                            shoot **shp, wg_branch **bp, long *nfev, wg_err *err) {
  *shp = NULL, *bp = NULL;
  wg_status st = wg_sh_check_opts(s, o, err);
  if (st != WG_OK) return st;
  if ((st = wg_sh_no_segment_starts(o, "wg_cont_lco_from_hopf", err)) != WG_OK) return st;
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
  shoot *sh = wg_sh_shoot_new(s, o, err);
  if (!sh) return err ? err->status : WG_ENOMEM;
  N = sh->N;
  long nfev0 = s->nfev;
  wg_branch *b = wg_branch_new(WG_BRANCH_LCO, n, s->pname[o->ip], err);
  if (!b) {
    wg_sh_shoot_free(sh);
    return err ? err->status : WG_ENOMEM;
  }
  double TH = 2 * M_PI / h->omega;
  /* point 0: the Hopf point itself (amplitude 0) */
  if (wg_branch_push(b, h->p, TH, h->x, h->x, h->x, NULL, NAN, -1, 0, 0.0, 0.0, WG_LB_HB, err) <
      0) {
    st = err ? err->status : WG_ENOMEM;
    goto fail;
  }
  /* The first cycle: Dimitriadis 2008 Eq. 13, x(t) = x_H + eps (vr cos wt - vi sin wt), T = 2 pi / w, at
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
    double wt = h->omega * wg_sh_seg_time(sh, TH, j), c = cos(wt), sn = sin(wt);
    for (int i = 0; i < n; i++)
      q->u[(size_t)j * n + i] = h->x[i] + eps * (h->vr[i] * c - h->vi[i] * sn);
  }
  sh->ph_ref = ref;
  sh->lr_ref = lref;
  q->u[sh->iT] = TH;
  q->u[sh->iP] = h->p;
  if ((st = wg_sh_set_p(sh, h->p, err)) != WG_OK) goto fail;
  q->amp = eps * sqrt(vr2 + vi2);
  wg_sh_set_weights(sh, q->u, q->amp);
  {
    wg_err e2;
    wg_err_clear(&e2);
    if ((st = wg_sh_newton(sh, q, 1, 0, &e2)) != WG_OK) {
      wg_err_set(err, st,
                 "cont: the first cycle from the Hopf point at p = %.10g did not converge "
                 "(eps = %.3g): %.160s",
                 h->p, eps, e2.msg);
      goto fail;
    }
  }
  if ((st = wg_sh_finish_point(sh, q, err)) != WG_OK) goto fail;
  /* its tangent, increasing amplitude: [J; e_k; vr] t = [0; 0; 1] with the regular phase
   * row of the continuation */
  wg_sh_shift_vec(sh, q);
  wg_sh_set_phase(sh, q->u, sh->fx, q->xmax, q->xmin);
  if (o->natural) {
    set_last_fixed_p(sh, q->u[N - 1]);
    int dir = q->u[N - 1] >= h->p ? 1 : -1;
    sh->o.dir = dir;
    if ((st = wg_sh_tangent(sh, q, 1, dir, err)) != WG_OK) goto fail;
  } else {
    if ((st = wg_sh_tangent(sh, q, 0, 1, err)) != WG_OK) goto fail;
  }
  q->ds = eps;
  if (wg_sh_push_pt(sh, b, b->n, q, WG_LB_NONE, err) < 0) {
    st = err ? err->status : WG_ENOMEM;
    goto fail;
  }
  *shp = sh, *bp = b, *nfev = nfev0;
  return WG_OK;
fail:
  wg_sh_shoot_free(sh);
  wg_branch_free(b);
  return st;
}

/* The one-call forms: the start, then the iterator to the end. */
static wg_status run_all(wg_status st, shoot *sh, wg_branch *b, long nfev0, wg_branch **out,
                         wg_err *err) {
  if (st != WG_OK) return st;
  wg_sh_run(sh, b, err);
  wg_sh_fill_stats(sh, b, nfev0);
  wg_sh_shoot_free(sh);
  *out = b;
  return WG_OK;
}

wg_status wg_cont_lco(wg_system *s, const double *x0, double T0, const wg_cont_opts *o,
                      wg_branch **out, wg_err *err) {
  if (!out) return wg_err_set(err, WG_EARG, "cont: no output branch pointer");
  *out = NULL;
  shoot *sh;
  wg_branch *b;
  long nfev0 = 0;
  wg_status st = lco_setup(s, x0, T0, o, &sh, &b, &nfev0, err);
  return run_all(st, sh, b, nfev0, out, err);
}

wg_status wg_cont_lco_from_hopf(wg_system *s, const wg_hopf *h, double eps,
                                const wg_cont_opts *o, wg_branch **out, wg_err *err) {
  if (!out) return wg_err_set(err, WG_EARG, "cont: no output branch pointer");
  *out = NULL;
  shoot *sh;
  wg_branch *b;
  long nfev0 = 0;
  wg_status st = hopf_setup(s, h, eps, o, &sh, &b, &nfev0, err);
  return run_all(st, sh, b, nfev0, out, err);
}

/* ---- the resumable form (wagner.cont.steps) ---- */
struct wg_cont_run {
  shoot *sh;
  wg_branch *b;
  int own_b;
  long nfev0;
  shprob q;
  wg_cont_iter it;
};

static wg_status run_new(wg_status st, shoot *sh, wg_branch *b, long nfev0, wg_cont_run **out,
                         wg_err *err) {
  if (st != WG_OK) return st;
  wg_cont_run *r = calloc(1, sizeof *r);
  if (!r) {
    wg_sh_shoot_free(sh);
    wg_branch_free(b);
    return wg_err_set(err, WG_ENOMEM, "cont: out of memory");
  }
  r->sh = sh, r->b = b, r->own_b = 1, r->nfev0 = nfev0;
  r->q.sh = sh;
  wg_cont_problem pb;
  sh_problem(&r->q, &pb);
  wg_cont_par par;
  wg_cont_par_from_opts(&sh->o, &par);
  par.progress = NULL; /* the caller's loop is the progress */
  wg_cont_iter_init(&r->it, &pb, &par, b);
  wg_sh_fill_stats(sh, b, nfev0);
  *out = r;
  return WG_OK;
}

wg_status wg_cont_lco_begin(wg_system *s, const double *x0, double T0, const wg_hopf *h,
                            double eps, const wg_cont_opts *o, wg_cont_run **out,
                            wg_err *err) {
  if (!out) return wg_err_set(err, WG_EARG, "cont: no output run pointer");
  *out = NULL;
  shoot *sh;
  wg_branch *b;
  long nfev0 = 0;
  wg_status st = h ? hopf_setup(s, h, eps, o, &sh, &b, &nfev0, err)
                   : lco_setup(s, x0, T0, o, &sh, &b, &nfev0, err);
  return run_new(st, sh, b, nfev0, out, err);
}

int wg_cont_run_step(wg_cont_run *r, wg_err *err) {
  if (!r || r->it.done) return 0;
  int more = wg_cont_iter_step(&r->it, err);
  wg_sh_fill_stats(r->sh, r->b, r->nfev0);
  if (!more && r->b->n > 0) {
    /* the system is left at the last point's parameter, as by the one-call form */
    wg_err e2;
    wg_err_clear(&e2);
    wg_sh_set_p(r->sh, r->b->p[r->b->n - 1], &e2);
  }
  return more;
}

wg_branch *wg_cont_run_branch(const wg_cont_run *r) { return r ? r->b : NULL; }

void wg_cont_run_disown(wg_cont_run *r) {
  if (r) r->own_b = 0;
}

int wg_cont_run_done(const wg_cont_run *r) { return !r || r->it.done; }

void wg_cont_run_free(wg_cont_run *r) {
  if (!r) return;
  wg_sh_shoot_free(r->sh);
  if (r->own_b) wg_branch_free(r->b);
  free(r);
}

wg_status wg_lco_flow(wg_system *s, const double *x0, double T, const wg_cont_opts *o,
                      double *xT, double *Phi, double *S, wg_err *err) {
  wg_status st = wg_sh_check_opts(s, o, err);
  if (st != WG_OK) return st;
  if ((st = check_guess(s, x0, T, err)) != WG_OK) return st;
  if (!xT) return wg_err_set(err, WG_EARG, "cont: no output xT");
  wg_cont_opts o1 = *o;
  o1.segments = 1; /* the flow map over the whole of [0, T], whatever the segments */
  o1.segment_starts = NULL, o1.nsegment_starts = 0;
  shoot *sh = wg_sh_shoot_new(s, &o1, err);
  if (!sh) return err ? err->status : WG_ENOMEM;
  int n = s->nx;
  memcpy(sh->P.u, x0, (size_t)n * sizeof(double));
  sh->P.u[n] = T;
  sh->P.u[n + 1] = s->p[o->ip];
  int mode = S ? FLOW_VAR_S : (Phi ? FLOW_VAR : FLOW_X);
  st = wg_sh_flow(sh, sh->P.u, mode, NULL, xT, sh->P.J, err);
  if (st == WG_OK && Phi) {
    memcpy(Phi, sh->P.J, (size_t)n * n * sizeof(double));
    for (int i = 0; i < n; i++) Phi[i + (size_t)n * i] += 1.0;
  }
  if (st == WG_OK && S) memcpy(S, sh->P.J + (size_t)n * (n + 1), (size_t)n * sizeof(double));
  wg_sh_shoot_free(sh);
  return st;
}

