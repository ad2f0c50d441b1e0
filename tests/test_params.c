/* Presets, key = value overrides, and validation messages that name the field. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc.h"
#include "ismpc_test_util.h"

#define PI 3.14159265358979323846

START_TEST(test_presets_hold_the_papers_values)
{
    ismpc_params_t p;
    ck_assert_int_eq(ismpc_params_preset(&p, "hrp4"), ISMPC_OK);
    ck_assert_int_eq(ismpc_params_validate(&p, NULL, 0), ISMPC_OK);
    ck_assert_double_eq(p.Tc, 1.6);
    ck_assert_double_eq(p.Tp, 3.2);
    ck_assert_double_eq(p.h_c, 0.78);
    ck_assert_double_eq(p.d_zx, 0.04);
    ck_assert_double_eq(p.d_ax, 0.3);
    ck_assert_double_eq(p.d_ay, 0.07);
    ck_assert_double_eq(p.ell, 0.18);
    ck_assert_double_eq(p.beta, 1e4);
    ck_assert_double_eq_tol(p.theta_max, PI / 8, 1e-15);
    ck_assert_double_eq(p.Ts_bar, 0.8);
    ck_assert_double_eq(p.Ls_bar, 0.12);
    ck_assert_int_eq(p.tail, ISMPC_TAIL_ANTICIPATIVE);
    ck_assert_int_eq(ismpc_params_control_ticks(&p), 160);
    ck_assert_int_eq(ismpc_params_preview_ticks(&p), 320);
    ck_assert_int_eq(ismpc_params_preset(&p, "nao"), ISMPC_OK);
    ck_assert_int_eq(ismpc_params_validate(&p, NULL, 0), ISMPC_OK);
    ck_assert_double_eq(p.Tc, 1.0);
    ck_assert_double_eq(p.Tp, 2.0);
    ck_assert_double_eq(p.h_c, 0.23);
    ck_assert_double_eq(p.d_zx, 0.03);
    ck_assert_double_eq(p.d_ax, 0.1);
    ck_assert_double_eq(p.d_ay, 0.05);
    ck_assert_double_eq(p.ell, 0.1);
    ck_assert_double_eq(p.Ls_bar, 0.075);
    ck_assert_double_eq(p.Ts_bar, 0.5);
    ck_assert_int_eq(ismpc_params_control_ticks(&p), 100);
    ck_assert_int_eq(ismpc_params_preset(&p, "asimo"), ISMPC_ERR_PARAM);
}
END_TEST

START_TEST(test_set_parses_values_and_names_bad_ones)
{
    ismpc_params_t p;
    char err[256];
    ismpc_params_preset(&p, "hrp4");
    ck_assert_int_eq(ismpc_params_set(&p, "Tc", "1.2", err, sizeof err), ISMPC_OK);
    ck_assert_double_eq(p.Tc, 1.2);
    ck_assert_int_eq(ismpc_params_set(&p, "beta", "inf", err, sizeof err), ISMPC_OK);
    ck_assert(isinf(p.beta));
    ck_assert_int_eq(ismpc_params_set(&p, "tail", "periodic", err, sizeof err), ISMPC_OK);
    ck_assert_int_eq(p.tail, ISMPC_TAIL_PERIODIC);
    ck_assert_int_eq(ismpc_params_set(&p, "tail_form", "velocity", err, sizeof err), ISMPC_OK);
    ck_assert_int_eq(p.tail_form, ISMPC_TAIL_FORM_VELOCITY);
    ck_assert_int_eq(ismpc_params_set(&p, "fallback", "soft", err, sizeof err), ISMPC_OK);
    ck_assert_int_eq(p.fallback, ISMPC_FALLBACK_SOFT);
    ck_assert_int_eq(p.pullback, ISMPC_PULLBACK_NONE); /* the default */
    ck_assert_int_eq(ismpc_params_set(&p, "pullback", "prediction", err, sizeof err), ISMPC_OK);
    ck_assert_int_eq(p.pullback, ISMPC_PULLBACK_PREDICTION);
    ck_assert_int_eq(ismpc_params_set(&p, "pullback", "soft", err, sizeof err), ISMPC_ERR_PARSE);
    ck_assert_ptr_nonnull(strstr(err, "pullback"));
    ck_assert_int_eq(ismpc_params_set(&p, "pullback_max", "0.005", err, sizeof err), ISMPC_OK);
    ck_assert_double_eq(p.pullback_max, 0.005);
    ck_assert_double_eq(p.zmp_center_weight, 0.0); /* the presets: no ZMP-centring term */
    ck_assert_int_eq(ismpc_params_set(&p, "zmp_center_weight", "1e4", err, sizeof err), ISMPC_OK);
    ck_assert_double_eq(p.zmp_center_weight, 1e4);
    ck_assert_int_eq(ismpc_params_set(&p, "zmp_center_weight", "heavy", err, sizeof err), ISMPC_ERR_PARSE);
    ck_assert_int_eq(ismpc_params_set(&p, "swing_height", "0.015", err, sizeof err), ISMPC_OK);
    ck_assert_double_eq(p.swing_height, 0.015);
    ck_assert_int_eq(ismpc_params_set(&p, "T_ss_min", "0.4", err, sizeof err), ISMPC_OK);
    ck_assert_double_eq(p.T_ss_min, 0.4);
    ck_assert_int_eq(ismpc_params_set(&p, "controller", "standard", err, sizeof err), ISMPC_OK);
    ck_assert_int_eq(p.controller, ISMPC_CONTROLLER_STANDARD);

    ck_assert_int_eq(ismpc_params_set(&p, "Tc", "fast", err, sizeof err), ISMPC_ERR_PARSE);
    ck_assert_ptr_nonnull(strstr(err, "Tc"));
    ck_assert_double_eq(p.Tc, 1.2); /* unchanged */
    ck_assert_int_eq(ismpc_params_set(&p, "h_c", "nan", err, sizeof err), ISMPC_ERR_PARSE);
    ck_assert_int_eq(ismpc_params_set(&p, "tail", "sideways", err, sizeof err), ISMPC_ERR_PARSE);
    ck_assert_ptr_nonnull(strstr(err, "truncated | periodic | anticipative"));
    ck_assert_int_eq(ismpc_params_set(&p, "colour", "red", err, sizeof err), ISMPC_ERR_PARSE);
    ck_assert_ptr_nonnull(strstr(err, "unknown key 'colour'"));
    ck_assert_int_eq(ismpc_params_set(&p, "robot", "nao", err, sizeof err), ISMPC_ERR_PARSE);
    ck_assert_int_eq(ismpc_params_set(&p, "max_footsteps", "2.5", err, sizeof err), ISMPC_ERR_PARSE);
}
END_TEST

