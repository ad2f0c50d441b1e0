/*
 * The MPC of ismpc_mpc.h: its workspace, init, and the tick (ismpc_mpc_solve(): build, decide,
 * solve, fall back, predict). The QP build, the standard MPC's cost, the feasibility test, the
 * working set across ticks and the fallback paths are in the ismpc_mpc_*.c files
 * (ismpc_mpc_internal.h).
 */
#include <math.h>
#include <string.h>

#include "ismpc_arena.h"
#include "ismpc_internal.h"
#include "ismpc_mpc_internal.h"

/* ---- memory layout ------------------------------------------------------------------------ */

typedef struct {
    int C, P, max_free, max_n, max_m, max_sp, structured;
} sizes_t;

static sizes_t sizes_of(const ismpc_params_t *p)
{
    sizes_t s;
    s.C = ismpc_params_control_ticks(p);
    s.P = ismpc_params_preview_ticks(p);
    s.max_free = isinf(p->beta) ? 0 : p->max_footsteps;
    /* the ZMP-centring cost is dense in the ZMP velocities: the dense path */
    s.structured = p->qp_solver == ISMPC_QP_SOLVER_STRUCTURED && p->controller == ISMPC_CONTROLLER_ISMPC &&
                   !(p->zmp_center_weight > 0.0);
    /* + 2 slack variables of the soft fallback on the structured path */
    s.max_n = 2 * s.C + 2 * s.max_free + 2;
    s.max_m = 2 * s.C + 2 * s.max_free;
    /* sparse entries: <= 4 per ZMP and kinematic row, <= max_free + 1 per stability row, and a
     * copy of both stability rows with their slack entry for the fallback */
    s.max_sp = 4 * s.max_m + 4 * (s.max_free + 2);
    return s;
}

