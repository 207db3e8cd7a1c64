/*
 * Dense least squares for identification: Householder QR of the
 * column-scaled regressor matrix, with the condition number and the
 * parameter covariance; and, for sweeps that need only the residual sum of
 * squares of many well-conditioned systems, the normal equations about a
 * reference solution (ls_sse_refined says when that is as good as QR).
 *
 * Matrices are row-major, m rows by p columns, p <= LS_MAX_P.
 */
#ifndef HOST_SIM_IDENT_LINALG_H
#define HOST_SIM_IDENT_LINALG_H

#include <stddef.h>

#define LS_MAX_P 16u

/* Negative error codes. */
enum ls_error {
    LS_OK = 0,
    LS_ESHAPE = -1,     /* p == 0, p > LS_MAX_P, or m < p */
    LS_ERANK = -2,      /* a zero column, or condition number above 1e13 */
    LS_ENOMEM = -3,
};

typedef struct {
    size_t p;
    double x[LS_MAX_P];                 /* the solution */
    double cov[LS_MAX_P * LS_MAX_P];    /* s^2 (A^T A)^-1, row-major p x p */
    double se[LS_MAX_P];                /* sqrt(diag(cov)) */
    double cond;   /* 2-norm condition number of A with unit-norm columns */
    double sse;    /* |A x - b|^2 */
    double s2;     /* sse / (m - p), 0 when m == p */
    double colnorm[LS_MAX_P]; /* |a_j|, the column scaling */
} ls_result;

/* Minimise |A x - b| over x. Returns 0 or a negative enum ls_error. */
int ls_solve(const double *A, size_t m, size_t p, const double *b, ls_result *out);

/*
 * The residual sum of squares min |A x - b|^2 by the normal equations of
 * the column-scaled A, refined about the reference solution x (in: a guess,
 * zero will do; out: the minimiser), so that the SSE comes from the
 * residuals r = b - A x, not from b^T b - b^T A x, which cancels to
 * nothing when the fit is good: each pass solves for the correction dx from
 * A^T r, and the SSE is |r|^2 - |A dx|^2 once |A dx|^2 is small enough for
 * the squared condition number not to matter (linalg.c). The rounding left
 * is of the order of QR's, 1e-12 of the SSE or less. This returns LS_ERANK,
 * leaving x and *sse alone, when the scaled A's condition number exceeds
 * LS_GRAM_COND_MAX or the passes do not converge (use ls_solve there).
 * Returns 0 or a negative enum ls_error.
 */
#define LS_GRAM_COND_MAX 1e6
int ls_sse_refined(const double *A, size_t m, size_t p, const double *b, double *x, double *sse);

/*
 * The pseudo-inverse A^+ = (A^T A)^-1 A^T (p x m, row-major) of a full-rank
 * A, through the same QR. Returns 0 or a negative enum ls_error.
 */
int ls_pseudo_inverse(const double *A, size_t m, size_t p, double *pinv);

/* The upper triangle of G = A^T A (p x p, row-major; the lower is left
 * alone) and c = A^T b. */
void ls_gram(const double *A, size_t m, size_t p, const double *b, double *G, double *c);

/*
 * Solve G x = c for a symmetric positive definite G (upper triangle read),
 * by the Cholesky factor of its unit-diagonal form: the damped normal
 * equations of a Levenberg-Marquardt step, where the squared condition
 * number costs only the step's last digits. Returns 0, LS_ESHAPE, or
 * LS_ERANK when G is not positive definite.
 */
int ls_spd_solve(const double *G, size_t p, const double *c, double *x);

/* Singular values of the p x p matrix R (row-major), descending, by
 * one-sided Jacobi; p <= LS_MAX_P. */
void ls_singular_values(const double *R, size_t p, double *sv);

#endif
