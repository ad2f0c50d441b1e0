/*
 * Unit tests for the structured dual active-set QP solver (lib/ismpc_qps.c).
 *
 * The reference is the dense solver: every structured problem is expanded with
 * ismpc_qps_expand() and solved with ismpc_qp_solve(); both answers must agree (status, x to
 * 1e-8, objective to 1e-8 relative) and the structured answer must pass ismpc_qp_kkt_residual() on
 * the expansion with tolerance 1e-8 * (1 + |f|_inf) (the residual is absolute; |f| is the size of
 * the gradient terms that must cancel). Also: random problems with a planted solution, the warm
 * start, the failure paths, bad input, and the expansion on a hand-checked problem.
 *
 * Random problems imitate the IS-MPC QP: x = [zmp velocity x (C), zmp velocity y (C), footsteps
 * (nf)], profile 0 all ones (ZMP rows, len = sample), profile 1 a decaying exponential (two
 * stability-like equality rows, len = C), ZMP rows in the rotated frame of the footstep they
 * belong to (2 or 4 sparse entries in double support), kinematic rows on consecutive footsteps.
 */
#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc.h"
#include "ismpc_test_util.h"

/* ---------------------------------------------------------------------------------------------
 * Helpers
 * ------------------------------------------------------------------------------------------- */

/* splitmix64: small, fixed-seed, reproducible everywhere */
typedef struct {
    uint64_t s;
} rng_t;

static uint64_t rng_next(rng_t *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double rng_unit(rng_t *r)
{
    return (double)(rng_next(r) >> 11) * (1.0 / 9007199254740992.0);
}

static double rng_sym(rng_t *r)
{
    return 2.0 * rng_unit(r) - 1.0;
}

static int rng_int(rng_t *r, int bound)
{
    return (int)(rng_next(r) % (uint64_t)bound);
}

static void *xcalloc(size_t count, size_t size)
{
    void *p = calloc(count > 0 ? count : 1, size);
    ck_assert_ptr_nonnull(p);
    return p;
}

static double max_abs_diff(const double *a, const double *b, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n; ++i)
        m = fabs(a[i] - b[i]) > m ? fabs(a[i] - b[i]) : m;
    return m;
}

static double max_abs(const double *a, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n; ++i)
        m = fabs(a[i]) > m ? fabs(a[i]) : m;
    return m;
}

/* A structured-solver workspace in heap memory. */
typedef struct {
    void *mem;
    ismpc_qps_t *qp;
} qps_solver_t;

static void qps_open(qps_solver_t *s, const ismpc_qps_dims_t *d, const ismpc_qps_settings_t *set)
{
    size_t size = ismpc_qps_work_size(d);
    ck_assert_uint_gt(size, 0);
    s->mem = malloc(size);
    ck_assert_ptr_nonnull(s->mem);
    ck_assert_int_eq(ismpc_qps_init(&s->qp, s->mem, size, d, set), ISMPC_OK);
}

static void qps_close(qps_solver_t *s)
{
    free(s->mem);
    s->mem = NULL;
    s->qp = NULL;
}

/* A structured problem, its storage and its dense expansion. */
typedef struct {
    ismpc_qps_problem_t prob;
    ismpc_qp_problem_t dense;
    double *profile, *h_free, *f, *beq, *lb, *ub, *sp_val;
    int *sp_idx;
    ismpc_qps_row_t *eq, *in;
    double *H, *Aeq, *A;
    double *x_star, *yeq_star, *yin_star; /* planted problems only */
    int n;
} sqp_t;

static void sqp_alloc(sqp_t *q, const ismpc_qps_dims_t *d)
{
    const int n = 2 * d->C + d->nf;
    memset(q, 0, sizeof(*q));
    q->n = n;
    q->prob.dims = *d;
    q->profile = xcalloc((size_t)d->n_profiles * (size_t)d->C, sizeof(double));
    q->h_free = xcalloc((size_t)d->nf, sizeof(double));
    q->f = xcalloc((size_t)n, sizeof(double));
    q->beq = xcalloc((size_t)d->meq, sizeof(double));
    q->lb = xcalloc((size_t)d->min, sizeof(double));
    q->ub = xcalloc((size_t)d->min, sizeof(double));
    q->sp_val = xcalloc((size_t)d->nnz, sizeof(double));
    q->sp_idx = xcalloc((size_t)d->nnz, sizeof(int));
    q->eq = xcalloc((size_t)d->meq, sizeof(ismpc_qps_row_t));
    q->in = xcalloc((size_t)d->min, sizeof(ismpc_qps_row_t));
    q->H = xcalloc((size_t)n * (size_t)n, sizeof(double));
    q->Aeq = xcalloc((size_t)d->meq * (size_t)n, sizeof(double));
    q->A = xcalloc((size_t)d->min * (size_t)n, sizeof(double));
    q->x_star = xcalloc((size_t)n, sizeof(double));
    q->yeq_star = xcalloc((size_t)d->meq, sizeof(double));
    q->yin_star = xcalloc((size_t)d->min, sizeof(double));
    q->prob.profile = q->profile;
    q->prob.h_ramp = 1.0;
    q->prob.h_free = q->h_free;
    q->prob.f = q->f;
    q->prob.eq = q->eq;
    q->prob.beq = q->beq;
    q->prob.in = q->in;
    q->prob.lb = q->lb;
    q->prob.ub = q->ub;
    q->prob.sp_idx = q->sp_idx;
    q->prob.sp_val = q->sp_val;
}

static void sqp_free(sqp_t *q)
{
    free(q->profile);
    free(q->h_free);
    free(q->f);
    free(q->beq);
    free(q->lb);
    free(q->ub);
    free(q->sp_val);
    free(q->sp_idx);
    free(q->eq);
    free(q->in);
    free(q->H);
    free(q->Aeq);
    free(q->A);
    free(q->x_star);
    free(q->yeq_star);
    free(q->yin_star);
}

/* Expand (after the row data is final) and point the dense problem at it. */
static void sqp_expand(sqp_t *q)
{
    ck_assert_int_eq(ismpc_qps_expand(&q->prob, q->H, q->Aeq, q->A), ISMPC_OK);
    q->dense.dims.n = q->n;
    q->dense.dims.meq = q->prob.dims.meq;
    q->dense.dims.min = q->prob.dims.min;
    q->dense.H = q->H;
    q->dense.f = q->f;
    q->dense.Aeq = q->Aeq;
    q->dense.beq = q->beq;
    q->dense.A = q->A;
    q->dense.lb = q->lb;
    q->dense.ub = q->ub;
}

/* Append inequality rows (sharing the sparse pool) and expand again. */
static void sqp_append_rows(sqp_t *q, const ismpc_qps_row_t *rows, const double *lb,
                            const double *ub, int count)
{
    const int min = q->prob.dims.min;
    ismpc_qps_row_t *in = xcalloc((size_t)(min + count), sizeof(ismpc_qps_row_t));
    double *lo = xcalloc((size_t)(min + count), sizeof(double));
    double *hi = xcalloc((size_t)(min + count), sizeof(double));
    memcpy(in, q->in, (size_t)min * sizeof(ismpc_qps_row_t));
    memcpy(lo, q->lb, (size_t)min * sizeof(double));
    memcpy(hi, q->ub, (size_t)min * sizeof(double));
    memcpy(in + min, rows, (size_t)count * sizeof(ismpc_qps_row_t));
    memcpy(lo + min, lb, (size_t)count * sizeof(double));
    memcpy(hi + min, ub, (size_t)count * sizeof(double));
    free(q->in);
    free(q->lb);
    free(q->ub);
    free(q->A);
    q->in = in;
    q->lb = lo;
    q->ub = hi;
    q->prob.in = in;
    q->prob.lb = lo;
    q->prob.ub = hi;
    q->A = xcalloc((size_t)(min + count) * (size_t)q->n, sizeof(double));
    q->prob.dims.min = min + count;
    sqp_expand(q);
}

static double dense_row_dot(const double *a, const double *x, int n)
{
    double s = 0.0;
    int i;
    for (i = 0; i < n; ++i)
        s += a[i] * x[i];
    return s;
}

/* ---------------------------------------------------------------------------------------------
 * IS-MPC-like random problems
 * ------------------------------------------------------------------------------------------- */

typedef struct {
    int C, nf;
    int meq;        /* 0 or 2 stability-like rows */
    double delta;   /* sampling time: ZMP row coefficients delta * rotation */
    double box;     /* scale of the ZMP and kinematic box half widths */
    double push;    /* distance of the unconstrained optimum from a feasible point */
    double p_inf;   /* probability of an infinite side on a kinematic row */
    double p_equal; /* probability of an lb = ub row */
    int walk;       /* 1: a walk (ZMP boxes around the footsteps, few active rows);
                       0: random boxes around a random point (many active rows) */
    int fixed_steps; /* walk with nf = 0: footsteps of the plan, fixed (not variables) */
} gen_spec_t;

static void add_sparse(sqp_t *q, int *nnz, ismpc_qps_row_t *row, int idx, double val)
{
    q->sp_idx[*nnz] = idx;
    q->sp_val[*nnz] = val;
    (*nnz)++;
    row->sp_count++;
}

/* Footstep of sample i (1..C): -1 is the fixed support foot. @p alpha: weight of the next one. */
static int step_of_sample(int i, int C, int steps, double *alpha)
{
    const double phase = (double)(i - 1) * (steps + 1) / C; /* in [0, steps + 1) */
    const int j = (int)phase - 1;
    const double frac = phase - floor(phase);
    *alpha = (frac > 0.75 && j + 1 < steps) ? (frac - 0.75) / 0.25 : 0.0; /* double support */
    return j;
}

/*
 * A walk: footsteps 0.2 m apart along the rotated x axis alternating +-0.1 m sideways, the ZMP
 * at the centre of the foot of each sample and moving linearly in double support, i.e. every
 * ZMP row at its box centre. x = [zdot_x, zdot_y, footsteps]; pos [2 steps] gets the footsteps
 * (they are x's last entries when they are free).
 */
static void walking_point(double *xf, double *pos, int C, int steps, double delta,
                          double theta0, const double *theta)
{
    double px = 0.0, py = -0.1, zx, zy;
    int i, k;
    for (k = 0; k < steps; ++k) {
        const double th = k == 0 ? theta0 : theta[k - 1];
        const double side = k % 2 ? -0.1 : 0.1;
        px += 0.2 * cos(th) - 2.0 * side * sin(th);
        py += 0.2 * sin(th) + 2.0 * side * cos(th);
        pos[2 * k] = px;
        pos[2 * k + 1] = py;
    }
    zx = 0.0;
    zy = -0.1; /* the ZMP starts on the fixed support foot */
    for (i = 1; i <= C; ++i) {
        double alpha, cx, cy;
        const int j = step_of_sample(i, C, steps, &alpha);
        cx = j < 0 ? 0.0 : pos[2 * j];
        cy = j < 0 ? -0.1 : pos[2 * j + 1];
        if (alpha > 0.0) {
            cx = (1.0 - alpha) * cx + alpha * pos[2 * (j + 1)];
            cy = (1.0 - alpha) * cy + alpha * pos[2 * (j + 1) + 1];
        }
        xf[i - 1] = (cx - zx) / delta;
        xf[C + i - 1] = (cy - zy) / delta;
        zx = cx;
        zy = cy;
    }
}

/*
 * Build the rows (ZMP rows first: samples 1..C, x then y; then 2 kinematic rows per footstep),
 * a feasible point x_feas with the bounds around its row values, and f = -H (x_feas + push e).
 */
