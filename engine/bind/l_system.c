/* wagner.nl.* (nonlinear elements), wagner.system (model + elements, or a Lua vector field)
 * and the wagner.System methods. See l_system.h. */
#include "l_system.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "l_model.h"
#include "wagner/nl.h"

/* {====================================================================== elements */

/* An element before it meets a model: the law's coefficients (a template whose a/d/w are not
 * used) and, in user value 1, the channel spec {dof = , a = , d = , w = } as given. */
typedef struct l_Element {
  wg_nl t;
} l_Element;

static l_Element *checkelement(lua_State *L, int idx, const char *fn) {
  l_Element *e = (l_Element *)luaL_testudata(L, idx, WG_ELEMENT_MT);
  if (e == NULL) wg_argerr(L, fn, idx, "wagner.Element expected, got %s", luaL_typename(L, idx));
  return e;
}

/* a number field (absent: def); NaN/Inf refused with the field's name */
static double numfield(lua_State *L, int idx, const char *key, double def, const char *fn) {
  int ty = lua_getfield(L, idx, key);
  double v = def;
  if (ty != LUA_TNIL) {
    if (ty != LUA_TNUMBER)
      wg_error(L, fn, "field '%s' must be a number, got %s", key, luaL_typename(L, -1));
    v = lua_tonumber(L, -1);
    if (!isfinite(v)) wg_error(L, fn, "field '%s' must be finite, got %g", key, v);
  }
  lua_pop(L, 1);
  return v;
}

static int hasfield(lua_State *L, int idx, const char *key) {
  int ty = lua_getfield(L, idx, key);
  lua_pop(L, 1);
  return ty != LUA_TNIL;
}

