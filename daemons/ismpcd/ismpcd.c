/*
 * ismpcd: the IS-MPC gait generator over LCM.
 *
 * Subscribes <prefix>GAIT_CMD (gait_command_t) and <prefix>STATE (robot_state_t); publishes
 * <prefix>PLAN (plan_t) every tick and <prefix>STATUS_ISMPCD (status_t) at --stats-interval and
 * on transitions. One tick = one call of ismpc_gait_tick(): footsteps, the IS-MPC QP, swing.
 *
 * Lockstep (--lockstep): one tick per received state, answering its seq; robot time is the
 * state's utime. Real-time (default): a tick as soon as a fresh state arrives, and 1.5 periods
 * after the last tick on the model's own state when none comes (run_realtime()).
 * Closed loop (default): each tick starts from the measured CoM position and velocity of the
 * state, the ZMP from the model's own prediction (Sec. VI-B). --open-loop: the model's own state.
 * --observer-gain L < 1 (or observer_gain of models/<robot>/ismpcd.conf): a state observer,
 * x^ = x_pred + L (x_meas - x_pred) for the CoM position and velocity (x_pred: the model's state
 * at t_k predicted by the last tick), so that one-tick disturbances of the measurement (touchdown
 * impacts, the soles' rocking) are filtered while a push is still taken in within a few ticks
 * (daemons/README.md, Notes).
 * An infeasible hard QP: first the pullback (pullback = prediction, set here; ismpc_mpc_solve()):
 * the hard QP solved from the model's own prediction when the state's DCM is within pullback_max of
 * it, reported in the plan (pullback_dcm) and counted in the status (pullbacks); else the soft
 * fallback (fallback = soft, also set here), flagged and counted, with the QP_INFEASIBLE fault. A
 * config file can turn either off (pullback = none, fallback = none).
 * Deadline guard (--tick-budget, default 0.7 of the period in real time): the QP solves of a
 * tick stop once that much time has passed since its release (ismpc_gait_set_deadline(), read on
 * the clock the generator times its solves with), and the tick answers with the last plan shifted
 * on by one tick (the MPC's own prediction, ismpc_mpc_set_deadline()), flagged QP_DEADLINE in the
 * plan and counted under FAULT_DEADLINE in the status. fault_count[FAULT_DEADLINE] counts these
 * and the overruns; deadline_misses counts the overruns alone.
 * Scheduling (--rt-priority, default ISMPCD_DEFAULT_RT_PRIORITY in real time, off in lockstep):
 * SCHED_FIFO for every thread, asked for before liblcm starts its receive thread; without the
 * right to it, a warning and normal scheduling.
 *
 * Nothing is allocated and nothing is printed inside a tick: plans and statuses are encoded into
 * buffers allocated at start-up and handed to lcm_publish(); the generated *_publish() (which
 * allocates) is not used. Faults are counted per code and reported in the status.
 *
 * Bad input and faults (daemons/README.md has the table): a state that is not finite, beyond the
 * robot's plausibility bounds (ismpcd_bounds_for()) or far in the future is dropped and counted
 * and does not move the clock; a state numbered 0, or a run of states consistently out of time
 * order, is a new epoch (simd reset or restarted, a robot's clock restarted): the generator starts
 * again where the robot stands. A generator error or a plan with NaN/inf is never published: the
 * last finite plan's references are held (QP_NOT_RUN, FAULT_GAIT) and the generator starts again
 * from the next state. Commands are timed on the generator's own clock (its ticks).
 *
 * Exit codes: 0 stopped (signal or --duration), 1 usage, 2 initialisation failed, 3 fault
 * (--exit-on-fault and a QP could not be solved or the generator failed).
 */
#include <errno.h>
#include <getopt.h>
#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/select.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include "ismpc.h"
#include "ismpc_channels.h"
#include "ismpc_clock.h"
#include "ismpc_gait_command_t.h"
#include "ismpc_lcm_open.h"
#include "ismpc_number.h"
#include "ismpc_plan_t.h"
#include "ismpc_qp_file.h"
#include "ismpc_robot_conf.h"
#include "ismpc_robot_state_t.h"
#include "ismpc_seq_gap.h"
#include "ismpc_signals.h"
#include "ismpc_status_t.h"
#include "ismpcd_input.h"
#include "ismpcd_plan.h"
#include "ismpc_realtime.h"

/** Most QPs --dump-qp writes. */
#define ISMPCD_MAX_DUMPS 20
/** The daemon's default time budget of a real-time tick's QP solves, a fraction of the period. */
#define ISMPCD_DEFAULT_TICK_BUDGET 0.7
#define ISMPCD_DEFAULT_RT_PRIORITY 40 /* below simd's 45: the robot's side comes first */

#define EXIT_USAGE 1
#define EXIT_INIT 2
#define EXIT_FAULT 3

#define N_FAULTS 16
#define TICK_RING 1024
#define READY_PERIOD_US 100000
#define OWN_RING 64 /* plans remembered to recognise our own on the bus */

