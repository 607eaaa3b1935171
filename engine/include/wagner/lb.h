/* The Leishman-Beddoes (LB) dynamic-stall model of a 2-D airfoil section, in the discrete-time
 * (indicial, fixed-step) form of
 *
 *   [LB89] J. G. Leishman, T. S. Beddoes, "A semi-empirical model for dynamic stall",
 *          J. American Helicopter Society 34(3) (1989) 3-17;
 *   [L88]  J. G. Leishman, "Validation of approximate indicial aerodynamic functions for
 *          two-dimensional subsonic flow", J. Aircraft 25(10) (1988) 914-922;
 *   [B84]  T. S. Beddoes, "Practical computation of unsteady lift", Vertica 8(1) (1984) 55-71.
 *
 * Four modules, equations as implemented in docs/methods/dynamic-stall.md:
 *   1. attached flow: circulatory indicial response 1 - A1 e^{-b1 beta^2 s} - A2 e^{-b2 beta^2 s}
 *      through the deficiency functions X, Y (mid-point rule), driven by the 3/4-chord incidence
 *      alpha + atan(hdot/V) + q/2; non-circulatory (impulsive) normal force and moment with the
 *      time constants K_alpha T_I, K_q T_I, K_qM T_I (T_I = c/a); the alpha part of the
 *      non-circulatory moment either -C_N^I_alpha / 4 [LB89] or, with cm_nc = 1, [L88]'s own
 *      two-exponential indicial moment with K_alphaM T_I;
 *   2. leading-edge pressure lag T_p giving C'_N; LE separation when |C'_N| > C_N1;
 *   3. trailing-edge separation: Kirchhoff C_N = C_Nalpha (alpha_E - alpha0) ((1 + sqrt f)/2)^2
 *      with the static fit f(alpha; alpha1, S1, S2) evaluated at the lagged incidence
 *      C'_N / C_Nalpha and the boundary-layer lag T_f giving f''; chord force
 *      eta C_Nalpha alpha_E^2 sqrt(f''); moment from the centre of pressure K0 + K1 (1 - f'') +
 *      K2 sin(pi f''^m);
 *   4. vortex lift C_v = C_N^C (1 - ((1 + sqrt f'')/2)^2) accumulated with T_v while the vortex
 *      is over the chord (0 <= tau_v <= T_vl after LE separation), then decaying; vortex moment
 *      from the centre-of-pressure travel cpv (1 - cos(pi tau_v / T_vl)).
 *
 * Units and conventions: time is s = V t / b, semi-chords travelled (LB's S = 2 V t / c), so a
 * step is ds = V dt / b; angles in radians; q = alphadot c / V (LB's nondimensional pitch rate,
 * pitch about the quarter chord); hdot_over_V = hdot / V of the quarter-chord point with the
 * plunge h positive DOWN (Theodorsen's sign), entering as the geometric incidence
 * atan(hdot / V); coefficients per unit span on q_inf c; C_M about the quarter chord, positive
 * nose up; C_C the chord force, positive towards the leading edge; C_L, C_D resolved normal and
 * parallel to the relative wind at incidence alpha + atan(hdot/V).
 *
 * Allocation: none. The state is a plain struct; a step costs a few exponentials.
 */
#ifndef WAGNER_LB_H
#define WAGNER_LB_H

