-- Reference entries for reduced-order models: Gaussian RBF networks (wagner.rbf, wagner.RBF;
-- engine/rom/rbf.c, engine/bind/l_rbf.c, lua/wagner/rbf.lua) and the recursive NARX ROMs built
-- on them.
local entries = {
  { name = "wagner.rbf.train", sig = "net = wagner.rbf.train(X, Y [, {method =, centres =, sigma =, sigma_scale =, lambda =, rcond =, bias =, normalize =, seed =, max_iter =}])",
    summary = "Trains a Gaussian RBF network y = f(x) on N samples: X is N x s, Y is N x l (wagner matrices, one sample per row, or Lua lists of rows; a list of numbers is one column).",
    text = [[y_k = ymu_k + ysc_k (sum_j W(j,k) exp(-|xn - c_j|^2 / (2 sigma^2)) [+ W(m+1,k)]),
xn = (x - xmu) / xsc: inputs and outputs are normalised inside the network by the training data's
per-component mean and population standard deviation (normalize = false: none).
method: "all" (default; the regularization network, one centre per sample, m = N), "random" (m
distinct samples drawn with seed), "kmeans" (Lloyd's iteration from a k-means++ start, at most
max_iter = 100 iterations; the old name kmeans_maxit still works, deprecated), "ols" (orthogonal least squares forward selection, multi-output
error-reduction ratio). centres = m (1..N) is required for the last three and refused for "all".
sigma: the spread in normalised units; default sigma_scale * d_max / sqrt(2 m) (Zhang et al.'s (2012) rule,
sigma_scale = 1), d_max the largest distance between the centres (between all samples for OLS).
The rule is often too narrow for smooth maps: try sigma_scale = 2 to 4, choosing by held-out
error (wagner.rbf.centre_sweep{sigma_scales = ...}); docs/methods/rbf.md has measurements.
Weights: minimum-norm least squares by LAPACK xGELSD (singular values below rcond s_max dropped;
rcond < 0, the default, is machine precision), or with lambda > 0 the Tikhonov solution of
min |Phi W - Yn|^2 + lambda |W|^2 (normalised units, bias row not penalised). bias = true adds a
constant per output. Errors name the argument and the sizes; NaN/Inf data are refused.
Cost: an N x (m + bias) design matrix (N x N for "all" and for the OLS candidates).]] },
  { name = "wagner.rbf.centre_sweep", sig = "rows = wagner.rbf.centre_sweep(X, Y, {counts = {...}, method =, Xval =, Yval =, sigma_scales =, keep =, progress =, sigma =, sigma_scale =, lambda =, rcond =, bias =, normalize =, seed =, max_iter =})",
    summary = "Trains one generalized network per centre count (and spread factor) and reports the error against the centre count: rows {centres =, train_rms =, val_rms =, val_max =, sigma =, sigma_scale =, rank =}.",
    text = [[method: "kmeans" (default), "random" or "ols". counts: centre counts, each 1..N. Xval, Yval:
held-out data (both or neither) for val_rms (RMS over all samples and outputs, output units)
and val_max (largest absolute error). sigma_scales = {...}: one network per (count, factor),
count-major order (not with sigma or sigma_scale). keep = true puts each network in its row
(row.net); otherwise each is freed once measured. Other options as wagner.rbf.train. A progress
line is shown on a terminal for long sweeps (progress = false: none); Ctrl-C stops between
trainings and inside the k-means and OLS loops, with an error naming how many were done.]] },
  { name = "wagner.rbf.sweep", sig = "rows = wagner.rbf.sweep{candidates = {...}, fit = function(c) -> net, score = function(net, c) -> row, keep =, progress =, label =, fn =}",
    summary = "The one candidate loop of network training (wagner.rbf.centre_sweep and wagner.rom.train run on it): for each candidate, fit a network, score it into a row, keep or close the network.",
    text = [[fit(c) returns a network (wagner.RBF or wagner.NARX); score(net, c) returns the row for it.
keep = true stores each network in its row (row.net); otherwise it is closed once scored, unless
score returns a row with keep_net = true (a best-so-far the caller tracks). A progress line
"<fn>: <label(c)> (i of n)" is shown on a terminal (progress = false: none). A fit interrupted by
Ctrl-C raises "<fn>: interrupted after k of n networks"; another failure is raised unchanged.]] },
  { name = "wagner.rbf.from_table", sig = "net = wagner.rbf.from_table(t)",
    summary = "Rebuilds a network from its plain-table form (RBF:to_table, format \"wagner-rbf\", version 1), checking the format, the version and every field, size and value.",
    text = [[Refuses a newer version, a missing or unknown field, wrong array lengths (the message gives
the expected size, e.g. "expected m x l = 20"), non-finite values, xsc/ysc <= 0, sigma <= 0 and
inconsistent counts (m > nsamples; method "all" with m ~= nsamples), naming the field. The
rebuilt network evaluates bit for bit as the original. docs/rom-file-format.md.]] },
  { name = "wagner.rbf.load", sig = "net, metadata = wagner.rbf.load(path)",
    summary = "Reads a network saved by RBF:save (JSON, format \"wagner-rbf\"); metadata is the table saved with it (an empty table if none).",
    text = [[Errors name the file: not JSON, not a wagner RBF file, or what wagner.rbf.from_table found
wrong in it.]] },
  { name = "RBF:eval", sig = "y = net:eval(x)",
    summary = "The network at one point. x: a list of s numbers (a number when s = 1) gives a list of l numbers; an s-vector wagner.Matrix gives an l x 1 matrix.",
    text = [[Input units in, output units out (normalisation is applied inside). NaN/Inf refused.]] },
  { name = "RBF:eval_many", sig = "P = net:eval_many(X)",
    summary = "The network at every row of X (n x s matrix or list of rows): an n x l matrix.", text = "" },
  { name = "RBF:info", sig = "t = net:info()",
    summary = "Facts: s, l, centres (m), samples (N), bias, method, sigma, dmax (normalised units), lambda, rank (of the least-squares matrix), train_rms (output units), iterations (of k-means; the old field kmeans_iters still reads, deprecated), bytes, weight_norm.",
    text = [[train_rms is the RMS training error over all samples and outputs; weight_norm the Frobenius
norm of the centre weights (bias excluded, normalised units).]] },
  { name = "RBF:train_error", sig = "e = net:train_error(k)",
    summary = "RMS training error (output units) with the first k centres, k = 1..m; nil where not recorded.",
    text = [[OLS records every k during the selection (plain least-squares refit on the first k selected
centres, lambda ignored, the bias always included); the other methods record only k = m.]] },
  { name = "RBF:error_curve", sig = "rows = net:error_curve()",
    summary = "The recorded training errors as rows {centres = k, train_rms = e}: k = 1..m for OLS (non-increasing), the single k = m otherwise.", text = "" },
  { name = "RBF:centre", sig = "c = net:centre(j)",
    summary = "Centre j (1..m) as a list of s numbers, in input units.", text = "" },
  { name = "RBF:centres", sig = "C = net:centres()",
    summary = "All centres as an m x s matrix (row j = centre j), in input units.", text = "" },
  { name = "RBF:weights", sig = "W = net:weights()",
    summary = "The output weights: an (m + bias) x l matrix in normalised output units (row m + 1 is the bias).", text = "" },
  { name = "RBF:to_table", sig = "t = net:to_table()",
    summary = "The network as a plain Lua table (format \"wagner-rbf\", version 1): sizes, method, sigma, dmax, lambda, rank, nsamples, train_rms, centres, weights, xmu, xsc, ymu, ysc, train_errors (OLS).",
    text = [[Arrays are flat lists, column-major, in normalised units: centres s x m (centre j at
(j-1) s + 1 .. j s), weights (m + bias) x l. wagner.rbf.from_table rebuilds the network;
docs/rom-file-format.md describes every field.]] },
  { name = "RBF:save", sig = "net:save(path [, metadata])",
    summary = "Writes the network as JSON (RBF:to_table plus a metadata field) with doubles written to read back exactly; wagner.rbf.load reads it.",
    text = [[metadata: any JSON-able table (training speeds, time step, model name, ...), returned by
wagner.rbf.load. NaN/Inf in it are refused with the key named.]] },
  { name = "RBF:close", sig = "net:close()", summary = "Frees the network now (safe to call twice; later calls on it are refused). Also by `local net <close> = ...`.", text = "" },
  { name = "RBF:__tostring", sig = "print(net)", summary = "Method, sizes, centres, bias, sigma, lambda, rank and training RMS on one line.", text = "" },
}