typedef struct {
    /* options */
    const char *lcm_url, *robot, *config, *prefix, *dump_dir, *models;
    int obs_gain_given; /* --observer-gain given: it overrides ismpcd.conf */
    int dumped; /* QPs written to dump_dir so far */
    ismpcd_swing_filter_t swing_filter;
    double obs_gain;
    int lockstep, open_loop, mlock, rt_priority, exit_on_fault, quiet;
    double cmd_timeout, stats_interval, duration;
    double tick_budget;      /* fraction of the period (0: no deadline; < 0: not given) */

    /* set-up */
    lcm_t *lcm;
    ismpc_channel_names_t ch;
    ismpc_params_t p;
    ismpcd_limits_t lim;
    int64_t period_us;
    void *gait_mem;
    size_t gait_bytes;
    ismpc_gait_t *gait;
    uint8_t *plan_buf, *status_buf;
    int plan_cap, status_cap;

    /* run state */
    int daemon_state;        /* ISMPC_STATUS_T_STATE_* */
    long tick;               /* next gait tick */
    double t0;               /* s, robot time of gait tick 0 */
    int64_t robot_utime;     /* us, robot time of the last tick */
    double release_us;       /* us, monotonic release time of the real-time tick being run */
    ismpc_mpc_state_t model; /* the model's state at the next tick */
    ismpc_plan_t plan;
    int64_t plan_seq, status_seq;
    ismpc_robot_state_t state; /* latest accepted state */
    int have_state, state_fresh;
    ismpcd_state_track_t track;
    ismpcd_bounds_t bounds;  /* plausibility bounds of the robot's states */
    int restart_gait;        /* start the generator again from the next tick's state: a new
                                epoch, a generator error, a non-finite plan, a fall ended */
    int fallen;              /* the last state carried FLAG_FALLEN */
    ismpc_plan_t last_good;  /* the last plan published with finite references */
    int64_t own_seq[OWN_RING]; /* the last plans published (seq, tick_us): a plan on the plan */
    double own_tick_us[OWN_RING]; /* channel that is none of them has another publisher */
    int own_pos, other_seen;
    int64_t other_plans;     /* plans of another publisher seen on the plan channel */

    /* command */
    ismpcd_command_t cmd;    /* the last accepted command */
    int have_cmd, stale, cmd_pending; /* pending: applied when the generator (re)starts */
    int64_t cmd_seq;
    double cmd_rx_time;      /* s, generator time (gait_clock()) the command was received */

    /* counters */
    int64_t fault_count[N_FAULTS];
    int32_t last_fault;
    int64_t last_fault_utime;
    int64_t ticks, deadline_misses, fallbacks, pullbacks, msgs_rx, msgs_dropped, open_loop_ticks;
    int64_t msgs_lost;       /* commands and states missing from their senders' seq */
    ismpc_seq_gap_t cmd_gaps, state_gaps;
    double tick_us[TICK_RING];
    int ring_n, ring_pos;
    int failed;              /* the generator returned an error: exit with EXIT_FAULT */
} ismpcd_t;

static void raise_fault(ismpcd_t *d, int code)
{
    if (code <= 0)
        return;
    if (code < N_FAULTS)
        d->fault_count[code]++; /* codes from N_FAULTS on have no counter in status_t */
    d->last_fault = code;
    d->last_fault_utime = d->robot_utime;
}

/* @p lost messages found missing before the one just received (FAULT_MSG_LOST: one per gap). */
static void count_lost(ismpcd_t *d, int64_t lost)
{
    if (lost <= 0)
        return;
    d->msgs_lost += lost;
    raise_fault(d, ISMPC_STATUS_T_FAULT_MSG_LOST);
}

/* The generator's clock, s: the time of its last tick (ticks x delta since it started; 0 before
 * the first). Commands are timed and go stale on it, not on the states' robot time: a state whose
 * time jumps (or states that stop coming, in real time) neither delays a command nor ages it.
 * Without jumps it is the robot time of the last state minus that of the first. */
static double gait_clock(const ismpcd_t *d)
{
    return d->gait && d->tick > 0 ? (double)(d->tick - 1) * d->p.delta : 0.0;
}

/* ---- status ------------------------------------------------------------------------------- */

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static void publish_status(ismpcd_t *d)
{
    ismpc_status_t s;
    double sorted[TICK_RING];
    char name[] = "ismpcd";
    int i, len;
    memset(&s, 0, sizeof s);
    s.utime = d->robot_utime;
    s.seq = d->status_seq++;
    s.wall_utime = ismpc_clock_wall_us();
    s.name = name;
    s.pid = (int32_t)getpid();
    s.state = (int8_t)d->daemon_state;
    s.gait_mode = d->gait ? d->plan.gait_mode : ISMPC_PLAN_T_GAIT_STANDING;
    s.fault_code = d->last_fault;
    s.fault_utime = d->last_fault_utime;
    for (i = 0; i < N_FAULTS; i++)
        s.fault_count[i] = d->fault_count[i];
    s.rate_hz = d->lockstep ? 0.0 : 1.0 / d->p.delta;
    s.ticks = d->ticks;
    if (d->ring_n > 0) {
        memcpy(sorted, d->tick_us, (size_t)d->ring_n * sizeof(double));
        qsort(sorted, (size_t)d->ring_n, sizeof(double), cmp_double);
        s.tick_p50_us = sorted[(d->ring_n - 1) / 2];
        s.tick_p99_us = sorted[(int)ceil(0.99 * d->ring_n) - 1];
        s.tick_max_us = sorted[d->ring_n - 1];
    }
    s.deadline_misses = d->deadline_misses;
    s.fallbacks = d->fallbacks;
    s.pullbacks = d->pullbacks;
    s.msgs_rx = d->msgs_rx;
    s.msgs_dropped = d->msgs_dropped;
    s.msgs_lost = d->msgs_lost;
    s.last_cmd_age = d->have_cmd ? gait_clock(d) - d->cmd_rx_time : -1.0;
    len = ismpc_status_t_encode(d->status_buf, 0, d->status_cap, &s);
    if (len > 0)
        lcm_publish(d->lcm, d->ch.status_ismpcd, d->status_buf, (unsigned int)len);
}

static void set_state(ismpcd_t *d, int state)
{
    if (d->daemon_state == state)
        return;
    d->daemon_state = state;
    publish_status(d);
}

/* ---- the gait generator ------------------------------------------------------------------- */

static int seg_moves(const ismpc_velocity_segment_t *s)
{
    return s->vx != 0.0 || s->vy != 0.0 || s->omega != 0.0;
}

/* Hand an accepted command to the generator; its segments start at generator time `t_gait`.
 * @return 0, or -1 if the generator refused its velocity profile (segment times that round to
 * non-increasing ones, e.g. a preview segment 1e-17 s after receipt): the command is then not
 * applied and nothing changed. */
