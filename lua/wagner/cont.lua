--- wagner.cont: numerical continuation of equilibria and limit cycles (Dimitriadis 2008).
--
--   local hopf = wagner.cont.hopf(sys, { param = "U", near = 6.3 })
--   local b = wagner.cont.lco(sys, hopf, { pmax = 2.6 * hopf.p })
--   for _, sp in ipairs(b:special()) do print(sp.label, sp.p / hopf.p) end
--   b:save("lee_branch.json")              -- and wagner.cont.load(path) later
--
-- The C core (engine/cont) does the work; this layer adds the start from a simulated
-- trajectory, CSV / JSON output, saving, loading and resuming.
local core = require "wagner.core"
local json = require "wagner.json"
local files = require "wagner.files"

local M = {}
for k, v in pairs(core.cont) do M[k] = v end

local Branch = core.Branch

-- a start from a Trajectory: the LCO analysis gives the period, and the state at the last
-- upward crossing of the reference state through its mean (a Poincare point) starts the orbit
local function start_from_trajectory(tr, opts, fn)
  local r = tr:lco { state = opts and opts.phase }
  if r.kind ~= "lco" then
    error(string.format("%s: the trajectory has not settled on an LCO (%s)", fn, r.reason), 3)
  end
  -- the last sample at or after the last full period: integrate nothing, take the state one
  -- period before the end, where the record is converged
  local n = #tr
  local T = tr:times()
  local tend = T(n, 1)
  local k = n
  while k > 1 and T(k, 1) > tend - r.period do k = k - 1 end
  local _, x = tr:at(k)
  return { x0 = x, T = r.period }
end

-- a warning on stderr when some points' multipliers are too inaccurate to decide stability
-- (|trivial multiplier - 1| > mu_err_max): a stability change there cannot be trusted
local function warn_undecided(b, fn, opts)
  if opts.warn == false then return b end
  local n, first = 0, nil
  for _, p in ipairs(b:points()) do
    if p.stable == "undecided" and p.label ~= "HB" then
      n = n + 1
      first = first or p
    end
  end
  if n > 0 then
    io.stderr:write(string.format("%s: warning: %d point(s) have multipliers too inaccurate to "
      .. "decide stability (first: point %d, %s = %.6g, |trivial multiplier - 1| = %.2g); a "
      .. "stability change there is not trusted: tighten rtol or reduce dsmax\n", fn, n,
      first.index, b:info().param, first.p, first.mu_err))
  end
  return b
end

