/* wagner.ode: time integration of a wagner.System (wagner/ode.h).
 *
 *   wagner.ode.solve(sys, opts) -> Trajectory      one call
 *   wagner.ode.new(sys, opts)   -> Ode             a stepper: ode:init(t0, x0), ode:advance(t1)
 *   wagner.ode.dde{...}         -> Trajectory      constant-delay equations (Lua right-hand side)
 *   wagner.Trajectory methods: times, states, get, at, last, events, stats, status, names, csv
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "l_system.h"
#include "l_util.h"
#include "wagner/lco.h"
#include "wagner/ode.h"

#define WG_TRAJ_MT "wagner.Trajectory"
#define WG_ODE_MT "wagner.Ode"

/* {====================================================================== Trajectory */

typedef struct l_Traj {
  wg_traj *core;
} l_Traj;

enum { TUV_NAMES = 1, TUV_INFO, TUV_COUNT = TUV_INFO };

static l_Traj *newtraj(lua_State *L, int nx, const char *fn) {
  l_Traj *t = (l_Traj *)lua_newuserdatauv(L, sizeof *t, TUV_COUNT);
  t->core = NULL;
  luaL_setmetatable(L, WG_TRAJ_MT);
  wg_err err;
  t->core = wg_traj_new(nx, &err);
  if (t->core == NULL) wg_raise(L, fn, &err);
  return t;
}

/* For other bindings (l_rom.c): a new empty Trajectory of nx states pushed on the stack, named
 * by the table at stack index names (0: unnamed), whose first n2 states are coordinates. */
wg_traj *wg_push_trajectory(lua_State *L, int nx, int names, int n2, const char *fn) {
  if (names) names = lua_absindex(L, names);
  l_Traj *t = newtraj(L, nx, fn);
  if (names) {
    lua_pushvalue(L, names);
    lua_setiuservalue(L, -2, TUV_NAMES);
  }
  lua_pushinteger(L, n2);
  lua_setiuservalue(L, -2, TUV_INFO);
  return t->core;
}

static wg_traj *checktraj(lua_State *L, int idx, const char *fn) {
  return ((l_Traj *)wg_checkobj(L, idx, WG_TRAJ_MT, fn))->core;
}

static int traj_gc(lua_State *L) {
  l_Traj *t = (l_Traj *)luaL_checkudata(L, 1, WG_TRAJ_MT);
  wg_traj_free(t->core);
  t->core = NULL;
  return 0;
}

static int traj_len(lua_State *L) {
  lua_pushinteger(L, (lua_Integer)checktraj(L, 1, "Trajectory:__len")->n);
  return 1;
}

static int traj_size(lua_State *L) {
  wg_traj *tr = checktraj(L, 1, "Trajectory:size");
  lua_pushinteger(L, (lua_Integer)tr->n);
  lua_pushinteger(L, tr->nx);
  return 2;
}

static int traj_times(lua_State *L) {
  const char *fn = "Trajectory:times";
  wg_traj *tr = checktraj(L, 1, fn);
  wg_mat *T = wg_newmat(L, (int)tr->n, 1, WG_REAL, fn);
  if (tr->n > 0) memcpy(WG_RE(T), tr->t, sizeof(double) * (size_t)tr->n);
  return 1;
}

static int traj_states(lua_State *L) {
  const char *fn = "Trajectory:states";
  wg_traj *tr = checktraj(L, 1, fn);
  wg_mat *X = wg_newmat(L, (int)tr->n, tr->nx, WG_REAL, fn);
  for (long k = 0; k < tr->n; k++)
    for (int i = 0; i < tr->nx; i++) WG_AT(X, k, i) = tr->x[k * tr->nx + i];
  return 1;
}

/* a state index from a number (1-based) or a name */
static int state_arg(lua_State *L, int tidx, int idx, int nx, const char *fn) {
  if (lua_type(L, idx) == LUA_TNUMBER) {
    lua_Integer i = lua_tointeger(L, idx);
    if (!lua_isinteger(L, idx) || i < 1 || i > nx)
      wg_argerr(L, fn, idx, "state number must be in 1..%d, got %s", nx, lua_tostring(L, idx));
    return (int)i - 1;
  }
  const char *name = luaL_checkstring(L, idx);
  lua_getiuservalue(L, tidx, TUV_NAMES);
  int r = -1;
  if (lua_istable(L, -1))
    for (int i = 1; i <= (int)luaL_len(L, -1) && r < 0; i++) {
      lua_geti(L, -1, i);
      if (strcmp(lua_tostring(L, -1), name) == 0) r = i - 1;
      lua_pop(L, 1);
    }
  if (r < 0) {
    char list[400] = "";
    size_t used = 0;
    for (int i = 1; lua_istable(L, -1) && i <= (int)luaL_len(L, -1) && used + 40 < sizeof list; i++) {
      lua_geti(L, -1, i);
      used += (size_t)snprintf(list + used, sizeof list - used, "%s%s", i > 1 ? ", " : "",
                               lua_tostring(L, -1));
      lua_pop(L, 1);
    }
    wg_argerr(L, fn, idx, "no state named '%s' (states: %s)", name, list);
  }
  lua_pop(L, 1);
  return r;
}

static int traj_get(lua_State *L) {
  const char *fn = "Trajectory:get";
  wg_traj *tr = checktraj(L, 1, fn);
  int i = state_arg(L, 1, 2, tr->nx, fn);
  wg_mat *Y = wg_newmat(L, (int)tr->n, 1, WG_REAL, fn);
  for (long k = 0; k < tr->n; k++) WG_RE(Y)[k] = tr->x[k * tr->nx + i];
  return 1;
}

static void push_state(lua_State *L, const double *x, int nx, const char *fn) {
  wg_mat *X = wg_newmat(L, nx, 1, WG_REAL, fn);
  memcpy(WG_RE(X), x, sizeof(double) * (size_t)nx);
}

/* Trajectory:at(k) -> t, x (k 1-based; negative counts from the end) */
static int traj_at(lua_State *L) {
  const char *fn = "Trajectory:at";
  wg_traj *tr = checktraj(L, 1, fn);
  lua_Integer k = luaL_checkinteger(L, 2);
  if (k < 0) k += tr->n + 1;
  if (k < 1 || k > tr->n) return wg_argerr(L, fn, 2, "point must be in 1..%ld, got %lld", tr->n, (long long)k);
  lua_pushnumber(L, tr->t[k - 1]);
  push_state(L, tr->x + (k - 1) * tr->nx, tr->nx, fn);
  return 2;
}

static int traj_last(lua_State *L) {
  const char *fn = "Trajectory:last";
  wg_traj *tr = checktraj(L, 1, fn);
  if (tr->n == 0) return wg_error(L, fn, "the trajectory is empty");
  lua_pushnumber(L, tr->t[tr->n - 1]);
  push_state(L, tr->x + (tr->n - 1) * tr->nx, tr->nx, fn);
  return 2;
}

