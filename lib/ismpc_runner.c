#include "ismpc_runner.h"

#include <math.h>
#include <string.h>

#include "ismpc_arena.h"
#include "ismpc_internal.h"

#include "ismpc_feasibility.h"
#include "ismpc_gait.h"
#include "ismpc_lip.h"

struct ismpc_runner {
    ismpc_params_t p;
    ismpc_runner_settings_t settings;
    ismpc_footplan_t plan;       /* executed / latest adapted footsteps */
    ismpc_footplan_t candidates; /* the scenario's footsteps */
    ismpc_push_t push[ISMPC_SCENARIO_MAX_PUSH];
    int n_push;
    ismpc_pause_t pause[ISMPC_SCENARIO_MAX_PAUSE];
    int n_pause;
    ismpc_mpc_state_t state;
    ismpc_mpc_t *mpc;          /* explicit footsteps */
    ismpc_gait_t *gait;        /* velocity commands (then mpc is the gait's) */
    ismpc_footplan_t executed; /* velocity commands: footsteps down so far + the current plan */
    double eta;
    long tick, total_ticks;
    int run_state;
};

/* The workspace: the struct, then the MPC's (explicit footsteps) or the generator's (velocity
 * commands); mem NULL: measure. @return the bytes it needs, 0 on failure. */
static size_t layout(const ismpc_scenario_t *sc, void *mem, size_t mem_size, ismpc_runner_t **r,
                     void **inner, size_t *inner_bytes)
{
    ismpc_arena_t a;
    *inner_bytes = sc->n_footsteps > 0 ? ismpc_mpc_work_size(&sc->params)
                                       : ismpc_gait_work_size(&sc->params);
    if (*inner_bytes == 0)
        return 0;
    ismpc_arena_init(&a, mem, mem_size);
    *r = ismpc_arena_take(&a, sizeof(struct ismpc_runner));
    *inner = ismpc_arena_take(&a, *inner_bytes);
    return ismpc_arena_need(&a);
}

size_t ismpc_runner_work_size(const ismpc_scenario_t *sc)
{
    ismpc_runner_t *r;
    void *inner;
    size_t inner_bytes;
    return sc ? layout(sc, NULL, 0, &r, &inner, &inner_bytes) : 0;
}

