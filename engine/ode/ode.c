/* The generic time-integration driver: options, trajectories, and the loop every method runs
 * under (output, events, Poincare sections, interruption, progress, statistics). A method
 * (rk.c, implicit.c, cvode.c) only takes single steps and interpolates inside them; see
 * ode_impl.h for the contract and wagner/ode.h for the public behaviour.
 *
 * Event location, as implemented here. With frozen modes (sys->use_modes = 1) the vector field
 * is smooth across every switching surface, so a step can run past a crossing and the crossing
 * is found afterwards:
 *
 *   1. detection: switching function i crossed in the step [told, t] when mode[i] g_i(t) < 0,
 *      i.e. the end point lies strictly on the side opposite to the frozen mode;
 *   2. location: on the dense output u(s), the root of phi(s) = mode[i] g_i(s, u(s)) is
 *      bracketed by [told, t] (phi >= 0 at told, < 0 at t) and found by the Illinois variant
 *      of regula falsi to |dt| <= max(event_tol, 4 eps |t|); the earliest root over all
 *      crossed functions is kept;
 *   3. polishing: the dense output is accurate only to the integration tolerance (and to
 *      order 4 for DOPRI5), so the root is refined on G(s) = mode[i] g_i(s, x_s) where x_s is
 *      the end of the step retaken from (told, xold) with h = s - told (method->truncate).
 *      G is a smooth function of s; Newton-secant iterations with the slope of phi as the
 *      first derivative estimate, safeguarded by bisection on the bracket, stop when the last
 *      correction is below event_tol or G = 0. The step then ends at the polished time;
 *   4. recording: the event (time, index, direction = the sign g went to, state) is stored,
 *      any other function found on its far side at the new end is recorded as simultaneous,
 *      the modes flip and the method restarts (FSAL stages and histories are stale: f
 *      changed branch).
 *
 * A Poincare section x[k] = v is located the same way on the (possibly truncated) step's
 * dense output, without polishing or restart: the trajectory is smooth there. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ode_impl.h"

static const ode_method *const METHODS[WG_ODE_METHOD_COUNT] = {
    &wg_ode_dopri5, &wg_ode_dop853,  &wg_ode_rk4,       &wg_ode_newmark,
    &wg_ode_hlms,   &wg_ode_hlms_pc, &wg_ode_cvode_bdf, &wg_ode_cvode_adams};

static const char *const NAMES[WG_ODE_METHOD_COUNT] = {
    "dopri5", "dop853", "rk4", "newmark", "hlms", "hlms_pc", "cvode_bdf", "cvode_adams"};

const char *wg_ode_method_name(wg_ode_method m) {
  if ((int)m < 0 || m >= WG_ODE_METHOD_COUNT) return "unknown";
  return NAMES[m];
}

int wg_ode_method_from_name(const char *name) {
  if (name == NULL) return -1;
  for (int i = 0; i < WG_ODE_METHOD_COUNT; i++)
    if (strcmp(name, NAMES[i]) == 0) return i;
  return -1;
}

wg_status wg_ode_grid(double t0, double t1, double dt, double *out, long *n, wg_err *err) {
  *n = 0;
  if (!(dt > 0.0) || !isfinite(dt)) return wg_err_set(err, WG_EARG, "option 'dt' must be > 0, got %g", dt);
  if (!isfinite(t0) || !isfinite(t1) || !(t1 > t0))
    return wg_err_set(err, WG_EARG, "the interval must give t0 < t1, got t0 = %g, t1 = %g", t0, t1);
  double cnt = floor((t1 - t0) / dt * (1.0 + 1e-12)) + 1.0;
  if (cnt > (double)WG_ODE_MAX_GRID)
    return wg_err_set(err, WG_EARG, "dt = %g gives %.0f output points; at most 5e7", dt, cnt);
  *n = (long)cnt;
  if (out != NULL)
    for (long k = 0; k < *n; k++) out[k] = t0 + (double)k * dt;
  return WG_OK;
}

void wg_ode_opts_default(wg_ode_opts *o) {
  memset(o, 0, sizeof *o);
  o->method = WG_ODE_DOPRI5;
  o->rtol = 1e-6;
  o->atol = 1e-9;
  o->h = 0.0;
  o->hmax = 0.0;
  o->max_steps = 0; /* 10^7 */
  o->newmark_beta = 0.25;
  o->newmark_gamma = 0.5;
  o->events = 1;
  o->event_tol = 1e-12;
  o->poincare_index = -1;
  o->poincare_value = 0.0;
  o->poincare_dir = 1;
  o->tout = NULL;
  o->ntout = 0;
  o->record_events_in_output = 0;
  o->progress = NULL;
  o->progress_ud = NULL;
  o->progress_every = 200;
}