/* Lay out (or, with mem NULL, just measure) the workspace. Returns the bytes it needs, or 0. */
static size_t layout(const ismpc_params_t *p, void *mem, size_t mem_size, ismpc_mpc_t **out)
{
    const sizes_t s = sizes_of(p);
    const size_t n = (size_t)s.max_n, m = (size_t)s.max_m, C = (size_t)s.C;
    const size_t F = (size_t)s.max_free;
    ismpc_arena_t a;
    ismpc_mpc_t dummy, *w;
    ismpc_qps_dims_t sd;
    ismpc_qp_dims_t qd;
    size_t qp_bytes, need;
    void *qp_mem;

    ismpc_arena_init(&a, mem, mem_size);
    w = ismpc_arena_take(&a, sizeof *w);
    if (!mem)
        w = &dummy;
    else if (!w)
        return 0;
    w->H = ismpc_arena_take(&a, n * n * sizeof(double));
    w->f = ismpc_arena_take(&a, n * sizeof(double));
    w->Aeq = ismpc_arena_take(&a, 2 * n * sizeof(double));
    w->beq = ismpc_arena_take(&a, 2 * sizeof(double));
    w->A = ismpc_arena_take(&a, m * n * sizeof(double));
    w->sp_val = ismpc_arena_take(&a, (size_t)s.max_sp * sizeof(double));
    w->profile = ismpc_arena_take(&a, 2 * C * sizeof(double));
    w->h_free = ismpc_arena_take(&a, (2 * F + 2) * sizeof(double));
    w->lb = ismpc_arena_take(&a, m * sizeof(double));
    w->ub = ismpc_arena_take(&a, m * sizeof(double));
    w->x = ismpc_arena_take(&a, n * sizeof(double));
    w->y_eq = ismpc_arena_take(&a, 2 * sizeof(double));
    w->y_in = ismpc_arena_take(&a, m * sizeof(double));
    w->stab_a = ismpc_arena_take(&a, C * sizeof(double));
    w->tail_w = ismpc_arena_take(&a, ((size_t)s.P + 1) * sizeof(double));
    w->jerk_MtM = ismpc_arena_take(&a, C * C * sizeof(double));
    w->jerk_M = ismpc_arena_take(&a, C * C * sizeof(double));
    w->jerk_free = ismpc_arena_take(&a, C * sizeof(double));
    w->center_sum = ismpc_arena_take(&a, (F + 1) * sizeof(double));
    w->free_state = ismpc_arena_take(&a, 3 * sizeof(double));
    w->pred[0] = ismpc_arena_take(&a, 3 * (C + 1) * sizeof(double));
    w->pred[1] = ismpc_arena_take(&a, 3 * (C + 1) * sizeof(double));
    w->last_x = ismpc_arena_take(&a, n * sizeof(double));
    w->zono = ismpc_arena_take(&a, 3 * (2 * C + 2 * F + 2) * sizeof(double));
    w->zono_fm = ismpc_arena_take(&a, (4 * F + 4) * sizeof(double));
    w->saved = ismpc_arena_take(&a, m * sizeof(active_entry_t));
    w->rows = ismpc_arena_take(&a, m * sizeof(int));
    w->sides = ismpc_arena_take(&a, m * sizeof(int));
    w->rows_in = ismpc_arena_take(&a, m * sizeof(ismpc_qps_row_t));
    w->rows_eq = ismpc_arena_take(&a, 2 * sizeof(ismpc_qps_row_t));
    w->sp_idx = ismpc_arena_take(&a, (size_t)s.max_sp * sizeof(int));
    w->dense_stale = ismpc_arena_take(&a, sizeof(int));
    w->carry_row = ismpc_arena_take(&a, m * sizeof(int));
    w->free_map = ismpc_arena_take(&a, (2 * F + 2) * sizeof(int));
    w->free_land = ismpc_arena_take(&a, (F + 1) * sizeof(long));
    w->saved_land = ismpc_arena_take(&a, (F + 1) * sizeof(long));
    w->last_land = ismpc_arena_take(&a, (F + 1) * sizeof(long));
    if (s.structured) {
        sd.C = s.C;
        sd.nf = 2 * s.max_free + 2;
        sd.n_profiles = 2;
        sd.meq = 2;
        sd.min = s.max_m;
        sd.nnz = s.max_sp;
        qp_bytes = ismpc_qps_work_size(&sd);
    } else {
        qd.n = s.max_n;
        qd.meq = 2;
        qd.min = s.max_m;
        qp_bytes = ismpc_qp_work_size(&qd);
    }
    if (qp_bytes == 0)
        return 0;
    qp_mem = ismpc_arena_take(&a, qp_bytes);
    need = ismpc_arena_need(&a);
    if (need == 0 || !mem)
        return need;
    if (s.structured) {
        ismpc_qps_settings_t qs = ismpc_qps_settings_default();
        qs.max_iterations = p->qp_max_iterations;
        if (ismpc_qps_init(&w->qps, qp_mem, qp_bytes, &sd, &qs) != ISMPC_OK)
            return 0;
        w->qp = NULL;
    } else {
        ismpc_qp_settings_t qs = ismpc_qp_settings_default();
        qs.max_iterations = p->qp_max_iterations;
        if (ismpc_qp_init(&w->qp, qp_mem, qp_bytes, &qd, &qs) != ISMPC_OK)
            return 0;
        w->qps = NULL;
    }
    *out = w;
    return need;
}

size_t ismpc_mpc_work_size(const ismpc_params_t *p)
{
    if (!p || ismpc_params_validate(p, NULL, 0) != ISMPC_OK)
        return 0;
    return layout(p, NULL, 0, NULL);
}

