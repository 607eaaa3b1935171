/* Nonlinear elements and their composition with a model into a first-order system.
 *
 * Every element acts through one scalar channel built from the model's coordinates eta
 * (n of them) and their rates:
 *
 *     u = a . eta + (d . eta') / U          (d = NULL for structural elements)
 *     v = a . eta'                          (the rate of the structural part of u)
 *
 * and adds the generalized force  f = -F(u, v, z) w  to the right-hand side of
 * M eta'' + B eta' + K eta = q Q eta + f,  where w = a unless given (a collocated element
 * does work -F du). Aerodynamic elements (stall) multiply F by rho U^2. z are the element's
 * internal states (Bouc-Wen hysteresis), z' = Z(u, v, z).
 *
 * Kinds and their laws, with du = u - u0 (the offset u0 shifts every law; default 0) and k_lin
 * the stiffness the linear model already has on the channel, subtracted so that the element's
 * law is the total (default 0; every kind but STALL, which refuses a nonzero k_lin):
 *   POLY      F = sum_{j=1}^{order} k_j du^j - k_lin u   (cubic: k_3 only, or any order)
 *   FREEPLAY  F = K (du - delta) above the gap, K (du + delta) below, 0 inside
 *             (Dimitriadis 2008 Eq. 54, with offset u0, half-gap delta), minus k_lin u;
 *             switching functions du - delta, du + delta (modes (+1, +1): above, (-1, -1):
 *             below, (-1, +1): inside; (+1, -1) cannot occur with delta >= 0 and is read as
 *             above)
 *   PWL       F continuous piecewise linear in du: slopes s_0..s_nb between breakpoints
 *             b_1 < ... < b_nb, F(b_1) = f_1 (preload); minus k_lin u; switching functions
 *             du - b_i (with modes, the region is the number of modes equal to +1)
 *   FRICTION  F = F_c tanh(v / v_s)  (v_s > 0, smoothing) or F_c sign(v) (v_s = 0, with the
 *             switching function v; sign(0) = +1); minus k_lin u
 *   BOUCWEN   F = alpha k du + (1 - alpha) k z - k_lin u,
 *             z' = v (A - (beta sign(v z) + gamma) |z|^nexp)   (nexp >= 1; one state)
 *                = v (A - gamma |z|^nexp) - beta |v| z |z|^(nexp-1),
 *             switching function v (the kink of |v|; with a mode, |v| = mode v); the kink of
 *             |z| (nexp = 1 only, and only in dZ/dz) is taken from z itself
 *   STALL     F = rho U^2 sum_j c_j du^j  for j = 2..order (the polynomial part beyond the
 *             linear aerodynamics the model already has), u = the effective angle of attack
 *             alpha + h'/U + (1/2 - a) b alpha'/U of Abdelkefi & Ghommem 2013 Eq. (4), w the lift/moment
 *             direction (Abdelkefi & Ghommem 2013 Eqs. 2-3): for NATA, a = (0, 1), d = (1, (1/2 - a) b),
 *             w = s (-b c_l_alpha, b^2 c_m_alpha), c_3 = c_s gives f = the cubic part of
 *             (-L, M)
 *
 * Each element gives F and its partial derivatives F_u, F_v, F_z and, for internal states, Z,
 * Z_u, Z_v, Z_z, and the parameter derivative of F (and Z) with respect to each of its named
 * coefficients. Where F is nonsmooth it reports switching functions and evaluates the branch
 * given by the modes when asked to (the smooth continuation of that branch).
 *
 * Storage: a, d and w are malloc'd and owned by the element (wg_nl_free frees them); set d and
 * w with wg_nl_set_d / wg_nl_set_w, which copy.
 */
#ifndef WAGNER_NL_H
#define WAGNER_NL_H

#include "wagner/model.h"
#include "wagner/system.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wg_nl_kind {
  WG_NL_POLY,
  WG_NL_FREEPLAY,
  WG_NL_PWL,
  WG_NL_FRICTION,
  WG_NL_BOUCWEN,
  WG_NL_STALL,
  WG_NL_KIND_COUNT
} wg_nl_kind;

#define WG_NL_MAXORDER 9
#define WG_NL_MAXBP 16

