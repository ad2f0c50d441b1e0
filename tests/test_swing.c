/* Swing-foot reference: quintic time scaling, degree-6 height profile, the swinging foot of a plan. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "ismpc.h"
#include "ismpc_swing.h"
#include "ismpc_test_util.h"

static const double PI = 3.14159265358979323846;

static ismpc_swing_step_t make_step(double x0, double y0, double yaw0, double t_lift, double x1,
                                    double y1, double yaw1, double t_land)
{
    ismpc_swing_step_t st;
    st.lift.x = x0;
    st.lift.y = y0;
    st.lift.yaw = yaw0;
    st.land.x = x1;
    st.land.y = y1;
    st.land.yaw = yaw1;
    st.t_lift = t_lift;
    st.t_land = t_land;
    return st;
}

static ismpc_swing_ref_t eval_ok(const ismpc_swing_settings_t *set, const ismpc_swing_step_t *st, double t)
{
    ismpc_swing_ref_t r;
    ck_assert_int_eq(ismpc_swing_eval(set, st, t, &r), ISMPC_OK);
    return r;
}

/* Foot at rest at pose p: position, zero velocity and acceleration, to 1e-12. */
static void assert_rest(const ismpc_swing_ref_t *r, const ismpc_swing_pose_t *p, double tol)
{
    int i;
    ck_assert_double_eq_tol(r->pos[0], p->x, tol);
    ck_assert_double_eq_tol(r->pos[1], p->y, tol);
    ck_assert_double_eq_tol(r->pos[2], 0.0, tol);
    for (i = 0; i < 3; i++) {
        ck_assert_double_eq_tol(r->vel[i], 0.0, tol);
        ck_assert_double_eq_tol(r->acc[i], 0.0, tol);
    }
    ck_assert_double_eq_tol(ismpc_angle_diff(r->yaw, p->yaw), 0.0, tol);
    ck_assert_double_eq_tol(r->yaw_rate, 0.0, tol);
    ck_assert_double_eq_tol(r->yaw_acc, 0.0, tol);
}

START_TEST(test_default_settings)
{
    const ismpc_swing_settings_t s = ismpc_swing_settings_default();
    ck_assert_double_eq(s.apex_height, ISMPC_SWING_DEFAULT_APEX_HEIGHT);
    ck_assert_double_eq(s.apex_height, 0.04);
}
END_TEST

START_TEST(test_endpoints_rest_with_zero_velocity_and_acceleration)
{
    const ismpc_swing_step_t st = make_step(0.1, -0.09, 0.2, 1.0, 0.3, -0.05, -0.4, 1.4);
    ismpc_swing_ref_t r;
    /* exactly at lift-off and touch-down */
    r = eval_ok(NULL, &st, 1.0);
    assert_rest(&r, &st.lift, 1e-12);
    ck_assert_double_eq(r.progress, 0.0);
    r = eval_ok(NULL, &st, 1.4);
    assert_rest(&r, &st.land, 1e-12);
    ck_assert_double_eq(r.progress, 1.0);
    /* the polynomials themselves vanish there: evaluate just inside the swing (times chosen near
       0 so that the offset of 1e-15 T is representable) */
    {
        const ismpc_swing_step_t a = make_step(0.1, -0.09, 0.2, 0.0, 0.3, -0.05, -0.4, 0.4);
        const ismpc_swing_step_t b = make_step(0.1, -0.09, 0.2, -0.4, 0.3, -0.05, -0.4, 0.0);
        r = eval_ok(NULL, &a, 0.4e-15);
        ck_assert(r.progress > 0.0);
        assert_rest(&r, &a.lift, 1e-12);
        r = eval_ok(NULL, &b, -0.4e-15);
        ck_assert(r.progress < 1.0);
        assert_rest(&r, &b.land, 1e-12);
    }
}
END_TEST

