#include "ismpc_mpc.h"

#include <math.h>
#include <string.h>

#include "ismpc_arena.h"
#include "ismpc_internal.h"

#include "ismpc_lip.h"
#include "ismpc_qps.h"

/* A remembered working-set entry, keyed so that it survives the time shift to the next tick. */
typedef struct {
    long key;  /* ZMP row: absolute tick of the sample; kinematic row: the footstep's touchdown
                  tick (plan indices shift when the gait drops landed footsteps) */
    int kind;  /* 0 ZMP, 1 kinematic */
    int axis;  /* 0 / 1: the row's local axis */
    int side;  /* -1 lower, +1 upper */
} active_entry_t;

struct ismpc_mpc {
    ismpc_params_t p;
    ismpc_lip_t lip;
    int C, P, max_free, max_n, max_m;
    int beta_finite;

    int structured;      /* the QP goes to ismpc_qps (else the dense ismpc_qp) */

    /* QP in structured form (built every tick): diagonal cost, rows as ramp + sparse parts */
    ismpc_qps_row_t *rows_in, *rows_eq; /* [max_m], [2] */
    int *sp_idx;                 /* [max_sp] sparse pool */
    double *sp_val;
    int n_sp, max_sp;
    double *profile;             /* [2*C]: 0 all ones (ZMP rows), 1 the stability coefficients */
    double *h_free;              /* [2*max_free + 2] */
    ismpc_qps_problem_t sprob;
    ismpc_qps_t *qps;

    /* QP vectors, sized for max_n variables and max_m inequality rows */
    double *f, *beq, *lb, *ub, *x, *y_eq, *y_in;
    /* dense form: the dense path's problem, and for the structured path a copy expanded on demand
     * by ismpc_mpc_last_qp() (the pointers are const-correct: the struct is not written) */
    double *H, *Aeq, *A;
    int *dense_stale;            /* 1: H, Aeq, A do not hold the last structured build yet */
    ismpc_qp_problem_t prob;
    ismpc_qp_t *qp;              /* dense solver, NULL on the structured path */

    /* stability constraint (IS-MPC) */
    double *stab_a;      /* [C] */
    double *tail_w;      /* [P + 1], weight of the region centre at sample t, t = C..P */
    double kappa, rho;
    double tail_const[2];
    int tail_has_free;

    /* standard MPC: jerk_i = eta^2 (comvel_i - zdot_i) = sum_l M_il zdot_l + j0_i */
    double *jerk_MtM;    /* [C*C], 2 M'M (Hessian block per axis) */
    double *jerk_M;      /* [C*C] */
    double *jerk_free;   /* [C] scratch: free response j0 */
    double *center_sum;  /* [max_free + 1] scratch of the ZMP-centring cost: suffix sums */
    double *free_state;  /* [3] */

    /* prediction of the last answer (a solve, or the shifted plan of a deadline tick) */
    double *pred[2];     /* [(C+1)*3] each, the states at t_{pred_tick} .. t_{pred_tick + C} */
    int have_pred;
    long pred_tick;
    /* the last answer's variables, for the deadline: the plan shifted on by one tick */
    double *last_x;      /* [max_n] */
    long *last_land;     /* [max_free] touchdown ticks of its footstep variables */
    int last_n_free;
    double deadline_us;  /* on the clock; +INFINITY: none (ismpc_mpc_set_deadline()) */
    int shifted_run;     /* consecutive deadline ticks answered with the shifted plan */
    int armed;           /* the deadline applies to this tick (arm_deadline()) */
    int factor_spent;    /* a solve of this tick failed: the kept factor is the one to carry */
    int restore_factor;  /* the last tick did not end solved: put the kept factor back first */
    /* the set of stability right-hand sides for which the last build is feasible (a zonotope,
     * feasible_set()): centre, generators sorted by angle, and whether it is known */
    double *zono;        /* [3 * (2C + 2 max_free + 2)] generators (x, y, angle) */
    double *zono_fm;     /* [4 max_free + 4] scratch: footstep coefficients of the stability rows */
    int zono_n, zono_ok;
    double zono_c[2], zono_scale;

    /* working set across ticks */
    active_entry_t *saved;
    int n_saved;
    int *rows, *sides;   /* [max_m] scratch */
    /* the time shift for ismpc_qps_set_shift(): the saved set's tick and free footsteps (a
     * footstep is known by its touchdown tick: the gait's plans drop landed footsteps) */
    long saved_tick;
    int saved_n_free, saved_nf;
    long *free_land, *saved_land; /* [max_free] touchdown ticks of this and the saved solve's */
    int *carry_row;      /* [max_m] next row of each saved entry, -1: gone */
    int *free_map;       /* [2*max_free + 2] next index of each free variable of the saved solve */
    int built;
    int first_free, n_free;
    long tick;
    ismpc_clock_us_fn clock;
    void *clock_ctx;
};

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
        ismpc_qps_dims_t sd;
        sd.C = s.C;
        sd.nf = 2 * s.max_free + 2;
        sd.n_profiles = 2;
        sd.meq = 2;
        sd.min = s.max_m;
        sd.nnz = s.max_sp;
        qp_bytes = ismpc_qps_work_size(&sd);
        if (qp_bytes == 0)
            return 0;
        qp_mem = ismpc_arena_take(&a, qp_bytes);
        need = ismpc_arena_need(&a);
        if (need == 0)
            return 0;
        if (mem) {
            ismpc_qps_settings_t qs = ismpc_qps_settings_default();
            qs.max_iterations = p->qp_max_iterations;
            if (ismpc_qps_init(&w->qps, qp_mem, qp_bytes, &sd, &qs) != ISMPC_OK)
                return 0;
            w->qp = NULL;
        }
    } else {
        ismpc_qp_dims_t qd;
        qd.n = s.max_n;
        qd.meq = 2;
        qd.min = s.max_m;
        qp_bytes = ismpc_qp_work_size(&qd);
        if (qp_bytes == 0)
            return 0;
        qp_mem = ismpc_arena_take(&a, qp_bytes);
        need = ismpc_arena_need(&a);
        if (need == 0)
            return 0;
        if (mem) {
            ismpc_qp_settings_t qs = ismpc_qp_settings_default();
            qs.max_iterations = p->qp_max_iterations;
            if (ismpc_qp_init(&w->qp, qp_mem, qp_bytes, &qd, &qs) != ISMPC_OK)
                return 0;
            w->qps = NULL;
        }
    }
    if (mem)
        *out = w;
    return need;
}

size_t ismpc_mpc_work_size(const ismpc_params_t *p)
{
    if (!p || ismpc_params_validate(p, NULL, 0) != ISMPC_OK)
        return 0;
    return layout(p, NULL, 0, NULL);
}

