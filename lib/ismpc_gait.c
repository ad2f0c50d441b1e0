#include "ismpc_gait.h"

#include <math.h>
#include <string.h>

#include "ismpc_arena.h"
#include "ismpc_internal.h"

struct ismpc_gait {
    ismpc_params_t p;
    ismpc_footsteps_t *fs;
    ismpc_mpc_t *mpc;
    ismpc_footsteps_candidate_t *cand; /* [F_max] */
    int cand_cap;
    ismpc_velocity_segment_t vel[ISMPC_SCENARIO_MAX_VEL];
    int n_vel;
    int paused;
    int step_in_place;                  /* keep stepping with a zero command */
    int pause_started;                  /* the pause profile below is set up */
    ismpc_velocity_segment_t pause_vel[ISMPC_SCENARIO_MAX_VEL + 1]; /* while paused: the profile
                                              until the step in progress ends, zero after */
    int n_pause_vel;
    double resume_t;           /* s, the last resume from a pause (-inf: none) */
    int mode;
    ismpc_footstep_t hist[2];  /* the footstep before the support foot, and the support foot */
    ismpc_footplan_t plan;     /* last tick's plan (adapted positions) */
    double template_pose[3];   /* template robot pose at t_k */
    long last_tick;            /* -1 before the first tick */
    ismpc_footstep_t log[ISMPC_GAIT_LOG];
    int n_log;
};

/* The workspace, in one order for measuring (mem NULL) and for carving: the struct, the
 * candidates, the footstep generator's and the MPC's workspaces. */
typedef struct {
    ismpc_gait_t *g;
    ismpc_footsteps_candidate_t *cand;
    void *fs_mem, *mpc_mem;
    size_t fs_bytes, mpc_bytes;
} gait_layout_t;

static size_t layout(const ismpc_params_t *p, void *mem, size_t mem_size, gait_layout_t *l)
{
    ismpc_arena_t a;
    l->fs_bytes = ismpc_footsteps_work_size(p);
    l->mpc_bytes = ismpc_mpc_work_size(p);
    if (!l->fs_bytes || !l->mpc_bytes)
        return 0;
    ismpc_arena_init(&a, mem, mem_size);
    l->g = ismpc_arena_take(&a, sizeof(struct ismpc_gait));
    l->cand = ismpc_arena_take(&a, (size_t)ismpc_footsteps_max_count(p) * sizeof *l->cand);
    l->fs_mem = ismpc_arena_take(&a, l->fs_bytes);
    l->mpc_mem = ismpc_arena_take(&a, l->mpc_bytes);
    return ismpc_arena_need(&a);
}

size_t ismpc_gait_work_size(const ismpc_params_t *p)
{
    gait_layout_t l;
    if (!p || ismpc_params_validate(p, NULL, 0) != ISMPC_OK)
        return 0;
    return layout(p, NULL, 0, &l);
}

static void set_foot(ismpc_footstep_t *f, const double pose[3], int side)
{
    f->x = pose[0];
    f->y = pose[1];
    f->theta = pose[2];
    f->land_tick = 0;
    f->ss_tick = 0;
    f->foot = side;
}

static void log_step(ismpc_gait_t *g, const ismpc_footstep_t *f)
{
    if (g->n_log < ISMPC_GAIT_LOG)
        g->log[g->n_log++] = *f;
}

