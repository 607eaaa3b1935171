/* Unit tests of the force input matrix G of every model with a time-domain form, of the
 * nonlinear elements (engine/nl/elements.c) and of their composition with a model into a
 * first-order system (engine/nl/compose.c). Expected values are independent of the code under
 * test: the frequency-domain flutter matrix of each model (its Q(ik) and M, B, K), the
 * elements' laws written out again here, central differences done here, and the nonlinear
 * forces of Lee's cubic airfoil and of the NATA stall model written from their equations. */
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include "wagner/bact.h"
#include "wagner/nata.h"
#include "wagner/nl.h"
#include "wagner/rfa.h"
#include "wagner/section.h"
#include "wg_test.h"

static wg_mat *pool[512];
static int npool = 0;
static wg_mat *M(int m, int n, wg_kind k) {
  wg_mat *A = wg_mat_new(m, n, k, NULL);
  if (A == NULL || npool == (int)(sizeof pool / sizeof pool[0])) {
    fprintf(stderr, "test_nl: out of memory\n");
    exit(2);
  }
  return pool[npool++] = A;
}

static void need(wg_status st, const wg_err *err, const char *what) {
  if (st != WG_OK) {
    fprintf(stderr, "test_nl: %s failed: %s\n", what, err->msg);
    exit(2);
  }
}

/* {====================================================================== G */

/* Compares the state-space transfer function C (i w I - A)^-1 G (C picks eta) with the
 * frequency-domain one (-w^2 M + i w B + K - q Q(ik))^-1, k = w bref / V, at each w; returns
 * the largest relative difference max|Hss - Hfd| / max|Hfd| seen. Also checks that G is zero
 * outside the eta'' rows (rows 0..n-1 must be: f enters the accelerations only). */
static double transfer_check(const wg_model *m, double V, double rho, int nw, const double *w,
                             const char *label) {
  wg_err err;
  int n = m->n, nx = m->nx;
  wg_mat *A = M(nx, nx, WG_REAL), *G = M(nx, n, WG_REAL);
  need(wg_model_a(m, V, rho, 0.0, A, &err), &err, "A");
  need(wg_model_g(m, V, rho, 0.0, G, &err), &err, "G");
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) WG_CHECK(WG_AT(G, i, j) == 0.0);
  wg_mat *Z = M(nx, nx, WG_COMPLEX), *X = M(nx, n, WG_COMPLEX);
  wg_mat *Q = M(n, n, WG_COMPLEX), *D = M(n, n, WG_COMPLEX), *Id = M(n, n, WG_REAL),
         *H = M(n, n, WG_COMPLEX);
  wg_mat_eye(Id);
  double worst = 0.0, q = 0.5 * rho * V * V;
  for (int l = 0; l < nw; l++) {
    double om = w[l];
    for (int j = 0; j < nx; j++)
      for (int i = 0; i < nx; i++) WG_CAT(Z, i, j) = (i == j ? CMPLX(0.0, om) : 0.0) - WG_AT(A, i, j);
    need(wg_la_solve(X, Z, G, &err), &err, "state-space solve");
    need(wg_model_q(m, om * m->bref / V, 0.0, Q, &err), &err, "Q");
    for (int j = 0; j < n; j++)
      for (int i = 0; i < n; i++)
        WG_CAT(D, i, j) = -om * om * WG_AT(m->M, i, j) + CMPLX(0.0, om) * WG_AT(m->B, i, j) +
                          WG_AT(m->K, i, j) - q * WG_CAT(Q, i, j);
    need(wg_la_solve(H, D, Id, &err), &err, "frequency-domain solve");
    double hmax = 0.0, dmax = 0.0;
    for (int j = 0; j < n; j++)
      for (int i = 0; i < n; i++) {
        hmax = fmax(hmax, cabs(WG_CAT(H, i, j)));
        dmax = fmax(dmax, cabs(WG_CAT(H, i, j) - WG_CAT(X, i, j)));
      }
    worst = fmax(worst, dmax / hmax);
  }
  fprintf(stderr, "  G %-22s max rel |Hss - Hfd| = %.3g over %d frequencies\n", label, worst, nw);
  return worst;
}

static void section_lee(wg_section_params *p) {
  wg_section_defaults(p);
  p->mu = 100.0;
  p->a = -0.5;
  p->x_alpha = 0.25;
  p->r_alpha = 0.5;
  p->omega_ratio = 0.2;
}