/* ---- trajectories ------------------------------------------------------------------------- */

wg_traj *wg_traj_new(int nx, wg_err *err) {
  if (nx < 1) {
    wg_err_set(err, WG_EARG, "a trajectory needs at least one state, got nx = %d", nx);
    return NULL;
  }
  wg_traj *tr = calloc(1, sizeof *tr);
  if (tr == NULL) {
    wg_err_set(err, WG_ENOMEM, "out of memory creating a trajectory");
    return NULL;
  }
  tr->nx = nx;
  tr->status = WG_OK;
  return tr;
}

void wg_traj_free(wg_traj *tr) {
  if (tr == NULL) return;
  free(tr->t);
  free(tr->x);
  free(tr->ev);
  free(tr->ex);
  free(tr);
}

wg_status wg_traj_push(wg_traj *tr, double t, const double *x, wg_err *err) {
  size_t nx = (size_t)tr->nx;
  if (tr->n == tr->cap) {
    long nc = tr->cap > 0 ? 2 * tr->cap : 64; /* amortised doubling */
    double *tt = realloc(tr->t, (size_t)nc * sizeof *tt);
    if (tt == NULL) goto nomem;
    tr->t = tt;
    double *xx = realloc(tr->x, (size_t)nc * nx * sizeof *xx);
    if (xx == NULL) goto nomem;
    tr->x = xx;
    tr->cap = nc;
  }
  tr->t[tr->n] = t;
  memcpy(tr->x + (size_t)tr->n * nx, x, nx * sizeof *x);
  tr->n++;
  return WG_OK;
nomem:
  return wg_err_set(err, WG_ENOMEM, "out of memory growing a trajectory past %ld points", tr->n);
}

wg_status wg_traj_push_event(wg_traj *tr, const wg_ode_event *e, const double *x, wg_err *err) {
  size_t nx = (size_t)tr->nx;
  if (tr->nev == tr->evcap) {
    long nc = tr->evcap > 0 ? 2 * tr->evcap : 16;
    wg_ode_event *ev = realloc(tr->ev, (size_t)nc * sizeof *ev);
    if (ev == NULL) goto nomem;
    tr->ev = ev;
    double *ex = realloc(tr->ex, (size_t)nc * nx * sizeof *ex);
    if (ex == NULL) goto nomem;
    tr->ex = ex;
    tr->evcap = nc;
  }
  tr->ev[tr->nev] = *e;
  memcpy(tr->ex + (size_t)tr->nev * nx, x, nx * sizeof *x);
  tr->nev++;
  return WG_OK;
nomem:
  return wg_err_set(err, WG_ENOMEM, "out of memory growing the event list past %ld events",
                    tr->nev);
}

/* ---- construction ------------------------------------------------------------------------- */

