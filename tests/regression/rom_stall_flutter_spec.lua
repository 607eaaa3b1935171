-- Zhang et al. 2012's central claim (Zhang, Wang, Ye & Quan, AIAA J. 50(5), 2012, Sec. IV.B): a
-- recursive RBF network trained on self-excited responses predicts the LCOs of the full-order
-- aeroelastic model over a range of reduced velocity. Here the full-order model is the
-- pitch-plunge section of models/stall_flutter_section.lua with the Leishman-Beddoes
-- dynamic-stall aerodynamics (stall-limited flutter, LCO pitch amplitudes 3.8-5.6 deg for
-- U* = 6.8-7.2), and the whole workflow is scripts/rom/stall_flutter.lua, run here with --json.
--
-- The comparison speeds are not the ones the network was selected on (6.85 and 7.15), and the
-- training signal (decay from 8 deg at U* = 6.2, growth from 0.5 deg at U* = 7.3 into its LCO)
-- covers the amplitudes of the sweep, as the seed requires.
--
-- Tolerances: the issue's (and the seed's Fig. 13 level of agreement): LCO amplitudes of pitch
-- and plunge within 5%, frequencies within 2%, at every U* of the sweep. The open-loop free-run
-- load errors are guarded too, at about 1.5 times the values measured when the test was
-- written (training C_l 0.016, C_m 0.12; held-out C_l 0.10, C_m 0.17): the pitching moment is
-- the hard output (its swing on the decaying record is 0.008, spikes at moment stall), and the
-- closed loop, which is what the LCO needs, is far less sensitive to it than the open-loop
-- record.
local wg = require "wagner"

describe("RBF ROM of a section in stall flutter (Leishman-Beddoes full-order model)", function()
  local dir = os.tmpname()
  os.remove(dir)
  local net = dir .. "/net.json"
  local ok, j, out = pcall(require("testutil").run_script, "rom/stall_flutter.lua",
    string.format("--json --csv '%s' --save '%s'", dir, net))
  if not ok then out = j end

  it("runs and reports the seed's cost accounting", function()
    assert(ok, out)
    for _, k in ipairs { "train_seconds", "rom_sweep_seconds", "full_sweep_seconds", "max_amp_error" } do
      assert.is_number(j[k], k)
    end
    assert.equal(5, #j.rows)
  end)

  it("predicts the LCO amplitudes within 5% and frequencies within 2% of the full-order model", function()
    assert(ok, out)
    for _, r in ipairs(j.rows) do
      -- a real stall-flutter LCO (not a decayed or diverged run)
      assert.is_true(r.full_amp_alpha > math.rad(3) and r.full_amp_alpha < math.rad(8), "U* " .. r.vstar)
      assert.is_true(math.abs(r.rom_amp_alpha / r.full_amp_alpha - 1) <= 0.05, "pitch amplitude at U* " .. r.vstar)
      assert.is_true(math.abs(r.rom_amp_h / r.full_amp_h - 1) <= 0.05, "plunge amplitude at U* " .. r.vstar)
      assert.is_true(math.abs(r.rom_freq_ratio / r.full_freq_ratio - 1) <= 0.02, "frequency at U* " .. r.vstar)
    end
    assert.is_true(j.max_amp_error <= 0.05)
    -- the amplitude grows with U* in both (stall-limited flutter)
    for i = 2, #j.rows do
      assert.is_true(j.rows[i].full_amp_alpha > j.rows[i - 1].full_amp_alpha)
      assert.is_true(j.rows[i].rom_amp_alpha > j.rows[i - 1].rom_amp_alpha)
    end
  end)

  it("reproduces its training data and held-out responses in free run", function()
    assert(ok, out)
    assert.is_true(j.train_error_cl <= 0.025 and j.train_error_cm <= 0.18, out)
    assert.is_true(j.held_error_cl <= 0.15 and j.held_error_cm <= 0.25, out)
  end)

  it("writes the comparison as CSV and the network as a loadable file", function()
    assert(ok, out)
    local f = assert(io.open(dir .. "/stall_flutter_lco.csv"))
    local header = f:read("l")
    local n = 0
    for _ in f:lines() do n = n + 1 end
    f:close()
    assert.equal("vstar,full_amp_alpha,rom_amp_alpha,full_amp_h,rom_amp_h,full_freq_ratio,rom_freq_ratio", header)
    assert.equal(5, n)
    local back, meta = wg.rom.load(net)
    assert.equal("stall_flutter_section", meta.case)
    assert.equal(j.centres, back:info().centres)
    os.remove(net)
    os.remove(dir .. "/stall_flutter_lco.csv")
    os.remove(dir)
  end)
end)
