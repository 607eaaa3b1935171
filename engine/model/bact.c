/* The BACT plunge-pitch model with quasi-steady stability-derivative aerodynamics. See
 * wagner/bact.h and docs/methods/bact_nata.md. */
#include "wagner/bact.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

void wg_bact_defaults(wg_bact_params *p) {
  /* Looye (1998): K_theta = 3000 ft lbf/rad, S = 3.556 ft^2, c = 1.333 ft,
   * CM_alpha = 1.490. The rest: models/bact.lua, which records where each value comes from. */
  memset(p, 0, sizeof *p);
  p->m = 6.08 * WG_SLUG;
  p->I_theta = 2.80 * WG_SLUG * WG_FT * WG_FT;
  p->s_htheta = 0.0142 * WG_SLUG * WG_FT;
  p->K_h = 2686.0 * WG_LBF / WG_FT;
  p->K_theta = 3000.0 * WG_LBF * WG_FT;
  p->zeta_h = 0.0014;
  p->zeta_theta = 0.001;
  p->S = 3.556 * WG_FT * WG_FT;
  p->c = 1.333 * WG_FT;
  p->l = 0.0;
  p->CL_alpha = 4.584;
  p->CM_alpha = 1.490;
  p->CL_alphadot = 0.0;
  p->CM_alphadot = 0.0;
  p->CL_q = 0.0;
  p->CM_q = 0.0;
  p->CL_delta = 0.63;
  /* about the pitch axis: CM_delta = CMAC_delta + CL_delta l_ac/c with l_ac/c = CM_alpha /
   * CL_alpha, CMAC_delta = -0.0246 (models/bact.lua explains the reconstruction) */
  p->CM_delta = -0.0246 + 0.63 * 1.490 / 4.584;
}

/* The three coefficient matrices of (-L, M)/q at delta = 0 (row-major 2x2). */
typedef struct bact_aero {
  double A0[4], A1[4], A2[4];
} bact_aero;

typedef struct bact_data {
  wg_bact_params p;
  bact_aero a;
} bact_data;

static void bact_coefficients(const wg_bact_params *p, bact_aero *a) {
  double S = p->S, c = p->c, l = p->l;
  /* A0: eta */
  a->A0[0] = 0.0;
  a->A0[1] = -S * p->CL_alpha;
  a->A0[2] = 0.0;
  a->A0[3] = S * c * p->CM_alpha;
  /* A1: eta' / V */
  a->A1[0] = -S * p->CL_alpha;
  a->A1[1] = -S * (l * p->CL_alpha + 0.5 * c * (p->CL_alphadot + p->CL_q));
  a->A1[2] = S * c * p->CM_alpha;
  a->A1[3] = S * c * (l * p->CM_alpha + 0.5 * c * (p->CM_alphadot + p->CM_q));
  /* A2: eta'' / V^2 */
  a->A2[0] = -0.5 * S * c * p->CL_alphadot;
  a->A2[1] = -0.5 * S * c * l * p->CL_alphadot;
  a->A2[2] = 0.5 * S * c * c * p->CM_alphadot;
  a->A2[3] = 0.5 * S * c * c * l * p->CM_alphadot;
}

static const bact_data *bact_of(const wg_model *m) {
  return (const bact_data *)m->impl;
}

const wg_bact_params *wg_bact_params_of(const wg_model *m) {
  if (m == NULL || strcmp(m->name, "bact") != 0) return NULL;
  const bact_data *d = bact_of(m);
  return d != NULL ? &d->p : NULL;
}

static wg_status bact_q(const wg_model *m, double k, double mach, wg_mat *Q, wg_err *err) {
  (void)mach, (void)err;
  const bact_data *d = bact_of(m);
  double complex p = CMPLX(0.0, k / m->bref); /* ik / bref */
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) {
      int r = 2 * i + j;
      WG_CAT(Q, i, j) = d->a.A0[r] + p * d->a.A1[r] + p * p * d->a.A2[r];
    }
  return WG_OK;
}

