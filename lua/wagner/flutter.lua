--- wagner.flutter: p, p-k (PK, PKNL) and k flutter analyses, and their result object.
-- The solvers are C (engine/flutter/flutter.c, wagner/flutter.h); this layer builds the flight
-- path from the user's options (speeds, dynamic pressures, altitudes with the standard
-- atmosphere, matched points, or a Nastran-like deck) and wraps the result.
local core = require "wagner.core"
local json = require "wagner.json"
local check = require "wagner.check"
local files = require "wagner.files"

local flutter = {}
local atmosphere = {}

local TWO_PI = 2 * math.pi

--- atmosphere.isa(h) -> {h, T, p, rho, a}: the ISA at geopotential altitude h (m).
atmosphere.isa = core.atmosphere.isa

-- {=== helpers

-- Errors are raised without a position inside this module (check.fail); the public functions
-- re-raise them at the caller's line (check.entry).
local fail, entry = check.fail, check.entry

local function tolist(x, what, fn) return check.numbers(fn, x, what, 0) end

local function check_keys(t, allowed, fn) check.options(fn, t, 2, allowed, 0) end

local solver_opts = { nmodes = true, max_iter = true, tol = true, k_min = true, corr_min = true,
                      max_refine = true, cross_tol = true, partial = true, strict = true }
local lua_opts = { warn = true } -- read here, not passed to the solver
local path_opts = { V = true, q = true, rho = true, mach = true, altitude = true, points = true, k = true }

-- The flight path {V =, rho =, mach =} from the options (see the reference of wagner.flutter.pk).
local function build_path(model, o, fn)
  local rho0 = model:info().rho
  if o.points then
    if o.V or o.q or o.altitude then fail(fn, "give either 'points' or V/q/altitude, not both") end
    local V, rho, mach = {}, {}, {}
    for i, p in ipairs(o.points) do
      if type(p) ~= "table" then fail(fn, "points[%d] must be a table {V =, rho =, mach =}", i) end
      V[i] = p.V or p[1]
      rho[i] = p.rho or p[2] or rho0
      mach[i] = p.mach or p[3] or 0
      if type(V[i]) ~= "number" then fail(fn, "points[%d].V must be a number", i) end
    end
    return { V = V, rho = rho, mach = mach }
  end
  if o.altitude then
    local hs = tolist(o.altitude, "altitude", fn)
    local V, rho, mach = {}, {}, {}
    local Vfix = o.V and tolist(o.V, "V", fn)
    local Mfix = o.mach and tolist(o.mach, "mach", fn)
    if Vfix and #Vfix ~= 1 then fail(fn, "with 'altitude', V must be one speed (got %d)", #Vfix) end
    if Mfix and #Mfix ~= 1 then fail(fn, "with 'altitude', mach must be one Mach number (got %d)", #Mfix) end
    if not Vfix and not Mfix then fail(fn, "with 'altitude', give the Mach number (or one speed V)") end
    for i, h in ipairs(hs) do
      local atm = atmosphere.isa(h)
      rho[i] = atm.rho
      if Vfix then
        V[i] = Vfix[1]
        mach[i] = Mfix and Mfix[1] or Vfix[1] / atm.a
      else
        mach[i] = Mfix[1]
        V[i] = Mfix[1] * atm.a
      end
    end
    return { V = V, rho = rho, mach = mach }
  end
  local rho = o.rho or rho0
  if type(rho) ~= "number" then fail(fn, "'rho' must be one density (kg/m^3) unless 'points' are given") end
  if not (rho > 0) then fail(fn, "'rho' must be > 0, got %g", rho) end
  local mach = o.mach or 0
  if type(mach) ~= "number" then fail(fn, "'mach' must be one Mach number unless 'points' are given") end
  local V
  if o.V and o.q then fail(fn, "give either speeds 'V' or dynamic pressures 'q', not both") end
  if o.V then
    V = tolist(o.V, "V", fn)
  elseif o.q then
    V = {}
    for i, q in ipairs(tolist(o.q, "q", fn)) do
      if q < 0 then fail(fn, "q[%d] must be >= 0, got %g", i, q) end
      V[i] = math.sqrt(2 * q / rho)
    end
  else
    fail(fn, "give the flight path: V = speeds, q = dynamic pressures, altitude = ..., or points = {...}")
  end
  local R, M = {}, {}
  for i = 1, #V do R[i], M[i] = rho, mach end
  return { V = V, rho = R, mach = M }
end

-- }===

