-- NATA (Abdelkefi & Ghommem 2013, Sec. 3): the Hopf normal form at flutter onset and
-- its LCO amplitudes against shooting continuation.
--
--   wagner scripts/nform/nata.lua [--json] [--csv DIR] [--k_alpha2 K] [--c_s C]
--
-- Defaults: k_alpha2 = 10 N m/rad^3 (Abdelkefi & Ghommem 2013 case 1) and the stall coefficient c_s = 10.5 (the
-- seed does not print c_s; 6.456 < c_s < 10.847 reproduces its classification of the four
-- springs: a choice to exercise the code, not a claim about the apparatus), rho = 1.225 kg/m^3.
-- Prints the normal form, the classification of the seed's four springs at this c_s, the
-- super/subcritical line in the (c_s, k_alpha2) plane and a table of normal-form and shooting
-- amplitudes on the branch from the Hopf point up to its first fold, with the pitch amplitude
-- of the identified delayed-Duffing ROM (Abdelkefi & Ghommem 2013 Eq. 22) simulated by the DDE integrator
-- (supercritical cases), and the fifth-order normal-form amplitudes; --csv DIR writes them side
-- by side as nata_nform_lco.csv. JSON keys: U_f (m/s), omega_f (rad/s),
-- Ne_real, Ne_imag (seed Eq. 16's N_e = c1 with unit eigenvectors, 1/(s m^2)-like units of the
-- state), l1, kind, dlambda_real, dlambda_imag (per m/s), mu_coef (= 2 Re dlambda, seed Table
-- 2's 0.868), delta_coef (= Im dlambda / omega_f, Table 2's 0.0238), boundary_slope (Re c1 = 0
-- on c_s = boundary_slope k_alpha2), cs_min, cs_max (the reproducing range), max_rel_err_1pct
-- (the largest relative amplitude error for U <= 1.01 U_f), max_rel_err5_2pct (the same for the
-- fifth-order normal form and U <= 1.02 U_f), c2_real, c2_imag (the quintic coefficient).
local wg = require "wagner"
local cli = require "wagner.cli"

local usage = "usage: wagner scripts/nform/nata.lua [--json] [--csv DIR] [--k_alpha2 K] [--c_s C]"
local vals, rest = cli.values(arg, { k_alpha2 = { default = 10, number = true }, c_s = { default = 10.5, number = true } })
local opts = cli.parse(rest, usage)

