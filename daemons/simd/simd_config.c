#include "simd_config.h"

#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc_channels.h"
#include "ismpc_file.h"
#include "ismpc_number.h"
#include "ismpc_robot_conf.h"

#ifndef SIMD_VERSION
#define SIMD_VERSION "unknown"
#endif

/* text files larger than this are not scenarios */
#define MAX_FILE_BYTES (1 << 20)

void simd_usage(FILE *out)
{
    int i;
    fprintf(out,
            "usage: simd [OPTIONS]\n"
            "Simulated robot for ismpcd: publishes <prefix>STATE and <prefix>STATUS_SIMD, follows\n"
            "<prefix>PLAN, obeys <prefix>SIM_CMD (reset, pause, resume, push, shutdown).\n"
            "\n"
            "  -l, --lcm-url URL          LCM URL (default: LCM_DEFAULT_URL, else LCM's default)\n"
            "      --robot nao|hrp4       robot preset (default nao; a scenario's robot otherwise)\n"
            "      --plant NAME           plant: ");
    for (i = 0; simd_plant_at(i); i++)
        fprintf(out, "%s%s", i ? " | " : "", simd_plant_at(i)->name);
    fprintf(out, " (default lip)\n");
    for (i = 0; simd_plant_at(i); i++)
        fprintf(out, "                               %s: %s\n", simd_plant_at(i)->name,
                simd_plant_at(i)->description);
    fprintf(out,
            "      --scenario FILE        start (com, footsteps), pushes and duration of a scenario\n"
            "      --config FILE          overrides, 'key = value' lines: parameters (h_c, mass, ...)\n"
            "                             and keys of the robot's .conf files (stabilizer gains, ...)\n"
            "      --models DIR           the robots' folders: the robot's configuration is\n"
            "                             DIR/<robot>/{gait,robot,stabilizer}.conf (default\n"
            "                             $ISMPC_MODELS_DIR, else the build's models/)\n"
            "      --channel-prefix STR   channel prefix (default ISMPC_)\n"
            "      --lockstep             wait for the plan answering each state (default: real time)\n"
            "      --period SEC           control period (default: the robot's delta, gait.conf)\n"
            "      --dt SEC               physics substep (default 0.001; ode: the period is cut into\n"
            "                             ceil(period / dt) equal steps)\n"
            "      --zmp-lag SEC          lip: first-order lag of the actual ZMP (default 0: none)\n"
            "      --model FILE           ode: robot model, URDF (default models/<robot>/<robot>.urdf\n"
            "                             of the source tree)\n"
            "      --posture FILE         ode: nominal posture, 'Joint = degrees' lines (default\n"
            "                             models/<robot>/posture.conf beside the default model)\n"
            "      --stepper world|quick  ode: dWorldStep (default; exact contact forces) or\n"
            "                             dWorldQuickStep (iterative, faster)\n"
            "      --quick-iterations N   ode: dWorldQuickStep iterations (default 50)\n"
            "      --duration SEC         robot time to stop at (default: the scenario's, else none)\n"
            "      --lockstep-timeout-ms N  lockstep: fault when no answer within N ms (default 10000)\n"
            "      --start-timeout-ms N   lockstep: wait N ms for ismpcd READY (default 30000)\n"
            "      --rt-factor F          real time: 1 = wall clock, 0 = as fast as possible (default 1)\n"
            "      --rt-priority N        SCHED_FIFO priority N, 0: normal scheduling (default %d in\n"
            "                             real time, 0 in lockstep or with --rt-factor 0); not\n"
            "                             permitted: a warning\n"
            "      --stats-interval SEC   status period, robot time (default 1.0)\n"
            "      --exit-on-fault        exit 3 on a lockstep timeout instead of holding the state\n"
            "  -q, --quiet                no summary line at exit\n"
            "  -v, --verbose              one line per status message on stderr\n"
            "  -h, --help                 this text\n"
            "      --version              print the version\n"
            "\n"
            "Exit codes: 0 done (duration, CMD_SHUTDOWN, SIGINT/SIGTERM), 1 usage, 2 init failure,\n"
            "3 fault (fall; lockstep timeout with --exit-on-fault).\n",
            SIMD_DEFAULT_RT_PRIORITY);
}

