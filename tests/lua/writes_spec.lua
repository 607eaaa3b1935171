-- Writes that never lie (engine/core/fileio.c through lua/wagner/files.lua): every library
-- writer reports a full disk, and a write that fails or is killed part-way leaves the old file
-- whole (the text goes to a temporary file renamed into place).
local wg = require "wagner"
local files = require "wagner.files"

local src = os.getenv("WG_SOURCE_DIR") or "."
local exe = os.getenv("WG_EXE") or (src .. "/build/wagner")

local function read(p)
  local f = io.open(p, "rb")
  if not f then return nil end
  local s = f:read("a")
  f:close()
  return s
end

local function leftovers(path)
  local dir, base = path:match("^(.*)/([^/]+)$")
  local p = io.popen(string.format("ls -a '%s'", dir))
  local n = 0
  for name in p:lines() do
    if name:sub(1, #base + 1) == base .. "." then n = n + 1 end
  end
  p:close()
  return n
end

-- a small branch of the Hopf normal form (closed-form radius sqrt(mu))
local function branch()
  local s = wg.system {
    nx = 2, params = { mu = 0.1, w = 2 }, names = { "x", "y" },
    f = function(_, x, p)
      local r2 = x[1] ^ 2 + x[2] ^ 2
      return { p.mu * x[1] - p.w * x[2] - x[1] * r2, p.w * x[1] + p.mu * x[2] - x[2] * r2 }
    end,
  }
  return wg.cont.lco(s, { x0 = { math.sqrt(0.1), 0 }, T = math.pi }, { param = "mu", pmax = 0.2, max_steps = 3, progress = false })
end

local function flutter_result()
  local M = wg.mat
  local m = wg.model.polynomial {
    M = M { { 1, 0.1 }, { 0.1, 0.24 } }, K = M { { 0.16, 0 }, { 0, 0.24 } },
    Q = { M { { 0, -0.1 }, { 0, 0.03 } } }, bref = 1, rho = 2,
  }
  return wg.flutter.p(m, { V = { 0.1, 0.2 } })
end

describe("library writers", function()
  local b, r = branch(), flutter_result()
  local writers = {
    { "Branch:save", function(p) b:save(p) end },
    { "Branch:csv", function(p) b:csv(p) end },
    { "FlutterResult:csv", function(p) r:csv(p) end },
    { "FlutterResult:save", function(p) r:save(p) end },
    { "wagner.cli.write_csv", function(p)
        local dir, name = p:match("^(.*)/([^/]+)$")
        require("wagner.cli").write_csv({ csv = dir }, name, { "a" }, { { 1 } })
      end },
  }

  for _, w in ipairs(writers) do
    it(w[1] .. " reports a full disk, naming itself and the file", function()
      local ok, msg = pcall(w[2], "/dev/full")
      assert.is_false(ok)
      assert.truthy(msg:find(w[1], 1, true), msg)
      assert.truthy(msg:find("/dev/full", 1, true), msg)
      assert.truthy(msg:find("No space left on device", 1, true), msg)
    end)

    it(w[1] .. " replaces a file whole and leaves no temporary file", function()
      local d = os.tmpname()
      os.remove(d)
      assert.is_true(os.execute("mkdir -p '" .. d .. "'"))
      local p = d .. "/out.txt"
      local f = assert(io.open(p, "w"))
      f:write(string.rep("old line\n", 5000))
      f:close()
      w[2](p)
      local text = read(p)
      assert.is_nil(text:find("old line", 1, true))
      assert.equal(0, leftovers(p))
      os.execute("rm -rf '" .. d .. "'")
    end)
  end

  it("leave the old file whole when a write is stopped part-way (a file-size limit)", function()
    local p = os.tmpname()
    local f = assert(io.open(p, "w"))
    f:write("the old content\n")
    f:close()
    local code = os.tmpname()
    f = assert(io.open(code, "w"))
    f:write(string.format([[require("wagner.files").write(%q, string.rep("x", 200000), "test")]], p))
    f:close()
    -- ulimit -f 8: at most 8 KiB per file; the write of 200 kB fails (EFBIG) or the process is
    -- stopped by SIGXFSZ, either way part-way through
    os.execute(string.format("bash -c \"ulimit -f 8; '%s' '%s'\" >/dev/null 2>&1", exe, code))
    assert.equal("the old content\n", read(p))
    os.execute(string.format("rm -f '%s'.??????", p))
    os.remove(p)
    os.remove(code)
  end)

  it("write through a device or a FIFO in place", function()
    files.write("/dev/null", "abc", "test") -- not replaced by a regular file
    local f = io.popen("stat -c %F /dev/null")
    local kind = f:read("l")
    f:close()
    assert.equal("character special file", kind)
  end)
end)
