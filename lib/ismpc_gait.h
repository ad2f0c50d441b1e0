/**
 * @file ismpc_gait.h
 * @brief One tick of the gait generator from velocity commands (Sec. VI-B): candidate footsteps
 *        over Tp (Sec. III), the IS-MPC QP over Tc with the footstep positions as variables,
 *        the first input applied, and the swing-foot reference; plus the start/walk/stop modes.
 *
 * Each tick the plan handed to the MPC is: the footstep before the support foot, the support foot
 * (the last one down), then the candidates of ismpc_footsteps_generate() from the support foot
 * (timing by rule (1), orientations and timing kept, positions adapted by the MPC with weight
 * beta). The first candidate touches down where the last solve before its touchdown put it, and
 * becomes the support foot.
 *
 * Modes:
 * - standing: both feet down, the region bounds both feet. Walking starts when the commanded
 *   velocity is non-zero somewhere within the next T_init_ds: the robot keeps both feet down for
 *   T_init_ds (the initial double support, with the large region) and then lifts the first swing
 *   foot: at the very start the left one when the command turns or moves left, else the right
 *   one; after a stop the feet keep alternating.
 * - walking: as above.
 * - pause: the command counts as zero until resumed (ismpc_gait_set_paused()).
 * - stop: the first candidate whose step starts with zero commanded velocity (vx = vy = omega = 0)
 *   is the last footstep: it lands beside the support foot (ell apart, the in-place step of the
 *   generator, whose rule-(1) duration at v = 0 is the longest), the plan ends standing, and once
 *   it is down the robot stands with the CoM coming to rest between the feet. Since the plan is
 *   rebuilt every tick, a stop announced ahead is anticipated, and a new command before the last
 *   touchdown simply resumes walking.
 */
#ifndef ISMPC_GAIT_H
#define ISMPC_GAIT_H

#include <stddef.h>

#include "ismpc_export.h"
#include "ismpc_footsteps.h"
#include "ismpc_mpc.h"
#include "ismpc_params.h"
#include "ismpc_scenario.h"
#include "ismpc_status.h"
#include "ismpc_swing.h"
#include "ismpc_timeline.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Generator mode. */
typedef enum {
    ISMPC_GAIT_STANDING = 0, /**< both feet down, no step planned */
    ISMPC_GAIT_STARTING,     /**< initial double support before the first lift-off */
    ISMPC_GAIT_WALKING       /**< stepping (including the steps of a stop) */
} ismpc_gait_mode_t;

/** Where the robot starts: standing at rest. */
typedef struct {
    double left[3];  /**< left foot pose: x m, y m, theta rad (centre of its ZMP region) */
    double right[3]; /**< right foot pose */
    double com[2];   /**< m, CoM at rest (the ZMP under it) */
} ismpc_gait_start_t;

/** Most footsteps the landed log holds (later touchdowns are not logged). */
#define ISMPC_GAIT_LOG 256

/** Outcome of one tick. */
typedef struct {
    int mode;                       /**< ismpc_gait_mode_t after the tick */
    ismpc_mpc_result_t mpc;         /**< the IS-MPC solve */
    ismpc_footsteps_info_t footsteps; /**< the candidate generation */
    ismpc_swing_plan_ref_t swing;   /**< swing foot at t_k */
    int touchdown;                  /**< 1 if a footstep touched down at this tick */
    int stopping;                   /**< 1 if the plan ends standing (a stop is planned) */
} ismpc_gait_output_t;

/** Opaque generator. */
typedef struct ismpc_gait ismpc_gait_t;

/** @return bytes of caller memory for @p p (0 if invalid). */
ISMPC_EXPORT size_t ismpc_gait_work_size(const ismpc_params_t *p);

/**
 * Create a generator in caller memory, standing at @p start.
 * @param[out] err message naming the problem (may be NULL)
 */
ISMPC_EXPORT ismpc_status ismpc_gait_init(ismpc_gait_t **g, void *mem, size_t mem_size,
                                          const ismpc_params_t *p, const ismpc_gait_start_t *start,
                                          char *err, size_t errlen);

/**
 * Replace the velocity reference (piecewise-constant segments with start times: the preview).
 * @param seg [count] segments, count <= ISMPC_SCENARIO_MAX_VEL; copied
 * @return ISMPC_ERR_ARG for NULL or count out of range; ISMPC_ERR_NUMERIC for NaN/inf
 */
ISMPC_EXPORT ismpc_status ismpc_gait_set_velocity(ismpc_gait_t *g, const ismpc_velocity_segment_t *seg,
                                                  int count);

