/* Composition of a linear model's time-domain form with nonlinear elements into a first-order
 * system (wagner/nl.h):
 *
 *   x = (x_lin, z),  x_lin = (eta, eta', aerodynamic states) (nxl = model->nx),
 *   x_lin' = A x_lin + G fs,   fs = sum_e -F_e w_e,      z_e' = Z_e,
 *   u_e = a_e . eta + d_e . eta' / U,  v_e = a_e . eta'.
 *
 * Cached at the current (U, rho, Mach), refreshed by param_changed: A (nxl x nxl), G (nxl x n),
 * dA/dU and dG/dU (central differences (X(U + h) - X(U - h)) / 2h, h = eps^(1/3) max(U, 1);
 * forward (X(U + h) - X(U)) / h when U < h, since the models refuse U < 0), Alin (A padded to
 * nx x nx) and gw_e = G w_e per element, so that f, jac and sw are loops over cached numbers.
 *
 * Jacobian (chain rule): with r_e = F_u du/dx + F_v dv/dx + F_z dz_e/dx,
 *   du/d eta = a, du/d eta' = d / U, dv/d eta' = a,
 *   d x_lin'/dx = [A 0] - sum_e gw_e r_e,   d z_e'/dx = Z_u du/dx + Z_v dv/dx + Z_z dz_e/dx.
 *
 * Parameter derivatives:
 *   U:    dA/dU x_lin + dG/dU fs - sum_e gw_e (F_U + F_u du/dU),  z_e: Z_u du/dU,
 *         du/dU = -(d . eta') / U^2, F_U the explicit dependence (STALL: 2 rho U P);
 *   rho:  (A(rho+h) - A(rho-h)) / 2h x_lin + (G(rho+h) - G(rho-h)) / 2h fs - sum_e gw_e F_rho;
 *   mach: the same differences in Mach (a model that refuses Mach != 0 reports its error);
 *   element coefficient c of e: -gw_e dF_e/dc (times a^T K a for a relative stiffness-like c),
 *         z_e: dZ_e/dc.
 */
#include "wagner/nl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* U, rho and Mach are the primary flow parameters; q = rho U^2 / 2 is derived: setting q moves
 * U at fixed rho, and q follows any change of U or rho. */
enum { P_U = 0, P_RHO = 1, P_MACH = 2, P_Q = 3, P_FIRST_MODEL = 4 };

typedef struct comp {
  const wg_model *m; /* the model in use: the caller's (borrowed), or own */
  wg_model *own;     /* a variant made by changing a model field (owned), or NULL */
  int first_el;      /* index of the first element parameter (after U, rho, mach, fields) */
  int n, nxl, nx, ne, nsw;
  wg_nl **user;     /* the element copies as given (parameters in the user's units) */
  wg_nl *eff;       /* their evaluated shadows: absolute coefficients (arrays alias user's) */
  double *kref;     /* a^T K a per element (1 when not relative) */
  int *zoff;        /* state index of the element's z, or -1 */
  int *swoff;       /* first switching function of the element */
  int pel[WG_SYS_MAXP], pco[WG_SYS_MAXP]; /* parameter -> element, coefficient */
  int any_d;        /* some element has a rate term d (then U must be > 0) */
  wg_mat *A, *G, *dA, *dG, *Ap, *Am, *Gp, *Gm;
  double *Alin;     /* nx x nx */
  double *gw;       /* ne x nxl: G w_e */
  double *fs;       /* n: the summed element force */
  double *uu, *vv;  /* ne: channel values at the last evaluation */
  wg_nl_eval *ev;   /* ne */
  int *mode;        /* nsw */
} comp;

static void comp_free(void *p) {
  comp *C = p;
  if (C == NULL) return;
  if (C->user != NULL)
    for (int e = 0; e < C->ne; e++) wg_nl_free(C->user[e]);
  wg_model_free(C->own);
  free(C->user);
  free(C->eff);
  free(C->kref);
  free(C->zoff);
  free(C->swoff);
  wg_mat_free(C->A);
  wg_mat_free(C->G);
  wg_mat_free(C->dA);
  wg_mat_free(C->dG);
  wg_mat_free(C->Ap);
  wg_mat_free(C->Am);
  wg_mat_free(C->Gp);
  wg_mat_free(C->Gm);
  free(C->Alin);
  free(C->gw);
  free(C->fs);
  free(C->uu);
  free(C->vv);
  free(C->ev);
  free(C->mode);
  free(C);
}

