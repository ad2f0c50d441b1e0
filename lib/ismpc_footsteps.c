/*
 * Candidate footstep generation, Sec. III: timing rule (1), template model (2), orientation and
 * position QPs. Conventions and the resolution of the paper's Delta_j are in the header.
 */
#include "ismpc_footsteps.h"

#include <math.h>
#include <string.h>

#include "ismpc_arena.h"
#include "ismpc_internal.h"

struct ismpc_footsteps {
    ismpc_params_t p;
    int max_count;        /* F_max */
    ismpc_qp_t *qp_theta; /* orientation QP, n = min = F_max */
    ismpc_qp_t *qp_pos;   /* position QP, n = min = 2 F_max */
    double *t_s;          /* [F_max + 1] t_s^0 .. t_s^F */
    double *T_s;          /* [F_max + 1] T_s^j = t_s^j - t_s^{j-1} from rule (1) (entry 0 unused) */
    double *path;         /* [3 (F_max + 1)] reference path pose at each t_s^j */
    double *theta;        /* [F_max + 1] theta_0 .. theta_F */
    int *side;            /* [F_max + 1] +1 left, -1 right */
    /* QP data, sized for the position QP (n = 2 F_max, min = 2 F_max) */
    double *H, *f, *A, *lb, *ub, *x, *y_in, *target;
};

/* ---- memory ------------------------------------------------------------------------------- */

static int max_count_of(const ismpc_params_t *p)
{
    const double t_min = ismpc_footsteps_step_duration(p, ISMPC_FOOTSTEPS_SIZING_SPEED);
    const double n = ceil(p->Tp / t_min - 1e-9);
    if (!(n >= 0.0) || n > 1e5)
        return 0;
    return (int)n + 2;
}

/* Lay out (mem NULL: measure) the workspace; returns the bytes it needs, 0 on failure. */
static size_t layout(const ismpc_params_t *p, void *mem, size_t mem_size, ismpc_footsteps_t **out)
{
    const int F = max_count_of(p);
    const size_t n = 2u * (size_t)F, m1 = (size_t)F + 1u;
    ismpc_qp_dims_t dt, dp;
    size_t bt, bp, need;
    void *mt, *mp;
    ismpc_footsteps_t dummy, *w;
    ismpc_arena_t a;

    if (F <= 0)
        return 0;
    ismpc_arena_init(&a, mem, mem_size);
    w = ismpc_arena_take(&a, sizeof *w);
    if (!mem)
        w = &dummy;
    else if (!w)
        return 0;
    w->t_s = ismpc_arena_take(&a, m1 * sizeof(double));
    w->T_s = ismpc_arena_take(&a, m1 * sizeof(double));
    w->path = ismpc_arena_take(&a, 3u * m1 * sizeof(double));
    w->theta = ismpc_arena_take(&a, m1 * sizeof(double));
    w->side = ismpc_arena_take(&a, m1 * sizeof(int));
    w->H = ismpc_arena_take(&a, n * n * sizeof(double));
    w->f = ismpc_arena_take(&a, n * sizeof(double));
    w->A = ismpc_arena_take(&a, n * n * sizeof(double));
    w->lb = ismpc_arena_take(&a, n * sizeof(double));
    w->ub = ismpc_arena_take(&a, n * sizeof(double));
    w->x = ismpc_arena_take(&a, n * sizeof(double));
    w->y_in = ismpc_arena_take(&a, n * sizeof(double));
    w->target = ismpc_arena_take(&a, n * sizeof(double));
    dt.n = F;
    dt.meq = 0;
    dt.min = F;
    dp.n = 2 * F;
    dp.meq = 0;
    dp.min = 2 * F;
    bt = ismpc_qp_work_size(&dt);
    bp = ismpc_qp_work_size(&dp);
    if (bt == 0 || bp == 0)
        return 0;
    mt = ismpc_arena_take(&a, bt);
    mp = ismpc_arena_take(&a, bp);
    need = ismpc_arena_need(&a);
    if (need == 0)
        return 0;
    if (mem) {
        ismpc_qp_settings_t qs = ismpc_qp_settings_default();
        qs.max_iterations = p->qp_max_iterations;
        qs.feas_tol = 1e-12; /* data are O(1): (7) must hold far tighter than callers check it */
        qs.warm_start = 0;   /* output depends on the request only (see the header) */
        qs.reuse_factorisation = 0;
        if (ismpc_qp_init(&w->qp_theta, mt, bt, &dt, &qs) != ISMPC_OK
            || ismpc_qp_init(&w->qp_pos, mp, bp, &dp, &qs) != ISMPC_OK)
            return 0;
        w->max_count = F;
        *out = w;
    }
    return need;
}

