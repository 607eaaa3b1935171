/* Control inputs and outputs of a linear aeroelastic model (a flap deflection, the lift or
 * rolling moment it produces), owned by the wg_model that carries them (wagner/model.h:
 * m->ctl, set with wg_model_set_control, freed with the model).
 *
 * A wg_control describes the static (k = 0) effect of ninput control deflections u on the
 * structure and noutput output functionals y:
 *
 *     generalized force   q Qc u          (Qc: n x ninput, per unit dynamic pressure)
 *     output              y = q (Ly eta + Lu u)
 *
 * with Ly (noutput x n) and Lu (noutput x ninput) per unit dynamic pressure. Every input and
 * output has a name. The static solvers (wagner/static.h: divergence, reversal, response)
 * read it from the model; a model only describes it, it never calls a solver.
 */
#ifndef WAGNER_CONTROL_H
#define WAGNER_CONTROL_H

#include "wagner/mat.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WG_CONTROL_MAX 8      /* inputs, and outputs, a wg_control may have */
#define WG_CONTROL_NAMELEN 32 /* bytes of a name, with its terminating NUL */

typedef struct wg_control {
  int n;        /* generalized coordinates (the model's n) */
  int ninput;   /* control inputs, 1 .. WG_CONTROL_MAX */
  int noutput;  /* output functionals, 1 .. WG_CONTROL_MAX */
  wg_mat *Qc;   /* n x ninput real: generalized force per unit q per unit input (k = 0) */
  wg_mat *Ly;   /* noutput x n real: output per unit q per unit eta (static: eta' = 0) */
  wg_mat *Lu;   /* noutput x ninput real: output per unit q per unit input */
  char input_name[WG_CONTROL_MAX][WG_CONTROL_NAMELEN];
  char output_name[WG_CONTROL_MAX][WG_CONTROL_NAMELEN];
} wg_control;

/* A zeroed control description with Qc, Ly, Lu allocated (zero) and empty names; NULL on
 * failure (err says why: n < 1, ninput or noutput outside 1 .. WG_CONTROL_MAX, out of
 * memory). */
wg_control *wg_control_new(int n, int ninput, int noutput, wg_err *err);
/* Frees a control description and its matrices. NULL is fine. */
void wg_control_free(wg_control *c);
/* Index (0-based) of the input / output named `name`, or -1. */
int wg_control_input_index(const wg_control *c, const char *name);
int wg_control_output_index(const wg_control *c, const char *name);

#ifdef __cplusplus
}
#endif
#endif
