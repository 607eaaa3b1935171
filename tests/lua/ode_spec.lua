-- Time integration from Lua: wagner.ode.solve with every method, the stepper, events and
-- Poincare sections, Trajectory methods, LCO and spectrum analysis, delay equations and
-- brute-force sweeps. Every check is against an independent value: closed-form solutions of
-- linear and piecewise-linear oscillators, the method-of-steps solution of x' = -x(t - 1),
-- the van der Pol limit cycle, the normal form of a supercritical Hopf bifurcation, the
-- convergence order of the fixed-step methods, or counts kept by the test itself.
local wg = require "wagner"

local pi = math.pi

-- x'' + 2 z w x' + w^2 x = 0, x(0) = 1, x'(0) = 0
local W, Z = 2, 0.1
local WD = W * math.sqrt(1 - Z * Z)
local function exact(t)
  local e = math.exp(-Z * W * t)
  return e * (math.cos(WD * t) + Z * W / WD * math.sin(WD * t)), -e * (W * W / WD) * math.sin(WD * t)
end

-- the oscillator as a Lua system (second-order form: n2 = 1) that counts its f and jac calls
local function oscillator(n2, with_jac)
  local count = { f = 0, jac = 0 }
  local sys = wg.system {
    nx = 2, n2 = n2, names = { "x", "v" }, params = { w = W, z = Z },
    f = function(_, x, p)
      count.f = count.f + 1
      return { x[2], -2 * p.z * p.w * x[2] - p.w * p.w * x[1] }
    end,
    jac = with_jac and function(_, _, p)
      count.jac = count.jac + 1
      return { { 0, 1 }, { -p.w * p.w, -2 * p.z * p.w } }
    end or nil,
  }
  return sys, count
end

-- the same oscillator as a composed (C) system of a polynomial model
local function oscillator_model()
  local m = wg.model.polynomial { M = wg.mat { { 1 } }, B = wg.mat { { 2 * Z * W } },
                                  K = wg.mat { { W * W } }, Q = { wg.mat { { 0 } } } }
  return wg.system(m, {})
end

local function err_at(tr, k)
  local t, x = tr:at(k)
  local xe, ve = exact(t)
  return math.max(math.abs(x(1) - xe), math.abs(x(2) - ve))
end

local function maxerr(tr)
  local e = 0
  for k = 1, #tr do e = math.max(e, err_at(tr, k)) end
  return e
end

local function errmsg(f, ...)
  local ok, e = pcall(f, ...)
  assert.is_false(ok, "expected an error")
  return tostring(e)
end

local ADAPTIVE = { dopri5 = 1e-8, dop853 = 1e-8, cvode_bdf = 1e-7, cvode_adams = 1e-7 }
local FIXED = { rk4 = 4, newmark = 2, hlms = 2, hlms_pc = 2 }

