/* wagner.nform: Hopf normal forms (wagner/nform.h).
 *
 *   wagner.nform.hopf(sys, hopf)     -> nf table  the normal form at a Hopf point from
 *                                                 wagner.cont.hopf
 *   wagner.nform.amplitude(nf, p [, {order = 3 | 5, system = sys}])
 *                                    -> {p =, r =, omega =, period =, order =, amp = {per state}},
 *                                       or nil, message where the normal form has no cycle
 *
 * The nf table is plain data (it can be saved as JSON) with a metatable wagner.NormalForm that
 * only adds __tostring. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "l_system.h"
#include "l_util.h"
#include "wagner/nform.h"

#define WG_NFORM_MT "wagner.NormalForm"
#define WG_NFBOX_MT "wagner.NformBox"
#define WG_PI 3.14159265358979323846

/* the C objects of one call, freed by __gc whatever happens */
typedef struct nf_box {
  wg_hopf *h;
  wg_nform *nf;
} nf_box;

static int nf_box_gc(lua_State *L) {
  nf_box *b = (nf_box *)lua_touserdata(L, 1);
  wg_hopf_free(b->h);
  wg_nform_free(b->nf);
  b->h = NULL, b->nf = NULL;
  return 0;
}

static void push_vec(lua_State *L, const double *v, int n, const char *fn) {
  wg_mat *X = wg_newmat(L, n, 1, WG_REAL, fn);
  memcpy(WG_RE(X), v, sizeof(double) * (size_t)n);
}

/* {re = Matrix, im = Matrix} of a complex vector (tmp: n doubles of scratch) */
static void push_cvec(lua_State *L, const double complex *z, int n, double *tmp, const char *fn) {
  lua_createtable(L, 0, 2);
  for (int i = 0; i < n; i++) tmp[i] = creal(z[i]);
  push_vec(L, tmp, n, fn);
  lua_setfield(L, -2, "re");
  for (int i = 0; i < n; i++) tmp[i] = cimag(z[i]);
  push_vec(L, tmp, n, fn);
  lua_setfield(L, -2, "im");
}


