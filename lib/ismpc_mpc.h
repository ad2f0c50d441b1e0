/**
 * @file ismpc_mpc.h
 * @brief The IS-MPC QP of Sec. VI-A (and the 'standard MPC' comparator of Sec. VII-A), built and
 *        solved for one tick, and one MPC iteration of Sec. VI-B.
 *
 * Variable stacking of the QP (n = 2C + 2F):
 *
 *     x = ( xdot_z[0..C-1], ydot_z[0..C-1], x_f[0..F-1], y_f[0..F-1] )
 *
 * xdot_z[i] is the ZMP velocity over [t_{k+i}, t_{k+i+1}); x_f, y_f are the positions of the F
 * footsteps that have not touched down at t_k but do so before t_{k+C} (none when beta = inf).
 *
 * Row layout: inequality rows 2(i-1), 2(i-1)+1 are the ZMP constraint (6) at sample i = 1..C along
 * the region's own x and y axes (moving constraint in double support); rows 2C + 2f, 2C + 2f + 1
 * are the kinematic constraint (7) of free footstep f in the frame of its predecessor. Equality
 * rows 0 and 1 are the stability constraint for x and y (IS-MPC only).
 *
 * Cost: IS-MPC ||xdot_z||^2 + ||ydot_z||^2 + beta ||p_f - p_f^candidate||^2 (Sec. VI-A); the
 * standard MPC the CoM-jerk norms instead of the first two terms (Sec. VII-A). Either may add the
 * ZMP-centring term zmp_center_weight * sum_{i=1..C} |z_i - c_i|^2 (planned ZMP minus the centre of
 * its region, both axes, footstep variables in the centre where free: Fig. 11's "term for keeping
 * the ZMP close to the foot center").
 *
 * Solvers (params qp_solver): structured (default for IS-MPC) hands the QP to ismpc_qps, whose
 * cost and time per iteration are O(n + k^2) for k working-set rows; dense expands the same rows
 * and hands them to ismpc_qp (the reference path; the standard MPC's dense jerk cost and the
 * ZMP-centring term, dense in the ZMP velocities, always use it). Both return the same optimum.
 *
 * Fallback (params fallback = soft): when the QP is infeasible it is solved again with the two
 * stability rows moved into the cost as fallback_weight * |Aeq x - beq|^2: on the dense path as
 * that penalty (no equality rows), on the structured path through two slack variables s appended
 * after the footsteps (cost fallback_weight * s^2, rows Aeq x - s = beq), which keeps the cost
 * diagonal and has the same optimum.
 * The ZMP and kinematic constraints stay hard, so this QP is always feasible; the result is
 * flagged (res->fallback) and the hard verdict kept in res->hard_status.
 *
 * Stability constraint, written for each axis as
 *
 *     sum_i a_i zdot_i + sum_{t=C..P} w_t c(t_{k+t}) = kappa (x_u^k - x_z^k) + rho x_z^k
 *
 * with c(t) the centre of the ZMP admissible region (linear in the footsteps):
 * truncated (20): a_i = lambda^i, kappa = eta / (1 - lambda), w = 0, rho = 0;
 * periodic (22): a_i = lambda^i, kappa = eta (1 - lambda^C) / (1 - lambda);
 * anticipative, velocity form (18): the tail velocities (c_{t+1} - c_t) / delta for t in [C, P);
 * anticipative, position form (25): the tail position c(t) itself, with the integral of the planned
 * ZMP over [t_k, t_{k+C}] only, so a_i = lambda^i - kappa delta lambda^C and rho = kappa lambda^C.
 * Here lambda = exp(-eta delta).
 */
#ifndef ISMPC_MPC_H
#define ISMPC_MPC_H

#include <stddef.h>

#include "ismpc_export.h"
#include "ismpc_params.h"
#include "ismpc_qp.h"
#include "ismpc_qps.h"
#include "ismpc_status.h"
#include "ismpc_timeline.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Most footstep variables any workspace holds. */
#define ISMPC_MPC_MAX_FREE 64

