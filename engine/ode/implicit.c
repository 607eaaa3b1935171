/* Fixed-step methods: NEWMARK (Newmark-beta with Newton), HLMS (explicit second-order Adams,
 * Zhang et al. 2012 Eq. 7) and HLMS_PC (the hybrid linear multistep scheme of Zhang et al. 2012 Eq. 10).
 *
 * ---- Reading of Zhang et al. 2012 (Zhang et al., lines ~270-370 of the extraction) ------------------
 * The structural equations in state-space form are  x' = f(x, t) = A x + B Q(x, t)  (Eq. 6),
 * A the linear structural part, B Q the aerodynamic load. With dt the time step:
 *   Eq. 7 (explicit AB2)  x_{n+1} = x_n + dt/2 (3 f_n - f_{n-1})
 *                               = x_n + dt/2 (3 A x_n - A x_{n-1}) + dt/2 (3 BQ_n - BQ_{n-1}).
 *   Eq. 8 (PC)            predictor  x~_{n+1} = x_n + dt/2 (3 f_n - f_{n-1}),
 *                         corrector  x_{n+1} = x_n + dt/2 (f_n + f(x~_{n+1}, t + dt)):
 *                         the loads are needed twice per step.
 *   Eq. 9                 Q_{n+1} ~ 2 Q_n - Q_{n-1}  (linear extrapolation of the loads).
 *   Eq. 10 (hybrid)       Eq. 8 with Eq. 9 in the load part of the corrector:
 *                         predictor  x~_{n+1} = x_n + dt/2 A (3 x_n - x_{n-1})
 *                                               + dt/2 (3 BQ_n - BQ_{n-1}),
 *                         corrector  x_{n+1} = x_n + dt/2 A (x_n + x~_{n+1})
 *                                               + dt/2 (3 BQ_n - BQ_{n-1}).
 *   (The trapezoid on the load, dt/2 (BQ_n + BQ_{n+1}) with Eq. 9, gives the corrector's
 *   dt/2 (3 BQ_n - BQ_{n-1}).) So the load is evaluated once per step, at (t_n, x_n) - the
 *   "explicit scheme needs to solve the aerodynamic loads once" remark - and the linear part
 *   is predicted by AB2 and corrected by the trapezoidal rule (with the predicted state, not an
 *   implicit solve). This agrees with the lead's reading.
 *
 * ---- As implemented ---------------------------------------------------------------------
 * Alin = sys->Alin (0 when NULL), r(t, x) = f(t, x) - Alin x the load. Each step evaluates f
 * once, at the new point (t_{n+1}, x_{n+1}), which is f_{n+1} for the next step and for the
 * dense output. The formulas are written for a variable step h = t_{n+1} - t_n with
 * w = h / h_{n-1} (the last step before tmax may be short, and truncate resteps with a short
 * h); with w = 1 they are exactly the constant-step formulas above:
 *   HLMS      x_{n+1} = x_n + h ((1 + w/2) f_n - (w/2) f_{n-1})                      (AB2)
 *   HLMS_PC   x~      = x_n + h ((1 + w/2) f_n - (w/2) f_{n-1})     (AB2 on A x + r = f)
 *             x_{n+1} = x_n + h/2 (Alin x_n + Alin x~) + h/2 ((2 + w) r_n - w r_{n-1})
 *   (w r_n ... from r_{n+1} ~ r_n + w (r_n - r_{n-1}), the variable-step Eq. 9.)
 * With no history (after restart, or when w > HLMS_WMAX so the extrapolation would be poor)
 * the step is Heun's RK2:  k1 = f_n, k2 = f(t_n + h, x_n + h k1), x_{n+1} = x_n + h/2 (k1+k2).
 * Dense output: the cubic Hermite interpolant of (x, f) at both ends of the step.
 * truncate: resteps from (told, xold) with h = te - told with the same formula (the history
 * point before told is kept until the next step starts, so the restep is exact).
 *
 * NEWMARK on x = (eta[n2], v[n2], z[nz]), nz = nx - 2 n2, a = f[n2 .. 2 n2) the
 * accelerations. The unknowns of a step are u = (a_{n+1}, z_{n+1}):
 *   eta_{n+1} = eta_n + h v_n + h^2 ((1/2 - beta) a_n + beta a_{n+1})
 *   v_{n+1}   = v_n + h ((1 - gamma) a_n + gamma a_{n+1})
 *   R_a(u) = a_{n+1} - f_a(t_{n+1}, x_{n+1}) = 0
 *   R_z(u) = z_{n+1} - z_n - h/2 (f_z(t_n, x_n) + f_z(t_{n+1}, x_{n+1})) = 0     (trapezoid)
 * solved by Newton with dR/du from J = df/dx by the chain rule (dx/da = (h^2 beta, h gamma, 0),
 * dx/dz = (0, 0, I)):
 *   dR_a/da = I - h^2 beta J_ae - h gamma J_av      dR_a/dz = -J_az
 *   dR_z/da = -h/2 (h^2 beta J_ze + h gamma J_zv)   dR_z/dz = I - h/2 J_zz
 * LU by LAPACK dgetrf/dgetrs. The Jacobian is evaluated at the first iteration of each step
 * and again whenever the contraction rate |du_k| / |du_{k-1}| exceeds 1/2. Convergence: the
 * correction, mapped to the state (h^2 beta da, h gamma da, dz) and weighted by
 * atol + max(rtol, 1e-13) s_i, s_i the size of the terms summed into x_{n+1,i}, has
 * max-norm <= NEWTON_KAPPA. The last (sub-tolerance) correction is
 * not applied, so that f_{n+1} is exactly f at the accepted x_{n+1}. Predictor:
 * a_{n+1} = a_n, z_{n+1} = z_n + h f_z,n. At most NEWTON_MAXIT iterations, else WG_ENOCONV.
 *
 * Statistics: the driver counts steps and f / Jacobian evaluations (from sys->nfev, njev);
 * these methods add o->st.lu (LU factorisations) and o->st.newton_fails. Nothing is allocated
 * in step, dense or truncate. */
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ode_impl.h"

