/* Shared helpers of the Lua binding: type checks, conversions and error raising.
 *
 * Naming in messages: every error starts with the Lua-visible name of the function
 * ("wagner.mat.zeros", "Matrix:solve"); arguments are numbered as the user counts them, so for
 * a method (a name with ':') the receiver is "self" and the first argument in parentheses is
 * #1, as luaL_argerror does.
 */
#ifndef WAGNER_L_UTIL_H
#define WAGNER_L_UTIL_H

#include <complex.h>

#include "lauxlib.h"
#include "lua.h"
#include "wagner/mat.h"

#define WG_MATRIX_MT "wagner.Matrix"
#define WG_COMPLEX_MT "wagner.Complex"

/* ---- errors (all raise; declared to return int so `return wg_argerr(...)` reads well) ---- */

/* "<fname>: bad argument #k (<what>) ..." with k counted as the user sees it. */
int wg_argerr(lua_State *L, const char *fname, int idx, const char *fmt, ...);
/* "<fname>: <fmt...>" */
int wg_error(lua_State *L, const char *fname, const char *fmt, ...);
/* Raises "<fname>: <err->msg>" for a failed core call. */
int wg_raise(lua_State *L, const char *fname, const wg_err *err);
/* The user-visible argument number of stack index idx for fname (method => idx - 1). */
int wg_argno(const char *fname, int idx);
/* Refuses more than max stack arguments (the message counts them as the user does). */
void wg_checknargs(lua_State *L, int max, const char *fname);

/* ---- matrices ---------------------------------------------------------------------------- */

/* The matrix at idx, or a raised "bad argument" error naming fname. */
wg_mat *wg_checkmat(lua_State *L, int idx, const char *fname);
/* The matrix at idx, or NULL. */
wg_mat *wg_testmat(lua_State *L, int idx);
/* Pushes a new zero matrix userdata (storage inside the userdata) and returns its header.
 * Raises "<fname>: ..." for impossible sizes. */
wg_mat *wg_newmat(lua_State *L, int m, int n, wg_kind k, const char *fname);
/* Pushes a new matrix of A's shape and kind, a copy of A. */
wg_mat *wg_pushcopy(lua_State *L, const wg_mat *A, const char *fname);
/* Checks that a matrix is square; raises naming fname, argument idx and the size. */
void wg_checksquare(lua_State *L, const wg_mat *A, int idx, const char *fname);
/* Refuses NaN or Inf in A (argument idx) with the position of the first bad element. */
void wg_checkfinite(lua_State *L, const wg_mat *A, int idx, const char *fname);
/* An integer dimension argument >= 0 (or >= 1 if positive) with a clear message. */
int wg_checkdim(lua_State *L, int idx, const char *fname, const char *what, int positive);
/* A 1-based index argument in [1, max] (returned 0-based). */
int wg_checkindex(lua_State *L, int idx, int max, const char *fname, const char *what);

/* ---- complex scalars --------------------------------------------------------------------- */

/* 1 if idx holds a number or a wagner.Complex. */
int wg_isscalar(lua_State *L, int idx);
/* 1 if idx holds a wagner.Complex. */
int wg_iscomplex(lua_State *L, int idx);
/* The value at idx as a complex number (a Lua number or a wagner.Complex), else raises. */
double complex wg_checkscalar(lua_State *L, int idx, const char *fname);
/* Pushes a wagner.Complex. */
void wg_pushcomplex(lua_State *L, double complex z);
/* Pushes a Lua number when z is real-kind (kind == WG_REAL), else a wagner.Complex. */
void wg_pushscalar(lua_State *L, double complex z, wg_kind kind);

/* ---- lists of numbers -------------------------------------------------------------------- */

/* A list of finite numbers at idx (a Lua sequence or a real vector matrix) as a C array owned
 * by a userdata that is pushed on the stack (so the GC frees it); *len gets the count. Errors
 * name `what` and the offending entry. */
double *wg_checknumbers(lua_State *L, int idx, const char *what, int *len, const char *fname);

/* A table of n numbers keyed both 1..n and by the state names of the sequence at stack index
 * `names` (0: no names), as results give per-state values (amp.alpha, amp[2]). Pushed. */
void wg_push_perstate(lua_State *L, const double *v, int n, int names);

/* ---- options tables ---------------------------------------------------------------------- */

/* Checks that every key of the table at idx is one of `allowed` (NULL-terminated); raises
 * "<fname>: unknown option 'x' (allowed: a, b, c)". A nil/none idx is accepted. */
void wg_checkoptions(lua_State *L, int idx, const char *fname, const char *const allowed[]);
/* The options readers below and wg_checkoptions also accept the deprecated names of a key
 * listed in l_util.c's `renamed` table (read as the new key, warned once per process and
 * function through wg_deprecated; both names given is an error). */
/* One warning on stderr per process, function and old name:
 * "<fname>: warning: 'old' is deprecated, use 'new' ...". Also core.deprecated(fn, old, new). */
void wg_deprecated(lua_State *L, const char *fname, const char *old, const char *new_);
/* opt.key as boolean (absent -> def). */
int wg_optbool(lua_State *L, int idx, const char *key, int def, const char *fname);
/* opt.key as number (absent -> def). */
double wg_optnumber(lua_State *L, int idx, const char *key, double def, const char *fname);
/* opt.key as integer (absent -> def). */
lua_Integer wg_optinteger(lua_State *L, int idx, const char *key, lua_Integer def, const char *fname);

