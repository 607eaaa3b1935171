/* The derivative family of the core: every finite-difference Jacobian in Wagner's core is one
 * of these (the system's own fallback wg_system_jac_fd, the Hopf location and first Lyapunov
 * coefficient of engine/cont/equil.c, the normal forms of engine/nform), and the eigenvectors
 * those share. None of the derivatives allocates: wg_deriv_jac_fd and wg_deriv_jac_fd4 use
 * the system's scratch (s->work, sized at creation); the directional and parameter
 * derivatives use s->dwork (nx^2 + nx doubles), which wg_deriv_reserve allocates once, on
 * their first call, and wg_system_free frees (a system that is never differentiated twice
 * never pays for it).
 *
 * Forward differences (wg_deriv_jac_fd, the Newton fallback): J e_j = (f(x + h e_j) - f(x)) / h
 * with h = sqrt(eps) max(|x_j|, 1) (the step actually taken: (x_j + h) - x_j), good to
 * sqrt(eps) relative, one f per column.
 *
 * Jacobians. wg_deriv_jac is the analytic Jacobian when the system has one, else fourth-order
 * central differences of f (wg_deriv_jac_fd4),
 *     J e_j = [8 (f(x + h e_j) - f(x - h e_j)) - (f(x + 2h e_j) - f(x - 2h e_j))] / 12h,
 *     h = eps^(1/5) max(1, |x_j|)
 * (truncation h^4 f^(5) / 30, rounding ~ eps |f| / h: both ~ eps^(4/5) ~ 3e-13 relative), so
 * that differences of J remain accurate for systems given by f alone (the forward differences
 * of wg_system_jac_fd, good to sqrt(eps), would make the second derivatives useless).
 *
 * Directional derivatives of J along v, fourth-order central stencils (exact for a cubic f,
 * whose J is quadratic: the stencils are exact for polynomials of degree 4 (first) and 5
 * (second derivative)):
 *     D_v J   = [8 (J(x + h v) - J(x - h v)) - (J(x + 2h v) - J(x - 2h v))] / 12h,
 *               h = s eps^(1/5) (1 + |x|_inf) / |v|_inf
 *     D_v^2 J = [-J(x + 2k v) + 16 J(x + k v) - 30 J(x) + 16 J(x - k v) - J(x - 2k v)] / 12k^2,
 *               k = s eps^(1/6) (1 + |x|_inf) / |v|_inf
 * (the exponents balance truncation h^4 against rounding eps / h and eps / k^2); s scales both
 * steps (1 normally, 2 for the error estimate of wg_deriv_hopf_coef).
 *
 * With these, for q = a + i b and the symmetric multilinear forms B, C of the Taylor expansion
 * of f at x:  B(u, w) = (D_u J) w, so B(q, y) = (D_a J + i D_b J) y, B(conj q, y) =
 * (D_a J - i D_b J) y, B(q, conj q) = (D_a J) a + (D_b J) b, B(q, q) = (D_a J) a - (D_b J) b +
 * i ((D_a J) b + (D_b J) a); and C(u, u, w) = (D_u^2 J) w, so by trilinearity and symmetry
 *     C(q, q, conj q) = C(a,a,a) + C(a,b,b) + i (C(a,a,b) + C(b,b,b)) = (D_a^2 J + D_b^2 J) q:
 * two second directional derivatives, no mixed one.
 */
#ifndef WAGNER_DERIV_H
#define WAGNER_DERIV_H

#include <complex.h>

#include "wagner/system.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Allocates s->dwork (nx^2 + nx doubles) unless it exists; the directional and parameter
 * derivatives call it, so after their first call nothing is allocated. */
wg_status wg_deriv_reserve(wg_system *s, wg_err *err);
/* J = df/dx at (t, x) by forward differences (see above); f0 = f(t, x) when the caller has it
 * (NULL: evaluated). Uses s->work; allocates nothing. */
wg_status wg_deriv_jac_fd(wg_system *s, double t, const double *x, const double *f0, double *J,
                          wg_err *err);
/* J = df/dx at (t, x) by fourth-order central differences (see above). Uses s->work;
 * allocates nothing. Counts one Jacobian (s->njev). */
wg_status wg_deriv_jac_fd4(wg_system *s, double t, const double *x, double *J, wg_err *err);
/* J = df/dx at (t = 0, x): analytic or fourth-order central differences (see above). */
wg_status wg_deriv_jac(wg_system *s, const double *x, double *J, wg_err *err);
/* D = D_v J (n x n), fourth order, step scale sc. */
wg_status wg_deriv_dirjac(wg_system *s, const double *x, const double *v, double sc, double *D,
                          wg_err *err);
