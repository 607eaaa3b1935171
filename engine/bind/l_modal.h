/* Modal models with tabulated Q(ik), and matrix file import/export (Nastran OUTPUT4, CSV).
 *
 *   core.model.modal_table, core.io.op4.read, core.io.csv.read, core.io.csv.write, and the
 *   primitives core.modal_raw.build / op4_write on which lua/wagner/modal_io.lua builds
 *   wagner.model.modal / from_csv / from_op4 and wagner.io.op4.write
 */
#ifndef WAGNER_L_MODAL_H
#define WAGNER_L_MODAL_H

#include "l_util.h"

/* Adds modal_table to core.model (created by wg_open_model, which must run first), creates
 * core.io and core.modal_raw. `core` is the stack index of the core table. */
void wg_open_modal(lua_State *L, int core);

#endif
