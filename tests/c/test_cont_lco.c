/* Limit cycles by shooting and their continuation (engine/cont/shoot.c, Dimitriadis 2008 Sec. II),
 * against analytic values: Hopf normal forms (radius, period, Floquet multipliers, fold),
 * the Rossler period doubling, the variational Jacobian against finite differences of the
 * flow map, the Jacobian options, error and stop cases, and the Lee airfoil branch of Dimitriadis 2008
 * Sec. V (folds at U/U_L = 2.35 and 1.85) with a timing printed to stderr. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "wagner/cont.h"
#include "wagner/mat.h"
#include "wagner/nl.h"
#include "wagner/ode.h"
#include "wagner/section.h"
#include "wg_lee.h"
#include "wg_test.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- the supercritical Hopf normal form: x' = mu x - w y - x r^2, y' = w x + mu y - y r^2 --
 * r' = r (mu - r^2), theta' = w: the cycle r = sqrt(mu), T = 2 pi / w, and the nontrivial
 * multiplier exp(T d(r')/dr) = exp(-2 mu T). p[0] = mu, p[1] = w. */
static wg_status f_super(wg_system *s, double t, const double *x, double *dx, wg_err *e) {
  (void)t, (void)e;
  double mu = s->p[0], w = s->p[1], r2 = x[0] * x[0] + x[1] * x[1];
  dx[0] = mu * x[0] - w * x[1] - x[0] * r2;
  dx[1] = w * x[0] + mu * x[1] - x[1] * r2;
  return WG_OK;
}
static wg_status j_super(wg_system *s, double t, const double *x, double *J, wg_err *e) {
  (void)t, (void)e;
  double mu = s->p[0], w = s->p[1], a = x[0], b = x[1], r2 = a * a + b * b;
  J[0] = mu - r2 - 2 * a * a, J[1] = w - 2 * a * b;
  J[2] = -w - 2 * a * b, J[3] = mu - r2 - 2 * b * b;
  return WG_OK;
}
static wg_status p_super(wg_system *s, double t, const double *x, int ip, double *o,
                         wg_err *e) {
  (void)s, (void)t, (void)e;
  o[0] = ip == 0 ? x[0] : -x[1];
  o[1] = ip == 0 ? x[1] : x[0];
  return WG_OK;
}

/* ---- the subcritical form with a fold: x' = mu x - y + x r^2 - x r^4, y' likewise ---------
 * r' = r (mu + r^2 - r^4), theta' = 1: cycles r^2 = (1 +- sqrt(1 + 4 mu)) / 2, the fold at
 * mu = -1/4, r^2 = 1/2; T = 2 pi; nontrivial multiplier exp(2 pi g'(r)), g'(r) =
 * mu + 3 r^2 - 5 r^4 = 2 r^2 (1 - 2 r^2) on a cycle. */
static wg_status f_sub(wg_system *s, double t, const double *x, double *dx, wg_err *e) {
  (void)t, (void)e;
  double mu = s->p[0], r2 = x[0] * x[0] + x[1] * x[1], g = mu + r2 - r2 * r2;
  dx[0] = g * x[0] - x[1];
  dx[1] = x[0] + g * x[1];
  return WG_OK;
}
static wg_status j_sub(wg_system *s, double t, const double *x, double *J, wg_err *e) {
  (void)t, (void)e;
  double mu = s->p[0], a = x[0], b = x[1], r2 = a * a + b * b, g = mu + r2 - r2 * r2;
  double gr = 1 - 2 * r2; /* dg/d(r2) */
  J[0] = g + 2 * a * a * gr, J[1] = 1 + 2 * a * b * gr;
  J[2] = -1 + 2 * a * b * gr, J[3] = g + 2 * b * b * gr;
  return WG_OK;
}
static wg_status p_sub(wg_system *s, double t, const double *x, int ip, double *o, wg_err *e) {
  (void)s, (void)t, (void)ip, (void)e;
  o[0] = x[0], o[1] = x[1];
  return WG_OK;
}

/* ---- Rossler: x' = -y - z, y' = x + a y, z' = b + z (x - c); p = (c, a, b) ------------- */
static wg_status f_ros(wg_system *s, double t, const double *x, double *dx, wg_err *e) {
  (void)t, (void)e;
  double c = s->p[0], a = s->p[1], b = s->p[2];
  dx[0] = -x[1] - x[2];
  dx[1] = x[0] + a * x[1];
  dx[2] = b + x[2] * (x[0] - c);
  return WG_OK;
}
static wg_status j_ros(wg_system *s, double t, const double *x, double *J, wg_err *e) {
  (void)t, (void)e;
  double c = s->p[0], a = s->p[1];
  J[0] = 0, J[1] = 1, J[2] = x[2];
  J[3] = -1, J[4] = a, J[5] = 0;
  J[6] = -1, J[7] = 0, J[8] = x[0] - c;
  return WG_OK;
}
static wg_status p_ros(wg_system *s, double t, const double *x, int ip, double *o, wg_err *e) {
  (void)s, (void)t, (void)e;
  o[0] = 0, o[1] = ip == 1 ? x[1] : 0, o[2] = ip == 0 ? -x[2] : (ip == 2 ? 1.0 : 0.0);
  return WG_OK;
}

static wg_system *make(int nx, const char *name, wg_sys_f_fn f, wg_sys_jac_fn j,
                       wg_sys_dfdp_fn d) {
  wg_err e;
  wg_system *s = wg_system_new(nx, name, &e);
  if (!s) {
    fprintf(stderr, "wg_system_new: %s\n", e.msg);
    exit(1);
  }
  s->f = f, s->jac = j, s->dfdp = d;
  return s;
}

static long count_label(const wg_branch *b, wg_label l) {
  long c = 0;
  for (long k = 0; k < b->n; k++) c += b->label[k] == (int)l;
  return c;
}

static void summary(const char *what, const wg_branch *b, double secs) {
  fprintf(stderr,
          "  %s: %ld points, %ld steps (%ld rejected), %ld Newton iterations, %ld flows, %ld "
          "rhs evals, %.3f s; stop: %s [%s]\n",
          what, b->n, b->steps, b->rejected, b->newton_iterations, b->flows, b->rhs_evals,
          secs, wg_status_name(b->status), b->reason);
}

/* ---- 1. supercritical Hopf ------------------------------------------------------------------ */
/* The branch of the supercritical normal form (w = 2) from its Hopf point at mu = 0 to mu = 1
 * (HB first, EP last): the cycle r = sqrt(mu), T = pi, the nontrivial multiplier exp(-2 mu pi)
 * (and, with trivial = 1, the trivial one equal to 1) within tol, every point stable, no other
 * special point. */
static void check_super_branch(const wg_branch *b, double tol, int trivial) {
  WG_CHECK_INT(b->label[0], WG_LB_HB);
  WG_CHECK_INT(b->label[b->n - 1], WG_LB_EP);
  WG_CHECK_NEAR(b->p[b->n - 1], 1.0, 1e-9);
  WG_CHECK(b->n > 5);
  double emax = 0, eT = 0, emu = 0;
  int allstable = 1;
  for (long k = 1; k < b->n; k++) {
    double m = b->p[k], r = sqrt(m);
    emax = fmax(emax, fabs(b->xmax[2 * k] - r));
    emax = fmax(emax, fabs(b->xmin[2 * k] + r));
    emax = fmax(emax, fabs(b->xmax[2 * k + 1] - r));
    emax = fmax(emax, fabs(hypot(b->x[2 * k], b->x[2 * k + 1]) - r));
    eT = fmax(eT, fabs(b->T[k] - M_PI));
    emu = fmax(emu, cabs(b->mu[2 * k + 1] - exp(-2 * m * M_PI)));
    if (trivial) emu = fmax(emu, cabs(b->mu[2 * k] - 1.0));
    allstable &= b->stable[k] == 1;
  }
  fprintf(stderr, "    max errors: amplitude %.2e, period %.2e, multipliers %.2e\n", emax, eT, emu);
  WG_CHECK(emax < tol);
  WG_CHECK(eT < 1e-8);
  WG_CHECK(emu < tol);
  WG_CHECK(allstable);
  WG_CHECK_INT(count_label(b, WG_LB_LP) + count_label(b, WG_LB_PD) + count_label(b, WG_LB_NS) +
                   count_label(b, WG_LB_BP),
               0);
}

static void test_super(void) {
  wg_err err;
  wg_system *s = make(2, "hopf normal form", f_super, j_super, p_super);
  wg_system_add_param(s, "mu", 0.01);
  wg_system_add_param(s, "w", 2.0);
  wg_cont_opts o;
  wg_cont_opts_default(&o);
  o.pmin = -1, o.pmax = 1.0;
  o.dsmax = 0.5;

  /* one cycle by the corrector, from a poor guess */
  double x0[2] = {0.12, 0.01}, T = 3.0;
  double complex mu[2];
  int it = 0;
  WG_CHECK_STATUS(wg_lco_correct(s, x0, &T, &o, mu, &it, &err), WG_OK);
  WG_CHECK_NEAR(hypot(x0[0], x0[1]), 0.1, 1e-9);
  WG_CHECK_NEAR(T, M_PI, 1e-9);
  WG_CHECK_CNEAR(mu[0], 1.0, 1e-7);
  WG_CHECK_CNEAR(mu[1], exp(-2 * 0.01 * M_PI), 1e-7);
  fprintf(stderr, "  corrector: %d iterations, mu = %.12f, %.12f\n", it, creal(mu[0]),
          creal(mu[1]));
  /* the same cycle with the Poincare phase condition (seed Eqs. 36-37) instead of a fixed
   * component */
  {
    wg_cont_opts op = o;
    op.phase_integral = 1;
    double y0[2] = {0.12, 0.01}, Ty = 3.0;
    double complex muy[2];
    int ity = 0;
    WG_CHECK_STATUS(wg_lco_correct(s, y0, &Ty, &op, muy, &ity, &err), WG_OK);
    WG_CHECK_NEAR(hypot(y0[0], y0[1]), 0.1, 1e-9);
    WG_CHECK_NEAR(Ty, M_PI, 1e-9);
    WG_CHECK_CNEAR(muy[1], exp(-2 * 0.01 * M_PI), 1e-7);
    fprintf(stderr, "  corrector, Poincare phase condition: %d iterations\n", ity);
  }

  /* the branch from the Hopf point at mu = 0 (a hand-made wg_hopf) to mu = 1 */
  double xh[2] = {0, 0}, vr[2] = {1 / sqrt(2.0), 0}, vi[2] = {0, -1 / sqrt(2.0)};
  /* J = [0 -2; 2 0] at mu = 0: J v = 2i v with v = (1, -i)/sqrt 2 */
  wg_hopf h = {.nx = 2, .p = 0.0, .omega = 2.0, .x = xh, .vr = vr, .vi = vi, .l1 = NAN};
  wg_system_set_param(s, 0, 0.0, &err);
  wg_branch *b = NULL;
  double t0 = now();
  WG_CHECK_STATUS(wg_cont_lco_from_hopf(s, &h, 1e-3, &o, &b, &err), WG_OK);
  double t1 = now();
  if (b) {
    summary("supercritical Hopf branch", b, t1 - t0);
    check_super_branch(b, 1e-6, 0);
    WG_CHECK_NEAR(s->p[0], 1.0, 1e-9); /* left at the last point */
  }
  wg_branch_free(b);

  /* the same from a guess at mu = 0.01 with UZ points; natural continuation too */
  double uz[2] = {0.25, 0.64};
  o.uz = uz, o.nuz = 2;
  for (int nat = 0; nat < 2; nat++) {
    o.natural = nat;
    if (nat) o.ds = 0.02, o.dsmax = 0.1;
    wg_system_set_param(s, 0, 0.01, &err);
    double g[2] = {0.1, 0.0};
    b = NULL;
    t0 = now();
    WG_CHECK_STATUS(wg_cont_lco(s, g, M_PI, &o, &b, &err), WG_OK);
    t1 = now();
    if (!b) continue;
    summary(nat ? "natural, from mu = 0.01" : "pseudo-arclength, from mu = 0.01", b, t1 - t0);
    WG_CHECK_INT(count_label(b, WG_LB_UZ), 2);
    for (long k = 0; k < b->n; k++)
      if (b->label[k] == WG_LB_UZ) {
        double r = sqrt(b->p[k]);
        WG_CHECK(fabs(b->p[k] - 0.25) < 1e-9 || fabs(b->p[k] - 0.64) < 1e-9);
        WG_CHECK_NEAR(b->xmax[2 * k], r, 1e-6);
      }
    WG_CHECK_NEAR(b->p[b->n - 1], 1.0, 1e-9);
    WG_CHECK_INT(b->status, WG_OK);
    wg_branch_free(b);
  }
  wg_system_free(s);
}

