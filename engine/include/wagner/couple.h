/* Discrete-time aerodynamic blocks and their coupling to any structure (Zhang, Wang, Ye & Quan
 * 2012, Eq. 10).
 *
 * Block. A load solver (wg_loads, wagner/rom.h: Wagner indicial loads, Leishman-Beddoes, a
 * trained NARX network) runs on the aerodynamic time s = V t / bref at its own fixed step ds.
 * It sees nq coordinates q and their rates dq/ds and returns nf load coefficients c. A block
 * places it on a structure with n generalized coordinates eta:
 *     motion map T (nq x n):  q = T eta,  dq/ds = T d(eta)/ds
 *     load map   P (n x nf):  generalized forces f_aero = (rho V^2 / 2) P c
 * For a typical section (eta = (h, alpha[, beta]), h in metres, down; q = (h / b, alpha);
 * c = (C_l, C_m about the elastic axis)): T = [1/b 0 ..; 0 1 ..], P = [-2b 0; 0 4b^2; 0 0]
 * (lift -q 2b C_l on h, moment q (2b)^2 C_m on alpha): wg_block_section_maps.
 *
 * Structure. A wg_model's structural matrices M, B, K (its own aerodynamics, Q and A, are not
 * used) plus nonlinear elements (wagner/nl.h) whose laws need no internal states and no rate
 * term d (polynomial springs, freeplay, piecewise-linear springs, friction):
 *     M eta_tt + B eta_t + K eta = f_aero + sum_e f_e,   f_e = -F_e(a_e.eta, a_e.eta_t) w_e.
 * On the time s, with x = (eta, d(eta)/ds) and the nonlinear forces gathered into
 * r = f_aero and f_nl,
 *     x' = A x + Bc c + N f_nl,
 *     A = [0 I; -(b/V)^2 M^-1 K, -(b/V) M^-1 B],  Bc = [0; (rho b^2 / 2) M^-1 P],
 *     N = [0; (b/V)^2 M^-1]                        (b = the model's bref).
 * For a nondimensional section (b = 1, rho = 1, omega_alpha = 1) V is the reduced velocity V*
 * and these are the matrices of Zhang et al. (2012) Sec. III.
 *
 * Coupler. Eq. (10) with the loads and the element forces evaluated once per step:
 *     c_n = loads(T eta_n, T eta'_n),  g_n = Bc c_n + N f_nl(x_n)
 *     x~      = x_n + ds [ (3 A x_n - A x_{n-1}) / 2 + (3 g_n - g_{n-1}) / 2 ]
 *     x_{n+1} = x_n + ds [ (A x_n + A x~) / 2     + (3 g_n - g_{n-1}) / 2 ]
 * (the corrector is the trapezoidal rule with g_{n+1} extrapolated as 2 g_n - g_{n-1}, Eq. 9).
 * The first step has no history: x_{-1} = x_0, g_{-1} = g_0. Freeplay and other kinks are
 * taken as they come (the element's branch at x_n; the fixed step does not locate switches).
 */
#ifndef WAGNER_COUPLE_H
#define WAGNER_COUPLE_H

#include "wagner/model.h"
#include "wagner/nl.h"
#include "wagner/rom.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wg_aero_block {
  wg_loads *loads;
  const wg_mat *T; /* nq x n real */
  const wg_mat *P; /* n x nf real */
} wg_aero_block;

/* The maps of a typical section with n = 2 or 3 coordinates (h, alpha[, beta]) and semi-chord
 * b, into T (2 x n) and P (n x 2), the caller's. */
wg_status wg_block_section_maps(int n, double b, wg_mat *T, wg_mat *P, wg_err *err);

typedef struct wg_coupled wg_coupled;

/* The coupled system of the model's structure, ne elements (copied; relative ones scaled by
 * a^T K a as wg_system_model does) and the block (its maps copied, its load solver borrowed:
 * it must outlive the coupled system) at speed V (> 0) and density rho (> 0). Errors:
 * WG_EDIM for maps that do not fit the model or the loads, WG_EUNSUPPORTED for an element with
 * internal states or a rate term, WG_ENOTPD for a singular M. */
wg_coupled *wg_coupled_new(const wg_model *m, int ne, const wg_nl *const *e, const wg_aero_block *blk,
                           double V, double rho, wg_err *err);
void wg_coupled_free(wg_coupled *c);
/* 2 n: the states (eta, d(eta)/ds). */
int wg_coupled_nx(const wg_coupled *c);
/* A (2n x 2n), Bc (2n x nf), N (2n x n) of the header comment (borrowed, read only). */
void wg_coupled_matrices(const wg_coupled *c, const wg_mat **A, const wg_mat **Bc, const wg_mat **N);

/* Runs nsteps steps of Eq. (10) from x0 (2n values). The loads are reset at q0 = T eta_0
 * first. Writes X (nsteps + 1 rows of 2n, row-major: X[k * nx + i]) and, when F is not NULL,
 * the load coefficients F[k * nf + j] (the last row from one extra call at the final state).
 * Polls wg_interrupted() every 256 steps (and reports progress there when progress is not
 * NULL). *done is the number of rows holding both a state and its load (nsteps + 1 on
 * success); on WG_EINTR, or on WG_ENONFINITE when a state or load is not finite, the rows
 * before *done are valid. Allocates nothing. */
wg_status wg_coupled_run(wg_coupled *c, const double *x0, long nsteps, double *X, double *F,
                         long *done, wg_couple_progress progress, void *progress_ud, wg_err *err);

#ifdef __cplusplus
}
#endif
#endif
