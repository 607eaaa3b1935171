/* Numerical continuation (Dimitriadis 2008, Secs. II-III): equilibria and their
 * Hopf points, and limit cycles by shooting with pseudo-arclength continuation, step control
 * by contraction rate, Floquet stability and detection of the bifurcations of cycles.
 *
 * All solvers work on a wg_system (system.h) and one of its named parameters p = s->p[ip]; the
 * system's parameter is moved through wg_system_set_param as the branch is followed and is
 * left at its last converged value.
 *
 * Results are wg_branch objects: one row per point (parameter, period, state, per-state
 * extremes over the orbit, multipliers or eigenvalues, stability, Newton iterations, step),
 * with special points marked by AUTO's labels. A continuation that cannot go on (Newton
 * failure at the minimum step, a bound, max_steps, an interrupt) ends gracefully: the branch
 * holds every point computed, status and reason say why it stopped.
 */
#ifndef WAGNER_CONT_H
#define WAGNER_CONT_H

#include <complex.h>

#include "wagner/ode.h"
#include "wagner/system.h"

#ifdef __cplusplus
extern "C" {
#endif

/* AUTO's labels. */
typedef enum wg_label {
  WG_LB_NONE = 0, /* a regular point */
  WG_LB_HB,       /* Hopf bifurcation of an equilibrium */
  WG_LB_LP,       /* limit point (fold) of equilibria or of cycles */
  WG_LB_PD,       /* period doubling (a Floquet multiplier through -1) */
  WG_LB_NS,       /* Neimark-Sacker / torus / secondary Hopf (a complex pair through |mu| = 1) */
  WG_LB_BP,       /* branch point (a multiplier +1 of multiplicity two; symmetry breaking) */
  WG_LB_EP,       /* end point of the branch */
  WG_LB_UZ,       /* user-requested parameter value */
  WG_LB_COUNT
} wg_label;

/* "", "HB", "LP", "PD", "NS", "BP", "EP", "UZ". */
const char *wg_label_name(wg_label l);

typedef enum wg_branch_kind { WG_BRANCH_EQ = 0, WG_BRANCH_LCO = 1 } wg_branch_kind;

/* A branch: n points of nx states. Arrays are row-per-point: x[k * nx + i]. */
typedef struct wg_branch {
  wg_branch_kind kind;
  int nx;
  char param[WG_SYS_PNAME];
  long n, cap;
  double *p;            /* parameter value */
  double *T;            /* period (LCO; 0 for equilibria) */
  double *x;            /* the equilibrium, or the orbit's initial state x0 */
  double *xmax, *xmin;  /* per state, over the orbit (equilibria: = x) */
  double complex *mu;   /* nx Floquet multipliers (LCO, sorted by decreasing |mu|) or
                           eigenvalues (equilibria, by decreasing real part) */
  double *mu_err;       /* LCO: |trivial multiplier - 1| (NaN for equilibria) */
  int *stable;          /* 1 stable, 0 unstable, -1 undecided (mu_err too large) */
  int *iters;           /* Newton iterations of the corrector */
  double *ds;           /* pseudo-arclength step that reached the point (0: the start) */
  double *tangent_p;    /* dp/ds of the unit tangent (the sign of the branch direction) */
  int *label;           /* wg_label */
  /* statistics of the whole run */
  long steps, rejected, newton_iterations, rhs_evals, flows;
  wg_status status;
  char reason[WG_ERR_MSGLEN];
} wg_branch;

wg_branch *wg_branch_new(wg_branch_kind kind, int nx, const char *param, wg_err *err);
void wg_branch_free(wg_branch *b);
/* Appends a point; the arrays given are copied (xmax, xmin, mu may be NULL: x, x, 0). Returns
 * the index or -1 (WG_ENOMEM in err). */
long wg_branch_push(wg_branch *b, double p, double T, const double *x, const double *xmax,
                    const double *xmin, const double complex *mu, double mu_err, int stable,
                    int iters, double ds, double tangent_p, wg_label label, wg_err *err);
/* Inserts a point before index k (for located special points), same arguments. */
long wg_branch_insert(wg_branch *b, long k, double p, double T, const double *x,
                      const double *xmax, const double *xmin, const double complex *mu,
                      double mu_err, int stable, int iters, double ds, double tangent_p,
                      wg_label label, wg_err *err);

/* ---- options -------------------------------------------------------------------------------- */

typedef enum wg_shoot_jac {
  WG_SHOOT_VARIATIONAL = 0, /* monodromy and parameter sensitivity integrated with the orbit */
  WG_SHOOT_FD = 1,          /* forward differences of the flow map */
  WG_SHOOT_BROYDEN = 2      /* variational at the first iteration of each step, then Broyden */
} wg_shoot_jac;

typedef struct wg_cont_opts {
  int ip;                   /* the continuation parameter (index into sys->p) */
  double pmin, pmax;        /* the branch ends (EP) when p leaves [pmin, pmax] */
  double ds, dsmin, dsmax;  /* initial, smallest, largest pseudo-arclength step (in the
                               scaled norm below; defaults 0.01, 1e-6, 0.5); natural
                               continuation: steps of p itself */
  int dir;                  /* initial direction of p: +1 (default) or -1 */
  long max_steps;           /* default 500 */
  int natural;              /* 1: natural-parameter continuation (p stepped by ds) */
  int max_newton;           /* corrector iterations per step (default 8) */
  double newton_tol;        /* on the scaled correction norm (default 1e-9) */
  double kappa;             /* target contraction rate of the corrector, Dimitriadis 2008 Eqs. 18-19
                               (default 0.1; Dimitriadis 2008 used 0.013) */
  double fac_min, fac_max;  /* bounds of the step change per step (default 0.5, 2) */
  int hold_after_reject;    /* 1 (default): a step that needed a rejected trial does not grow
                               the next step (0: the rule of Eqs. 18-19 alone, as before) */
  /* periodic orbits */
  int phase_index;          /* the state fixed by the phase condition x0[i] = its value at the
                               start (-1, default: the component of f(x0) largest in size,
                               i.e. x0[i]' != 0 so the section is transversal) */
  int phase_integral;       /* 1: the integral phase condition (Dimitriadis 2008 Eqs. 36-37) instead */
  wg_shoot_jac jac;         /* default WG_SHOOT_VARIATIONAL */
  int segments;             /* multiple shooting segments (default 1: single shooting); m > 1
                               solves phi(x_j, T/m) = x_{j+1 mod m} for all segment starts */
  wg_ode_method method;     /* integrator of the flow (default DOP853) */
  double rtol, atol;        /* its tolerances (default 1e-10, 1e-12) */
  int nsamples;             /* samples per orbit for the extremes (default 256; refined by
                               the integrator's dense output around each extreme) */
  double mu_err_max;        /* above this |trivial - 1| a stability change is not trusted and
                               the point's stability is -1 (default 1e-3) */
  double amp_floor;         /* cycles: the state scale of the scaled norm is
                               max(A, amp_floor max(1, |x0|_inf)), A the orbit's amplitude: a
                               floor that keeps the steps next to a Hopf point from being
                               fractions of a vanishing amplitude (0: no floor, the behaviour
                               before the floor existed) */
  int detect;               /* detect and locate LP, PD, NS, BP (default 1) */
  const double *uz;         /* parameter values to mark as UZ points (borrowed) */
  int nuz;
  /* the scaled norm ||(dx, dT, dp)|| of steps, corrections and tangents (cycles): states / the
     orbit's amplitude A = max_i (max x_i - min x_i) / 2, T / T, p / max(|p|, 1), taken at the
     previous point. pmin/pmax default -inf/+inf. */
  /* progress: called after each accepted step (a callback may call wg_interrupt_request) */
  void (*progress)(void *ud, long step, double p, double T);
  void *progress_ud;
  /* the caller's multiple-shooting unknowns (wg_cont_lco and wg_lco_correct only; borrowed,
     read once by the first corrector): segment_starts[j * nx + i] = x_i(t_j), t_j = j T0 / m,
     j = 0 .. m-1, with nsegment_starts = m = segments rows, all finite. They replace the
     segment starts otherwise made by integrating x0, which fails for a strongly unstable orbit
     (its unstable direction amplifies every error over the period). Row 0 is x_0: x0 may then
     be NULL, or must equal row 0. NULL (default): the starts come from integrating x0. */
  const double *segment_starts;
  int nsegment_starts;
} wg_cont_opts;

void wg_cont_opts_default(wg_cont_opts *o);

/* ---- equilibria and Hopf points -------------------------------------------------------------- */

/* Newton on f(x; p) = 0 from the guess x (updated in place), the Jacobian analytic or by
 * differences as the system provides. */
wg_status wg_equilibrium(wg_system *s, double *x, int max_iter, double tol, int *iters,
                         wg_err *err);

/* Pseudo-arclength continuation of equilibria from x0 at the system's current parameter:
 * eigenvalues (LAPACK) at every point, stability, HB (a complex pair through the imaginary
 * axis: located by Newton on the bordered Hopf system) and LP (folds: dp/ds changes sign,
 * located by bisection on s) marked. */
wg_status wg_cont_equilibria(wg_system *s, const double *x0, const wg_cont_opts *o,
                             wg_branch **out, wg_err *err);

typedef struct wg_hopf {
  int nx;
  double p, omega;          /* the parameter and the frequency (rad per unit time) */
  double *x;                /* the equilibrium */
  double *vr, *vi;          /* the critical eigenvector, v = vr + i vi, |v| = 1, vr . vi = 0 */
  double l1;                /* the first Lyapunov coefficient when computed (NaN: not) */
} wg_hopf;

wg_hopf *wg_hopf_new(int nx, wg_err *err);
void wg_hopf_free(wg_hopf *h);
/* Locates a Hopf point of the equilibria near (x, p) with the critical pair near i omega
 * (omega <= 0: the complex pair with the largest real part) by Newton on the extended system
 *   f(x, p) = 0,  J vr + omega vi = 0,  J vi - omega vr = 0,  c.vr = 1,  c.vi = 0
 * (3 nx + 2 unknowns x, vr, vi, omega, p; c the start's vr). The system is left at h->p. */
wg_status wg_hopf_locate(wg_system *s, int ip, const double *x, double p, double omega,
                         wg_hopf *h, wg_err *err);

/* ---- limit cycles ---------------------------------------------------------------------------- */

/* Continuation of periodic orbits from a guess (x0, T0) at the system's current parameter
 * (the first point is corrected before the branch is followed; it is labelled EP, and the
 * branch leaves it in direction o->dir of p).
 *
 * Returns WG_OK with *out a branch whenever the first cycle converged, however the run
 * ended: b->status is WG_OK for a normal end (p left [pmin, pmax]: the last point is located
 * on the bound and labelled EP; max_steps; the cycle shrank onto an equilibrium, i.e. the
 * branch ran into a Hopf point: last point EP), WG_ENOCONV when the step fell below dsmin
 * (b->reason has the corrector's last message), WG_EINTR when interrupted. Anything else
 * returns the error with *out = NULL: bad options (WG_EARG naming the field, also for
 * segments < 1 or > nsamples, and for segment_starts with nsegment_starts != segments, a
 * non-finite entry or x0 != its row 0), a first cycle that does not converge (WG_ENOCONV, also
 * when it collapses onto an equilibrium), an interrupt during it (WG_EINTR).
 * Special points are inserted as rows of their own between the regular points, labelled
 * LP, PD, NS, BP, UZ (see engine/cont/shoot.c for the test functions; a BP row is the branch
 * point itself, refined by Newton on a minimally augmented system from the located trial). */
wg_status wg_cont_lco(wg_system *s, const double *x0, double T0, const wg_cont_opts *o,
                      wg_branch **out, wg_err *err);

/* The same, started at a Hopf point with the critical-eigenvector guess of Dimitriadis 2008 Eq. 13:
 * x(t) = x_H + eps (vr cos(omega t) - vi sin(omega t)), T = 2 pi / omega; eps > 0 is the
 * amplitude of the guess (0: automatic, 1e-3 max(1, |x_H|) / |v|). The first cycle solves the
 * shooting equations with p free, the phase row vi . (x0 - x_guess) = 0 and the amplitude row
 * vr . (x0 - x_H) = eps |vr|^2 (a pseudo-arclength step from the Hopf point along its
 * tangent (vr, 0, 0)), so p lands on whichever side the cycles exist: o->dir is not used.
 * Point 0 of the branch is the Hopf point itself (label HB, T = 2 pi / omega,
 * x = xmax = xmin = x_H, multipliers 0, stable -1); point 1 the first cycle. Only h->nx, p,
 * omega, x, vr, vi are read (a hand-filled wg_hopf is fine; vr . vi = 0 is not required).
 * Return conventions as for wg_cont_lco. */
wg_status wg_cont_lco_from_hopf(wg_system *s, const wg_hopf *h, double eps,
                                const wg_cont_opts *o, wg_branch **out, wg_err *err);

/* The same continuation a step at a time (the stepping face, wagner.cont.steps): a run
 * object holding the problem, the iterator and the branch as it grows. wg_cont_lco_begin
 * starts from a Hopf point h (eps as for wg_cont_lco_from_hopf) or, with h = NULL, from the
 * orbit (x0, T0) as wg_cont_lco; it checks and corrects the start (errors as those functions,
 * *out = NULL) and puts the start's rows in the branch. wg_cont_run_step takes one
 * continuation step, appending its rows (special points included) to the branch: 1 while the
 * branch goes on, 0 once it has ended (branch status and reason say why; then nothing more
 * happens). The points are those of the one-call form with the same options, bit for bit;
 * o->progress is not called. The run owns its branch until wg_cont_run_disown (the caller
 * then frees it, after the run or after its last step); wg_cont_run_free frees the rest and
 * may be called at any step. The system must outlive the run. */
typedef struct wg_cont_run wg_cont_run;
wg_status wg_cont_lco_begin(wg_system *s, const double *x0, double T0, const wg_hopf *h,
                            double eps, const wg_cont_opts *o, wg_cont_run **out,
                            wg_err *err);
int wg_cont_run_step(wg_cont_run *r, wg_err *err);
int wg_cont_run_done(const wg_cont_run *r);
wg_branch *wg_cont_run_branch(const wg_cont_run *r);
void wg_cont_run_disown(wg_cont_run *r);
void wg_cont_run_free(wg_cont_run *r);

/* One periodic orbit: Newton on the shooting equations at fixed p from (x0, T) (updated in
 * place); the monodromy multipliers into mu (nx values sorted by decreasing |mu|, may be
 * NULL). The phase condition fixes x0[k] at the guess's value (k = o->phase_index, or the
 * component of f(x0) largest relative to its amplitude over the guess's orbit). WG_ENOCONV
 * (x0, T untouched) when Newton fails or the orbit collapses onto an equilibrium. With
 * o->segment_starts (multiple shooting from the caller's segment starts) x0 must be their row 0
 * and receives the converged x_0. */
wg_status wg_lco_correct(wg_system *s, double *x0, double *T, const wg_cont_opts *o,
                         double complex *mu, int *iters, wg_err *err);

/* The flow map over [0, T] with its sensitivities, at the system's current value of parameter
 * o->ip (integrator, tolerances from o): xT = phi(x0, T), Phi = dphi/dx0 (nx x nx column-major;
 * the monodromy matrix when x0 lies on a cycle of period T) and S = dphi/dp (nx), both from the
 * variational equations Phi' = J Phi, S' = J S + df/dp; Phi and S may be NULL. */
wg_status wg_lco_flow(wg_system *s, const double *x0, double T, const wg_cont_opts *o,
                      double *xT, double *Phi, double *S, wg_err *err);

/* ---- branch switching (shoot.c; added with the nonsmooth shooting and the secondary
 * bifurcations of the Lee airfoil) ---- */
/* Follows the branch that emanates from point k (0-based) of the LCO branch br: a branch point
 * (label BP: a multiplier +1 without a fold, e.g. the symmetry-breaking pitchfork of a
 * symmetric orbit) or a period doubling (label PD: the new branch has twice the period). A
 * point with another label is read by its multipliers (the nontrivial real one nearest +1:
 * BP, nearest -1: PD; neither within 0.1: WG_EARG). The new branch's direction t2 is the unit
 * vector of the two-dimensional kernel of the shooting Jacobian (over 2T for a PD) orthogonal
 * to the old branch's secant through points k - 1 and k + 1; its first point lies at distance
 * o->ds (scaled norm, i.e. a fraction of the orbit's amplitude) along o->dir * t2 (t2's
 * largest scaled component positive; dir = -1 gives the other half-branch, e.g. the mirror
 * image of a symmetry-breaking branch). o->ip must be br's parameter. Point 0 of the result is
 * the branch point itself (label BP or PD; for a PD the orbit of period 2T), point 1 the first
 * new cycle, then the continuation as wg_cont_lco (its return conventions). */
wg_status wg_cont_lco_switch(wg_system *s, const wg_branch *br, long k, const wg_cont_opts *o,
                             wg_branch **out, wg_err *err);
/* ---- end of branch switching ---- */

/* ---- fixed points of a Poincare map (pmap.c) ---- */
/* Natural-parameter continuation (o->ip, pmin, pmax, ds, dsmin, dsmax, dir, max_steps,
 * max_newton, newton_tol, kappa, fac_min, fac_max, method, rtol, atol, progress) of the fixed
 * points of the return map to the section x_k = c (k 0-based) crossed in direction dir (+1:
 * x_k increasing), from the guess x0 (its x_k is replaced by c) at the system's current
 * parameter; tmax bounds the return time. Rows: p, T = the return time, x = the fixed point,
 * the nx - 1 multipliers of the map and the trivial 1 (by decreasing |mu|), mu_err 0, stable
 * when all |mu| < 1 but the trivial one. Return conventions as for wg_cont_equilibria. */
wg_status wg_cont_pmap(wg_system *s, const double *x0, int k, double c, int dir, double tmax,
                       const wg_cont_opts *o, wg_branch **out, wg_err *err);

/* ---- incremental numerical continuation (inc.c) ---- */
/* Incremental numerical continuation (INC) of periodic orbits, Dimitriadis 2008, Sec. III (Eqs. 22-46)
 * with the scaled parameter of Sec. VI.B. The orbit is carried as m points x_j = x(j T / m),
 * j = 0 .. m-1, over one period; each step solves the forward-Euler discretisation of the
 * linearised periodic problem (Eqs. 27-38, natural; Eq. 39, pseudo-arclength) for the
 * increments of x_0, T and the parameter once, with no Newton iterations, and moves every
 * point by its increment (Eq. 30). Accuracy is first order in 1/m and in the step; the orbit is
 * never re-integrated. Multipliers are the eigenvalues of P = prod_j (I + T A_j / m), the
 * Euler approximation of the monodromy matrix (Eqs. 33-34, 45-46). See inc.c for the
 * equations as implemented.
 *
 * Options used from wg_cont_opts: ip, pmin, pmax (the last step is shortened to land on the
 * bound, labelled EP), ds (the constant step: of the scaled parameter lambda = p / r with
 * natural = 1, of pseudo-arclength in (x_0, T, lambda) otherwise), dir, max_steps, natural,
 * detect (LP at the point where d lambda / ds changes sign; PD / NS at the first point past
 * a change of stability), method, rtol, atol (the one integration of wg_cont_inc that
 * samples the starting orbit), progress. Every point has iters = 0. */
typedef struct wg_inc_info {
  long k;                   /* the point's index in the branch */
  double p, T;
  int m;
  const double *orbit;      /* the m points, orbit[j * nx + i] (borrowed, valid in the call) */
  double div_integral;      /* Eq. 41: (T / m) sum_j trace A_j ~ integral of div f over a
                               period (< 0: Poincare's condition for stability holds) */
  double growth;            /* Eq. 45: |P eps| / |eps| with eps = 0.1 x_0 (< 1: stable by
                               Dimitriadis 2008's one-vector test) */
} wg_inc_info;

typedef struct wg_inc_opts {
  double r;                 /* Sec. VI.B: the continuation runs in lambda = p / r (r > 0,
                               default 1: p itself); ds and the arclength are in lambda */
  double mu_err_max;        /* above this |trivial multiplier - 1| the stability is -1
                               (undecided); default 0.25 (the Euler product's trivial
                               multiplier is off by ~10/m for a cycle that turns once) */
  void (*monitor)(void *ud, const wg_inc_info *info); /* called at every point (may be NULL) */
  void *monitor_ud;
} wg_inc_opts;

void wg_inc_opts_default(wg_inc_opts *io);

/* INC from the orbit through x0 with period T0 at the system's current parameter: the orbit is
 * sampled at m points (m >= 3) by one integration over T0 (o->method, rtol, atol), then
 * continued. io and o may be NULL (defaults). Bad arguments (m < 3, T0 <= 0, non-finite x0,
 * r <= 0, ds <= 0, ip out of range, |x(T0) - x0| larger than 0.1 of the orbit's size)
 * return WG_EARG and *out = NULL. A run that cannot go on (a singular INC system, a
 * non-finite value, an interrupt) returns its status with *out holding the points so far and
 * the reason; bounds and max_steps end with WG_OK. */
wg_status wg_cont_inc(wg_system *s, const double *x0, double T0, int m, const wg_inc_opts *io,
                      const wg_cont_opts *o, wg_branch **out, wg_err *err);
/* The same from an orbit already sampled: X[j * nx + i] = x_i(j T0 / m), j = 0 .. m-1. */
wg_status wg_cont_inc_orbit(wg_system *s, int m, const double *X, double T0,
                            const wg_inc_opts *io, const wg_cont_opts *o, wg_branch **out,
                            wg_err *err);
/* ---- end of incremental numerical continuation ---- */

#ifdef __cplusplus
}
#endif
#endif
