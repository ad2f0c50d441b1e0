/*
 * Carrying the structured solver's factor through an MPC time shift (declared in ismpc_qps.h:
 * ismpc_qps_set_shift(), ismpc_qps_keep_factor(), ismpc_qps_restore_factor()): between two
 * ticks the working-set rows lose their first ramp samples and the footsteps that touched down,
 * so the factor of the last solve becomes that of the next one after a few rank-one downdates
 * instead of re-adding every row.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "ismpc_qps_internal.h"

/* Largest ramp shift carried (each sample costs two rank-one downdates). */
#define CARRY_MAX_SHIFT 4
/* Smallest 1 - |L^{-1} z|^2 accepted by a downdate: below it S - z z' is too close to singular. */
#define CARRY_MIN_MARGIN 1e-8
/* Largest error of M S M' g = g (g all ones) accepted for a carried factor. */
#define CARRY_MAX_DRIFT 1e-9

/*
 * Downdate: S~ = S - z z'. By Sherman-Morrison S~^{-1} = S^{-1} + u u' / alpha^2 with p = M z,
 * alpha^2 = 1 - |p|^2, u = M' p, i.e. M~' M~ = M' (I + q q') M with q = p / alpha. With K lower
 * triangular, K'K = I + q q' (rotations folding q' into the identity from the last index on:
 * K_ii = rho_i, K_ic = beta_i q_c for c < i), M~ = K M. Row i of K M is rho_i M_i + beta_i
 * sum_{c<i} q_c M_c, one sweep with a running sum: O(k^2), an update of the inverse factor, so no
 * differences of large numbers. @return 0 if S - z z' is not safely positive definite (M is
 * left as it was).
 */
static int downdate(ismpc_qps_t *w, const double *z)
{
    const int k = w->k;
    double *q = w->wv, *beta = w->r, *rho = w->dx, *run = w->tmp, alpha, norm2 = 0.0, gamma = 1.0;
    int i, c;
    ismpc_qps_apply_m(w, z, q);
    for (i = 0; i < k; ++i)
        norm2 += q[i] * q[i];
    if (!(1.0 - norm2 > CARRY_MIN_MARGIN))
        return 0;
    alpha = sqrt(1.0 - norm2);
    for (i = 0; i < k; ++i)
        q[i] /= alpha;
    for (i = k - 1; i >= 0; --i) {
        const double eps = gamma * q[i], h = sqrt(1.0 + eps * eps);
        rho[i] = h;
        beta[i] = eps / h * gamma;
        gamma /= h;
    }
    memset(run, 0, (size_t)k * sizeof(double));
    for (i = 0; i < k; ++i) {
        double *Mi = mrow(w, i);
        const double qi = q[i], ri = rho[i], bi = beta[i];
        for (c = 0; c < i; ++c) {
            const double m = Mi[c];
            Mi[c] = ri * m + bi * run[c];
            run[c] += qi * m;
        }
        run[i] = qi * Mi[i];
        Mi[i] *= ri;
    }
    return 1;
}

/* M S M' g = g for g = (1, ..., 1), to CARRY_MAX_DRIFT: S y from the rows (N y through the prefix
 * sums), O(k^2 + C n_profiles). Leaves Q holding the prefix sums of x again. */
static int carried_factor_holds(ismpc_qps_t *w, const ismpc_qps_problem_t *p)
{
    const int C = p->dims.C, nf = p->dims.nf;
    double worst = 0.0;
    int j;
    for (j = 0; j < w->k; ++j)
        w->wv[j] = 1.0;
    ismpc_qps_apply_mt(w, w->wv, w->r); /* y = M' g */
    memset(w->dx, 0, (2u * (size_t)C + (size_t)nf) * sizeof(double));
    ismpc_qps_add_rows(w, p, w->r, NULL, 0.0, w->dx);
    for (j = 0; j < 2 * C; ++j)
        w->dx[j] /= p->h_ramp;
    for (j = 0; j < nf; ++j)
        w->dx[2 * C + j] /= p->h_free[j];
    ismpc_qps_update_prefix(w, p, w->dx);
    for (j = 0; j < w->k; ++j)
        w->tmp[j] = w->ws_sign[j] * ismpc_qps_row_value(w, p, &p->in[w->ws_row[j]], w->dx);
    /* tmp = S y */
    ismpc_qps_apply_m(w, w->tmp, w->wv);
    for (j = 0; j < w->k; ++j)
        worst = fabs(w->wv[j] - 1.0) > worst ? fabs(w->wv[j] - 1.0) : worst;
    ismpc_qps_update_prefix(w, p, w->x);
    return worst <= CARRY_MAX_DRIFT;
}

