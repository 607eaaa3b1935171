-- The secondary bifurcation of the Lee airfoil with cubic pitch AND plunge stiffness,
-- beta_alpha = 80, beta_xi = 20 (Dimitriadis 2008, Sec. V, Figs. 3-4; Lee & Liu).
--
-- The seed: "one of the real parts [of the eigenvalues of the shooting Jacobian
-- [dF/dx0 dF/dT]] becomes zero at U*/U*_L = 1.78 ... the jump coincides with the secondary
-- Hopf bifurcation". What the Floquet multipliers say (docs/methods/continuation-findings.md):
-- at U/U_L = 1.7886 a single REAL multiplier passes through +1 (0.834 at 1.759, 1.296 at 1.847;
-- the other nontrivial ones are real and small, no complex pair reaches the unit circle) with
-- dp/ds != 0: the orbit is symmetric (x(t + T/2) = -x(t); the system is odd), so this is a
-- symmetry-breaking pitchfork (BP), not a Neimark-Sacker (secondary Hopf) point. It is
-- subcritical: the two mirror-image asymmetric branches leave backwards, unstable, fold at
-- 1.7875 and are stable up to a period doubling at 1.8220; the period-2 branch is stable up to
-- the next period doubling at 1.8596. The large-amplitude LCO that integration jumps to from a
-- small start is a symmetric orbit with three loops per period on a branch of its own (a fold
-- at 1.7568, stable above it), not one of the branches from the BP or the PD points.
--
-- Cross-checks: brute-force integration (DOP853, rtol 1e-10) on every stable branch.
local wg = require "wagner"

local UL = 6.2851
local sec = wg.model.section(wg.data.load("lee_airfoil"))
local sys = sec:system { U = UL, elements = { wg.nl.cubic { dof = "alpha", k3 = 80, relative = true },
                                              wg.nl.cubic { dof = "h", k3 = 20, relative = true } } }

local function integrate(ratio, x0, T)
  sys:set("U", ratio * UL)
  local tr = wg.ode.solve(sys, { x0 = x0, t = T or 4000, method = "dop853", rtol = 1e-10, atol = 1e-13,
                                 dt = 0.01, progress = false })
  return tr:lco { state = "alpha" }
end

