-- The flutter solvers on the typical sections.
--
-- 1. The Lee airfoil (Dimitriadis 2008 Sec. V and appendix; Lee, Jiang & Wong 1999): its linear flutter
--    speed by the p-method on the 8-state Wagner model is U*_L = 6.2851 (Lee et al.; 6.29 in seed
--    000). The solver locates the crossing to 1e-12 in the path parameter, so the 1e-4 relative
--    tolerance is the published number's rounding (5 significant figures).
-- 2. The same airfoil with exact Theodorsen aerodynamics: the p-k and k methods must find the
--    flutter point where det(K - w^2 M + i w B - q Q(ik)) = 0, which this test finds by an
--    independent Newton iteration on the 2x2 complex determinant in (V, w) (no eigenvalues);
--    agreement to 1e-6 relative (the Newton iteration converges to ~1e-12, the solvers to
--    ~1e-10). The exact-Theodorsen speed sits below the Wagner one by Jones' approximation error
--    (0.45 %; tests/regression/lee_linear_spec.lua discusses it).
-- 3. The p-k plunge root of that case loses its oscillatory solution past flutter; the result
--    reports it (r.lost) instead of failing.
local wg = require "wagner"

local function near(a, b, rel) return math.abs(a - b) <= rel * math.abs(b) end

local lee = wg.data.load("lee_airfoil")

describe("Lee airfoil flutter", function()
  it("p-method on the Wagner state space: U*_L = 6.2851", function()
    local m = wg.model.section(lee)
    local r = wg.flutter.p(m, { V = wg.linspace(0.5, 8, 40) })
    assert.equal(1, #r.flutter)
    assert.is_true(near(r.flutter[1].V, 6.2851, 1e-4), "U*_L = " .. r.flutter[1].V)
    -- the pitch-dominated mode flutters, at about half the pitch frequency (Lee et al.: w/w_a = 0.53)
    assert.is_true(near(r.flutter[1].omega, 0.528, 2e-3))
  end)

  -- det(K - w^2 M + i w B - q Q(i w b/V)) as a complex number, for the 2x2 model
  local function det(m, V, w)
    local M, B, K = m:matrices()
    local q = 0.5 * m:info().rho * V * V
    local Q = m:Q(w * m:info().bref / V)
    local function e(i, j) return K(i, j) - w * w * M(i, j) + wg.complex(0, w) * B(i, j) - q * Q(i, j) end
    return e(1, 1) * e(2, 2) - e(1, 2) * e(2, 1)
  end

  -- Newton in (V, w) on Re det = Im det = 0 with a finite-difference Jacobian
  local function newton(m, V, w)
    for _ = 1, 50 do
      local d = det(m, V, w)
      local h1, h2 = 1e-7 * V, 1e-7 * w
      local dV, dw = (det(m, V + h1, w) - d) / h1, (det(m, V, w + h2) - d) / h2
      local a, b, c, e = dV.re, dw.re, dV.im, dw.im
      local D = a * e - b * c
      local sV, sw = (d.re * e - b * d.im) / D, (a * d.im - c * d.re) / D
      V, w = V - sV, w - sw
      if math.abs(sV) < 1e-13 * V and math.abs(sw) < 1e-13 * w then break end
    end
    return V, w
  end

  it("p-k and k with exact Theodorsen aerodynamics meet the determinant's root", function()
    local t = {}
    for k, v in pairs(lee) do t[k] = v end
    t.aero = "theodorsen"
    local m = wg.model.section(t)
    local VN, wN = newton(m, 6.25, 0.52)
    assert.is_true(det(m, VN, wN):abs() < 1e-12 * math.abs(det(m, VN, 0):abs()))
    local rpk = wg.flutter.pk(m, { V = wg.linspace(0.5, 8, 40) })
    local rk = wg.flutter.k(m, { k = wg.linspace(1.5, 0.04, 120) })
    for _, r in ipairs { rpk, rk } do
      assert.is_true(#r.flutter >= 1, r.method)
      assert.is_true(near(r.flutter[1].V, VN, 1e-6), string.format("%s %.10g vs %.10g", r.method, r.flutter[1].V, VN))
      assert.is_true(near(r.flutter[1].omega, wN, 1e-6))
    end
    -- 0.45 % below the Wagner-model value, as Jones' approximation of C(k) accounts for
    assert.is_true(VN < 6.2851 and VN > 6.2851 * (1 - 0.006))
    -- the heavily damped plunge root has no oscillatory p-k solution past about U* = 6.48
    assert.equal(1, #rpk.lost)
    assert.equal(1, rpk.lost[1].mode)
    assert.truthy(tostring(rpk):find("mode 1 not followed", 1, true))
    local ok, msg = pcall(wg.flutter.pk, m, { V = wg.linspace(0.5, 8, 40), strict = true })
    assert.is_false(ok)
    assert.truthy(msg:find("mode 1", 1, true))
  end)
end)
