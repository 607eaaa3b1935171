-- Nonlinear elements and systems from Lua: construction, composition onto models, evaluation
-- against forces written out independently here, the Lua trampoline and its errors.
local wg = require "wagner"

local function lee()
  return wg.model.section(wg.data.load("lee_airfoil"))
end

local function maxabs(A)
  local m, n = A:size()
  local r = 0
  for i = 1, m do for j = 1, n do r = math.max(r, math.abs(A(i, j))) end end
  return r
end

describe("wagner.nl elements", function()
  it("evaluate their laws", function()
    local c = wg.nl.cubic { dof = "alpha", k3 = 80, k1 = 2 }
    local F, d = c:force(0.3)
    assert.near(2 * 0.3 + 80 * 0.027, F, 1e-14)
    assert.near(2 + 240 * 0.09, d.Fu, 1e-12)
    local fp = wg.nl.freeplay { dof = 1, delta = 0.01, K = 3, offset = 0.002 }
    assert.near(0, (fp:force(0.005)), 0)
    assert.near(3 * (0.05 - 0.002 - 0.01), (fp:force(0.05)), 1e-15)
    assert.near(3 * (-0.05 - 0.002 + 0.01), (fp:force(-0.05)), 1e-15)
    local pw = wg.nl.pwl { dof = 1, breakpoints = { -1, 1 }, slopes = { 5, 1, 5 }, f1 = -1 }
    assert.near(-1 + 1 * 0.5, (pw:force(-0.5)), 1e-15)
    assert.near(1 + 5 * 1, (pw:force(2)), 1e-14)
    local fr = wg.nl.friction { dof = 1, Fc = 2, vs = 0.1 }
    assert.near(2 * math.tanh(0.5 / 0.1), (fr:force(0, 0.05 * 10)), 1e-14)
    local bw = wg.nl.boucwen { dof = 1, k = 4, alpha = 0.25, A = 1, beta = 0.5, gamma = 0.5 }
    local Fb, db = bw:force(0.2, 1.0, 0.1)
    assert.near(0.25 * 4 * 0.2 + 0.75 * 4 * 0.1, Fb, 1e-15)
    assert.near(1.0 * (1 - (0.5 + 0.5) * 0.1), db.Z, 1e-15)
    local st = wg.nl.stall { a = { 0, 1 }, d = { 1, 0.1 }, w = { 1, -0.5 }, c3 = -2 }
    assert.near(1.225 * 9 * (-2) * 0.1 ^ 3, (st:force(0.1, 0, 0, 3, 1.225)), 1e-15)
    assert.same({ k1 = 2, k2 = 0, k3 = 80 }, c:params())
    assert.equal("freeplay", fp:kind())
    assert.truthy(tostring(c):find("k3 = 80", 1, true))
  end)

  it("reject bad fields with the field and the value", function()
    local function err(f, t)
      local ok, e = pcall(f, t)
      assert.is_false(ok)
      return e
    end
    assert.truthy(err(wg.nl.freeplay, { dof = 1, delta = -1, K = 1 }):find("delta", 1, true))
    assert.truthy(err(wg.nl.cubic, { dof = 1 }):find("k3", 1, true))
    assert.truthy(err(wg.nl.cubic, { k3 = 1 }):find("dof", 1, true))
    assert.truthy(err(wg.nl.cubic, { dof = 1, a = { 1 }, k3 = 1 }):find("not both", 1, true))
    assert.truthy(err(wg.nl.cubic, { dof = 0, k3 = 1 }):find("dof", 1, true))
    assert.truthy(err(wg.nl.pwl, { dof = 1, breakpoints = { 1, 0 }, slopes = { 1, 2, 3 } }):find("breakpoint", 1, true))
    assert.truthy(err(wg.nl.pwl, { dof = 1, breakpoints = { 1 }, slopes = { 1 } }):find("slopes", 1, true))
    assert.truthy(err(wg.nl.friction, { dof = 1, Fc = 1, vs = -1 }):find("vs", 1, true))
    assert.truthy(err(wg.nl.poly, { dof = 1, k3 = 0 / 0 }):find("finite", 1, true))
    assert.truthy(err(wg.nl.cubic, { dof = 1, k3 = 1, bogus = 2 }):find("unknown option 'bogus'", 1, true))
    assert.truthy(err(wg.nl.stall, { a = { 0, 1 }, c3 = 1 }):find("'d'", 1, true))
  end)
end)