START_TEST(test_apex_at_mid_swing_and_height_nonnegative)
{
    ismpc_swing_settings_t set = ismpc_swing_settings_default();
    const ismpc_swing_step_t st = make_step(0.1, -0.09, 0.0, 1.0, 0.3, -0.05, 0.0, 1.4);
    ismpc_swing_ref_t r;
    int k;
    double zmax = 0.0;
    /* default apex */
    r = eval_ok(NULL, &st, 1.2);
    ck_assert_double_eq_tol(r.pos[2], 0.04, 1e-15);
    ck_assert_double_eq_tol(r.vel[2], 0.0, 1e-12);
    ck_assert(r.acc[2] < 0.0); /* a maximum */
    /* the horizontal position is half-way (s(1/2) = 1/2) */
    ck_assert_double_eq_tol(r.pos[0], 0.2, 1e-15);
    ck_assert_double_eq_tol(r.pos[1], -0.07, 1e-15);
    /* a configured apex */
    set.apex_height = 0.1;
    r = eval_ok(&set, &st, 1.2);
    ck_assert_double_eq_tol(r.pos[2], 0.1, 1e-15);
    for (k = 0; k <= 4000; k++) {
        const double t = 0.9 + 0.6 * k / 4000.0;
        r = eval_ok(&set, &st, t);
        ck_assert_msg(r.pos[2] >= 0.0, "z = %g at t = %g", r.pos[2], t);
        ck_assert_msg(r.pos[2] <= 0.1 + 1e-15, "z = %g above the apex at t = %g", r.pos[2], t);
        if (r.pos[2] > zmax)
            zmax = r.pos[2];
        /* rising before mid-swing, falling after */
        if (t > 1.0 && t < 1.2 - 1e-9)
            ck_assert(r.vel[2] > 0.0);
        if (t > 1.2 + 1e-9 && t < 1.4)
            ck_assert(r.vel[2] < 0.0);
        /* horizontal progress is monotone along the step */
        ck_assert(r.vel[0] >= 0.0 && r.vel[1] >= 0.0);
    }
    ck_assert_double_eq_tol(zmax, 0.1, 1e-15);
}
END_TEST

START_TEST(test_yaw_wraps_the_short_way)
{
    int k, dir;
    for (dir = 0; dir < 2; dir++) {
        const double y0 = dir ? -3.0 : 3.0, y1 = -y0;
        const ismpc_swing_step_t st = make_step(0.0, 0.0, y0, 0.0, 0.1, 0.0, y1, 0.5);
        ismpc_swing_ref_t r = eval_ok(NULL, &st, 0.25);
        /* half-way is pi, not 0 */
        ck_assert_double_eq_tol(ismpc_angle_diff(r.yaw, PI), 0.0, 1e-12);
        for (k = 1; k < 500; k++) {
            r = eval_ok(NULL, &st, 0.5 * k / 500.0);
            ck_assert(r.yaw > -PI && r.yaw <= PI);
            ck_assert_msg(fabs(r.yaw) >= 3.0 - 1e-12, "yaw %g went the long way", r.yaw);
            if (dir == 0)
                ck_assert(r.yaw_rate > 0.0);
            else
                ck_assert(r.yaw_rate < 0.0);
        }
        r = eval_ok(NULL, &st, 0.5);
        ck_assert_double_eq_tol(r.yaw, y1, 1e-12);
    }
    /* yaw given outside (-pi, pi] comes out wrapped, and the difference still goes the short way */
    {
        const ismpc_swing_step_t st = make_step(0.0, 0.0, 2.0 * PI + 0.1, 0.0, 0.0, 0.0, -0.1, 1.0);
        ismpc_swing_ref_t r = eval_ok(NULL, &st, -1.0);
        ck_assert_double_eq_tol(r.yaw, 0.1, 1e-12);
        r = eval_ok(NULL, &st, 0.5);
        ck_assert_double_eq_tol(r.yaw, 0.0, 1e-12);
        ck_assert_double_eq_tol(r.yaw_rate, -0.2 * 1.875, 1e-12); /* s'(1/2) = 30/16 */
    }
}
END_TEST

