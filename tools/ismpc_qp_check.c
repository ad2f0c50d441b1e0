/* What ismpc_qp_solve() rejects as bad input, found and named (see ismpc_qp_check.h). */
#include "ismpc_qp_check.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "ismpc_errmsg.h"
#include "ismpc_status.h"

/* Shortest of %.6g and %.17g that reads back as @p v, so that "lb 1 > ub 0.99999999999999989"
 * shows the difference and "lb 0.1" stays short. */
static const char *num(double v, char *buf, size_t size)
{
    snprintf(buf, size, "%.6g", v);
    if (strtod(buf, NULL) != v && !isnan(v)) {
        snprintf(buf, size, "%.17g", v);
    }
    return buf;
}

/* First non-finite entry of a rows x cols block: 1 and its (0-based) place, or 0. */
static int find_non_finite(const double *v, long rows, long cols, long *row, long *col)
{
    long i, j;
    for (i = 0; i < rows; ++i) {
        for (j = 0; j < cols; ++j) {
            if (!isfinite(v[i * cols + j])) {
                *row = i;
                *col = j;
                return 1;
            }
        }
    }
    return 0;
}

static int check_finite(const ismpc_qp_problem_t *p, char *err, size_t errlen)
{
    const long n = p->dims.n, meq = p->dims.meq, min = p->dims.min;
    const struct {
        const char *name;
        const double *v;
        long rows, cols;
        int vector;
    } blocks[] = {{"H", p->H, n, n, 0},       {"f", p->f, 1, n, 1}, {"Aeq", p->Aeq, meq, n, 0},
                  {"beq", p->beq, 1, meq, 1}, {"A", p->A, min, n, 0}};
    char b[32];
    long i, row, col;
    for (i = 0; i < (long)(sizeof(blocks) / sizeof(blocks[0])); ++i) {
        if (blocks[i].rows * blocks[i].cols == 0
            || !find_non_finite(blocks[i].v, blocks[i].rows, blocks[i].cols, &row, &col)) {
            continue;
        }
        if (blocks[i].vector) {
            ismpc_errmsg(err, errlen, "%s entry %ld is %s (H, f, Aeq, beq and A must be finite)",
                    blocks[i].name, col + 1, num(blocks[i].v[col], b, sizeof(b)));
        } else {
            ismpc_errmsg(err, errlen,
                    "%s row %ld, column %ld is %s (H, f, Aeq, beq and A must be finite)",
                    blocks[i].name, row + 1, col + 1,
                    num(blocks[i].v[row * blocks[i].cols + col], b, sizeof(b)));
        }
        return ISMPC_ERR_NUMERIC;
    }
    return ISMPC_OK;
}

/* " (a bound on xJ)" when row @p i of A has a single nonzero, in column J; "" otherwise. */
static const char *bound_on(const ismpc_qp_problem_t *p, long i, char *buf, size_t size)
{
    long j, nonzero = -1, n = p->dims.n;
    for (j = 0; j < n; ++j) {
        if (p->A[i * n + j] != 0.0) {
            if (nonzero >= 0) {
                return "";
            }
            nonzero = j;
        }
    }
    if (nonzero < 0) {
        return "";
    }
    snprintf(buf, size, " (a bound on x%ld)", nonzero + 1);
    return buf;
}

static int check_bounds(const ismpc_qp_problem_t *p, char *err, size_t errlen)
{
    char b1[32], b2[32], on[48];
    long i;
    for (i = 0; i < p->dims.min; ++i) {
        double lo = p->lb[i], hi = p->ub[i];
        if (isnan(lo) || isnan(hi)) {
            ismpc_errmsg(err, errlen, "%s entry %ld is nan (a bound may be -inf or inf, not nan)",
                    isnan(lo) ? "lb" : "ub", i + 1);
        } else if (lo == INFINITY) {
            ismpc_errmsg(err, errlen, "lb entry %ld is inf: no x satisfies row %ld of A%s; a lower "
                    "bound may be -inf, not inf", i + 1, i + 1, bound_on(p, i, on, sizeof(on)));
        } else if (hi == -INFINITY) {
            ismpc_errmsg(err, errlen, "ub entry %ld is -inf: no x satisfies row %ld of A%s; an "
                    "upper bound may be inf, not -inf", i + 1, i + 1, bound_on(p, i, on, sizeof(on)));
        } else if (lo > hi) {
            ismpc_errmsg(err, errlen, "row %ld of A%s has lb %s > ub %s", i + 1,
                    bound_on(p, i, on, sizeof(on)), num(lo, b1, sizeof(b1)),
                    num(hi, b2, sizeof(b2)));
        } else {
            continue;
        }
        return ISMPC_ERR_NUMERIC;
    }
    return ISMPC_OK;
}