ismpc_status ismpc_mpc_init(ismpc_mpc_t **mpc, void *mem, size_t mem_size, const ismpc_params_t *p,
                            char *err, size_t errlen)
{
    ismpc_mpc_t *w = NULL;
    sizes_t s;
    ismpc_status st;
    if (!mpc || !mem || !p)
        return ISMPC_ERR_ARG;
    st = ismpc_params_validate(p, err, errlen);
    if (st != ISMPC_OK)
        return st;
    if (mem_size < ismpc_mpc_work_size(p)) {
        ismpc_internal_msg(err, errlen, "MPC workspace needs %zu bytes, got %zu", ismpc_mpc_work_size(p),
                mem_size);
        return ISMPC_ERR_MEMORY;
    }
    if (layout(p, mem, mem_size, &w) == 0 || !w) {
        ismpc_internal_msg(err, errlen, "MPC workspace layout failed");
        return ISMPC_ERR_MEMORY;
    }
    s = sizes_of(p);
    w->p = *p;
    w->C = s.C;
    w->P = s.P;
    w->max_free = s.max_free;
    w->max_n = s.max_n;
    w->max_m = s.max_m;
    w->max_sp = s.max_sp;
    w->structured = s.structured;
    *w->dense_stale = 0;
    w->beta_finite = !isinf(p->beta);
    st = ismpc_lip_init(&w->lip, ismpc_params_eta(p), p->delta);
    if (st != ISMPC_OK)
        return st;
    ismpc_mpc_build_stability_model(w);
    {
        /* the row profiles of the structured form do not change from tick to tick */
        int i;
        for (i = 0; i < w->C; i++) {
            w->profile[i] = 1.0;
            w->profile[w->C + i] = w->stab_a[i];
        }
    }
    if (p->controller == ISMPC_CONTROLLER_STANDARD)
        ismpc_mpc_build_jerk_model(w);
    w->n_saved = 0;
    w->saved_tick = 0;
    w->saved_n_free = w->saved_nf = 0;
    w->have_pred = 0;
    w->pred_tick = 0;
    w->last_n_free = 0;
    w->deadline_us = INFINITY;
    w->shifted_run = 0;
    w->armed = 0;
    w->factor_spent = 0;
    w->restore_factor = 0;
    w->zono_ok = 0;
    w->zono_n = 0;
    w->built = 0;
    w->clock = NULL;
    w->clock_ctx = NULL;
    *mpc = w;
    return ISMPC_OK;
}

/* The prediction of the answer in w->x from s at t_{w->tick}, and that answer kept for a deadline
 * tick (ismpc_mpc_solve()). */
static void predict(ismpc_mpc_t *w, const ismpc_mpc_state_t *s)
{
    int axis, i;
    memcpy(w->last_x, w->x, (size_t)(2 * w->C + 2 * w->n_free) * sizeof(double));
    for (i = 0; i < w->n_free; i++)
        w->last_land[i] = w->free_land[i];
    w->last_n_free = w->n_free;
    w->pred_tick = w->tick;
    for (axis = 0; axis < 2; axis++) {
        double *pr = w->pred[axis];
        const double *st = axis == 0 ? s->x : s->y;
        pr[0] = st[0];
        pr[1] = st[1];
        pr[2] = st[2];
        for (i = 0; i < w->C; i++)
            ismpc_lip_step(&w->lip, pr + 3 * i, w->x[axis * w->C + i], pr + 3 * (i + 1));
    }
    w->have_pred = 1;
}

ismpc_status ismpc_mpc_run_solver(ismpc_mpc_t *w, ismpc_mpc_result_t *res)
{
    const double t0 = w->clock ? w->clock(w->clock_ctx) : 0.0;
    ismpc_status st;
    if (w->structured)
        st = ismpc_qps_solve(w->qps, &w->sprob, w->x, w->y_eq, w->y_in, &res->qp);
    else
        st = ismpc_qp_solve(w->qp, &w->prob, w->x, w->y_eq, w->y_in, &res->qp);
    res->qp_us += w->clock ? w->clock(w->clock_ctx) - t0 : 0.0;
    if (res->qp.status != ISMPC_QP_SOLVED)
        w->factor_spent = 1;
    return st;
}