wg_status wg_ode_check_common(const wg_ode_opts *o, wg_err *err) {
  if (!(o->rtol > 0.0) || !isfinite(o->rtol))
    return wg_err_set(err, WG_EARG, "rtol must be > 0, got %g", o->rtol);
  if (!(o->atol >= 0.0) || !isfinite(o->atol))
    return wg_err_set(err, WG_EARG, "atol must be >= 0, got %g", o->atol);
  if (!(o->hmax >= 0.0))
    return wg_err_set(err, WG_EARG, "hmax must be >= 0 (0: no limit), got %g", o->hmax);
  if (o->max_steps < 0)
    return wg_err_set(err, WG_EARG, "max_steps must be >= 0 (0: 10^7), got %ld", o->max_steps);
  if (o->ntout < 0) return wg_err_set(err, WG_EARG, "ntout must be >= 0, got %ld", o->ntout);
  if (o->ntout > 0 && o->tout == NULL)
    return wg_err_set(err, WG_EARG, "tout is NULL but ntout = %ld", o->ntout);
  for (long k = 0; k < o->ntout; k++) {
    if (!isfinite(o->tout[k]))
      return wg_err_set(err, WG_EARG, "tout[%ld] must be finite, got %g", k + 1, o->tout[k]);
    if (k > 0 && !(o->tout[k] >= o->tout[k - 1]))
      return wg_err_set(err, WG_EARG, "tout must be increasing: tout[%ld] = %.10g after %.10g",
                        k + 1, o->tout[k], o->tout[k - 1]);
  }
  if (o->progress_every < 0)
    return wg_err_set(err, WG_EARG, "progress_every must be >= 0, got %ld", o->progress_every);
  return WG_OK;
}

static wg_status check_opts(const wg_ode_opts *o, const wg_system *sys, wg_err *err) {
  if ((int)o->method < 0 || o->method >= WG_ODE_METHOD_COUNT)
    return wg_err_set(err, WG_EARG, "method must be 0..%d (dopri5 .. cvode_adams), got %d",
                      WG_ODE_METHOD_COUNT - 1, (int)o->method);
  const char *mn = NAMES[o->method];
  wg_status st = wg_ode_check_common(o, err);
  if (st != WG_OK) return st;
  if (!METHODS[o->method]->adaptive) {
    if (!(o->h > 0.0) || !isfinite(o->h))
      return wg_err_set(err, WG_EARG, "h must be > 0 for the fixed-step method %s, got %g", mn,
                        o->h);
  } else if (!(o->h >= 0.0) || !isfinite(o->h)) {
    return wg_err_set(err, WG_EARG, "h (the first step of %s) must be >= 0 (0: automatic), got %g",
                      mn, o->h);
  }
  if (o->method == WG_ODE_NEWMARK &&
      (!isfinite(o->newmark_beta) || !isfinite(o->newmark_gamma) || o->newmark_beta < 0.0 ||
       o->newmark_gamma < 0.0))
    return wg_err_set(err, WG_EARG, "newmark_beta and newmark_gamma must be >= 0, got %g and %g",
                      o->newmark_beta, o->newmark_gamma);
  if (!(o->event_tol > 0.0) || !isfinite(o->event_tol))
    return wg_err_set(err, WG_EARG, "event_tol must be > 0, got %g", o->event_tol);
  if (o->poincare_index < -1 || o->poincare_index >= sys->nx)
    return wg_err_set(err, WG_EARG, "poincare_index must be -1 (none) or 0..%d, got %d",
                      sys->nx - 1, o->poincare_index);
  if (o->poincare_index >= 0 && !isfinite(o->poincare_value))
    return wg_err_set(err, WG_EARG, "poincare_value must be finite, got %g", o->poincare_value);
  if (o->poincare_dir < -1 || o->poincare_dir > 1)
    return wg_err_set(err, WG_EARG, "poincare_dir must be -1, 0 or +1, got %d", o->poincare_dir);
  return WG_OK;
}

static void ode_release(wg_ode *o) {
  free(o->x);
  free(o->g);
  free(o->mode);
  free(o);
}

