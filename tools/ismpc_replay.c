/*
 * ismpc-replay: feeds a recorded log's robot states and gait commands to a fresh ismpcd in
 * lockstep and compares the plans it answers with the recorded ones, bit for bit.
 *
 * The log is read once into memory: states (<prefix>STATE), commands (<prefix>GAIT_CMD) and
 * plans (<prefix>PLAN). ismpcd is started as `PATH --lockstep --robot R [--config F] --lcm-url
 * URL --channel-prefix P EXTRA...`; once it reports READY on <prefix>STATUS_ISMPCD, each recorded
 * state is replayed in log order: first every recorded command with seq <= the cmd_seq of the
 * recorded plan answering that state (matched by state_seq) not yet sent, in log order; then the
 * state (the recorded bytes, unchanged); then the fresh plan with that state_seq is awaited and
 * compared field by field with the recorded one. Every field must be bit-identical except seq (a
 * publisher counter) and the timings qp_us and tick_us.
 *
 * Run it inside tools/netns-run: it talks to ismpcd over LCM_DEFAULT_URL (or --lcm-url).
 * Exit: 0 all plans identical; 3 some differ; 1 usage; 2 errors (unreadable log, no states or
 * plans in it, ismpcd not starting or not answering, LCM unavailable).
 */
#include <errno.h>
#include <getopt.h>
#include <libgen.h>
#include <limits.h>
#include <poll.h>
#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <lcm/eventlog.h>
#include <lcm/lcm.h>

#include "ismpc_array.h"
#include "ismpc_channels.h"
#include "ismpc_clock.h"
#include "ismpc_gait_command_t.h"
#include "ismpc_lcm_open.h"
#include "ismpc_number.h"
#include "ismpc_plan_t.h"
#include "ismpc_robot_state_t.h"
#include "ismpc_signals.h"
#include "ismpc_status_t.h"

#define PROG "replay"
#define READY_TIMEOUT_MS 10000   /* ismpcd start-up, at least */
#define STOP_TIMEOUT_MS 5000     /* SIGTERM, then SIGKILL */
#define MAX_SKIP_REPORTS 10

typedef struct {
    const char *log_path;
    const char *ismpcd_path;
    const char *robot;
    const char *config;
    const char *prefix;
    const char *lcm_url;
    int timeout_ms;
    int verbose;
    char **extra;   /* arguments after `--`, passed to ismpcd */
    int n_extra;
} options_t;

/* A recorded state or command: its bytes as logged, republished unchanged. */
typedef struct {
    long event;
    int64_t seq;
    int64_t utime;
    void *data;
    unsigned size;
} raw_msg_t;

typedef struct {
    raw_msg_t *states;
    size_t n_states, cap_states;
    raw_msg_t *cmds;
    size_t n_cmds, cap_cmds;
    ismpc_plan_t *plans;
    size_t n_plans, cap_plans;
    size_t *by_state_seq;   /* plan indices sorted by (state_seq, log order) */
    unsigned char *plan_used;
    long undecodable;
} recording_t;

/* The live side: ismpcd's answers. */
typedef struct {
    pid_t child;
    int ready;
    int other_ready_reported;
    int64_t waiting_seq;    /* state_seq of the plan awaited */
    int have_plan;
    ismpc_plan_t plan;
    long unexpected_plans;
    long undecodable;
} live_t;

/* The fields of ismpc_plan_t compared, in declaration order; a unit check at start-up makes sure
 * the table covers the whole type (see check_field_table()). */
typedef enum { F_I8, F_I32, F_I64, F_F64 } field_type_t;

typedef struct {
    const char *name;
    size_t offset;
    int count;
    field_type_t type;
    int compared; /* 0: present in the type but exempt (counter, timings) */
} field_t;

#define PLAN_FIELD(f, type, count, compared) {#f, offsetof(ismpc_plan_t, f), count, type, compared}