describe("wagner.ode.solve on a damped linear oscillator", function()
  it("lists the methods", function()
    local m = wg.ode.methods()
    assert.is_true(#m >= 8)
    for _, name in ipairs(m) do
      assert.is_true(ADAPTIVE[name] ~= nil or FIXED[name] ~= nil, "untested method " .. name)
    end
  end)

  it("reaches the closed-form solution with every method at the tout times", function()
    local tout = { 1, 2.5, 5 }
    for _, name in ipairs(wg.ode.methods()) do
      local sys, count = oscillator(1)
      if ADAPTIVE[name] then
        local tr = wg.ode.solve(sys, { x0 = { 1, 0 }, t = 5, method = name, rtol = 1e-10, atol = 1e-12, tout = tout })
        assert.equal(3, #tr, name)
        for k = 1, 3 do assert.equal(tout[k], (tr:at(k))) end
        assert.is_true(maxerr(tr) < ADAPTIVE[name], name .. ": error " .. maxerr(tr))
        assert.equal(count.f, tr:stats().fevals, name)
      else
        -- fixed step: the error at h = 1e-3 is small, and halving h divides it by 2^order
        local e = {}
        for i, h in ipairs { 2e-3, 1e-3 } do
          count.f = 0
          local tr = wg.ode.solve(sys, { x0 = { 1, 0 }, t = 5, method = name, h = h, tout = tout })
          for k = 1, 3 do assert.equal(tout[k], (tr:at(k))) end
          e[i] = maxerr(tr)
          assert.equal(count.f, tr:stats().fevals, name)
          -- 5 / h steps, on the grid
          assert.equal(math.floor(5 / h + 0.5), tr:stats().steps, name)
        end
        local order = FIXED[name]
        local bound = order == 4 and 1e-10 or 2e-5
        assert.is_true(e[2] < bound, name .. ": error " .. e[2])
        local ratio = e[1] / e[2]
        assert.is_true(ratio > 0.85 * 2 ^ order and ratio < 1.15 * 2 ^ order,
                       name .. ": error ratio " .. ratio .. " for order " .. order)
      end
    end
  end)

  it("reports complete statistics, and counts Jacobian calls", function()
    local sys, count = oscillator(1, true)
    local tr = wg.ode.solve(sys, { x0 = { 1, 0 }, t = 5, method = "cvode_bdf", rtol = 1e-9, atol = 1e-12, tout = { 5 } })
    local st = tr:stats()
    for _, k in ipairs { "steps", "rejected", "fevals", "jevals", "lu", "newton_fails", "events" } do
      assert.equal("integer", math.type(st[k]), k)
      assert.is_true(st[k] >= 0, k)
    end
    assert.equal(count.f, st.fevals)
    assert.equal(count.jac, st.jevals)
    assert.is_true(st.jevals > 0 and st.lu > 0)
    assert.is_true(maxerr(tr) < 1e-7)
    -- newmark: one Jacobian per step on a linear problem (Newton converges in one iteration)
    count.f, count.jac = 0, 0
    local trn = wg.ode.solve(sys, { x0 = { 1, 0 }, t = 1, method = "newmark", h = 0.01, tout = { 1 } })
    assert.equal(count.f, trn:stats().fevals)
    assert.equal(count.jac, trn:stats().jevals)
    assert.equal(100, trn:stats().steps)
  end)

  it("runs the second-order methods on a composed model system", function()
    local sys = oscillator_model()
    assert.same({ "q1", "q1_dot" }, sys:names())
    for _, name in ipairs { "newmark", "hlms", "hlms_pc" } do
      local e = {}
      for i, h in ipairs { 2e-3, 1e-3 } do
        local tr = wg.ode.solve(sys, { x0 = { 1, 0 }, t = 5, method = name, h = h, dt = 0.5 })
        e[i] = maxerr(tr)
      end
      assert.is_true(e[2] < 2e-5, name .. ": error " .. e[2])
      assert.is_true(e[1] / e[2] > 3.4 and e[1] / e[2] < 4.6, name .. ": ratio " .. e[1] / e[2])
    end
  end)

  it("needs the second-order form for newmark", function()
    local sys = oscillator(0)
    assert.truthy(errmsg(wg.ode.solve, sys, { x0 = { 1, 0 }, t = 1, method = "newmark", h = 0.01 }):find("n2", 1, true))
  end)

  it("puts dt output exactly on t0 + k dt and ends on t1", function()
    local sys = oscillator(0)
    local tr = wg.ode.solve(sys, { x0 = { x = 1 }, t = { 0, 5 }, dt = 0.1, rtol = 1e-10, atol = 1e-12 })
    assert.equal(51, #tr)
    local T = tr:times()
    for k = 1, 51 do assert.equal(0 + (k - 1) * 0.1, T(k, 1)) end
    assert.equal(5, T(51, 1))
    assert.is_true(maxerr(tr) < 1e-8)
    -- a shifted start: the oscillator is autonomous, so x(t) = exact(t - t0)
    local tr2 = wg.ode.solve(sys, { x0 = { 1, 0 }, t = { 1, 2 }, dt = 0.25, rtol = 1e-10, atol = 1e-12 })
    local T2 = tr2:times()
    assert.equal(5, #tr2)
    for k = 1, 5 do assert.equal(1 + (k - 1) * 0.25, T2(k, 1)) end
    local _, x = tr2:last()
    assert.near((exact(1)), x(1), 1e-8)
    -- without tout or dt: every step, from t0 to t1
    local tr3 = wg.ode.solve(sys, { x0 = { 1, 0 }, t = 5, method = "dop853", rtol = 1e-10, atol = 1e-12 })
    assert.equal(tr3:stats().steps + 1, #tr3)
    assert.equal(0, (tr3:at(1)))
    assert.equal(5, (tr3:last()))
    assert.is_true(maxerr(tr3) < 1e-8)
  end)

  it("re-raises a Lua error of f unchanged", function()
    local sys = wg.system { nx = 1, f = function() error("kaboom in f") end }
    assert.truthy(errmsg(wg.ode.solve, sys, { x0 = { 1 }, t = 1 }):find("kaboom in f", 1, true))
    local obj = { code = 7 }
    local bad = wg.system { nx = 1, f = function() error(obj) end }
    local ok, e = pcall(wg.ode.solve, bad, { x0 = { 1 }, t = 1 })
    assert.is_false(ok)
    assert.equal(obj, e)
  end)
end)

describe("wagner.ode.new (the stepper)", function()
  it("advances in pieces to the closed-form solution", function()
    local sys, count = oscillator(0)
    local ode = wg.ode.new(sys, { method = "dop853", rtol = 1e-11, atol = 1e-13 })
    assert.truthy(tostring(ode):find("wagner.Ode", 1, true))
    ode:init(0, { 1, 0 })
    assert.equal(0, ode:time())
    for _, t1 in ipairs { 0.7, 2, 3.3, 5 } do
      local tr = ode:advance(t1)
      assert.equal(t1, ode:time())
      assert.equal(t1, (tr:last()))
      local x = ode:state()
      local xe, ve = exact(t1)
      assert.near(xe, x(1), 1e-9)
      assert.near(ve, x(2), 1e-9)
    end
    assert.equal(count.f, ode:stats().fevals)
    assert.is_true(ode:stats().steps > 0)
    -- init restarts
    ode:init(0, { x = 1 })
    assert.equal(0, ode:time())
    ode:advance(2.5)
    assert.near((exact(2.5)), ode:state()(1), 1e-9)
    assert.truthy(errmsg(ode.advance, ode, 1):find("after the current time", 1, true))
    assert.truthy(errmsg(ode.init, ode, 0, { 1 }):find("2 states", 1, true))
  end)

  it("appends to a trajectory", function()
    local sys = oscillator(0)
    local ode = wg.ode.new(sys, { method = "dopri5", rtol = 1e-10, atol = 1e-12, tout = { 0.5, 1, 1.5, 2, 3, 4 } })
    ode:init(0, { 1, 0 })
    local tr = ode:advance(1.2)
    assert.equal(2, #tr)
    local same = ode:advance(4, tr)
    assert.is_true(rawequal(tr, same))
    assert.equal(6, #tr)
    local T = tr:times()
    for k, t in ipairs { 0.5, 1, 1.5, 2, 3, 4 } do assert.equal(t, T(k, 1)) end
    assert.is_true(maxerr(tr) < 1e-8)
    -- every-step output: the pieces join without a repeated point
    local ode2 = wg.ode.new(sys, { method = "dopri5", rtol = 1e-10, atol = 1e-12 })
    ode2:init(0, { 1, 0 })
    local tr2 = ode2:advance(1.2)
    ode2:advance(3, tr2)
    local T2 = tr2:times()
    for k = 2, #tr2 do assert.is_true(T2(k, 1) > T2(k - 1, 1)) end
    assert.equal(3, T2(#tr2, 1))
  end)

  -- a stepper has no interval, so an output spacing cannot become output times: dt (and x0,
  -- t, partial, which belong to init, advance and solve) are refused with the reason
  it("refuses dt, x0 and t in wagner.ode.new", function()
    local sys = oscillator(0)
    for _, k in ipairs { "dt", "x0", "t" } do
      local ok, e = pcall(wg.ode.new, sys, { method = "dop853", [k] = k == "x0" and { 1, 0 } or 0.5 })
      assert.is_false(ok)
      assert.truthy(e:find("option '" .. k .. "' does not apply to a stepper", 1, true), e)
    end
  end)
end)

-- RK4 steps end on the grid t0 + k h (summing t += h would drift: after 2500 steps of 2e-3
-- the time would be 4.9999999999996714, and a sliver step of 3.3e-13 would follow)
it("rk4 steps on the grid t0 + k h", function()
  local sys = wg.system { nx = 2, f = function(_, x) return { x[2], -x[1] } end }
  local tr = wg.ode.solve(sys, { x0 = { 1, 0 }, t = 5, method = "rk4", h = 2e-3 })
  assert.equal(2500, tr:stats().steps)
  local T = tr:times()
  for k = 1, #tr do assert.near((k - 1) * 2e-3, T(k, 1), 1e-15 * k) end
end)

describe("events", function()
  -- x'' + F(x) = 0, F the freeplay law with K = 1, delta = 1/2 (the model's own K is 0).
  -- From x = 1 at rest: x = 1/2 + cos(t)/2 until x = 1/2 at t = pi/2 with x' = -1/2; free
  -- flight across the gap (length 1) for 2; then a half cosine of length pi outside the lower
  -- edge; and so on, with period 2 pi + 4.
  local function freeplay_sys()
    local m = wg.model.polynomial { M = wg.mat { { 1 } }, K = wg.mat { { 0 } }, Q = { wg.mat { { 0 } } } }
    return wg.system(m, { elements = { wg.nl.freeplay { dof = 1, delta = 0.5, K = 1 } } })
  end

  it("locates the freeplay gap edges of an oscillator", function()
    local sys = freeplay_sys()
    local _, _, nsw = sys:size()
    assert.equal(2, nsw)
    local tr = wg.ode.solve(sys, { x0 = { 1, 0 }, t = 20, method = "dop853", rtol = 1e-12, atol = 1e-14, events = true })
    local ev = tr:events()
    local P = 2 * pi + 4
    -- edge (index 1: u - delta, index 2: u + delta), direction, state
    local cycle = {
      { pi / 2, 1, -1, 0.5, -0.5 }, { pi / 2 + 2, 2, -1, -0.5, -0.5 },
      { 3 * pi / 2 + 2, 2, 1, -0.5, 0.5 }, { 3 * pi / 2 + 4, 1, 1, 0.5, 0.5 },
    }
    assert.equal(8, #ev)
    assert.equal(8, tr:stats().events)
    for i, e in ipairs(ev) do
      local c = cycle[(i - 1) % 4 + 1]
      local tex = c[1] + P * ((i - 1) // 4)
      assert.equal("switch", e.kind)
      assert.near(tex, e.t, 1e-9)
      assert.equal(c[2], e.index)
      assert.equal(c[3], e.dir)
      assert.near(c[4], e.x(1), 1e-9)
      assert.near(c[5], e.x(2), 1e-9)
    end
    -- the end state: t = 20 lies in the flight across the gap after 3 pi / 2 + 4 + P
    local t, x = tr:last()
    assert.equal(20, t)
    local ts = 3 * pi / 2 + 4 + P   -- at the upper edge going up, then x = 1/2 + sin(t - ts)/2
    assert.near(0.5 + 0.5 * math.sin(t - ts), x(1), 1e-8)
  end)

  it("locates the breakpoint of a bilinear spring, and records event points on request", function()
    -- slopes 1 below 0 and 4 above: from x = 1/4 at rest, x = cos(2t)/4 to t = pi/4 (x' = -1/2),
    -- then -sin(t - pi/4)/2 for a time pi, then sin(2 (t - 5 pi/4))/4 for pi/2, ...
    local m = wg.model.polynomial { M = wg.mat { { 1 } }, K = wg.mat { { 0 } }, Q = { wg.mat { { 0 } } } }
    local sys = wg.system(m, { elements = { wg.nl.pwl { dof = 1, breakpoints = { 0 }, slopes = { 1, 4 }, f1 = 0 } } })
    local tr = wg.ode.solve(sys, { x0 = { 0.25, 0 }, t = 10, rtol = 1e-12, atol = 1e-14, dt = 1, record_events = true })
    local ex = { pi / 4, 5 * pi / 4, 7 * pi / 4, 11 * pi / 4 }
    local ev = tr:events()
    assert.equal(4, #ev)
    for i, e in ipairs(ev) do
      assert.near(ex[i], e.t, 1e-9)
      assert.equal(i % 2 == 1 and -1 or 1, e.dir)
      assert.equal(1, e.index)
      assert.near(0, e.x(1), 1e-12)
      assert.near(i % 2 == 1 and -0.5 or 0.5, e.x(2), 1e-9)
    end
    -- output: the 11 grid times and the 4 event times, in order
    assert.equal(15, #tr)
    local T = tr:times()
    local seen = 0
    for k = 1, #tr do
      if k > 1 then assert.is_true(T(k, 1) > T(k - 1, 1)) end
      for _, te in ipairs(ex) do if math.abs(T(k, 1) - te) < 1e-9 then seen = seen + 1 end end
    end
    assert.equal(4, seen)
  end)

  it("records Poincare crossings spaced by the exact period", function()
    local sys = oscillator(0)
    -- x = A e^(-z w t) cos(wd t - phi), phi = atan(z w / wd): x rises through 0 at
    -- wd t - phi = 3 pi / 2 + 2 k pi
    local phi = math.atan(Z * W / WD)
    local tr = wg.ode.solve(sys, { x0 = { 1, 0 }, t = 20, method = "dop853", rtol = 1e-12, atol = 1e-14,
                                   poincare = { state = "x", value = 0, dir = 1 } })
    local ev = tr:events()
    assert.is_true(#ev >= 5)
    for k, e in ipairs(ev) do
      assert.equal("poincare", e.kind)
      assert.equal(1, e.dir)
      assert.near((phi + 1.5 * pi + 2 * pi * (k - 1)) / WD, e.t, 1e-9)
      assert.near(0, e.x(1), 1e-10)
      assert.is_true(e.x(2) > 0)
      if k > 1 then assert.near(2 * pi / WD, e.t - ev[k - 1].t, 1e-9) end
    end
    -- downward crossings only, of a nonzero level, both directions
    local tr2 = wg.ode.solve(sys, { x0 = { 1, 0 }, t = 20, method = "dop853", rtol = 1e-12, atol = 1e-14,
                                    poincare = { state = 1, value = 0, dir = -1 } })
    for k, e in ipairs(tr2:events()) do
      assert.near((phi + 0.5 * pi + 2 * pi * (k - 1)) / WD, e.t, 1e-9)
      assert.equal(-1, e.dir)
    end
    local und = wg.system { nx = 2, names = { "x", "v" }, f = function(_, x) return { x[2], -x[1] } end }
    local tr3 = wg.ode.solve(und, { x0 = { 1, 0 }, t = 13, method = "dop853", rtol = 1e-12, atol = 1e-14,
                                    poincare = { state = "x", value = 0.5, dir = 0 } })
    local ex = { pi / 3, 5 * pi / 3, 7 * pi / 3, 11 * pi / 3 }
    local ev3 = tr3:events()
    assert.equal(4, #ev3)
    for k, e in ipairs(ev3) do
      assert.near(ex[k], e.t, 1e-9)
      assert.equal(k % 2 == 1 and -1 or 1, e.dir)
      assert.near(0.5, e.x(1), 1e-10)
    end
    assert.truthy(errmsg(wg.ode.solve, und, { x0 = { 1, 0 }, t = 1, poincare = { state = "y" } }):find("no state named 'y'", 1, true))
    assert.truthy(errmsg(wg.ode.solve, und, { x0 = { 1, 0 }, t = 1, poincare = { state = 1, dir = 2 } }):find("dir", 1, true))
  end)
end)

describe("wagner.Trajectory", function()
  local sys = wg.system { nx = 2, names = { "x", "v" }, f = function(_, x) return { x[2], -x[1] } end }
  local function tr_cos()
    return wg.ode.solve(sys, { x0 = { 1, 0 }, t = 2, dt = 0.25, rtol = 1e-11, atol = 1e-13 })
  end

  it("gives sizes, times, states and points", function()
    local tr = tr_cos()
    local n, nx = tr:size()
    assert.equal(9, n)
    assert.equal(2, nx)
    assert.equal(9, #tr)
    local T, X = tr:times(), tr:states()
    assert.same({ 9, 1 }, { T:size() })
    assert.same({ 9, 2 }, { X:size() })
    local xs, vs, x1 = tr:get("x"), tr:get("v"), tr:get(1)
    for k = 1, 9 do
      local t = (k - 1) * 0.25
      assert.equal(t, T(k, 1))
      assert.near(math.cos(t), X(k, 1), 1e-9)
      assert.near(-math.sin(t), X(k, 2), 1e-9)
      assert.equal(X(k, 1), xs(k, 1))
      assert.equal(X(k, 2), vs(k, 1))
      assert.equal(X(k, 1), x1(k, 1))
    end
    local t1, p1 = tr:at(1)
    assert.equal(0, t1)
    assert.same({ 1, 0 }, { p1(1), p1(2) })
    local tl, pl = tr:last()
    local tm, pm = tr:at(-1)
    assert.equal(2, tl)
    assert.equal(tl, tm)
    assert.equal(pl(1), pm(1))
    local t2, p2 = tr:at(-2)
    assert.equal(1.75, t2)
    assert.near(math.cos(1.75), p2(1), 1e-9)
    assert.same({ "x", "v" }, tr:names())
    assert.same({ "ok" }, { (tr:status()) })
    assert.truthy(tostring(tr):find("9 points of 2 states", 1, true))
  end)

  it("writes CSV that reads back to the same numbers", function()
    local tr = tr_cos()
    local text = tr:csv()
    local lines = {}
    for l in text:gmatch("[^\n]+") do lines[#lines + 1] = l end
    assert.equal("t,x,v", lines[1])
    assert.equal(10, #lines)
    local T, X = tr:times(), tr:states()
    for k = 2, #lines do
      local f = {}
      for v in lines[k]:gmatch("[^,]+") do f[#f + 1] = tonumber(v) end
      assert.equal(3, #f)
      assert.equal(T(k - 1, 1), f[1])
      assert.equal(X(k - 1, 1), f[2])
      assert.equal(X(k - 1, 2), f[3])
    end
    local path = os.tmpname()
    assert.is_true(tr:csv(path, { every = 3 }))
    local fh = assert(io.open(path))
    local got = {}
    for l in fh:lines() do got[#got + 1] = l end
    fh:close()
    os.remove(path)
    assert.same({ lines[1], lines[2], lines[5], lines[8] }, got)
    assert.truthy(errmsg(tr.csv, tr, path, { every = 0 }):find("every", 1, true))
  end)

  it("keeps what was computed when a partial run stops at max_steps", function()
    local tr = wg.ode.solve(sys, { x0 = { 1, 0 }, t = 10, method = "dopri5", max_steps = 5, partial = true })
    local word, reason = tr:status()
    assert.equal("failed", word)
    assert.truthy(reason:find("max_steps", 1, true), reason)
    assert.equal(6, #tr)
    local t, x = tr:last()
    assert.is_true(t > 0 and t < 10)
    assert.near(math.cos(t), x(1), 1e-5)
    assert.truthy(errmsg(wg.ode.solve, sys, { x0 = { 1, 0 }, t = 10, max_steps = 5 }):find("max_steps = 5", 1, true))
  end)

  it("rejects bad arguments with helpful messages", function()
    local tr = tr_cos()
    local e = errmsg(tr.get, tr, "bogus")
    assert.truthy(e:find("no state named 'bogus'", 1, true), e)
    assert.truthy(e:find("states: x, v", 1, true), e)
    assert.truthy(errmsg(tr.get, tr, 3):find("1..2", 1, true))
    assert.truthy(errmsg(tr.at, tr, 0):find("1..9", 1, true))
    assert.truthy(errmsg(tr.at, tr, 10):find("1..9", 1, true))
    e = errmsg(wg.ode.solve, sys, { x0 = { 1, 0 }, t = 1, method = "euler" })
    assert.truthy(e:find("unknown method 'euler'", 1, true), e)
    assert.truthy(e:find(table.concat(wg.ode.methods(), ", "), 1, true), e)
    for _, t in ipairs { { 2, 1 }, { 2, 2 }, -1 } do
      assert.truthy(errmsg(wg.ode.solve, sys, { x0 = { 1, 0 }, t = t }):find("t0 < t1", 1, true))
    end
    assert.truthy(errmsg(wg.ode.solve, sys, { t = 1 }):find("'x0'", 1, true))
    e = errmsg(wg.ode.solve, sys, { x0 = { q = 1 }, t = 1 })
    assert.truthy(e:find("no state named 'q'", 1, true) and e:find("x, v", 1, true), e)
    assert.truthy(errmsg(wg.ode.solve, sys, { x0 = { 1, 0 }, t = 1, bogus = 1 }):find("unknown option 'bogus'", 1, true))
    assert.truthy(errmsg(wg.ode.solve, sys, { x0 = { 1, 0 }, t = 1, method = "rk4" }):find("h must be > 0", 1, true))
    assert.truthy(errmsg(wg.ode.solve, sys, { x0 = { 1, 0 }, t = 1, tout = { 0.5, 0.2 } }):find("tout must increase", 1, true))
    assert.truthy(errmsg(wg.ode.solve, sys, { x0 = { 1, 0 }, t = 1, tout = { 0.5 }, dt = 0.1 }):find("not both", 1, true))
    assert.truthy(errmsg(wg.ode.solve, sys, { x0 = { 1, 0 }, t = 1, dt = -0.1 }):find("'dt'", 1, true))
  end)
end)

describe("LCO and spectrum analysis", function()
  -- van der Pol, mu = 1: period 6.663286859323130, max x on the limit cycle 2.0086198608748
  -- (e.g. Strogatz, Nonlinear Dynamics and Chaos, Sec. 7.5; high-precision values)
  local vdp = wg.system { nx = 2, names = { "x", "y" }, params = { mu = 1 },
    f = function(_, s, p) return { s[2], p.mu * (1 - s[1] * s[1]) * s[2] - s[1] } end }

  it("finds the van der Pol limit cycle", function()
    local tr = wg.ode.solve(vdp, { x0 = { 2, 0 }, t = 200, method = "dop853", rtol = 1e-11, atol = 1e-12, dt = 0.01,
                                   poincare = { state = "x", value = 0, dir = 1 } })
    local r = tr:lco()
    assert.equal("lco", r.kind)
    assert.near(6.663286859323130, r.period, 1e-5)
    assert.near(1 / r.period, r.freq, 1e-12)
    assert.near(2 * pi / r.period, r.omega, 1e-12)
    assert.near(2.0086198608748, r.max.x, 1e-4)
    assert.near(-2.0086198608748, r.min.x, 1e-4)
    assert.near(2.0086198608748, r.amp.x, 1e-4)
    assert.equal(r.amp.x, r.amp[1])
    assert.near(0, r.mean.x, 1e-3)
    -- the period from the Poincare events, and with the reference state given
    local rp = tr:lco { poincare = true, state = "x", t_skip = 50 }
    assert.equal("lco", rp.kind)
    assert.equal(1, rp.state)
    assert.near(6.663286859323130, rp.period, 1e-6)
    assert.truthy(errmsg(tr.lco, tr, { bogus = 1 }):find("bogus", 1, true))
  end)

  it("tells decaying and growing oscillations", function()
    local function lin(zeta)
      return wg.system { nx = 2, f = function(_, x) return { x[2], -2 * zeta * x[2] - x[1] } end }
    end
    local d = wg.ode.solve(lin(0.05), { x0 = { 1, 0 }, t = 200, dt = 0.05, rtol = 1e-10 }):lco()
    assert.equal("decayed", d.kind)
    local g = wg.ode.solve(lin(-0.01), { x0 = { 1, 0 }, t = 200, dt = 0.05, rtol = 1e-10 }):lco()
    assert.equal("growing", g.kind)
  end)

  it("puts the spectrum peak of a linear oscillator at omega / (2 pi)", function()
    local w = 3
    local osc = wg.system { nx = 2, f = function(_, x) return { x[2], -w * w * x[1] } end }
    local tr = wg.ode.solve(osc, { x0 = { 1, 0 }, t = 200, method = "dop853", rtol = 1e-10, atol = 1e-12, dt = 0.01 })
    local s = tr:spectrum(1)
    -- the peak is refined by a parabola through the log-amplitudes of three Hann-windowed bins,
    -- whose bias for a pure tone is at most 0.016 bins (0 at and half-way between bins), and
    -- whose amplitude correction leaves at most +0.7 % (both measured over a sweep of the
    -- tone across a bin)
    assert.near(0.01, s.dt, 1e-12)
    assert.near(1 / 200, s.df, 1e-4)
    assert.near(w / (2 * pi), s.freq_peak, 0.02 * s.df)
    assert.near(1, s.amp_peak, 0.01)
    assert.equal((s.freq:size()), (s.amp:size()))
    local s2 = tr:spectrum(1, { t_skip = 100 })
    assert.near(1 / 100, s2.df, 1e-4)
    assert.near(w / (2 * pi), s2.freq_peak, 0.02 * s2.df)
    assert.near(1, s2.amp_peak, 0.01)
  end)

  it("analyses plain data", function()
    local T, Y = {}, {}
    for k = 1, 4000 do
      T[k] = (k - 1) * 0.05
      Y[k] = 2 * math.sin(2 * pi * 1.25 * T[k]) + 0.3
    end
    -- 1.25 Hz is a bin of the 4000-point record (df = 1 / 200 Hz): the peak is exact
    local s = wg.signal.spectrum(T, Y, {})
    assert.near(1.25, s.freq_peak, 1e-9)
    assert.near(2, s.amp_peak, 1e-6)
    local n = 4001
    local Tl, X = {}, wg.zeros(n, 2)
    for k = 1, n do
      Tl[k] = (k - 1) * 0.05
      X:set(k, 1, math.sin(Tl[k]))
      X:set(k, 2, 3 * math.cos(Tl[k]) + 1)
    end
    local r = wg.signal.lco(Tl, X)
    assert.equal("lco", r.kind)
    assert.near(2 * pi, r.period, 1e-6)
    assert.equal(2, r.state)
    assert.near(1, r.amp[1], 1e-6)
    assert.near(3, r.amp[2], 1e-6)
    assert.near(1, r.mean[2], 1e-3)
    assert.near(4, r.max[2], 1e-6)
  end)

  it("wagner.signal.spectrum(t, y) without options", function()
    local T, Y = {}, {}
    for k = 1, 400 do T[k] = (k - 1) * 0.05; Y[k] = math.sin(2 * pi * 1.25 * T[k]) end
    assert.near(1.25, wg.signal.spectrum(T, Y).freq_peak, 1e-9)
  end)

  it("wagner.signal.lco honours its options", function()
    local T, X = {}, wg.zeros(2001, 2)
    for k = 1, 2001 do
      T[k] = (k - 1) * 0.05
      X:set(k, 1, math.sin(T[k]))
      X:set(k, 2, 3 * math.cos(T[k]))
    end
    assert.equal(1, wg.signal.lco(T, X, { state = 1 }).state)
    assert.is_false(pcall(wg.signal.lco, T, X, { bogus = 1 }))
  end)
end)

describe("wagner.ode.dde", function()
  -- x'(t) = -x(t - 1), x = 1 for t <= 0: by the method of steps
  local function exact_dde(t)
    if t <= 1 then return 1 - t end
    if t <= 2 then return 1 - t + (t - 1) ^ 2 / 2 end
    return 1 - t + (t - 1) ^ 2 / 2 - (t - 2) ^ 3 / 6
  end

  it("solves x' = -x(t - 1) by the method of steps", function()
    local calls = 0
    local tr = wg.ode.dde { nx = 1, delays = { 1 }, history = 1, t = { 0, 3 }, dt = 0.125,
      rtol = 1e-10, atol = 1e-12, names = { "x" },
      f = function(_, _, xd) calls = calls + 1; return { -xd[1][1] } end }
    assert.equal(25, #tr)
    assert.same({ "x" }, tr:names())
    local T = tr:times()
    for k = 1, 25 do
      local t, x = tr:at(k)
      assert.equal((k - 1) * 0.125, T(k, 1))
      assert.near(exact_dde(t), x(1), 1e-10)
    end
    assert.equal(calls, tr:stats().fevals)
    -- history as a function, output at tout
    local tr2 = wg.ode.dde { nx = 1, delays = { 1 }, history = function() return { 1 } end, t = { 0, 3 },
      tout = { 0.5, 1.5, 2.5, 3 }, rtol = 1e-10, atol = 1e-12,
      f = function(_, _, xd) return { -xd[1][1] } end }
    assert.equal(4, #tr2)
    for k, t in ipairs { 0.5, 1.5, 2.5, 3 } do
      local tk, x = tr2:at(k)
      assert.equal(t, tk)
      assert.near(exact_dde(t), x(1), 1e-10)
    end
  end)

  it("re-raises a Lua error in f and rejects bad delays", function()
    local function opts(extra)
      local o = { nx = 1, delays = { 1 }, history = 1, t = { 0, 3 }, f = function(_, _, xd) return { -xd[1][1] } end }
      for k, v in pairs(extra) do o[k] = v end
      return o
    end
    assert.truthy(errmsg(wg.ode.dde, opts { f = function() error("boom in dde") end }):find("boom in dde", 1, true))
    local obj = {}
    local ok, e = pcall(wg.ode.dde, opts { f = function() error(obj) end })
    assert.is_false(ok)
    assert.equal(obj, e)
    assert.truthy(errmsg(wg.ode.dde, opts { delays = { 0 } }):find("delays[1] must be > 0", 1, true))
    assert.truthy(errmsg(wg.ode.dde, opts { delays = { 1, -2 } }):find("delays[2] must be > 0", 1, true))
    assert.truthy(errmsg(wg.ode.dde, opts { delays = {} }):find("at least one delay", 1, true))
    assert.is_false(pcall(wg.ode.dde, opts { delays = { 0 / 0 } }))
    assert.truthy(errmsg(wg.ode.dde, opts { f = 1 }):find("'f'", 1, true))
    assert.truthy(errmsg(wg.ode.dde, opts { t = { 3, 0 } }):find("t0 < t1", 1, true))
    assert.truthy(errmsg(wg.ode.dde, opts { f = function() return { 1, 2 } end }):find("1 numbers", 1, true))
  end)
end)

describe("wagner.sim.sweep", function()
  -- the normal form of a supercritical Hopf bifurcation: r' = mu r - r^3, theta' = 1, so an
  -- LCO of radius sqrt(mu) and period 2 pi for mu > 0, decay for mu < 0
  local function hopf(fail_above)
    return wg.system { nx = 2, names = { "x", "y" }, params = { mu = 0.05 },
      f = function(_, s, p)
        if fail_above and p.mu > fail_above then error("mu too large") end
        local x, y = s[1], s[2]
        local r2 = x * x + y * y
        return { p.mu * x - y - x * r2, x + p.mu * y - y * r2 }
      end }
  end
  local values = { 0.3, -0.2, 0.1, -0.1, 0.2 }   -- the sweep sorts them

  it("traces the Hopf branch up and down", function()
    local sys = hopf()
    local path = os.tmpname()
    local d = wg.sim.sweep(sys, { param = "mu", values = values, x0 = { x = 0.1 }, t = 150, direction = "both",
                                  rtol = 1e-9, atol = 1e-12, csv = path, progress = false })
    assert.equal(0.05, sys:get("mu"))   -- restored
    assert.equal(10, #d.rows)
    assert.same({ -0.2, -0.1, 0.1, 0.2, 0.3 }, d:column("value", "up"))
    assert.same({ 0.3, 0.2, 0.1, -0.1, -0.2 }, d:column("value", "down"))
    local up, down = d:pass("up"), d:pass("down")
    assert.equal(5, #up)
    assert.equal(5, #down)
    for _, r in ipairs(d.rows) do
      if r.value > 0 then
        assert.equal("lco", r.kind)
        assert.near(math.sqrt(r.value), r.amp.x, 1e-6)
        assert.near(math.sqrt(r.value), r.amp.y, 1e-6)
        assert.near(math.sqrt(r.value), r.max.x, 1e-6)
        assert.near(2 * pi, r.period, 1e-6)
      else
        assert.equal("decayed", r.kind)
        assert.is_true(r.amp.x < 1e-3)
      end
    end
    local ax = d:column("x", "up")
    assert.near(math.sqrt(0.2), ax[4], 1e-6)
    assert.same({ "decayed", "decayed", "lco", "lco", "lco" }, d:column("kind", "up"))
    local text = d:csv()
    assert.equal("param,value,direction,kind,period,freq,x_amp,x_max,x_min,y_amp,y_max,y_min",
                 text:match("^([^\n]*)\n"))
    local nl = select(2, text:gsub("\n", ""))
    assert.equal(11, nl)
    -- the incrementally written file holds the same rows
    local fh = assert(io.open(path))
    local ftext = fh:read("a")
    fh:close()
    os.remove(path)
    assert.equal(text, ftext)
    assert.truthy(tostring(d):find("10 points", 1, true))
    local j = d:json()
    assert.equal("mu", j.param)
    assert.equal(10, #j.rows)
  end)

  it("keeps the rows written before a failure", function()
    local sys = hopf(0.15)
    local path = os.tmpname()
    local e = errmsg(wg.sim.sweep, sys, { param = "mu", values = values, x0 = { x = 0.1 }, t = 60, csv = path,
                                          progress = false })
    assert.truthy(e:find("mu too large", 1, true), e)
    assert.equal(0.05, sys:get("mu"))
    local rows = {}
    for l in io.lines(path) do rows[#rows + 1] = l end
    os.remove(path)
    assert.equal(4, #rows)   -- header, mu = -0.2, -0.1, 0.1
    assert.truthy(rows[4]:find("^mu,0%.1"))
  end)

  it("rejects unknown options and parameters", function()
    local sys = hopf()
    local e = errmsg(wg.sim.sweep, sys, { param = "mu", values = { 1 }, x0 = { x = 0.1 }, t = 10, bogus = 1 })
    assert.truthy(e:find("unknown option 'bogus'", 1, true), e)
    e = errmsg(wg.sim.sweep, sys, { param = "nu", values = { 1 }, x0 = { x = 0.1 }, t = 10 })
    assert.truthy(e:find("no parameter 'nu'", 1, true) and e:find("parameters: mu", 1, true), e)
    e = errmsg(wg.sim.sweep, sys, { param = "mu", values = { 1 }, x0 = { x = 0.1 }, t = 10, direction = "sideways" })
    assert.truthy(e:find("direction", 1, true), e)
    assert.truthy(errmsg(wg.sim.sweep, sys, { param = "mu", values = { 1 }, t = 10 }):find("'x0'", 1, true))
  end)
end)

describe("Trajectory files (save / load, to_table / from_table)", function()
  local function osc()
    return wg.system { nx = 2, names = { "x", "v" }, f = function(_, x) return { x[2], -x[1] - 0.1 * x[2] } end }
  end
  local function tmp() return os.tmpname() end
  local function readall(p) local f = assert(io.open(p, "rb")); local s = f:read("a"); f:close(); return s end
  local function writeall(p, s) local f = assert(io.open(p, "wb")); f:write(s); f:close() end

  -- every number bit for bit: string.pack("<d") of both sides compared
  local function same_bits(a, b)
    if type(a) == "number" and type(b) == "number" then return string.pack("<d", a) == string.pack("<d", b) end
    if type(a) ~= "table" or type(b) ~= "table" then return a == b end
    for k, v in pairs(a) do if not same_bits(v, b[k]) then return false end end
    for k in pairs(b) do if a[k] == nil then return false end end
    return true
  end

  it("a saved and loaded trajectory equals the original bit for bit, events and names included", function()
    local tr = wg.ode.solve(osc(), { x0 = { 1, 0 }, t = 20, poincare = { state = "x", value = 0, dir = 1 } })
    assert.is_true(#tr:events() >= 2)
    local p = tmp()
    assert.is_true(tr:save(p))
    local back = wg.ode.load(p)
    os.remove(p)
    local a, b = tr:to_table(), back:to_table()
    assert.is_true(same_bits(a, b))
    assert.equal(#tr, #back)
    assert.equal(0, tr:states():maxdiff(back:states()))
    assert.same({ "x", "v" }, back:names())
    assert.equal(tr:status(), back:status())
    -- the table form builds the same trajectory directly, and the LCO analysis sees the same data
    local c = wg.ode.from_table(a)
    assert.is_true(same_bits(a, c:to_table()))
    local la, lb = tr:lco(), back:lco()
    assert.equal(la.kind, lb.kind)
    assert.is_true(same_bits(la.period, lb.period) and same_bits(la.amp[1], lb.amp[1]))
  end)

  it("refuses a truncated or corrupted file with a clear message", function()
    local tr = wg.ode.solve(osc(), { x0 = { 1, 0 }, t = 5, dt = 0.25 })
    local p = tmp()
    tr:save(p)
    local text = readall(p)
    writeall(p, text:sub(1, #text // 2))
    local ok, err = pcall(wg.ode.load, p)
    assert.is_false(ok)
    assert.truthy(err:find("wagner.ode.load: '" .. p .. "' is not a complete trajectory file", 1, true), err)
    -- one digit of one state changed: still valid JSON, refused by the checksum
    local i = text:find('"x":%[') + 5
    local j = text:find("[1-8]", i)
    writeall(p, text:sub(1, j - 1) .. string.char(text:byte(j) + 1) .. text:sub(j + 1))
    ok, err = pcall(wg.ode.load, p)
    assert.is_false(ok)
    assert.truthy(err:find("is corrupted: its checksum is", 1, true), err)
    writeall(p, '{"format":"wagner-rbf"}')
    ok, err = pcall(wg.ode.load, p)
    assert.truthy(err:find("is not a saved wagner trajectory", 1, true), err)
    os.remove(p)
  end)

  it("from_table checks its table and names the field", function()
    local t = wg.ode.solve(osc(), { x0 = { 1, 0 }, t = 1, dt = 0.5 }):to_table()
    t.x[#t.x] = nil
    local ok, err = pcall(wg.ode.from_table, t)
    assert.is_false(ok)
    assert.truthy(err:find("wagner.ode.from_table: x has 5 numbers, but 3 points of 2 states need 6", 1, true), err)
    ok, err = pcall(wg.ode.from_table, { format = "other" })
    assert.truthy(err:find("field 'format' must be \"wagner.Trajectory\"", 1, true), err)
    ok, err = pcall(wg.ode.from_table, { format = "wagner.Trajectory", version = 2, nx = 1, t = {}, x = {} })
    assert.truthy(err:find("field 'version' must be in [1, 1], got 2", 1, true), err)
  end)
end)

describe("released objects (wg_checkobj)", function()
  it("every method of a closed Trajectory or Ode refuses it, naming the method and the type", function()
    local sys = wg.system { nx = 1, f = function(_, x) return { -x[1] } end }
    local tr = wg.ode.solve(sys, { x0 = { 1 }, t = 1, dt = 0.5 })
    local ode = wg.ode.new(sys, {})
    tr:close()
    tr:close() -- twice is fine
    ode:close()
    for _, m in ipairs { "times", "states", "to_table", "lco", "status" } do
      local ok, err = pcall(tr[m], tr)
      assert.is_false(ok)
      assert.truthy(err:find("Trajectory:" .. m .. ": bad self: attempt to use a closed wagner.Trajectory", 1, true), err)
    end
    local p = os.tmpname()
    local ok, err = pcall(tr.save, tr, p)
    os.remove(p)
    assert.truthy(err:find("Trajectory:save: bad self: attempt to use a closed wagner.Trajectory", 1, true), err)
    ok, err = pcall(tr.csv, tr)
    assert.truthy(err:find("Trajectory:csv: bad self: attempt to use a closed wagner.Trajectory", 1, true), err)
    ok, err = pcall(ode.time, ode)
    assert.truthy(err:find("Ode:time: bad self: attempt to use a closed wagner.Ode", 1, true), err)
    ok, err = pcall(tr.times, ode)
    assert.truthy(err:find("Trajectory:times: bad self: wagner.Trajectory expected, got wagner.Ode", 1, true), err)
    assert.equal("wagner.Trajectory (closed)", tostring(tr))
  end)
end)
