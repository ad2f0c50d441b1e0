/* The scenario text format: values, and errors that name the source, line and key. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc.h"
#include "ismpc_test_util.h"

static const char *GOOD =
    "# a comment line\n"
    "robot = nao      # preset\n"
    "tail = periodic\n"
    "Tc = 0.8\n"
    "duration = 3\n"
    "\n"
    "footstep = 0 -0.05 0 0\n"
    "footstep = 0  0.05 0 0\n"
    "footstep = 0.04 -0.05 0 1.4\n"
    "com = 0.01 0\n"
    "push = 1.5 10 -5 0.1\n";

START_TEST(test_parses_a_scenario)
{
    ismpc_scenario_t sc;
    char err[256];
    ck_assert_int_eq(ismpc_scenario_parse(&sc, GOOD, "good.scn", err, sizeof err), ISMPC_OK);
    ck_assert_str_eq(sc.params.robot, "nao");
    ck_assert_int_eq(sc.params.tail, ISMPC_TAIL_PERIODIC);
    ck_assert_double_eq(sc.params.Tc, 0.8);
    ck_assert_double_eq(sc.params.h_c, 0.23); /* from the preset */
    ck_assert_double_eq(sc.duration, 3.0);
    ck_assert_int_eq(sc.n_footsteps, 3);
    ck_assert_double_eq(sc.footsteps[2].x, 0.04);
    ck_assert_double_eq(sc.footsteps[2].t, 1.4);
    ck_assert_int_eq(sc.n_vel, 0);
    ck_assert_int_eq(sc.has_com, 1);
    ck_assert_double_eq(sc.com[0], 0.01);
    ck_assert_int_eq(sc.n_push, 1);
    ck_assert_double_eq(sc.push[0].fy, -5.0);
}
END_TEST

/* Parse @p text, expect @p code and a message holding @p needle. */
static void expect_error(const char *text, ismpc_status code, const char *needle)
{
    ismpc_scenario_t sc;
    char err[256] = "";
    ismpc_status st = ismpc_scenario_parse(&sc, text, "bad.scn", err, sizeof err);
    ck_assert_msg(st == code, "got %d for '%s' (%s)", st, text, err);
    ck_assert_msg(strstr(err, needle) != NULL, "message '%s' lacks '%s'", err, needle);
}

START_TEST(test_errors_name_line_and_key)
{
    expect_error("Tc = 1\nrobot = nao\n", ISMPC_ERR_PARSE, "bad.scn:1: key 'Tc': the first key must be 'robot'");
    expect_error("robot = asimo\n", ISMPC_ERR_PARSE, "bad.scn:1: key 'robot': 'asimo' is not a preset");
    expect_error("robot = nao\nduration = 1\nspeed = 3\n", ISMPC_ERR_PARSE, "bad.scn:3: unknown key 'speed'");
    expect_error("robot = nao\nTc = 0.5\nTc = 0.6\n", ISMPC_ERR_PARSE, "bad.scn:3: key 'Tc' given twice (first at line 2)");
    expect_error("robot = nao\nTc = soon\n", ISMPC_ERR_PARSE, "bad.scn:2: key 'Tc': 'soon' is not a number");
    expect_error("robot = nao\nfootstep = 0 0 0\n", ISMPC_ERR_PARSE, "bad.scn:2: key 'footstep' (x y theta t): expected 4 numbers, got 3");
    expect_error("robot = nao\nfootstep = 0 0 0 0 9\n", ISMPC_ERR_PARSE, "extra text '9'");
    expect_error("robot = nao\nfootstep = 0 nan 0 0\n", ISMPC_ERR_PARSE, "bad.scn:2: key 'footstep'");
    expect_error("robot = nao\nvel = 1 0 0 0\nvel = 1 0.1 0 0\n", ISMPC_ERR_PARSE, "bad.scn:3: key 'vel': start time 1 is not after");
    expect_error("robot = nao\nduration\n", ISMPC_ERR_PARSE, "bad.scn:2: expected 'key = value'");
    expect_error("robot = nao\nTc =\n", ISMPC_ERR_PARSE, "bad.scn:2: key 'Tc': missing value");
    expect_error("robot = nao\nrobot = hrp4\n", ISMPC_ERR_PARSE, "bad.scn:2: key 'robot' must be the first key");
    expect_error("robot = nao\npush = 1 10 0 0\n", ISMPC_ERR_PARSE, "bad.scn:2: key 'push'");
    expect_error("robot = nao\nvel = 0 0.1 0 0\n", ISMPC_ERR_PARSE, "bad.scn: missing key 'duration'");
    expect_error("# nothing\n\n", ISMPC_ERR_PARSE, "no 'robot' key");
    expect_error("robot = nao\nduration = 2\nTc = 3\n", ISMPC_ERR_PARAM, "bad.scn: Tc = 3 exceeds Tp = 2");
    expect_error("robot = nao\nduration = 2\n", ISMPC_ERR_PARAM, "nothing to walk");
    expect_error("robot = nao\nduration = 2\npause = 1 2\nfootstep = 0 -0.05 0 0\nfootstep = 0 0.05 0 0\n",
                 ISMPC_ERR_PARAM, "'pause' needs velocity commands");
    expect_error("robot = nao\nduration = 2\npause = 2 1\n", ISMPC_ERR_PARSE, "bad.scn:3: key 'pause'");
    expect_error("robot = nao\nduration = 2\nfootstep = 0 -0.05 0 0\nfootstep = 0 0.05 0 0\n"
                 "vel = 0 0.1 0 0\n", ISMPC_ERR_PARAM, "not both");
    expect_error("robot = nao\nduration = 2\nfootstep = 0 0 0 0\n", ISMPC_ERR_PARAM, "one footstep given");
}
END_TEST

