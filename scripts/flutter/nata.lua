-- The NATA pitch-plunge apparatus (Abdelkefi & Ghommem 2013), linearised: flutter by
-- the p-method on its quasi-steady state space.
--
--   wagner scripts/flutter/nata.lua [--json] [--csv DIR] [--plot FILE]   (--plot: V-g and V-f)
--
-- JSON keys: flutter_speed (m/s), flutter_frequency (Hz), flutter_omega (rad/s),
-- published_flutter_speed (9.12 m/s).
local wg = require "wagner"
local cli = require "wagner.cli"

local opts = cli.parse(arg, "usage: wagner scripts/flutter/nata.lua [--json] [--csv DIR] [--plot FILE]")
local data = wg.data.load("nata")
local model = wg.model.nata()
local r = wg.flutter.p(model, { V = wg.linspace(0.5, 15, 59), rho = data.rho })
local path = cli.csv_path(opts, "nata_p.csv")
if path then r:csv(path) end

print("NATA (Texas A&M Nonlinear Aeroelastic Test Apparatus), linearised, rho = " .. data.rho .. " kg/m^3")
print(r)
local f = r.flutter[1]
if f then
  print(string.format("flutter at %.4f m/s, %.4f Hz (published: %.2f m/s)", f.V, f.f, data.published.flutter_speed))
end
cli.plot(opts, function() return wg.plot.vg(r, { title = "NATA, p-method" }) end)
cli.finish(opts, { flutter_speed = f and f.V, flutter_frequency = f and f.f, flutter_omega = f and f.omega,
                   published_flutter_speed = data.published.flutter_speed })
