/* wagner.cont: continuation of equilibria and limit cycles (wagner/cont.h), and the
 * wagner.Branch type.
 *
 *   wagner.cont.equilibrium(sys, x [, {max_iter, tol}])  -> x          Newton on f(x) = 0
 *   wagner.cont.equilibria(sys, {param =, x0 =, ...})    -> Branch     equilibria, HB, LP
 *   wagner.cont.hopf(sys, {param =, near =, x =, omega =}) -> Hopf      a located Hopf point
 *   wagner.cont.lco(sys, start, {...})                    -> Branch     LCOs by shooting
 *   wagner.cont.switch(sys, branch, k, {...})             -> Branch     from a BP / PD point
 *   wagner.cont.branch_from(t)                            -> Branch     rebuild a saved branch
 * The Lua layer (lua/wagner/cont.lua) adds saving and loading, and the start from a
 * trajectory. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "l_system.h"
#include "l_util.h"
#include "wagner/cont.h"

#define WG_BRANCH_MT "wagner.Branch"
#define WG_PI 3.14159265358979323846

typedef struct l_Branch {
  wg_branch *core;
} l_Branch;

enum { BUV_NAMES = 1, BUV_COUNT = BUV_NAMES };

static l_Branch *newbranch(lua_State *L) {
  l_Branch *b = (l_Branch *)lua_newuserdatauv(L, sizeof *b, BUV_COUNT);
  b->core = NULL;
  luaL_setmetatable(L, WG_BRANCH_MT);
  return b;
}

static wg_branch *checkbranch(lua_State *L, int idx, const char *fn) {
  l_Branch *b = (l_Branch *)luaL_testudata(L, idx, WG_BRANCH_MT);
  if (b == NULL) wg_argerr(L, fn, idx, "wagner.Branch expected, got %s", luaL_typename(L, idx));
  if (b->core == NULL) wg_argerr(L, fn, idx, "attempt to use a closed (or empty) wagner.Branch");
  return b->core;
}

static int branch_gc(lua_State *L) {
  l_Branch *b = (l_Branch *)luaL_checkudata(L, 1, WG_BRANCH_MT);
  wg_branch_free(b->core);
  b->core = NULL;
  return 0;
}

/* {====================================================================== options */

typedef struct cont_progress {
  wg_progress p;
  char pname[WG_SYS_PNAME];
} cont_progress;

static void progress_cb(void *ud, long step, double p, double T) {
  cont_progress *ps = ud;
  wg_progress_show(&ps->p, "step %ld, %s = %.6g, T = %.6g", step, ps->pname, p, T);
}

static int param_index(lua_State *L, wg_system *s, int opt, const char *key, const char *fn,
                       int required) {
  if (lua_getfield(L, opt, key) == LUA_TNIL) {
    lua_pop(L, 1);
    if (required) wg_error(L, fn, "option '%s' (the continuation parameter) is required", key);
    return -1;
  }
  const char *name = lua_tostring(L, -1);
  int ip = name ? wg_system_param_index(s, name) : -1;
  if (ip < 0) {
    char list[400] = "";
    size_t used = 0;
    for (int i = 0; i < s->np && used + 40 < sizeof list; i++)
      used += (size_t)snprintf(list + used, sizeof list - used, "%s%s", i ? ", " : "", s->pname[i]);
    wg_error(L, fn, "the system has no parameter '%s' (parameters: %s)",
             name ? name : luaL_typename(L, -1), list);
  }
  lua_pop(L, 1);
  return ip;
}

