/* Shared helpers of the Lua binding. See l_util.h. */
#include "l_util.h"

#include <math.h>
#include <stdlib.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* {====================================================================== errors */

int wg_argno(const char *fname, int idx) {
  return (fname != NULL && strchr(fname, ':') != NULL) ? idx - 1 : idx;
}

void wg_checknargs(lua_State *L, int max, const char *fname) {
  int n = lua_gettop(L);
  if (n > max)
    wg_error(L, fname, "expected at most %d arguments, got %d", wg_argno(fname, max),
             wg_argno(fname, n));
}

static int vraise(lua_State *L, const char *prefix, const char *fmt, va_list ap) {
  char buf[512];
  vsnprintf(buf, sizeof buf, fmt, ap);
  return luaL_error(L, "%s%s", prefix, buf);
}

int wg_argerr(lua_State *L, const char *fname, int idx, const char *fmt, ...) {
  char prefix[160];
  int k = wg_argno(fname, idx);
  if (k == 0)
    snprintf(prefix, sizeof prefix, "%s: bad self: ", fname);
  else
    snprintf(prefix, sizeof prefix, "%s: bad argument #%d: ", fname, k);
  va_list ap;
  va_start(ap, fmt);
  vraise(L, prefix, fmt, ap);
  va_end(ap);
  return 0;
}

int wg_error(lua_State *L, const char *fname, const char *fmt, ...) {
  char prefix[160];
  snprintf(prefix, sizeof prefix, "%s: ", fname);
  va_list ap;
  va_start(ap, fmt);
  vraise(L, prefix, fmt, ap);
  va_end(ap);
  return 0;
}

int wg_raise(lua_State *L, const char *fname, const wg_err *err) {
  const char *msg = (err->msg[0] != '\0') ? err->msg : wg_strerror(err->status);
  return luaL_error(L, "%s: %s", fname, msg);
}

/* }====================================================================== */

/* {====================================================================== matrices */

static const char *typename_at(lua_State *L, int idx) {
  if (luaL_getmetafield(L, idx, "__name") == LUA_TSTRING) {
    const char *s = lua_tostring(L, -1);
    lua_pop(L, 1);
    return s; /* the metatable keeps the string alive */
  }
  return luaL_typename(L, idx);
}

wg_mat *wg_testmat(lua_State *L, int idx) {
  return (wg_mat *)luaL_testudata(L, idx, WG_MATRIX_MT);
}

wg_mat *wg_checkmat(lua_State *L, int idx, const char *fname) {
  wg_mat *A = wg_testmat(L, idx);
  if (A == NULL) wg_argerr(L, fname, idx, "wagner.Matrix expected, got %s", typename_at(L, idx));
  return A;
}

/* Storage follows the header, rounded up to 16 bytes. */
#define WG_HDR_BYTES ((sizeof(wg_mat) + 15u) & ~(size_t)15u)

wg_mat *wg_newmat(lua_State *L, int m, int n, wg_kind k, const char *fname) {
  size_t bytes;
  wg_err err;
  wg_err_clear(&err);
  if (wg_mat_bytes(m, n, k, &bytes, &err) != WG_OK) wg_raise(L, fname, &err);
  char *block = (char *)lua_newuserdatauv(L, WG_HDR_BYTES + bytes + WG_MAT_SLACK, 0);
  wg_mat *A = (wg_mat *)block;
  void *data = block + WG_HDR_BYTES;
  memset(data, 0, bytes + WG_MAT_SLACK);
  wg_mat_init(A, m, n, k, data);
  luaL_setmetatable(L, WG_MATRIX_MT);
  return A;
}

wg_mat *wg_pushcopy(lua_State *L, const wg_mat *A, const char *fname) {
  wg_mat *C = wg_newmat(L, A->m, A->n, A->kind, fname);
  if (wg_mat_numel(A) > 0) memcpy(C->data, A->data, wg_mat_numel(A) * wg_kind_size(A->kind));
  return C;
}

