/* The flutter determinant: a neutral-stability point of a frequency-domain model by Newton's
 * method on det D(V, omega) = 0 (wagner/flutter.h, wg_flutter_det; docs/methods/flutter.md).
 *
 *   D(V, omega) = K (1 + i g) + i omega B - omega^2 M - (rho V^2 / 2) Q(i omega bref / V; Mach)
 *
 * is singular where the flutter equation has the root s = i omega at speed V. The function
 * f(V, omega) = det(M^-1 D / omega0^2) (LAPACK: zgesv, then zgetrf in wg_la_det) is det D up
 * to a constant, scaled so that its entries are of order one whatever the model's units and
 * size; its two real equations Re f = Im f = 0 fix the two unknowns. Newton's Jacobian is by
 * central differences in (V, omega); a step that does not lower |f| is halved (at most ten
 * times), and no step changes V or omega by more than a fifth.
 */
#include "wagner/flutter.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct det_ws {
  const wg_model *m;
  double rho, mach, w0;
  wg_mat *Q, *D, *Mc, *X;
} det_ws;

/* f(V, omega) into *f */
static wg_status det_f(det_ws *w, double V, double omega, double complex *f, wg_err *err) {
  const wg_model *m = w->m;
  int n = m->n;
  double k = omega * m->bref / V, q = 0.5 * w->rho * V * V;
  wg_status st = wg_model_q(m, k, w->mach, w->Q, err);
  if (st != WG_OK) return st;
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++)
      WG_CAT(w->D, i, j) = WG_AT(m->K, i, j) * (1.0 + I * m->g) + I * omega * WG_AT(m->B, i, j) -
                           omega * omega * WG_AT(m->M, i, j) - q * WG_CAT(w->Q, i, j);
  st = wg_la_solve(w->X, w->Mc, w->D, err); /* M^-1 D */
  if (st != WG_OK) return st;
  for (size_t i = 0; i < (size_t)n * (size_t)n; i++) WG_CX(w->X)[i] /= w->w0 * w->w0;
  st = wg_la_det(w->X, f, err);
  if (st != WG_OK) return st;
  if (!isfinite(creal(*f)) || !isfinite(cimag(*f)))
    return wg_err_set(err, WG_ENONFINITE, "the flutter determinant is not finite at V = %g, omega = %g "
                      "(k = %g)", V, omega, k);
  return WG_OK;
}

void wg_flutter_det_opts_default(wg_flutter_det_opts *o) {
  memset(o, 0, sizeof *o);
  o->max_iter = 50;
  o->tol = 1e-12;
}

