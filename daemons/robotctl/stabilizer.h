/**
 * @file stabilizer.h
 * @brief The robot-side stabilizer of a position-controlled biped: what turns the gait
 *        generator's plan and the robot's measurements into the kinematic controller's references
 *        (kinctl_ref_t), one control tick at a time. One stabilization path for every robot; the
 *        gains come from the robot's configuration (models/<robot>/stabilizer.conf). C API, no
 *        allocation, nothing printed. simd's ODE plant uses it; a real-robot bridge calls the same
 *        functions with its own measurements (CoM estimate, the soles' force sensors).
 *
 * Per tick, from the plan answering the state of t_k and the measurements of t_k:
 *
 * 1. DCM feedback (dcm_feedback.h; off when its gain is 0): the measured DCM's error against the
 *    previous plan's DCM reference for t_k asks for a ZMP shift, realised as an offset of the CoM
 *    reference along the LIP; it returns to zero while the plan stands.
 * 2. CoM tracking integrator (off when its gain is 0): the CoM reference carries the integral of
 *    the measured error of c + K v / omega against the previous reference for t_k (bounded per
 *    axis): kinctl solves on its own model, whose CoM leads the real one (servo lag, contact
 *    compliance), and the closed-loop MPC re-anchors on the measured CoM every tick.
 * 3. Foot force difference control (foot_force.h; off when its time constant is 0): in double
 *    support the sole about to lift is raised while it carries more than the plan's ZMP gives it.
 */
#ifndef STABILIZER_H
#define STABILIZER_H

#include "dcm_feedback.h"
#include "foot_force.h"
#include "kinctl.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Settings (stabilizer_check() says which is wrong). */
typedef struct {
    double period;             /**< s, control period, > 0 */
    double omega;              /**< 1/s, sqrt(g / h_c) of the plan's LIP, > 0 */
    double com_int_gain;       /**< CoM integrator gain per period, in [0, 1] (0: off) */
    double com_int_dcm;        /**< K in [0, 1]: the integrator acts on c + K v / omega */
    double com_int_max;        /**< m, bound of the integral per axis, > 0 */
    dcm_feedback_config_t dcm; /**< DCM feedback; dcm.gain 0: off */
    foot_force_config_t force; /**< foot force difference control; force.time_constant 0: off */
} stabilizer_config_t;

/** The state: stabilizer_reset() it before the first tick. */
typedef struct {
    double com_int[2];         /**< m, the CoM integral */
    double com_ref_prev[2];    /**< m, the previous tick's CoM reference (for t_k) */
    double com_vel_prev[2];    /**< m/s */
    int com_int_valid;
    dcm_feedback_t dcm;
    double dcm_ref_prev[2];    /**< m, the previous plan's DCM reference for t_k */
    int dcm_ref_valid;
    foot_force_t force;
} stabilizer_t;

/** What the plan asks for this tick. */
typedef struct {
    double com[3], com_vel[3]; /**< m, m/s: the plan's CoM reference for t_{k+1} */
    double zmp[2];             /**< m, the plan's ZMP */
    int standing;              /**< the plan stands (no step to come) */
    int next_foot;             /**< 0 left, 1 right: the foot of the next footstep (the one that
                                    lifts next); -1 none */
} stabilizer_plan_t;

/** What the robot measured at t_k. */
typedef struct {
    double com[3], com_vel[3]; /**< m, m/s: CoM estimate */
    int contact[2];            /**< each sole touches the ground */
    double force_z[2];         /**< N, each sole's normal force over the last period */
} stabilizer_measured_t;

/** 0 if every setting is valid, else a negative number naming the first bad one (-1 period,
    -2 omega, -3 com_int_gain, -4 com_int_dcm, -5 com_int_max, -6 the DCM feedback's,
    -7 the foot force control's). */
int stabilizer_check(const stabilizer_config_t *cfg);

/** Back to the start: no integral, no offsets, both soles at their references. */
void stabilizer_reset(stabilizer_t *st);

/**
 * One tick: @p ref holds kinctl's references from the plan (CoM, feet, support); the
 * stabilizer adds its CoM offset (position and velocity) and the soles' height offsets.
 */
void stabilizer_update(stabilizer_t *st, const stabilizer_config_t *cfg, const stabilizer_plan_t *plan,
                       const stabilizer_measured_t *meas, kinctl_ref_t *ref);

#ifdef __cplusplus
}
#endif

#endif