ismpc_status ismpc_mpc_solve(ismpc_mpc_t *w, long tick, const ismpc_mpc_state_t *s,
                             const ismpc_footplan_t *plan, ismpc_mpc_result_t *res)
{
    ismpc_status st;
    int i, decided;
    if (!w || !s || !plan || !res || plan->count < 2)
        return ISMPC_ERR_ARG;
    for (i = 0; i < 3; i++)
        if (!isfinite(s->x[i]) || !isfinite(s->y[i]))
            return ISMPC_ERR_NUMERIC;
    memset(res, 0, sizeof *res);
    w->factor_spent = 0;
    st = ismpc_mpc_build_qp(w, tick, s, plan);
    if (st != ISMPC_OK)
        return st;
    ismpc_mpc_arm_deadline(w, tick);
    {
        const double t0 = w->clock ? w->clock(w->clock_ctx) : 0.0;
        ismpc_mpc_feasible_set(w);
        decided = ismpc_mpc_certainly_infeasible(w, w->beq);
        res->qp_us += w->clock ? w->clock(w->clock_ctx) - t0 : 0.0;
    }
    if (w->structured && w->restore_factor)
        ismpc_qps_restore_factor(w->qps); /* the last tick failed: its start is the last solved */
    ismpc_mpc_restore_working_set(w);
    if (w->structured && (w->p.pullback == ISMPC_PULLBACK_PREDICTION
                          || w->p.fallback == ISMPC_FALLBACK_SOFT || w->deadline_us < INFINITY))
        ismpc_qps_keep_factor(w->qps); /* for the pullback's solve, or the next tick, if this fails */
    if (decided) {
        /* beq outside the feasible set: no solve, the verdict the dual method would reach */
        res->qp.status = ISMPC_QP_INFEASIBLE;
        st = ISMPC_OK;
    } else {
        st = ismpc_mpc_run_solver(w, res);
    }
    res->first_free = w->first_free;
    res->n_free = w->n_free;
    res->n_variables = w->prob.dims.n;
    res->n_inequalities = w->prob.dims.min;
    if (st != ISMPC_OK && st != ISMPC_ERR_NUMERIC)
        return st;
    res->hard_status = res->qp.status;
    res->state = *s;
    if (res->qp.status == ISMPC_QP_INFEASIBLE && w->p.pullback == ISMPC_PULLBACK_PREDICTION &&
        w->prob.dims.meq > 0 && !ismpc_mpc_past_deadline(w)) {
        st = ismpc_mpc_pull_back(w, tick, s, res);
        if (st != ISMPC_OK)
            return st;
    }
    if (res->qp.status == ISMPC_QP_INFEASIBLE && w->p.fallback == ISMPC_FALLBACK_SOFT &&
        w->prob.dims.meq > 0 && !ismpc_mpc_past_deadline(w)) {
        st = ismpc_mpc_soft_fallback(w, res);
        if (st != ISMPC_OK && st != ISMPC_ERR_NUMERIC)
            return st;
    }
    if (res->qp.status != ISMPC_QP_SOLVED && w->armed
        && (res->qp.status == ISMPC_QP_TIME_LIMIT || ismpc_mpc_past_deadline(w))) {
        /* out of time (in the hard solve, or after it failed): the last answer shifted on. The
         * next tick goes on from the working set the stopped solve reached, with its factor,
         * when it left one (else from the last solved one, restored): a solve longer than the
         * budget is spread over ticks instead of started again every tick */
        if (w->structured && ismpc_qps_can_carry(w->qps)
            && ismpc_qps_active_set(w->qps, NULL, NULL, 0) > 0) {
            ismpc_mpc_save_working_set(w);
            w->restore_factor = 0;
        } else {
            w->restore_factor = 1;
        }
        ismpc_mpc_shift_last_answer(w, plan, res);
        w->shifted_run++;
        st = ISMPC_OK;
    } else if (res->qp.status != ISMPC_QP_SOLVED) {
        /* keep the working set of the last good solve for the next attempt */
        w->restore_factor = 1;
        return st;
    } else {
        ismpc_mpc_save_working_set(w);
        w->shifted_run = 0;
        w->restore_factor = 0;
    }
    res->zmp_velocity[0] = w->x[0];
    res->zmp_velocity[1] = w->x[w->C];
    for (i = 0; i < w->n_free; i++) {
        res->step_x[i] = w->x[2 * w->C + i];
        res->step_y[i] = w->x[2 * w->C + w->n_free + i];
    }
    predict(w, &res->state);
    return ISMPC_OK;
}

