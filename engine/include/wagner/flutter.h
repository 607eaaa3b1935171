/* Flutter solvers: the p-method, the p-k method (Hassig; Nastran's PK and PKNL) and the
 * k-method (V-g), with mode tracking by predictor-corrector continuation and flutter crossings
 * located by root finding. See docs/methods/flutter.md for the equations as implemented.
 *
 * Conventions (model.h): M eta'' + B eta' + K eta = q Q(ik) eta, q = rho V^2 / 2,
 * k = omega bref / V. A root is an eigenvalue s = sigma + i omega (rad/s) of the flutter
 * equation; its damping is reported as g = 2 sigma / omega (Nastran's convention; for the
 * k-method, the structural damping needed for neutral stability) and zeta = -sigma / |s|.
 * g > 0 is unstable. A flutter crossing is where g of a followed root changes sign
 * (k-method: where g crosses the model's structural damping).
 *
 * Following a root: from the last accepted root (s, v) at path position t, the predictor
 * extrapolates s linearly; the corrector converges (by Rayleigh-quotient inverse iteration,
 * each step an LU solve by LAPACK) to the eigenpair nearest the prediction; the step is
 * accepted only if the new eigenvector correlates with the previous one,
 * |v_new^H v| / (|v_new| |v|) >= corr_min, and no other root already holds that eigenvalue;
 * otherwise the step is halved. Roots therefore cannot switch modes where frequencies cross.
 */
#ifndef WAGNER_FLUTTER_H
#define WAGNER_FLUTTER_H

#include "wagner/model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wg_flutter_method {
  WG_FLUTTER_P = 0,  /* eigenvalues of the time-domain state matrix A(V, rho, Mach) */
  WG_FLUTTER_PK = 1, /* Hassig's p-k: [M s^2 + (B - q bref Q_I(k)/(V k)) s + K - q Q_R(k)] */
  WG_FLUTTER_K = 2   /* k-method: (1 + i g) K eta = omega^2 (M + rho bref^2 Q(k) / (2 k^2)) eta */
} wg_flutter_method;

/* A point of the flight path (p and p-k): speed (m/s), density (kg/m^3), Mach number. */
typedef struct wg_flight_point {
  double V, rho, mach;
} wg_flight_point;

typedef struct wg_flutter_opts {
  int nmodes;        /* roots to follow: the nmodes lowest in-vacuo modes (0: all n) */
  int max_iter;      /* corrector iterations (p-k k-iterations, Rayleigh-quotient steps): 60 */
  double tol;        /* relative convergence of the eigenvalue and of k: 1e-10 */
  double k_min;      /* p-k: floor on k in Q_I / k near k = 0: 1e-6 */
  double corr_min;   /* eigenvector correlation needed to accept a step: 0.9 */
  int max_refine;    /* halvings of one step before the solver gives up: 24 */
  double cross_tol;  /* crossing location: relative tolerance in the path parameter: 1e-12 */
  double rho;        /* k-method: density (kg/m^3) */
  double mach;       /* k-method: Mach number */
  void (*progress)(void *ctx, int done, int total); /* called after each point (NULL: none) */
  void *progress_ctx;
  int drop_lost;     /* 1: a root that cannot be followed further is dropped (its later points
                        are NaN, lost_at and lost_why say where and why) and the others go on;
                        0 (default): the solve stops there */
} wg_flutter_opts;

/* Fills the defaults above (rho = WG_RHO_SEA_LEVEL, mach = 0). */
void wg_flutter_opts_default(wg_flutter_opts *o);

/* One followed root at one point. */
typedef struct wg_flutter_root {
  double complex s; /* eigenvalue (rad/s) */
  double V, rho, mach;
  double k;         /* reduced frequency omega bref / V */
  double g;         /* damping, g > 0 unstable */
  int iterations;   /* corrector iterations used at this point */
} wg_flutter_root;

