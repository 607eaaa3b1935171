/* Branches of equilibria and periodic orbits (cont.h): storage of the points computed by the
 * continuation solvers, AUTO's labels and the default continuation options.
 *
 * A branch is a set of parallel arrays grown geometrically; rows are points (x[k * nx + i]).
 * Located special points are inserted in order (wg_branch_insert), so the arrays stay sorted
 * along the branch's arclength.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wagner/cont.h"

const char *wg_label_name(wg_label l) {
  static const char *names[WG_LB_COUNT] = {"", "HB", "LP", "PD", "NS", "BP", "EP", "UZ"};
  if ((int)l < 0 || l >= WG_LB_COUNT) return "";
  return names[l];
}

void wg_cont_opts_default(wg_cont_opts *o) {
  if (!o) return;
  memset(o, 0, sizeof *o);
  o->ip = 0;
  o->pmin = -HUGE_VAL;
  o->pmax = HUGE_VAL;
  o->ds = 0.01;
  o->dsmin = 1e-6;
  o->dsmax = 0.5;
  o->dir = 1;
  o->max_steps = 500;
  o->natural = 0;
  o->max_newton = 8;
  o->newton_tol = 1e-9;
  o->kappa = 0.1;
  o->fac_min = 0.5;
  o->fac_max = 2.0;
  o->hold_after_reject = 1;
  o->phase_index = -1;
  o->phase_integral = 0;
  o->jac = WG_SHOOT_VARIATIONAL;
  o->segments = 1;
  o->method = WG_ODE_DOP853;
  o->rtol = 1e-10;
  o->atol = 1e-12;
  o->nsamples = 256;
  o->mu_err_max = 1e-3;
  o->amp_floor = 0.0;
  o->detect = 1;
  o->uz = NULL;
  o->nuz = 0;
  o->progress = NULL;
  o->progress_ud = NULL;
}

wg_branch *wg_branch_new(wg_branch_kind kind, int nx, const char *param, wg_err *err) {
  if (nx <= 0) {
    wg_err_set(err, WG_EARG, "branch: nx = %d must be positive", nx);
    return NULL;
  }
  wg_branch *b = calloc(1, sizeof *b);
  if (!b) {
    wg_err_set(err, WG_ENOMEM, "branch: out of memory");
    return NULL;
  }
  b->kind = kind;
  b->nx = nx;
  if (param) {
    strncpy(b->param, param, WG_SYS_PNAME - 1);
    b->param[WG_SYS_PNAME - 1] = '\0';
  }
  b->status = WG_OK;
  b->reason[0] = '\0';
  return b;
}

void wg_branch_free(wg_branch *b) {
  if (!b) return;
  free(b->p);
  free(b->T);
  free(b->x);
  free(b->xmax);
  free(b->xmin);
  free(b->mu);
  free(b->mu_err);
  free(b->stable);
  free(b->iters);
  free(b->ds);
  free(b->tangent_p);
  free(b->label);
  free(b);
}

/* Grows one array to cap elements of size sz (keeps the old block on failure). */
static int grow(void **a, long cap, size_t sz) {
  void *q = realloc(*a, (size_t)cap * sz);
  if (!q) return 0;
  *a = q;
  return 1;
}

static int reserve(wg_branch *b, long need) {
  if (need <= b->cap) return 1;
  long cap = b->cap ? 2 * b->cap : 64;
  while (cap < need) cap *= 2;
  size_t nx = (size_t)b->nx;
  if (!grow((void **)&b->p, cap, sizeof(double)) || !grow((void **)&b->T, cap, sizeof(double)) ||
      !grow((void **)&b->x, cap, nx * sizeof(double)) ||
      !grow((void **)&b->xmax, cap, nx * sizeof(double)) ||
      !grow((void **)&b->xmin, cap, nx * sizeof(double)) ||
      !grow((void **)&b->mu, cap, nx * sizeof(double complex)) ||
      !grow((void **)&b->mu_err, cap, sizeof(double)) ||
      !grow((void **)&b->stable, cap, sizeof(int)) ||
      !grow((void **)&b->iters, cap, sizeof(int)) ||
      !grow((void **)&b->ds, cap, sizeof(double)) ||
      !grow((void **)&b->tangent_p, cap, sizeof(double)) ||
      !grow((void **)&b->label, cap, sizeof(int)))
    return 0;
  b->cap = cap;
  return 1;
}