static wg_status bact_a(const wg_model *m, double V, double rho, double mach, wg_mat *A,
                        wg_err *err) {
  (void)mach;
  const bact_data *d = bact_of(m);
  double mt[4], rhs[8], x[8];
  wg_mat Mt, R, X;
  wg_mat_init(&Mt, 2, 2, WG_REAL, mt);
  wg_mat_init(&R, 2, 4, WG_REAL, rhs);
  wg_mat_init(&X, 2, 4, WG_REAL, x);
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) {
      int r = 2 * i + j;
      WG_AT(&Mt, i, j) = WG_AT(m->M, i, j) - 0.5 * rho * d->a.A2[r];
      WG_AT(&R, i, j) = WG_AT(m->K, i, j) - 0.5 * rho * V * V * d->a.A0[r];
      WG_AT(&R, i, 2 + j) = WG_AT(m->B, i, j) - 0.5 * rho * V * d->a.A1[r];
    }
  wg_model_clear_ss(A, 2, 1);
  return wg_model_solve_rows(&Mt, &R, &X, A, 2, -1.0, err);
}

/* The force input matrix: (Ms - rho/2 A2) eta'' = ... + f, so G = [0; (Ms - rho/2 A2)^-1]. */
static wg_status bact_g(const wg_model *m, double V, double rho, double mach, wg_mat *G,
                        wg_err *err) {
  (void)V, (void)mach;
  const bact_data *d = bact_of(m);
  double mt[4], id[4] = {1.0, 0.0, 0.0, 1.0}, y[4];
  wg_mat Mt, Im, Y;
  wg_mat_init(&Mt, 2, 2, WG_REAL, mt);
  wg_mat_init(&Im, 2, 2, WG_REAL, id);
  wg_mat_init(&Y, 2, 2, WG_REAL, y);
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) WG_AT(&Mt, i, j) = WG_AT(m->M, i, j) - 0.5 * rho * d->a.A2[2 * i + j];
  wg_model_clear_ss(G, 2, 0);
  return wg_model_solve_rows(&Mt, &Im, &Y, G, 2, 1.0, err);
}

static void bact_free_data(void *data) { free(data); }

static wg_status check_param(const char *name, double v, int positive, wg_err *err) {
  if (!isfinite(v)) return wg_err_set(err, WG_EARG, "%s must be finite, got %g", name, v);
  if (positive == 1 && !(v > 0.0))
    return wg_err_set(err, WG_EARG, "%s must be > 0, got %g", name, v);
  if (positive == 2 && !(v >= 0.0))
    return wg_err_set(err, WG_EARG, "%s must be >= 0, got %g", name, v);
  return WG_OK;
}

/* {====================================================================== named fields */

#define BF(x) offsetof(wg_bact_params, x)
static const char *const bact_field_names[] = {
    "m", "I_theta", "s_htheta", "K_h", "K_theta", "zeta_h", "zeta_theta", "S", "c", "l",
    "CL_alpha", "CM_alpha", "CL_alphadot", "CM_alphadot", "CL_q", "CM_q", "CL_delta",
    "CM_delta", NULL};
static const size_t bact_field_off[] = {
    BF(m), BF(I_theta), BF(s_htheta), BF(K_h), BF(K_theta), BF(zeta_h), BF(zeta_theta), BF(S),
    BF(c), BF(l), BF(CL_alpha), BF(CM_alpha), BF(CL_alphadot), BF(CM_alphadot), BF(CL_q),
    BF(CM_q), BF(CL_delta), BF(CM_delta)};
#undef BF

static double bact_field_get(const wg_model *m, int i) {
  return *(const double *)((const char *)&bact_of(m)->p + bact_field_off[i]);
}

static wg_model *bact_with_field(const wg_model *m, int i, double v, wg_err *err) {
  wg_bact_params p = bact_of(m)->p;
  *(double *)((char *)&p + bact_field_off[i]) = v;
  return wg_bact_new(&p, err);
}

/* }====================================================================== */

