-- Reference entries for the rational function approximation of Q(ik) and its state space.
return {
  { name = "wagner.rfa.fit", sig = "r = wagner.rfa.fit(source, {method =, nlags =, lags =, optimize =, exact_k0 =, weights =, k =, mach =, max_iter =, relax =, tol =})",
    summary = "Fits Q(ik) tabulated at reduced frequencies with a rational function: Roger, matrix Pade or minimum state.",
    text = [[source is a wagner.Model (its Q is evaluated at opts.k and opts.mach) or a table
{k = {...}, Q = {Q1, Q2, ...}} of increasing k >= 0 and n x n matrices.
method = "roger" (default): Q = A0 + A1 ik + A2 (ik)^2 + sum_j A_{2+j} ik/(ik + b_j);
"pade": the same with lags b_{j,c} per column c; "minstate": Q = A0 + A1 ik + A2 (ik)^2 +
D (ik I - R)^-1 E ik with R = -diag(b) (Karpel), D and E by alternating least squares with
relaxation (relax, default 0.5; max_iter iterations, default 200).
nlags: lags (per column for Pade; lag states for minimum state); default 2 (4 for minimum
state). lags: initial lags, default b_j = 1.7 k_max (j/(nlags+1))^2 (Dimitriadis 2008 Eq. 50).
optimize = true optimises the lags (NLopt BOBYQA on log b; Pade column by column).
exact_k0 = true makes the fit exact at k = 0 (which must be tabulated). weights: one per k.
Each element's error is normalised by its largest |Q_ij(k)|; r:info() reports the weighted
RMS and the maximum, r:errors() every element at every k (docs/methods/rfa.md).]] },
  { name = "RFA:eval", sig = "Q = r:eval(k)", summary = "The fitted Q(ik) at any k >= 0 (n x n complex).", text = "" },
  { name = "RFA:info", sig = "t = r:info()",
    summary = "method, n, nlags, states (aerodynamic lag states), rms, max_err, iterations, lags, k.",
    text = [[lags is a list (Roger, minimum state) or one list per column (Pade).]] },
  { name = "RFA:errors", sig = "list = r:errors()",
    summary = "For each tabulated k, the n x n matrix of normalised errors |Qfit_ij - Q_ij| / max_k |Q_ij|.", text = "" },
  { name = "RFA:coefficients", sig = "c = r:coefficients()",
    summary = "Copies of A0, A1, A2 and A = {A3, ...} (Roger, Pade) or D, E (minimum state).", text = "" },
  { name = "RFA:model", sig = "m = r:model(base)",
    summary = "A wagner.Model with base's M, B, K and the fit's aerodynamics, including the augmented state space for the p-method (P-LS).",
    text = [[States x = (eta, eta', lag states): n per lag for Roger, one per lag and column for
Pade, nlags for minimum state (Dimitriadis 2008 Eqs. 51-52; docs/methods/rfa.md).]] },
  { name = "RFA:close", sig = "r:close()", summary = "Frees the fit now (safe to call twice).", text = "" },
  { name = "RFA:__tostring", sig = "print(r)", summary = "Method, sizes, lag states and the errors on one line.", text = "" },
}
