/*
 * ismpc-render's command line (render_options.h): getopt_long, each value checked and named in
 * its error.
 */
#include "render/render_options.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc_channels.h"
#include "ismpc_number.h"
#include "kin_model.h"
#include "render/png_write.h"
#include "render/render.h"

#define PROG "ismpc-render"

#ifndef ISMPC_SOURCE_DIR
#define ISMPC_SOURCE_DIR "."
#endif

static void usage(FILE *out)
{
    fprintf(out,
            "usage: ismpc-render (--log LOG | --live | --csv CSV --footsteps CSV)\n"
            "                    [--urdf FILE | --robot nao|hrp4] --out DIR|FILE.png\n"
            "                    (--at T[,T...] | --strobe N | --strobe-interval S) [options]\n"
            "Draws the robot of a walk off-screen (OSMesa) into PNG files.\n"
            "  --log LOG             an LCM log: states on <prefix>STATE, plans on <prefix>PLAN\n"
            "  --live                a running simulation: its states and plans as published,\n"
            "                        until the last --at time or --to is reached, no state came\n"
            "                        for --idle s, or SIGINT/SIGTERM; then drawn like its log\n"
            "  --lcm-url URL         the bus --live listens to (default: LCM_DEFAULT_URL)\n"
            "  --wait S              --live: give up when no state came within S s (default %g)\n"
            "  --idle S              --live: stop listening S s after the last state (default %g)\n"
            "  --csv CSV             an offline run: ismpc-plan's per-tick CSV (t, com_x, com_y,\n"
            "                        zmp_x, zmp_y, com_z); no joints, so --no-robot is implied\n"
            "  --footsteps CSV       ismpc-plan's executed footsteps (with --csv; else --no-plan)\n"
            "  --com-height H        m, the CoM height of a --csv file without com_z\n"
            "  --urdf FILE           robot model (default: models/<robot>/<robot>.urdf)\n"
            "  --robot R             nao or hrp4, picks the default model (default nao)\n"
            "  --out DIR|FILE.png    an existing directory (t<T>.png per snapshot, strobe.png),\n"
            "                        or one .png file when a single picture is asked for\n"
            "  --at T[,T...]         snapshots at these robot times (s; the nearest state)\n"
            "  --strobe N            composite of N poses evenly spread over the walk\n"
            "  --strobe-interval S   composite of a pose every S seconds\n"
            "  --from T0, --to T1    the composite's window (default: the whole log)\n"
            "  --camera C            side, top or three-quarter (default three-quarter)\n"
            "  --size WxH            image size in pixels (default 800x600)\n"
            "  --supersample K       draw at K times the size and average down (1..4, default 2)\n"
            "  --collision           draw the collision shapes instead of the visual ones\n"
            "  --no-plan             a log without plans: no footsteps drawn\n"
            "  --no-robot            a log without joint states (simd --plant lip): no robot, a\n"
            "                        CoM marker (sphere, line to the ground) for each pose, the\n"
            "                        camera framing footsteps and paths; the model then only sizes\n"
            "                        the footprints (without --urdf/--robot: NAO's 0.160x0.088 m)\n"
            "  --channel-prefix P    channel prefix in the log (default ISMPC_)\n"
            "  --torso-frame NAME    model frame of robot_state_t.torso_pos/quat (default torso)\n"
            "  --sole-frames L,R     sole frames sizing the footprints (default l_sole,r_sole)\n"
            "  -v, --verbose         renderer and time per picture on stderr\n"
            "  -h, --help            this text\n"
            "Colours: footsteps blue (left) and red (right), lighter while still planned; CoM\n"
            "path black, measured ZMP path green; CoM markers orange; earlier poses of a composite\n"
            "lighter.\n"
            "Written files are listed on stdout. Exit: 0 written, 1 usage, 2 error (nothing\n"
            "written: no partial files are left).\n", LIVE_WAIT, LIVE_IDLE);
}
/* ---- options -------------------------------------------------------------------------------- */

static int parse_times(const char *arg, render_options_t *o)
{
    char buf[4096], *tok, *save = NULL;
    if (strlen(arg) >= sizeof buf)
        return -1;
    strcpy(buf, arg);
    for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (o->n_at >= MAX_TIMES || ismpc_number_double(tok, &o->at[o->n_at]) != 0)
            return -1;
        o->n_at++;
    }
    return o->n_at > 0 ? 0 : -1;
}

static int parse_size(const char *arg, int *w, int *h)
{
    char x;
    long a, b;
    char tail;
    if (sscanf(arg, "%ld%c%ld%c", &a, &x, &b, &tail) != 3 || (x != 'x' && x != 'X'))
        return -1;
    if (a < 1 || b < 1 || a > RENDER_MAX_SIZE || b > RENDER_MAX_SIZE)
        return -1;
    *w = (int)a;
    *h = (int)b;
    return 0;
}

int render_options_is_png(const char *s)
{
    const size_t n = strlen(s);
    return n > 4 && (!strcmp(s + n - 4, ".png") || !strcmp(s + n - 4, ".PNG"));
}

