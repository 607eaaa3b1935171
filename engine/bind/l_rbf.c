/* wagner.rbf: Gaussian RBF networks (wagner/rbf.h) and the wagner.RBF type. See l_rbf.h. */
#include "l_rbf.h"

#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "wagner/status.h"

typedef struct l_RBF {
  wg_rbf *core; /* NULL while being built and after close */
} l_RBF;

#define RBF_FORMAT "wagner-rbf"
#define RBF_VERSION 1

/* "<fn>: <core message>" without the core's own "rbf: " prefix */
static int raise_core(lua_State *L, const char *fn, const wg_err *err) {
  const char *msg = err->msg[0] != '\0' ? err->msg : wg_strerror(err->status);
  if (strncmp(msg, "rbf: ", 5) == 0)
    msg += 5;
  else if (strncmp(msg, "rbf.", 4) == 0 && strchr(msg, ':') != NULL)
    msg = strchr(msg, ':') + 2;
  return luaL_error(L, "%s: %s", fn, msg);
}

/* {====================================================================== the userdata */

static l_RBF *newrbf(lua_State *L) {
  l_RBF *p = (l_RBF *)lua_newuserdatauv(L, sizeof *p, 0);
  p->core = NULL;
  luaL_setmetatable(L, WG_RBF_MT);
  return p;
}

wg_rbf *wg_checkrbf(lua_State *L, int idx, const char *fn) {
  l_RBF *p = (l_RBF *)luaL_testudata(L, idx, WG_RBF_MT);
  if (p == NULL) {
    const char *tn = luaL_typename(L, idx);
    if (luaL_getmetafield(L, idx, "__name") == LUA_TSTRING) tn = lua_tostring(L, -1);
    wg_argerr(L, fn, idx, "wagner.RBF expected, got %s", tn);
  }
  if (p->core == NULL) wg_argerr(L, fn, idx, "attempt to use a closed wagner.RBF");
  return p->core;
}

static int rbf_release(lua_State *L) {
  l_RBF *p = (l_RBF *)luaL_checkudata(L, 1, WG_RBF_MT);
  wg_rbf_free(p->core);
  p->core = NULL;
  return 0;
}

/* }====================================================================== */

/* {====================================================================== data arguments */

/* Raises for a bad data argument: "bad argument #k: ..." for a positional argument, "option
 * 'Xval': ..." for a data set given as an option field (opt = 1). */
#if defined(__GNUC__)
__attribute__((format(printf, 6, 7)))
#endif
static int
data_err(lua_State *L, const char *fn, int idx, int opt, const char *what, const char *fmt, ...) {
  char buf[300];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  if (opt) return wg_error(L, fn, "option '%s': %s", what, buf);
  return wg_argerr(L, fn, idx, "%s", buf);
}

static void checkfinite(lua_State *L, const wg_mat *A, int idx, const char *fn, const char *what,
                        int opt) {
  size_t N = wg_mat_numel(A);
  if (wg_all_finite(WG_RE(A), N)) return;
  for (size_t p = 0; p < N; p++)
    if (!isfinite(WG_RE(A)[p]))
      data_err(L, fn, idx, opt, what, "matrix (%dx%d) has a NaN or Inf at (%d,%d)", A->m, A->n,
               (int)(p % (size_t)A->m) + 1, (int)(p / (size_t)A->m) + 1);
}

/* The data matrix at idx: a real wagner.Matrix (rows = samples), or a Lua list of rows (each a
 * list of numbers, or a number for one column), copied into a new matrix pushed on the stack.
 * NaN/Inf refused. `what` names the argument ("X"). */