/* wagner.nform.hopf(sys, hopf) */
static int l_hopf(lua_State *L) {
  const char *fn = "wagner.nform.hopf";
  wg_system *s = wg_checksystem(L, 1, fn);
  wg_checknargs(L, 2, fn);
  if (!lua_istable(L, 2))
    return wg_argerr(L, fn, 2, "a Hopf point (the table of wagner.cont.hopf) expected, got %s",
                     luaL_typename(L, 2));
  int n = s->nx;
  nf_box *box = (nf_box *)lua_newuserdatauv(L, sizeof *box, 0);
  box->h = NULL, box->nf = NULL;
  luaL_setmetatable(L, WG_NFBOX_MT);
  wg_err err;
  if ((box->h = wg_hopf_new(n, &err)) == NULL) return wg_raise(L, fn, &err);
  if ((box->nf = wg_nform_new(n, &err)) == NULL) return wg_raise(L, fn, &err);
  wg_hopf *h = box->h;
  wg_nform *nf = box->nf;
  /* the Hopf point: param, p, omega, x */
  lua_getfield(L, 2, "param");
  const char *pn = lua_tostring(L, -1);
  int ip = pn ? wg_system_param_index(s, pn) : -1;
  if (ip < 0)
    return wg_argerr(L, fn, 2, "the Hopf point's parameter '%s' is not a parameter of the system",
                     pn ? pn : "(none: not a table from wagner.cont.hopf)");
  lua_pop(L, 1);
  h->p = wg_optnumber(L, 2, "p", NAN, fn);
  h->omega = wg_optnumber(L, 2, "omega", NAN, fn);
  if (!isfinite(h->p) || !(h->omega > 0.0))
    return wg_argerr(L, fn, 2, "a Hopf point needs p and omega > 0 (from wagner.cont.hopf)");
  if (lua_getfield(L, 2, "x") == LUA_TNIL)
    return wg_argerr(L, fn, 2, "the Hopf point has no field 'x' (the equilibrium)");
  wg_checkstate(L, -1, 1, n, h->x, fn, "x");
  lua_pop(L, 1);
  /* compute */
  wg_sysbind(L, 1, fn);
  wg_status st = wg_nform_hopf(s, ip, h, nf, &err);
  wg_sysunbind(L, 1);
  if (st != WG_OK) return wg_raise(L, fn, &err);
  /* the result */
  double *tmp = (double *)lua_newuserdatauv(L, sizeof(double) * (size_t)n, 0);
  wg_sysnames(L, 1);
  int names = lua_istable(L, -1) ? lua_gettop(L) : 0;
  lua_createtable(L, 0, 24);
  lua_pushstring(L, s->pname[ip]);
  lua_setfield(L, -2, "param");
  lua_pushnumber(L, nf->p_c);
  lua_setfield(L, -2, "p"); /* the settled name (docs/names.md); p_c kept */
  lua_pushnumber(L, nf->p_c);
  lua_setfield(L, -2, "p_c");
  lua_pushnumber(L, nf->omega);
  lua_setfield(L, -2, "omega");
  lua_pushnumber(L, 2.0 * WG_PI / nf->omega);
  lua_setfield(L, -2, "period");
  lua_pushnumber(L, nf->re_lambda);
  lua_setfield(L, -2, "re_lambda");
  wg_pushcomplex(L, nf->dlambda);
  lua_setfield(L, -2, "dlambda");
  wg_pushcomplex(L, nf->dlambda - nf->dlambda_J);
  lua_setfield(L, -2, "dlambda_shift");
  wg_pushcomplex(L, nf->c1);
  lua_setfield(L, -2, "c1");
  wg_pushcomplex(L, nf->c1_cubic);
  lua_setfield(L, -2, "c1_cubic");
  lua_pushnumber(L, nf->c1_err);
  lua_setfield(L, -2, "c1_err");
  wg_pushcomplex(L, nf->Ne);
  lua_setfield(L, -2, "Ne");
  lua_pushnumber(L, nf->l1);
  lua_setfield(L, -2, "l1");
  lua_pushstring(L, wg_nform_kind_name(nf->kind));
  lua_setfield(L, -2, "kind");
  push_vec(L, nf->x, n, fn);
  lua_setfield(L, -2, "x");
  push_vec(L, nf->xp, n, fn);
  lua_setfield(L, -2, "xp");
  push_cvec(L, nf->q, n, tmp, fn);
  for (int i = 0; i < n; i++) tmp[i] = cabs(nf->q[i]);
  wg_push_perstate(L, tmp, n, names);
  lua_setfield(L, -2, "abs");
  lua_setfield(L, -2, "q");
  push_cvec(L, nf->padj, n, tmp, fn);
  lua_setfield(L, -2, "left");
  push_cvec(L, nf->h20, n, tmp, fn);
  lua_setfield(L, -2, "h20");
  push_vec(L, nf->h11, n, fn);
  lua_setfield(L, -2, "h11");
  /* fifth order (nil when not available) */
  if (nf->has5) {
    wg_pushcomplex(L, nf->c2);
    lua_setfield(L, -2, "c2");
    lua_pushnumber(L, nf->c2_err);
    lua_setfield(L, -2, "c2_err");
    lua_pushnumber(L, nf->l2);
    lua_setfield(L, -2, "l2");
    wg_pushcomplex(L, nf->d2lambda);
    lua_setfield(L, -2, "d2lambda");
    wg_pushcomplex(L, nf->dc1);
    lua_setfield(L, -2, "dc1");
    lua_pushnumber(L, nf->rho5);
    lua_setfield(L, -2, "rho5");
    push_cvec(L, nf->dq, n, tmp, fn);
    lua_setfield(L, -2, "dq");
    push_cvec(L, nf->h30, n, tmp, fn);
    lua_setfield(L, -2, "h30");
    push_cvec(L, nf->h21, n, tmp, fn);
    lua_setfield(L, -2, "h21");
    push_cvec(L, nf->h40, n, tmp, fn);
    lua_setfield(L, -2, "h40");
    push_cvec(L, nf->h31, n, tmp, fn);
    lua_setfield(L, -2, "h31");
    push_vec(L, nf->h22, n, fn);
    lua_setfield(L, -2, "h22");
  }
  if (names) {
    lua_pushvalue(L, names);
    lua_setfield(L, -2, "names");
  }
  luaL_setmetatable(L, WG_NFORM_MT);
  return 1; /* the box and its C objects go with the next collection */
}

