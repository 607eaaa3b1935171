-- Reference entries for time integration, trajectories, LCO analysis and sweeps.
local opts = [[Options: x0 (required for solve: a vector, list or table of named states), t = t1 or
{t0, t1}; method = "dopri5" (default; Dormand-Prince 5(4) with dense output), "dop853"
(Dormand-Prince 8(5,3)), "rk4" (fixed step h), "newmark" (Newmark-beta on the second-order
form, beta = 1/4, gamma = 1/2 by default, fixed step h), "hlms" (explicit second-order Adams,
Zhang et al. 2012 Eq. 7, fixed h), "hlms_pc" (the hybrid predictor-corrector of Zhang et al. 2012 Eq. 10: linear
part implicit, loads once per step), "cvode_bdf", "cvode_adams" (SUNDIALS CVODE with a LAPACK
dense linear solver and the system's Jacobian); rtol (1e-6), atol (1e-9), h, hmax, max_steps
(per call, 10^7); events (true: stop on every switching function of the system, locate the
crossing to event_tol = 1e-12 in t and restart); poincare = {state =, value = 0, dir = 1} (a
Poincare section recorded as events, without restart); output at tout = {...} or every dt,
else at every step; record_events (also put event points in the output); progress (true: a
progress line on a terminal); partial (true: on a failure — step-size underflow, Newton
failure, max_steps — return what was computed, with Trajectory:status() saying why, instead of
raising). Ctrl-C always raises, and keeps the points computed in wagner.ode.interrupted().
tout entries outside [t0, t1] are ignored.]]

return {
  { name = "wagner.ode.solve", sig = "tr = wagner.ode.solve(sys, {x0 =, t =, method =, rtol =, atol =, h =, dt =, tout =, events =, poincare =, ...})",
    summary = "Integrates a system from x0 over t and returns a Trajectory.", text = opts },
  { name = "wagner.ode.new", sig = "ode = wagner.ode.new(sys, opts)",
    summary = "A stepper with the options of solve (without x0 and t): ode:init(t0, x0), then ode:advance(t1) as often as wanted.",
    text = [[Lets Lua drive long runs: monitor, plot or stop between pieces; each advance returns a new
Trajectory, or appends to the one given.]] },
  { name = "wagner.ode.dde", sig = "tr = wagner.ode.dde{nx =, delays = {tau1, ...}, f = function(t, x, xd, p), history =, t = {t0, t1}, params =, rtol =, atol =, hmax =, dt =, tout =, names =}",
    summary = "Delay differential equations x'(t) = f(t, x(t), x(t - tau_1), ...) with constant delays, by the method of steps on Dormand-Prince with dense-output history.",
    text = [[xd[j] is the state at t - tau_j (a table of nx numbers). history is a function of t
returning the state for t <= t0, or a constant state. Steps end at the derivative
discontinuities t0 + k tau_j.]] },
  { name = "wagner.walltime", sig = "t = wagner.walltime()", summary = "Seconds of a monotonic wall clock (CLOCK_MONOTONIC), for timing benchmarks.", text = "" },
  { name = "wagner.ode.interrupted", sig = "tr = wagner.ode.interrupted()",
    summary = "The trajectory of the last integration stopped by Ctrl-C (status \"interrupted\"), or nil.", text = "" },
  { name = "wagner.ode.from_table", sig = "tr = wagner.ode.from_table(t)",
    summary = "A Trajectory from the table form Trajectory:to_table gives (fields checked, errors name the field).", text = "" },
  { name = "wagner.ode.load", sig = "tr = wagner.ode.load(path)",
    summary = "Reads a trajectory written by Trajectory:save, bit for bit; a truncated or changed file is refused.",
    text = [[The file format is in docs/methods/integrators.md, "Trajectory files".]] },
  { name = "wagner.ode.methods", sig = "list = wagner.ode.methods()", summary = "The method names.", text = "" },
  { name = "Ode:init", sig = "ode:init(t0, x0)", summary = "Starts (or restarts) the stepper at (t0, x0).", text = "" },
  { name = "Ode:advance", sig = "tr = ode:advance(t1 [, tr])", summary = "Integrates to t1; returns a new trajectory of this piece, or appends to tr.", text = "" },
  { name = "Ode:time", sig = "t = ode:time()", summary = "The stepper's current time.", text = "" },
  { name = "Ode:state", sig = "x = ode:state()", summary = "The stepper's current state.", text = "" },
  { name = "Ode:stats", sig = "s = ode:stats()", summary = "Steps, rejected, fevals, jevals, lu, newton_fails, events so far.", text = "" },
  { name = "Ode:close", sig = "ode:close()", summary = "Frees the stepper now.", text = "" },
  { name = "Ode:__tostring", sig = "print(ode)", summary = "The stepper and its time.", text = "" },

  { name = "Trajectory:size", sig = "n, nx = tr:size()", summary = "Output points and states.", text = "" },
  { name = "Trajectory:__len", sig = "#tr", summary = "The number of output points.", text = "" },
  { name = "Trajectory:times", sig = "T = tr:times()", summary = "The output times (n x 1).", text = "" },
  { name = "Trajectory:states", sig = "X = tr:states()", summary = "The states, one row per time (n x nx).", text = "" },
  { name = "Trajectory:get", sig = "y = tr:get(state)", summary = "One state's history (by number or name), n x 1.", text = "" },
  { name = "Trajectory:at", sig = "t, x = tr:at(k)", summary = "Point k (negative counts from the end).", text = "" },
  { name = "Trajectory:last", sig = "t, x = tr:last()", summary = "The last point.", text = "" },
  { name = "Trajectory:events", sig = "list = tr:events()",
    summary = "Events {t =, kind = \"switch\" | \"poincare\", index =, dir =, x =} in time order.", text = "" },
  { name = "Trajectory:stats", sig = "s = tr:stats()", summary = "steps, rejected, fevals, jevals, lu, newton_fails, events.", text = "" },
  { name = "Trajectory:status", sig = "word, reason = tr:status()", summary = "\"ok\", or why a partial run stopped (\"interrupted\", \"failed\", ...).", text = "" },
  { name = "Trajectory:names", sig = "list = tr:names()", summary = "The state names.", text = "" },
  { name = "Trajectory:csv", sig = "text = tr:csv() | tr:csv(path [, {every = k}])", summary = "CSV with a header t,<names>; every k-th point.", text = "" },
  { name = "Trajectory:lco", sig = "r = tr:lco{t_skip =, state =, tol = 1e-3, npeaks = 4, decay_tol =, poincare =}",
    summary = "LCO extraction: kind (\"lco\", \"decayed\", \"growing\", \"unsettled\"), period, freq, omega, per-state max/min/amp/mean, peaks.",
    text = [[The first half of the record (or t < t_skip) is transient. Successive peaks of the reference
state (default the one with the largest oscillation) decide convergence; the period comes from
its upward crossings through the mean, located by local quintic interpolation (or from the
trajectory's Poincare events with poincare = true). For a trajectory of a model system the
default reference state is the coordinate with the largest oscillation. amp[i] and amp.<name>
are half the peak-to-peak amplitude. Judging convergence from single-cycle peaks needs dense
enough output: about 50 samples per period for strongly nonlinear LCOs
(docs/methods/integrators.md, docs/guide-nonlinear.md).]] },
  { name = "Trajectory:spectrum", sig = "s = tr:spectrum(state [, {t_skip =, hann = true, remove_mean = true, resample =, n =}])",
    summary = "One-sided amplitude spectrum of a state (FFTW): s.freq, s.amp, s.freq_peak, s.amp_peak.", text = "" },
  { name = "Trajectory:to_table", sig = "t = tr:to_table()",
    summary = "The plain-table form: format, version, nx, ncoord, names, t, x (point-major), events, stats, status, code, reason.",
    text = [[wagner.ode.from_table(t) builds the trajectory back.]] },
  { name = "Trajectory:save", sig = "tr:save(path)",
    summary = "Writes the trajectory as JSON with exact digits and a checksum; wagner.ode.load(path) reads it back.", text = "" },
  { name = "Trajectory:close", sig = "tr:close()", summary = "Frees the trajectory now.", text = "" },
  { name = "Trajectory:__tostring", sig = "print(tr)", summary = "Points, time span, events and statistics.", text = "" },

  { name = "wagner.signal.spectrum", sig = "s = wagner.signal.spectrum(t, y [, opts])",
    summary = "The amplitude spectrum of plain data (opts as Trajectory:spectrum; resample = true for non-uniform t).", text = "" },
  { name = "wagner.signal.lco", sig = "r = wagner.signal.lco(t, X [, opts])",
    summary = "LCO extraction from plain data: t a list, X an n x nx Matrix (opts as Trajectory:lco).", text = "" },

  { name = "wagner.sim.sweep", sig = "d = wagner.sim.sweep(sys, {param =, values =, x0 =, t =, mode = \"continue\", direction = \"up\", lco =, states =, csv =, record =, progress =, <ode options>})",
    summary = "A brute-force bifurcation diagram: integrate at each parameter value and extract the LCO.",
    text = [[mode = "continue" starts each point from the previous end state (a decayed point hands on
x0), exposing jumps and hysteresis; "fixed" starts every point from x0. direction = "up",
"down" or "both" (up, then back down). t is the integration time per point; dt the output
spacing for the analysis (default t/4000). csv = path writes each row as it is computed, so an
interrupted sweep keeps its points. Returns a wagner.Sweep: d.rows (value, direction, kind,
period, freq, amp/max/min per state), d:pass("up"), d:column(name [, direction]), d:csv(path),
d:json().]] },
  { name = "wagner.sim.Sweep.pass", sig = "rows = d:pass(direction)", summary = "The rows of one pass, in sweep order.", text = "" },
  { name = "wagner.sim.Sweep.column", sig = "list = d:column(name [, direction])", summary = "A state's amplitudes, or a row field (value, period, freq, kind).", text = "" },
  { name = "wagner.sim.Sweep.csv", sig = "text = d:csv([path])", summary = "The diagram as CSV.", text = "" },
  { name = "wagner.sim.Sweep.json", sig = "t = d:json()", summary = "A plain table for JSON output.", text = "" },
  { name = "wagner.sim.Sweep.__tostring", sig = "print(d)", summary = "The diagram as a table.", text = "" },
}
