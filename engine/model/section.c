/* Typical-section models with quasi-steady, Theodorsen and Wagner aerodynamics. See
 * wagner/section.h for the conventions and docs/methods/sections.md for the derivation.
 *
 * Everything is assembled in the nondimensional ("hatted") coordinates
 *   etahat = S eta = (h/b, alpha [, beta]),   S = diag(1/b, 1 [, 1]),
 * with forces Fhat = (b F_h, F_alpha [, F_beta]) (virtual work: Fhat . d etahat = F . d eta),
 * and mapped to the dimensional model by X = S Xhat S. Theodorsen's aerodynamic forces are
 *   Fhat = rho b^4 A2 etahat'' + rho V b^3 A1 etahat' + rho V^2 b^2 A0 etahat
 *          + 2 pi rho V^2 b^2 r Gamma,
 * with the circulatory "downwash" w = e.etahat + (b/V) f.etahat' (an angle: the normalwash at
 * the three-quarter chord for plunge and pitch, plus the flap's contribution) and Gamma its
 * lagged value: Gamma = C(k) w for harmonic motion, Gamma = w (quasi-steady), or Wagner's
 * Duhamel integral Gamma = phi(0) w(s) + int_0^s phi'(s - s') w(s') ds' (time domain).
 */
#include "wagner/section.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* {====================================================================== parameters */

void wg_section_defaults(wg_section_params *p) {
  memset(p, 0, sizeof *p);
  p->dofs = WG_SECTION_PITCH_PLUNGE;
  p->aero = WG_SECTION_WAGNER;
  p->mu = NAN;
  p->a = 0.0;
  p->x_alpha = 0.0;
  p->r_alpha = NAN;
  p->omega_ratio = NAN;
  p->zeta_h = 0.0;
  p->zeta_alpha = 0.0;
  p->c = NAN;
  p->x_beta = 0.0;
  p->r_beta = NAN;
  p->omega_beta_ratio = NAN;
  p->zeta_beta = 0.0;
  p->b = 1.0;
  p->omega_alpha = 1.0;
  p->rho = 1.0;
  p->g = 0.0;
  p->wagner = wg_wagner_jones();
}

enum { GT0, GE0, FINITE };

static wg_status check_field(double v, const char *name, const char *what, int rule, wg_err *err) {
  if (isnan(v)) return wg_err_set(err, WG_EARG, "field '%s' (%s) is required", name, what);
  if (!isfinite(v)) return wg_err_set(err, WG_EARG, "field '%s' must be finite, got %g", name, v);
  if (rule == GT0 && !(v > 0.0))
    return wg_err_set(err, WG_EARG, "field '%s' must be > 0, got %g", name, v);
  if (rule == GE0 && !(v >= 0.0))
    return wg_err_set(err, WG_EARG, "field '%s' must be >= 0, got %g", name, v);
  return WG_OK;
}

/* The nondimensional mass matrix Mhat / (m b^2) (row-major n x n into Mn). */
static void mass_nd(const wg_section_params *p, int n, double Mn[3][3]) {
  memset(Mn, 0, 9 * sizeof(double));
  Mn[0][0] = 1.0;
  Mn[0][1] = Mn[1][0] = p->x_alpha;
  Mn[1][1] = p->r_alpha * p->r_alpha;
  if (n == 3) {
    double rb2 = p->r_beta * p->r_beta;
    Mn[0][2] = Mn[2][0] = p->x_beta;
    Mn[1][2] = Mn[2][1] = rb2 + (p->c - p->a) * p->x_beta;
    Mn[2][2] = rb2;
  }
}

