-- A pitch-freeplay section (Dimitriadis 2008 Sec. VI, Eq. 54, applied to the Lee airfoil of Sec. V):
-- the pitch spring of the Lee airfoil replaced by a freeplay spring of the same stiffness and
-- half-gap delta. Dimitriadis 2008 (for its transport aircraft): the LCOs are governed by two linear
-- systems, the inner one with zero stiffness in the freeplay spring and the outer one with the
-- full stiffness; LCOs start at the inner system's flutter speed with amplitude about delta and
-- grow without bound as the outer system's flutter speed is approached.
--
-- Independent references used here:
--   * the outer flutter speed: the linear Lee airfoil, U*_L = 6.2851 (Lee et al. 1999);
--   * the inner flutter speed: eigenvalues of the inner linear system (the system's Jacobian
--     inside the gap), a linear computation separate from the time integration;
--   * the describing function of freeplay (the equivalent stiffness of a harmonic motion of
--     amplitude A, kappa(A) = 1 - (2/pi)(asin(d/A) + (d/A) sqrt(1 - (d/A)^2))): an LCO of
--     amplitude A sits where the linear system with stiffness kappa K flutters. It is exact as
--     A/delta -> infinity (the motion is then harmonic and spends a vanishing fraction of the
--     cycle in the gap), which is the limit the outer boundary probes;
--   * homogeneity: the equations are piecewise linear with kinks at +-delta, so x(t; c delta)
--     = c x(t; delta) exactly: amplitudes scale with delta and periods do not change.
local wg = require "wagner"

local UL = 6.2851
local ref = require "freeplay_ref"
local freeplay_system, flutter_speed, amp_df = ref.freeplay_system, ref.flutter_speed, ref.amp_df

local function run(U, delta, x0, T)
  local sys = freeplay_system(U, delta)
  local tr = wg.ode.solve(sys, { x0 = x0, t = T or 6000, method = "dop853", rtol = 1e-10, atol = 1e-14,
                                 dt = 0.05, progress = false })
  return tr:lco { state = "alpha" }, tr, sys
end

describe("pitch freeplay on the Lee airfoil (Dimitriadis 2008 Sec. VI)", function()
  local delta = 0.001
  local U_inner = flutter_speed(0, 0.5, 3)

  it("has the inner and outer linear systems bracketing the LCO range", function()
    -- the outer system is the linear Lee airfoil
    assert.is_true(math.abs(flutter_speed(1, 5, 7) - UL) < 1e-4 * UL)
    assert.is_true(U_inner > 0.9 and U_inner < 1.2, U_inner)
  end)

  it("settles inside the gap below the inner flutter speed, and has LCOs of amplitude near delta above it", function()
    local r = run(0.7 * U_inner, delta, { alpha = 3 * delta })
    assert.equal("decayed", r.kind, r.reason)
    r = run(1.2 * U_inner, delta, { alpha = 3 * delta })
    assert.equal("lco", r.kind, r.reason)
    assert.is_true(r.amp.alpha > delta and r.amp.alpha < 2 * delta, r.amp.alpha / delta)
  end)

  -- (in between, around U/U_L = 0.5 .. 0.7, the LCOs are asymmetric or not periodic: the
  -- describing function does not apply there and nothing is asserted)
  it("grows without bound towards the outer flutter speed, as the describing function predicts there", function()
    local prev = 0
    for _, ratio in ipairs { 0.8, 0.9, 0.97, 0.985 } do
      local U = ratio * UL
      local r = run(U, delta, { alpha = 5 * delta / (1 - ratio) }, 8000)
      assert.equal("lco", r.kind, r.reason)
      local a = r.amp.alpha / delta
      assert.is_true(a > prev)
      prev = a
      if ratio >= 0.9 then
        -- kappa(U): the stiffness fraction whose linear system flutters at U
        local lo, hi = 0.3, 1
        for _ = 1, 40 do
          local m = 0.5 * (lo + hi)
          if flutter_speed(m, 3, 7) < U then lo = m else hi = m end
        end
        local pred = amp_df(0.5 * (lo + hi))
        -- the describing function's error falls as delta/A: 4 % at A/delta ~ 8, < 1 % at ~ 50
        -- (observed 3.7 %, 0.9 %, 0.45 %); allow 2.5 delta/A + 0.3 %
        local tol = 2.5 / a + 0.003
        assert.is_true(math.abs(a / pred - 1) < tol, string.format("U/U_L = %.3f: A/delta = %.4f, describing function %.4f", ratio, a, pred))
      end
    end
    -- the amplitude is about c / (U_L - U): A (1 - U/U_L) within 10 % over 0.9 .. 0.985
    assert.is_true(prev * 0.015 > 0.65 and prev * 0.015 < 0.85)
    -- beyond the outer flutter speed the motion grows
    local r = run(1.02 * UL, delta, { alpha = 5 * delta }, 3000)
    assert.equal("growing", r.kind, r.reason)
  end)

  it("scales exactly with the gap, and stops on the gap edges", function()
    local r1, tr1, sys = run(0.9 * UL, delta, { alpha = 20 * delta }, 3000)
    local r2 = run(0.9 * UL, 2 * delta, { alpha = 40 * delta }, 3000)
    assert.is_true(math.abs(r2.amp.alpha / r1.amp.alpha - 2) < 1e-7)
    assert.is_true(math.abs(r2.period / r1.period - 1) < 1e-9)
    local ev = tr1:events()
    assert.is_true(#ev > 100)
    -- the event state lies on the gap edge: the event time is located to event_tol = 1e-12
    -- and |alpha'| < 0.05 here, so |g| < 5e-14 (rounding of alpha is ~1e-19)
    for k = #ev - 10, #ev do
      local g = sys:switching(ev[k].x)
      assert.is_true(math.abs(g[ev[k].index]) < 5e-14, g[ev[k].index])
    end
  end)
end)