static const double *wvec(const wg_nl *e) { return e->w != NULL ? e->w : e->a; }

/* {====================================================================== cache */

/* A and G at (U, rho, mach) into A, G. */
static wg_status eval_ag(const comp *C, double U, double rho, double mach, wg_mat *A, wg_mat *G,
                         wg_err *err) {
  wg_status st = wg_model_a(C->m, U, rho, mach, A, err);
  if (st == WG_OK) st = wg_model_g(C->m, U, rho, mach, G, err);
  return st;
}

/* Refreshes A, G, dA/dU, dG/dU, Alin and gw at the system's current U, rho, mach. */
static wg_status refresh_flow(wg_system *s, wg_err *err) {
  comp *C = s->impl;
  double U = s->p[P_U], rho = s->p[P_RHO], mach = s->p[P_MACH];
  if (!(U >= 0.0))
    return wg_err_set(err, WG_EARG, "%s: speed U must be >= 0, got %g", s->name, U);
  if (C->any_d && !(U > 0.0))
    return wg_err_set(err, WG_EARG,
                      "%s: speed U must be > 0 when an element has a rate term d (u = a.eta + "
                      "d.eta'/U), got %g", s->name, U);
  if (!(rho > 0.0))
    return wg_err_set(err, WG_EARG, "%s: density rho must be > 0, got %g", s->name, rho);
  wg_status st = eval_ag(C, U, rho, mach, C->A, C->G, err);
  if (st != WG_OK) return st;
  double h = cbrt(2.220446049250313e-16) * fmax(U, 1.0);
  double Up = U + h, Um = U - h >= 0.0 ? U - h : U;
  if ((st = eval_ag(C, Up, rho, mach, C->Ap, C->Gp, err)) != WG_OK) return st;
  if (Um != U) {
    if ((st = eval_ag(C, Um, rho, mach, C->Am, C->Gm, err)) != WG_OK) return st;
  } else {
    wg_mat_copy(C->Am, C->A, NULL);
    wg_mat_copy(C->Gm, C->G, NULL);
  }
  double hh = Up - Um;
  wg_mat_axpby(C->dA, 1.0 / hh, C->Ap, -1.0 / hh, C->Am, NULL);
  wg_mat_axpby(C->dG, 1.0 / hh, C->Gp, -1.0 / hh, C->Gm, NULL);
  int nx = C->nx, nxl = C->nxl, n = C->n;
  memset(C->Alin, 0, sizeof(double) * (size_t)nx * (size_t)nx);
  for (int j = 0; j < nxl; j++)
    for (int i = 0; i < nxl; i++) C->Alin[i + (size_t)nx * j] = WG_AT(C->A, i, j);
  for (int e = 0; e < C->ne; e++) {
    const double *w = wvec(C->user[e]);
    double *g = C->gw + (size_t)e * nxl;
    for (int i = 0; i < nxl; i++) {
      double t = 0.0;
      for (int j = 0; j < n; j++) t += WG_AT(C->G, i, j) * w[j];
      g[i] = t;
    }
  }
  return WG_OK;
}

/* a^T K a: the model's linear stiffness on element e's channel (relative coefficients) */
static double channel_stiffness(const comp *C, const wg_nl *el) {
  double k = 0.0;
  for (int p = 0; p < C->n; p++)
    for (int q = 0; q < C->n; q++) k += el->a[p] * WG_AT(C->m->K, p, q) * el->a[q];
  return k;
}

static void refresh_element(comp *C, int e) {
  C->eff[e] = *C->user[e]; /* a, d, w alias the user copy's arrays */
  wg_nl_scale(&C->eff[e], C->kref[e]);
}

