/* Unit tests of Theodorsen's function, the flap T-functions, the Wagner lag approximation and
 * the typical-section models (engine/aero/theodorsen.c, engine/model/section.c). Every
 * expected value is independent of the code under test: published tables, asymptotic
 * expansions, quadratures of thin-airfoil weight functions written out here, the coefficients
 * of Lee et al.'s 8-state system written out here from the seed-000 appendix, and kinematic
 * identities (a flap hinged at the leading edge is a pitch about the leading edge). */
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include "wagner/aero.h"
#include "wagner/section.h"
#include "wg_test.h"

#define PI 3.14159265358979323846

static wg_mat *pool[256];
static int npool = 0;
static wg_mat *M(int m, int n, wg_kind k) {
  wg_mat *A = wg_mat_new(m, n, k, NULL);
  if (A == NULL || npool == (int)(sizeof pool / sizeof pool[0])) {
    fprintf(stderr, "test_section: out of memory\n");
    exit(2);
  }
  return pool[npool++] = A;
}

/* {====================================================================== Theodorsen's C(k) */

static double complex theo(double k) {
  double complex C = NAN;
  wg_err err;
  if (wg_aero_theodorsen(k, &C, &err) != WG_OK) fprintf(stderr, "theodorsen(%g): %s\n", k, err.msg);
  return C;
}

static void test_theodorsen_table(void) {
  /* Theodorsen's function to four decimals, as tabulated by Theodorsen (NACA Report 496,
   * 1935) and reprinted in Bisplinghoff, Ashley & Halfman, "Aeroelasticity" (1955),
   * Table 5-1 (F = Re C, G = Im C). Tolerance 1e-4: half a unit of the fourth decimal for
   * the rounding, plus as much again for the hand computation of the 1935 table. */
  static const double tab[][3] = {
      {0.05, 0.9090, -0.1306}, {0.10, 0.8319, -0.1723}, {0.20, 0.7276, -0.1886},
      {0.30, 0.6650, -0.1793}, {0.40, 0.6250, -0.1650}, {0.50, 0.5979, -0.1507},
      {0.60, 0.5788, -0.1378}, {0.80, 0.5541, -0.1165}, {1.00, 0.5394, -0.1003},
      {1.50, 0.5210, -0.0736}, {2.00, 0.5129, -0.0577}, {4.00, 0.5037, -0.0305},
      {10.0, 0.5006, -0.0124},
  };
  for (size_t i = 0; i < sizeof tab / sizeof tab[0]; i++) {
    double complex C = theo(tab[i][0]);
    WG_CHECK_NEAR(creal(C), tab[i][1], 1e-4);
    WG_CHECK_NEAR(cimag(C), tab[i][2], 1e-4);
  }
}

static void test_theodorsen_limits(void) {
  WG_CHECK_CNEAR(theo(0.0), 1.0, 0.0);
  /* small k (from the series of the Bessel functions): F = 1 - pi k/2 + O(k^2 ln^2 k),
   * G = k (ln(k/2) + gamma) + O(k^2 ln k); at k = 1e-6 the remainders are < 1e-9 */
  const double gamma = 0.57721566490153286;
  double k = 1e-6;
  double complex C = theo(k);
  WG_CHECK_NEAR(creal(C), 1.0 - PI * k / 2.0, 1e-9);
  WG_CHECK_NEAR(cimag(C), k * (log(k / 2.0) + gamma), 1e-9);
  /* tiny k: where Y1 overflows the products (k < 1e-154) and Y1 itself (k < 1e-308) */
  WG_CHECK_CNEAR(theo(1e-200), 1.0, 1e-15);
  WG_CHECK_CNEAR(theo(5e-320), 1.0, 1e-15);
  /* large k (Hankel asymptotics H_n^(2) ~ sqrt(2/(pi k)) e^{-i(k - n pi/2 - pi/4)}
   * (1 - i(4n^2 - 1)/(8k))): C = 1/2 - i/(8k) + O(1/k^2) */
  WG_CHECK_CNEAR(theo(1e3), CMPLX(0.5, -1.0 / 8e3), 1e-6);
  WG_CHECK_CNEAR(theo(1e6), CMPLX(0.5, -1.0 / 8e6), 1e-10);
  WG_CHECK_CNEAR(theo(1e300), 0.5, 1e-10);
  /* bad input */
  wg_err err;
  double complex z;
  WG_CHECK_STATUS(wg_aero_theodorsen(-0.5, &z, &err), WG_EARG);
  WG_CHECK_MSG(&err, "reduced frequency k must be finite and >= 0, got -0.5");
  WG_CHECK_STATUS(wg_aero_theodorsen(NAN, &z, &err), WG_EARG);
  WG_CHECK_STATUS(wg_aero_theodorsen(INFINITY, &z, &err), WG_EARG);
  WG_CHECK_MSG(&err, "got inf");
}