static void generate(sqp_t *q, const gen_spec_t *g, uint64_t seed)
{
    const int C = g->C, nf = g->nf, steps = nf > 0 ? nf / 2 : g->fixed_steps, feet_free = nf > 0;
    ismpc_qps_dims_t d;
    rng_t r;
    double *theta, *xf, *pos, theta0;
    int i, k, nnz = 0, row = 0;
    r.s = seed;
    d.C = C;
    d.nf = nf;
    d.n_profiles = 2;
    d.meq = g->meq;
    d.min = 2 * C + nf;
    d.nnz = 2 * C * 4 + nf * 4 + g->meq * (steps > 0 ? steps : 1);
    sqp_alloc(q, &d);
    theta = xcalloc((size_t)steps + 1, sizeof(double));
    xf = xcalloc((size_t)q->n, sizeof(double));
    pos = xcalloc(2 * (size_t)steps + 1, sizeof(double));
    theta0 = 0.3 * rng_sym(&r);
    for (k = 0; k < steps; ++k)
        theta[k] = 0.5 * rng_sym(&r);
    for (i = 0; i < C; ++i) {
        q->profile[i] = 1.0;
        q->profile[C + i] = exp(-3.0 * i / (C > 0 ? C : 1));
    }
    q->prob.h_ramp = 0.5 + rng_unit(&r);
    for (k = 0; k < nf; ++k)
        q->h_free[k] = 0.1 + 10.0 * rng_unit(&r);

    /* ZMP rows: R(theta)'(z_i - p), z_i = z0 + delta sum_{l<i} zdot_l */
    for (i = 1; i <= C; ++i) {
        double alpha;
        const int j = step_of_sample(i, C, steps, &alpha);
        const double th = j < 0 ? theta0 : theta[j], cs = cos(th), sn = sin(th);
        int axis;
        for (axis = 0; axis < 2; ++axis) {
            ismpc_qps_row_t *a = &q->in[row++];
            const double ex = axis == 0 ? cs : -sn, ey = axis == 0 ? sn : cs;
            a->len = i;
            a->profile = 0;
            a->c[0] = g->delta * ex;
            a->c[1] = g->delta * ey;
            a->sp_begin = nnz;
            a->sp_count = 0;
            if (j >= 0 && feet_free) {
                add_sparse(q, &nnz, a, 2 * j, -(1.0 - alpha) * ex);
                add_sparse(q, &nnz, a, 2 * j + 1, -(1.0 - alpha) * ey);
            }
            if (alpha > 0.0 && feet_free) {
                add_sparse(q, &nnz, a, 2 * (j + 1), -alpha * ex);
                add_sparse(q, &nnz, a, 2 * (j + 1) + 1, -alpha * ey);
            }
        }
    }
    /* kinematic rows: R(theta_prev)'(p_k - p_prev), p_prev fixed for k = 0 */
    for (k = 0; k < nf / 2; ++k) {
        const double th = k == 0 ? theta0 : theta[k - 1], cs = cos(th), sn = sin(th);
        int axis;
        for (axis = 0; axis < 2; ++axis) {
            ismpc_qps_row_t *a = &q->in[row++];
            const double ex = axis == 0 ? cs : -sn, ey = axis == 0 ? sn : cs;
            a->len = 0;
            a->profile = rng_int(&r, 2); /* ignored for len 0 */
            a->sp_begin = nnz;
            a->sp_count = 0;
            add_sparse(q, &nnz, a, 2 * k, ex);
            add_sparse(q, &nnz, a, 2 * k + 1, ey);
            if (k > 0) {
                add_sparse(q, &nnz, a, 2 * (k - 1), -ex);
                add_sparse(q, &nnz, a, 2 * (k - 1) + 1, -ey);
            }
        }
    }
    ck_assert_int_eq(row, d.min);
    /* stability-like rows: sum_l profile1[l] zdot_{axis,l} + tail weights on the footsteps */
    for (i = 0; i < g->meq; ++i) {
        ismpc_qps_row_t *a = &q->eq[i];
        a->len = C;
        a->profile = 1;
        a->c[0] = i == 0 ? 1.0 : 0.0;
        a->c[1] = i == 0 ? 0.0 : 1.0;
        a->sp_begin = nnz;
        a->sp_count = 0;
        for (k = 0; k < nf / 2; ++k)
            add_sparse(q, &nnz, a, 2 * k + (i % 2), 0.2 * rng_unit(&r));
    }
    ck_assert_int_le(nnz, d.nnz);
    q->prob.dims.nnz = nnz;

    /* a feasible point, the bounds around it, the optimum pushed away from it */
    if (g->walk) {
        walking_point(xf, pos, C, steps, g->delta, theta0, theta);
        for (k = 0; k < nf; ++k)
            xf[2 * C + k] = pos[k];
    } else {
        for (i = 0; i < 2 * C; ++i)
            xf[i] = 2.0 * rng_sym(&r);
        for (k = 0; k < nf; ++k)
            xf[2 * C + k] = 0.3 * rng_sym(&r);
    }
    sqp_expand(q);
    for (i = 0; i < d.min; ++i) {
        const double v = dense_row_dot(q->A + (size_t)i * q->n, xf, q->n);
        const int kin = i >= 2 * C;
        if (rng_unit(&r) < g->p_equal) {
            q->lb[i] = q->ub[i] = v;
            continue;
        }
        if (g->walk && !kin) {
            q->lb[i] = v - g->box; /* the foot: a box around the footstep centre */
            q->ub[i] = v + g->box;
        } else {
            q->lb[i] = v - g->box * (0.1 + rng_unit(&r));
            q->ub[i] = v + g->box * (0.1 + rng_unit(&r));
        }
        if (kin && rng_unit(&r) < g->p_inf)
            q->lb[i] = -INFINITY;
        if (kin && rng_unit(&r) < g->p_inf)
            q->ub[i] = INFINITY;
    }
    for (i = 0; i < g->meq; ++i)
        q->beq[i] = dense_row_dot(q->Aeq + (size_t)i * q->n, xf, q->n);
    for (i = 0; i < q->n; ++i) {
        const double h = i < 2 * C ? q->prob.h_ramp : q->h_free[i - 2 * C];
        const double scale = i < 2 * C ? 1.0 : 0.3;
        /* walking: ZMP velocities prefer 0, footsteps their feasible positions */
        const double target = g->walk && i < 2 * C ? 0.0 : xf[i];
        q->f[i] = -h * (target + g->push * scale * rng_sym(&r));
    }
    free(theta);
    free(xf);
    free(pos);
}

static ismpc_qp_info_t solve_dense(const sqp_t *q, double *x, double *yeq, double *yin)
{
    ismpc_qp_dims_t d;
    ismpc_qp_info_t info;
    ismpc_qp_t *qp;
    size_t size;
    void *mem;
    d = q->dense.dims;
    size = ismpc_qp_work_size(&d);
    mem = malloc(size);
    ck_assert_ptr_nonnull(mem);
    ck_assert_int_eq(ismpc_qp_init(&qp, mem, size, &d, NULL), ISMPC_OK);
    ck_assert_int_eq(ismpc_qp_solve(qp, &q->dense, x, yeq, yin, &info), ISMPC_OK);
    free(mem);
    return info;
}

static ismpc_qp_info_t solve_qps(const sqp_t *q, double *x, double *yeq, double *yin)
{
    qps_solver_t s;
    ismpc_qp_info_t info;
    qps_open(&s, &q->prob.dims, NULL);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &q->prob, x, yeq, yin, &info), ISMPC_OK);
    qps_close(&s);
    return info;
}

static double kkt_tol(const sqp_t *q)
{
    return 1e-8 * (1.0 + max_abs(q->f, q->n));
}

static void assert_kkt(const sqp_t *q, const double *x, const double *yeq, const double *yin,
                       double tol)
{
    ismpc_qp_kkt_t k;
    ck_assert_int_eq(ismpc_qp_kkt_residual(&q->dense, x, yeq, yin, &k), ISMPC_OK);
    ck_assert_msg(k.max <= tol, "KKT residual %.3e > %.3e (stat %.2e eq %.2e in %.2e sign %.2e "
                  "compl %.2e)", k.max, tol, k.stationarity, k.primal_eq, k.primal_in,
                  k.dual_sign, k.complementarity);
}

/* Solve with both solvers; same verdict, same x and objective, KKT on the expansion.
 * @return the structured solver's info. */
static ismpc_qp_info_t compare_with_dense(const sqp_t *q, const char *what)
{
    const int n = q->n, meq = q->prob.dims.meq, min = q->prob.dims.min;
    double *x = xcalloc((size_t)n, sizeof(double)), *xd = xcalloc((size_t)n, sizeof(double));
    double *yeq = xcalloc((size_t)meq, sizeof(double)), *yin = xcalloc((size_t)min, sizeof(double));
    ismpc_qp_info_t is = solve_qps(q, x, yeq, yin), id = solve_dense(q, xd, NULL, NULL);
    ck_assert_msg(is.status == id.status, "%s: qps %s, dense %s", what,
                  ismpc_qp_result_str(is.status), ismpc_qp_result_str(id.status));
    if (is.status == ISMPC_QP_SOLVED) {
        ck_assert_msg(max_abs_diff(x, xd, n) <= 1e-8, "%s: |x - x_dense| = %.3e", what,
                      max_abs_diff(x, xd, n));
        ck_assert_msg(fabs(is.objective - id.objective) <= 1e-8 * fmax(1.0, fabs(id.objective)),
                      "%s: objective %.17g vs %.17g", what, is.objective, id.objective);
        assert_kkt(q, x, yeq, yin, kkt_tol(q));
        ck_assert(is.max_violation <= 1e-8);
    }
    free(x);
    free(xd);
    free(yeq);
    free(yin);
    return is;
}

/* ---------------------------------------------------------------------------------------------
 * Hand-checked cases
 * ------------------------------------------------------------------------------------------- */

START_TEST(test_expand_hand)
{
    /* C = 2, nf = 1, profiles p0 = (1, 2), p1 = (3, 4); x = [r0_0 r0_1 r1_0 r1_1 u0].
     * eq row: len 2, p1, c = (1, -1), sparse 0.5 u0 + 0.25 u0 (repeated index adds: 0.75)
     *   -> [3 4 -3 -4 0.75]
     * in row 0: len 1, p0, c = (2, 3), no sparse -> [2 0 3 0 0]
     * in row 1: len 0, sparse -1 u0 -> [0 0 0 0 -1] */
    const double profile[] = {1, 2, 3, 4}, h_free[] = {5}, f[] = {0, 0, 0, 0, 0};
    const double beq[] = {1}, lb[] = {-1, -INFINITY}, ub[] = {1, 2};
    const int sp_idx[] = {0, 0, 0};
    const double sp_val[] = {0.5, 0.25, -1};
    const ismpc_qps_row_t eq[] = {{2, 1, {1, -1}, 0, 2}};
    const ismpc_qps_row_t in[] = {{1, 0, {2, 3}, 0, 0}, {0, 0, {7, 7}, 2, 1}};
    const double Aeq_ref[] = {3, 4, -3, -4, 0.75};
    const double A_ref[] = {2, 0, 3, 0, 0, 0, 0, 0, 0, -1};
    ismpc_qps_problem_t p;
    double H[25], Aeq[5], A[10];
    int i, j;
    memset(&p, 0, sizeof(p));
    p.dims.C = 2;
    p.dims.nf = 1;
    p.dims.n_profiles = 2;
    p.dims.meq = 1;
    p.dims.min = 2;
    p.dims.nnz = 3;
    p.profile = profile;
    p.h_ramp = 2.0;
    p.h_free = h_free;
    p.f = f;
    p.eq = eq;
    p.beq = beq;
    p.in = in;
    p.lb = lb;
    p.ub = ub;
    p.sp_idx = sp_idx;
    p.sp_val = sp_val;
    ck_assert_int_eq(ismpc_qps_expand(&p, H, Aeq, A), ISMPC_OK);
    for (i = 0; i < 5; ++i)
        for (j = 0; j < 5; ++j)
            ck_assert_double_eq(H[i * 5 + j], i != j ? 0.0 : (i < 4 ? 2.0 : 5.0));
    for (i = 0; i < 5; ++i)
        ck_assert_double_eq(Aeq[i], Aeq_ref[i]);
    for (i = 0; i < 10; ++i)
        ck_assert_double_eq(A[i], A_ref[i]);
    ck_assert_int_eq(ismpc_qps_expand(NULL, H, Aeq, A), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_expand(&p, NULL, Aeq, A), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_expand(&p, H, NULL, A), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_expand(&p, H, Aeq, NULL), ISMPC_ERR_ARG);
    p.h_ramp = -1.0;
    ck_assert_int_eq(ismpc_qps_expand(&p, H, Aeq, A), ISMPC_ERR_NUMERIC);
}
END_TEST