START_TEST(test_parses_velocity_segments)
{
    ismpc_scenario_t sc;
    char err[256];
    ck_assert_int_eq(ismpc_scenario_parse(&sc, "robot = hrp4\nduration = 5\nvel = 0 0.1 0 0\n"
                                               "vel = 2 0.2 0 0.1\n", "v.scn", err, sizeof err),
                     ISMPC_OK);
    ck_assert_int_eq(sc.n_vel, 2);
    ck_assert_double_eq(sc.vel[1].t, 2.0);
    ck_assert_double_eq(sc.vel[1].omega, 0.1);
}
END_TEST

START_TEST(test_long_line_is_an_error)
{
    char text[1200];
    memset(text, 'x', sizeof text);
    memcpy(text, "robot = nao\n# ", 14);
    text[sizeof text - 1] = '\0';
    expect_error(text, ISMPC_ERR_PARSE, "bad.scn:2: line longer than");
}
END_TEST

START_TEST(test_footplan_timing_and_sides)
{
    /* touchdown at t, double support T_ds, single support until the next touchdown */
    const ismpc_footstep_input_t in[4] = {
        {0.0, -0.09, 0.0, 0.0}, {0.0, 0.09, 0.0, 0.0}, {0.1, -0.09, 0.0, 1.4}, {0.2, 0.09, 0.0, 1.9}};
    ismpc_footplan_t plan;
    ismpc_region_t r;
    char err[256];
    double cx, cy;
    ck_assert_int_eq(ismpc_footplan_build(&plan, in, 4, 0.01, 0.1, 1.0, 0.04, 0.04, err, sizeof err),
                     ISMPC_OK);
    ck_assert_int_eq(plan.step[1].foot, ISMPC_FOOT_LEFT);
    ck_assert_int_eq(plan.step[0].foot, ISMPC_FOOT_RIGHT);
    ck_assert_int_eq(plan.step[2].foot, ISMPC_FOOT_RIGHT);
    ck_assert_int_eq(plan.step[3].foot, ISMPC_FOOT_LEFT);
    ck_assert_int_eq(plan.step[2].land_tick, 140);
    ck_assert_int_eq(plan.step[2].ss_tick, 150);
    /* initial double support: the box bounding both feet, centred between them */
    ismpc_timeline_region(&plan, 50, &r);
    ck_assert_int_eq(r.phase, ISMPC_PHASE_INITIAL_DS);
    ck_assert_double_eq_tol(r.half_y, 0.02 + 0.09, 1e-12);
    ck_assert_double_eq_tol(r.half_x, 0.02, 1e-12);
    /* single support on the first support foot (left) from T_init_ds on */
    ismpc_timeline_region(&plan, 100, &r);
    ck_assert_int_eq(r.phase, ISMPC_PHASE_SS);
    ck_assert_int_eq(r.support, 1);
    ck_assert_int_eq(ismpc_timeline_support_code(&plan, &r), 1);
    /* half-way through the double support after footstep 2 lands */
    ismpc_timeline_region(&plan, 145, &r);
    ck_assert_int_eq(r.phase, ISMPC_PHASE_DS);
    ismpc_timeline_center(&plan, &r, &cx, &cy);
    ck_assert_double_eq_tol(cx, 0.05, 1e-12);
    ck_assert_double_eq_tol(cy, 0.0, 1e-12);
    ismpc_timeline_region(&plan, 150, &r);
    ck_assert_int_eq(r.phase, ISMPC_PHASE_SS);
    ck_assert_int_eq(ismpc_timeline_support_code(&plan, &r), 2);
    /* after the last touchdown the robot stands on the last two feet */
    ismpc_timeline_region(&plan, 400, &r);
    ck_assert_int_eq(r.phase, ISMPC_PHASE_FINAL_DS);
    ismpc_timeline_center(&plan, &r, &cx, &cy);
    ck_assert_double_eq_tol(cx, 0.15, 1e-12);
    ck_assert_double_eq(ismpc_timeline_violation(&plan, 400, 0.15, 0.0), 0.0);
    ck_assert_double_eq_tol(ismpc_timeline_violation(&plan, 160, 0.1, -0.09 + 0.05), 0.03, 1e-12);
}
END_TEST