static wg_mat *checkdata(lua_State *L, int idx, const char *fn, const char *what, int opt) {
  idx = lua_absindex(L, idx);
  wg_mat *A = wg_testmat(L, idx);
  if (A != NULL) {
    if (A->kind != WG_REAL)
      data_err(L, fn, idx, opt, what, "%s must be a real matrix, got a complex %dx%d one", what,
               A->m, A->n);
    checkfinite(L, A, idx, fn, what, opt);
    return A;
  }
  if (!lua_istable(L, idx))
    data_err(L, fn, idx, opt, what, "%s must be a wagner.Matrix or a list of rows, got %s", what,
             luaL_typename(L, idx));
  lua_Integer n = luaL_len(L, idx);
  if (n < 1) data_err(L, fn, idx, opt, what, "%s has no rows (samples)", what);
  if (n > WG_MAT_MAXDIM)
    data_err(L, fn, idx, opt, what, "%s has too many rows (%lld)", what, (long long)n);
  lua_Integer cols = 0; /* 0: a list of numbers, one column */
  lua_geti(L, idx, 1);
  if (lua_istable(L, -1)) {
    cols = luaL_len(L, -1);
    if (cols < 1) data_err(L, fn, idx, opt, what, "%s[1] is an empty row", what);
    if (cols > WG_MAT_MAXDIM) data_err(L, fn, idx, opt, what, "%s[1] has too many entries", what);
  } else if (lua_type(L, -1) != LUA_TNUMBER) {
    data_err(L, fn, idx, opt, what, "%s[1] must be a row (a list of numbers) or a number, got %s",
             what, luaL_typename(L, -1));
  }
  lua_pop(L, 1);
  int nc = cols == 0 ? 1 : (int)cols;
  A = wg_newmat(L, (int)n, nc, WG_REAL, fn);
  for (lua_Integer i = 1; i <= n; i++) {
    int t = lua_geti(L, idx, i);
    if (cols == 0) {
      if (t != LUA_TNUMBER)
        data_err(L, fn, idx, opt, what, "%s[%lld] must be a number (as %s[1]), got %s", what,
                 (long long)i, what, luaL_typename(L, -1));
      WG_AT(A, (int)i - 1, 0) = lua_tonumber(L, -1);
    } else {
      if (t != LUA_TTABLE)
        data_err(L, fn, idx, opt, what, "%s[%lld] must be a row (a list of numbers), got %s", what,
                 (long long)i, luaL_typename(L, -1));
      lua_Integer len = luaL_len(L, -1);
      if (len != cols)
        data_err(L, fn, idx, opt, what, "%s[%lld] has %lld entries but %s[1] has %d", what,
                 (long long)i, (long long)len, what, nc);
      for (int j = 1; j <= cols; j++) {
        if (lua_geti(L, -1, j) != LUA_TNUMBER)
          data_err(L, fn, idx, opt, what, "%s[%lld][%d] must be a number, got %s", what,
                   (long long)i, j, luaL_typename(L, -1));
        WG_AT(A, (int)i - 1, j - 1) = lua_tonumber(L, -1);
        lua_pop(L, 1);
      }
    }
    lua_pop(L, 1);
  }
  checkfinite(L, A, idx, fn, what, opt);
  return A;
}

/* }====================================================================== */

/* {====================================================================== options */

/* The options shared by train and centre_sweep (all but centres / counts and the sweep's own).
 * *given says whether 'method' was given. Also used by l_rom.c (l_rbf.h). */
void wg_rbf_read_opts(lua_State *L, int idx, const char *fn, wg_rbf_opts *o, int *given) {
  wg_rbf_opts_default(o);
  *given = 0;
  if (lua_isnoneornil(L, idx)) return;
  if (lua_getfield(L, idx, "method") != LUA_TNIL) {
    const char *s = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : NULL;
    if (!wg_rbf_method_parse(s, &o->method))
      wg_error(L, fn, "option 'method' must be \"all\", \"random\", \"kmeans\" or \"ols\", got %s",
               s ? s : luaL_typename(L, -1));
    *given = 1;
  }
  lua_pop(L, 1);
  o->sigma = wg_optnumber(L, idx, "sigma", 0.0, fn);
  if (lua_getfield(L, idx, "sigma") != LUA_TNIL && !(o->sigma > 0.0 && isfinite(o->sigma)))
    wg_error(L, fn, "option 'sigma' = %g; it must be a finite spread > 0 (normalised units)",
             o->sigma);
  lua_pop(L, 1);
  o->sigma_scale = wg_optnumber(L, idx, "sigma_scale", 1.0, fn);
  if (!(o->sigma_scale > 0.0 && isfinite(o->sigma_scale)))
    wg_error(L, fn, "option 'sigma_scale' = %g; it must be finite and > 0", o->sigma_scale);
  o->lambda = wg_optnumber(L, idx, "lambda", 0.0, fn);
  if (!(o->lambda >= 0.0 && isfinite(o->lambda)))
    wg_error(L, fn, "option 'lambda' = %g; it must be finite and >= 0", o->lambda);
  o->rcond = wg_optnumber(L, idx, "rcond", -1.0, fn);
  if (!(o->rcond < 1.0))
    wg_error(L, fn, "option 'rcond' = %g; it must be < 1 (< 0 for machine precision)", o->rcond);
  o->bias = wg_optbool(L, idx, "bias", 0, fn);
  o->normalize = wg_optbool(L, idx, "normalize", 1, fn);
  lua_Integer seed = wg_optinteger(L, idx, "seed", 1, fn);
  if (seed < 0) wg_error(L, fn, "option 'seed' = %lld; it must be >= 0", (long long)seed);
  o->seed = (uint64_t)seed;
  lua_Integer it = wg_optinteger(L, idx, "max_iter", 100, fn); /* also the old kmeans_maxit */
  if (it < 1 || it > INT_MAX)
    wg_error(L, fn, "option 'max_iter' = %lld; it must be >= 1", (long long)it);
  o->kmeans_maxit = (int)it;
}

/* }====================================================================== */

/* {====================================================================== training */

