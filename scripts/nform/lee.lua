-- The Lee et al. pitch-plunge airfoil (Dimitriadis 2008: Dimitriadis 2008 Sec. V; Lee, Jiang & Wong
-- 1999), cubic pitch stiffness beta_alpha = 80, Wagner aerodynamics (8 states): the Hopf normal
-- form at the flutter point U*_L and its LCO amplitudes against the shooting branch.
--
--   wagner scripts/nform/lee.lua [--json] [--csv DIR] [--umax R]
--
-- Prints the normal form (c1, l1, the quintic c2), the classification, a table of the cubic
-- (Abdelkefi & Ghommem 2013 Eqs. 18-21) and fifth-order normal-form amplitudes against shooting continuation
-- at U*/U*_L = 1.0005 .. 1.05, and the special points of the shooting branch continued to
-- U*/U*_L = R (default 2.6): the branch leaves the Hopf point stable (supercritical), folds at
-- 2.35 U*_L, runs back unstable to a second fold at 1.85 and is stable again (Dimitriadis 2008). --csv
-- DIR writes lee_nform_lco.csv (U, U/U_L, the three amplitudes of pitch and plunge, the periods,
-- stability). The model is nondimensional (b = 1, omega_alpha = 1): U is U*, time omega_alpha t.
-- JSON keys: U_f (U*_L of the Hopf point), omega_f, Ne_real, Ne_imag (c1 with |q| = 1), l1,
-- kind, c2_real, c2_imag, dlambda_real, dlambda_imag, max_rel_err_2pct (the largest relative
-- amplitude error of the cubic normal form for U <= 1.02 U_f, pitch and plunge),
-- max_rel_err5_2pct (the same for the fifth order), folds (U*/U*_L of the LP points), umax.
local wg = require "wagner"
local cli = require "wagner.cli"

local usage = "usage: wagner scripts/nform/lee.lua [--json] [--csv DIR] [--umax R]"
local vals, rest = cli.values(arg, { umax = { default = 2.6, number = true } })
local opts = cli.parse(rest, usage)
if not (vals.umax > 1.05) then error("--umax must be > 1.05 (a multiple of U*_L)", 0) end

local sec = wg.model.section(wg.data.load("lee_airfoil"))
local sys = sec:system { U = 6.2851, elements = { wg.nl.cubic { dof = "alpha", k3 = 80, relative = true } } }
local h = wg.cont.hopf(sys, { param = "U", near = 6.2851 })
local nf = wg.nform.hopf(sys, h)

print("Lee et al. pitch-plunge airfoil, beta_alpha = 80, Wagner aerodynamics (Dimitriadis 2008 Sec. V)")
print(tostring(nf))
print(string.format("  U*_L = %.6f, omega = %.6f (per omega_alpha t), T = %.5f", nf.p_c, nf.omega, nf.period))
print(string.format("  c1 = N_e = %.6g %+.6gi (|q| = 1), l1 = %.6g: %s", nf.c1.re, nf.c1.im, nf.l1, nf.kind))
if nf.c2 then
  print(string.format("  c2 = %.6g %+.6gi, d2lambda/dU*^2 = %.6g %+.6gi, dc1/dU* = %.6g %+.6gi",
    nf.c2.re, nf.c2.im, nf.d2lambda.re, nf.d2lambda.im, nf.dc1.re, nf.dc1.im))
end
print(string.format("  |q|: h %.5g, alpha %.5g per unit w", nf.q.abs.h, nf.q.abs.alpha))

-- the shooting branch from the Hopf point, with UZ points where the normal form is compared
local ratios = { 1.0005, 1.001, 1.002, 1.005, 1.01, 1.02, 1.05 }
local uz = {}
for i, r in ipairs(ratios) do uz[i] = r * nf.p_c end
local b = wg.cont.lco(sys, h, { pmax = vals.umax * nf.p_c, uz = uz, progress = false })

print("")
print(string.format("%9s %10s %10s %10s %9s %9s %10s %10s %10s %9s %9s", "U/U_L", "alpha_nf", "alpha_nf5",
  "alpha_sh", "err", "err5", "h_nf", "h_nf5", "h_sh", "err", "err5"))