/* A model field changed: the system moves to a new variant of the model (the caller's model
 * is never touched), relative elements are rescaled by the new stiffness, caches refreshed. */
static wg_status change_model_field(wg_system *s, int ip, wg_err *err) {
  comp *C = s->impl;
  int i = C->pco[ip];
  wg_model *nm = C->m->with_field(C->m, i, s->p[ip], err);
  if (nm == NULL) return err != NULL && err->status != WG_OK ? err->status : WG_EARG;
  if (nm->n != C->n || nm->nx != C->nxl || nm->A == NULL || nm->G == NULL) {
    wg_model_free(nm);
    return wg_err_set(err, WG_EUNSUPPORTED, "%s: changing %s changes the model's size",
                      s->name, s->pname[ip]);
  }
  double kref[64], *kr = C->ne <= 64 ? kref : NULL;
  const wg_model *old = C->m;
  C->m = nm;
  for (int e = 0; e < C->ne && kr != NULL; e++) {
    kr[e] = C->user[e]->relative ? channel_stiffness(C, C->user[e]) : 1.0;
    if (!(kr[e] > 0.0) || !isfinite(kr[e])) {
      C->m = old;
      wg_model_free(nm);
      return wg_err_set(err, WG_EARG, "%s: with %s = %g the stiffness on element '%s''s channel "
                        "is %g, not positive", s->name, s->pname[ip], s->p[ip],
                        C->user[e]->name, kr[e]);
    }
  }
  wg_status st = refresh_flow(s, err);
  if (st != WG_OK) {
    C->m = old;
    wg_model_free(nm);
    wg_err e2;
    refresh_flow(s, &e2);
    return st;
  }
  wg_model_free(C->own);
  C->own = nm;
  for (int e = 0; e < C->ne; e++) {
    C->kref[e] = kr != NULL ? kr[e] : (C->user[e]->relative ? channel_stiffness(C, C->user[e]) : 1.0);
    refresh_element(C, e);
  }
  return WG_OK;
}

static wg_status comp_param_changed(wg_system *s, int ip, wg_err *err) {
  comp *C = s->impl;
  if (ip == P_Q) {
    double q = s->p[P_Q];
    if (!(q >= 0.0))
      return wg_err_set(err, WG_EARG, "%s: dynamic pressure q must be >= 0, got %g", s->name, q);
    s->p[P_U] = sqrt(2.0 * q / s->p[P_RHO]);
    return refresh_flow(s, err);
  }
  if (ip < P_FIRST_MODEL) {
    s->p[P_Q] = 0.5 * s->p[P_RHO] * s->p[P_U] * s->p[P_U];
    return refresh_flow(s, err);
  }
  if (ip < C->first_el) return change_model_field(s, ip, err);
  int e = C->pel[ip], c = C->pco[ip];
  wg_nl *el = C->user[e];
  double old = wg_nl_param_get(el, c), v = s->p[ip];
  if (el->kind == WG_NL_FRICTION && c == 1 && ((old == 0.0) != (v == 0.0))) {
    return wg_err_set(err, WG_EARG,
                      "%s: parameter %s cannot move between 0 and > 0 in a composed system "
                      "(v_s = 0 is the sign law with a switching function), got %g from %g",
                      s->name, s->pname[ip], v, old);
  }
  wg_nl_param_set(el, c, v);
  wg_status st = wg_nl_check(el, err);
  if (st != WG_OK) {
    wg_nl_param_set(el, c, old);
    return st;
  }
  refresh_element(C, e);
  return WG_OK;
}

/* }====================================================================== */

/* {====================================================================== evaluation */

/* The modes of element e when the system uses its modes (a slice of sys->mode), else NULL:
 * the element then picks its branches from u and v. */
static const int *element_modes(const wg_system *s, int e) {
  const comp *C = s->impl;
  if (!s->use_modes || wg_nl_nsw(&C->eff[e]) == 0) return NULL;
  return s->mode + C->swoff[e];
}

/* Channel values and element evaluations at x into C->uu, C->vv, C->ev; the summed force into
 * C->fs. */
