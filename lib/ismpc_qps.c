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
 * (ismpc_qps_set_shift(), carry()): a few rank-one downdates instead of re-adding every row.
 *
 * Structure: with the prefix sums
 *     G_{p,q}[L] = sum_{l<L} profile_p[l] profile_q[l]     (once per solve)
 *     Q_{p,b}[L] = sum_{l<L} profile_p[l] x_b[l]           (after every change of x)
 * a dot product of two rows under D^{-1} costs O(1 + sparse entries) and a row value O(1 + sparse
 * entries); x itself is a sum of truncated profiles, built from suffix sums in O(C n_profiles).
 */
#include "ismpc_qps.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "ismpc_arena.h"

/* Sparse entries of a working-set row that the time shift can carry (more: the row is re-added). */
#define CARRY_SP 8
/* Largest ramp shift carried (each sample costs two rank-one downdates). */
#define CARRY_MAX_SHIFT 4

enum { KIND_EQ = 0, KIND_IN = 1 };

struct ismpc_qps {
    ismpc_qps_dims_t max_dims;
    ismpc_qps_settings_t settings;
    int k_max;       /* working-set capacity */
    double *M;       /* [k_max(k_max+1)/2] inverse Cholesky factor L^{-1} of S, lower, packed rows */
    double *mu;      /* [k_max] oriented multipliers of the working set */
    double *v;       /* [k_max] N' D^{-1} n_p of the candidate row */
    double *wv;      /* [k_max] M v = L^{-1} v (L would get the row [wv', d] when p is appended) */
    double *r;       /* [k_max] S^{-1} v, the dual step direction */
    double *tmp;     /* [k_max] scratch */
    int *ws_kind;    /* [k_max] KIND_EQ / KIND_IN */
    int *ws_row;     /* [k_max] row index in eq or in */
    int *ws_sign;    /* [k_max] s_k */
    int *saved_row;  /* [k_max] stored working set (inequality rows) for the warm start */
    int *saved_side; /* [k_max] */
    int n_saved;
    int *in_ws;      /* [min] 0, or the side of row i in the working set */
    double *row_norm; /* [min] 2-norms of the inequality rows */
    double *x;       /* [n] current iterate */
    double *x0;      /* [n] unconstrained minimiser -D^{-1} f */
    double *dx;      /* [n] scratch: n_p - N r, primal corrections */
    double *G;       /* [np*np*(C+1)] profile Gram prefix sums */
    double *Q;       /* [np*2*(C+1)] prefix sums of the profiles times the iterate */
    double *acc;     /* [np*2*(C+1)] gradient weight of each (profile, block, len) */
    double *scat;    /* [nf] sparse part of the candidate, divided by h_free; zero between uses */
    int k;           /* working-set size */
    int k_eq;        /* equalities in the working set (at the front, or at the end after a carry) */
    /* The last solve's working set, kept for carrying its factor through a time shift:
     * row data of each inequality entry in ismpc_qps_active_set() order, the profiles and the
     * Hessian; the shift the caller announced with ismpc_qps_set_shift(). */
    int carry_ok;          /* the factor in M belongs to the last, solved, problem */
    int carry_k, carry_keq; /* its working-set size and equalities */
    int old_C, old_np, old_nf, old_k;
    double old_h_ramp;
    int *old_len, *old_prof, *old_sp_n; /* [k_max]; old_sp_n -1: too many sparse entries */
    double *old_c;         /* [2 k_max] */
    int *old_sp_idx;       /* [CARRY_SP k_max] */
    double *old_sp_val;    /* [CARRY_SP k_max] */
    double *old_profile;   /* [np C] */
    double *old_h_free;    /* [nf] */
    int shift;             /* announced ramp shift, -1: none */
    int *carry_row;        /* [k_max] new row of each old entry, -1: gone */
    int *free_map;         /* [nf] new index of each old free variable, -1: gone */
    int *mark;             /* [nf] scratch */
    double *z;             /* [k_max] downdate vector */
    /* a copy of the carry state (ismpc_qps_keep_factor()): factor, working set, sizes */
    double *kept_M;        /* [k_max(k_max+1)/2] */
    int *kept_kind, *kept_row, *kept_sign; /* [k_max] */
    int kept_k, kept_keq, have_kept;
    ismpc_qp_clock_us_fn clock; /* deadline of ismpc_qps_set_deadline(): NULL, none */
    void *clock_ctx;
    double deadline_us;
};

