/**
 * @file ismpc_qps.h
 * @brief Structure-exploiting dual active-set solver for the IS-MPC QP ("qps" = structured QP).
 *
 * Variable stacking (the only one this module knows):
 *
 *     x = [r0 (C values), r1 (C values), u (nf values)],   n = 2C + nf,
 *
 * two "ramp" blocks r0, r1 (in IS-MPC the ZMP velocities along x and y over the control horizon)
 * and a few free variables u (footstep coordinates). Problem:
 *
 *     minimise    1/2 x'Hx + f'x,   H = diag(h_ramp (2C times), h_free[0..nf-1])
 *     subject to  a_j x  = beq_j                 (meq rows)
 *                 lb_i <= a_i x <= ub_i           (min rows; lb may be -INFINITY, ub +INFINITY)
 *
 * where every row has the form
 *
 *     a x = sum_{b=0,1} c[b] * sum_{l < len} profile_p[l] * r_b[l]  +  sum_e val_e * u[idx_e]
 *
 * (a coefficient per ramp block times one of a few weight profiles shared by all rows, truncated to
 * its first len samples, plus a short sparse part on u). A ZMP row at sample i uses the all-ones
 * profile with len = i; a kinematic row has len = 0; a stability row uses a decaying profile with
 * len = C.
 *
 * Method: the dual active-set method of ismpc_qp.h (Goldfarb-Idnani family, same choice of the most
 * violated row, same steps) in range-space form. With D = H it keeps the oriented working-set rows
 * N (n_k = s_k a_k, s_k = +1 at the upper bound and for an equality oriented so, -1 at the lower
 * bound) and the inverse L^{-1} of the Cholesky factor of S = N' D^{-1} N (k x k), and never forms
 * a dense row: dot products under D^{-1}, row values and the iterate x = -D^{-1}(f + N mu) come
 * from prefix sums of the profiles. Cost per iteration: an addition O(C * n_profiles + min + nnz +
 * k^2), i.e. O(n + k^2) for the IS-MPC rows; a drop within an addition O(k (k - j)) for working-set
 * entry j (O(k) for the last one); once per solve O(C * n_profiles^2 + min + nnz) for the profile
 * Gram prefix sums and the row norms. Nothing is O(n * m) or O(n^2).
 *
 * Conventions shared with ismpc_qp.h: the multiplier signs (H x + f + Aeq' y_eq + A' y_in = 0,
 * y_in > 0 at the upper bound, < 0 at the lower bound), the info struct and its verdicts, the
 * tolerances (violation divided by the row's 2-norm against feas_tol), the warm start (the stored
 * or given working set is added first; rows beyond min, sides with an infinite bound, rows already
 * in and linearly dependent rows are skipped; wrong-sign multipliers are dropped until the set is
 * dual feasible, then the dual iterations continue; the optimum is the same as from a cold start).
 * ismpc_qps_expand() writes the dense ismpc_qp_problem_t matrices of the same problem, so that
 * ismpc_qp_solve() and ismpc_qp_kkt_residual() apply to it directly.
 *
 * Differences from ismpc_qp.h:
 * - Linear dependence is judged on the Schur-complement pivot, the squared D^{-1/2}-norm of the
 *   part of the new row outside the span of the working set. It is computed from that residual
 *   (not as a difference, which cancels), but the factor of S carries the rounding of its updates:
 *   a new row is dependent when its pivot is below max(dep_tol^2, ISMPC_QPS_PIVOT_FLOOR) times
 *   n' D^{-1} n. A dependent equality row is skipped when it is consistent (violation at most
 *   feas_tol times its 2-norm at the point satisfying the earlier equalities) and makes the
 *   problem ISMPC_QP_INFEASIBLE otherwise.
 * - x is recomputed from the multipliers after every step, so it never drifts from stationarity,
 *   but large multipliers (a heavily weighted slack, say) cancel in x = -D^{-1}(f + N mu). At the
 *   optimum one step of iterative refinement on the working-set rows (mu += S^{-1}(N'x - b),
 *   x -= D^{-1} N S^{-1}(N'x - b)) restores their accuracy, and they are checked before
 *   ISMPC_QP_SOLVED is reported. If a working-set row is still off its bound by more than
 *   feas_tol (times its norm), the multipliers are solved for afresh once; if that does not hold
 *   either (multipliers running away on a nearly infeasible problem) the verdict is
 *   ISMPC_QP_INFEASIBLE: no point meeting every row to feas_tol can be found in double precision.
 * - Factorisation reuse across solves is for an MPC time shift the caller announces
 *   (ismpc_qps_set_shift()): the rows of the last working set that are the old ones moved on in
 *   time (checked exactly) keep their factor, updated by a few rank-one downdates in O(k^2), and
 *   are not counted as iterations; the equality rows and every other warm-start row are added
 *   again (O(n + k^2) each, counted as iterations as in ismpc_qp).
 * - On ISMPC_QP_ITERATION_LIMIT and ISMPC_QP_INFEASIBLE the returned x and multipliers are the last
 *   iterate, including the partial multiplier of the row being added, so that they satisfy
 *   H x + f + Aeq' y_eq + A' y_in = 0; the stored working set is the one reached (a warm start
 *   from it continues the work, if max_iterations leaves room for re-adding it). If the cap hits
 *   while the warm start repairs multiplier signs, some multipliers may still have the wrong sign.
 *   x is never returned as a solution then.
 *
 * Memory: the working set holds up to k_max = min(2C + nf, meq + min) rows (no working set needs
 * more: a nearly infeasible problem may fill it before the dependent row that proves
 * infeasibility comes), and its packed inverse Cholesky factor takes k_max(k_max + 1)/2 doubles, e.g.
 * 1.7 MB for C = 320, nf = 12 and 10.7 MB for C = 800, nf = 32, twice over with the copy of
 * ismpc_qps_keep_factor(); everything else is O(C n_profiles^2 + nf + min). Only the leading k rows are touched.
 */