describe("wagner.system on a model", function()
  it("adds the cubic pitch moment through G (Lee, beta = 80 relative to K_alpha)", function()
    local sec = lee()
    local U = 8
    local sys = wg.system(sec, { U = U, elements = { wg.nl.cubic { dof = "alpha", k3 = 80, relative = true } } })
    local x = sys:state { h = 0.02, alpha = 0.2, alpha_dot = -0.1, aero1 = 0.01 }
    local A, G = sec:A(U), sec:G(U)
    local _, _, K = sec:matrices()
    local f = { 0, -80 * K(2, 2) * 0.2 ^ 3 }
    local expect = A * x + G * wg.mat { { f[1] }, { f[2] } }
    assert.is_true(maxabs(sys:f(x) - expect) <= 1e-14 * maxabs(expect))
    local J, Jfd = sys:jac(x), sys:jac_fd(x)
    assert.is_true(maxabs(J - Jfd) <= 1e-6 * maxabs(J))
    assert.same({ "h", "alpha", "h_dot", "alpha_dot", "aero1", "aero2", "aero3", "aero4" }, sys:names())
  end)

  it("names a modal model's own coordinates: dof = \"torsion\" is the combination vector {0, 1}", function()
    -- a 2-mode modal model with mode names, given lag states by a Roger fit
    local M, C = wg.mat, wg.complex
    local ks = { 0, 0.1, 0.25, 0.5, 0.8, 1.2, 2.0 }
    local Q = {}
    for i, k in ipairs(ks) do
      Q[i] = M.zeros(2, 2, "complex")
      for r = 1, 2 do for c = 1, 2 do Q[i]:set(r, c, C(0.1 * (r - c) + 0.02 * k * k, 0.05 * k * (r + c))) end end
    end
    local modal = wg.model.modal { M = M.diag { 2, 1 }, K = M.diag { 50, 200 }, k = ks, Q = Q,
                                   zeta = { 0.01, 0.02 }, names = { "bending", "torsion" } }
    local rm = wg.rfa.fit(modal, { k = ks, method = "roger", nlags = 2 }):model(modal)
    local U, k3 = 3, 40
    local named = wg.system(rm, { U = U, elements = { wg.nl.cubic { dof = "torsion", k3 = k3 } } })
    local combo = wg.system(rm, { U = U, elements = { wg.nl.cubic { a = { 0, 1 }, k3 = k3 } } })
    local names = named:names()
    assert.same({ "bending", "torsion", "bending_dot", "torsion_dot" },
                { names[1], names[2], names[3], names[4] })
    assert.equal(rm:info().nx, #names)
    local x = named:state { bending = 0.03, torsion = 0.2, torsion_dot = -0.1 }
    -- independently: the linear part from the model's own A and G, the cubic force on torsion
    local A, G = rm:A(U), rm:G(U)
    local expect = A * x + G * wg.mat { { 0 }, { -k3 * 0.2 ^ 3 } }
    assert.is_true(maxabs(named:f(x) - expect) <= 1e-13 * maxabs(expect))
    assert.is_true(maxabs(named:f(x) - combo:f(x)) == 0)
    -- a name the model does not have lists the ones it does
    local ok, msg = pcall(wg.system, rm, { U = U, elements = { wg.nl.cubic { dof = "alpha", k3 = 1 } } })
    assert.is_false(ok)
    assert.truthy(msg:find("has no coordinate named 'alpha' (its coordinates: bending, torsion", 1, true))
  end)

  it("has named parameters, q, and parameter derivatives", function()
    local sec = lee()
    local sys = sec:system { U = 5, elements = { wg.nl.cubic { dof = 2, k3 = 10, name = "pitch" } } }
    local names, vals = sys:params()
    assert.same({ "U", "rho", "mach", "q", "mu", "a", "x_alpha", "r_alpha", "omega_ratio",
                  "zeta_h", "zeta_alpha", "pitch.k1", "pitch.k2", "pitch.k3" }, names)
    assert.equal(0.5 * 25, vals.q) -- rho = 1 for the nondimensional section
    assert.equal(100, vals.mu)
    assert.equal(10, vals["pitch.k3"])
    sys:set { ["pitch.k3"] = 20 }
    assert.equal(20, sys:get("pitch.k3"))
    sys:set("q", 0.5 * 1 * 36)   -- rho = 1 for the nondimensional section: U = 6
    assert.near(6, sys:get("U"), 1e-14)
    sys:set("U", 7)
    assert.near(0.5 * 49, sys:get("q"), 1e-13)
    sys:set("U", 6)
    -- df/dq = df/dU / (rho U)
    local xq = sys:state { alpha = 0.2, h_dot = -0.1 }
    local dq, dU = sys:dfdp(xq, "q"), sys:dfdp(xq, "U")
    assert.is_true(maxabs(dq - dU / 6) <= 1e-12 * maxabs(dq))
    local x = sys:state { alpha = 0.3, h_dot = 0.1 }
    local h = 1e-5
    local d = sys:dfdp(x, "U")
    sys:set("U", 6 + h)
    local fp = sys:f(x)
    sys:set("U", 6 - h)
    local fm = sys:f(x)
    sys:set("U", 6)
    assert.is_true(maxabs(d - (fp - fm) / (2 * h)) <= 1e-6 * maxabs(d))
    local dk = sys:dfdp(x, "pitch.k3")
    local G = sec:G(6)
    assert.near(-0.3 ^ 3 * G(4, 2), dk(4), 1e-14)
    assert.has_error(function() sys:get("nope") end)
    local ok, e = pcall(sys.get, sys, "nope")
    assert.truthy(e:find("parameters: U, rho", 1, true))
  end)

  it("varies model fields on its own copy of the model", function()
    local sec = lee()
    local cubic = wg.nl.cubic { dof = "alpha", k3 = 80, relative = true }
    local sys = sec:system { U = 5, elements = { cubic } }
    sys:set("mu", 50):set("omega_ratio", 0.3)
    local d = wg.data.load("lee_airfoil")
    d.mu, d.omega_ratio = 50, 0.3
    local other = wg.model.section(d):system { U = 5, elements = { cubic } }
    local x = sys:state { h = 0.1, alpha = 0.2, alpha_dot = 0.3, aero2 = 0.01 }
    assert.is_true(maxabs(sys:f(x) - other:f(x)) <= 1e-14 * maxabs(other:f(x)))
    -- the caller's model is untouched
    local fresh = sec:system { U = 5, elements = { cubic } }
    assert.equal(100, fresh:get("mu"))
    -- df/dmu by differences of the independently built variants
    local dmu = sys:dfdp(x, "mu")
    local function f_at(mu)
      local dd = wg.data.load("lee_airfoil")
      dd.mu, dd.omega_ratio = mu, 0.3
      return wg.model.section(dd):system { U = 5, elements = { cubic } }:f(x)
    end
    local ref = (f_at(50.01) - f_at(49.99)) / 0.02
    assert.is_true(maxabs(dmu - ref) <= 1e-5 * maxabs(ref))
    -- an invalid value is refused and the old one kept
    local ok, e = pcall(sys.set, sys, "mu", -1)
    assert.is_false(ok)
    assert.truthy(e:find("mu", 1, true))
    assert.equal(50, sys:get("mu"))
  end)

  it("carries elements added to the model, and switching functions for freeplay", function()
    local sec = lee()
    sec:add(wg.nl.freeplay { dof = "alpha", delta = 0.01, K = 1, k_lin = 1, relative = true })
    assert.equal(1, #sec:elements())
    local sys = sec:system { U = 4 }
    local nx, np, nsw = sys:size()
    assert.equal(8, nx)
    assert.equal(2, nsw)
    local g = sys:switching(sys:state { alpha = 0.004 })
    assert.near(0.004 - 0.01, g[1], 1e-15)
    assert.near(0.004 + 0.01, g[2], 1e-15)
    -- inside the gap the pitch spring is gone: f equals A x + G (K_alpha alpha) e_alpha
    local x = sys:state { alpha = 0.004 }
    local A, G = sec:A(4), sec:G(4)
    local _, _, K = sec:matrices()
    local expect = A * x + G * wg.mat { { 0 }, { K(2, 2) * 0.004 } }
    assert.is_true(maxabs(sys:f(x) - expect) <= 1e-14 * maxabs(expect))
  end)

  it("adds the NATA stall loads of Abdelkefi & Ghommem 2013 Eqs. 2-4 (cubic part) and the identified pitch spring", function()
    local data = wg.data.load("nata")
    local p = data.params
    local m = wg.model.nata(p)
    local cs = 3.2
    local kp = data.nonlinear.k_alpha_poly
    local sys = wg.system(m, { U = 11, rho = 1.225, elements = {
      wg.nl.nata_stall { params = p, c_s = cs },
      wg.nl.poly { dof = "alpha", k = kp, k_lin = kp[1], name = "spring" } } })
    local h, al, hd, ad = 0.01, 0.12, -0.05, 0.3
    local x = sys:state { h = h, alpha = al, h_dot = hd, alpha_dot = ad }
    local U, rho, s = 11, 1.225, p.span
    local aeff = al + hd / U + (0.5 - p.a) * p.b * ad / U
    local Lnl = rho * U ^ 2 * p.b * s * p.c_l_alpha * (-cs * aeff ^ 3)
    local c_m_alpha = wg.model.nata_params(p).c_m_alpha -- derived: (1/2 + a) c_l_alpha
    assert.equal((0.5 + p.a) * p.c_l_alpha, c_m_alpha)
    local Mnl = rho * U ^ 2 * p.b ^ 2 * s * c_m_alpha * (-cs * aeff ^ 3)
    local Ms = 0 -- the spring beyond its linear term: sum_{i >= 2} k_i alpha^i
    for i = 2, #kp do Ms = Ms + kp[i] * al ^ i end
    local A, G = m:A(U, rho), m:G(U, rho)
    local expect = A * x + G * wg.mat { { -Lnl }, { Mnl - Ms } }
    assert.is_true(maxabs(sys:f(x) - expect) <= 1e-13 * maxabs(expect))
    local J, Jfd = sys:jac(x), sys:jac_fd(x)
    assert.is_true(maxabs(J - Jfd) <= 1e-6 * maxabs(J))
    assert.has_error(function() wg.nl.nata_stall { params = p } end)
  end)

  it("refuses what it cannot compose", function()
    local theo = wg.model.section { mu = 100, a = -0.5, x_alpha = 0.25, r_alpha = 0.5, omega_ratio = 0.2, aero = "theodorsen" }
    local ok, e = pcall(wg.system, theo, { U = 1 })
    assert.is_false(ok)
    assert.truthy(e:find("no time-domain form", 1, true))
    ok, e = pcall(wg.system, lee(), { elements = { wg.nl.cubic { dof = "theta", k3 = 1 } } })
    assert.truthy(e:find("no coordinate named 'theta'", 1, true))
    ok, e = pcall(wg.system, lee(), { elements = { wg.nl.cubic { a = { 1, 2, 3 }, k3 = 1 } } })
    assert.truthy(e:find("must hold 2 weights", 1, true))
    ok, e = pcall(wg.system, lee(), { U = -1 })
    assert.truthy(e:find("'U' must be >= 0", 1, true))
    ok, e = pcall(wg.system, lee(), { elements = { 42 } })
    assert.truthy(e:find("elements[1] must be a wagner.Element", 1, true))
  end)
end)

describe("Lua-defined systems", function()
  it("integrate through the trampoline and report the function evaluations", function()
    local calls = 0
    local s = wg.system { nx = 2, params = { w = 2 }, names = { "y", "v" },
      f = function(t, x, p) calls = calls + 1; return { x[2], -p.w ^ 2 * x[1] } end }
    local tr = wg.ode.solve(s, { x0 = { y = 1 }, t = 3, method = "dop853", rtol = 1e-11, atol = 1e-13 })
    local _, x = tr:last()
    assert.near(math.cos(6), x(1), 1e-9)
    assert.near(-2 * math.sin(6), x(2), 2e-9)
    assert.equal(calls, tr:stats().fevals)
    s:set("w", 3)
    assert.equal(3, s:get("w"))
  end)

  it("use the Lua Jacobian when given, and check it against differences", function()
    local s = wg.system { nx = 2, f = function(t, x) return { x[2], -math.sin(x[1]) } end,
      jac = function(t, x) return { { 0, 1 }, { -math.cos(x[1]), 0 } } end }
    local J, Jfd = s:jac({ 0.3, 0.1 }), s:jac_fd({ 0.3, 0.1 })
    assert.is_true(maxabs(J - Jfd) < 1e-7)
    assert.near(-math.cos(0.3), J(2, 1), 1e-15)
  end)

  it("re-raise a callback's error unchanged and refuse re-entry", function()
    local marker = setmetatable({}, { __tostring = function() return "marker" end })
    local s = wg.system { nx = 1, f = function(t, x) if t > 0.5 then error(marker) end return { -x[1] } end }
    local ok, e = pcall(wg.ode.solve, s, { x0 = { 1 }, t = 1 })
    assert.is_false(ok)
    assert.equal(marker, e)
    -- the system is usable again after the error
    local s2 = wg.system { nx = 1, f = function(t, x) return { -x[1] } end }
    local r
    r = wg.system { nx = 1, f = function(t, x) wg.ode.solve(r, { x0 = { 1 }, t = 1 }) return { 0 } end }
    ok, e = pcall(wg.ode.solve, r, { x0 = { 1 }, t = 1 })
    assert.truthy(tostring(e):find("already in use", 1, true))
    assert.truthy(wg.ode.solve(s2, { x0 = { 1 }, t = 1 }))
    local bad = wg.system { nx = 2, f = function() return { 1 } end }
    ok, e = pcall(wg.ode.solve, bad, { x0 = { 0, 0 }, t = 1 })
    assert.truthy(e:find("returned 1 values, expected 2", 1, true))
    local nan = wg.system { nx = 1, f = function() return { 0 / 0 } end }
    ok, e = pcall(wg.ode.solve, nan, { x0 = { 0 }, t = 1 })
    assert.truthy(e:find("not finite", 1, true))
  end)
end)
