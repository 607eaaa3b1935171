-- Hopf normal forms (wagner.nform) against Abdelkefi & Ghommem 2013 (Abdelkefi & Ghommem 2013, JMSIC 1: NATA,
-- Sec. 3, Eqs. 16-21, Table 2) and against shooting continuation (an independent method).
--
-- Abdelkefi & Ghommem 2013's normal form (Eq. 16) Y3' = (j omega + K33 dU) Y3 + N_e Y3^2 conj(Y3), X = P Y (P the
-- eigenvectors of A(U_f), unit columns), Y3 = (a/2) e^{j(omega t + beta)} (Eq. 17), is ours with
-- w = Y3, N_e = c1, K33 = dlambda/dU, a = 2 r (docs/methods/normal-forms.md). Its Table 2 gives
-- the linear coefficients of the time-delay oscillators built from it: mu = 0.868 (U - U_f) and
-- delta = 0.0238 (U - U_f). Our dlambda/dU = 0.43352 + 0.32383 i per (m/s) at U_f = 9.1245
-- m/s, omega_f = 13.6127 rad/s: mu = 2 Re(dlambda) = 0.86704 (the oscillator's u' coefficient:
-- a = 2 r grows at mu / 2, seed Eq. 30) and delta = Im(dlambda) / omega_f = 0.023789 (the
-- relative frequency shift: the oscillator's frequency omega_f (1 + delta (U - U_f))). The
-- seed prints three digits; it evaluates at its rounded U_f = 9.12 m/s, where 2 Re(dlambda) =
-- 0.8673: tolerance 0.2 % on mu, 0.5 % on delta. The seed gives no N_e values: what it gives is
-- the classification (k_alpha2 = 10, 15, 30 N m supercritical, 50.4 subcritical, with the stall
-- term whose coefficient c_s it does not print), checked here as the c_s range that
-- reproduces it.
local wg = require "wagner"

local data = wg.data.load("nata")
local rho = data.rho
local model = wg.model.nata(data.params)
local cs_pick = 10.5 -- inside the reproducing range: a choice to exercise the code, not a
                     -- claim about the apparatus

local function system(elements) return model:system { U = 9, rho = rho, elements = elements } end
local function cubic(k) return wg.nl.poly { dof = "alpha", k = { 0, 0, k } } end
local function stall(cs) return wg.nl.nata_stall { params = data.params, c_s = cs } end
local function nata(k, cs)
  local el = {}
  if k ~= 0 then el[#el + 1] = cubic(k) end
  if cs ~= 0 then el[#el + 1] = stall(cs) end
  local sys = system(el)
  local h = wg.cont.hopf(sys, { param = "U", near = 9 })
  return wg.nform.hopf(sys, h), sys, h
end

local function rel(a, b) return math.abs(a / b - 1) end

-- the critical eigenvalue of the linear model (independent of the normal-form code)
local function crit(U, omega)
  local w, best = model:A(U, rho):eig(), nil
  for i = 1, w:nrows() do
    local z = w(i)
    if type(z) ~= "number" and z.im > 0 and (not best or math.abs(z.im - omega) < math.abs(best.im - omega)) then best = z end
  end
  return best
end

-- normal form against shooting: the UZ points of wagner.cont.lco from the Hopf point
local function compare(sys, h, nf, ratios)
  local uz = {}
  for i, r in ipairs(ratios) do uz[i] = r * h.p end
  local b = wg.cont.lco(sys, h, { pmax = 1.03 * h.p, dsmax = 0.05, uz = uz, progress = false })
  local rows = {}
  for _, sp in ipairs(b:special()) do
    if sp.label == "UZ" then
      local a = assert(wg.nform.amplitude(nf, sp.p))
      rows[#rows + 1] = { eps = sp.p / h.p - 1, shoot = sp, nf = a }
    end
  end
  assert.equal(#ratios, #rows)
  return rows
end

-- the slope d(a^2)/dU at U_f from the two smallest shooting cycles (a^2 = s dU + t dU^2)
local function slope(rows, state, Uf)
  local d1, d2 = rows[1].eps * Uf, rows[2].eps * Uf
  local y1, y2 = rows[1].shoot.amp[state] ^ 2, rows[2].shoot.amp[state] ^ 2
  return (y1 * d2 * d2 - y2 * d1 * d1) / (d1 * d2 * (d2 - d1))
end

describe("NATA normal form (Abdelkefi & Ghommem 2013 Sec. 3)", function()
  local nf = nata(10, cs_pick)

  it("has the Hopf point at the published 9.12 m/s and the linear coefficients of Table 2", function()
    assert.is_true(math.abs(nf.p_c - data.published.flutter_speed) <= 0.005, nf.p_c) -- 9.124494
    assert.equal("U", nf.param)
    assert.is_true(math.abs(nf.re_lambda) < 1e-10)
    -- dlambda/dU against central differences of the eigenvalues of A(U) (x_E = 0 for all U)
    local dU = 1e-5
    local z1, z0 = crit(nf.p_c + dU, nf.omega), crit(nf.p_c - dU, nf.omega)
    assert.is_true(math.abs((z1.re - z0.re) / (2 * dU) / nf.dlambda.re - 1) < 1e-6)
    assert.is_true(math.abs((z1.im - z0.im) / (2 * dU) / nf.dlambda.im - 1) < 1e-6)
    assert.is_true(nf.dlambda_shift:abs() == 0) -- the zero equilibrium does not move
    -- seed Table 2: mu = 0.868 (U - U_f), delta = 0.0238 (U - U_f)
    local mu, delta = 2 * nf.dlambda.re, nf.dlambda.im / nf.omega
    assert.is_true(rel(mu, 0.868) < 2e-3, mu)         -- 0.86704
    assert.is_true(rel(delta, 0.0238) < 5e-3, delta)  -- 0.023789
    -- the same at the seed's rounded U_f = 9.12 (0.8673: inside the printed digit)
    local z2, z3 = crit(9.12 + dU, nf.omega), crit(9.12 - dU, nf.omega)
    assert.is_true(rel((z2.re - z3.re) / dU, 0.868) < 1e-3)
    -- the same linear part for every spring and stall coefficient (they are cubic)
    local nf2 = nata(50.4, 0)
    assert.is_true((nf2.dlambda - nf.dlambda):abs() < 1e-9)
    assert.is_true(math.abs(nf2.p_c - nf.p_c) < 1e-9)
  end)

  it("has Re c1 linear in k_alpha2 and c_s; the seed's classification for 6.456 < c_s < 10.847", function()
    local ck, cs = nata(1, 0).c1, nata(0, 1).c1 -- per N m/rad^3 of k_alpha2, per unit c_s
    -- with cubic terms only, c1 = (1/2) <p, C(q, q, conj q)>: linear in the coefficients,
    -- no center-manifold contribution (the seed's "H1 is zero to the third approximation")
    for _, c in ipairs { { 667.685, 0 }, { 10, cs_pick }, { 50.4, 8 }, { 30, -3 } } do
      local n = nata(c[1], c[2])
      local lin = ck * c[1] + cs * c[2]
      -- (to rounding: the stencils are exact for cubics; ~2e-8 relative, because the pitch
      -- channel is a small component of the unit q and the linear part of J is large)
      assert.is_true((n.c1 - lin):abs() < 1e-7 * lin:abs(), tostring(n.c1))
      assert.is_true((n.c1 - n.c1_cubic):abs() < 1e-12 * n.c1:abs())
      assert.is_true((n.Ne - n.c1):abs() == 0)
      assert.is_true(math.abs(n.l1 - n.c1.re / n.omega) < 1e-15)
    end
    -- Re c1 = 5.5960e-3 k_alpha2 - 2.6002e-2 c_s (omega times l1 = 4.1109e-4 k - 1.9101e-3 c_s,
    -- docs/methods/continuation.md, from equil.c)
    assert.is_true(math.abs(ck.re / nf.omega - 4.1109e-4) < 1e-7, ck.re)
    assert.is_true(math.abs(cs.re / nf.omega + 1.9101e-3) < 1e-7, cs.re)
    -- the boundary Re c1 = 0: c_s = (ck / -cs) k_alpha2 = k_alpha2 / 4.6467
    local ratio = ck.re / -cs.re
    local lo, hi = 30 * ratio, 50.4 * ratio
    assert.is_true(math.abs(lo - 6.456) < 1e-3 and math.abs(hi - 10.847) < 1e-3, lo .. " " .. hi)
    -- inside the range: 10, 15, 30 supercritical and 50.4 subcritical; outside it, not
    for _, c in ipairs { 6.5, 8, cs_pick, 10.8 } do
      for _, k in ipairs { 10, 15, 30 } do assert.equal("supercritical", nata(k, c).kind) end
      assert.equal("subcritical", nata(50.4, c).kind)
    end
    assert.equal("subcritical", nata(30, 6.4).kind)
    assert.equal("supercritical", nata(50.4, 10.9).kind)
    -- the identified spring alone: subcritical, l1 = +0.2745 as equil.c gives
    local id = nata(data.nonlinear.k_alpha2, 0)
    assert.equal("subcritical", id.kind)
    assert.is_true(math.abs(id.l1 - 0.274477) < 1e-5, id.l1)
  end)

  it("predicts the LCO amplitudes of shooting near U_f (k_alpha2 = 10, c_s = 10.5)", function()
    local nfx, sys, h = nata(10, cs_pick)
    local rows = compare(sys, h, nfx, { 1.0005, 1.001, 1.002, 1.005, 1.01, 1.015, 1.02 })
    for _, r in ipairs(rows) do
      local ea = rel(r.nf.amp.alpha, r.shoot.amp.alpha)
      local eh = rel(r.nf.amp.h, r.shoot.amp.h)
      -- leading order: the relative error grows linearly with eps = U/U_f - 1 (about 1.2 eps in
      -- pitch and 1.8 eps in plunge: the next-order terms of the normal form)
      assert.is_true(ea < 1.3 * r.eps and eh < 2.0 * r.eps, string.format("%.4f: %.4f %.4f", r.eps, ea, eh))
      if r.eps <= 0.0101 then assert.is_true(ea < 0.02 and eh < 0.02) end
      if r.eps <= 0.0151 then assert.is_true(ea < 0.02) end
      -- the period to 1e-4 (frequency correction included)
      assert.is_true(rel(r.nf.period, r.shoot.T) < 1e-4, r.eps)
    end
    -- the slope of a^2 against U at U_f: the normal form's is exact to leading order
    for _, st in ipairs { "alpha", "h" } do
      local s_nf = 4 * nfx.q.abs[st] ^ 2 * -nfx.dlambda.re / nfx.c1.re
      assert.is_true(rel(slope(rows, st, h.p), s_nf) < 2e-3, st)
    end
  end)

  -- Issue 6: "within 2 % for U <= 1.02 U_f". The leading order is off by 1.2 eps (pitch) and
  -- 1.8 eps (plunge), so it cannot be; its O(eps) error is the sum of terms of the same order
  -- that it leaves out (docs/methods/normal-forms.md, "Beyond leading order"): the curvature of
  -- Re lambda(U), dc1/dU, the quintic coefficient c2, and the map's dq/dU and h21, h30 (the
  -- amplitude is half peak-to-peak, as shooting measures it). With all of them (order = 5) the
  -- error is O(eps^2): measured 9.1 .. 12 eps^2 in pitch and 20 .. 26 eps^2 in plunge over
  -- 1.0005 .. 1.02 U_f. Asserted: the issue's 2 % at every UZ point in (U_f, 1.02 U_f], and the
  -- O(eps^2) law itself with 25 % headroom over the measured constants (15 eps^2, 33 eps^2), so
  -- that a lost term (each is worth 0.4 .. 7 % at 1.02 U_f) fails the test at every point.
  it("predicts them to fifth order within 2 % up to 1.02 U_f, with the slope of a^2 at U_f", function()
    local nfx, sys, h = nata(10, cs_pick)
    assert.is_true(nfx.c2_err < 1e-8 * nfx.c2:abs()) -- polynomial f: the sampling is exact
    local rows = compare(sys, h, nfx, { 1.0005, 1.001, 1.002, 1.005, 1.01, 1.015, 1.02 })
    local a5 = {}
    for i, r in ipairs(rows) do
      local a = assert(wg.nform.amplitude(nfx, r.shoot.p, { order = 5 }))
      a5[i] = a
      local ea, eh = rel(a.amp.alpha, r.shoot.amp.alpha), rel(a.amp.h, r.shoot.amp.h)
      assert.is_true(ea < 0.02 and eh < 0.02, string.format("%.4f: %.4f %.4f", r.eps, ea, eh))
      assert.is_true(ea < 15 * r.eps ^ 2 and eh < 33 * r.eps ^ 2, string.format("%.4f: %.3g %.3g", r.eps, ea, eh))
      assert.is_true(rel(a.period, r.shoot.T) < 2e-5, r.eps) -- 8.6e-6 at 1.02 U_f
      -- the normal form at U itself (exact lambda(U), c1(U), c2(U), q(U)): also O(eps^2),
      -- with larger constants (17 eps^2 pitch, 43 eps^2 plunge at 1.02 U_f)
      local b = assert(wg.nform.amplitude(nfx, r.shoot.p, { order = 5, system = sys }))
      assert.is_true(rel(b.amp.alpha, r.shoot.amp.alpha) < 0.02 and rel(b.amp.h, r.shoot.amp.h) < 0.02, r.eps)
    end
    -- the slope of a^2 at U_f: the same two-point fit to the fifth-order amplitudes and to
    -- shooting's, and both against the leading-order coefficient 4 |q_i|^2 Re dlambda / -Re c1
    for _, st in ipairs { "alpha", "h" } do
      local s_nf = 4 * nfx.q.abs[st] ^ 2 * -nfx.dlambda.re / nfx.c1.re
      local s5 = slope({ { eps = rows[1].eps, shoot = { amp = a5[1].amp } }, { eps = rows[2].eps, shoot = { amp = a5[2].amp } } }, st, h.p)
      local s_sh = slope(rows, st, h.p)
      assert.is_true(rel(s5, s_sh) < 2e-4, st)
      assert.is_true(rel(s5, s_nf) < 2e-3 and rel(s_sh, s_nf) < 2e-3, st)
    end
  end)
end)

describe("Lee airfoil normal form (Dimitriadis 2008), near U*_L", function()
  local sec = wg.model.section(wg.data.load("lee_airfoil"))
  local sys = sec:system { U = 6.2851, elements = { wg.nl.cubic { dof = "alpha", k3 = 80, relative = true } } }
  local h = wg.cont.hopf(sys, { param = "U", near = 6.2851 })
  local nf = wg.nform.hopf(sys, h)

  it("is supercritical with equil.c's l1 and predicts the shooting amplitudes to 1 %", function()
    assert.equal("supercritical", nf.kind)
    assert.is_true(math.abs(nf.l1 - h.l1) < 1e-12)
    assert.is_true(math.abs(nf.l1 + 0.565654) < 1e-5, nf.l1)
    local rows = compare(sys, h, nf, { 1.0005, 1.001, 1.005, 1.01, 1.02 })
    for _, r in ipairs(rows) do
      assert.is_true(rel(r.nf.amp.alpha, r.shoot.amp.alpha) < 0.01, r.eps)
      assert.is_true(rel(r.nf.amp.h, r.shoot.amp.h) < 0.01, r.eps)
      assert.is_true(rel(r.nf.period, r.shoot.T) < 2e-4, r.eps)
    end
    for _, st in ipairs { "alpha", "h" } do
      local s_nf = 4 * nf.q.abs[st] ^ 2 * -nf.dlambda.re / nf.c1.re
      assert.is_true(rel(slope(rows, st, h.p), s_nf) < 2e-3, st)
    end
    -- fifth order: O(eps^2) here too, but with a large constant (62 .. 68 eps^2 in pitch, 84 ..
    -- 97 in plunge, measured over 1.0005 .. 1.005 U*_L): Lee's amplitude series converges
    -- slowly (Re lambda(U*) bends: 14 % below its tangent at 1.02 U*_L, 4 % below its parabola;
    -- a damped pair -0.275 +- 0.477i near the flutter frequency 0.528 makes h21 and c2 large,
    -- Re c2 r^2 / Re c1 = 0.38 at 1.02 U*_L), while the leading order's O(eps) terms nearly
    -- cancel (-0.4 eps). So the fifth order is the better prediction only for eps < 0.003, and
    -- is 2.0 % / 2.3 % off at 1.02 U*_L, where the leading order is 0.8 % off. Asserted: the
    -- law with 25 % headroom, and the gain over the leading order where it holds.
    for _, r in ipairs(rows) do
      if r.eps <= 0.0051 then
        local a = assert(wg.nform.amplitude(nf, r.shoot.p, { order = 5 }))
        local ea, eh = rel(a.amp.alpha, r.shoot.amp.alpha), rel(a.amp.h, r.shoot.amp.h)
        assert.is_true(ea < 85 * r.eps ^ 2 and eh < 120 * r.eps ^ 2, string.format("%.4f: %.3g %.3g", r.eps, ea, eh))
        if r.eps <= 0.0011 then
          assert.is_true(ea < 0.25 * rel(r.nf.amp.alpha, r.shoot.amp.alpha) and eh < 0.3 * rel(r.nf.amp.h, r.shoot.amp.h), r.eps)
        end
      end
    end
    assert.is_true(nf.c2.re < 0) -- same sign as Re c1: no fold in the quintic normal form
    -- no cycle below U*_L
    local none, msg = wg.nform.amplitude(nf, 0.99 * h.p)
    assert.is_nil(none)
    assert.truthy(msg:find("no cycle", 1, true))
  end)
end)

describe("scripts/nform/nata.lua", function()
  it("prints the normal form and, with --json, its headline figures; --csv writes the comparison", function()
    local dir = os.tmpname()
    os.remove(dir)
    local j, out = require("testutil").run_script("nform/nata.lua", "--json --csv '" .. dir .. "'")
    assert.truthy(out:find("NormalForm: supercritical", 1, true))
    assert.is_true(math.abs(j.U_f - 9.12) <= 0.005)
    assert.is_true(j.omega_f > 13.6 and j.omega_f < 13.62)
    assert.equal("supercritical", j.kind)
    assert.is_true(j.Ne_real < 0 and type(j.Ne_imag) == "number")
    assert.is_true(math.abs(j.mu_coef - 0.868) < 2e-3 and math.abs(j.delta_coef - 0.0238) < 2e-4)
    assert.is_true(math.abs(j.cs_min - 6.456) < 1e-3 and math.abs(j.cs_max - 10.847) < 1e-3)
    assert.is_true(j.max_rel_err_1pct < 0.02)
    assert.is_true(j.max_rel_err5_2pct < 0.02) -- 0.81 % (plunge at 1.02 U_f)
    local f = assert(io.open(dir .. "/nata_nform_lco.csv"))
    assert.equal("U,U_over_Uf,alpha_nf,alpha_rom,alpha_shoot,h_nf,h_shoot,T_nf,T_shoot,stable,alpha_nf5,h_nf5", f:read("l"))
    local n = 0
    for l in f:lines() do
      n = n + 1
      -- the delayed-Duffing ROM's pitch amplitude follows shooting to first order in
      -- eps = U/U_f - 1 (1.16 .. 1.72 eps measured, delay_rom_spec.lua): 2.5 eps + 1e-3
      local v = {}
      for x in l:gmatch("[^,]+") do v[#v + 1] = tonumber(x) end
      local eps = math.abs(v[2] - 1)
      assert.is_true(math.abs(v[4] / v[5] - 1) < 2.5 * eps + 1e-3, l)
    end
    assert.is_true(j.rom_tau > 0.37 and j.rom_tau < 0.39) -- Abdelkefi & Ghommem 2013 Table 2: 0.378
    f:close()
    os.execute("rm -rf '" .. dir .. "'")
    assert.equal(7, n)
  end)
end)
