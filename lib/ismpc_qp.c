/*
 * Dense dual active-set QP solver (Goldfarb-Idnani family).
 *
 * Every working-set member is kept as a one-sided constraint  n_k'x >= b_k  with a GI multiplier
 * u_k (>= 0 for inequalities, free for equalities):
 *     equality j         n =  s*Aeq_j, b = s*beq_j   (s = +-1 chosen when it is added)
 *     row i, lower side  n =  A_i,     b =  lb_i      (y_in[i] = -u < 0)
 *     row i, upper side  n = -A_i,     b = -ub_i      (y_in[i] = +u > 0)
 * so that H x + f - N u = 0 and, in the header's convention, y = -sign * u.
 *
 * Factorisation (Goldfarb & Idnani 1983, Math. Prog. 27): H = L L', J = L^{-T} Q with
 * J' N = [R; 0], R upper triangular (q x q). J = [J1 J2]; J2 spans the directions that keep the
 * working set fixed. Adding a constraint applies one Householder reflection to J2 (cheaper than
 * a sweep of Givens rotations and it reuses z = J2 d, which the step needs anyway); dropping one
 * removes a column of R and restores it to triangular form with Givens rotations on rows of R
 * and columns of J. Both are O(n^2).
 *
 * Storage: J and R are column-major with leading dimension n (column j of J is contiguous).
 */
#include "ismpc_qp.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "ismpc_arena.h"

enum { KIND_EQ = 0, KIND_IN = 1 };

struct ismpc_qp {
    ismpc_qp_dims_t max_dims;
    ismpc_qp_settings_t settings;
    double *J;       /* [nmax*nmax] column-major */
    double *R;       /* [nmax*nmax] column-major, also Cholesky scratch */
    double *x;       /* [nmax] current iterate */
    double *x0;      /* [nmax] unconstrained minimiser -H^{-1} f */
    double *d;       /* [nmax] J' n_p */
    double *z;       /* [nmax] primal step direction J2 J2' n_p */
    double *r;       /* [nmax] dual step direction R^{-1} d1 */
    double *u;       /* [nmax] multipliers of the working set (GI sign) */
    double *w;       /* [nmax] scratch */
    double *row_norm; /* [mmax] 2-norms of the rows of A */
    int *ws_kind;    /* [nmax] KIND_EQ / KIND_IN */
    int *ws_row;     /* [nmax] row index in Aeq or A */
    int *ws_sign;    /* [nmax] +1 / -1, see the file comment */
    int *in_ws;      /* [mmax] 0, or the sign of row i in the working set */
    int *saved_row;  /* [nmax] stored working set (inequality rows) for warm start */
    int *saved_side; /* [nmax] -1 lower, +1 upper */
    int n_saved;
    double *H_prev;   /* [nmax*nmax] H of the last solve that left a valid factorisation */
    double *Aeq_prev; /* [meq_max*nmax] */
    double *A_prev;   /* [mmax*nmax] */
    ismpc_qp_dims_t dims_prev;
    int fact_valid;   /* J, R and the working set describe the last solve's optimum */
    int ws_from_user; /* ismpc_qp_set_active_set() was called since the last solve */
    int *want;        /* [mmax] scratch: side of each row in the requested working set */
    int q;           /* working-set size */
    int q_eq;        /* equalities at the front of the working set */
    int n;           /* dimension of the current solve (leading dimension of J, R) */
    ismpc_qp_clock_us_fn clock; /* deadline of ismpc_qp_set_deadline(): NULL, none */
    void *clock_ctx;
    double deadline_us;
};

/* ---------------------------------------------------------------------------------------------
 * Small dense kernels
 * ------------------------------------------------------------------------------------------- */

/* four partial sums: independent chains the compiler may keep in vector registers */
static double dot(const double *a, const double *b, int n)
{
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    int i = 0;
    for (; i + 4 <= n; i += 4) {
        s0 += a[i] * b[i];
        s1 += a[i + 1] * b[i + 1];
        s2 += a[i + 2] * b[i + 2];
        s3 += a[i + 3] * b[i + 3];
    }
    for (; i < n; ++i) {
        s0 += a[i] * b[i];
    }
    return (s0 + s2) + (s1 + s3);
}

/* yv += alpha xv; the vectors never overlap (restrict lets -O2 vectorise without checks) */
static void axpy(double alpha, const double *restrict xv, double *restrict yv, int n)
{
    int i = 0;
    for (; i + 4 <= n; i += 4) {
        yv[i] += alpha * xv[i];
        yv[i + 1] += alpha * xv[i + 1];
        yv[i + 2] += alpha * xv[i + 2];
        yv[i + 3] += alpha * xv[i + 3];
    }
    for (; i < n; ++i) {
        yv[i] += alpha * xv[i];
    }
}

static double norm2(const double *a, int n)
{
    /* scaled to avoid overflow for huge rows */
    double scale = 0.0, ssq = 1.0;
    int i;
    for (i = 0; i < n; ++i) {
        double v = fabs(a[i]);
        if (v > 0.0) {
            if (scale < v) {
                ssq = 1.0 + ssq * (scale / v) * (scale / v);
                scale = v;
            } else {
                ssq += (v / scale) * (v / scale);
            }
        }
    }
    return scale * sqrt(ssq);
}

