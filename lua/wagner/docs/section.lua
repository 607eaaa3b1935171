-- Reference entries for the typical-section models (wagner.model.section) and the
-- incompressible aerodynamics of wagner.aero. Method notes: docs/methods/sections.md.
return {
  { name = "wagner.model.section",
    sig = "model = wagner.model.section{mu =, r_alpha =, omega_ratio = [, a =, x_alpha =, aero =, dofs =, ...]}",
    summary = "A typical section (pitch-plunge, or pitch-plunge-flap) with quasi-steady, Theodorsen or Wagner aerodynamics, as a wagner.Model.",
    text = [==[Fields (nondimensional, Theodorsen / Lee et al. / Hodges & Pierce convention; positions in
semi-chords b from mid-chord, positive aft; masses relative to the section mass m per span):
- mu (required): mass ratio m / (pi rho b^2), rho the field `rho` below;
- a (0): elastic axis; x_alpha (0): centre of mass aft of the elastic axis / b;
- r_alpha (required): radius of gyration about the elastic axis / b; r_alpha^2 > x_alpha^2;
- omega_ratio (required): omega_h / omega_alpha (uncoupled plunge / pitch frequencies);
- zeta_h, zeta_alpha (0): viscous damping ratios, B = diag(2 m zeta_h omega_h, 2 I_alpha zeta_alpha omega_alpha);
- g (0): uniform hysteretic structural damping (used by the k-method only);
- dofs ("pitch-plunge"): or "pitch-plunge-flap", which adds a trailing-edge flap with
  c (required): hinge, in (-1, 1); x_beta (0): flap centre of mass aft of the hinge / b;
  r_beta (required): flap radius of gyration about the hinge / b; omega_beta_ratio
  (required): omega_beta / omega_alpha; zeta_beta (0);
- aero ("wagner"): "quasi-steady" (Theodorsen with C(k) = 1; time domain without lag
  states), "theodorsen" (exact C(k) from Bessel functions; frequency domain only) or
  "wagner" (Wagner's indicial function in R. T. Jones' two-lag form, 2 lag states per
  coordinate; Q(ik) then uses the matching lag approximation of C(k), so the p-, p-k and
  k-methods see one model); wagner_coeffs = {A1 =, b1 =, A2 =, b2 =} replaces Jones'
  0.165, 0.0455, 0.335, 0.3;
- b (1, m), omega_alpha (1, rad/s), rho (1, kg/m^3): the dimensional scales. With the
  defaults a speed V (m/s) is U* = V/(b omega_alpha) and frequencies are omega/omega_alpha;
  rho is also the model's default density for the flutter solvers;
- source, notes: strings, ignored (data files cite their origin there).
Unknown fields are refused. Coordinates are eta = (h [m, down], alpha [rad, nose up]
[, beta [rad, trailing edge down]]); Q(ik) holds (-L, M_alpha [, M_beta]) per unit q and unit
eta. Time-domain states: x = (eta, eta', w), w = (w1, w2) pitch, (w3, w4) plunge lags as in
Lee et al. (then w5, w6 of the flap); in the time s = V t / b the 2-DOF Wagner model is the
8-state system of Lee et al. (Dimitriadis 2008 appendix). Mach must be 0 (incompressible). Bundled
parameter sets: wagner.model.section(wagner.data.load("lee_airfoil")) (flutter at
U* = 6.2851) and "hodges_pierce_section".]==] },

  { name = "wagner.aero.theodorsen", sig = "C = wagner.aero.theodorsen(k)",
    summary = "Theodorsen's function C(k) = H1(k) / (H1(k) + i H0(k)) (Hankel functions of the second kind) as a wagner.Complex.",
    text = [[k = omega b / V >= 0 (b the semi-chord); C(0) = 1, C(k) -> 1/2 - i/(8k) for large k.
Computed from libm's j0, j1, y0, y1. k < 0 or non-finite is an error.]] },
  { name = "wagner.aero.theodorsen_lag", sig = "C = wagner.aero.theodorsen_lag(k [, {A1 =, b1 =, A2 =, b2 =}])",
    summary = "The two-lag approximation C(k) ~ 1 - A1 ik/(ik + b1) - A2 ik/(ik + b2) (R. T. Jones' coefficients by default).",
    text = [[The frequency-domain form of the Wagner function phi(s) = 1 - A1 exp(-b1 s) - A2 exp(-b2 s);
with Jones' coefficients it is within 0.015 of the exact C(k) for every k (largest near k = 0.4).]] },
  { name = "wagner.aero.wagner_phi", sig = "phi = wagner.aero.wagner_phi(s [, {A1 =, b1 =, A2 =, b2 =}])",
    summary = "Wagner's indicial lift function in two-lag form, phi(s) = 1 - A1 exp(-b1 s) - A2 exp(-b2 s), s = V t / b >= 0.",
    text = "phi(0) = 1 - A1 - A2 (1/2 with Jones' coefficients), phi(inf) = 1." },
  { name = "wagner.aero.jones", sig = "t = wagner.aero.jones()",
    summary = "R. T. Jones' coefficients of the Wagner function: {A1 = 0.165, b1 = 0.0455, A2 = 0.335, b2 = 0.3}.",
    text = "R. T. Jones, NACA Reports 667 (1938) and 681 (1940). A fresh table each call." },
  { name = "wagner.aero.tfunctions", sig = "T = wagner.aero.tfunctions(c [, a])",
    summary = "Theodorsen's flap functions T1 .. T14 (fields T.T1 .. T.T14) for a hinge at c (semi-chords from mid-chord, -1 <= c <= 1).",
    text = [[From Theodorsen, NACA Report 496 (1935); T9, T13 and T14 depend on the elastic axis a
(default 0). c = 1 (no flap) gives zeros except T14 = 1/16 + a c/2. The steady flap lift is
C_L,beta = 2 T10.]] },
}