static int apply_command(ismpcd_t *d, const ismpcd_command_t *c, double t_gait)
{
    ismpc_velocity_segment_t seg[ISMPCD_MAX_SEGMENTS];
    int i, moves = 0;
    for (i = 0; i < c->n_seg; i++)
        moves |= seg_moves(&c->seg[i]);
    if (c->mode == ISMPC_GAIT_COMMAND_T_MODE_PAUSE || c->mode == ISMPC_GAIT_COMMAND_T_MODE_STOP ||
        (c->mode == ISMPC_GAIT_COMMAND_T_MODE_WALK && !moves)) {
        /* Every stop goes through the gait's pause, with the velocity profile left as it is: the
         * step in progress lands as planned with the command it started with, and the next one
         * is the last. A zero command arriving just before a lift-off would make that step the
         * last one, longer, and can leave the QP infeasible (ismpc_gait_update_velocity()). */
        ismpc_gait_set_step_in_place(d->gait, 0);
        ismpc_gait_set_paused(d->gait, 1);
        return 0;
    }
    for (i = 0; i < c->n_seg; i++) {
        seg[i] = c->seg[i];
        seg[i].t = t_gait + c->seg[i].t;
    }
    if (c->mode == ISMPC_GAIT_COMMAND_T_MODE_STEP_IN_PLACE) {
        /* the zero command from the next step on, for the same reason as a stop's */
        seg[0].t = ismpc_gait_step_boundary(d->gait, t_gait);
    }
    /* steps under way keep their command */
    if (ismpc_gait_update_velocity(d->gait, seg, c->n_seg) != ISMPC_OK)
        return -1;
    ismpc_gait_set_paused(d->gait, 0);
    ismpc_gait_set_step_in_place(d->gait, c->mode == ISMPC_GAIT_COMMAND_T_MODE_STEP_IN_PLACE);
    return 0;
}

/* Start the generator standing where the robot is (the measured feet and CoM), or at the
 * preset's standing pose when there is no state. */
static int start_gait(ismpcd_t *d, const ismpc_robot_state_t *st)
{
    ismpc_gait_start_t start;
    char err[256];
    memset(&start, 0, sizeof start);
    if (st) {
        start.left[0] = st->lfoot_pos[0];
        start.left[1] = st->lfoot_pos[1];
        start.left[2] = ismpcd_quat_yaw(st->lfoot_quat);
        start.right[0] = st->rfoot_pos[0];
        start.right[1] = st->rfoot_pos[1];
        start.right[2] = ismpcd_quat_yaw(st->rfoot_quat);
        start.com[0] = st->com_pos[0];
        start.com[1] = st->com_pos[1];
        d->t0 = (double)st->utime * 1e-6;
    } else {
        start.left[1] = 0.5 * d->p.ell;
        start.right[1] = -0.5 * d->p.ell;
        d->t0 = 0.0;
    }
    if (ismpc_gait_init(&d->gait, d->gait_mem, d->gait_bytes, &d->p, &start, err, sizeof err) != ISMPC_OK) {
        fprintf(stderr, "ismpcd: cannot start the gait generator: %s\n", err);
        return -1;
    }
    ismpc_gait_set_clock(d->gait, ismpc_clock_now_us, NULL);
    memset(&d->model, 0, sizeof d->model);
    d->model.x[0] = start.com[0];
    d->model.y[0] = start.com[1];
    if (st) {
        /* resume from the measured state: its CoM velocity and ZMP */
        d->model.x[1] = st->com_vel[0];
        d->model.y[1] = st->com_vel[1];
        d->model.x[2] = st->zmp[0];
        d->model.y[2] = st->zmp[1];
    } else {
        d->model.x[2] = start.com[0];
        d->model.y[2] = start.com[1];
    }
    d->plan.com_pos[0] = d->model.x[0];
    d->plan.com_pos[1] = d->model.y[0];
    d->plan.com_pos[2] = d->p.h_c;
    d->plan.zmp[0] = d->model.x[2];
    d->plan.zmp[1] = d->model.y[2];
    d->tick = 0;
    memset(&d->swing_filter, 0, sizeof d->swing_filter);
    d->last_good = d->plan;
    d->restart_gait = 0;
    if (d->cmd_pending && !d->fallen) { /* fallen: it waits for the robot to be up again */
        /* a fresh generator takes any profile that passed ismpcd_check_command() */
        (void)apply_command(d, &d->cmd, 0.0);
        d->cmd_pending = 0;
    }
    return 0;
}

/* Start the generator again from @p st (NULL: the last accepted state, if any): a new epoch of the
 * robot's clock, a generator error, a non-finite plan or the end of a fall. As a restarted ismpcd
 * would, it stands where the robot is and takes the last command again (unless it went stale);
 * the command's age carries over. */
static int restart_gait(ismpcd_t *d, const ismpc_robot_state_t *st)
{
    const double age = d->have_cmd ? gait_clock(d) - d->cmd_rx_time : 0.0;
    if (!st && d->have_state)
        st = &d->state;
    d->gait = NULL;
    if (d->have_cmd && !d->stale)
        d->cmd_pending = 1;
    if (start_gait(d, st) != 0)
        return -1;
    d->cmd_rx_time = -age;
    return 0;
}

static void check_stale(ismpcd_t *d, double now)
{
    if (!d->have_cmd || d->stale || d->cmd_timeout <= 0.0 || now - d->cmd_rx_time <= d->cmd_timeout)
        return;
    {
        /* stop in place through the normal gait */
        /* a stop through the gait's pause (see apply_command()) */
        ismpc_gait_set_step_in_place(d->gait, 0);
        ismpc_gait_set_paused(d->gait, 1);
        d->stale = 1;
        raise_fault(d, ISMPC_STATUS_T_FAULT_CMD_STALE);
    }
}

/* --dump-qp: write the tick's QP (the expansion allocates and the file is written here, in the
 * tick: a debugging aid only). */
static void dump_qp(ismpcd_t *d)
{
    const ismpc_qp_problem_t *qp = ismpc_mpc_last_qp(ismpc_gait_mpc(d->gait));
    char path[512], err[256];
    if (!qp || d->dumped >= ISMPCD_MAX_DUMPS)
        return;
    snprintf(path, sizeof path, "%s/qp_%06ld.qp", d->dump_dir, (long)d->tick);
    if (ismpc_qp_file_write(path, qp, err, sizeof err) != 0)
        fprintf(stderr, "ismpcd: --dump-qp: %s\n", err);
    d->dumped++;
}

/* A plan with NaN/inf in its references is never published: the last finite plan's references
 * are (the tick's identity and timing fields stay), flagged QP_NOT_RUN, with FAULT_GAIT, and the
 * generator, whose state the NaN came from, starts again from the next state. */
