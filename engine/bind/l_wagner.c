/* luaopen_wagner_core: the compiled core of the wagner Lua module.
 *
 *   core.mat      constructors and functions on matrices (wagner.mat.*)
 *   core.Matrix   the methods of wagner.Matrix (also its metatable's __index)
 *   core.Complex  the methods of wagner.Complex
 *   core.complex, core.polar, core.is_complex, core.i
 *   core.Model    the methods of wagner.Model (linear aeroelastic models)
 *   core.model    model constructors (wagner.model.*)
 *   core.nl, core.Element       nonlinear elements (l_system.c)
 *   core.system, core.System    first-order systems x' = f(x; p) (l_system.c)
 *   core.ode, core.Ode, core.Trajectory  time integration (l_ode.c)
 *   core.cont, core.Branch       continuation of equilibria and LCOs (l_cont.c)
 *   core.nform                   Hopf normal forms (l_nform.c)
 *   core.version  the engine's version string
 *
 * lua/wagner/init.lua builds the user-facing `wagner` table on top of this.
 */
#include "l_modal.h"
#include "l_model.h"
#include "l_static.h"
#include "l_section.h"
#include "l_system.h"
#include "l_util.h"

#include <stdlib.h>

#include "wagner/fileio.h"

void wg_open_data(lua_State *L, int core); /* l_data.c: core.load_data */

static int core_blas_default_done = 0;

/* core.deprecated(fn, old, new): the one deprecation warning (once per process, function and
 * old name), shared by the C binding and the Lua layer. */
static int l_deprecated(lua_State *L) {
  const char *fn = luaL_checkstring(L, 1), *old = luaL_checkstring(L, 2),
             *new_ = luaL_checkstring(L, 3);
  wg_deprecated(L, fn, old, new_);
  return 0;
}

/* core.write_file(path, text [, fn]): the whole file through wg_file_write (a temporary file
 * renamed into place, every write and the close checked); raises "<fn>: cannot write ...". */
static int l_write_file(lua_State *L) {
  size_t len;
  const char *path = luaL_checkstring(L, 1);
  const char *text = luaL_checklstring(L, 2, &len);
  const char *fn = luaL_optstring(L, 3, "wagner.write_file");
  wg_err err;
  if (wg_file_write(path, text, len, &err) != WG_OK) return wg_raise(L, fn, &err);
  return 0;
}

int luaopen_wagner_core(lua_State *L) {
  /* Our matrices are small: one BLAS thread unless the user asks for more (OPENBLAS_NUM_THREADS
   * in the environment, or wagner.mat.blas_threads(n)). Done once per process. */
  if (!core_blas_default_done) {
    core_blas_default_done = 1;
    if (getenv("OPENBLAS_NUM_THREADS") == NULL && getenv("OMP_NUM_THREADS") == NULL)
      wg_blas_set_threads(1);
  }
  lua_newtable(L); /* core */
  int core = lua_gettop(L);
  wg_open_complex(L, core);

  lua_newtable(L); /* core.mat */
  int mat = lua_gettop(L);
  wg_open_matrix(L, mat); /* pushes the Matrix methods table */
  int methods = lua_gettop(L);
  wg_open_linalg(L, methods, mat);
  lua_setfield(L, core, "Matrix");
  lua_setfield(L, core, "mat");

  wg_open_model(L, core);
  wg_open_modal(L, core);
  wg_open_static(L, core);
  wg_open_section(L, core);
  wg_open_flutter(L, core);
  wg_open_rfa(L, core);
  wg_open_system(L, core);
  wg_open_ode(L, core);
  wg_open_cont(L, core);
  wg_open_nform(L, core);
  wg_open_lb(L, core);
  wg_open_rbf(L, core);
  wg_open_rom(L, core);

  wg_open_data(L, core);
  lua_pushcfunction(L, l_write_file);
  lua_setfield(L, core, "write_file");
  lua_pushcfunction(L, l_deprecated);
  lua_setfield(L, core, "deprecated");
  lua_pushstring(L, WG_VERSION);
  lua_setfield(L, core, "version");
  return 1;
}
