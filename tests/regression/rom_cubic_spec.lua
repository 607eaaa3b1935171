-- Structural nonlinearity with the ROM coupling: the Lee et al. airfoil with the cubic pitch
-- spring K_alpha (alpha + 80 alpha^3) of Dimitriadis 2008 Fig. 2 (the flagship case), its aerodynamics
-- (a) the discrete Wagner load solver and (b) a recursive RBF network trained on that solver's
-- self-excited responses of the LINEAR section, both coupled by Zhang et al.'s (2012) Eq. (10) with the
-- spring in the extrapolated "nonlinear load" (wagner.rom.couple, springs).
--
-- Independent reference: the LCO branch of the continuous 8-state model by shooting
-- (wagner.cont.lco), at U*/U*_L = 1.2, 1.5 and 1.8 (pitch amplitudes 4.7, 8.1, 11.1 deg).
--
-- Tolerances. (a) The coupling is second order in ds: at ds = 0.25 (about 660 steps per cycle)
-- the amplitudes must be within 0.1% of shooting (measured 0.02-0.06%), and halving ds from 0.5
-- must divide the error by 3 to 5. (b) The network, with its delay orders chosen on held-out
-- data among m = 2..4, n = 2..3, must reproduce the full-order discrete model at its training
-- step ds = 1.5 within 0.1% in amplitude and frequency, although its training responses reach
-- only 0.05 rad and the LCOs go to 0.19 rad, and so lie within 1.5% of shooting (the
-- discretisation error of ds = 1.5 is 0.5-1.3%).
local wg = require "wagner"

local lee = wg.data.load("lee_airfoil")
local UL = 6.285092
local ratios = { 1.2, 1.5, 1.8 }
local spring = { alpha = { [3] = 80 } }
local sec = wg.rom.section { mu = lee.mu, a = lee.a, x_alpha = lee.x_alpha, r_alpha = lee.r_alpha,
  omega_ratio = lee.omega_ratio }

-- shooting on the continuous model
local model = wg.model.section(lee)
local sys = model:system { U = UL, elements = { wg.nl.cubic { dof = "alpha", k3 = 80, relative = true } } }
local hopf = wg.cont.hopf(sys, { param = "U", near = UL })
local uz = {}
for i, r in ipairs(ratios) do uz[i] = r * UL end
local branch = wg.cont.lco(sys, hopf, { pmax = 2.0 * UL, uz = uz, progress = false })
local ref = {}
for _, sp in ipairs(branch:special()) do
  if sp.label == "UZ" then ref[#ref + 1] = { alpha = sp.amp.alpha, h = sp.amp.h, freq = 2 * math.pi / sp.T } end
end
assert(#ref == 3, "expected three UZ points on the stable branch")

local function sweep(loads, steps)
  local v = {}
  for i, r in ipairs(ratios) do v[i] = r * UL end
  return wg.rom.sweep { section = sec, loads = loads, vstars = v, steps = steps, alpha0 = 0.05, springs = spring }
end

describe("ROM coupling with a cubic structural spring (Lee airfoil, beta_alpha = 80)", function()
  it("the discrete Wagner model converges to the shooting branch at second order", function()
    local err = {}
    for j, ds in ipairs { 0.5, 0.25 } do
      local rows = sweep(wg.rom.wagner_loads { a = lee.a, ds = ds }, math.floor(6000 / ds))
      err[j] = 0
      for i, r in ipairs(rows) do
        assert.equal("lco", r.kind)
        err[j] = math.max(err[j], math.abs(r.amp_alpha / ref[i].alpha - 1), math.abs(r.amp_h / ref[i].h - 1))
      end
    end
    assert.is_true(err[2] <= 1e-3, "ds = 0.25: " .. err[2])
    assert.is_true(err[1] / err[2] > 3 and err[1] / err[2] < 5, "error ratio " .. err[1] / err[2])
  end)

  it("a network trained on the linear section's responses predicts the nonlinear LCOs", function()
    local ds = 1.5
    local full = wg.rom.wagner_loads { a = lee.a, ds = ds }
    local recs = wg.rom.self_excited { section = sec, loads = full,
      sub = { vstar = 5.5, alpha0 = 0.05, steps = 1000 },
      sup = { vstar = 7.0, alpha0 = 0.002, steps = 2000, stop_alpha = 0.05 } }
    local val = wg.rom.self_excited { section = sec, loads = full, sub = { vstar = 6.0, alpha0 = 0.03, steps = 500 } }
    local best = wg.rom.select_orders { records = recs, validation = val, m = { 2, 3, 4 }, n = { 2, 3 },
      sigmas = { 8 }, linear = true, progress = false }
    local net = wg.rom.train { records = recs, validation = val, m = best.m, n = best.n, sigma = 8, linear = true }
    local f, r = sweep(full, 4000), sweep(net:loads(), 4000)
    for i = 1, #ratios do
      assert.is_true(math.abs(r[i].amp_alpha / f[i].amp_alpha - 1) <= 1e-3, "pitch, U*/U*_L = " .. ratios[i])
      assert.is_true(math.abs(r[i].amp_h / f[i].amp_h - 1) <= 1e-3, "plunge, U*/U*_L = " .. ratios[i])
      assert.is_true(math.abs(r[i].freq_ratio / f[i].freq_ratio - 1) <= 1e-3, "frequency, U*/U*_L = " .. ratios[i])
      assert.is_true(math.abs(r[i].amp_alpha / ref[i].alpha - 1) <= 0.015, "pitch against shooting")
      assert.is_true(math.abs(r[i].amp_h / ref[i].h - 1) <= 0.015, "plunge against shooting")
      assert.is_true(math.abs(r[i].freq_ratio / ref[i].freq - 1) <= 0.015, "frequency against shooting")
    end
  end)
end)
