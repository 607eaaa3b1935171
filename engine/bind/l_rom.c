/* The Lua face of wagner/rom.h: load solvers (wagner.Loads), recursive RBF networks
 * (wagner.NARX), the section structure on aerodynamic time and the Eq. (10) coupling.
 * Registered as core.rom; lua/wagner/rom.lua builds the workflow on top. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "l_model.h"
#include "l_rbf.h"
#include "l_system.h"
#include "l_util.h"
#include "wagner/couple.h"
#include "wagner/lb.h"
#include "wagner/ode.h"
#include "wagner/rom.h"

#define WG_LOADS_MT "wagner.Loads"
#define WG_NARX_MT "wagner.NARX"

/* {====================================================================== NARX */

typedef struct l_NARX {
  wg_narx *core;
} l_NARX;

static int narx_gc(lua_State *L) {
  l_NARX *u = (l_NARX *)luaL_checkudata(L, 1, WG_NARX_MT);
  wg_narx_free(u->core);
  u->core = NULL;
  return 0;
}

static wg_narx *checknarx(lua_State *L, int idx, const char *fn) {
  l_NARX *u = (l_NARX *)luaL_testudata(L, idx, WG_NARX_MT);
  if (u == NULL) wg_argerr(L, fn, idx, "wagner.NARX expected, got %s", luaL_typename(L, idx));
  if (u->core == NULL) wg_argerr(L, fn, idx, "attempt to use a closed wagner.NARX");
  return u->core;
}

static l_NARX *newnarx(lua_State *L) {
  l_NARX *u = (l_NARX *)lua_newuserdatauv(L, sizeof *u, 0);
  u->core = NULL;
  luaL_setmetatable(L, WG_NARX_MT);
  return u;
}

/* the network options of an options table at idx (the NARX keys are read by the caller) */
static void read_rbf_opts(lua_State *L, int idx, wg_rbf_opts *o, const char *fn) {
  int given;
  wg_rbf_read_opts(L, idx, fn, o, &given);
  o->ncentres = (int)wg_optinteger(L, idx, "centres", 0, fn);
}

/* rom.narx_train(records, opts): records = { {u = Matrix, y = Matrix}, ... } */
static int l_narx_train(lua_State *L) {
  const char *fn = "wagner.rom.narx_train";
  wg_checknargs(L, 2, fn);
  luaL_checktype(L, 1, LUA_TTABLE);
  luaL_checktype(L, 2, LUA_TTABLE);
  static const char *const allowed[] = {"m", "n", "ds", "linear", "rates", "method", "sigma_scale", "centres", "sigma",
                                        "lambda", "rcond", "bias", "normalize", "seed",
                                        "max_iter", NULL};
  wg_checkoptions(L, 2, fn, allowed);
  int nrec = (int)luaL_len(L, 1);
  if (nrec < 1) return wg_argerr(L, fn, 1, "no training records (an empty list)");
  const wg_mat **U = lua_newuserdatauv(L, sizeof(wg_mat *) * 2 * (size_t)nrec, 0);
  const wg_mat **Y = U + nrec;
  for (int r = 0; r < nrec; r++) {
    if (lua_geti(L, 1, r + 1) != LUA_TTABLE)
      return wg_argerr(L, fn, 1, "record %d must be a table {u = Matrix, y = Matrix}, got %s", r + 1,
                       luaL_typename(L, -1));
    lua_getfield(L, -1, "u");
    U[r] = wg_testmat(L, -1);
    lua_getfield(L, -2, "y");
    Y[r] = wg_testmat(L, -1);
    if (U[r] == NULL || Y[r] == NULL)
      return wg_argerr(L, fn, 1, "record %d needs matrices u (samples x inputs) and y (samples x outputs)",
                       r + 1);
    lua_pop(L, 3); /* the record stays referenced by argument 1 */
  }
  if (lua_getfield(L, 2, "m") == LUA_TNIL) return wg_argerr(L, fn, 2, "option 'm' (input delay order) is required");
  lua_pop(L, 1);
  if (lua_getfield(L, 2, "n") == LUA_TNIL) return wg_argerr(L, fn, 2, "option 'n' (output delay order) is required");
  lua_pop(L, 1);
  if (lua_getfield(L, 2, "ds") == LUA_TNIL) return wg_argerr(L, fn, 2, "option 'ds' (time step) is required");
  lua_pop(L, 1);
  int m = (int)wg_optinteger(L, 2, "m", 0, fn), n = (int)wg_optinteger(L, 2, "n", 0, fn);
  double ds = wg_optnumber(L, 2, "ds", 0.0, fn);
  int linear = wg_optbool(L, 2, "linear", 1, fn), rates = wg_optbool(L, 2, "rates", 0, fn);
  wg_rbf_opts o;
  read_rbf_opts(L, 2, &o, fn);
  l_NARX *u = newnarx(L);
  wg_err err;
  if (wg_narx_train(&u->core, nrec, U, Y, m, n, ds, linear, rates, &o, &err) != WG_OK)
    return wg_raise(L, fn, &err);
  return 1;
}

