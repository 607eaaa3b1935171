-- Continuation of the freeplay LCOs of the Lee airfoil (Dimitriadis 2008 Secs. II and VI; the system of
-- tests/regression/freeplay_section_spec.lua: the pitch spring replaced by a freeplay spring of
-- the same stiffness and half-gap delta). The shooting flow is integrated with events on, so
-- the kinks at alpha = +-delta are located (engine/cont/shoot.c, "Nonsmooth systems"); f is
-- continuous, so the saltation matrix is the identity.
--
-- Independent references:
--   * homogeneity: the equations are piecewise linear with kinks at +-delta, so the LCOs of the
--     gap 2 delta are those of delta scaled by 2, with the same periods (exactly);
--   * the describing function of freeplay (see freeplay_section_spec.lua), exact as
--     A/delta -> infinity, and the linear flutter speeds of the system with pitch stiffness
--     kappa K_alpha (eigenvalues of a linear system);
--   * brute-force integration (DOP853 with events, run to convergence).
--
-- Towards the outer flutter speed U*_L = 6.2851 the branch grows without bound
-- (A (1 - U/U_L) -> constant). Downwards the symmetric branch loses stability at a
-- symmetry-breaking branch point (U* = 4.324, U/U_L = 0.688), regains it at another (1.379),
-- loses it to a Neimark-Sacker pair at 0.851, folds at U* = 0.8233 (A = 1.112 delta: the
-- minimum of the linear flutter speed over kappa, the dip of docs/methods/nonlinear.md) and
-- returns, unstable, towards the inner flutter speed (1.063) with A -> delta, where the orbit
-- grazes the gap edges and the continuation stops.
local wg = require "wagner"

local UL = 6.2851
local ref = require "freeplay_ref"
local freeplay_system, flutter_speed, amp_df = ref.freeplay_system, ref.flutter_speed, ref.amp_df
local kappa_df = ref.kappa_df

local function settle(sys, x0, T)
  local tr = wg.ode.solve(sys, { x0 = x0, t = T, method = "dop853", rtol = 1e-10, atol = 1e-14,
                                 dt = 0.05, progress = false })
  return tr, tr:lco { state = "alpha" }
end

