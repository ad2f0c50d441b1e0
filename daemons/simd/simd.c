/*
 * simd: the simulated robot. Publishes <prefix>STATE (robot_state_t) every control tick and
 * <prefix>STATUS_SIMD (status_t); follows <prefix>PLAN (plan_t); obeys <prefix>SIM_CMD.
 *
 * Lockstep (--lockstep): wait for ismpcd's status READY/RUNNING on <prefix>STATUS_ISMPCD, then
 * for k = 0, 1, ...: publish state k (seq k, utime k * period), wait for the plan with
 * state_seq == k (others are stray: counted, dropped), apply it, step one period. No answer
 * within --lockstep-timeout-ms is FAULT_LOCKSTEP_TIMEOUT: exit 3 with --exit-on-fault, else the
 * same state is published again and the physics waits (a reported hold, never a silent one).
 * Real time: a fixed-rate loop (clock_nanosleep, absolute deadlines, period / rt_factor) that
 * drains LCM, applies the latest plan if a new one came (else the plant holds its last
 * reference: counted in status.fallbacks, "ticks without a fresh plan"), steps, publishes.
 *
 * At exit (unless -q) one summary line on stderr and, in lockstep, the answer latency: wall time
 * from publishing a state to receiving the plan that answers it, p50 / p99 / max over the last
 * SIMD_TIMING_RING answers (a fixed ring, like the step times).
 *
 * Handlers only decode and record; the loop acts. Nothing allocates in the loop except the
 * decoding of the sporadic messages with strings (sim_command_t, the handshake's status_t).
 * Messages are encoded into buffers sized at init and sent with lcm_publish().
 */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include "ismpc_channels.h"
#include "ismpc_clock.h"
#include "ismpc_file.h"
#include "ismpc_lcm_open.h"
#include "ismpc_plan_t.h"
#include "ismpc_realtime.h"
#include "ismpc_robot_state_t.h"
#include "ismpc_seq_gap.h"
#include "ismpc_signals.h"
#include "ismpc_sim_command_t.h"
#include "ismpc_status_t.h"
#include "simd_config.h"
#include "simd_plant.h"
#include "simd_timing.h"

#define CMD_QUEUE 8          /* SIM_CMD messages held between two loop iterations */
#define BODY_LEN 64
#define PATH_LEN 4096
#define DRAIN_MAX 1000       /* messages handled per real-time tick at most */
#define READY_PERIOD_S 0.1   /* READY status while waiting for the controller */
#define WAIT_SLICE_MS 100    /* longest blocking wait: signals, commands, status keep moving */
#define NUM_FAULTS 16
#define SCENARIO_MAX_BYTES (1L << 20) /* a CMD_RESET scenario file: regular, at most 1 MiB */
#define PUSH_MAX_G 1000.0    /* the largest push simd applies: 1000 robot weights (NAO 52 kN) */
#define SECOND_PUBLISHER_BACKS 3    /* plan seq going back this often ... */
#define SECOND_PUBLISHER_WINDOW 100 /* ... within this many plans: two publishers */
#define BRIDGE_AFTER 5       /* real time: ticks without a plan before simd bridges the stall */

typedef struct {
    int8_t command;
    double force[3], start, duration;
    char body[BODY_LEN];
    char path[PATH_LEN];
} queued_cmd_t;

typedef struct {
    simd_options_t opt;
    simd_setup_t setup;
    const simd_plant_ops_t *ops;
    void *plant;

    lcm_t *lcm;
    lcm_subscription_t *sub_plan, *sub_cmd, *sub_ctrl;
    ismpc_channel_names_t ch;

    int64_t period_us;
    long total_ticks; /* -1: until told to stop */
    long k;           /* control tick: the state being published / answered */

    /* outgoing messages and their buffers, sized at init */
    ismpc_robot_state_t state;
    ismpc_status_t status;
    char status_name[8];
    uint8_t *state_buf, *status_buf;
    int state_buf_len, status_buf_len;

    /* incoming plans */
    ismpc_plan_t plan_rx;
    ismpc_plan_t plan;   /* applied at the next step if plan_fresh */
    int plan_fresh;
    int have_plan;       /* a plan was applied since the start or the last reset */
    long no_plan_ticks;  /* real time: consecutive ticks without a fresh plan */
    int64_t bridged_ticks; /* real time: ticks stepped on a bridge plan (see bridge_plan()) */
    int64_t old_epoch_plans; /* plans answering a state of before the last reset: dropped */
    int64_t last_plan_seq;   /* seq of the last plan decoded (-1: none) */
    int plans_in_window, seq_backs_in_window; /* second-publisher detection (on_plan()) */
    unsigned uncounted_printed; /* the codes from NUM_FAULTS on that printed their line */
    long awaiting;       /* lockstep: seq of the state waiting for its answer, -1: none */
    int controller_ready;

    queued_cmd_t cmd[CMD_QUEUE];
    int cmd_head, cmd_count;
    int paused, shutdown;

    /* health */
    int8_t run_state;
    int32_t fault_code;
    int64_t fault_utime;
    int64_t fault_count[NUM_FAULTS];
    int64_t fault_count_at_status[NUM_FAULTS];
    int fault_printed[NUM_FAULTS];
    double fault_print_wall[NUM_FAULTS]; /* s, monotonic: start of each code's print window */
    int fault_prints[NUM_FAULTS];         /* lines printed in that window */
    int status_due;
    int64_t status_seq, ticks, deadline_misses, msgs_rx, msgs_dropped, stale_ticks, strays;
    int64_t msgs_lost;       /* plans missing from ismpcd's plan seq */
    ismpc_seq_gap_t plan_gaps;
    int in_timeout;       /* lockstep: waiting past the timeout */
    double timeout_since; /* s, monotonic: when the unanswered state was first published */
    simd_timing_t timing;
    simd_timing_t answer_latency; /* lockstep: us from publishing a state to its plan's arrival */
    double state_pub_time;        /* s, monotonic: the last publication of a state */
    int64_t status_robot_us;
    double status_wall;
    double run_wall_start; /* s, monotonic: the loop started stepping (after the handshake) */
} simd_t;

