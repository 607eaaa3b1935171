/* Forced motion of a load solver: the rates of a sampled motion and one pass of the solver
 * over it (wagner/rom.h). */
#include <string.h>

#include "wagner/rom.h"

wg_status wg_rom_rates(const wg_mat *Q, double ds, wg_mat *R, wg_err *err) {
  int N = Q->m, nq = Q->n;
  if (Q->kind != WG_REAL || R->kind != WG_REAL || R->m != N || R->n != nq)
    return wg_err_set(err, WG_EDIM, "rates: R must be real and %dx%d like Q, got %dx%d", N, nq, R->m, R->n);
  if (N < 3) return wg_err_set(err, WG_EARG, "rates: Q needs at least 3 rows, got %d", N);
  if (!(ds > 0.0)) return wg_err_set(err, WG_EARG, "rates: ds must be > 0, got %g", ds);
  for (int i = 0; i < nq; i++)
    for (int k = 0; k < N; k++) {
      double r;
      if (k == 0)
        r = (-3.0 * WG_AT(Q, 0, i) + 4.0 * WG_AT(Q, 1, i) - WG_AT(Q, 2, i)) / (2.0 * ds);
      else if (k == N - 1)
        r = (3.0 * WG_AT(Q, k, i) - 4.0 * WG_AT(Q, k - 1, i) + WG_AT(Q, k - 2, i)) / (2.0 * ds);
      else
        r = (WG_AT(Q, k + 1, i) - WG_AT(Q, k - 1, i)) / (2.0 * ds);
      WG_AT(R, k, i) = r;
    }
  return WG_OK;
}

wg_status wg_loads_drive(wg_loads *ld, const wg_mat *Q, const wg_mat *Qd, wg_mat *F, double *work,
                         wg_err *err) {
  int N = Q->m, nq = ld->nq, nf = ld->nf;
  if (Q->kind != WG_REAL || Q->n != nq)
    return wg_err_set(err, WG_EDIM, "drive: Q must be real with %d columns, got %dx%d", nq, Q->m, Q->n);
  if (Qd->kind != WG_REAL || Qd->m != N || Qd->n != nq)
    return wg_err_set(err, WG_EDIM, "drive: Qd must be real and %dx%d like Q, got %dx%d", N, nq, Qd->m, Qd->n);
  if (F->kind != WG_REAL || F->m != N || F->n != nf)
    return wg_err_set(err, WG_EDIM, "drive: F must be real and %dx%d, got %dx%d", N, nf, F->m, F->n);
  double *q = work, *qd = work + nq, *f = qd + nq;
  for (int k = 0; k < N; k++) {
    for (int i = 0; i < nq; i++) q[i] = WG_AT(Q, k, i), qd[i] = WG_AT(Qd, k, i);
    wg_status st = k == 0 ? ld->reset(ld->ctx, q, err) : WG_OK;
    if (st == WG_OK) st = ld->step(ld->ctx, q, qd, f, err);
    if (st != WG_OK) return st;
    for (int j = 0; j < nf; j++) WG_AT(F, k, j) = f[j];
    if ((k & 1023) == 1023 && wg_interrupted())
      return wg_err_set(err, WG_EINTR, "interrupted at step %d of %d", k + 1, N);
  }
  return WG_OK;
}
