-- Reference entries for nonlinear elements and first-order systems.
local channel = [[The channel: dof = a coordinate number (1-based) or a name the model gives its
coordinate ("h", "alpha", "beta" for sections and NATA, "h", "theta" for BACT, a modal model's
mode names and an RFA model's those of its base, "q1", "q2", ... otherwise), or a = {weights} for a linear combination of the
model's coordinates u = a . eta (the aileron of Dimitriadis 2008 Eq. 53: the difference of two nodal
rotations mapped through the modal matrix). The element adds the generalized force -F w to the
equations of motion, w = a unless w = {...} is given. Springs (poly, cubic, freeplay, pwl)
also take: k_lin (default 0), the linear stiffness on the channel that the model already has,
subtracted so that the element's law is the total; relative = true (also for boucwen), which
makes the stiffness-like coefficients multiples of the model's linear stiffness a^T K a (Lee's
beta_alpha: k3 = 80 with relative = true); offset, which shifts the law: F(u - offset). name
(default the kind; "cubic" for wagner.nl.cubic) names the element's parameters in the system
("cubic.k3", "freeplay.offset").]]

return {
  { name = "wagner.nl.poly", sig = "e = wagner.nl.poly{dof | a, k = {k1, k2, ...} | k1 =, ..., k9 =, relative =, offset =, k_lin =, w =, name =}",
    summary = "A polynomial spring F = sum_j k_j (u - offset)^j - k_lin u, of any order up to 9.",
    text = channel },
  { name = "wagner.nl.cubic", sig = "e = wagner.nl.cubic{dof | a, k3 =, k1 =, relative =, ...}",
    summary = "A cubic spring F = k1 u + k3 u^3 (the poly element of order 3).", text = channel },
  { name = "wagner.nl.freeplay", sig = "e = wagner.nl.freeplay{dof | a, delta =, K =, offset =, k_lin =, relative =, ...}",
    summary = "Freeplay (Dimitriadis 2008 Eq. 54): F = K (u - offset - delta) above the gap, K (u - offset + delta) below, 0 inside; delta is half the gap.",
    text = [[Two switching functions u - offset -/+ delta: integrators stop on them and restart, so the
kinks are resolved to the event tolerance. To model freeplay in a spring the model already has
(a section's pitch spring), give k_lin = that stiffness (or relative = true, K = 1, k_lin = 1),
so the total restoring force is the freeplay law.
]] .. channel },
  { name = "wagner.nl.pwl", sig = "e = wagner.nl.pwl{dof | a, breakpoints = {b1, ...}, slopes = {s0, ..., s_nb}, f1 =, k_lin =, relative =, ...}",
    summary = "A continuous piecewise-linear stiffness: slope s_i between breakpoints, F(b1) = f1 (bilinear, preloaded, any breakpoints).",
    text = "One switching function u - b_i per breakpoint.\n" .. channel },
  { name = "wagner.nl.friction", sig = "e = wagner.nl.friction{dof | a, Fc =, vs =, w =, name =}",
    summary = "Coulomb friction on the channel's rate v = a . eta': F = Fc tanh(v / vs), or Fc sign(v) with a switching function when vs = 0.",
    text = [[The smoothed law (vs > 0) is what continuation needs; the sign law may chatter at
sticking, which the integrators do not resolve (no Filippov sliding mode).]] },
  { name = "wagner.nl.boucwen", sig = "e = wagner.nl.boucwen{dof | a, k =, alpha = 0.5, A = 1, beta = 0.5, gamma = 0.5, n = 1, relative =, ...}",
    summary = "Bouc-Wen hysteresis with memory: F = alpha k u + (1 - alpha) k z, z' = v (A - (beta sign(v z) + gamma) |z|^n).",
    text = "The hysteretic variable z is one more state of the system (named '<name>.z1').\n" .. channel },
  { name = "wagner.nl.stall", sig = "e = wagner.nl.stall{a =, d =, w =, c2 =, c3 =, ..., name =}",
    summary = "A stall polynomial in the effective angle of attack (Abdelkefi & Ghommem 2013 Eqs. 2-4): F = rho U^2 sum_j c_j u^j, u = a . eta + (d . eta') / U.",
    text = [[For the NATA model u = alpha + h'/U + (1/2 - a) b alpha'/U, so a = {0, 1} and
d = {1, (0.5 - a) b}; w holds the lift and moment directions per unit rho U^2 (the model's own
linear aerodynamics already carry the linear term, so c2, c3, ... are the nonlinear part:
for L = rho U^2 b c_la (a_eff - c_s a_eff^3) the cubic part is c3 = -c_s with
w = {b c_la s, -b^2 c_ma s} in the NATA sign convention, s the span factor).]] },
  { name = "wagner.nl.nata_stall", sig = "e = wagner.nl.nata_stall{params =, c_s =, name = \"stall\"}",
    summary = "The cubic stall part of the NATA loads (Abdelkefi & Ghommem 2013 Eqs. 2-4) for the NATA model built from the same params table.",
    text = [[L = rho U^2 b s c_la (a_eff - c_s a_eff^3), M = rho U^2 b^2 s c_ma (a_eff - c_s a_eff^3),
a_eff = alpha + h'/U + (1/2 - a) b alpha'/U; the model carries the linear part, the element
the cubic one: a stall element with a = {0, 1}, d = {1, (1/2 - a) b}, w = {-b s c_la,
b^2 s c_ma} and c3 = c_s (s = params.span, default 1). The seed's table lacks c_s
(models/nata.lua).]] },
  { name = "Element:kind", sig = "e:kind()", summary = "The element's kind: \"poly\", \"freeplay\", \"pwl\", \"friction\", \"boucwen\" or \"stall\".", text = "" },
  { name = "Element:params", sig = "t = e:params()", summary = "Its named coefficients and their values (k3, K, delta, Fc, ...).", text = "" },
  { name = "Element:force", sig = "F, d = e:force(u [, v [, z [, U [, rho]]]])",
    summary = "The law on its own channel and its derivatives d = {Fu, Fv, Fz, Z, Zu, Zv, Zz} (relative coefficients unscaled).", text = "" },
  { name = "Element:__tostring", sig = "print(e)", summary = "Kind, name and coefficients.", text = "" },

  { name = "wagner.system", sig = "sys = wagner.system(model, {elements =, U =, rho =, mach =}) | wagner.system{nx =, f =, jac =, params =, names =, n2 =, name =}",
    summary = "A first-order system x' = f(x; p): a model composed with nonlinear elements (in C), or a Lua vector field.",
    text = [[Composed: x = (eta, eta', aerodynamic lag states, element states); f = A(U, rho, Mach) x +
G sum_e f_e(x), with G the model's force input matrix (docs/methods/nonlinear.md). The
Jacobian is analytic; parameters are U, rho, mach, q (= rho U^2 / 2, derived: setting q moves
U at fixed rho; df/dq = df/dU / (rho U)), the model's named fields (sections: mu,
a, x_alpha, r_alpha, omega_ratio, zeta_h, zeta_alpha and, with a flap, c, x_beta, r_beta,
omega_beta_ratio, zeta_beta; NATA and BACT: their constructor fields) and every element
coefficient as "<name>.<coef>". Setting a model field moves the system to its own variant of
the model (the model you passed is not changed); df/d(field) is by central differences. The elements of Model:add come first, then opts.elements. The model must
have a time-domain form (a section with aero = "wagner" or "quasi-steady", NATA, BACT, a
polynomial model, an RFA model). Nondimensional sections run in time omega_alpha t with U the
reduced speed U* (Lee's time U t / b is omega_alpha t times U*).
Lua: f(t, x, p) returns dx/dt (a list or vector); x is a table reused between calls (copy it
to keep it), p the parameter table. jac(t, x, p) (optional) returns an nx x nx Matrix or a list
of rows; without it the Jacobian is by forward differences. A Lua vector field is about 16
times slower than a composed system on the Lee airfoil (docs/performance.md); use it to
prototype.]] },
  { name = "Model:system", sig = "sys = model:system{elements =, U =, rho =, mach =}", summary = "The same as wagner.system(model, opts).", text = "" },
  { name = "Model:add", sig = "model:add(e1, e2, ...)", summary = "Attaches nonlinear elements that every system of this model carries; returns the model.", text = "" },
  { name = "Model:elements", sig = "list = model:elements()", summary = "The elements attached with Model:add.", text = "" },
  { name = "System:size", sig = "nx, np, nsw = sys:size()", summary = "States, parameters and switching functions.", text = "" },
  { name = "System:names", sig = "list = sys:names()", summary = "State names: the model's coordinates and their rates (h, alpha, h_dot, alpha_dot; a modal model's mode names, q1.. when unnamed), aero1, ..., <element>.z1.", text = "" },
  { name = "System:params", sig = "names, values = sys:params()", summary = "The parameter names in order, and a table name -> value.", text = "" },
  { name = "System:get", sig = "v = sys:get(name)", summary = "A parameter's value.", text = "" },
  { name = "System:set", sig = "sys:set(name, value) | sys:set{name = value, ...}",
    summary = "Sets parameters (U, rho, mach, model fields such as mu, element coefficients); \"q\" sets U from q = rho U^2/2. Returns the system.", text = "" },
  { name = "System:f", sig = "dx = sys:f(x [, t])", summary = "The vector field at a state (a vector, list or table of named states).", text = "" },
  { name = "System:jac", sig = "J = sys:jac(x [, t])", summary = "The Jacobian df/dx (analytic, or forward differences for a Lua system without jac).", text = "" },
  { name = "System:jac_fd", sig = "J = sys:jac_fd(x [, t])", summary = "The forward-difference Jacobian (the check for the analytic one).", text = "" },
  { name = "System:dfdp", sig = "v = sys:dfdp(x, name [, t])", summary = "The derivative of f with respect to a parameter.", text = "" },
  { name = "System:switching", sig = "g = sys:switching(x [, t])", summary = "The values of the switching functions (freeplay gap edges, breakpoints).", text = "" },
  { name = "System:state", sig = "x = sys:state{alpha = 0.1, ...} | sys:state(list)", summary = "A state vector from named values (others 0) or a list.", text = "" },
  { name = "System:close", sig = "sys:close()", summary = "Frees the system now (safe to call twice).", text = "" },
  { name = "System:__tostring", sig = "print(sys)", summary = "Size, switching functions and parameter values.", text = "" },
}
