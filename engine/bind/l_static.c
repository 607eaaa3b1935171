/* wagner.model.bact, wagner.model.nata and wagner.static.{divergence, reversal, response}.
 * Every argument is checked before any C memory is allocated; results live in userdata. */
#include "l_static.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "l_model.h"
#include "l_util.h"
#include "wagner/bact.h"
#include "wagner/nata.h"
#include "wagner/static.h"

/* {====================================================================== constructors */

typedef struct field {
  const char *name;
  size_t offset; /* of the double in the params struct */
} field;

#define BF(x) {#x, offsetof(wg_bact_params, x)}
static const field bact_fields[] = {
    BF(m),           BF(I_theta),     BF(s_htheta), BF(K_h),      BF(K_theta),  BF(zeta_h),
    BF(zeta_theta),  BF(S),           BF(c),        BF(l),        BF(CL_alpha), BF(CM_alpha),
    BF(CL_alphadot), BF(CM_alphadot), BF(CL_q),     BF(CM_q),     BF(CL_delta), BF(CM_delta)};
#undef BF
static const char *const bact_names[] = {
    "m",           "I_theta",     "s_htheta", "K_h",  "K_theta",  "zeta_h",
    "zeta_theta",  "S",           "c",        "l",    "CL_alpha", "CM_alpha",
    "CL_alphadot", "CM_alphadot", "CL_q",     "CM_q", "CL_delta", "CM_delta", NULL};

#define NF(x) {#x, offsetof(wg_nata_params, x)}
static const field nata_fields[] = {NF(b),   NF(a),       NF(m_W),       NF(m_T),
                                    NF(x_alpha), NF(I_alpha), NF(I_cg),  NF(c_h),   NF(c_alpha),
                                    NF(k_h), NF(k_alpha), NF(c_l_alpha), NF(c_m_alpha),
                                    NF(span)};
#undef NF
static const char *const nata_names[] = {"b",       "a",       "m_W", "m_T",     "x_alpha",
                                         "I_alpha", "I_cg",    "c_h",     "c_alpha", "k_h", "k_alpha",
                                         "c_l_alpha", "c_m_alpha", "span", NULL};

/* The constructor's one argument: nil or a table of named numbers (finite). */
static void read_fields(lua_State *L, const char *fn, const field *f, size_t nf,
                        const char *const names[], void *params) {
  wg_checknargs(L, 1, fn);
  if (!lua_isnoneornil(L, 1) && !lua_istable(L, 1))
    wg_argerr(L, fn, 1, "table of parameters expected, got %s", luaL_typename(L, 1));
  wg_checkoptions(L, 1, fn, names);
  for (size_t i = 0; i < nf; i++) {
    double *v = (double *)((char *)params + f[i].offset);
    *v = wg_optnumber(L, 1, f[i].name, *v, fn);
    if (!isfinite(*v)) wg_error(L, fn, "option '%s' must be finite, got %g", f[i].name, *v);
  }
}

static int given(lua_State *L, const char *key) {
  if (!lua_istable(L, 1)) return 0;
  int t = lua_getfield(L, 1, key);
  lua_pop(L, 1);
  return t != LUA_TNIL;
}

static int l_bact(lua_State *L) {
  const char *fn = "wagner.model.bact";
  wg_bact_params p;
  wg_bact_defaults(&p);
  read_fields(L, fn, bact_fields, sizeof bact_fields / sizeof bact_fields[0], bact_names, &p);
  lua_settop(L, 1);
  l_Model *u = wg_newmodel(L);
  wg_err err;
  wg_model *m = wg_bact_new(&p, &err);
  if (m == NULL) return wg_raise(L, fn, &err);
  u->core = m;
  return 1;
}

/* the NATA parameters from the table at 1: the defaults, the fields given, then the derived
 * fields that were not given */
static void nata_params(lua_State *L, const char *fn, wg_nata_params *p) {
  wg_nata_defaults(p);
  read_fields(L, fn, nata_fields, sizeof nata_fields / sizeof nata_fields[0], nata_names, p);
  if (given(L, "I_alpha") && given(L, "I_cg"))
    wg_error(L, fn, "give I_alpha (about the elastic axis) or I_cg (about the centre of mass), "
             "not both");
  wg_nata_derive(p, !given(L, "I_alpha"), !given(L, "c_m_alpha"));
}

