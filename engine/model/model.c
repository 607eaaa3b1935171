/* The linear aeroelastic model shell. See wagner/model.h. */
#include "wagner/model.h"

#include <stdio.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

wg_model *wg_model_new(int n, const char *name, wg_err *err) {
  if (n < 1) {
    wg_err_set(err, WG_EARG, "a model needs at least one coordinate, got %d", n);
    return NULL;
  }
  wg_model *m = calloc(1, sizeof *m);
  if (m == NULL) {
    wg_err_set(err, WG_ENOMEM, "out of memory creating a %d-coordinate model", n);
    return NULL;
  }
  m->n = n;
  snprintf(m->name, sizeof m->name, "%s", name != NULL ? name : "model");
  m->M = wg_mat_new(n, n, WG_REAL, err);
  m->B = m->M ? wg_mat_new(n, n, WG_REAL, err) : NULL;
  m->K = m->B ? wg_mat_new(n, n, WG_REAL, err) : NULL;
  if (m->K == NULL) {
    wg_model_free(m);
    return NULL;
  }
  m->coord = calloc((size_t)n, sizeof *m->coord);
  if (m->coord == NULL) {
    wg_err_set(err, WG_ENOMEM, "out of memory naming a %d-coordinate model", n);
    wg_model_free(m);
    return NULL;
  }
  for (int i = 0; i < n; i++) snprintf(m->coord[i], WG_MODEL_NAMELEN, "q%d", i + 1);
  m->bref = 1.0;
  return m;
}

/* state names 0 .. 2n-1 from the coordinate names; lag states from 2n on */
static void name_states(wg_model *m, int from_lag) {
  if (m->state == NULL) return;
  int n = m->n;
  for (int i = 0; i < n; i++) {
    snprintf(m->state[i], WG_MODEL_NAMELEN, "%s", m->coord[i]);
    /* a name of WG_MODEL_NAMELEN - 4 bytes or more loses the end of its "_dot" */
    int w = snprintf(m->state[n + i], WG_MODEL_NAMELEN, "%s_dot", m->coord[i]);
    (void)w;
  }
  if (from_lag)
    for (int j = 2 * n; j < m->nx; j++) snprintf(m->state[j], WG_MODEL_NAMELEN, "aero%d", j - 2 * n + 1);
}

wg_status wg_model_set_coord_name(wg_model *m, int i, const char *name, wg_err *err) {
  if (i < 0 || i >= m->n)
    return wg_err_set(err, WG_EARG, "the %s model has %d coordinates, cannot name number %d",
                      m->name, m->n, i + 1);
  size_t len = name != NULL ? strlen(name) : 0;
  if (len == 0 || len >= WG_MODEL_NAMELEN)
    return wg_err_set(err, WG_EARG,
                      "coordinate %d of the %s model: a name needs 1 to %d characters, got %zu",
                      i + 1, m->name, WG_MODEL_NAMELEN - 1, len);
  memcpy(m->coord[i], name, len + 1);
  name_states(m, 0);
  return WG_OK;
}

wg_status wg_model_set_nx(wg_model *m, int nx, wg_err *err) {
  if (nx != 0 && nx < 2 * m->n)
    return wg_err_set(err, WG_EARG,
                      "a time-domain form of the %d-coordinate %s model needs at least %d states, "
                      "got %d", m->n, m->name, 2 * m->n, nx);
  free(m->state);
  m->state = NULL;
  m->nx = 0;
  if (nx == 0) return WG_OK;
  m->state = calloc((size_t)nx, sizeof *m->state);
  if (m->state == NULL)
    return wg_err_set(err, WG_ENOMEM, "out of memory naming the %d states of the %s model", nx,
                      m->name);
  m->nx = nx;
  name_states(m, 1);
  return WG_OK;
}

int wg_model_coord_index(const wg_model *m, const char *name) {
  if (m == NULL || name == NULL) return -1;
  for (int i = 0; i < m->n; i++)
    if (strcmp(m->coord[i], name) == 0) return i;
  return -1;
}

wg_status wg_model_copy_coord_names(wg_model *dst, const wg_model *src, wg_err *err) {
  if (dst->n != src->n)
    return wg_err_set(err, WG_EDIM, "cannot copy the names of %d coordinates to %d", src->n,
                      dst->n);
  memcpy(dst->coord, src->coord, (size_t)dst->n * sizeof *dst->coord);
  name_states(dst, 0);
  return WG_OK;
}

