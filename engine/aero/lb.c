/* The Leishman-Beddoes dynamic-stall model (wagner/lb.h). Equations as implemented, with their
 * sources and the choices made where the papers differ: docs/methods/dynamic-stall.md. */
#include "wagner/lb.h"

#include <math.h>
#include <stddef.h>

#define LB_PI 3.14159265358979323846
#define LB_DEG (LB_PI / 180.0)

/* ---- the published NACA 0012 set --------------------------------------------------------- */

/* [LB89] Table 1 (NACA 0012), as transcribed in the public implementations listed in
 * docs/methods/dynamic-stall.md; angles in degrees, time constants in semi-chords. */
#define LB_NM 7
static const double tab_M[LB_NM] = {0.3, 0.4, 0.5, 0.6, 0.7, 0.75, 0.8};
static const double tab_alpha1[LB_NM] = {15.25, 12.5, 10.5, 8.5, 5.6, 3.5, 0.7};
static const double tab_S1[LB_NM] = {3.0, 3.25, 3.5, 4.0, 4.5, 3.5, 0.7};
static const double tab_S2[LB_NM] = {2.3, 1.6, 1.2, 0.7, 0.5, 0.8, 0.18};
static const double tab_K0[LB_NM] = {0.0025, 0.006, 0.02, 0.038, 0.03, 0.001, -0.01};
static const double tab_K1[LB_NM] = {-0.135, -0.135, -0.125, -0.12, -0.09, -0.13, 0.02};
static const double tab_K2[LB_NM] = {0.04, 0.05, 0.04, 0.04, 0.15, -0.02, -0.01};
static const double tab_Tp[LB_NM] = {1.7, 1.8, 2.0, 2.5, 3.0, 3.3, 4.3};
static const double tab_Tf[LB_NM] = {3.0, 2.5, 2.2, 2.0, 2.0, 2.0, 2.0};
static const double tab_eta[LB_NM] = {0.965, 0.96, 0.96, 0.96, 0.96, 0.955, 0.955};
static const double tab_CN1[LB_NM] = {1.45, 1.2, 1.05, 0.92, 0.68, 0.5, 0.18};
static const double tab_Tv[LB_NM] = {6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 4.0};
static const double tab_Tvl[LB_NM] = {7.0, 9.0, 9.0, 9.0, 9.0, 9.0, 9.0};
static const double tab_Df[LB_NM] = {8.0, 7.75, 6.2, 6.0, 5.9, 5.5, 4.0};

static double interp(const double *v, int i, double t) { return v[i] + t * (v[i + 1] - v[i]); }

wg_status wg_lb_params_naca0012(double mach, wg_lb_params *p, wg_err *err) {
  if (p == NULL) return wg_err_set(err, WG_EARG, "params must not be NULL");
  if (!(mach >= tab_M[0] - 1e-12 && mach <= tab_M[LB_NM - 1] + 1e-12))
    return wg_err_set(err, WG_EARG,
                      "the published NACA 0012 set covers Mach 0.3 to 0.8, got mach = %g (take "
                      "the M = 0.3 set and override mach to use it at lower speed)",
                      mach);
  int i = 0;
  while (i < LB_NM - 2 && mach > tab_M[i + 1]) i++;
  double t = (mach - tab_M[i]) / (tab_M[i + 1] - tab_M[i]);
  if (t < 0) t = 0;
  if (t > 1) t = 1;
  p->mach = mach;
  p->cn_alpha = 0.113 / LB_DEG; /* 0.113 per degree at every tabulated Mach */
  p->alpha0 = 0.17 * LB_DEG;
  p->cd0 = 0.005;
  p->cm0 = -0.0037;
  p->A1 = 0.3, p->b1 = 0.14, p->A2 = 0.7, p->b2 = 0.53; /* [L88], [LB89] */
  p->b5 = 5.0;                                          /* [L88] */
  p->alpha1 = interp(tab_alpha1, i, t) * LB_DEG;
  p->S1 = interp(tab_S1, i, t) * LB_DEG;
  p->S2 = interp(tab_S2, i, t) * LB_DEG;
  p->K0 = interp(tab_K0, i, t);
  p->K1 = interp(tab_K1, i, t);
  p->K2 = interp(tab_K2, i, t);
  p->m = 2.0;
  p->Tp = interp(tab_Tp, i, t);
  p->Tf = interp(tab_Tf, i, t);
  p->Tv = interp(tab_Tv, i, t);
  p->Tvl = interp(tab_Tvl, i, t);
  p->CN1 = interp(tab_CN1, i, t);
  p->eta = interp(tab_eta, i, t);
  p->Df = interp(tab_Df, i, t);
  p->cpv = 0.20;
  p->tf_sep = 0.5;
  p->tf_reatt = 2.0;
  p->tv_post = 0.5;
  p->cm_nc = 0; /* [LB89] non-circulatory alpha moment (the published model) */
  return WG_OK;
}

