/**
 * @file simd_config.h
 * @brief simd's command line and what it loads before the loop: the robot's parameters (preset,
 *        scenario, --config overrides), the start pose, the scenario's pushes and duration.
 */
#ifndef SIMD_CONFIG_H
#define SIMD_CONFIG_H

#include <stddef.h>
#include <stdio.h>

#include "ismpc.h"
#include "simd_plant.h"

/** Exit codes. */
enum {
    SIMD_EXIT_OK = 0,    /**< duration reached, CMD_SHUTDOWN, SIGINT/SIGTERM */
    SIMD_EXIT_USAGE = 1, /**< bad command line */
    SIMD_EXIT_INIT = 2,  /**< bad file, LCM, plant creation, no controller in lockstep */
    SIMD_EXIT_FAULT = 3  /**< fall; lockstep timeout with --exit-on-fault */
};

/** The command line, as given (see simd_usage()). */
typedef struct {
    const char *lcm_url;       /**< NULL: LCM's default (LCM_DEFAULT_URL) */
    const char *robot;         /**< "nao" | "hrp4" */
    int robot_given;           /**< 1 if --robot was on the command line */
    const char *plant;         /**< plant name */
    const char *scenario_path; /**< NULL: none */
    const char *config_path;   /**< NULL: none */
    const char *models_dir;    /**< --models, NULL: ismpc_models_dir() */
    const char *prefix;        /**< channel prefix */
    int lockstep;              /**< 1: lockstep, 0: real time */
    double period;             /**< s, control period; 0 until resolved from the robot */
    double dt;                 /**< s, physics substep */
    double zmp_lag;            /**< s */
    const char *model_path;    /**< --model, NULL: the robot's default model (ODE plant) */
    const char *posture_path;  /**< --posture, NULL: the robot's default posture (ODE plant) */
    int stepper;               /**< SIMD_STEPPER_* (--stepper) */
    int quick_iterations;      /**< --quick-iterations */
    double duration;           /**< s, robot time to stop at; < 0: scenario's or none */
    int lockstep_timeout_ms;   /**< ms */
    int start_timeout_ms;      /**< ms */
    double rt_factor;          /**< 1 wall clock, 0 as fast as possible */
    int rt_priority;           /**< SCHED_FIFO priority, 0 off; < 0 until resolved (real time:
                                    SIMD_DEFAULT_RT_PRIORITY, else 0) */
    double stats_interval;     /**< s */
    int exit_on_fault;
    int quiet;
    int verbose;
} simd_options_t;

/** What the run starts from, resolved from the options and files. */
typedef struct {
    simd_plant_options_t plant;         /**< params, period, dt, lag, start pose */
    int n_push;                         /**< scenario pushes, re-applied at every reset */
    ismpc_push_t push[ISMPC_SCENARIO_MAX_PUSH];
    double duration;                    /**< s, < 0: run until told to stop */
} simd_setup_t;

/** SCHED_FIFO priority of a real-time run unless --rt-priority says otherwise: above ismpcd's
 * (40), as a robot's own controller runs above the gait generator. */
#define SIMD_DEFAULT_RT_PRIORITY 45

/** Print the usage text to @p out. */
void simd_usage(FILE *out);

/**
 * Parse argv into @p o (defaults first).
 * @return SIMD_EXIT_OK to go on, SIMD_EXIT_USAGE after printing what is wrong, -1 after --help
 *         or --version (exit 0).
 */
int simd_parse_args(int argc, char **argv, simd_options_t *o);

/**
 * Resolve the setup: preset or scenario (@p scenario_path overrides o->scenario_path when not
 * NULL, for CMD_RESET), --config overrides, start pose, pushes, duration, default period.
 * @param[out] err  message naming the file, line, key or option at fault
 * @return SIMD_EXIT_OK, SIMD_EXIT_USAGE (options in conflict) or SIMD_EXIT_INIT (file errors).
 */
int simd_load_setup(const simd_options_t *o, const char *scenario_path, simd_setup_t *setup,
                    char *err, size_t errlen);

#endif