static int l_narx_predict(lua_State *L) {
  const char *fn = "NARX:predict";
  wg_narx *r = checknarx(L, 1, fn);
  wg_checknargs(L, 4, fn);
  wg_mat *U = wg_checkmat(L, 2, fn), *Y0 = wg_checkmat(L, 3, fn);
  int onestep = 0;
  if (!lua_isnoneornil(L, 4)) {
    luaL_checktype(L, 4, LUA_TTABLE);
    static const char *const allowed[] = {"onestep", NULL};
    wg_checkoptions(L, 4, fn, allowed);
    onestep = wg_optbool(L, 4, "onestep", 0, fn);
  }
  wg_narx_info in;
  wg_narx_get_info(r, &in);
  wg_mat *Yp = wg_newmat(L, U->m, in.ny, WG_REAL, fn);
  wg_err err;
  if (wg_narx_predict(r, U, Y0, onestep, Yp, &err) != WG_OK) return wg_raise(L, fn, &err);
  return 1;
}

static int l_narx_info(lua_State *L) {
  const char *fn = "NARX:info";
  wg_narx *r = checknarx(L, 1, fn);
  wg_checknargs(L, 1, fn);
  wg_narx_info in;
  wg_narx_get_info(r, &in);
  wg_rbf_info ri;
  wg_rbf_get_info(wg_narx_net(r), &ri);
  lua_createtable(L, 0, 12);
  lua_pushinteger(L, in.nu), lua_setfield(L, -2, "inputs");
  lua_pushinteger(L, in.ny), lua_setfield(L, -2, "outputs");
  lua_pushinteger(L, in.m), lua_setfield(L, -2, "m");
  lua_pushinteger(L, in.n), lua_setfield(L, -2, "n");
  lua_pushinteger(L, in.dim), lua_setfield(L, -2, "regressor");
  lua_pushnumber(L, in.ds), lua_setfield(L, -2, "ds");
  lua_pushinteger(L, in.nsamples), lua_setfield(L, -2, "samples");
  lua_pushinteger(L, ri.m), lua_setfield(L, -2, "centres");
  lua_pushnumber(L, ri.sigma), lua_setfield(L, -2, "sigma");
  lua_pushnumber(L, ri.lambda), lua_setfield(L, -2, "lambda");
  lua_pushnumber(L, ri.train_rms), lua_setfield(L, -2, "train_rms");
  lua_pushstring(L, wg_rbf_method_name(ri.method)), lua_setfield(L, -2, "method");
  lua_pushboolean(L, in.linear), lua_setfield(L, -2, "linear");
  lua_pushboolean(L, in.rates), lua_setfield(L, -2, "rates");
  return 1;
}

/* NARX:linear_part() -> flat list ((regressor + 1) x outputs, column-major) or nil */
static int l_narx_linear_part(lua_State *L) {
  const char *fn = "NARX:linear_part";
  wg_narx *r = checknarx(L, 1, fn);
  wg_checknargs(L, 1, fn);
  const double *lin = wg_narx_linear(r);
  if (lin == NULL) return 0;
  wg_narx_info in;
  wg_narx_get_info(r, &in);
  int nl = (in.dim + 1) * in.ny;
  lua_createtable(L, nl, 0);
  for (int i = 0; i < nl; i++) lua_pushnumber(L, lin[i]), lua_rawseti(L, -2, i + 1);
  return 1;
}

/* NARX:network_table(): the network as the plain table of wagner.rbf's file format */
static int l_narx_network_table(lua_State *L) {
  const char *fn = "NARX:network_table";
  wg_narx *r = checknarx(L, 1, fn);
  wg_checknargs(L, 1, fn);
  wg_rbf_push_table(L, wg_narx_net(r));
  return 1;
}