typedef struct wg_nl {
  wg_nl_kind kind;
  int n;                  /* coordinates of the model it is meant for */
  double *a, *d, *w;      /* n each, owned; d and w may be NULL (w NULL: w = a) */
  double k_lin;           /* linear stiffness on the channel already in the model */
  int relative;           /* 1: stiffness-like coefficients (POLY k_j, FREEPLAY K, PWL slopes
                             and f1, BOUCWEN k, k_lin) are multiples of the model's linear
                             stiffness on the channel, a^T K a; wg_system_model scales them
                             (wg_nl_scale). FRICTION's F_c is a force and is not scaled; STALL
                             refuses relative = 1 */
  double u0;              /* offset */
  /* POLY: k[1..order]; STALL: c[2..order] (in k[]) */
  int order;
  double k[WG_NL_MAXORDER + 1];
  /* FREEPLAY */
  double K, delta;
  /* PWL: nb breakpoints, nb + 1 slopes, the force f1 at the first breakpoint */
  int nb;
  double bp[WG_NL_MAXBP], slope[WG_NL_MAXBP + 1], f1;
  /* FRICTION */
  double Fc, vs;
  /* BOUCWEN */
  double bw_alpha, bw_k, bw_A, bw_beta, bw_gamma, bw_n; /* bw_n: the exponent nexp */
  char name[32];          /* for messages and parameter names ("cubic", "freeplay", ...) */
} wg_nl;

/* What an element evaluates at one channel value. */
typedef struct wg_nl_eval {
  double F, Fu, Fv, Fz;   /* Fz: with respect to its internal state (0 if none) */
  double Z, Zu, Zv, Zz;   /* internal state rate and its derivatives (0 if none) */
  double FU, Frho;        /* explicit dependence of F on the flow at fixed u (STALL:
                             2 rho U P(du), U^2 P(du); 0 for structural kinds) */
} wg_nl_eval;

/* Allocates an element of the given kind for n coordinates: a (zeroed), no d, no w, name =
 * the kind's name, order 3 (POLY, STALL), nb = 1 with bp = 0 (PWL), Bouc-Wen A = 1,
 * beta = gamma = 0.5, nexp = 1, alpha = 0; every other coefficient 0. */
wg_nl *wg_nl_new(wg_nl_kind kind, int n, wg_err *err);
/* A deep copy (the system keeps its own). */
wg_nl *wg_nl_copy(const wg_nl *e, wg_err *err);
void wg_nl_free(wg_nl *e);
/* Sets d (or w) to a copy of the n values at v, or clears it when v is NULL. */
wg_status wg_nl_set_d(wg_nl *e, const double *v, wg_err *err);
wg_status wg_nl_set_w(wg_nl *e, const double *v, wg_err *err);
/* Checks the element's fields (WG_EARG naming the field and its value). */
wg_status wg_nl_check(const wg_nl *e, wg_err *err);
/* "poly", "freeplay", "pwl", "friction", "boucwen", "stall". */
const char *wg_nl_kind_name(wg_nl_kind k);

/* Internal states (1 for BOUCWEN, else 0) and switching functions of an element. */
int wg_nl_nz(const wg_nl *e);
int wg_nl_nsw(const wg_nl *e);
/* F and derivatives at (u, v, z). modes: the element's nsw modes, or NULL to pick the
 * branches from u and v. U, rho: the flow (STALL multiplies by rho U^2). */
void wg_nl_eval_at(const wg_nl *e, double u, double v, double z, const int *modes, double U,
                   double rho, wg_nl_eval *out);
/* The element's switching functions at (u, v) into g[nsw]. */
void wg_nl_switching(const wg_nl *e, double u, double v, double *g);
/* Multiplies the stiffness-like coefficients (those `relative` names) by kref and clears
 * relative: the element with absolute coefficients (what wg_system_model evaluates). */
void wg_nl_scale(wg_nl *e, double kref);

/* Named coefficients of an element, for continuation in them:
 *   POLY "k1".."k<order>"; FREEPLAY "K", "delta", "u0"; PWL "f1", "s0".."s<nb>";
 *   FRICTION "Fc", "vs"; BOUCWEN "alpha", "k", "A", "beta", "gamma"; STALL "c2".."c<order>".
 * Returns the count and writes up to max names (static strings; names may be NULL);
 * wg_nl_param_get/set read and write by index (set does not check: use wg_nl_check);
 * wg_nl_param_dF / wg_nl_param_dZ give dF/d(coefficient), dZ/d(coefficient) at (u, v, z),
 * with the coefficients as they stand (relative ones unscaled); wg_nl_param_scaled says
 * whether coefficient i is one that `relative` scales. */