/* ---- 2. subcritical with a fold --------------------------------------------------------- */
static void test_fold(void) {
  wg_err err;
  wg_system *s = make(2, "subcritical form", f_sub, j_sub, p_sub);
  wg_system_add_param(s, "mu", 0.5);
  wg_cont_opts o;
  wg_cont_opts_default(&o);
  o.pmin = -1, o.pmax = 1;
  o.dir = -1;
  o.max_steps = 60;
  double uz[1] = {-0.1};
  o.uz = uz, o.nuz = 1;
  double r2 = (1 + sqrt(3.0)) / 2, x0[2] = {sqrt(r2) * 1.01, 0.0};
  wg_branch *b = NULL;
  double t0 = now();
  WG_CHECK_STATUS(wg_cont_lco(s, x0, 2 * M_PI, &o, &b, &err), WG_OK);
  double t1 = now();
  if (!b) {
    fprintf(stderr, "  %s\n", err.msg);
    wg_system_free(s);
    return;
  }
  summary("subcritical branch through the fold", b, t1 - t0);
  if (getenv("WG_DEBUG")) for (long k = 0; k < b->n; k++) fprintf(stderr, "%3ld %-2s mu=%.6e r=%.3e dpds=%.3e ds=%.2e it=%d st=%d\n", k, wg_label_name(b->label[k]), b->p[k], b->xmax[2*k], b->tangent_p[k], b->ds[k], b->iters[k], b->stable[k]);
  WG_CHECK_NEAR(b->xmax[0], sqrt(r2), 1e-7);
  WG_CHECK_INT(count_label(b, WG_LB_LP), 1);
  int seen_lp = 0, nuz = 0;
  double emax = 0, emu = 0;
  for (long k = 0; k < b->n; k++) {
    double m = b->p[k], R2 = b->xmax[2 * k] * b->xmax[2 * k];
    if (b->label[k] == WG_LB_LP) {
      seen_lp = 1;
      WG_CHECK_NEAR(m, -0.25, 1e-6);
      WG_CHECK_NEAR(R2, 0.5, 1e-4);
      fprintf(stderr, "    LP at mu = %.12f, r^2 = %.9f\n", m, R2);
      continue;
    }
    if (b->label[k] == WG_LB_UZ) {
      nuz++;
      double want = (1 + (seen_lp ? -1 : 1) * sqrt(1 - 0.4)) / 2;
      WG_CHECK_NEAR(m, -0.1, 1e-9);
      WG_CHECK_NEAR(R2, want, 1e-6);
      WG_CHECK_INT(b->stable[k], seen_lp ? 0 : 1);
      fprintf(stderr, "    UZ at mu = %.6f: r^2 = %.9f (exact %.9f), stable %d\n", m, R2, want,
              b->stable[k]);
    }
    if (m > 0.0 - 1e-12 && seen_lp) break; /* past the subcritical Hopf: no cycles */
    double disc = 1 + 4 * m;
    if (disc < 0) continue;
    double want = (1 + (seen_lp ? -1 : 1) * sqrt(disc)) / 2;
    if (fabs(m + 0.25) > 0.02) { /* away from the fold, where r^2 is sqrt-sensitive */
      emax = fmax(emax, fabs(R2 - want));
      double mw = exp(2 * M_PI * 2 * want * (1 - 2 * want));
      int triv = cabs(b->mu[2 * k] - 1) < cabs(b->mu[2 * k + 1] - 1) ? 0 : 1;
      emu = fmax(emu, cabs(b->mu[2 * k + 1 - triv] - mw) / fmax(1.0, mw));
      WG_CHECK_INT(b->stable[k], seen_lp ? 0 : 1);
    }
  }
  fprintf(stderr, "    max errors: r^2 %.2e, multiplier %.2e (relative)\n", emax, emu);
  WG_CHECK(seen_lp);
  WG_CHECK_INT(nuz, 2);
  WG_CHECK(emax < 1e-6);
  WG_CHECK(emu < 1e-6);
  wg_branch_free(b);
  wg_system_free(s);
}

/* A point on the attracting cycle of Rossler at the system's c: integrate past the
 * transient and take two successive upward crossings of y = 0. */
/* Rossler with c = 2.5, a = b = 0.2 (parameters 0, 1, 2). */
static wg_system *make_rossler(void) {
  wg_system *s = make(3, "rossler", f_ros, j_ros, p_ros);
  wg_system_add_param(s, "c", 2.5);
  wg_system_add_param(s, "a", 0.2);
  wg_system_add_param(s, "b", 0.2);
  return s;
}

static void ros_start(wg_system *s, double *x0, double *T) {
  wg_err err;
  wg_ode_opts oo;
  wg_ode_opts_default(&oo);
  oo.method = WG_ODE_DOP853, oo.rtol = 1e-10, oo.atol = 1e-12;
  oo.poincare_index = 1, oo.poincare_value = 0.0, oo.poincare_dir = 1;
  oo.tout = NULL, oo.ntout = 0;
  wg_ode *ode = wg_ode_new(s, &oo, &err);
  wg_traj *tr = wg_traj_new(3, &err);
  double x[3] = {1.0, 1.0, 0.0};
  wg_ode_init(ode, 0.0, x, &err);
  WG_CHECK_STATUS(wg_ode_advance(ode, 400.0, tr, &err), WG_OK);
  long e = tr->nev - 1;
  WG_CHECK(e >= 2);
  for (int i = 0; i < 3; i++) x0[i] = tr->ex[3 * e + i];
  *T = tr->ev[e].t - tr->ev[e - 1].t;
  wg_traj_free(tr);
  wg_ode_free(ode);
}

/* Brute-force check of a period doubling: at the system's c, integrate past the transient and
 * return |x(k) - x(k-1)| and |x(k) - x(k-2)| of the last upward crossings of y = 0 (x at the
 * Poincare section): both small on a period-1 cycle; after a period doubling the first stays
 * finite while the second is small. */
static void ros_returns4(wg_system *s, double *d1, double *d2, double *d4);
static void ros_returns(wg_system *s, double *d1, double *d2) {
  double d4;
  ros_returns4(s, d1, d2, &d4);
}

static void ros_returns4(wg_system *s, double *d1, double *d2, double *d4) {
  wg_err err;
  wg_ode_opts oo;
  wg_ode_opts_default(&oo);
  oo.method = WG_ODE_DOP853, oo.rtol = 1e-11, oo.atol = 1e-13;
  oo.poincare_index = 1, oo.poincare_value = 0.0, oo.poincare_dir = 1;
  wg_ode *ode = wg_ode_new(s, &oo, &err);
  wg_traj *tr = wg_traj_new(3, &err);
  double x[3] = {1.0, 1.0, 0.0};
  wg_ode_init(ode, 0.0, x, &err);
  WG_CHECK_STATUS(wg_ode_advance(ode, 3000.0, tr, &err), WG_OK);
  long e = tr->nev - 1;
  *d1 = fabs(tr->ex[3 * e] - tr->ex[3 * (e - 1)]);
  *d2 = fabs(tr->ex[3 * e] - tr->ex[3 * (e - 2)]);
  *d4 = fabs(tr->ex[3 * e] - tr->ex[3 * (e - 4)]);
  wg_traj_free(tr);
  wg_ode_free(ode);
}

/* ---- 3. period doubling of Rossler (a = b = 0.2) ------------------------------------------
 * The first period doubling of the period-1 cycle (near c = 2.83, the start of the well-known
 * cascade for a = b = 0.2). Independent checks: a multiplier -1 at the located point, the
 * stability change, and brute-force integration 0.05 below (period 1: successive section
 * points equal) and 0.05 above (period 2: they alternate, every second one equal). */
static void test_rossler(void) {
  wg_err err;
  wg_system *s = make_rossler();
  double x0[3], T;
  ros_start(s, x0, &T);
  wg_cont_opts o;
  wg_cont_opts_default(&o);
  o.pmin = 2.0, o.pmax = 3.2;
  o.dsmax = 0.1;
  wg_branch *b = NULL;
  double t0 = now();
  WG_CHECK_STATUS(wg_cont_lco(s, x0, T, &o, &b, &err), WG_OK);
  double t1 = now();
  if (!b) {
    fprintf(stderr, "  %s\n", err.msg);
    wg_system_free(s);
    return;
  }
  summary("Rossler period-1 branch", b, t1 - t0);
  WG_CHECK_INT(b->stable[0], 1);
  WG_CHECK_INT(count_label(b, WG_LB_PD), 1);
  for (long k = 0; k < b->n; k++)
    if (b->label[k] == WG_LB_PD) {
      fprintf(stderr, "    PD at c = %.6f, T = %.6f, multipliers %.6f %.6f %.6f\n", b->p[k],
              b->T[k], creal(b->mu[3 * k]), creal(b->mu[3 * k + 1]), creal(b->mu[3 * k + 2]));
      double pd = b->p[k], d1, d2, c0 = s->p[0];
      WG_CHECK(pd > 2.5 && pd < 3.2);
      wg_system_set_param(s, 0, pd - 0.05, &err);
      ros_returns(s, &d1, &d2);
      fprintf(stderr, "    integration at c = PD - 0.05: returns differ by %.2e, %.2e\n", d1, d2);
      WG_CHECK(d1 < 1e-6 && d2 < 1e-6);
      wg_system_set_param(s, 0, pd + 0.05, &err);
      ros_returns(s, &d1, &d2);
      fprintf(stderr, "    integration at c = PD + 0.05: returns differ by %.2e, %.2e\n", d1, d2);
      WG_CHECK(d1 > 1e-2 && d2 < 1e-6);
      wg_system_set_param(s, 0, c0, &err);
      double mumin = 0;
      for (int i = 0; i < 3; i++) mumin = fmin(mumin, creal(b->mu[3 * k + i]));
      WG_CHECK_NEAR(mumin, -1.0, 1e-5);
      WG_CHECK(b->stable[k + 1] == 0);
      WG_CHECK(k == 0 || b->stable[k - 1] == 1);
    }
  wg_branch_free(b);
  wg_system_free(s);
}

static void plain_flow(wg_system *s, const double *x0, double T, double *xT);

/* ---- 3b. branch switching at the Rossler period doubling -------------------------------------
 * wg_cont_lco_switch from the PD point: the period-2 branch starts on the doubled orbit (T = 2
 * T_PD), is stable, and doubles again (near c = 3.84, the cascade's second doubling), which
 * brute-force integration 0.05 on either side confirms (period 2 below, period 4 above); on it
 * the orbit is a genuine period-2 cycle (x(T/2) != x(0)), which plain integration keeps. */