/* D = D_v^2 J (n x n), fourth order, step scale sc; J0 = J(x) (given, not recomputed). */
wg_status wg_deriv_dir2jac(wg_system *s, const double *x, const double *v, const double *J0,
                           double sc, double *D, wg_err *err);
/* Jp = dJ/dp_ip at fixed x, fourth-order central differences in p with h = eps^(1/5)
 * max(1, |p|) (param_changed is called at each value; p is restored). */
wg_status wg_deriv_jac_p(wg_system *s, int ip, const double *x, double *Jp, wg_err *err);

/* Eigenvalues wr + i wi, right vectors VR and (VL != NULL) left vectors VL of the n x n J
 * (LAPACK dgeev: for a complex pair j, j + 1 the vectors are columns j +- i column j + 1;
 * u^H J = lambda u^H for the left ones). Allocates its own workspace. */
wg_status wg_deriv_eig(int n, const double *J, double *wr, double *wi, double *VR, double *VL,
                       wg_err *err);
/* The index j (wi[j] > 0) of the eigenvalue nearest i omega (omega > 0) or the one with the
 * largest real part (omega <= 0); -1 if there is no complex pair. */
int wg_deriv_pick_pair(int n, const double *wr, const double *wi, double omega);
/* v = vr + i vi scaled to |v| = 1 and rotated by e^{i theta} to vr . vi = 0, |vr| >= |vi|. */
void wg_deriv_normalise_pair(int n, double *vr, double *vi);
/* The critical vectors of the complex pair j of a wg_deriv_eig result: q from VR normalised as
 * wg_deriv_normalise_pair (with qref != NULL, its sign chosen so that Re <qref, q> >= 0), and p
 * from VL (dgeev's u^H A = lambda u^H gives A^T u = conj(lambda) u) scaled to <p, q> =
 * conj(p).q = 1. a, b: n doubles of scratch. WG_ESINGULAR "<who>: <p, q> = 0 ..." for a
 * defective eigenvalue. */
wg_status wg_deriv_critical_vectors(int n, const double *VR, const double *VL, int j,
                                    const double complex *qref, double *a, double *b,
                                    double complex *q, double complex *p, const char *who,
                                    wg_err *err);

/* The cubic normal-form coefficient at a Hopf point (Kuznetsov's projection method, see
 * engine/nform/nform.c and docs/methods/normal-forms.md): with A = J(x), A q = i omega q,
 * |q| = 1 (q rotated as wg_deriv_normalise_pair), A^T p = -i omega p, <p, q> = conj(p) . q = 1,
 *     h11 = -A^-1 B(q, conj q),  h20 = (2 i omega - A)^-1 B(q, q),
 *     c1 = (1/2) <p, C(q, q, conj q) + B(conj q, h20) + 2 B(q, h11)>,
 * the coefficient of w' = lambda w + c1 w |w|^2 on the center manifold x = x_E + w q +
 * conj(w q) + O(|w|^2); Kuznetsov's l1 = Re c1 / omega. The derivatives are computed twice,
 * with step scales 1 and 2, and c1 (each of its terms) is the Richardson extrapolation
 * (16 c1(1) - c1(2)) / 15, which cancels the O(h^4) truncation of both stencils; c1_err =
 * |c1(1) - c1(2)| is a conservative bound on its error (about 15 times the truncation error of
 * c1(1) itself; for a polynomial f of degree <= 3 the stencils are exact and it is rounding
 * alone). h11, h20, Da, Db are those of scale 1. */
typedef struct wg_deriv_hopf {
  int n;
  double omega;              /* Im of the critical eigenvalue of A (> 0) */
  double complex lambda;     /* the critical eigenvalue of A */
  double complex *q, *p;     /* n each */
  double complex *h20;       /* n */
  double *h11;               /* n */
  double complex c1;
  double c1_err;
  double complex term[3];    /* (1/2) <p, C(q,q,qb)>, (1/2) <p, B(qb, h20)>, <p, B(q, h11)> */
  double *A, *Da, *Db;       /* n x n: J(x), D_a J, D_b J (scale 1) */
} wg_deriv_hopf;

wg_status wg_deriv_hopf_init(wg_deriv_hopf *c, int n, wg_err *err);
void wg_deriv_hopf_free(wg_deriv_hopf *c);
/* Fills c at the equilibrium x of the system at its current parameters; omega selects the
 * pair (as wg_deriv_pick_pair). WG_EARG when A has no complex pair, WG_ESINGULAR when A or
 * 2 i omega - A is singular or <p, q> = 0. */
wg_status wg_deriv_hopf_coef(wg_system *s, const double *x, double omega, wg_deriv_hopf *c,
                             wg_err *err);

#ifdef __cplusplus
}
#endif
#endif