START_TEST(test_hand_ramp)
{
    /* C = 2, nf = 0, one profile (1, 1), H = I, f = (-3, -3, 0, 0): unconstrained r0 = (3, 3).
     * Row r0_0 + r0_1 <= 2 (len 2, c = (1, 0)): projection (1, 1), y = 2 (upper).
     * Row r0_0 >= 1.5 (len 1) then binds too: r0 = (1.5, 0.5); y_sum = 2.5, y_first = -1.0:
     * stationarity r0_0 - 3 + y_sum + y_first = 0 and r0_1 - 3 + y_sum = 0.
     * objective 1/2 (2.25 + 0.25) - 3 * 2 = -4.75 */
    const double profile[] = {1, 1}, f[] = {-3, -3, 0, 0};
    const double lb[] = {-INFINITY, 1.5}, ub[] = {2, INFINITY};
    const ismpc_qps_row_t in[] = {{2, 0, {1, 0}, 0, 0}, {1, 0, {1, 0}, 0, 0}};
    ismpc_qps_problem_t p;
    ismpc_qps_dims_t d = {2, 0, 1, 0, 2, 0};
    qps_solver_t s;
    ismpc_qp_info_t info;
    double x[4], yin[2];
    int rows[2], sides[2];
    memset(&p, 0, sizeof(p));
    p.dims = d;
    p.profile = profile;
    p.h_ramp = 1.0;
    p.f = f;
    p.in = in;
    p.lb = lb;
    p.ub = ub;
    qps_open(&s, &d, NULL);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &p, x, NULL, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_double_eq_tol(x[0], 1.5, 1e-14);
    ck_assert_double_eq_tol(x[1], 0.5, 1e-14);
    ck_assert_double_eq_tol(x[2], 0.0, 1e-14);
    ck_assert_double_eq_tol(x[3], 0.0, 1e-14);
    ck_assert_double_eq_tol(yin[0], 2.5, 1e-14);
    ck_assert_double_eq_tol(yin[1], -1.0, 1e-14);
    ck_assert_double_eq_tol(info.objective, -4.75, 1e-14);
    ck_assert_int_eq(info.n_active, 2);
    ck_assert_int_eq(info.iterations, 2);
    ck_assert_int_eq(ismpc_qps_active_set(s.qp, rows, sides, 2), 2);
    ck_assert_int_eq(rows[0], 0);
    ck_assert_int_eq(sides[0], 1);
    ck_assert_int_eq(rows[1], 1);
    ck_assert_int_eq(sides[1], -1);
    qps_close(&s);
}
END_TEST

START_TEST(test_hand_free_only)
{
    /* C = 0 (no ramp, no profiles), nf = 2: H = diag(2, 4), f = (-2, -4) -> u = (1, 1);
     * equality u0 + u1 = 1 -> 2 u0 - 2 + y = 0, 4 u1 - 4 + y = 0: u = (1/3, 2/3), y = 4/3.
     * A dependent copy of the equality (3 u0 + 3 u1 = 3) is skipped. */
    const double h_free[] = {2, 4}, f[] = {-2, -4}, beq[] = {1, 3};
    const int sp_idx[] = {0, 1, 0, 1};
    const double sp_val[] = {1, 1, 3, 3};
    const ismpc_qps_row_t eq[] = {{0, 0, {0, 0}, 0, 2}, {0, 0, {0, 0}, 2, 2}};
    ismpc_qps_problem_t p;
    ismpc_qps_dims_t d = {0, 2, 0, 2, 0, 4};
    double x[2], yeq[2];
    qps_solver_t s;
    ismpc_qp_info_t info;
    memset(&p, 0, sizeof(p));
    p.dims = d;
    p.h_ramp = 0.0; /* not read when C = 0 */
    p.h_free = h_free;
    p.f = f;
    p.eq = eq;
    p.beq = beq;
    p.sp_idx = sp_idx;
    p.sp_val = sp_val;
    qps_open(&s, &d, NULL);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &p, x, yeq, NULL, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_double_eq_tol(x[0], 1.0 / 3.0, 1e-14);
    ck_assert_double_eq_tol(x[1], 2.0 / 3.0, 1e-14);
    ck_assert_double_eq_tol(yeq[0] + 3.0 * yeq[1], 4.0 / 3.0, 1e-14);
    ck_assert_int_eq(info.iterations, 1);
    /* inconsistent copy: infeasible */
    {
        const double beq_bad[] = {1, 3.5};
        p.beq = beq_bad;
        ck_assert_int_eq(ismpc_qps_solve(s.qp, &p, x, yeq, NULL, &info), ISMPC_OK);
        ck_assert_int_eq(info.status, ISMPC_QP_INFEASIBLE);
    }
    /* unconstrained */
    p.dims.meq = 0;
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &p, x, NULL, NULL, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_double_eq_tol(x[0], 1.0, 1e-15);
    ck_assert_double_eq_tol(x[1], 1.0, 1e-15);
    ck_assert_double_eq_tol(info.objective, -3.0, 1e-15);
    ck_assert_int_eq(info.iterations, 0);
    qps_close(&s);
}
END_TEST

/* ---------------------------------------------------------------------------------------------
 * Random problems against the dense solver
 * ------------------------------------------------------------------------------------------- */

static gen_spec_t spec(int C, int nf, int meq)
{
    gen_spec_t g;
    g.C = C;
    g.nf = nf;
    g.meq = meq;
    g.delta = 0.05;
    g.box = 0.05;
    g.push = 2.0;
    g.p_inf = 0.3;
    g.p_equal = 0.0;
    g.walk = 0;
    g.fixed_steps = 0;
    return g;
}

static gen_spec_t walk_spec(int C, int nf)
{
    gen_spec_t g = spec(C, nf, 2);
    g.walk = 1;
    g.delta = 0.01;
    g.push = 0.5;
    return g;
}

START_TEST(test_random_vs_dense)
{
    /* {C, nf, meq, seeds, walk}: random boxes (dense working sets, degenerate) and walks */
    static const int cases[][5] = {{5, 0, 0, 12, 0},  {5, 12, 2, 12, 0}, {5, 12, 0, 6, 0},
                                   {50, 0, 2, 6, 0},  {50, 12, 2, 8, 0}, {50, 6, 0, 4, 0},
                                   {5, 12, 2, 6, 1},  {50, 0, 2, 6, 1},  {50, 12, 2, 8, 1},
                                   {120, 12, 2, 4, 1}, {320, 12, 2, 2, 1}, {320, 0, 2, 1, 1}};
    int c, t, total_active = 0;
    for (c = 0; c < (int)(sizeof cases / sizeof cases[0]); ++c) {
        for (t = 0; t < cases[c][3]; ++t) {
            sqp_t q;
            gen_spec_t g = cases[c][4] ? walk_spec(cases[c][0], cases[c][1])
                                       : spec(cases[c][0], cases[c][1], cases[c][2]);
            char what[96];
            ismpc_qp_info_t info;
            g.p_equal = t % 3 == 2 ? 0.02 : 0.0;
            if (!g.walk)
                g.push = t % 2 ? 2.0 : 6.0;
            else if (g.nf == 0)
                g.push = 2.0; /* no footsteps to follow: a noisier ZMP target */
            generate(&q, &g, 100u * (uint64_t)c + (uint64_t)t);
            sprintf(what, "C %d nf %d meq %d walk %d seed %d", g.C, g.nf, g.meq, g.walk, t);
            info = compare_with_dense(&q, what);
            ck_assert_msg(info.status == ISMPC_QP_SOLVED, "%s: %s", what,
                          ismpc_qp_result_str(info.status));
            total_active += info.n_active;
            sqp_free(&q);
        }
    }
    ck_assert_int_gt(total_active, 100); /* the boxes do bind */
}
END_TEST

START_TEST(test_smaller_than_workspace)
{
    /* one workspace sized for the largest problem solves smaller ones */
    ismpc_qps_dims_t big = {120, 16, 2, 2, 2 * 120 + 16, 2 * 120 * 4 + 16 * 4 + 16};
    qps_solver_t s;
    int t;
    qps_open(&s, &big, NULL);
    for (t = 0; t < 6; ++t) {
        sqp_t q;
        gen_spec_t g = spec(10 + 20 * t, 2 * t, t % 2 ? 2 : 0);
        double *x, *xd, *yeq, *yin;
        ismpc_qp_info_t info, id;
        generate(&q, &g, 900u + (uint64_t)t);
        x = xcalloc((size_t)q.n, sizeof(double));
        xd = xcalloc((size_t)q.n, sizeof(double));
        yeq = xcalloc(2, sizeof(double));
        yin = xcalloc((size_t)q.prob.dims.min, sizeof(double));
        ck_assert_int_eq(ismpc_qps_solve(s.qp, &q.prob, x, yeq, yin, &info), ISMPC_OK);
        id = solve_dense(&q, xd, NULL, NULL);
        ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
        ck_assert_int_eq(id.status, ISMPC_QP_SOLVED);
        ck_assert(max_abs_diff(x, xd, q.n) <= 1e-8);
        assert_kkt(&q, x, yeq, yin, kkt_tol(&q));
        free(x);
        free(xd);
        free(yeq);
        free(yin);
        sqp_free(&q);
    }
    qps_close(&s);
}
END_TEST

START_TEST(test_working_set_of_size_n)
{
    /* C = 150, nf = 0, every ZMP row has lb = ub: the 300 rows fix all 300 variables, the working
     * set grows to n (its capacity, min(n, meq + min)); the answer is the dense one. */
    sqp_t q;
    gen_spec_t g = spec(150, 0, 0);
    ismpc_qp_info_t info;
    g.p_equal = 1.0;
    generate(&q, &g, 4711u);
    info = compare_with_dense(&q, "lb = ub everywhere");
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_int_eq(info.n_active, 300);
    sqp_free(&q);
}
END_TEST

/* ---------------------------------------------------------------------------------------------
 * Planted solutions
 * ------------------------------------------------------------------------------------------- */

/*
 * Take the rows of a generated problem, choose x*, n_active rows with a side and a multiplier of
 * the right sign, derive f = -(H x* + Aeq' yeq* + A' yin*) and bounds that are tight on the active
 * rows and slack (or infinite) elsewhere.
 */
static void plant(sqp_t *q, const gen_spec_t *g, int n_active, uint64_t seed)
{
    const int min = 2 * g->C + g->nf;
    rng_t r;
    int i, k, placed = 0;
    generate(q, g, seed);
    r.s = seed ^ 0xABCDEFu;
    for (i = 0; i < q->n; ++i)
        q->x_star[i] = rng_sym(&r);
    memset(q->yin_star, 0, (size_t)min * sizeof(double));
    while (placed < n_active) {
        i = rng_int(&r, min);
        if (q->yin_star[i] != 0.0)
            continue;
        q->yin_star[i] = (rng_int(&r, 2) ? 1.0 : -1.0) * (0.1 + rng_unit(&r));
        placed++;
    }
    for (i = 0; i < q->prob.dims.meq; ++i) {
        q->beq[i] = dense_row_dot(q->Aeq + (size_t)i * q->n, q->x_star, q->n);
        q->yeq_star[i] = rng_sym(&r);
    }
    for (i = 0; i < min; ++i) {
        const double v = dense_row_dot(q->A + (size_t)i * q->n, q->x_star, q->n);
        const double lo = rng_unit(&r) < 0.2 ? INFINITY : 0.05 + rng_unit(&r);
        const double hi = rng_unit(&r) < 0.2 ? INFINITY : 0.05 + rng_unit(&r);
        q->lb[i] = q->yin_star[i] < 0.0 ? v : v - lo;
        q->ub[i] = q->yin_star[i] > 0.0 ? v : v + hi;
    }
    for (i = 0; i < q->n; ++i) {
        double s = q->H[(size_t)i * q->n + i] * q->x_star[i];
        for (k = 0; k < q->prob.dims.meq; ++k)
            s += q->Aeq[(size_t)k * q->n + i] * q->yeq_star[k];
        for (k = 0; k < min; ++k)
            s += q->A[(size_t)k * q->n + i] * q->yin_star[k];
        q->f[i] = -s;
    }
}

