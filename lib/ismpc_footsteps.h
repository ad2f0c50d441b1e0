/**
 * @file ismpc_footsteps.h
 * @brief Candidate footstep generation from high-level reference velocities (Sec. III): timing by
 *        rule (1), a reference path from the template model (2), and two small QPs for the
 *        orientations and the positions of the candidates.
 *
 * **Velocity reference.** A piecewise-constant profile of ismpc_velocity_segment_t (start time,
 * vx, vy, omega; vx, vy in the template robot's own frame). The velocity at t is that of the
 * segment with the latest start <= t (for equal starts, the later entry); zero before the first
 * start. Segments may come in any order (the scenario format gives them sorted).
 *
 * **Timing (Sec. III-A).** The duration of a step follows the speed v = sqrt(vx^2 + vy^2) at the
 * step's start, rule (1): T_s = Ts_bar (alpha + v_bar) / (alpha + v). Pure rotation (v = 0) gives
 * the longest step, Ts_bar (alpha + v_bar) / alpha. Timestamps are iterated from t_s^0, the
 * single-support start of the support foot (given by the caller: the last footstep at or before
 * t_now), as t_s^j = t_s^{j-1} + T_s(v(t_s^{j-1})), and the iteration stops at the first timestamp
 * beyond t_now + Tp (+ ISMPC_FOOTSTEPS_TIME_TOL), which is discarded. A velocity change therefore
 * affects the first step that *starts* at or after it, not the step during which it happens.
 *
 * **Timestamp convention.** t_s^j is the start of single support on footstep j (the paper's step
 * duration is "taken from the start of the single support phase to the next"). Step j runs from
 * t_s^{j-1} to t_s^j and lasts T_s^j = t_s^j - t_s^{j-1} (the paper's "duration of the step
 * between the (j-1)th and the jth footstep"; its later formula T_s^j = t_s^{j+1} - t_s^j is off by
 * one from that sentence). Step j is a single support on footstep j-1 for T_ss^j = ss_fraction *
 * T_s^j followed by a double support for T_s^j - T_ss^j, so footstep j touches down at
 * t_land^j = t_s^j - (T_s^j - T_ss^j). With T_ss_min > 0 (not in the paper) the single support
 * is at least T_ss_min, at most the whole step: T_ss^j = max(ss_fraction T_s^j, min(T_ss_min,
 * T_s^j)) (ismpc_footsteps_double_support()), so that fast steps leave a swing leg time to follow
 * its reference (the joint speed limits of a robot model); slower steps keep the split.
 *
 * **Reference path (2).** The template model xdot = cos(th) vx - sin(th) vy, ydot = sin(th) vx +
 * cos(th) vy, thdot = omega is integrated from the template pose at t_now, exactly on each
 * constant-velocity piece (an arc of a circle, or a line when omega = 0), forwards and backwards
 * in time (t_s^0 may lie before t_now). The integral of omega over a step is then the difference
 * of the path's (unwrapped) heading, also exact.
 *
 * **Orientation QP (Sec. III-B).** Variables (theta_1 .. theta_F):
 *     min sum_{j=1..F} (theta_j - theta_{j-1} - int_{t_s^{j-1}}^{t_s^j} omega)^2
 *     s.t. |theta_j - theta_{j-1}| <= theta_max,   theta_0 = the support foot's orientation.
 * Orientations are not wrapped (they follow the path's unwrapped heading).
 *
 * **Position QP (Sec. III-B).** Variables (x_1 .. x_F, y_1 .. y_F):
 *     min sum_{j=1..F} |p_j - p_{j-1} - Delta_j|^2
 *     s.t. kinematic constraints (7) of each footstep in its predecessor's frame:
 *          R_{j-1}' (p_j - p_{j-1}) in [-d_ax/2, d_ax/2] x [s_j ell - d_ay/2, s_j ell + d_ay/2],
 *     p_0 = the support foot's position (fixed), s_j = +1 for a left foot, -1 for a right foot
 *     (written exactly as lib/ismpc_mpc_build.c writes (7)).
 * The displacement target is
 *     Delta_j = (c(t_s^j) - c(t_s^{j-1})) + s_j R_j (0, ell/2)' - s_{j-1} R_{j-1} (0, ell/2)'
 * with c the reference path's position and R_j the rotation by theta_j from the orientation QP.
 * The paper writes the second term as "+- R_j (0, ell/2)": read literally, two consecutive feet
 * would be ell/2 apart, which contradicts (7) (centred on +-ell). Here each foot sits ell/2 to its
 * own side of the path (the left foot to the left of its heading), so that consecutive feet are
 * ell apart as (7) expects; the two offsets in Delta_j are those of footstep j and of its
 * predecessor. For j = 1 the predecessor is the support foot, with its own side and orientation.
 * Footsteps are thus placed *relative to the support foot*: only the shape of the path (and its
 * heading) matters, not its absolute position, and a template pose that has drifted from the
 * feet is not pulled back. When the support foot lies ell/2 to its side of the path at t_s^0 and
 * no constraint is active, footstep j lies exactly at c(t_s^j) + s_j R_j (0, ell/2)'.
 * Both QPs separate per step (each increment is clamped to its own box), so a step capped by (7)
 * is not made up later: the feet fall behind the reference path.
 *
 * **Memory.** ismpc_footsteps_work_size() -> ismpc_footsteps_init() on caller memory; the QP
 * workspaces live inside it and ismpc_footsteps_generate() allocates nothing. The workspace holds
 * at most ismpc_footsteps_max_count() candidates: F_max = ceil(Tp / T_s,min) + 2 with T_s,min the
 * rule (1) duration at ISMPC_FOOTSTEPS_SIZING_SPEED. Faster commands that need more footsteps in
 * the preview are refused with ISMPC_ERR_DIMS.
 *
 * The QPs are solved cold on every call (no warm start), so the output is a function of the
 * request alone; with at most 2 F_max variables they take microseconds.
 */