/* The state named or numbered (1-based) by the value on top of the stack, 0-based. */
static int state_at(lua_State *L, int sysidx, const wg_system *s, const char *key,
                    const char *fn) {
  if (lua_type(L, -1) == LUA_TNUMBER) {
    lua_Integer i = lua_tointeger(L, -1);
    if (i < 1 || i > s->nx)
      wg_error(L, fn, "option '%s' must be a state in 1..%d, got %lld", key, s->nx, (long long)i);
    return (int)i - 1;
  }
  const char *name = lua_tostring(L, -1);
  int r = -1;
  wg_sysnames(L, sysidx);
  for (int i = 1; name && i <= (int)luaL_len(L, -1) && r < 0; i++) {
    lua_geti(L, -1, i);
    if (strcmp(lua_tostring(L, -1), name) == 0) r = i - 1;
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  if (r < 0) wg_error(L, fn, "option '%s': no state named '%s'", key, name ? name : "?");
  return r;
}

static const char *const cont_optnames[] = {
    "param", "pmin", "pmax", "ds", "dsmin", "dsmax", "dir", "max_steps", "natural",
    "max_iter", "tol", "kappa", "fac_min", "fac_max", "phase", "phase_integral",
    "jacobian", "segments", "method", "rtol", "atol", "nsamples", "mu_err_max", "amp_floor",
    "hold_after_reject", "detect", "uz",
    "progress", "x0", "eps", "T", "m", "r", "section", "value", "crossing", "tmax", NULL};

/* reads the options table at idx; the UZ list (if any) stays pushed (returns 1 then) */
static int read_cont_opts(lua_State *L, int idx, int sysidx, wg_system *s, wg_cont_opts *o,
                          int default_ip, const char *fn) {
  wg_cont_opts_default(o);
  wg_checkoptions(L, idx, fn, cont_optnames);
  int ip = lua_isnoneornil(L, idx) ? -1 : param_index(L, s, idx, "param", fn, default_ip < 0);
  o->ip = ip >= 0 ? ip : default_ip;
  if (lua_isnoneornil(L, idx)) return 0;
  o->pmin = wg_optnumber(L, idx, "pmin", o->pmin, fn);
  o->pmax = wg_optnumber(L, idx, "pmax", o->pmax, fn);
  o->ds = wg_optnumber(L, idx, "ds", o->ds, fn);
  o->dsmin = wg_optnumber(L, idx, "dsmin", o->dsmin, fn);
  o->dsmax = wg_optnumber(L, idx, "dsmax", o->dsmax, fn);
  o->dir = (int)wg_optinteger(L, idx, "dir", o->dir, fn);
  if (o->dir != 1 && o->dir != -1) wg_error(L, fn, "option 'dir' must be 1 or -1, got %d", o->dir);
  o->max_steps = (long)wg_optinteger(L, idx, "max_steps", o->max_steps, fn);
  o->natural = wg_optbool(L, idx, "natural", o->natural, fn);
  o->max_newton = (int)wg_optinteger(L, idx, "max_iter", o->max_newton, fn);
  o->newton_tol = wg_optnumber(L, idx, "tol", o->newton_tol, fn);
  o->kappa = wg_optnumber(L, idx, "kappa", o->kappa, fn);
  o->fac_min = wg_optnumber(L, idx, "fac_min", o->fac_min, fn);
  o->fac_max = wg_optnumber(L, idx, "fac_max", o->fac_max, fn);
  o->phase_integral = wg_optbool(L, idx, "phase_integral", o->phase_integral, fn);
  o->segments = (int)wg_optinteger(L, idx, "segments", o->segments, fn);
  o->rtol = wg_optnumber(L, idx, "rtol", o->rtol, fn);
  o->atol = wg_optnumber(L, idx, "atol", o->atol, fn);
  o->nsamples = (int)wg_optinteger(L, idx, "nsamples", o->nsamples, fn);
  o->mu_err_max = wg_optnumber(L, idx, "mu_err_max", o->mu_err_max, fn);
  o->amp_floor = wg_optnumber(L, idx, "amp_floor", o->amp_floor, fn);
  o->hold_after_reject = wg_optbool(L, idx, "hold_after_reject", o->hold_after_reject, fn);
  o->detect = wg_optbool(L, idx, "detect", o->detect, fn);
  if (lua_getfield(L, idx, "phase") != LUA_TNIL) o->phase_index = state_at(L, sysidx, s, "phase", fn);
  lua_pop(L, 1);
  if (lua_getfield(L, idx, "jacobian") != LUA_TNIL) {
    const char *j = lua_tostring(L, -1);
    if (j && strcmp(j, "variational") == 0) o->jac = WG_SHOOT_VARIATIONAL;
    else if (j && strcmp(j, "fd") == 0) o->jac = WG_SHOOT_FD;
    else if (j && strcmp(j, "broyden") == 0) o->jac = WG_SHOOT_BROYDEN;
    else wg_error(L, fn, "option 'jacobian' must be \"variational\", \"fd\" or \"broyden\", got %s", j ? j : "?");
  }
  lua_pop(L, 1);
  if (lua_getfield(L, idx, "method") != LUA_TNIL) {
    const char *m = lua_tostring(L, -1);
    int k = m ? wg_ode_method_from_name(m) : -1;
    if (k < 0) wg_error(L, fn, "unknown method '%s'", m ? m : "?");
    o->method = (wg_ode_method)k;
  }
  lua_pop(L, 1);
  if (lua_getfield(L, idx, "uz") != LUA_TNIL) {
    int n;
    double *v = wg_checknumbers(L, -1, "uz", &n, fn);
    lua_remove(L, -2);
    o->uz = v;
    o->nuz = n;
    return 1;
  }
  lua_pop(L, 1);
  return 0;
}

/* }====================================================================== */

/* {====================================================================== running */

static void name_branch(lua_State *L, int bidx, int sysidx) {
  wg_sysnames(L, sysidx);
  lua_setiuservalue(L, bidx, BUV_NAMES);
}

/* runs a continuation with the system bound; the branch userdata at bidx receives the result
 * (even a partial one); raises only when there is no branch at all */
typedef wg_status (*cont_fn)(lua_State *L, wg_system *s, const wg_cont_opts *o, void *ctx,
                             wg_branch **out, wg_err *err);

static void run_cont(lua_State *L, int sysidx, int bidx, wg_cont_opts *o, int want_progress,
                     cont_fn f, void *ctx, const char *fn) {
  wg_system *s = wg_checksystem(L, sysidx, fn);
  l_Branch *b = (l_Branch *)lua_touserdata(L, bidx);
  cont_progress ps;
  snprintf(ps.pname, sizeof ps.pname, "%s", o->ip >= 0 ? s->pname[o->ip] : "p");
  if (wg_progress_start(&ps.p, fn) && want_progress) {
    o->progress = progress_cb;
    o->progress_ud = &ps;
  }
  wg_err err;
  wg_err_clear(&err);
  wg_sysbind(L, sysidx, fn);
  wg_status st = f(L, s, o, ctx, &b->core, &err);
  wg_progress_end(&ps.p);
  st = wg_sysunbind_status(L, sysidx, st, &err, NULL);
  if (b->core == NULL) {
    if (st == WG_OK) wg_err_set(&err, WG_ENOMEM, "no branch was produced");
    wg_raise(L, fn, &err);
  }
  if (st != WG_OK && b->core->status == WG_OK) {
    b->core->status = st;
    snprintf(b->core->reason, sizeof b->core->reason, "%s", err.msg);
  }
  if (st == WG_EINTR) {
    lua_pushvalue(L, bidx);
    lua_setfield(L, LUA_REGISTRYINDEX, "wagner.cont.interrupted");
    wg_error(L, fn, "interrupted after %ld points (%s); the branch so far is in "
                    "wagner.cont.interrupted()", b->core->n, err.msg);
  }
  name_branch(L, bidx, sysidx);
}

static wg_status do_equilibria(lua_State *L, wg_system *s, const wg_cont_opts *o, void *ctx,
                               wg_branch **out, wg_err *err) {
  (void)L;
  return wg_cont_equilibria(s, (const double *)ctx, o, out, err);
}

typedef struct lco_start {
  const wg_hopf *h;
  double eps;
  const double *x0;
  double T0;
} lco_start;

static wg_status do_lco(lua_State *L, wg_system *s, const wg_cont_opts *o, void *ctx,
                        wg_branch **out, wg_err *err) {
  (void)L;
  const lco_start *st = ctx;
  if (st->h != NULL) return wg_cont_lco_from_hopf(s, st->h, st->eps, o, out, err);
  return wg_cont_lco(s, st->x0, st->T0, o, out, err);
}

/* An orbit start {x0 =, T =} at stack index idx: x0 (pushed userdata) and T0 > 0. */
static double *read_orbit(lua_State *L, int idx, wg_system *s, double *T0, const char *fn,
                          const char *what) {
  double *x0 = lua_newuserdatauv(L, sizeof(double) * (size_t)s->nx, 0);
  if (lua_getfield(L, idx, "x0") == LUA_TNIL) {
    wg_argerr(L, fn, idx, "%s", what);
  }
  wg_checkstate(L, -1, 1, s->nx, x0, fn, "x0");
  lua_pop(L, 1);
  *T0 = wg_optnumber(L, idx, "T", NAN, fn);
  if (!(*T0 > 0.0)) wg_argerr(L, fn, idx, "the orbit's period T must be > 0, got %g", *T0);
  return x0;
}

typedef struct inc_start {
  const double *x0;
  double T0;
  int m;
  wg_inc_opts io;
} inc_start;

static wg_status do_inc(lua_State *L, wg_system *s, const wg_cont_opts *o, void *ctx,
                        wg_branch **out, wg_err *err) {
  (void)L;
  inc_start *st = ctx;
  return wg_cont_inc(s, st->x0, st->T0, st->m, &st->io, o, out, err);
}

/* wagner.cont.inc(sys, {x0 =, T =}, {param =, m =, r =, ds =, natural =, ...}) -> Branch:
 * incremental numerical continuation (Dimitriadis 2008 Sec. III) from an orbit */
static int l_inc(lua_State *L) {
  const char *fn = "wagner.cont.inc";
  wg_system *s = wg_checksystem(L, 1, fn);
  luaL_checktype(L, 2, LUA_TTABLE);
  luaL_checktype(L, 3, LUA_TTABLE);
  wg_checknargs(L, 3, fn);
  inc_start st;
  memset(&st, 0, sizeof st);
  wg_inc_opts_default(&st.io);
  st.x0 = read_orbit(L, 2, s, &st.T0, fn, "the start is an orbit {x0 =, T =}");
  wg_cont_opts o;
  read_cont_opts(L, 3, 1, s, &o, -1, fn);
  st.m = (int)wg_optinteger(L, 3, "m", 200, fn);
  st.io.r = wg_optnumber(L, 3, "r", st.io.r, fn);
  st.io.mu_err_max = wg_optnumber(L, 3, "mu_err_max", st.io.mu_err_max, fn);
  int want_progress = wg_optbool(L, 3, "progress", 1, fn);
  newbranch(L);
  int bidx = lua_gettop(L);
  run_cont(L, 1, bidx, &o, want_progress, do_inc, &st, fn);
  lua_pushvalue(L, bidx);
  return 1;
}

/* wagner.cont.equilibrium(sys, x [, {max_iter =, tol =}]) -> x, iterations */
static int l_equilibrium(lua_State *L) {
  const char *fn = "wagner.cont.equilibrium";
  wg_system *s = wg_checksystem(L, 1, fn);
  static const char *const allowed[] = {"max_iter", "tol", NULL};
  wg_checkoptions(L, 3, fn, allowed);
  int max_iter = (int)wg_optinteger(L, 3, "max_iter", 50, fn);
  double tol = wg_optnumber(L, 3, "tol", 1e-12, fn);
  lua_settop(L, 3);
  wg_mat *X = wg_newmat(L, s->nx, 1, WG_REAL, fn);
  int res = lua_gettop(L);
  wg_checkstate(L, 2, 1, s->nx, WG_RE(X), fn, "x");
  int iters = 0;
  wg_err err;
  wg_sysbind(L, 1, fn);
  wg_status st = wg_equilibrium(s, WG_RE(X), max_iter, tol, &iters, &err);
  wg_sysunbind(L, 1);
  if (st != WG_OK) return wg_raise(L, fn, &err);
  lua_pushvalue(L, res);
  lua_pushinteger(L, iters);
  return 2;
}

/* wagner.cont.equilibria(sys, {param =, x0 =, pmin =, pmax =, ds =, ...}) -> Branch */
static int l_equilibria(lua_State *L) {
  const char *fn = "wagner.cont.equilibria";
  wg_system *s = wg_checksystem(L, 1, fn);
  luaL_checktype(L, 2, LUA_TTABLE);
  wg_checknargs(L, 2, fn);
  wg_cont_opts o;
  read_cont_opts(L, 2, 1, s, &o, -1, fn);
  double *x0 = lua_newuserdatauv(L, sizeof(double) * (size_t)s->nx, 0);
  if (lua_getfield(L, 2, "x0") != LUA_TNIL) wg_checkstate(L, -1, 1, s->nx, x0, fn, "x0");
  else memset(x0, 0, sizeof(double) * (size_t)s->nx);
  lua_pop(L, 1);
  int want_progress = wg_optbool(L, 2, "progress", 1, fn);
  newbranch(L);
  int bidx = lua_gettop(L);
  run_cont(L, 1, bidx, &o, want_progress, do_equilibria, x0, fn);
  lua_pushvalue(L, bidx);
  return 1;
}

typedef struct pmap_start {
  const double *x0;
  int k, dir;
  double c, tmax;
} pmap_start;

static wg_status do_pmap(lua_State *L, wg_system *s, const wg_cont_opts *o, void *ctx,
                         wg_branch **out, wg_err *err) {
  const pmap_start *ps = ctx;
  (void)L;
  return wg_cont_pmap(s, ps->x0, ps->k, ps->c, ps->dir, ps->tmax, o, out, err);
}

/* wagner.cont.pmap(sys, {param =, x0 =, section =, value = 0, crossing = 1, tmax = 100, ...}) */
static int l_pmap(lua_State *L) {
  const char *fn = "wagner.cont.pmap";
  wg_system *s = wg_checksystem(L, 1, fn);
  luaL_checktype(L, 2, LUA_TTABLE);
  wg_checknargs(L, 2, fn);
  wg_cont_opts o;
  read_cont_opts(L, 2, 1, s, &o, -1, fn);
  pmap_start ps;
  double *x0 = lua_newuserdatauv(L, sizeof(double) * (size_t)s->nx, 0);
  if (lua_getfield(L, 2, "x0") == LUA_TNIL) wg_error(L, fn, "option 'x0' (the guess) is required");
  wg_checkstate(L, -1, 1, s->nx, x0, fn, "x0");
  lua_pop(L, 1);
  if (lua_getfield(L, 2, "section") == LUA_TNIL)
    wg_error(L, fn, "option 'section' (the state of the section x_k = value) is required");
  ps.k = state_at(L, 1, s, "section", fn);
  lua_pop(L, 1);
  ps.x0 = x0;
  ps.c = wg_optnumber(L, 2, "value", 0.0, fn);
  ps.dir = (int)wg_optinteger(L, 2, "crossing", 1, fn);
  if (ps.dir != 1 && ps.dir != -1) wg_error(L, fn, "option 'crossing' must be 1 or -1, got %d", ps.dir);
  ps.tmax = wg_optnumber(L, 2, "tmax", 100.0, fn);
  if (!(ps.tmax > 0)) wg_error(L, fn, "option 'tmax' must be positive, got %g", ps.tmax);
  int want_progress = wg_optbool(L, 2, "progress", 1, fn);
  newbranch(L);
  int bidx = lua_gettop(L);
  run_cont(L, 1, bidx, &o, want_progress, do_pmap, &ps, fn);
  lua_pushvalue(L, bidx);
  return 1;
}

/* the Hopf point as a Lua table {param =, p =, omega =, period =, x =, vr =, vi =, l1 =} */
static void push_hopf(lua_State *L, const wg_hopf *h, const char *pname, const char *fn) {
  lua_createtable(L, 0, 8);
  lua_pushstring(L, pname);
  lua_setfield(L, -2, "param");
  lua_pushnumber(L, h->p);
  lua_setfield(L, -2, "p");
  lua_pushnumber(L, h->omega);
  lua_setfield(L, -2, "omega");
  lua_pushnumber(L, 2.0 * WG_PI / h->omega);
  lua_setfield(L, -2, "period");
  lua_pushnumber(L, h->l1);
  lua_setfield(L, -2, "l1");
  const double *v[3] = {h->x, h->vr, h->vi};
  const char *k[3] = {"x", "vr", "vi"};
  for (int j = 0; j < 3; j++) {
    wg_mat *X = wg_newmat(L, h->nx, 1, WG_REAL, fn);
    memcpy(WG_RE(X), v[j], sizeof(double) * (size_t)h->nx);
    lua_setfield(L, -2, k[j]);
  }
}

typedef struct hopf_box {
  wg_hopf *h;
} hopf_box;

static int hopf_box_gc(lua_State *L) {
  hopf_box *b = (hopf_box *)lua_touserdata(L, 1);
  wg_hopf_free(b->h);
  b->h = NULL;
  return 0;
}

static hopf_box *new_hopf_box(lua_State *L, int nx, const char *fn) {
  hopf_box *b = (hopf_box *)lua_newuserdatauv(L, sizeof *b, 0);
  b->h = NULL;
  luaL_setmetatable(L, "wagner.HopfBox");
  wg_err err;
  b->h = wg_hopf_new(nx, &err);
  if (b->h == NULL) wg_raise(L, fn, &err);
  return b;
}

/* wagner.cont.hopf(sys, {param =, near =, x =, omega =}) -> Hopf table */
static int l_hopf(lua_State *L) {
  const char *fn = "wagner.cont.hopf";
  wg_system *s = wg_checksystem(L, 1, fn);
  luaL_checktype(L, 2, LUA_TTABLE);
  wg_checknargs(L, 2, fn);
  static const char *const allowed[] = {"param", "near", "x", "omega", NULL};
  wg_checkoptions(L, 2, fn, allowed);
  int ip = param_index(L, s, 2, "param", fn, 1);
  double near = wg_optnumber(L, 2, "near", s->p[ip], fn);
  double omega = wg_optnumber(L, 2, "omega", 0.0, fn);
  double *x = lua_newuserdatauv(L, sizeof(double) * (size_t)s->nx, 0);
  if (lua_getfield(L, 2, "x") != LUA_TNIL) wg_checkstate(L, -1, 1, s->nx, x, fn, "x");
  else memset(x, 0, sizeof(double) * (size_t)s->nx);
  lua_pop(L, 1);
  hopf_box *hb = new_hopf_box(L, s->nx, fn);
  wg_err err;
  wg_sysbind(L, 1, fn);
  wg_status st = wg_hopf_locate(s, ip, x, near, omega, hb->h, &err);
  wg_sysunbind(L, 1);
  if (st != WG_OK) return wg_raise(L, fn, &err);
  push_hopf(L, hb->h, s->pname[ip], fn);
  return 1;
}

/* reads a Hopf table (from wagner.cont.hopf) at idx into a new wg_hopf (boxed, pushed) */
static wg_hopf *check_hopf_table(lua_State *L, int idx, wg_system *s, int *ip, const char *fn) {
  idx = lua_absindex(L, idx);
  hopf_box *hb = new_hopf_box(L, s->nx, fn);
  wg_hopf *h = hb->h;
  lua_getfield(L, idx, "param");
  const char *pn = lua_tostring(L, -1);
  *ip = pn ? wg_system_param_index(s, pn) : -1;
  if (*ip < 0) wg_error(L, fn, "the Hopf point's parameter '%s' is not a parameter of the system", pn ? pn : "?");
  lua_pop(L, 1);
  h->p = wg_optnumber(L, idx, "p", NAN, fn);
  h->omega = wg_optnumber(L, idx, "omega", NAN, fn);
  h->l1 = wg_optnumber(L, idx, "l1", NAN, fn);
  if (!isfinite(h->p) || !(h->omega > 0.0))
    wg_error(L, fn, "a Hopf point needs p and omega > 0 (from wagner.cont.hopf)");
  const char *k[3] = {"x", "vr", "vi"};
  double *v[3] = {h->x, h->vr, h->vi};
  for (int j = 0; j < 3; j++) {
    lua_getfield(L, idx, k[j]);
    if (lua_isnil(L, -1)) wg_error(L, fn, "the Hopf point has no field '%s'", k[j]);
    wg_checkstate(L, -1, 1, s->nx, v[j], fn, k[j]);
    lua_pop(L, 1);
  }
  return h;
}

/* The caller's segment starts start.segments at stack index idx (a wagner.Matrix m x nx, row j
 * the state at t_j = (j - 1) T / m, or a list of m states): a pushed row-major buffer (NULL,
 * nothing pushed, when the field is absent). *m gets the row count. */
static double *read_segment_starts(lua_State *L, int idx, int sysidx, wg_system *s, int *m,
                                   const char *fn) {
  idx = lua_absindex(L, idx);
  int nx = s->nx;
  *m = 0;
  if (lua_getfield(L, idx, "segments") == LUA_TNIL) {
    lua_pop(L, 1);
    return NULL;
  }
  int f = lua_gettop(L);
  wg_mat *A = wg_testmat(L, f);
  int rows;
  if (A) {
    if (A->kind != WG_REAL || A->n != nx || A->m < 1)
      wg_error(L, fn, "start.segments must be a real m x %d matrix (one segment start per row, "
                      "%d states), got a %dx%d%s matrix", nx, nx, A->m, A->n,
               A->kind == WG_REAL ? "" : " complex");
    rows = A->m;
  } else if (lua_istable(L, f)) {
    rows = (int)luaL_len(L, f);
    if (rows < 1) wg_error(L, fn, "start.segments must be an m x %d matrix or a list of m states, got an empty table", nx);
  } else {
    wg_error(L, fn, "start.segments must be an m x %d matrix or a list of m states, got %s", nx, luaL_typename(L, f));
    return NULL;
  }
  double *X = lua_newuserdatauv(L, sizeof(double) * (size_t)rows * (size_t)nx, 0);
  char what[64];
  for (int j = 0; j < rows; j++) {
    if (A) {
      for (int i = 0; i < nx; i++) {
        double v = WG_AT(A, j, i);
        if (!isfinite(v)) wg_error(L, fn, "start.segments[%d][%d] must be finite, got %g", j + 1, i + 1, v);
        X[(size_t)j * nx + i] = v;
      }
    } else {
      snprintf(what, sizeof what, "start.segments[%d]", j + 1);
      lua_geti(L, f, j + 1);
      wg_checkstate(L, -1, sysidx, nx, X + (size_t)j * nx, fn, what);
      lua_pop(L, 1);
    }
  }
  lua_remove(L, f);
  *m = rows;
  return X;
}

/* wagner.cont.lco(sys, start, opts): start = a Hopf table, or {x0 =, T = [, segments =]} */
/* The arguments of lco and lco_steps: the start into st, the options into o (what they read
 * stays pushed above index 3). */
static void read_lco_args(lua_State *L, lco_start *stp, wg_cont_opts *op, int *want_progress,
                          const char *fn) {
  wg_system *s = wg_checksystem(L, 1, fn);
  luaL_checktype(L, 2, LUA_TTABLE);
  if (!lua_isnoneornil(L, 3)) luaL_checktype(L, 3, LUA_TTABLE);
  wg_checknargs(L, 3, fn);
  lua_settop(L, 3);
  lco_start st;
  memset(&st, 0, sizeof st);
  int ip = -1;
  int is_hopf = lua_getfield(L, 2, "omega") != LUA_TNIL;
  lua_pop(L, 1);
  int nseg = 0;
  double *segs = NULL;
  if (is_hopf) {
    st.h = check_hopf_table(L, 2, s, &ip, fn);
    lua_getfield(L, 2, "segments");
    if (!lua_isnil(L, -1))
      (void)wg_error(L, fn, "start.segments (the segment starts) needs an orbit start {x0 =, T =, segments =}, not a Hopf point");
    lua_pop(L, 1);
  } else {
    segs = read_segment_starts(L, 2, 1, s, &nseg, fn);
    lua_getfield(L, 2, "x0");
    int has_x0 = !lua_isnil(L, -1);
    lua_pop(L, 1);
    if (segs && !has_x0) { /* x0 defaults to the first segment start */
      st.x0 = segs;
      st.T0 = wg_optnumber(L, 2, "T", NAN, fn);
      if (!(st.T0 > 0.0)) wg_argerr(L, fn, 2, "the orbit's period T must be > 0, got %g", st.T0);
    } else {
      st.x0 = read_orbit(L, 2, s, &st.T0, fn,
                         "a start is a Hopf point (wagner.cont.hopf) or an orbit {x0 =, T =}");
    }
    if (segs && has_x0)
      for (int i = 0; i < s->nx; i++)
        if (fabs(st.x0[i] - segs[i]) > 1e-12 * fmax(1.0, fabs(segs[i])))
          (void)wg_error(L, fn, "start.x0[%d] = %.17g differs from the first segment start "
                                 "start.segments[1][%d] = %.17g (x0 is the first segment start: "
                                 "give it once, or the same state)", i + 1, st.x0[i], i + 1, segs[i]);
  }
  wg_cont_opts o;
  read_cont_opts(L, 3, 1, s, &o, ip, fn);
  if (o.ip < 0) (void)wg_error(L, fn, "option 'param' (the continuation parameter) is required");
  if (segs) {
    int given = 0;
    if (!lua_isnoneornil(L, 3)) {
      given = lua_getfield(L, 3, "segments") != LUA_TNIL;
      lua_pop(L, 1);
    }
    if (!given) o.segments = nseg; /* the segments are the rows of start.segments */
    else if (o.segments != nseg)
      (void)wg_error(L, fn, "start.segments has %d segment starts (rows) but option segments = %d: "
                             "give one start per segment (or leave out option segments)", nseg, o.segments);
    o.segment_starts = segs;
    o.nsegment_starts = nseg;
  }
  st.eps = wg_optnumber(L, 3, "eps", 0.0, fn);
  *want_progress = wg_optbool(L, 3, "progress", 1, fn);
  *stp = st;
  *op = o;
}

static int l_lco(lua_State *L) {
  const char *fn = "wagner.cont.lco";
  lco_start st;
  wg_cont_opts o;
  int want_progress;
  read_lco_args(L, &st, &o, &want_progress, fn);
  newbranch(L);
  int bidx = lua_gettop(L);
  run_cont(L, 1, bidx, &o, want_progress, do_lco, &st, fn);
  lua_pushvalue(L, bidx);
  return 1;
}

/* {====================================================================== stepping */

/* wagner.cont.lco_steps(sys, start, opts) -> a ContSteps object (wg_cont_run): each call
 * steps once and returns the 0-based range [first, last) of the rows it added, or nothing at
 * the end. User values: the system, the Branch (which owns the rows from the start on). */
#define STEPS_MT "wagner.ContSteps"
enum { SUV_SYS = 1, SUV_BRANCH, SUV_COUNT = SUV_BRANCH };

typedef struct l_Steps {
  wg_cont_run *run;
  int nuz;
  double uz[]; /* the UZ values, read by the run at every step */
} l_Steps;

static int steps_gc(lua_State *L) {
  l_Steps *t = (l_Steps *)luaL_checkudata(L, 1, STEPS_MT);
  wg_cont_run_free(t->run); /* the branch belongs to the Branch userdata */
  t->run = NULL;
  return 0;
}

static int l_lco_steps(lua_State *L) {
  const char *fn = "wagner.cont.steps";
  lco_start st;
  wg_cont_opts o;
  int want_progress;
  read_lco_args(L, &st, &o, &want_progress, fn);
  (void)want_progress;
  wg_system *s = wg_checksystem(L, 1, fn);
  l_Steps *t = (l_Steps *)lua_newuserdatauv(L, sizeof *t + (size_t)o.nuz * sizeof(double),
                                            SUV_COUNT);
  int tidx = lua_gettop(L);
  t->run = NULL;
  t->nuz = o.nuz;
  for (int j = 0; j < o.nuz; j++) t->uz[j] = o.uz[j];
  o.uz = t->uz;
  luaL_setmetatable(L, STEPS_MT);
  lua_pushvalue(L, 1);
  lua_setiuservalue(L, tidx, SUV_SYS);
  l_Branch *lb = newbranch(L);
  int bidx = lua_gettop(L);
  lua_pushvalue(L, bidx);
  lua_setiuservalue(L, tidx, SUV_BRANCH);
  o.progress = NULL;
  wg_err err;
  wg_err_clear(&err);
  wg_sysbind(L, 1, fn);
  wg_status rc = wg_cont_lco_begin(s, st.h ? NULL : st.x0, st.T0, st.h, st.eps, &o, &t->run,
                                   &err);
  rc = wg_sysunbind_status(L, 1, rc, &err, NULL);
  if (rc != WG_OK) return wg_raise(L, fn, &err);
  lb->core = wg_cont_run_branch(t->run);
  wg_cont_run_disown(t->run);
  name_branch(L, bidx, 1);
  lua_pushvalue(L, tidx);
  return 1;
}

/* ContSteps:step() -> first, last (1-based rows added by the step) or nothing at the end */
static int steps_step(lua_State *L) {
  const char *fn = "wagner.cont.steps";
  l_Steps *t = (l_Steps *)luaL_checkudata(L, 1, STEPS_MT);
  if (t->run == NULL || wg_cont_run_done(t->run)) return 0;
  lua_getiuservalue(L, 1, SUV_BRANCH);
  l_Branch *lb = (l_Branch *)lua_touserdata(L, -1);
  if (lb->core != wg_cont_run_branch(t->run))
    return wg_error(L, fn, "the branch was closed while it was being stepped");
  lua_getiuservalue(L, 1, SUV_SYS);
  int sysidx = lua_gettop(L);
  wg_checksystem(L, sysidx, fn);
  long n0 = lb->core->n;
  wg_err err;
  wg_err_clear(&err);
  wg_sysbind(L, sysidx, fn);
  (void)wg_cont_run_step(t->run, &err);
  /* a failed callback raises its error here (the branch keeps what it has); Ctrl-C inside a
   * Lua vector field ends the loop with the branch interrupted, as an interrupt in C does */
  wg_status rs = wg_cont_run_done(t->run) ? lb->core->status : WG_OK;
  if (wg_sysunbind_status(L, sysidx, rs, &err, NULL) == WG_EINTR && lb->core->status != WG_EINTR) {
    lb->core->status = WG_EINTR;
    snprintf(lb->core->reason, sizeof lb->core->reason, "%s", err.msg);
  }
  long n1 = lb->core->n;
  if (n1 == n0 && wg_cont_run_done(t->run)) return 0;
  lua_pushinteger(L, (lua_Integer)n0 + 1);
  lua_pushinteger(L, (lua_Integer)n1);
  return 2;
}

static int steps_done(lua_State *L) {
  l_Steps *t = (l_Steps *)luaL_checkudata(L, 1, STEPS_MT);
  lua_pushboolean(L, t->run == NULL || wg_cont_run_done(t->run));
  return 1;
}

static int steps_branch(lua_State *L) {
  luaL_checkudata(L, 1, STEPS_MT);
  lua_getiuservalue(L, 1, SUV_BRANCH);
  return 1;
}

/* }====================================================================== */

/* wagner.cont.switch(sys, branch, point [, opts]) -> Branch: the branch that emanates from a
 * BP or PD point (1-based index, negative from the end) of an LCO branch
 * (wg_cont_lco_switch); opts as for lco (param defaults to the branch's; ds: the distance of
 * the first point from the branch point; dir = -1: the other half-branch) */
typedef struct switch_start {
  const wg_branch *b;
  long k;
} switch_start;

static wg_status do_switch(lua_State *L, wg_system *s, const wg_cont_opts *o, void *ctx,
                           wg_branch **out, wg_err *err) {
  (void)L;
  const switch_start *st = ctx;
  return wg_cont_lco_switch(s, st->b, st->k, o, out, err);
}

static int l_switch(lua_State *L) {
  const char *fn = "wagner.cont.switch";
  wg_system *s = wg_checksystem(L, 1, fn);
  const wg_branch *br = checkbranch(L, 2, fn);
  lua_Integer k = luaL_checkinteger(L, 3);
  if (!lua_isnoneornil(L, 4)) luaL_checktype(L, 4, LUA_TTABLE);
  wg_checknargs(L, 4, fn);
  lua_settop(L, 4);
  if (k < 0) k += br->n + 1;
  if (k < 1 || k > br->n) return wg_argerr(L, fn, 3, "point must be in 1..%ld, got %lld", br->n, (long long)k);
  int ip = wg_system_param_index(s, br->param);
  if (ip < 0) return wg_error(L, fn, "the branch's parameter '%s' is not a parameter of the system", br->param);
  wg_cont_opts o;
  read_cont_opts(L, 4, 1, s, &o, ip, fn);
  int want_progress = lua_isnoneornil(L, 4) ? 1 : wg_optbool(L, 4, "progress", 1, fn);
  switch_start st = {br, (long)k - 1};
  newbranch(L);
  int bidx = lua_gettop(L);
  run_cont(L, 1, bidx, &o, want_progress, do_switch, &st, fn);
  lua_pushvalue(L, bidx);
  return 1;
}

/* }====================================================================== */

/* {====================================================================== Branch methods */

static int branch_len(lua_State *L) {
  lua_pushinteger(L, (lua_Integer)checkbranch(L, 1, "Branch:__len")->n);
  return 1;
}

static void push_names(lua_State *L, int bidx) { lua_getiuservalue(L, bidx, BUV_NAMES); }


#define POINT_MT "wagner.BranchPoint"

/* A point's old field names: iters (now iterations), read with a deprecation warning. */
static int point_index(lua_State *L) {
  const char *key = lua_tostring(L, 2);
  if (key && strcmp(key, "iters") == 0) {
    wg_deprecated(L, "Branch:point", "iters", "iterations");
    lua_getfield(L, 1, "iterations");
    return 1;
  }
  return 0;
}

/* the point k (0-based) as a Lua table */
static void push_point(lua_State *L, const wg_branch *b, long k, int bidx, const char *fn) {
  int nx = b->nx;
  push_names(L, bidx);
  int names = lua_istable(L, -1) ? lua_gettop(L) : 0;
  lua_createtable(L, 0, 16);
  lua_pushinteger(L, k + 1);
  lua_setfield(L, -2, "index");
  lua_pushnumber(L, b->p[k]);
  lua_setfield(L, -2, "p");
  lua_pushnumber(L, b->p[k]);
  lua_setfield(L, -2, b->param);
  lua_pushnumber(L, b->T[k]);
  lua_setfield(L, -2, "T");
  lua_pushnumber(L, b->T[k] > 0.0 ? 1.0 / b->T[k] : 0.0);
  lua_setfield(L, -2, "freq");
  lua_pushnumber(L, b->T[k] > 0.0 ? 2.0 * WG_PI / b->T[k] : 0.0);
  lua_setfield(L, -2, "omega");
  wg_mat *X = wg_newmat(L, nx, 1, WG_REAL, fn);
  memcpy(WG_RE(X), b->x + k * nx, sizeof(double) * (size_t)nx);
  lua_setfield(L, -2, "x");
  double *tmp = lua_newuserdatauv(L, sizeof(double) * 2 * (size_t)nx, 0);
  int tmpi = lua_gettop(L);
  wg_push_perstate(L, b->xmax + k * nx, nx, names);
  lua_setfield(L, -3, "max");
  wg_push_perstate(L, b->xmin + k * nx, nx, names);
  lua_setfield(L, -3, "min");
  for (int i = 0; i < nx; i++) {
    tmp[i] = 0.5 * (b->xmax[k * nx + i] - b->xmin[k * nx + i]);
    tmp[nx + i] = fmax(fabs(b->xmax[k * nx + i]), fabs(b->xmin[k * nx + i]));
  }
  wg_push_perstate(L, tmp, nx, names);
  lua_setfield(L, -3, "amp");
  wg_push_perstate(L, tmp + nx, nx, names);
  lua_setfield(L, -3, "absmax");
  lua_remove(L, tmpi);
  lua_createtable(L, nx, 0);
  for (int i = 0; i < nx; i++) {
    wg_pushcomplex(L, b->mu[k * nx + i]);
    lua_rawseti(L, -2, i + 1);
  }
  lua_setfield(L, -2, b->kind == WG_BRANCH_LCO ? "multipliers" : "eigenvalues");
  lua_pushnumber(L, b->mu_err[k]);
  lua_setfield(L, -2, "mu_err");
  if (b->stable[k] < 0) lua_pushstring(L, "undecided");
  else lua_pushboolean(L, b->stable[k]);
  lua_setfield(L, -2, "stable");
  lua_pushinteger(L, b->iters[k]);
  lua_setfield(L, -2, "iterations");
  luaL_setmetatable(L, POINT_MT); /* pt.iters: the old name of pt.iterations */
  lua_pushnumber(L, b->ds[k]);
  lua_setfield(L, -2, "ds");
  lua_pushstring(L, wg_label_name((wg_label)b->label[k]));
  lua_setfield(L, -2, "label");
  if (names) lua_remove(L, names);
  else lua_remove(L, -2);
}

static int branch_point(lua_State *L) {
  const char *fn = "Branch:point";
  wg_branch *b = checkbranch(L, 1, fn);
  lua_Integer k = luaL_checkinteger(L, 2);
  if (k < 0) k += b->n + 1;
  if (k < 1 || k > b->n) return wg_argerr(L, fn, 2, "point must be in 1..%ld, got %lld", b->n, (long long)k);
  push_point(L, b, k - 1, 1, fn);
  return 1;
}

static int branch_points(lua_State *L) {
  const char *fn = "Branch:points";
  wg_branch *b = checkbranch(L, 1, fn);
  lua_createtable(L, (int)b->n, 0);
  for (long k = 0; k < b->n; k++) {
    push_point(L, b, k, 1, fn);
    lua_rawseti(L, -2, k + 1);
  }
  return 1;
}

/* Branch:special() -> the labelled points */
static int branch_special(lua_State *L) {
  const char *fn = "Branch:special";
  wg_branch *b = checkbranch(L, 1, fn);
  lua_newtable(L);
  int c = 0;
  for (long k = 0; k < b->n; k++)
    if (b->label[k] != WG_LB_NONE) {
      push_point(L, b, k, 1, fn);
      lua_rawseti(L, -2, ++c);
    }
  return 1;
}

/* Branch:column(name) -> list: "p" (or the parameter's name), "T", "freq", "stable", "iters",
 * "ds", "label", "mu_err", or a state name / number for its half peak-to-peak amplitude */
static int branch_column(lua_State *L) {
  const char *fn = "Branch:column";
  wg_branch *b = checkbranch(L, 1, fn);
  int nx = b->nx;
  int si = -1;
  const char *name = NULL;
  if (lua_type(L, 2) == LUA_TNUMBER) {
    lua_Integer i = lua_tointeger(L, 2);
    if (i < 1 || i > nx) return wg_argerr(L, fn, 2, "state number must be in 1..%d", nx);
    si = (int)i - 1;
  } else {
    name = luaL_checkstring(L, 2);
    push_names(L, 1);
    for (int i = 1; lua_istable(L, -1) && i <= (int)luaL_len(L, -1) && si < 0; i++) {
      lua_geti(L, -1, i);
      if (strcmp(lua_tostring(L, -1), name) == 0) si = i - 1;
      lua_pop(L, 1);
    }
    lua_pop(L, 1);
  }
  lua_createtable(L, (int)b->n, 0);
  for (long k = 0; k < b->n; k++) {
    if (si >= 0) lua_pushnumber(L, 0.5 * (b->xmax[k * nx + si] - b->xmin[k * nx + si]));
    else if (strcmp(name, "p") == 0 || strcmp(name, b->param) == 0) lua_pushnumber(L, b->p[k]);
    else if (strcmp(name, "T") == 0) lua_pushnumber(L, b->T[k]);
    else if (strcmp(name, "freq") == 0) lua_pushnumber(L, b->T[k] > 0 ? 1.0 / b->T[k] : 0.0);
    else if (strcmp(name, "omega") == 0) lua_pushnumber(L, b->T[k] > 0 ? 2 * WG_PI / b->T[k] : 0.0);
    else if (strcmp(name, "stable") == 0) {
      if (b->stable[k] < 0) lua_pushstring(L, "undecided");
      else lua_pushboolean(L, b->stable[k]);
    }
    else if (strcmp(name, "iterations") == 0 || strcmp(name, "iters") == 0)
      lua_pushinteger(L, b->iters[k]);
    else if (strcmp(name, "ds") == 0) lua_pushnumber(L, b->ds[k]);
    else if (strcmp(name, "mu_err") == 0) lua_pushnumber(L, b->mu_err[k]);
    else if (strcmp(name, "label") == 0) lua_pushstring(L, wg_label_name((wg_label)b->label[k]));
    else return wg_argerr(L, fn, 2, "no column '%s' (p, %s, T, freq, omega, stable, iterations, ds, mu_err, label, or a state)", name, b->param);
    lua_rawseti(L, -2, k + 1);
  }
  return 1;
}

static int branch_info(lua_State *L) {
  wg_branch *b = checkbranch(L, 1, "Branch:info");
  lua_createtable(L, 0, 10);
  lua_pushstring(L, b->kind == WG_BRANCH_LCO ? "lco" : "equilibria");
  lua_setfield(L, -2, "kind");
  lua_pushstring(L, b->param);
  lua_setfield(L, -2, "param");
  lua_pushinteger(L, b->nx);
  lua_setfield(L, -2, "nx");
  lua_pushinteger(L, (lua_Integer)b->n);
  lua_setfield(L, -2, "points");
  const struct { const char *k; long v; } f[] = {{"steps", b->steps}, {"rejected", b->rejected},
      {"newton_iterations", b->newton_iterations}, {"rhs_evals", b->rhs_evals}, {"flows", b->flows}};
  for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
    lua_pushinteger(L, f[i].v);
    lua_setfield(L, -2, f[i].k);
  }
  lua_pushstring(L, b->status == WG_OK ? "ok" : b->status == WG_EINTR ? "interrupted" : "stopped");
  lua_setfield(L, -2, "status");
  lua_pushstring(L, b->reason);
  lua_setfield(L, -2, "reason");
  return 1;
}