ismpc_status ismpc_mpc_iterate(ismpc_mpc_t *w, long tick, const ismpc_mpc_state_t *s,
                               const ismpc_footplan_t *plan, const double accel[2],
                               ismpc_mpc_state_t *next, double com_acc[2], ismpc_mpc_result_t *res)
{
    ismpc_status st;
    ismpc_mpc_state_t out;
    double ax = 0.0, ay = 0.0;
    if (!next)
        return ISMPC_ERR_ARG;
    st = ismpc_mpc_solve(w, tick, s, plan, res);
    if (st != ISMPC_OK || res->qp.status != ISMPC_QP_SOLVED)
        return st;
    /* apply the first input and integrate (4) over [t_k, t_{k+1}] (Sec. VI-B, steps 2-3) */
    ismpc_lip_evolve(w->lip.eta, res->state.x, res->zmp_velocity[0], accel ? accel[0] : 0.0,
                     w->p.delta, out.x, &ax);
    ismpc_lip_evolve(w->lip.eta, res->state.y, res->zmp_velocity[1], accel ? accel[1] : 0.0,
                     w->p.delta, out.y, &ay);
    *next = out;
    if (com_acc) {
        com_acc[0] = ax;
        com_acc[1] = ay;
    }
    return ISMPC_OK;
}

const double *ismpc_mpc_prediction(const ismpc_mpc_t *w, int axis)
{
    if (!w || !w->have_pred || axis < 0 || axis > 1)
        return NULL;
    return w->pred[axis];
}

int ismpc_mpc_control_ticks(const ismpc_mpc_t *w)
{
    return w ? w->C : 0;
}

const ismpc_qp_problem_t *ismpc_mpc_last_qp(const ismpc_mpc_t *w)
{
    if (!w || !w->built)
        return NULL;
    if (*w->dense_stale)
        ismpc_mpc_expand_dense(w);
    return &w->prob;
}

const ismpc_qps_problem_t *ismpc_mpc_last_structured_qp(const ismpc_mpc_t *w)
{
    return w && w->built ? &w->sprob : NULL;
}

void ismpc_mpc_reset(ismpc_mpc_t *w)
{
    if (!w)
        return;
    w->n_saved = 0;
    if (w->structured)
        ismpc_qps_reset(w->qps);
    else
        ismpc_qp_reset(w->qp);
}

ismpc_status ismpc_mpc_stability_row(const ismpc_mpc_t *w, int axis, ismpc_mpc_stability_t *out)
{
    if (!w || !out || axis < 0 || axis > 1)
        return ISMPC_ERR_ARG;
    if (!w->built || w->p.controller != ISMPC_CONTROLLER_ISMPC)
        return ISMPC_ERR_UNSUPPORTED;
    out->a = w->stab_a;
    out->kappa = w->kappa;
    out->rho = w->rho;
    out->tail_const = w->tail_const[axis];
    out->has_free_terms = w->tail_has_free;
    return ISMPC_OK;
}

void ismpc_mpc_set_clock(ismpc_mpc_t *w, ismpc_clock_us_fn clock, void *ctx)
{
    if (!w)
        return;
    w->clock = clock;
    w->clock_ctx = ctx;
}

void ismpc_mpc_set_deadline(ismpc_mpc_t *w, double deadline_us)
{
    if (!w)
        return;
    w->deadline_us = deadline_us < INFINITY ? deadline_us : INFINITY; /* NaN: none */
}

ismpc_status ismpc_mpc_last_solution(const ismpc_mpc_t *w, const double **x, const double **y_eq,
                                     const double **y_in)
{
    if (!w || !x || !y_eq || !y_in)
        return ISMPC_ERR_ARG;
    if (!w->built)
        return ISMPC_ERR_UNSUPPORTED;
    *x = w->x;
    *y_eq = w->y_eq;
    *y_in = w->y_in;
    return ISMPC_OK;
}