static int all_finite(const double *a, size_t count)
{
    size_t i;
    for (i = 0; i < count; ++i) {
        if (!isfinite(a[i])) {
            return 0;
        }
    }
    return 1;
}

/* Givens rotation with c*a + s*b = rho, -s*a + c*b = 0. */
static void givens(double a, double b, double *c, double *s)
{
    double rho = hypot(a, b);
    if (rho == 0.0) {
        *c = 1.0;
        *s = 0.0;
    } else {
        *c = a / rho;
        *s = b / rho;
    }
}

static void rotate(double *p, double *q, double c, double s, int n)
{
    int i;
    for (i = 0; i < n; ++i) {
        double a = p[i], b = q[i];
        p[i] = c * a + s * b;
        q[i] = -s * a + c * b;
    }
}

/* ---------------------------------------------------------------------------------------------
 * Sizes, settings, memory
 * ------------------------------------------------------------------------------------------- */

static int dims_valid(const ismpc_qp_dims_t *d)
{
    /* the bound keeps n*n*sizeof(double) and friends far from size_t overflow */
    const int limit = 1 << 15;
    return d != NULL && d->n >= 1 && d->meq >= 0 && d->min >= 0 && d->n <= limit
           && d->meq <= (1 << 24) && d->min <= (1 << 24);
}

/* The arrays after the struct, in one order for measuring (w a dummy) and for carving. */
static size_t layout(const ismpc_qp_dims_t *d, ismpc_arena_t *a, ismpc_qp_t *w)
{
    const size_t n = (size_t)d->n, m = (size_t)d->min;
    w->J = ismpc_arena_take(a, n * n * sizeof(double));
    w->R = ismpc_arena_take(a, n * n * sizeof(double));
    w->x = ismpc_arena_take(a, n * sizeof(double));
    w->x0 = ismpc_arena_take(a, n * sizeof(double));
    w->d = ismpc_arena_take(a, n * sizeof(double));
    w->z = ismpc_arena_take(a, n * sizeof(double));
    w->r = ismpc_arena_take(a, n * sizeof(double));
    w->u = ismpc_arena_take(a, n * sizeof(double));
    w->w = ismpc_arena_take(a, n * sizeof(double));
    w->row_norm = ismpc_arena_take(a, m * sizeof(double));
    w->ws_kind = ismpc_arena_take(a, n * sizeof(int));
    w->ws_row = ismpc_arena_take(a, n * sizeof(int));
    w->ws_sign = ismpc_arena_take(a, n * sizeof(int));
    w->saved_row = ismpc_arena_take(a, n * sizeof(int));
    w->saved_side = ismpc_arena_take(a, n * sizeof(int));
    w->in_ws = ismpc_arena_take(a, m * sizeof(int));
    w->H_prev = ismpc_arena_take(a, n * n * sizeof(double));
    w->Aeq_prev = ismpc_arena_take(a, (size_t)d->meq * n * sizeof(double));
    w->A_prev = ismpc_arena_take(a, m * n * sizeof(double));
    w->want = ismpc_arena_take(a, m * sizeof(int));
    return ismpc_arena_need(a);
}

static int settings_valid(const ismpc_qp_settings_t *s)
{
    return s->max_iterations > 0 && isfinite(s->feas_tol) && s->feas_tol > 0.0
           && isfinite(s->dep_tol) && s->dep_tol > 0.0 && s->dep_tol < 1.0
           && (s->warm_start == 0 || s->warm_start == 1)
           && (s->reuse_factorisation == 0 || s->reuse_factorisation == 1);
}

ismpc_qp_settings_t ismpc_qp_settings_default(void)
{
    ismpc_qp_settings_t s;
    s.max_iterations = ISMPC_QP_DEFAULT_MAX_ITERATIONS;
    s.feas_tol = ISMPC_QP_DEFAULT_FEAS_TOL;
    s.dep_tol = ISMPC_QP_DEFAULT_DEP_TOL;
    s.warm_start = 1;
    s.reuse_factorisation = 1;
    return s;
}

size_t ismpc_qp_work_size(const ismpc_qp_dims_t *max_dims)
{
    ismpc_arena_t a;
    ismpc_qp_t dummy;
    if (!dims_valid(max_dims)) {
        return 0;
    }
    ismpc_arena_init(&a, NULL, 0);
    ismpc_arena_take(&a, sizeof(struct ismpc_qp));
    return layout(max_dims, &a, &dummy);
}