local rows, maxerr, maxerr5 = {}, 0, 0
for _, sp in ipairs(b:special()) do
  if sp.label == "UZ" then
    local a = assert(wg.nform.amplitude(nf, sp.p))
    local a5 = wg.nform.amplitude(nf, sp.p, { order = 5 })
    local ratio = sp.p / nf.p_c
    local e = { a.amp.alpha / sp.amp.alpha - 1, a.amp.h / sp.amp.h - 1 }
    local e5 = { a5 and a5.amp.alpha / sp.amp.alpha - 1 or 0 / 0, a5 and a5.amp.h / sp.amp.h - 1 or 0 / 0 }
    if ratio <= 1.0201 then
      maxerr = math.max(maxerr, math.abs(e[1]), math.abs(e[2]))
      maxerr5 = math.max(maxerr5, math.abs(e5[1]), math.abs(e5[2]))
    end
    rows[#rows + 1] = { U = sp.p, ratio = ratio, alpha_nf = a.amp.alpha, alpha_nf5 = a5 and a5.amp.alpha or 0 / 0,
      alpha_shoot = sp.amp.alpha, h_nf = a.amp.h, h_nf5 = a5 and a5.amp.h or 0 / 0, h_shoot = sp.amp.h,
      T_nf = a.period, T_nf5 = a5 and a5.period or 0 / 0, T_shoot = sp.T, stable = tostring(sp.stable) }
    print(string.format("%9.4f %10.6f %10.6f %10.6f %8.3f%% %8.3f%% %10.6f %10.6f %10.6f %8.3f%% %8.3f%%", ratio,
      a.amp.alpha, rows[#rows].alpha_nf5, sp.amp.alpha, 100 * e[1], 100 * e5[1],
      a.amp.h, rows[#rows].h_nf5, sp.amp.h, 100 * e[2], 100 * e5[2]))
  end
end
print("")
local folds = {}
for _, sp in ipairs(b:special()) do
  if sp.label ~= "UZ" then
    print(string.format("special point %-2s at U*/U*_L = %.5f (U* = %.5f), pitch %.3f deg, T = %.4f",
      sp.label, sp.p / nf.p_c, sp.p, math.deg(sp.absmax.alpha), sp.T))
    if sp.label == "LP" then folds[#folds + 1] = sp.p / nf.p_c end
  end
end
print(string.format("the normal form: %s at U*_L (l1 = %.4f), Re c2 %s 0 (%s); the folds of the branch (%s) lie far "
  .. "outside its reach", nf.kind, nf.l1, nf.c2 and nf.c2.re < 0 and "<" or ">=",
  nf.c2 and (nf.c2.re * nf.c1.re > 0 and "no fold in the quintic normal form either" or "a quintic fold") or "-",
  #folds > 0 and table.concat((function() local t = {} for i, f in ipairs(folds) do t[i] = string.format("%.3f", f) end return t end)(), ", ") or "none"))
print("published (Dimitriadis 2008): supercritical Hopf at U*_L = 6.29, folds at U*/U*_L = 2.35 and 1.85")

local csv = {}
for i, r in ipairs(rows) do
  csv[i] = { r.U, r.ratio, r.alpha_nf, r.alpha_nf5, r.alpha_shoot, r.h_nf, r.h_nf5, r.h_shoot, r.T_nf,
    r.T_nf5, r.T_shoot, r.stable }
end
local path = cli.write_csv(opts, "lee_nform_lco.csv", { "U", "U_over_UL", "alpha_nf", "alpha_nf5",
  "alpha_shoot", "h_nf", "h_nf5", "h_shoot", "T_nf", "T_nf5", "T_shoot", "stable" }, csv)
if path then print("comparison written to " .. path) end

cli.finish(opts, {
  U_f = nf.p_c, omega_f = nf.omega, Ne_real = nf.Ne.re, Ne_imag = nf.Ne.im, l1 = nf.l1, kind = nf.kind,
  c2_real = nf.c2 and nf.c2.re, c2_imag = nf.c2 and nf.c2.im,
  dlambda_real = nf.dlambda.re, dlambda_imag = nf.dlambda.im,
  max_rel_err_2pct = maxerr, max_rel_err5_2pct = maxerr5, folds = folds, umax = vals.umax,
})