/* wagner.model.nata_params([t]) -> the complete parameter table wagner.model.nata(t) uses */
static int l_nata_params(lua_State *L) {
  wg_nata_params p;
  nata_params(L, "wagner.model.nata_params", &p);
  lua_createtable(L, 0, (int)(sizeof nata_fields / sizeof nata_fields[0]));
  for (size_t i = 0; i < sizeof nata_fields / sizeof nata_fields[0]; i++) {
    lua_pushnumber(L, *(const double *)((const char *)&p + nata_fields[i].offset));
    lua_setfield(L, -2, nata_fields[i].name);
  }
  return 1;
}

static int l_nata(lua_State *L) {
  const char *fn = "wagner.model.nata";
  wg_nata_params p;
  nata_params(L, fn, &p);
  lua_settop(L, 1);
  l_Model *u = wg_newmodel(L);
  wg_err err;
  wg_model *m = wg_nata_new(&p, &err);
  if (m == NULL) return wg_raise(L, fn, &err);
  u->core = m;
  return 1;
}

/* }====================================================================== */

/* {====================================================================== static solvers */

static double opt_mach(lua_State *L, int idx, const char *fn) {
  double mach = wg_optnumber(L, idx, "mach", 0.0, fn);
  if (!isfinite(mach) || mach < 0.0)
    wg_error(L, fn, "option 'mach' must be finite and >= 0, got %g", mach);
  return mach;
}

/* The input or output selected by option `key` (an index, 1-based, or a name); 0-based. */
static int opt_io(lua_State *L, int idx, const char *key, const wg_control *c, int input,
                  const wg_model *m, const char *fn) {
  const char *what = input ? "control" : "output";
  int count = input ? c->ninput : c->noutput;
  const char(*names)[WG_CONTROL_NAMELEN] = input ? c->input_name : c->output_name;
  if (lua_isnoneornil(L, idx)) return 0;
  int t = lua_getfield(L, idx, key);
  int k = 0;
  if (t == LUA_TNIL) {
    k = 0;
  } else if (t == LUA_TSTRING) {
    const char *s = lua_tostring(L, -1);
    k = input ? wg_control_input_index(c, s) : wg_control_output_index(c, s);
    if (k < 0) {
      char list[WG_CONTROL_MAX * (WG_CONTROL_NAMELEN + 2)] = "";
      for (int i = 0; i < count; i++) {
        if (i > 0) strcat(list, ", ");
        strcat(list, names[i]);
      }
      char sbuf[64];
      snprintf(sbuf, sizeof sbuf, "%s", s);
      wg_error(L, fn, "unknown %s '%s' (the %s model has: %s)", what, sbuf, m->name, list);
    }
  } else if (lua_isinteger(L, -1)) {
    lua_Integer i = lua_tointeger(L, -1);
    if (i < 1 || i > count)
      wg_error(L, fn, "option '%s' = %lld is out of range (the %s model has %d %s%s)", key,
               (long long)i, m->name, count, input ? "control input" : "output",
               count == 1 ? "" : "s");
    k = (int)i - 1;
  } else {
    wg_error(L, fn, "option '%s' must be a name or an index, got %s", key,
             t == LUA_TNUMBER ? "a non-integer number" : luaL_typename(L, -1));
  }
  lua_pop(L, 1);
  return k;
}

static const wg_control *check_control(lua_State *L, const wg_model *m, const char *fn) {
  const wg_control *c = wg_model_control(m);
  if (c == NULL)
    wg_argerr(L, fn, 1,
              "the %s model has no control inputs (a model supplies them as a wg_control, "
              "wagner/control.h)",
              m->name);
  return c;
}

/* A control given directly in the options: Qc (n x 1), Ly (1 x n), Lu (1 x 1 or a number). The
 * wg_control points at the Lua matrices (kept alive by the options table and the stack). */