ismpc_status ismpc_runner_init(ismpc_runner_t **out, void *mem, size_t mem_size,
                               const ismpc_scenario_t *sc, const ismpc_runner_settings_t *settings,
                               char *err, size_t errlen)
{
    ismpc_runner_t *r;
    void *inner;
    size_t need, inner_bytes;
    ismpc_status st;
    int i;
    if (!out || !mem || !sc)
        return ISMPC_ERR_ARG;
    need = ismpc_runner_work_size(sc);
    if (need == 0) {
        st = ismpc_params_validate(&sc->params, err, errlen);
        return st != ISMPC_OK ? st : ISMPC_ERR_PARAM;
    }
    if (mem_size < need) {
        ismpc_internal_msg(err, errlen, "runner workspace needs %zu bytes, got %zu", need, mem_size);
        return ISMPC_ERR_MEMORY;
    }
    if (sc->n_footsteps == 1 || (sc->n_footsteps == 0 && sc->n_vel == 0)) {
        ismpc_internal_msg(err, errlen, "the scenario needs two initial footsteps or velocity commands");
        return ISMPC_ERR_PARAM;
    }
    if (layout(sc, mem, mem_size, &r, &inner, &inner_bytes) == 0) {
        ismpc_internal_msg(err, errlen, "runner workspace layout failed");
        return ISMPC_ERR_MEMORY;
    }
    memset(r, 0, sizeof *r);
    r->p = sc->params;
    if (settings)
        r->settings = *settings;
    if (sc->n_footsteps > 0) {
        st = ismpc_footplan_build(&r->candidates, sc->footsteps, sc->n_footsteps, r->p.delta,
                                  r->p.T_ds, r->p.T_init_ds, r->p.d_zx, r->p.d_zy, err, errlen);
        if (st != ISMPC_OK)
            return st;
        r->plan = r->candidates;
        st = ismpc_mpc_init(&r->mpc, inner, inner_bytes, &r->p, err, errlen);
        if (st != ISMPC_OK)
            return st;
    } else {
        /* velocity commands: standing with the feet ell apart about the origin, heading x */
        ismpc_gait_start_t start;
        memset(&start, 0, sizeof start);
        start.left[1] = 0.5 * r->p.ell;
        start.right[1] = -0.5 * r->p.ell;
        start.com[0] = sc->has_com ? sc->com[0] : 0.0;
        start.com[1] = sc->has_com ? sc->com[1] : 0.0;
        st = ismpc_gait_init(&r->gait, inner, inner_bytes, &r->p, &start, err, errlen);
        if (st != ISMPC_OK)
            return st;
        st = ismpc_gait_set_velocity(r->gait, sc->vel, sc->n_vel);
        if (st != ISMPC_OK)
            return st;
        r->mpc = (ismpc_mpc_t *)ismpc_gait_mpc(r->gait);
        r->plan.count = 2;
        r->plan.step[0].x = 0.0;
        r->plan.step[0].y = -0.5 * r->p.ell;
        r->plan.step[1].x = 0.0;
        r->plan.step[1].y = 0.5 * r->p.ell;
    }
    ismpc_mpc_set_clock(r->mpc, r->settings.clock, r->settings.clock_ctx);
    r->n_push = sc->n_push;
    for (i = 0; i < sc->n_push; i++)
        r->push[i] = sc->push[i];
    r->n_pause = sc->n_pause;
    for (i = 0; i < sc->n_pause; i++)
        r->pause[i] = sc->pause[i];
    /* at rest, ZMP under the CoM, by default midway between the initial feet */
    {
        double cx = 0.5 * (r->plan.step[0].x + r->plan.step[1].x);
        double cy = 0.5 * (r->plan.step[0].y + r->plan.step[1].y);
        if (sc->has_com) {
            cx = sc->com[0];
            cy = sc->com[1];
        }
        r->state.x[0] = cx;
        r->state.x[1] = 0.0;
        r->state.x[2] = cx;
        r->state.y[0] = cy;
        r->state.y[1] = 0.0;
        r->state.y[2] = cy;
    }
    r->eta = ismpc_params_eta(&r->p);
    r->tick = 0;
    r->total_ticks = ismpc_params_ticks(sc->duration, r->p.delta);
    r->run_state = r->total_ticks > 0 ? ISMPC_RUN_RUNNING : ISMPC_RUN_DONE;
    *out = r;
    return ISMPC_OK;
}

/* Push acceleration over [t_k, t_{k+1}): pushes act over whole ticks, from the tick nearest to
 * their start for round(dt / delta) ticks. */
static void push_accel(const ismpc_runner_t *r, double acc[2])
{
    int i;
    acc[0] = acc[1] = 0.0;
    for (i = 0; i < r->n_push; i++) {
        const long start = ismpc_params_ticks(r->push[i].t, r->p.delta);
        long len = ismpc_params_ticks(r->push[i].duration, r->p.delta);
        if (len < 1)
            len = 1;
        if (r->tick >= start && r->tick < start + len) {
            acc[0] += r->push[i].fx / r->p.mass;
            acc[1] += r->push[i].fy / r->p.mass;
        }
    }
}

static double now(const ismpc_runner_t *r)
{
    return r->settings.clock ? r->settings.clock(r->settings.clock_ctx) : 0.0;
}

/* Worst violation of the predicted ZMP samples against the (adapted) regions. */
static double predicted_violation(const ismpc_runner_t *r, const ismpc_footplan_t *plan)
{
    const double *px = ismpc_mpc_prediction(r->mpc, 0), *py = ismpc_mpc_prediction(r->mpc, 1);
    const int C = ismpc_mpc_control_ticks(r->mpc);
    double worst = 0.0;
    int i;
    if (!px || !py)
        return 0.0;
    for (i = 1; i <= C; i++) {
        const double v = ismpc_timeline_violation(plan, r->tick + i, px[3 * i + 2], py[3 * i + 2]);
        if (v > worst)
            worst = v;
    }
    return worst;
}