static const char *state_name(int8_t st)
{
    switch (st) {
    case ISMPC_STATUS_T_STATE_STARTING: return "STARTING";
    case ISMPC_STATUS_T_STATE_READY: return "READY";
    case ISMPC_STATUS_T_STATE_RUNNING: return "RUNNING";
    case ISMPC_STATUS_T_STATE_FAULT: return "FAULT";
    case ISMPC_STATUS_T_STATE_STOPPING: return "STOPPING";
    default: return "?";
    }
}

static int64_t robot_us(const simd_t *s)
{
    return s->period_us * (int64_t)s->k;
}

/* Faults that are conditions (a late tick, a silent controller) print once per episode; faults
 * that are bad input (a message, a command) print each time, at most PRINTS_PER_S a second per
 * code (a flood of garbage is counted, not echoed). */
#define PRINTS_PER_S 5
static int is_condition(int32_t code)
{
    return code == ISMPC_STATUS_T_FAULT_DEADLINE || code == ISMPC_STATUS_T_FAULT_LOCKSTEP_TIMEOUT;
}

/* Count a fault and publish the status at the next chance; print its line on stderr (see
 * is_condition(); episodes end when a status interval passes without the fault, or by
 * fault_clear()). */
static void raise_fault(simd_t *s, int32_t code, const char *fmt, ...)
{
    double now;
    if (code <= 0)
        return;
    s->fault_code = code;
    s->fault_utime = robot_us(s);
    s->status_due = 1;
    if (code >= NUM_FAULTS) {
        /* a code without a counter in status_t: fault_code says it; print its first line only */
        const unsigned bit = 1u << ((code - NUM_FAULTS) & 31);
        if (!(s->uncounted_printed & bit) && fmt) {
            va_list ap;
            fprintf(stderr, "simd: t = %.3f s: ", 1e-6 * (double)robot_us(s));
            va_start(ap, fmt);
            vfprintf(stderr, fmt, ap);
            va_end(ap);
            fputc('\n', stderr);
            s->uncounted_printed |= bit;
        }
        return;
    }
    s->fault_count[code]++;
    now = ismpc_clock_mono_s();
    if (!is_condition(code)) {
        if (now - s->fault_print_wall[code] >= 1.0) {
            s->fault_print_wall[code] = now; /* a new one-second window */
            s->fault_prints[code] = 0;
        }
        s->fault_printed[code] = s->fault_prints[code] >= PRINTS_PER_S;
    }
    if (!s->fault_printed[code] && fmt) {
        va_list ap;
        fprintf(stderr, "simd: t = %.3f s: ", 1e-6 * (double)robot_us(s));
        va_start(ap, fmt);
        vfprintf(stderr, fmt, ap);
        va_end(ap);
        fputc('\n', stderr);
        s->fault_printed[code] = 1;
        s->fault_prints[code]++;
    }
}

static void fault_clear(simd_t *s, int32_t code)
{
    s->fault_printed[code] = 0;
}

static void publish_state(simd_t *s)
{
    int n;
    s->ops->read_state(s->plant, &s->state);
    s->state.utime = robot_us(s);
    s->state.seq = s->k;
    n = ismpc_robot_state_t_encode(s->state_buf, 0, s->state_buf_len, &s->state);
    if (n > 0)
        lcm_publish(s->lcm, s->ch.state, s->state_buf, (unsigned int)n);
    s->state_pub_time = ismpc_clock_mono_s(); /* after the send: the latency is the answer's */
}

static void publish_status(simd_t *s)
{
    ismpc_status_t *m = &s->status;
    int i, n;
    m->utime = robot_us(s);
    m->seq = s->status_seq++;
    m->wall_utime = ismpc_clock_wall_us();
    m->state = s->run_state;
    m->fault_code = s->fault_code;
    m->fault_utime = s->fault_utime;
    for (i = 0; i < NUM_FAULTS; i++)
        m->fault_count[i] = s->fault_count[i];
    m->rate_hz = (s->opt.lockstep || s->opt.rt_factor <= 0.0)
                     ? 0.0 : s->opt.rt_factor / s->setup.plant.period;
    m->ticks = s->ticks;
    simd_timing_summary(&s->timing, &m->tick_p50_us, &m->tick_p99_us, &m->tick_max_us);
    m->deadline_misses = s->deadline_misses;
    m->fallbacks = s->stale_ticks;
    m->msgs_rx = s->msgs_rx;
    m->msgs_dropped = s->msgs_dropped;
    m->msgs_lost = s->msgs_lost;
    m->last_cmd_age = -1.0;
    n = ismpc_status_t_encode(s->status_buf, 0, s->status_buf_len, m);
    if (n > 0)
        lcm_publish(s->lcm, s->ch.status_simd, s->status_buf, (unsigned int)n);
    if (s->opt.verbose)
        fprintf(stderr, "simd: t = %.3f s %s ticks %lld step p50/p99/max %.0f/%.0f/%.0f us rx %lld "
                        "dropped %lld stale %lld misses %lld fault %d\n",
                1e-6 * (double)m->utime, state_name(m->state), (long long)m->ticks, m->tick_p50_us,
                m->tick_p99_us, m->tick_max_us, (long long)m->msgs_rx, (long long)m->msgs_dropped,
                (long long)m->fallbacks, (long long)m->deadline_misses, (int)m->fault_code);
    /* a fault that did not recur over the last status interval may print again */
    for (i = 0; i < NUM_FAULTS; i++) {
        if (s->fault_count[i] == s->fault_count_at_status[i] && i != ISMPC_STATUS_T_FAULT_LOCKSTEP_TIMEOUT)
            s->fault_printed[i] = 0;
        s->fault_count_at_status[i] = s->fault_count[i];
    }
    s->status_due = 0;
    s->status_robot_us = m->utime;
    s->status_wall = ismpc_clock_mono_s();
}

/* Status every --stats-interval of robot time (or of wall time while robot time stands still),
 * and at once when something is due (a fault, a transition). */
