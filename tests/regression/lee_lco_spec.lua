-- The Lee et al. pitch-plunge airfoil with cubic pitch stiffness beta_alpha = 80 (Dimitriadis 2008,
-- Dimitriadis 2008, Sec. V, Figs. 1-2), by time integration.
--
-- Published: a supercritical Hopf bifurcation at the linear flutter speed U*_L = 6.2851
-- (Lee et al. 1999; 6.29 in Dimitriadis 2008), and two stable LCO branches between U*/U*_L = 1.85 and
-- 2.35 (folds found by continuation), so that the jump near U*/U*_L = 2 seen in numerical
-- integration (Fig. 1) depends on the initial conditions. The LCO frequency drops from about
-- 0.06 to about 0.045 rad per unit of Lee's time U t / b at the jump (Fig. 2c).
-- Our time is omega_alpha t; a frequency per unit of U t / b is ours divided by U*.
local wg = require "wagner"

local UL_pub = 6.2851
local sec = wg.model.section(wg.data.load("lee_airfoil"))
local sys = wg.system(sec, { U = UL_pub, elements = { wg.nl.cubic { dof = "alpha", k3 = 80, relative = true } } })

local function lco(ratio, alpha0, method, T, tskip)
  sys:set("U", ratio * UL_pub)
  local tr = wg.ode.solve(sys, { x0 = { alpha = alpha0 }, t = T, method = method or "dop853",
                                 rtol = 1e-9, atol = 1e-12, dt = 0.05, progress = false })
  return tr:lco { state = "alpha", t_skip = tskip }
end

describe("Lee airfoil, beta_alpha = 80 (Dimitriadis 2008 Sec. V)", function()
  it("decays below U*_L and has LCOs growing as sqrt(U - U_H) above it, with U_H at the published U*_L", function()
    assert.equal("decayed", lco(0.98, 0.02, nil, 6000).kind)
    -- near a supercritical Hopf point the squared amplitude is linear in the speed; the line
    -- through the LCOs at 1.01 and 1.02 U*_L must cross zero at U*_L. Tolerance 0.1 %: the
    -- published value has 5 digits, and the curvature of A^2(mu) over the fit (the third point
    -- at 1.04 deviates from the line by 1.5 %) moves the intercept by about 0.02 %.
    local mu, a2 = {}, {}
    for i, ratio in ipairs { 1.01, 1.02, 1.04 } do
      local r = lco(ratio, 0.02, nil, 20000, 15000)
      assert.equal("lco", r.kind, r.reason)
      mu[i], a2[i] = ratio - 1, r.amp.alpha ^ 2
    end
    local slope = (a2[2] - a2[1]) / (mu[2] - mu[1])
    local mu0 = mu[1] - a2[1] / slope
    assert.is_true(math.abs(mu0) < 1e-3, string.format("Hopf point at U/U_L - 1 = %.2e", mu0))
    -- and the square-root law holds to the curvature of the branch (3 %)
    local pred = a2[1] + slope * (mu[3] - mu[1])
    assert.is_true(math.abs(a2[3] / pred - 1) < 0.03)
    -- the same near-onset LCO (1.02) by Dormand-Prince 5(4) and CVODE Adams: amplitudes within
    -- 1e-5 (the slowest-converging point: the transient decays over ~10^4 time units)
    local ref = lco(1.02, 0.02, "dop853", 20000, 15000)
    for _, m in ipairs { "dopri5", "cvode_adams" } do
      local r = lco(1.02, 0.02, m, 20000, 15000)
      assert.equal("lco", r.kind, m)
      assert.is_true(math.abs(r.amp.alpha / ref.amp.alpha - 1) < 1e-5, m)
    end
  end)

  it("agrees between Dormand-Prince 5(4), DOP853 and CVODE (BDF and Adams) on an LCO", function()
    -- the same LCO (U*/U*_L = 1.6) by four integrators at rtol 1e-9: amplitudes and periods
    -- within 1e-6 (each carries a global error of order 1e-8 over the run; the LCO analysis
    -- resolves the peaks to about 1e-9 at this sampling)
    local ref = lco(1.6, 0.1, "dop853", 2000)
    assert.equal("lco", ref.kind)
    for _, m in ipairs { "dopri5", "cvode_bdf", "cvode_adams" } do
      local r = lco(1.6, 0.1, m, 2000)
      assert.equal("lco", r.kind, m)
      assert.is_true(math.abs(r.amp.alpha / ref.amp.alpha - 1) < 1e-6, m)
      assert.is_true(math.abs(r.amp.h / ref.amp.h - 1) < 1e-6, m)
      assert.is_true(math.abs(r.period / ref.period - 1) < 1e-6, m)
    end
  end)

  it("jumps to the large-amplitude LCO near U*/U*_L = 2, depending on initial conditions", function()
    -- published bistable range 1.85 .. 2.35 (Dimitriadis 2008, from continuation); test at 1.7 (one
    -- LCO), 2.2 (two: which one depends on the start) and 2.5 (one, the upper branch), each
    -- 0.15 away from the published folds.
    local small_ic, large_ic = 0.01, 0.5
    local a, b = lco(1.7, small_ic, nil, 3000), lco(1.7, large_ic, nil, 3000)
    assert.equal("lco", a.kind)
    assert.is_true(math.abs(a.amp.alpha / b.amp.alpha - 1) < 1e-4)
    local lo, hi = lco(2.2, large_ic, nil, 4000), lco(2.2, small_ic, nil, 4000)
    assert.equal("lco", lo.kind)
    -- the same two LCOs from the same two starts by Dormand-Prince 5(4) and CVODE BDF (each
    -- integrator's own transient, so this checks that the basins are not an artefact of one
    -- method): amplitudes within 1e-5
    for _, m in ipairs { "dopri5", "cvode_bdf" } do
      local l2, h2 = lco(2.2, large_ic, m, 4000), lco(2.2, small_ic, m, 4000)
      assert.is_true(math.abs(l2.amp.alpha / lo.amp.alpha - 1) < 1e-5, m)
      assert.is_true(math.abs(h2.amp.alpha / hi.amp.alpha - 1) < 1e-5, m)
    end
    -- two different LCOs at the same speed: the upper one with a longer period
    assert.is_true(hi.amp.alpha > 1.08 * lo.amp.alpha)
    assert.is_true(hi.period > 1.2 * lo.period)
    -- Fig. 2c: frequency per unit of U t / b about 0.06 before the jump and 0.045 after
    local U = 2.2 * UL_pub
    local f_lo, f_hi = 2 * math.pi / lo.period / U, 2 * math.pi / hi.period / U
    assert.is_true(f_lo > 0.055 and f_lo < 0.07, f_lo)
    assert.is_true(f_hi > 0.04 and f_hi < 0.05, f_hi)
    local c, d = lco(2.5, small_ic, nil, 3000), lco(2.5, large_ic, nil, 3000)
    assert.equal("lco", c.kind)
    assert.is_true(math.abs(c.amp.alpha / d.amp.alpha - 1) < 1e-3)
    assert.is_true(math.abs(c.period / hi.period - 1) < 0.2)
  end)
end)
