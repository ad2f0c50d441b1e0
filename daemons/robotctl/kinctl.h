/**
 * @file kinctl.h
 * @brief The kinematic controller: damped least-squares inverse kinematics that turns the gait
 *        generator's references (CoM, both soles, torso orientation) into joint position
 *        targets, one control period at a time. C API over C++17 and Eigen.
 *
 * It keeps its own configuration of the robot (floating base pose and joint values, the
 * "commanded" robot) and moves it once per control tick (kinctl_step()) so that, at t_{k+1}:
 *
 *   - the CoM is at the reference CoM (position, 3 rows),
 *   - each sole frame is at its reference position with the reference yaw and flat (roll and
 *     pitch 0) (6 rows per foot; the support foot's rows weigh more),
 *   - the torso frame is upright with the reference yaw (3 rows),
 *
 * by damped least squares on the stacked task Jacobian over (base, independent joints):
 * dv = W^-1 J^T (J W^-1 J^T + lambda^2 I)^-1 (e), with a small pull towards the nominal posture in
 * the null space, joint limits and velocity limits respected (clamped, and joints near a limit
 * made stiffer in W). Mimic joints (NAO's RHipYawPitch, which shares LHipYawPitch's motor) are
 * not variables: they follow the joint they mimic, inside the Jacobian and in every output.
 *
 * In detail (kinctl.cpp): lambda^2 = damping^2 + |e_w|^2 / 2 with e_w the weighted error (more
 * damping far from the targets: bounded steps near singularities such as straight knees and for
 * targets out of reach); a joint that a step takes past a position limit is fixed there and the
 * others solved again; the step is then scaled as a whole into the velocity limits; it is kept
 * only if it lowers the weighted error (halved up to 5 times), so an unreachable target ends in
 * the nearest compromise, without chattering.
 *
 * A real-robot bridge uses it the same way simd does: kinctl_stand() once at start, then every
 * control tick kinctl_step() on the plan, and the joint targets to the robot's position servos.
 *
 * No call allocates after kinctl_create(); none prints or exits.
 */
#ifndef KINCTL_H
#define KINCTL_H

#include <stddef.h>

#include "kin_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Controller settings. kinctl_default_config() fills everything but the model and names
    (defaults: period 0.01, damping 1e-3, w_com 10, w_support_foot 1000, w_swing_foot 10,
    w_torso 1, posture_gain 1, limit_margin 0.02, max_iterations 4, tolerance 1e-5). */
typedef struct {
    const kin_model_t *model;   /**< loaded model; must outlive the controller */
    const char *lsole_frame;    /**< left sole frame name (e.g. "l_sole"): sole centre, on the
                                     sole plane, x forward */
    const char *rsole_frame;    /**< right sole frame name */
    const char *torso_frame;    /**< torso frame name (e.g. "torso") */
    double period;              /**< s, control period, > 0 */
    double posture[KIN_MAX_JOINTS]; /**< rad, nominal posture (kin_posture_load()) */

    double damping;             /**< lambda of the damped least squares, >= 0 */
    double w_com;               /**< task weights, > 0 */
    double w_support_foot;
    double w_swing_foot;
    double w_torso;
    double posture_gain;        /**< 1/s, null-space pull towards the posture, >= 0 */
    double limit_margin;        /**< rad, joints are kept this far inside their limits */
    int max_iterations;         /**< Newton iterations per tick, >= 1 */
    double tolerance;           /**< m (and rad), stop iterating below this task error */
} kinctl_config_t;

/** The references for t_{k+1} (plan_t's fields). Index 0 = left foot, 1 = right foot.
    The solve is on positions only: the velocities are checked (finite) but not used. */
typedef struct {
    double com[3];            /**< m */
    double com_vel[3];        /**< m/s */
    double foot_pos[2][3];    /**< m, sole frame origin */
    double foot_vel[2][3];    /**< m/s */
    double foot_yaw[2];       /**< rad */
    double foot_yaw_rate[2];  /**< rad/s */
    double torso_yaw;         /**< rad */
    int support;              /**< KINCTL_SUPPORT_* */
} kinctl_ref_t;

enum { KINCTL_SUPPORT_DOUBLE = 0, KINCTL_SUPPORT_LEFT = 1, KINCTL_SUPPORT_RIGHT = 2 };

/** What one solve achieved. */
typedef struct {
    int iterations;
    double com_error;         /**< m, |CoM - reference| after the solve */
    double foot_error[2];     /**< m, sole position error after the solve */
    double foot_rot_error[2]; /**< rad */
    double torso_rot_error;   /**< rad */
    int limited_joints;       /**< independent joints ending the solve at a position limit
                                   (margin included) or, in kinctl_step(), at this period's
                                   velocity limit */
} kinctl_report_t;

typedef struct kinctl kinctl_t;

/** Defaults for everything but model, frame names and posture (posture: zeros). */
void kinctl_default_config(kinctl_config_t *cfg);

/**
 * Create a controller (all work memory allocated here).
 * @param[out] err  names the setting or frame at fault
 * @return KIN_ERR_ARG for bad settings or unknown frame names, KIN_ERR_MEMORY.
 */
kin_status kinctl_create(const kinctl_config_t *cfg, kinctl_t **kc, char *err, size_t errlen);

void kinctl_destroy(kinctl_t *kc);

/**
 * Put the robot standing: from the nominal posture, solve (as many iterations as it takes, up to
 * a bound) for both soles flat at (@p foot_pos [2][3], @p foot_yaw [2]) and the CoM at @p com
 * [3], torso upright with yaw @p torso_yaw; this becomes the controller's configuration.
 * Velocity limits do not apply; position limits (with the margin) do.
 * @param[out] rep  what was achieved (may be NULL), filled on failure too
 * @return KIN_ERR_ARG when it cannot get within 1 mm (CoM and both soles; soles also within
 *         1e-3 rad of flat at their yaw; the torso is only reported): unreachable stance, or
 *         NaN/inf arguments. On failure the configuration is unchanged.
 */
kin_status kinctl_stand(kinctl_t *kc, const double foot_pos[2][3], const double foot_yaw[2],
                        const double com[3], double torso_yaw, kinctl_report_t *rep);

/**
 * One control period: move the configuration to meet @p ref.
 * @param[out] q_des   [num_joints] rad, joint targets at t_{k+1} (mimic joints included)
 * @param[out] qd_des  [num_joints] rad/s, joint velocities over the period (may be NULL)
 * Iterates until every error is below the tolerance, max_iterations, or no step lowers the
 * error (a target out of reach); at least once, so the posture pull acts every tick.
 * @param[out] rep     (may be NULL)
 * @return KIN_ERR_ARG for NaN/inf in @p ref or a support out of range (nothing changes).
 */
kin_status kinctl_step(kinctl_t *kc, const kinctl_ref_t *ref, double *q_des, double *qd_des,
                       kinctl_report_t *rep);

/** The controller's configuration: base pose and @p q [num_joints]. */
void kinctl_get_config(const kinctl_t *kc, kin_pose_t *base, double *q);

/** Set it (e.g. from a measured state after a reset). Mimic joints are set from their masters;
    joints outside their limits are brought back inside at their velocity limit by the next
    kinctl_step().
    @return KIN_ERR_ARG for NULL, NaN/inf, or a base.R that is not a rotation (to 1e-6). */
kin_status kinctl_set_config(kinctl_t *kc, const kin_pose_t *base, const double *q);

#ifdef __cplusplus
}
#endif

#endif