static int parse_double(const char *opt, const char *text, double lo, int lo_open, double hi,
                        double *out)
{
    double v;
    if (ismpc_number_double(text, &v) != 0) {
        fprintf(stderr, "simd: --%s '%s': not a number\n", opt, text);
        return -1;
    }
    if ((lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi)) {
        fprintf(stderr, "simd: --%s %s: must be in %s%g, %g]\n", opt, text, lo_open ? "(" : "[", lo,
                hi);
        return -1;
    }
    *out = v;
    return 0;
}

static int parse_int(const char *opt, const char *text, long lo, long hi, int *out)
{
    long v;
    if (ismpc_number_long(text, &v) != 0) {
        fprintf(stderr, "simd: --%s '%s': not an integer\n", opt, text);
        return -1;
    }
    if (v < lo || v > hi) {
        fprintf(stderr, "simd: --%s %s: must be in [%ld, %ld]\n", opt, text, lo, hi);
        return -1;
    }
    *out = (int)v;
    return 0;
}

static int check_prefix(const char *prefix)
{
    char why[128];
    if (ismpc_channel_prefix_check(prefix, ISMPC_CHANNEL_STATUS_ISMPCD, why, sizeof why) != 0) {
        fprintf(stderr, "simd: --channel-prefix '%s': %s\n", prefix, why);
        return -1;
    }
    return 0;
}

enum {
    OPT_ROBOT = 256, OPT_PLANT, OPT_SCENARIO, OPT_CONFIG, OPT_PREFIX, OPT_LOCKSTEP, OPT_PERIOD,
    OPT_DT, OPT_ZMP_LAG, OPT_DURATION, OPT_LOCKSTEP_TIMEOUT, OPT_START_TIMEOUT, OPT_RT_FACTOR,
    OPT_STATS_INTERVAL, OPT_EXIT_ON_FAULT, OPT_VERSION, OPT_MODEL, OPT_POSTURE, OPT_STEPPER,
    OPT_QUICK_ITERATIONS, OPT_MODELS, OPT_RT_PRIORITY
};