static int branch_names(lua_State *L) {
  checkbranch(L, 1, "Branch:names");
  lua_newtable(L);
  push_names(L, 1);
  for (int i = 1; lua_istable(L, -1) && i <= (int)luaL_len(L, -1); i++) {
    lua_geti(L, -1, i);
    lua_rawseti(L, -3, i);
  }
  lua_pop(L, 1);
  return 1;
}

static int branch_tostring(lua_State *L) {
  l_Branch *u = (l_Branch *)luaL_checkudata(L, 1, WG_BRANCH_MT);
  if (u->core == NULL) {
    lua_pushstring(L, "wagner.Branch (closed)");
    return 1;
  }
  wg_branch *b = u->core;
  long nsp = 0;
  for (long k = 0; k < b->n; k++) nsp += b->label[k] != WG_LB_NONE;
  lua_pushfstring(L, "wagner.Branch of %s in %s: %d points, %d special; %d steps, %d Newton "
                     "iterations%s%s", b->kind == WG_BRANCH_LCO ? "limit cycles" : "equilibria",
                  b->param, (int)b->n, (int)nsp, (int)b->steps, (int)b->newton_iterations,
                  b->reason[0] ? "; " : "", b->reason);
  return 1;
}

/* wagner.cont.branch_from{kind =, param =, nx =, points = {{p =, T =, x = {..}, max = {..},
 *   min = {..}, mu = {{re, im}, ...}, mu_err =, stable =, iters =, ds =, label =}, ...},
 *   names = {...}} -> Branch (the inverse of the Lua layer's Branch:json) */
