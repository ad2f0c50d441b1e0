/*
 * Structured dual active-set QP solver (Goldfarb-Idnani in range-space / Schur-complement form),
 * declared in ismpc_qps.h. Variable stacking: x = [r0 (C), r1 (C), u (nf)], H = D diagonal.
 *
 * Every working-set member k is kept as a one-sided constraint n_k'x <= b_k with n_k = s_k a_k,
 * multiplier mu_k (>= 0 for inequalities, free for equalities), so that
 *     D x + f + N mu = 0,   x = -D^{-1}(f + N mu),   y = s * mu  (header convention),
 *     upper side s = +1, b = ub;  lower side s = -1, b = -lb;  equality b = s * beq.
 * S = N' D^{-1} N = L L' (L lower triangular), kept as the inverse factor M = L^{-1} (rows
 * packed: row i at i(i+1)/2), so that S^{-1} = M'M is two triangular products and dropping the
 * last row of the working set costs O(k). Adding the violated row p with multiplier t moves mu_W
 * by -t r, S r = N' D^{-1} n_p, and reduces its violation at the rate pivot = n_p' D^{-1} n_p -
 * (N' D^{-1} n_p)' r, the squared D^{-1/2} norm of the part n_p - N r of n_p outside the span of N
 * (computed in that form, see residual_pivot()). x is recomputed from the multipliers after every
 * change of the working set (within one addition, after its last dual step).
 *
 * Between solves the factor is carried through an MPC time shift announced by the caller
 * (ismpc_qps_set_shift(); ismpc_qps_shift.c): a few rank-one downdates instead of re-adding every
 * row. The dense form of a problem is in ismpc_qps_expand.c.
 *
 * Structure: with the prefix sums
 *     G_{p,q}[L] = sum_{l<L} profile_p[l] profile_q[l]     (once per solve)
 *     Q_{p,b}[L] = sum_{l<L} profile_p[l] x_b[l]           (after every change of x)
 * a dot product of two rows under D^{-1} costs O(1 + sparse entries) and a row value O(1 + sparse
 * entries); x itself is a sum of truncated profiles, built from suffix sums in O(C n_profiles).
 */
#include "ismpc_qps_internal.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "ismpc_arena.h"

/* ---------------------------------------------------------------------------------------------
 * Sizes, settings, memory
 * ------------------------------------------------------------------------------------------- */

static int dims_valid(const ismpc_qps_dims_t *d)
{
    /* the limits keep every product below far from size_t overflow */
    return d != NULL && d->C >= 0 && d->nf >= 0 && 2 * (long)d->C + d->nf >= 1
           && d->C <= (1 << 16) && d->nf <= (1 << 16) && d->n_profiles >= 0
           && d->n_profiles <= ISMPC_QPS_MAX_PROFILES && d->meq >= 0 && d->meq <= (1 << 24)
           && d->min >= 0 && d->min <= (1 << 24) && d->nnz >= 0 && d->nnz <= (1 << 24);
}

/* A working set never needs more than n independent rows, nor more rows than there are. */
static int capacity(const ismpc_qps_dims_t *d)
{
    const long n = 2L * d->C + d->nf, m = (long)d->meq + d->min;
    return (int)(n < m ? n : m);
}

/*
 * The arrays after the struct, in one list for measuring (w a dummy, the pointers come out NULL)
 * and for carving.
 */
static size_t layout(const ismpc_qps_dims_t *d, ismpc_arena_t *a, ismpc_qps_t *w)
{
    const size_t k = (size_t)capacity(d), n = 2u * (size_t)d->C + (size_t)d->nf;
    const size_t np = (size_t)d->n_profiles, c1 = (size_t)d->C + 1u, m = (size_t)d->min;
    const size_t nf = (size_t)d->nf;
    double **dptr[] = {&w->M, &w->mu, &w->v, &w->wv, &w->r, &w->tmp, &w->row_norm, &w->x, &w->x0,
                       &w->dx, &w->G, &w->Q, &w->acc, &w->scat, &w->old_c, &w->old_sp_val,
                       &w->old_profile, &w->old_h_free, &w->z, &w->kept_M};
    const size_t dlen[] = {k * (k + 1u) / 2u, k, k, k, k, k, m, n, n, n, np * np * c1, np * 2u * c1,
                           np * 2u * c1, nf, 2u * k, CARRY_SP * k, np * (size_t)d->C, nf, k,
                           k * (k + 1u) / 2u};
    int **iptr[] = {&w->ws_kind, &w->ws_row, &w->ws_sign, &w->saved_row, &w->saved_side,
                    &w->in_ws, &w->old_len, &w->old_prof, &w->old_sp_n, &w->old_sp_idx,
                    &w->carry_row, &w->free_map, &w->mark, &w->kept_kind, &w->kept_row,
                    &w->kept_sign};
    const size_t ilen[] = {k, k, k, k, k, m, k, k, k, CARRY_SP * k, k, nf, nf, k, k, k};
    size_t i;
    for (i = 0; i < sizeof dlen / sizeof dlen[0]; ++i)
        *dptr[i] = ismpc_arena_take(a, dlen[i] * sizeof(double));
    for (i = 0; i < sizeof ilen / sizeof ilen[0]; ++i)
        *iptr[i] = ismpc_arena_take(a, ilen[i] * sizeof(int));
    return ismpc_arena_need(a);
}

static int settings_valid(const ismpc_qps_settings_t *s)
{
    return s->max_iterations > 0 && isfinite(s->feas_tol) && s->feas_tol > 0.0
           && isfinite(s->dep_tol) && s->dep_tol > 0.0 && s->dep_tol < 1.0
           && (s->warm_start == 0 || s->warm_start == 1);
}

ismpc_qps_settings_t ismpc_qps_settings_default(void)
{
    ismpc_qps_settings_t s;
    s.max_iterations = ISMPC_QP_DEFAULT_MAX_ITERATIONS;
    s.feas_tol = ISMPC_QP_DEFAULT_FEAS_TOL;
    s.dep_tol = ISMPC_QP_DEFAULT_DEP_TOL;
    s.warm_start = 1;
    return s;
}

size_t ismpc_qps_work_size(const ismpc_qps_dims_t *max_dims)
{
    ismpc_arena_t a;
    ismpc_qps_t dummy;
    if (!dims_valid(max_dims))
        return 0u;
    ismpc_arena_init(&a, NULL, 0);
    ismpc_arena_take(&a, sizeof(struct ismpc_qps));
    return layout(max_dims, &a, &dummy);
}