wg_status wg_flutter_det(const wg_model *m, double rho, double mach, double V0, double omega0,
                         const wg_flutter_det_opts *opts, wg_flutter_det_result *r, wg_err *err) {
  wg_flutter_det_opts o;
  if (opts) o = *opts;
  else wg_flutter_det_opts_default(&o);
  if (m == NULL || m->Q == NULL)
    return wg_err_set(err, WG_EARG, "the model has no frequency-domain aerodynamics Q(ik)");
  if (!(rho > 0) || !isfinite(rho)) return wg_err_set(err, WG_EARG, "rho must be > 0, got %g", rho);
  if (!(mach >= 0) || !isfinite(mach)) return wg_err_set(err, WG_EARG, "mach must be >= 0, got %g", mach);
  if (!(V0 > 0) || !isfinite(V0)) return wg_err_set(err, WG_EARG, "the guess V must be > 0, got %g", V0);
  if (!(omega0 > 0) || !isfinite(omega0))
    return wg_err_set(err, WG_EARG, "the guess omega must be > 0, got %g", omega0);
  if (o.max_iter < 1) return wg_err_set(err, WG_EARG, "max_iter must be >= 1, got %d", o.max_iter);
  if (!(o.tol > 0) || o.tol < 1e-15)
    return wg_err_set(err, WG_EARG, "tol must be >= 1e-15 (what double precision can deliver), got %g", o.tol);
  int n = m->n;
  det_ws w = {.m = m, .rho = rho, .mach = mach, .w0 = omega0};
  w.Q = wg_mat_new(n, n, WG_COMPLEX, err);
  w.D = wg_mat_new(n, n, WG_COMPLEX, err);
  w.Mc = wg_mat_new(n, n, WG_COMPLEX, err);
  w.X = wg_mat_new(n, n, WG_COMPLEX, err);
  wg_status st = WG_OK;
  if (!w.Q || !w.D || !w.Mc || !w.X) {
    st = WG_ENOMEM;
    goto done;
  }
  for (size_t i = 0; i < (size_t)n * (size_t)n; i++) WG_CX(w.Mc)[i] = WG_RE(m->M)[i];
  double V = V0, om = omega0;
  double complex f;
  st = det_f(&w, V, om, &f, err);
  if (st != WG_OK) goto done;
  int it;
  for (it = 1; it <= o.max_iter; it++) {
    if (wg_interrupted()) {
      st = wg_err_set(err, WG_EINTR, "interrupted after %d iterations at V = %g, omega = %g", it - 1, V, om);
      goto done;
    }
    double hV = 1e-6 * V, hw = 1e-6 * om;
    double complex fa, fb, fc, fd;
    if ((st = det_f(&w, V + hV, om, &fa, err)) != WG_OK) goto done;
    if ((st = det_f(&w, V - hV, om, &fb, err)) != WG_OK) goto done;
    if ((st = det_f(&w, V, om + hw, &fc, err)) != WG_OK) goto done;
    if ((st = det_f(&w, V, om - hw, &fd, err)) != WG_OK) goto done;
    double complex dV = (fa - fb) / (2 * hV), dw = (fc - fd) / (2 * hw);
    /* the 2 x 2 real system [Re; Im] [dV dw] x = -[Re f; Im f] (column-major) */
    double A[4] = {creal(dV), cimag(dV), creal(dw), cimag(dw)}, b[2] = {-creal(f), -cimag(f)};
    lapack_int ipiv[2];
    if (LAPACKE_dgesv(LAPACK_COL_MAJOR, 2, 1, A, 2, ipiv, b, 2) != 0) {
      st = wg_err_set(err, WG_ESINGULAR, "the determinant's Jacobian is singular at V = %g, omega = %g "
                      "(a double root, or no flutter point near the guess)", V, om);
      goto done;
    }
    /* at most a fifth of V and of omega per step */
    double s = 1.0;
    s = fmin(s, 0.2 * V / fmax(fabs(b[0]), 1e-300));
    s = fmin(s, 0.2 * om / fmax(fabs(b[1]), 1e-300));
    double Vn = V, wn = om;
    double complex fn = f;
    int accepted = 0;
    for (int h = 0; h < 10; h++, s *= 0.5) {
      Vn = V + s * b[0], wn = om + s * b[1];
      if (!(Vn > 0) || !(wn > 0)) continue;
      if ((st = det_f(&w, Vn, wn, &fn, err)) != WG_OK) goto done;
      if (cabs(fn) < cabs(f) || cabs(fn) == 0) {
        accepted = 1;
        break;
      }
    }
    double dVrel = fabs(Vn - V) / V, dwrel = fabs(wn - om) / om;
    if (!accepted) {
      if (fmax(fabs(b[0]) / V, fabs(b[1]) / om) <= o.tol) { /* at the root to rounding */
        r->iterations = it;
        break;
      }
      st = wg_err_set(err, WG_ENOCONV, "no step lowers the determinant at V = %.10g, omega = %.10g "
                      "after %d iterations (|f| = %.3g): no flutter point near the guess", V, om, it, cabs(f));
      goto done;
    }
    V = Vn, om = wn, f = fn;
    r->iterations = it;
    if (fmax(dVrel, dwrel) <= o.tol) break;
  }
  if (it > o.max_iter) {
    st = wg_err_set(err, WG_ENOCONV, "the determinant iteration did not converge in max_iter = %d "
                    "iterations (V = %.10g, omega = %.10g, |f| = %.3g)", o.max_iter, V, om, cabs(f));
    goto done;
  }
  r->V = V;
  r->omega = om;
  r->k = om * m->bref / V;
  r->q = 0.5 * rho * V * V;
  r->residual = cabs(f);
done:
  wg_mat_free(w.Q);
  wg_mat_free(w.D);
  wg_mat_free(w.Mc);
  wg_mat_free(w.X);
  return st;
}
