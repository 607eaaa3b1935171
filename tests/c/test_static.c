/* Static aeroelasticity (divergence, control reversal, static response) and the BACT and NATA
 * models, against closed forms computed here by hand -- never against the solvers' own output:
 *
 *  - a 1-DOF torsional section: q_D = K / (S c CM_alpha) (Looye 1998);
 *  - a 2-DOF model with fully coupled K, Q0, Qc, Ly: the roots of det(K - q Q0) (a quadratic,
 *    expanded by hand) and of det(K - q Q0) Lu + q Ly adj(K - q Q0) Qc (another quadratic);
 *  - BACT: q_D = K_theta / (S c CM_alpha), and the reversal closed form in both of its forms
 *    (about the pitch axis, and Looye's with the moment about the aerodynamic centre);
 *  - the Q(ik) and A(V, rho) faces of BACT and NATA describe one system: at an eigenvalue s of
 *    A, det(M s^2 + B s + K - q Q(p)) = 0 with Q's polynomial continued to p = s bref / V;
 *  - every kind of bad input, with its message.
 * Tolerances: the closed forms are evaluated in double precision and the eigenproblems are
 * backward stable, so 1e-10 relative agreement is demanded (the 2x2 and 3x3 pencils here have
 * condition numbers well below 1e4). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wagner/bact.h"
#include "wagner/nata.h"
#include "wagner/static.h"
#include "wg_test.h"

#define REL(b) (1e-10 * fabs(b))
#define WG_PI 3.14159265358979323846

/* ---- a model whose Q(ik) = Q0 (constant): the static part only ---- */

typedef struct const_aero {
  double Q0[9]; /* row-major, n <= 3 */
  int nan;      /* return a NaN in Q */
} const_aero;

static wg_status const_q(const wg_model *m, double k, double mach, wg_mat *Q, wg_err *err) {
  (void)k, (void)mach, (void)err;
  const const_aero *a = m->impl;
  for (int i = 0; i < m->n; i++)
    for (int j = 0; j < m->n; j++) WG_CAT(Q, i, j) = a->Q0[m->n * i + j];
  if (a->nan) WG_CAT(Q, 0, 0) = NAN;
  return WG_OK;
}

static wg_model *const_model(int n, const double *K, const double *Q0, wg_err *err) {
  wg_model *m = wg_model_new(n, "test", err);
  const_aero *a = calloc(1, sizeof *a);
  if (m == NULL || a == NULL) {
    free(a);
    wg_model_free(m);
    return NULL;
  }
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      WG_AT(m->K, i, j) = K[n * i + j];
      WG_AT(m->M, i, j) = i == j;
      a->Q0[n * i + j] = Q0[n * i + j];
    }
  m->impl = a;
  m->free_impl = free;
  m->Q = const_q;
  return m;
}

/* result storage for an n-coordinate model */
typedef struct store {
  double q[3];
  wg_mat *shapes;
  wg_static_result r;
} store;

static void store_init(store *s, int n) {
  memset(s, 0, sizeof *s);
  s->shapes = wg_mat_new(n, n, WG_REAL, NULL);
  s->r.q = s->q;
  s->r.shapes = s->shapes;
}

static void test_torsion(void) {
  /* Looye's torsional divergence with the seed's BACT numbers, in US units (the solver does
   * not care): K = 3000 ft lbf/rad, S = 3.556 ft^2, c = 1.333 ft, CM_alpha = 1.490 */
  double K = 3000, S = 3.556, c = 1.333, cma = 1.490;
  double Q0 = S * c * cma;
  wg_err err;
  wg_model *m = const_model(1, &K, &Q0, &err);
  store s;
  store_init(&s, 1);
  WG_CHECK_STATUS(wg_static_divergence(m, 0.0, &s.r, &err), WG_OK);
  WG_CHECK_INT(s.r.ncand, 1);
  WG_CHECK_NEAR(s.q[0], K / (S * c * cma), REL(K / (S * c * cma)));
  WG_CHECK_NEAR(s.q[0], 424.8, 0.05); /* the seed's 424.8 psf, printed to 4 figures */
  WG_CHECK_NEAR(WG_AT(s.shapes, 0, 0), 1.0, 0.0);
  wg_model_free(m);

  /* elastic axis ahead of the aerodynamic centre: no divergence (one negative eigenvalue) */
  Q0 = -Q0;
  m = const_model(1, &K, &Q0, &err);
  WG_CHECK_STATUS(wg_static_divergence(m, 0.0, &s.r, &err), WG_OK);
  WG_CHECK_INT(s.r.ncand, 0);
  WG_CHECK_INT(s.r.nnegative, 1);
  WG_CHECK_NEAR(s.r.qneg, -K / (S * c * cma), REL(K / (S * c * cma)));
  wg_model_free(m);
  wg_mat_free(s.shapes);
}

