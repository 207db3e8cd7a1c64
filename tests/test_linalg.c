/* Householder least squares: exact solutions, an ill-conditioned
 * polynomial fit, covariance against the closed form, rank deficiency;
 * the refined normal-equation SSE against QR. */
#include <math.h>

#include "harness.h"
#include "ident/linalg.h"

/* A consistent overdetermined system: the solution is exact. */
static void test_exact_solution(void)
{
    const double A[] = {1, 2, 0, 3, -1, 1, 0, 4, 2, 5, 1, -3, 2, 2, 2};
    const double x[] = {0.5, -1.25, 2.0};
    double b[5];
    for (int i = 0; i < 5; ++i) {
        b[i] = A[i * 3] * x[0] + A[i * 3 + 1] * x[1] + A[i * 3 + 2] * x[2];
    }
    ls_result r;
    CHECK_EQ_INT(ls_solve(A, 5, 3, b, &r), LS_OK);
    for (int j = 0; j < 3; ++j) {
        CHECK_NEAR(r.x[j], x[j], 1e-13);
    }
    CHECK_NEAR(r.sse, 0.0, 1e-24);
}

/* Straight-line fit: slope and intercept, their standard errors and the
 * residual variance have textbook closed forms. */
static void test_line_fit_statistics(void)
{
    const double t[] = {0, 1, 2, 3, 4, 5};
    const double y[] = {1.1, 2.9, 5.2, 6.8, 9.1, 11.0};
    double A[12];
    for (int i = 0; i < 6; ++i) {
        A[2 * i] = 1.0;
        A[2 * i + 1] = t[i];
    }
    ls_result r;
    CHECK_EQ_INT(ls_solve(A, 6, 2, y, &r), LS_OK);
    double tm = 2.5, ym = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < 6; ++i) ym += y[i] / 6.0;
    for (int i = 0; i < 6; ++i) {
        sxx += (t[i] - tm) * (t[i] - tm);
        sxy += (t[i] - tm) * (y[i] - ym);
    }
    const double slope = sxy / sxx, icept = ym - slope * tm;
    double sse = 0;
    for (int i = 0; i < 6; ++i) sse += pow(y[i] - icept - slope * t[i], 2);
    const double s2 = sse / 4.0;
    CHECK_NEAR(r.x[1], slope, 1e-12);
    CHECK_NEAR(r.x[0], icept, 1e-12);
    CHECK_NEAR(r.sse, sse, 1e-12);
    CHECK_NEAR(r.se[1], sqrt(s2 / sxx), 1e-12);
    CHECK_NEAR(r.se[0], sqrt(s2 * (1.0 / 6.0 + tm * tm / sxx)), 1e-12);
}

/*
 * Degree-9 monomial fit on [1, 2]: the scaled matrix has condition number
 * near 1e9, where the normal equations (condition squared) lose every digit
 * in double; QR recovers the coefficients to about cond * eps.
 */
static void test_ill_conditioned_polynomial(void)
{
    enum { M = 40, P = 10 };
    double A[M * P], b[M], x[P];
    for (int j = 0; j < P; ++j) x[j] = (j % 2 ? -1.0 : 1.0) * (1.0 + 0.1 * j);
    for (int i = 0; i < M; ++i) {
        const double s = 1.0 + (double)i / (M - 1);
        double pw = 1.0;
        b[i] = 0.0;
        for (int j = 0; j < P; ++j) {
            A[i * P + j] = pw;
            b[i] += x[j] * pw;
            pw *= s;
        }
    }
    ls_result r;
    CHECK_EQ_INT(ls_solve(A, M, P, b, &r), LS_OK);
    CHECK(r.cond > 1e8 && r.cond < 1e12);
    for (int j = 0; j < P; ++j) {
        CHECK_NEAR(r.x[j], x[j], 1e-2 * fabs(x[j]));
    }
    double worst = 0.0;
    for (int i = 0; i < M; ++i) {
        double fit = 0.0;
        for (int j = 0; j < P; ++j) fit += A[i * P + j] * r.x[j];
        worst = fmax(worst, fabs(fit - b[i]));
    }
    CHECK(worst < 1e-9);
}

static void test_rank_deficient_rejected(void)
{
    const double A[] = {1, 2, 2, 4, 3, 6, 4, 8};
    const double b[] = {1, 2, 3, 4};
    ls_result r;
    CHECK_EQ_INT(ls_solve(A, 4, 2, b, &r), LS_ERANK);
    const double Z[] = {1, 0, 2, 0, 3, 0};
    CHECK_EQ_INT(ls_solve(Z, 3, 2, b, &r), LS_ERANK);
    CHECK_EQ_INT(ls_solve(A, 1, 2, b, &r), LS_ESHAPE);
}

static void test_pseudo_inverse(void)
{
    const double A[] = {1, 0, 1, 1, 1, 2, 1, 3};
    double P[8];
    CHECK_EQ_INT(ls_pseudo_inverse(A, 4, 2, P), LS_OK);
    /* A^+ A = I */
    for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) {
            double s = 0.0;
            for (int k = 0; k < 4; ++k) s += P[i * 4 + k] * A[k * 2 + j];
            CHECK_NEAR(s, i == j ? 1.0 : 0.0, 1e-14);
        }
    }
}

static void test_singular_values_diagonal_and_rotation(void)
{
    /* R = U diag(3, 0.5) V^T with rotations by 0.3 and 1.1 rad. */
    const double c1 = cos(0.3), s1 = sin(0.3), c2 = cos(1.1), s2 = sin(1.1);
    const double U[] = {c1, -s1, s1, c1}, V[] = {c2, -s2, s2, c2}, S[] = {3.0, 0.5};
    double R[4];
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
            R[i * 2 + j] = U[i * 2] * S[0] * V[j * 2] + U[i * 2 + 1] * S[1] * V[j * 2 + 1];
    double sv[2];
    ls_singular_values(R, 2, sv);
    CHECK_NEAR(sv[0], 3.0, 1e-14);
    CHECK_NEAR(sv[1], 0.5, 1e-14);
}

