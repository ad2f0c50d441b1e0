/**
 * @file ismpc_qp.h
 * @brief Small dense active-set solver for strictly convex QPs.
 *
 * Problem (all matrices row-major, double):
 *
 *     minimise    1/2 x'Hx + f'x
 *     subject to  Aeq x  = beq          (meq rows)
 *                 lb <= A x <= ub        (min rows; lb may be -INFINITY, ub +INFINITY)
 *
 * H must be symmetric positive definite. The method is a dual active-set method (Goldfarb-Idnani
 * family): it starts from the unconstrained minimum (or from a warm-start working set), keeps the
 * iterate dual feasible and adds the most violated constraint until the iterate is primal feasible.
 * It needs no feasible starting point and detects infeasibility when a violated constraint cannot
 * be added.
 *
 * Multiplier convention (also used by ismpc_qp_kkt_residual()):
 *
 *     H x + f + Aeq' y_eq + A' y_in = 0,
 *     y_in[i] > 0  =>  row i active at its upper bound (a_i x = ub_i),
 *     y_in[i] < 0  =>  row i active at its lower bound (a_i x = lb_i).
 *
 * Memory: ismpc_qp_work_size() for the largest dimensions, then ismpc_qp_init() on caller memory;
 * ismpc_qp_solve() allocates nothing and accepts any dimensions up to those.
 *
 * Warm start: the workspace remembers the working set of the last solve. With
 * settings.warm_start, the next solve begins from it (or from the set given with
 * ismpc_qp_set_active_set(), e.g. shifted by the caller for an MPC time shift): the rows are added
 * first, those whose multipliers come out with the wrong sign are dropped, and the dual iterations
 * continue from there. Rows that have become linearly dependent, rows beyond the current min and
 * sides whose bound is now infinite are skipped; the optimum is the same as from a cold start.
 * When H, Aeq and A are bit-identical to those of the last solve (which ended solved) only the
 * vectors changed: the solver then keeps its factorisation and the last optimum's working set
 * (a set given with ismpc_qp_set_active_set() is not used), re-solves on it, drops wrong-sign
 * multipliers and continues. This costs one comparison of the matrices with a stored copy and
 * saves the Cholesky factorisation and every re-added row. Rounding in the updated factors is
 * watched: when a working-set row's residual at the solution exceeds ISMPC_QP_REFRESH_TOL (times
 * its norm) the next solve factorises afresh. settings.reuse_factorisation = 0 turns this off.
 *
 * Tolerances: a row counts as violated when its violation divided by its 2-norm exceeds
 * settings.feas_tol; a new working-set row is linearly dependent when the part of L^{-1} n outside
 * the span of the working set (H = L L') is below settings.dep_tol times |L^{-1} n|.
 */
#ifndef ISMPC_QP_H
#define ISMPC_QP_H

#include <stddef.h>

#include "ismpc_export.h"
#include "ismpc_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Problem dimensions. */
typedef struct {
    int n;   /**< number of variables, >= 1 */
    int meq; /**< number of equality rows, >= 0 */
    int min; /**< number of two-sided inequality rows, >= 0 */
} ismpc_qp_dims_t;

/** One QP instance; the solver reads the arrays and never keeps the pointers. */
typedef struct {
    ismpc_qp_dims_t dims;
    const double *H;   /**< [n*n] Hessian, row-major, symmetric positive definite (symmetry is
                            not checked: the factorisation reads the lower triangle) */
    const double *f;   /**< [n] linear cost */
    const double *Aeq; /**< [meq*n] equality matrix, row-major (may be NULL if meq = 0) */
    const double *beq; /**< [meq] equality right-hand side */
    const double *A;   /**< [min*n] inequality matrix, row-major (may be NULL if min = 0) */
    const double *lb;  /**< [min] lower bounds, -INFINITY allowed */
    const double *ub;  /**< [min] upper bounds, +INFINITY allowed */
} ismpc_qp_problem_t;

