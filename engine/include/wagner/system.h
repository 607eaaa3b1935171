/* First-order systems x' = f(t, x; p): what integrators, continuation and normal forms see.
 *
 * A system has nx states, np named parameters (current values in p[]), a vector field f, and
 * optionally an analytic Jacobian df/dx, parameter derivatives df/dp_i and nsw switching
 * functions g_i(t, x) marking where f is not smooth (freeplay gap edges, breakpoints, ...).
 *
 * Modes. A nonsmooth f is smooth on each side of every switching surface. Each switching
 * function has a mode, +1 or -1: the side of the surface whose branch of f is used. With
 * use_modes = 0, f picks the side from the state itself (mode = sign of g_i); with
 * use_modes = 1, f uses mode[] as it stands, so that f is the smooth continuation of one branch
 * across the surface. Event-locating integrators set use_modes = 1, step with frozen modes,
 * locate sign changes of g_i on the dense output, stop there and flip mode[i]; that is what
 * gives event times to the integration tolerance. Continuation and shooting use use_modes = 0.
 *
 * Second-order structure. n2 > 0 says x = (eta[n2], eta'[n2], z[nx - 2 n2]) with the first n2
 * components of f equal to eta'. Newmark-beta needs it.
 *
 * Linear part. Alin, when not NULL, is an nx x nx column-major matrix with f = Alin x + r(t, x)
 * where r is the "load" (nonlinear and external forces); the hybrid linear multistep scheme of
 * Zhang et al. 2012 treats Alin x implicitly and r explicitly. It is owned by the system's impl.
 *
 * Counters: nfev / njev count calls of f / jac through wg_system_f / wg_system_jac (the
 * integrators report differences of them).
 *
 * No allocation happens in f, jac or sw: workspaces belong to impl and are sized at creation.
 */
#ifndef WAGNER_SYSTEM_H
#define WAGNER_SYSTEM_H

#include "wagner/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WG_SYS_MAXP 96      /* named parameters per system */
#define WG_SYS_PNAME 32     /* bytes per parameter name, with the terminating NUL */

typedef struct wg_system wg_system;

/* dx = f(t, x) (nx values). */
typedef wg_status (*wg_sys_f_fn)(wg_system *s, double t, const double *x, double *dx,
                                 wg_err *err);
/* J = df/dx, nx x nx column-major (J[i + nx*j] = df_i/dx_j). */
typedef wg_status (*wg_sys_jac_fn)(wg_system *s, double t, const double *x, double *J,
                                   wg_err *err);
/* out = df/dp_ip (nx values), ip 0-based. */
typedef wg_status (*wg_sys_dfdp_fn)(wg_system *s, double t, const double *x, int ip,
                                    double *out, wg_err *err);
/* g = the nsw switching functions at (t, x). */
typedef wg_status (*wg_sys_sw_fn)(wg_system *s, double t, const double *x, double *g,
                                  wg_err *err);
/* Called after parameter p[ip] has changed (NULL: nothing to do). Rebuilds what depends on it
 * (the model's A(U), for instance). */
typedef wg_status (*wg_sys_param_fn)(wg_system *s, int ip, wg_err *err);

struct wg_system {
  int nx;                               /* states */
  int n2;                               /* second-order coordinates (0: none declared) */
  int np;                               /* named parameters */
  double p[WG_SYS_MAXP];                /* their current values */
  char pname[WG_SYS_MAXP][WG_SYS_PNAME];
  int nsw;                              /* switching functions */
  int *mode;                            /* nsw modes (+1/-1), owned by impl; NULL if nsw = 0 */
  int use_modes;                        /* 1: f uses mode[]; 0: f picks sides from x */
  const double *Alin;                   /* optional linear part (see above) */
  wg_sys_f_fn f;
  wg_sys_jac_fn jac;                    /* NULL: finite differences */
  wg_sys_dfdp_fn dfdp;                  /* NULL: finite differences */
  wg_sys_sw_fn sw;                      /* NULL when nsw = 0 */
  wg_sys_param_fn param_changed;
  long nfev, njev;                      /* calls through wg_system_f / wg_system_jac */
  double *work;                         /* 8 nx doubles of scratch for the FD Jacobians and
                                           df/dp (wagner/deriv.h) */
  double *dwork;                        /* nx^2 + nx doubles for the directional and parameter
                                           derivatives (wagner/deriv.h), allocated on first
                                           use; NULL until then */
  char name[64];
  void *impl;
  void (*free_impl)(void *impl);
};

/* A system shell with nx states: work allocated, everything else empty. NULL on failure. */
wg_system *wg_system_new(int nx, const char *name, wg_err *err);
/* Frees the system and its impl (NULL is fine). */
void wg_system_free(wg_system *s);

/* Evaluates f and counts it; checks that the result is finite (WG_ENONFINITE names the first
 * bad component and t). */
wg_status wg_system_f(wg_system *s, double t, const double *x, double *dx, wg_err *err);
/* The Jacobian: analytic when s->jac is set, else forward differences (wg_system_jac_fd). */
wg_status wg_system_jac(wg_system *s, double t, const double *x, double *J, wg_err *err);
/* Forward-difference Jacobian with steps sqrt(eps) max(|x_j|, 1); the fallback, and the check
 * the analytic Jacobians are tested against. The core's derivative family (wagner/deriv.h:
 * wg_deriv_jac_fd); allocates nothing. */
wg_status wg_system_jac_fd(wg_system *s, double t, const double *x, double *J, wg_err *err);
/* df/dp_ip: analytic when s->dfdp is set, else central differences in p[ip] (which calls
 * param_changed and restores the value). */
wg_status wg_system_dfdp(wg_system *s, double t, const double *x, int ip, double *out,
                         wg_err *err);
/* df/dp_ip by central differences in p[ip] alone (the fallback of wg_system_dfdp, also for
 * implementations that difference some parameters themselves). */
wg_status wg_system_dfdp_fd(wg_system *s, double t, const double *x, int ip, double *out,
                            wg_err *err);
/* Switching functions (nothing to do when nsw = 0). */
wg_status wg_system_sw(wg_system *s, double t, const double *x, double *g, wg_err *err);
/* Sets every mode[i] from the sign of g_i(t, x) (g = 0 counts as +1). */
wg_status wg_system_sync_modes(wg_system *s, double t, const double *x, wg_err *err);

/* The index of a parameter by name, or -1. */
int wg_system_param_index(const wg_system *s, const char *name);
/* Sets p[ip] = v and calls param_changed. */
wg_status wg_system_set_param(wg_system *s, int ip, double v, wg_err *err);
/* Restores parameter ip to v at the end of a computation that ended with status st: returns st
 * when it failed (err keeps that first error; a failure of the restore itself is dropped), else
 * the restore's status (err set by it). */
wg_status wg_system_restore_param(wg_system *s, int ip, double v, wg_status st, wg_err *err);
/* Adds a parameter name (for system builders); returns its index, -1 when full. */
int wg_system_add_param(wg_system *s, const char *name, double value);

#ifdef __cplusplus
}
#endif
#endif
