#include "ismpc_mpc.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "ismpc_internal.h"

#include "ismpc_lip.h"

/* A remembered working-set entry, keyed so that it survives the time shift to the next tick. */
typedef struct {
    long key;  /* ZMP row: absolute tick of the sample; kinematic row: footstep index */
    int kind;  /* 0 ZMP, 1 kinematic */
    int axis;  /* 0 / 1: the row's local axis */
    int side;  /* -1 lower, +1 upper */
} active_entry_t;

struct ismpc_mpc {
    ismpc_params_t p;
    ismpc_lip_t lip;
    int C, P, max_free, max_n, max_m;
    int beta_finite;

    /* QP storage, sized for max_n variables and max_m inequality rows */
    double *H, *f, *Aeq, *beq, *A, *lb, *ub, *x, *y_eq, *y_in;
    ismpc_qp_problem_t prob;
    ismpc_qp_t *qp;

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
    double *free_state;  /* [3] */

    /* prediction of the last solve */
    double *pred[2];     /* [(C+1)*3] each */
    int have_pred;

    /* working set across ticks */
    active_entry_t *saved;
    int n_saved;
    int *rows, *sides;   /* [max_m] scratch */
    int built;
    int first_free, n_free;
    long tick;
    ismpc_clock_us_fn clock;
    void *clock_ctx;
};

/* ---- memory layout ------------------------------------------------------------------------ */

typedef struct {
    char *base;
    size_t used, cap;
} arena_t;

static void *arena_take(arena_t *a, size_t bytes)
{
    size_t off = (a->used + 15u) & ~(size_t)15u;
    void *p;
    if (off + bytes > a->cap || off + bytes < off)
        return NULL;
    p = a->base ? a->base + off : NULL;
    a->used = off + bytes;
    return p ? p : (void *)(uintptr_t)1; /* non-NULL marker while sizing */
}

typedef struct {
    int C, P, max_free, max_n, max_m;
} sizes_t;

static sizes_t sizes_of(const ismpc_params_t *p)
{
    sizes_t s;
    s.C = ismpc_params_control_ticks(p);
    s.P = ismpc_params_preview_ticks(p);
    s.max_free = isinf(p->beta) ? 0 : p->max_footsteps;
    s.max_n = 2 * s.C + 2 * s.max_free;
    s.max_m = 2 * s.C + 2 * s.max_free;
    return s;
}

