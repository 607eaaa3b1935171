-- The Goland wing (models/goland/, scripts/models/goland.lua): flutter of the 4-mode modal model
-- with tabulated strip-theory Theodorsen aerodynamics by p-k and k, and by the p-method on a
-- rational function approximation of the table (P-LS), at sea level.
--
--   wagner scripts/flutter/goland.lua [--json] [--csv DIR] [--plot FILE]   (--plot: p-k V-g and V-f)
--
-- JSON keys: flutter_speed (m/s) and flutter_frequency (Hz) by p-k, flutter_omega (rad/s),
-- k_method_flutter_speed, pls_roger_flutter_speed and pls_minstate_flutter_speed (m/s), the
-- RFA errors (rms, normalised), published_flutter_speed (137 m/s) and published_omega (70 rad/s).
local wg = require "wagner"
local cli = require "wagner.cli"

local opts = cli.parse(arg, "usage: wagner scripts/flutter/goland.lua [--json] [--csv DIR] [--plot FILE]")
local d = wg.data.load("goland/goland")
local model = wg.model.from_op4 { file = wg.data.models_dir() .. "/goland/goland.op4", k = d.k, bref = d.bref }
local V = wg.linspace(20, 200, 91)

local pk = wg.flutter.pk(model, { V = V, rho = 1.225 })
local rk = wg.flutter.k(model, { k = wg.linspace(2, 0.05, 200), rho = 1.225 })
local kfit = {}
for _, k in ipairs(d.k) do if k <= 2 then kfit[#kfit + 1] = k end end
local fits, pls = {}, {}
for _, c in ipairs { { "roger", 4 }, { "minstate", 6 } } do
  fits[c[1]] = wg.rfa.fit(model, { k = kfit, method = c[1], nlags = c[2], optimize = true, exact_k0 = true })
  pls[c[1]] = wg.flutter.p(fits[c[1]]:model(model), { V = V, rho = 1.225 })
end
for name, r in pairs { pk = pk, k = rk, pls_roger = pls.roger, pls_minstate = pls.minstate } do
  local path = cli.csv_path(opts, "goland_" .. name .. ".csv")
  if path then r:csv(path) end
end

print("Goland wing: 4 modes (" .. table.concat(d.names, ", ") .. "), strip theory, sea level")
print("p-k:")
print(pk)
print("k-method:")
print(rk)
for _, name in ipairs { "roger", "minstate" } do
  print(string.format("P-LS on a %s RFA (%s):", name, tostring(fits[name])))
  print(pls[name])
end
local f = pk.flutter[1]
print(string.format("flutter at %.2f m/s, %.2f rad/s (published strip theory: %g m/s, %g rad/s)",
  f.V, f.omega, d.reference.flutter.speed, d.reference.flutter.frequency))
cli.plot(opts, function() return wg.plot.vg(pk, { title = "Goland wing, p-k (sea level)" }) end)
cli.finish(opts, {
  flutter_speed = f.V, flutter_frequency = f.f, flutter_omega = f.omega,
  k_method_flutter_speed = rk.flutter[1] and rk.flutter[1].V,
  pls_roger_flutter_speed = pls.roger.flutter[1] and pls.roger.flutter[1].V,
  pls_minstate_flutter_speed = pls.minstate.flutter[1] and pls.minstate.flutter[1].V,
  rfa_roger_rms = fits.roger:info().rms, rfa_minstate_rms = fits.minstate:info().rms,
  published_flutter_speed = d.reference.flutter.speed, published_omega = d.reference.flutter.frequency,
})