START_TEST(test_derivatives_match_finite_differences)
{
    ismpc_swing_settings_t set = ismpc_swing_settings_default();
    const ismpc_swing_step_t st = make_step(0.12, -0.09, 2.9, 1.0, 0.31, 0.04, -2.8, 1.35);
    const double h1 = 1e-6, h2 = 1e-4;
    ismpc_swing_ref_t r, p, m, p2, m2;
    int k, i;
    set.apex_height = 0.07;
    /* across the whole swing and a little beyond both ends; the jerk jumps at lift-off and
       touch-down, which the differences would see within a step of them, so those are skipped */
    for (k = 0; k <= 500; k++) {
        const double t = 0.95 + 0.45 * k / 500.0;
        if (fabs(t - st.t_lift) < 2.0 * h2 || fabs(t - st.t_land) < 2.0 * h2)
            continue;
        r = eval_ok(&set, &st, t);
        p = eval_ok(&set, &st, t + h1);
        m = eval_ok(&set, &st, t - h1);
        p2 = eval_ok(&set, &st, t + h2);
        m2 = eval_ok(&set, &st, t - h2);
        for (i = 0; i < 3; i++) {
            ck_assert_double_eq_tol(r.vel[i], (p.pos[i] - m.pos[i]) / (2.0 * h1), 1e-8);
            ck_assert_double_eq_tol(r.acc[i], (p.vel[i] - m.vel[i]) / (2.0 * h1), 1e-6);
            ck_assert_double_eq_tol(r.acc[i], (p2.pos[i] - 2.0 * r.pos[i] + m2.pos[i]) / (h2 * h2), 1e-4);
        }
        ck_assert_double_eq_tol(r.yaw_rate, ismpc_angle_diff(p.yaw, m.yaw) / (2.0 * h1), 1e-8);
        ck_assert_double_eq_tol(r.yaw_acc, (p.yaw_rate - m.yaw_rate) / (2.0 * h1), 1e-6);
    }
}
END_TEST

START_TEST(test_rests_outside_the_swing_window)
{
    const ismpc_swing_step_t st = make_step(0.1, -0.09, 0.2, 1.0, 0.3, -0.05, -0.4, 1.4);
    const double before[] = {-100.0, 0.0, 0.5, 0.999999}, after[] = {1.400001, 2.0, 1e6};
    ismpc_swing_ref_t r;
    size_t k;
    for (k = 0; k < sizeof before / sizeof before[0]; k++) {
        r = eval_ok(NULL, &st, before[k]);
        assert_rest(&r, &st.lift, 1e-15);
        ck_assert_double_eq(r.progress, 0.0);
    }
    for (k = 0; k < sizeof after / sizeof after[0]; k++) {
        r = eval_ok(NULL, &st, after[k]);
        assert_rest(&r, &st.land, 1e-15);
        ck_assert_double_eq(r.progress, 1.0);
    }
}
END_TEST

START_TEST(test_eval_rejects_bad_input_and_writes_nothing)
{
    const ismpc_swing_step_t good = make_step(0.1, -0.09, 0.2, 1.0, 0.3, -0.05, -0.4, 1.4);
    ismpc_swing_settings_t set = ismpc_swing_settings_default();
    ismpc_swing_ref_t r, sentinel;
    ismpc_swing_step_t st;
    const double bad[] = {NAN, INFINITY, -INFINITY};
    const double bad_apex[] = {0.0, -0.01, NAN, INFINITY};
    size_t k;
    int f;
    memset(&sentinel, 0x5a, sizeof sentinel);
    r = sentinel;
    ck_assert_int_eq(ismpc_swing_eval(NULL, NULL, 1.2, &r), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_swing_eval(NULL, &good, 1.2, NULL), ISMPC_ERR_ARG);
    for (k = 0; k < 3; k++) {
        ck_assert_int_eq(ismpc_swing_eval(NULL, &good, bad[k], &r), ISMPC_ERR_ARG);
        for (f = 0; f < 8; f++) {
            double *field[8];
            st = good;
            field[0] = &st.lift.x;
            field[1] = &st.lift.y;
            field[2] = &st.lift.yaw;
            field[3] = &st.land.x;
            field[4] = &st.land.y;
            field[5] = &st.land.yaw;
            field[6] = &st.t_lift;
            field[7] = &st.t_land;
            *field[f] = bad[k];
            ck_assert_int_eq(ismpc_swing_eval(NULL, &st, 1.2, &r), ISMPC_ERR_ARG);
        }
    }
    st = good;
    st.t_land = st.t_lift;
    ck_assert_int_eq(ismpc_swing_eval(NULL, &st, 1.2, &r), ISMPC_ERR_ARG);
    st.t_land = st.t_lift - 0.1;
    ck_assert_int_eq(ismpc_swing_eval(NULL, &st, 1.2, &r), ISMPC_ERR_ARG);
    st = make_step(0, 0, 0, -1e308, 0, 0, 0, 1e308); /* duration overflows */
    ck_assert_int_eq(ismpc_swing_eval(NULL, &st, 0.0, &r), ISMPC_ERR_ARG);
    for (k = 0; k < sizeof bad_apex / sizeof bad_apex[0]; k++) {
        set.apex_height = bad_apex[k];
        ck_assert_int_eq(ismpc_swing_eval(&set, &good, 1.2, &r), ISMPC_ERR_PARAM);
    }
    ck_assert(memcmp(&r, &sentinel, sizeof r) == 0);
}
END_TEST

