-- wagner.rom: the Lua face of the ROM workflow (load solvers, records, signals, training, delay
-- selection, files, errors). Numbers are checked against independent values: Theodorsen's
-- harmonic loads, closed-form signal properties, a known nonlinear ARX system.
local wg = require "wagner"
local rom = wg.rom

local PI = math.pi
local function near(a, b, tol) return math.abs(a - b) <= tol end

local lee = { mu = 100, a = -0.5, x_alpha = 0.25, r_alpha = 0.5, omega_ratio = 0.2 }

describe("wagner.rom load solvers", function()
  it("the Wagner loads of harmonic pitch equal Theodorsen's with Jones' C(k) (Loads:drive)", function()
    local k, a, ds = 0.1, -0.5, 2 * PI / 0.1 / 200
    local L = rom.wagner_loads { a = a, ds = ds }
    local n = 200 * 40
    local Q = wg.mat.zeros(n, 2)
    for i = 1, n do Q:set(i, 2, 0.02 * math.sin(k * (i - 1) * ds)) end
    local F = L:drive(Q)
    -- Jones' C(k) and the pitch loads: Cl = [pi (i k + a k^2) + 2 pi C (1 + (1/2 - a) i k)] alpha
    local ik = wg.complex(0, k)
    local C = 1 - 0.165 * ik / (ik + 0.0455) - 0.335 * ik / (ik + 0.3)
    local Cl = PI * (ik + a * k * k) + 2 * PI * C * (1 + (0.5 - a) * ik)
    local amp = 0.02 * Cl:abs()
    local peak = 0
    for i = n - 200, n do peak = math.max(peak, math.abs(F(i, 1))) end
    assert.is_true(near(peak, amp, 2e-3 * amp), ("peak %.6g, Theodorsen %.6g"):format(peak, amp))
  end)

  it("refuses bad arguments with the function, the argument and the value", function()
    assert.error_matches(function() rom.wagner_loads { a = -0.5, ds = -1 } end, "wagner.rom.wagner_loads: .*ds.*%-1")
    assert.error_matches(function() rom.wagner_loads { a = -0.5 } end, "field 'ds'")
    assert.error_matches(function() rom.wagner_loads { a = -0.5, ds = 1, foo = 1 } end, "unknown option 'foo'")
    assert.error_matches(function() rom.lb_loads { a = 0, ds = 1 } end, "field 'params'")
    assert.error_matches(function() rom.lb_loads { params = wg.lb.naca0012 { mach = 0.3 }, a = 0, ds = 0 } end, "ds.*0")
    local L = rom.wagner_loads { a = -0.5, ds = 1 }
    assert.error_matches(function() L:step({ 1 }, { 0, 0 }) end, "Loads:step: bad argument #1.*q must have 2 values, got 1")
    assert.error_matches(function() L:drive(wg.mat.zeros(10, 3)) end, "Loads:drive: bad argument #1.*2 columns")
    L:close()
    assert.error_matches(function() L:info() end, "closed wagner.Loads")
  end)
end)