static void maybe_status(simd_t *s)
{
    const double interval = s->opt.stats_interval;
    if (s->status_due || (double)(robot_us(s) - s->status_robot_us) >= interval * 1e6 ||
        ismpc_clock_mono_s() - s->status_wall >= interval)
        publish_status(s);
}

static void set_run_state(simd_t *s, int8_t st)
{
    if (s->run_state != st) {
        s->run_state = st;
        publish_status(s);
    }
}

/* --- handlers: decode and record, nothing else ------------------------------------------- */

static void on_plan(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    simd_t *s = (simd_t *)user;
    const int n = ismpc_plan_t_decode(rbuf->data, 0, (int)rbuf->data_size, &s->plan_rx);
    (void)channel;
    s->msgs_rx++;
    if (n < 0 || (uint32_t)n != rbuf->data_size) {
        s->msgs_dropped++;
        ismpc_seq_gap_reject(&s->plan_gaps, 0, 0);
        raise_fault(s, ISMPC_STATUS_T_FAULT_DECODE, "undecodable message on %s (%u bytes): dropped",
                    s->ch.plan, (unsigned)rbuf->data_size);
        return;
    }
    { /* every decoded plan carries its ismpcd's tick counter: its gaps are plans lost on the way
       * (a restarted or a second ismpcd numbers its own stream) */
        const int64_t lost = ismpc_seq_gap_accept(&s->plan_gaps, s->plan_rx.seq);
        if (lost > 0) {
            s->msgs_lost += lost;
            raise_fault(s, ISMPC_STATUS_T_FAULT_MSG_LOST,
                        "%lld plans on %s missing before seq %lld (never received: LCM queue or "
                        "kernel drops)", (long long)lost, s->ch.plan, (long long)s->plan_rx.seq);
        }
    }
    /* each ismpcd numbers its plans; plans whose seq goes back again and again come from two
     * publishers (a restarted ismpcd goes back once) */
    if (s->last_plan_seq >= 0 && s->plan_rx.seq <= s->last_plan_seq &&
        ++s->seq_backs_in_window == SECOND_PUBLISHER_BACKS)
        raise_fault(s, ISMPC_STATUS_T_FAULT_SECOND_PUBLISHER,
                    "plans on %s from more than one publisher (their seq went back %d times within "
                    "%d plans): is a second ismpcd running on this bus and prefix?", s->ch.plan,
                    SECOND_PUBLISHER_BACKS, SECOND_PUBLISHER_WINDOW);
    s->last_plan_seq = s->plan_rx.seq;
    if (++s->plans_in_window >= SECOND_PUBLISHER_WINDOW)
        s->plans_in_window = s->seq_backs_in_window = 0;
    if (s->opt.lockstep) {
        if (s->awaiting < 0 || s->plan_rx.state_seq != s->awaiting || s->plan_fresh) {
            s->strays++;
            s->msgs_dropped++;
            return;
        }
        s->awaiting = -1;
        simd_timing_add(&s->answer_latency, 1e6 * (ismpc_clock_mono_s() - s->state_pub_time));
    } else if (s->plan_rx.state_utime > robot_us(s)) {
        /* it answers a state this run has not published: one of before a reset */
        s->old_epoch_plans++;
        s->msgs_dropped++;
        return;
    }
    s->plan = s->plan_rx;
    s->plan_fresh = 1;
}

static void copy_string(char *dst, size_t len, const char *src, int *too_long)
{
    const size_t n = src ? strlen(src) : 0;
    if (n >= len) {
        *too_long = 1;
        dst[0] = '\0';
        return;
    }
    memcpy(dst, src ? src : "", n + 1);
}

/* lcm-gen's string decoding trusts the length on the wire (mallocs it, never checks the NUL):
 * check @p count consecutive strings from byte @p offset first. @return 1 if they are sound. */
static int strings_ok(const lcm_recv_buf_t *rbuf, uint32_t offset, int count)
{
    const uint8_t *b = (const uint8_t *)rbuf->data;
    int i;
    for (i = 0; i < count; i++) {
        uint32_t len;
        if (offset > rbuf->data_size || rbuf->data_size - offset < 4)
            return 0;
        len = ((uint32_t)b[offset] << 24) | ((uint32_t)b[offset + 1] << 16) |
              ((uint32_t)b[offset + 2] << 8) | (uint32_t)b[offset + 3];
        offset += 4;
        if (len < 1 || len > rbuf->data_size - offset || b[offset + len - 1] != '\0')
            return 0;
        offset += len;
    }
    return 1;
}

/* byte offsets of the first string on the wire: the 8-byte fingerprint, then the fields before
 * it (lcmtypes/ismpc_sim_command_t.lcm: utime, seq, command, force[3], start, duration;
 * ismpc_status_t.lcm: utime, seq, wall_utime) */
#define SIM_COMMAND_BODY_OFFSET (8u + 8u + 8u + 1u + 24u + 8u + 8u)
#define STATUS_NAME_OFFSET (8u + 8u + 8u + 8u)

static void on_sim_cmd(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    simd_t *s = (simd_t *)user;
    ismpc_sim_command_t msg;
    queued_cmd_t *q;
    int n, too_long = 0;
    (void)channel;
    s->msgs_rx++;
    memset(&msg, 0, sizeof msg);
    n = strings_ok(rbuf, SIM_COMMAND_BODY_OFFSET, 2)
            ? ismpc_sim_command_t_decode(rbuf->data, 0, (int)rbuf->data_size, &msg) : -1;
    if (n < 0 || (uint32_t)n != rbuf->data_size) {
        ismpc_sim_command_t_decode_cleanup(&msg); /* frees what a failed decode took; NULLs are fine */
        s->msgs_dropped++;
        raise_fault(s, ISMPC_STATUS_T_FAULT_DECODE, "undecodable message on %s (%u bytes): dropped",
                    s->ch.sim_cmd, (unsigned)rbuf->data_size);
        return;
    }
    if (s->cmd_count == CMD_QUEUE) {
        ismpc_sim_command_t_decode_cleanup(&msg);
        s->msgs_dropped++;
        raise_fault(s, ISMPC_STATUS_T_FAULT_CMD_BAD_MODE,
                    "more than %d commands on %s within one tick: dropped", CMD_QUEUE, s->ch.sim_cmd);
        return;
    }
    q = &s->cmd[(s->cmd_head + s->cmd_count) % CMD_QUEUE];
    q->command = msg.command;
    memcpy(q->force, msg.force, sizeof q->force);
    q->start = msg.start;
    q->duration = msg.duration;
    copy_string(q->body, sizeof q->body, msg.body, &too_long);
    copy_string(q->path, sizeof q->path, msg.path, &too_long);
    ismpc_sim_command_t_decode_cleanup(&msg);
    if (too_long) {
        s->msgs_dropped++;
        raise_fault(s, ISMPC_STATUS_T_FAULT_CMD_BAD_MODE,
                    "command on %s: body or path too long (%d, %d characters at most): dropped",
                    s->ch.sim_cmd, BODY_LEN - 1, PATH_LEN - 1);
        return;
    }
    s->cmd_count++;
}