/* Does old entry e, moved by the shift, equal row a of the new problem? (See ismpc_qps_carry().) */
static int entry_matches(const ismpc_qps_t *w, const ismpc_qps_problem_t *p, int e,
                         const ismpc_qps_row_t *a, const int *prefix_ok)
{
    const int len0 = w->old_len[e], end = a->sp_begin + a->sp_count;
    int t, q = a->sp_begin;
    if (w->old_sp_n[e] < 0)
        return 0;
    if (len0 == 0) {
        if (a->len != 0)
            return 0;
    } else if (a->len != len0 - w->shift || a->len < 1 || a->profile != w->old_prof[e]
               || a->len > prefix_ok[a->profile] || a->c[0] != w->old_c[2 * e]
               || a->c[1] != w->old_c[2 * e + 1]) {
        return 0;
    }
    for (t = 0; t < w->old_sp_n[e]; ++t) {
        const int v = w->free_map[w->old_sp_idx[CARRY_SP * e + t]];
        if (v < 0)
            continue;
        if (q >= end || p->sp_idx[q] != v || p->sp_val[q] != w->old_sp_val[CARRY_SP * e + t])
            return 0;
        q++;
    }
    return q == end;
}

/* Give up a partly carried working set: k = 0 and in_ws clear, as for a fresh solve. */
static int carry_abandon(ismpc_qps_t *w)
{
    int j;
    for (j = 0; j < w->k; ++j)
        if (w->ws_kind[j] == KIND_IN && w->ws_row[j] >= 0)
            w->in_ws[w->ws_row[j]] = 0;
    w->k = 0;
    w->k_eq = 0;
    return 0;
}

/*
 * The warm start from the last solve's factor, when the caller announced a time shift
 * (ismpc_qps_set_shift()): each carried inequality row is the old one without its first `shift`
 * ramp samples and without the free variables that left, everything else unchanged (checked here
 * exactly, row by row; a row that differs is dropped from the factor and re-added the usual way).
 * With G' the new profile Gram sums, G'[L - s] = G[L] - sum_{l<s} p[l] p[l] for the shifted
 * profiles, so S loses 2 s rank-one terms (one per ramp block and sample), and one more per free
 * variable that left: a few O(k^2) downdates instead of re-adding k rows at O(k^2) each. The old
 * equality rows are dropped from the factor and the new ones appended at the end. Multipliers
 * are zero: warm_start() (ismpc_qps.c) solves for them. @return 1 with the working set in place,
 * 0 (k = 0) when the factor cannot be carried.
 */
