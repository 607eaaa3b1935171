/* wagner.rfa: rational function approximation of Q(ik) and the wagner.RFA type. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "l_model.h"
#include "l_util.h"
#include "wagner/rfa.h"

#define WG_RFA_MT "wagner.RFA"

typedef struct l_RFA {
  wg_rfa *core;
} l_RFA;

static wg_rfa *checkrfa(lua_State *L, int idx, const char *fn) {
  return ((l_RFA *)wg_checkobj(L, idx, WG_RFA_MT, fn))->core;
}

static int rfa_gc(lua_State *L) {
  l_RFA *p = (l_RFA *)luaL_checkudata(L, 1, WG_RFA_MT);
  wg_rfa_free(p->core);
  p->core = NULL;
  return 0;
}


/* wagner.rfa.fit(source, opts): source is a wagner.Model (Q evaluated at opts.k, opts.mach) or a
 * table {k = {...}, Q = {Q1, ...}}. */
static int rfa_fit(lua_State *L) {
  const char *fn = "wagner.rfa.fit";
  static const char *const opts[] = {"method", "nlags", "lags", "optimize", "exact_k0", "weights",
                                     "max_iter", "relax", "tol", "k", "mach", NULL};
  wg_checknargs(L, 2, fn);
  luaL_checktype(L, 2, LUA_TTABLE);
  wg_checkoptions(L, 2, fn, opts);
  wg_rfa_opts o;
  wg_rfa_opts_default(&o);
  wg_rfa_kind kind = WG_RFA_ROGER;
  lua_getfield(L, 2, "method");
  if (!lua_isnil(L, -1)) {
    const char *m = lua_tostring(L, -1);
    if (m && strcmp(m, "roger") == 0) kind = WG_RFA_ROGER;
    else if (m && strcmp(m, "pade") == 0) kind = WG_RFA_PADE;
    else if (m && strcmp(m, "minstate") == 0) kind = WG_RFA_MINSTATE;
    else return wg_error(L, fn, "option 'method' must be \"roger\", \"pade\" or \"minstate\", got %s",
                         m ? m : luaL_typename(L, -1));
  }
  lua_pop(L, 1);
  o.nlags = (int)wg_optinteger(L, 2, "nlags", kind == WG_RFA_MINSTATE ? 4 : 2, fn);
  o.optimize = wg_optbool(L, 2, "optimize", 0, fn);
  o.exact_k0 = wg_optbool(L, 2, "exact_k0", 0, fn);
  o.max_iter = (int)wg_optinteger(L, 2, "max_iter", 0, fn);
  o.relax = wg_optnumber(L, 2, "relax", o.relax, fn);
  o.tol = wg_optnumber(L, 2, "tol", o.tol, fn);
  double mach = wg_optnumber(L, 2, "mach", 0.0, fn);
  int nlag_given = 0;
  lua_getfield(L, 2, "lags");
  if (!lua_isnil(L, -1)) {
    o.lags = wg_checknumbers(L, -1, "lags", &nlag_given, fn);
    lua_getfield(L, 2, "nlags");
    if (lua_isnil(L, -1)) o.nlags = nlag_given;
    else if (o.nlags != nlag_given)
      return wg_error(L, fn, "nlags = %d but %d lags are given", o.nlags, nlag_given);
    lua_pop(L, 1);
  }
  /* the table of k and Q */
  int nk = 0;
  double *k = NULL;
  const wg_mat **Q = NULL;
  wg_model *model = luaL_testudata(L, 1, WG_MODEL_MT) ? wg_checkmodel(L, 1, fn) : NULL;
  lua_getfield(L, model ? 2 : 1, "k");
  if (lua_isnil(L, -1))
    return wg_error(L, fn, "the reduced frequencies 'k' are needed (%s)",
                    model ? "in the options" : "in the table {k =, Q =}");
  k = wg_checknumbers(L, -1, "k", &nk, fn);
  if (nk < 1) return wg_error(L, fn, "'k' is empty");
  int wn = 0;
  lua_getfield(L, 2, "weights");
  if (!lua_isnil(L, -1)) {
    o.weights = wg_checknumbers(L, -1, "weights", &wn, fn);
    if (wn != nk) return wg_error(L, fn, "%d weights for %d reduced frequencies", wn, nk);
  }
  Q = (const wg_mat **)lua_newuserdatauv(L, sizeof(wg_mat *) * (size_t)nk, 0);
  if (model != NULL) {
    for (int l = 0; l < nk; l++) { /* each Q a matrix on the stack, kept alive there */
      if (!(k[l] >= 0.0)) return wg_error(L, fn, "k[%d] = %g must be >= 0", l + 1, k[l]);
      wg_mat *Ql = wg_newmat(L, model->n, model->n, WG_COMPLEX, fn);
      wg_err err;
      if (wg_model_q(model, k[l], mach, Ql, &err) != WG_OK) return wg_raise(L, fn, &err);
      Q[l] = Ql;
    }
  } else {
    if (!lua_istable(L, 1)) return wg_argerr(L, fn, 1, "wagner.Model or {k =, Q =} table expected, got %s", luaL_typename(L, 1));
    lua_getfield(L, 1, "Q");
    int qt = lua_gettop(L);
    if (!lua_istable(L, qt)) return wg_error(L, fn, "the table needs Q = {Q1, Q2, ...}");
    if ((int)luaL_len(L, qt) != nk)
      return wg_error(L, fn, "%d Q matrices for %d reduced frequencies", (int)luaL_len(L, qt), nk);
    for (int l = 0; l < nk; l++) {
      lua_geti(L, qt, l + 1);
      wg_mat *Ql = wg_testmat(L, -1);
      if (Ql == NULL) return wg_error(L, fn, "Q[%d] must be a wagner.Matrix, got %s", l + 1, luaL_typename(L, -1));
      if (Ql->kind != WG_COMPLEX) { /* promote a real table entry */
        wg_mat *Z = wg_newmat(L, Ql->m, Ql->n, WG_COMPLEX, fn);
        wg_mat_copy(Z, Ql, NULL);
        Ql = Z;
      }
      Q[l] = Ql;
    }
  }
  l_RFA *p = (l_RFA *)lua_newuserdatauv(L, sizeof *p, 0);
  p->core = NULL;
  luaL_setmetatable(L, WG_RFA_MT);
  wg_err err;
  wg_err_clear(&err);
  if (wg_rfa_fit(kind, nk, k, Q, &o, &p->core, &err) != WG_OK) return wg_raise(L, fn, &err);
  return 1;
}