/* a number field of the nf table at idx (raises naming the field) */
static double nf_number(lua_State *L, int idx, const char *key, const char *fn) {
  lua_getfield(L, idx, key);
  if (!lua_isnumber(L, -1))
    wg_argerr(L, fn, 1, "field '%s' missing: not a normal form from wagner.nform.hopf", key);
  double v = lua_tonumber(L, -1);
  lua_pop(L, 1);
  return v;
}

static double complex nf_complex(lua_State *L, int idx, const char *key, const char *fn) {
  lua_getfield(L, idx, key);
  if (!wg_isscalar(L, -1))
    wg_argerr(L, fn, 1, "field '%s' missing: not a normal form from wagner.nform.hopf", key);
  double complex v = wg_checkscalar(L, -1, fn);
  lua_pop(L, 1);
  return v;
}

/* a real vector field of the nf table at idx into dst (n), or a complex {re =, im =} one
 * (dst_c); raises naming the field */
static void nf_vec(lua_State *L, int idx, const char *key, int n, double *dst,
                   double complex *dst_c, const char *fn) {
  lua_getfield(L, idx, key);
  int t = lua_gettop(L);
  wg_mat *R = NULL, *Im = NULL;
  if (dst_c && lua_istable(L, t)) {
    lua_getfield(L, t, "re");
    R = wg_testmat(L, -1);
    lua_getfield(L, t, "im");
    Im = wg_testmat(L, -1);
  } else if (!dst_c) {
    R = wg_testmat(L, t);
  }
  if (!R || R->kind != WG_REAL || R->m * R->n != n ||
      (dst_c && (!Im || Im->kind != WG_REAL || Im->m * Im->n != n)))
    wg_argerr(L, fn, 1, "field '%s' must be a %s vector of %d entries (from wagner.nform.hopf)",
              key, dst_c ? "complex {re =, im =}" : "real", n);
  for (int i = 0; i < n; i++) {
    if (dst_c) dst_c[i] = CMPLX(WG_RE(R)[i], WG_RE(Im)[i]);
    else dst[i] = WG_RE(R)[i];
  }
  lua_settop(L, t - 1);
}

