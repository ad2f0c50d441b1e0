/*
 * ismpc-cmd: publishes gait commands (ismpc_gait_command_t on <prefix>GAIT_CMD) for ismpcd.
 *
 * Three modes:
 * - one command (--vx/--vy/--omega/--mode): published, then repeated at --rate (wall clock) until
 *   SIGINT/SIGTERM or --duration, since ismpcd stops the robot when commands go stale; --once
 *   publishes it once.
 * - scenario (--scenario FILE): plays the file's `vel` and `pause` schedule in robot time, read
 *   from the states on <prefix>STATE (utime / 1e6 = seconds since the start). A command goes out
 *   when the active segment or pause changes, and every --heartbeat seconds of robot time. It
 *   carries up to 8 upcoming segments as preview; the preview stops at the next pause boundary,
 *   because the daemon learns of a pause (mode PAUSE) only when it starts, and after it the
 *   schedule applies again from the resume time (as in the offline runner). Before the first
 *   segment the command is zero velocity, mode WALK, with the preview. The program ends after
 *   the state at the duration or, as a simulator of the same scenario sends none there, after
 *   the last state before it (the next one, a state spacing later, would reach it).
 * - stdin (--stdin): one command per line, `vx vy omega [walk|stop|pause|step]`, published at
 *   once; the last valid one is repeated at --rate; EOF ends the program.
 *
 * Exit: 0 done (duration reached, end of the scenario, EOF, SIGINT/SIGTERM); 1 usage; 2 input or
 * init error (unreadable scenario, LCM unavailable, no state within --wait-timeout, a malformed
 * stdin line).
 */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <poll.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include "ismpc.h"
#include "ismpc_channels.h"
#include "ismpc_clock.h"
#include "ismpc_file.h"
#include "ismpc_gait_command_t.h"
#include "ismpc_lcm_open.h"
#include "ismpc_number.h"
#include "ismpc_robot_state_t.h"
#include "ismpc_signals.h"

#define PROG "ismpc-cmd"
#define PREVIEW_MAX 8         /* gait_command_t.seg_* */
#define STDIN_LINE_MAX 1024
#define ENCODE_BUF 1024       /* gait_command_t encodes to ~310 bytes; checked at start */

typedef enum { RUN_ONE_COMMAND, RUN_SCENARIO, RUN_STDIN } run_mode_t;

typedef struct {
    run_mode_t run;
    const char *lcm_url;
    const char *prefix;
    double vx, vy, omega;
    int8_t mode;
    int once;
    double rate_hz;
    double duration;     /* s wall, <= 0: until a signal */
    const char *scenario_path;
    double heartbeat;    /* s robot time */
    double wait_timeout; /* s wall */
    int quiet;
} options_t;

typedef struct {
    lcm_t *lcm;
    char channel[ISMPC_CHANNEL_MAX + 1];
    uint8_t buf[ENCODE_BUF];
    int64_t seq;
    int quiet;
} publisher_t;

typedef struct {
    publisher_t *pub;
    const ismpc_scenario_t *sc;
    char channel[ISMPC_CHANNEL_MAX + 1];
    double heartbeat;
    long states;          /* states received */
    double prev_t;        /* s robot time of the previous state */
    int done;             /* robot time reached the duration (or its last tick) */
    int published;        /* a command went out */
    int last_seg, last_pause;
    double last_pub_t;    /* s robot time of the last publication */
    long decode_errors;
} scenario_player_t;