static const field_t plan_fields[] = {
    PLAN_FIELD(utime, F_I64, 1, 1),
    PLAN_FIELD(seq, F_I64, 1, 0),          /* the publisher's counter */
    PLAN_FIELD(state_seq, F_I64, 1, 1),
    PLAN_FIELD(state_utime, F_I64, 1, 1),
    PLAN_FIELD(cmd_seq, F_I64, 1, 1),
    PLAN_FIELD(gait_mode, F_I8, 1, 1),
    PLAN_FIELD(stopping, F_I8, 1, 1),
    PLAN_FIELD(qp_status, F_I8, 1, 1),
    PLAN_FIELD(fallback, F_I8, 1, 1),
    PLAN_FIELD(qp_iterations, F_I32, 1, 1),
    PLAN_FIELD(qp_us, F_F64, 1, 0),        /* timing */
    PLAN_FIELD(tick_us, F_F64, 1, 0),      /* timing */
    PLAN_FIELD(feasibility_margin, F_F64, 1, 1),
    PLAN_FIELD(pullback_dcm, F_F64, 1, 1),
    PLAN_FIELD(com_pos, F_F64, 3, 1),
    PLAN_FIELD(com_vel, F_F64, 3, 1),
    PLAN_FIELD(com_acc, F_F64, 3, 1),
    PLAN_FIELD(zmp, F_F64, 3, 1),
    PLAN_FIELD(zmp_vel, F_F64, 3, 1),
    PLAN_FIELD(support, F_I8, 1, 1),
    PLAN_FIELD(swing_foot, F_I8, 1, 1),
    PLAN_FIELD(lfoot_pos, F_F64, 3, 1),
    PLAN_FIELD(lfoot_vel, F_F64, 3, 1),
    PLAN_FIELD(lfoot_yaw, F_F64, 1, 1),
    PLAN_FIELD(lfoot_yaw_rate, F_F64, 1, 1),
    PLAN_FIELD(rfoot_pos, F_F64, 3, 1),
    PLAN_FIELD(rfoot_vel, F_F64, 3, 1),
    PLAN_FIELD(rfoot_yaw, F_F64, 1, 1),
    PLAN_FIELD(rfoot_yaw_rate, F_F64, 1, 1),
    PLAN_FIELD(torso_yaw, F_F64, 1, 1),
    PLAN_FIELD(num_steps, F_I32, 1, 1),
    PLAN_FIELD(step_foot, F_I8, 16, 1),
    PLAN_FIELD(step_x, F_F64, 16, 1),
    PLAN_FIELD(step_y, F_F64, 16, 1),
    PLAN_FIELD(step_theta, F_F64, 16, 1),
    PLAN_FIELD(step_t_land, F_F64, 16, 1),
    PLAN_FIELD(step_t_ss, F_F64, 16, 1),
};
#define N_PLAN_FIELDS (sizeof plan_fields / sizeof plan_fields[0])

static void usage(FILE *out)
{
    fprintf(out,
            "usage: ismpc-replay LOG [--ismpcd PATH] [--robot nao|hrp4] [--config FILE]\n"
            "                    [--channel-prefix P] [--timeout-ms N] [-l URL] [-v]\n"
            "                    [-- EXTRA ISMPCD ARGS]\n"
            "Feeds LOG's robot states and gait commands to a fresh ismpcd in lockstep and compares\n"
            "its plans with the recorded ones: every field bit-identical except seq, qp_us, tick_us.\n"
            "  --ismpcd PATH       gait daemon (default: ismpcd next to this program)\n"
            "  --robot R           passed to ismpcd (default nao)\n"
            "  --config FILE       passed to ismpcd\n"
            "  --channel-prefix P  channel prefix in the log and on the bus (default ISMPC_)\n"
            "  --timeout-ms N      wait for each plan at most N ms (default 2000)\n"
            "  -l, --lcm-url URL   LCM URL of the live bus (default: LCM_DEFAULT_URL, else LCM's)\n"
            "  -v, --verbose       report the first differing field of every differing plan\n"
            "  -h, --help          this text\n"
            "Run it inside tools/netns-run. Exit: 0 all identical, 3 some plans differ, 1 usage,\n"
            "2 error (log unreadable or without states/plans, ismpcd not starting or answering).\n");
}

/* ---- the field table ------------------------------------------------------------------------ */

static size_t field_type_size(field_type_t t)
{
    switch (t) {
    case F_I8: return 1;
    case F_I32: return 4;
    default: return 8;
    }
}

/* The table must list every field of ismpc_plan_t: LCM encodes a fixed-size type as the 8-byte
 * fingerprint followed by each field's elements, so the sizes must add up to the encoded size. */
