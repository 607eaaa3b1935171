/* Gaussian radial-basis-function (RBF) networks: the static nonlinear map at the heart of the
 * RBF reduced-order models of unsteady aerodynamics (Zhang et al., Zhang et al. 2012, Sec. II).
 *
 * A network maps an input x (s components) to an output y (l components):
 *
 *     yn_k(xn) = sum_{j<m} W(j,k) exp(-|xn - c_j|^2 / (2 sigma^2))  [+ W(m,k) if bias]
 *     xn_i = (x_i - xmu_i) / xsc_i,       y_k = ymu_k + ysc_k * yn_k
 *
 * Inputs and outputs are normalised inside the object: xmu, ymu are the per-component means of
 * the training data and xsc, ysc the per-component (population) standard deviations, 1 for a
 * constant component. Centres c_j, the spread sigma and all distances live in these normalised
 * coordinates, so a network trained on shifted/scaled data gives the same predictions once
 * un-scaled. (opts.normalize = 0 turns this off: xmu = ymu = 0, xsc = ysc = 1.)
 *
 * Centres (wg_rbf_method):
 *   WG_RBF_ALL     the regularization network: one centre per training sample (m = N);
 *   WG_RBF_RANDOM  m distinct training samples drawn at random (seeded);
 *   WG_RBF_KMEANS  m k-means centres (Lloyd's iteration, k-means++ seeded initialisation);
 *   WG_RBF_OLS     m training samples picked by orthogonal least squares forward selection
 *                  (Chen, Cowan & Grant 1991; multi-output error-reduction ratio).
 * Spread: sigma = d_max / sqrt(2 m) by default (the paper's sigma = d_max / sqrt(2 m1)), with
 * d_max the largest distance between the centres (for OLS, between the candidate centres, i.e.
 * all training samples, since sigma must be fixed before the selection); opts.sigma > 0
 * overrides it (normalised units).
 * sigma_scale multiplies the default rule (see the known issue in docs/methods/rbf.md: with
 * few centres the rule gives a spread too narrow for smooth maps).
 * Weights: the minimum-norm least-squares solution of Phi W = Yn by LAPACK xGELSD (the
 * pseudo-inverse solution W = Phi^+ Yn, singular values below rcond * s_max dropped), or with
 * lambda > 0 the Tikhonov solution min |Phi W - Yn|^2 + lambda |W_rbf|^2 solved as the augmented
 * least-squares problem [Phi; sqrt(lambda) I] W = [Yn; 0] (the bias row is not penalised).
 *
 * Training data are wg_mat real matrices, one sample per row: X is N x s, Y is N x l. Errors
 * are wg_status codes with a message in the caller's wg_err; bad arguments (NaN/Inf data, no
 * samples, more centres than samples, negative lambda, ...) are WG_EARG, wrong shapes WG_EDIM.
 * Training polls wg_interrupted() in the k-means and OLS loops (WG_EINTR).
 * Evaluation of one point is allocation-free given a workspace of wg_rbf_work_size() doubles.
 * Cost: training forms the N x (m + bias) design matrix (N x N for ALL and for the OLS
 * candidates, 8 N^2 bytes), so it is meant for N up to a few thousand samples.
 */
#ifndef WAGNER_RBF_H
#define WAGNER_RBF_H

#include <stddef.h>
#include <stdint.h>

#include "wagner/mat.h"
#include "wagner/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wg_rbf_method {
  WG_RBF_ALL = 0, /* regularization network: every training sample is a centre */
  WG_RBF_RANDOM,  /* generalised network, centres drawn at random from the samples */
  WG_RBF_KMEANS,  /* generalised network, k-means centres */
  WG_RBF_OLS      /* generalised network, orthogonal-least-squares forward selection */
} wg_rbf_method;

typedef struct wg_rbf_opts {
  wg_rbf_method method; /* default WG_RBF_ALL */
  int ncentres;         /* m for RANDOM/KMEANS/OLS (1..N); 0 or N for ALL. Default 0 */
  double sigma;         /* spread in normalised units; 0 = d_max / sqrt(2 m). Default 0 */
  double lambda;        /* Tikhonov parameter >= 0. Default 0 */
  double rcond;         /* xGELSD cut-off; < 0 = machine precision. Default -1 */
  int bias;             /* 1: add a constant term per output. Default 0 */
  int normalize;        /* 1: normalise inputs and outputs (see above). Default 1 */
  uint64_t seed;        /* seed of RANDOM and KMEANS. Default 1 */
  int kmeans_maxit;     /* Lloyd iterations at most (stops earlier when stable). Default 100 */
  double sigma_scale;   /* the default spread is sigma_scale * d_max / sqrt(2 m) (0 counts as
                           1); ignored when sigma > 0. Default 1 (the paper's rule) */
} wg_rbf_opts;

/* "all", "random", "kmeans", "ols" ("?" for an invalid value); and back: 1 and *m set if s is
 * one of those names, else 0. */
const char *wg_rbf_method_name(wg_rbf_method m);
int wg_rbf_method_parse(const char *s, wg_rbf_method *m);

/* Fills the defaults listed above. */
void wg_rbf_opts_default(wg_rbf_opts *opts);

