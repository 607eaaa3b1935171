-- `wagner test` (lua/wagner/testing.lua): a user's regression suite of scripts with baselines.
-- The scripts here check values they know (numbers and strings written into them), so every
-- outcome is known in advance: the first run writes the baselines, a changed value fails with
-- expected / got / tolerance, --update rewrites, corrupt and foreign baselines are refused,
-- a name used twice is an error, --junit and --jobs work, and the exit status says it all.
local src = os.getenv("WG_SOURCE_DIR") or "."
local exe = os.getenv("WG_EXE") or (src .. "/build/wagner")

local function sh(cmd)
  local p = io.popen(cmd .. " 2>&1; echo \"rc=$?\"")
  local out = p:read("a")
  p:close()
  local rc = tonumber(out:match("rc=(%d+)%s*$"))
  return rc, out:gsub("rc=%d+%s*$", "")
end

local function write(path, text)
  local f = assert(io.open(path, "w"))
  f:write(text)
  f:close()
end

local function read(path)
  local f = io.open(path, "r")
  if not f then return nil end
  local s = f:read("a")
  f:close()
  return s
end

local function suite()
  local d = os.tmpname()
  os.remove(d)
  assert(os.execute("mkdir -p '" .. d .. "/sub'"))
  -- a value the test changes between runs: the script reads it from a side file
  write(d .. "/value.txt", "1.5")
  write(d .. "/a.lua", [[
    local t = wagner.testing
    local f = io.open("]] .. d .. [[/value.txt"); local v = tonumber(f:read("a")); f:close()
    t.near("v", v, { rel = 1e-3 })
    t.near("pi", math.pi, { expect = 3.14159, abs = 1e-5 })
    t.equal("n", 3)
    t.truthy("yes", true)
  ]])
  write(d .. "/sub/b.lua", [[wagner.testing.equal("word", "flutter")]])
  return d
end

local function run(d, args)
  return sh(string.format("cd '%s' && '%s' test %s", d, exe, args or ""))
end