void wg_model_free(wg_model *m) {
  if (m == NULL) return;
  wg_mat_free(m->M);
  wg_mat_free(m->B);
  wg_mat_free(m->K);
  wg_control_free(m->ctl);
  free(m->coord);
  free(m->state);
  if (m->free_impl != NULL && m->impl != NULL) m->free_impl(m->impl);
  free(m);
}

wg_status wg_model_set_control(wg_model *m, wg_control *c, wg_err *err) {
  if (c != NULL && c->n != m->n) {
    int cn = c->n;
    wg_control_free(c);
    return wg_err_set(err, WG_EDIM,
                      "the control description has %d coordinates, the %s model %d", cn,
                      m->name, m->n);
  }
  wg_control_free(m->ctl);
  m->ctl = c;
  return WG_OK;
}

double wg_model_rho(const wg_model *m) {
  return m != NULL && m->rho > 0.0 ? m->rho : WG_RHO_SEA_LEVEL;
}

const wg_control *wg_model_control(const wg_model *m) { return m != NULL ? m->ctl : NULL; }

wg_status wg_model_q(const wg_model *m, double k, double mach, wg_mat *Q, wg_err *err) {
  if (m->Q == NULL)
    return wg_err_set(err, WG_EUNSUPPORTED, "the %s model has no frequency-domain aerodynamics",
                      m->name);
  if (Q->m != m->n || Q->n != m->n || Q->kind != WG_COMPLEX)
    return wg_err_set(err, WG_EDIM, "Q must be %dx%d complex, got %dx%d", m->n, m->n, Q->m, Q->n);
  if (!(k >= 0.0) || !isfinite(k))
    return wg_err_set(err, WG_EARG, "reduced frequency must be finite and >= 0, got %g", k);
  return m->Q(m, k, mach, Q, err);
}

wg_status wg_model_a(const wg_model *m, double V, double rho, double mach, wg_mat *A,
                     wg_err *err) {
  if (m->A == NULL || m->nx <= 0)
    return wg_err_set(err, WG_EUNSUPPORTED, "the %s model has no time-domain state-space form",
                      m->name);
  if (A->m != m->nx || A->n != m->nx || A->kind != WG_REAL)
    return wg_err_set(err, WG_EDIM, "A must be %dx%d real, got %dx%d", m->nx, m->nx, A->m, A->n);
  if (!(V >= 0.0) || !isfinite(V))
    return wg_err_set(err, WG_EARG, "speed must be finite and >= 0, got %g", V);
  if (!(rho > 0.0) || !isfinite(rho))
    return wg_err_set(err, WG_EARG, "density must be finite and > 0, got %g", rho);
  return m->A(m, V, rho, mach, A, err);
}

wg_status wg_model_g(const wg_model *m, double V, double rho, double mach, wg_mat *G,
                     wg_err *err) {
  if (m->G == NULL || m->A == NULL || m->nx <= 0)
    return wg_err_set(err, WG_EUNSUPPORTED,
                      "the %s model has no time-domain state-space form (no force input "
                      "matrix G)", m->name);
  if (G->m != m->nx || G->n != m->n || G->kind != WG_REAL)
    return wg_err_set(err, WG_EDIM, "G must be %dx%d real, got %dx%d%s", m->nx, m->n, G->m, G->n,
                      G->kind == WG_COMPLEX ? " complex" : "");
  if (!(V >= 0.0) || !isfinite(V))
    return wg_err_set(err, WG_EARG, "speed must be finite and >= 0, got %g", V);
  if (!(rho > 0.0) || !isfinite(rho))
    return wg_err_set(err, WG_EARG, "density must be finite and > 0, got %g", rho);
  return m->G(m, V, rho, mach, G, err);
}

wg_status wg_model_solve_rows(const wg_mat *Mt, const wg_mat *R, wg_mat *X, wg_mat *out, int row0,
                              double sign, wg_err *err) {
  wg_status st = wg_la_solve(X, Mt, R, err);
  if (st != WG_OK) return st;
  for (int j = 0; j < R->n; j++)
    for (int i = 0; i < R->m; i++) WG_AT(out, row0 + i, j) = sign * WG_AT(X, i, j);
  return WG_OK;
}

void wg_model_clear_ss(wg_mat *out, int n, int identity) {
  memset(out->data, 0, sizeof(double) * (size_t)out->m * (size_t)out->n);
  if (identity)
    for (int i = 0; i < n; i++) WG_AT(out, i, n + i) = 1.0;
}
