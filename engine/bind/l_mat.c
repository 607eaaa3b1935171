/* The wagner.Matrix type: constructors, element access, slicing, assembly, operators and
 * printing. The linear algebra methods are registered by l_linalg.c. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <lapacke.h>

#include "l_util.h"

/* {====================================================================== helpers */

/* The kind named by the string at idx ("real" / "complex"), or def when absent. */
static wg_kind optkind(lua_State *L, int idx, wg_kind def, const char *fname) {
  if (lua_isnoneornil(L, idx)) return def;
  const char *s = lua_tostring(L, idx);
  if (lua_type(L, idx) == LUA_TSTRING) {
    if (strcmp(s, "real") == 0) return WG_REAL;
    if (strcmp(s, "complex") == 0) return WG_COMPLEX;
    return (wg_kind)wg_argerr(L, fname, idx, "kind must be \"real\" or \"complex\", got \"%s\"", s);
  }
  return (wg_kind)wg_argerr(L, fname, idx, "kind must be \"real\" or \"complex\", got %s",
                            luaL_typename(L, idx));
}


static void call_or_raise(lua_State *L, wg_status s, const wg_err *err, const char *fname) {
  if (s != WG_OK) wg_raise(L, fname, err);
}

static wg_kind kind2(const wg_mat *A, const wg_mat *B) {
  return (A->kind == WG_COMPLEX || B->kind == WG_COMPLEX) ? WG_COMPLEX : WG_REAL;
}

static wg_kind kind_with_scalar(const wg_mat *A, double complex z) {
  return (A->kind == WG_COMPLEX || cimag(z) != 0.0) ? WG_COMPLEX : WG_REAL;
}

/* A scalar argument that may be a Complex: the result is complex when the scalar is a
 * wagner.Complex, even one with a zero imaginary part (the user asked for complex). */
static wg_kind kind_with_arg(lua_State *L, const wg_mat *A, int idx, double complex z) {
  return (wg_iscomplex(L, idx) || kind_with_scalar(A, z) == WG_COMPLEX) ? WG_COMPLEX : WG_REAL;
}

/* }====================================================================== */

/* {====================================================================== constructors */

static int mat_zeros(lua_State *L) {
  const char *fn = "wagner.mat.zeros";
  wg_checknargs(L, 3, fn);
  int m = wg_checkdim(L, 1, fn, "row count", 0);
  int n = wg_checkdim(L, 2, fn, "column count", 0);
  wg_newmat(L, m, n, optkind(L, 3, WG_REAL, fn), fn);
  return 1;
}

static int mat_ones(lua_State *L) {
  const char *fn = "wagner.mat.ones";
  wg_checknargs(L, 3, fn);
  int m = wg_checkdim(L, 1, fn, "row count", 0);
  int n = wg_checkdim(L, 2, fn, "column count", 0);
  wg_mat *A = wg_newmat(L, m, n, optkind(L, 3, WG_REAL, fn), fn);
  wg_mat_fill(A, 1.0, NULL);
  return 1;
}

static int mat_eye(lua_State *L) {
  const char *fn = "wagner.mat.eye";
  wg_checknargs(L, 3, fn);
  int m = wg_checkdim(L, 1, fn, "row count", 0);
  int n = m, kidx = 2;
  if (lua_type(L, 2) == LUA_TNUMBER) {
    n = wg_checkdim(L, 2, fn, "column count", 0);
    kidx = 3;
  }
  wg_mat *A = wg_newmat(L, m, n, optkind(L, kidx, WG_REAL, fn), fn);
  wg_mat_eye(A);
  return 1;
}

/* Reads one element of a constructor table (at stack top) into C(i,j). */
static void store_elem(lua_State *L, wg_mat *C, int i, int j, const char *fn, int arg) {
  if (!wg_isscalar(L, -1))
    wg_argerr(L, fn, arg, "element (%d,%d) must be a number or wagner.Complex, got %s", i + 1,
              j + 1, luaL_typename(L, -1));
  double complex z = wg_checkscalar(L, -1, fn);
  if (C->kind == WG_REAL) {
    if (cimag(z) != 0.0 || wg_iscomplex(L, -1))
      wg_argerr(L, fn, arg, "element (%d,%d) is complex but kind \"real\" was asked for", i + 1,
                j + 1);
    WG_AT(C, i, j) = creal(z);
  } else {
    WG_CAT(C, i, j) = z;
  }
}

/* Scans a constructor table: shape (nested or flat) and whether any element is complex. */
static void scan_table(lua_State *L, int t, int *m, int *n, int *nested, int *anycx, const char *fn) {
  lua_Integer rows = luaL_len(L, t);
  *anycx = 0;
  if (rows == 0) {
    *m = 0; *n = 0; *nested = 0;
    return;
  }
  if (rows > WG_MAT_MAXDIM) wg_argerr(L, fn, t, "table has too many rows (%lld)", (long long)rows);
  lua_geti(L, t, 1);
  *nested = lua_istable(L, -1);
  lua_pop(L, 1);
  if (!*nested) { /* a flat list: a column vector */
    *m = (int)rows; *n = 1;
    for (lua_Integer i = 1; i <= rows; i++) {
      lua_geti(L, t, i);
      if (wg_iscomplex(L, -1)) *anycx = 1;
      else if (lua_type(L, -1) != LUA_TNUMBER)
        wg_argerr(L, fn, t, "element %lld must be a number or wagner.Complex, got %s", (long long)i,
                  luaL_typename(L, -1));
      lua_pop(L, 1);
    }
    return;
  }
  lua_Integer cols = -1;
  for (lua_Integer i = 1; i <= rows; i++) {
    lua_geti(L, t, i);
    if (!lua_istable(L, -1))
      wg_argerr(L, fn, t, "row %lld must be a table (a list of numbers), got %s", (long long)i,
                luaL_typename(L, -1));
    lua_Integer c = luaL_len(L, -1);
    if (cols < 0) cols = c;
    else if (c != cols)
      wg_argerr(L, fn, t, "row %lld has %lld elements but row 1 has %lld", (long long)i,
                (long long)c, (long long)cols);
    if (c > WG_MAT_MAXDIM) wg_argerr(L, fn, t, "row %lld is too long (%lld)", (long long)i, (long long)c);
    for (lua_Integer j = 1; j <= c; j++) {
      lua_geti(L, -1, j);
      if (wg_iscomplex(L, -1)) *anycx = 1;
      else if (lua_type(L, -1) != LUA_TNUMBER)
        wg_argerr(L, fn, t, "element (%lld,%lld) must be a number or wagner.Complex, got %s",
                  (long long)i, (long long)j, luaL_typename(L, -1));
      lua_pop(L, 1);
    }
    lua_pop(L, 1);
  }
  *m = (int)rows; *n = (int)cols;
}

