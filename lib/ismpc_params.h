/**
 * @file ismpc_params.h
 * @brief Robot and gait parameter sets: presets, key = value overrides, validation.
 *
 * Presets carry the paper's values: `hrp4` (Sec. VIII, the V-REP simulations, with their
 * d_z = 0.04 m: Sec. IX's real HRP-4 uses 0.01 m; the Sec. VII-A LIP simulations use its h_c and
 * d_z with their own timing) and `nao` (Sec. IX; its 60/40 single/double-support split is our
 * assumption, the paper gives none for NAO). Values the paper does not give (T_ds, T_init_ds,
 * mass, swing_height, ...) are ours. Every field can be overridden by name with
 * ismpc_params_set(); ismpc_params_validate() checks every range and names the offending field.
 */
#ifndef ISMPC_PARAMS_H
#define ISMPC_PARAMS_H

#include <stddef.h>

#include "ismpc_export.h"
#include "ismpc_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Which MPC is run. */
typedef enum {
    ISMPC_CONTROLLER_ISMPC = 0, /**< IS-MPC: ZMP-velocity cost + stability constraint (Sec. VI-A) */
    ISMPC_CONTROLLER_STANDARD   /**< comparator of Sec. VII-A: CoM-jerk cost, no stability constraint */
} ismpc_controller_t;

/** Tail of the stability constraint (Sec. V-B). */
typedef enum {
    ISMPC_TAIL_TRUNCATED = 0, /**< zero ZMP velocity after Tc, eq. (20) */
    ISMPC_TAIL_PERIODIC,      /**< ZMP velocities of [0, Tc) replicated, eq. (22) */
    ISMPC_TAIL_ANTICIPATIVE   /**< ZMP at the admissible-region centre over [Tc, Tp] */
} ismpc_tail_t;

/** How the anticipative tail enters the stability constraint. */
typedef enum {
    /** Absolute ZMP position = region centre in the integral of (25): the tail sits at the centre
     *  and may jump there from the last planned ZMP sample (Proposition 5's assumption). */
    ISMPC_TAIL_FORM_POSITION = 0,
    /** Sampled centre velocities in (18), exactly as the QP is written in the paper: the tail
     *  starts from the last planned ZMP sample and moves with the centre, offset from it. */
    ISMPC_TAIL_FORM_VELOCITY
} ismpc_tail_form_t;

/** Residual part of the anticipative tail, after Tp. */
typedef enum {
    ISMPC_RESIDUAL_TRUNCATED = 0, /**< ZMP still after Tp (the paper's analysed choice) */
    ISMPC_RESIDUAL_PERIODIC       /**< centre velocities of [Tc, Tp) replicated with period Tp - Tc */
} ismpc_residual_t;

/** What the MPC does when its QP is infeasible. */
typedef enum {
    ISMPC_FALLBACK_NONE = 0, /**< report it (the offline runner then stops: the paper's experiments) */
    ISMPC_FALLBACK_SOFT      /**< solve again with the stability constraint as a penalty of weight
                                  fallback_weight: always feasible, flagged and counted */
} ismpc_fallback_t;

/** What the MPC does when its QP is infeasible from a state that is not its own prediction (closed
 *  loop), before the fallback. */
typedef enum {
    ISMPC_PULLBACK_NONE = 0,      /**< nothing: the fallback */
    ISMPC_PULLBACK_PREDICTION     /**< solve from the last solve's prediction for this tick, when the
                                       state's DCM is within pullback_max of it; flagged, counted */
} ismpc_pullback_t;

/** Which QP solver the IS-MPC runs on (the standard MPC's dense jerk cost always uses the dense
 *  one). */
typedef enum {
    ISMPC_QP_SOLVER_STRUCTURED = 0, /**< ismpc_qps: diagonal cost, ramp-structured rows (default) */
    ISMPC_QP_SOLVER_DENSE           /**< ismpc_qp: the dense reference path */
} ismpc_qp_solver_t;

/** Maximum length of a preset name, including the terminator. */
#define ISMPC_PARAMS_NAME_LEN 16

