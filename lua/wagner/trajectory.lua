--- Trajectory files: Trajectory:save(path) and wagner.ode.load(path).
--
-- The file is JSON (lua/wagner/json.lua writes every number with the digits that read back
-- exactly): the table Trajectory:to_table gives, plus a checksum over the bit patterns of every
-- time and state, so a file that was cut short or changed is refused instead of read as a
-- different trajectory (docs/methods/integrators.md, "Trajectory files").
local core = require "wagner.core"
local json = require "wagner.json"
local files = require "wagner.files"

local M = {}

local Trajectory = core.Trajectory

-- A 64-bit multiplicative hash (wrapping integer arithmetic) of the bit patterns of the
-- numbers of t, x and the events' t and x, in that order, as a hex string.
local function checksum(t)
  local h = 1469598103934665603 -- FNV offset basis, as a (wrapping) Lua integer
  local pack, unpack = string.pack, string.unpack
  local function add(v) h = (h ~ unpack("<i8", pack("<d", v))) * 1099511628211 end
  for _, v in ipairs(t.t) do add(v) end
  for _, v in ipairs(t.x) do add(v) end
  for _, e in ipairs(t.events or {}) do
    add(e.t)
    for _, v in ipairs(e.x) do add(v) end
  end
  return string.format("%016x", h)
end

--- Trajectory:save(path): writes the trajectory as JSON (format "wagner.Trajectory", version 1).
function Trajectory.save(tr, path)
  local fn = "Trajectory:save"
  if type(path) ~= "string" then
    error(string.format("%s: bad argument #1: file name (a string) expected, got %s", fn, type(path)), 2)
  end
  local ok, t = pcall(Trajectory.to_table, tr)
  if not ok then error((tostring(t):gsub("^Trajectory:to_table", fn)), 2) end
  t.checksum = checksum(t)
  files.write(path, json.encode(t) .. "\n", fn)
  return true
end

--- Trajectory:csv([path [, {every = k}]]): a header t,<names> (x1, x2, ... for unnamed states)
-- and one row per k-th point with 17 significant digits; the text, or true once written to path.
function Trajectory.csv(tr, path, opts)
  local fn = "Trajectory:csv"
  if path ~= nil and type(path) ~= "string" then
    error(string.format("%s: bad argument #1: file name (a string) expected, got %s", fn, type(path)), 2)
  end
  if opts ~= nil and type(opts) ~= "table" then
    error(string.format("%s: bad argument #2: options table expected, got %s", fn, type(opts)), 2)
  end
  local every = 1
  for k, v in pairs(opts or {}) do
    if k ~= "every" then
      error(string.format("%s: unknown option '%s' (allowed: every)", fn, tostring(k)), 2)
    end
    if math.type(v) ~= "integer" then
      error(string.format("%s: option 'every' must be an integer, got %s", fn, tostring(v)), 2)
    end
    if v < 1 then error(string.format("%s: option 'every' must be >= 1, got %d", fn, v), 2) end
    every = v
  end
  local ok, t = pcall(Trajectory.to_table, tr)
  if not ok then error((tostring(t):gsub("^Trajectory:to_table", fn)), 2) end
  local nx, fmt = t.nx, string.format
  local head = { "t" }
  for i = 1, nx do head[i + 1] = t.names[i] or ("x" .. i) end
  local lines = { table.concat(head, ",") }
  local row = {}
  for k = 1, #t.t, every do
    row[1] = fmt("%.17g", t.t[k])
    for i = 1, nx do row[i + 1] = fmt("%.17g", t.x[(k - 1) * nx + i]) end
    lines[#lines + 1] = table.concat(row, ",")
  end
  lines[#lines + 1] = ""
  local text = table.concat(lines, "\n")
  if path == nil then return text end
  return files.write(path, text, fn)
end

-- dkjson marks decoded tables with metatables; plain copies for the C side
local plain = json.plain

--- wagner.ode.load(path) -> Trajectory, from a file written by Trajectory:save.
function M.load(path)
  local fn = "wagner.ode.load"
  if type(path) ~= "string" then
    error(string.format("%s: bad argument #1: file name (a string) expected, got %s", fn, type(path)), 2)
  end
  local text = files.read(path, fn)
  local okj, t = pcall(json.decode, text)
  if not okj then
    error(string.format("%s: '%s' is not a complete trajectory file (%s)", fn, path,
      (tostring(t):gsub("^wagner%.json%.decode: ", ""))), 2)
  end
  if type(t) ~= "table" or t.format ~= "wagner.Trajectory" then
    error(string.format("%s: '%s' is not a saved wagner trajectory (format = %s)", fn, path,
      type(t) == "table" and tostring(t.format) or type(t)), 2)
  end
  t = plain(t)
  if type(t.t) ~= "table" or type(t.x) ~= "table" then
    error(string.format("%s: '%s' has no times or states (fields t and x)", fn, path), 2)
  end
  local okc, sum = pcall(checksum, t)
  if not okc or sum ~= t.checksum then
    error(string.format("%s: '%s' is corrupted: its checksum is %s, the data give %s", fn, path,
      tostring(t.checksum), okc and sum or "none (a value is not a number)"), 2)
  end
  local ok, tr = pcall(core.ode.from_table, t)
  if not ok then
    error((tostring(tr):gsub("^wagner%.ode%.from_table:", fn .. ": '" .. path .. "':")), 2)
  end
  return tr
end

core.ode.load = M.load

return M
