-- Benchmark: time integration of the Lee airfoil with cubic pitch stiffness (Dimitriadis 2008 Sec. V,
-- beta_alpha = 80) at U*/U*_L = 1.6 for 200 nondimensional periods, Wagner against SciPy.
--
--   wagner scripts/bench/lee_sim.lua [--json] [--quick]
--
-- The system: the 8-state Lee model (Wagner aerodynamics, Jones' two lags) with the force
-- -80 K_alpha alpha^3 in pitch, x' = A x + g (-k3 alpha^3), g the pitch column of the model's
-- force input matrix. Time is omega_alpha t; "200 nondimensional periods" is 200 periods of
-- the uncoupled pitch frequency, t_end = 400 pi (about 143 LCO cycles of period 8.78 at this speed).
-- Start: alpha = 0.1 rad, everything else 0.
-- Both sides: Dormand-Prince 8(5,3) with rtol = 1e-9, atol = 1e-12, no dense output, only the
-- end state kept. Wagner: wagner.ode.solve(method = "dop853") on the composed system (C vector
-- field, analytic Jacobian unused by an explicit method). SciPy: solve_ivp(method = "DOP853")
-- on the very same A, g and k3 (written to a JSON file that scripts/bench/lee_sim_scipy.py
-- reads), with a numpy right-hand side A @ x + g * (-k3 * x[1]**3). Wall time
-- (CLOCK_MONOTONIC / time.perf_counter), best of 3 runs each (best of 1 with --quick).
-- The end states are compared, so both sides solve the same problem.
--
-- JSON keys: wagner_seconds, scipy_seconds, speedup (scipy / wagner), rhs_evals (Wagner's
-- f-evaluations), scipy_rhs_evals, wagner_steps, scipy_steps, end_state_diff (max abs
-- difference of the end states), t_end, U_ratio. Without python3-scipy the SciPy figures are
-- absent and the script says so.
local wg = require "wagner"
local cli = require "wagner.cli"

local opts = cli.parse(arg, "usage: wagner scripts/bench/lee_sim.lua [--json] [--quick]", { quick = true })
local runs = opts.quick and 1 or 3

local sec = wg.model.section(wg.data.load("lee_airfoil"))
local lin = wg.flutter.p(sec, { V = wg.linspace(5, 7.5, 26) })
local UL = lin.flutter[1].V
local U = 1.6 * UL
local beta = 80
local sys = wg.system(sec, { U = U, elements = { wg.nl.cubic { dof = "alpha", k3 = beta, relative = true } } })
local t_end = 200 * 2 * math.pi
local x0 = { alpha = 0.1 }
local rtol, atol = 1e-9, 1e-12

-- Wagner
local best, tr = math.huge, nil
for _ = 1, runs do
  local t0 = wg.walltime()
  tr = wg.ode.solve(sys, { x0 = x0, t = t_end, method = "dop853", rtol = rtol, atol = atol,
                           tout = { t_end }, progress = false })
  best = math.min(best, wg.walltime() - t0)
end
local st = tr:stats()
local _, xw = tr:last()

-- SciPy on the same equations
local A = sec:A(U)
local G = sec:G(U)
local _, _, K = sec:matrices()
local nx = A:size()
local input = { A = {}, g = {}, alpha_index = 1, k3 = beta * K(2, 2), x0 = {}, t_end = t_end,
                rtol = rtol, atol = atol, method = "DOP853", runs = runs }
for i = 1, nx do
  local row = {}
  for j = 1, nx do row[j] = A(i, j) end
  input.A[i] = row
  input.g[i] = G(i, 2)
  input.x0[i] = 0
end
input.x0[2] = 0.1
local src = os.getenv("WG_SOURCE_DIR") or (arg and arg[0] and arg[0]:match("^(.*)/scripts/bench/") ) or "."
local jpath = os.tmpname()
local f = assert(io.open(jpath, "w"))
f:write(wg.json.encode(input))
f:close()
local py = "/usr/bin/python3"
local p = io.popen(string.format("%s '%s/scripts/bench/lee_sim_scipy.py' '%s' 2>/dev/null", py, src, jpath))
local out = p:read("a")
p:close()
os.remove(jpath)
local sp = out and wg.json.decode(out:match("([^\n]*)\n*$") or "") or nil
if type(sp) ~= "table" or sp.scipy_seconds == nil then sp = nil end

print(string.format("Lee airfoil, cubic pitch stiffness beta = %g, U*/U*_L = 1.6 (U*_L = %.5f), t = 0 .. %.2f (200 pitch periods)",
  beta, UL, t_end))
print(string.format("DOP853, rtol = %g, atol = %g, best of %d", rtol, atol, runs))
print(string.format("  Wagner: %.4f s, %d steps, %d f-evaluations", best, st.steps, st.fevals))
local result = { wagner_seconds = best, rhs_evals = st.fevals, wagner_steps = st.steps,
                 t_end = t_end, U_ratio = 1.6 }
if sp then
  local diff = 0
  for i = 1, nx do diff = math.max(diff, math.abs(xw(i) - sp.x_end[i])) end
  print(string.format("  SciPy:  %.4f s, %d steps, %d f-evaluations", sp.scipy_seconds, sp.nsteps, sp.nfev))
  print(string.format("  speed-up (SciPy / Wagner) = %.1f; end states differ by %.2e", sp.scipy_seconds / best, diff))
  result.scipy_seconds = sp.scipy_seconds
  result.speedup = sp.scipy_seconds / best
  result.scipy_rhs_evals = sp.nfev
  result.scipy_steps = sp.nsteps
  result.end_state_diff = diff
else
  print("  SciPy: not available (" .. tostring(out):gsub("\n", " "):sub(1, 200) .. "); install python3-scipy")
end
cli.finish(opts, result)