wg_ode *wg_ode_new(wg_system *sys, const wg_ode_opts *opts, wg_err *err) {
  if (sys == NULL || sys->f == NULL || sys->nx < 1) {
    wg_err_set(err, WG_EARG, "wg_ode_new needs a system with a vector field");
    return NULL;
  }
  wg_ode_opts def;
  if (opts == NULL) {
    wg_ode_opts_default(&def);
    opts = &def;
  }
  if (check_opts(opts, sys, err) != WG_OK) return NULL;
  int nsw = opts->events && sys->nsw > 0 ? sys->nsw : 0;
  if (nsw > 0 && (sys->sw == NULL || sys->mode == NULL)) {
    wg_err_set(err, WG_EARG, "system %s declares %d switching functions but no %s", sys->name,
               sys->nsw, sys->sw == NULL ? "sw function" : "mode array");
    return NULL;
  }
  wg_ode *o = calloc(1, sizeof *o);
  if (o == NULL) goto nomem;
  o->sys = sys;
  o->o = *opts;
  if (o->o.max_steps == 0) o->o.max_steps = 10000000L;
  if (o->o.progress_every == 0) o->o.progress_every = 200;
  o->m = METHODS[opts->method];
  o->nx = sys->nx;
  o->nsw = nsw;
  size_t n = (size_t)o->nx;
  /* x, xold, f, fold and 4 nx of driver scratch in one block */
  double *b = calloc(8 * n, sizeof *b);
  if (b == NULL) goto nomem;
  o->x = b, o->xold = b + n, o->f = b + 2 * n, o->fold = b + 3 * n, o->tmp = b + 4 * n;
  if (nsw > 0) {
    double *gb = calloc(4 * (size_t)nsw, sizeof *gb);
    int *mb = calloc((size_t)nsw, sizeof *mb);
    if (gb == NULL || mb == NULL) {
      free(gb);
      free(mb);
      goto nomem;
    }
    o->g = gb, o->gold = gb + nsw, o->gtmp = gb + 2 * nsw;
    o->mode = mb;
    for (int i = 0; i < nsw; i++) o->mode[i] = 1;
  }
  if (o->m->create == NULL) {
    wg_err_set(err, WG_EUNSUPPORTED, "the method %s is not available", NAMES[opts->method]);
    ode_release(o);
    return NULL;
  }
  if (o->m->create(o, err) != WG_OK) {
    ode_release(o);
    return NULL;
  }
  return o;
nomem:
  wg_err_set(err, WG_ENOMEM, "out of memory creating a %s stepper for %d states",
             NAMES[opts->method], sys->nx);
  if (o != NULL) ode_release(o);
  return NULL;
}

void wg_ode_free(wg_ode *o) {
  if (o == NULL) return;
  if (o->m != NULL && o->m->destroy != NULL) o->m->destroy(o);
  ode_release(o);
}

double wg_ode_time(const wg_ode *o) { return o->t; }
const double *wg_ode_state(const wg_ode *o) { return o->x; }
const wg_ode_stats *wg_ode_get_stats(const wg_ode *o) { return &o->st; }

/* While the stepper runs, the system's modes are the stepper's and f uses them. */
static int modes_enter(wg_ode *o) {
  wg_system *s = o->sys;
  int saved = s->use_modes;
  if (o->nsw > 0) {
    memcpy(s->mode, o->mode, (size_t)o->nsw * sizeof *o->mode);
    s->use_modes = 1;
  }
  return saved;
}

static void modes_leave(wg_ode *o, int saved) {
  wg_system *s = o->sys;
  if (o->nsw > 0) {
    memcpy(o->mode, s->mode, (size_t)o->nsw * sizeof *o->mode);
    s->use_modes = saved;
  }
}

wg_status wg_ode_init(wg_ode *o, double t0, const double *x0, wg_err *err) {
  if (o == NULL || x0 == NULL) return wg_err_set(err, WG_EARG, "wg_ode_init: no stepper or x0");
  if (!isfinite(t0)) return wg_err_set(err, WG_EARG, "t0 must be finite, got %g", t0);
  for (int i = 0; i < o->nx; i++)
    if (!isfinite(x0[i]))
      return wg_err_set(err, WG_EARG, "x0[%d] must be finite, got %g", i + 1, x0[i]);
  wg_system *s = o->sys;
  size_t nb = (size_t)o->nx * sizeof(double);
  o->inited = 0;
  memcpy(o->x, x0, nb);
  memcpy(o->xold, x0, nb);
  o->t = o->told = t0;
  o->t_init = t0;
  o->h = o->o.h;
  o->iout = 0;
  while (o->iout < o->o.ntout && o->o.tout[o->iout] < t0) o->iout++;
  o->first_out = 1;
  long nf0 = s->nfev, nj0 = s->njev;
  wg_status st = WG_OK;
  if (o->nsw > 0) {
    st = wg_system_sync_modes(s, t0, x0, err);
    if (st != WG_OK) return st;
    memcpy(o->mode, s->mode, (size_t)o->nsw * sizeof *o->mode);
    st = wg_system_sw(s, t0, x0, o->g, err);
    if (st != WG_OK) return st;
    memcpy(o->gold, o->g, (size_t)o->nsw * sizeof *o->g);
  }
  int saved = modes_enter(o);
  st = o->m->restart(o, err);
  modes_leave(o, saved);
  o->st.fevals += s->nfev - nf0;
  o->st.jevals += s->njev - nj0;
  if (st != WG_OK) return st;
  o->inited = 1;
  return WG_OK;
}