long wg_branch_insert(wg_branch *b, long k, double p, double T, const double *x,
                      const double *xmax, const double *xmin, const double complex *mu,
                      double mu_err, int stable, int iters, double ds, double tangent_p,
                      wg_label label, wg_err *err) {
  if (!b || !x) {
    wg_err_set(err, WG_EARG, "branch insert: NULL branch or state");
    return -1;
  }
  if (k < 0 || k > b->n) {
    wg_err_set(err, WG_ERANGE, "branch insert: index %ld outside [0, %ld]", k, b->n);
    return -1;
  }
  if (!reserve(b, b->n + 1)) {
    wg_err_set(err, WG_ENOMEM, "branch: out of memory growing to %ld points", b->n + 1);
    return -1;
  }
  size_t nx = (size_t)b->nx;
  long m = b->n - k; /* rows to move */
  if (m > 0) {
    memmove(b->p + k + 1, b->p + k, (size_t)m * sizeof(double));
    memmove(b->T + k + 1, b->T + k, (size_t)m * sizeof(double));
    memmove(b->x + (k + 1) * nx, b->x + k * nx, (size_t)m * nx * sizeof(double));
    memmove(b->xmax + (k + 1) * nx, b->xmax + k * nx, (size_t)m * nx * sizeof(double));
    memmove(b->xmin + (k + 1) * nx, b->xmin + k * nx, (size_t)m * nx * sizeof(double));
    memmove(b->mu + (k + 1) * nx, b->mu + k * nx, (size_t)m * nx * sizeof(double complex));
    memmove(b->mu_err + k + 1, b->mu_err + k, (size_t)m * sizeof(double));
    memmove(b->stable + k + 1, b->stable + k, (size_t)m * sizeof(int));
    memmove(b->iters + k + 1, b->iters + k, (size_t)m * sizeof(int));
    memmove(b->ds + k + 1, b->ds + k, (size_t)m * sizeof(double));
    memmove(b->tangent_p + k + 1, b->tangent_p + k, (size_t)m * sizeof(double));
    memmove(b->label + k + 1, b->label + k, (size_t)m * sizeof(int));
  }
  b->p[k] = p;
  b->T[k] = T;
  memcpy(b->x + k * nx, x, nx * sizeof(double));
  memcpy(b->xmax + k * nx, xmax ? xmax : x, nx * sizeof(double));
  memcpy(b->xmin + k * nx, xmin ? xmin : x, nx * sizeof(double));
  if (mu)
    memcpy(b->mu + k * nx, mu, nx * sizeof(double complex));
  else
    for (size_t i = 0; i < nx; i++) b->mu[k * nx + i] = 0;
  b->mu_err[k] = mu_err;
  b->stable[k] = stable;
  b->iters[k] = iters;
  b->ds[k] = ds;
  b->tangent_p[k] = tangent_p;
  b->label[k] = (int)label;
  b->n++;
  return k;
}

long wg_branch_push(wg_branch *b, double p, double T, const double *x, const double *xmax,
                    const double *xmin, const double complex *mu, double mu_err, int stable,
                    int iters, double ds, double tangent_p, wg_label label, wg_err *err) {
  if (!b) {
    wg_err_set(err, WG_EARG, "branch push: NULL branch");
    return -1;
  }
  return wg_branch_insert(b, b->n, p, T, x, xmax, xmin, mu, mu_err, stable, iters, ds,
                          tangent_p, label, err);
}