static void hold_last_good(ismpcd_t *d)
{
    ismpc_plan_t p = d->last_good;
    p.utime = d->plan.utime;
    p.seq = d->plan.seq;
    p.state_seq = d->plan.state_seq;
    p.state_utime = d->plan.state_utime;
    p.cmd_seq = d->plan.cmd_seq;
    p.tick_us = d->plan.tick_us;
    p.qp_us = isfinite(d->plan.qp_us) ? d->plan.qp_us : 0.0;
    p.qp_status = ISMPC_PLAN_T_QP_NOT_RUN;
    p.qp_iterations = 0;
    p.fallback = 0;
    p.pullback_dcm = 0.0;
    memset(p.com_acc, 0, sizeof p.com_acc);
    memset(p.zmp_vel, 0, sizeof p.zmp_vel);
    d->plan = p;
    raise_fault(d, ISMPC_STATUS_T_FAULT_GAIT);
    d->restart_gait = 1;
    if (d->exit_on_fault)
        d->failed = 1;
}

/* One tick on the latest state (NULL: open loop). Publishes the plan. */
static void run_tick(ismpcd_t *d, const ismpc_robot_state_t *st)
{
    const double t_start = ismpc_clock_mono_us();
    ismpc_gait_output_t out;
    ismpc_mpc_state_t s, next;
    double com_acc[2] = {0.0, 0.0};
    ismpcd_tick_t info;
    ismpc_status rc;
    int len, solved;

    if (!d->gait && start_gait(d, st) != 0) {
        d->failed = 1;
        return;
    }
    if (d->restart_gait && restart_gait(d, st) != 0) {
        d->failed = 1;
        return;
    }
    d->robot_utime = st ? st->utime : (int64_t)llround((d->t0 + (double)d->tick * d->p.delta) * 1e6);
    check_stale(d, (double)d->tick * d->p.delta); /* the generator's time of this tick */
    /* the deadline guard: the solves stop at the budget and the tick answers with the last plan
     * shifted on (out.mpc.deadline); from the release in real time, from the state in lockstep */
    ismpc_gait_set_deadline(d->gait, d->tick_budget > 0.0
                                         ? (d->lockstep ? t_start : d->release_us)
                                               + d->tick_budget * (double)d->period_us
                                         : INFINITY);

    s = d->model;
    if (st && !d->open_loop) {
        /* the state observer: the model's prediction corrected towards the measurement */
        const double L = d->obs_gain;
        s.x[0] += L * (st->com_pos[0] - s.x[0]);
        s.x[1] += L * (st->com_vel[0] - s.x[1]);
        s.y[0] += L * (st->com_pos[1] - s.y[0]);
        s.y[1] += L * (st->com_vel[1] - s.y[1]);
    } else if (!d->open_loop) {
        d->open_loop_ticks++; /* closed loop without a fresh state: the model's own */
    }
    rc = ismpc_gait_tick(d->gait, d->tick, &s, NULL, &next, com_acc, &out);
    if (rc != ISMPC_OK) {
        /* the previous references are held (the plan says QP_NOT_RUN) and the generator starts
         * again from the next state; --exit-on-fault: exit 3 instead */
        raise_fault(d, ISMPC_STATUS_T_FAULT_GAIT);
        d->plan.qp_status = ISMPC_PLAN_T_QP_NOT_RUN;
        d->restart_gait = 1;
        if (d->exit_on_fault)
            d->failed = 1;
    }
    solved = rc == ISMPC_OK && out.mpc.qp.status == ISMPC_QP_SOLVED;
    if (rc == ISMPC_OK) {
        if (out.mpc.pulled_back)
            d->pullbacks++;
        if (out.mpc.deadline)
            raise_fault(d, ISMPC_STATUS_T_FAULT_DEADLINE); /* guarded, not overrun */
        if (out.mpc.fallback) {
            d->fallbacks++;
            raise_fault(d, ISMPC_STATUS_T_FAULT_QP_INFEASIBLE);
        }
        if (!solved) {
            if (out.mpc.hard_status == ISMPC_QP_INFEASIBLE)
                raise_fault(d, ISMPC_STATUS_T_FAULT_QP_INFEASIBLE);
            raise_fault(d, ISMPC_STATUS_T_FAULT_QP_FAILED);
            if (d->exit_on_fault)
                d->failed = 1;
        }
        if (d->dump_dir && out.mpc.hard_status != ISMPC_QP_SOLVED)
            dump_qp(d);
        if (solved)
            d->model = next;
        else
            d->model = s; /* hold: the next tick starts again from here */
        info.p = &d->p;
        info.gait = d->gait;
        info.out = &out;
        info.next = &next;
        info.com_acc = com_acc;
        info.tick = d->tick;
        info.t0 = d->t0;
        info.solved = solved;
        info.swing = &d->swing_filter;
        ismpcd_fill_plan(&info, &d->plan);
        if (out.mpc.deadline)
            d->plan.qp_status = ISMPC_PLAN_T_QP_DEADLINE;
        d->plan.qp_us = out.mpc.qp_us;
    }
    d->plan.utime = d->robot_utime;
    d->plan.seq = d->plan_seq++;
    d->plan.state_seq = st ? st->seq : -1;
    d->plan.state_utime = st ? st->utime : -1;
    d->plan.cmd_seq = d->have_cmd ? d->cmd_seq : -1;
    d->plan.tick_us = ismpc_clock_mono_us() - t_start;
    if (!ismpcd_plan_finite(&d->plan))
        hold_last_good(d);
    else if (d->plan.qp_status != ISMPC_PLAN_T_QP_NOT_RUN)
        d->last_good = d->plan;
    len = ismpc_plan_t_encode(d->plan_buf, 0, d->plan_cap, &d->plan);
    if (len > 0)
        lcm_publish(d->lcm, d->ch.plan, d->plan_buf, (unsigned int)len);
    d->own_seq[d->own_pos] = d->plan.seq; /* to tell our plans from another publisher's */
    d->own_tick_us[d->own_pos] = d->plan.tick_us;
    d->own_pos = (d->own_pos + 1) % OWN_RING;
    d->tick_us[d->ring_pos] = d->plan.tick_us;
    d->ring_pos = (d->ring_pos + 1) % TICK_RING;
    if (d->ring_n < TICK_RING)
        d->ring_n++;
    d->ticks++;
    d->tick++;
    if (d->failed)
        d->daemon_state = ISMPC_STATUS_T_STATE_FAULT;
    else if (d->daemon_state != ISMPC_STATUS_T_STATE_RUNNING)
        set_state(d, ISMPC_STATUS_T_STATE_RUNNING);
}