/**
 * Change the velocity reference from seg[0].t on (a command received at that time, with its
 * preview): the segments that start before seg[0].t are kept, so that steps already under way
 * keep the command they started with, and those after it are replaced. Use this for commands
 * arriving while walking; ismpc_gait_set_velocity() replaces the whole profile, past included.
 * To stop, prefer ismpc_gait_set_paused(): a zero command that takes effect a few ticks before a
 * lift-off makes the step about to start the last one (in place, with the longer rule-(1)
 * duration), and from a walking speed that can leave the QP infeasible; the pause keeps the
 * command until the step in progress has landed.
 * @param seg [count] segments, 1 <= count <= ISMPC_SCENARIO_MAX_VEL, start times increasing; copied
 * @return ISMPC_ERR_ARG for NULL, count out of range or start times not increasing;
 *         ISMPC_ERR_NUMERIC for NaN/inf
 */
ISMPC_EXPORT ismpc_status ismpc_gait_update_velocity(ismpc_gait_t *g, const ismpc_velocity_segment_t *seg,
                                                     int count);

/**
 * The earliest time from @p t (s) at which a zero command can take effect without touching the
 * step in progress: the start of the step after it (half a tick early), or @p t itself when
 * standing. ismpc_gait_set_paused() stops from there; a step-in-place request should start its
 * zero command there too.
 */
ISMPC_EXPORT double ismpc_gait_step_boundary(const ismpc_gait_t *g, double t);

/**
 * Pause (1) or resume (0). While paused the command is taken as zero: the robot stops as for a
 * zero command (last step beside the support foot, then standing) and the template robot waits;
 * on resume the velocity profile applies again from the current time, through a new start.
 */
ISMPC_EXPORT ismpc_status ismpc_gait_set_paused(ismpc_gait_t *g, int paused);

/**
 * Step in place (1) or not (0, the default). While set, a zero command does not stop the robot:
 * it keeps stepping where it stands (the generator's in-place steps), and a standing robot starts.
 * A pause still stops it.
 */
ISMPC_EXPORT ismpc_status ismpc_gait_set_step_in_place(ismpc_gait_t *g, int on);

/**
 * One tick at t_k = tick * delta from the (measured) state @p s; ticks must advance by one.
 * @param accel  m/s^2, extra CoM acceleration over the interval for the integration (NULL: none)
 * @param[out] next  state at t_{k+1} after applying the first input (the CoM reference)
 * @param[out] com_acc  m/s^2, CoM acceleration at t_{k+1} (may be NULL)
 * @return ISMPC_OK when the tick ran (the QP verdict is in out->mpc.qp.status; next is unchanged
 *         unless it is solved); other codes from the footstep generator or the MPC.
 */
ISMPC_EXPORT ismpc_status ismpc_gait_tick(ismpc_gait_t *g, long tick, const ismpc_mpc_state_t *s,
                                          const double accel[2], ismpc_mpc_state_t *next,
                                          double com_acc[2], ismpc_gait_output_t *out);

/** @return the plan of the last tick, with the adapted footstep positions. */
ISMPC_EXPORT const ismpc_footplan_t *ismpc_gait_plan(const ismpc_gait_t *g);

/** Template robot pose (2) at the last tick: x m, y m, theta rad (unwrapped). */
ISMPC_EXPORT void ismpc_gait_template(const ismpc_gait_t *g, double pose[3]);

/** Time the QP solves with @p clock (the result's mpc.qp_us; NULL: no timing). */
ISMPC_EXPORT void ismpc_gait_set_clock(ismpc_gait_t *g, ismpc_clock_us_fn clock, void *ctx);

/** Deadline of the next ticks' QP solves, us on the clock of ismpc_gait_set_clock() (+INFINITY:
 *  none); see ismpc_mpc_set_deadline(). A tick that runs out of time answers with the last plan
 *  shifted on (out->mpc.deadline). NULL @p g is ignored. */
ISMPC_EXPORT void ismpc_gait_set_deadline(ismpc_gait_t *g, double deadline_us);

/** @return the MPC workspace (QP dumps, feasibility analysis). */
ISMPC_EXPORT const ismpc_mpc_t *ismpc_gait_mpc(const ismpc_gait_t *g);

/**
 * Footsteps down so far, in touchdown order, starting with the two initial feet.
 * @param[out] steps  pointer to the log (at most ISMPC_GAIT_LOG entries)
 * @return the number of entries in the log
 */
ISMPC_EXPORT int ismpc_gait_landed(const ismpc_gait_t *g, const ismpc_footstep_t **steps);

#ifdef __cplusplus
}
#endif

#endif