static void test_g_models(void) {
  wg_err err;
  const double w[] = {0.05, 0.3, 1.0, 2.7, 9.0};
  const int nw = (int)(sizeof w / sizeof w[0]);
  /* sections with dimensional scales b != 1 (so that S = diag(1/b, 1) matters) */
  wg_section_params p;
  wg_section_defaults(&p);
  p.mu = 20.0, p.a = -0.3, p.x_alpha = 0.2, p.r_alpha = 0.5, p.omega_ratio = 0.4;
  p.zeta_h = 0.01, p.zeta_alpha = 0.02, p.b = 0.7, p.omega_alpha = 3.0, p.rho = 1.1;
  const char *label[] = {"section2 quasi-steady", "", "section2 wagner"};
  for (int aero = 0; aero <= 2; aero += 2) {
    p.aero = (wg_section_aero)aero;
    wg_model *m = wg_section_new(&p, &err);
    need(m ? WG_OK : err.status, &err, "section");
    WG_CHECK(transfer_check(m, 4.0, 1.1, nw, w, label[aero]) < 1e-11);
    wg_model_free(m);
  }
  wg_section_params p3 = p;
  p3.dofs = WG_SECTION_PITCH_PLUNGE_FLAP;
  p3.aero = WG_SECTION_WAGNER;
  p3.c = 0.6, p3.x_beta = 0.01, p3.r_beta = 0.1, p3.omega_beta_ratio = 1.5, p3.zeta_beta = 0.01;
  wg_model *m3 = wg_section_new(&p3, &err);
  need(m3 ? WG_OK : err.status, &err, "section3");
  WG_CHECK(transfer_check(m3, 4.0, 1.1, nw, w, "section3 wagner") < 1e-11);

  /* polynomial aerodynamics with an apparent-mass term Q2 */
  wg_mat *Mm = M(3, 3, WG_REAL), *Bm = M(3, 3, WG_REAL), *Km = M(3, 3, WG_REAL);
  wg_mat *Q0 = M(3, 3, WG_REAL), *Q1 = M(3, 3, WG_REAL), *Q2 = M(3, 3, WG_REAL);
  const double mm[9] = {4, 0.3, 0.1, 0.3, 2, -0.2, 0.1, -0.2, 1.5};
  for (int k = 0; k < 9; k++) {
    int i = k % 3, j = k / 3;
    WG_RE(Mm)[k] = mm[k];
    WG_RE(Bm)[k] = i == j ? 0.2 + 0.1 * i : 0.01;
    WG_RE(Km)[k] = i == j ? 100.0 * (i + 1) : -5.0;
    WG_RE(Q0)[k] = 0.3 * sin(1.0 + k);
    WG_RE(Q1)[k] = 0.2 * cos(2.0 + k);
    WG_RE(Q2)[k] = 0.05 * sin(3.0 * k + 0.5);
  }
  const wg_mat *Qs[3] = {Q0, Q1, Q2};
  wg_model *mp = wg_model_poly(Mm, Bm, Km, 3, Qs, 0.8, 1.2, &err);
  need(mp ? WG_OK : err.status, &err, "poly");
  WG_CHECK(transfer_check(mp, 20.0, 1.2, nw, w, "polynomial (Q0,Q1,Q2)") < 1e-11);
  wg_model_free(mp);

  /* NATA */
  wg_nata_params np;
  wg_nata_defaults(&np);
  np.span = 0.6;
  wg_model *mn = wg_nata_new(&np, &err);
  need(mn ? WG_OK : err.status, &err, "nata");
  const double wn[] = {1.0, 10.0, 30.0, 60.0};
  WG_CHECK(transfer_check(mn, 10.0, 1.225, 4, wn, "nata") < 1e-11);
  wg_model_free(mn);

  /* BACT with alpha-dot derivatives (an apparent mass in the time-domain form) */
  wg_bact_params bp;
  wg_bact_defaults(&bp);
  bp.CL_alphadot = 1.2, bp.CM_alphadot = -0.8, bp.CL_q = 2.0, bp.CM_q = -1.5;
  wg_model *mb = wg_bact_new(&bp, &err);
  need(mb ? WG_OK : err.status, &err, "bact");
  const double wb[] = {5.0, 20.0, 40.0, 80.0};
  WG_CHECK(transfer_check(mb, 50.0, 1.2, 4, wb, "bact") < 1e-11);
  wg_model_free(mb);

  /* RFA models (Roger and minimum state) fitted to the Theodorsen section's Q */
  wg_section_params pt = p;
  pt.aero = WG_SECTION_THEODORSEN;
  wg_model *mt = wg_section_new(&pt, &err);
  need(mt ? WG_OK : err.status, &err, "theodorsen section");
  enum { NK = 12 };
  double kt[NK];
  wg_mat *Qt[NK];
  for (int l = 0; l < NK; l++) {
    kt[l] = 0.1 * l;
    Qt[l] = M(2, 2, WG_COMPLEX);
    need(wg_model_q(mt, kt[l], 0.0, Qt[l], &err), &err, "theodorsen Q");
  }
  wg_rfa_kind kinds[2] = {WG_RFA_ROGER, WG_RFA_MINSTATE};
  const char *rlabel[2] = {"rfa roger (section)", "rfa minstate (section)"};
  for (int r = 0; r < 2; r++) {
    wg_rfa_opts o;
    wg_rfa_opts_default(&o);
    o.nlags = r == 0 ? 2 : 3;
    wg_rfa *fit = NULL;
    need(wg_rfa_fit(kinds[r], NK, kt, (const wg_mat *const *)Qt, &o, &fit, &err), &err, "fit");
    wg_model *mr = wg_rfa_model(mt, fit, &err);
    need(mr ? WG_OK : err.status, &err, "rfa model");
    WG_CHECK(transfer_check(mr, 4.0, 1.1, nw, w, rlabel[r]) < 1e-11);
    wg_model_free(mr);
    wg_rfa_free(fit);
  }

  /* no time-domain form; wrong shapes */
  wg_mat *G = M(m3->nx, 3, WG_REAL), *Gbad = M(m3->nx, 2, WG_REAL);
  WG_CHECK_STATUS(wg_model_g(mt, 4.0, 1.1, 0.0, M(4, 2, WG_REAL), &err), WG_EUNSUPPORTED);
  WG_CHECK_MSG(&err, "has no time-domain state-space form");
  WG_CHECK_STATUS(wg_model_g(m3, 4.0, 1.1, 0.0, Gbad, &err), WG_EDIM);
  WG_CHECK_MSG(&err, "G must be 12x3 real, got 12x2");
  WG_CHECK_STATUS(wg_model_g(m3, 4.0, -1.0, 0.0, G, &err), WG_EARG);
  WG_CHECK_STATUS(wg_model_g(m3, 4.0, 1.1, 0.3, G, &err), WG_EUNSUPPORTED);
  wg_model_free(mt);
  wg_model_free(m3);
}

/* }====================================================================== */

/* {====================================================================== elements */

static wg_nl *mk(wg_nl_kind kind, int n, int channel) {
  wg_err err;
  wg_nl *e = wg_nl_new(kind, n, &err);
  need(e ? WG_OK : err.status, &err, "wg_nl_new");
  e->a[channel] = 1.0;
  return e;
}

static double evF(const wg_nl *e, double u, double v, double z, const int *modes, double U,
                  double rho) {
  wg_nl_eval o;
  wg_nl_eval_at(e, u, v, z, modes, U, rho, &o);
  return o.F;
}
static double evZ(const wg_nl *e, double u, double v, double z, const int *modes) {
  wg_nl_eval o;
  wg_nl_eval_at(e, u, v, z, modes, 1.0, 1.0, &o);
  return o.Z;
}

/* F_u, F_v, F_z, Z_u, Z_v, Z_z, F_U, F_rho and every dF/dc, dZ/dc against central
 * differences (h = 1e-6, tolerance 1e-7 (1 + |value|)). */
