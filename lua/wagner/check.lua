--- wagner.check (internal): the one argument checker of the Lua layer. Every message starts with
-- the Lua name of the public function, names the argument by position (and by name where it
-- has one) and shows the offending value, as the C binding's messages do
-- ("wagner.flutter.pk: bad argument #2 (options table expected, got number)",
-- "wagner.sim.sweep: unknown option 'tmax' (allowed: a, b, c)").
--
-- Errors carry no position of their own: `lvl` (default 3) counts from the checker, so 3 is
-- the caller of the public function that called the checker. Functions deep inside a module
-- raise with check.fail (no position) and the public function re-raises at its caller's line
-- through check.entry.
local M = {}

local function show(v)
  if type(v) == "string" then return string.format("%q", #v > 40 and v:sub(1, 40) .. "..." or v) end
  if type(v) == "number" then return string.format("%.10g", v) end
  return type(v)
end
M.show = show

--- check.fail(fn, fmt, ...): raises "<fn>: <message>" with no position (for check.entry).
function M.fail(fn, fmt, ...)
  error(fn .. ": " .. string.format(fmt, ...), 0)
end

--- check.error(fn, lvl, fmt, ...): raises "<fn>: <message>" at level lvl counted from the
-- caller of check.error (1: that caller's line; 2: its caller's).
function M.error(fn, lvl, fmt, ...)
  error(fn .. ": " .. string.format(fmt, ...), (lvl or 2) + 1)
end

--- check.entry(f, ...) -> f(...)'s results, with an error raised inside f re-raised at the line
-- of the caller of the function that called check.entry, without the position inside the
-- module. Error objects that are not strings pass unchanged.
function M.entry(f, ...)
  local r = table.pack(pcall(f, ...))
  if r[1] then return table.unpack(r, 2, r.n) end
  local e = r[2]
  if type(e) == "string" then e = e:gsub("^[^\n]-wagner/[%w_]+%.lua:%d+: ", "") end
  error(e, 3)
end

-- the allowed keys as a sorted list and a set, from a list or a set
local function keyset(allowed)
  local list, set = {}, {}
  for k, v in pairs(allowed) do
    local name = type(k) == "number" and v or k
    if not set[name] then
      set[name] = true
      list[#list + 1] = name
    end
  end
  table.sort(list, function(a, b) return tostring(a) < tostring(b) end)
  return list, set
end

--- check.options(fn, t, argn, allowed [, lvl]) -> t (or {} when t is nil and argn is optional):
-- t must be a table (argument #argn) whose keys are all in allowed (a list of names or a set
-- name -> true, or several of them in a list of such tables). Raises
-- "<fn>: bad argument #argn (options table expected, got x)" or
-- "<fn>: unknown option 'k' (allowed: a, b, c)".
function M.options(fn, t, argn, allowed, lvl, optional)
  lvl = lvl or 3
  if t == nil and optional then return {} end
  if type(t) ~= "table" then
    error(string.format("%s: bad argument #%d (options table expected, got %s)", fn, argn, show(t)), lvl)
  end
  if allowed then
    local list, set = keyset(allowed)
    for k in pairs(t) do
      if not set[k] then
        error(string.format("%s: unknown option %s (allowed: %s)", fn,
          type(k) == "string" and ("'" .. k .. "'") or show(k), table.concat(list, ", ")), lvl)
      end
    end
  end
  return t
end

--- check.argtype(fn, v, argn, want, what [, lvl]) -> v: v must have Lua type want ("table",
-- "number", ...); what names the argument ("options table", "a normal form (wagner.nform.hopf)").
function M.argtype(fn, v, argn, want, what, lvl)
  if type(v) ~= want then
    error(string.format("%s: bad argument #%d (%s expected, got %s)", fn, argn, what or want, show(v)),
      lvl or 3)
  end
  return v
end

--- check.number(fn, v, name [, {min =, max =, integer =, positive =, finite =}] [, lvl]) -> v:
-- a number field or option (NaN and +-inf refused unless finite = false).
function M.number(fn, v, name, rules, lvl)
  lvl = lvl or 3
  rules = rules or {}
  if type(v) ~= "number" then
    error(string.format("%s: '%s' must be a number, got %s", fn, name, show(v)), lvl)
  end
  if v ~= v or (rules.finite ~= false and (v == math.huge or v == -math.huge)) then
    error(string.format("%s: '%s' must be finite, got %s", fn, name, tostring(v)), lvl)
  end
  if rules.integer and math.type(v) ~= "integer" and v ~= math.floor(v) then
    error(string.format("%s: '%s' must be an integer, got %s", fn, name, show(v)), lvl)
  end
  if rules.positive and not (v > 0) then
    error(string.format("%s: '%s' must be > 0, got %s", fn, name, show(v)), lvl)
  end
  if rules.min and v < rules.min then
    error(string.format("%s: '%s' must be >= %s, got %s", fn, name, show(rules.min), show(v)), lvl)
  end
  if rules.max and v > rules.max then
    error(string.format("%s: '%s' must be <= %s, got %s", fn, name, show(rules.max), show(v)), lvl)
  end
  return v
end

--- check.numbers(fn, x, name [, lvl]) -> a list of numbers from a number, a list or a vector
-- (wagner.Matrix), or nil for nil.
function M.numbers(fn, x, name, lvl)
  lvl = lvl or 3
  if x == nil then return nil end
  if type(x) == "number" then return { x } end
  local mt = getmetatable(x)
  if type(x) == "userdata" and type(mt) == "table" and mt.__name == "wagner.Matrix" then return x:tolist() end
  if type(x) == "table" then
    for i, v in ipairs(x) do
      if type(v) ~= "number" then
        error(string.format("%s: '%s'[%d] must be a number, got %s", fn, name, i, show(v)), lvl)
      end
    end
    return x
  end
  error(string.format("%s: '%s' must be a number, a list of numbers or a vector, got %s", fn, name, show(x)), lvl)
end

--- check.userdata(fn, v, argn, tname [, lvl]) -> v: a userdata whose metatable is named tname
-- ("wagner.Model").
function M.userdata(fn, v, argn, tname, lvl)
  local mt = getmetatable(v)
  if type(v) ~= "userdata" or type(mt) ~= "table" or rawget(mt, "__name") ~= tname then
    error(string.format("%s: bad argument #%d (%s expected, got %s)", fn, argn, tname,
      type(mt) == "table" and type(rawget(mt, "__name")) == "string" and rawget(mt, "__name") or show(v)),
      lvl or 3)
  end
  return v
end

return M