describe("wagner.rom structure and coupling", function()
  local sec = rom.section(lee)
  it("checks the section at construction", function()
    assert.error_matches(function() rom.section { mu = 0, a = 0, x_alpha = 0, r_alpha = 0.5, omega_ratio = 1 } end,
      "wagner.rom.section: .*'mu' must be > 0")
    assert.error_matches(function() rom.section { mu = 1, a = 0, x_alpha = 0, r_alpha = 0.5, omega_ratio = 1, bogus = 2 } end,
      "unknown option 'bogus'")
  end)
  it("in still air (huge mu) the Eq. (10) scheme converges to the in-vacuo oscillation at its order", function()
    -- uncoupled pitch (x_alpha = 0, no damping): omega / omega_alpha = 1 and no decay. The
    -- scheme's frequency error is second order in ds and its (numerical, dissipative) damping
    -- third order: halving ds divides them by 4 and 8.
    local vac = rom.section { mu = 1e12, a = 0, x_alpha = 0, r_alpha = 0.5, omega_ratio = 0.4 }
    local fe, g = {}, {}
    for i, ds in ipairs { 0.1, 0.05 } do
      local tr = vac:simulate { vstar = 2, loads = rom.wagner_loads { a = 0, ds = ds }, steps = math.floor(1000 / ds),
        alpha0 = 0.01, progress = false }
      fe[i] = rom.lco(tr, 2).freq_ratio - 1
      g[i] = rom.growth_rate(tr)
    end
    assert.is_true(math.abs(fe[2]) < 1e-4, "frequency error " .. fe[2])
    assert.is_true(fe[1] / fe[2] > 3.5 and fe[1] / fe[2] < 4.5, "frequency error ratio " .. fe[1] / fe[2])
    assert.is_true(g[1] < 0 and g[2] < 0 and g[1] / g[2] > 7 and g[1] / g[2] < 9, "damping ratio " .. g[1] / g[2])
  end)
  it("couple refuses mismatched matrices and names", function()
    local A, B = sec:matrices(5)
    local L = rom.wagner_loads { a = -0.5, ds = 1 }
    assert.error_matches(function() rom.couple { A = A, B = wg.mat.zeros(4, 3), loads = L, x0 = { 0, 0, 0, 0 }, steps = 10 } end,
      "B must be 4x2")
    assert.error_matches(function() rom.couple { A = A, B = B, loads = L, x0 = { 0, 0, 0 }, steps = 10 } end,
      "x0 must have 4 values")
    assert.error_matches(function() rom.couple { A = A, B = B, loads = L, x0 = { 0, 0, 0, 0 }, steps = 0 } end,
      "steps")
    assert.error_matches(function() rom.couple { A = A, B = B, loads = L, x0 = { 0, 0, 0, 0 }, steps = 5, names = { "a" } } end,
      "names")
  end)
end)

describe("wagner.rom signals", function()
  it("multisine has the requested peak and only the requested frequencies", function()
    local v = rom.signals.multisine { n = 4096, ds = 0.5, amp = 0.1, kmax = 0.4, components = 8 }
    local peak = 0
    for i = 1, 4096 do peak = math.max(peak, math.abs(v(i))) end
    assert.is_true(near(peak, 0.1, 1e-12))
    local t = wg.linspace(0, 0.5 * 4095, 4096)
    local s = wg.signal.spectrum(t, v)
    assert.is_true(s.freq_peak * 2 * PI <= 0.4 * 1.02)
  end)
  it("chirp's phase is k0 s + (k1 - k0) s^2 / (2 S)", function()
    local v = rom.signals.chirp { n = 1001, ds = 0.1, amp = 2, k0 = 0.1, k1 = 1 }
    local S = 100
    local s = 37.3
    local i = math.floor(s / 0.1 + 0.5) + 1
    s = (i - 1) * 0.1
    assert.is_true(near(v(i), 2 * math.sin(0.1 * s + 0.45 * s * s / S), 1e-12))
  end)
  it("3-2-1-1 has its levels and durations", function()
    local v = rom.signals.s3211 { n = 100, ds = 1, amp = 0.5, unit = 10 }
    assert.equal(0.5, v(1)); assert.equal(0.5, v(30)); assert.equal(-0.5, v(31)); assert.equal(-0.5, v(50))
    assert.equal(0.5, v(51)); assert.equal(-0.5, v(61)); assert.equal(0, v(71)); assert.equal(0, v(100))
  end)
  it("refuses bad signal options", function()
    assert.error_matches(function() rom.signals.chirp { n = 10, ds = 1, amp = 1, k0 = -1, k1 = 1 } end, "'k0' must be")
    assert.error_matches(function() rom.signals.multisine { n = 2, ds = 1, amp = 1, kmax = 1 } end, "'n' must be an integer >= 4")
  end)
end)

-- a known nonlinear ARX system: y_k = 0.5 y_{k-1} - 0.2 y_{k-2} + tanh(u_k) - 0.3 u_{k-1}^2
local function arx_record(n, seed)
  math.randomseed(seed)
  local U, Y = wg.mat.zeros(n, 1), wg.mat.zeros(n, 1)
  local lev = 0
  for k = 1, n do
    if (k - 1) % 7 == 0 then lev = 2 * math.random() - 1 end
    U:set(k, 1, lev)
  end
  for k = 3, n do
    Y:set(k, 1, 0.5 * Y(k - 1, 1) - 0.2 * Y(k - 2, 1) + math.tanh(U(k, 1)) - 0.3 * U(k - 1, 1) ^ 2)
  end
  return { u = U, y = Y, ds = 1 }