START_TEST(test_random_planted)
{
    /* {C, nf, meq, n_active} */
    static const int cases[][4] = {{5, 0, 0, 4},   {5, 12, 2, 8},   {20, 12, 2, 20},
                                   {50, 0, 2, 30}, {50, 12, 2, 40}, {50, 12, 0, 60},
                                   {200, 12, 2, 60}};
    int c, t;
    for (c = 0; c < (int)(sizeof cases / sizeof cases[0]); ++c) {
        for (t = 0; t < 4; ++t) {
            const int C = cases[c][0], nf = cases[c][1], meq = cases[c][2], min = 2 * C + nf;
            gen_spec_t g = spec(C, nf, meq);
            sqp_t q;
            double *x = xcalloc((size_t)(2 * C + nf), sizeof(double));
            double *yeq = xcalloc(2, sizeof(double)), *yin = xcalloc((size_t)min, sizeof(double));
            ismpc_qp_info_t info;
            plant(&q, &g, cases[c][3], 5000u + 10u * (uint64_t)c + (uint64_t)t);
            info = solve_qps(&q, x, yeq, yin);
            ck_assert_msg(info.status == ISMPC_QP_SOLVED, "case %d seed %d: %s", c, t,
                          ismpc_qp_result_str(info.status));
            ck_assert_msg(max_abs_diff(x, q.x_star, q.n) <= 1e-8, "case %d seed %d: |x-x*| %.3e",
                          c, t, max_abs_diff(x, q.x_star, q.n));
            ck_assert_msg(max_abs_diff(yin, q.yin_star, min) <= 1e-7 * (1.0 + max_abs(q.f, q.n)),
                          "case %d seed %d: |y-y*| %.3e", c, t,
                          max_abs_diff(yin, q.yin_star, min));
            ck_assert(max_abs_diff(yeq, q.yeq_star, meq) <= 1e-7 * (1.0 + max_abs(q.f, q.n)));
            ck_assert_int_eq(info.n_active, cases[c][3]);
            assert_kkt(&q, x, yeq, yin, kkt_tol(&q));
            free(x);
            free(yeq);
            free(yin);
            sqp_free(&q);
        }
    }
}
END_TEST

/* ---------------------------------------------------------------------------------------------
 * Warm start
 * ------------------------------------------------------------------------------------------- */

static void perturb(sqp_t *q, rng_t *r, double size)
{
    int i;
    for (i = 0; i < q->n; ++i)
        q->f[i] += size * rng_sym(r);
    for (i = 0; i < q->prob.dims.min; ++i) {
        const double shift = size * rng_sym(r);
        q->lb[i] += shift;
        q->ub[i] += shift;
    }
}

START_TEST(test_warm_start_perturbed)
{
    /* Walks; solve, perturb f and the bounds by 1e-3 (as between two MPC ticks): the warm start
     * gives the cold answer. Iterations count the re-added rows (as in ismpc_qp), so the saving
     * is the cold start's wrong additions and their drops: fewer in total, never the re-adds.
     * A 1e-9 perturbation keeps the optimal working set: the warm start only re-adds it. */
    static const int cases[][2] = {{50, 12}, {120, 12}, {320, 12}};
    int c, t, warm_iters = 0, cold_iters = 0, tiny_warm = 0, tiny_cold = 0;
    for (c = 0; c < 3; ++c) {
        for (t = 0; t < 3; ++t) {
            sqp_t q;
            gen_spec_t g = walk_spec(cases[c][0], cases[c][1]);
            qps_solver_t warm, cold;
            ismpc_qps_settings_t cs = ismpc_qps_settings_default();
            ismpc_qp_info_t iw, ic;
            double *xw, *xc, *yw, *yeq;
            rng_t r;
            int stored;
            r.s = 31u * (uint64_t)c + (uint64_t)t;
            generate(&q, &g, 7000u + 10u * (uint64_t)c + (uint64_t)t);
            xw = xcalloc((size_t)q.n, sizeof(double));
            xc = xcalloc((size_t)q.n, sizeof(double));
            yw = xcalloc((size_t)q.prob.dims.min, sizeof(double));
            yeq = xcalloc(2, sizeof(double));
            cs.warm_start = 0;
            qps_open(&warm, &q.prob.dims, NULL);
            qps_open(&cold, &q.prob.dims, &cs);
            ck_assert_int_eq(ismpc_qps_solve(warm.qp, &q.prob, xw, yeq, yw, &iw), ISMPC_OK);
            ck_assert_int_eq(iw.status, ISMPC_QP_SOLVED);
            perturb(&q, &r, 1e-3);
            ck_assert_int_eq(ismpc_qps_solve(warm.qp, &q.prob, xw, yeq, yw, &iw), ISMPC_OK);
            ck_assert_int_eq(ismpc_qps_solve(cold.qp, &q.prob, xc, NULL, NULL, &ic), ISMPC_OK);
            ck_assert_int_eq(iw.status, ISMPC_QP_SOLVED);
            ck_assert_int_eq(ic.status, ISMPC_QP_SOLVED);
            ck_assert_msg(max_abs_diff(xw, xc, q.n) <= 1e-9, "warm/cold differ by %.3e",
                          max_abs_diff(xw, xc, q.n));
            assert_kkt(&q, xw, yeq, yw, kkt_tol(&q));
            warm_iters += iw.iterations;
            cold_iters += ic.iterations;

            stored = ismpc_qps_active_set(warm.qp, NULL, NULL, 0);
            perturb(&q, &r, 1e-9);
            ck_assert_int_eq(ismpc_qps_solve(warm.qp, &q.prob, xw, yeq, yw, &iw), ISMPC_OK);
            ck_assert_int_eq(ismpc_qps_solve(cold.qp, &q.prob, xc, NULL, NULL, &ic), ISMPC_OK);
            ck_assert_int_eq(iw.status, ISMPC_QP_SOLVED);
            ck_assert(max_abs_diff(xw, xc, q.n) <= 1e-9);
            ck_assert_int_eq(iw.iterations, 2 + stored);
            ck_assert_int_eq(iw.n_active, stored);
            ck_assert_int_le(iw.iterations, ic.iterations);
            tiny_warm += iw.iterations;
            tiny_cold += ic.iterations;
            free(xw);
            free(xc);
            free(yw);
            free(yeq);
            qps_close(&warm);
            qps_close(&cold);
            sqp_free(&q);
        }
    }
    ck_assert_msg(warm_iters < cold_iters, "warm %d vs cold %d iterations", warm_iters,
                  cold_iters);
    ck_assert_msg(tiny_warm < tiny_cold, "tiny: warm %d vs cold %d iterations",
                  tiny_warm, tiny_cold);
}
END_TEST

START_TEST(test_warm_start_shifted_and_garbage)
{
    /* a set shifted by one sample (ZMP rows 2 apart) with random wrong entries, rows beyond min,
     * duplicates and both sides of a row: the answer is the cold one */
    sqp_t q;
    gen_spec_t g = spec(80, 12, 2);
    qps_solver_t s;
    double *x0, *x, *yeq, *yin;
    ismpc_qp_info_t info;
    rng_t r;
    int rows[256], sides[256], t, k, n0, min;
    generate(&q, &g, 8080u);
    min = q.prob.dims.min;
    x0 = xcalloc((size_t)q.n, sizeof(double));
    x = xcalloc((size_t)q.n, sizeof(double));
    yeq = xcalloc(2, sizeof(double));
    yin = xcalloc((size_t)min, sizeof(double));
    qps_open(&s, &q.prob.dims, NULL);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &q.prob, x0, yeq, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    n0 = ismpc_qps_active_set(s.qp, rows, sides, 256);
    ck_assert_int_eq(n0, info.n_active);
    ck_assert_int_gt(n0, 3);
    for (k = 0; k < n0; ++k)
        ck_assert(sides[k] > 0 ? yin[rows[k]] >= 0.0 : yin[rows[k]] <= 0.0);

    /* invalid entries are refused */
    rows[0] = -1;
    ck_assert_int_eq(ismpc_qps_set_active_set(s.qp, rows, sides, 1), ISMPC_ERR_ARG);
    rows[0] = 0;
    sides[0] = 0;
    ck_assert_int_eq(ismpc_qps_set_active_set(s.qp, rows, sides, 1), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_set_active_set(s.qp, rows, sides, -1), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_set_active_set(s.qp, NULL, NULL, 3), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_set_active_set(NULL, rows, sides, 0), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_set_active_set(s.qp, rows, sides, 2 * g.C + 12 + 1),
                     ISMPC_ERR_DIMS); /* more than n = min(n, meq + min) */

    /* the exact optimal set: only its additions are needed */
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &q.prob, x, yeq, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_int_eq(info.iterations, 2 + info.n_active);
    ck_assert(max_abs_diff(x, x0, q.n) <= 1e-9);

    r.s = 99u;
    for (t = 0; t < 20; ++t) {
        int count = ismpc_qps_active_set(s.qp, rows, sides, 256);
        for (k = 0; k < count; ++k)
            if (rows[k] < 2 * g.C)
                rows[k] = (rows[k] + 2 * (1 + t % 3)) % (2 * g.C); /* later samples */
        for (; count < 40; ++count) {
            rows[count] = rng_int(&r, 5) == 0 ? min + rng_int(&r, 1000) : rng_int(&r, min);
            sides[count] = rng_int(&r, 2) ? 1 : -1;
            if (rng_int(&r, 6) == 0)
                rows[count] = rows[count - 1];
        }
        ck_assert_int_eq(ismpc_qps_set_active_set(s.qp, rows, sides, count), ISMPC_OK);
        ck_assert_int_eq(ismpc_qps_solve(s.qp, &q.prob, x, yeq, yin, &info), ISMPC_OK);
        ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
        ck_assert_msg(max_abs_diff(x, x0, q.n) <= 1e-9, "trial %d: %.3e", t,
                      max_abs_diff(x, x0, q.n));
        assert_kkt(&q, x, yeq, yin, kkt_tol(&q));
    }
    /* reset forgets the set */
    ismpc_qps_reset(s.qp);
    ck_assert_int_eq(ismpc_qps_active_set(s.qp, rows, sides, 256), 0);
    ismpc_qps_reset(NULL);
    ck_assert_int_eq(ismpc_qps_active_set(NULL, rows, sides, 1), 0);
    free(x0);
    free(x);
    free(yeq);
    free(yin);
    qps_close(&s);
    sqp_free(&q);
}
END_TEST

