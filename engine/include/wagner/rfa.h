/* Rational function approximation of tabulated generalized aerodynamic forces Q(ik) into the
 * Laplace domain, and the augmented state-space models built from them.
 * Equations as implemented: docs/methods/rfa.md. Seeds: 003 (Botez et al., Eqs. 22-45), 000
 * (Dimitriadis, Eqs. 49-52), 004 (Looye).
 *
 *  Roger least squares:  Q(ik) = A0 + A1 ik + A2 (ik)^2 + sum_j A_{2+j} ik / (ik + b_j)
 *  matrix Pade:          the same per column c, with its own lags b_{j,c}
 *  minimum state:        Q(ik) = A0 + A1 ik + A2 (ik)^2 + D (ik I - R)^-1 E ik, R = -diag(b)
 *
 * Lags are reduced-frequency poles (b_j > 0). All coefficient matrices are real. Fits are
 * weighted least squares over the tabulated k (LAPACK xGELSD); lags can be optimised (NLopt's
 * BOBYQA on log b); the minimum-state D and E are found by alternating least squares with
 * relaxation. Each element's error is normalised by the element's largest |Q_ij(k)|.
 */
#ifndef WAGNER_RFA_H
#define WAGNER_RFA_H

#include "wagner/model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wg_rfa_kind { WG_RFA_ROGER = 0, WG_RFA_PADE = 1, WG_RFA_MINSTATE = 2 } wg_rfa_kind;

typedef struct wg_rfa_opts {
  int nlags;            /* Roger / Pade: lags (per column for Pade); minimum state: lag states */
  const double *lags;   /* initial lags (nlags values, used for every column with Pade), or NULL
                           for b_j = 1.7 k_max (j/(nlags+1))^2 (Dimitriadis 2008 Eq. 50) */
  int optimize;         /* optimise the lags */
  int exact_k0;         /* reproduce Q(0) exactly (needs k = 0 in the table) */
  const double *weights;/* weight of each tabulated k (nk values), or NULL for 1 */
  int max_iter;         /* minimum state: D/E iterations (200); optimisation: evaluations (400) */
  double relax;         /* minimum state: relaxation of the D and E updates, (0, 1] (0.5) */
  double tol;           /* relative change of the error that stops the iterations (1e-10) */
} wg_rfa_opts;

void wg_rfa_opts_default(wg_rfa_opts *o);

typedef struct wg_rfa {
  wg_rfa_kind kind;
  int n;          /* size of Q */
  int nl;         /* lags (per column for Pade) */
  int nk;         /* tabulated reduced frequencies used in the fit */
  wg_mat *A0, *A1, *A2; /* n x n real */
  wg_mat **Aj;    /* Roger, Pade: nl matrices n x n (Pade: column c of Aj[l] goes with b[l][c]) */
  double *b;      /* lags: Roger and minimum state nl values; Pade nl x n (lag l of column c at b[l + nl*c]) */
  wg_mat *D, *E;  /* minimum state: n x nl and nl x n */
  double *k;      /* the tabulated k (nk) */
  double *err;    /* normalised error |Qfit_ij(k) - Q_ij(k)| / max_k |Q_ij|, n x n x nk (i fastest) */
  double rms;     /* weighted RMS of the normalised errors over all elements and k */
  double max_err; /* largest normalised error */
  int iterations; /* minimum-state iterations or optimiser evaluations used */
  int states;     /* aerodynamic lag states of the state-space form: Roger/Pade n*nl, MS nl */
} wg_rfa;

/* Fits Q[0..nk-1] (n x n complex) tabulated at increasing k[0..nk-1] >= 0. */
wg_status wg_rfa_fit(wg_rfa_kind kind, int nk, const double *k, const wg_mat *const *Q,
                     const wg_rfa_opts *opts, wg_rfa **out, wg_err *err);
/* Q(ik) of the fit at any k >= 0 (Q n x n complex). */
wg_status wg_rfa_eval(const wg_rfa *r, double k, wg_mat *Q, wg_err *err);
void wg_rfa_free(wg_rfa *r);

/* A model with base's structure (M, B, K, g, bref, rho) and the fit as its aerodynamics: Q(ik)
 * from the fit, and the augmented time-domain state space (Dimitriadis 2008 Eqs. 51-52),
 * x = (eta, eta', lag states), for the p-method ("P-LS" of Botez et al. 2003). The fit is copied. */
wg_model *wg_rfa_model(const wg_model *base, const wg_rfa *r, wg_err *err);

#ifdef __cplusplus
}
#endif
#endif