wg_status wg_ode_dense(wg_ode *o, double t, double *x, wg_err *err) {
  if (o == NULL || !o->inited)
    return wg_err_set(err, WG_EARG, "wg_ode_dense: the stepper has not been initialised");
  if (!(t >= o->told && t <= o->t))
    return wg_err_set(err, WG_ERANGE, "t = %.15g is outside the last step [%.15g, %.15g]", t,
                      o->told, o->t);
  if (t == o->t) {
    memcpy(x, o->x, (size_t)o->nx * sizeof *x);
    return WG_OK;
  }
  if (o->m->prepare_dense != NULL) {
    wg_status st = o->m->prepare_dense(o, err);
    if (st != WG_OK) return st;
  }
  o->m->dense(o, t, x);
  return WG_OK;
}

/* ---- root finding ------------------------------------------------------------------------ */

/* What a root finder looks at: switching function i (phi = mode[i] g_i, >= 0 on the side of
 * the frozen mode) or, for i = -1, the Poincare section (phi = sgn (x[k] - v), sgn the sign at
 * the step start). */
typedef struct root_fn {
  int i;
  double sgn;
} root_fn;

/* phi on the dense output at t. */
static wg_status phi_dense(wg_ode *o, const root_fn *r, double t, double *val, wg_err *err) {
  double *u = o->tmp;
  o->m->dense(o, t, u);
  if (r->i < 0) {
    *val = r->sgn * (u[o->o.poincare_index] - o->o.poincare_value);
    return WG_OK;
  }
  wg_status st = wg_system_sw(o->sys, t, u, o->gtmp, err);
  if (st != WG_OK) return st;
  *val = r->sgn * o->gtmp[r->i];
  return WG_OK;
}

static double time_tol(const wg_ode *o, double a, double b) {
  return fmax(o->o.event_tol, 4.0 * DBL_EPSILON * fmax(fabs(a), fabs(b)));
}

/* The Illinois method on [a, b] with fa >= 0 > fb (Dowell & Jarratt 1971): regula falsi, with
 * the function value at an end that is retained twice in a row halved. Stops when the bracket
 * is below the time tolerance; returns the end with the smaller |phi|. */
static wg_status illinois(wg_ode *o, const root_fn *r, double a, double fa, double b, double fb,
                          double *root, wg_err *err) {
  double tol = time_tol(o, a, b);
  double fa_true = fa, fb_true = fb;
  int side = 0;
  if (fb == 0.0) {
    *root = b;
    return WG_OK;
  }
  for (int it = 0; it < 200 && b - a > tol; it++) {
    double c = b - fb * (b - a) / (fb - fa);
    if (!(c > a && c < b)) c = 0.5 * (a + b);
    if (!(c > a && c < b)) break; /* no floating-point number left between a and b */
    double fc;
    wg_status st = phi_dense(o, r, c, &fc, err);
    if (st != WG_OK) return st;
    if (fc == 0.0) {
      *root = c;
      return WG_OK;
    }
    if (fc < 0.0) {
      b = c, fb = fb_true = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c, fa = fa_true = fc;
      if (side == +1) fb *= 0.5;
      side = +1;
    }
  }
  *root = fabs(fa_true) < fabs(fb_true) && a > o->told ? a : b;
  return WG_OK;
}

/* The step's original end, which the polisher restores before truncating beyond o->t. */
typedef struct step_end {
  double t;
  double *x, *f;
  int truncated;
} step_end;