local function find(b, label)
  local out = {}
  for _, sp in ipairs(b:special()) do if sp.label == label then out[#out + 1] = sp end end
  return out
end

describe("freeplay LCOs of the Lee airfoil by continuation", function()
  local delta = 0.001
  local ratios = { 0.93, 0.95, 0.97, 0.985 }
  local uz = {}
  for i, r in ipairs(ratios) do uz[i] = r * UL end
  local branches = {}
  for _, d in ipairs { delta, 2 * delta } do
    local sys = freeplay_system(0.9 * UL, d)
    local tr = settle(sys, { alpha = 20 * d }, 4000)
    branches[d] = wg.cont.lco(sys, tr, { param = "U", pmax = 0.99 * UL, uz = uz, progress = false })
  end

  it("starts from an integrated LCO and grows without bound towards U*_L", function()
    local b = branches[delta]
    assert.equal("EP", b:point(-1).label)
    assert.is_true(math.abs(b:point(-1).p / UL - 0.99) < 1e-9)
    local u = find(b, "UZ")
    assert.equal(#ratios, #u)
    local prev = 0
    for i, p in ipairs(u) do
      assert.is_true(p.stable == true)
      -- the kinks are located: the trivial multiplier is 1 to ~1e-10 (1e-9 without events)
      assert.is_true(p.mu_err < 1e-9, p.mu_err)
      local a = p.amp.alpha / delta
      assert.is_true(a > prev)
      prev = a
      -- A (1 - U/U_L) stays near 0.74 .. 0.79 (freeplay_section_spec.lua: 0.65 .. 0.85)
      local c = a * (1 - ratios[i])
      assert.is_true(c > 0.65 and c < 0.85, c)
      -- the describing function, whose error falls like delta / A
      local lo, hi = 0.3, 1
      for _ = 1, 40 do
        local m = 0.5 * (lo + hi)
        if flutter_speed(m, 3, 7) < p.p then lo = m else hi = m end
      end
      local pred = amp_df(0.5 * (lo + hi))
      assert.is_true(math.abs(a / pred - 1) < 2.5 / a + 0.003,
                     string.format("U/U_L = %.3f: A/delta = %.4f, describing function %.4f", ratios[i], a, pred))
    end
  end)

  it("scales exactly with the gap", function()
    local u1, u2 = find(branches[delta], "UZ"), find(branches[2 * delta], "UZ")
    assert.equal(#u1, #u2)
    for i = 1, #u1 do
      assert.is_true(math.abs(u2[i].amp.alpha / u1[i].amp.alpha - 2) < 1e-8, u2[i].amp.alpha / u1[i].amp.alpha)
      assert.is_true(math.abs(u2[i].amp.h / u1[i].amp.h - 2) < 1e-8)
      assert.is_true(math.abs(u2[i].T / u1[i].T - 1) < 1e-10)
    end
  end)

  it("agrees with brute-force integration", function()
    local u = find(branches[delta], "UZ")
    for _, i in ipairs { 2, 3 } do
      local sys = freeplay_system(u[i].p, delta)
      local _, r = settle(sys, { alpha = 1.2 * u[i].amp.alpha }, 6000)
      assert.equal("lco", r.kind, r.reason)
      assert.is_true(math.abs(u[i].amp.alpha / r.amp.alpha - 1) < 1e-4, u[i].amp.alpha / r.amp.alpha)
      assert.is_true(math.abs(u[i].amp.h / r.amp.h - 1) < 1e-4)
      assert.is_true(math.abs(u[i].T / r.period - 1) < 1e-6)
    end
  end)

  describe("downwards from U/U_L = 0.9", function()
    local sys = freeplay_system(0.9 * UL, delta)
    local tr = settle(sys, { alpha = 20 * delta }, 4000)
    local b = wg.cont.lco(sys, tr, { param = "U", dir = -1, pmin = 0.5, dsmax = 0.2, max_steps = 400,
                                     uz = { 1.2, 1.0 }, progress = false })

    it("breaks the symmetry twice, then loses stability to a torus", function()
      local bp = find(b, "BP")
      assert.equal(2, #bp)
      assert.is_true(math.abs(bp[1].p - 4.324) < 0.01, bp[1].p)
      assert.is_true(math.abs(bp[2].p - 1.3794) < 0.002, bp[2].p)
      -- unstable between the branch points, stable below the second down to the NS point
      for _, p in ipairs(b:points()) do
        if p.label == "" and p.p < bp[1].p - 0.05 and p.p > bp[2].p + 0.01 then
          assert.is_true(p.stable == false, p.p)
        end
      end
      local ns = find(b, "NS")
      assert.is_true(#ns >= 1)
      assert.is_true(math.abs(ns[1].p - 0.851) < 0.01, ns[1].p)
      local m = ns[1].multipliers
      local pair = 0
      for i = 1, #m do
        if wg.is_complex(m[i]) and math.abs(m[i].im) > 0.1 then
          pair = math.max(pair, math.sqrt(m[i].re ^ 2 + m[i].im ^ 2))
        end
      end
      assert.is_true(math.abs(pair - 1) < 0.05, pair) -- a complex pair on the unit circle
    end)

    it("folds where the linear flutter speed of kappa K_alpha is lowest, and returns to the inner flutter speed with A -> delta", function()
      local lp = find(b, "LP")
      assert.equal(1, #lp)
      -- the dip: min over kappa of the flutter speed of the kappa K_alpha system
      local best, kbest = math.huge, 0
      for k = 0.01, 0.07, 0.005 do
        local u = flutter_speed(k, 0.5, 2)
        if u < best then best, kbest = u, k end
      end
      -- (observed: LP 0.8233, minimum 0.8212 at kappa = 0.025 on this grid: 0.25 %)
      assert.is_true(math.abs(lp[1].p / best - 1) < 0.01, string.format("LP %.4f, min flutter speed %.4f", lp[1].p, best))
      local a = lp[1].amp.alpha / delta
      assert.is_true(math.abs(a - 1.112) < 0.005, a)
      -- its describing-function stiffness is near that of the dip (observed 0.038 vs 0.025:
      -- the describing function is inexact at A ~ delta)
      assert.is_true(math.abs(kappa_df(1 / a) - kbest) < 0.02, kappa_df(1 / a))
      -- past the fold: unstable, the amplitude falls towards delta, the period grows, and the
      -- continuation ends near the inner flutter speed
      local last = b:point(-1)
      assert.is_true(last.stable == false)
      assert.is_true(last.amp.alpha / delta < 1.01, last.amp.alpha / delta)
      local U_inner = flutter_speed(0, 0.5, 3)
      assert.is_true(last.p > 1.04 and last.p < U_inner, last.p)
      -- UZ: 1.2 on the stable sheet, 1.0 on the stable and on the unstable sheets
      local u = find(b, "UZ")
      assert.equal(3, #u)
      assert.is_true(u[1].stable == true and u[2].stable == true and u[3].stable == false)
      assert.is_true(u[3].amp.alpha < u[2].amp.alpha)
    end)

    it("agrees with brute-force integration on the stable sheet below U*_L, and the unstable sheet separates the LCO from the equilibrium", function()
      local u = find(b, "UZ")
      for i = 1, 2 do
        local s2 = freeplay_system(u[i].p, delta)
        local _, r = settle(s2, { alpha = 1.3 * u[i].amp.alpha }, 8000)
        assert.equal("lco", r.kind, r.reason)
        assert.is_true(math.abs(u[i].amp.alpha / r.amp.alpha - 1) < 1e-4, u[i].amp.alpha / r.amp.alpha)
        assert.is_true(math.abs(u[i].T / r.period - 1) < 1e-6)
      end
      -- at U* = 1: a start 1 % outside the unstable LCO (the state scaled by 1.01) reaches the
      -- stable one, a start 1 % inside decays into the gap (observed: 0.999 and 0.99 decay,
      -- 1.001 and 1.01 reach the LCO)
      local s2 = freeplay_system(1.0, delta)
      local x = u[3].x
      local function scaled(c)
        local y = {}
        for i = 1, #x do y[i] = c * x(i, 1) end
        return y
      end
      local _, r = settle(s2, scaled(1.01), 8000)
      assert.equal("lco", r.kind, r.reason)
      assert.is_true(math.abs(r.amp.alpha / u[2].amp.alpha - 1) < 1e-4)
      _, r = settle(s2, scaled(0.99), 8000)
      assert.equal("decayed", r.kind, r.reason)
    end)
  end)
end)
