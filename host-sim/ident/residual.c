/* Residual whiteness, spectrum and signatures (residual.h). */
#include "ident/residual.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ident/linalg.h"

#define PI 3.14159265358979323846
#define BOOT_REPLICATES 1000u
#define BOOT_QUANTILE 0.05

void resid_whiteness_of(const double *x, size_t n, size_t max_lag, size_t lb_lags,
                        resid_whiteness *w)
{
    memset(w, 0, sizeof *w);
    max_lag = max_lag > RESID_MAX_LAG ? RESID_MAX_LAG : max_lag;
    max_lag = max_lag < n ? max_lag : (n > 1u ? n - 1u : 0u);
    lb_lags = lb_lags > max_lag ? max_lag : lb_lags;
    w->n = n;
    w->max_lag = max_lag;
    w->lb_lags = lb_lags;
    double mean = 0.0;
    for (size_t i = 0; i < n; ++i) {
        mean += x[i] / (double)n;
    }
    double c0 = 0.0;
    for (size_t i = 0; i < n; ++i) {
        c0 += (x[i] - mean) * (x[i] - mean);
    }
    w->band = 1.96 / sqrt((double)n);
    for (size_t k = 0; k <= max_lag; ++k) {
        double ck = 0.0;
        for (size_t i = k; i < n; ++i) {
            ck += (x[i] - mean) * (x[i - k] - mean);
        }
        w->acf[k] = c0 > 0.0 ? ck / c0 : 0.0;
        if (k > 0u && fabs(w->acf[k]) > w->band) {
            w->outside_band++;
        }
    }
    double q = 0.0;
    for (size_t k = 1; k <= lb_lags; ++k) {
        q += w->acf[k] * w->acf[k] / (double)(n - k);
    }
    w->ljung_box = (double)n * (double)(n + 2u) * q;
    /* chi^2_h tail through the Wilson-Hilferty cube-root normal approximation. */
    const double h = (double)lb_lags;
    if (h > 0.0) {
        const double v = 2.0 / (9.0 * h);
        const double z = (cbrt(w->ljung_box / h) - (1.0 - v)) / sqrt(v);
        w->lb_p_value = 0.5 * erfc(z / sqrt(2.0));
    } else {
        w->lb_p_value = 1.0;
    }
}

void resid_fft(double *re, double *im, size_t n)
{
    for (size_t i = 1, j = 0; i < n; ++i) {
        size_t bit = n >> 1;
        for (; j & bit; bit >>= 1) {
            j ^= bit;
        }
        j ^= bit;
        if (i < j) {
            double t = re[i];
            re[i] = re[j];
            re[j] = t;
            t = im[i];
            im[i] = im[j];
            im[j] = t;
        }
    }
    for (size_t len = 2; len <= n; len <<= 1) {
        const double ang = -2.0 * PI / (double)len;
        for (size_t i = 0; i < n; i += len) {
            for (size_t k = 0; k < len / 2u; ++k) {
                const double wr = cos(ang * (double)k), wi = sin(ang * (double)k);
                const size_t a = i + k, b = i + k + len / 2u;
                const double xr = re[b] * wr - im[b] * wi;
                const double xi = re[b] * wi + im[b] * wr;
                re[b] = re[a] - xr;
                im[b] = im[a] - xi;
                re[a] += xr;
                im[a] += xi;
            }
        }
    }
}

