-- Phase portraits of the Lee et al. pitch-plunge airfoil with cubic pitch stiffness
-- beta_alpha = 80 (Dimitriadis 2008, Sec. V): at one speed ratio U*/U*_L, the converged
-- LCO (the last cycles of the run) in the (alpha, alpha') and (h, h') planes, and the Poincare
-- section alpha' = 0, alpha' decreasing (the pitch maxima) of the whole run, whose points walk
-- from the initial condition onto the LCO's single fixed point.
--
--   wagner scripts/sim/lee_phase.lua [--ratio R] [--alpha0 A] [--t T] [--method M] [--dt DT]
--                                    [--cycles N] [--json] [--csv DIR] [--plot FILE]
--
-- Nondimensional: time omega_alpha t, U* = V/(b omega_alpha), h per semichord b, alpha in rad,
-- rates per unit of omega_alpha t. U*_L by the p-method on the linear model (6.2851).
-- Options: --ratio (1.6), --alpha0 initial pitch from rest (0.1 rad), --t (2000), --method
-- (dop853), --dt output spacing (0.05), --cycles how many of the last LCO periods the portraits
-- hold (3). --csv DIR writes lee_phase_pitch.csv (t, alpha, alpha_dot), lee_phase_plunge.csv
-- (t, h, h_dot), both over the last cycles, and lee_poincare.csv (n, t, alpha, h, h_dot) of
-- every section point (a start exactly on the section, from rest, is not a crossing, so the
-- first point is the first pitch maximum after the start).
--
-- JSON keys: ratio, U, flutter_speed, kind (the LCO analysis of the run), period (omega_alpha
-- t), section_points (number of Poincare points), last_alpha and last_h (the last section
-- point), spread_last10 (max - min of alpha over the last 10 section points), points_per_cycle
-- (section points in the last LCO period: 1 on the lower branch, 3 on the upper one, whose pitch
-- has secondary maxima), return_spread (largest |alpha_k - alpha_(k - points_per_cycle)| over
-- the last 10 points: the convergence measure that holds for either), section_period (time
-- from the last section point to the same point one cycle earlier), lco_alpha_max (the pitch
-- maximum found by the LCO analysis of the sampled record: an independent measure of
-- last_alpha on a one-point-per-cycle LCO), portrait_points.
local wg = require "wagner"
local cli = require "wagner.cli"

local usage = [[usage: wagner scripts/sim/lee_phase.lua [--ratio R] [--alpha0 A] [--t T] [--method M]
         [--dt DT] [--cycles N] [--json] [--csv DIR] [--plot FILE]
  --ratio U*/U*_L (1.6)   --alpha0 initial pitch, rad (0.1)   --t time, omega_alpha t (2000)
  --method integrator (dop853)   --dt output spacing (0.05)   --cycles LCO periods shown (3)
  --plot FILE  the two portraits and the Poincare section]]


-- value options (--name value) are taken out before cli.parse sees the boolean ones
local v, rest = cli.values(arg, {
  ratio = { default = 1.6, number = true }, alpha0 = { default = 0.1, number = true },
  t = { default = 2000, number = true }, method = { default = "dop853" },
  dt = { default = 0.05, number = true }, cycles = { default = 3, number = true },
})
local opts = cli.parse(rest, usage)
if not (v.ratio > 0) then error("--ratio must be positive", 0) end
if not (v.t > 0) or not (v.dt > 0) or not (v.cycles > 0) then
  error("--t, --dt and --cycles must be positive", 0)
end

local sec = wg.model.section(wg.data.load("lee_airfoil"))
local lin = wg.flutter.p(sec, { V = wg.linspace(0.5, 8, 76) })
local UL = assert(lin.flutter[1], "no flutter point found on the linear model").V
local U = v.ratio * UL
local sys = wg.system(sec, { U = U, elements = { wg.nl.cubic { dof = "alpha", k3 = 80, relative = true } } })

local tr = wg.ode.solve(sys, { x0 = { alpha = v.alpha0 }, t = v.t, method = v.method,
                               rtol = 1e-9, atol = 1e-12, dt = v.dt, progress = false,
                               poincare = { state = "alpha_dot", value = 0, dir = -1 } })
local r = tr:lco { state = "alpha" }