wg_status wg_section_check(const wg_section_params *p, wg_err *err) {
  if (p->dofs != WG_SECTION_PITCH_PLUNGE && p->dofs != WG_SECTION_PITCH_PLUNGE_FLAP)
    return wg_err_set(err, WG_EARG, "dofs must be pitch-plunge (2) or pitch-plunge-flap (3), got %d",
                      (int)p->dofs);
  if (p->aero != WG_SECTION_QUASI_STEADY && p->aero != WG_SECTION_THEODORSEN &&
      p->aero != WG_SECTION_WAGNER)
    return wg_err_set(err, WG_EARG, "unknown aerodynamics code %d", (int)p->aero);
  struct { double v; const char *name, *what; int rule; } f[] = {
      {p->mu, "mu", "mass ratio m/(pi rho b^2)", GT0},
      {p->a, "a", "elastic axis, semi-chords aft of mid-chord", FINITE},
      {p->x_alpha, "x_alpha", "centre of mass aft of the elastic axis / b", FINITE},
      {p->r_alpha, "r_alpha", "radius of gyration about the elastic axis / b", GT0},
      {p->omega_ratio, "omega_ratio", "omega_h/omega_alpha", GE0},
      {p->zeta_h, "zeta_h", "plunge damping ratio", GE0},
      {p->zeta_alpha, "zeta_alpha", "pitch damping ratio", GE0},
      {p->b, "b", "semi-chord in m", GT0},
      {p->omega_alpha, "omega_alpha", "pitch frequency in rad/s", GT0},
      {p->rho, "rho", "density in kg/m^3", GT0},
      {p->g, "g", "structural damping", GE0},
  };
  for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
    if (check_field(f[i].v, f[i].name, f[i].what, f[i].rule, err) != WG_OK) return err ? err->status : WG_EARG;
  double ra2 = p->r_alpha * p->r_alpha, xa2 = p->x_alpha * p->x_alpha;
  if (!(ra2 > xa2))
    return wg_err_set(err, WG_ENOTPD,
                      "r_alpha^2 = %g must exceed x_alpha^2 = %g (the mass matrix would not be "
                      "positive definite)", ra2, xa2);
  if (p->dofs == WG_SECTION_PITCH_PLUNGE_FLAP) {
    struct { double v; const char *name, *what; int rule; } g[] = {
        {p->c, "c", "flap hinge, semi-chords aft of mid-chord", FINITE},
        {p->x_beta, "x_beta", "flap centre of mass aft of the hinge / b", FINITE},
        {p->r_beta, "r_beta", "flap radius of gyration about the hinge / b", GT0},
        {p->omega_beta_ratio, "omega_beta_ratio", "omega_beta/omega_alpha", GE0},
        {p->zeta_beta, "zeta_beta", "flap damping ratio", GE0},
    };
    for (size_t i = 0; i < sizeof g / sizeof g[0]; i++)
      if (check_field(g[i].v, g[i].name, g[i].what, g[i].rule, err) != WG_OK) return err ? err->status : WG_EARG;
    if (!(p->c > -1.0 && p->c < 1.0))
      return wg_err_set(err, WG_EARG, "field 'c' (flap hinge) must be in (-1, 1), got %g", p->c);
    double Mn[3][3];
    mass_nd(p, 3, Mn);
    double d3 = Mn[0][0] * (Mn[1][1] * Mn[2][2] - Mn[1][2] * Mn[2][1]) -
                Mn[0][1] * (Mn[1][0] * Mn[2][2] - Mn[1][2] * Mn[2][0]) +
                Mn[0][2] * (Mn[1][0] * Mn[2][1] - Mn[1][1] * Mn[2][0]);
    if (!(d3 > 0.0))
      return wg_err_set(err, WG_ENOTPD,
                        "the mass matrix would not be positive definite: with x_alpha = %g, "
                        "r_alpha = %g, x_beta = %g, r_beta = %g, c - a = %g its determinant / "
                        "(m^3 b^4) is %g", p->x_alpha, p->r_alpha, p->x_beta, p->r_beta,
                        p->c - p->a, d3);
  }
  if (p->aero == WG_SECTION_WAGNER && wg_wagner_check(&p->wagner, err) != WG_OK)
    return WG_EARG;
  return WG_OK;
}

/* }====================================================================== */

/* {====================================================================== aerodynamic matrices */

/* Theodorsen's aerodynamic operators in hatted form (row-major, n <= 3). */
typedef struct aero_ops {
  double A2[3][3], A1[3][3], A0[3][3];
  double r[3], e[3], f[3];
} aero_ops;