static void usage(FILE *out)
{
    fprintf(out,
            "usage: ismpc-cmd [--vx V] [--vy V] [--omega W] [--mode walk|stop|pause|step]\n"
            "                 [--rate HZ] [--duration SEC | --once] [common options]\n"
            "       ismpc-cmd --scenario FILE [--heartbeat SEC] [--wait-timeout SEC] [common options]\n"
            "       ismpc-cmd --stdin [--rate HZ] [--duration SEC] [common options]\n"
            "Publishes gait commands (ismpc_gait_command_t) on <prefix>GAIT_CMD.\n"
            "One command: vx, vy (m/s), omega (rad/s), default 0, mode default walk; repeated at\n"
            "  --rate (wall clock, default 5 Hz) until SIGINT/SIGTERM or --duration (wall s);\n"
            "  --once publishes it once.\n"
            "Scenario: plays FILE's vel/pause lines in robot time (from <prefix>STATE), with a\n"
            "  preview of up to 8 segments; a command on every change and every --heartbeat s of\n"
            "  robot time (default 0.2); exits at the last state before the scenario's duration;\n"
            "  exit 2 if no state arrives for --wait-timeout s (wall, default 30).\n"
            "Stdin: lines 'vx vy omega [walk|stop|pause|step]' ('#' comments), each published at\n"
            "  once, the last repeated at --rate; EOF ends (exit 2 if a line was malformed).\n"
            "Common options:\n"
            "  -l, --lcm-url URL       LCM URL (default: LCM_DEFAULT_URL, else LCM's default)\n"
            "      --channel-prefix P  channel prefix (default ISMPC_)\n"
            "  -q, --quiet             no line per published change\n"
            "  -h, --help              this text\n"
            "Exit: 0 done, 1 usage, 2 input or init error.\n");
}

/* Milliseconds to wait for @p seconds (rounded up, capped), for poll(). */
static int wait_ms(double seconds)
{
    if (seconds <= 0.0)
        return 0;
    if (seconds > 1000.0)
        return 1000000;
    return (int)ceil(seconds * 1000.0);
}

static const char *mode_name(int8_t mode)
{
    switch (mode) {
    case ISMPC_GAIT_COMMAND_T_MODE_WALK: return "walk";
    case ISMPC_GAIT_COMMAND_T_MODE_STOP: return "stop";
    case ISMPC_GAIT_COMMAND_T_MODE_PAUSE: return "pause";
    case ISMPC_GAIT_COMMAND_T_MODE_STEP_IN_PLACE: return "step";
    default: return "?";
    }
}

/* @return the MODE_* constant for @p name, -1 if unknown. */
static int mode_from_name(const char *name)
{
    if (!strcmp(name, "walk"))
        return ISMPC_GAIT_COMMAND_T_MODE_WALK;
    if (!strcmp(name, "stop"))
        return ISMPC_GAIT_COMMAND_T_MODE_STOP;
    if (!strcmp(name, "pause"))
        return ISMPC_GAIT_COMMAND_T_MODE_PAUSE;
    if (!strcmp(name, "step"))
        return ISMPC_GAIT_COMMAND_T_MODE_STEP_IN_PLACE;
    return -1;
}

/* A finite number for an option; a bad one is a usage error naming the option. */
static int option_double(const char *opt, const char *text, double *out)
{
    if (ismpc_number_double(text, out) != 0) {
        fprintf(stderr, PROG ": --%s '%s': not a finite number\n", opt, text);
        return -1;
    }
    return 0;
}

static int option_positive(const char *opt, const char *text, double *out)
{
    if (option_double(opt, text, out) != 0)
        return -1;
    if (*out <= 0.0) {
        fprintf(stderr, PROG ": --%s '%s': must be > 0\n", opt, text);
        return -1;
    }
    return 0;
}

/* ---- publishing ----------------------------------------------------------------------------- */

static int publisher_init(publisher_t *p, const options_t *o)
{
    ismpc_channel_names_t names;
    char err[512];
    ismpc_gait_command_t probe;
    memset(&probe, 0, sizeof probe);
    if (ismpc_gait_command_t_encoded_size(&probe) > (int)sizeof p->buf) {
        fprintf(stderr, PROG ": internal: encode buffer too small for ismpc_gait_command_t\n");
        return -1;
    }
    ismpc_channel_names(&names, o->prefix);
    snprintf(p->channel, sizeof p->channel, "%s", names.gait_cmd);
    p->seq = 0;
    p->quiet = o->quiet;
    p->lcm = ismpc_lcm_open(o->lcm_url, err, sizeof err);
    if (!p->lcm) {
        fprintf(stderr, PROG ": %s\n", err);
        return -1;
    }
    return 0;
}