int wg_nl_param_names(const wg_nl *e, const char **names, int max);
double wg_nl_param_get(const wg_nl *e, int i);
void wg_nl_param_set(wg_nl *e, int i, double v);
double wg_nl_param_dF(const wg_nl *e, int i, double u, double v, double z, const int *modes,
                      double U, double rho);
double wg_nl_param_dZ(const wg_nl *e, int i, double u, double v, double z, const int *modes);
int wg_nl_param_scaled(const wg_nl *e, int i);

/* ---- composition -------------------------------------------------------------------------
 * The system of a model with time-domain form (model->A and model->G) and elements:
 *
 *     x = (eta, eta', aerodynamic states, element internal states z)
 *     x' = A(U, rho, Mach) x_lin + G(U, rho, Mach) sum_e f_e(x),   z_e' = Z_e,
 *     f_e = -F_e(u_e, v_e, z_e) w_e,  u_e = a_e . eta + d_e . eta' / U,  v_e = a_e . eta'.
 *
 * Parameters: "U" (speed, m/s; U* for nondimensional sections), "rho", "mach", then each
 * element's coefficients as "<element name>.<coefficient>" (a name that repeats gets "#2",
 * "#3", ... from its second use on; the copies carry the unique names). A, G and their
 * U-derivatives (central differences of A and G in U, one-sided when U < h) are cached and
 * refreshed when U, rho or Mach change, so f, jac and sw allocate nothing. The Jacobian is
 * analytic (chain rule through u_e and v_e); df/dU uses the cached dA/dU, dG/dU plus the
 * elements' explicit dependence on U (STALL's rho U^2 and the 1/U in u); df/drho and df/dMach
 * difference A and G on demand; element coefficients use wg_nl_param_dF / dZ. Alin is A padded
 * with zero rows and columns for the z states (the hybrid scheme's linear part). n2 = n.
 * Switching functions are the elements' in order, and sys->mode is sliced the same way.
 *
 * The elements are copied; relative elements keep their coefficients (and parameter values)
 * as given and are evaluated through a scaled shadow (wg_nl_scale by a^T K a, K the model's
 * structural stiffness). The model is not copied: it must outlive the system. U must be > 0
 * when an element has a rate term d. Errors: WG_EUNSUPPORTED for a model without A or G,
 * WG_EDIM for an element made for another n, WG_EARG for a bad element (wg_nl_check), a
 * relative element with a^T K a <= 0 or a parameter name that does not fit, WG_ERANGE for more
 * than WG_SYS_MAXP parameters. */
wg_system *wg_system_model(const wg_model *m, int ne, const wg_nl *const *e, double U,
                           double rho, double mach, wg_err *err);

/* How an element is placed on a model's coordinates: by one coordinate (dof_name, a name of
 * the model's own, wg_model_coord_index; or has_dof and dof, its 1-based number), giving a = e_dof, or by
 * the weights a; d and w (n each) optional (NULL: none, w = a). dof_name wins over dof, and a
 * coordinate over a. */
typedef struct wg_nl_channel {
  const char *dof_name;    /* NULL: none */
  int has_dof;             /* 1: dof is given */
  int dof;                 /* 1-based coordinate number */
  const double *a, *d, *w; /* n each, or NULL */
} wg_nl_channel;

/* A new element of t's kind and coefficients (t's own vectors and n are ignored) on the
 * coordinates of model m through channel c (its coefficients are checked by wg_system_model,
 * or wg_nl_check). NULL with err on a name the model does not have (the message lists the
 * ones it has), a dof out of 1..n, or no channel at all. The caller frees it (wg_nl_free). */
wg_nl *wg_nl_on_model(const wg_nl *t, const wg_model *m, const wg_nl_channel *c, wg_err *err);

/* The i-th element copy of a composed system (0-based; coefficients as given, relative ones
 * unscaled), or NULL when s is not a composed system or i is out of range. Read it; set its
 * coefficients through wg_system_set_param, which keeps the evaluated shadow in step. */
wg_nl *wg_system_model_element(wg_system *s, int i);

#ifdef __cplusplus
}
#endif
#endif
