/* Lua binding of modal models (wagner/modal.h) and of matrix files (wagner/op4.h,
 * wagner/csvmat.h): check, convert, register.
 *
 * The layout policy (which matrices make a modal model, how per-Mach and per-k tables are laid
 * out in a matrix, a list or a file, Mach-keyed tables and their sorting, the defaults) lives in
 * lua/wagner/modal_io.lua, which builds wagner.model.modal / from_csv / from_op4 and
 * wagner.io.op4.write on the two primitives here:
 *
 *   core.modal_raw.build(spec, fname)               the model from a spec in canonical form
 *   core.modal_raw.op4_write(path, names, mats, storage, single, exponent)
 *
 * and the readers and writers core.io.op4.read, core.io.csv.read / write and
 * core.model.modal_table. Strings and matrices kept while C runs are read with raw gets from
 * plain tables on the stack (which anchor them), never from values a metamethod handed back. */
#include "l_modal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "l_model.h"
#include "wagner/csvmat.h"
#include "wagner/modal.h"
#include "wagner/op4.h"

static void free_mat(void *p) { wg_mat_free((wg_mat *)p); }
static void free_op4(void *p) { wg_op4_free((wg_op4 *)p); }

/* {====================================================================== canonical spec */

/* spec[key] raw-read and pushed; its type returned. */
static int field(lua_State *L, int t, const char *key) {
  lua_pushstring(L, key);
  return lua_rawget(L, t);
}

static const wg_mat *spec_mat(lua_State *L, int t, const char *key, int optional, const char *fn) {
  field(L, t, key);
  wg_mat *A = wg_testmat(L, -1);
  if (A == NULL && !(optional && lua_isnil(L, -1)))
    wg_error(L, fn, "%s must be a wagner.Matrix, got %s", key, luaL_typename(L, -1));
  lua_pop(L, 1); /* still referenced by the spec table */
  return A;
}

/* A list of numbers spec[key] (absent: NULL, count 0) as scratch pushed on the stack. */
static const double *spec_numbers(lua_State *L, int t, const char *key, int *count, const char *fn) {
  if (field(L, t, key) == LUA_TNIL) {
    lua_pop(L, 1);
    *count = 0;
    return NULL;
  }
  double *x = wg_checknumbers(L, -1, key, count, fn);
  lua_remove(L, -2); /* the list; the numbers' userdata stays */
  return x;
}

static double spec_number(lua_State *L, int t, const char *key, double def, const char *fn) {
  int ty = field(L, t, key);
  if (ty != LUA_TNIL && ty != LUA_TNUMBER)
    wg_error(L, fn, "%s must be a number, got %s", key, luaL_typename(L, -1));
  double v = ty == LUA_TNIL ? def : lua_tonumber(L, -1);
  lua_pop(L, 1);
  return v;
}

/* spec[key] among choices (NULL-terminated; absent: 0). */
static int spec_choice(lua_State *L, int t, const char *key, const char *const ch[], const char *fn) {
  if (field(L, t, key) == LUA_TNIL) {
    lua_pop(L, 1);
    return 0;
  }
  const char *s = lua_tostring(L, -1);
  for (int i = 0; s != NULL && ch[i] != NULL; i++)
    if (strcmp(s, ch[i]) == 0) {
      lua_pop(L, 1);
      return i;
    }
  return wg_error(L, fn, "%s: unknown choice %s", key, s != NULL ? s : luaL_typename(L, -1));
}

/* core.modal_raw.build(spec, fname): spec = {M, K, B?, zeta?, g, bref, k, mach, Q = {{A, i0,
 * j0}, ...} (nmach * nk blocks, Mach-major, 0-based offsets), interpolation, mach_interpolation,
 * extrapolate, symmetry_tol, names?}, every table plain (built by modal_io.lua). */
