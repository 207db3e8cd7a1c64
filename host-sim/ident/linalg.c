/* Householder QR least squares with column scaling (linalg.h). */
#include "ident/linalg.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define LS_COND_MAX 1e13

/* A D = Q R with D = diag(1 / |a_j|): the reflectors, R and D. */
typedef struct {
    size_t m, p;
    double *v;                      /* reflector k in column k, rows k..m-1 (column-major) */
    double vnorm2[LS_MAX_P];        /* v_k^T v_k, 0 for an identity reflector */
    double R[LS_MAX_P * LS_MAX_P];  /* row-major, upper triangle */
    double scale[LS_MAX_P];         /* D */
} qr_factor;

static void apply_reflector(const qr_factor *f, size_t k, double *y)
{
    if (f->vnorm2[k] == 0.0) {
        return;
    }
    const double *v = f->v + k * f->m;
    double dot = 0.0;
    for (size_t i = k; i < f->m; ++i) {
        dot += v[i] * y[i];
    }
    const double g = 2.0 * dot / f->vnorm2[k];
    for (size_t i = k; i < f->m; ++i) {
        y[i] -= g * v[i];
    }
}

static int qr_factorize(const double *A, size_t m, size_t p, qr_factor *f)
{
    if (p == 0u || p > LS_MAX_P || m < p) {
        return LS_ESHAPE;
    }
    f->m = m;
    f->p = p;
    f->v = malloc(m * p * sizeof *f->v);
    if (f->v == NULL) {
        return LS_ENOMEM;
    }
    for (size_t j = 0; j < p; ++j) {
        double norm2 = 0.0;
        for (size_t i = 0; i < m; ++i) {
            norm2 += A[i * p + j] * A[i * p + j];
        }
        if (!(norm2 > 0.0) || !isfinite(norm2)) {
            free(f->v);
            return LS_ERANK;
        }
        f->scale[j] = 1.0 / sqrt(norm2);
        for (size_t i = 0; i < m; ++i) {
            f->v[j * m + i] = A[i * p + j] * f->scale[j];
        }
    }
    /* Columns k+1.. are reduced in place in v; column k becomes reflector k. */
    memset(f->R, 0, sizeof f->R);
    for (size_t k = 0; k < p; ++k) {
        double *col = f->v + k * m;
        double norm2 = 0.0;
        for (size_t i = k; i < m; ++i) {
            norm2 += col[i] * col[i];
        }
        const double norm = sqrt(norm2);
        const double alpha = col[k] > 0.0 ? -norm : norm;
        f->R[k * p + k] = alpha;
        col[k] -= alpha;
        f->vnorm2[k] = norm2 - 2.0 * alpha * (col[k] + alpha) + alpha * alpha;
        if (norm == 0.0) {
            f->vnorm2[k] = 0.0;
        }
        for (size_t j = k + 1u; j < p; ++j) {
            double *y = f->v + j * m;
            apply_reflector(f, k, y);
            f->R[k * p + j] = y[k];
        }
    }
    double sv[LS_MAX_P];
    ls_singular_values(f->R, p, sv);
    if (!(sv[p - 1u] > 0.0) || sv[0] / sv[p - 1u] > LS_COND_MAX) {
        free(f->v);
        return LS_ERANK;
    }
    return LS_OK;
}

/* Solve R z = y (first p entries of y) in place. */
static void back_substitute(const qr_factor *f, double *y)
{
    const size_t p = f->p;
    for (size_t k = p; k-- > 0u;) {
        double s = y[k];
        for (size_t j = k + 1u; j < p; ++j) {
            s -= f->R[k * p + j] * y[j];
        }
        y[k] = s / f->R[k * p + k];
    }
}

/* Factorize A and allocate an m-vector to solve with; *y NULL on failure. */
static int factor_with_vector(const double *A, size_t m, size_t p, qr_factor *f, double **y)
{
    *y = NULL;
    const int err = qr_factorize(A, m, p, f);
    if (err != LS_OK) {
        return err;
    }
    *y = malloc(m * sizeof **y);
    if (*y == NULL) {
        free(f->v);
        return LS_ENOMEM;
    }
    return LS_OK;
}

