/* Candidate footstep generation (Sec. III): rule (1), the template model (2), the two QPs. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc.h"
#include "ismpc_footsteps.h"
#include "ismpc_test_util.h"

#define CAP 64

/* A generator for a preset, with its memory. */
typedef struct {
    ismpc_params_t p;
    void *mem;
    ismpc_footsteps_t *fs;
} gen_t;

/* A generator for g->p as it is. */
static void gen_init(gen_t *g)
{
    char err[256] = "";
    size_t size;
    size = ismpc_footsteps_work_size(&g->p);
    ck_assert(size > 0);
    g->mem = malloc(size);
    ck_assert_ptr_nonnull(g->mem);
    ck_assert_msg(ismpc_footsteps_init(&g->fs, g->mem, size, &g->p, err, sizeof err) == ISMPC_OK, "%s", err);
}

static void gen_open(gen_t *g, const char *preset)
{
    ck_assert_int_eq(ismpc_params_preset(&g->p, preset), ISMPC_OK);
    gen_init(g);
}

static void gen_close(gen_t *g)
{
    free(g->mem);
    g->mem = NULL;
}

/* Support foot `foot` lying ell/2 to its side of the template pose (x, y, th) at t_now = t_ss = t0. */
static void request_at(ismpc_footsteps_request_t *r, const ismpc_params_t *p, const ismpc_velocity_segment_t *seg,
                       int n_seg, int foot, double t0)
{
    const double s = foot == ISMPC_FOOT_LEFT ? 1.0 : -1.0;
    memset(r, 0, sizeof *r);
    r->t_now = t0;
    r->template_pose[0] = r->template_pose[1] = r->template_pose[2] = 0.0;
    r->support.x = 0.0;
    r->support.y = s * 0.5 * p->ell;
    r->support.theta = 0.0;
    r->support.foot = foot;
    r->support.t_ss = t0;
    r->seg = seg;
    r->n_seg = n_seg;
}

