-- The flagship case by continuation: the Lee et al. airfoil with cubic pitch stiffness
-- beta_alpha = 80 (Dimitriadis 2008, Sec. V, Fig. 2).
--
-- Published (Dimitriadis 2008): a supercritical Hopf bifurcation at U*_L = 6.29 (6.2851, Lee et al.
-- 1999); the LCO branch reaches U*/U*_L = 2.35, where it folds and becomes unstable, folds
-- back at 1.85 and is stable again; two stable LCOs coexist between 1.85 and 2.35. The fold
-- positions are read from the seed's text to two decimals: tolerance 0.01.
--
-- Cross-checks against brute-force integration (an independent method, the integrators of
-- tests/regression/lee_lco_spec.lua): at U*/U*_L = 1.6 and on both stable LCOs at 2.2 the
-- continuation's amplitudes and periods equal those of integrations run to convergence from
-- a small and a large start; the unstable middle LCO at 2.2 is reached by no integration.
local wg = require "wagner"

local UL_pub = 6.2851
local sec = wg.model.section(wg.data.load("lee_airfoil"))
local sys = sec:system { U = UL_pub, elements = { wg.nl.cubic { dof = "alpha", k3 = 80, relative = true } } }

local function integrate(ratio, alpha0, T)
  sys:set("U", ratio * UL_pub)
  local tr = wg.ode.solve(sys, { x0 = { alpha = alpha0 }, t = T, method = "dop853", rtol = 1e-10,
                                 atol = 1e-13, dt = 0.01, progress = false })
  return tr:lco { state = "alpha" }
end

describe("Lee airfoil, beta_alpha = 80, by continuation (Dimitriadis 2008 Fig. 2)", function()
  local hopf = wg.cont.hopf(sys, { param = "U", near = UL_pub })
  local b = wg.cont.lco(sys, hopf, { pmax = 2.6 * UL_pub, uz = { 1.6 * UL_pub, 2.2 * UL_pub }, progress = false })
  local special = b:special()
  local function find(label)
    local out = {}
    for _, sp in ipairs(special) do if sp.label == label then out[#out + 1] = sp end end
    return out
  end

  it("starts at a supercritical Hopf point at U*_L", function()
    assert.is_true(math.abs(hopf.p / UL_pub - 1) < 1e-5)
    assert.is_true(hopf.l1 < 0) -- supercritical
    assert.equal("HB", b:point(1).label)
    -- the first LCOs are stable and small
    assert.is_true(b:point(3).stable == true)
    assert.is_true(b:point(3).amp.alpha < 1e-3)
  end)

  it("folds at U*/U*_L = 2.35 and 1.85 with the stability changes between them", function()
    local lp = find("LP")
    assert.equal(2, #lp)
    assert.is_true(math.abs(lp[1].p / UL_pub - 2.35) < 0.01, lp[1].p / UL_pub)
    assert.is_true(math.abs(lp[2].p / UL_pub - 1.85) < 0.01, lp[2].p / UL_pub)
    -- stable up to the first fold, unstable between the folds, stable after the second
    local seg = 1
    for _, p in ipairs(b:points()) do
      if p.label == "LP" then seg = seg + 1
      elseif p.label == "" then
        assert.equal(seg ~= 2, p.stable, string.format("point %d at %.4f", p.index, p.p / UL_pub))
      end
    end
    assert.equal("EP", b:point(-1).label)
    assert.is_true(math.abs(b:point(-1).p / UL_pub - 2.6) < 1e-9)
    -- every point's trivial multiplier is close to 1 (the multipliers can be trusted)
    for _, p in ipairs(b:points()) do
      if p.label ~= "HB" then assert.is_true(p.mu_err < 1e-4, p.mu_err) end
    end
  end)

  it("agrees with brute-force integration on the stable LCOs", function()
    local uz = find("UZ")
    assert.equal(4, #uz) -- 1.6 once, 2.2 on all three sheets
    -- amplitudes to 1e-4 (the accuracy target of the flagship analysis), periods to 1e-6
    local function same(c, r, what)
      assert.is_true(math.abs(c.amp.alpha / r.amp.alpha - 1) < 1e-4, what .. " pitch")
      assert.is_true(math.abs(c.amp.h / r.amp.h - 1) < 1e-4, what .. " plunge")
      assert.is_true(math.abs(c.T / r.period - 1) < 1e-6, what .. " period")
    end
    same(uz[1], integrate(1.6, 0.1, 2000), "U/U_L = 1.6")
    assert.is_true(uz[2].stable and not uz[3].stable and uz[4].stable)
    same(uz[2], integrate(2.2, 0.5, 4000), "U/U_L = 2.2, lower LCO")
    same(uz[4], integrate(2.2, 0.01, 4000), "U/U_L = 2.2, upper LCO")
    -- the unstable one lies between them
    assert.is_true(uz[3].amp.alpha > uz[2].amp.alpha and uz[3].amp.alpha < uz[4].amp.alpha)
  end)

  it("finds the same folds with multiple shooting (4 segments)", function()
    local b4 = wg.cont.lco(sys, hopf, { pmax = 2.6 * UL_pub, segments = 4, progress = false })
    local lp, lp4 = find("LP"), {}
    for _, sp in ipairs(b4:special()) do if sp.label == "LP" then lp4[#lp4 + 1] = sp end end
    assert.equal(2, #lp4)
    for i = 1, 2 do
      assert.is_true(math.abs(lp4[i].p - lp[i].p) / UL_pub < 1e-6, lp4[i].p / UL_pub)
      assert.is_true(math.abs(lp4[i].T / lp[i].T - 1) < 1e-6, lp4[i].T)
    end
    assert.equal("EP", b4:point(-1).label)
  end)

  it("saves, loads and resumes the branch", function()
    local path = os.tmpname()
    b:save(path)
    local c = wg.cont.load(path)
    os.remove(path)
    assert.equal(#b, #c)
    assert.equal(b:point(-1).p, c:point(-1).p)
    assert.equal(b:point(-1).amp.alpha, c:point(-1).amp.alpha)
    assert.same(b:column("label"), c:column("label"))
    -- resume up to 2.8 from the saved end point
    local d = wg.cont.lco(sys, c, { pmax = 2.8 * UL_pub, progress = false })
    assert.is_true(math.abs(d:point(-1).p / UL_pub - 2.8) < 1e-9)
    assert.is_true(d:point(1).stable == true)
    assert.truthy(b:csv():find("amp_alpha", 1, true))
    -- the CSV form loads back too, with the same numbers
    local cpath = os.tmpname()
    b:csv(cpath)
    local e = wg.cont.load(cpath)
    os.remove(cpath)
    assert.equal(#b, #e)
    for k = 1, #b, 7 do
      local p, q = b:point(k), e:point(k)
      assert.equal(p.p, q.p)
      assert.equal(p.T, q.T)
      assert.equal(p.amp.alpha, q.amp.alpha)
      assert.equal(p.label, q.label)
      assert.equal(p.stable, q.stable)
      assert.equal(p.x(2), q.x(2))
    end
  end)
end)
