/* The robot's configuration reader (daemons/common/ismpc_robot_conf.h): routing of keys to their
 * subjects, ranges and unknown keys named with file and line, the other daemon's keys skipped,
 * files that are not regular refused without blocking, and the shipped models/<robot>/ files
 * complete for both daemons. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ismpc.h"
#include "ismpc_file.h"
#include "ismpc_robot_conf.h"
#include "ismpc_test_util.h"

#ifndef ISMPC_TEST_MODELS
#define ISMPC_TEST_MODELS "models"
#endif

static const char *write_tmp(const char *name, const char *text)
{
    static char path[256];
    FILE *f;
    snprintf(path, sizeof path, "/tmp/ismpc_test_robot_conf_%d_%s", (int)getpid(), name);
    f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    fputs(text, f);
    fclose(f);
    return path;
}

START_TEST(keys_go_to_their_subjects)
{
    ismpc_params_t p;
    ismpc_robot_figures_t fig;
    ismpc_generator_conf_t gen;
    const ismpc_conf_subject_t subjects[] = {
        {ismpc_robot_figure_keys, ismpc_robot_figure_key_count, &fig},
        {ismpc_generator_keys, ismpc_generator_key_count, &gen},
        {ismpc_stabilizer_keys, ismpc_stabilizer_key_count, NULL},
    };
    char err[256];
    const char *path = write_tmp("mixed.conf", "# a mixed file\n"
                                               "h_c = 0.25   # a parameter\n"
                                               "sole_length = 0.15\n"
                                               "observer_gain = 0.2\n"
                                               "com_integrator = 0.4  # the other daemon's\n"
                                               "\n"
                                               "beta = inf\n");
    ck_assert_int_eq(ismpc_params_preset(&p, "nao"), ISMPC_OK);
    ismpc_conf_unset(ismpc_robot_figure_keys, ismpc_robot_figure_key_count, &fig);
    gen.observer_gain = 1.0;
    ck_assert_msg(ismpc_conf_apply_file(path, &p, subjects, 3, err, sizeof err) == 0, "%s", err);
    ck_assert_double_eq_tol(p.h_c, 0.25, 1e-15);
    ck_assert(isinf(p.beta));
    ck_assert_double_eq_tol(fig.sole_length, 0.15, 1e-15);
    ck_assert(isnan(fig.sole_width)); /* not given: unset */
    ck_assert_double_eq_tol(gen.observer_gain, 0.2, 1e-15);
    ck_assert_int_ne(ismpc_conf_check_set(ismpc_robot_figure_keys, ismpc_robot_figure_key_count, &fig,
                                          "robot.conf", err, sizeof err), 0);
    ck_assert_ptr_nonnull(strstr(err, "sole_width"));
    unlink(path);
}
END_TEST

START_TEST(errors_name_file_line_and_key)
{
    static const struct {
        const char *text, *want;
    } cases[] = {
        {"h_c = 0.25\nobserver_gain = 2\n", ":2: key 'observer_gain': 2 is outside [1e-06, 1]"},
        {"observer_gain = fast\n", ":1: key 'observer_gain': 'fast' is not a number"},
        {"# ok\n\nfoo = 1\n", ":3: unknown key 'foo'"},
        {"vel = 0 0.1 0 0\n", ":1: key 'vel' belongs in a scenario file"},
        {"vx_max = nan\n", ":1: key 'vx_max': 'nan' is not a number"},
    };
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ismpc_params_t p, before;
        ismpc_robot_figures_t fig;
        ismpc_generator_conf_t gen;
        const ismpc_conf_subject_t subjects[] = {
            {ismpc_robot_figure_keys, ismpc_robot_figure_key_count, &fig},
            {ismpc_generator_keys, ismpc_generator_key_count, &gen},
        };
        char err[256] = "";
        const char *path = write_tmp("bad.conf", cases[i].text);
        ck_assert_int_eq(ismpc_params_preset(&p, "nao"), ISMPC_OK);
        before = p;
        ck_assert_int_ne(ismpc_conf_apply_file(path, &p, subjects, 2, err, sizeof err), 0);
        ck_assert_msg(strstr(err, path) && strstr(err, cases[i].want), "case %zu: '%s'", i, err);
        ck_assert_double_eq(p.h_c, before.h_c); /* the parameters are unchanged on error */
        unlink(path);
    }
}
END_TEST

