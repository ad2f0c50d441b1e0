/**
 * @file ismpcd_plan.h
 * @brief Filling ismpc_plan_t from one tick of the gait generator.
 */
#ifndef ISMPCD_PLAN_H
#define ISMPCD_PLAN_H

#include <stdint.h>

#include "ismpc.h"
#include "ismpc_plan_t.h"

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
} ismpcd_tick_t;

/**
 * Fill the reference part of @p plan (CoM, ZMP, feet, footsteps, QP verdict); the caller sets
 * utime, seq, state_seq, state_utime, cmd_seq and the timing fields. When the QP was not solved
 * the CoM and ZMP fields are left as they were (the previous plan's references are held).
 */
void ismpcd_fill_plan(const ismpcd_tick_t *t, ismpc_plan_t *plan);

#endif