static void test_jones(void) {
  wg_wagner_coeffs J = wg_wagner_jones();
  WG_CHECK_NEAR(J.A1, 0.165, 0.0);
  WG_CHECK_NEAR(J.b1, 0.0455, 0.0);
  WG_CHECK_NEAR(J.A2, 0.335, 0.0);
  WG_CHECK_NEAR(J.b2, 0.3, 0.0);
  /* Wagner's function starts at half its final value (phi(0) = 1/2, phi(inf) = 1) */
  WG_CHECK_NEAR(wg_wagner_phi(&J, 0.0), 0.5, 1e-15);
  WG_CHECK_NEAR(wg_wagner_phi(&J, 1e4), 1.0, 1e-15);
  WG_CHECK_NEAR(wg_wagner_phi(&J, 10.0), 1.0 - 0.165 * exp(-0.455) - 0.335 * exp(-3.0), 1e-15);
  /* the frequency response of an indicial response is ik times its Laplace transform at
   * s = ik: C(k) = ik int_0^inf phi(s) e^{-iks} ds = 1 + ik int_0^inf (phi(s) - 1) e^{-iks} ds,
   * the integral by the trapezoidal rule (the integrand decays like e^{-b1 s}; truncated at
   * s = 1500, e^{-68}; step 0.0025, error ~ (h k)^2 / 12 < 1e-6) */
  {
    const double ks[] = {0.05, 0.3, 1.2};
    for (int t = 0; t < 3; t++) {
      double k = ks[t], h = 0.0025;
      double complex sum = 0.0;
      int N = 600000;
      for (int i = 0; i <= N; i++) {
        double s = i * h;
        double complex f = (wg_wagner_phi(&J, s) - 1.0) * cexp(CMPLX(0.0, -k * s));
        sum += (i == 0 || i == N ? 0.5 : 1.0) * f * h;
      }
      WG_CHECK_CNEAR(wg_theodorsen_lag(&J, k), 1.0 + CMPLX(0.0, k) * sum, 2e-6);
    }
  }
  /* Jones' approximation against the exact C(k): the classical accuracy of the two-lag fit
   * is about 1.5% of |C| (its largest error, |dC| = 0.0145, is near k = 0.4); a grid of k
   * must stay within 0.016, and the two must differ (the comparison can fail) */
  double worst = 0.0, kworst = 0.0;
  for (int i = 0; i <= 2000; i++) {
    double k = i * 0.005;
    double d = cabs(wg_theodorsen_lag(&J, k) - theo(k));
    if (d > worst) worst = d, kworst = k;
  }
  WG_CHECK(worst < 0.016);
  WG_CHECK(worst > 0.010);
  WG_CHECK(kworst > 0.2 && kworst < 0.6);
  WG_CHECK_CNEAR(wg_theodorsen_lag(&J, 0.0), 1.0, 1e-15);
  WG_CHECK_CNEAR(wg_theodorsen_lag(&J, 1e9), 0.5, 1e-9);
  /* checks */
  wg_err err;
  wg_wagner_coeffs bad = J;
  bad.b2 = -0.3;
  WG_CHECK_STATUS(wg_wagner_check(&bad, &err), WG_EARG);
  WG_CHECK_MSG(&err, "Wagner coefficient b2 must be > 0 (a decaying lag), got -0.3");
  bad = J;
  bad.A1 = NAN;
  WG_CHECK_STATUS(wg_wagner_check(&bad, &err), WG_EARG);
  WG_CHECK_MSG(&err, "Wagner coefficient A1 must be finite");
  WG_CHECK_STATUS(wg_wagner_check(&J, &err), WG_OK);
}

/* }====================================================================== */

/* {====================================================================== T-functions */

/* int_{c}^{1} w(x) g(x) dx for the weights w = sqrt((1+x)/(1-x)) or sqrt((1-x)/(1+x)) of
 * thin-airfoil theory, by the substitution x = cos(theta), under which w dx becomes
 * (1 + x) dtheta or (1 - x) dtheta (no end singularity), and composite Simpson. The functions
 * below are the integrands in theta. */