/* the most states a branch file may declare (far above any system; a bound on what is sized
 * from the file) */
#define WG_BRANCH_MAXNX 100000

static int l_branch_from(lua_State *L) {
  const char *fn = "wagner.cont.branch_from";
  luaL_checktype(L, 1, LUA_TTABLE);
  lua_getfield(L, 1, "kind");
  const char *kind = lua_tostring(L, -1);
  wg_branch_kind bk = kind && strcmp(kind, "equilibria") == 0 ? WG_BRANCH_EQ : WG_BRANCH_LCO;
  lua_pop(L, 1);
  lua_Integer nxl = wg_optinteger(L, 1, "nx", 0, fn);
  /* a bound before anything is sized from it (a file's nx = 22147483648 asked for 16 GB) */
  if (nxl < 1 || nxl > WG_BRANCH_MAXNX)
    return wg_error(L, fn, "field 'nx' must be in [1, %d], got %lld", WG_BRANCH_MAXNX, (long long)nxl);
  int nx = (int)nxl;
  lua_getfield(L, 1, "param");
  const char *param = lua_tostring(L, -1);
  if (param == NULL) return wg_error(L, fn, "field 'param' is required");
  lua_pop(L, 1);
  if (lua_getfield(L, 1, "points") != LUA_TTABLE) return wg_error(L, fn, "field 'points' must be a list");
  int pts = lua_gettop(L);
  long n = (long)luaL_len(L, pts);
  double *buf = lua_newuserdatauv(L, sizeof(double) * (size_t)(3 * nx), 0);
  double complex *mu = lua_newuserdatauv(L, sizeof(double complex) * (size_t)nx, 0);
  /* check everything first (raising is fine: nothing held yet) */
  for (long k = 1; k <= n; k++) {
    lua_geti(L, pts, k);
    int t = lua_gettop(L);
    if (!lua_istable(L, t)) return wg_error(L, fn, "points[%ld] must be a table", k);
    static const char *const arr[3] = {"x", "max", "min"};
    for (int a = 0; a < 3; a++) {
      lua_getfield(L, t, arr[a]);
      if (!lua_istable(L, -1) || (int)luaL_len(L, -1) != nx)
        return wg_error(L, fn, "points[%ld].%s must list %d numbers", k, arr[a], nx);
      for (int i = 1; i <= nx; i++) {
        if (lua_geti(L, -1, i) != LUA_TNUMBER)
          return wg_error(L, fn, "points[%ld].%s[%d] must be a number, got %s", k, arr[a], i,
                          luaL_typename(L, -1));
        lua_pop(L, 1);
      }
      lua_pop(L, 1);
    }
    if (lua_getfield(L, t, "mu") == LUA_TTABLE) { /* multipliers: pairs {re, im} */
      for (int i = 1; i <= nx && i <= (int)luaL_len(L, -1); i++) {
        int ok = lua_geti(L, -1, i) == LUA_TTABLE && lua_geti(L, -1, 1) == LUA_TNUMBER &&
                 lua_geti(L, -2, 2) == LUA_TNUMBER;
        if (!ok)
          return wg_error(L, fn, "points[%ld].mu[%d] must be a pair {re, im} of numbers", k, i);
        lua_pop(L, 3);
      }
    }
    lua_settop(L, t - 1);
  }
  l_Branch *ub = newbranch(L);
  int bidx = lua_gettop(L);
  wg_err err;
  ub->core = wg_branch_new(bk, nx, param, &err);
  if (ub->core == NULL) return wg_raise(L, fn, &err);
  for (long k = 1; k <= n; k++) {
    lua_geti(L, pts, k);
    int t = lua_gettop(L);
    static const char *const arr[3] = {"x", "max", "min"};
    for (int a = 0; a < 3; a++) {
      lua_getfield(L, t, arr[a]);
      for (int i = 0; i < nx; i++) {
        lua_geti(L, -1, i + 1);
        buf[a * nx + i] = lua_tonumber(L, -1);
        lua_pop(L, 1);
      }
      lua_pop(L, 1);
    }
    for (int i = 0; i < nx; i++) mu[i] = 0.0;
    if (lua_getfield(L, t, "mu") == LUA_TTABLE)
      for (int i = 0; i < nx && i < (int)luaL_len(L, -1); i++) {
        lua_geti(L, -1, i + 1);
        lua_geti(L, -1, 1);
        lua_geti(L, -2, 2);
        mu[i] = lua_tonumber(L, -2) + I * lua_tonumber(L, -1);
        lua_pop(L, 3);
      }
    lua_pop(L, 1);
    double p = wg_optnumber(L, t, "p", NAN, fn), T = wg_optnumber(L, t, "T", 0.0, fn);
    double mu_err = wg_optnumber(L, t, "mu_err", NAN, fn), ds = wg_optnumber(L, t, "ds", 0.0, fn);
    double tp = wg_optnumber(L, t, "tangent_p", 0.0, fn);
    int iters = (int)wg_optinteger(L, t, "iters", 0, fn);
    int stable = -1;
    lua_getfield(L, t, "stable");
    if (lua_isboolean(L, -1)) stable = lua_toboolean(L, -1);
    lua_pop(L, 1);
    wg_label lb = WG_LB_NONE;
    lua_getfield(L, t, "label");
    const char *ls = lua_tostring(L, -1);
    for (int q = 0; ls && q < WG_LB_COUNT; q++)
      if (strcmp(ls, wg_label_name((wg_label)q)) == 0) lb = (wg_label)q;
    lua_pop(L, 1);
    if (wg_branch_push(ub->core, p, T, buf, buf + nx, buf + 2 * nx, mu, mu_err, stable, iters, ds,
                       tp, lb, &err) < 0)
      return wg_raise(L, fn, &err);
    lua_settop(L, t - 1);
  }
  if (lua_getfield(L, 1, "names") == LUA_TTABLE) lua_setiuservalue(L, bidx, BUV_NAMES);
  else lua_pop(L, 1);
  lua_pushvalue(L, bidx);
  return 1;
}