START_TEST(test_carried_factor_announcements)
{
    /* ismpc_qps_set_shift(): a true announcement (the same problem, shift 0) carries the whole
     * factor; false ones (shift 1 on the same problem, garbage rows, a wrong free-variable map)
     * are caught row by row. Every answer is the cold one. */
    sqp_t q;
    gen_spec_t g = spec(80, 12, 2);
    qps_solver_t s;
    double *x0, *x, *yeq, *yin;
    ismpc_qp_info_t info, cold;
    rng_t r;
    int rows[256], sides[256], new_row[256], free_map[12], t, k, n0, min;
    generate(&q, &g, 8081u);
    min = q.prob.dims.min;
    x0 = xcalloc((size_t)q.n, sizeof(double));
    x = xcalloc((size_t)q.n, sizeof(double));
    yeq = xcalloc(2, sizeof(double));
    yin = xcalloc((size_t)min, sizeof(double));
    qps_open(&s, &q.prob.dims, NULL);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &q.prob, x0, yeq, yin, &cold), ISMPC_OK);
    ck_assert_int_eq(cold.status, ISMPC_QP_SOLVED);
    n0 = ismpc_qps_active_set(s.qp, rows, sides, 256);
    ck_assert_int_gt(n0, 3);
    for (k = 0; k < 12; ++k)
        free_map[k] = k;

    /* bad arguments */
    ck_assert_int_eq(ismpc_qps_set_shift(NULL, 0, rows, n0, free_map, 12), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_set_shift(s.qp, -1, rows, n0, free_map, 12), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_set_shift(s.qp, 0, NULL, n0, free_map, 12), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_set_shift(s.qp, 0, rows, n0, NULL, 12), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_set_shift(s.qp, 0, rows, -1, free_map, 12), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_set_shift(s.qp, 0, rows, 2 * g.C + 13, free_map, 12),
                     ISMPC_ERR_DIMS);
    /* a count that is not the last working set's is ignored */
    ck_assert_int_eq(ismpc_qps_set_shift(s.qp, 0, rows, n0 - 1, free_map, 12), ISMPC_OK);

    /* true: the same problem again; only the two equalities are added */
    ck_assert_int_eq(ismpc_qps_set_active_set(s.qp, rows, sides, n0), ISMPC_OK);
    ck_assert_int_eq(ismpc_qps_set_shift(s.qp, 0, rows, n0, free_map, 12), ISMPC_OK);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &q.prob, x, yeq, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_int_eq(info.iterations, 2);
    ck_assert_msg(max_abs_diff(x, x0, q.n) <= 1e-9, "%.3e", max_abs_diff(x, x0, q.n));
    assert_kkt(&q, x, yeq, yin, kkt_tol(&q));

    r.s = 7u;
    for (t = 0; t < 12; ++t) {
        int count = ismpc_qps_active_set(s.qp, rows, sides, 256);
        for (k = 0; k < count; ++k)
            new_row[k] = t % 3 == 0 ? rng_int(&r, min + 2) - 1 : rows[k];
        for (k = 0; k < 12; ++k)
            free_map[k] = t % 3 == 2 ? (k + 1) % 12 : k;
        ck_assert_int_eq(ismpc_qps_set_active_set(s.qp, rows, sides, count), ISMPC_OK);
        ck_assert_int_eq(ismpc_qps_set_shift(s.qp, t % 3 == 1 ? 1 : 0, new_row, count, free_map,
                                             12), ISMPC_OK);
        ck_assert_int_eq(ismpc_qps_solve(s.qp, &q.prob, x, yeq, yin, &info), ISMPC_OK);
        ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
        ck_assert_msg(max_abs_diff(x, x0, q.n) <= 1e-9, "trial %d: %.3e", t,
                      max_abs_diff(x, x0, q.n));
        assert_kkt(&q, x, yeq, yin, kkt_tol(&q));
    }
    free(x0);
    free(x);
    free(yeq);
    free(yin);
    qps_close(&s);
    sqp_free(&q);
}
END_TEST

/* Solve @p q again on the same rows, announced as a shift of 0 from (rows, sides, n0), with the
 * iteration cap @p cap; the first equality's right-hand side moved by @p dbeq for this solve. */
static ismpc_qp_info_t solve_same_rows(qps_solver_t *s, sqp_t *q, const int *rows, const int *sides,
                                       int n0, int cap, double dbeq, double *x, double *yeq,
                                       double *yin)
{
    ismpc_qps_settings_t set = ismpc_qps_settings_default();
    ismpc_qp_info_t info;
    int free_map[64], k;
    for (k = 0; k < q->prob.dims.nf; ++k)
        free_map[k] = k;
    if (cap > 0)
        set.max_iterations = cap;
    q->beq[0] += dbeq;
    ck_assert_int_eq(ismpc_qps_set_settings(s->qp, &set), ISMPC_OK);
    ck_assert_int_eq(ismpc_qps_set_active_set(s->qp, rows, sides, n0), ISMPC_OK);
    ck_assert_int_eq(ismpc_qps_set_shift(s->qp, 0, rows, n0, free_map, q->prob.dims.nf), ISMPC_OK);
    ck_assert_int_eq(ismpc_qps_solve(s->qp, &q->prob, x, yeq, yin, &info), ISMPC_OK);
    q->beq[0] -= dbeq;
    set = ismpc_qps_settings_default();
    ck_assert_int_eq(ismpc_qps_set_settings(s->qp, &set), ISMPC_OK);
    return info;
}

START_TEST(test_kept_factor_survives_a_failed_solve)
{
    /* ismpc_qps_keep_factor() / ismpc_qps_restore_factor(): a solve of the same rows that fails
     * (other equality right-hand sides, an iteration cap of 3) leaves the carried factor unusable;
     * restored, the original problem is carried again (only the two equalities added) and solved
     * as before. */
    sqp_t q;
    gen_spec_t g = spec(80, 12, 2);
    qps_solver_t s;
    double *x0, *x, *yeq, *yin;
    ismpc_qp_info_t info;
    int rows[256], sides[256], n0;
    generate(&q, &g, 8081u);
    x0 = xcalloc((size_t)q.n, sizeof(double));
    x = xcalloc((size_t)q.n, sizeof(double));
    yeq = xcalloc(2, sizeof(double));
    yin = xcalloc((size_t)q.prob.dims.min, sizeof(double));
    qps_open(&s, &q.prob.dims, NULL);
    ck_assert_int_eq(ismpc_qps_restore_factor(s.qp), 0); /* nothing kept yet */
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &q.prob, x0, yeq, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    n0 = ismpc_qps_active_set(s.qp, rows, sides, 256);
    ck_assert_int_gt(n0, 3);

    /* without the copy: the failed solve's factor is not carried, the rows are added again */
    ismpc_qps_keep_factor(s.qp);
    info = solve_same_rows(&s, &q, rows, sides, n0, 3, 1.0, x, yeq, yin);
    ck_assert_int_eq(info.status, ISMPC_QP_ITERATION_LIMIT);
    info = solve_same_rows(&s, &q, rows, sides, n0, 0, 0.0, x, yeq, yin);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_int_gt(info.iterations, n0 / 2);
    /* that solve ended solved: the copy is gone */
    ck_assert_int_eq(ismpc_qps_restore_factor(s.qp), 0);

    /* with it: fail, restore, carry */
    ismpc_qps_keep_factor(s.qp);
    n0 = ismpc_qps_active_set(s.qp, rows, sides, 256);
    info = solve_same_rows(&s, &q, rows, sides, n0, 3, 1.0, x, yeq, yin);
    ck_assert_int_eq(info.status, ISMPC_QP_ITERATION_LIMIT);
    ck_assert_int_eq(ismpc_qps_restore_factor(s.qp), 1);
    info = solve_same_rows(&s, &q, rows, sides, n0, 0, 0.0, x, yeq, yin);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_int_eq(info.iterations, 2);
    ck_assert_msg(max_abs_diff(x, x0, q.n) <= 1e-9, "%.3e", max_abs_diff(x, x0, q.n));
    assert_kkt(&q, x, yeq, yin, kkt_tol(&q));
    ismpc_qps_keep_factor(NULL);
    ck_assert_int_eq(ismpc_qps_restore_factor(NULL), 0);
    free(x0);
    free(x);
    free(yeq);
    free(yin);
    qps_close(&s);
    sqp_free(&q);
}
END_TEST

/* ---------------------------------------------------------------------------------------------
 * Failure paths
 * ------------------------------------------------------------------------------------------- */

START_TEST(test_infeasible_ramp)
{
    /* C = 3, nf = 0, profiles p0 = (1, 1, 1), p1 = (0, 0, 1):
     *   row 0: r0_0 + r0_1 + r0_2 >= 1      (p0, len 3)
     *   row 1: 2 (r0_0 + r0_1) <= 0         (p0, len 2)
     *   row 2: r0_2 <= ub2                  (p1, len 3)
     * Row 0 - row 1 / 2 says r0_2 >= 1: with ub2 = 0.4 the three rows contradict each other
     * through the ramp although every pair is feasible; with ub2 = 1.4 the problem is feasible. */
    const double profile[] = {1, 1, 1, 0, 0, 1}, f[] = {0, 0, 0, 0, 0, 0};
    double lb[] = {1, -INFINITY, -INFINITY}, ub[] = {INFINITY, 0, 0.4};
    const ismpc_qps_row_t in[3] = {{3, 0, {1, 0}, 0, 0}, {2, 0, {2, 0}, 0, 0},
                                   {3, 1, {1, 0}, 0, 0}};
    ismpc_qps_problem_t p;
    ismpc_qps_dims_t d = {3, 0, 2, 0, 3, 0};
    qps_solver_t s;
    ismpc_qp_info_t info;
    double x[6];
    sqp_t q;
    memset(&p, 0, sizeof(p));
    p.dims = d;
    p.profile = profile;
    p.h_ramp = 1.0;
    p.f = f;
    p.in = in;
    p.lb = lb;
    p.ub = ub;
    qps_open(&s, &d, NULL);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &p, x, NULL, NULL, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_INFEASIBLE);
    ub[2] = 1.4;
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &p, x, NULL, NULL, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_double_eq_tol(x[2], 1.0, 1e-14); /* r0 = (0, 0, 1) */
    ck_assert_double_eq_tol(x[0] + x[1], 0.0, 1e-14);
    qps_close(&s);

    /* a random problem plus a copy of the ZMP x row of sample 20 whose lower bound is above the
     * row's upper bound: the dense solver agrees that it is infeasible */
    {
        gen_spec_t g = spec(30, 8, 2);
        ismpc_qps_row_t extra;
        double lo, hi = INFINITY;
        generate(&q, &g, 2024u);
        extra = q.in[2 * 19];
        lo = q.ub[2 * 19] + 0.01;
        sqp_append_rows(&q, &extra, &lo, &hi, 1);
        info = compare_with_dense(&q, "contradicting row");
        ck_assert_int_eq(info.status, ISMPC_QP_INFEASIBLE);
        sqp_free(&q);
    }
}
END_TEST

START_TEST(test_infeasible_zero_row_and_equalities)
{
    /* a zero row (len 0, no sparse part) with 0 outside [lb, ub]; an inequality against two
     * equalities */
    const double profile[] = {1}, h_free[] = {1}, f[] = {0, 0, 0};
    const int sp_idx[] = {0};
    const double sp_val[] = {1};
    const double beq[] = {1, 1}, lb_ok[] = {-1, -INFINITY}, ub_ok[] = {1, 10};
    const double lb_zero[] = {0.5, -INFINITY}, ub_zero[] = {1, 10};
    const double lb_eq[] = {-1, -INFINITY}, ub_eq[] = {1, 1.5};
    /* eq: r0_0 = 1, u0 = 1; in: zero row, r0_0 + u0 <= ub[1] (ramp + sparse) */
    const ismpc_qps_row_t eq[] = {{1, 0, {1, 0}, 0, 0}, {0, 0, {0, 0}, 0, 1}};
    const ismpc_qps_row_t in[] = {{0, 0, {3, 3}, 0, 0}, {1, 0, {1, 0}, 0, 1}};
    ismpc_qps_problem_t p;
    ismpc_qps_dims_t d = {1, 1, 1, 2, 2, 1};
    qps_solver_t s;
    ismpc_qp_info_t info;
    double x[3], yeq[2], yin[2];
    memset(&p, 0, sizeof(p));
    p.dims = d;
    p.profile = profile;
    p.h_ramp = 1.0;
    p.h_free = h_free;
    p.f = f;
    p.eq = eq;
    p.beq = beq;
    p.in = in;
    p.lb = lb_ok;
    p.ub = ub_ok;
    p.sp_idx = sp_idx;
    p.sp_val = sp_val;
    qps_open(&s, &d, NULL);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &p, x, yeq, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_double_eq_tol(x[0], 1.0, 1e-14);
    ck_assert_double_eq_tol(x[2], 1.0, 1e-14);
    ck_assert_double_eq_tol(yeq[0], -1.0, 1e-14);
    ck_assert_double_eq_tol(yeq[1], -1.0, 1e-14);
    p.lb = lb_zero;
    p.ub = ub_zero;
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &p, x, yeq, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_INFEASIBLE);
    p.lb = lb_eq;
    p.ub = ub_eq;
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &p, x, yeq, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_INFEASIBLE);
    qps_close(&s);
}
END_TEST