static void test_switch(void) {
  wg_err err;
  wg_system *s = make_rossler();
  double x0[3], T;
  ros_start(s, x0, &T);
  wg_cont_opts o;
  wg_cont_opts_default(&o);
  o.pmin = 2.0, o.pmax = 3.2, o.dsmax = 0.1;
  wg_branch *b = NULL, *d = NULL;
  WG_CHECK_STATUS(wg_cont_lco(s, x0, T, &o, &b, &err), WG_OK);
  if (!b) {
    wg_system_free(s);
    return;
  }
  long kpd = -1;
  for (long k = 0; k < b->n; k++)
    if (b->label[k] == WG_LB_PD) kpd = k;
  WG_CHECK(kpd > 0);
  /* a regular point far from any bifurcation cannot be switched at */
  WG_CHECK_STATUS(wg_cont_lco_switch(s, b, 1, &o, &d, &err), WG_EARG);
  WG_CHECK_MSG(&err, "not a branch point");
  WG_CHECK(d == NULL);
  o.pmax = 4.0;
  o.dsmax = 0.05;
  double uz[1] = {3.3};
  o.uz = uz, o.nuz = 1;
  double t0 = now();
  WG_CHECK_STATUS(wg_cont_lco_switch(s, b, kpd, &o, &d, &err), WG_OK);
  double t1 = now();
  if (d) {
    summary("Rossler period-2 branch from the PD point", d, t1 - t0);
    WG_CHECK_INT(d->label[0], WG_LB_PD);
    WG_CHECK_NEAR(d->T[0], 2 * b->T[kpd], 1e-12);
    long npd = 0, kuz = -1;
    for (long k = 1; k < d->n; k++) {
      if (d->label[k] == WG_LB_PD) {
        npd++;
        fprintf(stderr, "    second PD at c = %.6f, T = %.6f\n", d->p[k], d->T[k]);
        double pd = d->p[k], d1, d2, d4, c0 = s->p[0];
        WG_CHECK(pd > 3.2 && pd < 4.5);
        wg_system_set_param(s, 0, pd - 0.05, &err);
        ros_returns4(s, &d1, &d2, &d4);
        WG_CHECK(d1 > 1e-2 && d2 < 1e-6);
        wg_system_set_param(s, 0, pd + 0.05, &err);
        ros_returns4(s, &d1, &d2, &d4);
        fprintf(stderr, "    integration at c = PD2 + 0.05: returns differ by %.2e, %.2e, %.2e\n", d1, d2, d4);
        WG_CHECK(d2 > 1e-2 && d4 < 1e-6);
        wg_system_set_param(s, 0, c0, &err);
      }
      if (d->label[k] == WG_LB_UZ) kuz = k;
    }
    WG_CHECK_INT(npd, 1);
    WG_CHECK(kuz > 0);
    if (kuz > 0) {
      WG_CHECK_INT(d->stable[kuz], 1);
      WG_CHECK(d->T[kuz] > 1.9 * b->T[kpd] && d->T[kuz] < 2.2 * b->T[kpd]);
      /* a period-2 cycle: half a period does not close it, a whole one does (integration) */
      double xh[3], xe[3], e = 0, eh = 0;
      wg_system_set_param(s, 0, d->p[kuz], &err);
      plain_flow(s, d->x + 3 * kuz, 0.5 * d->T[kuz], xh);
      plain_flow(s, d->x + 3 * kuz, 20 * d->T[kuz], xe);
      for (int i = 0; i < 3; i++) {
        e = fmax(e, fabs(xe[i] - d->x[3 * kuz + i]));
        eh = fmax(eh, fabs(xh[i] - d->x[3 * kuz + i]));
      }
      fprintf(stderr, "    at c = 3.3: T = %.6f, |x(20 T) - x0| = %.1e, |x(T/2) - x0| = %.2f\n",
              d->T[kuz], e, eh);
      WG_CHECK(e < 1e-6);
      WG_CHECK(eh > 0.1);
    }
    wg_branch_free(d);
  }
  wg_branch_free(b);
  wg_system_free(s);
}

/* ---- 3c. a symmetry-breaking pitchfork of cycles, located exactly -----------------------------
 * x' = x - y - x r^2, y' = x + y - y r^2, z' = (p - 1) z - z^3 (r^2 = x^2 + y^2; integrated in
 * rotated coordinates u = R (x, y, z)): the cycle r = 1,
 * z = 0, T = 2 pi exists for every p, with the multipliers 1, exp(-4 pi) and exp(2 pi (p - 1));
 * the last passes through +1 at p = 1 with dp/ds != 0, a pitchfork (z -> -z) emitting the
 * cycles z = +-sqrt(p - 1). The branch point is refined by Newton on the minimally augmented
 * system (shoot.c, "the branch point, exactly"): p = 1 and both multipliers near 1 to the
 * integration's accuracy (rtol 1e-10; 1e-8 leaves a margin of ~100 over what is reached), where
 * the located trial alone was off by ~1e-3 in the critical multiplier. The switch emits the
 * two mirror-image branches z = +-sqrt(p - 1). */
/* in rotated coordinates u = R x (R = G_xz(0.5) G_yz(0.3)), so that no row of the shooting
 * Jacobian decouples */
static double pf_R[9]; /* column-major */
static void pf_init(void) {
  double c1 = cos(0.5), s1 = sin(0.5), c2 = cos(0.3), s2 = sin(0.3);
  double G1[9] = {c1, 0, s1, 0, 1, 0, -s1, 0, c1}, G2[9] = {1, 0, 0, 0, c2, s2, 0, -s2, c2};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double a = 0;
      for (int k = 0; k < 3; k++) a += G1[i + 3 * k] * G2[k + 3 * j];
      pf_R[i + 3 * j] = a;
    }
}
static void pf_mul(int trans, const double *v, double *o) { /* o = R v or R^T v */
  for (int i = 0; i < 3; i++) {
    o[i] = 0;
    for (int k = 0; k < 3; k++) o[i] += (trans ? pf_R[k + 3 * i] : pf_R[i + 3 * k]) * v[k];
  }
}
static wg_status f_pf(wg_system *s, double t, const double *u, double *du, wg_err *e) {
  (void)t, (void)e;
  double x[3], dx[3];
  pf_mul(1, u, x);
  double a = x[0], b = x[1], z = x[2], r2 = a * a + b * b;
  dx[0] = a - b - a * r2;
  dx[1] = a + b - b * r2;
  dx[2] = (s->p[0] - 1) * z - z * z * z;
  pf_mul(0, dx, du);
  return WG_OK;
}
static wg_status j_pf(wg_system *s, double t, const double *u, double *Ju, wg_err *e) {
  (void)t, (void)e;
  double x[3], J[9] = {0}, T[9];
  pf_mul(1, u, x);
  double a = x[0], b = x[1], z = x[2], r2 = a * a + b * b;
  J[0] = 1 - r2 - 2 * a * a, J[1] = 1 - 2 * a * b;
  J[3] = -1 - 2 * a * b, J[4] = 1 - r2 - 2 * b * b;
  J[8] = s->p[0] - 1 - 3 * z * z;
  for (int j = 0; j < 3; j++) pf_mul(0, J + 3 * j, T + 3 * j); /* T = R J */
  for (int i = 0; i < 3; i++)                                     /* Ju = T R^T */
    for (int j = 0; j < 3; j++) {
      double v = 0;
      for (int k = 0; k < 3; k++) v += T[i + 3 * k] * pf_R[j + 3 * k];
      Ju[i + 3 * j] = v;
    }
  return WG_OK;
}
static wg_status p_pf(wg_system *s, double t, const double *u, int ip, double *o, wg_err *e) {
  (void)s, (void)t, (void)ip, (void)e;
  double x[3], d[3];
  pf_mul(1, u, x);
  d[0] = 0, d[1] = 0, d[2] = x[2];
  pf_mul(0, d, o);
  return WG_OK;
}

static void test_pitchfork(void) {
  wg_err err;
  pf_init();
  wg_system *s = make(3, "pitchfork of cycles", f_pf, j_pf, p_pf);
  wg_system_add_param(s, "p", 0.7);
  double e1[3] = {1, 0, 0}, x0[3];
  pf_mul(0, e1, x0);
  wg_cont_opts o;
  wg_cont_opts_default(&o);
  o.pmin = 0.5, o.pmax = 1.3, o.dsmax = 0.1;
  wg_branch *b = NULL;
  WG_CHECK_STATUS(wg_cont_lco(s, x0, 2 * M_PI, &o, &b, &err), WG_OK);
  if (!b) {
    wg_system_free(s);
    return;
  }
  summary("pitchfork of cycles", b, 0);
  long kbp = -1;
  for (long k = 0; k < b->n; k++)
    if (b->label[k] == WG_LB_BP) kbp = k;
  WG_CHECK_INT(count_label(b, WG_LB_BP), 1);
  WG_CHECK(kbp > 0);
  if (kbp > 0) {
    const double complex *mu = b->mu + 3 * kbp;
    double d1 = INFINITY, d2 = INFINITY; /* the two multipliers nearest 1 */
    for (int i = 0; i < 3; i++) {
      double d = cabs(mu[i] - 1.0);
      if (d < d1)
        d2 = d1, d1 = d;
      else if (d < d2)
        d2 = d;
    }
    fprintf(stderr, "    BP at p = %.12f, |mu - 1| = %.2e, %.2e, T - 2 pi = %.1e\n", b->p[kbp], d1,
            d2, b->T[kbp] - 2 * M_PI);
    WG_CHECK_NEAR(b->p[kbp], 1.0, 1e-8);
    WG_CHECK(d2 < 1e-8);
    WG_CHECK_NEAR(b->T[kbp], 2 * M_PI, 1e-8);
    double xb[3];
    pf_mul(1, b->x + 3 * kbp, xb);
    WG_CHECK(fabs(xb[2]) < 1e-10);
    /* the emitted branches: z = +-sqrt(p - 1) (constant along the orbit) */
    for (int dir = -1; dir <= 1; dir += 2) {
      wg_cont_opts o2 = o;
      double uz[1] = {1.2};
      o2.ds = 0.01, o2.dsmax = 0.05, o2.dir = dir, o2.uz = uz, o2.nuz = 1;
      wg_branch *d = NULL;
      WG_CHECK_STATUS(wg_cont_lco_switch(s, b, kbp, &o2, &d, &err), WG_OK);
      if (!d) continue;
      long ku = -1;
      for (long k = 0; k < d->n; k++)
        if (d->label[k] == WG_LB_UZ) ku = k;
      WG_CHECK(ku > 0);
      if (ku > 0) {
        double xu[3];
        pf_mul(1, d->x + 3 * ku, xu);
        fprintf(stderr, "    switch dir %+d: z = %.10f, r = %.10f at p = 1.2\n", dir, xu[2],
                hypot(xu[0], xu[1]));
        WG_CHECK_NEAR(fabs(xu[2]), sqrt(0.2), 1e-8);
        WG_CHECK_NEAR(hypot(xu[0], xu[1]), 1.0, 1e-8);
      }
      wg_branch_free(d);
    }
  }
  wg_branch_free(b);
  wg_system_free(s);
}

/* ---- 6. the Lee airfoil (Dimitriadis 2008 Sec. V): cubic pitch stiffness beta = 80 ------------- */

/* The critical pair at U of the linearisation about x = 0: lambda (Im > 0, largest real part)
 * and its eigenvector. */