#define HLMS_WMAX 4.0      /* larger step ratios restart with Heun */
#define NEWTON_MAXIT 10
#define NEWTON_KAPPA 1e-2
#define NEWTON_RTOL_MIN 1e-13 /* ~500 eps: the round-off floor of the convergence test */

enum { K_NEWMARK, K_HLMS, K_HLMS_PC };

typedef struct imp_ws {
  int kind;
  int nx, n2, nz, m;       /* m = n2 + nz Newton unknowns (NEWMARK) */
  /* f at the start of the step (f0), at its end (f1) and at the point before the start (fm);
   * Ax* the same for Alin x (HLMS_PC). Pointers rotate when a new step starts. */
  double *f0, *f1, *fm, *ax0, *ax1, *axm;
  double *block;           /* the allocation holding all the nx vectors below */
  double *x1;              /* the new state before it is committed */
  double *tmp;             /* nx scratch (Heun stage, predictor) */
  double hm;               /* length of the step ending at the start point */
  int hasm;                /* fm / axm / hm are valid */
  int done;                /* a step has been taken since restart: rotate at the next step */
  int heun;                /* the last step was a Heun step (truncate reuses the formula) */
  double hlast;            /* length of the last step */
  double grid_t0;          /* t = grid_t0 + k h on the fixed grid (no drift from sums) */
  long grid_k;
  /* NEWMARK */
  double *u, *du, *J, *M;
  lapack_int *ipiv;
} imp_ws;

static const char *kind_name(int k) {
  return k == K_NEWMARK ? "newmark" : k == K_HLMS ? "hlms" : "hlms_pc";
}

static void imp_destroy(wg_ode *o) {
  imp_ws *w = o->mw;
  if (w == NULL) return;
  free(w->block);
  free(w->J);
  free(w->M);
  free(w->ipiv);
  free(w);
  o->mw = NULL;
}