ismpc_status ismpc_qp_init(ismpc_qp_t **qp, void *mem, size_t mem_size,
                           const ismpc_qp_dims_t *max_dims, const ismpc_qp_settings_t *settings)
{
    ismpc_qp_settings_t s;
    ismpc_arena_t a;
    ismpc_qp_t *w;

    if (qp == NULL || mem == NULL || max_dims == NULL) {
        return ISMPC_ERR_ARG;
    }
    *qp = NULL;
    if (!dims_valid(max_dims)) {
        return ISMPC_ERR_ARG;
    }
    s = settings != NULL ? *settings : ismpc_qp_settings_default();
    if (!settings_valid(&s)) {
        return ISMPC_ERR_PARAM;
    }
    if (mem_size < ismpc_qp_work_size(max_dims)) {
        return ISMPC_ERR_MEMORY;
    }
    ismpc_arena_init(&a, mem, mem_size);
    w = ismpc_arena_take(&a, sizeof(struct ismpc_qp));
    if (w == NULL) {
        return ISMPC_ERR_MEMORY;
    }
    memset(w, 0, sizeof(*w));
    if (layout(max_dims, &a, w) == 0) {
        return ISMPC_ERR_MEMORY;
    }
    w->max_dims = *max_dims;
    w->settings = s;
    w->n_saved = 0;
    w->fact_valid = 0;
    w->ws_from_user = 0;
    *qp = w;
    return ISMPC_OK;
}

void ismpc_qp_set_deadline(ismpc_qp_t *qp, ismpc_qp_clock_us_fn clock, void *ctx, double deadline_us)
{
    if (qp == NULL) {
        return;
    }
    qp->clock = deadline_us < INFINITY ? clock : NULL;
    qp->clock_ctx = ctx;
    qp->deadline_us = deadline_us;
}

ismpc_status ismpc_qp_set_settings(ismpc_qp_t *qp, const ismpc_qp_settings_t *settings)
{
    if (qp == NULL || settings == NULL) {
        return ISMPC_ERR_ARG;
    }
    if (!settings_valid(settings)) {
        return ISMPC_ERR_PARAM;
    }
    qp->settings = *settings;
    return ISMPC_OK;
}

int ismpc_qp_active_set(const ismpc_qp_t *qp, int *rows, int *sides, int cap)
{
    int k;
    if (qp == NULL) {
        return 0;
    }
    for (k = 0; k < qp->n_saved && k < cap; ++k) {
        if (rows != NULL) {
            rows[k] = qp->saved_row[k];
        }
        if (sides != NULL) {
            sides[k] = qp->saved_side[k];
        }
    }
    return qp->n_saved;
}

ismpc_status ismpc_qp_set_active_set(ismpc_qp_t *qp, const int *rows, const int *sides,
                                     int count)
{
    int k;
    if (qp == NULL || count < 0 || (count > 0 && (rows == NULL || sides == NULL))) {
        return ISMPC_ERR_ARG;
    }
    if (count > qp->max_dims.n) {
        return ISMPC_ERR_DIMS;
    }
    for (k = 0; k < count; ++k) {
        if (rows[k] < 0 || (sides[k] != -1 && sides[k] != 1)) {
            return ISMPC_ERR_ARG;
        }
    }
    for (k = 0; k < count; ++k) {
        qp->saved_row[k] = rows[k];
        qp->saved_side[k] = sides[k];
    }
    qp->n_saved = count;
    qp->ws_from_user = 1;
    return ISMPC_OK;
}

void ismpc_qp_reset(ismpc_qp_t *qp)
{
    if (qp != NULL) {
        qp->n_saved = 0;
        qp->fact_valid = 0;
    }
}

const char *ismpc_qp_result_str(ismpc_qp_result_t s)
{
    switch (s) {
    case ISMPC_QP_SOLVED: return "solved";
    case ISMPC_QP_INFEASIBLE: return "infeasible";
    case ISMPC_QP_ITERATION_LIMIT: return "iteration_limit";
    case ISMPC_QP_BAD_INPUT: return "bad_input";
    case ISMPC_QP_TIME_LIMIT: return "time_limit";
    }
    return "unknown";
}

/* ---------------------------------------------------------------------------------------------
 * Factorisation and working-set updates
 * ------------------------------------------------------------------------------------------- */

/*
 * H = L L' (lower triangle of H read, row-major into R as scratch), then J = L^{-T}:
 * column j of J (column-major) is row j of L^{-1} (row-major), so J is built in place as rows of
 * L^{-1}: row_j = (e_j - sum_{k<j} L_jk row_k) / L_jj.
 * @return 0 if H is not numerically positive definite.
 */
static int factor_hessian(ismpc_qp_t *qp, const double *H, int n)
{
    double *L = qp->R, *J = qp->J;
    int i, j;

    for (i = 0; i < n; ++i) {
        for (j = 0; j <= i; ++j) {
            L[(size_t)i * n + j] = H[(size_t)i * n + j];
        }
    }
    for (j = 0; j < n; ++j) {
        double *Lj = L + (size_t)j * n;
        double piv = Lj[j] - dot(Lj, Lj, j);
        if (!(piv > DBL_EPSILON * fabs(H[(size_t)j * n + j])) || !isfinite(piv)) {
            return 0;
        }
        piv = sqrt(piv);
        Lj[j] = piv;
        for (i = j + 1; i < n; ++i) {
            double *Li = L + (size_t)i * n;
            Li[j] = (Li[j] - dot(Li, Lj, j)) / piv;
        }
    }
    memset(J, 0, (size_t)n * n * sizeof(double));
    for (j = 0; j < n; ++j) {
        double *Jj = J + (size_t)j * n;
        const double *Lj = L + (size_t)j * n;
        int k;
        Jj[j] = 1.0;
        for (k = 0; k < j; ++k) {
            /* row k of L^{-1} is zero beyond column k */
            axpy(-Lj[k], J + (size_t)k * n, Jj, k + 1);
        }
        for (k = 0; k <= j; ++k) {
            Jj[k] /= Lj[j];
        }
    }
    return 1;
}