local data = wg.data.load("nata")
local model = wg.model.nata(data.params)
local function nform(k, cs)
  local el = {}
  if k ~= 0 then el[#el + 1] = wg.nl.poly { dof = "alpha", k = { 0, 0, k } } end
  if cs ~= 0 then el[#el + 1] = wg.nl.nata_stall { params = data.params, c_s = cs } end
  local sys = model:system { U = 9, rho = data.rho, elements = el }
  local h = wg.cont.hopf(sys, { param = "U", near = 9 })
  return wg.nform.hopf(sys, h), sys, h
end

local nf, sys, h = nform(vals.k_alpha2, vals.c_s)
local ck, cs = nform(1, 0).c1.re, nform(0, 1).c1.re
local slope = ck / -cs

print(string.format("NATA (Abdelkefi & Ghommem 2013), k_alpha2 = %g N m/rad^3, c_s = %g, rho = %g kg/m^3", vals.k_alpha2, vals.c_s, data.rho))
print(tostring(nf))
print(string.format("  U_f = %.6f m/s (published 9.12), omega_f = %.6f rad/s, T = %.6f s", nf.p_c, nf.omega, nf.period))
print(string.format("  dlambda/dU = %.6f %+.6fi per m/s: seed Table 2 mu = 2 Re = %.4f (0.868), delta = Im/omega_f = %.5f (0.0238)",
  nf.dlambda.re, nf.dlambda.im, 2 * nf.dlambda.re, nf.dlambda.im / nf.omega))
print(string.format("  c1 = N_e = %.6g %+.6gi (|q| = 1), l1 = %.6g: %s", nf.c1.re, nf.c1.im, nf.l1, nf.kind))
print(string.format("  |q|: h %.5g m, alpha %.5g rad per unit w", nf.q.abs.h, nf.q.abs.alpha))
print(string.format("  Re c1 = %.5e k_alpha2 %+.5e c_s: supercritical below the line c_s = k_alpha2 / %.4f", ck, cs, 1 / slope))
print(string.format("  Abdelkefi & Ghommem's (2013) classification (10, 15, 30 super; 50.4 sub) holds for %.3f < c_s < %.3f", 30 * slope, 50.4 * slope))
local kinds = {}
for _, k in ipairs { 10, 15, 30, 50.4 } do
  local n = nform(k, vals.c_s)
  kinds[#kinds + 1] = string.format("%g: %s (l1 %.4g)", k, n.kind, n.l1)
end
print("  at this c_s: " .. table.concat(kinds, ", "))

-- the delayed-Duffing ROM (Abdelkefi & Ghommem 2013 Eq. 22) identified from the normal form, on its first
-- branch of tau (wagner.nform.delay_rom; docs/methods/delay-roms.md)
local rom
if nf.kind == "supercritical" then
  for _, id in ipairs(wg.nform.delay_rom(nf, { form = "duffing", tau_max = 2 })) do
    if id.feasible then rom = id break end
  end
  if rom then
    print(string.format("delayed-Duffing ROM (Abdelkefi & Ghommem 2013 Eq. 22): tau = %.5f s, Gamma = %.6g", rom.tau, rom.Gamma))
  end
end

-- normal form and delay ROM against shooting
local rows, maxerr, maxerr5 = {}, 0, 0
if nf.kind ~= "degenerate" then
  local ratios = { 1.0005, 1.001, 1.002, 1.005, 1.01, 1.015, 1.02 }
  local side = (nf.kind == "supercritical") == (nf.dlambda.re > 0) and 1 or -1
  local uz = {}
  for i, r in ipairs(ratios) do uz[i] = nf.p_c * (1 + side * (r - 1)) end
  local b = wg.cont.lco(sys, h, { pmin = 0.97 * nf.p_c, pmax = 1.03 * nf.p_c, dsmax = 0.05, uz = uz, progress = false })
  print("")
  print(string.format("%9s %11s %11s %11s %11s %9s %9s %9s %9s %10s %10s", "U/U_f", "alpha_nf", "alpha_shoot",
    "h_nf", "h_shoot", "err_alpha", "err_h", "err5_alph", "err5_h", "T_nf", "T_shoot"))
  print("  (err: the cubic normal form, Abdelkefi & Ghommem 2013 Eqs. 18-21; err5: to fifth order, docs/methods/normal-forms.md)")
  -- the sheet the normal form describes: from the Hopf point to the first fold
  for _, sp in ipairs(b:points()) do
    if sp.label == "LP" then break end
    if sp.label == "UZ" then
      local a = wg.nform.amplitude(nf, sp.p)
      if a then
        local ea, eh = a.amp.alpha / sp.amp.alpha - 1, a.amp.h / sp.amp.h - 1
        local a5 = wg.nform.amplitude(nf, sp.p, { order = 5 })
        local ea5 = a5 and a5.amp.alpha / sp.amp.alpha - 1 or 0 / 0
        local eh5 = a5 and a5.amp.h / sp.amp.h - 1 or 0 / 0
        local eps = math.abs(sp.p / nf.p_c - 1)
        if eps <= 0.0101 then maxerr = math.max(maxerr, math.abs(ea), math.abs(eh)) end
        if eps <= 0.0201 then maxerr5 = math.max(maxerr5, math.abs(ea5), math.abs(eh5)) end
        local alpha_rom = 0 / 0
        if rom then
          local ok, _, info = pcall(wg.nform.delay_rom_simulate, rom, sp.p)
          if ok and info.amp and info.amp.alpha then alpha_rom = info.amp.alpha end
        end
        rows[#rows + 1] = { U = sp.p, ratio = sp.p / nf.p_c, alpha_nf = a.amp.alpha, alpha_shoot = sp.amp.alpha,
          h_nf = a.amp.h, h_shoot = sp.amp.h, T_nf = a.period, T_shoot = sp.T, stable = tostring(sp.stable),
          alpha_rom = alpha_rom, alpha_nf5 = a5 and a5.amp.alpha or 0 / 0, h_nf5 = a5 and a5.amp.h or 0 / 0 }
        print(string.format("%9.4f %11.6f %11.6f %11.7f %11.7f %8.3f%% %8.3f%% %8.3f%% %8.3f%% %10.6f %10.6f", sp.p / nf.p_c,
          a.amp.alpha, sp.amp.alpha, a.amp.h, sp.amp.h, 100 * ea, 100 * eh, 100 * ea5, 100 * eh5, a.period, sp.T))
      end
    end
  end
end

local csv = {}
for i, r in ipairs(rows) do
  csv[i] = { r.U, r.ratio, r.alpha_nf, r.alpha_rom, r.alpha_shoot, r.h_nf, r.h_shoot, r.T_nf, r.T_shoot,
    r.stable, r.alpha_nf5, r.h_nf5 }
end
local path = cli.write_csv(opts, "nata_nform_lco.csv", { "U", "U_over_Uf", "alpha_nf", "alpha_rom",
  "alpha_shoot", "h_nf", "h_shoot", "T_nf", "T_shoot", "stable", "alpha_nf5", "h_nf5" }, csv)
if path then
  print("comparison written to " .. path)
end

cli.finish(opts, {
  U_f = nf.p_c, omega_f = nf.omega, Ne_real = nf.Ne.re, Ne_imag = nf.Ne.im, l1 = nf.l1, kind = nf.kind,
  rom_tau = rom and rom.tau, rom_Gamma = rom and rom.Gamma,
  dlambda_real = nf.dlambda.re, dlambda_imag = nf.dlambda.im, mu_coef = 2 * nf.dlambda.re,
  delta_coef = nf.dlambda.im / nf.omega, boundary_slope = slope, cs_min = 30 * slope, cs_max = 50.4 * slope,
  k_alpha2 = vals.k_alpha2, c_s = vals.c_s, max_rel_err_1pct = maxerr, max_rel_err5_2pct = maxerr5,
  c2_real = nf.c2 and nf.c2.re, c2_imag = nf.c2 and nf.c2.im,
})
