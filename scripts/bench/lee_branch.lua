-- Benchmark: the whole LCO branch of the Lee airfoil with cubic pitch stiffness beta = 80
-- (Dimitriadis 2008, Fig. 2), from the Hopf point to U*/U*_L = 2.6 through both folds, by shooting
-- with pseudo-arclength continuation and Floquet multipliers at every point.
--
--   wagner scripts/bench/lee_branch.lua [--json] [--quick]
--
-- Timed: wagner.cont.lco from the located Hopf point with the default settings (the Hopf
-- location and the model set-up are not timed), wall time, best of 3 runs (1 with --quick).
-- In the same run, interleaved with those: the old default step control (hold_after_reject =
-- false: the step may grow right after a rejected trial) and the default settings with a
-- state-scale floor amp_floor = 0.3 in the scaled norm (the steps next to the Hopf point
-- then stop being fractions of a vanishing amplitude), and the fastest settings found
-- (jacobian = "broyden": the variational Jacobian at the first iteration of each step and at
-- the converged point, Broyden's updates between; eps = 0.01, a first cycle ten times the
-- automatic one); their times and ratios to the old defaults are reported.
-- Accuracy (untimed): the branch with the default settings and UZ points at U*/U*_L = 1.2,
-- 1.6, 2.0, 2.2 and 2.5 (three passes through 2.0 and 2.2, between the folds) against the
-- same branch with tight settings (rtol 1e-12, newton_tol 1e-12, 2048 samples per orbit for
-- the extremes); the largest relative difference of the pitch and plunge amplitudes over
-- those points is reported.
--
-- JSON keys: seconds, steps, newton_iterations, rhs_evals, flows, points, folds (U*/U*_L of
-- the LP points), amp_rel_err (the accuracy above), target_seconds (0.4); seconds_old, ratio
-- (default / old), newton_iterations_old; seconds_floor, ratio_floor, amp_rel_err_floor,
-- newton_iterations_floor; seconds_fast, ratio_fast, amp_rel_err_fast, newton_iterations_fast.
local wg = require "wagner"
local cli = require "wagner.cli"

local opts = cli.parse(arg, "usage: wagner scripts/bench/lee_branch.lua [--json] [--quick]", { quick = true })
local runs = opts.quick and 1 or 3

local sec = wg.model.section(wg.data.load("lee_airfoil"))
local UL = wg.flutter.p(sec, { V = wg.linspace(5, 7.5, 26) }).flutter[1].V
local sys = sec:system { U = UL, elements = { wg.nl.cubic { dof = "alpha", k3 = 80, relative = true } } }
local hopf = wg.cont.hopf(sys, { param = "U", near = UL })
local uz = {}
for i, r in ipairs { 1.2, 1.6, 2.0, 2.2, 2.5 } do uz[i] = r * UL end

local variants = {
  { name = "default" },
  { name = "old", hold_after_reject = false },
  { name = "floor", amp_floor = 0.3 },
  { name = "fast", jacobian = "broyden", eps = 0.01 },
}
local best, branches = {}, {}
for _, v in ipairs(variants) do best[v.name] = math.huge end
for _ = 1, runs do
  for _, v in ipairs(variants) do
    local o = { pmax = 2.6 * UL, progress = false, hold_after_reject = v.hold_after_reject,
                amp_floor = v.amp_floor, jacobian = v.jacobian, eps = v.eps }
    local t0 = wg.walltime()
    branches[v.name] = wg.cont.lco(sys, hopf, o)
    best[v.name] = math.min(best[v.name], wg.walltime() - t0)
  end
end
local branch = branches.default
local info = branch:info()

-- accuracy (untimed): the default settings against tight ones, at the UZ points
local defaults = wg.cont.lco(sys, hopf, { pmax = 2.6 * UL, uz = uz, progress = false })
local floored = wg.cont.lco(sys, hopf, { pmax = 2.6 * UL, uz = uz, amp_floor = 0.3, progress = false })
local fast = wg.cont.lco(sys, hopf, { pmax = 2.6 * UL, uz = uz, jacobian = "broyden", eps = 0.01, progress = false })
local ref = wg.cont.lco(sys, hopf, { pmax = 2.6 * UL, uz = uz, rtol = 1e-12, atol = 1e-14,
                                     tol = 1e-12, nsamples = 2048, progress = false })
local function uzpoints(b)
  local out = {}
  for _, sp in ipairs(b:special()) do
    if sp.label == "UZ" then out[#out + 1] = sp end
  end
  return out
end
local r = uzpoints(ref)
local function amp_err(b)
  local a, e = uzpoints(b), 0
  for i = 1, math.min(#a, #r) do
    for _, s in ipairs { "alpha", "h" } do
      e = math.max(e, math.abs(a[i].amp[s] / r[i].amp[s] - 1))
    end
  end
  return e, #a
end
local err, na = amp_err(defaults)
local err_floor = amp_err(floored)
local err_fast, na_fast = amp_err(fast)
local a = { n = na }
local folds = {}
for _, sp in ipairs(branch:special()) do
  if sp.label == "LP" then folds[#folds + 1] = sp.p / UL end
end

print("Lee airfoil, beta_alpha = 80: LCO branch from the Hopf point to U*/U*_L = 2.6")
print(string.format("  %.4f s (best of %d), %d points, %d steps (%d rejected), %d Newton iterations, %d flows, %d f-evaluations",
                    best.default, runs, info.points, info.steps, info.rejected, info.newton_iterations, info.flows, info.rhs_evals))
print(string.format("  folds at U*/U*_L = %s (published 2.35, 1.85)", table.concat((function()
  local t = {}
  for i, f in ipairs(folds) do t[i] = string.format("%.4f", f) end
  return t
end)(), ", ")))
print(string.format("  amplitudes at %d UZ points within %.2e of a tight-tolerance run (%d UZ points there)", a.n, err, #r))
local io_, fo = branches.old:info(), branches.floor:info()
print(string.format("  old step control (hold_after_reject = false): %.4f s, %d steps (%d rejected), %d Newton iterations; default/old = %.3f",
                    best.old, io_.steps, io_.rejected, io_.newton_iterations, best.default / best.old))
print(string.format("  amp_floor = 0.3: %.4f s, %d steps (%d rejected), %d Newton iterations, amplitude error %.2e; floor/old = %.3f",
                    best.floor, fo.steps, fo.rejected, fo.newton_iterations, err_floor, best.floor / best.old))
local fa = branches.fast:info()
print(string.format("  jacobian = \"broyden\", eps = 0.01: %.4f s, %d steps (%d rejected), %d Newton iterations, %d flows, amplitude error %.2e (%d UZ points); fast/old = %.3f",
                    best.fast, fa.steps, fa.rejected, fa.newton_iterations, fa.flows, err_fast, na_fast, best.fast / best.old))
cli.finish(opts, {
  seconds = best.default, steps = info.steps, newton_iterations = info.newton_iterations,
  rhs_evals = info.rhs_evals, flows = info.flows, points = info.points, folds = folds,
  amp_rel_err = err, uz_points = a.n, target_seconds = 0.4,
  seconds_old = best.old, ratio = best.default / best.old, newton_iterations_old = io_.newton_iterations,
  seconds_floor = best.floor, ratio_floor = best.floor / best.old, amp_rel_err_floor = err_floor,
  newton_iterations_floor = fo.newton_iterations,
  seconds_fast = best.fast, ratio_fast = best.fast / best.old, amp_rel_err_fast = err_fast,
  newton_iterations_fast = fa.newton_iterations, uz_points_fast = na_fast,
})