int ismpc_qps_carry(ismpc_qps_t *w, const ismpc_qps_problem_t *p, run_state_t *st)
{
    const int C = p->dims.C, np = p->dims.n_profiles, nf = p->dims.nf, shift = w->shift;
    int prefix_ok[ISMPC_QPS_MAX_PROFILES];
    int e, j, a, t, failed = 0, k_old;
    double rs, *z = w->z;
    if (shift < 0 || !w->carry_ok || C != w->old_C || np != w->old_np
        || (C > 0 && p->h_ramp != w->old_h_ramp))
        return 0;
    rs = C > 0 ? 1.0 / sqrt(p->h_ramp) : 0.0;
    for (j = 0; j < nf; ++j)
        w->mark[j] = 0;
    for (e = 0; e < w->old_nf; ++e) {
        const int v = w->free_map[e];
        if (v < 0)
            continue;
        if (v >= nf || w->mark[v] || p->h_free[v] != w->old_h_free[e])
            return 0;
        w->mark[v] = 1;
    }
    for (a = 0; a < np; ++a) {
        int l = 0;
        while (l + shift < C && p->profile[(size_t)a * C + l]
                                    == w->old_profile[(size_t)a * C + l + shift])
            ++l;
        prefix_ok[a] = l;
    }
    /* the last factor, without its equalities */
    w->k = w->carry_k;
    w->k_eq = w->carry_keq;
    for (j = w->k - 1; j >= 0; --j)
        if (w->ws_kind[j] == KIND_EQ)
            ismpc_qps_ws_drop(w, j, 0);
    k_old = w->k; /* entry j is old entry j */
    if (k_old != w->old_k)
        return carry_abandon(w);
    for (e = 0; e < k_old; ++e) {
        const int nr = w->carry_row[e], side = w->ws_sign[e];
        if (nr < 0 || nr >= p->dims.min || w->in_ws[nr] != 0 || w->row_norm[nr] == 0.0
            || !isfinite(side > 0 ? p->ub[nr] : p->lb[nr])
            || !entry_matches(w, p, e, &p->in[nr], prefix_ok)) {
            w->ws_row[e] = -1;
            failed++;
            continue;
        }
        w->ws_row[e] = nr;
        w->in_ws[nr] = side;
    }
    if (4 * failed > k_old + 8) /* dropping them would cost more than re-adding everything */
        return carry_abandon(w);
    for (e = 0; e < k_old; ++e)
        w->carry_row[e] = e; /* from here: the old entry of each factor row */
    for (j = k_old - 1; j >= 0; --j) {
        if (w->ws_row[j] >= 0)
            continue;
        ismpc_qps_ws_drop(w, j, 0);
        memmove(w->carry_row + j, w->carry_row + j + 1, (size_t)(w->k - j) * sizeof(int));
        if (out_of_time(w))
            return carry_abandon(w); /* each drop and downdate is O(k^2): the deadline between */
    }
    /* the ramp samples that left: one downdate per block and sample */
    for (t = 0; t < shift && C > 0; ++t) {
        int b;
        for (b = 0; b < 2; ++b) {
            int any = 0;
            for (j = 0; j < w->k; ++j) {
                const int eo = w->carry_row[j];
                z[j] = w->old_len[eo] > 0 ? w->ws_sign[j] * w->old_c[2 * eo + b] * rs
                                                * w->old_profile[(size_t)w->old_prof[eo] * C + t]
                                          : 0.0;
                any |= z[j] != 0.0;
            }
            if ((any && !downdate(w, z)) || out_of_time(w))
                return carry_abandon(w);
        }
    }
    /* the free variables that left */
    for (e = 0; e < w->old_nf; ++e) {
        int any = 0;
        if (w->free_map[e] >= 0)
            continue;
        for (j = 0; j < w->k; ++j) {
            const int eo = w->carry_row[j];
            double sum = 0.0;
            for (t = 0; t < w->old_sp_n[eo]; ++t)
                if (w->old_sp_idx[CARRY_SP * eo + t] == e)
                    sum += w->old_sp_val[CARRY_SP * eo + t];
            z[j] = w->ws_sign[j] * sum / sqrt(w->old_h_free[e]);
            any |= z[j] != 0.0;
        }
        if ((any && !downdate(w, z)) || out_of_time(w))
            return carry_abandon(w);
    }
    /* rounding accumulates over the ticks a row is carried: M S M' = I, checked on one probe */
    if (!carried_factor_holds(w, p))
        return carry_abandon(w);
    for (j = 0; j < w->k; ++j)
        w->mu[j] = 0.0;
    /* the new equalities, at the end (run() adds them with dual steps when nothing is carried) */
    for (j = 0; j < p->dims.meq; ++j) {
        const double r = ismpc_qps_row_value(w, p, &p->eq[j], w->x) - p->beq[j];
        if (!ismpc_qps_append_equality(w, p, j, r >= 0.0 ? 1 : -1))
            return carry_abandon(w);
        st->iterations++;
    }
    return 1;
}