static int mat_new(lua_State *L) {
  const char *fn = "wagner.mat.new";
  wg_checknargs(L, 2, fn);
  if (!lua_istable(L, 1))
    return wg_argerr(L, fn, 1, "table of rows (or list of numbers) expected, got %s",
                     luaL_typename(L, 1));
  int m, n, nested, anycx;
  scan_table(L, 1, &m, &n, &nested, &anycx, fn);
  wg_kind k = optkind(L, 2, anycx ? WG_COMPLEX : WG_REAL, fn);
  wg_mat *C = wg_newmat(L, m, n, k, fn);
  for (int i = 0; i < m; i++) {
    lua_geti(L, 1, i + 1);
    if (nested) {
      for (int j = 0; j < n; j++) {
        lua_geti(L, -1, j + 1);
        store_elem(L, C, i, j, fn, 1);
        lua_pop(L, 1);
      }
    } else {
      store_elem(L, C, i, 0, fn, 1);
    }
    lua_pop(L, 1);
  }
  return 1;
}

/* wagner.mat.row{...}: a 1 x n row vector. */
static int mat_row_ctor(lua_State *L) {
  const char *fn = "wagner.mat.row";
  if (!lua_istable(L, 1))
    return wg_argerr(L, fn, 1, "list of numbers expected, got %s", luaL_typename(L, 1));
  lua_settop(L, 2);
  lua_pushcfunction(L, mat_new);
  lua_insert(L, 1);
  lua_call(L, 2, 1); /* column vector */
  wg_mat *v = wg_checkmat(L, -1, fn);
  if (v->n != 1) return wg_argerr(L, fn, 1, "a flat list of numbers expected, not a table of rows");
  v->n = v->m;
  v->m = 1;
  return 1;
}

static int mat_diag_ctor(lua_State *L) {
  const char *fn = "wagner.mat.diag";
  wg_checknargs(L, 1, fn);
  if (lua_istable(L, 1)) {
    lua_pushcfunction(L, mat_new);
    lua_pushvalue(L, 1);
    lua_call(L, 1, 1);
    lua_replace(L, 1);
  }
  wg_mat *v = wg_checkmat(L, 1, fn);
  if (v->m != 1 && v->n != 1 && wg_mat_numel(v) > 0)
    return wg_argerr(L, fn, 1, "vector expected, got a %dx%d matrix (use A:diag() to extract a "
                     "diagonal)", v->m, v->n);
  int n = (int)wg_mat_numel(v);
  wg_mat *D = wg_newmat(L, n, n, v->kind, fn);
  for (int i = 0; i < n; i++) {
    if (v->kind == WG_REAL) WG_AT(D, i, i) = WG_RE(v)[i];
    else WG_CAT(D, i, i) = WG_CX(v)[i];
  }
  return 1;
}

static int mat_linspace(lua_State *L) {
  const char *fn = "wagner.mat.linspace";
  wg_checknargs(L, 3, fn);
  double a = luaL_checknumber(L, 1), b = luaL_checknumber(L, 2);
  if (!isfinite(a)) return wg_argerr(L, fn, 1, "start must be finite, got %g", a);
  if (!isfinite(b)) return wg_argerr(L, fn, 2, "stop must be finite, got %g", b);
  int n = wg_checkdim(L, 3, fn, "point count", 1);
  wg_mat *v = wg_newmat(L, n, 1, WG_REAL, fn);
  if (n == 1) {
    WG_RE(v)[0] = b;
    return 1;
  }
  double h = (b - a) / (double)(n - 1);
  for (int i = 0; i < n; i++) WG_RE(v)[i] = a + h * (double)i;
  WG_RE(v)[n - 1] = b; /* exact end point */
  return 1;
}

/* Random matrices by LAPACK's xLARNV. The stream state (xLARNV's 4-integer seed) lives in a
 * userdata upvalue, as lmathlib keeps math.random's, so there is no global state. */
typedef struct { lapack_int iseed[4]; } rand_state;

static void seed_state(rand_state *st, lua_Integer seed) {
  unsigned long long s = (unsigned long long)seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull;
  for (int i = 0; i < 4; i++) {
    s ^= s >> 29;
    s *= 0xBF58476D1CE4E5B9ull;
    st->iseed[i] = (lapack_int)((s >> 20) % 4096u);
  }
  st->iseed[3] |= 1; /* xLARNV requires iseed(4) odd */
}

