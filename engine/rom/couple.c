/* The Wagner load solver, and the coupling of a structure (a model's M, B, K and nonlinear
 * elements, or raw state matrices) with a discrete-time aerodynamics block by the hybrid linear
 * multistep scheme of Zhang et al. (2012) Eq. (10). See wagner/couple.h and wagner/rom.h. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wagner/couple.h"
#include "wagner/rom.h"

#define PI 3.14159265358979323846

/* {====================================================================== Wagner loads */

static wg_status wagner_reset(void *ctx, const double *q0, wg_err *err) {
  (void)err;
  wg_loads_wagner *w = ctx;
  /* steady flow at alpha0: w = alpha0 for all past time, so z_i = w / b_i and G = w */
  double w0 = q0[1];
  w->z[0] = w0 / w->b1;
  w->z[1] = w0 / w->b2;
  w->qd1[0] = w->qd1[1] = w->qd2[0] = w->qd2[1] = 0.0;
  w->nhist = 0;
  return WG_OK;
}

/* z' = w - b z over [0, h] with w linear from w0 to w1: exact */
static double lag_step(double z, double b, double h, double w0, double w1) {
  double e = exp(-b * h), bh = b * h;
  /* (1 - e)/b and (h/b - (1 - e)/b^2)/h, the latter by its series for small b h */
  double c0 = -expm1(-bh) / b;
  double c1 = bh > 1e-4 ? (bh - (1.0 - e)) / (b * bh) : h * (0.5 - bh / 6.0 + bh * bh / 24.0);
  return e * z + w0 * c0 + (w1 - w0) * c1;
}

static wg_status wagner_step(void *ctx, const double *q, const double *qd, double *f, wg_err *err) {
  (void)err;
  wg_loads_wagner *w = ctx;
  double a = w->a;
  double wn = qd[0] + q[1] + (0.5 - a) * qd[1];
  double acc[2];
  if (w->nhist == 0) {
    /* first call: z holds the reset state at this very time */
    acc[0] = acc[1] = 0.0;
  } else {
    for (int i = 0; i < 2; i++)
      acc[i] = w->nhist >= 2 ? (3.0 * qd[i] - 4.0 * w->qd1[i] + w->qd2[i]) / (2.0 * w->ds)
                             : (qd[i] - w->qd1[i]) / w->ds;
  }
  if (w->nhist > 0) {
    double wp = w->w1;
    w->z[0] = lag_step(w->z[0], w->b1, w->ds, wp, wn);
    w->z[1] = lag_step(w->z[1], w->b2, w->ds, wp, wn);
  }
  double G = (1.0 - w->A1 - w->A2) * wn + w->A1 * w->b1 * w->z[0] + w->A2 * w->b2 * w->z[1];
  f[0] = PI * (acc[0] + qd[1] - a * acc[1]) + 2.0 * PI * G;
  f[1] = 0.5 * PI * (a * acc[0] - (0.5 - a) * qd[1] - (0.125 + a * a) * acc[1]) + PI * (a + 0.5) * G;
  w->qd2[0] = w->qd1[0], w->qd2[1] = w->qd1[1];
  w->qd1[0] = qd[0], w->qd1[1] = qd[1];
  w->w1 = wn;
  if (w->nhist < 2) w->nhist++;
  return WG_OK;
}

wg_status wg_loads_wagner_init(wg_loads_wagner *w, wg_loads *ld, double a, double A1, double b1,
                               double A2, double b2, double ds, wg_err *err) {
  if (!isfinite(a)) return wg_err_set(err, WG_EARG, "elastic axis a must be finite, got %g", a);
  if (!(b1 > 0.0 && b2 > 0.0 && isfinite(b1) && isfinite(b2)))
    return wg_err_set(err, WG_EARG, "Wagner exponents must be > 0, got b1 = %g, b2 = %g", b1, b2);
  if (!(isfinite(A1) && isfinite(A2)))
    return wg_err_set(err, WG_EARG, "Wagner coefficients must be finite, got A1 = %g, A2 = %g", A1, A2);
  if (!(ds > 0.0 && isfinite(ds)))
    return wg_err_set(err, WG_EARG, "time step ds must be finite and > 0, got %g", ds);
  memset(w, 0, sizeof *w);
  w->a = a, w->A1 = A1, w->b1 = b1, w->A2 = A2, w->b2 = b2, w->ds = ds;
  *ld = (wg_loads){2, 2, ds, w, wagner_reset, wagner_step};
  return WG_OK;
}

