/* wagner.lb: the Leishman-Beddoes dynamic-stall model (wagner/lb.h).
 *
 *   wagner.lb.naca0012{mach = 0.3, <field> = ...}  -> params table (the published set, overrides)
 *   wagner.lb.static(params, alpha)                 -> loads at alpha (a number or a list)
 *   wagner.lb.forced{params =, alpha0 =, alpha1 =, k =, cycles =, steps =, h =, phase =}
 *                                                   -> the last cycle (wagner.LBLoop table)
 *   wagner.lb.new(params [, alpha0])                -> a stepper (wagner.LB userdata):
 *        lb:reset(alpha0 [, hdot_over_V]), lb:step(ds, alpha [, q [, hdot_over_V]]) -> cl, cm,
 *        cn, cc, cd; lb:state(), lb:params(), lb:close()
 *
 * Params are plain tables with one number per field of wg_lb_params (angles in radians). */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "l_util.h"
#include "wagner/lb.h"

#define WG_LB_MT "wagner.LB"
#define WG_LBLOOP_MT "wagner.LBLoop"
#define LB_PI 3.14159265358979323846

/* the fields of a params table, in the order of wg_lb_params */
#define LB_FIELDS(X)                                                                            \
  X(mach) X(cn_alpha) X(alpha0) X(cd0) X(cm0) X(A1) X(b1) X(A2) X(b2) X(b5) X(alpha1) X(S1)     \
  X(S2) X(K0) X(K1) X(K2) X(m) X(Tp) X(Tf) X(Tv) X(Tvl) X(CN1) X(eta) X(Df) X(cpv) X(tf_sep)    \
  X(tf_reatt) X(tv_post) X(cm_nc)

static const char *const lb_field_names[] = {
#define X(f) #f,
    LB_FIELDS(X)
#undef X
        NULL};

