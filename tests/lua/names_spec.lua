-- The one Lua vocabulary (docs/api.md, "Names"): renamed options keep working for one release
-- through one mechanism (l_util.c's table of renamed keys and core.deprecated), with one
-- warning per process, function and old name; giving both names is an error.
local wg = require "wagner"
local core = require "wagner.core"

local function nf() return require("testutil").hopf_nf() end

-- runs Lua code in a fresh wagner executable and returns its merged output
local function run(code)
  local src = os.getenv("WG_SOURCE_DIR") or "."
  local exe = os.getenv("WG_EXE") or (src .. "/build/wagner")
  local f = os.tmpname()
  local h = assert(io.open(f, "w"))
  h:write(code)
  h:close()
  local p = assert(io.popen(string.format("'%s' '%s' 2>&1", exe, f)))
  local out = p:read("a")
  local ok = p:close()
  os.remove(f)
  return ok, out
end

describe("deprecated names", function()
  it("read an old option name as the new one", function()
    -- the equilibrium at the origin from a guess: the iteration limit under its old name
    local ok, msg = pcall(wg.cont.equilibrium, nf(), { 0.1, -0.2 }, { max_newton = 1, tol = 1e-300 })
    assert.is_false(ok)
    assert.truthy(msg:find("after 1 iterations", 1, true), msg)
  end)

  it("refuse the old and the new name together, naming both", function()
    local ok, msg = pcall(wg.cont.equilibrium, nf(), { 0.1, -0.2 }, { max_newton = 3, max_iter = 3 })
    assert.is_false(ok)
    assert.truthy(msg:find("wagner.cont.equilibrium", 1, true))
    assert.truthy(msg:find("'max_iter'", 1, true) and msg:find("'max_newton'", 1, true))
  end)

  it("warn once per process, function and old name", function()
    local ok, out = run([[
      local core = require "wagner.core"
      core.deprecated("wagner.x", "old", "new")
      core.deprecated("wagner.x", "old", "new")
      core.deprecated("wagner.y", "old", "new")
      print("done")
    ]])
    assert.is_true(ok, out)
    local n = 0
    for _ in out:gmatch("'old' is deprecated, use 'new'") do n = n + 1 end
    assert.equal(2, n)
    assert.truthy(out:find("wagner.x: warning", 1, true) and out:find("wagner.y: warning", 1, true))
  end)

  it("are checked like any argument", function()
    local ok, msg = pcall(core.deprecated, "f", nil, "b")
    assert.is_false(ok)
    assert.truthy(msg:find("bad argument #2", 1, true))
  end)
end)

describe("the parameter's value is p", function()
  it("on a Hopf normal form (p_c kept), at the closed-form Hopf point mu = 0", function()
    local s = nf()
    local h = wg.cont.hopf(s, { param = "mu", near = -0.1 })
    local n = wg.nform.hopf(s, h)
    assert.is_true(math.abs(n.p) < 1e-10, n.p)
    assert.equal(n.p, n.p_c)
  end)
end)