static int check_field_table(void)
{
    ismpc_plan_t probe;
    size_t i, bytes = 8;
    memset(&probe, 0, sizeof probe);
    for (i = 0; i < N_PLAN_FIELDS; i++)
        bytes += field_type_size(plan_fields[i].type) * (size_t)plan_fields[i].count;
    if ((int)bytes != ismpc_plan_t_encoded_size(&probe)) {
        fprintf(stderr, PROG ": internal: the field table covers %zu bytes of ismpc_plan_t, which "
                        "encodes to %d: update plan_fields[] in tools/ismpc_replay.c\n",
                bytes, ismpc_plan_t_encoded_size(&probe));
        return -1;
    }
    return 0;
}

static void format_element(char *out, size_t len, const void *p, field_type_t t)
{
    int8_t i8;
    int32_t i32;
    int64_t i64;
    double d;
    switch (t) {
    case F_I8: memcpy(&i8, p, 1); snprintf(out, len, "%d", (int)i8); break;
    case F_I32: memcpy(&i32, p, 4); snprintf(out, len, "%ld", (long)i32); break;
    case F_I64: memcpy(&i64, p, 8); snprintf(out, len, "%lld", (long long)i64); break;
    default: memcpy(&d, p, 8); snprintf(out, len, "%.17g", d); break;
    }
}

/* Compare two plans. @return the number of differing elements; the first one's description in
 * @p what ("field NAME[i]: recorded X, replayed Y"). */
static long compare_plans(const ismpc_plan_t *rec, const ismpc_plan_t *live, char *what, size_t len)
{
    const unsigned char *a = (const unsigned char *)rec, *b = (const unsigned char *)live;
    long diffs = 0;
    size_t i;
    int k;
    for (i = 0; i < N_PLAN_FIELDS; i++) {
        const field_t *f = &plan_fields[i];
        const size_t es = field_type_size(f->type);
        if (!f->compared)
            continue;
        for (k = 0; k < f->count; k++) {
            const size_t off = f->offset + (size_t)k * es;
            char x[40], y[40], name[64];
            if (memcmp(a + off, b + off, es) == 0)
                continue;
            if (diffs++ > 0)
                continue;
            format_element(x, sizeof x, a + off, f->type);
            format_element(y, sizeof y, b + off, f->type);
            if (f->count > 1)
                snprintf(name, sizeof name, "%s[%d]", f->name, k);
            else
                snprintf(name, sizeof name, "%s", f->name);
            snprintf(what, len, "field %s: recorded %s, replayed %s", name, x, y);
        }
    }
    return diffs;
}

/* ---- reading the log ------------------------------------------------------------------------ */

static int keep_raw(raw_msg_t **array, size_t *n, size_t *cap, const lcm_eventlog_event_t *ev,
                    int64_t seq, int64_t utime)
{
    raw_msg_t *m;
    if (ismpc_array_grow((void **)array, cap, *n, sizeof **array) != 0)
        return -1;
    m = &(*array)[*n];
    m->event = (long)ev->eventnum;
    m->seq = seq;
    m->utime = utime;
    m->size = (unsigned)ev->datalen;
    m->data = malloc(ev->datalen ? ev->datalen : 1);
    if (!m->data)
        return -1;
    memcpy(m->data, ev->data, ev->datalen);
    (*n)++;
    return 0;
}

/* qsort() takes no context: the plans being indexed, set just before the call */
static const ismpc_plan_t *g_sort_plans;

static int cmp_plan_index(const void *pa, const void *pb)
{
    const size_t a = *(const size_t *)pa, b = *(const size_t *)pb;
    const int64_t sa = g_sort_plans[a].state_seq, sb = g_sort_plans[b].state_seq;
    if (sa != sb)
        return sa < sb ? -1 : 1;
    return a < b ? -1 : a > b ? 1 : 0;
}

static void report_undecodable(const char *path, const lcm_eventlog_event_t *ev, const char *type)
{
    fprintf(stderr, PROG ": %s: event %lld on %s: cannot decode %d bytes as %s, skipped\n", path,
            (long long)ev->eventnum, ev->channel, (int)ev->datalen, type);
}

