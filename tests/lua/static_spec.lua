-- wagner.static (divergence, reversal, response) and the wagner.model.bact / nata constructors:
-- results against closed forms derived by hand (docs/methods/static.md), never against the
-- solvers' own output; the constructors' defaults against the data files; and the exact
-- message of every kind of bad input.
local wg = require "wagner"

local function rel(a, b) return math.abs(a - b) / math.abs(b) end

-- The error message of f(...) without Lua's position prefix.
local function errmsg(f, ...)
  local ok, msg = pcall(f, ...)
  assert(not ok, "expected an error")
  return (tostring(msg):gsub("^[^:]*:%d+: ", ""))
end

describe("wagner.static.divergence", function()
  it("matches the typical section's closed form U_D = r_alpha sqrt(mu / (1 + 2 a))", function()
    -- A nondimensional typical section (b = 1, omega_alpha = 1, rho = 1) with steady
    -- thin-airfoil aerodynamics, built as a NATA model: m = mu pi, I_alpha = m r_alpha^2,
    -- k_alpha = I_alpha, c_l_alpha = 2 pi, moment from lift at the quarter chord. With
    -- q = U^2/2 the divergence condition k_alpha = q 4 pi b^2 (1/2 + a) gives
    -- q_D = mu r_alpha^2 / (2 (1 + 2 a)), i.e. U_D = r_alpha sqrt(mu / (1 + 2 a)).
    for _, c in ipairs { { mu = 20, a = -0.2, r2 = 0.24 }, { mu = 100, a = 0.1, r2 = 0.25 },
                         { mu = 5, a = -0.45, r2 = 0.3 } } do
      local m = c.mu * math.pi
      local sec = wg.model.nata { b = 1, a = c.a, m_W = m, m_T = m, x_alpha = 0.1,
                                  I_alpha = m * c.r2, k_alpha = m * c.r2, k_h = m * 0.16,
                                  c_h = 0, c_alpha = 0, c_l_alpha = 2 * math.pi }
      local q = wg.static.divergence(sec)
      local UD = math.sqrt(c.r2 * c.mu / (1 + 2 * c.a))
      assert.is_true(rel(math.sqrt(2 * q), UD) < 1e-12, "U_D " .. math.sqrt(2 * q) .. " vs " .. UD)
    end
  end)

  it("matches K_alpha / (4 pi b^2 (1/2 + a)) in dimensional form", function()
    local sec = wg.model.nata { a = -0.3, c_l_alpha = 2 * math.pi }
    local p = wg.data.load("nata").params
    local qD = p.k_alpha / (4 * math.pi * p.b ^ 2 * (0.5 - 0.3))
    local q, mode, all = wg.static.divergence(sec)
    assert.is_true(rel(q, qD) < 1e-12)
    assert.equal(1, #all)
    assert.equal(q, all[1].q)
    assert.equal(1, mode(2))  -- the pitch dominates; largest entry scaled to +1
    -- the mode satisfies (K - q Q0) x = 0, checked with the model's own matrices
    local _, _, K = sec:matrices()
    local Q0 = sec:Q(0):real()
    local r = (K - q * Q0) * mode
    assert.is_true(math.abs(r(1)) < 1e-9 * K(1, 1) and math.abs(r(2)) < 1e-9 * K(1, 1))
  end)

  it("agrees with the typical section of wagner.model.section when it is there", function()
    if not wg.model.section then return pending("wagner.model.section is not built yet") end
    local ok, sec = pcall(wg.model.section, { mu = 20, a = -0.2, x_alpha = 0.1,
                                              r_alpha = math.sqrt(0.24), omega_ratio = 0.4,
                                              aero = "theodorsen" })
    if not ok then return pending("wagner.model.section: " .. tostring(sec)) end
    -- C(0) = 1: the steady limit of Theodorsen's forces is thin-airfoil theory
    local q = wg.static.divergence(sec)
    assert.is_true(rel(math.sqrt(2 * q), math.sqrt(0.24 * 20 / 0.6)) < 1e-9)
  end)

  it("refuses when there is no positive real eigenvalue, with the numbers", function()
    -- NATA: a = -0.6847 puts the elastic axis ahead of the quarter chord: c_m_alpha < 0, and the
    -- one finite eigenvalue is k_alpha / (2 b^2 c_m_alpha) = -161.617 Pa
    local p = wg.data.load("nata").params
    local c_m_alpha = (0.5 + p.a) * p.c_l_alpha -- the moment of the lift at the quarter chord
    local qneg = p.k_alpha / (2 * p.b ^ 2 * c_m_alpha)
    assert.is_true(math.abs(qneg - (-161.617)) < 5e-4)
    assert.equal("wagner.static.divergence: no divergence: no positive real eigenvalue of (K, Q(0)) "
                 .. "(the nata model's eigenvalues: 1 real <= 0, nearest zero q = -161.617; 0 complex; "
                 .. "1 infinite)", errmsg(wg.static.divergence, wg.model.nata()))
  end)

  it("rejects bad arguments", function()
    local b = wg.model.bact()
    assert.equal("wagner.static.divergence: bad argument #1: wagner.Model expected, got number",
                 errmsg(wg.static.divergence, 3))
    assert.equal("wagner.static.divergence: unknown option 'rho' (allowed: mach)",
                 errmsg(wg.static.divergence, b, { rho = 1 }))
    assert.equal("wagner.static.divergence: option 'mach' must be finite and >= 0, got -1",
                 errmsg(wg.static.divergence, b, { mach = -1 }))
    assert.equal("wagner.static.divergence: option 'mach' must be a number, got string",
                 errmsg(wg.static.divergence, b, { mach = "x" }))
    assert.equal("wagner.static.divergence: bad argument #2: options table expected, got number",
                 errmsg(wg.static.divergence, b, 1))
    assert.equal("wagner.static.divergence: expected at most 2 arguments, got 3",
                 errmsg(wg.static.divergence, b, {}, 1))
    b:close()
    assert.equal("wagner.static.divergence: bad argument #1: attempt to use a closed wagner.Model",
                 errmsg(wg.static.divergence, b))
  end)
end)

describe("wagner.static.reversal and response", function()
  local b = wg.model.bact()
  local p = wg.data.load("bact").params

  it("finds q_R where the lift per unit deflection vanishes (closed form)", function()
    -- q_R = K_theta CL_d / (S c (CL_d CM_a - CL_a CM_d)) (docs/methods/static.md)
    local qR = p.K_theta * p.CL_delta / (p.S * p.c * (p.CL_delta * p.CM_alpha - p.CL_alpha * p.CM_delta))
    local q, x, all = wg.static.reversal(b)
    assert.is_true(rel(q, qR) < 1e-12)
    assert.equal(1, #all)
    -- the same through the option forms
    assert.equal(q, (wg.static.reversal(b, { control = "delta", output = "lift" })))
    assert.equal(q, (wg.static.reversal(b, { control = 1, output = 1, mach = 0.77 })))
    -- the shape: no plunge (no lift), theta from the pitch equilibrium
    assert.is_true(math.abs(x(1)) < 1e-12)
    local theta = qR * p.S * p.c * p.CM_delta / (p.K_theta - qR * p.S * p.c * p.CM_alpha)
    assert.is_true(rel(x(2), theta) < 1e-10)
    assert.equal(x(2), all[1].shape(2))
  end)

  it("gives the response y(q) = q (Ly x + Lu), changing sign at q_R", function()
    -- closed form for BACT: theta = q S c CM_d / (K_theta - q S c CM_a), L = q S (CL_a theta + CL_d)
    local function lift(q)
      local th = q * p.S * p.c * p.CM_delta / (p.K_theta - q * p.S * p.c * p.CM_alpha)
      return q * p.S * (p.CL_alpha * th + p.CL_delta), th
    end
    for _, q in ipairs { 100, 5e3, 3e4, 1e5, 3e5 } do
      local y, x = wg.static.response(b, q)
      local L, th = lift(q)
      assert.is_true(rel(y, L) < 1e-10, q)
      assert.is_true(rel(x(2), th) < 1e-10)
      assert.is_true(rel(x(1), -L / p.K_h) < 1e-10) -- K_h h = -L
    end
    local qR = wg.static.reversal(b)
    local y1 = wg.static.response(b, 0.99 * qR)
    local y2 = wg.static.response(b, 1.01 * qR)
    assert.is_true(y1 * y2 < 0)
    local M = wg.static.response(b, 1e3, { output = "moment" })
    local _, th = lift(1e3)
    assert.is_true(rel(M, 1e3 * p.S * p.c * (p.CM_alpha * th + p.CM_delta)) < 1e-10)
  end)

  it("refuses with the numbers when there is no reversal or no control", function()
    -- the pitching moment per unit deflection is K_h K_theta S c CM_d / det(K - q Q0) * q /
    -- (K_h ...): it never vanishes, and the pencil has only infinite eigenvalues
    assert.equal("wagner.static.reversal: no reversal: the output 'moment' per unit 'delta' has no "
                 .. "positive real root in q (the bact model's eigenvalues: 0 real <= 0; 0 complex; "
                 .. "3 infinite)", errmsg(wg.static.reversal, b, { output = "moment" }))
    assert.equal("wagner.static.reversal: bad argument #1: the nata model has no control inputs (a "
                 .. "model supplies them as a wg_control, wagner/control.h)",
                 errmsg(wg.static.reversal, wg.model.nata()))
    assert.equal("wagner.static.response: bad argument #1: the nata model has no control inputs (a "
                 .. "model supplies them as a wg_control, wagner/control.h)",
                 errmsg(wg.static.response, wg.model.nata(), 1))
  end)

  it("rejects bad options", function()
    assert.equal("wagner.static.reversal: unknown control 'aileron' (the bact model has: delta)",
                 errmsg(wg.static.reversal, b, { control = "aileron" }))
    assert.equal("wagner.static.reversal: unknown output 'drag' (the bact model has: lift, moment)",
                 errmsg(wg.static.reversal, b, { output = "drag" }))
    assert.equal("wagner.static.reversal: option 'output' = 3 is out of range (the bact model has 2 "
                 .. "outputs)", errmsg(wg.static.reversal, b, { output = 3 }))
    assert.equal("wagner.static.reversal: option 'control' = 0 is out of range (the bact model has 1 "
                 .. "control input)", errmsg(wg.static.reversal, b, { control = 0 }))
    assert.equal("wagner.static.reversal: option 'output' must be a name or an index, got a "
                 .. "non-integer number", errmsg(wg.static.reversal, b, { output = 1.5 }))
    assert.equal("wagner.static.reversal: option 'control' must be a name or an index, got table",
                 errmsg(wg.static.reversal, b, { control = {} }))
    assert.equal("wagner.static.reversal: unknown option 'input' (allowed: mach, control, output, Qc, Ly, Lu)",
                 errmsg(wg.static.reversal, b, { input = 1 }))
    assert.equal("wagner.static.response: bad argument #2: dynamic pressure (a number) expected, got "
                 .. "no value", errmsg(wg.static.response, b))
    assert.equal("wagner.static.response: bad argument #2: dynamic pressure must be finite, got inf",
                 errmsg(wg.static.response, b, math.huge))
    local qD = wg.static.divergence(b)
    local msg = errmsg(wg.static.response, b, qD)
    assert.truthy(msg:find("^wagner%.static%.response: K %- q Q%(0%) is singular %(condition number "),
                  msg)
    assert.truthy(msg:find(string.format("at q = %.10g: q is a divergence dynamic pressure of the bact model", qD), 1, true), msg)
  end)
end)

describe("wagner.model.bact and wagner.model.nata", function()
  local function same_model(m1, m2)
    local M1, B1, K1 = m1:matrices()
    local M2, B2, K2 = m2:matrices()
    for _, pair in ipairs { { M1, M2 }, { B1, B2 }, { K1, K2 }, { m1:Q(0.07), m2:Q(0.07) },
                            { m1:A(30, 1.1), m2:A(30, 1.1) } } do
      assert.is_true(pair[1]:allclose(pair[2], 1e-14, 0), "differ")
    end
  end

  it("have the data files' numbers as defaults", function()
    same_model(wg.model.bact(), wg.model.bact(wg.data.load("bact").params))
    same_model(wg.model.nata(), wg.model.nata(wg.data.load("nata").params))
    same_model(wg.model.bact {}, wg.model.bact())
  end)

  it("build the documented matrices (SI, from the sources' units)", function()
    local ft, lbf = 0.3048, 4.4482216152605
    local b = wg.model.bact()
    local M, B, K = b:matrices()
    assert.is_true(rel(M(1, 1), 6.08 * lbf / ft) < 1e-14)
    assert.is_true(rel(K(2, 2), 3000 * lbf * ft) < 1e-14)
    assert.is_true(rel(B(1, 1), M(1, 1) * 2 * 0.0014 * math.sqrt(K(1, 1) / M(1, 1))) < 1e-14)
    local info = b:info()
    assert.equal("bact", info.kind)
    assert.is_true(rel(info.bref, 1.333 * ft / 2) < 1e-14)
    assert.equal(4, info.nx)
    -- Q(0): the steady stiffness S [0 -CL_a; 0 c CM_a]
    local Q0 = b:Q(0)
    local S, c = 3.556 * ft * ft, 1.333 * ft
    assert.is_true(rel(Q0(1, 2).re, -S * 4.584) < 1e-14 and Q0(1, 1).re == 0 and Q0(2, 1).re == 0)
    assert.is_true(rel(Q0(2, 2).re, S * c * 1.490) < 1e-14)
    local n = wg.model.nata()
    local Mn, Bn, Kn = n:matrices()
    assert.equal(12.387, Mn(1, 1))
    assert.is_true(rel(Mn(1, 2), 2.049 * 0.331 * 0.135) < 1e-14)
    assert.equal(27.43, Bn(1, 1))
    assert.equal(6.833, Kn(2, 2))
    assert.equal(0.135, n:info().bref)
  end)

  it("derive c_m_alpha and I_alpha from the fields they depend on", function()
    local n = wg.model.nata { a = -0.2, c_l_alpha = 6 }
    assert.is_true(rel(n:Q(0)(2, 2).re, 2 * 0.135 ^ 2 * 0.3 * 6) < 1e-14)
    local n2 = wg.model.nata { a = -0.2, c_l_alpha = 6, c_m_alpha = 1 }
    assert.is_true(rel(n2:Q(0)(2, 2).re, 2 * 0.135 ^ 2) < 1e-14)
    local M = wg.model.nata { x_alpha = 0.2 }:matrices()
    assert.is_true(rel(M(2, 2), 0.0517 + 2.049 * 0.2 ^ 2 * 0.135 ^ 2) < 1e-14)
    local M3 = wg.model.nata { I_alpha = 0.07 }:matrices()
    assert.equal(0.07, M3(2, 2))
    -- the bundled parameter set stores I_cg, not I_alpha: changing x_alpha alone changes
    -- I_alpha = I_cg + m_W (x_alpha b)^2 with it (it used to keep the inertia of x_alpha = 0.331)
    local p = {}
    for k, v in pairs(wg.data.load("nata").params) do p[k] = v end
    assert.is_nil(p.I_alpha)
    p.x_alpha = 0.25
    local M4 = wg.model.nata(p):matrices()
    assert.is_true(rel(M4(2, 2), 0.0517 + 2.049 * 0.25 ^ 2 * 0.135 ^ 2) < 1e-14)
    local full = wg.model.nata_params(p)
    assert.equal(M4(2, 2), full.I_alpha)
    assert.equal((0.5 + p.a) * p.c_l_alpha, full.c_m_alpha)
    assert.truthy(errmsg(wg.model.nata, { I_alpha = 0.07, I_cg = 0.05 }):find("give I_alpha", 1, true))
    -- span scales the aerodynamics only
    local s = wg.model.nata { span = 0.6 }
    assert.is_true(s:Q(0.1):allclose(0.6 * wg.model.nata():Q(0.1), 1e-14, 0))
  end)

  it("reject unknown fields and bad values with clear messages", function()
    assert.equal("wagner.model.bact: unknown option 'mass' (allowed: m, I_theta, s_htheta, K_h, "
                 .. "K_theta, zeta_h, zeta_theta, S, c, l, CL_alpha, CM_alpha, CL_alphadot, "
                 .. "CM_alphadot, CL_q, CM_q, CL_delta, CM_delta)",
                 errmsg(wg.model.bact, { mass = 1 }))
    assert.equal("wagner.model.nata: unknown option 'rho' (allowed: b, a, m_W, m_T, x_alpha, "
                 .. "I_alpha, I_cg, c_h, c_alpha, k_h, k_alpha, c_l_alpha, c_m_alpha, span)",
                 errmsg(wg.model.nata, { rho = 1.225 }))
    assert.equal("wagner.model.bact: option 'm' must be a number, got string",
                 errmsg(wg.model.bact, { m = "6" }))
    assert.equal("wagner.model.bact: option 'K_h' must be finite, got inf",
                 errmsg(wg.model.bact, { K_h = math.huge }))
    assert.equal("wagner.model.bact: option 'CL_q' is NaN", errmsg(wg.model.bact, { CL_q = 0 / 0 }))
    assert.equal("wagner.model.bact: bad argument #1: table of parameters expected, got number",
                 errmsg(wg.model.bact, 3))
    assert.equal("wagner.model.bact: expected at most 1 arguments, got 2",
                 errmsg(wg.model.bact, {}, {}))
    assert.equal("wagner.model.bact: m must be > 0, got -1", errmsg(wg.model.bact, { m = -1 }))
    assert.equal("wagner.model.bact: zeta_theta must be >= 0, got -0.01",
                 errmsg(wg.model.bact, { zeta_theta = -0.01 }))
    assert.truthy(errmsg(wg.model.bact, { s_htheta = 100 }):find(
      "wagner.model.bact: the mass matrix is not positive definite: m I_theta - s_htheta^2 = ", 1, true))
    assert.equal("wagner.model.nata: k_alpha must be > 0, got 0", errmsg(wg.model.nata, { k_alpha = 0 }))
    assert.equal("wagner.model.nata: span must be > 0, got -0.6", errmsg(wg.model.nata, { span = -0.6 }))
    assert.truthy(errmsg(wg.model.nata, { I_alpha = 0.0005 }):find(
      "wagner.model.nata: the mass matrix is not positive definite: m_T I_alpha - (m_W x_alpha b)^2 = ",
      1, true))
  end)
end)