static int traj_events(lua_State *L) {
  const char *fn = "Trajectory:events";
  wg_traj *tr = checktraj(L, 1, fn);
  lua_createtable(L, (int)tr->nev, 0);
  for (long e = 0; e < tr->nev; e++) {
    lua_createtable(L, 0, 5);
    lua_pushnumber(L, tr->ev[e].t);
    lua_setfield(L, -2, "t");
    lua_pushstring(L, tr->ev[e].index < 0 ? "poincare" : "switch");
    lua_setfield(L, -2, "kind");
    lua_pushinteger(L, tr->ev[e].index < 0 ? 0 : tr->ev[e].index + 1);
    lua_setfield(L, -2, "index");
    lua_pushinteger(L, tr->ev[e].dir);
    lua_setfield(L, -2, "dir");
    push_state(L, tr->ex + e * tr->nx, tr->nx, fn);
    lua_setfield(L, -2, "x");
    lua_rawseti(L, -2, e + 1);
  }
  return 1;
}

static void push_stats(lua_State *L, const wg_ode_stats *s) {
  lua_createtable(L, 0, 7);
  const struct { const char *k; long v; } f[] = {
      {"steps", s->steps}, {"rejected", s->rejected}, {"fevals", s->fevals}, {"jevals", s->jevals},
      {"lu", s->lu}, {"newton_fails", s->newton_fails}, {"events", s->events}};
  for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
    lua_pushinteger(L, f[i].v);
    lua_setfield(L, -2, f[i].k);
  }
}

static int traj_stats(lua_State *L) {
  push_stats(L, &checktraj(L, 1, "Trajectory:stats")->stats);
  return 1;
}

static const char *status_word(wg_status s) {
  switch (s) {
    case WG_OK: return "ok";
    case WG_EINTR: return "interrupted";
    case WG_ENOCONV: return "failed";
    case WG_ECALLBACK: return "callback failed";
    default: return "error";
  }
}

static int traj_status(lua_State *L) {
  wg_traj *tr = checktraj(L, 1, "Trajectory:status");
  lua_pushstring(L, status_word(tr->status));
  lua_pushstring(L, tr->reason);
  return 2;
}

static int traj_names(lua_State *L) {
  checktraj(L, 1, "Trajectory:names");
  lua_newtable(L);
  if (lua_getiuservalue(L, 1, TUV_NAMES) == LUA_TTABLE)
    for (int i = 1; i <= (int)luaL_len(L, -1); i++) {
      lua_geti(L, -1, i);
      lua_rawseti(L, -3, i);
    }
  lua_pop(L, 1);
  return 1;
}

static int traj_tostring(lua_State *L) {
  l_Traj *t = (l_Traj *)luaL_checkudata(L, 1, WG_TRAJ_MT);
  if (t->core == NULL) {
    lua_pushstring(L, "wagner.Trajectory (closed)");
    return 1;
  }
  wg_traj *tr = t->core;
  char buf[320];
  snprintf(buf, sizeof buf,
           "wagner.Trajectory: %ld points of %d states, t = %.6g .. %.6g; %ld events; %ld steps "
           "(%ld rejected), %ld f-evaluations; %s",
           tr->n, tr->nx, tr->n ? tr->t[0] : 0.0, tr->n ? tr->t[tr->n - 1] : 0.0, tr->nev,
           tr->stats.steps, tr->stats.rejected, tr->stats.fevals, status_word(tr->status));
  lua_pushstring(L, buf);
  return 1;
}

/* }====================================================================== */

/* {====================================================================== options */

static void progress_cb(void *ud, double t, double t0, double t1) {
  wg_progress *ps = ud;
  double frac = t1 > t0 ? (t - t0) / (t1 - t0) : 1.0;
  wg_progress_show(ps, "t = %.6g of %.6g (%3.0f%%)", t, t1, 100.0 * frac);
}

static const char *const ode_optnames[] = {
    "x0", "t", "method", "rtol", "atol", "h", "hmax", "max_steps", "beta", "gamma", "events",
    "event_tol", "poincare", "tout", "dt", "record_events", "progress", "partial", NULL};

/* The core's output grid (wg_ode_grid) for [t0, t1] with spacing dt, in a userdata pushed. */
static double *push_grid(lua_State *L, double t0, double t1, double dt, long *n, const char *fn) {
  wg_err err;
  wg_err_clear(&err);
  if (wg_ode_grid(t0, t1, dt, NULL, n, &err) != WG_OK) wg_raise(L, fn, &err);
  double *v = (double *)lua_newuserdatauv(L, sizeof(double) * (size_t)*n, 0);
  wg_ode_grid(t0, t1, dt, v, n, &err);
  return v;
}

/* Reads the options at idx into o; tout (if given) is stored in a userdata pushed on the stack
 * (so it lives as long as the caller keeps it). Returns 1 when tout was pushed. */