/* A fully coupled 2-DOF model with a control input: every matrix entry nonzero. */
static const double K2[4] = {5.0, -1.0, -1.0, 3.0};
static const double Q2[4] = {0.4, 1.1, 0.2, 0.9};
static const double Qc2[2] = {0.3, -0.7};
static const double Ly2[2] = {1.2, 0.5};
static const double Lu2 = 0.8;

/* real roots of a x^2 + b x + c, ascending; returns their number */
static int quad_roots(double a, double b, double c, double r[2]) {
  double d = b * b - 4 * a * c;
  if (d < 0) return 0;
  double s = sqrt(d), q = -0.5 * (b + copysign(s, b));
  double x1 = q / a, x2 = c / q;
  r[0] = fmin(x1, x2);
  r[1] = fmax(x1, x2);
  return 2;
}

static wg_model *coupled_model(wg_err *err) {
  wg_model *m = wg_model_new(2, "coupled", err);
  wg_control *c = wg_control_new(2, 1, 1, err);
  const_aero *a = calloc(1, sizeof *a);
  if (m == NULL || c == NULL || a == NULL) {
    free(a);
    wg_control_free(c);
    wg_model_free(m);
    return NULL;
  }
  memcpy(a->Q0, Q2, sizeof Q2);
  m->impl = a;
  m->free_impl = free;
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) {
      WG_AT(m->K, i, j) = K2[2 * i + j];
      WG_AT(m->M, i, j) = i == j;
    }
  m->Q = const_q;
  strcpy(c->input_name[0], "flap");
  strcpy(c->output_name[0], "lift");
  for (int i = 0; i < 2; i++) {
    WG_AT(c->Qc, i, 0) = Qc2[i];
    WG_AT(c->Ly, 0, i) = Ly2[i];
  }
  WG_AT(c->Lu, 0, 0) = Lu2;
  /* the model owns c from here on */
  if (wg_model_set_control(m, c, err) != WG_OK) {
    wg_model_free(m);
    return NULL;
  }
  return m;
}

