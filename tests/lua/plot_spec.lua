-- wagner.plot: figures are rendered by gnuplot to PNG (checked: the size asked for, and not
-- blank), and the data and script gnuplot read carry the right numbers: the Lee airfoil's
-- flutter point (U*_L = 6.2851, Dimitriadis 2008 Sec. V; the p-method's value is also checked
-- by tests/regression/lee_linear_spec.lua), and a subcritical Hopf branch whose fold is known in
-- closed form.
local wg = require "wagner"
local plot = wg.plot

local function read(p)
  local f = assert(io.open(p, "rb"))
  local s = f:read("a")
  f:close()
  return s
end

-- width and height from a PNG's IHDR chunk
local function png_size(p)
  local s = read(p)
  assert.equal("\137PNG\r\n\26\n", s:sub(1, 8))
  assert.equal("IHDR", s:sub(13, 16))
  local w, h = string.unpack(">I4>I4", s, 17)
  return w, h, #s
end

local function tmp(ext)
  local p = os.tmpname()
  os.remove(p)
  return p .. ext
end

local function cleanup(p)
  for _, q in ipairs { p, p .. ".dat", p .. ".gp" } do os.remove(q) end
end

-- the byte size of a figure of the same size with empty panels (axes only)
local function blank_size(w, h, rows)
  local fig = plot.figure { width = w, height = h, rows = rows }
  for _ = 1, rows do fig:panel {} end
  local p = tmp(".png")
  fig:save(p)
  local _, _, n = png_size(p)
  cleanup(p)
  return n
end

-- x' = mu x - w y + x r^2 - x r^4 (and its mirror for y): cycles of radius r with
-- mu + r^2 - r^4 = 0; subcritical Hopf at mu = 0, the fold at mu = -1/4, r^2 = 1/2, the
-- inner cycles unstable and the outer ones stable
local function subcritical()
  return wg.system {
    nx = 2, params = { mu = -0.1, w = 1 }, names = { "x", "y" },
    f = function(_, x, p)
      local r2 = x[1] ^ 2 + x[2] ^ 2
      local g = r2 - r2 * r2
      return { p.mu * x[1] - p.w * x[2] + x[1] * g, p.w * x[1] + p.mu * x[2] + x[2] * g }
    end,
  }
end

