-- BACT static aeroelasticity against G. Looye, "Basics of Aeroelasticity and Flutter Analysis",
-- DLR lecture, 1998:
--   torsional divergence  q_D = K_theta / (S c CM_alpha) = 3000 / (3.556 * 1.333 * 1.490)
--                             = 424.8 psf = 20.34 kPa;
--   control reversal      q_R = -K_theta / (S c) * CL_delta / (CL_alpha * CMAC_delta) = 169 kPa.
-- Each published figure is checked three ways: the seed's own closed form evaluated on the
-- seed's numbers reproduces the figure to the digits it is printed with; the general solver
-- (wagner.static, a generalized eigenproblem on the full 2-DOF model) reproduces that closed
-- form to rounding; and, for divergence, the time-domain state matrix A(V, rho) independently
-- acquires a zero eigenvalue there. models/bact.lua records where each number comes from (the
-- seed prints K_theta, S, c, CM_alpha and the two pressures; CMAC_delta is reconstructed from
-- the printed q_R).
local wg = require "wagner"

local data = wg.data.load("bact")
local src, p = data.source, data.params
local psf = data.published.psf_in_Pa

local function rel(a, b) return math.abs(a - b) / math.abs(b) end

describe("BACT divergence (Looye 1998)", function()
  local model = wg.model.bact()

  it("the seed's formula gives 424.8 psf = 20.34 kPa", function()
    -- in the seed's units: ft lbf / (ft^2 ft) = psf; printed to 4 figures, so +-0.05 psf
    local qD = src.K_theta / (src.S * src.c * src.CM_alpha)
    assert.is_true(math.abs(qD - 424.8) <= 0.05, qD)
    assert.is_true(math.abs(qD * psf - 20.34e3) <= 5, qD * psf) -- 20.34 kPa, +-0.005 kPa
  end)

  it("the eigenproblem on the 2-DOF model gives the 1-DOF torsional value", function()
    -- det(K - q Q0) = K_h (K_theta - q S c CM_alpha): Q0 = S [0 -CL_a; 0 c CM_a] has a zero
    -- first column (a steady plunge displacement makes no aerodynamic force), so the plunge
    -- spring cannot change q_D and the 2-DOF model diverges exactly where the torsional section
    -- does. The eigenproblem's second eigenvalue is infinite.
    local qD = p.K_theta / (p.S * p.c * p.CM_alpha)
    local q, mode, all = wg.static.divergence(model)
    assert.is_true(rel(q, qD) < 1e-12)
    assert.equal(1, #all)
    assert.is_true(math.abs(q / psf - 424.8) <= 0.05)
    -- the mode: theta = 1 and K_h h = -q S CL_alpha (lift up, h down)
    assert.is_true(rel(mode(1), -q * p.S * p.CL_alpha / p.K_h) < 1e-10)
    assert.equal(1, mode(2))
  end)

  it("is where the time-domain state matrix acquires a zero eigenvalue", function()
    -- A(V, rho) is built from (Ms - rho/2 A2), (Ds - rho V/2 A1), (Ks - q A0): a second
    -- code path. Below V_D all eigenvalues of the static stiffness are positive; above it one
    -- real eigenvalue of A is positive (static divergence as a p-method root).
    local rho = 1.225
    local VD = math.sqrt(2 * (p.K_theta / (p.S * p.c * p.CM_alpha)) / rho)
    local function positive_real(V)
      local w, n = model:A(V, rho):eig(), 0
      for i = 1, 4 do
        local z = w(i)
        local re, im = (type(z) == "number") and z or z.re, (type(z) == "number") and 0 or z.im
        if re > 0 and im == 0 then n = n + 1 end
      end
      return n
    end
    assert.equal(0, positive_real(0.999 * VD))
    assert.equal(1, positive_real(1.001 * VD))
  end)
end)

describe("BACT control reversal (Looye 1998)", function()
  local model = wg.model.bact()

  it("the seed's formula gives 169 kPa", function()
    -- printed to 3 figures: +-0.5 kPa (CMAC_delta = -0.0246 to 3 figures gives 169.3 kPa)
    local qR = -src.K_theta / (src.S * src.c) * src.CL_delta / (src.CL_alpha * src.CMAC_delta)
    assert.is_true(math.abs(qR * psf - 169e3) <= 0.5e3, qR * psf)
  end)

  it("the eigenproblem on the 2-DOF model gives the same", function()
    -- The model's moments are about the pitch axis: CM_delta = CMAC_delta + CL_delta l/c with
    -- l/c = CM_alpha / CL_alpha, and the general closed form
    -- q_R = K_theta CL_d / (S c (CL_d CM_a - CL_a CM_d)) is Looye's. As for divergence, the plunge
    -- carries no steady aerodynamic force and the 2-DOF answer is the torsional one.
    local looye = -src.K_theta / (src.S * src.c) * src.CL_delta / (src.CL_alpha * src.CMAC_delta) * psf
    local general = p.K_theta * p.CL_delta /
                    (p.S * p.c * (p.CL_delta * p.CM_alpha - p.CL_alpha * p.CM_delta))
    assert.is_true(rel(general, looye) < 1e-12)
    local q = wg.static.reversal(model, { output = "lift", control = "delta" })
    assert.is_true(rel(q, looye) < 1e-12)
    assert.is_true(math.abs(q - 169e3) <= 0.5e3)
    -- q_R is far above q_D (Looye's "(!)"): the lift per unit deflection, negative from q_D on
    -- (the section has diverged), turns positive again at q_R
    local qD = wg.static.divergence(model)
    assert.is_true(q > 8 * qD)
    assert.is_true(wg.static.response(model, 0.5 * qD) > 0)
    assert.is_true(wg.static.response(model, 0.99 * q) < 0)
    assert.is_true(wg.static.response(model, 1.01 * q) > 0)
  end)
end)
