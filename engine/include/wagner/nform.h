/* Normal forms (Abdelkefi & Ghommem 2013, Sec. 3; Kuznetsov, Elements of Applied
 * Bifurcation Theory, 3rd ed., Secs. 3.5 and 5.4): the Hopf normal form of any system at a
 * located Hopf point (cont.h: wg_hopf_locate), and the limit cycles it predicts.
 *
 * At the Hopf point (x_E, p_c) with A = df/dx, A q = i omega q, A^T p = -i omega p:
 *
 *   normalisation   |q| = 1 (Euclidean), q rotated so that Re q . Im q = 0 and
 *                   |Re q| >= |Im q| (the convention of wg_hopf's vr, vi), <p, q> = conj(p).q = 1
 *   center manifold x = x_E + w q + conj(w q) + (1/2) h20 w^2 + h11 |w|^2 + (1/2) conj(h20 w^2)
 *                   + O(|w|^3),  h11 = -A^-1 B(q, conj q),  h20 = (2 i omega - A)^-1 B(q, q)
 *   normal form     w' = lambda(p) w + c1 w |w|^2 + O(|w|^5) (+ O(|p - p_c| |w|^3)),
 *                   c1 = (1/2) <p, C(q, q, conj q) + B(conj q, h20) + 2 B(q, h11)>
 *   transversality  lambda(p) = i omega + dlambda (p - p_c) + ..., the critical eigenvalue of
 *                   J(x_E(p), p):  dlambda = <p, (dJ/dp + D_{x_p} J) q> = <p, J_p q + B(q, x_p)>
 *                   with x_p = dx_E/dp = -A^-1 df/dp (the equilibrium's own motion)
 *   Lyapunov        l1 = Re c1 / omega (Kuznetsov's first Lyapunov coefficient, as
 *                   wg_hopf_locate computes it); Re c1 < 0 supercritical, > 0 subcritical
 *   Abdelkefi & Ghommem 2013        N_e (Eq. 16, Y3' = (j omega + K33 dU) Y3 + N_e Y3^2 conj(Y3), X = P Y with
 *                   the eigenvector columns of P of unit norm) = c1; the seed's amplitude
 *                   a = 2 |Y3| (Eq. 17) = 2 r, so Eq. 18's a^2 = -4 mu_r / N_er is 4 r^2
 *
 * Predicted cycle at p (to leading order, on the side where r^2 > 0):
 *     r^2 = -Re(dlambda) (p - p_c) / Re(c1),
 *     omega(p) = omega + (Im dlambda - Re dlambda Im c1 / Re c1) (p - p_c),
 *     x_i(t) = x_E,i + 2 r |q_i| cos(omega(p) t + arg q_i) + O(r^2):
 * per-state amplitude (half peak-to-peak) 2 r |q_i|.
 *
 * Fifth order (docs/methods/normal-forms.md, "Beyond leading order"): the same reduction carried
 * to |w|^5 with the parameter in it, so that the cycle is right to relative O(p - p_c) (the
 * leading order's own error):
 *   x = x_E(p) + [w q(p) + (1/2) h20 w^2 + (1/6) h30 w^3 + (1/2) h21 w^2 conj w + (1/24) h40 w^4
 *       + (1/6) h31 w^3 conj w + conj(...)] + h11 |w|^2 + (1/4) h22 |w|^4 (h11, h22 real),
 *   w' = lambda(p) w + c1(p) w |w|^2 + c2 w |w|^4,   <p, h21> = 0,
 * with lambda(p) = i omega + dlambda dp + (1/2) d2lambda dp^2, c1(p) = c1 + dc1 dp, q(p) = q + dq dp
 * (from the same reduction at p_c +- delta, +- 2 delta: the "frozen" normal form of the system at
 * those parameters, with lambda in the homological operators). The cycle: r^2 = t the root of
 * Re c2 t^2 + Re c1(p) t + Re lambda(p) = 0 that tends to the leading one, omega(p) = Im lambda(p)
 * + Im c1(p) t + Im c2 t^2, the amplitude of each state half the peak-to-peak of the x(theta)
 * above over a period (as wg_cont_lco measures the shooting cycles). The orders 4 and 5 come from
 * f sampled on circles of radius rho5 (in w) around x_E (nform5.h): exact up to rounding for
 * polynomial f of degree <= 3. When they cannot be had (a switching surface crosses the circles,
 * a resonance), has5 = 0 and the fifth-order fields are NaN.
 *
 * Derivatives: B and C by fourth-order central differences of the Jacobian (analytic when the
 * system has one, else fourth-order central differences of f), J_p by fourth-order central
 * differences in p, df/dp from wg_system_dfdp (wagner/deriv.h has the stencils and steps).
 * For a polynomial f (cubic springs, NATA's stall term) the stencils are exact up to rounding.
 * c1_err estimates the difference error of c1 (c1 recomputed with doubled steps). f must be
 * smooth (C^3) around x_E: a switching function that changes sign within the stencils is
 * refused (WG_EUNSUPPORTED).
 */
#ifndef WAGNER_NFORM_H
#define WAGNER_NFORM_H