/* Stamp, encode into the preallocated buffer and publish @p cmd; print it if @p announce. */
static int publish(publisher_t *p, ismpc_gait_command_t *cmd, int announce, double robot_t)
{
    int n;
    cmd->utime = ismpc_clock_wall_us();
    cmd->seq = p->seq;
    n = ismpc_gait_command_t_encode(p->buf, 0, (int)sizeof p->buf, cmd);
    if (n < 0) {
        fprintf(stderr, PROG ": cannot encode the command (seq %lld)\n", (long long)cmd->seq);
        return -1;
    }
    if (lcm_publish(p->lcm, p->channel, p->buf, (unsigned)n) != 0) {
        fprintf(stderr, PROG ": publishing on %s failed (seq %lld)\n", p->channel,
                (long long)cmd->seq);
        return -1;
    }
    p->seq++;
    if (announce && !p->quiet) {
        if (robot_t >= 0.0)
            printf("%s: t %.3f s: ", p->channel, robot_t);
        else
            printf("%s: ", p->channel);
        printf("seq %lld %s vx %g vy %g omega %g", (long long)cmd->seq, mode_name(cmd->mode),
               cmd->vx, cmd->vy, cmd->omega);
        if (cmd->num_segments > 0)
            printf(" (+%d preview, next in %.3f s)", (int)cmd->num_segments, cmd->seg_start[0]);
        printf("\n");
        fflush(stdout);
    }
    return 0;
}

static void make_command(ismpc_gait_command_t *cmd, int8_t mode, double vx, double vy, double omega)
{
    memset(cmd, 0, sizeof *cmd);
    cmd->mode = mode;
    cmd->vx = vx;
    cmd->vy = vy;
    cmd->omega = omega;
    cmd->num_segments = 0;
}

/* ---- one command ---------------------------------------------------------------------------- */

/* Repeat @p cmd every 1/rate s until a signal or @p t_end (monotonic s, <= 0: none). */
static int repeat_until(publisher_t *p, ismpc_gait_command_t *cmd, double rate_hz, double t_end,
                        double *next)
{
    const double period = 1.0 / rate_hz;
    while (!ismpc_signals_stop_requested()) {
        const double now = ismpc_clock_mono_s();
        double until;
        if (t_end > 0.0 && now >= t_end)
            break;
        if (now >= *next) {
            if (publish(p, cmd, 0, -1.0) != 0)
                return -1;
            *next += period;
            if (*next < now) /* suspended or overloaded: no burst of catch-up publications */
                *next = now + period;
            continue;
        }
        until = *next;
        if (t_end > 0.0 && t_end < until)
            until = t_end;
        if (poll(NULL, 0, wait_ms(until - now)) < 0 && errno != EINTR) {
            fprintf(stderr, PROG ": poll: %s\n", strerror(errno));
            return -1;
        }
    }
    return 0;
}

static int run_one_command(publisher_t *p, const options_t *o)
{
    ismpc_gait_command_t cmd;
    const double t0 = ismpc_clock_mono_s();
    double next = t0 + 1.0 / o->rate_hz;
    make_command(&cmd, o->mode, o->vx, o->vy, o->omega);
    if (publish(p, &cmd, 1, -1.0) != 0)
        return 2;
    if (o->once)
        return 0;
    return repeat_until(p, &cmd, o->rate_hz, o->duration > 0.0 ? t0 + o->duration : 0.0, &next) == 0
               ? 0
               : 2;
}

/* ---- stdin ---------------------------------------------------------------------------------- */