static double complex lee_crit(wg_system *s, int ip, double U, double complex *v) {
  wg_err err;
  int n = s->nx;
  wg_system_set_param(s, ip, U, &err);
  wg_mat *A = wg_mat_new(n, n, WG_REAL, &err), *w = wg_mat_new(n, 1, WG_COMPLEX, &err),
         *V = wg_mat_new(n, n, WG_COMPLEX, &err);
  double x[16] = {0};
  wg_system_jac(s, 0.0, x, WG_RE(A), &err);
  WG_CHECK_STATUS(wg_la_eig(w, V, NULL, A, &err), WG_OK);
  int best = -1;
  for (int i = 0; i < n; i++)
    if (cimag(WG_CX(w)[i]) > 1e-6 && (best < 0 || creal(WG_CX(w)[i]) > creal(WG_CX(w)[best])))
      best = i;
  double complex lam = WG_CX(w)[best];
  if (v)
    for (int i = 0; i < n; i++) v[i] = WG_CAT(V, i, best);
  wg_mat_free(A), wg_mat_free(w), wg_mat_free(V);
  return lam;
}

/* The Lee airfoil system of Dimitriadis 2008 Sec. V and its Hopf point (flutter speed by a secant on
 * Re lambda(U) = 0, the critical eigenvector with |v| = 1, vr . vi = 0). */
typedef struct lee_case {
  wg_model *m;
  wg_nl *cub;
  wg_system *s;
  int ip;
  double UL;
  double xh[8], vr[8], vi[8];
  wg_hopf h;
} lee_case;

static int lee_open(lee_case *L) {
  wg_err err;
  memset(L, 0, sizeof *L);
  L->m = wg_test_lee_model(&err);
  L->cub = wg_test_cubic_alpha(80.0, &err);
  if (!L->m || !L->cub) {
    fprintf(stderr, "Lee model: %s\n", err.msg);
    WG_CHECK(0);
    return 0;
  }
  wg_nl *cub = L->cub;
  const wg_nl *el[1] = {cub};
  wg_system *s = L->s = wg_system_model(L->m, 1, el, 6.2851, 1.0, 0.0, &err);
  WG_CHECK(s != NULL);
  if (!s) return 0;
  int n = s->nx, ip = L->ip = wg_system_param_index(s, "U");
  WG_CHECK_INT(n, 8);
  /* the flutter speed: secant on Re lambda(U) = 0 */
  double U0 = 6.2, U1 = 6.4, f0 = creal(lee_crit(s, ip, U0, NULL)),
         f1 = creal(lee_crit(s, ip, U1, NULL));
  for (int k = 0; k < 30 && fabs(U1 - U0) > 1e-12; k++) {
    double U2 = U1 - f1 * (U1 - U0) / (f1 - f0);
    U0 = U1, f0 = f1, U1 = U2, f1 = creal(lee_crit(s, ip, U1, NULL));
  }
  double UL = L->UL = U1;
  double complex v[8];
  double complex lam = lee_crit(s, ip, UL, v);
  /* the eigenvector with |v| = 1 and vr . vi = 0 */
  double rr = 0, ii = 0, ri = 0;
  for (int i = 0; i < n; i++)
    rr += creal(v[i]) * creal(v[i]), ii += cimag(v[i]) * cimag(v[i]),
        ri += creal(v[i]) * cimag(v[i]);
  double th = 0.5 * atan2(-2 * ri, rr - ii);
  for (int i = 0; i < n; i++) {
    double complex z = v[i] * cexp(I * th);
    L->xh[i] = 0, L->vr[i] = creal(z), L->vi[i] = cimag(z);
  }
  wg_hopf h = {.nx = n, .p = UL, .omega = cimag(lam), .x = L->xh, .vr = L->vr, .vi = L->vi,
               .l1 = NAN};
  L->h = h;
  return 1;
}

static void lee_close(lee_case *L) {
  wg_system_free(L->s);
  wg_nl_free(L->cub);
  wg_model_free(L->m);
}

/* The options of the Lee branch runs: Hopf to U/U_L = 2.6, UZ at 1.5, 2.0, 2.5 (uz: 3 values,
 * borrowed). */
static void lee_opts(const lee_case *L, wg_cont_opts *o, double *uz) {
  double UL = L->UL;
  wg_cont_opts_default(o);
  o->ip = L->ip;
  o->pmin = 0.5 * UL, o->pmax = 2.6 * UL;
  /* the timing settings: integrator tolerance 1e-8, corrector 1e-7 (the amplitudes agree with
   * a corrector at rtol 1e-12 to ~1e-8 relative, checked below) */
  o->rtol = 1e-8, o->atol = 1e-11;
  o->newton_tol = 1e-7;
  o->dsmax = 0.3;
  uz[0] = 1.5 * UL, uz[1] = 2.0 * UL, uz[2] = 2.5 * UL;
  o->uz = uz, o->nuz = 3;
}

static void test_lee(void) {
  wg_err err;
  lee_case Lc;
  if (!lee_open(&Lc)) {
    lee_close(&Lc);
    return;
  }
  wg_system *s = Lc.s;
  int ip = Lc.ip;
  double UL = Lc.UL;
  fprintf(stderr, "  Lee: U*_L = %.6f (Dimitriadis 2008: 6.2851), omega = %.6f\n", UL, Lc.h.omega);
  WG_CHECK_NEAR(UL, 6.2851, 1e-3);
  wg_hopf h = Lc.h;
  wg_cont_opts o;
  double uzv[3];
  lee_opts(&Lc, &o, uzv);
  double eps = 0;
  wg_branch *b = NULL;
  double t0 = now();
  WG_CHECK_STATUS(wg_cont_lco_from_hopf(s, &h, eps, &o, &b, &err), WG_OK);
  double t1 = now();
  if (!b) {
    fprintf(stderr, "  Lee: %s\n", err.msg);
  } else {
    summary("Lee airfoil branch, Hopf to U/U_L = 2.6", b, t1 - t0);
    if (getenv("WG_DEBUG"))
      for (long k = 0; k < b->n; k++)
        fprintf(stderr, "%3ld %-2s U/UL=%.6f T=%.4f amax=%.5f hmax=%.5f dpds=%.3e ds=%.3e it=%d st=%d mu_err=%.1e\n", k,
                wg_label_name(b->label[k]), b->p[k] / UL, b->T[k], b->xmax[8 * k + 1],
                b->xmax[8 * k], b->tangent_p[k], b->ds[k], b->iters[k], b->stable[k], b->mu_err[k]);
    WG_CHECK_INT(count_label(b, WG_LB_LP), 2);
    int nlp = 0;
    for (long k = 0; k < b->n; k++)
      if (b->label[k] == WG_LB_LP) {
        double r = b->p[k] / UL;
        fprintf(stderr, "    LP at U/U_L = %.6f (pitch amplitude %.5f rad)\n", r,
                b->xmax[8 * k + 1]);
        WG_CHECK_NEAR(r, nlp == 0 ? 2.35 : 1.85, 0.05);
        nlp++;
      }
    WG_CHECK_INT(b->label[b->n - 1], WG_LB_EP);
    WG_CHECK_NEAR(b->p[b->n - 1], 2.6 * UL, 1e-8);
    /* the stability along the branch (Dimitriadis 2008 Fig. 2): stable to the first fold, unstable
     * between the folds, stable after the second */
    int seg = 0, bad = 0;
    for (long k = 1; k < b->n; k++) {
      if (b->label[k] == WG_LB_LP) {
        seg++;
        continue;
      }
      if (b->stable[k] != (seg == 1 ? 0 : 1)) bad++;
    }
    WG_CHECK_INT(bad, 0);
    WG_CHECK_INT(count_label(b, WG_LB_UZ), 5); /* 1.5, 2.0 on each of the three parts, 2.5 */
    /* accuracy: the UZ points re-corrected with rtol = 1e-12 */
    wg_cont_opts ot = o;
    ot.rtol = 1e-12, ot.atol = 1e-15, ot.newton_tol = 1e-11, ot.max_newton = 12;
    double emax = 0;
    for (long k = 0; k < b->n; k++)
      if (b->label[k] == WG_LB_UZ || b->label[k] == WG_LB_EP) {
        double xr[8], Tr = b->T[k], amp = 0, e = 0;
        memcpy(xr, b->x + 8 * k, sizeof xr);
        wg_system_set_param(s, ip, b->p[k], &err);
        WG_CHECK_STATUS(wg_lco_correct(s, xr, &Tr, &ot, NULL, NULL, &err), WG_OK);
        for (int i = 0; i < 8; i++) {
          amp = fmax(amp, 0.5 * (b->xmax[8 * k + i] - b->xmin[8 * k + i]));
          e = fmax(e, fabs(xr[i] - b->x[8 * k + i]));
        }
        emax = fmax(emax, fmax(e / amp, fabs(Tr - b->T[k]) / Tr));
        fprintf(stderr, "    %s U/U_L = %.4f: pitch %.8f plunge %.8f T %.8f stable %d\n",
                wg_label_name(b->label[k]), b->p[k] / UL, b->xmax[8 * k + 1], b->xmax[8 * k],
                b->T[k], b->stable[k]);
      }
    fprintf(stderr, "    relative difference from the rtol = 1e-12 corrector: %.2e\n", emax);
    WG_CHECK(emax < 1e-5);
  }
  wg_branch_free(b);
  lee_close(&Lc);
}

/* ---- 4. the variational Jacobian against differences of the flow map; Jacobian options ---- */

/* phi(x0, T) by the plain integrator (independent of the shooting code). */
static void plain_flow(wg_system *s, const double *x0, double T, double *xT) {
  wg_err err;
  wg_ode_opts oo;
  wg_ode_opts_default(&oo);
  oo.method = WG_ODE_DOP853, oo.rtol = 1e-13, oo.atol = 1e-15;
  wg_ode *ode = wg_ode_new(s, &oo, &err);
  wg_ode_init(ode, 0.0, x0, &err);
  WG_CHECK_STATUS(wg_ode_advance(ode, T, NULL, &err), WG_OK);
  memcpy(xT, wg_ode_state(ode), (size_t)s->nx * sizeof(double));
  wg_ode_free(ode);
}

static void check_flow_jac(wg_system *s, int ip, const double *x0, double T, const char *what) {
  wg_err err;
  int n = s->nx;
  wg_cont_opts o;
  wg_cont_opts_default(&o);
  o.ip = ip;
  o.rtol = 1e-12, o.atol = 1e-14;
  double xT[16], Phi[256], S[16], xp[16], xm[16], y[16];
  WG_CHECK_STATUS(wg_lco_flow(s, x0, T, &o, xT, Phi, S, &err), WG_OK);
  plain_flow(s, x0, T, y);
  double ex = 0, ephi = 0, es = 0, sc = 0, ss = 0;
  for (int i = 0; i < n; i++) ex = fmax(ex, fabs(xT[i] - y[i]));
  for (int j = 0; j < n; j++) {
    double h = 1e-4 * fmax(1.0, fabs(x0[j]));
    memcpy(y, x0, (size_t)n * sizeof(double));
    y[j] = x0[j] + h;
    plain_flow(s, y, T, xp);
    y[j] = x0[j] - h;
    plain_flow(s, y, T, xm);
    for (int i = 0; i < n; i++) {
      double d = (xp[i] - xm[i]) / (2 * h);
      ephi = fmax(ephi, fabs(Phi[i + n * j] - d));
      sc = fmax(sc, fabs(d));
    }
  }
  double p0 = s->p[ip], hp = 1e-4 * fmax(1.0, fabs(p0));
  wg_system_set_param(s, ip, p0 + hp, &err);
  plain_flow(s, x0, T, xp);
  wg_system_set_param(s, ip, p0 - hp, &err);
  plain_flow(s, x0, T, xm);
  wg_system_set_param(s, ip, p0, &err);
  for (int i = 0; i < n; i++) {
    double d = (xp[i] - xm[i]) / (2 * hp);
    es = fmax(es, fabs(S[i] - d));
    ss = fmax(ss, fabs(d));
  }
  fprintf(stderr,
          "  %s: flow map vs plain integration %.1e; Phi vs central differences %.1e (of "
          "%.2g); dphi/dp %.1e (of %.2g)\n",
          what, ex, ephi, sc, es, ss);
  WG_CHECK(ex < 1e-9 * fmax(1.0, sc));
  WG_CHECK(ephi < 1e-6 * fmax(1.0, sc));
  WG_CHECK(es < 1e-6 * fmax(1.0, ss));
}