static double quad(double c, double (*g)(double x, double c)) {
  double t1 = acos(c); /* theta from 0 (x = 1) to acos(c) (x = c) */
  int N = 2000;
  double h = t1 / N, s = 0.0;
  for (int i = 0; i <= N; i++) {
    double x = cos(i * h);
    s += (i == 0 || i == N ? 1.0 : (i % 2 ? 4.0 : 2.0)) * g(x, c);
  }
  return s * h / 3.0;
}
static double w_kutta(double x, double c) { (void)c; return 1.0 + x; }
static double w_kutta_arm(double x, double c) { return (x - c) * (1.0 + x); }
static double w_lift_arm(double x, double c) { return (x - c) * (1.0 - x); }

static void test_tfunctions(void) {
  double T[15];
  wg_err err;
  /* c = 1: a flap of zero chord has no aerodynamic effect; only T14 = 1/16 + a c/2 remains */
  WG_CHECK_STATUS(wg_aero_tfunctions(1.0, -0.4, T, &err), WG_OK);
  for (int i = 1; i <= 13; i++) WG_CHECK_NEAR(T[i], 0.0, 1e-15);
  WG_CHECK_NEAR(T[14], 1.0 / 16.0 - 0.2, 1e-15);
  /* c = -1 (hinge at the leading edge): arccos(-1) = pi, sqrt(1 - c^2) = 0 */
  double a = 0.3;
  WG_CHECK_STATUS(wg_aero_tfunctions(-1.0, a, T, &err), WG_OK);
  const double c1[15] = {0,     -PI,   -PI * PI, -9.0 / 8.0 * PI * PI, -PI, -PI * PI, -PI * PI,
                         -9.0 / 8.0 * PI, -PI, -a * PI / 2.0, PI, 3.0 * PI, PI,
                         0.5 * (9.0 / 8.0 * PI - (1.0 + a) * PI), 1.0 / 16.0 - a / 2.0};
  for (int i = 1; i <= 14; i++) WG_CHECK_NEAR(T[i], c1[i], 1e-13);
  /* c = 0 (half-chord flap), by hand from Theodorsen's definitions */
  WG_CHECK_STATUS(wg_aero_tfunctions(0.0, a, T, &err), WG_OK);
  WG_CHECK_NEAR(T[1], -2.0 / 3.0, 1e-15);
  WG_CHECK_NEAR(T[3], -PI * PI / 32.0 - 0.5, 1e-15);
  WG_CHECK_NEAR(T[4], -PI / 2.0, 1e-15);
  WG_CHECK_NEAR(T[5], -1.0 - PI * PI / 4.0, 1e-15);
  WG_CHECK_NEAR(T[7], -PI / 16.0, 1e-15);
  WG_CHECK_NEAR(T[8], -1.0 / 3.0, 1e-15);
  WG_CHECK_NEAR(T[10], 1.0 + PI / 2.0, 1e-15);
  WG_CHECK_NEAR(T[11], 2.0 + PI / 2.0, 1e-15);
  WG_CHECK_NEAR(T[12], 2.0 - PI / 2.0, 1e-15);
  /* The circulatory terms are weighted integrals of thin-airfoil theory, evaluated here by
   * quadrature for several hinges:
   *  - the flap's contribution to the Kutta-condition (three-quarter-chord) normalwash,
   *    (1/pi) int_c^1 sqrt((1+x)/(1-x)) w(x) dx, is  T10/pi  per unit V beta and
   *    T11/(2 pi)  per unit b beta' (w = (x - c) b beta');
   *  - the hinge moment of the circulatory (flat-plate) lift distribution
   *    ~ sqrt((1-x)/(1+x)) is  -T12/(2 pi) b  per unit lift, i.e.
   *    T12/(2 pi) = (1/pi) int_c^1 sqrt((1-x)/(1+x)) (x - c) dx.
   * Glauert's steady flap results (R&M 1095, 1927): C_L,beta = 2 T10 and
   * C_m,c/4,beta = -(T4 + T10)/2 = -(1/2)(1 + c) sqrt(1 - c^2). */
  const double cs[] = {-0.6, -0.2, 0.0, 0.3, 0.5, 0.8};
  for (size_t i = 0; i < sizeof cs / sizeof cs[0]; i++) {
    double c = cs[i];
    WG_CHECK_STATUS(wg_aero_tfunctions(c, a, T, &err), WG_OK);
    WG_CHECK_NEAR(T[10] / PI, quad(c, w_kutta) / PI, 1e-10);
    WG_CHECK_NEAR(T[11] / (2.0 * PI), quad(c, w_kutta_arm) / PI, 1e-10);
    WG_CHECK_NEAR(T[12] / (2.0 * PI), quad(c, w_lift_arm) / PI, 1e-10);
    WG_CHECK_NEAR(-(T[4] + T[10]) / 2.0, -0.5 * (1.0 + c) * sqrt(1.0 - c * c), 1e-14);
    WG_CHECK_NEAR(T[6], T[2], 0.0);
    WG_CHECK_NEAR(T[13], 0.5 * (-T[7] - (c - a) * T[1]), 1e-15);
  }
  WG_CHECK_STATUS(wg_aero_tfunctions(1.5, 0.0, T, &err), WG_EARG);
  WG_CHECK_MSG(&err, "flap hinge c must be in [-1, 1] (semi-chords from mid-chord), got 1.5");
}