/* Set one field, validate, expect an error naming @p needle. */
static void expect_invalid(const char *key, const char *value, const char *needle)
{
    ismpc_params_t p;
    char err[256] = "";
    ismpc_params_preset(&p, "hrp4");
    ck_assert_int_eq(ismpc_params_set(&p, key, value, err, sizeof err), ISMPC_OK);
    ck_assert_msg(ismpc_params_validate(&p, err, sizeof err) == ISMPC_ERR_PARAM, "%s = %s accepted",
                  key, value);
    ck_assert_msg(strstr(err, needle) != NULL, "message '%s' lacks '%s'", err, needle);
}

START_TEST(test_validation_names_the_field)
{
    expect_invalid("Tc", "4", "Tc = 4 exceeds Tp = 3.2");
    expect_invalid("Tc", "1.555", "Tc = 1.555 is not a multiple of delta");
    expect_invalid("Tp", "3.205", "Tp = 3.205 is not a multiple of delta");
    expect_invalid("h_c", "0", "h_c = 0 is out of range");
    expect_invalid("h_c", "-1", "h_c");
    expect_invalid("swing_height", "0", "swing_height = 0 is out of range");
    expect_invalid("swing_height", "1.5", "swing_height");
    expect_invalid("delta", "0", "delta");
    expect_invalid("d_zx", "0", "d_zx");
    expect_invalid("d_ay", "-0.1", "d_ay");
    expect_invalid("theta_max", "3.5", "theta_max");
    expect_invalid("ss_fraction", "1", "ss_fraction");
    expect_invalid("T_ss_min", "-0.1", "T_ss_min = -0.1 is out of range");
    expect_invalid("beta", "0", "beta");
    expect_invalid("g", "0", "g");
    expect_invalid("T_init_ds", "0", "T_init_ds");
    expect_invalid("max_footsteps", "0", "max_footsteps");
    expect_invalid("qp_max_iterations", "0", "qp_max_iterations");
    expect_invalid("Tp", "inf", "Tp");
    expect_invalid("fallback_weight", "0", "fallback_weight");
    expect_invalid("pullback_max", "-0.001", "pullback_max");
    expect_invalid("zmp_center_weight", "-1", "zmp_center_weight = -1 is out of range");
    expect_invalid("zmp_center_weight", "inf", "zmp_center_weight");
}
END_TEST

START_TEST(test_periodic_residual_needs_a_preview)
{
    ismpc_params_t p;
    char err[256];
    ismpc_params_preset(&p, "nao");
    ismpc_params_set(&p, "Tp", "1.0", err, sizeof err);
    ismpc_params_set(&p, "tail_residual", "periodic", err, sizeof err);
    ck_assert_int_eq(ismpc_params_validate(&p, err, sizeof err), ISMPC_ERR_PARAM);
    ck_assert_ptr_nonnull(strstr(err, "tail_residual"));
}
END_TEST

int main(void)
{
    Suite *s = suite_create("params");
    TCase *tc = tcase_create("params");
    tcase_add_test(tc, test_presets_hold_the_papers_values);
    tcase_add_test(tc, test_set_parses_values_and_names_bad_ones);
    tcase_add_test(tc, test_validation_names_the_field);
    tcase_add_test(tc, test_periodic_residual_needs_a_preview);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