ismpc_status ismpc_gait_init(ismpc_gait_t **out, void *mem, size_t mem_size, const ismpc_params_t *p,
                             const ismpc_gait_start_t *start, char *err, size_t errlen)
{
    ismpc_gait_t *g;
    gait_layout_t l;
    size_t need;
    ismpc_status st;
    int i;
    if (!out || !mem || !p || !start)
        return ISMPC_ERR_ARG;
    st = ismpc_params_validate(p, err, errlen);
    if (st != ISMPC_OK)
        return st;
    for (i = 0; i < 3; i++) {
        if (!isfinite(start->left[i]) || !isfinite(start->right[i]) || (i < 2 && !isfinite(start->com[i]))) {
            ismpc_internal_msg(err, errlen, "start pose: values must be finite");
            return ISMPC_ERR_NUMERIC;
        }
    }
    need = ismpc_gait_work_size(p);
    if (mem_size < need) {
        ismpc_internal_msg(err, errlen, "gait workspace needs %zu bytes, got %zu", need, mem_size);
        return ISMPC_ERR_MEMORY;
    }
    if (layout(p, mem, mem_size, &l) == 0) {
        ismpc_internal_msg(err, errlen, "gait workspace layout failed");
        return ISMPC_ERR_MEMORY;
    }
    g = l.g;
    memset(g, 0, sizeof *g);
    g->p = *p;
    g->cand = l.cand;
    g->cand_cap = ismpc_footsteps_max_count(p);
    st = ismpc_footsteps_init(&g->fs, l.fs_mem, l.fs_bytes, p, err, errlen);
    if (st != ISMPC_OK)
        return st;
    st = ismpc_mpc_init(&g->mpc, l.mpc_mem, l.mpc_bytes, p, err, errlen);
    if (st != ISMPC_OK)
        return st;
    set_foot(&g->hist[0], start->right, ISMPC_FOOT_RIGHT);
    set_foot(&g->hist[1], start->left, ISMPC_FOOT_LEFT);
    log_step(g, &g->hist[0]);
    log_step(g, &g->hist[1]);
    g->template_pose[0] = 0.5 * (start->left[0] + start->right[0]);
    g->template_pose[1] = 0.5 * (start->left[1] + start->right[1]);
    g->template_pose[2] = start->left[2] + 0.5 * ismpc_angle_diff(start->right[2], start->left[2]);
    g->mode = ISMPC_GAIT_STANDING;
    g->last_tick = -1;
    g->n_vel = 0;
    g->resume_t = -HUGE_VAL;
    *out = g;
    return ISMPC_OK;
}

ismpc_status ismpc_gait_set_velocity(ismpc_gait_t *g, const ismpc_velocity_segment_t *seg, int count)
{
    int i;
    if (!g || count < 0 || count > ISMPC_SCENARIO_MAX_VEL || (count > 0 && !seg))
        return ISMPC_ERR_ARG;
    for (i = 0; i < count; i++)
        if (!isfinite(seg[i].t) || !isfinite(seg[i].vx) || !isfinite(seg[i].vy) || !isfinite(seg[i].omega))
            return ISMPC_ERR_NUMERIC;
    for (i = 0; i < count; i++)
        g->vel[i] = seg[i];
    g->n_vel = count;
    return ISMPC_OK;
}

/* The lift-off that ends the double support in progress (s), or -inf outside one. The duration of
 * the step that starts there is rule (1) at that time (ismpc_footsteps.c, timestamps()). */
static double pending_liftoff(const ismpc_gait_t *g, double t)
{
    double t_ss = -INFINITY;
    if (g->mode == ISMPC_GAIT_WALKING && g->plan.count > 1)
        t_ss = (double)g->plan.step[1].ss_tick * g->p.delta;
    else if (g->mode == ISMPC_GAIT_STARTING)
        t_ss = (double)g->hist[1].ss_tick * g->p.delta;
    return t_ss >= t ? t_ss : -INFINITY;
}

ismpc_status ismpc_gait_update_velocity(ismpc_gait_t *g, const ismpc_velocity_segment_t *seg_in, int count)
{
    ismpc_velocity_segment_t merged[ISMPC_SCENARIO_MAX_VEL], seg[ISMPC_SCENARIO_MAX_VEL];
    int i, first, kept = 0, skip = 0;
    double t_eff;
    if (!g || count < 1 || count > ISMPC_SCENARIO_MAX_VEL || !seg_in)
        return ISMPC_ERR_ARG;
    for (i = 0; i < count; i++)
        if (!isfinite(seg_in[i].t) || !isfinite(seg_in[i].vx) || !isfinite(seg_in[i].vy) ||
            !isfinite(seg_in[i].omega))
            return ISMPC_ERR_NUMERIC;
    for (i = 1; i < count; i++)
        if (!(seg_in[i].t > seg_in[i - 1].t))
            return ISMPC_ERR_ARG;
    /* A command that arrives in a double support takes effect just after its lift-off: the step
     * starting there was timed at its touchdown by the command then in force, and re-timing it
     * now (rule (1) for the new speed) moves the coming single support's end by up to a step's
     * length from one tick to the next, which the stability constraint cannot follow (the QP
     * turns infeasible on an exact LIP; e.g. NAO from -0.2 to 0.05 m/s in the double support). */
    t_eff = pending_liftoff(g, seg_in[0].t) + 0.5 * g->p.delta;
    for (i = 0; i < count; i++)
        seg[i] = seg_in[i];
    if (t_eff > seg[0].t) {
        /* the segments that would start before t_eff: the last of them starts at t_eff */
        while (skip + 1 < count && seg[skip + 1].t <= t_eff)
            skip++;
        for (i = 0; i + skip < count; i++)
            seg[i] = seg[i + skip];
        count -= skip;
        seg[0].t = t_eff;
    }
    /* the history: the segments that start before the update, as many as fit */
    for (first = g->n_vel; first > 0 && g->vel[first - 1].t >= seg[0].t; first--) {
    }
    i = first - (ISMPC_SCENARIO_MAX_VEL - count);
    for (i = i > 0 ? i : 0; i < first; i++)
        merged[kept++] = g->vel[i];
    if (kept > 0 && kept < first)
        merged[0].t = -1e300; /* the oldest kept segment stands for everything before it */
    for (i = 0; i < count; i++)
        merged[kept + i] = seg[i];
    memcpy(g->vel, merged, (size_t)(kept + count) * sizeof merged[0]);
    g->n_vel = kept + count;
    return ISMPC_OK;
}

