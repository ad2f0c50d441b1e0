/*
 * What a tick answers when the hard QP fails (ismpc_mpc.h, "Fallback"): the pullback to the last
 * prediction, the soft fallback (the stability rows moved into the cost), and at the deadline the
 * last answer shifted on by one tick.
 */
#include <math.h>
#include <string.h>

#include "ismpc_mpc_internal.h"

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
    ismpc_mpc_set_problem_views(w, 2);
    *w->dense_stale = 1;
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
ismpc_status ismpc_mpc_pull_back(ismpc_mpc_t *w, long tick, const ismpc_mpc_state_t *s,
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
    if (ismpc_mpc_certainly_infeasible(w, w->beq)) {
        w->beq[0] += w->kappa * d[0];
        w->beq[1] += w->kappa * d[1];
        return ISMPC_OK; /* infeasible from the prediction too: no solve */
    }
    if (w->structured)
        ismpc_qps_restore_factor(w->qps); /* the factor the failed solve started from */
    ismpc_mpc_restore_working_set(w);
    st = ismpc_mpc_run_solver(w, res);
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

/* The soft fallback of ismpc_mpc_solve() (fallback = soft, the hard QP infeasible): the
 * stability rows moved into the cost, solved again. @return the solver's status. */
ismpc_status ismpc_mpc_soft_fallback(ismpc_mpc_t *w, ismpc_mpc_result_t *res)
{
    ismpc_status st;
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
    ismpc_mpc_restore_working_set(w);
    st = ismpc_mpc_run_solver(w, res);
    if (w->structured && st == ISMPC_OK && res->qp.status == ISMPC_QP_INFEASIBLE
        && !ismpc_mpc_past_deadline(w) && ismpc_qps_restore_factor(w->qps)) {
        /* the soft problem is always feasible: with 300+ carried rows the factor's rounding
         * can leave them off by just over feas_tol (1e-12). Carried again, accepting
         * SOFT_RETRY_TOL; if that fails too, with every row added afresh (qp_us adds up) */
        ismpc_qps_settings_t qs = ismpc_qps_settings_default();
        qs.max_iterations = w->p.qp_max_iterations;
        qs.feas_tol = SOFT_RETRY_TOL;
        ismpc_qps_set_settings(w->qps, &qs);
        ismpc_mpc_restore_working_set(w);
        st = ismpc_mpc_run_solver(w, res);
        qs.feas_tol = ISMPC_QP_DEFAULT_FEAS_TOL;
        ismpc_qps_set_settings(w->qps, &qs);
        if (st == ISMPC_OK && res->qp.status == ISMPC_QP_INFEASIBLE
            && !ismpc_mpc_past_deadline(w)) {
            ismpc_mpc_restore_working_set(w);
            st = ismpc_mpc_run_solver(w, res);
        }
    }
    res->n_variables = w->prob.dims.n;
    res->fallback = 1;
    return st;
}

/* This tick has a deadline and the clock has reached it. */
int ismpc_mpc_past_deadline(const ismpc_mpc_t *w)
{
    return w->armed && w->clock(w->clock_ctx) >= w->deadline_us;
}

/* Hand the deadline to the solver for this tick, when there is a plan to shift on (the last
 * answer was at tick - 1) and the run of shifted ticks is not too long; else no deadline. */
void ismpc_mpc_arm_deadline(ismpc_mpc_t *w, long tick)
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
void ismpc_mpc_shift_last_answer(ismpc_mpc_t *w, const ismpc_footplan_t *plan,
                                 ismpc_mpc_result_t *res)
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