static void test_coupled(void) {
  wg_err err;
  wg_model *m = coupled_model(&err);
  WG_CHECK(m != NULL);
  store s;
  store_init(&s, 2);

  /* det(K - q Q0) = (k11 - q a11)(k22 - q a22) - (k12 - q a12)(k21 - q a21) */
  double k11 = K2[0], k12 = K2[1], k21 = K2[2], k22 = K2[3];
  double a11 = Q2[0], a12 = Q2[1], a21 = Q2[2], a22 = Q2[3];
  double qa = a11 * a22 - a12 * a21;
  double qb = -(k11 * a22 + a11 * k22) + (k12 * a21 + a12 * k21);
  double qc = k11 * k22 - k12 * k21;
  double r[2];
  WG_CHECK_INT(quad_roots(qa, qb, qc, r), 2);
  WG_CHECK_STATUS(wg_static_divergence(m, 0.0, &s.r, &err), WG_OK);
  int npos = (r[0] > 0) + (r[1] > 0);
  WG_CHECK_INT(s.r.ncand, npos);
  WG_CHECK(npos >= 1);
  WG_CHECK_NEAR(s.q[0], r[1] > 0 && r[0] <= 0 ? r[1] : r[0], REL(s.q[0]));
  /* the mode satisfies (K - q Q0) x = 0, largest entry +1 */
  double q = s.q[0], x0 = WG_AT(s.shapes, 0, 0), x1 = WG_AT(s.shapes, 1, 0);
  WG_CHECK_NEAR((k11 - q * a11) * x0 + (k12 - q * a12) * x1, 0.0, 1e-10 * (k11 + q));
  WG_CHECK_NEAR((k21 - q * a21) * x0 + (k22 - q * a22) * x1, 0.0, 1e-10 * (k11 + q));
  WG_CHECK(fmax(fabs(x0), fabs(x1)) == 1.0);

  /* reversal: det(K - q Q0) Lu + q Ly adj(K - q Q0) Qc = 0, with
   * adj(K - q Q0) = [k22 - q a22, -(k12 - q a12); -(k21 - q a21), k11 - q a11] */
  double l1 = Ly2[0], l2 = Ly2[1], c1 = Qc2[0], c2 = Qc2[1];
  /* Ly adj Qc = l1 (k22 c1 - k12 c2) + l2 (-k21 c1 + k11 c2)
   *           - q [l1 (a22 c1 - a12 c2) + l2 (-a21 c1 + a11 c2)] = P0 - q P1 */
  double P0 = l1 * (k22 * c1 - k12 * c2) + l2 * (-k21 * c1 + k11 * c2);
  double P1 = l1 * (a22 * c1 - a12 * c2) + l2 * (-a21 * c1 + a11 * c2);
  double ra = Lu2 * qa - P1, rb = Lu2 * qb + P0, rc = Lu2 * qc;
  WG_CHECK_INT(quad_roots(ra, rb, rc, r), 2);
  WG_CHECK_STATUS(wg_static_reversal(m, NULL, 0, 0, 0.0, &s.r, &err), WG_OK);
  npos = (r[0] > 0) + (r[1] > 0);
  WG_CHECK_INT(s.r.ncand, npos);
  WG_CHECK(npos >= 1);
  double qr = r[0] > 0 ? r[0] : r[1];
  WG_CHECK_NEAR(s.q[0], qr, REL(qr));
  if (npos == 2) WG_CHECK_NEAR(s.q[1], r[1], REL(r[1]));
  /* the shape is the equilibrium per unit deflection: (K - q Q0) x = q Qc, and Ly x + Lu = 0 */
  q = s.q[0], x0 = WG_AT(s.shapes, 0, 0), x1 = WG_AT(s.shapes, 1, 0);
  WG_CHECK_NEAR((k11 - q * a11) * x0 + (k12 - q * a12) * x1, q * c1, 1e-9 * (k11 + q));
  WG_CHECK_NEAR((k21 - q * a21) * x0 + (k22 - q * a22) * x1, q * c2, 1e-9 * (k11 + q));
  WG_CHECK_NEAR(l1 * x0 + l2 * x1 + Lu2, 0.0, 1e-9);

  /* the static response: y(q) changes sign at q_R (a linear solve, not an eigenproblem) */
  double y1, y2, y0;
  wg_mat *x = wg_mat_new(2, 1, WG_REAL, NULL);
  WG_CHECK_STATUS(wg_static_response(m, NULL, 0, 0, 0.99 * qr, 0.0, &y1, x, &err), WG_OK);
  WG_CHECK_STATUS(wg_static_response(m, NULL, 0, 0, 1.01 * qr, 0.0, &y2, NULL, &err), WG_OK);
  WG_CHECK(y1 * y2 < 0);
  WG_CHECK_STATUS(wg_static_response(m, NULL, 0, 0, qr, 0.0, &y0, NULL, &err), WG_OK);
  WG_CHECK_NEAR(y0, 0.0, 1e-8 * fabs(y1));
  /* at q = 1 the response is y = q (Lu + Ly (K - Q0)^-1 Qc), here by Cramer's rule */
  double d = (k11 - a11) * (k22 - a22) - (k12 - a12) * (k21 - a21);
  double xa = (c1 * (k22 - a22) - (k12 - a12) * c2) / d, xb = ((k11 - a11) * c2 - (k21 - a21) * c1) / d;
  WG_CHECK_STATUS(wg_static_response(m, NULL, 0, 0, 1.0, 0.0, &y0, x, &err), WG_OK);
  WG_CHECK_NEAR(y0, Lu2 + l1 * xa + l2 * xb, 1e-12);
  WG_CHECK_NEAR(WG_AT(x, 0, 0), xa, 1e-12);
  WG_CHECK_NEAR(WG_AT(x, 1, 0), xb, 1e-12);

  /* bad indices, and the response at a divergence pressure */
  WG_CHECK_STATUS(wg_static_reversal(m, NULL, 1, 0, 0.0, &s.r, &err), WG_ERANGE);
  WG_CHECK_MSG(&err, "control input 1 is out of range (0-based; the coupled model has 1)");
  WG_CHECK_STATUS(wg_static_reversal(m, NULL, 0, -1, 0.0, &s.r, &err), WG_ERANGE);
  WG_CHECK_MSG(&err, "output -1 is out of range");
  WG_CHECK_STATUS(wg_static_divergence(m, 0.0, &s.r, &err), WG_OK);
  double qd = s.q[0];
  wg_status st = wg_static_response(m, NULL, 0, 0, qd, 0.0, &y0, x, &err);
  /* LU may or may not hit an exact zero pivot at a rounded q_D; either way the result is
   * either refused as singular or huge */
  if (st == WG_ESINGULAR) WG_CHECK_MSG(&err, "is a divergence dynamic pressure of the coupled model");
  else WG_CHECK(fabs(WG_AT(x, 0, 0)) > 1e6);
  WG_CHECK_STATUS(wg_static_response(m, NULL, 0, 0, INFINITY, 0.0, &y0, x, &err), WG_EARG);
  WG_CHECK_MSG(&err, "dynamic pressure must be finite, got inf");
  WG_CHECK_STATUS(wg_static_divergence(m, -1.0, &s.r, &err), WG_EARG);
  WG_CHECK_MSG(&err, "Mach number must be finite and >= 0, got -1");
  wg_mat_free(x);
  wg_model_free(m);
  wg_mat_free(s.shapes);
}