/* ---- 6. a discontinuous field: the saltation matrix ------------------------------------------
 * x'' + 2 zeta x' + x = F sign(x' - vb): a linear oscillator driven by a negative Coulomb
 * friction on the switching surface g = v - vb. With vb = 0 each half-cycle is a damped
 * oscillation about +-F, so the symmetric cycle has A - F = (A + F) r, r = exp(-zeta pi / wd),
 * wd = sqrt(1 - zeta^2): A = F (1 + r) / (1 - r), T = 2 pi / wd, and the nontrivial multiplier
 * is the square of the half-map's slope, r^2. The field jumps by 2F at every event: without the
 * saltation the monodromy's determinant would be exp(-2 zeta T) = r^4 (the multiplier r^4), the
 * saltation multiplies it by (n . f+)/(n . f-) = (A + F)/(A - F) = 1/r per event.
 * p = (zeta, F, vb). */
static wg_status f_fric(wg_system *s, double t, const double *x, double *dx, wg_err *e) {
  (void)t, (void)e;
  double z = s->p[0], F = s->p[1], vb = s->p[2];
  double sg = s->use_modes ? (double)s->mode[0] : (x[1] - vb >= 0 ? 1.0 : -1.0);
  dx[0] = x[1];
  dx[1] = -x[0] - 2 * z * x[1] + F * sg;
  return WG_OK;
}
static wg_status j_fric(wg_system *s, double t, const double *x, double *J, wg_err *e) {
  (void)t, (void)x, (void)e;
  J[0] = 0, J[1] = -1, J[2] = 1, J[3] = -2 * s->p[0];
  return WG_OK;
}
static wg_status sw_fric(wg_system *s, double t, const double *x, double *g, wg_err *e) {
  (void)t, (void)e;
  g[0] = x[1] - s->p[2];
  return WG_OK;
}

static void test_friction(void) {
  wg_err err;
  wg_system *s = make(2, "negative friction", f_fric, j_fric, NULL); /* df/dp by differences */
  static int mode[1] = {1};
  s->nsw = 1, s->mode = mode, s->sw = sw_fric;
  wg_system_add_param(s, "zeta", 0.05);
  wg_system_add_param(s, "F", 1.0);
  wg_system_add_param(s, "vb", 0.0);
  /* the variational flow with saltations against central differences of the event-located
   * flow map, across several events, in zeta, F and (a moving surface) vb */
  double xa[2] = {3.0, 0.4};
  check_flow_jac(s, 0, xa, 9.0, "friction, d/dzeta");
  check_flow_jac(s, 1, xa, 9.0, "friction, d/dF");
  wg_system_set_param(s, 2, 0.3, &err);
  check_flow_jac(s, 2, xa, 9.0, "friction, surface v = vb, d/dvb");
  wg_system_set_param(s, 2, 0.0, &err);
  /* the cycle and its multipliers */
  double z = 0.05, wd = sqrt(1 - z * z), r = exp(-z * M_PI / wd), A = (1 + r) / (1 - r);
  double x0[2] = {0.0, 0.9 * A}, T = 2 * M_PI / wd * 1.02;
  double complex mu[2];
  wg_cont_opts o;
  wg_cont_opts_default(&o);
  o.max_newton = 20;
  WG_CHECK_STATUS(wg_lco_correct(s, x0, &T, &o, mu, NULL, &err), WG_OK);
  fprintf(stderr, "  friction cycle: T = %.12f (exact %.12f), mu = %.10f %.10f (exact 1, r^2 = %.10f;"
          " r^4 = %.6f without saltation)\n", T, 2 * M_PI / wd, creal(mu[0]), creal(mu[1]),
          r * r, r * r * r * r);
  WG_CHECK_NEAR(T, 2 * M_PI / wd, 1e-9);
  WG_CHECK_CNEAR(mu[0], 1.0, 1e-8);
  WG_CHECK_CNEAR(mu[1], r * r, 1e-8);
  /* a branch in F: A = F (1 + r) / (1 - r), T and the multiplier do not change */
  o.ip = 1, o.pmin = 0.5, o.pmax = 3.0, o.dsmax = 0.2;
  double uz[2] = {2.0, 2.5};
  o.uz = uz, o.nuz = 2;
  wg_branch *b = NULL;
  double t0 = now();
  WG_CHECK_STATUS(wg_cont_lco(s, x0, T, &o, &b, &err), WG_OK);
  double t1 = now();
  if (b) {
    summary("friction branch in F", b, t1 - t0);
    WG_CHECK_INT(b->status, WG_OK);
    WG_CHECK_INT(count_label(b, WG_LB_UZ), 2);
    double ea = 0, em = 0;
    for (long k = 0; k < b->n; k++) {
      ea = fmax(ea, fabs(b->xmax[2 * k] - b->p[k] * A) / (b->p[k] * A));
      em = fmax(em, cabs(b->mu[2 * k + 1] - r * r));
      WG_CHECK_NEAR(b->T[k], 2 * M_PI / wd, 1e-8);
      WG_CHECK_INT(b->stable[k], 1);
    }
    fprintf(stderr, "    max errors: amplitude %.2e (relative), multiplier %.2e\n", ea, em);
    WG_CHECK(ea < 1e-7);
    WG_CHECK(em < 1e-8);
    WG_CHECK_NEAR(b->p[b->n - 1], 3.0, 1e-9);
    wg_branch_free(b);
  }
  wg_system_free(s);
}

static void test_jacobians(void) {
  wg_err err;
  wg_system *s = make_rossler();
  double x0[3], T;
  ros_start(s, x0, &T);
  check_flow_jac(s, 0, x0, T, "Rossler");
  /* a point off the cycle and another parameter */
  double x1[3] = {x0[0] + 0.3, x0[1] - 0.2, x0[2] + 0.1};
  check_flow_jac(s, 1, x1, 0.7 * T, "Rossler (off the cycle, d/da)");
  /* the three Jacobian options converge to the same orbit */
  double xr[3][3], Tr[3];
  double complex mu[3][3];
  int its[3];
  for (int jac = 0; jac < 3; jac++) {
    wg_cont_opts o;
    wg_cont_opts_default(&o);
    o.jac = (wg_shoot_jac)jac;
    o.max_newton = 20;
    o.phase_index = 1; /* y fixed: the upward section y = 0 of the start */
    memcpy(xr[jac], x0, sizeof x0);
    xr[jac][0] += 0.05, xr[jac][2] -= 0.01;
    Tr[jac] = T * 1.01;
    WG_CHECK_STATUS(wg_lco_correct(s, xr[jac], &Tr[jac], &o, mu[jac], &its[jac], &err), WG_OK);
    fprintf(stderr, "  %s corrector: %d iterations, T = %.12f, mu = %.8f %.8f %.3e\n",
            jac == 0 ? "variational" : (jac == 1 ? "finite-difference" : "Broyden"), its[jac],
            Tr[jac], creal(mu[jac][0]), creal(mu[jac][1]), creal(mu[jac][2]));
  }
  for (int jac = 1; jac < 3; jac++) {
    WG_CHECK_NEAR(Tr[jac], Tr[0], 1e-8);
    for (int i = 0; i < 3; i++) WG_CHECK_NEAR(xr[jac][i], xr[0][i], 1e-8);
    for (int i = 0; i < 3; i++) WG_CHECK_CNEAR(mu[jac][i], mu[0][i], 1e-4);
  }
  WG_CHECK_NEAR(xr[0][1], 0.0, 1e-12);
  WG_CHECK_NEAR(T, Tr[0], 1e-6); /* the start's section-to-section time */
  /* a branch with each option: the same PD */
  for (int jac = 1; jac < 3; jac++) {
    wg_cont_opts o;
    wg_cont_opts_default(&o);
    o.jac = (wg_shoot_jac)jac;
    o.pmin = 2.0, o.pmax = 3.0, o.dsmax = 0.1;
    o.max_newton = 12;
    wg_system_set_param(s, 0, 2.5, &err);
    wg_branch *b = NULL;
    double t0 = now();
    WG_CHECK_STATUS(wg_cont_lco(s, x0, T, &o, &b, &err), WG_OK);
    double t1 = now();
    if (!b) continue;
    summary(jac == 1 ? "Rossler, finite-difference Jacobian" : "Rossler, Broyden", b, t1 - t0);
    WG_CHECK_INT(count_label(b, WG_LB_PD), 1);
    for (long k = 0; k < b->n; k++)
      if (b->label[k] == WG_LB_PD) WG_CHECK_NEAR(b->p[k], 2.832445, 1e-4);
    wg_branch_free(b);
  }
  wg_system_free(s);
}

/* ---- 5. errors and stops ------------------------------------------------------------------- */
static void interrupt_at_3(void *ud, long step, double p, double T) {
  (void)ud, (void)p, (void)T;
  if (step == 3) wg_interrupt_request();
}

static void test_errors(void) {
  wg_err err;
  wg_system *s = make(2, "hopf normal form", f_super, j_super, p_super);
  wg_system_add_param(s, "mu", 0.25);
  wg_system_add_param(s, "w", 2.0);
  double g[2] = {0.5, 0.0};
  wg_branch *b = (wg_branch *)&err; /* must be reset to NULL on failure */
  wg_cont_opts o;
#define BAD(field, value, status, name)                                        \
  do {                                                                         \
    wg_cont_opts_default(&o);                                                  \
    o.field = value;                                                           \
    WG_CHECK_STATUS(wg_cont_lco(s, g, M_PI, &o, &b, &err), status);            \
    WG_CHECK_MSG(&err, name);                                                  \
    WG_CHECK(b == NULL);                                                       \
  } while (0)
  BAD(dsmin, -1.0, WG_EARG, "dsmin");
  BAD(ds, 10.0, WG_EARG, "ds");
  BAD(kappa, 2.0, WG_EARG, "kappa");
  BAD(phase_index, 5, WG_EARG, "phase_index");
  BAD(ip, 7, WG_EARG, "ip");
  BAD(dir, 0, WG_EARG, "dir");
  BAD(max_newton, 0, WG_EARG, "max_newton");
  BAD(nsamples, 2, WG_EARG, "nsamples");
  BAD(segments, 0, WG_EARG, "segments");
  BAD(segments, 300, WG_EARG, "segments"); /* more than nsamples = 256 */
  BAD(pmax, 0.1, WG_EARG, "outside [pmin, pmax]");
  BAD(nuz, 2, WG_EARG, "nuz");
#undef BAD
  wg_cont_opts_default(&o);
  WG_CHECK_STATUS(wg_cont_lco(s, g, -1.0, &o, &b, &err), WG_EARG);
  WG_CHECK_MSG(&err, "T0");
  /* no cycle at mu < 0: the corrector fails with a status, no branch */
  wg_system_set_param(s, 0, -0.5, &err);
  WG_CHECK_STATUS(wg_cont_lco(s, g, M_PI, &o, &b, &err), WG_ENOCONV);
  WG_CHECK(b == NULL);
  fprintf(stderr, "  no cycle: %s\n", err.msg);
  double x0[2] = {0.5, 0.0}, T = M_PI;
  WG_CHECK_STATUS(wg_lco_correct(s, x0, &T, &o, NULL, NULL, &err), WG_ENOCONV);
  /* max_steps */
  wg_system_set_param(s, 0, 0.25, &err);
  o.max_steps = 4;
  WG_CHECK_STATUS(wg_cont_lco(s, g, M_PI, &o, &b, &err), WG_OK);
  if (b) {
    WG_CHECK_INT(b->steps, 4);
    WG_CHECK_INT(b->status, WG_OK);
    WG_CHECK(strstr(b->reason, "max_steps") != NULL);
    wg_branch_free(b);
  }
  /* interruption from the progress callback after 3 steps */
  wg_cont_opts_default(&o);
  o.progress = interrupt_at_3;
  WG_CHECK_STATUS(wg_cont_lco(s, g, M_PI, &o, &b, &err), WG_OK);
  if (b) {
    WG_CHECK_INT(b->status, WG_EINTR);
    WG_CHECK_INT(b->steps, 3);
    WG_CHECK_INT(b->n, 4);
    fprintf(stderr, "  interrupted: %s\n", b->reason);
    wg_branch_free(b);
  }
  wg_interrupt_clear();
  wg_system_free(s);
  /* natural continuation cannot pass a fold: the step falls below dsmin there */
  s = make(2, "subcritical form", f_sub, j_sub, p_sub);
  wg_system_add_param(s, "mu", 0.5);
  wg_cont_opts_default(&o);
  o.natural = 1, o.dir = -1, o.pmin = -1, o.pmax = 1, o.ds = 0.05, o.dsmax = 0.1;
  o.dsmin = 1e-4;
  double r2 = (1 + sqrt(3.0)) / 2, x1[2] = {sqrt(r2), 0.0};
  WG_CHECK_STATUS(wg_cont_lco(s, x1, 2 * M_PI, &o, &b, &err), WG_OK);
  if (b) {
    fprintf(stderr, "  natural at the fold: %s\n", b->reason);
    WG_CHECK_INT(b->status, WG_ENOCONV);
    WG_CHECK(strstr(b->reason, "dsmin") != NULL);
    WG_CHECK(b->p[b->n - 1] > -0.25 && b->p[b->n - 1] < -0.24);
    wg_branch_free(b);
  }
  wg_system_free(s);
}