wg_model *wg_bact_new(const wg_bact_params *p, wg_err *err) {
  struct { const char *name; double v; int pos; } chk[] = {
      {"m", p->m, 1},          {"I_theta", p->I_theta, 1},
      {"s_htheta", p->s_htheta, 0},
      {"K_h", p->K_h, 1},      {"K_theta", p->K_theta, 1},
      {"zeta_h", p->zeta_h, 2}, {"zeta_theta", p->zeta_theta, 2},
      {"S", p->S, 1},          {"c", p->c, 1},
      {"l", p->l, 0},
      {"CL_alpha", p->CL_alpha, 0}, {"CM_alpha", p->CM_alpha, 0},
      {"CL_alphadot", p->CL_alphadot, 0}, {"CM_alphadot", p->CM_alphadot, 0},
      {"CL_q", p->CL_q, 0},    {"CM_q", p->CM_q, 0},
      {"CL_delta", p->CL_delta, 0}, {"CM_delta", p->CM_delta, 0}};
  for (size_t i = 0; i < sizeof chk / sizeof chk[0]; i++)
    if (check_param(chk[i].name, chk[i].v, chk[i].pos, err) != WG_OK) return NULL;
  double det = p->m * p->I_theta - p->s_htheta * p->s_htheta;
  if (!(det > 0.0)) {
    wg_err_set(err, WG_EARG,
               "the mass matrix is not positive definite: m I_theta - s_htheta^2 = %g kg^2 m^2 "
               "(m = %g kg, I_theta = %g kg m^2, s_htheta = %g kg m)",
               det, p->m, p->I_theta, p->s_htheta);
    return NULL;
  }

  wg_model *m = wg_model_new(2, "bact", err);
  if (m == NULL) return NULL;
  bact_data *d = malloc(sizeof *d);
  if (d == NULL) {
    wg_err_set(err, WG_ENOMEM, "out of memory creating the bact model");
    wg_model_free(m);
    return NULL;
  }
  d->p = *p;
  bact_coefficients(p, &d->a);
  m->impl = d;
  m->free_impl = bact_free_data;
  wg_control *c = wg_control_new(2, 1, 2, err);
  if (c == NULL || wg_model_set_control(m, c, err) != WG_OK) {
    wg_model_free(m);
    return NULL;
  }

  /* structure */
  double wh = sqrt(p->K_h / p->m), wt = sqrt(p->K_theta / p->I_theta);
  double dh = 2.0 * p->zeta_h * wh, dt = 2.0 * p->zeta_theta * wt;
  WG_AT(m->M, 0, 0) = p->m;
  WG_AT(m->M, 0, 1) = p->s_htheta;
  WG_AT(m->M, 1, 0) = p->s_htheta;
  WG_AT(m->M, 1, 1) = p->I_theta;
  WG_AT(m->K, 0, 0) = p->K_h;
  WG_AT(m->K, 1, 1) = p->K_theta;
  /* Ds = Ms diag(2 zeta_h omega_h, 2 zeta_theta omega_theta) (Looye's non-conservative forces) */
  for (int i = 0; i < 2; i++) {
    WG_AT(m->B, i, 0) = WG_AT(m->M, i, 0) * dh;
    WG_AT(m->B, i, 1) = WG_AT(m->M, i, 1) * dt;
  }
  m->g = 0.0;
  m->bref = 0.5 * p->c;
  m->Q = bact_q;
  wg_model_set_coord_name(m, 0, "h", NULL);
  wg_model_set_coord_name(m, 1, "theta", NULL);
  if (wg_model_set_nx(m, 4, err) != WG_OK) {
    wg_model_free(m);
    return NULL;
  }
  m->A = bact_a;
  m->G = bact_g;
  m->nfields = 18;
  m->field_names = bact_field_names;
  m->field_get = bact_field_get;
  m->with_field = bact_with_field;

  /* control: input delta; outputs lift (N, up) and pitching moment (N m, about the pitch axis) */
  strcpy(c->input_name[0], "delta");
  strcpy(c->output_name[0], "lift");
  strcpy(c->output_name[1], "moment");
  WG_AT(c->Qc, 0, 0) = -p->S * p->CL_delta;
  WG_AT(c->Qc, 1, 0) = p->S * p->c * p->CM_delta;
  WG_AT(c->Ly, 0, 0) = 0.0;
  WG_AT(c->Ly, 0, 1) = p->S * p->CL_alpha;
  WG_AT(c->Lu, 0, 0) = p->S * p->CL_delta;
  WG_AT(c->Ly, 1, 0) = 0.0;
  WG_AT(c->Ly, 1, 1) = p->S * p->c * p->CM_alpha;
  WG_AT(c->Lu, 1, 0) = p->S * p->c * p->CM_delta;
  return m;
}