/* wagner.rbf.train(X, Y [, opts]) -> RBF */
static int rbf_train(lua_State *L) {
  const char *fn = "wagner.rbf.train";
  static const char *const allowed[] = {"method", "centres",      "sigma", "sigma_scale",
                                        "lambda", "rcond",        "bias",  "normalize",
                                        "seed",   "max_iter", NULL};
  wg_checknargs(L, 3, fn);
  lua_settop(L, 3); /* opts stays at 3 whatever checkdata pushes */
  wg_mat *X = checkdata(L, 1, fn, "X", 0);
  wg_mat *Y = checkdata(L, 2, fn, "Y", 0);
  if (Y->m != X->m) wg_argerr(L, fn, 2, "Y has %d rows, X has %d", Y->m, X->m);
  if (!lua_isnoneornil(L, 3) && !lua_istable(L, 3))
    wg_argerr(L, fn, 3, "options table expected, got %s", luaL_typename(L, 3));
  wg_checkoptions(L, 3, fn, allowed);
  wg_rbf_opts o;
  int given;
  wg_rbf_read_opts(L, 3, fn, &o, &given);
  int n = X->m;
  int has_m = !lua_isnoneornil(L, 3) && lua_getfield(L, 3, "centres") != LUA_TNIL;
  if (!lua_isnoneornil(L, 3)) lua_pop(L, 1);
  lua_Integer m = has_m ? wg_optinteger(L, 3, "centres", 0, fn) : 0;
  if (o.method == WG_RBF_ALL) {
    if (has_m && m != n)
      wg_error(L, fn,
               "option 'centres' = %lld needs method = \"random\", \"kmeans\" or \"ols\" (method "
               "\"all\" has one centre per sample, %d)",
               (long long)m, n);
    o.ncentres = 0;
  } else {
    if (!has_m)
      wg_error(L, fn, "method \"%s\" needs option 'centres' (the number of centres, 1..%d)",
               wg_rbf_method_name(o.method), n);
    if (m < 1 || m > n)
      wg_error(L, fn, "option 'centres' = %lld; it must be in [1, %d] (the number of samples)",
               (long long)m, n);
    o.ncentres = (int)m;
  }
  l_RBF *p = newrbf(L);
  wg_err err;
  wg_err_clear(&err);
  if (wg_rbf_train(&p->core, X, Y, &o, &err) != WG_OK) return raise_core(L, fn, &err);
  return 1;
}

/* core.rbf.check_data(fname, what, argn, v) -> Matrix: the data check and conversion of train,
 * for the Lua functions that take data sets (wagner.rbf.centre_sweep). argn > 0 names a
 * positional argument ("bad argument #argn: ..."), argn = 0 an option field ("option 'what'"). */
static int rbf_check_data(lua_State *L) {
  char fn[96], what[32];
  snprintf(fn, sizeof fn, "%s", luaL_checkstring(L, 1));
  snprintf(what, sizeof what, "%s", luaL_checkstring(L, 2));
  int argn = (int)luaL_checkinteger(L, 3);
  luaL_argcheck(L, argn >= 0 && argn <= 16, 3, "argument number out of range");
  lua_settop(L, argn > 4 ? argn : 4);
  int idx = 4;
  if (argn > 0) { /* the value sits at its argument's slot, so messages number it right */
    lua_pushvalue(L, 4);
    lua_replace(L, argn);
    idx = argn;
  }
  int top = lua_gettop(L);
  checkdata(L, idx, fn, what, argn == 0);
  if (lua_gettop(L) == top) lua_pushvalue(L, idx);
  return 1;
}

/* }====================================================================== */

/* {====================================================================== methods */

/* The input point at idx as s doubles in x (a number when s = 1, a list, or a real vector
 * matrix). Returns 1 if it was a matrix. */
static int checkpoint(lua_State *L, int idx, int s, double *x, const char *fn) {
  wg_mat *v = wg_testmat(L, idx);
  if (v != NULL) {
    if (v->kind != WG_REAL || (v->m != 1 && v->n != 1))
      wg_argerr(L, fn, idx, "x must be a real vector, got a %dx%d %s matrix", v->m, v->n,
                v->kind == WG_REAL ? "real" : "complex");
    if ((int)wg_mat_numel(v) != s)
      wg_argerr(L, fn, idx, "x has %d components, the network has %d inputs", (int)wg_mat_numel(v),
                s);
    for (int d = 0; d < s; d++)
      x[d] = WG_RE(v)[d];
  } else if (lua_type(L, idx) == LUA_TNUMBER) {
    if (s != 1)
      wg_argerr(L, fn, idx, "x is a number but the network has %d inputs (give a list)", s);
    x[0] = lua_tonumber(L, idx);
  } else if (lua_istable(L, idx)) {
    int len = (int)luaL_len(L, idx);
    if (len != s) wg_argerr(L, fn, idx, "x has %d components, the network has %d inputs", len, s);
    for (int d = 0; d < s; d++) {
      if (lua_geti(L, idx, d + 1) != LUA_TNUMBER)
        wg_argerr(L, fn, idx, "x[%d] must be a number, got %s", d + 1, luaL_typename(L, -1));
      x[d] = lua_tonumber(L, -1);
      lua_pop(L, 1);
    }
  } else {
    wg_argerr(L, fn, idx, "x must be a list of %d numbers or a vector, got %s", s,
              luaL_typename(L, idx));
  }
  for (int d = 0; d < s; d++)
    if (!isfinite(x[d]))
      wg_argerr(L, fn, idx, "x[%d] is %g; the input must be finite", d + 1, x[d]);
  return v != NULL;
}

