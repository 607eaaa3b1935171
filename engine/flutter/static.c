/* Static aeroelasticity: divergence and control reversal as generalized eigenproblems (LAPACK
 * xGGEV through wg_la_geig), and the static response to a control input. See
 * wagner/static.h and docs/methods/static.md. */
#include "wagner/static.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* {====================================================================== helpers */

static wg_status check_result(const wg_static_result *res, int n, wg_err *err) {
  if (res == NULL || res->q == NULL || res->shapes == NULL)
    return wg_err_set(err, WG_EARG, "the result needs storage for q (%d doubles) and shapes", n);
  if (res->shapes->m != n || res->shapes->n != n || res->shapes->kind != WG_REAL)
    return wg_err_set(err, WG_EDIM, "the result's shapes must be %dx%d real, got %dx%d", n, n,
                      res->shapes->m, res->shapes->n);
  return WG_OK;
}

/* Q0 = Re Q(0; mach) into the real n x n matrix Q0. */
static wg_status load_q0(const wg_model *m, double mach, wg_mat *Q0, const char *what,
                         wg_err *err) {
  if (m->Q == NULL)
    return wg_err_set(err, WG_EUNSUPPORTED,
                      "the %s model has no frequency-domain aerodynamics: %s needs Q(0)", m->name,
                      what);
  if (!isfinite(mach) || mach < 0.0)
    return wg_err_set(err, WG_EARG, "Mach number must be finite and >= 0, got %g", mach);
  wg_mat *Qz = wg_mat_new(m->n, m->n, WG_COMPLEX, err);
  if (Qz == NULL) return WG_ENOMEM;
  wg_status st = wg_model_q(m, 0.0, mach, Qz, err);
  if (st == WG_OK) st = wg_mat_real(Q0, Qz, err);
  wg_mat_free(Qz);
  if (st == WG_OK) st = wg_mat_check_finite(Q0, "Q(0)", err);
  if (st == WG_OK) st = wg_mat_check_finite(m->K, "K", err);
  return st;
}

/* Inserts (q, x) into res keeping q ascending; x has n entries. */
static void insert_candidate(wg_static_result *res, double q, const double *x, int n) {
  int j = res->ncand;
  while (j > 0 && res->q[j - 1] > q) {
    res->q[j] = res->q[j - 1];
    for (int i = 0; i < n; i++) WG_AT(res->shapes, i, j) = WG_AT(res->shapes, i, j - 1);
    j--;
  }
  res->q[j] = q;
  for (int i = 0; i < n; i++) WG_AT(res->shapes, i, j) = x[i];
  res->ncand++;
}

/* Classifies the eigenvalues of the N x N pencil A z = lambda B z. Each finite, real, positive
 * eigenvalue goes to res with a shape made of the first n entries of its eigenvector, scaled
 * so that the largest of them is +1 (scale_last = 0), or so that z[N-1] = 1 (scale_last = 1;
 * vectors with a negligible z[N-1] are counted as spurious). */
