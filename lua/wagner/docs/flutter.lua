-- Reference entries for the flutter solvers, their result object and the standard atmosphere.
local path_text = [[The flight path is one of:
- V = speeds (m/s; a list or a vector), with rho = one density (default: the model's) and
  mach = one Mach number (default 0);
- q = dynamic pressures (Pa) instead of V (V = sqrt(2 q / rho));
- altitude = altitudes (m, geopotential) with mach = one Mach number (V = Mach a(h)) or V = one
  speed, density and speed of sound from the ISA (wagner.atmosphere.isa);
- points = {{V =, rho =, mach =}, ...}: matched flight conditions.
Solver options: nmodes (follow the nmodes lowest in-vacuo modes; default all), max_iter (60),
tol (1e-10, relative convergence of eigenvalues and of k), k_min (1e-6, the floor on k in
Q_I/k), corr_min (0.9, the eigenvector correlation a step must keep), max_refine (24 step
halvings), cross_tol (1e-12), strict (false: a root that cannot be followed further, such as
a heavily damped p-k root that has no oscillatory solution any more, is dropped from that point
on, with r.lost = {{mode =, point =, reason =}} saying where and why, and the others go on;
true: the solve stops there), partial (false: a solve that stops raises; true: it returns
what it has, with r.error set and r.status = "stopped"), warn (true: warnings, such as a root
already unstable at the path's first point, are printed on stderr as well as kept in
r.warnings). Errors name the speed and the mode, e.g.
"wagner.flutter.pk: p-k did not converge at V=212 m/s (...), mode 3, after 60 iterations".]]

return {
  { name = "wagner.flutter.p", sig = "r = wagner.flutter.p(model, {V = ..., rho =, mach =, ...})",
    summary = "The p-method: eigenvalues of the model's time-domain state matrix A(V, rho, Mach) along a path.",
    text = "Needs a model with a time-domain form (Wagner states, an RFA, polynomial aerodynamics).\n"
      .. "Each root is followed by predictor-corrector continuation with eigenvector correlation, and\n"
      .. "every sign change of its damping is located by root finding (docs/methods/flutter.md).\n" .. path_text },
  { name = "wagner.flutter.pk", sig = "r = wagner.flutter.pk(model, {V = ..., rho =, mach =, ...})",
    summary = "Hassig's p-k method (Nastran PK): k iterated to match each root, along a path.",
    text = "Solves [M s^2 + (B - q bref Q_I(k)/(V k)) s + K - q Q_R(k)] eta = 0 with k = Im(s) bref / V\n"
      .. "for each followed root.\n" .. path_text },
  { name = "wagner.flutter.pknl", sig = "r = wagner.flutter.pknl(model, {points = {{V =, rho =, mach =}, ...}})",
    summary = "p-k on matched (V, rho, Mach) points, as Nastran's PKNL.", text = path_text },
  { name = "wagner.flutter.k", sig = "r = wagner.flutter.k(model, {k = {...}, rho =, mach =})",
    summary = "The k-method (V-g, V-f): artificial structural damping g at each reduced frequency.",
    text = [[Solves (1 + i g) K eta = omega^2 (M + rho bref^2 Q(k) / (2 k^2)) eta at each k of the
list (followed in the list's order), giving per root V = omega bref / k, omega and the damping g
needed for neutral oscillation. Flutter is where g crosses the model's structural damping. B is
not used.]] },
  { name = "wagner.flutter.det", sig = "pt = wagner.flutter.det(model, {V =, omega =, rho =, mach =, max_iter =, tol =})",
    summary = "The exact flutter point of a frequency-domain model: Newton on det(K (1 + i g) + i omega B - omega^2 M - q Q(ik)) = 0 from a guess (V, omega).",
    text = [[For models known only in the frequency domain (tabulated Q(ik), exact Theodorsen), this is the
p-method without a rational approximation or a k-iteration: the two real equations Re det = 0,
Im det = 0 fix V and omega. The guess usually comes from a p-k or k sweep's crossing. rho
defaults to the model's, mach to 0, max_iter to 50, tol (relative change of V and omega) to
1e-12. Returns {V, p (= V), omega (rad/s), f (Hz), k, q, rho, mach, iterations, residual};
raises, naming V and omega, when Newton finds no point near the guess.]] },
  { name = "wagner.flutter.nastran", sig = "r = wagner.flutter.nastran(model, deck)",
    summary = "Runs the analysis of a Nastran-like deck: FLUTTER, FLFACT, AERO and MKAERO1 as Lua tables.",
    text = [[deck = { AERO = {RHOREF =, REFC =}, FLUTTER = {METHOD = "PK"|"PKNL"|"K", DENS = id,
MACH = id, RFREQ = id (K) or VEL = id (PK, PKNL), NVALUE =, EPS =}, FLFACT = {[id] = {...}},
MKAERO1 = {MACH = {...}, K = {...}} }. FLFACT densities are ratios to AERO.RHOREF; negative
velocities (Nastran's request for eigenvectors) are taken by magnitude. PK runs every
(density, Mach) pair as its own sweep in speed and returns a list of results when there are
several; PKNL uses the lists as matched points. REFC must be twice the model's bref; the Mach
numbers must be among MKAERO1's.]] },

  { name = "wagner.flutter.load", sig = "r = wagner.flutter.load(path)",
    summary = "Reads a flutter result written by r:save (JSON, format wagner-flutter version 1).",
    text = [[The file is checked as wagner.flutter.from_table checks a table; a truncated, foreign or
newer file is refused with a message naming the fault.]] },
  { name = "wagner.flutter.from_table", sig = "r = wagner.flutter.from_table(t)",
    summary = "Rebuilds a FlutterResult from the plain data of r:to_table(), checking every field.",
    text = "" },
  { name = "FlutterResult:to_table", sig = "t = r:to_table()",
    summary = "The result as plain data: format, version, method, param, n, nmodes, npts, status, reason, model, invacuo, crossings, lost, warnings, modes.",
    text = [[modes[j] holds the lists V, rho, mach, k, g, iterations, s_re, s_im (npts each) and
shapes_re, shapes_im (n x npts, column-major). Numbers JSON cannot hold are the strings "nan",
"inf", "-inf". Derived vectors (omega, f, zeta, q) are not stored: from_table derives them.]] },
  { name = "FlutterResult:save", sig = "r:save(path)",
    summary = "Writes r:to_table() as JSON; wagner.flutter.load(path) reads it back bit for bit.", text = "" },
  { name = "FlutterResult:rows", sig = "rows = r:rows()",
    summary = "One table per point and mode: point, mode, V, rho, mach, q, f (Hz), omega (rad/s), g, zeta, k, re, im.",
    text = [[g is Nastran's damping (2 sigma / omega; for the k-method the artificial damping), g > 0
unstable; zeta = -sigma/|s|; re, im are the root s = sigma + i omega in rad/s.]] },
  { name = "FlutterResult:csv", sig = "r:csv(path)",
    summary = "Writes the V-g / V-f and root-locus data (the columns of r:rows()) as CSV.", text = "" },
  { name = "FlutterResult:summary", sig = "t = r:summary()",
    summary = "Headline figures: flutter_speed (m/s), flutter_frequency (Hz), flutter_omega (rad/s), flutter_mode, flutter_q (Pa), flutter_k, and every crossing.",
    text = [[The first destabilising crossing along the path defines flutter_*; crossings lists them
all, flutter and restabilisation (hump modes), with V, rho, mach, q, k, omega, f.]] },
  { name = "FlutterResult:json", sig = "s = r:json()", summary = "r:summary() as JSON text.", text = "" },
  { name = "FlutterResult:mode", sig = "m = r:mode(j)",
    summary = "Mode j's vectors over the path: V, rho, mach, q, s (complex), omega, f, g, zeta, k, iterations, shapes (n x npts).",
    text = [[shapes holds the generalized-coordinate part of each root's eigenvector, scaled so the
largest entry is 1.]] },
  { name = "FlutterResult:__tostring", sig = "print(r)",
    summary = "The method, the sizes, the warnings and every crossing on one line each.",
    text = [[Fields of a result: method ("p", "pk", "k"), param ("V": crossings carry the speed as
both c.V and c.p, the settled name of a parameter's value), status ("ok", or "stopped" with
partial = true), reason (why it stopped, "" when ok), warnings (a list of strings), crossings,
flutter (the destabilising crossings in speed order), modes, lost, model.]] },

  { name = "wagner.cli.values", sig = "vals, rest = require(\"wagner.cli\").values(arg, {name = {default =, number = true}, ...})",
    summary = "Takes a script's value options (--name value) out of arg, with defaults and number checks; rest goes on to cli.parse.", text = "" },
  { name = "wagner.cli.parse", sig = "opts = require(\"wagner.cli\").parse(arg, usage [, {flag = true, ...}])",
    summary = "The scripts' command line: {json =, csv =, plot =, rest =, <flag> =}; --help prints usage, unknown options are errors.",
    text = [[--json asks for one JSON object of headline figures as the last line of standard output;
--csv DIR for the tables as CSV files in DIR; --plot FILE for the script's figure (.png, .svg,
.pdf; docs/guide-plots.md).]] },
  { name = "wagner.cli.plot", sig = "path = cli.plot(opts, make)",
    summary = "When --plot FILE was given, saves the figure make() returns (a wagner.Figure or a result with :plot) and says where; else nil.",
    text = "The message goes to stdout, or to stderr with --json (whose last stdout line is the JSON object)." },
  { name = "wagner.cli.csv_path", sig = "path = cli.csv_path(opts, name)",
    summary = "DIR/name when --csv DIR was given (the directory is created), else nil.", text = "" },
  { name = "wagner.cli.write_csv", sig = "path = cli.write_csv(opts, name, header, rows)",
    summary = "Writes a table as DIR/name when --csv DIR was given (header: column names; rows: lists of values, floats with 17 digits) and returns the path, else nil.", text = "" },
  { name = "wagner.cli.finish", sig = "cli.finish(opts, summary)",
    summary = "Prints summary as one JSON line when --json was given.", text = "" },
  { name = "wagner.atmosphere.isa", sig = "atm = wagner.atmosphere.isa(h)",
    summary = "The International Standard Atmosphere at geopotential altitude h (m): {h, T (K), p (Pa), rho (kg/m^3), a (m/s)}.",
    text = [[ICAO/ISO 2533 layers (identical to the U.S. Standard Atmosphere 1976 below 86 km),
-2000 m <= h <= 84852 m; R = 287.05287 J/(kg K), g0 = 9.80665 m/s^2, gamma = 1.4.]] },
}
