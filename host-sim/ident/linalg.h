/*
 * Dense least squares for identification: Householder QR of the
 * column-scaled regressor matrix (never the normal equations), with the
 * condition number and the parameter covariance.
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
 * The pseudo-inverse A^+ = (A^T A)^-1 A^T (p x m, row-major) of a full-rank
 * A, through the same QR. Returns 0 or a negative enum ls_error.
 */
int ls_pseudo_inverse(const double *A, size_t m, size_t p, double *pinv);

/* Singular values of the p x p matrix R (row-major), descending, by
 * one-sided Jacobi; p <= LS_MAX_P. */
void ls_singular_values(const double *R, size_t p, double *sv);

#endif