static void aero_ops_build(const wg_section_params *p, int n, aero_ops *o) {
  memset(o, 0, sizeof *o);
  double a = p->a;
  double T[15] = {0};
  double c = 1.0; /* no flap */
  if (n == 3) {
    c = p->c;
    wg_aero_tfunctions(c, a, T, NULL); /* c, a were checked */
  }
  /* non-circulatory (apparent mass, centrifugal-type damping and flap stiffness) terms:
   * Theodorsen's L, M_alpha, M_beta with the C(k) terms removed, as forces (-L, M_a, M_b) */
  o->A2[0][0] = -PI;
  o->A2[0][1] = o->A2[1][0] = PI * a;
  o->A2[1][1] = -PI * (0.125 + a * a);
  o->A1[0][1] = -PI;
  o->A1[1][1] = -PI * (0.5 - a);
  o->r[0] = -1.0;
  o->r[1] = a + 0.5;
  o->e[1] = 1.0;
  o->f[0] = 1.0;
  o->f[1] = 0.5 - a;
  if (n == 3) {
    o->A2[0][2] = o->A2[2][0] = T[1];
    o->A2[1][2] = o->A2[2][1] = T[7] + (c - a) * T[1]; /* = -2 T13 */
    o->A2[2][2] = T[3] / PI;
    o->A1[0][2] = T[4];
    o->A1[1][2] = -(T[1] - T[8] - (c - a) * T[4] + 0.5 * T[11]);
    o->A1[2][1] = 2.0 * T[9] + T[1] - T[4] * (a - 0.5);
    o->A1[2][2] = T[4] * T[11] / (2.0 * PI);
    o->A0[1][2] = -(T[4] + T[10]);
    o->A0[2][2] = -(T[5] - T[4] * T[10]) / PI;
    o->r[2] = -T[12] / (2.0 * PI);
    o->e[2] = T[10] / PI;
    o->f[2] = T[11] / (2.0 * PI);
  }
}

static void qhat_from_ops(const aero_ops *o, int n, double k, double complex Ck, wg_mat *Qh) {
  double complex ik = CMPLX(0.0, k);
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++)
      WG_CAT(Qh, i, j) = -k * k * o->A2[i][j] + ik * o->A1[i][j] + o->A0[i][j] +
                         2.0 * PI * Ck * o->r[i] * (o->e[j] + ik * o->f[j]);
}

static wg_status circulation(const wg_section_params *p, double k, double complex *Ck, wg_err *err) {
  switch (p->aero) {
  case WG_SECTION_QUASI_STEADY: *Ck = 1.0; return WG_OK;
  case WG_SECTION_THEODORSEN: return wg_aero_theodorsen(k, Ck, err);
  case WG_SECTION_WAGNER: *Ck = wg_theodorsen_lag(&p->wagner, k); return WG_OK;
  }
  return wg_err_set(err, WG_EARG, "unknown aerodynamics code %d", (int)p->aero);
}

wg_status wg_section_qhat(const wg_section_params *p, double k, double complex Ck, wg_mat *Qhat,
                          wg_err *err) {
  /* only the geometry enters: dofs, a and (for the flap) c in [-1, 1] */
  if (p->dofs != WG_SECTION_PITCH_PLUNGE && p->dofs != WG_SECTION_PITCH_PLUNGE_FLAP)
    return wg_err_set(err, WG_EARG, "dofs must be pitch-plunge (2) or pitch-plunge-flap (3), got %d",
                      (int)p->dofs);
  if (!isfinite(p->a)) return wg_err_set(err, WG_EARG, "field 'a' must be finite, got %g", p->a);
  int n = (int)p->dofs;
  if (n == 3) {
    double T[15];
    wg_status st = wg_aero_tfunctions(p->c, p->a, T, err);
    if (st != WG_OK) return st;
  }
  if (Qhat->m != n || Qhat->n != n || Qhat->kind != WG_COMPLEX)
    return wg_err_set(err, WG_EDIM, "Qhat must be %dx%d complex, got %dx%d", n, n, Qhat->m,
                      Qhat->n);
  if (!isfinite(k) || k < 0.0)
    return wg_err_set(err, WG_EARG, "reduced frequency k must be finite and >= 0, got %g", k);
  aero_ops o;
  aero_ops_build(p, n, &o);
  qhat_from_ops(&o, n, k, Ck, Qhat);
  return WG_OK;
}