static int l_build(lua_State *L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  const char *fn = luaL_checkstring(L, 2);
  wg_modal_spec s;
  wg_modal_spec_init(&s);
  s.M = spec_mat(L, 1, "M", 0, fn);
  s.K = spec_mat(L, 1, "K", 0, fn);
  s.B = spec_mat(L, 1, "B", 1, fn);
  int nz = 0, n = s.M->m;
  s.zeta = spec_numbers(L, 1, "zeta", &nz, fn);
  if (s.zeta != NULL && nz != n)
    return wg_error(L, fn, "zeta has %d damping ratios, but the model has %d modes", nz, n);
  s.k = spec_numbers(L, 1, "k", &s.nk, fn);
  s.mach = spec_numbers(L, 1, "mach", &s.nmach, fn);
  s.g = spec_number(L, 1, "g", 0.0, fn);
  s.bref = spec_number(L, 1, "bref", s.bref, fn);
  s.sym_tol = spec_number(L, 1, "symmetry_tol", 1e-6, fn);
  static const char *const interp[] = {"spline", "linear", NULL};
  static const char *const minterp[] = {"linear", "nearest", NULL};
  s.interp = spec_choice(L, 1, "interpolation", interp, fn) == 0 ? WG_MODAL_SPLINE : WG_MODAL_LINEAR;
  s.mach_interp = spec_choice(L, 1, "mach_interpolation", minterp, fn) == 0
                      ? WG_MODAL_MACH_LINEAR
                      : WG_MODAL_MACH_NEAREST;
  field(L, 1, "extrapolate");
  s.extrapolate = lua_toboolean(L, -1);
  lua_pop(L, 1);
  if (field(L, 1, "names") == LUA_TTABLE) {
    int t = lua_gettop(L); /* stays on the stack: it anchors the strings */
    if ((int)lua_rawlen(L, t) != n)
      return wg_error(L, fn, "names has %d entries, but the model has %d modes", (int)lua_rawlen(L, t), n);
    const char **nm = (const char **)wg_pushscratch(L, (size_t)n * sizeof *nm, fn);
    for (int i = 0; i < n; i++) {
      if (lua_rawgeti(L, t, i + 1) != LUA_TSTRING)
        return wg_error(L, fn, "names[%d] must be a string, got %s", i + 1, luaL_typename(L, -1));
      nm[i] = lua_tostring(L, -1);
      lua_pop(L, 1);
    }
    s.names = nm;
  }
  if (field(L, 1, "Q") != LUA_TTABLE) return wg_error(L, fn, "Q must be a list of blocks");
  int q = lua_gettop(L);
  int total = s.nk * s.nmach;
  if (s.nk < 1 || s.nmach < 1 || (int)lua_rawlen(L, q) != total)
    return wg_error(L, fn, "Q has %d blocks, expected %d (%d Mach numbers x %d k)",
                    (int)lua_rawlen(L, q), total, s.nmach, s.nk);
  wg_modal_block *blocks = (wg_modal_block *)wg_pushscratch(L, (size_t)total * sizeof *blocks, fn);
  for (int b = 0; b < total; b++) {
    lua_rawgeti(L, q, b + 1);
    int e = lua_gettop(L);
    if (!lua_istable(L, e)) return wg_error(L, fn, "Q[%d] must be a block {A, i0, j0}", b + 1);
    lua_rawgeti(L, e, 1);
    blocks[b].A = wg_testmat(L, -1);
    lua_rawgeti(L, e, 2);
    lua_rawgeti(L, e, 3);
    blocks[b].i0 = (int)lua_tointeger(L, -2);
    blocks[b].j0 = (int)lua_tointeger(L, -1);
    if (blocks[b].A == NULL) return wg_error(L, fn, "Q[%d] must be a block {A, i0, j0}", b + 1);
    lua_settop(L, e - 1); /* the matrix stays referenced by Q */
  }
  s.Q = blocks;
  l_Model *p = wg_newmodel(L);
  wg_err err;
  wg_err_clear(&err);
  wg_model *m = wg_modal_new(&s, &err);
  if (m == NULL) return wg_raise(L, fn, &err);
  p->core = m;
  return 1;
}

/* core.modal_raw.op4_write(path, names, mats, storage, single, exponent): plain lists of names
 * and matrices in file order; storage 0..2 (dense, strings, bigmat); exponent "E" or "D". */