int ls_solve(const double *A, size_t m, size_t p, const double *b, ls_result *out)
{
    qr_factor f;
    double *y;
    const int err = factor_with_vector(A, m, p, &f, &y);
    if (err != LS_OK) {
        return err;
    }
    memcpy(y, b, m * sizeof *y);
    for (size_t k = 0; k < p; ++k) {
        apply_reflector(&f, k, y);
    }
    double sse = 0.0;
    for (size_t i = p; i < m; ++i) {
        sse += y[i] * y[i];
    }
    back_substitute(&f, y);

    /* (A^T A)^-1 = D R^-1 R^-T D, R^-1 column by column. */
    double Rinv[LS_MAX_P * LS_MAX_P];
    for (size_t j = 0; j < p; ++j) {
        double e[LS_MAX_P] = {0};
        e[j] = 1.0;
        back_substitute(&f, e);
        for (size_t i = 0; i < p; ++i) {
            Rinv[i * p + j] = e[i];
        }
    }
    memset(out, 0, sizeof *out);
    out->p = p;
    out->sse = sse;
    out->s2 = m > p ? sse / (double)(m - p) : 0.0;
    double sv[LS_MAX_P];
    ls_singular_values(f.R, p, sv);
    out->cond = sv[0] / sv[p - 1u];
    for (size_t i = 0; i < p; ++i) {
        out->x[i] = y[i] * f.scale[i];
        for (size_t j = 0; j < p; ++j) {
            double s = 0.0;
            for (size_t k = 0; k < p; ++k) {
                s += Rinv[i * p + k] * Rinv[j * p + k];
            }
            out->cov[i * p + j] = out->s2 * f.scale[i] * f.scale[j] * s;
        }
    }
    for (size_t i = 0; i < p; ++i) {
        out->se[i] = sqrt(out->cov[i * p + i]);
        out->colnorm[i] = 1.0 / f.scale[i];
    }
    free(y);
    free(f.v);
    return LS_OK;
}

/* b - a^T x for a row a of p entries. */
static double row_residual(const double *a, size_t p, double b, const double *x)
{
    double r = b;
    for (size_t j = 0; j < p; ++j) {
        r -= a[j] * x[j];
    }
    return r;
}

/*
 * Upper triangle of A^T A, c = A^T r and r^T r for the residual
 * r = b - A x, four rows at a time (a quarter of the loads and stores of G
 * per product). The one pass over A of ls_sse_refined after a fair guess.
 */
static void gram_and_residual(const double *A, size_t m, size_t p, const double *b,
                              const double *x, double *G, double *c, double *rr)
{
    memset(G, 0, p * p * sizeof *G);
    memset(c, 0, p * sizeof *c);
    double sum = 0.0;
    size_t i = 0;
    for (; i + 4u <= m; i += 4u) {
        const double *a[4] = {A + i * p, A + (i + 1u) * p, A + (i + 2u) * p, A + (i + 3u) * p};
        double r[4];
        for (size_t q = 0; q < 4u; ++q) {
            r[q] = row_residual(a[q], p, b[i + q], x);
        }
        sum += (r[0] * r[0] + r[1] * r[1]) + (r[2] * r[2] + r[3] * r[3]);
        for (size_t j = 0; j < p; ++j) {
            const double c0 = a[0][j], c1 = a[1][j], c2 = a[2][j], c3 = a[3][j];
            double *g = G + j * p;
            for (size_t k = j; k < p; ++k) {
                g[k] += (c0 * a[0][k] + c1 * a[1][k]) + (c2 * a[2][k] + c3 * a[3][k]);
            }
            c[j] += (c0 * r[0] + c1 * r[1]) + (c2 * r[2] + c3 * r[3]);
        }
    }
    for (; i < m; ++i) {
        const double *a = A + i * p;
        const double r = row_residual(a, p, b[i], x);
        sum += r * r;
        for (size_t j = 0; j < p; ++j) {
            for (size_t k = j; k < p; ++k) {
                G[j * p + k] += a[j] * a[k];
            }
            c[j] += a[j] * r;
        }
    }
    *rr = sum;
}