/* }====================================================================== */

/* {====================================================================== the model */

typedef struct section_impl {
  wg_section_params p;
  int n, nl;          /* coordinates; lag states (2n for Wagner, 0 otherwise) */
  aero_ops o;
  double s[3];        /* S = diag(1/b, 1, 1) */
  double Mh[3][3], Bh[3][3], Kh[3][3]; /* structural matrices, hatted */
  int lag_coord[6];   /* lag state p belongs to coordinate lag_coord[p] ... */
  int lag_term[6];    /* ... and to the exponential term lag_term[p] (0: b1, 1: b2) */
  wg_mat *Mt, *R, *X; /* scratch for A(V): total mass, right-hand sides, solution */
} section_impl;

static void section_free(void *q) {
  section_impl *P = q;
  wg_mat_free(P->Mt);
  wg_mat_free(P->R);
  wg_mat_free(P->X);
  free(P);
}

static wg_status check_mach(double mach, wg_err *err) {
  if (mach != 0.0)
    return wg_err_set(err, WG_EUNSUPPORTED,
                      "typical-section aerodynamics are incompressible: Mach must be 0, got %g",
                      mach);
  return WG_OK;
}

static wg_status section_q(const wg_model *m, double k, double mach, wg_mat *Q, wg_err *err) {
  const section_impl *P = m->impl;
  if (check_mach(mach, err) != WG_OK) return WG_EUNSUPPORTED;
  double complex Ck;
  wg_status st = circulation(&P->p, k, &Ck, err);
  if (st != WG_OK) return st;
  qhat_from_ops(&P->o, P->n, k, Ck, Q);
  double b2 = P->p.b * P->p.b;
  for (int j = 0; j < P->n; j++)
    for (int i = 0; i < P->n; i++) WG_CAT(Q, i, j) *= 2.0 * b2 * P->s[i] * P->s[j];
  return WG_OK;
}

static wg_status section_a(const wg_model *m, double V, double rho, double mach, wg_mat *A,
                           wg_err *err) {
  const section_impl *P = m->impl;
  if (check_mach(mach, err) != WG_OK) return WG_EUNSUPPORTED;
  int n = P->n, nl = P->nl, nx = 2 * n + nl;
  double b = P->p.b;
  double rb4 = rho * b * b * b * b, rvb3 = rho * V * b * b * b, rv2b2 = rho * V * V * b * b;
  double phi0 = 1.0, s1 = 0.0;
  double psi[2] = {0.0, 0.0}, eps[2] = {0.0, 0.0};
  if (nl > 0) {
    psi[0] = P->p.wagner.A1, eps[0] = P->p.wagner.b1;
    psi[1] = P->p.wagner.A2, eps[1] = P->p.wagner.b2;
    phi0 = 1.0 - psi[0] - psi[1];
    s1 = psi[0] * eps[0] + psi[1] * eps[1];
  }
  const aero_ops *o = &P->o;
  /* total (hatted) mass, damping and stiffness; R = [-Kt S, -Bt S, D] */
  for (int i = 0; i < n; i++) {
    for (int j = 0; j < n; j++) {
      double mt = P->Mh[i][j] - rb4 * o->A2[i][j];
      double bt = P->Bh[i][j] - rvb3 * (o->A1[i][j] + 2.0 * PI * phi0 * o->r[i] * o->f[j]);
      double kt = P->Kh[i][j] -
                  rv2b2 * (o->A0[i][j] + 2.0 * PI * o->r[i] * (phi0 * o->e[j] + s1 * o->f[j]));
      WG_AT(P->Mt, i, j) = mt;
      WG_AT(P->R, i, j) = -kt * P->s[j];
      WG_AT(P->R, i, n + j) = -bt * P->s[j];
    }
    for (int q = 0; q < nl; q++) {
      int j = P->lag_coord[q], l = P->lag_term[q];
      WG_AT(P->R, i, 2 * n + q) =
          2.0 * PI * rv2b2 * psi[l] * eps[l] * o->r[i] * (o->e[j] - eps[l] * o->f[j]);
    }
  }
  wg_err lerr;
  wg_status st = wg_la_solve(P->X, P->Mt, P->R, &lerr);
  if (st != WG_OK)
    return wg_err_set(err, st, "the total mass matrix (structure + apparent mass) is singular at "
                      "rho = %g kg/m^3 (%s)", rho, lerr.msg);
  memset(A->data, 0, (size_t)nx * (size_t)nx * sizeof(double));
  for (int i = 0; i < n; i++) WG_AT(A, i, n + i) = 1.0;
  for (int j = 0; j < 2 * n + nl; j++)
    for (int i = 0; i < n; i++) WG_AT(A, n + i, j) = WG_AT(P->X, i, j) / P->s[i];
  double vb = V / b;
  for (int q = 0; q < nl; q++) {
    int j = P->lag_coord[q], l = P->lag_term[q];
    WG_AT(A, 2 * n + q, j) = vb * P->s[j];
    WG_AT(A, 2 * n + q, 2 * n + q) = -vb * eps[l];
  }
  return WG_OK;
}