static int read_opts(lua_State *L, int idx, int sysidx, int nx, wg_ode_opts *o, double *t0,
                     double *t1, const char *fn, int check) {
  wg_ode_opts_default(o);
  if (check) wg_checkoptions(L, idx, fn, ode_optnames);
  if (lua_getfield(L, idx, "method") != LUA_TNIL) {
    const char *m = lua_tostring(L, -1);
    int k = m ? wg_ode_method_from_name(m) : -1;
    if (k < 0) {
      char list[200] = "";
      size_t used = 0;
      for (int i = 0; i < WG_ODE_METHOD_COUNT; i++)
        used += (size_t)snprintf(list + used, sizeof list - used, "%s%s", i ? ", " : "",
                                 wg_ode_method_name((wg_ode_method)i));
      wg_error(L, fn, "unknown method '%s' (methods: %s)", m ? m : luaL_typename(L, -1), list);
    }
    o->method = (wg_ode_method)k;
  }
  lua_pop(L, 1);
  o->rtol = wg_optnumber(L, idx, "rtol", o->rtol, fn);
  o->atol = wg_optnumber(L, idx, "atol", o->atol, fn);
  o->h = wg_optnumber(L, idx, "h", o->h, fn);
  o->hmax = wg_optnumber(L, idx, "hmax", o->hmax, fn);
  o->max_steps = (long)wg_optinteger(L, idx, "max_steps", o->max_steps, fn);
  o->newmark_beta = wg_optnumber(L, idx, "beta", o->newmark_beta, fn);
  o->newmark_gamma = wg_optnumber(L, idx, "gamma", o->newmark_gamma, fn);
  o->events = wg_optbool(L, idx, "events", o->events, fn);
  o->event_tol = wg_optnumber(L, idx, "event_tol", o->event_tol, fn);
  o->record_events_in_output = wg_optbool(L, idx, "record_events", 0, fn);
  /* interval */
  *t0 = 0.0;
  *t1 = NAN;
  int ty = lua_getfield(L, idx, "t");
  if (ty == LUA_TNUMBER) {
    *t1 = lua_tonumber(L, -1);
  } else if (ty == LUA_TTABLE && luaL_len(L, -1) == 2) {
    lua_geti(L, -1, 1);
    lua_geti(L, -2, 2);
    *t0 = lua_tonumber(L, -2);
    *t1 = lua_tonumber(L, -1);
    lua_pop(L, 2);
  } else if (ty != LUA_TNIL || sysidx != 0) {
    wg_error(L, fn, "option 't' must be the end time or {t0, t1}, got %s", luaL_typename(L, -1));
  }
  lua_pop(L, 1);
  if (sysidx != 0 && (!isfinite(*t0) || !isfinite(*t1) || !(*t1 > *t0)))
    wg_error(L, fn, "option 't' must give t0 < t1, got t0 = %g, t1 = %g", *t0, *t1);
  /* Poincare section */
  if (lua_getfield(L, idx, "poincare") != LUA_TNIL) {
    int p = lua_gettop(L);
    if (!lua_istable(L, p)) wg_error(L, fn, "option 'poincare' must be {state = , value = , dir = }");
    static const char *const pk[] = {"state", "value", "dir", NULL};
    wg_checkoptions(L, p, fn, pk);
    lua_getfield(L, p, "state");
    if (lua_type(L, -1) == LUA_TNUMBER) {
      lua_Integer i = lua_tointeger(L, -1);
      if (i < 1 || i > nx) wg_error(L, fn, "poincare.state must be in 1..%d, got %lld", nx, (long long)i);
      o->poincare_index = (int)i - 1;
    } else if (lua_type(L, -1) == LUA_TSTRING && sysidx != 0) {
      wg_sysnames(L, sysidx);
      int r = -1;
      for (int i = 1; i <= (int)luaL_len(L, -1) && r < 0; i++) {
        lua_geti(L, -1, i);
        if (strcmp(lua_tostring(L, -1), lua_tostring(L, -3)) == 0) r = i - 1;
        lua_pop(L, 1);
      }
      if (r < 0) wg_error(L, fn, "poincare.state: no state named '%s'", lua_tostring(L, -2));
      lua_pop(L, 1);
      o->poincare_index = r;
    } else {
      wg_error(L, fn, "poincare.state must be a state number or name");
    }
    lua_pop(L, 1);
    o->poincare_value = wg_optnumber(L, p, "value", o->poincare_value, fn);
    o->poincare_dir = (int)wg_optinteger(L, p, "dir", o->poincare_dir, fn);
    if (o->poincare_dir < -1 || o->poincare_dir > 1)
      wg_error(L, fn, "poincare.dir must be 1, -1 or 0, got %d", o->poincare_dir);
  }
  lua_pop(L, 1);
  /* output times: tout = list/vector, or dt = spacing */
  int pushed = 0;
  double dt = wg_optnumber(L, idx, "dt", 0.0, fn);
  int has_tout = lua_getfield(L, idx, "tout") != LUA_TNIL;
  if (has_tout && dt > 0.0) wg_error(L, fn, "give either 'tout' or 'dt', not both");
  if (has_tout) {
    int n;
    double *v = wg_checknumbers(L, -1, "tout", &n, fn);
    for (int i = 1; i < n; i++)
      if (!(v[i] > v[i - 1])) wg_error(L, fn, "tout must increase, but tout[%d] = %g after %g", i + 1, v[i], v[i - 1]);
    o->tout = v;
    o->ntout = n;
    lua_remove(L, -2);
    pushed = 1;
  } else {
    lua_pop(L, 1);
    if (dt < 0.0) wg_error(L, fn, "option 'dt' must be > 0, got %g", dt);
    if (dt > 0.0 && sysidx != 0) {
      o->tout = push_grid(L, *t0, *t1, dt, &o->ntout, fn);
      pushed = 1;
    }
  }
  return pushed;
}

/* }====================================================================== */

/* {====================================================================== Ode stepper */

typedef struct l_Ode {
  wg_ode *core;
  wg_progress ps; /* the stepper's progress callback points here (userdata memory is stable) */
} l_Ode;

enum { OUV_SYS = 1, OUV_TOUT, OUV_COUNT = OUV_TOUT };

static int ode_gc(lua_State *L) {
  l_Ode *o = (l_Ode *)luaL_checkudata(L, 1, WG_ODE_MT);
  wg_ode_free(o->core);
  o->core = NULL;
  return 0;
}

static l_Ode *checkode(lua_State *L, int idx, const char *fn) {
  return (l_Ode *)wg_checkobj(L, idx, WG_ODE_MT, fn);
}

/* makes the Ode userdata for the system at 1 and the options at 2; leaves it on the top */
/* Ctrl-C: the work done so far is kept where the user can fetch it
 * (wagner.ode.interrupted()), and the call raises, whatever `partial` says: in the wagner
 * executable an interrupt stays armed until the call ends, so a returned result would be lost
 * to the "interrupted!" of the next instruction anyway. The trajectory userdata is the one at
 * the top of the caller's frame that owns tr (found by pointer among the stack slots). */
static void keep_interrupted(lua_State *L, wg_traj *tr, wg_err *err) {
  for (int i = lua_gettop(L); i >= 1; i--) {
    l_Traj *t = (l_Traj *)luaL_testudata(L, i, WG_TRAJ_MT);
    if (t != NULL && t->core == tr) {
      tr->status = WG_EINTR;
      snprintf(tr->reason, sizeof tr->reason, "%s", err->msg);
      lua_pushvalue(L, i);
      lua_setfield(L, LUA_REGISTRYINDEX, "wagner.ode.interrupted");
      break;
    }
  }
  size_t len = strlen(err->msg);
  snprintf(err->msg + len, sizeof err->msg - len,
           " (the %ld points computed are in wagner.ode.interrupted())", tr->n);
}

/* wagner.ode.interrupted() -> the trajectory of the last interrupted integration, or nil */
static int ode_interrupted(lua_State *L) {
  lua_getfield(L, LUA_REGISTRYINDEX, "wagner.ode.interrupted");
  return 1;
}

static l_Ode *make_ode(lua_State *L, const char *fn, double *t0, double *t1, int need_t) {
  wg_system *s = wg_checksystem(L, 1, fn);
  luaL_checktype(L, 2, LUA_TTABLE);
  l_Ode *u = (l_Ode *)lua_newuserdatauv(L, sizeof *u, OUV_COUNT);
  memset(u, 0, sizeof *u);
  luaL_setmetatable(L, WG_ODE_MT);
  int ud = lua_gettop(L);
  lua_pushvalue(L, 1);
  lua_setiuservalue(L, ud, OUV_SYS);
  wg_ode_opts o;
  if (read_opts(L, 2, need_t ? 1 : 0, s->nx, &o, t0, t1, fn, 1)) lua_setiuservalue(L, ud, OUV_TOUT);
  if (wg_optbool(L, 2, "progress", 1, fn) && wg_progress_start(&u->ps, fn)) {
    o.progress = progress_cb;
    o.progress_ud = &u->ps;
  }
  wg_err err;
  u->core = wg_ode_new(s, &o, &err);
  if (u->core == NULL) wg_raise(L, fn, &err);
  return u;
}

static void name_traj(lua_State *L, int traj, int sys) {
  wg_sysnames(L, sys);
  lua_setiuservalue(L, traj, TUV_NAMES);
  lua_pushinteger(L, wg_checksystem(L, sys, "wagner.ode")->n2);
  lua_setiuservalue(L, traj, TUV_INFO);
}

