/**
 * @file ismpcd_plan.h
 * @brief Filling ismpc_plan_t from one tick of the gait generator.
 */
#ifndef ISMPCD_PLAN_H
#define ISMPCD_PLAN_H

#include <stdint.h>

#include "ismpc.h"
#include "ismpc_plan_t.h"

/** The swing-foot reference last published (for t_{tick}), so that a landing footstep the MPC
    moves during the swing is reached smoothly from where the reference is (ismpcd_fill_plan()). */
typedef struct {
    int active;       /**< a swing reference was published for @p tick */
    int foot;         /**< ismpc_foot_t of the swinging foot */
    long t_lift_tick; /**< identifies the swing (its lift-off tick) */
    long tick;        /**< gait tick the reference below is for */
    double pos[3], vel[3], acc[3]; /**< x, y, yaw (unwrapped) */
} ismpcd_swing_filter_t;

/** What one tick produced, as ismpcd_fill_plan() needs it. */
typedef struct {
    const ismpc_params_t *p;
    const ismpc_gait_t *gait;
    const ismpc_gait_output_t *out;
    const ismpc_mpc_state_t *next; /**< the state at t_{k+1} (the CoM reference) */
    const double *com_acc;         /**< [2] m/s^2 at t_{k+1} */
    long tick;                     /**< the gait tick k just run */
    double t0;                     /**< s, robot time of gait tick 0 */
    int solved;                    /**< 1 if the QP was solved (references updated) */
    ismpcd_swing_filter_t *swing;  /**< smooth retargeting state (NULL: the swing as planned) */
} ismpcd_tick_t;

/**
 * Fill the reference part of @p plan (CoM, ZMP, feet, footsteps, QP verdict); the caller sets
 * utime, seq, state_seq, state_utime, cmd_seq and the timing fields. When the QP was not solved
 * the CoM and ZMP fields are left as they were (the previous plan's references are held).
 */
void ismpcd_fill_plan(const ismpcd_tick_t *t, ismpc_plan_t *plan);

/**
 * @return 1 if every reference of @p plan is finite (CoM, ZMP, feet, torso, the first num_steps
 *         footsteps, pullback_dcm and the times; feasibility_margin may be NaN, "not computed")
 *         and num_steps is within 0..16; 0 otherwise: such a plan is never published.
 */
int ismpcd_plan_finite(const ismpc_plan_t *plan);

#endif