static void on_ctrl_status(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    simd_t *s = (simd_t *)user;
    ismpc_status_t msg;
    int n;
    (void)channel;
    s->msgs_rx++;
    memset(&msg, 0, sizeof msg);
    n = strings_ok(rbuf, STATUS_NAME_OFFSET, 1)
            ? ismpc_status_t_decode(rbuf->data, 0, (int)rbuf->data_size, &msg) : -1;
    if (n < 0 || (uint32_t)n != rbuf->data_size) {
        ismpc_status_t_decode_cleanup(&msg);
        s->msgs_dropped++;
        raise_fault(s, ISMPC_STATUS_T_FAULT_DECODE, "undecodable message on %s (%u bytes): dropped",
                    s->ch.status_ismpcd, (unsigned)rbuf->data_size);
        return;
    }
    if (msg.state == ISMPC_STATUS_T_STATE_READY || msg.state == ISMPC_STATUS_T_STATE_RUNNING)
        s->controller_ready = 1;
    ismpc_status_t_decode_cleanup(&msg);
}

/* --- the loop's actions ------------------------------------------------------------------ */

/* lcm_handle_timeout() that survives signals. @return > 0 handled, 0 timeout, < 0 LCM failed. */
static int handle_lcm(simd_t *s, int timeout_ms)
{
    int r;
    errno = 0;
    r = lcm_handle_timeout(s->lcm, timeout_ms);
    if (r < 0 && errno == EINTR)
        return 0;
    if (r < 0)
        fprintf(stderr, "simd: lcm_handle_timeout failed: %s\n", strerror(errno ? errno : EIO));
    return r;
}

/* Scale @p f [3] down to the largest push simd applies (PUSH_MAX_G robot weights): the physics
 * engine asserts on forces near the double range (ODE aborts at 1e200 N), and far less than the
 * bound already throws any robot over. @return 1 if it was scaled. */
static int bound_push(const simd_t *s, double f[3])
{
    const double f_max = PUSH_MAX_G * s->setup.plant.params.mass * s->setup.plant.params.g;
    double n, k;
    int a;
    if (!isfinite(f[0]) || !isfinite(f[1]) || !isfinite(f[2]))
        return 0; /* the plant refuses it */
    /* the norm without overflow: scale by the largest component first */
    k = fmax(fabs(f[0]), fmax(fabs(f[1]), fabs(f[2])));
    n = k > 0.0 ? k * sqrt((f[0] / k) * (f[0] / k) + (f[1] / k) * (f[1] / k) + (f[2] / k) * (f[2] / k))
                : 0.0;
    if (!(n > f_max))
        return 0;
    for (a = 0; a < 3; a++)
        f[a] = f[a] / n * f_max;
    return 1;
}

static void add_scenario_pushes(simd_t *s)
{
    int i;
    for (i = 0; i < s->setup.n_push; i++) {
        const ismpc_push_t *p = &s->setup.push[i];
        double f[3];
        f[0] = p->fx;
        f[1] = p->fy;
        f[2] = 0.0;
        if (bound_push(s, f))
            raise_fault(s, ISMPC_STATUS_T_FAULT_CMD_CLAMPED, "scenario push %d (t = %g s) scaled to "
                        "%g robot weights", i + 1, p->t, PUSH_MAX_G);
        if (s->ops->push(s->plant, "", f, p->t, p->duration) != ISMPC_OK)
            raise_fault(s, ISMPC_STATUS_T_FAULT_CMD_BAD_MODE, "scenario push %d (t = %g s) refused "
                        "by the plant", i + 1, p->t);
    }
}

static long ticks_of(double duration, double period)
{
    return duration > 0.0 ? (long)llround(duration / period) : -1;
}

/* A scenario named over LCM is read in the loop: only a regular file of at most
 * SCENARIO_MAX_BYTES, opened without blocking (a FIFO, a device or a directory would block or
 * never end). @return 0 if @p path may be read, else -1 with the reason in @p err. */
static int scenario_path_ok(const char *path, char *err, size_t errlen)
{
    char why[640];
    if (ismpc_file_check_regular(path, SCENARIO_MAX_BYTES, why, sizeof why) == 0)
        return 0;
    snprintf(err, errlen, "scenario %s", why);
    return -1;
}

/* Back to the start (of a new scenario if @p path is not empty): a new epoch, state seq 0 at
 * utime 0, which ismpcd takes as the start of a new run (it restarts its generator there).
 * @return 1 if reset, 0 if refused (counted; the run goes on untouched). */
