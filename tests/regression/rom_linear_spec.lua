-- The linear check of Zhang et al. 2012 (Zhang, Wang, Ye & Quan, AIAA J. 50(5), 2012): a recursive RBF
-- network trained on a linear aerodynamic model must give that model's flutter speed.
--
-- Model: the Lee et al. pitch-plunge airfoil (models/lee_airfoil.lua: mu = 100, a = -1/2,
-- x_alpha = 1/4, r_alpha = 1/2, omega_h/omega_alpha = 0.2) with Wagner's function in Jones'
-- two-lag form. Reference: the p-method (wagner.flutter.p, eigenvalues of the continuous
-- 8-state model), U*_L = 6.2851 (Lee, Jiang & Wong 1999; tests/regression/flutter_sections_spec.lua).
--
-- Full-order model: the structure coupled with the discrete Wagner load solver by seed Eq. (10)
-- at ds = 1.5 semi-chords (about 44 steps per flutter cycle; the seed asks for 30-50).
-- Training: seed Sec. IV.B's self-excited signal: a decaying response at V* = 5.5 from
-- alpha0 = 0.05 rad and a growing one at V* = 7.0 from 0.002 rad cut at 0.06 rad; delays m = 2,
-- n = 2 (not an exact representation of the Wagner lags: that needs m = 4, see
-- docs/methods/rbf-roms.md), spread chosen on a held-out response at V* = 6.
--
-- Tolerances. The ROM's flutter speed must match the p-method's within 1% (the seed's
-- requirement); it differs by the time discretisation of the coupling (-0.32% for the
-- full-order model at this step, second order in ds) and by the network's error, so also
-- the full-order discrete model's flutter speed is checked within 0.5% of the p-method and
-- the ROM within 0.1% of the full-order discrete model.
local wg = require "wagner"

local lee = wg.data.load("lee_airfoil")
local sec = wg.rom.section { mu = lee.mu, a = lee.a, x_alpha = lee.x_alpha, r_alpha = lee.r_alpha,
  omega_ratio = lee.omega_ratio }
local ds = 1.5
local full = wg.rom.wagner_loads { a = lee.a, ds = ds }

describe("recursive RBF ROM trained on linear (Wagner) aerodynamics", function()
  local recs = wg.rom.self_excited { section = sec, loads = full,
    sub = { vstar = 5.5, alpha0 = 0.05, steps = 1000 },
    sup = { vstar = 7.0, alpha0 = 0.002, steps = 2000, stop_alpha = 0.06 } }
  local val = wg.rom.self_excited { section = sec, loads = full,
    sub = { vstar = 6.0, alpha0 = 0.03, steps = 500 } }
  local net, rep = wg.rom.train { records = recs, validation = val, m = 2, n = 2 }

  it("reproduces its training data and a held-out response in free run", function()
    -- free-run relative RMS error (RMS of the load error over the RMS swing of the load)
    assert.is_true(net:error(recs) < 0.01, "training free-run error " .. net:error(recs))
    assert.is_true(rep.error < 0.01, "held-out free-run error " .. rep.error)
    -- and on a response the network has never seen, at another speed and amplitude
    local other = wg.rom.self_excited { section = sec, loads = full,
      sub = { vstar = 6.8, alpha0 = 0.02, steps = 400 } }
    assert.is_true(net:error(other) < 0.02, "free-run error at V* = 6.8: " .. net:error(other))
  end)

  it("gives the p-method's flutter speed within 1%", function()
    local p = wg.flutter.p(wg.model.section(lee), { V = wg.linspace(0.5, 8, 40) })
    local vp = p.flutter[1].V
    local vfull = wg.rom.flutter_speed { section = sec, loads = full, lo = 6.0, hi = 6.6, steps = 3000 }
    local vrom = wg.rom.flutter_speed { section = sec, loads = net:loads(), lo = 6.0, hi = 6.6, steps = 3000 }
    assert.is_true(math.abs(vfull - vp) <= 5e-3 * vp, ("full-order %.5f, p-method %.5f"):format(vfull, vp))
    assert.is_true(math.abs(vrom - vfull) <= 1e-3 * vfull, ("ROM %.5f, full-order %.5f"):format(vrom, vfull))
    assert.is_true(math.abs(vrom - vp) <= 1e-2 * vp, ("ROM %.5f, p-method %.5f"):format(vrom, vp))
  end)

  it("saves and loads bit for bit, with its metadata", function()
    local path = os.tmpname()
    net:save(path, { model = "lee_airfoil", vstars = { 5.5, 7.0 } })
    local back, meta = wg.rom.load(path)
    os.remove(path)
    local P1 = net:predict(val[1].u, val[1].y)
    local P2 = back:predict(val[1].u, val[1].y)
    assert.equal(0, (P1 - P2):abs():max())
    assert.equal("lee_airfoil", meta.model)
    assert.equal(7.0, meta.vstars[2])
    -- the training record of the network went with it: speeds, amplitudes, delays, step
    local tr = meta.training
    assert.equal(5.5, tr.records[1].vstar); assert.equal(0.05, tr.records[1].alpha0)
    assert.equal(7.0, tr.records[2].vstar); assert.equal("wagner", tr.records[2].loads)
    assert.equal(2, tr.m); assert.equal(2, tr.n); assert.equal(ds, tr.ds)
    assert.equal(rep.sigma, tr.sigma)
    assert.same(tr, wg.rom.training(back))
    local i1, i2 = net:info(), back:info()
    for _, k in ipairs { "m", "n", "ds", "inputs", "outputs", "centres", "sigma", "rates", "linear" } do
      assert.equal(i1[k], i2[k], k)
    end
  end)
end)
