-- Reference entries for the model type shared by all linear aeroelastic models, and for data
-- files. Constructors are documented in the areas of the models that provide them.
return {
  { name = "Model:size", sig = "n, nx = model:size()",
    summary = "Number of generalized coordinates and of time-domain states (0 when none).", text = "" },
  { name = "Model:info", sig = "t = model:info()",
    summary = "A table: kind, n, nx, bref (m), g, rho (the default density), frequency_domain, time_domain.", text = "" },
  { name = "Model:matrices", sig = "M, B, K = model:matrices()",
    summary = "Copies of the structural mass, damping and stiffness matrices (n x n real).",
    text = [[The model obeys M eta'' + B eta' + K eta = q Q(ik) eta with q = rho V^2 / 2 and
k = omega bref / V (docs/methods/models.md).]] },
  { name = "Model:Q", sig = "Q = model:Q(k [, mach])",
    summary = "The generalized aerodynamic force matrix Q(ik) (n x n complex) at reduced frequency k.",
    text = [[Force per unit dynamic pressure and unit generalized coordinate, positive on the
right-hand side of the equations of motion. Errors if the model has no frequency-domain
aerodynamics.]] },
  { name = "Model:A", sig = "A = model:A(V [, rho [, mach]])",
    summary = "The time-domain state matrix at speed V (m/s) and density rho (default: the model's).",
    text = [[States are (eta, eta', aerodynamic lag states). Errors if the model has no
time-domain form. For nondimensional sections V is the reduced speed U* = V/(b omega_alpha).]] },
  { name = "Model:G", sig = "G = model:G(V [, rho [, mach]])",
    summary = "The force input matrix (nx x n): a generalized force f on the right-hand side of the equations of motion enters the time-domain form as x' = A x + G f.",
    text = [[G is the inverse of the total mass (structure plus apparent mass) in the eta'' rows, zero
elsewhere. Nonlinear elements enter the systems of wagner.system through it.]] },
  { name = "Model:close", sig = "model:close()",
    summary = "Frees the model now (also done by the garbage collector); later use is an error.",
    text = [[Safe to call twice. `local m <close> = wagner.model.section{...}` closes the model at
the end of the block.]] },
  { name = "Model:__tostring", sig = "tostring(model)",
    summary = "One line: kind, coordinates, aerodynamics, reference length.", text = "" },

  { name = "wagner.model.polynomial",
    sig = "m = wagner.model.polynomial{M =, B =, K =, Q = {Q0 [, Q1 [, Q2]]}, bref = 1, rho = 1.225}",
    summary = "A model with polynomial aerodynamics Q(ik) = Q0 + ik Q1 + (ik)^2 Q2 (real n x n matrices).",
    text = [[Quasi-steady (stability-derivative) aerodynamics have this form. B defaults to zero.
The time-domain form needs no lag states: with s = ik V/bref,
(M - q (bref/V)^2 Q2) eta'' + (B - q (bref/V) Q1) eta' + (K - q Q0) eta = 0, x = (eta, eta').
rho is the density the solvers use when none is given.]] },
  { name = "wagner.data.load", sig = "t = wagner.data.load(path_or_name)",
    summary = "Loads a model data file safely (a sandbox with no libraries, and limits on size, memory, instructions and time).",
    text = [[A name without ".lua" ("lee_airfoil", "goland/goland") loads models/<name>.lua. The file must return a table
of numbers, strings, booleans and tables (shared subtables stay shared). It runs in a Lua state
of its own with no libraries at all: no io, os, require, load, print, math, and no string methods.
Bytecode is refused. Limits (fields of wagner.data, changeable): max_bytes (16 MiB of text),
max_memory (64 MiB allocated by the file's code), max_instructions (50 million), max_seconds
(10 s of wall-clock time, checked every 10000 instructions). Each refusal names the file and
the limit.]] },
  { name = "wagner.data.models_dir", sig = "dir = wagner.data.models_dir()",
    summary = "The folder of the bundled model files.", text = "" },
}