void wg_checksquare(lua_State *L, const wg_mat *A, int idx, const char *fname) {
  if (A->m != A->n)
    wg_argerr(L, fname, idx, "square matrix expected, got %dx%d", A->m, A->n);
}

void wg_checkfinite(lua_State *L, const wg_mat *A, int idx, const char *fname) {
  size_t N = wg_mat_numel(A);
  if (wg_all_finite((const double *)A->data, N * (A->kind == WG_COMPLEX ? 2u : 1u))) return;
  for (size_t p = 0; p < N; p++) {
    int bad;
    if (A->kind == WG_REAL) {
      bad = !isfinite(WG_RE(A)[p]);
    } else {
      double complex z = WG_CX(A)[p];
      bad = !isfinite(creal(z)) || !isfinite(cimag(z));
    }
    if (bad) {
      int i = (int)(p % (size_t)A->m), j = (int)(p / (size_t)A->m);
      wg_argerr(L, fname, idx, "matrix (%dx%d) has a NaN or Inf at (%d,%d)", A->m, A->n, i + 1,
                j + 1);
    }
  }
}

int wg_checkdim(lua_State *L, int idx, const char *fname, const char *what, int positive) {
  if (!lua_isinteger(L, idx)) {
    if (lua_type(L, idx) == LUA_TNUMBER)
      wg_argerr(L, fname, idx, "%s must be an integer, got %g", what, lua_tonumber(L, idx));
    wg_argerr(L, fname, idx, "%s must be an integer, got %s", what, luaL_typename(L, idx));
  }
  lua_Integer v = lua_tointeger(L, idx);
  if (v < (positive ? 1 : 0) || v > WG_MAT_MAXDIM)
    wg_argerr(L, fname, idx, "%s must be in [%d, %d], got %lld", what, positive ? 1 : 0,
              WG_MAT_MAXDIM, (long long)v);
  return (int)v;
}

int wg_checkindex(lua_State *L, int idx, int max, const char *fname, const char *what) {
  if (!lua_isinteger(L, idx)) {
    if (lua_type(L, idx) == LUA_TNUMBER)
      wg_argerr(L, fname, idx, "%s index must be an integer, got %g", what, lua_tonumber(L, idx));
    wg_argerr(L, fname, idx, "%s index must be an integer, got %s", what, luaL_typename(L, idx));
  }
  lua_Integer v = lua_tointeger(L, idx);
  if (v < 1 || v > max) {
    if (max < 1)
      wg_argerr(L, fname, idx, "%s index %lld out of range (the dimension is empty)", what,
                (long long)v);
    wg_argerr(L, fname, idx, "%s index %lld out of range [1, %d]", what, (long long)v, max);
  }
  return (int)(v - 1);
}

/* }====================================================================== */

/* {====================================================================== complex scalars */

int wg_iscomplex(lua_State *L, int idx) {
  return luaL_testudata(L, idx, WG_COMPLEX_MT) != NULL;
}

int wg_isscalar(lua_State *L, int idx) {
  return lua_type(L, idx) == LUA_TNUMBER || wg_iscomplex(L, idx);
}

double complex wg_checkscalar(lua_State *L, int idx, const char *fname) {
  if (lua_type(L, idx) == LUA_TNUMBER) return (double complex)lua_tonumber(L, idx);
  double *z = (double *)luaL_testudata(L, idx, WG_COMPLEX_MT);
  if (z == NULL)
    wg_argerr(L, fname, idx, "number or wagner.Complex expected, got %s", typename_at(L, idx));
  return CMPLX(z[0], z[1]);
}

void wg_pushcomplex(lua_State *L, double complex z) {
  double *p = (double *)lua_newuserdatauv(L, 2 * sizeof(double), 0);
  p[0] = creal(z);
  p[1] = cimag(z);
  luaL_setmetatable(L, WG_COMPLEX_MT);
}

