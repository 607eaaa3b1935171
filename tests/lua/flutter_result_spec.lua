-- The flutter result as data (docs/names.md): the settled names (p beside V, status, reason,
-- warnings), to_table / from_table and save / load bit for bit, refused files, and the warning
-- for a path that starts above its flutter speed.
local wg = require "wagner"

-- The Hodges & Pierce section (testutil.hp_section: quasi-steady aerodynamics, rho = 2
-- so speeds are U*), whose flutter boundary U_F = 0.937649312075 comes from the Routh-Hurwitz
-- determinant of its characteristic quartic (tests/c/test_flutter.c), independently of the solvers.
local testutil = require "testutil"
local UH = testutil.HP_UF
local hp_section = testutil.hp_section

local function tmpfile(text)
  local p = os.tmpname()
  if text then
    local f = assert(io.open(p, "wb"))
    f:write(text)
    f:close()
  end
  return p
end

local function same_vec(a, b)
  if #a ~= #b then return false end
  for i = 1, #a do
    local x, y = a(i), b(i)
    if type(x) == "number" then
      if not (x == y or (x ~= x and y ~= y)) then return false end
    elseif not (x.re == y.re and x.im == y.im) then
      return false
    end
  end
  return true
end

describe("FlutterResult", function()
  local m = hp_section()

  it("names the parameter p as well as V, and says how it ended", function()
    local r = wg.flutter.pk(m, { V = wg.linspace(0.05, 2, 40) })
    assert.equal("V", r.param)
    assert.equal(r.flutter[1].V, r.flutter[1].p)
    assert.is_true(math.abs(r.flutter[1].p - UH) < 1e-8 * UH)
    assert.equal("ok", r.status)
    assert.equal("", r.reason)
    assert.same({}, r.warnings)
    assert.equal("ok", r:summary().status)
  end)

  it("warns when the path starts above the flutter speed, and not below it", function()
    -- U_F = 0.9376: a path from 1.0 starts with mode 2 already unstable
    local r = wg.flutter.pk(m, { V = wg.linspace(1.0, 2, 11), warn = false })
    assert.equal(0, #r.flutter)
    assert.equal(1, #r.warnings)
    assert.truthy(r.warnings[1]:find("mode 2 is already unstable at the first point", 1, true), r.warnings[1])
    assert.truthy(tostring(r):find("warning: mode 2", 1, true))
    assert.equal(1, #r:summary().warnings)
    local rp = wg.flutter.p(m, { V = wg.linspace(1.0, 2, 11), warn = false })
    assert.equal(1, #rp.warnings)
    -- below U_F every root is damped at the first point
    assert.same({}, wg.flutter.pk(m, { V = wg.linspace(0.5, 0.9, 5) }).warnings)
    local ok, msg = pcall(wg.flutter.pk, m, { V = { 1, 2 }, warn = 1 })
    assert.is_false(ok)
    assert.truthy(msg:find("wagner.flutter.pk: option 'warn' must be a boolean", 1, true), msg)
  end)

  for _, method in ipairs { "p", "pk", "k" } do
    it("round-trips through to_table/from_table and save/load bit for bit (" .. method .. ")", function()
      local r = method == "k" and wg.flutter.k(m, { k = wg.linspace(2, 0.3, 30) })
                 or wg.flutter[method](m, { V = wg.linspace(0.05, 2, 25) })
      local path = tmpfile()
      r:save(path)
      local r2 = wg.flutter.load(path)
      os.remove(path)
      local r3 = wg.flutter.from_table(r:to_table())
      for _, x in ipairs { r2, r3 } do
        assert.equal(getmetatable(r), getmetatable(x))
        assert.equal(r.method, x.method)
        assert.equal(r.npts, x.npts)
        assert.equal(#r.crossings, #x.crossings)
        for i, c in ipairs(r.crossings) do
          for _, k in ipairs { "V", "p", "rho", "mach", "q", "k", "omega", "f", "mode", "kind" } do
            assert.equal(c[k], x.crossings[i][k])
          end
        end
        for j, mo in ipairs(r.modes) do
          for _, f in ipairs { "V", "rho", "mach", "k", "g", "iterations", "s", "omega", "f", "zeta" } do
            assert.is_true(same_vec(mo[f], x.modes[j][f]), method .. " mode " .. j .. " " .. f)
          end
          assert.is_true(mo.shapes == x.modes[j].shapes or (mo.shapes - x.modes[j].shapes):norm() == 0)
        end
        assert.equal(r:json(), x:json())
        assert.equal(r.flutter[1].V, x.flutter[1].V)
      end
    end)
  end

  it("refuses files and tables that are not flutter results, naming the fault", function()
    local r = wg.flutter.pk(m, { V = wg.linspace(0.05, 2, 10) })
    local good = wg.json.encode(r:to_table())
    local cases = {
      { good:sub(1, #good // 2), "is not JSON" },
      { '{"format": "wagner-branch", "version": 1}', "not a flutter result" },
      { '{"format": "wagner-flutter", "version": 7}', "version 7 of the flutter result format" },
    }
    for _, c in ipairs(cases) do
      local p = tmpfile(c[1])
      local ok, msg = pcall(wg.flutter.load, p)
      os.remove(p)
      assert.is_false(ok)
      assert.truthy(msg:find("wagner.flutter.load", 1, true), msg)
      assert.truthy(msg:find(c[2], 1, true), msg)
    end
    local t = r:to_table()
    t.modes[1].g[3] = "x"
    local ok, msg = pcall(wg.flutter.from_table, t)
    assert.is_false(ok)
    assert.truthy(msg:find("wagner.flutter.from_table: modes[1].g[3] must be a number", 1, true), msg)
    t = r:to_table()
    t.modes[2].s_re = { 1, 2 }
    ok, msg = pcall(wg.flutter.from_table, t)
    assert.is_false(ok)
    assert.truthy(msg:find("modes[2].s_re must be a list of 10 numbers, got a list of 2", 1, true), msg)
    ok, msg = pcall(wg.flutter.load, "/nonexistent/dir/r.json")
    assert.is_false(ok)
    assert.truthy(msg:find("wagner.flutter.load: cannot open", 1, true), msg)
  end)

  it("keeps non-finite values through a file", function()
    local r = wg.flutter.pk(m, { V = wg.linspace(0.05, 2, 10) })
    local t = r:to_table()
    t.modes[1].g[2] = "nan"
    local r2 = wg.flutter.from_table(t)
    local g = r2.modes[1].g(2)
    assert.is_true(g ~= g)
  end)

  it("names the table's range, not the iteration, when a root needs a k the table lacks", function()
    -- the Goland wing's Q(ik) tabulated only up to k = 2 (from the bundled model's own table):
    -- at 20 m/s the torsion modes need k = omega b / V of about 3.6
    local g = wg.data.load("goland/goland")
    local full = wg.model.from_op4 { file = wg.data.models_dir() .. "/goland/goland.op4", k = g.k, bref = g.bref }
    local Mm, _, Kk = full:matrices()
    local ks, Q = {}, {}
    for _, k in ipairs(g.k) do
      if k <= 2 then ks[#ks + 1] = k; Q[#Q + 1] = full:Q(k) end
    end
    local m = wg.model.modal { M = Mm, K = Kk, k = ks, Q = Q, bref = g.bref }
    local ok, msg = pcall(wg.flutter.pk, m, { V = wg.linspace(20, 200, 10), rho = 1.225 })
    assert.is_false(ok)
    assert.truthy(msg:find("wagner.flutter.pk: p-k cannot start mode", 1, true), msg)
    assert.truthy(msg:find("above the last tabulated k = 2", 1, true), msg)
    assert.is_nil(msg:find("did not converge", 1, true))
    -- from a speed the table covers for the three lowest modes (mode 3 needs k = 2.23 at
    -- 100 m/s, 1.86 at 120; mode 4 more), the same
    -- model flutters where the full table says
    local r = wg.flutter.pk(m, { V = wg.linspace(120, 160, 9), rho = 1.225, nmodes = 3 })
    local rf = wg.flutter.pk(full, { V = wg.linspace(120, 160, 9), rho = 1.225, nmodes = 3 })
    assert.is_true(math.abs(r.flutter[1].V / rf.flutter[1].V - 1) < 1e-3, r.flutter[1].V)
  end)
end)