int ismpc_footsteps_max_count(const ismpc_params_t *p)
{
    if (!p || ismpc_params_validate(p, NULL, 0) != ISMPC_OK)
        return 0;
    return max_count_of(p);
}

size_t ismpc_footsteps_work_size(const ismpc_params_t *p)
{
    if (!p || ismpc_params_validate(p, NULL, 0) != ISMPC_OK)
        return 0;
    return layout(p, NULL, 0, NULL);
}

ismpc_status ismpc_footsteps_init(ismpc_footsteps_t **fs, void *mem, size_t mem_size,
                                  const ismpc_params_t *p, char *err, size_t errlen)
{
    ismpc_footsteps_t *w = NULL;
    size_t need;
    ismpc_status st;
    if (!fs || !mem || !p) {
        ismpc_internal_msg(err, errlen, "footsteps init: NULL %s", !fs ? "handle" : !mem ? "memory" : "params");
        return ISMPC_ERR_ARG;
    }
    st = ismpc_params_validate(p, err, errlen);
    if (st != ISMPC_OK)
        return st;
    need = ismpc_footsteps_work_size(p);
    if (need == 0) {
        ismpc_internal_msg(err, errlen, "footsteps init: Tp / shortest step gives no usable footstep count");
        return ISMPC_ERR_PARAM;
    }
    if (mem_size < need) {
        ismpc_internal_msg(err, errlen, "footsteps workspace needs %zu bytes, got %zu", need, mem_size);
        return ISMPC_ERR_MEMORY;
    }
    if (layout(p, mem, mem_size, &w) == 0 || !w) {
        ismpc_internal_msg(err, errlen, "footsteps workspace layout failed");
        return ISMPC_ERR_MEMORY;
    }
    w->p = *p;
    *fs = w;
    return ISMPC_OK;
}

int ismpc_footsteps_capacity(const ismpc_footsteps_t *fs)
{
    return fs ? fs->max_count : 0;
}

/* ---- velocity profile and template model ------------------------------------------------- */

double ismpc_footsteps_double_support(const ismpc_params_t *p, double T_s)
{
    double split, room;
    if (!p || !(T_s > 0.0))
        return NAN;
    /* the paper's split (Sec. VIII: 60/40; computed as before T_ss_min existed, so that
       T_ss_min = 0 gives the same ticks to the last bit), shortened so that the single support
       lasts at least T_ss_min */
    split = (1.0 - p->ss_fraction) * T_s;
    room = T_s > p->T_ss_min ? T_s - p->T_ss_min : 0.0;
    return split < room ? split : room;
}

double ismpc_footsteps_step_duration(const ismpc_params_t *p, double v)
{
    if (!p || !(v >= 0.0))
        return NAN;
    return p->Ts_bar * (p->alpha + p->v_bar) / (p->alpha + v); /* rule (1) */
}

static int segments_finite(const ismpc_velocity_segment_t *seg, int count)
{
    int i;
    for (i = 0; i < count; i++)
        if (!isfinite(seg[i].t) || !isfinite(seg[i].vx) || !isfinite(seg[i].vy)
            || !isfinite(seg[i].omega))
            return 0;
    return 1;
}

/* Index of the segment in force just after (strict = 0: at) or just before (strict = 1) t:
 * the latest start <= t (or < t), later entries winning ties; -1 if none (zero velocity). */
static int segment_at(const ismpc_velocity_segment_t *seg, int count, double t, int strict)
{
    int i, best = -1;
    for (i = 0; i < count; i++) {
        const int ok = strict ? seg[i].t < t : seg[i].t <= t;
        if (ok && (best < 0 || seg[i].t >= seg[best].t))
            best = i;
    }
    return best;
}

static void velocity_of(const ismpc_velocity_segment_t *seg, int i, double vel[3])
{
    vel[0] = i >= 0 ? seg[i].vx : 0.0;
    vel[1] = i >= 0 ? seg[i].vy : 0.0;
    vel[2] = i >= 0 ? seg[i].omega : 0.0;
}

