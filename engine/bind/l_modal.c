/* Lua binding of modal models (wagner/modal.h) and of matrix files (wagner/op4.h,
 * wagner/csvmat.h): wagner.model.modal / from_csv / from_op4 / modal_table, wagner.io.op4.*,
 * wagner.io.csv.*.
 *
 * Every constructor parses and checks its Lua arguments first, keeping every matrix it makes
 * alive in an anchor table on the stack and every C array in a userdata, then creates the
 * wagner.Model and only then builds the C model (which allocates and never calls Lua). File
 * readers return malloc'd results; these are owned by a scratch userdata with a __gc from the
 * moment they exist, so a Lua error while they are copied out cannot leak them. */
#include "l_modal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "l_model.h"
#include "wagner/csvmat.h"
#include "wagner/modal.h"
#include "wagner/op4.h"

static void free_mat(void *p) { wg_mat_free((wg_mat *)p); }
static void free_op4(void *p) { wg_op4_free((wg_op4 *)p); }

/* }====================================================================== */

/* {====================================================================== argument context */

typedef struct ctx {
  lua_State *L;
  const char *fn;
  int opts;   /* the options table */
  int anchor; /* a table keeping converted matrices and scratch arrays alive */
  int nanchor;
} ctx;

static void ctx_init(ctx *c, lua_State *L, const char *fn, int opts) {
  c->L = L;
  c->fn = fn;
  c->opts = lua_absindex(L, opts);
  lua_newtable(L);
  c->anchor = lua_gettop(L);
  c->nanchor = 0;
}

/* Pops the value on top into the anchor table. */
static void anchor_top(ctx *c) { lua_rawseti(c->L, c->anchor, ++c->nanchor); }

/* Scratch memory owned by Lua (anchored). */
static void *scratch(ctx *c, size_t bytes) {
  void *p = lua_newuserdatauv(c->L, bytes > 0 ? bytes : 1, 0);
  anchor_top(c);
  return p;
}

/* The matrix at idx (a wagner.Matrix, or a table of rows converted by wagner.mat.new, the
 * upvalue 1 of every function here), anchored. */
static wg_mat *get_matrix(ctx *c, int idx, const char *what) {
  lua_State *L = c->L;
  idx = lua_absindex(L, idx);
  wg_mat *A = wg_testmat(L, idx);
  if (A != NULL) return A; /* kept alive by the table it came from */
  if (!lua_istable(L, idx))
    wg_error(L, c->fn, "%s must be a wagner.Matrix or a table of rows, got %s", what,
             luaL_typename(L, idx));
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_pushvalue(L, idx);
  if (lua_pcall(L, 1, 1, 0) != LUA_OK) {
    const char *msg = lua_tostring(L, -1);
    if (msg == NULL) msg = "not a matrix";
    const char *p = strstr(msg, "bad argument #1: ");
    if (p != NULL) msg = p + strlen("bad argument #1: ");
    wg_error(L, c->fn, "%s: %s", what, msg);
  }
  A = wg_checkmat(L, -1, c->fn);
  anchor_top(c);
  return A;
}

/* 1 if idx holds a matrix or a table of rows (a table whose first element is a table whose
 * first element is a number). */