static wg_status imp_create_kind(wg_ode *o, int kind, wg_err *err) {
  wg_system *s = o->sys;
  int nx = s->nx;
  if (kind == K_NEWMARK) {
    if (s->n2 <= 0)
      return wg_err_set(err, WG_EARG,
                        "newmark needs a second-order system (n2 > 0); %s declares n2 = %d",
                        s->name, s->n2);
    if (2 * s->n2 > nx)
      return wg_err_set(err, WG_EARG, "newmark: %s declares n2 = %d but has only %d states",
                        s->name, s->n2, nx);
  }
  if (!(o->o.h > 0.0) || !isfinite(o->o.h))
    return wg_err_set(err, WG_EARG, "%s is a fixed-step method: opts.h must be > 0, got %g",
                      kind_name(kind), o->o.h);
  imp_ws *w = calloc(1, sizeof *w);
  if (w == NULL) return wg_err_set(err, WG_ENOMEM, "out of memory creating %s", kind_name(kind));
  o->mw = w;
  w->kind = kind;
  w->nx = nx;
  size_t n = (size_t)nx;
  /* f0 f1 fm ax0 ax1 axm x1 tmp u du: one block of 10 nx */
  double *b = calloc(10 * n, sizeof *b);
  if (b == NULL) {
    imp_destroy(o);
    return wg_err_set(err, WG_ENOMEM, "out of memory creating %s", kind_name(kind));
  }
  w->block = b;
  w->f0 = b;
  w->f1 = b + n;
  w->fm = b + 2 * n;
  w->ax0 = b + 3 * n;
  w->ax1 = b + 4 * n;
  w->axm = b + 5 * n;
  w->x1 = b + 6 * n;
  w->tmp = b + 7 * n;
  w->u = b + 8 * n;
  w->du = b + 9 * n;
  if (kind == K_NEWMARK) {
    w->n2 = s->n2;
    w->nz = nx - 2 * s->n2;
    w->m = w->n2 + w->nz;
    size_t mm = (size_t)w->m;
    w->J = malloc(n * n * sizeof *w->J);
    w->M = malloc(mm * mm * sizeof *w->M);
    w->ipiv = malloc(mm * sizeof *w->ipiv);
    if (w->J == NULL || w->M == NULL || w->ipiv == NULL) {
      imp_destroy(o);
      return wg_err_set(err, WG_ENOMEM, "out of memory creating newmark (%d states)", nx);
    }
  }
  o->h = o->o.h;
  return WG_OK;
}

static wg_status newmark_create(wg_ode *o, wg_err *err) { return imp_create_kind(o, K_NEWMARK, err); }
static wg_status hlms_create(wg_ode *o, wg_err *err) { return imp_create_kind(o, K_HLMS, err); }
static wg_status hlms_pc_create(wg_ode *o, wg_err *err) { return imp_create_kind(o, K_HLMS_PC, err); }

/* y = Alin x (0 when the system has no linear part). */
static void alin_mul(const wg_ode *o, const double *x, double *y) {
  int nx = o->nx;
  if (o->sys->Alin == NULL) {
    memset(y, 0, (size_t)nx * sizeof *y);
    return;
  }
  cblas_dgemv(CblasColMajor, CblasNoTrans, nx, nx, 1.0, o->sys->Alin, nx, x, 1, 0.0, y, 1);
}

static wg_status imp_restart(wg_ode *o, wg_err *err) {
  imp_ws *w = o->mw;
  wg_status st = wg_system_f(o->sys, o->t, o->x, w->f0, err);
  if (st != WG_OK) return st;
  if (w->kind == K_HLMS_PC) alin_mul(o, o->x, w->ax0);
  w->hasm = 0;
  w->done = 0;
  w->heun = 0;
  w->hm = 0.0;
  w->grid_t0 = o->t;
  w->grid_k = 0;
  o->h = o->o.h;
  return WG_OK;
}

/* ---- HLMS / HLMS_PC ----------------------------------------------------------------------- */

/* One step of length h from (t0, x0) with f0 (and the history fm, axm, hm) into w->x1, w->f1
 * (and w->ax1). */