static int read_log(const options_t *o, recording_t *r)
{
    ismpc_channel_names_t ch;
    lcm_eventlog_t *log;
    lcm_eventlog_event_t *ev;
    size_t i;
    ismpc_channel_names(&ch, o->prefix);
    memset(r, 0, sizeof *r);
    errno = 0;
    log = lcm_eventlog_create(o->log_path, "r");
    if (!log) {
        fprintf(stderr, PROG ": %s: cannot open the log: %s\n", o->log_path,
                errno ? strerror(errno) : "unknown error");
        return -1;
    }
    while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
        const int len = (int)ev->datalen;
        int bad = 0, oom = 0;
        if (!strcmp(ev->channel, ch.state)) {
            ismpc_robot_state_t s;
            if (ismpc_robot_state_t_decode(ev->data, 0, len, &s) != len) {
                report_undecodable(o->log_path, ev, "ismpc_robot_state_t");
                bad = 1;
            } else {
                oom = keep_raw(&r->states, &r->n_states, &r->cap_states, ev, s.seq, s.utime);
            }
        } else if (!strcmp(ev->channel, ch.gait_cmd)) {
            ismpc_gait_command_t c;
            if (ismpc_gait_command_t_decode(ev->data, 0, len, &c) != len) {
                report_undecodable(o->log_path, ev, "ismpc_gait_command_t");
                bad = 1;
            } else {
                oom = keep_raw(&r->cmds, &r->n_cmds, &r->cap_cmds, ev, c.seq, c.utime);
            }
        } else if (!strcmp(ev->channel, ch.plan)) {
            if (ismpc_array_grow((void **)&r->plans, &r->cap_plans, r->n_plans, sizeof *r->plans) != 0) {
                oom = 1;
            } else if (ismpc_plan_t_decode(ev->data, 0, len, &r->plans[r->n_plans]) != len) {
                report_undecodable(o->log_path, ev, "ismpc_plan_t");
                bad = 1;
            } else {
                r->n_plans++;
            }
        }
        r->undecodable += bad;
        lcm_eventlog_free_event(ev);
        if (oom) {
            fprintf(stderr, PROG ": %s: out of memory reading the log\n", o->log_path);
            lcm_eventlog_destroy(log);
            return -1;
        }
    }
    lcm_eventlog_destroy(log);
    if (r->n_states == 0 || r->n_plans == 0) {
        fprintf(stderr, PROG ": %s: no %s in the log (%zu states on %s, %zu plans on %s)\n",
                o->log_path, r->n_states == 0 ? "robot states" : "plans", r->n_states, ch.state,
                r->n_plans, ch.plan);
        return -1;
    }
    r->by_state_seq = malloc(r->n_plans * sizeof *r->by_state_seq);
    r->plan_used = calloc(r->n_plans, 1);
    if (!r->by_state_seq || !r->plan_used) {
        fprintf(stderr, PROG ": out of memory\n");
        return -1;
    }
    for (i = 0; i < r->n_plans; i++)
        r->by_state_seq[i] = i;
    g_sort_plans = r->plans;
    qsort(r->by_state_seq, r->n_plans, sizeof *r->by_state_seq, cmp_plan_index);
    return 0;
}

/* The first recorded plan not yet used that answers state @p seq (NULL if none). A state seq seen
 * twice (a reset in the recording) takes the answers in log order. */
static const ismpc_plan_t *find_plan(recording_t *r, int64_t seq)
{
    size_t lo = 0, hi = r->n_plans;
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        if (r->plans[r->by_state_seq[mid]].state_seq < seq)
            lo = mid + 1;
        else
            hi = mid;
    }
    for (; lo < r->n_plans && r->plans[r->by_state_seq[lo]].state_seq == seq; lo++) {
        const size_t k = r->by_state_seq[lo];
        if (!r->plan_used[k]) {
            r->plan_used[k] = 1;
            return &r->plans[k];
        }
    }
    return NULL;
}

static void free_recording(recording_t *r)
{
    size_t i;
    for (i = 0; i < r->n_states; i++)
        free(r->states[i].data);
    for (i = 0; i < r->n_cmds; i++)
        free(r->cmds[i].data);
    free(r->states);
    free(r->cmds);
    free(r->plans);
    free(r->by_state_seq);
    free(r->plan_used);
}

/* ---- the live daemon ------------------------------------------------------------------------ */

static void on_plan(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    live_t *lv = user;
    ismpc_plan_t p;
    (void)channel;
    if (ismpc_plan_t_decode(rbuf->data, 0, (int)rbuf->data_size, &p) != (int)rbuf->data_size) {
        lv->undecodable++;
        return;
    }
    if (!lv->have_plan && p.state_seq == lv->waiting_seq) {
        lv->plan = p;
        lv->have_plan = 1;
    } else {
        lv->unexpected_plans++;
    }
}