static int do_reset(simd_t *s, const char *path)
{
    if (path[0] != '\0') {
        simd_setup_t setup;
        char err[768];
        void *plant = NULL;
        int rc = scenario_path_ok(path, err, sizeof err) == 0
                     ? simd_load_setup(&s->opt, path, &setup, err, sizeof err) : SIMD_EXIT_INIT;
        if (rc == SIMD_EXIT_OK && strcmp(setup.plant.params.robot, s->setup.plant.params.robot) != 0) {
            snprintf(err, sizeof err, "scenario %s is for robot %s, this simd runs %s", path,
                     setup.plant.params.robot, s->setup.plant.params.robot);
            rc = SIMD_EXIT_USAGE;
        }
        if (rc == SIMD_EXIT_OK && s->ops->create(&setup.plant, &plant, err, sizeof err) != ISMPC_OK)
            rc = SIMD_EXIT_INIT;
        if (rc != SIMD_EXIT_OK) {
            s->msgs_dropped++;
            raise_fault(s, ISMPC_STATUS_T_FAULT_CMD_BAD_MODE, "reset refused: %s", err);
            return 0;
        }
        s->ops->destroy(s->plant);
        s->plant = plant;
        s->setup = setup;
        s->total_ticks = ticks_of(s->setup.duration, s->setup.plant.period);
    } else if (s->ops->reset(s->plant) != ISMPC_OK) {
        raise_fault(s, ISMPC_STATUS_T_FAULT_CMD_BAD_MODE, "reset failed in the plant");
        return 0;
    }
    add_scenario_pushes(s);
    s->k = 0;
    s->plan_fresh = 0;
    s->awaiting = -1;
    s->have_plan = 0;
    s->no_plan_ticks = 0;
    s->status_due = 1;
    if (s->opt.verbose)
        fprintf(stderr, "simd: reset%s%s\n", path[0] ? " to " : "", path);
    return 1;
}

static void do_push(simd_t *s, const queued_cmd_t *c)
{
    double f[3];
    ismpc_status st;
    memcpy(f, c->force, sizeof f);
    if (bound_push(s, f))
        raise_fault(s, ISMPC_STATUS_T_FAULT_CMD_CLAMPED, "push of %g %g %g N scaled to %g %g %g N "
                    "(at most %g robot weights)", c->force[0], c->force[1], c->force[2], f[0], f[1],
                    f[2], PUSH_MAX_G);
    st = s->ops->push(s->plant, c->body, f, c->start, c->duration);
    if (st == ISMPC_OK)
        return;
    s->msgs_dropped++;
    raise_fault(s, st == ISMPC_ERR_NUMERIC ? ISMPC_STATUS_T_FAULT_CMD_NONFINITE
                                           : ISMPC_STATUS_T_FAULT_CMD_BAD_MODE,
                "push refused (force %g %g %g N, start %g s, duration %g s, body '%s'): %s",
                c->force[0], c->force[1], c->force[2], c->start, c->duration, c->body,
                st == ISMPC_ERR_DIMS ? "too many pushes pending"
                : st == ISMPC_ERR_NUMERIC ? "NaN/inf"
                : !(c->duration > 0.0) ? "the duration must be > 0 s"
                : "no such body in this plant");
}

/* Act on the queued commands in arrival order. @return 1 if a reset happened. */
static int process_commands(simd_t *s)
{
    int reset = 0;
    while (s->cmd_count > 0) {
        const queued_cmd_t *c = &s->cmd[s->cmd_head];
        switch (c->command) {
        case ISMPC_SIM_COMMAND_T_CMD_RESET:
            reset |= do_reset(s, c->path);
            break;
        case ISMPC_SIM_COMMAND_T_CMD_PAUSE: s->paused = 1; break;
        case ISMPC_SIM_COMMAND_T_CMD_RESUME: s->paused = 0; break;
        case ISMPC_SIM_COMMAND_T_CMD_PUSH: do_push(s, c); break;
        case ISMPC_SIM_COMMAND_T_CMD_SHUTDOWN: s->shutdown = 1; break;
        default:
            s->msgs_dropped++;
            raise_fault(s, ISMPC_STATUS_T_FAULT_CMD_BAD_MODE, "unknown command %d on %s: dropped",
                        (int)c->command, s->ch.sim_cmd);
            break;
        }
        s->cmd_head = (s->cmd_head + 1) % CMD_QUEUE;
        s->cmd_count--;
    }
    return reset;
}

static int stopping(const simd_t *s)
{
    return ismpc_signals_stop_requested() || s->shutdown;
}

/* Real time, the controller silent for BRIDGE_AFTER ticks or more (a stalled or restarting
 * ismpcd): the stall is bridged with a plan made here from the last one. The feet hold their
 * references, the ZMP goes to the measured DCM clamped to the support region (the last plan's
 * support foot, or the box around both feet) and the CoM reference follows the LIP about that
 * ZMP: with the ZMP at the DCM the DCM stands still, so the robot comes to rest over it instead
 * of falling with its ZMP frozen. */
static void bridge_plan(const simd_t *s, ismpc_plan_t *b)
{
    const ismpc_params_t *p = &s->setup.plant.params;
    const double T = s->setup.plant.period, w = sqrt(p->g / p->h_c);
    const double ch = cosh(w * T), sh = sinh(w * T);
    const ismpc_robot_state_t *st = &s->state; /* the last published */
    double lo[2], hi[2];
    int a, f;
    *b = s->plan;
    for (a = 0; a < 2; a++) {
        lo[a] = INFINITY;
        hi[a] = -INFINITY;
    }
    for (f = 0; f < 2; f++) {
        const double *pos = f == 0 ? s->plan.lfoot_pos : s->plan.rfoot_pos;
        if ((f == 0 && s->plan.support == ISMPC_ROBOT_STATE_T_SUPPORT_RIGHT) ||
            (f == 1 && s->plan.support == ISMPC_ROBOT_STATE_T_SUPPORT_LEFT))
            continue;
        lo[0] = fmin(lo[0], pos[0] - 0.5 * p->d_zx);
        hi[0] = fmax(hi[0], pos[0] + 0.5 * p->d_zx);
        lo[1] = fmin(lo[1], pos[1] - 0.5 * p->d_zy);
        hi[1] = fmax(hi[1], pos[1] + 0.5 * p->d_zy);
    }
    for (a = 0; a < 2; a++) {
        const double c = st->com_pos[a], v = st->com_vel[a];
        double z = c + v / w; /* the DCM */
        z = z < lo[a] ? lo[a] : z > hi[a] ? hi[a] : z;
        b->zmp[a] = z;
        b->zmp_vel[a] = (z - st->zmp[a]) / T;
        b->com_pos[a] = z + (c - z) * ch + v / w * sh;
        b->com_vel[a] = (c - z) * w * sh + v * ch;
        b->com_acc[a] = w * w * (b->com_pos[a] - z);
    }
    for (a = 0; a < 3; a++)
        b->lfoot_vel[a] = b->rfoot_vel[a] = 0.0;
    b->lfoot_yaw_rate = b->rfoot_yaw_rate = 0.0;
}

