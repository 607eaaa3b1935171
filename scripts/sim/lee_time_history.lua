-- The Lee et al. pitch-plunge airfoil with cubic pitch stiffness beta_alpha = 80 (Dimitriadis 2008,
-- Dimitriadis 2008, Sec. V, Figs. 1-2): one time history at a speed ratio U*/U*_L, and its LCO.
--
--   wagner scripts/sim/lee_time_history.lua [--ratio R] [--alpha0 A] [--t T] [--method M]
--                                           [--dt DT] [--json] [--csv DIR]
--
-- The model is nondimensional (b = 1, omega_alpha = 1): time is omega_alpha t, speeds are
-- U* = V/(b omega_alpha). Lee's time is tau = U t / b = U* times ours, so a period P in our time
-- is P U* in Lee's, and the LCO frequency per unit of Lee's time (the axis of Dimitriadis 2008 Fig. 1c
-- and 2c) is 2 pi / (P U*). U*_L is the linear flutter speed, by the p-method on the linear
-- model (6.2851, Lee et al. 1999).
--
-- Options: --ratio U*/U*_L (1.6), --alpha0 initial pitch in rad (0.1, from rest), --t the
-- integration time in omega_alpha t (2000), --method the integrator (dop853; any of
-- wagner.ode.methods() with adaptive steps), --dt the output spacing (0.05: about 170 points
-- per cycle, which the LCO analysis needs to resolve the peaks of the strongly nonlinear LCOs).
-- --csv DIR writes DIR/lee_time_history.csv with columns t (omega_alpha t), h (plunge / b),
-- alpha (rad), h_dot, alpha_dot (per unit of omega_alpha t).
--
-- JSON keys: ratio, U (U*), flutter_speed (U*_L), alpha0, t, method, kind ("lco", "decayed",
-- "growing", "unsettled"), period (omega_alpha t), period_lee (U t / b), omega (omega /
-- omega_alpha), frequency_lee (rad per unit of U t / b), alpha_amplitude (rad),
-- alpha_amplitude_deg, alpha_max, h_amplitude (half peak-to-peak, per b), h_max, points,
-- seconds (wall time of the integration).
local wg = require "wagner"
local cli = require "wagner.cli"

local usage = [[usage: wagner scripts/sim/lee_time_history.lua [--ratio R] [--alpha0 A] [--t T]
         [--method M] [--dt DT] [--json] [--csv DIR] [--plot FILE]
  --ratio   U*/U*_L (default 1.6)        --alpha0  initial pitch, rad (default 0.1)
  --t       time, omega_alpha t (2000)   --method  integrator (dop853)
  --dt      output spacing (0.05)         --plot    the pitch and plunge time histories]]


-- value options (--name value) are taken out before cli.parse sees the boolean ones
local v, rest = cli.values(arg, {
  ratio = { default = 1.6, number = true }, alpha0 = { default = 0.1, number = true },
  t = { default = 2000, number = true }, method = { default = "dop853" },
  dt = { default = 0.05, number = true },
})
local opts = cli.parse(rest, usage)
if not (v.ratio > 0) then error("--ratio must be positive", 0) end
if not (v.t > 0) or not (v.dt > 0) then error("--t and --dt must be positive", 0) end

local sec = wg.model.section(wg.data.load("lee_airfoil"))
local lin = wg.flutter.p(sec, { V = wg.linspace(0.5, 8, 76) })
local UL = assert(lin.flutter[1], "no flutter point found on the linear model").V
local U = v.ratio * UL
local sys = wg.system(sec, { U = U, elements = { wg.nl.cubic { dof = "alpha", k3 = 80, relative = true } } })

local t0 = wg.walltime()
local tr = wg.ode.solve(sys, { x0 = { alpha = v.alpha0 }, t = v.t, method = v.method,
                               rtol = 1e-9, atol = 1e-12, dt = v.dt, progress = false })
local seconds = wg.walltime() - t0
local r = tr:lco { state = "alpha" }

local path = cli.csv_path(opts, "lee_time_history.csv")
if path then
  local T, X = tr:times(), tr:states()
  local f = assert(io.open(path, "w"))
  f:write("t,h,alpha,h_dot,alpha_dot\n")
  for k = 1, #tr do
    f:write(string.format("%.10g,%.10g,%.10g,%.10g,%.10g\n", T(k, 1), X(k, 1), X(k, 2), X(k, 3), X(k, 4)))
  end
  f:close()
end

local is_osc = r.kind == "lco" or r.kind == "unsettled"
local period = is_osc and r.period or nil
local summary = {
  ratio = v.ratio, U = U, flutter_speed = UL, alpha0 = v.alpha0, t = v.t, method = v.method,
  kind = r.kind, period = period, period_lee = period and period * U,
  omega = period and 2 * math.pi / period, frequency_lee = period and 2 * math.pi / (period * U),
  alpha_amplitude = r.amp.alpha, alpha_amplitude_deg = math.deg(r.amp.alpha), alpha_max = r.max.alpha,
  h_amplitude = r.amp.h, h_max = r.max.h, points = #tr, seconds = seconds,
}

print("Lee et al. pitch-plunge airfoil, cubic pitch stiffness beta_alpha = 80 (Dimitriadis 2008 Sec. V)")
print(string.format("U*_L = %.5f (p-method, linear model); U*/U*_L = %.4g, U* = %.5f", UL, v.ratio, U))
print(string.format("alpha(0) = %.4g rad from rest, %s over omega_alpha t = 0 .. %g, output every %g (%d points, %.2f s)",
  v.alpha0, v.method, v.t, v.dt, #tr, seconds))
print("")
-- (the analysis' reason for a converged LCO names its state by a 0-based number; show it only
-- when the record did not settle on an LCO)
print("response: " .. r.kind .. ((r.kind ~= "lco" and r.reason) and (" (" .. r.reason .. ")") or ""))
if period then
  print(string.format("period          %10.5f in omega_alpha t   %10.4f in U t / b", period, period * U))
  print(string.format("frequency       %10.5f omega/omega_alpha  %10.5f rad per unit of U t / b (Dimitriadis 2008 Fig. 1c, 2c)",
    summary.omega, summary.frequency_lee))
end
print(string.format("pitch amplitude %10.5f rad             %10.3f deg", r.amp.alpha, math.deg(r.amp.alpha)))
print(string.format("plunge amplitude %9.5f (h / b)", r.amp.h))
if path then print("time history written to " .. path) end
cli.plot(opts, function()
  return wg.plot.time(tr, { states = { "alpha", "h" }, title = string.format("Lee airfoil, U*/U*_L = %g", v.ratio) })
end)

cli.finish(opts, summary)
