/*
 * KKT residuals of a candidate QP solution (declared in ismpc_qp.h): usable on any solver's
 * answer, allocation free. Kept apart from the solver so that it shares none of its code.
 */
#include "ismpc_qp.h"

#include <math.h>
#include <string.h>

static double row_dot(const double *a, const double *b, int n)
{
    double s = 0.0;
    int i;
    for (i = 0; i < n; ++i)
        s += a[i] * b[i];
    return s;
}

static double max2(double a, double b)
{
    return a > b ? a : b;
}

ismpc_status ismpc_qp_kkt_residual(const ismpc_qp_problem_t *prob, const double *x,
                                   const double *y_eq, const double *y_in, ismpc_qp_kkt_t *kkt)
{
    int n, meq, min, i, j;
    if (kkt != NULL) {
        memset(kkt, 0, sizeof(*kkt));
    }
    if (prob == NULL || x == NULL || kkt == NULL || prob->H == NULL || prob->f == NULL) {
        return ISMPC_ERR_ARG;
    }
    n = prob->dims.n;
    meq = prob->dims.meq;
    min = prob->dims.min;
    if (n < 1 || meq < 0 || min < 0) {
        return ISMPC_ERR_ARG;
    }
    if (meq > 0 && (prob->Aeq == NULL || prob->beq == NULL || y_eq == NULL)) {
        return ISMPC_ERR_ARG;
    }
    if (min > 0 && (prob->A == NULL || prob->lb == NULL || prob->ub == NULL || y_in == NULL)) {
        return ISMPC_ERR_ARG;
    }
    /* stationarity, one component at a time so that nothing is allocated */
    for (i = 0; i < n; ++i) {
        double g = row_dot(prob->H + (size_t)i * n, x, n) + prob->f[i];
        for (j = 0; j < meq; ++j) {
            g += prob->Aeq[(size_t)j * n + i] * y_eq[j];
        }
        for (j = 0; j < min; ++j) {
            g += prob->A[(size_t)j * n + i] * y_in[j];
        }
        kkt->stationarity = max2(kkt->stationarity, fabs(g));
    }
    for (j = 0; j < meq; ++j) {
        kkt->primal_eq = max2(kkt->primal_eq,
                               fabs(row_dot(prob->Aeq + (size_t)j * n, x, n) - prob->beq[j]));
    }
    for (j = 0; j < min; ++j) {
        double ax = row_dot(prob->A + (size_t)j * n, x, n), y = y_in[j];
        kkt->primal_in = max2(kkt->primal_in, max2(prob->lb[j] - ax, ax - prob->ub[j]));
        if (y > 0.0) {
            if (isfinite(prob->ub[j])) {
                kkt->complementarity = max2(kkt->complementarity, y * fabs(ax - prob->ub[j]));
            } else {
                kkt->dual_sign = max2(kkt->dual_sign, y);
            }
        } else if (y < 0.0) {
            if (isfinite(prob->lb[j])) {
                kkt->complementarity = max2(kkt->complementarity, -y * fabs(ax - prob->lb[j]));
            } else {
                kkt->dual_sign = max2(kkt->dual_sign, -y);
            }
        }
    }
    kkt->max = max2(max2(kkt->stationarity, kkt->primal_eq),
                     max2(max2(kkt->primal_in, kkt->dual_sign), kkt->complementarity));
    return ISMPC_OK;
}