/* Lay out (or, with base NULL, just measure) the workspace. Returns bytes used or 0. */
static size_t layout(const ismpc_params_t *p, void *mem, size_t cap, ismpc_mpc_t **out)
{
    const sizes_t s = sizes_of(p);
    const size_t n = (size_t)s.max_n, m = (size_t)s.max_m, C = (size_t)s.C;
    arena_t a;
    ismpc_mpc_t *w;
    ismpc_qp_dims_t qd;
    size_t qp_bytes;
    void *qp_mem;
    char *base = (char *)mem;
    size_t align_pad = base ? (size_t)((16u - ((uintptr_t)base & 15u)) & 15u) : 15u;

    a.base = base ? base + align_pad : NULL;
    a.used = 0;
    a.cap = cap > align_pad ? cap - align_pad : 0;
    if (!base)
        a.cap = (size_t)-1 / 2;
    w = (ismpc_mpc_t *)arena_take(&a, sizeof *w);
#define TAKE(field, count)                                                                        \
    do {                                                                                          \
        void *t_ = arena_take(&a, (count) * sizeof(double));                                      \
        if (!t_)                                                                                  \
            return 0;                                                                             \
        if (base)                                                                                 \
            w->field = (double *)t_;                                                              \
    } while (0)
    if (!w)
        return 0;
    TAKE(H, n * n);
    TAKE(f, n);
    TAKE(Aeq, 2 * n);
    TAKE(beq, 2);
    TAKE(A, m * n);
    TAKE(lb, m);
    TAKE(ub, m);
    TAKE(x, n);
    TAKE(y_eq, 2);
    TAKE(y_in, m);
    TAKE(stab_a, C);
    TAKE(tail_w, (size_t)s.P + 1);
    TAKE(jerk_MtM, C * C);
    TAKE(jerk_M, C * C);
    TAKE(jerk_free, C);
    TAKE(free_state, 3);
    TAKE(pred[0], 3 * (C + 1));
    TAKE(pred[1], 3 * (C + 1));
#undef TAKE
    {
        void *t1 = arena_take(&a, m * sizeof(active_entry_t));
        void *t2 = arena_take(&a, m * sizeof(int));
        void *t3 = arena_take(&a, m * sizeof(int));
        if (!t1 || !t2 || !t3)
            return 0;
        if (base) {
            w->saved = (active_entry_t *)t1;
            w->rows = (int *)t2;
            w->sides = (int *)t3;
        }
    }
    qd.n = s.max_n;
    qd.meq = 2;
    qd.min = s.max_m;
    qp_bytes = ismpc_qp_work_size(&qd);
    if (qp_bytes == 0)
        return 0;
    qp_mem = arena_take(&a, qp_bytes);
    if (!qp_mem)
        return 0;
    if (base) {
        ismpc_qp_settings_t qs = ismpc_qp_settings_default();
        qs.max_iterations = p->qp_max_iterations;
        if (ismpc_qp_init(&w->qp, qp_mem, qp_bytes, &qd, &qs) != ISMPC_OK)
            return 0;
        *out = w;
    }
    return a.used + align_pad;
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
    w->beta_finite = !isinf(p->beta);
    st = ismpc_lip_init(&w->lip, ismpc_params_eta(p), p->delta);
    if (st != ISMPC_OK)
        return st;
    build_stability_model(w);
    if (p->controller == ISMPC_CONTROLLER_STANDARD)
        build_jerk_model(w);
    w->n_saved = 0;
    w->have_pred = 0;
    w->built = 0;
    w->clock = NULL;
    w->clock_ctx = NULL;
    *mpc = w;
    return ISMPC_OK;
}

/* ---- QP build ----------------------------------------------------------------------------- */

/* Add weight wt of footstep j's coordinate `axis` to a row: into the row's variable if j is free,
 * otherwise into *fixed as a constant. */
static void add_step_term(const ismpc_mpc_t *w, const ismpc_footplan_t *plan, double *row, int j,
                          int axis, double wt, double *fixed)
{
    const int f = j - w->first_free;
    if (wt == 0.0)
        return;
    if (w->n_free > 0 && f >= 0 && f < w->n_free) {
        row[2 * w->C + axis * w->n_free + f] += wt;
    } else {
        *fixed += wt * (axis == 0 ? plan->step[j].x : plan->step[j].y);
    }
}

static int is_free(const ismpc_mpc_t *w, int j)
{
    return w->n_free > 0 && j >= w->first_free && j < w->first_free + w->n_free;
}

