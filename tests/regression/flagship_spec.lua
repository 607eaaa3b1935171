-- The flagship analysis, scripts/cont/lee_airfoil.lua (the README's main-job command, run by
-- `bash bootstrap.sh quickstart`): its readable summary and its --json figures against seed
-- 000 Sec. V / Fig. 2 (supercritical Hopf at U*_L = 6.2851, folds at U*/U*_L = 2.35 and 1.85,
-- read from the text to two decimals: tolerance 0.01; tests/regression/lee_cont_spec.lua
-- cross-checks the same branch against brute-force integration).
local wg = require "wagner"


local function run(args) return require("testutil").run_script("cont/lee_airfoil.lua", args) end

describe("scripts/cont/lee_airfoil.lua", function()
  it("finds the Hopf point and both folds of Dimitriadis 2008 Fig. 2", function()
    local j, out = run("--json")
    assert.truthy(out:find("special point LP", 1, true))
    assert.is_true(math.abs(j.U_L - 6.2851) < 1e-4 * 6.2851)
    assert.is_true(math.abs(j.hopf_U / j.U_L - 1) < 1e-6)
    assert.equal(2, #j.folds)
    assert.is_true(math.abs(j.folds[1] - 2.35) < 0.01)
    assert.is_true(math.abs(j.folds[2] - 1.85) < 0.01)
    local types = {}
    for _, sp in ipairs(j.special) do types[#types + 1] = sp.type end
    assert.same({ "HB", "LP", "LP", "EP" }, types)
    assert.is_true(math.abs(j.max_ratio - 2.6) < 1e-9)
    for _, k in ipairs { "points", "steps", "newton_iterations", "rhs_evals", "seconds" } do
      assert.is_true(type(j[k]) == "number" and j[k] > 0, k)
    end
  end)

  it("writes the branch and the plot data with --csv", function()
    local dir = os.tmpname()
    os.remove(dir)
    run("--json --csv " .. dir .. " --umax 1.5")
    local f = assert(io.open(dir .. "/lee_branch_plot.csv"))
    assert.equal("U_over_UL,plunge,pitch_deg,freq_Utb,stable", f:read("l"))
    f:close()
    f = assert(io.open(dir .. "/lee_branch.csv"))
    assert.truthy(f:read("l"):find("# wagner.Branch/1", 1, true))
    assert.truthy(f:read("l"):find("amp_alpha", 1, true))
    f:close()
    os.execute("rm -rf '" .. dir .. "'")
  end)
end)
