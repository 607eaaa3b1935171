-- Benchmark: the cost accounting of Zhang et al. 2012 Table 1 (Zhang et al., AIAA J. 50(5), 2012) for the
-- recursive RBF ROM workflow on the stall-flutter section of models/stall_flutter_section.lua:
-- the full-order LCO sweep against training (the self-excited signal, the model selection runs
-- and the network fit) plus the ROM sweep, all in this run.
--
--   wagner scripts/bench/rom_speedup.lua [--json] [--quick]
--
-- The seed's full-order model is an Euler CFD solver (82 h for one LCO); ours is the
-- Leishman-Beddoes model, a few exponentials per step, so here the ROM cannot be faster per
-- step: the measured speed-up is below 1 and the benchmark also reports what decides the
-- speed-up for an expensive full-order model. With c_f and c_r the costs of one coupled step of
-- the full-order model and of the ROM, N_s the steps of the sweep and N_t the full-order steps
-- of training, and T_fit the network fit alone,
--     speedup = c_f N_s / (c_f N_t + T_fit + c_r N_s)  ->  N_s / N_t  as c_f grows,
-- and the ROM pays off (speedup 1) once c_f > (T_fit + c_r N_s) / (N_s - N_t).
--
-- JSON keys: full_sweep_seconds, train_seconds, rom_sweep_seconds, speedup (the first over the
-- other two), fit_seconds, full_step_us, rom_step_us, sweep_steps, training_full_steps,
-- asymptotic_speedup, break_even_full_step_us (absent when the sweep is shorter than the
-- training runs), points, max_amp_error, max_freq_error.
local wg = require "wagner"
local cli = require "wagner.cli"

local opts = cli.parse(arg, "usage: wagner scripts/bench/rom_speedup.lua [--json] [--quick]", { quick = true })

local case = wg.data.load("stall_flutter_section")
local sec = wg.rom.section(case.section)
local full = wg.rom.lb_loads { params = wg.lb.naca0012 { mach = case.mach }, a = case.section.a,
  ds = case.ds, alpha_mean = case.alpha_mean }
local network = {}
for k, v in pairs(case.network) do network[k] = v end
local sweep = { steps = case.sweep.steps, alpha0 = case.sweep.alpha0, t_skip = case.sweep.t_skip }
-- a denser sweep than the regression's: 11 speeds over the same range
local vstars = {}
for i = 0, 10 do vstars[#vstars + 1] = 6.75 + 0.05 * i end
if opts.quick then
  -- a cheap configuration for the test suite: same case, smaller network, one spread, 3 speeds
  network.centres, network.sigmas, network.linear = 200, { 8 }, false
  sweep.steps = 4000
  vstars = { 6.9, 7.0, 7.1 }
end

local res = wg.rom.workflow { section = sec, loads = full, train = case.train, network = network,
  select_vstars = case.select_vstars, sweep_vstars = vstars, sweep = sweep }

local Ns = #vstars * (sweep.steps + 1)
local Nt = (case.train.sub.steps + 1) + (case.train.sup.steps + 1) + #case.select_vstars * (sweep.steps + 1)
local cf = res.full_seconds / Ns
local cr = res.rom_seconds / Ns
local ncand = #res.report.candidates
-- the fit: training minus its full-order runs, minus the closed-loop selection runs of the ROM
local fit = math.max(0, res.train_seconds - cf * Nt - ncand * cr * #case.select_vstars * (sweep.steps + 1))
local speedup = res.full_seconds / (res.train_seconds + res.rom_seconds)
local asym = Ns / Nt
local breakeven = Ns > Nt and (res.train_seconds - cf * Nt + cr * Ns) / (Ns - Nt) or nil

print(string.format("RBF ROM workflow, stall-flutter section, %d speeds x %d steps%s", #vstars, sweep.steps,
  opts.quick and " (quick)" or ""))
print(string.format("  full-order sweep    %8.3f s   (%.3f us per coupled step)", res.full_seconds, 1e6 * cf))
print(string.format("  training            %8.3f s   (full-order runs %.3f s, network fit and selection %.3f s)",
  res.train_seconds, cf * Nt, res.train_seconds - cf * Nt))
print(string.format("  ROM sweep           %8.3f s   (%.3f us per coupled step)", res.rom_seconds, 1e6 * cr))
print(string.format("  speed-up %.4g (full / (training + ROM)); for an expensive full-order model it tends to N_s/N_t = %.3g;", speedup, asym))
if breakeven then
  print(string.format("  the ROM pays off once a full-order step costs more than %.3g us", 1e6 * breakeven))
else
  print("  the sweep is shorter than the training runs: the ROM cannot pay off whatever a full-order step costs")
end
print(string.format("  LCO amplitudes within %.2f%%, frequencies within %.2f%% of the full-order model",
  100 * res.max_amp_error, 100 * res.max_freq_error))
cli.finish(opts, {
  full_sweep_seconds = res.full_seconds, train_seconds = res.train_seconds, rom_sweep_seconds = res.rom_seconds,
  speedup = speedup, fit_seconds = fit, full_step_us = 1e6 * cf, rom_step_us = 1e6 * cr, sweep_steps = Ns,
  training_full_steps = Nt, asymptotic_speedup = asym, break_even_full_step_us = breakeven and 1e6 * breakeven,
  points = #vstars, max_amp_error = res.max_amp_error, max_freq_error = res.max_freq_error,
})