-- the Poincare section points (pitch maxima)
local sec_pts = {}
for _, e in ipairs(tr:events()) do
  if e.kind == "poincare" then
    sec_pts[#sec_pts + 1] = { t = e.t, h = e.x(1), alpha = e.x(2), h_dot = e.x(3), alpha_dot = e.x(4) }
  end
end
local n = #sec_pts
local last = sec_pts[n]
local spread
if n >= 10 then
  local lo, hi = math.huge, -math.huge
  for k = n - 9, n do
    lo, hi = math.min(lo, sec_pts[k].alpha), math.max(hi, sec_pts[k].alpha)
  end
  spread = hi - lo
end
local section_period = n >= 2 and (sec_pts[n].t - sec_pts[n - 1].t) or nil

local T, X = tr:times(), tr:states()
local np = #tr
local period = (r.kind == "lco" or r.kind == "unsettled") and r.period or section_period

-- a strongly nonlinear LCO can have secondary pitch maxima (the upper branch does, from its
-- higher harmonics): count the section points of the last period, and measure convergence by
-- each of the last 10 points against the point one period earlier
local per_cycle, return_spread
if period and n >= 2 then
  per_cycle = 0
  for k = n, 1, -1 do
    if sec_pts[k].t > sec_pts[n].t - period * (1 - 1e-3) then per_cycle = per_cycle + 1 else break end
  end
  return_spread = 0
  for k = math.max(per_cycle + 1, n - 9), n do
    return_spread = math.max(return_spread, math.abs(sec_pts[k].alpha - sec_pts[k - per_cycle].alpha))
  end
  if n <= per_cycle then return_spread = nil end
  if per_cycle > 1 then section_period = sec_pts[n].t - sec_pts[n - per_cycle].t end
end

-- the portraits: the last `cycles` periods of the sampled record
local t_end = T(np, 1)
local t_from = period and (t_end - v.cycles * period) or T(1, 1)
local first = np
while first > 1 and T(first - 1, 1) >= t_from do first = first - 1 end

local function write(name, header, rows)
  local path = cli.csv_path(opts, name)
  if not path then return nil end
  local f = assert(io.open(path, "w"))
  f:write(header, "\n")
  for _, line in ipairs(rows) do f:write(line, "\n") end
  f:close()
  return path
end
if opts.csv then
  local pitch, plunge, pts = {}, {}, {}
  for k = first, np do
    pitch[#pitch + 1] = string.format("%.10g,%.10g,%.10g", T(k, 1), X(k, 2), X(k, 4))
    plunge[#plunge + 1] = string.format("%.10g,%.10g,%.10g", T(k, 1), X(k, 1), X(k, 3))
  end
  for k, p in ipairs(sec_pts) do
    pts[k] = string.format("%d,%.12g,%.12g,%.12g,%.12g", k, p.t, p.alpha, p.h, p.h_dot)
  end
  write("lee_phase_pitch.csv", "t,alpha,alpha_dot", pitch)
  write("lee_phase_plunge.csv", "t,h,h_dot", plunge)
  write("lee_poincare.csv", "n,t,alpha,h,h_dot", pts)
end

print("Lee et al. pitch-plunge airfoil, cubic pitch stiffness beta_alpha = 80 (Dimitriadis 2008 Sec. V)")
print(string.format("U*_L = %.5f; U*/U*_L = %.4g (U* = %.5f); alpha(0) = %.4g rad from rest; %s, omega_alpha t = 0 .. %g",
  UL, v.ratio, U, v.alpha0, v.method, v.t))
print("")
print(string.format("response: %s%s", r.kind, period and string.format(", period %.5f in omega_alpha t (%.4f in U t / b)",
  period, period * U) or ""))
print(string.format("phase portraits: the last %g cycles, t = %.2f .. %.2f (%d points)", v.cycles, T(first, 1), t_end,
  np - first + 1))
print(string.format("  pitch:  alpha in [%.5f, %.5f] rad, alpha' in [%.5f, %.5f]", r.min.alpha, r.max.alpha,
  r.min.alpha_dot, r.max.alpha_dot))
print(string.format("  plunge: h in [%.5f, %.5f], h' in [%.5f, %.5f]", r.min.h, r.max.h, r.min.h_dot, r.max.h_dot))
print("")
print(string.format("Poincare section alpha' = 0, decreasing (pitch maxima): %d points", n))
if n > 0 then
  print(string.format("%6s %12s %12s %12s %12s", "n", "t", "alpha", "h", "h'"))
  local shown = {}
  for k = 1, math.min(n, 5) do shown[#shown + 1] = k end
  local step = math.max(1, n // 8)
  for k = 6, n - 5, step do shown[#shown + 1] = k end
  for k = math.max(6, n - 4), n do shown[#shown + 1] = k end
  local prev = 0
  for _, k in ipairs(shown) do
    if k > prev then
      if k > prev + 1 then print(string.format("%6s", "...")) end
      local p = sec_pts[k]
      print(string.format("%6d %12.4f %12.8f %12.8f %12.8f", k, p.t, p.alpha, p.h, p.h_dot))
      prev = k
    end
  end
  if spread then print(string.format("spread of alpha over the last 10 points: %.3g rad", spread)) end
  if per_cycle and per_cycle > 1 then
    print(string.format("the LCO crosses the section %d times per period (secondary pitch maxima from its higher", per_cycle))
    print("harmonics), so the last points differ; each against the point one period earlier:")
  end
  if return_spread then
    print(string.format("largest change of alpha over one period, last 10 points: %.3g rad", return_spread))
  end
  print(string.format("last point alpha = %.8f rad; the LCO analysis' pitch maximum %.8f rad", last.alpha, r.max.alpha))
end
if opts.csv then print("portraits and section written to " .. opts.csv) end
cli.plot(opts, function()
  local fig = wg.plot.figure { cols = 3, width = 1500, height = 500,
                               title = string.format("Lee airfoil, U*/U*_L = %g", v.ratio) }
  local a, ad, h, hd = {}, {}, {}, {}
  for k = first, np do
    h[#h + 1], a[#a + 1], hd[#hd + 1], ad[#ad + 1] = X(k, 1), X(k, 2), X(k, 3), X(k, 4)
  end
  fig:panel { title = "pitch", xlabel = "alpha (rad)", ylabel = "alpha'", key = "off" }:line(a, ad)
  fig:panel { title = "plunge", xlabel = "h / b", ylabel = "h'", key = "off" }:line(h, hd)
  local pa, ph = {}, {}
  for k, p in ipairs(sec_pts) do pa[k], ph[k] = p.alpha, p.h end
  fig:panel { title = "Poincare section alpha' = 0", xlabel = "alpha (rad)", ylabel = "h / b", key = "off" }:points(pa, ph)
  return fig
end)

cli.finish(opts, {
  ratio = v.ratio, U = U, flutter_speed = UL, kind = r.kind, period = period,
  section_points = n, last_alpha = last and last.alpha, last_h = last and last.h,
  spread_last10 = spread, section_period = section_period, lco_alpha_max = r.max.alpha,
  points_per_cycle = per_cycle, return_spread = return_spread,
  portrait_points = np - first + 1,
})
