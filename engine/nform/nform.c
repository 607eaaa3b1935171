/* The Hopf normal form of a system (nform.h; docs/methods/normal-forms.md has the derivation).
 *
 * wg_nform_hopf:
 *   1. p = h->p; x_E by Newton from h->x (wg_equilibrium, tol 1e-12);
 *   2. A = J(x_E), q, p, h11, h20, c1 and its error estimate by the kernel shared with
 *      equil.c's l1 (wagner/deriv.h: wg_deriv_hopf_coef; 2 x 17 Jacobians);
 *   3. x_p = -A^-1 f_p (f_p from wg_system_dfdp), J_p by fourth-order differences in p
 *      (4 Jacobians), dlambda = <p, J_p q> + <p, B(q, x_p)> with B(q, y) = (D_a J + i D_b J) y
 *      (the D's of step 2: no further evaluation);
 *   4. a system with switching functions: g evaluated at x_E and at x_E +- R v for v = Re q,
 *      Im q (R the largest stencil reach); any sign change refuses the point;
 *   5. the fifth order (nform5.c): the frozen normal form at p_c to order 5, and to order 3 at
 *      p_c +- delta, +- 2 delta (delta = 1e-3 max(1, |p_c|), x_E by Newton from x_E + x_p dp):
 *      d2lambda, dc1 and dq by fourth-order central differences. A failure there (a switching
 *      surface on the sampled circles, a resonance, no convergence) leaves has5 = 0.
 * The parameter is restored on return, whatever happens.
 */
#include "wagner/nform.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wagner/deriv.h"
#include "nform5.h"

#define COL LAPACK_COL_MAJOR

const char *wg_nform_kind_name(wg_nform_kind k) {
  switch (k) {
  case WG_NFORM_SUPERCRITICAL: return "supercritical";
  case WG_NFORM_SUBCRITICAL: return "subcritical";
  default: return "degenerate";
  }
}

wg_nform *wg_nform_new(int nx, wg_err *err) {
  if (nx < 2) {
    wg_err_set(err, WG_EARG, "nform: a Hopf point needs at least 2 states, got %d", nx);
    return NULL;
  }
  wg_nform *nf = calloc(1, sizeof *nf);
  double *w = calloc((size_t)4 * (size_t)nx, sizeof *w);
  double complex *z = calloc((size_t)8 * (size_t)nx, sizeof *z);
  if (!nf || !w || !z) {
    free(nf);
    free(w);
    free(z);
    wg_err_set(err, WG_ENOMEM, "nform: out of memory (%d states)", nx);
    return NULL;
  }
  nf->nx = nx;
  nf->ip = -1;
  nf->x = w, nf->xp = w + nx, nf->h11 = w + 2 * nx;
  nf->q = z, nf->padj = z + nx, nf->h20 = z + 2 * nx;
  nf->dq = z + 3 * nx, nf->h30 = z + 4 * nx, nf->h21 = z + 5 * nx, nf->h40 = z + 6 * nx;
  nf->h31 = z + 7 * nx, nf->h22 = w + 3 * nx;
  nf->has5 = 0;
  nf->c2 = nf->d2lambda = nf->dc1 = NAN;
  nf->c2_err = nf->l2 = nf->rho5 = NAN;
  nf->p_c = nf->omega = nf->l1 = nf->c1_err = nf->re_lambda = NAN;
  nf->c1 = nf->Ne = nf->dlambda = nf->dlambda_J = nf->c1_cubic = NAN;
  nf->kind = WG_NFORM_DEGENERATE;
  return nf;
}

void wg_nform_free(wg_nform *nf) {
  if (!nf) return;
  free(nf->x);
  free(nf->q);
  free(nf);
}

static double ninf(int n, const double *v) {
  double m = 0.0;
  for (int i = 0; i < n; i++) m = fmax(m, fabs(v[i]));
  return m;
}