static int mat_random(lua_State *L) {
  const char *fn = "wagner.mat.random";
  static const char *const opts[] = {"seed", "dist", "kind", NULL};
  wg_checknargs(L, 3, fn);
  int m = wg_checkdim(L, 1, fn, "row count", 0);
  int n = wg_checkdim(L, 2, fn, "column count", 0);
  wg_checkoptions(L, 3, fn, opts);
  rand_state *st = (rand_state *)lua_touserdata(L, lua_upvalueindex(1));
  rand_state local = *st, *use = st;
  if (!lua_isnoneornil(L, 3)) {
    lua_getfield(L, 3, "seed");
    if (!lua_isnil(L, -1)) {
      if (!lua_isinteger(L, -1)) return wg_error(L, fn, "option 'seed' must be an integer");
      seed_state(&local, lua_tointeger(L, -1));
      use = &local;
    }
    lua_pop(L, 1);
  }
  lapack_int idist = 1; /* uniform (0,1) */
  wg_kind k = WG_REAL;
  if (!lua_isnoneornil(L, 3)) {
    lua_getfield(L, 3, "dist");
    if (!lua_isnil(L, -1)) {
      const char *d = lua_tostring(L, -1);
      if (d != NULL && strcmp(d, "uniform") == 0) idist = 1;
      else if (d != NULL && strcmp(d, "symmetric") == 0) idist = 2;
      else if (d != NULL && strcmp(d, "normal") == 0) idist = 3;
      else return wg_error(L, fn, "option 'dist' must be \"uniform\" (0,1), \"symmetric\" (-1,1) or "
                           "\"normal\", got %s", d != NULL ? d : luaL_typename(L, -1));
    }
    lua_pop(L, 1);
    lua_getfield(L, 3, "kind");
    k = optkind(L, lua_gettop(L), WG_REAL, fn);
    lua_pop(L, 1);
  }
  wg_mat *A = wg_newmat(L, m, n, k, fn);
  size_t N = wg_mat_numel(A) * (k == WG_COMPLEX ? 2u : 1u);
  /* xLARNV takes at most a lapack_int count per call */
  for (size_t off = 0; off < N;) {
    size_t chunk = N - off > 1u << 30 ? 1u << 30 : N - off;
    LAPACKE_dlarnv_work(idist, use->iseed, (lapack_int)chunk, WG_RE(A) + off);
    off += chunk;
  }
  return 1;
}

/* Collects the matrix arguments of hcat/vcat (numbers are not accepted). */
static int mat_cat(lua_State *L, int vertical) {
  const char *fn = vertical ? "wagner.mat.vcat" : "wagner.mat.hcat";
  int nargs = lua_gettop(L);
  if (nargs == 0) return wg_error(L, fn, "expected at least one matrix");
  int total = 0, other = -1;
  wg_kind k = WG_REAL;
  for (int a = 1; a <= nargs; a++) {
    wg_mat *A = wg_checkmat(L, a, fn);
    int along = vertical ? A->m : A->n, across = vertical ? A->n : A->m;
    if (other < 0) other = across;
    else if (across != other)
      return wg_argerr(L, fn, a, "matrix is %dx%d but argument #1 has %d %s", A->m, A->n, other,
                       vertical ? "columns" : "rows");
    if ((long long)total + along > WG_MAT_MAXDIM) return wg_error(L, fn, "result is too large");
    total += along;
    if (A->kind == WG_COMPLEX) k = WG_COMPLEX;
  }
  wg_mat *C = vertical ? wg_newmat(L, total, other, k, fn) : wg_newmat(L, other, total, k, fn);
  int pos = 0;
  wg_err err;
  for (int a = 1; a <= nargs; a++) {
    wg_mat *A = wg_testmat(L, a);
    call_or_raise(L, wg_mat_set_block(C, vertical ? pos : 0, vertical ? 0 : pos, A, &err), &err, fn);
    pos += vertical ? A->m : A->n;
  }
  return 1;
}

static int mat_hcat(lua_State *L) { return mat_cat(L, 0); }
static int mat_vcat(lua_State *L) { return mat_cat(L, 1); }

/* wagner.mat.block{{A, B}, {C, D}}: block assembly; every block row must have equal heights
 * and every block column equal widths. */
static int mat_block(lua_State *L) {
  const char *fn = "wagner.mat.block";
  wg_checknargs(L, 1, fn);
  luaL_checktype(L, 1, LUA_TTABLE);
  lua_Integer br = luaL_len(L, 1), bc = -1;
  if (br == 0) return wg_argerr(L, fn, 1, "at least one block row expected");
  int m = 0, n = 0;
  wg_kind k = WG_REAL;
  for (lua_Integer bi = 1; bi <= br; bi++) {
    if (lua_geti(L, 1, bi) != LUA_TTABLE)
      return wg_argerr(L, fn, 1, "block row %lld must be a table of matrices", (long long)bi);
    lua_Integer c = luaL_len(L, -1);
    if (bc < 0) bc = c;
    else if (c != bc)
      return wg_argerr(L, fn, 1, "block row %lld has %lld blocks but row 1 has %lld", (long long)bi,
                       (long long)c, (long long)bc);
    int height = -1, width = 0;
    for (lua_Integer bj = 1; bj <= c; bj++) {
      lua_geti(L, -1, bj);
      wg_mat *A = wg_testmat(L, -1);
      if (A == NULL)
        return wg_argerr(L, fn, 1, "block (%lld,%lld) must be a wagner.Matrix, got %s",
                         (long long)bi, (long long)bj, luaL_typename(L, -1));
      if (height < 0) height = A->m;
      else if (A->m != height)
        return wg_argerr(L, fn, 1, "block (%lld,%lld) is %dx%d but block (%lld,1) has %d rows",
                         (long long)bi, (long long)bj, A->m, A->n, (long long)bi, height);
      width += A->n;
      if (A->kind == WG_COMPLEX) k = WG_COMPLEX;
      lua_pop(L, 1);
    }
    if (bi == 1) n = width;
    else if (width != n)
      return wg_argerr(L, fn, 1, "block row %lld is %d columns wide but block row 1 is %d",
                       (long long)bi, width, n);
    m += height < 0 ? 0 : height;
    lua_pop(L, 1);
  }
  /* column widths must agree across block rows */
  for (lua_Integer bj = 1; bj <= bc; bj++) {
    int w = -1;
    for (lua_Integer bi = 1; bi <= br; bi++) {
      lua_geti(L, 1, bi);
      lua_geti(L, -1, bj);
      wg_mat *A = wg_testmat(L, -1);
      if (w < 0) w = A->n;
      else if (A->n != w)
        return wg_argerr(L, fn, 1, "block (%lld,%lld) is %dx%d but block (1,%lld) has %d columns",
                         (long long)bi, (long long)bj, A->m, A->n, (long long)bj, w);
      lua_pop(L, 2);
    }
  }
  wg_mat *C = wg_newmat(L, m, n, k, fn);
  int cidx = lua_gettop(L);
  wg_err err;
  int i0 = 0;
  for (lua_Integer bi = 1; bi <= br; bi++) {
    lua_geti(L, 1, bi);
    int j0 = 0, h = 0;
    for (lua_Integer bj = 1; bj <= bc; bj++) {
      lua_geti(L, -1, bj);
      wg_mat *A = wg_testmat(L, -1);
      call_or_raise(L, wg_mat_set_block(C, i0, j0, A, &err), &err, fn);
      j0 += A->n;
      h = A->m;
      lua_pop(L, 1);
    }
    i0 += h;
    lua_pop(L, 1);
  }
  lua_settop(L, cidx);
  return 1;
}

