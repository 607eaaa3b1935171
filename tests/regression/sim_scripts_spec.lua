-- The time-integration scripts under scripts/sim/ (the Lee et al. airfoil with cubic pitch
-- stiffness beta_alpha = 80, Dimitriadis 2008 = Dimitriadis, J. Aircraft 45(3) 2008, Sec. V, Figs. 1-2):
-- each runs, prints its summary, and with --json ends with one JSON object whose figures match
-- the published picture.
--
-- Published: supercritical Hopf at U*_L = 6.29 (6.2851, Lee et al. 1999); the LCO branch folds at
-- U*/U*_L = 2.35 and back at 1.85 (by continuation), so two stable LCOs coexist in between and
-- the jump seen by numerical integration near U*/U*_L = 2 (Fig. 1) depends on the initial
-- conditions; the LCO frequency is about 0.06 rad per unit of U t / b before the jump and about
-- 0.045 after (Fig. 2c). Frequencies below are per unit of Lee's time U t / b (ours, omega_alpha
-- t, divided by U*). The model-level checks of the same case (Hopf point, integrator agreement,
-- two LCOs at 2.2) are in lee_lco_spec.lua; this suite checks what the scripts report.
-- Run time on the development machine: about 4 s (the sweep, --quick, 36 integrations: 2.8 s).
local wg = require "wagner"

local exe = assert(os.getenv("WG_EXE"), "WG_EXE is not set")
local src = assert(os.getenv("WG_SOURCE_DIR"), "WG_SOURCE_DIR is not set")

