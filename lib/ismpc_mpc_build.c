/*
 * The QP of one tick (ismpc_mpc_build_qp()), in the structured form of ismpc_qps.h: ramp blocks =
 * the ZMP velocities of x and y, free variables = [x_f (F), y_f (F)] (plus two slacks in the
 * structured fallback). Profile 0 (all ones) makes a row's ramp part the ZMP displacement delta *
 * sum_{l<i} zdot_l; profile 1 holds the stability coefficients a_i. The dense path expands the
 * same rows. Rows: ZMP (6), kinematic (7), stability (18) / (25) with the tails (20), (22) and
 * the anticipative one (ismpc_mpc.h has the stacking and row layout).
 */
#include <math.h>

#include "ismpc_mpc_internal.h"

/* Stability constraint coefficients for the chosen tail (see the header). */
void ismpc_mpc_build_stability_model(ismpc_mpc_t *w)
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

void ismpc_mpc_set_problem_views(ismpc_mpc_t *w, int meq)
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
void ismpc_mpc_expand_dense(const ismpc_mpc_t *w)
{
    ismpc_qps_expand(&w->sprob, w->H, w->Aeq, w->A);
    *w->dense_stale = 0;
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

ismpc_status ismpc_mpc_build_qp(ismpc_mpc_t *w, long tick, const ismpc_mpc_state_t *s,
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
    ismpc_mpc_set_problem_views(w, w->p.controller == ISMPC_CONTROLLER_ISMPC ? 2 : 0);
    if (w->structured) {
        *w->dense_stale = 1;
    } else {
        ismpc_mpc_expand_dense(w);
        if (w->p.controller == ISMPC_CONTROLLER_STANDARD)
            ismpc_mpc_standard_cost(w, s);
        if (w->p.zmp_center_weight > 0.0)
            zmp_center_cost(w, tick, s, plan);
    }
    w->tick = tick;
    w->built = 1;
    return ISMPC_OK;
}