static const wg_control *direct_control(lua_State *L, int idx, const wg_model *m, wg_control *tmp,
                                        const char *fn) {
  if (lua_isnoneornil(L, idx)) return NULL;
  lua_getfield(L, idx, "Qc");
  int given = !lua_isnil(L, -1);
  lua_pop(L, 1);
  if (!given) return NULL;
  memset(tmp, 0, sizeof *tmp);
  tmp->n = m->n, tmp->ninput = 1, tmp->noutput = 1;
  snprintf(tmp->input_name[0], WG_CONTROL_NAMELEN, "%s", "input");
  snprintf(tmp->output_name[0], WG_CONTROL_NAMELEN, "%s", "output");
  const char *keys[3] = {"Qc", "Ly", "Lu"};
  int rows[3] = {m->n, 1, 1}, cols[3] = {1, m->n, 1};
  wg_mat *mats[3];
  for (int f = 0; f < 3; f++) {
    lua_getfield(L, idx, keys[f]);
    if (f == 2 && lua_type(L, -1) == LUA_TNUMBER) {
      double v = lua_tonumber(L, -1);
      mats[f] = wg_newmat(L, 1, 1, WG_REAL, fn); /* left on the stack: alive for the call */
      WG_AT(mats[f], 0, 0) = v;
      continue;
    }
    mats[f] = wg_testmat(L, -1);
    if (mats[f] == NULL || mats[f]->kind != WG_REAL || mats[f]->m != rows[f] || mats[f]->n != cols[f])
      wg_error(L, fn, "option '%s' must be a %dx%d real matrix%s", keys[f], rows[f], cols[f],
               f == 2 ? " or a number" : "");
    /* the value stays referenced from the options table */
  }
  tmp->Qc = mats[0], tmp->Ly = mats[1], tmp->Lu = mats[2];
  return tmp;
}

/* The control of a reversal or response call: given directly in the options (Qc, Ly, Lu), or
 * the model's own, with the input and output selected by the options (0-based). */
static const wg_control *select_control(lua_State *L, int idx, const wg_model *m,
                                        wg_control *direct, int *in, int *out, const char *fn) {
  const wg_control *c = direct_control(L, idx, m, direct, fn);
  if (c != NULL) {
    *in = *out = 0;
    return c;
  }
  c = check_control(L, m, fn);
  *in = opt_io(L, idx, "control", c, 1, m, fn);
  *out = opt_io(L, idx, "output", c, 0, m, fn);
  return c;
}

static void check_aero(lua_State *L, const wg_model *m, const char *fn, const char *what) {
  if (m->Q == NULL)
    wg_argerr(L, fn, 1, "the %s model has no frequency-domain aerodynamics: %s needs Q(0)",
              m->name, what);
}

/* "(the nata model's eigenvalues: 1 real <= 0, nearest zero q = -3270; 0 complex; 1 infinite)" */
static void describe(char *buf, size_t len, const wg_model *m, const wg_static_result *r) {
  char neg[64] = "";
  if (r->nnegative > 0) snprintf(neg, sizeof neg, ", nearest zero q = %.6g", r->qneg);
  char spur[64] = "";
  if (r->nspurious > 0) snprintf(spur, sizeof spur, "; %d with no control deflection", r->nspurious);
  snprintf(buf, len, "the %s model's eigenvalues: %d real <= 0%s; %d complex; %d infinite%s",
           m->name, r->nnegative, neg, r->ncomplex, r->ninfinite, spur);
}

/* A result whose candidate list and shapes are matrices pushed on the stack (the GC owns them). */
static void new_result(lua_State *L, const wg_model *m, wg_static_result *r, const char *fn) {
  wg_mat *qv = wg_newmat(L, m->n, 1, WG_REAL, fn);
  wg_mat *sh = wg_newmat(L, m->n, m->n, WG_REAL, fn);
  memset(r, 0, sizeof *r);
  r->q = WG_RE(qv);
  r->shapes = sh;
}

/* Pushes q[1], the shape column 1 (a copy) and the list of candidates {q =, mode/shape =}. */
static int push_result(lua_State *L, const wg_model *m, const wg_static_result *r,
                       const char *shape_key, const char *fn) {
  int n = m->n;
  lua_pushnumber(L, r->q[0]);
  wg_mat *x = wg_newmat(L, n, 1, WG_REAL, fn);
  for (int i = 0; i < n; i++) WG_AT(x, i, 0) = WG_AT(r->shapes, i, 0);
  lua_createtable(L, r->ncand, 0);
  for (int j = 0; j < r->ncand; j++) {
    lua_createtable(L, 0, 2);
    lua_pushnumber(L, r->q[j]);
    lua_setfield(L, -2, "q");
    wg_mat *v = wg_newmat(L, n, 1, WG_REAL, fn);
    for (int i = 0; i < n; i++) WG_AT(v, i, 0) = WG_AT(r->shapes, i, j);
    lua_setfield(L, -2, shape_key);
    lua_rawseti(L, -2, j + 1);
  }
  return 3;
}

