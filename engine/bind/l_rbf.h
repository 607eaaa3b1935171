/* The wagner.RBF userdata: owns one wg_rbf (wagner/rbf.h), a trained Gaussian RBF network.
 * Module functions live in core.rbf (wagner.rbf.train, from_table; centre_sweep, sweep, save/load are
 * added in Lua by lua/wagner/rbf.lua), methods in core.RBF (also the metatable's __index).
 *
 * For other bindings that own or serialise a network (the NARX ROM):
 *   - wg_checkrbf takes an open network argument;
 *   - wg_rbf_push_table pushes the plain-table form that RBF:to_table gives and
 *     docs/rom-file-format.md describes ({format = "wagner-rbf", version = 1, ...});
 *   - wg_rbf_from_table_at reads one back. It checks every field before it allocates anything,
 *     so when it raises nothing has leaked; when it returns, the caller owns the new wg_rbf and
 *     must attach it to a userdata before anything else can raise. The safe order is: push the
 *     owning userdata first (closed), then `p->core = wg_rbf_from_table_at(L, idx, fn);`.
 */
#ifndef WAGNER_L_RBF_H
#define WAGNER_L_RBF_H

#include "l_util.h"
#include "wagner/rbf.h"

#define WG_RBF_MT "wagner.RBF"

/* The open network at idx, or a raised "<fname>: bad argument ..." (not a wagner.RBF, or a
 * closed one). */
wg_rbf *wg_checkrbf(lua_State *L, int idx, const char *fname);

/* Pushes the network as a plain Lua table (version 1 of the wagner-rbf format). Never raises
 * except for Lua running out of memory. */
void wg_rbf_push_table(lua_State *L, const wg_rbf *net);

/* Rebuilds a network from the table at idx (format "wagner-rbf", version <= 1; every size and
 * value checked, errors "<fname>: RBF table: field 'weights' ..."). Returns a new wg_rbf owned
 * by the caller (free with wg_rbf_free), or raises having allocated nothing. The key "metadata"
 * is allowed and ignored; any other unknown key is refused. The stack is left as it was. */
wg_rbf *wg_rbf_from_table_at(lua_State *L, int idx, const char *fname);

/* Reads the network options of the options table at idx (method, sigma, sigma_scale, lambda,
 * rcond, bias, normalize, seed, max_iter (old name kmeans_maxit); not centres) into *o, defaults for the absent
 * ones, raising "<fname>: option 'x' ..." for bad values; *given says whether method was given. */
void wg_rbf_read_opts(lua_State *L, int idx, const char *fname, wg_rbf_opts *o, int *given);

/* Registers core.rbf (train, from_table, check_data) and core.RBF (the methods). */
void wg_open_rbf(lua_State *L, int core);

#endif