/* }====================================================================== */

/* {====================================================================== section models */

/* The 8-state system of Lee, Jiang & Wong (1999) / Lee, Price & Wong (1999), Eq. 47 and the
 * appendix of Dimitriadis 2008 (Dimitriadis 2008), written out independently: in the nondimensional
 * time s = V t / b with y = (xi, alpha, xi', alpha', w1, w2, w3, w4),
 *   [c0 c1; d0 d1] y'' + [c2 c3; d2 d3] y' + [c4 + c10, c5; d4, d5 + d10] y
 *     + [c6 .. c9; d6 .. d9] w = 0,
 *   w1' = alpha - e1 w1, w2' = alpha - e2 w2, w3' = xi - e1 w3, w4' = xi - e2 w4. */
static void lee_matrix(double mu, double a, double xa, double ra, double wbar, double zx,
                       double za, double U, double p1, double e1, double p2, double e2,
                       double A[8][8]) {
  double r2 = ra * ra, ph0 = 1.0 - p1 - p2, se = e1 * p1 + e2 * p2, ha = 0.5 - a;
  double c0 = 1.0 + 1.0 / mu, c1 = xa - a / mu;
  double c2 = 2.0 * zx * wbar / U + 2.0 * ph0 / mu;
  double c3 = (1.0 + (1.0 - 2.0 * a) * ph0) / mu;
  double c4 = 2.0 * se / mu;
  double c5 = 2.0 * (ph0 + ha * se) / mu;
  double c6 = 2.0 * e1 * p1 * (1.0 - e1 * ha) / mu;
  double c7 = 2.0 * e2 * p2 * (1.0 - e2 * ha) / mu;
  double c8 = -2.0 * e1 * e1 * p1 / mu;
  double c9 = -2.0 * e2 * e2 * p2 / mu;
  double c10 = (wbar / U) * (wbar / U);
  double mr = mu * r2, q = 1.0 + 2.0 * a;
  double d0 = xa / r2 - a / mr;
  double d1 = 1.0 + (1.0 + 8.0 * a * a) / (8.0 * mr);
  double d2 = -q * ph0 / mr;
  double d3 = (1.0 - 2.0 * a) / (2.0 * mr) - q * (1.0 - 2.0 * a) * ph0 / (2.0 * mr) + 2.0 * za / U;
  double d4 = -q * se / mr;
  double d5 = -q * ph0 / mr - q * (1.0 - 2.0 * a) * se / (2.0 * mr);
  double d6 = -q * p1 * e1 * (1.0 - e1 * ha) / mr;
  double d7 = -q * p2 * e2 * (1.0 - e2 * ha) / mr;
  double d8 = q * p1 * e1 * e1 / mr;
  double d9 = q * p2 * e2 * e2 / mr;
  double d10 = 1.0 / (U * U);
  /* [xi''; alpha''] = -Minv (K y + C y' + D w), Minv of [c0 c1; d0 d1] by Cramer's rule */
  double det = c0 * d1 - c1 * d0;
  double Mi[2][2] = {{d1 / det, -c1 / det}, {-d0 / det, c0 / det}};
  double G[2][8] = {{c4 + c10, c5, c2, c3, c6, c7, c8, c9}, {d4, d5 + d10, d2, d3, d6, d7, d8, d9}};
  for (int i = 0; i < 8; i++)
    for (int j = 0; j < 8; j++) A[i][j] = 0.0;
  A[0][2] = A[1][3] = 1.0;
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 8; j++) A[2 + i][j] = -(Mi[i][0] * G[0][j] + Mi[i][1] * G[1][j]);
  A[4][1] = 1.0, A[4][4] = -e1;
  A[5][1] = 1.0, A[5][5] = -e2;
  A[6][0] = 1.0, A[6][6] = -e1;
  A[7][0] = 1.0, A[7][7] = -e2;
}