/* The plan of tests/test_scenario.c, with a turn on the last step: right foot 0 and left foot 1
   start, right lands at 1.4 s, left at 1.9 s; delta 0.01, T_ds 0.1, T_init_ds 1.0. */
static void build_plan(ismpc_footplan_t *plan)
{
    const ismpc_footstep_input_t in[4] = {
        {0.0, -0.09, 0.0, 0.0}, {0.0, 0.09, 0.0, 0.0}, {0.1, -0.09, 0.0, 1.4}, {0.2, 0.09, 0.3, 1.9}};
    char err[256];
    ck_assert_int_eq(ismpc_footplan_build(plan, in, 4, 0.01, 0.1, 1.0, 0.04, 0.04, err, sizeof err),
                     ISMPC_OK);
}

static ismpc_swing_plan_ref_t plan_ok(const ismpc_footplan_t *plan, long tick)
{
    ismpc_swing_plan_ref_t o;
    ck_assert_int_eq(ismpc_swing_from_plan(plan, tick, 0.01, NULL, &o), ISMPC_OK);
    return o;
}

static void assert_no_swing(const ismpc_swing_plan_ref_t *o, int phase)
{
    ck_assert_int_eq(o->phase, phase);
    ck_assert_int_eq(o->swing_foot, 0);
    ck_assert_int_eq(o->swing_from, -1);
    ck_assert_int_eq(o->swing_to, -1);
    ck_assert_int_eq(o->stance, -1);
    ck_assert_int_eq(o->stance_foot, 0);
    ck_assert_double_eq(o->swing.pos[2], 0.0);
}