/* The one partial-result rule of an integration that ended with st: OK returns; Ctrl-C keeps the
 * points (keep_interrupted) and raises; another failure raises, or with `partial` is recorded on
 * the trajectory (status and reason) that the call then returns. */
static void end_run(lua_State *L, wg_traj *tr, wg_status st, wg_err *err, int partial,
                    const char *fn) {
  if (st == WG_OK) return;
  if (st == WG_EINTR && tr != NULL) keep_interrupted(L, tr, err);
  if (!partial || st == WG_EINTR || tr == NULL) wg_raise(L, fn, err);
  tr->status = st;
  snprintf(tr->reason, sizeof tr->reason, "%s", err->msg);
}

/* runs init (when x0 given) and advance with the system bound; on a failure either raises or
 * (partial) records the status in the trajectory */
static void run(lua_State *L, int sysidx, l_Ode *u, wg_traj *tr, int have_x0, double t0,
                const double *x0, double t1, int partial, const char *fn) {
  wg_err err;
  wg_err_clear(&err);
  wg_progress_start(&u->ps, fn);
  wg_sysbind(L, sysidx, fn);
  wg_status st = WG_OK;
  if (have_x0) st = wg_ode_init(u->core, t0, x0, &err);
  if (st == WG_OK) st = wg_ode_advance(u->core, t1, tr, &err);
  wg_progress_end(&u->ps);
  /* a fresh start: the trajectory's statistics include the start-up (first-step estimate) */
  if (have_x0 && tr != NULL) tr->stats = *wg_ode_get_stats(u->core);
  /* re-raises a Lua callback's error; Ctrl-C inside a Lua vector field counts as the interrupt */
  char where[64];
  snprintf(where, sizeof where, "at t = %.10g", wg_ode_time(u->core));
  st = wg_sysunbind_status(L, sysidx, st, &err, where);
  end_run(L, tr, st, &err, partial, fn);
}

/* wagner.ode.solve(sys, {x0 = , t = {t0, t1}, method = , ...}) -> Trajectory */
static int ode_solve(lua_State *L) {
  const char *fn = "wagner.ode.solve";
  wg_checknargs(L, 2, fn);
  double t0, t1;
  l_Ode *u = make_ode(L, fn, &t0, &t1, 1);
  wg_system *s = wg_checksystem(L, 1, fn);
  double *x0 = lua_newuserdatauv(L, sizeof(double) * (size_t)s->nx, 0);
  if (lua_getfield(L, 2, "x0") == LUA_TNIL) return wg_error(L, fn, "option 'x0' (the initial state) is required");
  wg_checkstate(L, -1, 1, s->nx, x0, fn, "x0");
  lua_pop(L, 1);
  int partial = wg_optbool(L, 2, "partial", 0, fn);
  l_Traj *t = newtraj(L, s->nx, fn);
  int ti = lua_gettop(L);
  name_traj(L, ti, 1);
  run(L, 1, u, t->core, 1, t0, x0, t1, partial, fn);
  lua_pushvalue(L, ti);
  return 1;
}

/* wagner.ode.new(sys, opts) -> Ode (opts as for solve, without x0 and t) */
static int ode_new(lua_State *L) {
  const char *fn = "wagner.ode.new";
  wg_checknargs(L, 2, fn);
  luaL_checktype(L, 2, LUA_TTABLE);
  static const char *const not_here[] = {"x0", "t", "dt", "partial", NULL};
  static const char *const why[] = {"give it to ode:init(t0, x0)", "give the end to ode:advance(t1)",
                                    "it needs the interval: use tout", "advance raises on failure",
                                    NULL};
  for (int i = 0; not_here[i] != NULL; i++)
    if (lua_getfield(L, 2, not_here[i]) != LUA_TNIL)
      return wg_error(L, fn, "option '%s' does not apply to a stepper (%s)", not_here[i], why[i]);
    else
      lua_pop(L, 1);
  double t0, t1;
  make_ode(L, fn, &t0, &t1, 0);
  return 1;
}

/* Ode:init(t0, x0) */
static int ode_init(lua_State *L) {
  const char *fn = "Ode:init";
  l_Ode *u = checkode(L, 1, fn);
  double t0 = luaL_checknumber(L, 2);
  wg_checknargs(L, 3, fn);
  lua_settop(L, 3);
  lua_getiuservalue(L, 1, OUV_SYS);
  int sys = lua_gettop(L);
  wg_system *s = wg_checksystem(L, sys, fn);
  double *x0 = lua_newuserdatauv(L, sizeof(double) * (size_t)s->nx, 0);
  wg_checkstate(L, 3, sys, s->nx, x0, fn, "x0");
  if (!isfinite(t0)) return wg_argerr(L, fn, 2, "t0 must be finite, got %g", t0);
  wg_err err;
  wg_sysbind(L, sys, fn);
  wg_status st = wg_ode_init(u->core, t0, x0, &err);
  wg_sysunbind(L, sys);
  if (st != WG_OK) return wg_raise(L, fn, &err);
  lua_settop(L, 1);
  return 1;
}

/* Ode:advance(t1 [, traj]) -> the trajectory (a new one, or traj appended to) */
static int ode_advance(lua_State *L) {
  const char *fn = "Ode:advance";
  l_Ode *u = checkode(L, 1, fn);
  double t1 = luaL_checknumber(L, 2);
  wg_checknargs(L, 3, fn);
  lua_settop(L, 3);
  lua_getiuservalue(L, 1, OUV_SYS);
  int sys = lua_gettop(L);
  wg_system *s = wg_checksystem(L, sys, fn);
  wg_traj *tr;
  int ti;
  if (!lua_isnoneornil(L, 3)) {
    tr = checktraj(L, 3, fn);
    if (tr->nx != s->nx) return wg_argerr(L, fn, 3, "the trajectory has %d states, the system %d", tr->nx, s->nx);
    ti = 3;
  } else {
    tr = newtraj(L, s->nx, fn)->core;
    ti = lua_gettop(L);
    name_traj(L, ti, sys);
  }
  if (!(t1 > wg_ode_time(u->core)))
    return wg_argerr(L, fn, 2, "t1 must be after the current time %.10g, got %.10g",
                     wg_ode_time(u->core), t1);
  run(L, sys, u, tr, 0, 0.0, NULL, t1, 0, fn);
  lua_pushvalue(L, ti);
  return 1;
}

static int ode_time(lua_State *L) {
  lua_pushnumber(L, wg_ode_time(checkode(L, 1, "Ode:time")->core));
  return 1;
}

static int ode_state(lua_State *L) {
  const char *fn = "Ode:state";
  l_Ode *u = checkode(L, 1, fn);
  lua_getiuservalue(L, 1, OUV_SYS);
  wg_system *s = wg_checksystem(L, -1, fn);
  push_state(L, wg_ode_state(u->core), s->nx, fn);
  return 1;
}

static int ode_stats(lua_State *L) {
  push_stats(L, wg_ode_get_stats(checkode(L, 1, "Ode:stats")->core));
  return 1;
}

/* }====================================================================== */

/* {====================================================================== LCO, spectrum */

static void free_lco(void *p) { wg_lco_result_free((wg_lco_result *)p); }
static void free_spectrum(void *p) { wg_spectrum_free((wg_spectrum *)p); }