/* Branch:raw() -> the plain-table form used by Branch:json and wagner.cont.branch_from */
static int branch_raw(lua_State *L) {
  const char *fn = "Branch:raw";
  wg_branch *b = checkbranch(L, 1, fn);
  int nx = b->nx;
  lua_createtable(L, 0, 8);
  lua_pushstring(L, b->kind == WG_BRANCH_LCO ? "lco" : "equilibria");
  lua_setfield(L, -2, "kind");
  lua_pushstring(L, b->param);
  lua_setfield(L, -2, "param");
  lua_pushinteger(L, nx);
  lua_setfield(L, -2, "nx");
  branch_names(L);
  lua_setfield(L, -2, "names");
  lua_createtable(L, (int)b->n, 0);
  for (long k = 0; k < b->n; k++) {
    lua_createtable(L, 0, 12);
    const double *arr[3] = {b->x + k * nx, b->xmax + k * nx, b->xmin + k * nx};
    const char *an[3] = {"x", "max", "min"};
    for (int a = 0; a < 3; a++) {
      lua_createtable(L, nx, 0);
      for (int i = 0; i < nx; i++) {
        lua_pushnumber(L, arr[a][i]);
        lua_rawseti(L, -2, i + 1);
      }
      lua_setfield(L, -2, an[a]);
    }
    lua_createtable(L, nx, 0);
    for (int i = 0; i < nx; i++) {
      lua_createtable(L, 2, 0);
      lua_pushnumber(L, creal(b->mu[k * nx + i]));
      lua_rawseti(L, -2, 1);
      lua_pushnumber(L, cimag(b->mu[k * nx + i]));
      lua_rawseti(L, -2, 2);
      lua_rawseti(L, -2, i + 1);
    }
    lua_setfield(L, -2, "mu");
    const struct { const char *k; double v; } f[] = {{"p", b->p[k]}, {"T", b->T[k]},
        {"mu_err", b->mu_err[k]}, {"ds", b->ds[k]}, {"tangent_p", b->tangent_p[k]}};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
      if (isfinite(f[i].v)) {
        lua_pushnumber(L, f[i].v);
        lua_setfield(L, -2, f[i].k);
      }
    }
    lua_pushinteger(L, b->iters[k]);
    lua_setfield(L, -2, "iters");
    if (b->stable[k] >= 0) {
      lua_pushboolean(L, b->stable[k]);
      lua_setfield(L, -2, "stable");
    }
    lua_pushstring(L, wg_label_name((wg_label)b->label[k]));
    lua_setfield(L, -2, "label");
    lua_rawseti(L, -2, k + 1);
  }
  lua_setfield(L, -2, "points");
  return 1;
}