static void fd_element(const wg_nl *e, double u, double v, double z, const int *modes, double U,
                       double rho, const char *label) {
  wg_nl_eval o;
  wg_nl_eval_at(e, u, v, z, modes, U, rho, &o);
  const double h = 1e-6;
  double c[8] = {
      (evF(e, u + h, v, z, modes, U, rho) - evF(e, u - h, v, z, modes, U, rho)) / (2 * h),
      (evF(e, u, v + h, z, modes, U, rho) - evF(e, u, v - h, z, modes, U, rho)) / (2 * h),
      (evF(e, u, v, z + h, modes, U, rho) - evF(e, u, v, z - h, modes, U, rho)) / (2 * h),
      (evZ(e, u + h, v, z, modes) - evZ(e, u - h, v, z, modes)) / (2 * h),
      (evZ(e, u, v + h, z, modes) - evZ(e, u, v - h, z, modes)) / (2 * h),
      (evZ(e, u, v, z + h, modes) - evZ(e, u, v, z - h, modes)) / (2 * h),
      (evF(e, u, v, z, modes, U + h, rho) - evF(e, u, v, z, modes, U - h, rho)) / (2 * h),
      (evF(e, u, v, z, modes, U, rho + h) - evF(e, u, v, z, modes, U, rho - h)) / (2 * h)};
  double a[8] = {o.Fu, o.Fv, o.Fz, o.Zu, o.Zv, o.Zz, o.FU, o.Frho};
  double worst = 0.0;
  for (int i = 0; i < 8; i++) {
    WG_CHECK_NEAR(a[i], c[i], 1e-7 * (1.0 + fabs(c[i])));
    worst = fmax(worst, fabs(a[i] - c[i]) / (1.0 + fabs(c[i])));
  }
  const char *names[40];
  int np = wg_nl_param_names(e, names, 40);
  wg_err err;
  wg_nl *t = wg_nl_copy(e, &err);
  need(t ? WG_OK : err.status, &err, "copy");
  for (int i = 0; i < np; i++) {
    double p0 = wg_nl_param_get(e, i), hp = 1e-6 * fmax(1.0, fabs(p0));
    wg_nl_param_set(t, i, p0 + hp);
    double Fp = evF(t, u, v, z, modes, U, rho), Zp = evZ(t, u, v, z, modes);
    wg_nl_param_set(t, i, p0 - hp);
    double Fm = evF(t, u, v, z, modes, U, rho), Zm = evZ(t, u, v, z, modes);
    wg_nl_param_set(t, i, p0);
    double dF = (Fp - Fm) / (2 * hp), dZ = (Zp - Zm) / (2 * hp);
    double aF = wg_nl_param_dF(e, i, u, v, z, modes, U, rho);
    double aZ = wg_nl_param_dZ(e, i, u, v, z, modes);
    WG_CHECK_NEAR(aF, dF, 1e-7 * (1.0 + fabs(dF)));
    WG_CHECK_NEAR(aZ, dZ, 1e-7 * (1.0 + fabs(dZ)));
    worst = fmax(worst, fmax(fabs(aF - dF) / (1.0 + fabs(dF)), fabs(aZ - dZ) / (1.0 + fabs(dZ))));
  }
  wg_nl_free(t);
  fprintf(stderr, "  element %-26s F = %-12.6g worst derivative error %.2g (%d coefficients)\n",
          label, o.F, worst, np);
}

static void test_poly(void) {
  wg_err err;
  wg_nl *e = mk(WG_NL_POLY, 2, 1);
  e->order = 5;
  double k[6] = {0, 1.5, -0.7, 80.0, 0.3, -4.0};
  for (int j = 1; j <= 5; j++) e->k[j] = k[j];
  e->u0 = 0.1, e->k_lin = 2.0;
  WG_CHECK_STATUS(wg_nl_check(e, &err), WG_OK);
  double u = 0.37, du = u - 0.1;
  double F = 1.5 * du - 0.7 * du * du + 80 * du * du * du + 0.3 * pow(du, 4) - 4 * pow(du, 5) - 2 * u;
  WG_CHECK_NEAR(evF(e, u, 0.2, 0.0, NULL, 1, 1), F, 1e-13 * fabs(F));
  fd_element(e, u, 0.2, 0.0, NULL, 3.0, 1.1, "poly order 5");
  const char *nm[16];
  WG_CHECK_INT(wg_nl_param_names(e, nm, 16), 5);
  WG_CHECK(strcmp(nm[0], "k1") == 0 && strcmp(nm[4], "k5") == 0);
  WG_CHECK_INT(wg_nl_nsw(e), 0);
  WG_CHECK_INT(wg_nl_nz(e), 0);
  e->order = 3;
  WG_CHECK_INT(wg_nl_param_names(e, nm, 16), 3);
  WG_CHECK(strcmp(nm[2], "k3") == 0);
  /* relative: scaling by kref multiplies k_j and k_lin */
  wg_nl *s = wg_nl_copy(e, &err);
  s->relative = 1;
  wg_nl_scale(s, 10.0);
  WG_CHECK(s->relative == 0 && s->k[3] == 800.0 && s->k_lin == 20.0 && s->u0 == 0.1);
  WG_CHECK(wg_nl_param_scaled(e, 2) == 1);
  wg_nl_free(s);
  /* bad fields */
  e->order = 12;
  WG_CHECK_STATUS(wg_nl_check(e, &err), WG_EARG);
  WG_CHECK_MSG(&err, "field 'order' must be in 1..9, got 12");
  e->order = 3, e->k[3] = NAN;
  WG_CHECK_STATUS(wg_nl_check(e, &err), WG_EARG);
  WG_CHECK_MSG(&err, "field 'k3' must be finite, got nan");
  e->k[3] = 1.0, e->a[1] = 0.0;
  WG_CHECK_STATUS(wg_nl_check(e, &err), WG_EARG);
  WG_CHECK_MSG(&err, "is all zero");
  double d[2] = {1.0, INFINITY};
  need(wg_nl_set_d(e, d, &err), &err, "set_d");
  e->a[1] = 1.0;
  WG_CHECK_STATUS(wg_nl_check(e, &err), WG_EARG);
  WG_CHECK_MSG(&err, "field 'd[2]' must be finite, got inf");
  wg_nl_free(e);
}

static void test_freeplay(void) {
  wg_err err;
  wg_nl *e = mk(WG_NL_FREEPLAY, 2, 0);
  e->K = 3.0, e->delta = 0.2, e->u0 = 0.05, e->k_lin = 0.5;
  WG_CHECK_STATUS(wg_nl_check(e, &err), WG_OK);
  WG_CHECK_INT(wg_nl_nsw(e), 2);
  /* Dimitriadis 2008 Eq. 54 with the offset: above, inside, below the gap */
  WG_CHECK_NEAR(evF(e, 0.6, 0, 0, NULL, 1, 1), 3.0 * (0.6 - 0.05 - 0.2) - 0.5 * 0.6, 1e-15);
  WG_CHECK_NEAR(evF(e, 0.1, 0, 0, NULL, 1, 1), -0.5 * 0.1, 1e-15);
  WG_CHECK_NEAR(evF(e, -0.4, 0, 0, NULL, 1, 1), 3.0 * (-0.4 - 0.05 + 0.2) + 0.5 * 0.4, 1e-15);
  double g[2];
  wg_nl_switching(e, 0.1, 0.0, g);
  WG_CHECK_NEAR(g[0], 0.1 - 0.05 - 0.2, 1e-15);
  WG_CHECK_NEAR(g[1], 0.1 - 0.05 + 0.2, 1e-15);
  /* branch continuation: "above" modes inside the gap give the linear extension; "inside"
   * modes outside the gap give zero (plus -k_lin u) */
  int above[2] = {1, 1}, inside[2] = {-1, 1}, below[2] = {-1, -1};
  WG_CHECK_NEAR(evF(e, 0.1, 0, 0, above, 1, 1), 3.0 * (0.1 - 0.05 - 0.2) - 0.05, 1e-15);
  WG_CHECK_NEAR(evF(e, 0.1, 0, 0, below, 1, 1), 3.0 * (0.1 - 0.05 + 0.2) - 0.05, 1e-15);
  WG_CHECK_NEAR(evF(e, 0.6, 0, 0, inside, 1, 1), -0.3, 1e-15);
  fd_element(e, 0.6, 0.0, 0.0, NULL, 1, 1, "freeplay above");
  fd_element(e, -0.5, 0.0, 0.0, NULL, 1, 1, "freeplay below");
  fd_element(e, 0.0, 0.0, 0.0, NULL, 1, 1, "freeplay inside");
  fd_element(e, 0.1, 0.0, 0.0, above, 1, 1, "freeplay above-mode in gap");
  const char *nm[4];
  WG_CHECK_INT(wg_nl_param_names(e, nm, 4), 3);
  WG_CHECK(strcmp(nm[0], "K") == 0 && strcmp(nm[1], "delta") == 0 && strcmp(nm[2], "offset") == 0);
  e->delta = -0.01;
  WG_CHECK_STATUS(wg_nl_check(e, &err), WG_EARG);
  WG_CHECK_MSG(&err, "field 'delta' (half-gap) must be >= 0, got -0.01");
  wg_nl_free(e);
}