/* Standard MPC: CoM velocity at t_{k+i} responds to ZMP velocity l < i through g_{i-1-l}. */
static void build_jerk_model(ismpc_mpc_t *w)
{
    const int C = w->C;
    const double eta2 = w->lip.eta * w->lip.eta;
    double v[3] = {w->lip.B[0], w->lip.B[1], w->lip.B[2]};
    int i, l, r;
    /* g_m = e2' A^m B, stored temporarily in jerk_free */
    for (i = 0; i < C; i++) {
        w->jerk_free[i] = v[1];
        ismpc_lip_step(&w->lip, v, 0.0, v);
    }
    for (i = 0; i < C; i++)
        for (l = 0; l < C; l++)
            w->jerk_M[i * C + l] = l < i ? eta2 * w->jerk_free[i - 1 - l] : (l == i ? -eta2 : 0.0);
    for (i = 0; i < C; i++)
        for (l = 0; l < C; l++) {
            double sum = 0.0;
            for (r = (i > l ? i : l); r < C; r++)
                sum += w->jerk_M[r * C + i] * w->jerk_M[r * C + l];
            w->jerk_MtM[i * C + l] = 2.0 * sum;
        }
}

/* Stability constraint coefficients for the chosen tail (see the header). */
static void build_stability_model(ismpc_mpc_t *w)
{
    const int C = w->C, P = w->P;
    const double lam = w->lip.lambda, eta = w->lip.eta, delta = w->lip.delta;
    const double lamC = pow(lam, C);
    double phi = 1.0;
    int i;
    w->kappa = eta / (1.0 - lam);
    w->rho = 0.0;
    for (i = 0; i <= P; i++)
        w->tail_w[i] = 0.0;
    for (i = 0; i < C; i++)
        w->stab_a[i] = pow(lam, i);
    if (w->p.tail == ISMPC_TAIL_PERIODIC) {
        w->kappa = eta * (1.0 - lamC) / (1.0 - lam); /* eq. (22) */
        return;
    }
    if (w->p.tail != ISMPC_TAIL_ANTICIPATIVE)
        return; /* truncated, eq. (20) */
    if (w->p.tail_residual == ISMPC_RESIDUAL_PERIODIC)
        phi = 1.0 / (1.0 - pow(lam, P - C));
    /* sum_{i=C}^{P-1} lambda^i (c_{i+1} - c_i) / delta, regrouped by centre sample */
    if (P > C) {
        w->tail_w[C] -= phi * lamC / delta;
        for (i = C + 1; i < P; i++)
            w->tail_w[i] += phi * (pow(lam, i - 1) - pow(lam, i)) / delta;
        w->tail_w[P] += phi * pow(lam, P - 1) / delta;
    }
    if (w->p.tail_form == ISMPC_TAIL_FORM_POSITION) {
        /* eq. (25) with the tail at the centre: the planned ZMP counts over [t_k, t_{k+C}] only */
        for (i = 0; i < C; i++)
            w->stab_a[i] -= w->kappa * delta * lamC;
        w->rho = w->kappa * lamC;
        w->tail_w[C] += w->kappa * lamC;
    }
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
    build_stability_model(w);
    {
        /* the row profiles of the structured form do not change from tick to tick */
        int i;
        for (i = 0; i < w->C; i++) {
            w->profile[i] = 1.0;
            w->profile[w->C + i] = w->stab_a[i];
        }
    }
    if (p->controller == ISMPC_CONTROLLER_STANDARD)
        build_jerk_model(w);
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

/* ---- QP build ----------------------------------------------------------------------------- */

/* The QP is built in the structured form of ismpc_qps.h: ramp blocks = the ZMP velocities of x
 * and y, free variables = [x_f (F), y_f (F)] (plus two slacks in the structured fallback).
 * Profile 0 (all ones) makes a row's ramp part the ZMP displacement delta * sum_{l<i} zdot_l;
 * profile 1 holds the stability coefficients a_i. The dense path expands the same rows. */

static int is_free(const ismpc_mpc_t *w, int j)
{
    return w->n_free > 0 && j >= w->first_free && j < w->first_free + w->n_free;
}

/* Add val to free variable idx in the row whose entries start at `begin` (merging repeats). */
static void sp_add(ismpc_mpc_t *w, int begin, int idx, double val)
{
    int e;
    if (val == 0.0)
        return;
    for (e = begin; e < w->n_sp; e++) {
        if (w->sp_idx[e] == idx) {
            w->sp_val[e] += val;
            return;
        }
    }
    w->sp_idx[w->n_sp] = idx;
    w->sp_val[w->n_sp] = val;
    w->n_sp++;
}

static void row_begin(ismpc_mpc_t *w, ismpc_qps_row_t *r, int len, int profile, double c0, double c1)
{
    r->len = len;
    r->profile = profile;
    r->c[0] = c0;
    r->c[1] = c1;
    r->sp_begin = w->n_sp;
    r->sp_count = 0;
}

static void row_end(const ismpc_mpc_t *w, ismpc_qps_row_t *r)
{
    r->sp_count = w->n_sp - r->sp_begin;
}

/* Weight wt of footstep j's coordinate `axis` into the row (its variable if free), else into
 * *fixed as a constant. */
static void add_step_term(ismpc_mpc_t *w, const ismpc_footplan_t *plan, int begin, int j, int axis,
                          double wt, double *fixed)
{
    if (wt == 0.0)
        return;
    if (is_free(w, j))
        sp_add(w, begin, axis * w->n_free + (j - w->first_free), wt);
    else
        *fixed += wt * (axis == 0 ? plan->step[j].x : plan->step[j].y);
}

static void set_problem_views(ismpc_mpc_t *w, int meq)
{
    const int n = 2 * w->C + w->sprob.dims.nf;
    w->sprob.dims.C = w->C;
    w->sprob.dims.n_profiles = 2;
    w->sprob.dims.meq = meq;
    w->sprob.dims.min = 2 * w->C + 2 * w->n_free;
    w->sprob.dims.nnz = w->n_sp;
    w->sprob.profile = w->profile;
    w->sprob.h_ramp = 2.0; /* ||Xdot_z||^2 + ||Ydot_z||^2 */
    w->sprob.h_free = w->h_free;
    w->sprob.f = w->f;
    w->sprob.eq = w->rows_eq;
    w->sprob.beq = w->beq;
    w->sprob.in = w->rows_in;
    w->sprob.lb = w->lb;
    w->sprob.ub = w->ub;
    w->sprob.sp_idx = w->sp_idx;
    w->sprob.sp_val = w->sp_val;
    w->prob.dims.n = n;
    w->prob.dims.meq = meq;
    w->prob.dims.min = w->sprob.dims.min;
    w->prob.H = w->H;
    w->prob.f = w->f;
    w->prob.Aeq = w->Aeq;
    w->prob.beq = w->beq;
    w->prob.A = w->A;
    w->prob.lb = w->lb;
    w->prob.ub = w->ub;
}

/* Expand the structured build into H, Aeq, A (the dense path, dumps, checks). */
static void expand_dense(const ismpc_mpc_t *w)
{
    ismpc_qps_expand(&w->sprob, w->H, w->Aeq, w->A);
    *w->dense_stale = 0;
}

/* The standard MPC's cost: CoM jerk norms (Sec. VII-A), H = 2 M'M per axis, f = 2 M' j0. */
static void standard_cost(ismpc_mpc_t *w, const ismpc_mpc_state_t *s)
{
    const int C = w->C, n = w->prob.dims.n;
    const double eta2 = w->lip.eta * w->lip.eta;
    int axis, i, l;
    for (axis = 0; axis < 2; axis++) {
        const double *st = axis == 0 ? s->x : s->y;
        double v[3] = {st[0], st[1], st[2]};
        for (i = 0; i < C; i++) {
            w->jerk_free[i] = eta2 * v[1];
            ismpc_lip_step(&w->lip, v, 0.0, v);
        }
        for (i = 0; i < C; i++) {
            double sum = 0.0;
            for (l = i; l < C; l++)
                sum += w->jerk_M[l * C + i] * w->jerk_free[l];
            w->f[axis * C + i] = 2.0 * sum;
            for (l = 0; l < C; l++)
                w->H[(size_t)(axis * C + i) * n + axis * C + l] = w->jerk_MtM[i * C + l];
        }
    }
}

/*
 * The ZMP-centring cost (zmp_center_weight W > 0, both controllers; Sec. VII-A, Fig. 11):
 * W sum_{i=1..C} |z_i - c_i|^2 per axis, with z_i = z0 + delta sum_{l<i} zdot_l the planned ZMP
 * and c_i = w0 p_j0 + w1 p_j1 the centre of its region (footstep variables where free). With
 * e_i = g_i' x + h_i: H += 2W sum_i g_i g_i', f += 2W sum_i h_i g_i. The ramp part of g_i is delta
 * on zdot_0..zdot_{i-1}, so the ramp block is 2W delta^2 (C - max(l, m)) and the cross and linear
 * terms are suffix sums over i. Dense path only (the structured cost is diagonal).
 */
static void zmp_center_cost(ismpc_mpc_t *w, long tick, const ismpc_mpc_state_t *s,
                            const ismpc_footplan_t *plan)
{
    const int C = w->C, F = w->n_free, n = w->prob.dims.n;
    const double W2 = 2.0 * w->p.zmp_center_weight, delta = w->p.delta;
    int axis, i, l, m, f;
    for (axis = 0; axis < 2; axis++) {
        const double z0 = axis == 0 ? s->x[2] : s->y[2];
        const int r0 = axis * C, v0 = 2 * C + axis * F;
        double hsum = 0.0;
        for (l = 0; l < C; l++)
            for (m = 0; m < C; m++)
                w->H[(size_t)(r0 + l) * n + r0 + m] += W2 * delta * delta * (double)(C - (l > m ? l : m));
        for (f = 0; f < F; f++)
            w->center_sum[f] = 0.0;
        /* i from C down to 1: after adding sample i the sums run over i..C, i.e. i > l = i - 1 */
        for (i = C; i >= 1; i--) {
            ismpc_region_t r;
            double u[2] = {0.0, 0.0}, h = z0;
            int vf[2] = {-1, -1}, q;
            ismpc_timeline_region(plan, tick + i, &r);
            for (q = 0; q < 2; q++) {
                const int jj = q == 0 ? r.j0 : r.j1;
                const double wq = q == 0 ? r.w0 : r.w1;
                if (wq == 0.0)
                    continue;
                if (is_free(w, jj)) {
                    vf[q] = jj - w->first_free;
                    u[q] = -wq;
                } else {
                    h -= wq * (axis == 0 ? plan->step[jj].x : plan->step[jj].y);
                }
            }
            if (vf[0] >= 0 && vf[0] == vf[1]) {
                u[0] += u[1];
                vf[1] = -1;
            }
            hsum += h;
            for (q = 0; q < 2; q++) {
                int q2;
                if (vf[q] < 0)
                    continue;
                w->center_sum[vf[q]] += u[q];
                w->f[v0 + vf[q]] += W2 * h * u[q];
                for (q2 = 0; q2 < 2; q2++)
                    if (vf[q2] >= 0)
                        w->H[(size_t)(v0 + vf[q]) * n + v0 + vf[q2]] += W2 * u[q] * u[q2];
            }
            l = i - 1;
            w->f[r0 + l] += W2 * delta * hsum;
            for (f = 0; f < F; f++) {
                const double hv = W2 * delta * w->center_sum[f];
                if (hv == 0.0)
                    continue;
                w->H[(size_t)(r0 + l) * n + v0 + f] += hv;
                w->H[(size_t)(v0 + f) * n + r0 + l] += hv;
            }
        }
    }
}

static ismpc_status build_qp(ismpc_mpc_t *w, long tick, const ismpc_mpc_state_t *s,
                             const ismpc_footplan_t *plan)
{
    const int C = w->C, P = w->P;
    const double delta = w->p.delta;
    int i, j, fidx, axis;
    const double z0[2] = {s->x[2], s->y[2]};

    /* footstep variables: not down at t_k, down before t_{k+C} */
    w->first_free = plan->count;
    w->n_free = 0;
    if (w->beta_finite) {
        for (j = 2; j < plan->count; j++)
            if (plan->step[j].land_tick > tick)
                break;
        w->first_free = j;
        for (; j < plan->count && plan->step[j].land_tick < tick + C; j++)
            w->n_free++;
        if (w->n_free > w->max_free)
            return ISMPC_ERR_DIMS;
    }
    w->n_sp = 0;
    w->sprob.dims.nf = 2 * w->n_free;

    /* cost: ||zdot||^2 + beta ||p_f - p_f^candidate||^2 (diagonal) */
    for (i = 0; i < 2 * C; i++)
        w->f[i] = 0.0;
    for (fidx = 0; fidx < w->n_free; fidx++) {
        const ismpc_footstep_t *fs = &plan->step[w->first_free + fidx];
        w->free_land[fidx] = fs->land_tick;
        w->h_free[fidx] = w->h_free[w->n_free + fidx] = 2.0 * w->p.beta;
        w->f[2 * C + fidx] = -2.0 * w->p.beta * fs->x;
        w->f[2 * C + w->n_free + fidx] = -2.0 * w->p.beta * fs->y;
    }
    /* ZMP constraints (6), samples i = 1..C, in the region's own frame:
     * z(i) = z0 + delta * sum_{l<i} zdot_l, centre = w0 p_j0 + w1 p_j1 */
    for (i = 1; i <= C; i++) {
        ismpc_region_t r;
        double c, sn, fixed_x = 0.0, fixed_y = 0.0, off_x, off_y;
        ismpc_qps_row_t *rx = &w->rows_in[2 * (i - 1)], *ry = rx + 1;
        int q;
        ismpc_timeline_region(plan, tick + i, &r);
        c = cos(r.theta);
        sn = sin(r.theta);
        row_begin(w, rx, i, 0, delta * c, delta * sn);
        for (q = 0; q < 2; q++) {
            const int jj = q == 0 ? r.j0 : r.j1;
            const double wq = q == 0 ? r.w0 : r.w1;
            if (wq == 0.0)
                continue;
            if (is_free(w, jj)) {
                const int f = jj - w->first_free;
                sp_add(w, rx->sp_begin, f, -c * wq);
                sp_add(w, rx->sp_begin, w->n_free + f, -sn * wq);
            } else {
                fixed_x += wq * plan->step[jj].x;
                fixed_y += wq * plan->step[jj].y;
            }
        }
        row_end(w, rx);
        row_begin(w, ry, i, 0, -delta * sn, delta * c);
        for (q = 0; q < 2; q++) {
            const int jj = q == 0 ? r.j0 : r.j1;
            const double wq = q == 0 ? r.w0 : r.w1;
            if (wq == 0.0 || !is_free(w, jj))
                continue;
            sp_add(w, ry->sp_begin, jj - w->first_free, sn * wq);
            sp_add(w, ry->sp_begin, w->n_free + jj - w->first_free, -c * wq);
        }
        row_end(w, ry);
        off_x = c * (z0[0] - fixed_x) + sn * (z0[1] - fixed_y);
        off_y = -sn * (z0[0] - fixed_x) + c * (z0[1] - fixed_y);
        w->lb[2 * (i - 1)] = -r.half_x - off_x;
        w->ub[2 * (i - 1)] = r.half_x - off_x;
        w->lb[2 * (i - 1) + 1] = -r.half_y - off_y;
        w->ub[2 * (i - 1) + 1] = r.half_y - off_y;
    }

    /* kinematic constraints (7) for each free footstep, in its predecessor's frame */
    for (fidx = 0; fidx < w->n_free; fidx++) {
        const int jj = w->first_free + fidx, jp = jj - 1;
        const ismpc_footstep_t *prev = &plan->step[jp];
        const double c = cos(prev->theta), sn = sin(prev->theta);
        const double sign = plan->step[jj].foot == ISMPC_FOOT_LEFT ? 1.0 : -1.0;
        ismpc_qps_row_t *rx = &w->rows_in[2 * C + 2 * fidx], *ry = rx + 1;
        const int vx = fidx, vy = w->n_free + fidx;
        const int pfree = is_free(w, jp);
        double off_x = 0.0, off_y = 0.0;
        row_begin(w, rx, 0, 0, 0.0, 0.0);
        sp_add(w, rx->sp_begin, vx, c);
        sp_add(w, rx->sp_begin, vy, sn);
        if (pfree) {
            sp_add(w, rx->sp_begin, vx - 1, -c);
            sp_add(w, rx->sp_begin, vy - 1, -sn);
        }
        row_end(w, rx);
        row_begin(w, ry, 0, 0, 0.0, 0.0);
        sp_add(w, ry->sp_begin, vx, -sn);
        sp_add(w, ry->sp_begin, vy, c);
        if (pfree) {
            sp_add(w, ry->sp_begin, vx - 1, sn);
            sp_add(w, ry->sp_begin, vy - 1, -c);
        } else {
            off_x = -(c * prev->x + sn * prev->y);
            off_y = -(-sn * prev->x + c * prev->y);
        }
        row_end(w, ry);
        w->lb[2 * C + 2 * fidx] = -0.5 * w->p.d_ax - off_x;
        w->ub[2 * C + 2 * fidx] = 0.5 * w->p.d_ax - off_x;
        w->lb[2 * C + 2 * fidx + 1] = sign * w->p.ell - 0.5 * w->p.d_ay - off_y;
        w->ub[2 * C + 2 * fidx + 1] = sign * w->p.ell + 0.5 * w->p.d_ay - off_y;
    }

    /* stability constraint (18) / (25), one row per axis */
    w->tail_has_free = 0;
    if (w->p.controller == ISMPC_CONTROLLER_ISMPC) {
        for (axis = 0; axis < 2; axis++) {
            const double *st = axis == 0 ? s->x : s->y;
            const double xu = ismpc_lip_dcm(w->lip.eta, st[0], st[1]);
            ismpc_qps_row_t *row = &w->rows_eq[axis];
            double fixed = 0.0;
            int t;
            row_begin(w, row, C, 1, axis == 0 ? 1.0 : 0.0, axis == 0 ? 0.0 : 1.0);
            for (t = C; t <= P; t++) {
                ismpc_region_t r;
                if (w->tail_w[t] == 0.0)
                    continue;
                ismpc_timeline_region(plan, tick + t, &r);
                if (is_free(w, r.j0) || is_free(w, r.j1))
                    w->tail_has_free = 1;
                add_step_term(w, plan, row->sp_begin, r.j0, axis, w->tail_w[t] * r.w0, &fixed);
                add_step_term(w, plan, row->sp_begin, r.j1, axis, w->tail_w[t] * r.w1, &fixed);
            }
            row_end(w, row);
            w->tail_const[axis] = fixed;
            w->beq[axis] = w->kappa * (xu - z0[axis]) + w->rho * z0[axis] - fixed;
        }
    }
    set_problem_views(w, w->p.controller == ISMPC_CONTROLLER_ISMPC ? 2 : 0);
    if (w->structured) {
        *w->dense_stale = 1;
    } else {
        expand_dense(w);
        if (w->p.controller == ISMPC_CONTROLLER_STANDARD)
            standard_cost(w, s);
        if (w->p.zmp_center_weight > 0.0)
            zmp_center_cost(w, tick, s, plan);
    }
    w->tick = tick;
    w->built = 1;
    return ISMPC_OK;
}

/* Dense fallback: the stability rows as the penalty W |Aeq x - beq|^2 (H += 2W a a', f -= 2W b a). */
static void soften_stability_dense(ismpc_mpc_t *w)
{
    const int n = w->prob.dims.n;
    const double W = w->p.fallback_weight;
    int r, i, j;
    for (r = 0; r < w->prob.dims.meq; r++) {
        const double *a = w->Aeq + (size_t)r * n;
        for (i = 0; i < n; i++) {
            if (a[i] == 0.0)
                continue;
            w->f[i] -= 2.0 * W * w->beq[r] * a[i];
            for (j = 0; j < n; j++)
                w->H[(size_t)i * n + j] += 2.0 * W * a[i] * a[j];
        }
    }
    w->prob.dims.meq = 0;
}

/* Structured fallback, the same optimum: a slack s per axis with cost W s^2 and the stability row
 * a x - s = b, so that the cost stays diagonal (eliminating s gives W |a x - b|^2). */
static void soften_stability_structured(ismpc_mpc_t *w)
{
    const int nf = 2 * w->n_free;
    int axis, e;
    for (axis = 0; axis < 2; axis++) {
        ismpc_qps_row_t *row = &w->rows_eq[axis];
        const int begin = w->n_sp;
        for (e = row->sp_begin; e < row->sp_begin + row->sp_count; e++) {
            w->sp_idx[w->n_sp] = w->sp_idx[e];
            w->sp_val[w->n_sp] = w->sp_val[e];
            w->n_sp++;
        }
        w->sp_idx[w->n_sp] = nf + axis;
        w->sp_val[w->n_sp] = -1.0;
        w->n_sp++;
        row->sp_begin = begin;
        row->sp_count = w->n_sp - begin;
        w->h_free[nf + axis] = 2.0 * w->p.fallback_weight;
        w->f[2 * w->C + nf + axis] = 0.0;
    }
    w->sprob.dims.nf = nf + 2;
    set_problem_views(w, 2);
    *w->dense_stale = 1;
}

/* Map the working set saved at the previous tick onto this tick's rows (time shift). */
static void restore_working_set(ismpc_mpc_t *w)
{
    int q, count = 0;
    for (q = 0; q < w->n_saved; q++) {
        const active_entry_t *e = &w->saved[q];
        int row = -1;
        if (e->kind == 0) {
            const long i = e->key - w->tick;
            if (i >= 1 && i <= w->C)
                row = 2 * (int)(i - 1) + e->axis;
        } else {
            int f;
            for (f = 0; f < w->n_free; f++)
                if (w->free_land[f] == e->key)
                    row = 2 * w->C + 2 * f + e->axis;
        }
        if (row >= 0) {
            w->rows[count] = row;
            w->sides[count] = e->side;
            count++;
        }
        w->carry_row[q] = row;
    }
    if (w->structured) {
        /* the saved set is the last solve's: announce how the QP moved so that the solver can
         * carry its factor (ZMP rows lose their first ZMP velocity per tick, footsteps that
         * touched down leave the variables) */
        const int F0 = w->saved_n_free;
        int f;
        for (q = 0; q < w->saved_nf; q++) {
            w->free_map[q] = -1;
            for (f = 0; q < 2 * F0 && f < w->n_free; f++)
                if (w->free_land[f] == w->saved_land[q % F0])
                    w->free_map[q] = (q / F0) * w->n_free + f;
        }
        ismpc_qps_set_active_set(w->qps, w->rows, w->sides, count);
        if (w->tick >= w->saved_tick && w->tick - w->saved_tick <= w->C)
            ismpc_qps_set_shift(w->qps, (int)(w->tick - w->saved_tick), w->carry_row, w->n_saved,
                                w->free_map, w->saved_nf);
    } else
        ismpc_qp_set_active_set(w->qp, w->rows, w->sides, count);
}

static void save_working_set(ismpc_mpc_t *w)
{
    int q, count = w->structured ? ismpc_qps_active_set(w->qps, w->rows, w->sides, w->max_m)
                                 : ismpc_qp_active_set(w->qp, w->rows, w->sides, w->max_m);
    w->n_saved = 0;
    w->saved_tick = w->tick;
    w->saved_n_free = w->n_free;
    w->saved_nf = w->sprob.dims.nf;
    for (q = 0; q < w->n_free; q++)
        w->saved_land[q] = w->free_land[q];
    for (q = 0; q < count; q++) {
        active_entry_t *e = &w->saved[w->n_saved++];
        const int row = w->rows[q];
        e->side = w->sides[q];
        e->axis = row % 2;
        if (row < 2 * w->C) {
            e->kind = 0;
            e->key = w->tick + row / 2 + 1;
        } else {
            e->kind = 1;
            e->key = w->free_land[(row - 2 * w->C) / 2];
        }
    }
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

static ismpc_status run_solver(ismpc_mpc_t *w, ismpc_mpc_result_t *res)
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

/* ---- feasibility of the stability constraint, decided before solving ----------------------- */

/*
 * The QP is feasible iff its stability right-hand side beq lies in K = {Aeq x : x meets the ZMP
 * (6) and kinematic (7) rows}. In the ZMP positions that set is a zonotope, computed in O(C + F^2)
 * per tick, so that an infeasible QP is known before the dual method spends its iterations on it:
 * - ZMP rows at sample i: u_i = A_i E_i + S_i p in the box [lb_i, ub_i] (its region's frame), with
 *   E_i = sum_{l<i} zdot_l (per axis), A_i the 2 x 2 ramp coefficients (delta R_i'), S_i p the
 *   free footsteps' part. The E_i are free otherwise: any u_i in its box, any footsteps.
 * - Stability rows (18)/(25): sum_l a_l zdot_l + T p = sum_i g_i E_i + T p, g_i = a_{i-1} - a_i
 *   (g_C = a_{C-1}), so beq = sum_i g_i A_i^{-1} (u_i - S_i p) + T p.
 * - Kinematic rows (7): v_f = K_f (p_f - p_{f-1}) in its box (p_{f-1} fixed for the first free
 *   footstep, in the bounds), so p_f = sum_{g<=f} K_g^{-1} v_g.
 * Hence beq = sum_i G_i u_i + sum_g N_g v_g with G_i = g_i A_i^{-1}, N_g = (sum_{f>=g} M_f) K_g^{-1}
 * and M = T - sum_i G_i S_i: the image of a product of boxes under a linear map, the zonotope
 * centre + sum_j [-1, 1] w_j with two generators per box (a box's half-widths along its axes).
 * Its boundary is the polygon of the generators sorted by angle; parallel generators of
 * consecutive samples (one region) are merged first, so the sort sees a few per region.
 */
#define ZONO_TOL 1e-9 /* relative: closer to the boundary than this is not decided */

static void zono_add(ismpc_mpc_t *w, double x, double y)
{
    double *g;
    int k;
    if (x == 0.0 && y == 0.0)
        return;
    if (y < 0.0 || (y == 0.0 && x < 0.0)) { /* [-1, 1] w = [-1, 1] (-w): angles in [0, pi) */
        x = -x;
        y = -y;
    }
    for (k = w->zono_n - 1; k >= 0 && k >= w->zono_n - 2; k--) {
        /* parallel (to rounding) to one of the last two (a sample adds two): one generator */
        g = w->zono + 3 * k;
        if (fabs(x * g[1] - y * g[0]) <= 1e-14 * (fabs(x) + fabs(y)) * (fabs(g[0]) + fabs(g[1]))
            && x * g[0] + y * g[1] > 0.0) {
            g[0] += x;
            g[1] += y;
            return;
        }
    }
    g = w->zono + 3 * w->zono_n++;
    g[0] = x;
    g[1] = y;
    g[2] = atan2(y, x);
}

/* 2 x 2 inverse; @return 0 if singular. */
static int inv2(const double a[4], double out[4])
{
    const double det = a[0] * a[3] - a[1] * a[2];
    if (!(fabs(det) > 0.0) || !isfinite(det))
        return 0;
    out[0] = a[3] / det;
    out[1] = -a[1] / det;
    out[2] = -a[2] / det;
    out[3] = a[0] / det;
    return 1;
}

static void zono_swap(double *g, int i, int j)
{
    int k;
    for (k = 0; k < 3; k++) {
        const double t = g[3 * i + k];
        g[3 * i + k] = g[3 * j + k];
        g[3 * j + k] = t;
    }
}

/* Heap sort of the generators by angle: O(n log n) in place (a rotating double-support region
 * gives every sample its own angle; qsort may allocate). */
static void zono_sort(double *g, int n)
{
    int end, root, child, i;
    for (i = n / 2 - 1; i >= 0; i--) {
        for (root = i; (child = 2 * root + 1) < n; root = child) {
            if (child + 1 < n && g[3 * (child + 1) + 2] > g[3 * child + 2])
                child++;
            if (g[3 * root + 2] >= g[3 * child + 2])
                break;
            zono_swap(g, root, child);
        }
    }
    for (end = n - 1; end > 0; end--) {
        zono_swap(g, 0, end);
        for (root = 0; (child = 2 * root + 1) < end; root = child) {
            if (child + 1 < end && g[3 * (child + 1) + 2] > g[3 * child + 2])
                child++;
            if (g[3 * root + 2] >= g[3 * child + 2])
                break;
            zono_swap(g, root, child);
        }
    }
}

/* Build the zonotope of the last build (IS-MPC, structured rows, before any softening). */
static void feasible_set(ismpc_mpc_t *w)
{
    const int C = w->C, F = w->n_free, nf = 2 * F;
    const ismpc_qps_row_t *eq = w->rows_eq;
    const double *a = w->profile + C; /* profile 1: the stability coefficients a_l */
    double *M = w->zono_fm;           /* [2 x nf], row-major: row 0 the x-row, row 1 the y-row */
    double ceq[4], cx = 0.0, cy = 0.0, scale = 0.0;
    int i, e, f, r;
    w->zono_ok = 0;
    w->zono_n = 0;
    if (w->p.controller != ISMPC_CONTROLLER_ISMPC || w->prob.dims.meq != 2 || C < 1
        || eq[0].len != C || eq[1].len != C || eq[0].profile != 1 || eq[1].profile != 1)
        return;
    ceq[0] = eq[0].c[0];
    ceq[1] = eq[0].c[1];
    ceq[2] = eq[1].c[0];
    ceq[3] = eq[1].c[1];
    for (e = 0; e < 2 * nf; e++)
        M[e] = 0.0;
    for (r = 0; r < 2; r++)
        for (e = eq[r].sp_begin; e < eq[r].sp_begin + eq[r].sp_count; e++)
            M[r * nf + w->sp_idx[e]] += w->sp_val[e];
    /* samples: G_i = g_i Ceq A_i^{-1}; centre += G_i mid_i; generators G_i e_k half_k; M -= G_i S_i */
    for (i = 1; i <= C; i++) {
        const ismpc_qps_row_t *rx = &w->rows_in[2 * (i - 1)], *ry = rx + 1;
        const double g = i < C ? a[i - 1] - a[i] : a[C - 1];
        const double A[4] = {rx->c[0], rx->c[1], ry->c[0], ry->c[1]};
        const double lbx = w->lb[2 * (i - 1)], ubx = w->ub[2 * (i - 1)];
        const double lby = w->lb[2 * (i - 1) + 1], uby = w->ub[2 * (i - 1) + 1];
        double Ai[4], G[4];
        int q;
        if (rx->len != i || ry->len != i || rx->profile != 0 || ry->profile != 0 || !inv2(A, Ai)
            || !isfinite(lbx + ubx + lby + uby))
            return;
        G[0] = g * (ceq[0] * Ai[0] + ceq[1] * Ai[2]);
        G[1] = g * (ceq[0] * Ai[1] + ceq[1] * Ai[3]);
        G[2] = g * (ceq[2] * Ai[0] + ceq[3] * Ai[2]);
        G[3] = g * (ceq[2] * Ai[1] + ceq[3] * Ai[3]);
        cx += G[0] * 0.5 * (lbx + ubx) + G[1] * 0.5 * (lby + uby);
        cy += G[2] * 0.5 * (lbx + ubx) + G[3] * 0.5 * (lby + uby);
        zono_add(w, G[0] * 0.5 * (ubx - lbx), G[2] * 0.5 * (ubx - lbx));
        zono_add(w, G[1] * 0.5 * (uby - lby), G[3] * 0.5 * (uby - lby));
        for (q = 0; q < 2; q++) {
            const ismpc_qps_row_t *row = q == 0 ? rx : ry;
            for (e = row->sp_begin; e < row->sp_begin + row->sp_count; e++) {
                M[w->sp_idx[e]] -= G[q] * w->sp_val[e];
                M[nf + w->sp_idx[e]] -= G[2 + q] * w->sp_val[e];
            }
        }
    }
    /* footsteps, last to first: N_g = (sum_{f>=g} M_f) K_g^{-1} */
    {
        double Ms[4] = {0.0, 0.0, 0.0, 0.0};
        for (f = F - 1; f >= 0; f--) {
            const ismpc_qps_row_t *kx = &w->rows_in[2 * C + 2 * f], *ky = kx + 1;
            const double lbx = w->lb[2 * C + 2 * f], ubx = w->ub[2 * C + 2 * f];
            const double lby = w->lb[2 * C + 2 * f + 1], uby = w->ub[2 * C + 2 * f + 1];
            double K[4] = {0.0, 0.0, 0.0, 0.0}, Ki[4], N[4];
            int q;
            for (q = 0; q < 2; q++) {
                const ismpc_qps_row_t *row = q == 0 ? kx : ky;
                if (row->len != 0)
                    return;
                for (e = row->sp_begin; e < row->sp_begin + row->sp_count; e++) {
                    const int idx = w->sp_idx[e];
                    if (idx == f)
                        K[2 * q] += w->sp_val[e];
                    else if (idx == F + f)
                        K[2 * q + 1] += w->sp_val[e];
                    else if (idx != f - 1 && idx != F + f - 1)
                        return; /* not the layout of (7) */
                }
            }
            if (!inv2(K, Ki) || !isfinite(lbx + ubx + lby + uby))
                return;
            Ms[0] += M[f];
            Ms[1] += M[F + f];
            Ms[2] += M[nf + f];
            Ms[3] += M[nf + F + f];
            N[0] = Ms[0] * Ki[0] + Ms[1] * Ki[2];
            N[1] = Ms[0] * Ki[1] + Ms[1] * Ki[3];
            N[2] = Ms[2] * Ki[0] + Ms[3] * Ki[2];
            N[3] = Ms[2] * Ki[1] + Ms[3] * Ki[3];
            cx += N[0] * 0.5 * (lbx + ubx) + N[1] * 0.5 * (lby + uby);
            cy += N[2] * 0.5 * (lbx + ubx) + N[3] * 0.5 * (lby + uby);
            zono_add(w, N[0] * 0.5 * (ubx - lbx), N[2] * 0.5 * (ubx - lbx));
            zono_add(w, N[1] * 0.5 * (uby - lby), N[3] * 0.5 * (uby - lby));
        }
    }
    zono_sort(w->zono, w->zono_n);
    for (i = 0; i < w->zono_n; i++)
        scale += fabs(w->zono[3 * i]) + fabs(w->zono[3 * i + 1]);
    w->zono_c[0] = cx;
    w->zono_c[1] = cy;
    w->zono_scale = scale + fabs(cx) + fabs(cy);
    w->zono_ok = isfinite(w->zono_scale);
}

/* Signed distance of q (beq minus the centre) from the boundary of the zonotope, > 0 inside: the
 * smallest over the edges of the polygon, walked counterclockwise from -sum w_j. */
static double zono_margin(const ismpc_mpc_t *w, const double beq[2])
{
    const int n = w->zono_n;
    const double *g = w->zono;
    double qx = beq[0] - w->zono_c[0], qy = beq[1] - w->zono_c[1];
    double px = 0.0, py = 0.0, best = INFINITY;
    int j, side;
    if (n == 0)
        return -hypot(qx, qy); /* a point */
    for (j = 0; j < n; j++) {
        px -= g[3 * j];
        py -= g[3 * j + 1];
    }
    for (side = 0; side < 2; side++) {
        const double sgn = side == 0 ? 1.0 : -1.0;
        for (j = 0; j < n; j++) {
            const double ex = 2.0 * sgn * g[3 * j], ey = 2.0 * sgn * g[3 * j + 1];
            const double d = (ex * (qy - py) - ey * (qx - px)) / hypot(ex, ey);
            if (d < best)
                best = d;
            px += ex;
            py += ey;
        }
    }
    if (n == 1) /* a segment: the distance across it is all there is */
        best = -fabs(best);
    return best;
}

/* @return 1 if the hard QP with right-hand side beq is certainly infeasible. */
static int certainly_infeasible(const ismpc_mpc_t *w, const double beq[2])
{
    return w->zono_ok && zono_margin(w, beq) < -ZONO_TOL * (w->zono_scale + fabs(beq[0]) + fabs(beq[1]));
}

/*
 * The pullback of ismpc_mpc_solve(): the hard QP from s is infeasible; solve it again from the
 * last solve's prediction for t_k (its CoM position and velocity, the ZMP of s). By (18),
 * beq = kappa (x_u - x_z) + rho x_z - (footstep terms) is linear in the DCM x_u, so only beq
 * changes, by -kappa d with d = x_u(s) - x_u(prediction) per axis; the warm start is the last
 * tick's working set again. Leaves res->qp infeasible, and beq that of s, when there is no
 * prediction for t_k, when it would leave out more than pullback_max of DCM, or when that QP is
 * not solved either.
 */
static ismpc_status pull_back(ismpc_mpc_t *w, long tick, const ismpc_mpc_state_t *s,
                              ismpc_mpc_result_t *res)
{
    const ismpc_qp_info_t infeasible = res->qp;
    double d[2], gap;
    int axis;
    ismpc_status st;
    if (!w->have_pred || w->pred_tick != tick - 1)
        return ISMPC_OK;
    for (axis = 0; axis < 2; axis++) {
        const double *given = axis == 0 ? s->x : s->y;
        const double *pr = w->pred[axis] + 3; /* the last solve's state at t_k */
        d[axis] = ismpc_lip_dcm(w->lip.eta, given[0], given[1]) - ismpc_lip_dcm(w->lip.eta, pr[0], pr[1]);
    }
    gap = hypot(d[0], d[1]);
    if (!(gap > 1e-12) || !(gap <= w->p.pullback_max))
        return ISMPC_OK; /* s is the prediction, or too far from it (or not finite) */
    w->beq[0] -= w->kappa * d[0];
    w->beq[1] -= w->kappa * d[1];
    if (certainly_infeasible(w, w->beq)) {
        w->beq[0] += w->kappa * d[0];
        w->beq[1] += w->kappa * d[1];
        return ISMPC_OK; /* infeasible from the prediction too: no solve */
    }
    if (w->structured)
        ismpc_qps_restore_factor(w->qps); /* the factor the failed solve started from */
    restore_working_set(w);
    st = run_solver(w, res);
    if ((st == ISMPC_OK || st == ISMPC_ERR_NUMERIC) && res->qp.status == ISMPC_QP_SOLVED) {
        res->pulled_back = 1;
        res->pullback_dcm = gap;
        for (axis = 0; axis < 2; axis++) {
            res->state.x[axis] = w->pred[0][3 + axis];
            res->state.y[axis] = w->pred[1][3 + axis];
        }
        return ISMPC_OK;
    }
    w->beq[0] += w->kappa * d[0];
    w->beq[1] += w->kappa * d[1];
    res->qp = infeasible;
    return st == ISMPC_ERR_NUMERIC ? ISMPC_OK : st;
}

/* Feasibility tolerance of the soft fallback's second carried attempt (relative to the row
 * norm, as feas_tol): the soft problem is feasible, and 1e-10 of a ZMP row is 1e-10 m. */
#define SOFT_RETRY_TOL 1e-10

/* This tick has a deadline and the clock has reached it. */
static int past_deadline(const ismpc_mpc_t *w)
{
    return w->armed && w->clock(w->clock_ctx) >= w->deadline_us;
}

/* Hand the deadline to the solver for this tick, when there is a plan to shift on (the last
 * answer was at tick - 1) and the run of shifted ticks is not too long; else no deadline. */
static void arm_deadline(ismpc_mpc_t *w, long tick)
{
    const double dl = (w->armed = w->clock && w->deadline_us < INFINITY && w->have_pred
                                  && w->pred_tick == tick - 1 && w->shifted_run < ISMPC_MPC_MAX_SHIFTED)
                          ? w->deadline_us
                          : INFINITY;
    if (w->structured)
        ismpc_qps_set_deadline(w->qps, w->clock, w->clock_ctx, dl);
    else
        ismpc_qp_set_deadline(w->qp, w->clock, w->clock_ctx, dl);
}

/*
 * The answer of a tick whose solve ran out of time: the last answer (at tick - 1) shifted on by
 * one tick. Its ZMP velocities move one sample forward (the last one 0: the ZMP stays where that
 * plan left it at t_{k-1+C}), each footstep variable keeps the position the last answer gave it
 * (a footstep new to the horizon its candidate), and it starts from that answer's own prediction
 * for t_k, from which it is the same trajectory: the MPC's own plan, feasible when it was solved
 * (recursive feasibility, Sec. VII), continued without the measurement for this tick.
 */
static void shift_last_answer(ismpc_mpc_t *w, const ismpc_footplan_t *plan, ismpc_mpc_result_t *res)
{
    const int C = w->C, F = w->n_free, F0 = w->last_n_free;
    int axis, i, f, g;
    for (axis = 0; axis < 2; axis++) {
        for (i = 0; i + 1 < C; i++)
            w->x[axis * C + i] = w->last_x[axis * C + i + 1];
        w->x[axis * C + C - 1] = 0.0;
    }
    for (f = 0; f < F; f++) {
        const ismpc_footstep_t *fs = &plan->step[w->first_free + f];
        double px = fs->x, py = fs->y;
        for (g = 0; g < F0; g++)
            if (w->last_land[g] == w->free_land[f]) {
                px = w->last_x[2 * C + g];
                py = w->last_x[2 * C + F0 + g];
            }
        w->x[2 * C + f] = px;
        w->x[2 * C + F + f] = py;
    }
    memset(w->y_eq, 0, 2 * sizeof(double));
    memset(w->y_in, 0, (size_t)w->max_m * sizeof(double));
    for (i = 0; i < 3; i++) {
        res->state.x[i] = w->pred[0][3 + i];
        res->state.y[i] = w->pred[1][3 + i];
    }
    res->qp.status = ISMPC_QP_SOLVED;
    res->qp.n_active = 0;
    res->deadline = 1;
    res->fallback = 0;
    res->pulled_back = 0;
    res->pullback_dcm = 0.0;
    res->n_variables = 2 * C + 2 * F;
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
    st = build_qp(w, tick, s, plan);
    if (st != ISMPC_OK)
        return st;
    arm_deadline(w, tick);
    {
        const double t0 = w->clock ? w->clock(w->clock_ctx) : 0.0;
        feasible_set(w);
        decided = certainly_infeasible(w, w->beq);
        res->qp_us += w->clock ? w->clock(w->clock_ctx) - t0 : 0.0;
    }
    if (w->structured && w->restore_factor)
        ismpc_qps_restore_factor(w->qps); /* the last tick failed: its start is the last solved */
    restore_working_set(w);
    if (w->structured && (w->p.pullback == ISMPC_PULLBACK_PREDICTION
                          || w->p.fallback == ISMPC_FALLBACK_SOFT || w->deadline_us < INFINITY))
        ismpc_qps_keep_factor(w->qps); /* for the pullback's solve, or the next tick, if this fails */
    if (decided) {
        /* beq outside the feasible set: no solve, the verdict the dual method would reach */
        res->qp.status = ISMPC_QP_INFEASIBLE;
        st = ISMPC_OK;
    } else {
        st = run_solver(w, res);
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
        w->prob.dims.meq > 0 && !past_deadline(w)) {
        st = pull_back(w, tick, s, res);
        if (st != ISMPC_OK)
            return st;
    }
    if (res->qp.status == ISMPC_QP_INFEASIBLE && w->p.fallback == ISMPC_FALLBACK_SOFT &&
        w->prob.dims.meq > 0 && !past_deadline(w)) {
        /* warm start the soft problem from the previous tick's working set too: its inequality
         * rows are the hard problem's, and in a run of fallback ticks (a push, a fall) the set of
         * the last soft solve is close to this one; a cold start costs hundreds of iterations.
         * On the structured path its factor is carried through the time shift as for the hard
         * problem: intact when the hard QP was decided infeasible before solving, else the copy
         * kept before the failed solves (ismpc_qps_keep_factor()). */
        if (w->structured) {
            soften_stability_structured(w);
            if (w->factor_spent)
                ismpc_qps_restore_factor(w->qps);
        } else {
            soften_stability_dense(w);
        }
        restore_working_set(w);
        st = run_solver(w, res);
        if (w->structured && st == ISMPC_OK && res->qp.status == ISMPC_QP_INFEASIBLE
            && !past_deadline(w) && ismpc_qps_restore_factor(w->qps)) {
            /* the soft problem is always feasible: with 300+ carried rows the factor's rounding
             * can leave them off by just over feas_tol (1e-12). Carried again, accepting
             * SOFT_RETRY_TOL; if that fails too, with every row added afresh (qp_us adds up) */
            ismpc_qps_settings_t qs = ismpc_qps_settings_default();
            qs.max_iterations = w->p.qp_max_iterations;
            qs.feas_tol = SOFT_RETRY_TOL;
            ismpc_qps_set_settings(w->qps, &qs);
            restore_working_set(w);
            st = run_solver(w, res);
            qs.feas_tol = ISMPC_QP_DEFAULT_FEAS_TOL;
            ismpc_qps_set_settings(w->qps, &qs);
            if (st == ISMPC_OK && res->qp.status == ISMPC_QP_INFEASIBLE && !past_deadline(w)) {
                restore_working_set(w);
                st = run_solver(w, res);
            }
        }
        res->n_variables = w->prob.dims.n;
        res->fallback = 1;
        if (st != ISMPC_OK && st != ISMPC_ERR_NUMERIC)
            return st;
    }
    if (res->qp.status != ISMPC_QP_SOLVED && w->armed
        && (res->qp.status == ISMPC_QP_TIME_LIMIT || past_deadline(w))) {
        /* out of time (in the hard solve, or after it failed): the last answer shifted on. The
         * next tick goes on from the working set the stopped solve reached, with its factor,
         * when it left one (else from the last solved one, restored): a solve longer than the
         * budget is spread over ticks instead of started again every tick */
        if (w->structured && ismpc_qps_can_carry(w->qps)
            && ismpc_qps_active_set(w->qps, NULL, NULL, 0) > 0) {
            save_working_set(w);
            w->restore_factor = 0;
        } else {
            w->restore_factor = 1;
        }
        shift_last_answer(w, plan, res);
        w->shifted_run++;
        st = ISMPC_OK;
    } else if (res->qp.status != ISMPC_QP_SOLVED) {
        /* keep the working set of the last good solve for the next attempt */
        w->restore_factor = 1;
        return st;
    } else {
        save_working_set(w);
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
        expand_dense(w);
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

ismpc_status ismpc_mpc_stability_margin(const ismpc_mpc_t *w, const double beq[2], double *margin)
{
    if (!w || !beq || !margin)
        return ISMPC_ERR_ARG;
    if (!w->built || !w->zono_ok)
        return ISMPC_ERR_UNSUPPORTED;
    *margin = zono_margin(w, beq);
    return ISMPC_OK;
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
