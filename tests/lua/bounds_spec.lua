-- Bounded work (docs/names.md): requests whose cost the arguments make unbounded are refused
-- with the function, the option, the number and the limit in the message.
local wg = require "wagner"

describe("bounded work", function()
  -- a normal form given by hand: omega = 2, so a period of pi (the delay branches are listed
  -- one per period up to tau_max)
  local nf = { omega = 2, dlambda = wg.complex(0.1, 0.05), c1 = wg.complex(-1, 0.3) }

  it("wagner.nform.delay_rom refuses an infinite or huge tau_max", function()
    local ok, msg = pcall(wg.nform.delay_rom, nf, { form = "vdp", tau_max = math.huge })
    assert.is_false(ok)
    assert.truthy(msg:find("wagner.nform.delay_rom: 'tau_max' must be finite, got inf", 1, true), msg)
    ok, msg = pcall(wg.nform.delay_rom, nf, { form = "vdp", tau_max = 1e9 })
    assert.is_false(ok)
    assert.truthy(msg:find("option 'tau_max' = 1e+09 asks for about 3.18e+08 branches", 1, true), msg)
    assert.truthy(msg:find("more than the limit 100000", 1, true), msg)
    -- within the limit it works: tau_max = 10 periods
    local r = wg.nform.delay_rom(nf, { form = "vdp", tau_max = 10 * math.pi })
    -- the delayed vdp match has two solution families, each repeating with the period pi
    assert.equal(20, #r)
    for i = 3, #r do assert.is_true(math.abs(r[i].tau - r[i - 2].tau - math.pi) < 1e-12) end
    for _, e in ipairs(r) do
      assert.is_true(e.feasible, e.reason)
      assert.is_true(e.tau <= 10 * math.pi * (1 + 1e-14))
    end
  end)

  it("names the argument of a wrong options table", function()
    local ok, msg = pcall(wg.nform.delay_rom, nf, 3)
    assert.is_false(ok)
    assert.truthy(msg:find("wagner.nform.delay_rom: bad argument #2 (options table expected, got 3)", 1, true), msg)
    ok, msg = pcall(wg.nform.delay_rom, nf, { form = "vdp", bogus = 1 })
    assert.is_false(ok)
    assert.truthy(msg:find("unknown option 'bogus' (allowed: allow_negative, form, scale, state, tau, tau_max, tol)", 1, true), msg)
  end)

  it("wagner.json.encode refuses deep nesting and values JSON cannot hold, naming where", function()
    local t, c = {}, nil
    c = t
    for _ = 1, 100000 do c.a = {}; c = c.a end
    local ok, msg = pcall(wg.json.encode, t)
    assert.is_false(ok)
    assert.truthy(msg:find("wagner.json.encode: tables nested deeper than 1000 levels (at $.a.a.a", 1, true), msg)
    ok, msg = pcall(wg.json.encode, { a = { b = print } })
    assert.is_false(ok)
    assert.equal("wagner.json.encode: value at $.a.b is a function, which JSON cannot represent", msg)
    ok, msg = pcall(wg.json.encode, { [true] = 1 })
    assert.is_false(ok)
    assert.truthy(msg:find("key of type boolean at $", 1, true), msg)
    -- 999 levels are fine
    t = {}
    c = t
    for _ = 1, 998 do c.a = {}; c = c.a end
    assert.equal(999 * 2 + 998 * 4, #wg.json.encode(t))
  end)

  it("wagner.cont.load bounds what a file can ask for and names itself and the file", function()
    local function load(text)
      local p = os.tmpname()
      local f = assert(io.open(p, "wb"))
      f:write(text)
      f:close()
      local ok, r = pcall(wg.cont.load, p)
      os.remove(p)
      return ok, r, p
    end
    -- found by the branch_json fuzz harness: nx = 22147483648 asked for 16 GB
    local ok, msg = load('{"format":"wagner.Branch/1","nx":22147483648,"param":"mu","points":[]}')
    assert.is_false(ok)
    assert.truthy(msg:find("wagner.cont.load: '", 1, true), msg)
    assert.truthy(msg:find("field 'nx' must be in [1, 100000], got 22147483648", 1, true), msg)
    assert.is_nil(msg:find("branch_from", 1, true))
    -- found by the branch_json harness in CI: a multiplier that is not a pair raised the raw
    -- "attempt to index a number value"; an entry of x that is not a number was read as 0
    ok, msg = load('{"format":"wagner.Branch/1","nx":1,"param":"mu","points":[{"x":[1],"max":[1],"min":[1],"mu":[1],"p":0.1,"T":3}]}')
    assert.is_false(ok)
    assert.truthy(msg:find("points[1].mu[1] must be a pair {re, im} of numbers", 1, true), msg)
    ok, msg = load('{"format":"wagner.Branch/1","nx":1,"param":"mu","points":[{"x":["a"],"max":[1],"min":[1],"p":0.1,"T":3}]}')
    assert.is_false(ok)
    assert.truthy(msg:find("points[1].x[1] must be a number, got string", 1, true), msg)
    -- found by the branch_csv harness: a CSV cut after its first line
    ok, msg = load("# wagner.Branch/1 kind=lco param=mu\n")
    assert.is_false(ok)
    assert.truthy(msg:find("wagner.cont.load: '.-' has no column header after its first line"), msg)
  end)

  it("Branch:summary shows state names holding zeros, and checks its argument", function()
    -- a branch CSV whose one state is named "a<NUL>b" (found by the branch_csv harness)
    local p = os.tmpname()
    local f = assert(io.open(p, "wb"))
    f:write("# wagner.Branch/1 kind=lco param=mu\n",
            "index,label,mu,T,freq,stable,iters,ds,mu_err,x0_a\0b,max_a\0b,min_a\0b,mu1_re,mu1_im\n",
            "1,EP,0.1,3.14,0.318,true,2,0,1e-12,0.3,0.3,-0.3,1,0\n")
    f:close()
    local b = wg.cont.load(p)
    os.remove(p)
    local text = b:summary()
    assert.truthy(text:find("amp a\\0b", 1, true), text)
    local ok, msg = pcall(b.summary, b, { {} })
    assert.is_false(ok)
    assert.truthy(msg:find("Branch:summary: bad argument #1: entry 1 must be a state name or number, got table", 1, true), msg)
  end)
end)
