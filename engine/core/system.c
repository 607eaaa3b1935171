/* The first-order system shell and its generic services. See wagner/system.h. */
#include "wagner/system.h"

#include "wagner/deriv.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

wg_system *wg_system_new(int nx, const char *name, wg_err *err) {
  if (nx < 1) {
    wg_err_set(err, WG_EARG, "a system needs at least one state, got %d", nx);
    return NULL;
  }
  wg_system *s = calloc(1, sizeof *s);
  double *w = calloc((size_t)8 * (size_t)nx, sizeof *w);
  if (s == NULL || w == NULL) {
    free(s);
    free(w);
    wg_err_set(err, WG_ENOMEM, "out of memory creating a %d-state system", nx);
    return NULL;
  }
  s->nx = nx;
  s->work = w;
  snprintf(s->name, sizeof s->name, "%s", name != NULL ? name : "system");
  return s;
}

void wg_system_free(wg_system *s) {
  if (s == NULL) return;
  if (s->free_impl != NULL && s->impl != NULL) s->free_impl(s->impl);
  free(s->work);
  free(s->dwork);
  free(s);
}

wg_status wg_system_f(wg_system *s, double t, const double *x, double *dx, wg_err *err) {
  s->nfev++;
  wg_status st = s->f(s, t, x, dx, err);
  if (st != WG_OK) return st;
  for (int i = 0; i < s->nx; i++)
    if (!isfinite(dx[i]))
      return wg_err_set(err, WG_ENONFINITE,
                        "the vector field of %s is not finite at t = %.10g (component %d = %g)",
                        s->name, t, i + 1, dx[i]);
  return WG_OK;
}

wg_status wg_system_jac_fd(wg_system *s, double t, const double *x, double *J, wg_err *err) {
  return wg_deriv_jac_fd(s, t, x, NULL, J, err);
}

wg_status wg_system_jac(wg_system *s, double t, const double *x, double *J, wg_err *err) {
  s->njev++;
  if (s->jac == NULL) return wg_system_jac_fd(s, t, x, J, err);
  wg_status st = s->jac(s, t, x, J, err);
  if (st != WG_OK) return st;
  size_t nn = (size_t)s->nx * (size_t)s->nx;
  for (size_t k = 0; k < nn; k++)
    if (!isfinite(J[k]))
      return wg_err_set(err, WG_ENONFINITE,
                        "the Jacobian of %s is not finite at t = %.10g (entry %zu,%zu = %g)",
                        s->name, t, k % (size_t)s->nx + 1, k / (size_t)s->nx + 1, J[k]);
  return WG_OK;
}

wg_status wg_system_dfdp(wg_system *s, double t, const double *x, int ip, double *out,
                         wg_err *err) {
  if (ip < 0 || ip >= s->np)
    return wg_err_set(err, WG_ERANGE, "%s has %d parameters, asked for number %d", s->name,
                      s->np, ip + 1);
  if (s->dfdp != NULL) return s->dfdp(s, t, x, ip, out, err);
  return wg_system_dfdp_fd(s, t, x, ip, out, err);
}

wg_status wg_system_dfdp_fd(wg_system *s, double t, const double *x, int ip, double *out,
                            wg_err *err) {
  if (ip < 0 || ip >= s->np)
    return wg_err_set(err, WG_ERANGE, "%s has %d parameters, asked for number %d", s->name,
                      s->np, ip + 1);
  int nx = s->nx;
  double *f1 = s->work + 2 * nx, p0 = s->p[ip];
  double h = cbrt(2.220446049250313e-16) * fmax(fabs(p0), 1.0);
  /* central differences; at the edge of a parameter's valid range (a damping ratio of 0, say)
   * one-sided ones, on the side the system accepts */
  wg_err e2;
  int plus = wg_system_set_param(s, ip, p0 + h, &e2) == WG_OK;
  wg_status st = plus ? wg_system_f(s, t, x, out, err) : WG_OK;
  int minus = 0;
  if (st == WG_OK) {
    minus = wg_system_set_param(s, ip, p0 - h, plus ? &e2 : err) == WG_OK;
    if (minus) st = wg_system_f(s, t, x, f1, err);
    else if (!plus) st = err->status != WG_OK ? err->status : WG_EARG;
  }
  double hp = plus ? h : 0.0, hm = minus ? h : 0.0;
  if (st == WG_OK && (!plus || !minus)) { /* the missing side is the point itself */
    if ((st = wg_system_set_param(s, ip, p0, err)) == WG_OK)
      st = wg_system_f(s, t, x, plus ? f1 : out, err);
  }
  wg_status st2 = wg_system_set_param(s, ip, p0, &e2);
  if (st != WG_OK) return st;
  if (st2 != WG_OK) return wg_err_set(err, st2, "%s", e2.msg);
  for (int i = 0; i < nx; i++) out[i] = (out[i] - f1[i]) / (hp + hm);
  return WG_OK;
}

wg_status wg_system_sw(wg_system *s, double t, const double *x, double *g, wg_err *err) {
  if (s->nsw <= 0 || s->sw == NULL) return WG_OK;
  return s->sw(s, t, x, g, err);
}

wg_status wg_system_sync_modes(wg_system *s, double t, const double *x, wg_err *err) {
  if (s->nsw <= 0 || s->sw == NULL || s->mode == NULL) return WG_OK;
  /* the scratch f1 slot is free here; nsw may exceed nx, so evaluate one by one if needed */
  double gbuf[64], *g = s->nsw <= 64 ? gbuf : NULL;
  if (g == NULL) {
    g = malloc((size_t)s->nsw * sizeof *g);
    if (g == NULL) return wg_err_set(err, WG_ENOMEM, "out of memory syncing modes of %s", s->name);
  }
  wg_status st = s->sw(s, t, x, g, err);
  if (st == WG_OK)
    for (int i = 0; i < s->nsw; i++) s->mode[i] = g[i] >= 0.0 ? 1 : -1;
  if (g != gbuf) free(g);
  return st;
}

int wg_system_param_index(const wg_system *s, const char *name) {
  for (int i = 0; i < s->np; i++)
    if (strcmp(s->pname[i], name) == 0) return i;
  return -1;
}

wg_status wg_system_set_param(wg_system *s, int ip, double v, wg_err *err) {
  if (ip < 0 || ip >= s->np)
    return wg_err_set(err, WG_ERANGE, "%s has %d parameters, asked for number %d", s->name,
                      s->np, ip + 1);
  if (!isfinite(v))
    return wg_err_set(err, WG_EARG, "parameter %s of %s must be finite, got %g", s->pname[ip],
                      s->name, v);
  double old = s->p[ip];
  s->p[ip] = v;
  if (s->param_changed != NULL) {
    wg_status st = s->param_changed(s, ip, err);
    if (st != WG_OK) {
      wg_err e2;
      s->p[ip] = old;
      s->param_changed(s, ip, &e2);
      return st;
    }
  }
  return WG_OK;
}

wg_status wg_system_restore_param(wg_system *s, int ip, double v, wg_status st, wg_err *err) {
  wg_err e2;
  wg_status st2 = wg_system_set_param(s, ip, v, st == WG_OK ? err : &e2);
  return st != WG_OK ? st : st2;
}

int wg_system_add_param(wg_system *s, const char *name, double value) {
  if (s->np >= WG_SYS_MAXP) return -1;
  snprintf(s->pname[s->np], WG_SYS_PNAME, "%s", name);
  s->p[s->np] = value;
  return s->np++;
}