describe("wagner.plot", function()
  it("draws the V-g and V-f diagrams with the flutter point where the p-method puts it", function()
    local sec = wg.model.section(wg.data.load("lee_airfoil"))
    local r = wg.flutter.p(sec, { V = wg.linspace(2, 10, 41) })
    local p = tmp(".png")
    local fig = r:plot { file = p, width = 640, height = 480 }
    assert.equal("wagner.Figure", getmetatable(fig).__name)
    local w, h, n = png_size(p)
    assert.same({ 640, 480 }, { w, h })
    assert.is_true(n > 2 * blank_size(640, 480, 2), "the picture looks blank: " .. n .. " bytes")
    -- the data: one block per mode and panel, 41 rows each
    local data = read(p .. ".dat")
    local blocks = 0
    for b in (data .. "\n\n\n"):gmatch("(.-)\n\n\n") do
      blocks = blocks + 1
      local rows = 0
      for _ in b:gmatch("[^\n]+") do rows = rows + 1 end
      assert.equal(41, rows)
    end
    assert.equal(4, blocks)
    -- the flutter point marked on the g = 0 axis at U*_L = 6.2851
    local script = read(p .. ".gp")
    local V = tonumber(script:match("set label %d+ 'F' at ([^,]+),0 "))
    assert.is_true(V and math.abs(V - 6.2851) < 1e-4, tostring(V))
    cleanup(p)
  end)

  it("draws a bifurcation diagram: unstable dashed, stable solid, the fold labelled where it is", function()
    local s = subcritical()
    local h = wg.cont.hopf(s, { param = "mu", near = 0 })
    local b = wg.cont.lco(s, h, { pmin = -0.3, pmax = 0.05, rtol = 1e-7, atol = 1e-9, ds = 0.1, dsmax = 1,
                                  progress = false })
    local p = tmp(".png")
    plot.branch(b, { state = "x" }):save(p)
    local w, hh = png_size(p)
    assert.same({ 800, 600 }, { w, hh })
    local script = read(p .. ".gp")
    local dashed, solid = 0, 0
    for line in script:gmatch("[^\n]+") do
      for _ in line:gmatch("with lines lw [%d.]+ dt 2") do dashed = dashed + 1 end
      for _ in line:gmatch("with lines lw [%d.]+ dt 1") do solid = solid + 1 end
    end
    assert.equal(1, dashed) -- the inner cycles, from the Hopf point to the fold
    assert.equal(1, solid)  -- the outer ones
    local mu, amp = script:match("set label %d+ 'LP' at ([^,]+),(%S+) ")
    assert.is_true(math.abs(tonumber(mu) + 0.25) < 1e-6, mu)
    assert.is_true(math.abs(tonumber(amp) - math.sqrt(0.5)) < 1e-3, amp)
    assert.truthy(script:find("'HB' at", 1, true))
    assert.is_nil(script:find("'EP'", 1, true))
    cleanup(p)
  end)

  it("writes SVG and PDF, time histories and phase portraits", function()
    local s = subcritical()
    s:set("mu", 0.1)
    local tr = wg.ode.solve(s, { t = 20, x0 = { 1, 0 }, dt = 0.05 })
    for _, case in ipairs {
      { plot.time(tr, { states = { "x", "y" } }), ".svg", "<?xml" },
      { plot.phase(tr, { x = "x", y = "y" }), ".pdf", "%PDF" },
    } do
      local p = tmp(case[2])
      case[1]:save(p)
      assert.equal(case[3], read(p):sub(1, #case[3]))
      cleanup(p)
    end
  end)

  it("says when gnuplot is missing, naming the package, and keeps the data and the script", function()
    local fig = plot.figure {}
    fig:panel {}:line({ 1, 2 }, { 3, 4 })
    local old = plot.gnuplot
    plot.gnuplot = "/nonexistent/gnuplot"
    local p = tmp(".png")
    local ok, msg = pcall(fig.save, fig, p)
    plot.gnuplot = old
    assert.is_false(ok)
    assert.truthy(msg:find("Figure:save: gnuplot is not installed (Debian: apt-get install gnuplot-nox)", 1, true), msg)
    assert.equal("1 3\n2 4\n", read(p .. ".dat"))
    assert.truthy(read(p .. ".gp"):find("set output", 1, true))
    cleanup(p)
  end)

  it("refuses bad figures and arguments with clear messages", function()
    local cases = {
      { function() plot.figure {}:save("/tmp/x.png") end, "Figure:save: the figure has no panels" },
      { function() local f = plot.figure {}; f:panel {}; f:save("/tmp/x.gif") end, "the picture's kind comes from its extension" },
      { function() local f = plot.figure {}; f:panel {}; f:panel {} end, "the figure has room for 1 panels" },
      { function() plot.figure {}:panel {}:line({ 1, 2 }, { 1 }) end, "Panel:line: x and y have 2 and 1 values" },
      { function() plot.figure { rows = 0 } end, "wagner.plot.figure: option 'rows' must be an integer >= 1, got 0" },
      { function() plot.figure { bogus = 1 } end, "wagner.plot.figure: unknown option 'bogus'" },
      { function() plot.vg({}) end, "wagner.plot.vg: bad argument #1 (wagner.FlutterResult expected, got table)" },
      { function() plot.branch({}) end, "wagner.plot.branch: bad argument #1 (a wagner.Branch or a list of them expected" },
      { function() plot.figure {}:panel { yrange = { 1, 0 } } end, "option 'yrange' must be {low, high} with low < high" },
    }
    for _, c in ipairs(cases) do
      local ok, msg = pcall(c[1])
      assert.is_false(ok)
      assert.truthy(tostring(msg):find(c[2], 1, true), tostring(msg))
    end
  end)

  it("is drawn by the scripts given --plot FILE (and --json still ends with the JSON line)", function()
    local testutil = require "testutil"
    for _, case in ipairs {
      { "flutter/lee.lua", 800, 600, "" },
      { "flutter/nata.lua", 800, 600, "" },
      { "sim/lee_time_history.lua", 800, 500, "--t 300" },
      { "sim/lee_phase.lua", 1500, 500, "--t 300" },
    } do
      local p = tmp(".png")
      local j, out = testutil.run_script(case[1], case[4] .. " --json --plot " .. p)
      assert.truthy(out:find("figure written to " .. p, 1, true), out)
      assert.equal("table", type(j))
      local w, h, n = png_size(p)
      assert.same({ case[2], case[3] }, { w, h }, case[1])
      assert.is_true(n > 10000, case[1] .. ": " .. n .. " bytes")
      cleanup(p)
    end
  end)
end)
