/**
 * @file ismpc_swing.h
 * @brief Swing-foot reference for one step, and the swinging foot of a footstep plan (Sec. II,
 *        VI-B: the swing trajectory is generated from the footstep sequence; only the first
 *        footstep is needed each tick).
 *
 * One step goes from the lift-off pose (x0, y0, 0, yaw0) at t_lift to the touch-down pose
 * (x1, y1, 0, yaw1) at t_land. With T = t_land - t_lift and tau = (t - t_lift) / T in [0, 1]:
 * - horizontal position and yaw follow the quintic time scaling
 *   s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, whose first and second derivatives vanish at both
 *   ends: the foot lifts off and lands with zero velocity and acceleration;
 *   p = p0 + s(tau) (p1 - p0), yaw = yaw0 + s(tau) * ismpc_angle_diff(yaw1, yaw0) (the short way);
 * - height is the degree-6 polynomial z(tau) = 64 h tau^3 (1 - tau)^3 (h = apex height):
 *   z(0) = z(1) = 0, z(1/2) = h, z >= 0 on [0, 1] with its only maximum at 1/2, and zero vertical
 *   velocity and acceleration at both ends (z' has a double root there). It is symmetric, so the
 *   apex is at mid-swing, and it has the lowest degree with all of these properties.
 * - before t_lift the foot rests at the start pose, after t_land at the end pose (zero velocity
 *   and acceleration); position, velocity and acceleration are continuous at both ends.
 *
 * The yaw output is always wrapped to (-pi, pi], so it jumps by 2 pi where the swing crosses pi
 * (e.g. 3.0 -> -3.0 rad passes through pi, not through 0); the yaw rate is continuous.
 *
 * Plan convention (ismpc_timeline.h): during single support on footstep j the swing foot goes from
 * footstep j-1's pose to footstep j+1's pose (the same side, since feet alternate), lifting off at
 * step[j].ss_tick and landing at step[j+1].land_tick. In the initial double support, in the double
 * support after a touchdown and when standing after the last touchdown, no foot swings. The
 * reference point of a foot is the footstep position of the plan (the centre of its ZMP region).
 */
#ifndef ISMPC_SWING_H
#define ISMPC_SWING_H

#include "ismpc_export.h"
#include "ismpc_status.h"
#include "ismpc_timeline.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Default apex height of the swing foot above the ground (m), reached at mid-swing. */
#define ISMPC_SWING_DEFAULT_APEX_HEIGHT 0.04

/** Swing settings; start from ismpc_swing_settings_default(). */
typedef struct {
    double apex_height; /**< m, height of the foot at mid-swing; finite, > 0 */
} ismpc_swing_settings_t;

/** A foot pose on the ground (z = 0). */
typedef struct {
    double x, y; /**< m, world frame */
    double yaw;  /**< rad, orientation about the vertical axis (any value; differences wrap) */
} ismpc_swing_pose_t;

/** One swing: where and when the foot lifts off and lands. */
typedef struct {
    ismpc_swing_pose_t lift; /**< pose at lift-off */
    ismpc_swing_pose_t land; /**< pose at touch-down */
    double t_lift;           /**< s, lift-off time */
    double t_land;           /**< s, touch-down time; > t_lift */
} ismpc_swing_step_t;

/** Swing-foot reference at one instant. */
typedef struct {
    double pos[3];   /**< m, foot position (x, y, z), world frame, z above the ground */
    double vel[3];   /**< m/s, its time derivative */
    double acc[3];   /**< m/s^2, its second time derivative */
    double yaw;      /**< rad, foot orientation, wrapped to (-pi, pi] */
    double yaw_rate; /**< rad/s */
    double yaw_acc;  /**< rad/s^2 */
    double progress; /**< tau in [0, 1]: 0 up to lift-off, 1 from touch-down on */
} ismpc_swing_ref_t;

/** Which foot swings at a tick of a footstep plan, and its reference. */
typedef struct {
    int phase;                      /**< ismpc_phase_t at the tick */
    int swing_foot;                 /**< ismpc_foot_t of the swinging foot; 0 when no foot swings */
    int swing_from, swing_to;       /**< footstep indices of lift-off and touch-down; -1 when none */
    int stance;                     /**< footstep index of the stance foot; -1 when none swings */
    int stance_foot;                /**< ismpc_foot_t of the stance foot; 0 when none swings */
    ismpc_swing_pose_t stance_pose; /**< pose of the stance foot (zero when none swings) */
    ismpc_swing_step_t step;        /**< the swing, times in s (zero when none swings) */
    ismpc_swing_ref_t swing;        /**< swing reference at the tick (zero when none swings) */
} ismpc_swing_plan_ref_t;

/** @return the default settings: apex height ISMPC_SWING_DEFAULT_APEX_HEIGHT (0.04 m). */
ISMPC_EXPORT ismpc_swing_settings_t ismpc_swing_settings_default(void);

/**
 * Swing-foot reference of @p step at time @p t (s; any finite value: before t_lift the foot rests
 * at the start pose, after t_land at the end pose).
 * @param settings  NULL means ismpc_swing_settings_default()
 * @param step      lift-off and touch-down poses (m, rad) and times (s)
 * @param t         s, evaluation time
 * @param[out] ref  the reference; untouched on error
 * @return ISMPC_ERR_ARG for NULL @p step or @p ref, NaN/inf in @p step or @p t, or
 *         t_land <= t_lift; ISMPC_ERR_PARAM for an apex height that is not finite and > 0.
 */
ISMPC_EXPORT ismpc_status ismpc_swing_eval(const ismpc_swing_settings_t *settings,
                                           const ismpc_swing_step_t *step, double t,
                                           ismpc_swing_ref_t *ref);

/**
 * The swinging foot of @p plan at @p tick (ticks before 0 are treated as 0) and its reference
 * (see the file comment for the convention). When no foot swings, @p out has swing_foot = 0,
 * indices -1 and zero poses, step and reference, and the call still returns ISMPC_OK.
 * @param plan      footstep plan (ismpc_footplan_build())
 * @param tick      sampling tick; time is tick * delta
 * @param delta     s, sampling interval the plan was built with; finite, > 0
 * @param settings  NULL means ismpc_swing_settings_default()
 * @param[out] out  which foot swings and its reference; untouched on error
 * @return ISMPC_ERR_ARG for NULL @p plan or @p out, delta not finite and > 0, a plan count
 *         outside [2, ISMPC_MAX_FOOTSTEPS], or a swing whose touch-down is not after its lift-off
 *         or whose poses are not finite; ISMPC_ERR_PARAM for invalid settings.
 */
ISMPC_EXPORT ismpc_status ismpc_swing_from_plan(const ismpc_footplan_t *plan, long tick, double delta,
                                                const ismpc_swing_settings_t *settings,
                                                ismpc_swing_plan_ref_t *out);

#ifdef __cplusplus
}
#endif

#endif