static wg_status hlms_take(wg_ode *o, double t0, const double *x0, double h, int heun,
                           wg_err *err) {
  imp_ws *w = o->mw;
  int nx = o->nx;
  double *x1 = w->x1, *f0 = w->f0, *fm = w->fm;
  wg_status st;
  if (heun) {
    /* Heun: k1 = f0, k2 = f(t0 + h, x0 + h k1), x1 = x0 + h/2 (k1 + k2); k2 lands in f1. */
    for (int i = 0; i < nx; i++) w->tmp[i] = x0[i] + h * f0[i];
    st = wg_system_f(o->sys, t0 + h, w->tmp, w->f1, err);
    if (st != WG_OK) return st;
    for (int i = 0; i < nx; i++) x1[i] = x0[i] + 0.5 * h * (f0[i] + w->f1[i]);
  } else {
    double r = h / w->hm, c0 = 1.0 + 0.5 * r, cm = 0.5 * r;
    if (w->kind == K_HLMS) {
      /* x1 = x0 + h ((1 + w/2) f0 - (w/2) fm) */
      for (int i = 0; i < nx; i++) x1[i] = x0[i] + h * (c0 * f0[i] - cm * fm[i]);
    } else {
      /* predictor x~ = x0 + h ((1 + w/2) f0 - (w/2) fm), then A x~ into tmp */
      for (int i = 0; i < nx; i++) x1[i] = x0[i] + h * (c0 * f0[i] - cm * fm[i]);
      alin_mul(o, x1, w->tmp);
      /* corrector x1 = x0 + h/2 (A x0 + A x~) + h/2 ((2 + w) r0 - w rm), r = f - A x */
      for (int i = 0; i < nx; i++) {
        double r0 = f0[i] - w->ax0[i], rm = fm[i] - w->axm[i];
        x1[i] = x0[i] + 0.5 * h * (w->ax0[i] + w->tmp[i]) + 0.5 * h * ((2.0 + r) * r0 - r * rm);
      }
    }
  }
  st = wg_system_f(o->sys, t0 + h, x1, w->f1, err);
  if (st != WG_OK) return st;
  if (w->kind == K_HLMS_PC) alin_mul(o, x1, w->ax1);
  return WG_OK;
}

/* ---- NEWMARK ------------------------------------------------------------------------------ */

/* x1 from u = (a1, z1): eta1 = eta0 + h v0 + h^2 ((1/2 - beta) a0 + beta a1),
 * v1 = v0 + h ((1 - gamma) a0 + gamma a1), z1 = z. */
static void newmark_state(const imp_ws *w, double beta, double gamma, double h, const double *x0,
                          const double *f0, const double *u, double *x1) {
  int n2 = w->n2, nz = w->nz;
  for (int i = 0; i < n2; i++) {
    double a0 = f0[n2 + i], a1 = u[i];
    x1[i] = x0[i] + h * x0[n2 + i] + h * h * ((0.5 - beta) * a0 + beta * a1);
    x1[n2 + i] = x0[n2 + i] + h * ((1.0 - gamma) * a0 + gamma * a1);
  }
  for (int k = 0; k < nz; k++) x1[2 * n2 + k] = u[n2 + k];
}