static const double *row_ptr(const ismpc_qp_problem_t *p, int kind, int row)
{
    int n = p->dims.n;
    return kind == KIND_EQ ? p->Aeq + (size_t)row * n : p->A + (size_t)row * n;
}

/*
 * d = J' n with n = sign * a, and z = J2 d2 (columns q..n-1) in the same pass over J: each
 * column is used for its dot product and its axpy while it is still in cache.
 */
static void compute_dz(const ismpc_qp_t *qp, const double *a, int sign, double *d, double *z)
{
    int n = qp->n, j;
    memset(z, 0, (size_t)n * sizeof(double));
    for (j = 0; j < n; ++j) {
        const double *Jj = qp->J + (size_t)j * n;
        d[j] = sign * dot(Jj, a, n);
        if (j >= qp->q && d[j] != 0.0) {
            axpy(d[j], Jj, z, n);
        }
    }
}

/* r = R^{-1} d[0..q-1], column-oriented back substitution. */
static void solve_r(const ismpc_qp_t *qp, const double *d, double *r)
{
    int n = qp->n, q = qp->q, j;
    memcpy(r, d, (size_t)q * sizeof(double));
    for (j = q - 1; j >= 0; --j) {
        const double *Rj = qp->R + (size_t)j * n;
        r[j] /= Rj[j];
        axpy(-r[j], Rj, r, j);
    }
}

/* w = R^{-T} c, forward substitution (column j of R is row j of R'). */
static void solve_rt(const ismpc_qp_t *qp, const double *c, double *w)
{
    int n = qp->n, q = qp->q, j;
    for (j = 0; j < q; ++j) {
        const double *Rj = qp->R + (size_t)j * n;
        w[j] = (c[j] - dot(Rj, w, j)) / Rj[j];
    }
}

/*
 * Append constraint (kind, row, sign) to the working set. d = J'n and z = J2 d2 must be current.
 * One Householder reflection P on J2 maps d2 to -sigma*alpha*e_0: J2 <- J2 - beta (J2 v) v' with
 * v = d2 + sigma*alpha*e_0 and J2 v = z + sigma*alpha*J(:,q).
 */
static void add_constraint(ismpc_qp_t *qp, const double *d, const double *z, double alpha,
                           int kind, int row, int sign, double u_new)
{
    int n = qp->n, q = qp->q, j;
    double *Rq = qp->R + (size_t)q * n;
    double *Jq = qp->J + (size_t)q * n;
    double *jv = qp->w;

    if (q + 1 < n) {
        double sigma = d[q] >= 0.0 ? 1.0 : -1.0;
        double v0 = d[q] + sigma * alpha;
        double beta = 1.0 / (alpha * (alpha + fabs(d[q]))); /* 2 / v'v */
        for (j = 0; j < n; ++j) {
            jv[j] = z[j] + sigma * alpha * Jq[j];
        }
        axpy(-beta * v0, jv, Jq, n);
        for (j = q + 1; j < n; ++j) {
            if (d[j] != 0.0) {
                axpy(-beta * d[j], jv, qp->J + (size_t)j * n, n);
            }
        }
        memcpy(Rq, d, (size_t)q * sizeof(double));
        Rq[q] = -sigma * alpha;
    } else {
        /* J2 is the single column q: nothing to rotate */
        memcpy(Rq, d, (size_t)(q + 1) * sizeof(double));
    }
    qp->ws_kind[q] = kind;
    qp->ws_row[q] = row;
    qp->ws_sign[q] = sign;
    qp->u[q] = u_new;
    if (kind == KIND_IN) {
        qp->in_ws[row] = sign;
    } else {
        qp->q_eq++;
    }
    qp->q = q + 1;
}

/* Remove working-set entry k (an inequality) and restore R to triangular form. */
static void drop_constraint(ismpc_qp_t *qp, int k)
{
    int n = qp->n, q = qp->q, j, col;
    double *R = qp->R;

    qp->in_ws[qp->ws_row[k]] = 0;
    for (j = k; j < q - 1; ++j) {
        memcpy(R + (size_t)j * n, R + (size_t)(j + 1) * n, (size_t)(j + 2) * sizeof(double));
        qp->ws_kind[j] = qp->ws_kind[j + 1];
        qp->ws_row[j] = qp->ws_row[j + 1];
        qp->ws_sign[j] = qp->ws_sign[j + 1];
        qp->u[j] = qp->u[j + 1];
    }
    /* R is now upper Hessenberg in columns k..q-2: zero R(j+1, j) */
    for (j = k; j < q - 1; ++j) {
        double c, s;
        double a = R[(size_t)j * n + j], b = R[(size_t)j * n + j + 1];
        if (b == 0.0) {
            continue;
        }
        givens(a, b, &c, &s);
        for (col = j; col < q - 1; ++col) {
            double *Rc = R + (size_t)col * n;
            double ra = Rc[j], rb = Rc[j + 1];
            Rc[j] = c * ra + s * rb;
            Rc[j + 1] = -s * ra + c * rb;
        }
        R[(size_t)j * n + j + 1] = 0.0;
        rotate(qp->J + (size_t)j * n, qp->J + (size_t)(j + 1) * n, c, s, n);
    }
    qp->q = q - 1;
}