/* An independent piecewise-linear law: F(du) = f1 + integral of the slope from b_1. */
static double pwl_law(int nb, const double *b, const double *s, double f1, double du) {
  if (du < b[0]) return f1 + s[0] * (du - b[0]);
  double F = f1;
  for (int i = 1; i <= nb; i++) {
    double hi = i < nb ? b[i] : INFINITY, top = du < hi ? du : hi;
    if (top > b[i - 1]) F += s[i] * (top - b[i - 1]);
  }
  return F;
}

static void test_pwl(void) {
  wg_err err;
  wg_nl *e = mk(WG_NL_PWL, 3, 2);
  const double b[3] = {-1.0, 0.5, 2.0}, s[4] = {1.0, 2.0, -0.5, 3.0};
  e->nb = 3;
  memcpy(e->bp, b, sizeof b);
  memcpy(e->slope, s, sizeof s);
  e->f1 = 0.7, e->u0 = 0.1, e->k_lin = 0.25;
  WG_CHECK_STATUS(wg_nl_check(e, &err), WG_OK);
  WG_CHECK_INT(wg_nl_nsw(e), 3);
  const double us[] = {-2.3, -0.4, 1.1, 3.7, 0.1 - 1.0, 0.1 + 2.0};
  for (size_t i = 0; i < sizeof us / sizeof us[0]; i++) {
    double F = pwl_law(3, b, s, 0.7, us[i] - 0.1) - 0.25 * us[i];
    WG_CHECK_NEAR(evF(e, us[i], 0, 0, NULL, 1, 1), F, 1e-14);
  }
  for (int i = 0; i < 4; i++) fd_element(e, us[i], 0.0, 0.0, NULL, 1, 1, i == 0 ? "pwl region 0" : i == 1 ? "pwl region 1" : i == 2 ? "pwl region 2" : "pwl region 3");
  /* continuation: region-1 modes at a point of region 3 extend slope s_1 */
  int m1[3] = {1, -1, -1};
  double du = 3.7 - 0.1;
  WG_CHECK_NEAR(evF(e, 3.7, 0, 0, m1, 1, 1), 0.7 + 2.0 * (du + 1.0) - 0.25 * 3.7, 1e-14);
  fd_element(e, 3.7, 0.0, 0.0, m1, 1, 1, "pwl region-1 mode");
  const char *nm[8];
  WG_CHECK_INT(wg_nl_param_names(e, nm, 8), 5);
  WG_CHECK(strcmp(nm[0], "f1") == 0 && strcmp(nm[1], "s0") == 0 && strcmp(nm[4], "s3") == 0);
  e->bp[2] = 0.5;
  WG_CHECK_STATUS(wg_nl_check(e, &err), WG_EARG);
  WG_CHECK_MSG(&err, "breakpoints must increase, got bp[3] = 0.5 after bp[2] = 0.5");
  wg_nl_free(e);
}

static void test_friction(void) {
  wg_err err;
  wg_nl *e = mk(WG_NL_FRICTION, 2, 1);
  e->Fc = 2.0, e->vs = 0.3;
  WG_CHECK_INT(wg_nl_nsw(e), 0);
  WG_CHECK_NEAR(evF(e, 0.0, 0.1, 0, NULL, 1, 1), 2.0 * tanh(0.1 / 0.3), 1e-15);
  fd_element(e, 0.4, 0.1, 0.0, NULL, 1, 1, "friction tanh");
  e->vs = 0.0;
  WG_CHECK_INT(wg_nl_nsw(e), 1);
  WG_CHECK_NEAR(evF(e, 0.0, -0.1, 0, NULL, 1, 1), -2.0, 0.0);
  int plus = 1;
  WG_CHECK_NEAR(evF(e, 0.0, -0.1, 0, &plus, 1, 1), 2.0, 0.0); /* frozen branch */
  fd_element(e, 0.4, 0.1, 0.0, NULL, 1, 1, "friction sign");
  e->vs = -1.0;
  WG_CHECK_STATUS(wg_nl_check(e, &err), WG_EARG);
  WG_CHECK_MSG(&err, "field 'vs' (smoothing velocity) must be >= 0, got -1");
  wg_nl_free(e);
}

static void test_boucwen(void) {
  wg_err err;
  wg_nl *e = mk(WG_NL_BOUCWEN, 2, 0);
  e->bw_alpha = 0.3, e->bw_k = 5.0, e->bw_A = 1.2, e->bw_beta = 0.6, e->bw_gamma = 0.4;
  e->bw_n = 1.5;
  WG_CHECK_STATUS(wg_nl_check(e, &err), WG_OK);
  WG_CHECK_INT(wg_nl_nz(e), 1);
  WG_CHECK_INT(wg_nl_nsw(e), 1);
  /* the law as written in the literature: z' = v (A - (beta sign(v z) + gamma) |z|^n) */
  const double pts[4][3] = {{0.2, 0.7, 0.4}, {0.2, -0.7, 0.4}, {-0.1, 0.5, -0.3}, {0.0, -0.2, -0.6}};
  for (int i = 0; i < 4; i++) {
    double u = pts[i][0], v = pts[i][1], z = pts[i][2];
    double sg = (v * z > 0) - (v * z < 0);
    double Z = v * (1.2 - (0.6 * sg + 0.4) * pow(fabs(z), 1.5));
    double F = 0.3 * 5.0 * u + 0.7 * 5.0 * z;
    WG_CHECK_NEAR(evZ(e, u, v, z, NULL), Z, 1e-14);
    WG_CHECK_NEAR(evF(e, u, v, z, NULL, 1, 1), F, 1e-14);
    fd_element(e, u, v, z, NULL, 1, 1, "boucwen n=1.5");
  }
  e->bw_n = 1.0;
  fd_element(e, 0.2, 0.7, 0.4, NULL, 1, 1, "boucwen n=1");
  /* the |v| branch frozen: mode +1 at v < 0 continues sign(v) = +1 */
  int plus = 1;
  double v = -0.7, z = 0.4;
  WG_CHECK_NEAR(evZ(e, 0.0, v, z, &plus), v * (1.2 - (0.6 + 0.4) * z), 1e-14);
  fd_element(e, 0.0, v, z, &plus, 1, 1, "boucwen mode +1, v < 0");
  const char *nm[8];
  WG_CHECK_INT(wg_nl_param_names(e, nm, 8), 5);
  WG_CHECK(strcmp(nm[0], "alpha") == 0 && strcmp(nm[4], "gamma") == 0);
  e->bw_n = 0.5;
  WG_CHECK_STATUS(wg_nl_check(e, &err), WG_EARG);
  WG_CHECK_MSG(&err, "field 'nexp' must be >= 1, got 0.5");
  wg_nl_free(e);
}