/** Solver settings; start from ismpc_qp_settings_default(). */
typedef struct {
    int max_iterations;    /**< cap on working-set changes (adds + drops) per solve; > 0 */
    double feas_tol;       /**< accepted constraint violation, absolute, scaled by the row norm; > 0 */
    double dep_tol;        /**< a row whose component outside the working set's span is below this
                                (relative to its norm) is treated as linearly dependent; > 0 */
    int warm_start;        /**< 1: start from the stored working set; 0: cold start every time */
    int reuse_factorisation; /**< 1: with warm_start, keep the factorisation when the matrices
                                  are unchanged (see the file comment); 0: never */
} ismpc_qp_settings_t;

/** Working-set residual (relative to the row norm) above which a reused factorisation is
 *  refreshed at the next solve. */
#define ISMPC_QP_REFRESH_TOL 1e-12

/** Default iteration cap. */
#define ISMPC_QP_DEFAULT_MAX_ITERATIONS 2000
/** Default feasibility tolerance. */
#define ISMPC_QP_DEFAULT_FEAS_TOL 1e-12
/** Default linear-dependence tolerance. */
#define ISMPC_QP_DEFAULT_DEP_TOL 1e-12

/** What the solver concluded. */
typedef enum {
    ISMPC_QP_SOLVED = 0,        /**< x is optimal to tolerance */
    ISMPC_QP_INFEASIBLE,        /**< the constraints admit no point (x is the last iterate) */
    ISMPC_QP_ITERATION_LIMIT,   /**< max_iterations reached; x is the last (dual-feasible,
                                     primal-infeasible) iterate, never returned as a solution */
    ISMPC_QP_BAD_INPUT,         /**< NaN/inf in the data, NaN bound, lb > ub, lb = +inf, ub = -inf,
                                     or H not (numerically) positive definite */
    ISMPC_QP_TIME_LIMIT         /**< the deadline of ismpc_qp_set_deadline() (or
                                     ismpc_qps_set_deadline()) passed before the solver finished;
                                     x is the last iterate, as at the iteration limit */
} ismpc_qp_result_t;

/** Monotonic clock in microseconds, supplied by the caller (the library has no clock of its own). */
typedef double (*ismpc_qp_clock_us_fn)(void *ctx);

/** Outcome of one solve. */
typedef struct {
    ismpc_qp_result_t status; /**< solver verdict */
    int iterations;           /**< working-set changes made (adds + drops, equality rows and warm
                                   start included) */
    int n_active;             /**< inequality rows in the final working set */
    double objective;         /**< 1/2 x'Hx + f'x at the returned x */
    double max_violation;     /**< largest constraint violation at the returned x (absolute, not
                                   scaled by the row norm; equalities and inequalities) */
} ismpc_qp_info_t;

/** Opaque workspace. */
typedef struct ismpc_qp ismpc_qp_t;

/** @return the default settings (cap, tolerances, warm start on). */
ISMPC_EXPORT ismpc_qp_settings_t ismpc_qp_settings_default(void);

/** @return bytes of caller memory needed for problems up to @p max_dims (0 if dims are invalid). */
ISMPC_EXPORT size_t ismpc_qp_work_size(const ismpc_qp_dims_t *max_dims);

/**
 * Create a workspace inside @p mem (at least ismpc_qp_work_size() bytes, any alignment).
 * @param[out] qp       handle, valid as long as @p mem is
 * @param settings      NULL means ismpc_qp_settings_default()
 * @return ISMPC_ERR_MEMORY if @p mem_size is too small, ISMPC_ERR_PARAM for invalid settings,
 *         ISMPC_ERR_ARG for NULL pointers or invalid @p max_dims.
 */
ISMPC_EXPORT ismpc_status ismpc_qp_init(ismpc_qp_t **qp, void *mem, size_t mem_size,
                                        const ismpc_qp_dims_t *max_dims,
                                        const ismpc_qp_settings_t *settings);

/** Replace the settings of an initialised workspace (validated as in ismpc_qp_init()). */
ISMPC_EXPORT ismpc_status ismpc_qp_set_settings(ismpc_qp_t *qp, const ismpc_qp_settings_t *settings);

