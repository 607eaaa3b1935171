--- wagner.delay_rom: time-delay self-excited oscillator ROMs identified from a Hopf normal form
-- (Abdelkefi & Ghommem 2013, Sec. 4, Eqs. 22-39, Tables 2-5; the derivation is in
-- docs/methods/delay-roms.md). Its functions are copied into wagner.nform (lua/wagner/init.lua).
--
-- The oscillators, with dU = U - U_f, mu = mu1 dU, delta = delta1 dU, Omega = omega_f (1 + delta)
-- and u_tau = u(t - tau):
--
--   "duffing"     (Eq. 22)  u'' + Omega^2 u = mu u' + Gamma (u - u_tau)^3
--   "vdp"         (Eq. 33)  u'' + Omega^2 u = mu u' - rho u' (u - u_tau)^2
--   "vdp_duffing" (Eq. 37)  u'' + Omega^2 u = mu u' - rho u^2 u' + Gamma (u - u_tau)^3
--
-- Their normal form (multiple scales, theta = omega_f tau), with u = A e^{i omega_f t} + cc:
--
--   A' = (mu/2 + i omega_f delta) A + c A^2 conj(A),
--   c  = (12 Gamma / omega_f) sin^3(theta/2) e^{-i theta/2}           (delayed Duffing)
--        - (rho/2) (3 - 2 e^{i theta} - e^{-2 i theta})              (delayed van der Pol)
--        - rho/2                                                     (van der Pol)
--
-- matched to the full system's w' = lambda'(U_f) dU w + c1 w|w|^2, u modelling the state
-- x_i = 2 Re(w q_i) (u = A e^{i omega t} + cc with |A| = |q_i| |w|): mu1 = 2 Re lambda',
-- delta1 = Im lambda' / omega_f, c = c1 / s^2 with s = |q_i| (s = 1: u is 2 Re w, the normal
-- form's own amplitude a = 2r).
local core = require "wagner.core"
local check = require "wagner.check"

-- the most branches of tau that wagner.nform.delay_rom lists (tau_max / period)
local MAX_BRANCHES = 100000

local M = {}

local pi, sin, cos, atan, asin, sqrt, abs = math.pi, math.sin, math.cos, math.atan, math.asin, math.sqrt, math.abs

local function reim(z, what)
  if type(z) == "number" then return z, 0 end
  local ok, re, im = pcall(function() return z.re, z.im end)
  if ok and type(re) == "number" and type(im) == "number" then return re, im end
  error(string.format("wagner.nform.delay_rom: %s must be a complex number (re, im), got %s", what, type(z)), 3)
end

local forms = { duffing = true, vdp = true, vdp_duffing = true }

-- the resonant coefficients of the multiple-scales analysis (docs/methods/delay-roms.md)
--   duffing term Gamma (u - u_tau)^3: c_G = (12 Gamma / omega) sin^3(theta/2) e^{-i theta/2}
--   delayed vdp  -rho u' (u - u_tau)^2: c_R = -(rho/2) Theta, Theta = 3 - 2e^{i theta} - e^{-2i theta}
--   vdp          -rho u^2 u':           c_V = -rho/2
local function duff_coef(theta, omega) -- per unit Gamma
  local s = sin(theta / 2)
  local k = 12 / omega * s * s * s
  return k * cos(theta / 2), -k * sin(theta / 2)
end

local function theta_coef(theta) -- Theta(theta)
  return 3 - 2 * cos(theta) - cos(2 * theta), -2 * sin(theta) + sin(2 * theta)
end

--- The normal-form coefficients of a ROM from the multiple-scales derivation.
function M.delay_rom_normal_form(rom)
  local fn = "wagner.nform.delay_rom_normal_form"
  if type(rom) ~= "table" or not forms[rom.form] then
    error(fn .. ": bad argument #1: a ROM table with form = 'duffing' | 'vdp' | 'vdp_duffing' expected", 2)
  end
  local w = rom.omega
  if type(w) ~= "number" or w <= 0 then error(fn .. ": rom.omega must be a positive number", 2) end
  local tau = rom.tau or 0
  local th = w * tau
  local cr, ci = 0, 0
  if rom.form ~= "vdp" then
    local G = assert(rom.Gamma, fn .. ": rom.Gamma is missing")
    local a, b = duff_coef(th, w)
    cr, ci = cr + G * a, ci + G * b
  end
  if rom.form == "vdp" then
    local R = assert(rom.rho, fn .. ": rom.rho is missing")
    local a, b = theta_coef(th)
    cr, ci = cr - R / 2 * a, ci - R / 2 * b
  elseif rom.form == "vdp_duffing" then
    local R = assert(rom.rho, fn .. ": rom.rho is missing")
    cr = cr - R / 2
  end
  local mu1, d1 = rom.mu1 or 0, rom.delta1 or 0
  return {
    c = core.complex(cr, ci), c_re = cr, c_im = ci,
    dlambda = core.complex(mu1 / 2, w * d1),
    omega = w, p_c = rom.p_c or 0,
    kind = cr < 0 and "supercritical" or cr > 0 and "subcritical" or "degenerate",
  }