static void test_bad_models(void) {
  wg_err err;
  store s;
  store_init(&s, 2);
  /* no aerodynamics */
  wg_model *m = wg_model_new(2, "shell", &err);
  WG_CHECK_STATUS(wg_static_divergence(m, 0.0, &s.r, &err), WG_EUNSUPPORTED);
  WG_CHECK_MSG(&err, "the shell model has no frequency-domain aerodynamics: divergence needs Q(0)");
  WG_CHECK_STATUS(wg_static_reversal(m, NULL, 0, 0, 0.0, &s.r, &err), WG_EUNSUPPORTED);
  WG_CHECK_MSG(&err, "the shell model has no control inputs");
  wg_model_free(m);

  /* a singular pencil: a coordinate with neither stiffness nor aerodynamic stiffness */
  double K[4] = {0, 0, 0, 2}, Q0[4] = {0, 0, 0, 1};
  m = const_model(2, K, Q0, &err);
  WG_CHECK_STATUS(wg_static_divergence(m, 0.0, &s.r, &err), WG_ESINGULAR);
  WG_CHECK_MSG(&err, "the pencil (K, Re Q(0)) is singular");
  wg_model_free(m);

  /* no aerodynamic stiffness: every eigenvalue infinite, no divergence */
  double K1[4] = {1, 0, 0, 2}, Z[4] = {0, 0, 0, 0};
  m = const_model(2, K1, Z, &err);
  WG_CHECK_STATUS(wg_static_divergence(m, 0.0, &s.r, &err), WG_OK);
  WG_CHECK_INT(s.r.ncand, 0);
  WG_CHECK_INT(s.r.ninfinite, 2);
  ((const_aero *)m->impl)->nan = 1;
  WG_CHECK_STATUS(wg_static_divergence(m, 0.0, &s.r, &err), WG_ENONFINITE);
  WG_CHECK_MSG(&err, "Q(0)");
  /* result storage of the wrong shape */
  wg_mat *bad = wg_mat_new(3, 3, WG_REAL, NULL);
  wg_static_result r2 = {.q = s.q, .shapes = bad};
  WG_CHECK_STATUS(wg_static_divergence(m, 0.0, &r2, &err), WG_EDIM);
  WG_CHECK_MSG(&err, "the result's shapes must be 2x2 real, got 3x3");
  wg_mat_free(bad);
  wg_model_free(m);

  /* control descriptions */
  WG_CHECK(wg_control_new(2, 0, 1, &err) == NULL);
  WG_CHECK_MSG(&err, "a control description needs 1 to 8 inputs and outputs, got 0 and 1");
  WG_CHECK(wg_control_new(0, 1, 1, &err) == NULL);
  WG_CHECK_MSG(&err, "a control description needs n >= 1 coordinates, got 0");
  wg_control *ci = wg_control_new(3, 1, 1, &err);
  m = coupled_model(&err);
  WG_CHECK_STATUS(wg_static_reversal(m, ci, 0, 0, 0.0, &s.r, &err), WG_EDIM);
  WG_CHECK_MSG(&err, "the control description does not fit the 2-coordinate coupled model");
  WG_CHECK_INT(wg_control_input_index(wg_model_control(m), "flap"), 0);
  WG_CHECK_INT(wg_control_output_index(wg_model_control(m), "drag"), -1);
  /* a model refuses (and frees) a description of the wrong size; it owns the one it takes,
   * freed with it (the ASan build checks for leaks) */
  WG_CHECK_STATUS(wg_model_set_control(m, ci, &err), WG_EDIM);
  WG_CHECK_MSG(&err, "the control description has 3 coordinates, the coupled model 2");
  WG_CHECK(wg_model_control(m) != NULL);
  WG_CHECK_INT(wg_model_control(m)->n, 2);
  wg_model_free(m);
  wg_mat_free(s.shapes);
}

