-- The LCO branch of the Lee airfoil with a cubic pitch spring (beta = 80): the folds where the
-- jump and the fall-back happen (published 2.35 and 1.85 U*_L, Dimitriadis 2008, Fig. 2).
local t = wagner.testing
local wg = wagner

local sec = wg.model.section(wg.data.load("lee_airfoil"))
local UL = wg.flutter.p(sec, { V = wg.linspace(5, 7.5, 26) }).flutter[1].V
local sys = sec:system { U = UL, elements = { wg.nl.cubic { dof = "alpha", k3 = 80, relative = true } } }
local hopf = wg.cont.hopf(sys, { param = "U", near = UL })
local b = wg.cont.lco(sys, hopf, { pmax = 2.6 * UL, progress = false })
local folds = {}
for _, sp in ipairs(b:special()) do
  if sp.label == "LP" then folds[#folds + 1] = sp.p / UL end
end
t.equal("folds", #folds)
t.near("upper_fold", folds[1], { expect = 2.35, abs = 0.01 })
t.near("lower_fold", folds[2], { expect = 1.85, abs = 0.01 })
t.near("upper_fold_baseline", folds[1], { rel = 1e-6 })