/* refuses a switching surface within reach of the stencils around x along a and b */
static wg_status check_smooth(wg_system *s, const double *x, const double *a, const double *b,
                              wg_err *err) {
  if (s->nsw <= 0 || s->sw == NULL) return WG_OK;
  int n = s->nx, m = s->nsw;
  double *buf = malloc(((size_t)2 * (size_t)m + (size_t)n) * sizeof *buf);
  if (!buf) return wg_err_set(err, WG_ENOMEM, "nform: out of memory");
  double *g0 = buf, *g = buf + m, *xt = g + m;
  /* the largest reach: 2 steps of the doubled second-difference step, plus the Jacobian's own */
  double R = 4.0 * pow(DBL_EPSILON, 1.0 / 6.0) * (1.0 + ninf(n, x)) * 1.01;
  wg_status st = wg_system_sw(s, 0.0, x, g0, err);
  for (int i = 0; i < m && st == WG_OK; i++)
    if (g0[i] == 0.0)
      st = wg_err_set(err, WG_EUNSUPPORTED, "nform: the equilibrium lies on switching surface "
                      "%d: f is not smooth there, no normal form", i + 1);
  const double *v[2] = {a, b};
  for (int d = 0; d < 4 && st == WG_OK; d++) {
    const double *u = v[d / 2];
    double un = ninf(n, u), sg = (d % 2) ? -1.0 : 1.0;
    if (un == 0.0) continue;
    for (int i = 0; i < n; i++) xt[i] = x[i] + sg * R * u[i] / un;
    if ((st = wg_system_sw(s, 0.0, xt, g, err)) != WG_OK) break;
    for (int i = 0; i < m; i++)
      if ((g[i] > 0) != (g0[i] > 0)) {
        st = wg_err_set(err, WG_EUNSUPPORTED, "nform: switching surface %d passes within %.3g "
                        "of the equilibrium: f is not smooth there, no normal form", i + 1, R);
        break;
      }
  }
  free(buf);
  return st;
}

/* step 5: the fifth-order terms (nf holds steps 1-3; the parameter is p_c on entry) */
static wg_status fifth(wg_system *s, int ip, wg_nform *nf, wg_err *err) {
  int n = nf->nx;
  double pc = nf->p_c, del = 1e-3 * fmax(1.0, fabs(pc));
  double rho0 = sqrt(0.01 * nf->omega / cabs(nf->c1)); /* |c1| rho0^2 = 1 % of omega */
  if (!(rho0 > 0.0) || !isfinite(rho0)) return WG_OK;
  wg_nform5 o;
  wg_status st = wg_nform5_init(&o, n, err);
  if (st != WG_OK) return st;
  double *x = malloc((size_t)n * sizeof *x);
  double complex *qs = malloc((size_t)4 * (size_t)n * sizeof *qs), lam[5], c1[5];
  if (!x || !qs) {
    st = wg_err_set(err, WG_ENOMEM, "nform: out of memory (%d states)", n);
    goto out;
  }
  if ((st = wg_nform5_at(s, nf->x, nf->omega, nf->q, rho0, 5, &o, err)) != WG_OK) goto out;
  nf->c2 = o.c2;
  nf->c2_err = o.c2_err;
  for (int i = 0; i < n; i++) {
    nf->h30[i] = 6.0 * o.H30[i], nf->h21[i] = 2.0 * o.H21[i];
    nf->h40[i] = 24.0 * o.H40[i], nf->h31[i] = 6.0 * o.H31[i], nf->h22[i] = 4.0 * o.H22[i];
  }
  lam[2] = o.lambda, c1[2] = o.c1;
  for (int k = -2; k <= 2; k++) {
    if (k == 0) continue;
    if ((st = wg_system_set_param(s, ip, pc + k * del, err)) != WG_OK) goto out;
    for (int i = 0; i < n; i++) x[i] = nf->x[i] + k * del * nf->xp[i];
    if ((st = wg_equilibrium(s, x, 50, 1e-12, NULL, err)) != WG_OK) goto out;
    if ((st = wg_nform5_at(s, x, nf->omega, nf->q, rho0, 3, &o, err)) != WG_OK) goto out;
    lam[k + 2] = o.lambda, c1[k + 2] = o.c1;
    memcpy(qs + (size_t)(k < 0 ? k + 2 : k + 1) * n, o.q, (size_t)n * sizeof *qs);
  }
  nf->d2lambda = (-lam[4] + 16.0 * lam[3] - 30.0 * lam[2] + 16.0 * lam[1] - lam[0]) /
                 (12.0 * del * del);
  nf->dc1 = (8.0 * (c1[3] - c1[1]) - (c1[4] - c1[0])) / (12.0 * del);
  for (int i = 0; i < n; i++) /* qs: p_c - 2 del, - del, + del, + 2 del */
    nf->dq[i] = (8.0 * (qs[i + 2 * n] - qs[i + n]) - (qs[i + 3 * n] - qs[i])) / (12.0 * del);
  nf->rho5 = rho0;
  nf->l2 = creal(nf->c2) / nf->omega;
  nf->has5 = 1;
out:
  if (st == WG_EUNSUPPORTED || st == WG_ESINGULAR || st == WG_ENOCONV || st == WG_EARG) {
    st = WG_OK; /* no fifth order here: has5 stays 0, the leading order stands */
    nf->c2 = nf->d2lambda = nf->dc1 = NAN;
    nf->c2_err = nf->l2 = nf->rho5 = NAN;
  }
  wg_nform5_free(&o);
  free(x);
  free(qs);
  return st;
}