/* wagner.nform.amplitude(nf, p [, {order = 3 | 5, system = sys}]) */
static int l_amplitude(lua_State *L) {
  const char *fn = "wagner.nform.amplitude";
  static const char *const allowed[] = {"order", "system", NULL};
  wg_checknargs(L, 3, fn);
  if (!lua_istable(L, 1))
    return wg_argerr(L, fn, 1, "a normal form (from wagner.nform.hopf) expected, got %s",
                     luaL_typename(L, 1));
  double p = luaL_checknumber(L, 2);
  int order = 3, sysidx = 0;
  wg_system *sys = NULL;
  if (!lua_isnoneornil(L, 3)) {
    if (!lua_istable(L, 3))
      return wg_argerr(L, fn, 3, "an options table {order = 3 | 5} expected, got %s",
                       luaL_typename(L, 3));
    wg_checkoptions(L, 3, fn, allowed);
    order = (int)wg_optinteger(L, 3, "order", 3, fn);
    if (order != 3 && order != 5)
      return wg_argerr(L, fn, 3, "order must be 3 (the cubic normal form, Abdelkefi & Ghommem 2013 Eqs. 18-21) "
                       "or 5 (to fifth order), got %d", order);
    lua_getfield(L, 3, "system");
    if (!lua_isnil(L, -1)) {
      if (order != 5) return wg_argerr(L, fn, 3, "system is for order = 5 only");
      sysidx = lua_gettop(L);
      sys = wg_checksystem(L, sysidx, fn);
    } else {
      lua_pop(L, 1);
    }
  }
  wg_nform nf;
  memset(&nf, 0, sizeof nf);
  nf.p_c = nf_number(L, 1, "p_c", fn);
  nf.omega = nf_number(L, 1, "omega", fn);
  nf.dlambda = nf_complex(L, 1, "dlambda", fn);
  nf.c1 = nf_complex(L, 1, "c1", fn);
  lua_getfield(L, 1, "kind");
  const char *k = lua_tostring(L, -1);
  nf.kind = k && strcmp(k, "supercritical") == 0 ? WG_NFORM_SUPERCRITICAL
            : k && strcmp(k, "subcritical") == 0 ? WG_NFORM_SUBCRITICAL
                                                 : WG_NFORM_DEGENERATE;
  lua_pop(L, 1);
  lua_getfield(L, 1, "q");
  if (!lua_istable(L, -1)) return wg_argerr(L, fn, 1, "field 'q' missing: not a normal form from wagner.nform.hopf");
  int qi = lua_gettop(L);
  lua_getfield(L, qi, "re");
  wg_mat *Qr = wg_testmat(L, -1);
  lua_getfield(L, qi, "im");
  wg_mat *Qi = wg_testmat(L, -1);
  if (!Qr || !Qi || Qr->kind != WG_REAL || Qi->kind != WG_REAL || Qr->m * Qr->n != Qi->m * Qi->n ||
      Qr->m * Qr->n < 2)
    return wg_argerr(L, fn, 1, "field 'q' must hold real vectors re and im of one length");
  int n = Qr->m * Qr->n;
  nf.nx = n;
  nf.q = (double complex *)lua_newuserdatauv(L, sizeof(double complex) * (size_t)n, 0);
  double *amp = (double *)lua_newuserdatauv(L, sizeof(double) * (size_t)n, 0);
  for (int i = 0; i < n; i++) nf.q[i] = CMPLX(WG_RE(Qr)[i], WG_RE(Qi)[i]);
  if (order == 5) {
    lua_getfield(L, 1, "c2");
    int has5 = !lua_isnil(L, -1);
    lua_pop(L, 1);
    if (!has5) {
      lua_pushnil(L);
      lua_pushstring(L, "wagner.nform.amplitude: the fifth-order terms are not available for "
                        "this normal form (nf.c2 is nil: a switching surface near the "
                        "equilibrium, a resonance, or Re c1 = 0)");
      return 2;
    }
    nf.has5 = 1;
    nf.c2 = nf_complex(L, 1, "c2", fn);
    nf.d2lambda = nf_complex(L, 1, "d2lambda", fn);
    nf.dc1 = nf_complex(L, 1, "dc1", fn);
    double complex *z = (double complex *)lua_newuserdatauv(L, sizeof(double complex) * 6 * (size_t)n, 0);
    double *w = (double *)lua_newuserdatauv(L, sizeof(double) * 2 * (size_t)n, 0);
    nf.dq = z, nf.h20 = z + n, nf.h30 = z + 2 * n, nf.h21 = z + 3 * n, nf.h40 = z + 4 * n;
    nf.h31 = z + 5 * n, nf.h11 = w, nf.h22 = w + n;
    nf_vec(L, 1, "dq", n, NULL, nf.dq, fn);
    nf_vec(L, 1, "h20", n, NULL, nf.h20, fn);
    nf_vec(L, 1, "h30", n, NULL, nf.h30, fn);
    nf_vec(L, 1, "h21", n, NULL, nf.h21, fn);
    nf_vec(L, 1, "h40", n, NULL, nf.h40, fn);
    nf_vec(L, 1, "h31", n, NULL, nf.h31, fn);
    nf_vec(L, 1, "h11", n, nf.h11, NULL, fn);
    nf_vec(L, 1, "h22", n, nf.h22, NULL, fn);
    if (sys) {
      if (sys->nx != n)
        return wg_argerr(L, fn, 3, "system has %d states, the normal form %d", sys->nx, n);
      lua_getfield(L, 1, "param");
      const char *pn = lua_tostring(L, -1);
      nf.ip = pn ? wg_system_param_index(sys, pn) : -1;
      if (nf.ip < 0)
        return wg_argerr(L, fn, 3, "the normal form's parameter '%s' is not a parameter of system",
                         pn ? pn : "?");
      lua_pop(L, 1);
      nf.x = (double *)lua_newuserdatauv(L, sizeof(double) * 2 * (size_t)n, 0);
      nf.xp = nf.x + n;
      nf_vec(L, 1, "x", n, nf.x, NULL, fn);
      nf_vec(L, 1, "xp", n, nf.xp, NULL, fn);
      nf.rho5 = nf_number(L, 1, "rho5", fn);
    }
  }
  double r = NAN, om = NAN;
  wg_err err;
  wg_status st;
  if (sys) {
    wg_sysbind(L, sysidx, fn);
    st = wg_nform_cycle_at(sys, &nf, p, &r, &om, amp, &err);
    wg_sysunbind(L, sysidx);
  } else {
    st = order == 5 ? wg_nform_cycle(&nf, p, &r, &om, amp, &err)
                    : wg_nform_lco(&nf, p, &r, &om, amp, &err);
  }
  if (st == WG_ERANGE || st == WG_EARG) {
    lua_pushnil(L);
    lua_pushstring(L, err.msg);
    return 2;
  }
  if (st != WG_OK) return wg_raise(L, fn, &err);
  lua_getfield(L, 1, "names");
  int names = lua_istable(L, -1) ? lua_gettop(L) : 0;
  lua_createtable(L, 0, 6);
  lua_pushnumber(L, p);
  lua_setfield(L, -2, "p");
  lua_pushnumber(L, r);
  lua_setfield(L, -2, "r");
  lua_pushnumber(L, om);
  lua_setfield(L, -2, "omega");
  lua_pushnumber(L, 2.0 * WG_PI / om);
  lua_setfield(L, -2, "period");
  lua_pushinteger(L, order);
  lua_setfield(L, -2, "order");
  wg_push_perstate(L, amp, n, names);
  lua_setfield(L, -2, "amp");
  return 1;
}