static int kron(lua_State *L, const char *fn) {
  wg_mat *A = wg_checkmat(L, 1, fn), *B = wg_checkmat(L, 2, fn);
  long long m = (long long)A->m * B->m, n = (long long)A->n * B->n;
  if (m > WG_MAT_MAXDIM || n > WG_MAT_MAXDIM)
    return wg_error(L, fn, "kron of %dx%d and %dx%d is too large", A->m, A->n, B->m, B->n);
  wg_mat *C = wg_newmat(L, (int)m, (int)n, kind2(A, B), fn);
  wg_err err;
  call_or_raise(L, wg_mat_kron(C, A, B, &err), &err, fn);
  return 1;
}

static int mat_kron(lua_State *L) { return kron(L, "wagner.mat.kron"); }
static int mat_kron_method(lua_State *L) { return kron(L, "Matrix:kron"); }

/* wagner.mat{...}: the module table's __call, i.e. wagner.mat.new without the table itself. */
static int mat_module_call(lua_State *L) {
  lua_remove(L, 1);
  return mat_new(L);
}

static int mat_is_matrix(lua_State *L) {
  lua_pushboolean(L, wg_testmat(L, 1) != NULL);
  return 1;
}

/* }====================================================================== */

/* {====================================================================== element access */

/* Resolves (i [, j]) at stack positions a, a+1 to 0-based (i, j); a single index is allowed for
 * vectors. Returns the stack position after the indices. */
static int get_ij(lua_State *L, const wg_mat *A, int a, int *i, int *j, int single,
                  const char *fn) {
  if (single && (A->m == 1 || A->n == 1)) {
    int p = wg_checkindex(L, a, (int)wg_mat_numel(A), fn, "element");
    *i = A->m == 1 ? 0 : p;
    *j = A->m == 1 ? p : 0;
    return a + 1;
  }
  if (single)
    wg_argerr(L, fn, a + 1, "column index expected (a single index is for vectors; the matrix is "
              "%dx%d)", A->m, A->n);
  *i = wg_checkindex(L, a, A->m, fn, "row");
  *j = wg_checkindex(L, a + 1, A->n, fn, "column");
  return a + 2;
}

static int get_elem(lua_State *L, const char *fn) {
  wg_mat *A = wg_checkmat(L, 1, fn);
  int i, j;
  get_ij(L, A, 2, &i, &j, lua_isnoneornil(L, 3), fn);
  wg_pushscalar(L, wg_mat_getz(A, (size_t)j * A->m + i), A->kind);
  return 1;
}

static int mat_get(lua_State *L) { return get_elem(L, "Matrix:get"); }
static int mat_call(lua_State *L) { return get_elem(L, "Matrix:__call"); }

static int mat_set(lua_State *L) {
  const char *fn = "Matrix:set";
  wg_mat *A = wg_checkmat(L, 1, fn);
  int i, j;
  int nargs = lua_gettop(L);
  if (nargs < 3) return wg_error(L, fn, "expected A:set(i, j, x) or v:set(i, x)");
  int v = get_ij(L, A, 2, &i, &j, nargs == 3, fn);
  double complex z = wg_checkscalar(L, v, fn);
  if (A->kind == WG_REAL) {
    if (cimag(z) != 0.0 || wg_iscomplex(L, v))
      return wg_argerr(L, fn, v, "cannot store a complex value in a real matrix (use "
                       "A:to_complex() first)");
    WG_AT(A, i, j) = creal(z);
  } else {
    WG_CAT(A, i, j) = z;
  }
  lua_settop(L, 1);
  return 1;
}

static int mat_size(lua_State *L) {
  wg_mat *A = wg_checkmat(L, 1, "Matrix:size");
  lua_pushinteger(L, A->m);
  lua_pushinteger(L, A->n);
  return 2;
}

static int mat_nrows(lua_State *L) {
  lua_pushinteger(L, wg_checkmat(L, 1, "Matrix:nrows")->m);
  return 1;
}

static int mat_ncols(lua_State *L) {
  lua_pushinteger(L, wg_checkmat(L, 1, "Matrix:ncols")->n);
  return 1;
}

static int mat_len(lua_State *L) {
  lua_pushinteger(L, (lua_Integer)wg_mat_numel(wg_checkmat(L, 1, "Matrix:__len")));
  return 1;
}

static int mat_is_complex(lua_State *L) {
  lua_pushboolean(L, wg_checkmat(L, 1, "Matrix:is_complex")->kind == WG_COMPLEX);
  return 1;
}

static int mat_kind(lua_State *L) {
  lua_pushstring(L, wg_checkmat(L, 1, "Matrix:kind")->kind == WG_COMPLEX ? "complex" : "real");
  return 1;
}

/* }====================================================================== */

/* {====================================================================== slicing */

/* A:sub(i1, i2, j1, j2): the block of rows i1..i2 and columns j1..j2 (inclusive, 1-based). */
static int mat_sub(lua_State *L) {
  const char *fn = "Matrix:sub";
  wg_mat *A = wg_checkmat(L, 1, fn);
  int i1 = wg_checkindex(L, 2, A->m, fn, "first row");
  int i2 = wg_checkindex(L, 3, A->m, fn, "last row");
  int j1 = wg_checkindex(L, 4, A->n, fn, "first column");
  int j2 = wg_checkindex(L, 5, A->n, fn, "last column");
  if (i2 < i1) return wg_argerr(L, fn, 3, "last row %d is before first row %d", i2 + 1, i1 + 1);
  if (j2 < j1) return wg_argerr(L, fn, 5, "last column %d is before first column %d", j2 + 1, j1 + 1);
  wg_mat *C = wg_newmat(L, i2 - i1 + 1, j2 - j1 + 1, A->kind, fn);
  wg_err err;
  call_or_raise(L, wg_mat_get_block(C, A, i1, j1, &err), &err, fn);
  return 1;
}

