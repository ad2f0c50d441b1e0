/**
 * @file simd_plant.h
 * @brief The simulated robot behind simd: a plant the daemon drives one control period at a time.
 *
 * A plant is a table of functions (simd_plant_ops_t) and an opaque instance. The daemon creates
 * one from simd_plant_options_t and then, at each control tick k (robot time t_k = k * period
 * since the last reset, counted by the plant):
 *
 *     read_state()  -> the state at t_k (the daemon stamps utime and seq and publishes it)
 *     apply_plan()  -> the plan answering it becomes the reference for [t_k, t_k+1)
 *     step()        -> one control period, in as many physics substeps as the plant likes
 *     fallen()      -> did the robot fall during it?
 *
 * A plan applies to the next step() only: a step without a fresh plan holds the last reference
 * positions (the LIP plant keeps its commanded ZMP still where the last plan ended it; a
 * humanoid keeps its last posture references). Before the first plan the robot stands at rest.
 *
 * Conventions: calls that can fail return ismpc_status (0 = ok; ismpc_status_str() explains);
 * create() is the only call that allocates; no call prints, exits or keeps globals; SI units,
 * world frame z up and x forward, quaternions w, x, y, z. The functions are C, so a C++ plant
 * (ODE) implements them behind `extern "C"` and exports its simd_plant_ops_t.
 */
#ifndef SIMD_PLANT_H
#define SIMD_PLANT_H

#include <stddef.h>

#include "ismpc.h"
#include "ismpc_plan_t.h"
#include "ismpc_robot_state_t.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Most pushes a plant holds at once (pending or acting); finished ones free their slot. */
#define SIMD_PLANT_MAX_PUSHES 32

/** Physics steppers (the ODE plant). */
enum {
    SIMD_STEPPER_WORLD = 0, /**< dWorldStep: direct (big-matrix) solve, exact contact forces */
    SIMD_STEPPER_QUICK = 1  /**< dWorldQuickStep: iterative, faster, less accurate */
};

/** Default servo gain of the ODE plant's joint position servos (1/s), see plant_ode.cpp. */
#define SIMD_PLANT_SERVO_GAIN_DEFAULT 200.0
/** Default dWorldQuickStep iterations. */
#define SIMD_PLANT_QUICK_ITERATIONS_DEFAULT 50

/** What a plant is created from. */
typedef struct {
    ismpc_params_t params;     /**< validated robot parameters (preset + overrides): the LIP plant
                                    uses h_c, g, mass; params.robot names the robot; the ODE plant
                                    uses h_c, g (its mass is the model's) */
    const char *model_path;    /**< robot model file (URDF) for a physics plant, NULL: the robot's
                                    default model (simd_plant_model_file(robot, "<robot>.urdf"));
                                    the LIP plant ignores it. Only read during create(). */
    const char *posture_path;  /**< posture file (kin_posture_load()), NULL: the robot's default
                                    (models/<robot>/posture.conf); ODE plant only. Only read
                                    during create(). */
    int stepper;               /**< SIMD_STEPPER_*; ODE plant only */
    int quick_iterations;      /**< dWorldQuickStep iterations, >= 1; ODE plant only */
    double servo_gain;         /**< 1/s, Kp of the joint position servos, > 0; ODE plant only */
    double com_int_gain;       /**< CoM tracking integrator gain per period in [0, 1] (0: none);
                                    ODE plant only (plant_ode.cpp) */
    double com_int_dcm;        /**< in [0, 1]: the CoM integrator takes the error of
                                    c + com_int_dcm v / omega (0: the CoM position); ODE only */
    double dcm_fb_gain;        /**< ZMP shift per DCM error of the DCM feedback
                                    (daemons/robotctl/dcm_feedback.h), 0: off, else > 1; ODE only */
    double dcm_fb_max;         /**< m, bound on the DCM feedback's ZMP shift per axis, > 0 */
    double dcm_fb_filter;      /**< s, time constant of the DCM feedback's error filter, >= 0 */
    double foot_force_tc;      /**< s, time constant of the foot force difference control
                                    (daemons/robotctl/foot_force.h), >= 0 (0: off); ODE plant only */
    double sole_size[2];       /**< m, the sole rectangle (length, width: robot.conf); a physics
                                    plant checks its model against it */
    double period;             /**< s, control period: one step(), > 0 */
    double dt;                 /**< s, physics substep, in (0, period] */
    double zmp_lag;            /**< s, first-order lag of the actual ZMP behind the commanded one,
                                    >= 0 (0: the ZMP follows the command exactly); LIP plant only */
    ismpc_gait_start_t start;  /**< the start, standing at rest: feet (x m, y m, yaw rad, sole on
                                    the ground) and the CoM (x, y m) */
} simd_plant_options_t;