/* RBF:eval(x) -> list of l numbers (x a number or list) or an l x 1 matrix (x a vector) */
static int rbf_eval(lua_State *L) {
  const char *fn = "RBF:eval";
  wg_checknargs(L, 2, fn);
  lua_settop(L, 2); /* x stays at 2 below the workspace */
  wg_rbf *net = wg_checkrbf(L, 1, fn);
  wg_rbf_info info;
  wg_rbf_get_info(net, &info);
  size_t nw = wg_rbf_work_size(net);
  double *work =
      (double *)lua_newuserdatauv(L, (nw + (size_t)info.s + (size_t)info.l) * sizeof(double), 0);
  double *x = work + nw, *y = x + info.s;
  int asmat = checkpoint(L, 2, info.s, x, fn);
  wg_err err;
  wg_err_clear(&err);
  if (wg_rbf_eval(net, x, y, work, &err) != WG_OK) return raise_core(L, fn, &err);
  if (asmat) {
    wg_mat *Y = wg_newmat(L, info.l, 1, WG_REAL, fn);
    memcpy(Y->data, y, (size_t)info.l * sizeof(double));
  } else {
    lua_createtable(L, info.l, 0);
    for (int k = 0; k < info.l; k++) {
      lua_pushnumber(L, y[k]);
      lua_rawseti(L, -2, k + 1);
    }
  }
  return 1;
}

/* RBF:eval_many(X) -> N x l matrix */
static int rbf_eval_many(lua_State *L) {
  const char *fn = "RBF:eval_many";
  wg_checknargs(L, 2, fn);
  lua_settop(L, 2);
  wg_rbf *net = wg_checkrbf(L, 1, fn);
  wg_rbf_info info;
  wg_rbf_get_info(net, &info);
  wg_mat *X = wg_testmat(L, 2);
  if (X != NULL && X->m == 0 && X->kind == WG_REAL) { /* no points: an empty result */
    if (X->n != info.s)
      wg_argerr(L, fn, 2, "X has %d columns, the network has %d inputs", X->n, info.s);
    wg_newmat(L, 0, info.l, WG_REAL, fn);
    return 1;
  }
  X = checkdata(L, 2, fn, "X", 0);
  if (X->n != info.s)
    wg_argerr(L, fn, 2, "X has %d columns, the network has %d inputs", X->n, info.s);
  wg_mat *Y = wg_newmat(L, X->m, info.l, WG_REAL, fn);
  wg_err err;
  wg_err_clear(&err);
  if (wg_rbf_eval_many(net, X, Y, &err) != WG_OK) return raise_core(L, fn, &err);
  return 1;
}

static void setint(lua_State *L, const char *k, lua_Integer v) {
  lua_pushinteger(L, v);
  lua_setfield(L, -2, k);
}
static void setnum(lua_State *L, const char *k, double v) {
  lua_pushnumber(L, v);
  lua_setfield(L, -2, k);
}

static int rbf_info(lua_State *L) {
  const char *fn = "RBF:info";
  wg_checknargs(L, 1, fn);
  wg_rbf *net = wg_checkrbf(L, 1, fn);
  wg_rbf_info i;
  wg_rbf_get_info(net, &i);
  lua_createtable(L, 0, 14);
  setint(L, "s", i.s);
  setint(L, "l", i.l);
  setint(L, "centres", i.m);
  setint(L, "samples", i.nsamples);
  lua_pushboolean(L, i.bias);
  lua_setfield(L, -2, "bias");
  lua_pushstring(L, wg_rbf_method_name(i.method));
  lua_setfield(L, -2, "method");
  setnum(L, "sigma", i.sigma);
  setnum(L, "dmax", i.dmax);
  setnum(L, "lambda", i.lambda);
  setint(L, "rank", i.rank);
  setnum(L, "train_rms", i.train_rms);
  setint(L, "iterations", i.kmeans_iters);
  setint(L, "bytes", (lua_Integer)i.bytes);
  setnum(L, "weight_norm", wg_rbf_weight_norm(net));
  return 1;
}