static int rfa_eval(lua_State *L) {
  const char *fn = "RFA:eval";
  wg_rfa *r = checkrfa(L, 1, fn);
  double k = luaL_checknumber(L, 2);
  wg_mat *Q = wg_newmat(L, r->n, r->n, WG_COMPLEX, fn);
  wg_err err;
  if (wg_rfa_eval(r, k, Q, &err) != WG_OK) return wg_raise(L, fn, &err);
  return 1;
}

static const char *kindname(wg_rfa_kind k) {
  return k == WG_RFA_ROGER ? "roger" : k == WG_RFA_PADE ? "pade" : "minstate";
}

static int rfa_info(lua_State *L) {
  wg_rfa *r = checkrfa(L, 1, "RFA:info");
  lua_createtable(L, 0, 9);
  lua_pushstring(L, kindname(r->kind));
  lua_setfield(L, -2, "method");
  lua_pushinteger(L, r->n);
  lua_setfield(L, -2, "n");
  lua_pushinteger(L, r->nl);
  lua_setfield(L, -2, "nlags");
  lua_pushinteger(L, r->states);
  lua_setfield(L, -2, "states");
  lua_pushnumber(L, r->rms);
  lua_setfield(L, -2, "rms");
  lua_pushnumber(L, r->max_err);
  lua_setfield(L, -2, "max_err");
  lua_pushinteger(L, r->iterations);
  lua_setfield(L, -2, "iterations");
  /* lags: a list (Roger, minimum state) or a list per column (Pade) */
  if (r->kind == WG_RFA_PADE) {
    lua_createtable(L, r->n, 0);
    for (int c = 0; c < r->n; c++) {
      lua_createtable(L, r->nl, 0);
      for (int l = 0; l < r->nl; l++) {
        lua_pushnumber(L, r->b[l + r->nl * c]);
        lua_rawseti(L, -2, l + 1);
      }
      lua_rawseti(L, -2, c + 1);
    }
  } else {
    lua_createtable(L, r->nl, 0);
    for (int l = 0; l < r->nl; l++) {
      lua_pushnumber(L, r->b[l]);
      lua_rawseti(L, -2, l + 1);
    }
  }
  lua_setfield(L, -2, "lags");
  lua_createtable(L, r->nk, 0);
  for (int l = 0; l < r->nk; l++) {
    lua_pushnumber(L, r->k[l]);
    lua_rawseti(L, -2, l + 1);
  }
  lua_setfield(L, -2, "k");
  return 1;
}