static int mat_row(lua_State *L) {
  const char *fn = "Matrix:row";
  wg_mat *A = wg_checkmat(L, 1, fn);
  int i = wg_checkindex(L, 2, A->m, fn, "row");
  wg_mat *C = wg_newmat(L, 1, A->n, A->kind, fn);
  wg_err err;
  call_or_raise(L, wg_mat_get_block(C, A, i, 0, &err), &err, fn);
  return 1;
}

static int mat_col(lua_State *L) {
  const char *fn = "Matrix:col";
  wg_mat *A = wg_checkmat(L, 1, fn);
  int j = wg_checkindex(L, 2, A->n, fn, "column");
  wg_mat *C = wg_newmat(L, A->m, 1, A->kind, fn);
  wg_err err;
  call_or_raise(L, wg_mat_get_block(C, A, 0, j, &err), &err, fn);
  return 1;
}

static void set_block_checked(lua_State *L, wg_mat *A, int i0, int j0, wg_mat *B, int bidx,
                              const char *fn) {
  if (A->kind == WG_REAL && B->kind == WG_COMPLEX)
    wg_argerr(L, fn, bidx, "cannot store a complex block in a real matrix (use A:to_complex() "
              "first)");
  if ((long long)i0 + B->m > A->m || (long long)j0 + B->n > A->n)
    wg_argerr(L, fn, bidx, "a %dx%d block at (%d,%d) does not fit in a %dx%d matrix", B->m, B->n,
              i0 + 1, j0 + 1, A->m, A->n);
  wg_err err;
  call_or_raise(L, wg_mat_set_block(A, i0, j0, B, &err), &err, fn);
}

/* A:set_sub(i, j, B): writes B with its top-left corner at (i, j). */
static int mat_set_sub(lua_State *L) {
  const char *fn = "Matrix:set_sub";
  wg_mat *A = wg_checkmat(L, 1, fn);
  int i = wg_checkindex(L, 2, A->m, fn, "row");
  int j = wg_checkindex(L, 3, A->n, fn, "column");
  wg_mat *B = wg_checkmat(L, 4, fn);
  set_block_checked(L, A, i, j, B, 4, fn);
  lua_settop(L, 1);
  return 1;
}

/* A:set_row(i, v) / A:set_col(j, v): v a vector (row or column) of the right length. */
static int set_line(lua_State *L, int is_row) {
  const char *fn = is_row ? "Matrix:set_row" : "Matrix:set_col";
  wg_mat *A = wg_checkmat(L, 1, fn);
  int k = wg_checkindex(L, 2, is_row ? A->m : A->n, fn, is_row ? "row" : "column");
  wg_mat *v = wg_checkmat(L, 3, fn);
  int len = is_row ? A->n : A->m;
  if ((v->m != 1 && v->n != 1) || (int)wg_mat_numel(v) != len)
    return wg_argerr(L, fn, 3, "vector of length %d expected, got a %dx%d matrix", len, v->m, v->n);
  wg_mat view; /* the vector seen with the line's shape */
  wg_mat_init(&view, is_row ? 1 : len, is_row ? len : 1, v->kind, v->data);
  set_block_checked(L, A, is_row ? k : 0, is_row ? 0 : k, &view, 3, fn);
  lua_settop(L, 1);
  return 1;
}

static int mat_set_row(lua_State *L) { return set_line(L, 1); }
static int mat_set_col(lua_State *L) { return set_line(L, 0); }

static int mat_diag(lua_State *L) {
  const char *fn = "Matrix:diag";
  wg_mat *A = wg_checkmat(L, 1, fn);
  int r = A->m < A->n ? A->m : A->n;
  wg_mat *d = wg_newmat(L, r, 1, A->kind, fn);
  for (int i = 0; i < r; i++) {
    if (A->kind == WG_REAL) WG_RE(d)[i] = WG_AT(A, i, i);
    else WG_CX(d)[i] = WG_CAT(A, i, i);
  }
  return 1;
}

static int mat_copy(lua_State *L) {
  wg_pushcopy(L, wg_checkmat(L, 1, "Matrix:copy"), "Matrix:copy");
  return 1;
}

static int mat_reshape(lua_State *L) {
  const char *fn = "Matrix:reshape";
  wg_mat *A = wg_checkmat(L, 1, fn);
  int m = wg_checkdim(L, 2, fn, "row count", 0);
  int n = wg_checkdim(L, 3, fn, "column count", 0);
  if ((size_t)m * (size_t)n != wg_mat_numel(A))
    return wg_error(L, fn, "cannot reshape a %dx%d matrix (%zu elements) to %dx%d", A->m, A->n,
                    wg_mat_numel(A), m, n);
  wg_mat *C = wg_pushcopy(L, A, fn);
  C->m = m;
  C->n = n;
  return 1;
}

static int mat_to_complex(lua_State *L) {
  const char *fn = "Matrix:to_complex";
  wg_mat *A = wg_checkmat(L, 1, fn);
  wg_mat *C = wg_newmat(L, A->m, A->n, WG_COMPLEX, fn);
  wg_mat_copy(C, A, NULL);
  return 1;
}

typedef wg_status (*unary_fn)(wg_mat *, const wg_mat *, wg_err *);

static int unary_real(lua_State *L, unary_fn f, const char *fn) {
  wg_mat *A = wg_checkmat(L, 1, fn);
  wg_mat *C = wg_newmat(L, A->m, A->n, WG_REAL, fn);
  wg_err err;
  call_or_raise(L, f(C, A, &err), &err, fn);
  return 1;
}

static int mat_real(lua_State *L) { return unary_real(L, wg_mat_real, "Matrix:real"); }
static int mat_imag(lua_State *L) { return unary_real(L, wg_mat_imag, "Matrix:imag"); }
static int mat_abs(lua_State *L) { return unary_real(L, wg_mat_abs, "Matrix:abs"); }

static int mat_conj(lua_State *L) {
  const char *fn = "Matrix:conj";
  wg_mat *A = wg_checkmat(L, 1, fn);
  wg_mat *C = wg_newmat(L, A->m, A->n, A->kind, fn);
  wg_err err;
  call_or_raise(L, wg_mat_conj(C, A, &err), &err, fn);
  return 1;
}