/** LIP state of both axes: (CoM position m, CoM velocity m/s, ZMP position m). */
typedef struct {
    double x[3]; /**< sagittal (world x) */
    double y[3]; /**< coronal (world y) */
} ismpc_mpc_state_t;

/** Outcome of one tick. */
typedef struct {
    ismpc_qp_info_t qp;          /**< QP verdict and counters */
    double zmp_velocity[2];      /**< m/s, first input (x, y); valid when solved */
    int first_free;              /**< plan index of the first footstep variable */
    int n_free;                  /**< footstep variables F */
    double step_x[ISMPC_MPC_MAX_FREE]; /**< m, adapted footstep positions, [n_free] */
    double step_y[ISMPC_MPC_MAX_FREE]; /**< m */
    int n_variables;             /**< n of the QP */
    int n_inequalities;          /**< inequality rows */
    double qp_us;                /**< us, time in the QP solver (0 without a clock) */
    int fallback;                /**< 1: the QP was infeasible and the soft fallback solved it */
    ismpc_qp_result_t hard_status; /**< verdict on the QP with the hard stability constraint */
    int pulled_back;             /**< 1: that verdict was infeasible, and the hard QP was solved from
                                      the MPC's own prediction instead (see ismpc_mpc_solve()) */
    double pullback_dcm;         /**< m, DCM distance (x-y) between the given state and the
                                      prediction, left out when pulled back */
    ismpc_mpc_state_t state;     /**< the state the solution starts from: the given one, or the
                                      prediction's CoM position and velocity when pulled back, or
                                      the whole predicted state (CoM, velocity, ZMP) with deadline */
    int deadline;                /**< 1: the deadline of ismpc_mpc_set_deadline() passed before a
                                      QP was solved, and the answer is the last answer shifted on
                                      by one tick (see ismpc_mpc_set_deadline()); qp.status is then
                                      ISMPC_QP_SOLVED (an answer to apply), qp.iterations those of
                                      the solve that was stopped, hard_status the hard QP's verdict
                                      (ISMPC_QP_TIME_LIMIT if it was the one stopped) */
} ismpc_mpc_result_t;

/** Monotonic clock in microseconds, supplied by the caller (the library has no clock of its own);
 *  the same type as the solvers' ismpc_qp_clock_us_fn. */
typedef ismpc_qp_clock_us_fn ismpc_clock_us_fn;

/** Most consecutive ticks a deadline answers with the shifted plan (ismpc_mpc_set_deadline());
 *  the next tick then solves without a deadline. */
#define ISMPC_MPC_MAX_SHIFTED 8

/** Opaque workspace. */
typedef struct ismpc_mpc ismpc_mpc_t;

/** @return bytes needed for @p p (validated parameters), 0 if @p p is invalid. */
ISMPC_EXPORT size_t ismpc_mpc_work_size(const ismpc_params_t *p);

/**
 * Create the workspace in caller memory (any alignment).
 * @param[out] err message naming the invalid parameter (may be NULL)
 */
ISMPC_EXPORT ismpc_status ismpc_mpc_init(ismpc_mpc_t **mpc, void *mem, size_t mem_size,
                                         const ismpc_params_t *p, char *err, size_t errlen);

/**
 * Build and solve the QP at tick @p tick (t_k = tick * delta) from the state @p s.
 *
 * An infeasible hard QP is handled in this order (both off by default, see ismpc_params_t):
 * - pullback = prediction, and the last solve was at tick - 1: its prediction for t_k (the last
 *   plan shifted on, feasible by recursive feasibility, Sec. VII) replaces the CoM position and
 *   velocity of @p s, if their DCM is at most pullback_max away from it, and the hard QP is solved
 *   from there: res->pulled_back, res->state, res->pullback_dcm. In closed loop this is the
 *   measurement's correction (a fraction of a mm of DCM) that a plan with its ZMP at the edge of
 *   its region cannot take; the robot's own stabilisation is left it.
 * - fallback = soft: the stability constraint as a penalty (res->fallback), from @p s.
 * @param plan  footsteps: those down at t_k with their actual positions, the others with their
 *              candidate positions (the targets of the beta term)
 * @return ISMPC_OK when a QP was solved or found infeasible (see res->qp.status);
 *         ISMPC_ERR_DIMS if more footstep variables are needed than max_footsteps;
 *         ISMPC_ERR_NUMERIC for NaN/inf in the state.
 */