describe("wagner test", function()
  it("writes baselines on the first run, then compares and reports a change", function()
    local d = suite()
    local rc, out = run(d, ".")
    assert.equal(0, rc, out)
    assert.truthy(out:find("ok   ./a.lua: 4 checks (2 new)", 1, true), out)
    assert.truthy(out:find("5 passed, 0 failed", 1, true), out)
    local base = require("wagner.json").decode(read(d .. "/baselines/a.json"))
    assert.equal("wagner-baseline", base.format)
    assert.equal(1.5, base.checks.v.value)
    assert.is_nil(base.checks.pi) -- checked against its expect, not a baseline
    assert.truthy(read(d .. "/sub/baselines/b.json"))
    -- within the tolerance (1e-3 relative): passes
    write(d .. "/value.txt", "1.5001")
    rc, out = run(d, ".")
    assert.equal(0, rc, out)
    -- beyond it: fails, with expected, got and the tolerance; the baseline is kept
    write(d .. "/value.txt", "1.6")
    rc, out = run(d, ".")
    assert.equal(1, rc, out)
    assert.truthy(out:find("FAIL ./a.lua", 1, true), out)
    assert.truthy(out:find("v: expected 1.5, got 1.6 (tolerance rel 0.001, abs 0)", 1, true), out)
    assert.truthy(out:find("4 passed, 1 failed", 1, true), out)
    assert.equal(1.5, require("wagner.json").decode(read(d .. "/baselines/a.json")).checks.v.value)
    -- --update takes the new value
    rc, out = run(d, "--update .")
    assert.equal(0, rc, out)
    assert.equal(1.6, require("wagner.json").decode(read(d .. "/baselines/a.json")).checks.v.value)
    rc = run(d, ".")
    assert.equal(0, rc)
    os.execute("rm -rf '" .. d .. "'")
  end)

  it("checks against a known value without a baseline, and fails when it is off", function()
    local d = suite()
    write(d .. "/c.lua", [[wagner.testing.near("e", math.exp(1), { expect = 2.7, abs = 1e-3 })]])
    local rc, out = run(d, "c.lua")
    assert.equal(1, rc)
    assert.truthy(out:find("e: expected 2.7, got 2.718281828 (tolerance rel 0, abs 0.001)", 1, true), out)
    os.execute("rm -rf '" .. d .. "'")
  end)

  it("refuses corrupt and foreign baselines, names used twice, and bad options", function()
    local d = suite()
    assert.equal(0, (run(d, ".")))
    write(d .. "/baselines/a.json", '{"format": "wagner-baseline", "version": 1, "che')
    local rc, out = run(d, ".")
    assert.equal(1, rc)
    assert.truthy(out:find("the baseline './baselines/a.json' of ./a.lua is not valid JSON", 1, true), out)
    write(d .. "/baselines/a.json", '{"format": "wagner-baseline", "version": 9, "checks": {}}')
    rc, out = run(d, ".")
    assert.equal(1, rc)
    assert.truthy(out:find("is version 9 of the format; this wagner reads version 1", 1, true), out)
    write(d .. "/baselines/a.json", '{"format": "something-else"}')
    rc, out = run(d, ".")
    assert.truthy(out:find("is not a wagner baseline", 1, true), out)
    write(d .. "/twice.lua", [[wagner.testing.equal("k", 1); wagner.testing.equal("k", 2)]])
    rc, out = run(d, "twice.lua")
    assert.equal(1, rc)
    assert.truthy(out:find("the check name 'k' is used twice in this script", 1, true), out)
    write(d .. "/notol.lua", [[wagner.testing.near("k", 1.0)]])
    rc, out = run(d, "notol.lua")
    assert.truthy(out:find("give a tolerance", 1, true), out)
    rc, out = run(d, "--jobs 0 .")
    assert.equal(1, rc)
    assert.truthy(out:find("--jobs needs a whole number >= 1, got 0", 1, true), out)
    rc, out = run(d, "--frobnicate")
    assert.truthy(out:find("unknown option '--frobnicate'", 1, true), out)
    os.execute("rm -rf '" .. d .. "'")
  end)

  it("reports a failing script, writes JUnit XML and runs scripts in parallel", function()
    local d = suite()
    write(d .. "/boom.lua", [[wagner.testing.equal("before", 1); error("boom at line 1")]])
    local rc, out = run(d, "--jobs 3 --junit '" .. d .. "/report.xml' .")
    assert.equal(1, rc)
    assert.truthy(out:find("FAIL ./boom.lua", 1, true), out)
    assert.truthy(out:find("the script failed: ./boom.lua:1: boom at line 1", 1, true), out)
    assert.truthy(out:find("ok   ./a.lua", 1, true) and out:find("ok   ./sub/b.lua", 1, true), out)
    local x = read(d .. "/report.xml")
    assert.truthy(x:find('<testsuite name="./a.lua" tests="4" failures="0" errors="0">', 1, true), x)
    assert.truthy(x:find('<testsuite name="./boom.lua" tests="1" failures="0" errors="1">', 1, true), x)
    assert.truthy(x:find('<error message="./boom.lua:1: boom at line 1', 1, true), x)
    assert.is_nil(read(d .. "/baselines/boom.json")) -- a failed script writes no baseline
    os.execute("rm -rf '" .. d .. "'")
  end)

  it("runs the example suite of docs/guide-testing.md against the published numbers", function()
    local d = os.tmpname()
    os.remove(d)
    assert(os.execute(string.format("mkdir -p '%s' && cp '%s'/examples/suite/*.lua '%s'/", d, src, d)))
    local rc, out = run(d, ".")
    assert.equal(0, rc, out)
    assert.truthy(out:find("9 passed, 0 failed", 1, true), out)
    os.execute("rm -rf '" .. d .. "'")
  end)
end)