ismpc_status ismpc_gait_set_paused(ismpc_gait_t *g, int paused)
{
    if (!g || (paused != 0 && paused != 1))
        return ISMPC_ERR_ARG;
    g->paused = paused;
    return ISMPC_OK;
}

ismpc_status ismpc_gait_set_step_in_place(ismpc_gait_t *g, int on)
{
    if (!g || (on != 0 && on != 1))
        return ISMPC_ERR_ARG;
    g->step_in_place = on;
    return ISMPC_OK;
}

/* The command in force: the pause profile while paused. */
static const ismpc_velocity_segment_t *segments(const ismpc_gait_t *g)
{
    return g->paused ? g->pause_vel : g->vel;
}

static int n_segments(const ismpc_gait_t *g)
{
    return g->paused ? g->n_pause_vel : g->n_vel;
}

/* Entering a pause: keep the current command until the step in progress ends (its footstep
 * lands as planned), zero from then on, so that the next step is the in-place last one. */
double ismpc_gait_step_boundary(const ismpc_gait_t *g, double t)
{
    double t_next = t;
    if (!g)
        return t;
    if (g->mode == ISMPC_GAIT_WALKING && g->plan.count > 2)
        t_next = (double)g->plan.step[2].ss_tick * g->p.delta;
    else if (g->mode == ISMPC_GAIT_STARTING)
        t_next = (double)g->hist[1].ss_tick * g->p.delta;
    /* half a tick early, so that the step starting exactly there sees the new command */
    t_next -= 0.5 * g->p.delta;
    return t_next > t ? t_next : t;
}

static void begin_pause(ismpc_gait_t *g, double t)
{
    const double t_stop = ismpc_gait_step_boundary(g, t);
    int i, n = 0;
    /* the profile's history up to t_stop (steps under way keep their command), zero after */
    for (i = 0; i < g->n_vel && g->vel[i].t < t_stop; i++)
        g->pause_vel[n++] = g->vel[i];
    g->pause_vel[n].t = t_stop;
    g->pause_vel[n].vx = g->pause_vel[n].vy = g->pause_vel[n].omega = 0.0;
    g->n_pause_vel = n + 1;
    g->pause_started = 1;
}

/* Leaving a pause at t: what was in force while paused becomes the profile's history, so that the
 * step under way keeps the timing the pause gave it (an in-place step, whose rule-(1) duration is
 * the longest, may be half done: the walking command's shorter duration would put its touchdown in
 * the past), and the command profile applies from t on. */
static void end_pause(ismpc_gait_t *g, double t)
{
    /* the pause profile (up to MAX_VEL + 1), the command now, the later segments (< MAX_VEL) */
    ismpc_velocity_segment_t merged[2 * ISMPC_SCENARIO_MAX_VEL + 2];
    double v[3];
    int i, n = 0, first;
    for (i = 0; i < g->n_pause_vel && g->pause_vel[i].t < t; i++)
        merged[n++] = g->pause_vel[i];
    ismpc_footsteps_velocity(g->vel, g->n_vel, t, v);
    merged[n].t = t;
    merged[n].vx = v[0];
    merged[n].vy = v[1];
    merged[n].omega = v[2];
    n++;
    for (i = 0; i < g->n_vel; i++)
        if (g->vel[i].t > t)
            merged[n++] = g->vel[i];
    /* as many as fit, the oldest standing for everything before it */
    first = n > ISMPC_SCENARIO_MAX_VEL ? n - ISMPC_SCENARIO_MAX_VEL : 0;
    for (i = first; i < n; i++)
        g->vel[i - first] = merged[i];
    g->n_vel = n - first;
    if (first > 0)
        g->vel[0].t = -1e300;
    g->pause_started = 0;
    g->resume_t = t;
}

static int is_zero(const double v[3])
{
    return v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0;
}