#include "wagner/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Model constants. Angles in radians, time constants in semi-chords. */
typedef struct wg_lb_params {
  double mach;              /* free-stream Mach number, 0 <= M < 1 */
  double cn_alpha;          /* normal-force curve slope C_Nalpha, per rad (compressible) */
  double alpha0;            /* zero-lift angle, rad */
  double cd0, cm0;          /* drag at zero lift; moment about c/4 at zero lift */
  double A1, b1, A2, b2;    /* circulatory indicial function (b in beta^2 s) */
  double b5;                /* lag of the circulatory pitch-rate moment [L88] (A5 = 1) */
  double alpha1, S1, S2;    /* static separation-point fit: f(alpha1) = 0.7; rad */
  double K0, K1, K2, m;     /* centre-of-pressure fit */
  double Tp, Tf, Tv, Tvl;   /* LE pressure, boundary layer, vortex decay, vortex transit */
  double CN1;               /* critical C'_N (LE separation criterion) */
  double eta;               /* chord-force (suction) recovery factor */
  double Df;                /* chord-force loss exponent during LE separation (0: none) */
  double cpv;               /* vortex centre-of-pressure travel: x_cp = cpv (1 - cos) */
  double tf_sep;            /* T_f multiplier while separating with the LE separated */
  double tf_reatt;          /* T_f multiplier while reattaching below C_N1 */
  double tv_post;           /* T_v multiplier once the vortex has passed the trailing edge */
  double cm_nc;             /* non-circulatory alpha-moment form: 0 = [LB89] C_M^I_alpha =
                               -C_N^I_alpha / 4 (default); 1 = [L88]'s own two-term indicial
                               response -(1/M)(A3 e^{-t/(b3 K_alphaM T_I)} + A4 e^{-t/(b4 K_alphaM
                               T_I)}), A3 = 1.5, A4 = -0.5, b3 = 0.25, b4 = 0.1 */
} wg_lb_params;

/* The published NACA 0012 set of [LB89] Table 1 at the table's Mach numbers 0.3, 0.4, 0.5,
 * 0.6, 0.7, 0.75, 0.8 (linear interpolation in between, which is ours, not published), with
 * the indicial constants of [L88] and the model-structure constants listed in
 * docs/methods/dynamic-stall.md. WG_EARG outside [0.3, 0.8]. */
wg_status wg_lb_params_naca0012(double mach, wg_lb_params *p, wg_err *err);

/* WG_EARG (message naming the field and its value) unless every constant is finite and in
 * range: 0 <= M < 1, C_Nalpha > 0, b1, b2, b5 > 0, 0 <= A1, A2, A1 + A2 <= 1, alpha1, S1, S2
 * > 0, m > 0, T's > 0, C_N1 > 0, 0 <= eta <= 1, Df >= 0, cpv >= 0, multipliers > 0, cm_nc 0
 * or 1. */
wg_status wg_lb_check(const wg_lb_params *p, wg_err *err);

/* Outputs of one step (or of the static curves). */
typedef struct wg_lb_out {
  double cn, cc, cl, cd, cm; /* totals */
  double alpha;              /* geometric pitch angle alpha of the step, rad */
  double alpha_eff;          /* alpha + atan(hdot/V), rad */
  double alpha_e;            /* effective (lagged) 3/4-chord incidence alpha_E, rad */
  double cn_c;               /* circulatory attached-flow normal force C_N^C */
  double cn_i;               /* non-circulatory normal force C_N^I */
  double cn_f;               /* C_N^C ((1 + sqrt f'')/2)^2 + C_N^I */
  double cn_v;               /* vortex lift C_N^v */
  double cn_prime;           /* C'_N, the lagged potential normal force */
  double f1, f2;             /* f' (static fit at the lagged incidence) and f'' (lagged) */
  double tau_v;              /* vortex time since LE separation onset, semi-chords; -1: none */
  int le_sep;                /* 1 while |C'_N| > C_N1 */
} wg_lb_out;

