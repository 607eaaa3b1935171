/* Fixed points of a Poincare map, continued in a parameter (cont.h, wg_cont_pmap): a small
 * problem run by the continuation iterator (iter.h), written as the example of how a problem is
 * added (docs/design-notes.md, "Architecture: continuation").
 *
 * The section is x_k = c crossed in the direction dir (+1: x_k increasing). A point on it is
 * given by its other nx - 1 states y; the return map P(y; p) integrates from (y, x_k = c) with
 * the system's integrator (o->method, rtol, atol) and the section's event location
 * (wg_ode_opts.poincare_*) to the first crossing after t = 0, and drops x_k. The unknowns of a
 * step are y at the fixed p = p_prev + dir ds (natural-parameter continuation, o->dir the
 * direction): Newton on G(y) = P(y) - y = 0,
 *     (DP - I) dy = -G,   DP by forward differences of P (h_i = sqrt(eps) (1 + |y_i|)),
 * solved by LAPACK (dgesv), converged when max_i |dy_i| / (1 + |y_i|) <= tol. The predictor
 * is the secant through the last two points. The multipliers are the eigenvalues of DP at
 * the fixed point (dgeev; nx - 1 of them, the Floquet multipliers of the periodic orbit
 * through it other than the trivial 1, which is appended), stable when all |mu| < 1; the row's
 * T is the return time. Events: none beyond the iterator's EP and the bounds.
 */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "iter.h"
#include "wagner/cont.h"

typedef struct pmprob {
  wg_system *s;
  const wg_cont_opts *o;
  int n, m, k; /* states, m = n - 1 unknowns, the section's state */
  double c;
  wg_ode *ode;
  wg_traj *tr;
  double tmax;
  double *y, *yp, *yt, *pt, *G, *DP, *A, *x, *wr, *wi, *scr; /* m or m*m each */
  lapack_int *ipiv;
  double p, pprev, ptrial, T, Ttrial, dsprev;
  int iters, have_prev;
} pmprob;

/* P(y) into out (m), the return time into *T. */
static wg_status pmap(pmprob *q, const double *y, double *out, double *T, wg_err *err) {
  int n = q->n, k = q->k;
  for (int i = 0, j = 0; i < n; i++) q->x[i] = i == k ? q->c : y[j++];
  q->tr->n = 0, q->tr->nev = 0;
  wg_status st = wg_ode_init(q->ode, 0.0, q->x, err);
  double t = 0, chunk = q->tmax / 16;
  while (st == WG_OK) {
    for (long e = 0; e < q->tr->nev; e++)
      if (q->tr->ev[e].index == -1 && q->tr->ev[e].t > 1e-9 * q->tmax) {
        const double *xe = q->tr->ex + (size_t)e * (size_t)n;
        for (int i = 0, j = 0; i < n; i++)
          if (i != k) out[j++] = xe[i];
        *T = q->tr->ev[e].t;
        return WG_OK;
      }
    if (t >= q->tmax)
      return wg_err_set(err, WG_ENOCONV, "pmap: no return to the section x%d = %g within "
                        "tmax = %g", k + 1, q->c, q->tmax);
    t = fmin(t + chunk, q->tmax);
    st = wg_ode_advance(q->ode, t, q->tr, err);
  }
  return st;
}