static int transpose(lua_State *L, int herm, const char *fn) {
  wg_mat *A = wg_checkmat(L, 1, fn);
  wg_mat *C = wg_newmat(L, A->n, A->m, A->kind, fn);
  wg_err err;
  call_or_raise(L, wg_mat_transpose(C, A, herm, &err), &err, fn);
  return 1;
}

static int mat_t(lua_State *L) { return transpose(L, 0, "Matrix:t"); }
static int mat_h(lua_State *L) { return transpose(L, 1, "Matrix:h"); }

/* }====================================================================== */

/* {====================================================================== arithmetic */

/* Binary + and -: matrix with matrix (same shape) or with a scalar (added to every element). */
static int addsub(lua_State *L, double complex sign, const char *fn) {
  wg_mat *A = wg_testmat(L, 1), *B = wg_testmat(L, 2);
  wg_err err;
  if (A != NULL && B != NULL) {
    if (A->m != B->m || A->n != B->n)
      return wg_error(L, fn, "operands are %dx%d and %dx%d", A->m, A->n, B->m, B->n);
    wg_mat *C = wg_newmat(L, A->m, A->n, kind2(A, B), fn);
    call_or_raise(L, wg_mat_axpby(C, 1.0, A, sign, B, &err), &err, fn);
    return 1;
  }
  if (A != NULL) { /* A op s */
    if (!wg_isscalar(L, 2))
      return wg_error(L, fn, "cannot combine a wagner.Matrix with a %s", luaL_typename(L, 2));
    double complex s = wg_checkscalar(L, 2, fn);
    wg_mat *C = wg_newmat(L, A->m, A->n, kind_with_arg(L, A, 2, s), fn);
    call_or_raise(L, wg_mat_add_scalar(C, A, sign * s, &err), &err, fn);
    return 1;
  }
  /* s op B */
  if (B == NULL) return wg_error(L, fn, "a wagner.Matrix operand expected, got %s and %s",
                                 luaL_typename(L, 1), luaL_typename(L, 2));
  if (!wg_isscalar(L, 1))
    return wg_error(L, fn, "cannot combine a %s with a wagner.Matrix", luaL_typename(L, 1));
  double complex s = wg_checkscalar(L, 1, fn);
  wg_mat *C = wg_newmat(L, B->m, B->n, kind_with_arg(L, B, 1, s), fn);
  call_or_raise(L, wg_mat_scale(C, sign, B, &err), &err, fn);
  call_or_raise(L, wg_mat_add_scalar(C, C, s, &err), &err, fn);
  return 1;
}

static int mat_add(lua_State *L) { return addsub(L, 1.0, "Matrix:__add"); }
static int mat_sub_op(lua_State *L) { return addsub(L, -1.0, "Matrix:__sub"); }

static int mat_mul(lua_State *L) {
  const char *fn = "Matrix:__mul";
  wg_mat *A = wg_testmat(L, 1), *B = wg_testmat(L, 2);
  wg_err err;
  if (A != NULL && B != NULL) {
    if (A->n != B->m)
      return wg_error(L, fn, "cannot multiply %dx%d by %dx%d (inner dimensions %d and %d differ)",
                      A->m, A->n, B->m, B->n, A->n, B->m);
    wg_mat *C = wg_newmat(L, A->m, B->n, kind2(A, B), fn);
    call_or_raise(L, wg_mat_mul(C, A, B, &err), &err, fn);
    return 1;
  }
  if (A == NULL && B == NULL)
    return wg_error(L, fn, "a wagner.Matrix operand expected, got %s and %s", luaL_typename(L, 1),
                    luaL_typename(L, 2));
  int sidx = A != NULL ? 2 : 1;
  wg_mat *M = A != NULL ? A : B;
  if (!wg_isscalar(L, sidx))
    return wg_error(L, fn, "cannot multiply a wagner.Matrix by a %s", luaL_typename(L, sidx));
  double complex s = wg_checkscalar(L, sidx, fn);
  wg_mat *C = wg_newmat(L, M->m, M->n, kind_with_arg(L, M, sidx, s), fn);
  call_or_raise(L, wg_mat_scale(C, s, M, &err), &err, fn);
  return 1;
}

static int mat_div(lua_State *L) {
  const char *fn = "Matrix:__div";
  wg_mat *A = wg_testmat(L, 1);
  if (A == NULL || wg_testmat(L, 2) != NULL)
    return wg_error(L, fn, "only matrix / scalar is defined (use A:solve(B) for A\\B, A:inv(), "
                    "or A:ediv(B) elementwise)");
  if (!wg_isscalar(L, 2))
    return wg_error(L, fn, "cannot divide a wagner.Matrix by a %s", luaL_typename(L, 2));
  double complex s = wg_checkscalar(L, 2, fn);
  if (s == 0.0) return wg_error(L, fn, "division of a %dx%d matrix by zero", A->m, A->n);
  wg_mat *C = wg_newmat(L, A->m, A->n, kind_with_arg(L, A, 2, s), fn);
  wg_err err;
  call_or_raise(L, wg_mat_scale(C, 1.0 / s, A, &err), &err, fn);
  return 1;
}

static int mat_unm(lua_State *L) {
  const char *fn = "Matrix:__unm";
  wg_mat *A = wg_checkmat(L, 1, fn);
  wg_mat *C = wg_newmat(L, A->m, A->n, A->kind, fn);
  wg_mat_scale(C, -1.0, A, NULL);
  return 1;
}

static int mat_eq(lua_State *L) {
  wg_mat *A = wg_testmat(L, 1), *B = wg_testmat(L, 2);
  lua_pushboolean(L, A != NULL && B != NULL && wg_mat_allclose(A, B, 0.0, 0.0));
  return 1;
}