/* G(te) = mode[i] g_i at the end of the step retaken to te; leaves the stepper there and the
 * switching functions at the new end in o->g. */
static wg_status trunc_eval(wg_ode *o, step_end *se, int i, double te, double *G, wg_err *err) {
  size_t nb = (size_t)o->nx * sizeof(double);
  wg_status st;
  if (te > o->t) { /* back to the step as accepted, then cut it again */
    o->t = se->t;
    memcpy(o->x, se->x, nb);
    memcpy(o->f, se->f, nb);
  }
  if (te != o->t || se->truncated) {
    st = o->m->truncate(o, te, err);
    if (st != WG_OK) return st;
    se->truncated = 1;
  }
  st = wg_system_sw(o->sys, o->t, o->x, o->g, err);
  if (st != WG_OK) return st;
  *G = o->mode[i] * o->g[i];
  return WG_OK;
}

/* Refines the crossing of switching function i located at te0 on the dense output (see the
 * head of the file); on return the step ends at the polished event time. */
static wg_status polish(wg_ode *o, int i, double te0, wg_err *err) {
  double lo = o->told, hi = o->t;
  double Glo = fmax(o->mode[i] * o->gold[i], 0.0), Ghi = o->mode[i] * o->g[i];
  double tol = time_tol(o, lo, hi);
  step_end se = {o->t, o->tmp + o->nx, o->tmp + 2 * (size_t)o->nx, 0};
  size_t nb = (size_t)o->nx * sizeof(double);
  memcpy(se.x, o->x, nb);
  memcpy(se.f, o->f, nb);
  root_fn r = {i, (double)o->mode[i]};
  wg_status st;

  /* the slope of phi near the root, from the dense output (before truncation replaces it) */
  double s = (Ghi - Glo) / (hi - lo);
  {
    double d = 1e-3 * (hi - lo), ta = fmax(lo, te0 - d), tb = fmin(hi, te0 + d), pa, pb;
    if ((st = phi_dense(o, &r, ta, &pa, err)) != WG_OK) return st;
    if ((st = phi_dense(o, &r, tb, &pb, err)) != WG_OK) return st;
    double sd = (pb - pa) / (tb - ta);
    if (sd < 0.0 && isfinite(sd)) s = sd;
  }
  if (!(s < 0.0)) s = -fabs(Ghi - Glo) / (hi - lo) - DBL_MIN;

  double tau = te0 > lo ? te0 : lo + 0.5 * fmin(tol, hi - lo), G;
  if (tau >= hi) {
    tau = hi;
    G = Ghi; /* the step as accepted: nothing to recompute */
  } else if ((st = trunc_eval(o, &se, i, tau, &G, err)) != WG_OK) {
    return st;
  }
  double taup = NAN, Gp = NAN, tbest = tau, Gbest = G;
  for (int k = 0; k < 40 && G != 0.0; k++) {
    if (G > 0.0)
      lo = tau, Glo = G;
    else
      hi = tau, Ghi = G;
    if (isfinite(taup) && tau != taup && G != Gp) {
      double sn = (G - Gp) / (tau - taup);
      if (sn < 0.0 && isfinite(sn)) s = sn;
    }
    double tn = tau - G / s;
    if (!(tn > lo && tn < hi)) { /* the secant leaves the bracket: bisect, unless it is tiny */
      if (hi - lo <= tol) break;
      tn = 0.5 * (lo + hi);
      if (!(tn > lo && tn < hi)) break;
    }
    /* converged: the correction is at the resolution of t */
    if (fabs(tn - tau) <= 4.0 * DBL_EPSILON * fmax(fabs(tau), 1.0)) break;
    int small = fabs(tn - tau) <= o->o.event_tol;
    taup = tau, Gp = G, tau = tn;
    if ((st = trunc_eval(o, &se, i, tau, &G, err)) != WG_OK) return st;
    if (fabs(G) < fabs(Gbest))
      tbest = tau, Gbest = G;
    else if (small)
      break; /* below event_tol and no better: |G| is at its rounding floor */
  }
  if (tau != tbest && (st = trunc_eval(o, &se, i, tbest, &G, err)) != WG_OK) return st;
  (void)Glo, (void)Ghi;
  return WG_OK;
}