static void push_params(lua_State *L, const wg_lb_params *p) {
  lua_createtable(L, 0, 32);
#define X(f)                  \
  lua_pushnumber(L, p->f);    \
  lua_setfield(L, -2, #f);
  LB_FIELDS(X)
#undef X
}

/* the params table at idx (every field required, no others), checked by wg_lb_check; also
 * used by l_rom.c (wagner.rom.lb_loads) */
void wg_lb_checkparams(lua_State *L, int idx, const char *fn, const char *what, wg_lb_params *p) {
  idx = lua_absindex(L, idx);
  if (!lua_istable(L, idx))
    wg_argerr(L, fn, idx, "%s must be a params table (from wagner.lb.naca0012), got %s", what,
              luaL_typename(L, idx));
  lua_pushnil(L);
  while (lua_next(L, idx)) {
    lua_pop(L, 1);
    int ok = 0;
    if (lua_type(L, -1) == LUA_TSTRING) {
      const char *k = lua_tostring(L, -1);
      for (int i = 0; lb_field_names[i]; i++)
        if (strcmp(k, lb_field_names[i]) == 0) ok = 1;
    }
    if (!ok) {
      lua_pushvalue(L, -1);
      const char *k = luaL_tolstring(L, -1, NULL);
      wg_argerr(L, fn, idx, "%s: unknown field '%s' (see wagner.lb.naca0012 for the fields)",
                what, k);
    }
  }
#define X(f)                                                                                  \
  if (lua_getfield(L, idx, #f) != LUA_TNUMBER)                                                \
    wg_argerr(L, fn, idx, "%s.%s must be a number, got %s", what, #f, luaL_typename(L, -1)); \
  p->f = lua_tonumber(L, -1);                                                                 \
  lua_pop(L, 1);
  LB_FIELDS(X)
#undef X
  wg_err err;
  if (wg_lb_check(p, &err) != WG_OK) wg_argerr(L, fn, idx, "%s: %s", what, err.msg);
}

/* a finite number argument */
static double check_finite(lua_State *L, int idx, const char *fn, const char *what) {
  if (lua_type(L, idx) != LUA_TNUMBER)
    wg_argerr(L, fn, idx, "%s must be a number, got %s", what, luaL_typename(L, idx));
  double v = lua_tonumber(L, idx);
  if (!isfinite(v)) wg_argerr(L, fn, idx, "%s must be finite, got %f", what, v);
  return v;
}

static double opt_finite(lua_State *L, int idx, const char *fn, const char *what, double def) {
  if (lua_isnoneornil(L, idx)) return def;
  return check_finite(L, idx, fn, what);
}

/* the loads of out as a table */
static void push_out(lua_State *L, const wg_lb_out *o) {
  lua_createtable(L, 0, 18);
#define F(name, v)         \
  lua_pushnumber(L, v);    \
  lua_setfield(L, -2, name);
  F("cn", o->cn) F("cc", o->cc) F("cl", o->cl) F("cd", o->cd) F("cm", o->cm);
  F("alpha", o->alpha) F("alpha_eff", o->alpha_eff) F("alpha_e", o->alpha_e);
  F("cn_c", o->cn_c) F("cn_i", o->cn_i) F("cn_f", o->cn_f) F("cn_v", o->cn_v);
  F("cn_prime", o->cn_prime) F("f1", o->f1) F("f2", o->f2) F("tau_v", o->tau_v);
#undef F
  lua_pushboolean(L, o->le_sep);
  lua_setfield(L, -2, "le_sep");
}

/* ---- wagner.lb.naca0012{mach = 0.3, ...} --------------------------------------------------- */

static int l_naca0012(lua_State *L) {
  const char *fn = "wagner.lb.naca0012";
  wg_checknargs(L, 1, fn);
  if (!lua_isnoneornil(L, 1) && !lua_istable(L, 1))
    return wg_argerr(L, fn, 1, "options table expected, got %s", luaL_typename(L, 1));
  wg_checkoptions(L, 1, fn, lb_field_names);
  double M = wg_optnumber(L, 1, "mach", 0.3, fn);
  wg_lb_params p;
  wg_err err;
  if (wg_lb_params_naca0012(M, &p, &err) != WG_OK) return wg_raise(L, fn, &err);
#define X(f) p.f = wg_optnumber(L, 1, #f, p.f, fn);
  LB_FIELDS(X)
#undef X
  p.mach = M;
  if (wg_lb_check(&p, &err) != WG_OK) return wg_raise(L, fn, &err);
  push_params(L, &p);
  return 1;
}

/* ---- wagner.lb.static(params, alpha) --------------------------------------------------------- */

static int l_static(lua_State *L) {
  const char *fn = "wagner.lb.static";
  wg_checknargs(L, 2, fn);
  wg_lb_params p;
  wg_lb_checkparams(L, 1, fn, "params", &p);
  wg_err err;
  wg_lb_out o;
  if (lua_type(L, 2) == LUA_TNUMBER) {
    double a = check_finite(L, 2, fn, "alpha");
    if (wg_lb_static(&p, a, &o, &err) != WG_OK) return wg_raise(L, fn, &err);
    lua_createtable(L, 0, 7);
    lua_pushnumber(L, a), lua_setfield(L, -2, "alpha");
    lua_pushnumber(L, o.cn), lua_setfield(L, -2, "cn");
    lua_pushnumber(L, o.cc), lua_setfield(L, -2, "cc");
    lua_pushnumber(L, o.cl), lua_setfield(L, -2, "cl");
    lua_pushnumber(L, o.cd), lua_setfield(L, -2, "cd");
    lua_pushnumber(L, o.cm), lua_setfield(L, -2, "cm");
    lua_pushnumber(L, o.f2), lua_setfield(L, -2, "f");
    return 1;
  }
  int n;
  double *a = wg_checknumbers(L, 2, "alpha", &n, fn); /* pushes its owner */
  static const char *const cols[] = {"alpha", "cn", "cc", "cl", "cd", "cm", "f"};
  lua_createtable(L, 0, 7);
  double *c[7];
  for (int j = 0; j < 7; j++) {
    c[j] = WG_RE(wg_newmat(L, n, 1, WG_REAL, fn));
    lua_setfield(L, -2, cols[j]);
  }
  for (int i = 0; i < n; i++) {
    if (wg_lb_static(&p, a[i], &o, &err) != WG_OK) return wg_raise(L, fn, &err);
    c[0][i] = a[i], c[1][i] = o.cn, c[2][i] = o.cc, c[3][i] = o.cl, c[4][i] = o.cd;
    c[5][i] = o.cm, c[6][i] = o.f2;
  }
  return 1;
}

/* ---- wagner.lb.forced{...} -------------------------------------------------------------------- */

static int l_forced(lua_State *L) {
  const char *fn = "wagner.lb.forced";
  static const char *const allowed[] = {"params", "alpha0", "alpha1", "k", "cycles", "steps",
                                        "h", "phase", NULL};
  wg_checknargs(L, 1, fn);
  if (!lua_istable(L, 1))
    return wg_argerr(L, fn, 1, "options table expected, got %s", luaL_typename(L, 1));
  wg_checkoptions(L, 1, fn, allowed);
  wg_lb_params p;
  lua_getfield(L, 1, "params");
  if (lua_isnil(L, -1)) return wg_error(L, fn, "option 'params' is required (wagner.lb.naca0012{})");
  wg_lb_checkparams(L, -1, fn, "params", &p);
  lua_pop(L, 1);
  wg_lb_motion mo;
  mo.alpha_mean = wg_optnumber(L, 1, "alpha0", NAN, fn);
  mo.alpha_amp = wg_optnumber(L, 1, "alpha1", 0.0, fn);
  mo.k = wg_optnumber(L, 1, "k", NAN, fn);
  mo.h_amp = wg_optnumber(L, 1, "h", 0.0, fn);
  mo.phase = wg_optnumber(L, 1, "phase", 0.0, fn);
  lua_Integer cyc = wg_optinteger(L, 1, "cycles", 4, fn);
  lua_Integer steps = wg_optinteger(L, 1, "steps", 360, fn);
  if (!isfinite(mo.alpha_mean))
    return wg_error(L, fn, "option 'alpha0' (mean incidence, rad) is required and finite");
  if (!isfinite(mo.alpha_amp) || !isfinite(mo.h_amp) || !isfinite(mo.phase))
    return wg_error(L, fn, "options alpha1, h and phase must be finite");
  if (!(mo.k > 0) || !isfinite(mo.k))
    return wg_error(L, fn, "option 'k' (reduced frequency omega b / V) must be finite and > 0, got %f",
                    mo.k);
  if (cyc < 1 || cyc > 100000)
    return wg_error(L, fn, "option 'cycles' must be in 1..100000, got %d", (int)cyc);
  if (steps < 8 || steps > 10000000)
    return wg_error(L, fn, "option 'steps' (per cycle) must be in 8..10000000, got %d", (int)steps);
  int ns = (int)steps;
  wg_lb_out *out = (wg_lb_out *)lua_newuserdatauv(L, sizeof(wg_lb_out) * (size_t)(ns + 1), 0);
  wg_err err;
  if (wg_lb_forced(&p, &mo, (int)cyc, ns, out, &err) != WG_OK) return wg_raise(L, fn, &err);
  static const char *const cols[] = {"phase", "alpha", "alpha_eff", "cn",   "cc",
                                     "cl",    "cd",    "cm",        "cn_v", "cn_prime",
                                     "f",     "tau_v"};
  enum { NC = sizeof cols / sizeof cols[0] };
  lua_createtable(L, 0, NC + 16);
  double *c[NC];
  for (int j = 0; j < NC; j++) {
    c[j] = WG_RE(wg_newmat(L, ns + 1, 1, WG_REAL, fn));
    lua_setfield(L, -2, cols[j]);
  }
  for (int i = 0; i <= ns; i++) {
    const wg_lb_out *o = &out[i];
    c[0][i] = 2.0 * LB_PI * i / ns;
    c[1][i] = o->alpha, c[2][i] = o->alpha_eff, c[3][i] = o->cn, c[4][i] = o->cc;
    c[5][i] = o->cl, c[6][i] = o->cd, c[7][i] = o->cm, c[8][i] = o->cn_v;
    c[9][i] = o->cn_prime, c[10][i] = o->f2, c[11][i] = o->tau_v;
  }
  wg_lb_loop sum;
  wg_lb_loop_summary(out, ns, &sum);
  int imax = sum.imax_cn, imin = sum.imin_cm, stalled = sum.stalled;
  double work = sum.damping;
#define F(name, v)        \
  lua_pushnumber(L, v);   \
  lua_setfield(L, -2, name);
  F("cn_max", out[imax].cn) F("alpha_cn_max", out[imax].alpha) F("phase_cn_max", c[0][imax]);
  F("cm_min", out[imin].cm) F("alpha_cm_min", out[imin].alpha) F("phase_cm_min", c[0][imin]);
  F("damping", work) F("alpha0", mo.alpha_mean) F("alpha1", mo.alpha_amp) F("k", mo.k);
  F("h", mo.h_amp) F("mach", p.mach);
#undef F
  lua_pushboolean(L, stalled);
  lua_setfield(L, -2, "stalled");
  lua_pushinteger(L, ns);
  lua_setfield(L, -2, "steps");
  lua_pushinteger(L, cyc);
  lua_setfield(L, -2, "cycles");
  luaL_setmetatable(L, WG_LBLOOP_MT);
  return 1;
}

static double num_field(lua_State *L, int idx, const char *k) {
  lua_getfield(L, idx, k);
  double v = lua_isnumber(L, -1) ? lua_tonumber(L, -1) : NAN;
  lua_pop(L, 1);
  return v;
}

static int loop_tostring(lua_State *L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  const double d = 180.0 / LB_PI;
  lua_pushfstring(L, "wagner.LBLoop: alpha = %f + %f sin, k = %f, M = %f: C_N max %f at %f deg, "
                     "C_M min %f at %f deg, damping %f",
                  num_field(L, 1, "alpha0") * d, num_field(L, 1, "alpha1") * d,
                  num_field(L, 1, "k"), num_field(L, 1, "mach"), num_field(L, 1, "cn_max"),
                  num_field(L, 1, "alpha_cn_max") * d, num_field(L, 1, "cm_min"),
                  num_field(L, 1, "alpha_cm_min") * d, num_field(L, 1, "damping"));
  return 1;
}

/* ---- the stepper: wagner.LB -------------------------------------------------------------------- */

typedef struct l_LB {
  int closed;
  wg_lb_params p;
  wg_lb_state st;
  wg_lb_out last;
} l_LB;

static l_LB *checklb(lua_State *L, const char *fn) {
  l_LB *u = (l_LB *)luaL_testudata(L, 1, WG_LB_MT);
  if (u == NULL) wg_argerr(L, fn, 1, "wagner.LB expected, got %s", luaL_typename(L, 1));
  if (u->closed) wg_argerr(L, fn, 1, "attempt to use a closed wagner.LB");
  return u;
}

static void lb_do_reset(lua_State *L, l_LB *u, double a0, double lam0, const char *fn) {
  wg_err err;
  if (wg_lb_reset(&u->p, &u->st, a0, lam0, &err) != WG_OK) wg_raise(L, fn, &err);
  wg_lb_static(&u->p, a0 + atan(lam0), &u->last, &err);
  u->last.alpha = a0;
}

static int l_new(lua_State *L) {
  const char *fn = "wagner.lb.new";
  wg_checknargs(L, 2, fn);
  wg_lb_params p;
  wg_lb_checkparams(L, 1, fn, "params", &p);
  double a0 = opt_finite(L, 2, fn, "alpha0", 0.0);
  l_LB *u = (l_LB *)lua_newuserdatauv(L, sizeof *u, 0);
  memset(u, 0, sizeof *u);
  u->closed = 1;
  luaL_setmetatable(L, WG_LB_MT);
  u->p = p;
  lb_do_reset(L, u, a0, 0.0, fn);
  u->closed = 0;
  return 1;
}

static int lb_reset(lua_State *L) {
  const char *fn = "LB:reset";
  l_LB *u = checklb(L, fn);
  wg_checknargs(L, 3, fn);
  double a0 = check_finite(L, 2, fn, "alpha0");
  double lam = opt_finite(L, 3, fn, "hdot_over_V", 0.0);
  lb_do_reset(L, u, a0, lam, fn);
  lua_settop(L, 1);
  return 1;
}

static int lb_step(lua_State *L) {
  const char *fn = "LB:step";
  l_LB *u = checklb(L, fn);
  wg_checknargs(L, 5, fn);
  double ds = check_finite(L, 2, fn, "ds");
  if (!(ds > 0)) return wg_argerr(L, fn, 2, "ds (semi-chords travelled) must be > 0, got %f", ds);
  double a = check_finite(L, 3, fn, "alpha");
  double q = opt_finite(L, 4, fn, "q", 0.0);
  double lam = opt_finite(L, 5, fn, "hdot_over_V", 0.0);
  wg_err err;
  if (wg_lb_step(&u->p, &u->st, ds, a, q, lam, &u->last, &err) != WG_OK)
    return wg_raise(L, fn, &err);
  lua_pushnumber(L, u->last.cl);
  lua_pushnumber(L, u->last.cm);
  lua_pushnumber(L, u->last.cn);
  lua_pushnumber(L, u->last.cc);
  lua_pushnumber(L, u->last.cd);
  return 5;
}

static int lb_state(lua_State *L) {
  l_LB *u = checklb(L, "LB:state");
  wg_checknargs(L, 1, "LB:state");
  push_out(L, &u->last);
  lua_pushnumber(L, u->st.s);
  lua_setfield(L, -2, "s");
  return 1;
}

static int lb_params(lua_State *L) {
  l_LB *u = checklb(L, "LB:params");
  wg_checknargs(L, 1, "LB:params");
  push_params(L, &u->p);
  return 1;
}

static int lb_close(lua_State *L) {
  l_LB *u = (l_LB *)luaL_checkudata(L, 1, WG_LB_MT);
  u->closed = 1; /* nothing malloc'd: safe any number of times */
  return 0;
}

static int lb_tostring(lua_State *L) {
  l_LB *u = (l_LB *)luaL_checkudata(L, 1, WG_LB_MT);
  if (u->closed)
    lua_pushstring(L, "wagner.LB (closed)");
  else
    lua_pushfstring(L, "wagner.LB (Leishman-Beddoes, M = %f) at s = %f: alpha %f deg, C_N %f, C_M %f",
                    u->p.mach, u->st.s, u->last.alpha * 180.0 / LB_PI, u->last.cn, u->last.cm);
  return 1;
}

void wg_open_lb(lua_State *L, int core) {
  core = lua_absindex(L, core);
  static const luaL_Reg methods[] = {{"reset", lb_reset}, {"step", lb_step},
                                     {"state", lb_state}, {"params", lb_params},
                                     {"close", lb_close}, {NULL, NULL}};
  luaL_newmetatable(L, WG_LB_MT);
  lua_pushcfunction(L, lb_close);
  lua_setfield(L, -2, "__gc");
  lua_pushcfunction(L, lb_close);
  lua_setfield(L, -2, "__close");
  lua_pushcfunction(L, lb_tostring);
  lua_setfield(L, -2, "__tostring");
  luaL_newlib(L, methods);
  lua_setfield(L, -2, "__index");
  lua_pop(L, 1);
  luaL_newmetatable(L, WG_LBLOOP_MT);
  lua_pushcfunction(L, loop_tostring);
  lua_setfield(L, -2, "__tostring");
  lua_pop(L, 1);
  static const luaL_Reg funcs[] = {{"naca0012", l_naca0012}, {"static", l_static},
                                   {"forced", l_forced},     {"new", l_new},
                                   {NULL, NULL}};
  luaL_newlib(L, funcs);
  lua_setfield(L, core, "lb");
}
