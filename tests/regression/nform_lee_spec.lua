-- scripts/nform/lee.lua: the Hopf normal form of the Lee et al. airfoil (Dimitriadis
-- 2008 Sec. V; beta_alpha = 80, Wagner aerodynamics) against its shooting branch. Independent
-- values: the published U*_L = 6.2851 (linear flutter, Dimitriadis 2008 / Lee et al. 1999; the Hopf
-- point of the nonlinear system is the same point, the spring being cubic), the published
-- folds of the LCO branch at U*/U*_L = 2.35 and 1.85 (Dimitriadis 2008, from continuation; 0.01 as in
-- lee_cont_spec.lua), the supercritical onset (Dimitriadis 2008: stable LCOs grow from U*_L), and the
-- shooting amplitudes the script computes beside the normal form's (nform_spec.lua checks the
-- same comparison in process, with the tolerances explained there).
local wg = require "wagner"

describe("scripts/nform/lee.lua", function()
  it("prints the normal form and, with --json, its headline figures; --csv writes the comparison", function()
    local dir = os.tmpname()
    os.remove(dir)
    local j, out = require("testutil").run_script("nform/lee.lua", "--json --csv '" .. dir .. "'")
    assert.truthy(out:find("NormalForm: supercritical", 1, true))
    assert.is_true(math.abs(j.U_f - 6.2851) <= 1e-4 * 6.2851, j.U_f)
    assert.is_true(j.omega_f > 0.528 and j.omega_f < 0.5285, j.omega_f)
    assert.equal("supercritical", j.kind)
    assert.is_true(j.Ne_real < 0 and type(j.Ne_imag) == "number")
    assert.is_true(math.abs(j.l1 - j.Ne_real / j.omega_f) < 1e-12)
    -- the leading order within 1 % of shooting up to 1.02 U*_L (0.80 % measured)
    assert.is_true(j.max_rel_err_2pct < 0.01, j.max_rel_err_2pct)
    -- the branch: supercritical onset, then the published folds
    assert.equal(2, #j.folds)
    assert.is_true(math.abs(j.folds[1] - 2.35) < 0.01 and math.abs(j.folds[2] - 1.85) < 0.01)
    local f = assert(io.open(dir .. "/lee_nform_lco.csv"))
    assert.equal("U,U_over_UL,alpha_nf,alpha_nf5,alpha_shoot,h_nf,h_nf5,h_shoot,T_nf,T_nf5,T_shoot,stable", f:read("l"))
    local n = 0
    for l in f:lines() do
      n = n + 1
      local v = {}
      for x in l:gmatch("[^,]+") do v[#v + 1] = tonumber(x) or x end
      local eps = v[2] - 1
      assert.is_true(eps > 0 and v[12] == "true", l) -- stable cycles above U*_L
      -- leading order: |error| < 0.45 eps (0.40 eps measured); fifth order: < 120 eps^2
      assert.is_true(math.abs(v[3] / v[5] - 1) < 0.45 * eps and math.abs(v[6] / v[8] - 1) < 0.45 * eps, l)
      assert.is_true(math.abs(v[4] / v[5] - 1) < 120 * eps ^ 2 and math.abs(v[7] / v[8] - 1) < 120 * eps ^ 2, l)
    end
    f:close()
    os.execute("rm -rf '" .. dir .. "'")
    assert.equal(7, n)
  end)
end)