int simd_parse_args(int argc, char **argv, simd_options_t *o)
{
    static const struct option longopts[] = {
        {"lcm-url", required_argument, NULL, 'l'},
        {"robot", required_argument, NULL, OPT_ROBOT},
        {"plant", required_argument, NULL, OPT_PLANT},
        {"scenario", required_argument, NULL, OPT_SCENARIO},
        {"config", required_argument, NULL, OPT_CONFIG},
        {"channel-prefix", required_argument, NULL, OPT_PREFIX},
        {"lockstep", no_argument, NULL, OPT_LOCKSTEP},
        {"period", required_argument, NULL, OPT_PERIOD},
        {"dt", required_argument, NULL, OPT_DT},
        {"zmp-lag", required_argument, NULL, OPT_ZMP_LAG},
        {"model", required_argument, NULL, OPT_MODEL},
        {"posture", required_argument, NULL, OPT_POSTURE},
        {"stepper", required_argument, NULL, OPT_STEPPER},
        {"quick-iterations", required_argument, NULL, OPT_QUICK_ITERATIONS},
        {"models", required_argument, NULL, OPT_MODELS},
        {"duration", required_argument, NULL, OPT_DURATION},
        {"lockstep-timeout-ms", required_argument, NULL, OPT_LOCKSTEP_TIMEOUT},
        {"start-timeout-ms", required_argument, NULL, OPT_START_TIMEOUT},
        {"rt-factor", required_argument, NULL, OPT_RT_FACTOR},
        {"rt-priority", required_argument, NULL, OPT_RT_PRIORITY},
        {"stats-interval", required_argument, NULL, OPT_STATS_INTERVAL},
        {"exit-on-fault", no_argument, NULL, OPT_EXIT_ON_FAULT},
        {"quiet", no_argument, NULL, 'q'},
        {"verbose", no_argument, NULL, 'v'},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, OPT_VERSION},
        {NULL, 0, NULL, 0}};
    ismpc_params_t probe;
    int c, bad = 0;

    memset(o, 0, sizeof *o);
    o->lcm_url = NULL;
    o->robot = "nao";
    o->plant = "lip";
    o->prefix = ISMPC_CHANNEL_PREFIX_DEFAULT;
    o->period = 0.0;
    o->dt = 0.001;
    o->zmp_lag = 0.0;
    o->stepper = SIMD_STEPPER_WORLD;
    o->quick_iterations = SIMD_PLANT_QUICK_ITERATIONS_DEFAULT;
    o->duration = -1.0;
    o->lockstep_timeout_ms = 10000;
    o->start_timeout_ms = 30000;
    o->rt_factor = 1.0;
    o->rt_priority = -1;
    o->stats_interval = 1.0;

    while (!bad && (c = getopt_long(argc, argv, "l:qvh", longopts, NULL)) != -1) {
        switch (c) {
        case 'l': o->lcm_url = optarg; break;
        case OPT_ROBOT:
            if (ismpc_params_preset(&probe, optarg) != ISMPC_OK) {
                fprintf(stderr, "simd: --robot '%s': unknown robot (nao | hrp4)\n", optarg);
                bad = 1;
            }
            o->robot = optarg;
            o->robot_given = 1;
            break;
        case OPT_PLANT:
            if (!simd_plant_find(optarg)) {
                fprintf(stderr, "simd: --plant '%s': unknown plant (%s)\n", optarg, simd_plant_names());
                bad = 1;
            }
            o->plant = optarg;
            break;
        case OPT_SCENARIO: o->scenario_path = optarg; break;
        case OPT_CONFIG: o->config_path = optarg; break;
        case OPT_PREFIX:
            bad = check_prefix(optarg) != 0;
            o->prefix = optarg;
            break;
        case OPT_LOCKSTEP: o->lockstep = 1; break;
        case OPT_PERIOD:
            bad = parse_double("period", optarg, 0.0, 1, 1.0, &o->period) != 0;
            if (!bad && fabs(o->period * 1e6 - (double)llround(o->period * 1e6)) > 1e-3) {
                fprintf(stderr, "simd: --period %s: must be a whole number of microseconds\n", optarg);
                bad = 1;
            }
            break;
        case OPT_DT: bad = parse_double("dt", optarg, 0.0, 1, 1.0, &o->dt) != 0; break;
        case OPT_ZMP_LAG: bad = parse_double("zmp-lag", optarg, 0.0, 0, 10.0, &o->zmp_lag) != 0; break;
        case OPT_MODEL: o->model_path = optarg; break;
        case OPT_POSTURE: o->posture_path = optarg; break;
        case OPT_STEPPER:
            if (strcmp(optarg, "world") == 0) {
                o->stepper = SIMD_STEPPER_WORLD;
            } else if (strcmp(optarg, "quick") == 0) {
                o->stepper = SIMD_STEPPER_QUICK;
            } else {
                fprintf(stderr, "simd: --stepper '%s': unknown stepper (world | quick)\n", optarg);
                bad = 1;
            }
            break;
        case OPT_QUICK_ITERATIONS:
            bad = parse_int("quick-iterations", optarg, 1, 100000L, &o->quick_iterations) != 0;
            break;
        case OPT_MODELS: o->models_dir = optarg; break;
        case OPT_DURATION:
            bad = parse_double("duration", optarg, 0.0, 1, 1e7, &o->duration) != 0;
            break;
        case OPT_LOCKSTEP_TIMEOUT:
            bad = parse_int("lockstep-timeout-ms", optarg, 1, 86400000L, &o->lockstep_timeout_ms) != 0;
            break;
        case OPT_START_TIMEOUT:
            bad = parse_int("start-timeout-ms", optarg, 1, 86400000L, &o->start_timeout_ms) != 0;
            break;
        case OPT_RT_FACTOR: bad = parse_double("rt-factor", optarg, 0.0, 0, 1e6, &o->rt_factor) != 0; break;
        case OPT_RT_PRIORITY: bad = parse_int("rt-priority", optarg, 0, 99, &o->rt_priority) != 0; break;
        case OPT_STATS_INTERVAL:
            bad = parse_double("stats-interval", optarg, 0.0, 1, 3600.0, &o->stats_interval) != 0;
            break;
        case OPT_EXIT_ON_FAULT: o->exit_on_fault = 1; break;
        case 'q': o->quiet = 1; break;
        case 'v': o->verbose = 1; break;
        case 'h': simd_usage(stdout); return -1;
        case OPT_VERSION: printf("simd %s\n", SIMD_VERSION); return -1;
        default: bad = 1; break; /* getopt_long has named the option */
        }
    }
    if (!bad && optind < argc) {
        fprintf(stderr, "simd: unexpected argument '%s'\n", argv[optind]);
        bad = 1;
    }
    if (bad) {
        fprintf(stderr, "run 'simd --help' for the options\n");
        return SIMD_EXIT_USAGE;
    }
    if (o->rt_priority < 0)
        o->rt_priority = (!o->lockstep && o->rt_factor > 0.0) ? SIMD_DEFAULT_RT_PRIORITY : 0;
    return SIMD_EXIT_OK;
}

