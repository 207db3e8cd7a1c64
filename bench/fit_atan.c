/*
 * Fits the coefficients of rm_atan_small() (model/rmath.h):
 * atan(x) ~ x + x z P(z), z = x^2, |x| <= 0.5, P of degree 3, minimising
 * the largest absolute error of atan by the Remez exchange in long double,
 * then reports the error of the float evaluation on a dense grid.
 *   cc -O2 bench/fit_atan.c -lm && ./a.out
 */
#include <math.h>
#include <stdio.h>

#define X_MAX 0.5L
#define TERMS 4             /* coefficients of P */
#define POINTS (TERMS + 1)  /* reference points of the exchange */
#define GRID 20000
#define ITERATIONS 30

typedef long double ld;

/* P(z) exactly: (atan(x)/x - 1) / z, by its series near 0. */
static ld target(ld z)
{
    if (z < 1e-12L) {
        return -1.0L / 3.0L + z / 5.0L;
    }
    const ld x = sqrtl(z);
    return (atanl(x) / x - 1.0L) / z;
}

/* The error of atan is x z (P - target): weight x z = z^1.5. */
static ld weighted_error(const ld *c, ld z)
{
    ld p = 0.0L;
    for (int j = TERMS - 1; j >= 0; --j) {
        p = p * z + c[j];
    }
    return powl(z, 1.5L) * (p - target(z));
}

/* Solve for c and the levelled error E on the reference points. */
static void solve(const ld *pts, ld *c)
{
    ld a[POINTS][POINTS + 1];
    for (int i = 0; i < POINTS; ++i) {
        const ld w = powl(pts[i], 1.5L);
        ld zp = 1.0L;
        for (int j = 0; j < TERMS; ++j) {
            a[i][j] = w * zp;
            zp *= pts[i];
        }
        a[i][TERMS] = (i % 2 == 0) ? 1.0L : -1.0L;
        a[i][POINTS] = w * target(pts[i]);
    }
    for (int i = 0; i < POINTS; ++i) {
        for (int r = 0; r < POINTS; ++r) {
            if (r != i) {
                const ld f = a[r][i] / a[i][i];
                for (int k = 0; k <= POINTS; ++k) {
                    a[r][k] -= f * a[i][k];
                }
            }
        }
    }
    for (int j = 0; j < TERMS; ++j) {
        c[j] = a[j][POINTS] / a[j][j];
    }
}

int main(void)
{
    const ld z_max = X_MAX * X_MAX;
    ld pts[POINTS];
    ld c[TERMS];
    for (int i = 0; i < POINTS; ++i) {
        pts[i] = z_max * (1.0L - cosl(3.14159265358979323846L * (i + 0.5L) / POINTS)) / 2.0L;
    }
    for (int it = 0; it < ITERATIONS; ++it) {
        solve(pts, c);
        /* The new references: the extremum of each run of one sign. */
        ld found[GRID];
        int count = 0;
        ld best = weighted_error(c, 0.0L), best_z = 0.0L;
        for (int k = 1; k <= GRID; ++k) {
            const ld z = z_max * k / GRID;
            const ld e = weighted_error(c, z);
            if ((e > 0.0L) != (best > 0.0L)) {
                found[count++] = best_z;
                best = e;
                best_z = z;
            } else if (fabsl(e) > fabsl(best)) {
                best = e;
                best_z = z;
            }
        }
        found[count++] = best_z;
        if (count >= POINTS) {
            for (int i = 0; i < POINTS; ++i) {
                pts[i] = found[count - POINTS + i];
            }
        }
    }
    float cf[TERMS];
    for (int j = 0; j < TERMS; ++j) {
        cf[j] = (float)c[j];
        printf("c%d = %.10ef\n", j, (double)cf[j]);
    }
    double worst = 0.0;
    for (int k = -200000; k <= 200000; ++k) {
        const float x = (float)((double)X_MAX * k / 200000.0);
        const float z = x * x;
        const float y = x + x * z * (cf[0] + z * (cf[1] + z * (cf[2] + z * cf[3])));
        worst = fmax(worst, fabs((double)y - atan((double)x)));
    }
    printf("float evaluation: max |error| %.3e for |x| <= %.2f\n", worst, (double)X_MAX);
    return 0;
}
