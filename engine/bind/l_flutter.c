/* The flutter solvers' binding: core.flutter.solve and core.atmosphere.isa. The user-facing
 * wagner.flutter.p / pk / pknl / k and the result object are in lua/wagner/flutter.lua. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "l_model.h"
#include "l_util.h"
#include "wagner/flutter.h"


static wg_flutter_method checkmethod(lua_State *L, int idx, const char *fn) {
  const char *s = luaL_checkstring(L, idx);
  if (strcmp(s, "p") == 0) return WG_FLUTTER_P;
  if (strcmp(s, "pk") == 0) return WG_FLUTTER_PK;
  if (strcmp(s, "k") == 0) return WG_FLUTTER_K;
  wg_argerr(L, fn, idx, "method must be \"p\", \"pk\" or \"k\", got \"%s\"", s);
  return WG_FLUTTER_P;
}

#define RESULT_BOX_MT "wagner.FlutterResultBox"

static void setnum(lua_State *L, const char *k, double v) {
  lua_pushnumber(L, v);
  lua_setfield(L, -2, k);
}

/* Pushes the result as a plain table (lua/wagner/flutter.lua wraps it). */
static void push_result(lua_State *L, const wg_flutter_result *R, const char *fn) {
  int np = R->npts, nm = R->nmodes, n = R->n;
  lua_createtable(L, 0, 10);
  lua_pushstring(L, R->method == WG_FLUTTER_P ? "p" : R->method == WG_FLUTTER_PK ? "pk" : "k");
  lua_setfield(L, -2, "method");
  lua_pushinteger(L, n);
  lua_setfield(L, -2, "n");
  lua_pushinteger(L, nm);
  lua_setfield(L, -2, "nmodes");
  lua_pushinteger(L, np);
  lua_setfield(L, -2, "npts");
  lua_createtable(L, nm, 0);
  for (int j = 0; j < nm; j++) {
    lua_pushnumber(L, R->invacuo[j]);
    lua_rawseti(L, -2, j + 1);
  }
  lua_setfield(L, -2, "invacuo");
  /* modes[j] = { V, rho, mach, s (complex), k, g, iterations: vectors over the points; shapes } */
  lua_createtable(L, nm, 0);
  for (int j = 0; j < nm; j++) {
    lua_createtable(L, 0, 8);
    const char *names[] = {"V", "rho", "mach", "k", "g", "iterations"};
    for (int f = 0; f < 6; f++) {
      wg_mat *v = wg_newmat(L, np, 1, WG_REAL, fn);
      for (int i = 0; i < np; i++) {
        const wg_flutter_root *r = &R->roots[(size_t)i * nm + j];
        double x = f == 0 ? r->V : f == 1 ? r->rho : f == 2 ? r->mach : f == 3 ? r->k
                   : f == 4 ? r->g : (double)r->iterations;
        WG_RE(v)[i] = x;
      }
      lua_setfield(L, -2, names[f]);
    }
    wg_mat *s = wg_newmat(L, np, 1, WG_COMPLEX, fn);
    for (int i = 0; i < np; i++) WG_CX(s)[i] = R->roots[(size_t)i * nm + j].s;
    lua_setfield(L, -2, "s");
    wg_mat *sh = wg_newmat(L, n, np, WG_COMPLEX, fn);
    for (int i = 0; i < np; i++)
      memcpy(WG_CX(sh) + (size_t)i * n, R->shapes + ((size_t)i * nm + j) * n,
             (size_t)n * sizeof(double complex));
    lua_setfield(L, -2, "shapes");
    lua_rawseti(L, -2, j + 1);
  }
  lua_setfield(L, -2, "modes");
  lua_createtable(L, R->ncross, 0);
  for (int c = 0; c < R->ncross; c++) {
    const wg_flutter_crossing *x = &R->cross[c];
    lua_createtable(L, 0, 10);
    lua_pushinteger(L, x->mode + 1);
    lua_setfield(L, -2, "mode");
    lua_pushstring(L, x->direction > 0 ? "flutter" : "restabilisation");
    lua_setfield(L, -2, "kind");
    setnum(L, "t", x->t + 1.0); /* 1-based path position */
    setnum(L, "V", x->V);
    setnum(L, "rho", x->rho);
    setnum(L, "mach", x->mach);
    setnum(L, "q", x->q);
    setnum(L, "k", x->k);
    setnum(L, "omega", x->omega);
    setnum(L, "f", x->omega / (2.0 * acos(-1.0)));
    lua_rawseti(L, -2, c + 1);
  }
  lua_setfield(L, -2, "crossings");
  if (R->status != WG_OK) {
    lua_pushstring(L, R->message);
    lua_setfield(L, -2, "error");
  }
  lua_newtable(L); /* roots dropped part-way: {mode =, point =, reason =} */
  for (int j = 0, c = 0; j < nm; j++)
    if (R->lost_at[j] >= 0 && R->lost_at[j] < np) {
      lua_createtable(L, 0, 3);
      lua_pushinteger(L, j + 1);
      lua_setfield(L, -2, "mode");
      lua_pushinteger(L, R->lost_at[j] + 1);
      lua_setfield(L, -2, "point");
      lua_pushstring(L, R->lost_why[j]);
      lua_setfield(L, -2, "reason");
      lua_rawseti(L, -2, ++c);
    }
  lua_setfield(L, -2, "lost");
}