ismpc_status ismpc_footsteps_velocity(const ismpc_velocity_segment_t *seg, int count, double t,
                                      double vel[3])
{
    if (!vel || count < 0 || (count > 0 && !seg))
        return ISMPC_ERR_ARG;
    if (!isfinite(t) || !segments_finite(seg, count))
        return ISMPC_ERR_NUMERIC;
    velocity_of(seg, segment_at(seg, count, t, 0), vel);
    return ISMPC_OK;
}

/* Exact solution of (2) over h seconds (any sign) at constant (vx, vy, omega). With phi = omega h,
 * int_0^h R(omega tau) dtau = h [S -C; C S], S = sin(phi)/phi, C = (1 - cos(phi))/phi. */
static void arc(double pose[3], const double vel[3], double h)
{
    const double phi = vel[2] * h;
    double S, C, bx, by;
    const double c = cos(pose[2]), s = sin(pose[2]);
    if (fabs(phi) < 1e-4) {
        const double p2 = phi * phi;
        S = 1.0 - p2 / 6.0 * (1.0 - p2 / 20.0);
        C = 0.5 * phi * (1.0 - p2 / 12.0 * (1.0 - p2 / 30.0));
    } else {
        const double sh = sin(0.5 * phi);
        S = sin(phi) / phi;
        C = 2.0 * sh * sh / phi; /* 1 - cos(phi) without cancellation */
    }
    bx = h * (S * vel[0] - C * vel[1]);
    by = h * (C * vel[0] + S * vel[1]);
    pose[0] += c * bx - s * by;
    pose[1] += s * bx + c * by;
    pose[2] += phi;
}

/* Walk the pieces between t0 and t1 (inputs already checked). */
static void integrate(const ismpc_velocity_segment_t *seg, int count, const double pose0[3],
                      double t0, double t1, double pose1[3])
{
    double pose[3], vel[3], cur = t0;
    int i;
    pose[0] = pose0[0];
    pose[1] = pose0[1];
    pose[2] = pose0[2];
    if (t1 >= t0) {
        while (cur < t1) {
            double next = t1;
            for (i = 0; i < count; i++)
                if (seg[i].t > cur && seg[i].t < next)
                    next = seg[i].t;
            velocity_of(seg, segment_at(seg, count, cur, 0), vel);
            arc(pose, vel, next - cur);
            cur = next;
        }
    } else {
        while (cur > t1) {
            double prev = t1;
            for (i = 0; i < count; i++)
                if (seg[i].t < cur && seg[i].t > prev)
                    prev = seg[i].t;
            velocity_of(seg, segment_at(seg, count, cur, 1), vel);
            arc(pose, vel, prev - cur);
            cur = prev;
        }
    }
    pose1[0] = pose[0];
    pose1[1] = pose[1];
    pose1[2] = pose[2];
}

ismpc_status ismpc_footsteps_integrate(const ismpc_velocity_segment_t *seg, int count,
                                       const double pose0[3], double t0, double t1, double pose1[3])
{
    if (!pose0 || !pose1 || count < 0 || (count > 0 && !seg))
        return ISMPC_ERR_ARG;
    if (!isfinite(t0) || !isfinite(t1) || !isfinite(pose0[0]) || !isfinite(pose0[1])
        || !isfinite(pose0[2]) || !segments_finite(seg, count))
        return ISMPC_ERR_NUMERIC;
    integrate(seg, count, pose0, t0, t1, pose1);
    return ISMPC_OK;
}

/* ---- the two QPs -------------------------------------------------------------------------- */

/*
 * Both costs are sum_j (u_j - u_{j-1} - b_j)^2 over j = 1..F with u_0 fixed, i.e. |D u - b~|^2
 * where D is the lower bidiagonal difference matrix and b~_1 = b_1 + u_0. In the solver's form
 * 1/2 u'Hu + f'u: H = 2 D'D (4 on the diagonal, 2 in the last entry, -2 beside it), f = -2 D'b~.
 * Writes the F x F block at (off, off) of an n x n H and entries off..off+F-1 of f.
 */
static void difference_cost(double *H, double *f, int n, int off, int F, const double *b, double u0)
{
    int j;
    for (j = 0; j < F; j++) {
        const int r = off + j;
        const double bj = b[j] + (j == 0 ? u0 : 0.0);
        H[r * n + r] = j < F - 1 ? 4.0 : 2.0;
        if (j < F - 1) {
            H[r * n + r + 1] = -2.0;
            H[(r + 1) * n + r] = -2.0;
        }
        f[r] = -2.0 * (bj - (j < F - 1 ? b[j + 1] : 0.0));
    }
}