int render_options_parse(int argc, char **argv, render_options_t *o, char *urdf_buf,
                         size_t urdf_len)
{
    enum { O_LOG = 256, O_URDF, O_ROBOT, O_OUT, O_AT, O_STROBE, O_STROBE_INTERVAL, O_FROM, O_TO,
           O_CAMERA, O_SIZE, O_SUPERSAMPLE, O_COLLISION, O_NO_PLAN, O_NO_ROBOT, O_PREFIX, O_TORSO,
           O_SOLES, O_LIVE, O_LCM_URL, O_WAIT, O_IDLE, O_CSV, O_FOOTSTEPS, O_COM_HEIGHT };
    static const struct option longopts[] = {
        {"log", required_argument, NULL, O_LOG},
        {"live", no_argument, NULL, O_LIVE},
        {"lcm-url", required_argument, NULL, O_LCM_URL},
        {"wait", required_argument, NULL, O_WAIT},
        {"idle", required_argument, NULL, O_IDLE},
        {"csv", required_argument, NULL, O_CSV},
        {"footsteps", required_argument, NULL, O_FOOTSTEPS},
        {"com-height", required_argument, NULL, O_COM_HEIGHT},
        {"urdf", required_argument, NULL, O_URDF},
        {"robot", required_argument, NULL, O_ROBOT},
        {"out", required_argument, NULL, O_OUT},
        {"at", required_argument, NULL, O_AT},
        {"strobe", required_argument, NULL, O_STROBE},
        {"strobe-interval", required_argument, NULL, O_STROBE_INTERVAL},
        {"from", required_argument, NULL, O_FROM},
        {"to", required_argument, NULL, O_TO},
        {"camera", required_argument, NULL, O_CAMERA},
        {"size", required_argument, NULL, O_SIZE},
        {"supersample", required_argument, NULL, O_SUPERSAMPLE},
        {"collision", no_argument, NULL, O_COLLISION},
        {"no-plan", no_argument, NULL, O_NO_PLAN},
        {"no-robot", no_argument, NULL, O_NO_ROBOT},
        {"channel-prefix", required_argument, NULL, O_PREFIX},
        {"torso-frame", required_argument, NULL, O_TORSO},
        {"sole-frames", required_argument, NULL, O_SOLES},
        {"verbose", no_argument, NULL, 'v'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    static char soles[2 * KIN_NAME_LEN];
    char why[128];
    double v;
    int c, live = 0, n_sources;
    memset(o, 0, sizeof *o);
    o->com_height = NAN;
    o->wait = LIVE_WAIT;
    o->idle = LIVE_IDLE;
    o->robot = "nao";
    o->prefix = ISMPC_CHANNEL_PREFIX_DEFAULT;
    o->torso_frame = "torso";
    o->lsole_frame = "l_sole";
    o->rsole_frame = "r_sole";
    o->from = o->to = NAN;
    o->view = SCENE_VIEW_THREE_QUARTER;
    o->width = 800;
    o->height = 600;
    o->supersample = 2;
    o->need_plan = 1;
    while ((c = getopt_long(argc, argv, "vh", longopts, NULL)) != -1) {
        switch (c) {
        case O_LOG: o->log_path = optarg; break;
        case O_LIVE: live = 1; break;
        case O_LCM_URL: o->lcm_url = optarg; break;
        case O_CSV: o->csv_path = optarg; break;
        case O_FOOTSTEPS: o->steps_path = optarg; break;
        case O_WAIT:
        case O_IDLE:
            if (ismpc_number_double(optarg, &v) != 0 || v <= 0 || v > 3600) {
                fprintf(stderr, PROG ": --%s '%s': seconds, 0 < S <= 3600\n",
                        c == O_WAIT ? "wait" : "idle", optarg);
                return 1;
            }
            *(c == O_WAIT ? &o->wait : &o->idle) = v;
            break;
        case O_COM_HEIGHT:
            if (ismpc_number_double(optarg, &v) != 0 || v <= 0 || v > 10) {
                fprintf(stderr, PROG ": --com-height '%s': metres, 0 < H <= 10\n", optarg);
                return 1;
            }
            o->com_height = v;
            break;
        case O_URDF:
            o->urdf_path = optarg;
            o->urdf_given = 1;
            break;
        case O_ROBOT:
            if (strcmp(optarg, "nao") && strcmp(optarg, "hrp4")) {
                fprintf(stderr, PROG ": --robot '%s': nao or hrp4\n", optarg);
                return 1;
            }
            o->robot = optarg;
            o->robot_given = 1;
            break;
        case O_OUT: o->out = optarg; break;
        case O_AT:
            if (parse_times(optarg, o) != 0) {
                fprintf(stderr, PROG ": --at '%s': a comma-separated list of at most %d times "
                                "in seconds\n", optarg, MAX_TIMES);
                return 1;
            }
            break;
        case O_STROBE:
            if (ismpc_number_double(optarg, &v) != 0 || v != floor(v) || v < 1 || v > MAX_STROBE) {
                fprintf(stderr, PROG ": --strobe '%s': a number of poses, 1..%d\n", optarg,
                        MAX_STROBE);
                return 1;
            }
            o->strobe_count = (int)v;
            break;
        case O_STROBE_INTERVAL:
            if (ismpc_number_double(optarg, &v) != 0 || v <= 0) {
                fprintf(stderr, PROG ": --strobe-interval '%s': seconds, > 0\n", optarg);
                return 1;
            }
            o->strobe_interval = v;
            break;
        case O_FROM:
        case O_TO:
            if (ismpc_number_double(optarg, &v) != 0) {
                fprintf(stderr, PROG ": --%s '%s': a time in seconds\n",
                        c == O_FROM ? "from" : "to", optarg);
                return 1;
            }
            *(c == O_FROM ? &o->from : &o->to) = v;
            break;
        case O_CAMERA:
            if (scene_view_parse(optarg, &o->view) != 0) {
                fprintf(stderr, PROG ": --camera '%s': side, top or three-quarter\n", optarg);
                return 1;
            }
            break;
        case O_SIZE:
            if (parse_size(optarg, &o->width, &o->height) != 0) {
                fprintf(stderr, PROG ": --size '%s': WxH, each 1..%d pixels\n", optarg,
                        RENDER_MAX_SIZE);
                return 1;
            }
            break;
        case O_SUPERSAMPLE:
            if (ismpc_number_double(optarg, &v) != 0 || v != floor(v) || v < 1 ||
                v > RENDER_MAX_SUPERSAMPLE) {
                fprintf(stderr, PROG ": --supersample '%s': 1..%d\n", optarg,
                        RENDER_MAX_SUPERSAMPLE);
                return 1;
            }
            o->supersample = (int)v;
            break;
        case O_COLLISION: o->collision = 1; break;
        case O_NO_PLAN: o->need_plan = 0; break;
        case O_NO_ROBOT: o->no_robot = 1; break;
        case O_PREFIX: o->prefix = optarg; break;
        case O_TORSO: o->torso_frame = optarg; break;
        case O_SOLES: {
            char *comma;
            if (strlen(optarg) >= sizeof soles || !(comma = strchr(optarg, ',')) ||
                comma == optarg || !comma[1]) {
                fprintf(stderr, PROG ": --sole-frames '%s': LEFT,RIGHT frame names\n", optarg);
                return 1;
            }
            strcpy(soles, optarg);
            soles[comma - optarg] = '\0';
            o->lsole_frame = soles;
            o->rsole_frame = soles + (comma - optarg) + 1;
            break;
        }
        case 'v': o->verbose = 1; break;
        case 'h': usage(stdout); return 2;
        default: usage(stderr); return 1;
        }
    }
    if (optind < argc) {
        fprintf(stderr, PROG ": unexpected argument '%s'\n", argv[optind]);
        return 1;
    }
    n_sources = !!o->log_path + live + !!o->csv_path;
    if (n_sources != 1) {
        fprintf(stderr, PROG ": %s\n", n_sources ? "--log, --live, --csv: one of them"
                                                   : "give the walk: --log, --live or --csv");
        return 1;
    }
    if (o->lcm_url && !live) {
        fprintf(stderr, PROG ": --lcm-url is for --live\n");
        return 1;
    }
    if ((o->steps_path || !isnan(o->com_height)) && !o->csv_path) {
        fprintf(stderr, PROG ": %s is for --csv\n", o->steps_path ? "--footsteps" : "--com-height");
        return 1;
    }
    if (o->csv_path && !o->steps_path && o->need_plan) {
        fprintf(stderr, PROG ": --csv: give its --footsteps CSV, or --no-plan\n");
        return 1;
    }
    if (!o->out) {
        fprintf(stderr, PROG ": --out is required (see --help)\n");
        return 1;
    }
    if (o->log_path) {
        o->kind = FROM_LOG;
        o->source = o->log_path;
    } else if (o->csv_path) {
        o->kind = FROM_CSV;
        o->source = o->csv_path;
        o->no_robot = 1;  /* an offline run has no joints */
    } else {
        o->kind = FROM_LIVE;
        o->source = o->lcm_url ? o->lcm_url
                    : getenv("LCM_DEFAULT_URL") ? getenv("LCM_DEFAULT_URL") : "LCM's default URL";
    }
    if (o->n_at == 0 && !o->strobe_count && o->strobe_interval == 0) {
        fprintf(stderr, PROG ": nothing to draw: give --at, --strobe or --strobe-interval\n");
        return 1;
    }
    if (o->strobe_count && o->strobe_interval > 0) {
        fprintf(stderr, PROG ": --strobe and --strobe-interval: one or the other\n");
        return 1;
    }
    if (ismpc_channel_prefix_check(o->prefix, ISMPC_CHANNEL_STATE, why, sizeof why) != 0) {
        fprintf(stderr, PROG ": --channel-prefix '%s': %s\n", o->prefix, why);
        return 1;
    }
    if (!o->urdf_path) {
        snprintf(urdf_buf, urdf_len, "%s/models/%s/%s.urdf", ISMPC_SOURCE_DIR, o->robot, o->robot);
        o->urdf_path = urdf_buf;
    }
    return 0;
}