wg_status wg_nform_hopf(wg_system *s, int ip, const wg_hopf *h, wg_nform *nf, wg_err *err) {
  if (!s || !h || !nf) return wg_err_set(err, WG_EARG, "nform: NULL system, Hopf point or result");
  int n = s->nx;
  if (h->nx != n || nf->nx != n)
    return wg_err_set(err, WG_EDIM, "nform: the system has %d states, the Hopf point %d, the "
                      "result %d", n, h->nx, nf->nx);
  if (ip < 0 || ip >= s->np)
    return wg_err_set(err, WG_ERANGE, "nform: parameter index %d outside [0, %d) of %s", ip,
                      s->np, s->name);
  if (!isfinite(h->p) || !(h->omega > 0.0) || !isfinite(h->omega))
    return wg_err_set(err, WG_EARG, "nform: the Hopf point needs a finite p and omega > 0 "
                      "(got p = %g, omega = %g)", h->p, h->omega);
  for (int i = 0; i < n; i++)
    if (!isfinite(h->x[i]))
      return wg_err_set(err, WG_EARG, "nform: the Hopf point's x[%d] = %g is not finite", i + 1,
                        h->x[i]);
  size_t nn = (size_t)n * (size_t)n;
  double p_save = s->p[ip];
  wg_status st;
  wg_deriv_hopf c;
  if ((st = wg_deriv_hopf_init(&c, n, err)) != WG_OK) return st;
  double *buf = malloc((2 * nn + 2 * (size_t)n) * sizeof(double));
  lapack_int *ipiv = malloc((size_t)n * sizeof *ipiv);
  if (!buf || !ipiv) {
    st = wg_err_set(err, WG_ENOMEM, "nform: out of memory (%d states)", n);
    goto done;
  }
  double *Jp = buf, *LU = Jp + nn, *x = LU + nn, *fp = x + n;
  if ((st = wg_system_set_param(s, ip, h->p, err)) != WG_OK) goto done;
  memcpy(x, h->x, (size_t)n * sizeof *x);
  if ((st = wg_equilibrium(s, x, 50, 1e-12, NULL, err)) != WG_OK) goto done;
  if ((st = wg_deriv_hopf_coef(s, x, h->omega, &c, err)) != WG_OK) goto done;
  {
    double *a = LU, *b = LU + n; /* LU is free until the solve below */
    for (int i = 0; i < n; i++) a[i] = creal(c.q[i]), b[i] = cimag(c.q[i]);
    if ((st = check_smooth(s, x, a, b, err)) != WG_OK) goto done;
  }
  /* the equilibrium's motion x_p = -A^-1 f_p */
  if ((st = wg_system_dfdp(s, 0.0, x, ip, fp, err)) != WG_OK) goto done;
  for (int i = 0; i < n; i++) nf->xp[i] = -fp[i];
  memcpy(LU, c.A, nn * sizeof *LU);
  if (LAPACKE_dgesv_work(COL, n, 1, LU, n, ipiv, nf->xp, n) != 0) {
    st = wg_err_set(err, WG_ESINGULAR, "nform: the Jacobian is singular at the Hopf point");
    goto done;
  }
  /* dlambda = <p, J_p q> + <p, B(q, x_p)> */
  if ((st = wg_deriv_jac_p(s, ip, x, Jp, err)) != WG_OK) goto done;
  double complex dJ = 0.0, dx = 0.0;
  for (int i = 0; i < n; i++) {
    double complex r = 0.0;
    double re = 0.0, im = 0.0;
    for (int k = 0; k < n; k++) {
      size_t ik = i + (size_t)n * k;
      r += Jp[ik] * c.q[k];
      re += c.Da[ik] * nf->xp[k];
      im += c.Db[ik] * nf->xp[k];
    }
    dJ += conj(c.p[i]) * r;
    dx += conj(c.p[i]) * CMPLX(re, im);
  }
  nf->ip = ip;
  nf->p_c = h->p;
  nf->omega = c.omega;
  nf->re_lambda = creal(c.lambda);
  memcpy(nf->x, x, (size_t)n * sizeof *x);
  memcpy(nf->q, c.q, (size_t)n * sizeof *c.q);
  memcpy(nf->padj, c.p, (size_t)n * sizeof *c.p);
  memcpy(nf->h20, c.h20, (size_t)n * sizeof *c.h20);
  memcpy(nf->h11, c.h11, (size_t)n * sizeof *c.h11);
  nf->dlambda_J = dJ;
  nf->dlambda = dJ + dx;
  nf->c1 = c.c1;
  nf->c1_cubic = c.term[0];
  nf->c1_err = c.c1_err;
  nf->Ne = c.c1;
  nf->l1 = creal(c.c1) / c.omega;
  nf->kind = creal(c.c1) < -c.c1_err   ? WG_NFORM_SUPERCRITICAL
             : creal(c.c1) > c.c1_err ? WG_NFORM_SUBCRITICAL
                                      : WG_NFORM_DEGENERATE;
  nf->has5 = 0;
  st = fifth(s, ip, nf, err);
done:
  st = wg_system_restore_param(s, ip, p_save, st, err);
  wg_deriv_hopf_free(&c);
  free(buf);
  free(ipiv);
  return st;
}