static void test_stall(void) {
  wg_err err;
  wg_nl *e = mk(WG_NL_STALL, 2, 1);
  e->order = 3, e->k[2] = 0.1, e->k[3] = -2.0;
  double d[2] = {1.0, 0.3};
  need(wg_nl_set_d(e, d, &err), &err, "set_d");
  WG_CHECK_STATUS(wg_nl_check(e, &err), WG_OK);
  double U = 12.0, rho = 1.2, u = 0.15;
  WG_CHECK_NEAR(evF(e, u, 0, 0, NULL, U, rho), rho * U * U * (0.1 * u * u - 2.0 * u * u * u), 1e-13);
  fd_element(e, u, 0.3, 0.0, NULL, U, rho, "stall order 3");
  const char *nm[8];
  WG_CHECK_INT(wg_nl_param_names(e, nm, 8), 2);
  WG_CHECK(strcmp(nm[0], "c2") == 0 && strcmp(nm[1], "c3") == 0);
  e->relative = 1;
  WG_CHECK_STATUS(wg_nl_check(e, &err), WG_EARG);
  WG_CHECK_MSG(&err, "'relative' must be 0");
  e->relative = 0, e->order = 1;
  WG_CHECK_STATUS(wg_nl_check(e, &err), WG_EARG);
  WG_CHECK_MSG(&err, "field 'order' must be in 2..9, got 1");
  wg_nl_free(e);
}

/* }====================================================================== */

/* {====================================================================== composition */

/* Analytic Jacobian vs wg_system_jac_fd: |J - Jfd| <= 1e-6 (|J_ij| + max_j |J_ij|) (forward
 * differences are good to ~sqrt(eps) of the row's scale). */
static void check_jac(wg_system *s, const double *x, const char *label) {
  wg_err err;
  int nx = s->nx;
  double *J = calloc((size_t)nx * nx, sizeof *J), *Jf = calloc((size_t)nx * nx, sizeof *Jf);
  need(wg_system_jac(s, 0.0, x, J, &err), &err, "jac");
  need(wg_system_jac_fd(s, 0.0, x, Jf, &err), &err, "jac_fd");
  double worst = 0.0;
  for (int i = 0; i < nx; i++) {
    double row = 0.0;
    for (int j = 0; j < nx; j++) row = fmax(row, fabs(Jf[i + nx * j]));
    for (int j = 0; j < nx; j++) {
      double a = J[i + nx * j], b = Jf[i + nx * j], sc = fabs(b) + row;
      WG_CHECK_NEAR(a, b, 1e-6 * sc);
      if (sc > 0) worst = fmax(worst, fabs(a - b) / sc);
    }
  }
  fprintf(stderr, "  %-28s Jacobian vs FD: worst relative %.2g (%dx%d)\n", label, worst, nx, nx);
  free(J);
  free(Jf);
}

/* s->dfdp vs central differences of f in each parameter done here (h = 1e-5 max(|p|, 1)),
 * tolerance 1e-6 ||dfd||_inf. Skips the parameter index `skip` (-1: none). */
static void check_dfdp(wg_system *s, const double *x, int skip, const char *label) {
  wg_err err;
  int nx = s->nx;
  double *d = calloc((size_t)nx, sizeof *d), *fp = calloc((size_t)nx, sizeof *fp),
         *fm = calloc((size_t)nx, sizeof *fm);
  double worst = 0.0;
  int nmf = 0;
  for (int ip = 0; ip < s->np; ip++) {
    if (ip == skip) continue;
    /* a model field (mu, a, ...; no '.' in the name, after U, rho, mach) is differenced by
     * dfdp itself (after U, rho, mach and q): comparing it with differences here would check
     * nothing (the Lua spec
     * compares it with independently built model variants) */
    if (ip >= 4 && strchr(s->pname[ip], '.') == NULL) {
      nmf++;
      continue;
    }
    double p0 = s->p[ip], h = 1e-5 * fmax(fabs(p0), 1.0);
    need(wg_system_set_param(s, ip, p0 + h, &err), &err, "set +h");
    need(wg_system_f(s, 0.0, x, fp, &err), &err, "f+");
    need(wg_system_set_param(s, ip, p0 - h, &err), &err, "set -h");
    need(wg_system_f(s, 0.0, x, fm, &err), &err, "f-");
    need(wg_system_set_param(s, ip, p0, &err), &err, "restore");
    need(wg_system_dfdp(s, 0.0, x, ip, d, &err), &err, "dfdp");
    double nrm = 0.0, dm = 0.0;
    for (int i = 0; i < nx; i++) nrm = fmax(nrm, fabs(fp[i] - fm[i]) / (2 * h));
    for (int i = 0; i < nx; i++) {
      double c = (fp[i] - fm[i]) / (2 * h);
      WG_CHECK_NEAR(d[i], c, 1e-6 * nrm + 1e-13);
      dm = fmax(dm, fabs(d[i] - c));
    }
    if (nrm > 0) worst = fmax(worst, dm / nrm);
    if (nrm == 0.0) { /* a parameter f does not depend on here must give exactly 0 */
      for (int i = 0; i < nx; i++) WG_CHECK(d[i] == 0.0);
    }
  }
  fprintf(stderr, "  %-28s dfdp vs central FD over %d parameters: worst relative %.2g\n", label,
          s->np - (skip >= 0) - nmf, worst);
  free(d);
  free(fp);
  free(fm);
}

/* x' = A x_lin + G f computed here from the model for a given generalized force f (n). */
static void direct_f(const wg_model *m, double U, double rho, const double *x, const double *f,
                     double *out) {
  wg_err err;
  int nx = m->nx, n = m->n;
  wg_mat *A = M(nx, nx, WG_REAL), *G = M(nx, n, WG_REAL);
  need(wg_model_a(m, U, rho, 0.0, A, &err), &err, "A");
  need(wg_model_g(m, U, rho, 0.0, G, &err), &err, "G");
  for (int i = 0; i < nx; i++) {
    double t = 0.0;
    for (int j = 0; j < nx; j++) t += WG_AT(A, i, j) * x[j];
    for (int j = 0; j < n; j++) t += WG_AT(G, i, j) * f[j];
    out[i] = t;
  }
}

