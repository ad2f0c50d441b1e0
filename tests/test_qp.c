/*
 * Unit tests for the dense dual active-set QP solver (lib/ismpc_qp.c).
 *
 * Hand-checked small cases, random QPs whose solution is planted by construction (choose x*, the
 * active set and the multipliers, derive f and the bounds), failure paths, warm start, and the
 * KKT-residual function. Every solution is also checked with ismpc_qp_kkt_residual().
 * One test also round-trips a QP through the text format of daemons/common/ismpc_qp_file.h (needs
 * _POSIX_C_SOURCE for mkstemp, which the build defines for the tool-support library).
 */
#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc_qp.h"
#include "ismpc_test_util.h"
#include "ismpc_qp_check.h"
#include "ismpc_qp_file.h"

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

/* uniform in [0, 1) */
static double rng_unit(rng_t *r)
{
    return (double)(rng_next(r) >> 11) * (1.0 / 9007199254740992.0);
}

/* uniform in [-1, 1) */
static double rng_sym(rng_t *r)
{
    return 2.0 * rng_unit(r) - 1.0;
}

static int rng_int(rng_t *r, int bound)
{
    return (int)(rng_next(r) % (uint64_t)bound);
}

/* A solver workspace in heap memory (the test owns the allocation, the solver does not). */
typedef struct {
    void *mem;
    ismpc_qp_t *qp;
} solver_t;

static void solver_open(solver_t *s, int n, int meq, int min, const ismpc_qp_settings_t *set)
{
    ismpc_qp_dims_t d;
    size_t size;
    d.n = n;
    d.meq = meq;
    d.min = min;
    size = ismpc_qp_work_size(&d);
    ck_assert_uint_gt(size, 0);
    s->mem = malloc(size);
    ck_assert_ptr_nonnull(s->mem);
    ck_assert_int_eq(ismpc_qp_init(&s->qp, s->mem, size, &d, set), ISMPC_OK);
}

static void solver_close(solver_t *s)
{
    free(s->mem);
    s->mem = NULL;
    s->qp = NULL;
}

static double max_abs_diff(const double *a, const double *b, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n; ++i) {
        double v = fabs(a[i] - b[i]);
        m = v > m ? v : m;
    }
    return m;
}

static double max_abs(const double *a, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n; ++i) {
        m = fabs(a[i]) > m ? fabs(a[i]) : m;
    }
    return m;
}

/* Solve with a fresh workspace and default settings; returns the info. */
static ismpc_qp_info_t solve_fresh(const ismpc_qp_problem_t *p, double *x, double *yeq,
                                   double *yin)
{
    solver_t s;
    ismpc_qp_info_t info;
    solver_open(&s, p->dims.n, p->dims.meq, p->dims.min, NULL);
    ck_assert_int_eq(ismpc_qp_solve(s.qp, p, x, yeq, yin, &info), ISMPC_OK);
    solver_close(&s);
    return info;
}

static void assert_kkt(const ismpc_qp_problem_t *p, const double *x, const double *yeq,
                       const double *yin, double tol)
{
    ismpc_qp_kkt_t k;
    ck_assert_int_eq(ismpc_qp_kkt_residual(p, x, yeq, yin, &k), ISMPC_OK);
    ck_assert_msg(k.max <= tol, "KKT residual %.3e > %.3e (stat %.2e eq %.2e in %.2e sign %.2e "
                  "compl %.2e)", k.max, tol, k.stationarity, k.primal_eq, k.primal_in,
                  k.dual_sign, k.complementarity);
}

static ismpc_qp_problem_t make_problem(int n, int meq, int min, const double *H, const double *f,
                                       const double *Aeq, const double *beq, const double *A,
                                       const double *lb, const double *ub)
{
    ismpc_qp_problem_t p;
    p.dims.n = n;
    p.dims.meq = meq;
    p.dims.min = min;
    p.H = H;
    p.f = f;
    p.Aeq = Aeq;
    p.beq = beq;
    p.A = A;
    p.lb = lb;
    p.ub = ub;
    return p;
}

/* ---------------------------------------------------------------------------------------------
 * Planted random QPs
 * ------------------------------------------------------------------------------------------- */

typedef struct {
    int n, meq, min;
    int n_active;    /* rows active with a nonzero multiplier */
    int n_weak;      /* rows active with a zero multiplier (weakly active) */
    int n_dup;       /* active rows duplicated (same bound): dependent working set */
    double p_inf;    /* probability that a slack side is infinite */
    double h_shift;  /* H = M M'/n + h_shift I */
} plant_spec_t;

typedef struct {
    ismpc_qp_problem_t prob;
    double *H, *f, *Aeq, *beq, *A, *lb, *ub;
    double *x_star, *yeq_star, *yin_star;
    int unique_duals; /* no degeneracy: multipliers are unique and can be compared */
} plant_t;

static void plant_free(plant_t *q)
{
    free(q->H);
    free(q->f);
    free(q->Aeq);
    free(q->beq);
    free(q->A);
    free(q->lb);
    free(q->ub);
    free(q->x_star);
    free(q->yeq_star);
    free(q->yin_star);
}

static double *alloc_d(int count)
{
    double *p = calloc((size_t)(count > 0 ? count : 1), sizeof(double));
    ck_assert_ptr_nonnull(p);
    return p;
}

/*
 * Build a QP whose solution is known: pick x*, active rows and sides, multipliers with the right
 * signs (y > 0 at the upper bound, y < 0 at the lower one), set the bounds so that the active rows
 * are tight and the others slack, and f = -(H x* + Aeq' yeq* + A' y*).
 */
static void plant(plant_t *q, const plant_spec_t *sp, uint64_t seed)
{
    rng_t r;
    int n = sp->n, meq = sp->meq, min = sp->min, i, j, k;
    double *M;
    int *role; /* 0 slack, 1 active, 2 weak, 3 duplicate of an earlier row */
    r.s = seed;
    ck_assert_int_le(sp->n_active + sp->n_weak + sp->n_dup, min);
    q->H = alloc_d(n * n);
    q->f = alloc_d(n);
    q->Aeq = alloc_d(meq * n);
    q->beq = alloc_d(meq);
    q->A = alloc_d(min * n);
    q->lb = alloc_d(min);
    q->ub = alloc_d(min);
    q->x_star = alloc_d(n);
    q->yeq_star = alloc_d(meq);
    q->yin_star = alloc_d(min);
    M = alloc_d(n * n);
    role = calloc((size_t)min + 1, sizeof(int));
    ck_assert_ptr_nonnull(role);

    for (i = 0; i < n * n; ++i) {
        M[i] = rng_sym(&r);
    }
    for (i = 0; i < n; ++i) {
        for (j = 0; j <= i; ++j) {
            double s = 0.0;
            for (k = 0; k < n; ++k) {
                s += M[i * n + k] * M[j * n + k];
            }
            s /= n;
            if (i == j) {
                s += sp->h_shift;
            }
            q->H[i * n + j] = s;
            q->H[j * n + i] = s;
        }
        q->x_star[i] = rng_sym(&r);
    }
    for (i = 0; i < meq * n; ++i) {
        q->Aeq[i] = rng_sym(&r);
    }
    for (i = 0; i < meq; ++i) {
        double s = 0.0;
        for (k = 0; k < n; ++k) {
            s += q->Aeq[i * n + k] * q->x_star[k];
        }
        q->beq[i] = s;
        q->yeq_star[i] = rng_sym(&r);
    }
    for (i = 0; i < min * n; ++i) {
        q->A[i] = rng_sym(&r);
    }
    /* choose roles on distinct random rows */
    for (k = 0; k < sp->n_active + sp->n_weak + sp->n_dup; ++k) {
        do {
            i = rng_int(&r, min);
        } while (role[i] != 0);
        role[i] = k < sp->n_active ? 1 : (k < sp->n_active + sp->n_weak ? 2 : 3);
    }
    /* duplicates copy an active or weak row (need at least one) */
    for (i = 0; i < min; ++i) {
        if (role[i] == 3) {
            int src;
            do {
                src = rng_int(&r, min);
            } while (role[src] != 1 && role[src] != 2);
            memcpy(q->A + (size_t)i * n, q->A + (size_t)src * n, (size_t)n * sizeof(double));
            /* scaled copy: the same hyperplane, a different row norm */
            for (k = 0; k < n; ++k) {
                q->A[i * n + k] *= 2.0;
            }
        }
    }
    for (i = 0; i < min; ++i) {
        double ax = 0.0;
        for (k = 0; k < n; ++k) {
            ax += q->A[i * n + k] * q->x_star[k];
        }
        if (role[i] == 0) {
            q->lb[i] = rng_unit(&r) < sp->p_inf ? -INFINITY : ax - (0.05 + rng_unit(&r));
            q->ub[i] = rng_unit(&r) < sp->p_inf ? INFINITY : ax + (0.05 + rng_unit(&r));
            q->yin_star[i] = 0.0;
        } else {
            int upper = rng_unit(&r) < 0.5;
            double other = rng_unit(&r) < sp->p_inf ? INFINITY : 0.05 + rng_unit(&r);
            double mag = role[i] == 1 ? 0.1 + rng_unit(&r) : 0.0;
            if (upper) {
                q->ub[i] = ax;
                q->lb[i] = ax - other;
                q->yin_star[i] = mag;
            } else {
                q->lb[i] = ax;
                q->ub[i] = ax + other;
                q->yin_star[i] = -mag;
            }
        }
    }
    /* f = -(H x* + Aeq' yeq* + A' yin*) */
    for (i = 0; i < n; ++i) {
        double s = 0.0;
        for (k = 0; k < n; ++k) {
            s += q->H[i * n + k] * q->x_star[k];
        }
        for (k = 0; k < meq; ++k) {
            s += q->Aeq[k * n + i] * q->yeq_star[k];
        }
        for (k = 0; k < min; ++k) {
            s += q->A[k * n + i] * q->yin_star[k];
        }
        q->f[i] = -s;
    }
    q->unique_duals = sp->n_weak == 0 && sp->n_dup == 0 && sp->n_active + meq <= n;
    q->prob = make_problem(n, meq, min, q->H, q->f, q->Aeq, q->beq, q->A, q->lb, q->ub);
    free(M);
    free(role);
}

