-- wagner.flutter.det: the flutter point of a frequency-domain model by Newton on the flutter
-- determinant, checked against independent values: the Routh-Hurwitz boundary of the
-- quasi-steady Hodges & Pierce section (closed-form quartic, tests/c/test_flutter.c), and the
-- exact-Theodorsen point of the same section by the p-k method (a second method; 2.183915,
-- docs/methods/flutter.md), and the Goland wing's tabulated Q(ik) against its p-k crossing.
local wg = require "wagner"

local function rel(a, b) return math.abs(a - b) / math.abs(b) end

local testutil = require "testutil"
local UH = testutil.HP_UF
local hp_quasi_steady = testutil.hp_section

describe("wagner.flutter.det", function()
  it("finds the Routh-Hurwitz flutter point of the quasi-steady section", function()
    local m = hp_quasi_steady()
    local pk = wg.flutter.pk(m, { V = wg.linspace(0.05, 2, 40) }).flutter[1]
    local d = wg.flutter.det(m, { V = 1.1 * UH, omega = 0.9 * pk.omega })
    assert.is_true(rel(d.V, UH) < 1e-10, d.V)
    assert.equal(d.V, d.p)
    assert.is_true(rel(d.omega, pk.omega) < 1e-8)
    assert.is_true(rel(d.k, d.omega / d.V) < 1e-14)
    assert.is_true(rel(d.q, 0.5 * 2 * d.V ^ 2) < 1e-14) -- the model's own density, 2
    assert.is_true(d.iterations >= 2 and d.iterations <= 50)
  end)

  it("agrees with p-k on exact Theodorsen aerodynamics and on the Goland wing's table", function()
    local sec = wg.model.section(wg.data.load("hodges_pierce_section"))
    local c = wg.flutter.pk(sec, { V = wg.linspace(1, 3, 41) }).flutter[1]
    local d = wg.flutter.det(sec, { V = 2.0, omega = 0.7 })
    assert.is_true(math.abs(d.V - 2.183915) < 1e-6, d.V)
    assert.is_true(rel(d.V, c.V) < 1e-9 and rel(d.omega, c.omega) < 1e-8)
    local g = wg.data.load("goland/goland")
    local model = wg.model.from_op4 { file = wg.data.models_dir() .. "/goland/goland.op4", k = g.k, bref = g.bref }
    local pk = wg.flutter.pk(model, { V = wg.linspace(100, 160, 31), rho = 1.225 }).flutter[1]
    local dg = wg.flutter.det(model, { V = 130, omega = 65, rho = 1.225 })
    -- the table is splined in k the same way for both methods
    assert.is_true(rel(dg.V, pk.V) < 1e-6, dg.V .. " vs " .. pk.V)
    assert.is_true(rel(dg.omega, pk.omega) < 1e-6)
  end)

  it("refuses bad input and says when there is no flutter point near the guess", function()
    local m = hp_quasi_steady()
    local cases = {
      { { V = 1 }, "give the guess: options 'V' (m/s) and 'omega' (rad/s)" },
      { { V = -1, omega = 1 }, "the guess V must be > 0, got -1" },
      { { V = 1, omega = 1, tol = 1e-20 }, "tol must be >= 1e-15" },
      { { V = 1, omega = 1, bogus = 1 }, "unknown option 'bogus'" },
      { { V = 1, omega = 1, max_iter = 0 }, "option 'max_iter' must be in [1, 100000], got 0" },
    }
    for _, c in ipairs(cases) do
      local ok, msg = pcall(wg.flutter.det, m, c[1])
      assert.is_false(ok)
      assert.truthy(msg:find("wagner.flutter.det", 1, true) and msg:find(c[2], 1, true), msg)
    end
    local ok, msg = pcall(wg.flutter.det, m, { V = 1, omega = 1, max_iter = 1 })
    assert.is_false(ok)
    assert.truthy(msg:find("did not converge in max_iter = 1", 1, true), msg)
    ok, msg = pcall(wg.flutter.det, 3, { V = 1, omega = 1 })
    assert.is_false(ok)
    assert.truthy(msg:find("wagner.flutter.det: bad argument #1", 1, true), msg)
  end)
end)
