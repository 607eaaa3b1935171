/* Discrete-time aerodynamic reduced-order models (Zhang, Wang, Ye & Quan 2012):
 * load solvers, the recursive RBF (NARX) network, and the coupling of a linear structure with
 * any load solver by the hybrid linear multistep scheme of their Eq. (10).
 *
 * Time. Everything here runs on the aerodynamic time s = V t / b (semi-chords travelled), at a
 * fixed step ds. A discrete-time ROM is tied to the step it was trained at (seed Sec. III), and
 * since the aerodynamics sees only the motion against s, a ROM trained at one reduced velocity
 * V* = V / (b w_alpha) applies at another one as long as ds is the same: V* enters only the
 * structural matrices (w_alpha t = s / V*). This is the seed's "fixed Mach number, varied
 * V*" setting.
 *
 * Load solvers (wg_loads). A load solver maps the motion of nq generalized coordinates q
 * (for a typical section q = (h/b, alpha), h positive down, alpha nose up, in rad) to nf load
 * coefficients f (for a section f = (C_l, C_m), C_m about the elastic axis, nose up), one call
 * per time step, in order: step k receives q_k and dq/ds at s_k and commits its internal
 * state. reset starts it at rest (steady flow) at q0. Implementations: the linear Wagner
 * (Jones) aerodynamics of a typical section (wg_loads_wagner), the Leishman-Beddoes dynamic
 * stall model (wg_loads_lb, wagner/lb.h) and a trained NARX network (wg_narx_loads).
 *
 * Coupling. wagner/couple.h places a load solver on any structure (a wg_model's M, B, K and
 * nonlinear elements) through a motion map and a load map, and marches the two by Eq. (10) of
 * Zhang et al. (2012); wg_couple_run below is the same march on raw state matrices.
 */
#ifndef WAGNER_ROM_H
#define WAGNER_ROM_H

#include "wagner/mat.h"
#include "wagner/rbf.h"
#include "wagner/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- load solvers --------------------------------------------------------------------- */

typedef struct wg_loads {
  int nq;       /* generalized coordinates read */
  int nf;       /* load coefficients returned */
  double ds;    /* the fixed step the solver was built for */
  void *ctx;
  /* Start at rest at q0 (nq values): steady flow, zero rates. */
  wg_status (*reset)(void *ctx, const double *q0, wg_err *err);
  /* One step: q and qd = dq/ds at the current time; writes f (nf values) and commits. */
  wg_status (*step)(void *ctx, const double *q, const double *qd, double *f, wg_err *err);
} wg_loads;

/* Linear unsteady aerodynamics of a pitch-plunge section (Theodorsen's non-circulatory terms,
 * Wagner's indicial function phi(s) = 1 - A1 e^{-b1 s} - A2 e^{-b2 s} for the circulation):
 *     w  = h' / b + alpha + (1/2 - a) alpha'                     (3/4-chord downwash angle)
 *     G  = (1 - A1 - A2) w + A1 b1 z1 + A2 b2 z2,   z_i' = w - b_i z_i
 *     C_l = pi (xi'' + alpha' - a alpha'') + 2 pi G                        (xi = h / b)
 *     C_m = (pi/2) (a xi'' - (1/2 - a) alpha' - (1/8 + a^2) alpha'') + pi (a + 1/2) G
 * z_i advanced exactly for w linear over the step; the accelerations, which a load solver fed
 * with (q, q') does not see, by the second-order backward difference of q' (first order on
 * the first steps). */
typedef struct wg_loads_wagner {
  double a;            /* elastic axis, semi-chords aft of mid-chord */
  double A1, b1, A2, b2;
  double ds;
  /* state */
  double z[2];
  double qd1[2], qd2[2]; /* q' one and two steps back */
  double w1;             /* the downwash one step back */
  int nhist;             /* steps of q' history available (0, 1, 2) */
} wg_loads_wagner;

/* Fills *w (the caller's storage, which ld->ctx points into) and the interface *ld. A1..b2 are
 * Wagner's function coefficients (Jones: 0.165, 0.0455, 0.335, 0.3). */
wg_status wg_loads_wagner_init(wg_loads_wagner *w, wg_loads *ld, double a, double A1, double b1,
                               double A2, double b2, double ds, wg_err *err);

/* The Leishman-Beddoes dynamic-stall model (wagner/lb.h) as the load solver of a pitch-plunge
 * section with its elastic axis at a: alpha = alpha_mean + q[1] (alpha_mean: the incidence at
 * which the springs are unloaded), LB's pitch rate 2 alpha', the quarter-chord
 * plunge rate h'_{c/4} / b = xi' - (1/2 + a) alpha' (h down, so the 3/4-chord incidence is
 * alpha + xi' + (1/2 - a) alpha' as in the Wagner solver), and
 *     f = (C_L, C_M,ea),   C_M,ea = C_M,c/4 + (1/2) (a + 1/2) C_N.
 * The first step after a reset starts the model in the steady state at that step's inputs. */
struct wg_lb_params;
typedef struct wg_loads_lb wg_loads_lb;
/* A new solver (malloc'd, free with wg_loads_lb_free) copying the checked params. */
wg_status wg_loads_lb_new(wg_loads_lb **out, wg_loads *ld, const struct wg_lb_params *p, double a,
                          double alpha_mean, double ds, wg_err *err);
void wg_loads_lb_free(wg_loads_lb *l);

/* ---- forced motion --------------------------------------------------------------------- */

/* dq/ds of the rows of Q (N x nq, N >= 3, rows at the step ds) by second-order differences
 * (central inside, one-sided at both ends), into R (N x nq, the caller's). */
