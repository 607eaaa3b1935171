/* Time integration of wg_system: one options struct, one stepper, one trajectory type.
 *
 *   wg_ode *o = wg_ode_new(sys, &opts, &err);    // workspaces sized once
 *   wg_ode_init(o, t0, x0, &err);
 *   wg_ode_advance(o, t1, traj, &err);           // integrate to t1, appending output to traj
 *   ... wg_ode_advance(o, t2, traj, &err) ...    // resumable: Lua drives long runs in pieces
 *   wg_ode_free(o);
 *
 * Methods (wg_ode_method):
 *   DOPRI5      Dormand-Prince 5(4), adaptive, dense output of order 4 (Hairer's dopri5).
 *   DOP853      Dormand-Prince 8(5,3), adaptive, dense output of order 7 (Hairer's dop853).
 *   RK4         classical Runge-Kutta, fixed step h; cubic Hermite dense output.
 *   NEWMARK     Newmark-beta on the second-order form (needs sys->n2 > 0); states past 2 n2
 *               by the trapezoidal rule; Newton with the system Jacobian; fixed step h.
 *   HLMS        the explicit second-order Adams scheme of Zhang et al. 2012 Eq. (7), fixed step h.
 *   HLMS_PC     the hybrid predictor-corrector of Zhang et al. 2012 Eq. (10): the linear part Alin x
 *               predicted by AB2 and corrected by the trapezoidal rule, the load r = f - Alin x
 *               evaluated once per step and extrapolated (Eq. 9). Alin = 0 when sys->Alin is
 *               NULL (the scheme is then AB2). Fixed step h; first step by RK2 (Heun).
 *   CVODE_BDF, CVODE_ADAMS
 *               SUNDIALS CVODE with the dense LAPACK linear solver and the system Jacobian
 *               (analytic, or wg_system_jac's fallback); rtol/atol as for DOPRI5.
 *
 * Events. When opts.events is set and the system has switching functions, the stepper
 * freezes modes (sys->use_modes = 1), detects sign changes of g_i over each accepted step,
 * locates the first crossing on the dense output to |dt| <= event_tol (the Illinois method on the
 * interpolant, polishing with a short restep when the interpolant is not accurate enough),
 * ends the step there, records the event, flips mode[i] and restarts the method (FSAL and
 * multistep histories are discarded). A Poincare section x[poincare_index] = poincare_value
 * crossed in direction poincare_dir (+1, -1, 0 both) is an extra event with index -1; it is
 * recorded and does not restart the method. Events in direction opposite to a switching
 * function's recorded side are still recorded (dir = +1 / -1 says which way g crossed).
 *
 * Output. With ntout = 0 every accepted step is appended to the trajectory; with tout given
 * (increasing, within the integration range) the dense output at those times is appended
 * instead, plus event points when record_events_in_output is set.
 *
 * Interruption: the stepper polls wg_interrupted() every step and returns WG_EINTR with the
 * trajectory holding everything computed so far. A progress callback, when set, is called
 * at most every progress_every steps with the current time.
 *
 * No allocation happens inside a step (trajectory growth aside, which is amortised doubling).
 */
#ifndef WAGNER_ODE_H
#define WAGNER_ODE_H

#include "wagner/system.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wg_ode_method {
  WG_ODE_DOPRI5,
  WG_ODE_DOP853,
  WG_ODE_RK4,
  WG_ODE_NEWMARK,
  WG_ODE_HLMS,
  WG_ODE_HLMS_PC,
  WG_ODE_CVODE_BDF,
  WG_ODE_CVODE_ADAMS,
  WG_ODE_METHOD_COUNT
} wg_ode_method;

/* "dopri5", "dop853", "rk4", "newmark", "hlms", "hlms_pc", "cvode_bdf", "cvode_adams". */
const char *wg_ode_method_name(wg_ode_method m);
/* The method with that name, or -1. */
int wg_ode_method_from_name(const char *name);

typedef struct wg_ode_opts {
  wg_ode_method method;
  double rtol, atol;        /* adaptive methods: defaults 1e-6, 1e-9 */
  double h;                 /* fixed-step methods: the step (required > 0); adaptive: first
                               step (0: automatic) */
  double hmax;              /* 0: no limit */
  long max_steps;           /* per advance call; 0: 10^7 */
  double newmark_beta, newmark_gamma; /* defaults 1/4, 1/2 (average acceleration) */
  int events;               /* locate the system's switching functions (default 1) */
  double event_tol;         /* default 1e-12 (absolute, in t) */
  int poincare_index;       /* -1: no Poincare section */
  double poincare_value;     /* default 0 */
  int poincare_dir;         /* default +1 (upward crossings); -1 downward, 0 both */
  const double *tout;       /* output times (NULL: every step) */
  long ntout;
  int record_events_in_output;
  void (*progress)(void *ud, double t, double t0, double t1);
  void *progress_ud;
  long progress_every;      /* default 200 steps */
} wg_ode_opts;

