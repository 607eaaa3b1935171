-- The brute-force bifurcation diagram of the Lee et al. pitch-plunge airfoil with cubic pitch
-- stiffness beta_alpha = 80 (Dimitriadis 2008, Sec. V, Fig. 1): LCO amplitudes and
-- frequency against U*/U*_L by time integration at each speed.
--
--   wagner scripts/sim/lee_bifurcation.lua [--quick] [--json] [--csv DIR] [--plot FILE]
--
-- Published (Dimitriadis 2008): a supercritical Hopf bifurcation at U*_L = 6.29 (6.2851, Lee et al.
-- 1999); the LCO branch folds at U*/U*_L = 2.35 and, as an upper branch, back at 1.85 (by
-- continuation), so between 1.85 and 2.35 two stable LCOs coexist and the jump seen in numerical
-- integration near U*/U*_L = 2 depends on the initial conditions. The LCO frequency drops from
-- about 0.06 to about 0.045 rad per unit of Lee's time U t / b across the jump (Fig. 2c).
--
-- Three sweeps over the same speeds, each point integrated over omega_alpha t = 0 .. 3000
-- (the last half analysed) with output every 0.05 (the strongly nonlinear LCOs have periods of
-- 8 to 13 in omega_alpha t; the analysis needs ~200 samples a cycle to place the peaks):
--   continue  mode = "continue", up then back down, from alpha = 0.01: follows the lower
--             branch up to its fold, jumps, follows the upper branch down to its fold and
--             falls back (the hysteresis loop);
--   large     mode = "fixed", up, every point from alpha = 0.5 (the second sweep of the
--             brief: a large start);
--   small     mode = "fixed", up, every point from alpha = 0.01: Lee's and Dimitriadis 2008 Fig. 1's way
--             of integrating; in the bistable range a small start grows onto the upper branch,
--             so this sweep jumps near U*/U*_L = 2 as in Fig. 1.
-- Speeds: U*/U*_L = 1.0 .. 2.6 in steps of 0.05 (33 points; at 1.0 the response decays, slowly,
-- as at a Hopf point it must); --quick: 1.2 .. 2.6 in steps of 0.175 (9 points) over
-- omega_alpha t = 0 .. 2000.
--
-- Pitch amplitudes are printed in degrees as in Fig. 1b; plunge per semichord b; frequency in
-- rad per unit of U t / b = 2 pi / (period U*), period in omega_alpha t. --csv DIR writes
-- lee_bifurcation.csv: sweep, ratio, U, direction, kind, period, freq_lee, h_amp, h_max,
-- alpha_amp, alpha_max, alpha_amp_deg.
--
-- The jump of a sweep is its largest relative increase of the pitch amplitude between
-- neighbouring points going up, beyond the branch's own trend (the linear extrapolation of the
-- two points before); the fall-back of the down pass its largest such decrease going down.
-- Each is reported as the bracket of speed ratios (below/above) and its midpoint; the relative
-- change is the plain one between the two neighbours.
-- JSON keys: flutter_speed, points, t, jump_ratio, jump_below, jump_above, jump_rel_increase,
-- fallback_ratio, fallback_below, fallback_above, hysteresis_width (jump_ratio -
-- fallback_ratio), freq_before_jump and freq_after_jump (continue sweep, up pass),
-- lower_freq_at_2 and upper_freq_at_2 (the two coexisting LCOs at the grid point nearest
-- U*/U*_L = 2 in the bistable range, from the up and down passes), lower_alpha_deg_at_2,
-- upper_alpha_deg_at_2, large_jump_ratio, small_jump_ratio (and their brackets), max_alpha_deg
-- and max_h (at the top speed), seconds, rows (every row, as parallel lists: sweep, ratio,
-- direction, kind, freq (0 for a decayed point), alpha_deg, h).
local wg = require "wagner"
local cli = require "wagner.cli"