static void progress_cb(void *ctx, int done, int total) {
  if (done < total) wg_progress_show(ctx, "point %d/%d", done, total);
}

/* core.flutter.solve(model, method, path, opts)
 *   path: {V =, rho =, mach =} lists of equal length (p, pk), or {k =} (k-method)
 *   opts: nmodes, max_iter, tol, k_min, corr_min, max_refine, cross_tol, rho, mach, partial,
 *         name (the Lua function name for messages) */
static int fl_solve(lua_State *L) {
  static const char *const optnames[] = {"nmodes", "max_iter", "tol", "k_min", "corr_min",
                                         "max_refine", "cross_tol", "rho", "mach", "partial",
                                         "strict", "name", NULL};
  const char *fn = "wagner.flutter";
  if (lua_istable(L, 4)) {
    lua_getfield(L, 4, "name");
    if (lua_isstring(L, -1)) fn = lua_tostring(L, -1); /* kept alive by the options table */
    lua_pop(L, 1);
  }
  wg_model *m = wg_checkmodel(L, 1, fn);
  wg_flutter_method method = checkmethod(L, 2, fn);
  luaL_checktype(L, 3, LUA_TTABLE);
  wg_checkoptions(L, 4, fn, optnames);
  wg_flutter_opts o;
  wg_flutter_opts_default(&o);
  o.nmodes = (int)wg_optinteger(L, 4, "nmodes", 0, fn);
  o.max_iter = (int)wg_optinteger(L, 4, "max_iter", o.max_iter, fn);
  o.tol = wg_optnumber(L, 4, "tol", o.tol, fn);
  o.k_min = wg_optnumber(L, 4, "k_min", o.k_min, fn);
  o.corr_min = wg_optnumber(L, 4, "corr_min", o.corr_min, fn);
  o.max_refine = (int)wg_optinteger(L, 4, "max_refine", o.max_refine, fn);
  o.cross_tol = wg_optnumber(L, 4, "cross_tol", o.cross_tol, fn);
  o.rho = wg_optnumber(L, 4, "rho", wg_model_rho(m), fn);
  o.mach = wg_optnumber(L, 4, "mach", 0.0, fn);
  int partial = wg_optbool(L, 4, "partial", 0, fn);
  o.drop_lost = !wg_optbool(L, 4, "strict", 0, fn);

  wg_flight_point *pts = NULL;
  double *ks = NULL;
  int np = 0, nk = 0;
  if (method == WG_FLUTTER_K) {
    lua_getfield(L, 3, "k");
    ks = wg_checknumbers(L, -1, "k", &nk, fn);
  } else {
    int nv, nr, nmach;
    lua_getfield(L, 3, "V");
    double *V = wg_checknumbers(L, -1, "V", &nv, fn);
    lua_getfield(L, 3, "rho");
    double *rho = wg_checknumbers(L, -1, "rho", &nr, fn);
    lua_getfield(L, 3, "mach");
    double *mach = wg_checknumbers(L, -1, "mach", &nmach, fn);
    if (nr != nv || nmach != nv)
      return wg_error(L, fn, "V, rho and mach must have the same length, got %d, %d and %d", nv,
                      nr, nmach);
    pts = (wg_flight_point *)lua_newuserdatauv(L, (size_t)(nv > 0 ? nv : 1) * sizeof *pts, 0);
    for (int i = 0; i < nv; i++) pts[i] = (wg_flight_point){V[i], rho[i], mach[i]};
    np = nv;
  }
  /* The C result is owned by a box userdata made before the solve, so an error raised while
   * converting it (out of memory) cannot leak it: the box's __gc frees it. */
  wg_flutter_result **box = (wg_flutter_result **)lua_newuserdatauv(L, sizeof *box, 0);
  *box = NULL;
  luaL_setmetatable(L, RESULT_BOX_MT);
  wg_progress ps;
  if (wg_progress_start(&ps, fn)) {
    o.progress = progress_cb;
    o.progress_ctx = &ps;
  }
  wg_err err;
  wg_err_clear(&err);
  wg_status st = wg_flutter_solve(m, method, pts, np, ks, nk, &o, box, &err);
  wg_progress_end(&ps); /* clear the line, also after a failure */
  if (*box == NULL || (st != WG_OK && !partial)) return wg_raise(L, fn, &err);
  push_result(L, *box, fn);
  wg_flutter_result_free(*box);
  *box = NULL;
  return 1;
}