/* }====================================================================== */

/* {====================================================================== block maps */

wg_status wg_block_section_maps(int n, double b, wg_mat *T, wg_mat *P, wg_err *err) {
  if (n != 2 && n != 3) return wg_err_set(err, WG_EDIM, "a section has 2 or 3 coordinates, got %d", n);
  if (!(b > 0.0 && isfinite(b))) return wg_err_set(err, WG_EARG, "semi-chord b must be finite and > 0, got %g", b);
  if (T->kind != WG_REAL || T->m != 2 || T->n != n || P->kind != WG_REAL || P->m != n || P->n != 2)
    return wg_err_set(err, WG_EDIM, "T must be 2x%d and P %dx2 real, got %dx%d and %dx%d", n, n, T->m,
                      T->n, P->m, P->n);
  wg_mat_fill(T, 0.0, NULL);
  wg_mat_fill(P, 0.0, NULL);
  WG_AT(T, 0, 0) = 1.0 / b;
  WG_AT(T, 1, 1) = 1.0;
  WG_AT(P, 0, 0) = -2.0 * b;
  WG_AT(P, 1, 1) = 4.0 * b * b;
  return WG_OK;
}

/* }====================================================================== */

/* {====================================================================== the coupled system */

struct wg_coupled {
  int n, nx, nq, nf, ne;
  wg_mat *A, *Bc, *N;       /* owned (model form) */
  const wg_mat *Ause, *Buse; /* what the march uses (owned ones, or raw ones borrowed) */
  wg_mat *T;                /* nq x n, owned; NULL: q = x[0..nq), q' = x[nq..2nq) */
  wg_loads *ld;
  wg_nl **e;                /* ne copies, absolute coefficients */
  double V, rho, rate;      /* rate = V / b: d/dt = rate d/ds */
  double *w;                /* work, sized once */
};

void wg_coupled_free(wg_coupled *c) {
  if (c == NULL) return;
  wg_mat_free(c->A), wg_mat_free(c->Bc), wg_mat_free(c->N), wg_mat_free(c->T);
  for (int i = 0; i < c->ne && c->e; i++) wg_nl_free(c->e[i]);
  free(c->e);
  free(c->w);
  free(c);
}

int wg_coupled_nx(const wg_coupled *c) { return c->nx; }

void wg_coupled_matrices(const wg_coupled *c, const wg_mat **A, const wg_mat **Bc, const wg_mat **N) {
  *A = c->Ause, *Bc = c->Buse, *N = c->N;
}

/* work: x, ax, axprev, xt, axt, bq (nx each); f, fprev (nf); r, rprev, nr (n, n, nx); q, qd (nq) */
static wg_status alloc_work(wg_coupled *c, wg_err *err) {
  size_t nw = (size_t)(6 * c->nx + 2 * c->nf + 2 * c->n + c->nx + 2 * c->nq);
  c->w = malloc(sizeof(double) * nw);
  if (c->w == NULL) return wg_err_set(err, WG_ENOMEM, "out of memory");
  return WG_OK;
}