#ifndef ISMPC_FOOTSTEPS_H
#define ISMPC_FOOTSTEPS_H

#include <stddef.h>

#include "ismpc_export.h"
#include "ismpc_params.h"
#include "ismpc_qp.h"
#include "ismpc_scenario.h"
#include "ismpc_status.h"
#include "ismpc_timeline.h"

#ifdef __cplusplus
extern "C" {
#endif

/** m/s, Cartesian speed at which the workspace's footstep count is sized (rule (1) at this speed
 *  gives the shortest step the workspace is guaranteed to hold over a whole preview). */
#define ISMPC_FOOTSTEPS_SIZING_SPEED 1.0

/** s, a timestamp within this of t_now + Tp still counts as inside the preview (rounding of the
 *  summed step durations must not drop a step that ends exactly at the horizon). */
#define ISMPC_FOOTSTEPS_TIME_TOL 1e-9

/** The support foot, footstep 0 of the sequence. */
typedef struct {
    double x, y;  /**< m, position, world frame */
    double theta; /**< rad, orientation */
    int foot;     /**< ismpc_foot_t: ISMPC_FOOT_LEFT or ISMPC_FOOT_RIGHT */
    double t_ss;  /**< s, t_s^0: start of single support on this foot, <= t_now + Tp (it lies
                       ahead of t_now during the double support that follows its touchdown) */
} ismpc_footsteps_support_t;

/** What one call of ismpc_footsteps_generate() works from. */
typedef struct {
    double t_now;                        /**< s, current time t_k */
    double template_pose[3];             /**< template robot pose at t_now: x m, y m, theta rad */
    ismpc_footsteps_support_t support;   /**< footstep 0 */
    const ismpc_velocity_segment_t *seg; /**< [n_seg] velocity profile (may be NULL if n_seg = 0) */
    int n_seg;                           /**< segments, >= 0 (0: zero velocity throughout) */
} ismpc_footsteps_request_t;

/** One candidate footstep j (j = 1..F). */
typedef struct {
    double x, y;       /**< m, candidate position, world frame (the MPC may adapt it) */
    double theta;      /**< rad, orientation (final: the MPC does not change it) */
    int foot;          /**< ismpc_foot_t; alternates starting from the opposite of the support */
    double t_ss;       /**< s, t_s^j: start of single support on this footstep */
    double t_land;     /**< s, touchdown: t_ss - ismpc_footsteps_double_support(T_s) */
    double T_s;        /**< s, duration of step j: t_s^j - t_s^{j-1}, rule (1) at t_s^{j-1} */
    double path[3];    /**< reference path pose at t_ss: x m, y m, theta rad (unwrapped) */
} ismpc_footsteps_candidate_t;

/** Outcome of one call. */
typedef struct {
    int count;                          /**< F, candidates written */
    ismpc_qp_info_t orientation_qp;     /**< verdict of the orientation QP (zeroed if F = 0) */
    ismpc_qp_info_t position_qp;        /**< verdict of the position QP (zeroed if F = 0) */
    double kkt_max;                     /**< largest KKT residual of the two solutions */
} ismpc_footsteps_info_t;

/** Opaque workspace. */
typedef struct ismpc_footsteps ismpc_footsteps_t;

/**
 * Rule (1): step duration at Cartesian speed @p v.
 * @param v  m/s, >= 0
 * @return s, Ts_bar (alpha + v_bar) / (alpha + v); NAN for a NULL @p p or a negative or NaN @p v.
 */
ISMPC_EXPORT double ismpc_footsteps_step_duration(const ismpc_params_t *p, double v);

/**
 * Double-support duration of a generated step of duration @p T_s: the ss_fraction split,
 * shortened so that the single support (the rest of the step) lasts at least T_ss_min; zero when
 * T_s <= T_ss_min.
 * @param T_s  s, step duration, > 0
 * @return s, min((1 - ss_fraction) T_s, max(T_s - T_ss_min, 0)); NAN for a NULL @p p or a @p T_s
 *         that is not > 0.
 */
ISMPC_EXPORT double ismpc_footsteps_double_support(const ismpc_params_t *p, double T_s);

/**
 * Reference velocity at time @p t (see the file comment for the profile's semantics).
 * @param seg    [count] segments (may be NULL if count = 0)
 * @param t      s
 * @param[out] vel  (vx m/s, vy m/s, omega rad/s), in the template robot's frame
 * @return ISMPC_ERR_ARG for NULL pointers or count < 0; ISMPC_ERR_NUMERIC for a non-finite @p t
 *         or segment value (vel untouched).
 */
ISMPC_EXPORT ismpc_status ismpc_footsteps_velocity(const ismpc_velocity_segment_t *seg, int count,
                                                   double t, double vel[3]);

/**
 * Integrate the template model (2) exactly under the profile from @p t0 to @p t1 (t1 < t0
 * integrates backwards).
 * @param pose0  [3] pose at t0 (x m, y m, theta rad)
 * @param[out] pose1 [3] pose at t1 (theta unwrapped); may alias @p pose0
 * @return ISMPC_ERR_ARG for NULL pointers or count < 0; ISMPC_ERR_NUMERIC for non-finite inputs.
 */
ISMPC_EXPORT ismpc_status ismpc_footsteps_integrate(const ismpc_velocity_segment_t *seg, int count,
                                                    const double pose0[3], double t0, double t1,
                                                    double pose1[3]);

/** @return F_max, the most candidates a workspace for @p p holds (0 if @p p is invalid). */
ISMPC_EXPORT int ismpc_footsteps_max_count(const ismpc_params_t *p);

/** @return bytes of caller memory ismpc_footsteps_init() needs for @p p (0 if @p p is invalid). */
ISMPC_EXPORT size_t ismpc_footsteps_work_size(const ismpc_params_t *p);

/**
 * Create a generator inside @p mem (any alignment). The parameters are copied.
 * @param[out] fs   handle, valid as long as @p mem is
 * @param[out] err  message naming the invalid parameter or the missing bytes (may be NULL)
 * @return ISMPC_ERR_ARG for NULL pointers; ISMPC_ERR_PARAM if @p p fails validation;
 *         ISMPC_ERR_MEMORY if @p mem_size < ismpc_footsteps_work_size(p).
 */
ISMPC_EXPORT ismpc_status ismpc_footsteps_init(ismpc_footsteps_t **fs, void *mem, size_t mem_size,
                                               const ismpc_params_t *p, char *err, size_t errlen);

/** @return F_max of an initialised generator (see ismpc_footsteps_max_count()). */
ISMPC_EXPORT int ismpc_footsteps_capacity(const ismpc_footsteps_t *fs);

/**
 * Generate the candidate footsteps 1..F over the preview [t_now, t_now + Tp].
 * @param req       request (support foot, template pose, velocity profile)
 * @param[out] out  [cap] candidates, out[j-1] = footstep j; untouched on error
 * @param cap       entries available in @p out
 * @param[out] info F and the two QP verdicts (may be NULL)
 * @param[out] err  message naming the problem (may be NULL)
 * @return ISMPC_ERR_ARG for NULL pointers, n_seg < 0, cap < 0, a support foot side other than
 *         left/right, or support.t_ss beyond t_now + Tp; ISMPC_ERR_NUMERIC for NaN/inf anywhere in the
 *         request, or a QP that did not solve (its verdict is in @p info); ISMPC_ERR_DIMS when
 *         the preview needs more footsteps than the workspace holds (commands faster than
 *         ISMPC_FOOTSTEPS_SIZING_SPEED, or a t_s^0 far before t_now) or than @p cap.
 */
ISMPC_EXPORT ismpc_status ismpc_footsteps_generate(ismpc_footsteps_t *fs,
                                                   const ismpc_footsteps_request_t *req,
                                                   ismpc_footsteps_candidate_t *out, int cap,
                                                   ismpc_footsteps_info_t *info, char *err,
                                                   size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