end

local function wrap(x, period) -- x mod period in [0, period)
  local r = x % period
  if r >= period then r = 0 end
  return r
end

--- Identify the ROM parameters of one form by matching normal forms.
function M.delay_rom(nf, opts)
  local fn = "wagner.nform.delay_rom"
  check.argtype(fn, nf, 1, "table", "a normal form (wagner.nform.hopf)")
  check.options(fn, opts, 2, { "form", "tau_max", "tau", "state", "scale", "allow_negative", "tol" })
  local form = opts.form
  if not forms[form] then error(fn .. ": option 'form' must be 'duffing', 'vdp' or 'vdp_duffing'", 2) end
  local w = nf.omega
  if type(w) ~= "number" or w <= 0 then error(fn .. ": nf.omega must be a positive number", 2) end
  local lr, li = reim(nf.dlambda, "nf.dlambda")
  local c1r, c1i = reim(nf.c1, "nf.c1")
  local period = 2 * pi / w

  -- the scale s: u models state i (s = |q_i|), or u = 2 Re w (s = 1)
  local s, state = 1, nil
  local qabs = nf.q and nf.q.abs
  if opts.scale ~= nil then
    if type(opts.scale) ~= "number" or opts.scale <= 0 then error(fn .. ": option 'scale' must be a positive number", 2) end
    s = opts.scale
  elseif opts.state ~= nil then
    if type(qabs) ~= "table" or type(qabs[opts.state]) ~= "number" then
      error(fn .. ": option 'state' (" .. tostring(opts.state) .. ") is not a state of the normal form (nf.q.abs)", 2)
    end
    s, state = qabs[opts.state], opts.state
  end
  local ratio = {} -- amplitude of each state per unit amplitude of u
  if type(qabs) == "table" then
    for k, v in pairs(qabs) do ratio[k] = v / s end
  end
  local cr, ci = c1r / (s * s), c1i / (s * s)
  local cabs = sqrt(cr * cr + ci * ci)
  local tol = opts.tol or 1e-12
  local allow_neg = opts.allow_negative and true or false

  local function entry(t)
    t.form = form
    t.omega, t.p_c, t.param = w, nf.p_c, nf.param
    t.mu1, t.delta1 = 2 * lr, li / w
    t.scale, t.state, t.amp_ratio, t.names = s, state, ratio, nf.names
    t.c = core.complex(cr, ci)
    t.kind = nf.kind or (cr < 0 and "supercritical" or "subcritical")
    return t
  end

  local out = {}
  if form == "vdp_duffing" then
    local taus = opts.tau
    if type(taus) == "number" then taus = { taus } end
    if type(taus) ~= "table" or #taus == 0 then
      error(fn .. ": form 'vdp_duffing' is a one-parameter family: give option 'tau' (a delay or a list)", 2)
    end
    for _, tau in ipairs(taus) do
      if type(tau) ~= "number" or tau <= 0 then error(fn .. ": option 'tau' must list positive delays", 2) end
      local h = w * tau / 2
      local sh = sin(h)
      if abs(sh) < 1e-8 then
        local e = entry { tau = tau, m = math.floor(tau / period + 0.5), feasible = false }
        e.reason = string.format("tau = %.6g is a multiple of the period %.6g: the delayed Duffing term has no resonant part, Im c cannot be matched", tau, period)
        out[#out + 1] = e
      else
        -- Im c = -(12 Gamma / omega) sin^4(theta/2);  Re c = -rho/2 - Im c cot(theta/2)
        local G = -w * ci / (12 * sh ^ 4)
        local R = -2 * (cr + ci * cos(h) / sh)
        local e = entry { tau = tau, m = math.floor(tau / period), Gamma = G, rho = R, feasible = true }
        if R <= 0 and not allow_neg then
          e.feasible = false
          e.reason = string.format("wrong sign: rho = %.6g <= 0 (negative nonlinear damping; feasible where Re c + Im c cot(omega tau/2) < 0)", R)
        end
        out[#out + 1] = e
      end
    end
    return out
  end

  local tau_max = check.number(fn, opts.tau_max or period, "tau_max", { positive = true })
  -- every branch theta_b + 2 pi m up to tau_max is listed: bound their number
  if tau_max / period > MAX_BRANCHES then
    error(string.format("%s: option 'tau_max' = %.6g asks for about %.3g branches of tau (one per period %.6g), more than the limit %d",
      fn, tau_max, tau_max / period, period, MAX_BRANCHES), 2)
  end

  -- base solutions theta_b in (0, 2 pi]; every theta_b + 2 pi m is one too (c is 2 pi periodic)
  local bases, fail = {}, nil
  if form == "duffing" then
    -- (12 Gamma / omega) sin^3(theta/2) e^{-i theta/2} = c: e^{-i theta/2} parallel to c
    if cabs == 0 or abs(ci) <= tol * cabs then
      fail = "no real solution: c is real, which needs sin(omega tau / 2) = 0 (Gamma infinite)"
    else
      local phi = wrap(-atan(ci, cr), pi) -- theta/2 = phi mod pi, phi in (0, pi)
      bases[1] = 2 * phi
    end
  else -- vdp: c = -(rho/2) Theta(theta): arg Theta = arg(-c) mod pi; Im Theta/Re Theta = -sin/(2 + cos)
    if cabs == 0 or abs(cr) <= tol * cabs then
      fail = "no real solution: Re c = 0, but Re Theta > 0 for every tau with Theta != 0"
    else
      local r = ci / cr -- -sin(theta) / (2 + cos(theta)) = r  <=>  sin(theta) + r cos(theta) = -2 r
      local R = sqrt(1 + r * r)
      if 2 * abs(r) > R * (1 + 1e-15) then
        fail = string.format("no real solution: |Im c / Re c| = %.6g > 1/sqrt(3) = %.6g, the range of |Im Theta / Re Theta|", abs(r), 1 / sqrt(3))
      else
        local psi = atan(r)
        local a = asin(math.max(-1, math.min(1, -2 * r / R)))
        for _, th in ipairs { a - psi, pi - a - psi } do
          th = wrap(th, 2 * pi)
          if th < 1e-9 or th > 2 * pi - 1e-9 then th = 2 * pi end -- theta = 0: Theta = 0, not a solution
          local tr = theta_coef(th)
          if tr > 1e-12 then
            local dup = false
            for _, b in ipairs(bases) do if abs(b - th) < 1e-12 then dup = true end end
            if not dup then bases[#bases + 1] = th end
          end
        end
        table.sort(bases)
        if #bases == 0 then fail = "no real solution: only theta = 0 (mod 2 pi), where Theta = 0" end
      end
    end
  end
  if fail then
    out[1] = entry { feasible = false, reason = fail }
    return out
  end

  for m = 0, math.huge do
    local any = false
    for _, tb in ipairs(bases) do
      local th = tb + 2 * pi * m
      local tau = th / w
      if tau <= tau_max * (1 + 1e-14) then
        any = true
        local e = entry { tau = tau, m = m, tau0 = tb / w, period = period, feasible = true }
        if form == "duffing" then
          local a, b = duff_coef(th, w)
          e.Gamma = (cr * a + ci * b) / (a * a + b * b) -- the real multiple (exact when parallel)
        else
          local a, b = theta_coef(th)
          e.rho = -2 * (cr * a + ci * b) / (a * a + b * b)
          if e.rho <= 0 and not allow_neg then
            e.feasible = false
            e.reason = string.format("wrong sign: rho = %.6g <= 0 (Re c > 0, subcritical: Re Theta >= 0 forces rho = -2 Re c / Re Theta)", e.rho)
          end
        end
        out[#out + 1] = e
      end
    end
    if not any then break end
  end
  if #out == 0 then
    out[1] = entry { feasible = false, tau0 = bases[1] / w, period = period,
      reason = string.format("no solution in (0, tau_max = %.6g]: the first is tau = %.6g", tau_max, bases[1] / w) }
  end
  return out
end

local function rom_coefs(rom, U, fn)
  if type(rom) ~= "table" or not forms[rom.form] then
    error(fn .. ": bad argument #1: a ROM (an entry of wagner.nform.delay_rom) expected", 3)
  end
  if rom.feasible == false then error(fn .. ": the ROM is infeasible: " .. tostring(rom.reason), 3) end
  if type(U) ~= "number" then error(fn .. ": bad argument #2: the parameter value U must be a number", 3) end
  local dU = U - (rom.p_c or 0)
  local mu = (rom.mu1 or 0) * dU
  local Om = rom.omega * (1 + (rom.delta1 or 0) * dU)
  local G = rom.form ~= "vdp" and rom.Gamma or 0
  local R = rom.form ~= "duffing" and rom.rho or 0
  if type(rom.tau) ~= "number" or rom.tau <= 0 then error(fn .. ": rom.tau must be a positive delay", 3) end
  return dU, mu, Om, G, R
end

-- the leading-order cycle of the ROM (its own normal form): amplitude of u and frequency
local function nf_cycle(rom, dU)
  local n = M.delay_rom_normal_form(rom)
  local mu = (rom.mu1 or 0) * dU
  if n.c_re == 0 then return nil end
  local A2 = -(mu / 2) / n.c_re -- |A|^2
  if A2 <= 0 then return nil end
  return 2 * sqrt(A2), rom.omega * (1 + (rom.delta1 or 0) * dU) + n.c_im * A2
end

--- The wagner.ode.dde problem of a ROM at parameter U.
function M.delay_rom_dde(rom, U, opts)
  local fn = "wagner.nform.delay_rom_dde"
  opts = opts or {}
  check.options(fn, opts, 3)
  local dU, mu, Om, G, R = rom_coefs(rom, U, fn)
  local Om2 = Om * Om
  local form = rom.form
  local dx = { 0, 0 }
  local f
  if form == "duffing" then
    f = function(_, x, xd)
      local u, v = x[1], x[2]
      local d = u - xd[1][1]
      dx[1], dx[2] = v, -Om2 * u + mu * v + G * d * d * d
      return dx
    end
  elseif form == "vdp" then
    f = function(_, x, xd)
      local u, v = x[1], x[2]
      local d = u - xd[1][1]
      dx[1], dx[2] = v, -Om2 * u + mu * v - R * v * d * d
      return dx
    end
  else
    f = function(_, x, xd)
      local u, v = x[1], x[2]
      local d = u - xd[1][1]
      dx[1], dx[2] = v, -Om2 * u + mu * v - R * u * u * v + G * d * d * d
      return dx
    end
  end
  local a0 = opts.a0
  if a0 == nil then
    a0 = nf_cycle(rom, dU)
    if a0 == nil then
      error(fn .. string.format(": no normal-form cycle at U = %.10g to start from: give option 'a0'", U), 2)
    end
  end
  local hist = opts.history or function(t)
    return { a0 * cos(Om * t), -a0 * Om * sin(Om * t) }
  end
  local t = opts.t or 100 * 2 * pi / rom.omega
  if type(t) == "number" then t = { 0, t } end
  return {
    nx = 2, delays = { rom.tau }, f = f, history = hist, t = t,
    rtol = opts.rtol or 1e-9, atol = opts.atol or 1e-12 * math.max(a0, 1e-300),
    dt = opts.dt or 2 * pi / Om / 40, hmax = opts.hmax, names = { "u", "u_dot" },
  }
end

--- The LCO amplitude of a ROM at U by integrating its DDE.
function M.delay_rom_simulate(rom, U, opts)
  local fn = "wagner.nform.delay_rom_simulate"
  opts = opts or {}
  check.options(fn, opts, 3, { "t", "a0", "rtol", "atol", "dt", "ntc", "window", "tol", "history", "hmax" })
  local dU, mu = rom_coefs(rom, U, fn)
  local a_nf, w_nf = nf_cycle(rom, dU)
  local T = 2 * pi / rom.omega
  -- the cycle attracts at rate |mu| (a' = (mu/2) a + (c/4) a^3 linearised at the cycle): ntc
  -- time constants from the normal-form amplitude, then a window of whole cycles
  local window = (opts.window or 10) * T
  local t1 = opts.t
  if t1 == nil then
    t1 = (opts.ntc or 10) / math.max(abs(mu), 1e-12) + window
    t1 = math.min(math.max(t1, 40 * T), 1e5 * T)
  end
  local prob = M.delay_rom_dde(rom, U, { a0 = opts.a0 or a_nf, t = t1, rtol = opts.rtol, atol = opts.atol,
                                         dt = opts.dt, history = opts.history, hmax = opts.hmax })
  local tr = core.ode.dde(prob)
  local r = tr:lco { t_skip = t1 - window, state = 1, tol = opts.tol or 1e-6 }
  -- the last cycle's interpolated peak and trough (a converged cycle; the window's amp, taken over
  -- whole cycles since the LCO extraction was fixed, agrees with it to about 1e-7 here)
  local a = r.amp[1]
  if r.peaks and #r.peaks > 0 and r.troughs and #r.troughs > 0 then
    a = 0.5 * (r.peaks[#r.peaks] - r.troughs[#r.troughs])
  end
  local amp = {}
  for k, v in pairs(rom.amp_ratio or {}) do amp[k] = a * v end
  return a, {
    kind = r.kind, reason = r.reason, a = a, amp = amp, period = r.period, omega = r.omega,
    a_nf = a_nf, omega_nf = w_nf, t = t1, lco = r, mu = mu, dU = dU,
  }
end

return M