/* rom.narx_from_table(network_table, {inputs=, outputs=, m=, n=, ds=, samples=}) */
static int l_narx_from_table(lua_State *L) {
  const char *fn = "wagner.rom.narx_from_table";
  wg_checknargs(L, 2, fn);
  luaL_checktype(L, 1, LUA_TTABLE);
  luaL_checktype(L, 2, LUA_TTABLE);
  static const char *const allowed[] = {"inputs", "outputs", "m", "n", "ds", "samples", "linear", "rates", NULL};
  wg_checkoptions(L, 2, fn, allowed);
  static const char *const req[] = {"inputs", "outputs", "m", "n", "ds"};
  for (int i = 0; i < 5; i++) {
    if (lua_getfield(L, 2, req[i]) == LUA_TNIL) return wg_argerr(L, fn, 2, "field '%s' is required", req[i]);
    lua_pop(L, 1);
  }
  int nu = (int)wg_optinteger(L, 2, "inputs", 0, fn), ny = (int)wg_optinteger(L, 2, "outputs", 0, fn);
  int m = (int)wg_optinteger(L, 2, "m", 0, fn), n = (int)wg_optinteger(L, 2, "n", 0, fn);
  double ds = wg_optnumber(L, 2, "ds", 0.0, fn);
  long ns = (long)wg_optinteger(L, 2, "samples", 0, fn);
  if (nu < 1 || ny < 1 || nu > 10000 || ny > 10000 || m < 0 || n < 0 || m > 64 || n > 64)
    return wg_argerr(L, fn, 2, "bad sizes: inputs = %d, outputs = %d, m = %d, n = %d", nu, ny, m, n);
  int rates = wg_optbool(L, 2, "rates", 0, fn);
  double *lin = NULL;
  if (lua_getfield(L, 2, "linear") != LUA_TNIL) {
    int len, want = (nu * (m + 1) + ny * n + 1) * ny;
    lin = wg_checknumbers(L, lua_gettop(L), "field 'linear'", &len, fn);
    if (len != want)
      return wg_argerr(L, fn, 2, "field 'linear' must have (regressor + 1) x outputs = %d values, got %d",
                       want, len);
  }
  l_NARX *u = newnarx(L);
  wg_rbf *net = wg_rbf_from_table_at(L, 1, fn); /* raises before allocating on bad input */
  wg_err err;
  if (wg_narx_wrap(&u->core, net, lin, rates, nu, ny, m, n, ds, ns, &err) != WG_OK) return wg_raise(L, fn, &err);
  return 1;
}

static int narx_tostring(lua_State *L) {
  l_NARX *u = (l_NARX *)luaL_checkudata(L, 1, WG_NARX_MT);
  if (u->core == NULL) {
    lua_pushstring(L, "wagner.NARX (closed)");
    return 1;
  }
  wg_narx_info in;
  wg_narx_get_info(u->core, &in);
  wg_rbf_info ri;
  wg_rbf_get_info(wg_narx_net(u->core), &ri);
  lua_pushfstring(L, "wagner.NARX (%d inputs, %d outputs, m = %d, n = %d, %d centres, ds = %f)", in.nu,
                  in.ny, in.m, in.n, ri.m, in.ds);
  return 1;
}

/* }====================================================================== */

/* {====================================================================== Loads */

typedef enum { LK_WAGNER, LK_NARX, LK_LB } loads_kind;

typedef struct l_Loads {
  wg_loads iface;
  loads_kind kind;
  int live;
  wg_narx_run *run; /* LK_NARX: owned */
  wg_loads_lb *lb;  /* LK_LB: owned */
  union {
    wg_loads_wagner wagner;
  } u;
} l_Loads;

static int loads_gc(lua_State *L) {
  l_Loads *p = (l_Loads *)luaL_checkudata(L, 1, WG_LOADS_MT);
  if (p->run) wg_narx_run_free(p->run);
  p->run = NULL;
  if (p->lb) wg_loads_lb_free(p->lb);
  p->lb = NULL;
  p->live = 0;
  return 0;
}

static l_Loads *checkloads(lua_State *L, int idx, const char *fn) {
  l_Loads *p = (l_Loads *)luaL_testudata(L, idx, WG_LOADS_MT);
  if (p == NULL) wg_argerr(L, fn, idx, "wagner.Loads expected, got %s", luaL_typename(L, idx));
  if (!p->live) wg_argerr(L, fn, idx, "attempt to use a closed wagner.Loads");
  return p;
}

static l_Loads *newloads(lua_State *L, loads_kind k) {
  l_Loads *p = (l_Loads *)lua_newuserdatauv(L, sizeof *p, 1);
  memset(p, 0, sizeof *p);
  p->kind = k;
  luaL_setmetatable(L, WG_LOADS_MT);
  return p;
}

static const char *loads_kind_name(loads_kind k) {
  return k == LK_WAGNER ? "wagner" : k == LK_LB ? "lb" : "narx";
}

