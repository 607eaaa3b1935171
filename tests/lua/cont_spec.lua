-- wagner.cont from Lua on a Hopf normal form with closed-form answers:
--   x' = mu x - w y - x r^2,  y' = w x + mu y - y r^2,  w = 2:
-- the equilibrium 0 has eigenvalues mu +- i w (Hopf at mu = 0, omega = 2, l1 < 0), and for
-- mu > 0 the LCO has radius sqrt(mu), period pi and nontrivial multiplier exp(-2 mu pi).
local wg = require "wagner"

local nf = require("testutil").hopf_nf -- the system above (analytic Jacobian with nf(true))

describe("wagner.cont on a Hopf normal form", function()
  it("continues the fixed point of the Poincare map on y = 0 with the closed-form radius, return time and multiplier", function()
    local s = nf(false)
    s:set("mu", 0.1)
    local b = wg.cont.pmap(s, { param = "mu", x0 = { 0.3, 0 }, section = "y", pmax = 0.5, ds = 0.05,
                                dsmax = 0.1, progress = false })
    assert.is_true(#b >= 3)
    assert.equal("EP", b:point(-1).label)
    assert.is_true(math.abs(b:point(-1).p - 0.5) < 1e-14)
    for k = 1, #b do
      local p = b:point(k)
      -- the cycle r = sqrt(mu) crosses y = 0 upwards at x = sqrt(mu), every pi (w = 2); the
      -- map's multiplier is exp(-2 mu T) = exp(-2 pi mu), the trivial 1 beside it
      assert.is_true(math.abs(p.x(1) - math.sqrt(p.p)) < 1e-8, k)
      assert.is_true(math.abs(p.x(2)) < 1e-12, k)
      assert.is_true(math.abs(p.T - math.pi) < 1e-8, k)
      assert.is_true(math.abs(p.multipliers[2]:abs() - math.exp(-2 * math.pi * p.p)) < 1e-6, k)
      assert.equal(true, p.stable)
    end
    -- the settled names: p with the parameter's own name, iterations (iters: the old name)
    local p2 = b:point(2)
    assert.equal(p2.p, p2.mu)
    assert.is_true(math.type(p2.iterations) == "integer" and p2.iterations >= 1)
    assert.equal(p2.iterations, p2.iters)
    assert.equal(p2.iterations, b:column("iterations")[2])
    local ok, msg = pcall(wg.cont.pmap, s, { param = "mu", x0 = { 0.3, 0 }, section = "z" })
    assert.is_false(ok)
    assert.truthy(msg:find("wagner.cont.pmap", 1, true) and msg:find("'section'", 1, true), msg)
  end)

  it("finds the equilibrium, continues it and locates the Hopf point", function()
    local s = nf(true)
    local x, it = wg.cont.equilibrium(s, { 0.1, -0.2 })
    assert.is_true(math.abs(x(1)) < 1e-12 and math.abs(x(2)) < 1e-12)
    assert.is_true(it >= 1)
    local b = wg.cont.equilibria(s, { param = "mu", x0 = { 0, 0 }, pmax = 0.5, progress = false })
    local hb
    for _, sp in ipairs(b:special()) do if sp.label == "HB" then hb = sp end end
    assert.truthy(hb)
    assert.is_true(math.abs(hb.p) < 1e-8)
    assert.equal(true, b:point(1).stable)
    assert.equal(false, b:point(-1).stable)
    local h = wg.cont.hopf(s, { param = "mu", near = -0.1 })
    assert.is_true(math.abs(h.p) < 1e-10)
    assert.is_true(math.abs(h.omega - 2) < 1e-10)
    assert.is_true(math.abs(h.period - math.pi) < 1e-10)
    assert.is_true(h.l1 < 0)
  end)

  it("follows the LCO branch from the Hopf point with the closed-form radius, period and multipliers", function()
    local s = nf(true)
    local h = wg.cont.hopf(s, { param = "mu", near = -0.1 })
    local b = wg.cont.lco(s, h, { pmax = 1, uz = { 0.25 }, progress = false })
    assert.equal("HB", b:point(1).label)
    assert.equal("EP", b:point(-1).label)
    for k = 2, #b do
      local p = b:point(k)
      -- r^2 = mu (absolute 1e-11 next to the Hopf point, where p is set by the Newton tolerance)
      assert.is_true(math.abs(p.amp.x ^ 2 - p.p) < 1e-6 * p.p + 1e-11, k)
      assert.is_true(math.abs(p.T - math.pi) < 1e-8)
      assert.equal(true, p.stable)
      local m = p.multipliers
      local nontriv = math.abs(m[1]:abs() - 1) < math.abs(m[2]:abs() - 1) and m[2] or m[1]
      assert.is_true(math.abs(nontriv:abs() - math.exp(-2 * p.p * math.pi)) < 1e-6)
    end
    local uz = b:special()[2]
    assert.equal("UZ", uz.label)
    assert.is_true(math.abs(uz.p - 0.25) < 1e-9)
    assert.is_true(math.abs(uz.max.x - 0.5) < 1e-6)
    -- columns and the summary
    assert.equal(#b, #b:column("x"))
    assert.equal(#b, #b:column("mu"))
    assert.truthy(b:summary():find("amp x", 1, true))
  end)

  it("steps the LCO branch in a Lua loop: the one-call form's points bit for bit, a break keeps what was done", function()
    local opts = { pmax = 1, uz = { 0.25 }, progress = false }
    local function fresh()
      local s = nf(true)
      return s, wg.cont.hopf(s, { param = "mu", near = -0.1 })
    end
    local s, h = fresh()
    local ref = wg.cont.lco(s, h, opts)
    s, h = fresh()
    local it = wg.cont.steps(s, h, opts)
    assert.equal(2, #it.branch) -- the start: the Hopf point and the first cycle
    local seen, n = {}, #it.branch
    for step in it do
      assert.equal(#seen + 1, step.index)
      assert.equal(n + 1, step.first)
      assert.is_true(step.last >= step.first)
      assert.equal(step.last - step.first + 1, #step.points)
      assert.equal(it.branch, step.branch)
      assert.equal(step.points[#step.points].p, step.p)
      n = step.last
      seen[#seen + 1] = step
    end
    local b = it.branch
    assert.equal(#ref, #b)
    assert.equal(ref:info().steps, #seen)
    assert.equal(ref:info().reason, b:info().reason)
    for k = 1, #ref do
      local p, q = ref:point(k), b:point(k)
      assert.equal(p.label, q.label)
      assert.is_true(p.p == q.p and p.T == q.T, k) -- bit for bit
      for i = 1, 2 do assert.is_true(p.x[i] == q.x[i], k) end
      -- and the closed form: radius sqrt(mu), period pi
      if k > 1 then
        assert.is_true(math.abs(q.amp.x ^ 2 - q.p) < 1e-6 * q.p + 1e-11, k)
        assert.is_true(math.abs(q.T - math.pi) < 1e-8, k)
      end
    end
    local uz
    for _, st in ipairs(seen) do
      for _, pt in ipairs(st.points) do if pt.label == "UZ" then uz = pt end end
    end
    assert.truthy(uz) -- special points come with the step that passed them
    assert.is_true(math.abs(uz.p - 0.25) < 1e-9)
    assert.is_true(it:done())
    assert.is_nil(it()) -- an ended loop stays ended
    -- a break after 3 steps keeps the start and 3 steps' points
    s, h = fresh()
    local it3 = wg.cont.steps(s, h, opts)
    local last
    for step in it3 do
      last = step
      if step.index == 3 then break end
    end
    local b3 = it3.branch
    assert.equal(3, last.index)
    assert.equal(last.last, #b3)
    assert.equal(3, b3:info().steps)
    assert.is_false(it3:done())
    for k = 1, #b3 do
      local p, q = ref:point(k), b3:point(k)
      assert.is_true(p.p == q.p and p.T == q.T and p.x[1] == q.x[1] and p.x[2] == q.x[2], k)
      if k > 1 then assert.is_true(math.abs(q.amp.x - math.sqrt(q.p)) < 1e-6, k) end
    end
    it3:close()
    assert.equal(#b3, #it3.branch) -- the branch outlives its stepper
    -- the start and options are checked as by wagner.cont.lco
    local ok, msg = pcall(wg.cont.steps, s, h, { pmax = 1, ds = -1 })
    assert.is_false(ok)
    assert.truthy(msg:find("wagner.cont.steps", 1, true), msg)
  end)

  it("starts from an orbit and from a trajectory, with a Lua system without Jacobian too", function()
    local s = nf(false)
    s:set("mu", 0.36)
    local b = wg.cont.lco(s, { x0 = { 0.5, 0.1 }, T = 3 }, { param = "mu", pmax = 0.5, progress = false })
    assert.is_true(math.abs(b:point(1).amp.x - 0.6) < 1e-6)
    s:set("mu", 0.36)
    local tr = wg.ode.solve(s, { x0 = { 0.1, 0 }, t = 60, dt = 0.01, method = "dop853", rtol = 1e-10, progress = false })
    local c = wg.cont.lco(s, tr, { param = "mu", pmax = 0.4, progress = false })
    assert.is_true(math.abs(c:point(1).T - math.pi) < 1e-8)
  end)

  it("INC follows the same branch to first order in 1/m", function()
    local s = nf(true)
    local r = math.sqrt(0.2)
    local e = {}
    for i, m in ipairs { 100, 200 } do
      s:set("mu", 0.2) -- a continuation leaves the system at its last parameter value
      local b = wg.cont.inc(s, { x0 = { r, 0 }, T = math.pi }, { param = "mu", pmax = 0.4, ds = 1e-3, natural = true, m = m, progress = false })
      local last = b:point(-1)
      e[i] = math.abs(last.amp.x / math.sqrt(last.p) - 1)
    end
    assert.is_true(e[1] / e[2] > 1.6 and e[1] / e[2] < 2.5, e[1] / e[2])
  end)

  it("warns when multipliers are too inaccurate to trust stability", function()
    local exe = os.getenv("WG_EXE")
    if not exe then return end -- the warning goes to stderr: checked through the executable
    local code = "local wg = require 'wagner' " ..
      "local s = wg.system{nx = 2, params = {mu = 0.1}, f = function(t, x, p) local r2 = x[1]^2 + x[2]^2 " ..
      "return {p.mu*x[1] - 2*x[2] - x[1]*r2, 2*x[1] + p.mu*x[2] - x[2]*r2} end} " ..
      "wg.cont.lco(s, {x0 = {math.sqrt(0.1), 0}, T = math.pi}, {param = 'mu', pmax = 0.3, mu_err_max = 1e-15, progress = false})"
    local p = assert(io.popen(string.format("'%s' -e \"%s\" 2>&1", exe, code)))
    local out = p:read("a")
    p:close()
    assert.truthy(out:find("multipliers too inaccurate to decide stability", 1, true), out)
  end)

  -- the caller's segment starts: r' = k r (mu + r^2 - r^4), theta' = 1 with k = 40 at mu = -0.1
  -- has the unstable inner cycle r^2 = (1 - sqrt(1 + 4 mu)) / 2, T = 2 pi, multiplier
  -- exp(2 pi k g'(r)) ~ 1e19 (g' = 2 r^2 (1 - 2 r^2)): integrating any start state over the
  -- period leaves it, so the segment starts must come from the caller
  it("multiple shooting from the caller's segment starts reaches a strongly unstable cycle", function()
    local s = wg.system {
      nx = 2, params = { mu = -0.1, k = 40 }, names = { "x", "y" },
      f = function(_, x, p)
        local r2 = x[1] ^ 2 + x[2] ^ 2
        local g = p.k * (p.mu + r2 - r2 * r2)
        return { g * x[1] - x[2], x[1] + g * x[2] }
      end,
      jac = function(_, x, p)
        local a, b = x[1], x[2]
        local r2 = a * a + b * b
        local g, gr = p.k * (p.mu + r2 - r2 * r2), p.k * (1 - 2 * r2)
        return { { g + 2 * a * a * gr, -1 + 2 * a * b * gr }, { 1 + 2 * a * b * gr, g + 2 * b * b * gr } }
      end,
    }
    local r2 = (1 - math.sqrt(0.6)) / 2
    local R, m = math.sqrt(r2), 16
    local rows = {}
    for j = 1, m do
      local th = 2 * math.pi * (j - 1) / m
      rows[j] = { R * 1.001 * math.cos(th), R * 1.001 * math.sin(th) }
    end
    local segs = wg.mat(rows)
    local T0 = 2 * math.pi * 1.001
    -- by integration of x0 (one or 16 segments) the corrector does not find the cycle
    for _, n in ipairs { 1, m } do
      s:set("mu", -0.1)
      local ok = pcall(wg.cont.lco, s, { x0 = { R, 0 }, T = 2 * math.pi },
        { param = "mu", segments = n, max_steps = 1, max_iter = 20, progress = false })
      assert.is_false(ok, n)
    end
    -- from the given starts: the analytic cycles along the branch (segments = the rows)
    s:set("mu", -0.1)
    local b = wg.cont.lco(s, { T = T0, segments = segs },
      { param = "mu", pmin = -0.15, pmax = -0.05, dsmax = 0.1, max_iter = 20, progress = false, warn = false })
    assert.is_true(#b >= 3)
    local p1 = b:point(1)
    assert.is_true(math.abs(p1.p + 0.1) < 1e-12)
    assert.is_true(math.abs(p1.T - 2 * math.pi) < 1e-9, p1.T)
    assert.is_true(math.abs(p1.amp.x - R) < 1e-10, p1.amp.x - R)
    for k = 1, #b do
      local p = b:point(k)
      local w = (1 - math.sqrt(1 + 4 * p.p)) / 2
      assert.is_true(math.abs(p.amp.x ^ 2 - w) < 1e-9, k)
      assert.is_true(math.abs(p.T - 2 * math.pi) < 1e-8, k)
    end
    assert.is_true(math.abs(b:point(-1).p + 0.05) < 1e-9)
    -- a list of states works too, with x0 (= the first row) and a matching segments option
    s:set("mu", -0.1)
    local c = wg.cont.lco(s, { x0 = rows[1], T = T0, segments = rows },
      { param = "mu", segments = m, max_steps = 1, max_iter = 20, progress = false, warn = false })
    assert.is_true(math.abs(c:point(1).amp.x - R) < 1e-10)
    -- bad segment starts: clear errors with the numbers
    local function bad(start, opts, msg)
      s:set("mu", -0.1)
      local o = { param = "mu", max_steps = 1, max_iter = 20, progress = false }
      for k, v in pairs(opts) do o[k] = v end
      local ok, err = pcall(wg.cont.lco, s, start, o)
      assert.is_false(ok)
      assert.truthy(tostring(err):find(msg, 1, true), err)
    end
    bad({ T = T0, segments = segs }, { segments = 8 },
      "start.segments has 16 segment starts (rows) but option segments = 8")
    bad({ T = T0, segments = wg.mat { { 1, 2, 3 } } }, {}, "start.segments must be a real m x 2 matrix")
    local nan = {}
    for j = 1, m do nan[j] = { rows[j][1], rows[j][2] } end
    nan[6][2] = 0 / 0
    bad({ T = T0, segments = nan }, {}, "start.segments[6][2] must be finite")
    bad({ x0 = { 2 * R, 0 }, T = T0, segments = segs }, {}, "differs from the first segment start")
    local one = {}
    for j = 1, m do one[j] = { R, 0 } end
    bad({ T = T0, segments = one }, {}, "from the caller's 16 segment starts")
  end)

  it("refuses bad arguments with the names and values", function()
    local s = nf(true)
    local ok, err = pcall(wg.cont.equilibria, s, { param = "nope" })
    assert.is_false(ok)
    assert.truthy(err:find("no parameter 'nope' (parameters: mu, w)", 1, true))
    ok, err = pcall(wg.cont.lco, s, { x0 = { 1, 0 } }, { param = "mu" })
    assert.truthy(err:find("period T must be > 0", 1, true))
    ok, err = pcall(wg.cont.lco, s, { x0 = { 1, 0 }, T = 3 }, { param = "mu", bogus = 1 })
    assert.truthy(err:find("unknown option 'bogus'", 1, true))
    ok, err = pcall(wg.cont.load, "/nonexistent/branch.json")
    assert.truthy(err:find("cannot open", 1, true))
  end)
end)