static int compare_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void find_peaks(resid_spectrum *s, double min_hz)
{
    double *sorted = malloc(s->n_freq * sizeof *sorted);
    if (sorted == NULL) {
        return;
    }
    memcpy(sorted, s->psd, s->n_freq * sizeof *sorted);
    qsort(sorted, s->n_freq, sizeof *sorted, compare_double);
    const double median = sorted[s->n_freq / 2u];
    free(sorted);
    s->n_peaks = 0;
    for (size_t i = 1; i + 1u < s->n_freq; ++i) {
        const double y = s->psd[i];
        if (s->freq_hz[i] < min_hz || !(y > s->psd[i - 1u] && y >= s->psd[i + 1u]) ||
            !(y >= 10.0 * median)) {
            continue;
        }
        /* Parabola through the log-PSD of the three bins. */
        const double a = log(s->psd[i - 1u]), b = log(y), c = log(s->psd[i + 1u]);
        const double den = a - 2.0 * b + c;
        const double shift = den != 0.0 ? 0.5 * (a - c) / den : 0.0;
        const double hz = s->freq_hz[i] + shift * s->df_hz;
        const double ratio = median > 0.0 ? y / median : HUGE_VAL;
        /* Insert, strongest first. */
        size_t at = s->n_peaks;
        while (at > 0u && s->peak_ratio[at - 1u] < ratio) {
            if (at < RESID_MAX_PEAKS) {
                s->peak_hz[at] = s->peak_hz[at - 1u];
                s->peak_ratio[at] = s->peak_ratio[at - 1u];
            }
            --at;
        }
        if (at < RESID_MAX_PEAKS) {
            s->peak_hz[at] = hz;
            s->peak_ratio[at] = ratio;
            s->n_peaks = s->n_peaks < RESID_MAX_PEAKS ? s->n_peaks + 1u : RESID_MAX_PEAKS;
        }
    }
}

int resid_spectrum_of(const double *const *x, const size_t *n, size_t n_runs, double dt,
                      size_t segment, double min_hz, resid_spectrum *s)
{
    memset(s, 0, sizeof *s);
    if (segment < 8u || (segment & (segment - 1u)) != 0u || !(dt > 0.0)) {
        return -1;
    }
    const size_t nfft = 4u * segment;
    s->n_freq = nfft / 2u + 1u;
    s->df_hz = 1.0 / ((double)nfft * dt);
    s->freq_hz = malloc(s->n_freq * sizeof *s->freq_hz);
    s->psd = calloc(s->n_freq, sizeof *s->psd);
    double *re = malloc(nfft * sizeof *re), *im = malloc(nfft * sizeof *im);
    double *win = malloc(segment * sizeof *win);
    if (s->freq_hz == NULL || s->psd == NULL || re == NULL || im == NULL || win == NULL) {
        free(re);
        free(im);
        free(win);
        resid_spectrum_free(s);
        return -1;
    }
    double wsum2 = 0.0;
    for (size_t i = 0; i < segment; ++i) {
        win[i] = 0.5 - 0.5 * cos(2.0 * PI * (double)i / (double)segment);
        wsum2 += win[i] * win[i];
    }
    for (size_t k = 0; k < s->n_freq; ++k) {
        s->freq_hz[k] = (double)k * s->df_hz;
    }
    size_t segments = 0;
    for (size_t r = 0; r < n_runs; ++r) {
        for (size_t start = 0; start == 0u || start + segment <= n[r]; start += segment / 2u) {
            const size_t len = n[r] - start < segment ? n[r] - start : segment;
            double mean = 0.0;
            for (size_t i = 0; i < len; ++i) {
                mean += x[r][start + i] / (double)len;
            }
            memset(re, 0, nfft * sizeof *re);
            memset(im, 0, nfft * sizeof *im);
            for (size_t i = 0; i < len; ++i) {
                re[i] = (x[r][start + i] - mean) * win[i];
            }
            resid_fft(re, im, nfft);
            for (size_t k = 0; k < s->n_freq; ++k) {
                const double p = (re[k] * re[k] + im[k] * im[k]) * dt / wsum2;
                s->psd[k] += (k == 0u || k == nfft / 2u) ? p : 2.0 * p;
            }
            segments++;
        }
    }
    for (size_t k = 0; k < s->n_freq; ++k) {
        s->psd[k] /= (double)(segments > 0u ? segments : 1u);
    }
    free(re);
    free(im);
    free(win);
    find_peaks(s, min_hz);
    return 0;
}

void resid_spectrum_free(resid_spectrum *s)
{
    free(s->freq_hz);
    free(s->psd);
    memset(s, 0, sizeof *s);
}