/* The model's A(V) against Lee's, for a parameter set (b, omega_alpha dimensional): with
 * x = D y, D = diag(b, 1, V, V/b, 1, 1, 1, 1) and d/dt = (V/b) d/ds,  A = (V/b) D A_lee D^-1. */
static void check_against_lee(double mu, double a, double xa, double ra, double wbar, double zx,
                              double za, double b, double wa, double rho, double V,
                              const wg_wagner_coeffs *W) {
  wg_section_params p;
  wg_section_defaults(&p);
  p.mu = mu, p.a = a, p.x_alpha = xa, p.r_alpha = ra, p.omega_ratio = wbar;
  p.zeta_h = zx, p.zeta_alpha = za, p.b = b, p.omega_alpha = wa, p.rho = rho;
  p.aero = WG_SECTION_WAGNER;
  if (W) p.wagner = *W;
  wg_err err;
  wg_model *m = wg_section_new(&p, &err);
  WG_CHECK(m != NULL);
  if (!m) return;
  WG_CHECK_INT(m->nx, 8);
  wg_mat *A = M(8, 8, WG_REAL);
  WG_CHECK_STATUS(wg_model_a(m, V, rho, 0.0, A, &err), WG_OK);
  double L[8][8];
  lee_matrix(mu, a, xa, ra, wbar, zx, za, V / (b * wa), p.wagner.A1, p.wagner.b1, p.wagner.A2,
             p.wagner.b2, L);
  double D[8] = {b, 1, V, V / b, 1, 1, 1, 1};
  double scale = 0.0;
  for (int i = 0; i < 8; i++)
    for (int j = 0; j < 8; j++) scale = fmax(scale, fabs(WG_AT(A, i, j)));
  for (int i = 0; i < 8; i++)
    for (int j = 0; j < 8; j++)
      WG_CHECK_NEAR(WG_AT(A, i, j), (V / b) * D[i] * L[i][j] / D[j], 1e-13 * scale);
  wg_model_free(m);
}

static void test_lee_system(void) {
  /* the Lee airfoil itself (Dimitriadis 2008 Sec. V: a = -1/2 makes every (1 + 2a) term vanish) */
  check_against_lee(100, -0.5, 0.25, 0.5, 0.2, 0.0, 0.0, 1, 1, 1, 6.285, NULL);
  /* a general set, with damping, exercising every coefficient */
  check_against_lee(50, -0.3, 0.2, 0.55, 0.4, 0.02, 0.03, 1, 1, 1, 3.7, NULL);
  /* dimensional scales and user coefficients */
  wg_wagner_coeffs W = {0.2, 0.05, 0.3, 0.4};
  check_against_lee(40, -0.2, 0.1, 0.5, 0.5, 0.01, 0.015, 0.3, 20.0, 1.2, 45.0, &W);
}

/* A flap hinged at the leading edge (c = -1) rotates the whole airfoil about x = -1: beta
 * moves the section as alpha = beta with h = (a + 1) b beta, and its generalized force is
 * F_alpha + (a + 1) b F_h (virtual work). So column beta of Q is column alpha + (a+1) b
 * column h, and row beta likewise, for every k and every circulation function. */
