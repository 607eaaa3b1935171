-- NATA: the Texas A&M Nonlinear Aeroelastic Test Apparatus, a rigid wing on a plunging
-- carriage with pitch and plunge springs, as modelled in
--
--   [AG13]  A. Abdelkefi, M. Ghommem, "Model Reduction of Nonlinear Aeroelastic Systems
--           Experiencing Hopf Bifurcation", J. Modeling, Simulation, Identification, and Control
--           1 (2013) 57-77: Eqs. 1-9 and Table 1; linear flutter (Hopf) at 9.12 m/s;
--   [SKT00] T. W. Strganac, J. Ko, D. E. Thompson, "Identification and Control of Limit Cycle
--           Oscillations in Aeroelastic Systems", J. Guidance, Control, and Dynamics 23(6) (2000)
--           1127-1133, and J. Ko, T. W. Strganac, A. J. Kurdila, "Stability and control of a
--           structurally nonlinear aeroelastic system", J. Guidance, Control, and Dynamics 21(5)
--           (1998) 718-725: the apparatus and its identified parameters;
--   [GNH10] M. Ghommem, A. H. Nayfeh, M. R. Hajj, "Control of Limit Cycle Oscillations of a
--           Two-Dimensional Aeroelastic System", Mathematical Problems in Engineering 2010,
--           782457: the same model and parameter table as [AG13].
--
-- The seed's copy of Table 1 lacks I_alpha, c_l_alpha, c_m_alpha and c_s. I_alpha, c_l_alpha
-- and c_m_alpha below are those of [SKT00] as tabulated in [GNH10] (recalled for this file: the
-- search index held none of these papers' tables; a second search in issue 3, by the exact
-- Table 1 numbers and the k_alpha polynomial, found no copy either). They are confirmed by
-- the seed itself: with
-- them the linearised model of [AG13] Eqs. 8-9 goes unstable at 9.1245 m/s, the published
-- 9.12 m/s; the flutter speed moves by 0.13 m/s per 0.001 kg m^2 of I_alpha, so the published
-- figure pins I_alpha to +-0.00004 kg m^2 around the value used. With c_l_alpha = 2 pi instead
-- of 6.28 the speed is 9.1223 m/s: the spread of the published parameter sets is 0.002 m/s.
--
-- Span: [AG13] Eqs. 2-3 write L = rho U^2 b c_l_alpha alpha_eff (no span), and 9.12 m/s is for
-- that form; [SKT00] include the span s = 0.6 m, with which the same numbers flutter at
-- 11.58 m/s. wagner.model.nata's `span` field (default 1) selects between them.
--
-- `params` are the SI values for wagner.model.nata(params) (the constructor's defaults);
-- `nonlinear` keeps the coefficients of the nonlinear springs and stall model for the issue that
-- adds them. Data file: loaded with wagner.data.load("nata"), no code runs.

local b, a = 0.135, -0.6847
local m_W, x_alpha = 2.049, 0.331
local c_l_alpha = 6.28

return {
  name = "nata",
  title = "Texas A&M Nonlinear Aeroelastic Test Apparatus (pitch-plunge wing), linearised",
  references = {
    AG13 = "A. Abdelkefi, M. Ghommem, Model Reduction of Nonlinear Aeroelastic Systems "
        .. "Experiencing Hopf Bifurcation, JMSIC 1 (2013) 57-77",
    SKT00 = "T. W. Strganac, J. Ko, D. E. Thompson, Identification and Control of Limit Cycle "
         .. "Oscillations in Aeroelastic Systems, JGCD 23(6) (2000) 1127-1133",
    KSK98 = "J. Ko, T. W. Strganac, A. J. Kurdila, Stability and Control of a Structurally "
         .. "Nonlinear Aeroelastic System, JGCD 21(5) (1998) 718-725",
    GNH10 = "M. Ghommem, A. H. Nayfeh, M. R. Hajj, Control of Limit Cycle Oscillations of a "
         .. "Two-Dimensional Aeroelastic System, Math. Probl. Eng. 2010, 782457",
  },
  provenance = {
    b = "AG13 Table 1", a = "AG13 Table 1", m_W = "AG13 Table 1", m_T = "AG13 Table 1",
    x_alpha = "AG13 Table 1 (= (0.0873 - (b + a b)) / b, SKT00)", c_h = "AG13 Table 1",
    c_alpha = "AG13 Table 1", k_h = "AG13 Table 1 (k_h0)", k_alpha = "AG13 Table 1 (k_alpha0)",
    I_alpha = "SKT00 via GNH10: 0.0517 + m_W x_alpha^2 b^2",
    c_l_alpha = "SKT00 via GNH10", c_m_alpha = "SKT00 via GNH10: (1/2 + a) c_l_alpha",
    span = "AG13 Eqs. 2-3 (none)",
  },
  params = { -- SI
    b = b,                  -- m, semi-chord
    a = a,                  -- elastic axis aft of mid-chord, semi-chords
    m_W = m_W,              -- kg, wing
    m_T = 12.387,           -- kg, wing and carriage
    x_alpha = x_alpha,      -- centre of mass aft of the elastic axis, semi-chords
    I_alpha = 0.0517 + m_W * x_alpha * x_alpha * b * b, -- kg m^2, about the elastic axis
    c_h = 27.43,            -- kg/s
    c_alpha = 0.036,        -- kg m^2/s
    k_h = 2844.4,           -- N/m
    k_alpha = 6.833,        -- N m/rad
    c_l_alpha = c_l_alpha,  -- per rad
    c_m_alpha = (0.5 + a) * c_l_alpha, -- per rad, about the elastic axis
    span = 1,               -- m (none, as in AG13)
  },
  rho = 1.225,              -- kg/m^3, the density of AG13 Table 1 (an analysis parameter)
  nonlinear = {
    -- pitch spring k_alpha(alpha) = sum_i k_alpha_poly[i+1] alpha^i (N m/rad), identified on the
    -- apparatus [SKT00, GNH10]; AG13 Eq. 5 keeps k_alpha0 and the cubic-moment term k_alpha2
    k_alpha_poly = { 6.833, 9.967, 667.685, 26.569, -5087.931 },
    k_alpha2 = 667.685,
    -- plunge spring k_h(h) = k_h0 + k_h2 h^2 (AG13 Eq. 6) and the stall model
    -- L = rho U^2 b c_l_alpha (alpha_eff - c_s alpha_eff^3) (AG13 Eqs. 2-3): the values of k_h2
    -- and c_s are missing from the seed's copy of Table 1 and were not recovered here
    k_h0 = 2844.4,
    missing = { "k_h2", "c_s" },
  },
  published = {
    flutter_speed = 9.12,   -- m/s, AG13 Sec. 2, Fig. 2 (rho = 1.225 kg/m^3)
  },
}