ismpc_status ismpc_qps_init(ismpc_qps_t **qp, void *mem, size_t mem_size,
                            const ismpc_qps_dims_t *max_dims, const ismpc_qps_settings_t *settings)
{
    ismpc_qps_settings_t s;
    ismpc_arena_t a;
    ismpc_qps_t *w;

    if (qp == NULL || mem == NULL || max_dims == NULL)
        return ISMPC_ERR_ARG;
    *qp = NULL;
    if (!dims_valid(max_dims))
        return ISMPC_ERR_ARG;
    s = settings != NULL ? *settings : ismpc_qps_settings_default();
    if (!settings_valid(&s))
        return ISMPC_ERR_PARAM;
    if (mem_size < ismpc_qps_work_size(max_dims))
        return ISMPC_ERR_MEMORY;
    ismpc_arena_init(&a, mem, mem_size);
    w = ismpc_arena_take(&a, sizeof(struct ismpc_qps));
    if (w == NULL)
        return ISMPC_ERR_MEMORY;
    memset(w, 0, sizeof(*w));
    if (layout(max_dims, &a, w) == 0)
        return ISMPC_ERR_MEMORY;
    w->max_dims = *max_dims;
    w->settings = s;
    w->k_max = capacity(max_dims);
    w->shift = -1;
    memset(w->scat, 0, (size_t)max_dims->nf * sizeof(double));
    *qp = w;
    return ISMPC_OK;
}

ismpc_status ismpc_qps_set_settings(ismpc_qps_t *qp, const ismpc_qps_settings_t *settings)
{
    if (qp == NULL || settings == NULL)
        return ISMPC_ERR_ARG;
    if (!settings_valid(settings))
        return ISMPC_ERR_PARAM;
    qp->settings = *settings;
    return ISMPC_OK;
}

int ismpc_qps_active_set(const ismpc_qps_t *qp, int *rows, int *sides, int cap)
{
    int k;
    if (qp == NULL)
        return 0;
    for (k = 0; k < qp->n_saved && k < cap; ++k) {
        if (rows != NULL)
            rows[k] = qp->saved_row[k];
        if (sides != NULL)
            sides[k] = qp->saved_side[k];
    }
    return qp->n_saved;
}

ismpc_status ismpc_qps_set_active_set(ismpc_qps_t *qp, const int *rows, const int *sides,
                                      int count)
{
    int k;
    if (qp == NULL || count < 0 || (count > 0 && (rows == NULL || sides == NULL)))
        return ISMPC_ERR_ARG;
    if (count > qp->k_max)
        return ISMPC_ERR_DIMS;
    for (k = 0; k < count; ++k)
        if (rows[k] < 0 || (sides[k] != -1 && sides[k] != 1))
            return ISMPC_ERR_ARG;
    for (k = 0; k < count; ++k) {
        qp->saved_row[k] = rows[k];
        qp->saved_side[k] = sides[k];
    }
    qp->n_saved = count;
    return ISMPC_OK;
}

void ismpc_qps_set_deadline(ismpc_qps_t *qp, ismpc_qp_clock_us_fn clock, void *ctx,
                            double deadline_us)
{
    if (qp == NULL)
        return;
    qp->clock = deadline_us < INFINITY ? clock : NULL;
    qp->clock_ctx = ctx;
    qp->deadline_us = deadline_us;
}

void ismpc_qps_reset(ismpc_qps_t *qp)
{
    if (qp != NULL) {
        qp->n_saved = 0;
        qp->carry_ok = 0;
        qp->have_kept = 0;
        qp->shift = -1;
    }
}

/* ---------------------------------------------------------------------------------------------
 * Input checks
 * ------------------------------------------------------------------------------------------- */

static int all_finite(const double *a, size_t count)
{
    size_t i;
    for (i = 0; i < count; ++i)
        if (!isfinite(a[i]))
            return 0;
    return 1;
}

/* ISMPC_ERR_ARG for an index out of range, ISMPC_ERR_NUMERIC for a non-finite coefficient. */
static ismpc_status check_rows(const ismpc_qps_problem_t *p, const ismpc_qps_row_t *rows, int m)
{
    const ismpc_qps_dims_t *d = &p->dims;
    int i;
    for (i = 0; i < m; ++i) {
        const ismpc_qps_row_t *a = &rows[i];
        if (a->len < 0 || a->len > d->C || (a->len > 0 && (a->profile < 0
            || a->profile >= d->n_profiles)) || a->sp_begin < 0 || a->sp_count < 0
            || a->sp_begin > d->nnz - a->sp_count)
            return ISMPC_ERR_ARG;
    }
    for (i = 0; i < m; ++i)
        if (!isfinite(rows[i].c[0]) || !isfinite(rows[i].c[1]))
            return ISMPC_ERR_NUMERIC;
    return ISMPC_OK;
}

ismpc_status ismpc_qps_check_problem(const ismpc_qps_problem_t *p)
{
    const ismpc_qps_dims_t *d = &p->dims;
    ismpc_status rc;
    int i;
    if (d->C < 0 || d->nf < 0 || d->n_profiles < 0 || d->meq < 0 || d->min < 0 || d->nnz < 0
        || 2L * d->C + d->nf < 1)
        return ISMPC_ERR_ARG;
    if (p->f == NULL || (d->C > 0 && d->n_profiles > 0 && p->profile == NULL)
        || (d->nf > 0 && p->h_free == NULL) || (d->meq > 0 && (p->eq == NULL || p->beq == NULL))
        || (d->min > 0 && (p->in == NULL || p->lb == NULL || p->ub == NULL))
        || (d->nnz > 0 && (p->sp_idx == NULL || p->sp_val == NULL)))
        return ISMPC_ERR_ARG;
    for (i = 0; i < d->nnz; ++i)
        if (p->sp_idx[i] < 0 || p->sp_idx[i] >= d->nf)
            return ISMPC_ERR_ARG;
    rc = check_rows(p, p->eq, d->meq);
    if (rc == ISMPC_OK)
        rc = check_rows(p, p->in, d->min);
    if (rc != ISMPC_OK)
        return rc;
    if ((d->C > 0 && !(isfinite(p->h_ramp) && p->h_ramp > 0.0))
        || !all_finite(p->f, 2u * (size_t)d->C + (size_t)d->nf)
        || (d->C > 0 && !all_finite(p->profile, (size_t)d->n_profiles * (size_t)d->C))
        || !all_finite(p->beq, (size_t)d->meq) || !all_finite(p->sp_val, (size_t)d->nnz))
        return ISMPC_ERR_NUMERIC;
    for (i = 0; i < d->nf; ++i)
        if (!(isfinite(p->h_free[i]) && p->h_free[i] > 0.0))
            return ISMPC_ERR_NUMERIC;
    for (i = 0; i < d->min; ++i) {
        double lo = p->lb[i], hi = p->ub[i];
        if (isnan(lo) || isnan(hi) || lo > hi || lo == INFINITY || hi == -INFINITY)
            return ISMPC_ERR_NUMERIC;
    }
    return ISMPC_OK;
}