static double maxdiff(int n, const double *a, const double *b, double *scale) {
  double d = 0.0, s = 0.0;
  for (int i = 0; i < n; i++) {
    d = fmax(d, fabs(a[i] - b[i]));
    s = fmax(s, fabs(b[i]));
  }
  if (scale) *scale = s;
  return d;
}

static void test_compose_lee(void) {
  wg_err err;
  wg_section_params p;
  section_lee(&p);
  wg_model *m = wg_section_new(&p, &err);
  need(m ? WG_OK : err.status, &err, "Lee section");
  double ka = WG_AT(m->K, 1, 1), kh = WG_AT(m->K, 0, 0);

  /* Lee's cubic pitch spring, beta_alpha = 80 relative to the linear pitch stiffness */
  wg_nl *cub = mk(WG_NL_POLY, 2, 1);
  cub->order = 3, cub->k[3] = 80.0, cub->relative = 1;
  snprintf(cub->name, sizeof cub->name, "cubic");
  const wg_nl *one[1] = {cub};
  double U = 5.0;
  wg_system *s1 = wg_system_model(m, 1, one, U, 1.0, 0.0, &err);
  need(s1 ? WG_OK : err.status, &err, "compose cubic");
  WG_CHECK_INT(s1->nx, 8);
  WG_CHECK_INT(s1->n2, 2);
  WG_CHECK_INT(s1->nsw, 0);
  /* U, rho, mach, q, the section's 7 fields (mu, a, x_alpha, r_alpha, omega_ratio, zeta_h,
   * zeta_alpha), cubic.k1, cubic.k2, cubic.k3 */
  WG_CHECK_INT(s1->np, 4 + 7 + 3);
  WG_CHECK(strcmp(s1->pname[3], "q") == 0);
  WG_CHECK_NEAR(s1->p[3], 0.5 * 1.0 * U * U, 1e-15);
  WG_CHECK(strcmp(s1->pname[4], "mu") == 0 && strcmp(s1->pname[10], "zeta_alpha") == 0);
  WG_CHECK_NEAR(s1->p[4], 100.0, 0.0);
  WG_CHECK(strcmp(s1->pname[11], "cubic.k1") == 0 && strcmp(s1->pname[13], "cubic.k3") == 0);
  WG_CHECK_NEAR(s1->p[13], 80.0, 0.0);
  WG_CHECK_NEAR(s1->p[11], 0.0, 0.0);
  double x[9], dx[9], ref[9], f[2];
  srand(12345);
  for (int i = 0; i < 9; i++) x[i] = 0.2 * ((double)rand() / RAND_MAX - 0.5);
  need(wg_system_f(s1, 0.0, x, dx, &err), &err, "f");
  f[0] = 0.0, f[1] = -ka * 80.0 * x[1] * x[1] * x[1];
  direct_f(m, U, 1.0, x, f, ref);
  double sc, dmax = maxdiff(8, dx, ref, &sc);
  fprintf(stderr, "  lee cubic: |f - (A x + G(-80 k_a alpha^3 e_a))| = %.3g (scale %.3g)\n", dmax, sc);
  WG_CHECK(dmax <= 1e-13 * sc);
  /* Alin is the padded A */
  wg_mat *A = M(8, 8, WG_REAL);
  need(wg_model_a(m, U, 1.0, 0.0, A, &err), &err, "A");
  WG_CHECK(s1->Alin != NULL && memcmp(s1->Alin, A->data, 64 * sizeof(double)) == 0);
  /* set/get: k3 -> 40 changes the element copy and f; U -> 6 rebuilds A */
  int ik = wg_system_param_index(s1, "cubic.k3");
  WG_CHECK_INT(ik, 13);
  need(wg_system_set_param(s1, ik, 40.0, &err), &err, "set k3");
  WG_CHECK_NEAR(wg_system_model_element(s1, 0)->k[3], 40.0, 0.0);
  WG_CHECK(wg_system_model_element(s1, 0)->relative == 1);
  WG_CHECK(wg_system_model_element(s1, 1) == NULL);
  need(wg_system_set_param(s1, wg_system_param_index(s1, "U"), 6.0, &err), &err, "set U");
  need(wg_system_f(s1, 0.0, x, dx, &err), &err, "f");
  f[1] = -ka * 40.0 * x[1] * x[1] * x[1];
  direct_f(m, 6.0, 1.0, x, f, ref);
  dmax = maxdiff(8, dx, ref, &sc);
  WG_CHECK(dmax <= 1e-13 * sc);
  WG_CHECK_STATUS(wg_system_set_param(s1, 0, -1.0, &err), WG_EARG);
  WG_CHECK_MSG(&err, "speed U must be >= 0, got -1");
  WG_CHECK_NEAR(s1->p[0], 6.0, 0.0); /* restored */
  wg_system_free(s1);

  /* + a freeplay in plunge (relative, K = k_h) and a Bouc-Wen element in pitch */
  wg_nl *fp = mk(WG_NL_FREEPLAY, 2, 0);
  fp->K = 1.0, fp->delta = 0.05, fp->relative = 1;
  snprintf(fp->name, sizeof fp->name, "freeplay");
  wg_nl *bw = mk(WG_NL_BOUCWEN, 2, 1);
  bw->bw_alpha = 0.5, bw->bw_k = 0.3, bw->bw_A = 1.0, bw->bw_beta = 0.5, bw->bw_gamma = 0.3;
  bw->bw_n = 1.5, bw->relative = 1;
  snprintf(bw->name, sizeof bw->name, "hyst");
  const wg_nl *three[3] = {cub, fp, bw};
  wg_system *s = wg_system_model(m, 3, three, U, 1.0, 0.0, &err);
  need(s ? WG_OK : err.status, &err, "compose lee");
  WG_CHECK_INT(s->nx, 9);
  WG_CHECK_INT(s->nsw, 3);
  WG_CHECK_INT(s->np, 4 + 7 + 3 + 3 + 5);
  WG_CHECK(strcmp(s->pname[14], "freeplay.K") == 0 && strcmp(s->pname[21], "hyst.gamma") == 0);
  x[0] = 0.2, x[1] = 0.1, x[2] = 0.05, x[3] = -0.2, x[8] = 0.3; /* plunge above the gap */
  /* f against the forces written out here */
  need(wg_system_f(s, 0.0, x, dx, &err), &err, "f");
  double z = x[8], v = x[3];
  f[0] = -kh * (x[0] - 0.05);
  f[1] = -ka * 80.0 * pow(x[1], 3) - (0.5 * 0.3 * ka * x[1] + 0.5 * 0.3 * ka * z);
  direct_f(m, U, 1.0, x, f, ref);
  ref[8] = v * (1.0 - (0.5 * (v * z > 0 ? 1 : -1) + 0.3) * pow(fabs(z), 1.5));
  dmax = maxdiff(9, dx, ref, &sc);
  fprintf(stderr, "  lee cubic+freeplay+boucwen: |f - direct| = %.3g (scale %.3g)\n", dmax, sc);
  WG_CHECK(dmax <= 1e-13 * sc);
  check_jac(s, x, "lee cubic+freeplay+boucwen");
  /* mach: the section refuses Mach != 0, and says so */
  double d9[9];
  WG_CHECK_STATUS(wg_system_dfdp(s, 0.0, x, 2, d9, &err), WG_EUNSUPPORTED);
  WG_CHECK_MSG(&err, "Mach must be 0");
  check_dfdp(s, x, 2, "lee cubic+freeplay+boucwen");
  /* the freeplay's half-gap cannot go negative: refused, value kept */
  int idel = wg_system_param_index(s, "freeplay.delta");
  WG_CHECK_STATUS(wg_system_set_param(s, idel, -0.01, &err), WG_EARG);
  WG_CHECK_MSG(&err, "'delta' (half-gap) must be >= 0, got -0.01");
  WG_CHECK_NEAR(s->p[idel], 0.05, 0.0);
  WG_CHECK_NEAR(wg_system_model_element(s, 1)->delta, 0.05, 0.0);
  wg_system_free(s);

  /* bad inputs: an element for 3 coordinates; a model without a time-domain form */
  wg_nl *e3 = mk(WG_NL_POLY, 3, 0);
  e3->k[3] = 1.0;
  const wg_nl *bad[2] = {cub, e3};
  WG_CHECK(wg_system_model(m, 2, bad, U, 1.0, 0.0, &err) == NULL);
  WG_CHECK(err.status == WG_EDIM);
  WG_CHECK_MSG(&err, "element 2 ('poly') is for 3 coordinates but the section2 model has 2");
  wg_section_params pt = p;
  pt.aero = WG_SECTION_THEODORSEN;
  wg_model *mt = wg_section_new(&pt, &err);
  WG_CHECK(wg_system_model(mt, 1, one, U, 1.0, 0.0, &err) == NULL);
  WG_CHECK(err.status == WG_EUNSUPPORTED);
  WG_CHECK_MSG(&err, "the section2 model has no time-domain state-space form");
  fp->delta = -1.0;
  const wg_nl *badfp[1] = {fp};
  WG_CHECK(wg_system_model(m, 1, badfp, U, 1.0, 0.0, &err) == NULL);
  WG_CHECK(err.status == WG_EARG);
  WG_CHECK_MSG(&err, "element 'freeplay' (freeplay): field 'delta' (half-gap) must be >= 0, got -1");
  wg_nl_free(e3);
  wg_model_free(mt);
  wg_nl_free(cub);
  wg_nl_free(fp);
  wg_nl_free(bw);
  wg_model_free(m);
}