/**
 * Solve one QP.
 * @param[out] x     [n] solution (or last iterate when not solved; untouched when the call
 *                   returns an error code)
 * @param[out] y_eq  [meq] equality multipliers (may be NULL)
 * @param[out] y_in  [min] inequality multipliers, signed as in the file comment (may be NULL)
 * @param[out] info  verdict and counters
 * @return ISMPC_OK when the solver ran (the verdict is in info->status, which may be infeasible
 *         or iteration limit); ISMPC_ERR_DIMS if the problem exceeds the workspace;
 *         ISMPC_ERR_ARG for NULL pointers; ISMPC_ERR_NUMERIC for bad data (info->status is then
 *         ISMPC_QP_BAD_INPUT, as it is for every other error return). After an error the stored
 *         working set is left as it was.
 */
ISMPC_EXPORT ismpc_status ismpc_qp_solve(ismpc_qp_t *qp, const ismpc_qp_problem_t *prob, double *x,
                                         double *y_eq, double *y_in, ismpc_qp_info_t *info);

/**
 * Working set of the last solve.
 * @param[out] rows   [cap] inequality row indices
 * @param[out] sides  [cap] -1 lower bound, +1 upper bound
 * @return number of entries (at most @p cap are written)
 */
ISMPC_EXPORT int ismpc_qp_active_set(const ismpc_qp_t *qp, int *rows, int *sides, int cap);

/**
 * Set the working set the next warm-started solve begins from (rows >= 0, sides -1/+1).
 * Rows beyond the next problem's min are skipped then, not here.
 * @return ISMPC_ERR_ARG for a NULL pointer with count > 0, count < 0, a negative row or a side
 *         other than -1/+1; ISMPC_ERR_DIMS if count exceeds the workspace's max n (a working set
 *         never holds more than n rows). Nothing is stored on error.
 */
ISMPC_EXPORT ismpc_status ismpc_qp_set_active_set(ismpc_qp_t *qp, const int *rows,
                                                  const int *sides, int count);

/** Forget the stored working set: the next solve starts cold. */
ISMPC_EXPORT void ismpc_qp_reset(ismpc_qp_t *qp);

/**
 * Give the solves a deadline: before every working-set change the solver reads @p clock, and once
 * it reads at least @p deadline_us it stops with ISMPC_QP_TIME_LIMIT (the iterate and the stored
 * working set as at the iteration limit). The deadline holds for every solve until it is changed.
 * @param clock        monotonic clock (us); NULL: no deadline
 * @param ctx          handed to @p clock
 * @param deadline_us  us on @p clock's scale; +INFINITY (or NaN): no deadline
 * NULL @p qp is ignored.
 */
ISMPC_EXPORT void ismpc_qp_set_deadline(ismpc_qp_t *qp, ismpc_qp_clock_us_fn clock, void *ctx,
                                        double deadline_us);

/** KKT residuals of a candidate solution (absolute, unscaled); every field is >= 0 and 0 at an
 *  exact optimum. */
typedef struct {
    double stationarity;    /**< max |H x + f + Aeq' y_eq + A' y_in| */
    double primal_eq;       /**< max |Aeq x - beq| */
    double primal_in;       /**< max violation of lb <= A x <= ub */
    double dual_sign;       /**< max multiplier magnitude pointing at an infinite bound */
    double complementarity; /**< max |y_in[i]| * (distance of a_i x from the bound y_in[i] selects) */
    double max;             /**< the largest of the above */
} ismpc_qp_kkt_t;

/**
 * KKT residuals of (x, y_eq, y_in) for @p prob. Usable on any solver's answer; allocates nothing.
 * @p y_eq may be NULL only if meq = 0, @p y_in only if min = 0.
 * @return ISMPC_ERR_ARG for NULL pointers.
 */
ISMPC_EXPORT ismpc_status ismpc_qp_kkt_residual(const ismpc_qp_problem_t *prob, const double *x,
                                                const double *y_eq, const double *y_in,
                                                ismpc_qp_kkt_t *kkt);

/** @return a static name for @p s: "solved", "infeasible", "iteration_limit", "bad_input",
 *  "time_limit". */
ISMPC_EXPORT const char *ismpc_qp_result_str(ismpc_qp_result_t s);

#ifdef __cplusplus
}
#endif

#endif