static wg_status classify(const wg_mat *A, const wg_mat *B, int n, int scale_last,
                          wg_static_result *res, const char *pencil, wg_err *err) {
  int N = A->n;
  wg_status st = WG_OK;
  wg_mat *al = wg_mat_new(N, 1, WG_COMPLEX, err);
  wg_mat *be = al ? wg_mat_new(N, 1, WG_COMPLEX, err) : NULL;
  wg_mat *VR = be ? wg_mat_new(N, N, WG_COMPLEX, err) : NULL;
  double *x = VR ? malloc((size_t)n * sizeof *x) : NULL;
  if (x == NULL) {
    st = VR ? wg_err_set(err, WG_ENOMEM, "out of memory for the eigenvectors") : WG_ENOMEM;
    goto done;
  }
  double nA, nB;
  if ((st = wg_mat_norm(A, 'F', &nA, err)) != WG_OK) goto done;
  if ((st = wg_mat_norm(B, 'F', &nB, err)) != WG_OK) goto done;
  res->ncand = res->nnegative = res->ncomplex = res->ninfinite = res->nspurious = 0;
  res->qneg = NAN;
  if (nB == 0.0) { /* no aerodynamic stiffness at all: every eigenvalue is infinite */
    res->ninfinite = N;
    goto done;
  }
  if ((st = wg_la_geig(NULL, al, be, VR, NULL, A, B, err)) != WG_OK) goto done;
  for (int j = 0; j < N; j++) {
    double complex a = WG_CX(al)[j], b = WG_CX(be)[j];
    if (cabs(b) <= WG_STATIC_INFTOL * nB) {
      if (cabs(a) <= WG_STATIC_INFTOL * nA) {
        st = wg_err_set(err, WG_ESINGULAR,
                        "the pencil (%s) is singular: det(A - q B) = 0 for every q (a coordinate "
                        "with neither structural nor aerodynamic stiffness?)",
                        pencil);
        goto done;
      }
      res->ninfinite++;
      continue;
    }
    double complex lam = a / b;
    if (fabs(cimag(lam)) > WG_STATIC_REALTOL * cabs(lam)) {
      res->ncomplex++;
      continue;
    }
    double q = creal(lam);
    if (!(q > 0.0)) {
      res->nnegative++;
      if (isnan(res->qneg) || q > res->qneg) res->qneg = q;
      continue;
    }
    /* the eigenvector of a real eigenvalue is real up to a complex factor: divide it out */
    const double complex *v = WG_CX(VR) + (size_t)j * (size_t)N;
    double complex s;
    if (scale_last) {
      double vmax = 0.0;
      for (int i = 0; i < N; i++) vmax = fmax(vmax, cabs(v[i]));
      if (cabs(v[N - 1]) <= 1e-10 * vmax) {
        res->nspurious++;
        continue;
      }
      s = v[N - 1];
    } else {
      int imax = 0;
      for (int i = 1; i < n; i++)
        if (cabs(v[i]) > cabs(v[imax])) imax = i;
      s = v[imax];
    }
    for (int i = 0; i < n; i++) x[i] = creal(v[i] / s);
    insert_candidate(res, q, x, n);
  }
done:
  wg_mat_free(al);
  wg_mat_free(be);
  wg_mat_free(VR);
  free(x);
  return st;
}

static wg_status check_control(const wg_model *m, const wg_control *c, int input, int output,
                               wg_err *err) {
  if (c == NULL)
    return wg_err_set(err, WG_EUNSUPPORTED,
                      "the %s model has no control inputs (a model supplies them as a wg_control, "
                      "wagner/control.h)",
                      m->name);
  int n = m->n;
  if (c->n != n || c->Qc == NULL || c->Ly == NULL || c->Lu == NULL || c->Qc->m != n ||
      c->Qc->n != c->ninput || c->Ly->m != c->noutput || c->Ly->n != n ||
      c->Lu->m != c->noutput || c->Lu->n != c->ninput || c->Qc->kind != WG_REAL ||
      c->Ly->kind != WG_REAL || c->Lu->kind != WG_REAL)
    return wg_err_set(err, WG_EDIM,
                      "the control description does not fit the %d-coordinate %s model (Qc must "
                      "be %dx%d, Ly %dx%d, Lu %dx%d, all real)",
                      n, m->name, n, c->ninput, c->noutput, n, c->noutput, c->ninput);
  if (input < 0 || input >= c->ninput)
    return wg_err_set(err, WG_ERANGE, "control input %d is out of range (0-based; the %s model has %d)",
                      input, m->name, c->ninput);
  if (output < 0 || output >= c->noutput)
    return wg_err_set(err, WG_ERANGE, "output %d is out of range (0-based; the %s model has %d)",
                      output, m->name, c->noutput);
  wg_status st;
  if ((st = wg_mat_check_finite(c->Qc, "Qc", err)) != WG_OK) return st;
  if ((st = wg_mat_check_finite(c->Ly, "Ly", err)) != WG_OK) return st;
  return wg_mat_check_finite(c->Lu, "Lu", err);
}

/* }====================================================================== */

/* {====================================================================== solvers */

wg_status wg_static_divergence(const wg_model *m, double mach, wg_static_result *res,
                               wg_err *err) {
  if (m == NULL) return wg_err_set(err, WG_EARG, "no model");
  int n = m->n;
  wg_status st = check_result(res, n, err);
  if (st != WG_OK) return st;
  res->ncand = 0;
  wg_mat *Q0 = wg_mat_new(n, n, WG_REAL, err);
  if (Q0 == NULL) return WG_ENOMEM;
  st = load_q0(m, mach, Q0, "divergence", err);
  if (st == WG_OK) st = classify(m->K, Q0, n, 0, res, "K, Re Q(0)", err);
  wg_mat_free(Q0);
  return st;
}