/* Trajectory:lco{t_skip = , state = , tol = , npeaks = , decay_tol = , poincare = true} */
static int traj_lco(lua_State *L) {
  const char *fn = "Trajectory:lco";
  wg_traj *tr = checktraj(L, 1, fn);
  static const char *const allowed[] = {"t_skip", "state", "tol", "npeaks", "decay_tol",
                                        "poincare", NULL};
  if (!lua_isnoneornil(L, 2)) luaL_checktype(L, 2, LUA_TTABLE);
  wg_checkoptions(L, 2, fn, allowed);
  wg_checknargs(L, 2, fn);
  wg_lco_opts o;
  wg_lco_opts_default(&o);
  o.t_skip = wg_optnumber(L, 2, "t_skip", o.t_skip, fn);
  o.tol = wg_optnumber(L, 2, "tol", o.tol, fn);
  o.npeaks = (int)wg_optinteger(L, 2, "npeaks", o.npeaks, fn);
  o.decay_tol = wg_optnumber(L, 2, "decay_tol", o.decay_tol, fn);
  if (!lua_isnoneornil(L, 2) && lua_getfield(L, 2, "state") != LUA_TNIL) {
    o.state = state_arg(L, 1, lua_gettop(L), tr->nx, fn);
    lua_pop(L, 1);
  } else {
    if (!lua_isnoneornil(L, 2)) lua_pop(L, 1);
    lua_getiuservalue(L, 1, TUV_INFO); /* the coordinates, for the core's choice of state */
    o.ncoord = (int)lua_tointeger(L, -1);
    lua_pop(L, 1);
  }
  if (!lua_isnoneornil(L, 2) && wg_optbool(L, 2, "poincare", 0, fn)) {
    double *ev = lua_newuserdatauv(L, sizeof(double) * (size_t)(tr->nev + 1), 0);
    long ne = 0;
    for (long e = 0; e < tr->nev; e++)
      if (tr->ev[e].index < 0) ev[ne++] = tr->ev[e].t;
    if (ne < 2) return wg_error(L, fn, "poincare = true, but the trajectory has %ld Poincare events (integrate with the poincare option)", ne);
    o.events = ev;
    o.nevents = ne;
  }
  wg_box *b = wg_pushbox(L, free_lco);
  wg_err err;
  wg_lco_result *r = NULL;
  wg_status st = wg_lco_analyze(tr->n, tr->t, tr->nx, tr->x, &o, &r, &err);
  b->p = r;
  if (st != WG_OK) return wg_raise(L, fn, &err);
  lua_getiuservalue(L, 1, TUV_NAMES);
  int names = lua_istable(L, -1) ? lua_gettop(L) : 0;
  lua_createtable(L, 0, 20);
  lua_pushstring(L, wg_lco_kind_name(r->kind));
  lua_setfield(L, -2, "kind");
  const struct { const char *k; double v; } num[] = {
      {"period", r->period}, {"freq", r->freq}, {"omega", r->omega}, {"t_skip", r->t_skip},
      {"rel_change", r->rel_change}, {"decay_tol", r->decay_tol}};
  for (size_t i = 0; i < sizeof num / sizeof num[0]; i++) {
    lua_pushnumber(L, num[i].v);
    lua_setfield(L, -2, num[i].k);
  }
  lua_pushinteger(L, r->ncycles);
  lua_setfield(L, -2, "ncycles");
  lua_pushinteger(L, r->ncycles_fit);
  lua_setfield(L, -2, "ncycles_fit");
  lua_pushinteger(L, r->state + 1);
  lua_setfield(L, -2, "state");
  lua_pushboolean(L, r->folded);
  lua_setfield(L, -2, "folded");
  lua_pushstring(L, r->reason);
  lua_setfield(L, -2, "reason");
  wg_push_perstate(L, r->xmax, r->nx, names);
  lua_setfield(L, -2, "max");
  wg_push_perstate(L, r->xmin, r->nx, names);
  lua_setfield(L, -2, "min");
  wg_push_perstate(L, r->amp, r->nx, names);
  lua_setfield(L, -2, "amp");
  wg_push_perstate(L, r->mean, r->nx, names);
  lua_setfield(L, -2, "mean");
  wg_push_perstate(L, r->peaks, r->npeaks, 0);
  lua_setfield(L, -2, "peaks");
  wg_push_perstate(L, r->troughs, r->npeaks, 0);
  lua_setfield(L, -2, "troughs");
  return 1;
}

static void push_spectrum(lua_State *L, const wg_spectrum *sp, const char *fn) {
  lua_createtable(L, 0, 8);
  wg_mat *F = wg_newmat(L, (int)sp->nf, 1, WG_REAL, fn);
  memcpy(WG_RE(F), sp->freq, sizeof(double) * (size_t)sp->nf);
  lua_setfield(L, -2, "freq");
  wg_mat *A = wg_newmat(L, (int)sp->nf, 1, WG_REAL, fn);
  memcpy(WG_RE(A), sp->amp, sizeof(double) * (size_t)sp->nf);
  lua_setfield(L, -2, "amp");
  lua_pushnumber(L, sp->freq_peak);
  lua_setfield(L, -2, "freq_peak");
  lua_pushnumber(L, sp->amp_peak);
  lua_setfield(L, -2, "amp_peak");
  lua_pushnumber(L, sp->df);
  lua_setfield(L, -2, "df");
  lua_pushnumber(L, sp->dt);
  lua_setfield(L, -2, "dt");
  lua_pushinteger(L, sp->nsamples);
  lua_setfield(L, -2, "nsamples");
}

static void spectrum_opts(lua_State *L, int idx, wg_spectrum_opts *o, const char *fn) {
  static const char *const allowed[] = {"hann", "remove_mean", "resample", "n", "t_skip", NULL};
  wg_spectrum_opts_default(o);
  if (lua_isnoneornil(L, idx)) return;
  luaL_checktype(L, idx, LUA_TTABLE);
  wg_checkoptions(L, idx, fn, allowed);
  o->hann = wg_optbool(L, idx, "hann", o->hann, fn);
  o->remove_mean = wg_optbool(L, idx, "remove_mean", o->remove_mean, fn);
  o->resample = wg_optbool(L, idx, "resample", o->resample, fn);
  o->nresample = (long)wg_optinteger(L, idx, "n", o->nresample, fn);
  if (o->nresample > 0) o->resample = 1;
}

/* Trajectory:spectrum(state [, {t_skip = , hann = , remove_mean = , resample = , n = }]) */
static int traj_spectrum(lua_State *L) {
  const char *fn = "Trajectory:spectrum";
  wg_traj *tr = checktraj(L, 1, fn);
  int i = state_arg(L, 1, 2, tr->nx, fn);
  double tskip = -INFINITY;
  if (lua_istable(L, 3)) tskip = wg_optnumber(L, 3, "t_skip", -INFINITY, fn);
  wg_spectrum_opts o;
  spectrum_opts(L, 3, &o, fn);
  long k0 = 0;
  while (k0 < tr->n && tr->t[k0] < tskip) k0++;
  wg_box *b = wg_pushbox(L, free_spectrum);
  wg_err err;
  wg_spectrum *sp = NULL;
  wg_status st = wg_spectrum_compute(tr->n - k0, tr->t + k0, tr->x + k0 * tr->nx + i, tr->nx, &o,
                                     &sp, &err);
  b->p = sp;
  if (st != WG_OK) return wg_raise(L, fn, &err);
  push_spectrum(L, sp, fn);
  return 1;
}

