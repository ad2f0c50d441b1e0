/* LIP with dynamic extension (4), DCM coordinates (8)-(11), closed forms (14)-(15). */
#include <check.h>
#include <math.h>
#include <stdlib.h>

#include "ismpc.h"
#include "ismpc_test_util.h"

static const double ETA = 3.5464; /* sqrt(9.81 / 0.78) */

/* Right-hand side of (4) with an extra CoM acceleration. */
static void rhs(const double s[3], double u, double acc, double d[3])
{
    d[0] = s[1];
    d[1] = ETA * ETA * (s[0] - s[2]) + acc;
    d[2] = u;
}

static void rk4(double s[3], double u, double acc, double dt, int steps)
{
    int k, i;
    const double h = dt / steps;
    for (k = 0; k < steps; k++) {
        double k1[3], k2[3], k3[3], k4[3], t[3];
        rhs(s, u, acc, k1);
        for (i = 0; i < 3; i++) t[i] = s[i] + 0.5 * h * k1[i];
        rhs(t, u, acc, k2);
        for (i = 0; i < 3; i++) t[i] = s[i] + 0.5 * h * k2[i];
        rhs(t, u, acc, k3);
        for (i = 0; i < 3; i++) t[i] = s[i] + h * k3[i];
        rhs(t, u, acc, k4);
        for (i = 0; i < 3; i++) s[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
}

START_TEST(test_init_rejects_bad_args)
{
    ismpc_lip_t lip;
    ck_assert_int_eq(ismpc_lip_init(&lip, 0.0, 0.01), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_lip_init(&lip, ETA, -0.01), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_lip_init(&lip, NAN, 0.01), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_lip_init(NULL, ETA, 0.01), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_lip_init(&lip, ETA, 0.01), ISMPC_OK);
    ck_assert_double_eq_tol(lip.lambda, exp(-ETA * 0.01), 1e-15);
}
END_TEST

START_TEST(test_exact_discretisation_matches_integration)
{
    ismpc_lip_t lip;
    double s[3] = {0.02, -0.1, 0.01}, a[3], b[3], acc;
    const double u = 0.3;
    int i;
    ismpc_lip_init(&lip, ETA, 0.01);
    for (i = 0; i < 3; i++) b[i] = s[i];
    ismpc_lip_step(&lip, s, u, a);
    rk4(b, u, 0.0, 0.01, 200);
    for (i = 0; i < 3; i++)
        ck_assert_double_eq_tol(a[i], b[i], 1e-12);
    /* with a push acceleration, over a longer interval */
    for (i = 0; i < 3; i++) b[i] = s[i];
    ismpc_lip_evolve(ETA, s, u, 2.5, 0.3, a, &acc);
    rk4(b, u, 2.5, 0.3, 3000);
    for (i = 0; i < 3; i++)
        ck_assert_double_eq_tol(a[i], b[i], 1e-11);
    ck_assert_double_eq_tol(acc, ETA * ETA * (a[0] - a[2]) + 2.5, 1e-12);
}
END_TEST

START_TEST(test_dcm_dynamics)
{
    /* (10), (11): x_s' = -eta (x_s - x_z), x_u' = eta (x_u - x_z), checked by finite differences */
    const double s[3] = {0.05, 0.2, 0.01}, h = 1e-6;
    double a[3];
    double xu0, xs0, xu1, xs1;
    ismpc_lip_evolve(ETA, s, 0.0, 0.0, h, a, NULL);
    xu0 = ismpc_lip_dcm(ETA, s[0], s[1]);
    xs0 = ismpc_lip_stable_component(ETA, s[0], s[1]);
    xu1 = ismpc_lip_dcm(ETA, a[0], a[1]);
    xs1 = ismpc_lip_stable_component(ETA, a[0], a[1]);
    ck_assert_double_eq_tol((xu1 - xu0) / h, ETA * (xu0 - s[2]), 1e-5);
    ck_assert_double_eq_tol((xs1 - xs0) / h, -ETA * (xs0 - s[2]), 1e-5);
    ck_assert_double_eq_tol(0.5 * (xu0 + xs0), s[0], 1e-15);
}
END_TEST

/* eta * int_{t0}^{inf} e^{-eta (tau - t0)} x_z(tau) dtau by composite Simpson, for the piecewise-
 * linear ZMP of (5) with velocities v[0..n-1] (zero afterwards) starting from z0 at tau = 0. */
static double zmp_at(double z0, const double *v, int n, double delta, double tau)
{
    double z = z0;
    int i;
    for (i = 0; i < n; i++) {
        const double a = i * delta;
        if (tau <= a)
            break;
        z += v[i] * (tau < a + delta ? tau - a : delta);
    }
    return z;
}

static double quadrature(double z0, const double *v, int n, double delta, double t0)
{
    const double T = t0 + 40.0 / ETA;
    const int N = 200000;
    const double h = (T - t0) / N;
    double sum = 0.0;
    int k;
    for (k = 0; k <= N; k++) {
        const double tau = t0 + k * h;
        const double w = (k == 0 || k == N) ? 1.0 : (k % 2 ? 4.0 : 2.0);
        sum += w * exp(-ETA * (tau - t0)) * zmp_at(z0, v, n, delta, tau);
    }
    return ETA * sum * h / 3.0;
}

START_TEST(test_closed_forms_14_15_against_quadrature)
{
    ismpc_lip_t lip;
    double v[60];
    int i;
    const int C = 25;
    srand(7);
    for (i = 0; i < 60; i++)
        v[i] = ((double)rand() / RAND_MAX - 0.5) * 0.8;
    ismpc_lip_init(&lip, ETA, 0.01);
    /* (14) is (12) at t_k = 0 */
    ck_assert_double_eq_tol(ismpc_lip_stable_dcm(&lip, 0.03, v, 60), quadrature(0.03, v, 60, 0.01, 0.0),
                            1e-9);
    /* (15) is (13) at t_{k+C} */
    ck_assert_double_eq_tol(ismpc_lip_terminal_dcm(&lip, 0.03, v, 60, C),
                            quadrature(0.03, v, 60, 0.01, C * 0.01), 1e-9);
}
END_TEST

START_TEST(test_stable_initialisation_bounds_the_com)
{
    /* x_u from (14) keeps x_c - x_z bounded; a 1 mm error in x_u diverges (the LIP is unstable) */
    ismpc_lip_t lip;
    double v[100];
    int i, k;
    ismpc_lip_init(&lip, ETA, 0.01);
    for (i = 0; i < 100; i++)
        v[i] = 0.2 * sin(0.1 * i);
    for (k = 0; k < 2; k++) {
        const double z0 = 0.0, xu = ismpc_lip_stable_dcm(&lip, z0, v, 100) + (k ? 1e-3 : 0.0);
        const double xc = 0.01; /* any x_s: x_c = (x_s + x_u) / 2 */
        double s[3] = {xc, ETA * (xu - xc), z0};
        double worst = 0.0;
        for (i = 0; i < 1000; i++) {
            ismpc_lip_step(&lip, s, i < 100 ? v[i] : 0.0, s);
            if (fabs(s[0] - s[2]) > worst)
                worst = fabs(s[0] - s[2]);
        }
        if (k == 0)
            ck_assert_msg(worst < 0.1, "bounded run reached |x_c - x_z| = %g", worst);
        else
            ck_assert_msg(worst > 1.0, "perturbed run stayed at %g", worst);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("lip");
    TCase *tc = tcase_create("lip");
    tcase_add_test(tc, test_init_rejects_bad_args);
    tcase_add_test(tc, test_exact_discretisation_matches_integration);
    tcase_add_test(tc, test_dcm_dynamics);
    tcase_add_test(tc, test_closed_forms_14_15_against_quadrature);
    tcase_add_test(tc, test_stable_initialisation_bounds_the_com);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
