/* Shooting: event location, the branch point and branch switching (see shoot.h and the head
 * of shoot.c). */
#include <cblas.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wagner/cont.h"
#include "shoot.h"

/* ---- the continuation loop ---------------------------------------------------------------- */

/* A corrector solve at arclength s from P along the step's rows (sh->ph, sh->lr; r . tz_P = 1
 * for pseudo-arclength, e_p . tz_P = dir for natural) into q, with its tangent. */
/* The corrector at arclength s from P, its Newton started from the converged point G at
 * arclength sg of the same step moved along P's tangent, G->u + (s - sg) P->tz (G = P, sg = 0:
 * the predictor P + s tz); the arclength row is that of s whatever the start. */
static wg_status correct_from(shoot *sh, const pt *P, double s, const pt *G, double sg, pt *q,
                              int natural, wg_err *err) {
  int N = sh->N;
  double ref = 0;
  for (int i = 0; i < N; i++) ref += sh->lr[i] * (P->u[i] + s * P->tz[i]);
  for (int i = 0; i < N; i++) q->u[i] = G->u[i] + (s - sg) * P->tz[i];
  sh->lr_ref = ref;
  wg_status st = wg_sh_newton(sh, q, 1, 1, err);
  if (st == WG_OK && G != P && q->iters < 2) {
    /* converged at once from a start already on the branch: the monodromy (multipliers,
     * tangent, test functions) was taken at the start, not at the point; once more from the
     * point, as from the predictor, where at least two iterations are made */
    int it1 = q->iters;
    st = wg_sh_newton(sh, q, 1, 1, err);
    q->iters += it1;
  }
  if (st != WG_OK) return st;
  if ((st = wg_sh_finish_point(sh, q, err)) != WG_OK) return st;
  if ((st = wg_sh_tangent(sh, q, natural, sh->o.dir, err)) != WG_OK) return st;
  q->ds = s;
  return WG_OK;
}

wg_status wg_sh_correct_at(shoot *sh, const pt *P, double s, pt *q, int natural, wg_err *err) {
  return correct_from(sh, P, s, P, 0.0, q, natural, err);
}


static double test_value(shoot *sh, const pt *q, int type, double target) {
  switch (type) {
  case T_LP: return q->tp;
  case T_PD: return q->psi_pd;
  case T_NS: return q->psi_ns;
  case T_BP: return wg_sh_det_norm(sh, q->J);
  default: return q->u[sh->N - 1] - target;
  }
}

static int off_branch(const shoot *sh, const pt *P, double s, const pt *X, double devQ,
                      double sb) {
  double sq = 0;
  for (int i = 0; i < sh->N; i++) {
    double d = sh->w[i] * (X->u[i] - P->u[i] - s * P->tz[i]);
    sq += d * d;
  }
  return sqrt(sq) > 2.0 * devQ + 0.05 * fabs(sb);
}

/* Locates a zero of test `type` between P (s = 0, fa) and s = sb (fb) by Illinois regula falsi,
 * result in sh->X. */