/* wagner.signal.spectrum(t, y [, opts]) */
static int sig_spectrum(lua_State *L) {
  const char *fn = "wagner.signal.spectrum";
  wg_checknargs(L, 3, fn);
  wg_spectrum_opts o;
  spectrum_opts(L, 3, &o, fn); /* before the number lists are pushed above it */
  lua_settop(L, 3);
  int nt, ny;
  double *t = wg_checknumbers(L, 1, "t", &nt, fn);
  double *y = wg_checknumbers(L, 2, "y", &ny, fn);
  if (nt != ny) return wg_error(L, fn, "t and y must have the same length, got %d and %d", nt, ny);
  wg_box *b = wg_pushbox(L, free_spectrum);
  wg_err err;
  wg_spectrum *sp = NULL;
  wg_status st = wg_spectrum_compute(nt, t, y, 1, &o, &sp, &err);
  b->p = sp;
  if (st != WG_OK) return wg_raise(L, fn, &err);
  push_spectrum(L, sp, fn);
  return 1;
}

/* wagner.signal.lco(t, X [, opts]): LCO analysis of plain data (t list, X n x nx Matrix) */
static int sig_lco(lua_State *L) {
  const char *fn = "wagner.signal.lco";
  wg_checknargs(L, 3, fn);
  lua_settop(L, 3);
  int nt;
  double *t = wg_checknumbers(L, 1, "t", &nt, fn);
  wg_mat *X = wg_checkmat(L, 2, fn);
  if (X->kind != WG_REAL || X->m != nt)
    return wg_argerr(L, fn, 2, "X must be a real %d x nx matrix (one row per time), got %dx%d", nt, X->m, X->n);
  l_Traj *tr = newtraj(L, X->n, fn);
  wg_err err;
  for (int k = 0; k < nt; k++) {
    double row[64], *r = row;
    if (X->n > 64) r = lua_newuserdatauv(L, sizeof(double) * (size_t)X->n, 0);
    for (int i = 0; i < X->n; i++) r[i] = WG_AT(X, k, i);
    if (wg_traj_push(tr->core, t[k], r, &err) != WG_OK) return wg_raise(L, fn, &err);
    if (X->n > 64) lua_pop(L, 1);
  }
  /* Trajectory:lco(traj, opts): the trajectory to slot 1, the options to slot 2 */
  lua_copy(L, -1, 1);
  lua_copy(L, 3, 2);
  lua_settop(L, lua_isnil(L, 2) ? 1 : 2);
  return traj_lco(L);
}

/* }====================================================================== */

/* {====================================================================== DDE */

typedef struct dde_cb {
  lua_State *L;
  int f, hist, xt, xdt, p, errslot; /* stack slots */
  int nx, nd, failed;
} dde_cb;

static void fill(lua_State *L, int tab, const double *x, int n) {
  for (int i = 0; i < n; i++) {
    lua_pushnumber(L, x[i]);
    lua_rawseti(L, tab, i + 1);
  }
}

static wg_status dde_f(void *ud, double t, const double *x, const double *xd, double *dx, wg_err *err) {
  dde_cb *c = ud;
  lua_State *L = c->L;
  if (!lua_checkstack(L, 8)) return wg_err_set(err, WG_ENOMEM, "Lua stack overflow");
  lua_pushvalue(L, c->f);
  lua_pushnumber(L, t);
  fill(L, c->xt, x, c->nx);
  lua_pushvalue(L, c->xt);
  for (int j = 0; j < c->nd; j++) {
    lua_rawgeti(L, c->xdt, j + 1);
    fill(L, lua_gettop(L), xd + (size_t)j * c->nx, c->nx);
    lua_pop(L, 1);
  }
  lua_pushvalue(L, c->xdt);
  lua_pushvalue(L, c->p);
  if (!wg_cb_pcall(L, 4, 1)) { /* the one trampoline (l_util.c) */
    lua_replace(L, c->errslot);
    c->failed = 1;
    return wg_err_set(err, WG_ECALLBACK, "the Lua function f raised an error");
  }
  return wg_cb_read(L, "f", dx, c->nx, 1, err);
}

static wg_status dde_hist(void *ud, double t, double *x, wg_err *err) {
  dde_cb *c = ud;
  lua_State *L = c->L;
  if (lua_isfunction(L, c->hist)) {
    lua_pushvalue(L, c->hist);
    lua_pushnumber(L, t);
    if (!wg_cb_pcall(L, 1, 1)) {
      lua_replace(L, c->errslot);
      c->failed = 1;
      return wg_err_set(err, WG_ECALLBACK, "the Lua history function raised an error");
    }
    return wg_cb_read(L, "history", x, c->nx, 1, err);
  }
  lua_pushvalue(L, c->hist);
  return wg_cb_read(L, "history", x, c->nx, 1, err);
}

/* wagner.ode.dde{nx = , delays = {...}, f = function(t, x, xd, p), history = f(t) | list,
 *                t = {t0, t1}, params = {}, rtol, atol, h, hmax, max_steps, tout, dt, names} */
