/* wagner.Model: the Lua face of a linear aeroelastic model (wagner/model.h). */
#include "l_model.h"

#include <math.h>
#include <stdio.h>

l_Model *wg_newmodel(lua_State *L) {
  l_Model *p = (l_Model *)lua_newuserdatauv(L, sizeof(l_Model), 1);
  p->core = NULL; /* closed until a model is attached */
  luaL_setmetatable(L, WG_MODEL_MT);
  return p;
}

wg_model *wg_checkmodel(lua_State *L, int idx, const char *fname) {
  l_Model *p = (l_Model *)luaL_testudata(L, idx, WG_MODEL_MT);
  if (p == NULL)
    wg_argerr(L, fname, idx, "wagner.Model expected, got %s", luaL_typename(L, idx));
  if (p->core == NULL) wg_argerr(L, fname, idx, "attempt to use a closed wagner.Model");
  return p->core;
}

static int model_gc(lua_State *L) {
  l_Model *p = (l_Model *)luaL_checkudata(L, 1, WG_MODEL_MT);
  wg_model_free(p->core);
  p->core = NULL;
  return 0;
}

static int model_size(lua_State *L) {
  wg_model *m = wg_checkmodel(L, 1, "Model:size");
  lua_pushinteger(L, m->n);
  lua_pushinteger(L, m->nx);
  return 2;
}

static int model_info(lua_State *L) {
  wg_model *m = wg_checkmodel(L, 1, "Model:info");
  lua_createtable(L, 0, 6);
  lua_pushstring(L, m->name);
  lua_setfield(L, -2, "kind");
  lua_pushinteger(L, m->n);
  lua_setfield(L, -2, "n");
  lua_pushinteger(L, m->nx);
  lua_setfield(L, -2, "nx");
  lua_pushnumber(L, m->bref);
  lua_setfield(L, -2, "bref");
  lua_pushnumber(L, m->g);
  lua_setfield(L, -2, "g");
  lua_pushnumber(L, wg_model_rho(m));
  lua_setfield(L, -2, "rho");
  lua_pushboolean(L, m->Q != NULL);
  lua_setfield(L, -2, "frequency_domain");
  lua_pushboolean(L, m->A != NULL);
  lua_setfield(L, -2, "time_domain");
  return 1;
}

static int model_matrices(lua_State *L) {
  const char *fn = "Model:matrices";
  wg_model *m = wg_checkmodel(L, 1, fn);
  wg_pushcopy(L, m->M, fn);
  wg_pushcopy(L, m->B, fn);
  wg_pushcopy(L, m->K, fn);
  return 3;
}

static int model_Q(lua_State *L) {
  const char *fn = "Model:Q";
  wg_model *m = wg_checkmodel(L, 1, fn);
  double k = luaL_checknumber(L, 2);
  double mach = luaL_optnumber(L, 3, 0.0);
  if (!(k >= 0.0) || !isfinite(k)) return wg_argerr(L, fn, 2, "reduced frequency must be >= 0, got %g", k);
  wg_mat *Q = wg_newmat(L, m->n, m->n, WG_COMPLEX, fn);
  wg_err err;
  if (wg_model_q(m, k, mach, Q, &err) != WG_OK) return wg_raise(L, fn, &err);
  return 1;
}

/* Model:A(V [, rho [, mach]]) and Model:G(...): the time-domain state matrix, or the force
 * input matrix, at one flight condition */
static int state_space_matrix(lua_State *L, int want_g) {
  const char *fn = want_g ? "Model:G" : "Model:A";
  wg_model *m = wg_checkmodel(L, 1, fn);
  double V = luaL_checknumber(L, 2);
  double rho = luaL_optnumber(L, 3, wg_model_rho(m));
  double mach = luaL_optnumber(L, 4, 0.0);
  if (!(V >= 0.0) || !isfinite(V)) return wg_argerr(L, fn, 2, "speed must be >= 0, got %g", V);
  if (!(rho > 0.0) || !isfinite(rho)) return wg_argerr(L, fn, 3, "density must be > 0, got %g", rho);
  if (want_g ? m->G == NULL : m->A == NULL)
    return wg_error(L, fn, "the %s model has no time-domain state-space form", m->name);
  wg_mat *R = wg_newmat(L, m->nx, want_g ? m->n : m->nx, WG_REAL, fn);
  wg_err err;
  wg_status st = want_g ? wg_model_g(m, V, rho, mach, R, &err) : wg_model_a(m, V, rho, mach, R, &err);
  if (st != WG_OK) return wg_raise(L, fn, &err);
  return 1;
}

static int model_A(lua_State *L) { return state_space_matrix(L, 0); }
static int model_G(lua_State *L) { return state_space_matrix(L, 1); }