static void eval_elements(wg_system *s, const double *x) {
  comp *C = s->impl;
  int n = C->n;
  double U = s->p[P_U], rho = s->p[P_RHO];
  memset(C->fs, 0, sizeof(double) * (size_t)n);
  for (int e = 0; e < C->ne; e++) {
    const wg_nl *el = &C->eff[e];
    double u = 0.0, v = 0.0, ud = 0.0;
    for (int j = 0; j < n; j++) {
      u += el->a[j] * x[j];
      v += el->a[j] * x[n + j];
    }
    if (el->d != NULL) {
      for (int j = 0; j < n; j++) ud += el->d[j] * x[n + j];
      u += ud / U;
    }
    double z = C->zoff[e] >= 0 ? x[C->zoff[e]] : 0.0;
    const int *modes = element_modes(s, e);
    wg_nl_eval_at(el, u, v, z, modes, U, rho, &C->ev[e]);
    C->uu[e] = u;
    C->vv[e] = v;
    const double *w = wvec(el);
    for (int j = 0; j < n; j++) C->fs[j] -= C->ev[e].F * w[j];
  }
}

static wg_status comp_f(wg_system *s, double t, const double *x, double *dx, wg_err *err) {
  (void)t, (void)err;
  comp *C = s->impl;
  int nxl = C->nxl, nx = C->nx;
  eval_elements(s, x);
  for (int i = 0; i < nxl; i++) dx[i] = 0.0;
  for (int j = 0; j < nxl; j++) {
    double xj = x[j];
    if (xj == 0.0) continue;
    const double *col = C->Alin + (size_t)nx * j;
    for (int i = 0; i < nxl; i++) dx[i] += col[i] * xj;
  }
  for (int e = 0; e < C->ne; e++) {
    double F = C->ev[e].F;
    const double *g = C->gw + (size_t)e * nxl;
    for (int i = 0; i < nxl; i++) dx[i] -= F * g[i];
    if (C->zoff[e] >= 0) dx[C->zoff[e]] = C->ev[e].Z;
  }
  return WG_OK;
}

static wg_status comp_jac(wg_system *s, double t, const double *x, double *J, wg_err *err) {
  (void)t, (void)err;
  comp *C = s->impl;
  int n = C->n, nxl = C->nxl, nx = C->nx;
  double U = s->p[P_U];
  eval_elements(s, x);
  memcpy(J, C->Alin, sizeof(double) * (size_t)nx * (size_t)nx);
  for (int e = 0; e < C->ne; e++) {
    const wg_nl *el = &C->eff[e];
    const wg_nl_eval *ev = &C->ev[e];
    const double *g = C->gw + (size_t)e * nxl;
    int zi = C->zoff[e];
    for (int j = 0; j < n; j++) {
      double dud = el->d != NULL ? el->d[j] / U : 0.0;     /* du/d eta'_j */
      double ceta = ev->Fu * el->a[j];                      /* dF/d eta_j */
      double crate = ev->Fu * dud + ev->Fv * el->a[j];      /* dF/d eta'_j */
      double *c0 = J + (size_t)nx * j, *c1 = J + (size_t)nx * (n + j);
      for (int i = 0; i < nxl; i++) {
        c0[i] -= g[i] * ceta;
        c1[i] -= g[i] * crate;
      }
      if (zi >= 0) {
        c0[zi] = ev->Zu * el->a[j];
        c1[zi] = ev->Zu * dud + ev->Zv * el->a[j];
      }
    }
    if (zi >= 0) {
      double *cz = J + (size_t)nx * zi;
      for (int i = 0; i < nxl; i++) cz[i] -= g[i] * ev->Fz;
      cz[zi] = ev->Zz;
    }
  }
  return WG_OK;
}