/* rom.wagner_loads{a =, ds =, A1 =, b1 =, A2 =, b2 =} */
static int l_wagner_loads(lua_State *L) {
  const char *fn = "wagner.rom.wagner_loads";
  wg_checknargs(L, 1, fn);
  luaL_checktype(L, 1, LUA_TTABLE);
  static const char *const allowed[] = {"a", "ds", "A1", "b1", "A2", "b2", NULL};
  wg_checkoptions(L, 1, fn, allowed);
  if (lua_getfield(L, 1, "a") == LUA_TNIL) return wg_argerr(L, fn, 1, "field 'a' (elastic axis) is required");
  if (lua_getfield(L, 1, "ds") == LUA_TNIL) return wg_argerr(L, fn, 1, "field 'ds' (time step) is required");
  lua_pop(L, 2);
  double a = wg_optnumber(L, 1, "a", 0, fn), ds = wg_optnumber(L, 1, "ds", 0, fn);
  double A1 = wg_optnumber(L, 1, "A1", 0.165, fn), b1 = wg_optnumber(L, 1, "b1", 0.0455, fn);
  double A2 = wg_optnumber(L, 1, "A2", 0.335, fn), b2 = wg_optnumber(L, 1, "b2", 0.3, fn);
  l_Loads *p = newloads(L, LK_WAGNER);
  wg_err err;
  if (wg_loads_wagner_init(&p->u.wagner, &p->iface, a, A1, b1, A2, b2, ds, &err) != WG_OK)
    return wg_raise(L, fn, &err);
  p->live = 1;
  return 1;
}

/* rom.lb_loads{params =, a =, ds =, alpha_mean = 0} */
static int l_lb_loads(lua_State *L) {
  const char *fn = "wagner.rom.lb_loads";
  wg_checknargs(L, 1, fn);
  luaL_checktype(L, 1, LUA_TTABLE);
  static const char *const allowed[] = {"params", "a", "ds", "alpha_mean", NULL};
  wg_checkoptions(L, 1, fn, allowed);
  if (lua_getfield(L, 1, "params") == LUA_TNIL)
    return wg_argerr(L, fn, 1, "field 'params' (from wagner.lb.naca0012) is required");
  wg_lb_params lp;
  wg_lb_checkparams(L, -1, fn, "field 'params'", &lp);
  lua_pop(L, 1);
  if (lua_getfield(L, 1, "a") == LUA_TNIL) return wg_argerr(L, fn, 1, "field 'a' (elastic axis) is required");
  if (lua_getfield(L, 1, "ds") == LUA_TNIL) return wg_argerr(L, fn, 1, "field 'ds' (time step) is required");
  lua_pop(L, 2);
  double a = wg_optnumber(L, 1, "a", 0, fn), ds = wg_optnumber(L, 1, "ds", 0, fn);
  double am = wg_optnumber(L, 1, "alpha_mean", 0, fn);
  l_Loads *p = newloads(L, LK_LB);
  wg_err err;
  if (wg_loads_lb_new(&p->lb, &p->iface, &lp, a, am, ds, &err) != WG_OK) return wg_raise(L, fn, &err);
  p->live = 1;
  return 1;
}

/* NARX:loads(): the network as a load solver (keeps the network alive) */
static int l_narx_loads(lua_State *L) {
  const char *fn = "NARX:loads";
  wg_narx *r = checknarx(L, 1, fn);
  wg_checknargs(L, 1, fn);
  l_Loads *p = newloads(L, LK_NARX);
  lua_pushvalue(L, 1);
  lua_setiuservalue(L, -2, 1);
  wg_err err;
  if (wg_narx_run_new(r, &p->run, &p->iface, &err) != WG_OK) return wg_raise(L, fn, &err);
  p->live = 1;
  return 1;
}

/* the loads' network must still be open */
static void check_loads_alive(lua_State *L, l_Loads *p, int idx, const char *fn) {
  if (p->kind != LK_NARX) return;
  lua_getiuservalue(L, idx, 1);
  checknarx(L, lua_gettop(L), fn);
  lua_pop(L, 1);
}

static int l_loads_info(lua_State *L) {
  const char *fn = "Loads:info";
  l_Loads *p = checkloads(L, 1, fn);
  wg_checknargs(L, 1, fn);
  lua_createtable(L, 0, 4);
  lua_pushstring(L, loads_kind_name(p->kind)), lua_setfield(L, -2, "kind");
  lua_pushinteger(L, p->iface.nq), lua_setfield(L, -2, "inputs");
  lua_pushinteger(L, p->iface.nf), lua_setfield(L, -2, "outputs");
  lua_pushnumber(L, p->iface.ds), lua_setfield(L, -2, "ds");
  if (p->kind == LK_NARX) lua_pushboolean(L, wg_narx_run_converged(p->run)), lua_setfield(L, -2, "steady_converged");
  return 1;
}