/* ==== multiple shooting (opts.segments > 1) =================================================== */

/* ---- 7. the supercritical Hopf normal form with 4 segments: the analytic radius sqrt(mu),
 * period pi and nontrivial multiplier exp(-2 mu pi) along the branch from the Hopf point; the
 * corrector with each Jacobian option ---- */
static void test_ms_super(void) {
  wg_err err;
  wg_system *s = make(2, "hopf normal form", f_super, j_super, p_super);
  wg_system_add_param(s, "mu", 0.01);
  wg_system_add_param(s, "w", 2.0);
  wg_cont_opts o;
  wg_cont_opts_default(&o);
  o.pmin = -1, o.pmax = 1.0;
  o.dsmax = 0.5;
  o.segments = 4;
  for (int jac = 0; jac < 3; jac++) {
    wg_cont_opts oj = o;
    oj.jac = (wg_shoot_jac)jac;
    oj.max_newton = 20;
    double x0[2] = {0.12, 0.01}, T = 3.0;
    double complex mu[2];
    int it = 0;
    WG_CHECK_STATUS(wg_lco_correct(s, x0, &T, &oj, mu, &it, &err), WG_OK);
    fprintf(stderr, "  4 segments, %s corrector: %d iterations, r = %.12f, T = %.12f, mu = %.12f\n",
            jac == 0 ? "variational" : (jac == 1 ? "finite-difference" : "Broyden"), it,
            hypot(x0[0], x0[1]), T, creal(mu[1]));
    WG_CHECK_NEAR(hypot(x0[0], x0[1]), 0.1, 1e-9);
    WG_CHECK_NEAR(T, M_PI, 1e-9);
    WG_CHECK_CNEAR(mu[0], 1.0, jac == 1 ? 1e-5 : 1e-7);
    WG_CHECK_CNEAR(mu[1], exp(-2 * 0.01 * M_PI), jac == 1 ? 1e-5 : 1e-7);
  }
  double xh[2] = {0, 0}, vr[2] = {1 / sqrt(2.0), 0}, vi[2] = {0, -1 / sqrt(2.0)};
  wg_hopf h = {.nx = 2, .p = 0.0, .omega = 2.0, .x = xh, .vr = vr, .vi = vi, .l1 = NAN};
  wg_system_set_param(s, 0, 0.0, &err);
  wg_branch *b = NULL;
  double t0 = now();
  WG_CHECK_STATUS(wg_cont_lco_from_hopf(s, &h, 1e-3, &o, &b, &err), WG_OK);
  double t1 = now();
  if (b) {
    summary("supercritical Hopf branch, 4 segments", b, t1 - t0);
    check_super_branch(b, 1e-8, 1);
  }
  wg_branch_free(b);
  wg_system_free(s);
}

/* The multipliers of point k of a against those of point l of b: max over a's of the distance
 * to the nearest of b's, relative to max(1, |mu|). */
static double mu_dist(const wg_branch *a, long k, const wg_branch *b, long l) {
  int n = a->nx;
  double e = 0;
  for (int i = 0; i < n; i++) {
    double complex v = a->mu[(size_t)k * n + i];
    double d = INFINITY;
    for (int j = 0; j < n; j++) d = fmin(d, cabs(v - b->mu[(size_t)l * n + j]));
    e = fmax(e, d / fmax(1.0, cabs(v)));
  }
  return e;
}

/* ---- 8. the Lee airfoil branch with 4 segments against single shooting (a second method):
 * the folds at the same U to 1e-6 (U/U_L), the same multipliers at the folds and at the UZ
 * points, the same stability; then the unstable middle LCO at U/U_L = 2.2 corrected from a
 * perturbed guess with 1 and 8 segments ---- */
static void test_ms_lee(void) {
  wg_err err;
  lee_case Lc;
  if (!lee_open(&Lc)) {
    lee_close(&Lc);
    return;
  }
  wg_system *s = Lc.s;
  int n = s->nx, ip = Lc.ip;
  double UL = Lc.UL;
  wg_cont_opts o;
  double uzv[3];
  lee_opts(&Lc, &o, uzv);
  uzv[1] = 2.2 * UL; /* UZ at 1.5, 2.2 (on all three sheets), 2.5 */
  wg_branch *b[2] = {NULL, NULL};
  for (int r = 0; r < 2; r++) {
    o.segments = r ? 4 : 1;
    wg_system_set_param(s, ip, UL, &err);
    double t0 = now();
    WG_CHECK_STATUS(wg_cont_lco_from_hopf(s, &Lc.h, 0, &o, &b[r], &err), WG_OK);
    double t1 = now();
    if (!b[r]) {
      fprintf(stderr, "  Lee (%d segments): %s\n", o.segments, err.msg);
      continue;
    }
    summary(r ? "Lee branch, 4 segments" : "Lee branch, single shooting", b[r], t1 - t0);
  }
  if (b[0] && b[1]) {
    WG_CHECK_INT(count_label(b[1], WG_LB_LP), 2);
    WG_CHECK_INT(count_label(b[1], WG_LB_UZ), 5);
    WG_CHECK_INT(b[1]->label[b[1]->n - 1], WG_LB_EP);
    /* the special points in order, pairwise */
    long k1 = 0, k0 = 0;
    double elp = 0, emu = 0, eT = 0, eamp = 0;
    int npair = 0, same_stab = 1;
    for (;;) {
      while (k1 < b[1]->n && b[1]->label[k1] != WG_LB_LP && b[1]->label[k1] != WG_LB_UZ) k1++;
      while (k0 < b[0]->n && b[0]->label[k0] != WG_LB_LP && b[0]->label[k0] != WG_LB_UZ) k0++;
      if (k1 >= b[1]->n || k0 >= b[0]->n) break;
      WG_CHECK_INT(b[1]->label[k1], b[0]->label[k0]);
      double dp = fabs(b[1]->p[k1] - b[0]->p[k0]) / UL, dm = mu_dist(b[1], k1, b[0], k0);
      fprintf(stderr,
              "    %s U/U_L: %.9f (4 segments) %.9f (1): T %.9f %.9f, pitch %.8f %.8f, "
              "multipliers differ by %.1e\n",
              wg_label_name(b[1]->label[k1]), b[1]->p[k1] / UL, b[0]->p[k0] / UL, b[1]->T[k1],
              b[0]->T[k0], b[1]->xmax[n * k1 + 1], b[0]->xmax[n * k0 + 1], dm);
      /* at a fold the multiplier +1 is double (a Jordan block): its computed pair moves as
       * the square root of any perturbation, so the multipliers are compared at the UZ points */
      if (b[1]->label[k1] == WG_LB_LP) elp = fmax(elp, dp);
      else emu = fmax(emu, dm);
      eT = fmax(eT, fabs(b[1]->T[k1] - b[0]->T[k0]) / b[0]->T[k0]);
      eamp = fmax(eamp, fabs(b[1]->xmax[n * k1 + 1] - b[0]->xmax[n * k0 + 1]) /
                            b[0]->xmax[n * k0 + 1]);
      if (b[1]->label[k1] == WG_LB_UZ) same_stab &= b[1]->stable[k1] == b[0]->stable[k0];
      npair++, k1++, k0++;
    }
    fprintf(stderr,
            "    4 segments vs single shooting: folds %.1e (U/U_L), periods %.1e, pitch "
            "amplitudes %.1e (relative), multipliers at the UZ points %.1e\n",
            elp, eT, eamp, emu);
    WG_CHECK_INT(npair, 7);
    WG_CHECK(elp < 1e-6);
    WG_CHECK(eT < 1e-6);
    WG_CHECK(eamp < 1e-6);
    WG_CHECK(emu < 1e-5);
    WG_CHECK(same_stab);
    /* the stability pattern along the 4-segment branch: stable, unstable, stable */
    int seg = 0, bad = 0;
    for (long k = 1; k < b[1]->n; k++) {
      if (b[1]->label[k] == WG_LB_LP) {
        seg++;
        continue;
      }
      if (b[1]->stable[k] != (seg == 1 ? 0 : 1)) bad++;
    }
    WG_CHECK_INT(bad, 0);
  }
  /* the unstable middle LCO at U/U_L = 2.2 (the UZ point between the folds) */
  long ku = -1;
  if (b[0])
    for (long k = 0; k < b[0]->n; k++)
      if (b[0]->label[k] == WG_LB_UZ && b[0]->stable[k] == 0) ku = k;
  WG_CHECK(ku > 0);
  if (ku > 0) {
    double mumax = 0;
    for (int i = 0; i < n; i++) mumax = fmax(mumax, cabs(b[0]->mu[(size_t)ku * n + i]));
    wg_cont_opts oc;
    wg_cont_opts_default(&oc);
    oc.ip = ip;
    oc.max_newton = 40;
    oc.newton_tol = 1e-9;
    oc.rtol = 1e-10, oc.atol = 1e-13;
    /* the reference: the branch point re-corrected */
    double xr[8], Tr = b[0]->T[ku];
    memcpy(xr, b[0]->x + (size_t)n * ku, sizeof xr);
    wg_system_set_param(s, ip, b[0]->p[ku], &err);
    double complex mur[8];
    WG_CHECK_STATUS(wg_lco_correct(s, xr, &Tr, &oc, mur, NULL, &err), WG_OK);
    fprintf(stderr, "  the unstable LCO at U/U_L = 2.2: T = %.10f, largest |mu| = %.4g\n", Tr,
            mumax);
    double amp = 0;
    for (int i = 0; i < n; i++)
      amp = fmax(amp, 0.5 * (b[0]->xmax[(size_t)n * ku + i] - b[0]->xmin[(size_t)n * ku + i]));
    /* 8 segments from the branch's orbit (the segments by integration of x0 over T): the same
     * cycle and multipliers */
    {
      wg_cont_opts o8 = oc;
      o8.segments = 8;
      double x8[8], T8 = b[0]->T[ku];
      double complex mu8[8];
      int it8 = 0;
      memcpy(x8, b[0]->x + (size_t)n * ku, sizeof x8);
      WG_CHECK_STATUS(wg_lco_correct(s, x8, &T8, &o8, mu8, &it8, &err), WG_OK);
      double ex = 0, em = 0;
      for (int i = 0; i < n; i++) {
        ex = fmax(ex, fabs(x8[i] - xr[i]) / amp);
        double d = INFINITY;
        for (int j = 0; j < n; j++) d = fmin(d, cabs(mu8[i] - mur[j]));
        em = fmax(em, d / fmax(1.0, cabs(mu8[i])));
      }
      fprintf(stderr,
              "    8 segments from the branch point: %d iterations, T %.10f, x0 differs by "
              "%.1e (of the amplitude), multipliers by %.1e\n",
              it8, T8, ex, em);
      WG_CHECK_NEAR(T8, Tr, 1e-8 * Tr);
      WG_CHECK(ex < 1e-7);
      WG_CHECK(em < 1e-6);
    }
    /* from a guess 2 % off (all states scaled, T + 1 %): the iteration counts. With the
     * segments made by integrating the guess, multiple shooting starts from the single
     * shooting orbit's error amplified along the segments (|mu| = 13 here), and is no better:
     * reported, not asserted (the strongly unstable case is test_ms_stiff) */
    {
      int segs[3] = {1, 2, 8};
      for (int r = 0; r < 3; r++) {
        wg_cont_opts og = oc;
        og.segments = segs[r];
        double xg[8], Tg = Tr * 1.01;
        for (int i = 0; i < n; i++) xg[i] = xr[i] * 1.02;
        int it = -1;
        wg_err e2;
        wg_status st = wg_lco_correct(s, xg, &Tg, &og, NULL, &it, &e2);
        if (st == WG_OK)
          fprintf(stderr, "    guess 2%% off, %d segment(s): %d iterations, T = %.10f%s\n", segs[r],
                  it, Tg, fabs(Tg - Tr) < 1e-6 ? "" : " (another cycle)");
        else
          fprintf(stderr, "    guess 2%% off, %d segment(s): no convergence (%s)\n", segs[r],
                  e2.msg);
      }
    }
  }
  wg_branch_free(b[0]);
  wg_branch_free(b[1]);
  lee_close(&Lc);
}