static double objective_at(const ismpc_qp_problem_t *p, const double *x)
{
    int n = p->dims.n, i, j;
    double o = 0.0;
    for (i = 0; i < n; ++i) {
        double hx = 0.0;
        for (j = 0; j < n; ++j) {
            hx += p->H[i * n + j] * x[j];
        }
        o += x[i] * (0.5 * hx + p->f[i]);
    }
    return o;
}

/* Solve a planted QP and check x, the objective, the KKT residuals (and the multipliers). */
static void check_planted(const plant_spec_t *sp, uint64_t seed)
{
    plant_t q;
    double *x, *yeq, *yin;
    ismpc_qp_info_t info;
    double xs, fs, obj_star, tol;
    plant(&q, sp, seed);
    x = alloc_d(sp->n);
    yeq = alloc_d(sp->meq);
    yin = alloc_d(sp->min);
    info = solve_fresh(&q.prob, x, yeq, yin);
    /* the QP-file check (tools/ismpc_qp_file.h) accepts whatever the solver solves */
    {
        char err[256] = "";
        ck_assert_msg(ismpc_qp_check_problem(&q.prob, err, sizeof(err)) == ISMPC_OK,
                      "seed %llu: %s", (unsigned long long)seed, err);
    }
    ck_assert_msg(info.status == ISMPC_QP_SOLVED, "seed %llu n %d: status %s",
                  (unsigned long long)seed, sp->n, ismpc_qp_result_str(info.status));
    xs = max_abs(q.x_star, sp->n);
    ck_assert_msg(max_abs_diff(x, q.x_star, sp->n) <= 1e-8 * (1.0 + xs),
                  "seed %llu n %d: |x - x*| = %.3e", (unsigned long long)seed, sp->n,
                  max_abs_diff(x, q.x_star, sp->n));
    obj_star = objective_at(&q.prob, q.x_star);
    ck_assert_msg(fabs(info.objective - obj_star) <= 1e-8 * (1.0 + fabs(obj_star)),
                  "objective %.17g vs %.17g", info.objective, obj_star);
    fs = max_abs(q.f, sp->n);
    tol = 1e-8 * (1.0 + fs);
    assert_kkt(&q.prob, x, yeq, yin, tol);
    ck_assert(info.max_violation <= 1e-8 * (1.0 + xs));
    if (q.unique_duals) {
        ck_assert_msg(max_abs_diff(yin, q.yin_star, sp->min) <= 1e-7 * (1.0 + fs),
                      "seed %llu: |y - y*| = %.3e", (unsigned long long)seed,
                      max_abs_diff(yin, q.yin_star, sp->min));
        ck_assert(max_abs_diff(yeq, q.yeq_star, sp->meq) <= 1e-7 * (1.0 + fs));
        ck_assert_int_eq(info.n_active, sp->n_active);
    }
    free(x);
    free(yeq);
    free(yin);
    plant_free(&q);
}

/* ---------------------------------------------------------------------------------------------
 * Hand-checked cases
 * ------------------------------------------------------------------------------------------- */

START_TEST(test_unconstrained)
{
    /* H = diag(2, 4), f = (-2, -4): H x = -f gives x = (1, 1), objective 1/2(2+4) - 6 = -3 */
    const double H[] = {2, 0, 0, 4}, f[] = {-2, -4};
    ismpc_qp_problem_t p = make_problem(2, 0, 0, H, f, NULL, NULL, NULL, NULL, NULL);
    double x[2];
    ismpc_qp_info_t info = solve_fresh(&p, x, NULL, NULL);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_double_eq_tol(x[0], 1.0, 1e-14);
    ck_assert_double_eq_tol(x[1], 1.0, 1e-14);
    ck_assert_double_eq_tol(info.objective, -3.0, 1e-14);
    ck_assert_int_eq(info.iterations, 0);
    ck_assert_int_eq(info.n_active, 0);
    assert_kkt(&p, x, NULL, NULL, 1e-14);
}
END_TEST

START_TEST(test_equality_only)
{
    /* min x1^2 + x2^2 s.t. x1 + x2 = 2: x = (1, 1); 2 x + y (1,1) = 0 -> y = -2; objective 2 */
    const double H[] = {2, 0, 0, 2}, f[] = {0, 0}, Aeq[] = {1, 1}, beq[] = {2};
    ismpc_qp_problem_t p = make_problem(2, 1, 0, H, f, Aeq, beq, NULL, NULL, NULL);
    double x[2], yeq[1];
    ismpc_qp_info_t info = solve_fresh(&p, x, yeq, NULL);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_double_eq_tol(x[0], 1.0, 1e-14);
    ck_assert_double_eq_tol(x[1], 1.0, 1e-14);
    ck_assert_double_eq_tol(yeq[0], -2.0, 1e-14);
    ck_assert_double_eq_tol(info.objective, 2.0, 1e-14);
    ck_assert_int_eq(info.n_active, 0);
    assert_kkt(&p, x, yeq, NULL, 1e-14);
}
END_TEST

START_TEST(test_dependent_equalities)
{
    /* x1 + x2 = 2 given twice (second scaled by 3): consistent, the copy is skipped. Same answer
     * as test_equality_only; the multipliers may be split but must satisfy the KKT conditions. */
    const double H[] = {2, 0, 0, 2}, f[] = {0, 0}, Aeq[] = {1, 1, 3, 3}, beq[] = {2, 6};
    ismpc_qp_problem_t p = make_problem(2, 2, 0, H, f, Aeq, beq, NULL, NULL, NULL);
    double x[2], yeq[2];
    ismpc_qp_info_t info = solve_fresh(&p, x, yeq, NULL);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_double_eq_tol(x[0], 1.0, 1e-14);
    ck_assert_double_eq_tol(x[1], 1.0, 1e-14);
    assert_kkt(&p, x, yeq, NULL, 1e-13);
}
END_TEST