/* RBF:train_error(k) -> RMS training error with the first k centres, or nil if not recorded */
static int rbf_train_error(lua_State *L) {
  const char *fn = "RBF:train_error";
  wg_checknargs(L, 2, fn);
  wg_rbf *net = wg_checkrbf(L, 1, fn);
  wg_rbf_info i;
  wg_rbf_get_info(net, &i);
  int isint = 0;
  lua_Integer k = lua_tointegerx(L, 2, &isint);
  if (!isint || lua_type(L, 2) != LUA_TNUMBER)
    wg_argerr(L, fn, 2, "k (a centre count) must be an integer, got %s",
              lua_type(L, 2) == LUA_TNUMBER ? "a non-integer number" : luaL_typename(L, 2));
  if (k < 1 || k > i.m)
    wg_argerr(L, fn, 2, "k = %lld out of range [1, %d] (the network's centres)", (long long)k, i.m);
  double e = wg_rbf_train_error(net, (int)k);
  if (isnan(e))
    lua_pushnil(L);
  else
    lua_pushnumber(L, e);
  return 1;
}

/* RBF:error_curve() -> list of {centres = k, train_rms = e} for every recorded k */
static int rbf_error_curve(lua_State *L) {
  const char *fn = "RBF:error_curve";
  wg_checknargs(L, 1, fn);
  wg_rbf *net = wg_checkrbf(L, 1, fn);
  wg_rbf_info i;
  wg_rbf_get_info(net, &i);
  lua_createtable(L, i.method == WG_RBF_OLS ? i.m : 1, 0);
  int row = 0;
  for (int k = 1; k <= i.m; k++) {
    double e = wg_rbf_train_error(net, k);
    if (isnan(e)) continue;
    lua_createtable(L, 0, 2);
    setint(L, "centres", k);
    setnum(L, "train_rms", e);
    lua_rawseti(L, -2, ++row);
  }
  return 1;
}

/* RBF:centre(j) -> list of s numbers, input units */
static int rbf_centre(lua_State *L) {
  const char *fn = "RBF:centre";
  wg_checknargs(L, 2, fn);
  wg_rbf *net = wg_checkrbf(L, 1, fn);
  wg_rbf_info i;
  wg_rbf_get_info(net, &i);
  int j = wg_checkindex(L, 2, i.m, fn, "centre");
  double *c = (double *)lua_newuserdatauv(L, (size_t)i.s * sizeof(double), 0);
  wg_err err;
  if (wg_rbf_centre(net, j, c, &err) != WG_OK) return raise_core(L, fn, &err);
  lua_createtable(L, i.s, 0);
  for (int d = 0; d < i.s; d++) {
    lua_pushnumber(L, c[d]);
    lua_rawseti(L, -2, d + 1);
  }
  return 1;
}

/* RBF:centres() -> m x s matrix, row j = centre j in input units */
static int rbf_centres(lua_State *L) {
  const char *fn = "RBF:centres";
  wg_checknargs(L, 1, fn);
  wg_rbf *net = wg_checkrbf(L, 1, fn);
  wg_rbf_info i;
  wg_rbf_get_info(net, &i);
  double *c = (double *)lua_newuserdatauv(L, (size_t)i.s * sizeof(double), 0);
  wg_mat *C = wg_newmat(L, i.m, i.s, WG_REAL, fn);
  for (int j = 0; j < i.m; j++) {
    wg_rbf_centre(net, j, c, NULL);
    for (int d = 0; d < i.s; d++)
      WG_AT(C, j, d) = c[d];
  }
  return 1;
}

/* RBF:weights() -> (m + bias) x l matrix, normalised output units */
static int rbf_weights(lua_State *L) {
  const char *fn = "RBF:weights";
  wg_checknargs(L, 1, fn);
  wg_rbf *net = wg_checkrbf(L, 1, fn);
  wg_rbf_info i;
  wg_rbf_get_info(net, &i);
  wg_mat *W = wg_newmat(L, i.m + i.bias, i.l, WG_REAL, fn);
  memcpy(W->data, wg_rbf_weights(net), (size_t)(i.m + i.bias) * (size_t)i.l * sizeof(double));
  return 1;
}

static int rbf_tostring(lua_State *L) {
  l_RBF *p = (l_RBF *)luaL_checkudata(L, 1, WG_RBF_MT);
  if (p->core == NULL) {
    lua_pushstring(L, "wagner.RBF (closed)");
    return 1;
  }
  wg_rbf_info i;
  wg_rbf_get_info(p->core, &i);
  char buf[256];
  snprintf(buf, sizeof buf,
           "wagner.RBF %s: %d input%s -> %d output%s, %d centres (%d samples)%s, sigma %.4g, "
           "lambda %.3g, rank %d, train rms %.3g",
           wg_rbf_method_name(i.method), i.s, i.s == 1 ? "" : "s", i.l, i.l == 1 ? "" : "s", i.m,
           i.nsamples, i.bias ? " + bias" : "", i.sigma, i.lambda, i.rank, i.train_rms);
  lua_pushstring(L, buf);
  return 1;
}