/* c = A^T r and r^T r for r = b - A x: a refinement pass. */
static void residual_pass(const double *A, size_t m, size_t p, const double *b, const double *x,
                          double *c, double *rr)
{
    memset(c, 0, p * sizeof *c);
    double sum = 0.0;
    for (size_t i = 0; i < m; ++i) {
        const double *a = A + i * p;
        const double r = row_residual(a, p, b[i], x);
        sum += r * r;
        for (size_t j = 0; j < p; ++j) {
            c[j] += a[j] * r;
        }
    }
    *rr = sum;
}

/* Cholesky D G D = R^T R of the unit-diagonal form of G (upper triangle
 * read), D = diag(1 / sqrt(G_jj)). 0 or LS_ERANK (not positive definite). */
static int cholesky_scaled(const double *G, size_t p, double *scale, double *R)
{
    memset(R, 0, p * p * sizeof *R);
    for (size_t j = 0; j < p; ++j) {
        if (!(G[j * p + j] > 0.0) || !isfinite(G[j * p + j])) {
            return LS_ERANK;
        }
        scale[j] = 1.0 / sqrt(G[j * p + j]);
    }
    for (size_t j = 0; j < p; ++j) {
        for (size_t k = j; k < p; ++k) {
            double s = G[j * p + k] * scale[j] * scale[k];
            for (size_t i = 0; i < j; ++i) {
                s -= R[i * p + j] * R[i * p + k];
            }
            if (k == j) {
                if (!(s > 0.0)) {
                    return LS_ERANK;
                }
                R[j * p + j] = sqrt(s);
            } else {
                R[j * p + k] = s / R[j * p + j];
            }
        }
    }
    return LS_OK;
}

/* With D G D = R^T R (cholesky_scaled): z = R^-1 R^-T D c, so that
 * G^-1 c = D z; returns |R^-T D c|^2 = c^T G^-1 c. */
static double cholesky_solve(const double *R, const double *scale, size_t p, const double *c,
                             double *z)
{
    double zz = 0.0;
    for (size_t j = 0; j < p; ++j) {
        double s = c[j] * scale[j];
        for (size_t i = 0; i < j; ++i) {
            s -= R[i * p + j] * z[i];
        }
        z[j] = s / R[j * p + j];
        zz += z[j] * z[j];
    }
    for (size_t j = p; j-- > 0u;) {
        double s = z[j];
        for (size_t k = j + 1u; k < p; ++k) {
            s -= R[j * p + k] * z[k];
        }
        z[j] = s / R[j * p + j];
    }
    return zz;
}

void ls_gram(const double *A, size_t m, size_t p, const double *b, double *G, double *c)
{
    const double zero[LS_MAX_P] = {0};
    double rr;
    gram_and_residual(A, m, p, b, zero, G, c, &rr);
}

int ls_spd_solve(const double *G, size_t p, const double *c, double *x)
{
    if (p == 0u || p > LS_MAX_P) {
        return LS_ESHAPE;
    }
    double scale[LS_MAX_P], R[LS_MAX_P * LS_MAX_P], z[LS_MAX_P];
    if (cholesky_scaled(G, p, scale, R) != LS_OK) {
        return LS_ERANK;
    }
    cholesky_solve(R, scale, p, c, z);
    for (size_t j = 0; j < p; ++j) {
        x[j] = z[j] * scale[j];
    }
    return LS_OK;
}

/* Passes of ls_sse_refined: one after a fair guess, two from zero. */
#define GRAM_MAX_PASSES 4
/*
 * Accept the pass when |A dx|^2 cond^2 <= GRAM_ACCEPT |r|^2: the normal
 * equations get |A dx|^2 to about cond^2 eps of itself (2e-13 |r|^2 then),
 * and the rounding of A^T r adds about 2 sqrt(GRAM_ACCEPT m) eps |r|^2
 * (1.5e-12 at m = 12000): of the order of QR's own.
 */
#define GRAM_ACCEPT 1e3