local function find(b, label)
  local out = {}
  for _, sp in ipairs(b:special()) do if sp.label == label then out[#out + 1] = sp end end
  return out
end

local function mean_alpha(p) return 0.5 * (p.max.alpha + p.min.alpha) end

-- the extreme peaks of the last cycles of an integration (an orbit with several loops; tr:lco
-- keeps the peaks of its last npeaks = 4 cycles, at least one period of the orbit here)
local function extreme_peaks(r)
  local hi, lo = -math.huge, math.huge
  for i = 1, #r.peaks do hi = math.max(hi, r.peaks[i]) end
  for i = 1, #r.troughs do lo = math.min(lo, r.troughs[i]) end
  return hi, lo
end

describe("Lee airfoil, beta_alpha = 80, beta_xi = 20: the secondary bifurcation (Dimitriadis 2008 Figs. 3-4)", function()
  local hopf = wg.cont.hopf(sys, { param = "U", near = UL })
  local b = wg.cont.lco(sys, hopf, { pmax = 2.2 * UL, dsmax = 0.1, uz = { 1.7 * UL }, progress = false })
  local bp = find(b, "BP")

  it("has a branch point, not a secondary Hopf point, near U/U_L = 1.78", function()
    assert.is_true(math.abs(hopf.p / UL - 1) < 1e-5)
    assert.equal(1, #bp)
    assert.equal(0, #find(b, "NS"))
    assert.equal(0, #find(b, "LP"))
    local r = bp[1].p / UL
    assert.is_true(math.abs(r - 1.78) < 0.01, r) -- the seed's 1.78
    -- the earlier location (the last corrector trial before the branch point, multiplier 0.998,
    -- 3.4e-4 low) within its accuracy
    assert.is_true(math.abs(r - 1.7883) < 0.001, r)
    -- the branch point itself (Newton on the minimally augmented system, engine/cont/shoot.c):
    -- the critical multiplier is +1 together with the trivial one. Both are 1 to ~6e-11 here
    -- (the monodromy integrated at rtol 1e-10; the trivial multiplier's error at the regular
    -- points is 2e-11 .. 3e-10); 1e-6 keeps a margin of 1e4 for other platforms and still fails
    -- the trial the location used to stop at (1.8e-3). The multiplier moves by d mu / d(U/U_L)
    -- ~ 5.3 (0.834 at 1.759, 1.296 at 1.847), so 1e-6 in mu is ~2e-7 in U/U_L: the ratio is
    -- pinned to 2e-6 (the value 1.7886021 of this build to within 10 times that).
    do
      local near1 = {}
      for _, m in ipairs(bp[1].multipliers) do
        local re = wg.is_complex(m) and m.re or m
        local im = wg.is_complex(m) and m.im or 0
        near1[#near1 + 1] = math.sqrt((re - 1) ^ 2 + im ^ 2)
      end
      table.sort(near1)
      assert.is_true(near1[2] < 1e-6, string.format("%g %g", near1[1], near1[2]))
      assert.is_true(near1[3] > 0.5) -- and no third one near 1
      assert.is_true(math.abs(r - 1.7886021) < 2e-6, r)
    end
    -- the multipliers on either side: one real multiplier crosses +1, the rest stay real and
    -- small (no complex pair near the unit circle)
    local k = bp[1].index
    local before, after = b:point(k - 1), b:point(k + 1)
    assert.is_true(before.stable == true and after.stable == false)
    local function crit(p)
      local c, others = nil, 0
      for i, m in ipairs(p.multipliers) do
        local re = wg.is_complex(m) and m.re or m
        local im = wg.is_complex(m) and m.im or 0
        if i > 2 then others = math.max(others, math.sqrt(re * re + im * im)) end
        if math.abs(im) < 1e-9 and math.abs(re - 1) > 1e-6 and (c == nil or math.abs(re - 1) < math.abs(c - 1)) then c = re end
      end
      return c, others
    end
    local cb, ob = crit(before)
    local ca, oa = crit(after)
    assert.is_true(cb < 1 and ca > 1, string.format("%g %g", cb, ca))
    assert.is_true(ob < 0.25 and oa < 0.25)
    -- the orbit at the branch point is symmetric: max = -min in every state
    assert.is_true(math.abs(mean_alpha(bp[1])) < 1e-6 * bp[1].amp.alpha)
    assert.is_true(math.abs(bp[1].max.h + bp[1].min.h) < 1e-6 * bp[1].amp.h)
    -- below it the symmetric LCO is what integration finds
    local u = find(b, "UZ")[1]
    local r2 = integrate(1.7, { alpha = 0.01 })
    assert.equal("lco", r2.kind, r2.reason)
    assert.is_true(math.abs(u.amp.alpha / r2.amp.alpha - 1) < 1e-4)
    assert.is_true(math.abs(u.amp.h / r2.amp.h - 1) < 1e-4)
    assert.is_true(math.abs(u.T / r2.period - 1) < 1e-6)
  end)

  local asym = {}
  for i, dir in ipairs { 1, -1 } do
    asym[i] = wg.cont.switch(sys, b, bp[1].index, { pmin = 1.5 * UL, pmax = 2.2 * UL, ds = 0.01, dsmax = 0.05,
                                                    dir = dir, uz = { 1.80 * UL }, progress = false })
  end

  it("emits two mirror-image asymmetric branches: subcritical, a fold at 1.7875, a period doubling at 1.8220", function()
    for i = 1, 2 do
      local c = asym[i]
      assert.equal("BP", c:point(1).label)
      local lp, pd = find(c, "LP"), find(c, "PD")
      assert.equal(1, #lp)
      assert.equal(1, #pd)
      assert.is_true(lp[1].p < bp[1].p) -- subcritical: the new branch leaves backwards
      assert.is_true(math.abs(lp[1].p / UL - 1.7875) < 3e-4, lp[1].p / UL)
      assert.is_true(math.abs(pd[1].p / UL - 1.8220) < 3e-4, pd[1].p / UL)
      assert.is_true(c:point(2).stable == false) -- between the BP and the fold
      assert.is_true(find(c, "UZ")[1].stable == true) -- between the fold and the PD
    end
    -- mirror images: the same amplitudes and periods, opposite means
    local p1, p2 = find(asym[1], "PD")[1], find(asym[2], "PD")[1]
    assert.is_true(math.abs(p1.p - p2.p) < 1e-6 * p1.p)
    assert.is_true(math.abs(p1.amp.alpha - p2.amp.alpha) < 1e-6 * p1.amp.alpha)
    assert.is_true(mean_alpha(p1) * mean_alpha(p2) < 0)
    assert.is_true(math.abs(mean_alpha(p1) + mean_alpha(p2)) < 1e-4 * math.abs(mean_alpha(p1)))
  end)

  it("agrees with integration on the stable asymmetric LCO", function()
    -- started on the symmetric orbit at the branch point, integration at 1.80 leaves it for
    -- the asymmetric LCO
    local u = find(asym[1], "UZ")[1]
    local x = bp[1].x
    local x0 = {}
    for i = 1, #x do x0[i] = x(i, 1) end
    local r = integrate(1.80, x0)
    assert.equal("lco", r.kind, r.reason)
    assert.is_true(math.abs(u.amp.alpha / r.amp.alpha - 1) < 1e-4, u.amp.alpha / r.amp.alpha)
    assert.is_true(math.abs(u.amp.h / r.amp.h - 1) < 1e-4)
    assert.is_true(math.abs(u.T / r.period - 1) < 1e-6)
    -- its mean pitch, on one side or the other
    assert.is_true(math.abs(math.abs(r.mean.alpha) / math.abs(mean_alpha(u)) - 1) < 0.1)
  end)

  it("doubles the period at 1.8220, and again at 1.8596", function()
    local pd = find(asym[1], "PD")[1]
    local d = wg.cont.switch(sys, asym[1], pd.index, { pmin = 1.5 * UL, pmax = 2.2 * UL, ds = 0.01, dsmax = 0.05,
                                                      uz = { 1.84 * UL }, progress = false })
    assert.equal("PD", d:point(1).label)
    assert.is_true(math.abs(d:point(1).T / pd.T - 2) < 1e-12)
    local pd2 = find(d, "PD")
    table.remove(pd2, 1) -- the start
    assert.equal(1, #pd2)
    assert.is_true(math.abs(pd2[1].p / UL - 1.8596) < 3e-4, pd2[1].p / UL)
    local u = find(d, "UZ")[1]
    assert.is_true(u.stable == true)
    -- integration from the asymmetric orbit at the first PD point settles on the period-2 orbit:
    -- two alternating peaks per period (tr:lco reports it as unsettled, with alternating peaks)
    local x = pd.x
    local x0 = {}
    for i = 1, #x do x0[i] = x(i, 1) end
    local r = integrate(1.84, x0)
    local hi, lo = extreme_peaks(r)
    assert.is_true(math.abs(hi / u.max.alpha - 1) < 1e-4, hi / u.max.alpha)
    assert.is_true(math.abs(lo / u.min.alpha - 1) < 1e-4, lo / u.min.alpha)
    assert.is_true(math.abs(2 * r.period / u.T - 1) < 1e-4, 2 * r.period / u.T)
  end)

  it("jumps from a small start to a large symmetric three-loop LCO on a branch of its own", function()
    -- integration at 1.9 from alpha = 0.01: the three-loop orbit
    sys:set("U", 1.9 * UL)
    local tr = wg.ode.solve(sys, { x0 = { alpha = 0.01 }, t = 4000, method = "dop853", rtol = 1e-10, atol = 1e-13,
                                   dt = 0.01, progress = false })
    local r = tr:lco { state = "alpha" }
    local _, xe = tr:at(#tr)
    local c = wg.cont.lco(sys, { x0 = xe, T = 3 * r.period }, { param = "U", dir = -1, pmin = 1.5 * UL, pmax = 2.2 * UL,
                                                              dsmax = 0.05, uz = { 1.8 * UL }, progress = false })
    local lp = find(c, "LP")
    assert.equal(1, #lp)
    assert.is_true(math.abs(lp[1].p / UL - 1.7568) < 3e-4, lp[1].p / UL)
    -- the fold lies below the branch point: between 1.7568 and 1.7886 the small symmetric and
    -- the three-loop LCO are both stable; past the BP a small start ends on the three-loop one
    assert.is_true(lp[1].p < bp[1].p)
    local u = find(c, "UZ")[1] -- 1.8 on the stable sheet (the first one met coming down)
    assert.is_true(u.stable == true)
    assert.is_true(math.abs(mean_alpha(u)) < 1e-6 * u.amp.alpha) -- symmetric
    assert.is_true(u.amp.alpha > 1.25 * find(asym[1], "UZ")[1].amp.alpha)
    local r2 = integrate(1.8, { alpha = 0.01 })
    local hi, lo = extreme_peaks(r2)
    assert.is_true(math.abs(hi / u.max.alpha - 1) < 1e-4, hi / u.max.alpha)
    assert.is_true(math.abs(lo / u.min.alpha - 1) < 1e-4, lo / u.min.alpha)
    assert.is_true(math.abs(3 * r2.period / u.T - 1) < 1e-4, 3 * r2.period / u.T)
    -- not on the branches from the BP or the PD points: its period is about three times the
    -- symmetric one's, and no switch above produced it (the asymmetric and period-2 branches
    -- run to U/U_L = 2.2 without meeting it)
    assert.is_true(u.T > 2.5 * bp[1].T)
    assert.equal("EP", asym[1]:point(-1).label)
    assert.is_true(math.abs(asym[1]:point(-1).p / UL - 2.2) < 1e-9)
  end)
end)