/* "NormalForm: subcritical Hopf at U = 9.1245, omega = 13.61, c1 = ..." */
static int nf_tostring(lua_State *L) {
  char buf[512];
  lua_getfield(L, 1, "kind");
  lua_getfield(L, 1, "param");
  lua_getfield(L, 1, "p_c");
  lua_getfield(L, 1, "omega");
  lua_getfield(L, 1, "l1");
  lua_getfield(L, 1, "c1");
  lua_getfield(L, 1, "dlambda");
  double complex c1 = wg_isscalar(L, -2) ? wg_checkscalar(L, -2, "NormalForm:__tostring") : NAN;
  double complex dl = wg_isscalar(L, -1) ? wg_checkscalar(L, -1, "NormalForm:__tostring") : NAN;
  snprintf(buf, sizeof buf,
           "NormalForm: %s Hopf point at %s = %.10g, omega = %.10g, c1 = %.6g%+.6gi, "
           "l1 = %.6g, dlambda/d%s = %.6g%+.6gi",
           lua_tostring(L, -7) ? lua_tostring(L, -7) : "?",
           lua_tostring(L, -6) ? lua_tostring(L, -6) : "?", lua_tonumber(L, -5),
           lua_tonumber(L, -4), creal(c1), cimag(c1), lua_tonumber(L, -3),
           lua_tostring(L, -6) ? lua_tostring(L, -6) : "p", creal(dl), cimag(dl));
  lua_pushstring(L, buf);
  return 1;
}

static const luaL_Reg nform_funcs[] = {
    {"hopf", l_hopf}, {"amplitude", l_amplitude}, {NULL, NULL}};

void wg_open_nform(lua_State *L, int core) {
  core = lua_absindex(L, core);
  luaL_newmetatable(L, WG_NFBOX_MT);
  lua_pushcfunction(L, nf_box_gc);
  lua_setfield(L, -2, "__gc");
  lua_pop(L, 1);
  luaL_newmetatable(L, WG_NFORM_MT);
  lua_pushcfunction(L, nf_tostring);
  lua_setfield(L, -2, "__tostring");
  lua_pop(L, 1);
  lua_newtable(L);
  luaL_setfuncs(L, nform_funcs, 0);
  lua_setfield(L, core, "nform");
}