static ismpc_status build_qp(ismpc_mpc_t *w, long tick, const ismpc_mpc_state_t *s,
                             const ismpc_footplan_t *plan)
{
    const int C = w->C, P = w->P;
    const double delta = w->p.delta;
    int n, m, i, l, j, fidx, axis;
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
    n = 2 * C + 2 * w->n_free;
    m = 2 * C + 2 * w->n_free;
    memset(w->H, 0, (size_t)n * (size_t)n * sizeof(double));
    memset(w->f, 0, (size_t)n * sizeof(double));
    memset(w->A, 0, (size_t)m * (size_t)n * sizeof(double));
    memset(w->Aeq, 0, 2 * (size_t)n * sizeof(double));

    /* cost */
    if (w->p.controller == ISMPC_CONTROLLER_STANDARD) {
        /* CoM jerk norms (Sec. VII-A): H = 2 M'M per axis, f = 2 M' j0 */
        for (axis = 0; axis < 2; axis++) {
            const double *st = axis == 0 ? s->x : s->y;
            const double eta2 = w->lip.eta * w->lip.eta;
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
    } else {
        for (i = 0; i < 2 * C; i++)
            w->H[(size_t)i * n + i] = 2.0; /* ||Xdot_z||^2 + ||Ydot_z||^2 */
    }
    for (fidx = 0; fidx < w->n_free; fidx++) {
        const ismpc_footstep_t *fs = &plan->step[w->first_free + fidx];
        const int vx = 2 * C + fidx, vy = 2 * C + w->n_free + fidx;
        w->H[(size_t)vx * n + vx] = 2.0 * w->p.beta;
        w->H[(size_t)vy * n + vy] = 2.0 * w->p.beta;
        w->f[vx] = -2.0 * w->p.beta * fs->x;
        w->f[vy] = -2.0 * w->p.beta * fs->y;
    }

    /* ZMP constraints (6), samples i = 1..C, in the region's own frame */
    for (i = 1; i <= C; i++) {
        ismpc_region_t r;
        double c, sn, fixed_x = 0.0, fixed_y = 0.0;
        double *rx = w->A + (size_t)(2 * (i - 1)) * n, *ry = rx + n;
        double off_x, off_y;
        ismpc_timeline_region(plan, tick + i, &r);
        c = cos(r.theta);
        sn = sin(r.theta);
        /* z(i) = z0 + delta * sum_{l<i} zdot_l */
        for (l = 0; l < i; l++) {
            rx[l] = delta * c;
            rx[C + l] = delta * sn;
            ry[l] = -delta * sn;
            ry[C + l] = delta * c;
        }
        /* centre = w0 p_j0 + w1 p_j1 ; free parts enter with minus sign */
        {
            const int js[2] = {r.j0, r.j1};
            const double ws[2] = {r.w0, r.w1};
            int q;
            for (q = 0; q < 2; q++) {
                const int jj = js[q];
                if (ws[q] == 0.0)
                    continue;
                if (is_free(w, jj)) {
                    const int f = jj - w->first_free;
                    const int vx = 2 * C + f, vy = 2 * C + w->n_free + f;
                    rx[vx] -= c * ws[q];
                    rx[vy] -= sn * ws[q];
                    ry[vx] += sn * ws[q];
                    ry[vy] -= c * ws[q];
                } else {
                    fixed_x += ws[q] * plan->step[jj].x;
                    fixed_y += ws[q] * plan->step[jj].y;
                }
            }
        }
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
        double *rx = w->A + (size_t)(2 * C + 2 * fidx) * n, *ry = rx + n;
        const int vx = 2 * C + fidx, vy = 2 * C + w->n_free + fidx;
        double off_x = 0.0, off_y = 0.0;
        rx[vx] += c;
        rx[vy] += sn;
        ry[vx] -= sn;
        ry[vy] += c;
        if (is_free(w, jp)) {
            const int px = vx - 1, py = vy - 1;
            rx[px] -= c;
            rx[py] -= sn;
            ry[px] += sn;
            ry[py] -= c;
        } else {
            off_x = -(c * prev->x + sn * prev->y);
            off_y = -(-sn * prev->x + c * prev->y);
        }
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
            double *row = w->Aeq + (size_t)axis * n;
            double fixed = 0.0;
            int t;
            for (i = 0; i < C; i++)
                row[axis * C + i] = w->stab_a[i];
            for (t = C; t <= P; t++) {
                ismpc_region_t r;
                if (w->tail_w[t] == 0.0)
                    continue;
                ismpc_timeline_region(plan, tick + t, &r);
                if (is_free(w, r.j0) || is_free(w, r.j1))
                    w->tail_has_free = 1;
                add_step_term(w, plan, row, r.j0, axis, w->tail_w[t] * r.w0, &fixed);
                add_step_term(w, plan, row, r.j1, axis, w->tail_w[t] * r.w1, &fixed);
            }
            w->tail_const[axis] = fixed;
            w->beq[axis] = w->kappa * (xu - z0[axis]) + w->rho * z0[axis] - fixed;
        }
    }

    w->prob.dims.n = n;
    w->prob.dims.meq = w->p.controller == ISMPC_CONTROLLER_ISMPC ? 2 : 0;
    w->prob.dims.min = m;
    w->prob.H = w->H;
    w->prob.f = w->f;
    w->prob.Aeq = w->Aeq;
    w->prob.beq = w->beq;
    w->prob.A = w->A;
    w->prob.lb = w->lb;
    w->prob.ub = w->ub;
    w->tick = tick;
    w->built = 1;
    return ISMPC_OK;
}