wg_status wg_nform_lco(const wg_nform *nf, double p, double *r, double *omega_p, double *amp,
                       wg_err *err) {
  if (!nf || !isfinite(nf->p_c))
    return wg_err_set(err, WG_EARG, "nform.lco: the normal form has not been computed");
  if (!isfinite(p)) return wg_err_set(err, WG_EARG, "nform.lco: p = %g is not finite", p);
  double rc = creal(nf->c1), rl = creal(nf->dlambda);
  if (!(rc != 0.0) || !isfinite(rc))
    return wg_err_set(err, WG_EARG, "nform.lco: Re c1 = %g: the cubic term predicts no cycle "
                      "(a degenerate Hopf point)", rc);
  if (!(rl != 0.0) || !isfinite(rl))
    return wg_err_set(err, WG_EARG, "nform.lco: Re dlambda/dp = %g: the pair does not cross "
                      "(not a transversal Hopf point)", rl);
  double dp = p - nf->p_c, r2 = -rl * dp / rc;
  if (r2 < 0.0) {
    double side = -rc / rl; /* dp must have this sign */
    return wg_err_set(err, WG_ERANGE, "nform.lco: no cycle at p = %.10g: the %s normal form has "
                      "its cycles at p %s %.10g", p, wg_nform_kind_name(nf->kind),
                      side > 0 ? ">" : "<", nf->p_c);
  }
  double rr = sqrt(r2);
  if (r) *r = rr;
  if (omega_p)
    *omega_p = nf->omega + (cimag(nf->dlambda) - rl * cimag(nf->c1) / rc) * dp;
  if (amp)
    for (int i = 0; i < nf->nx; i++) amp[i] = 2.0 * rr * cabs(nf->q[i]);
  return WG_OK;
}

