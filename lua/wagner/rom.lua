--- wagner.rom: recursive RBF-network aerodynamic reduced-order models (Zhang, Wang, Ye & Quan
-- 2012). The workflow of their Fig. 3: a full-order load solver (wagner.rom.wagner_loads, the
-- Leishman-Beddoes model wagner.rom.lb_loads, or the user's own CFD records read from CSV)
-- produces training records; rom.train fits a recursive network (NARX) to them; the network
-- is a load solver itself, an aerodynamics block that any Model couples to by the hybrid
-- multistep scheme (rom.simulate; core: wagner/couple.h); rom.sweep gives the LCO amplitude
-- and frequency against V*.
-- Everything runs on the aerodynamic time s = V t / b at a fixed step ds (wagner/rom.h).
local core = require "wagner.core"
local files = require "wagner.files"
local mat = core.mat

local rom = {}
for k, v in pairs(core.rom) do rom[k] = v end

local NARX, Loads = core.NARX, core.Loads
local SECTION_MT = { __name = "wagner.rom.Section" }
SECTION_MT.__index = SECTION_MT

local function err(fn, fmt, ...) error(fn .. ": " .. string.format(fmt, ...), 3) end

local function check_table(fn, t, argn, allowed)
  if type(t) ~= "table" then err(fn, "bad argument #%d (table expected, got %s)", argn, type(t)) end
  if allowed then
    local ok = {}
    for _, k in ipairs(allowed) do ok[k] = true end
    for k in pairs(t) do
      if not ok[k] then
        err(fn, "unknown option '%s' (allowed: %s)", tostring(k), table.concat(allowed, ", "))
      end
    end
  end
end

local function posint(fn, name, v, min)
  if math.type(v) ~= "integer" or v < (min or 1) then
    err(fn, "option '%s' must be an integer >= %d, got %s", name, min or 1, tostring(v))
  end
  return v
end

local function posnum(fn, name, v)
  if type(v) ~= "number" or not (v > 0) or v == math.huge then
    err(fn, "option '%s' must be a finite number > 0, got %s", name, tostring(v))
  end
  return v
end

-- {====================================================================== coupling a model

local function is_section(model)
  local k = model:info().kind
  return k == "section2" or k == "section3"
end

local function loads_names(nf)
  if nf == 2 then return { "cl", "cm" } end
  local t = {}
  for j = 1, nf do t[j] = "c" .. j end
  return t
end

--- rom.simulate{model =, loads =, p = | V = | U = | vstar =, rho =, elements = {...}, motion =,
--   load_map =, x0 =, steps =, names =, progress =} -> Trajectory on s = V t / bref
-- A discrete-time aerodynamics block (the load solver `loads` seen through the motion map
-- T = motion, nq x n, and the load map P = load_map, n x nf; defaults for a typical section:
-- wagner.rom.section_maps) coupled to the model's structure (M, B, K; the model's own
-- aerodynamics not used) and its nonlinear elements (those added with Model:add and
-- opts.elements, as Model:system takes them) by Zhang et al. (2012) Eq. (10) (wagner/couple.h).
-- The states are the model's coordinates and their rates d/ds, then the loads.
function rom.simulate(o)
  local fn = "wagner.rom.simulate"
  check_table(fn, o, 1, { "model", "loads", "p", "V", "U", "vstar", "rho", "elements", "motion",
    "load_map", "x0", "steps", "names", "progress" })
  local model = o.model
  if getmetatable(model) == nil or type(model.info) ~= "function" then
    err(fn, "option 'model' must be a wagner.Model, got %s", type(model))
  end
  local V = o.p or o.V or o.U or o.vstar
  posnum(fn, "p", V)
  local info = model:info()
  local T, P = o.motion, o.load_map
  if T == nil or P == nil then
    if not is_section(model) then
      err(fn, "options 'motion' (load inputs x coordinates) and 'load_map' (coordinates x loads) are required for a %s model", info.kind)
    end
    local T0, P0 = core.rom.section_maps(info.n, info.bref)
    T, P = T or T0, P or P0
  end
  local els = o.elements or {}
  local sys
  local ok, s = pcall(core.system, model, { elements = els, U = V, rho = o.rho })
  if ok then sys = s
  elseif #els > 0 then error((tostring(s):gsub("^wagner%.system", fn)), 2) end
  local nf = o.loads and o.loads.info and o.loads:info().outputs or 2
  local names = o.names
  if names == nil then
    names = {}
    local sn = sys and sys:names()
    for i = 1, info.n do names[i] = sn and sn[i] or ("q" .. i) end
    for i = 1, info.n do names[info.n + i] = sn and sn[info.n + i] or ("q" .. i .. "_dot") end
    for j, nm in ipairs(loads_names(nf)) do names[2 * info.n + j] = nm end
  end
  local x0 = o.x0
  if x0 ~= nil and getmetatable(x0) == nil and type(x0) == "table" and #x0 == 0 then
    -- named initial states {alpha = 0.1}
    local v = {}
    for i = 1, 2 * info.n do v[i] = x0[names[i]] or 0 end
    x0 = v
  end
  local tr = core.rom.couple_model { model = model, system = sys, loads = o.loads, T = T, P = P, V = V,
    rho = o.rho, x0 = x0, steps = o.steps, names = names, progress = o.progress }
  if sys then sys:close() end
  return tr
end

-- }======================================================================

