-- The linear flutter point of the Lee et al. pitch-plunge airfoil with Wagner aerodynamics
-- (models/lee_airfoil.lua): mu = 100, a = -1/2, x_alpha = 1/4, r_alpha = 1/2,
-- omega_xi/omega_alpha = 0.2, no damping, Jones' two-lag Wagner function.
--
-- Published: U*_L = V/(b omega_alpha) = 6.2851 (B. H. K. Lee, L. Y. Jiang, Y. S. Wong,
-- J. Fluids Struct. 13 (1999) 75-101; Lee, Price & Wong, Prog. Aerospace Sci. 35 (1999)
-- 205-334), quoted as 6.29 by Dimitriadis (J. Aircraft 45(3), 2008, Sec. V; Dimitriadis 2008), where
-- the shooting method finds the Hopf bifurcation of the same 8-state system.
--
-- The flutter speed here is where the largest real part of an eigenvalue of model:A(U)
-- crosses zero, found by bisection in this file (no flutter solver involved). Tolerance
-- 1e-3 relative: the published value has 5 significant figures (6.2851 +- 0.00005, i.e.
-- 1e-5), so 1e-3 is loose enough for a different but equally valid root-finding and tight
-- enough to catch any wrong coefficient (a 1% error in one aerodynamic term moves U*_L by
-- far more than 1e-3).
--
-- Then the time- and frequency-domain forms of the model are checked against each other at
-- that point: s = i omega (omega = flutter frequency) makes det(-omega^2 M + i omega B + K
-- - q Q(ik)) vanish with the Wagner model's own Q, whose circulation function is Jones'
-- approximation of C(k), at k = omega b / V. With Theodorsen's exact C(k) it does not: the
-- exact-Theodorsen flutter point, found here by Newton's method on the determinant, differs
-- by the effect of Jones' error (|dC| <= 0.015): about half a percent in speed.
local wg = require "wagner"

local maxre = require("testutil").maxre

local p = wg.data.load("lee_airfoil")
local lee = wg.model.section(p)

-- scan U* = 1 .. 10 for the first sign change, then bisect to 1e-12
local lo, hi
for U = 1, 10, 0.25 do
  if maxre(lee:A(U)) > 0 then
    hi = U
    break
  end
  lo = U
end
assert(lo and hi, "no flutter crossing for U* in [1, 10]")
for _ = 1, 60 do
  local mid = 0.5 * (lo + hi)
  if maxre(lee:A(mid)) > 0 then hi = mid else lo = mid end
end
local UL = 0.5 * (lo + hi)
local _, wL = maxre(lee:A(UL))

local M, B, K = lee:matrices()
local function flutter_det(model, U, w)
  local k, q = w / U, 0.5 * U * U -- b = 1, rho = 1
  return (K:to_complex() - M * (w * w) + B * wg.complex(0, w) - model:Q(k) * q):det()
end
local scale = math.abs(K:det())

describe("Lee et al. airfoil, linear flutter (Wagner aerodynamics)", function()
  it("flutters at U*_L = 6.2851 (Lee, Jiang & Wong 1999; Dimitriadis 2008: 6.29)", function()
    print(string.format("\n  U*_L = %.6f, omega_F/omega_alpha = %.6f, k_F = %.6f", UL, wL, wL / UL))
    assert.is_true(math.abs(UL - 6.2851) < 1e-3 * 6.2851, "U*_L = " .. UL)
    -- below the crossing every mode is damped; just above one is not
    assert.is_true(maxre(lee:A(0.99 * UL)) < 0 and maxre(lee:A(1.01 * UL)) > 0)
    -- flutter is oscillatory (a complex pair, frequency between the two uncoupled ones,
    -- omega_xi = 0.2 and omega_alpha = 1)
    assert.is_true(wL > 0.2 and wL < 1.0, "omega_F = " .. wL)
  end)

  it("the eigenvalue i omega_F of A(U*_L) solves the frequency-domain flutter equation with Jones' C(k)", function()
    local d = flutter_det(lee, UL, wL)
    assert.is_true(d:abs() < 1e-10 * scale, "det = " .. tostring(d))
    -- and the determinant is not small 1% off the frequency (the check can fail)
    assert.is_true(flutter_det(lee, UL, 1.01 * wL):abs() > 1e-4 * scale)
  end)

  it("with Theodorsen's exact C(k) the determinant is off by Jones' error; the exact flutter point is within 1%", function()
    local pt = {}
    for k, v in pairs(p) do pt[k] = v end
    pt.aero = "theodorsen"
    local theo = wg.model.section(pt)
    local d = flutter_det(theo, UL, wL):abs() / scale
    assert.is_true(d > 1e-3 and d < 0.1, "relative det = " .. d)
    -- Newton's method on the complex determinant for (U, omega)
    local U, w = UL, wL
    for _ = 1, 30 do
      local f = flutter_det(theo, U, w)
      local h = 1e-7
      local fu = (flutter_det(theo, U + h, w) - f) / h
      local fw = (flutter_det(theo, U, w + h) - f) / h
      local det = fu.re * fw.im - fw.re * fu.im
      local du = (-f.re * fw.im + f.im * fw.re) / det
      local dw = (-fu.re * f.im + fu.im * f.re) / det
      U, w = U + du, w + dw
      if math.abs(du) + math.abs(dw) < 1e-12 then break end
    end
    print(string.format("\n  exact Theodorsen: U*_F = %.6f, omega_F/omega_alpha = %.6f (%.2f%% from Wagner/Jones)",
      U, w, 100 * (U - UL) / UL))
    assert.is_true(flutter_det(theo, U, w):abs() < 1e-9 * scale)
    assert.is_true(math.abs(U - UL) < 0.01 * UL and math.abs(U - UL) > 1e-4 * UL)
    assert.is_true(math.abs(w - wL) < 0.02 * wL)
  end)
end)