int resid_project_off(double *r, const double *const *cols, size_t k, size_t n)
{
    double *A = calloc(n * k, sizeof *A);
    if (A == NULL) {
        return -1;
    }
    for (size_t i = 0; i < n; ++i) {
        for (size_t j = 0; j < k; ++j) {
            A[i * k + j] = cols[j][i];
        }
    }
    ls_result fit;
    const int err = ls_solve(A, n, k, r, &fit);
    free(A);
    if (err != LS_OK) {
        return -1;
    }
    for (size_t i = 0; i < n; ++i) {
        double fitted = 0.0;
        for (size_t j = 0; j < k; ++j) {
            fitted += cols[j][i] * fit.x[j];
        }
        r[i] -= fitted;
    }
    return 0;
}

double resid_explained(const double *r, const double *const *sig, size_t k, size_t n)
{
    double *left = malloc(n * sizeof *left);
    if (left == NULL) {
        return NAN;
    }
    memcpy(left, r, n * sizeof *left);
    double total = 0.0, rest = 0.0;
    const int err = resid_project_off(left, sig, k, n);
    for (size_t i = 0; i < n; ++i) {
        total += r[i] * r[i];
        rest += left[i] * left[i];
    }
    free(left);
    if (err != 0 || !(total > 0.0)) {
        return 0.0;
    }
    return 1.0 - rest / total;
}

double resid_spectrum_energy(const resid_spectrum *s)
{
    double e = 0.0;
    for (size_t k = 0; k < s->n_freq; ++k) {
        e += s->psd[k] * s->df_hz;
    }
    return e;
}

double resid_peak_energy(const resid_spectrum *s, double hz)
{
    size_t at = (size_t)floor(hz / s->df_hz + 0.5);
    if (at >= s->n_freq) {
        return 0.0;
    }
    size_t lo = at, hi = at;
    while (lo > 0u && s->psd[lo - 1u] < s->psd[lo]) {
        --lo;
    }
    while (hi + 1u < s->n_freq && s->psd[hi + 1u] < s->psd[hi]) {
        ++hi;
    }
    double e = 0.0;
    for (size_t k = lo; k <= hi; ++k) {
        e += s->psd[k] * s->df_hz;
    }
    return e;
}

size_t resid_correlation_time(const double *x, size_t n)
{
    const size_t max_lag = n / 4u;
    double mean = 0.0, c0 = 0.0;
    for (size_t i = 0; i < n; ++i) {
        mean += x[i] / (double)n;
    }
    for (size_t i = 0; i < n; ++i) {
        c0 += (x[i] - mean) * (x[i] - mean);
    }
    if (!(c0 > 0.0)) {
        return 1u;
    }
    size_t last = 0;
    for (size_t k = 1; k <= max_lag; ++k) {
        double ck = 0.0;
        for (size_t i = k; i < n; ++i) {
            ck += (x[i] - mean) * (x[i - k] - mean);
        }
        if (fabs(ck / c0) >= exp(-1.0)) {
            last = k;
        }
    }
    return last + 1u;
}

double resid_bootstrap_mean_lo(double *const *d, const size_t *lens, size_t n_runs, size_t block)
{
    double *means = malloc(BOOT_REPLICATES * sizeof *means);
    if (means == NULL) {
        return NAN;
    }
    block = block > 0u ? block : 1u;
    uint64_t state = 0x9E3779B97F4A7C15u; /* fixed seed: the same data give the same bound */
    for (size_t b = 0; b < BOOT_REPLICATES; ++b) {
        double sum = 0.0;
        size_t count = 0;
        for (size_t r = 0; r < n_runs; ++r) {
            const size_t n = lens[r];
            for (size_t drawn = 0; drawn < n;) {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                const size_t start = (size_t)(state % n);
                for (size_t j = 0; j < block && drawn < n; ++j, ++drawn) {
                    sum += d[r][(start + j) % n];
                }
            }
            count += n;
        }
        means[b] = count > 0u ? sum / (double)count : 0.0;
    }
    qsort(means, BOOT_REPLICATES, sizeof *means, compare_double);
    const double lo = means[(size_t)(BOOT_QUANTILE * (double)BOOT_REPLICATES)];
    free(means);
    return lo;
}
