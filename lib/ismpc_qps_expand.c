/*
 * The dense form of a structured problem (ismpc_qps_expand(), declared in ismpc_qps.h): H, Aeq
 * and A for the dense solver, QP files and checks.
 */
#include <string.h>

#include "ismpc_qps_internal.h"

static void expand_rows(const ismpc_qps_problem_t *p, const ismpc_qps_row_t *rows, int m,
                        double *A)
{
    const int C = p->dims.C;
    const size_t n = 2u * (size_t)C + (size_t)p->dims.nf;
    int i, b, l, e;
    memset(A, 0, (size_t)m * n * sizeof(double));
    for (i = 0; i < m; ++i) {
        const ismpc_qps_row_t *a = &rows[i];
        double *Ai = A + (size_t)i * n;
        for (b = 0; b < 2; ++b)
            for (l = 0; l < a->len; ++l)
                Ai[(size_t)b * C + l] = a->c[b] * p->profile[(size_t)a->profile * C + l];
        for (e = a->sp_begin; e < a->sp_begin + a->sp_count; ++e)
            Ai[2 * (size_t)C + (size_t)p->sp_idx[e]] += p->sp_val[e];
    }
}

ismpc_status ismpc_qps_expand(const ismpc_qps_problem_t *prob, double *H, double *Aeq, double *A)
{
    size_t n, i;
    ismpc_status rc;
    if (prob == NULL || H == NULL)
        return ISMPC_ERR_ARG;
    rc = ismpc_qps_check_problem(prob);
    if (rc != ISMPC_OK)
        return rc;
    if ((prob->dims.meq > 0 && Aeq == NULL) || (prob->dims.min > 0 && A == NULL))
        return ISMPC_ERR_ARG;
    n = 2u * (size_t)prob->dims.C + (size_t)prob->dims.nf;
    memset(H, 0, n * n * sizeof(double));
    for (i = 0; i < n; ++i)
        H[i * n + i] = i < 2u * (size_t)prob->dims.C ? prob->h_ramp
                                                    : prob->h_free[i - 2u * (size_t)prob->dims.C];
    if (prob->dims.meq > 0)
        expand_rows(prob, prob->eq, prob->dims.meq, Aeq);
    if (prob->dims.min > 0)
        expand_rows(prob, prob->in, prob->dims.min, A);
    return ISMPC_OK;
}