/* ---- BACT ---- */

static void test_bact(void) {
  wg_bact_params p;
  wg_bact_defaults(&p);
  wg_err err;
  wg_model *m = wg_bact_new(&p, &err);
  WG_CHECK(m != NULL);
  WG_CHECK(wg_bact_params_of(m) != NULL);
  WG_CHECK(wg_nata_params_of(m) == NULL);
  store s;
  store_init(&s, 2);

  /* divergence: det(K - q Q0) = K_h (K_theta - q S c CM_alpha): the plunge adds nothing */
  double qd = p.K_theta / (p.S * p.c * p.CM_alpha);
  WG_CHECK_STATUS(wg_static_divergence(m, 0.0, &s.r, &err), WG_OK);
  WG_CHECK_INT(s.r.ncand, 1);
  WG_CHECK_INT(s.r.ninfinite, 1);
  WG_CHECK_NEAR(s.q[0], qd, REL(qd));
  /* mode: theta = 1, K_h h = -q S CL_alpha theta (the lift lifts the section: h is down) */
  WG_CHECK_NEAR(WG_AT(s.shapes, 1, 0), 1.0, 1e-12);
  WG_CHECK_NEAR(WG_AT(s.shapes, 0, 0), -qd * p.S * p.CL_alpha / p.K_h, 1e-10);
  /* Looye 1998: q_D = 424.8 psf = 20.34 kPa (4 figures) */
  WG_CHECK_NEAR(s.q[0] / WG_PSF, 424.8, 0.05);
  WG_CHECK_NEAR(s.q[0], 20.34e3, 5.0);

  /* reversal of the lift: q_R = K_theta CL_d / (S c (CL_d CM_a - CL_a CM_d)), and Looye's
   * form with the moment about the aerodynamic centre, CMAC_d = CM_d - CL_d CM_a / CL_a */
  double qr = p.K_theta * p.CL_delta /
              (p.S * p.c * (p.CL_delta * p.CM_alpha - p.CL_alpha * p.CM_delta));
  double cmac = p.CM_delta - p.CL_delta * p.CM_alpha / p.CL_alpha;
  double qr_looye = -p.K_theta / (p.S * p.c) * p.CL_delta / (p.CL_alpha * cmac);
  WG_CHECK_NEAR(qr, qr_looye, REL(qr));
  WG_CHECK_STATUS(wg_static_reversal(m, NULL, 0, 0, 0.0, &s.r, &err), WG_OK);
  WG_CHECK_INT(s.r.ncand, 1);
  WG_CHECK_NEAR(s.q[0], qr, REL(qr));
  /* the shape: no plunge (no lift), theta = q S c CM_d / (K_theta - q S c CM_a) */
  WG_CHECK_NEAR(WG_AT(s.shapes, 0, 0), 0.0, 1e-12);
  WG_CHECK_NEAR(WG_AT(s.shapes, 1, 0),
                qr * p.S * p.c * p.CM_delta / (p.K_theta - qr * p.S * p.c * p.CM_alpha), 1e-10);
  /* Looye 1998: q_R = 169 kPa (3 figures) */
  WG_CHECK_NEAR(s.q[0], 169e3, 0.5e3);

  /* the moment output: M = q S c (CM_a theta + CM_d delta) with theta as above vanishes where
   * CM_d (K_theta - q S c CM_a) + CM_a q S c CM_d = 0, i.e. never unless CM_d = 0 */
  WG_CHECK_STATUS(wg_static_reversal(m, NULL, 0, 1, 0.0, &s.r, &err), WG_OK);
  WG_CHECK_INT(s.r.ncand, 0);

  /* bad parameters */
  wg_bact_params b = p;
  b.m = -1;
  WG_CHECK(wg_bact_new(&b, &err) == NULL);
  WG_CHECK_MSG(&err, "m must be > 0, got -1");
  b = p;
  b.CL_q = NAN;
  WG_CHECK(wg_bact_new(&b, &err) == NULL);
  WG_CHECK_MSG(&err, "CL_q must be finite, got nan");
  b = p;
  b.zeta_h = -0.1;
  WG_CHECK(wg_bact_new(&b, &err) == NULL);
  WG_CHECK_MSG(&err, "zeta_h must be >= 0, got -0.1");
  b = p;
  b.s_htheta = 20;
  WG_CHECK(wg_bact_new(&b, &err) == NULL);
  WG_CHECK_MSG(&err, "the mass matrix is not positive definite: m I_theta - s_htheta^2 =");
  wg_model_free(m);
  wg_mat_free(s.shapes);
}