-- {====================================================================== the section

local SECTION_KEYS = { "mu", "a", "x_alpha", "r_alpha", "omega_ratio", "zeta_h", "zeta_alpha" }

--- rom.section{mu =, a =, x_alpha =, r_alpha =, omega_ratio =, zeta_h =, zeta_alpha =}: the
-- nondimensional pitch-plunge section (b = 1, omega_alpha = 1, rho = 1: the speed is the
-- reduced velocity V*) as a wagner.model.section, for rom.sweep and friends
function rom.section(p)
  local fn = "wagner.rom.section"
  check_table(fn, p, 1, SECTION_KEYS)
  local s = {}
  for _, k in ipairs(SECTION_KEYS) do s[k] = p[k] end
  s.zeta_h, s.zeta_alpha = s.zeta_h or 0, s.zeta_alpha or 0
  local mp = { aero = "wagner" }
  for _, k in ipairs(SECTION_KEYS) do mp[k] = s[k] end
  local ok, m = pcall(core.model.section, mp)
  if not ok then error((tostring(m):gsub("wagner.model.section", fn)), 2) end
  s.model = m
  return setmetatable(s, SECTION_MT)
end

function SECTION_MT:params()
  local t = {}
  for _, k in ipairs(SECTION_KEYS) do t[k] = self[k] end
  return t
end

--- Section:matrices(vstar) -> A, B, N of x' = A x + B (C_l, C_m) + N r(q) on the time s, N for
-- springs r relative to the linear stiffness (wagner.rom.coupled_matrices gives the general form)
function SECTION_MT:matrices(vstar)
  local T, P = core.rom.section_maps(2, 1)
  local A, B, N = core.rom.coupled_matrices { model = self.model, loads = core.rom.wagner_loads { a = self.a, ds = 1 },
    T = T, P = P, V = vstar }
  local _, _, K = self.model:matrices()
  return A, B, -(N * K)
end

SECTION_MT.names = { "h", "alpha", "hdot", "alphadot", "cl", "cm" }

--- rom.section_matrices(params, vstar) -> A, B, N (deprecated: rom.section(params):matrices(vstar))
function rom.section_matrices(p, vstar)
  core.deprecated("wagner.rom.section_matrices", "wagner.rom.section_matrices", "wagner.rom.section(p):matrices")
  return rom.section(p):matrices(vstar)
end

local function x0_of(o)
  if o.x0 then return o.x0 end
  return { o.h0 or 0, o.alpha0 or 0, 0, 0 }
end

-- springs = {alpha = {[3] = beta}, h = {...}} as relative polynomial elements
local function spring_elements(fn, springs)
  check_table(fn, springs, 1, { "h", "alpha" })
  local els = {}
  for _, dof in ipairs { "h", "alpha" } do
    local c = springs[dof]
    if c ~= nil then
      if type(c) ~= "table" then err(fn, "springs.%s must be a table {[power] = coefficient}, got %s", dof, type(c)) end
      local k, top = { 0 }, 1
      for pw, v in pairs(c) do
        if math.type(pw) ~= "integer" or pw < 2 or pw > 5 then
          err(fn, "springs.%s: powers must be integers 2..5, got %s", dof, tostring(pw))
        end
        if type(v) ~= "number" or v ~= v or v == math.huge or v == -math.huge then
          err(fn, "springs.%s[%d] must be a finite number, got %s", dof, pw, tostring(v))
        end
        top = math.max(top, pw)
      end
      for pw = 2, top do k[pw] = c[pw] or 0 end
      if top > 1 then els[#els + 1] = core.nl.poly { dof = dof, k = k, relative = true } end
    end
  end
  return els
end

--- Section:simulate{p = | vstar =, loads =, steps =, x0 = | alpha0 =, h0 =, springs =, elements =,
-- progress =} -> Trajectory on s with h (h/b), alpha, hdot, alphadot (rates d/ds), cl, cm.
-- springs = {alpha = {[3] = beta}, h = {...}}: polynomial springs (powers 2..5) relative to the
-- linear stiffness, K_alpha (alpha + beta alpha^3) as in Lee et al. (wagner.nl.poly elements
-- with relative = true); elements: any further wagner.nl elements. Runs rom.simulate.
function SECTION_MT:simulate(o)
  local fn = "Section:simulate"
  check_table(fn, o, 1, { "p", "vstar", "loads", "steps", "x0", "alpha0", "h0", "springs", "elements", "progress" })
  local els = {}
  if o.springs ~= nil then els = spring_elements(fn, o.springs) end
  for _, e in ipairs(o.elements or {}) do els[#els + 1] = e end
  local ok, tr = pcall(rom.simulate, { model = self.model, p = o.p or o.vstar, loads = o.loads, steps = o.steps,
    x0 = x0_of(o), elements = els, names = SECTION_MT.names, progress = o.progress })
  if not ok then error((tostring(tr):gsub("wagner%.rom%.simulate", fn):gsub("wagner%.rom%.couple_model", fn)), 2) end
  return tr
end

-- }======================================================================

-- {====================================================================== analysis of responses

--- rom.growth_rate(traj [, state = "alpha", from = 0.25]) -> sigma per unit s: the least-squares
-- slope of log(half peak-to-peak amplitude) of successive cycles of the state after the
-- fraction `from` of the record (peak-to-trough, so a static offset does not count as a
-- persistent oscillation); cycles below 1e-9 of the record's largest swing are noise and left out.
function rom.growth_rate(tr, state, from)
  state = state or "alpha"
  local x = tr:get(state)
  local n = x:nrows()
  local t = tr:times()
  local big = 0
  for k = 1, n do big = math.max(big, math.abs(x(k))) end
  local k0 = math.max(2, math.floor(n * (from or 0.25)))
  local sx, sy, sxx, sxy, np = 0, 0, 0, 0, 0
  local lastmax, lastt
  for k = k0, n - 1 do
    local a, b, c = x(k - 1), x(k), x(k + 1)
    if b > a and b >= c then lastmax, lastt = b, t(k)
    elseif b < a and b <= c and lastmax then
      local amp = 0.5 * (lastmax - b)
      if amp > 1e-9 * big then
        local s, y = 0.5 * (lastt + t(k)), math.log(amp)
        sx, sy, sxx, sxy, np = sx + s, sy + y, sxx + s * s, sxy + s * y, np + 1
      end
      lastmax = nil
    end
  end
  if np < 3 then return 0 / 0 end
  return (np * sxy - sx * sy) / (np * sxx - sx * sx)
end

--- rom.lco(traj, vstar [, opts]) -> {kind, amp_h, amp_alpha, freq_ratio, mean_alpha, period_s}
-- freq_ratio = omega / omega_alpha = 2 pi f_s V* (f_s cycles per unit s). opts as Trajectory:lco.
function rom.lco(tr, vstar, opts)
  local r = tr:lco(opts or { state = "alpha" })
  return {
    kind = r.kind, amp_h = r.amp.h, amp_alpha = r.amp.alpha, mean_alpha = r.mean.alpha,
    period_s = r.period, freq_ratio = (r.freq or 0 / 0) * 2 * math.pi * vstar, reason = r.reason,
  }
end

--- rom.sweep{section =, loads =, vstars = {...}, steps =, x0 = | alpha0 =, t_skip =, progress =}
-- LCO amplitude and frequency against V*: one coupled run per V* from the same initial state.
-- Returns rows {vstar, kind, amp_h, amp_alpha, freq_ratio, mean_alpha} and the elapsed seconds.
function rom.sweep(o)
  local fn = "wagner.rom.sweep"
  check_table(fn, o, 1, { "section", "loads", "vstars", "steps", "x0", "alpha0", "h0", "t_skip",
    "progress", "tol", "npeaks", "springs" })
  if getmetatable(o.section) ~= SECTION_MT then err(fn, "option 'section' must be a wagner.rom.section") end
  if type(o.vstars) ~= "table" or #o.vstars == 0 then err(fn, "option 'vstars' must be a non-empty list") end
  posint(fn, "steps", o.steps)
  local t0 = core.walltime()
  local rows = {}
  local tty = o.progress ~= false and core.stderr_isatty()
  rom._interrupted = nil
  for i, v in ipairs(o.vstars) do
    -- a Ctrl-C may land in the C coupling (which returns the part computed, status
    -- "interrupted") or in this Lua code (the executable's hook raises "interrupted!"): either
    -- way the finished rows are kept in wagner.rom.interrupted()
    local ok, e = pcall(function()
      local tr = o.section:simulate { vstar = v, loads = o.loads, steps = o.steps, x0 = o.x0,
        alpha0 = o.alpha0, h0 = o.h0, springs = o.springs, progress = false }
      local status = tr:status()
      if status == "interrupted" then
        tr:close()
        return "interrupted"
      end
      local lopts = { state = "alpha", tol = o.tol or 1e-3, npeaks = o.npeaks }
      if o.t_skip then lopts.t_skip = o.t_skip * tr:times()(#tr) end
      local r = rom.lco(tr, v, lopts)
      rows[#rows + 1] = { p = v, vstar = v, kind = r.kind, amp_h = r.amp_h, amp_alpha = r.amp_alpha,
        freq_ratio = r.freq_ratio, mean_alpha = r.mean_alpha }
      tr:close()
    end)
    if (ok and e == "interrupted") or (not ok and tostring(e):find("interrupted", 1, true)) then
      if tty then io.stderr:write("\n") end
      rom._interrupted = rows
      err(fn, "interrupted at V* = %g (point %d of %d); the %d finished rows are in wagner.rom.interrupted()",
        v, i, #o.vstars, #rows)
    elseif not ok then
      error(e, 0)
    end
    if tty then io.stderr:write(string.format("\r%s: V* %d of %d", fn, i, #o.vstars)) end
  end
  if tty then io.stderr:write("\r" .. string.rep(" ", 40) .. "\r") end
  return rows, core.walltime() - t0
end

--- rom.flutter_speed{section =, loads =, lo =, hi =, steps =, alpha0 =, tol = 1e-4}
-- The V* where the coupled free response changes from decaying to growing, by bisection on the
-- sign of rom.growth_rate (lo must decay, hi grow; a response that has decayed to round-off
-- within the record counts as decaying).
function rom.flutter_speed(o)
  local fn = "wagner.rom.flutter_speed"
  check_table(fn, o, 1, { "section", "loads", "lo", "hi", "steps", "alpha0", "tol" })
  local lo, hi = posnum(fn, "lo", o.lo), posnum(fn, "hi", o.hi)
  local function rate(v)
    local tr = o.section:simulate { vstar = v, loads = o.loads, steps = o.steps,
      alpha0 = o.alpha0 or 0.01, progress = false }
    local g = rom.growth_rate(tr)
    tr:close()
    if g ~= g then return -math.huge end -- decayed to round-off: damped
    return g
  end
  local glo, ghi = rate(lo), rate(hi)
  if not (glo < 0 and ghi > 0) then
    err(fn, "the response must decay at lo and grow at hi (growth rates %.4g at V* = %g, %.4g at V* = %g)",
      glo, lo, ghi, hi)
  end
  local tol = o.tol or 1e-4
  while hi - lo > tol * hi do
    local mid = 0.5 * (lo + hi)
    if rate(mid) > 0 then hi = mid else lo = mid end
  end
  return 0.5 * (lo + hi)
end

-- }======================================================================

-- {====================================================================== training data

local function columns_of(fn, names, list, what)
  local idx = {}
  for i, c in ipairs(list) do
    if math.type(c) == "integer" then idx[i] = c
    else
      for j, nm in ipairs(names or {}) do if nm == c then idx[i] = j end end
      if not idx[i] then err(fn, "%s column '%s' not found (have: %s)", what, tostring(c),
        table.concat(names or {}, ", ")) end
    end
  end
  return idx
end

local function pick(A, cols, k0, k1)
  local B = mat.zeros(k1 - k0 + 1, #cols)
  for i = k0, k1 do
    for j, c in ipairs(cols) do B:set(i - k0 + 1, j, A(i, c)) end
  end
  return B
end

--- rom.record(traj, {u = {"h", "alpha"}, y = {"cl", "cm"}, from =, to =, rates =}) -> record
-- A training record {u =, y =, ds =, rates =} from any trajectory on a uniform grid (column
-- names or numbers). rates = true: the default inputs are h, alpha, hdot, alphadot and the
-- record says its inputs are (q, q').
function rom.record(tr, o)
  local fn = "wagner.rom.record"
  o = o or {}
  check_table(fn, o, 2, { "u", "y", "from", "to", "rates" })
  local X, t = tr:states(), tr:times()
  local names = tr:names()
  local udef = o.rates and { "h", "alpha", "hdot", "alphadot" } or { "h", "alpha" }
  local u = columns_of(fn, names, o.u or udef, "input")
  local y = columns_of(fn, names, o.y or { #names - 1, #names }, "output")
  local n = X:nrows()
  local k0, k1 = o.from or 1, o.to or n
  if math.type(k0) ~= "integer" or math.type(k1) ~= "integer" or k0 < 1 or k1 > n then
    err(fn, "options 'from' and 'to' must be sample numbers in 1..%d, got %s and %s", n, tostring(k0), tostring(k1))
  end
  if k1 - k0 < 3 then err(fn, "the record needs at least 4 samples, got %d (from %d to %d)", k1 - k0 + 1, k0, k1) end
  local ds = t(k0 + 1) - t(k0)
  for k = k0 + 1, k1 - 1 do
    if math.abs((t(k + 1) - t(k)) - ds) > 1e-9 * math.max(1, math.abs(t(k))) then
      err(fn, "the trajectory is not uniformly sampled (steps %.17g and %.17g at samples %d, %d)",
        ds, t(k + 1) - t(k), k0, k)
    end
  end
  return { u = pick(X, u, k0, k1), y = pick(X, y, k0, k1), ds = ds, rates = o.rates or false }
end

--- rom.read_csv(path, {u = {...}, y = {...}, ds =, rates =}) -> record. Columns by number, or
-- by name when the first line is a header; ds is the sample spacing in semi-chords (required);
-- rates = true when the input columns are q followed by q'.
function rom.read_csv(path, o)
  local fn = "wagner.rom.read_csv"
  check_table(fn, o, 2, { "u", "y", "ds", "rates" })
  posnum(fn, "ds", o.ds)
  local f, e = io.open(path, "r")
  if not f then err(fn, "cannot open '%s': %s", tostring(path), tostring(e)) end
  local first = f:read("l") or ""
  f:close()
  local names
  if not first:find("%d") or first:find("%a%a") then
    names = {}
    for nm in first:gmatch("[^,;%s]+") do names[#names + 1] = nm end
  end
  local A = core.io.csv.read(path)
  local u = columns_of(fn, names, o.u, "input")
  local y = columns_of(fn, names, o.y, "output")
  for _, c in ipairs(u) do if c < 1 or c > A:ncols() then err(fn, "input column %d out of 1..%d", c, A:ncols()) end end
  for _, c in ipairs(y) do if c < 1 or c > A:ncols() then err(fn, "output column %d out of 1..%d", c, A:ncols()) end end
  if o.rates and #u % 2 ~= 0 then err(fn, "with rates the inputs are q then q': give an even number of input columns, got %d", #u) end
  return { u = pick(A, u, 1, A:nrows()), y = pick(A, y, 1, A:nrows()), ds = o.ds, rates = o.rates or false }
end

--- rom.self_excited{section =, loads =, sub = {vstar =, alpha0 =, steps =}, sup = {..., stop_alpha =}}
-- The training signal of seed Sec. IV.B: a response decaying at a subcritical V* from a large
-- initial perturbation and one growing at a supercritical V* from a small one. Returns the two
-- records (train on both: regressors never straddle them) and the two trajectories.
function rom.self_excited(o)
  local fn = "wagner.rom.self_excited"
  check_table(fn, o, 1, { "section", "loads", "sub", "sup", "rates" })
  local rates = o.rates ~= false
  local recs, trs = {}, {}
  for _, key in ipairs { "sub", "sup" } do
    local c = o[key]
    if c ~= nil then
      check_table(fn, c, 1, { "p", "vstar", "alpha0", "h0", "x0", "steps", "stop_alpha" })
      local v = c.p or c.vstar
      local tr = o.section:simulate { p = v, loads = o.loads, steps = c.steps,
        alpha0 = c.alpha0, h0 = c.h0, x0 = c.x0 }
      if tr:status() == "interrupted" then err(fn, "interrupted") end
      local last = #tr
      if c.stop_alpha then
        -- a growing response is cut where |alpha| first exceeds stop_alpha: the record should
        -- cover the amplitudes of interest, not the overflow of an unbounded linear response
        posnum(fn, "stop_alpha", c.stop_alpha)
        local a = tr:get("alpha")
        for k = 1, last do
          if math.abs(a(k)) > c.stop_alpha then last = k; break end
        end
      end
      local rec = rom.record(tr, { y = { "cl", "cm" }, to = last, rates = rates })
      rec.source = { kind = "self-excited " .. key .. "critical", p = v, vstar = v, alpha0 = c.alpha0 or 0,
        h0 = c.h0 or 0, steps = rec.u:nrows() - 1, loads = o.loads:info().kind }
      recs[#recs + 1] = rec
      trs[#trs + 1] = tr
    end
  end
  if #recs == 0 then err(fn, "give at least one of sub and sup") end
  return recs, trs
end

rom.signals = {}

local function nsteps_of(fn, o) return posint(fn, "n", o.n, 4) end

--- rom.signals.multisine{n =, ds =, amp =, kmax =, components = 12, seed = 1} -> n x 1
-- Schroeder-phased sum of equal-amplitude sines at reduced frequencies k_j = j kmax / J
-- (k per unit s), scaled to peak amplitude amp.
function rom.signals.multisine(o)
  local fn = "wagner.rom.signals.multisine"
  check_table(fn, o, 1, { "n", "ds", "amp", "kmax", "components" })
  local n, ds, amp, kmax = nsteps_of(fn, o), posnum(fn, "ds", o.ds), posnum(fn, "amp", o.amp), posnum(fn, "kmax", o.kmax)
  local J = o.components or 12
  posint(fn, "components", J)
  local v, peak = {}, 0
  for k = 1, n do
    local s, x = (k - 1) * ds, 0
    for j = 1, J do
      local ph = -math.pi * j * (j - 1) / J -- Schroeder phases: low crest factor
      x = x + math.sin(j * kmax / J * s + ph)
    end
    v[k] = x
    peak = math.max(peak, math.abs(x))
  end
  for k = 1, n do v[k] = amp * v[k] / peak end
  return mat.new(v)
end

--- rom.signals.chirp{n =, ds =, amp =, k0 =, k1 =} -> n x 1: amp sin(phase), the reduced
-- frequency rising linearly from k0 to k1 over the record.
function rom.signals.chirp(o)
  local fn = "wagner.rom.signals.chirp"
  check_table(fn, o, 1, { "n", "ds", "amp", "k0", "k1" })
  local n, ds, amp = nsteps_of(fn, o), posnum(fn, "ds", o.ds), posnum(fn, "amp", o.amp)
  local k0, k1 = posnum(fn, "k0", o.k0), posnum(fn, "k1", o.k1)
  local S, v = (n - 1) * ds, {}
  for k = 1, n do
    local s = (k - 1) * ds
    v[k] = amp * math.sin(k0 * s + 0.5 * (k1 - k0) * s * s / S)
  end
  return mat.new(v)
end

--- rom.signals.s3211{n =, ds =, amp =, unit =} -> n x 1: the 3-2-1-1 multistep (+3, -2, +1,
-- -1 units of `unit` semi-chords each), zero after it, smoothed over one step at each switch.
function rom.signals.s3211(o)
  local fn = "wagner.rom.signals.s3211"
  check_table(fn, o, 1, { "n", "ds", "amp", "unit" })
  local n, ds, amp, unit = nsteps_of(fn, o), posnum(fn, "ds", o.ds), posnum(fn, "amp", o.amp), posnum(fn, "unit", o.unit)
  local ends, lev = { 3, 5, 6, 7 }, { 1, -1, 1, -1 }
  local v = {}
  for k = 1, n do
    local s = (k - 1) * ds / unit
    local x = 0
    for i = 1, 4 do
      if s < ends[i] then x = lev[i]; break end
    end
    v[k] = amp * x
  end
  return mat.new(v)
end

--- rom.forced(loads, Q [, {rates = true, Qd =}]) -> record: the load solver driven by the
-- prescribed motion Q (rows at the solver's step; columns h/b, alpha for a section); the rates
-- are Qd or second-order differences of Q, and part of the inputs when rates is true.
function rom.forced(loads, Q, o)
  o = o or {}
  check_table("wagner.rom.forced", o, 3, { "rates", "Qd" })
  local F, R = loads:drive(Q, o.Qd)
  local rates = o.rates ~= false
  return { u = rates and mat.hcat(Q, R) or Q, y = F, ds = loads:info().ds, rates = rates }
end

-- }======================================================================

-- {====================================================================== training

local function relrms(P, Y, d)
  -- per output: RMS(P - Y) / RMS(Y - mean Y), samples after the first d
  local out = {}
  for j = 1, Y:ncols() do
    local n, m = 0, 0
    for k = d + 1, Y:nrows() do m = m + Y(k, j); n = n + 1 end
    m = m / n
    local e2, s2 = 0, 0
    for k = d + 1, Y:nrows() do
      local y = Y(k, j)
      e2 = e2 + (P(k, j) - y) ^ 2
      s2 = s2 + (y - m) ^ 2
    end
    local r = math.sqrt(e2 / math.max(s2, 1e-300))
    if r ~= r then r = math.huge end
    out[j] = r
  end
  return out
end

--- NARX:error(records [, {onestep = false}]) -> e, per_output: the relative RMS error
-- RMS(yp - y) / RMS(y - mean y) of the free-run (default) or one-step-ahead prediction, the
-- maximum over outputs and records, and per output (maximum over records).
function NARX:error(records, o)
  local info = self:info()
  local d = math.max(info.m, info.n)
  local per = {}
  for j = 1, info.outputs do per[j] = 0 end
  for _, r in ipairs(records) do
    local ok, P = pcall(self.predict, self, r.u, r.y, { onestep = o and o.onestep or false })
    local e = ok and relrms(P, r.y, d) or nil
    for j = 1, info.outputs do per[j] = math.max(per[j], e and e[j] or math.huge) end
  end
  local worst = 0
  for j = 1, info.outputs do worst = math.max(worst, per[j]) end
  return worst, per
end

-- training metadata of the networks rom.train made (weak keys: it goes with the network)
local training_of = setmetatable({}, { __mode = "k" })

--- rom.training(net) -> the training metadata of a network from rom.train (or a loaded file)
function rom.training(net) return training_of[net] end

local TRAIN_KEYS = { "records", "m", "n", "ds", "linear", "rates", "validation", "select", "sigma",
  "sigmas", "lambda", "method", "centres", "seed", "bias", "normalize", "rcond", "progress" }

--- The closed-loop error of a network as a load solver: max over the reference rows of the
-- relative errors of amp_alpha, amp_h and freq_ratio of the coupled LCO (math.huge when the
-- coupled run fails, e.g. blows up). sel = {section =, reference = rows of rom.sweep on the
-- full-order model, steps =, alpha0 =, x0 =, t_skip =}.
function rom.lco_error(net, sel)
  local vs = {}
  for i, r in ipairs(sel.reference) do vs[i] = r.vstar end
  local ok, rows = pcall(rom.sweep, { section = sel.section, loads = net:loads(), vstars = vs,
    steps = sel.steps, alpha0 = sel.alpha0, x0 = sel.x0, t_skip = sel.t_skip, progress = false })
  if not ok then
    -- a run that blows up scores as the worst candidate; Ctrl-C stops the training
    if tostring(rows):find("interrupted", 1, true) then error(rows, 0) end
    return math.huge
  end
  local worst = 0
  for i, r in ipairs(sel.reference) do
    local q = rows[i]
    for _, k in ipairs { "amp_alpha", "amp_h", "freq_ratio" } do
      local e = math.abs(q[k] / r[k] - 1)
      if e ~= e then e = math.huge end
      worst = math.max(worst, e)
    end
  end
  return worst
end

--- rom.train{records =, m =, n =, ds =, validation =, select =, sigma = "auto", sigmas =,
--   linear = "auto", lambda =, method =, centres =, seed =, rates =} -> NARX, report
-- sigma = "auto" (the default) trains one network per candidate spread (sigmas, normalised
-- units; default {0.5, 1, 2, 4, 8, 16}) and keeps the best; linear = "auto" (the default)
-- tries the network with and without its linear (ARX) part. "Best" is the smallest error on
-- held-out data: with select = {section =, reference =, steps =, alpha0 =, t_skip =} the
-- closed-loop LCO error of rom.lco_error (the reference rows from rom.sweep of the full-order
-- model at validation speeds); otherwise the free-run error on the validation records (the
-- training records when none are given). sigma = "seed" is the seed's d_max / sqrt(2 m).
-- report = {sigma =, linear =, error =, candidates = {{sigma =, linear =, error =}, ...}}.
function rom.train(o)
  local fn = "wagner.rom.train"
  check_table(fn, o, 1, TRAIN_KEYS)
  if type(o.records) ~= "table" or #o.records == 0 then err(fn, "option 'records' must be a non-empty list of records") end
  local ds = o.ds or o.records[1].ds
  if ds == nil then err(fn, "option 'ds' is required (the records carry none)") end
  for i, r in ipairs(o.records) do
    if r.ds and math.abs(r.ds - ds) > 1e-9 * ds then
      err(fn, "record %d was sampled at ds = %.17g, the network's step is %.17g", i, r.ds, ds)
    end
  end
  local rates = o.rates
  if rates == nil then rates = o.records[1].rates or false end
  for i, r in ipairs(o.records) do
    if (r.rates or false) ~= rates then
      err(fn, "record %d %s rates among its inputs, the network %s", i, r.rates and "has" or "has no",
        rates and "takes them" or "does not")
    end
  end
  if o.select ~= nil then
    check_table(fn, o.select, 1, { "section", "reference", "steps", "alpha0", "x0", "t_skip" })
    if type(o.select.reference) ~= "table" or #o.select.reference == 0 then
      err(fn, "option 'select' needs reference rows (from wagner.rom.sweep of the full-order model)")
    end
  end
  local base = { m = o.m, n = o.n, ds = ds, rates = rates, lambda = o.lambda, method = o.method,
    centres = o.centres, seed = o.seed, bias = o.bias, normalize = o.normalize, rcond = o.rcond }
  local val = o.validation or o.records
  local function score(net)
    if o.select then return rom.lco_error(net, o.select) end
    return net:error(val)
  end
  local function fit(sigma, linear)
    local opts = {}
    for k, v in pairs(base) do opts[k] = v end
    opts.sigma, opts.linear = sigma or nil, linear
    return core.rom.narx_train(o.records, opts)
  end
  local sigmas
  if o.sigma == nil or o.sigma == "auto" then sigmas = o.sigmas or { 0.5, 1, 2, 4, 8, 16 }
  elseif o.sigma == "seed" then sigmas = { false } -- no sigma: the network's d_max / sqrt(2 m)
  elseif type(o.sigma) == "number" then sigmas = { o.sigma }
  else err(fn, "option 'sigma' must be a number, \"auto\" or \"seed\", got %s", tostring(o.sigma)) end
  local linears
  if o.linear == nil or o.linear == "auto" then linears = { true, false }
  elseif type(o.linear) == "boolean" then linears = { o.linear }
  else err(fn, "option 'linear' must be true, false or \"auto\", got %s", tostring(o.linear)) end
  local best, bestnet, rep = math.huge, nil, { candidates = {} }
  local cands = {}
  for _, lin in ipairs(linears) do
    for _, sg in ipairs(sigmas) do cands[#cands + 1] = { sigma = sg, linear = lin } end
  end
  require("wagner.rbf").sweep { fn = fn, candidates = cands, progress = o.progress,
    label = function(c) return string.format("sigma %s, linear %s", tostring(c.sigma or "seed"), tostring(c.linear)) end,
    fit = function(c) return fit(c.sigma, c.linear) end,
    score = function(net, c)
      local e = score(net)
      local row = { sigma = net:info().sigma, linear = c.linear, error = e }
      rep.candidates[#rep.candidates + 1] = row
      if e < best or bestnet == nil then
        if bestnet then bestnet:close() end
        best, bestnet, rep.sigma, rep.linear = e, net, row.sigma, c.linear
        return { keep_net = true }
      end
      return {}
    end }
  rep.error = best
  -- what the network came from, saved with it by NARX:save (metadata.training)
  local sources = {}
  for i, r in ipairs(o.records) do
    sources[i] = r.source or { kind = "record", samples = r.u:nrows() }
  end
  local info = bestnet:info()
  training_of[bestnet] = { records = sources, m = info.m, n = info.n, ds = info.ds, sigma = rep.sigma,
    linear = rep.linear, rates = info.rates, centres = info.centres, method = info.method,
    lambda = info.lambda, score = o.select and "closed-loop LCO error" or "free-run error",
    error = best, select_vstars = o.select and (function()
      local v = {}
      for j, r in ipairs(o.select.reference) do v[j] = r.vstar end
      return v
    end)() or nil }
  return bestnet, rep
end

--- rom.select_orders{records =, validation =, m = {0, 1, 2, 3}, n = {1, 2, 3, 4}, ...train opts}
-- -> best {m =, n =, error =, sigma =, linear =}, table of all: the delay orders with the
-- smallest error on held-out data (validation records or select, as in rom.train; seed Sec.
-- IV.A's error minimisation).
function rom.select_orders(o)
  local fn = "wagner.rom.select_orders"
  check_table(fn, o, 1, TRAIN_KEYS)
  if o.validation == nil and o.select == nil then
    err(fn, "option 'validation' (held-out records) or 'select' (reference LCOs) is required")
  end
  local ms, ns = o.m or { 0, 1, 2, 3 }, o.n or { 1, 2, 3, 4 }
  local all, best = {}, { error = math.huge }
  for _, m in ipairs(ms) do
    for _, n in ipairs(ns) do
      local t = {}
      for k, v in pairs(o) do t[k] = v end
      t.m, t.n, t.progress = m, n, false
      local net, rep = rom.train(t)
      all[#all + 1] = { m = m, n = n, error = rep.error, sigma = rep.sigma, linear = rep.linear }
      if rep.error < best.error then
        best = { m = m, n = n, error = rep.error, sigma = rep.sigma, linear = rep.linear }
      end
      net:close()
    end
  end
  return best, all
end

-- }======================================================================

-- {====================================================================== the whole workflow

--- rom.workflow{section =, loads =, train = {sub =, sup =}, network = {m =, n =, ...},
--   select_vstars =, sweep_vstars =, sweep = {steps =, alpha0 =, t_skip =}} -> result
-- Zhang et al. 2012 Fig. 3 in one call: the full-order sweep, the self-excited training signal, the
-- network trained and selected on the closed-loop LCOs at select_vstars (whose full-order LCOs
-- count as training cost), and the ROM sweep. result = {full = rows, rom = rows, net =,
-- report =, records =, full_seconds =, train_seconds =, rom_seconds =, max_amp_error =,
-- max_freq_error =}; the errors are the largest relative errors of the pitch and plunge LCO
-- amplitudes and of the frequency over sweep_vstars.
function rom.workflow(o)
  local fn = "wagner.rom.workflow"
  check_table(fn, o, 1, { "section", "loads", "train", "network", "select_vstars", "sweep_vstars", "sweep" })
  local sw = o.sweep or {}
  local full, full_seconds = rom.sweep { section = o.section, loads = o.loads, vstars = o.sweep_vstars,
    steps = sw.steps, alpha0 = sw.alpha0, t_skip = sw.t_skip }
  local t0 = core.walltime()
  local recs = rom.self_excited { section = o.section, loads = o.loads, sub = o.train.sub, sup = o.train.sup }
  local nw = {}
  for k, v in pairs(o.network or {}) do nw[k] = v end
  nw.records = recs
  if o.select_vstars then
    local ref = rom.sweep { section = o.section, loads = o.loads, vstars = o.select_vstars,
      steps = sw.steps, alpha0 = sw.alpha0, t_skip = sw.t_skip }
    nw.select = { section = o.section, reference = ref, steps = sw.steps, alpha0 = sw.alpha0, t_skip = sw.t_skip }
  end
  local net, rep = rom.train(nw)
  local train_seconds = core.walltime() - t0
  local rrows, rom_seconds = rom.sweep { section = o.section, loads = net:loads(), vstars = o.sweep_vstars,
    steps = sw.steps, alpha0 = sw.alpha0, t_skip = sw.t_skip }
  local ea, ef = 0, 0
  for i, a in ipairs(full) do
    local b = rrows[i]
    ea = math.max(ea, math.abs(b.amp_alpha / a.amp_alpha - 1), math.abs(b.amp_h / a.amp_h - 1))
    ef = math.max(ef, math.abs(b.freq_ratio / a.freq_ratio - 1))
  end
  return { full = full, rom = rrows, net = net, report = rep, records = recs, full_seconds = full_seconds,
    train_seconds = train_seconds, rom_seconds = rom_seconds, max_amp_error = ea, max_freq_error = ef }
end

-- }======================================================================

-- {====================================================================== files

rom.FORMAT, rom.VERSION = "wagner-rom", 1

--- NARX:to_table([metadata]) -> the plain table of the wagner-rom format; metadata.training is
-- filled from rom.train's record of the training (records and their speeds, delays, spread,
-- step, selection) unless the caller gives one.
function NARX:to_table(meta)
  local i = self:info()
  local m = {}
  for k, v in pairs(meta or {}) do m[k] = v end
  if m.training == nil then m.training = training_of[self] end
  meta = m
  return { format = rom.FORMAT, version = rom.VERSION,
    narx = { inputs = i.inputs, outputs = i.outputs, m = i.m, n = i.n, ds = i.ds, samples = i.samples,
      linear = self:linear_part(), rates = i.rates },
    network = self:network_table(), metadata = meta or {} }
end

--- rom.narx_from_table(network_table, narx_fields) -> NARX (deprecated: rom.from_table of the
-- whole wagner-rom table)
function rom.narx_from_table(net, fields)
  core.deprecated("wagner.rom.narx_from_table", "wagner.rom.narx_from_table", "wagner.rom.from_table")
  return core.rom.narx_from_table(net, fields)
end

--- rom.from_table(t) -> NARX, metadata
function rom.from_table(t)
  local fn = "wagner.rom.from_table"
  if type(t) ~= "table" then err(fn, "bad argument #1 (table expected, got %s)", type(t)) end
  if t.format ~= rom.FORMAT then err(fn, "not a %s table (format = %s)", rom.FORMAT, tostring(t.format)) end
  if math.type(t.version) ~= "integer" or t.version < 1 or t.version > rom.VERSION then
    err(fn, "unsupported version %s (this Wagner reads 1..%d)", tostring(t.version), rom.VERSION)
  end
  if type(t.narx) ~= "table" or type(t.network) ~= "table" then err(fn, "fields 'narx' and 'network' are required") end
  local net = core.rom.narx_from_table(t.network, t.narx)
  local meta = t.metadata or {}
  if type(meta.training) == "table" then training_of[net] = meta.training end
  return net, meta
end

--- NARX:save(path [, metadata]): writes the network as JSON (exact doubles)
function NARX:save(path, meta)
  files.write(path, require("wagner.json").encode(self:to_table(meta)) .. "\n", "NARX:save")
end

--- rom.load(path) -> NARX, metadata
function rom.load(path)
  return rom.from_table(files.read_json(path, "wagner.rom.load"))
end

-- }======================================================================

--- rom.interrupted() -> the rows an interrupted rom.sweep had finished
function rom.interrupted() return rom._interrupted end

rom.Section = SECTION_MT
return rom