wg_status wg_lb_check(const wg_lb_params *p, wg_err *err) {
  if (p == NULL) return wg_err_set(err, WG_EARG, "params must not be NULL");
  const struct {
    const char *name;
    double v;
  } all[] = {{"mach", p->mach}, {"cn_alpha", p->cn_alpha}, {"alpha0", p->alpha0},
             {"cd0", p->cd0},   {"cm0", p->cm0},           {"A1", p->A1},
             {"b1", p->b1},     {"A2", p->A2},             {"b2", p->b2},
             {"b5", p->b5},     {"alpha1", p->alpha1},     {"S1", p->S1},
             {"S2", p->S2},     {"K0", p->K0},             {"K1", p->K1},
             {"K2", p->K2},     {"m", p->m},               {"Tp", p->Tp},
             {"Tf", p->Tf},     {"Tv", p->Tv},             {"Tvl", p->Tvl},
             {"CN1", p->CN1},   {"eta", p->eta},           {"Df", p->Df},
             {"cpv", p->cpv},   {"tf_sep", p->tf_sep},     {"tf_reatt", p->tf_reatt},
             {"tv_post", p->tv_post}, {"cm_nc", p->cm_nc}};
  for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
    if (!isfinite(all[i].v))
      return wg_err_set(err, WG_EARG, "%s must be finite, got %g", all[i].name, all[i].v);
  if (!(p->mach >= 0 && p->mach < 1))
    return wg_err_set(err, WG_EARG, "mach must be in [0, 1) (subsonic), got %g", p->mach);
  const struct {
    const char *name;
    double v;
  } pos[] = {{"cn_alpha", p->cn_alpha}, {"b1", p->b1},         {"b2", p->b2},
             {"b5", p->b5},             {"alpha1", p->alpha1}, {"S1", p->S1},
             {"S2", p->S2},             {"m", p->m},           {"Tp", p->Tp},
             {"Tf", p->Tf},             {"Tv", p->Tv},         {"Tvl", p->Tvl},
             {"CN1", p->CN1},           {"tf_sep", p->tf_sep}, {"tf_reatt", p->tf_reatt},
             {"tv_post", p->tv_post}};
  for (size_t i = 0; i < sizeof pos / sizeof pos[0]; i++)
    if (!(pos[i].v > 0))
      return wg_err_set(err, WG_EARG, "%s must be > 0, got %g", pos[i].name, pos[i].v);
  if (!(p->A1 >= 0 && p->A2 >= 0 && p->A1 + p->A2 <= 1))
    return wg_err_set(err, WG_EARG, "A1, A2 must be >= 0 with A1 + A2 <= 1, got A1 = %g, A2 = %g",
                      p->A1, p->A2);
  if (!(p->eta >= 0 && p->eta <= 1))
    return wg_err_set(err, WG_EARG, "eta must be in [0, 1], got %g", p->eta);
  if (!(p->Df >= 0)) return wg_err_set(err, WG_EARG, "Df must be >= 0, got %g", p->Df);
  if (!(p->cpv >= 0)) return wg_err_set(err, WG_EARG, "cpv must be >= 0, got %g", p->cpv);
  if (!(p->cm_nc == 0 || p->cm_nc == 1))
    return wg_err_set(err, WG_EARG,
                      "cm_nc must be 0 ([LB89] alpha moment) or 1 ([L88] indicial), got %g",
                      p->cm_nc);
  return WG_OK;
}

/* ---- pieces ------------------------------------------------------------------------------- */

double wg_lb_fsep(const wg_lb_params *p, double a) {
  double x = fabs(a);
  if (x <= p->alpha1) return 1.0 - 0.3 * exp((x - p->alpha1) / p->S1);
  return 0.04 + 0.66 * exp((p->alpha1 - x) / p->S2);
}