static int ode_dde(lua_State *L) {
  const char *fn = "wagner.ode.dde";
  wg_checknargs(L, 1, fn);
  luaL_checktype(L, 1, LUA_TTABLE);
  static const char *const allowed[] = {"nx", "delays", "f", "history", "t", "params", "rtol",
                                        "atol", "h", "hmax", "max_steps", "tout", "dt", "names",
                                        "method", "partial", NULL};
  wg_checkoptions(L, 1, fn, allowed);
  int nx = (int)wg_optinteger(L, 1, "nx", 0, fn);
  if (nx < 1) return wg_error(L, fn, "field 'nx' must be >= 1, got %d", nx);
  lua_getfield(L, 1, "delays");
  int nd;
  double *tau = wg_checknumbers(L, -1, "delays", &nd, fn);
  if (nd < 1) return wg_error(L, fn, "field 'delays' must list at least one delay");
  for (int j = 0; j < nd; j++)
    if (!(tau[j] > 0.0)) return wg_error(L, fn, "delays[%d] must be > 0, got %g", j + 1, tau[j]);
  if (lua_getfield(L, 1, "f") != LUA_TFUNCTION)
    return wg_error(L, fn, "field 'f' must be a function f(t, x, xd, p), got %s", luaL_typename(L, -1));
  int f = lua_gettop(L);
  int th = lua_getfield(L, 1, "history");
  if (th != LUA_TFUNCTION && th != LUA_TTABLE && wg_testmat(L, -1) == NULL && th != LUA_TNUMBER)
    return wg_error(L, fn, "field 'history' must be a function of t or a constant state, got %s",
                    luaL_typename(L, -1));
  int hist = lua_gettop(L);
  /* x table, xd = list of nd tables, params */
  lua_createtable(L, nx, 0);
  int xt = lua_gettop(L);
  lua_createtable(L, nd, 0);
  int xdt = lua_gettop(L);
  for (int j = 1; j <= nd; j++) {
    lua_createtable(L, nx, 0);
    lua_rawseti(L, xdt, j);
  }
  if (lua_getfield(L, 1, "params") == LUA_TNIL) {
    lua_pop(L, 1);
    lua_newtable(L);
  }
  int p = lua_gettop(L);
  lua_pushnil(L);
  int errslot = lua_gettop(L);
  wg_ode_opts o;
  double t0, t1;
  read_opts(L, 1, 0, nx, &o, &t0, &t1, fn, 0); /* a dt grid is made below, tout stays pushed */
  if (!isfinite(t1) || !(t1 > t0)) return wg_error(L, fn, "field 't' must give t0 < t1");
  if (o.ntout == 0) {
    double dt = wg_optnumber(L, 1, "dt", 0.0, fn);
    if (dt > 0.0) o.tout = push_grid(L, t0, t1, dt, &o.ntout, fn);
  }
  int partial = wg_optbool(L, 1, "partial", 0, fn);
  l_Traj *tr = newtraj(L, nx, fn);
  int ti = lua_gettop(L);
  if (lua_getfield(L, 1, "names") == LUA_TTABLE) lua_setiuservalue(L, ti, TUV_NAMES);
  else lua_pop(L, 1);
  dde_cb c = {L, f, hist, xt, xdt, p, errslot, nx, nd, 0};
  wg_dde prob = {nx, nd, tau, dde_f, dde_hist, &c};
  wg_err err;
  wg_err_clear(&err);
  wg_status st = wg_dde_solve(&prob, t0, t1, &o, tr->core, &err);
  if (c.failed) {
    lua_pushvalue(L, errslot);
    return lua_error(L);
  }
  end_run(L, tr->core, st, &err, partial, fn);
  lua_pushvalue(L, ti);
  return 1;
}

/* }====================================================================== */

/* core.stderr_isatty() -> whether stderr is a terminal (progress lines of the Lua layer) */
static int l_stderr_isatty(lua_State *L) {
  lua_pushboolean(L, isatty(STDERR_FILENO));
  return 1;
}

/* wagner.walltime() -> seconds of a monotonic wall clock (for benchmarks) */
static int l_walltime(lua_State *L) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  lua_pushnumber(L, (double)t.tv_sec + 1e-9 * (double)t.tv_nsec);
  return 1;
}

static int ode_methods_list(lua_State *L) {
  lua_createtable(L, WG_ODE_METHOD_COUNT, 0);
  for (int i = 0; i < WG_ODE_METHOD_COUNT; i++) {
    lua_pushstring(L, wg_ode_method_name((wg_ode_method)i));
    lua_rawseti(L, -2, i + 1);
  }
  return 1;
}

/* {====================================================================== table form */

static void push_numbers(lua_State *L, const double *v, long n) {
  lua_createtable(L, (int)n, 0);
  for (long k = 0; k < n; k++) {
    lua_pushnumber(L, v[k]);
    lua_rawseti(L, -2, k + 1);
  }
}

/* Trajectory:to_table() -> the plain-table form (docs/methods/integrators.md, "Trajectory
 * files"): format, version, nx, ncoord, names, t, x (point-major), events, stats, status,
 * code, reason. */
static int traj_to_table(lua_State *L) {
  const char *fn = "Trajectory:to_table";
  wg_checknargs(L, 1, fn);
  wg_traj *tr = checktraj(L, 1, fn);
  lua_createtable(L, 0, 13);
  lua_pushliteral(L, "wagner.Trajectory");
  lua_setfield(L, -2, "format");
  lua_pushinteger(L, 1);
  lua_setfield(L, -2, "version");
  lua_pushinteger(L, tr->nx);
  lua_setfield(L, -2, "nx");
  lua_getiuservalue(L, 1, TUV_INFO);
  lua_pushinteger(L, lua_tointeger(L, -1));
  lua_setfield(L, -3, "ncoord");
  lua_pop(L, 1);
  traj_names(L);
  lua_setfield(L, -2, "names");
  push_numbers(L, tr->t, tr->n);
  lua_setfield(L, -2, "t");
  push_numbers(L, tr->x, tr->n * tr->nx);
  lua_setfield(L, -2, "x");
  lua_createtable(L, (int)tr->nev, 0);
  for (long e = 0; e < tr->nev; e++) {
    const wg_ode_event *v = &tr->ev[e];
    lua_createtable(L, 0, 5);
    lua_pushnumber(L, v->t);
    lua_setfield(L, -2, "t");
    lua_pushinteger(L, v->index + 1); /* 0: the Poincare section */
    lua_setfield(L, -2, "index");
    lua_pushinteger(L, v->dir);
    lua_setfield(L, -2, "dir");
    lua_pushinteger(L, v->pos + 1); /* 0: not in the output */
    lua_setfield(L, -2, "pos");
    push_numbers(L, tr->ex + e * tr->nx, tr->nx);
    lua_setfield(L, -2, "x");
    lua_rawseti(L, -2, e + 1);
  }
  lua_setfield(L, -2, "events");
  push_stats(L, &tr->stats);
  lua_setfield(L, -2, "stats");
  lua_pushstring(L, status_word(tr->status));
  lua_setfield(L, -2, "status");
  lua_pushinteger(L, (lua_Integer)tr->status);
  lua_setfield(L, -2, "code");
  lua_pushstring(L, tr->reason);
  lua_setfield(L, -2, "reason");
  return 1;
}

/* t.key as an integer in [lo, hi] (absent: def); the message names the field. */
static long tab_integer(lua_State *L, int t, const char *key, long def, long lo, long hi,
                        const char *fn) {
  int ty = lua_getfield(L, t, key);
  long v = def;
  if (ty != LUA_TNIL) {
    if (!lua_isinteger(L, -1))
      wg_error(L, fn, "field '%s' must be an integer, got %s", key,
               ty == LUA_TNUMBER ? lua_tostring(L, -1) : luaL_typename(L, -1));
    lua_Integer x = lua_tointeger(L, -1);
    if (x < lo || x > hi)
      wg_error(L, fn, "field '%s' must be in [%ld, %ld], got %lld", key, lo, hi, (long long)x);
    v = (long)x;
  }
  lua_pop(L, 1);
  return v;
}

