-- An example regression script for `wagner test` (docs/guide-testing.md): the Lee et al.
-- airfoil's linear flutter and its LCO branch. Run it with
--   wagner test examples/suite
-- The first run writes examples/suite/baselines/lee_flutter.json; later runs compare with it.
local t = wagner.testing
local wg = wagner

local sec = wg.model.section(wg.data.load("lee_airfoil"))
local r = wg.flutter.p(sec, { V = wg.linspace(5, 7.5, 26) })
local f = r.flutter[1]
-- against the published value (Lee et al. 1999; Dimitriadis 2008, Sec. V): no baseline needed
t.near("flutter_speed_published", f.V, { expect = 6.2851, abs = 1e-4 })
-- against this suite's baseline: a change of 1e-8 relative is a regression
t.near("flutter_speed", f.V, { rel = 1e-8 })
t.near("flutter_frequency", f.omega, { rel = 1e-8 })
t.equal("crossings", #r.crossings)
t.truthy("ended well", r.status == "ok")