/* ---- the driver loop ---------------------------------------------------------------------- */

/* Appends the tout points up to tlim (inclusive) from the current step. */
static wg_status emit_tout(wg_ode *o, wg_traj *tr, double tlim, wg_err *err) {
  while (o->iout < o->o.ntout && o->o.tout[o->iout] <= tlim) {
    double tt = o->o.tout[o->iout];
    if (tr != NULL) {
      const double *xv = o->x;
      if (tt < o->t && tt > o->told) {
        o->m->dense(o, tt, o->tmp);
        xv = o->tmp;
      } else if (tt <= o->told) {
        xv = o->xold;
      }
      wg_status st = wg_traj_push(tr, tt, xv, err);
      if (st != WG_OK) return st;
    }
    o->iout++;
  }
  return WG_OK;
}

static int side_of(double v) { return v >= 0.0 ? 1 : -1; }

/* Everything after an accepted step: events, Poincare section, output, restart. */
static wg_status after_step(wg_ode *o, wg_traj *tr, wg_err *err) {
  wg_system *s = o->sys;
  wg_status st;
  int ev_i = -1;

  /* switching functions: detect, locate the earliest crossing, polish, end the step there */
  if (o->nsw > 0) {
    if ((st = wg_system_sw(s, o->t, o->x, o->g, err)) != WG_OK) return st;
    double tbest = 0.0;
    for (int i = 0; i < o->nsw; i++) {
      if (!(o->mode[i] * o->g[i] < 0.0)) continue;
      root_fn r = {i, (double)o->mode[i]};
      double te;
      st = illinois(o, &r, o->told, fmax(o->mode[i] * o->gold[i], 0.0), o->t,
                    o->mode[i] * o->g[i], &te, err);
      if (st != WG_OK) return st;
      if (ev_i < 0 || te < tbest) ev_i = i, tbest = te;
    }
    if (ev_i >= 0 && (st = polish(o, ev_i, tbest, err)) != WG_OK) return st;
  }

  /* the Poincare section on the step as it now stands */
  int pk = o->o.poincare_index;
  if (pk >= 0) {
    double v = o->o.poincare_value, po = o->xold[pk] - v, pn = o->x[pk] - v;
    int dir = side_of(pn);
    /* a start exactly on the section is not a crossing */
    int start_on = po == 0.0 && o->told == o->t_init;
    if (!start_on && side_of(po) != dir && (o->o.poincare_dir == 0 || o->o.poincare_dir == dir)) {
      root_fn r = {-1, po >= 0.0 ? 1.0 : -1.0};
      double tp;
      st = illinois(o, &r, o->told, r.sgn * po, o->t, r.sgn * pn, &tp, err);
      if (st != WG_OK) return st;
      double *xp = o->tmp + 3 * (size_t)o->nx;
      if (tp >= o->t)
        memcpy(xp, o->x, (size_t)o->nx * sizeof *xp);
      else
        o->m->dense(o, tp, xp);
      if ((st = emit_tout(o, tr, tp, err)) != WG_OK) return st;
      if (tr != NULL) {
        wg_ode_event e = {tp, -1, dir, -1};
        if (o->o.record_events_in_output) {
          if ((st = wg_traj_push(tr, tp, xp, err)) != WG_OK) return st;
          e.pos = tr->n - 1;
        }
        if ((st = wg_traj_push_event(tr, &e, xp, err)) != WG_OK) return st;
      }
      o->st.events++;
    }
  }

  /* output up to the end of the step */
  if ((st = emit_tout(o, tr, o->t, err)) != WG_OK) return st;
  long pos = -1;
  if (tr != NULL && (o->o.ntout == 0 || (ev_i >= 0 && o->o.record_events_in_output))) {
    if ((st = wg_traj_push(tr, o->t, o->x, err)) != WG_OK) return st;
    pos = tr->n - 1;
  }

  /* record the switching events at the end of the (truncated) step and flip their modes */
  if (ev_i >= 0) {
    for (int pass = 0; pass < 2; pass++)
      for (int i = 0; i < o->nsw; i++) {
        /* pass 0: the located event; pass 1: any other function now on its far side */
        if (pass == 0 ? i != ev_i : (i == ev_i || !(s->mode[i] * o->g[i] < 0.0))) continue;
        wg_ode_event e = {o->t, i, -s->mode[i], pos};
        if (tr != NULL && (st = wg_traj_push_event(tr, &e, o->x, err)) != WG_OK) return st;
        s->mode[i] = -s->mode[i];
        o->mode[i] = s->mode[i];
        o->st.events++;
      }
    if ((st = o->m->restart(o, err)) != WG_OK) return st;
  }
  if (o->nsw > 0) memcpy(o->gold, o->g, (size_t)o->nsw * sizeof *o->g);
  return WG_OK;
}