static double *vec_arg(lua_State *L, int idx, int n, const char *what, const char *fn) {
  int len;
  double *v = wg_checknumbers(L, idx, what, &len, fn);
  if (len != n) wg_argerr(L, fn, idx, "%s must have %d values, got %d", what, n, len);
  return v;
}

static int l_loads_reset(lua_State *L) {
  const char *fn = "Loads:reset";
  l_Loads *p = checkloads(L, 1, fn);
  wg_checknargs(L, 2, fn);
  check_loads_alive(L, p, 1, fn);
  double *q0 = vec_arg(L, 2, p->iface.nq, "q0", fn);
  wg_err err;
  if (p->iface.reset(p->iface.ctx, q0, &err) != WG_OK) return wg_raise(L, fn, &err);
  return 0;
}

/* Loads:step(q, qd) -> list of loads */
static int l_loads_step(lua_State *L) {
  const char *fn = "Loads:step";
  l_Loads *p = checkloads(L, 1, fn);
  wg_checknargs(L, 3, fn);
  check_loads_alive(L, p, 1, fn);
  double *q = vec_arg(L, 2, p->iface.nq, "q", fn), *qd = vec_arg(L, 3, p->iface.nq, "qd", fn);
  double *f = lua_newuserdatauv(L, sizeof(double) * (size_t)p->iface.nf, 0);
  wg_err err;
  if (p->iface.step(p->iface.ctx, q, qd, f, &err) != WG_OK) return wg_raise(L, fn, &err);
  lua_createtable(L, p->iface.nf, 0);
  for (int j = 0; j < p->iface.nf; j++) lua_pushnumber(L, f[j]), lua_rawseti(L, -2, j + 1);
  return 1;
}

/* Loads:drive(Q [, Qd]) -> F, Qd: forced motion, rows of Q at the loads' step ds; the rates Qd
 * default to second-order finite differences of Q. Resets at Q's first row first. */
static int l_loads_drive(lua_State *L) {
  const char *fn = "Loads:drive";
  l_Loads *p = checkloads(L, 1, fn);
  wg_checknargs(L, 3, fn);
  check_loads_alive(L, p, 1, fn);
  wg_mat *Q = wg_checkmat(L, 2, fn);
  wg_mat *Qd = lua_isnoneornil(L, 3) ? NULL : wg_checkmat(L, 3, fn);
  int nq = p->iface.nq, nf = p->iface.nf;
  if (Q->kind != WG_REAL || Q->n != nq)
    return wg_argerr(L, fn, 2, "Q must be a real matrix with %d columns (one per coordinate), got %dx%d", nq,
                     Q->m, Q->n);
  if (Q->m < 3) return wg_argerr(L, fn, 2, "Q needs at least 3 rows, got %d", Q->m);
  if (Qd && (Qd->kind != WG_REAL || Qd->m != Q->m || Qd->n != nq))
    return wg_argerr(L, fn, 3, "Qd must be real and %dx%d like Q, got %dx%d", Q->m, nq, Qd->m, Qd->n);
  wg_checkfinite(L, Q, 2, fn);
  if (Qd) wg_checkfinite(L, Qd, 3, fn);
  wg_mat *F = wg_newmat(L, Q->m, nf, WG_REAL, fn);
  wg_mat *R = wg_newmat(L, Q->m, nq, WG_REAL, fn); /* the rates used */
  double *w = lua_newuserdatauv(L, sizeof(double) * (size_t)(2 * nq + nf), 0);
  wg_err err;
  wg_status st = Qd ? wg_mat_copy(R, Qd, &err) : wg_rom_rates(Q, p->iface.ds, R, &err);
  if (st == WG_OK) st = wg_loads_drive(&p->iface, Q, R, F, w, &err);
  if (st != WG_OK) return wg_raise(L, fn, &err);
  lua_pop(L, 1);
  return 2;
}

static int loads_tostring(lua_State *L) {
  l_Loads *p = (l_Loads *)luaL_checkudata(L, 1, WG_LOADS_MT);
  if (!p->live) lua_pushstring(L, "wagner.Loads (closed)");
  else
    lua_pushfstring(L, "wagner.Loads (%s, %d coordinates -> %d loads, ds = %f)", loads_kind_name(p->kind),
                    p->iface.nq, p->iface.nf, p->iface.ds);
  return 1;
}

/* }====================================================================== */

/* {====================================================================== structure, coupling */

typedef struct couple_prog {
  wg_progress ps;
} couple_prog;

static void couple_progress(void *ud, long step, long nsteps) {
  couple_prog *c = ud;
  wg_progress_show(&c->ps, "step %ld of %ld (%.0f%%)", step, nsteps, 100.0 * (double)step / (double)nsteps);
}