static ismpc_status solve(ismpc_footsteps_t *w, ismpc_qp_t *qp, int n, ismpc_qp_info_t *qinfo,
                          double *kkt_max, const char *what, char *err, size_t errlen)
{
    ismpc_qp_problem_t prob;
    ismpc_qp_kkt_t kkt;
    ismpc_status st;
    prob.dims.n = n;
    prob.dims.meq = 0;
    prob.dims.min = n;
    prob.H = w->H;
    prob.f = w->f;
    prob.Aeq = NULL;
    prob.beq = NULL;
    prob.A = w->A;
    prob.lb = w->lb;
    prob.ub = w->ub;
    st = ismpc_qp_solve(qp, &prob, w->x, NULL, w->y_in, qinfo);
    if (st == ISMPC_OK && qinfo->status != ISMPC_QP_SOLVED)
        st = ISMPC_ERR_NUMERIC;
    if (st != ISMPC_OK) {
        ismpc_internal_msg(err, errlen, "%s QP not solved: %s (%s)", what,
                           ismpc_qp_result_str(qinfo->status), ismpc_status_str(st));
        return st;
    }
    if (ismpc_qp_kkt_residual(&prob, w->x, NULL, w->y_in, &kkt) == ISMPC_OK && kkt.max > *kkt_max)
        *kkt_max = kkt.max;
    return ISMPC_OK;
}

/*
 * Orientation QP (Sec. III-B). Variables x = (theta_1 .. theta_F); row j-1 is the increment
 * theta_j - theta_{j-1} in [-theta_max, theta_max] (theta_0 moved into the bounds of row 0).
 */
static ismpc_status orientation_qp(ismpc_footsteps_t *w, int F, ismpc_footsteps_info_t *info,
                                   char *err, size_t errlen)
{
    const double tmax = w->p.theta_max, th0 = w->theta[0];
    ismpc_status st;
    int j;
    memset(w->H, 0, (size_t)F * (size_t)F * sizeof(double));
    memset(w->A, 0, (size_t)F * (size_t)F * sizeof(double));
    for (j = 1; j <= F; j++) /* int_{t_s^{j-1}}^{t_s^j} omega: heading change of the exact path */
        w->target[j - 1] = w->path[3 * j + 2] - w->path[3 * (j - 1) + 2];
    difference_cost(w->H, w->f, F, 0, F, w->target, th0);
    for (j = 0; j < F; j++) {
        w->A[j * F + j] = 1.0;
        if (j > 0)
            w->A[j * F + j - 1] = -1.0;
        w->lb[j] = -tmax + (j == 0 ? th0 : 0.0);
        w->ub[j] = tmax + (j == 0 ? th0 : 0.0);
    }
    st = solve(w, w->qp_theta, F, &info->orientation_qp, &info->kkt_max, "orientation", err, errlen);
    if (st != ISMPC_OK)
        return st;
    for (j = 1; j <= F; j++)
        w->theta[j] = w->x[j - 1];
    return ISMPC_OK;
}

/*
 * Position QP (Sec. III-B). Variables x = (x_1 .. x_F, y_1 .. y_F). Rows 2(j-1), 2(j-1)+1 are the
 * kinematic constraint (7) of footstep j along its predecessor's x and y axes (p_0 fixed: moved
 * into the bounds of rows 0 and 1).
 */