/* exp(-ds / T), 0 for T = 0 (an instantaneous response) */
static double decay(double ds, double T) { return T > 0 ? exp(-ds / T) : 0.0; }

typedef struct lb_const {
  double beta2;     /* 1 - M^2 */
  double Ta, Tq;    /* non-circulatory normal-force time constants, semi-chords */
  double TqM;       /* non-circulatory q-moment time constant, semi-chords */
  double gNa, gNq;  /* C_N^I = gNa (alpha' - D_a) + gNq (q' - D_q), primes d/ds */
  double gMq;       /* C_M^I_q = -gMq (q' - D_qM) */
  double TaM3, TaM4; /* [L88] alpha-moment time constants b3 K_alphaM T_I, b4 K_alphaM T_I */
  double gMa3, gMa4; /* C_M^I_alpha = -gMa3 (alpha' - D_aM3) - gMa4 (alpha' - D_aM4) */
} lb_const;

/* [L88]'s non-circulatory alpha-moment indicial response -(1/M) (A3 e^{-t/(b3 K_alphaM T_I)} +
 * A4 e^{-t/(b4 K_alphaM T_I)}), K_alphaM = (A3 b4 + A4 b3) / (b3 b4 (1 - M)) */
#define LB_A3 1.5
#define LB_A4 (-0.5)
#define LB_B3 0.25
#define LB_B4 0.1

/* [L88] with [LB89]: K_alpha = 0.75 / ((1 - M) + pi beta M^2 (A1 b1 + A2 b2)),
 * K_q = 0.75 / ((1 - M) + 2 pi beta M^2 (A1 b1 + A2 b2)), K_qM = 7 / (15 (1 - M) + 3 pi beta
 * M^2 b5); T_I = c / a = 2 M semi-chords of travel. C_N^I_alpha = (4 / M) T_alpha alpha_dot,
 * C_N^I_q = (1 / M) T_q q_dot, C_M^I_q = -(7 / (12 M)) T_qM q_dot (Duhamel forms of the
 * piston-theory indicial responses 4/M, 1/M, -7/(12 M)). */
static lb_const lb_consts(const wg_lb_params *p) {
  lb_const c;
  double M = p->mach;
  c.beta2 = 1.0 - M * M;
  double beta = sqrt(c.beta2);
  double ab = p->A1 * p->b1 + p->A2 * p->b2;
  double Ka = 0.75 / ((1.0 - M) + LB_PI * beta * M * M * ab);
  double Kq = 0.75 / ((1.0 - M) + 2.0 * LB_PI * beta * M * M * ab);
  double KqM = 7.0 / (15.0 * (1.0 - M) + 3.0 * LB_PI * beta * M * M * p->b5);
  double TI = 2.0 * M;
  c.Ta = Ka * TI, c.Tq = Kq * TI, c.TqM = KqM * TI;
  /* (4/M) Ta = 8 Ka, (1/M) Tq = 2 Kq, (7/(12M)) TqM = (7/6) KqM: finite as M -> 0 */
  c.gNa = 8.0 * Ka, c.gNq = 2.0 * Kq, c.gMq = 7.0 / 6.0 * KqM;
  double KaM = (LB_A3 * LB_B4 + LB_A4 * LB_B3) / (LB_B3 * LB_B4 * (1.0 - M));
  c.TaM3 = LB_B3 * KaM * TI, c.TaM4 = LB_B4 * KaM * TI;
  /* (1/M) A3 TaM3 = 2 A3 b3 K_alphaM etc.: finite as M -> 0 */
  c.gMa3 = 2.0 * LB_A3 * LB_B3 * KaM, c.gMa4 = 2.0 * LB_A4 * LB_B4 * KaM;
  return c;
}

static double kirchhoff(double f) {
  double r = 0.5 * (1.0 + sqrt(f > 0 ? f : 0));
  return r * r;
}

static double centre_of_pressure(const wg_lb_params *p, double f) {
  if (f < 0) f = 0;
  return p->K0 + p->K1 * (1.0 - f) + p->K2 * sin(LB_PI * pow(f, p->m));
}

/* the chord force: eta C_Nalpha a_E^2 sqrt(f'') (f'')^phi, phi = min(Df (|C'_N| - C_N1), 1)
 * while the LE is separated */