/* the fifth-order cycle (nform.h) from its coefficients: lambda, c1, c2 and the map's q, h_jl
 * (h-convention) */
typedef struct cyc {
  int n;
  double complex lam, c1, c2;
  const double complex *q, *dq, *h20, *h30, *h21, *h40, *h31;
  const double *h11, *h22;
  double dp; /* q + dq dp (dq may be NULL) */
} cyc;

/* x_i(theta) - x_E,i, w = r e^{i theta} */
static double cycle_state(const cyc *c, int i, double r, double th) {
  double complex e1 = cexp(I * th), e2 = e1 * e1, e3 = e2 * e1, e4 = e2 * e2;
  double complex qi = c->q[i] + (c->dq ? c->dq[i] * c->dp : 0.0);
  double r2 = r * r;
  return 2.0 * r * creal(qi * e1) + r2 * (creal(c->h20[i] * e2) + c->h11[i]) +
         r2 * r * (creal(c->h30[i] * e3) / 3.0 + creal(c->h21[i] * e1)) +
         r2 * r2 * (creal(c->h40[i] * e4) / 12.0 + creal(c->h31[i] * e2) / 3.0 + c->h22[i] / 4.0);
}

static wg_status cycle_solve(const cyc *c, double p, const char *kind, double pc, double *r,
                             double *omega_p, double *amp, wg_err *err) {
  double a = creal(c->c2), b = creal(c->c1), mu = creal(c->lam), disc = b * b - 4.0 * a * mu;
  double t = mu == 0.0 ? 0.0 : -2.0 * mu / (b + copysign(sqrt(fmax(disc, 0.0)), b));
  if (!(disc >= 0.0) || !(t >= 0.0) || !isfinite(t))
    return wg_err_set(err, WG_ERANGE, "nform.cycle: no cycle at p = %.10g: the fifth-order %s "
                      "normal form has its cycles on the other side of %.10g%s", p, kind, pc,
                      disc < 0.0 ? " or its fold comes before p" : "");
  double rr = sqrt(t);
  if (r) *r = rr;
  if (omega_p) *omega_p = cimag(c->lam) + cimag(c->c1) * t + cimag(c->c2) * t * t;
  if (amp) {
    enum { K = 720 };
    const double dth = 2.0 * 3.14159265358979323846 / K;
    for (int i = 0; i < c->n; i++) {
      double v[K], hi = -INFINITY, lo = INFINITY;
      int khi = 0, klo = 0;
      for (int k = 0; k < K; k++) {
        v[k] = cycle_state(c, i, rr, k * dth);
        if (v[k] > hi) hi = v[k], khi = k;
        if (v[k] < lo) lo = v[k], klo = k;
      }
      /* the parabola through the three samples around each extreme */
      for (int pass = 0; pass < 2; pass++) {
        int k = pass ? klo : khi;
        double y0 = v[(k + K - 1) % K], y1 = v[k], y2 = v[(k + 1) % K], den = y0 - 2 * y1 + y2;
        double e = den != 0.0 ? y1 - 0.125 * (y0 - y2) * (y0 - y2) / den : y1;
        if (pass) lo = fmin(lo, e); else hi = fmax(hi, e);
      }
      amp[i] = 0.5 * (hi - lo);
    }
  }
  return WG_OK;
}