static ismpc_status position_qp(ismpc_footsteps_t *w, int F, double x0, double y0,
                                ismpc_footsteps_info_t *info, char *err, size_t errlen)
{
    const int n = 2 * F;
    const double half = 0.5 * w->p.ell;
    ismpc_status st;
    int j;
    memset(w->H, 0, (size_t)n * (size_t)n * sizeof(double));
    memset(w->A, 0, (size_t)n * (size_t)n * sizeof(double));
    for (j = 1; j <= F; j++) {
        /* Delta_j: path displacement plus the change of the feet's ell/2 side offsets */
        const double *c1 = w->path + 3 * j, *c0 = w->path + 3 * (j - 1);
        const double s1 = w->side[j], s0 = w->side[j - 1];
        w->target[j - 1] = c1[0] - c0[0] - s1 * half * sin(w->theta[j]) + s0 * half * sin(w->theta[j - 1]);
        w->target[F + j - 1] = c1[1] - c0[1] + s1 * half * cos(w->theta[j]) - s0 * half * cos(w->theta[j - 1]);
    }
    difference_cost(w->H, w->f, n, 0, F, w->target, x0);
    difference_cost(w->H, w->f, n, F, F, w->target + F, y0);
    for (j = 1; j <= F; j++) {
        /* kinematic constraint (7) in footstep j-1's frame, as in lib/ismpc_mpc_build.c */
        const double c = cos(w->theta[j - 1]), sn = sin(w->theta[j - 1]);
        const double sign = w->side[j];
        double *rx = w->A + (size_t)(2 * (j - 1)) * (size_t)n, *ry = rx + n;
        double off_x = 0.0, off_y = 0.0;
        const int vx = j - 1, vy = F + j - 1;
        rx[vx] = c;
        rx[vy] = sn;
        ry[vx] = -sn;
        ry[vy] = c;
        if (j > 1) {
            rx[vx - 1] = -c;
            rx[vy - 1] = -sn;
            ry[vx - 1] = sn;
            ry[vy - 1] = -c;
        } else {
            off_x = -(c * x0 + sn * y0);
            off_y = -(-sn * x0 + c * y0);
        }
        w->lb[2 * (j - 1)] = -0.5 * w->p.d_ax - off_x;
        w->ub[2 * (j - 1)] = 0.5 * w->p.d_ax - off_x;
        w->lb[2 * (j - 1) + 1] = sign * w->p.ell - 0.5 * w->p.d_ay - off_y;
        w->ub[2 * (j - 1) + 1] = sign * w->p.ell + 0.5 * w->p.d_ay - off_y;
    }
    st = solve(w, w->qp_pos, n, &info->position_qp, &info->kkt_max, "position", err, errlen);
    return st;
}

/* ---- generation --------------------------------------------------------------------------- */

static ismpc_status check_request(const ismpc_footsteps_request_t *r, double Tp, char *err,
                                  size_t errlen)
{
    const ismpc_footsteps_support_t *s = &r->support;
    int i;
    if (r->n_seg < 0 || (r->n_seg > 0 && !r->seg)) {
        ismpc_internal_msg(err, errlen, "velocity profile: %d segments at %p", r->n_seg, (const void *)r->seg);
        return ISMPC_ERR_ARG;
    }
    if (!isfinite(r->t_now)) {
        ismpc_internal_msg(err, errlen, "t_now is not finite (%g)", r->t_now);
        return ISMPC_ERR_NUMERIC;
    }
    for (i = 0; i < 3; i++)
        if (!isfinite(r->template_pose[i])) {
            ismpc_internal_msg(err, errlen, "template_pose[%d] is not finite (%g)", i, r->template_pose[i]);
            return ISMPC_ERR_NUMERIC;
        }
    if (!isfinite(s->x) || !isfinite(s->y) || !isfinite(s->theta) || !isfinite(s->t_ss)) {
        ismpc_internal_msg(err, errlen, "support foot: non-finite value (x %g, y %g, theta %g, t_ss %g)",
                           s->x, s->y, s->theta, s->t_ss);
        return ISMPC_ERR_NUMERIC;
    }
    for (i = 0; i < r->n_seg; i++)
        if (!segments_finite(r->seg + i, 1)) {
            ismpc_internal_msg(err, errlen, "velocity segment %d: non-finite value (t %g, vx %g, vy %g, omega %g)",
                               i, r->seg[i].t, r->seg[i].vx, r->seg[i].vy, r->seg[i].omega);
            return ISMPC_ERR_NUMERIC;
        }
    if (s->foot != ISMPC_FOOT_LEFT && s->foot != ISMPC_FOOT_RIGHT) {
        ismpc_internal_msg(err, errlen, "support foot: side %d is neither left (%d) nor right (%d)", s->foot,
                           ISMPC_FOOT_LEFT, ISMPC_FOOT_RIGHT);
        return ISMPC_ERR_ARG;
    }
    /* t_ss may lie ahead of t_now: in the double support after the support foot's touchdown (or
     * the initial double support) its single support has not started yet */
    if (s->t_ss > r->t_now + Tp) {
        ismpc_internal_msg(err, errlen, "support foot: t_ss %g s is after the preview (t_now %g s + Tp %g s)",
                           s->t_ss, r->t_now, Tp);
        return ISMPC_ERR_ARG;
    }
    return ISMPC_OK;
}