static wg_status comp_sw(wg_system *s, double t, const double *x, double *g, wg_err *err) {
  (void)t, (void)err;
  comp *C = s->impl;
  int n = C->n;
  double U = s->p[P_U];
  for (int e = 0; e < C->ne; e++) {
    const wg_nl *el = &C->eff[e];
    if (wg_nl_nsw(el) == 0) continue;
    double u = 0.0, v = 0.0;
    for (int j = 0; j < n; j++) {
      u += el->a[j] * x[j];
      v += el->a[j] * x[n + j];
      if (el->d != NULL) u += el->d[j] * x[n + j] / U;
    }
    wg_nl_switching(el, u, v, g + C->swoff[e]);
  }
  return WG_OK;
}

/* out_lin += (X+ - X-) / hh applied: (Ap - Am)/hh x_lin + (Gp - Gm)/hh fs */
static void add_diff(const comp *C, const double *x, double hh, double *out) {
  int nxl = C->nxl, n = C->n;
  for (int j = 0; j < nxl; j++)
    for (int i = 0; i < nxl; i++)
      out[i] += (WG_AT(C->Ap, i, j) - WG_AT(C->Am, i, j)) / hh * x[j];
  for (int j = 0; j < n; j++)
    for (int i = 0; i < nxl; i++)
      out[i] += (WG_AT(C->Gp, i, j) - WG_AT(C->Gm, i, j)) / hh * C->fs[j];
}

static wg_status comp_dfdp(wg_system *s, double t, const double *x, int ip, double *out,
                           wg_err *err) {
  comp *C = s->impl;
  int n = C->n, nxl = C->nxl, nx = C->nx;
  double U = s->p[P_U], rho = s->p[P_RHO], mach = s->p[P_MACH];
  eval_elements(s, x);
  memset(out, 0, sizeof(double) * (size_t)nx);
  double dUdp = 1.0; /* d = q: df/dq = df/dU dU/dq at fixed rho, dU/dq = 1 / (rho U) */
  if (ip == P_Q) {
    if (!(U > 0.0))
      return wg_err_set(err, WG_EARG, "%s: df/dq is not defined at U = 0 (dU/dq is infinite)",
                        s->name);
    dUdp = 1.0 / (rho * U);
  }
  if (ip == P_U || ip == P_Q) {
    for (int j = 0; j < nxl; j++)
      for (int i = 0; i < nxl; i++) out[i] += WG_AT(C->dA, i, j) * x[j];
    for (int j = 0; j < n; j++)
      for (int i = 0; i < nxl; i++) out[i] += WG_AT(C->dG, i, j) * C->fs[j];
    for (int e = 0; e < C->ne; e++) {
      const wg_nl *el = &C->eff[e];
      double dudU = 0.0;
      if (el->d != NULL) {
        for (int j = 0; j < n; j++) dudU += el->d[j] * x[n + j];
        dudU = -dudU / (U * U);
      }
      double dF = C->ev[e].FU + C->ev[e].Fu * dudU;
      const double *g = C->gw + (size_t)e * nxl;
      for (int i = 0; i < nxl; i++) out[i] -= g[i] * dF;
      if (C->zoff[e] >= 0) out[C->zoff[e]] = C->ev[e].Zu * dudU;
    }
    if (dUdp != 1.0)
      for (int i = 0; i < nx; i++) out[i] *= dUdp;
    return WG_OK;
  }
  if (ip == P_RHO || ip == P_MACH) {
    double p0 = ip == P_RHO ? rho : mach;
    double h = cbrt(2.220446049250313e-16) * fmax(fabs(p0), 1.0);
    if (ip == P_RHO && p0 - h <= 0.0) h = 0.5 * p0;
    wg_status st;
    if (ip == P_RHO) {
      if ((st = eval_ag(C, U, rho + h, mach, C->Ap, C->Gp, err)) != WG_OK ||
          (st = eval_ag(C, U, rho - h, mach, C->Am, C->Gm, err)) != WG_OK)
        return st;
    } else {
      if ((st = eval_ag(C, U, rho, mach + h, C->Ap, C->Gp, err)) != WG_OK ||
          (st = eval_ag(C, U, rho, mach - h, C->Am, C->Gm, err)) != WG_OK)
        return st;
    }
    add_diff(C, x, 2.0 * h, out);
    if (ip == P_RHO)
      for (int e = 0; e < C->ne; e++) {
        const double *g = C->gw + (size_t)e * nxl;
        for (int i = 0; i < nxl; i++) out[i] -= g[i] * C->ev[e].Frho;
      }
    return WG_OK;
  }
  /* a model field: central differences (new model variants at p +- h) */
  if (ip < C->first_el) return wg_system_dfdp_fd(s, t, x, ip, out, err);
  /* an element coefficient */
  int e = C->pel[ip], c = C->pco[ip];
  const wg_nl *el = &C->eff[e];
  double z = C->zoff[e] >= 0 ? x[C->zoff[e]] : 0.0;
  const int *modes = element_modes(s, e);
  double dF = wg_nl_param_dF(el, c, C->uu[e], C->vv[e], z, modes, U, rho);
  if (C->user[e]->relative && wg_nl_param_scaled(C->user[e], c)) dF *= C->kref[e];
  const double *g = C->gw + (size_t)e * nxl;
  for (int i = 0; i < nxl; i++) out[i] = -g[i] * dF;
  if (C->zoff[e] >= 0) out[C->zoff[e]] = wg_nl_param_dZ(el, c, C->uu[e], C->vv[e], z, modes);
  return WG_OK;
}

