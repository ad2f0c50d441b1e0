/**
 * @file recording.h
 * @brief What ismpc-render draws from: a walk's robot states and plans, in time order, read from
 * an LCM log, from ismpc-plan's CSV files (an offline LIP run), or from a running simulation.
 *
 * All three give the same records, so a picture does not depend on where the walk came from:
 * rendering a running simulation and rendering its recorded log give the same picture.
 * Every reader returns 0, or -1 with a message in @p err that names the file, line, column or
 * channel at fault.
 */
#ifndef RENDER_RECORDING_H
#define RENDER_RECORDING_H

#include <signal.h>
#include <stddef.h>

#include "ismpc_plan_t.h"
#include "ismpc_robot_state_t.h"
#include "kin_model.h"

#define RECORDING_MAX_STEPS 16     /**< footsteps in one plan record (plan_t's step arrays) */
#define RECORDING_CHANNEL_LEN 64   /**< LCM_MAX_CHANNEL_NAME_LENGTH 63 + NUL */
#define RECORDING_MAX_SEEN 8       /**< channels listed when the needed ones are missing */
#define RECORDING_TIME_SLACK 1e-3  /**< s, a time this close outside the states takes their end */

/** What a picture needs of a robot state. */
typedef struct {
    double t;                       /**< robot time, s */
    double torso_pos[3];            /**< m, world */
    double torso_quat[4];           /**< w, x, y, z */
    double com[3], zmp[3];          /**< m, world */
    int num_joints;                 /**< 0: no joint states (a LIP plant, an offline run) */
    double q[KIN_MAX_JOINTS];       /**< rad, the model's joint order */
} rec_state_t;

/** What a picture needs of a plan: its footsteps, the support foot's first. */
typedef struct {
    double t;                       /**< s */
    int n_steps;
    int foot[RECORDING_MAX_STEPS];  /**< ismpc_plan_t's FOOT_LEFT / FOOT_RIGHT */
    double x[RECORDING_MAX_STEPS], y[RECORDING_MAX_STEPS], theta[RECORDING_MAX_STEPS];
} rec_plan_t;

/** A walk. Zero it before the first reader; recording_free() releases it. */
typedef struct {
    rec_state_t *states;
    size_t n_states, cap_states;
    rec_plan_t *plans;
    size_t n_plans, cap_plans;
    /* where it came from, for the messages */
    long events;                    /**< LCM messages seen on any channel */
    long undecodable;               /**< messages on our channels that did not decode */
    char seen[RECORDING_MAX_SEEN][RECORDING_CHANNEL_LEN];
    int n_seen;
    int backwards;                  /**< 1: robot times went backwards (a simulator reset) */
} recording_t;

/** The channels and checks a reader of LCM messages uses. */
typedef struct {
    const char *prefix;             /**< e.g. "ISMPC_": <prefix>STATE and <prefix>PLAN */
    int need_plan;                  /**< 0: a walk without plans is complete */
} recording_channels_t;

/** Append a decoded state / plan. @return 0, -1 out of memory. */
int recording_add_state(recording_t *r, const ismpc_robot_state_t *s);
int recording_add_plan(recording_t *r, const ismpc_plan_t *p);

/** Note one LCM message (on @p channel, @p len bytes) and keep it if it is a state or a plan
 * of @p ch. @return 0, -1 out of memory. */
int recording_add_message(recording_t *r, const recording_channels_t *ch, const char *channel,
                          const void *data, int len);

/** Every event of the LCM log @p path. */
int recording_read_log(recording_t *r, const recording_channels_t *ch, const char *path,
                       char *err, size_t errlen);

/**
 * ismpc-plan's per-tick CSV @p traj_path (columns t, com_x, com_y, zmp_x, zmp_y and com_z, or
 * @p com_height when the file has no com_z; others ignored) and its footsteps CSV @p steps_path
 * (index, foot L/R, x, y, theta, t_land): a state per row (no joints, the ZMP on the ground) and,
 * per footstep, a plan at its landing time whose support foot it is, followed by the footsteps
 * after it (so that a picture at t shows the steps landed by t, and the later ones as planned).
 * @p com_height: m, used only without a com_z column; NAN to require the column.
 */
int recording_read_csv(recording_t *r, const char *traj_path, const char *steps_path,
                       double com_height, char *err, size_t errlen);

/** How a running simulation is listened to (recording_listen()). */
typedef struct {
    const char *lcm_url;            /**< NULL: LCM's default (LCM_DEFAULT_URL) */
    double until;                   /**< s robot time: stop at the first state at or after it;
                                         NAN: listen until idle or stopped */
    double idle;                    /**< s wall: stop when no state came for this long, once
                                         states have come */
    double wait;                    /**< s wall: give up when no state came within this */
    const volatile sig_atomic_t *stop; /**< set (by a signal handler): stop listening; or NULL */
    void (*subscribed)(void *user); /**< called once the subscription is in place; or NULL */
    void *user;
} recording_listen_t;

/** States and plans as a running simulation publishes them, until @p how says stop. */
int recording_listen(recording_t *r, const recording_channels_t *ch,
                     const recording_listen_t *how, char *err, size_t errlen);

/**
 * Check that the walk has what the pictures need (states; plans unless !ch->need_plan) and sort
 * it by time. @p source names it in the message (the log's path, the URL).
 */
int recording_finish(recording_t *r, const recording_channels_t *ch, const char *source,
                     char *err, size_t errlen);

/** The state nearest @p t; -1 if t is outside the states by more than RECORDING_TIME_SLACK. */
long recording_state_at(const recording_t *r, double t);

void recording_free(recording_t *r);

#endif