/* b_k of working-set entry k. */
static double ws_rhs(const ismpc_qp_problem_t *p, int kind, int row, int sign)
{
    if (kind == KIND_EQ) {
        return sign * p->beq[row];
    }
    return sign > 0 ? p->lb[row] : -p->ub[row];
}

/*
 * Minimiser of the QP restricted to the working set as equalities (used after a warm start):
 * c = b - N'x0, w = R^{-T} c, u = R^{-1} w, x = x0 + J1 w. From H x + f = N u and N'x = b with
 * N = J^{-T}[R; 0] and J J' = H^{-1}.
 */
static void solve_working_set(ismpc_qp_t *qp, const ismpc_qp_problem_t *p)
{
    int n = qp->n, q = qp->q, k;
    double *c = qp->d, *wv = qp->r;
    for (k = 0; k < q; ++k) {
        const double *a = row_ptr(p, qp->ws_kind[k], qp->ws_row[k]);
        c[k] = ws_rhs(p, qp->ws_kind[k], qp->ws_row[k], qp->ws_sign[k])
               - qp->ws_sign[k] * dot(a, qp->x0, n);
    }
    solve_rt(qp, c, wv);
    memcpy(qp->x, qp->x0, (size_t)n * sizeof(double));
    for (k = 0; k < q; ++k) {
        axpy(wv[k], qp->J + (size_t)k * n, qp->x, n);
    }
    memcpy(c, wv, (size_t)q * sizeof(double));
    solve_r(qp, c, qp->u);
}

/* ---------------------------------------------------------------------------------------------
 * Solve
 * ------------------------------------------------------------------------------------------- */

static ismpc_status check_input(const ismpc_qp_problem_t *p)
{
    int n = p->dims.n, meq = p->dims.meq, min = p->dims.min, i;
    if (!all_finite(p->H, (size_t)n * n) || !all_finite(p->f, (size_t)n)) {
        return ISMPC_ERR_NUMERIC;
    }
    if (meq > 0 && (!all_finite(p->Aeq, (size_t)meq * n) || !all_finite(p->beq, (size_t)meq))) {
        return ISMPC_ERR_NUMERIC;
    }
    if (min > 0 && !all_finite(p->A, (size_t)min * n)) {
        return ISMPC_ERR_NUMERIC;
    }
    for (i = 0; i < min; ++i) {
        double lo = p->lb[i], hi = p->ub[i];
        if (isnan(lo) || isnan(hi) || lo > hi || lo == INFINITY || hi == -INFINITY) {
            return ISMPC_ERR_NUMERIC;
        }
    }
    return ISMPC_OK;
}

/* Most violated inequality side (violation scaled by the row norm); -1 if none > feas_tol. */
static int pick_violated(const ismpc_qp_t *qp, const ismpc_qp_problem_t *p, int *sign_out)
{
    int n = p->dims.n, min = p->dims.min, i, best = -1, best_sign = 0;
    double best_v = qp->settings.feas_tol;
    for (i = 0; i < min; ++i) {
        double nrm = qp->row_norm[i], ax, v;
        if (qp->in_ws[i] != 0 || nrm == 0.0) {
            continue;
        }
        ax = dot(p->A + (size_t)i * n, qp->x, n);
        v = (p->lb[i] - ax) / nrm;
        if (v > best_v) {
            best_v = v;
            best = i;
            best_sign = 1;
        }
        v = (ax - p->ub[i]) / nrm;
        if (v > best_v) {
            best_v = v;
            best = i;
            best_sign = -1;
        }
    }
    *sign_out = best_sign;
    return best;
}

typedef struct {
    ismpc_qp_result_t status;
    int iterations;
} run_state_t;

/* The iteration cap or the deadline: @return 1 (and the verdict in st) when the solver must stop
 * before its next working-set change. */
static int must_stop(const ismpc_qp_t *qp, run_state_t *st)
{
    if (st->iterations >= qp->settings.max_iterations) {
        st->status = ISMPC_QP_ITERATION_LIMIT;
        return 1;
    }
    if (qp->clock != NULL && qp->clock(qp->clock_ctx) >= qp->deadline_us) {
        st->status = ISMPC_QP_TIME_LIMIT;
        return 1;
    }
    return 0;
}

