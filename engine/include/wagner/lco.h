/* Limit-cycle extraction from a trajectory, and the amplitude spectrum of one signal.
 *
 * Input is plain arrays in wg_traj's layout (ode.h): n samples at strictly increasing times
 * t[k] (non-uniform spacing allowed), states x[k * nx + i]. Nothing here depends on the
 * integrator; pass tr->n, tr->t, tr->x, tr->nx.
 *
 *   wg_lco_opts o;  wg_lco_opts_default(&o);          // then override fields
 *   wg_lco_result *r = NULL;
 *   if (wg_lco_analyze(tr->n, tr->t, tr->nx, tr->x, &o, &r, &err) == WG_OK) { ... }
 *   wg_lco_result_free(r);
 *
 * What wg_lco_analyze does, in order:
 *  1. Window. Samples with t >= t_skip are analysed (t_skip defaults to the middle of the
 *     record: the first half is treated as transient). At least 4 samples must remain.
 *  2. Per-state extremes and mean over the window. The extreme over a span [ta, tb] is that
 *     of the local interpolant: every sample in the span that is a discrete local extreme,
 *     and the span's first and last samples, is refined by the interpolating polynomial
 *     through the 6 samples around it (quintic, the stencil shifted towards the larger
 *     neighbour, the record's samples outside the span included), extremised over the two
 *     intervals beside the sample clipped to [ta, tb]; the largest wins (a candidate whose
 *     refinement cannot beat the best so far is skipped). So the extremes are accurate even
 *     with coarse sampling. The mean is the integral of the piecewise interpolant (8
 *     neighbouring samples per interval) divided by the length. Both are replaced in step 6
 *     by their values over whole cycles when there are any: a partial cycle biases the mean,
 *     and a window edge that cuts a peak biases the extremes low (the old window maximum
 *     could be the record's last sample itself, 2e-3 low at 10 points per period).
 *  3. Settled? If the largest half peak-to-peak amplitude over all states is <= decay_tol
 *     (default 1e-8 times the largest |x| anywhere in the record), the result is DECAYED.
 *  4. Cycles. The reference state (opts.state, default the one with the largest amplitude
 *     over the window, step 2) defines the Poincare section: its upward crossings through its window mean, each
 *     located by the root of the quintic through the 6 samples around the sign change. If
 *     the caller passes Poincare event times (from the integrator's Poincare section, events
 *     with index -1 in wg_traj), those inside the window are used instead. Consecutive
 *     crossings bound one cycle; each cycle's maximum P_j and minimum Q_j of the reference
 *     state are its extremes over [t_j, t_j+1] as in step 2 (one peak per cycle, so a second
 *     harmonic's extra local maxima do not count as peaks).
 *  5. Classification, on the last npeaks cycles:
 *       rel_change = max_j max(|P_{j+1} - P_j|, |Q_{j+1} - Q_j|) / h_last,
 *     with h_last = (P - Q) / 2 of the last cycle (relative to the oscillation, not to the
 *     value of x, so an offset mean cannot hide a change).
 *       LCO        at least npeaks cycles and rel_change <= tol;
 *       GROWING    otherwise, if the cycle half-ranges h_j rise over the window's cycles
 *                  by more than tol * max h, never falling by more than tol/2 * max h from
 *                  one cycle to the next (slack for the peaks' interpolation jitter);
 *       DECAYED    ... the same, falling (still oscillating, but settling);
 *       UNSETTLED  anything else: not converged, quasi-periodic, chaotic, or too few
 *                  cycles to tell.
 *     With no complete cycle in the window (a non-oscillatory record) the reference state's
 *     change over the second half of the window is compared with that over the first:
 *     smaller is DECAYED, larger is GROWING.
 *  6. Period: the least-squares slope of crossing time against crossing number (crossing
 *     errors average out as m^-3/2 over m cycles); frequency = 1/T, omega = 2 pi / T.
 *     For an LCO the period is fitted over the converged tail of cycles (those whose P_j and
 *     Q_j lie within tol * h_last of the last cycle's), else over all of them. The span of
 *     whole cycles [t_first, t_last] is that of the fit: the tail's for an LCO, else from the
 *     window's first crossing to its last. The mean of every state is taken over it, and so
 *     are max/min/amp as in step 2 (a state's extreme that a window edge cuts lies whole one
 *     period further in; an extreme on the span's ends, such as a velocity's on the reference
 *     crossings, is found from either end). For an LCO, max/min/amp are instead refined by
 *     phase folding: the samples of the tail, placed at their phase ((t - t_first) / T mod 1)
 *     and sorted (phases closer than 0.3 of the mean spacing thinned out), sample one cycle
 *     densely when the cycles' phases interleave (20 samples per period over 40 cycles behave
 *     like 800 per period). The discrete extreme of the fold is refined by the quintic (same
 *     safeguard) through nodes around it picked at least g apart in phase, g half the largest
 *     gap between folded phases within 3 raw steps of it: about a folded spacing when the
 *     phases interleave, while a step that nearly divides the period (the phases of
 *     successive cycles then drift little and bunch into clusters) gives nodes one per
 *     cluster, as good as the raw record's and never worse (near-duplicate nodes made the
 *     former cubic fall back to the discrete extreme: 1.8e-3 low at 50 points per period).
 *     Folding assumes the motion is periodic to within tol, which is what LCO asserts; where
 *     another state is still converging more slowly than the reference, the fold mixes
 *     cycles that differ and is only good to that difference (seen: 7e-5). The means stay
 *     on the raw record (they need no phase consistency between cycles).
 *
 * Accuracy (measured on sines at 20 non-uniform points per period, spacing +-40 %, 40 cycles
 * in the window, 16 random samplings): period <= 4e-8 relative; LCO extremes and amplitude
 * <= 4e-8 and means <= 5e-8 of the amplitude. Where the fold is no denser than the record
 * (uniform steps dividing the period, or nearly) and for extremes over whole cycles of the
 * raw record, the extremes are as good as the quintic on the record: a peak midway between
 * samples at N uniform points per period reads low by (225/46080) (2 pi / N)^6 of the
 * amplitude per harmonic of unit amplitude (the interpolation remainder; k^6 times that for
 * the k-th harmonic): 3e-4 at N = 10, 4.7e-6 at 20, 2e-8 at 50. Single-cycle peaks (peaks[], troughs[], from
 * the raw record) are good to ~2e-5 of the amplitude at that sampling (the cubic would give
 * 7e-4), varying from cycle to cycle, which is the floor for tol: the default 1e-3 is safe
 * down to ~10 samples per period of the highest harmonic that matters. The interpolants are
 * local polynomials of degree 5-7: at a kink (freeplay, impacts) they are only as good as
 * the sampling around it; an extreme falls back to the cubic, then to the sample itself,
 * when the quintic stands further out than the spread of the 4 samples around it.
 *
 * Units: those of t and x. Frequencies are in cycles per unit of t (Hz for seconds).
 */
