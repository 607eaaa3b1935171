/* Static aeroelasticity: divergence and control reversal, for any model with frequency-domain
 * aerodynamics (wagner/model.h). See docs/methods/static.md for the equations as implemented.
 *
 * Static equilibrium of a model M eta'' + B eta' + K eta = q Q(ik) eta (+ control forces) is
 * its k = 0 limit: with Q0 = Re Q(0),
 *
 *     (K - q Q0) x = q Qc u                                  (u: control deflections)
 *
 * Divergence. The smallest positive real q with det(K - q Q0) = 0: the generalized
 * eigenproblem K x = q Q0 x (LAPACK xGGEV). Every positive real, finite eigenvalue is a
 * candidate; the mode x is its eigenvector.
 *
 * Control reversal. For a unit deflection of input j the structure deflects to
 * x(q) = q (K - q Q0)^-1 Qc_j and an output functional (lift, rolling moment, ...)
 *
 *     y(q) = q (Ly_i x(q) + Lu_ij)
 *
 * is produced. Reversal is the smallest positive real q != 0 with y(q) = 0. With z = (x, u)
 * this is the (n+1) x (n+1) generalized eigenproblem (xGGEV)
 *
 *     [ K      0     ] z = q [ Q0  Qc_j ] z ,       z = (x, u), u = 1 after scaling,
 *     [ Ly_i   Lu_ij ]       [ 0   0    ]
 *
 * whose determinant is det(K - q Q0) (Lu_ij + q Ly_i (K - q Q0)^-1 Qc_j): its finite
 * eigenvalues are the roots of y(q)/q (at most n; the zero last row of the right-hand matrix
 * gives at least one infinite eigenvalue, which is discarded, as are eigenvectors with u = 0).
 *
 * Control inputs. A model carries them as a wg_control (wagner/control.h), owned by the
 * model (m->ctl): the control force columns Qc (generalized force per unit dynamic pressure
 * per unit deflection, at k = 0), and output rows Ly, Lu (output per unit dynamic pressure per
 * unit eta / per unit deflection), each input and output named. A control description can
 * also be passed to the solvers directly, for a model that does not carry one.
 */
#ifndef WAGNER_STATIC_H
#define WAGNER_STATIC_H

#include "wagner/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- results ----------------------------------------------------------------------------- */

/* The positive real solutions of a static problem, ascending, with what else the eigenproblem
 * had (for messages when there is no positive one). The caller provides the storage: q with n
 * doubles and shapes an n x n real matrix (n = the model's n). */
typedef struct wg_static_result {
  int ncand;       /* positive real, finite solutions found (0 .. n) */
  double *q;       /* [ncand] dynamic pressures (Pa for dimensional models), ascending */
  wg_mat *shapes;  /* n x n real; column j: the shape x of candidate j (see below) */
  int nnegative;   /* finite real solutions <= 0 */
  double qneg;     /* of those, the one nearest zero (NaN when none) */
  int ncomplex;    /* complex (non-real) eigenvalues */
  int ninfinite;   /* infinite eigenvalues (singular right-hand matrix) */
  int nspurious;   /* reversal: finite real eigenvalues whose eigenvector has u = 0 */
} wg_static_result;

/* Relative tolerances for the classification: an eigenvalue alpha/beta is infinite when
 * |beta| <= WG_STATIC_INFTOL * ||B||_F, real when |Im| <= WG_STATIC_REALTOL * |lambda|; the
 * pencil is singular when also |alpha| <= WG_STATIC_INFTOL * ||A||_F. */
#define WG_STATIC_INFTOL 1e-13
#define WG_STATIC_REALTOL 1e-10
/* wg_static_response refuses K - q Q0 with a 2-norm condition number above this. */
#define WG_STATIC_MAXCOND 1e12

/* Divergence of model m at Mach number mach: the positive real eigenvalues q of
 * K x = q Re Q(0; mach) x, ascending, into res (ncand may be 0: no divergence, not an error).
 * Each shape is the real eigenvector scaled so its largest-magnitude entry is +1.
 * Errors: the model has no frequency-domain aerodynamics (WG_EUNSUPPORTED), K or Q(0) has a
 * NaN/Inf (WG_ENONFINITE), the pencil (K, Q0) is singular (WG_ESINGULAR), LAPACK failed. */
wg_status wg_static_divergence(const wg_model *m, double mach, wg_static_result *res,
                               wg_err *err);

/* Control reversal of model m for input `input` and output `output` (0-based) of ctl (NULL:
 * the model's own, wg_model_control(m)): the positive real q with y(q) = 0, ascending, into res
 * (ncand may be 0: no reversal). Each shape is x at that q per unit deflection (u = 1), the
 * static deformation that cancels the output. Errors as for divergence, plus: no control
 * description (WG_EUNSUPPORTED), a size mismatch between ctl and the model (WG_EDIM), an index
 * out of range (WG_ERANGE). */
wg_status wg_static_reversal(const wg_model *m, const wg_control *ctl, int input, int output,
                             double mach, wg_static_result *res, wg_err *err);

/* The static response to a unit deflection of input `input` at dynamic pressure q:
 * x = q (K - q Q0)^-1 Qc_input into x (n x 1 real, may be NULL) and y = q (Ly_output x +
 * Lu_output,input) into *y. WG_ESINGULAR when K - q Q0 is singular or its condition number
 * exceeds WG_STATIC_MAXCOND (q is, up to rounding, a divergence pressure). */
wg_status wg_static_response(const wg_model *m, const wg_control *ctl, int input, int output,
                             double q, double mach, double *y, wg_mat *x, wg_err *err);

#ifdef __cplusplus
}
#endif
#endif