end

describe("wagner.rom training and files", function()
  local train, val = { arx_record(500, 1) }, { arx_record(500, 2) }

  it("delay-order search finds the true orders (m = 1, n = 2) of a known system", function()
    local best, all = rom.select_orders { records = train, validation = val, m = { 0, 1, 2 }, n = { 1, 2, 3 },
      sigmas = { 1, 2, 4 }, lambda = 1e-8, progress = false }
    assert.equal(9, #all)
    -- the true structure cannot be beaten by much; lower orders are clearly worse
    local e = {}
    for _, r in ipairs(all) do e[r.m .. "," .. r.n] = r.error end
    assert.is_true(e["1,2"] < 0.02, "error at the true orders " .. e["1,2"])
    assert.is_true(e["0,1"] > 5 * e["1,2"] and e["1,1"] > 5 * e["1,2"] and e["0,2"] > 5 * e["1,2"])
    assert.is_true(best.error <= e["1,2"])
    assert.is_true(best.m >= 1 and best.n >= 2)
  end)

  it("records from CSV (by header name) equal the data written", function()
    local path = os.tmpname()
    local f = assert(io.open(path, "w"))
    f:write("time,alpha,h,cl,cm\n")
    for k = 1, 20 do f:write(string.format("%d,%.17g,%.17g,%.17g,%.17g\n", k, 0.01 * k, -0.02 * k, 0.1 * k, -0.01 * k)) end
    f:close()
    local r = rom.read_csv(path, { u = { "h", "alpha" }, y = { "cl", "cm" }, ds = 0.5 })
    assert.equal(20, r.u:nrows())
    assert.equal(-0.02 * 7, r.u(7, 1)); assert.equal(0.01 * 7, r.u(7, 2)); assert.equal(-0.01 * 3, r.y(3, 2))
    assert.equal(0.5, r.ds)
    assert.error_matches(function() rom.read_csv(path, { u = { "q" }, y = { 4 }, ds = 1 }) end, "input column 'q' not found")
    assert.error_matches(function() rom.read_csv(path, { u = { 1 }, y = { 9 }, ds = 1 }) end, "output column 9 out of 1..5")
    os.remove(path)
  end)

  it("records from trajectories must be uniformly sampled", function()
    local sec = rom.section(lee)
    local tr = sec:simulate { vstar = 5, loads = rom.wagner_loads { a = -0.5, ds = 1 }, steps = 50, alpha0 = 0.01, progress = false }
    local r = rom.record(tr, { rates = true })
    assert.equal(51, r.u:nrows()); assert.equal(4, r.u:ncols()); assert.equal(2, r.y:ncols())
    assert.equal(1, r.ds); assert.is_true(r.rates)
    assert.error_matches(function() rom.record(tr, { from = 0 }) end,
      "wagner.rom.record: options 'from' and 'to' must be sample numbers in 1..51, got 0 and 51")
    assert.error_matches(function() rom.record(tr, { from = 10, to = 12 }) end,
      "needs at least 4 samples, got 3 %(from 10 to 12%)")
  end)

  it("refuses records that disagree with the network", function()
    local r2 = arx_record(50, 3)
    r2.ds = 2
    assert.error_matches(function() rom.train { records = { train[1], r2 }, m = 1, n = 1 } end, "record 2 was sampled at ds = 2")
    assert.error_matches(function() rom.narx_train({ train[1] }, { m = 1, ds = 1 }) end, "option 'n'")
    assert.error_matches(function() rom.narx_train({ {} }, { m = 1, n = 1, ds = 1 }) end, "record 1 needs matrices")
    assert.error_matches(function() rom.train { records = train, m = 1, n = 1, sigma = "wide" } end, "option 'sigma'")
    assert.error_matches(function() rom.train { records = train, m = 1, n = 1, centers = 10 } end,
      "wagner.rom.train: unknown option 'centers'")
    assert.error_matches(function() rom.select_orders { records = train, validation = val, mm = { 1 } } end,
      "wagner.rom.select_orders: unknown option 'mm'")
  end)

  it("files: a wrong format, version or size is refused naming the field", function()
    local net = rom.train { records = train, m = 1, n = 2, sigma = 2, linear = false }
    local t = net:to_table { note = "x" }
    t.version = 2
    assert.error_matches(function() rom.from_table(t) end, "unsupported version 2")
    t.version, t.format = 1, "other"
    assert.error_matches(function() rom.from_table(t) end, "not a wagner%-rom table")
    t.format = "wagner-rom"
    t.narx.m = 3
    assert.error_matches(function() rom.from_table(t) end, "network takes 4 inputs")
    t.narx.m = 1
    local back, meta = rom.from_table(t)
    assert.equal("x", meta.note)
    local P1, P2 = net:predict(val[1].u, val[1].y), back:predict(val[1].u, val[1].y)
    assert.equal(0, (P1 - P2):abs():max())
    net:close()
    assert.error_matches(function() net:info() end, "closed wagner.NARX")
    assert.error_matches(function() rom.load("/nonexistent/x.json") end, "cannot open")
  end)
end)

describe("a modal model coupled to a discrete-time aerodynamics block (wagner.rom.simulate)", function()
  -- The section's own M, B, K written in another basis, eta = Phi xi (xi: two "modal"
  -- coordinates mixing plunge and pitch), as a plain wagner.model.polynomial with no
  -- aerodynamics: M~ = Phi^T M Phi (likewise B, K), motion map T Phi, load map Phi^T P, and the
  -- pitch spring as an element on the channel alpha = Phi(2, :) xi with the absolute
  -- coefficient beta K_alpha. Nothing of the section is shared with the modal model but its
  -- matrices, so the same LCO out of both checks the block's maps and the element path.
  local lee_p = { mu = 100, a = -0.5, x_alpha = 0.25, r_alpha = 0.5, omega_ratio = 0.2 }
  local sec = rom.section(lee_p)
  local M, B, K = sec.model:matrices()
  local Phi = wg.mat.new { { 1.0, 0.4 }, { -0.3, 1.0 } }
  local Pt = Phi:t()
  local modal = wg.model.polynomial { M = Pt * M * Phi, B = Pt * B * Phi, K = Pt * K * Phi,
    Q = { wg.mat.zeros(2, 2) }, bref = 1, rho = 1 }
  local T0, P0 = rom.section_maps(2, 1)
  local beta = 3
  local ds = 0.25

  it("gives the section's LCO (cubic pitch spring, Wagner loads)", function()
    local V, steps = 6.6, 12000
    local ref = sec:simulate { vstar = V, loads = rom.wagner_loads { a = -0.5, ds = ds }, steps = steps,
      alpha0 = 0.05, springs = { alpha = { [3] = beta } }, progress = false }
    local cub = wg.nl.poly { a = { Phi(2, 1), Phi(2, 2) }, k = { 0, 0, beta * K(2, 2) } }
    -- x0: alpha0 = 0.05 rad, h0 = 0, i.e. xi0 = Phi^-1 (0, 0.05)
    local xi0 = Phi:solve(wg.mat.new { 0, 0.05 })
    local tr = rom.simulate { model = modal, loads = rom.wagner_loads { a = -0.5, ds = ds }, p = V, steps = steps,
      motion = T0 * Phi, load_map = Pt * P0, elements = { cub }, x0 = { xi0(1), xi0(2), 0, 0 }, progress = false }
    assert.same({ "q1", "q2", "q1_dot", "q2_dot", "cl", "cm" }, tr:names())
    local X, Xr = tr:states(), ref:states()
    local amax, emax = 0, 0
    for k = steps // 2, steps + 1 do
      local alpha = Phi(2, 1) * X(k, 1) + Phi(2, 2) * X(k, 2)
      amax = math.max(amax, math.abs(Xr(k, 2)))
      emax = math.max(emax, math.abs(alpha - Xr(k, 2)), math.abs(X(k, 6) - Xr(k, 6)))
    end
    assert.is_true(amax > 0.05, "an LCO of amplitude " .. amax)
    -- the same arithmetic up to rounding in another basis (LAPACK solves with other matrices)
    assert.is_true(emax <= 1e-8 * amax, ("max difference %.3g of %.3g"):format(emax, amax))
  end)

  it("flutters at the p-method's speed of the continuous section within the scheme's 0.5%", function()
    local p = wg.flutter.p(wg.model.section(lee_p), { V = wg.linspace(0.5, 8, 40) })
    local vp = p.flutter[1].V
    local function rate(V)
      local tr = rom.simulate { model = modal, loads = rom.wagner_loads { a = -0.5, ds = 1.5 }, p = V, steps = 3000,
        motion = T0 * Phi, load_map = Pt * P0, x0 = { 0.01, 0.01, 0, 0 }, progress = false }
      local g = rom.growth_rate(tr, "q1")
      tr:close()
      return g ~= g and -math.huge or g
    end
    local lo, hi = 6.0, 6.6
    assert.is_true(rate(lo) < 0 and rate(hi) > 0)
    while hi - lo > 1e-4 * hi do
      local mid = 0.5 * (lo + hi)
      if rate(mid) > 0 then hi = mid else lo = mid end
    end
    local v = 0.5 * (lo + hi)
    assert.is_true(math.abs(v - vp) <= 5e-3 * vp, ("modal %.5f, p-method %.5f"):format(v, vp))
  end)

  it("refuses a model without maps, aerodynamic elements and bad maps, naming them", function()
    local L = rom.wagner_loads { a = -0.5, ds = 1 }
    assert.error_matches(function() rom.simulate { model = modal, loads = L, p = 6, x0 = { 0, 0, 0, 0 }, steps = 5 } end,
      "wagner.rom.simulate: options 'motion' .* required for a polynomial model")
    assert.error_matches(function() rom.simulate { model = modal, loads = L, p = 6, x0 = { 0, 0, 0, 0 }, steps = 5,
      motion = wg.mat.zeros(2, 3), load_map = P0 } end, "motion map must be 2x2")
    assert.error_matches(function() rom.simulate { model = modal, loads = L, p = -1, x0 = { 0, 0, 0, 0 }, steps = 5,
      motion = T0, load_map = P0 } end, "option 'p' must be a finite number > 0")
    assert.error_matches(function() sec:simulate { vstar = 6, loads = L, steps = 5,
      elements = { wg.nl.stall { a = { 0, 1 }, d = { 1, 1 }, w = { 1, 1 }, c3 = 1 } } } end, "aerodynamic")
  end)
end)