/* det of a complex 2x2 M s^2 + B s + K - q (A0 + p A1 + p^2 A2), p = s bref / V, with the
 * polynomial coefficients read off Q at k = 0 and k = 1: A0 = Q(0), A1 = Im Q(i), A2 = -(Re
 * Q(i) - A0) (Q is a quadratic in ik). */
static double complex pencil_det(const wg_model *m, double complex s, double V, double rho) {
  wg_mat *Q0 = wg_mat_new(2, 2, WG_COMPLEX, NULL), *Q1 = wg_mat_new(2, 2, WG_COMPLEX, NULL);
  wg_model_q(m, 0.0, 0.0, Q0, NULL);
  wg_model_q(m, 1.0, 0.0, Q1, NULL);
  double q = 0.5 * rho * V * V;
  double complex p = s * m->bref / V, e[4];
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) {
      double a0 = creal(WG_CAT(Q0, i, j)), a1 = cimag(WG_CAT(Q1, i, j));
      double a2 = -(creal(WG_CAT(Q1, i, j)) - a0);
      e[2 * i + j] = WG_AT(m->M, i, j) * s * s + WG_AT(m->B, i, j) * s + WG_AT(m->K, i, j) -
                     q * (a0 + p * a1 + p * p * a2);
    }
  wg_mat_free(Q0);
  wg_mat_free(Q1);
  return e[0] * e[3] - e[1] * e[2];
}

