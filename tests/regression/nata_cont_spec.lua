-- NATA (Abdelkefi & Ghommem 2013) with a nonlinear pitch spring, by continuation,
-- every continuation result cross-checked against brute-force integration (wagner.ode.solve +
-- Trajectory:lco, DOP853 at rtol 1e-10) run to convergence from small and large starts.
--
-- The issue asked for "the NATA model with a cubic pitch spring: a supercritical branch". For
-- the seed's data (models/nata.lua: k_alpha0 = 6.833 N m/rad and the identified cubic term
-- k_alpha2 = 667.685 N m/rad^3, no stall term) there is none. What the data give, and what is
-- asserted here:
--
--  * the Hopf point is at the published 9.12 m/s and is SUBCRITICAL (l1 > 0). Why: NATA's plunge
--    frequency lies above its pitch frequency, so the flutter speed U_F(k_alpha) falls as the
--    pitch stiffness rises (dU_F/dk_alpha = -0.81 (m/s)/(N m/rad) at k_alpha0); a hardening
--    pitch spring raises the effective stiffness with the amplitude (to first harmonic,
--    k_eff = k_alpha0 + (3/4) k_alpha2 A^2), so the cycles born at the Hopf point live BELOW
--    9.12 m/s and are unstable;
--  * the branch goes backwards to a fold at 6.294 m/s (pitch amplitude 0.102 rad), where it turns
--    and comes back stable: U_F(k) has a minimum, 6.289 m/s at k = 11.96 N m/rad (harmonic
--    balance puts the fold there), and above it U_F rises steeply. The stable upper sheet
--    passes 9.12 m/s at about 0.134 rad (7.7 deg) and saturates near 0.147 rad;
--  * so: below 6.29 m/s everything decays; between 6.29 and 9.12 m/s the equilibrium and the
--    large LCO are both stable (hysteresis), separated by the unstable LCO; above 9.12 m/s every
--    start ends on the large LCO (the jump of a subcritical flutter onset);
--  * the full identified polynomial k_alpha(alpha) = 6.833 + 9.967 alpha + 667.685 alpha^2 +
--    26.569 alpha^3 - 5087.931 alpha^4 gives the same picture (l1 = +0.269, fold 6.294 m/s);
--  * the stall term L = rho U^2 b c_la (a_eff - c_s a_eff^3) (c_s missing from the seed) lowers
--    l1 linearly: l1 = 4.11e-4 k_alpha2 - 1.91e-3 c_s. With k_alpha2 = 667.685 it takes
--    c_s > 143.7 (lift peaking at a_eff = 2.8 deg) to make the onset supercritical. The seed's
--    supercritical cases (Tables 2 and 4) are k_alpha2 = 10, 15 and 30 N m and its subcritical
--    case (Table 5) 50.4 N m, with the stall term; that classification holds here for c_s
--    between 6.46 and 10.85 (lift peaking at 10 to 13 deg). With c_s = 8 the k_alpha2 = 10 onset
--    is supercritical (a stable branch forward of 9.12 m/s, checked by integration) and the
--    50.4 one subcritical: the supercritical branch the issue expects exists for the seed's
--    small k_alpha2 cases with stall, not for the identified spring.
--
-- The numbers quoted are those of this spec's runs (docs/methods/continuation.md, "NATA").
local wg = require "wagner"

local data = wg.data.load("nata")
local rho = data.rho
local k3 = data.nonlinear.k_alpha2 -- 667.685
local model = wg.model.nata(data.params)

local function system(elements) return model:system { U = 9, rho = rho, elements = elements } end
local function cubic(k) return wg.nl.poly { dof = "alpha", k = { 0, 0, k } } end
local function stall(cs) return wg.nl.nata_stall { params = data.params, c_s = cs } end

local function integrate(sys, U, x0, T)
  sys:set("U", U)
  local tr = wg.ode.solve(sys, { x0 = x0, t = T, method = "dop853", rtol = 1e-10, atol = 1e-13,
                                 dt = 0.004, progress = false })
  return tr:lco { state = "alpha" }
end

-- the continuation's LCO c against the integration's r: amplitudes to 1e-4, period to 1e-6
local function same(c, r, what)
  assert.equal("lco", r.kind, what .. ": " .. tostring(r.reason))
  assert.is_true(math.abs(c.amp.alpha / r.amp.alpha - 1) < 1e-4, what .. " pitch")
  assert.is_true(math.abs(c.amp.h / r.amp.h - 1) < 1e-4, what .. " plunge")
  assert.is_true(math.abs(c.T / r.period - 1) < 1e-6, what .. " period")
