/*
 * Analysis of a residual (measured minus simulated roll angle): is it
 * white (autocorrelation against its 95 % band, Ljung-Box), where is its
 * power (Welch spectrum with a Hann window, dominant peaks), and how much of
 * it does a candidate effect's signature explain.
 */
#ifndef HOST_SIM_IDENT_RESIDUAL_H
#define HOST_SIM_IDENT_RESIDUAL_H

#include <stddef.h>

#define RESID_MAX_LAG 200u
#define RESID_MAX_PEAKS 3u

typedef struct {
    size_t n;                     /* samples used */
    size_t max_lag;
    double acf[RESID_MAX_LAG + 1u]; /* r_0 = 1 .. r_max_lag */
    double band;                  /* 1.96 / sqrt(n): the 95 % band of a white residual */
    size_t outside_band;          /* lags 1 .. max_lag with |r_k| > band */
    size_t lb_lags;               /* h of the Ljung-Box statistic */
    double ljung_box;             /* Q = n (n + 2) sum_{k<=h} r_k^2 / (n - k) */
    double lb_p_value;            /* chi^2_h tail (Wilson-Hilferty) */
} resid_whiteness;

/* Whiteness of x[n] (mean removed); max_lag <= RESID_MAX_LAG, lb_lags <= max_lag. */
void resid_whiteness_of(const double *x, size_t n, size_t max_lag, size_t lb_lags,
                        resid_whiteness *w);

typedef struct {
    size_t n_freq;      /* bins 0 .. n_freq-1 */
    double df_hz;       /* bin spacing */
    double *freq_hz;    /* [n_freq] */
    double *psd;        /* [n_freq], one-sided, rad^2/Hz */
    size_t n_peaks;
    double peak_hz[RESID_MAX_PEAKS];    /* interpolated peak frequencies, strongest first */
    double peak_ratio[RESID_MAX_PEAKS]; /* peak PSD over the median PSD */
} resid_spectrum;

/*
 * Welch spectrum of the residuals of several runs (segments of `segment`
 * samples, a power of two, 50 % overlap, Hann window, each zero-padded 4x),
 * averaged over every segment of every run; runs shorter than one segment
 * count as one zero-padded segment. Peaks are local maxima at least
 * 10x the median between min_hz and the Nyquist frequency.
 * Returns 0 or -1 (out of memory or bad sizes).
 */
int resid_spectrum_of(const double *const *x, const size_t *n, size_t n_runs, double dt,
                      size_t segment, double min_hz, resid_spectrum *s);
void resid_spectrum_free(resid_spectrum *s);

/*
 * Fraction of the energy of r[n] that a least-squares combination of the
 * k signature columns sig[j][n] explains (R^2 without intercept, 0 .. 1).
 */
double resid_explained(const double *r, const double *const *sig, size_t k, size_t n);

/*
 * Remove from r[n] its least-squares fit by the k columns cols[j][n]: what
 * is left is orthogonal to their span. Returns 0 or -1 (out of memory or
 * rank-deficient columns).
 */
int resid_project_off(double *r, const double *const *cols, size_t k, size_t n);

/* The energy (variance) a spectrum holds: its PSD integrated, rad^2. */
double resid_spectrum_energy(const resid_spectrum *s);

/* The energy of the spectral lobe around hz (between the minima either
 * side of its bin), rad^2. */
double resid_peak_energy(const resid_spectrum *s, double hz);

/*
 * Lower 5 % bound of the mean of d over all runs (d[run][i], lens[run]) by a
 * circular block bootstrap within each run with blocks of `block` samples;
 * deterministic. Returns NAN when out of memory.
 */
double resid_bootstrap_mean_lo(double *const *d, const size_t *lens, size_t n_runs, size_t block);

/* Correlation time of x[n] in samples: the first lag from which the
 * autocorrelation's magnitude stays below 1/e (at most n / 4). */
size_t resid_correlation_time(const double *x, size_t n);

/* In-place radix-2 complex FFT of length n (a power of two). */
void resid_fft(double *re, double *im, size_t n);

#endif