/* Newton on P(y) - y = 0 at the system's current p from y (updated). */
static wg_status newton(pmprob *q, double *y, int max_iter, double *kappa, wg_err *err) {
  int m = q->m;
  double d1 = 0, T;
  wg_status st;
  *kappa = 0, q->iters = 0;
  for (int it = 0; it < max_iter; it++) {
    if ((st = pmap(q, y, q->G, &T, err)) != WG_OK) return st;
    for (int j = 0; j < m; j++) {
      double h = sqrt(DBL_EPSILON) * (1 + fabs(y[j])), yj = y[j], Tj;
      y[j] = yj + h;
      st = pmap(q, y, q->DP + (size_t)j * m, &Tj, err);
      y[j] = yj;
      if (st != WG_OK) return st;
      for (int i = 0; i < m; i++) q->DP[(size_t)j * m + i] = (q->DP[(size_t)j * m + i] - q->G[i]) / h;
    }
    memcpy(q->A, q->DP, (size_t)m * m * sizeof *q->A);
    for (int i = 0; i < m; i++) q->A[(size_t)i * m + i] -= 1.0, q->scr[i] = y[i] - q->G[i];
    if (LAPACKE_dgesv(LAPACK_COL_MAJOR, m, 1, q->A, m, q->ipiv, q->scr, m) != 0)
      return wg_err_set(err, WG_ESINGULAR, "pmap: DP - I is singular (a multiplier 1)");
    double sc = 0, l2 = 0;
    for (int i = 0; i < m; i++) {
      y[i] += q->scr[i];
      sc = fmax(sc, fabs(q->scr[i]) / (1 + fabs(y[i]))), l2 += q->scr[i] * q->scr[i];
    }
    q->iters = it + 1;
    if (!isfinite(sc)) return wg_err_set(err, WG_ENONFINITE, "pmap: the correction is not finite");
    if (it == 0) d1 = sqrt(l2);
    if (it == 1 && d1 > 0) *kappa = sqrt(l2) / d1;
    if (sc <= q->o->newton_tol) return pmap(q, y, q->G, &q->Ttrial, err);
  }
  return wg_err_set(err, WG_ENOCONV, "pmap: no convergence in %d Newton iterations at p = %g",
                    max_iter, q->ptrial);
}

static wg_status pm_solve_at(pmprob *q, double p, double *kappa, wg_err *err) {
  wg_status st = wg_system_set_param(q->s, q->o->ip, p, err);
  q->ptrial = p;
  return st == WG_OK ? newton(q, q->yt, q->o->max_newton, kappa, err) : st;
}

static wg_status pm_correct(void *ctx, double ds, double *kappa, int *fatal, wg_err *err) {
  pmprob *q = ctx;
  int m = q->m;
  for (int i = 0; i < m; i++) /* the secant predictor */
    q->yt[i] = q->y[i] + (q->have_prev ? (q->y[i] - q->yp[i]) * ds / q->dsprev : 0.0);
  q->dsprev = ds;
  wg_status st = pm_solve_at(q, q->p + q->o->dir * ds, kappa, err);
  if (st == WG_EINTR) *fatal = 1;
  return st;
}

static void pm_reject(void *ctx) {
  pmprob *q = ctx;
  wg_err e;
  wg_system_set_param(q->s, q->o->ip, q->p, &e);
}

static double pm_param(void *ctx, int trial) {
  const pmprob *q = ctx;
  return trial ? q->ptrial : q->p;
}

static double pm_period(void *ctx, int trial) {
  const pmprob *q = ctx;
  return trial ? q->Ttrial : q->T;
}

static wg_status pm_bound(void *ctx, double bound, wg_err *err) {
  double kappa;
  return pm_solve_at(ctx, bound, &kappa, err);
}

static wg_status pm_events(void *ctx, wg_branch *b, wg_label *lab, wg_err *err) {
  (void)ctx, (void)b, (void)err;
  *lab = WG_LB_NONE;
  return WG_OK;
}

static wg_status pm_push(void *ctx, wg_branch *b, wg_label lab, wg_err *err) {
  pmprob *q = ctx;
  int n = q->n, m = q->m, stable = 1;
  double complex mu[n];
  memcpy(q->A, q->DP, (size_t)m * m * sizeof *q->A);
  if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', m, q->A, m, q->wr, q->wi, NULL, 1, NULL, 1) != 0)
    return wg_err_set(err, WG_ENOCONV, "pmap: dgeev failed");
  for (int i = 0; i < m; i++) {
    mu[i] = q->wr[i] + I * q->wi[i];
    if (!(cabs(mu[i]) < 1)) stable = 0;
  }
  mu[m] = 1.0;
  for (int i = 1; i < n; i++) /* by decreasing |mu| (n is small) */
    for (int j = i; j > 0 && cabs(mu[j]) > cabs(mu[j - 1]); j--) {
      double complex t = mu[j];
      mu[j] = mu[j - 1], mu[j - 1] = t;
    }
  for (int i = 0, j = 0; i < n; i++) q->x[i] = i == q->k ? q->c : q->yt[j++];
  if (wg_branch_push(b, q->ptrial, q->Ttrial, q->x, NULL, NULL, mu, 0.0, stable, q->iters,
                     q->dsprev, q->o->dir, lab, err) < 0)
    return WG_ENOMEM;
  return WG_OK;
}