static double chord_force(const wg_lb_params *p, double aE, double f, double cnp, int le_sep) {
  if (f < 0) f = 0;
  double cc = p->eta * p->cn_alpha * aE * aE * sqrt(f);
  if (le_sep && p->Df > 0) {
    double phi = p->Df * (fabs(cnp) - p->CN1);
    if (phi > 1) phi = 1;
    if (phi > 0) cc *= pow(f, phi);
  }
  return cc;
}

static void resolve(const wg_lb_params *p, wg_lb_out *o) {
  double c = cos(o->alpha_eff), s = sin(o->alpha_eff);
  o->cl = o->cn * c + o->cc * s;
  o->cd = o->cn * s - o->cc * c + p->cd0;
}

static int finite3(double a, double b, double c) { return isfinite(a) && isfinite(b) && isfinite(c); }

/* ---- static curves and the steady state ----------------------------------------------- */

wg_status wg_lb_static(const wg_lb_params *p, double alpha, wg_lb_out *out, wg_err *err) {
  wg_status s = wg_lb_check(p, err);
  if (s != WG_OK) return s;
  if (!isfinite(alpha)) return wg_err_set(err, WG_EARG, "alpha must be finite, got %g", alpha);
  if (out == NULL) return wg_err_set(err, WG_EARG, "out must not be NULL");
  double a = alpha - p->alpha0;
  double f = wg_lb_fsep(p, a);
  double cnc = p->cn_alpha * a, KN = kirchhoff(f);
  wg_lb_out o = {0};
  o.alpha = o.alpha_eff = o.alpha_e = alpha;
  o.cn_c = cnc;
  o.cn_i = 0;
  o.cn_f = cnc * KN;
  o.cn_v = 0;
  o.cn_prime = cnc;
  o.f1 = o.f2 = f;
  o.tau_v = -1;
  o.le_sep = fabs(cnc) > p->CN1;
  o.cn = o.cn_f;
  o.cc = chord_force(p, a, f, cnc, o.le_sep);
  o.cm = p->cm0 + centre_of_pressure(p, f) * o.cn_f;
  resolve(p, &o);
  *out = o;
  return WG_OK;
}

wg_status wg_lb_reset(const wg_lb_params *p, wg_lb_state *st, double alpha0, double hdot_over_V0,
                      wg_err *err) {
  wg_status s = wg_lb_check(p, err);
  if (s != WG_OK) return s;
  if (st == NULL) return wg_err_set(err, WG_EARG, "state must not be NULL");
  if (!isfinite(alpha0)) return wg_err_set(err, WG_EARG, "alpha0 must be finite, got %g", alpha0);
  if (!isfinite(hdot_over_V0))
    return wg_err_set(err, WG_EARG, "hdot_over_V0 must be finite, got %g", hdot_over_V0);
  wg_lb_state z = {0};
  double ap = alpha0 + atan(hdot_over_V0);
  double a = ap - p->alpha0;
  z.ready = 1;
  z.ap = z.ac = ap;
  z.q = 0;
  z.cnp = p->cn_alpha * a;
  z.le_sep = fabs(z.cnp) > p->CN1;
  z.f1 = z.f2 = wg_lb_fsep(p, a);
  z.cv = z.cnp * (1.0 - kirchhoff(z.f2));
  z.cnv = 0;
  z.tau = -1;
  *st = z;
  return WG_OK;
}

/* ---- one step ----------------------------------------------------------------------------- */

