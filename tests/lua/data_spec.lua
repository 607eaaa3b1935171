-- Model data files are data (lua/wagner/data.lua, engine/bind/l_data.c): they run in a sandbox
-- of their own with no libraries, no string methods, no bytecode, and limits on size, memory,
-- instructions and wall-clock time; what they return is copied out as plain data.
local wg = require "wagner"
local data = wg.data

local function file(text)
  local p = os.tmpname() .. ".lua"
  local f = assert(io.open(p, "wb"))
  f:write(text)
  f:close()
  return p
end

local function refused(text, what)
  local p = file(text)
  local ok, msg = pcall(data.load, p)
  os.remove(p)
  assert.is_false(ok, "accepted: " .. text)
  assert.truthy(msg:find("wagner.data.load", 1, true), msg)
  assert.truthy(msg:find(what, 1, true), msg)
  return msg
end

describe("wagner.data.load", function()
  -- no test may depend on the machine's speed: the wall-clock limit is lifted except where it
  -- is the subject (set to 0 there, so the first check trips it)
  local seconds
  before_each(function() seconds = data.max_seconds; data.max_seconds = 1e6 end)
  after_each(function() data.max_seconds = seconds end)

  it("returns the table a data file builds, shared subtables shared", function()
    local p = file([[
      local shared = { 1, 2.5, "x", true }
      local t = { a = shared, b = shared, nested = { deep = { n = 3 } }, [7] = "seven" }
      t.self = t
      return t
    ]])
    local t = data.load(p)
    os.remove(p)
    assert.equal(t.a, t.b)
    assert.same({ 1, 2.5, "x", true }, t.a)
    assert.equal(math.type(t.a[1]), "integer")
    assert.equal(3, t.nested.deep.n)
    assert.equal("seven", t[7])
    assert.equal(t, t.self)
  end)

  it("gives the file no library and no string methods", function()
    for _, name in ipairs { "io", "os", "require", "load", "print", "string", "math", "_G", "debug", "collectgarbage" } do
      local p = file("return { v = " .. name .. " }")
      local t = data.load(p)
      os.remove(p)
      assert.is_nil(t.v, name)
    end
    refused([[return { s = ("x"):rep(1e9) }]], "attempt to index a string value")
    -- a backtracking pattern would run for seconds inside C: no string method is reachable
    refused([[return { s = ("a"):rep(26):find(("a*"):rep(26) .. "b") }]], "attempt to index a string value")
  end)

  it("refuses bytecode", function()
    local bc = string.dump(function() return {} end)
    refused(bc, "not a valid data file")
  end)

  it("stops a file that allocates without bound at the memory limit", function()
    local msg = refused([[local s = "x" for i = 1, 40 do s = s .. s end return { s = s }]],
      "needs more than the 67108864 bytes of memory")
    assert.truthy(msg:find("wagner.data.max_memory", 1, true))
    refused([[local t = {} for i = 1, 1e9 do t[i] = i end return t]], "bytes of memory")
  end)

  it("stops a loop at the instruction budget", function()
    refused([[while true do end]], "ran past the budget of 50000000 instructions")
  end)

  it("stops at the wall-clock limit (checked every 10000 instructions)", function()
    data.max_seconds = 0 -- the deadline has passed at the first check
    refused([[local n = 0 for i = 1, 1e6 do n = n + i end return { n = n }]], "wall-clock limit")
  end)

  it("refuses what is not plain data, naming where it is", function()
    refused([[return { f = { g = function() end } }]], "returns a function at $.f.g")
    refused([[return 3]], "must return a table, got number")
    refused([[local t = {} local c = t for i = 1, 300 do c.n = {} c = c.n end return t]], "deeper than 200 levels")
    refused([[return {]], "not a valid data file")
  end)

  it("checks its limits", function()
    local old = data.max_memory
    data.max_memory = 10
    local ok, msg = pcall(data.load, "lee_airfoil")
    data.max_memory = old
    assert.is_false(ok)
    assert.truthy(msg:find("data.max_memory must be >= 16384 bytes, got 10", 1, true), msg)
  end)
end)
