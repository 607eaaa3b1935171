-- Time-delay self-excited oscillator ROMs identified by normal-form matching (Abdelkefi & Ghommem 2013,
-- Abdelkefi & Ghommem 2013, Sec. 4, Eqs. 22-39, Tables 2-5; lua/wagner/delay_rom.lua; the
-- derivation and the numbers are in docs/methods/delay-roms.md). The forms, dU = U - U_f,
-- Omega = omega_f (1 + delta1 dU), u_tau = u(t - tau):
--   duffing      u'' + Omega^2 u = mu u' + Gamma (u - u_tau)^3                  (Eq. 22)
--   vdp          u'' + Omega^2 u = mu u' - rho u' (u - u_tau)^2                 (Eq. 33)
--   vdp_duffing  u'' + Omega^2 u = mu u' - rho u^2 u' + Gamma (u - u_tau)^3      (Eq. 37)
-- and their normal form (multiple scales), A' = (mu/2 + i omega delta) A + c A^2 conj(A),
--   c = (12 Gamma/omega) sin^3(theta/2) e^{-i theta/2} - (rho/2)(3 - 2e^{i theta} - e^{-2i theta})
--       [delayed vdp] - rho/2 [vdp],  theta = omega tau.
-- Part 1 checks that algebra twice, independently: the identification inverts it exactly, and
-- DDE integrations of chosen ROMs (no normal-form code involved) give the a^2 and frequency
-- slopes it predicts. Part 2 identifies ROMs of NATA and compares them with the seed's tables
-- and, by DDE integration, with the full model's shooting branch.
local wg = require "wagner"

local pi = math.pi
local function rel(a, b) return math.abs(a / b - 1) end

-- a "normal form" table for a ROM, from its own analytic normal form (a one-state system u)
local function nf_of(rom)
  local n = wg.nform.delay_rom_normal_form(rom)
  return { omega = rom.omega, p_c = rom.p_c, param = "U", dlambda = n.dlambda, c1 = n.c,
           q = { abs = { 1, u = 1 } }, names = { "u" } }, n
end

-- the slope at dU = 0 of y(dU) = s dU + t dU^2 from two points
local function slope0(d1, y1, d2, y2) return (y1 * d2 * d2 - y2 * d1 * d1) / (d1 * d2 * (d2 - d1)) end