static void stats_add(wg_ode_stats *to, const wg_ode_stats *now, const wg_ode_stats *before) {
  to->steps += now->steps - before->steps;
  to->rejected += now->rejected - before->rejected;
  to->fevals += now->fevals - before->fevals;
  to->jevals += now->jevals - before->jevals;
  to->lu += now->lu - before->lu;
  to->newton_fails += now->newton_fails - before->newton_fails;
  to->events += now->events - before->events;
}

wg_status wg_ode_advance(wg_ode *o, double t1, wg_traj *tr, wg_err *err) {
  wg_err local;
  if (err == NULL) err = &local;
  if (o == NULL || !o->inited)
    return wg_err_set(err, WG_EARG, "wg_ode_advance: the stepper has not been initialised");
  if (tr != NULL && tr->nx != o->nx)
    return wg_err_set(err, WG_EDIM, "the trajectory has %d states, the system %d", tr->nx,
                      o->nx);
  if (!isfinite(t1) || t1 < o->t)
    return wg_err_set(err, WG_EARG, "t1 = %.15g must not be before the current time %.15g", t1,
                      o->t);
  wg_system *s = o->sys;
  wg_ode_stats st0 = o->st;
  long nf0 = s->nfev, nj0 = s->njev;
  int saved = modes_enter(o);
  wg_status st = WG_OK;
  if (o->first_out) {
    if (o->o.ntout == 0) {
      if (tr != NULL) st = wg_traj_push(tr, o->t, o->x, err);
    } else {
      st = emit_tout(o, tr, o->t, err);
    }
    if (st == WG_OK) o->first_out = 0;
  }
  double ta = o->t;
  long nsteps = 0;
  while (st == WG_OK && o->t < t1) {
    if (wg_interrupted()) {
      st = wg_err_set(err, WG_EINTR, "%s interrupted at t = %.10g after %ld steps",
                      NAMES[o->o.method], o->t, nsteps);
      break;
    }
    if (nsteps >= o->o.max_steps) {
      st = wg_err_set(err, WG_ENOCONV,
                      "%s: max_steps = %ld reached at t = %.10g before t1 = %.10g (%ld steps in "
                      "this call)",
                      NAMES[o->o.method], o->o.max_steps, o->t, t1, nsteps);
      break;
    }
    o->need_dense = (o->nsw > 0 && o->o.events) || o->o.poincare_index >= 0 ||
                    (o->o.ntout > 0 && o->iout < o->o.ntout && o->o.tout[o->iout] < t1);
    st = o->m->step(o, t1, err);
    if (st != WG_OK) break;
    nsteps++;
    o->st.steps++;
    st = after_step(o, tr, err);
    if (st != WG_OK) break;
    if (o->o.progress != NULL && nsteps % o->o.progress_every == 0)
      o->o.progress(o->o.progress_ud, o->t, ta, t1);
  }
  o->st.fevals += s->nfev - nf0;
  o->st.jevals += s->njev - nj0;
  modes_leave(o, saved);
  if (tr != NULL) {
    stats_add(&tr->stats, &o->st, &st0);
    tr->status = st;
    if (st == WG_OK)
      tr->reason[0] = '\0';
    else
      memcpy(tr->reason, err->msg, sizeof tr->reason);
  }
  return st;
}
