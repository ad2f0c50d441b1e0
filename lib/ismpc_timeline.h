/**
 * @file ismpc_timeline.h
 * @brief A footstep sequence with timing, and the ZMP admissible region it defines at each tick.
 *
 * Timing convention (the paper leaves it open; this is the project's choice):
 * - a footstep's timestamp is its touchdown; double support follows it for T_ds, during which the
 *   region roto-translates from the previous foot to this one (moving constraint, Fig. 6); single
 *   support on this foot then lasts until the next footstep touches down. The step duration T_s of
 *   Sec. III (single-support start to single-support start) is the time between touchdowns.
 * - footsteps 0 and 1 are the initial feet, both down at tick 0; footstep 1 is the first support
 *   foot. The initial double support lasts T_init_ds; its region is the standing region of both
 *   feet (the paper's larger initial region, Fig. 8).
 * - when the last footstep touches down the robot stands: the region becomes the standing region
 *   of the last two feet from then on (unless end_standing is 0: a plan cut at a preview horizon,
 *   see ismpc_footplan_t).
 * - the standing region of two feet is the rectangle bounding both feet's ZMP regions, in the
 *   second foot's orientation, centred between them.
 * - all times are integers of sampling ticks; seconds are rounded to the nearest tick when a plan
 *   is built (ismpc_footplan_build()).
 * - feet alternate; the side of footstep 1 follows from its position in footstep 0's frame (left if
 *   it lies at positive y).
 */
#ifndef ISMPC_TIMELINE_H
#define ISMPC_TIMELINE_H

#include <stddef.h>

#include "ismpc_export.h"
#include "ismpc_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest footstep sequence a plan holds. */
#define ISMPC_MAX_FOOTSTEPS 256

/** Foot side. */
typedef enum { ISMPC_FOOT_LEFT = 1, ISMPC_FOOT_RIGHT = 2 } ismpc_foot_t;

/** Phase of the gait at a tick. */
typedef enum {
    ISMPC_PHASE_INITIAL_DS = 0, /**< both starting feet down, large region */
    ISMPC_PHASE_DS,             /**< double support after a touchdown (moving region) */
    ISMPC_PHASE_SS,             /**< single support */
    ISMPC_PHASE_FINAL_DS        /**< standing on the last two footsteps */
} ismpc_phase_t;

/** One footstep of a plan. */
typedef struct {
    double x, y;     /**< m, centre of the foot's ZMP region, world frame */
    double theta;    /**< rad, orientation */
    long land_tick;  /**< touchdown tick (0 for the initial feet) */
    long ss_tick;    /**< first tick of single support on this foot (footstep 1: end of the
                          initial double support; footstep 0: unused, 0) */
    int foot;        /**< ismpc_foot_t */
} ismpc_footstep_t;

/** Footstep sequence with timing, and the ZMP region size. */
typedef struct {
    int count;                                  /**< footsteps, >= 2 */
    ismpc_footstep_t step[ISMPC_MAX_FOOTSTEPS]; /**< in touchdown order */
    double d_zx, d_zy;                          /**< m, ZMP admissible region size */
    /** 1: footsteps 0 and 1 start together in the initial double support (the plans of
     *  ismpc_footplan_build()); 0: a plan taken in the middle of a walk, where footstep 1 touched
     *  down at its land_tick after footstep 0, like any later footstep. */
    int start_standing;
    /** 1: the robot stands after the last touchdown (the standing region); 0: the sequence is cut
     *  at a preview horizon, and single support on the last footstep continues after its double
     *  support. */
    int end_standing;
} ismpc_footplan_t;

/** A footstep given in seconds, as in the scenario format's `footstep = x y theta t`. */
typedef struct {
    double x, y, theta, t; /**< m, m, rad, s (touchdown time) */
} ismpc_footstep_input_t;

/**
 * Build a plan from explicit footsteps (the first two at t = 0 are the initial feet).
 * @param delta      s, sampling interval (times are rounded to it)
 * @param T_ds       s, double support after each touchdown
 * @param T_init_ds  s, initial double support
 * @param[out] err   message naming the footstep (1-based) and the problem
 * @return ISMPC_ERR_PARAM for fewer than 2 footsteps, too many, non-zero initial times,
 *         touchdowns that do not leave a single support of at least one tick, NaN/inf values.
 */
ISMPC_EXPORT ismpc_status ismpc_footplan_build(ismpc_footplan_t *plan, const ismpc_footstep_input_t *in,
                                               int count, double delta, double T_ds, double T_init_ds,
                                               double d_zx, double d_zy, char *err, size_t errlen);

/**
 * ZMP admissible region at a tick: a rectangle with orientation theta and half sizes (half_x,
 * half_y) in its own frame, centred at w0 * p[j0] + w1 * p[j1] (p = footstep positions). The
 * centre is linear in the footstep positions, which is what lets the MPC keep footsteps as
 * decision variables.
 */
typedef struct {
    int j0, j1;             /**< footstep indices */
    double w0, w1;          /**< centre weights, w0 + w1 = 1 */
    double theta;           /**< rad */
    double half_x, half_y;  /**< m */
    int phase;              /**< ismpc_phase_t */
    int support;            /**< footstep in single support; landing footstep in DS; -1 initial DS */
} ismpc_region_t;

/** Region at @p tick (ticks before 0 are treated as 0). */
ISMPC_EXPORT void ismpc_timeline_region(const ismpc_footplan_t *plan, long tick, ismpc_region_t *r);

/** Centre of @p r with the plan's footstep positions. */
ISMPC_EXPORT void ismpc_timeline_center(const ismpc_footplan_t *plan, const ismpc_region_t *r,
                                        double *cx, double *cy);

/** Axis-aligned world-frame bounding box of @p r: [lo_x, hi_x] x [lo_y, hi_y]. */
ISMPC_EXPORT void ismpc_timeline_bbox(const ismpc_footplan_t *plan, const ismpc_region_t *r,
                                      double *lo_x, double *hi_x, double *lo_y, double *hi_y);

/**
 * Largest violation (m, >= 0) of the region at @p tick by the point (zx, zy), measured along the
 * region's own axes; 0 when inside.
 */
ISMPC_EXPORT double ismpc_timeline_violation(const ismpc_footplan_t *plan, long tick, double zx,
                                             double zy);

/** Support code of the CSV output: 0 double support, 1 left single support, 2 right. */
ISMPC_EXPORT int ismpc_timeline_support_code(const ismpc_footplan_t *plan, const ismpc_region_t *r);

/** @return the angle a - b wrapped to (-pi, pi]. */
ISMPC_EXPORT double ismpc_angle_diff(double a, double b);

#ifdef __cplusplus
}
#endif

#endif