static int l_op4_write_raw(lua_State *L) {
  const char *fn = "wagner.io.op4.write";
  const char *path = luaL_checkstring(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  luaL_checktype(L, 3, LUA_TTABLE);
  wg_op4_wopts o = {(wg_op4_storage)luaL_checkinteger(L, 4), lua_toboolean(L, 5),
                    *luaL_checkstring(L, 6) == 'D' ? 'D' : 'E'};
  int count = (int)lua_rawlen(L, 2);
  if (count < 1 || (int)lua_rawlen(L, 3) != count) return wg_error(L, fn, "no matrix to write");
  const char **names = (const char **)wg_pushscratch(L, (size_t)count * sizeof *names, fn);
  const wg_mat **mats = (const wg_mat **)wg_pushscratch(L, (size_t)count * sizeof *mats, fn);
  for (int i = 0; i < count; i++) {
    if (lua_rawgeti(L, 2, i + 1) != LUA_TSTRING) return wg_error(L, fn, "names[%d] must be a string", i + 1);
    names[i] = lua_tostring(L, -1); /* anchored by the names list */
    lua_rawgeti(L, 3, i + 1);
    mats[i] = wg_checkmat(L, -1, fn);
    lua_pop(L, 2);
  }
  wg_err err;
  wg_err_clear(&err);
  if (wg_op4_write(path, count, names, mats, &o, &err) != WG_OK) return wg_raise(L, fn, &err);
  return 0;
}

/* }====================================================================== */

/* {====================================================================== OUTPUT4 in Lua */

/* Reads an op4 file; pushes (1) name -> Matrix and (2) the list of headers. */
static void push_op4(lua_State *L, const char *path, size_t max_numel, const char *fn) {
  wg_box *h = wg_pushbox(L, free_op4);
  int hidx = lua_gettop(L);
  wg_err err;
  wg_err_clear(&err);
  wg_op4 *f = wg_op4_read_max(path, max_numel, &err);
  if (f == NULL) wg_raise(L, fn, &err);
  h->p = f;
  lua_createtable(L, 0, f->count); /* name -> matrix */
  int map = lua_gettop(L);
  lua_createtable(L, f->count, 0); /* headers in file order */
  int list = lua_gettop(L);
  for (int i = 0; i < f->count; i++) {
    const wg_op4_entry *e = &f->e[i];
    /* a repeated name gets "#2", "#3", ... */
    const char *key = e->name;
    lua_pushstring(L, e->name);
    for (int dup = 2; lua_getfield(L, map, lua_tostring(L, -1)) != LUA_TNIL; dup++) {
      lua_pop(L, 2);
      lua_pushfstring(L, "%s#%d", e->name, dup);
    }
    lua_pop(L, 1);
    key = lua_tostring(L, -1);
    wg_pushcopy(L, e->A, fn);
    lua_setfield(L, map, key);
    lua_createtable(L, 0, 7);
    lua_pushvalue(L, -2);
    lua_setfield(L, -2, "name");
    lua_pushinteger(L, e->nrow);
    lua_setfield(L, -2, "rows");
    lua_pushinteger(L, e->ncol);
    lua_setfield(L, -2, "cols");
    lua_pushinteger(L, e->form);
    lua_setfield(L, -2, "form");
    lua_pushinteger(L, e->type);
    lua_setfield(L, -2, "type");
    lua_pushboolean(L, e->bigmat);
    lua_setfield(L, -2, "bigmat");
    lua_pushinteger(L, e->line);
    lua_setfield(L, -2, "line");
    lua_rawseti(L, list, i + 1);
    lua_pop(L, 1); /* key */
  }
  wg_box_free(h);
  lua_remove(L, hidx);
}

/* wagner.io.op4.read(path) with the limit wagner.io.op4.max_elements (the module table's field,
 * read at each call; default WG_OP4_MAXNUMEL) */
static int l_op4_read(lua_State *L) {
  const char *fn = "wagner.io.op4.read";
  wg_checknargs(L, 1, fn);
  const char *path = luaL_checkstring(L, 1);
  lua_Integer max = WG_OP4_MAXNUMEL;
  if (lua_getfield(L, lua_upvalueindex(1), "max_elements") != LUA_TNIL) {
    int isint = 0;
    max = lua_tointegerx(L, -1, &isint); /* 2^24 (a float with an integer value) is fine */
    if (!isint || max < 1)
      return wg_error(L, fn, "wagner.io.op4.max_elements must be an integer >= 1, got %s",
                      luaL_tolstring(L, -1, NULL));
  }
  lua_pop(L, 1);
  push_op4(L, path, (size_t)max, fn);
  return 2;
}

static int l_modal_table(lua_State *L) {
  const char *fn = "wagner.model.modal_table";
  wg_checknargs(L, 1, fn);
  wg_model *m = wg_checkmodel(L, 1, fn);
  const wg_modal_table *t = wg_modal_get_table(m);
  if (t == NULL) return wg_argerr(L, fn, 1, "a modal model expected, got a %s model", m->name);
  lua_createtable(L, 0, 10);
  lua_pushinteger(L, t->n);
  lua_setfield(L, -2, "n");
  lua_pushnumber(L, m->bref);
  lua_setfield(L, -2, "bref");
  lua_pushnumber(L, m->g);
  lua_setfield(L, -2, "g");
  lua_createtable(L, t->nk, 0);
  for (int i = 0; i < t->nk; i++) {
    lua_pushnumber(L, t->k[i]);
    lua_rawseti(L, -2, i + 1);
  }
  lua_setfield(L, -2, "k");
  lua_createtable(L, t->nmach, 0);
  for (int i = 0; i < t->nmach; i++) {
    lua_pushnumber(L, t->mach[i]);
    lua_rawseti(L, -2, i + 1);
  }
  lua_setfield(L, -2, "mach");
  lua_pushstring(L, t->interp == WG_MODAL_SPLINE ? "spline" : "linear");
  lua_setfield(L, -2, "interpolation");
  lua_pushstring(L, t->mach_interp == WG_MODAL_MACH_LINEAR ? "linear" : "nearest");
  lua_setfield(L, -2, "mach_interpolation");
  lua_pushboolean(L, t->extrapolate);
  lua_setfield(L, -2, "extrapolate");
  lua_createtable(L, t->n, 0);
  for (int i = 0; i < t->n; i++) {
    lua_pushstring(L, t->names[i]);
    lua_rawseti(L, -2, i + 1);
  }
  lua_setfield(L, -2, "names");
  size_t blk = (size_t)t->n * t->n;
  lua_createtable(L, t->nmach, 0);
  for (int im = 0; im < t->nmach; im++) {
    lua_createtable(L, t->nk, 0);
    for (int ik = 0; ik < t->nk; ik++) {
      wg_mat *Q = wg_newmat(L, t->n, t->n, WG_COMPLEX, fn);
      memcpy(Q->data, t->Q + ((size_t)im * t->nk + ik) * blk, blk * sizeof(double complex));
      lua_rawseti(L, -2, ik + 1);
    }
    lua_rawseti(L, -2, im + 1);
  }
  lua_setfield(L, -2, "Q");
  return 1;
}

static int l_csv_read(lua_State *L) {
  const char *fn = "wagner.io.csv.read";
  wg_checknargs(L, 2, fn);
  const char *path = luaL_checkstring(L, 1);
  static const char *const ropts[] = {"complex", NULL};
  wg_checkoptions(L, 2, fn, ropts);
  int cx = wg_optbool(L, 2, "complex", 0, fn);
  wg_box *h = wg_pushbox(L, free_mat);
  wg_err err;
  wg_err_clear(&err);
  wg_mat *T = wg_csv_read(path, &err);
  if (T == NULL) return wg_raise(L, fn, &err);
  h->p = T;
  if (cx) {
    if (T->n % 2 != 0)
      return wg_error(L, fn, "'%s' has %d columns: complex values need re,im pairs (an even count)",
                      path, T->n);
    wg_mat *Z = wg_newmat(L, T->m, T->n / 2, WG_COMPLEX, fn);
    wg_csv_pairs(Z, T, NULL);
  } else {
    wg_pushcopy(L, T, fn);
  }
  wg_box_free(h);
  return 1;
}

static int l_csv_write(lua_State *L) {
  const char *fn = "wagner.io.csv.write";
  wg_checknargs(L, 3, fn);
  const char *path = luaL_checkstring(L, 1);
  wg_mat *A = wg_checkmat(L, 2, fn);
  static const char *const wopts[] = {"digits", NULL};
  wg_checkoptions(L, 3, fn, wopts);
  lua_Integer digits = wg_optinteger(L, 3, "digits", 17, fn);
  if (digits < 1 || digits > 17)
    return wg_error(L, fn, "option 'digits' must be in [1, 17], got %lld", (long long)digits);
  wg_err err;
  wg_err_clear(&err);
  if (wg_csv_write(path, A, (int)digits, &err) != WG_OK) return wg_raise(L, fn, &err);
  return 0;
}

/* }====================================================================== */

void wg_open_modal(lua_State *L, int core) {
  core = lua_absindex(L, core);
  lua_getfield(L, core, "model");
  lua_pushcfunction(L, l_modal_table);
  lua_setfield(L, -2, "modal_table");
  lua_pop(L, 1);

  lua_newtable(L); /* core.io; op4.write and the model constructors come from modal_io.lua */
  lua_newtable(L); /* core.io.op4: read sees its own table (for max_elements) as upvalue */
  lua_pushvalue(L, -1);
  lua_pushcclosure(L, l_op4_read, 1);
  lua_setfield(L, -2, "read");
  lua_pushinteger(L, (lua_Integer)WG_OP4_MAXNUMEL);
  lua_setfield(L, -2, "max_elements");
  lua_setfield(L, -2, "op4");
  static const luaL_Reg csv_fns[] = {{"read", l_csv_read}, {"write", l_csv_write}, {NULL, NULL}};
  luaL_newlib(L, csv_fns);
  lua_setfield(L, -2, "csv");
  lua_setfield(L, core, "io");

  static const luaL_Reg raw[] = {{"build", l_build}, {"op4_write", l_op4_write_raw}, {NULL, NULL}};
  luaL_newlib(L, raw);
  lua_setfield(L, core, "modal_raw");
}