describe("delay ROM normal forms (multiple scales) against their own DDEs", function()
  local w = 2 * pi -- period 1
  local roms = {
    { form = "duffing", omega = w, p_c = 0, mu1 = 1, delta1 = 0.05, tau = 0.3, Gamma = -3 },
    { form = "vdp", omega = w, p_c = 0, mu1 = 1, delta1 = 0.05, tau = 0.35, rho = 2 },
    { form = "vdp_duffing", omega = w, p_c = 0, mu1 = 1, delta1 = 0.05, tau = 0.7, rho = 1, Gamma = 0.5 },
  }

  it("identifies each ROM's own parameters from its normal form, on every branch of tau", function()
    for _, rom in ipairs(roms) do
      local nf, n = nf_of(rom)
      assert.equal("supercritical", n.kind)
      local opts = { form = rom.form, tau_max = 3.2 }
      if rom.form == "vdp_duffing" then opts = { form = rom.form, tau = { rom.tau, rom.tau + 1, rom.tau + 2 } } end
      local ids = wg.nform.delay_rom(nf, opts)
      local hit = 0
      for _, id in ipairs(ids) do
        assert.is_true(id.feasible, id.reason)
        assert.is_true(math.abs(id.mu1 - rom.mu1) < 1e-15 and math.abs(id.delta1 - rom.delta1) < 1e-15)
        -- every identified set reproduces the normal form
        local back = wg.nform.delay_rom_normal_form(id)
        assert.is_true((back.c - n.c):abs() < 1e-12 * n.c:abs(), rom.form)
        -- c is periodic in tau with the period 2 pi/omega: the chosen delay, and its shifts by
        -- whole periods, come back with the chosen coefficients
        local k = (id.tau - rom.tau) / (2 * pi / w)
        if math.abs(k - math.floor(k + 0.5)) < 1e-9 then
          hit = hit + 1
          if rom.Gamma then assert.is_true(rel(id.Gamma, rom.Gamma) < 1e-12, rom.form) end
          if rom.rho then assert.is_true(rel(id.rho, rom.rho) < 1e-12, rom.form) end
        end
      end
      assert.equal(3, hit) -- tau, tau + T, tau + 2T (tau_max = 3.2 T)
      if rom.form == "duffing" then assert.equal(3, #ids) end -- one solution per period
      if rom.form == "vdp" then assert.equal(6, #ids) end     -- two per period
    end
  end)

  it("predicts the slopes of a^2 and of the frequency that DDE integration gives", function()
    -- a = 2|A| (u = A e^{i omega t} + cc): a^2 = -2 mu1 dU / Re c, omega_LCO = omega (1 +
    -- delta1 dU) + Im c |A|^2. The integrations at dU = 0.03, 0.06 (mu/omega = 0.5 %, 1 %)
    -- extrapolate to dU = 0 (error O(dU^2)); one point alone is off by O(dU): 1e-3 .. 1e-2.
    for _, rom in ipairs(roms) do
      local _, n = nf_of(rom)
      local s_nf = -2 * rom.mu1 / n.c_re
      local f_nf = w * rom.delta1 - rom.mu1 / 2 * n.c_im / n.c_re
      local d, a2, fr = { 0.03, 0.06 }, {}, {}
      for i, dU in ipairs(d) do
        local a, info = wg.nform.delay_rom_simulate(rom, dU)
        assert.equal("lco", info.kind)
        a2[i], fr[i] = a * a, info.omega - w
      end
      local s = slope0(d[1], a2[1], d[2], a2[2])
      local f = slope0(d[1], fr[1], d[2], fr[2])
      assert.is_true(rel(s, s_nf) < 1e-3, string.format("%s: a^2 slope %.8g vs %.8g", rom.form, s, s_nf))
      assert.is_true(rel(f, f_nf) < 1e-3, string.format("%s: frequency slope %.8g vs %.8g", rom.form, f, f_nf))
    end
  end)

  it("flags the infeasible matches", function()
    local base = { omega = w, p_c = 0, dlambda = wg.complex(0.5, 0.1), q = { abs = { 1 } } }
    local function with(c1)
      local t = {}
      for k, v in pairs(base) do t[k] = v end
      t.c1 = c1
      return t
    end
    -- delayed Duffing: c real needs sin(omega tau/2) = 0
    local r = wg.nform.delay_rom(with(wg.complex(-1, 0)), { form = "duffing" })
    assert.is_false(r[1].feasible)
    assert.truthy(r[1].reason:find("no real solution", 1, true))
    -- delayed vdp: |Im c / Re c| <= 1/sqrt(3), the range of -sin/(2 + cos)
    r = wg.nform.delay_rom(with(wg.complex(-1, 0.58)), { form = "vdp" })
    assert.is_false(r[1].feasible)
    assert.truthy(r[1].reason:find("1/sqrt(3)", 1, true))
    assert.is_true(wg.nform.delay_rom(with(wg.complex(-1, 0.57)), { form = "vdp" })[1].feasible)
    -- ... and rho = -2 Re c / Re Theta with Re Theta >= 0: subcritical means rho < 0
    r = wg.nform.delay_rom(with(wg.complex(1, 0.2)), { form = "vdp" })
    assert.equal(2, #r)
    for _, e in ipairs(r) do
      assert.is_false(e.feasible)
      assert.truthy(e.reason:find("wrong sign", 1, true))
      assert.is_true(e.rho < 0)
    end
    assert.is_true(wg.nform.delay_rom(with(wg.complex(1, 0.2)), { form = "vdp", allow_negative = true })[1].feasible)
    -- vdp_duffing: tau a whole number of periods, and rho <= 0
    -- (rho = -2 (Re c + Im c cot(omega tau/2)): cot(0.4 pi) = 0.325 gives rho = 2.32, cot(0.9 pi)
    -- = -3.08 gives rho = -1.08)
    r = wg.nform.delay_rom(with(wg.complex(-1, -0.5)), { form = "vdp_duffing", tau = { 1, 0.4, 0.9 } })
    assert.is_false(r[1].feasible)
    assert.truthy(r[1].reason:find("multiple of the period", 1, true))
    assert.is_true(r[2].feasible and math.abs(r[2].rho - 2 * (1 + 0.5 / math.tan(0.4 * pi))) < 1e-12)
    assert.is_false(r[3].feasible)
    assert.is_true(math.abs(r[3].rho - 2 * (1 + 0.5 / math.tan(0.9 * pi))) < 1e-12)
    assert.truthy(r[3].reason:find("wrong sign", 1, true))
    assert.has_error(function() wg.nform.delay_rom_simulate(r[3], 0.1) end)
  end)
end)

describe("NATA delay ROMs (Abdelkefi & Ghommem 2013 Sec. 4, Tables 2-5)", function()
  local data = wg.data.load("nata")
  local model = wg.model.nata(data.params)
  -- c_s = 10.5 as in nform_spec.lua: inside the range that reproduces the seed's
  -- classification, a choice to exercise the code, not a claim about the apparatus
  local cs_pick = 10.5
  local function nata(k, cs)
    local sys = model:system { U = 9, rho = data.rho, elements = {
      wg.nl.poly { dof = "alpha", k = { 0, 0, k } }, wg.nl.nata_stall { params = data.params, c_s = cs } } }
    local h = wg.cont.hopf(sys, { param = "U", near = 9 })
    return wg.nform.hopf(sys, h), sys, h
  end
  -- the seed's u is the pitch angle (its Gammas are ours / |q_alpha|^2 = 188 x the normal-form
  -- scaling): state = "alpha"
  local function id(nf, form, extra)
    local o = { form = form, state = "alpha", tau_max = 1 }
    for k, v in pairs(extra or {}) do o[k] = v end
    return wg.nform.delay_rom(nf, o)
  end
  local nf10, sys10, h10 = nata(10, cs_pick)
  local nf15, sys15, h15 = nata(15, cs_pick)
  local nf30 = nata(30, cs_pick)
  local T = nf10.period -- 0.46157 s: the seed's "m x 0.462"

  it("identifies the delayed Duffing ROM (Table 2): one tau per period", function()
    local r = id(nf10, "duffing", { tau_max = 1.5 })
    assert.equal(3, #r) -- tau0 + m T <= 1.5 s
    for m, e in ipairs(r) do
      assert.is_true(e.feasible)
      assert.is_true(math.abs(e.tau - (r[1].tau + (m - 1) * T)) < 1e-12)
      assert.is_true(rel(e.Gamma, r[1].Gamma) < 1e-12)
      assert.is_true(rel(e.mu1, 0.868) < 2e-3 and rel(e.delta1, 0.0238) < 5e-3)
    end
    -- k_alpha2 = 10: tau = 0.3790 + m 0.4616 (seed 0.378 + m 0.462), Gamma = 362.08 (seed
    -- -362.726). The magnitude agrees to 0.2 %; the sign cannot be the seed's: its case 2
    -- (c1 in the same quadrant, tau = 0.395) has Gamma > 0, and Gamma's sign is that of
    -- Re(c e^{i theta/2}), the same for both.
    assert.is_true(math.abs(r[1].tau - 0.378) < 2e-3, r[1].tau)
    assert.is_true(rel(math.abs(r[1].Gamma), 362.726) < 5e-3, r[1].Gamma)
    -- k_alpha2 = 15: 0.3964 (seed 0.395), Gamma = 565.8 (seed 541.7, +4.4 %: c_s, below)
    local r15 = id(nf15, "duffing")[1]
    assert.is_true(math.abs(r15.tau - 0.395) < 2e-3 and r15.Gamma > 0 and rel(r15.Gamma, 541.726) < 0.05)
    -- k_alpha2 = 30: 0.066, Gamma = -304 (seed 0.094, -71.2: the seed's k = 30 c1 is off the
    -- line through its other cases, docs/methods/delay-roms.md)
    local r30 = id(nf30, "duffing")[1]
    assert.is_true(r30.Gamma < 0 and math.abs(r30.tau - 0.066) < 1e-3)
  end)

  it("identifies the delayed van der Pol ROM where it exists (Table 3's dashes)", function()
    -- k = 10: |Im c1 / Re c1| = 0.629 > 1/sqrt(3): no real solution (the seed's dash)
    local r = id(nf10, "vdp")
    assert.equal(1, #r)
    assert.is_false(r[1].feasible)
    assert.truthy(r[1].reason:find("no real solution", 1, true))
    -- k = 15: two branches per period, tau = 0.2740 / 0.3532 with rho = 16.62 / 18.77
    -- (seed 0.276 / 0.349, 17.044 / 18.683)
    r = id(nf15, "vdp")
    assert.equal(4, #r)
    assert.is_true(math.abs(r[1].tau - 0.276) < 3e-3 and rel(r[1].rho, 17.044) < 0.03, r[1].tau .. " " .. r[1].rho)
    assert.is_true(math.abs(r[2].tau - 0.349) < 5e-3 and rel(r[2].rho, 18.683) < 0.01, r[2].tau .. " " .. r[2].rho)
    assert.is_true(math.abs(r[3].tau - r[1].tau - T) < 1e-12 and rel(r[3].rho, r[1].rho) < 1e-12)
    -- k = 30 is feasible at c_s = 10.5 (ratio 0.48), not in the seed: its dash for k = 30
    -- needs c_s < 10.23 with our c1 (at c_s = 10 all three of Table 3's entries come out)
    assert.is_true(id(nf30, "vdp")[1].feasible)
    local pattern = {}
    for _, k in ipairs { 10, 15, 30 } do pattern[#pattern + 1] = id(nata(k, 10), "vdp")[1].feasible end
    assert.same({ false, true, false }, pattern)
  end)

  it("identifies the vdp-delayed-Duffing family (Tables 4, 5) and finds the seed's c_s", function()
    -- seed Table 4 rows {rho, Gamma, tau}; every row but k = 10's first implies the same c1 per
    -- case (to 0.1 %), so the rows are consistent with our matching equations; k = 10 row 1's
    -- pair belongs to tau = 0.108 + m T instead of 0.215
    local T4 = {
      [10] = { { 95.102, 33.078, 0.2 }, { 149.678, 193.093, 0.1 }, { 35.733, 99.085, 0.8 } },
      [15] = { { 135.87, 328.439, 1 }, { 81.035, 22.326, 0.2 }, { 35.423, 90.930, 0.35 }, { 15.295, 264.597, 0.38 } },
      [50.4] = { { 69.446, -132.663, 0.33 }, { 194.799, -1795.21, 0.4 }, { 91.371, -219.139, 0.35 }, { 120.688, -424.147, 0.37 } },
    }
    -- tolerances on (rho, Gamma): c_s = 10.5 leaves the seed's unknown c_s; 10.75 is the value
    -- its k = 10, 15 rows imply (docs); rho near its zero (k = 15, tau = 0.38) is sensitive
    local tols = { [10.5] = { 0.10, 0.07 }, [10.75] = { 0.035, 0.025 } }
    for cs, tl in pairs(tols) do
      for k, rows in pairs(T4) do
        local nf = (cs == cs_pick and k == 10) and nf10 or (cs == cs_pick and k == 15) and nf15 or nata(k, cs)
        local taus = {}
        for i, row in ipairs(rows) do taus[i] = row[3] end
        local r = id(nf, "vdp_duffing", { tau = taus, tau_max = nil })
        for i, row in ipairs(rows) do
          assert.is_true(r[i].feasible)
          local er, eg = rel(r[i].rho, row[1]), rel(r[i].Gamma, row[2])
          assert.is_true(er < tl[1] and eg < tl[2], string.format("c_s %g k %g tau %g: rho %.3f (%.3f) Gamma %.3f (%.3f)", cs, k, row[3], r[i].rho, row[1], r[i].Gamma, row[2]))
        end
      end
    end
    -- the infeasible part of the family: rho <= 0 where Re c + Im c cot(omega tau/2) >= 0
    local r = id(nf10, "vdp_duffing", { tau = { 0.37, 0.38, 0.4 } })
    assert.is_true(r[1].feasible)
    assert.is_false(r[2].feasible)
    assert.truthy(r[3].reason:find("wrong sign", 1, true))
  end)

  -- the shooting branch of the full model, with points at U/U_f = 1.005, 1.01, 1.02
  local function branch(sys, h)
    local uz = { 1.005 * h.p, 1.01 * h.p, 1.02 * h.p }
    local b = wg.cont.lco(sys, h, { pmax = 1.025 * h.p, dsmax = 0.05, uz = uz, progress = false })
    local out = {}
    for _, sp in ipairs(b:special()) do if sp.label == "UZ" then out[#out + 1] = sp end end
    assert.equal(3, #out)
    return out
  end

  -- DDE amplitudes against shooting. Both the ROM and the full model have the normal form's
  -- leading order; each adds its own O(eps) relative correction, eps = U/U_f - 1: the full
  -- model's (the normal form against shooting, nform_spec.lua) is 1.2 eps in pitch and 1.8 eps
  -- in plunge at k_alpha2 = 10, 1.46 / 2.38 eps at 15; the ROM's departure from its own normal
  -- form, measured on these branches, is between -0.05 and +0.5 eps at 10 and up to 1.55 eps at
  -- 15 (the second duffing branch). Tolerances: the sums, with ~10 % margin. The content is
  -- that the error is linear in eps (err/eps constant to 0.1: the a^2 slopes at U_f agree), and
  -- the period to O(eps^2).
  local function check(nf, sh, roms, tol)
    for _, rom in ipairs(roms) do
      assert.is_true(rom.feasible)
      local per = {}
      for i, sp in ipairs(sh) do
        local eps = sp.p / nf.p_c - 1
        local a, info = wg.nform.delay_rom_simulate(rom, sp.p)
        local msg = string.format("%s tau %.4f eps %.4f: pitch %.6f vs %.6f, plunge %.7f vs %.7f, T %.6f vs %.6f",
          rom.form, rom.tau, eps, info.amp.alpha, sp.amp.alpha, info.amp.h, sp.amp.h, info.period, sp.T)
        assert.equal("lco", info.kind, msg)
        assert.is_true(a == info.amp.alpha) -- u is the pitch angle
        -- the ROM's normal-form prediction is the full model's
        assert.is_true(rel(info.a_nf, wg.nform.amplitude(nf, sp.p).amp.alpha) < 1e-12)
        assert.is_true(rel(a, info.a_nf) < tol.own * eps, msg)
        assert.is_true(rel(info.amp.alpha, sp.amp.alpha) < tol.alpha * eps, msg)
        assert.is_true(rel(info.amp.h, sp.amp.h) < tol.h * eps, msg)
        assert.is_true(rel(info.period, sp.T) < 0.6 * eps * eps, msg)
        per[i] = (info.amp.alpha / sp.amp.alpha - 1) / eps
      end
      assert.is_true(math.abs(per[3] - per[1]) < 0.1, rom.form .. " " .. rom.tau)
    end
  end

  it("simulates LCO amplitudes within 2 eps (pitch), 2.6 eps (plunge) of shooting at k_alpha2 = 10", function()
    local roms = { id(nf10, "duffing")[1], id(nf10, "duffing")[2],
                   table.unpack(id(nf10, "vdp_duffing", { tau = { 0.1, 0.2, 0.8 } })) }
    check(nf10, branch(sys10, h10), roms, { own = 0.6, alpha = 2.0, h = 2.6 })
  end)

  it("simulates LCO amplitudes within 3.3 eps (pitch), 4.4 eps (plunge) of shooting at k_alpha2 = 15", function()
    local roms = { id(nf15, "duffing")[1], id(nf15, "duffing")[2], table.unpack(id(nf15, "vdp")) }
    check(nf15, branch(sys15, h15), roms, { own = 1.7, alpha = 3.3, h = 4.4 })
  end)

  it("has the seed's 'larger tau predicts better' (Fig. 4, k_alpha2 = 30) as a next-order effect", function()
    -- The branches of tau share the normal form but not the fifth-order terms: at k_alpha2 = 30
    -- the normal form is 3.5 eps above shooting in pitch; the duffing ROM's m = 0 branch adds
    -- -0.34 eps, m = 1 (tau = 0.528) -3.5 eps, which cancels the full model's correction
    -- (pitch within 0.3 eps), and m = 2 overshoots (-3.2 eps).
    local nf, sys, h = nata(30, cs_pick)
    local sh = branch(sys, h)
    local r = id(nf, "duffing", { tau_max = 1.0 })
    assert.equal(3, #r)
    local e = {}
    for m, rom in ipairs(r) do
      local _, info = wg.nform.delay_rom_simulate(rom, sh[2].p)
      e[m] = (info.amp.alpha / sh[2].amp.alpha - 1) / (sh[2].p / h.p - 1)
    end
    assert.is_true(e[1] > 2.8 and math.abs(e[2]) < 0.3 and e[3] < -2.8, table.concat(e, " "))
  end)
end)