static int elementwise(lua_State *L, wg_elop op, const char *fn) {
  wg_mat *A = wg_checkmat(L, 1, fn);
  wg_err err;
  wg_mat *B = wg_testmat(L, 2);
  if (B == NULL) {
    if (!wg_isscalar(L, 2))
      return wg_argerr(L, fn, 2, "wagner.Matrix or number expected, got %s", luaL_typename(L, 2));
    double complex s = wg_checkscalar(L, 2, fn);
    wg_mat *C = wg_newmat(L, A->m, A->n, kind_with_arg(L, A, 2, s), fn);
    if (op == WG_EPOW) {
      call_or_raise(L, wg_mat_epow_scalar(C, A, s, &err), &err, fn);
    } else if (op == WG_EMUL) {
      call_or_raise(L, wg_mat_scale(C, s, A, &err), &err, fn);
    } else {
      if (s == 0.0) return wg_argerr(L, fn, 2, "division by zero");
      call_or_raise(L, wg_mat_scale(C, 1.0 / s, A, &err), &err, fn);
    }
    return 1;
  }
  if (A->m != B->m || A->n != B->n)
    return wg_argerr(L, fn, 2, "matrix is %dx%d but self is %dx%d", B->m, B->n, A->m, A->n);
  wg_mat *C = wg_newmat(L, A->m, A->n, kind2(A, B), fn);
  call_or_raise(L, wg_mat_elementwise(C, A, op, B, &err), &err, fn);
  return 1;
}

static int mat_emul(lua_State *L) { return elementwise(L, WG_EMUL, "Matrix:emul"); }
static int mat_ediv(lua_State *L) { return elementwise(L, WG_EDIV, "Matrix:ediv"); }
static int mat_epow(lua_State *L) { return elementwise(L, WG_EPOW, "Matrix:epow"); }

static int mat_trace(lua_State *L) {
  const char *fn = "Matrix:trace";
  wg_mat *A = wg_checkmat(L, 1, fn);
  wg_checksquare(L, A, 1, fn);
  double complex t;
  wg_err err;
  call_or_raise(L, wg_mat_trace(A, &t, &err), &err, fn);
  wg_pushscalar(L, t, A->kind);
  return 1;
}

static int mat_sum(lua_State *L) {
  wg_mat *A = wg_checkmat(L, 1, "Matrix:sum");
  double complex s = 0.0;
  for (size_t p = 0; p < wg_mat_numel(A); p++) s += wg_mat_getz(A, p);
  wg_pushscalar(L, s, A->kind);
  return 1;
}

/* A:max() / A:min(): value and (i, j) of the largest / smallest element of a real matrix. */
static int extremum(lua_State *L, int want_max, const char *fn) {
  wg_mat *A = wg_checkmat(L, 1, fn);
  if (A->kind == WG_COMPLEX)
    return wg_argerr(L, fn, 1, "complex matrices are not ordered (use A:abs():%s())",
                     want_max ? "max" : "min");
  if (wg_mat_numel(A) == 0) return wg_argerr(L, fn, 1, "matrix is empty (%dx%d)", A->m, A->n);
  size_t best = 0;
  for (size_t p = 0; p < wg_mat_numel(A); p++) {
    double x = WG_RE(A)[p];
    if (isnan(x)) return wg_argerr(L, fn, 1, "matrix has a NaN at (%d,%d)", (int)(p % A->m) + 1, (int)(p / A->m) + 1);
    if (want_max ? x > WG_RE(A)[best] : x < WG_RE(A)[best]) best = p;
  }
  lua_pushnumber(L, WG_RE(A)[best]);
  lua_pushinteger(L, (lua_Integer)(best % (size_t)A->m) + 1);
  lua_pushinteger(L, (lua_Integer)(best / (size_t)A->m) + 1);
  return 3;
}

static int mat_max(lua_State *L) { return extremum(L, 1, "Matrix:max"); }
static int mat_min(lua_State *L) { return extremum(L, 0, "Matrix:min"); }

/* A:close(B [, rtol [, atol]]): |A - B| <= atol + rtol |B| elementwise. */
static int allclose(lua_State *L, const char *fn) {
  wg_mat *A = wg_checkmat(L, 1, fn), *B = wg_checkmat(L, 2, fn);
  double rtol = luaL_optnumber(L, 3, 1e-10), atol = luaL_optnumber(L, 4, 0.0);
  if (!(rtol >= 0.0)) return wg_argerr(L, fn, 3, "rtol must be >= 0, got %g", rtol);
  if (!(atol >= 0.0)) return wg_argerr(L, fn, 4, "atol must be >= 0, got %g", atol);
  lua_pushboolean(L, wg_mat_allclose(A, B, rtol, atol));
  return 1;
}

/* A:allclose(B [, rtol [, atol]]) */
static int mat_allclose(lua_State *L) { return allclose(L, "Matrix:allclose"); }

/* A:close(B, ...): the comparison's old name (close() releases on every other type); warns once */
static int mat_close(lua_State *L) {
  wg_deprecated(L, "Matrix:close", "close", "allclose");
  return allclose(L, "Matrix:close");
}

/* A:maxdiff(B): max |A(i,j) - B(i,j)| (for reports and tests). */
static int mat_maxdiff(lua_State *L) {
  const char *fn = "Matrix:maxdiff";
  wg_mat *A = wg_checkmat(L, 1, fn), *B = wg_checkmat(L, 2, fn);
  if (A->m != B->m || A->n != B->n)
    return wg_argerr(L, fn, 2, "matrix is %dx%d but self is %dx%d", B->m, B->n, A->m, A->n);
  double d = 0.0;
  for (size_t p = 0; p < wg_mat_numel(A); p++) {
    double e = cabs(wg_mat_getz(A, p) - wg_mat_getz(B, p));
    if (e > d || isnan(e)) d = e;
  }
  lua_pushnumber(L, d);
  return 1;
}

/* }====================================================================== */

/* {====================================================================== conversion */

static int mat_totable(lua_State *L) {
  const char *fn = "Matrix:totable";
  wg_mat *A = wg_checkmat(L, 1, fn);
  lua_createtable(L, A->m, 0);
  for (int i = 0; i < A->m; i++) {
    lua_createtable(L, A->n, 0);
    for (int j = 0; j < A->n; j++) {
      wg_pushscalar(L, wg_mat_getz(A, (size_t)j * A->m + i), A->kind);
      lua_rawseti(L, -2, j + 1);
    }
    lua_rawseti(L, -2, i + 1);
  }
  return 1;
}