/* }====================================================================== */

/* {====================================================================== construction */

/* The element's name, or its kind's when it has none. */
static const char *base_name(const wg_nl *e) {
  return e->name[0] != '\0' ? e->name : wg_nl_kind_name(e->kind);
}

/* {====================================================================== placing elements */

wg_nl *wg_nl_on_model(const wg_nl *t, const wg_model *m, const wg_nl_channel *c, wg_err *err) {
  int n = m->n, k = -1;
  if (c->dof_name != NULL) {
    k = wg_model_coord_index(m, c->dof_name);
    if (k < 0) {
      char list[256];
      size_t used = 0;
      list[0] = '\0';
      for (int j = 0; j < n && used + 1 < sizeof list; j++) {
        int w = snprintf(list + used, sizeof list - used, "%s%s", j > 0 ? ", " : "", m->coord[j]);
        if (w < 0) break;
        used += (size_t)w < sizeof list - used ? (size_t)w : sizeof list - used - 1;
      }
      wg_err_set(err, WG_EARG,
                 "the %s model has no coordinate named '%s' (its coordinates: %s; or give a "
                 "coordinate number)", m->name, c->dof_name, list);
      return NULL;
    }
  } else if (c->has_dof) {
    if (c->dof < 1 || c->dof > n) {
      wg_err_set(err, WG_EARG, "dof = %d, but the model has %d coordinates", c->dof, n);
      return NULL;
    }
    k = c->dof - 1;
  } else if (c->a == NULL) {
    wg_err_set(err, WG_EARG,
               "no channel: give dof (a coordinate name of the %s model or a number 1..%d) or "
               "a (one weight per coordinate)", m->name, n);
    return NULL;
  }
  wg_nl *e = wg_nl_new(t->kind, n, err);
  if (e == NULL) return NULL;
  double *ea = e->a, *ed = e->d, *ew = e->w;
  *e = *t;
  e->n = n;
  e->a = ea, e->d = ed, e->w = ew;
  if (k >= 0) {
    for (int j = 0; j < n; j++) e->a[j] = 0.0;
    e->a[k] = 1.0;
  } else {
    memcpy(e->a, c->a, sizeof(double) * (size_t)n);
  }
  if ((c->d != NULL && wg_nl_set_d(e, c->d, err) != WG_OK) ||
      (c->w != NULL && wg_nl_set_w(e, c->w, err) != WG_OK)) {
    wg_nl_free(e);
    return NULL;
  }
  return e;
}

/* }====================================================================== */

