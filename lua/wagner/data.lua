--- wagner.data: loading model data files safely.
-- Model data files (models/*.lua) are data, not programs: each is a Lua chunk that returns a
-- table. They are loaded as text only (no bytecode), with an empty environment (no io, os,
-- require, load, print, ...), a size limit and an instruction budget, so a model file from a
-- colleague cannot run code on your machine.
local core = require "wagner.core"

local data = {}

data.max_bytes = 16 * 1024 * 1024   -- largest data file accepted
data.max_instructions = 50 * 1000 * 1000
data.max_memory = 64 * 1024 * 1024  -- the most memory a data file's code may allocate (bytes)
data.max_seconds = 10               -- wall-clock limit of a data file's code

local function fail(fn, fmt, ...)
  error(fn .. ": " .. string.format(fmt, ...), 3)
end

--- data.models_dir() -> the folder holding the bundled model files (<root>/models).
function data.models_dir()
  local src = debug.getinfo(1, "S").source
  local here = src:match("^@(.*)/[^/]*$") or "."
  -- installed: <prefix>/share/lua/5.4/wagner/data.lua -> <prefix>/share/wagner/models
  local prefix = here:match("^(.*)/share/lua/5%.4/wagner$")
  if prefix then return prefix .. "/share/wagner/models" end
  -- the source tree: <root>/lua/wagner/data.lua -> <root>/models
  return (here:gsub("/lua/wagner$", "") .. "/models")
end

--- data.load(path) -> table. path is a file name ending in .lua, or the name of a bundled
-- model ("lee_airfoil" finds models/lee_airfoil.lua, "goland/goland" models/goland/goland.lua).
function data.load(path)
  local fn = "wagner.data.load"
  if type(path) ~= "string" then fail(fn, "bad argument #1: file name expected, got %s", type(path)) end
  local file = path
  if not path:find("%.lua$") then -- a bundled model: "lee_airfoil", "goland/goland"
    file = data.models_dir() .. "/" .. path .. ".lua"
  end
  local f, err = io.open(file, "rb")
  if not f then fail(fn, "cannot open '%s' (%s)", file, tostring(err)) end
  local text = f:read(data.max_bytes + 1)
  f:close()
  text = text or ""
  if #text > data.max_bytes then
    fail(fn, "'%s' is larger than the %d-byte limit for data files", file, data.max_bytes)
  end
  local value = core.load_data(text, file, { max_memory = data.max_memory,
    max_instructions = data.max_instructions, max_seconds = data.max_seconds })
  return value
end

return data