static int check_symmetric(const ismpc_qp_problem_t *p, char *err, size_t errlen)
{
    const long n = p->dims.n;
    const double *H = p->H;
    char b1[32], b2[32];
    long i, j;
    for (i = 0; i < n; ++i) {
        for (j = i + 1; j < n; ++j) {
            double up = H[i * n + j], lo = H[j * n + i];
            double scale = fmax(fmax(fabs(up), fabs(lo)), sqrt(fabs(H[i * n + i] * H[j * n + j])));
            if (fabs(up - lo) > ISMPC_QP_CHECK_SYM_TOL * scale) {
                ismpc_errmsg(err, errlen, "H is not symmetric: row %ld, column %ld is %s but row "
                        "%ld, column %ld is %s", i + 1, j + 1, num(up, b1, sizeof(b1)), j + 1, i + 1,
                        num(lo, b2, sizeof(b2)));
                return ISMPC_ERR_NUMERIC;
            }
        }
    }
    return ISMPC_OK;
}

/* The dot product of lib/ismpc_qp.c (four partial sums), so that the factorisation below rounds
 * as the solver's does. */
static double dot4(const double *a, const double *b, long n)
{
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    long i = 0;
    for (; i + 4 <= n; i += 4) {
        s0 += a[i] * b[i];
        s1 += a[i + 1] * b[i + 1];
        s2 += a[i + 2] * b[i + 2];
        s3 += a[i + 3] * b[i + 3];
    }
    for (; i < n; ++i) {
        s0 += a[i] * b[i];
    }
    return (s0 + s2) + (s1 + s3);
}

/* The Cholesky factorisation H = L L' that ismpc_qp_solve() runs (lower triangle, same
 * threshold); it names the row where it fails. */
static int check_positive_definite(const ismpc_qp_problem_t *p, char *err, size_t errlen)
{
    const long n = p->dims.n;
    const double *H = p->H;
    double *L = malloc((size_t)n * (size_t)n * sizeof(double));
    char b1[32], b2[32];
    long i, j;
    if (L == NULL) {
        ismpc_errmsg(err, errlen, "out of memory for checking H (%ld x %ld)", n, n);
        return ISMPC_ERR_MEMORY;
    }
    for (j = 0; j < n; ++j) {
        double diag = H[j * n + j], piv = diag - dot4(L + j * n, L + j * n, j);
        if (!(piv > DBL_EPSILON * fabs(diag)) || !isfinite(piv)) {
            if (!(diag > 0.0)) {
                ismpc_errmsg(err, errlen, "H is not positive definite: row %ld, column %ld is %s "
                        "(every diagonal entry must be > 0)", j + 1, j + 1, num(diag, b1, sizeof(b1)));
            } else if (!isfinite(piv)) {
                ismpc_errmsg(err, errlen, "H is not positive definite: its Cholesky factorisation "
                        "overflows at row %ld", j + 1);
            } else if (piv < 0.0) {
                ismpc_errmsg(err, errlen, "H is not positive definite: its Cholesky factorisation "
                        "fails at row %ld, pivot %s < 0 (diagonal entry %s): the leading %ld x %ld "
                        "block of H is indefinite", j + 1, num(piv, b1, sizeof(b1)),
                        num(diag, b2, sizeof(b2)), j + 1, j + 1);
            } else {
                ismpc_errmsg(err, errlen, "H is not positive definite: its Cholesky factorisation "
                        "fails at row %ld, pivot %s <= DBL_EPSILON times the diagonal entry %s: "
                        "the leading %ld x %ld block of H is singular", j + 1,
                        num(piv, b1, sizeof(b1)), num(diag, b2, sizeof(b2)), j + 1, j + 1);
            }
            free(L);
            return ISMPC_ERR_NUMERIC;
        }
        piv = sqrt(piv);
        L[j * n + j] = piv;
        for (i = j + 1; i < n; ++i) {
            L[i * n + j] = (H[i * n + j] - dot4(L + i * n, L + j * n, j)) / piv;
        }
    }
    free(L);
    return ISMPC_OK;
}

int ismpc_qp_check_problem(const ismpc_qp_problem_t *p, char *err, size_t errlen)
{
    int rc;
    if (p == NULL || p->dims.n < 1 || p->dims.meq < 0 || p->dims.min < 0 || p->H == NULL
        || p->f == NULL || (p->dims.meq > 0 && (p->Aeq == NULL || p->beq == NULL))
        || (p->dims.min > 0 && (p->A == NULL || p->lb == NULL || p->ub == NULL))) {
        ismpc_errmsg(err, errlen, "invalid problem (dims or a NULL array)");
        return ISMPC_ERR_ARG;
    }
    if ((rc = check_finite(p, err, errlen)) != ISMPC_OK
        || (rc = check_bounds(p, err, errlen)) != ISMPC_OK
        || (rc = check_symmetric(p, err, errlen)) != ISMPC_OK
        || (rc = check_positive_definite(p, err, errlen)) != ISMPC_OK) {
        return rc;
    }
    return ISMPC_OK;
}