START_TEST(test_bounds_only)
{
    /* H = I, f = (-3, 0, 2), -1 <= x_i <= 1: x = clamp(-f) = (1, 0, -1).
     * y = -(x + f) = (2, 0, -1): row 0 at its upper bound (y > 0), row 2 at its lower bound.
     * objective = 1/2 (1 + 0 + 1) + (-3 + 0 - 2) = -4 */
    const double H[] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, f[] = {-3, 0, 2};
    const double A[] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, lb[] = {-1, -1, -1}, ub[] = {1, 1, 1};
    ismpc_qp_problem_t p = make_problem(3, 0, 3, H, f, NULL, NULL, A, lb, ub);
    double x[3], yin[3];
    int rows[3], sides[3], na;
    solver_t s;
    ismpc_qp_info_t info;
    solver_open(&s, 3, 0, 3, NULL);
    ck_assert_int_eq(ismpc_qp_solve(s.qp, &p, x, NULL, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_double_eq_tol(x[0], 1.0, 1e-14);
    ck_assert_double_eq_tol(x[1], 0.0, 1e-14);
    ck_assert_double_eq_tol(x[2], -1.0, 1e-14);
    ck_assert_double_eq_tol(yin[0], 2.0, 1e-14);
    ck_assert_double_eq_tol(yin[1], 0.0, 1e-14);
    ck_assert_double_eq_tol(yin[2], -1.0, 1e-14);
    ck_assert_double_eq_tol(info.objective, -4.0, 1e-14);
    ck_assert_int_eq(info.n_active, 2);
    ck_assert_int_eq(info.iterations, 2);
    assert_kkt(&p, x, NULL, yin, 1e-14);
    /* the working set reports rows 0 (upper) and 2 (lower), in the order they were added */
    na = ismpc_qp_active_set(s.qp, rows, sides, 3);
    ck_assert_int_eq(na, 2);
    ck_assert_int_eq(rows[0], 0);
    ck_assert_int_eq(sides[0], 1);
    ck_assert_int_eq(rows[1], 2);
    ck_assert_int_eq(sides[1], -1);
    ck_assert_int_eq(ismpc_qp_active_set(s.qp, rows, sides, 1), 2);
    solver_close(&s);
}
END_TEST

START_TEST(test_single_inequality)
{
    /* min (x1-1)^2 + (x2-2)^2  (H = 2I, f = (-2, -4)) s.t. x1 + x2 <= 1.
     * Projection of (1, 2) onto x1 + x2 = 1: (1,2) - (3-1)/2 (1,1) = (0, 1).
     * H x + f + y a = (-2, -2) + y (1, 1) = 0 -> y = 2 > 0 (upper). objective = 1 + 1 - 5 = -3 */
    const double H[] = {2, 0, 0, 2}, f[] = {-2, -4}, A[] = {1, 1};
    const double lb[] = {-INFINITY}, ub[] = {1};
    ismpc_qp_problem_t p = make_problem(2, 0, 1, H, f, NULL, NULL, A, lb, ub);
    double x[2], yin[1];
    ismpc_qp_info_t info = solve_fresh(&p, x, NULL, yin);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_double_eq_tol(x[0], 0.0, 1e-14);
    ck_assert_double_eq_tol(x[1], 1.0, 1e-14);
    ck_assert_double_eq_tol(yin[0], 2.0, 1e-14);
    ck_assert_double_eq_tol(info.objective, -3.0, 1e-14);
    assert_kkt(&p, x, NULL, yin, 1e-14);
}
END_TEST

START_TEST(test_equality_and_inequality)
{
    /* H = I, f = 0, x1 + x2 + x3 = 3, x1 <= 0.5. Without the bound x = (1,1,1); with it
     * x1 = 0.5 and x2 = x3 = 1.25. Stationarity: x2 + yeq = 0 -> yeq = -1.25;
     * x1 + yeq + yin = 0 -> yin = 0.75 (upper). objective = 1/2 (0.25 + 2 * 1.5625) = 1.6875 */
    const double H[] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, f[] = {0, 0, 0};
    const double Aeq[] = {1, 1, 1}, beq[] = {3}, A[] = {1, 0, 0}, lb[] = {-INFINITY}, ub[] = {0.5};
    ismpc_qp_problem_t p = make_problem(3, 1, 1, H, f, Aeq, beq, A, lb, ub);
    double x[3], yeq[1], yin[1];
    ismpc_qp_info_t info = solve_fresh(&p, x, yeq, yin);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_double_eq_tol(x[0], 0.5, 1e-14);
    ck_assert_double_eq_tol(x[1], 1.25, 1e-14);
    ck_assert_double_eq_tol(x[2], 1.25, 1e-14);
    ck_assert_double_eq_tol(yeq[0], -1.25, 1e-14);
    ck_assert_double_eq_tol(yin[0], 0.75, 1e-14);
    ck_assert_double_eq_tol(info.objective, 1.6875, 1e-14);
    ck_assert_int_eq(info.n_active, 1);
    assert_kkt(&p, x, yeq, yin, 1e-14);
}
END_TEST

START_TEST(test_equal_bounds_row)
{
    /* H = I, f = (-2, 0): unconstrained x = (2, 0). Row x1 - x2 with lb = ub = 1 (an equality
     * written as a two-sided row): x = (2,0) - ((2-1)/2)(1,-1) = (1.5, 0.5);
     * x + f + y (1,-1) = (-0.5, 0.5) + y (1, -1) = 0 -> y = 0.5 > 0 (reported as upper) */
    const double H[] = {1, 0, 0, 1}, f[] = {-2, 0}, A[] = {1, -1}, lb[] = {1}, ub[] = {1};
    ismpc_qp_problem_t p = make_problem(2, 0, 1, H, f, NULL, NULL, A, lb, ub);
    double x[2], yin[1];
    ismpc_qp_info_t info = solve_fresh(&p, x, NULL, yin);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_double_eq_tol(x[0], 1.5, 1e-14);
    ck_assert_double_eq_tol(x[1], 0.5, 1e-14);
    ck_assert_double_eq_tol(yin[0], 0.5, 1e-14);
    assert_kkt(&p, x, NULL, yin, 1e-14);
}
END_TEST

START_TEST(test_drop_needed)
{
    /* H = diag(1, 100), f = 0 (unconstrained x = 0); rows r0: x1 >= 1, r1: x1 + x2 >= 1.2.
     * Scaled violations at 0: r0 1, r1 1.2/sqrt2 = 0.85, so r0 goes in first: x = (1, 0).
     * r1 alone is the answer: x = lam H^{-1} (1,1) = lam (1, 0.01), lam 1.01 = 1.2, so
     * x = (1.2/1.01, 0.012/1.01), with x1 > 1: adding r1 releases r0 (one drop).
     * y1 = -x1 (lower side), y0 = 0; objective = 1/2 lam^2 1.01 = 0.6 lam.
     * Working-set changes: add r0, drop r0, add r1 = 3. */
    const double H[] = {1, 0, 0, 100}, f[] = {0, 0}, A[] = {1, 0, 1, 1};
    const double lb[] = {1, 1.2}, ub[] = {INFINITY, INFINITY};
    const double lam = 1.2 / 1.01;
    ismpc_qp_problem_t p = make_problem(2, 0, 2, H, f, NULL, NULL, A, lb, ub);
    double x[2], yin[2];
    ismpc_qp_info_t info = solve_fresh(&p, x, NULL, yin);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_double_eq_tol(x[0], lam, 1e-14);
    ck_assert_double_eq_tol(x[1], 0.01 * lam, 1e-14);
    ck_assert_double_eq_tol(yin[0], 0.0, 1e-14);
    ck_assert_double_eq_tol(yin[1], -lam, 1e-14);
    ck_assert_double_eq_tol(info.objective, 0.6 * lam, 1e-14);
    ck_assert_int_eq(info.iterations, 3);
    ck_assert_int_eq(info.n_active, 1);
    assert_kkt(&p, x, NULL, yin, 1e-13);
}
END_TEST

/* ---------------------------------------------------------------------------------------------
 * Random planted QPs
 * ------------------------------------------------------------------------------------------- */

START_TEST(test_random_planted)
{
    int t;
    for (t = 0; t < 60; ++t) {
        rng_t r;
        plant_spec_t sp;
        r.s = 1000u + (uint64_t)t;
        sp.n = 2 + rng_int(&r, 59);
        sp.meq = 0;
        sp.min = sp.n + rng_int(&r, 3 * sp.n);
        sp.n_active = rng_int(&r, sp.n + 1);
        sp.n_weak = 0;
        sp.n_dup = 0;
        sp.p_inf = 0.3;
        sp.h_shift = 0.1 + rng_unit(&r);
        check_planted(&sp, 77u + (uint64_t)t);
    }
}
END_TEST

START_TEST(test_random_planted_equalities)
{
    int t;
    for (t = 0; t < 40; ++t) {
        rng_t r;
        plant_spec_t sp;
        r.s = 2000u + (uint64_t)t;
        sp.n = 4 + rng_int(&r, 57);
        sp.meq = 1 + rng_int(&r, 3);
        sp.min = 2 * sp.n + rng_int(&r, sp.n);
        sp.n_active = rng_int(&r, sp.n - sp.meq + 1);
        sp.n_weak = 0;
        sp.n_dup = 0;
        sp.p_inf = 0.2;
        sp.h_shift = 0.05 + rng_unit(&r);
        check_planted(&sp, 300u + (uint64_t)t);
    }
}
END_TEST

START_TEST(test_random_planted_degenerate)
{
    int t;
    for (t = 0; t < 40; ++t) {
        rng_t r;
        plant_spec_t sp;
        r.s = 3000u + (uint64_t)t;
        sp.n = 3 + rng_int(&r, 58);
        sp.meq = rng_int(&r, 3);
        sp.min = 3 * sp.n;
        sp.n_active = rng_int(&r, (sp.n - sp.meq) / 2 + 1);
        sp.n_weak = 1 + rng_int(&r, (sp.n - sp.meq) / 2 + 1);
        sp.n_dup = sp.n_active + sp.n_weak > 0 ? rng_int(&r, 4) : 0;
        sp.p_inf = 0.3;
        sp.h_shift = 0.1 + rng_unit(&r);
        check_planted(&sp, 500u + (uint64_t)t);
    }
}
END_TEST

START_TEST(test_random_more_active_than_n)
{
    /* More rows tight at x* than variables: the extra ones have zero multipliers, so the
     * working set can never hold them all; x* is still the unique optimum (H > 0). */
    int t;
    for (t = 0; t < 20; ++t) {
        plant_spec_t sp;
        sp.n = 5 + t;
        sp.meq = t % 3;
        sp.min = 4 * sp.n;
        sp.n_active = (sp.n - sp.meq) / 2;
        sp.n_weak = sp.n + 3;
        sp.n_dup = 2;
        sp.p_inf = 0.1;
        sp.h_shift = 0.5;
        check_planted(&sp, 700u + (uint64_t)t);
    }
}
END_TEST

START_TEST(test_random_large)
{
    plant_spec_t sp;
    sp.n = 60;
    sp.meq = 2;
    sp.min = 240;
    sp.n_active = 45;
    sp.n_weak = 3;
    sp.n_dup = 0;
    sp.p_inf = 0.2;
    sp.h_shift = 0.01; /* worse conditioned */
    check_planted(&sp, 9001u);
    sp.n_weak = 0;
    sp.n_active = 58; /* 60 rows in the working set: J2 empty */
    check_planted(&sp, 9002u);
}
END_TEST

START_TEST(test_smaller_than_workspace)
{
    /* one workspace sized for 60 x 2 x 240 solves smaller problems, each checked */
    solver_t s;
    int t;
    solver_open(&s, 60, 2, 240, NULL);
    for (t = 0; t < 10; ++t) {
        plant_t q;
        plant_spec_t sp;
        double x[60], yeq[2], yin[240];
        ismpc_qp_info_t info;
        sp.n = 3 + 5 * t;
        sp.meq = t % 3;
        sp.min = 2 * sp.n;
        sp.n_active = sp.n / 2;
        sp.n_weak = 0;
        sp.n_dup = 0;
        sp.p_inf = 0.2;
        sp.h_shift = 0.3;
        plant(&q, &sp, 42u + (uint64_t)t);
        ck_assert_int_eq(ismpc_qp_solve(s.qp, &q.prob, x, yeq, yin, &info), ISMPC_OK);
        ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
        ck_assert(max_abs_diff(x, q.x_star, sp.n) <= 1e-8 * (1.0 + max_abs(q.x_star, sp.n)));
        assert_kkt(&q.prob, x, yeq, yin, 1e-8 * (1.0 + max_abs(q.f, sp.n)));
        plant_free(&q);
    }
    solver_close(&s);
}
END_TEST

/* ---------------------------------------------------------------------------------------------
 * Infeasible problems, iteration limit
 * ------------------------------------------------------------------------------------------- */

START_TEST(test_infeasible_two_rows)
{
    /* x1 + x2 >= 2 and x1 + x2 <= 1 (two rows) */
    const double H[] = {1, 0, 0, 1}, f[] = {0, 0}, A[] = {1, 1, 1, 1};
    const double lb[] = {2, -INFINITY}, ub[] = {INFINITY, 1};
    ismpc_qp_problem_t p = make_problem(2, 0, 2, H, f, NULL, NULL, A, lb, ub);
    double x[2];
    ismpc_qp_info_t info = solve_fresh(&p, x, NULL, NULL);
    ck_assert_int_eq(info.status, ISMPC_QP_INFEASIBLE);
    ck_assert(info.max_violation > 0.5);
}
END_TEST

START_TEST(test_infeasible_box_and_row)
{
    /* 0 <= x_i <= 1 and x1 + x2 + x3 >= 3.5: needs a drop sequence before infeasibility shows */
    const double H[] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, f[] = {1, -1, 0};
    const double A[] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
    const double lb[] = {0, 0, 0, 3.5}, ub[] = {1, 1, 1, INFINITY};
    ismpc_qp_problem_t p = make_problem(3, 0, 4, H, f, NULL, NULL, A, lb, ub);
    double x[3];
    ismpc_qp_info_t info = solve_fresh(&p, x, NULL, NULL);
    ck_assert_int_eq(info.status, ISMPC_QP_INFEASIBLE);
}
END_TEST

START_TEST(test_infeasible_equalities)
{
    /* x1 + x2 = 1 and 2 x1 + 2 x2 = 3 */
    const double H[] = {1, 0, 0, 1}, f[] = {0, 0}, Aeq[] = {1, 1, 2, 2}, beq[] = {1, 3};
    ismpc_qp_problem_t p = make_problem(2, 2, 0, H, f, Aeq, beq, NULL, NULL, NULL);
    double x[2];
    ismpc_qp_info_t info = solve_fresh(&p, x, NULL, NULL);
    ck_assert_int_eq(info.status, ISMPC_QP_INFEASIBLE);
}
END_TEST

START_TEST(test_infeasible_ineq_vs_eq)
{
    /* x1 = 1, x2 = 1 (equalities) and x1 + x2 <= 1 */
    const double H[] = {1, 0, 0, 1}, f[] = {0, 0}, Aeq[] = {1, 0, 0, 1}, beq[] = {1, 1};
    const double A[] = {1, 1}, lb[] = {-INFINITY}, ub[] = {1};
    ismpc_qp_problem_t p = make_problem(2, 2, 1, H, f, Aeq, beq, A, lb, ub);
    double x[2];
    ismpc_qp_info_t info = solve_fresh(&p, x, NULL, NULL);
    ck_assert_int_eq(info.status, ISMPC_QP_INFEASIBLE);
}
END_TEST

START_TEST(test_zero_row)
{
    /* a zero row with 0 in [lb, ub] is harmless; with 1 <= 0 x it is infeasible */
    const double H[] = {1, 0, 0, 1}, f[] = {-1, 0}, A[] = {0, 0};
    const double lb_ok[] = {-1}, ub_ok[] = {1}, lb_bad[] = {1}, ub_bad[] = {2};
    ismpc_qp_problem_t p = make_problem(2, 0, 1, H, f, NULL, NULL, A, lb_ok, ub_ok);
    double x[2];
    ismpc_qp_info_t info = solve_fresh(&p, x, NULL, NULL);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_double_eq_tol(x[0], 1.0, 1e-14);
    p.lb = lb_bad;
    p.ub = ub_bad;
    info = solve_fresh(&p, x, NULL, NULL);
    ck_assert_int_eq(info.status, ISMPC_QP_INFEASIBLE);
}
END_TEST

START_TEST(test_infeasible_random)
{
    /* a planted QP plus a row contradicting an active one: the sum of two active rows pushed
     * beyond what their bounds allow */
    plant_t q;
    plant_spec_t sp;
    double *A2, *lb2, *ub2, x[30];
    ismpc_qp_problem_t p;
    ismpc_qp_info_t info;
    int n = 30, k;
    sp.n = n;
    sp.meq = 1;
    sp.min = 60;
    sp.n_active = 10;
    sp.n_weak = 0;
    sp.n_dup = 0;
    sp.p_inf = 0.0;
    sp.h_shift = 0.3;
    plant(&q, &sp, 4242u);
    A2 = alloc_d((sp.min + 1) * n);
    lb2 = alloc_d(sp.min + 1);
    ub2 = alloc_d(sp.min + 1);
    memcpy(A2, q.A, (size_t)sp.min * n * sizeof(double));
    memcpy(lb2, q.lb, (size_t)sp.min * sizeof(double));
    memcpy(ub2, q.ub, (size_t)sp.min * sizeof(double));
    /* extra row = row0 + row1; its value is at most ub0 + ub1, demand more */
    for (k = 0; k < n; ++k) {
        A2[sp.min * n + k] = q.A[k] + q.A[n + k];
    }
    lb2[sp.min] = q.ub[0] + q.ub[1] + 0.1;
    ub2[sp.min] = INFINITY;
    p = q.prob;
    p.dims.min = sp.min + 1;
    p.A = A2;
    p.lb = lb2;
    p.ub = ub2;
    info = solve_fresh(&p, x, NULL, NULL);
    ck_assert_int_eq(info.status, ISMPC_QP_INFEASIBLE);
    free(A2);
    free(lb2);
    free(ub2);
    plant_free(&q);
}
END_TEST

START_TEST(test_iteration_limit)
{
    /* test_bounds_only needs two additions; allow one */
    const double H[] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, f[] = {-3, 0, 2};
    const double A[] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, lb[] = {-1, -1, -1}, ub[] = {1, 1, 1};
    ismpc_qp_problem_t p = make_problem(3, 0, 3, H, f, NULL, NULL, A, lb, ub);
    ismpc_qp_settings_t set = ismpc_qp_settings_default();
    solver_t s;
    double x[3];
    ismpc_qp_info_t info;
    set.max_iterations = 1;
    solver_open(&s, 3, 0, 3, &set);
    ck_assert_int_eq(ismpc_qp_solve(s.qp, &p, x, NULL, NULL, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_ITERATION_LIMIT);
    ck_assert_int_eq(info.iterations, 1);
    ck_assert(info.max_violation > 0.5);
    /* two are enough */
    set.max_iterations = 2;
    ck_assert_int_eq(ismpc_qp_set_settings(s.qp, &set), ISMPC_OK);
    ismpc_qp_reset(s.qp);
    ck_assert_int_eq(ismpc_qp_solve(s.qp, &p, x, NULL, NULL, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    solver_close(&s);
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
    /* test_bounds_only needs two additions; the clock is read before each working-set change, so a
     * deadline one reading on stops the solve after the first */
    const double H[] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, f[] = {-3, 0, 2};
    const double A[] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, lb[] = {-1, -1, -1}, ub[] = {1, 1, 1};
    ismpc_qp_problem_t p = make_problem(3, 0, 3, H, f, NULL, NULL, A, lb, ub);
    solver_t s;
    double x[3], now = 0.0;
    ismpc_qp_info_t info;
    solver_open(&s, 3, 0, 3, NULL);
    ismpc_qp_set_deadline(s.qp, reading_clock_us, &now, 1.0);
    ck_assert_int_eq(ismpc_qp_solve(s.qp, &p, x, NULL, NULL, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_TIME_LIMIT);
    ck_assert_int_eq(info.iterations, 1);
    ck_assert(info.max_violation > 0.5);
    /* no deadline: solved, the clock is not read */
    ismpc_qp_set_deadline(s.qp, reading_clock_us, &now, INFINITY);
    ismpc_qp_reset(s.qp);
    now = 0.0;
    ck_assert_int_eq(ismpc_qp_solve(s.qp, &p, x, NULL, NULL, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_int_eq(info.iterations, 2);
    ck_assert_double_eq(now, 0.0);
    ismpc_qp_set_deadline(NULL, reading_clock_us, &now, 1.0); /* ignored */
    solver_close(&s);
}
END_TEST

START_TEST(test_iteration_limit_random)
{
    plant_t q;
    plant_spec_t sp;
    ismpc_qp_settings_t set = ismpc_qp_settings_default();
    solver_t s;
    double x[40];
    ismpc_qp_info_t info;
    sp.n = 40;
    sp.meq = 2;
    sp.min = 80;
    sp.n_active = 20;
    sp.n_weak = 0;
    sp.n_dup = 0;
    sp.p_inf = 0.2;
    sp.h_shift = 0.2;
    plant(&q, &sp, 5151u);
    set.max_iterations = 10;
    solver_open(&s, 40, 2, 80, &set);
    ck_assert_int_eq(ismpc_qp_solve(s.qp, &q.prob, x, NULL, NULL, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_ITERATION_LIMIT);
    ck_assert_int_eq(info.iterations, 10);
    solver_close(&s);
    plant_free(&q);
}
END_TEST

/* ---------------------------------------------------------------------------------------------
 * Bad input, dimensions, arguments
 * ------------------------------------------------------------------------------------------- */

/* The solver rejects @p p, and ismpc_qp_check_problem() says why in words containing @p why. */
static void expect_bad_input(const ismpc_qp_problem_t *p, const char *why)
{
    solver_t s;
    double x[3];
    ismpc_qp_info_t info;
    char err[256] = "";
    solver_open(&s, 3, 1, 3, NULL);
    ck_assert_int_eq(ismpc_qp_solve(s.qp, p, x, NULL, NULL, &info), ISMPC_ERR_NUMERIC);
    ck_assert_int_eq(info.status, ISMPC_QP_BAD_INPUT);
    solver_close(&s);
    ck_assert_int_eq(ismpc_qp_check_problem(p, err, sizeof(err)), ISMPC_ERR_NUMERIC);
    ck_assert_msg(strstr(err, why) != NULL, "expected '%s' in '%s'", why, err);
}

START_TEST(test_bad_input)
{
    double H[] = {2, 0, 0, 0, 2, 0, 0, 0, 2}, f[] = {1, 1, 1};
    double Aeq[] = {1, 1, 1}, beq[] = {1};
    double A[] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, lb[] = {-1, -1, -1}, ub[] = {1, 1, 1};
    ismpc_qp_problem_t p = make_problem(3, 1, 3, H, f, Aeq, beq, A, lb, ub);
    char err[256];

    ck_assert_int_eq(ismpc_qp_check_problem(&p, err, sizeof(err)), ISMPC_OK);
    H[4] = NAN;
    expect_bad_input(&p, "H row 2, column 2 is nan");
    H[4] = INFINITY;
    expect_bad_input(&p, "H row 2, column 2 is inf");
    H[4] = 2;
    f[1] = NAN;
    expect_bad_input(&p, "f entry 2 is nan");
    f[1] = 1;
    Aeq[2] = INFINITY;
    expect_bad_input(&p, "Aeq row 1, column 3 is inf");
    Aeq[2] = 1;
    beq[0] = NAN;
    expect_bad_input(&p, "beq entry 1 is nan");
    beq[0] = 1;
    A[8] = NAN;
    expect_bad_input(&p, "A row 3, column 3 is nan");
    A[8] = 1;
    lb[1] = NAN;
    expect_bad_input(&p, "lb entry 2 is nan");
    lb[1] = -1;
    ub[2] = NAN;
    expect_bad_input(&p, "ub entry 3 is nan");
    ub[2] = -2; /* lb > ub */
    expect_bad_input(&p, "row 3 of A (a bound on x3) has lb -1 > ub -2");
    ub[2] = 1;
    lb[0] = INFINITY; /* no x satisfies a x >= +inf */
    expect_bad_input(&p, "lb entry 1 is inf");
    lb[0] = -1;
    ub[0] = -INFINITY;
    expect_bad_input(&p, "ub entry 1 is -inf");
    ub[0] = 1;
    H[0] = -1; /* indefinite */
    expect_bad_input(&p, "H is not positive definite: row 1, column 1 is -1");
    H[0] = 0; /* semidefinite */
    expect_bad_input(&p, "H is not positive definite: row 1, column 1 is 0");
    H[0] = 2;
    H[1] = H[3] = 2; /* [2 2; 2 2] block: singular */
    expect_bad_input(&p, "the leading 2 x 2 block of H is singular");
    H[1] = H[3] = 3; /* [2 3; 3 2] block: indefinite */
    expect_bad_input(&p, "fails at row 2, pivot -2.49999");
    H[1] = H[3] = 0;

    /* an asymmetric H: the solver reads the lower triangle and solves; the check refuses */
    H[5] = 0.5;
    ck_assert_int_eq(ismpc_qp_check_problem(&p, err, sizeof(err)), ISMPC_ERR_NUMERIC);
    ck_assert_str_eq(err, "H is not symmetric: row 2, column 3 is 0.5 but row 3, column 2 is 0");
    H[5] = ISMPC_QP_CHECK_SYM_TOL; /* within the tolerance (relative to sqrt(H22 H33) = 2) */
    ck_assert_int_eq(ismpc_qp_check_problem(&p, err, sizeof(err)), ISMPC_OK);
    H[5] = 0;
    p.H = NULL;
    ck_assert_int_eq(ismpc_qp_check_problem(&p, err, sizeof(err)), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qp_check_problem(NULL, NULL, 0), ISMPC_ERR_ARG);
}
END_TEST

START_TEST(test_dims_and_args)
{
    const double H[] = {1, 0, 0, 1}, f[] = {0, 0}, A[] = {1, 0, 0, 1, 1, 1};
    const double lb[] = {0, 0, 0}, ub[] = {1, 1, 1};
    ismpc_qp_problem_t p = make_problem(2, 0, 3, H, f, NULL, NULL, A, lb, ub);
    ismpc_qp_dims_t d = {2, 0, 2};
    ismpc_qp_settings_t set = ismpc_qp_settings_default();
    ismpc_qp_info_t info;
    ismpc_qp_t *qp = NULL;
    double x[2], y[3];
    size_t size = ismpc_qp_work_size(&d);
    unsigned char *mem = malloc(size + 1);
    ck_assert_ptr_nonnull(mem);

    /* invalid dims and arguments to work_size / init */
    {
        ismpc_qp_dims_t bad = {0, 0, 0};
        ck_assert_uint_eq(ismpc_qp_work_size(&bad), 0);
        bad.n = 2;
        bad.min = -1;
        ck_assert_uint_eq(ismpc_qp_work_size(&bad), 0);
        ck_assert_uint_eq(ismpc_qp_work_size(NULL), 0);
        ck_assert_int_eq(ismpc_qp_init(&qp, mem, size, &bad, NULL), ISMPC_ERR_ARG);
    }
    ck_assert_int_eq(ismpc_qp_init(NULL, mem, size, &d, NULL), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qp_init(&qp, NULL, size, &d, NULL), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qp_init(&qp, mem, size - 1, &d, NULL), ISMPC_ERR_MEMORY);
    set.feas_tol = 0.0;
    ck_assert_int_eq(ismpc_qp_init(&qp, mem, size, &d, &set), ISMPC_ERR_PARAM);
    set = ismpc_qp_settings_default();
    set.max_iterations = 0;
    ck_assert_int_eq(ismpc_qp_init(&qp, mem, size, &d, &set), ISMPC_ERR_PARAM);
    set = ismpc_qp_settings_default();
    set.dep_tol = NAN;
    ck_assert_int_eq(ismpc_qp_init(&qp, mem, size, &d, &set), ISMPC_ERR_PARAM);
    set = ismpc_qp_settings_default();
    set.warm_start = 2;
    ck_assert_int_eq(ismpc_qp_init(&qp, mem, size, &d, &set), ISMPC_ERR_PARAM);
    set = ismpc_qp_settings_default();

    /* an odd address: the workspace aligns itself inside the block */
    ck_assert_int_eq(ismpc_qp_init(&qp, mem + 1, size, &d, &set), ISMPC_OK);
    ck_assert_ptr_nonnull(qp);
    ck_assert_int_eq(ismpc_qp_set_settings(qp, NULL), ISMPC_ERR_ARG);
    set.feas_tol = -1.0;
    ck_assert_int_eq(ismpc_qp_set_settings(qp, &set), ISMPC_ERR_PARAM);
    set = ismpc_qp_settings_default();

    /* min = 3 > 2 */
    ck_assert_int_eq(ismpc_qp_solve(qp, &p, x, NULL, y, &info), ISMPC_ERR_DIMS);
    p.dims.min = 2;
    ck_assert_int_eq(ismpc_qp_solve(qp, &p, x, NULL, y, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    p.dims.meq = 1; /* equality rows beyond the workspace */
    ck_assert_int_eq(ismpc_qp_solve(qp, &p, x, NULL, y, &info), ISMPC_ERR_DIMS);
    p.dims.meq = 0;
    p.dims.n = 3;
    ck_assert_int_eq(ismpc_qp_solve(qp, &p, x, NULL, y, &info), ISMPC_ERR_DIMS);
    p.dims.n = 0;
    ck_assert_int_eq(ismpc_qp_solve(qp, &p, x, NULL, y, &info), ISMPC_ERR_ARG);
    p.dims.n = 2;

    /* NULL pointers */
    ck_assert_int_eq(ismpc_qp_solve(NULL, &p, x, NULL, y, &info), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qp_solve(qp, NULL, x, NULL, y, &info), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qp_solve(qp, &p, NULL, NULL, y, &info), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qp_solve(qp, &p, x, NULL, y, NULL), ISMPC_ERR_ARG);
    p.A = NULL;
    ck_assert_int_eq(ismpc_qp_solve(qp, &p, x, NULL, y, &info), ISMPC_ERR_ARG);
    p.A = A;
    p.H = NULL;
    ck_assert_int_eq(ismpc_qp_solve(qp, &p, x, NULL, y, &info), ISMPC_ERR_ARG);
    p.H = H;
    ck_assert_int_eq(ismpc_qp_active_set(NULL, NULL, NULL, 0), 0);
    ck_assert_int_eq(ismpc_qp_set_active_set(NULL, NULL, NULL, 0), ISMPC_ERR_ARG);
    ismpc_qp_reset(NULL);
    free(mem);
}
END_TEST

/* ---------------------------------------------------------------------------------------------
 * Warm start
 * ------------------------------------------------------------------------------------------- */

START_TEST(test_warm_start_perturbed)
{
    int t, total_warm = 0, total_cold = 0;
    for (t = 0; t < 10; ++t) {
        plant_t q;
        plant_spec_t sp;
        solver_t warm, cold;
        double xw[50], xc[50], yw[150], yc[150], ye[2];
        ismpc_qp_info_t iw, ic;
        ismpc_qp_settings_t cs = ismpc_qp_settings_default();
        rng_t r;
        int i;
        r.s = 11u + (uint64_t)t;
        sp.n = 50;
        sp.meq = 2;
        sp.min = 150;
        sp.n_active = 25;
        sp.n_weak = 0;
        sp.n_dup = 0;
        sp.p_inf = 0.2;
        sp.h_shift = 0.2;
        plant(&q, &sp, 6000u + (uint64_t)t);
        cs.warm_start = 0;
        solver_open(&warm, 50, 2, 150, NULL);
        solver_open(&cold, 50, 2, 150, &cs);
        ck_assert_int_eq(ismpc_qp_solve(warm.qp, &q.prob, xw, ye, yw, &iw), ISMPC_OK);
        ck_assert_int_eq(iw.status, ISMPC_QP_SOLVED);
        /* a small change of the linear term, as between two MPC ticks */
        for (i = 0; i < sp.n; ++i) {
            q.f[i] += 1e-2 * rng_sym(&r);
        }
        ck_assert_int_eq(ismpc_qp_solve(warm.qp, &q.prob, xw, ye, yw, &iw), ISMPC_OK);
        ck_assert_int_eq(ismpc_qp_solve(cold.qp, &q.prob, xc, ye, yc, &ic), ISMPC_OK);
        ck_assert_int_eq(iw.status, ISMPC_QP_SOLVED);
        ck_assert_int_eq(ic.status, ISMPC_QP_SOLVED);
        ck_assert_msg(max_abs_diff(xw, xc, sp.n) <= 1e-9, "warm/cold differ by %.3e",
                      max_abs_diff(xw, xc, sp.n));
        ck_assert(max_abs_diff(yw, yc, sp.min) <= 1e-8);
        ck_assert_int_le(iw.iterations, ic.iterations);
        total_warm += iw.iterations;
        total_cold += ic.iterations;
        solver_close(&warm);
        solver_close(&cold);
        plant_free(&q);
    }
    /* on this family the warm start should save most of the work */
    ck_assert_int_lt(2 * total_warm, total_cold);
}
END_TEST

START_TEST(test_warm_start_garbage)
{
    plant_t q;
    plant_spec_t sp;
    solver_t s;
    double x0[30], x[30], yeq[1], yin[70];
    ismpc_qp_info_t info;
    rng_t r;
    int rows[30], sides[30], t, k, i;
    sp.n = 30;
    sp.meq = 1;
    sp.min = 70;
    sp.n_active = 12;
    sp.n_weak = 0;
    sp.n_dup = 0;
    sp.p_inf = 0.4;
    sp.h_shift = 0.2;
    plant(&q, &sp, 8080u);
    r.s = 99u;
    ismpc_qp_settings_t readd = ismpc_qp_settings_default();
    readd.reuse_factorisation = 0; /* exercise the re-add path: the matrices never change here */
    solver_open(&s, 30, 1, 100, &readd);
    ck_assert_int_eq(ismpc_qp_solve(s.qp, &q.prob, x0, yeq, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert(max_abs_diff(x0, q.x_star, sp.n) <= 1e-8);

    /* invalid entries are refused */
    rows[0] = -1;
    sides[0] = 1;
    ck_assert_int_eq(ismpc_qp_set_active_set(s.qp, rows, sides, 1), ISMPC_ERR_ARG);
    rows[0] = 0;
    sides[0] = 0;
    ck_assert_int_eq(ismpc_qp_set_active_set(s.qp, rows, sides, 1), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qp_set_active_set(s.qp, rows, sides, -1), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qp_set_active_set(s.qp, NULL, NULL, 3), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qp_set_active_set(s.qp, rows, sides, 31), ISMPC_ERR_DIMS);

    for (t = 0; t < 30; ++t) {
        int count = rng_int(&r, 31);
        for (k = 0; k < count; ++k) {
            /* rows out of range for this problem (min = 70 < 100), duplicates, both sides of a
             * row, sides whose bound is infinite, sides of the wrong sign: all mixed */
            rows[k] = rng_int(&r, 4) == 0 ? 70 + rng_int(&r, 1000) : rng_int(&r, 70);
            sides[k] = rng_int(&r, 2) ? 1 : -1;
            if (k > 0 && rng_int(&r, 6) == 0) {
                rows[k] = rows[k - 1];
            }
        }
        ck_assert_int_eq(ismpc_qp_set_active_set(s.qp, rows, sides, count), ISMPC_OK);
        ck_assert_int_eq(ismpc_qp_solve(s.qp, &q.prob, x, yeq, yin, &info), ISMPC_OK);
        ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
        ck_assert_msg(max_abs_diff(x, x0, sp.n) <= 1e-9, "trial %d: %.3e", t,
                      max_abs_diff(x, x0, sp.n));
        assert_kkt(&q.prob, x, yeq, yin, 1e-8 * (1.0 + max_abs(q.f, sp.n)));
    }
    /* the stored set is exactly what the last solve ended with; reset forgets it */
    {
        int n_act = ismpc_qp_active_set(s.qp, rows, sides, 30);
        ck_assert_int_eq(n_act, info.n_active);
        for (k = 0; k < n_act; ++k) {
            i = rows[k];
            ck_assert(sides[k] > 0 ? yin[i] >= 0.0 : yin[i] <= 0.0);
        }
        ismpc_qp_reset(s.qp);
        ck_assert_int_eq(ismpc_qp_active_set(s.qp, rows, sides, 30), 0);
    }
    /* the exact optimal working set: the warm start needs only its additions */
    ck_assert_int_eq(ismpc_qp_solve(s.qp, &q.prob, x, yeq, yin, &info), ISMPC_OK);
    k = info.iterations;
    ck_assert_int_eq(ismpc_qp_solve(s.qp, &q.prob, x, yeq, yin, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    ck_assert_int_le(info.iterations, k);
    ck_assert_int_eq(info.iterations, sp.meq + info.n_active);
    solver_close(&s);
    plant_free(&q);
}
END_TEST

START_TEST(test_warm_start_iteration_cap)
{
    /* a warm start whose additions alone exceed the cap reports the limit, never "solved" */
    plant_t q;
    plant_spec_t sp;
    solver_t s;
    ismpc_qp_settings_t set = ismpc_qp_settings_default();
    double x[20];
    ismpc_qp_info_t info;
    sp.n = 20;
    sp.meq = 0;
    sp.min = 40;
    sp.n_active = 10;
    sp.n_weak = 0;
    sp.n_dup = 0;
    sp.p_inf = 0.0;
    sp.h_shift = 0.3;
    plant(&q, &sp, 1234u);
    set.reuse_factorisation = 0; /* the re-add path; the reused factorisation needs no adds */
    solver_open(&s, 20, 0, 40, &set);
    ck_assert_int_eq(ismpc_qp_solve(s.qp, &q.prob, x, NULL, NULL, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
    set.max_iterations = 5;
    ck_assert_int_eq(ismpc_qp_set_settings(s.qp, &set), ISMPC_OK);
    ck_assert_int_eq(ismpc_qp_solve(s.qp, &q.prob, x, NULL, NULL, &info), ISMPC_OK);
    ck_assert_int_eq(info.status, ISMPC_QP_ITERATION_LIMIT);
    ck_assert_int_le(info.iterations, 5);
    solver_close(&s);
    plant_free(&q);
}
END_TEST

START_TEST(test_reused_factorisation)
{
    /* Same matrices, new vectors (as in an MPC with fixed footsteps): the factorisation and working
     * set are kept; answers match a cold solve. Changed matrices fall back to a fresh start. */
    plant_t q;
    plant_spec_t sp;
    solver_t warm, cold;
    ismpc_qp_settings_t cs = ismpc_qp_settings_default();
    double x[40], xc[40], yeq[2], yin[120], f0[40], lb0[120], ub0[120];
    ismpc_qp_info_t info, cinfo;
    rng_t r;
    int t, i, reused_iters = 0, cold_iters = 0;
    sp.n = 40;
    sp.meq = 2;
    sp.min = 120;
    sp.n_active = 15;
    sp.n_weak = 2;
    sp.n_dup = 0;
    sp.p_inf = 0.1;
    sp.h_shift = 0.3;
    plant(&q, &sp, 4321u);
    cs.warm_start = 0;
    solver_open(&warm, 40, 2, 120, NULL);
    solver_open(&cold, 40, 2, 120, &cs);
    memcpy(f0, q.f, sizeof f0);
    memcpy(lb0, q.lb, sizeof lb0);
    memcpy(ub0, q.ub, sizeof ub0);
    r.s = 99u;
    for (t = 0; t < 40; ++t) {
        for (i = 0; i < 40; ++i)
            q.f[i] = f0[i] + 0.05 * (rng_unit(&r) - 0.5);
        for (i = 0; i < 120; ++i) {
            const double shift = 0.02 * (rng_unit(&r) - 0.5);
            q.lb[i] = lb0[i] + shift;
            q.ub[i] = ub0[i] + shift;
        }
        if (t == 20)
            q.A[5] += 1e-3; /* a matrix change: no reuse this time */
        if (t % 5 == 3) {
            /* a requested working set (as an MPC time shift gives): reached from the kept one */
            int rows[12], sides[12], k, cnt = ismpc_qp_active_set(warm.qp, rows, sides, 12);
            cnt = cnt < 12 ? cnt : 12;
            for (k = 0; k < cnt; ++k)
                rows[k] = (rows[k] + 1) % 120;
            ck_assert_int_eq(ismpc_qp_set_active_set(warm.qp, rows, sides, cnt), ISMPC_OK);
        }
        ck_assert_int_eq(ismpc_qp_solve(warm.qp, &q.prob, x, yeq, yin, &info), ISMPC_OK);
        ck_assert_int_eq(ismpc_qp_solve(cold.qp, &q.prob, xc, NULL, NULL, &cinfo), ISMPC_OK);
        ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
        ck_assert_int_eq(cinfo.status, ISMPC_QP_SOLVED);
        ck_assert_msg(max_abs_diff(x, xc, 40) <= 1e-9, "trial %d: %.3e", t, max_abs_diff(x, xc, 40));
        assert_kkt(&q.prob, x, yeq, yin, 1e-8 * (1.0 + max_abs(q.f, 40)));
        if (t > 0 && t != 20 && t % 5 != 3) {
            reused_iters += info.iterations;
            cold_iters += cinfo.iterations;
        }
    }
    ck_assert_msg(reused_iters * 2 < cold_iters, "reused %d vs cold %d iterations", reused_iters,
                  cold_iters);
    solver_close(&warm);
    solver_close(&cold);
    plant_free(&q);
}
END_TEST

/* ---------------------------------------------------------------------------------------------
 * KKT residual
 * ------------------------------------------------------------------------------------------- */

START_TEST(test_kkt_residual_fields)
{
    /* the problem of test_equality_and_inequality plus a lower-bound-only row x2 >= -5:
     * exact solution x = (0.5, 1.25, 1.25), yeq = -1.25, yin = (0.75, 0) */
    const double H[] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, f[] = {0, 0, 0};
    const double Aeq[] = {1, 1, 1}, beq[] = {3};
    const double A[] = {1, 0, 0, 0, 1, 0}, lb[] = {-INFINITY, -5}, ub[] = {0.5, INFINITY};
    ismpc_qp_problem_t p = make_problem(3, 1, 2, H, f, Aeq, beq, A, lb, ub);
    double x[] = {0.5, 1.25, 1.25}, yeq[] = {-1.25}, yin[] = {0.75, 0.0};
    ismpc_qp_kkt_t k;

    ck_assert_int_eq(ismpc_qp_kkt_residual(&p, x, yeq, yin, &k), ISMPC_OK);
    ck_assert_double_eq_tol(k.max, 0.0, 1e-15);

    /* stationarity: yeq off by 0.1 -> every component of H x + f + ... is off by 0.1 */
    yeq[0] = -1.15;
    ck_assert_int_eq(ismpc_qp_kkt_residual(&p, x, yeq, yin, &k), ISMPC_OK);
    ck_assert_double_eq_tol(k.stationarity, 0.1, 1e-14);
    ck_assert_double_eq_tol(k.primal_eq, 0.0, 1e-15);
    ck_assert_double_eq_tol(k.max, 0.1, 1e-14);
    yeq[0] = -1.25;

    /* primal_eq and primal_in: x1 = 0.7 breaks the sum by 0.2 and the bound x1 <= 0.5 by 0.2;
     * stationarity picks up 0.2 in component 0, complementarity 0.75 * 0.2 = 0.15 */
    x[0] = 0.7;
    ck_assert_int_eq(ismpc_qp_kkt_residual(&p, x, yeq, yin, &k), ISMPC_OK);
    ck_assert_double_eq_tol(k.primal_eq, 0.2, 1e-14);
    ck_assert_double_eq_tol(k.primal_in, 0.2, 1e-14);
    ck_assert_double_eq_tol(k.stationarity, 0.2, 1e-14);
    ck_assert_double_eq_tol(k.complementarity, 0.15, 1e-14);
    ck_assert_double_eq_tol(k.dual_sign, 0.0, 1e-15);
    x[0] = 0.5;

    /* complementarity only: x = (0.3, 1.35, 1.35) is feasible but row 0 has y > 0 and slack
     * 0.2 -> 0.75 * 0.2 = 0.15 (stationarity also moves, checked separately) */
    x[0] = 0.3;
    x[1] = x[2] = 1.35;
    ck_assert_int_eq(ismpc_qp_kkt_residual(&p, x, yeq, yin, &k), ISMPC_OK);
    ck_assert_double_eq_tol(k.primal_eq, 0.0, 1e-14);
    ck_assert_double_eq_tol(k.primal_in, 0.0, 1e-15);
    ck_assert_double_eq_tol(k.complementarity, 0.15, 1e-14);
    x[0] = 0.5;
    x[1] = x[2] = 1.25;

    /* dual_sign: a positive multiplier on row 1 points at ub = +inf; also a negative multiplier
     * on row 0 would point at lb = -inf */
    yin[1] = 0.3;
    ck_assert_int_eq(ismpc_qp_kkt_residual(&p, x, yeq, yin, &k), ISMPC_OK);
    ck_assert_double_eq_tol(k.dual_sign, 0.3, 1e-15);
    ck_assert_double_eq_tol(k.complementarity, 0.0, 1e-15);
    yin[1] = 0.0;
    yin[0] = -0.4;
    ck_assert_int_eq(ismpc_qp_kkt_residual(&p, x, yeq, yin, &k), ISMPC_OK);
    ck_assert_double_eq_tol(k.dual_sign, 0.4, 1e-15);
    ck_assert_double_eq_tol(k.max, k.stationarity > 0.4 ? k.stationarity : 0.4, 1e-15);
    yin[0] = 0.75;

    /* a wrong-side multiplier on a finite bound: row 1 at lb = -5 is far (x2 = 1.25), so
     * y = -0.1 gives complementarity 0.1 * 6.25 */
    yin[1] = -0.1;
    ck_assert_int_eq(ismpc_qp_kkt_residual(&p, x, yeq, yin, &k), ISMPC_OK);
    ck_assert_double_eq_tol(k.complementarity, 0.625, 1e-14);
    yin[1] = 0.0;

    /* NULL handling */
    ck_assert_int_eq(ismpc_qp_kkt_residual(NULL, x, yeq, yin, &k), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qp_kkt_residual(&p, NULL, yeq, yin, &k), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qp_kkt_residual(&p, x, NULL, yin, &k), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qp_kkt_residual(&p, x, yeq, NULL, &k), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_qp_kkt_residual(&p, x, yeq, yin, NULL), ISMPC_ERR_ARG);
}
END_TEST

START_TEST(test_result_str)
{
    ck_assert_str_eq(ismpc_qp_result_str(ISMPC_QP_SOLVED), "solved");
    ck_assert_str_eq(ismpc_qp_result_str(ISMPC_QP_INFEASIBLE), "infeasible");
    ck_assert_str_eq(ismpc_qp_result_str(ISMPC_QP_ITERATION_LIMIT), "iteration_limit");
    ck_assert_str_eq(ismpc_qp_result_str(ISMPC_QP_BAD_INPUT), "bad_input");
    ck_assert_str_eq(ismpc_qp_result_str(ISMPC_QP_TIME_LIMIT), "time_limit");
    ck_assert_ptr_nonnull(ismpc_qp_result_str((ismpc_qp_result_t)99));
}
END_TEST


/* ---------------------------------------------------------------------------------------------
 * QP files (daemons/common/ismpc_qp_file.h): dump and replay
 * ------------------------------------------------------------------------------------------- */

static int same_doubles(const double *a, const double *b, int count)
{
    return count == 0 || memcmp(a, b, (size_t)count * sizeof(double)) == 0;
}

START_TEST(test_file_round_trip)
{
    plant_t q;
    plant_spec_t sp;
    ismpc_qp_file_t file;
    char path[] = "/tmp/ismpc_test_qp_XXXXXX", err[256];
    double x0[12], x1[12];
    ismpc_qp_info_t i0, i1;
    int fd, n, meq, min;
    sp.n = 12;
    sp.meq = 2;
    sp.min = 30;
    sp.n_active = 6;
    sp.n_weak = 1;
    sp.n_dup = 0;
    sp.p_inf = 0.5; /* plenty of -inf / +inf bounds */
    sp.h_shift = 0.3;
    plant(&q, &sp, 31337u);
    q.f[0] = -0.0; /* the sign of zero survives %.17g too */
    fd = mkstemp(path);
    ck_assert_int_ge(fd, 0);
    ck_assert_int_eq(ismpc_qp_file_write(path, &q.prob, err, sizeof(err)), ISMPC_OK);
    ck_assert_int_eq(ismpc_qp_file_read(path, &file, err, sizeof(err)), ISMPC_OK);
    n = file.prob.dims.n;
    meq = file.prob.dims.meq;
    min = file.prob.dims.min;
    ck_assert_int_eq(n, sp.n);
    ck_assert_int_eq(meq, sp.meq);
    ck_assert_int_eq(min, sp.min);
    ck_assert(same_doubles(file.prob.H, q.H, n * n));
    ck_assert(same_doubles(file.prob.f, q.f, n));
    ck_assert(same_doubles(file.prob.Aeq, q.Aeq, meq * n));
    ck_assert(same_doubles(file.prob.beq, q.beq, meq));
    ck_assert(same_doubles(file.prob.A, q.A, min * n));
    ck_assert(same_doubles(file.prob.lb, q.lb, min));
    ck_assert(same_doubles(file.prob.ub, q.ub, min));
    i0 = solve_fresh(&q.prob, x0, NULL, NULL);
    i1 = solve_fresh(&file.prob, x1, NULL, NULL);
    ck_assert_int_eq(i0.status, ISMPC_QP_SOLVED);
    ck_assert_int_eq(i1.iterations, i0.iterations);
    ck_assert(same_doubles(x0, x1, n));
    ismpc_qp_file_free(&file);
    ismpc_qp_file_free(&file); /* twice is harmless */

    /* a damaged copy: the message names the file, the line and the section */
    {
        FILE *fp = fopen(path, "w");
        ck_assert_ptr_nonnull(fp);
        fputs("ismpc-qp 1\ndims 2 0 0\nH 1 0\n0 x1\n", fp);
        fclose(fp);
    }
    ck_assert_int_eq(ismpc_qp_file_read(path, &file, err, sizeof(err)), ISMPC_ERR_PARSE);
    ck_assert_ptr_null(file.storage);
    ck_assert_ptr_nonnull(strstr(err, path));
    ck_assert_ptr_nonnull(strstr(err, ":4: section H"));
    remove(path);
    ck_assert_int_ne(ismpc_qp_file_read(path, &file, err, sizeof(err)), ISMPC_OK);
    ck_assert_ptr_nonnull(strstr(err, path));
    ck_assert_int_eq(ismpc_qp_file_read(NULL, &file, err, sizeof(err)), ISMPC_ERR_ARG);
    plant_free(&q);
}
END_TEST

static Suite *qp_suite(void)
{
    Suite *s = suite_create("qp");
    TCase *hand = tcase_create("hand");
    TCase *rnd = tcase_create("random");
    TCase *fail = tcase_create("failure");
    TCase *warm = tcase_create("warm");
    TCase *kkt = tcase_create("kkt");

    tcase_add_test(hand, test_unconstrained);
    tcase_add_test(hand, test_equality_only);
    tcase_add_test(hand, test_dependent_equalities);
    tcase_add_test(hand, test_bounds_only);
    tcase_add_test(hand, test_single_inequality);
    tcase_add_test(hand, test_equality_and_inequality);
    tcase_add_test(hand, test_equal_bounds_row);
    tcase_add_test(hand, test_drop_needed);
    suite_add_tcase(s, hand);

    tcase_set_timeout(rnd, 120);
    tcase_add_test(rnd, test_random_planted);
    tcase_add_test(rnd, test_random_planted_equalities);
    tcase_add_test(rnd, test_random_planted_degenerate);
    tcase_add_test(rnd, test_random_more_active_than_n);
    tcase_add_test(rnd, test_random_large);
    tcase_add_test(rnd, test_smaller_than_workspace);
    suite_add_tcase(s, rnd);

    tcase_add_test(fail, test_infeasible_two_rows);
    tcase_add_test(fail, test_infeasible_box_and_row);
    tcase_add_test(fail, test_infeasible_equalities);
    tcase_add_test(fail, test_infeasible_ineq_vs_eq);
    tcase_add_test(fail, test_zero_row);
    tcase_add_test(fail, test_infeasible_random);
    tcase_add_test(fail, test_iteration_limit);
    tcase_add_test(fail, test_deadline);
    tcase_add_test(fail, test_iteration_limit_random);
    tcase_add_test(fail, test_bad_input);
    tcase_add_test(fail, test_dims_and_args);
    suite_add_tcase(s, fail);

    tcase_set_timeout(warm, 120);
    tcase_add_test(warm, test_warm_start_perturbed);
    tcase_add_test(warm, test_warm_start_garbage);
    tcase_add_test(warm, test_warm_start_iteration_cap);
    tcase_add_test(warm, test_reused_factorisation);
    suite_add_tcase(s, warm);

    tcase_add_test(kkt, test_kkt_residual_fields);
    tcase_add_test(kkt, test_result_str);
    tcase_add_test(kkt, test_file_round_trip);
    suite_add_tcase(s, kkt);
    return s;
}

int main(void)
{
    return tu_run_suite(qp_suite());
}