/* ---------------------------------------------------------------------------------------------
 * Structured row kernels
 * ------------------------------------------------------------------------------------------- */

static const ismpc_qps_row_t *row_of(const ismpc_qps_problem_t *p, int kind, int row)
{
    return kind == KIND_EQ ? &p->eq[row] : &p->in[row];
}

/* b of the oriented constraint s a x <= b */
static double row_rhs(const ismpc_qps_problem_t *p, int kind, int row, int sign)
{
    if (kind == KIND_EQ)
        return sign * p->beq[row];
    return sign > 0 ? p->ub[row] : -p->lb[row];
}

static void compute_gram(ismpc_qps_t *w, const ismpc_qps_problem_t *p)
{
    const int C = p->dims.C, np = p->dims.n_profiles;
    int a, b, l;
    if (C == 0)
        return; /* G is read only for rows with len > 0; profile may be NULL */
    for (a = 0; a < np; ++a) {
        for (b = 0; b < np; ++b) {
            double *g = w->G + (size_t)(a * np + b) * (size_t)(C + 1);
            const double *pa = p->profile + (size_t)a * C, *pb = p->profile + (size_t)b * C;
            g[0] = 0.0;
            for (l = 0; l < C; ++l)
                g[l + 1] = g[l] + pa[l] * pb[l];
        }
    }
}

/* Q_{p,b}[L] for the vector vec (stacked like x). */
void ismpc_qps_update_prefix(ismpc_qps_t *w, const ismpc_qps_problem_t *p, const double *vec)
{
    const int C = p->dims.C, np = p->dims.n_profiles;
    int a, b, l;
    if (C == 0)
        return;
    for (a = 0; a < np; ++a) {
        const double *pa = p->profile + (size_t)a * C;
        for (b = 0; b < 2; ++b) {
            double *q = w->Q + (size_t)(a * 2 + b) * (size_t)(C + 1);
            const double *xb = vec + (size_t)b * C;
            q[0] = 0.0;
            for (l = 0; l < C; ++l)
                q[l + 1] = q[l] + pa[l] * xb[l];
        }
    }
}

/* a x for the vector whose prefix sums Q currently holds. */
double ismpc_qps_row_value(const ismpc_qps_t *w, const ismpc_qps_problem_t *p,
                        const ismpc_qps_row_t *a, const double *vec)
{
    const int C = p->dims.C, end = a->sp_begin + a->sp_count;
    const double *u = vec + 2 * (size_t)C;
    double s = 0.0;
    int e;
    if (a->len > 0) {
        const double *q = w->Q + (size_t)(a->profile * 2) * (size_t)(C + 1);
        s = a->c[0] * q[a->len] + a->c[1] * q[(size_t)(C + 1) + (size_t)a->len];
    }
    for (e = a->sp_begin; e < end; ++e)
        s += p->sp_val[e] * u[p->sp_idx[e]];
    return s;
}

/* scat[idx] += val / h (or val when by_h is 0), or clears the touched entries (clear = 1). */
static void scatter(ismpc_qps_t *w, const ismpc_qps_problem_t *p, const ismpc_qps_row_t *a,
                    int by_h, int clear)
{
    const int end = a->sp_begin + a->sp_count;
    int e;
    for (e = a->sp_begin; e < end; ++e) {
        const int i = p->sp_idx[e];
        if (clear)
            w->scat[i] = 0.0;
        else
            w->scat[i] += by_h ? p->sp_val[e] / p->h_free[i] : p->sp_val[e];
    }
}

/* a' D^{-1} a_p for the scattered row a_p (unoriented); with ramp_scale = 1 / h_ramp. */
static double dot_scattered(const ismpc_qps_t *w, const ismpc_qps_problem_t *p,
                            const ismpc_qps_row_t *a, const ismpc_qps_row_t *ap, double ramp_scale)
{
    const int end = a->sp_begin + a->sp_count;
    const int len = a->len < ap->len ? a->len : ap->len;
    double s = 0.0;
    int e;
    if (len > 0) {
        const int np = p->dims.n_profiles;
        const double g = w->G[(size_t)(a->profile * np + ap->profile) * (size_t)(p->dims.C + 1)
                              + (size_t)len];
        s = (a->c[0] * ap->c[0] + a->c[1] * ap->c[1]) * ramp_scale * g;
    }
    for (e = a->sp_begin; e < end; ++e)
        s += p->sp_val[e] * w->scat[p->sp_idx[e]];
    return s;
}

/* 2-norm of a row from the Gram prefix sums (repeated sparse indices merged). */
static double row_norm2(ismpc_qps_t *w, const ismpc_qps_problem_t *p, const ismpc_qps_row_t *a)
{
    double s;
    scatter(w, p, a, 0, 0);
    s = dot_scattered(w, p, a, a, 1.0);
    scatter(w, p, a, 0, 1);
    return sqrt(s > 0.0 ? s : 0.0);
}

/* Gradient contribution coef * a: ramp part into acc, sparse part into g_u. */
static void add_gradient(ismpc_qps_t *w, const ismpc_qps_problem_t *p, const ismpc_qps_row_t *a,
                         double coef, double *g_u)
{
    const int C = p->dims.C, end = a->sp_begin + a->sp_count;
    int e;
    if (a->len > 0) {
        double *acc = w->acc + (size_t)(a->profile * 2) * (size_t)(C + 1);
        acc[a->len] += coef * a->c[0];
        acc[(size_t)(C + 1) + (size_t)a->len] += coef * a->c[1];
    }
    for (e = a->sp_begin; e < end; ++e)
        g_u[p->sp_idx[e]] += coef * p->sp_val[e];
}

/*
 * out += sum_j coef_j n_j (working set) + extra_coef * extra (if extra is not NULL); out is stacked
 * like x. The ramp part of a row with len L covers samples l < L: weights are accumulated per
 * (profile, block, len) and spread with suffix sums, O(C n_profiles + k + sparse entries).
 */
