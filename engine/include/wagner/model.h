/* Linear aeroelastic models: what the flutter solvers see.
 *
 * A model has n generalized coordinates eta and obeys, in the frequency domain,
 *
 *     M eta'' + B eta' + K eta = q Q(ik; Mach) eta,        q = rho V^2 / 2,
 *
 * with real n x n structural matrices M, B, K (SI units for dimensional models), a reference
 * length bref (the semi-chord for a section; reduced frequency k = omega bref / V), optional
 * uniform hysteretic structural damping g (K -> (1 + i g) K in the k-method), and the complex
 * generalized aerodynamic force matrix Q(ik) (force per unit dynamic pressure and unit eta).
 * Q is positive on the right-hand side: a force that does work on the structure.
 *
 * A model may also have a time-domain state-space form (aerodynamic lag states included),
 *
 *     x' = A(V, rho, Mach) x,   x = (eta, eta', aerodynamic states),
 *
 * whose first 2n states are eta and eta'. The p-method uses it.
 *
 * Nondimensional typical sections are expressed in this dimensional form with the semi-chord
 * b = 1 m, the pitch frequency omega_alpha = 1 rad/s and rho = 1 kg/m^3, so that a speed V in
 * m/s is the reduced speed U* = V / (b omega_alpha) and frequencies in rad/s are omega/omega_alpha.
 *
 * Solvers see only this interface (DESIGN.md: a solver never knows which model it solves).
 */
#ifndef WAGNER_MODEL_H
#define WAGNER_MODEL_H

#include "wagner/control.h"
#include "wagner/mat.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wg_model wg_model;

/* The ISA sea-level density (kg/m^3): the one default density of Wagner, for a model that
 * sets none (read it through wg_model_rho). */
#define WG_RHO_SEA_LEVEL 1.225

#define WG_MODEL_NAMELEN 64 /* bytes of a coordinate or state name, with its NUL */

/* Q(ik) at reduced frequency k >= 0 and Mach number, into Q (n x n complex, preallocated). */
typedef wg_status (*wg_model_q_fn)(const wg_model *m, double k, double mach, wg_mat *Q,
                                   wg_err *err);
/* The state matrix A (nx x nx real, preallocated) at speed V (m/s), density rho, Mach. */
typedef wg_status (*wg_model_a_fn)(const wg_model *m, double V, double rho, double mach,
                                   wg_mat *A, wg_err *err);
/* The force input matrix G (nx x n real, preallocated): a generalized force f added to the
 * right-hand side of the equations of motion enters the time-domain form as x' = A x + G f.
 * (G is the inverse of the total mass, apparent mass included, placed in the eta'' rows.) */
typedef wg_status (*wg_model_g_fn)(const wg_model *m, double V, double rho, double mach,
                                   wg_mat *G, wg_err *err);

struct wg_model {
  int n;              /* generalized coordinates */
  wg_mat *M, *B, *K;  /* n x n real, owned by the model (wg_mat_new) */
  double g;           /* uniform hysteretic structural damping (0: none) */
  double bref;        /* reference length for the reduced frequency (m) */
  double rho;         /* the solvers' default density (kg/m^3); 0: WG_RHO_SEA_LEVEL. A
                         nondimensional section sets the density its mass ratio refers to.
                         Read it with wg_model_rho */
  wg_model_q_fn Q;    /* frequency-domain aerodynamics; NULL if the model has none */
  int nx;             /* states of the time-domain form (0: none) */
  wg_model_a_fn A;    /* time-domain state matrix; NULL if none */
  wg_model_g_fn G;    /* force input matrix of the time-domain form; NULL if none */
  char name[64];      /* "section2", "modal", ... for messages and printing */
  /* Named fields a solver may vary (a section's mu, a, x_alpha, ...; NATA's and BACT's
   * parameters); nfields = 0 when the model has none. field_get reads field i; with_field
   * returns a new model equal to m but with field i set to v (NULL, err naming the field and
   * value, when the result would be invalid). m itself is never changed. */
  int nfields;
  const char *const *field_names;
  double (*field_get)(const wg_model *m, int i);
  wg_model *(*with_field)(const wg_model *m, int i, double v, wg_err *err);
  /* Names, owned by the model and freed with it. coord: the n generalized coordinates (a
   * section's "h", "alpha", "beta"; a modal model's mode names; "q1", "q2", ... where the
   * constructor has none). state: the nx states of the time-domain form, NULL while nx = 0:
   * the coordinates, their rates ("<coordinate>_dot") and the aerodynamic lag states
   * ("aero1", ...). Set with wg_model_set_coord_name and wg_model_set_nx. */
  char (*coord)[WG_MODEL_NAMELEN];
  char (*state)[WG_MODEL_NAMELEN];
  wg_control *ctl;    /* control inputs and outputs (wagner/control.h), owned by the model and
                         freed with it; NULL: none. Set with wg_model_set_control */
  void *impl;         /* type-specific data, freed by free_impl */
  void (*free_impl)(void *impl);
};