wg_status wg_lb_step(const wg_lb_params *p, wg_lb_state *st, double ds, double alpha, double q,
                     double hdot_over_V, wg_lb_out *out, wg_err *err) {
  if (st == NULL || !st->ready)
    return wg_err_set(err, WG_EARG, "the state was not initialised (call reset first)");
  if (!(ds > 0) || !isfinite(ds))
    return wg_err_set(err, WG_EARG, "ds must be finite and > 0 (semi-chords), got %g", ds);
  if (!finite3(alpha, q, hdot_over_V))
    return wg_err_set(err, WG_EARG, "inputs must be finite, got alpha = %g, q = %g, hdot/V = %g",
                      alpha, q, hdot_over_V);
  const lb_const c = lb_consts(p);
  wg_lb_state n = *st;
  wg_lb_out o;
  o.alpha = alpha;

  /* 1. attached flow, circulatory: 3/4-chord incidence through the deficiency functions */
  double ap = alpha + atan(hdot_over_V);
  double ac = ap + 0.5 * q;
  double dac = ac - st->ac;
  double e1 = exp(-p->b1 * c.beta2 * ds), e2 = exp(-p->b2 * c.beta2 * ds);
  n.X = st->X * e1 + p->A1 * dac * sqrt(e1);
  n.Y = st->Y * e2 + p->A2 * dac * sqrt(e2);
  double aE = ac - n.X - n.Y;
  double cnc = p->cn_alpha * (aE - p->alpha0);
  /* circulatory pitch-rate moment, lagged with b5 [L88] */
  double e5 = exp(-p->b5 * c.beta2 * ds);
  n.Kq3 = st->Kq3 * e5 + (q - st->q) * sqrt(e5);
  double cmq_c = -p->cn_alpha / 16.0 * (q - n.Kq3);

  /* 2. attached flow, non-circulatory (impulsive) */
  n.dap = (ap - st->ap) / ds;
  n.dq = (q - st->q) / ds;
  double ea = decay(ds, c.Ta), eq = decay(ds, c.Tq), eqm = decay(ds, c.TqM);
  n.Da = st->Da * ea + (n.dap - st->dap) * sqrt(ea);
  n.Dq = st->Dq * eq + (n.dq - st->dq) * sqrt(eq);
  n.DqM = st->DqM * eqm + (n.dq - st->dq) * sqrt(eqm);
  double cni_a = c.gNa * (n.dap - n.Da);
  double cni = cni_a + c.gNq * (n.dq - n.Dq);
  double cmi_a;
  if (p->cm_nc == 1) { /* [L88]: the moment's own indicial function */
    double e3 = decay(ds, c.TaM3), e4 = decay(ds, c.TaM4);
    n.DaM3 = st->DaM3 * e3 + (n.dap - st->dap) * sqrt(e3);
    n.DaM4 = st->DaM4 * e4 + (n.dap - st->dap) * sqrt(e4);
    cmi_a = -c.gMa3 * (n.dap - n.DaM3) - c.gMa4 * (n.dap - n.DaM4);
  } else { /* [LB89]: -C_N^I_alpha / 4 (the impulsive alpha force acting at the half chord) */
    cmi_a = -0.25 * cni_a;
  }
  double cmi = cmi_a - c.gMq * (n.dq - n.DqM);

  /* 3. leading-edge pressure lag and the LE separation criterion */
  double cnp = cnc + cni;
  double ep = exp(-ds / p->Tp);
  n.Dp = st->Dp * ep + (cnp - st->cnp) * sqrt(ep);
  double cnprime = cnp - n.Dp;
  n.cnp = cnp;
  n.le_sep = fabs(cnprime) > p->CN1;

  /* vortex clock: starts at LE separation onset (once any previous vortex has left the chord) */
  if (n.le_sep && !st->le_sep && (st->tau < 0 || st->tau > p->Tvl))
    n.tau = 0;
  else if (st->tau >= 0)
    n.tau = st->tau + ds;

  /* 4. trailing-edge separation at the lagged incidence, boundary-layer lag */
  double f1 = wg_lb_fsep(p, cnprime / p->cn_alpha);
  double Tf = p->Tf;
  if (n.le_sep && f1 < st->f2)
    Tf *= p->tf_sep; /* separating with the leading edge separated */
  else if (!n.le_sep && f1 > st->f2)
    Tf *= p->tf_reatt; /* reattaching */
  double ef = exp(-ds / Tf);
  n.Df = st->Df * ef + (f1 - st->f1) * sqrt(ef);
  n.f1 = f1;
  double f2 = f1 - n.Df;
  if (f2 < 0) f2 = 0;
  if (f2 > 1) f2 = 1;
  n.f2 = f2;
  double KN = kirchhoff(f2);
  double cnf = cnc * KN + cni;

  /* 5. vortex lift: fed while the vortex is over the chord, decaying otherwise */
  double cv = cnc * (1.0 - KN);
  double Tv = p->Tv;
  if (n.tau > p->Tvl) Tv *= p->tv_post;
  double ev = exp(-ds / Tv);
  if (n.tau >= 0 && n.tau <= p->Tvl)
    n.cnv = st->cnv * ev + (cv - st->cv) * sqrt(ev);
  else
    n.cnv = st->cnv * ev;
  if (n.cnv * cv < 0) n.cnv = 0; /* no vortex lift against the circulation */
  n.cv = cv;
  double cmv = 0;
  if (n.tau >= 0) {
    double x = n.tau / p->Tvl;
    if (x > 1) x = 1;
    cmv = -p->cpv * (1.0 - cos(LB_PI * x)) * n.cnv;
  }

  /* totals */
  n.ac = ac, n.ap = ap, n.q = q;
  n.s = st->s + ds;
  o.alpha_eff = ap;
  o.alpha_e = aE;
  o.cn_c = cnc;
  o.cn_i = cni;
  o.cn_f = cnf;
  o.cn_v = n.cnv;
  o.cn_prime = cnprime;
  o.f1 = f1, o.f2 = f2;
  o.tau_v = n.tau;
  o.le_sep = n.le_sep;
  o.cn = cnf + n.cnv;
  o.cc = chord_force(p, aE - p->alpha0, f2, cnprime, n.le_sep);
  o.cm = p->cm0 + centre_of_pressure(p, f2) * cnc * KN + cmv + cmi + cmq_c;
  resolve(p, &o);
  *st = n;
  if (out) *out = o;
  return WG_OK;
}