static void test_compose_freeplay_modes(void) {
  wg_err err;
  wg_section_params p;
  section_lee(&p);
  wg_model *m = wg_section_new(&p, &err);
  need(m ? WG_OK : err.status, &err, "Lee section");
  wg_nl *f1 = mk(WG_NL_FREEPLAY, 2, 0), *f2 = mk(WG_NL_FREEPLAY, 2, 1);
  f1->K = 0.02, f1->delta = 0.05;
  f2->K = 0.3, f2->delta = 0.02;
  const wg_nl *el[2] = {f1, f2};
  double U = 4.0;
  wg_system *s = wg_system_model(m, 2, el, U, 1.0, 0.0, &err);
  need(s ? WG_OK : err.status, &err, "compose two freeplays");
  WG_CHECK_INT(s->nsw, 4);
  WG_CHECK_INT(s->np, 10 + m->nfields); /* the model's fields sit after U, rho, mach, q */
  const char *want[10] = {"U", "rho", "mach", "q", "freeplay.K", "freeplay.delta",
                          "freeplay.offset", "freeplay#2.K", "freeplay#2.delta",
                          "freeplay#2.offset"};
  for (int i = 0; i < 10; i++)
    WG_CHECK(strcmp(s->pname[i < 4 ? i : i + m->nfields], want[i]) == 0);
  WG_CHECK(strcmp(wg_system_model_element(s, 1)->name, "freeplay#2") == 0);
  double x[8] = {0.01, 0.005, 0.1, -0.3, 0.01, -0.02, 0.03, 0.004}, g[4], dx[8], ref[8];
  need(wg_system_sw(s, 0.0, x, g, &err), &err, "sw");
  WG_CHECK_NEAR(g[0], 0.01 - 0.05, 1e-16);
  WG_CHECK_NEAR(g[1], 0.01 + 0.05, 1e-16);
  WG_CHECK_NEAR(g[2], 0.005 - 0.02, 1e-16);
  WG_CHECK_NEAR(g[3], 0.005 + 0.02, 1e-16);
  need(wg_system_sync_modes(s, 0.0, x, &err), &err, "sync");
  WG_CHECK(s->mode[0] == -1 && s->mode[1] == 1 && s->mode[2] == -1 && s->mode[3] == 1);
  /* both inside their gaps: f = A x */
  double f[2] = {0.0, 0.0};
  s->use_modes = 1;
  need(wg_system_f(s, 0.0, x, dx, &err), &err, "f");
  direct_f(m, U, 1.0, x, f, ref);
  double sc;
  WG_CHECK(maxdiff(8, dx, ref, &sc) <= 1e-14 * sc);
  /* element 2 frozen on its upper branch: its linear extension K2 (alpha - delta2), while
   * element 1 (modes 0, 1) stays inside */
  s->mode[2] = 1;
  need(wg_system_f(s, 0.0, x, dx, &err), &err, "f");
  f[1] = -0.3 * (0.005 - 0.02);
  direct_f(m, U, 1.0, x, f, ref);
  double dm = maxdiff(8, dx, ref, &sc);
  fprintf(stderr, "  two freeplays, modes (-1,+1,+1,+1): |f - direct| = %.3g (scale %.3g)\n", dm, sc);
  WG_CHECK(dm <= 1e-14 * sc);
  check_jac(s, x, "two freeplays, frozen modes");
  check_dfdp(s, x, 2, "two freeplays, frozen modes");
  /* element 1 frozen below, element 2 back inside */
  s->mode[0] = -1, s->mode[1] = -1, s->mode[2] = -1, s->mode[3] = 1;
  need(wg_system_f(s, 0.0, x, dx, &err), &err, "f");
  f[0] = -0.02 * (0.01 + 0.05), f[1] = 0.0;
  direct_f(m, U, 1.0, x, f, ref);
  WG_CHECK(maxdiff(8, dx, ref, &sc) <= 1e-14 * sc);
  /* use_modes = 0: the state picks (both inside) whatever the modes say */
  s->use_modes = 0;
  need(wg_system_f(s, 0.0, x, dx, &err), &err, "f");
  f[0] = f[1] = 0.0;
  direct_f(m, U, 1.0, x, f, ref);
  WG_CHECK(maxdiff(8, dx, ref, &sc) <= 1e-14 * sc);
  wg_system_free(s);

  /* friction: v_s may not cross 0 in a composed system */
  wg_nl *fr = mk(WG_NL_FRICTION, 2, 0);
  fr->Fc = 0.01, fr->vs = 0.1;
  const wg_nl *el1[1] = {fr};
  s = wg_system_model(m, 1, el1, U, 1.0, 0.0, &err);
  need(s ? WG_OK : err.status, &err, "compose friction");
  WG_CHECK_STATUS(wg_system_set_param(s, wg_system_param_index(s, "friction.vs"), 0.0, &err), WG_EARG);
  WG_CHECK_MSG(&err, "cannot move between 0 and > 0");
  need(wg_system_set_param(s, wg_system_param_index(s, "friction.vs"), 0.2, &err), &err, "vs");
  WG_CHECK_NEAR(wg_system_model_element(s, 0)->vs, 0.2, 0.0);
  check_jac(s, x, "section + friction");
  check_dfdp(s, x, 2, "section + friction");
  wg_system_free(s);
  wg_nl_free(fr);
  /* a long name that does not fit a parameter name */
  snprintf(f1->name, sizeof f1->name, "a_very_long_element_name_xxxxx");
  const wg_nl *el2[1] = {f1};
  WG_CHECK(wg_system_model(m, 1, el2, U, 1.0, 0.0, &err) == NULL);
  WG_CHECK_MSG(&err, "is longer than 31 characters");
  wg_nl_free(f1);
  wg_nl_free(f2);
  wg_model_free(m);
}