/* ---- userdata types and scratch ------------------------------------------------------------ */

/* Registers the userdata type `name` ("wagner.<Type>") the way liolib builds file handles:
 * luaL_newmetatable, the metamethods `meta` (may be NULL), and a methods table (`methods`, may
 * be NULL) as __index unless `meta` sets its own __index. Leaves the methods table on the stack
 * (for core.<Type>). */
void wg_newtype(lua_State *L, const char *name, const luaL_Reg *methods, const luaL_Reg *meta);
/* The userdata of type `name` at idx (luaL_testudata), refusing anything else ("<name>
 * expected, got <type>") and a released object ("attempt to use a closed <name>"). A type
 * checked this way starts with a pointer to the C object it owns, NULL once released. */
void *wg_checkobj(lua_State *L, int idx, const char *name, const char *fname);
/* The owned-object pointer of a userdata checked by wg_checkobj (NULL when released). */
#define WG_OBJ(ud) (*(void **)(ud))

/* One scratch box, like lauxlib's: a userdata owning a malloc'd C object (freed by `fr` in
 * __gc and __close), so a Lua error while C holds the object cannot leak it. Push the box first,
 * then let the C call fill box->p; wg_box_free frees it early (safe twice). */
typedef struct wg_box {
  void *p;
  void (*fr)(void *);
} wg_box;
wg_box *wg_pushbox(lua_State *L, void (*fr)(void *));
void wg_box_free(wg_box *b);
/* Pushes a box holding `bytes` of zeroed malloc'd memory and returns it (raises on no memory). */
void *wg_pushscratch(lua_State *L, size_t bytes, const char *fname);

/* ---- the one callback trampoline (Lua functions called from C solvers) -------------------- */

/* Calls the function below the nargs arguments on top of the stack under lua_pcall with a
 * traceback handler (a string error gets the callback's traceback; another error object
 * travels unchanged). Returns 1 with nres results pushed, or 0 with the error object on top,
 * for the caller to store and re-raise once C state is clean. Used by the Lua vector fields
 * (l_system.c) and the delay equations (l_ode.c). */
int wg_cb_pcall(lua_State *L, int nargs, int nres);
/* Reads m x n numbers (n == 1: a vector) from the callback result on top (a real Matrix, a list,
 * a list of rows, or a number when m * n == 1) into out (column-major) and pops it; a wrong
 * result is a WG_EDIM / WG_ECALLBACK status naming the function `key`. */
wg_status wg_cb_read(lua_State *L, const char *key, double *out, int m, int n, wg_err *err);

/* ---- progress on a terminal --------------------------------------------------------------- */

/* A progress line on stderr for long C computations: nothing during the first half second,
 * then "\r<fn>: <text>" each time wg_progress_show is called, cleared by wg_progress_end.
 * Plain C I/O, no Lua calls (it runs inside the C solvers' callbacks). Only when stderr is a
 * terminal (wg_progress_start returns 0 otherwise, and the callers leave the callback out). */
typedef struct wg_progress {
  const char *fn;
  double t0; /* CLOCK_MONOTONIC seconds at the start */
  int shown, width;
} wg_progress;

int wg_progress_start(wg_progress *p, const char *fn);
void wg_progress_show(wg_progress *p, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
void wg_progress_end(wg_progress *p);

/* ---- shared between binding files ---------------------------------------------------------- */

/* l_ode.c: pushes a new empty wagner.Trajectory of nx states, named by the table at stack index
 * `names` (0: unnamed), the first n2 states being coordinates (for Trajectory:lco). */
struct wg_traj;
struct wg_traj *wg_push_trajectory(lua_State *L, int nx, int names, int n2, const char *fn);
/* l_lb.c: the Leishman-Beddoes parameter table at idx (from wagner.lb.naca0012), checked. */
struct wg_lb_params;
void wg_lb_checkparams(lua_State *L, int idx, const char *fn, const char *what, struct wg_lb_params *p);

/* ---- registration ------------------------------------------------------------------------ */

/* Each binding file registers its methods into the Matrix methods table at stack index
 * `methods` and its module functions into the module table at `module`. */
void wg_open_matrix(lua_State *L, int module);          /* l_mat.c: creates the metatable */
void wg_open_linalg(lua_State *L, int methods, int module); /* l_linalg.c */
void wg_open_complex(lua_State *L, int module);         /* l_complex.c */
void wg_open_flutter(lua_State *L, int core);           /* l_flutter.c: core.flutter, core.atmosphere */
void wg_open_rfa(lua_State *L, int core);               /* l_rfa.c: core.rfa, core.RFA */
void wg_open_ode(lua_State *L, int core);               /* l_ode.c: core.ode, Ode, Trajectory */
void wg_open_cont(lua_State *L, int core);              /* l_cont.c: core.cont, core.Branch */
void wg_open_nform(lua_State *L, int core);             /* l_nform.c: core.nform */
void wg_open_lb(lua_State *L, int core);                /* l_lb.c: core.lb (Leishman-Beddoes) */
void wg_open_rbf(lua_State *L, int core);               /* l_rbf.c: core.rbf, core.RBF */
void wg_open_rom(lua_State *L, int core);               /* l_rom.c: core.rom, NARX, Loads */

#endif