/* }====================================================================== */

/* {====================================================================== table form */

static void setlist(lua_State *L, const char *k, const double *v, size_t n) {
  lua_createtable(L, n < (size_t)INT_MAX ? (int)n : 0, 0);
  for (size_t i = 0; i < n; i++) {
    lua_pushnumber(L, v[i]);
    lua_rawseti(L, -2, (lua_Integer)i + 1);
  }
  lua_setfield(L, -2, k);
}

void wg_rbf_push_table(lua_State *L, const wg_rbf *net) {
  wg_rbf_parts p;
  wg_rbf_get_parts(net, &p);
  lua_createtable(L, 0, 21);
  lua_pushstring(L, RBF_FORMAT);
  lua_setfield(L, -2, "format");
  setint(L, "version", RBF_VERSION);
  setint(L, "s", p.s);
  setint(L, "l", p.l);
  setint(L, "m", p.m);
  lua_pushboolean(L, p.bias);
  lua_setfield(L, -2, "bias");
  lua_pushstring(L, wg_rbf_method_name(p.method));
  lua_setfield(L, -2, "method");
  setnum(L, "sigma", p.sigma);
  setnum(L, "dmax", p.dmax);
  setnum(L, "lambda", p.lambda);
  setint(L, "rank", p.rank);
  setint(L, "nsamples", p.nsamples);
  setnum(L, "train_rms", p.train_rms);
  setlist(L, "centres", p.centres, (size_t)p.s * p.m);
  setlist(L, "weights", p.weights, (size_t)(p.m + p.bias) * p.l);
  setlist(L, "xmu", p.xmu, (size_t)p.s);
  setlist(L, "xsc", p.xsc, (size_t)p.s);
  setlist(L, "ymu", p.ymu, (size_t)p.l);
  setlist(L, "ysc", p.ysc, (size_t)p.l);
  /* the error curve, when every k is recorded (OLS) */
  int all = 1;
  for (int k = 1; k <= p.m && all; k++)
    if (isnan(wg_rbf_train_error(net, k))) all = 0;
  if (all && p.m > 1) {
    lua_createtable(L, p.m, 0);
    for (int k = 1; k <= p.m; k++) {
      lua_pushnumber(L, wg_rbf_train_error(net, k));
      lua_rawseti(L, -2, k);
    }
    lua_setfield(L, -2, "train_errors");
  }
}

static const char *const table_keys[] = {
    "format",    "version",      "s",        "l",      "m",    "bias",
    "method",    "sigma",        "dmax",     "lambda", "rank", "nsamples",
    "train_rms", "centres",      "weights",  "xmu",    "xsc",  "ymu",
    "ysc",       "train_errors", "metadata", NULL};

#define TERR(...) wg_error(L, fn, "RBF table: " __VA_ARGS__)

static lua_Integer tab_int(lua_State *L, int t, const char *k, lua_Integer lo, const char *fn) {
  int ty = lua_getfield(L, t, k);
  if (ty == LUA_TNIL) TERR("field '%s' is missing", k);
  int isint = 0;
  lua_Integer v = lua_tointegerx(L, -1, &isint);
  if (ty != LUA_TNUMBER || !isint)
    TERR("field '%s' must be an integer, got %s", k,
         ty == LUA_TNUMBER ? "a non-integer number" : luaL_typename(L, -1));
  if (v < lo || v > INT_MAX)
    TERR("field '%s' = %lld; it must be in [%lld, %d]", k, (long long)v, (long long)lo, INT_MAX);
  lua_pop(L, 1);
  return v;
}

/* strictly: 1 -> > 0, 0 -> >= 0, -1 -> any finite */
static double tab_num(lua_State *L, int t, const char *k, int strictly, const char *fn) {
  int ty = lua_getfield(L, t, k);
  if (ty == LUA_TNIL) TERR("field '%s' is missing", k);
  if (ty != LUA_TNUMBER) TERR("field '%s' must be a number, got %s", k, luaL_typename(L, -1));
  double v = lua_tonumber(L, -1);
  lua_pop(L, 1);
  if (!isfinite(v) || (strictly == 1 && !(v > 0.0)) || (strictly == 0 && !(v >= 0.0)))
    TERR("field '%s' = %g; it must be finite%s", k, v,
         strictly == 1   ? " and > 0"
         : strictly == 0 ? " and >= 0"
                         : "");
  return v;
}

/* The list t[k] of exactly n numbers (each finite; > 0 if positive; >= 0 if nonneg) into a new
 * scratch userdata pushed on the stack. `size` explains n in the message. */