static void check_faces(wg_model *m, double V, double rho) {
  wg_mat *A = wg_mat_new(4, 4, WG_REAL, NULL), *w = wg_mat_new(4, 1, WG_COMPLEX, NULL);
  wg_err err;
  WG_CHECK_STATUS(wg_model_a(m, V, rho, 0.0, A, &err), WG_OK);
  WG_CHECK_STATUS(wg_la_eig(w, NULL, NULL, A, &err), WG_OK);
  double scale = WG_AT(m->K, 0, 0) * WG_AT(m->K, 1, 1);
  for (int i = 0; i < 4; i++) {
    double complex s = WG_CX(w)[i];
    WG_CHECK(cabs(pencil_det(m, s, V, rho)) <= 1e-9 * scale);
    /* and not at a nearby point */
    WG_CHECK(cabs(pencil_det(m, s * 1.01, V, rho)) > 1e-5 * scale);
  }
  wg_mat_free(A);
  wg_mat_free(w);
}

static void test_faces(void) {
  wg_bact_params p;
  wg_bact_defaults(&p);
  /* rate derivatives and l nonzero so that every term of A1 and A2 is exercised */
  p.CL_alphadot = 1.2, p.CM_alphadot = -0.8, p.CL_q = 2.1, p.CM_q = -1.7, p.l = 0.05;
  wg_err err;
  wg_model *m = wg_bact_new(&p, &err);
  check_faces(m, 60.0, 1.2);
  check_faces(m, 120.0, 0.5);
  wg_model_free(m);
  wg_nata_params np;
  wg_nata_defaults(&np);
  m = wg_nata_new(&np, &err);
  WG_CHECK(wg_nata_params_of(m) != NULL);
  WG_CHECK(wg_bact_params_of(m) == NULL);
  check_faces(m, 5.0, 1.225);
  check_faces(m, 12.0, 1.225);
  wg_model_free(m);
}

/* ---- NATA ---- */

static void test_nata(void) {
  wg_nata_params p;
  wg_nata_defaults(&p);
  wg_err err;
  wg_model *m = wg_nata_new(&p, &err);
  store s;
  store_init(&s, 2);
  /* a = -0.6847: the elastic axis is ahead of the quarter chord, c_m_alpha < 0: no divergence;
   * the one finite eigenvalue is q = k_alpha / (2 b^2 c_m_alpha) < 0 */
  WG_CHECK_STATUS(wg_static_divergence(m, 0.0, &s.r, &err), WG_OK);
  WG_CHECK_INT(s.r.ncand, 0);
  WG_CHECK_INT(s.r.nnegative, 1);
  double qneg = p.k_alpha / (2 * p.b * p.b * p.c_m_alpha);
  WG_CHECK_NEAR(s.r.qneg, qneg, REL(qneg));
  wg_model_free(m);

  /* a typical section with steady thin-airfoil aerodynamics (c_l_alpha = 2 pi, moment about
   * the elastic axis from lift at the quarter chord): q_D = k_alpha / (4 pi b^2 (1/2 + a)) */
  p.a = -0.2;
  p.c_l_alpha = 2 * WG_PI;
  p.c_m_alpha = (0.5 + p.a) * p.c_l_alpha;
  m = wg_nata_new(&p, &err);
  WG_CHECK_STATUS(wg_static_divergence(m, 0.0, &s.r, &err), WG_OK);
  WG_CHECK_INT(s.r.ncand, 1);
  double qd = p.k_alpha / (4 * WG_PI * p.b * p.b * (0.5 + p.a));
  WG_CHECK_NEAR(s.q[0], qd, REL(qd));
  wg_model_free(m);

  wg_nata_defaults(&p);
  p.k_alpha = 0;
  WG_CHECK(wg_nata_new(&p, &err) == NULL);
  WG_CHECK_MSG(&err, "k_alpha must be > 0, got 0");
  wg_nata_defaults(&p);
  p.c_h = -1;
  WG_CHECK(wg_nata_new(&p, &err) == NULL);
  WG_CHECK_MSG(&err, "c_h must be >= 0, got -1");
  wg_nata_defaults(&p);
  p.I_alpha = 0.0005;
  WG_CHECK(wg_nata_new(&p, &err) == NULL);
  WG_CHECK_MSG(&err, "the mass matrix is not positive definite: m_T I_alpha - (m_W x_alpha b)^2 =");
  wg_mat_free(s.shapes);
}

int main(void) {
  test_torsion();
  test_coupled();
  test_bad_models();
  test_bact();
  test_faces();
  test_nata();
  return wg_test_report("static");
}