/* The feasibility interval's prediction for the tick's QP (see interval_verdict in the header). */
static int interval_verdict(const ismpc_runner_record_t *rec)
{
    int axis, inside = 1;
    if (!rec->has_interval)
        return -1;
    for (axis = 0; axis < 2; axis++) {
        if (fabs(rec->dcm[axis] - rec->xu_lo[axis]) < ISMPC_RUNNER_VERDICT_TOL ||
            fabs(rec->dcm[axis] - rec->xu_hi[axis]) < ISMPC_RUNNER_VERDICT_TOL)
            return -1;
        if (rec->dcm[axis] < rec->xu_lo[axis] || rec->dcm[axis] > rec->xu_hi[axis])
            inside = 0;
    }
    return inside;
}

ismpc_status ismpc_runner_step(ismpc_runner_t *r, ismpc_runner_record_t *rec)
{
    ismpc_mpc_state_t next;
    double acc[2], com_acc[2], t0;
    ismpc_region_t region;
    const ismpc_footplan_t *plan;
    ismpc_status st;
    int j, axis;
    if (!r || !rec)
        return ISMPC_ERR_ARG;
    memset(rec, 0, sizeof *rec);
    if (r->run_state != ISMPC_RUN_RUNNING)
        return ISMPC_ERR_ARG;
    push_accel(r, acc);
    rec->tick = r->tick;
    rec->t = (double)r->tick * r->p.delta;
    rec->state = r->state;
    rec->dcm[0] = ismpc_lip_dcm(r->eta, r->state.x[0], r->state.x[1]);
    rec->dcm[1] = ismpc_lip_dcm(r->eta, r->state.y[0], r->state.y[1]);
    rec->com_acc[0] = r->eta * r->eta * (r->state.x[0] - r->state.x[2]) + acc[0];
    rec->com_acc[1] = r->eta * r->eta * (r->state.y[0] - r->state.y[2]) + acc[1];
    rec->com_minus_zmp[0] = r->state.x[0] - r->state.x[2];
    rec->com_minus_zmp[1] = r->state.y[0] - r->state.y[2];

    if (r->gait) {
        ismpc_gait_output_t g;
        int paused = 0;
        for (j = 0; j < r->n_pause; j++)
            if (rec->t >= r->pause[j].t_start && rec->t < r->pause[j].t_end)
                paused = 1;
        ismpc_gait_set_paused(r->gait, paused);
        t0 = now(r);
        st = ismpc_gait_tick(r->gait, r->tick, &r->state, acc, &next, com_acc, &g);
        rec->tick_us = now(r) - t0;
        rec->mpc = g.mpc;
        rec->gait_mode = g.mode;
        rec->touchdown = g.touchdown;
        rec->stopping = g.stopping;
        rec->swing = g.swing;
        rec->has_template = 1;
        ismpc_gait_template(r->gait, rec->template_pose);
        plan = ismpc_gait_plan(r->gait);
    } else {
        /* footsteps not down yet are offered at their candidate positions */
        for (j = 2; j < r->plan.count; j++) {
            if (r->plan.step[j].land_tick > r->tick) {
                r->plan.step[j].x = r->candidates.step[j].x;
                r->plan.step[j].y = r->candidates.step[j].y;
            }
        }
        t0 = now(r);
        st = ismpc_mpc_iterate(r->mpc, r->tick, &r->state, &r->plan, acc, &next, com_acc, &rec->mpc);
        rec->tick_us = now(r) - t0;
        plan = &r->plan;
        if (st == ISMPC_OK && rec->mpc.qp.status == ISMPC_QP_SOLVED) {
            /* the solve's footsteps become the plan; those touching down keep it */
            for (j = 0; j < rec->mpc.n_free; j++) {
                r->plan.step[rec->mpc.first_free + j].x = rec->mpc.step_x[j];
                r->plan.step[rec->mpc.first_free + j].y = rec->mpc.step_y[j];
            }
        }
    }
    rec->call_status = st;
    ismpc_timeline_region(plan, r->tick, &region);
    rec->support = ismpc_timeline_support_code(plan, &region);
    ismpc_timeline_bbox(plan, &region, &rec->zmp_lo[0], &rec->zmp_hi[0], &rec->zmp_lo[1],
                        &rec->zmp_hi[1]);
    if (st != ISMPC_OK && st != ISMPC_ERR_NUMERIC) {
        r->run_state = ISMPC_RUN_ERROR;
        return st;
    }
    if (r->settings.analyse_feasibility) {
        const double zmp[2] = {r->state.x[2], r->state.y[2]};
        rec->has_interval = 1;
        rec->has_bounds26 = 1;
        for (axis = 0; axis < 2; axis++) {
            if (ismpc_feasibility_sampled_interval(r->mpc, axis, zmp[axis], &rec->xu_lo[axis],
                                                   &rec->xu_hi[axis]) != ISMPC_OK)
                rec->has_interval = 0;
            /* (26) for this run's tail; none for the standard MPC (no stability constraint),
             * footstep variables or the periodic tail (ismpc_feasibility_bounds()) */
            if (!isinf(r->p.beta) || r->p.controller != ISMPC_CONTROLLER_ISMPC ||
                ismpc_feasibility_bounds(&r->p, plan, r->tick, axis, &rec->bounds26_lo[axis],
                                         &rec->bounds26_hi[axis]) != ISMPC_OK)
                rec->has_bounds26 = 0;
        }
    }
    rec->interval_verdict = interval_verdict(rec);
    if (rec->mpc.qp.status != ISMPC_QP_SOLVED) {
        r->run_state = rec->mpc.qp.status == ISMPC_QP_INFEASIBLE        ? ISMPC_RUN_INFEASIBLE
                       : rec->mpc.qp.status == ISMPC_QP_ITERATION_LIMIT ? ISMPC_RUN_ITERATION_LIMIT
                                                                         : ISMPC_RUN_ERROR;
        return st;
    }
    rec->zmp_violation = predicted_violation(r, plan);
    r->state = next;
    r->tick++;
    if (fabs(r->state.x[0] - r->state.x[2]) > ISMPC_RUNNER_DIVERGED ||
        fabs(r->state.y[0] - r->state.y[2]) > ISMPC_RUNNER_DIVERGED)
        r->run_state = ISMPC_RUN_DIVERGED;
    else if (r->tick >= r->total_ticks)
        r->run_state = ISMPC_RUN_DONE;
    return ISMPC_OK;
}