/* ---- LCM handlers ------------------------------------------------------------------------- */

static void on_command(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    ismpcd_t *d = user;
    ismpc_gait_command_t m;
    ismpcd_command_t c;
    int fault;
    (void)channel;
    d->msgs_rx++;
    if (ismpc_gait_command_t_decode(rbuf->data, 0, (int)rbuf->data_size, &m) != (int)rbuf->data_size) {
        d->msgs_dropped++;
        ismpc_seq_gap_reject(&d->cmd_gaps, 0, 0);
        raise_fault(d, ISMPC_STATUS_T_FAULT_DECODE);
        return;
    }
    fault = ismpcd_check_command(&m, &d->lim, &c);
    ismpc_gait_command_t_decode_cleanup(&m);
    if (fault != ISMPC_STATUS_T_FAULT_NONE)
        raise_fault(d, fault);
    if (fault != ISMPC_STATUS_T_FAULT_NONE && fault != ISMPC_STATUS_T_FAULT_CMD_CLAMPED) {
        d->msgs_dropped++;
        ismpc_seq_gap_reject(&d->cmd_gaps, 1, m.seq);
        return; /* rejected: the last valid command stays */
    }
    if (d->gait && !d->fallen && !d->restart_gait) {
        if (apply_command(d, &c, gait_clock(d)) != 0) {
            /* the generator refused it: rejected as a bad preview, the last command stays */
            raise_fault(d, ISMPC_STATUS_T_FAULT_CMD_BAD_MODE);
            d->msgs_dropped++;
            ismpc_seq_gap_reject(&d->cmd_gaps, 1, m.seq);
            return;
        }
    } else {
        d->cmd_pending = 1; /* applied when the generator (re)starts, or the fall ends */
    }
    d->cmd = c;
    d->cmd_rx_time = gait_clock(d);
    d->have_cmd = 1;
    d->stale = 0;
    d->cmd_seq = c.seq;
    count_lost(d, ismpc_seq_gap_accept(&d->cmd_gaps, c.seq));
}

/* Our own plan channel: LCM loops our plans back; any other plan there has another publisher (a
 * second ismpcd on the bus, whose plans the robot would take as ours). Not an input: not counted
 * in msgs_rx; raised as FAULT_SECOND_PUBLISHER (no counter in status_t: fault_code says it). */
static void on_plan_seen(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    ismpcd_t *d = user;
    ismpc_plan_t p;
    int i;
    (void)channel;
    if (ismpc_plan_t_decode(rbuf->data, 0, (int)rbuf->data_size, &p) == (int)rbuf->data_size) {
        for (i = 0; i < OWN_RING; i++)
            if (d->own_seq[i] == p.seq && d->own_tick_us[i] == p.tick_us)
                return;
    }
    d->other_plans++;
    raise_fault(d, ISMPC_STATUS_T_FAULT_SECOND_PUBLISHER);
    if (!d->other_seen)
        fprintf(stderr, "ismpcd: another publisher on %s (a plan that is not ours): is a second ismpcd "
                        "running on this bus and prefix?\n", d->ch.plan);
    d->other_seen = 1;
}

static void on_state(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    ismpcd_t *d = user;
    ismpc_robot_state_t m;
    int fault;
    (void)channel;
    d->msgs_rx++;
    if (ismpc_robot_state_t_decode(rbuf->data, 0, (int)rbuf->data_size, &m) != (int)rbuf->data_size) {
        d->msgs_dropped++;
        ismpc_seq_gap_reject(&d->state_gaps, 0, 0);
        raise_fault(d, ISMPC_STATUS_T_FAULT_DECODE);
        return;
    }
    fault = ismpcd_check_state(&d->track, &m, &d->bounds, d->period_us);
    if (fault != ISMPC_STATUS_T_FAULT_NONE)
        raise_fault(d, fault);
    if (fault == ISMPC_STATUS_T_FAULT_STATE_BACKWARDS || fault == ISMPC_STATUS_T_FAULT_STATE_NONFINITE ||
        fault == ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE) {
        d->msgs_dropped++;
        ismpc_seq_gap_reject(&d->state_gaps, 1, m.seq);
        return; /* the clock does not move: the next good state continues from the last one */
    }
    /* lost: states missing from the seq of this epoch (a new epoch numbers afresh). In real
     * time a state superseded by a newer one before a tick was received: not lost. */
    if (d->track.new_epoch)
        ismpc_seq_gap_reset(&d->state_gaps);
    count_lost(d, ismpc_seq_gap_accept(&d->state_gaps, m.seq));
    if (d->track.new_epoch && d->gait)
        d->restart_gait = 1; /* the robot (or simd) restarted: start again where it stands */
    if (m.flags & ISMPC_ROBOT_STATE_T_FLAG_FALLEN) {
        /* a fallen robot is not walked on: the gait stops (once per fall), commands wait */
        if (!d->fallen) {
            raise_fault(d, ISMPC_STATUS_T_FAULT_FALL);
            if (d->gait) {
                ismpc_gait_set_step_in_place(d->gait, 0);
                ismpc_gait_set_paused(d->gait, 1);
            }
            if (d->have_cmd && !d->stale)
                d->cmd_pending = 1;
        }
        d->fallen = 1;
    } else if (d->fallen) {
        d->fallen = 0; /* up again (a reset): start from where it stands */
        if (d->gait)
            d->restart_gait = 1;
    }
    d->state = m;
    d->have_state = 1;
    d->state_fresh = 1;
    if (d->lockstep && !d->failed) {
        run_tick(d, &d->state);
        d->state_fresh = 0;
    }
}

/* ---- options and set-up ------------------------------------------------------------------- */