static int mat_tolist(lua_State *L) {
  const char *fn = "Matrix:tolist";
  wg_mat *A = wg_checkmat(L, 1, fn);
  size_t N = wg_mat_numel(A);
  lua_createtable(L, (int)N, 0);
  for (size_t p = 0; p < N; p++) {
    wg_pushscalar(L, wg_mat_getz(A, p), A->kind);
    lua_rawseti(L, -2, (lua_Integer)p + 1);
  }
  return 1;
}

static void fmt_real(char *buf, size_t n, double x) {
  if (x == 0.0) x = 0.0; /* no "-0" */
  snprintf(buf, n, "%.6g", x);
}

static void fmt_elem(char *buf, size_t n, const wg_mat *A, size_t p) {
  if (A->kind == WG_REAL) {
    fmt_real(buf, n, WG_RE(A)[p]);
    return;
  }
  double complex z = WG_CX(A)[p];
  char re[40], im[40];
  fmt_real(re, sizeof re, creal(z));
  double y = cimag(z);
  fmt_real(im, sizeof im, fabs(y));
  snprintf(buf, n, "%s%s%si", re, y < 0.0 ? "-" : "+", im);
}

#define SHOW_ROWS 10
#define SHOW_COLS 8

static int mat_tostring(lua_State *L) {
  wg_mat *A = wg_checkmat(L, 1, "Matrix:__tostring");
  luaL_Buffer b;
  char line[160];
  int rows = A->m > SHOW_ROWS ? SHOW_ROWS : A->m, cols = A->n > SHOW_COLS ? SHOW_COLS : A->n;
  const char *kind = A->kind == WG_COMPLEX ? "complex" : "real";
  luaL_buffinit(L, &b);
  if (rows < A->m || cols < A->n)
    snprintf(line, sizeof line, "wagner.Matrix %dx%d %s (showing %dx%d)", A->m, A->n, kind, rows, cols);
  else if (wg_mat_numel(A) == 0)
    snprintf(line, sizeof line, "wagner.Matrix %dx%d %s (empty)", A->m, A->n, kind);
  else
    snprintf(line, sizeof line, "wagner.Matrix %dx%d %s", A->m, A->n, kind);
  luaL_addstring(&b, line);
  int width[SHOW_COLS] = {0};
  char cell[96];
  for (int j = 0; j < cols; j++)
    for (int i = 0; i < rows; i++) {
      fmt_elem(cell, sizeof cell, A, (size_t)j * A->m + i);
      int w = (int)strlen(cell);
      if (w > width[j]) width[j] = w < 64 ? w : 64;
    }
  for (int i = 0; i < rows; i++) {
    luaL_addchar(&b, '\n');
    for (int j = 0; j < cols; j++) {
      fmt_elem(cell, sizeof cell, A, (size_t)j * A->m + i);
      snprintf(line, sizeof line, "  %*s", width[j], cell);
      luaL_addstring(&b, line);
    }
    if (cols < A->n) luaL_addstring(&b, "  ...");
  }
  if (rows < A->m) {
    snprintf(line, sizeof line, "\n  ... (%d more rows)", A->m - rows);
    luaL_addstring(&b, line);
  }
  luaL_pushresult(&b);
  return 1;
}

/* }====================================================================== */

static const luaL_Reg mat_module[] = {
    {"zeros", mat_zeros},   {"ones", mat_ones},       {"eye", mat_eye},
    {"new", mat_new},       {"row", mat_row_ctor},    {"diag", mat_diag_ctor},
    {"linspace", mat_linspace}, {"hcat", mat_hcat},   {"vcat", mat_vcat},
    {"block", mat_block},   {"kron", mat_kron},       {"is_matrix", mat_is_matrix},
    {NULL, NULL}};

static const luaL_Reg mat_methods[] = {
    {"get", mat_get},         {"set", mat_set},         {"size", mat_size},
    {"nrows", mat_nrows},     {"ncols", mat_ncols},     {"is_complex", mat_is_complex},
    {"kind", mat_kind},       {"sub", mat_sub},         {"row", mat_row},
    {"col", mat_col},         {"set_sub", mat_set_sub}, {"set_row", mat_set_row},
    {"set_col", mat_set_col}, {"diag", mat_diag},       {"copy", mat_copy},
    {"reshape", mat_reshape}, {"to_complex", mat_to_complex}, {"real", mat_real},
    {"imag", mat_imag},       {"abs", mat_abs},         {"conj", mat_conj},
    {"t", mat_t},             {"h", mat_h},             {"emul", mat_emul},
    {"ediv", mat_ediv},       {"epow", mat_epow},       {"trace", mat_trace},
    {"sum", mat_sum},         {"max", mat_max},         {"min", mat_min},
    {"close", mat_close},     {"allclose", mat_allclose}, {"maxdiff", mat_maxdiff}, {"totable", mat_totable},
    {"tolist", mat_tolist},   {"kron", mat_kron_method},       {NULL, NULL}};

static const luaL_Reg mat_meta[] = {
    {"__tostring", mat_tostring}, {"__call", mat_call}, {"__len", mat_len},
    {"__add", mat_add},           {"__sub", mat_sub_op}, {"__mul", mat_mul},
    {"__div", mat_div},           {"__unm", mat_unm},    {"__eq", mat_eq},
    {NULL, NULL}};

void wg_open_matrix(lua_State *L, int module) {
  module = lua_absindex(L, module);
  lua_pushvalue(L, module);
  luaL_setfuncs(L, mat_module, 0);
  lua_newtable(L); /* the module's metatable: wagner.mat{...} builds a matrix */
  lua_pushcfunction(L, mat_module_call);
  lua_setfield(L, -2, "__call");
  lua_setmetatable(L, -2);
  lua_pop(L, 1);
  /* random keeps its xLARNV stream in an upvalue */
  rand_state *st = (rand_state *)lua_newuserdatauv(L, sizeof(rand_state), 0);
  seed_state(st, 20080301);
  lua_pushcclosure(L, mat_random, 1);
  lua_setfield(L, module, "random");

  wg_newtype(L, WG_MATRIX_MT, mat_methods, mat_meta); /* leaves the methods table */
}