/* ---- forced motion ------------------------------------------------------------------------ */

wg_status wg_lb_forced(const wg_lb_params *p, const wg_lb_motion *mo, int ncycles, int nsteps,
                       wg_lb_out *out, wg_err *err) {
  wg_status s = wg_lb_check(p, err);
  if (s != WG_OK) return s;
  if (mo == NULL || out == NULL) return wg_err_set(err, WG_EARG, "motion and out must not be NULL");
  if (!(mo->k > 0) || !isfinite(mo->k))
    return wg_err_set(err, WG_EARG, "reduced frequency k must be finite and > 0, got %g", mo->k);
  if (!finite3(mo->alpha_mean, mo->alpha_amp, mo->h_amp) || !isfinite(mo->phase))
    return wg_err_set(err, WG_EARG, "motion amplitudes and phase must be finite");
  if (ncycles < 1) return wg_err_set(err, WG_EARG, "ncycles must be >= 1, got %d", ncycles);
  if (nsteps < 8) return wg_err_set(err, WG_EARG, "nsteps must be >= 8, got %d", nsteps);
  double k = mo->k, ds = 2.0 * LB_PI / (k * nsteps);
  wg_lb_state st;
  double lam0 = mo->h_amp * k * cos(mo->phase);
  s = wg_lb_reset(p, &st, mo->alpha_mean, lam0, err);
  if (s != WG_OK) return s;
  wg_lb_out o;
  long total = (long)ncycles * nsteps;
  long first = total - nsteps; /* step index of the last cycle's start */
  if (first == 0) {            /* one cycle: its start is the static state */
    s = wg_lb_static(p, mo->alpha_mean + atan(lam0), &out[0], err);
    if (s != WG_OK) return s;
    out[0].alpha = mo->alpha_mean;
  }
  for (long j = 1; j <= total; j++) {
    if ((j & 1023) == 0 && wg_interrupted())
      return wg_err_set(err, WG_EINTR, "interrupted at step %ld of %ld", j, total);
    double ph = 2.0 * LB_PI * (double)(j % nsteps) / nsteps; /* exact phase, no drift */
    double sn = sin(ph), cs = cos(ph);
    double alpha = mo->alpha_mean + mo->alpha_amp * sn;
    double q = 2.0 * k * mo->alpha_amp * cs; /* q = alphadot c / V = 2 dalpha/ds */
    double lam = mo->h_amp * k * cos(ph + mo->phase);
    s = wg_lb_step(p, &st, ds, alpha, q, lam, &o, err);
    if (s != WG_OK) return s;
    if (j >= first) out[j - first] = o;
  }
  return WG_OK;
}

void wg_lb_loop_summary(const wg_lb_out *out, int nsteps, wg_lb_loop *sum) {
  int imax = 0, imin = 0, stalled = 0;
  double work = 0.0;
  for (int i = 0; i <= nsteps; i++) {
    const wg_lb_out *o = &out[i];
    if (o->cn > out[imax].cn) imax = i;
    if (o->cm < out[imin].cm) imin = i;
    if (o->le_sep) stalled = 1;
    if (i > 0) work -= 0.5 * (o->cm + out[i - 1].cm) * (o->alpha - out[i - 1].alpha);
  }
  sum->imax_cn = imax, sum->imin_cm = imin, sum->stalled = stalled, sum->damping = work;
}