static void usage(FILE *f)
{
    fprintf(f,
            "usage: ismpcd [options]\n"
            "  -l, --lcm-url URL        LCM URL (default: $LCM_DEFAULT_URL or LCM's own default)\n"
            "      --robot nao|hrp4     the robot (default nao): its preset and its configuration\n"
            "                           DIR/<robot>/{gait,robot,ismpcd}.conf (HRP-4: 200 Hz)\n"
            "      --models DIR         the robots' folders (default $ISMPC_MODELS_DIR, else %s)\n"
            "      --config FILE        overrides, `key = value` lines: parameters as in scenario\n"
            "                           files and keys of the robot's .conf files\n"
            "      --channel-prefix P   channel prefix (default ISMPC_)\n"
            "      --lockstep           one tick per received state (default: real time at 1/delta)\n"
            "      --open-loop          run on the model's own state (default: measured CoM)\n"
            "      --observer-gain L    closed loop: start each tick from the model's prediction\n"
            "                           corrected by L x (measured - predicted) CoM position and\n"
            "                           velocity, L in (0, 1] (default: ismpcd.conf's observer_gain)\n"
            "      --cmd-timeout SEC    stop when no command came for SEC of robot time (default 1;\n"
            "                           0 disables)\n"
            "      --stats-interval SEC status period, wall clock (default 1)\n"
            "      --duration SEC       exit after SEC / delta ticks (default: run until signalled)\n"
            "      --exit-on-fault      exit (code 3) when a QP cannot be solved\n"
            "      --mlock              lock memory (mlockall); a failure is a warning\n"
            "      --rt-priority N      SCHED_FIFO priority N, 0: normal scheduling (default %d in\n"
            "                           real time, 0 in lockstep); not permitted: a warning\n"
            "      --tick-budget F      the QP solves of a tick stop at F x the period after its\n"
            "                           release (0 < F <= 1; 0: never), and the tick answers with\n"
            "                           the last plan shifted on (plan QP_DEADLINE, FAULT_DEADLINE)\n"
            "                           (default %.1f in real time; lockstep: only when given,\n"
            "                           from the tick's start)\n"
            "      --dump-qp DIR        debugging: write the QP of each tick whose hard QP was not\n"
            "                           solved (the first %d) as DIR/qp_<tick>.qp (ismpc-qp 1;\n"
            "                           with fallback = soft, the softened problem): file I/O in\n"
            "                           the tick, not for real-time runs\n"
            "  -q, --quiet              no start-up line\n"
            "  -h, --help               this text\n"
            "exit codes: 0 stopped, 1 usage, 2 initialisation failed, 3 fault\n",
            ismpc_models_dir(), ISMPCD_DEFAULT_RT_PRIORITY, ISMPCD_DEFAULT_TICK_BUDGET, ISMPCD_MAX_DUMPS);
}

static int parse_double(const char *opt, const char *s, double lo, double *out)
{
    double v;
    if (ismpc_number_double(s, &v) != 0 || v < lo) {
        fprintf(stderr, "ismpcd: --%s: '%s' is not a number >= %g\n", opt, s, lo);
        return -1;
    }
    *out = v;
    return 0;
}

static int parse_options(ismpcd_t *d, int argc, char **argv)
{
    enum { O_ROBOT = 256, O_CONFIG, O_PREFIX, O_LOCKSTEP, O_OPEN, O_TIMEOUT, O_STATS, O_DURATION,
           O_EXITF, O_MLOCK, O_RTPRIO, O_DUMP, O_OBS, O_MODELS, O_BUDGET };
    static const struct option opts[] = {
        {"lcm-url", required_argument, 0, 'l'}, {"robot", required_argument, 0, O_ROBOT},
        {"config", required_argument, 0, O_CONFIG}, {"channel-prefix", required_argument, 0, O_PREFIX},
        {"lockstep", no_argument, 0, O_LOCKSTEP}, {"open-loop", no_argument, 0, O_OPEN},
        {"cmd-timeout", required_argument, 0, O_TIMEOUT}, {"stats-interval", required_argument, 0, O_STATS},
        {"duration", required_argument, 0, O_DURATION}, {"exit-on-fault", no_argument, 0, O_EXITF},
        {"mlock", no_argument, 0, O_MLOCK}, {"rt-priority", required_argument, 0, O_RTPRIO},
        {"dump-qp", required_argument, 0, O_DUMP}, {"observer-gain", required_argument, 0, O_OBS},
        {"models", required_argument, 0, O_MODELS}, {"tick-budget", required_argument, 0, O_BUDGET},
        {"quiet", no_argument, 0, 'q'}, {"help", no_argument, 0, 'h'}, {0, 0, 0, 0}};
    int c;
    double v;
    d->robot = "nao";
    d->prefix = ISMPC_CHANNEL_PREFIX_DEFAULT;
    d->cmd_timeout = 1.0;
    d->stats_interval = 1.0;
    d->duration = -1.0;
    d->tick_budget = -1.0;
    d->rt_priority = -1;
    while ((c = getopt_long(argc, argv, "l:qh", opts, NULL)) != -1) {
        switch (c) {
        case 'l': d->lcm_url = optarg; break;
        case O_ROBOT: d->robot = optarg; break;
        case O_CONFIG: d->config = optarg; break;
        case O_PREFIX: d->prefix = optarg; break;
        case O_LOCKSTEP: d->lockstep = 1; break;
        case O_OPEN: d->open_loop = 1; break;
        case O_TIMEOUT:
            if (parse_double("cmd-timeout", optarg, 0.0, &d->cmd_timeout))
                return -1;
            break;
        case O_STATS:
            if (parse_double("stats-interval", optarg, 0.01, &d->stats_interval))
                return -1;
            break;
        case O_DURATION:
            if (parse_double("duration", optarg, 0.0, &d->duration))
                return -1;
            break;
        case O_EXITF: d->exit_on_fault = 1; break;
        case O_MLOCK: d->mlock = 1; break;
        case O_DUMP: d->dump_dir = optarg; break;
        case O_MODELS: d->models = optarg; break;
        case O_BUDGET:
            if (parse_double("tick-budget", optarg, 0.0, &d->tick_budget) || d->tick_budget > 1.0) {
                fprintf(stderr, "ismpcd: --tick-budget: must be in [0, 1]\n");
                return -1;
            }
            break;
        case O_OBS:
            d->obs_gain_given = 1;
            if (parse_double("observer-gain", optarg, 0.0, &d->obs_gain) || d->obs_gain > 1.0 ||
                d->obs_gain == 0.0) {
                fprintf(stderr, "ismpcd: --observer-gain: must be in (0, 1]\n");
                return -1;
            }
            break;
        case O_RTPRIO:
            if (parse_double("rt-priority", optarg, 0.0, &v) || v > 99.0 || v != floor(v)) {
                fprintf(stderr, "ismpcd: --rt-priority: '%s' is not an integer in 0..99\n", optarg);
                return -1;
            }
            d->rt_priority = (int)v;
            break;
        case 'q': d->quiet = 1; break;
        case 'h': usage(stdout); exit(0);
        default: usage(stderr); return -1;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "ismpcd: unexpected argument '%s'\n", argv[optind]);
        return -1;
    }
    if (d->tick_budget < 0.0) /* lockstep runs stay reproducible unless a budget is asked for */
        d->tick_budget = d->lockstep ? 0.0 : ISMPCD_DEFAULT_TICK_BUDGET;
    if (d->rt_priority < 0)
        d->rt_priority = d->lockstep ? 0 : ISMPCD_DEFAULT_RT_PRIORITY;
    if (ismpcd_limits_for(d->robot, &d->lim) != 0) {
        fprintf(stderr, "ismpcd: --robot: '%s' is not a robot (nao | hrp4)\n", d->robot);
        return -1;
    }
    {
        char why[128];
        if (ismpc_channel_prefix_check(d->prefix, ISMPC_CHANNEL_STATUS_ISMPCD, why, sizeof why) != 0) {
            fprintf(stderr, "ismpcd: --channel-prefix '%s': %s\n", d->prefix, why);
            return -1;
        }
    }
    return 0;
}