/* Reads a list of at most max numbers from field key into v; returns the count (-1 absent). */
static int listfield(lua_State *L, int idx, const char *key, double *v, int max, const char *fn) {
  int ty = lua_getfield(L, idx, key);
  if (ty == LUA_TNIL) {
    lua_pop(L, 1);
    return -1;
  }
  if (ty != LUA_TTABLE) wg_error(L, fn, "field '%s' must be a list of numbers, got %s", key, luaL_typename(L, -1));
  int n = (int)luaL_len(L, -1);
  if (n > max) wg_error(L, fn, "field '%s' holds %d numbers, at most %d are allowed", key, n, max);
  for (int i = 0; i < n; i++) {
    lua_geti(L, -1, i + 1);
    if (!lua_isnumber(L, -1)) wg_error(L, fn, "%s[%d] must be a number, got %s", key, i + 1, luaL_typename(L, -1));
    v[i] = lua_tonumber(L, -1);
    if (!isfinite(v[i])) wg_error(L, fn, "%s[%d] must be finite, got %g", key, i + 1, v[i]);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  return n;
}

/* Channel spec: dof (integer >= 1 or a name) or a (list); optional d, w (lists). Stored as the
 * user value; the numbers are checked when the element is composed onto a model. */
static void read_channel(lua_State *L, int opt, int ud, const char *fn, int need_d) {
  int hd = hasfield(L, opt, "dof"), ha = hasfield(L, opt, "a");
  if (hd == ha)
    wg_error(L, fn, hd ? "give either 'dof' or 'a', not both"
                       : "the channel is missing: give 'dof' (a coordinate number or name) or "
                         "'a' (weights of the coordinates)");
  if (need_d && !hasfield(L, opt, "d"))
    wg_error(L, fn, "field 'd' (the rate weights of the effective angle, divided by U) is "
                    "required");
  lua_createtable(L, 0, 4);
  static const char *const keys[] = {"dof", "a", "d", "w", NULL};
  for (int i = 0; keys[i] != NULL; i++) {
    int ty = lua_getfield(L, opt, keys[i]);
    if (ty == LUA_TNIL) {
      lua_pop(L, 1);
      continue;
    }
    if (i == 0) {
      if (ty == LUA_TNUMBER) {
        if (!lua_isinteger(L, -1) || lua_tointeger(L, -1) < 1)
          wg_error(L, fn, "field 'dof' must be a coordinate number >= 1 or a name, got %s",
                   lua_tostring(L, -1));
      } else if (ty != LUA_TSTRING) {
        wg_error(L, fn, "field 'dof' must be a coordinate number or name, got %s",
                 luaL_typename(L, -1));
      }
    } else {
      if (ty != LUA_TTABLE && wg_testmat(L, -1) == NULL)
        wg_error(L, fn, "field '%s' must be a list of numbers, got %s", keys[i],
                 luaL_typename(L, -1));
      if (ty == LUA_TTABLE) {
        int n = (int)luaL_len(L, -1);
        for (int j = 1; j <= n; j++) {
          lua_geti(L, -1, j);
          double v = lua_tonumber(L, -1);
          if (!lua_isnumber(L, -1) || !isfinite(v))
            wg_error(L, fn, "%s[%d] must be a finite number, got %s", keys[i], j,
                     luaL_tolstring(L, -1, NULL));
          lua_pop(L, 1);
        }
      }
    }
    lua_setfield(L, -2, keys[i]);
  }
  lua_setiuservalue(L, ud, 1);
}

static l_Element *newelement(lua_State *L, int opt, wg_nl_kind kind, const char *fn,
                             const char *const allowed[]) {
  luaL_checktype(L, opt, LUA_TTABLE);
  wg_checknargs(L, 1, fn);
  wg_checkoptions(L, opt, fn, allowed);
  l_Element *e = (l_Element *)lua_newuserdatauv(L, sizeof *e, 1);
  memset(e, 0, sizeof *e);
  luaL_setmetatable(L, WG_ELEMENT_MT);
  int ud = lua_gettop(L);
  e->t.kind = kind;
  read_channel(L, opt, ud, fn, kind == WG_NL_STALL);
  e->t.k_lin = numfield(L, opt, "k_lin", 0.0, fn);
  e->t.u0 = numfield(L, opt, "offset", 0.0, fn);
  e->t.relative = wg_optbool(L, opt, "relative", 0, fn);
  const char *name = wg_nl_kind_name(kind);
  if (lua_getfield(L, opt, "name") != LUA_TNIL) {
    if (lua_type(L, -1) != LUA_TSTRING) wg_error(L, fn, "field 'name' must be a string");
    name = lua_tostring(L, -1);
    if (strlen(name) == 0 || strlen(name) >= sizeof e->t.name || strpbrk(name, ". ") != NULL)
      wg_error(L, fn, "field 'name' must be 1 to %d characters without '.' or spaces, got '%s'",
               (int)sizeof e->t.name - 1, name);
  }
  snprintf(e->t.name, sizeof e->t.name, "%s", name);
  lua_pop(L, 1);
  return e;
}

/* the template checked on a 1-coordinate stand-in (the channel is checked at composition) */
static void check_template(lua_State *L, l_Element *e, const char *fn) {
  wg_nl probe = e->t;
  double one = 1.0, zero = 0.0;
  probe.n = 1;
  probe.a = &one;
  probe.d = e->t.kind == WG_NL_STALL ? &zero : NULL;
  probe.w = NULL;
  wg_err err;
  if (wg_nl_check(&probe, &err) != WG_OK) wg_raise(L, fn, &err);
}

#define COMMON "dof", "a", "w", "name", "relative", "k_lin", "offset"

static int polyk(lua_State *L, int opt, double *k, int first, const char *fn) {
  double v[WG_NL_MAXORDER];
  int order = 0;
  int n = listfield(L, opt, first == 1 ? "k" : "c", v, WG_NL_MAXORDER, fn);
  if (n >= 0) {
    if (first == 2 && n > 0)
      wg_error(L, fn, "give the stall coefficients as c2 = ..., c3 = ... fields");
    for (int j = 0; j < n; j++) k[j + 1] = v[j];
    order = n;
  }
  for (int j = first; j <= WG_NL_MAXORDER; j++) {
    char key[16];
    snprintf(key, sizeof key, "%c%d", first == 1 ? 'k' : 'c', j);
    if (hasfield(L, opt, key)) {
      if (n > 0) wg_error(L, fn, "give either the list 'k' or fields k1..k9, not both");
      k[j] = numfield(L, opt, key, 0.0, fn);
      if (j > order) order = j;
    }
  }
  return order;
}

/* wagner.nl.poly{dof|a, k = {k1, k2, ...} | k1 = .., k3 = .., relative, offset, k_lin, w, name} */
static int l_poly(lua_State *L) {
  const char *fn = "wagner.nl.poly";
  static const char *const allowed[] = {COMMON, "k", "k1", "k2", "k3", "k4", "k5", "k6", "k7",
                                        "k8", "k9", NULL};
  l_Element *e = newelement(L, 1, WG_NL_POLY, fn, allowed);
  e->t.order = polyk(L, 1, e->t.k, 1, fn);
  if (e->t.order == 0) return wg_error(L, fn, "no coefficient given (k = {k1, k2, ...} or k3 = ...)");
  check_template(L, e, fn);
  return 1;
}

/* wagner.nl.cubic{dof|a, k3 = , [k1 = ], relative, ...}: a polynomial spring of order 3 */
static int l_cubic(lua_State *L) {
  const char *fn = "wagner.nl.cubic";
  static const char *const allowed[] = {COMMON, "k1", "k3", NULL};
  l_Element *e = newelement(L, 1, WG_NL_POLY, fn, allowed);
  if (!hasfield(L, 1, "k3")) return wg_error(L, fn, "field 'k3' (the cubic coefficient) is required");
  e->t.order = 3;
  if (!hasfield(L, 1, "name")) snprintf(e->t.name, sizeof e->t.name, "cubic");
  e->t.k[1] = numfield(L, 1, "k1", 0.0, fn);
  e->t.k[3] = numfield(L, 1, "k3", 0.0, fn);
  check_template(L, e, fn);
  return 1;
}

/* wagner.nl.freeplay{dof|a, delta = half gap, K = stiffness outside, offset, k_lin, ...} */
static int l_freeplay(lua_State *L) {
  const char *fn = "wagner.nl.freeplay";
  static const char *const allowed[] = {COMMON, "delta", "K", NULL};
  l_Element *e = newelement(L, 1, WG_NL_FREEPLAY, fn, allowed);
  if (!hasfield(L, 1, "delta")) return wg_error(L, fn, "field 'delta' (half the gap) is required");
  if (!hasfield(L, 1, "K")) return wg_error(L, fn, "field 'K' (the stiffness outside the gap) is required");
  e->t.delta = numfield(L, 1, "delta", 0.0, fn);
  e->t.K = numfield(L, 1, "K", 0.0, fn);
  check_template(L, e, fn);
  return 1;
}

/* wagner.nl.pwl{dof|a, breakpoints = {b1, ...}, slopes = {s0, ..., s_nb}, f1 = F(b1), ...} */
static int l_pwl(lua_State *L) {
  const char *fn = "wagner.nl.pwl";
  static const char *const allowed[] = {COMMON, "breakpoints", "slopes", "f1", NULL};
  l_Element *e = newelement(L, 1, WG_NL_PWL, fn, allowed);
  int nb = listfield(L, 1, "breakpoints", e->t.bp, WG_NL_MAXBP, fn);
  if (nb < 1) return wg_error(L, fn, "field 'breakpoints' must list 1 to %d values", WG_NL_MAXBP);
  int ns = listfield(L, 1, "slopes", e->t.slope, WG_NL_MAXBP + 1, fn);
  if (ns != nb + 1)
    return wg_error(L, fn, "field 'slopes' must list %d values (one more than the %d breakpoints), got %d",
                    nb + 1, nb, ns < 0 ? 0 : ns);
  e->t.nb = nb;
  e->t.f1 = numfield(L, 1, "f1", 0.0, fn);
  check_template(L, e, fn);
  return 1;
}

/* wagner.nl.friction{dof|a, Fc = , vs = smoothing velocity (0: sign with a switch), ...} */
static int l_friction(lua_State *L) {
  const char *fn = "wagner.nl.friction";
  static const char *const allowed[] = {"dof", "a", "w", "name", "Fc", "vs", NULL};
  l_Element *e = newelement(L, 1, WG_NL_FRICTION, fn, allowed);
  if (!hasfield(L, 1, "Fc")) return wg_error(L, fn, "field 'Fc' (the friction force) is required");
  e->t.Fc = numfield(L, 1, "Fc", 0.0, fn);
  e->t.vs = numfield(L, 1, "vs", 0.0, fn);
  check_template(L, e, fn);
  return 1;
}

/* wagner.nl.boucwen{dof|a, k = , alpha = , A = 1, beta = 0.5, gamma = 0.5, n = 1, ...} */
static int l_boucwen(lua_State *L) {
  const char *fn = "wagner.nl.boucwen";
  static const char *const allowed[] = {"dof", "a", "w", "name", "relative", "k", "alpha", "A",
                                        "beta", "gamma", "n", NULL};
  l_Element *e = newelement(L, 1, WG_NL_BOUCWEN, fn, allowed);
  if (!hasfield(L, 1, "k")) return wg_error(L, fn, "field 'k' (the elastic stiffness) is required");
  e->t.bw_k = numfield(L, 1, "k", 0.0, fn);
  e->t.bw_alpha = numfield(L, 1, "alpha", 0.5, fn);
  e->t.bw_A = numfield(L, 1, "A", 1.0, fn);
  e->t.bw_beta = numfield(L, 1, "beta", 0.5, fn);
  e->t.bw_gamma = numfield(L, 1, "gamma", 0.5, fn);
  e->t.bw_n = numfield(L, 1, "n", 1.0, fn);
  check_template(L, e, fn);
  return 1;
}

/* wagner.nl.stall{a = , d = , w = , c2 = , c3 = , ...}: F = rho U^2 sum c_j u^j */
static int l_stall(lua_State *L) {
  const char *fn = "wagner.nl.stall";
  static const char *const allowed[] = {"dof", "a", "d", "w", "name", "c", "c2", "c3", "c4", "c5",
                                        "c6", "c7", "c8", "c9", NULL};
  l_Element *e = newelement(L, 1, WG_NL_STALL, fn, allowed);
  e->t.order = polyk(L, 1, e->t.k, 2, fn);
  if (e->t.order < 2) return wg_error(L, fn, "no coefficient given (c2 = ..., c3 = ...)");
  check_template(L, e, fn);
  return 1;
}

static int element_kind(lua_State *L) {
  l_Element *e = checkelement(L, 1, "Element:kind");
  lua_pushstring(L, wg_nl_kind_name(e->t.kind));
  return 1;
}

/* Element:params() -> {name = value, ...} of its coefficients */
static int element_params(lua_State *L) {
  l_Element *e = checkelement(L, 1, "Element:params");
  const char *names[64];
  int np = wg_nl_param_names(&e->t, names, 64);
  lua_createtable(L, 0, np);
  for (int i = 0; i < np; i++) {
    lua_pushnumber(L, wg_nl_param_get(&e->t, i));
    lua_setfield(L, -2, names[i]);
  }
  return 1;
}

/* Element:force(u [, v [, z [, U [, rho]]]]) -> F, {Fu, Fv, Fz, Z, Zu, Zv, Zz}: the law on its
 * own channel (relative coefficients unscaled), for plotting and checking */
static int element_force(lua_State *L) {
  const char *fn = "Element:force";
  l_Element *e = checkelement(L, 1, fn);
  double u = luaL_checknumber(L, 2), v = luaL_optnumber(L, 3, 0.0), z = luaL_optnumber(L, 4, 0.0);
  double U = luaL_optnumber(L, 5, 1.0), rho = luaL_optnumber(L, 6, 1.0);
  wg_checknargs(L, 6, fn);
  if (!isfinite(u) || !isfinite(v) || !isfinite(z) || !isfinite(U) || !isfinite(rho))
    return wg_error(L, fn, "arguments must be finite, got u = %g, v = %g, z = %g, U = %g, rho = %g",
                    u, v, z, U, rho);
  wg_nl_eval out;
  wg_nl_eval_at(&e->t, u, v, z, NULL, U, rho, &out);
  lua_pushnumber(L, out.F);
  lua_createtable(L, 0, 7);
  const struct { const char *k; double v; } f[] = {{"Fu", out.Fu}, {"Fv", out.Fv}, {"Fz", out.Fz},
                                                   {"Z", out.Z},   {"Zu", out.Zu}, {"Zv", out.Zv},
                                                   {"Zz", out.Zz}};
  for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
    lua_pushnumber(L, f[i].v);
    lua_setfield(L, -2, f[i].k);
  }
  return 2;
}

