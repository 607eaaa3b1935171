-- A nonlinear element on a Nastran modal model: the Goland wing (models/goland/goland.op4,
-- strip-theory Theodorsen aerodynamics), its Q(ik) fitted by Roger's approximation with four
-- lags (Dimitriadis 2008 Eqs. 49-52), and a hardening cubic spring on a combination of modal
-- coordinates (u = q2 + 0.3 q3, a twist-like combination of the two torsion modes, as Dimitriadis 2008
-- Eq. 53 puts a spring on a combination of nodal rotations through the modal matrix).
--
-- Independent references: the linear flutter point of the same state space by the p-method
-- (137.0 m/s at 70.06 rad/s; published 137 m/s at 70 rad/s, tests/regression/goland_flutter_spec
-- .lua), and the theory of a Hopf bifurcation: a cubic hardening spring makes it supercritical,
-- so LCOs exist just above the flutter speed with amplitude^2 linear in V - V_F and frequency
-- tending to the flutter frequency.
local wg = require "wagner"

describe("Goland wing with a cubic spring on a modal combination", function()
  local d = wg.data.load("goland/goland")
  local dir = wg.data.models_dir() .. "/goland"
  local model = wg.model.from_op4 { file = dir .. "/goland.op4", k = d.k, bref = d.bref }
  local kfit = {}
  for _, k in ipairs(d.k) do if k <= 2 then kfit[#kfit + 1] = k end end
  local rm = wg.rfa.fit(model, { k = kfit, method = "roger", nlags = 4, optimize = true, exact_k0 = true }):model(model)
  local lin = wg.flutter.p(rm, { V = wg.linspace(100, 160, 61), rho = 1.225 })
  local VF, wF = lin.flutter[1].V, lin.flutter[1].omega
  local sys = wg.system(rm, { U = VF, rho = 1.225, elements = {
    wg.nl.cubic { a = { 0, 1, 0.3, 0 }, k3 = 200, relative = true, name = "twist" } } })

  local function lco(ratio)
    sys:set("U", ratio * VF)
    local tr = wg.ode.solve(sys, { x0 = { q2 = 0.01 }, t = 60, method = "dop853", rtol = 1e-8,
                                   atol = 1e-12, dt = 0.002, progress = false })
    return tr:lco { state = "q2" }
  end

  it("composes 24 states (4 modes, 16 lag states) and flutters where published", function()
    assert.equal(24, (sys:size()))
    assert.is_true(math.abs(VF - 137) < 0.01 * 137)
    assert.is_true(math.abs(wF - 70) < 0.01 * 70)
  end)

  it("has a supercritical Hopf bifurcation at the linear flutter point", function()
    assert.equal("decayed", lco(0.98).kind)
    local r1, r2 = lco(1.02), lco(1.04)
    assert.equal("lco", r1.kind, r1.reason)
    assert.equal("lco", r2.kind, r2.reason)
    -- amplitude^2 linear in V: the line through 1.02 and 1.04 meets zero at V_F; 0.3 % (the
    -- curvature of the branch over the fit moves the intercept by about 0.1 %)
    local a1, a2 = r1.amp.q2 ^ 2, r2.amp.q2 ^ 2
    local mu0 = 0.02 - a1 * (0.04 - 0.02) / (a2 - a1)
    assert.is_true(math.abs(mu0) < 3e-3, string.format("Hopf at V/V_F - 1 = %.2e", mu0))
    -- the LCO frequency extrapolates to the flutter frequency (0.2 %)
    local w1, w2 = 2 * math.pi / r1.period, 2 * math.pi / r2.period
    local w0 = w1 - (w2 - w1) * (0.02 - 0) / (0.04 - 0.02)
    assert.is_true(math.abs(w0 / wF - 1) < 2e-3, string.format("omega at onset %.4f, flutter %.4f", w0, wF))
  end)
end)