/* A row being added: its multiplier is not in mu yet but is part of the iterate. */
typedef struct {
    int active, kind, row, sign;
    double mu;
} pending_t;

typedef struct {
    ismpc_qp_result_t status;
    int iterations;
    int refreshed; /* the multipliers were recomputed after a failed final check */
    pending_t pend;
} run_state_t;

/* The deadline has passed (read before every working-set change: one clock call per
 * iteration, against an iteration's O(n + k^2)). */
static int out_of_time(const ismpc_qps_t *w)
{
    return w->clock != NULL && w->clock(w->clock_ctx) >= w->deadline_us;
}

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

static ismpc_status check_problem(const ismpc_qps_problem_t *p)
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
static void update_prefix(ismpc_qps_t *w, const ismpc_qps_problem_t *p, const double *vec)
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
static double row_value(const ismpc_qps_t *w, const ismpc_qps_problem_t *p,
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
static void add_rows(ismpc_qps_t *w, const ismpc_qps_problem_t *p, const double *coef,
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
        add_rows(w, p, w->mu, row_of(p, pend->kind, pend->row), pend->sign * pend->mu, x);
    else
        add_rows(w, p, w->mu, NULL, 0.0, x);
    for (l = 0; l < 2 * C; ++l)
        x[l] = -x[l] / p->h_ramp;
    for (l = 0; l < nf; ++l)
        x[2 * C + l] = -x[2 * C + l] / p->h_free[l];
    update_prefix(w, p, x);
}

/* ---------------------------------------------------------------------------------------------
 * Inverse Cholesky factor of S and working-set updates
 * ------------------------------------------------------------------------------------------- */

/* Row i of M (i + 1 entries). */
static double *mrow(const ismpc_qps_t *w, int i)
{
    return w->M + (size_t)i * (size_t)(i + 1) / 2u;
}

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
static void apply_m(const ismpc_qps_t *w, const double *b, double *out)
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
static void apply_mt(const ismpc_qps_t *w, const double *b, double *out)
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

/* wv = M v, r = M' wv = S^{-1} v (unless ready: ws_drop() kept both). */
static void step_direction(ismpc_qps_t *w, int ready)
{
    if (ready)
        return;
    apply_m(w, w->v, w->wv);
    apply_mt(w, w->wv, w->r);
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
    add_rows(w, p, w->tmp, a, sign, w->dx);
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
static double ws_drop(ismpc_qps_t *w, int j, int keep_dir)
{
    const int k = w->k;
    double *A = w->tmp, wa = w->wv[j];
    int i, t;
    if (w->ws_kind[j] == KIND_IN) {
        if (w->ws_row[j] >= 0) /* -1: an entry carry() could not map */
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
        out[j] = s * row_value(w, p, row_of(p, kind, row), vec) - row_rhs(p, kind, row, s);
    }
}

/* Multipliers of the working set as equalities: S mu = N' x0 - b, so that N' x = b. Leaves
 * v = N' x0 - b and wv = M v, the vectors ws_drop() needs to update mu as a step direction. */
static void solve_working_set(ismpc_qps_t *w, const ismpc_qps_problem_t *p)
{
    update_prefix(w, p, w->x0);
    ws_residuals(w, p, w->x0, w->v);
    apply_m(w, w->v, w->wv);
    apply_mt(w, w->wv, w->mu);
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
    /* After a drop the direction, the pivot and the violation are updated, not recomputed: ws_drop()
     * keeps wv and r, the pivot gains the square of the component rotated out (a sum of positive
     * terms, no cancellation), the violation falls by t * pivot; x is rebuilt once, at the end. */
    double viol = sign * row_value(w, p, a, w->x) - b, pivot = 0.0;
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
            const double out = ws_drop(w, block, 1);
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
        ax = row_value(w, p, &p->in[i], w->x);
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
 * a step direction (mu = M'M v, see ws_drop()) in O(k (k - j)) instead of solving again; the
 * multipliers are solved for afresh before the set is accepted.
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
        ws_drop(w, worst, 1);
        memcpy(w->mu, w->r, (size_t)w->k * sizeof(double));
        fresh = 0;
        st->iterations++;
    }
}

/* ---------------------------------------------------------------------------------------------
 * Carrying the factor through a time shift
 * ------------------------------------------------------------------------------------------- */

/* Relative pivot below which a stored row is not re-added by the warm start. */
#define WARM_PIVOT 1e-8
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
    apply_m(w, z, q);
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

/* Append an equality row with zero multiplier; @return 0 if it is (nearly) dependent. As in
 * append_rows(), the textbook pivot is accurate enough when it is not small (WARM_PIVOT). */
static int append_equality(ismpc_qps_t *w, const ismpc_qps_problem_t *p, int row, int sign)
{
    const double nn = prepare_candidate(w, p, &p->eq[row], sign);
    double pivot = nn;
    int j;
    apply_m(w, w->v, w->wv);
    for (j = 0; j < w->k; ++j)
        pivot -= w->wv[j] * w->wv[j];
    if (w->k >= w->k_max || !(pivot > WARM_PIVOT * nn))
        return 0;
    apply_mt(w, w->wv, w->r);
    ws_append(w, KIND_EQ, row, sign, 0.0, pivot);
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
    apply_mt(w, w->wv, w->r); /* y = M' g */
    memset(w->dx, 0, (2u * (size_t)C + (size_t)nf) * sizeof(double));
    add_rows(w, p, w->r, NULL, 0.0, w->dx);
    for (j = 0; j < 2 * C; ++j)
        w->dx[j] /= p->h_ramp;
    for (j = 0; j < nf; ++j)
        w->dx[2 * C + j] /= p->h_free[j];
    update_prefix(w, p, w->dx);
    for (j = 0; j < w->k; ++j)
        w->tmp[j] = w->ws_sign[j] * row_value(w, p, &p->in[w->ws_row[j]], w->dx); /* S y */
    apply_m(w, w->tmp, w->wv);
    for (j = 0; j < w->k; ++j)
        worst = fabs(w->wv[j] - 1.0) > worst ? fabs(w->wv[j] - 1.0) : worst;
    update_prefix(w, p, w->x);
    return worst <= CARRY_MAX_DRIFT;
}

/* Does old entry e, moved by the shift, equal row a of the new problem? (See carry().) */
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
 * are zero: warm_start() solves for them. @return 1 with the working set in place, 0 (k = 0) when
 * the factor cannot be carried.
 */
static int carry(ismpc_qps_t *w, const ismpc_qps_problem_t *p, run_state_t *st)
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
            ws_drop(w, j, 0);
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
        ws_drop(w, j, 0);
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
        const double r = row_value(w, p, &p->eq[j], w->x) - p->beq[j];
        if (!append_equality(w, p, j, r >= 0.0 ? 1 : -1))
            return carry_abandon(w);
        st->iterations++;
    }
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
        apply_m(w, w->v, w->wv);
        pivot = nn;
        for (j = 0; j < w->k; ++j)
            pivot -= w->wv[j] * w->wv[j];
        if (w->k >= w->k_max || !(pivot > WARM_PIVOT * nn))
            continue;
        apply_mt(w, w->wv, w->r);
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
                    ws_drop(w, j, 0);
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
                if (!append_equality(w, p, w->ws_row[e], w->ws_sign[e])) {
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
    apply_m(w, w->tmp, w->wv);
    apply_mt(w, w->wv, w->r);
    memset(w->dx, 0, (2u * (size_t)C + (size_t)nf) * sizeof(double));
    add_rows(w, p, w->r, NULL, 0.0, w->dx);
    for (j = 0; j < 2 * C; ++j)
        w->x[j] -= w->dx[j] / p->h_ramp;
    for (j = 0; j < nf; ++j)
        w->x[2 * C + j] -= w->dx[2 * C + j] / p->h_free[j];
    for (j = 0; j < w->k; ++j) {
        w->mu[j] += w->r[j];
        if (w->ws_kind[j] == KIND_IN && w->mu[j] < 0.0)
            w->mu[j] = 0.0; /* a weakly active row: rounding, not a wrong sign */
    }
    update_prefix(w, p, w->x);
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
    carried = w->settings.warm_start && carry(w, p, st);
    for (i = 0; i < p->dims.meq && !carried; ++i) {
        const double r = row_value(w, p, &p->eq[i], w->x) - p->beq[i];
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
 * Solve, expansion
 * ------------------------------------------------------------------------------------------- */

/* Keep what carry() needs of a solved problem: the factor stays in M. */
static void keep_for_carry(ismpc_qps_t *w, const ismpc_qps_problem_t *p, const run_state_t *st)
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
        const double v = fabs(row_value(w, p, &p->eq[j], x) - p->beq[j]);
        worst = v > worst ? v : worst;
    }
    for (j = 0; j < p->dims.min; ++j) {
        const double ax = row_value(w, p, &p->in[j], x);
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
    rc = check_problem(prob);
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
    update_prefix(qp, prob, qp->x);
    report(qp, prob, &st, x, y_eq, y_in, info);
    keep_for_carry(qp, prob, &st);
    return ISMPC_OK;
}

static void expand_rows(const ismpc_qps_problem_t *p, const ismpc_qps_row_t *rows, int m,
                        double *A)
{
    const int C = p->dims.C;
    const size_t n = 2u * (size_t)C + (size_t)p->dims.nf;
    int i, b, l, e;
    memset(A, 0, (size_t)m * n * sizeof(double));
    for (i = 0; i < m; ++i) {
        const ismpc_qps_row_t *a = &rows[i];
        double *Ai = A + (size_t)i * n;
        for (b = 0; b < 2; ++b)
            for (l = 0; l < a->len; ++l)
                Ai[(size_t)b * C + l] = a->c[b] * p->profile[(size_t)a->profile * C + l];
        for (e = a->sp_begin; e < a->sp_begin + a->sp_count; ++e)
            Ai[2 * (size_t)C + (size_t)p->sp_idx[e]] += p->sp_val[e];
    }
}

ismpc_status ismpc_qps_expand(const ismpc_qps_problem_t *prob, double *H, double *Aeq, double *A)
{
    size_t n, i;
    ismpc_status rc;
    if (prob == NULL || H == NULL)
        return ISMPC_ERR_ARG;
    rc = check_problem(prob);
    if (rc != ISMPC_OK)
        return rc;
    if ((prob->dims.meq > 0 && Aeq == NULL) || (prob->dims.min > 0 && A == NULL))
        return ISMPC_ERR_ARG;
    n = 2u * (size_t)prob->dims.C + (size_t)prob->dims.nf;
    memset(H, 0, n * n * sizeof(double));
    for (i = 0; i < n; ++i)
        H[i * n + i] = i < 2u * (size_t)prob->dims.C ? prob->h_ramp
                                                    : prob->h_free[i - 2u * (size_t)prob->dims.C];
    if (prob->dims.meq > 0)
        expand_rows(prob, prob->eq, prob->dims.meq, Aeq);
    if (prob->dims.min > 0)
        expand_rows(prob, prob->in, prob->dims.min, A);
    return ISMPC_OK;
}
