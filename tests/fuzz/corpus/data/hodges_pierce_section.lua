-- The typical section of Hodges & Pierce's flutter examples: elastic axis at a = -1/5,
-- centre of mass at e = -1/10 (semi-chords from mid-chord, so x_alpha = e - a = 1/10),
-- mu = 20, r^2 = 6/25 (r_alpha = sqrt(6/25)), sigma = omega_h/omega_theta = 2/5, no damping.
-- The same parameters drive scripts/quickstart.lua. The aerodynamics are not part of the
-- book's parameter set: it is analysed there with steady, quasi-steady and unsteady
-- (Theodorsen, Peters) theories; this file picks Theodorsen's, change `aero` to compare.
-- With exact Theodorsen p-k flutters at U/(b omega_theta) = 2.183915, omega/omega_theta = 0.648984;
-- the book's own numbers were not found in any source read so far (docs/methods/flutter.md,
-- "Hodges & Pierce typical section", also gives 2.170212 / 0.644332 for the rational C(k)
-- approximation that third-party reproductions of the book's p-k figures use).
return {
  source = "D. H. Hodges, G. A. Pierce, 'Introduction to Structural Dynamics and " ..
           "Aeroelasticity', 2nd ed., Cambridge University Press, 2011, Sec. 5.3 and 5.5 " ..
           "(flutter examples with a = -1/5, e = -1/10, mu = 20, r^2 = 6/25, sigma = 2/5)",
  notes = "x_alpha = e - a = 0.1; r_alpha = (6/25)^(1/2) = 0.4899; omega_ratio = sigma.",
  dofs = "pitch-plunge",
  aero = "theodorsen",
  mu = 20,
  a = -1 / 5,
  x_alpha = 1 / 10,
  r_alpha = (6 / 25) ^ 0.5,
  omega_ratio = 2 / 5,
  zeta_h = 0,
  zeta_alpha = 0,
}