/* The model's state: plain data, no pointers; wg_lb_reset initialises it. */
typedef struct wg_lb_state {
  int ready;                     /* 1 after wg_lb_reset */
  int le_sep;                    /* |C'_N| > C_N1 at the last step */
  double ac, ap, q;              /* 3/4-chord incidence, alpha + atan(hdot/V), q at last step */
  double dap, dq;                /* d(alpha + atan(hdot/V))/ds and dq/ds at the last step */
  double X, Y;                   /* circulatory deficiency functions */
  double Da, Dq, DqM, Kq3;       /* non-circulatory deficiencies; circulatory q-moment lag */
  double DaM3, DaM4;             /* [L88] alpha-moment deficiencies (cm_nc = 1 only) */
  double cnp, Dp;                /* potential C_N at the last step; its LE-pressure deficiency */
  double f1, Df, f2;             /* f', its deficiency, f'' */
  double cv, cnv;                /* vortex-lift feed C_v and vortex lift C_N^v */
  double tau;                    /* vortex time, -1 when no vortex has been shed */
  double s;                      /* semi-chords travelled since the reset */
} wg_lb_state;

/* Starts st in the steady (static) state at pitch alpha0 with a constant plunge velocity
 * hdot_over_V0 (0 for none) and no pitch rate. WG_EARG for bad params or non-finite input. */
wg_status wg_lb_reset(const wg_lb_params *p, wg_lb_state *st, double alpha0, double hdot_over_V0,
                      wg_err *err);

/* Advances st by ds > 0 semi-chords to the inputs (alpha, q, hdot_over_V) at the end of the
 * step and writes the loads there into out (NULL allowed). WG_EARG (st untouched) for ds <= 0,
 * non-finite inputs or a state that was never reset. The params must be the ones given to
 * wg_lb_reset and already checked (this hot path does not re-check them). */
wg_status wg_lb_step(const wg_lb_params *p, wg_lb_state *st, double ds, double alpha, double q,
                     double hdot_over_V, wg_lb_out *out, wg_err *err);

/* The static (steady) loads the constants imply at incidence alpha (the steady state of
 * wg_lb_step): C_N = C_Nalpha (alpha - alpha0) ((1 + sqrt f)/2)^2, f = f(alpha - alpha0), no
 * vortex lift. out->f1 = out->f2 = f. */
wg_status wg_lb_static(const wg_lb_params *p, double alpha, wg_lb_out *out, wg_err *err);

/* The static separation-point fit f(a) of [LB89] at a = alpha - alpha0 (even in a). */
double wg_lb_fsep(const wg_lb_params *p, double a);

/* Forced motion, s in semi-chords: alpha(s) = alpha_mean + alpha_amp sin(k s),
 * h(s)/b = h_amp sin(k s + phase) (h positive down), k = omega b / V the reduced frequency. */
typedef struct wg_lb_motion {
  double alpha_mean, alpha_amp; /* rad */
  double k;                     /* > 0 */
  double h_amp;                 /* plunge amplitude in semi-chords (0 for pitch only) */
  double phase;                 /* plunge phase lead over pitch, rad */
} wg_lb_motion;

/* Runs ncycles >= 1 cycles of the motion at nsteps >= 8 steps per cycle (ds = 2 pi / (k
 * nsteps)) from the static state at the starting incidence and writes the last cycle into out
 * (nsteps + 1 entries, phase k s = 0, 2 pi / nsteps, ..., 2 pi of that cycle). Exact q and
 * hdot/V of the motion are used. Allocates nothing. */
wg_status wg_lb_forced(const wg_lb_params *p, const wg_lb_motion *mo, int ncycles, int nsteps,
                       wg_lb_out *out, wg_err *err);

/* What a forced cycle (out, nsteps + 1 entries from wg_lb_forced) says: the entries of the
 * largest C_N and the smallest C_M, whether the leading edge separated anywhere, and the
 * pitch damping -(closed integral of C_M dalpha) by the trapezoidal rule (> 0: the air takes
 * energy from the motion: the cycle damping of docs/methods/dynamic-stall.md). */
typedef struct wg_lb_loop {
  int imax_cn, imin_cm;
  int stalled;
  double damping;
} wg_lb_loop;
void wg_lb_loop_summary(const wg_lb_out *out, int nsteps, wg_lb_loop *sum);

#ifdef __cplusplus
}
#endif
#endif