static void on_status(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    live_t *lv = user;
    ismpc_status_t s;
    if (ismpc_status_t_decode(rbuf->data, 0, (int)rbuf->data_size, &s) != (int)rbuf->data_size) {
        lv->undecodable++;
        return;
    }
    if (s.state == ISMPC_STATUS_T_STATE_READY) {
        if (s.pid == (int32_t)lv->child) {
            lv->ready = 1;
        } else if (!lv->other_ready_reported) {
            fprintf(stderr, PROG ": %s: ignoring READY from pid %ld, not the ismpcd started here "
                            "(pid %ld): is another one on this bus?\n", channel, (long)s.pid,
                    (long)lv->child);
            lv->other_ready_reported = 1;
        }
    }
    ismpc_status_t_decode_cleanup(&s);
}

/* Describe how the child ended into @p out; @return 1 if it has exited. */
static int child_exited(live_t *lv, char *out, size_t len)
{
    int status;
    pid_t r;
    if (lv->child <= 0)
        return 1;
    r = waitpid(lv->child, &status, WNOHANG);
    if (r != lv->child)
        return 0;
    if (WIFEXITED(status))
        snprintf(out, len, "exited with status %d", WEXITSTATUS(status));
    else if (WIFSIGNALED(status))
        snprintf(out, len, "was killed by signal %d", WTERMSIG(status));
    else
        snprintf(out, len, "ended");
    lv->child = -1;
    return 1;
}

static pid_t spawn_ismpcd(const options_t *o, const char *path, const char *url)
{
    char **argv;
    int n = 0, i;
    pid_t pid;
    argv = calloc((size_t)o->n_extra + 12, sizeof *argv);
    if (!argv) {
        fprintf(stderr, PROG ": out of memory\n");
        return -1;
    }
    argv[n++] = (char *)path;
    argv[n++] = "--lockstep";
    argv[n++] = "--robot";
    argv[n++] = (char *)o->robot;
    if (o->config) {
        argv[n++] = "--config";
        argv[n++] = (char *)o->config;
    }
    argv[n++] = "--lcm-url";
    argv[n++] = (char *)url;
    argv[n++] = "--channel-prefix";
    argv[n++] = (char *)o->prefix;
    for (i = 0; i < o->n_extra; i++)
        argv[n++] = o->extra[i];
    argv[n] = NULL;
    fflush(stdout);
    fflush(stderr);
    pid = fork();
    if (pid < 0) {
        fprintf(stderr, PROG ": cannot start %s: fork: %s\n", path, strerror(errno));
        free(argv);
        return -1;
    }
    if (pid == 0) {
        /* the daemon's chatter goes to stderr: stdout carries the report */
        if (dup2(STDERR_FILENO, STDOUT_FILENO) < 0)
            _exit(127);
        execv(path, argv);
        fprintf(stderr, PROG ": cannot run %s: %s\n", path, strerror(errno));
        _exit(127);
    }
    free(argv);
    return pid;
}

static void stop_ismpcd(live_t *lv)
{
    char how[64];
    double t0;
    if (lv->child <= 0)
        return;
    kill(lv->child, SIGTERM);
    t0 = 1e-3 * ismpc_clock_mono_us();
    while (!child_exited(lv, how, sizeof how)) {
        if (1e-3 * ismpc_clock_mono_us() - t0 > STOP_TIMEOUT_MS) {
            fprintf(stderr, PROG ": ismpcd (pid %ld) ignored SIGTERM for %d ms: killed\n",
                    (long)lv->child, STOP_TIMEOUT_MS);
            kill(lv->child, SIGKILL);
            waitpid(lv->child, NULL, 0);
            lv->child = -1;
            return;
        }
        poll(NULL, 0, 10);
    }
}

/* Handle LCM traffic until @p *flag is set or @p timeout_ms pass.
 * @return 0 flag set, 1 timeout, -1 error (message printed), -2 interrupted. */
