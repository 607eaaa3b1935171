-- Reference entries for modal models with tabulated Q(ik) and for matrix files (Nastran
-- OUTPUT4, CSV). Method notes: docs/methods/modal.md.
return {
  { name = "wagner.model.modal",
    sig = "m = wagner.model.modal{ M =, K =, k =, Q = [, B = | zeta =] [, g =, bref =, mach =, interpolation =, mach_interpolation =, extrapolate =, names =, symmetry_tol =] }",
    summary = "A modal model M eta'' + B eta' + K eta = q Q(ik; Mach) eta with Q tabulated at reduced frequencies k (and Mach numbers).",
    text = [[M, K (and B): n x n real generalized mass, stiffness (and viscous damping) matrices, as
wagner.Matrix or tables of rows; SI units for dimensional models. q = rho V^2 / 2 and
k = omega bref / V, bref the reference semi-chord in m (default 1). Q is the generalized
aerodynamic force per unit dynamic pressure and unit eta, positive on the right-hand side.

k: the tabulated reduced frequencies, strictly increasing and >= 0 (a list or a vector). Q is
  * a list of n x n matrices, one per k (one Mach number: `mach`, default 0);
  * one matrix holding every table side by side (n x n*nk*nmach) or stacked (n*nk*nmach x n),
    all k of the first Mach number first;
  * a table keyed by Mach number, { [0.5] = {Q1, Q2, ...}, [0.8] = ... } (each value a list of
    nk matrices or one matrix of them side by side); or, with mach = {m1, m2, ...}, a list of
    such entries in the order of mach.
Tables may be real or complex.

Damping: B, or zeta = {zeta_1, ...} modal damping ratios converted to
B = diag(2 zeta_i omega_i m_i), omega_i = sqrt(K_ii / M_ii) (needs diagonal M and K); g is a
uniform hysteretic damping kept as the model's g (K -> (1 + i g) K in the k-method).

Interpolation in k: "spline" (default: cubic spline of the real and imaginary parts of every
element, not-a-knot ends; 3 points give the parabola, 2 the line) or "linear". In Mach:
"linear" (default) between the neighbouring Mach numbers, or "nearest". A tabulated (k, Mach)
returns the table exactly. k outside [k_1, k_m] is an error unless extrapolate = true (the end
cubic or segment is continued): tabulate k = 0 to cover k -> 0. Mach numbers outside the table
are always an error.

Checks (each error names the matrix, the entry and the numbers): sizes; no NaN or Inf; M and K
symmetric to symmetry_tol (default 1e-6) times max|a_ij| (they are stored symmetrized); M
positive definite (Cholesky); k and Mach strictly increasing. names = {"1st bending", ...}
labels the coordinates (see wagner.model.modal_table).]] },

  { name = "wagner.model.from_csv",
    sig = "m = wagner.model.from_csv{ M = file, K = file, Q = file(s), k =, bref = [, dir =, B = file, mach =, zeta =, g =, order =, ...] }",
    summary = "A modal model read from plain-text/CSV matrix files (see wagner.io.csv.read).",
    text = [[dir, when given, is prefixed to every relative file name. M, K, B: n x n real files.
Q: one file with the nk (times nmach) tables side by side, n rows and n*nk columns when real, or
2*n*nk columns when complex, stored as re,im pairs of columns (column 2j-1 the real, 2j the
imaginary part of column j); or a list of nk files, one per k (n x n or n x 2n); or a table
keyed by Mach number whose values are such files or lists. With several Mach numbers in one
file the tables run over k for each Mach number (order = "mach", the default) or over Mach for
each k (order = "k"). k, mach and zeta may be lists, vectors or file names. bref is required.
The other options are those of wagner.model.modal.]] },

  { name = "wagner.model.from_op4",
    sig = "m = wagner.model.from_op4{ file =, k =, bref = [, M = \"MHH\", B = \"BHH\", K = \"KHH\", Q = \"QHH\", mach =, order =, zeta =, g =, ...] }",
    summary = "A modal model read from a Nastran OUTPUT4 ASCII file (MHH, BHH, KHH, QHH).",
    text = [[M, B, K, Q name the matrices in the file (defaults MHH, BHH, KHH, QHH); B is optional
when left at its default (B = false ignores it). OUTPUT4 files carry no reduced frequencies or
Mach numbers, so k (required) and mach (default 0) are given here, and bref (required, the
reference semi-chord: Nastran's REFC / 2). Q layouts: one matrix with every n x n table side
by side (n x n*nk*nmach, Nastran's QHH) or stacked (n*nk*nmach x n), ordered over k for each
Mach number (order = "mach", default) or over Mach for each k (order = "k"); a list of names,
one per Mach number (each n x n*nk), or one per (Mach, k) pair (each n x n, in `order`). The
other options are those of wagner.model.modal.]] },

  { name = "wagner.model.modal_table",
    sig = "t = wagner.model.modal_table(m)",
    summary = "The tables of a modal model: n, bref, g, k, mach, names, interpolation, mach_interpolation, extrapolate, Q[imach][ik].",
    text = [[Q[i][j] is a copy of the n x n complex table at Mach number mach[i] and reduced
frequency k[j]. An error for a model that is not modal.]] },

  { name = "wagner.io.op4.read",
    sig = "mats, headers = wagner.io.op4.read(path)",
    summary = "Every matrix of a Nastran OUTPUT4 ASCII file, as a table name -> wagner.Matrix.",
    text = [[A matrix whose header declares more than wagner.io.op4.max_elements elements (default 2^24,
a 4096 x 4096 complex matrix) is refused before anything is allocated; raise the field to read
a larger one. Reads real and complex, single and double precision (types 1-4), dense columns and
sparse strings (IS = IROW + 65536 (L + 1) headers, or BIGMAT files with negative NROW and
L + 1, IROW headers). Numbers are read by the field width of the header's format (e.g. 3E23.16,
5E16.9), so fields that run together are split correctly; E and D exponents and Fortran's
letterless three-digit exponents are accepted. Everything is read into double precision. A
repeated name gets "#2", "#3", ... headers lists the matrices in file order as
{name =, rows =, cols =, form =, type =, bigmat =, line =}. Errors give the file, the line and
what was expected: "x.op4:17: column 3 of KHH announces 8 words (4 double-precision numbers)
but 3 numbers follow". Binary OUTPUT4 files are refused.]] },

  { name = "wagner.io.op4.write",
    sig = "wagner.io.op4.write(path, {NAME = A, ...} or {{\"NAME\", A}, ...} [, {storage =, precision =, exponent =}])",
    summary = "Writes matrices to a Nastran OUTPUT4 ASCII file.",
    text = [[A map is written in name order, a list of pairs in its order. storage: "dense"
(default; each column from its first to its last nonzero row), "strings" (sparse strings,
fewer than 65536 rows) or "bigmat". precision: "double" (default, types 2 / 4, 1P,3E23.16: the
numbers read back exactly) or "single" (types 1 / 3, 1P,5E16.9). exponent: "E" (default) or
"D". Names have 1 to 8 characters without blanks; values must be finite. The form is 6 for an
exactly symmetric matrix, 1 for another square one, 2 otherwise.]] },

  { name = "wagner.io.csv.read",
    sig = "A = wagner.io.csv.read(path [, {complex = true}])",
    summary = "A matrix from a plain-text table (comma, semicolon or blank separated).",
    text = [[One row per line; lines starting with # or % are comments; a first line without any
number is a header and skipped; numbers may use E or Fortran D exponents. Every row must have
as many values as the first; NaN and Inf are refused. With complex = true the columns are read
as re,im pairs (an even number of columns). Errors give the file and the line.]] },

  { name = "wagner.io.csv.write",
    sig = "wagner.io.csv.write(path, A [, {digits = 17}])",
    summary = "Writes a matrix as comma-separated text (complex as re,im pairs of columns).",
    text = [[17 significant digits (the default) read back exactly.]] },
}
