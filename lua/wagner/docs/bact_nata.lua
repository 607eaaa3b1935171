-- Reference entries for the BACT and NATA models and for static aeroelasticity
-- (docs/methods/bact_nata.md, docs/methods/static.md).
return {
  { name = "wagner.model.bact", sig = "model = wagner.model.bact{ field = value, ... }",
    summary = "The BACT wind-tunnel model: plunge-pitch section, quasi-steady stability derivatives, trailing-edge control input.",
    text = [[NASA Langley's Benchmark Active Controls Technology model as in Looye (1998, seed
004), after Waszak (1996). Coordinates (h, theta): plunge h (m, down) and pitch theta (rad,
nose up) about the pitch axis. SI units throughout; bref = c/2. Every field is optional
(defaults: models/bact.lua, converted from slug/ft/lbf, with the provenance of each number);
unknown fields are an error.

  m = 88.73 kg            plunging mass (6.08 slug)
  I_theta = 3.796 kg m^2  pitch inertia about the pitch axis (2.80 slug ft^2)
  s_htheta = 0.0632 kg m  static imbalance, c.g. aft positive (0.0142 slug ft)
  K_h = 39200 N/m         plunge stiffness (2686 lbf/ft)
  K_theta = 4067 N m/rad  pitch stiffness (3000 ft lbf/rad, Looye 1998)
  zeta_h = 0.0014, zeta_theta = 0.001   in-vacuo damping ratios
  S = 0.3304 m^2, c = 0.4063 m          reference area and chord (3.556 ft^2, 1.333 ft, Looye 1998)
  l = 0 m                 alpha = theta + h'/V + l theta'/V
  CL_alpha = 4.584, CM_alpha = 1.490 (Looye 1998)     per rad, moments about the pitch axis
  CL_alphadot = CM_alphadot = CL_q = CM_q = 0       per unit alpha' c/(2V), theta' c/(2V)
  CL_delta = 0.63, CM_delta = 0.1802                per rad of control deflection (CM_delta
                          about the pitch axis, from CMAC_delta = -0.0246; see models/bact.lua)

Aerodynamics: L = q S [CL_alpha alpha + CL_delta delta + c/(2V)(CL_alphadot alpha' +
CL_q theta')], M = q S c [CM_alpha alpha + ...], giving Q(ik) = A0 + (ik/bref) A1 +
(ik/bref)^2 A2 and a 4-state A(V, rho) with no lag states. The Mach argument is ignored (the
derivatives belong to one Mach number). The control input "delta" and the outputs "lift" (N)
and "moment" (N m) serve wagner.static.reversal and wagner.static.response. Defaults give
q_D = 20.34 kPa and q_R = 169.3 kPa.]] },

  { name = "wagner.model.nata_params", sig = "p = wagner.model.nata_params{ field = value, ... }",
    summary = "The complete NATA parameter table wagner.model.nata builds from the same fields: defaults filled in, I_alpha and c_m_alpha derived where not given.",
    text = "" },

  { name = "wagner.model.nata", sig = "model = wagner.model.nata{ field = value, ... }",
    summary = "The Texas A&M NATA pitch-plunge apparatus, linearised, quasi-steady aerodynamics on the effective angle of attack.",
    text = [[Abdelkefi & Ghommem (2013) Eqs. 1-9 without the nonlinear springs and stall
term, with Strganac et al.'s parameters. Coordinates (h, alpha): plunge h (m, down) and pitch
alpha (rad, nose up) about the elastic axis. SI units; bref = b. Every field is optional;
unknown fields are an error. Defaults (models/nata.lua has the sources):

  b = 0.135 m             semi-chord
  a = -0.6847             elastic axis aft of mid-chord, semi-chords
  m_W = 2.049 kg, m_T = 12.387 kg       wing, and wing plus carriage
  x_alpha = 0.331         c.g. aft of the elastic axis, semi-chords
  I_cg = 0.0517 kg m^2    pitch inertia about the centre of mass
  I_alpha                 kg m^2 about the elastic axis; default I_cg + m_W x_alpha^2 b^2
                          (= 0.05579) with the fields as given (give I_alpha or I_cg, not both)
  c_h = 27.43 kg/s, c_alpha = 0.036 kg m^2/s   viscous damping
  k_h = 2844.4 N/m, k_alpha = 6.833 N m/rad    linear spring stiffnesses k_h0, k_alpha0
  c_l_alpha = 6.28        per rad
  c_m_alpha               per rad about the elastic axis; default (1/2 + a) c_l_alpha
  span = 1 m              multiplies the loads (1: as in Abdelkefi & Ghommem 2013; Strganac et al. use 0.6)

Aerodynamics: L = rho U^2 b span c_l_alpha alpha_eff, M = rho U^2 b^2 span c_m_alpha alpha_eff,
alpha_eff = alpha + h'/U + (1/2 - a) b alpha'/U; Q(ik) = 2 span (A0 + (ik/b) A1). With the
defaults the largest real part of model:A(U, 1.225):eig() crosses zero at U = 9.1245 m/s
(Abdelkefi & Ghommem 2013: 9.12 m/s). The Mach argument is ignored.]] },

  { name = "wagner.static.divergence",
    sig = "q, mode, candidates = wagner.static.divergence(model [, { mach = 0 }])",
    summary = "Divergence dynamic pressure: the smallest positive real q with det(K - q Re Q(0)) = 0.",
    text = [[Solves the generalized eigenproblem K x = q Re Q(0; mach) x by LAPACK (xGGEV) for any
model with frequency-domain aerodynamics. Returns the smallest positive real eigenvalue q (Pa
for dimensional models; q = rho V^2/2, so V_D = sqrt(2 q / rho)), its mode (n x 1 Matrix,
largest entry +1) and the list of all positive real eigenvalues, ascending, as
{ q = ..., mode = Matrix }. Raises "no divergence: no positive real eigenvalue of (K, Q(0))"
with a count of the other eigenvalues (real <= 0, complex, infinite) when there is none, and
an error when the pencil is singular (a coordinate with neither structural nor aerodynamic
stiffness). See docs/methods/static.md.]] },

  { name = "wagner.static.reversal",
    sig = "q, shape, candidates = wagner.static.reversal(model [, { control = 1, output = 1, mach = 0 } or { Qc =, Ly =, Lu = }])",
    summary = "Control-reversal dynamic pressure: the q at which the output (lift, ...) of a unit control deflection vanishes.",
    text = [[With the structure in static equilibrium, (K - q Q0) x = q Qc delta, the output is
y(q) = q (Ly x + Lu delta). Reversal is the smallest positive real q with y = 0, found as the
finite eigenvalues of the (n+1) x (n+1) pencil [K 0; Ly Lu] z = q [Q0 Qc; 0 0] z (LAPACK
xGGEV). control and output select the model's input and output by name or 1-based index
(BACT: control "delta"; outputs "lift", "moment"). Returns q, the equilibrium shape x per unit
deflection at q (n x 1 Matrix), and all positive real roots ascending as { q = ..., shape =
Matrix }. Raises "no reversal: ..." with the eigenvalue counts when there is no positive root,
and "the <kind> model has no control inputs" for a model without a control description
(wagner/control.h's wg_control, owned by the model). A control can also be given directly: Qc (n x 1, force per
unit q per unit deflection), Ly (1 x n) and Lu (1 x 1 or a number), the output per unit q.
See docs/methods/static.md.]] },
  { name = "wagner.static.flap_reversal",
    sig = "q, shape, candidates = wagner.static.flap_reversal(section [, { mach = 0 }])",
    summary = "Reversal dynamic pressure of a pitch-plunge-flap section's trailing-edge flap, held by its actuator.",
    text = [[The flap is a prescribed input: the (h, alpha) part of K and Re Q(0) is the structure,
the flap column of Re Q(0) the control force, and the output the lift (-F_h per unit q). For
a thin airfoil the result is q_R = -C_Lbeta K_alpha / (2 pi c^2 C_M1/4,beta) (b = c/2), with
Glauert's C_Lbeta and C_M1/4,beta, independent of the elastic-axis position; the regression
test checks it. Returns as wagner.static.reversal.]] },

  { name = "wagner.static.response",
    sig = "y, x = wagner.static.response(model, q [, { control = 1, output = 1, mach = 0 } or { Qc =, Ly =, Lu = }])",
    summary = "Static response to a unit control deflection at dynamic pressure q: the output y and the deflection x.",
    text = [[x = q (K - q Q0)^-1 Qc (n x 1 Matrix, per unit deflection) and y = q (Ly x + Lu), by an
LU solve. Its sign change across wagner.static.reversal's q is the reversal. Raises "K - q Q(0)
is singular ... q is a divergence dynamic pressure" when the condition number of K - q Q0
exceeds 1e12. The control may be given directly as for wagner.static.reversal.]] },
}