static void test_flap_leading_edge(void) {
  wg_section_params p;
  wg_section_defaults(&p);
  p.dofs = WG_SECTION_PITCH_PLUNGE_FLAP;
  p.a = -0.35, p.c = -1.0;
  wg_mat *Q = M(3, 3, WG_COMPLEX);
  wg_err err;
  const double ks[] = {0.0, 0.07, 0.4, 2.5};
  for (size_t t = 0; t < sizeof ks / sizeof ks[0]; t++) {
    double complex Ck = theo(ks[t]);
    WG_CHECK_STATUS(wg_section_qhat(&p, ks[t], Ck, Q, &err), WG_OK);
    /* hatted coordinates: h/b, so the plunge offset is (a + 1) (and the force b F_h) */
    double off = p.a + 1.0;
    double complex Tr[3][3];
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) Tr[i][j] = WG_CAT(Q, i, j);
    for (int i = 0; i < 3; i++) {
      double complex expect_col = Tr[i][1] + off * Tr[i][0];
      double sc = fmax(1.0, cabs(expect_col));
      WG_CHECK_NEAR(cabs(Tr[i][2] - expect_col), 0.0, 1e-13 * sc);
    }
    /* row beta = row alpha + off * row h, with columns mapped too for the beta column */
    for (int j = 0; j < 3; j++) {
      double complex expect_row = Tr[1][j] + off * Tr[0][j];
      WG_CHECK_NEAR(cabs(Tr[2][j] - expect_row), 0.0, 1e-13 * fmax(1.0, cabs(expect_row)));
    }
  }
  /* the apparent-mass matrix (the k^2 part, Qhat(k) - Qhat(0) at C = 0 without ik terms) is
   * symmetric for any hinge: it derives from the fluid's kinetic energy */
  p.c = 0.45;
  wg_mat *Q1 = M(3, 3, WG_COMPLEX), *Q2 = M(3, 3, WG_COMPLEX);
  WG_CHECK_STATUS(wg_section_qhat(&p, 1.0, 0.0, Q1, &err), WG_OK);
  WG_CHECK_STATUS(wg_section_qhat(&p, -1.0, 0.0, Q2, &err), WG_EARG);
  WG_CHECK_STATUS(wg_section_qhat(&p, 0.0, 0.0, Q2, &err), WG_OK);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      /* -k^2 A2 = Re(Q(1) - Q(0)) at C = 0 */
      double aij = creal(WG_CAT(Q1, i, j) - WG_CAT(Q2, i, j));
      double aji = creal(WG_CAT(Q1, j, i) - WG_CAT(Q2, j, i));
      WG_CHECK_NEAR(aij, aji, 1e-14);
    }
}

static void test_section_checks(void) {
  wg_section_params p;
  wg_err err;
  wg_section_defaults(&p);
  WG_CHECK_STATUS(wg_section_check(&p, &err), WG_EARG);
  WG_CHECK_MSG(&err, "field 'mu' (mass ratio m/(pi rho b^2)) is required");
  p.mu = -3;
  WG_CHECK_STATUS(wg_section_check(&p, &err), WG_EARG);
  WG_CHECK_MSG(&err, "field 'mu' must be > 0, got -3");
  p.mu = 20, p.r_alpha = 0.2, p.x_alpha = 0.3, p.omega_ratio = 0.4;
  WG_CHECK_STATUS(wg_section_check(&p, &err), WG_ENOTPD);
  WG_CHECK_MSG(&err, "r_alpha^2 = 0.04 must exceed x_alpha^2 = 0.09 (the mass matrix would not be positive definite)");
  WG_CHECK(wg_section_new(&p, &err) == NULL);
  p.r_alpha = 0.5;
  WG_CHECK_STATUS(wg_section_check(&p, &err), WG_OK);
  p.zeta_h = -0.1;
  WG_CHECK_STATUS(wg_section_check(&p, &err), WG_EARG);
  WG_CHECK_MSG(&err, "field 'zeta_h' must be >= 0, got -0.1");
  p.zeta_h = 0.0;
  p.dofs = WG_SECTION_PITCH_PLUNGE_FLAP;
  WG_CHECK_STATUS(wg_section_check(&p, &err), WG_EARG);
  WG_CHECK_MSG(&err, "field 'c' (flap hinge, semi-chords aft of mid-chord) is required");
  p.c = 1.0, p.r_beta = 0.1, p.omega_beta_ratio = 2.0;
  WG_CHECK_STATUS(wg_section_check(&p, &err), WG_EARG);
  WG_CHECK_MSG(&err, "field 'c' (flap hinge) must be in (-1, 1), got 1");
  p.c = 0.6, p.x_beta = 0.2; /* x_beta^2 > r_beta^2: the flap's own 1x1 block is fine, M is not */
  WG_CHECK_STATUS(wg_section_check(&p, &err), WG_ENOTPD);
  WG_CHECK_MSG(&err, "the mass matrix would not be positive definite");
  p.x_beta = 0.005;
  WG_CHECK_STATUS(wg_section_check(&p, &err), WG_OK);
  p.wagner.b1 = 0.0;
  WG_CHECK_STATUS(wg_section_check(&p, &err), WG_EARG);
  WG_CHECK_MSG(&err, "Wagner coefficient b1 must be > 0");
}

