-- Reference entries for numerical continuation (wagner.cont) and wagner.Branch.
local opts = [[Options (all optional except param where no Hopf point gives it): param (the continuation
parameter's name), pmin, pmax (the branch ends, EP, where p leaves them), ds, dsmin, dsmax
(pseudo-arclength steps in the scaled norm of docs/methods/continuation.md), dir (+1 or -1:
the initial direction of p), max_steps (500; 0 gives the corrected start alone, for every
problem), natural (true: natural-parameter continuation), max_iter (8, the corrector's
iterations per step; the old name max_newton still works, with a deprecation warning), tol
(1e-9, on the scaled correction; old name newton_tol), kappa (the target contraction rate of
the corrector, Dimitriadis 2008 Eqs. 18-19), fac_min, fac_max (bounds of the step change per step),
hold_after_reject (true: a step that needed a rejected trial does not grow the next), amp_floor
(0: a floor, in state units, for the amplitude that scales the states in the step norm of
cycles), phase (the state fixed
by the phase condition; default the one moving fastest at x0), phase_integral (true: the
integral phase condition), jacobian ("variational" (default), "fd" or "broyden"), method,
rtol, atol (the integrator of the flow: dop853, 1e-10, 1e-12), nsamples (samples per orbit
for the extremes), mu_err_max (above this |trivial multiplier - 1| a point's stability is
"undecided"), detect (false: no LP/PD/NS/BP detection), uz = {p1, ...} (mark UZ points),
progress (a progress line on a terminal). Ctrl-C stops the continuation; the branch so far is
kept in wagner.cont.interrupted(). wagner.cont.lco writes a warning to stderr when points have
multipliers too inaccurate to decide their stability (warn = false silences it).]]

return {
  { name = "wagner.cont.equilibrium", sig = "x, iters = wagner.cont.equilibrium(sys, x0 [, {max_iter = 50, tol = 1e-12}])",
    summary = "An equilibrium f(x; p) = 0 by Newton from x0 at the system's current parameters.", text = "" },
  { name = "wagner.cont.equilibria", sig = "b = wagner.cont.equilibria(sys, {param =, x0 =, pmin =, pmax =, ds =, ...})",
    summary = "Pseudo-arclength continuation of equilibria with eigenvalues at every point; Hopf points (HB) and folds (LP) located and marked.",
    text = opts },
  { name = "wagner.cont.hopf", sig = "h = wagner.cont.hopf(sys, {param =, near =, x =, omega =})",
    summary = "Locates a Hopf point by Newton on the bordered system: h.p, h.omega, h.period, h.x, h.vr, h.vi (the critical eigenvector), h.l1 (first Lyapunov coefficient: < 0 supercritical).",
    text = [[near is the starting value of the parameter (default its current value), x the starting
equilibrium (default 0), omega the frequency to look for (default: the complex pair with the
largest real part). The system is left at h.p.]] },
  { name = "wagner.cont.lco", sig = "b = wagner.cont.lco(sys, start, {pmax =, ...})",
    summary = "Continuation of limit cycles by shooting (Dimitriadis 2008, Sec. II): from a Hopf point, an orbit {x0 =, T =} (with segments = its segment starts for multiple shooting), a converged Trajectory, or a Branch to resume.",
    text = "From a Hopf point the start is Dimitriadis 2008 Eq. 13's eigenvector guess (eps = its amplitude). Floquet multipliers at every point; folds (LP), period doubling (PD), Neimark-Sacker (NS) and branch points (BP) are located and marked.\n"
      .. "Option segments = m (default 1) is multiple shooting: the period in m segments, the unknowns their starts. From an orbit {x0 =, T =} the segment starts are made by integrating x0, which fails for a strongly unstable orbit; give them as start = {T =, segments = X} instead (X an m x nx Matrix or a list of m states, row j the state at (j - 1) T / m; x0 optional, row 1; option segments defaults to m, another value is an error).\n" .. opts },
  { name = "wagner.cont.steps", sig = "it = wagner.cont.steps(sys, start, {pmax =, ...}); for step in it do ... end; b = it.branch",
    summary = "The stepping face of wagner.cont.lco: the same start and options, one continuation step per iteration of a Lua loop, giving the same points bit for bit.",
    text = [[it.branch is the Branch as it grows (the start's rows are in it before the first step: for a
Hopf start the Hopf point and the first cycle); breaking out of the loop keeps it, with the
steps done so far (b:info().steps). Each step is a table: index (1, 2, ...), first, last (the
1-based rows of it.branch the step added, special points included: an LP, PD, NS, BP or UZ
located inside the step comes before the step's own point), points (those rows, as
Branch:point gives them), p, T (of the step's last row), branch (= it.branch). The loop ends
where the one-call form ends; b:info().status and reason say why (an interrupt ends the loop,
status "interrupted", instead of raising). it:done() is true once the branch has ended;
it:close() frees the stepper now (the branch stays). The progress line is not shown (the
loop is the user's). A start is a Hopf point, an orbit {x0 =, T =} (with segments =), a
converged Trajectory or a Branch to resume, as for wagner.cont.lco.]] },
  { name = "ContSteps:step", sig = "first, last = run:step()", summary = "The C stepper under wagner.cont.steps (use that): one continuation step; the 1-based rows it appended to the branch, or nothing once the branch has ended.", text = "" },
  { name = "ContSteps:done", sig = "run:done()", summary = "True once the branch has ended (wagner.cont.steps' it:done()).", text = "" },
  { name = "ContSteps:branch", sig = "b = run:branch()", summary = "The Branch being stepped (wagner.cont.steps' it.branch).", text = "" },
  { name = "ContSteps:close", sig = "run:close()", summary = "Frees the stepper now; the branch stays (wagner.cont.steps' it:close()).", text = "" },
  { name = "wagner.cont.switch", sig = "b = wagner.cont.switch(sys, branch, k, {ds = 0.01, dir = 1, pmax =, ...})",
    summary = "Follows the branch that emanates from point k of an LCO branch: a branch point (BP, e.g. a symmetry-breaking pitchfork) or a period doubling (PD: the new branch has twice the period).",
    text = "The new direction is the unit vector of the two-dimensional kernel of the shooting Jacobian (over 2T at a PD) orthogonal to the old branch; the first point lies at distance ds (a fraction of the orbit's amplitude) along it, dir = -1 the other half-branch. param defaults to the branch's. Point 1 of the result is the BP or PD point, then the continuation as wagner.cont.lco (docs/methods/continuation-findings.md).\n" .. opts },
  { name = "wagner.cont.inc", sig = "b = wagner.cont.inc(sys, start, {param =, m = 200, r = 1, ds =, natural =, ...})",
    summary = "Incremental numerical continuation (Dimitriadis 2008, Sec. III): the orbit at m points, one linear solve per step, no Newton iterations; first order in 1/m.",
    text = [[start is an orbit {x0 =, T =} or a converged Trajectory. r scales the parameter (Sec. VI.B:
the continuation runs in p / r). Multipliers are the eigenvalues of the Euler product of the
monodromy matrix, approximate (their trivial one is off by about 10/m on a Hopf normal form
and 50/m on the Lee airfoil; mu_err_max defaults to 0.25).]] },
  { name = "wagner.cont.pmap", sig = "b = wagner.cont.pmap(sys, {param =, x0 =, section =, value = 0, crossing = 1, tmax = 100, pmax =, ds =, ...})",
    summary = "Natural-parameter continuation of the fixed points of a Poincare map: the section x_k = value (section = the state's name or number) crossed in direction crossing (+1: increasing), the return map by the system's integrator with event location.",
    text = [[x0 is the guess (its section state is replaced by value); tmax bounds the return time. Each
point's T is the return time, x the fixed point, multipliers the map's own (the eigenvalues of
its Jacobian, by forward differences) and the trivial 1; stable when all but the trivial one
lie inside the unit circle. Steps ds of the parameter itself under the step control of the
other problems (dsmin, dsmax, kappa, fac_min, fac_max, max_iter, tol), pmin/pmax (the last
point located on the bound), max_steps, method, rtol, atol. No special points other than EP.]] },
  { name = "wagner.cont.load", sig = "b = wagner.cont.load(path)", summary = "Reads a branch written by Branch:save (JSON) or Branch:csv (CSV); either can be resumed with wagner.cont.lco(sys, b, opts).", text = "" },
  { name = "wagner.cont.branch_from", sig = "b = wagner.cont.branch_from(t)", summary = "A Branch from its plain-table form (Branch:raw, Branch:json).", text = "" },
  { name = "wagner.cont.interrupted", sig = "b = wagner.cont.interrupted()", summary = "The branch of the last continuation stopped by Ctrl-C, or nil.", text = "" },

  { name = "Branch:__len", sig = "#b", summary = "The number of points.", text = "" },
  { name = "Branch:__tostring", sig = "print(b)", summary = "Kind, parameter, points, special points and statistics on one line.", text = "" },
  { name = "Branch:point", sig = "pt = b:point(k)",
    summary = "Point k (negative counts from the end): p (and the parameter's name), T, freq, omega, x (the orbit's start or the equilibrium), max, min, amp (half peak-to-peak), absmax (max |x_i|) per state, multipliers or eigenvalues, mu_err, stable (true, false or \"undecided\"), iterations (the corrector's; the old name iters still reads, with a deprecation warning), ds, label.",
    text = "" },
  { name = "Branch:points", sig = "list = b:points()", summary = "Every point, as Branch:point gives them.", text = "" },
  { name = "Branch:special", sig = "list = b:special()", summary = "The labelled points (HB, LP, PD, NS, BP, EP, UZ).", text = "" },
  { name = "Branch:column", sig = "list = b:column(name)", summary = "A column: the parameter (\"p\" or its name), T, freq, omega, stable, iterations (or iters), ds, mu_err, label, or a state's amplitude (by name or number).", text = "" },
  { name = "Branch:info", sig = "t = b:info()", summary = "kind, param, nx, points, steps, rejected, newton_iterations, rhs_evals, flows, status, reason.", text = "" },
  { name = "Branch:names", sig = "list = b:names()", summary = "The state names.", text = "" },
  { name = "Branch:raw", sig = "t = b:raw()", summary = "The branch as plain tables (the form wagner.cont.branch_from reads).", text = "" },
  { name = "Branch:json", sig = "t = b:json()", summary = "Branch:raw with the format tag and info, for wagner.json.encode.", text = "" },
  { name = "Branch:save", sig = "b:save(path)", summary = "Writes the branch as JSON (wagner.cont.load reads it; wagner.cont.lco(sys, b, opts) resumes it).", text = "" },
  { name = "Branch:csv", sig = "text = b:csv([path])", summary = "A tag line, a header, then one row per point: index, label, parameter, T, freq, stable, iters, ds, mu_err, amp_/max_/min_/x0_<state>, mu<i>_re, mu<i>_im; wagner.cont.load reads it back.", text = "" },
  { name = "Branch:summary", sig = "text = b:summary([states])", summary = "A readable table of the branch (the first two states' amplitudes by default).", text = "" },
  { name = "Branch:close", sig = "b:close()", summary = "Frees the branch now.", text = "" },
}
