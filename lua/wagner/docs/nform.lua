-- Reference entries for the Hopf normal forms (wagner.nform; engine/nform/nform.c).
return {
  { name = "wagner.nform.hopf", sig = "nf = wagner.nform.hopf(sys, hopf)",
    summary = "The normal form w' = lambda(p) w + c1 w|w|^2 at a Hopf point of any system (hopf from wagner.cont.hopf): eigenvectors, dlambda/dp, the cubic coefficient c1 with its center-manifold terms, super/subcritical.",
    text = [[Normalisation: A q = i omega q with |q| = 1, A^T p = -i omega p with <p, q> = conj(p).q = 1,
x = x_E + w q + conj(w q) + (1/2) h20 w^2 + h11 |w|^2 + ... (Kuznetsov's projection method).
Fields: param, p (the parameter at the Hopf point; p_c is the same, kept), omega (rad per unit time), period, x (the
equilibrium, refined by Newton), xp (dx_E/dp), dlambda (Complex: d lambda/dp of the critical
eigenvalue, including the equilibrium's motion), dlambda_shift (the part due to x_E moving),
c1 (Complex), c1_cubic (its part (1/2) <p, C(q,q,conj q)>; the rest is the quadratic terms'
center-manifold contribution), c1_err (a conservative estimate of c1's difference error), Ne
(Abdelkefi & Ghommem's (2013) N_e of Eq. 16, equal to c1 in this normalisation), l1 (Re c1 / omega, as
wagner.cont.hopf's l1), kind ("supercritical": Re c1 < 0, "subcritical", or "degenerate" when
|Re c1| <= c1_err), re_lambda (Re of the critical eigenvalue at p_c: the Hopf residual), q =
{re =, im =, abs = {per state}}, left = {re =, im =} (p), h20 = {re =, im =}, h11, names (the
state names). Fifth order (nil when not available: a switching surface near x_E, a resonance):
c2 (Complex: w' = lambda w + c1 w|w|^2 + c2 w|w|^4, with <p, h21> = 0), c2_err, l2 (Re c2 /
omega), d2lambda (d^2 lambda/dp^2), dc1 (dc1/dp), dq (dq/dp, {re =, im =}), h30, h21, h40, h31
({re =, im =}), h22, rho5 (the radius in w of the circles on which f is sampled for them); the
map is x = x_E + w q + (1/2) h20 w^2 + h11 |w|^2 + (1/6) h30 w^3 + (1/2) h21 w^2 conj w + (1/24)
h40 w^4 + (1/6) h31 w^3 conj w + conj(...) + (1/4) h22 |w|^4. B and C are fourth-order central differences of the Jacobian with a Richardson
step; exact up to rounding for polynomial nonlinearities. The system's parameter is restored.
A switching surface (freeplay, ...) within reach of the difference stencils is refused.
See docs/methods/normal-forms.md.]] },
  { name = "wagner.nform.amplitude", sig = "c = wagner.nform.amplitude(nf, p [, {order = 3 | 5, system = sys}])  -- or nil, message",
    summary = "The cycle the normal form predicts at parameter p: c.r (|w|), c.omega, c.period, c.order, c.amp (per state, by index and name, half peak-to-peak). order = 3 (default): the leading order of Abdelkefi & Ghommem 2013 Eqs. 18-21; order = 5: to fifth order, relative error O((p - p_c)^2).",
    text = [[order = 3: r^2 = -Re(dlambda) (p - p_c) / Re(c1), amp = 2 r |q_i|; omega(p) = omega + (Im dlambda -
Re dlambda Im c1 / Re c1) (p - p_c). Relative error O(p - p_c) (NATA: 1.2 eps pitch, 1.8 eps
plunge, eps = p/p_c - 1).
order = 5: lambda(p) to second order in p - p_c, c1(p) to first, c2, q(p) = q + dq (p - p_c);
r^2 the root of Re c2 r^4 + Re c1(p) r^2 + Re lambda(p) = 0 that tends to the leading one; omega =
Im lambda(p) + Im c1(p) r^2 + Im c2 r^4; amp = (max - min)/2 over a period of x(theta) with the
map to fourth order in w (see wagner.nform.hopf), as shooting measures Branch amplitudes.
With system = sys (the system of nf; order = 5 only) the fifth-order normal form is computed
at p itself instead (exact lambda(p), c1(p), c2(p), q(p): about 900 evaluations of f); also
O((p - p_c)^2), with other constants. Returns nil and a message where there is no cycle (the
other side of p_c, beyond the quintic fold), for a degenerate normal form, or (order = 5)
when nf has no fifth-order terms. See docs/methods/normal-forms.md, "Beyond leading order".]] },
  { name = "NormalForm:__tostring", sig = "print(nf)",
    summary = "Kind, parameter and p_c, omega, c1, l1 and dlambda on one line (the nf table of wagner.nform.hopf carries the metatable wagner.NormalForm for this only).", text = "" },
  { name = "wagner.nform.delay_rom", sig = "list = wagner.nform.delay_rom(nf, {form = \"duffing\" | \"vdp\" | \"vdp_duffing\", tau_max =, tau =, state =, scale =, allow_negative =})",
    summary = "Identifies the parameters of a time-delay self-excited oscillator (Abdelkefi & Ghommem 2013 Eqs. 22, 33, 37) by matching its normal form to nf's: one entry per solution tau, infeasible matches flagged.",
    text = [[The forms (dU = U - U_f, mu = mu1 dU, delta = delta1 dU, Omega = omega_f (1 + delta),
u_tau = u(t - tau)): "duffing" u'' + Omega^2 u = mu u' + Gamma (u - u_tau)^3; "vdp" u'' + Omega^2 u
= mu u' - rho u' (u - u_tau)^2; "vdp_duffing" u'' + Omega^2 u = mu u' - rho u^2 u' + Gamma (u -
u_tau)^3. Matched: mu1 = 2 Re dlambda, delta1 = Im dlambda / omega, and the cubic coefficient c =
c1 / s^2 (s = |q_state| when u models that state, state = "alpha"; scale = s directly; default
s = 1, u = 2 Re w). "duffing": one tau per period 2 pi/omega (all in (0, tau_max], default one
period), Gamma the same on each; "vdp": two per period where |Im c / Re c| <= 1/sqrt(3);
"vdp_duffing": a one-parameter family, give tau (a delay or a list) and get rho, Gamma. Entries:
form, tau, m (branch: tau = tau0 + m period), Gamma, rho, mu1, delta1, omega, p_c, scale, state,
amp_ratio (per state: amplitude per unit amplitude of u), c (the matched coefficient), feasible,
reason (why not: "no real solution ...", "wrong sign: rho <= 0 ..." unless allow_negative, tau
a multiple of the period). See docs/methods/delay-roms.md.]] },
  { name = "wagner.nform.delay_rom_normal_form", sig = "n = wagner.nform.delay_rom_normal_form(rom)",
    summary = "The normal form A' = (mu/2 + i omega delta) A + c A^2 conj(A) of a ROM (an entry of delay_rom, or a table with form, omega, tau, Gamma, rho, mu1, delta1, p_c), by the multiple-scales formulas.",
    text = [[c = (12 Gamma/omega) sin^3(theta/2) e^{-i theta/2} (delayed Duffing) - (rho/2)(3 - 2 e^{i theta} -
e^{-2 i theta}) (delayed van der Pol) - rho/2 (van der Pol), theta = omega tau. Fields: c (Complex),
c_re, c_im, dlambda (Complex mu1/2 + i omega delta1), omega, p_c, kind.]] },
  { name = "wagner.nform.delay_rom_dde", sig = "prob = wagner.nform.delay_rom_dde(rom, U [, {t =, a0 =, history =, rtol =, atol =, dt =, hmax =}])",
    summary = "The wagner.ode.dde problem table of a ROM at parameter U: states (u, u'), one delay tau; the history a0 cos(Omega t) with a0 the normal-form amplitude unless given.",
    text = [[Defaults: t = 100 periods, rtol = 1e-9, atol = 1e-12 a0, dt = period/40. Pass the table to
wagner.ode.dde (extra fields may be added first).]] },
  { name = "wagner.nform.delay_rom_simulate", sig = "a, info = wagner.nform.delay_rom_simulate(rom, U [, {ntc =, window =, t =, a0 =, history =, rtol =, atol =, hmax =, dt =, tol =}])",
    summary = "The LCO amplitude of u (half peak-to-peak) at U from a DDE integration of the ROM, with info.amp per state (a amp_ratio), period, omega, kind and the ROM's normal-form prediction a_nf.",
    text = [[Starts from the normal-form cycle and integrates ntc = 10 time constants 1/|mu| (the cycle
attracts at rate mu) plus a window of 10 periods, analysed by Trajectory:lco; a is the last
cycle's interpolated peak minus trough over 2. info: a, amp, period, omega, kind, reason, a_nf,
omega_nf, t, lco (the Trajectory:lco record), mu, dU.]] },
}
