-- NATA linear flutter against A. Abdelkefi, M. Ghommem, "Model Reduction of Nonlinear
-- Aeroelastic Systems Experiencing Hopf Bifurcation", JMSIC 1 (2013) (Abdelkefi & Ghommem 2013), Sec. 2 and
-- Fig. 2: the largest real part of the eigenvalues of A(U) (their Eq. 9) crosses zero at
-- U = 9.12 m/s, with Table 1's parameters at rho = 1.225 kg/m^3 and I_alpha, c_l_alpha,
-- c_m_alpha of Strganac et al. (models/nata.lua gives the sources).
--
-- The crossing is bisected here on model:A(U, rho):eig() (no flutter solver). Tolerance: the
-- published speed has three figures (+-0.005 m/s); the published parameter sets differ in
-- c_l_alpha (6.28 or 2 pi), which moves the speed by 0.002 m/s, inside that; the bisection is
-- run to 1e-9 m/s. So |U_F - 9.12| <= 0.005 m/s for both sets.
local wg = require "wagner"

local data = wg.data.load("nata")
local rho = data.rho

local function max_re(model, U)
  local w, m = model:A(U, rho):eig(), -math.huge
  for i = 1, w:nrows() do
    local z = w(i)
    m = math.max(m, type(z) == "number" and z or z.re)
  end
  return m
end

local function flutter_speed(model, lo, hi)
  assert(max_re(model, lo) < 0 and max_re(model, hi) > 0, "the bracket does not hold the crossing")
  while hi - lo > 1e-9 do
    local mid = 0.5 * (lo + hi)
    if max_re(model, mid) > 0 then hi = mid else lo = mid end
  end
  return 0.5 * (lo + hi)
end

describe("NATA linear flutter (Abdelkefi & Ghommem 2013)", function()
  it("is at 9.12 m/s", function()
    local model = wg.model.nata()
    -- stable from the lowest speeds up to the crossing: a coarse scan finds no earlier one
    for U = 0.5, 9.0, 0.5 do assert.is_true(max_re(model, U) < 0, U) end
    local UF = flutter_speed(model, 9.0, 9.3)
    assert.is_true(math.abs(UF - data.published.flutter_speed) <= 0.005, UF)
    local UF2 = flutter_speed(wg.model.nata { c_l_alpha = 2 * math.pi }, 9.0, 9.3)
    assert.is_true(math.abs(UF2 - data.published.flutter_speed) <= 0.005, UF2)
    assert.is_true(math.abs(UF - UF2) < 0.005)
  end)

  it("satisfies the frequency-domain flutter determinant at the crossing", function()
    -- A second face of the same model: at U_F the root s = i omega makes
    -- det(-omega^2 M + i omega B + K - q Q(k)) = 0, k = omega b / U, with Q from model:Q.
    local model = wg.model.nata()
    local UF = flutter_speed(model, 9.0, 9.3)
    local w, omega = model:A(UF, rho):eig(), 0
    for i = 1, 4 do
      local z = w(i)
      if type(z) ~= "number" and math.abs(z.re) < 1e-6 and z.im > 0 then omega = z.im end
    end
    assert.is_true(omega > 0)
    local M, B, K = model:matrices()
    local q = 0.5 * rho * UF ^ 2
    local function det(om)
      local Q = model:Q(om * model:info().bref / UF)
      local e = {}
      for i = 1, 2 do
        e[i] = {}
        for j = 1, 2 do
          e[i][j] = wg.complex(K(i, j) - om ^ 2 * M(i, j), om * B(i, j)) - q * Q(i, j)
        end
      end
      return (e[1][1] * e[2][2] - e[1][2] * e[2][1]):abs()
    end
    local scale = K(1, 1) * K(2, 2)
    assert.is_true(det(omega) < 1e-8 * scale, det(omega))
    assert.is_true(det(1.01 * omega) > 1e-4 * scale)
  end)
end)