/* Fallback: the stability rows as the penalty W |Aeq x - beq|^2 (H += 2W a a', f -= 2W b a). */
static void soften_stability(ismpc_mpc_t *w)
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
            const long f = e->key - w->first_free;
            if (f >= 0 && f < w->n_free)
                row = 2 * w->C + 2 * (int)f + e->axis;
        }
        if (row >= 0) {
            w->rows[count] = row;
            w->sides[count] = e->side;
            count++;
        }
    }
    ismpc_qp_set_active_set(w->qp, w->rows, w->sides, count);
}

static void save_working_set(ismpc_mpc_t *w)
{
    int q, count = ismpc_qp_active_set(w->qp, w->rows, w->sides, w->max_m);
    w->n_saved = 0;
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
            e->key = w->first_free + (row - 2 * w->C) / 2;
        }
    }
}

static void predict(ismpc_mpc_t *w, const ismpc_mpc_state_t *s)
{
    int axis, i;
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

ismpc_status ismpc_mpc_solve(ismpc_mpc_t *w, long tick, const ismpc_mpc_state_t *s,
                             const ismpc_footplan_t *plan, ismpc_mpc_result_t *res)
{
    ismpc_status st;
    int i;
    if (!w || !s || !plan || !res || plan->count < 2)
        return ISMPC_ERR_ARG;
    for (i = 0; i < 3; i++)
        if (!isfinite(s->x[i]) || !isfinite(s->y[i]))
            return ISMPC_ERR_NUMERIC;
    memset(res, 0, sizeof *res);
    st = build_qp(w, tick, s, plan);
    if (st != ISMPC_OK)
        return st;
    restore_working_set(w);
    {
        const double t0 = w->clock ? w->clock(w->clock_ctx) : 0.0;
        st = ismpc_qp_solve(w->qp, &w->prob, w->x, w->y_eq, w->y_in, &res->qp);
        res->qp_us = w->clock ? w->clock(w->clock_ctx) - t0 : 0.0;
    }
    res->first_free = w->first_free;
    res->n_free = w->n_free;
    res->n_variables = w->prob.dims.n;
    res->n_inequalities = w->prob.dims.min;
    if (st != ISMPC_OK && st != ISMPC_ERR_NUMERIC)
        return st;
    res->hard_status = res->qp.status;
    if (res->qp.status == ISMPC_QP_INFEASIBLE && w->p.fallback == ISMPC_FALLBACK_SOFT &&
        w->prob.dims.meq > 0) {
        const double t0 = w->clock ? w->clock(w->clock_ctx) : 0.0;
        soften_stability(w);
        ismpc_qp_reset(w->qp);
        st = ismpc_qp_solve(w->qp, &w->prob, w->x, w->y_eq, w->y_in, &res->qp);
        res->qp_us += w->clock ? w->clock(w->clock_ctx) - t0 : 0.0;
        res->fallback = 1;
        if (st != ISMPC_OK && st != ISMPC_ERR_NUMERIC)
            return st;
    }
    if (res->qp.status != ISMPC_QP_SOLVED) {
        /* keep the working set of the last good solve for the next attempt */
        return st;
    }
    save_working_set(w);
    res->zmp_velocity[0] = w->x[0];
    res->zmp_velocity[1] = w->x[w->C];
    for (i = 0; i < w->n_free; i++) {
        res->step_x[i] = w->x[2 * w->C + i];
        res->step_y[i] = w->x[2 * w->C + w->n_free + i];
    }
    predict(w, s);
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
    ismpc_lip_evolve(w->lip.eta, s->x, res->zmp_velocity[0], accel ? accel[0] : 0.0, w->p.delta,
                     out.x, &ax);
    ismpc_lip_evolve(w->lip.eta, s->y, res->zmp_velocity[1], accel ? accel[1] : 0.0, w->p.delta,
                     out.y, &ay);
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
    return w && w->built ? &w->prob : NULL;
}

void ismpc_mpc_reset(ismpc_mpc_t *w)
{
    if (!w)
        return;
    w->n_saved = 0;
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
