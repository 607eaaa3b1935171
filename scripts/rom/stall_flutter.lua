-- The workflow of Zhang et al. 2012 Fig. 3 (Zhang, Wang, Ye & Quan, AIAA J. 50(5), 2012) on a
-- pitch-plunge section in stall flutter (models/stall_flutter_section.lua): train a recursive
-- RBF network on the self-excited responses of the full-order model (the structure coupled with
-- the Leishman-Beddoes dynamic-stall model), couple it with the structure by the hybrid
-- multistep scheme of seed Eq. (10), and sweep the LCO amplitude and frequency against U*,
-- against the same sweep of the full-order model.
--
--   wagner scripts/rom/stall_flutter.lua [--json] [--csv DIR] [--save FILE]
--
-- JSON keys: train_seconds (training signal, network training and model selection),
-- rom_sweep_seconds, full_sweep_seconds, max_amp_error (largest relative error of the pitch and
-- plunge LCO amplitudes over the sweep), max_freq_error, train_error_cl, train_error_cm,
-- held_error_cl, held_error_cm (free-run relative RMS load errors, NARX:error), sigma, linear, m, n, centres, rows.
-- --csv DIR writes stall_flutter_lco.csv (vstar, full and ROM amplitudes and frequency ratios).
-- --save FILE writes the trained network (wagner-rom JSON).
local wg = require "wagner"
local cli = require "wagner.cli"

local usage = "usage: wagner scripts/rom/stall_flutter.lua [--json] [--csv DIR] [--save FILE]"
local vals, rest = cli.values(arg, { save = {} })
local opts = cli.parse(rest, usage)

local case = wg.data.load("stall_flutter_section")
local sec = wg.rom.section(case.section)
local full = wg.rom.lb_loads { params = wg.lb.naca0012 { mach = case.mach }, a = case.section.a,
  ds = case.ds, alpha_mean = case.alpha_mean }
local sw = case.sweep

local res = wg.rom.workflow { section = sec, loads = full, train = case.train, network = case.network,
  select_vstars = case.select_vstars, sweep_vstars = case.sweep_vstars, sweep = sw }
local net, rep, recs = res.net, res.report, res.records
local full_rows, rom_rows = res.full, res.rom
local full_seconds, train_seconds, rom_seconds = res.full_seconds, res.train_seconds, res.rom_seconds
local nw = case.network

-- reproduction of the training data and of held-out responses (free run, open loop: the
-- network driven by the full-order model's motion, its own loads fed back)
local _, train_error = net:error(recs)
local held = wg.rom.self_excited { section = sec, loads = full,
  sub = { vstar = 6.5, alpha0 = case.train.sub.alpha0 * 0.75, steps = 1500 },
  sup = { vstar = 7.0, alpha0 = case.train.sup.alpha0 * 2, steps = 3000 } }
local _, held_error = net:error(held)

local rom_rows, rom_seconds = wg.rom.sweep { section = sec, loads = net:loads(), vstars = case.sweep_vstars,
  steps = sw.steps, alpha0 = sw.alpha0, t_skip = sw.t_skip }

local max_amp, max_freq = res.max_amp_error, res.max_freq_error
local rows = {}
print("Stall flutter of a pitch-plunge section (NACA 0012, Leishman-Beddoes, M = 0.3, alpha_m = 12 deg)")
print(string.format("  network: m = %d, n = %d, %d centres, sigma = %g, linear part %s (selection error %.3g)",
  nw.m, nw.n, net:info().centres, rep.sigma, tostring(rep.linear), rep.error))
print("    U*    kind(full/ROM)       alpha amp [deg] full  ROM   err     h/b amp full  ROM    err    w/wa full  ROM    err")
for i, a in ipairs(full_rows) do
  local b = rom_rows[i]
  local ea, eh, ef = b.amp_alpha / a.amp_alpha - 1, b.amp_h / a.amp_h - 1, b.freq_ratio / a.freq_ratio - 1
  rows[i] = { vstar = a.vstar, full_amp_alpha = a.amp_alpha, rom_amp_alpha = b.amp_alpha,
    full_amp_h = a.amp_h, rom_amp_h = b.amp_h, full_freq_ratio = a.freq_ratio, rom_freq_ratio = b.freq_ratio }
  print(string.format("  %5.2f  %-9s/%-9s  %7.3f %7.3f %+6.2f%%   %7.4f %7.4f %+6.2f%%   %6.4f %6.4f %+6.2f%%",
    a.vstar, a.kind, b.kind, math.deg(a.amp_alpha), math.deg(b.amp_alpha), 100 * ea, a.amp_h, b.amp_h, 100 * eh,
    a.freq_ratio, b.freq_ratio, 100 * ef))
end
print(string.format("  free-run load errors (relative RMS): training C_l %.3g, C_m %.3g; held-out (U* = 6.5 decaying, 7.0 growing) C_l %.3g, C_m %.3g",
  train_error[1], train_error[2], held_error[1], held_error[2]))
print(string.format("  full-order sweep %.3f s; training %.3f s + ROM sweep %.3f s", full_seconds, train_seconds, rom_seconds))

local csv = {}
for i, r in ipairs(rows) do
  csv[i] = { r.vstar, r.full_amp_alpha, r.rom_amp_alpha, r.full_amp_h, r.rom_amp_h, r.full_freq_ratio,
    r.rom_freq_ratio }
end
cli.write_csv(opts, "stall_flutter_lco.csv", { "vstar", "full_amp_alpha", "rom_amp_alpha", "full_amp_h",
  "rom_amp_h", "full_freq_ratio", "rom_freq_ratio" }, csv)
if vals.save then net:save(vals.save, { case = "stall_flutter_section", source = case.source,
  train = case.train, mach = case.mach, alpha_mean = case.alpha_mean }) end
cli.finish(opts, { train_seconds = train_seconds, rom_sweep_seconds = rom_seconds,
  full_sweep_seconds = full_seconds, max_amp_error = max_amp, max_freq_error = max_freq,
  train_error_cl = train_error[1], train_error_cm = train_error[2],
  held_error_cl = held_error[1], held_error_cm = held_error[2],
  sigma = rep.sigma, linear = rep.linear, m = nw.m, n = nw.n, centres = net:info().centres, rows = rows })
