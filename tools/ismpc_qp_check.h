/**
 * @file ismpc_qp_check.h
 * @brief Tool side: say which entry of a QP makes ismpc_qp_solve() answer bad_input (the solver
 *        only says that it does). Used by ismpc-qpsolve on QP files.
 */
#ifndef ISMPC_QP_CHECK_H
#define ISMPC_QP_CHECK_H

#include <stddef.h>

#include "ismpc_qp.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Asymmetry ismpc_qp_check_problem() accepts in H: |H_ij - H_ji| relative to the largest of
 *  |H_ij|, |H_ji| and sqrt(|H_ii H_jj|) (the solver reads only the lower triangle). */
#define ISMPC_QP_CHECK_SYM_TOL 1e-10

/**
 * Check the content of @p p for what ismpc_qp_solve() rejects as bad input, and say where: the
 * first non-finite entry of H, f, Aeq, beq or A; a NaN bound, lb = +inf, ub = -inf or lb > ub
 * (naming the row of A and, for a row with one nonzero, the variable it bounds); H not symmetric
 * (beyond ISMPC_QP_CHECK_SYM_TOL); H not positive definite (the solver's Cholesky factorisation,
 * with its threshold, naming the row where it fails). Rows, columns and entries count from 1.
 * Tool side: allocates n*n doubles for the factorisation.
 * @param[out] err  one line without the file name, e.g. "row 3 of A (a bound on x2) has lb 1 >
 *                  ub 0" (may be NULL)
 * @return 0 (ISMPC_OK) when the solver will accept the data; ISMPC_ERR_NUMERIC for bad data;
 *         ISMPC_ERR_ARG for NULL or inconsistent arguments; ISMPC_ERR_MEMORY when allocation fails.
 */
int ismpc_qp_check_problem(const ismpc_qp_problem_t *p, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
