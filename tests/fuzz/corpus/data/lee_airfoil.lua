-- The pitch-plunge airfoil of Lee, Jiang & Wong (1999) and Lee, Price & Wong (1999), as used
-- in Dimitriadis (J. Aircraft 45(3), 2008, Sec. V and appendix): incompressible
-- Wagner aerodynamics with Jones' two-lag approximation, no structural damping. Its linear
-- flutter speed is U* = V/(b omega_alpha) = 6.2851 (Lee et al.; 6.29 in Dimitriadis 2008).
-- Load it with  wagner.model.section(wagner.data.load("lee_airfoil")).
return {
  source = "B. H. K. Lee, L. Y. Jiang, Y. S. Wong, 'Flutter of an airfoil with a cubic restoring " ..
           "force', J. Fluids Struct. 13 (1999) 75-101; B. H. K. Lee, S. J. Price, Y. S. Wong, " ..
           "'Nonlinear aeroelastic analysis of airfoils: bifurcation and chaos', Prog. Aerospace " ..
           "Sci. 35 (1999) 205-334; G. Dimitriadis, J. Aircraft 45(3) (2008), Sec. V (Dimitriadis 2008)",
  notes = "mu = m/(pi rho b^2); a, x_alpha in semi-chords; r_alpha about the elastic axis / b; " ..
          "omega_ratio = omega_xi/omega_alpha. The cubic stiffness of the nonlinear studies " ..
          "(beta = 80 in pitch) is not part of the linear model.",
  dofs = "pitch-plunge",
  aero = "wagner",
  mu = 100,
  a = -0.5,
  x_alpha = 0.25,
  r_alpha = 0.5,
  omega_ratio = 0.2,
  zeta_h = 0,
  zeta_alpha = 0,
}