void ismpc_qps_add_rows(ismpc_qps_t *w, const ismpc_qps_problem_t *p, const double *coef,
                     const ismpc_qps_row_t *extra, double extra_coef, double *out)
{
    const int C = p->dims.C, np = p->dims.n_profiles;
    int j, a, b, l;
    memset(w->acc, 0, (size_t)np * 2u * (size_t)(C + 1) * sizeof(double));
    for (j = 0; j < w->k; ++j)
        add_gradient(w, p, row_of(p, w->ws_kind[j], w->ws_row[j]), w->ws_sign[j] * coef[j],
                     out + 2 * (size_t)C);
    if (extra != NULL)
        add_gradient(w, p, extra, extra_coef, out + 2 * (size_t)C);
    for (a = 0; a < np && C > 0; ++a) {
        const double *pa = p->profile + (size_t)a * C;
        for (b = 0; b < 2; ++b) {
            const double *acc = w->acc + (size_t)(a * 2 + b) * (size_t)(C + 1);
            double *ob = out + (size_t)b * C, run = 0.0;
            for (l = C - 1; l >= 0; --l) {
                run += acc[l + 1];
                ob[l] += pa[l] * run;
            }
        }
    }
}

/* x = -D^{-1}(f + N mu + n_p mu_p), then the prefix sums of x. */
static void compute_x(ismpc_qps_t *w, const ismpc_qps_problem_t *p, const pending_t *pend)
{
    const int C = p->dims.C, nf = p->dims.nf;
    double *x = w->x;
    int l;
    memcpy(x, p->f, (2u * (size_t)C + (size_t)nf) * sizeof(double));
    if (pend != NULL && pend->active)
        ismpc_qps_add_rows(w, p, w->mu, row_of(p, pend->kind, pend->row), pend->sign * pend->mu, x);
    else
        ismpc_qps_add_rows(w, p, w->mu, NULL, 0.0, x);
    for (l = 0; l < 2 * C; ++l)
        x[l] = -x[l] / p->h_ramp;
    for (l = 0; l < nf; ++l)
        x[2 * C + l] = -x[2 * C + l] / p->h_free[l];
    ismpc_qps_update_prefix(w, p, x);
}

/* ---------------------------------------------------------------------------------------------
 * Inverse Cholesky factor of S and working-set updates
 * ------------------------------------------------------------------------------------------- */

/* sum_{j<n} a[j] b[j] with four independent partial sums: the products are dot-product bound, and
 * one accumulator makes them wait on the latency of every addition. */
static double dot4(const double *a, const double *b, int n)
{
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    int j = 0;
    for (; j + 4 <= n; j += 4) {
        s0 += a[j] * b[j];
        s1 += a[j + 1] * b[j + 1];
        s2 += a[j + 2] * b[j + 2];
        s3 += a[j + 3] * b[j + 3];
    }
    for (; j < n; ++j)
        s0 += a[j] * b[j];
    return (s0 + s1) + (s2 + s3);
}

/* out = M b = L^{-1} b (k x k); out and b must not alias */
void ismpc_qps_apply_m(const ismpc_qps_t *w, const double *b, double *out)
{
    int i;
    for (i = 0; i < w->k; ++i)
        out[i] = dot4(mrow(w, i), b, i + 1);
}

/* out += c m over n entries */
static void axpy(double *restrict out, const double *restrict m, double c, int n)
{
    int j;
    for (j = 0; j < n; ++j)
        out[j] += c * m[j];
}

/* out = M' b = L^{-T} b, by rows of M; out and b must not alias */
void ismpc_qps_apply_mt(const ismpc_qps_t *w, const double *b, double *out)
{
    int i;
    memset(out, 0, (size_t)w->k * sizeof(double));
    for (i = 0; i < w->k; ++i)
        axpy(out, mrow(w, i), b[i], i + 1);
}

/* v = N' D^{-1} n_p for the oriented candidate (a, sign); @return n_p' D^{-1} n_p. */
static double prepare_candidate(ismpc_qps_t *w, const ismpc_qps_problem_t *p,
                                const ismpc_qps_row_t *a, int sign)
{
    const double rs = p->dims.C > 0 ? 1.0 / p->h_ramp : 0.0;
    double nn;
    int j;
    scatter(w, p, a, 1, 0);
    for (j = 0; j < w->k; ++j)
        w->v[j] = w->ws_sign[j] * sign
                  * dot_scattered(w, p, row_of(p, w->ws_kind[j], w->ws_row[j]), a, rs);
    nn = dot_scattered(w, p, a, a, rs);
    scatter(w, p, a, 1, 1);
    return nn;
}

/* wv = M v, r = M' wv = S^{-1} v (unless ready: ismpc_qps_ws_drop() kept both). */
static void step_direction(ismpc_qps_t *w, int ready)
{
    if (ready)
        return;
    ismpc_qps_apply_m(w, w->v, w->wv);
    ismpc_qps_apply_mt(w, w->wv, w->r);
}

/*
 * The pivot: squared D^{-1/2}-norm of n_p - N r, the part of the candidate outside the span of
 * the working set. The textbook n_p' D^{-1} n_p - |w|^2 is a difference of two numbers of the
 * size of the row and loses everything when n_p is nearly dependent; the residual form keeps the
 * relative accuracy. The ramp part of n_p - N r is a sum of truncated profiles (suffix sums, as
 * for x). O(C n_profiles + k + sparse entries).
 */
static double residual_pivot(ismpc_qps_t *w, const ismpc_qps_problem_t *p,
                             const ismpc_qps_row_t *a, int sign)
{
    const int C = p->dims.C, nf = p->dims.nf;
    const size_t n = 2u * (size_t)C + (size_t)nf;
    double s = 0.0;
    int j;
    for (j = 0; j < w->k; ++j)
        w->tmp[j] = -w->r[j];
    memset(w->dx, 0, n * sizeof(double));
    ismpc_qps_add_rows(w, p, w->tmp, a, sign, w->dx);
    for (j = 0; j < 2 * C; ++j)
        s += w->dx[j] * w->dx[j];
    s /= C > 0 ? p->h_ramp : 1.0;
    for (j = 0; j < nf; ++j)
        s += w->dx[2 * C + j] * w->dx[2 * C + j] / p->h_free[j];
    return s;
}

/* Dependent: no room left (k = min(n, meq + min)) or the pivot is below the tolerance. */
static int is_dependent(const ismpc_qps_t *w, double pivot, double nn)
{
    const double tol = w->settings.dep_tol * w->settings.dep_tol;
    return w->k >= w->k_max
           || !(pivot > (tol > ISMPC_QPS_PIVOT_FLOOR ? tol : ISMPC_QPS_PIVOT_FLOOR) * nn);
}

