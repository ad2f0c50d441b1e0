/**
 * @file ismpc_robot_conf.h
 * @brief The robot's configuration, the .conf files of models/<robot>/, as the daemons read it.
 *
 * A robot is a folder (models/<robot>/). Its configuration files are `key = value` lines with `#`
 * comments, the scenario files' syntax, one file per subject:
 *
 *     gait.conf        overrides of the library's preset (ismpc_params_t keys: h_c, ell, delta...)
 *     robot.conf       the robot's figures every reader needs (sole size, command limits)
 *     ismpcd.conf      the gait generator's closed-loop settings (observer gain)
 *     stabilizer.conf  the robot-side controller's and stabilizer's gains
 *
 * Every key belongs to exactly one subject, so a daemon reads any of these files, and a user's
 * --config file may mix keys of all four: each daemon parses the subjects it uses, skips the keys
 * of the others (ismpcd the stabilizer's, simd the gait generator's), and hands the rest to the
 * library's parameter parser, which names any key it does not know. Errors name the file, line,
 * key and the valid range.
 *
 * The files are read with ismpc_file_read_regular() (a FIFO or a device is refused without
 * blocking); nothing else here allocates but ismpc_conf_apply_file().
 */
#ifndef ISMPC_ROBOT_CONF_H
#define ISMPC_ROBOT_CONF_H

#include <stddef.h>

#include "ismpc.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Longest configuration file read (bytes). */
#define ISMPC_CONF_MAX_BYTES (256 * 1024)

/** One numeric key of a subject. */
typedef struct {
    const char *key;  /**< the key */
    size_t offset;    /**< offset of its double in the subject's struct */
    double lo, hi;    /**< valid range, inclusive */
} ismpc_conf_key_t;

/** One subject a reader parses: its keys and the struct they go to. */
typedef struct {
    const ismpc_conf_key_t *keys; /**< [n_keys] */
    int n_keys;
    void *base;                   /**< the struct the offsets index; NULL: keys known, skipped */
} ismpc_conf_subject_t;

/** robot.conf: the robot's figures. */
typedef struct {
    double sole_length; /**< m, sole rectangle along the foot (x of the sole frame) */
    double sole_width;  /**< m, across it */
    double vx_max;      /**< m/s, command limit: |vx| beyond it is clamped */
    double vy_max;      /**< m/s */
    double omega_max;   /**< rad/s */
} ismpc_robot_figures_t;

/** ismpcd.conf: the gait generator's closed-loop settings. */
typedef struct {
    double observer_gain; /**< in (0, 1]: each tick starts from the model's prediction corrected
                               by observer_gain x (measured - predicted) CoM position and velocity
                               (1: the measured state) */
} ismpc_generator_conf_t;

/** stabilizer.conf: the robot-side controller's gains (daemons/robotctl/, simd's ODE plant). */
typedef struct {
    double servo_gain;         /**< 1/s, joint position servo gain (simulated servos) */
    double com_integrator;     /**< per period, in [0, 1]: CoM tracking integrator gain (0: off) */
    double com_integrator_dcm; /**< in [0, 1]: the integrator acts on c + K v / omega */
    double foot_force_tc;      /**< s, foot force difference control time constant (0: off) */
    double dcm_feedback;       /**< ZMP shift per DCM error: 0 off, else > 1 */
    double dcm_feedback_max;   /**< m, bound on that ZMP shift per axis */
    double dcm_feedback_filter;/**< s, low-pass time constant of the DCM error */
} ismpc_stabilizer_conf_t;

/** The keys of each subject. */
extern const ismpc_conf_key_t ismpc_robot_figure_keys[];
extern const int ismpc_robot_figure_key_count;
extern const ismpc_conf_key_t ismpc_generator_keys[];
extern const int ismpc_generator_key_count;
extern const ismpc_conf_key_t ismpc_stabilizer_keys[];
extern const int ismpc_stabilizer_key_count;

/**
 * The directory that holds models/<robot>/: $ISMPC_MODELS_DIR if set and not empty, else the
 * build's default (the source tree's models/, or the installed one).
 */
const char *ismpc_models_dir(void);

/**
 * @p buf = <models_dir>/<robot>/<file> (@p models_dir NULL: ismpc_models_dir()).
 * @return @p buf, NULL if it does not fit.
 */
const char *ismpc_robot_file(const char *models_dir, const char *robot, const char *file,
                             char *buf, size_t len);

/**
 * Route the lines of @p text: keys of @p subjects are parsed (a number in the key's range) into
 * their structs (those with base NULL are skipped), other lines are copied into @p rest, which
 * keeps the line numbering (routed lines become empty), for ismpc_scenario_parse_params().
 * @param rest  at least strlen(text) + 1 bytes
 * @param[out] err  "<source>:<line>: key '<k>': <why>"
 * @return 0, or -1 with @p err set.
 */
int ismpc_conf_route(const char *text, const char *source, const ismpc_conf_subject_t *subjects,
                     int n_subjects, char *rest, size_t rest_len, char *err, size_t errlen);

/**
 * Read the configuration file @p path and apply it: the keys of @p subjects into their structs,
 * every other line to @p p through ismpc_scenario_parse_params() (which names unknown keys).
 * @p p is unchanged on error.
 * @param[out] err  the file, line, key and what is wrong
 * @return 0, or -1 with @p err set.
 */
int ismpc_conf_apply_file(const char *path, ismpc_params_t *p, const ismpc_conf_subject_t *subjects,
                          int n_subjects, char *err, size_t errlen);

/**
 * Apply the robot's configuration files @p files [n_files] (names in models_dir/robot/, in that
 * order) and then @p config (NULL: none), as ismpc_conf_apply_file() does.
 * @param models_dir  NULL: ismpc_models_dir()
 * @param[out] err    "robot configuration: <file>:<line>: ..." or "--config: ..."
 * @return 0, or -1 with @p err set.
 */
int ismpc_conf_apply_robot(const char *models_dir, const char *robot, const char *const *files,
                           int n_files, const char *config, ismpc_params_t *p,
                           const ismpc_conf_subject_t *subjects, int n_subjects, char *err,
                           size_t errlen);

/** Every figure set (no key missing: NaN marks unset). @return 0, or -1 naming the first unset key
 *  of @p file. */
int ismpc_conf_check_set(const ismpc_conf_key_t *keys, int n_keys, const void *base,
                         const char *file, char *err, size_t errlen);

/** Set every key of @p keys in @p base to NaN (unset). */
void ismpc_conf_unset(const ismpc_conf_key_t *keys, int n_keys, void *base);

#ifdef __cplusplus
}
#endif

#endif