wg_status wg_static_reversal(const wg_model *m, const wg_control *ctl, int input, int output,
                             double mach, wg_static_result *res, wg_err *err) {
  if (m == NULL) return wg_err_set(err, WG_EARG, "no model");
  int n = m->n, N = n + 1;
  if (ctl == NULL) ctl = wg_model_control(m);
  wg_status st = check_result(res, n, err);
  if (st != WG_OK) return st;
  res->ncand = 0;
  if ((st = check_control(m, ctl, input, output, err)) != WG_OK) return st;
  wg_mat *Q0 = wg_mat_new(n, n, WG_REAL, err);
  wg_mat *A = Q0 ? wg_mat_new(N, N, WG_REAL, err) : NULL;
  wg_mat *B = A ? wg_mat_new(N, N, WG_REAL, err) : NULL;
  if (B == NULL) {
    st = WG_ENOMEM;
    goto done;
  }
  if ((st = load_q0(m, mach, Q0, "reversal", err)) != WG_OK) goto done;
  /* A = [K 0; Ly_i Lu_ij],  B = [Q0 Qc_j; 0 0] */
  for (int j = 0; j < n; j++) {
    for (int i = 0; i < n; i++) {
      WG_AT(A, i, j) = WG_AT(m->K, i, j);
      WG_AT(B, i, j) = WG_AT(Q0, i, j);
    }
    WG_AT(A, n, j) = WG_AT(ctl->Ly, output, j);
  }
  for (int i = 0; i < n; i++) WG_AT(B, i, n) = WG_AT(ctl->Qc, i, input);
  WG_AT(A, n, n) = WG_AT(ctl->Lu, output, input);
  st = classify(A, B, n, 1, res, "[K 0; Ly Lu], [Q0 Qc; 0 0]", err);
done:
  wg_mat_free(Q0);
  wg_mat_free(A);
  wg_mat_free(B);
  return st;
}

wg_status wg_static_response(const wg_model *m, const wg_control *ctl, int input, int output,
                             double q, double mach, double *y, wg_mat *x, wg_err *err) {
  if (m == NULL) return wg_err_set(err, WG_EARG, "no model");
  int n = m->n;
  if (ctl == NULL) ctl = wg_model_control(m);
  wg_status st = check_control(m, ctl, input, output, err);
  if (st != WG_OK) return st;
  if (!isfinite(q)) return wg_err_set(err, WG_EARG, "dynamic pressure must be finite, got %g", q);
  if (x != NULL && (x->m != n || x->n != 1 || x->kind != WG_REAL))
    return wg_err_set(err, WG_EDIM, "x must be %dx1 real, got %dx%d", n, x->m, x->n);
  wg_mat *Q0 = wg_mat_new(n, n, WG_REAL, err);
  wg_mat *Kq = Q0 ? wg_mat_new(n, n, WG_REAL, err) : NULL;
  wg_mat *r = Kq ? wg_mat_new(n, 1, WG_REAL, err) : NULL;
  wg_mat *xs = r ? wg_mat_new(n, 1, WG_REAL, err) : NULL;
  if (xs == NULL) {
    st = WG_ENOMEM;
    goto done;
  }
  if ((st = load_q0(m, mach, Q0, "the static response", err)) != WG_OK) goto done;
  if ((st = wg_mat_axpby(Kq, 1.0, m->K, -q, Q0, err)) != WG_OK) goto done;
  for (int i = 0; i < n; i++) WG_AT(r, i, 0) = q * WG_AT(ctl->Qc, i, input);
  /* refuse a numerically singular K - q Q0 too (q a divergence pressure up to rounding), whose
   * LU factors would give a meaningless, huge response */
  double cond;
  if ((st = wg_la_cond(Kq, &cond, err)) != WG_OK) goto done;
  if (!(cond <= WG_STATIC_MAXCOND)) {
    st = wg_err_set(err, WG_ESINGULAR,
                    "K - q Q(0) is singular (condition number %.3g) at q = %.10g: q is a "
                    "divergence dynamic pressure of the %s model",
                    cond, q, m->name);
    goto done;
  }
  if ((st = wg_la_solve(xs, Kq, r, err)) != WG_OK) {
    if (st == WG_ESINGULAR)
      wg_err_set(err, WG_ESINGULAR,
                 "K - q Q(0) is singular at q = %.10g: q is a divergence dynamic pressure of the "
                 "%s model",
                 q, m->name);
    goto done;
  }
  double s = WG_AT(ctl->Lu, output, input);
  for (int i = 0; i < n; i++) s += WG_AT(ctl->Ly, output, i) * WG_AT(xs, i, 0);
  if (y != NULL) *y = q * s;
  if (x != NULL) st = wg_mat_copy(x, xs, err);
done:
  wg_mat_free(Q0);
  wg_mat_free(Kq);
  wg_mat_free(r);
  wg_mat_free(xs);
  return st;
}

/* }====================================================================== */