/*
 * Append the candidate (r must be S^{-1} v). L would get the row [wv', d] with d = sqrt(pivot),
 * so M = L^{-1} gets [-wv' M / d, 1 / d] = [-r' / d, 1 / d].
 */
static void ws_append(ismpc_qps_t *w, int kind, int row, int sign, double mu, double pivot)
{
    double *Mk = mrow(w, w->k);
    const double d = sqrt(pivot);
    int j;
    for (j = 0; j < w->k; ++j)
        Mk[j] = -w->r[j] / d;
    Mk[w->k] = 1.0 / d;
    w->ws_kind[w->k] = kind;
    w->ws_row[w->k] = row;
    w->ws_sign[w->k] = sign;
    w->mu[w->k] = mu;
    if (kind == KIND_IN)
        w->in_ws[row] = sign;
    else
        w->k_eq++;
    w->k++;
}

/* (a, m) <- (cs a + sn m, cs m - sn a) over n entries, the second into out. */
static void rotate_rows(double *restrict a, const double *restrict m, double *restrict out,
                        double cs, double sn, int n)
{
    int i;
    for (i = 0; i < n; ++i) {
        const double ai = a[i];
        a[i] = cs * ai + sn * m[i];
        out[i] = cs * m[i] - sn * ai;
    }
}

/*
 * Remove working-set entry j. Row i of M holds the coefficients of the i-th orthonormal basis
 * vector of the span of the working-set rows (in D^{-1/2} space: M N' D^{-1/2} has orthonormal
 * rows) on those rows; rows before j do not involve row j. Rotating the rows from j on, pairwise
 * with a carried row A, removes column j from all of them but A, which is then dropped: O(k (k -
 * j)), O(k) for the last row. With keep_dir, wv = M v and r = M' wv follow: wv by the same
 * rotations, r by subtracting the part of A (the sum over rows of wv_i M_i is invariant under
 * the rotations), so that the next step direction costs O(k) here instead of O(k^2).
 * @return with keep_dir the component of wv rotated out: |wv|^2 loses its square.
 */
double ismpc_qps_ws_drop(ismpc_qps_t *w, int j, int keep_dir)
{
    const int k = w->k;
    double *A = w->tmp, wa = w->wv[j];
    int i, t;
    if (w->ws_kind[j] == KIND_IN) {
        if (w->ws_row[j] >= 0) /* -1: an entry ismpc_qps_carry() could not map */
            w->in_ws[w->ws_row[j]] = 0;
    } else {
        w->k_eq--;
    }
    memcpy(A, mrow(w, j), (size_t)(j + 1) * sizeof(double));
    memset(A + j + 1, 0, (size_t)(k - j - 1) * sizeof(double));
    for (t = j + 1; t < k; ++t) {
        const double *src = mrow(w, t);
        double *dst = mrow(w, t - 1);
        const double h = hypot(A[j], src[j]), cs = A[j] / h, sn = src[j] / h;
        /* A[j] only grows from 1/d_j > 0 on, so h > 0 and cs > 0 */
        rotate_rows(A, src, dst, cs, sn, j);
        A[j] = h;
        rotate_rows(A + j + 1, src + j + 1, dst + j, cs, sn, t - j);
        if (keep_dir) {
            const double wt = w->wv[t];
            w->wv[t - 1] = cs * wt - sn * wa;
            wa = cs * wa + sn * wt;
        }
        w->ws_kind[t - 1] = w->ws_kind[t];
        w->ws_row[t - 1] = w->ws_row[t];
        w->ws_sign[t - 1] = w->ws_sign[t];
        w->mu[t - 1] = w->mu[t];
        w->v[t - 1] = w->v[t];
    }
    if (keep_dir) {
        for (i = 0; i < k; ++i)
            w->r[i] -= wa * A[i];
        memmove(w->r + j, w->r + j + 1, (size_t)(k - 1 - j) * sizeof(double));
    }
    w->k = k - 1;
    return keep_dir ? wa : 0.0;
}

/* out[j] = s_j a_j vec - b_j for the working set; Q must hold the prefix sums of vec. */
static void ws_residuals(const ismpc_qps_t *w, const ismpc_qps_problem_t *p, const double *vec,
                         double *out)
{
    int j;
    for (j = 0; j < w->k; ++j) {
        const int kind = w->ws_kind[j], row = w->ws_row[j], s = w->ws_sign[j];
        out[j] = s * ismpc_qps_row_value(w, p, row_of(p, kind, row), vec)
                 - row_rhs(p, kind, row, s);
    }
}

/* Multipliers of the working set as equalities: S mu = N' x0 - b, so that N' x = b. Leaves
 * v = N' x0 - b and wv = M v, the vectors ismpc_qps_ws_drop() needs to update mu as a step
 * direction. */
static void solve_working_set(ismpc_qps_t *w, const ismpc_qps_problem_t *p)
{
    ismpc_qps_update_prefix(w, p, w->x0);
    ws_residuals(w, p, w->x0, w->v);
    ismpc_qps_apply_m(w, w->v, w->wv);
    ismpc_qps_apply_mt(w, w->wv, w->mu);
}

/* ---------------------------------------------------------------------------------------------
 * The dual iterations
 * ------------------------------------------------------------------------------------------- */

/*
 * Add the oriented row (kind, row, sign): dual steps that drop blocking inequalities until the
 * full step makes the row active (then it is appended). A dependent consistent equality is
 * skipped. @return 1 to go on, 0 when st->status is final.
 */