/* The force input matrix of the time-domain form. A dimensional generalized force f on eta is
 * the hatted force fhat = S^-1 f (virtual work: fhat . d etahat = f . d eta), so
 *   Mt etahat'' = ... + S^-1 f,   eta'' = S^-1 etahat'' = ... + S^-1 Mt^-1 S^-1 f,
 * Mt = Mh - rho b^4 A2 the hatted total mass of section_a. G = [0; S^-1 Mt^-1 S^-1; 0]. */
static wg_status section_g(const wg_model *m, double V, double rho, double mach, wg_mat *G,
                           wg_err *err) {
  (void)V;
  const section_impl *P = m->impl;
  if (check_mach(mach, err) != WG_OK) return WG_EUNSUPPORTED;
  int n = P->n;
  double b = P->p.b, rb4 = rho * b * b * b * b;
  double mt[9], r[9], y[9];
  wg_mat Mt, R, Y;
  wg_mat_init(&Mt, n, n, WG_REAL, mt);
  wg_mat_init(&R, n, n, WG_REAL, r);
  wg_mat_init(&Y, n, n, WG_REAL, y);
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      WG_AT(&Mt, i, j) = P->Mh[i][j] - rb4 * P->o.A2[i][j];
      WG_AT(&R, i, j) = i == j ? 1.0 / P->s[j] : 0.0;
    }
  wg_err lerr;
  wg_status st = wg_la_solve(&Y, &Mt, &R, &lerr);
  if (st != WG_OK)
    return wg_err_set(err, st, "the total mass matrix (structure + apparent mass) is singular at "
                      "rho = %g kg/m^3 (%s)", rho, lerr.msg);
  wg_mat_fill(G, 0.0, NULL);
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) WG_AT(G, n + i, j) = WG_AT(&Y, i, j) / P->s[i];
  return WG_OK;
}

/* {====================================================================== named fields */

#define SF(x) offsetof(wg_section_params, x)
static const char *const section_field_names[] = {
    "mu", "a", "x_alpha", "r_alpha", "omega_ratio", "zeta_h", "zeta_alpha",
    "c", "x_beta", "r_beta", "omega_beta_ratio", "zeta_beta", NULL};
static const size_t section_field_off[] = {
    SF(mu), SF(a), SF(x_alpha), SF(r_alpha), SF(omega_ratio), SF(zeta_h), SF(zeta_alpha),
    SF(c), SF(x_beta), SF(r_beta), SF(omega_beta_ratio), SF(zeta_beta)};
#undef SF