/* Equalities first, with full GI steps (their multipliers are free and never bound the step). */
static int add_equalities(ismpc_qp_t *qp, const ismpc_qp_problem_t *p, run_state_t *st)
{
    int n = p->dims.n, j, k;
    for (j = 0; j < p->dims.meq; ++j) {
        const double *a = p->Aeq + (size_t)j * n;
        double s = dot(a, qp->x, n) - p->beq[j];
        int sign = s > 0.0 ? -1 : 1;
        double alpha, dn, t, scale = norm2(a, n);
        s *= sign; /* now s <= 0: n'x - b with n = sign*a */
        compute_dz(qp, a, sign, qp->d, qp->z);
        alpha = norm2(qp->d + qp->q, n - qp->q);
        dn = norm2(qp->d, n);
        if (alpha <= qp->settings.dep_tol * dn) {
            /* dependent on the equalities already in: consistent or contradictory */
            if (-s <= qp->settings.feas_tol * (scale > 0.0 ? scale : 1.0)) {
                continue;
            }
            st->status = ISMPC_QP_INFEASIBLE;
            return 0;
        }
        if (must_stop(qp, st)) {
            return 0;
        }
        solve_r(qp, qp->d, qp->r);
        t = -s / (alpha * alpha);
        axpy(t, qp->z, qp->x, n);
        for (k = 0; k < qp->q; ++k) {
            qp->u[k] -= t * qp->r[k];
        }
        add_constraint(qp, qp->d, qp->z, alpha, KIND_EQ, j, sign, t);
        st->iterations++;
    }
    return 1;
}

static int drop_wrong_signs(ismpc_qp_t *qp, const ismpc_qp_problem_t *p, run_state_t *st);

/*
 * The factorisation of the last solve can be reused when warm starting, the last solve ended
 * solved, every equality made it into its working set, the matrices are bit-identical and every
 * working-set row still has a finite bound on its side. A working set given with
 * ismpc_qp_set_active_set() is then not needed: the last optimum's own set is the better start.
 */
static int can_reuse_factorisation(const ismpc_qp_t *qp, const ismpc_qp_problem_t *p)
{
    const size_t n = (size_t)p->dims.n, meq = (size_t)p->dims.meq, min = (size_t)p->dims.min;
    int k;
    if (!qp->settings.warm_start || !qp->settings.reuse_factorisation || !qp->fact_valid)
        return 0;
    if (p->dims.n != qp->dims_prev.n || p->dims.meq != qp->dims_prev.meq
        || p->dims.min != qp->dims_prev.min || qp->q_eq != p->dims.meq)
        return 0;
    if (memcmp(p->H, qp->H_prev, n * n * sizeof(double)) != 0
        || (meq > 0 && memcmp(p->Aeq, qp->Aeq_prev, meq * n * sizeof(double)) != 0)
        || (min > 0 && memcmp(p->A, qp->A_prev, min * n * sizeof(double)) != 0))
        return 0;
    for (k = qp->q_eq; k < qp->q; ++k) {
        const int row = qp->ws_row[k];
        if (!isfinite(qp->ws_sign[k] > 0 ? p->lb[row] : p->ub[row]))
            return 0;
    }
    return 1;
}

/* Largest residual of the working-set rows at x, each divided by its row norm: it grows when the
 * Givens/Householder updates of J and R accumulate rounding over many reused solves. */
static double working_set_residual(const ismpc_qp_t *qp, const ismpc_qp_problem_t *p)
{
    const int n = p->dims.n;
    double worst = 0.0;
    int k;
    for (k = 0; k < qp->q; ++k) {
        const double *a = row_ptr(p, qp->ws_kind[k], qp->ws_row[k]);
        const double nrm = qp->ws_kind[k] == KIND_IN ? qp->row_norm[qp->ws_row[k]] : norm2(a, n);
        const double b = ws_rhs(p, qp->ws_kind[k], qp->ws_row[k], qp->ws_sign[k]);
        const double r = fabs(qp->ws_sign[k] * dot(a, qp->x, n) - b) / (nrm > 0.0 ? nrm : 1.0);
        worst = r > worst ? r : worst;
    }
    return worst;
}

/* Keep a copy of the matrices whose factorisation the workspace now holds. */
static void remember_matrices(ismpc_qp_t *qp, const ismpc_qp_problem_t *p, int reused, int valid)
{
    const size_t n = (size_t)p->dims.n, meq = (size_t)p->dims.meq, min = (size_t)p->dims.min;
    qp->fact_valid = valid && qp->settings.reuse_factorisation
                     && working_set_residual(qp, p) <= ISMPC_QP_REFRESH_TOL;
    if (!qp->fact_valid || reused)
        return;
    memcpy(qp->H_prev, p->H, n * n * sizeof(double));
    if (meq > 0)
        memcpy(qp->Aeq_prev, p->Aeq, meq * n * sizeof(double));
    if (min > 0)
        memcpy(qp->A_prev, p->A, min * n * sizeof(double));
    qp->dims_prev = p->dims;
}

/* Warm start: add the stored rows as equalities, solve, drop wrong-sign multipliers. */
static int warm_start(ismpc_qp_t *qp, const ismpc_qp_problem_t *p, run_state_t *st)
{
    int n = p->dims.n, e, added = 0;
    for (e = 0; e < qp->n_saved && qp->q < n; ++e) {
        int row = qp->saved_row[e], sign = qp->saved_side[e] > 0 ? -1 : 1;
        double alpha, dn;
        if (row >= p->dims.min || qp->in_ws[row] != 0 || qp->row_norm[row] == 0.0) {
            continue;
        }
        if ((sign > 0 && !isfinite(p->lb[row])) || (sign < 0 && !isfinite(p->ub[row]))) {
            continue;
        }
        if (st->iterations >= qp->settings.max_iterations
            || (qp->clock != NULL && qp->clock(qp->clock_ctx) >= qp->deadline_us)) {
            break; /* the rows left out are found again if violated, and the checks stop there */
        }
        compute_dz(qp, p->A + (size_t)row * n, sign, qp->d, qp->z);
        alpha = norm2(qp->d + qp->q, n - qp->q);
        dn = norm2(qp->d, n);
        if (alpha <= qp->settings.dep_tol * dn) {
            continue;
        }
        add_constraint(qp, qp->d, qp->z, alpha, KIND_IN, row, sign, 0.0);
        st->iterations++;
        added++;
    }
    if (added == 0) {
        return 1;
    }
    return drop_wrong_signs(qp, p, st);
}