static double clamp(double v, double lo, double hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

/* Checks every generated output must pass, against independent computations:
 * - timing: T_s from rule (1) at the step's start, t_land, the stop rule;
 * - alternation of the feet;
 * - (7) of every footstep in its predecessor's frame to 1e-9;
 * - both QPs are separable per step, so their optimum is each increment clamped to its own box
 *   (a rotation keeps distances): theta increments and the positions must match that. */
static void check_invariants(const ismpc_params_t *p, const ismpc_footsteps_request_t *r,
                             const ismpc_footsteps_candidate_t *c, const ismpc_footsteps_info_t *info)
{
    const int F = info->count;
    double prev_x = r->support.x, prev_y = r->support.y, prev_th = r->support.theta;
    double prev_t = r->support.t_ss, prev_path[3], vel[3];
    int prev_foot = r->support.foot, j;
    ck_assert_int_eq(ismpc_footsteps_integrate(r->seg, r->n_seg, r->template_pose, r->t_now, r->support.t_ss,
                                               prev_path),
                     ISMPC_OK);
    if (F > 0) {
        ck_assert_int_eq(info->orientation_qp.status, ISMPC_QP_SOLVED);
        ck_assert_int_eq(info->position_qp.status, ISMPC_QP_SOLVED);
        ck_assert_msg(info->kkt_max < 1e-9, "KKT residual %g", info->kkt_max);
    }
    for (j = 0; j < F; j++) {
        const double s = c[j].foot == ISMPC_FOOT_LEFT ? 1.0 : -1.0;
        const double s0 = prev_foot == ISMPC_FOOT_LEFT ? 1.0 : -1.0;
        const double cp = cos(prev_th), sp = sin(prev_th), h = 0.5 * p->ell;
        const double dx = c[j].x - prev_x, dy = c[j].y - prev_y;
        const double lx = cp * dx + sp * dy, ly = -sp * dx + cp * dy;
        double T, T_ss, path[3], tx, ty, bx, by, w;
        ck_assert_int_ne(c[j].foot, prev_foot);
        ck_assert(c[j].foot == ISMPC_FOOT_LEFT || c[j].foot == ISMPC_FOOT_RIGHT);
        /* timing */
        ck_assert_int_eq(ismpc_footsteps_velocity(r->seg, r->n_seg, prev_t, vel), ISMPC_OK);
        T = p->Ts_bar * (p->alpha + p->v_bar) / (p->alpha + sqrt(vel[0] * vel[0] + vel[1] * vel[1]));
        ck_assert_double_eq_tol(c[j].T_s, T, 1e-12);
        ck_assert_double_eq_tol(c[j].t_ss, prev_t + T, 1e-9);
        /* single support: the ss_fraction split, at least T_ss_min, at most the step */
        T_ss = fmax(p->ss_fraction * T, fmin(p->T_ss_min, T));
        ck_assert_double_eq_tol(c[j].t_land, c[j].t_ss - (T - T_ss), 1e-12);
        ck_assert(c[j].t_land <= c[j].t_ss && c[j].t_land > prev_t);
        ck_assert(c[j].t_ss <= r->t_now + p->Tp + ISMPC_FOOTSTEPS_TIME_TOL);
        /* kinematic constraint (7) */
        ck_assert_msg(lx >= -0.5 * p->d_ax - 1e-9 && lx <= 0.5 * p->d_ax + 1e-9, "step %d: x %g in frame", j + 1, lx);
        ck_assert_msg(ly >= s * p->ell - 0.5 * p->d_ay - 1e-9 && ly <= s * p->ell + 0.5 * p->d_ay + 1e-9,
                      "step %d: y %g in frame (side %g)", j + 1, ly, s);
        /* path */
        ck_assert_int_eq(ismpc_footsteps_integrate(r->seg, r->n_seg, r->template_pose, r->t_now, c[j].t_ss, path),
                         ISMPC_OK);
        ck_assert_double_eq_tol(c[j].path[0], path[0], 1e-12);
        ck_assert_double_eq_tol(c[j].path[1], path[1], 1e-12);
        ck_assert_double_eq_tol(c[j].path[2], path[2], 1e-12);
        /* orientation: clamped omega integral */
        w = path[2] - prev_path[2];
        ck_assert_double_eq_tol(c[j].theta - prev_th, clamp(w, -p->theta_max, p->theta_max), 1e-9);
        /* position: Delta_j, clamped to (7)'s box in the predecessor's frame */
        tx = path[0] - prev_path[0] - s * h * sin(c[j].theta) + s0 * h * sin(prev_th);
        ty = path[1] - prev_path[1] + s * h * cos(c[j].theta) - s0 * h * cos(prev_th);
        bx = clamp(cp * tx + sp * ty, -0.5 * p->d_ax, 0.5 * p->d_ax);
        by = clamp(-sp * tx + cp * ty, s * p->ell - 0.5 * p->d_ay, s * p->ell + 0.5 * p->d_ay);
        ck_assert_double_eq_tol(lx, bx, 1e-9);
        ck_assert_double_eq_tol(ly, by, 1e-9);
        prev_x = c[j].x;
        prev_y = c[j].y;
        prev_th = c[j].theta;
        prev_t = c[j].t_ss;
        prev_foot = c[j].foot;
        memcpy(prev_path, path, sizeof path);
    }
    /* the next timestamp would be beyond the preview */
    ck_assert_int_eq(ismpc_footsteps_velocity(r->seg, r->n_seg, prev_t, vel), ISMPC_OK);
    ck_assert(prev_t + ismpc_footsteps_step_duration(p, hypot(vel[0], vel[1]))
              > r->t_now + p->Tp + ISMPC_FOOTSTEPS_TIME_TOL);
}

/* Generate and check; returns F. */
static int run(gen_t *g, const ismpc_footsteps_request_t *r, ismpc_footsteps_candidate_t *c,
               ismpc_footsteps_info_t *info)
{
    char err[256] = "";
    ismpc_status st = ismpc_footsteps_generate(g->fs, r, c, CAP, info, err, sizeof err);
    ck_assert_msg(st == ISMPC_OK, "generate: %s", err);
    check_invariants(&g->p, r, c, info);
    return info->count;
}

/* ---- rule (1) and the profile -------------------------------------------------------------- */

START_TEST(test_rule_1_values)
{
    ismpc_params_t p;
    ismpc_params_preset(&p, "hrp4");
    ck_assert_double_eq_tol(ismpc_footsteps_step_duration(&p, 0.15), 0.8, 1e-15);
    ck_assert_double_eq_tol(ismpc_footsteps_step_duration(&p, 0.3), 0.8 * 0.25 / 0.4, 1e-15);
    ck_assert_double_eq_tol(ismpc_footsteps_step_duration(&p, 0.3), 0.5, 1e-15);
    ck_assert_double_eq_tol(ismpc_footsteps_step_duration(&p, 0.0), 2.0, 1e-15);
    ck_assert(ismpc_footsteps_step_duration(&p, 0.0) > ismpc_footsteps_step_duration(&p, 0.01));
    ck_assert(isnan(ismpc_footsteps_step_duration(&p, -0.1)));
    ck_assert(isnan(ismpc_footsteps_step_duration(&p, NAN)));
    ck_assert(isnan(ismpc_footsteps_step_duration(NULL, 0.1)));
    ismpc_params_preset(&p, "nao");
    ck_assert_double_eq_tol(ismpc_footsteps_step_duration(&p, 0.15), 0.5, 1e-15);
    /* sizing: ceil(Tp / T_s(1 m/s)) + 2 = ceil(17.6) + 2 for both presets */
    ck_assert_int_eq(ismpc_footsteps_max_count(&p), 20);
    ismpc_params_preset(&p, "hrp4");
    ck_assert_int_eq(ismpc_footsteps_max_count(&p), 20);
    ck_assert_int_eq(ismpc_footsteps_max_count(NULL), 0);
}
END_TEST

/* T_ss_min lengthens the single support of short steps only (ss_fraction 0.6 of the preset). */
START_TEST(test_single_support_floor)
{
    /* 0.1 m/s (T_s 1.0 s), then 0.3 m/s (0.5 s), then 0.5 m/s (1/3 s, shorter than T_ss_min) */
    const ismpc_velocity_segment_t seg[3] = {{0.0, 0.1, 0.0, 0.0}, {2.0, 0.3, 0.0, 0.0}, {3.5, 0.5, 0.0, 0.0}};
    ismpc_footsteps_candidate_t c[CAP];
    ismpc_footsteps_info_t info;
    ismpc_footsteps_request_t r;
    ismpc_params_t p;
    gen_t g;
    int j, F, seen_long = 0, seen_short = 0, seen_none = 0;
    ismpc_params_preset(&p, "hrp4");
    ck_assert_double_eq(p.T_ss_min, 0.0); /* the presets keep the paper's split */
    /* T_ss_min = 0: the split, bit for bit as (1 - ss_fraction) T_s */
    ck_assert(ismpc_footsteps_double_support(&p, 0.5) == (1.0 - p.ss_fraction) * 0.5);
    ck_assert(ismpc_footsteps_double_support(&p, 0.8) == (1.0 - p.ss_fraction) * 0.8);
    p.T_ss_min = 0.4;
    ck_assert_double_eq_tol(ismpc_footsteps_double_support(&p, 1.0), 0.4, 1e-15); /* split */
    ck_assert_double_eq_tol(ismpc_footsteps_double_support(&p, 2.0 / 3.0), 0.8 / 3.0, 1e-15);
    ck_assert_double_eq_tol(ismpc_footsteps_double_support(&p, 0.5), 0.1, 1e-15); /* Sec. V */
    ck_assert_double_eq(ismpc_footsteps_double_support(&p, 0.4), 0.0);
    ck_assert_double_eq(ismpc_footsteps_double_support(&p, 0.3), 0.0); /* all single support */
    ck_assert(isnan(ismpc_footsteps_double_support(NULL, 0.5)));
    ck_assert(isnan(ismpc_footsteps_double_support(&p, 0.0)));
    ck_assert(isnan(ismpc_footsteps_double_support(&p, NAN)));

    ismpc_params_preset(&g.p, "hrp4");
    g.p.T_ss_min = 0.4;
    gen_init(&g);
    request_at(&r, &g.p, seg, 3, ISMPC_FOOT_RIGHT, 0.0);
    r.t_now = 1.0; /* the preview (3.2 s) reaches into the 0.5 m/s segment */
    F = run(&g, &r, c, &info); /* the invariants check every t_land */
    for (j = 0; j < F; j++) {
        const double ds = c[j].t_ss - c[j].t_land;
        if (fabs(c[j].T_s - 1.0) < 1e-12) {
            ck_assert_double_eq_tol(ds, 0.4, 1e-12);
            seen_long++;
        } else if (fabs(c[j].T_s - 0.5) < 1e-12) {
            ck_assert_double_eq_tol(ds, 0.1, 1e-12);
            seen_short++;
        } else {
            ck_assert_double_eq_tol(c[j].T_s, 0.8 * 0.25 / 0.6, 1e-12);
            ck_assert_double_eq_tol(ds, 0.0, 1e-12);
            seen_none++;
        }
    }
    ck_assert(seen_long > 0 && seen_short > 0 && seen_none > 0);
    gen_close(&g);
}
END_TEST

START_TEST(test_velocity_profile)
{
    /* out of order on purpose; equal starts: the later entry wins */
    const ismpc_velocity_segment_t seg[4] = {
        {2.0, 0.3, 0.0, 0.0}, {1.0, 0.1, 0.02, 0.1}, {2.0, 0.2, 0.0, -0.1}, {3.0, 0.0, 0.0, 0.5}};
    double v[3];
    ck_assert_int_eq(ismpc_footsteps_velocity(seg, 4, 0.5, v), ISMPC_OK);
    ck_assert(v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0);
    ck_assert_int_eq(ismpc_footsteps_velocity(seg, 4, 1.0, v), ISMPC_OK);
    ck_assert(v[0] == 0.1 && v[1] == 0.02 && v[2] == 0.1);
    ck_assert_int_eq(ismpc_footsteps_velocity(seg, 4, 1.999, v), ISMPC_OK);
    ck_assert(v[0] == 0.1);
    ck_assert_int_eq(ismpc_footsteps_velocity(seg, 4, 2.0, v), ISMPC_OK);
    ck_assert(v[0] == 0.2 && v[2] == -0.1);
    ck_assert_int_eq(ismpc_footsteps_velocity(seg, 4, 100.0, v), ISMPC_OK);
    ck_assert(v[0] == 0.0 && v[2] == 0.5);
    ck_assert_int_eq(ismpc_footsteps_velocity(NULL, 0, 1.0, v), ISMPC_OK);
    ck_assert(v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0);
    ck_assert_int_eq(ismpc_footsteps_velocity(NULL, 1, 1.0, v), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_footsteps_velocity(seg, -1, 1.0, v), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_footsteps_velocity(seg, 4, 1.0, NULL), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_footsteps_velocity(seg, 4, NAN, v), ISMPC_ERR_NUMERIC);
}
END_TEST

/* RK4 of (2) under the profile, with the step size dividing every piece. */
static void rk4_path(const ismpc_velocity_segment_t *seg, int n, double pose[3], double t0, double t1, int steps)
{
    const double h = (t1 - t0) / steps;
    int k, i;
    for (k = 0; k < steps; k++) {
        const double tm = t0 + (k + 0.5) * h; /* pieces are constant inside each RK step */
        double v[3], k1[3], k2[3], k3[3], k4[3], q[3];
        double *ks[4] = {k1, k2, k3, k4};
        int st;
        ismpc_footsteps_velocity(seg, n, tm, v);
        for (st = 0; st < 4; st++) {
            const double a = st == 0 ? 0.0 : (st == 3 ? 1.0 : 0.5);
            for (i = 0; i < 3; i++)
                q[i] = pose[i] + (st ? a * h * ks[st - 1][i] : 0.0);
            ks[st][0] = cos(q[2]) * v[0] - sin(q[2]) * v[1];
            ks[st][1] = sin(q[2]) * v[0] + cos(q[2]) * v[1];
            ks[st][2] = v[2];
        }
        for (i = 0; i < 3; i++)
            pose[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
}

START_TEST(test_template_model_is_integrated_exactly)
{
    /* pieces: arc, straight line, omega ~ 0 (series branch), lateral arc backwards */
    const ismpc_velocity_segment_t seg[4] = {
        {0.0, 0.2, 0.05, 0.4}, {1.0, 0.15, 0.0, 0.0}, {1.5, 0.1, -0.03, 1e-7}, {2.5, -0.05, 0.1, -0.8}};
    const double start[3] = {0.3, -0.2, 0.7};
    double exact[3], ref[3], back[3];
    int i;
    ck_assert_int_eq(ismpc_footsteps_integrate(seg, 4, start, -0.5, 3.5, exact), ISMPC_OK);
    memcpy(ref, start, sizeof ref);
    rk4_path(seg, 4, ref, -0.5, 3.5, 4000); /* h = 1 ms, boundaries on the grid */
    for (i = 0; i < 3; i++)
        ck_assert_double_eq_tol(exact[i], ref[i], 1e-12);
    /* backwards returns to the start; aliasing allowed */
    ck_assert_int_eq(ismpc_footsteps_integrate(seg, 4, exact, 3.5, -0.5, back), ISMPC_OK);
    for (i = 0; i < 3; i++)
        ck_assert_double_eq_tol(back[i], start[i], 1e-13);
    memcpy(back, start, sizeof back);
    ck_assert_int_eq(ismpc_footsteps_integrate(seg, 4, back, -0.5, 3.5, back), ISMPC_OK);
    for (i = 0; i < 3; i++)
        ck_assert_double_eq_tol(back[i], exact[i], 1e-15);
    /* heading: the exact integral of omega */
    ck_assert_double_eq_tol(exact[2] - start[2], 0.4 * 1.0 + 1e-7 * 1.0 - 0.8 * 1.0, 1e-14);
    ck_assert_int_eq(ismpc_footsteps_integrate(seg, 4, start, NAN, 1.0, back), ISMPC_ERR_NUMERIC);
    ck_assert_int_eq(ismpc_footsteps_integrate(seg, 4, NULL, 0.0, 1.0, back), ISMPC_ERR_ARG);
}
END_TEST

/* ---- timing --------------------------------------------------------------------------------- */

START_TEST(test_timestamps_iterate_and_stop_at_the_preview)
{
    const ismpc_velocity_segment_t seg[1] = {{-10.0, 0.15, 0.0, 0.0}};
    ismpc_footsteps_candidate_t c[CAP];
    ismpc_footsteps_info_t info;
    ismpc_footsteps_request_t r;
    gen_t g;
    int j;
    gen_open(&g, "hrp4");
    /* standing before the first segment: the 2 s step of v = 0 */
    {
        const ismpc_velocity_segment_t later[1] = {{0.0, 0.15, 0.0, 0.0}};
        request_at(&r, &g.p, later, 1, ISMPC_FOOT_RIGHT, 0.0);
        r.support.t_ss = -0.5;
        ck_assert_int_eq(run(&g, &r, c, &info), 3); /* 1.5, 2.3, 3.1; 3.9 discarded */
        ck_assert_double_eq_tol(c[0].T_s, 2.0, 1e-15);
        ck_assert_double_eq_tol(c[2].t_ss, 3.1, 1e-12);
    }
    /* t_s^0 = t_now = 0, Tp = 3.2: 0.8, 1.6, 2.4 and 3.2 (on the horizon, kept) */
    request_at(&r, &g.p, seg, 1, ISMPC_FOOT_RIGHT, 0.0);
    ck_assert_int_eq(run(&g, &r, c, &info), 4);
    for (j = 0; j < 4; j++) {
        ck_assert_double_eq_tol(c[j].t_ss, 0.8 * (j + 1), 1e-12);
        ck_assert_double_eq_tol(c[j].T_s, 0.8, 1e-15);
        ck_assert_double_eq_tol(c[j].t_land, 0.8 * (j + 1) - 0.32, 1e-12);
    }
    /* t_s^0 half a second before t_now: 0.3, 1.1, 1.9, 2.7; 3.5 > 3.2 is discarded */
    r.support.t_ss = -0.5;
    ck_assert_int_eq(run(&g, &r, c, &info), 4);
    ck_assert_double_eq_tol(c[0].t_ss, 0.3, 1e-12);
    ck_assert_double_eq_tol(c[3].t_ss, 2.7, 1e-12);
    /* the 5th timestamp 1 us past the horizon (more than the tolerance): dropped */
    r.support.t_ss = 1e-6 - 0.8;
    ck_assert_int_eq(run(&g, &r, c, &info), 4);
    ck_assert_double_eq_tol(c[3].t_ss, 2.4 + 1e-6, 1e-12);
    gen_close(&g);
}
END_TEST

START_TEST(test_velocity_change_announced_ahead)
{
    /* 0.15 m/s until t = 1.0, then 0.3 m/s: step 2 (starting at 0.8) still sees 0.15 and lasts
     * 0.8 s although the change happens during it; step 3 starts at 1.6 and lasts 0.5 s. */
    const ismpc_velocity_segment_t seg[2] = {{0.0, 0.15, 0.0, 0.0}, {1.0, 0.3, 0.0, 0.0}};
    const double T[5] = {0.8, 0.8, 0.5, 0.5, 0.5};
    ismpc_footsteps_candidate_t c[CAP];
    ismpc_footsteps_info_t info;
    ismpc_footsteps_request_t r;
    gen_t g;
    double t = 0.0;
    int j;
    gen_open(&g, "hrp4");
    request_at(&r, &g.p, seg, 2, ISMPC_FOOT_LEFT, 0.0);
    ck_assert_int_eq(run(&g, &r, c, &info), 5); /* 0.8 1.6 2.1 2.6 3.1; 3.6 discarded */
    for (j = 0; j < 5; j++) {
        t += T[j];
        ck_assert_double_eq_tol(c[j].T_s, T[j], 1e-15);
        ck_assert_double_eq_tol(c[j].t_ss, t, 1e-12);
    }
    /* step 1: 0.12 m; step 2 spans the change: 0.15 * 0.2 + 0.3 * 0.6 = 0.21 m asked, capped at
     * d_ax / 2 = 0.15 m; the faster steps are 0.3 m/s * 0.5 s = 0.15 m against 0.12 m */
    ck_assert_double_eq_tol(c[0].x - r.support.x, 0.12, 1e-12);
    ck_assert_double_eq_tol(c[1].x - c[0].x, 0.15, 1e-9);
    ck_assert_double_eq_tol(c[1].path[0] - c[0].path[0], 0.21, 1e-12);
    ck_assert_double_eq_tol(c[2].x - c[1].x, 0.15, 1e-9);
    ck_assert_double_eq_tol(c[3].x - c[2].x, 0.15, 1e-9);
    gen_close(&g);
}
END_TEST

/* ---- walks ---------------------------------------------------------------------------------- */

START_TEST(test_straight_walk)
{
    const ismpc_velocity_segment_t seg[1] = {{0.0, 0.15, 0.0, 0.0}};
    ismpc_footsteps_candidate_t c[CAP];
    ismpc_footsteps_info_t info;
    ismpc_footsteps_request_t r;
    gen_t g;
    int j, F;
    gen_open(&g, "hrp4");
    request_at(&r, &g.p, seg, 1, ISMPC_FOOT_RIGHT, 0.0);
    F = run(&g, &r, c, &info);
    ck_assert_int_eq(F, 4);
    for (j = 0; j < F; j++) {
        const double px = j ? c[j - 1].x : r.support.x, py = j ? c[j - 1].y : r.support.y;
        ck_assert_int_eq(c[j].foot, j % 2 == 0 ? ISMPC_FOOT_LEFT : ISMPC_FOOT_RIGHT);
        ck_assert_double_eq_tol(c[j].x - px, 0.12, 1e-12);          /* cruise step Ls_bar */
        ck_assert_double_eq_tol(fabs(c[j].y - py), 0.18, 1e-12);    /* coronal distance ell */
        ck_assert_double_eq_tol(c[j].y, j % 2 == 0 ? 0.09 : -0.09, 1e-12);
        ck_assert_double_eq_tol(c[j].theta, 0.0, 1e-15);
        ck_assert_double_eq_tol(c[j].x, c[j].path[0], 1e-12);      /* beside the path */
    }
    gen_close(&g);
}
END_TEST

START_TEST(test_lateral_walk)
{
    /* vy = 0.02: step 0.02 * 1.667 = 0.033 < d_ay/2 = 0.035, feet at path +- ell/2 */
    const ismpc_velocity_segment_t slow[1] = {{0.0, 0.0, 0.02, 0.0}};
    const ismpc_velocity_segment_t fast[1] = {{0.0, 0.0, 0.05, 0.0}};
    ismpc_footsteps_candidate_t c[CAP];
    ismpc_footsteps_info_t info;
    ismpc_footsteps_request_t r;
    gen_t g;
    int j, F;
    gen_open(&g, "hrp4");
    request_at(&r, &g.p, slow, 1, ISMPC_FOOT_RIGHT, 0.0);
    F = run(&g, &r, c, &info);
    ck_assert_int_ge(F, 1);
    for (j = 0; j < F; j++) {
        const double s = c[j].foot == ISMPC_FOOT_LEFT ? 1.0 : -1.0;
        ck_assert_double_eq_tol(c[j].x, 0.0, 1e-12);
        ck_assert_double_eq_tol(c[j].y, 0.02 * c[j].t_ss + s * 0.09, 1e-12);
        ck_assert_double_eq_tol(c[j].theta, 0.0, 1e-15);
    }
    /* vy = 0.05: 0.067 m per step exceeds the coronal margin; (7) caps each step (the checks of
     * run() compare with the clamped step), the feet move 0.035 m per step */
    request_at(&r, &g.p, fast, 1, ISMPC_FOOT_RIGHT, 0.0);
    F = run(&g, &r, c, &info);
    ck_assert_int_ge(F, 2);
    ck_assert_double_eq_tol(c[0].y - r.support.y, 0.18 + 0.035, 1e-9);
    ck_assert_double_eq_tol(c[1].y - c[0].y, -0.18 + 0.035, 1e-9);
    gen_close(&g);
}
END_TEST

START_TEST(test_diagonal_walk_keeps_orientation)
{
    const ismpc_velocity_segment_t seg[1] = {{0.0, 0.1, 0.02, 0.0}};
    ismpc_footsteps_candidate_t c[CAP];
    ismpc_footsteps_info_t info;
    ismpc_footsteps_request_t r;
    gen_t g;
    int j, F;
    gen_open(&g, "hrp4");
    request_at(&r, &g.p, seg, 1, ISMPC_FOOT_LEFT, 0.0);
    r.support.theta = r.template_pose[2] = 0.3; /* not aligned with the world axes */
    r.support.x = -sin(0.3) * 0.09;
    r.support.y = cos(0.3) * 0.09;
    F = run(&g, &r, c, &info);
    ck_assert_int_ge(F, 3);
    for (j = 0; j < F; j++) {
        const double s = c[j].foot == ISMPC_FOOT_LEFT ? 1.0 : -1.0;
        const double T = c[j].t_ss; /* one speed: the path is a line from the origin */
        ck_assert_double_eq_tol(c[j].theta, 0.3, 1e-15);
        ck_assert_double_eq_tol(c[j].x, T * (cos(0.3) * 0.1 - sin(0.3) * 0.02) - s * 0.09 * sin(0.3), 1e-12);
        ck_assert_double_eq_tol(c[j].y, T * (sin(0.3) * 0.1 + cos(0.3) * 0.02) + s * 0.09 * cos(0.3), 1e-12);
    }
    gen_close(&g);
}
END_TEST

START_TEST(test_circle_footsteps_tangent_to_the_path)
{
    const ismpc_velocity_segment_t seg[1] = {{0.0, 0.2, 0.0, 0.2}};
    ismpc_footsteps_candidate_t c[CAP];
    ismpc_footsteps_info_t info;
    ismpc_footsteps_request_t r;
    gen_t g;
    int j, F;
    gen_open(&g, "hrp4");
    request_at(&r, &g.p, seg, 1, ISMPC_FOOT_RIGHT, 0.0);
    F = run(&g, &r, c, &info);
    ck_assert_int_eq(F, 4); /* T_s = 0.8 * 0.25 / 0.3 = 0.667 s */
    for (j = 0; j < F; j++) {
        const double s = c[j].foot == ISMPC_FOOT_LEFT ? 1.0 : -1.0;
        const double prev = j ? c[j - 1].theta : 0.0;
        const double ang = 0.2 * c[j].t_ss; /* circle of radius 1 about (0, 1) */
        ck_assert_double_eq_tol(c[j].T_s, 0.8 * 0.25 / 0.3, 1e-15);
        ck_assert_double_eq_tol(c[j].theta - prev, 0.2 * c[j].T_s, 1e-12); /* below theta_max */
        ck_assert(0.2 * c[j].T_s < g.p.theta_max);
        /* tangent: the foot's heading is the path's; the foot is ell/2 across it */
        ck_assert_double_eq_tol(c[j].theta, ang, 1e-12);
        ck_assert_double_eq_tol(c[j].path[0], sin(ang), 1e-12);
        ck_assert_double_eq_tol(c[j].path[1], 1.0 - cos(ang), 1e-12);
        ck_assert_double_eq_tol(c[j].x, sin(ang) - s * 0.09 * sin(ang), 1e-9);
        ck_assert_double_eq_tol(c[j].y, 1.0 - cos(ang) + s * 0.09 * cos(ang), 1e-9);
    }
    gen_close(&g);
}
END_TEST

START_TEST(test_fast_turn_is_clamped_to_theta_max)
{
    /* omega 1 rad/s, T_s = 0.8 * 0.25 / 0.2 = 1 s: 1 rad per step asked, pi/8 allowed */
    const ismpc_velocity_segment_t seg[1] = {{0.0, 0.1, 0.0, 1.0}};
    ismpc_footsteps_candidate_t c[CAP];
    ismpc_footsteps_info_t info;
    ismpc_footsteps_request_t r;
    gen_t g;
    int j, F;
    gen_open(&g, "hrp4");
    request_at(&r, &g.p, seg, 1, ISMPC_FOOT_LEFT, 0.0);
    F = run(&g, &r, c, &info);
    ck_assert_int_eq(F, 3);
    for (j = 0; j < F; j++)
        ck_assert_double_eq_tol(c[j].theta - (j ? c[j - 1].theta : 0.0), g.p.theta_max, 1e-12);
    /* clockwise too */
    {
        const ismpc_velocity_segment_t cw[1] = {{0.0, 0.1, 0.0, -1.0}};
        request_at(&r, &g.p, cw, 1, ISMPC_FOOT_LEFT, 0.0);
        F = run(&g, &r, c, &info);
        ck_assert_double_eq_tol(c[F - 1].theta, -F * g.p.theta_max, 1e-12);
    }
    gen_close(&g);
}
END_TEST

START_TEST(test_nao_cruise_step_capped_by_kinematics)
{
    /* NAO: v = 0.15 gives T_s = 0.5 s and a 0.075 m step, beyond d_ax/2 = 0.05 m: the QP caps
     * every step at 0.05 m, i.e. the robot walks at 0.05 / 0.5 = 0.1 m/s, 2/3 of the command. */
    const ismpc_velocity_segment_t seg[1] = {{0.0, 0.15, 0.0, 0.0}};
    ismpc_footsteps_candidate_t c[CAP];
    ismpc_footsteps_info_t info;
    ismpc_footsteps_request_t r;
    gen_t g;
    int j, F;
    gen_open(&g, "nao");
    request_at(&r, &g.p, seg, 1, ISMPC_FOOT_RIGHT, 0.0);
    F = run(&g, &r, c, &info);
    ck_assert_int_eq(F, 4); /* 0.5 1.0 1.5 2.0 over Tp = 2 */
    for (j = 0; j < F; j++) {
        const double px = j ? c[j - 1].x : r.support.x, py = j ? c[j - 1].y : r.support.y;
        ck_assert_double_eq_tol(c[j].T_s, 0.5, 1e-15);
        ck_assert_double_eq_tol(c[j].x - px, 0.05, 1e-9);
        ck_assert_double_eq_tol(fabs(c[j].y - py), g.p.ell, 1e-9);
        /* the feet fall behind the template path by 0.025 m per step */
        ck_assert_double_eq_tol(c[j].path[0] - c[j].x, 0.025 * (j + 1), 1e-9);
    }
    ck_assert_double_eq_tol((c[F - 1].x - r.support.x) / (c[F - 1].t_ss - r.support.t_ss), 0.1, 1e-9);
    gen_close(&g);
}
END_TEST

START_TEST(test_pure_rotation_longest_steps_rotating_feet)
{
    /* v = 0: T_s = 2 s, the longest rule (1) gives; omega 0.15 -> 0.3 rad per step */
    const ismpc_velocity_segment_t seg[1] = {{-5.0, 0.0, 0.0, 0.15}};
    const ismpc_velocity_segment_t fast[1] = {{-5.0, 0.0, 0.0, 0.5}};
    ismpc_footsteps_candidate_t c[CAP];
    ismpc_footsteps_info_t info;
    ismpc_footsteps_request_t r;
    gen_t g;
    int j, F;
    gen_open(&g, "hrp4");
    request_at(&r, &g.p, seg, 1, ISMPC_FOOT_RIGHT, 0.0);
    r.support.t_ss = -1.5;
    /* support foot beside the template pose as it was at t_s^0 (the template turned since) */
    r.template_pose[2] = 0.15 * 1.5;
    F = run(&g, &r, c, &info);
    ck_assert_int_eq(F, 2); /* 0.5, 2.5; 4.5 discarded */
    for (j = 0; j < F; j++) {
        const double s = c[j].foot == ISMPC_FOOT_LEFT ? 1.0 : -1.0;
        ck_assert_double_eq_tol(c[j].T_s, 2.0, 1e-15);
        ck_assert(c[j].T_s >= ismpc_footsteps_step_duration(&g.p, 0.0));
        ck_assert_double_eq_tol(c[j].theta, 0.3 * (j + 1), 1e-12);
        ck_assert_double_eq_tol(c[j].path[0], 0.0, 1e-15);
        ck_assert_double_eq_tol(c[j].path[1], 0.0, 1e-15);
        ck_assert_double_eq_tol(c[j].x, -s * 0.09 * sin(c[j].theta), 1e-9);
        ck_assert_double_eq_tol(c[j].y, s * 0.09 * cos(c[j].theta), 1e-9);
    }
    /* faster turning is clamped to theta_max per step */
    request_at(&r, &g.p, fast, 1, ISMPC_FOOT_RIGHT, 0.0);
    r.support.t_ss = -1.5;
    F = run(&g, &r, c, &info);
    ck_assert_int_eq(F, 2);
    ck_assert_double_eq_tol(c[1].theta, 2.0 * g.p.theta_max, 1e-12);
    gen_close(&g);
}
END_TEST

static double urand(double lo, double hi)
{
    return lo + (hi - lo) * ((double)rand() / RAND_MAX);
}

START_TEST(test_random_profiles_satisfy_kinematics)
{
    /* fixed seed; up to 6 segments of random commands, both presets; run() checks (7) for every
     * footstep, the timing and the QPs against the per-step clamped solution */
    const char *presets[2] = {"hrp4", "nao"};
    int k, pi;
    srand(12345);
    for (pi = 0; pi < 2; pi++) {
        gen_t g;
        gen_open(&g, presets[pi]);
        for (k = 0; k < 300; k++) {
            ismpc_velocity_segment_t seg[6];
            ismpc_footsteps_candidate_t c[CAP];
            ismpc_footsteps_info_t info;
            ismpc_footsteps_request_t r;
            const int n = rand() % 6 + 1;
            int i;
            for (i = 0; i < n; i++) {
                seg[i].t = urand(-2.0, 4.0);
                seg[i].vx = urand(-0.3, 0.4);
                seg[i].vy = urand(-0.15, 0.15);
                seg[i].omega = urand(-1.0, 1.0);
            }
            request_at(&r, &g.p, seg, n, rand() % 2 ? ISMPC_FOOT_LEFT : ISMPC_FOOT_RIGHT, urand(0.0, 3.0));
            r.support.t_ss = r.t_now - urand(0.0, 0.4);
            r.support.x = urand(-1.0, 1.0);
            r.support.y = urand(-1.0, 1.0);
            r.support.theta = urand(-3.0, 3.0);
            r.template_pose[0] = urand(-1.0, 1.0);
            r.template_pose[1] = urand(-1.0, 1.0);
            r.template_pose[2] = r.support.theta + urand(-0.2, 0.2);
            run(&g, &r, c, &info);
        }
        gen_close(&g);
    }
}
END_TEST

/* ---- errors --------------------------------------------------------------------------------- */

static void expect_error(gen_t *g, const ismpc_footsteps_request_t *r, int cap, ismpc_status want,
                         const char *needle)
{
    ismpc_footsteps_candidate_t c[CAP];
    char err[256] = "";
    int i;
    memset(c, 0x5a, sizeof c);
    ck_assert_int_eq(ismpc_footsteps_generate(g->fs, r, c, cap, NULL, err, sizeof err), want);
    ck_assert_msg(strstr(err, needle) != NULL, "message '%s' lacks '%s'", err, needle);
    for (i = 0; i < (int)sizeof c; i++)
        ck_assert_int_eq(((unsigned char *)c)[i], 0x5a); /* output untouched */
}

START_TEST(test_bad_requests)
{
    ismpc_velocity_segment_t seg[2] = {{0.0, 0.15, 0.0, 0.0}, {1.0, 0.1, 0.0, 0.1}};
    ismpc_footsteps_candidate_t c[CAP];
    ismpc_footsteps_request_t r, b;
    gen_t g;
    gen_open(&g, "hrp4");
    request_at(&r, &g.p, seg, 2, ISMPC_FOOT_RIGHT, 0.0);
    ck_assert_int_eq(ismpc_footsteps_generate(NULL, &r, c, CAP, NULL, NULL, 0), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_footsteps_generate(g.fs, NULL, c, CAP, NULL, NULL, 0), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_footsteps_generate(g.fs, &r, NULL, CAP, NULL, NULL, 0), ISMPC_ERR_ARG);
    b = r; b.t_now = NAN;
    expect_error(&g, &b, CAP, ISMPC_ERR_NUMERIC, "t_now");
    b = r; b.template_pose[2] = INFINITY;
    expect_error(&g, &b, CAP, ISMPC_ERR_NUMERIC, "template_pose[2]");
    b = r; b.support.y = NAN;
    expect_error(&g, &b, CAP, ISMPC_ERR_NUMERIC, "support foot");
    b = r; b.support.t_ss = -INFINITY;
    expect_error(&g, &b, CAP, ISMPC_ERR_NUMERIC, "support foot");
    seg[1].omega = NAN;
    expect_error(&g, &r, CAP, ISMPC_ERR_NUMERIC, "velocity segment 1");
    seg[1].omega = 0.1;
    seg[0].t = INFINITY;
    expect_error(&g, &r, CAP, ISMPC_ERR_NUMERIC, "velocity segment 0");
    seg[0].t = 0.0;
    b = r; b.support.foot = 0;
    expect_error(&g, &b, CAP, ISMPC_ERR_ARG, "side 0");
    b = r; b.support.t_ss = r.t_now + 10.0;
    expect_error(&g, &b, CAP, ISMPC_ERR_ARG, "after the preview");
    b = r; b.n_seg = -1;
    expect_error(&g, &b, CAP, ISMPC_ERR_ARG, "-1 segments");
    b = r; b.seg = NULL;
    expect_error(&g, &b, CAP, ISMPC_ERR_ARG, "segments");
    /* caller's array too small: 4 footsteps needed */
    expect_error(&g, &r, 2, ISMPC_ERR_DIMS, "output array holds 2"); /* 3 needed */
    gen_close(&g);
}
END_TEST

START_TEST(test_workspace_size_error)
{
    /* 3 m/s: T_s = 0.2 / 3.1 = 0.065 s, about 50 steps over Tp = 3.2 s, workspace holds 20 */
    const ismpc_velocity_segment_t seg[1] = {{0.0, 3.0, 0.0, 0.0}};
    const ismpc_velocity_segment_t ok[1] = {{-10.0, ISMPC_FOOTSTEPS_SIZING_SPEED, 0.0, 0.0}};
    ismpc_footsteps_candidate_t c[CAP];
    ismpc_footsteps_info_t info;
    ismpc_footsteps_request_t r;
    gen_t g;
    gen_open(&g, "hrp4");
    ck_assert_int_eq(ismpc_footsteps_capacity(g.fs), 20);
    request_at(&r, &g.p, seg, 1, ISMPC_FOOT_LEFT, 0.0);
    expect_error(&g, &r, CAP, ISMPC_ERR_DIMS, "sized for speeds up to 1 m/s");
    /* at the sizing speed everything fits, from any t_s^0 within a step of t_now */
    request_at(&r, &g.p, ok, 1, ISMPC_FOOT_LEFT, 0.0);
    r.support.t_ss = -0.18;
    ck_assert_int_le(run(&g, &r, c, &info), 20);
    /* a t_s^0 far in the past: too many footsteps too */
    request_at(&r, &g.p, ok, 1, ISMPC_FOOT_LEFT, 0.0);
    r.support.t_ss = -5.0;
    expect_error(&g, &r, CAP, ISMPC_ERR_DIMS, "t_s^0 = -5 s");
    gen_close(&g);
}
END_TEST

START_TEST(test_init_errors)
{
    ismpc_params_t p;
    ismpc_footsteps_t *fs = NULL;
    char err[256] = "";
    size_t size;
    char *mem;
    ismpc_params_preset(&p, "nao");
    size = ismpc_footsteps_work_size(&p);
    ck_assert(size > 0);
    mem = malloc(size + 1);
    ck_assert_int_eq(ismpc_footsteps_init(NULL, mem, size, &p, err, sizeof err), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_footsteps_init(&fs, NULL, size, &p, err, sizeof err), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_footsteps_init(&fs, mem, size, NULL, err, sizeof err), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_footsteps_init(&fs, mem, size - 1, &p, err, sizeof err), ISMPC_ERR_MEMORY);
    ck_assert_msg(strstr(err, "bytes") != NULL, "%s", err);
    /* any alignment */
    ck_assert_int_eq(ismpc_footsteps_init(&fs, mem + 1, size, &p, err, sizeof err), ISMPC_OK);
    ck_assert_int_eq(ismpc_footsteps_capacity(fs), 20);
    p.alpha = -1.0;
    ck_assert_int_eq(ismpc_footsteps_work_size(&p), 0);
    ck_assert_int_eq(ismpc_footsteps_init(&fs, mem, size, &p, err, sizeof err), ISMPC_ERR_PARAM);
    ck_assert_msg(strstr(err, "alpha") != NULL, "%s", err);
    ck_assert_int_eq(ismpc_footsteps_work_size(NULL), 0);
    ck_assert_int_eq(ismpc_footsteps_capacity(NULL), 0);
    free(mem);
}
END_TEST

START_TEST(test_no_footstep_in_a_short_preview)
{
    /* Tp = 0.5 s and standing still (T_s = 2 s): no timestamp inside, F = 0 */
    ismpc_footsteps_candidate_t c[CAP];
    ismpc_footsteps_info_t info;
    ismpc_footsteps_request_t r;
    ismpc_params_t p;
    ismpc_footsteps_t *fs;
    char err[256] = "";
    void *mem;
    ismpc_params_preset(&p, "hrp4");
    p.Tc = p.Tp = 0.5;
    mem = malloc(ismpc_footsteps_work_size(&p));
    ck_assert_int_eq(ismpc_footsteps_init(&fs, mem, ismpc_footsteps_work_size(&p), &p, err, sizeof err), ISMPC_OK);
    request_at(&r, &p, NULL, 0, ISMPC_FOOT_LEFT, 0.0);
    ck_assert_int_eq(ismpc_footsteps_generate(fs, &r, c, CAP, &info, err, sizeof err), ISMPC_OK);
    ck_assert_int_eq(info.count, 0);
    free(mem);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("footsteps");
    TCase *tc = tcase_create("footsteps");
    tcase_add_test(tc, test_rule_1_values);
    tcase_add_test(tc, test_single_support_floor);
    tcase_add_test(tc, test_velocity_profile);
    tcase_add_test(tc, test_template_model_is_integrated_exactly);
    tcase_add_test(tc, test_timestamps_iterate_and_stop_at_the_preview);
    tcase_add_test(tc, test_velocity_change_announced_ahead);
    tcase_add_test(tc, test_straight_walk);
    tcase_add_test(tc, test_lateral_walk);
    tcase_add_test(tc, test_diagonal_walk_keeps_orientation);
    tcase_add_test(tc, test_circle_footsteps_tangent_to_the_path);
    tcase_add_test(tc, test_fast_turn_is_clamped_to_theta_max);
    tcase_add_test(tc, test_nao_cruise_step_capped_by_kinematics);
    tcase_add_test(tc, test_pure_rotation_longest_steps_rotating_feet);
    tcase_add_test(tc, test_random_profiles_satisfy_kinematics);
    tcase_add_test(tc, test_bad_requests);
    tcase_add_test(tc, test_workspace_size_error);
    tcase_add_test(tc, test_init_errors);
    tcase_add_test(tc, test_no_footstep_in_a_short_preview);
    suite_add_tcase(s, tc);
    tcase_set_timeout(tc, 60);
    return tu_run_suite(s);
}