static int add_row(ismpc_qps_t *w, const ismpc_qps_problem_t *p, run_state_t *st, int kind,
                   int row, int sign)
{
    const ismpc_qps_row_t *a = row_of(p, kind, row);
    const double b = row_rhs(p, kind, row, sign), nn = prepare_candidate(w, p, a, sign);
    /* After a drop the direction, the pivot and the violation are updated, not recomputed:
     * ismpc_qps_ws_drop() keeps wv and r, the pivot gains the square of the component rotated out
     * (a sum of positive terms, no cancellation), the violation falls by t * pivot; x is rebuilt
     * once, at the end. */
    double viol = sign * ismpc_qps_row_value(w, p, a, w->x) - b, pivot = 0.0;
    int j, updated = 0;
    st->pend.active = 1;
    st->pend.kind = kind;
    st->pend.row = row;
    st->pend.sign = sign;
    st->pend.mu = 0.0;
    for (;;) {
        double t1 = INFINITY, t2 = INFINITY, t;
        int block = -1, indep;
        if (!updated) {
            step_direction(w, 0);
            pivot = residual_pivot(w, p, a, sign);
        }
        indep = !is_dependent(w, pivot, nn);
        if (!indep && kind == KIND_EQ) {
            /* a combination of the equalities already in: consistent or contradictory */
            double scale = row_norm2(w, p, a);
            st->pend.active = 0;
            if (updated)
                compute_x(w, p, NULL);
            if (fabs(viol) <= w->settings.feas_tol * (scale > 0.0 ? scale : 1.0))
                return 1;
            st->status = ISMPC_QP_INFEASIBLE;
            return 0;
        }
        for (j = 0; j < w->k; ++j) {
            if (w->ws_kind[j] == KIND_IN && w->r[j] > 0.0) {
                const double ratio = (w->mu[j] > 0.0 ? w->mu[j] : 0.0) / w->r[j];
                if (ratio < t1) {
                    t1 = ratio;
                    block = j;
                }
            }
        }
        if (indep)
            t2 = viol > 0.0 ? viol / pivot : 0.0;
        if ((block < 0 && !indep) || st->iterations >= w->settings.max_iterations || out_of_time(w)) {
            /* n_p is a combination of the working set with no multiplier to release, the cap, or
             * the deadline */
            st->status = block < 0 && !indep ? ISMPC_QP_INFEASIBLE
                         : st->iterations >= w->settings.max_iterations ? ISMPC_QP_ITERATION_LIMIT
                                                                        : ISMPC_QP_TIME_LIMIT;
            if (updated)
                compute_x(w, p, &st->pend);
            else if (st->status == ISMPC_QP_TIME_LIMIT)
                st->pend.active = 0; /* not started: the set and its factor as they were */
            return 0;
        }
        t = t1 < t2 ? t1 : t2;
        for (j = 0; j < w->k; ++j)
            w->mu[j] -= t * w->r[j];
        st->pend.mu += t;
        st->iterations++;
        if (indep && t2 <= t1) {
            ws_append(w, kind, row, sign, st->pend.mu, pivot);
            st->pend.active = 0;
            compute_x(w, p, NULL);
            return 1;
        }
        viol -= t * pivot;
        w->mu[block] = 0.0;
        {
            const double out = ismpc_qps_ws_drop(w, block, 1);
            pivot += out * out;
        }
        updated = 1;
    }
}

/* Most violated inequality side (violation divided by the row norm); -1 if none > feas_tol. */
static int pick_violated(const ismpc_qps_t *w, const ismpc_qps_problem_t *p, int *sign_out)
{
    double best_v = w->settings.feas_tol;
    int i, best = -1;
    for (i = 0; i < p->dims.min; ++i) {
        const double nrm = w->row_norm[i];
        double ax, v;
        if (w->in_ws[i] != 0 || nrm == 0.0)
            continue;
        ax = ismpc_qps_row_value(w, p, &p->in[i], w->x);
        v = (p->lb[i] - ax) / nrm;
        if (v > best_v) {
            best_v = v;
            best = i;
            *sign_out = -1;
        }
        v = (ax - p->ub[i]) / nrm;
        if (v > best_v) {
            best_v = v;
            best = i;
            *sign_out = 1;
        }
    }
    return best;
}

/*
 * Solve on the working set as equalities (unless mu_solved: the caller just did, with
 * solve_working_set()); drop the most negative multiplier until none is. A drop updates mu like
 * a step direction (mu = M'M v, see ismpc_qps_ws_drop()) in O(k (k - j)) instead of solving
 * again; the multipliers are solved for afresh before the set is accepted.
 */
static int drop_wrong_signs(ismpc_qps_t *w, const ismpc_qps_problem_t *p, run_state_t *st,
                            int mu_solved)
{
    int fresh = 1;
    if (!mu_solved)
        solve_working_set(w, p);
    for (;;) {
        int j, worst = -1;
        double worst_mu = 0.0;
        for (j = 0; j < w->k; ++j) {
            if (w->ws_kind[j] == KIND_IN && w->mu[j] < worst_mu) {
                worst_mu = w->mu[j];
                worst = j;
            }
        }
        if (worst < 0 && !fresh) {
            solve_working_set(w, p);
            fresh = 1;
            continue;
        }
        if (worst < 0 || st->iterations >= w->settings.max_iterations || out_of_time(w)) {
            compute_x(w, p, NULL);
            if (worst < 0)
                return 1;
            st->status = st->iterations >= w->settings.max_iterations ? ISMPC_QP_ITERATION_LIMIT
                                                                      : ISMPC_QP_TIME_LIMIT;
            return 0;
        }
        memcpy(w->r, w->mu, (size_t)w->k * sizeof(double));
        ismpc_qps_ws_drop(w, worst, 1);
        memcpy(w->mu, w->r, (size_t)w->k * sizeof(double));
        fresh = 0;
        st->iterations++;
    }
}

/* Relative pivot below which a stored row is not re-added by the warm start. */
#define WARM_PIVOT 1e-8

/* Append an equality row with zero multiplier; @return 0 if it is (nearly) dependent. As in
 * append_rows(), the textbook pivot is accurate enough when it is not small (WARM_PIVOT). */
int ismpc_qps_append_equality(ismpc_qps_t *w, const ismpc_qps_problem_t *p, int row, int sign)
{
    const double nn = prepare_candidate(w, p, &p->eq[row], sign);
    double pivot = nn;
    int j;
    ismpc_qps_apply_m(w, w->v, w->wv);
    for (j = 0; j < w->k; ++j)
        pivot -= w->wv[j] * w->wv[j];
    if (w->k >= w->k_max || !(pivot > WARM_PIVOT * nn))
        return 0;
    ismpc_qps_apply_mt(w, w->wv, w->r);
    ws_append(w, KIND_EQ, row, sign, 0.0, pivot);
    return 1;
}

/* Rebuild rounds of the warm start before wrong signs are dropped one at a time. */
#define WARM_REBUILDS 3

/*
 * Append the inequality rows (rows, sides) to the working set with zero multipliers, skipping
 * rows beyond min, rows already in, sides with an infinite bound and rows (nearly) dependent on
 * the working set. O(k^2) per row, no O(n) pass: the textbook pivot n'D^{-1}n - |L^{-1}v|^2 is
 * accurate enough when it is not small, so rows whose pivot is below WARM_PIVOT of their norm are
 * left out here (the dual iterations add them back with the residual test if they are needed).
 * @return the number of rows appended.
 */
