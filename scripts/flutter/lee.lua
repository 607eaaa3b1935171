-- The Lee et al. pitch-plunge airfoil (Dimitriadis 2008 Sec. V and appendix): linear flutter by the
-- p-method on the 8-state Wagner model, and by p-k and k with exact Theodorsen aerodynamics.
--
--   wagner scripts/flutter/lee.lua [--json] [--csv DIR] [--plot FILE]
--
-- --plot FILE draws the V-g and V-f diagrams of the p-method (Wagner aerodynamics).
--
-- The model is nondimensional (b = 1, omega_alpha = 1): speeds are U* = V/(b omega_alpha) and
-- frequencies omega/omega_alpha. JSON keys: flutter_speed (U*, p-method on the Wagner model),
-- flutter_frequency (omega/omega_alpha), flutter_k, theodorsen_flutter_speed and
-- theodorsen_flutter_frequency (p-k), k_method_flutter_speed, published_flutter_speed (6.2851,
-- Lee et al. 1999).
local wg = require "wagner"
local cli = require "wagner.cli"

local opts = cli.parse(arg, "usage: wagner scripts/flutter/lee.lua [--json] [--csv DIR] [--plot FILE]")
local data = wg.data.load("lee_airfoil")
local V = wg.linspace(0.5, 8, 76)

local wagner_model = wg.model.section(data)
local rp = wg.flutter.p(wagner_model, { V = V })

local t = {}
for k, v in pairs(data) do t[k] = v end
t.aero = "theodorsen"
local theo = wg.model.section(t)
local rpk = wg.flutter.pk(theo, { V = V })
local rk = wg.flutter.k(theo, { k = wg.linspace(1.5, 0.04, 150) })

for name, r in pairs { p_wagner = rp, pk_theodorsen = rpk, k_theodorsen = rk } do
  local path = cli.csv_path(opts, "lee_" .. name .. ".csv")
  if path then r:csv(path) end
end

print("Lee et al. pitch-plunge airfoil: mu = 100, a = -0.5, x_alpha = 0.25, r_alpha = 0.5, omega_h/omega_alpha = 0.2")
print("")
print("p-method, Wagner aerodynamics (Jones' two lags, 8 states):")
print(rp)
print("p-k, exact Theodorsen aerodynamics:")
print(rpk)
print("k-method (V-g), exact Theodorsen aerodynamics:")
print(rk)
local f1, f2, f3 = rp.flutter[1], rpk.flutter[1], rk.flutter[1]
print("")
print(string.format("flutter speed U* = %.5f (published 6.2851), omega/omega_alpha = %.5f", f1.V, f1.omega))
if f2 then
  print(string.format("with exact Theodorsen aerodynamics: U* = %.5f (%.2f%% below, Jones' approximation error)",
    f2.V, 100 * (1 - f2.V / f1.V)))
end
if opts.csv then print("V-g / V-f data written to " .. opts.csv) end
cli.plot(opts, function() return wg.plot.vg(rp, { title = "Lee airfoil, p-method (Wagner aerodynamics)" }) end)

cli.finish(opts, {
  flutter_speed = f1.V, flutter_frequency = f1.omega, flutter_k = f1.k,
  theodorsen_flutter_speed = f2 and f2.V, theodorsen_flutter_frequency = f2 and f2.omega,
  k_method_flutter_speed = f3 and f3.V, published_flutter_speed = 6.2851,
})