/** One complete parameter set. SI units throughout. */
typedef struct {
    char robot[ISMPC_PARAMS_NAME_LEN]; /**< preset the set started from ("nao", "hrp4") */
    ismpc_controller_t controller;     /**< IS-MPC or the standard comparator */
    ismpc_tail_t tail;                 /**< stability-constraint tail */
    ismpc_tail_form_t tail_form;       /**< anticipative tail as position or velocity */
    ismpc_residual_t tail_residual;    /**< anticipative tail after Tp */
    double delta;       /**< s, sampling interval, > 0 */
    double Tc;          /**< s, control horizon, a positive multiple of delta */
    double Tp;          /**< s, preview horizon, a multiple of delta, >= Tc */
    double beta;        /**< footstep weight in the cost; INFINITY = footsteps fixed */
    double h_c;         /**< m, CoM height, > 0 */
    double g;           /**< m/s^2, gravity, > 0 */
    double mass;        /**< kg, robot mass (pushes in the LIP runner), > 0 */
    double d_zx;        /**< m, ZMP admissible region, sagittal size, > 0 */
    double d_zy;        /**< m, ZMP admissible region, coronal size, > 0 */
    double d_ax;        /**< m, kinematic admissible region, sagittal size, eq. (7), > 0 */
    double d_ay;        /**< m, kinematic admissible region, coronal size, eq. (7), > 0 */
    double ell;         /**< m, reference coronal distance between consecutive footsteps, > 0 */
    double theta_max;   /**< rad, max rotation between consecutive footsteps, in (0, pi) */
    double Ts_bar;      /**< s, cruise step duration of the timing rule (1), > 0 */
    double Ls_bar;      /**< m, cruise step length of rule (1), > 0 */
    double v_bar;       /**< m/s, cruise velocity of rule (1), > 0 */
    double alpha;       /**< m/s, rule (1) slope parameter, > 0 */
    double ss_fraction; /**< single-support share of each generated step, in (0, 1) */
    double T_ss_min;    /**< s, shortest single support of a generated step, >= 0 (default 0: the
                             ss_fraction split alone); a step of T_s <= T_ss_min has no double
                             support */
    double T_ds;        /**< s, double support after each explicit footstep lands, >= 0 */
    double T_init_ds;   /**< s, initial double support on both starting feet, > 0 */
    int max_footsteps;  /**< footstep variables the MPC workspace is sized for, in [1, 64] */
    int qp_max_iterations; /**< QP iteration cap per tick, > 0 */
    ismpc_fallback_t fallback; /**< infeasible QP: none (default) or soft stability constraint */
    double fallback_weight;    /**< weight of the softened stability constraint, > 0 */
    ismpc_pullback_t pullback; /**< infeasible QP from a state off the MPC's own prediction: none
                                    (default) or solve from the prediction (ismpc_mpc_solve()) */
    double pullback_max;       /**< m, the largest DCM distance the pullback may leave out, >= 0 */
    ismpc_qp_solver_t qp_solver; /**< structured (default) or dense */
    double zmp_center_weight;  /**< weight W of the ZMP-centring cost term
                                    W sum_{i=1..C} |z_i - c_i|^2 (m^2: planned ZMP minus the centre
                                    of its admissible region, both axes), added to either
                                    controller's cost (Sec. VII-A, Fig. 11), >= 0; 0 (default):
                                    none. Units: those of the controller's own cost per m^2
                                    (IS-MPC: (m/s)^2, so 1/s^2; standard MPC: 1/s^6). A positive
                                    weight runs the IS-MPC on the dense QP path. */
    double swing_height;       /**< m, apex height of the swing foot above the ground at mid-swing,
                                    in (0, 1] (default 0.04; NAO 0.02: its knee speed limits a
                                    higher lift in a 0.5 s step) */
} ismpc_params_t;

/** Fill @p p with the preset @p name ("nao" or "hrp4"). @return ISMPC_ERR_PARAM if unknown. */
ISMPC_EXPORT ismpc_status ismpc_params_preset(ismpc_params_t *p, const char *name);

/**
 * Set the field named @p key from the text @p value (numbers, `inf`, or the enum words of the
 * scenario format: controller ismpc|standard, tail truncated|periodic|anticipative,
 * tail_form position|velocity, tail_residual truncated|periodic, fallback none|soft,
 * pullback none|prediction,
 * qp_solver structured|dense; zmp_center_weight is a number). The key
 * `robot` is refused
 * here: a preset is chosen with ismpc_params_preset().
 * @param[out] err  message naming the key and the problem (may be NULL)
 * @return ISMPC_ERR_PARSE for an unknown key or a malformed value (no field is changed).
 */
ISMPC_EXPORT ismpc_status ismpc_params_set(ismpc_params_t *p, const char *key, const char *value,
                                           char *err, size_t errlen);

/**
 * Check every field and their relations (Tc <= Tp, horizons multiples of delta, ...).
 * @param[out] err  message naming the first invalid field, its value and the valid range
 * @return ISMPC_ERR_PARAM on the first invalid field.
 */
ISMPC_EXPORT ismpc_status ismpc_params_validate(const ismpc_params_t *p, char *err, size_t errlen);

/** @return eta = sqrt(g / h_c), 1/s. */
ISMPC_EXPORT double ismpc_params_eta(const ismpc_params_t *p);

/** @return control-horizon samples C = Tc / delta (rounded; valid after validation). */
ISMPC_EXPORT int ismpc_params_control_ticks(const ismpc_params_t *p);

/** @return preview-horizon samples P = Tp / delta (rounded). */
ISMPC_EXPORT int ismpc_params_preview_ticks(const ismpc_params_t *p);

/** @return the number of ticks nearest to @p seconds at sampling interval @p delta. */
ISMPC_EXPORT long ismpc_params_ticks(double seconds, double delta);

#ifdef __cplusplus
}
#endif

#endif