static int wait_for(lcm_t *lcm, live_t *lv, const int *flag, double timeout_ms, const char *what)
{
    const double t0 = 1e-3 * ismpc_clock_mono_us();
    const int fd = lcm_get_fileno(lcm);
    char how[64];
    while (!*flag) {
        struct pollfd pfd;
        const double left = timeout_ms - (1e-3 * ismpc_clock_mono_us() - t0);
        int r, ms;
        if (ismpc_signals_stop_requested())
            return -2;
        if (left <= 0.0)
            return 1;
        if (child_exited(lv, how, sizeof how)) {
            fprintf(stderr, PROG ": ismpcd %s while waiting for %s\n", how, what);
            return -1;
        }
        ms = left > 100.0 ? 100 : (int)left + 1; /* look at the child every 100 ms */
        pfd.fd = fd;
        pfd.events = POLLIN;
        pfd.revents = 0;
        r = poll(&pfd, 1, ms);
        if (r < 0) {
            if (errno == EINTR)
                continue;
            fprintf(stderr, PROG ": poll: %s\n", strerror(errno));
            return -1;
        }
        if (r > 0 && (pfd.revents & POLLIN) && lcm_handle(lcm) != 0) {
            fprintf(stderr, PROG ": lcm_handle failed\n");
            return -1;
        }
    }
    return 0;
}

/* ---- the replay ----------------------------------------------------------------------------- */

/* Robot time of a utime in seconds, exactly: "2.010000" rather than 2.0099999999999998. */
static const char *robot_time_str(int64_t utime, char *out, size_t len)
{
    const int64_t whole = utime / 1000000, frac = utime % 1000000;
    if (utime < 0)
        snprintf(out, len, "-%lld.%06lld", (long long)-whole, (long long)-frac);
    else
        snprintf(out, len, "%lld.%06lld", (long long)whole, (long long)frac);
    return out;
}

typedef struct {
    long compared, identical, skipped;
    int have_first;
    int64_t first_seq;
} tally_t;

static int publish_raw(lcm_t *lcm, const char *channel, const raw_msg_t *m, const char *kind)
{
    if (lcm_publish(lcm, channel, m->data, m->size) != 0) {
        fprintf(stderr, PROG ": publishing recorded %s seq %lld (event %ld) on %s failed\n", kind,
                (long long)m->seq, m->event, channel);
        return -1;
    }
    return 0;
}

static int replay(const options_t *o, recording_t *rec, lcm_t *lcm, live_t *lv, tally_t *tally)
{
    ismpc_channel_names_t ch;
    unsigned char *sent;
    size_t i, j, first_unsent = 0;
    int rc = 0;
    ismpc_channel_names(&ch, o->prefix);
    sent = calloc(rec->n_cmds ? rec->n_cmds : 1, 1);
    if (!sent) {
        fprintf(stderr, PROG ": out of memory\n");
        return 2;
    }
    for (i = 0; i < rec->n_states && rc == 0; i++) {
        const raw_msg_t *s = &rec->states[i];
        char t[32];
        const ismpc_plan_t *want = find_plan(rec, s->seq);
        char what[256], desc[96];
        long diffs;
        int w;
        robot_time_str(s->utime, t, sizeof t);
        if (!want) {
            if (tally->skipped++ < MAX_SKIP_REPORTS)
                printf(PROG ": state seq %lld (t = %s s, event %ld): no recorded plan answers "
                       "it, skipped\n", (long long)s->seq, t, s->event);
            continue;
        }
        for (j = first_unsent; j < rec->n_cmds && rc == 0; j++) {
            if (sent[j] || rec->cmds[j].seq > want->cmd_seq)
                continue;
            if (publish_raw(lcm, ch.gait_cmd, &rec->cmds[j], "command") != 0)
                rc = 2;
            sent[j] = 1;
        }
        while (first_unsent < rec->n_cmds && sent[first_unsent])
            first_unsent++;
        if (rc != 0)
            break;
        lv->waiting_seq = s->seq;
        lv->have_plan = 0;
        if (publish_raw(lcm, ch.state, s, "state") != 0) {
            rc = 2;
            break;
        }
        snprintf(desc, sizeof desc, "the plan answering state seq %lld", (long long)s->seq);
        w = wait_for(lcm, lv, &lv->have_plan, o->timeout_ms, desc);
        if (w == 1)
            fprintf(stderr, PROG ": no plan answering state seq %lld (t = %s s) within %d ms "
                            "(--timeout-ms)\n", (long long)s->seq, t, o->timeout_ms);
        if (w == -2)
            fprintf(stderr, PROG ": interrupted at state seq %lld\n", (long long)s->seq);
        if (w != 0) {
            rc = 2;
            break;
        }
        tally->compared++;
        diffs = compare_plans(want, &lv->plan, what, sizeof what);
        if (diffs == 0) {
            tally->identical++;
            continue;
        }
        if (!tally->have_first) {
            tally->have_first = 1;
            tally->first_seq = s->seq;
            printf(PROG ": first difference at state seq %lld (t = %s s): %s\n",
                   (long long)s->seq, t, what);
        } else if (o->verbose) {
            printf(PROG ": difference at state seq %lld (t = %s s): %s (%ld elements differ)\n",
                   (long long)s->seq, t, what, diffs);
        }
    }
    free(sent);
    return rc;
}