int ls_sse_refined(const double *A, size_t m, size_t p, const double *b, double *x, double *sse)
{
    if (p == 0u || p > LS_MAX_P || m < p) {
        return LS_ESHAPE;
    }
    double G[LS_MAX_P * LS_MAX_P], c[LS_MAX_P], rr, xr[LS_MAX_P];
    memcpy(xr, x, p * sizeof *xr);
    gram_and_residual(A, m, p, b, xr, G, c, &rr);
    double scale[LS_MAX_P], R[LS_MAX_P * LS_MAX_P];
    if (cholesky_scaled(G, p, scale, R) != LS_OK) {
        return LS_ERANK;
    }
    double sv[LS_MAX_P];
    ls_singular_values(R, p, sv);
    const double cond = sv[0] / sv[p - 1u];
    if (!(sv[p - 1u] > 0.0) || cond > LS_GRAM_COND_MAX) {
        return LS_ERANK;
    }
    for (int pass = 0; pass < GRAM_MAX_PASSES; ++pass) {
        if (pass > 0) {
            residual_pass(A, m, p, b, xr, c, &rr);
        }
        /* dx = D z and |A dx|^2 = c^T G^-1 c (cholesky_solve). */
        double z[LS_MAX_P];
        const double zz = cholesky_solve(R, scale, p, c, z);
        for (size_t j = 0; j < p; ++j) {
            xr[j] += z[j] * scale[j];
        }
        if (zz * cond * cond <= GRAM_ACCEPT * rr) {
            memcpy(x, xr, p * sizeof *xr);
            *sse = rr - zz;
            return LS_OK;
        }
    }
    return LS_ERANK;
}

int ls_pseudo_inverse(const double *A, size_t m, size_t p, double *pinv)
{
    qr_factor f;
    double *y;
    const int err = factor_with_vector(A, m, p, &f, &y);
    if (err != LS_OK) {
        return err;
    }
    /* Column i of A^+ is the least-squares solution for b = e_i. */
    for (size_t i = 0; i < m; ++i) {
        memset(y, 0, m * sizeof *y);
        y[i] = 1.0;
        for (size_t k = 0; k < p; ++k) {
            apply_reflector(&f, k, y);
        }
        back_substitute(&f, y);
        for (size_t j = 0; j < p; ++j) {
            pinv[j * m + i] = y[j] * f.scale[j];
        }
    }
    free(y);
    free(f.v);
    return LS_OK;
}

void ls_singular_values(const double *R, size_t p, double *sv)
{
    /* One-sided Jacobi: rotate column pairs of W = R until orthogonal;
     * the column norms are then the singular values. */
    double W[LS_MAX_P * LS_MAX_P];
    memcpy(W, R, p * p * sizeof *W);
    for (int sweep = 0; sweep < 60; ++sweep) {
        double off = 0.0;
        for (size_t a = 0; a + 1u < p; ++a) {
            for (size_t c = a + 1u; c < p; ++c) {
                double alpha = 0.0, beta = 0.0, gamma = 0.0;
                for (size_t i = 0; i < p; ++i) {
                    alpha += W[i * p + a] * W[i * p + a];
                    beta += W[i * p + c] * W[i * p + c];
                    gamma += W[i * p + a] * W[i * p + c];
                }
                if (gamma == 0.0) {
                    continue;
                }
                const double rel = fabs(gamma) / sqrt(alpha * beta);
                off = rel > off ? rel : off;
                const double zeta = (beta - alpha) / (2.0 * gamma);
                const double t = (zeta >= 0.0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1.0 + zeta * zeta));
                const double cs = 1.0 / sqrt(1.0 + t * t);
                const double sn = cs * t;
                for (size_t i = 0; i < p; ++i) {
                    const double wa = W[i * p + a];
                    const double wc = W[i * p + c];
                    W[i * p + a] = cs * wa - sn * wc;
                    W[i * p + c] = sn * wa + cs * wc;
                }
            }
        }
        if (off < 1e-15) {
            break;
        }
    }
    for (size_t j = 0; j < p; ++j) {
        double s = 0.0;
        for (size_t i = 0; i < p; ++i) {
            s += W[i * p + j] * W[i * p + j];
        }
        sv[j] = sqrt(s);
    }
    for (size_t i = 1; i < p; ++i) {
        for (size_t j = i; j > 0u && sv[j - 1u] < sv[j]; --j) {
            const double t = sv[j];
            sv[j] = sv[j - 1u];
            sv[j - 1u] = t;
        }
    }
}
