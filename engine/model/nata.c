/* The NATA pitch-plunge apparatus, linearised, with quasi-steady aerodynamics on the effective
 * angle of attack. See wagner/nata.h and docs/methods/bact_nata.md. */
#include "wagner/nata.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

void wg_nata_defaults(wg_nata_params *p) {
  memset(p, 0, sizeof *p);
  /* Abdelkefi & Ghommem 2013, Table 1 (Abdelkefi & Ghommem 2013) */
  p->b = 0.135;
  p->a = -0.6847;
  p->m_W = 2.049;
  p->m_T = 12.387;
  p->x_alpha = 0.331;
  p->c_h = 27.43;
  p->c_alpha = 0.036;
  p->k_h = 2844.4;
  p->k_alpha = 6.833;
  /* Not in the seed's copy: Strganac, Ko & Thompson (2000) as tabulated by Ghommem, Nayfeh &
   * Hajj (2010); see models/nata.lua */
  p->I_cg = 0.0517;
  p->c_l_alpha = 6.28;
  p->span = 1.0;
  wg_nata_derive(p, 1, 1);
}

void wg_nata_derive(wg_nata_params *p, int derive_I_alpha, int derive_c_m_alpha) {
  if (derive_I_alpha) p->I_alpha = p->I_cg + p->m_W * p->x_alpha * p->x_alpha * p->b * p->b;
  if (derive_c_m_alpha) p->c_m_alpha = (0.5 + p->a) * p->c_l_alpha;
}

typedef struct nata_data {
  wg_nata_params p;
  double A0[4], A1[4]; /* row-major: (-L, M) / (rho U^2 s) per eta and per eta'/U */
} nata_data;

static void nata_free(void *impl) { free(impl); }

const wg_nata_params *wg_nata_params_of(const wg_model *m) {
  if (m == NULL || m->free_impl != nata_free || m->impl == NULL) return NULL;
  return &((const nata_data *)m->impl)->p;
}

static wg_status nata_q(const wg_model *m, double k, double mach, wg_mat *Q, wg_err *err) {
  (void)mach, (void)err;
  const nata_data *d = m->impl;
  double s2 = 2.0 * d->p.span;
  double complex p = CMPLX(0.0, k / m->bref);
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++)
      WG_CAT(Q, i, j) = s2 * (d->A0[2 * i + j] + p * d->A1[2 * i + j]);
  return WG_OK;
}

static wg_status nata_a(const wg_model *m, double U, double rho, double mach, wg_mat *A,
                        wg_err *err) {
  (void)mach;
  const nata_data *d = m->impl;
  double s = d->p.span, rhs[8], x[8];
  wg_mat R, X;
  wg_mat_init(&R, 2, 4, WG_REAL, rhs);
  wg_mat_init(&X, 2, 4, WG_REAL, x);
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) {
      WG_AT(&R, i, j) = WG_AT(m->K, i, j) - rho * U * U * s * d->A0[2 * i + j];
      WG_AT(&R, i, 2 + j) = WG_AT(m->B, i, j) - rho * U * s * d->A1[2 * i + j];
    }
  wg_model_clear_ss(A, 2, 1);
  return wg_model_solve_rows(m->M, &R, &X, A, 2, -1.0, err);
}

/* The force input matrix: the aerodynamics has no apparent mass, so G = [0; M^-1]. */
static wg_status nata_g(const wg_model *m, double U, double rho, double mach, wg_mat *G,
                        wg_err *err) {
  (void)U, (void)rho, (void)mach;
  double id[4] = {1.0, 0.0, 0.0, 1.0}, y[4];
  wg_mat Im, Y;
  wg_mat_init(&Im, 2, 2, WG_REAL, id);
  wg_mat_init(&Y, 2, 2, WG_REAL, y);
  wg_model_clear_ss(G, 2, 0);
  return wg_model_solve_rows(m->M, &Im, &Y, G, 2, 1.0, err);
}

/* {====================================================================== named fields */

#define NF(x) offsetof(wg_nata_params, x)
static const char *const nata_field_names[] = {
    "b", "a", "m_W", "m_T", "x_alpha", "I_alpha", "c_h", "c_alpha", "k_h", "k_alpha",
    "c_l_alpha", "c_m_alpha", "span", NULL};
static const size_t nata_field_off[] = {NF(b),       NF(a),       NF(m_W),   NF(m_T),
                                        NF(x_alpha), NF(I_alpha), NF(c_h),   NF(c_alpha),
                                        NF(k_h),     NF(k_alpha), NF(c_l_alpha),
                                        NF(c_m_alpha), NF(span)};
