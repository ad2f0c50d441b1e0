/**
 * @file foot_force.h
 * @brief Foot force difference control: in double support, the difference between the two
 *        soles' normal forces is driven to the share the plan's ZMP asks for, by moving the two
 *        sole references apart in height. C API, no allocation, nothing printed.
 *
 * Why: a position-controlled biped in double support is over-constrained, so how its weight is
 * shared between the soles is set by the contact compliance and the leg kinematics, not by the
 * plan. The total ZMP follows the CoM, but a foot may still carry a quarter of the weight when the
 * plan lifts it, with the plan's ZMP already on the other sole: at lift-off that load moves to the
 * support sole in a few ticks and the measured ZMP jumps outwards by centimetres (the CoM then
 * drifts towards the swing side). Unloading the foot before it lifts removes the jump.
 *
 * The share: the left sole should carry alpha = d_r / (d_l + d_r) of the normal force, with d_l,
 * d_r the distances of the plan's ZMP from the two soles' ZMP regions (rectangles of half-size
 * zmp_half centred on the sole, along its yaw): all of it when the ZMP is inside the left region,
 * none when inside the right one, half way between.
 *
 * The law, per control tick of length T, in the double support before a lift-off: the sole that
 * lifts next (L) is raised by offset_L >= 0 above its reference when it carries more than its
 * share,
 *
 *     e = f_L - alpha_L (f_l + f_r)
 *     offset_L += 2 T e / (time_constant * stiffness),   clamped to [0, max_offset]
 *
 * Raising one sole by z with the other down moves stiffness z / 2 of load off it, so e decays by
 * (1 - T / time_constant) per tick while the sole is over its share. It only ever unloads the
 * sole about to lift: a sole that lands, or one that carries less than its share, is left as the
 * contact makes it (pressing a sole down onto the ground, or lifting the one that just landed,
 * walks worse). In single support the swing sole's offset decays at the same rate once the sole
 * is off the ground (before that, decaying would press it back down); standing, with no step to
 * come, both decay. Kajita et al. (IROS 2010) control the force difference of HRP-4C's soles.
 */
#ifndef FOOT_FORCE_H
#define FOOT_FORCE_H

#ifdef __cplusplus
extern "C" {
#endif

/** Settings, all > 0. Index 0 = left sole, 1 = right sole throughout. */
typedef struct {
    double period;        /**< s, control period T */
    double time_constant; /**< s, of the decay of the force-difference error; >= 2 T or so, for
                               the one-period delay of a measured mean force */
    double stiffness;     /**< N/m, normal stiffness of one sole on the ground (force per sink) */
    double max_offset;    /**< m, bound on |offset| */
    double zmp_half[2];   /**< m, half-length and half-width of a sole's ZMP region */
} foot_force_config_t;

/** The controller's state: zero it to start. */
typedef struct {
    double offset[2];  /**< m, >= 0, how far each sole is raised above its reference */
    double left_share; /**< the last tick's alpha (for logs) */
} foot_force_t;

/** What the plan does this tick. */
enum {
    FOOT_FORCE_DOUBLE = 0,  /**< double support before a lift-off: unload the sole that lifts */
    FOOT_FORCE_SINGLE = 1,  /**< single support */
    FOOT_FORCE_STANDING = 2 /**< standing, no step to come */
};

/** One tick's inputs. */
typedef struct {
    int phase;              /**< FOOT_FORCE_* */
    int sole;               /**< DOUBLE: the sole that lifts next; SINGLE: the swing sole (0 left,
                                 1 right); STANDING: unused */
    int swing_in_contact;   /**< SINGLE: the swing sole still touches the ground (measured) */
    double left_share;      /**< alpha (foot_force_left_share()) */
    double force_z[2];      /**< N, each sole's measured normal force over the last period */
} foot_force_input_t;

/** 0 if every setting is valid, else a negative number naming the first bad one (-1 period,
    -2 time_constant, -3 stiffness, -4 max_offset, -5 zmp_half). */
int foot_force_check(const foot_force_config_t *cfg);

/** alpha, the share of the normal force the left sole should carry, from the ZMP @p zmp [2]
    (m, world x, y) and the soles' positions @p foot_pos [2][3] (m) and yaws @p foot_yaw [2]
    (rad); in [0, 1]. */
double foot_force_left_share(const foot_force_config_t *cfg, const double zmp[2],
                             const double foot_pos[2][3], const double foot_yaw[2]);

/** One control tick (see the top). A non-finite force or a sole index out of range changes
    nothing. */
void foot_force_update(foot_force_t *ff, const foot_force_config_t *cfg,
                       const foot_force_input_t *in);

/** Add the offsets to the sole references' heights @p foot_pos [2][3] (m). */
void foot_force_apply(const foot_force_t *ff, double foot_pos[2][3]);

#ifdef __cplusplus
}
#endif

#endif