static int element_tostring(lua_State *L) {
  l_Element *e = checkelement(L, 1, "Element:__tostring");
  luaL_Buffer b;
  luaL_buffinit(L, &b);
  lua_pushfstring(L, "wagner.Element %s (%s):", e->t.name, wg_nl_kind_name(e->t.kind));
  luaL_addvalue(&b);
  const char *names[64];
  int np = wg_nl_param_names(&e->t, names, 64);
  for (int i = 0; i < np; i++) {
    char buf[64];
    snprintf(buf, sizeof buf, " %s = %.6g", names[i], wg_nl_param_get(&e->t, i));
    luaL_addstring(&b, buf);
  }
  if (e->t.relative) luaL_addstring(&b, " (relative to the linear stiffness)");
  luaL_pushresult(&b);
  return 1;
}

/* }====================================================================== */

/* {====================================================================== systems */

enum { UV_MODEL = 1, UV_CB, UV_ERR, UV_NAMES, UV_COUNT = UV_NAMES };

typedef struct l_System {
  wg_system *core; /* NULL after close */
  int lua;         /* 1: a Lua-defined vector field */
  int busy;
} l_System;

/* impl of a Lua-defined system: where to find the callbacks while a solver runs */
typedef struct lsys_impl {
  lua_State *L;
  int ud;        /* absolute stack index of the System userdata during the call */
  int has_jac, failed;
  int *busy;
} lsys_impl;

static l_System *testsystem(lua_State *L, int idx) {
  return (l_System *)luaL_testudata(L, idx, WG_SYSTEM_MT);
}

wg_system *wg_checksystem(lua_State *L, int idx, const char *fname) {
  l_System *s = testsystem(L, idx);
  if (s == NULL) wg_argerr(L, fname, idx, "wagner.System expected, got %s", luaL_typename(L, idx));
  if (s->core == NULL) wg_argerr(L, fname, idx, "attempt to use a closed wagner.System");
  return s->core;
}

void wg_sysbind(lua_State *L, int idx, const char *fname) {
  idx = lua_absindex(L, idx);
  l_System *s = testsystem(L, idx);
  if (s == NULL || s->core == NULL) wg_argerr(L, fname, idx, "wagner.System expected");
  if (s->busy)
    wg_error(L, fname, "the system is already in use by a solver (a callback cannot start "
                       "another solver on its own system)");
  s->busy = 1;
  if (s->lua) {
    lsys_impl *P = s->core->impl;
    P->L = L;
    P->ud = idx;
    P->failed = 0;
  }
}

static void sysunbind(lua_State *L, int idx, int discard);

void wg_sysunbind(lua_State *L, int idx) { sysunbind(L, idx, 0); }

wg_status wg_sysunbind_status(lua_State *L, int idx, wg_status st, wg_err *err, const char *where) {
  int intr = st == WG_ECALLBACK && wg_interrupted();
  sysunbind(L, idx, intr);
  if (intr) return wg_err_set(err, WG_EINTR, "interrupted%s%s", where ? " " : "", where ? where : "");
  return st;
}