-- (run_script sets WG_NO_PROGRESS: the sweep's progress line decides "terminal" from TERM)
local function run(script, args) return require("testutil").run_script("sim/" .. script, args) end

local function within(x, lo, hi, what)
  assert.is_true(type(x) == "number" and x >= lo and x <= hi,
                 string.format("%s = %s, expected in [%g, %g]", what, tostring(x), lo, hi))
end

describe("scripts/sim (Dimitriadis 2008 Sec. V, Lee airfoil, beta_alpha = 80)", function()
  local th -- lee_time_history at the default U*/U*_L = 1.6

  it("lee_time_history.lua: an LCO at 1.6 U*_L with the frequency of Fig. 2c", function()
    local out
    th, out = run("lee_time_history.lua")
    assert.truthy(out:find("rad per unit of U t / b", 1, true))
    -- U*_L as published (tolerance of lee_linear_spec.lua: 1e-4 relative)
    assert.is_true(math.abs(th.flutter_speed - 6.2851) <= 1e-4 * 6.2851)
    assert.equal("lco", th.kind)
    -- Fig. 1c / 2c: the lower branch's frequency falls from the flutter frequency at U*_L
    -- (omega_F / U*_L = 0.084 by the p-method) to about 0.06 at U*/U*_L = 2; at 1.6 it lies
    -- between, 0.074 by a straight line through those two. Tolerance [0.065, 0.078]: the
    -- figure's resolution (ticks every 0.005) and the curvature of the branch.
    within(th.frequency_lee, 0.065, 0.078, "frequency at 1.6 U*_L")
    -- the figures the summary derives from the period agree with each other
    assert.is_true(math.abs(th.period_lee / (th.period * th.U) - 1) < 1e-12)
    assert.is_true(math.abs(th.frequency_lee * th.period_lee - 2 * math.pi) < 1e-9)
    -- Fig. 1b's pitch scale is 0 to 20 deg over 1 .. 2.6 U*_L, the amplitude growing from 0 at
    -- U*_L: only a range check at 1.6, below the upper branch
    within(th.alpha_amplitude_deg, 4, 12, "pitch amplitude at 1.6 U*_L, deg")
    assert.is_true(math.abs(th.alpha_amplitude_deg - math.deg(th.alpha_amplitude)) < 1e-9)
  end)

  it("lee_time_history.lua --csv writes t, h, alpha, h_dot, alpha_dot", function()
    local dir = os.tmpname()
    os.remove(dir)
    local j = run("lee_time_history.lua", "--json --t 100 --dt 0.5 --csv " .. dir)
    local f = assert(io.open(dir .. "/lee_time_history.csv"))
    local header, first = f:read("l"), f:read("l")
    local n = 2
    while f:read("l") do n = n + 1 end
    f:close()
    os.execute("rm -rf '" .. dir .. "'")
    assert.equal("t,h,alpha,h_dot,alpha_dot", header)
    assert.equal("0,0,0.1,0,0", first)     -- alpha0 = 0.1 from rest
    assert.equal(j.points, n - 1)
    assert.equal(201, j.points)
  end)

  it("lee_phase.lua: the Poincare section converges onto the LCO of lee_time_history", function()
    local j, out = run("lee_phase.lua")
    assert.truthy(out:find("Poincare section", 1, true))
    assert.equal("lco", j.kind)
    -- one section point (pitch maximum) per cycle on the lower branch (the start, at rest on
    -- the section, is not a crossing): t / period within one
    assert.equal(1, j.points_per_cycle)
    assert.is_true(math.abs(j.section_points - 2000 / j.period) <= 1)
    -- converged: the last 10 pitch maxima agree to the integration error (rtol 1e-9; each
    -- cycle carries a global error of order 1e-9, lee_lco_spec.lua)
    assert.is_true(j.spread_last10 < 1e-8, j.spread_last10)
    -- two measures of the same LCO: the section (event location in the integrator, dense
    -- output) against the LCO analysis of the sampled record in lee_time_history.lua (the
    -- pitch amplitude of this symmetric LCO is its maximum); 1e-6 as in lee_lco_spec.lua
    assert.is_true(math.abs(j.last_alpha / th.alpha_amplitude - 1) < 1e-6)
    assert.is_true(math.abs(j.section_period / th.period - 1) < 1e-6)
  end)

  it("lee_bifurcation.lua --quick: the jump, the fall-back and the frequencies of Figs. 1-2", function()
    local j, out = run("lee_bifurcation.lua", "--quick --json")
    assert.truthy(out:find("hysteresis width", 1, true))
    -- Quick grid: 1.2 .. 2.6 in steps of 0.175; a jump or fall-back is known to one step.
    local step = 0.175
    -- The continue sweep up from a small start follows the lower branch and must leave it by
    -- its fold at 2.35 at the latest; near the fold the lower LCO's basin is thin, so it can
    -- leave one or two grid steps early (on the full 0.05 grid it jumps between 2.25 and 2.30)
    -- but not before the bistable range begins at 1.85.
    within(j.jump_ratio, 1.85, 2.4, "up-sweep jump ratio")
    assert.is_true(j.jump_below <= 2.35 + 1e-9, j.jump_below)
    -- the down pass follows the upper branch to its fold at 1.85: the fold lies in the bracket
    within(1.85, j.fallback_below, j.fallback_above, "published fold 1.85 in the fall-back bracket")
    assert.is_true(j.fallback_ratio < j.jump_ratio)
    -- hysteresis: at most the published 2.35 - 1.85 = 0.5 plus one grid step, and positive
    within(j.hysteresis_width, step, 0.5 + step, "hysteresis width")
    -- from the large start (alpha = 0.5) every point lands on the lower branch up to its fold
    within(2.35, j.large_jump_below, j.large_jump_above, "published fold 2.35 in the large-start jump bracket")
    -- from a fixed small start (alpha = 0.01), as in Fig. 1, the jump is "at around 2": the
    -- bracket reaches to within 0.05 of 2 (the reading of the figure)
    assert.is_true(j.small_jump_below <= 2.05 and j.small_jump_above >= 1.95,
                   string.format("small-start jump between %g and %g", j.small_jump_below, j.small_jump_above))
    -- Fig. 2c: the two coexisting LCOs near U*/U*_L = 2, about 0.06 (lower) and 0.045 (upper);
    -- the tolerances are those of lee_lco_spec.lua (reading of the figure)
    within(j.bistable_ratio, 1.85, 2.35, "bistable comparison point")
    within(j.lower_freq_at_2, 0.055, 0.07, "lower-branch frequency")
    within(j.upper_freq_at_2, 0.04, 0.05, "upper-branch frequency")
    assert.is_true(j.upper_alpha_deg_at_2 > 1.08 * j.lower_alpha_deg_at_2)
    -- and across the jump the frequency drops from the lower-branch to the upper-branch value
    within(j.freq_after_jump, 0.04, 0.05, "frequency after the jump")
    within(j.freq_before_jump, 0.05, 0.07, "frequency before the jump")
    -- Fig. 1a/b axes: at 2.6 the upper branch reaches about 20 deg in pitch and about 2.3 in
    -- plunge (the plots' full scales are 20 deg and 2.5): only a range check
    within(j.max_alpha_deg, 17, 22, "pitch amplitude at 2.6, deg")
    within(j.max_h, 1.8, 2.5, "plunge amplitude at 2.6")
    -- 9 speeds, 3 sweeps (one of them up and down): 36 rows
    assert.equal(36, #j.rows.ratio)
  end)

  it("rejects unknown options and options without values", function()
    for _, a in ipairs { "--bogus", "--ratio" } do
      local p = io.popen(string.format("'%s' '%s/scripts/sim/lee_time_history.lua' %s 2>&1", exe, src, a))
      local out = p:read("a")
      local ok = p:close()
      assert.is_falsy(ok)
      assert.truthy(out:find(a, 1, true))
    end
  end)
end)