/* A model shell with n coordinates: zero M, B, K allocated, everything else empty. NULL on
 * failure (err says why). */
wg_model *wg_model_new(int n, const char *name, wg_err *err);
/* Frees the model, its matrices and its impl (NULL is fine; safe on a half-built model). */
void wg_model_free(wg_model *m);

/* Names coordinate i (0-based) of the model (and, when the model has a time-domain form, its
 * state and rate). WG_EARG for an index out of range, an empty name or one of
 * WG_MODEL_NAMELEN bytes or more. */
wg_status wg_model_set_coord_name(wg_model *m, int i, const char *name, wg_err *err);
/* Sets the number of states of the time-domain form (nx >= 2n, or 0 for none) and names them:
 * the coordinates, "<coordinate>_dot", then "aero1", "aero2", ... for the lag states. Every
 * constructor of a model with a time-domain form calls it (after naming its coordinates). */
wg_status wg_model_set_nx(wg_model *m, int nx, wg_err *err);
/* The index (0-based) of the coordinate named `name`, or -1. */
int wg_model_coord_index(const wg_model *m, const char *name);
/* Copies the coordinate names of src into dst (same n; the states of dst are renamed). */
wg_status wg_model_copy_coord_names(wg_model *dst, const wg_model *src, wg_err *err);

/* The model's default density: m->rho when it sets one (> 0), else WG_RHO_SEA_LEVEL (also for
 * m = NULL). Every solver and the binding take their default density from here. */
double wg_model_rho(const wg_model *m);

/* Gives the model the control description c (c->n must be the model's n): the model owns c
 * from then on (also on failure, when c is freed) and frees any description it had. NULL
 * removes the model's control description. */
wg_status wg_model_set_control(wg_model *m, wg_control *c, wg_err *err);
/* The model's control description, or NULL when it carries none. */
const wg_control *wg_model_control(const wg_model *m);

/* Evaluates Q, checking the output's shape and that the model has aerodynamics. */
wg_status wg_model_q(const wg_model *m, double k, double mach, wg_mat *Q, wg_err *err);
/* Evaluates A, checking the output's shape and that the model has a state-space form. */
wg_status wg_model_a(const wg_model *m, double V, double rho, double mach, wg_mat *A,
                     wg_err *err);

/* For model implementations: X = Mt^-1 R (LAPACK), then out(row0 + i, j) = sign X(i, j) for
 * every column j of R. A second-order model fills the eta'' rows of A with R = [Kt Bt], sign
 * -1 and of G with R = I, sign +1 (row0 = n). X has R's shape; nothing is allocated. */
wg_status wg_model_solve_rows(const wg_mat *Mt, const wg_mat *R, wg_mat *X, wg_mat *out, int row0,
                              double sign, wg_err *err);
/* A = [0 I; . .] and G = 0 above its eta'' rows: zeroes out and sets the identity block
 * (identity = 1, for A) of an n-coordinate model. */
void wg_model_clear_ss(wg_mat *out, int n, int identity);

/* Evaluates G, checking the output's shape and that the model has one. */
wg_status wg_model_g(const wg_model *m, double V, double rho, double mach, wg_mat *G,
                     wg_err *err);

/* A model with polynomial aerodynamics, Q(ik) = Q0 + ik Q1 + (ik)^2 Q2 (nq = 1..3 real n x n
 * matrices; quasi-steady stability-derivative aerodynamics have this form). Its time-domain
 * form needs no lag states: with s = ik V / bref,
 *   (M - q (bref/V)^2 Q2) eta'' + (B - q (bref/V) Q1) eta' + (K - q Q0) eta = 0,
 * x = (eta, eta'), nx = 2n. M, B, K and the Q's are copied. rho is the solvers' default
 * density (0: WG_RHO_SEA_LEVEL, see wg_model_rho). */
wg_model *wg_model_poly(const wg_mat *M, const wg_mat *B, const wg_mat *K, int nq,
                        const wg_mat *const *Q, double bref, double rho, wg_err *err);

#ifdef __cplusplus
}
#endif
#endif