START_TEST(test_parameter_overrides)
{
    ismpc_params_t p, before;
    char err[256];
    ck_assert_int_eq(ismpc_params_preset(&p, "hrp4"), ISMPC_OK);
    ck_assert_int_eq(ismpc_scenario_parse_params(&p, "# HRP-4 at 200 Hz\ndelta = 0.005\n\nbeta = 1e4 # adapt\n",
                                                 "hrp4.cfg", err, sizeof err), ISMPC_OK);
    ck_assert(p.delta == 0.005 && p.beta == 1e4);
    before = p;
    ck_assert_int_eq(ismpc_scenario_parse_params(&p, "delta = 0.01\nwobble = 3\n", "x.cfg", err, sizeof err),
                     ISMPC_ERR_PARSE);
    ck_assert_msg(strstr(err, "x.cfg:2") && strstr(err, "wobble"), "%s", err);
    ck_assert(memcmp(&p, &before, sizeof p) == 0); /* unchanged on error */
    ck_assert_int_eq(ismpc_scenario_parse_params(&p, "vel = 0 0.1 0 0\n", "x.cfg", err, sizeof err),
                     ISMPC_ERR_PARSE);
    ck_assert_msg(strstr(err, "x.cfg:1") && strstr(err, "'vel'"), "%s", err);
    ck_assert_int_eq(ismpc_scenario_parse_params(&p, "delta 0.01\n", "x.cfg", err, sizeof err), ISMPC_ERR_PARSE);
    ck_assert_msg(strstr(err, "x.cfg:1"), "%s", err);
    /* Tc no longer a multiple of delta: the whole set is validated */
    ck_assert_int_eq(ismpc_scenario_parse_params(&p, "delta = 0.007\n", "x.cfg", err, sizeof err), ISMPC_ERR_PARAM);
    ck_assert_msg(strstr(err, "x.cfg") && strstr(err, "multiple"), "%s", err);
}
END_TEST

START_TEST(test_footplan_rejects_bad_timing)
{
    ismpc_footstep_input_t in[3] = {{0.0, -0.09, 0.0, 0.0}, {0.0, 0.09, 0.0, 0.0}, {0.1, -0.09, 0.0, 1.05}};
    ismpc_footplan_t plan;
    char err[256];
    /* lands 0.05 s after the initial double support ends: fine; inside it: not */
    ck_assert_int_eq(ismpc_footplan_build(&plan, in, 3, 0.01, 0.1, 1.0, 0.04, 0.04, err, sizeof err), ISMPC_OK);
    in[2].t = 0.9;
    ck_assert_int_eq(ismpc_footplan_build(&plan, in, 3, 0.01, 0.1, 1.0, 0.04, 0.04, err, sizeof err), ISMPC_ERR_PARAM);
    ck_assert_ptr_nonnull(strstr(err, "footstep 3 lands at t = 0.9"));
    in[2].t = 1.4;
    in[1].t = 0.5;
    ck_assert_int_eq(ismpc_footplan_build(&plan, in, 3, 0.01, 0.1, 1.0, 0.04, 0.04, err, sizeof err), ISMPC_ERR_PARAM);
    ck_assert_ptr_nonnull(strstr(err, "initial feet"));
    in[1].t = 0.0;
    in[1].y = -0.09;
    ck_assert_int_eq(ismpc_footplan_build(&plan, in, 3, 0.01, 0.1, 1.0, 0.04, 0.04, err, sizeof err), ISMPC_ERR_PARAM);
    ck_assert_ptr_nonnull(strstr(err, "side by side"));
    ck_assert_int_eq(ismpc_footplan_build(&plan, in, 1, 0.01, 0.1, 1.0, 0.04, 0.04, err, sizeof err), ISMPC_ERR_PARAM);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("scenario");
    TCase *tc = tcase_create("scenario");
    tcase_add_test(tc, test_parses_a_scenario);
    tcase_add_test(tc, test_errors_name_line_and_key);
    tcase_add_test(tc, test_parses_velocity_segments);
    tcase_add_test(tc, test_long_line_is_an_error);
    tcase_add_test(tc, test_footplan_timing_and_sides);
    tcase_add_test(tc, test_footplan_rejects_bad_timing);
    tcase_add_test(tc, test_parameter_overrides);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