#ifndef ISMPC_QPS_H
#define ISMPC_QPS_H

#include <stddef.h>

#include "ismpc_export.h"
#include "ismpc_qp.h"
#include "ismpc_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest number of weight profiles. */
#define ISMPC_QPS_MAX_PROFILES 16
/** Floor of the relative pivot below which a new working-set row counts as dependent (the
 *  squared relative distance from the span: 1e-12 is an angle of 1e-6 rad). */
#define ISMPC_QPS_PIVOT_FLOOR 1e-12

/** One constraint row; see the file comment for its value a x. */
typedef struct {
    int len;      /**< profile samples used, 0 <= len <= C (0: no ramp part) */
    int profile;  /**< profile index in [0, n_profiles); read only when len > 0 */
    double c[2];  /**< coefficient of the truncated profile on r0 and on r1 */
    int sp_begin; /**< first entry of the sparse part in the problem's sp_idx/sp_val pools, >= 0 */
    int sp_count; /**< entries of the sparse part, >= 0, sp_begin + sp_count <= nnz (a repeated
                       index adds up) */
} ismpc_qps_row_t;

/** Problem dimensions. */
typedef struct {
    int C;          /**< samples per ramp block, >= 0 */
    int nf;         /**< free variables, >= 0; n = 2C + nf must be >= 1 */
    int n_profiles; /**< weight profiles, 0 .. ISMPC_QPS_MAX_PROFILES (0: every row has len 0) */
    int meq;        /**< equality rows, >= 0 */
    int min;        /**< two-sided inequality rows, >= 0 */
    int nnz;        /**< size of the sparse pools sp_idx/sp_val, >= 0 */
} ismpc_qps_dims_t;

/** One structured QP; the solver reads the arrays and never keeps the pointers. */
typedef struct {
    ismpc_qps_dims_t dims;
    const double *profile;      /**< [n_profiles*C] profile p at sample l: profile[p*C + l]
                                     (may be NULL if C = 0 or n_profiles = 0) */
    double h_ramp;              /**< Hessian entry of every ramp variable, > 0 (read if C > 0) */
    const double *h_free;       /**< [nf] Hessian entries of u, > 0 (may be NULL if nf = 0) */
    const double *f;            /**< [2C + nf] linear cost, in the variable stacking above */
    const ismpc_qps_row_t *eq;  /**< [meq] equality rows (may be NULL if meq = 0) */
    const double *beq;          /**< [meq] equality right-hand sides */
    const ismpc_qps_row_t *in;  /**< [min] inequality rows (may be NULL if min = 0) */
    const double *lb;           /**< [min] lower bounds, -INFINITY allowed */
    const double *ub;           /**< [min] upper bounds, +INFINITY allowed (lb = ub is allowed:
                                     the row may become active on either side) */
    const int *sp_idx;          /**< [nnz] free-variable index of each pool entry, in [0, nf)
                                     (may be NULL if nnz = 0; every entry is checked) */
    const double *sp_val;       /**< [nnz] coefficient of each pool entry */
} ismpc_qps_problem_t;

/** Solver settings; start from ismpc_qps_settings_default(). Same meaning as in
 *  ismpc_qp_settings_t (dep_tol: see the file comment). */
typedef struct {
    int max_iterations; /**< cap on working-set changes (adds + drops) per solve; > 0 */
    double feas_tol;    /**< accepted violation, absolute, divided by the row's 2-norm; > 0 */
    double dep_tol;     /**< linear-dependence tolerance, relative, in (0, 1) */
    int warm_start;     /**< 1: start from the stored working set; 0: cold start every time */
} ismpc_qps_settings_t;