/* Parse one stdin line into @p cmd. @return 1 command, 0 blank/comment, -1 malformed (message
 * in @p err). */
static int parse_stdin_line(char *line, ismpc_gait_command_t *cmd, char *err, size_t errlen)
{
    static const char *names[3] = {"vx", "vy", "omega"};
    char *tok[5], *save = NULL, *hash = strchr(line, '#');
    double v[3];
    int n = 0, i, mode = ISMPC_GAIT_COMMAND_T_MODE_WALK;
    if (hash)
        *hash = '\0';
    for (tok[n] = strtok_r(line, " \t\r\n", &save); tok[n] && n < 4;
         tok[n] = strtok_r(NULL, " \t\r\n", &save))
        n++;
    if (n == 0)
        return 0;
    if (n < 3 || tok[n]) {
        snprintf(err, errlen, "expected 'vx vy omega [walk|stop|pause|step]', got %s",
                 n == 1 ? "1 field" : n == 2 ? "2 fields" : "more than 4 fields");
        return -1;
    }
    for (i = 0; i < 3; i++) {
        if (ismpc_number_double(tok[i], &v[i]) != 0) {
            snprintf(err, errlen, "%s '%s' is not a finite number", names[i], tok[i]);
            return -1;
        }
    }
    if (n == 4 && (mode = mode_from_name(tok[3])) < 0) {
        snprintf(err, errlen, "unknown mode '%s' (walk, stop, pause, step)", tok[3]);
        return -1;
    }
    make_command(cmd, (int8_t)mode, v[0], v[1], v[2]);
    return 1;
}

typedef struct {
    char line[STDIN_LINE_MAX];
    size_t len;
    int overlong;   /* the current line passed STDIN_LINE_MAX: dropped up to its newline */
    long line_no;
    int bad_lines;
    int have_cmd;
    ismpc_gait_command_t cmd;
} stdin_reader_t;

/* Handle one complete line: publish it, or report it. */
static int stdin_line(stdin_reader_t *r, publisher_t *p, double *next, double period)
{
    char err[256];
    ismpc_gait_command_t cmd;
    int got;
    r->line_no++;
    if (r->overlong) {
        fprintf(stderr, "stdin:%ld: line longer than %d characters, skipped\n", r->line_no,
                STDIN_LINE_MAX - 1);
        r->bad_lines++;
        r->overlong = 0;
        r->len = 0;
        return 0;
    }
    r->line[r->len] = '\0';
    r->len = 0;
    got = parse_stdin_line(r->line, &cmd, err, sizeof err);
    if (got < 0) {
        fprintf(stderr, "stdin:%ld: %s; skipped%s\n", r->line_no, err,
                r->have_cmd ? " (the last valid command stays)" : "");
        r->bad_lines++;
        return 0;
    }
    if (got == 0)
        return 0;
    r->cmd = cmd;
    r->have_cmd = 1;
    *next = ismpc_clock_mono_s() + period;
    return publish(p, &r->cmd, 1, -1.0);
}