START_TEST(test_iteration_limit)
{
    /* test_hand_ramp needs two additions; allow one. The last iterate and its multipliers still
     * satisfy stationarity. */
    const double profile[] = {1, 1}, f[] = {-3, -3, 0, 0};
    const double lb[] = {-INFINITY, 1.5}, ub[] = {2, INFINITY};
    const ismpc_qps_row_t in[] = {{2, 0, {1, 0}, 0, 0}, {1, 0, {1, 0}, 0, 0}};
    ismpc_qps_problem_t p;
    ismpc_qps_dims_t d = {2, 0, 1, 0, 2, 0};
    ismpc_qps_settings_t set = ismpc_qps_settings_default();
    qps_solver_t s;
    ismpc_qp_info_t info;
    double x[4], yin[2];
    memset(&p, 0, sizeof(p));
    p.dims = d;
    p.profile = profile;
    p.h_ramp = 1.0;
    p.f = f;
    p.in = in;
    p.lb = lb;
    p.ub = ub;
    set.max_iterations = 1;
    qps_open(&s, &d, &set);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &p, x, NULL, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_ITERATION_LIMIT);
    ck_assert_int_eq(info.iterations, 1);
    ck_assert(info.max_violation > 0.4);
    ck_assert_double_eq_tol(x[0] - 3.0 + yin[0] + yin[1], 0.0, 1e-14);
    ck_assert_double_eq_tol(x[1] - 3.0 + yin[0], 0.0, 1e-14);
    /* the stored working set is the one reached: a warm start finishes the job */
    set.max_iterations = 2;
    ck_assert_int_eq(ismpc_qps_set_settings(s.qp, &set), ISMPC_OK);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &p, x, NULL, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_double_eq_tol(x[0], 1.5, 1e-14);
    /* cold with two is enough too */
    ismpc_qps_reset(s.qp);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &p, x, NULL, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_int_eq(info.iterations, 2);
    set.max_iterations = 0;
    ck_assert_int_eq(ismpc_qps_set_settings(s.qp, &set), ISMPC_ERR_PARAM);
    ck_assert_int_eq(ismpc_qps_set_settings(s.qp, NULL), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_set_settings(NULL, &set), ISMPC_ERR_ARG);
    qps_close(&s);
}
END_TEST

/* A clock that advances by one microsecond per reading. */
static double reading_clock_us(void *ctx)
{
    double *now = ctx;
    return (*now)++;
}

START_TEST(test_deadline)
{
    /* test_hand_ramp needs two additions. The clock is read once before the solve starts and once
     * before each working-set change: a deadline two readings on stops it after the first, with
     * the iterate of the iteration limit (stationary); without a deadline a warm start finishes. */
    const double profile[] = {1, 1}, f[] = {-3, -3, 0, 0};
    const double lb[] = {-INFINITY, 1.5}, ub[] = {2, INFINITY};
    const ismpc_qps_row_t in[] = {{2, 0, {1, 0}, 0, 0}, {1, 0, {1, 0}, 0, 0}};
    ismpc_qps_problem_t p;
    ismpc_qps_dims_t d = {2, 0, 1, 0, 2, 0};
    qps_solver_t s;
    ismpc_qp_info_t info;
    double x[4], yin[2], now = 0.0;
    memset(&p, 0, sizeof(p));
    p.dims = d;
    p.profile = profile;
    p.h_ramp = 1.0;
    p.f = f;
    p.in = in;
    p.lb = lb;
    p.ub = ub;
    qps_open(&s, &d, NULL);
    ismpc_qps_set_deadline(s.qp, reading_clock_us, &now, 2.0);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &p, x, NULL, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_TIME_LIMIT);
    ck_assert_int_eq(info.iterations, 1);
    ck_assert(info.max_violation > 0.4);
    ck_assert_double_eq_tol(x[0] - 3.0 + yin[0] + yin[1], 0.0, 1e-14);
    ck_assert_double_eq_tol(x[1] - 3.0 + yin[0], 0.0, 1e-14);
    /* stopped between two changes: the factor of the set reached can be carried, and a warm
     * start (no shift) goes on from there: one more change */
    ck_assert_int_eq(ismpc_qps_can_carry(s.qp), 1);
    ck_assert_int_eq(ismpc_qps_active_set(s.qp, NULL, NULL, 0), 1);
    {
        int rows[2], sides[2], newrow[2] = {0, 1};
        const int n_ws = ismpc_qps_active_set(s.qp, rows, sides, 2);
        newrow[0] = rows[0];
        ck_assert_int_eq(ismpc_qps_set_active_set(s.qp, rows, sides, n_ws), ISMPC_OK);
        ck_assert_int_eq(ismpc_qps_set_shift(s.qp, 0, newrow, n_ws, NULL, 0), ISMPC_OK);
    }
    ismpc_qps_set_deadline(s.qp, reading_clock_us, &now, INFINITY);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &p, x, NULL, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_int_eq(info.iterations, 1);
    ck_assert_double_eq_tol(x[0], 1.5, 1e-14);
    /* a deadline already passed: not a single change */
    ismpc_qps_reset(s.qp);
    ismpc_qps_set_deadline(s.qp, reading_clock_us, &now, now);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &p, x, NULL, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_TIME_LIMIT);
    ck_assert_int_eq(info.iterations, 0);
    /* no deadline (NULL clock, +inf, NaN): solved, and the clock is not read */
    ismpc_qps_set_deadline(s.qp, reading_clock_us, &now, INFINITY);
    now = 0.0;
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &p, x, NULL, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_double_eq_tol(x[0], 1.5, 1e-14);
    ck_assert_double_eq(now, 0.0);
    ismpc_qps_reset(s.qp);
    ismpc_qps_set_deadline(s.qp, reading_clock_us, &now, NAN);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &p, x, NULL, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_int_eq(info.iterations, 2);
    ismpc_qps_set_deadline(s.qp, NULL, NULL, 0.0);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &p, x, NULL, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_double_eq(now, 0.0);
    ismpc_qps_set_deadline(NULL, reading_clock_us, &now, 1.0); /* ignored */
    qps_close(&s);
}
END_TEST

START_TEST(test_iteration_limit_random)
{
    sqp_t q;
    gen_spec_t g = spec(50, 12, 2);
    ismpc_qps_settings_t set = ismpc_qps_settings_default();
    qps_solver_t s;
    double *x, *yeq, *yin;
    ismpc_qp_info_t info;
    ismpc_qp_kkt_t k;
    int cold;
    generate(&q, &g, 5151u);
    x = xcalloc((size_t)q.n, sizeof(double));
    yeq = xcalloc(2, sizeof(double));
    yin = xcalloc((size_t)q.prob.dims.min, sizeof(double));
    info = solve_qps(&q, x, yeq, yin);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    cold = info.iterations;
    ck_assert_int_gt(cold, 10);
    set.max_iterations = 10;
    qps_open(&s, &q.prob.dims, &set);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &q.prob, x, yeq, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_ITERATION_LIMIT);
    ck_assert_int_eq(info.iterations, 10);
    ck_assert_int_eq(ismpc_qp_kkt_residual(&q.dense, x, yeq, yin, &k), ISMPC_OK);
    ck_assert(k.stationarity <= 1e-10 * (1.0 + max_abs(q.f, q.n)));
    ck_assert(k.primal_in > 1e-6);
    /* a warm start resumes from the working set reached (re-adding it counts as iterations,
     * so the cap must leave room for that) and ends at the optimum */
    ck_assert_int_eq(ismpc_qps_active_set(s.qp, NULL, NULL, 0), info.n_active);
    set.max_iterations = 2 * cold;
    ck_assert_int_eq(ismpc_qps_set_settings(s.qp, &set), ISMPC_OK);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, &q.prob, x, yeq, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    assert_kkt(&q, x, yeq, yin, kkt_tol(&q));
    free(x);
    free(yeq);
    free(yin);
    qps_close(&s);
    sqp_free(&q);
}
END_TEST

/* ---------------------------------------------------------------------------------------------
 * Bad input, dimensions, arguments
 * ------------------------------------------------------------------------------------------- */

typedef struct {
    double profile[6], h_free[2], f[8], beq[1], lb[2], ub[2], sp_val[3];
    int sp_idx[3];
    ismpc_qps_row_t eq[1], in[2];
    ismpc_qps_problem_t p;
} small_t;

/* C = 3, nf = 2, 2 profiles, meq 1, min 2, nnz 3; solvable */
static void small_problem(small_t *s)
{
    int i;
    memset(s, 0, sizeof(*s));
    for (i = 0; i < 6; ++i)
        s->profile[i] = 1.0 + 0.1 * i;
    s->h_free[0] = 1.0;
    s->h_free[1] = 2.0;
    for (i = 0; i < 8; ++i)
        s->f[i] = 0.1 * (i - 3);
    s->beq[0] = 0.2;
    s->lb[0] = -0.1;
    s->ub[0] = 0.1;
    s->lb[1] = -INFINITY;
    s->ub[1] = 0.5;
    s->sp_idx[0] = 0;
    s->sp_idx[1] = 1;
    s->sp_idx[2] = 1;
    s->sp_val[0] = 1.0;
    s->sp_val[1] = -1.0;
    s->sp_val[2] = 0.5;
    s->eq[0].len = 3;
    s->eq[0].profile = 1;
    s->eq[0].c[0] = 1.0;
    s->eq[0].sp_begin = 0;
    s->eq[0].sp_count = 1;
    s->in[0].len = 2;
    s->in[0].profile = 0;
    s->in[0].c[0] = 0.5;
    s->in[0].c[1] = 0.5;
    s->in[0].sp_begin = 1;
    s->in[0].sp_count = 2;
    s->in[1].len = 0;
    s->in[1].sp_begin = 0;
    s->in[1].sp_count = 2;
    s->p.dims.C = 3;
    s->p.dims.nf = 2;
    s->p.dims.n_profiles = 2;
    s->p.dims.meq = 1;
    s->p.dims.min = 2;
    s->p.dims.nnz = 3;
    s->p.profile = s->profile;
    s->p.h_ramp = 1.5;
    s->p.h_free = s->h_free;
    s->p.f = s->f;
    s->p.eq = s->eq;
    s->p.beq = s->beq;
    s->p.in = s->in;
    s->p.lb = s->lb;
    s->p.ub = s->ub;
    s->p.sp_idx = s->sp_idx;
    s->p.sp_val = s->sp_val;
}

static void expect_error(ismpc_qps_t *qp, const small_t *s, ismpc_status rc)
{
    double x[8], H[64], Aeq[8], A[16];
    ismpc_qp_info_t info;
    int rows[4], sides[4], before = ismpc_qps_active_set(qp, rows, sides, 4);
    x[0] = 12345.0;
    ck_assert_int_eq(ismpc_qps_solve(qp, &s->p, x, NULL, NULL, &info), rc);
    ck_assert_int_eq(info.status, ISMPC_QP_BAD_INPUT);
    ck_assert_double_eq(x[0], 12345.0); /* untouched */
    ck_assert_int_eq(ismpc_qps_active_set(qp, rows, sides, 4), before);
    ck_assert_int_eq(ismpc_qps_expand(&s->p, H, Aeq, A), rc);
}