START_TEST(test_plan_swinging_foot_by_phase)
{
    static ismpc_footplan_t plan;
    ismpc_swing_plan_ref_t o;
    build_plan(&plan);
    /* initial double support (and ticks before 0) */
    o = plan_ok(&plan, -5);
    assert_no_swing(&o, ISMPC_PHASE_INITIAL_DS);
    o = plan_ok(&plan, 50);
    assert_no_swing(&o, ISMPC_PHASE_INITIAL_DS);
    o = plan_ok(&plan, 99);
    assert_no_swing(&o, ISMPC_PHASE_INITIAL_DS);
    /* single support on the left foot (1): the right foot swings from footstep 0 to footstep 2 */
    o = plan_ok(&plan, 100);
    ck_assert_int_eq(o.phase, ISMPC_PHASE_SS);
    ck_assert_int_eq(o.swing_foot, ISMPC_FOOT_RIGHT);
    ck_assert_int_eq(o.swing_from, 0);
    ck_assert_int_eq(o.swing_to, 2);
    ck_assert_int_eq(o.stance, 1);
    ck_assert_int_eq(o.stance_foot, ISMPC_FOOT_LEFT);
    ck_assert_double_eq_tol(o.stance_pose.x, 0.0, 1e-15);
    ck_assert_double_eq_tol(o.stance_pose.y, 0.09, 1e-15);
    ck_assert_double_eq_tol(o.step.t_lift, 1.0, 1e-12);
    ck_assert_double_eq_tol(o.step.t_land, 1.4, 1e-12);
    ck_assert_double_eq_tol(o.step.lift.y, -0.09, 1e-15);
    ck_assert_double_eq_tol(o.step.land.x, 0.1, 1e-15);
    ck_assert_double_eq_tol(o.step.land.y, -0.09, 1e-15);
    assert_rest(&o.swing, &o.step.lift, 1e-12); /* lift-off tick */
    o = plan_ok(&plan, 120);                    /* mid-swing */
    ck_assert_double_eq_tol(o.swing.pos[0], 0.05, 1e-12);
    ck_assert_double_eq_tol(o.swing.pos[1], -0.09, 1e-12);
    ck_assert_double_eq_tol(o.swing.pos[2], ISMPC_SWING_DEFAULT_APEX_HEIGHT, 1e-12);
    o = plan_ok(&plan, 139); /* last swing tick: nearly down */
    ck_assert_int_eq(o.swing_foot, ISMPC_FOOT_RIGHT);
    ck_assert(o.swing.pos[2] > 0.0 && o.swing.pos[2] < 1e-3);
    /* double support after footstep 2 lands: nobody swings */
    o = plan_ok(&plan, 140);
    assert_no_swing(&o, ISMPC_PHASE_DS);
    o = plan_ok(&plan, 149);
    assert_no_swing(&o, ISMPC_PHASE_DS);
    /* single support on the right foot (2): the left foot swings from 1 to 3 and turns */
    o = plan_ok(&plan, 170);
    ck_assert_int_eq(o.phase, ISMPC_PHASE_SS);
    ck_assert_int_eq(o.swing_foot, ISMPC_FOOT_LEFT);
    ck_assert_int_eq(o.swing_from, 1);
    ck_assert_int_eq(o.swing_to, 3);
    ck_assert_int_eq(o.stance, 2);
    ck_assert_int_eq(o.stance_foot, ISMPC_FOOT_RIGHT);
    ck_assert_double_eq_tol(o.stance_pose.x, 0.1, 1e-15);
    ck_assert_double_eq_tol(o.stance_pose.y, -0.09, 1e-15);
    ck_assert_double_eq_tol(o.step.t_lift, 1.5, 1e-12);
    ck_assert_double_eq_tol(o.step.t_land, 1.9, 1e-12);
    ck_assert_double_eq_tol(o.step.land.x, 0.2, 1e-15);
    ck_assert_double_eq_tol(o.step.land.yaw, 0.3, 1e-15);
    ck_assert_double_eq_tol(o.swing.pos[0], 0.1, 1e-12);
    ck_assert_double_eq_tol(o.swing.pos[1], 0.09, 1e-12);
    ck_assert_double_eq_tol(o.swing.yaw, 0.15, 1e-12);
    /* standing after the last touchdown */
    o = plan_ok(&plan, 190);
    assert_no_swing(&o, ISMPC_PHASE_FINAL_DS);
    o = plan_ok(&plan, 400);
    assert_no_swing(&o, ISMPC_PHASE_FINAL_DS);
}
END_TEST

START_TEST(test_plan_sweep_is_consistent)
{
    static ismpc_footplan_t plan;
    ismpc_swing_plan_ref_t o;
    ismpc_swing_settings_t set = ismpc_swing_settings_default();
    long tick, swing_ticks = 0;
    build_plan(&plan);
    set.apex_height = 0.06;
    for (tick = 0; tick < 250; tick++) {
        ismpc_region_t reg;
        ismpc_swing_ref_t direct;
        ck_assert_int_eq(ismpc_swing_from_plan(&plan, tick, 0.01, &set, &o), ISMPC_OK);
        ismpc_timeline_region(&plan, tick, &reg);
        ck_assert_int_eq(o.phase, reg.phase);
        if (reg.phase != ISMPC_PHASE_SS) {
            assert_no_swing(&o, reg.phase);
            continue;
        }
        swing_ticks++;
        ck_assert_int_eq(o.stance, reg.support);
        ck_assert_int_eq(o.stance_foot, plan.step[o.stance].foot);
        ck_assert_int_eq(o.swing_foot, plan.step[o.swing_from].foot);
        ck_assert_int_eq(o.swing_foot, plan.step[o.swing_to].foot);
        ck_assert_int_ne(o.swing_foot, o.stance_foot);
        ck_assert_double_eq_tol(o.step.t_lift, plan.step[o.stance].ss_tick * 0.01, 1e-12);
        ck_assert_double_eq_tol(o.step.t_land, plan.step[o.swing_to].land_tick * 0.01, 1e-12);
        ck_assert(o.swing.pos[2] >= 0.0 && o.swing.pos[2] <= 0.06 + 1e-15);
        /* the same reference as a direct evaluation */
        ck_assert_int_eq(ismpc_swing_eval(&set, &o.step, tick * 0.01, &direct), ISMPC_OK);
        ck_assert(memcmp(&direct, &o.swing, sizeof direct) == 0);
    }
    ck_assert_int_eq(swing_ticks, 40 + 40);
}
END_TEST