static int append_rows(ismpc_qps_t *w, const ismpc_qps_problem_t *p, run_state_t *st, const int *rows,
                       const int *sides, int count, int counted)
{
    int e, j, added = 0;
    for (e = 0; e < count; ++e) {
        const int row = rows[e], side = sides[e];
        double nn, pivot;
        if (row >= p->dims.min || w->in_ws[row] != 0 || w->row_norm[row] == 0.0
            || !isfinite(side > 0 ? p->ub[row] : p->lb[row]))
            continue;
        if (st->iterations >= w->settings.max_iterations || out_of_time(w))
            break; /* the rows left out are found again if violated, and the checks stop there */
        nn = prepare_candidate(w, p, &p->in[row], side);
        ismpc_qps_apply_m(w, w->v, w->wv);
        pivot = nn;
        for (j = 0; j < w->k; ++j)
            pivot -= w->wv[j] * w->wv[j];
        if (w->k >= w->k_max || !(pivot > WARM_PIVOT * nn))
            continue;
        ismpc_qps_apply_mt(w, w->wv, w->r);
        ws_append(w, KIND_IN, row, side, 0.0, pivot);
        st->iterations += counted;
        added++;
    }
    return added;
}

/*
 * Warm start: add the stored rows with zero multipliers, then repair the signs. When several
 * multipliers come out negative (the problem changed a lot, e.g. at a touchdown), dropping them
 * one by one with a re-solve each costs O(k^2 + n) each; instead, up to WARM_REBUILDS times
 * before the one-by-one repair finishes the job, they are all removed at once: when they are
 * fewer than a quarter of the set by dropping them from the factor (O(k^2) each at most), else by
 * rebuilding the set from the rows whose multipliers are right (the equality rows stay:
 * truncating the factor to its leading block keeps it valid; each kept row O(n + k^2)). Both
 * count the dropped rows as iterations (the kept rows were counted when first added).
 */
static int warm_start(ismpc_qps_t *w, const ismpc_qps_problem_t *p, run_state_t *st, int carried)
{
    int round, j, mu_solved = 0;
    if (append_rows(w, p, st, w->saved_row, w->saved_side, w->n_saved, 1) == 0 && !carried)
        return 1;
    for (round = 0; round < WARM_REBUILDS; ++round) {
        int wrong = 0, kept = 0, n_eq = 0;
        solve_working_set(w, p);
        mu_solved = 1;
        for (j = 0; j < w->k; ++j)
            wrong += w->ws_kind[j] == KIND_IN && w->mu[j] < 0.0;
        if (wrong <= 1 || out_of_time(w))
            break;
        mu_solved = 0;
        if (4 * wrong < w->k - w->k_eq) {
            /* a few among many: dropping them from the factor (O(k^2) each at most, from the
             * back so that the positions before stay valid) is cheaper than re-adding the rest */
            for (j = w->k - 1; j >= 0; --j)
                if (w->ws_kind[j] == KIND_IN && w->mu[j] < 0.0)
                    ismpc_qps_ws_drop(w, j, 0);
            st->iterations += wrong;
            continue;
        }
        /* the rows to keep, in order (saved_row/saved_side are free scratch now); the equalities
         * (carry_row: scratch too) are kept in front, where truncating the factor keeps them */
        for (j = 0; j < w->k; ++j) {
            if (w->ws_kind[j] == KIND_EQ) {
                w->carry_row[n_eq++] = j;
                continue;
            }
            if (w->mu[j] >= 0.0) {
                w->saved_row[kept] = w->ws_row[j];
                w->saved_side[kept] = w->ws_sign[j];
                kept++;
            }
            w->in_ws[w->ws_row[j]] = 0;
        }
        if (n_eq > 0 && w->carry_row[n_eq - 1] != n_eq - 1) {
            /* equalities at the end (a carried factor): add them again in front */
            w->k = 0;
            w->k_eq = 0;
            for (j = 0; j < n_eq; ++j) {
                const int e = w->carry_row[j];
                if (!ismpc_qps_append_equality(w, p, w->ws_row[e], w->ws_sign[e])) {
                    st->status = ISMPC_QP_INFEASIBLE; /* independent before: cannot happen */
                    return 0;
                }
            }
        }
        w->k = w->k_eq;
        st->iterations += wrong;
        w->n_saved = kept;
        append_rows(w, p, st, w->saved_row, w->saved_side, kept, 0); /* already counted */
    }
    w->n_saved = 0;
    return drop_wrong_signs(w, p, st, mu_solved);
}

/*
 * One step of iterative refinement on the working-set rows: delta = S^{-1}(N'x - b), mu += delta,
 * x -= D^{-1} N delta. x recomputed from large multipliers carries their cancellation; the
 * correction is small and so is its rounding, and (x, mu) stay a stationary pair.
 */
static void refine(ismpc_qps_t *w, const ismpc_qps_problem_t *p)
{
    const int C = p->dims.C, nf = p->dims.nf;
    int j;
    ws_residuals(w, p, w->x, w->tmp);
    ismpc_qps_apply_m(w, w->tmp, w->wv);
    ismpc_qps_apply_mt(w, w->wv, w->r);
    memset(w->dx, 0, (2u * (size_t)C + (size_t)nf) * sizeof(double));
    ismpc_qps_add_rows(w, p, w->r, NULL, 0.0, w->dx);
    for (j = 0; j < 2 * C; ++j)
        w->x[j] -= w->dx[j] / p->h_ramp;
    for (j = 0; j < nf; ++j)
        w->x[2 * C + j] -= w->dx[2 * C + j] / p->h_free[j];
    for (j = 0; j < w->k; ++j) {
        w->mu[j] += w->r[j];
        if (w->ws_kind[j] == KIND_IN && w->mu[j] < 0.0)
            w->mu[j] = 0.0; /* a weakly active row: rounding, not a wrong sign */
    }
    ismpc_qps_update_prefix(w, p, w->x);
}

/* Largest |s a x - b| of the working-set rows, divided by the row norm (0 for a zero norm). */
static double working_set_residual(ismpc_qps_t *w, const ismpc_qps_problem_t *p)
{
    double worst = 0.0;
    int j;
    ws_residuals(w, p, w->x, w->tmp);
    for (j = 0; j < w->k; ++j) {
        const ismpc_qps_row_t *a = row_of(p, w->ws_kind[j], w->ws_row[j]);
        const double nrm = w->ws_kind[j] == KIND_IN ? w->row_norm[w->ws_row[j]]
                                                     : row_norm2(w, p, a);
        if (nrm > 0.0 && fabs(w->tmp[j]) / nrm > worst)
            worst = fabs(w->tmp[j]) / nrm;
    }
    return worst;
}