/* Timestamps t_s^1 .. t_s^F by iterating rule (1) from t_s^0 (Sec. III-A). */
static ismpc_status timestamps(ismpc_footsteps_t *w, const ismpc_footsteps_request_t *r, int cap,
                               int *count, char *err, size_t errlen)
{
    const double t_end = r->t_now + w->p.Tp + ISMPC_FOOTSTEPS_TIME_TOL;
    const int limit = cap < w->max_count ? cap : w->max_count;
    double t = r->support.t_ss;
    int F = 0;
    w->t_s[0] = t;
    for (;;) {
        double vel[3], v, T, next;
        velocity_of(r->seg, segment_at(r->seg, r->n_seg, t, 0), vel);
        v = hypot(vel[0], vel[1]);
        T = ismpc_footsteps_step_duration(&w->p, v);
        next = t + T;
        if (!(next <= t_end))
            break; /* first timestamp beyond the preview: discarded */
        if (F >= limit) {
            if (limit < w->max_count)
                ismpc_internal_msg(err, errlen, "more than %d footsteps in the preview: the output array holds %d",
                                   cap, cap);
            else
                ismpc_internal_msg(err, errlen,
                                   "more than %d footsteps in the preview (speed %g m/s at t = %g s, t_s^0 = %g s): "
                                   "the workspace is sized for speeds up to %g m/s over Tp = %g s",
                                   w->max_count, v, t, r->support.t_ss, ISMPC_FOOTSTEPS_SIZING_SPEED, w->p.Tp);
            return ISMPC_ERR_DIMS;
        }
        F++;
        w->t_s[F] = next;
        w->T_s[F] = T;
        t = next;
    }
    *count = F;
    return ISMPC_OK;
}

ismpc_status ismpc_footsteps_generate(ismpc_footsteps_t *fs, const ismpc_footsteps_request_t *req,
                                      ismpc_footsteps_candidate_t *out, int cap,
                                      ismpc_footsteps_info_t *info, char *err, size_t errlen)
{
    ismpc_footsteps_info_t local;
    ismpc_status st;
    int F = 0, j;
    if (!info)
        info = &local;
    memset(info, 0, sizeof *info);
    if (!fs || !req || cap < 0 || (cap > 0 && !out)) {
        ismpc_internal_msg(err, errlen, "footsteps generate: NULL %s or cap %d",
                           !fs ? "handle" : !req ? "request" : "output", cap);
        return ISMPC_ERR_ARG;
    }
    st = check_request(req, fs->p.Tp, err, errlen);
    if (st != ISMPC_OK)
        return st;
    st = timestamps(fs, req, cap, &F, err, errlen);
    if (st != ISMPC_OK)
        return st;

    /* reference path (2) at every timestamp, each integrated from the template pose at t_now */
    for (j = 0; j <= F; j++)
        integrate(req->seg, req->n_seg, req->template_pose, req->t_now, fs->t_s[j], fs->path + 3 * j);
    fs->theta[0] = req->support.theta;
    for (j = 0; j <= F; j++) /* left +1, right -1, alternating from the support foot */
        fs->side[j] = ((req->support.foot == ISMPC_FOOT_LEFT) == (j % 2 == 0)) ? 1 : -1;
    if (F == 0) {
        info->count = 0;
        return ISMPC_OK;
    }
    st = orientation_qp(fs, F, info, err, errlen);
    if (st != ISMPC_OK)
        return st;
    st = position_qp(fs, F, req->support.x, req->support.y, info, err, errlen);
    if (st != ISMPC_OK)
        return st;
    for (j = 1; j <= F; j++) {
        ismpc_footsteps_candidate_t *c = &out[j - 1];
        c->x = fs->x[j - 1];
        c->y = fs->x[F + j - 1];
        c->theta = fs->theta[j];
        c->foot = fs->side[j] > 0 ? ISMPC_FOOT_LEFT : ISMPC_FOOT_RIGHT;
        c->t_ss = fs->t_s[j];
        c->T_s = fs->T_s[j];
        c->t_land = c->t_ss - ismpc_footsteps_double_support(&fs->p, c->T_s);
        c->path[0] = fs->path[3 * j];
        c->path[1] = fs->path[3 * j + 1];
        c->path[2] = fs->path[3 * j + 2];
    }
    info->count = F;
    return ISMPC_OK;
}
