--- wagner.json: JSON encoding and decoding for results and `--json` script output.
-- A thin layer over dkjson (Debian package lua-dkjson): non-finite numbers, which JSON cannot
-- hold, are refused with an error naming the key instead of being written as invalid JSON.
local dkjson = require "dkjson"

local json = {}

-- the deepest nesting encode accepts (a deeper table is refused rather than recursed into)
json.max_depth = 1000

local function check_finite(v, path, seen, depth)
  local t = type(v)
  if t == "number" then
    if v ~= v or v == math.huge or v == -math.huge then
      error(string.format("wagner.json.encode: value at %s is %s, which JSON cannot represent",
                          path, tostring(v)), 0)
    end
  elseif t == "table" then
    if seen[v] then error("wagner.json.encode: table at " .. path .. " contains itself", 0) end
    if depth >= json.max_depth then
      error(string.format("wagner.json.encode: tables nested deeper than %d levels (at %s)",
                          json.max_depth, #path > 80 and (path:sub(1, 80) .. "...") or path), 0)
    end
    seen[v] = true
    for k, x in pairs(v) do
      local kt = type(k)
      if kt ~= "string" and kt ~= "number" then
        error(string.format("wagner.json.encode: key of type %s at %s, which JSON cannot represent", kt, path), 0)
      end
      check_finite(x, path .. "." .. tostring(k), seen, depth + 1)
    end
    seen[v] = nil
  elseif t ~= "string" and t ~= "boolean" and t ~= "nil" then
    error(string.format("wagner.json.encode: value at %s is a %s, which JSON cannot represent", path, t), 0)
  end
end

-- dkjson writes numbers with tostring (14 significant digits), which does not round-trip a
-- double. Floats that need more digits are replaced, in a copy, by tables whose __tojson gives
-- the shortest of %.15g, %.16g, %.17g that reads back exactly.
local exact_mt = { __tojson = function(self) return self[1] end }
local function exact_copy(v, seen)
  local t = type(v)
  if t == "number" then
    if math.type(v) == "float" and tonumber(tostring(v)) ~= v then
      local s
      for _, f in ipairs { "%.15g", "%.16g", "%.17g" } do
        s = string.format(f, v)
        if tonumber(s) == v then break end
      end
      return setmetatable({ s }, exact_mt)
    end
    return v
  elseif t == "table" and getmetatable(v) == nil then
    if seen[v] then return seen[v] end
    local c = {}
    seen[v] = c
    for k, x in pairs(v) do c[k] = exact_copy(x, seen) end
    return c
  end
  return v
end

--- json.encode(value [, opts]) -> string. opts.indent = true pretty-prints; keys are sorted
-- so the output is stable; numbers are written with the digits that read back exactly.
function json.encode(value, opts)
  check_finite(value, "$", {}, 0)
  value = exact_copy(value, {})
  local keys = nil
  if type(value) == "table" then
    keys = {}
    local have = {}
    local function collect(t, seen)
      if seen[t] then return end
      seen[t] = true
      for k, x in pairs(t) do
        if type(k) == "string" and not have[k] then
          have[k] = true
          keys[#keys + 1] = k
        end
        if type(x) == "table" then collect(x, seen) end
      end
    end
    collect(value, {})
    table.sort(keys)
  end
  return dkjson.encode(value, { indent = opts and opts.indent or false, keyorder = keys })
end

--- json.plain(v) -> a copy of a decoded value without dkjson's metatables on its tables (so it
-- saves again with exact digits, and the C side sees plain tables).
function json.plain(v)
  if type(v) ~= "table" then return v end
  local c = {}
  for k, x in pairs(v) do c[k] = json.plain(x) end
  return c
end

--- json.decode(s) -> value; raises "wagner.json.decode: <reason> at position N" on bad input.
function json.decode(s)
  if type(s) ~= "string" then
    error("wagner.json.decode: bad argument #1: string expected, got " .. type(s), 2)
  end
  local v, pos, err = dkjson.decode(s, 1, nil)
  if err then error(string.format("wagner.json.decode: %s at position %d", err, pos), 2) end
  return v
end

return json