static int l_divergence(lua_State *L) {
  const char *fn = "wagner.static.divergence";
  static const char *const allowed[] = {"mach", NULL};
  wg_checknargs(L, 2, fn);
  wg_model *m = wg_checkmodel(L, 1, fn);
  wg_checkoptions(L, 2, fn, allowed);
  double mach = opt_mach(L, 2, fn);
  check_aero(L, m, fn, "divergence");
  lua_settop(L, 2);
  wg_static_result r;
  new_result(L, m, &r, fn);
  wg_err err;
  if (wg_static_divergence(m, mach, &r, &err) != WG_OK) return wg_raise(L, fn, &err);
  if (r.ncand == 0) {
    char buf[256];
    describe(buf, sizeof buf, m, &r);
    return wg_error(L, fn, "no divergence: no positive real eigenvalue of (K, Q(0)) (%s)", buf);
  }
  return push_result(L, m, &r, "mode", fn);
}

static int l_reversal(lua_State *L) {
  const char *fn = "wagner.static.reversal";
  static const char *const allowed[] = {"mach", "control", "output", "Qc", "Ly", "Lu", NULL};
  wg_checknargs(L, 2, fn);
  wg_model *m = wg_checkmodel(L, 1, fn);
  wg_checkoptions(L, 2, fn, allowed);
  double mach = opt_mach(L, 2, fn);
  wg_control direct;
  int in, out;
  const wg_control *c = select_control(L, 2, m, &direct, &in, &out, fn);
  check_aero(L, m, fn, "reversal");
  wg_static_result r;
  new_result(L, m, &r, fn);
  wg_err err;
  if (wg_static_reversal(m, c, in, out, mach, &r, &err) != WG_OK) return wg_raise(L, fn, &err);
  if (r.ncand == 0) {
    char buf[256];
    describe(buf, sizeof buf, m, &r);
    return wg_error(L, fn,
                    "no reversal: the output '%s' per unit '%s' has no positive real root in q "
                    "(%s)",
                    c->output_name[out], c->input_name[in], buf);
  }
  return push_result(L, m, &r, "shape", fn);
}

static int l_response(lua_State *L) {
  const char *fn = "wagner.static.response";
  static const char *const allowed[] = {"mach", "control", "output", "Qc", "Ly", "Lu", NULL};
  wg_checknargs(L, 3, fn);
  wg_model *m = wg_checkmodel(L, 1, fn);
  if (lua_type(L, 2) != LUA_TNUMBER)
    return wg_argerr(L, fn, 2, "dynamic pressure (a number) expected, got %s", luaL_typename(L, 2));
  double q = lua_tonumber(L, 2);
  if (!isfinite(q)) return wg_argerr(L, fn, 2, "dynamic pressure must be finite, got %g", q);
  wg_checkoptions(L, 3, fn, allowed);
  double mach = opt_mach(L, 3, fn);
  wg_control direct;
  int in, out;
  const wg_control *c = select_control(L, 3, m, &direct, &in, &out, fn);
  check_aero(L, m, fn, "the static response");
  wg_mat *x = wg_newmat(L, m->n, 1, WG_REAL, fn);
  double y = 0.0;
  wg_err err;
  if (wg_static_response(m, c, in, out, q, mach, &y, x, &err) != WG_OK)
    return wg_raise(L, fn, &err);
  lua_pushnumber(L, y);
  lua_insert(L, -2);
  return 2;
}

/* }====================================================================== */

static const luaL_Reg static_funcs[] = {{"divergence", l_divergence},
                                        {"reversal", l_reversal},
                                        {"response", l_response},
                                        {NULL, NULL}};

void wg_open_static(lua_State *L, int core) {
  core = lua_absindex(L, core);
  if (lua_getfield(L, core, "model") != LUA_TTABLE) {
    lua_pop(L, 1);
    lua_newtable(L);
    lua_pushvalue(L, -1);
    lua_setfield(L, core, "model");
  }
  lua_pushcfunction(L, l_bact);
  lua_setfield(L, -2, "bact");
  lua_pushcfunction(L, l_nata);
  lua_setfield(L, -2, "nata");
  lua_pushcfunction(L, l_nata_params);
  lua_setfield(L, -2, "nata_params");
  lua_pop(L, 1);
  luaL_newlib(L, static_funcs);
  lua_setfield(L, core, "static");
}