static void pm_advance(void *ctx) {
  pmprob *q = ctx;
  memcpy(q->yp, q->y, (size_t)q->m * sizeof *q->y);
  memcpy(q->y, q->yt, (size_t)q->m * sizeof *q->y);
  q->pprev = q->p, q->p = q->ptrial, q->T = q->Ttrial, q->have_prev = 1;
}

wg_status wg_cont_pmap(wg_system *s, const double *x0, int k, double c, int dir, double tmax,
                       const wg_cont_opts *o, wg_branch **out, wg_err *err) {
  if (out) *out = NULL;
  if (!s || !x0 || !o || !out) return wg_err_set(err, WG_EARG, "pmap: NULL argument");
  wg_status st = wg_cont_par_check(o, 0, "pmap", err);
  if (st != WG_OK) return st;
  int n = s->nx, m = n - 1;
  if (n < 2 || k < 0 || k >= n || (dir != 1 && dir != -1) || !(tmax > 0) || !isfinite(c))
    return wg_err_set(err, WG_EARG, "pmap: need nx >= 2, the section's state in [0, %d), dir = "
                      "+-1, tmax > 0 (got %d, %d, %g)", n, k, dir, tmax);
  if (o->ip < 0 || o->ip >= s->np)
    return wg_err_set(err, WG_EARG, "pmap: ip = %d is not a parameter of %s", o->ip, s->name);
  pmprob q = {.s = s, .o = o, .n = n, .m = m, .k = k, .c = c, .tmax = tmax, .p = s->p[o->ip]};
  wg_ode_opts oo;
  wg_ode_opts_default(&oo);
  oo.method = o->method, oo.rtol = o->rtol, oo.atol = o->atol;
  oo.poincare_index = k, oo.poincare_value = c, oo.poincare_dir = dir;
  double *buf = malloc(((size_t)4 * m + (size_t)3 * m * m + 3 * (size_t)m + n) * sizeof *buf);
  q.ipiv = malloc((size_t)m * sizeof *q.ipiv);
  q.tr = wg_traj_new(n, err);
  q.ode = q.tr ? wg_ode_new(s, &oo, err) : NULL;
  wg_branch *b = wg_branch_new(WG_BRANCH_LCO, n, s->pname[o->ip], err);
  if (!buf || !q.ipiv || !q.tr || !q.ode || !b) {
    st = (err && err->status != WG_OK) ? err->status : wg_err_set(err, WG_ENOMEM, "pmap: memory");
    goto done;
  }
  q.y = buf, q.yp = q.y + m, q.yt = q.yp + m, q.G = q.yt + m, q.DP = q.G + m;
  q.A = q.DP + (size_t)m * m, q.scr = q.A + (size_t)m * m, q.wr = q.scr + (size_t)m * m;
  q.wi = q.wr + m, q.x = q.wi + m;
  for (int i = 0, j = 0; i < n; i++)
    if (i != k) q.y[j++] = x0[i];
  double kappa;
  memcpy(q.yt, q.y, (size_t)m * sizeof *q.y);
  q.dsprev = 0.0;
  if ((st = pm_solve_at(&q, q.p, &kappa, err)) != WG_OK ||
      (st = pm_push(&q, b, WG_LB_EP, err)) != WG_OK)
    goto done;
  memcpy(q.y, q.yt, (size_t)m * sizeof *q.y);
  q.T = q.Ttrial;
  wg_cont_problem pb = {.ctx = &q, .correct = pm_correct, .reject = pm_reject,
                        .param = pm_param, .period = pm_period, .bound = pm_bound,
                        .events = pm_events, .push = pm_push, .advance = pm_advance,
                        .label_last_ep = 1};
  wg_cont_par par;
  wg_cont_par_from_opts(o, &par);
  if ((st = wg_cont_iterate(&pb, &par, b, err)) != WG_OK) goto done;
  wg_system_set_param(s, o->ip, b->p[b->n - 1], err);
  *out = b;
  b = NULL;
done:
  wg_branch_free(b);
  wg_ode_free(q.ode);
  wg_traj_free(q.tr);
  free(q.ipiv);
  free(buf);
  return st;
}