static double *tab_list(lua_State *L, int t, const char *k, long long n, const char *size,
                        int positive, int nonneg, const char *fn) {
  int ty = lua_getfield(L, t, k);
  if (ty == LUA_TNIL) TERR("field '%s' is missing", k);
  if (ty != LUA_TTABLE)
    TERR("field '%s' must be a list of numbers, got %s", k, luaL_typename(L, -1));
  int li = lua_gettop(L);
  lua_Integer len = (lua_Integer)lua_rawlen(L, li);
  if (len != n) TERR("field '%s' has %lld numbers, expected %s = %lld", k, (long long)len, size, n);
  double *v = (double *)lua_newuserdatauv(L, (size_t)n * sizeof(double), 0);
  for (lua_Integer i = 1; i <= n; i++) {
    if (lua_rawgeti(L, li, i) != LUA_TNUMBER)
      TERR("field '%s'[%lld] must be a number, got %s", k, (long long)i, luaL_typename(L, -1));
    double x = lua_tonumber(L, -1);
    lua_pop(L, 1);
    if (!isfinite(x)) TERR("field '%s'[%lld] is %g; it must be finite", k, (long long)i, x);
    if (positive && !(x > 0.0)) TERR("field '%s'[%lld] = %g; it must be > 0", k, (long long)i, x);
    if (nonneg && !(x >= 0.0)) TERR("field '%s'[%lld] = %g; it must be >= 0", k, (long long)i, x);
    v[i - 1] = x;
  }
  lua_remove(L, li); /* keep the scratch userdata, drop the list */
  return v;
}

wg_rbf *wg_rbf_from_table_at(lua_State *L, int idx, const char *fn) {
  int top = lua_gettop(L);
  int t = lua_absindex(L, idx);
  if (!lua_istable(L, t)) TERR("a table expected, got %s", luaL_typename(L, t));
  /* format and version first: a file of another kind or a newer version says so */
  int ty = lua_getfield(L, t, "format");
  if (ty != LUA_TSTRING || strcmp(lua_tostring(L, -1), RBF_FORMAT) != 0)
    TERR("field 'format' must be \"%s\", got %s%s%s", RBF_FORMAT, ty == LUA_TSTRING ? "\"" : "",
         ty == LUA_TSTRING ? lua_tostring(L, -1) : luaL_typename(L, -1),
         ty == LUA_TSTRING ? "\"" : "");
  lua_pop(L, 1);
  ty = lua_getfield(L, t, "version");
  int isint = 0;
  lua_Integer ver = lua_tointegerx(L, -1, &isint);
  if (ty != LUA_TNUMBER || !isint)
    TERR("field 'version' must be an integer, got %s",
         ty == LUA_TNUMBER ? "a non-integer number" : luaL_typename(L, -1));
  if (ver > RBF_VERSION)
    TERR("version %lld is newer than this engine reads (up to %d); update wagner", (long long)ver,
         RBF_VERSION);
  if (ver < 1) TERR("field 'version' = %lld; versions start at 1", (long long)ver);
  lua_pop(L, 1);
  /* no unknown fields (a typo in a hand-made table would otherwise go unnoticed) */
  lua_pushnil(L);
  while (lua_next(L, t) != 0) {
    lua_pop(L, 1);
    int ok = 0;
    if (lua_type(L, -1) == LUA_TSTRING)
      for (int i = 0; table_keys[i] != NULL; i++)
        if (strcmp(lua_tostring(L, -1), table_keys[i]) == 0) ok = 1;
    if (!ok) {
      char key[64];
      snprintf(key, sizeof key, "%s",
               lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : luaL_typename(L, -1));
      TERR("unknown field '%s'", key);
    }
  }
  wg_rbf_parts p;
  memset(&p, 0, sizeof p);
  p.s = (int)tab_int(L, t, "s", 1, fn);
  p.l = (int)tab_int(L, t, "l", 1, fn);
  p.m = (int)tab_int(L, t, "m", 1, fn);
  p.nsamples = (int)tab_int(L, t, "nsamples", 1, fn);
  p.rank = (int)tab_int(L, t, "rank", 0, fn);
  ty = lua_getfield(L, t, "bias");
  if (ty == LUA_TBOOLEAN)
    p.bias = lua_toboolean(L, -1);
  else if (ty == LUA_TNUMBER && lua_isinteger(L, -1) &&
           (lua_tointeger(L, -1) == 0 || lua_tointeger(L, -1) == 1))
    p.bias = (int)lua_tointeger(L, -1);
  else if (ty == LUA_TNIL)
    TERR("field 'bias' is missing");
  else
    TERR("field 'bias' must be a boolean, got %s", luaL_typename(L, -1));
  lua_pop(L, 1);
  ty = lua_getfield(L, t, "method");
  if (!wg_rbf_method_parse(ty == LUA_TSTRING ? lua_tostring(L, -1) : NULL, &p.method))
    TERR("field 'method' must be \"all\", \"random\", \"kmeans\" or \"ols\", got %s",
         ty == LUA_TSTRING ? lua_tostring(L, -1) : luaL_typename(L, -1));
  lua_pop(L, 1);
  p.sigma = tab_num(L, t, "sigma", 1, fn);
  p.dmax = tab_num(L, t, "dmax", 0, fn);
  p.lambda = tab_num(L, t, "lambda", 0, fn);
  p.train_rms = tab_num(L, t, "train_rms", 0, fn);
  if (p.method == WG_RBF_ALL && p.m != p.nsamples)
    TERR("m = %d but method \"all\" has one centre per sample (nsamples = %d)", p.m, p.nsamples);
  if (p.m > p.nsamples) TERR("m = %d centres but nsamples = %d", p.m, p.nsamples);
  if (p.rank > p.m + p.bias)
    TERR("rank = %d exceeds the %d unknowns per output (m + bias)", p.rank, p.m + p.bias);
  long long s = p.s, l = p.l, m = p.m, ncol = m + p.bias;
  if ((double)s * (double)m > 1e9 || (double)ncol * (double)l > 1e9)
    TERR("sizes s = %d, l = %d, m = %d are too large", p.s, p.l, p.m);
  p.centres = tab_list(L, t, "centres", s * m, "s x m", 0, 0, fn);
  p.weights = tab_list(L, t, "weights", ncol * l, p.bias ? "(m + 1) x l" : "m x l", 0, 0, fn);
  p.xmu = tab_list(L, t, "xmu", s, "s", 0, 0, fn);
  p.xsc = tab_list(L, t, "xsc", s, "s", 1, 0, fn);
  p.ymu = tab_list(L, t, "ymu", l, "l", 0, 0, fn);
  p.ysc = tab_list(L, t, "ysc", l, "l", 1, 0, fn);
  const double *hist = NULL;
  if (lua_getfield(L, t, "train_errors") != LUA_TNIL) {
    lua_pop(L, 1);
    hist = tab_list(L, t, "train_errors", m, "m", 0, 1, fn);
  } else {
    lua_pop(L, 1);
  }
  /* everything checked: allocate (from_parts checks again, and allocates only on success) */
  wg_rbf *net = NULL;
  wg_err err;
  wg_err_clear(&err);
  if (wg_rbf_from_parts(&net, &p, &err) != WG_OK) raise_core(L, fn, &err);
  if (hist != NULL) wg_rbf_set_train_errors(net, hist, &err); /* values checked above */
  lua_settop(L, top);
  return net;
}

