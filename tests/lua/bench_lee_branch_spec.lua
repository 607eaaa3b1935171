-- scripts/bench/lee_branch.lua runs (quick mode) and prints its summary and JSON keys. Not a
-- timed test: the figures go to docs/performance.md.
local wg = require "wagner"


describe("scripts/bench/lee_branch.lua", function()
  it("prints a summary and a JSON object with the expected keys", function()
    local j, out = require("testutil").run_script("bench/lee_branch.lua", "--quick --json")
    assert.truthy(out:find("LCO branch from the Hopf point", 1, true))
    for _, k in ipairs { "seconds", "steps", "newton_iterations", "rhs_evals", "flows", "points", "amp_rel_err",
                         "seconds_old", "ratio", "newton_iterations_old", "seconds_floor", "ratio_floor",
                         "amp_rel_err_floor", "newton_iterations_floor", "seconds_fast", "ratio_fast",
                         "amp_rel_err_fast", "newton_iterations_fast" } do
      assert.is_true(type(j[k]) == "number" and j[k] >= 0, k)
    end
    assert.equal(2, #j.folds)
    -- the default settings are within the 1e-4 accuracy target of tight ones
    assert.is_true(j.amp_rel_err < 1e-4, j.amp_rel_err)
    -- the same accuracy as the old default settings (1.4e-5 on this branch) with the new step
    -- control, and with the state-scale floor
    assert.is_true(j.amp_rel_err < 1.5e-5, j.amp_rel_err)
    assert.is_true(j.amp_rel_err_floor < 1.5e-5, j.amp_rel_err_floor)
    -- and with the fastest settings found (Broyden between variational Jacobians, eps = 0.01)
    assert.is_true(j.amp_rel_err_fast < 1.5e-5, j.amp_rel_err_fast)
    assert.equal(9, j.uz_points_fast)
    -- the new step control takes fewer corrector iterations than the old one (a count, not a time)
    assert.is_true(j.newton_iterations < j.newton_iterations_old, j.newton_iterations)
    assert.equal(9, j.uz_points)
  end)
end)