/* wagner.ode.from_table(t) -> Trajectory, from the form Trajectory:to_table gives. */
static int ode_from_table(lua_State *L) {
  const char *fn = "wagner.ode.from_table";
  wg_checknargs(L, 1, fn);
  if (!lua_istable(L, 1)) return wg_argerr(L, fn, 1, "table expected, got %s", luaL_typename(L, 1));
  lua_settop(L, 1);
  if (lua_getfield(L, 1, "format") != LUA_TSTRING || strcmp(lua_tostring(L, -1), "wagner.Trajectory") != 0)
    return wg_error(L, fn, "field 'format' must be \"wagner.Trajectory\" (not a trajectory)");
  lua_pop(L, 1);
  long version = tab_integer(L, 1, "version", 0, 1, 1, fn);
  (void)version;
  int nx = (int)tab_integer(L, 1, "nx", 0, 1, 1000000, fn);
  int ncoord = (int)tab_integer(L, 1, "ncoord", 0, 0, nx, fn);
  int n, nxx;
  lua_getfield(L, 1, "t");
  const double *t = wg_checknumbers(L, -1, "t", &n, fn); /* 3 */
  lua_getfield(L, 1, "x");
  const double *x = wg_checknumbers(L, -1, "x", &nxx, fn); /* 5 */
  if ((long)nxx != (long)n * nx)
    return wg_error(L, fn, "x has %d numbers, but %d points of %d states need %ld", nxx, n, nx,
                    (long)n * nx);
  int names = 0;
  if (lua_getfield(L, 1, "names") == LUA_TTABLE && luaL_len(L, -1) > 0) { /* 6 */
    int nt = lua_gettop(L);
    if ((int)luaL_len(L, nt) != nx)
      return wg_error(L, fn, "names has %d entries, but there are %d states", (int)luaL_len(L, nt), nx);
    lua_createtable(L, nx, 0); /* a plain copy: the trajectory keeps it */
    for (int i = 1; i <= nx; i++) {
      if (lua_geti(L, nt, i) != LUA_TSTRING)
        return wg_error(L, fn, "names[%d] must be a string, got %s", i, luaL_typename(L, -1));
      lua_rawseti(L, -2, i);
    }
    names = lua_gettop(L);
  }
  l_Traj *u = newtraj(L, nx, fn);
  int ti = lua_gettop(L);
  if (names) {
    lua_pushvalue(L, names);
    lua_setiuservalue(L, ti, TUV_NAMES);
  }
  lua_pushinteger(L, ncoord);
  lua_setiuservalue(L, ti, TUV_INFO);
  wg_traj *tr = u->core;
  wg_err err;
  for (int k = 0; k < n; k++)
    if (wg_traj_push(tr, t[k], x + (size_t)k * nx, &err) != WG_OK) return wg_raise(L, fn, &err);
  if (lua_getfield(L, 1, "events") == LUA_TTABLE) {
    int et = lua_gettop(L);
    long ne = (long)luaL_len(L, et);
    for (long e = 1; e <= ne; e++) {
      if (lua_geti(L, et, e) != LUA_TTABLE)
        return wg_error(L, fn, "events[%ld] must be a table, got %s", e, luaL_typename(L, -1));
      int ev = lua_gettop(L);
      wg_ode_event v;
      if (lua_getfield(L, ev, "t") != LUA_TNUMBER)
        return wg_error(L, fn, "events[%ld].t must be a number", e);
      v.t = lua_tonumber(L, -1);
      lua_pop(L, 1);
      v.index = (int)tab_integer(L, ev, "index", 0, 0, 1000000, fn) - 1;
      v.dir = (int)tab_integer(L, ev, "dir", 0, -1, 1, fn);
      v.pos = tab_integer(L, ev, "pos", 0, 0, n, fn) - 1;
      int m;
      lua_getfield(L, ev, "x");
      const double *xe = wg_checknumbers(L, -1, "events[].x", &m, fn);
      if (m != nx) return wg_error(L, fn, "events[%ld].x has %d numbers, expected %d", e, m, nx);
      if (wg_traj_push_event(tr, &v, xe, &err) != WG_OK) return wg_raise(L, fn, &err);
      lua_settop(L, et);
    }
  }
  lua_settop(L, ti);
  if (lua_getfield(L, 1, "stats") == LUA_TTABLE) {
    int st = lua_gettop(L);
    wg_ode_stats *S = &tr->stats;
    const struct { const char *k; long *v; } f[] = {
        {"steps", &S->steps}, {"rejected", &S->rejected}, {"fevals", &S->fevals},
        {"jevals", &S->jevals}, {"lu", &S->lu}, {"newton_fails", &S->newton_fails},
        {"events", &S->events}};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
      *f[i].v = tab_integer(L, st, f[i].k, 0, 0, 0x7fffffffL, fn);
  }
  lua_settop(L, ti);
  tr->status = (wg_status)tab_integer(L, 1, "code", 0, -1000, 1000, fn);
  if (lua_getfield(L, 1, "reason") == LUA_TSTRING)
    snprintf(tr->reason, sizeof tr->reason, "%s", lua_tostring(L, -1));
  lua_settop(L, ti);
  return 1;
}

/* }====================================================================== */

static const luaL_Reg traj_methods[] = {
    {"size", traj_size},     {"times", traj_times}, {"states", traj_states}, {"get", traj_get},
    {"at", traj_at},         {"last", traj_last},   {"events", traj_events}, {"stats", traj_stats},
    {"status", traj_status}, {"names", traj_names}, {"close", traj_gc},
    {"lco", traj_lco},       {"spectrum", traj_spectrum}, {"to_table", traj_to_table},
    {NULL, NULL}};

static const luaL_Reg ode_obj_methods[] = {
    {"init", ode_init},   {"advance", ode_advance}, {"time", ode_time}, {"state", ode_state},
    {"stats", ode_stats}, {"close", ode_gc},        {NULL, NULL}};

static const luaL_Reg ode_funcs[] = {{"solve", ode_solve}, {"new", ode_new},
                                     {"dde", ode_dde},     {"methods", ode_methods_list},
                                     {"interrupted", ode_interrupted}, {"from_table", ode_from_table},
                                     {NULL, NULL}};

static int ode_tostring(lua_State *L) {
  l_Ode *o = (l_Ode *)luaL_checkudata(L, 1, WG_ODE_MT);
  if (o->core == NULL) lua_pushstring(L, "wagner.Ode (closed)");
  else lua_pushfstring(L, "wagner.Ode at t = %f", wg_ode_time(o->core));
  return 1;
}

void wg_open_ode(lua_State *L, int core) {
  core = lua_absindex(L, core);
  const luaL_Reg traj_meta[] = {{"__gc", traj_gc}, {"__close", traj_gc},
                                 {"__tostring", traj_tostring}, {"__len", traj_len}, {NULL, NULL}};
  const luaL_Reg ode_meta[] = {{"__gc", ode_gc}, {"__close", ode_gc},
                                {"__tostring", ode_tostring}, {NULL, NULL}};
  wg_newtype(L, WG_TRAJ_MT, traj_methods, traj_meta);
  lua_setfield(L, core, "Trajectory");
  wg_newtype(L, WG_ODE_MT, ode_obj_methods, ode_meta);
  lua_setfield(L, core, "Ode");
  luaL_newlib(L, ode_funcs);
  lua_setfield(L, core, "ode");
  lua_createtable(L, 0, 2);
  lua_pushcfunction(L, sig_spectrum);
  lua_setfield(L, -2, "spectrum");
  lua_pushcfunction(L, sig_lco);
  lua_setfield(L, -2, "lco");
  lua_setfield(L, core, "signal");
  lua_pushcfunction(L, l_walltime);
  lua_setfield(L, core, "walltime");
  lua_pushcfunction(L, l_stderr_isatty);
  lua_setfield(L, core, "stderr_isatty");
}