wg_status wg_sh_locate(shoot *sh, const pt *P, double sb, double fa, double fb, int type,
                        double target, int natural, wg_err *err) {
  double sa = 0, ftol = 0;
  int side = 0;
  if (type == T_UZ || type == T_EP) ftol = 1e-12 * fmax(1.0, fabs(target));
  wg_status st = WG_ENOCONV;
  int have = 0;
  /* a trial must stay on the branch: its distance from the predictor P + s tz at most that of
   * the step's end Q from its own predictor plus 5 % of the step (near a branch point the
   * nearly singular corrector can land on the other branch) */
  const pt *Qe = &sh->Q;
  double devQ = 0;
  {
    double sq = 0;
    for (int i = 0; i < sh->N; i++) {
      double d = sh->w[i] * (Qe->u[i] - P->u[i] - sb * P->tz[i]);
      sq += d * d;
    }
    devQ = sqrt(sq);
  }
  /* Each trial's Newton starts from the converged point of the step nearest in arclength (P
   * at 0, the step's end at sb, or the last trial) moved along the tangent: as the bracket
   * shrinks the start is ever closer to the branch and Newton needs fewer iterations than
   * from the predictor P + s tz (the trial is the same to the corrector's tolerance). */
  const double sQ = sb;
  double sX = 0;
  for (int it = 0; it < 40; it++) {
    double s = (fb != fa) ? sb - fb * (sb - sa) / (fb - fa) : 0.5 * (sa + sb);
    if (!(s > fmin(sa, sb) && s < fmax(sa, sb))) s = 0.5 * (sa + sb);
    const pt *G = P;
    double sg = 0;
    if (fabs(s - sQ) < fabs(s - sg)) G = Qe, sg = sQ;
    if (have && fabs(s - sX) < fabs(s - sg)) G = &sh->X, sg = sX;
    wg_err e2;
    st = correct_from(sh, P, s, G, sg, &sh->Y, natural, &e2);
    if (st == WG_OK && !natural && off_branch(sh, P, s, &sh->Y, devQ, sb)) st = WG_ENOCONV;
    if (st == WG_EINTR) {
      if (err) *err = e2;
      return st;
    }
    if (st != WG_OK) { /* try the midpoint once */
      s = 0.5 * (sa + sb);
      st = wg_sh_correct_at(sh, P, s, &sh->Y, natural, &e2);
      if (st == WG_OK && !natural && off_branch(sh, P, s, &sh->Y, devQ, sb)) st = WG_ENOCONV;
      if (st != WG_OK) {
        if (err) *err = e2;
        return have ? WG_OK : st; /* X: the last converged trial */
      }
    }
    wg_sh_pt_copy(&sh->X, &sh->Y, sh->nx, sh->nm);
    have = 1;
    sX = s;
    double f = test_value(sh, &sh->X, type, target);
    if (!isfinite(f)) break;
    if (f == 0 || fabs(f) <= ftol) break;
    if ((f > 0) == (fb > 0)) {
      sb = s, fb = f;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      sa = s, fa = f;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
    if (fabs(sb - sa) <= 1e-9 * (1.0 + fabs(sb)) && type != T_UZ && type != T_EP) break;
    if (fabs(sb - sa) <= 1e-13 * (1.0 + fabs(sb))) break;
  }
  return have ? WG_OK : st;
}

/* ---- the branch point, exactly ------------------------------------------------------------
 *
 * The BP test function det [DG; lr] is located by wg_sh_locate() like the others, but its trials
 * cannot reach the branch point: there the bordered matrix is singular, and near it the
 * corrector's basin shrinks and trials land on the crossing branch (they are rejected; the last
 * converged trial stayed ~ 1e-3 of a multiplier away). The located trial is therefore refined by
 * Newton on a minimally augmented branch-point system (bordered test functions as in Govaerts,
 * Numerical Methods for Bifurcations of Dynamical Equilibria, SIAM 2000, with an unfolding
 * parameter beta), with G(u) = (shooting residuals, phase row) : R^N -> R^(N-1), DG its
 * (N-1) x N Jacobian:
 *
 *   G(u) + beta b = 0,  g_1(u) = 0,  g_2(u) = 0        (N + 1 equations in u, beta)
 *
 * where g = (g_1, g_2) solves the bordered system
 *
 *   [DG(u)  b] [V]   [0   ]
 *   [C^T    0] [g] = [I_2 ],   V = (v_1, v_2) (N x 2),
 *
 * and vanishes exactly where DG has a two-dimensional kernel (rank N - 2). The borders are fixed
 * at the start from the SVD of w_0 DG W^-1 at the trial: b is the left singular vector of the
 * smallest singular value (approximately spanning the complement of the range of DG at the
 * branch point), C = W (z_{N-1}, z_N) the right singular vectors of the two smallest (the
 * kernel plane: the branch tangent and the new branch's direction). The derivatives of g come
 * from the adjoint: with [w; h] solving [DG b; C^T 0]^T [w; h] = e_{N+1},
 *
 *   dg_k/du_i = -w^T (d DG / du_i) v_k = -w^T D^2G[v_k, e_i]
 *            ~= -w^T (DG(u + e v_k) - DG(u)) e_i / e,    e |W v_k| = 1e-6,
 *
 * i.e. one more variational flow per k (the second derivatives in the direction v_k for all
 * columns at once; the phase row is linear and drops out). The Newton matrix is
 *
 *   [DG       b]
 *   [dg_1/du  0]
 *   [dg_2/du  0]
 *
 * nonsingular at a nondegenerate branch point (beta unfolds it). At the solution beta is the
 * size of the numerical symmetry breaking of the integration (w_0 |beta| ~ 1e-13 on the Lee
 * airfoil cases): the point is accepted when w_0 |beta| <= 10 newton_tol, the corrections have
 * fallen below newton_tol, and its arclength lr . (u - u_P) lies inside the step (0, s_Q);
 * otherwise the located trial is kept, as before. The point's tangent is the last trial's
 * projected (in the scaled norm) on the kernel plane span(v_1, v_2). Cost: three variational
 * flows per iteration (2-3 iterations), once per branch point. */

/* The bordered system of bp_refine at J: M = [DG b; C^T 0] factored; V (L x 2) solves
 * M [V; g] = [0; I_2] (g in V[N], V[N + L]), wv solves M^T [w; h] = e_L; K (may be NULL) gets
 * [DG b] in its first N - 1 rows. */
static wg_status bp_bordered(shoot *sh, const double *J, const double *bb, const double *C,
                             double *M, double *K, lapack_int *ipiv, double *V, double *wv,
                             wg_err *err) {
  int n = sh->nx, N = sh->N, nm = sh->nm, L = N + 1, R = N - 1;
  memset(M, 0, (size_t)L * L * sizeof(double));
  for (int j = 0; j < N; j++) {
    for (int i = 0; i < nm; i++) M[i + (size_t)L * j] = J[i + (size_t)nm * j];
    M[nm + (size_t)L * j] = j < n ? sh->ph[j] : 0.0;
  }
  for (int i = 0; i < R; i++) M[i + (size_t)L * N] = bb[i];
  if (K) memcpy(K, M, (size_t)L * L * sizeof(double));
  for (int j = 0; j < N; j++) M[R + (size_t)L * j] = C[j], M[R + 1 + (size_t)L * j] = C[j + N];
  lapack_int info = LAPACKE_dgetrf_work(COL, L, L, M, L, ipiv);
  if (info != 0)
    return wg_err_set(err, WG_ESINGULAR,
                      "shooting: the bordered branch-point matrix is singular (info %d)",
                      (int)info);
  memset(V, 0, (size_t)2 * L * sizeof(double));
  V[R] = 1.0, V[R + 1 + (size_t)L] = 1.0;
  LAPACKE_dgetrs_work(COL, 'N', L, 2, M, L, ipiv, V, L);
  memset(wv, 0, (size_t)L * sizeof(double));
  wv[N] = 1.0;
  LAPACKE_dgetrs_work(COL, 'T', L, 1, M, L, ipiv, wv, L);
  return WG_OK;
}

/* Newton on the branch-point system above from the located trial q (in place; on failure q->u
 * is restored and the status returned). P is the step's start, sQ the step's arclength; beta_out
 * and g_out get w_0 |beta| and max |g_k| at the point. */
static wg_status bp_refine(shoot *sh, const pt *P, double sQ, pt *q, double *beta_out,
                           double *g_out, wg_err *err) {
  int n = sh->nx, N = sh->N, nm = sh->nm, m = sh->m, L = N + 1, R = N - 1;
  const wg_cont_opts *o = &sh->o;
  wg_status st = WG_OK;
  size_t nd = (size_t)N + (size_t)R * N + (size_t)R * R + (size_t)N * N + 2 * (size_t)N +
              (size_t)R + 2 * (size_t)N + 2 * (size_t)L * L + 3 * (size_t)L +
              (size_t)nm * N + (size_t)N + (size_t)L + (size_t)R + (size_t)nm;
  double *wk = calloc(nd, sizeof(double));
  lapack_int *ipiv = calloc((size_t)L, sizeof(lapack_int));
  if (!wk || !ipiv) {
    free(wk), free(ipiv);
    return wg_err_set(err, WG_ENOMEM, "shooting: out of memory for the branch-point system");
  }
  double *u0 = wk, *Ds = u0 + N, *U = Ds + (size_t)R * N, *VT = U + (size_t)R * R;
  double *sv = VT + (size_t)N * N, *sup = sv + N, *bb = sup + N, *C = bb + R;
  double *M = C + 2 * (size_t)N, *K = M + (size_t)L * L, *V = K + (size_t)L * L;
  double *wv = V + 2 * (size_t)L, *J1 = wv + L, *ue = J1 + (size_t)nm * N, *rhs = ue + N;
  double *G = rhs + L, *xe = G + R;
  memcpy(u0, q->u, (size_t)N * sizeof(double));
  double w0 = sh->w[0];
  for (int j = 0; j < N; j++) {
    for (int i = 0; i < nm; i++) Ds[i + (size_t)R * j] = w0 * q->J[i + (size_t)nm * j] / sh->w[j];
    Ds[nm + (size_t)R * j] = (j < n ? w0 * sh->ph[j] : 0.0) / sh->w[j];
  }
  lapack_int info = LAPACKE_dgesvd(COL, 'A', 'A', R, N, Ds, R, sv, U, R, VT, N, sup);
  if (info != 0) {
    st = wg_err_set(err, WG_ELAPACK, "shooting: dgesvd failed (info %d)", (int)info);
    goto done;
  }
  for (int i = 0; i < R; i++) bb[i] = U[i + (size_t)R * (R - 1)];
  for (int k = 0; k < 2; k++)
    for (int j = 0; j < N; j++) C[j + (size_t)N * k] = VT[(N - 2 + k) + (size_t)N * j] * sh->w[j];
  double beta = 0, nrm = 0, gmax;
  int conv = 0, it;
  for (it = 1; it <= o->max_newton && !conv; it++) {
    if ((st = wg_sh_flow(sh, q->u, FLOW_VAR_S, NULL, sh->xT, q->J, err)) != WG_OK) goto done;
    for (int j = 0; j < m; j++) {
      const double *xn = q->u + (size_t)((j + 1) % m) * n;
      for (int i = 0; i < n; i++) G[(size_t)j * n + i] = sh->xT[(size_t)j * n + i] - xn[i];
    }
    G[nm] = -sh->ph_ref;
    for (int i = 0; i < n; i++) G[nm] += sh->ph[i] * q->u[i];
    /* M = [DG b; C^T 0] into V, g, w; K = [DG b; dg/du 0] (its last two rows below) */
    if ((st = bp_bordered(sh, q->J, bb, C, M, K, ipiv, V, wv, err)) != WG_OK) goto done;
    for (int k = 0; k < 2; k++) {
      const double *Vk = V + (size_t)L * k;
      double e = 1e-6 / fmax(wg_sh_wnorm(sh, Vk), 1e-300);
      for (int i = 0; i < N; i++) ue[i] = q->u[i] + e * Vk[i];
      if ((st = wg_sh_flow(sh, ue, FLOW_VAR_S, NULL, xe, J1, err)) != WG_OK) goto done;
      for (int j = 0; j < N; j++) {
        double d = 0;
        for (int i = 0; i < nm; i++)
          d += wv[i] * (J1[i + (size_t)nm * j] - q->J[i + (size_t)nm * j]);
        K[R + k + (size_t)L * j] = -d / e;
      }
      rhs[R + k] = -Vk[N];
    }
    for (int i = 0; i < R; i++) rhs[i] = -(G[i] + beta * bb[i]);
    info = LAPACKE_dgesv_work(COL, L, 1, K, L, ipiv, rhs, L);
    if (info != 0) {
      st = wg_err_set(err, WG_ESINGULAR, "shooting: the branch-point system is singular");
      goto done;
    }
    nrm = wg_sh_wnorm(sh, rhs);
    if (!isfinite(nrm) || nrm > 0.5) {
      st = wg_err_set(err, WG_ENOCONV, "shooting: the branch-point Newton diverges (%.3g)", nrm);
      goto done;
    }
    for (int i = 0; i < N; i++) q->u[i] += rhs[i];
    beta += rhs[N];
    sh->newton_its++;
    conv = nrm <= o->newton_tol;
  }
  double s = 0;
  for (int i = 0; i < N; i++) s += sh->lr[i] * (q->u[i] - P->u[i]);
  if (!conv || !(w0 * fabs(beta) <= 10 * o->newton_tol) || !(s > 0 && s < sQ)) {
    st = wg_err_set(err, WG_ENOCONV,
                    "shooting: no branch point (converged %d, |beta| %.3g, s %.3g of %.3g)", conv,
                    w0 * fabs(beta), s, sQ);
    goto done;
  }
  /* the point: its Jacobian, extremes, multipliers; the tangent projected on span(v_1, v_2)
   * (V from the last iteration) */
  if ((st = wg_sh_flow(sh, q->u, FLOW_VAR_S, NULL, sh->xT, q->J, err)) != WG_OK) goto done;
  if ((st = bp_bordered(sh, q->J, bb, C, M, NULL, ipiv, V, wv, err)) != WG_OK) goto done;
  gmax = fmax(fabs(V[N]), fabs(V[N + (size_t)L]));
  if ((st = wg_sh_finish_point(sh, q, err)) != WG_OK) goto done;
  {
    double a11 = 0, a12 = 0, a22 = 0, r1 = 0, r2 = 0;
    for (int i = 0; i < N; i++) {
      double w2 = sh->w[i] * sh->w[i], v1 = V[i], v2 = V[i + (size_t)L];
      a11 += w2 * v1 * v1, a12 += w2 * v1 * v2, a22 += w2 * v2 * v2;
      r1 += w2 * v1 * q->tz[i], r2 += w2 * v2 * q->tz[i];
    }
    double det = a11 * a22 - a12 * a12;
    if (det > 0) {
      double c1 = (a22 * r1 - a12 * r2) / det, c2 = (a11 * r2 - a12 * r1) / det;
      for (int i = 0; i < N; i++) ue[i] = c1 * V[i] + c2 * V[i + (size_t)L];
      double a = wg_sh_wnorm(sh, ue);
      if (a > 0 && isfinite(a)) {
        for (int i = 0; i < N; i++) q->tz[i] = ue[i] / a;
        q->tp = q->tz[N - 1];
      }
    }
  }
  q->ds = s;
  q->iters = it - 1;
  *beta_out = w0 * fabs(beta);
  *g_out = gmax;
done:
  if (st != WG_OK) memcpy(q->u, u0, (size_t)N * sizeof(double));
  free(wk), free(ipiv);
  return st;
}

static int sgn_change(double a, double b) {
  return isfinite(a) && isfinite(b) && ((a > 0 && b < 0) || (a < 0 && b > 0));
}

typedef struct found {
  double s;
  int lab;
} found;

/* Finds and inserts the special points between P (already in the branch) and Q (not yet);
 * EP handled by the caller. k0 is the index where Q will go. */
wg_status wg_sh_specials(shoot *sh, wg_branch *b, step_ctx *c, int *ns_on_q, wg_err *err) {
  pt *P = &sh->P, *Q = &sh->Q;
  const wg_cont_opts *o = &sh->o;
  int N = sh->N;
  long k0 = b->n;
  found fl[64];
  int nf = 0;
  double sQ = Q->ds;
  for (int type = T_LP; type <= T_UZ; type++) {
    int nt = type == T_UZ ? o->nuz : 1;
    for (int j = 0; j < nt; j++) {
      double fa, fb, target = 0;
      wg_label lab;
      if (type == T_UZ) {
        target = o->uz[j];
        fa = P->u[N - 1] - target, fb = Q->u[N - 1] - target, lab = WG_LB_UZ;
        if (fa == 0 || !sgn_change(fa, fb)) continue;
      } else {
        if (!o->detect) continue;
        if (type == T_LP) {
          if (c->natural) continue;
          fa = P->tp, fb = Q->tp, lab = WG_LB_LP;
          if (!sgn_change(fa, fb)) continue;
        } else if (type == T_PD) {
          fa = P->psi_pd, fb = Q->psi_pd, lab = WG_LB_PD;
          if (!sgn_change(fa, fb)) continue;
        } else if (type == T_NS) {
          lab = WG_LB_NS;
          if (P->nout_ns == Q->nout_ns) continue;
          fa = P->psi_ns, fb = Q->psi_ns;
          if (!sgn_change(fa, fb)) { /* not bracketed: mark the new point's side */
            if (nf < 64) fl[nf].s = sQ, fl[nf].lab = -lab, nf++;
            continue;
          }
        } else { /* BP */
          if (c->natural) continue;
          lab = WG_LB_BP;
          fa = c->bp_P, fb = wg_sh_det_norm(sh, Q->J);
          if (!sgn_change(fa, fb)) continue;
          if (sgn_change(P->tp, Q->tp)) continue;
        }
      }
      wg_status st = wg_sh_locate(sh, P, sQ, fa, fb, type, target, c->natural, err);
      if (st == WG_EINTR) return st;
      if (st != WG_OK) continue; /* not located: skip the label */
      if (type == T_BP) { /* the exact branch point from the located trial (kept on failure) */
        double beta = 0, g = 0;
        wg_err e3;
        wg_sh_pt_copy(&sh->Y, &sh->X, sh->nx, sh->nm);
        st = bp_refine(sh, P, sQ, &sh->Y, &beta, &g, &e3);
        if (st == WG_EINTR) {
          if (err) *err = e3;
          return st;
        }
        if (st == WG_OK) wg_sh_pt_copy(&sh->X, &sh->Y, sh->nx, sh->nm);
      }
      double s = sh->X.ds;
      int pos = 0;
      for (int i = 0; i < nf; i++)
        if (fl[i].lab > 0 && fl[i].s < s) pos++;
      if (wg_sh_push_pt(sh, b, k0 + pos, &sh->X, lab, err) < 0) return err ? err->status : WG_ENOMEM;
      if (nf < 64) fl[nf].s = s, fl[nf].lab = lab, nf++;
    }
  }
  /* an NS whose test function does not bracket (a pair formed on the real axis in between):
   * the label goes on Q itself */
  *ns_on_q = 0;
  for (int i = 0; i < nf; i++)
    if (fl[i].lab < 0) *ns_on_q = 1;
  return WG_OK;
}

/* ---- branch switching at BP and PD points ---------------------------------------------------
 *
 * At a branch point the kernel of the shooting Jacobian with its phase row, DF = [Phi - I,
 * f(x0), S; ph^T 0 0] ((nx + 1) x (nx + 2)), is two-dimensional: the old branch's tangent t1 and
 * the new branch's t2. Both are taken from the SVD of DF W^-1 (W the weights of the scaled
 * norm): the two right singular vectors of the smallest singular values span the kernel; t1 is
 * the secant of the old branch through the neighbouring points (projected on that plane) and t2
 * the unit vector of the plane orthogonal to it (AUTO's choice; exact for a symmetric pitchfork,
 * whose new branch leaves perpendicularly). At a period doubling the same is done for the
 * doubled period: the orbit traversed twice solves the shooting equations over 2T, and the
 * kernel over 2T holds the old branch's tangent (dx0, 2 dT, dp) and (v, 0, 0), v the
 * eigenvector of the monodromy for -1 (plus a shift along f). The first point of the new branch
 * solves the shooting equations with the phase row and the row t2^T W^2 (u - u_B) = ds, from
 * the predictor u_B + ds t2 (o->dir = -1: -ds, the other half-branch). */
wg_status wg_cont_lco_switch(wg_system *s, const wg_branch *br, long k, const wg_cont_opts *o,
                             wg_branch **out, wg_err *err) {
  if (!out) return wg_err_set(err, WG_EARG, "cont: no output branch pointer");
  *out = NULL;
  wg_status st = wg_sh_check_opts(s, o, err);
  if (st != WG_OK) return st;
  if ((st = wg_sh_no_segment_starts(o, "wg_cont_lco_switch", err)) != WG_OK) return st;
  if (!br || br->kind != WG_BRANCH_LCO)
    return wg_err_set(err, WG_EARG, "cont: switching needs a branch of limit cycles");
  if (br->nx != s->nx)
    return wg_err_set(err, WG_EDIM, "cont: the branch has %d states, the system %d", br->nx,
                      s->nx);
  if (k < 0 || k >= br->n)
    return wg_err_set(err, WG_EARG, "cont: point %ld is not on the branch (0 .. %ld)", k,
                      br->n - 1);
  if (strcmp(br->param, s->pname[o->ip]) != 0)
    return wg_err_set(err, WG_EARG, "cont: the branch is in %s, the options' parameter is %s",
                      br->param, s->pname[o->ip]);
  int n = s->nx, N = n + 2;
  if (!(br->T[k] > 0) || br->label[k] == WG_LB_HB)
    return wg_err_set(err, WG_EARG, "cont: point %ld is not a cycle", k);
  /* BP or PD: the label, else the nontrivial real multiplier nearest +-1 */
  int pd = br->label[k] == WG_LB_PD;
  if (br->label[k] != WG_LB_PD && br->label[k] != WG_LB_BP) {
    const double complex *mu = br->mu + (size_t)k * n;
    double dm = INFINITY, dp = INFINITY;
    int it = 0;
    for (int i = 1; i < n; i++)
      if (cabs(mu[i] - 1.0) < cabs(mu[it] - 1.0)) it = i;
    for (int i = 0; i < n; i++) {
      if (fabs(cimag(mu[i])) > 1e-8) continue;
      dm = fmin(dm, fabs(creal(mu[i]) + 1));
      if (i != it) dp = fmin(dp, fabs(creal(mu[i]) - 1));
    }
    if (!(fmin(dm, dp) < 0.1))
      return wg_err_set(err, WG_EARG,
                        "cont: point %ld has no real multiplier near +1 or -1 (label '%s'): "
                        "not a branch point or period doubling",
                        k, wg_label_name((wg_label)br->label[k]));
    pd = dm < dp;
  }
  double p0 = s->p[o->ip];
  shoot *sh = wg_sh_shoot_new(s, o, err);
  if (!sh) return err ? err->status : WG_ENOMEM;
  N = sh->N;
  int nm = sh->nm, iT = sh->iT, iP = sh->iP;
  long nfev0 = s->nfev;
  wg_branch *b = wg_branch_new(WG_BRANCH_LCO, n, s->pname[o->ip], err);
  double *M = calloc((size_t)(nm + 1) * N, sizeof(double));
  double *sv = calloc((size_t)N, sizeof(double));
  double *VT = calloc((size_t)N * N, sizeof(double)), *sup = calloc((size_t)N, sizeof(double));
  double *t1 = calloc((size_t)N, sizeof(double)), *t2 = calloc((size_t)N, sizeof(double));
  double *ua = calloc((size_t)N, sizeof(double)), *ub = calloc((size_t)N, sizeof(double));
  if (!b || !M || !sv || !VT || !sup || !t1 || !t2 || !ua || !ub) {
    if (b) wg_err_set(err, WG_ENOMEM, "cont: out of memory for branch switching");
    st = err ? err->status : WG_ENOMEM;
    goto done;
  }
  pt *B = &sh->X, *q = &sh->P;
  double fac = pd ? 2.0 : 1.0;
  /* the old branch's secant through the neighbours (multiple shooting: each neighbour's
   * segment starts by integration from its x_0, over the doubled period for a PD) */
  {
    long ka = k > 0 ? k - 1 : k, kb = k + 1 < br->n ? k + 1 : k;
    if (ka == kb) {
      st = wg_err_set(err, WG_EARG, "cont: a branch of one point has no direction");
      goto done;
    }
    memcpy(ua, br->x + (size_t)ka * n, (size_t)n * sizeof(double));
    memcpy(ub, br->x + (size_t)kb * n, (size_t)n * sizeof(double));
    ua[iT] = fac * br->T[ka], ua[iP] = br->p[ka];
    ub[iT] = fac * br->T[kb], ub[iP] = br->p[kb];
    if ((st = wg_sh_init_segments(sh, ua, err)) != WG_OK) goto done;
    if ((st = wg_sh_init_segments(sh, ub, err)) != WG_OK) goto done;
    for (int i = 0; i < N; i++) t1[i] = ub[i] - ua[i];
  }
  memcpy(B->u, br->x + (size_t)k * n, (size_t)n * sizeof(double));
  B->u[iT] = fac * br->T[k];
  B->u[iP] = br->p[k];
  if ((st = wg_sh_init_segments(sh, B->u, err)) != WG_OK) goto done;
  /* the Jacobian, extremes and multipliers at the branch point (over 2T for a PD) */
  if ((st = wg_sh_flow(sh, B->u, FLOW_VAR_S, NULL, sh->xT, B->J, err)) != WG_OK) goto done;
  if ((st = wg_sh_finish_point(sh, B, err)) != WG_OK) goto done;
  wg_sh_shift_vec(sh, B);
  wg_sh_set_phase(sh, B->u, sh->fx, B->xmax, B->xmin);
  wg_sh_set_weights(sh, B->u, B->amp);
  /* M = [J; ph 0 0] W^-1 */
  for (int j = 0; j < N; j++) {
    for (int i = 0; i < nm; i++)
      M[i + (size_t)(nm + 1) * j] = B->J[i + (size_t)nm * j] / sh->w[j];
    M[nm + (size_t)(nm + 1) * j] = j < n ? sh->ph[j] / sh->w[j] : 0.0;
  }
  lapack_int info =
      LAPACKE_dgesvd(COL, 'N', 'A', nm + 1, N, M, nm + 1, sv, NULL, 1, VT, N, sup);
  if (info != 0) {
    st = wg_err_set(err, WG_ELAPACK, "cont: dgesvd of the shooting Jacobian failed (info %d)",
                    (int)info);
    goto done;
  }
  {
    /* the kernel plane: rows N-2, N-1 of VT; z1 = W t1 projected on it, z2 orthogonal */
    double a1 = 0, a2 = 0, nz = 0;
    for (int i = 0; i < N; i++) {
      double z = sh->w[i] * t1[i];
      a1 += VT[(N - 2) + (size_t)N * i] * z;
      a2 += VT[(N - 1) + (size_t)N * i] * z;
    }
    nz = sqrt(a1 * a1 + a2 * a2);
    if (!(nz > 0)) a1 = 1, a2 = 0, nz = 1;
    double c1 = -a2 / nz, c2 = a1 / nz, big = 0;
    for (int i = 0; i < N; i++) {
      t2[i] = c1 * VT[(N - 2) + (size_t)N * i] + c2 * VT[(N - 1) + (size_t)N * i];
      /* the sign from the components single shooting has (x_0, T, p) */
      if ((i < n || i >= nm) && fabs(t2[i]) > fabs(big)) big = t2[i];
    }
    double sg = (big < 0 ? -1.0 : 1.0) * o->dir; /* largest scaled component positive */
    for (int i = 0; i < N; i++) t2[i] = sg * t2[i] / sh->w[i];
  }
  /* point 0: the branch point (PD: the doubled orbit) */
  B->ds = 0, B->tp = 0;
  if (wg_sh_push_pt(sh, b, 0, B, pd ? WG_LB_PD : WG_LB_BP, err) < 0) {
    st = err ? err->status : WG_ENOMEM;
    goto done;
  }
  /* the first point of the new branch */
  {
    double ref = 0;
    for (int i = 0; i < N; i++) {
      q->u[i] = B->u[i] + o->ds * t2[i];
      sh->lr[i] = sh->w[i] * sh->w[i] * t2[i];
      ref += sh->lr[i] * q->u[i];
    }
    sh->lr_ref = ref;
    wg_err e2;
    wg_err_clear(&e2);
    if ((st = wg_sh_newton(sh, q, 1, 0, &e2)) != WG_OK) {
      wg_err_set(err, st,
                 "cont: no cycle on the new branch at distance ds = %g from the %s point at "
                 "p = %.10g: %.160s",
                 o->ds, pd ? "PD" : "BP", B->u[N - 1], e2.msg);
      goto done;
    }
    if ((st = wg_sh_finish_point(sh, q, err)) != WG_OK) goto done;
    /* its tangent, along t2: [J; ph; W^2 t2] z = e_N */
    wg_sh_shift_vec(sh, q);
    wg_sh_set_phase(sh, q->u, sh->fx, q->xmax, q->xmin);
    if ((st = wg_sh_tangent(sh, q, 0, 1, err)) != WG_OK) goto done;
    q->ds = o->ds;
    if (wg_sh_push_pt(sh, b, b->n, q, WG_LB_NONE, err) < 0) {
      st = err ? err->status : WG_ENOMEM;
      goto done;
    }
  }
  wg_sh_run(sh, b, err);
  wg_sh_fill_stats(sh, b, nfev0);
  *out = b;
  b = NULL;
  st = WG_OK;
done:
  if (st != WG_OK) wg_sh_set_p(sh, p0, NULL);
  wg_sh_shoot_free(sh);
  wg_branch_free(b);
  free(M), free(sv), free(VT), free(sup), free(t1), free(t2), free(ua), free(ub);
  return st;
}