wg_coupled *wg_coupled_new(const wg_model *m, int ne, const wg_nl *const *e, const wg_aero_block *blk,
                           double V, double rho, wg_err *err) {
  wg_loads *ld = blk->loads;
  int n = m->n, nq = ld->nq, nf = ld->nf;
  const wg_mat *T = blk->T, *P = blk->P;
  if (!(V > 0.0 && isfinite(V))) {
    wg_err_set(err, WG_EARG, "speed V must be finite and > 0, got %g", V);
    return NULL;
  }
  if (!(rho > 0.0 && isfinite(rho))) {
    wg_err_set(err, WG_EARG, "density rho must be finite and > 0, got %g", rho);
    return NULL;
  }
  if (!(m->bref > 0.0 && isfinite(m->bref))) {
    wg_err_set(err, WG_EARG, "the %s model's reference length must be > 0, got %g", m->name, m->bref);
    return NULL;
  }
  if (T == NULL || T->kind != WG_REAL || T->m != nq || T->n != n) {
    wg_err_set(err, WG_EDIM, "the motion map must be %dx%d (load inputs x model coordinates), got %dx%d",
               nq, n, T ? T->m : 0, T ? T->n : 0);
    return NULL;
  }
  if (P == NULL || P->kind != WG_REAL || P->m != n || P->n != nf) {
    wg_err_set(err, WG_EDIM, "the load map must be %dx%d (model coordinates x loads), got %dx%d", n, nf,
               P ? P->m : 0, P ? P->n : 0);
    return NULL;
  }
  if (!wg_all_finite(WG_RE(T), (size_t)nq * n) || !wg_all_finite(WG_RE(P), (size_t)n * nf)) {
    wg_err_set(err, WG_ENONFINITE, "the motion and load maps must be finite");
    return NULL;
  }
  for (int i = 0; i < ne; i++) {
    const wg_nl *x = e[i];
    if (x->n != n) {
      wg_err_set(err, WG_EDIM, "element %d (%s) is made for %d coordinates, the model has %d", i + 1,
                 x->name, x->n, n);
      return NULL;
    }
    if (x->kind == WG_NL_STALL || x->d != NULL) {
      wg_err_set(err, WG_EUNSUPPORTED, "element %d (%s) is aerodynamic (a rate term d): the block "
                 "gives the aerodynamics here", i + 1, x->name);
      return NULL;
    }
    if (wg_nl_nz(x) > 0) {
      wg_err_set(err, WG_EUNSUPPORTED, "element %d (%s) has internal states, which the coupler does "
                 "not march", i + 1, x->name);
      return NULL;
    }
    if (wg_nl_check(x, err) != WG_OK) return NULL;
  }
  wg_coupled *c = calloc(1, sizeof *c);
  if (c == NULL) {
    wg_err_set(err, WG_ENOMEM, "out of memory");
    return NULL;
  }
  int nx = 2 * n;
  c->n = n, c->nx = nx, c->nq = nq, c->nf = nf, c->ld = ld, c->V = V, c->rho = rho;
  double b = m->bref, tb = b / V;
  c->rate = V / b;
  wg_mat *R = NULL, *X = NULL, *Id = NULL, *Ps = NULL;
  if ((c->A = wg_mat_new(nx, nx, WG_REAL, err)) == NULL || (c->Bc = wg_mat_new(nx, nf, WG_REAL, err)) == NULL ||
      (c->N = wg_mat_new(nx, n, WG_REAL, err)) == NULL || (c->T = wg_mat_new(nq, n, WG_REAL, err)) == NULL ||
      (R = wg_mat_new(n, nx, WG_REAL, err)) == NULL || (X = wg_mat_new(n, nx, WG_REAL, err)) == NULL ||
      (Id = wg_mat_new(n, n, WG_REAL, err)) == NULL || (Ps = wg_mat_new(n, nf, WG_REAL, err)) == NULL)
    goto fail;
  memcpy(WG_RE(c->T), WG_RE(T), sizeof(double) * (size_t)nq * n);
  wg_model_clear_ss(c->A, n, 1);
  wg_mat_fill(c->Bc, 0.0, NULL);
  wg_mat_fill(c->N, 0.0, NULL);
  wg_mat_fill(Id, 0.0, NULL);
  for (int j = 0; j < n; j++) {
    WG_AT(Id, j, j) = tb * tb;
    for (int i = 0; i < n; i++) {
      WG_AT(R, i, j) = tb * tb * WG_AT(m->K, i, j);
      WG_AT(R, i, n + j) = tb * WG_AT(m->B, i, j);
    }
  }
  for (int j = 0; j < nf; j++)
    for (int i = 0; i < n; i++) WG_AT(Ps, i, j) = 0.5 * rho * b * b * WG_AT(P, i, j);
  wg_mat Xn = *X, Xf = *X;
  Xn.n = n, Xf.n = nf; /* leading columns of the scratch, for the narrower right-hand sides */
  if (wg_model_solve_rows(m->M, R, X, c->A, n, -1.0, err) != WG_OK ||
      wg_model_solve_rows(m->M, Id, &Xn, c->N, n, 1.0, err) != WG_OK ||
      (nf <= nx ? wg_model_solve_rows(m->M, Ps, &Xf, c->Bc, n, 1.0, err) : WG_OK) != WG_OK)
    goto fail;
  if (nf > nx) {
    wg_err_set(err, WG_EDIM, "the loads return %d values, more than the %d states", nf, nx);
    goto fail;
  }
  if (ne > 0) {
    c->e = calloc((size_t)ne, sizeof *c->e);
    if (c->e == NULL) {
      wg_err_set(err, WG_ENOMEM, "out of memory");
      goto fail;
    }
    for (int i = 0; i < ne; i++) {
      if ((c->e[i] = wg_nl_copy(e[i], err)) == NULL) goto fail;
      c->ne = i + 1;
      if (c->e[i]->relative) {
        const double *a = c->e[i]->a;
        double kref = 0.0;
        for (int p = 0; p < n; p++)
          for (int q = 0; q < n; q++) kref += a[p] * WG_AT(m->K, p, q) * a[q];
        if (!(kref > 0.0)) {
          wg_err_set(err, WG_EARG, "element %d (%s) is relative but its channel has a^T K a = %g <= 0",
                     i + 1, c->e[i]->name, kref);
          goto fail;
        }
        wg_nl_scale(c->e[i], kref);
      }
    }
  }
  if (alloc_work(c, err) != WG_OK) goto fail;
  c->Ause = c->A, c->Buse = c->Bc;
  if (nq == n) { /* an identity motion map (a nondimensional section): the loads read x itself */
    int id = 1;
    for (int j = 0; j < n; j++)
      for (int i = 0; i < n; i++) id = id && WG_AT(c->T, i, j) == (i == j ? 1.0 : 0.0);
    if (id) wg_mat_free(c->T), c->T = NULL;
  }
  wg_mat_free(R), wg_mat_free(X), wg_mat_free(Id), wg_mat_free(Ps);
  return c;
fail:
  wg_mat_free(R), wg_mat_free(X), wg_mat_free(Id), wg_mat_free(Ps);
  wg_coupled_free(c);
  return NULL;
}