static void sysunbind(lua_State *L, int idx, int discard) {
  idx = lua_absindex(L, idx);
  l_System *s = testsystem(L, idx);
  if (s == NULL) return;
  s->busy = 0;
  if (s->lua && s->core != NULL) {
    lsys_impl *P = s->core->impl;
    P->L = NULL;
    if (P->failed && discard) {
      P->failed = 0;
      lua_pushnil(L);
      lua_setiuservalue(L, idx, UV_ERR);
    } else if (P->failed) {
      P->failed = 0;
      lua_getiuservalue(L, idx, UV_ERR);
      lua_pushnil(L);
      lua_setiuservalue(L, idx, UV_ERR);
      lua_error(L); /* the callback's error object, unchanged */
    }
  }
}

void wg_sysnames(lua_State *L, int idx) { lua_getiuservalue(L, idx, UV_NAMES); }

/* position of a state name in the system's names, or -1 */
static int state_index(lua_State *L, int sysidx, const char *name) {
  int r = -1;
  lua_getiuservalue(L, sysidx, UV_NAMES);
  int n = (int)luaL_len(L, -1);
  for (int i = 1; i <= n && r < 0; i++) {
    lua_geti(L, -1, i);
    if (strcmp(lua_tostring(L, -1), name) == 0) r = i - 1;
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  return r;
}

void wg_checkstate(lua_State *L, int idx, int sysidx, int nx, double *x, const char *fn,
                   const char *what) {
  idx = lua_absindex(L, idx);
  sysidx = lua_absindex(L, sysidx);
  wg_mat *M = wg_testmat(L, idx);
  if (M != NULL) {
    if (M->kind != WG_REAL || (M->m != 1 && M->n != 1) || M->m * M->n != nx)
      wg_error(L, fn, "%s must be a real vector of %d states, got a %dx%d%s matrix", what, nx,
               M->m, M->n, M->kind == WG_REAL ? "" : " complex");
    for (int i = 0; i < nx; i++) {
      x[i] = WG_RE(M)[i];
      if (!isfinite(x[i])) wg_error(L, fn, "%s[%d] must be finite, got %g", what, i + 1, x[i]);
    }
    return;
  }
  if (!lua_istable(L, idx))
    wg_error(L, fn, "%s must be a list of %d numbers, a vector or a table of named states, got %s",
             what, nx, luaL_typename(L, idx));
  int len = (int)luaL_len(L, idx);
  for (int i = 0; i < nx; i++) x[i] = 0.0;
  if (len > 0) {
    if (len != nx) wg_error(L, fn, "%s must hold %d states, got %d", what, nx, len);
    for (int i = 0; i < nx; i++) {
      lua_geti(L, idx, i + 1);
      if (!lua_isnumber(L, -1))
        wg_error(L, fn, "%s[%d] must be a number, got %s", what, i + 1, luaL_typename(L, -1));
      x[i] = lua_tonumber(L, -1);
      lua_pop(L, 1);
      if (!isfinite(x[i])) wg_error(L, fn, "%s[%d] must be finite, got %g", what, i + 1, x[i]);
    }
    return;
  }
  lua_pushnil(L);
  while (lua_next(L, idx)) {
    if (lua_type(L, -2) != LUA_TSTRING) wg_error(L, fn, "%s: keys must be state names", what);
    const char *k = lua_tostring(L, -2);
    int i = state_index(L, sysidx, k);
    if (i < 0) {
      char list[400] = "";
      size_t used = 0;
      lua_getiuservalue(L, sysidx, UV_NAMES);
      int n = (int)luaL_len(L, -1);
      for (int j = 1; j <= n && used + 40 < sizeof list; j++) {
        lua_geti(L, -1, j);
        used += (size_t)snprintf(list + used, sizeof list - used, "%s%s", j > 1 ? ", " : "",
                                 lua_tostring(L, -1));
        lua_pop(L, 1);
      }
      wg_error(L, fn, "%s: no state named '%s' (states: %s)", what, k, list);
    }
    if (!lua_isnumber(L, -1)) wg_error(L, fn, "%s.%s must be a number", what, k);
    x[i] = lua_tonumber(L, -1);
    if (!isfinite(x[i])) wg_error(L, fn, "%s.%s must be finite, got %g", what, k, x[i]);
    lua_pop(L, 1);
  }
}

static l_System *newsystem(lua_State *L) {
  l_System *s = (l_System *)lua_newuserdatauv(L, sizeof *s, UV_COUNT);
  s->core = NULL;
  s->lua = 0;
  s->busy = 0;
  luaL_setmetatable(L, WG_SYSTEM_MT);
  return s;
}

static int system_gc(lua_State *L) {
  l_System *s = (l_System *)luaL_checkudata(L, 1, WG_SYSTEM_MT);
  if (s->busy) return 0; /* a solver is running on it: close after it ends (its __gc) */
  wg_system_free(s->core);
  s->core = NULL;
  return 0;
}

/* -- the Lua trampoline -- */

/* calls cb[key](t, x, p) leaving one result on the stack; 0 on error (stored) */
static int lcall(lsys_impl *P, const char *key, double t, const double *x, int nx, wg_err *err) {
  lua_State *L = P->L;
  if (L == NULL) {
    wg_err_set(err, WG_ECALLBACK, "a Lua system was called outside a solver");
    return 0;
  }
  if (!lua_checkstack(L, 8)) {
    wg_err_set(err, WG_ENOMEM, "Lua stack overflow calling the vector field");
    return 0;
  }
  lua_getiuservalue(L, P->ud, UV_CB);
  int h = lua_gettop(L);
  lua_getfield(L, h, key);
  lua_pushnumber(L, t);
  lua_getfield(L, h, "x");
  for (int i = 0; i < nx; i++) {
    lua_pushnumber(L, x[i]);
    lua_rawseti(L, -2, i + 1);
  }
  lua_getfield(L, h, "p");
  if (!wg_cb_pcall(L, 3, 1)) { /* the one trampoline (l_util.c) */
    lua_setiuservalue(L, P->ud, UV_ERR);
    lua_pop(L, 1);
    P->failed = 1;
    wg_err_set(err, WG_ECALLBACK, "the Lua function %s raised an error", key);
    return 0;
  }
  lua_remove(L, h);
  return 1;
}

static wg_status lsys_f(wg_system *s, double t, const double *x, double *dx, wg_err *err) {
  lsys_impl *P = s->impl;
  if (!lcall(P, "f", t, x, s->nx, err)) return WG_ECALLBACK;
  return wg_cb_read(P->L, "f", dx, s->nx, 1, err);
}

static wg_status lsys_jac(wg_system *s, double t, const double *x, double *J, wg_err *err) {
  lsys_impl *P = s->impl;
  if (!lcall(P, "jac", t, x, s->nx, err)) return WG_ECALLBACK;
  return wg_cb_read(P->L, "jac", J, s->nx, s->nx, err);
}

/* keeps the Lua parameter table p in step with the C values */
/* sets p[name] = value in the parameter table at index 1 (run under lua_pcall: a memory
 * error must not unwind through the C solver) */
static int set_pfield(lua_State *L) {
  lua_settop(L, 3);
  lua_rawset(L, 1);
  return 0;
}

/* A solver moved parameter ip (continuation, differences in p): the Lua vector field must see
 * the new value in its parameter table. Outside a solver call the binding's System:set keeps
 * the table in step itself. */
static wg_status lsys_param(wg_system *s, int ip, wg_err *err) {
  lsys_impl *P = s->impl;
  lua_State *L = P->L;
  if (L == NULL) return WG_OK;
  if (!lua_checkstack(L, 6)) return wg_err_set(err, WG_ENOMEM, "Lua stack overflow setting a parameter");
  int top = lua_gettop(L);
  lua_pushcfunction(L, set_pfield);
  lua_getiuservalue(L, P->ud, UV_CB);
  lua_getfield(L, -1, "p");
  lua_remove(L, -2);
  lua_pushstring(L, s->pname[ip]);
  lua_pushnumber(L, s->p[ip]);
  int rc = lua_pcall(L, 3, 0, 0);
  lua_settop(L, top);
  if (rc != LUA_OK) return wg_err_set(err, WG_ENOMEM, "could not set parameter %s in the Lua table", s->pname[ip]);
  return WG_OK;
}

static void push_pvalues(lua_State *L, int sysidx) {
  l_System *u = testsystem(L, sysidx);
  lua_getiuservalue(L, sysidx, UV_CB);
  lua_getfield(L, -1, "p");
  for (int i = 0; i < u->core->np; i++) {
    lua_pushnumber(L, u->core->p[i]);
    lua_setfield(L, -2, u->core->pname[i]);
  }
  lua_pop(L, 2);
}

typedef struct named_value {
  const char *name;
  double v;
} named_value;

static int cmp_named(const void *a, const void *b) {
  return strcmp(((const named_value *)a)->name, ((const named_value *)b)->name);
}

/* wagner.system{nx = , f = function(t, x, p) return {...} end, jac = , params = {U = 1},
 *               names = {...}, n2 = } */
static int system_lua(lua_State *L) {
  const char *fn = "wagner.system";
  static const char *const allowed[] = {"nx", "f", "jac", "params", "names", "n2", "name", NULL};
  wg_checkoptions(L, 1, fn, allowed);
  int nx = (int)wg_optinteger(L, 1, "nx", 0, fn);
  if (nx < 1) return wg_error(L, fn, "field 'nx' (the number of states) must be >= 1, got %d", nx);
  if (lua_getfield(L, 1, "f") != LUA_TFUNCTION)
    return wg_error(L, fn, "field 'f' must be a function f(t, x, p) returning dx/dt, got %s",
                    luaL_typename(L, -1));
  int tj = lua_getfield(L, 1, "jac");
  if (tj != LUA_TNIL && tj != LUA_TFUNCTION)
    return wg_error(L, fn, "field 'jac' must be a function jac(t, x, p) returning df/dx, got %s",
                    luaL_typename(L, -1));
  int n2 = (int)wg_optinteger(L, 1, "n2", 0, fn);
  if (n2 < 0 || 2 * n2 > nx) return wg_error(L, fn, "field 'n2' must be in 0..%d, got %d", nx / 2, n2);
  l_System *u = newsystem(L);
  int ud = lua_gettop(L);
  /* callbacks, the reused x table and the parameter table */
  lua_createtable(L, 0, 4);
  lua_pushvalue(L, ud - 2);
  lua_setfield(L, -2, "f");
  lua_pushvalue(L, ud - 1);
  lua_setfield(L, -2, "jac");
  lua_createtable(L, nx, 0);
  lua_setfield(L, -2, "x");
  lua_newtable(L);
  lua_setfield(L, -2, "p");
  lua_setiuservalue(L, ud, UV_CB);
  /* names */
  lua_createtable(L, nx, 0);
  int nt = lua_gettop(L);
  if (lua_getfield(L, 1, "names") != LUA_TNIL) {
    if (!lua_istable(L, -1) || (int)luaL_len(L, -1) != nx)
      return wg_error(L, fn, "field 'names' must list %d state names", nx);
    for (int i = 1; i <= nx; i++) {
      if (lua_geti(L, -1, i) != LUA_TSTRING) return wg_error(L, fn, "names[%d] must be a string", i);
      lua_rawseti(L, nt, i);
    }
  } else {
    for (int i = 1; i <= nx; i++) {
      lua_pushfstring(L, "x%d", i);
      lua_rawseti(L, nt, i);
    }
  }
  lua_settop(L, nt);
  lua_setiuservalue(L, ud, UV_NAMES);
  /* parameters: checked before anything is allocated */
  int np = 0;
  named_value pv[WG_SYS_MAXP];
  if (lua_getfield(L, 1, "params") != LUA_TNIL) {
    if (!lua_istable(L, -1)) return wg_error(L, fn, "field 'params' must be a table {name = value}");
    lua_pushnil(L);
    while (lua_next(L, -2)) {
      if (lua_type(L, -2) != LUA_TSTRING || lua_type(L, -1) != LUA_TNUMBER)
        return wg_error(L, fn, "field 'params' must map names to numbers");
      if (np >= WG_SYS_MAXP) return wg_error(L, fn, "at most %d parameters", WG_SYS_MAXP);
      pv[np].name = lua_tostring(L, -2);
      if (strlen(pv[np].name) >= WG_SYS_PNAME)
        return wg_error(L, fn, "parameter name '%s' is too long", pv[np].name);
      pv[np++].v = lua_tonumber(L, -1);
      lua_pop(L, 1);
    }
  }
  /* sort names so the order is reproducible (the keys are distinct) */
  qsort(pv, (size_t)np, sizeof pv[0], cmp_named);
  wg_err err;
  const char *name = "lua system";
  if (lua_getfield(L, 1, "name") == LUA_TSTRING) name = lua_tostring(L, -1);
  wg_system *s = wg_system_new(nx, name, &err);
  if (s == NULL) return wg_raise(L, fn, &err);
  lsys_impl *P = calloc(1, sizeof *P);
  if (P == NULL) {
    wg_system_free(s);
    return wg_error(L, fn, "out of memory");
  }
  s->impl = P;
  s->free_impl = free;
  s->f = lsys_f;
  s->jac = tj == LUA_TFUNCTION ? lsys_jac : NULL;
  s->param_changed = lsys_param;
  s->n2 = n2;
  P->has_jac = tj == LUA_TFUNCTION;
  for (int i = 0; i < np; i++) wg_system_add_param(s, pv[i].name, pv[i].v);
  u->core = s;
  u->lua = 1;
  push_pvalues(L, ud);
  lua_settop(L, ud);
  return 1;
}

/* fills v (n) from the channel spec field key of the element's user value at the top; returns
 * 0 if absent */
static int channel_vec(lua_State *L, const char *key, int n, double *v, const char *fn, int ie) {
  int ty = lua_getfield(L, -1, key);
  if (ty == LUA_TNIL) {
    lua_pop(L, 1);
    return 0;
  }
  wg_mat *M = wg_testmat(L, -1);
  int len = M != NULL ? M->m * M->n : (int)luaL_len(L, -1);
  if (len != n || (M != NULL && M->kind != WG_REAL))
    wg_error(L, fn, "element %d: '%s' must hold %d weights (one per model coordinate), got %d", ie,
             key, n, len);
  for (int i = 0; i < n; i++) {
    if (M != NULL) v[i] = WG_RE(M)[i];
    else {
      lua_geti(L, -1, i + 1);
      v[i] = lua_tonumber(L, -1);
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 1);
  return 1;
}

/* wagner.system(model, {elements = {...}, U = , rho = , mach = }) */
static int system_model(lua_State *L) {
  const char *fn = "wagner.system";
  wg_model *m = wg_checkmodel(L, 1, fn);
  static const char *const allowed[] = {"elements", "U", "rho", "mach", NULL};
  if (!lua_isnoneornil(L, 2)) luaL_checktype(L, 2, LUA_TTABLE);
  wg_checkoptions(L, 2, fn, allowed);
  wg_checknargs(L, 2, fn);
  if (m->A == NULL)
    return wg_error(L, fn, "the %s model has no time-domain form (a section with Theodorsen "
                           "aerodynamics: use aero = \"wagner\" or an RFA of it)", m->name);
  double U = wg_optnumber(L, 2, "U", 0.0, fn);
  double rho = wg_optnumber(L, 2, "rho", wg_model_rho(m), fn);
  double mach = wg_optnumber(L, 2, "mach", 0.0, fn);
  if (!(U >= 0.0)) return wg_error(L, fn, "field 'U' must be >= 0, got %g", U);
  if (!(rho > 0.0)) return wg_error(L, fn, "field 'rho' must be > 0, got %g", rho);
  /* the elements: those added to the model (Model:add), then opts.elements */
  lua_newtable(L);
  int list = lua_gettop(L);
  int ne = 0;
  lua_getiuservalue(L, 1, 1);
  if (lua_istable(L, -1))
    for (int i = 1; i <= (int)luaL_len(L, -1); i++) {
      lua_geti(L, -1, i);
      lua_rawseti(L, list, ++ne);
    }
  lua_pop(L, 1);
  if (!lua_isnoneornil(L, 2) && lua_getfield(L, 2, "elements") != LUA_TNIL) {
    if (!lua_istable(L, -1)) return wg_error(L, fn, "field 'elements' must be a list of wagner.Element");
    for (int i = 1; i <= (int)luaL_len(L, -1); i++) {
      lua_geti(L, -1, i);
      if (luaL_testudata(L, -1, WG_ELEMENT_MT) == NULL)
        return wg_error(L, fn, "elements[%d] must be a wagner.Element, got %s", i, luaL_typename(L, -1));
      lua_rawseti(L, list, ++ne);
    }
    lua_pop(L, 1);
  }
  int n = m->n;
  /* scratch for the C element copies and their channel vectors: userdata, so an error cannot
   * leak them */
  wg_nl **els = lua_newuserdatauv(L, sizeof(wg_nl *) * (size_t)(ne > 0 ? ne : 1), 0);
  wg_nl_channel *ch = lua_newuserdatauv(L, sizeof(wg_nl_channel) * (size_t)(ne > 0 ? ne : 1), 0);
  double *vec = lua_newuserdatauv(L, sizeof(double) * (size_t)n * 3 * (size_t)(ne > 0 ? ne : 1), 0);
  /* convert every channel before any C memory is held (the conversions may raise); the dof
   * strings stay alive in the elements' user values, anchored by `list` */
  for (int i = 1; i <= ne; i++) {
    wg_nl_channel *c = &ch[i - 1];
    double *v = vec + (size_t)3 * n * (i - 1);
    memset(c, 0, sizeof *c);
    lua_geti(L, list, i);
    lua_getiuservalue(L, -1, 1);
    int ty = lua_getfield(L, -1, "dof");
    if (ty == LUA_TSTRING) c->dof_name = lua_tostring(L, -1);
    else if (ty != LUA_TNIL) {
      lua_Integer k = lua_tointeger(L, -1);
      c->has_dof = 1;
      c->dof = k < INT_MIN ? INT_MIN : k > INT_MAX ? INT_MAX : (int)k; /* the core checks 1..n */
    }
    lua_pop(L, 1);
    if (channel_vec(L, "a", n, v, fn, i)) c->a = v;
    if (channel_vec(L, "d", n, v + n, fn, i)) c->d = v + n;
    if (channel_vec(L, "w", n, v + 2 * n, fn, i)) c->w = v + 2 * n;
    lua_pop(L, 2);
  }
  for (int i = 0; i < ne; i++) els[i] = NULL;
  wg_err err;
  wg_status st = WG_OK;
  int bad = 0;
  /* the composition onto the model's coordinates is the core's (wg_nl_on_model) */
  for (int i = 1; i <= ne && st == WG_OK; i++) {
    lua_geti(L, list, i);
    l_Element *le = (l_Element *)lua_touserdata(L, -1);
    lua_pop(L, 1);
    els[i - 1] = wg_nl_on_model(&le->t, m, &ch[i - 1], &err);
    if (els[i - 1] == NULL) st = err.status != WG_OK ? err.status : WG_ENOMEM, bad = i;
  }
  if (bad > 0) {
    for (int i = 0; i < ne; i++) wg_nl_free(els[i]);
    return wg_error(L, fn, "element %d: %s", bad, err.msg);
  }
  wg_system *s = NULL;
  if (st == WG_OK) {
    s = wg_system_model(m, ne, (const wg_nl *const *)els, U, rho, mach, &err);
    if (s == NULL) st = err.status != WG_OK ? err.status : WG_ENOMEM;
  }
  for (int i = 0; i < ne; i++) wg_nl_free(els[i]);
  if (st != WG_OK) return wg_raise(L, fn, &err);
  l_System *u = newsystem(L);
  u->core = s;
  int ud = lua_gettop(L);
  lua_pushvalue(L, 1);
  lua_setiuservalue(L, ud, UV_MODEL); /* the system borrows the model: keep it alive */
  /* state names: the model's own (coordinates, rates, aerodynamic states), element states */
  lua_createtable(L, s->nx, 0);
  int k = 0;
  for (int j = 0; j < m->nx && m->state != NULL && k < s->nx; j++) {
    lua_pushstring(L, m->state[j]);
    lua_rawseti(L, -2, ++k);
  }
  for (int i = 0; i < ne && k < s->nx; i++) {
    wg_nl *e = wg_system_model_element(s, i);
    for (int j = 0; e != NULL && j < wg_nl_nz(e) && k < s->nx; j++) {
      lua_pushfstring(L, "%s.z%d", e->name, j + 1);
      lua_rawseti(L, -2, ++k);
    }
  }
  while (k < s->nx) {
    lua_pushfstring(L, "x%d", k + 1);
    lua_rawseti(L, -2, ++k);
  }
  lua_setiuservalue(L, ud, UV_NAMES);
  return 1;
}

static int l_system(lua_State *L) {
  if (luaL_testudata(L, 1, WG_MODEL_MT) != NULL) return system_model(L);
  if (lua_istable(L, 1)) return system_lua(L);
  return wg_argerr(L, "wagner.system", 1,
                   "a wagner.Model (with options) or a table {nx = , f = } expected, got %s",
                   luaL_typename(L, 1));
}

/* Model:add(element, ...): elements every system of this model will carry */
static int model_add(lua_State *L) {
  const char *fn = "Model:add";
  wg_checkmodel(L, 1, fn);
  int top = lua_gettop(L);
  if (top < 2) return wg_error(L, fn, "expected at least one wagner.Element");
  for (int i = 2; i <= top; i++) checkelement(L, i, fn);
  if (lua_getiuservalue(L, 1, 1) != LUA_TTABLE) {
    lua_pop(L, 1);
    lua_newtable(L);
    lua_pushvalue(L, -1);
    lua_setiuservalue(L, 1, 1);
  }
  int t = lua_gettop(L);
  for (int i = 2; i <= top; i++) {
    lua_pushvalue(L, i);
    lua_rawseti(L, t, (lua_Integer)luaL_len(L, t) + 1);
  }
  lua_settop(L, 1);
  return 1;
}

/* Model:elements() -> the list added with Model:add */
static int model_elements(lua_State *L) {
  wg_checkmodel(L, 1, "Model:elements");
  lua_newtable(L);
  if (lua_getiuservalue(L, 1, 1) == LUA_TTABLE)
    for (int i = 1; i <= (int)luaL_len(L, -1); i++) {
      lua_geti(L, -1, i);
      lua_rawseti(L, -3, i);
    }
  lua_pop(L, 1);
  return 1;
}

/* -- methods -- */

static int sys_size(lua_State *L) {
  wg_system *s = wg_checksystem(L, 1, "System:size");
  lua_pushinteger(L, s->nx);
  lua_pushinteger(L, s->np);
  lua_pushinteger(L, s->nsw);
  return 3;
}

static int sys_names(lua_State *L) {
  wg_checksystem(L, 1, "System:names");
  lua_newtable(L);
  lua_getiuservalue(L, 1, UV_NAMES);
  for (int i = 1; i <= (int)luaL_len(L, -1); i++) {
    lua_geti(L, -1, i);
    lua_rawseti(L, -3, i);
  }
  lua_pop(L, 1);
  return 1;
}

/* System:params() -> ordered list of names, and a table name -> value */
static int sys_params(lua_State *L) {
  wg_system *s = wg_checksystem(L, 1, "System:params");
  lua_createtable(L, s->np, 0);
  lua_createtable(L, 0, s->np);
  for (int i = 0; i < s->np; i++) {
    lua_pushstring(L, s->pname[i]);
    lua_rawseti(L, -3, i + 1);
    lua_pushnumber(L, s->p[i]);
    lua_setfield(L, -2, s->pname[i]);
  }
  return 2;
}

static int param_arg(lua_State *L, wg_system *s, int idx, const char *fn) {
  const char *name = luaL_checkstring(L, idx);
  int ip = wg_system_param_index(s, name);
  if (ip < 0) {
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    for (int i = 0; i < s->np; i++) {
      if (i) luaL_addstring(&b, ", ");
      luaL_addstring(&b, s->pname[i]);
    }
    luaL_pushresult(&b);
    wg_argerr(L, fn, idx, "no parameter named '%s' (parameters: %s)", name, lua_tostring(L, -1));
  }
  return ip;
}

static int sys_get(lua_State *L) {
  const char *fn = "System:get";
  wg_system *s = wg_checksystem(L, 1, fn);
  wg_checknargs(L, 2, fn);
  lua_pushnumber(L, s->p[param_arg(L, s, 2, fn)]);
  return 1;
}

/* System:set(name, value) or System:set{name = value, ...}; q sets U from q = rho U^2 / 2 */
static int sys_set(lua_State *L) {
  const char *fn = "System:set";
  wg_system *s = wg_checksystem(L, 1, fn);
  l_System *u = testsystem(L, 1);
  if (u->busy) return wg_error(L, fn, "the system is in use by a solver");
  if (lua_istable(L, 2)) {
    wg_checknargs(L, 2, fn);
    lua_pushnil(L);
    while (lua_next(L, 2)) {
      lua_pushcfunction(L, sys_set);
      lua_pushvalue(L, 1);
      lua_pushvalue(L, -4);
      lua_pushvalue(L, -4);
      lua_call(L, 3, 0);
      lua_pop(L, 1);
    }
    lua_settop(L, 1);
    return 1;
  }
  wg_checknargs(L, 3, fn);
  const char *name = luaL_checkstring(L, 2);
  double v = luaL_checknumber(L, 3);
  if (!isfinite(v)) return wg_argerr(L, fn, 2, "%s must be finite, got %g", name, v);
  int ip;
  if (strcmp(name, "q") == 0 && wg_system_param_index(s, "q") < 0 &&
      wg_system_param_index(s, "U") >= 0 && wg_system_param_index(s, "rho") >= 0) {
    if (!(v >= 0.0)) return wg_argerr(L, fn, 2, "q must be >= 0, got %g", v);
    ip = wg_system_param_index(s, "U");
    v = sqrt(2.0 * v / s->p[wg_system_param_index(s, "rho")]);
  } else {
    ip = param_arg(L, s, 2, fn);
  }
  wg_err err;
  if (wg_system_set_param(s, ip, v, &err) != WG_OK) return wg_raise(L, fn, &err);
  if (u->lua) push_pvalues(L, 1);
  lua_settop(L, 1);
  return 1;
}

/* evaluation helpers: bind, call, unbind (the result userdata exists before the call) */
static int sys_eval(lua_State *L, const char *fn, int what) {
  wg_system *s = wg_checksystem(L, 1, fn);
  int nx = s->nx;
  int ip = -1;
  double t;
  if (what == 3) {
    ip = param_arg(L, s, 3, fn);
    t = luaL_optnumber(L, 4, 0.0);
    wg_checknargs(L, 4, fn);
  } else {
    t = luaL_optnumber(L, 3, 0.0);
    wg_checknargs(L, 3, fn);
  }
  if (!isfinite(t)) return wg_error(L, fn, "t must be finite, got %g", t);
  double *x = lua_newuserdatauv(L, sizeof(double) * (size_t)nx, 0);
  wg_checkstate(L, 2, 1, nx, x, fn, "x");
  wg_mat *R = what == 0 || what == 3 ? wg_newmat(L, nx, 1, WG_REAL, fn)
                                     : wg_newmat(L, nx, nx, WG_REAL, fn);
  int res = lua_gettop(L);
  wg_sysbind(L, 1, fn);
  wg_err err;
  wg_status st;
  switch (what) {
    case 0: st = wg_system_f(s, t, x, WG_RE(R), &err); break;
    case 1: st = wg_system_jac(s, t, x, WG_RE(R), &err); break;
    case 2: st = wg_system_jac_fd(s, t, x, WG_RE(R), &err); break;
    default: st = wg_system_dfdp(s, t, x, ip, WG_RE(R), &err); break;
  }
  wg_sysunbind(L, 1); /* re-raises a callback's error */
  if (st != WG_OK) return wg_raise(L, fn, &err);
  lua_pushvalue(L, res);
  return 1;
}

static int sys_f(lua_State *L) { return sys_eval(L, "System:f", 0); }
static int sys_jac(lua_State *L) { return sys_eval(L, "System:jac", 1); }
static int sys_jac_fd(lua_State *L) { return sys_eval(L, "System:jac_fd", 2); }
static int sys_dfdp(lua_State *L) { return sys_eval(L, "System:dfdp", 3); }

/* System:switching(x [, t]) -> list of switching-function values */
static int sys_switching(lua_State *L) {
  const char *fn = "System:switching";
  wg_system *s = wg_checksystem(L, 1, fn);
  double t = luaL_optnumber(L, 3, 0.0);
  wg_checknargs(L, 3, fn);
  double *x = lua_newuserdatauv(L, sizeof(double) * ((size_t)s->nx + (size_t)s->nsw + 1), 0);
  wg_checkstate(L, 2, 1, s->nx, x, fn, "x");
  wg_err err;
  if (wg_system_sw(s, t, x, x + s->nx, &err) != WG_OK) return wg_raise(L, fn, &err);
  lua_createtable(L, s->nsw, 0);
  for (int i = 0; i < s->nsw; i++) {
    lua_pushnumber(L, x[s->nx + i]);
    lua_rawseti(L, -2, i + 1);
  }
  return 1;
}

/* System:state{name = value, ...} or (list) -> a state vector (nx x 1 Matrix) */
static int sys_state(lua_State *L) {
  const char *fn = "System:state";
  wg_system *s = wg_checksystem(L, 1, fn);
  wg_mat *X = wg_newmat(L, s->nx, 1, WG_REAL, fn);
  if (!lua_isnoneornil(L, 2)) wg_checkstate(L, 2, 1, s->nx, WG_RE(X), fn, "state");
  return 1;
}

static int sys_tostring(lua_State *L) {
  l_System *u = (l_System *)luaL_checkudata(L, 1, WG_SYSTEM_MT);
  if (u->core == NULL) {
    lua_pushstring(L, "wagner.System (closed)");
    return 1;
  }
  wg_system *s = u->core;
  luaL_Buffer b;
  luaL_buffinit(L, &b);
  lua_pushfstring(L, "wagner.System %s: %d states, %d switching functions%s; parameters", s->name,
                  s->nx, s->nsw, u->lua ? " (Lua vector field)" : "");
  luaL_addvalue(&b);
  for (int i = 0; i < s->np; i++) {
    char buf[80];
    snprintf(buf, sizeof buf, "%s %s = %.6g", i ? "," : "", s->pname[i], s->p[i]);
    luaL_addstring(&b, buf);
  }
  luaL_pushresult(&b);
  return 1;
}

/* }====================================================================== */

static const luaL_Reg nl_funcs[] = {{"poly", l_poly},         {"cubic", l_cubic},
                                    {"freeplay", l_freeplay}, {"pwl", l_pwl},
                                    {"friction", l_friction}, {"boucwen", l_boucwen},
                                    {"stall", l_stall},       {NULL, NULL}};

static const luaL_Reg element_methods[] = {
    {"kind", element_kind}, {"params", element_params}, {"force", element_force}, {NULL, NULL}};

static const luaL_Reg system_methods[] = {
    {"size", sys_size},   {"names", sys_names}, {"params", sys_params},   {"get", sys_get},
    {"set", sys_set},     {"f", sys_f},         {"jac", sys_jac},         {"jac_fd", sys_jac_fd},
    {"dfdp", sys_dfdp},   {"switching", sys_switching}, {"state", sys_state},
    {"close", system_gc}, {NULL, NULL}};

void wg_open_system(lua_State *L, int core) {
  core = lua_absindex(L, core);
  luaL_newmetatable(L, WG_ELEMENT_MT);
  lua_pushcfunction(L, element_tostring);
  lua_setfield(L, -2, "__tostring");
  luaL_newlib(L, element_methods);
  lua_pushvalue(L, -1);
  lua_setfield(L, -3, "__index");
  lua_setfield(L, core, "Element");
  lua_pop(L, 1);

  luaL_newmetatable(L, WG_SYSTEM_MT);
  lua_pushcfunction(L, system_gc);
  lua_setfield(L, -2, "__gc");
  lua_pushcfunction(L, system_gc);
  lua_setfield(L, -2, "__close");
  lua_pushcfunction(L, sys_tostring);
  lua_setfield(L, -2, "__tostring");
  luaL_newlib(L, system_methods);
  lua_pushvalue(L, -1);
  lua_setfield(L, -3, "__index");
  lua_setfield(L, core, "System");
  lua_pop(L, 1);

  luaL_newlib(L, nl_funcs);
  lua_setfield(L, core, "nl");
  lua_pushcfunction(L, l_system);
  lua_setfield(L, core, "system");

  /* Model:add and Model:elements */
  lua_getfield(L, core, "Model");
  lua_pushcfunction(L, model_add);
  lua_setfield(L, -2, "add");
  lua_pushcfunction(L, model_elements);
  lua_setfield(L, -2, "elements");
  lua_pop(L, 1);
}