static wg_status newmark_take(wg_ode *o, double t0, const double *x0, double h, wg_err *err) {
  imp_ws *w = o->mw;
  wg_system *s = o->sys;
  int nx = o->nx, n2 = w->n2, nz = w->nz, m = w->m;
  double beta = o->o.newmark_beta, gamma = o->o.newmark_gamma, t1 = t0 + h;
  double *u = w->u, *du = w->du, *f0 = w->f0, *f1 = w->f1, *x1 = w->x1, *J = w->J, *M = w->M;
  double rt = fmax(o->o.rtol, NEWTON_RTOL_MIN), atol = o->o.atol;
  /* predictor */
  for (int i = 0; i < n2; i++) u[i] = f0[n2 + i];
  for (int k = 0; k < nz; k++) u[n2 + k] = x0[2 * n2 + k] + h * f0[2 * n2 + k];
  int need_jac = 1;
  double prev = 0.0, res = 0.0, dnorm = 0.0;
  wg_status st;
  for (int it = 0; it < NEWTON_MAXIT; it++) {
    newmark_state(w, beta, gamma, h, x0, f0, u, x1);
    st = wg_system_f(s, t1, x1, f1, err);
    if (st != WG_OK) return st;
    /* -R into du */
    res = 0.0;
    for (int i = 0; i < n2; i++) {
      du[i] = -(u[i] - f1[n2 + i]);
      res = fmax(res, fabs(du[i]));
    }
    for (int k = 0; k < nz; k++) {
      int iz = 2 * n2 + k;
      du[n2 + k] = -(u[n2 + k] - x0[iz] - 0.5 * h * (f0[iz] + f1[iz]));
      res = fmax(res, fabs(du[n2 + k]));
    }
    if (need_jac) {
      st = wg_system_jac(s, t1, x1, J, err);
      if (st != WG_OK) return st;
      double ca = h * h * beta, cv = h * gamma;
      size_t ldj = (size_t)nx, ldm = (size_t)m;
#define JX(r, c) J[(size_t)(r) + ldj * (size_t)(c)]
#define MX(r, c) M[(size_t)(r) + ldm * (size_t)(c)]
      for (int i = 0; i < n2; i++) {
        for (int j = 0; j < n2; j++)
          MX(i, j) = (i == j) - ca * JX(n2 + i, j) - cv * JX(n2 + i, n2 + j);
        for (int l = 0; l < nz; l++) MX(i, n2 + l) = -JX(n2 + i, 2 * n2 + l);
      }
      for (int k = 0; k < nz; k++) {
        for (int j = 0; j < n2; j++)
          MX(n2 + k, j) = -0.5 * h * (ca * JX(2 * n2 + k, j) + cv * JX(2 * n2 + k, n2 + j));
        for (int l = 0; l < nz; l++)
          MX(n2 + k, n2 + l) = (k == l) - 0.5 * h * JX(2 * n2 + k, 2 * n2 + l);
      }
#undef JX
#undef MX
      lapack_int info = LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, m, m, M, m, w->ipiv);
      o->st.lu++;
      if (info != 0)
        return wg_err_set(err, info > 0 ? WG_ESINGULAR : WG_ELAPACK,
                          "newmark: the Newton matrix is singular at t = %.10g (h = %g, "
                          "dgetrf info %d)", t1, h, (int)info);
      need_jac = 0;
    }
    lapack_int info = LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', m, 1, M, m, w->ipiv, du, m);
    if (info != 0)
      return wg_err_set(err, WG_ELAPACK, "newmark: dgetrs info %d at t = %.10g", (int)info, t1);
    /* the correction mapped to the state, weighted by atol + rt s_i with s_i the size of
     * the terms summed into x1_i (so round-off in them never counts as non-convergence) */
    dnorm = 0.0;
    for (int i = 0; i < n2; i++) {
      double a0 = fabs(f0[n2 + i]) + fabs(u[i]);
      double se = fmax(fabs(x1[i]), fabs(x0[i]) + h * fabs(x0[n2 + i]) + 0.5 * h * h * a0);
      double sv = fmax(fabs(x1[n2 + i]), fabs(x0[n2 + i]) + 0.5 * h * a0);
      dnorm = fmax(dnorm, fabs(h * h * beta * du[i]) / (atol + rt * se));
      dnorm = fmax(dnorm, fabs(h * gamma * du[i]) / (atol + rt * sv));
    }
    for (int k = 0; k < nz; k++) {
      int iz = 2 * n2 + k;
      double sz = fmax(fabs(x1[iz]), fabs(x0[iz]) + 0.5 * h * (fabs(f0[iz]) + fabs(f1[iz])));
      dnorm = fmax(dnorm, fabs(du[n2 + k]) / (atol + rt * sz));
    }
    if (!isfinite(dnorm)) break;
    if (dnorm <= NEWTON_KAPPA) return WG_OK; /* x1, f1 consistent; du (tiny) not applied */
    if (it > 0 && dnorm > 0.5 * prev) need_jac = 1;
    prev = dnorm;
    for (int i = 0; i < m; i++) u[i] += du[i];
  }
  o->st.newton_fails++;
  return wg_err_set(err, WG_ENOCONV,
                    "newmark: Newton did not converge at t = %.10g (h = %g) after %d "
                    "iterations: residual %.3g, weighted correction %.3g",
                    t1, h, NEWTON_MAXIT, res, dnorm);
}

/* ---- shared stepping ---------------------------------------------------------------------- */

static void swap(double **a, double **b) {
  double *t = *a;
  *a = *b;
  *b = t;
}

/* Moves the end of the last step to the start of the next: fm <- f0 <- f1 (and Ax). */
static void imp_rotate(imp_ws *w) {
  if (!w->done) return;
  swap(&w->fm, &w->f0);
  swap(&w->f0, &w->f1);
  swap(&w->axm, &w->ax0);
  swap(&w->ax0, &w->ax1);
  w->hm = w->hlast;
  w->hasm = 1;
  w->done = 0;
}