/*
 * The normal-equation SSE about a reference solution against QR, on a fit
 * whose residual is 1e-4 of the data (|b|^2 / SSE about 1e8), where the
 * textbook b^T b - x^T A^T b cancels away most of the digits: the refined
 * SSE must agree with QR's to 1e-10, from zero and from a nearby guess.
 */
static void test_sse_refined_matches_qr(void)
{
    enum { M = 2000, P = 6 };
    static double A[M * P], b[M];
    const double x_true[P] = {0.3, -1.2, 0.8, 0.05, -0.4, 2.0};
    for (int i = 0; i < M; ++i) {
        const double t = 2.0 * i / (M - 1);
        const double row[P] = {1.0, t, sin(3.0 * t), cos(5.0 * t), t * t, exp(-t)};
        b[i] = 1e-4 * sin(1234.567 * i);
        for (int j = 0; j < P; ++j) {
            A[i * P + j] = row[j];
            b[i] += row[j] * x_true[j];
        }
    }
    ls_result qr;
    CHECK_EQ_INT(ls_solve(A, M, P, b, &qr), LS_OK);
    double bb = 0.0, xatb = 0.0;
    for (int i = 0; i < M; ++i) {
        double fit = 0.0;
        for (int j = 0; j < P; ++j) fit += A[i * P + j] * qr.x[j];
        bb += b[i] * b[i];
        xatb += fit * b[i];
    }
    CHECK(bb / qr.sse > 1e7);
    CHECK(fabs((bb - xatb) - qr.sse) > 1e-10 * qr.sse); /* the cancellation is real */

    double x[P] = {0}, sse = -1.0;
    CHECK_EQ_INT(ls_sse_refined(A, M, P, b, x, &sse), LS_OK);
    CHECK_NEAR(sse, qr.sse, 1e-10 * qr.sse);
    for (int j = 0; j < P; ++j) {
        CHECK_NEAR(x[j], qr.x[j], 1e-9 * fabs(qr.x[j]));
        x[j] = qr.x[j] * (1.0 + 1e-3 * (j + 1));
    }
    CHECK_EQ_INT(ls_sse_refined(A, M, P, b, x, &sse), LS_OK);
    CHECK_NEAR(sse, qr.sse, 1e-10 * qr.sse);
}

/* Where the normal equations would lose the digits, or the columns are
 * dependent, it declines (x and the SSE untouched) and QR must be used. */
static void test_sse_refined_declines(void)
{
    enum { M = 40, P = 10 };
    double A[M * P], b[M];
    for (int i = 0; i < M; ++i) {
        const double s = 1.0 + (double)i / (M - 1);
        double pw = 1.0;
        b[i] = s;
        for (int j = 0; j < P; ++j) {
            A[i * P + j] = pw;
            pw *= s;
        }
    }
    double x[P] = {0}, sse = -1.0;
    CHECK_EQ_INT(ls_sse_refined(A, M, P, b, x, &sse), LS_ERANK);
    CHECK(sse == -1.0 && x[0] == 0.0);
    const double D[] = {1, 2, 2, 4, 3, 6, 4, 8}, Z[] = {1, 0, 2, 0, 3, 0}, y[] = {1, 2, 3, 4};
    CHECK_EQ_INT(ls_sse_refined(D, 4, 2, y, x, &sse), LS_ERANK);
    CHECK_EQ_INT(ls_sse_refined(Z, 3, 2, y, x, &sse), LS_ERANK);
    CHECK_EQ_INT(ls_sse_refined(D, 1, 2, y, x, &sse), LS_ESHAPE);
    CHECK(sse == -1.0);
}

/* The normal equations by ls_gram and ls_spd_solve give the least-squares
 * solution of a known system (an exact one: x comes back to 1e-10 with a
 * condition number of about 1e3, squared by the normal equations to 1e6),
 * and an indefinite matrix is refused. */
static void test_normal_equations(void)
{
    enum { M = 30, P = 4 };
    double A[M * P], b[M];
    const double x_true[P] = {1.5, -2.0, 0.25, 3.0};
    for (int i = 0; i < M; ++i) {
        const double t = (double)i / (M - 1);
        b[i] = 0.0;
        for (int j = 0; j < P; ++j) {
            A[i * P + j] = pow(t, j) * (j + 1.0);
            b[i] += A[i * P + j] * x_true[j];
        }
    }
    double G[P * P], c[P], x[P];
    ls_gram(A, M, P, b, G, c);
    CHECK_EQ_INT(ls_spd_solve(G, P, c, x), LS_OK);
    for (int j = 0; j < P; ++j) {
        CHECK_NEAR(x[j], x_true[j], 1e-10 * fabs(x_true[j]) + 1e-10);
    }
    const double indefinite[4] = {1.0, 2.0, 2.0, 1.0};
    CHECK_EQ_INT(ls_spd_solve(indefinite, 2, c, x), LS_ERANK);
}

int main(void)
{
    RUN_TEST(test_exact_solution);
    RUN_TEST(test_line_fit_statistics);
    RUN_TEST(test_ill_conditioned_polynomial);
    RUN_TEST(test_rank_deficient_rejected);
    RUN_TEST(test_pseudo_inverse);
    RUN_TEST(test_singular_values_diagonal_and_rotation);
    RUN_TEST(test_sse_refined_matches_qr);
    RUN_TEST(test_sse_refined_declines);
    RUN_TEST(test_normal_equations);
    return harness_finish("test_linalg");
}
