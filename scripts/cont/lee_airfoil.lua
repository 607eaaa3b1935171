-- The flagship analysis: the Lee et al. pitch-plunge airfoil with cubic pitch stiffness
-- beta_alpha = 80 (Dimitriadis 2008, Sec. V, Fig. 2), by numerical continuation.
--
--   wagner scripts/cont/lee_airfoil.lua [--json] [--csv DIR] [--umax R]
--
-- 1. linear flutter by the p-method on the 8-state Wagner model (U*_L);
-- 2. the Hopf point of the nonlinear system's equilibrium (Newton on the bordered system);
-- 3. the LCO branch from the Hopf point to U*/U*_L = R (default 2.6) by shooting with
--    pseudo-arclength continuation, Floquet multipliers at every point, and the special points
--    (folds LP, and any PD / NS / BP) located and marked.
-- Prints the branch as a table (speed ratio, pitch amplitude in degrees, plunge amplitude,
-- LCO frequency per unit of Lee's time U t / b, stability) and the special points. --csv DIR
-- writes lee_branch.csv (every point, every state: Branch:csv) and lee_branch_plot.csv (the
-- columns of Dimitriadis 2008 Fig. 2: U/U_L, plunge, pitch in degrees, frequency, stable).
-- JSON keys: U_L, hopf_U, hopf_omega, folds (list of U*/U*_L of the LP points), special (list
-- of {type, ratio}), points, steps, newton_iterations, rhs_evals, seconds, max_ratio.
--
-- The model is nondimensional (b = 1, omega_alpha = 1): U is U*, time is omega_alpha t, and a
-- frequency per unit of U t / b is omega / U*.
local wg = require "wagner"
local cli = require "wagner.cli"

local usage = "usage: wagner scripts/cont/lee_airfoil.lua [--json] [--csv DIR] [--umax R]"
local v, rest = cli.values(arg, { umax = { default = 2.6, number = true } })
local opts = cli.parse(rest, usage)
if not (v.umax > 1) then error("--umax must be > 1 (a multiple of U*_L)", 0) end

local t0 = wg.walltime()
local sec = wg.model.section(wg.data.load("lee_airfoil"))
local lin = wg.flutter.p(sec, { V = wg.linspace(5, 7.5, 26) })
local UL = lin.flutter[1].V

local sys = sec:system { U = UL, elements = { wg.nl.cubic { dof = "alpha", k3 = 80, relative = true } } }
local hopf = wg.cont.hopf(sys, { param = "U", near = UL })
local branch = wg.cont.lco(sys, hopf, { pmax = v.umax * UL })
local seconds = wg.walltime() - t0
local info = branch:info()

print("Lee et al. pitch-plunge airfoil, cubic pitch stiffness beta_alpha = 80 (Dimitriadis 2008 Sec. V)")
print(string.format("linear flutter (p-method): U*_L = %.6f at omega/omega_alpha = %.6f",
                    UL, lin.flutter[1].omega))
print(string.format("Hopf point (bordered Newton): U* = %.6f, omega = %.6f, first Lyapunov coefficient %s",
                    hopf.p, hopf.omega, hopf.l1 == hopf.l1 and string.format("%.4g", hopf.l1) or "not computed"))
print(string.format("LCO branch: %d points, %d steps (%d rejected), %d Newton iterations, %d f-evaluations, %.3f s",
                    info.points, info.steps, info.rejected, info.newton_iterations, info.rhs_evals, seconds))
print("")
print(string.format("%5s %3s %8s %11s %11s %11s %8s", "point", "", "U/U_L", "pitch, deg", "plunge", "freq U t/b", "stable"))
local plot = { "U_over_UL,plunge,pitch_deg,freq_Utb,stable" }
for _, p in ipairs(branch:points()) do
  local ratio = p.p / UL
  local pitch = math.deg(p.absmax.alpha)
  local plunge = p.absmax.h
  local f = p.T > 0 and 2 * math.pi / p.T / p.p or 0
  print(string.format("%5d %3s %8.4f %11.5f %11.5f %11.6f %8s", p.index, p.label, ratio, pitch,
                      plunge, f, tostring(p.stable)))
  plot[#plot + 1] = string.format("%.10g,%.10g,%.10g,%.10g,%s", ratio, plunge, pitch, f, tostring(p.stable))
end
print("")
local folds, special = {}, {}
for _, sp in ipairs(branch:special()) do
  local ratio = sp.p / UL
  special[#special + 1] = { type = sp.label, ratio = ratio }
  if sp.label == "LP" then folds[#folds + 1] = ratio end
  print(string.format("special point %-2s at U*/U*_L = %.5f (U* = %.5f), T = %.5f, pitch %.3f deg",
                      sp.label, ratio, sp.p, sp.T, math.deg(sp.absmax.alpha)))
end
print(string.format("published (Dimitriadis 2008): supercritical Hopf at U*_L = 6.29, folds at U*/U*_L = 2.35 and 1.85"))
if info.reason ~= "" then print("branch ended: " .. info.reason) end

local path = cli.csv_path(opts, "lee_branch.csv")
if path then
  branch:csv(path)
  local f = assert(io.open(cli.csv_path(opts, "lee_branch_plot.csv"), "w"))
  f:write(table.concat(plot, "\n"), "\n")
  f:close()
  print("branch written to " .. opts.csv)
end

local last = branch:point(-1)
cli.finish(opts, {
  U_L = UL, hopf_U = hopf.p, hopf_omega = hopf.omega, folds = folds, special = special,
  points = info.points, steps = info.steps, newton_iterations = info.newton_iterations,
  rhs_evals = info.rhs_evals, seconds = seconds, max_ratio = last.p / UL,
})