static int run_stdin(publisher_t *p, const options_t *o)
{
    static stdin_reader_t r;
    const double period = 1.0 / o->rate_hz;
    const double t_end = o->duration > 0.0 ? ismpc_clock_mono_s() + o->duration : 0.0;
    double next = 0.0;
    int eof = 0;
    memset(&r, 0, sizeof r);
    while (!ismpc_signals_stop_requested() && !eof) {
        struct pollfd pfd;
        const double now = ismpc_clock_mono_s();
        double until = 1e300;
        char chunk[4096];
        ssize_t got, i;
        if (t_end > 0.0 && now >= t_end)
            break;
        if (r.have_cmd && now >= next) {
            if (publish(p, &r.cmd, 0, -1.0) != 0)
                return 2;
            next += period;
            if (next < now)
                next = now + period;
            continue;
        }
        if (r.have_cmd)
            until = next;
        if (t_end > 0.0 && t_end < until)
            until = t_end;
        pfd.fd = STDIN_FILENO;
        pfd.events = POLLIN;
        pfd.revents = 0;
        if (poll(&pfd, 1, until < 1e299 ? wait_ms(until - now) : -1) < 0) {
            if (errno == EINTR)
                continue;
            fprintf(stderr, PROG ": poll on stdin: %s\n", strerror(errno));
            return 2;
        }
        if (!(pfd.revents & (POLLIN | POLLHUP | POLLERR)))
            continue;
        got = read(STDIN_FILENO, chunk, sizeof chunk);
        if (got < 0) {
            if (errno == EINTR || errno == EAGAIN)
                continue;
            fprintf(stderr, PROG ": reading stdin: %s\n", strerror(errno));
            return 2;
        }
        if (got == 0) {
            eof = 1;
            if (r.len > 0 || r.overlong) /* a last line without a newline */
                if (stdin_line(&r, p, &next, period) != 0)
                    return 2;
            break;
        }
        for (i = 0; i < got; i++) {
            if (chunk[i] == '\n') {
                if (stdin_line(&r, p, &next, period) != 0)
                    return 2;
            } else if (r.len + 1 < sizeof r.line) {
                r.line[r.len++] = chunk[i];
            } else {
                r.overlong = 1;
            }
        }
    }
    return r.bad_lines ? 2 : 0;
}

/* ---- scenario playback ---------------------------------------------------------------------- */

/* Index of the `vel` segment active at @p t (-1 before the first). */
static int active_segment(const ismpc_scenario_t *sc, double t)
{
    int i, k = -1;
    for (i = 0; i < sc->n_vel; i++)
        if (sc->vel[i].t <= t)
            k = i;
    return k;
}

/* Index of the pause interval holding @p t (-1 if none). */
static int active_pause(const ismpc_scenario_t *sc, double t)
{
    int j;
    for (j = 0; j < sc->n_pause; j++)
        if (t >= sc->pause[j].t_start && t < sc->pause[j].t_end)
            return j;
    return -1;
}

/* The command at robot time @p t: the active segment (mode PAUSE inside a pause) with the next
 * segments as preview, up to the next pause boundary. */
static void scenario_command(const ismpc_scenario_t *sc, double t, int seg, int pause,
                             ismpc_gait_command_t *cmd)
{
    double boundary = pause >= 0 ? sc->pause[pause].t_end : INFINITY;
    int i, j;
    if (pause < 0)
        for (j = 0; j < sc->n_pause; j++)
            if (sc->pause[j].t_start > t && sc->pause[j].t_start < boundary)
                boundary = sc->pause[j].t_start;
    if (seg >= 0)
        make_command(cmd, pause >= 0 ? ISMPC_GAIT_COMMAND_T_MODE_PAUSE : ISMPC_GAIT_COMMAND_T_MODE_WALK,
                     sc->vel[seg].vx, sc->vel[seg].vy, sc->vel[seg].omega);
    else
        make_command(cmd, pause >= 0 ? ISMPC_GAIT_COMMAND_T_MODE_PAUSE : ISMPC_GAIT_COMMAND_T_MODE_WALK,
                     0.0, 0.0, 0.0);
    /* segment start times increase strictly (the parser checks it) and are > t */
    for (i = seg + 1; i < sc->n_vel && cmd->num_segments < PREVIEW_MAX; i++) {
        const int k = cmd->num_segments;
        if (sc->vel[i].t >= boundary)
            break;
        cmd->seg_start[k] = sc->vel[i].t - t;
        cmd->seg_vx[k] = sc->vel[i].vx;
        cmd->seg_vy[k] = sc->vel[i].vy;
        cmd->seg_omega[k] = sc->vel[i].omega;
        cmd->num_segments++;
    }
}