/* ---- 9. a strongly unstable branch: the subcritical form with a fast radial rate k,
 * r' = k r (mu + r^2 - r^4), theta' = 1 (p = (mu, k)). Its inner cycles r^2 = (1 - sqrt(1 +
 * 4 mu)) / 2 are unstable with the multiplier exp(2 pi k g'(r)), g' = 2 r^2 (1 - 2 r^2): up to
 * exp(pi k / 2) = 6.6e6 for k = 10. Single shooting integrates perturbations of the unstable
 * direction over the whole period (and their integration error with them) and crawls along
 * the inner branch; with 8 segments each segment grows them by exp(pi k / 16) = 7 at most. --- */
static wg_status f_stiff(wg_system *s, double t, const double *x, double *dx, wg_err *e) {
  (void)t, (void)e;
  double mu = s->p[0], k = s->p[1], r2 = x[0] * x[0] + x[1] * x[1], g = k * (mu + r2 - r2 * r2);
  dx[0] = g * x[0] - x[1];
  dx[1] = x[0] + g * x[1];
  return WG_OK;
}
static wg_status j_stiff(wg_system *s, double t, const double *x, double *J, wg_err *e) {
  (void)t, (void)e;
  double mu = s->p[0], k = s->p[1], a = x[0], b = x[1], r2 = a * a + b * b;
  double g = k * (mu + r2 - r2 * r2), gr = k * (1 - 2 * r2);
  J[0] = g + 2 * a * a * gr, J[1] = 1 + 2 * a * b * gr;
  J[2] = -1 + 2 * a * b * gr, J[3] = g + 2 * b * b * gr;
  return WG_OK;
}
static wg_status p_stiff(wg_system *s, double t, const double *x, int ip, double *o,
                         wg_err *e) {
  (void)t, (void)e;
  double mu = s->p[0], k = s->p[1], r2 = x[0] * x[0] + x[1] * x[1];
  double c = ip == 0 ? k : mu + r2 - r2 * r2;
  o[0] = c * x[0], o[1] = c * x[1];
  return WG_OK;
}

static void test_ms_stiff(void) {
  wg_err err;
  const double kr = 10.0;
  wg_branch *b[2] = {NULL, NULL};
  for (int r = 0; r < 2; r++) {
    wg_system *s = make(2, "stiff subcritical form", f_stiff, j_stiff, p_stiff);
    wg_system_add_param(s, "mu", 0.5);
    wg_system_add_param(s, "k", kr);
    wg_cont_opts o;
    wg_cont_opts_default(&o);
    o.pmin = -1, o.pmax = 1, o.dir = -1, o.max_steps = 150;
    o.segments = r ? 8 : 1;
    double uz[1] = {-0.1};
    o.uz = uz, o.nuz = 1;
    double r2 = (1 + sqrt(3.0)) / 2, x0[2] = {sqrt(r2), 0.0};
    double t0 = now();
    WG_CHECK_STATUS(wg_cont_lco(s, x0, 2 * M_PI, &o, &b[r], &err), WG_OK);
    double t1 = now();
    wg_system_free(s);
    if (!b[r]) continue;
    summary(r ? "stiff subcritical branch (k = 10), 8 segments"
              : "stiff subcritical branch (k = 10), single shooting",
            b[r], t1 - t0);
    /* errors on the part computed, against the analytic cycles */
    int seen = 0;
    double emax = 0, emu = 0, mumax = 0, pend = NAN;
    for (long k = 0; k < b[r]->n; k++) {
      if (b[r]->label[k] == WG_LB_LP) {
        seen = 1;
        if (r) WG_CHECK_NEAR(b[r]->p[k], -0.25, 1e-6);
        continue;
      }
      double mu = b[r]->p[k], disc = 1 + 4 * mu;
      double R2 = b[r]->x[2 * k] * b[r]->x[2 * k] + b[r]->x[2 * k + 1] * b[r]->x[2 * k + 1];
      if (disc < 0) continue;
      double want = (1 + (seen ? -1 : 1) * sqrt(disc)) / 2;
      double mw = exp(2 * M_PI * kr * 2 * want * (1 - 2 * want));
      int triv = cabs(b[r]->mu[2 * k] - 1) < cabs(b[r]->mu[2 * k + 1] - 1) ? 0 : 1;
      if (fabs(mu + 0.25) > 0.02) {
        emax = fmax(emax, fabs(R2 - want));
        emu = fmax(emu, cabs(b[r]->mu[2 * k + 1 - triv] - mw) / fmax(1.0, mw));
      }
      if (seen) mumax = fmax(mumax, cabs(b[r]->mu[2 * k + 1 - triv])), pend = mu;
    }
    fprintf(stderr,
            "    inner branch to mu = %.3g, largest multiplier %.3g; max errors r^2 %.2e, "
            "multiplier %.2e (relative)\n",
            pend, mumax, emax, emu);
    if (r) {
      WG_CHECK_INT(count_label(b[r], WG_LB_LP), 1);
      WG_CHECK_INT(count_label(b[r], WG_LB_UZ), 2);
      WG_CHECK(strstr(b[r]->reason, "shrank") != NULL); /* the whole inner branch, to mu = 0 */
      WG_CHECK(mumax > 1e6);
      WG_CHECK(emax < 1e-10);
      WG_CHECK(emu < 1e-5);
    }
  }
  if (b[0] && b[1]) {
    fprintf(stderr,
            "    Newton iterations: %ld (single shooting, %s) vs %ld (8 segments, %ld steps, "
            "%ld rejected)\n",
            b[0]->newton_iterations,
            strstr(b[0]->reason, "shrank") ? "whole branch" : "stopped early",
            b[1]->newton_iterations, b[1]->steps, b[1]->rejected);
    /* single shooting does not get through in the same budget, or needs far more work */
    WG_CHECK(!strstr(b[0]->reason, "shrank") ||
             b[0]->newton_iterations > 2 * b[1]->newton_iterations);
    WG_CHECK(b[1]->newton_iterations < b[0]->newton_iterations);
  }
  wg_branch_free(b[0]);
  wg_branch_free(b[1]);
}

/* ---- 10. Rossler with 3 segments: the Jacobian options give the single-shooting orbit; the
 * branch's PD at the same c; switching at it onto the period-2 branch (second PD) ---- */
static void test_ms_rossler(void) {
  wg_err err;
  wg_system *s = make_rossler();
  double x0[3], T;
  ros_start(s, x0, &T);
  double xr[4][3], Tr[4];
  double complex mu[4][3];
  for (int r = 0; r < 4; r++) { /* 0: single shooting; 1-3: 3 segments, jac = r - 1 */
    wg_cont_opts o;
    wg_cont_opts_default(&o);
    o.jac = (wg_shoot_jac)(r ? r - 1 : 0);
    o.segments = r ? 3 : 1;
    o.max_newton = 20;
    o.phase_index = 1;
    memcpy(xr[r], x0, sizeof x0);
    xr[r][0] += 0.05, xr[r][2] -= 0.01;
    Tr[r] = T * 1.01;
    int it = 0;
    WG_CHECK_STATUS(wg_lco_correct(s, xr[r], &Tr[r], &o, mu[r], &it, &err), WG_OK);
    fprintf(stderr, "  Rossler corrector, %s: %d iterations, T = %.12f, mu = %.8f %.8f %.3e\n",
            r == 0 ? "single shooting" : (r == 1 ? "3 segments, variational"
                                                 : (r == 2 ? "3 segments, finite differences"
                                                           : "3 segments, Broyden")),
            it, Tr[r], creal(mu[r][0]), creal(mu[r][1]), creal(mu[r][2]));
  }
  for (int r = 1; r < 4; r++) {
    WG_CHECK_NEAR(Tr[r], Tr[0], 1e-8);
    for (int i = 0; i < 3; i++) WG_CHECK_NEAR(xr[r][i], xr[0][i], 1e-8);
    for (int i = 0; i < 3; i++) WG_CHECK_CNEAR(mu[r][i], mu[0][i], r == 2 ? 1e-4 : 1e-7);
  }
  /* the branch and the switch, single shooting then 3 segments */
  double cpd[2] = {NAN, NAN}, cpd2[2] = {NAN, NAN};
  for (int r = 0; r < 2; r++) {
    wg_cont_opts o;
    wg_cont_opts_default(&o);
    o.pmin = 2.0, o.pmax = 3.2, o.dsmax = 0.1;
    o.segments = r ? 3 : 1;
    wg_system_set_param(s, 0, 2.5, &err);
    wg_branch *b = NULL, *d = NULL;
    WG_CHECK_STATUS(wg_cont_lco(s, x0, T, &o, &b, &err), WG_OK);
    if (!b) continue;
    long kpd = -1;
    for (long k = 0; k < b->n; k++)
      if (b->label[k] == WG_LB_PD) kpd = k;
    WG_CHECK_INT(count_label(b, WG_LB_PD), 1);
    if (kpd > 0) {
      cpd[r] = b->p[kpd];
      o.pmax = 4.0, o.dsmax = 0.05;
      double t0 = now();
      WG_CHECK_STATUS(wg_cont_lco_switch(s, b, kpd, &o, &d, &err), WG_OK);
      double t1 = now();
      if (d) {
        summary(r ? "Rossler period-2 branch, 3 segments" : "Rossler period-2 branch, single",
                d, t1 - t0);
        WG_CHECK_INT(d->label[0], WG_LB_PD);
        WG_CHECK_NEAR(d->T[0], 2 * b->T[kpd], 1e-12);
        WG_CHECK_INT(count_label(d, WG_LB_PD), 2); /* the start and the second doubling */
        for (long k = 1; k < d->n; k++)
          if (d->label[k] == WG_LB_PD) cpd2[r] = d->p[k];
        wg_branch_free(d);
      }
    }
    wg_branch_free(b);
  }
  fprintf(stderr, "    PD at c = %.9f (3 segments) %.9f (single); second PD %.9f %.9f\n", cpd[1],
          cpd[0], cpd2[1], cpd2[0]);
  WG_CHECK_NEAR(cpd[1], cpd[0], 1e-6);
  WG_CHECK_NEAR(cpd2[1], cpd2[0], 1e-5);
  wg_system_free(s);
}