/** A plant's functions. Every function but create() takes the instance create() made. */
typedef struct {
    const char *name;        /**< value of simd's --plant */
    const char *description; /**< one line for --help */

    /**
     * Create a plant standing at opt->start, robot time 0.
     * @param[out] plant  the instance
     * @param[out] err    message naming the option or file at fault (may be NULL)
     * @return ISMPC_ERR_PARAM for bad options, ISMPC_ERR_MEMORY when out of memory, others as the
     *         plant documents (a model file that does not load, ...).
     */
    ismpc_status (*create)(const simd_plant_options_t *opt, void **plant, char *err, size_t errlen);

    /** Release everything create() took (NULL is fine). */
    void (*destroy)(void *plant);

    /** Back to the start of create(): standing at rest, time 0, no reference, no pushes, not
     *  fallen. */
    ismpc_status (*reset)(void *plant);

    /**
     * Take @p plan as the reference for the next step(). Nothing changes on error.
     * @return ISMPC_ERR_NUMERIC for NaN/inf in a field the plant uses, ISMPC_ERR_ARG for a field
     *         out of its range (support code, ...).
     */
    ismpc_status (*apply_plan)(void *plant, const ismpc_plan_t *plan);

    /** Advance one control period (nothing happens once fallen). @return ISMPC_OK unless the
     *  physics failed. */
    ismpc_status (*step)(void *plant);

    /**
     * Apply the world-frame force @p force [3] (N) on @p body over [start, start + duration)
     * robot time (s); a start in the past means now.
     * @param body  link name, NULL or "" for the torso (the LIP plant: the CoM; it also accepts
     *              "com" and "torso", and refuses other names)
     * @return ISMPC_ERR_NUMERIC for NaN/inf, ISMPC_ERR_ARG for duration <= 0 or an unknown body,
     *         ISMPC_ERR_DIMS when SIMD_PLANT_MAX_PUSHES pushes are pending or acting.
     */
    ismpc_status (*push)(void *plant, const char *body, const double force[3], double start,
                         double duration);

    /**
     * The state at the current robot time: every field but utime and seq (the daemon's), with
     * flags FLAG_FALLEN once fallen and FLAG_PUSHED when a push acted during the last step or
     * acts now.
     */
    void (*read_state)(const void *plant, ismpc_robot_state_t *state);

    /**
     * @param[out] why  when fallen, what was seen ("|CoM - ZMP| = 0.31 m > h_c = 0.23 m at t =
     *                  1.24 s"); may be NULL
     * @return 1 once the robot has fallen (until reset()), else 0.
     */
    int (*fallen)(const void *plant, char *why, size_t whylen);
} simd_plant_ops_t;

/** The LIP plant (plant_lip.c). */
extern const simd_plant_ops_t simd_plant_lip;

/** The ODE plant (plant_ode.cpp): the robot's URDF model in ODE, joint servos on kinctl's
 *  targets. */
extern const simd_plant_ops_t simd_plant_ode;

/** Physics statistics of a plant that has a physics engine. */
typedef struct {
    long long steps;        /**< physics steps since create() (resets included) */
    double step_p50_us;     /**< us, wall time of one physics step (dWorldStep): median */
    double step_p99_us;     /**< us, 99th percentile */
    double step_max_us;     /**< us, longest */
    long long solver_messages; /**< messages of the physics engine (ODE's "LCP internal error"
                                    and the like), counted instead of printed */
} simd_plant_physics_t;

/**
 * @param[out] out  the statistics of @p plant (an instance of @p ops)
 * @return 1 if the plant has physics statistics (the ODE plant), 0 if not (out zeroed).
 */
int simd_plant_physics(const simd_plant_ops_t *ops, const void *plant, simd_plant_physics_t *out);

/** The ODE plant's side of simd_plant_physics(). */
void simd_plant_ode_physics(const void *plant, simd_plant_physics_t *out);

/**
 * The path of @p file in the robot's model directory: <source dir>/models/<robot>/<file>.
 * @return @p buf, or NULL if it does not fit in @p len.
 */
const char *simd_plant_model_file(const char *robot, const char *file, char *buf, size_t len);

/** @return the plant called @p name, NULL if there is none. */
const simd_plant_ops_t *simd_plant_find(const char *name);

/** @return the plant names, separated by " | " (for messages and --help). */
const char *simd_plant_names(void);

/** @return the i-th plant (0-based), NULL past the last. */
const simd_plant_ops_t *simd_plant_at(int i);

#ifdef __cplusplus
}
#endif

#endif
