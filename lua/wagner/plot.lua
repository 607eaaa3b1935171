--- wagner.plot: figures through gnuplot (Debian package gnuplot-nox, or gnuplot-qt/-x11 for
-- windows). A figure is a grid of panels; a panel holds series (lines, dashed lines, points)
-- and labelled points. fig:save(path) writes three files side by side: the data gnuplot reads
-- (path .. ".dat", one block per series), the gnuplot script (path .. ".gp"), and the picture,
-- whose kind follows the extension (.png, .svg, .pdf). The data and the script are written
-- first, so they are there even when gnuplot is missing or fails.
--
-- The aeroelastic figures are built from results: plot.vg (V-g and V-f), plot.root_locus,
-- plot.branch (bifurcation diagrams: stable solid, unstable dashed, special points labelled as
-- AUTO does), plot.time (time histories) and plot.phase (phase portraits).
local check = require "wagner.check"
local files = require "wagner.files"

local plot = {}

plot.gnuplot = "gnuplot" -- the program run
plot.palette = { "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf" }

local fail, entry = check.fail, check.entry

-- {=== figures and panels

local Figure = { __name = "wagner.Figure" }
Figure.__index = Figure
local Panel = { __name = "wagner.Panel" }
Panel.__index = Panel
debug.getregistry()["wagner.Figure"] = Figure
debug.getregistry()["wagner.Panel"] = Panel

local function numlist(fn, v, what)
  local mt = getmetatable(v)
  if type(v) == "userdata" and type(mt) == "table" and mt.__name == "wagner.Matrix" then
    if v:is_complex() then fail(fn, "'%s' must be real, got a complex matrix", what) end
    return v:tolist()
  end
  if type(v) ~= "table" then fail(fn, "'%s' must be a list of numbers or a vector, got %s", what, check.show(v)) end
  for i, x in ipairs(v) do
    if type(x) ~= "number" then fail(fn, "'%s'[%d] must be a number, got %s", what, i, check.show(x)) end
  end
  return v
end

--- plot.figure{title =, rows =, cols =, width =, height =} -> Figure.
function plot.figure(opts)
  return entry(function()
    local fn = "wagner.plot.figure"
    opts = check.options(fn, opts, 1, { "title", "rows", "cols", "width", "height" }, 0, true)
    local f = setmetatable({ title = opts.title, rows = opts.rows or 1, cols = opts.cols or 1,
                             width = opts.width or 800, height = opts.height or 600, panels = {} }, Figure)
    for _, k in ipairs { "rows", "cols", "width", "height" } do
      if math.type(f[k]) ~= "integer" or f[k] < 1 then fail(fn, "option '%s' must be an integer >= 1, got %s", k, check.show(f[k])) end
    end
    if f.title ~= nil and type(f.title) ~= "string" then fail(fn, "option 'title' must be a string") end
    return f
  end)
end

--- fig:panel{title =, xlabel =, ylabel =, logx =, logy =, key =} -> Panel (the next cell of the grid).
function Figure:panel(opts)
  return entry(function()
    local fn = "Figure:panel"
    opts = check.options(fn, opts, 1, { "title", "xlabel", "ylabel", "logx", "logy", "key", "xrange", "yrange" }, 0, true)
    for _, k in ipairs { "xrange", "yrange" } do
      local r = opts[k]
      if r ~= nil and (type(r) ~= "table" or type(r[1]) ~= "number" or type(r[2]) ~= "number" or not (r[1] < r[2])) then
        fail(fn, "option '%s' must be {low, high} with low < high", k)
      end
    end
    if #self.panels >= self.rows * self.cols then
      fail(fn, "the figure has room for %d panels (rows = %d, cols = %d)", self.rows * self.cols, self.rows, self.cols)
    end
    local p = setmetatable({ title = opts.title, xlabel = opts.xlabel, ylabel = opts.ylabel, logx = opts.logx,
                             logy = opts.logy, key = opts.key, xrange = opts.xrange, yrange = opts.yrange,
                             series = {}, labels = {} }, Panel)
    self.panels[#self.panels + 1] = p
    return p
  end)
end

local function add_series(p, fn, kind, x, y, opts)
  opts = check.options(fn, opts, 3, { "label", "color", "dash", "width", "size" }, 0, true)
  x, y = numlist(fn, x, "x"), numlist(fn, y, "y")
  if #x ~= #y then fail(fn, "x and y have %d and %d values", #x, #y) end
  p.series[#p.series + 1] = { kind = kind, x = x, y = y, label = opts.label, color = opts.color,
                              dash = opts.dash, width = opts.width, size = opts.size }
  return p
end

--- panel:line(x, y [, {label =, color =, dash = true, width =}]) -> panel (a line through the points; NaN breaks it).
function Panel:line(x, y, opts) return entry(add_series, self, "Panel:line", "lines", x, y, opts) end
--- panel:points(x, y [, {label =, color =, size =}]) -> panel.
function Panel:points(x, y, opts) return entry(add_series, self, "Panel:points", "points", x, y, opts) end
--- panel:mark(x, y, text) -> panel (a point with a text label, e.g. a special point "LP").
function Panel:mark(x, y, text)
  return entry(function()
    local fn = "Panel:mark"
    check.number(fn, x, "x", nil, 0)
    check.number(fn, y, "y", nil, 0)
    if type(text) ~= "string" then fail(fn, "bad argument #3 (text expected, got %s)", check.show(text)) end
    self.labels[#self.labels + 1] = { x = x, y = y, text = text }
    return self
  end)
end

-- }===

-- {=== writing

local function quote(s) return "'" .. tostring(s):gsub("'", "''") .. "'" end      -- gnuplot string
local function shq(s) return "'" .. tostring(s):gsub("'", "'\\''") .. "'" end      -- shell word

local function num(v)
  if v ~= v then return "NaN" end
  if v == math.huge then return "Inf" end
  if v == -math.huge then return "-Inf" end
  return string.format("%.17g", v)
end

local terminals = {
  png = "pngcairo size %d,%d enhanced font ',10'",
  svg = "svg size %d,%d enhanced font ',10' dynamic",
  pdf = "pdfcairo size %g in,%g in enhanced font ',10'",
}

--- fig:script(path) -> data, script: the texts fig:save would write for path.
function Figure:script(path, datafile)
  local kind = path:match("%.(%w+)$")
  kind = kind and kind:lower()
  local term = terminals[kind]
  if not term then fail("Figure:save", "'%s': the picture's kind comes from its extension: .png, .svg or .pdf", path) end
  if #self.panels == 0 then fail("Figure:save", "the figure has no panels (fig:panel{} adds one)") end
  local data, gp = {}, {}
  local w, h = self.width, self.height
  if kind == "pdf" then w, h = w / 100, h / 100 end
  gp[#gp + 1] = "set terminal " .. string.format(term, w, h)
  gp[#gp + 1] = "set output " .. quote(path)
  gp[#gp + 1] = "set datafile missing 'NaN'"
  gp[#gp + 1] = string.format("set multiplot layout %d,%d%s", self.rows, self.cols,
    self.title and (" title " .. quote(self.title)) or "")
  local block = 0
  for _, p in ipairs(self.panels) do
    gp[#gp + 1] = "reset session"
    gp[#gp + 1] = "set grid"
    gp[#gp + 1] = "set key " .. (p.key or "top left")
    if p.title then gp[#gp + 1] = "set title " .. quote(p.title) end
    if p.xlabel then gp[#gp + 1] = "set xlabel " .. quote(p.xlabel) end
    if p.ylabel then gp[#gp + 1] = "set ylabel " .. quote(p.ylabel) end
    if p.logx then gp[#gp + 1] = "set logscale x" end
    if p.logy then gp[#gp + 1] = "set logscale y" end
    if p.xrange then gp[#gp + 1] = string.format("set xrange [%s:%s]", num(p.xrange[1]), num(p.xrange[2])) end
    if p.yrange then gp[#gp + 1] = string.format("set yrange [%s:%s]", num(p.yrange[1]), num(p.yrange[2])) end
    for i, l in ipairs(p.labels) do
      gp[#gp + 1] = string.format("set label %d %s at %s,%s point pt 7 ps 1 offset 0.6,0.6 front",
        i, quote(l.text), num(l.x), num(l.y))
    end
    local terms = {}
    local series = p.series
    if #series == 0 and #p.labels > 0 then -- labels only: their points set the axes' ranges
      local x, y = {}, {}
      for i, l in ipairs(p.labels) do x[i], y[i] = l.x, l.y end
      series = { { kind = "points", x = x, y = y, size = 0 } }
    end
    for si, s in ipairs(series) do
      local rows = {}
      for i = 1, #s.x do rows[i] = num(s.x[i]) .. " " .. num(s.y[i]) end
      if #rows == 0 then rows[1] = "NaN NaN" end
      data[#data + 1] = table.concat(rows, "\n")
      local color = s.color or plot.palette[(si - 1) % #plot.palette + 1]
      local style
      if s.kind == "points" then
        style = string.format("with points pt 7 ps %g lc rgb %s", s.size or 0.6, quote(color))
      else
        style = string.format("with lines lw %g dt %d lc rgb %s", s.width or 1.5, s.dash and 2 or 1, quote(color))
      end
      terms[#terms + 1] = string.format("%s index %d using 1:2 %s %s", quote(datafile), block, style,
        s.label and ("title " .. quote(s.label)) or "notitle")
      block = block + 1
    end
    if #terms == 0 then -- an empty panel: the axes alone (a constant outside the range)
      terms[1] = "[0:1] [0:1] -1 notitle"
    end
    gp[#gp + 1] = "plot " .. table.concat(terms, ", \\\n     ")
  end
  gp[#gp + 1] = "unset multiplot"
  gp[#gp + 1] = "set output"
  return table.concat(data, "\n\n\n") .. "\n", table.concat(gp, "\n") .. "\n"
end

--- fig:save(path) -> path: writes path .. ".dat" (the data), path .. ".gp" (the script) and
-- the picture path by running gnuplot. Raises when gnuplot is missing or fails (the data and
-- the script are written all the same).
function Figure:save(path)
  return entry(function()
    local fn = "Figure:save"
    if type(path) ~= "string" or path == "" then fail(fn, "bad argument #1 (file name expected, got %s)", check.show(path)) end
    local datafile, script = path .. ".dat", path .. ".gp"
    local data, gp = self:script(path, datafile)
    files.write(datafile, data, fn)
    files.write(script, gp, fn)
    local errfile = os.tmpname()
    local ok, why, code = os.execute(string.format("%s %s >%s 2>&1", shq(plot.gnuplot), shq(script), shq(errfile)))
    local f = io.open(errfile, "rb")
    local out = f and f:read("a") or ""
    if f then f:close() end
    os.remove(errfile)
    if not ok then
      if why == "exit" and code == 127 then
        fail(fn, "gnuplot is not installed (Debian: apt-get install gnuplot-nox); the data and the script are in '%s' and '%s'",
          datafile, script)
      end
      fail(fn, "gnuplot failed on '%s' (%s %s): %s", script, tostring(why), tostring(code), (out:gsub("%s+$", "")))
    end
    return path
  end)
end

-- the interactive terminals gnuplot offers here (nil when none, or when there is no display)
local function window_terminal()
  if (os.getenv("DISPLAY") or "") == "" and (os.getenv("WAYLAND_DISPLAY") or "") == "" then return nil end
  local p = io.popen(shq(plot.gnuplot) .. " -e 'set terminal' 2>&1")
  if not p then return nil end
  local text = p:read("a")
  p:close()
  for _, t in ipairs { "qt", "wxt", "x11" } do
    if text:find("\n%s*" .. t .. "%s") then return t end
  end
  return nil
end

--- fig:show() -> path or nil: opens a window when a display and an interactive gnuplot are
-- there; otherwise saves a PNG in the temporary folder and prints where it is.
function Figure:show()
  return entry(function()
    local term = window_terminal()
    local base = os.tmpname()
    os.remove(base)
    if term then
      local datafile = base .. ".dat"
      local data, gp = self:script(base .. ".png", datafile)
      gp = gp:gsub("set terminal [^\n]*\nset output [^\n]*\n", "set terminal " .. term .. " persist\n")
      files.write(datafile, data, "Figure:show")
      files.write(base .. ".gp", gp, "Figure:show")
      os.execute(string.format("%s %s >/dev/null 2>&1 &", shq(plot.gnuplot), shq(base .. ".gp")))
      return nil
    end
    local path = base .. ".png"
    self:save(path)
    print("figure written to " .. path)
    return path
  end)
end

-- }===

-- {=== aeroelastic figures

local function is_result(v, name)
  local mt = getmetatable(v)
  return type(mt) == "table" and rawget(mt, "__name") == name
end

--- plot.vg(r [, {modes =, title =, width =, height =, g_range = {lo, hi}}]) -> Figure: the V-g
-- and V-f diagrams of a flutter result, every followed mode (or the list modes), the flutter
-- (F) and restabilisation (R) points marked; g_range defaults to the data's, within [-1, 1].
function plot.vg(r, opts)
  return entry(function()
    local fn = "wagner.plot.vg"
    if not is_result(r, "wagner.FlutterResult") then fail(fn, "bad argument #1 (wagner.FlutterResult expected, got %s)", check.show(r)) end
    opts = check.options(fn, opts, 2, { "modes", "title", "width", "height", "g_range" }, 0, true)
    local fig = plot.figure { rows = 2, cols = 1, title = opts.title or (r.method == "k" and "V-g (k-method)" or "V-g and V-f"),
                              width = opts.width, height = opts.height }
    local modes = opts.modes or {}
    if #modes == 0 then for j = 1, r.nmodes do modes[j] = j end end
    -- g of a root that turns real grows without bound: the default range is the data's,
    -- clipped to [-1, 1]
    local g_range = opts.g_range
    if g_range == nil then
      local lo, hi = math.huge, -math.huge
      for _, j in ipairs(modes) do
        local g = r:mode(j).g
        for i = 1, #g do
          local v = g(i)
          if v == v then lo, hi = math.min(lo, v), math.max(hi, v) end
        end
      end
      lo, hi = math.max(lo, -1), math.min(hi, 1)
      if lo < hi then
        local pad = 0.05 * (hi - lo)
        g_range = { lo - pad, hi + pad }
      end
    end
    local pg = fig:panel { xlabel = "V", ylabel = "g", key = "outside right top", yrange = g_range }
    local pf = fig:panel { xlabel = "V", ylabel = "f (Hz)", key = "outside right top" }
    for _, j in ipairs(modes) do
      local m = r:mode(j)
      pg:line(m.V, m.g, { label = "mode " .. j })
      pf:line(m.V, m.f, { label = "mode " .. j })
    end
    for _, c in ipairs(r.crossings) do
      pg:mark(c.V, 0, c.kind == "flutter" and "F" or "R")
      pf:mark(c.V, c.f, c.kind == "flutter" and "F" or "R")
    end
    return fig
  end)
end

--- plot.root_locus(r [, {modes =, title =}]) -> Figure: the roots s = sigma + i omega of a p or
-- p-k result along the path.
function plot.root_locus(r, opts)
  return entry(function()
    local fn = "wagner.plot.root_locus"
    if not is_result(r, "wagner.FlutterResult") then fail(fn, "bad argument #1 (wagner.FlutterResult expected, got %s)", check.show(r)) end
    opts = check.options(fn, opts, 2, { "modes", "title", "width", "height" }, 0, true)
    local fig = plot.figure { title = opts.title or "root locus", width = opts.width, height = opts.height }
    local p = fig:panel { xlabel = "Re s (rad/s)", ylabel = "Im s (rad/s)" }
    local modes = opts.modes or {}
    if #modes == 0 then for j = 1, r.nmodes do modes[j] = j end end
    for _, j in ipairs(modes) do
      local s = r:mode(j).s
      p:line(s:real(), s:imag(), { label = "mode " .. j })
    end
    return fig
  end)
end

-- a branch's points through its public face (b:point(i), #b) as plain rows
local function branch_rows(b)
  local rows = {}
  for i = 1, #b do rows[i] = b:point(i) end
  return rows
end

--- plot.branch(b or {b1, b2, ...} [, {state =, measure = "amp"|"max"|"min"|"absmax", title =,
-- xlabel =, ylabel =}]) -> Figure: the bifurcation diagram, the parameter against the orbit's
-- amplitude (or its max, min, largest |x|; for equilibria max = min = the state) of one state; stable parts solid, unstable dashed,
-- undecided dotted points; special points labelled (HB, LP, PD, NS, BP, UZ; EP left out).
function plot.branch(b, opts)
  return entry(function()
    local fn = "wagner.plot.branch"
    local list = is_result(b, "wagner.Branch") and { b } or b
    if type(list) ~= "table" or #list == 0 then fail(fn, "bad argument #1 (a wagner.Branch or a list of them expected, got %s)", check.show(b)) end
    for i, x in ipairs(list) do
      if not is_result(x, "wagner.Branch") then fail(fn, "bad argument #1: entry %d is not a wagner.Branch (got %s)", i, check.show(x)) end
    end
    opts = check.options(fn, opts, 2, { "state", "measure", "title", "xlabel", "ylabel", "width", "height" }, 0, true)
    local measure = opts.measure or "amp"
    if measure ~= "amp" and measure ~= "max" and measure ~= "min" and measure ~= "absmax" then
      fail(fn, "option 'measure' must be \"amp\", \"max\", \"min\" or \"absmax\", got %s", check.show(measure))
    end
    local state = opts.state or 1
    local fig = plot.figure { title = opts.title or "bifurcation diagram", width = opts.width, height = opts.height }
    local info = list[1]:info()
    local p = fig:panel { xlabel = opts.xlabel or info.param,
                          ylabel = opts.ylabel or string.format("%s of %s", measure, tostring(state)) }
    for bi, br in ipairs(list) do
      local color = plot.palette[(bi - 1) % #plot.palette + 1]
      local rows = branch_rows(br)
      local function y_of(pt)
        local v = pt[measure][state]
        if type(v) ~= "number" then fail(fn, "the branch's points have no state %s (option 'state')", tostring(state)) end
        return v
      end
      -- runs of equal stability, each drawn on its own; neighbours share their end point
      local run, runstab = { x = {}, y = {} }, nil
      local labelled = false
      local function flush()
        if #run.x > 0 then
          local lab = (not labelled and #list > 1) and ("branch " .. bi) or nil
          if runstab == false then p:line(run.x, run.y, { color = color, dash = true, label = lab })
          elseif runstab == true then p:line(run.x, run.y, { color = color, label = lab })
          else p:points(run.x, run.y, { color = color, size = 0.4, label = lab }) end
          if lab then labelled = true end
        end
      end
      for _, pt in ipairs(rows) do
        local st = pt.stable
        if st ~= true and st ~= false then st = nil end
        local x, y = pt.p, y_of(pt)
        if st ~= runstab and #run.x > 0 then
          local lx, ly = run.x[#run.x], run.y[#run.y]
          flush()
          run = { x = { lx }, y = { ly } }
        end
        runstab = st
        run.x[#run.x + 1], run.y[#run.y + 1] = x, y
        if pt.label and pt.label ~= "" and pt.label ~= "EP" then p:mark(x, y, pt.label) end
      end
      flush()
    end
    return fig
  end)
end

-- the columns of a trajectory by name or number, through its public face
local function traj_column(tr, fn, s)
  local ok, v = pcall(tr.get, tr, s)
  if not ok then fail(fn, "the trajectory has no state %s (%s)", check.show(s), tostring(v)) end
  return v
end

--- plot.time(tr [, {states =, title =}]) -> Figure: time histories of a Trajectory, one panel
-- per state.
function plot.time(tr, opts)
  return entry(function()
    local fn = "wagner.plot.time"
    if not is_result(tr, "wagner.Trajectory") then fail(fn, "bad argument #1 (wagner.Trajectory expected, got %s)", check.show(tr)) end
    opts = check.options(fn, opts, 2, { "states", "title", "width", "height" }, 0, true)
    local states = opts.states or { 1 }
    if type(states) ~= "table" or #states == 0 then fail(fn, "option 'states' must be a non-empty list of state names or numbers") end
    local fig = plot.figure { rows = #states, title = opts.title or "time history", width = opts.width,
                              height = opts.height or math.max(300, 250 * #states) }
    local t = tr:times()
    for _, s in ipairs(states) do
      fig:panel { xlabel = "t", ylabel = tostring(s), key = "off" }:line(t, traj_column(tr, fn, s))
    end
    return fig
  end)
end

--- plot.phase(tr, {x =, y =, title =}) -> Figure: a phase portrait, state y against state x.
function plot.phase(tr, opts)
  return entry(function()
    local fn = "wagner.plot.phase"
    if not is_result(tr, "wagner.Trajectory") then fail(fn, "bad argument #1 (wagner.Trajectory expected, got %s)", check.show(tr)) end
    opts = check.options(fn, opts, 2, { "x", "y", "title", "width", "height" }, 0)
    if opts.x == nil or opts.y == nil then fail(fn, "options 'x' and 'y' (the states) are required") end
    local fig = plot.figure { title = opts.title or "phase portrait", width = opts.width, height = opts.height }
    fig:panel { xlabel = tostring(opts.x), ylabel = tostring(opts.y), key = "off" }
      :line(traj_column(tr, fn, opts.x), traj_column(tr, fn, opts.y))
    return fig
  end)
end

-- }===

return plot