#ifndef WAGNER_LCO_H
#define WAGNER_LCO_H

#include "wagner/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wg_lco_kind {
  WG_LCO_DECAYED = 0,  /* settled (or settling monotonically) to an equilibrium */
  WG_LCO_LCO = 1,      /* converged periodic motion */
  WG_LCO_GROWING = 2,  /* cycle amplitude increasing beyond tol */
  WG_LCO_UNSETTLED = 3 /* not converged, quasi-periodic, chaotic or too short to tell */
} wg_lco_kind;

/* "decayed", "lco", "growing", "unsettled" (never NULL). */
const char *wg_lco_kind_name(wg_lco_kind k);

typedef struct wg_lco_opts {
  double t_skip;          /* absolute time before which the record is transient;
                             NaN (default): the middle of the record */
  int state;              /* reference state for period and peaks (0-based);
                             -1 (default): the state with the largest amplitude, or
                             the coordinate one when ncoord > 0 */
  int ncoord;             /* > 0 with state = -1: the states 0..ncoord-1 are coordinates, and
                             the reference is the coordinate with the largest peak-to-peak over
                             the record's second half, not an aerodynamic lag state that may
                             swing more (0, default: any state; ignored unless ncoord <= nx
                             and the record has 4 samples or more) */
  double tol;             /* convergence tolerance on rel_change (default 1e-3) */
  int npeaks;             /* cycles whose peaks are compared, >= 2 (default 4) */
  double decay_tol;       /* amplitude at or below which the motion counts as settled;
                             NaN (default): 1e-8 * max |x| over the record */
  const double *events;   /* optional Poincare crossing times (increasing; borrowed), e.g.
                             the times of a wg_traj's events with index -1; NULL: locate
                             upward crossings through the mean of the reference state */
  long nevents;
} wg_lco_opts;

/* The defaults documented above. */
void wg_lco_opts_default(wg_lco_opts *o);