/* RFA:errors() -> list (one per tabulated k) of n x n matrices of normalised errors */
static int rfa_errors(lua_State *L) {
  const char *fn = "RFA:errors";
  wg_rfa *r = checkrfa(L, 1, fn);
  lua_createtable(L, r->nk, 0);
  for (int l = 0; l < r->nk; l++) {
    wg_mat *E = wg_newmat(L, r->n, r->n, WG_REAL, fn);
    memcpy(E->data, r->err + (size_t)l * r->n * r->n, sizeof(double) * (size_t)r->n * r->n);
    lua_rawseti(L, -2, l + 1);
  }
  return 1;
}

static void pushcopy_field(lua_State *L, const wg_mat *A, const char *name, const char *fn) {
  wg_pushcopy(L, A, fn);
  lua_setfield(L, -2, name);
}

static int rfa_coefficients(lua_State *L) {
  const char *fn = "RFA:coefficients";
  wg_rfa *r = checkrfa(L, 1, fn);
  lua_createtable(L, 0, 6);
  pushcopy_field(L, r->A0, "A0", fn);
  pushcopy_field(L, r->A1, "A1", fn);
  pushcopy_field(L, r->A2, "A2", fn);
  if (r->kind == WG_RFA_MINSTATE) {
    pushcopy_field(L, r->D, "D", fn);
    pushcopy_field(L, r->E, "E", fn);
  } else {
    lua_createtable(L, r->nl, 0);
    for (int l = 0; l < r->nl; l++) {
      wg_pushcopy(L, r->Aj[l], fn);
      lua_rawseti(L, -2, l + 1);
    }
    lua_setfield(L, -2, "A");
  }
  return 1;
}

/* RFA:model(base) -> wagner.Model with base's structure and the fit's aerodynamics */
static int rfa_model(lua_State *L) {
  const char *fn = "RFA:model";
  wg_rfa *r = checkrfa(L, 1, fn);
  wg_model *base = wg_checkmodel(L, 2, fn);
  if (base->n != r->n)
    return wg_argerr(L, fn, 2, "the model has %d coordinates but the RFA is of a %dx%d Q", base->n, r->n, r->n);
  l_Model *p = wg_newmodel(L);
  wg_err err;
  if ((p->core = wg_rfa_model(base, r, &err)) == NULL) return wg_raise(L, fn, &err);
  return 1;
}

static int rfa_tostring(lua_State *L) {
  l_RFA *p = (l_RFA *)luaL_checkudata(L, 1, WG_RFA_MT);
  if (p->core == NULL) {
    lua_pushstring(L, "wagner.RFA (closed)");
    return 1;
  }
  wg_rfa *r = p->core;
  char buf[200];
  snprintf(buf, sizeof buf, "wagner.RFA %s: %dx%d Q, %d lags, %d lag states, %d frequencies, rms error %.3g, max %.3g",
           kindname(r->kind), r->n, r->n, r->nl, r->states, r->nk, r->rms, r->max_err);
  lua_pushstring(L, buf);
  return 1;
}

static const luaL_Reg rfa_methods[] = {
    {"eval", rfa_eval},   {"info", rfa_info},   {"errors", rfa_errors},
    {"coefficients", rfa_coefficients}, {"model", rfa_model}, {"close", rfa_gc},
    {NULL, NULL}};

static const luaL_Reg rfa_meta[] = {
    {"__gc", rfa_gc}, {"__close", rfa_gc}, {"__tostring", rfa_tostring}, {NULL, NULL}};

void wg_open_rfa(lua_State *L, int core) {
  core = lua_absindex(L, core);
  wg_newtype(L, WG_RFA_MT, rfa_methods, rfa_meta);
  lua_setfield(L, core, "RFA");
  lua_newtable(L);
  lua_pushcfunction(L, rfa_fit);
  lua_setfield(L, -2, "fit");
  lua_setfield(L, core, "rfa");
}