/* ---- 11. the friction oscillator with 3 segments: events and saltations per segment give the
 * analytic period and multiplier r^2 ---- */
static void test_ms_friction(void) {
  wg_err err;
  wg_system *s = make(2, "negative friction", f_fric, j_fric, NULL);
  static int mode[1] = {1};
  s->nsw = 1, s->mode = mode, s->sw = sw_fric;
  wg_system_add_param(s, "zeta", 0.05);
  wg_system_add_param(s, "F", 1.0);
  wg_system_add_param(s, "vb", 0.0);
  double z = 0.05, wd = sqrt(1 - z * z), r = exp(-z * M_PI / wd), A = (1 + r) / (1 - r);
  wg_cont_opts o;
  wg_cont_opts_default(&o);
  o.max_newton = 20;
  o.segments = 3;
  double x0[2] = {0.0, 0.9 * A}, T = 2 * M_PI / wd * 1.02;
  double complex mu[2];
  int it = 0;
  WG_CHECK_STATUS(wg_lco_correct(s, x0, &T, &o, mu, &it, &err), WG_OK);
  fprintf(stderr, "  friction cycle, 3 segments: %d iterations, T = %.12f (exact %.12f), mu = %.10f "
          "(exact r^2 = %.10f)\n", it, T, 2 * M_PI / wd, creal(mu[1]), r * r);
  WG_CHECK_NEAR(T, 2 * M_PI / wd, 1e-9);
  WG_CHECK_CNEAR(mu[0], 1.0, 1e-8);
  WG_CHECK_CNEAR(mu[1], r * r, 1e-8);
  o.ip = 1, o.pmin = 0.5, o.pmax = 3.0, o.dsmax = 0.2;
  wg_branch *b = NULL;
  WG_CHECK_STATUS(wg_cont_lco(s, x0, T, &o, &b, &err), WG_OK);
  if (b) {
    summary("friction branch in F, 3 segments", b, 0.0);
    double ea = 0, em = 0;
    for (long k = 0; k < b->n; k++) {
      ea = fmax(ea, fabs(b->xmax[2 * k] - b->p[k] * A) / (b->p[k] * A));
      em = fmax(em, cabs(b->mu[2 * k + 1] - r * r));
      WG_CHECK_NEAR(b->T[k], 2 * M_PI / wd, 1e-8);
    }
    fprintf(stderr, "    max errors: amplitude %.2e (relative), multiplier %.2e\n", ea, em);
    WG_CHECK(ea < 1e-7);
    WG_CHECK(em < 1e-8);
    WG_CHECK_NEAR(b->p[b->n - 1], 3.0, 1e-9);
    wg_branch_free(b);
  }
  wg_system_free(s);
}

/* ---- 12. the caller's segment starts (opts.segment_starts): the stiff subcritical form of 9
 * with k = 40 at mu = -0.1, whose inner cycle r^2 = (1 - sqrt(1 + 4 mu)) / 2 (T = 2 pi) has the
 * multiplier exp(2 pi k g'(r)) ~ 1e19: integrating the start state over the period (single
 * shooting, or the segment starts of multiple shooting made by integration) throws even a
 * rounding error of x0 off the cycle onto the outer cycle or the equilibrium. From 16 given
 * segment starts (the exact cycle perturbed by 1e-3 in radius and 1e-3 in T, every segment
 * growing errors by exp(pi k g' / 8) ~ 15) Newton converges to the cycle; the branch follows it.
 * Bad segment starts give WG_EARG naming the numbers. ---- */
static void ms_circle(double R, double rel, int m, double *X) {
  for (int j = 0; j < m; j++) {
    double th = 2 * M_PI * j / m; /* theta' = 1: x(t) = R (cos t, sin t) on the cycle */
    X[2 * j] = R * (1 + rel) * cos(th), X[2 * j + 1] = R * (1 + rel) * sin(th);
  }
}

static void test_ms_given(void) {
  wg_err err;
  const double kr = 40.0, mu = -0.1;
  const int m = 16;
  wg_system *s = make(2, "stiff subcritical form", f_stiff, j_stiff, p_stiff);
  wg_system_add_param(s, "mu", mu);
  wg_system_add_param(s, "k", kr);
  double r2 = (1 - sqrt(1 + 4 * mu)) / 2, R = sqrt(r2);
  double gp = 2 * r2 * (1 - 2 * r2), mw = exp(2 * M_PI * kr * gp);
  double X[2 * 16], x0[2], T;
  wg_cont_opts o;
  wg_cont_opts_default(&o);
  o.max_newton = 20;
  /* 1. by integration from x0 on the cycle (single and 16 segments): not the inner cycle */
  for (int r = 0; r < 2; r++) {
    o.segments = r ? m : 1;
    x0[0] = R, x0[1] = 0, T = 2 * M_PI;
    double complex mu2[2];
    wg_status st = wg_lco_correct(s, x0, &T, &o, mu2, NULL, &err);
    double e = st == WG_OK ? fabs(x0[0] * x0[0] + x0[1] * x0[1] - r2) : NAN;
    fprintf(stderr, "  inner cycle (|mu| = %.2g) from x0 by integration, %d segment(s): %s%s%s "
            "(r^2 error %.2g)\n", mw, o.segments, wg_status_name(st), st == WG_OK ? "" : ": ",
            st == WG_OK ? "" : err.msg, e);
    WG_CHECK(st != WG_OK || !(e < 1e-6));
  }
  /* 2. from 16 given segment starts */
  ms_circle(R, 1e-3, m, X);
  o.segments = m, o.segment_starts = X, o.nsegment_starts = m;
  x0[0] = X[0], x0[1] = X[1], T = 2 * M_PI * (1 + 1e-3);
  double complex mus[2];
  int it = 0;
  WG_CHECK_STATUS(wg_lco_correct(s, x0, &T, &o, mus, &it, &err), WG_OK);
  double e2 = fabs(x0[0] * x0[0] + x0[1] * x0[1] - r2);
  fprintf(stderr, "  inner cycle from 16 given segment starts: %d iterations, r^2 error %.2e, T "
          "- 2 pi = %.2e, multipliers %.4g, %.4g (exact %.4g, 1)\n", it, e2, T - 2 * M_PI,
          cabs(mus[0]), cabs(mus[1]), mw);
  WG_CHECK(e2 < 1e-10);
  WG_CHECK_NEAR(T, 2 * M_PI, 1e-9);
  WG_CHECK(fabs(cabs(mus[0]) - mw) < 1e-3 * mw);
  /* 3. the branch from them (x0 NULL: x_0 is row 0) against the analytic inner cycles */
  wg_branch *b = NULL;
  o.pmin = -0.15, o.pmax = -0.05, o.max_steps = 40, o.dsmax = 0.1;
  WG_CHECK_STATUS(wg_cont_lco(s, NULL, 2 * M_PI * (1 + 1e-3), &o, &b, &err), WG_OK);
  if (b) {
    summary("inner branch (k = 40) from 16 given segment starts", b, 0.0);
    double emax = 0;
    for (long k = 0; k < b->n; k++) {
      double w = (1 - sqrt(1 + 4 * b->p[k])) / 2;
      emax = fmax(emax, fabs(b->x[2 * k] * b->x[2 * k] + b->x[2 * k + 1] * b->x[2 * k + 1] - w));
      WG_CHECK_NEAR(b->T[k], 2 * M_PI, 1e-8);
    }
    fprintf(stderr, "    %ld points to mu = %.4g, max r^2 error %.2e\n", b->n, b->p[b->n - 1],
            emax);
    WG_CHECK(b->n >= 3);
    WG_CHECK(emax < 1e-9);
    WG_CHECK_NEAR(b->p[b->n - 1], -0.05, 1e-9);
    wg_branch_free(b);
    b = NULL;
  }
  wg_system_set_param(s, 0, mu, &err);
  o.pmin = -HUGE_VAL, o.pmax = HUGE_VAL;
  /* 4. bad segment starts */
  o.nsegment_starts = 8; /* a count that is not segments */
  WG_CHECK_STATUS(wg_cont_lco(s, NULL, 2 * M_PI, &o, &b, &err), WG_EARG);
  WG_CHECK_MSG(&err, "8 segment starts given for segments = 16");
  WG_CHECK(b == NULL);
  x0[0] = X[0], x0[1] = X[1], T = 2 * M_PI;
  WG_CHECK_STATUS(wg_lco_correct(s, x0, &T, &o, NULL, NULL, &err), WG_EARG);
  WG_CHECK_MSG(&err, "16 x 2");
  o.nsegment_starts = m;
  X[2 * 5 + 1] = NAN;
  WG_CHECK_STATUS(wg_cont_lco(s, NULL, 2 * M_PI, &o, &b, &err), WG_EARG);
  WG_CHECK_MSG(&err, "segment start 5 (0-based), state 1 is not finite");
  ms_circle(R, 0, m, X);
  x0[0] = 2 * R;
  WG_CHECK_STATUS(wg_cont_lco(s, x0, 2 * M_PI, &o, &b, &err), WG_EARG);
  WG_CHECK_MSG(&err, "differs from segment start 0");
  o.segment_starts = NULL; /* a count without starts */
  WG_CHECK_STATUS(wg_cont_lco(s, X, 2 * M_PI, &o, &b, &err), WG_EARG);
  WG_CHECK_MSG(&err, "nsegment_starts = 16 with segment_starts NULL");
  o.segment_starts = X;
  wg_hopf *h = wg_hopf_new(2, &err);
  h->p = 0, h->omega = 1, h->x[0] = h->x[1] = 0, h->vr[0] = 1, h->vr[1] = 0, h->vi[0] = 0,
  h->vi[1] = 1;
  WG_CHECK_STATUS(wg_cont_lco_from_hopf(s, h, 0, &o, &b, &err), WG_EARG);
  WG_CHECK_MSG(&err, "segment_starts");
  wg_hopf_free(h);
  /* segment starts that are no orbit (all at one point) do not converge: a status, no branch */
  for (int j = 0; j < m; j++) X[2 * j] = R, X[2 * j + 1] = 0;
  WG_CHECK_STATUS(wg_cont_lco(s, NULL, 2 * M_PI, &o, &b, &err), WG_ENOCONV);
  WG_CHECK(b == NULL);
  fprintf(stderr, "  segment starts all at one point: %s\n", err.msg);
  wg_system_free(s);
}

int main(void) {
  test_friction();
  test_jacobians();
  test_errors();
  test_lee();
  test_super();
  test_rossler();
  test_switch();
  test_pitchfork();
  test_fold();
  test_ms_super();
  test_ms_lee();
  test_ms_stiff();
  test_ms_rossler();
  test_ms_friction();
  test_ms_given();
  return wg_test_report("test_cont_lco");
}