static double section_field_get(const wg_model *m, int i) {
  const section_impl *P = m->impl;
  return *(const double *)((const char *)&P->p + section_field_off[i]);
}

static wg_model *section_with_field(const wg_model *m, int i, double v, wg_err *err) {
  const section_impl *P = m->impl;
  wg_section_params p = P->p;
  *(double *)((char *)&p + section_field_off[i]) = v;
  return wg_section_new(&p, err);
}

/* }====================================================================== */

wg_model *wg_section_new(const wg_section_params *p, wg_err *err) {
  if (wg_section_check(p, err) != WG_OK) return NULL;
  int n = (int)p->dofs;
  wg_model *m = wg_model_new(n, n == 2 ? "section2" : "section3", err);
  if (m == NULL) return NULL;
  section_impl *P = calloc(1, sizeof *P);
  if (P == NULL) {
    wg_err_set(err, WG_ENOMEM, "out of memory creating a typical section");
    wg_model_free(m);
    return NULL;
  }
  m->impl = P;
  m->free_impl = section_free;
  P->p = *p;
  P->n = n;
  P->nl = p->aero == WG_SECTION_WAGNER ? 2 * n : 0;
  aero_ops_build(p, n, &P->o);
  P->s[0] = 1.0 / p->b;
  P->s[1] = P->s[2] = 1.0;

  /* structure: m = mu pi rho b^2; hatted matrices carry m b^2 */
  double mass = p->mu * PI * p->rho * p->b * p->b, mb2 = mass * p->b * p->b;
  double wa = p->omega_alpha, wh = p->omega_ratio * wa;
  double Mn[3][3];
  mass_nd(p, n, Mn);
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) P->Mh[i][j] = mb2 * Mn[i][j];
  P->Kh[0][0] = mb2 * wh * wh;
  P->Bh[0][0] = mb2 * 2.0 * p->zeta_h * wh;
  P->Kh[1][1] = mb2 * Mn[1][1] * wa * wa;
  P->Bh[1][1] = mb2 * Mn[1][1] * 2.0 * p->zeta_alpha * wa;
  if (n == 3) {
    double wb = p->omega_beta_ratio * wa;
    P->Kh[2][2] = mb2 * Mn[2][2] * wb * wb;
    P->Bh[2][2] = mb2 * Mn[2][2] * 2.0 * p->zeta_beta * wb;
  }
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      double sij = P->s[i] * P->s[j];
      WG_AT(m->M, i, j) = sij * P->Mh[i][j];
      WG_AT(m->B, i, j) = sij * P->Bh[i][j];
      WG_AT(m->K, i, j) = sij * P->Kh[i][j];
    }

  /* lag states in Lee et al.'s order: pitch (w1, w2), plunge (w3, w4), flap (w5, w6) */
  static const int order[3] = {1, 0, 2};
  for (int q = 0; q < P->nl; q++) {
    P->lag_coord[q] = order[q / 2];
    P->lag_term[q] = q % 2;
  }
  m->g = p->g;
  m->bref = p->b;
  m->rho = p->rho;
  m->Q = section_q;
  static const char *const coord[] = {"h", "alpha", "beta"};
  for (int i = 0; i < n; i++) wg_model_set_coord_name(m, i, coord[i], NULL);
  if (p->aero != WG_SECTION_THEODORSEN) {
    int nx = 2 * n + P->nl;
    if ((P->Mt = wg_mat_new(n, n, WG_REAL, err)) == NULL ||
        (P->R = wg_mat_new(n, nx, WG_REAL, err)) == NULL ||
        (P->X = wg_mat_new(n, nx, WG_REAL, err)) == NULL) {
      wg_model_free(m);
      return NULL;
    }
    if (wg_model_set_nx(m, nx, err) != WG_OK) {
      wg_model_free(m);
      return NULL;
    }
    m->A = section_a;
    m->G = section_g;
  }
  m->nfields = n == 3 ? 12 : 7; /* the flap's fields only for the 3-DOF section */
  m->field_names = section_field_names;
  m->field_get = section_field_get;
  m->with_field = section_with_field;
  return m;
}

/* }====================================================================== */
