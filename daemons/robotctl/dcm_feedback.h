/**
 * @file dcm_feedback.h
 * @brief DCM feedback for a position-controlled biped: the measured divergent component of
 *        motion's error against the plan asks for a ZMP shift, which is realised by moving the
 *        CoM reference along the LIP driven by the shifted ZMP. C API, no allocation, nothing
 *        printed.
 *
 * Why: the MPC keeps its ZMP inside a box smaller than the sole (d_z, the paper's margin), and in
 * a long single support it puts it at the box's inner edge. A DCM error towards the swing side is
 * then left to the landing footstep, where it has grown by e^(omega T_ss). The physical sole
 * reaches further than the box: a ZMP shift proportional to the DCM error (Kajita et al., IROS
 * 2010, DCM tracking; Englsberger et al.) takes the error while it is small.
 *
 * The law, per control tick of length T, per horizontal axis, with e = xi_meas - xi_ref the DCM
 * error (xi = c + v / omega):
 *
 *     e_f  += (T / (T + filter_tc)) (e - e_f)                  a first-order filter
 *     shift = clamp(gain e_f, +-max_shift)                    the ZMP shift
 *     acc   = omega^2 (offset - shift)                        the LIP of the offset
 *     offset_vel += T acc,  offset += T offset_vel            (semi-implicit Euler)
 *     offset clamped to +-max_offset (its velocity zeroed there)
 *
 * While the feedback is inactive (simd: the plan stands) e is the offset's own DCM,
 * offset + offset_vel / omega, instead of the measured error: the offset then returns to zero
 * along the same stabilised LIP, whatever the robot does.
 *
 * The CoM reference is the plan's plus offset (velocity plus offset_vel): the plan's CoM obeys the
 * LIP with the plan's ZMP, so the reference obeys it with the plan's ZMP plus shift. With the
 * robot on its reference the DCM error then evolves as de/dt = omega (1 - gain) e: gain > 1
 * makes it decay, and the offset follows it back to zero.
 */
#ifndef DCM_FEEDBACK_H
#define DCM_FEEDBACK_H

#ifdef __cplusplus
extern "C" {
#endif

/** Settings, all > 0. Axes 0 = x, 1 = y (world). */
typedef struct {
    double period;     /**< s, control period T */
    double omega;      /**< 1/s, sqrt(g / h_c) */
    double gain;       /**< ZMP shift per DCM error, > 1 for the error to decay */
    double max_shift;  /**< m, bound on each axis's ZMP shift */
    double max_offset; /**< m, bound on each axis's CoM reference offset */
    double filter_tc;  /**< s, >= 0, time constant of the DCM error's low-pass filter (0: none):
                            the measured CoM velocity jumps at every touchdown */
} dcm_feedback_config_t;

/** The state: zero it to start. */
typedef struct {
    double offset[2];     /**< m, added to the plan's CoM reference */
    double offset_vel[2]; /**< m/s, added to the plan's CoM velocity reference */
    double shift[2];      /**< m, the last tick's ZMP shift (for logs) */
    double error[2];      /**< m, the filtered DCM error */
} dcm_feedback_t;

/** 0 if every setting is valid, else a negative number naming the first bad one (-1 period,
    -2 omega, -3 gain, -4 max_shift, -5 max_offset, -6 filter_tc). */
int dcm_feedback_check(const dcm_feedback_config_t *cfg);

/** One control tick with the DCM error @p dcm_error [2] (m, measured minus reference, world x, y);
    @p active 0: the error is ignored and the offset returns to zero (see the top). A non-finite
    error changes nothing. */
void dcm_feedback_update(dcm_feedback_t *df, const dcm_feedback_config_t *cfg,
                         const double dcm_error[2], int active);

#ifdef __cplusplus
}
#endif

#endif
