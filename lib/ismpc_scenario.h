/**
 * @file ismpc_scenario.h
 * @brief The scenario text format (`key = value`, `#` comments), parsed from a buffer.
 *
 * The library does no file I/O: callers read the file and pass its text and name. Rules:
 * `robot` must be the first key (it selects the preset every later key overrides); scalar keys
 * may appear once; `vel`, `footstep`, `push` and `pause` repeat; unknown keys, malformed values and
 * missing fields are errors that name the source, the line and the key.
 */
#ifndef ISMPC_SCENARIO_H
#define ISMPC_SCENARIO_H

#include <stddef.h>

#include "ismpc_export.h"
#include "ismpc_params.h"
#include "ismpc_status.h"
#include "ismpc_timeline.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Most velocity segments a scenario holds. */
#define ISMPC_SCENARIO_MAX_VEL 64
/** Most pushes a scenario holds. */
#define ISMPC_SCENARIO_MAX_PUSH 16

/** Piecewise-constant velocity reference from t on (`vel = t vx vy omega`). */
typedef struct {
    double t, vx, vy, omega; /**< s, m/s, m/s, rad/s */
} ismpc_velocity_segment_t;

/** Force on the CoM (`push = t fx fy dt`). */
typedef struct {
    double t, fx, fy, duration; /**< s, N, N, s */
} ismpc_push_t;

/** Most pause intervals a scenario holds. */
#define ISMPC_SCENARIO_MAX_PAUSE 16

/** The generator is paused from t_start to t_end (`pause = t_start t_end`). */
typedef struct {
    double t_start, t_end; /**< s */
} ismpc_pause_t;

/** A parsed scenario. */
typedef struct {
    ismpc_params_t params;  /**< preset + overrides, validated */
    double duration;        /**< s, > 0 */
    int n_footsteps;        /**< explicit footsteps (0 = velocity commands) */
    ismpc_footstep_input_t footsteps[ISMPC_MAX_FOOTSTEPS];
    int n_vel;
    ismpc_velocity_segment_t vel[ISMPC_SCENARIO_MAX_VEL];
    int has_com;            /**< 1 if `com` was given */
    double com[2];          /**< m, initial CoM (at rest) */
    int n_push;
    ismpc_push_t push[ISMPC_SCENARIO_MAX_PUSH];
    int n_pause;            /**< pause intervals (velocity commands only) */
    ismpc_pause_t pause[ISMPC_SCENARIO_MAX_PAUSE];
} ismpc_scenario_t;

/**
 * Parse @p text (NUL-terminated) into @p sc and validate it.
 * @param source  name used in messages (e.g. the file path)
 * @param[out] err "source:line: key 'k': what is wrong" (or "source: ..." for whole-file checks)
 * @return ISMPC_ERR_PARSE for syntax errors, ISMPC_ERR_PARAM for values out of range.
 */
ISMPC_EXPORT ismpc_status ismpc_scenario_parse(ismpc_scenario_t *sc, const char *text,
                                               const char *source, char *err, size_t errlen);

/**
 * Apply parameter overrides to @p p: `key = value` lines in the scenario syntax (`#` comments,
 * blank lines), every key a parameter of ismpc_params_set(). The result is validated. Used by the
 * daemons' `--config FILE`.
 * @param source  name used in messages (e.g. the file path)
 * @param[out] err "source:line: key 'k': what is wrong", or "source: ..." for the validation
 * @return ISMPC_ERR_PARSE for a malformed line, an unknown or scenario-only key (robot, vel, ...);
 *         ISMPC_ERR_PARAM when the resulting set is invalid. @p p is unchanged on error.
 */
ISMPC_EXPORT ismpc_status ismpc_scenario_parse_params(ismpc_params_t *p, const char *text,
                                                      const char *source, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