/* Apply the fresh plan if any, step one period, time it. @return -1 if the physics failed. */
static int step_plant(simd_t *s)
{
    ismpc_status st;
    double t0;
    if (s->plan_fresh) {
        if (s->no_plan_ticks >= BRIDGE_AFTER) {
            fprintf(stderr, "simd: t = %.3f s: plans again after %ld ticks bridged\n",
                    1e-6 * (double)robot_us(s), s->no_plan_ticks - BRIDGE_AFTER + 1);
            fault_clear(s, ISMPC_STATUS_T_FAULT_LOCKSTEP_TIMEOUT);
        }
        s->no_plan_ticks = 0;
        s->have_plan = 1;
    } else if (!s->opt.lockstep && s->have_plan && ++s->no_plan_ticks >= BRIDGE_AFTER) {
        if (s->no_plan_ticks == BRIDGE_AFTER)
            raise_fault(s, ISMPC_STATUS_T_FAULT_LOCKSTEP_TIMEOUT,
                        "no plan on %s for %d ticks: bridging (feet held, ZMP at the DCM within "
                        "the support) until the controller answers again", s->ch.plan, BRIDGE_AFTER);
        bridge_plan(s, &s->plan);
        s->plan_fresh = 1;
        s->bridged_ticks++;
        s->stale_ticks++;
    }
    if (s->plan_fresh) {
        st = s->ops->apply_plan(s->plant, &s->plan);
        s->plan_fresh = 0;
        if (st != ISMPC_OK) {
            s->msgs_dropped++;
            raise_fault(s, st == ISMPC_ERR_NUMERIC ? ISMPC_STATUS_T_FAULT_CMD_NONFINITE
                                                   : ISMPC_STATUS_T_FAULT_CMD_BAD_MODE,
                        "plan seq %lld (state_seq %lld) refused: %s; holding the last reference",
                        (long long)s->plan.seq, (long long)s->plan.state_seq,
                        st == ISMPC_ERR_NUMERIC ? "NaN/inf in its ZMP or feet" : "support code out of range");
        }
    } else {
        s->stale_ticks++;
    }
    t0 = ismpc_clock_mono_s();
    st = s->ops->step(s->plant);
    simd_timing_add(&s->timing, 1e6 * (ismpc_clock_mono_s() - t0));
    if (st != ISMPC_OK) {
        raise_fault(s, ISMPC_STATUS_T_FAULT_FALL, "the plant's physics failed: %s", ismpc_status_str(st));
        s->run_state = ISMPC_STATUS_T_STATE_FAULT;
        publish_status(s);
        return -1;
    }
    s->k++;
    s->ticks++;
    return 0;
}

/* After a step: a fall ends the run. @return 1 if fallen (state and status published). */
static int check_fall(simd_t *s)
{
    char why[256];
    if (!s->ops->fallen(s->plant, why, sizeof why))
        return 0;
    publish_state(s);
    raise_fault(s, ISMPC_STATUS_T_FAULT_FALL, "the robot fell: %s", why);
    s->run_state = ISMPC_STATUS_T_STATE_FAULT;
    publish_status(s);
    return 1;
}

/* Lockstep start handshake. @return SIMD_EXIT_OK to run (or to stop if a signal came). */
static int wait_for_controller(simd_t *s)
{
    const double t_end = ismpc_clock_mono_s() + 1e-3 * s->opt.start_timeout_ms;
    double next_ready = 0.0;
    while (!s->controller_ready) {
        double now = ismpc_clock_mono_s(), until;
        process_commands(s);
        if (stopping(s))
            return SIMD_EXIT_OK;
        if (now >= t_end) {
            fprintf(stderr, "simd: no controller: no status READY or RUNNING on %s within %d ms "
                            "(--start-timeout-ms); is ismpcd running, on the same LCM URL and "
                            "channel prefix?\n", s->ch.status_ismpcd, s->opt.start_timeout_ms);
            return SIMD_EXIT_INIT;
        }
        if (now >= next_ready) {
            s->run_state = ISMPC_STATUS_T_STATE_READY;
            publish_status(s);
            next_ready = now + READY_PERIOD_S;
        }
        until = next_ready < t_end ? next_ready : t_end;
        if (handle_lcm(s, (int)ceil(1e3 * (until - now))) < 0)
            return SIMD_EXIT_INIT;
    }
    return SIMD_EXIT_OK;
}

