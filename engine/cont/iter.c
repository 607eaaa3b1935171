/* The continuation iterator (iter.h): the one loop of engine/cont.
 *
 * One step from the current point y_k (in the branch already):
 *   1. stop if max_steps steps were taken, or on an interrupt request (wg_interrupted);
 *   2. begin: the problem sets up the step's rows from y_k;
 *   3. correct at arclength ds; a rejected trial halves ds and retries from y_k, and the
 *      branch ends (WG_ENOCONV) once ds < dsmin; a fatal corrector status ends it at once;
 *   4. a trial with p outside [pmin, pmax] is moved onto the bound by the problem and labelled
 *      EP (the last point);
 *   5. events: the special points between y_k and the trial are inserted (located by the
 *      problem's corrector), then the trial is appended; progress is called;
 *   6. the problem's own end (stop), the bound, or
 *   7. step control (Dimitriadis 2008, Eqs. 18-19) on the corrector's contraction rate kappa:
 *        ds <- clip(ds clip(sqrt(kappa_t / kappa), fac_min, fac_max), dsmin, dsmax)
 *      except that a step reached only after a rejected trial does not grow the next one
 *      (hold_after_reject, default on: without it the step doubles back into the length that
 *      was just rejected, e.g. four times in a row at the second fold of the Lee airfoil), and
 *      the trial becomes the current point.
 */
#include <math.h>
#include <stdio.h>

#include "iter.h"

void wg_cont_par_from_opts(const wg_cont_opts *o, wg_cont_par *par) {
  par->pmin = o->pmin, par->pmax = o->pmax;
  par->ds = o->ds, par->dsmin = o->dsmin, par->dsmax = o->dsmax;
  par->max_steps = o->max_steps;
  par->kappa = o->kappa, par->fac_min = o->fac_min, par->fac_max = o->fac_max;
  par->fixed_step = 0;
  par->hold_after_reject = o->hold_after_reject;
  par->progress = o->progress, par->progress_ud = o->progress_ud;
}

double wg_cont_next_ds(const wg_cont_par *par, double ds, double kappa) {
  double fac = kappa > 0 ? sqrt(par->kappa / kappa) : par->fac_max;
  fac = fmin(fmax(fac, par->fac_min), par->fac_max);
  return fmin(fmax(ds * fac, par->dsmin), par->dsmax);
}

void wg_cont_iter_init(wg_cont_iter *it, const wg_cont_problem *pb, const wg_cont_par *par,
                       wg_branch *b) {
  it->pb = *pb;
  it->par = *par;
  it->b = b;
  it->ds = par->fixed_step ? par->ds : fmin(par->ds, par->dsmax);
  it->step = 0;
  it->done = 0;
  it->ret = WG_OK;
  b->status = WG_OK;
  b->reason[0] = '\0';
}

/* The end of the branch: the last point labelled EP where the problem asks for it. */
static int iter_end(wg_cont_iter *it) {
  wg_branch *b = it->b;
  if (it->pb.label_last_ep && b->n > 0 && b->label[b->n - 1] == WG_LB_NONE)
    b->label[b->n - 1] = WG_LB_EP;
  it->done = 1;
  return 0;
}

int wg_cont_iter_step(wg_cont_iter *it, wg_err *err) {
  if (it->done) return 0;
  const wg_cont_problem *pb = &it->pb;
  const wg_cont_par *par = &it->par;
  wg_branch *b = it->b;
  void *c = pb->ctx;
  const char *pn = b->param;
  long step = it->step;
  wg_err e2;
  wg_err_clear(&e2);
  if (step >= par->max_steps) {
    snprintf(b->reason, sizeof b->reason, "max_steps = %ld reached at %s = %.10g",
             par->max_steps, pn, pb->param(c, 0));
    return iter_end(it);
  }
  if (wg_interrupted()) {
    b->status = WG_EINTR;
    snprintf(b->reason, sizeof b->reason, "interrupted after %ld steps at %s = %.10g", step,
             pn, pb->param(c, 0));
    return iter_end(it);
  }
  if (pb->begin) pb->begin(c);
  /* predictor and corrector, halving the step on failure */
  double ds = it->ds, kappa = 0;
  int fatal = 0, nrej = 0;
  wg_status st;
  for (;;) {
    wg_err_clear(&e2);
    fatal = 0;
    st = pb->correct(c, ds, &kappa, &fatal, &e2);
    if (st == WG_OK || fatal) break;
    b->rejected++;
    nrej++;
    ds *= 0.5;
    if (ds < par->dsmin) break;
    if (pb->reject) pb->reject(c);
  }
  it->ds = ds;
  if (st != WG_OK) {
    if (pb->reject) pb->reject(c);
    b->status = fatal ? st : WG_ENOCONV;
    if (st == WG_EINTR)
      snprintf(b->reason, sizeof b->reason, "interrupted after %ld steps at %s = %.10g", step,
               pn, pb->param(c, 0));
    else if (fatal)
      snprintf(b->reason, sizeof b->reason, "%s", e2.msg);
    else
      snprintf(b->reason, sizeof b->reason,
               "the corrector failed at the minimum step (ds = %.3g < dsmin = %.3g) from "
               "%s = %.10g, T = %.10g after %ld steps: %.100s", ds, par->dsmin, pn,
               pb->param(c, 0), pb->period(c, 0), step, e2.msg);
    return iter_end(it);
  }
  step = ++it->step;
  b->steps++;
  /* the end of the parameter range: the trial on the bound */
  double pq = pb->param(c, 1);
  int ep = 0;
  if (pq < par->pmin || pq > par->pmax) {
    double bound = pq < par->pmin ? par->pmin : par->pmax;
    if ((st = pb->bound(c, bound, &e2)) != WG_OK) {
      b->status = st;
      if (st == WG_EINTR)
        snprintf(b->reason, sizeof b->reason, "interrupted at %s = %.10g", pn,
                 pb->param(c, 0));
      else
        snprintf(b->reason, sizeof b->reason,
                 "could not compute the end point at %s = %.10g: %.160s", pn, bound, e2.msg);
      return iter_end(it);
    }
    ep = 1;
  }
  /* special points between the current point and the trial, then the trial */
  wg_label lab = WG_LB_NONE;
  st = pb->events(c, b, &lab, &e2);
  if (st == WG_OK) st = pb->push(c, b, ep ? WG_LB_EP : lab, &e2);
  if (st != WG_OK) {
    b->status = st;
    if (st == WG_EINTR)
      snprintf(b->reason, sizeof b->reason, "interrupted at %s = %.10g", pn, pb->param(c, 0));
    else
      snprintf(b->reason, sizeof b->reason, "%s", e2.msg);
    if (st == WG_ENOMEM) {
      if (err) *err = e2;
      it->ret = WG_ENOMEM;
    }
    return iter_end(it);
  }
  if (par->progress) par->progress(par->progress_ud, step, pb->param(c, 1), pb->period(c, 1));
  if (!ep && pb->stop && pb->stop(c, b, b->reason, sizeof b->reason)) return iter_end(it);
  if (ep) {
    snprintf(b->reason, sizeof b->reason,
             "p left [%g, %g]: reached %s = %.10g (%s) after %ld steps", par->pmin, par->pmax,
             pn, pb->param(c, 1), pq > par->pmax ? "pmax" : "pmin", step);
    return iter_end(it);
  }
  if (!par->fixed_step) {
    double dn = wg_cont_next_ds(par, ds, kappa);
    it->ds = (nrej > 0 && par->hold_after_reject) ? fmin(ds, dn) : dn;
  }
  pb->advance(c);
  return 1;
}