/* Parameters: the preset, the robot's configuration (models/<robot>/gait.conf, robot.conf,
 * ismpcd.conf), then --config. The daemon's own defaults first: footstep adaptation on, the
 * pullback and then the soft fallback for an infeasible hard QP (ismpc_mpc_solve()). */
static int load_params(ismpcd_t *d)
{
    static const char *const robot_files[] = {"gait.conf", "robot.conf", "ismpcd.conf"};
    ismpc_robot_figures_t fig;
    ismpc_generator_conf_t gen;
    const ismpc_conf_subject_t subjects[] = {
        {ismpc_robot_figure_keys, ismpc_robot_figure_key_count, &fig},
        {ismpc_generator_keys, ismpc_generator_key_count, &gen},
        {ismpc_stabilizer_keys, ismpc_stabilizer_key_count, NULL}, /* simd's: skipped */
    };
    char err[480];
    ismpc_params_preset(&d->p, d->robot);
    d->p.beta = 1e4;                        /* footstep adaptation on */
    d->p.fallback = ISMPC_FALLBACK_SOFT;    /* documented fallback, reported in plan and status */
    d->p.pullback = ISMPC_PULLBACK_PREDICTION; /* before it, in closed loop (ismpc_mpc_solve()) */
    ismpc_conf_unset(ismpc_robot_figure_keys, ismpc_robot_figure_key_count, &fig);
    gen.observer_gain = 1.0;
    if (ismpc_conf_apply_robot(d->models, d->robot, robot_files, 3, d->config, &d->p, subjects, 3,
                               err, sizeof err) != 0) {
        fprintf(stderr, "ismpcd: %s\n", err);
        return -1;
    }
    if (ismpc_conf_check_set(ismpc_robot_figure_keys, ismpc_robot_figure_key_count, &fig,
                             "robot.conf", err, sizeof err) != 0) {
        fprintf(stderr, "ismpcd: robot configuration of '%s': %s\n", d->robot, err);
        return -1;
    }
    d->lim.vx_max = fig.vx_max;
    d->lim.vy_max = fig.vy_max;
    d->lim.omega_max = fig.omega_max;
    if (!d->obs_gain_given)
        d->obs_gain = gen.observer_gain;
    if (ismpc_params_validate(&d->p, err, sizeof err) != ISMPC_OK) {
        fprintf(stderr, "ismpcd: parameters: %s\n", err);
        return -1;
    }
    d->period_us = (int64_t)llround(d->p.delta * 1e6);
    return 0;
}

static int setup(ismpcd_t *d)
{
    ismpc_plan_t probe;
    ismpc_status_t sprobe;
    char name[] = "ismpcd";
    ismpcd_bounds_for(&d->p, &d->bounds); /* from the robot's h_c, mass, g and period */
    d->gait_bytes = ismpc_gait_work_size(&d->p);
    d->gait_mem = malloc(d->gait_bytes);
    memset(&probe, 0, sizeof probe);
    memset(&sprobe, 0, sizeof sprobe);
    sprobe.name = name;
    d->plan_cap = ismpc_plan_t_encoded_size(&probe);
    d->status_cap = ismpc_status_t_encoded_size(&sprobe) + 64;
    d->plan_buf = malloc((size_t)d->plan_cap);
    d->status_buf = malloc((size_t)d->status_cap);
    if (!d->gait_bytes || !d->gait_mem || !d->plan_buf || !d->status_buf) {
        fprintf(stderr, "ismpcd: out of memory (gait workspace %zu bytes)\n", d->gait_bytes);
        return -1;
    }
    memset(d->gait_mem, 0, d->gait_bytes); /* touch it before the loop */
    ismpc_channel_names(&d->ch, d->prefix);
    if (d->mlock) {
        if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
            fprintf(stderr, "ismpcd: warning: --mlock: mlockall failed: %s\n", strerror(errno));
    }
    { /* before lcm_create(): liblcm's receive thread inherits it */
        char why[128];
        if (ismpc_rt_enter(d->rt_priority, why, sizeof why) != 0) {
            fprintf(stderr, "ismpcd: warning: SCHED_FIFO priority %d: %s; normal scheduling (a "
                            "loaded machine can delay ticks past their deadline)\n",
                    d->rt_priority, why);
            d->rt_priority = 0;
        }
    }
    {
        char err[512];
        d->lcm = ismpc_lcm_open(d->lcm_url, err, sizeof err);
        if (!d->lcm) {
            fprintf(stderr, "ismpcd: %s\n", err);
            return -1;
        }
    }
    {
        lcm_subscription_t *sc = lcm_subscribe(d->lcm, d->ch.gait_cmd, on_command, d);
        lcm_subscription_t *ss = lcm_subscribe(d->lcm, d->ch.state, on_state, d);
        if (!sc || !ss) {
            fprintf(stderr, "ismpcd: cannot subscribe to %s / %s\n", d->ch.gait_cmd, d->ch.state);
            return -1;
        }
        /* lockstep must answer every state; real time wants the latest */
        lcm_subscription_set_queue_capacity(ss, d->lockstep ? 1000 : 4);
        lcm_subscription_set_queue_capacity(sc, 100);
        {
            lcm_subscription_t *sp = lcm_subscribe(d->lcm, d->ch.plan, on_plan_seen, d);
            if (!sp) {
                fprintf(stderr, "ismpcd: cannot subscribe to %s\n", d->ch.plan);
                return -1;
            }
            lcm_subscription_set_queue_capacity(sp, 8); /* a sample is enough to notice */
        }
    }
    return 0;
}