static int run_lockstep(simd_t *s)
{
    const double timeout = 1e-3 * s->opt.lockstep_timeout_ms;
    int rc = wait_for_controller(s);
    if (rc != SIMD_EXIT_OK || stopping(s))
        return rc;
    /* the handshake is over: no more status_t decoding (it allocates its name) */
    lcm_unsubscribe(s->lcm, s->sub_ctrl);
    s->sub_ctrl = NULL;
    set_run_state(s, ISMPC_STATUS_T_STATE_RUNNING);
    s->run_wall_start = ismpc_clock_mono_s();

    for (;;) {
        double deadline;
        process_commands(s);
        if (stopping(s))
            return SIMD_EXIT_OK;
        if (s->paused) {
            set_run_state(s, ISMPC_STATUS_T_STATE_READY);
            if (handle_lcm(s, WAIT_SLICE_MS) < 0)
                return SIMD_EXIT_FAULT;
            maybe_status(s);
            continue;
        }
        set_run_state(s, s->in_timeout ? ISMPC_STATUS_T_STATE_FAULT : ISMPC_STATUS_T_STATE_RUNNING);
        if (s->total_ticks >= 0 && s->k >= s->total_ticks)
            return SIMD_EXIT_OK;

        s->plan_fresh = 0;
        s->awaiting = s->k;
        publish_state(s);
        s->timeout_since = ismpc_clock_mono_s();
        deadline = s->timeout_since + timeout;
        while (!s->plan_fresh) {
            double now = ismpc_clock_mono_s();
            int slice = (int)ceil(1e3 * (deadline - now));
            if (slice > WAIT_SLICE_MS)
                slice = WAIT_SLICE_MS;
            if (slice < 0)
                slice = 0;
            if (handle_lcm(s, slice) < 0)
                return SIMD_EXIT_FAULT;
            if (process_commands(s) || stopping(s))
                break; /* reset: publish state 0; stop: finish */
            if (s->status_due)
                publish_status(s);
            if (s->plan_fresh)
                break;
            now = ismpc_clock_mono_s();
            if (now >= deadline) {
                if (!s->in_timeout)
                    s->fault_printed[ISMPC_STATUS_T_FAULT_LOCKSTEP_TIMEOUT] = 0;
                raise_fault(s, ISMPC_STATUS_T_FAULT_LOCKSTEP_TIMEOUT,
                            "no plan answering state %ld on %s within %d ms%s", s->k, s->ch.plan,
                            s->opt.lockstep_timeout_ms,
                            s->opt.exit_on_fault ? ": exiting (--exit-on-fault)"
                                                 : "; holding, publishing the same state again");
                s->in_timeout = 1;
                s->run_state = ISMPC_STATUS_T_STATE_FAULT;
                publish_status(s);
                if (s->opt.exit_on_fault)
                    return SIMD_EXIT_FAULT;
                publish_state(s);
                deadline = now + timeout;
            }
            maybe_status(s);
        }
        if (!s->plan_fresh)
            continue;
        if (s->in_timeout) {
            fprintf(stderr, "simd: t = %.3f s: plan for state %ld arrived after %.1f s; running again\n",
                    1e-6 * (double)robot_us(s), s->k, ismpc_clock_mono_s() - s->timeout_since);
            s->in_timeout = 0;
            fault_clear(s, ISMPC_STATUS_T_FAULT_LOCKSTEP_TIMEOUT);
            set_run_state(s, ISMPC_STATUS_T_STATE_RUNNING);
        }
        if (step_plant(s) != 0 || check_fall(s))
            return SIMD_EXIT_FAULT;
        maybe_status(s);
    }
}

static int run_realtime(simd_t *s)
{
    const long long tick_ns = s->opt.rt_factor > 0.0
                                  ? llround(1e9 * s->setup.plant.period / s->opt.rt_factor) : 0;
    struct timespec next;
    int late = 0;
    clock_gettime(CLOCK_MONOTONIC, &next);
    set_run_state(s, ISMPC_STATUS_T_STATE_RUNNING);
    s->run_wall_start = ismpc_clock_mono_s();
    publish_state(s);
    for (;;) {
        int i, reset;
        for (i = 0; i < DRAIN_MAX; i++) {
            const int r = handle_lcm(s, 0);
            if (r < 0)
                return SIMD_EXIT_FAULT;
            if (r == 0)
                break;
        }
        reset = process_commands(s);
        if (stopping(s))
            return SIMD_EXIT_OK;
        if (reset) {
            publish_state(s); /* state 0 again; the physics resumes next tick */
        } else if (s->paused) {
            set_run_state(s, ISMPC_STATUS_T_STATE_READY);
        } else {
            set_run_state(s, ISMPC_STATUS_T_STATE_RUNNING);
            if (s->total_ticks >= 0 && s->k >= s->total_ticks)
                return SIMD_EXIT_OK;
            if (step_plant(s) != 0 || check_fall(s))
                return SIMD_EXIT_FAULT;
            publish_state(s);
        }
        maybe_status(s);

        if (tick_ns > 0 || s->paused) {
            struct timespec now;
            ismpc_clock_timespec_add_ns(&next, tick_ns > 0 ? tick_ns : 1000000LL * WAIT_SLICE_MS / 10);
            clock_gettime(CLOCK_MONOTONIC, &now);
            if (ismpc_clock_timespec_after(&now, &next)) {
                if (!s->paused) {
                    s->deadline_misses++;
                    raise_fault(s, ISMPC_STATUS_T_FAULT_DEADLINE,
                                "tick %ld overran its %.3f ms period (counted in deadline_misses)",
                                s->k, 1e-6 * (double)tick_ns);
                    if (!late)
                        publish_status(s);
                }
                late = 1;
                next = now; /* skip the missed periods: no catch-up burst */
            } else {
                late = 0;
                while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL) == EINTR &&
                       !ismpc_signals_stop_requested()) {
                }
            }
        }
    }
}

/* --- init and main ----------------------------------------------------------------------- */

static int subscribe(simd_t *s)
{
    s->sub_plan = lcm_subscribe(s->lcm, s->ch.plan, on_plan, s);
    s->sub_cmd = lcm_subscribe(s->lcm, s->ch.sim_cmd, on_sim_cmd, s);
    if (s->opt.lockstep)
        s->sub_ctrl = lcm_subscribe(s->lcm, s->ch.status_ismpcd, on_ctrl_status, s);
    if (!s->sub_plan || !s->sub_cmd || (s->opt.lockstep && !s->sub_ctrl)) {
        fprintf(stderr, "simd: cannot subscribe to %s, %s, %s\n", s->ch.plan, s->ch.sim_cmd,
                s->ch.status_ismpcd);
        return -1;
    }
    return 0;
}

static int alloc_buffers(simd_t *s)
{
    memset(&s->state, 0, sizeof s->state);
    memset(&s->status, 0, sizeof s->status);
    strcpy(s->status_name, "simd");
    s->status.name = s->status_name;
    s->status.pid = (int32_t)getpid();
    s->status.gait_mode = -1;
    s->state_buf_len = ismpc_robot_state_t_encoded_size(&s->state);
    s->status_buf_len = ismpc_status_t_encoded_size(&s->status);
    s->state_buf = (uint8_t *)malloc((size_t)s->state_buf_len);
    s->status_buf = (uint8_t *)malloc((size_t)s->status_buf_len);
    if (!s->state_buf || !s->status_buf) {
        fprintf(stderr, "simd: out of memory for message buffers\n");
        return -1;
    }
    return 0;
}