/* Is the command non-zero anywhere in [t0, t1]? */
static int moves_within(const ismpc_gait_t *g, double t0, double t1)
{
    double v[3];
    int i;
    if (g->step_in_place && !g->paused)
        return 1;
    ismpc_footsteps_velocity(segments(g), n_segments(g), t0, v);
    if (!is_zero(v))
        return 1;
    for (i = 0; i < n_segments(g); i++) {
        const ismpc_velocity_segment_t *s = &segments(g)[i];
        if (s->t > t0 && s->t <= t1 && (s->vx != 0.0 || s->vy != 0.0 || s->omega != 0.0))
            return 1;
    }
    return 0;
}

/* Start walking from standing: T_init_ds with both feet down, then the first swing. */
static void start_walking(ismpc_gait_t *g, long tick, double t)
{
    const double delta = g->p.delta;
    double v[3];
    int i, left_first;
    ismpc_footstep_t left, right;
    ismpc_footsteps_velocity(segments(g), n_segments(g), t + g->p.T_init_ds, v);
    if (g->n_log > 2)
        left_first = g->log[g->n_log - 1].foot == ISMPC_FOOT_RIGHT; /* feet keep alternating */
    else
        left_first = v[1] > 0.0 || v[2] > 0.0; /* the first start: step towards the motion */
    for (i = 0; i < 2; i++) {
        if (g->hist[i].foot == ISMPC_FOOT_LEFT)
            left = g->hist[i];
        else
            right = g->hist[i];
    }
    /* hist[0] swings first, hist[1] supports */
    g->hist[0] = left_first ? left : right;
    g->hist[1] = left_first ? right : left;
    g->hist[0].land_tick = g->hist[1].land_tick = tick;
    g->hist[0].ss_tick = tick;
    g->hist[1].ss_tick = tick + lround(g->p.T_init_ds / delta);
    g->mode = ISMPC_GAIT_STARTING;
    /* the two initial feet (both down at the start) are logged support foot last, so that feet
     * alternate in the log */
    if (g->n_log == 2 && g->log[1].foot == g->hist[0].foot) {
        const ismpc_footstep_t tmp = g->log[g->n_log - 1];
        g->log[g->n_log - 1] = g->log[g->n_log - 2];
        g->log[g->n_log - 2] = tmp;
    }
}

static long to_tick(double t, double delta)
{
    return lround(t / delta);
}