end

local function labelled(b, label, U)
  local out = {}
  for _, sp in ipairs(b:special()) do
    if sp.label == label and (U == nil or math.abs(sp.p - U) < 1e-9) then out[#out + 1] = sp end
  end
  return out
end

local function state(pt)
  local x = {}
  for i = 1, 4 do x[i] = pt.x(i) end
  return x
end

-- the linear flutter speed for a pitch stiffness k (bisection on the eigenvalues of A(U));
-- math.huge when there is none below 40 m/s
local function flutter_speed(k)
  local p = {}
  for key, v in pairs(data.params) do p[key] = v end
  p.k_alpha = k
  local m = wg.model.nata(p)
  local function maxre(U)
    local w, r = m:A(U, rho):eig(), -math.huge
    for i = 1, w:nrows() do
      local z = w(i)
      r = math.max(r, type(z) == "number" and z or z.re)
    end
    return r
  end
  local U = 3
  while U < 40 and maxre(U) < 0 do U = U + 0.05 end
  if U >= 40 then return math.huge end
  local lo, hi = U - 0.05, U
  while hi - lo > 1e-9 do
    local mid = 0.5 * (lo + hi)
    if maxre(mid) > 0 then hi = mid else lo = mid end
  end
  return 0.5 * (lo + hi)
end

describe("NATA with the cubic pitch spring k_alpha2 = 667.685 (Abdelkefi & Ghommem 2013)", function()
  local sys = system { cubic(k3) }
  local hopf = wg.cont.hopf(sys, { param = "U", near = 9 })
  local b = wg.cont.lco(sys, hopf, { pmin = 5, pmax = 12, uz = { 6.35, 8.5, 9.5, 11 }, progress = false })
  local lp = labelled(b, "LP")

  it("has its Hopf point at the published 9.12 m/s, subcritical", function()
    assert.is_true(math.abs(hopf.p - data.published.flutter_speed) <= 0.005, hopf.p)
    assert.is_true(math.abs(hopf.p - flutter_speed(data.params.k_alpha)) < 1e-6)
    assert.is_true(hopf.l1 > 0, hopf.l1) -- +0.2745
    -- why: the flutter speed falls as the pitch stiffness rises (harmonic balance: the cycles
    -- then live below U_F)
    local k0 = data.params.k_alpha
    local dUdk = (flutter_speed(1.001 * k0) - flutter_speed(0.999 * k0)) / (0.002 * k0)
    assert.is_true(dUdk < -0.5 and dUdk > -1.2, dUdk) -- -0.81
    -- the equilibrium branch meets this one Hopf point between 5 and 12 m/s
    sys:set("U", 5)
    local eq = wg.cont.equilibria(sys, { param = "U", x0 = { 0, 0, 0, 0 }, pmin = 5, pmax = 12, ds = 0.2, progress = false })
    local hb = labelled(eq, "HB")
    assert.equal(1, #hb)
    assert.is_true(math.abs(hb[1].p - hopf.p) < 1e-8)
    assert.is_true(eq:point(2).stable == true and eq:point(-1).stable == false)
  end)

  it("leaves the Hopf point backwards, unstable, folds at 6.294 m/s and comes back stable", function()
    assert.equal("HB", b:point(1).label)
    assert.is_true(b:point(2).p < hopf.p and b:point(2).stable == false)
    assert.equal(1, #lp)
    assert.is_true(math.abs(lp[1].p - 6.294) < 1e-3, lp[1].p)        -- 6.29402
    assert.is_true(math.abs(lp[1].amp.alpha - 0.102) < 1e-3, lp[1].amp.alpha) -- 0.10197 rad
    -- unstable before the fold, stable after it; no other bifurcation on the way
    local seg = 1
    for _, p in ipairs(b:points()) do
      if p.label == "LP" then seg = 2
      elseif p.label == "" or p.label == "UZ" then
        assert.equal(seg == 2, p.stable, string.format("point %d at %.4f m/s", p.index, p.p))
      end
      assert.is_true(p.label == "" or p.label == "HB" or p.label == "LP" or p.label == "UZ" or p.label == "EP", p.label)
    end
    assert.equal("EP", b:point(-1).label)
    assert.is_true(math.abs(b:point(-1).p - 12) < 1e-9)
    -- the stable sheet crosses the Hopf speed at large amplitude: the jump is to ~0.13 rad
    local up = labelled(b, "UZ", 9.5)
    assert.equal(1, #up)
    assert.is_true(up[1].stable == true and up[1].amp.alpha > 0.13 and up[1].amp.alpha < 0.14)
    for _, p in ipairs(b:points()) do
      if p.label ~= "HB" then assert.is_true(p.mu_err < 1e-4, p.mu_err) end
    end
  end)

  it("puts the fold where harmonic balance does: the minimum of U_F(k_eff)", function()
    -- golden section on U_F(k) over [10, 14]: 6.2894 m/s at k = 11.96, A = 0.1012 rad
    local a, c, g = 10, 14, (math.sqrt(5) - 1) / 2
    for _ = 1, 40 do
      local x1, x2 = c - g * (c - a), a + g * (c - a)
      if flutter_speed(x1) < flutter_speed(x2) then c = x2 else a = x1 end
    end
    local kmin = 0.5 * (a + c)
    local Umin = flutter_speed(kmin)
    local A = math.sqrt((kmin - data.params.k_alpha) / (0.75 * k3))
    -- first-harmonic estimates: the fold speed to 0.2 %, its amplitude to 2 %
    assert.is_true(math.abs(lp[1].p / Umin - 1) < 2e-3, Umin)
    assert.is_true(math.abs(lp[1].amp.alpha / A - 1) < 2e-2, A)
    -- and no flutter at all for k_eff >= 18 N m/rad: the stable sheet saturates below
    -- sqrt((18 - 6.833) / (0.75 k3)) = 0.149 rad
    assert.equal(math.huge, flutter_speed(18))
    for _, p in ipairs(b:points()) do assert.is_true(p.amp.alpha < 0.149, p.amp.alpha) end
  end)

  it("agrees with integration: decay below the fold, bistability up to 9.12 m/s, the jump above", function()
    -- below the fold: even the fold's own orbit decays
    local r = integrate(sys, 6.25, state(lp[1]), 200)
    assert.equal("decayed", r.kind, r.reason)
    -- just above the fold a large start finds the stable LCO
    same(labelled(b, "UZ", 6.35)[2], integrate(sys, 6.35, { alpha = 0.2 }, 200), "6.35 m/s, stable LCO")
    -- bistable at 8.5 m/s: a small start decays, a large one lands on the stable LCO
    local uz = labelled(b, "UZ", 8.5)
    assert.equal(2, #uz)
    assert.is_true(uz[1].stable == false and uz[2].stable == true)
    assert.equal("decayed", integrate(sys, 8.5, { alpha = 0.01 }, 100).kind)
    same(uz[2], integrate(sys, 8.5, { alpha = 0.2 }, 100), "8.5 m/s, stable LCO")
    -- the unstable LCO separates them: 1 % inside it decays, 1 % outside goes to the large one
    local x = state(uz[1])
    local inner, outer = {}, {}
    for i = 1, 4 do inner[i], outer[i] = 0.99 * x[i], 1.01 * x[i] end
    assert.equal("decayed", integrate(sys, 8.5, inner, 100).kind)
    same(uz[2], integrate(sys, 8.5, outer, 100), "8.5 m/s from outside the unstable LCO")
    -- above the Hopf point there is no small LCO: a small start jumps to the large one
    local r95 = integrate(sys, 9.5, { alpha = 0.01 }, 100)
    same(labelled(b, "UZ", 9.5)[1], r95, "9.5 m/s from a small start")
    same(labelled(b, "UZ", 9.5)[1], integrate(sys, 9.5, { alpha = 0.2 }, 100), "9.5 m/s from a large start")
    same(labelled(b, "UZ", 11)[1], integrate(sys, 11, { alpha = 0.01 }, 100), "11 m/s from a small start")
  end)
end)

describe("NATA with the full identified pitch polynomial (Strganac et al.)", function()
  local kp = data.nonlinear.k_alpha_poly
  local sys = system { wg.nl.poly { dof = "alpha", k = kp, k_lin = kp[1] } }
  local hopf = wg.cont.hopf(sys, { param = "U", near = 9 })
  local b = wg.cont.lco(sys, hopf, { pmin = 5, pmax = 12, uz = { 8.5, 9.5 }, progress = false })

  it("is subcritical with the same fold and the same jump", function()
    assert.is_true(math.abs(hopf.p - data.published.flutter_speed) <= 0.005, hopf.p)
    assert.is_true(hopf.l1 > 0, hopf.l1) -- +0.269 (the quadratic term takes 0.005 off the cubic's)
    local lp = labelled(b, "LP")
    assert.equal(1, #lp)
    assert.is_true(math.abs(lp[1].p - 6.294) < 1e-3, lp[1].p) -- 6.29409
    assert.is_true(b:point(2).stable == false and b:point(-1).stable == true)
    local uz = labelled(b, "UZ", 8.5)
    assert.equal(2, #uz)
    assert.equal("decayed", integrate(sys, 8.5, { alpha = 0.01 }, 100).kind)
    same(uz[2], integrate(sys, 8.5, { alpha = 0.2 }, 100), "8.5 m/s, stable LCO")
    same(labelled(b, "UZ", 9.5)[1], integrate(sys, 9.5, { alpha = 0.01 }, 100), "9.5 m/s from a small start")
    -- the even terms make the cycle lopsided
    local p = labelled(b, "UZ", 9.5)[1]
    assert.is_true(math.abs(p.max.alpha + p.min.alpha) > 1e-3)
  end)
end)

describe("NATA: the sign of the stall term (c_s is missing from the seed)", function()
  local function l1(k, cs)
    local el = {}
    if k ~= 0 then el[#el + 1] = cubic(k) end
    if cs ~= 0 then el[#el + 1] = stall(cs) end
    return wg.cont.hopf(system(el), { param = "U", near = 9 }).l1
  end
  local lk, ls = l1(1, 0), l1(0, 1) -- per N m/rad^3 of k_alpha2, per unit c_s

  it("lowers l1 linearly: stall (c_s > 0) is supercritical, the pitch spring subcritical", function()
    assert.is_true(lk > 0 and ls < 0, string.format("%g %g", lk, ls)) -- 4.111e-4, -1.910e-3
    -- only cubic terms: l1 is linear in their coefficients (Kuznetsov's formula with B = 0)
    -- (to 3e-6 here: the second derivatives are central differences of the Jacobian)
    assert.is_true(math.abs(l1(k3, 0) / (k3 * lk) - 1) < 1e-5)
    assert.is_true(math.abs(l1(k3, 8) / (k3 * lk + 8 * ls) - 1) < 1e-5)
    assert.is_true(math.abs(l1(0, -1) + ls) < 1e-5 * math.abs(ls))
    -- the identified spring needs c_s > 143.7 for a supercritical onset: lift peaking at
    -- a_eff = 1 / sqrt(3 c_s) = 0.048 rad
    local cs_star = k3 * lk / -ls
    assert.is_true(cs_star > 140 and cs_star < 150, cs_star)
    assert.is_true(l1(k3, 1.05 * cs_star) < 0 and l1(k3, 0.95 * cs_star) > 0)
    -- the seed's cases: supercritical for k_alpha2 = 10, 15, 30, subcritical for 50.4, with
    -- the stall term, holds for c_s in (6.46, 10.85)
    local lo, hi = 30 * lk / -ls, 50.4 * lk / -ls
    assert.is_true(math.abs(lo - 6.46) < 0.01 and math.abs(hi - 10.85) < 0.01, lo .. " " .. hi)
    for _, k in ipairs { 10, 15, 30 } do assert.is_true(l1(k, 8) < 0, k) end
    assert.is_true(l1(50.4, 8) > 0)
  end)

  it("gives the supercritical branch for k_alpha2 = 10 N m with c_s = 8, as integration does", function()
    local sys = system { cubic(10), stall(8) }
    local hopf = wg.cont.hopf(sys, { param = "U", near = 9 })
    assert.is_true(hopf.l1 < 0, hopf.l1) -- -0.0112
    local b = wg.cont.lco(sys, hopf, { pmin = 5, pmax = 11, uz = { 9.2, 9.3 }, progress = false })
    assert.equal(0, #labelled(b, "LP"))
    for _, p in ipairs(b:points()) do
      if p.label ~= "HB" then
        assert.is_true(p.p > hopf.p - 1e-9 and p.stable == true, string.format("point %d", p.index))
      end
    end
    -- the small LCOs grow from the Hopf point: a small start settles on them
    same(labelled(b, "UZ", 9.2)[1], integrate(sys, 9.2, { alpha = 0.001 }, 300), "9.2 m/s, k_alpha2 = 10, c_s = 8")
    same(labelled(b, "UZ", 9.3)[1], integrate(sys, 9.3, { alpha = 0.001 }, 300), "9.3 m/s, k_alpha2 = 10, c_s = 8")
    -- and below the Hopf point there is no LCO: a large start decays
    assert.equal("decayed", integrate(sys, 9.0, { alpha = 0.3 }, 100).kind)
  end)
end)