/** Opaque workspace. */
typedef struct ismpc_qps ismpc_qps_t;

/** @return the default settings: ISMPC_QP_DEFAULT_MAX_ITERATIONS, ISMPC_QP_DEFAULT_FEAS_TOL,
 *  ISMPC_QP_DEFAULT_DEP_TOL, warm start on. */
ISMPC_EXPORT ismpc_qps_settings_t ismpc_qps_settings_default(void);

/**
 * @return bytes of caller memory for problems up to @p max_dims (every field is a maximum), or 0
 *         if the dims are invalid (a negative field, 2C + nf < 1, n_profiles above
 *         ISMPC_QPS_MAX_PROFILES, C or nf above 65536, meq, min or nnz above 2^24). See the file
 *         comment for the size of the working set.
 */
ISMPC_EXPORT size_t ismpc_qps_work_size(const ismpc_qps_dims_t *max_dims);

/**
 * Create a workspace inside @p mem (at least ismpc_qps_work_size() bytes, any alignment).
 * @param[out] qp   handle, valid as long as @p mem is
 * @param settings  NULL means ismpc_qps_settings_default()
 * @return ISMPC_ERR_ARG for NULL pointers or invalid @p max_dims, ISMPC_ERR_PARAM for invalid
 *         settings, ISMPC_ERR_MEMORY if @p mem_size is too small.
 */
ISMPC_EXPORT ismpc_status ismpc_qps_init(ismpc_qps_t **qp, void *mem, size_t mem_size,
                                         const ismpc_qps_dims_t *max_dims,
                                         const ismpc_qps_settings_t *settings);

/** Replace the settings of a workspace (validated as in ismpc_qps_init()). */
ISMPC_EXPORT ismpc_status ismpc_qps_set_settings(ismpc_qps_t *qp,
                                                 const ismpc_qps_settings_t *settings);

/**
 * Solve one structured QP.
 * @param[out] x     [2C + nf] solution (last iterate when not solved; untouched on an error)
 * @param[out] y_eq  [meq] equality multipliers (may be NULL)
 * @param[out] y_in  [min] inequality multipliers, signed as in ismpc_qp.h (may be NULL)
 * @param[out] info  verdict and counters, as in ismpc_qp_solve()
 * @return ISMPC_OK when the solver ran (verdict in info->status); ISMPC_ERR_ARG for NULL pointers,
 *         negative dims, 2C + nf < 1, a row's len, profile or sparse range out of range or a pool
 *         index outside [0, nf); ISMPC_ERR_DIMS if a dimension exceeds the workspace;
 *         ISMPC_ERR_NUMERIC for NaN/inf data, h_ramp or h_free not > 0, a NaN bound, lb > ub,
 *         lb = +inf or ub = -inf. On every error info->status is ISMPC_QP_BAD_INPUT and the
 *         stored working set is left as it was.
 */
ISMPC_EXPORT ismpc_status ismpc_qps_solve(ismpc_qps_t *qp, const ismpc_qps_problem_t *prob,
                                          double *x, double *y_eq, double *y_in,
                                          ismpc_qp_info_t *info);

/**
 * Working set of the last solve (inequality rows only, in working-set order).
 * @param[out] rows   [cap] inequality row indices (may be NULL)
 * @param[out] sides  [cap] -1 lower bound, +1 upper bound (may be NULL)
 * @return number of entries (at most @p cap are written); 0 for a NULL @p qp
 */
ISMPC_EXPORT int ismpc_qps_active_set(const ismpc_qps_t *qp, int *rows, int *sides, int cap);

/**
 * Set the working set the next warm-started solve begins from (rows >= 0, sides -1/+1), e.g. the
 * last one shifted by the caller for an MPC time shift. Rows beyond the next problem's min are
 * skipped then, not here.
 * @return ISMPC_ERR_ARG for a NULL @p qp, a NULL array with count > 0, count < 0, a negative row
 *         or a side other than -1/+1; ISMPC_ERR_DIMS if count exceeds the workspace's working-set
 *         capacity min(2C + nf, meq + min) of its max dims. Nothing is stored on error.
 */
ISMPC_EXPORT ismpc_status ismpc_qps_set_active_set(ismpc_qps_t *qp, const int *rows,
                                                   const int *sides, int count);