--- wagner.cont.lco(sys, start, opts): start is a Hopf point (wagner.cont.hopf), an orbit
-- {x0 =, T =}, a converged Trajectory (its last cycle), or a Branch (resume from its last
-- point, in the direction it was going).
-- the start and options of lco as core.cont.lco takes them (a Trajectory or a Branch to resume
-- turned into an orbit start; the system set at a resumed branch's last point)
local function lco_args(sys, start, opts, fn)
  opts = opts or {}
  if type(opts) ~= "table" then error(fn .. ": bad argument #3: options table expected", 3) end
  local o = {}
  for k, v in pairs(opts) do o[k] = v end
  o.warn = nil
  local mt = getmetatable(start)
  if mt and mt.__name == "wagner.Trajectory" then
    start = start_from_trajectory(start, opts, fn)
  elseif mt and mt.__name == "wagner.Branch" then
    local info = start:info()
    if info.kind ~= "lco" then error(fn .. ": can only resume a branch of limit cycles", 3) end
    local last = start:point(-1)
    o.param = o.param or info.param
    if o.dir == nil and #start >= 2 then
      local prev = start:point(-2)
      o.dir = (last.p >= prev.p) and 1 or -1
    end
    sys:set(o.param, last.p)
    start = { x0 = last.x, T = last.T }
  end
  return start, o, opts
end

function M.lco(sys, start, opts)
  local fn = "wagner.cont.lco"
  local st, o
  st, o, opts = lco_args(sys, start, opts, fn)
  return warn_undecided(core.cont.lco(sys, st, o), fn, opts)
end

--- wagner.cont.steps(sys, start, opts): the stepping face of wagner.cont.lco (same start, same
-- options, the same points bit for bit), one continuation step per iteration:
--   local it = wagner.cont.steps(sys, hopf, { pmax = 1 })
--   for step in it do print(step.index, step.p, #step.points) end
--   local b = it.branch                     -- the branch so far, also after a break
-- Each step is a table: index (1, 2, ...), first and last (the 1-based rows of it.branch the
-- step added, special points included), points (those rows, as Branch:point gives them), p and
-- T (of the step's last row) and branch (= it.branch). it.branch holds the start's rows before
-- the first step. The loop ends with the branch (its info().status and reason say why);
-- it:close() frees the stepper (the branch stays).
local Steps = {}
Steps.__index = Steps
Steps.__name = "wagner.cont.Steps"

function Steps.__call(it)
  local first, last = it._run:step()
  if not first then
    if not it._warned then
      it._warned = true
      warn_undecided(it.branch, "wagner.cont.steps", it._opts)
    end
    return nil
  end
  it._index = it._index + 1
  local b = it.branch
  local pts = {}
  for k = first, last do pts[#pts + 1] = b:point(k) end
  local lastpt = pts[#pts]
  return { index = it._index, first = first, last = last, points = pts, p = lastpt.p, T = lastpt.T,
           branch = b }
end

function Steps.done(it) return it._run:done() end
function Steps.close(it) it._run:close() end
Steps.__close = Steps.close

function M.steps(sys, start, opts)
  local fn = "wagner.cont.steps"
  local st, o
  st, o, opts = lco_args(sys, start, opts, fn)
  local run = core.cont.lco_steps(sys, st, o)
  return setmetatable({ _run = run, branch = run:branch(), _index = 0, _opts = opts }, Steps)
end
M.lco_steps = nil

--- wagner.cont.inc(sys, start, opts): incremental numerical continuation (Dimitriadis 2008, Sec. III)
-- from an orbit {x0 =, T =} or a converged Trajectory; opts as for lco plus m (points per
-- orbit, default 200) and r (the scale of the parameter, Sec. VI.B).
function M.inc(sys, start, opts)
  local fn = "wagner.cont.inc"
  opts = opts or {}
  local mt = getmetatable(start)
  if mt and mt.__name == "wagner.Trajectory" then start = start_from_trajectory(start, opts, fn) end
  return core.cont.inc(sys, start, opts)
end

--- Branch:csv([path]): a first line "# wagner.Branch/1 kind=<lco|equilibria> param=<name>",
-- then a header and one row per point: index, label, the parameter, T, freq, stable, iters,
-- ds, mu_err, then amp_<state> (half peak-to-peak), max_<state>, min_<state>, x0_<state> (the
-- orbit's start or the equilibrium), and mu<i>_re, mu<i>_im (multipliers or eigenvalues).
-- wagner.cont.load reads it back.
function Branch.csv(b, path)
  local info = b:info()
  local names = b:names()
  local raw = b:raw()
  local hdr = { "index", "label", info.param, "T", "freq", "stable", "iters", "ds", "mu_err" }
  for _, pre in ipairs { "amp_", "max_", "min_", "x0_" } do
    for _, s in ipairs(names) do hdr[#hdr + 1] = pre .. s end
  end
  for i = 1, info.nx do
    hdr[#hdr + 1] = "mu" .. i .. "_re"
    hdr[#hdr + 1] = "mu" .. i .. "_im"
  end
  local lines = { string.format("# wagner.Branch/1 kind=%s param=%s", info.kind, info.param),
                  table.concat(hdr, ",") }
  local function num(v) return string.format("%.17g", v) end
  for k, p in ipairs(b:points()) do
    local row = { tostring(p.index), p.label, num(p.p), num(p.T), num(p.freq), tostring(p.stable),
                  tostring(p.iterations), num(p.ds), num(p.mu_err) }
    for _, t in ipairs { p.amp, p.max, p.min } do
      for i = 1, #names do row[#row + 1] = num(t[i]) end
    end
    for i = 1, #names do row[#row + 1] = num(raw.points[k].x[i]) end
    for i = 1, info.nx do
      row[#row + 1] = num(raw.points[k].mu[i][1])
      row[#row + 1] = num(raw.points[k].mu[i][2])
    end
    lines[#lines + 1] = table.concat(row, ",")
  end
  return files.text_or_file(table.concat(lines, "\n") .. "\n", path, "Branch:csv")
end

-- the plain-table form of a branch from the text of Branch:csv
local function from_csv(text, path, fn)
  local lines = {}
  for l in text:gmatch("[^\n]+") do lines[#lines + 1] = l end
  local kind, param = (lines[1] or ""):match("^# wagner%.Branch/1 kind=(%S+) param=(%S+)")
  if not kind then error(fn .. ": '" .. path .. "' is not a CSV written by Branch:csv", 3) end
  if not lines[2] then error(fn .. ": '" .. path .. "' has no column header after its first line (cut short?)", 3) end
  local hdr = {}
  for c in lines[2]:gmatch("[^,]+") do hdr[#hdr + 1] = c end
  local col = {}
  for i, c in ipairs(hdr) do col[c] = i end
  local names = {}
  for _, c in ipairs(hdr) do
    local s = c:match("^x0_(.+)$")
    if s then names[#names + 1] = s end
  end
  local nx = #names
  local t = { kind = kind, param = param, nx = nx, names = names, points = {} }
  for k = 3, #lines do
    local f = {}
    for c in (lines[k] .. ","):gmatch("([^,]*),") do f[#f + 1] = c end
    local function v(name) return tonumber(f[col[name]]) end
    local pt = { p = v(param), T = v("T"), mu_err = v("mu_err"), iters = math.tointeger(v("iters")) or 0,
                 ds = v("ds"), label = f[col.label], x = {}, max = {}, min = {}, mu = {} }
    local st = f[col.stable]
    if st == "true" then pt.stable = true elseif st == "false" then pt.stable = false end
    for i, s in ipairs(names) do
      pt.x[i], pt.max[i], pt.min[i] = v("x0_" .. s), v("max_" .. s), v("min_" .. s)
    end
    for i = 1, nx do pt.mu[i] = { v("mu" .. i .. "_re"), v("mu" .. i .. "_im") } end
    if pt.mu_err ~= pt.mu_err then pt.mu_err = nil end
    t.points[#t.points + 1] = pt
  end
  return t
end

--- Branch:json() -> the branch as a plain table (what Branch:save writes).
function Branch.json(b)
  local t = b:raw()
  t.format = "wagner.Branch/1"
  t.info = b:info()
  return t
end

--- Branch:save(path): JSON; wagner.cont.load(path) reads it back.
function Branch.save(b, path)
  return files.write(path, json.encode(b:json()), "Branch:save")
end

--- wagner.cont.load(path) -> Branch, from a file written by Branch:save (JSON) or Branch:csv.
function M.load(path)
  local fn = "wagner.cont.load"
  local text = files.read(path, fn)
  -- the branch built from the file's table; its complaints name this function and the file
  local function build(t)
    local ok, b = pcall(core.cont.branch_from, t)
    if ok then return b end
    error((tostring(b):gsub("^wagner%.cont%.branch_from: ", fn .. ": '" .. path .. "': ")), 3)
  end
  if text:sub(1, 1) == "#" then return build(from_csv(text, path, fn)) end
  local ok, t = pcall(json.decode, text)
  if not ok or type(t) ~= "table" or t.format ~= "wagner.Branch/1" then
    error(fn .. ": '" .. path .. "' is not a saved wagner.Branch", 2)
  end
  return build(t)
end

--- Branch:table([states]) -> a readable table of the branch (also what print shows with
-- Branch:summary()).
function Branch.summary(b, states)
  local fn = "Branch:summary"
  local info = b:info()
  local names = b:names()
  states = states or { names[1], names[2] }
  if type(states) ~= "table" then
    error(string.format("%s: bad argument #1 (a list of state names expected, got %s)", fn, type(states)), 2)
  end
  for i, s in ipairs(states) do
    if type(s) ~= "string" and math.type(s) ~= "integer" then
      error(string.format("%s: bad argument #1: entry %d must be a state name or number, got %s", fn, i, type(s)), 2)
    end
  end
  -- names from a file may hold any byte: shown with their zeros escaped
  local function label(s) return (tostring(s):gsub("%z", "\\0")) end
  local lines = { tostring(b) }
  local hdr = string.format("%5s %3s %12s %10s %8s", "point", "", label(info.param), "T", "stable")
  for _, s in ipairs(states) do hdr = hdr .. string.format(" %12s", "amp " .. label(s)) end
  lines[#lines + 1] = hdr
  for _, p in ipairs(b:points()) do
    local l = string.format("%5d %3s %12.6g %10.6g %8s", p.index, p.label, p.p, p.T, tostring(p.stable))
    for _, s in ipairs(states) do l = l .. string.format(" %12.6g", p.amp[s]) end
    lines[#lines + 1] = l
  end
  return table.concat(lines, "\n")
end

M.Branch = Branch
return M