/* The run options shared by couple and couple_model (x0, steps, names, progress), checked, with
 * the output storage and the trajectory pushed (nothing C-owned). */
typedef struct run_args {
  double *x0, *X, *F;
  long steps;
  wg_traj *tr;
  int ti, prog;
  couple_prog cp;
} run_args;

static void read_run(lua_State *L, run_args *r, int nx, int nf, int ncoord, const char *fn) {
  lua_getfield(L, 1, "x0");
  if (lua_isnil(L, -1)) wg_argerr(L, fn, 1, "field 'x0' (initial state) is required");
  r->x0 = vec_arg(L, lua_gettop(L), nx, "x0", fn);
  lua_Integer steps = wg_optinteger(L, 1, "steps", -1, fn);
  if (steps < 1 || steps > 100000000)
    wg_argerr(L, fn, 1, "field 'steps' must be an integer in 1..1e8, got %I", steps);
  r->steps = (long)steps;
  int names = 0;
  if (lua_getfield(L, 1, "names") == LUA_TTABLE) {
    names = lua_gettop(L);
    if ((int)luaL_len(L, names) != nx + nf)
      wg_argerr(L, fn, 1, "field 'names' must name the %d states and %d loads (%d names), got %d", nx, nf,
                nx + nf, (int)luaL_len(L, names));
  }
  int showprog = wg_optbool(L, 1, "progress", 1, fn);
  size_t nrow = (size_t)steps + 1;
  r->X = lua_newuserdatauv(L, sizeof(double) * nrow * (size_t)(nx + nf), 0);
  r->F = r->X + nrow * (size_t)nx;
  r->tr = wg_push_trajectory(L, nx + nf, names, ncoord, fn);
  r->ti = lua_gettop(L);
  r->prog = showprog && wg_progress_start(&r->cp.ps, fn);
}

/* After the run: raises a failure; otherwise the rows into the trajectory, which is returned
 * (status "interrupted" on Ctrl-C, with the rows computed). */
static int end_run(lua_State *L, run_args *r, wg_status st, long done, int nx, int nf, double ds, wg_err *err,
                   const char *fn) {
  if (r->prog) wg_progress_end(&r->cp.ps);
  if (st != WG_OK && st != WG_EINTR) return wg_raise(L, fn, err);
  double *row = lua_newuserdatauv(L, sizeof(double) * (size_t)(nx + nf), 0);
  wg_err e2;
  for (long k = 0; k < done; k++) {
    memcpy(row, r->X + (size_t)k * nx, sizeof(double) * nx);
    memcpy(row + nx, r->F + (size_t)k * nf, sizeof(double) * nf);
    if (wg_traj_push(r->tr, (double)k * ds, row, &e2) != WG_OK) return wg_raise(L, fn, &e2);
  }
  r->tr->status = st;
  if (st == WG_EINTR) {
    snprintf(r->tr->reason, sizeof r->tr->reason, "%s", err->msg);
    wg_interrupt_clear();
  }
  lua_pushvalue(L, r->ti);
  return 1;
}

/* rom.couple{A =, B =, loads =, x0 =, steps =, names =, progress =} -> Trajectory on s with the
 * states followed by the loads; partial records are kept on Ctrl-C (the trajectory's status
 * says interrupted). A structure given as raw matrices; a wg_model couples by couple_model. */
static int l_couple(lua_State *L) {
  const char *fn = "wagner.rom.couple";
  wg_checknargs(L, 1, fn);
  luaL_checktype(L, 1, LUA_TTABLE);
  static const char *const allowed[] = {"A", "B", "loads", "x0", "steps", "names", "progress", NULL};
  wg_checkoptions(L, 1, fn, allowed);
  lua_getfield(L, 1, "A");
  wg_mat *A = wg_testmat(L, -1);
  lua_getfield(L, 1, "B");
  wg_mat *B = wg_testmat(L, -1);
  if (A == NULL || B == NULL) return wg_argerr(L, fn, 1, "fields A and B (the structure's matrices) are required");
  lua_getfield(L, 1, "loads");
  int li = lua_gettop(L);
  if (lua_isnil(L, li)) return wg_argerr(L, fn, 1, "field 'loads' (a wagner.Loads) is required");
  l_Loads *p = checkloads(L, li, fn);
  check_loads_alive(L, p, li, fn);
  int nx = A->m, nf = p->iface.nf, nq = p->iface.nq;
  if (A->kind != WG_REAL || A->n != nx) return wg_argerr(L, fn, 1, "A must be square and real, got %dx%d", A->m, A->n);
  if (B->kind != WG_REAL || B->m != nx || B->n != nf)
    return wg_argerr(L, fn, 1, "B must be %dx%d (states x loads), got %dx%d", nx, nf, B->m, B->n);
  if (2 * nq > nx)
    return wg_argerr(L, fn, 1, "the loads read %d coordinates, A has only %d states", nq, nx);
  wg_checkfinite(L, A, 1, fn);
  wg_checkfinite(L, B, 1, fn);
  run_args r;
  read_run(L, &r, nx, nf, nq, fn);
  long done = 0;
  wg_err err;
  wg_err_clear(&err);
  wg_status st = wg_couple_run(A, B, &p->iface, r.x0, r.steps, r.X, r.F, &done, r.prog ? couple_progress : NULL,
                               &r.cp, &err);
  return end_run(L, &r, st, done, nx, nf, p->iface.ds, &err, fn);
}