/* ---- loops -------------------------------------------------------------------------------- */

/* --duration D: D / delta ticks, in both modes (lockstep: the states 0 .. K-1 that a simd with
 * the same --duration publishes). */
static int duration_reached(const ismpcd_t *d)
{
    return d->duration >= 0.0 && d->ticks >= lround(d->duration / d->p.delta);
}

static void run_lockstep(ismpcd_t *d)
{
    double next_status = ismpc_clock_mono_us();
    while (!ismpc_signals_stop_requested() && !d->failed && !duration_reached(d)) {
        const double now = ismpc_clock_mono_us();
        const double status_period =
            d->daemon_state == ISMPC_STATUS_T_STATE_READY ? READY_PERIOD_US : d->stats_interval * 1e6;
        if (now >= next_status) {
            publish_status(d);
            next_status = now + status_period;
        }
        lcm_handle_timeout(d->lcm, 50);
    }
}

/* Wait for LCM traffic until the absolute time @p until_us (CLOCK_MONOTONIC) or a fresh state,
 * handling every message that arrives. */
static void wait_for_state(ismpcd_t *d, double until_us)
{
    const int fd = lcm_get_fileno(d->lcm);
    while (!d->state_fresh && !ismpc_signals_stop_requested()) {
        const double left = until_us - ismpc_clock_mono_us();
        struct timeval tv;
        fd_set fds;
        if (left <= 0.0)
            return;
        tv.tv_sec = (time_t)(left / 1e6);
        tv.tv_usec = (suseconds_t)(left - (double)tv.tv_sec * 1e6);
        FD_ZERO(&fds);
        FD_SET(fd, &fds);
        if (select(fd + 1, &fds, NULL, NULL, &tv) > 0)
            lcm_handle(d->lcm);
    }
}

/*
 * Real time: a tick runs as soon as a fresh state arrives (one plan per state, in phase with the
 * robot's own loop, however the two clocks drift), and at the latest FALLBACK_PERIODS periods
 * after the previous tick on the model's own state, so that the gait keeps its rate when states
 * stop. Two free-running timers at the same rate left about one robot tick in twenty without a
 * fresh plan (the phase of the two loops jitters across the period boundary).
 */
#define FALLBACK_PERIODS 1.5

static void run_realtime(ismpcd_t *d)
{
    const double period = (double)d->period_us;
    double next_status = ismpc_clock_mono_us(), release = ismpc_clock_mono_us() + period;
    while (!ismpc_signals_stop_requested() && !d->failed && !duration_reached(d)) {
        double start, done;
        wait_for_state(d, release);
        start = ismpc_clock_mono_us();
        if (!d->gait && !d->open_loop && !d->have_state) {
            /* closed loop: the generator starts where the first state puts the robot */
            if (start >= next_status) {
                publish_status(d);
                next_status = start + READY_PERIOD_US;
            }
            release = start + period;
            continue;
        }
        if (!d->state_fresh && start < release)
            continue; /* woken by a signal or a message other than a state */
        d->release_us = start; /* the tick budget counts from what started the tick */
        run_tick(d, d->have_state && d->state_fresh && !d->open_loop ? &d->state : NULL);
        d->state_fresh = 0;
        done = ismpc_clock_mono_us();
        /* the tick's deadline: one period after what started it (a state or the fallback) */
        if (done - start > period) {
            d->deadline_misses++;
            raise_fault(d, ISMPC_STATUS_T_FAULT_DEADLINE);
        }
        if (done >= next_status) { /* after the tick: the status is not part of its deadline */
            publish_status(d);
            next_status = done + d->stats_interval * 1e6;
        }
        release = start + FALLBACK_PERIODS * period;
    }
}

int main(int argc, char **argv)
{
    static ismpcd_t d; /* large (tick ring, plan): static storage, one instance */
    int rc;
    d.obs_gain = 1.0;
    if (parse_options(&d, argc, argv) != 0)
        return EXIT_USAGE;
    if (load_params(&d) != 0 || setup(&d) != 0)
        return EXIT_INIT;
    ismpc_signals_catch_stop();
    d.daemon_state = ISMPC_STATUS_T_STATE_READY;
    d.cmd_seq = -1;
    d.plan.qp_status = ISMPC_PLAN_T_QP_NOT_RUN;
    if (!d.quiet)
        fprintf(stderr, "ismpcd: %s, %s%s, %s, delta %g s (C = %d), channels %s*\n", d.robot,
                d.lockstep ? "lockstep" : "real time", d.rt_priority > 0 ? " (SCHED_FIFO)" : "",
                d.open_loop ? "open loop" : "closed loop", d.p.delta,
                ismpc_params_control_ticks(&d.p), d.prefix);
    publish_status(&d);
    if (!d.lockstep && d.open_loop && start_gait(&d, NULL) != 0)
        return EXIT_INIT;
    if (d.lockstep)
        run_lockstep(&d);
    else
        run_realtime(&d);
    rc = d.failed ? EXIT_FAULT : 0;
    if (d.failed) {
        fprintf(stderr, "ismpcd: fault (code %d) at robot time %.3f s: stopping\n", (int)d.last_fault,
                (double)d.robot_utime * 1e-6);
        d.daemon_state = ISMPC_STATUS_T_STATE_FAULT;
        publish_status(&d);
    }
    d.daemon_state = ISMPC_STATUS_T_STATE_STOPPING;
    publish_status(&d);
    lcm_destroy(d.lcm);
    free(d.gait_mem);
    free(d.plan_buf);
    free(d.status_buf);
    return rc;
}