ismpc_status ismpc_gait_tick(ismpc_gait_t *g, long tick, const ismpc_mpc_state_t *s,
                             const double accel[2], ismpc_mpc_state_t *next, double com_acc[2],
                             ismpc_gait_output_t *out)
{
    const double delta = g ? g->p.delta : 0.0;
    const double t = (double)tick * delta;
    ismpc_footsteps_request_t req;
    ismpc_footplan_t *plan;
    ismpc_status st;
    int j, n_cand = 0, stopping = 0;
    if (!g || !s || !next || !out)
        return ISMPC_ERR_ARG;
    if (g->last_tick >= 0 && tick != g->last_tick + 1)
        return ISMPC_ERR_ARG;
    memset(out, 0, sizeof *out);
    plan = &g->plan;
    if (g->paused && !g->pause_started)
        begin_pause(g, t);
    if (!g->paused && g->pause_started)
        end_pause(g, t);

    /* the template robot moves with the command (2) */
    if (g->last_tick >= 0)
        ismpc_footsteps_integrate(segments(g), n_segments(g), g->template_pose, t - delta, t,
                                  g->template_pose);

    /* touchdown of the first candidate of the last plan, where the last solve put it */
    if (g->mode == ISMPC_GAIT_WALKING && plan->count > 2 && plan->step[2].land_tick <= tick) {
        g->hist[0] = g->hist[1];
        g->hist[1] = plan->step[2];
        log_step(g, &g->hist[1]);
        out->touchdown = 1;
        if (plan->end_standing && plan->count == 3) {
            /* that was the last footstep of a stop: stand on both feet */
            g->mode = ISMPC_GAIT_STANDING;
        }
    }
    if (g->mode == ISMPC_GAIT_STANDING && moves_within(g, t, t + g->p.T_init_ds))
        start_walking(g, tick, t);
    if (g->mode == ISMPC_GAIT_STARTING && tick >= g->hist[1].ss_tick)
        g->mode = ISMPC_GAIT_WALKING;

    /* candidate footsteps from the support foot */
    if (g->mode != ISMPC_GAIT_STANDING) {
        const ismpc_footstep_t *sup = &g->hist[1];
        req.t_now = t;
        req.template_pose[0] = g->template_pose[0];
        req.template_pose[1] = g->template_pose[1];
        req.template_pose[2] = g->template_pose[2];
        req.support.x = sup->x;
        req.support.y = sup->y;
        req.support.theta = sup->theta;
        req.support.foot = sup->foot;
        req.support.t_ss = (double)sup->ss_tick * delta;
        req.seg = segments(g);
        req.n_seg = n_segments(g);
        st = ismpc_footsteps_generate(g->fs, &req, g->cand, g->cand_cap, &out->footsteps, NULL, 0);
        if (st != ISMPC_OK)
            return st;
        n_cand = out->footsteps.count;
        /* a stop: the first step that starts with zero command is the last one */
        for (j = 0; j < n_cand && !(g->step_in_place && !g->paused); j++) {
            double v[3];
            /* a step begun while paused and under way at the resume keeps its timing, but is
             * the last one only if the command is still zero at the resume */
            double t_start = g->cand[j].t_ss - g->cand[j].T_s;
            if (t_start < g->resume_t)
                t_start = g->resume_t;
            ismpc_footsteps_velocity(segments(g), n_segments(g), t_start, v);
            if (is_zero(v)) {
                n_cand = j + 1;
                stopping = 1;
                break;
            }
        }
    }

    /* the plan: footstep before the support, the support foot, the candidates */
    plan->d_zx = g->p.d_zx;
    plan->d_zy = g->p.d_zy;
    plan->step[0] = g->hist[0];
    plan->step[1] = g->hist[1];
    plan->count = 2;
    plan->start_standing = g->mode != ISMPC_GAIT_WALKING;
    plan->end_standing = g->mode == ISMPC_GAIT_STANDING || stopping;
    for (j = 0; j < n_cand && plan->count < ISMPC_MAX_FOOTSTEPS; j++) {
        ismpc_footstep_t *f = &plan->step[plan->count];
        const long prev_ss = plan->step[plan->count - 1].ss_tick;
        f->x = g->cand[j].x;
        f->y = g->cand[j].y;
        f->theta = g->cand[j].theta;
        f->foot = g->cand[j].foot;
        f->land_tick = to_tick(g->cand[j].t_land, delta);
        f->ss_tick = to_tick(g->cand[j].t_ss, delta);
        /* rounding must leave every footstep a single support and a future touchdown */
        if (f->land_tick <= prev_ss)
            f->land_tick = prev_ss + 1;
        if (f->land_tick <= tick)
            f->land_tick = tick + 1;
        if (f->ss_tick < f->land_tick)
            f->ss_tick = f->land_tick;
        plan->count++;
    }
    out->stopping = plan->end_standing && g->mode != ISMPC_GAIT_STANDING;

    st = ismpc_mpc_iterate(g->mpc, tick, s, plan, accel, next, com_acc, &out->mpc);
    g->last_tick = tick;
    if (st != ISMPC_OK)
        return st;
    if (out->mpc.qp.status == ISMPC_QP_SOLVED) {
        for (j = 0; j < out->mpc.n_free; j++) {
            plan->step[out->mpc.first_free + j].x = out->mpc.step_x[j];
            plan->step[out->mpc.first_free + j].y = out->mpc.step_y[j];
        }
    }
    {
        ismpc_swing_settings_t sw = ismpc_swing_settings_default();
        sw.apex_height = g->p.swing_height;
        st = ismpc_swing_from_plan(plan, tick, delta, &sw, &out->swing);
    }
    out->mode = g->mode;
    return st;
}

const ismpc_footplan_t *ismpc_gait_plan(const ismpc_gait_t *g)
{
    return g ? &g->plan : NULL;
}

void ismpc_gait_template(const ismpc_gait_t *g, double pose[3])
{
    if (!g || !pose)
        return;
    pose[0] = g->template_pose[0];
    pose[1] = g->template_pose[1];
    pose[2] = g->template_pose[2];
}

void ismpc_gait_set_clock(ismpc_gait_t *g, ismpc_clock_us_fn clock, void *ctx)
{
    if (g)
        ismpc_mpc_set_clock(g->mpc, clock, ctx);
}

void ismpc_gait_set_deadline(ismpc_gait_t *g, double deadline_us)
{
    if (g)
        ismpc_mpc_set_deadline(g->mpc, deadline_us);
}

const ismpc_mpc_t *ismpc_gait_mpc(const ismpc_gait_t *g)
{
    return g ? g->mpc : NULL;
}

int ismpc_gait_landed(const ismpc_gait_t *g, const ismpc_footstep_t **steps)
{
    if (!g || !steps)
        return 0;
    *steps = g->log;
    return g->n_log;
}