local opts = cli.parse(arg, "usage: wagner scripts/sim/lee_bifurcation.lua [--quick] [--json] [--csv DIR] [--plot FILE]",
                       { quick = true })

local sec = wg.model.section(wg.data.load("lee_airfoil"))
local lin = wg.flutter.p(sec, { V = wg.linspace(0.5, 8, 76) })
local UL = assert(lin.flutter[1], "no flutter point found on the linear model").V
local sys = wg.system(sec, { U = UL, elements = { wg.nl.cubic { dof = "alpha", k3 = 80, relative = true } } })

local ratios, T = {}, 3000
if opts.quick then
  for i = 0, 8 do ratios[#ratios + 1] = 1.2 + 0.175 * i end
  T = 2000
else
  for i = 0, 32 do ratios[#ratios + 1] = 1.0 + 0.05 * i end
end
local values = {}
for i, r in ipairs(ratios) do values[i] = r * UL end

local common = { param = "U", values = values, t = T, dt = 0.05, method = "dop853",
                 rtol = 1e-9, atol = 1e-12, states = { "h", "alpha" },
                 lco = { state = "alpha" } }
local function sweep(extra)
  local o = {}
  for k, val in pairs(common) do o[k] = val end
  for k, val in pairs(extra) do o[k] = val end
  return wg.sim.sweep(sys, o)
end

local t0 = wg.walltime()
local sweeps = {
  { name = "continue", d = sweep { x0 = { alpha = 0.01 }, mode = "continue", direction = "both" } },
  { name = "large", d = sweep { x0 = { alpha = 0.5 }, mode = "fixed", direction = "up" } },
  { name = "small", d = sweep { x0 = { alpha = 0.01 }, mode = "fixed", direction = "up" } },
}
local seconds = wg.walltime() - t0

local function has_period(r) return r.kind == "lco" or r.kind == "unsettled" end
local function freq_lee(r) return has_period(r) and 2 * math.pi / (r.period * r.value) or nil end
local function ratio(r) return r.value / UL end

-- The jump of a pass (in sweep order): the largest relative change of the pitch amplitude
-- between neighbouring points, sign = 1 for an increase, -1 for a decrease, measured against the
-- trend of the branch: the change from point i-1 to i beyond the linear extrapolation of points
-- i-2 and i-1. (The plain relative change between neighbours would pick the square-root growth
-- just above the Hopf point: +44 % from 1.05 to 1.10 U*_L, against +16 % at the jump.) Only
-- oscillating points count: a decayed point's record still holds a small, slowly decaying
-- amplitude (at U*_L the decay is algebraic), which is not an LCO.
local function jump(rows, sign)
  local best, k = -math.huge, nil
  for i = 3, #rows do
    if has_period(rows[i - 2]) and has_period(rows[i - 1]) and has_period(rows[i]) then
      local a0, a, b = rows[i - 2].amp.alpha, rows[i - 1].amp.alpha, rows[i].amp.alpha
      local pred = a + (a - a0) * (rows[i].value - rows[i - 1].value) / (rows[i - 1].value - rows[i - 2].value)
      if pred > 0 and b > 0 then
        local rel = sign > 0 and (b / pred - 1) or (pred / b - 1)
        if rel > best then best, k = rel, i end
      end
    end
  end
  if not k then return nil end
  local a, b = rows[k - 1].amp.alpha, rows[k].amp.alpha
  local r1, r2 = ratio(rows[k - 1]), ratio(rows[k])
  return { below = math.min(r1, r2), above = math.max(r1, r2), mid = 0.5 * (r1 + r2),
           rel = sign > 0 and (b / a - 1) or (a / b - 1), excess = best,
           before = rows[k - 1], after = rows[k] }
end

local cont = sweeps[1].d
local up, down = cont:pass("up"), cont:pass("down")
local J, F = jump(up, 1), jump(down, -1)
local JL, JS = jump(sweeps[2].d:pass("up"), 1), jump(sweeps[3].d:pass("up"), 1)

-- the two coexisting LCOs nearest U*/U*_L = 2: the grid point in the bistable range (between
-- the fall-back and the jump) closest to 2, on the up pass (lower branch) and down pass (upper)
local lower2, upper2
if J and F then
  local best = math.huge
  for i, r in ipairs(up) do
    local x = ratio(r)
    if x > F.above - 1e-9 and x < J.below + 1e-9 and math.abs(x - 2) < best then
      best = math.abs(x - 2)
      lower2 = r
      for _, s in ipairs(down) do if s.value == r.value then upper2 = s end end
    end
  end
end

-- the table
print("Lee et al. pitch-plunge airfoil, cubic pitch stiffness beta_alpha = 80: brute-force bifurcation")
print(string.format("diagram (Dimitriadis 2008 Fig. 1). U*_L = %.5f (p-method); each point dop853 over omega_alpha t = 0 .. %g,", UL, T))
print(string.format("output every 0.05; %d speeds, 3 sweeps (%d integrations, %.1f s)", #values,
  #cont.rows + #sweeps[2].d.rows + #sweeps[3].d.rows, seconds))
print("continue: from alpha = 0.01, each point from the last (up, then down); large / small: every point")
print("from alpha = 0.5 / 0.01. Pitch amplitude in degrees, plunge per b, frequency per unit of U t / b.")
print("")
print(string.format("%7s | %-26s | %-26s | %-26s | %-26s", "", "continue, up", "continue, down", "fixed from 0.5", "fixed from 0.01"))
print(string.format("%7s | %-26s | %-26s | %-26s | %-26s", "U*/U*_L", "alpha   h       freq", "alpha   h       freq",
  "alpha   h       freq", "alpha   h       freq"))
local function cell(r)
  if not r then return string.rep(" ", 26) end
  if r.kind == "decayed" then return string.format("%-26s", "decayed") end
  local f = freq_lee(r)
  return string.format("%6.2f %7.4f %7.4f%s", math.deg(r.amp.alpha), r.amp.h, f or 0 / 0,
    r.kind == "lco" and "    " or " (" .. r.kind:sub(1, 1) .. ")")
end
local by = {}
for _, s in ipairs(sweeps) do
  for _, r in ipairs(s.d.rows) do by[s.name .. r.direction .. r.value] = r end
end
for i, U in ipairs(values) do
  print(string.format("%7.3f | %s | %s | %s | %s", ratios[i], cell(by["continueup" .. U]), cell(by["continuedown" .. U]),
    cell(by["largeup" .. U]), cell(by["smallup" .. U])))
end
print("")
local function say(what, j, published)
  if not j then print(what .. ": none found"); return end
  print(string.format("%s between U*/U*_L = %.3f and %.3f (%.3f; pitch %+.0f%%)%s", what, j.below, j.above, j.mid,
    100 * j.rel * (what:find("falls") and -1 or 1), published or ""))
end
say("continue sweep, up: jumps", J, " - published fold 2.35")
say("continue sweep, down: falls back", F, " - published fold 1.85")
if J and F then print(string.format("hysteresis width %.3f in U*/U*_L (published 2.35 - 1.85 = 0.5)", J.mid - F.mid)) end
say("fixed from alpha = 0.5: jumps", JL)
say("fixed from alpha = 0.01: jumps", JS, " - Dimitriadis 2008 Fig. 1: near 2")
if J then
  print(string.format("LCO frequency across the up-jump: %.4f -> %.4f per unit of U t / b", freq_lee(J.before) or 0 / 0,
    freq_lee(J.after) or 0 / 0))
end
if lower2 and upper2 then
  print(string.format("two LCOs at U*/U*_L = %.3f: pitch %.2f / %.2f deg, frequency %.4f / %.4f per unit of U t / b",
    ratio(lower2), math.deg(lower2.amp.alpha), math.deg(upper2.amp.alpha), freq_lee(lower2), freq_lee(upper2)))
  print("(Dimitriadis 2008 Fig. 2c: about 0.06 before the jump and 0.045 after)")
end

-- CSV
local path = cli.csv_path(opts, "lee_bifurcation.csv")
-- the rows go into the JSON as columns (parallel lists): wagner.json.encode repeats a key once
-- for every table that holds it, so a list of row objects would come out with duplicate keys
local json_rows = {}
local lines = { "sweep,ratio,U,direction,kind,period,freq_lee,h_amp,h_max,alpha_amp,alpha_max,alpha_amp_deg" }
for _, s in ipairs(sweeps) do
  for _, r in ipairs(s.d.rows) do
    local f = freq_lee(r)
    lines[#lines + 1] = string.format("%s,%.6g,%.10g,%s,%s,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g", s.name, ratio(r),
      r.value, r.direction, r.kind, has_period(r) and r.period or 0 / 0, f or 0 / 0, r.amp.h, r.max.h, r.amp.alpha,
      r.max.alpha, math.deg(r.amp.alpha))
    for k, val in pairs { sweep = s.name, ratio = ratio(r), direction = r.direction, kind = r.kind,
                          freq = f or 0, alpha_deg = math.deg(r.amp.alpha), h = r.amp.h } do
      local c = json_rows[k] or {}
      c[#c + 1] = val
      json_rows[k] = c
    end
  end
end
if path then
  local fh = assert(io.open(path, "w"))
  fh:write(table.concat(lines, "\n"), "\n")
  fh:close()
  print("diagram written to " .. path)
end

-- the brute-force diagram: the pitch amplitude of every sweep's points against U*/U*_L, one
-- series per sweep and direction
cli.plot(opts, function()
  local fig = wg.plot.figure { title = "Lee airfoil, brute-force bifurcation diagram" }
  local p = fig:panel { xlabel = "U*/U*_L", ylabel = "pitch amplitude (deg)" }
  for _, s in ipairs(sweeps) do
    local by = {}
    for _, r in ipairs(s.d.rows) do
      local key = s.name .. ", " .. r.direction
      local c = by[key] or { x = {}, y = {} }
      c.x[#c.x + 1], c.y[#c.y + 1] = ratio(r), math.deg(r.amp.alpha)
      by[key] = c
    end
    local keys = {}
    for k in pairs(by) do keys[#keys + 1] = k end
    table.sort(keys)
    for _, k in ipairs(keys) do p:points(by[k].x, by[k].y, { label = k }) end
  end
  return fig
end)

local top_up = up[#up]
cli.finish(opts, {
  flutter_speed = UL, points = #values, t = T, seconds = seconds,
  jump_ratio = J and J.mid, jump_below = J and J.below, jump_above = J and J.above, jump_rel_increase = J and J.rel,
  fallback_ratio = F and F.mid, fallback_below = F and F.below, fallback_above = F and F.above,
  hysteresis_width = J and F and (J.mid - F.mid),
  freq_before_jump = J and freq_lee(J.before), freq_after_jump = J and freq_lee(J.after),
  lower_freq_at_2 = lower2 and freq_lee(lower2), upper_freq_at_2 = upper2 and freq_lee(upper2),
  lower_alpha_deg_at_2 = lower2 and math.deg(lower2.amp.alpha), upper_alpha_deg_at_2 = upper2 and math.deg(upper2.amp.alpha),
  bistable_ratio = lower2 and ratio(lower2),
  large_jump_ratio = JL and JL.mid, large_jump_below = JL and JL.below, large_jump_above = JL and JL.above,
  small_jump_ratio = JS and JS.mid, small_jump_below = JS and JS.below, small_jump_above = JS and JS.above,
  max_alpha_deg = top_up and math.deg(top_up.amp.alpha), max_h = top_up and top_up.amp.h,
  rows = json_rows,
})