/* Solve on the working set as equalities; drop the most negative multiplier until none is. */
static int drop_wrong_signs(ismpc_qp_t *qp, const ismpc_qp_problem_t *p, run_state_t *st)
{
    for (;;) {
        int k, worst = -1;
        double worst_u = 0.0;
        solve_working_set(qp, p);
        for (k = qp->q_eq; k < qp->q; ++k) {
            if (qp->u[k] < worst_u) {
                worst_u = qp->u[k];
                worst = k;
            }
        }
        if (worst < 0) {
            return 1;
        }
        if (must_stop(qp, st)) {
            return 0;
        }
        drop_constraint(qp, worst);
        st->iterations++;
    }
}

/* With a reused factorisation: drop working-set rows that the requested set (saved_row/side)
 * lacks, then add its missing rows and fix multiplier signs as a warm start does. */
static int move_to_requested_set(ismpc_qp_t *qp, const ismpc_qp_problem_t *p, run_state_t *st)
{
    int e, k;
    for (e = 0; e < p->dims.min; ++e)
        qp->want[e] = 0;
    for (e = 0; e < qp->n_saved; ++e)
        if (qp->saved_row[e] < p->dims.min)
            qp->want[qp->saved_row[e]] = qp->saved_side[e] > 0 ? -1 : 1;
    for (k = qp->q - 1; k >= qp->q_eq; --k) {
        if (qp->want[qp->ws_row[k]] == qp->ws_sign[k])
            continue;
        if (must_stop(qp, st)) {
            return 0;
        }
        drop_constraint(qp, k);
        st->iterations++;
    }
    /* warm_start() adds the missing rows; the re-solve on the new right-hand sides follows */
    return warm_start(qp, p, st) && drop_wrong_signs(qp, p, st);
}

/* The dual iterations: add the most violated constraint, dropping blocking ones on the way. */
static void dual_iterations(ismpc_qp_t *qp, const ismpc_qp_problem_t *p, run_state_t *st)
{
    int n = p->dims.n, k;
    for (;;) {
        int sign, row = pick_violated(qp, p, &sign);
        const double *a;
        double b, u_new = 0.0;
        if (row < 0) {
            st->status = ISMPC_QP_SOLVED;
            return;
        }
        a = p->A + (size_t)row * n;
        b = sign > 0 ? p->lb[row] : -p->ub[row];
        for (;;) {
            double s = sign * dot(a, qp->x, n) - b;
            double alpha, dn, t1 = INFINITY, t2 = INFINITY, t;
            int k_block = -1, indep;
            compute_dz(qp, a, sign, qp->d, qp->z);
            alpha = norm2(qp->d + qp->q, n - qp->q);
            dn = norm2(qp->d, n);
            indep = alpha > qp->settings.dep_tol * dn;
            solve_r(qp, qp->d, qp->r);
            for (k = qp->q_eq; k < qp->q; ++k) {
                if (qp->r[k] > 0.0) {
                    double ratio = (qp->u[k] > 0.0 ? qp->u[k] : 0.0) / qp->r[k];
                    if (ratio < t1) {
                        t1 = ratio;
                        k_block = k;
                    }
                }
            }
            if (indep) {
                t2 = s < 0.0 ? -s / (alpha * alpha) : 0.0;
            }
            if (k_block < 0 && !indep) {
                /* n_p is a combination of the working set with no multiplier to release */
                st->status = ISMPC_QP_INFEASIBLE;
                return;
            }
            if (must_stop(qp, st)) {
                return;
            }
            t = t1 < t2 ? t1 : t2;
            if (indep) {
                axpy(t, qp->z, qp->x, n);
            }
            for (k = 0; k < qp->q; ++k) {
                qp->u[k] -= t * qp->r[k];
            }
            u_new += t;
            st->iterations++;
            if (indep && t2 <= t1) {
                add_constraint(qp, qp->d, qp->z, alpha, KIND_IN, row, sign, u_new);
                break;
            }
            qp->u[k_block] = 0.0;
            drop_constraint(qp, k_block);
        }
    }
}

static double max_violation(const ismpc_qp_problem_t *p, const double *x)
{
    int n = p->dims.n, i;
    double worst = 0.0;
    for (i = 0; i < p->dims.meq; ++i) {
        double v = fabs(dot(p->Aeq + (size_t)i * n, x, n) - p->beq[i]);
        worst = v > worst ? v : worst;
    }
    for (i = 0; i < p->dims.min; ++i) {
        double ax = dot(p->A + (size_t)i * n, x, n);
        double v = p->lb[i] - ax;
        worst = v > worst ? v : worst;
        v = ax - p->ub[i];
        worst = v > worst ? v : worst;
    }
    return worst;
}