/* ---- options -------------------------------------------------------------------------------- */

enum { OPT_ISMPCD = 1000, OPT_ROBOT, OPT_CONFIG, OPT_PREFIX, OPT_TIMEOUT };

static int parse_args(int argc, char **argv, options_t *o)
{
    char why[128];
    static const struct option longopts[] = {
        {"ismpcd", required_argument, NULL, OPT_ISMPCD},
        {"robot", required_argument, NULL, OPT_ROBOT},
        {"config", required_argument, NULL, OPT_CONFIG},
        {"channel-prefix", required_argument, NULL, OPT_PREFIX},
        {"timeout-ms", required_argument, NULL, OPT_TIMEOUT},
        {"lcm-url", required_argument, NULL, 'l'},
        {"verbose", no_argument, NULL, 'v'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    int c, i, own_argc = argc;
    memset(o, 0, sizeof *o);
    o->robot = "nao";
    o->prefix = ISMPC_CHANNEL_PREFIX_DEFAULT;
    o->timeout_ms = 2000;
    /* everything after `--` belongs to ismpcd: keep it away from getopt */
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--")) {
            own_argc = i;
            o->extra = argv + i + 1;
            o->n_extra = argc - i - 1;
            break;
        }
    }
    while ((c = getopt_long(own_argc, argv, "l:vh", longopts, NULL)) != -1) {
        switch (c) {
        case OPT_ISMPCD: o->ismpcd_path = optarg; break;
        case OPT_ROBOT:
            if (strcmp(optarg, "nao") != 0 && strcmp(optarg, "hrp4") != 0) {
                fprintf(stderr, PROG ": --robot '%s': unknown (nao, hrp4)\n", optarg);
                return -1;
            }
            o->robot = optarg;
            break;
        case OPT_CONFIG: o->config = optarg; break;
        case OPT_PREFIX:
            if (ismpc_channel_prefix_check(optarg, ISMPC_CHANNEL_STATUS_ISMPCD, why, sizeof why) != 0) {
                fprintf(stderr, PROG ": --channel-prefix '%s': %s\n", optarg, why);
                return -1;
            }
            o->prefix = optarg;
            break;
        case OPT_TIMEOUT: {
            long v;
            if (ismpc_number_long(optarg, &v) != 0 || v < 1 || v > 3600000) {
                fprintf(stderr, PROG ": --timeout-ms '%s': not an integer in 1..3600000\n", optarg);
                return -1;
            }
            o->timeout_ms = (int)v;
            break;
        }
        case 'l': o->lcm_url = optarg; break;
        case 'v': o->verbose = 1; break;
        case 'h': usage(stdout); exit(0);
        default: usage(stderr); return -1;
        }
    }
    if (optind != own_argc - 1) {
        fprintf(stderr, PROG ": expected exactly one LOG file, got %d arguments%s\n",
                own_argc - optind,
                own_argc - optind > 1 ? " (ismpcd's own arguments go after `--`)" : "");
        usage(stderr);
        return -1;
    }
    o->log_path = argv[optind];
    return 0;
}

/* dirname(/proc/self/exe)/ismpcd into @p out. */
static int default_ismpcd(char *out, size_t len)
{
    char exe[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0)
        return -1;
    exe[n] = '\0';
    if ((size_t)snprintf(out, len, "%s/ismpcd", dirname(exe)) >= len)
        return -1;
    return 0;
}