ISMPC_EXPORT ismpc_status ismpc_mpc_solve(ismpc_mpc_t *mpc, long tick, const ismpc_mpc_state_t *s,
                                          const ismpc_footplan_t *plan, ismpc_mpc_result_t *res);

/**
 * One MPC iteration (Sec. VI-B): solve, apply the first ZMP velocity, integrate (4) over delta.
 * @param accel     m/s^2, extra constant CoM acceleration over the interval (x, y), e.g. a push
 *                  force divided by the mass; NULL for none (the model itself)
 * @param[out] next state at t_{k+1}; unchanged unless res->qp.status is ISMPC_QP_SOLVED
 * @param[out] com_acc m/s^2, CoM acceleration at t_{k+1} (x, y) (may be NULL)
 */
ISMPC_EXPORT ismpc_status ismpc_mpc_iterate(ismpc_mpc_t *mpc, long tick, const ismpc_mpc_state_t *s,
                                            const ismpc_footplan_t *plan, const double accel[2],
                                            ismpc_mpc_state_t *next, double com_acc[2],
                                            ismpc_mpc_result_t *res);

/**
 * Predicted trajectory of the last solve over the control horizon.
 * @param axis 0 = x, 1 = y
 * @return pointer to (C + 1) states of 3 doubles (CoM, CoM velocity, ZMP) at t_k .. t_{k+C}, or
 *         NULL before the first successful solve
 */
ISMPC_EXPORT const double *ismpc_mpc_prediction(const ismpc_mpc_t *mpc, int axis);

/** @return C, the control-horizon samples. */
ISMPC_EXPORT int ismpc_mpc_control_ticks(const ismpc_mpc_t *mpc);

/**
 * @return the QP of the last build in dense form (valid until the next solve), e.g. to dump it or
 * to check a solution with ismpc_qp_kkt_residual(). On the structured path the dense form is
 * expanded on the first call after a solve (O(n m), outside the tick's own cost).
 */
ISMPC_EXPORT const ismpc_qp_problem_t *ismpc_mpc_last_qp(const ismpc_mpc_t *mpc);

/** @return the QP of the last build in the structured form of ismpc_qps.h (valid until the next
 *  solve); the dense path builds the same rows before expanding them. */
ISMPC_EXPORT const ismpc_qps_problem_t *ismpc_mpc_last_structured_qp(const ismpc_mpc_t *mpc);

/**
 * Primal and dual solution of the last solve (valid until the next solve): x [n], y_eq [meq],
 * y_in [min] with the signs of ismpc_qp.h. @return ISMPC_ERR_UNSUPPORTED before the first build.
 */
ISMPC_EXPORT ismpc_status ismpc_mpc_last_solution(const ismpc_mpc_t *mpc, const double **x,
                                                  const double **y_eq, const double **y_in);

/** Forget the QP working set: the next solve starts cold. */
ISMPC_EXPORT void ismpc_mpc_reset(ismpc_mpc_t *mpc);

/** Time the QP solves with @p clock (NULL: no timing); the deadline reads it too. */
ISMPC_EXPORT void ismpc_mpc_set_clock(ismpc_mpc_t *mpc, ismpc_clock_us_fn clock, void *ctx);