/**
 * Announce that the next problem is the last one moved on in time, so that the next warm start can
 * carry the last solve's factor instead of re-adding its rows (call after the last solve, with
 * ismpc_qps_set_active_set() for the rows themselves). Entry e of the last working set (the order
 * of ismpc_qps_active_set()) is row @p new_row[e] of the next problem (-1: not in it), whose ramp
 * part is the old one without its first @p ramp_shift samples; old free variable i is the next
 * problem's free variable @p free_map[i] (-1: gone). The solver checks every carried row against
 * the next problem exactly and re-adds the rows that differ the usual way, so a wrong
 * announcement costs time, never accuracy. Ignored (ISMPC_OK) when the last solve left no factor
 * to carry (ismpc_qps_can_carry()), @p count or @p nf_old differ from the last solve's, or
 * @p ramp_shift is above 4; it applies to the next solve only.
 * @param new_row  [count] next row of each entry, or -1
 * @param free_map [nf_old] next index of each old free variable, or -1 (may be NULL if nf_old = 0)
 * @return ISMPC_ERR_ARG for a NULL @p qp, negative counts or shift, NULL arrays that are needed;
 *         ISMPC_ERR_DIMS if @p count or @p nf_old exceed the workspace.
 */
ISMPC_EXPORT ismpc_status ismpc_qps_set_shift(ismpc_qps_t *qp, int ramp_shift, const int *new_row,
                                              int count, const int *free_map, int nf_old);

/** Forget the stored working set: the next solve starts cold. NULL is ignored. */
ISMPC_EXPORT void ismpc_qps_reset(ismpc_qps_t *qp);

/**
 * @return 1 if the last solve left a factor that ismpc_qps_set_shift() can carry: it ended solved,
 *         or it stopped at the deadline (ISMPC_QP_TIME_LIMIT) between two working-set changes, and
 *         then the factor is that of the working set it reached (a warm start from it goes on with
 *         the work); 0 otherwise (NULL too).
 */
ISMPC_EXPORT int ismpc_qps_can_carry(const ismpc_qps_t *qp);

/**
 * Give the solves a deadline, as ismpc_qp_set_deadline(): the solver reads @p clock before every
 * working-set change (and before carrying a factor) and stops with ISMPC_QP_TIME_LIMIT once it
 * reads at least @p deadline_us; x, the multipliers and the stored working set are then those of
 * the iteration limit (last iterate, never a solution). Stopped between two working-set changes,
 * the solve leaves the factor of the set it reached for the next one to carry
 * (ismpc_qps_can_carry()); stopped within a row's addition, none (ismpc_qps_keep_factor() keeps
 * an older one). The time between two checks is one iteration, O(n + k^2), or one drop or
 * downdate of a carried factor, O(k^2). The deadline holds for every solve until it is changed.
 * @param clock        monotonic clock (us); NULL: no deadline
 * @param ctx          handed to @p clock
 * @param deadline_us  us on @p clock's scale; +INFINITY (or NaN): no deadline
 * NULL @p qp is ignored.
 */
ISMPC_EXPORT void ismpc_qps_set_deadline(ismpc_qps_t *qp, ismpc_qp_clock_us_fn clock, void *ctx,
                                         double deadline_us);

/**
 * Keep a copy of the last solve's factor and working set (what a time shift carries), so that a
 * solve that fails after it (infeasible, iteration cap) need not lose it: O(k^2) copy of the
 * k(k+1)/2 factor entries. Nothing is kept when the last solve did not end solved. NULL is ignored.
 */
ISMPC_EXPORT void ismpc_qps_keep_factor(ismpc_qps_t *qp);

/**
 * Put the copy of ismpc_qps_keep_factor() back, as if the solves since had not run, so that
 * ismpc_qps_set_shift() can carry it again (e.g. the same tick solved again with other right-hand
 * sides). Valid only while no solve has ended solved since the copy (a solved one drops it).
 * @return 1 if restored, 0 if there is no valid copy (NULL too)
 */
ISMPC_EXPORT int ismpc_qps_restore_factor(ismpc_qps_t *qp);

/**
 * Dense expansion of @p prob in the layout of ismpc_qp_problem_t (row-major, n = 2C + nf): with
 * dims {n, meq, min} and the same f, beq, lb, ub, ismpc_qp_solve() solves the same QP and
 * ismpc_qp_kkt_residual() checks answers of either solver. For tests, QP dumps and a dense
 * reference path; O(n * (n + meq + min)) and allocation free.
 * @param[out] H    [n*n] diagonal Hessian
 * @param[out] Aeq  [meq*n] equality rows (may be NULL if meq = 0)
 * @param[out] A    [min*n] inequality rows (may be NULL if min = 0)
 * @return as ismpc_qps_solve() for bad problems (nothing is written then); ISMPC_ERR_ARG for a
 *         NULL output that is needed.
 */
ISMPC_EXPORT ismpc_status ismpc_qps_expand(const ismpc_qps_problem_t *prob, double *H,
                                           double *Aeq, double *A);

#ifdef __cplusplus
}
#endif

#endif
