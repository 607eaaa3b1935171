-- Rational function approximation, checked against functions whose rational form is known
-- exactly (so the fit must recover them), against growing lag counts (the error must fall),
-- and the augmented state space against the frequency-domain Q it came from (the p-method on
-- the state space and p-k on the fitted Q(ik) are both exact at a flutter point, so they must
-- agree).
local wg = require "wagner"
local M = wg.mat

local function ik(k) return wg.complex(0, k) end

-- Q(ik) = A0 + A1 ik + A2 (ik)^2 + sum_j Aj[j] ik / (ik + b[j]), tabulated at ks
local function roger_table(A0, A1, A2, Aj, b, ks)
  local Q = {}
  for l, k in ipairs(ks) do
    local z = A0 + ik(k) * A1 + (ik(k) * ik(k)) * A2
    for j = 1, #b do z = z + (ik(k) / (ik(k) + b[j])) * Aj[j] end
    Q[l] = z
  end
  return Q
end

local ks = {}
for l = 1, 16 do ks[l] = (l - 1) * 0.1 end -- 0 .. 1.5

describe("wagner.rfa", function()
  local n = 3
  local A0 = M.random(n, n, { seed = 1, dist = "symmetric" })
  local A1 = M.random(n, n, { seed = 2, dist = "symmetric" })
  local A2 = M.random(n, n, { seed = 3, dist = "symmetric" }) * 0.2
  local Aj = { M.random(n, n, { seed = 4, dist = "symmetric" }), M.random(n, n, { seed = 5, dist = "symmetric" }) }
  local b = { 0.2, 0.6 }
  local Q = roger_table(A0, A1, A2, Aj, b, ks)

  it("Roger least squares recovers a Roger-form Q exactly when given its lags", function()
    local r = wg.rfa.fit({ k = ks, Q = Q }, { method = "roger", lags = b })
    local c = r:coefficients()
    -- least squares on exact data: residual at rounding level (16 k, condition ~1e3)
    assert.is_true(c.A0:allclose(A0, 0, 1e-10))
    assert.is_true(c.A1:allclose(A1, 0, 1e-10))
    assert.is_true(c.A2:allclose(A2, 0, 1e-10))
    assert.is_true(c.A[1]:allclose(Aj[1], 0, 1e-9))
    assert.is_true(c.A[2]:allclose(Aj[2], 0, 1e-9))
    assert.is_true(r:info().max_err < 1e-10)
    assert.equal(2 * n, r:info().states)
    -- and evaluates between the tabulated points
    local k = 0.437
    local truth = roger_table(A0, A1, A2, Aj, b, { k })[1]
    assert.is_true(r:eval(k):allclose(truth, 0, 1e-10))
  end)

  it("finds the lags by optimisation from a poor start", function()
    local r = wg.rfa.fit({ k = ks, Q = Q }, { method = "roger", lags = { 0.05, 1.2 }, optimize = true })
    local info = r:info()
    table.sort(info.lags)
    -- BOBYQA on log-lags to its relative tolerance; the fit error then falls to ~1e-7
    assert.is_true(math.abs(info.lags[1] - 0.2) < 2e-3, "lag 1 = " .. info.lags[1])
    assert.is_true(math.abs(info.lags[2] - 0.6) < 6e-3, "lag 2 = " .. info.lags[2])
    assert.is_true(info.rms < 1e-5, "rms = " .. info.rms)
    local fixed = wg.rfa.fit({ k = ks, Q = Q }, { method = "roger", lags = { 0.05, 1.2 } })
    assert.is_true(info.rms < 1e-3 * fixed:info().rms)
  end)

  -- a "richer" truth: six lags spread over the range; fits with fewer lags must improve as
  -- lags are added
  local b6 = { 0.05, 0.15, 0.3, 0.5, 0.9, 1.6 }
  local Aj6 = {}
  for j = 1, 6 do Aj6[j] = M.random(n, n, { seed = 10 + j, dist = "symmetric" }) * (1 / j) end
  local Q6 = roger_table(A0, A1, A2, Aj6, b6, ks)

  it("the error falls as lags are added (Roger and matrix Pade)", function()
    local prev_r, prev_p = math.huge, math.huge
    for nl = 0, 4 do
      local rr = wg.rfa.fit({ k = ks, Q = Q6 }, { method = "roger", nlags = nl, optimize = nl > 0 })
      local rp = wg.rfa.fit({ k = ks, Q = Q6 }, { method = "pade", nlags = nl, optimize = nl > 0 })
      local er, ep = rr:info().rms, rp:info().rms
      assert.is_true(er < prev_r, string.format("roger nl=%d rms %.3g (previous %.3g)", nl, er, prev_r))
      assert.is_true(ep < prev_p * 1.0000001, string.format("pade nl=%d rms %.3g (previous %.3g)", nl, ep, prev_p))
      -- per-column lags can only help: Pade is at least as good as Roger with the same count
      assert.is_true(ep <= er * 1.05, string.format("nl=%d: pade %.3g vs roger %.3g", nl, ep, er))
      prev_r, prev_p = er, ep
    end
  end)

  it("minimum state reaches the error of Roger with fewer lag states", function()
    local roger = wg.rfa.fit({ k = ks, Q = Q6 }, { method = "roger", nlags = 2, optimize = true })
    local ms = wg.rfa.fit({ k = ks, Q = Q6 }, { method = "minstate", nlags = 4, optimize = true })
    assert.equal(6, roger:info().states)
    assert.equal(4, ms:info().states)
    assert.is_true(ms:info().rms <= 1.5 * roger:info().rms,
      string.format("minimum state %.3g vs Roger %.3g", ms:info().rms, roger:info().rms))
  end)

  it("minimum state recovers a minimum-state Q exactly", function()
    local D = M.random(n, 2, { seed = 21, dist = "symmetric" })
    local E = M.random(2, n, { seed = 22, dist = "symmetric" })
    local bm = { 0.25, 0.8 }
    local Qm = {}
    for l, k in ipairs(ks) do
      local L = M.zeros(2, 2, "complex")
      for q = 1, 2 do L:set(q, q, ik(k) / (ik(k) + bm[q])) end
      Qm[l] = A0 + ik(k) * A1 + (ik(k) * ik(k)) * A2 + D * L * E
    end
    local r = wg.rfa.fit({ k = ks, Q = Qm }, { method = "minstate", lags = bm, max_iter = 500 })
    assert.is_true(r:info().max_err < 1e-6, "max error " .. r:info().max_err)
  end)

  it("exact_k0 reproduces Q(0) exactly", function()
    local r = wg.rfa.fit({ k = ks, Q = Q6 }, { method = "roger", nlags = 1, exact_k0 = true })
    assert.is_true(r:eval(0):allclose(Q6[1], 0, 1e-14))
    local e = r:errors()
    assert.equal(#ks, #e)
    assert.is_true(e[1]:max() < 1e-14)
  end)

  it("the state space agrees with the fitted Q(ik) at the flutter point (P-LS vs p-k)", function()
    -- the quickstart section (Hodges & Pierce, C(k) = 1) plus a lag term: Q = Q_qs + A3 ik/(ik + 0.3)
    local mu, a, xa, r2, sig = 20, -0.2, 0.1, 0.24, 0.4
    local ca, cb = 0.5 + a, 0.5 - a
    local Q0 = -2 / mu * M { { 0, 1 }, { 0, -ca } }
    local Q1 = -1 / mu * M { { 2, 1 + 2 * cb }, { -2 * ca, cb * (1 - 2 * ca) } }
    local Q2 = -1 / mu * M { { 1, -a }, { -a, 1 / 8 + a * a } }
    local A3 = 0.02 * M { { 1, 0.5 }, { -0.3, 0.2 } }
    local base = wg.model.polynomial { M = M { { 1, xa }, { xa, r2 } }, K = M { { sig ^ 2, 0 }, { 0, r2 } },
      Q = { Q0, Q1, Q2 }, bref = 1, rho = 2 }
    local kt = {}
    for l = 1, 21 do kt[l] = (l - 1) * 0.1 end
    local Qt = roger_table(Q0, Q1, Q2, { A3 }, { 0.3 }, kt)
    for _, method in ipairs { "roger", "pade", "minstate" } do
      local r = wg.rfa.fit({ k = kt, Q = Qt }, { method = method, nlags = method == "minstate" and 2 or 1,
        lags = method ~= "minstate" and { 0.3 } or nil, optimize = method == "minstate" })
      local rm = r:model(base)
      local V = wg.linspace(0.05, 2, 40)
      local pls = wg.flutter.p(rm, { V = V })
      local pk = wg.flutter.pk(rm, { V = V })
      assert.is_true(#pls.flutter >= 1 and #pk.flutter >= 1, method)
      local a1, b1 = pls.flutter[1], pk.flutter[1]
      assert.is_true(math.abs(a1.V - b1.V) < 1e-7 * b1.V, string.format("%s: P-LS %.10g vs p-k %.10g", method, a1.V, b1.V))
      assert.is_true(math.abs(a1.omega - b1.omega) < 1e-7 * b1.omega)
    end
  end)

  it("refuses bad input with clear messages", function()
    local cases = {
      { function() return wg.rfa.fit({ k = ks, Q = Q }, { method = "cubic" }) end, "option 'method' must be \"roger\", \"pade\" or \"minstate\"" },
      { function() return wg.rfa.fit({ k = { 0, 0.2, 0.1 }, Q = { Q[1], Q[2], Q[3] } }, {}) end, "reduced frequencies must increase: k[3] = 0.1 after k[2] = 0.2" },
      { function() return wg.rfa.fit({ k = ks, Q = { Q[1] } }, {}) end, "1 Q matrices for 16 reduced frequencies" },
      { function() return wg.rfa.fit({ k = { 0.1, 0.2 }, Q = { Q[2], Q[3] } }, { nlags = 4 }) end, "tabulate more k or use fewer lags" },
      { function() return wg.rfa.fit({ k = { 0.1, 0.2, 0.3, 0.4, 0.5 }, Q = { Q[2], Q[3], Q[4], Q[5], Q[6] } }, { exact_k0 = true }) end, "exact_k0 needs k = 0 in the table" },
      { function() return wg.rfa.fit({ k = ks, Q = Q }, { lags = { 0.1, -1 } }) end, "lag 2 is -1; lags must be > 0" },
      { function() return wg.rfa.fit({ k = ks, Q = Q }, { bogus = 1 }) end, "unknown option 'bogus'" },
    }
    for i, c in ipairs(cases) do
      local ok, msg = pcall(c[1])
      assert.is_false(ok, "case " .. i)
      assert.truthy(tostring(msg):find(c[2], 1, true), "case " .. i .. ": " .. tostring(msg))
    end
  end)
end)
