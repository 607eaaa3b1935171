-- Benchmark: the cost of a Lua-defined vector field against the composed C system for the same
-- equations, on the same integrator, in the same run.
--
--   wagner scripts/bench/lua_system.lua [--json] [--quick]
--
-- The equations are those of scripts/bench/lee_sim.lua: the 8-state Lee airfoil (Wagner
-- aerodynamics, Jones' two lags) with the cubic pitch force -k3 alpha^3, k3 = 80 K_alpha
-- (Dimitriadis 2008 Sec. V, beta_alpha = 80), at U*/U*_L = 1.6, from alpha = 0.1 rad.
--   C:   wagner.system(sec, {U =, elements = {wagner.nl.cubic{dof = "alpha", k3 = 80,
--        relative = true}}}), the composed system (vector field in C).
--   Lua: wagner.system{nx = 8, f = ...} with f(t, x) = A x + g (-k3 x[2]^3), A = sec:A(U),
--        g = the pitch column of sec:G(U), k3 = 80 K(2, 2) from sec:matrices(); A x by plain Lua
--        loops over a row-major table built once, into an output table reused between calls
--        (the fastest way to write it in Lua; a fresh table per call costs about 10% more).
-- Both: method = "dop853", rtol = 1e-9, atol = 1e-12, output only at t_end, over 100 periods of
-- the uncoupled pitch frequency (t_end = 200 pi in omega_alpha t); --quick: 20 periods.
-- Timing: wall time (wagner.walltime, CLOCK_MONOTONIC), best of 3 runs each after one untimed
-- warm-up run (the C side takes only milliseconds, so a cold first run would dominate it).
-- The end states are compared, so both sides solve the same problem.
--
-- JSON keys: c_seconds, lua_seconds, ratio (lua / c), c_fevals, lua_fevals, c_steps, lua_steps,
-- end_state_diff (max abs difference of the end states), t_end, periods, runs.
local wg = require "wagner"
local cli = require "wagner.cli"

local opts = cli.parse(arg, "usage: wagner scripts/bench/lua_system.lua [--json] [--quick]", { quick = true })
local runs = 3
local periods = opts.quick and 20 or 100

local sec = wg.model.section(wg.data.load("lee_airfoil"))
local lin = wg.flutter.p(sec, { V = wg.linspace(5, 7.5, 26) })
local UL = lin.flutter[1].V
local U = 1.6 * UL
local beta = 80
local t_end = periods * 2 * math.pi
local rtol, atol = 1e-9, 1e-12

-- the composed C system
local csys = wg.system(sec, { U = U, elements = { wg.nl.cubic { dof = "alpha", k3 = beta, relative = true } } })
local nx = csys:size()

-- the same equations as a Lua vector field
local A, G = sec:A(U), sec:G(U)
local _, _, K = sec:matrices()
local k3 = beta * K(2, 2)
local a, g = {}, {}
for i = 1, nx do
  g[i] = G(i, 2)
  for j = 1, nx do a[(i - 1) * nx + j] = A(i, j) end
end
local out = {}
local lsys = wg.system {
  nx = nx, names = csys:names(), name = "lee cubic (Lua)",
  f = function(_, x)
    local fa = -k3 * x[2] * x[2] * x[2]
    local r = 0
    for i = 1, nx do
      local s = g[i] * fa
      for j = 1, nx do s = s + a[r + j] * x[j] end
      out[i] = s
      r = r + nx
    end
    return out
  end,
}

local x0 = { alpha = 0.1 }
local function run(sys)
  local best, tr = math.huge, nil
  for r = 0, runs do
    local t0 = wg.walltime()
    tr = wg.ode.solve(sys, { x0 = x0, t = t_end, method = "dop853", rtol = rtol, atol = atol,
                             tout = { t_end }, progress = false })
    if r > 0 then best = math.min(best, wg.walltime() - t0) end
  end
  local _, xe = tr:last()
  return best, tr:stats(), xe
end

local c_s, c_st, c_x = run(csys)
local l_s, l_st, l_x = run(lsys)
local diff = 0
for i = 1, nx do diff = math.max(diff, math.abs(c_x(i) - l_x(i))) end

print(string.format("Lee airfoil, cubic pitch stiffness beta = %g, U*/U*_L = 1.6 (U*_L = %.5f), t = 0 .. %.2f (%d pitch periods)",
  beta, UL, t_end, periods))
print(string.format("DOP853, rtol = %g, atol = %g, best of %d", rtol, atol, runs))
print(string.format("  composed C system:   %.4f s, %d steps, %d f-evaluations", c_s, c_st.steps, c_st.fevals))
print(string.format("  Lua vector field:    %.4f s, %d steps, %d f-evaluations", l_s, l_st.steps, l_st.fevals))
print(string.format("  ratio (Lua / C) = %.1f; %.2f us per Lua f-evaluation, %.3f us per C one; end states differ by %.2e",
  l_s / c_s, 1e6 * l_s / l_st.fevals, 1e6 * c_s / c_st.fevals, diff))
cli.finish(opts, {
  c_seconds = c_s, lua_seconds = l_s, ratio = l_s / c_s,
  c_fevals = c_st.fevals, lua_fevals = l_st.fevals, c_steps = c_st.steps, lua_steps = l_st.steps,
  end_state_diff = diff, t_end = t_end, periods = periods, runs = runs,
})
