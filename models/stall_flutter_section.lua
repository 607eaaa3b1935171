-- A pitch-plunge section in stall-limited flutter for the recursive RBF ROM workflow of Zhang et al. 2012
-- (Zhang, Wang, Ye & Quan, AIAA J. 50(5), 2012). The structure is the seed's first test case
-- (Sec. IV.B, from Thomas, Dowell & Hall: a = -0.6, x_alpha = 0.25, r_alpha^2 = 0.75,
-- omega_h/omega_alpha = 0.5, mu = 75); the aerodynamics is not the seed's transonic Euler
-- solution but the Leishman-Beddoes dynamic-stall model of a NACA 0012 at M = 0.3 (wagner.lb,
-- constants of Leishman & Beddoes 1989), about a mean incidence of 12 deg at which the springs
-- are unloaded. Flutter sets in near U* = 6.7 and the dynamic stall of the pitch oscillation
-- limits it to an LCO whose amplitude grows with U* (about 3 deg at 6.7, 5.6 deg at 7.2).
-- U* = V / (b omega_alpha); the seed's V* = U* / sqrt(mu).
-- The choice of case is Wagner's (docs/methods/rbf-roms.md), not a published configuration.
return {
  source = "structure: W. Zhang et al., AIAA J. 50(5) (2012) Sec. IV.B (Zhang et al. 2012), after " ..
           "J. P. Thomas, E. H. Dowell, K. C. Hall, AIAA J. 40(4) (2002); aerodynamics: " ..
           "J. G. Leishman, T. S. Beddoes, J. AHS 34(3) (1989), NACA 0012 constants at M = 0.3",
  section = { mu = 75, a = -0.6, x_alpha = 0.25, r_alpha = 0.86602540378443865 --[[ sqrt(0.75) ]], omega_ratio = 0.5,
              zeta_h = 0, zeta_alpha = 0 },
  mach = 0.3,
  alpha_mean = 0.20943951023931953, -- 12 deg
  ds = 1.0,            -- semi-chords per step: about 60 steps per LCO cycle
  -- angles in rad
  -- the self-excited training signal of seed Sec. IV.B
  train = {
    sub = { vstar = 6.2, alpha0 = 0.13962634015954636 --[[ 8 deg ]], steps = 2000 },   -- decays from a large perturbation
    sup = { vstar = 7.3, alpha0 = 0.0087266462599716477 --[[ 0.5 deg ]], steps = 4000 }, -- grows from a small one into the LCO
  },
  network = { m = 5, n = 5, method = "kmeans", centres = 800, lambda = 1e-8, linear = "auto",
              sigmas = { 4, 8, 16 } },
  select_vstars = { 6.85, 7.15 },                 -- closed-loop model selection
  sweep_vstars = { 6.8, 6.9, 7.0, 7.1, 7.2 },      -- the comparison (not used for selection)
  sweep = { steps = 10000, alpha0 = 0.052359877559829887 --[[ 3 deg ]], t_skip = 0.7 },
}