typedef struct wg_lco_result {
  wg_lco_kind kind;
  int nx;
  int state;              /* reference state used (0-based) */
  double t_skip;          /* window start actually used */
  long nwindow;           /* samples in the window */
  double decay_tol;       /* the value used */
  /* per state (nx each): extremes, half peak-to-peak amplitude (max - min) / 2, mean; over
     the whole cycles of step 6 when there are any (folded for an LCO), else over the window */
  double *xmax, *xmin, *amp, *mean;
  long ncycles;           /* complete cycles in the window (crossings - 1) */
  long ncycles_fit;       /* cycles of the converged tail used for period and folding
                             (LCO), else ncycles */
  double period, freq, omega; /* NaN when ncycles == 0 */
  int npeaks;             /* values in peaks[] / troughs[] (<= opts npeaks) */
  double *peaks, *troughs;/* the reference state's maxima / minima of the last npeaks
                             cycles, oldest first */
  double rel_change;      /* as in step 5; NaN with fewer than 2 cycles */
  int folded;             /* 1: max/min/amp were refined by phase folding (never the mean) */
  char reason[160];       /* one line saying why kind was chosen, with the numbers (states
                             numbered from 1 there, as users of the Lua face count them) */
} wg_lco_result;

/* Analyses the record. n samples t[n] strictly increasing, x[k * nx + i], all finite.
 * Errors (WG_EARG / WG_ENONFINITE / WG_ENOMEM, message naming the argument and values): nx <
 * 1, n < 4, fewer than 4 samples after t_skip, non-increasing or non-finite times, a NaN or
 * infinite state, bad options (state out of range, tol <= 0, npeaks < 2, decay_tol < 0,
 * events not increasing). On success *out is a new result (free with wg_lco_result_free);
 * on failure *out is NULL. Thread-safe; allocates O(n) scratch, freed before returning. */
wg_status wg_lco_analyze(long n, const double *t, int nx, const double *x,
                         const wg_lco_opts *opts, wg_lco_result **out, wg_err *err);
void wg_lco_result_free(wg_lco_result *r);

/* ---- amplitude spectrum -------------------------------------------------------------------
 * One-sided amplitude spectrum of the signal x[k * stride], k = 0..n-1, sampled at t[k]:
 *   optional resampling onto a uniform grid of nresample points spanning [t[0], t[n-1]] by
 *   the cubic through 4 neighbouring samples (required when t is not uniform to 1e-6 of
 *   the step), optional mean removal, optional periodic Hann window
 *   w_j = (1 - cos(2 pi j / N)) / 2, then a real-to-complex FFT (FFTW3). The amplitudes are
 *   scaled by the window's coherent gain: amp_k = c |X_k| / sum_j w_j with c = 2 except at
 *   DC and Nyquist (c = 1), so a sine of amplitude a centred on bin k (2 <= k <= N/2 - 2 with
 *   the window) reads exactly a. freq_k = k / (N dt).
 *   Dominant frequency: the largest bin above DC, refined by the vertex of the parabola
 *   through the log-amplitudes of it and its two neighbours (k + delta, |delta| <= 1/2);
 *   amp_peak is amp_k divided by the window kernel's response delta bins off centre
 *   (sinc(delta), and / (1 - delta^2) for Hann): the scalloping correction, good to about 1%
 *   given the bias of delta.
 *   With the Hann window the refinement's bias is below about 0.02 bins, so the relative
 *   error of freq_peak is about 0.02 / (number of periods in the record).
 *
 * FFTW: plans are made with FFTW_ESTIMATE and destroyed in each call. FFTW's planner is not
 * thread-safe, so wg_spectrum must not run concurrently in several threads (unless the
 * application has called fftw_make_planner_thread_safe()). */
typedef struct wg_spectrum_opts {
  int hann;          /* 1 (default): periodic Hann window; 0: rectangular */
  int remove_mean;   /* 1 (default): subtract the mean before the transform */
  int resample;      /* 1: resample onto a uniform grid first; 0 (default): t must be uniform */
  long nresample;    /* points of the uniform grid (0, default: n) */
} wg_spectrum_opts;

void wg_spectrum_opts_default(wg_spectrum_opts *o);

typedef struct wg_spectrum {
  long nsamples;     /* N, the length transformed */
  long nf;           /* N / 2 + 1 frequencies */
  double dt, df;     /* sampling step and bin spacing 1 / (N dt) */
  double *freq;      /* nf frequencies, cycles per unit time */
  double *amp;       /* nf amplitudes, units of x */
  long kpeak;        /* the largest bin above DC (0 if nf < 2 or the signal is zero) */
  double freq_peak;  /* refined dominant frequency */
  double amp_peak;   /* amplitude at freq_peak */
} wg_spectrum;

/* Errors: n < 4 (need at least 4 samples), non-increasing or non-finite t, non-finite x,
 * stride < 1, non-uniform t without resample, nresample < 4. On success *out is a new
 * spectrum (free with wg_spectrum_free); on failure NULL. */
wg_status wg_spectrum_compute(long n, const double *t, const double *x, long stride,
                              const wg_spectrum_opts *opts, wg_spectrum **out, wg_err *err);
void wg_spectrum_free(wg_spectrum *s);

#ifdef __cplusplus
}
#endif
#endif