-- {=== the result object

local Result = {}
Result.__index = Result
Result.__name = "wagner.FlutterResult"
debug.getregistry()["wagner.FlutterResult"] = Result -- so help() and the reference find it

-- The roots that are already unstable at the first point of a p or p-k path: flutter (or
-- divergence) lies below the path's start, and a crossing-free result would mislead.
local function unstable_at_start(r)
  local out = {}
  if r.method == "k" or r.npts < 1 then return out end
  for j, m in ipairs(r.modes) do
    local s = m.s(1)
    local sig, mag = s.re, s:abs()
    if sig == sig and sig > 1e-9 * math.max(mag, 1e-300) then out[#out + 1] = { mode = j, g = m.g(1), re = sig } end
  end
  return out
end

local function wrap(raw, model_info, fn, warn)
  local r = setmetatable(raw, Result)
  r.model = model_info
  r.param = "V"
  r.flutter = {}
  for _, c in ipairs(r.crossings) do
    c.p = c.V -- the settled name of the parameter's value (docs/names.md), V its own name
    if c.kind == "flutter" then r.flutter[#r.flutter + 1] = c end
  end
  if r.method == "k" then -- the k list is no speed order: the first flutter is the slowest
    table.sort(r.flutter, function(a, b) return a.V < b.V end)
  end
  for _, m in ipairs(r.modes) do
    local np = r.npts
    m.omega = m.s:imag():abs()
    m.f = m.omega / TWO_PI
    local zeta = core.mat.zeros(np, 1)
    for i = 1, np do
      local s = m.s(i)
      local a = s:abs()
      zeta:set(i, a > 0 and -s.re / a or 0)
    end
    m.zeta = zeta
    if r.method ~= "k" then m.q = 0.5 * m.rho:emul(m.V:epow(2)) end
  end
  r.fn = fn
  r.status = r.error and "stopped" or "ok"
  r.reason = r.error or ""
  r.warnings = r.warnings or {}
  if not r.loaded then
    for _, u in ipairs(unstable_at_start(r)) do
      r.warnings[#r.warnings + 1] = string.format(
        "mode %d is already unstable at the first point (V = %.6g, g = %.4g): flutter or divergence lies below the path's start",
        u.mode, r.modes[u.mode].V(1), u.g)
    end
    if warn ~= false then
      for _, w in ipairs(r.warnings) do io.stderr:write(fn, ": warning: ", w, "\n") end
    end
  end
  r.loaded = nil
  return r
end

--- r:rows() -> a list of {point, mode, V, rho, mach, q, f, omega, g, zeta, k, re, im}.
function Result:rows()
  local out = {}
  for i = 1, self.npts do
    for j, m in ipairs(self.modes) do
      local s = m.s(i)
      local V, rho = m.V(i), m.rho(i)
      out[#out + 1] = { point = i, mode = j, V = V, rho = rho, mach = m.mach(i), q = 0.5 * rho * V * V,
                        f = m.f(i), omega = m.omega(i), g = m.g(i), zeta = m.zeta(i), k = m.k(i),
                        re = s.re, im = s.im }
    end
  end
  return out
end

local csv_cols = { "point", "mode", "V", "rho", "mach", "q", "f", "omega", "g", "zeta", "k", "re", "im" }

--- r:csv(path): writes the V-g / V-f (or root-locus: re, im) data, one row per point and mode.
function Result:csv(path)
  local lines = { table.concat(csv_cols, ",") }
  for _, row in ipairs(self:rows()) do
    local cells = {}
    for i, c in ipairs(csv_cols) do
      local v = row[c]
      cells[i] = math.type(v) == "integer" and tostring(v) or string.format("%.12g", v)
    end
    lines[#lines + 1] = table.concat(cells, ",")
  end
  files.write(path, table.concat(lines, "\n") .. "\n", "FlutterResult:csv")
  return path
end

--- r:plot{kind = "vg"|"root_locus", file =, ...} -> Figure: the V-g / V-f diagrams (or the
-- root locus) through wagner.plot, saved to file when one is given (the other options go to
-- wagner.plot.vg / root_locus).
function Result:plot(opts)
  local fn = "FlutterResult:plot"
  opts = check.options(fn, opts, 1, nil, 3, true)
  local kind, file, rest = opts.kind or "vg", opts.file, {}
  for k, v in pairs(opts) do if k ~= "kind" and k ~= "file" then rest[k] = v end end
  local plot = require "wagner.plot"
  if kind ~= "vg" and kind ~= "root_locus" then
    error(string.format("%s: option 'kind' must be \"vg\" or \"root_locus\", got %s", fn, check.show(kind)), 2)
  end
  local fig = plot[kind](self, rest)
  if file ~= nil then fig:save(file) end
  return fig
end

-- {=== to_table / from_table / save / load

local FORMAT, VERSION = "wagner-flutter", 1
local vec_fields = { "V", "rho", "mach", "k", "g", "iterations" }

-- numbers that JSON cannot hold are written as the strings "nan", "inf", "-inf"
local function num_out(x)
  if x ~= x then return "nan" end
  if x == math.huge then return "inf" end
  if x == -math.huge then return "-inf" end
  return x
end
local function num_in(x, fn, what)
  if type(x) == "number" then return x end
  if x == "nan" then return 0 / 0 end
  if x == "inf" then return math.huge end
  if x == "-inf" then return -math.huge end
  fail(fn, "%s must be a number, got %s", what, check.show(x))
end

local function list_of(v, n, fn, what)
  if type(v) ~= "table" or #v ~= n then
    fail(fn, "%s must be a list of %d numbers, got %s", what, n, type(v) == "table" and ("a list of " .. #v) or check.show(v))
  end
  return v
end

--- r:to_table() -> the result as plain data (numbers, strings, lists), what r:save writes.
function Result:to_table()
  local t = { format = FORMAT, version = VERSION, method = self.method, param = self.param,
              n = self.n, nmodes = self.nmodes, npts = self.npts, status = self.status,
              reason = self.reason, error = self.error, model = {}, invacuo = {}, crossings = {},
              lost = {}, warnings = {}, modes = {} }
  for k, v in pairs(self.model or {}) do t.model[k] = type(v) == "number" and num_out(v) or v end
  for i, v in ipairs(self.invacuo) do t.invacuo[i] = num_out(v) end
  for i, c in ipairs(self.crossings) do
    t.crossings[i] = { mode = c.mode, kind = c.kind, t = c.t, V = c.V, rho = c.rho, mach = c.mach,
                       q = c.q, k = c.k, omega = c.omega, f = c.f }
  end
  for i, l in ipairs(self.lost) do t.lost[i] = { mode = l.mode, point = l.point, reason = l.reason } end
  for i, w in ipairs(self.warnings) do t.warnings[i] = w end
  for j, m in ipairs(self.modes) do
    local e = {}
    for _, f in ipairs(vec_fields) do
      local v = {}
      for i = 1, self.npts do v[i] = num_out(m[f](i)) end
      e[f] = v
    end
    e.s_re, e.s_im = {}, {}
    for i = 1, self.npts do
      local z = m.s(i)
      e.s_re[i], e.s_im[i] = num_out(z.re), num_out(z.im)
    end
    e.shapes_re, e.shapes_im = {}, {} -- column-major, n x npts
    for i = 1, self.npts do
      for r = 1, self.n do
        local z = m.shapes(r, i)
        e.shapes_re[#e.shapes_re + 1], e.shapes_im[#e.shapes_im + 1] = num_out(z.re), num_out(z.im)
      end
    end
    t.modes[j] = e
  end
  return t
end

local function from_table(t, fn)
  if type(t) ~= "table" then fail(fn, "bad argument #1 (table expected, got %s)", check.show(t)) end
  if t.format ~= FORMAT then fail(fn, "not a flutter result (format %s, expected \"%s\")", check.show(t.format), FORMAT) end
  if t.version ~= VERSION then fail(fn, "version %s of the flutter result format is not known (this is version %d)", check.show(t.version), VERSION) end
  if t.method ~= "p" and t.method ~= "pk" and t.method ~= "k" then fail(fn, "method must be \"p\", \"pk\" or \"k\", got %s", check.show(t.method)) end
  for _, k in ipairs { "n", "nmodes", "npts" } do
    if math.type(t[k]) ~= "integer" or t[k] < 0 then fail(fn, "'%s' must be an integer >= 0, got %s", k, check.show(t[k])) end
  end
  local n, nm, np = t.n, t.nmodes, t.npts
  if type(t.modes) ~= "table" or #t.modes ~= nm then fail(fn, "'modes' must be a list of nmodes = %d entries", nm) end
  local raw = { method = t.method, n = n, nmodes = nm, npts = np, invacuo = {}, modes = {}, crossings = {},
                lost = {}, warnings = {}, error = t.error, loaded = true }
  for i, v in ipairs(list_of(t.invacuo, nm, fn, "'invacuo'")) do raw.invacuo[i] = num_in(v, fn, "invacuo[" .. i .. "]") end
  for j, e in ipairs(t.modes) do
    if type(e) ~= "table" then fail(fn, "modes[%d] must be a table", j) end
    local m = {}
    for _, f in ipairs(vec_fields) do
      local v = core.mat.zeros(np, 1)
      for i, x in ipairs(list_of(e[f], np, fn, string.format("modes[%d].%s", j, f))) do
        v:set(i, num_in(x, fn, string.format("modes[%d].%s[%d]", j, f, i)))
      end
      m[f] = v
    end
    local sre = list_of(e.s_re, np, fn, string.format("modes[%d].s_re", j))
    local sim = list_of(e.s_im, np, fn, string.format("modes[%d].s_im", j))
    local sv = core.mat.zeros(np, 1, "complex")
    for i = 1, np do sv:set(i, core.complex(num_in(sre[i], fn, "s_re"), num_in(sim[i], fn, "s_im"))) end
    m.s = sv
    local hre = list_of(e.shapes_re, n * np, fn, string.format("modes[%d].shapes_re", j))
    local him = list_of(e.shapes_im, n * np, fn, string.format("modes[%d].shapes_im", j))
    local sh = core.mat.zeros(n, np, "complex")
    for i = 1, np do
      for r = 1, n do
        local idx = (i - 1) * n + r
        sh:set(r, i, core.complex(num_in(hre[idx], fn, "shapes_re"), num_in(him[idx], fn, "shapes_im")))
      end
    end
    m.shapes = sh
    raw.modes[j] = m
  end
  for i, c in ipairs(type(t.crossings) == "table" and t.crossings or {}) do
    if type(c) ~= "table" then fail(fn, "crossings[%d] must be a table", i) end
    local x = {}
    for _, k in ipairs { "t", "V", "rho", "mach", "q", "k", "omega", "f" } do x[k] = num_in(c[k], fn, string.format("crossings[%d].%s", i, k)) end
    if math.type(c.mode) ~= "integer" or c.mode < 1 or c.mode > nm then fail(fn, "crossings[%d].mode must be a mode number in [1, %d]", i, nm) end
    if c.kind ~= "flutter" and c.kind ~= "restabilisation" then fail(fn, "crossings[%d].kind must be \"flutter\" or \"restabilisation\"", i) end
    x.mode, x.kind = c.mode, c.kind
    raw.crossings[i] = x
  end
  for i, l in ipairs(type(t.lost) == "table" and t.lost or {}) do
    raw.lost[i] = { mode = l.mode, point = l.point, reason = tostring(l.reason) }
  end
  for i, w in ipairs(type(t.warnings) == "table" and t.warnings or {}) do raw.warnings[i] = tostring(w) end
  local model = {}
  for k, v in pairs(type(t.model) == "table" and t.model or {}) do
    model[k] = (v == "nan" or v == "inf" or v == "-inf") and num_in(v, fn, "model." .. k) or v
  end
  local fname = ({ p = "wagner.flutter.p", pk = "wagner.flutter.pk", k = "wagner.flutter.k" })[t.method]
  return wrap(raw, model, fname, false)
end

--- wagner.flutter.from_table(t) -> FlutterResult, from r:to_table()'s plain data (checked).
function flutter.from_table(t)
  return entry(from_table, t, "wagner.flutter.from_table")
end

--- r:save(path): the result as JSON (r:to_table()); wagner.flutter.load(path) reads it back.
function Result:save(path)
  return files.write(path, json.encode(self:to_table()), "FlutterResult:save")
end

--- wagner.flutter.load(path) -> FlutterResult, from a file written by r:save.
function flutter.load(path)
  local fn = "wagner.flutter.load"
  local t = files.read_json(path, fn)
  return entry(from_table, t, fn)
end

-- }===

--- r:summary() -> the headline figures as a plain table (what --json scripts print).
function Result:summary()
  local s = { method = self.method, npts = self.npts, nmodes = self.nmodes, crossings = {} }
  for i, c in ipairs(self.crossings) do
    s.crossings[i] = { mode = c.mode, kind = c.kind, V = c.V, rho = c.rho, mach = c.mach, q = c.q,
                       k = c.k, omega = c.omega, f = c.f }
  end
  local first = self.flutter[1]
  if first then
    s.flutter_speed = first.V
    s.flutter_frequency = first.f
    s.flutter_omega = first.omega
    s.flutter_mode = first.mode
    s.flutter_q = first.q
    s.flutter_k = first.k
  end
  if self.error then s.error = self.error end
  s.status = self.status
  if #self.warnings > 0 then
    s.warnings = {}
    for i, w in ipairs(self.warnings) do s.warnings[i] = w end
  end
  if #self.lost > 0 then
    s.lost = {}
    for i, l in ipairs(self.lost) do s.lost[i] = { mode = l.mode, point = l.point, reason = l.reason } end
  end
  return s
end

--- r:json() -> the summary as JSON text.
function Result:json() return json.encode(self:summary()) end

--- r:mode(j) -> the table of mode j's vectors (V, rho, mach, q, s, omega, f, g, zeta, k, shapes).
function Result:mode(j)
  local m = self.modes[j]
  if not m then
    error(string.format("FlutterResult:mode: bad argument #1: mode %s out of range [1, %d]", tostring(j), self.nmodes), 2)
  end
  return m
end

local method_names = { p = "p-method", pk = "p-k", k = "k-method" }

function Result:__tostring()
  local out = { string.format("wagner.FlutterResult: %s, %d modes, %d points%s", method_names[self.method],
    self.nmodes, self.npts, self.error and (" (stopped: " .. self.error .. ")") or "") }
  for _, w in ipairs(self.warnings) do out[#out + 1] = "  warning: " .. w end
  if #self.crossings == 0 then
    out[#out + 1] = "  no flutter crossing on the path"
  end
  for _, l in ipairs(self.lost) do
    out[#out + 1] = string.format("  mode %d not followed from point %d on: %s", l.mode, l.point, l.reason)
  end
  for _, c in ipairs(self.crossings) do
    out[#out + 1] = string.format("  %-15s mode %d at V = %.6g m/s (q = %.6g Pa, rho = %.4g, Mach %.3g), %.6g Hz (%.6g rad/s), k = %.5g",
      c.kind, c.mode, c.V, c.q, c.rho, c.mach, c.f, c.omega, c.k)
  end
  return table.concat(out, "\n")
end

-- }===

-- {=== the solvers

local function run(method, fn, model, o)
  local mt = getmetatable(model)
  if type(model) ~= "userdata" or type(mt) ~= "table" or rawget(mt, "__name") ~= "wagner.Model" then
    fail(fn, "bad argument #1: wagner.Model expected, got %s", type(model))
  end
  if type(o) ~= "table" then fail(fn, "bad argument #2: options table expected, got %s", type(o)) end
  local allowed = {}
  for k in pairs(solver_opts) do allowed[k] = true end
  for k in pairs(path_opts) do allowed[k] = true end
  for k in pairs(lua_opts) do allowed[k] = true end
  check_keys(o, allowed, fn)
  if o.warn ~= nil and type(o.warn) ~= "boolean" then fail(fn, "option 'warn' must be a boolean, got %s", check.show(o.warn)) end
  local sopts = { name = fn }
  for k in pairs(solver_opts) do sopts[k] = o[k] end
  local path
  if method == "k" then
    if not o.k then fail(fn, "the k-method needs the reduced frequencies: k = {...}") end
    if o.V or o.q or o.altitude or o.points then fail(fn, "the k-method takes k, rho and mach (speeds are its output)") end
    path = { k = tolist(o.k, "k", fn) }
    sopts.rho = o.rho
    sopts.mach = o.mach
  else
    if o.k then fail(fn, "'k' is for the k-method; the %s takes speeds", method_names[method]) end
    path = build_path(model, o, fn)
  end
  local raw = core.flutter.solve(model, method, path, sopts)
  return wrap(raw, model:info(), fn, o.warn)
end

--- flutter.p(model, opts): the p-method on the model's time-domain state matrix.
function flutter.p(model, opts)
  local r = entry(run, "p", "wagner.flutter.p", model, opts)
  return r
end
--- flutter.pk(model, opts): Hassig's p-k method along a path.
function flutter.pk(model, opts)
  local r = entry(run, "pk", "wagner.flutter.pk", model, opts)
  return r
end
local function pknl(model, opts)
  if type(opts) ~= "table" or not opts.points then
    fail("wagner.flutter.pknl", "bad argument #2: {points = {{V =, rho =, mach =}, ...}} expected")
  end
  return run("pk", "wagner.flutter.pknl", model, opts)
end
--- flutter.pknl(model, opts): p-k on matched (V, rho, Mach) points, as Nastran's PKNL.
function flutter.pknl(model, opts)
  local r = entry(pknl, model, opts)
  return r
end
--- flutter.k(model, opts): the k-method (V-g) over reduced frequencies.
function flutter.k(model, opts)
  local r = entry(run, "k", "wagner.flutter.k", model, opts)
  return r
end

--- flutter.det(model, {V =, omega =, rho =, mach =, max_iter =, tol =}) -> the flutter point
-- where det(K (1 + i g) + i omega B - omega^2 M - q Q(ik)) = 0, by Newton from the guess.
flutter.det = core.flutter.det

local nastran
--- flutter.nastran(model, deck): runs the analysis a Nastran-like deck describes.
function flutter.nastran(model, deck)
  local r = entry(nastran, model, deck)
  return r
end

function nastran(model, deck)
  local fn = "wagner.flutter.nastran"
  if type(deck) ~= "table" then fail(fn, "bad argument #2: deck table expected, got %s", type(deck)) end
  check_keys(deck, { FLUTTER = true, FLFACT = true, AERO = true, MKAERO1 = true }, fn)
  local F = deck.FLUTTER
  if type(F) ~= "table" then fail(fn, "the deck needs a FLUTTER entry") end
  check_keys(F, { METHOD = true, DENS = true, MACH = true, RFREQ = true, VEL = true, NVALUE = true, EPS = true, IMETH = true }, fn)
  local facts = deck.FLFACT or {}
  local function fact(id, what)
    local v = facts[id]
    if v == nil then fail(fn, "FLUTTER.%s refers to FLFACT %s, which the deck does not define", what, tostring(id)) end
    return tolist(v, "FLFACT " .. tostring(id), fn)
  end
  local aero = deck.AERO or {}
  local rhoref = aero.RHOREF or 1.0
  if aero.REFC then
    local b = model:info().bref
    if math.abs(aero.REFC / 2 - b) > 1e-9 * b then
      fail(fn, "AERO.REFC = %g gives bref = %g m but the model's bref is %g m", aero.REFC, aero.REFC / 2, b)
    end
  end
  local method = (F.METHOD or "PK"):upper()
  local dens, machs = fact(F.DENS, "DENS"), fact(F.MACH, "MACH")
  local third = fact(F.RFREQ or F.VEL, F.RFREQ and "RFREQ" or "VEL")
  if deck.MKAERO1 and deck.MKAERO1.MACH then
    local ok = {}
    for _, m in ipairs(tolist(deck.MKAERO1.MACH, "MKAERO1.MACH", fn)) do ok[m] = true end
    for _, m in ipairs(machs) do
      if not ok[m] then fail(fn, "Mach %g is not among the MKAERO1 Mach numbers", m) end
    end
  end
  local solver = { nmodes = F.NVALUE, tol = F.EPS }
  if method == "K" or method == "KE" then
    if #dens ~= 1 or #machs ~= 1 then fail(fn, "this k-method takes one density and one Mach number per run") end
    solver.k, solver.rho, solver.mach = third, dens[1] * rhoref, machs[1]
    return run("k", fn, model, solver)
  end
  local points = {}
  if method == "PKNL" then
    if #dens ~= #third or #machs ~= #third then
      fail(fn, "PKNL needs matched FLFACT lists: %d densities, %d Mach numbers, %d velocities", #dens, #machs, #third)
    end
    for i = 1, #third do points[i] = { V = math.abs(third[i]), rho = dens[i] * rhoref, mach = machs[i] } end
  elseif method == "PK" then
    -- Nastran loops over every combination: density, then Mach, then velocity; each (density,
    -- Mach) pair is one sweep in speed, solved as its own path
    local results = {}
    for _, d in ipairs(dens) do
      for _, m in ipairs(machs) do
        local V = {}
        for i, v in ipairs(third) do V[i] = math.abs(v) end
        local r = run("pk", fn, model, { V = V, rho = d * rhoref, mach = m, nmodes = solver.nmodes, tol = solver.tol })
        results[#results + 1] = r
      end
    end
    return #results == 1 and results[1] or results
  else
    fail(fn, "FLUTTER.METHOD must be PK, PKNL or K, got %s", tostring(F.METHOD))
  end
  solver.points = points
  return run("pk", fn, model, solver)
end

-- }===

return { flutter = flutter, atmosphere = atmosphere }