/* }====================================================================== */

/* {====================================================================== the march */

static void matvec(const wg_mat *A, const double *x, double *y) {
  for (int i = 0; i < A->m; i++) y[i] = 0.0;
  for (int j = 0; j < A->n; j++) {
    double xj = x[j];
    if (xj == 0.0) continue;
    const double *col = WG_RE(A) + (size_t)j * A->m;
    for (int i = 0; i < A->m; i++) y[i] += col[i] * xj;
  }
}

/* the coordinates and rates the loads see */
static void motion(const wg_coupled *c, const double *x, double *q, double *qd, const double **pq,
                   const double **pqd) {
  if (c->T == NULL) {
    *pq = x, *pqd = x + c->nq;
    return;
  }
  matvec(c->T, x, q);
  matvec(c->T, x + c->n, qd);
  *pq = q, *pqd = qd;
}

/* the elements' generalized forces at x into r (n) */
static void element_forces(const wg_coupled *c, const double *x, double *r) {
  int n = c->n;
  for (int i = 0; i < n; i++) r[i] = 0.0;
  for (int k = 0; k < c->ne; k++) {
    const wg_nl *e = c->e[k];
    double u = 0.0, v = 0.0;
    for (int i = 0; i < n; i++) u += e->a[i] * x[i], v += e->a[i] * x[n + i];
    wg_nl_eval out;
    wg_nl_eval_at(e, u, c->rate * v, 0.0, NULL, c->V, c->rho, &out);
    const double *w = e->w ? e->w : e->a;
    for (int i = 0; i < n; i++) r[i] -= out.F * w[i];
  }
}