-- The ROM workflow (wagner.rom, wagner.NARX, wagner.Loads; engine/rom/{narx,couple,lb_loads}.c,
-- engine/bind/l_rom.c, lua/wagner/rom.lua). docs/methods/rbf-roms.md has the equations.
local flow = {
  { name = "wagner.rom.simulate", sig = "tr = wagner.rom.simulate{model =, loads =, p = (V, U, vstar), rho =, elements = {...}, motion =, load_map =, x0 =, steps =, names =, progress = true}",
    summary = "A discrete-time aerodynamics block (a load solver seen through a motion map and a load map) coupled to any model's structure and nonlinear elements by Zhang et al. (2012) Eq. (10): a Trajectory on s = V t / bref of the coordinates, their rates d/ds and the loads.",
    text = [[The structure is the model's M, B, K (its own aerodynamics is not used) with the elements added
by Model:add and those in elements (structural wagner.nl elements without internal states:
poly, cubic, freeplay, pwl, friction; relative coefficients scale by a^T K a as in Model:system;
stall and Bouc-Wen are refused). Elements need a model with a time-domain form (they are
composed by wagner.system). motion (nq x n) maps the model's coordinates to the inputs of the
loads, q = T eta; load_map (n x nf) maps the load coefficients to generalized forces,
f = (rho V^2 / 2) P c; both default, for a typical section, to wagner.rom.section_maps. p is the
speed (m/s; the reduced velocity V* for a nondimensional section; V, U and vstar are aliases),
rho defaults to the model's density. x0: 2n values (or named states {alpha = 0.1}). Ctrl-C keeps
the rows computed (tr:status() = "interrupted"). wagner/couple.h has the equations.]] },
  { name = "wagner.rom.couple_model", sig = "tr = wagner.rom.couple_model{model =, system =, loads =, T =, P =, V =, rho =, x0 =, steps =, names =, progress =}",
    summary = "The core of wagner.rom.simulate: the elements are those of system (wagner.system(model, {elements = ...})), T and P the maps, V the speed.", text = "" },
  { name = "wagner.rom.coupled_matrices", sig = "A, Bc, N = wagner.rom.coupled_matrices{model =, system =, loads =, T =, P =, V =, rho =}",
    summary = "The matrices of the coupled structure on s: x' = A x + Bc c + N f_nl, A = [0 I; -(b/V)^2 M^-1 K, -(b/V) M^-1 B], Bc = [0; (rho b^2 / 2) M^-1 P], N = [0; (b/V)^2 M^-1].", text = "" },
  { name = "wagner.rom.section_maps", sig = "T, P = wagner.rom.section_maps(n, b)",
    summary = "The block maps of a typical section with n = 2 or 3 coordinates (h in m, alpha [, beta]) and semi-chord b: T = [1/b 0 ..; 0 1 ..] (q = (h/b, alpha)), P = [-2b 0; 0 4b^2; 0 0] (lift on h, moment about the elastic axis on alpha).", text = "" },
  { name = "wagner.rom.section", sig = "sec = wagner.rom.section{mu =, a =, x_alpha =, r_alpha =, omega_ratio =, zeta_h = 0, zeta_alpha = 0}",
    summary = "The nondimensional pitch-plunge section (b = 1, omega_alpha = 1, rho = 1) as a wagner.model.section (sec.model), for coupling with load solvers on the aerodynamic time s = V t / b (Zhang et al. 2012, Sec. III), checked at construction.",
    text = [[On s: M q'' + (G/V*) q' + (K/V*^2) q = (1/(pi mu)) [-C_l; 2 C_m], q = (h/b, alpha), h down, C_m
about the elastic axis. Methods: sec:matrices(vstar), sec:simulate{...}, sec:params(); sec.model
is the wagner.Model (Model:add elements to it, or pass elements to simulate).]] },
  { name = "wagner.rom.Section.matrices", sig = "A, B, N = sec:matrices(vstar)",
    summary = "The 4x4 A, 4x2 B and 4x2 N of x' = A x + B (C_l, C_m) + N r(q), x = (h/b, alpha, h'/b, alpha'), ' = d/ds; N maps springs r relative to the linear stiffness (N = [0; -M^-1 K / V*^2]).", text = "" },
  { name = "wagner.rom.Section.params", sig = "t = sec:params()", summary = "The section's parameters as a plain table.", text = "" },
  { name = "wagner.rom.Section.simulate", sig = "tr = sec:simulate{p = | vstar =, loads =, steps =, x0 = | alpha0 =, h0 =, springs =, elements =, progress = true}",
    summary = "The section coupled with a load solver (wagner.rom.simulate) at the solver's step: a Trajectory on s with h, alpha, hdot, alphadot, cl, cm.",
    text = [[Starts at rest (zero rates) at (h0, alpha0) unless x0 (4 values) is given. Ctrl-C returns the
part computed, with tr:status() = "interrupted". springs = {alpha = {[3] = beta}, h = {...}}:
polynomial springs (powers 2..5) relative to the linear stiffness, K_alpha (alpha + beta alpha^3)
as in Lee et al., run as wagner.nl.poly elements (relative = true); elements = {...}: further
structural wagner.nl elements. Both are part of the extrapolated nonlinear load of Eq. (10).]] },
  { name = "wagner.rom.section_matrices", sig = "A, B, N = wagner.rom.section_matrices(params, vstar)",
    summary = "Deprecated: wagner.rom.section(params):matrices(vstar).", text = "" },
  { name = "wagner.rom.couple", sig = "tr = wagner.rom.couple{A =, B =, loads =, x0 =, steps =, names =, progress = true}",
    summary = "A structure given as raw matrices x' = A x + B f coupled with a load solver by Eq. (10) of Zhang et al. (2012) (the march of wagner.rom.simulate); returns a Trajectory on s of the states followed by the loads.",
    text = [[The loads read x[1..nq] (coordinates) and x[nq+1..2nq] (their rates); f is evaluated once
per step and extrapolated (2 f_n - f_{n-1}) in the trapezoidal corrector; the first step starts
with x_{-1} = x_0, f_{-1} = f_0. names names the nx states and nf loads. A non-finite state or
load raises with the step; Ctrl-C keeps the rows computed (status "interrupted"). Nonlinear
structure: couple a model with elements (wagner.rom.simulate); the N, springs options of this
function are gone.]] },
  { name = "wagner.rom.wagner_loads", sig = "L = wagner.rom.wagner_loads{a =, ds =, A1 = 0.165, b1 = 0.0455, A2 = 0.335, b2 = 0.3}",
    summary = "Linear unsteady aerodynamics of a pitch-plunge section as a discrete load solver: Theodorsen's non-circulatory terms and Wagner's function (Jones' coefficients by default).",
    text = [[Inputs q = (h/b, alpha) and their s-rates; outputs (C_l, C_m about the elastic axis). The lag
states are advanced exactly for a downwash linear over the step; accelerations are backward
differences of the rates. See docs/methods/rbf-roms.md.]] },
  { name = "wagner.rom.lb_loads", sig = "L = wagner.rom.lb_loads{params =, a =, ds =, alpha_mean = 0}",
    summary = "The Leishman-Beddoes dynamic-stall model (params from wagner.lb.naca0012) as the load solver of a pitch-plunge section with its elastic axis at a.",
    text = [[alpha = alpha_mean + q[2] (alpha_mean: the incidence at which the springs are unloaded); LB's
pitch rate 2 alpha'; the quarter-chord plunge rate h'/b - (1/2 + a) alpha'; outputs C_L and the
moment about the elastic axis C_M,c/4 + (1/2)(a + 1/2) C_N. The first step after a reset starts
in steady flow at that step's inputs.]] },
  { name = "wagner.rom.lco_error", sig = "e = wagner.rom.lco_error(net, {section =, reference =, steps =, alpha0 =, x0 =, t_skip =})",
    summary = "Closed-loop error of a network: the largest relative error of the coupled LCO's pitch and plunge amplitudes and frequency against reference rows (wagner.rom.sweep of the full-order model); math.huge if a run fails.", text = "" },
  { name = "wagner.rom.narx_train", sig = "net = wagner.rom.narx_train(records, {m =, n =, ds =, linear = true, rates = false, method =, centres =, sigma =, lambda =, ...})",
    summary = "Trains the recursive network y_k = net(u_k..u_{k-m}, y_{k-1}..y_{k-n}) (seed Eq. 4) on records {u = Matrix, y = Matrix}; regressors never straddle two records.",
    text = [[linear = true adds a least-squares ARX part and trains the Gaussians on its residual; rates =
true says the inputs are (q, q') (the network then reads nq = inputs/2 coordinates as a load
solver). The network options are those of wagner.rbf.train. Most users call wagner.rom.train.]] },
  { name = "wagner.rom.narx_from_table", sig = "net = wagner.rom.narx_from_table(network_table, {inputs =, outputs =, m =, n =, ds =, samples =, linear =, rates =}) (deprecated: wagner.rom.from_table)",
    summary = "Rebuilds a NARX network from its RBF table and delay structure (used by wagner.rom.from_table).", text = "" },
  { name = "wagner.rom.train", sig = "net, report = wagner.rom.train{records =, m =, n =, ds =, validation =, select =, sigma = \"auto\", sigmas =, linear = \"auto\", lambda =, method =, centres =, rates =}",
    summary = "Trains a NARX ROM, choosing the Gaussian spread (and whether to add the linear ARX part) by the error on held-out data.",
    text = [[sigma = "auto" tries sigmas (default 0.5, 1, 2, 4, 8, 16, normalised units); "seed" uses the
seed's d_max / sqrt(2 m); a number fixes it. linear = "auto" tries with and without the linear
part. The score is the closed-loop LCO error (wagner.rom.lco_error) when select = {section =,
reference =, steps =, alpha0 =, t_skip =} is given, else the free-run error on the validation
records (the training records if none). ds defaults to the records' ds; rates to the records'
flag. report = {sigma =, linear =, error =, candidates = {{sigma =, linear =, error =}, ...}}.]] },
  { name = "wagner.rom.select_orders", sig = "best, all = wagner.rom.select_orders{records =, validation =, m = {0, 1, 2, 3}, n = {1, 2, 3, 4}, ...}",
    summary = "Delay orders by error minimisation on held-out records (seed Sec. IV.A): best = {m =, n =, error =, sigma =}.", text = "" },
  { name = "wagner.rom.record", sig = "rec = wagner.rom.record(tr, {u =, y =, from =, to =, rates =})",
    summary = "A training record {u =, y =, ds =, rates =} from a uniformly sampled trajectory (columns by name or number).", text = "" },
  { name = "wagner.rom.read_csv", sig = "rec = wagner.rom.read_csv(path, {u =, y =, ds =, rates =})",
    summary = "A training record from a CSV time series (e.g. the user's CFD output): columns by number or header name, sample spacing ds in semi-chords.", text = "" },
  { name = "wagner.rom.self_excited", sig = "recs, trs = wagner.rom.self_excited{section =, loads =, sub = {p = | vstar =, alpha0 =, steps =}, sup = {p = | vstar =, alpha0 =, steps =, stop_alpha =}, rates = true}",
    summary = "Seed Sec. IV.B's training signal: a decaying response at a subcritical V* from a large perturbation and a growing one at a supercritical V* from a small one (cut at |alpha| > stop_alpha).", text = "" },
  { name = "wagner.rom.forced", sig = "rec = wagner.rom.forced(loads, Q [, {rates = true, Qd =}])",
    summary = "A training record from the load solver driven by a prescribed motion Q (rows at the solver's step).", text = "" },
  { name = "wagner.rom.signals.multisine", sig = "v = wagner.rom.signals.multisine{n =, ds =, amp =, kmax =, components = 12}",
    summary = "Schroeder-phased multisine up to reduced frequency kmax (per unit s), peak amp (n x 1).", text = "" },
  { name = "wagner.rom.signals.chirp", sig = "v = wagner.rom.signals.chirp{n =, ds =, amp =, k0 =, k1 =}",
    summary = "Linear chirp from k0 to k1 (n x 1).", text = "" },
  { name = "wagner.rom.signals.s3211", sig = "v = wagner.rom.signals.s3211{n =, ds =, amp =, unit =}",
    summary = "The 3-2-1-1 multistep of `unit` semi-chords per step unit (n x 1).", text = "" },
  { name = "wagner.rom.growth_rate", sig = "sigma = wagner.rom.growth_rate(tr [, state = \"alpha\", from = 0.25])",
    summary = "Growth rate per unit s from the half peak-to-peak amplitudes of successive cycles (NaN when the response has decayed to round-off).", text = "" },
  { name = "wagner.rom.lco", sig = "r = wagner.rom.lco(tr, vstar [, opts])",
    summary = "Trajectory:lco on a section response: kind, amp_h, amp_alpha, mean_alpha, period_s and freq_ratio = omega/omega_alpha = 2 pi f_s V*.", text = "" },
  { name = "wagner.rom.sweep", sig = "rows, seconds = wagner.rom.sweep{section =, loads =, vstars =, steps =, alpha0 =, x0 =, springs =, t_skip =, tol =, npeaks =}",
    summary = "LCO amplitude and frequency against V*: one coupled run per V*, rows {p (the speed V*; vstar is its alias), kind, amp_h, amp_alpha, freq_ratio, mean_alpha}.",
    text = [[Every run starts from the same state (x0, or rest at h0, alpha0). t_skip is the fraction of each
record treated as transient (default: Trajectory:lco's, the first half); tol and npeaks are
Trajectory:lco's. kind is Trajectory:lco's ("lco", "decayed", "growing", "unsettled"); the
amplitudes are half peak-to-peak over whole cycles of the analysed part, freq_ratio =
omega/omega_alpha. Progress on a terminal; Ctrl-C raises and leaves the finished rows in
wagner.rom.interrupted().]] },
  { name = "wagner.rom.interrupted", sig = "rows = wagner.rom.interrupted()", summary = "The rows an interrupted wagner.rom.sweep had finished.", text = "" },
  { name = "wagner.rom.flutter_speed", sig = "vf = wagner.rom.flutter_speed{section =, loads =, lo =, hi =, steps =, alpha0 = 0.01, tol = 1e-4}",
    summary = "The V* where the coupled free response turns from decaying to growing, by bisection on wagner.rom.growth_rate.", text = "" },
  { name = "wagner.rom.workflow", sig = "res = wagner.rom.workflow{section =, loads =, train = {sub =, sup =}, network = {...}, select_vstars =, sweep_vstars =, sweep = {steps =, alpha0 =, t_skip =}}",
    summary = "Zhang et al. 2012 Fig. 3 in one call: the full-order LCO sweep, the self-excited training signal, the network trained and selected on closed-loop LCOs, and the ROM sweep, with their times.",
    text = [[network holds the wagner.rom.train options (m, n, method, centres, sigmas, linear, ...).
res = {full = rows, rom = rows, net =, report =, records =, full_seconds =, train_seconds =,
rom_seconds =, max_amp_error =, max_freq_error =}; the full-order LCOs at select_vstars count as
training. scripts/rom/stall_flutter.lua and scripts/bench/rom_speedup.lua use it.]] },
  { name = "wagner.rom.training", sig = "t = wagner.rom.training(net)",
    summary = "What a network from wagner.rom.train (or a loaded file) was trained on: the records and their sources (kind, V*, initial amplitude, steps, load solver), m, n, ds, sigma, linear, rates, centres, method, lambda, the selection score and error, the selection speeds. NARX:save writes it as metadata.training.", text = "" },
  { name = "wagner.rom.from_table", sig = "net, meta = wagner.rom.from_table(t)",
    summary = "A NARX network from the plain table of the wagner-rom format (docs/rom-file-format.md).", text = "" },
  { name = "wagner.rom.load", sig = "net, meta = wagner.rom.load(path)", summary = "Reads a network written by NARX:save.", text = "" },
  { name = "NARX:predict", sig = "Yp = net:predict(U, Y0 [, {onestep = false}])",
    summary = "Free-run (recursive) prediction of the outputs for inputs U, starting from Y0's first max(m, n) rows; onestep = true feeds Y0 instead.", text = "" },
  { name = "NARX:error", sig = "e, per_output = net:error(records [, {onestep =}])",
    summary = "Relative RMS error RMS(yp - y)/RMS(y - mean y) of the free-run (default) or one-step prediction: the maximum over outputs and records, and per output.", text = "" },
  { name = "NARX:info", sig = "t = net:info()",
    summary = "inputs, outputs, m, n, regressor, ds, samples, centres, sigma, lambda, train_rms, method, linear, rates.", text = "" },
  { name = "NARX:loads", sig = "L = net:loads()", summary = "The network as a load solver (keeps the network alive); reset finds the steady output by fixed-point iteration.", text = "" },
  { name = "NARX:network_table", sig = "t = net:network_table()", summary = "The Gaussian network as a wagner-rbf table.", text = "" },
  { name = "NARX:linear_part", sig = "list = net:linear_part()", summary = "The ARX part ((regressor + 1) x outputs, column-major, last row the constant), or nil.", text = "" },
  { name = "NARX:to_table", sig = "t = net:to_table([metadata])", summary = "The network in the wagner-rom format (docs/rom-file-format.md); metadata.training defaults to wagner.rom.training(net).", text = "" },
  { name = "NARX:save", sig = "net:save(path [, metadata])", summary = "Writes the network as JSON with exact doubles.", text = "" },
  { name = "NARX:close", sig = "net:close()", summary = "Frees the network now (also __gc, __close).", text = "" },
  { name = "NARX:__tostring", sig = "print(net)", summary = "Inputs, outputs, delays, centres and step on one line.", text = "" },
  { name = "Loads:info", sig = "t = L:info()", summary = "kind, inputs (coordinates), outputs, ds (and steady_converged for a network).", text = "" },
  { name = "Loads:reset", sig = "L:reset(q0)", summary = "Steady flow at the coordinates q0.", text = "" },
  { name = "Loads:step", sig = "f = L:step(q, qd)", summary = "One committed step: the loads at coordinates q with s-rates qd.", text = "" },
  { name = "Loads:drive", sig = "F, Qd = L:drive(Q [, Qd])", summary = "Forced motion: resets at Q's first row and steps through Q (rates from second-order differences unless given).", text = "" },
  { name = "Loads:close", sig = "L:close()", summary = "Frees the solver now.", text = "" },
  { name = "Loads:__tostring", sig = "print(L)", summary = "Kind, sizes and step.", text = "" },
}
for _, e in ipairs(flow) do entries[#entries + 1] = e end
return entries
