/* Models with polynomial aerodynamics Q(ik) = Q0 + ik Q1 + (ik)^2 Q2. See wagner/model.h. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wagner/model.h"

typedef struct poly_impl {
  int nq;
  wg_mat *Q[3];
  wg_mat *Me, *Rhs, *X; /* scratch for A(V): effective mass, [K_e C_e], its solution */
  wg_mat *Id, *Y;       /* scratch for G(V): the identity, Me^-1 */
} poly_impl;

static void poly_free(void *p) {
  poly_impl *P = p;
  for (int j = 0; j < 3; j++) wg_mat_free(P->Q[j]);
  wg_mat_free(P->Me);
  wg_mat_free(P->Rhs);
  wg_mat_free(P->X);
  wg_mat_free(P->Id);
  wg_mat_free(P->Y);
  free(P);
}

static wg_status poly_q(const wg_model *m, double k, double mach, wg_mat *Q, wg_err *err) {
  (void)mach, (void)err;
  const poly_impl *P = m->impl;
  int n = m->n;
  double complex ik = CMPLX(0.0, k), f[3] = {1.0, ik, ik * ik};
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      double complex z = 0.0;
      for (int l = 0; l < P->nq; l++) z += f[l] * WG_AT(P->Q[l], i, j);
      WG_CAT(Q, i, j) = z;
    }
  return WG_OK;
}

/* The effective mass Me = M - q (bref/V)^2 Q2 into P->Me (bref/V taken as 0 at V = 0), shared
 * by A and G so that both see the same matrix. */
static void effective_mass(const wg_model *m, const poly_impl *P, double q, double bv) {
  int n = m->n;
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      double me = WG_AT(m->M, i, j);
      if (P->nq > 2) me -= q * bv * bv * WG_AT(P->Q[2], i, j);
      WG_AT(P->Me, i, j) = me;
    }
}

static wg_status singular_mass(wg_status st, double V, wg_err *err) {
  return wg_err_set(err, st, "the effective mass M - q (bref/V)^2 Q2 is singular at V = %g m/s (%s)",
                    V, err ? err->msg : "");
}

static wg_status poly_a(const wg_model *m, double V, double rho, double mach, wg_mat *A,
                        wg_err *err) {
  (void)mach;
  const poly_impl *P = m->impl;
  int n = m->n;
  double q = 0.5 * rho * V * V, bv = V > 0.0 ? m->bref / V : 0.0;
  effective_mass(m, P, q, bv);
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      double ce = WG_AT(m->B, i, j), ke = WG_AT(m->K, i, j) - q * WG_AT(P->Q[0], i, j);
      if (P->nq > 1) ce -= q * bv * WG_AT(P->Q[1], i, j);
      WG_AT(P->Rhs, i, j) = ke;
      WG_AT(P->Rhs, i, n + j) = ce;
    }
  wg_model_clear_ss(A, n, 1);
  wg_status st = wg_model_solve_rows(P->Me, P->Rhs, P->X, A, n, -1.0, err); /* -Me^-1 [K_e C_e] */
  return st == WG_OK ? WG_OK : singular_mass(st, V, err);
}

/* The force input matrix: Me eta'' = ... + f, so G = [0; Me^-1] with poly_a's effective mass. */
static wg_status poly_g(const wg_model *m, double V, double rho, double mach, wg_mat *G,
                        wg_err *err) {
  (void)mach;
  const poly_impl *P = m->impl;
  effective_mass(m, P, 0.5 * rho * V * V, V > 0.0 ? m->bref / V : 0.0);
  wg_model_clear_ss(G, m->n, 0);
  wg_status st = wg_model_solve_rows(P->Me, P->Id, P->Y, G, m->n, 1.0, err);
  return st == WG_OK ? WG_OK : singular_mass(st, V, err);
}

wg_model *wg_model_poly(const wg_mat *M, const wg_mat *B, const wg_mat *K, int nq,
                        const wg_mat *const *Q, double bref, double rho, wg_err *err) {
  int n = M->m;
  if (nq < 1 || nq > 3) {
    wg_err_set(err, WG_EARG, "polynomial aerodynamics take 1 to 3 matrices (Q0, Q1, Q2), got %d", nq);
    return NULL;
  }
  const wg_mat *all[6] = {M, B, K, nq > 0 ? Q[0] : NULL, nq > 1 ? Q[1] : NULL, nq > 2 ? Q[2] : NULL};
  const char *names[6] = {"M", "B", "K", "Q0", "Q1", "Q2"};
  for (int i = 0; i < 3 + nq; i++) {
    if (all[i]->m != n || all[i]->n != n || all[i]->kind != WG_REAL) {
      wg_err_set(err, WG_EDIM, "%s must be %dx%d real, got %dx%d%s", names[i], n, n, all[i]->m,
                 all[i]->n, all[i]->kind == WG_COMPLEX ? " complex" : "");
      return NULL;
    }
    if (wg_mat_check_finite(all[i], names[i], err) != WG_OK) return NULL;
  }
  if (!(bref > 0.0) || !isfinite(bref)) {
    wg_err_set(err, WG_EARG, "bref must be > 0, got %g", bref);
    return NULL;
  }
  wg_model *m = wg_model_new(n, "polynomial", err);
  if (m == NULL) return NULL;
  poly_impl *P = calloc(1, sizeof *P);
  if (P == NULL) {
    wg_err_set(err, WG_ENOMEM, "out of memory");
    wg_model_free(m);
    return NULL;
  }
  m->impl = P;
  m->free_impl = poly_free;
  P->nq = nq;
  for (int j = 0; j < nq; j++)
    if ((P->Q[j] = wg_mat_new(n, n, WG_REAL, err)) == NULL) goto fail;
  if ((P->Me = wg_mat_new(n, n, WG_REAL, err)) == NULL ||
      (P->Rhs = wg_mat_new(n, 2 * n, WG_REAL, err)) == NULL ||
      (P->X = wg_mat_new(n, 2 * n, WG_REAL, err)) == NULL ||
      (P->Id = wg_mat_new(n, n, WG_REAL, err)) == NULL ||
      (P->Y = wg_mat_new(n, n, WG_REAL, err)) == NULL)
    goto fail;
  wg_mat_eye(P->Id);
  wg_mat_copy(m->M, M, NULL);
  wg_mat_copy(m->B, B, NULL);
  wg_mat_copy(m->K, K, NULL);
  for (int j = 0; j < nq; j++) wg_mat_copy(P->Q[j], Q[j], NULL);
  m->bref = bref;
  m->rho = rho;
  m->Q = poly_q;
  m->A = poly_a;
  m->G = poly_g;
  if (wg_model_set_nx(m, 2 * n, err) != WG_OK) goto fail;
  return m;
fail:
  wg_model_free(m);
  return NULL;
}