static void on_state(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    scenario_player_t *pl = user;
    ismpc_robot_state_t s;
    ismpc_gait_command_t cmd;
    double t;
    int seg, pause, changed;
    if (pl->done)
        return;
    /* robot_state_t is fixed-size: decoding allocates nothing */
    if (ismpc_robot_state_t_decode(rbuf->data, 0, (int)rbuf->data_size, &s) != (int)rbuf->data_size) {
        if (pl->decode_errors++ == 0)
            fprintf(stderr, PROG ": %s: undecodable message (%u bytes) ignored; further ones are "
                            "counted\n", channel, rbuf->data_size);
        return;
    }
    t = (double)s.utime / 1e6;
    if (t >= pl->sc->duration) {
        pl->done = 1;
        return;
    }
    /* a simulator running the same scenario sends no state at t = duration: this one is its
     * last tick when the next one, a state spacing later, would reach the duration */
    if (pl->states > 0 && t > pl->prev_t && 2.0 * t - pl->prev_t >= pl->sc->duration - 0.5e-6)
        pl->done = 1;
    pl->states++;
    pl->prev_t = t;
    seg = active_segment(pl->sc, t);
    pause = active_pause(pl->sc, t);
    changed = !pl->published || seg != pl->last_seg || pause != pl->last_pause;
    /* robot time going back (a simulation reset) restarts the heartbeat too; robot time comes
     * in us: half a us of slack keeps t = 0.61 - 0.41 from missing a 0.2 s heartbeat */
    if (!changed && t - pl->last_pub_t < pl->heartbeat - 0.5e-6 && t >= pl->last_pub_t)
        return;
    scenario_command(pl->sc, t, seg, pause, &cmd);
    if (publish(pl->pub, &cmd, changed, t) != 0) {
        ismpc_signals_request_stop(); /* ends the loop as a signal would */
        return;
    }
    pl->published = 1;
    pl->last_seg = seg;
    pl->last_pause = pause;
    pl->last_pub_t = t;
}

/* Read and check the scenario before anything touches the bus. @return 0 on success. */
static int load_scenario(ismpc_scenario_t *sc, const char *path)
{
    char err[512];
    char *text = ismpc_file_read_text(path, 0, err, sizeof err);
    if (!text) {
        fprintf(stderr, PROG ": --scenario %s\n", err);
        return -1;
    }
    if (ismpc_scenario_parse(sc, text, path, err, sizeof err) != ISMPC_OK) {
        fprintf(stderr, PROG ": %s\n", err);
        free(text);
        return -1;
    }
    free(text);
    if (sc->n_vel == 0) {
        fprintf(stderr, PROG ": %s: no 'vel' lines: explicit footsteps cannot be sent as gait "
                        "commands\n", path);
        return -1;
    }
    return 0;
}

static int run_scenario(publisher_t *p, const options_t *o, const ismpc_scenario_t *sc)
{
    scenario_player_t pl;
    ismpc_channel_names_t names;
    lcm_subscription_t *sub;
    double last_rx;
    int fd;
    memset(&pl, 0, sizeof pl);
    pl.pub = p;
    pl.sc = sc;
    pl.heartbeat = o->heartbeat;
    ismpc_channel_names(&names, o->prefix);
    snprintf(pl.channel, sizeof pl.channel, "%s", names.state);
    sub = lcm_subscribe(p->lcm, pl.channel, on_state, &pl);
    if (!sub) {
        fprintf(stderr, PROG ": cannot subscribe to %s\n", pl.channel);
        return 2;
    }
    fd = lcm_get_fileno(p->lcm);
    last_rx = ismpc_clock_mono_s();
    while (!ismpc_signals_stop_requested() && !pl.done) {
        struct pollfd pfd;
        const double now = ismpc_clock_mono_s();
        int r;
        if (now - last_rx >= o->wait_timeout) {
            fprintf(stderr, PROG ": no robot state on %s for %g s (--wait-timeout)%s\n", pl.channel,
                    o->wait_timeout, pl.states ? "" : ": is the simulator or robot running?");
            return 2;
        }
        pfd.fd = fd;
        pfd.events = POLLIN;
        pfd.revents = 0;
        r = poll(&pfd, 1, wait_ms(o->wait_timeout - (now - last_rx)));
        if (r < 0 && errno != EINTR) {
            fprintf(stderr, PROG ": poll: %s\n", strerror(errno));
            return 2;
        }
        if (r > 0 && (pfd.revents & POLLIN)) {
            const long before = pl.states;
            if (lcm_handle(p->lcm) != 0) {
                fprintf(stderr, PROG ": lcm_handle failed\n");
                return 2;
            }
            if (pl.states != before)
                last_rx = ismpc_clock_mono_s();
        }
    }
    if (pl.decode_errors > 1)
        fprintf(stderr, PROG ": %s: %ld undecodable messages ignored\n", pl.channel, pl.decode_errors);
    lcm_unsubscribe(p->lcm, sub);
    return 0;
}