/**
 * Deadline of the next solves, in us on the clock of ismpc_mpc_set_clock() (+INFINITY or NaN:
 * none, the default; it holds until changed, e.g. set every tick to release time + budget).
 * The solver reads the clock before every working-set change (ismpc_qps_set_deadline()) and
 * stops when the deadline has passed; the pullback and the soft fallback are not started after it.
 * The tick then answers with the last answer shifted on by one tick (res->deadline): the ZMP
 * velocities of the last answer from its second sample on (the last one 0), its footstep
 * positions (a footstep new to the horizon at its candidate), from that answer's prediction for
 * t_k, so that the trajectory is the one already planned, continued without the given state. That
 * costs O(C + F) and allocates nothing. The next tick warm starts from the working set the stopped
 * solve reached, carrying its factor (ismpc_qps_can_carry()), so that a solve longer than the
 * budget goes on over the next ticks; else from the last solved set and factor, restored. The
 * hard QP's verdict may also be decided before the solver starts (ismpc_mpc_stability_margin()).
 * The deadline applies only when the last answer was at tick - 1 and fewer than
 * ISMPC_MPC_MAX_SHIFTED ticks in a row were answered so; otherwise (the first tick, after a failed
 * tick, after a long run of shifted ticks) the solve runs to its end: there is no plan to
 * continue. The dense solver's Cholesky factorisation (the
 * standard MPC, a ZMP-centring term) is not interrupted.
 */
ISMPC_EXPORT void ismpc_mpc_set_deadline(ismpc_mpc_t *mpc, double deadline_us);

/**
 * The stability constraint of the last build for one axis, in the form of the file comment with
 * the fixed footsteps' tail contribution moved to the right-hand side:
 * sum_i a[i] zdot_i (+ free-footstep terms) = kappa (x_u - x_z^k) + rho x_z^k - tail_const.
 * Only for IS-MPC. @return ISMPC_ERR_UNSUPPORTED for the standard MPC or before the first build.
 */
typedef struct {
    const double *a;   /**< [C] coefficients of the ZMP velocities */
    double kappa;      /**< coefficient of x_u - x_z^k */
    double rho;        /**< coefficient of x_z^k */
    double tail_const; /**< tail contribution of the fixed footsteps */
    int has_free_terms;/**< 1 when free footsteps enter the tail */
} ismpc_mpc_stability_t;

/** Stability row of the last build, axis 0 = x, 1 = y. */
ISMPC_EXPORT ismpc_status ismpc_mpc_stability_row(const ismpc_mpc_t *mpc, int axis,
                                                  ismpc_mpc_stability_t *out);

/**
 * Feasibility of the last build (IS-MPC) as a function of its stability right-hand side.
 * The ZMP constraints (6) are boxes on the ZMP positions, in each sample's region frame, and the
 * kinematic constraints (7) boxes on the steps between free footsteps, so the set of right-hand
 * sides (beq_x, beq_y) of the two stability rows (18)/(25) for which the QP is feasible is the
 * image of a product of boxes under a linear map: a zonotope in the plane, exact for rotated
 * regions, the moving double-support region and free footsteps. ismpc_mpc_solve() builds it
 * (O(C + F^2), allocation free) and does not solve a hard QP (or its pullback) whose beq lies
 * outside it by more than 1e-9 relative to its size: the verdict is ISMPC_QP_INFEASIBLE with 0
 * iterations.
 * @param beq     [2] right-hand sides of the x and y stability rows (those of the last build, or
 *                others: the pullback changes them by -kappa d)
 * @param[out] margin distance of @p beq from the boundary of that set, in the units of beq
 *                (m/s: the rows weigh ZMP velocities), > 0 inside (feasible), < 0 outside
 *                (infeasible)
 * @return ISMPC_ERR_UNSUPPORTED for the standard MPC, before the first build, or for a build not in
 *         the layout of the file comment; ISMPC_ERR_ARG for NULL pointers.
 */
ISMPC_EXPORT ismpc_status ismpc_mpc_stability_margin(const ismpc_mpc_t *mpc, const double beq[2],
                                                     double *margin);

#ifdef __cplusplus
}
#endif

#endif