int ismpc_runner_state(const ismpc_runner_t *r)
{
    return r ? r->run_state : ISMPC_RUN_ERROR;
}

const ismpc_footplan_t *ismpc_runner_plan(const ismpc_runner_t *r)
{
    ismpc_runner_t *m = (ismpc_runner_t *)r; /* the executed plan is assembled on demand */
    const ismpc_footstep_t *log;
    const ismpc_footplan_t *cur;
    int n, j;
    if (!r)
        return NULL;
    if (!r->gait)
        return &r->plan;
    /* footsteps down so far, then the current plan's footsteps not down yet */
    n = ismpc_gait_landed(r->gait, &log);
    cur = ismpc_gait_plan(r->gait);
    m->executed = *cur;
    m->executed.count = 0;
    for (j = 0; j < n && j < ISMPC_MAX_FOOTSTEPS; j++)
        m->executed.step[m->executed.count++] = log[j];
    for (j = 2; j < cur->count && m->executed.count < ISMPC_MAX_FOOTSTEPS; j++)
        if (cur->step[j].land_tick > (r->tick > 0 ? r->tick - 1 : 0))
            m->executed.step[m->executed.count++] = cur->step[j];
    return &m->executed;
}

const ismpc_mpc_t *ismpc_runner_mpc(const ismpc_runner_t *r)
{
    return r ? r->mpc : NULL;
}

long ismpc_runner_total_ticks(const ismpc_runner_t *r)
{
    return r ? r->total_ticks : 0;
}

const char *ismpc_run_state_str(int state)
{
    switch (state) {
    case ISMPC_RUN_RUNNING: return "running";
    case ISMPC_RUN_DONE: return "done";
    case ISMPC_RUN_INFEASIBLE: return "infeasible";
    case ISMPC_RUN_DIVERGED: return "diverged";
    case ISMPC_RUN_ERROR: return "error";
    case ISMPC_RUN_ITERATION_LIMIT: return "iteration_limit";
    }
    return "unknown";
}
