-- The BACT wind-tunnel model (Looye 1998): torsional divergence and control reversal
-- dynamic pressures of the 2-DOF model with quasi-steady stability-derivative aerodynamics.
--
--   wagner scripts/flutter/bact.lua [--json]
--
-- JSON keys: divergence_q and reversal_q (Pa), divergence_q_psf, published_divergence_q
-- (20.34 kPa), published_reversal_q (169 kPa).
local wg = require "wagner"
local cli = require "wagner.cli"

local opts = cli.parse(arg, "usage: wagner scripts/flutter/bact.lua [--json]")
local data = wg.data.load("bact")
local model = wg.model.bact()
local qD = wg.static.divergence(model)
local qR = wg.static.reversal(model)
local psf = data.published.psf_in_Pa

print("BACT (Benchmark Active Controls Technology) section, quasi-steady derivatives")
print(model)
print(string.format("divergence dynamic pressure q_D = %.1f Pa = %.1f psf (Looye 1998: 20.34 kPa = 424.8 psf)", qD, qD / psf))
print(string.format("control reversal dynamic pressure q_R = %.1f Pa (Looye 1998: 169 kPa)", qR))
print("(q_R depends on CMAC_delta, which models/bact.lua reconstructs from the seed's printed q_R)")
cli.finish(opts, { divergence_q = qD, divergence_q_psf = qD / psf, reversal_q = qR,
                   published_divergence_q = 20.34e3, published_reversal_q = 169e3 })