static int box_gc(lua_State *L) {
  wg_flutter_result **box = (wg_flutter_result **)luaL_checkudata(L, 1, RESULT_BOX_MT);
  wg_flutter_result_free(*box);
  *box = NULL;
  return 0;
}

/* core.atmosphere.isa(h) -> {T =, p =, rho =, a =, h =} */
static int fl_isa(lua_State *L) {
  const char *fn = "wagner.atmosphere.isa";
  double h = luaL_checknumber(L, 1);
  double T, p, rho, a;
  wg_err err;
  if (wg_isa(h, &T, &p, &rho, &a, &err) != WG_OK) return wg_raise(L, fn, &err);
  lua_createtable(L, 0, 5);
  setnum(L, "h", h);
  setnum(L, "T", T);
  setnum(L, "p", p);
  setnum(L, "rho", rho);
  setnum(L, "a", a);
  return 1;
}

/* core.flutter.det(model, {V =, omega =, rho =, mach =, max_iter =, tol =}) -> {V, p, omega,
 * f, k, q, rho, mach, iterations, residual} (wg_flutter_det) */
static int fl_det(lua_State *L) {
  const char *fn = "wagner.flutter.det";
  wg_model *m = wg_checkmodel(L, 1, fn);
  static const char *const allowed[] = {"V", "omega", "rho", "mach", "max_iter", "tol", NULL};
  if (!lua_istable(L, 2)) return wg_argerr(L, fn, 2, "options table {V =, omega =, ...} expected, got %s", luaL_typename(L, 2));
  wg_checkoptions(L, 2, fn, allowed);
  double V = wg_optnumber(L, 2, "V", NAN, fn), omega = wg_optnumber(L, 2, "omega", NAN, fn);
  if (isnan(V) || isnan(omega))
    return wg_error(L, fn, "give the guess: options 'V' (m/s) and 'omega' (rad/s), e.g. from a p-k sweep's crossing");
  double rho = wg_optnumber(L, 2, "rho", wg_model_rho(m), fn);
  double mach = wg_optnumber(L, 2, "mach", 0.0, fn);
  wg_flutter_det_opts o;
  wg_flutter_det_opts_default(&o);
  lua_Integer mi = wg_optinteger(L, 2, "max_iter", o.max_iter, fn);
  if (mi < 1 || mi > 100000) return wg_error(L, fn, "option 'max_iter' must be in [1, 100000], got %lld", (long long)mi);
  o.max_iter = (int)mi;
  o.tol = wg_optnumber(L, 2, "tol", o.tol, fn);
  wg_flutter_det_result r;
  wg_err err;
  if (wg_flutter_det(m, rho, mach, V, omega, &o, &r, &err) != WG_OK) return wg_raise(L, fn, &err);
  lua_createtable(L, 0, 11);
  setnum(L, "V", r.V);
  setnum(L, "p", r.V);
  setnum(L, "omega", r.omega);
  setnum(L, "f", r.omega / (2.0 * acos(-1.0)));
  setnum(L, "k", r.k);
  setnum(L, "q", r.q);
  setnum(L, "rho", rho);
  setnum(L, "mach", mach);
  setnum(L, "residual", r.residual);
  lua_pushinteger(L, r.iterations);
  lua_setfield(L, -2, "iterations");
  return 1;
}

void wg_open_flutter(lua_State *L, int core) {
  core = lua_absindex(L, core);
  luaL_newmetatable(L, RESULT_BOX_MT);
  lua_pushcfunction(L, box_gc);
  lua_setfield(L, -2, "__gc");
  lua_pushcfunction(L, box_gc);
  lua_setfield(L, -2, "__close");
  lua_pop(L, 1);
  lua_newtable(L);
  lua_pushcfunction(L, fl_solve);
  lua_setfield(L, -2, "solve");
  lua_pushcfunction(L, fl_det);
  lua_setfield(L, -2, "det");
  lua_setfield(L, core, "flutter");
  lua_newtable(L);
  lua_pushcfunction(L, fl_isa);
  lua_setfield(L, -2, "isa");
  lua_setfield(L, core, "atmosphere");
}