/* Keep what ismpc_qps_carry() needs of a solved problem: the factor stays in M. */
void ismpc_qps_keep_for_carry(ismpc_qps_t *w, const ismpc_qps_problem_t *p, const run_state_t *st)
{
    const int C = p->dims.C, np = p->dims.n_profiles, nf = p->dims.nf;
    int j, e = 0;
    /* a solve stopped at the deadline between working-set changes leaves the factor of the set
     * it reached: the next tick can carry it and go on from there */
    w->carry_ok = (st->status == ISMPC_QP_SOLVED || st->status == ISMPC_QP_TIME_LIMIT)
                  && !st->pend.active;
    if (!w->carry_ok)
        return; /* the rows' data stay those of the last solved problem (ismpc_qps_restore_factor()) */
    if (st->status == ISMPC_QP_SOLVED)
        w->have_kept = 0; /* a kept copy belongs to an older solve */
    w->carry_k = w->k;
    w->carry_keq = w->k_eq;
    for (j = 0; j < w->k; ++j) {
        const ismpc_qps_row_t *a;
        int t;
        if (w->ws_kind[j] != KIND_IN)
            continue;
        a = &p->in[w->ws_row[j]];
        w->old_len[e] = a->len;
        w->old_prof[e] = a->len > 0 ? a->profile : 0;
        w->old_c[2 * e] = a->c[0];
        w->old_c[2 * e + 1] = a->c[1];
        w->old_sp_n[e] = a->sp_count <= CARRY_SP ? a->sp_count : -1;
        for (t = 0; t < a->sp_count && t < CARRY_SP; ++t) {
            w->old_sp_idx[CARRY_SP * e + t] = p->sp_idx[a->sp_begin + t];
            w->old_sp_val[CARRY_SP * e + t] = p->sp_val[a->sp_begin + t];
        }
        e++;
    }
    w->old_k = e;
    w->old_C = C;
    w->old_np = np;
    w->old_nf = nf;
    w->old_h_ramp = p->h_ramp;
    if (C > 0 && np > 0)
        memcpy(w->old_profile, p->profile, (size_t)np * (size_t)C * sizeof(double));
    if (nf > 0)
        memcpy(w->old_h_free, p->h_free, (size_t)nf * sizeof(double));
}

ismpc_status ismpc_qps_set_shift(ismpc_qps_t *qp, int ramp_shift, const int *new_row, int count,
                                 const int *free_map, int nf_old)
{
    int e;
    if (qp == NULL || ramp_shift < 0 || count < 0 || nf_old < 0 || (count > 0 && new_row == NULL)
        || (nf_old > 0 && free_map == NULL))
        return ISMPC_ERR_ARG;
    if (count > qp->k_max || nf_old > qp->max_dims.nf)
        return ISMPC_ERR_DIMS;
    qp->shift = -1;
    /* only the working set of the last solve, with its free variables, can be carried */
    if (!qp->carry_ok || count != qp->old_k || nf_old != qp->old_nf || ramp_shift > CARRY_MAX_SHIFT)
        return ISMPC_OK;
    for (e = 0; e < count; ++e)
        qp->carry_row[e] = new_row[e];
    for (e = 0; e < nf_old; ++e)
        qp->free_map[e] = free_map[e];
    qp->shift = ramp_shift;
    return ISMPC_OK;
}

void ismpc_qps_keep_factor(ismpc_qps_t *qp)
{
    size_t k;
    if (qp == NULL)
        return;
    qp->have_kept = qp->carry_ok;
    if (!qp->carry_ok)
        return;
    k = (size_t)qp->carry_k;
    memcpy(qp->kept_M, qp->M, k * (k + 1u) / 2u * sizeof(double));
    memcpy(qp->kept_kind, qp->ws_kind, k * sizeof(int));
    memcpy(qp->kept_row, qp->ws_row, k * sizeof(int));
    memcpy(qp->kept_sign, qp->ws_sign, k * sizeof(int));
    qp->kept_k = qp->carry_k;
    qp->kept_keq = qp->carry_keq;
}

int ismpc_qps_can_carry(const ismpc_qps_t *qp)
{
    return qp != NULL && qp->carry_ok;
}

int ismpc_qps_restore_factor(ismpc_qps_t *qp)
{
    size_t k;
    if (qp == NULL || !qp->have_kept)
        return 0;
    k = (size_t)qp->kept_k;
    memcpy(qp->M, qp->kept_M, k * (k + 1u) / 2u * sizeof(double));
    memcpy(qp->ws_kind, qp->kept_kind, k * sizeof(int));
    memcpy(qp->ws_row, qp->kept_row, k * sizeof(int));
    memcpy(qp->ws_sign, qp->kept_sign, k * sizeof(int));
    qp->carry_k = qp->kept_k;
    qp->carry_keq = qp->kept_keq;
    qp->carry_ok = 1; /* the rows' data (old_*) are still those of that solve */
    return 1;
}