static double objective(const ismpc_qp_problem_t *p, const double *x)
{
    int n = p->dims.n, i;
    double obj = 0.0;
    for (i = 0; i < n; ++i) {
        obj += x[i] * (0.5 * dot(p->H + (size_t)i * n, x, n) + p->f[i]);
    }
    return obj;
}

ismpc_status ismpc_qp_solve(ismpc_qp_t *qp, const ismpc_qp_problem_t *prob, double *x,
                            double *y_eq, double *y_in, ismpc_qp_info_t *info)
{
    int n, meq, min, i, k, reuse;
    ismpc_status rc;
    run_state_t st;

    if (info != NULL) {
        memset(info, 0, sizeof(*info));
        info->status = ISMPC_QP_BAD_INPUT;
    }
    if (qp == NULL || prob == NULL || x == NULL || info == NULL) {
        return ISMPC_ERR_ARG;
    }
    n = prob->dims.n;
    meq = prob->dims.meq;
    min = prob->dims.min;
    if (n < 1 || meq < 0 || min < 0) {
        return ISMPC_ERR_ARG;
    }
    if (n > qp->max_dims.n || meq > qp->max_dims.meq || min > qp->max_dims.min) {
        return ISMPC_ERR_DIMS;
    }
    if (prob->H == NULL || prob->f == NULL
        || (meq > 0 && (prob->Aeq == NULL || prob->beq == NULL))
        || (min > 0 && (prob->A == NULL || prob->lb == NULL || prob->ub == NULL))) {
        return ISMPC_ERR_ARG;
    }
    rc = check_input(prob);
    if (rc != ISMPC_OK) {
        return rc;
    }
    reuse = can_reuse_factorisation(qp, prob);
    qp->n = n;
    if (!reuse && !factor_hessian(qp, prob->H, n)) {
        qp->fact_valid = 0;
        return ISMPC_ERR_NUMERIC;
    }

    /* x0 = -J J' f, the unconstrained minimiser */
    for (i = 0; i < n; ++i) {
        qp->w[i] = dot(qp->J + (size_t)i * n, prob->f, n);
    }
    memset(qp->x0, 0, (size_t)n * sizeof(double));
    for (i = 0; i < n; ++i) {
        axpy(-qp->w[i], qp->J + (size_t)i * n, qp->x0, n);
    }
    memcpy(qp->x, qp->x0, (size_t)n * sizeof(double));
    st.status = ISMPC_QP_SOLVED;
    st.iterations = 0;
    if (reuse) {
        /* same matrices: J, R and the working set of the last optimum stay valid; only the
         * right-hand sides moved. A working set given since (an MPC's time shift, say) is reached
         * by dropping and adding the rows that differ; then re-solve and continue from there. */
        if ((qp->ws_from_user ? move_to_requested_set(qp, prob, &st) : drop_wrong_signs(qp, prob, &st))) {
            dual_iterations(qp, prob, &st);
        }
    } else {
        memset(qp->R, 0, (size_t)n * n * sizeof(double));
        qp->q = 0;
        qp->q_eq = 0;
        for (i = 0; i < min; ++i) {
            qp->in_ws[i] = 0;
            qp->row_norm[i] = norm2(prob->A + (size_t)i * n, n);
        }
        /* a zero row cannot be repaired by any x */
        for (i = 0; i < min; ++i) {
            if (qp->row_norm[i] == 0.0
                && (prob->lb[i] > qp->settings.feas_tol || prob->ub[i] < -qp->settings.feas_tol)) {
                st.status = ISMPC_QP_INFEASIBLE;
            }
        }
        if (st.status == ISMPC_QP_SOLVED && add_equalities(qp, prob, &st)
            && (!qp->settings.warm_start || warm_start(qp, prob, &st))) {
            dual_iterations(qp, prob, &st);
        }
    }
    remember_matrices(qp, prob, reuse, st.status == ISMPC_QP_SOLVED);
    qp->ws_from_user = 0;

    memcpy(x, qp->x, (size_t)n * sizeof(double));
    if (y_eq != NULL) {
        memset(y_eq, 0, (size_t)meq * sizeof(double));
    }
    if (y_in != NULL) {
        memset(y_in, 0, (size_t)min * sizeof(double));
    }
    qp->n_saved = 0;
    for (k = 0; k < qp->q; ++k) {
        double y = -qp->ws_sign[k] * qp->u[k];
        if (qp->ws_kind[k] == KIND_EQ) {
            if (y_eq != NULL) {
                y_eq[qp->ws_row[k]] = y;
            }
        } else {
            if (y_in != NULL) {
                y_in[qp->ws_row[k]] = y;
            }
            qp->saved_row[qp->n_saved] = qp->ws_row[k];
            qp->saved_side[qp->n_saved] = qp->ws_sign[k] > 0 ? -1 : 1;
            qp->n_saved++;
        }
    }
    info->status = st.status;
    info->iterations = st.iterations;
    info->n_active = qp->q - qp->q_eq;
    info->objective = objective(prob, x);
    info->max_violation = max_violation(prob, x);
    return ISMPC_OK;
}