void wg_pushscalar(lua_State *L, double complex z, wg_kind kind) {
  if (kind == WG_REAL)
    lua_pushnumber(L, creal(z));
  else
    wg_pushcomplex(L, z);
}

/* }====================================================================== */

/* {====================================================================== lists of numbers */

double *wg_checknumbers(lua_State *L, int idx, const char *what, int *len, const char *fn) {
  idx = lua_absindex(L, idx);
  wg_mat *v = wg_testmat(L, idx);
  int n;
  if (v != NULL) {
    if (v->kind != WG_REAL || (v->m != 1 && v->n != 1 && wg_mat_numel(v) > 0))
      wg_error(L, fn, "'%s' must be a real vector, got a %dx%d %s matrix", what, v->m, v->n,
               v->kind == WG_REAL ? "real" : "complex");
    n = (int)wg_mat_numel(v);
  } else if (lua_istable(L, idx)) {
    n = (int)luaL_len(L, idx);
  } else {
    wg_error(L, fn, "'%s' must be a list of numbers or a vector, got %s", what, luaL_typename(L, idx));
    return NULL;
  }
  double *x = (double *)lua_newuserdatauv(L, (size_t)(n > 0 ? n : 1) * sizeof(double), 0);
  for (int i = 0; i < n; i++) {
    if (v != NULL) {
      x[i] = WG_RE(v)[i];
    } else {
      lua_geti(L, idx, i + 1);
      if (lua_type(L, -1) != LUA_TNUMBER)
        wg_error(L, fn, "'%s'[%d] must be a number, got %s", what, i + 1, luaL_typename(L, -1));
      x[i] = lua_tonumber(L, -1);
      lua_pop(L, 1);
    }
    if (!isfinite(x[i])) wg_error(L, fn, "'%s'[%d] is %g", what, i + 1, x[i]);
  }
  *len = n;
  return x;
}

/* }====================================================================== */

/* {====================================================================== options */

/* {====================================================================== deprecated names */

/* The one table of renamed option keys: {functions, old, new}, where `functions` is a prefix
 * of the Lua names of the functions the rename applies to ("wagner.cont." for all of
 * continuation, "" for every function). An old key is accepted wherever its new key is, read as
 * the new one, and warned about once per process and function (docs/api.md, "Names"). Old names
 * keep working for one release. */
static const char *const renamed[][3] = {
    {"wagner.cont.", "max_newton", "max_iter"},
    {"wagner.cont.", "newton_tol", "tol"},
    {"wagner.rbf.", "kmeans_maxit", "max_iter"},
    {"wagner.rom.", "kmeans_maxit", "max_iter"},
    {NULL, NULL, NULL},
};

static int renamed_applies(int i, const char *fname) {
  return strncmp(fname, renamed[i][0], strlen(renamed[i][0])) == 0;
}

static const char *renamed_new(const char *old, const char *fname) {
  for (int i = 0; renamed[i][0] != NULL; i++)
    if (renamed_applies(i, fname) && strcmp(renamed[i][1], old) == 0) return renamed[i][2];
  return NULL;
}

static const char *renamed_old(const char *new_, const char *fname, int *from) {
  for (int i = *from; renamed[i][0] != NULL; i++)
    if (renamed_applies(i, fname) && strcmp(renamed[i][2], new_) == 0) {
      *from = i + 1;
      return renamed[i][1];
    }
  return NULL;
}

