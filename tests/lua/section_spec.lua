-- Typical-section models (wagner.model.section) and the incompressible aerodynamics
-- (wagner.aero.*), checked against published tables, hand derivations written out here,
-- the quickstart's independent hand-derived matrices, and the frequency-domain / time-domain
-- consistency of one model; and the exact error message for each kind of bad input.
local wg = require "wagner"
local C = wg.complex
local I = C(0, 1)
local pi = math.pi

local function cabs(z)
  if type(z) == "number" then return math.abs(z) end
  return math.sqrt(z.re ^ 2 + z.im ^ 2)
end

local maxre = require("testutil").maxre

-- bisection on the sign of the largest real part of eig(model:A(V, rho))
local function crossing(m, lo, hi, rho)
  assert(maxre(m:A(lo, rho)) < 0 and maxre(m:A(hi, rho)) > 0, "no crossing in the bracket")
  for _ = 1, 80 do
    local mid = 0.5 * (lo + hi)
    if maxre(m:A(mid, rho)) > 0 then hi = mid else lo = mid end
  end
  local V = 0.5 * (lo + hi)
  local _, w = maxre(m:A(V, rho))
  return V, w
end

local hp = wg.data.load("hodges_pierce_section")

describe("wagner.aero", function()
  it("theodorsen(k) matches Theodorsen's table (NACA Report 496; Bisplinghoff, Ashley & Halfman Table 5-1)", function()
    -- four decimals: tolerance 1e-4 (rounding plus the 1935 hand computation)
    local tab = { { 0.1, 0.8319, -0.1723 }, { 0.2, 0.7276, -0.1886 }, { 0.5, 0.5979, -0.1507 },
                  { 1.0, 0.5394, -0.1003 } }
    for _, t in ipairs(tab) do
      local c = wg.aero.theodorsen(t[1])
      assert.is_true(wg.is_complex(c))
      assert.is_true(math.abs(c.re - t[2]) < 1e-4 and math.abs(c.im - t[3]) < 1e-4, tostring(c))
    end
    local c0 = wg.aero.theodorsen(0)
    assert.is_true(c0.re == 1 and c0.im == 0)
    -- C(inf) = 1/2: C = 1/2 - i/(8k) + O(1/k^2)
    assert.is_true(cabs(wg.aero.theodorsen(1e5) - C(0.5, -1 / 8e5)) < 1e-9)
  end)

  it("theodorsen_lag is Jones' approximation, within its known ~1.5% of C(k), or uses given coefficients", function()
    for _, k in ipairs { 0.02, 0.1, 0.4, 1, 3 } do
      local d = cabs(wg.aero.theodorsen_lag(k) - wg.aero.theodorsen(k))
      assert.is_true(d < 0.016, "k = " .. k .. ": " .. d)
    end
    -- 1 - A1 ik/(ik + b1) - A2 ik/(ik + b2), by hand, with other coefficients
    local co = { A1 = 0.2, b1 = 0.1, A2 = 0.3, b2 = 0.5 }
    local k = 0.25
    local ik = C(0, k)
    local expect = 1 - 0.2 * ik / (ik + 0.1) - 0.3 * ik / (ik + 0.5)
    assert.is_true(cabs(wg.aero.theodorsen_lag(k, co) - expect) < 1e-15)
    local j = wg.aero.jones()
    assert.same({ A1 = 0.165, b1 = 0.0455, A2 = 0.335, b2 = 0.3 }, j)
    assert.is_true(math.abs(wg.aero.wagner_phi(0) - 0.5) < 1e-15)
    assert.is_true(math.abs(wg.aero.wagner_phi(20, co) - (1 - 0.2 * math.exp(-2) - 0.3 * math.exp(-10))) < 1e-15)
  end)

  it("tfunctions: no flap at c = 1; closed forms at c = -1 and c = 0", function()
    local t = wg.aero.tfunctions(1, -0.4)
    for i = 1, 13 do assert.is_true(math.abs(t["T" .. i]) < 1e-15, "T" .. i) end
    assert.is_true(math.abs(t.T14 - (1 / 16 - 0.2)) < 1e-15)
    t = wg.aero.tfunctions(-1)
    assert.is_true(math.abs(t.T10 - pi) < 1e-14 and math.abs(t.T11 - 3 * pi) < 1e-14)
    assert.is_true(math.abs(t.T12 - pi) < 1e-14 and math.abs(t.T4 + pi) < 1e-14)
    t = wg.aero.tfunctions(0)
    assert.is_true(math.abs(t.T1 + 2 / 3) < 1e-15 and math.abs(t.T10 - (1 + pi / 2)) < 1e-15)
  end)

  it("refuses bad input", function()
    assert.has_error(function() wg.aero.theodorsen(-0.1) end,
      "wagner.aero.theodorsen: bad argument #1: reduced frequency k must be finite and >= 0, got -0.1")
    assert.has_error(function() wg.aero.theodorsen(1 / 0) end,
      "wagner.aero.theodorsen: bad argument #1: reduced frequency k must be finite and >= 0, got inf")
    assert.has_error(function() wg.aero.theodorsen("1") end,
      "wagner.aero.theodorsen: bad argument #1: reduced frequency k must be a number, got string")
    assert.has_error(function() wg.aero.tfunctions(1.2) end,
      "wagner.aero.tfunctions: bad argument #1: flap hinge c must be in [-1, 1] (semi-chords from mid-chord), got 1.2")
    assert.has_error(function() wg.aero.theodorsen_lag(0.1, { A1 = 0.1, b1 = 0, A2 = 0.2, b2 = 1 }) end,
      "wagner.aero.theodorsen_lag: bad argument #2: Wagner coefficient b1 must be > 0 (a decaying lag), got 0")
    assert.has_error(function() wg.aero.wagner_phi(1, { A1 = 0.1, b1 = 1, A2 = 0.2, b2 = 1, A3 = 0 }) end,
      "wagner.aero.wagner_phi: bad argument #2: unknown key 'A3' (allowed: A1, b1, A2, b2)")
  end)
end)