typedef struct wg_flutter_crossing {
  int mode;       /* 0-based index of the followed root */
  int direction;  /* +1: g goes from negative to positive (flutter); -1: restabilisation */
  double t;       /* path parameter: point index (p, p-k) or k-list index (k-method) */
  double V, rho, mach, q, k, omega;
} wg_flutter_crossing;

typedef struct wg_flutter_result {
  wg_flutter_method method;
  int n;                   /* generalized coordinates */
  int npts;                /* points computed (all of them unless the solve stopped) */
  int npts_requested;
  int nmodes;
  wg_flutter_root *roots;  /* npts_requested x nmodes, point-major */
  double complex *shapes;  /* eta part of each root's eigenvector, n per root, largest |entry| = 1 */
  double *invacuo;         /* in-vacuo frequencies of the followed modes (rad/s) */
  int ncross, cap_cross;
  wg_flutter_crossing *cross;
  wg_status status;        /* WG_OK, or why the solve stopped early (roots beyond npts unset) */
  char message[WG_ERR_MSGLEN];
  int *lost_at;            /* per mode: the first point where it was not followed, or -1 */
  char (*lost_why)[WG_ERR_MSGLEN]; /* per mode: why (drop_lost) */
} wg_flutter_result;

/* Solves along a path of flight points (p, p-k) or, for the k-method, over a list of reduced
 * frequencies ks (pts ignored; rho and mach from opts). On success *res holds the result and
 * WG_OK is returned. When the solve fails part-way (a root that cannot be followed, a corrector
 * that does not converge, an interrupt), *res still holds everything up to the failure with
 * res->status and res->message set, and that status is returned (err gets the same message).
 * *res is NULL only when nothing could be computed. Free with wg_flutter_result_free. */
wg_status wg_flutter_solve(const wg_model *m, wg_flutter_method method,
                           const wg_flight_point *pts, int npts, const double *ks, int nk,
                           const wg_flutter_opts *opts, wg_flutter_result **res, wg_err *err);

void wg_flutter_result_free(wg_flutter_result *r);

/* ---- the flutter determinant (det.c) ----
 * A neutral-stability point of a frequency-domain model: Newton's method on the complex
 * equation det D(V, omega) = 0 with
 *   D = K (1 + i g) + i omega B - omega^2 M - (rho V^2 / 2) Q(i omega bref / V; Mach)
 * (two real unknowns V > 0, omega > 0) from a guess; g is the model's structural damping. This
 * is the exact p-method of a model known only in the frequency domain (tabulated Q(ik), exact
 * Theodorsen): no rational approximation and no k-iteration. The determinant is evaluated as
 * det(M^-1 D / omega0^2) (LAPACK) so its size does not depend on the model's units. */
typedef struct wg_flutter_det_opts {
  int max_iter; /* Newton iterations (default 50) */
  double tol;   /* on the relative change of V and omega (default 1e-12; at least 1e-15) */
} wg_flutter_det_opts;

typedef struct wg_flutter_det_result {
  double V, omega, k, q; /* the flutter point: speed, frequency (rad/s), reduced frequency, q */
  int iterations;
  double residual;       /* |det(M^-1 D / omega0^2)| at the point */
} wg_flutter_det_result;

void wg_flutter_det_opts_default(wg_flutter_det_opts *o);
/* WG_EARG for a model without Q or a guess/option out of range; WG_ENOCONV (err names V, omega
 * and the residual) when Newton fails; WG_EINTR when interrupted. */
wg_status wg_flutter_det(const wg_model *m, double rho, double mach, double V0, double omega0,
                         const wg_flutter_det_opts *opts, wg_flutter_det_result *r, wg_err *err);

/* The International Standard Atmosphere (ICAO Doc 7488 / ISO 2533, the U.S. Standard
 * Atmosphere 1976 below 86 km) at geopotential altitude h (m), -2000 <= h <= 84852:
 * temperature (K), pressure (Pa), density (kg/m^3), speed of sound (m/s). WG_ERANGE outside. */
wg_status wg_isa(double h, double *T, double *p, double *rho, double *a, wg_err *err);

#ifdef __cplusplus
}
#endif
#endif