/* Start pose of a scenario with explicit footsteps: its first two footsteps, sides as the
 * timeline assigns them (ismpc_footplan_build()). */
static int start_from_footsteps(const ismpc_scenario_t *sc, const char *path, ismpc_gait_start_t *st,
                                char *err, size_t errlen)
{
    ismpc_footplan_t *plan = (ismpc_footplan_t *)malloc(sizeof *plan);
    char why[256];
    int j;
    if (!plan) {
        snprintf(err, errlen, "scenario %s: out of memory", path);
        return -1;
    }
    if (ismpc_footplan_build(plan, sc->footsteps, 2, sc->params.delta, sc->params.T_ds,
                             sc->params.T_init_ds, sc->params.d_zx, sc->params.d_zy, why,
                             sizeof why) != ISMPC_OK) {
        snprintf(err, errlen, "scenario %s: initial footsteps: %s", path, why);
        free(plan);
        return -1;
    }
    for (j = 0; j < 2; j++) {
        double *foot = plan->step[j].foot == ISMPC_FOOT_LEFT ? st->left : st->right;
        foot[0] = plan->step[j].x;
        foot[1] = plan->step[j].y;
        foot[2] = plan->step[j].theta;
    }
    free(plan);
    return 0;
}

/* The robot's configuration (models/<robot>/gait.conf, robot.conf, stabilizer.conf), then
 * --config, onto po->params (the preset or the scenario's): the stabilizer's gains and the sole
 * size into the plant options. */
static int load_robot_config(const simd_options_t *o, simd_plant_options_t *po, char *err,
                             size_t errlen)
{
    static const char *const robot_files[] = {"gait.conf", "robot.conf", "stabilizer.conf"};
    ismpc_robot_figures_t fig;
    ismpc_stabilizer_conf_t stab;
    const ismpc_conf_subject_t subjects[] = {
        {ismpc_robot_figure_keys, ismpc_robot_figure_key_count, &fig},
        {ismpc_stabilizer_keys, ismpc_stabilizer_key_count, &stab},
        {ismpc_generator_keys, ismpc_generator_key_count, NULL}, /* ismpcd's: skipped */
    };
    char why[400];
    ismpc_conf_unset(ismpc_robot_figure_keys, ismpc_robot_figure_key_count, &fig);
    ismpc_conf_unset(ismpc_stabilizer_keys, ismpc_stabilizer_key_count, &stab);
    if (ismpc_conf_apply_robot(o->models_dir, po->params.robot, robot_files, 3, o->config_path,
                               &po->params, subjects, 3, err, errlen) != 0)
        return -1;
    if (ismpc_conf_check_set(ismpc_robot_figure_keys, ismpc_robot_figure_key_count, &fig,
                             "robot.conf", why, sizeof why) != 0 ||
        ismpc_conf_check_set(ismpc_stabilizer_keys, ismpc_stabilizer_key_count, &stab,
                             "stabilizer.conf", why, sizeof why) != 0) {
        snprintf(err, errlen, "robot configuration of '%s': %s", po->params.robot, why);
        return -1;
    }
    po->sole_size[0] = fig.sole_length;
    po->sole_size[1] = fig.sole_width;
    po->servo_gain = stab.servo_gain;
    po->com_int_gain = stab.com_integrator;
    po->com_int_dcm = stab.com_integrator_dcm;
    po->foot_force_tc = stab.foot_force_tc;
    po->dcm_fb_gain = stab.dcm_feedback;
    po->dcm_fb_max = stab.dcm_feedback_max;
    po->dcm_fb_filter = stab.dcm_feedback_filter;
    return 0;
}