START_TEST(test_plan_two_feet_never_swing)
{
    static ismpc_footplan_t plan;
    const ismpc_footstep_input_t in[2] = {{0.0, -0.09, 0.0, 0.0}, {0.0, 0.09, 0.0, 0.0}};
    ismpc_swing_plan_ref_t o;
    char err[256];
    ck_assert_int_eq(ismpc_footplan_build(&plan, in, 2, 0.01, 0.1, 1.0, 0.04, 0.04, err, sizeof err),
                     ISMPC_OK);
    o = plan_ok(&plan, 0);
    assert_no_swing(&o, ISMPC_PHASE_INITIAL_DS);
    o = plan_ok(&plan, 500);
    assert_no_swing(&o, ISMPC_PHASE_INITIAL_DS);
}
END_TEST

START_TEST(test_plan_rejects_bad_input_and_writes_nothing)
{
    static ismpc_footplan_t plan;
    ismpc_swing_settings_t set = ismpc_swing_settings_default();
    ismpc_swing_plan_ref_t o, sentinel;
    build_plan(&plan);
    memset(&sentinel, 0x5a, sizeof sentinel);
    o = sentinel;
    ck_assert_int_eq(ismpc_swing_from_plan(NULL, 120, 0.01, NULL, &o), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_swing_from_plan(&plan, 120, 0.01, NULL, NULL), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_swing_from_plan(&plan, 120, 0.0, NULL, &o), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_swing_from_plan(&plan, 120, -0.01, NULL, &o), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_swing_from_plan(&plan, 120, NAN, NULL, &o), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_swing_from_plan(&plan, 120, INFINITY, NULL, &o), ISMPC_ERR_ARG);
    set.apex_height = 0.0;
    ck_assert_int_eq(ismpc_swing_from_plan(&plan, 120, 0.01, &set, &o), ISMPC_ERR_PARAM);
    set.apex_height = NAN;
    ck_assert_int_eq(ismpc_swing_from_plan(&plan, 50, 0.01, &set, &o), ISMPC_ERR_PARAM);
    plan.count = 1;
    ck_assert_int_eq(ismpc_swing_from_plan(&plan, 120, 0.01, NULL, &o), ISMPC_ERR_ARG);
    plan.count = ISMPC_MAX_FOOTSTEPS + 1;
    ck_assert_int_eq(ismpc_swing_from_plan(&plan, 120, 0.01, NULL, &o), ISMPC_ERR_ARG);
    plan.count = 4;
    plan.step[2].x = NAN; /* a corrupted plan: the swing's target is not finite */
    ck_assert_int_eq(ismpc_swing_from_plan(&plan, 120, 0.01, NULL, &o), ISMPC_ERR_ARG);
    ck_assert(memcmp(&o, &sentinel, sizeof o) == 0);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("swing");
    TCase *tc = tcase_create("swing");
    tcase_add_test(tc, test_default_settings);
    tcase_add_test(tc, test_endpoints_rest_with_zero_velocity_and_acceleration);
    tcase_add_test(tc, test_apex_at_mid_swing_and_height_nonnegative);
    tcase_add_test(tc, test_yaw_wraps_the_short_way);
    tcase_add_test(tc, test_derivatives_match_finite_differences);
    tcase_add_test(tc, test_rests_outside_the_swing_window);
    tcase_add_test(tc, test_eval_rejects_bad_input_and_writes_nothing);
    tcase_add_test(tc, test_plan_swinging_foot_by_phase);
    tcase_add_test(tc, test_plan_sweep_is_consistent);
    tcase_add_test(tc, test_plan_two_feet_never_swing);
    tcase_add_test(tc, test_plan_rejects_bad_input_and_writes_nothing);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