static wg_status cycle_check(const wg_nform *nf, double p, wg_err *err) {
  if (!nf || !isfinite(nf->p_c))
    return wg_err_set(err, WG_EARG, "nform.cycle: the normal form has not been computed");
  if (!isfinite(p)) return wg_err_set(err, WG_EARG, "nform.cycle: p = %g is not finite", p);
  if (!nf->has5)
    return wg_err_set(err, WG_EARG, "nform.cycle: the fifth-order terms are not available for "
                      "this normal form (a switching surface near the equilibrium, a resonance, "
                      "or Re c1 = 0)");
  return WG_OK;
}

wg_status wg_nform_cycle(const wg_nform *nf, double p, double *r, double *omega_p, double *amp,
                         wg_err *err) {
  wg_status st = cycle_check(nf, p, err);
  if (st != WG_OK) return st;
  double dp = p - nf->p_c;
  cyc c = {nf->nx, I * nf->omega + nf->dlambda * dp + 0.5 * nf->d2lambda * dp * dp,
           nf->c1 + nf->dc1 * dp, nf->c2, nf->q, nf->dq, nf->h20, nf->h30, nf->h21, nf->h40,
           nf->h31, nf->h11, nf->h22, dp};
  return cycle_solve(&c, p, wg_nform_kind_name(nf->kind), nf->p_c, r, omega_p, amp, err);
}

wg_status wg_nform_cycle_at(wg_system *s, const wg_nform *nf, double p, double *r,
                            double *omega_p, double *amp, wg_err *err) {
  wg_status st = cycle_check(nf, p, err);
  if (st != WG_OK) return st;
  if (!s || s->nx != nf->nx || nf->ip < 0 || nf->ip >= s->np)
    return wg_err_set(err, WG_EARG, "nform.cycle: not the system of this normal form (%d states, "
                      "parameter %d)", s ? s->nx : 0, nf->ip);
  int n = nf->nx, ip = nf->ip;
  double p_save = s->p[ip], dp = p - nf->p_c;
  wg_nform5 o;
  if ((st = wg_nform5_init(&o, n, err)) != WG_OK) return st;
  double *x = malloc((size_t)n * sizeof *x);
  double complex *h = malloc((size_t)5 * (size_t)n * sizeof *h);
  double *hr = malloc((size_t)2 * (size_t)n * sizeof *hr);
  if (!x || !h || !hr) {
    st = wg_err_set(err, WG_ENOMEM, "nform: out of memory (%d states)", n);
    goto out;
  }
  if ((st = wg_system_set_param(s, ip, p, err)) != WG_OK) goto out;
  for (int i = 0; i < n; i++) x[i] = nf->x[i] + dp * nf->xp[i];
  if ((st = wg_equilibrium(s, x, 50, 1e-12, NULL, err)) != WG_OK) goto out;
  if ((st = wg_nform5_at(s, x, nf->omega, nf->q, nf->rho5, 5, &o, err)) != WG_OK) goto out;
  for (int i = 0; i < n; i++) {
    h[i] = 2.0 * o.H20[i], h[i + n] = 6.0 * o.H30[i], h[i + 2 * n] = 2.0 * o.H21[i];
    h[i + 3 * n] = 24.0 * o.H40[i], h[i + 4 * n] = 6.0 * o.H31[i];
    hr[i] = o.H11[i], hr[i + n] = 4.0 * o.H22[i];
  }
  {
    cyc c = {n, o.lambda, o.c1, o.c2, o.q, NULL, h, h + n, h + 2 * n, h + 3 * n, h + 4 * n,
             hr, hr + n, 0.0};
    st = cycle_solve(&c, p, wg_nform_kind_name(nf->kind), nf->p_c, r, omega_p, amp, err);
  }
out:
  st = wg_system_restore_param(s, ip, p_save, st, err);
  wg_nform5_free(&o);
  free(x);
  free(h);
  free(hr);
  return st;
}