START_TEST(test_bad_input)
{
    small_t s;
    qps_solver_t w;
    double x[8], yeq[1], yin[2];
    ismpc_qp_info_t info;
    small_problem(&s);
    qps_open(&w, &s.p.dims, NULL);
    ck_assert_int_eq(ismpc_qps_solve(w.qp, &s.p, x, yeq, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_int_gt(info.n_active, 0);

#define BAD(stmt, restore, rc) \
    do {                       \
        stmt;                  \
        expect_error(w.qp, &s, rc); \
        restore;               \
    } while (0)
    BAD(s.f[2] = NAN, s.f[2] = 0.0, ISMPC_ERR_NUMERIC);
    BAD(s.f[7] = INFINITY, s.f[7] = 0.0, ISMPC_ERR_NUMERIC);
    BAD(s.profile[4] = NAN, s.profile[4] = 1.0, ISMPC_ERR_NUMERIC);
    BAD(s.p.h_ramp = 0.0, s.p.h_ramp = 1.5, ISMPC_ERR_NUMERIC);
    BAD(s.p.h_ramp = -1.0, s.p.h_ramp = 1.5, ISMPC_ERR_NUMERIC);
    BAD(s.p.h_ramp = INFINITY, s.p.h_ramp = 1.5, ISMPC_ERR_NUMERIC);
    BAD(s.h_free[1] = 0.0, s.h_free[1] = 2.0, ISMPC_ERR_NUMERIC);
    BAD(s.h_free[1] = NAN, s.h_free[1] = 2.0, ISMPC_ERR_NUMERIC);
    BAD(s.in[0].c[1] = NAN, s.in[0].c[1] = 0.5, ISMPC_ERR_NUMERIC);
    BAD(s.eq[0].c[0] = -INFINITY, s.eq[0].c[0] = 1.0, ISMPC_ERR_NUMERIC);
    BAD(s.beq[0] = NAN, s.beq[0] = 0.2, ISMPC_ERR_NUMERIC);
    BAD(s.sp_val[2] = NAN, s.sp_val[2] = 0.5, ISMPC_ERR_NUMERIC);
    BAD(s.lb[0] = NAN, s.lb[0] = -0.1, ISMPC_ERR_NUMERIC);
    BAD(s.ub[1] = NAN, s.ub[1] = 0.5, ISMPC_ERR_NUMERIC);
    BAD(s.lb[0] = 0.2, s.lb[0] = -0.1, ISMPC_ERR_NUMERIC); /* lb > ub */
    BAD(s.lb[1] = INFINITY, s.lb[1] = -INFINITY, ISMPC_ERR_NUMERIC);
    BAD(s.ub[0] = -INFINITY, s.ub[0] = 0.1, ISMPC_ERR_NUMERIC);
    BAD(s.in[0].len = 4, s.in[0].len = 2, ISMPC_ERR_ARG);
    BAD(s.in[0].len = -1, s.in[0].len = 2, ISMPC_ERR_ARG);
    BAD(s.in[0].profile = 2, s.in[0].profile = 0, ISMPC_ERR_ARG);
    BAD(s.eq[0].profile = -1, s.eq[0].profile = 1, ISMPC_ERR_ARG);
    BAD(s.sp_idx[1] = 2, s.sp_idx[1] = 1, ISMPC_ERR_ARG);
    BAD(s.sp_idx[1] = -1, s.sp_idx[1] = 1, ISMPC_ERR_ARG);
    BAD(s.in[0].sp_count = 3, s.in[0].sp_count = 2, ISMPC_ERR_ARG); /* beyond nnz */
    BAD(s.in[0].sp_begin = -1, s.in[0].sp_begin = 1, ISMPC_ERR_ARG);
    BAD(s.in[1].sp_count = -1, s.in[1].sp_count = 2, ISMPC_ERR_ARG);
    BAD(s.p.f = NULL, s.p.f = s.f, ISMPC_ERR_ARG);
    BAD(s.p.profile = NULL, s.p.profile = s.profile, ISMPC_ERR_ARG);
    BAD(s.p.h_free = NULL, s.p.h_free = s.h_free, ISMPC_ERR_ARG);
    BAD(s.p.in = NULL, s.p.in = s.in, ISMPC_ERR_ARG);
    BAD(s.p.ub = NULL, s.p.ub = s.ub, ISMPC_ERR_ARG);
    BAD(s.p.eq = NULL, s.p.eq = s.eq, ISMPC_ERR_ARG);
    BAD(s.p.sp_val = NULL, s.p.sp_val = s.sp_val, ISMPC_ERR_ARG);
    BAD(s.p.dims.C = -1, s.p.dims.C = 3, ISMPC_ERR_ARG);
    BAD(s.p.dims.nnz = -1, s.p.dims.nnz = 3, ISMPC_ERR_ARG);
#undef BAD
    /* a row's profile index is not read when len = 0, nor is the profile of an unused index */
    s.in[1].profile = 99;
    ck_assert_int_eq(ismpc_qps_solve(w.qp, &s.p, x, yeq, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    /* lb = ub is a row that may be active on either side */
    s.lb[0] = s.ub[0] = 0.05;
    ck_assert_int_eq(ismpc_qps_solve(w.qp, &s.p, x, yeq, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert(info.max_violation <= 1e-12);
    qps_close(&w);
}
END_TEST

START_TEST(test_dims_and_args)
{
    small_t s;
    ismpc_qps_dims_t d, bad;
    ismpc_qps_settings_t set = ismpc_qps_settings_default();
    ismpc_qps_t *qp = NULL;
    ismpc_qp_info_t info;
    double x[8];
    size_t size;
    unsigned char *mem;
    small_problem(&s);
    d = s.p.dims;
    size = ismpc_qps_work_size(&d);
    ck_assert_uint_gt(size, 0);
    mem = malloc(size + 1);
    ck_assert_ptr_nonnull(mem);

    ck_assert_uint_eq(ismpc_qps_work_size(NULL), 0);
    bad = d;
    bad.C = 0;
    bad.nf = 0;
    ck_assert_uint_eq(ismpc_qps_work_size(&bad), 0); /* n = 0 */
    bad = d;
    bad.min = -1;
    ck_assert_uint_eq(ismpc_qps_work_size(&bad), 0);
    bad = d;
    bad.n_profiles = ISMPC_QPS_MAX_PROFILES + 1;
    ck_assert_uint_eq(ismpc_qps_work_size(&bad), 0);
    bad = d;
    bad.C = (1 << 16) + 1;
    ck_assert_uint_eq(ismpc_qps_work_size(&bad), 0);
    ck_assert_int_eq(ismpc_qps_init(&qp, mem, size, &bad, NULL), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_init(NULL, mem, size, &d, NULL), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_init(&qp, NULL, size, &d, NULL), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_init(&qp, mem, size, NULL, NULL), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_init(&qp, mem, size - 1, &d, NULL), ISMPC_ERR_MEMORY);
    ck_assert_ptr_null(qp);
    set.feas_tol = 0.0;
    ck_assert_int_eq(ismpc_qps_init(&qp, mem, size, &d, &set), ISMPC_ERR_PARAM);
    set = ismpc_qps_settings_default();
    set.dep_tol = 1.0;
    ck_assert_int_eq(ismpc_qps_init(&qp, mem, size, &d, &set), ISMPC_ERR_PARAM);
    set = ismpc_qps_settings_default();
    set.warm_start = 2;
    ck_assert_int_eq(ismpc_qps_init(&qp, mem, size, &d, &set), ISMPC_ERR_PARAM);
    set = ismpc_qps_settings_default();
    ck_assert_int_eq(set.max_iterations, ISMPC_QP_DEFAULT_MAX_ITERATIONS);
    ck_assert_double_eq(set.feas_tol, ISMPC_QP_DEFAULT_FEAS_TOL);
    ck_assert_double_eq(set.dep_tol, ISMPC_QP_DEFAULT_DEP_TOL);
    ck_assert_int_eq(set.warm_start, 1);

    /* an odd address: the workspace aligns itself inside the block */
    ck_assert_int_eq(ismpc_qps_init(&qp, mem + 1, size, &d, &set), ISMPC_OK);
    ck_assert_ptr_nonnull(qp);
    ck_assert_int_eq(ismpc_qps_solve(qp, &s.p, x, NULL, NULL, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);

    /* every dimension beyond the workspace */
#define TOO_BIG(field)                                                                   \
    do {                                                                                 \
        s.p.dims.field++;                                                                \
        ck_assert_int_eq(ismpc_qps_solve(qp, &s.p, x, NULL, NULL, &info), ISMPC_ERR_DIMS); \
        ck_assert_int_eq(info.status, ISMPC_QP_BAD_INPUT);                              \
        s.p.dims.field--;                                                                \
    } while (0)
    TOO_BIG(C);
    TOO_BIG(nf);
    TOO_BIG(n_profiles);
    TOO_BIG(meq);
    TOO_BIG(min);
    TOO_BIG(nnz);
#undef TOO_BIG
    /* NULL arguments */
    ck_assert_int_eq(ismpc_qps_solve(NULL, &s.p, x, NULL, NULL, &info), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_solve(qp, NULL, x, NULL, NULL, &info), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_solve(qp, &s.p, NULL, NULL, NULL, &info), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qps_solve(qp, &s.p, x, NULL, NULL, NULL), ISMPC_ERR_ARG);
    /* smaller problems in the same workspace: nf = 0 and no sparse part, meq = 0, min = 0 */
    s.p.dims.nf = 0;
    s.p.dims.nnz = 0;
    s.in[0].sp_count = 0;
    s.in[1].sp_count = 0;
    s.eq[0].sp_count = 0;
    s.eq[0].sp_begin = 0;
    s.in[0].sp_begin = 0;
    ck_assert_int_eq(ismpc_qps_solve(qp, &s.p, x, NULL, NULL, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    s.p.dims.meq = 0;
    s.p.dims.min = 0;
    ck_assert_int_eq(ismpc_qps_solve(qp, &s.p, x, NULL, NULL, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_double_eq_tol(x[0], -s.f[0] / s.p.h_ramp, 1e-15);
    free(mem);
}
END_TEST

START_TEST(test_degenerate_vs_dense)
{
    /* lb = ub rows, copies of rows (dependent in the working set: scaled copies of rows without a
     * sparse part, plain copies with one side dropped otherwise, as the pool is shared), infinite
     * sides, nf = 0 and small C: both solvers agree */
    int t;
    for (t = 0; t < 12; ++t) {
        sqp_t q;
        gen_spec_t g = spec(4 + 6 * t, t % 3 == 0 ? 0 : 2 * (t % 4 + 1), t % 2 ? 2 : 0);
        ismpc_qps_row_t *rows;
        double *lo, *hi;
        int i, count;
        char what[64];
        g.p_equal = 0.1;
        g.push = 4.0;
        generate(&q, &g, 3300u + (uint64_t)t);
        count = q.prob.dims.min / 4;
        rows = xcalloc((size_t)count, sizeof(ismpc_qps_row_t));
        lo = xcalloc((size_t)count, sizeof(double));
        hi = xcalloc((size_t)count, sizeof(double));
        for (i = 0; i < count; ++i) {
            const int src = (4 * i + t) % q.prob.dims.min;
            const double sc = i % 2 ? 2.0 : -0.5;
            rows[i] = q.in[src];
            if (rows[i].sp_count == 0) {
                rows[i].c[0] *= sc;
                rows[i].c[1] *= sc;
                lo[i] = sc > 0.0 ? sc * q.lb[src] : sc * q.ub[src];
                hi[i] = sc > 0.0 ? sc * q.ub[src] : sc * q.lb[src];
            } else {
                lo[i] = q.lb[src];
                hi[i] = i % 3 ? q.ub[src] : INFINITY;
            }
        }
        sqp_append_rows(&q, rows, lo, hi, count);
        sprintf(what, "degenerate %d", t);
        compare_with_dense(&q, what);
        free(rows);
        free(lo);
        free(hi);
        sqp_free(&q);
    }
}
END_TEST

START_TEST(test_nearly_infeasible_vs_dense)
{
    /* A walk on fixed footsteps (nf = 0: the ZMP boxes move, nothing else does) and stability
     * rows asking for more and more: the working set grows to most of n with nearly dependent
     * rows before infeasibility shows. Same verdict as the dense solver; the same answer when
     * solvable. */
    static const double shift[] = {0.0, 4.0, 5.0, 6.0, 10.0};
    int t, k, infeasible = 0;
    for (t = 0; t < 2; ++t) {
        for (k = 0; k < (int)(sizeof shift / sizeof shift[0]); ++k) {
            sqp_t q;
            gen_spec_t g = walk_spec(t ? 160 : 60, 0);
            char what[64];
            g.fixed_steps = 6;
            generate(&q, &g, 6100u + (uint64_t)t);
            q.beq[0] += shift[k];
            q.beq[1] -= 0.5 * shift[k];
            sprintf(what, "C %d shift %g", g.C, shift[k]);
            infeasible += compare_with_dense(&q, what).status == ISMPC_QP_INFEASIBLE;
            sqp_free(&q);
        }
    }
    ck_assert_int_gt(infeasible, 2);
}
END_TEST

/* ---------------------------------------------------------------------------------------------
 * QPs built by the MPC
 * ------------------------------------------------------------------------------------------- */

typedef struct {
    long compared;
    int max_compare;
    double max_kkt_abs;   /* stationarity and primal residuals of the MPC's answers */
    double max_compl_rel; /* complementarity divided by the largest multiplier (1 at least) */
} mpc_ctx_t;

/* The KKT residuals of the MPC's answer at a solved tick, complementarity relative to the size of
 * the multipliers: |y_i| times the distance from the bound is what rounding leaves of an active
 * row, and the soft fallback's slack-weighted rows carry multipliers up to 1e9. */
static void kkt_of_tick(const ismpc_runner_t *r, const ismpc_runner_record_t *rec, mpc_ctx_t *ctx)
{
    const ismpc_mpc_t *m = ismpc_runner_mpc(r);
    const ismpc_qp_problem_t *dp = ismpc_mpc_last_qp(m);
    const double *x, *yeq, *yin;
    ismpc_qp_kkt_t kkt;
    double ymax = 1.0;
    int i;
    if (rec->mpc.qp.status != ISMPC_QP_SOLVED)
        return;
    ck_assert_int_eq(ismpc_mpc_last_solution(m, &x, &yeq, &yin), ISMPC_OK);
    ck_assert_int_eq(ismpc_qp_kkt_residual(dp, x, yeq, yin, &kkt), ISMPC_OK);
    for (i = 0; i < dp->dims.min; i++)
        ymax = fmax(ymax, fabs(yin[i]));
    for (i = 0; i < dp->dims.meq; i++)
        ymax = fmax(ymax, fabs(yeq[i]));
    ctx->max_kkt_abs = fmax(ctx->max_kkt_abs, fmax(kkt.stationarity, fmax(kkt.primal_eq, kkt.primal_in)));
    ctx->max_kkt_abs = fmax(ctx->max_kkt_abs, kkt.dual_sign);
    ctx->max_compl_rel = fmax(ctx->max_compl_rel, kkt.complementarity / ymax);
}

/* At ticks whose QP was not solved, used the fallback or every 100th: a cold structured solve of
 * the tick's QP and a dense solve of its expansion agree. */
static void compare_mpc_tick(const ismpc_runner_t *r, const ismpc_runner_record_t *rec, void *vctx)
{
    mpc_ctx_t *ctx = vctx;
    const ismpc_mpc_t *m = ismpc_runner_mpc(r);
    const ismpc_qps_problem_t *sp = ismpc_mpc_last_structured_qp(m);
    const ismpc_qp_problem_t *dp = ismpc_mpc_last_qp(m);
    qps_solver_t s;
    ismpc_qp_dims_t dd;
    ismpc_qp_info_t is, id;
    ismpc_qp_t *qp;
    double *x, *xd;
    void *mem;
    size_t size;
    kkt_of_tick(r, rec, ctx);
    if (ctx->compared >= ctx->max_compare
        || (rec->mpc.qp.status == ISMPC_QP_SOLVED && !rec->mpc.fallback && rec->tick % 100 != 0))
        return;
    ck_assert_ptr_nonnull(sp);
    ck_assert_ptr_nonnull(dp);
    x = xcalloc((size_t)dp->dims.n, sizeof(double));
    xd = xcalloc((size_t)dp->dims.n, sizeof(double));
    qps_open(&s, &sp->dims, NULL);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, sp, x, NULL, NULL, &is), ISMPC_OK);
    dd = dp->dims;
    size = ismpc_qp_work_size(&dd);
    mem = malloc(size);
    ck_assert_ptr_nonnull(mem);
    ck_assert_int_eq(ismpc_qp_init(&qp, mem, size, &dd, NULL), ISMPC_OK);
    ck_assert_int_eq(ismpc_qp_solve(qp, dp, xd, NULL, NULL, &id), ISMPC_OK);
    ck_assert_msg(is.status == id.status, "tick %ld: qps %s, dense %s", rec->tick,
                  ismpc_qp_result_str(is.status), ismpc_qp_result_str(id.status));
    if (is.status == ISMPC_QP_SOLVED)
        ck_assert_msg(max_abs_diff(x, xd, dp->dims.n) <= 1e-8 * (1.0 + max_abs(xd, dp->dims.n)),
                      "tick %ld: |x - x_dense| = %.3e", rec->tick, max_abs_diff(x, xd, dp->dims.n));
    ctx->compared++;
    free(mem);
    free(x);
    free(xd);
    qps_close(&s);
}

START_TEST(test_mpc_qps)
{
    /* HRP-4 pushed sideways with fixed footsteps (the QP becomes infeasible through a nearly
     * dependent working set of ~190 ZMP rows: multipliers run away unless the pivot is computed
     * from the residual), and Sim 3's truncated tail with the soft fallback (heavily weighted
     * slacks: large multipliers cancel in x unless refined). The runner solves with this solver;
     * every solved tick passes the KKT check on the dense expansion (tu_run) and the critical
     * ticks agree with the dense solver. */
    static const char *push =
        "robot = hrp4\nTc = 1.6\nTp = 3.2\nduration = 5\nbeta = inf\npush = 2.1 0 -40 0.1\n"
        "footstep = 0 -0.09 0 0\nfootstep = 0 0.09 0 0\n"
        "footstep = 0.1 -0.09 0 1.4\nfootstep = 0.2 0.09 0 1.9\nfootstep = 0.3 -0.09 0 2.4\n"
        "footstep = 0.4 0.09 0 2.9\nfootstep = 0.5 -0.09 0 3.4\nfootstep = 0.6 0.09 0 3.9\n"
        "footstep = 0.7 -0.09 0 4.4\n";
    ismpc_scenario_t *sc = malloc(sizeof *sc);
    mpc_ctx_t ctx = {0, 8, 0.0, 0.0};
    tu_run_t run;
    ck_assert_ptr_nonnull(sc);
    tu_parse_scenario(sc, push);
    sc->params.qp_solver = ISMPC_QP_SOLVER_STRUCTURED;
    tu_run(sc, &run, compare_mpc_tick, &ctx);
    ck_assert_int_eq(run.run_state, ISMPC_RUN_INFEASIBLE);
    ck_assert_msg(run.max_kkt < 1e-6, "kkt %g", run.max_kkt);
    ck_assert_int_gt(ctx.compared, 0);

    tu_load_scenario(sc, "sim3_truncated.scn");
    sc->params.qp_solver = ISMPC_QP_SOLVER_STRUCTURED;
    sc->params.fallback = ISMPC_FALLBACK_SOFT;
    ctx.compared = 0;
    ctx.max_compare = 12;
    ctx.max_kkt_abs = ctx.max_compl_rel = 0.0;
    tu_run(sc, &run, compare_mpc_tick, &ctx);
    ck_assert_int_gt(run.fallbacks, 10);
    ck_assert_msg(ctx.max_kkt_abs < 1e-6 && ctx.max_compl_rel < 1e-13,
                  "kkt: stationarity/primal %g, complementarity %g of the largest multiplier",
                  ctx.max_kkt_abs, ctx.max_compl_rel);
    ck_assert_int_eq(ctx.compared, 12);
    free(sc);
}
END_TEST

/* Every tick of a gait run (footstep variables entering and leaving, the factor carried through
 * the time shift): the MPC's warm answer equals a cold solve of the same QP. */
static void compare_cold_tick(const ismpc_runner_t *r, const ismpc_runner_record_t *rec, void *vctx)
{
    mpc_ctx_t *ctx = vctx;
    const ismpc_mpc_t *m = ismpc_runner_mpc(r);
    const ismpc_qps_problem_t *sp = ismpc_mpc_last_structured_qp(m);
    const double *xw, *yeq, *yin;
    qps_solver_t s;
    ismpc_qps_settings_t set = ismpc_qps_settings_default();
    ismpc_qp_info_t is;
    double *x;
    if (rec->mpc.qp.status != ISMPC_QP_SOLVED || rec->mpc.fallback)
        return;
    ck_assert_int_eq(ismpc_mpc_last_solution(m, &xw, &yeq, &yin), ISMPC_OK);
    x = xcalloc((size_t)(2 * sp->dims.C + sp->dims.nf), sizeof(double));
    set.warm_start = 0;
    qps_open(&s, &sp->dims, &set);
    ck_assert_int_eq(ismpc_qps_solve(s.qp, sp, x, NULL, NULL, &is), ISMPC_OK);
    ck_assert_int_eq(is.status, ISMPC_QP_SOLVED);
    ck_assert_msg(max_abs_diff(x, xw, 2 * sp->dims.C + sp->dims.nf) <= 1e-10,
                  "tick %ld: |x_warm - x_cold| = %.3e", rec->tick,
                  max_abs_diff(x, xw, 2 * sp->dims.C + sp->dims.nf));
    ctx->compared++;
    free(x);
    qps_close(&s);
}

START_TEST(test_mpc_carried_equals_cold)
{
    ismpc_scenario_t *sc = malloc(sizeof *sc);
    mpc_ctx_t ctx = {0, 0, 0.0, 0.0};
    tu_run_t run;
    ck_assert_ptr_nonnull(sc);
    tu_load_scenario(sc, "hrp4_speedup.scn");
    sc->params.qp_solver = ISMPC_QP_SOLVER_STRUCTURED;
    sc->params.delta = 0.005;
    sc->duration = 2.6; /* the end of the initial double support and two footsteps entering */
    tu_run(sc, &run, compare_cold_tick, &ctx);
    ck_assert_int_eq(run.run_state, ISMPC_RUN_DONE);
    ck_assert_int_gt(ctx.compared, 500);
    free(sc);
}
END_TEST

static Suite *qps_suite(void)
{
    Suite *s = suite_create("qps");
    TCase *hand = tcase_create("hand");
    TCase *rnd = tcase_create("random");
    TCase *warm = tcase_create("warm");
    TCase *fail = tcase_create("failure");
    TCase *mpc = tcase_create("mpc");

    tcase_add_test(hand, test_expand_hand);
    tcase_add_test(hand, test_hand_ramp);
    tcase_add_test(hand, test_hand_free_only);
    suite_add_tcase(s, hand);

    tcase_set_timeout(rnd, 120);
    tcase_add_test(rnd, test_random_vs_dense);
    tcase_add_test(rnd, test_smaller_than_workspace);
    tcase_add_test(rnd, test_working_set_of_size_n);
    tcase_add_test(rnd, test_random_planted);
    tcase_add_test(rnd, test_degenerate_vs_dense);
    tcase_add_test(rnd, test_nearly_infeasible_vs_dense);
    suite_add_tcase(s, rnd);

    tcase_set_timeout(warm, 120);
    tcase_add_test(warm, test_warm_start_perturbed);
    tcase_add_test(warm, test_warm_start_shifted_and_garbage);
    tcase_add_test(warm, test_carried_factor_announcements);
    tcase_add_test(warm, test_kept_factor_survives_a_failed_solve);
    suite_add_tcase(s, warm);

    tcase_add_test(fail, test_infeasible_ramp);
    tcase_add_test(fail, test_infeasible_zero_row_and_equalities);
    tcase_add_test(fail, test_iteration_limit);
    tcase_add_test(fail, test_deadline);
    tcase_add_test(fail, test_iteration_limit_random);
    tcase_add_test(fail, test_bad_input);
    tcase_add_test(fail, test_dims_and_args);
    suite_add_tcase(s, fail);

    tcase_set_timeout(mpc, 120);
    tcase_add_test(mpc, test_mpc_qps);
    tcase_add_test(mpc, test_mpc_carried_equals_cold);
    suite_add_tcase(s, mpc);
    return s;
}

int main(void)
{
    return tu_run_suite(qps_suite());
}