/* ---- options -------------------------------------------------------------------------------- */

enum {
    OPT_VX = 1000, OPT_VY, OPT_OMEGA, OPT_MODE, OPT_RATE, OPT_DURATION, OPT_ONCE, OPT_SCENARIO,
    OPT_HEARTBEAT, OPT_WAIT_TIMEOUT, OPT_STDIN, OPT_PREFIX, OPT_COUNT
};

static int parse_args(int argc, char **argv, options_t *o)
{
    char why[128];
    static const struct option longopts[] = {
        {"vx", required_argument, NULL, OPT_VX},
        {"vy", required_argument, NULL, OPT_VY},
        {"omega", required_argument, NULL, OPT_OMEGA},
        {"mode", required_argument, NULL, OPT_MODE},
        {"rate", required_argument, NULL, OPT_RATE},
        {"duration", required_argument, NULL, OPT_DURATION},
        {"once", no_argument, NULL, OPT_ONCE},
        {"scenario", required_argument, NULL, OPT_SCENARIO},
        {"heartbeat", required_argument, NULL, OPT_HEARTBEAT},
        {"wait-timeout", required_argument, NULL, OPT_WAIT_TIMEOUT},
        {"stdin", no_argument, NULL, OPT_STDIN},
        {"channel-prefix", required_argument, NULL, OPT_PREFIX},
        {"lcm-url", required_argument, NULL, 'l'},
        {"quiet", no_argument, NULL, 'q'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    /* which mode each option belongs to: 1 one command, 2 scenario, 4 stdin */
    static const struct {
        int opt;
        const char *name;
        int modes;
    } scope[] = {{OPT_VX, "vx", 1},           {OPT_VY, "vy", 1},
                 {OPT_OMEGA, "omega", 1},     {OPT_MODE, "mode", 1},
                 {OPT_ONCE, "once", 1},       {OPT_RATE, "rate", 1 | 4},
                 {OPT_DURATION, "duration", 1 | 4},
                 {OPT_HEARTBEAT, "heartbeat", 2}, {OPT_WAIT_TIMEOUT, "wait-timeout", 2}};
    int seen[OPT_COUNT] = {0};
    int c, m, i;
    memset(o, 0, sizeof *o);
    o->run = RUN_ONE_COMMAND;
    o->prefix = ISMPC_CHANNEL_PREFIX_DEFAULT;
    o->mode = ISMPC_GAIT_COMMAND_T_MODE_WALK;
    o->rate_hz = 5.0;
    o->heartbeat = 0.2;
    o->wait_timeout = 30.0;
    while ((c = getopt_long(argc, argv, "l:qh", longopts, NULL)) != -1) {
        if (c >= OPT_VX && c < OPT_COUNT)
            seen[c] = 1;
        switch (c) {
        case OPT_VX: if (option_double("vx", optarg, &o->vx) != 0) return -1; break;
        case OPT_VY: if (option_double("vy", optarg, &o->vy) != 0) return -1; break;
        case OPT_OMEGA: if (option_double("omega", optarg, &o->omega) != 0) return -1; break;
        case OPT_MODE:
            if ((m = mode_from_name(optarg)) < 0) {
                fprintf(stderr, PROG ": --mode '%s': unknown (walk, stop, pause, step)\n", optarg);
                return -1;
            }
            o->mode = (int8_t)m;
            break;
        case OPT_RATE:
            if (option_positive("rate", optarg, &o->rate_hz) != 0)
                return -1;
            if (o->rate_hz > 1000.0) {
                fprintf(stderr, PROG ": --rate '%s': at most 1000 Hz\n", optarg);
                return -1;
            }
            break;
        case OPT_DURATION: if (option_positive("duration", optarg, &o->duration) != 0) return -1; break;
        case OPT_ONCE: o->once = 1; break;
        case OPT_SCENARIO: o->scenario_path = optarg; break;
        case OPT_HEARTBEAT: if (option_positive("heartbeat", optarg, &o->heartbeat) != 0) return -1; break;
        case OPT_WAIT_TIMEOUT:
            if (option_positive("wait-timeout", optarg, &o->wait_timeout) != 0)
                return -1;
            break;
        case OPT_STDIN: break;
        case OPT_PREFIX:
            if (ismpc_channel_prefix_check(optarg, ISMPC_CHANNEL_GAIT_CMD, why, sizeof why) != 0) {
                fprintf(stderr, PROG ": --channel-prefix '%s': %s\n", optarg, why);
                return -1;
            }
            o->prefix = optarg;
            break;
        case 'l': o->lcm_url = optarg; break;
        case 'q': o->quiet = 1; break;
        case 'h': usage(stdout); exit(0);
        default: usage(stderr); return -1;
        }
    }
    if (optind < argc) {
        fprintf(stderr, PROG ": unexpected argument '%s'\n", argv[optind]);
        usage(stderr);
        return -1;
    }
    if (seen[OPT_SCENARIO] && seen[OPT_STDIN]) {
        fprintf(stderr, PROG ": --scenario and --stdin exclude each other\n");
        return -1;
    }
    o->run = seen[OPT_SCENARIO] ? RUN_SCENARIO : seen[OPT_STDIN] ? RUN_STDIN : RUN_ONE_COMMAND;
    m = o->run == RUN_ONE_COMMAND ? 1 : o->run == RUN_SCENARIO ? 2 : 4;
    for (i = 0; i < (int)(sizeof scope / sizeof scope[0]); i++) {
        if (seen[scope[i].opt] && !(scope[i].modes & m)) {
            fprintf(stderr, PROG ": --%s does not apply to the %s mode\n", scope[i].name,
                    o->run == RUN_SCENARIO ? "--scenario" : o->run == RUN_STDIN ? "--stdin"
                                                                                 : "one-command");
            return -1;
        }
    }
    if (o->once && seen[OPT_DURATION]) {
        fprintf(stderr, PROG ": --once and --duration exclude each other\n");
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    static publisher_t pub;
    static ismpc_scenario_t sc;
    options_t opt;
    int rc;
    if (parse_args(argc, argv, &opt) != 0)
        return 1;
    ismpc_signals_catch_stop(); /* poll() returns EINTR and the loops see the flag */
    if (opt.run == RUN_SCENARIO && load_scenario(&sc, opt.scenario_path) != 0)
        return 2;
    if (publisher_init(&pub, &opt) != 0)
        return 2;
    switch (opt.run) {
    case RUN_SCENARIO: rc = run_scenario(&pub, &opt, &sc); break;
    case RUN_STDIN: rc = run_stdin(&pub, &opt); break;
    default: rc = run_one_command(&pub, &opt); break;
    }
    lcm_destroy(pub.lcm);
    return rc;
}