static void run(ismpc_qps_t *w, const ismpc_qps_problem_t *p, run_state_t *st)
{
    const double tol = w->settings.feas_tol;
    int i, sign = 0, carried;
    for (i = 0; i < p->dims.min; ++i) {
        /* a zero row cannot be repaired by any x */
        if (w->row_norm[i] == 0.0 && (p->lb[i] > tol || p->ub[i] < -tol)) {
            st->status = ISMPC_QP_INFEASIBLE;
            return;
        }
    }
    if (out_of_time(w)) {
        st->status = ISMPC_QP_TIME_LIMIT; /* x is the unconstrained minimiser, the set empty */
        return;
    }
    carried = w->settings.warm_start && ismpc_qps_carry(w, p, st);
    for (i = 0; i < p->dims.meq && !carried; ++i) {
        const double r = ismpc_qps_row_value(w, p, &p->eq[i], w->x) - p->beq[i];
        if (!add_row(w, p, st, KIND_EQ, i, r >= 0.0 ? 1 : -1))
            return;
    }
    if (w->settings.warm_start && !warm_start(w, p, st, carried))
        return;
    for (;;) {
        i = pick_violated(w, p, &sign);
        if (i < 0) {
            /* a candidate optimum: refine x, then the working-set rows must hold too */
            refine(w, p);
            if (working_set_residual(w, p) > tol) {
                /* Huge multipliers (a nearly infeasible problem, the dual running away) cancel
                 * in x = -D^{-1}(f + N mu). Solve for them afresh once; if the rows do not hold
                 * then either, no x meeting them to feas_tol can be found in this arithmetic. */
                if (st->refreshed) {
                    st->status = ISMPC_QP_INFEASIBLE;
                    return;
                }
                st->refreshed = 1;
                if (!drop_wrong_signs(w, p, st, 0))
                    return;
                continue;
            }
            i = pick_violated(w, p, &sign); /* x moved by the refinement */
            if (i < 0) {
                st->status = ISMPC_QP_SOLVED;
                return;
            }
        }
        if (!add_row(w, p, st, KIND_IN, i, sign))
            return;
    }
}

/* ---------------------------------------------------------------------------------------------
 * Solve
 * ------------------------------------------------------------------------------------------- */

static void report(ismpc_qps_t *w, const ismpc_qps_problem_t *p, const run_state_t *st,
                   double *x, double *y_eq, double *y_in, ismpc_qp_info_t *info)
{
    const int C = p->dims.C, nf = p->dims.nf;
    double obj = 0.0, worst = 0.0;
    int j;
    memcpy(x, w->x, (2u * (size_t)C + (size_t)nf) * sizeof(double));
    if (y_eq != NULL)
        memset(y_eq, 0, (size_t)p->dims.meq * sizeof(double));
    if (y_in != NULL)
        memset(y_in, 0, (size_t)p->dims.min * sizeof(double));
    w->n_saved = 0;
    for (j = 0; j < w->k; ++j) {
        const double y = w->ws_sign[j] * w->mu[j];
        if (w->ws_kind[j] == KIND_EQ) {
            if (y_eq != NULL)
                y_eq[w->ws_row[j]] = y;
        } else {
            if (y_in != NULL)
                y_in[w->ws_row[j]] = y;
            w->saved_row[w->n_saved] = w->ws_row[j];
            w->saved_side[w->n_saved] = w->ws_sign[j];
            w->n_saved++;
        }
    }
    if (st->pend.active) {
        double *y = st->pend.kind == KIND_EQ ? y_eq : y_in;
        if (y != NULL)
            y[st->pend.row] += st->pend.sign * st->pend.mu;
    }
    for (j = 0; j < 2 * C; ++j)
        obj += x[j] * (0.5 * p->h_ramp * x[j] + p->f[j]);
    for (j = 0; j < nf; ++j)
        obj += x[2 * C + j] * (0.5 * p->h_free[j] * x[2 * C + j] + p->f[2 * C + j]);
    for (j = 0; j < p->dims.meq; ++j) {
        const double v = fabs(ismpc_qps_row_value(w, p, &p->eq[j], x) - p->beq[j]);
        worst = v > worst ? v : worst;
    }
    for (j = 0; j < p->dims.min; ++j) {
        const double ax = ismpc_qps_row_value(w, p, &p->in[j], x);
        worst = p->lb[j] - ax > worst ? p->lb[j] - ax : worst;
        worst = ax - p->ub[j] > worst ? ax - p->ub[j] : worst;
    }
    info->status = st->status;
    info->iterations = st->iterations;
    info->n_active = w->k - w->k_eq;
    info->objective = obj;
    info->max_violation = worst;
}

ismpc_status ismpc_qps_solve(ismpc_qps_t *qp, const ismpc_qps_problem_t *prob, double *x,
                             double *y_eq, double *y_in, ismpc_qp_info_t *info)
{
    const ismpc_qps_dims_t *d, *mx;
    ismpc_status rc;
    run_state_t st;
    int i;

    if (info != NULL) {
        memset(info, 0, sizeof(*info));
        info->status = ISMPC_QP_BAD_INPUT;
    }
    if (qp == NULL || prob == NULL || x == NULL || info == NULL)
        return ISMPC_ERR_ARG;
    d = &prob->dims;
    mx = &qp->max_dims;
    if (d->C < 0 || d->nf < 0 || d->n_profiles < 0 || d->meq < 0 || d->min < 0 || d->nnz < 0)
        return ISMPC_ERR_ARG;
    if (d->C > mx->C || d->nf > mx->nf || d->n_profiles > mx->n_profiles || d->meq > mx->meq
        || d->min > mx->min || d->nnz > mx->nnz)
        return ISMPC_ERR_DIMS;
    rc = ismpc_qps_check_problem(prob);
    if (rc != ISMPC_OK)
        return rc;

    compute_gram(qp, prob);
    qp->k = 0;
    qp->k_eq = 0;
    for (i = 0; i < d->min; ++i) {
        qp->in_ws[i] = 0;
        qp->row_norm[i] = row_norm2(qp, prob, &prob->in[i]);
    }
    compute_x(qp, prob, NULL); /* empty working set: the unconstrained minimiser */
    memcpy(qp->x0, qp->x, (2u * (size_t)d->C + (size_t)d->nf) * sizeof(double));
    memset(&st, 0, sizeof(st));
    st.status = ISMPC_QP_SOLVED;
    run(qp, prob, &st);
    qp->shift = -1; /* announced for this solve only */
    ismpc_qps_update_prefix(qp, prob, qp->x);
    report(qp, prob, &st, x, y_eq, y_in, info);
    ismpc_qps_keep_for_carry(qp, prob, &st);
    return ISMPC_OK;
}