START_TEST(only_regular_files_are_read)
{
    char err[256], path[256];
    snprintf(path, sizeof path, "/tmp/ismpc_test_robot_conf_%d.fifo", (int)getpid());
    ck_assert_int_eq(mkfifo(path, 0600), 0);
    /* a FIFO without a writer: refused at once, not waited on */
    ck_assert_ptr_null(ismpc_file_read_regular(path, ISMPC_CONF_MAX_BYTES, err, sizeof err));
    ck_assert_ptr_nonnull(strstr(err, "not a regular file"));
    unlink(path);
    ck_assert_ptr_null(
        ismpc_file_read_regular("/nonexistent/robot.conf", ISMPC_CONF_MAX_BYTES, err, sizeof err));
    ck_assert_ptr_nonnull(strstr(err, "/nonexistent/robot.conf"));
    ck_assert_ptr_null(ismpc_file_read_regular("/tmp", ISMPC_CONF_MAX_BYTES, err, sizeof err));
}
END_TEST

/* The shipped configuration: every file of both robots parses for both daemons, the figures are
 * all set, and every key is one of a subject's (nothing of one daemon is unknown to the other). */
START_TEST(shipped_robots_are_complete)
{
    static const char *const robots[] = {"nao", "hrp4"};
    static const char *const files[] = {"gait.conf", "robot.conf", "ismpcd.conf", "stabilizer.conf"};
    size_t r, f;
    for (r = 0; r < 2; r++) {
        ismpc_params_t p;
        ismpc_robot_figures_t fig;
        ismpc_generator_conf_t gen;
        ismpc_stabilizer_conf_t stab;
        const ismpc_conf_subject_t subjects[] = {
            {ismpc_robot_figure_keys, ismpc_robot_figure_key_count, &fig},
            {ismpc_generator_keys, ismpc_generator_key_count, &gen},
            {ismpc_stabilizer_keys, ismpc_stabilizer_key_count, &stab},
        };
        char err[400], path[512];
        ck_assert_int_eq(ismpc_params_preset(&p, robots[r]), ISMPC_OK);
        ismpc_conf_unset(ismpc_robot_figure_keys, ismpc_robot_figure_key_count, &fig);
        ismpc_conf_unset(ismpc_generator_keys, ismpc_generator_key_count, &gen);
        ismpc_conf_unset(ismpc_stabilizer_keys, ismpc_stabilizer_key_count, &stab);
        for (f = 0; f < 4; f++) {
            ck_assert_ptr_nonnull(ismpc_robot_file(ISMPC_TEST_MODELS, robots[r], files[f], path, sizeof path));
            ck_assert_msg(ismpc_conf_apply_file(path, &p, subjects, 3, err, sizeof err) == 0, "%s", err);
        }
        ck_assert_msg(ismpc_conf_check_set(ismpc_robot_figure_keys, ismpc_robot_figure_key_count, &fig,
                                           "robot.conf", err, sizeof err) == 0, "%s: %s", robots[r], err);
        ck_assert_msg(ismpc_conf_check_set(ismpc_generator_keys, ismpc_generator_key_count, &gen,
                                           "ismpcd.conf", err, sizeof err) == 0, "%s: %s", robots[r], err);
        ck_assert_msg(ismpc_conf_check_set(ismpc_stabilizer_keys, ismpc_stabilizer_key_count, &stab,
                                           "stabilizer.conf", err, sizeof err) == 0, "%s: %s", robots[r], err);
        ck_assert_int_eq(ismpc_params_validate(&p, err, sizeof err), ISMPC_OK);
        ck_assert(fig.sole_length > fig.sole_width && fig.sole_width > p.d_zy);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("robot_conf");
    TCase *tc = tcase_create("conf");
    tcase_add_test(tc, keys_go_to_their_subjects);
    tcase_add_test(tc, errors_name_file_line_and_key);
    tcase_add_test(tc, only_regular_files_are_read);
    tcase_add_test(tc, shipped_robots_are_complete);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