describe("freeplay with a ROM block (wagner.rom.simulate)", function()
  -- Two limits of a freeplay pitch spring that have independent equivalents: a gap wider than
  -- any motion is no element at all, and a zero gap of stiffness K is the linear spring K
  -- (a poly element k1 = K). The element path must give both.
  local sec = rom.section { mu = 100, a = -0.5, x_alpha = 0.25, r_alpha = 0.5, omega_ratio = 0.2 }
  local function run(els)
    return sec:simulate { vstar = 5, loads = rom.wagner_loads { a = -0.5, ds = 0.5 }, steps = 2000,
      alpha0 = 0.02, elements = els, progress = false }:states()
  end
  it("a gap wider than the motion is no spring; a zero gap is a linear spring", function()
    local none = run {}
    local wide = run { wg.nl.freeplay { dof = "alpha", delta = 1, K = 1, relative = true } }
    assert.equal(0, (wide - none):abs():max())
    local zero = run { wg.nl.freeplay { dof = "alpha", delta = 0, K = 0.5, relative = true } }
    local lin = run { wg.nl.poly { dof = "alpha", k = { 0.5 }, relative = true } }
    local d = (zero - lin):abs():max()
    assert.is_true(d <= 1e-12, "freeplay with no gap against the linear spring: " .. d)
    -- and the spring acts: half the pitch stiffness again changes the response
    assert.is_true((lin - none):abs():max() > 1e-3)
  end)
end)
