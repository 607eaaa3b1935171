/* The continuation iterator (internal to engine/cont): one pseudo-arclength loop that every
 * continuation problem runs (equilibria in equil.c, periodic orbits by shooting in shoot.c).
 *
 * The iterator owns what is the same for every problem: the step length and its control by the
 * contraction rate of the corrector (Dimitriadis 2008, Eqs. 18-19), the halving of a rejected
 * step down to dsmin, the parameter bounds (the end point located on pmin/pmax), max_steps,
 * interrupts, the progress callback, and the order of a step (correct, bound, events, push,
 * stop test, step control, advance). A problem is a small table of hooks on its own context:
 * it keeps two points (the current one and the trial) and knows how to predict and correct at
 * an arclength, how to put the trial on a bound, which special points lie between the two, and
 * how a point becomes a branch row. See docs/design-notes.md, "Architecture: continuation".
 */
#ifndef WAGNER_CONT_ITER_H
#define WAGNER_CONT_ITER_H

#include <stddef.h>

#include "wagner/cont.h"

/* The continuation parameters shared by every problem (a view of wg_cont_opts' continuation
 * fields: pmin, pmax, ds, dsmin, dsmax, max_steps, kappa, fac_min, fac_max). */
typedef struct wg_cont_par {
  double pmin, pmax, ds, dsmin, dsmax;
  long max_steps;
  double kappa, fac_min, fac_max;
  int fixed_step; /* 1: ds is kept (no step control, no dsmax) */
  int hold_after_reject; /* 1: a step that needed a rejected trial does not grow the next */
  void (*progress)(void *ud, long step, double p, double T);
  void *progress_ud;
} wg_cont_par;

void wg_cont_par_from_opts(const wg_cont_opts *o, wg_cont_par *par);

typedef struct wg_cont_problem {
  void *ctx;
  /* Prepares a step from the current point (its rows, weights, tangent normalisation). May be
   * NULL. */
  void (*begin)(void *ctx);
  /* Predictor and corrector: the trial at arclength ds from the current point. *kappa is the
   * corrector's contraction rate (0 when it converged at once). On failure *fatal = 1 ends the
   * branch with this status and err->msg as the reason (an interrupt, a fold in natural
   * continuation); otherwise the step is halved and retried. */
  wg_status (*correct)(void *ctx, double ds, double *kappa, int *fatal, wg_err *err);
  /* After a rejected trial: the system back at the current point. May be NULL. */
  void (*reject)(void *ctx);
  /* The parameter of the current point (trial = 0) or of the trial (trial = 1), its period
   * (0 for equilibria). */
  double (*param)(void *ctx, int trial);
  double (*period)(void *ctx, int trial);
  /* Moves the trial onto p = bound. A failure ends the branch with the status. */
  wg_status (*bound)(void *ctx, double bound, wg_err *err);
  /* Finishes the trial and inserts the special points between the current point and it into b
   * (the trial is not in b yet); *lab may give the trial a label of its own. */
  wg_status (*events)(void *ctx, wg_branch *b, wg_label *lab, wg_err *err);
  /* Appends the trial to b with label lab. */
  wg_status (*push)(void *ctx, wg_branch *b, wg_label lab, wg_err *err);
  /* A problem's own end of the branch, tested after the trial is pushed (e.g. a cycle that
   * shrank onto an equilibrium): returns 1 with the reason. May be NULL. */
  int (*stop)(void *ctx, wg_branch *b, char *reason, size_t len);
  /* The trial becomes the current point. */
  void (*advance)(void *ctx);
  int label_last_ep; /* the last point of the branch is labelled EP whatever ended it */
} wg_cont_problem;

/* Runs the continuation from the problem's current point (already in b) and appends to b. The
 * branch's status and reason say how it ended (WG_OK: a bound, max_steps or the problem's own
 * end; WG_ENOCONV: the step fell below dsmin; WG_EINTR: interrupted; a fatal corrector
 * status). Returns WG_OK, or WG_ENOMEM when a row could not be stored (b then ends there). */
wg_status wg_cont_iterate(const wg_cont_problem *pb, const wg_cont_par *par, wg_branch *b,
                          wg_err *err);

/* The same loop, resumable: a step at a time (the stepping face of wagner.cont.steps). The
 * iterator copies the problem and the parameters; b is borrowed. wg_cont_iter_step takes one
 * continuation step (the rows it adds, special points included, are appended to b) and returns
 * 1 while the branch goes on, 0 once it has ended (then b->status, b->reason say why, and
 * it->ret is WG_ENOMEM when a row could not be stored); after 0 it does nothing.
 * wg_cont_iterate is init followed by steps until 0. */
typedef struct wg_cont_iter {
  wg_cont_problem pb;
  wg_cont_par par;
  wg_branch *b;
  double ds;   /* the next step's length */
  long step;   /* steps taken */
  int done;
  wg_status ret;
} wg_cont_iter;

void wg_cont_iter_init(wg_cont_iter *it, const wg_cont_problem *pb, const wg_cont_par *par,
                       wg_branch *b);
int wg_cont_iter_step(wg_cont_iter *it, wg_err *err);

/* The one set of rules for the continuation options (pmin < pmax; 0 < dsmin <= dsmax < inf;
 * ds in [dsmin, dsmax], or only ds > 0 for a fixed-step problem (INC); dir = +-1;
 * max_steps >= 0, 0 giving the start point alone; max_iter >= 1, tol > 0, kappa in (0, 1),
 * fac_min in (0, 1], fac_max >= 1 for problems with a corrector and step control) and the
 * events (uz finite, nuz >= 0). Messages start with `who`. */
wg_status wg_cont_par_check(const wg_cont_opts *o, int fixed_step, const char *who,
                            wg_err *err);

/* The step-size rule of Dimitriadis 2008 Eqs. 18-19: ds sqrt(kappa_target / kappa), the factor
 * clipped to [fac_min, fac_max] (fac_max when kappa = 0), the step to [dsmin, dsmax]. */
double wg_cont_next_ds(const wg_cont_par *par, double ds, double kappa);

#endif
