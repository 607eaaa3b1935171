-- BACT: NASA Langley's Benchmark Active Controls Technology wind-tunnel model (a rigid
-- rectangular wing, NACA 0012, 16 in chord, 32 in span, on the pitch-and-plunge apparatus, with
-- a trailing-edge control surface), as the plunge-pitch section of
--
--   [L98] G. Looye, "Basics of Aeroelasticity and Flutter Analysis", DLR Oberpfaffenhofen lecture,
--         1998: equations of motion, torsional divergence, control reversal, and the
--         BACT numbers qD = 3000 / (3.556 * 1.333 * 1.490) = 424.8 psf = 20.34 kPa and
--         qR = 169 kPa;
--   [W96] M. R. Waszak, "Modeling the Benchmark Active Control Technology Wind-Tunnel Model for
--         Application to Flutter Suppression", AIAA-96-3437, 1996 (Looye's source).
--
-- Provenance of each number (field `provenance` below):
--   "L98"   printed in Looye 1998 (K_theta, S, c, CM_alpha and the two published pressures);
--   "W96?"  Waszak's value as recalled for this file; the seed's copy has no table of them and
--           the original could not be consulted here. They do not enter q_D at all, and enter
--           q_R only through CL_alpha and CL_delta, whose ratio the seed's q_R then fixes
--           together with CMAC_delta (below). Check them against W96 Tables 1-2 before using
--           the dynamic model for anything quantitative. A later search (issue 3) still found
--           no copy of W96's tables (stored copies of AIAA-96-3437 / NTRS 20040110943 hold only
--           the abstract and introduction). What was found, and what it does and does not show:
--           * seed-internal ("L98 freq."): the seed's robust-flutter slides take as nominal
--             omega_h = 21.0 rad/s and omega_p = 32.7 rad/s (and zeta_h = zeta_p = 0.01 as the
--             centre of an uncertainty range, an illustration, not necessarily W96's values).
--             With K_theta = 3000 (L98) the recalled numbers give sqrt(K_h/m) = 21.018 and
--             sqrt(K_theta/I_theta) = 32.733 rad/s (coupled in vacuo: 21.018, 32.733), so the
--             seed pins K_h/m to 438.9..443.1 (recalled 441.8) and I_theta to 2.797..2.814
--             slug ft^2 (recalled 2.80): the ratios are confirmed to three figures, m, K_h and
--             the damping ratios individually are not;
--           * a different model on the same mount: the NACA 0012 Benchmark Models wing on the
--             pitch-and-plunge apparatus (J. A. Rivera Jr. et al., NASA TM-104211, 1992, and
--             R. M. Bennett, "Test cases for flutter of the Benchmark Models rectangular wings on
--             the Pitch and Plunge Apparatus", RTO compilation ADP010713), as transcribed in
--             G. Dimitriadis' SDPMflut example flutter_SDPM_NACA0012.py (code index): m = 6.01
--             slug, I_alpha = 2.78 slug ft^2, K_h = 2659 lbf/ft, K_alpha = 2897 ft lbf/rad,
--             3.36 / 5.20 Hz. BACT is that wing with control surfaces and their hardware, so
--             its values differ (here 6.08, 2.80, 2686, 3000; 3.345 / 5.210 Hz); the
--             comparison shows the recalled values are of the right size, not that they are
--             W96's;
--   "0"     not given by either source as used here: the rate derivatives (Looye: "the BACT
--           model principally has a steady aerodynamic model, except for the alpha-dot terms";
--           their values are not printed) default to zero, and so does l;
--   "L98 qR" reconstructed: the seed prints qR = 169 kPa and its formula
--           qR = -K_theta / (S c) * CL_delta / (CL_alpha * CMAC_delta) but not CMAC_delta;
--           with the numbers above, qR = 169 kPa gives CMAC_delta = -0.02464, kept to three
--           figures as -0.0246 (which gives 169.3 kPa).
--
-- The model's moments are about the pitch axis, so it takes CM_delta about the pitch axis:
--   CM_delta = CMAC_delta + CL_delta * l_ac / c,  l_ac / c = CM_alpha / CL_alpha
-- (l_ac: the aerodynamic centre's distance ahead of the pitch axis, from CM_alpha = CL_alpha
-- l_ac / c), which is what makes Looye's reversal formula and the general one agree.
--
-- `source` holds the numbers in the units of the sources (slug, ft, lbf, rad); `params` the SI
-- values for wagner.model.bact(params) (they are the constructor's defaults). Data file: loaded
-- with wagner.data.load("bact"), no code runs.

local ft, lbf = 0.3048, 4.4482216152605
local slug = lbf / ft
local psf = lbf / (ft * ft)

local source = {
  m = 6.08,            -- slug
  I_theta = 2.80,      -- slug ft^2, about the pitch axis
  s_htheta = 0.0142,   -- slug ft
  K_h = 2686,          -- lbf / ft
  K_theta = 3000,      -- ft lbf / rad
  zeta_h = 0.0014,
  zeta_theta = 0.001,
  S = 3.556,           -- ft^2
  c = 1.333,           -- ft
  CL_alpha = 4.584,    -- per rad
  CM_alpha = 1.490,    -- per rad, about the pitch axis
  CL_delta = 0.63,     -- per rad of trailing-edge deflection
  CMAC_delta = -0.0246, -- per rad, about the aerodynamic centre
}

return {
  name = "bact",
  title = "Benchmark Active Controls Technology wind-tunnel model (plunge, pitch, trailing-edge control)",
  references = {
    L98 = "G. Looye, Basics of Aeroelasticity and Flutter Analysis, DLR lecture, 1998",
    W96 = "M. R. Waszak, Modeling the Benchmark Active Control Technology Wind-Tunnel Model for "
       .. "Application to Flutter Suppression, AIAA-96-3437, 1996",
  },
  source_units = "slug, ft, lbf, rad",
  source = source,
  provenance = {
    m = "W96?", I_theta = "W96? (L98 freq.)", s_htheta = "W96?", K_h = "W96? (K_h/m: L98 freq.)",
    K_theta = "L98",
    zeta_h = "W96?", zeta_theta = "W96?", S = "L98", c = "L98", l = "0",
    CL_alpha = "W96?", CM_alpha = "L98", CL_alphadot = "0", CM_alphadot = "0", CL_q = "0",
    CM_q = "0", CL_delta = "W96?", CMAC_delta = "L98 qR", CM_delta = "derived",
  },
  params = { -- SI
    m = source.m * slug,
    I_theta = source.I_theta * slug * ft * ft,
    s_htheta = source.s_htheta * slug * ft,
    K_h = source.K_h * lbf / ft,
    K_theta = source.K_theta * lbf * ft,
    zeta_h = source.zeta_h,
    zeta_theta = source.zeta_theta,
    S = source.S * ft * ft,
    c = source.c * ft,
    l = 0,
    CL_alpha = source.CL_alpha,
    CM_alpha = source.CM_alpha,
    CL_alphadot = 0,
    CM_alphadot = 0,
    CL_q = 0,
    CM_q = 0,
    CL_delta = source.CL_delta,
    CM_delta = source.CMAC_delta + source.CL_delta * source.CM_alpha / source.CL_alpha,
  },
  published = { -- [L98]
    q_D_psf = 424.8,
    q_D_Pa = 20.34e3,
    q_R_Pa = 169e3,
    psf_in_Pa = psf,
  },
}