static void print_summary(const simd_t *s)
{
    simd_plant_physics_t phys;
    double p50, p99, max;
    simd_timing_summary((simd_timing_t *)&s->timing, &p50, &p99, &max);
    fprintf(stderr, "simd: stopped at t = %.3f s after %lld ticks (%s); step p50 %.0f / p99 %.0f / "
                    "max %.0f us; %lld messages in, %lld dropped (%lld stray plans); %lld ticks "
                    "without a fresh plan (%lld bridged); %lld plans of before a reset dropped; "
                    "%lld deadline misses; %lld lockstep timeouts or bridged stalls\n",
            1e-6 * (double)robot_us(s), (long long)s->ticks,
            s->opt.lockstep ? "lockstep" : s->opt.rt_priority > 0 ? "real time, SCHED_FIFO" : "real time",
            p50, p99, max, (long long)s->msgs_rx, (long long)s->msgs_dropped, (long long)s->strays,
            (long long)s->stale_ticks, (long long)s->bridged_ticks, (long long)s->old_epoch_plans,
            (long long)s->deadline_misses, (long long)s->fault_count[ISMPC_STATUS_T_FAULT_LOCKSTEP_TIMEOUT]);
    if (s->opt.lockstep && s->answer_latency.count > 0) {
        /* from the last publication of each answered state (a republished one: the last copy) */
        simd_timing_summary((simd_timing_t *)&s->answer_latency, &p50, &p99, &max);
        if (s->ticks > s->answer_latency.count)
            fprintf(stderr, "simd: lockstep answer latency over the last %d of %lld ticks: ",
                    s->answer_latency.count, (long long)s->ticks);
        else
            fprintf(stderr, "simd: lockstep answer latency over %d ticks: ", s->answer_latency.count);
        fprintf(stderr, "p50 %.0f us, p99 %.0f us, max %.0f us\n", p50, p99, max);
    }
    if (s->run_wall_start > 0.0) {
        /* simulated time of every tick stepped (resets included) over the wall time of the loop */
        const double sim_s = (double)s->ticks * s->setup.plant.period;
        const double wall_s = ismpc_clock_mono_s() - s->run_wall_start;
        fprintf(stderr, "simd: real-time factor %.2f (%.3f s simulated in %.3f s wall%s)\n",
                wall_s > 0.0 ? sim_s / wall_s : 0.0, sim_s, wall_s,
                s->opt.lockstep ? ", the controller in the loop" : "");
    }
    if (simd_plant_physics(s->ops, s->plant, &phys))
        fprintf(stderr, "simd: physics step (%s) p50 %.0f / p99 %.0f / max %.0f us over %lld steps; "
                        "%lld solver messages\n",
                s->setup.plant.stepper == SIMD_STEPPER_QUICK ? "dWorldQuickStep" : "dWorldStep",
                phys.step_p50_us, phys.step_p99_us, phys.step_max_us, phys.steps,
                phys.solver_messages);
}

static void cleanup(simd_t *s)
{
    if (s->lcm) {
        if (s->sub_plan)
            lcm_unsubscribe(s->lcm, s->sub_plan);
        if (s->sub_cmd)
            lcm_unsubscribe(s->lcm, s->sub_cmd);
        if (s->sub_ctrl)
            lcm_unsubscribe(s->lcm, s->sub_ctrl);
        lcm_destroy(s->lcm);
    }
    if (s->ops && s->plant)
        s->ops->destroy(s->plant);
    free(s->state_buf);
    free(s->status_buf);
}

int main(int argc, char **argv)
{
    static simd_t s; /* large (command queue, timing ring): not on the stack */
    char err[768];
    int rc;

    rc = simd_parse_args(argc, argv, &s.opt);
    if (rc != SIMD_EXIT_OK)
        return rc < 0 ? SIMD_EXIT_OK : rc;
    rc = simd_load_setup(&s.opt, NULL, &s.setup, err, sizeof err);
    if (rc != SIMD_EXIT_OK) {
        fprintf(stderr, "simd: %s\n", err);
        return rc;
    }
    s.ops = simd_plant_find(s.opt.plant);
    if (s.ops->create(&s.setup.plant, &s.plant, err, sizeof err) != ISMPC_OK) {
        fprintf(stderr, "simd: --plant %s: %s\n", s.opt.plant, err);
        return SIMD_EXIT_INIT;
    }
    s.period_us = (int64_t)llround(s.setup.plant.period * 1e6);
    s.total_ticks = ticks_of(s.setup.duration, s.setup.plant.period);
    s.awaiting = -1;
    s.last_plan_seq = -1;
    s.run_state = ISMPC_STATUS_T_STATE_STARTING;
    ismpc_channel_names(&s.ch, s.opt.prefix);

    { /* before lcm_create(): liblcm's receive thread inherits it */
        char why[128];
        if (ismpc_rt_enter(s.opt.rt_priority, why, sizeof why) != 0) {
            fprintf(stderr, "simd: warning: SCHED_FIFO priority %d: %s; normal scheduling (a "
                            "loaded machine can delay ticks past their period)\n",
                    s.opt.rt_priority, why);
            s.opt.rt_priority = 0;
        }
    }
    s.lcm = ismpc_lcm_open(s.opt.lcm_url, err, sizeof err);
    if (!s.lcm) {
        fprintf(stderr, "simd: %s\n", err);
        cleanup(&s);
        return SIMD_EXIT_INIT;
    }
    if (subscribe(&s) != 0 || alloc_buffers(&s) != 0) {
        cleanup(&s);
        return SIMD_EXIT_INIT;
    }
    add_scenario_pushes(&s);

    ismpc_signals_catch_stop();

    publish_status(&s); /* STARTING */
    rc = s.opt.lockstep ? run_lockstep(&s) : run_realtime(&s);
    s.run_state = ISMPC_STATUS_T_STATE_STOPPING;
    publish_status(&s);
    if (!s.opt.quiet)
        print_summary(&s);
    cleanup(&s);
    return rc;
}