/* Defaults as documented above (method DOPRI5, no Poincare section). */
void wg_ode_opts_default(wg_ode_opts *o);

/* The output-time grid of an integration over [t0, t1] with spacing dt: t0, t0 + dt, ...,
 * the last point at most t1 (counted with a relative slack of 1e-12, so t1 itself is kept when
 * (t1 - t0) / dt is an integer up to rounding). *n gets the count (at most WG_ODE_MAX_GRID);
 * with out != NULL the times are written there (*n of them). dt must be > 0 and t0 < t1,
 * both finite. */
#define WG_ODE_MAX_GRID 50000000L
wg_status wg_ode_grid(double t0, double t1, double dt, double *out, long *n, wg_err *err);

typedef struct wg_ode_event {
  double t;
  int index;                /* switching function (0-based), -1 for the Poincare section */
  int dir;                  /* +1: g went from negative to positive; -1 the other way */
  long pos;                 /* index into the trajectory's states holding x(t), or -1 */
} wg_ode_event;

typedef struct wg_ode_stats {
  long steps, rejected, fevals, jevals, lu, newton_fails, events;
} wg_ode_stats;

/* A trajectory: n points t[k], x[k * nx + i]; events with their states in ex[e * nx + i]. */
typedef struct wg_traj {
  int nx;
  long n, cap;
  double *t, *x;
  long nev, evcap;
  wg_ode_event *ev;
  double *ex;
  wg_ode_stats stats;
  wg_status status;         /* how the last advance ended (WG_OK, WG_EINTR, WG_ENOCONV ...) */
  char reason[WG_ERR_MSGLEN];
} wg_traj;

wg_traj *wg_traj_new(int nx, wg_err *err);
void wg_traj_free(wg_traj *tr);
/* Appends a point (copying x); WG_ENOMEM on failure. */
wg_status wg_traj_push(wg_traj *tr, double t, const double *x, wg_err *err);
wg_status wg_traj_push_event(wg_traj *tr, const wg_ode_event *e, const double *x, wg_err *err);

typedef struct wg_ode wg_ode;

/* A stepper for sys with options o (copied; tout is borrowed and must outlive the stepper).
 * Checks the options (WG_EARG naming the field and value). sys is borrowed. */
wg_ode *wg_ode_new(wg_system *sys, const wg_ode_opts *o, wg_err *err);
void wg_ode_free(wg_ode *o);
/* Starts (or restarts) at (t0, x0); syncs modes from x0 when events are on. */
wg_status wg_ode_init(wg_ode *o, double t0, const double *x0, wg_err *err);
/* Integrates from the current time to t1 (t1 > current time), appending to tr (which may be
 * NULL to keep nothing) and adding to tr->stats. On failure the stepper stays at the last good
 * point and tr holds everything up to it. */
wg_status wg_ode_advance(wg_ode *o, double t1, wg_traj *tr, wg_err *err);
/* The current time and state (nx values, borrowed). */
double wg_ode_time(const wg_ode *o);
const double *wg_ode_state(const wg_ode *o);
/* Dense output at t within the last accepted step (WG_ERANGE outside it). */
wg_status wg_ode_dense(wg_ode *o, double t, double *x, wg_err *err);
const wg_ode_stats *wg_ode_get_stats(const wg_ode *o);

/* ---- delay differential equations -------------------------------------------------------
 * x'(t) = f(t, x(t), x(t - tau_1), ..., x(t - tau_nd)) with constant delays tau_j > 0 and a
 * history x(t) = hist(t) for t <= t0. Method of steps on DOPRI5 with its dense output kept for
 * the whole run as the history (each delayed value interpolated in the step that holds it);
 * steps are limited to the smallest delay so no stage needs an unknown value, and the
 * discontinuities of the derivative at t0 + k tau_j (k <= 3 per delay, orders propagated) are
 * step points. */
typedef wg_status (*wg_dde_f_fn)(void *ud, double t, const double *x, const double *xd,
                                 double *dx, wg_err *err); /* xd: nd blocks of nx */
typedef wg_status (*wg_dde_hist_fn)(void *ud, double t, double *x, wg_err *err);

typedef struct wg_dde {
  int nx, nd;
  const double *tau;
  wg_dde_f_fn f;
  wg_dde_hist_fn hist;
  void *ud;
} wg_dde;

/* Integrates from t0 to t1 with rtol/atol/h/hmax/max_steps/tout/progress of o (method must be
 * DOPRI5). x(t0) = hist(t0). Output as for wg_ode_advance. */
wg_status wg_dde_solve(const wg_dde *p, double t0, double t1, const wg_ode_opts *o,
                       wg_traj *tr, wg_err *err);

#ifdef __cplusplus
}
#endif
#endif
