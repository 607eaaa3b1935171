-- Incremental numerical continuation (INC, Dimitriadis 2008 Sec. III) against shooting (Sec. II) on the
-- Lee airfoil with cubic pitch stiffness beta_alpha = 80, from the shooting LCO at
-- U*/U*_L = 1.2 to 1.6: the trend of Dimitriadis 2008 Figs. 9-10 (there for the GTA, m = 501 ... 10001:
-- "increasing values of m yield significantly improved LCO estimates").
--
-- INC's error has two parts: O(1/m) from the forward differences over the m points of the
-- orbit (Eq. 29), and O(Delta p) from stepping the linearisation (Eq. 27) without Newton
-- iterations. The step is taken small here (natural steps of 2.5e-4 U*_L, 1600 of them) so
-- that the first part shows alone; the run of the spec gave (pitch amplitude relative to
-- shooting's at 1.6 U*_L; period; |trivial multiplier - 1|):
--
--     m     amplitude error   order    period error   mu_err   stable
--   100      1.5621e-02        -       -1.0717e-01    0.619    undecided
--   200      8.1279e-03      0.943     -5.5995e-02    0.272    undecided
--   400      3.9988e-03      1.023     -2.8437e-02    0.127    true
--   800      2.0340e-03      0.975     -1.4273e-02    0.060    true
--
-- With the 20 times longer step 5e-3 U*_L (80 steps) the m = 800 error is 4.01e-3: the step's
-- own O(Delta p) part is then as large as the 1/m part. The shooting reference is stable at
-- 1.6 U*_L with mu_err below 1e-9; INC's trivial multiplier is ~50/m off (the Euler product
-- of Eqs. 33-34), so its stability is only decided for m >= 400 (mu_err_max 0.25).
local wg = require "wagner"

local sec = wg.model.section(wg.data.load("lee_airfoil"))
local sys = sec:system { U = 6.2851, elements = { wg.nl.cubic { dof = "alpha", k3 = 80, relative = true } } }

describe("INC against shooting on the Lee airfoil, beta_alpha = 80 (Dimitriadis 2008 Figs. 9-10)", function()
  local hopf = wg.cont.hopf(sys, { param = "U", near = 6.2851 })
  local UL = hopf.p
  local shoot = wg.cont.lco(sys, hopf, { pmax = 1.7 * UL, uz = { 1.2 * UL, 1.6 * UL }, progress = false })
  local s12, s16
  for _, sp in ipairs(shoot:special()) do
    if sp.label == "UZ" and math.abs(sp.p / UL - 1.2) < 1e-12 then s12 = sp end
    if sp.label == "UZ" and math.abs(sp.p / UL - 1.6) < 1e-12 then s16 = sp end
  end

  local function inc(m, ds)
    sys:set("U", s12.p)
    return wg.cont.inc(sys, { x0 = s12.x, T = s12.T }, { param = "U", m = m, natural = true, ds = ds * UL,
                                                        pmax = 1.6 * UL, max_steps = 100000, progress = false })
  end

  local ms, runs = { 100, 200, 400, 800 }, {}
  for i, m in ipairs(ms) do runs[i] = inc(m, 2.5e-4) end
  local function amp_err(b) return b:point(-1).amp.alpha / s16.amp.alpha - 1 end
  local function T_err(b) return b:point(-1).T / s16.T - 1 end

  it("starts from a converged shooting LCO at 1.2 U*_L and compares with one at 1.6", function()
    assert.is_truthy(s12 and s16)
    assert.is_true(s12.stable == true and s16.stable == true)
    assert.is_true(s12.mu_err < 1e-8 and s16.mu_err < 1e-8)
    -- INC's first point is the sampled shooting orbit: its amplitude misses the peak between
    -- samples by O(1/m^2) at most
    for i, b in ipairs(runs) do
      local p1 = b:point(1)
      assert.is_true(math.abs(p1.p - s12.p) < 1e-12)
      assert.is_true(math.abs(p1.amp.alpha / s12.amp.alpha - 1) < 10 / ms[i] ^ 2, ms[i])
    end
  end)

  it("lands on 1.6 U*_L with an amplitude error that falls as 1/m", function()
    local e, eT = {}, {}
    for i, b in ipairs(runs) do
      assert.equal("EP", b:point(-1).label)
      assert.is_true(math.abs(b:point(-1).p / UL - 1.6) < 1e-12)
      assert.equal(1601, #b)
      e[i], eT[i] = amp_err(b), T_err(b)
      assert.is_true(e[i] > 0, ms[i]) -- INC overestimates the amplitude and
      assert.is_true(eT[i] < 0, ms[i]) -- underestimates the period here
    end
    for i = 1, #ms - 1 do
      local order = math.log(e[i] / e[i + 1], 2)
      local orderT = math.log(eT[i] / eT[i + 1], 2)
      assert.is_true(order > 0.85 and order < 1.15, string.format("m = %d -> %d: order %.3f", ms[i], ms[i + 1], order))
      assert.is_true(orderT > 0.85 and orderT < 1.15, string.format("m = %d -> %d: period order %.3f", ms[i], ms[i + 1], orderT))
    end
    -- the values of the run quoted in the header
    assert.is_true(math.abs(e[1] / 1.5621e-2 - 1) < 0.01, e[1])
    assert.is_true(math.abs(e[4] / 2.0340e-3 - 1) < 0.01, e[4])
    assert.is_true(e[4] < 2.5e-3)
  end)

  it("adds the step's own O(dp) error with long steps", function()
    local b = inc(800, 5e-3)
    assert.equal(81, #b)
    local e_long, e_short = amp_err(b), amp_err(runs[4])
    assert.is_true(e_long > 1.5 * e_short, string.format("%.4e vs %.4e", e_long, e_short)) -- 4.01e-3 vs 2.03e-3
    assert.is_true(e_long < 5e-3)
  end)

  it("has approximate multipliers: the trivial one ~50/m off, stability decided from m = 400", function()
    for i, b in ipairs(runs) do
      local p = b:point(-1)
      assert.is_true(p.mu_err * ms[i] > 30 and p.mu_err * ms[i] < 80, string.format("m = %d: mu_err %.3g", ms[i], p.mu_err))
      if i > 1 then assert.is_true(p.mu_err < runs[i - 1]:point(-1).mu_err) end
      if ms[i] >= 400 then assert.equal(true, p.stable, ms[i]) end -- as shooting
    end
    assert.equal("undecided", runs[1]:point(-1).stable)
  end)
end)