describe("wagner.model.section", function()
  it("builds the bundled parameter sets (wagner.data.load)", function()
    local lee = wg.model.section(wg.data.load("lee_airfoil"))
    local n, nx = lee:size()
    assert.same({ 2, 8 }, { n, nx })
    local info = lee:info()
    assert.equal("section2", info.kind)
    assert.is_true(info.time_domain and info.frequency_domain)
    local h = wg.model.section(hp)
    assert.same({ 2, 0 }, { h:size() }) -- exact Theodorsen: frequency domain only
    assert.has_error(function() h:A(1) end, "Model:A: the section2 model has no time-domain state-space form")
  end)

  it("has the structural matrices of the typical section (Hodges & Pierce convention)", function()
    local p = {}
    for k, v in pairs(hp) do p[k] = v end
    p.b, p.omega_alpha, p.rho, p.zeta_h, p.zeta_alpha = 0.7, 25, 1.225, 0.01, 0.02
    local M, B, K = wg.model.section(p):matrices()
    local m = 20 * pi * 1.225 * 0.49
    local Ia = m * 0.49 * 0.24
    assert.is_true(M:allclose(wg.mat { { m, m * 0.7 * 0.1 }, { m * 0.7 * 0.1, Ia } }, 1e-14))
    assert.is_true(K:allclose(wg.mat { { m * 10 ^ 2, 0 }, { 0, Ia * 25 ^ 2 } }, 1e-14))
    assert.is_true(B:allclose(wg.mat { { m * 2 * 0.01 * 10, 0 }, { 0, Ia * 2 * 0.02 * 25 } }, 1e-14))
  end)

  it("quasi-steady Q(ik) is Theodorsen's lift and moment with C(k) = 1, derived by hand", function()
    -- Theodorsen (1935), h down, alpha nose up, forces (-L, M_alpha) on eta = (h, alpha):
    --  L = pi rho b^2 (h'' + V alpha' - b a alpha'') + 2 pi rho V b C (V alpha + h' + b (1/2 - a) alpha')
    --  M = pi rho b^2 (b a h'' - V b (1/2 - a) alpha' - b^2 (1/8 + a^2) alpha'')
    --      + 2 pi rho V b^2 (a + 1/2) C (V alpha + h' + b (1/2 - a) alpha')
    -- for eta = e^{i omega t}, omega = k V / b, divided by q = rho V^2 / 2 (any rho, V: Q
    -- depends on k only).
    local b, a, rho, V, k = 0.7, hp.a, 1.3, 17, 0.3
    local w, q = k * V / b, 0.5 * rho * V * V
    local iw, w2 = I * w, -w * w
    local function loads(hd, hdd, al, ald, aldd) -- L, M for given h', h'', alpha, alpha', alpha''
      local circ = V * al + hd + b * (0.5 - a) * ald
      local L = pi * rho * b * b * (hdd + V * ald - b * a * aldd) + 2 * pi * rho * V * b * circ
      local Mo = pi * rho * b * b * (b * a * hdd - V * b * (0.5 - a) * ald - b * b * (1 / 8 + a * a) * aldd)
                 + 2 * pi * rho * V * b * b * (a + 0.5) * circ
      return L, Mo
    end
    local Lh, Mh = loads(iw, w2, 0, 0, 0)
    local La, Ma = loads(0, 0, 1, iw, w2)
    local expect = { { -Lh / q, -La / q }, { Mh / q, Ma / q } }
    local p = {}
    for kk, v in pairs(hp) do p[kk] = v end
    p.aero, p.b, p.rho = "quasi-steady", b, 1.0
    local Q = wg.model.section(p):Q(k)
    for i = 1, 2 do
      for j = 1, 2 do
        local e = expect[i][j]
        assert.is_true(cabs(Q(i, j) - e) < 1e-13 * cabs(e), ("Q(%d,%d) = %s, expected %s"):format(i, j, tostring(Q(i, j)), tostring(e)))
      end
    end
  end)

  it("quasi-steady A(U) has the eigenvalues of the quickstart's hand-derived equations", function()
    -- scripts/quickstart.lua, Hodges & Pierce parameters, nondimensional (tau = omega_a t):
    -- M = [1 + 1/mu, x - a/mu; x - a/mu, r2 + (1/8 + a^2)/mu], C = (U/mu) [2, 1 + 2(1/2-a);
    -- -2(1/2+a), (1/2-a)(1 - 2(1/2+a))], K = [s^2, 2U^2/mu; 0, r2 - (2/mu)(1/2+a)U^2]
    local mu, a, x, r2, s = 20, -0.2, 0.1, 0.24, 0.4
    local p = {}
    for kk, v in pairs(hp) do p[kk] = v end
    p.aero = "quasi-steady"
    local m = wg.model.section(p)
    for _, U in ipairs { 0.5, 1.2, 1.9 } do
      local Mq = wg.mat { { 1 + 1 / mu, x - a / mu }, { x - a / mu, r2 + (1 / 8 + a * a) / mu } }
      local f, ca, cb = U / mu, 0.5 + a, 0.5 - a
      local Cq = wg.mat { { 2 * f, f * (1 + 2 * cb) }, { -2 * f * ca, f * cb * (1 - 2 * ca) } }
      local Kq = wg.mat { { s * s, 2 / mu * U * U }, { 0, r2 - 2 / mu * ca * U * U } }
      local Mi = Mq:inv()
      local Aq = wg.mat.block { { wg.mat.zeros(2, 2), wg.mat.eye(2) }, { -(Mi * Kq), -(Mi * Cq) } }
      -- compare the characteristic polynomials through the traces of powers (sums of
      -- eigenvalue powers), which do not depend on the eigenvalues' order
      local A = m:A(U)
      local P, Pq = wg.mat.eye(4), wg.mat.eye(4)
      for pw = 1, 4 do
        P, Pq = P * A, Pq * Aq
        local t, tq = P:trace(), Pq:trace()
        assert.is_true(math.abs(t - tq) < 1e-12 * math.max(1, math.abs(tq)), ("U = %g, tr(A^%d): %g vs %g"):format(U, pw, t, tq))
      end
    end
  end)

  it("Wagner A(V) and Q(ik) agree at a flutter crossing, for a dimensional 3-DOF section with flap", function()
    -- an eigenvalue s = i omega of A(V) on the imaginary axis makes the flutter determinant
    -- det(-omega^2 M + i omega B + K - q Q(ik)) vanish with the model's own Q, whose C(k) is
    -- the same lag approximation (k = omega b / V); with the exact C(k) it does not, by the
    -- size of Jones' error (|dC| <= 0.015 of |C| ~ 0.6).
    local p = { dofs = "pitch-plunge-flap", aero = "wagner", mu = 40, a = -0.4, x_alpha = 0.2,
                r_alpha = 0.5, omega_ratio = 0.5, c = 0.6, x_beta = 0.0125, r_beta = 0.079,
                omega_beta_ratio = 1.5, b = 0.5, omega_alpha = 30, rho = 1.225 }
    local mw = wg.model.section(p)
    assert.same({ 3, 12 }, { mw:size() })
    p.aero = "theodorsen"
    local mt = wg.model.section(p)
    local V, w = crossing(mw, 20, 30, 1.225)
    local k, q = w * 0.5 / V, 0.5 * 1.225 * V * V
    local M, B, K = mw:matrices()
    local function det(model)
      return (K:to_complex() - M * (w * w) + B * C(0, w) - model:Q(k) * q):det()
    end
    local scale = cabs((K:to_complex() - M * (w * w)):det()) + cabs(K:det())
    local dw, dt = cabs(det(mw)) / scale, cabs(det(mt)) / scale
    assert.is_true(dw < 1e-9, "Jones: " .. dw)
    assert.is_true(dt > 1e-4 and dt < 0.1, "exact Theodorsen: " .. dt)
  end)

  it("refuses bad input with exact messages", function()
    local good = { mu = 100, a = -0.5, x_alpha = 0.25, r_alpha = 0.5, omega_ratio = 0.2 }
    local function with(t)
      local p = {}
      for k, v in pairs(good) do p[k] = v end
      for k, v in pairs(t) do p[k] = v end
      return p
    end
    assert.has_error(function() wg.model.section(with { foo = 1 }) end,
      "wagner.model.section: unknown option 'foo' (allowed: dofs, aero, mu, a, x_alpha, r_alpha, " ..
      "omega_ratio, zeta_h, zeta_alpha, c, x_beta, r_beta, omega_beta_ratio, zeta_beta, b, " ..
      "omega_alpha, rho, g, wagner_coeffs, source, notes)")
    local nomu = with {}
    nomu.mu = nil
    assert.has_error(function() wg.model.section(nomu) end,
      "wagner.model.section: field 'mu' (mass ratio m/(pi rho b^2)) is required")
    assert.has_error(function() wg.model.section(with { mu = -3 }) end,
      "wagner.model.section: field 'mu' must be > 0, got -3")
    assert.has_error(function() wg.model.section(with { x_alpha = 0.3, r_alpha = 0.2 }) end,
      "wagner.model.section: r_alpha^2 = 0.04 must exceed x_alpha^2 = 0.09 (the mass matrix would not be positive definite)")
    assert.has_error(function() wg.model.section(with { mu = "100" }) end,
      "wagner.model.section: field 'mu' must be a number, got string")
    assert.has_error(function() wg.model.section(with { aero = "steady" }) end,
      "wagner.model.section: field 'aero' must be one of \"quasi-steady\", \"theodorsen\", \"wagner\", got \"steady\"")
    assert.has_error(function() wg.model.section(with { c = 0.5 }) end,
      "wagner.model.section: field 'c' applies to dofs = \"pitch-plunge-flap\" only")
    assert.has_error(function() wg.model.section(with { dofs = "pitch-plunge-flap", r_beta = 0.1, omega_beta_ratio = 2 }) end,
      "wagner.model.section: field 'c' (flap hinge, semi-chords aft of mid-chord) is required")
    assert.has_error(function() wg.model.section(with { aero = "quasi-steady", wagner_coeffs = wg.aero.jones() }) end,
      "wagner.model.section: field 'wagner_coeffs' applies to aero = \"wagner\" only")
    assert.has_error(function() wg.model.section(with { wagner_coeffs = { A1 = 0.1 } }) end,
      "wagner.model.section: field 'wagner_coeffs': 'b1' must be a number, got nil")
    assert.has_error(function() wg.model.section(with { source = 3 }) end,
      "wagner.model.section: field 'source' must be a string, got number")
    assert.has_error(function() wg.model.section(with { zeta_alpha = 1 / 0 }) end,
      "wagner.model.section: field 'zeta_alpha' must be finite, got inf")
    assert.has_error(function() wg.model.section("lee") end,
      "wagner.model.section: bad argument #1: table of fields expected, got string")
    local m = wg.model.section(good)
    assert.has_error(function() m:Q(-1) end,
      "Model:Q: bad argument #1: reduced frequency must be >= 0, got -1")
    assert.has_error(function() m:Q(0.1, 0.5) end,
      "Model:Q: typical-section aerodynamics are incompressible: Mach must be 0, got 0.5")
  end)

  it("user Wagner coefficients change the model (and the lag states decay at rate b_l V/b)", function()
    local p = wg.data.load("lee_airfoil")
    p.wagner_coeffs = { A1 = 0.165, b1 = 0.0455, A2 = 0.335, b2 = 0.3 }
    local A1 = wg.model.section(p):A(4)
    p.wagner_coeffs = { A1 = 0.2, b1 = 0.1, A2 = 0.3, b2 = 0.5 }
    local A2 = wg.model.section(p):A(4)
    assert.is_true(A1:allclose(wg.model.section(wg.data.load("lee_airfoil")):A(4), 0, 0))
    -- rows 5..8 are w' = (V/b)(etahat - b_l w): diagonal -(V/b) b_l in Lee's order
    local d = { -0.1, -0.5, -0.1, -0.5 }
    for i = 1, 4 do assert.is_true(math.abs(A2(4 + i, 4 + i) - 4 * d[i]) < 1e-15) end
    assert.is_true(A2(5, 2) == 4 and A2(7, 1) == 4) -- w1 integrates alpha, w3 integrates h/b
  end)
end)
