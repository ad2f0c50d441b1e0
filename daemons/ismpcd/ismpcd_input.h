/**
 * @file ismpcd_input.h
 * @brief ismpcd's checks of what arrives over LCM: gait commands (reject, clamp) and robot states
 *        (finite, plausible, time order, jumps, epochs). Pure functions of the messages, so that
 *        they are tested without LCM.
 */
#ifndef ISMPCD_INPUT_H
#define ISMPCD_INPUT_H

#include <stdint.h>

#include "ismpc.h"
#include "ismpc_gait_command_t.h"
#include "ismpc_robot_state_t.h"

/** Command limits of a robot: |vx| <= vx_max and so on; beyond them a command is clamped. */
typedef struct {
    double vx_max;    /**< m/s */
    double vy_max;    /**< m/s */
    double omega_max; /**< rad/s */
} ismpcd_limits_t;

/** Limits for the preset @p robot ("nao", "hrp4"). @return 0, or -1 for an unknown robot. */
int ismpcd_limits_for(const char *robot, ismpcd_limits_t *out);

/** Most segments of an accepted command: the current one plus the message's preview. */
#define ISMPCD_MAX_SEGMENTS 9

/** A command as accepted: velocity segments with start times relative to its receipt. */
typedef struct {
    int mode;                                          /**< ISMPC_GAIT_COMMAND_T_MODE_* */
    int64_t seq;                                       /**< the message's seq */
    int n_seg;                                         /**< 1..ISMPCD_MAX_SEGMENTS */
    ismpc_velocity_segment_t seg[ISMPCD_MAX_SEGMENTS]; /**< seg[0].t = 0; s after receipt */
} ismpcd_command_t;

/**
 * Check a received command.
 * @param[out] out  the command to apply (valid when the result is FAULT_NONE or FAULT_CMD_CLAMPED)
 * @return ISMPC_STATUS_T_FAULT_NONE; FAULT_CMD_CLAMPED (accepted, velocities clamped to @p lim);
 *         FAULT_CMD_NONFINITE or FAULT_CMD_BAD_MODE (unknown mode, segment count out of 0..8,
 *         preview start times not increasing or not > 0): rejected, @p out untouched.
 */
int ismpcd_check_command(const ismpc_gait_command_t *m, const ismpcd_limits_t *lim,
                         ismpcd_command_t *out);

/**
 * Plausibility bounds of a robot's state: beyond them a state is dropped and counted
 * (FAULT_STATE_IMPLAUSIBLE). They are wide (a state near them is a robot that has long fallen):
 * they keep numbers that no robot can report (a CoM at 1e308 m, a ZMP 1e300 m away, a count of
 * -1 joints) out of the generator, whose arithmetic they would overflow.
 */
typedef struct {
    double position_max;   /**< m, |x|, |y|, |z| of every position in the world frame */
    double reach;          /**< m, largest horizontal distance of a foot, the ZMP or the torso
                                from the CoM, and |CoM z - foot z| */
    double com_speed_max;  /**< m/s, |vx|, |vy|, |vz| of the CoM */
    double force_max;      /**< N, |component| of a sole's contact force */
    double joint_pos_max;  /**< rad (or m), |q| */
    double joint_vel_max;  /**< rad/s (or m/s), |qd| */
    double quat_norm_tol;  /**< a quaternion's norm within 1 +- this */
    int64_t time_step_max_us; /**< us, a state further than this after the last accepted one is
                                   implausible (it does not move the daemon's clock) */
    int epoch_states;      /**< consecutive states out of time order, consistent among themselves,
                                that start a new epoch (a robot or simulator restarted) */
} ismpcd_bounds_t;

/**
 * Bounds of the robot whose parameters are @p p, derived from its CoM height h_c, mass, gravity
 * and control period (see ismpcd_input.c for the figures).
 */
void ismpcd_bounds_for(const ismpc_params_t *p, ismpcd_bounds_t *out);

/**
 * Check the fields of a state against @p b, without looking at its time.
 * @return FAULT_NONE, FAULT_STATE_NONFINITE (NaN/inf in any field it uses: CoM, ZMP, feet, contact
 *         forces, torso, the first num_joints joint positions and velocities) or
 *         FAULT_STATE_IMPLAUSIBLE (num_joints outside 0..40, a support code outside SUPPORT_*,
 *         contact flags that disagree with the support, a value beyond @p b, negative utime).
 */
int ismpcd_check_state_fields(const ismpc_robot_state_t *m, const ismpcd_bounds_t *b);

/** What ismpcd remembers of the last accepted state. */
typedef struct {
    int have;           /**< a state was accepted before */
    int64_t utime;      /**< us, its time */
    int64_t seq;
    double com[2];      /**< m */
    int new_epoch;      /**< set by ismpcd_check_state() when the state it accepted starts a new
                             epoch (the caller restarts the generator from it) */
    int n_out;          /**< consecutive states dropped for their time (candidates of a new epoch) */
    int64_t out_utime;  /**< us, time of the last of them */
} ismpcd_state_track_t;

/** A state whose CoM moves more than this from the last one is reported as a jump (m). */
#define ISMPCD_COM_JUMP 0.05

/**
 * Check a received state (ismpcd_check_state_fields(), then its time against the last accepted
 * one) and update @p tr when it is accepted.
 *
 * Epochs: a state with seq 0 (a robot or simulator that starts or resets numbers its first state
 * 0) that is not a repetition of the last accepted state starts a new epoch, whatever its time.
 * So do b->epoch_states consecutive states that were each dropped for their time (backwards, or
 * more than b->time_step_max_us ahead) when each is at or after the previous one and within
 * time_step_max_us of it: the last of them is accepted. tr->new_epoch says so.
 *
 * @param period_us  the control period
 * @return FAULT_NONE; FAULT_STATE_JUMP (accepted and reported: time advanced by more than 1.5
 *         periods or the CoM moved more than ISMPCD_COM_JUMP, or a new epoch);
 *         FAULT_STATE_BACKWARDS (time not after the last state's: dropped);
 *         FAULT_STATE_IMPLAUSIBLE (a field beyond @p b, or a time more than b->time_step_max_us
 *         ahead: dropped, the clock does not move); FAULT_STATE_NONFINITE (dropped).
 */
int ismpcd_check_state(ismpcd_state_track_t *tr, const ismpc_robot_state_t *m,
                       const ismpcd_bounds_t *b, int64_t period_us);

/** Yaw (rad) of a w, x, y, z quaternion. */
double ismpcd_quat_yaw(const double q[4]);

#endif