int simd_load_setup(const simd_options_t *o, const char *scenario_path, simd_setup_t *setup,
                    char *err, size_t errlen)
{
    ismpc_scenario_t *sc = NULL;
    simd_plant_options_t *po = &setup->plant;
    ismpc_gait_start_t *st = &po->start;
    char why[512];
    char *text;
    int i;

    memset(setup, 0, sizeof *setup);
    if (!scenario_path)
        scenario_path = o->scenario_path;
    if (scenario_path) {
        sc = (ismpc_scenario_t *)malloc(sizeof *sc);
        if (!sc) {
            snprintf(err, errlen, "scenario %s: out of memory", scenario_path);
            return SIMD_EXIT_INIT;
        }
        text = ismpc_file_read_text(scenario_path, MAX_FILE_BYTES, why, sizeof why);
        if (!text) {
            snprintf(err, errlen, "scenario %s", why);
            free(sc);
            return SIMD_EXIT_INIT;
        }
        if (ismpc_scenario_parse(sc, text, scenario_path, why, sizeof why) != ISMPC_OK) {
            snprintf(err, errlen, "%s", why);
            free(text);
            free(sc);
            return SIMD_EXIT_INIT;
        }
        free(text);
        if (o->robot_given && strcmp(sc->params.robot, o->robot) != 0) {
            snprintf(err, errlen, "--robot %s conflicts with 'robot = %s' in scenario %s", o->robot,
                     sc->params.robot, scenario_path);
            free(sc);
            return SIMD_EXIT_USAGE;
        }
        po->params = sc->params;
    } else if (ismpc_params_preset(&po->params, o->robot) != ISMPC_OK) {
        snprintf(err, errlen, "--robot '%s': unknown robot (nao | hrp4)", o->robot);
        return SIMD_EXIT_USAGE;
    }

    if (load_robot_config(o, po, err, errlen) != 0) {
        free(sc);
        return SIMD_EXIT_INIT;
    }

    /* standing start: the scenario's first two footsteps, else the feet ell apart about the
     * origin heading x (as ismpc_runner_init() starts velocity-command runs); the CoM at rest
     * at the scenario's `com`, else midway between the feet */
    memset(st, 0, sizeof *st);
    if (sc && sc->n_footsteps >= 2) {
        if (start_from_footsteps(sc, scenario_path, st, err, errlen) != 0) {
            free(sc);
            return SIMD_EXIT_INIT;
        }
    } else {
        st->left[1] = 0.5 * po->params.ell;
        st->right[1] = -0.5 * po->params.ell;
    }
    st->com[0] = 0.5 * (st->left[0] + st->right[0]);
    st->com[1] = 0.5 * (st->left[1] + st->right[1]);
    if (sc && sc->has_com) {
        st->com[0] = sc->com[0];
        st->com[1] = sc->com[1];
    }

    if (sc) {
        setup->n_push = sc->n_push;
        for (i = 0; i < sc->n_push; i++)
            setup->push[i] = sc->push[i];
    }
    setup->duration = o->duration > 0.0 ? o->duration : (sc ? sc->duration : -1.0);
    free(sc);

    po->model_path = o->model_path;
    po->posture_path = o->posture_path;
    po->stepper = o->stepper;
    po->quick_iterations = o->quick_iterations;
    po->period = o->period > 0.0 ? o->period : po->params.delta;
    po->dt = o->dt;
    po->zmp_lag = o->zmp_lag;
    if (po->dt > po->period * (1.0 + 1e-12)) {
        snprintf(err, errlen, "--dt %g: longer than the control period %g s (--period)", po->dt,
                 po->period);
        return SIMD_EXIT_USAGE;
    }
    return SIMD_EXIT_OK;
}
