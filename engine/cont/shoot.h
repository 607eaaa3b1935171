/* Shooting, internal to engine/cont: the workspace shared by the three files of the shooting
 * problem (shoot.c: the problem, its corrector and its entry points; shoot_flow.c: the flow map,
 * its sensitivities and saltations, the linear algebra and the Floquet multipliers;
 * shoot_bif.c: event location, the branch point's refinement and branch switching). The
 * equations are at the head of shoot.c. */
#ifndef WAGNER_CONT_SHOOT_H
#define WAGNER_CONT_SHOOT_H

#include <complex.h>
#include <lapacke.h>

#include "wagner/cont.h"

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

typedef struct step_ctx {
  int natural;
  double bp_P; /* det test at P with the step's rows */
} step_ctx;

void wg_sh_pt_copy(pt *d, const pt *a, int nx, int nm);
void wg_sh_shoot_free(shoot *sh);
wg_status wg_sh_check_opts(const wg_system *s, const wg_cont_opts *o, wg_err *err);
wg_status wg_sh_no_segment_starts(const wg_cont_opts *o, const char *fn, wg_err *err);
shoot *wg_sh_shoot_new(wg_system *s, const wg_cont_opts *o, wg_err *err);
wg_status wg_sh_newton(shoot *sh, pt *q, int want_S, int cont, wg_err *err);
wg_status wg_sh_finish_point(shoot *sh, pt *q, wg_err *err);
wg_status wg_sh_tangent(shoot *sh, pt *q, int natural, int dir, wg_err *err);
void wg_sh_set_phase(shoot *sh, const double *x0, const double *f0, const double *xmax,
                      const double *xmin);
long wg_sh_push_pt(shoot *sh, wg_branch *b, long at, const pt *q, wg_label lab, wg_err *err);
void wg_sh_run(shoot *sh, wg_branch *b, wg_err *err);
void wg_sh_fill_stats(shoot *sh, wg_branch *b, long nfev0);
wg_status wg_sh_aug_f(wg_system *a, double t, const double *y, double *dy, wg_err *err);
wg_status wg_sh_aug_sw(wg_system *a, double t, const double *y, double *g, wg_err *err);
void wg_sh_aug_free(void *p);
wg_status wg_sh_set_p(shoot *sh, double p, wg_err *err);
double wg_sh_seg_time(const shoot *sh, double T, int j);
wg_status wg_sh_flow_var_events(shoot *sh, const double *x, double t0, double t1, int with_S,
                                 wg_err *err);
wg_status wg_sh_flow(shoot *sh, const double *u, int mode, wg_traj *tr, double *xT, double *J,
                      wg_err *err);
wg_status wg_sh_flow_fd(shoot *sh, const double *u, const double *xT, double *J, int want_S,
                         double amp, wg_err *err);
wg_status wg_sh_init_segments(shoot *sh, double *u, wg_err *err);
void wg_sh_shift_vec(shoot *sh, const pt *q);
wg_status wg_sh_solve(shoot *sh, const double *J, double *b, wg_err *err);
double wg_sh_det_norm(shoot *sh, const double *J);
double wg_sh_wnorm(const shoot *sh, const double *v);
void wg_sh_set_weights(shoot *sh, const double *u, double amp);
double wg_sh_extremes(shoot *sh, double *xmax, double *xmin);
void wg_sh_monodromy(shoot *sh, const pt *q);
wg_status wg_sh_floquet(shoot *sh, pt *q, wg_err *err);
wg_status wg_sh_correct_at(shoot *sh, const pt *P, double s, pt *q, int natural, wg_err *err);
wg_status wg_sh_locate(shoot *sh, const pt *P, double sb, double fa, double fb, int type,
                        double target, int natural, wg_err *err);
wg_status wg_sh_specials(shoot *sh, wg_branch *b, step_ctx *c, int *ns_on_q, wg_err *err);

#endif