/* The arguments of couple_model and coupled_matrices, checked (nothing C-owned yet). */
typedef struct model_args {
  wg_model *m;
  l_Loads *p;
  wg_aero_block blk;
  double V, rho;
  int ne;
  const wg_nl **els;
} model_args;

static void read_model_args(lua_State *L, model_args *a, const char *fn) {
  lua_getfield(L, 1, "model");
  if (lua_isnil(L, -1)) wg_argerr(L, fn, 1, "field 'model' (a wagner.Model) is required");
  a->m = wg_checkmodel(L, lua_gettop(L), fn);
  lua_getfield(L, 1, "loads");
  int li = lua_gettop(L);
  if (lua_isnil(L, li)) wg_argerr(L, fn, 1, "field 'loads' (a wagner.Loads) is required");
  a->p = checkloads(L, li, fn);
  check_loads_alive(L, a->p, li, fn);
  lua_getfield(L, 1, "T");
  wg_mat *T = wg_testmat(L, -1);
  lua_getfield(L, 1, "P");
  wg_mat *P = wg_testmat(L, -1);
  if (T == NULL || P == NULL)
    wg_argerr(L, fn, 1, "fields T (motion map) and P (load map), wagner.Matrix, are required");
  a->blk = (wg_aero_block){&a->p->iface, T, P};
  if (lua_getfield(L, 1, "V") == LUA_TNIL) wg_argerr(L, fn, 1, "field 'V' (the speed) is required");
  lua_pop(L, 1);
  a->V = wg_optnumber(L, 1, "V", 0.0, fn);
  a->rho = wg_optnumber(L, 1, "rho", a->m->rho > 0.0 ? a->m->rho : 1.225, fn);
  a->ne = 0;
  a->els = NULL;
  if (lua_getfield(L, 1, "system") != LUA_TNIL) {
    int si = lua_gettop(L);
    wg_system *s = wg_checksystem(L, si, fn);
    while (wg_system_model_element(s, a->ne) != NULL) a->ne++;
    a->els = lua_newuserdatauv(L, sizeof(wg_nl *) * (size_t)(a->ne > 0 ? a->ne : 1), 0);
    for (int i = 0; i < a->ne; i++) a->els[i] = wg_system_model_element(s, i);
  }
}

/* rom.section_maps(n, b) -> T (2 x n), P (n x 2): the block maps of a typical section */
static int l_section_maps(lua_State *L) {
  const char *fn = "wagner.rom.section_maps";
  wg_checknargs(L, 2, fn);
  lua_Integer n = luaL_checkinteger(L, 1);
  double b = luaL_checknumber(L, 2);
  if (n != 2 && n != 3) return wg_argerr(L, fn, 1, "a section has 2 or 3 coordinates, got %I", n);
  wg_mat *T = wg_newmat(L, 2, (int)n, WG_REAL, fn), *P = wg_newmat(L, (int)n, 2, WG_REAL, fn);
  wg_err err;
  if (wg_block_section_maps((int)n, b, T, P, &err) != WG_OK) return wg_raise(L, fn, &err);
  return 2;
}