void wg_deprecated(lua_State *L, const char *fname, const char *old, const char *new_) {
  lua_getfield(L, LUA_REGISTRYINDEX, "wagner.deprecated");
  if (!lua_istable(L, -1)) {
    lua_pop(L, 1);
    lua_newtable(L);
    lua_pushvalue(L, -1);
    lua_setfield(L, LUA_REGISTRYINDEX, "wagner.deprecated");
  }
  lua_pushfstring(L, "%s\n%s", fname, old);
  if (lua_rawget(L, -2) == LUA_TNIL) {
    lua_pop(L, 1);
    lua_pushfstring(L, "%s\n%s", fname, old);
    lua_pushboolean(L, 1);
    lua_rawset(L, -3);
    fprintf(stderr, "%s: warning: '%s' is deprecated, use '%s' (the old name goes in the next "
                    "release)\n", fname, old, new_);
    fflush(stderr);
  } else {
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
}

/* }====================================================================== */

void wg_checkoptions(lua_State *L, int idx, const char *fname, const char *const allowed[]) {
  if (lua_isnoneornil(L, idx)) return;
  if (!lua_istable(L, idx))
    wg_argerr(L, fname, idx, "options table expected, got %s", luaL_typename(L, idx));
  idx = lua_absindex(L, idx);
  lua_pushnil(L);
  while (lua_next(L, idx) != 0) {
    lua_pop(L, 1); /* value */
    int ok = 0;
    if (lua_type(L, -1) == LUA_TSTRING) {
      const char *k = lua_tostring(L, -1);
      for (int i = 0; allowed[i] != NULL; i++)
        if (strcmp(k, allowed[i]) == 0) ok = 1;
      const char *nk = ok ? NULL : renamed_new(k, fname);
      for (int i = 0; nk != NULL && allowed[i] != NULL; i++)
        if (strcmp(nk, allowed[i]) == 0) ok = 1;
    }
    if (!ok) {
      luaL_Buffer b;
      const char *key = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : luaL_typename(L, -1);
      char keybuf[64];
      snprintf(keybuf, sizeof keybuf, "%s", key);
      luaL_buffinit(L, &b);
      for (int i = 0; allowed[i] != NULL; i++) {
        if (i > 0) luaL_addstring(&b, ", ");
        luaL_addstring(&b, allowed[i]);
      }
      luaL_pushresult(&b);
      wg_error(L, fname, "unknown option '%s' (allowed: %s)", keybuf, lua_tostring(L, -1));
    }
  }
}

/* opt[key] pushed, or the value of a deprecated name of key (warned once); both given is an
 * error naming the two. */
static int getopt_field(lua_State *L, int idx, const char *key, const char *fname) {
  if (lua_isnoneornil(L, idx)) return LUA_TNIL;
  int t = lua_getfield(L, idx, key); /* caller pops */
  int from = 0;
  const char *old;
  while ((old = renamed_old(key, fname, &from)) != NULL) {
    int t2 = lua_getfield(L, idx, old);
    if (t2 == LUA_TNIL) {
      lua_pop(L, 1);
      continue;
    }
    if (t != LUA_TNIL)
      wg_error(L, fname, "options '%s' and '%s' (its deprecated name) are both given", key, old);
    wg_deprecated(L, fname, old, key);
    lua_remove(L, -2);
    t = t2;
  }
  return t;
}

int wg_optbool(lua_State *L, int idx, const char *key, int def, const char *fname) {
  int t = getopt_field(L, idx, key, fname);
  if (t == LUA_TNIL) {
    if (!lua_isnoneornil(L, idx)) lua_pop(L, 1);
    return def;
  }
  if (t != LUA_TBOOLEAN)
    wg_error(L, fname, "option '%s' must be a boolean, got %s", key, luaL_typename(L, -1));
  int v = lua_toboolean(L, -1);
  lua_pop(L, 1);
  return v;
}

double wg_optnumber(lua_State *L, int idx, const char *key, double def, const char *fname) {
  int t = getopt_field(L, idx, key, fname);
  if (t == LUA_TNIL) {
    if (!lua_isnoneornil(L, idx)) lua_pop(L, 1);
    return def;
  }
  if (t != LUA_TNUMBER)
    wg_error(L, fname, "option '%s' must be a number, got %s", key, luaL_typename(L, -1));
  double v = lua_tonumber(L, -1);
  lua_pop(L, 1);
  if (isnan(v)) wg_error(L, fname, "option '%s' is NaN", key);
  return v;
}

lua_Integer wg_optinteger(lua_State *L, int idx, const char *key, lua_Integer def,
                          const char *fname) {
  int t = getopt_field(L, idx, key, fname);
  if (t == LUA_TNIL) {
    if (!lua_isnoneornil(L, idx)) lua_pop(L, 1);
    return def;
  }
  if (!lua_isinteger(L, -1))
    wg_error(L, fname, "option '%s' must be an integer, got %s", key,
             t == LUA_TNUMBER ? "a non-integer number" : luaL_typename(L, -1));
  lua_Integer v = lua_tointeger(L, -1);
  lua_pop(L, 1);
  return v;
}

/* }====================================================================== */

/* {====================================================================== progress */

static double mono_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int wg_progress_start(wg_progress *p, const char *fn) {
  p->fn = fn;
  p->t0 = mono_now();
  p->shown = 0;
  p->width = 0;
  return isatty(STDERR_FILENO);
}

void wg_progress_show(wg_progress *p, const char *fmt, ...) {
  if (!p->shown && mono_now() - p->t0 < 0.5) return;
  char buf[200];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  int n = fprintf(stderr, "\r%s: %s   ", p->fn, buf);
  if (n > p->width) p->width = n;
  p->shown = 1;
  fflush(stderr);
}

void wg_progress_end(wg_progress *p) {
  if (!p->shown) return;
  fprintf(stderr, "\r%*s\r", p->width, "");
  fflush(stderr);
  p->shown = 0;
}

/* }====================================================================== */

void wg_push_perstate(lua_State *L, const double *v, int n, int names) {
  lua_createtable(L, n, n);
  for (int i = 0; i < n; i++) {
    lua_pushnumber(L, v[i]);
    lua_rawseti(L, -2, i + 1);
    if (names && lua_geti(L, names, i + 1) == LUA_TSTRING) {
      lua_pushnumber(L, v[i]);
      lua_rawset(L, -3);
    } else if (names) {
      lua_pop(L, 1);
    }
  }
}

/* {====================================================================== userdata types */

void wg_newtype(lua_State *L, const char *name, const luaL_Reg *methods, const luaL_Reg *meta) {
  luaL_newmetatable(L, name);
  if (meta != NULL) luaL_setfuncs(L, meta, 0);
  lua_newtable(L);
  if (methods != NULL) luaL_setfuncs(L, methods, 0);
  if (lua_getfield(L, -2, "__index") == LUA_TNIL || lua_isboolean(L, -1)) {
    lua_pop(L, 1);
    lua_pushvalue(L, -1);
    lua_setfield(L, -3, "__index");
  } else {
    lua_pop(L, 1);
  }
  lua_remove(L, -2); /* the metatable stays in the registry */
}

void *wg_checkobj(lua_State *L, int idx, const char *name, const char *fname) {
  void *ud = luaL_testudata(L, idx, name);
  if (ud == NULL) wg_argerr(L, fname, idx, "%s expected, got %s", name, typename_at(L, idx));
  if (WG_OBJ(ud) == NULL) wg_argerr(L, fname, idx, "attempt to use a closed %s", name);
  return ud;
}

#define WG_BOX_MT "wagner_box" /* not "wagner.<Type>": no user-visible type */

static int box_gc(lua_State *L) {
  wg_box_free((wg_box *)luaL_checkudata(L, 1, WG_BOX_MT));
  return 0;
}

void wg_box_free(wg_box *b) {
  if (b->p != NULL && b->fr != NULL) b->fr(b->p);
  b->p = NULL;
}

wg_box *wg_pushbox(lua_State *L, void (*fr)(void *)) {
  wg_box *b = (wg_box *)lua_newuserdatauv(L, sizeof *b, 0);
  b->p = NULL;
  b->fr = fr;
  if (luaL_newmetatable(L, WG_BOX_MT)) {
    lua_pushcfunction(L, box_gc);
    lua_setfield(L, -2, "__gc");
    lua_pushcfunction(L, box_gc);
    lua_setfield(L, -2, "__close");
  }
  lua_setmetatable(L, -2);
  return b;
}

void *wg_pushscratch(lua_State *L, size_t bytes, const char *fname) {
  wg_box *b = wg_pushbox(L, free);
  b->p = calloc(bytes > 0 ? bytes : 1, 1);
  if (b->p == NULL) wg_error(L, fname, "out of memory (%zu bytes of scratch)", bytes);
  return b->p;
}

/* }====================================================================== */

/* {====================================================================== the callback trampoline */

static int cb_msgh(lua_State *L) {
  const char *msg = lua_tostring(L, 1);
  if (msg == NULL) return 1; /* a non-string error object travels unchanged */
  luaL_traceback(L, L, msg, 1);
  return 1;
}

int wg_cb_pcall(lua_State *L, int nargs, int nres) {
  int base = lua_gettop(L) - nargs; /* the function */
  lua_pushcfunction(L, cb_msgh);
  lua_insert(L, base);
  int rc = lua_pcall(L, nargs, nres, base);
  lua_remove(L, base);
  return rc == LUA_OK;
}

wg_status wg_cb_read(lua_State *L, const char *key, double *out, int m, int n, wg_err *err) {
  wg_mat *M = wg_testmat(L, -1);
  wg_status st = WG_OK;
  if (M != NULL) {
    if (M->kind != WG_REAL || (long)M->m * M->n != (long)m * n || (n > 1 && (M->m != m || M->n != n)))
      st = wg_err_set(err, WG_EDIM, "the Lua function %s returned a %dx%d matrix, expected %dx%d",
                      key, M->m, M->n, m, n);
    else
      memcpy(out, WG_RE(M), sizeof(double) * (size_t)m * (size_t)n);
  } else if (lua_type(L, -1) == LUA_TNUMBER && m * n == 1) {
    out[0] = lua_tonumber(L, -1);
  } else if (lua_istable(L, -1) && n == 1) {
    if ((int)luaL_len(L, -1) != m)
      st = wg_err_set(err, WG_EDIM, "the Lua function %s returned %d values, expected %d numbers",
                      key, (int)luaL_len(L, -1), m);
    for (int i = 0; st == WG_OK && i < m; i++) {
      lua_rawgeti(L, -1, i + 1);
      int isnum;
      out[i] = lua_tonumberx(L, -1, &isnum);
      lua_pop(L, 1);
      if (!isnum)
        st = wg_err_set(err, WG_ECALLBACK, "the Lua function %s returned a non-number at [%d]",
                        key, i + 1);
    }
  } else if (lua_istable(L, -1)) { /* n x n as a list of rows */
    for (int i = 0; st == WG_OK && i < m; i++) {
      if (lua_rawgeti(L, -1, i + 1) != LUA_TTABLE || (int)luaL_len(L, -1) != n)
        st = wg_err_set(err, WG_EDIM, "the Lua function %s must return %d rows of %d numbers", key, m, n);
      for (int j = 0; st == WG_OK && j < n; j++) {
        lua_rawgeti(L, -1, j + 1);
        int isnum;
        out[i + (size_t)m * j] = lua_tonumberx(L, -1, &isnum);
        lua_pop(L, 1);
        if (!isnum) st = wg_err_set(err, WG_ECALLBACK, "the Lua function %s returned a non-number", key);
      }
      lua_pop(L, 1);
    }
  } else {
    st = wg_err_set(err, WG_ECALLBACK, "the Lua function %s must return %s, got %s", key,
                    n == 1 ? "a list of numbers or a vector" : "a matrix", luaL_typename(L, -1));
  }
  lua_pop(L, 1);
  return st;
}


/* }====================================================================== */