static wg_status march(wg_coupled *c, const double *x0, long nsteps, double *X, double *F, long *done,
                       wg_couple_progress progress, void *progress_ud, wg_err *err) {
  *done = 0;
  int nx = c->nx, nf = c->nf, n = c->n;
  const wg_mat *A = c->Ause, *B = c->Buse;
  wg_loads *ld = c->ld;
  if (nsteps < 0) return wg_err_set(err, WG_EARG, "steps must be >= 0, got %ld", nsteps);
  if (!wg_all_finite(x0, (size_t)nx)) return wg_err_set(err, WG_ENONFINITE, "the initial state is not finite");
  double ds = ld->ds;
  double *w = c->w;
  double *x = w, *ax = x + nx, *axp = ax + nx, *xt = axp + nx, *axt = xt + nx, *bq = axt + nx;
  double *fn = bq + nx, *fp = fn + nf, *rn = fp + nf, *rp = rn + n, *nr = rp + n, *q = nr + nx, *qd = q + c->nq;
  const double *pq, *pqd;
  memcpy(x, x0, sizeof(double) * nx);
  motion(c, x, q, qd, &pq, &pqd);
  wg_status st = ld->reset(ld->ctx, pq, err);
  if (st != WG_OK) return st;
  matvec(A, x, ax);
  memcpy(axp, ax, sizeof(double) * nx);
  memcpy(X, x, sizeof(double) * nx);
  for (long k = 0;; k++) {
    motion(c, x, q, qd, &pq, &pqd);
    st = ld->step(ld->ctx, pq, pqd, fn, err);
    if (st != WG_OK) break;
    if (!wg_all_finite(fn, (size_t)nf)) {
      st = wg_err_set(err, WG_ENONFINITE, "the loads are not finite at step %ld (s = %g)", k, (double)k * ds);
      break;
    }
    if (F) memcpy(F + (size_t)k * nf, fn, sizeof(double) * nf);
    *done = k + 1;
    if (k == nsteps) break;
    if (k == 0) memcpy(fp, fn, sizeof(double) * nf);
    for (int j = 0; j < nf; j++) fp[j] = 1.5 * fn[j] - 0.5 * fp[j]; /* (3 f_n - f_{n-1}) / 2 */
    matvec(B, fp, bq);
    if (c->ne > 0) {
      element_forces(c, x, rn);
      if (k == 0) memcpy(rp, rn, sizeof(double) * n);
      for (int j = 0; j < n; j++) rp[j] = 1.5 * rn[j] - 0.5 * rp[j];
      matvec(c->N, rp, nr);
      for (int i = 0; i < nx; i++) bq[i] += nr[i];
      memcpy(rp, rn, sizeof(double) * n);
    }
    for (int i = 0; i < nx; i++) xt[i] = x[i] + ds * (1.5 * ax[i] - 0.5 * axp[i] + bq[i]);
    matvec(A, xt, axt);
    for (int i = 0; i < nx; i++) x[i] += ds * (0.5 * (ax[i] + axt[i]) + bq[i]);
    memcpy(fp, fn, sizeof(double) * nf);
    memcpy(axp, ax, sizeof(double) * nx);
    matvec(A, x, ax);
    if (!wg_all_finite(x, (size_t)nx)) {
      st = wg_err_set(err, WG_ENONFINITE, "the state is not finite at step %ld (s = %g)", k + 1,
                      (double)(k + 1) * ds);
      break;
    }
    memcpy(X + (size_t)(k + 1) * nx, x, sizeof(double) * nx);
    if (((k + 1) & 255) == 0) {
      if (progress) progress(progress_ud, k + 1, nsteps);
      if (wg_interrupted()) {
        /* row k + 1 is written but its load is not: report the rows with loads */
        st = wg_err_set(err, WG_EINTR, "interrupted at step %ld of %ld", k + 1, nsteps);
        break;
      }
    }
  }
  return st;
}

wg_status wg_coupled_run(wg_coupled *c, const double *x0, long nsteps, double *X, double *F,
                         long *done, wg_couple_progress progress, void *progress_ud, wg_err *err) {
  return march(c, x0, nsteps, X, F, done, progress, progress_ud, err);
}

wg_status wg_couple_run(const wg_mat *A, const wg_mat *B, wg_loads *ld, const double *x0,
                        long nsteps, double *X, double *F, long *done, wg_couple_progress progress,
                        void *progress_ud, wg_err *err) {
  *done = 0;
  int nx = A->m, nf = ld->nf, nq = ld->nq;
  if (A->kind != WG_REAL || B->kind != WG_REAL || A->n != nx)
    return wg_err_set(err, WG_EDIM, "A must be square and real, got %dx%d", A->m, A->n);
  if (B->m != nx || B->n != nf)
    return wg_err_set(err, WG_EDIM, "B must be %dx%d (states x loads), got %dx%d", nx, nf, B->m, B->n);
  if (2 * nq > nx)
    return wg_err_set(err, WG_EDIM, "the loads read %d coordinates but the structure has %d states",
                      nq, nx);
  /* the raw form: no model, no elements, the loads read the leading states */
  wg_coupled c = {0};
  c.n = nq, c.nx = nx, c.nq = nq, c.nf = nf, c.ld = ld, c.Ause = A, c.Buse = B;
  wg_status st = alloc_work(&c, err);
  if (st != WG_OK) return st;
  st = march(&c, x0, nsteps, X, F, done, progress, progress_ud, err);
  free(c.w);
  return st;
}

/* }====================================================================== */