wg_status wg_cont_iterate(const wg_cont_problem *pb, const wg_cont_par *par, wg_branch *b,
                          wg_err *err) {
  wg_cont_iter it;
  wg_cont_iter_init(&it, pb, par, b);
  while (wg_cont_iter_step(&it, err)) {
  }
  return it.ret;
}

/* The one set of rules for the continuation and event options of every problem (iter.h). */
wg_status wg_cont_par_check(const wg_cont_opts *o, int fixed_step, const char *who,
                            wg_err *err) {
  if (!o) return wg_err_set(err, WG_EARG, "%s: no options", who);
  if (!(o->pmin < o->pmax) || isnan(o->pmin) || isnan(o->pmax))
    return wg_err_set(err, WG_EARG, "%s: pmin = %g must be below pmax = %g", who, o->pmin,
                      o->pmax);
  if (!(o->amp_floor >= 0) || !isfinite(o->amp_floor))
    return wg_err_set(err, WG_EARG, "%s: amp_floor = %g must be >= 0 and finite", who,
                      o->amp_floor);
  if (!(o->dsmin > 0) || !isfinite(o->dsmin))
    return wg_err_set(err, WG_EARG, "%s: dsmin must be positive and finite, got %g", who,
                      o->dsmin);
  if (!(o->dsmax >= o->dsmin) || !isfinite(o->dsmax))
    return wg_err_set(err, WG_EARG, "%s: dsmax = %g must be finite and >= dsmin = %g", who,
                      o->dsmax, o->dsmin);
  if (fixed_step) {
    if (!(o->ds > 0) || !isfinite(o->ds))
      return wg_err_set(err, WG_EARG, "%s: the step ds = %g must be positive and finite", who,
                        o->ds);
  } else if (!(o->ds >= o->dsmin && o->ds <= o->dsmax)) {
    return wg_err_set(err, WG_EARG, "%s: ds = %g must lie in [dsmin, dsmax] = [%g, %g]", who,
                      o->ds, o->dsmin, o->dsmax);
  }
  if (o->dir != 1 && o->dir != -1)
    return wg_err_set(err, WG_EARG, "%s: dir must be +1 or -1, got %d", who, o->dir);
  if (o->max_steps < 0)
    return wg_err_set(err, WG_EARG, "%s: max_steps = %ld must not be negative (0: the start "
                      "alone)", who, o->max_steps);
  if (!fixed_step) {
    if (o->max_newton < 1)
      return wg_err_set(err, WG_EARG, "%s: max_iter (max_newton) must be >= 1, got %d", who,
                        o->max_newton);
    if (!(o->newton_tol > 0) || !isfinite(o->newton_tol))
      return wg_err_set(err, WG_EARG, "%s: tol (newton_tol) must be positive, got %g", who,
                        o->newton_tol);
    if (!(o->kappa > 0 && o->kappa < 1))
      return wg_err_set(err, WG_EARG, "%s: kappa must lie in (0, 1), got %g", who, o->kappa);
    if (!(o->fac_min > 0 && o->fac_min <= 1))
      return wg_err_set(err, WG_EARG, "%s: fac_min must lie in (0, 1], got %g", who,
                        o->fac_min);
    if (!(o->fac_max >= 1) || !isfinite(o->fac_max))
      return wg_err_set(err, WG_EARG, "%s: fac_max must be >= 1, got %g", who, o->fac_max);
  }
  if (o->nuz < 0 || (o->nuz > 0 && !o->uz))
    return wg_err_set(err, WG_EARG, "%s: nuz = %d with uz %s", who, o->nuz,
                      o->uz ? "given" : "NULL");
  for (int j = 0; j < o->nuz; j++)
    if (!isfinite(o->uz[j]))
      return wg_err_set(err, WG_EARG, "%s: uz[%d] is not finite", who, j);
  return WG_OK;
}