static void test_compose_nata_stall(void) {
  wg_err err;
  wg_nata_params np;
  wg_nata_defaults(&np);
  np.span = 0.6;
  wg_model *m = wg_nata_new(&np, &err);
  need(m ? WG_OK : err.status, &err, "nata");
  /* L = rho U^2 b s c_la (a_eff - c_s a_eff^3), M = rho U^2 b^2 s c_ma (a_eff - c_s a_eff^3):
   * the cubic part as a STALL element, F = rho U^2 c_s u^3, w = s (-b c_la, b^2 c_ma) */
  double cs = 1.8, b = np.b, a = np.a, s = np.span;
  wg_nl *st = mk(WG_NL_STALL, 2, 1);
  st->order = 3, st->k[3] = cs;
  double d[2] = {1.0, (0.5 - a) * b}, w[2] = {-s * b * np.c_l_alpha, s * b * b * np.c_m_alpha};
  need(wg_nl_set_d(st, d, &err), &err, "d");
  need(wg_nl_set_w(st, w, &err), &err, "w");
  const wg_nl *el[1] = {st};
  double U = 9.0, rho = 1.225;
  wg_system *sys = wg_system_model(m, 1, el, U, rho, 0.0, &err);
  need(sys ? WG_OK : err.status, &err, "compose nata");
  WG_CHECK_INT(sys->nx, 4);
  WG_CHECK_INT(m->nfields, 13);
  WG_CHECK(strcmp(sys->pname[4 + 13], "stall.c2") == 0 && strcmp(sys->pname[5 + 13], "stall.c3") == 0);
  double x[4] = {0.01, 0.08, -0.05, 0.6}, dx[4], ref[4], f[2];
  need(wg_system_f(sys, 0.0, x, dx, &err), &err, "f");
  double ae = x[1] + x[2] / U + (0.5 - a) * b * x[3] / U, c3 = cs * ae * ae * ae;
  f[0] = rho * U * U * b * s * np.c_l_alpha * c3;      /* -L_nl */
  f[1] = -rho * U * U * b * b * s * np.c_m_alpha * c3; /* M_nl */
  direct_f(m, U, rho, x, f, ref);
  double sc, dm = maxdiff(4, dx, ref, &sc);
  fprintf(stderr, "  nata stall: |f - (A x + G (-L_nl, M_nl))| = %.3g (scale %.3g)\n", dm, sc);
  WG_CHECK(dm <= 1e-13 * sc);
  check_jac(sys, x, "nata + stall");
  check_dfdp(sys, x, -1, "nata + stall"); /* mach too: nata ignores it (dfdp = 0) */
  /* U = 0 is refused when an element has a rate term */
  WG_CHECK_STATUS(wg_system_set_param(sys, 0, 0.0, &err), WG_EARG);
  WG_CHECK_MSG(&err, "must be > 0 when an element has a rate term d");
  wg_system_free(sys);
  wg_nl_free(st);
  wg_model_free(m);
}

/* RFA model (Roger) + cubic: the composition works for any model with A and G. */
static void test_compose_rfa(void) {
  wg_err err;
  wg_section_params p;
  section_lee(&p);
  p.aero = WG_SECTION_THEODORSEN;
  wg_model *mt = wg_section_new(&p, &err);
  need(mt ? WG_OK : err.status, &err, "section");
  enum { NK = 10 };
  double k[NK];
  wg_mat *Q[NK];
  for (int l = 0; l < NK; l++) {
    k[l] = 0.15 * l;
    Q[l] = M(2, 2, WG_COMPLEX);
    need(wg_model_q(mt, k[l], 0.0, Q[l], &err), &err, "Q");
  }
  wg_rfa_opts o;
  wg_rfa_opts_default(&o);
  wg_rfa *fit = NULL;
  need(wg_rfa_fit(WG_RFA_ROGER, NK, k, (const wg_mat *const *)Q, &o, &fit, &err), &err, "fit");
  wg_model *m = wg_rfa_model(mt, fit, &err);
  need(m ? WG_OK : err.status, &err, "rfa model");
  wg_nl *cub = mk(WG_NL_POLY, 2, 1);
  cub->k[3] = 80.0, cub->relative = 1;
  const wg_nl *el[1] = {cub};
  wg_system *s = wg_system_model(m, 1, el, 5.0, 1.0, 0.0, &err);
  need(s ? WG_OK : err.status, &err, "compose rfa");
  double x[8] = {0.03, 0.1, -0.02, 0.2, 0.01, 0.02, -0.01, 0.005};
  check_jac(s, x, "rfa roger + cubic");
  check_dfdp(s, x, -1, "rfa roger + cubic");
  wg_system_free(s);
  wg_nl_free(cub);
  wg_model_free(m);
  wg_rfa_free(fit);
  wg_model_free(mt);
}

/* }====================================================================== */

int main(void) {
  test_g_models();
  test_poly();
  test_freeplay();
  test_pwl();
  test_friction();
  test_boucwen();
  test_stall();
  test_compose_lee();
  test_compose_freeplay_modes();
  test_compose_nata_stall();
  test_compose_rfa();
  for (int i = 0; i < npool; i++) wg_mat_free(pool[i]);
  return wg_test_report("test_nl");
}