/* Model structure: matrices, nx, no time-domain form for exact Theodorsen, Mach refused, and
 * the frequency-domain Q of a Wagner model equals Theodorsen's with C replaced by the lag
 * form (so that the k- and p-methods see one model). */
static void test_section_model(void) {
  wg_section_params p;
  wg_section_defaults(&p);
  p.mu = 20, p.a = -0.2, p.x_alpha = 0.1, p.r_alpha = sqrt(0.24), p.omega_ratio = 0.4;
  p.b = 0.5, p.omega_alpha = 10.0, p.rho = 1.1, p.zeta_h = 0.01, p.zeta_alpha = 0.02;
  wg_err err;
  p.aero = WG_SECTION_THEODORSEN;
  wg_model *mt = wg_section_new(&p, &err);
  p.aero = WG_SECTION_WAGNER;
  wg_model *mw = wg_section_new(&p, &err);
  p.aero = WG_SECTION_QUASI_STEADY;
  wg_model *mq = wg_section_new(&p, &err);
  WG_CHECK(mt && mw && mq);
  if (!(mt && mw && mq)) return;
  WG_CHECK(mt->A == NULL && mt->nx == 0);
  WG_CHECK_INT(mw->nx, 8);
  WG_CHECK_INT(mq->nx, 4);
  WG_CHECK_NEAR(mw->bref, 0.5, 0.0);
  WG_CHECK_NEAR(mw->rho, 1.1, 0.0);
  /* structure: m = mu pi rho b^2 per unit span */
  double m = 20 * PI * 1.1 * 0.25;
  WG_CHECK_NEAR(WG_AT(mw->M, 0, 0), m, 1e-12 * m);
  WG_CHECK_NEAR(WG_AT(mw->M, 0, 1), m * 0.5 * 0.1, 1e-12 * m);
  WG_CHECK_NEAR(WG_AT(mw->M, 1, 0), m * 0.5 * 0.1, 1e-12 * m);
  WG_CHECK_NEAR(WG_AT(mw->M, 1, 1), m * 0.25 * 0.24, 1e-12 * m);
  WG_CHECK_NEAR(WG_AT(mw->K, 0, 0), m * 16.0, 1e-12 * m);
  WG_CHECK_NEAR(WG_AT(mw->K, 1, 1), m * 0.25 * 0.24 * 100.0, 1e-12 * m);
  WG_CHECK_NEAR(WG_AT(mw->B, 0, 0), m * 2 * 0.01 * 4.0, 1e-12 * m);
  WG_CHECK_NEAR(WG_AT(mw->B, 1, 1), m * 0.25 * 0.24 * 2 * 0.02 * 10.0, 1e-12 * m);
  WG_CHECK_NEAR(WG_AT(mw->K, 0, 1), 0.0, 0.0);
  /* Q of the three aerodynamics: Q_theo - Q_qs = (C - 1) x circulatory part, and the Wagner
   * model's circulatory part scales with its own C: (Q_w - Q_qs) = (Cw - 1)/(Ct - 1) (Q_t - Q_qs) */
  wg_mat *Qt = M(2, 2, WG_COMPLEX), *Qw = M(2, 2, WG_COMPLEX), *Qq = M(2, 2, WG_COMPLEX);
  double k = 0.37;
  WG_CHECK_STATUS(wg_model_q(mt, k, 0.0, Qt, &err), WG_OK);
  WG_CHECK_STATUS(wg_model_q(mw, k, 0.0, Qw, &err), WG_OK);
  WG_CHECK_STATUS(wg_model_q(mq, k, 0.0, Qq, &err), WG_OK);
  wg_wagner_coeffs J = wg_wagner_jones();
  double complex ratio = (wg_theodorsen_lag(&J, k) - 1.0) / (theo(k) - 1.0);
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) {
      double complex dt = WG_CAT(Qt, i, j) - WG_CAT(Qq, i, j);
      double complex dw = WG_CAT(Qw, i, j) - WG_CAT(Qq, i, j);
      WG_CHECK(cabs(dw - ratio * dt) <= 1e-13 * (1.0 + cabs(dw)));
    }
  /* Mach is refused; A has no form for Theodorsen */
  WG_CHECK_STATUS(wg_model_q(mw, k, 0.3, Qw, &err), WG_EUNSUPPORTED);
  WG_CHECK_MSG(&err, "incompressible: Mach must be 0, got 0.3");
  wg_mat *A8 = M(8, 8, WG_REAL);
  WG_CHECK_STATUS(wg_model_a(mt, 10.0, 1.1, 0.0, A8, &err), WG_EUNSUPPORTED);
  WG_CHECK_STATUS(wg_model_a(mw, 10.0, 1.1, 0.0, A8, &err), WG_OK);
  /* the quasi-steady time-domain form matches its Q: for s = i omega, the columns of
   * (s^2 M + s B + K - q Q(ik)) vanish on (A - s I)'s null space; checked via the identity
   * A x = s x for x = (v, s v) with v solving the 2x2 problem is the regression's job; here:
   * at V the 4x4 A satisfies  M eta'' = -K eta - B eta' + (forces), with the forces from Q
   * at k = 0 for a static eta (A's stiffness block): -Minv(K - q Q(0)) */
  {
    double V = 12.0, rho = 1.1, q = 0.5 * rho * V * V;
    wg_mat *A4 = M(4, 4, WG_REAL), *Q0 = M(2, 2, WG_COMPLEX);
    WG_CHECK_STATUS(wg_model_a(mq, V, rho, 0.0, A4, &err), WG_OK);
    WG_CHECK_STATUS(wg_model_q(mq, 0.0, 0.0, Q0, &err), WG_OK);
    /* the total mass at rest includes the apparent mass: Mt = M - q (b/V)^2 Q2 with Q2 the
     * (ik)^2 coefficient, obtained from Q(ik) at two k's (Q is quadratic in ik here) */
    wg_mat *Qa = M(2, 2, WG_COMPLEX), *Qb = M(2, 2, WG_COMPLEX);
    WG_CHECK_STATUS(wg_model_q(mq, 1.0, 0.0, Qa, &err), WG_OK);
    WG_CHECK_STATUS(wg_model_q(mq, 2.0, 0.0, Qb, &err), WG_OK);
    double b = p.b;
    double Mt[2][2], Kt[2][2], Bt[2][2];
    for (int i = 0; i < 2; i++)
      for (int j = 0; j < 2; j++) {
        /* Q(ik) = Q0 + ik Q1 - k^2 Q2':  Re: Q0 - k^2 Q2' ; Im: k Q1 */
        double q0 = creal(WG_CAT(Q0, i, j));
        double q2 = -(creal(WG_CAT(Qb, i, j)) - creal(WG_CAT(Qa, i, j))) / 3.0; /* coefficient of (ik)^2 */
        double q1 = cimag(WG_CAT(Qa, i, j));
        Mt[i][j] = WG_AT(mq->M, i, j) - q * (b / V) * (b / V) * q2;
        Bt[i][j] = WG_AT(mq->B, i, j) - q * (b / V) * q1;
        Kt[i][j] = WG_AT(mq->K, i, j) - q * q0;
      }
    double det = Mt[0][0] * Mt[1][1] - Mt[0][1] * Mt[1][0];
    double Mi[2][2] = {{Mt[1][1] / det, -Mt[0][1] / det}, {-Mt[1][0] / det, Mt[0][0] / det}};
    double sc = 0.0;
    for (int i = 0; i < 4; i++)
      for (int j = 0; j < 4; j++) sc = fmax(sc, fabs(WG_AT(A4, i, j)));
    for (int i = 0; i < 2; i++)
      for (int j = 0; j < 2; j++) {
        double kk = -(Mi[i][0] * Kt[0][j] + Mi[i][1] * Kt[1][j]);
        double bb = -(Mi[i][0] * Bt[0][j] + Mi[i][1] * Bt[1][j]);
        WG_CHECK_NEAR(WG_AT(A4, 2 + i, j), kk, 1e-12 * sc);
        WG_CHECK_NEAR(WG_AT(A4, 2 + i, 2 + j), bb, 1e-12 * sc);
        WG_CHECK_NEAR(WG_AT(A4, i, 2 + j), i == j ? 1.0 : 0.0, 0.0);
        WG_CHECK_NEAR(WG_AT(A4, i, j), 0.0, 0.0);
      }
  }
  wg_model_free(mt);
  wg_model_free(mw);
  wg_model_free(mq);
}

/* }====================================================================== */

int main(void) {
  test_theodorsen_table();
  test_theodorsen_limits();
  test_jones();
  test_tfunctions();
  test_lee_system();
  test_flap_leading_edge();
  test_section_checks();
  test_section_model();
  for (int i = 0; i < npool; i++) wg_mat_free(pool[i]);
  return wg_test_report("test_section");
}