static int is_matrixlike(lua_State *L, int idx) {
  if (wg_testmat(L, idx) != NULL) return 1;
  if (!lua_istable(L, idx)) return 0;
  idx = lua_absindex(L, idx);
  int r = 0;
  lua_geti(L, idx, 1);
  if (lua_istable(L, -1)) {
    lua_geti(L, -1, 1);
    r = wg_isscalar(L, -1);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  return r;
}

/* 1 if idx holds a list whose first element is matrix-like. */
static int is_matrixlist(lua_State *L, int idx) {
  if (!lua_istable(L, idx) || is_matrixlike(L, idx)) return 0;
  idx = lua_absindex(L, idx);
  lua_geti(L, idx, 1);
  int r = is_matrixlike(L, -1);
  lua_pop(L, 1);
  return r;
}

/* 1 if the table at idx is a sequence (keys exactly 1..#t). */
static int is_sequence(lua_State *L, int idx) {
  idx = lua_absindex(L, idx);
  lua_Integer len = (lua_Integer)lua_rawlen(L, idx), count = 0;
  lua_pushnil(L);
  while (lua_next(L, idx) != 0) {
    lua_pop(L, 1);
    if (!lua_isinteger(L, -1) || lua_tointeger(L, -1) < 1 || lua_tointeger(L, -1) > len) {
      lua_pop(L, 1);
      return 0;
    }
    count++;
  }
  return count == len;
}

/* Numbers from a number, a list of numbers or a vector matrix at idx, into anchored scratch. */
static double *get_numbers(ctx *c, int idx, const char *what, int *count) {
  lua_State *L = c->L;
  idx = lua_absindex(L, idx);
  if (lua_type(L, idx) == LUA_TNUMBER) {
    double *x = (double *)scratch(c, sizeof(double));
    x[0] = lua_tonumber(L, idx);
    *count = 1;
    return x;
  }
  wg_mat *A = wg_testmat(L, idx);
  if (A != NULL) {
    if (A->m != 1 && A->n != 1)
      wg_error(L, c->fn, "%s must be a vector, got a %dx%d matrix", what, A->m, A->n);
    if (A->kind != WG_REAL) wg_error(L, c->fn, "%s must be real", what);
    int n = (int)wg_mat_numel(A);
    double *x = (double *)scratch(c, (size_t)n * sizeof(double));
    memcpy(x, A->data, (size_t)n * sizeof(double));
    *count = n;
    return x;
  }
  if (!lua_istable(L, idx))
    wg_error(L, c->fn, "%s must be a number, a list of numbers or a vector, got %s", what,
             luaL_typename(L, idx));
  lua_Integer n = luaL_len(L, idx);
  if (n < 1 || n > 10000000) wg_error(L, c->fn, "%s must not be empty", what);
  double *x = (double *)scratch(c, (size_t)n * sizeof(double));
  for (lua_Integer i = 1; i <= n; i++) {
    if (lua_geti(L, idx, i) != LUA_TNUMBER)
      wg_error(L, c->fn, "%s[%lld] must be a number, got %s", what, (long long)i,
               luaL_typename(L, -1));
    x[i - 1] = lua_tonumber(L, -1);
    lua_pop(L, 1);
  }
  *count = (int)n;
  return x;
}

/* opts.key as a string among `choices` (NULL-terminated); returns its index, or def if absent. */
static int get_choice(ctx *c, const char *key, const char *const choices[], int def) {
  lua_State *L = c->L;
  int t = lua_getfield(L, c->opts, key);
  if (t == LUA_TNIL) {
    lua_pop(L, 1);
    return def;
  }
  const char *s = lua_tostring(L, -1);
  if (t == LUA_TSTRING)
    for (int i = 0; choices[i] != NULL; i++)
      if (strcmp(s, choices[i]) == 0) {
        lua_pop(L, 1);
        return i;
      }
  char list[160] = "";
  for (int i = 0; choices[i] != NULL; i++) {
    strncat(list, i ? ", \"" : "\"", sizeof list - strlen(list) - 1);
    strncat(list, choices[i], sizeof list - strlen(list) - 1);
    strncat(list, "\"", sizeof list - strlen(list) - 1);
  }
  return wg_error(L, c->fn, "%s must be one of %s, got %s%s%s", key, list,
                  t == LUA_TSTRING ? "\"" : "", t == LUA_TSTRING ? s : luaL_typename(L, -1),
                  t == LUA_TSTRING ? "\"" : "");
}

/* }====================================================================== */

/* {====================================================================== shared options */

/* The options every constructor takes besides the matrices and the table: g, zeta, bref,
 * interpolation, mach_interpolation, extrapolate, names, symmetry_tol. zeta may already be in
 * s (from a file). n is the model size. */
static void parse_common(ctx *c, wg_modal_spec *s, int n, int bref_required) {
  lua_State *L = c->L;
  const char *fn = c->fn;
  s->g = wg_optnumber(L, c->opts, "g", 0.0, fn);
  if (lua_getfield(L, c->opts, "bref") == LUA_TNIL) {
    if (bref_required)
      wg_error(L, fn, "bref (the reference semi-chord of the reduced frequency, m) is required");
  } else {
    if (!lua_isnumber(L, -1))
      wg_error(L, fn, "bref must be a number, got %s", luaL_typename(L, -1));
    s->bref = lua_tonumber(L, -1);
  }
  lua_pop(L, 1);
  if (s->zeta == NULL && lua_getfield(L, c->opts, "zeta") != LUA_TNIL) {
    int nz;
    s->zeta = get_numbers(c, -1, "zeta", &nz);
    if (nz != n) wg_error(L, fn, "zeta has %d damping ratios, but the model has %d modes", nz, n);
    lua_pop(L, 1);
  } else if (s->zeta == NULL) {
    lua_pop(L, 1);
  }
  static const char *const interp[] = {"spline", "linear", NULL};
  static const char *const minterp[] = {"linear", "nearest", NULL};
  s->interp = get_choice(c, "interpolation", interp, 0) == 0 ? WG_MODAL_SPLINE : WG_MODAL_LINEAR;
  s->mach_interp = get_choice(c, "mach_interpolation", minterp, 0) == 0 ? WG_MODAL_MACH_LINEAR
                                                                        : WG_MODAL_MACH_NEAREST;
  s->extrapolate = wg_optbool(L, c->opts, "extrapolate", 0, fn);
  s->sym_tol = wg_optnumber(L, c->opts, "symmetry_tol", 1e-6, fn);
  if (!(s->sym_tol > 0.0) || !(s->sym_tol < 1.0))
    wg_error(L, fn, "symmetry_tol must be in (0, 1), got %g", s->sym_tol);
  if (lua_getfield(L, c->opts, "names") != LUA_TNIL) {
    int t = lua_gettop(L);
    if (!lua_istable(L, t))
      wg_error(L, fn, "names must be a list of strings, got %s", luaL_typename(L, t));
    if ((int)luaL_len(L, t) != n)
      wg_error(L, fn, "names has %d entries, but the model has %d modes", (int)luaL_len(L, t), n);
    const char **nm = (const char **)scratch(c, (size_t)n * sizeof(char *));
    for (int i = 0; i < n; i++) {
      if (lua_geti(L, t, i + 1) != LUA_TSTRING)
        wg_error(L, fn, "names[%d] must be a string, got %s", i + 1, luaL_typename(L, -1));
      nm[i] = lua_tostring(L, -1); /* kept alive by the names table */
      lua_pop(L, 1);
    }
    s->names = nm;
  }
  lua_pop(L, 1);
}

/* Builds the model from a complete spec: creates the wagner.Model first, then the C model. */
static int finish(ctx *c, const wg_modal_spec *s) {
  l_Model *p = wg_newmodel(c->L);
  wg_err err;
  wg_err_clear(&err);
  wg_model *m = wg_modal_new(s, &err);
  if (m == NULL) return wg_raise(c->L, c->fn, &err);
  p->core = m;
  return 1;
}

/* Blocks of A for `count` tables of n x n side by side (n x n*count) or stacked (n*count x n),
 * into out[index(t)] for t = 0..count-1, where index maps the position in A to the table. */
typedef struct blockmap {
  int nk, nmach, first; /* first: the table index of position 0 when mapping a sub-range */
  int korder;           /* 0: positions run over k for each Mach; 1: over Mach for each k */
} blockmap;

static int map_index(const blockmap *bm, int t) {
  t += bm->first;
  if (!bm->korder) return t;
  int ik = t / bm->nmach, im = t % bm->nmach;
  return im * bm->nk + ik;
}

static void split_blocks(ctx *c, const wg_mat *A, int n, int count, const blockmap *bm,
                         wg_modal_block *out, const char *what) {
  int side = A->m == n && A->n == n * count, stack = A->m == n * count && A->n == n;
  if (!side && !stack)
    wg_error(c->L, c->fn,
             "%s is %dx%d, but %d tables of %dx%d need %dx%d (side by side) or %dx%d (stacked)",
             what, A->m, A->n, count, n, n, n, n * count, n * count, n);
  for (int t = 0; t < count; t++) {
    wg_modal_block *b = &out[map_index(bm, t)];
    b->A = A;
    b->i0 = side ? 0 : t * n;
    b->j0 = side ? t * n : 0;
  }
}

/* }====================================================================== */

/* {====================================================================== wagner.model.modal */

static const char *const modal_options[] = {"M",
                                            "B",
                                            "K",
                                            "g",
                                            "zeta",
                                            "bref",
                                            "k",
                                            "Q",
                                            "mach",
                                            "interpolation",
                                            "mach_interpolation",
                                            "extrapolate",
                                            "names",
                                            "symmetry_tol",
                                            NULL};

/* Fills the Q blocks of one Mach (table index im) from the value at idx: a stacked matrix or a
 * list of nk matrices. */
static void q_for_mach(ctx *c, int idx, int n, int nk, int nmach, int im, wg_modal_block *blocks,
                       const char *what) {
  lua_State *L = c->L;
  idx = lua_absindex(L, idx);
  blockmap bm = {nk, nmach, im * nk, 0};
  if (is_matrixlike(L, idx)) {
    wg_mat *A = get_matrix(c, idx, what);
    split_blocks(c, A, n, nk, &bm, blocks, what);
    return;
  }
  if (!lua_istable(L, idx))
    wg_error(L, c->fn, "%s must be a list of %d matrices (one per k) or a matrix, got %s", what, nk,
             luaL_typename(L, idx));
  int len = (int)luaL_len(L, idx);
  if (len != nk)
    wg_error(L, c->fn, "%s has %d matrices, but there are %d reduced frequencies k", what, len, nk);
  for (int ik = 0; ik < nk; ik++) {
    char w[96];
    snprintf(w, sizeof w, "%s[%d]", what, ik + 1);
    lua_geti(L, idx, ik + 1);
    wg_mat *A = get_matrix(c, -1, w);
    lua_pop(L, 1);
    if (A->m != n || A->n != n)
      wg_error(L, c->fn, "%s is %dx%d, expected %dx%d (the size of M)", w, A->m, A->n, n, n);
    blocks[im * nk + ik].A = A;
    blocks[im * nk + ik].i0 = blocks[im * nk + ik].j0 = 0;
  }
}

/* A Mach-keyed Q table: sorted keys into mach, each value one Mach's tables. */
static void q_by_mach_keys(ctx *c, int q, int n, int nk, wg_modal_spec *s) {
  lua_State *L = c->L;
  int count = 0;
  lua_pushnil(L);
  while (lua_next(L, q) != 0) {
    lua_pop(L, 1);
    if (lua_type(L, -1) != LUA_TNUMBER)
      wg_error(L, c->fn, "Q: keys must be Mach numbers, got a %s key", luaL_typename(L, -1));
    count++;
  }
  if (count == 0) wg_error(L, c->fn, "Q is empty");
  double *mach = (double *)scratch(c, (size_t)count * sizeof(double));
  int i = 0;
  lua_pushnil(L);
  while (lua_next(L, q) != 0) {
    lua_pop(L, 1);
    mach[i++] = lua_tonumber(L, -1);
  }
  for (int a = 1; a < count; a++) /* insertion sort: few Mach numbers */
    for (int b = a; b > 0 && mach[b] < mach[b - 1]; b--) {
      double t = mach[b];
      mach[b] = mach[b - 1];
      mach[b - 1] = t;
    }
  wg_modal_block *blocks = (wg_modal_block *)scratch(c, (size_t)count * nk * sizeof *blocks);
  for (int im = 0; im < count; im++) {
    char w[64];
    snprintf(w, sizeof w, "Q[%.6g]", mach[im]);
    lua_pushnumber(L, mach[im]);
    if (lua_gettable(L, q) == LUA_TNIL) { /* an integer-valued float key is stored as integer */
      lua_pop(L, 1);
      lua_pushinteger(L, (lua_Integer)mach[im]);
      lua_gettable(L, q);
    }
    q_for_mach(c, -1, n, nk, count, im, blocks, w);
    lua_pop(L, 1);
  }
  s->nmach = count;
  s->mach = mach;
  s->Q = blocks;
}

static int l_modal(lua_State *L) {
  const char *fn = "wagner.model.modal";
  wg_checknargs(L, 1, fn);
  if (!lua_istable(L, 1))
    return wg_argerr(L, fn, 1, "options table expected, got %s", luaL_typename(L, 1));
  wg_checkoptions(L, 1, fn, modal_options);
  ctx c;
  ctx_init(&c, L, fn, 1);
  wg_modal_spec s;
  wg_modal_spec_init(&s);
  static const char *const req[] = {"M", "K", "k", "Q"};
  static const char *const reqwhat[] = {"the generalized mass matrix",
                                        "the generalized stiffness matrix",
                                        "the list of reduced frequencies", "the table of Q(ik)"};
  for (int i = 0; i < 4; i++) {
    if (lua_getfield(L, 1, req[i]) == LUA_TNIL)
      wg_error(L, fn, "%s (%s) is required", req[i], reqwhat[i]);
    lua_pop(L, 1);
  }
  lua_getfield(L, 1, "M");
  s.M = get_matrix(&c, -1, "M");
  lua_getfield(L, 1, "K");
  s.K = get_matrix(&c, -1, "K");
  if (lua_getfield(L, 1, "B") != LUA_TNIL) s.B = get_matrix(&c, -1, "B");
  lua_settop(L, c.anchor);
  int n = s.M->m;
  if (s.M->m != s.M->n) wg_error(L, fn, "M must be square, got %dx%d", s.M->m, s.M->n);
  lua_getfield(L, 1, "k");
  s.k = get_numbers(&c, -1, "k", &s.nk);
  lua_pop(L, 1);
  parse_common(&c, &s, n, 0);

  /* the Q table */
  lua_getfield(L, 1, "Q");
  int q = lua_gettop(L);
  int machtype = lua_getfield(L, 1, "mach");
  int machidx = lua_gettop(L);
  if (machtype != LUA_TNIL) {
    s.mach = get_numbers(&c, machidx, "mach", &s.nmach);
  } else {
    double *m0 = (double *)scratch(&c, sizeof(double));
    m0[0] = 0.0;
    s.mach = m0;
    s.nmach = 1;
  }
  if (is_matrixlike(L, q)) { /* one matrix: every table side by side (or stacked) */
    wg_mat *A = get_matrix(&c, q, "Q");
    wg_modal_block *blocks = (wg_modal_block *)scratch(&c, (size_t)s.nmach * s.nk * sizeof *blocks);
    blockmap bm = {s.nk, s.nmach, 0, 0};
    split_blocks(&c, A, n, s.nk * s.nmach, &bm, blocks, "Q");
    s.Q = blocks;
  } else if (!lua_istable(L, q)) {
    return wg_error(L, fn, "Q must be a table or a matrix, got %s", luaL_typename(L, q));
  } else if (machtype != LUA_TNIL && !is_sequence(L, q)) {
    return wg_error(L, fn,
                    "Q is keyed by Mach number, and mach is given too: give the Mach numbers "
                    "one way (leave out mach, or make Q a list in the order of mach)");
  } else if (machtype == LUA_TNIL &&
             !(is_sequence(L, q) && (int)luaL_len(L, q) == s.nk && is_matrixlist(L, q))) {
    /* not a plain list of nk matrices: a table keyed by Mach number */
    if (is_sequence(L, q) && is_matrixlist(L, q) && (int)luaL_len(L, q) != s.nk)
      return wg_error(L, fn,
                      "Q has %d matrices, but there are %d reduced frequencies k (for several "
                      "Mach numbers key Q by Mach number, or give mach = {...})",
                      (int)luaL_len(L, q), s.nk);
    q_by_mach_keys(&c, q, n, s.nk, &s);
  } else if (s.nmach == 1 && is_matrixlist(L, q) && (int)luaL_len(L, q) == s.nk) {
    wg_modal_block *blocks = (wg_modal_block *)scratch(&c, (size_t)s.nk * sizeof *blocks);
    q_for_mach(&c, q, n, s.nk, 1, 0, blocks, "Q");
    s.Q = blocks;
  } else { /* one entry per Mach number of the mach list */
    int len = (int)luaL_len(L, q);
    if (len != s.nmach)
      return wg_error(L, fn, "Q has %d entries, but mach lists %d Mach numbers", len, s.nmach);
    wg_modal_block *blocks = (wg_modal_block *)scratch(&c, (size_t)s.nmach * s.nk * sizeof *blocks);
    for (int im = 0; im < s.nmach; im++) {
      char w[32];
      snprintf(w, sizeof w, "Q[%d]", im + 1);
      lua_geti(L, q, im + 1);
      q_for_mach(&c, -1, n, s.nk, s.nmach, im, blocks, w);
      lua_pop(L, 1);
    }
    s.Q = blocks;
  }
  lua_settop(L, c.anchor);
  return finish(&c, &s);
}

/* }====================================================================== */

/* {====================================================================== file helpers */

/* Joins dir and name (name unchanged when absolute or when dir is NULL); pushes the result. */
static const char *push_path(lua_State *L, const char *dir, const char *name) {
  if (dir == NULL || dir[0] == '\0' || name[0] == '/') return lua_pushstring(L, name);
  size_t dl = strlen(dir);
  return lua_pushfstring(L, "%s%s%s", dir, dir[dl - 1] == '/' ? "" : "/", name);
}

/* Reads a CSV file into a new (anchored) real Lua matrix. */
static wg_mat *read_csv(ctx *c, const char *path, const char *what) {
  lua_State *L = c->L;
  wg_box *h = wg_pushbox(L, free_mat);
  wg_err err;
  wg_err_clear(&err);
  wg_mat *T = wg_csv_read(path, &err);
  if (T == NULL) wg_error(L, c->fn, "%s: %s", what, err.msg);
  h->p = T;
  wg_mat *A = wg_pushcopy(L, T, c->fn);
  anchor_top(c);
  wg_box_free(h);
  lua_pop(L, 1); /* the holder */
  return A;
}

/* A complex (anchored) matrix from a real one holding re,im pairs of columns. */
static wg_mat *pairs_to_complex(ctx *c, const wg_mat *T) {
  wg_mat *Z = wg_newmat(c->L, T->m, T->n / 2, WG_COMPLEX, c->fn);
  wg_csv_pairs(Z, T, NULL);
  anchor_top(c);
  return Z;
}

/* }====================================================================== */

/* {====================================================================== from_csv */

static const char *const csv_options[] = {"dir",
                                          "M",
                                          "B",
                                          "K",
                                          "Q",
                                          "k",
                                          "mach",
                                          "g",
                                          "zeta",
                                          "bref",
                                          "interpolation",
                                          "mach_interpolation",
                                          "extrapolate",
                                          "names",
                                          "symmetry_tol",
                                          "order",
                                          NULL};

/* The file name at opts.key joined with dir (pushed), or NULL when absent. */
static const char *csv_name(ctx *c, const char *dir, int idx, const char *what) {
  lua_State *L = c->L;
  if (lua_type(L, idx) != LUA_TSTRING)
    wg_error(L, c->fn, "%s must be a file name, got %s", what, luaL_typename(L, idx));
  return push_path(L, dir, lua_tostring(L, idx));
}

/* A real matrix from the file named by the string at idx. */
static wg_mat *csv_matrix(ctx *c, const char *dir, int idx, const char *what) {
  const char *path = csv_name(c, dir, idx, what);
  wg_mat *A = read_csv(c, path, what);
  lua_pop(c->L, 1);
  return A;
}

/* Numbers from a number, list, vector or a CSV file name at idx. */
static double *csv_numbers(ctx *c, const char *dir, int idx, const char *what, int *count) {
  lua_State *L = c->L;
  if (lua_type(L, idx) != LUA_TSTRING) return get_numbers(c, idx, what, count);
  wg_mat *A = csv_matrix(c, dir, idx, what);
  if (A->m != 1 && A->n != 1)
    wg_error(L, c->fn, "%s: the file holds a %dx%d matrix, expected a single row or column", what,
             A->m, A->n);
  *count = (int)wg_mat_numel(A);
  return WG_RE(A);
}

/* One file holding `count` n x n tables side by side, real (n*count columns) or complex as
 * re,im pairs (2*n*count columns). */
static void csv_q_file(ctx *c, const char *dir, int idx, int n, int count, const blockmap *bm,
                       wg_modal_block *blocks, const char *what) {
  wg_mat *T = csv_matrix(c, dir, idx, what);
  if (T->n == 2 * n * count && T->m == n)
    T = pairs_to_complex(c, T);
  else if (!(T->n == n * count && T->m == n))
    wg_error(c->L, c->fn,
             "%s holds %dx%d numbers, but %d tables of %dx%d need %dx%d (real) or %dx%d "
             "(complex, re,im pairs of columns)",
             what, T->m, T->n, count, n, n, n, n * count, n, 2 * n * count);
  split_blocks(c, T, n, count, bm, blocks, what);
}

/* One Mach's tables: a file name (side by side) or a list of nk file names. */
static void csv_q_mach(ctx *c, const char *dir, int idx, int n, int nk, int nmach, int im,
                       wg_modal_block *blocks, const char *what) {
  lua_State *L = c->L;
  idx = lua_absindex(L, idx);
  blockmap bm = {nk, nmach, im * nk, 0};
  if (lua_type(L, idx) == LUA_TSTRING) {
    csv_q_file(c, dir, idx, n, nk, &bm, blocks, what);
    return;
  }
  if (!lua_istable(L, idx) || (int)luaL_len(L, idx) != nk)
    wg_error(L, c->fn, "%s must be a file name or a list of %d file names (one per k)", what, nk);
  for (int ik = 0; ik < nk; ik++) {
    char w[96];
    snprintf(w, sizeof w, "%s[%d]", what, ik + 1);
    lua_geti(L, idx, ik + 1);
    blockmap one = {nk, nmach, im * nk + ik, 0};
    csv_q_file(c, dir, lua_gettop(L), n, 1, &one, blocks, w);
    lua_pop(L, 1);
  }
}

static int l_from_csv(lua_State *L) {
  const char *fn = "wagner.model.from_csv";
  wg_checknargs(L, 1, fn);
  if (!lua_istable(L, 1))
    return wg_argerr(L, fn, 1, "options table expected, got %s", luaL_typename(L, 1));
  wg_checkoptions(L, 1, fn, csv_options);
  ctx c;
  ctx_init(&c, L, fn, 1);
  wg_modal_spec s;
  wg_modal_spec_init(&s);
  const char *dir = NULL;
  if (lua_getfield(L, 1, "dir") != LUA_TNIL) {
    if (!lua_isstring(L, -1))
      wg_error(L, fn, "dir must be a folder name, got %s", luaL_typename(L, -1));
    dir = lua_tostring(L, -1);
    anchor_top(&c);
  } else {
    lua_pop(L, 1);
  }
  static const char *const req[] = {"M", "K", "k", "Q"};
  for (int i = 0; i < 4; i++) {
    if (lua_getfield(L, 1, req[i]) == LUA_TNIL) wg_error(L, fn, "%s is required", req[i]);
    lua_pop(L, 1);
  }
  lua_getfield(L, 1, "M");
  s.M = csv_matrix(&c, dir, -1, "M");
  lua_getfield(L, 1, "K");
  s.K = csv_matrix(&c, dir, -1, "K");
  if (lua_getfield(L, 1, "B") != LUA_TNIL) s.B = csv_matrix(&c, dir, -1, "B");
  lua_settop(L, c.anchor);
  int n = s.M->m;
  if (s.M->m != s.M->n) wg_error(L, fn, "M must be square, got %dx%d", s.M->m, s.M->n);
  lua_getfield(L, 1, "k");
  s.k = csv_numbers(&c, dir, lua_gettop(L), "k", &s.nk);
  lua_settop(L, c.anchor);
  if (lua_getfield(L, 1, "zeta") != LUA_TNIL) {
    int nz;
    s.zeta = csv_numbers(&c, dir, lua_gettop(L), "zeta", &nz);
    if (nz != n) wg_error(L, fn, "zeta has %d damping ratios, but the model has %d modes", nz, n);
  }
  lua_settop(L, c.anchor);
  parse_common(&c, &s, n, 1);
  static const char *const orders[] = {"mach", "k", NULL};
  int korder = get_choice(&c, "order", orders, 0);
  int machtype = lua_getfield(L, 1, "mach");
  if (machtype != LUA_TNIL) {
    s.mach = csv_numbers(&c, dir, lua_gettop(L), "mach", &s.nmach);
  } else {
    double *m0 = (double *)scratch(&c, sizeof(double));
    m0[0] = 0.0;
    s.mach = m0;
    s.nmach = 1;
  }
  lua_settop(L, c.anchor);
  lua_getfield(L, 1, "Q");
  int q = lua_gettop(L);
  wg_modal_block *blocks;
  if (lua_type(L, q) == LUA_TSTRING) { /* one file with every table */
    blocks = (wg_modal_block *)scratch(&c, (size_t)s.nk * s.nmach * sizeof *blocks);
    blockmap bm = {s.nk, s.nmach, 0, korder};
    csv_q_file(&c, dir, q, n, s.nk * s.nmach, &bm, blocks, "Q");
  } else if (!lua_istable(L, q)) {
    return wg_error(L, fn, "Q must be a file name or a table of file names, got %s",
                    luaL_typename(L, q));
  } else if (machtype == LUA_TNIL && !is_sequence(L, q)) { /* keyed by Mach number */
    int count = 0;
    lua_pushnil(L);
    while (lua_next(L, q) != 0) {
      lua_pop(L, 1);
      if (lua_type(L, -1) != LUA_TNUMBER)
        wg_error(L, fn, "Q: keys must be Mach numbers, got a %s key", luaL_typename(L, -1));
      count++;
    }
    double *mach = (double *)scratch(&c, (size_t)count * sizeof(double));
    int i = 0;
    lua_pushnil(L);
    while (lua_next(L, q) != 0) {
      lua_pop(L, 1);
      mach[i++] = lua_tonumber(L, -1);
    }
    for (int a = 1; a < count; a++)
      for (int b = a; b > 0 && mach[b] < mach[b - 1]; b--) {
        double t = mach[b];
        mach[b] = mach[b - 1];
        mach[b - 1] = t;
      }
    s.mach = mach;
    s.nmach = count;
    blocks = (wg_modal_block *)scratch(&c, (size_t)s.nk * s.nmach * sizeof *blocks);
    for (int im = 0; im < count; im++) {
      char w[64];
      snprintf(w, sizeof w, "Q[%.6g]", mach[im]);
      lua_pushnumber(L, mach[im]);
      if (lua_gettable(L, q) == LUA_TNIL) {
        lua_pop(L, 1);
        lua_pushinteger(L, (lua_Integer)mach[im]);
        lua_gettable(L, q);
      }
      csv_q_mach(&c, dir, -1, n, s.nk, s.nmach, im, blocks, w);
      lua_pop(L, 1);
    }
  } else if (s.nmach == 1 && (int)luaL_len(L, q) == s.nk) { /* one file per k */
    blocks = (wg_modal_block *)scratch(&c, (size_t)s.nk * sizeof *blocks);
    csv_q_mach(&c, dir, q, n, s.nk, 1, 0, blocks, "Q");
  } else if ((int)luaL_len(L, q) == s.nmach) { /* one entry per Mach */
    blocks = (wg_modal_block *)scratch(&c, (size_t)s.nk * s.nmach * sizeof *blocks);
    for (int im = 0; im < s.nmach; im++) {
      char w[32];
      snprintf(w, sizeof w, "Q[%d]", im + 1);
      lua_geti(L, q, im + 1);
      csv_q_mach(&c, dir, -1, n, s.nk, s.nmach, im, blocks, w);
      lua_pop(L, 1);
    }
  } else {
    return wg_error(L, fn,
                    "Q lists %d files, but there are %d reduced frequencies and %d Mach numbers",
                    (int)luaL_len(L, q), s.nk, s.nmach);
  }
  s.Q = blocks;
  lua_settop(L, c.anchor);
  return finish(&c, &s);
}

/* }====================================================================== */

/* {====================================================================== OUTPUT4 in Lua */

/* Reads an op4 file; pushes (1) name -> Matrix and (2) the list of headers. */
static void push_op4(lua_State *L, const char *path, const char *fn) {
  wg_box *h = wg_pushbox(L, free_op4);
  int hidx = lua_gettop(L);
  wg_err err;
  wg_err_clear(&err);
  wg_op4 *f = wg_op4_read(path, &err);
  if (f == NULL) wg_raise(L, fn, &err);
  h->p = f;
  lua_createtable(L, 0, f->count); /* name -> matrix */
  int map = lua_gettop(L);
  lua_createtable(L, f->count, 0); /* headers in file order */
  int list = lua_gettop(L);
  for (int i = 0; i < f->count; i++) {
    const wg_op4_entry *e = &f->e[i];
    /* a repeated name gets "#2", "#3", ... */
    const char *key = e->name;
    lua_pushstring(L, e->name);
    for (int dup = 2; lua_getfield(L, map, lua_tostring(L, -1)) != LUA_TNIL; dup++) {
      lua_pop(L, 2);
      lua_pushfstring(L, "%s#%d", e->name, dup);
    }
    lua_pop(L, 1);
    key = lua_tostring(L, -1);
    wg_pushcopy(L, e->A, fn);
    lua_setfield(L, map, key);
    lua_createtable(L, 0, 7);
    lua_pushvalue(L, -2);
    lua_setfield(L, -2, "name");
    lua_pushinteger(L, e->nrow);
    lua_setfield(L, -2, "rows");
    lua_pushinteger(L, e->ncol);
    lua_setfield(L, -2, "cols");
    lua_pushinteger(L, e->form);
    lua_setfield(L, -2, "form");
    lua_pushinteger(L, e->type);
    lua_setfield(L, -2, "type");
    lua_pushboolean(L, e->bigmat);
    lua_setfield(L, -2, "bigmat");
    lua_pushinteger(L, e->line);
    lua_setfield(L, -2, "line");
    lua_rawseti(L, list, i + 1);
    lua_pop(L, 1); /* key */
  }
  wg_box_free(h);
  lua_remove(L, hidx);
}

static int l_op4_read(lua_State *L) {
  const char *fn = "wagner.io.op4.read";
  wg_checknargs(L, 1, fn);
  const char *path = luaL_checkstring(L, 1);
  push_op4(L, path, fn);
  return 2;
}

static int l_op4_write(lua_State *L) {
  const char *fn = "wagner.io.op4.write";
  wg_checknargs(L, 3, fn);
  const char *path = luaL_checkstring(L, 1);
  if (!lua_istable(L, 2))
    return wg_argerr(
        L, fn, 2,
        "table of matrices expected ({NAME = matrix} or {{\"NAME\", matrix}, ...}), got %s",
        luaL_typename(L, 2));
  static const char *const wopts[] = {"storage", "precision", "exponent", NULL};
  wg_checkoptions(L, 3, fn, wopts);
  ctx c;
  ctx_init(&c, L, fn, lua_isnoneornil(L, 3) ? 2 : 3);
  wg_op4_wopts o = {WG_OP4_DENSE, 0, 'E'};
  if (!lua_isnoneornil(L, 3)) {
    static const char *const st[] = {"dense", "strings", "bigmat", NULL};
    static const char *const pr[] = {"double", "single", NULL};
    static const char *const ex[] = {"E", "D", NULL};
    o.storage = (wg_op4_storage)get_choice(&c, "storage", st, 0);
    o.single = get_choice(&c, "precision", pr, 0);
    o.exponent = get_choice(&c, "exponent", ex, 0) ? 'D' : 'E';
  }
  /* collect (name, matrix) pairs: a list of pairs keeps its order, a map is sorted by name */
  int count = 0;
  lua_pushnil(L);
  while (lua_next(L, 2) != 0) {
    lua_pop(L, 1);
    count++;
  }
  if (count == 0) return wg_argerr(L, fn, 2, "no matrix to write");
  const char **names = (const char **)scratch(&c, (size_t)count * sizeof(char *));
  const wg_mat **mats = (const wg_mat **)scratch(&c, (size_t)count * sizeof(wg_mat *));
  if (is_sequence(L, 2)) {
    for (int i = 0; i < count; i++) {
      lua_geti(L, 2, i + 1);
      int pair = lua_gettop(L);
      if (!lua_istable(L, pair) || lua_geti(L, pair, 1) != LUA_TSTRING)
        return wg_argerr(L, fn, 2, "entry %d must be a pair {\"NAME\", matrix}", i + 1);
      names[i] = lua_tostring(L, -1);
      lua_pop(L, 1);
      lua_geti(L, pair, 2);
      char w[48];
      snprintf(w, sizeof w, "matrix %.16s", names[i]);
      mats[i] = get_matrix(&c, -1, w);
      lua_settop(L, c.anchor);
    }
  } else {
    int i = 0;
    lua_pushnil(L);
    while (lua_next(L, 2) != 0) {
      if (lua_type(L, -2) != LUA_TSTRING)
        return wg_argerr(L, fn, 2, "keys must be matrix names, got a %s key", luaL_typename(L, -2));
      names[i] = lua_tostring(L, -2);
      char w[48];
      snprintf(w, sizeof w, "matrix %.16s", names[i]);
      mats[i] = get_matrix(&c, -1, w);
      lua_pop(L, 1);
      i++;
    }
    for (int a = 1; a < count; a++) /* sort by name for a reproducible file */
      for (int b = a; b > 0 && strcmp(names[b], names[b - 1]) < 0; b--) {
        const char *tn = names[b];
        names[b] = names[b - 1];
        names[b - 1] = tn;
        const wg_mat *tm = mats[b];
        mats[b] = mats[b - 1];
        mats[b - 1] = tm;
      }
  }
  wg_err err;
  wg_err_clear(&err);
  if (wg_op4_write(path, count, names, mats, &o, &err) != WG_OK) return wg_raise(L, fn, &err);
  return 0;
}

/* }====================================================================== */

/* {====================================================================== from_op4 */

static const char *const op4_options[] = {"file",
                                          "M",
                                          "B",
                                          "K",
                                          "Q",
                                          "k",
                                          "mach",
                                          "g",
                                          "zeta",
                                          "bref",
                                          "interpolation",
                                          "mach_interpolation",
                                          "extrapolate",
                                          "names",
                                          "symmetry_tol",
                                          "order",
                                          NULL};

/* The matrix `name` in the map at index map (anchored); NULL if optional and absent. */
static wg_mat *op4_lookup(ctx *c, int map, const char *name, const char *what, const char *path,
                          int optional) {
  lua_State *L = c->L;
  if (lua_getfield(L, map, name) == LUA_TNIL) {
    lua_pop(L, 1);
    if (optional) return NULL;
    char list[200] = "";
    lua_pushnil(L);
    while (lua_next(L, map) != 0) {
      lua_pop(L, 1);
      if (list[0] != '\0') strncat(list, ", ", sizeof list - strlen(list) - 1);
      strncat(list, lua_tostring(L, -1), sizeof list - strlen(list) - 1);
    }
    wg_error(L, c->fn, "%s: no matrix named %s in '%s' (it holds %s)", what, name, path, list);
  }
  wg_mat *A = wg_testmat(L, -1);
  anchor_top(c);
  return A;
}

static int l_from_op4(lua_State *L) {
  const char *fn = "wagner.model.from_op4";
  wg_checknargs(L, 1, fn);
  if (!lua_istable(L, 1))
    return wg_argerr(L, fn, 1, "options table expected, got %s", luaL_typename(L, 1));
  wg_checkoptions(L, 1, fn, op4_options);
  ctx c;
  ctx_init(&c, L, fn, 1);
  wg_modal_spec s;
  wg_modal_spec_init(&s);
  if (lua_getfield(L, 1, "file") != LUA_TSTRING)
    return wg_error(L, fn, "file (the OUTPUT4 file name) is required, got %s",
                    luaL_typename(L, -1));
  const char *path = lua_tostring(L, -1);
  anchor_top(&c);
  if (lua_getfield(L, 1, "k") == LUA_TNIL)
    return wg_error(
        L, fn,
        "k (the reduced frequencies of the tables) is required: OUTPUT4 files do not carry it");
  lua_pop(L, 1);
  /* names of the matrices (strings), checked before the file is read */
  const char *nm[3] = {"MHH", "BHH", "KHH"};
  const char *keys[3] = {"M", "B", "K"};
  int bgiven = 0;
  for (int i = 0; i < 3; i++) {
    int t = lua_getfield(L, 1, keys[i]);
    if (t == LUA_TSTRING) {
      nm[i] = lua_tostring(L, -1);
      if (i == 1) bgiven = 1;
      anchor_top(&c);
    } else if (t == LUA_TBOOLEAN && i == 1 && !lua_toboolean(L, -1)) {
      nm[i] = NULL; /* B = false: no damping matrix */
      lua_pop(L, 1);
    } else if (t != LUA_TNIL) {
      return wg_error(L, fn, "%s must be the name of a matrix in the file, got %s", keys[i],
                      luaL_typename(L, -1));
    } else {
      lua_pop(L, 1);
    }
  }
  int qt = lua_getfield(L, 1, "Q");
  int q = lua_gettop(L);
  if (qt == LUA_TNIL) {
    lua_pop(L, 1);
    lua_pushliteral(L, "QHH");
    q = lua_gettop(L);
  } else if (qt != LUA_TSTRING && qt != LUA_TTABLE) {
    return wg_error(L, fn, "Q must be a matrix name or a list of names, got %s",
                    luaL_typename(L, q));
  }
  static const char *const orders[] = {"mach", "k", NULL};
  int korder = get_choice(&c, "order", orders, 0);

  push_op4(L, path, fn); /* map, list */
  lua_pop(L, 1);
  int map = lua_gettop(L);
  s.M = op4_lookup(&c, map, nm[0], "M", path, 0);
  s.K = op4_lookup(&c, map, nm[2], "K", path, 0);
  if (nm[1] != NULL) s.B = op4_lookup(&c, map, nm[1], "B", path, !bgiven);
  if (s.M->m != s.M->n) wg_error(L, fn, "M (%s) must be square, got %dx%d", nm[0], s.M->m, s.M->n);
  int n = s.M->m;
  lua_getfield(L, 1, "k");
  s.k = get_numbers(&c, -1, "k", &s.nk);
  lua_pop(L, 1);
  if (lua_getfield(L, 1, "mach") != LUA_TNIL) {
    s.mach = get_numbers(&c, -1, "mach", &s.nmach);
  } else {
    double *m0 = (double *)scratch(&c, sizeof(double));
    m0[0] = 0.0;
    s.mach = m0;
    s.nmach = 1;
  }
  lua_pop(L, 1);
  parse_common(&c, &s, n, 1);
  int total = s.nk * s.nmach;
  wg_modal_block *blocks = (wg_modal_block *)scratch(&c, (size_t)total * sizeof *blocks);
  if (lua_type(L, q) == LUA_TSTRING) {
    const char *qn = lua_tostring(L, q);
    wg_mat *A = op4_lookup(&c, map, qn, "Q", path, 0);
    blockmap bm = {s.nk, s.nmach, 0, korder};
    char w[48];
    snprintf(w, sizeof w, "Q (%.16s)", qn);
    split_blocks(&c, A, n, total, &bm, blocks, w);
  } else {
    int len = (int)luaL_len(L, q);
    if (len != s.nmach && len != total)
      return wg_error(L, fn,
                      "Q lists %d matrices: give one per Mach number (%d, each with the %d k side "
                      "by side) or one per (Mach, k) pair (%d)",
                      len, s.nmach, s.nk, total);
    for (int i = 0; i < len; i++) {
      if (lua_geti(L, q, i + 1) != LUA_TSTRING)
        return wg_error(L, fn, "Q[%d] must be a matrix name, got %s", i + 1, luaL_typename(L, -1));
      const char *qn = lua_tostring(L, -1);
      wg_mat *A = op4_lookup(&c, map, qn, "Q", path, 0);
      lua_pop(L, 1);
      char w[48];
      snprintf(w, sizeof w, "Q[%d] (%.16s)", i + 1, qn);
      if (len == s.nmach && (len != total || A->n == n * s.nk || A->m == n * s.nk)) {
        blockmap bm = {s.nk, s.nmach, i * s.nk, 0};
        split_blocks(&c, A, n, s.nk, &bm, blocks, w);
      } else {
        blockmap bm = {s.nk, s.nmach, i, korder};
        wg_modal_block tmp[1];
        blockmap one = {1, 1, 0, 0};
        split_blocks(&c, A, n, 1, &one, tmp, w);
        blocks[map_index(&bm, 0)] = tmp[0];
      }
    }
  }
  s.Q = blocks;
  lua_settop(L, c.anchor);
  return finish(&c, &s);
}

/* }====================================================================== */

/* {====================================================================== modal_table, csv io */

static int l_modal_table(lua_State *L) {
  const char *fn = "wagner.model.modal_table";
  wg_checknargs(L, 1, fn);
  wg_model *m = wg_checkmodel(L, 1, fn);
  const wg_modal_table *t = wg_modal_get_table(m);
  if (t == NULL) return wg_argerr(L, fn, 1, "a modal model expected, got a %s model", m->name);
  lua_createtable(L, 0, 10);
  lua_pushinteger(L, t->n);
  lua_setfield(L, -2, "n");
  lua_pushnumber(L, m->bref);
  lua_setfield(L, -2, "bref");
  lua_pushnumber(L, m->g);
  lua_setfield(L, -2, "g");
  lua_createtable(L, t->nk, 0);
  for (int i = 0; i < t->nk; i++) {
    lua_pushnumber(L, t->k[i]);
    lua_rawseti(L, -2, i + 1);
  }
  lua_setfield(L, -2, "k");
  lua_createtable(L, t->nmach, 0);
  for (int i = 0; i < t->nmach; i++) {
    lua_pushnumber(L, t->mach[i]);
    lua_rawseti(L, -2, i + 1);
  }
  lua_setfield(L, -2, "mach");
  lua_pushstring(L, t->interp == WG_MODAL_SPLINE ? "spline" : "linear");
  lua_setfield(L, -2, "interpolation");
  lua_pushstring(L, t->mach_interp == WG_MODAL_MACH_LINEAR ? "linear" : "nearest");
  lua_setfield(L, -2, "mach_interpolation");
  lua_pushboolean(L, t->extrapolate);
  lua_setfield(L, -2, "extrapolate");
  lua_createtable(L, t->n, 0);
  for (int i = 0; i < t->n; i++) {
    lua_pushstring(L, t->names[i]);
    lua_rawseti(L, -2, i + 1);
  }
  lua_setfield(L, -2, "names");
  size_t blk = (size_t)t->n * t->n;
  lua_createtable(L, t->nmach, 0);
  for (int im = 0; im < t->nmach; im++) {
    lua_createtable(L, t->nk, 0);
    for (int ik = 0; ik < t->nk; ik++) {
      wg_mat *Q = wg_newmat(L, t->n, t->n, WG_COMPLEX, fn);
      memcpy(Q->data, t->Q + ((size_t)im * t->nk + ik) * blk, blk * sizeof(double complex));
      lua_rawseti(L, -2, ik + 1);
    }
    lua_rawseti(L, -2, im + 1);
  }
  lua_setfield(L, -2, "Q");
  return 1;
}

static int l_csv_read(lua_State *L) {
  const char *fn = "wagner.io.csv.read";
  wg_checknargs(L, 2, fn);
  const char *path = luaL_checkstring(L, 1);
  static const char *const ropts[] = {"complex", NULL};
  wg_checkoptions(L, 2, fn, ropts);
  int cx = wg_optbool(L, 2, "complex", 0, fn);
  wg_box *h = wg_pushbox(L, free_mat);
  wg_err err;
  wg_err_clear(&err);
  wg_mat *T = wg_csv_read(path, &err);
  if (T == NULL) return wg_raise(L, fn, &err);
  h->p = T;
  if (cx) {
    if (T->n % 2 != 0)
      return wg_error(L, fn, "'%s' has %d columns: complex values need re,im pairs (an even count)",
                      path, T->n);
    wg_mat *Z = wg_newmat(L, T->m, T->n / 2, WG_COMPLEX, fn);
    wg_csv_pairs(Z, T, NULL);
  } else {
    wg_pushcopy(L, T, fn);
  }
  wg_box_free(h);
  return 1;
}

static int l_csv_write(lua_State *L) {
  const char *fn = "wagner.io.csv.write";
  wg_checknargs(L, 3, fn);
  const char *path = luaL_checkstring(L, 1);
  wg_mat *A = wg_checkmat(L, 2, fn);
  static const char *const wopts[] = {"digits", NULL};
  wg_checkoptions(L, 3, fn, wopts);
  lua_Integer digits = wg_optinteger(L, 3, "digits", 17, fn);
  if (digits < 1 || digits > 17)
    return wg_error(L, fn, "option 'digits' must be in [1, 17], got %lld", (long long)digits);
  wg_err err;
  wg_err_clear(&err);
  if (wg_csv_write(path, A, (int)digits, &err) != WG_OK) return wg_raise(L, fn, &err);
  return 0;
}

/* }====================================================================== */

void wg_open_modal(lua_State *L, int core) {
  core = lua_absindex(L, core);

  /* every function gets wagner.mat.new as upvalue 1 (to convert tables of rows) */
  lua_getfield(L, core, "mat");
  lua_getfield(L, -1, "new");
  lua_remove(L, -2);
  int matnew = lua_gettop(L);

  static const luaL_Reg model_fns[] = {{"modal", l_modal},
                                       {"from_csv", l_from_csv},
                                       {"from_op4", l_from_op4},
                                       {"modal_table", l_modal_table},
                                       {NULL, NULL}};
  lua_getfield(L, core, "model");
  lua_pushvalue(L, matnew);
  luaL_setfuncs(L, model_fns, 1);
  lua_pop(L, 1);

  lua_newtable(L); /* core.io */
  static const luaL_Reg op4_fns[] = {{"read", l_op4_read}, {"write", l_op4_write}, {NULL, NULL}};
  lua_newtable(L);
  lua_pushvalue(L, matnew);
  luaL_setfuncs(L, op4_fns, 1);
  lua_setfield(L, -2, "op4");
  static const luaL_Reg csv_fns[] = {{"read", l_csv_read}, {"write", l_csv_write}, {NULL, NULL}};
  lua_newtable(L);
  lua_pushvalue(L, matnew);
  luaL_setfuncs(L, csv_fns, 1);
  lua_setfield(L, -2, "csv");
  lua_setfield(L, core, "io");
  lua_pop(L, 1); /* matnew */
}