static int cont_interrupted(lua_State *L) {
  lua_getfield(L, LUA_REGISTRYINDEX, "wagner.cont.interrupted");
  return 1;
}

/* }====================================================================== */

static const luaL_Reg branch_methods[] = {
    {"point", branch_point},   {"points", branch_points}, {"special", branch_special},
    {"column", branch_column}, {"info", branch_info},     {"names", branch_names},
    {"raw", branch_raw},       {"close", branch_gc},      {NULL, NULL}};

static const luaL_Reg steps_methods[] = {
    {"step", steps_step}, {"done", steps_done}, {"branch", steps_branch},
    {"close", steps_gc},  {NULL, NULL}};

static const luaL_Reg cont_funcs[] = {
    {"equilibrium", l_equilibrium}, {"equilibria", l_equilibria}, {"hopf", l_hopf},
    {"lco", l_lco},                 {"inc", l_inc},                 {"branch_from", l_branch_from},
    {"switch", l_switch},              {"pmap", l_pmap},             {"lco_steps", l_lco_steps},
    {"interrupted", cont_interrupted}, {NULL, NULL}};


void wg_open_cont(lua_State *L, int core) {
  core = lua_absindex(L, core);
  luaL_newmetatable(L, WG_BRANCH_MT);
  lua_pushcfunction(L, branch_gc);
  lua_setfield(L, -2, "__gc");
  lua_pushcfunction(L, branch_gc);
  lua_setfield(L, -2, "__close");
  lua_pushcfunction(L, branch_len);
  lua_setfield(L, -2, "__len");
  lua_pushcfunction(L, branch_tostring);
  lua_setfield(L, -2, "__tostring");
  lua_newtable(L);
  luaL_setfuncs(L, branch_methods, 0);
  lua_pushvalue(L, -1);
  lua_setfield(L, -3, "__index");
  lua_setfield(L, core, "Branch");
  lua_pop(L, 1);
  luaL_newmetatable(L, POINT_MT);
  lua_pushcfunction(L, point_index);
  lua_setfield(L, -2, "__index");
  lua_pop(L, 1);
  luaL_newmetatable(L, STEPS_MT);
  lua_pushcfunction(L, steps_gc);
  lua_setfield(L, -2, "__gc");
  lua_pushcfunction(L, steps_gc);
  lua_setfield(L, -2, "__close");
  lua_newtable(L);
  luaL_setfuncs(L, steps_methods, 0);
  lua_setfield(L, -2, "__index");
  lua_pop(L, 1);
  luaL_newmetatable(L, "wagner.HopfBox");
  lua_pushcfunction(L, hopf_box_gc);
  lua_setfield(L, -2, "__gc");
  lua_pop(L, 1);
  lua_newtable(L);
  luaL_setfuncs(L, cont_funcs, 0);
  lua_setfield(L, core, "cont");
}