/* wagner.rbf.from_table(t) -> RBF */
static int rbf_from_table(lua_State *L) {
  const char *fn = "wagner.rbf.from_table";
  wg_checknargs(L, 1, fn);
  if (!lua_istable(L, 1)) wg_argerr(L, fn, 1, "table expected, got %s", luaL_typename(L, 1));
  l_RBF *p = newrbf(L);
  p->core = wg_rbf_from_table_at(L, 1, fn);
  return 1;
}

/* RBF:to_table() -> plain table */
static int rbf_to_table(lua_State *L) {
  const char *fn = "RBF:to_table";
  wg_checknargs(L, 1, fn);
  wg_rbf *net = wg_checkrbf(L, 1, fn);
  wg_rbf_push_table(L, net);
  return 1;
}

/* }====================================================================== */

static const luaL_Reg rbf_methods[] = {{"eval", rbf_eval},
                                       {"eval_many", rbf_eval_many},
                                       {"info", rbf_info},
                                       {"train_error", rbf_train_error},
                                       {"error_curve", rbf_error_curve},
                                       {"centre", rbf_centre},
                                       {"centres", rbf_centres},
                                       {"weights", rbf_weights},
                                       {"to_table", rbf_to_table},
                                       {"close", rbf_release},
                                       {NULL, NULL}};

static const luaL_Reg rbf_meta[] = {{"__index", NULL},
                                    {"__gc", rbf_release},
                                    {"__close", rbf_release},
                                    {"__tostring", rbf_tostring},
                                    {NULL, NULL}};

static const luaL_Reg rbf_funcs[] = {{"train", rbf_train},
                                     {"check_data", rbf_check_data},
                                     {"from_table", rbf_from_table},
                                     {NULL, NULL}};

void wg_open_rbf(lua_State *L, int core) {
  core = lua_absindex(L, core);
  luaL_newmetatable(L, WG_RBF_MT);
  luaL_setfuncs(L, rbf_meta, 0);
  luaL_newlib(L, rbf_methods);
  lua_pushvalue(L, -1);
  lua_setfield(L, -3, "__index");
  lua_setfield(L, core, "RBF");
  lua_pop(L, 1);
  luaL_newlib(L, rbf_funcs);
  lua_setfield(L, core, "rbf");
}