wg_system *wg_system_model(const wg_model *m, int ne, const wg_nl *const *e, double U,
                           double rho, double mach, wg_err *err) {
  if (m->A == NULL || m->G == NULL || m->nx <= 0) {
    wg_err_set(err, WG_EUNSUPPORTED,
               "the %s model has no time-domain state-space form (A and G), which a nonlinear "
               "system needs; use aerodynamics with a state-space form (Wagner lags, "
               "quasi-steady or an RFA model)", m->name);
    return NULL;
  }
  if (ne < 0 || (ne > 0 && e == NULL)) {
    wg_err_set(err, WG_EARG, "bad element list (%d elements)", ne);
    return NULL;
  }
  int n = m->n, nxl = m->nx, nz = 0, nsw = 0;
  for (int i = 0; i < ne; i++) {
    if (e[i] == NULL) {
      wg_err_set(err, WG_EARG, "element %d is missing", i + 1);
      return NULL;
    }
    if (e[i]->n != n) {
      wg_err_set(err, WG_EDIM, "element %d ('%s') is for %d coordinates but the %s model has %d",
                 i + 1, e[i]->name, e[i]->n, m->name, n);
      return NULL;
    }
    if (wg_nl_check(e[i], err) != WG_OK) return NULL;
    nz += wg_nl_nz(e[i]);
    nsw += wg_nl_nsw(e[i]);
  }
  int nx = nxl + nz;
  wg_system *s = wg_system_new(nx, m->name, err);
  if (s == NULL) return NULL;
  comp *C = calloc(1, sizeof *C);
  if (C == NULL) goto nomem;
  s->impl = C;
  s->free_impl = comp_free;
  C->m = m;
  C->n = n, C->nxl = nxl, C->nx = nx, C->ne = ne, C->nsw = nsw;
  size_t ne1 = (size_t)(ne > 0 ? ne : 1);
  C->user = calloc(ne1, sizeof *C->user);
  C->eff = calloc(ne1, sizeof *C->eff);
  C->kref = calloc(ne1, sizeof *C->kref);
  C->zoff = calloc(ne1, sizeof *C->zoff);
  C->swoff = calloc(ne1, sizeof *C->swoff);
  C->gw = calloc(ne1 * (size_t)nxl, sizeof *C->gw);
  C->uu = calloc(ne1, sizeof *C->uu);
  C->vv = calloc(ne1, sizeof *C->vv);
  C->ev = calloc(ne1, sizeof *C->ev);
  C->fs = calloc((size_t)n, sizeof *C->fs);
  C->Alin = calloc((size_t)nx * (size_t)nx, sizeof *C->Alin);
  C->mode = calloc((size_t)(nsw > 0 ? nsw : 1), sizeof *C->mode);
  if (!C->user || !C->eff || !C->kref || !C->zoff || !C->swoff || !C->gw || !C->uu || !C->vv ||
      !C->ev || !C->fs || !C->Alin || !C->mode)
    goto nomem;
  if ((C->A = wg_mat_new(nxl, nxl, WG_REAL, err)) == NULL ||
      (C->dA = wg_mat_new(nxl, nxl, WG_REAL, err)) == NULL ||
      (C->Ap = wg_mat_new(nxl, nxl, WG_REAL, err)) == NULL ||
      (C->Am = wg_mat_new(nxl, nxl, WG_REAL, err)) == NULL ||
      (C->G = wg_mat_new(nxl, n, WG_REAL, err)) == NULL ||
      (C->dG = wg_mat_new(nxl, n, WG_REAL, err)) == NULL ||
      (C->Gp = wg_mat_new(nxl, n, WG_REAL, err)) == NULL ||
      (C->Gm = wg_mat_new(nxl, n, WG_REAL, err)) == NULL)
    goto fail;

  /* the copies, their unique names, states, switching functions and scales */
  int zi = nxl, swi = 0;
  for (int i = 0; i < ne; i++) {
    if ((C->user[i] = wg_nl_copy(e[i], err)) == NULL) goto fail;
    wg_nl *el = C->user[i];
    int dup = 1;
    for (int j = 0; j < i; j++) dup += strcmp(base_name(e[j]), base_name(e[i])) == 0;
    if (el->name[0] == '\0') snprintf(el->name, sizeof el->name, "%s", wg_nl_kind_name(el->kind));
    if (dup > 1) {
      char nm[sizeof el->name + 16];
      int len = snprintf(nm, sizeof nm, "%s#%d", el->name, dup);
      if (len < 0 || (size_t)len >= sizeof el->name) {
        wg_err_set(err, WG_EARG, "element %d: name '%s#%d' is longer than %d characters", i + 1,
                   el->name, dup, (int)sizeof el->name - 1);
        goto fail;
      }
      memcpy(el->name, nm, (size_t)len + 1);
    }
    C->zoff[i] = wg_nl_nz(el) > 0 ? zi : -1;
    zi += wg_nl_nz(el);
    C->swoff[i] = swi;
    swi += wg_nl_nsw(el);
    C->any_d |= el->d != NULL;
    C->kref[i] = 1.0;
    if (el->relative) {
      double k = channel_stiffness(C, el);
      if (!(k > 0.0) || !isfinite(k)) {
        wg_err_set(err, WG_EARG,
                   "element %d ('%s') is relative, but the model's stiffness on its channel, "
                   "a^T K a = %g, is not positive", i + 1, el->name, k);
        goto fail;
      }
      C->kref[i] = k;
    }
    refresh_element(C, i);
  }
  for (int i = 0; i < nsw; i++) C->mode[i] = 1;

  /* parameters */
  wg_system_add_param(s, "U", U);
  wg_system_add_param(s, "rho", rho);
  wg_system_add_param(s, "mach", mach);
  wg_system_add_param(s, "q", 0.5 * rho * U * U);
  /* the model's named fields, then the elements' coefficients */
  if (m->with_field != NULL && m->field_get != NULL)
    for (int i = 0; i < m->nfields; i++) {
      int ip = wg_system_add_param(s, m->field_names[i], m->field_get(m, i));
      if (ip < 0) {
        wg_err_set(err, WG_ERANGE, "the %s model has more named fields (%d) than a system "
                   "takes parameters (%d)", m->name, m->nfields, WG_SYS_MAXP);
        goto fail;
      }
      C->pel[ip] = -1;
      C->pco[ip] = i;
    }
  C->first_el = s->np;
  for (int i = 0; i < ne; i++) {
    const wg_nl *el = C->user[i];
    const char *names[1 + 2 * WG_NL_MAXBP];
    int np = wg_nl_param_names(el, names, (int)(sizeof names / sizeof names[0]));
    for (int c = 0; c < np; c++) {
      if (s->np >= WG_SYS_MAXP) {
        wg_err_set(err, WG_ERANGE,
                   "the system has more than %d parameters (element %d, '%s', brings %d)",
                   WG_SYS_MAXP, i + 1, el->name, np);
        goto fail;
      }
      char pn[WG_SYS_PNAME + 64];
      int len = snprintf(pn, sizeof pn, "%s.%s", el->name, names[c]);
      if (len < 0 || len >= WG_SYS_PNAME) {
        wg_err_set(err, WG_EARG, "parameter name '%s' is longer than %d characters (shorten the "
                   "element's name)", pn, WG_SYS_PNAME - 1);
        goto fail;
      }
      int ip = wg_system_add_param(s, pn, wg_nl_param_get(el, c));
      C->pel[ip] = i;
      C->pco[ip] = c;
    }
  }

  s->n2 = n;
  s->nsw = nsw;
  s->mode = nsw > 0 ? C->mode : NULL;
  s->use_modes = 0;
  s->Alin = C->Alin;
  s->f = comp_f;
  s->jac = comp_jac;
  s->dfdp = comp_dfdp;
  s->sw = nsw > 0 ? comp_sw : NULL;
  s->param_changed = comp_param_changed;
  if (refresh_flow(s, err) != WG_OK) goto fail;
  return s;
nomem:
  wg_err_set(err, WG_ENOMEM, "out of memory composing the %s model with %d elements", m->name, ne);
fail:
  wg_system_free(s);
  return NULL;
}

wg_nl *wg_system_model_element(wg_system *s, int i) {
  if (s == NULL || s->free_impl != comp_free || s->impl == NULL) return NULL;
  comp *C = s->impl;
  return i >= 0 && i < C->ne ? C->user[i] : NULL;
}

/* }====================================================================== */