static int model_tostring(lua_State *L) {
  l_Model *p = (l_Model *)luaL_checkudata(L, 1, WG_MODEL_MT);
  if (p->core == NULL) {
    lua_pushstring(L, "wagner.Model (closed)");
    return 1;
  }
  wg_model *m = p->core;
  char buf[200];
  snprintf(buf, sizeof buf, "wagner.Model %s: %d coordinates%s%s, bref = %g m, g = %g", m->name,
           m->n, m->Q ? ", frequency-domain aerodynamics" : "",
           m->A ? ", time-domain states" : "", m->bref, m->g);
  lua_pushstring(L, buf);
  if (m->A) {
    lua_pushfstring(L, " (%d states)", m->nx);
    lua_concat(L, 2);
  }
  return 1;
}

/* wagner.model.polynomial{M=, B=, K=, Q={Q0 [, Q1 [, Q2]]}, bref=, rho=} */
static int model_polynomial(lua_State *L) {
  const char *fn = "wagner.model.polynomial";
  static const char *const opts[] = {"M", "B", "K", "Q", "bref", "rho", "name", NULL};
  luaL_checktype(L, 1, LUA_TTABLE);
  wg_checkoptions(L, 1, fn, opts);
  const char *names[3] = {"M", "B", "K"};
  wg_mat *S[3];
  for (int i = 0; i < 3; i++) {
    lua_getfield(L, 1, names[i]);
    if (lua_isnil(L, -1) && i == 1) { /* B defaults to zero */
      lua_pop(L, 1);
      lua_getfield(L, 1, "M");
      wg_mat *M = wg_testmat(L, -1);
      if (M == NULL) return wg_error(L, fn, "field 'M' must be a wagner.Matrix");
      wg_newmat(L, M->m, M->n, WG_REAL, fn);
      lua_remove(L, -2);
    }
    S[i] = wg_testmat(L, -1);
    if (S[i] == NULL)
      return wg_error(L, fn, "field '%s' must be a wagner.Matrix, got %s", names[i],
                      luaL_typename(L, -1));
  }
  lua_getfield(L, 1, "Q");
  if (!lua_istable(L, -1))
    return wg_error(L, fn, "field 'Q' must be a list {Q0 [, Q1 [, Q2]]} of matrices, got %s",
                    luaL_typename(L, -1));
  int nq = (int)luaL_len(L, -1);
  if (nq < 1 || nq > 3) return wg_error(L, fn, "field 'Q' must hold 1 to 3 matrices, got %d", nq);
  const wg_mat *Q[3];
  int qt = lua_gettop(L);
  for (int j = 0; j < nq; j++) {
    lua_geti(L, qt, j + 1);
    Q[j] = wg_testmat(L, -1);
    if (Q[j] == NULL) return wg_error(L, fn, "Q[%d] must be a wagner.Matrix, got %s", j + 1, luaL_typename(L, -1));
  }
  double bref = wg_optnumber(L, 1, "bref", 1.0, fn);
  /* no rho: the model keeps none and solvers use the core's default (wg_model_rho) */
  lua_getfield(L, 1, "rho");
  int has_rho = !lua_isnil(L, -1);
  lua_pop(L, 1);
  double rho = has_rho ? wg_optnumber(L, 1, "rho", 0.0, fn) : 0.0;
  if (has_rho && !(rho > 0.0)) return wg_error(L, fn, "field 'rho' must be > 0, got %g", rho);
  l_Model *p = wg_newmodel(L);
  wg_err err;
  p->core = wg_model_poly(S[0], S[1], S[2], nq, Q, bref, rho, &err);
  if (p->core == NULL) return wg_raise(L, fn, &err);
  return 1;
}

static const luaL_Reg model_methods[] = {
    {"size", model_size}, {"info", model_info}, {"matrices", model_matrices},
    {"Q", model_Q},       {"A", model_A},       {"G", model_G},       {"close", model_gc},
    {NULL, NULL}};

static const luaL_Reg model_meta[] = {
    {"__index", NULL}, {"__gc", model_gc}, {"__close", model_gc},
    {"__tostring", model_tostring}, {NULL, NULL}};

void wg_open_model(lua_State *L, int core) {
  core = lua_absindex(L, core);
  luaL_newmetatable(L, WG_MODEL_MT);
  luaL_setfuncs(L, model_meta, 0);
  luaL_newlib(L, model_methods);
  lua_pushvalue(L, -1);
  lua_setfield(L, -3, "__index");
  lua_setfield(L, core, "Model");
  lua_pop(L, 1);
  lua_newtable(L); /* constructors; the model binding files add theirs */
  lua_pushcfunction(L, model_polynomial);
  lua_setfield(L, -2, "polynomial");
  lua_setfield(L, core, "model");
}