/* A trained network: one malloc'd block, released by wg_rbf_free. Immutable after training. */
typedef struct wg_rbf wg_rbf;

/* Facts about a trained network. */
typedef struct wg_rbf_info {
  int s, l;         /* input and output dimensions */
  int m;            /* number of centres */
  int nsamples;     /* N, training samples */
  int bias;         /* 1 if a constant term is present */
  wg_rbf_method method;
  double sigma;     /* spread, normalised units */
  double dmax;      /* largest distance between centres (candidates for OLS), normalised */
  double lambda;    /* Tikhonov parameter used */
  int rank;         /* effective rank of the (augmented) least-squares matrix */
  double train_rms; /* RMS training error over all samples and outputs, output units */
  int kmeans_iters; /* Lloyd iterations done (KMEANS), else 0 */
  size_t bytes;     /* size of the object's block */
} wg_rbf_info;

/* The parts of a trained network, enough to rebuild it bit for bit (serialisation). All arrays
 * are column-major doubles in the network's normalised units, as described at the top. */
typedef struct wg_rbf_parts {
  int s, l, m, bias, nsamples; /* inputs, outputs, centres, bias 0/1, training samples N */
  wg_rbf_method method;
  double sigma, dmax, lambda, train_rms;
  int rank;
  const double *centres; /* s x m (centre j at centres + j*s), normalised input units */
  const double *weights; /* (m + bias) x l, normalised output units; row m is the bias */
  const double *xmu, *xsc; /* s each: x_n = (x - xmu) / xsc */
  const double *ymu, *ysc; /* l each: y = ymu + ysc * y_n */
} wg_rbf_parts;

/* Fills p with the parts of net; the pointers point into net (valid while net lives). */
void wg_rbf_get_parts(const wg_rbf *net, wg_rbf_parts *p);
/* Rebuilds a network from its parts (copied; p's arrays may be freed afterwards). Validates
 * everything first: s, l, m, nsamples >= 1, bias 0 or 1, method one of the four, m = nsamples
 * for WG_RBF_ALL and m <= nsamples otherwise, 0 <= rank <= m + bias, sigma > 0, dmax, lambda,
 * train_rms >= 0, all array entries finite, xsc, ysc > 0; WG_EARG naming the bad part
 * otherwise (and *out NULL). The rebuilt network evaluates exactly as the original did; its
 * training error history is train_rms at k = m only (wg_rbf_set_train_errors restores an OLS
 * curve). */
wg_status wg_rbf_from_parts(wg_rbf **out, const wg_rbf_parts *p, wg_err *err);
/* Replaces the recorded training error history (wg_rbf_train_error) by e[0..m-1] (e[k-1] the
 * RMS with the first k centres; each finite and >= 0, or NaN for "not recorded"). For restoring
 * a saved OLS error curve; WG_EARG for a bad value (net unchanged). */
wg_status wg_rbf_set_train_errors(wg_rbf *net, const double *e, wg_err *err);

/* Trains a network on X (N x s) and Y (N x l); opts NULL means the defaults. On success *out
 * holds the new network (free with wg_rbf_free); on failure *out is NULL and err says why. */
wg_status wg_rbf_train(wg_rbf **out, const wg_mat *X, const wg_mat *Y, const wg_rbf_opts *opts,
                       wg_err *err);
/* Frees a network (NULL is fine). */
void wg_rbf_free(wg_rbf *net);

void wg_rbf_get_info(const wg_rbf *net, wg_rbf_info *info);

/* Training RMS error (output units, over all samples and outputs) of the network with the first
 * k centres, k = 1..m. OLS records it for every k during the selection (the model refitted by
 * plain least squares on the first k selected centres, lambda ignored; with a bias the constant
 * is always included); the other methods record only k = m (the final fit, lambda included) and
 * give NaN for k < m. k out of range gives NaN. */
double wg_rbf_train_error(const wg_rbf *net, int k);

/* Centre j (0-based) in input units (s doubles into c); WG_ERANGE for a bad j. */
wg_status wg_rbf_centre(const wg_rbf *net, int j, double *c, wg_err *err);
/* Pointer to the weight matrix ((m + bias) x l, column-major, normalised output units; row m is
 * the bias). Read-only, lives as long as net. */
const double *wg_rbf_weights(const wg_rbf *net);
/* Frobenius norm of the centre weights (rows 0..m-1 of the weight matrix, bias excluded). */
double wg_rbf_weight_norm(const wg_rbf *net);

/* Doubles of workspace wg_rbf_eval needs (s + m). */
size_t wg_rbf_work_size(const wg_rbf *net);
/* y (l doubles) = net(x) (s doubles); work holds wg_rbf_work_size(net) doubles. Allocates
 * nothing. A NaN/Inf in x is WG_EARG. */
wg_status wg_rbf_eval(const wg_rbf *net, const double *x, double *y, double *work, wg_err *err);
/* Y (n x l, created by the caller) = net applied to every row of X (n x s). */
wg_status wg_rbf_eval_many(const wg_rbf *net, const wg_mat *X, wg_mat *Y, wg_err *err);

#ifdef __cplusplus
}
#endif
#endif