#undef NF

static double nata_field_get(const wg_model *m, int i) {
  const nata_data *d = m->impl;
  return *(const double *)((const char *)&d->p + nata_field_off[i]);
}

static wg_model *nata_with_field(const wg_model *m, int i, double v, wg_err *err) {
  const nata_data *d = m->impl;
  wg_nata_params p = d->p;
  *(double *)((char *)&p + nata_field_off[i]) = v;
  return wg_nata_new(&p, err);
}

/* }====================================================================== */

wg_model *wg_nata_new(const wg_nata_params *p, wg_err *err) {
  struct { const char *name; double v; int pos; } chk[] = {
      {"b", p->b, 1},         {"a", p->a, 0},
      {"m_W", p->m_W, 1},     {"m_T", p->m_T, 1},
      {"x_alpha", p->x_alpha, 0}, {"I_alpha", p->I_alpha, 1},
      {"c_h", p->c_h, 2},     {"c_alpha", p->c_alpha, 2},
      {"k_h", p->k_h, 1},     {"k_alpha", p->k_alpha, 1},
      {"c_l_alpha", p->c_l_alpha, 0}, {"c_m_alpha", p->c_m_alpha, 0},
      {"span", p->span, 1}};
  for (size_t i = 0; i < sizeof chk / sizeof chk[0]; i++) {
    double v = chk[i].v;
    if (!isfinite(v)) {
      wg_err_set(err, WG_EARG, "%s must be finite, got %g", chk[i].name, v);
      return NULL;
    }
    if ((chk[i].pos == 1 && !(v > 0.0)) || (chk[i].pos == 2 && !(v >= 0.0))) {
      wg_err_set(err, WG_EARG, "%s must be %s 0, got %g", chk[i].name,
                 chk[i].pos == 1 ? ">" : ">=", v);
      return NULL;
    }
  }
  double sx = p->m_W * p->x_alpha * p->b;
  double det = p->m_T * p->I_alpha - sx * sx;
  if (!(det > 0.0)) {
    wg_err_set(err, WG_EARG,
               "the mass matrix is not positive definite: m_T I_alpha - (m_W x_alpha b)^2 = %g "
               "kg^2 m^2 (m_T = %g kg, I_alpha = %g kg m^2, m_W x_alpha b = %g kg m)",
               det, p->m_T, p->I_alpha, sx);
    return NULL;
  }

  wg_model *m = wg_model_new(2, "nata", err);
  if (m == NULL) return NULL;
  nata_data *d = malloc(sizeof *d);
  if (d == NULL) {
    wg_err_set(err, WG_ENOMEM, "out of memory creating the nata model");
    wg_model_free(m);
    return NULL;
  }
  d->p = *p;
  double b = p->b, e = (0.5 - p->a) * b; /* elastic axis to three-quarter chord */
  d->A0[0] = 0.0;
  d->A0[1] = -b * p->c_l_alpha;
  d->A0[2] = 0.0;
  d->A0[3] = b * b * p->c_m_alpha;
  d->A1[0] = -b * p->c_l_alpha;
  d->A1[1] = -b * p->c_l_alpha * e;
  d->A1[2] = b * b * p->c_m_alpha;
  d->A1[3] = b * b * p->c_m_alpha * e;
  m->impl = d;
  m->free_impl = nata_free;

  WG_AT(m->M, 0, 0) = p->m_T;
  WG_AT(m->M, 0, 1) = sx;
  WG_AT(m->M, 1, 0) = sx;
  WG_AT(m->M, 1, 1) = p->I_alpha;
  WG_AT(m->B, 0, 0) = p->c_h;
  WG_AT(m->B, 1, 1) = p->c_alpha;
  WG_AT(m->K, 0, 0) = p->k_h;
  WG_AT(m->K, 1, 1) = p->k_alpha;
  m->g = 0.0;
  m->bref = b;
  m->Q = nata_q;
  wg_model_set_coord_name(m, 0, "h", NULL);
  wg_model_set_coord_name(m, 1, "alpha", NULL);
  if (wg_model_set_nx(m, 4, err) != WG_OK) {
    wg_model_free(m);
    return NULL;
  }
  m->A = nata_a;
  m->G = nata_g;
  m->nfields = 13;
  m->field_names = nata_field_names;
  m->field_get = nata_field_get;
  m->with_field = nata_with_field;
  return m;
}