static wg_status imp_take(wg_ode *o, double t0, const double *x0, double h, wg_err *err) {
  imp_ws *w = o->mw;
  if (w->kind == K_NEWMARK) return newmark_take(o, t0, x0, h, err);
  return hlms_take(o, t0, x0, h, w->heun, err);
}

static void imp_commit(wg_ode *o, double t1) {
  imp_ws *w = o->mw;
  size_t n = (size_t)o->nx * sizeof(double);
  memcpy(o->x, w->x1, n);
  o->t = t1;
  if (o->f != NULL) memcpy(o->f, w->f1, n);
  if (o->fold != NULL) memcpy(o->fold, w->f0, n);
}

static wg_status imp_step(wg_ode *o, double tmax, wg_err *err) {
  imp_ws *w = o->mw;
  imp_rotate(w);
  double H = o->o.h;
  /* the next grid point; a step that would end within 1e-9 H of tmax (or past it) ends at
   * tmax, so no sliver step is left */
  double t1 = w->grid_t0 + (double)(w->grid_k + 1) * H;
  int ongrid = 1;
  if (t1 >= tmax - 1e-9 * H) {
    t1 = tmax;
    ongrid = 0;
  }
  double h = t1 - o->t;
  if (!(h > 0.0))
    return wg_err_set(err, WG_EARG, "%s: step to tmax = %.17g from t = %.17g is not forward",
                      kind_name(w->kind), tmax, o->t);
  if (w->kind != K_NEWMARK) w->heun = !w->hasm || h / w->hm > HLMS_WMAX;
  wg_status st = imp_take(o, o->t, o->x, h, err);
  if (st != WG_OK) return st;
  memcpy(o->xold, o->x, (size_t)o->nx * sizeof(double));
  o->told = o->t;
  imp_commit(o, t1);
  w->hlast = h;
  w->done = 1;
  if (ongrid) {
    w->grid_k++;
  } else {
    w->grid_t0 = t1;
    w->grid_k = 0;
  }
  o->h = H;
  return WG_OK;
}

/* Cubic Hermite on [told, t] from (xold, f0) and (x, f1). */
static void imp_dense(const wg_ode *o, double t, double *x) {
  const imp_ws *w = o->mw;
  double h = o->t - o->told;
  if (!(h > 0.0)) {
    memcpy(x, o->x, (size_t)o->nx * sizeof(double));
    return;
  }
  double s = (t - o->told) / h, s2 = s * s, s3 = s2 * s;
  double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
         h11 = s3 - s2;
  for (int i = 0; i < o->nx; i++)
    x[i] = h00 * o->xold[i] + h10 * h * w->f0[i] + h01 * o->x[i] + h11 * h * w->f1[i];
}

static wg_status imp_truncate(wg_ode *o, double te, wg_err *err) {
  imp_ws *w = o->mw;
  if (!(te > o->told && te <= o->t))
    return wg_err_set(err, WG_ERANGE, "%s: truncate at %.17g outside the last step [%.17g, %.17g]",
                      kind_name(w->kind), te, o->told, o->t);
  /* always restep, also for te = o->t: the driver may have restored (t, x, f) of the step as
   * first accepted after an earlier truncation, and the internal f1 must follow */
  double h = te - o->told;
  wg_status st = imp_take(o, o->told, o->xold, h, err);
  if (st != WG_OK) return st;
  imp_commit(o, te);
  w->hlast = h;
  w->grid_t0 = te;
  w->grid_k = 0;
  return WG_OK;
}

const ode_method wg_ode_newmark = {"newmark", 0, newmark_create, imp_destroy, imp_restart,
                                   imp_step, imp_dense, imp_truncate, NULL};
const ode_method wg_ode_hlms = {"hlms", 0, hlms_create, imp_destroy, imp_restart,
                                imp_step, imp_dense, imp_truncate, NULL};
const ode_method wg_ode_hlms_pc = {"hlms_pc", 0, hlms_pc_create, imp_destroy, imp_restart,
                                   imp_step, imp_dense, imp_truncate, NULL};