int main(int argc, char **argv)
{
    static recording_t rec;
    static live_t lv;
    options_t opt;
    tally_t tally;
    char ismpcd[PATH_MAX + 16], url[1024], err[1200];
    ismpc_channel_names_t ch;
    const char *given_url;
    lcm_t *lcm;
    int rc, w;

    if (parse_args(argc, argv, &opt) != 0)
        return 1;
    if (check_field_table() != 0)
        return 2;
    if (opt.ismpcd_path) {
        snprintf(ismpcd, sizeof ismpcd, "%s", opt.ismpcd_path);
    } else if (default_ismpcd(ismpcd, sizeof ismpcd) != 0) {
        fprintf(stderr, PROG ": cannot locate this program (/proc/self/exe): give --ismpcd PATH\n");
        return 2;
    }
    if (access(ismpcd, X_OK) != 0) {
        fprintf(stderr, PROG ": ismpcd '%s' is not executable: %s%s\n", ismpcd, strerror(errno),
                opt.ismpcd_path ? "" : " (give --ismpcd PATH)");
        return 2;
    }
    if (opt.config && access(opt.config, R_OK) != 0) {
        fprintf(stderr, PROG ": --config %s: cannot read: %s\n", opt.config, strerror(errno));
        return 2;
    }
    given_url = ismpc_lcm_url(opt.lcm_url);
    snprintf(url, sizeof url, "%s", given_url ? given_url : "udpm://239.255.76.67:7667?ttl=0");

    if (read_log(&opt, &rec) != 0) {
        free_recording(&rec);
        return 2;
    }
    printf(PROG ": %s: %zu states, %zu commands, %zu plans%s\n", opt.log_path, rec.n_states,
           rec.n_cmds, rec.n_plans, rec.undecodable ? " (undecodable events skipped)" : "");

    ismpc_signals_catch_stop();

    lcm = ismpc_lcm_open(url, err, sizeof err);
    if (!lcm) {
        fprintf(stderr, PROG ": %s\n", err);
        free_recording(&rec);
        return 2;
    }
    ismpc_channel_names(&ch, opt.prefix);
    memset(&lv, 0, sizeof lv);
    lv.waiting_seq = INT64_MIN;
    /* subscribed before the daemon starts: no answer can be missed */
    if (!lcm_subscribe(lcm, ch.plan, on_plan, &lv) ||
        !lcm_subscribe(lcm, ch.status_ismpcd, on_status, &lv)) {
        fprintf(stderr, PROG ": cannot subscribe to %s and %s\n", ch.plan, ch.status_ismpcd);
        lcm_destroy(lcm);
        free_recording(&rec);
        return 2;
    }
    lv.child = spawn_ismpcd(&opt, ismpcd, url);
    if (lv.child < 0) {
        lcm_destroy(lcm);
        free_recording(&rec);
        return 2;
    }

    memset(&tally, 0, sizeof tally);
    w = wait_for(lcm, &lv, &lv.ready, opt.timeout_ms > READY_TIMEOUT_MS ? opt.timeout_ms : READY_TIMEOUT_MS,
                 "READY");
    if (w == 1)
        fprintf(stderr, PROG ": %s (pid %ld) did not report READY on %s within %d ms\n", ismpcd,
                (long)lv.child, ch.status_ismpcd,
                opt.timeout_ms > READY_TIMEOUT_MS ? opt.timeout_ms : READY_TIMEOUT_MS);
    if (w == -2)
        fprintf(stderr, PROG ": interrupted while waiting for READY\n");
    rc = w == 0 ? replay(&opt, &rec, lcm, &lv, &tally) : 2;
    stop_ismpcd(&lv);

    if (tally.skipped > MAX_SKIP_REPORTS)
        printf(PROG ": %ld states without a recorded plan skipped in all\n", tally.skipped);
    if (lv.unexpected_plans > 0)
        printf(PROG ": %ld plans from ismpcd did not answer the state in flight (ignored)\n",
               lv.unexpected_plans);
    if (lv.undecodable > 0)
        printf(PROG ": %ld undecodable messages on %s or %s ignored\n", lv.undecodable, ch.plan,
               ch.status_ismpcd);
    if (rc == 0 && tally.compared == 0) {
        fprintf(stderr, PROG ": %s: no recorded plan answers any recorded state: nothing compared\n",
                opt.log_path);
        rc = 2;
    }
    if (tally.compared > 0) {
        if (tally.have_first)
            printf(PROG ": %ld plans compared, %ld identical, first difference at seq %lld\n",
                   tally.compared, tally.identical, (long long)tally.first_seq);
        else
            printf(PROG ": %ld plans compared, all identical\n", tally.compared);
    }
    if (rc == 0 && tally.have_first)
        rc = 3;
    lcm_destroy(lcm);
    free_recording(&rec);
    return rc;
}