wg_status wg_rom_rates(const wg_mat *Q, double ds, wg_mat *R, wg_err *err);
/* The load solver driven by the prescribed motion: reset at Q's first row, then one step per
 * row with the rates Qd (N x nq), loads into F (N x nf). work holds 2 nq + nf doubles. Polls
 * wg_interrupted() every 1024 steps (WG_EINTR). */
wg_status wg_loads_drive(wg_loads *ld, const wg_mat *Q, const wg_mat *Qd, wg_mat *F, double *work,
                         wg_err *err);

/* ---- coupling of raw state matrices ------------------------------------------------------ */

typedef void (*wg_couple_progress)(void *ud, long step, long nsteps);

/* The Eq. (10) march of wagner/couple.h on a structure given directly as x' = A x + B f
 * (x = (q, dq/ds, extra states); the loads read x[0 .. nq) and x[nq .. 2 nq)), for structures
 * that are not a wg_model. X, F, *done, progress and the polling as wg_coupled_run. */
wg_status wg_couple_run(const wg_mat *A, const wg_mat *B, wg_loads *ld, const double *x0,
                        long nsteps, double *X, double *F, long *done, wg_couple_progress progress,
                        void *progress_ud, wg_err *err);

/* ---- recursive RBF network (NARX) ------------------------------------------------------- */

/* The recursive network of seed Eq. (4):
 *     y_k = net(x_k),  x_k = (u_k, u_{k-1}, ..., u_{k-m}, y_{k-1}, ..., y_{k-n})
 * with u the nu inputs (generalized coordinates) and y the ny outputs (load coefficients); the
 * regressor has nu (m + 1) + ny n components, ordered u_k, u_{k-1}, ..., then y_{k-1}, ...
 * (n = 0 gives a non-recursive, finite-impulse-response network).
 *
 * Linear part (linear = 1 when training): net(x) = L^T (x, 1) + rbf(x), with L ((dim + 1) x ny)
 * the least-squares ARX fit of the training targets and the Gaussian network trained on what
 * the ARX model leaves (two stages). linear = 0 is the seed's pure Gaussian network. The linear
 * part is what lets a recursive network run free on a linear or mildly nonlinear aerodynamics:
 * see docs/methods/rbf-roms.md for the measurements.
 *
 * Rates (rates = 1): the inputs are the coordinates and their rates, u = (q, dq/ds), so nu must
 * be even and the network read as a load solver takes nq = nu / 2 coordinates and feeds both q
 * and q' (the structural velocities a CFD solver's moving mesh also sees). rates = 0 is the
 * seed's displacement-only input. */
typedef struct wg_narx wg_narx;

typedef struct wg_narx_info {
  int nu, ny, m, n;
  int dim;       /* regressor length */
  double ds;     /* training step */
  long nsamples; /* regressor rows trained on */
  int linear;    /* 1 if the network has a linear (ARX) part */
  int rates;     /* 1 if the inputs are (q, q') */
} wg_narx_info;

/* Regressor rows of one record: U (N x nu), Y (N x ny) give N - d rows, d = max(m, n),
 * k = d .. N-1, into X ((N - d) x dim) and T ((N - d) x ny), created by the caller. */
wg_status wg_narx_regressors(const wg_mat *U, const wg_mat *Y, int m, int n, wg_mat *X, wg_mat *T,
                             wg_err *err);

/* Trains on nrec records (U[r], Y[r]), regressors never straddling two records. */
wg_status wg_narx_train(wg_narx **out, int nrec, const wg_mat *const *U, const wg_mat *const *Y,
                        int m, int n, double ds, int linear, int rates, const wg_rbf_opts *opts,
                        wg_err *err);
/* Wraps a network (taking ownership of net, also on failure) with its delay structure and, when
 * lin is not NULL, the linear part ((dim + 1) x ny column-major, copied). */
wg_status wg_narx_wrap(wg_narx **out, wg_rbf *net, const double *lin, int rates, int nu, int ny,
                       int m, int n, double ds, long nsamples, wg_err *err);
void wg_narx_free(wg_narx *r);
void wg_narx_get_info(const wg_narx *r, wg_narx_info *info);
const wg_rbf *wg_narx_net(const wg_narx *r);
/* The linear part ((dim + 1) x ny, column-major; row dim is the constant), or NULL. */
const double *wg_narx_linear(const wg_narx *r);
/* y (ny) = net(x) (dim values); work holds wg_rbf_work_size(net) doubles. */
wg_status wg_narx_eval(const wg_narx *r, const double *x, double *y, double *work, wg_err *err);

/* Free-run (recursive) prediction: Yp (N x ny) gets Y0's first d = max(m, n) rows, then
 * y_k = net(u_k..u_{k-m}, yp_{k-1}..yp_{k-n}) for k = d .. N-1. One-step-ahead prediction
 * (onestep = 1) feeds the measured Y0 instead of the predictions. */
wg_status wg_narx_predict(const wg_narx *r, const wg_mat *U, const wg_mat *Y0, int onestep,
                          wg_mat *Yp, wg_err *err);

/* The network as a load solver (nq = nu, or nu / 2 with rates; nf = ny). reset fills the input
 * history with q0 and the output history with the network's fixed point y = net(q0.., y..)
 * (iterated from y = 0; *run records whether it converged). The run state is one malloc'd
 * block owned by the caller (wg_narx_run_free), sized once; steps allocate nothing. */
typedef struct wg_narx_run wg_narx_run;
wg_status wg_narx_run_new(const wg_narx *r, wg_narx_run **out, wg_loads *ld, wg_err *err);
void wg_narx_run_free(wg_narx_run *run);
/* 1 if the last reset found the fixed point (residual below 1e-10 of the output scale). */
int wg_narx_run_converged(const wg_narx_run *run);

#ifdef __cplusplus
}
#endif
#endif