#include <complex.h>

#include "wagner/cont.h"
#include "wagner/system.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wg_nform_kind {
  WG_NFORM_SUPERCRITICAL = -1, /* Re c1 < 0: stable cycles where the equilibrium is unstable */
  WG_NFORM_DEGENERATE = 0,     /* |Re c1| <= c1_err: the cubic term does not decide */
  WG_NFORM_SUBCRITICAL = 1     /* Re c1 > 0: unstable cycles where the equilibrium is stable */
} wg_nform_kind;

/* "supercritical", "degenerate", "subcritical". */
const char *wg_nform_kind_name(wg_nform_kind k);

typedef struct wg_nform {
  int nx, ip;
  double p_c, omega;          /* the parameter and the frequency at the Hopf point */
  double *x;                  /* x_E (refined by Newton at p_c) */
  double *xp;                 /* dx_E/dp */
  double complex *q, *padj;   /* right and left critical eigenvectors (normalised above) */
  double complex *h20;        /* center-manifold coefficients (above) */
  double *h11;
  double complex dlambda;     /* d lambda / dp at p_c */
  double complex dlambda_J;   /* its part <p, J_p q> at fixed x (dlambda - the shift term) */
  double complex c1;          /* the cubic normal-form coefficient */
  double complex c1_cubic;    /* its part (1/2) <p, C(q,q,conj q)> (the rest: center manifold) */
  double c1_err;              /* an estimate of the difference error of c1 */
  double complex Ne;          /* Abdelkefi & Ghommem's (2013) N_e (= c1, see above) */
  double l1;                  /* Re c1 / omega */
  double re_lambda;           /* Re of the critical eigenvalue at (x_E, p_c): the Hopf residual */
  wg_nform_kind kind;
  /* fifth order (above); all NaN when has5 = 0 */
  int has5;
  double complex c2;          /* the quintic coefficient (with <p, h21> = 0) */
  double c2_err;              /* its estimated sampling error */
  double l2;                  /* Re c2 / omega (Kuznetsov's second Lyapunov coefficient where
                                 l1 = 0; elsewhere it depends on the normalisation above) */
  double complex d2lambda;    /* d^2 lambda / dp^2 at p_c */
  double complex dc1;         /* d c1 / dp at p_c (of the frozen normal form) */
  double complex *dq;         /* d q / dp at p_c (q normalised as above at every p) */
  double complex *h30, *h21, *h40, *h31;
  double *h22;
  double rho5;                /* the sampling radius (in w) of the orders 4 and 5 */
} wg_nform;

wg_nform *wg_nform_new(int nx, wg_err *err);
void wg_nform_free(wg_nform *nf);

/* The normal form of s at the Hopf point h of parameter ip (h from wg_hopf_locate, or filled
 * by hand: h->p, h->omega and h->x are read, x refined by Newton at h->p; the pair nearest
 * i h->omega is taken). The system's parameter ip is restored on return. Errors: WG_EARG (bad
 * arguments, no complex pair), WG_EDIM, WG_ENOCONV (the equilibrium), WG_ESINGULAR (A or
 * 2 i omega - A singular: a zero eigenvalue or a 1:2 resonance), WG_EUNSUPPORTED (a switching
 * surface within the difference stencils). */
wg_status wg_nform_hopf(wg_system *s, int ip, const wg_hopf *h, wg_nform *nf, wg_err *err);

/* The predicted cycle at parameter p: r (the modulus of w), its frequency omega_p and, when
 * amp != NULL, the nx per-state amplitudes 2 r |q_i|. WG_ERANGE when there is no cycle at p
 * (r^2 < 0: the other side of p_c), WG_EARG for a degenerate normal form (Re c1 = 0) or
 * Re dlambda = 0. r = 0 at p = p_c. */
wg_status wg_nform_lco(const wg_nform *nf, double p, double *r, double *omega_p, double *amp,
                       wg_err *err);

/* The predicted cycle at parameter p to fifth order (above): r = |w|, its frequency omega_p and,
 * when amp != NULL, the nx per-state amplitudes (half peak-to-peak of x(theta)). WG_ERANGE when
 * the fifth-order normal form has no cycle at p (the other side of p_c, or beyond its fold),
 * WG_EARG as wg_nform_lco or when has5 = 0. */
wg_status wg_nform_cycle(const wg_nform *nf, double p, double *r, double *omega_p, double *amp,
                         wg_err *err);

/* The same with the normal form taken at p itself (the "frozen" fifth-order normal form of s at
 * p: exact lambda(p), c1(p), c2(p), q(p) and h_jl(p) instead of their expansions about p_c), at
 * the cost of one reduction (about 900 evaluations of f). s must be the system of nf (same
 * states, parameter nf->ip); its parameter is restored. Errors as wg_nform_cycle, and those of
 * the reduction (WG_ENOCONV: the equilibrium at p). */
wg_status wg_nform_cycle_at(wg_system *s, const wg_nform *nf, double p, double *r,
                            double *omega_p, double *amp, wg_err *err);

#ifdef __cplusplus
}
#endif
#endif
