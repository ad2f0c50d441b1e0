/**
 * @file ismpc_runner.h
 * @brief Closed-loop run of a scenario on the LIP: the offline runner behind `ismpc-plan`, the
 *        paper-simulation tests and the benchmark.
 *
 * Each tick: the MPC is initialised from the plant's measured CoM state and the ZMP of the model
 * (Sec. VI-B), solves, and the plant integrates (4) over delta with the first ZMP velocity and any
 * push. Footsteps touch down where the last solve before touchdown put them. The run stops at the
 * end of the duration, at the first QP that is not solved (infeasible or at its iteration cap; no
 * fallback: the paper's feasibility experiments must show), or when |CoM - ZMP| exceeds
 * ISMPC_RUNNER_DIVERGED on either axis.
 */
#ifndef ISMPC_RUNNER_H
#define ISMPC_RUNNER_H

#include <stddef.h>

#include "ismpc_export.h"
#include "ismpc_mpc.h"
#include "ismpc_scenario.h"
#include "ismpc_status.h"
#include "ismpc_swing.h"
#include "ismpc_timeline.h"

#ifdef __cplusplus
extern "C" {
#endif

/** m, distance from an end of the feasibility interval within which no verdict is given. */
#define ISMPC_RUNNER_VERDICT_TOL 1e-7

/** m, |CoM - ZMP| beyond which a run counts as diverged. */
#define ISMPC_RUNNER_DIVERGED 1.0

/** Where a run stands. */
typedef enum {
    ISMPC_RUN_RUNNING = 0, /**< more ticks to go */
    ISMPC_RUN_DONE,        /**< duration reached */
    ISMPC_RUN_INFEASIBLE,  /**< a QP was infeasible */
    ISMPC_RUN_DIVERGED,    /**< |CoM - ZMP| > ISMPC_RUNNER_DIVERGED */
    ISMPC_RUN_ERROR,       /**< a library call failed (see the last record's status) */
    ISMPC_RUN_ITERATION_LIMIT /**< a QP hit its iteration cap (qp_max_iterations) */
} ismpc_run_state_t;

/** Runner settings. */
typedef struct {
    ismpc_clock_us_fn clock;   /**< monotonic clock for timing, NULL for none */
    void *clock_ctx;           /**< passed to clock */
    int analyse_feasibility;   /**< 1: compute the feasibility intervals every tick */
} ismpc_runner_settings_t;

/** One tick of a run (the state is the one at t, before the tick's input is applied). */
typedef struct {
    long tick;                 /**< k */
    double t;                  /**< s, t_k */
    ismpc_mpc_state_t state;   /**< plant state at t_k */
    double com_acc[2];         /**< m/s^2, CoM acceleration at t_k */
    double dcm[2];             /**< m, x_u, y_u at t_k, eq. (9) */
    int support;               /**< 0 double support, 1 left, 2 right */
    ismpc_mpc_result_t mpc;    /**< solve at t_k */
    ismpc_status call_status;  /**< status of the MPC call */
    double tick_us;            /**< us, build + solve + integration (0 without a clock) */
    double zmp_lo[2], zmp_hi[2];/**< m, axis-aligned bounds of the ZMP region at t_k */
    int has_interval;          /**< 1 if xu_lo/xu_hi hold the sampled feasibility interval */
    double xu_lo[2], xu_hi[2]; /**< m, exact feasible DCM interval of this tick's sampled QP */
    int interval_verdict;      /**< what the interval predicts for this tick's QP: 1 feasible,
                                    0 infeasible, -1 no interval, or the DCM within
                                    ISMPC_RUNNER_VERDICT_TOL of an end (too close to call) */
    int has_bounds26;          /**< 1 if bounds26 hold the continuous-time bounds (26) of the
                                    run's tail (ismpc_feasibility_bounds()); 0 for the standard
                                    MPC, footstep variables and the periodic tail */
    double bounds26_lo[2], bounds26_hi[2]; /**< m, x and y */
    double zmp_violation;      /**< m, worst region violation of the predicted ZMP (solved QPs) */
    double com_minus_zmp[2];   /**< m */
    int gait_mode;             /**< velocity-command runs: ismpc_gait_mode_t after the tick */
    int touchdown;             /**< velocity-command runs: 1 if a footstep touched down */
    int stopping;              /**< velocity-command runs: 1 if the plan ends standing */
    ismpc_swing_plan_ref_t swing; /**< velocity-command runs: swing foot at t_k */
    int has_template;          /**< 1 for velocity-command runs */
    double template_pose[3];   /**< template robot (2) at t_k: x m, y m, theta rad */
} ismpc_runner_record_t;

/** Opaque runner. */
typedef struct ismpc_runner ismpc_runner_t;

/** @return bytes needed for @p sc, 0 if the scenario is invalid. */
ISMPC_EXPORT size_t ismpc_runner_work_size(const ismpc_scenario_t *sc);

/**
 * Set up a run in caller memory.
 * @param settings NULL for defaults (no clock, no feasibility analysis)
 * @param[out] err message naming the problem (footstep lines, parameters)
 * Scenarios with explicit footsteps run the MPC on them; scenarios with velocity commands run the
 * gait generator (ismpc_gait.h), starting from standing with the feet ell apart about the origin.
 */
ISMPC_EXPORT ismpc_status ismpc_runner_init(ismpc_runner_t **r, void *mem, size_t mem_size,
                                            const ismpc_scenario_t *sc,
                                            const ismpc_runner_settings_t *settings, char *err,
                                            size_t errlen);

/**
 * Run one tick and describe it in @p rec. Call while ismpc_runner_state() is ISMPC_RUN_RUNNING.
 * @return the status of the MPC call (ISMPC_OK also when the QP was infeasible).
 */
ISMPC_EXPORT ismpc_status ismpc_runner_step(ismpc_runner_t *r, ismpc_runner_record_t *rec);

/** @return the run's ismpc_run_state_t. */
ISMPC_EXPORT int ismpc_runner_state(const ismpc_runner_t *r);

/** @return the footsteps as executed so far (adapted positions for those that touched down). */
ISMPC_EXPORT const ismpc_footplan_t *ismpc_runner_plan(const ismpc_runner_t *r);

/** @return the MPC workspace (for QP dumps and inspection). */
ISMPC_EXPORT const ismpc_mpc_t *ismpc_runner_mpc(const ismpc_runner_t *r);

/** @return ticks in the run's duration. */
ISMPC_EXPORT long ismpc_runner_total_ticks(const ismpc_runner_t *r);

/** @return a static name for a run state: "running", "done", "infeasible", "diverged", "error",
 *  "iteration_limit". */
ISMPC_EXPORT const char *ismpc_run_state_str(int state);

#ifdef __cplusplus
}
#endif

#endif
