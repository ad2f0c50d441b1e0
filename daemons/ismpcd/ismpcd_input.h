/**
 * @file ismpcd_input.h
 * @brief ismpcd's checks of what arrives over LCM: gait commands (reject, clamp) and robot states
 *        (time order, jumps). Pure functions of the messages, so that they are tested without LCM.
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

/** What ismpcd remembers of the last accepted state. */
typedef struct {
    int have;           /**< a state was accepted before */
    int64_t utime;      /**< us, its time */
    int64_t seq;
    double com[2];      /**< m */
} ismpcd_state_track_t;

/** A state whose CoM moves more than this from the last one is reported as a jump (m). */
#define ISMPCD_COM_JUMP 0.05

/**
 * Check a received state against the last accepted one and update @p tr when it is accepted.
 * @param period_us  the control period
 * @return FAULT_NONE; FAULT_STATE_JUMP (accepted and reported: time advanced by more than 1.5
 *         periods or the CoM moved more than ISMPCD_COM_JUMP); FAULT_STATE_BACKWARDS (time not
 *         after the last state's: dropped); FAULT_STATE_NONFINITE (NaN/inf in the CoM, the ZMP or
 *         the feet: dropped).
 */
int ismpcd_check_state(ismpcd_state_track_t *tr, const ismpc_robot_state_t *m, int64_t period_us);

/** Yaw (rad) of a w, x, y, z quaternion. */
double ismpcd_quat_yaw(const double q[4]);

#endif