/* rom.coupled_matrices{model =, system =, loads =, T =, P =, V =, rho =} -> A, Bc, N */
static int l_coupled_matrices(lua_State *L) {
  const char *fn = "wagner.rom.coupled_matrices";
  wg_checknargs(L, 1, fn);
  luaL_checktype(L, 1, LUA_TTABLE);
  static const char *const allowed[] = {"model", "system", "loads", "T", "P", "V", "rho", NULL};
  wg_checkoptions(L, 1, fn, allowed);
  model_args a;
  read_model_args(L, &a, fn);
  int nx = 2 * a.m->n;
  wg_mat *A = wg_newmat(L, nx, nx, WG_REAL, fn), *B = wg_newmat(L, nx, a.p->iface.nf, WG_REAL, fn);
  wg_mat *N = wg_newmat(L, nx, a.m->n, WG_REAL, fn);
  wg_err err;
  wg_coupled *c = wg_coupled_new(a.m, a.ne, a.els, &a.blk, a.V, a.rho, &err);
  if (c == NULL) return wg_raise(L, fn, &err);
  const wg_mat *cA, *cB, *cN;
  wg_coupled_matrices(c, &cA, &cB, &cN);
  memcpy(WG_RE(A), WG_RE(cA), sizeof(double) * (size_t)nx * nx);
  memcpy(WG_RE(B), WG_RE(cB), sizeof(double) * (size_t)nx * a.p->iface.nf);
  memcpy(WG_RE(N), WG_RE(cN), sizeof(double) * (size_t)nx * a.m->n);
  wg_coupled_free(c);
  return 3;
}

/* rom.couple_model{model =, system =, loads =, T =, P =, V =, rho =, x0 =, steps =, names =,
 * progress =} -> Trajectory on s: the model's coordinates, their rates d/ds, the loads. The
 * elements are those of system (wagner.system(model, {elements = ...})), the structure the
 * model's M, B, K (wagner/couple.h). */
static int l_couple_model(lua_State *L) {
  const char *fn = "wagner.rom.couple_model";
  wg_checknargs(L, 1, fn);
  luaL_checktype(L, 1, LUA_TTABLE);
  static const char *const allowed[] = {"model", "system", "loads", "T", "P", "V", "rho", "x0", "steps",
                                        "names", "progress", NULL};
  wg_checkoptions(L, 1, fn, allowed);
  model_args a;
  read_model_args(L, &a, fn);
  int nx = 2 * a.m->n, nf = a.p->iface.nf;
  run_args r;
  read_run(L, &r, nx, nf, a.m->n, fn);
  wg_err err;
  wg_err_clear(&err);
  wg_coupled *c = wg_coupled_new(a.m, a.ne, a.els, &a.blk, a.V, a.rho, &err);
  if (c == NULL) {
    if (r.prog) wg_progress_end(&r.cp.ps);
    return wg_raise(L, fn, &err);
  }
  long done = 0;
  wg_status st = wg_coupled_run(c, r.x0, r.steps, r.X, r.F, &done, r.prog ? couple_progress : NULL, &r.cp, &err);
  wg_coupled_free(c);
  return end_run(L, &r, st, done, nx, nf, a.p->iface.ds, &err, fn);
}

/* }====================================================================== */

static const luaL_Reg narx_methods[] = {{"predict", l_narx_predict},
                                        {"info", l_narx_info},
                                        {"loads", l_narx_loads},
                                        {"network_table", l_narx_network_table},
                                        {"linear_part", l_narx_linear_part},
                                        {"close", narx_gc},
                                        {NULL, NULL}};
static const luaL_Reg loads_methods[] = {{"info", l_loads_info},   {"reset", l_loads_reset},
                                         {"step", l_loads_step},   {"drive", l_loads_drive},
                                         {"close", loads_gc},      {NULL, NULL}};

static void newtype(lua_State *L, const char *mt, const luaL_Reg *methods, lua_CFunction gc,
                    lua_CFunction tostr, int core, const char *name) {
  luaL_newmetatable(L, mt);
  lua_pushcfunction(L, gc), lua_setfield(L, -2, "__gc");
  lua_pushcfunction(L, gc), lua_setfield(L, -2, "__close");
  lua_pushcfunction(L, tostr), lua_setfield(L, -2, "__tostring");
  lua_newtable(L);
  luaL_setfuncs(L, methods, 0);
  lua_pushvalue(L, -1);
  lua_setfield(L, -3, "__index");
  lua_setfield(L, core, name);
  lua_pop(L, 1);
}

void wg_open_rom(lua_State *L, int core) {
  core = lua_absindex(L, core);
  newtype(L, WG_NARX_MT, narx_methods, narx_gc, narx_tostring, core, "NARX");
  newtype(L, WG_LOADS_MT, loads_methods, loads_gc, loads_tostring, core, "Loads");
  static const luaL_Reg fns[] = {{"narx_train", l_narx_train},
                                 {"narx_from_table", l_narx_from_table},
                                 {"wagner_loads", l_wagner_loads},
                                 {"lb_loads", l_lb_loads},
                                 {"coupled_matrices", l_coupled_matrices},
                                 {"section_maps", l_section_maps},
                                 {"couple_model", l_couple_model},
                                 {"couple", l_couple},
                                 {NULL, NULL}};
  luaL_newlib(L, fns);
  lua_setfield(L, core, "rom");
}
