/* Feasibility analysis: width (27), preview condition (28), the continuous-time bounds (26) and
 * the exact interval of the sampled QP against the solver's verdict. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc.h"
#include "ismpc_test_util.h"

typedef struct {
    ismpc_scenario_t sc;
    ismpc_footplan_t plan;
    ismpc_mpc_state_t state; /* at tick */
    long tick;
    void *mem;
    ismpc_mpc_t *mpc;
} fixture_t;

/* Run sim3 (anticipative) to @p tick and keep its state, plus a fresh MPC workspace. */
static fixture_t *setup(long tick)
{
    fixture_t *f = calloc(1, sizeof *f);
    ismpc_runner_t *r;
    ismpc_runner_record_t rec;
    size_t need;
    void *mem;
    char err[256];
    long k;
    tu_load_scenario(&f->sc, "scenarios/sim3_anticipative.scn");
    need = ismpc_runner_work_size(&f->sc);
    mem = malloc(need);
    ck_assert_int_eq(ismpc_runner_init(&r, mem, need, &f->sc, NULL, err, sizeof err), ISMPC_OK);
    for (k = 0; k <= tick; k++)
        ck_assert_int_eq(ismpc_runner_step(r, &rec), ISMPC_OK);
    f->state = rec.state;
    f->plan = *ismpc_runner_plan(r);
    f->tick = tick;
    free(mem);
    need = ismpc_mpc_work_size(&f->sc.params);
    f->mem = malloc(need);
    ck_assert_int_eq(ismpc_mpc_init(&f->mpc, f->mem, need, &f->sc.params, err, sizeof err), ISMPC_OK);
    return f;
}

static void teardown(fixture_t *f)
{
    free(f->mem);
    free(f);
}

START_TEST(width_27_of_the_continuous_bounds)
{
    fixture_t *f = setup(0);
    const double eta = ismpc_params_eta(&f->sc.params);
    const double width = ismpc_feasibility_width(eta, 0.04, 0.8);
    long tick;
    int axis;
    ck_assert_double_eq_tol(width, 0.04 * (1 - exp(-eta * 0.8)), 1e-15);
    /* during regular walking (after the initial double support, before the final one) */
    for (tick = 120; tick < 700; tick += 7) {
        for (axis = 0; axis < 2; axis++) {
            double lo, hi;
            ck_assert_int_eq(ismpc_feasibility_bounds(&f->sc.params, &f->plan, tick, axis, &lo, &hi), ISMPC_OK);
            ck_assert_double_eq_tol(hi - lo, width, 1e-12);
        }
    }
    /* the larger initial region widens the range at the start */
    {
        double lo, hi;
        ismpc_feasibility_bounds(&f->sc.params, &f->plan, 0, 1, &lo, &hi);
        ck_assert(hi - lo > width + 0.05);
    }
    teardown(f);
}
END_TEST

START_TEST(preview_condition_28)
{
    const double eta = sqrt(9.81 / 0.78);
    ck_assert_double_eq_tol(ismpc_feasibility_min_preview(eta, 0.04, 0.5, 1.8),
                            0.5 + log(2 * 1.8 / (eta * 0.04)) / eta, 1e-12);
    /* slow ZMP: the control horizon alone suffices */
    ck_assert_double_eq(ismpc_feasibility_min_preview(eta, 0.04, 0.5, 0.01), 0.5);
    ck_assert_double_eq(ismpc_feasibility_min_preview(eta, 0.04, 0.5, 0.0), 0.5);
    /* taller robots need a longer preview, as the paper notes */
    ck_assert(ismpc_feasibility_min_preview(sqrt(9.81 / 1.6), 0.04, 0.5, 1.8) >
              ismpc_feasibility_min_preview(eta, 0.04, 0.5, 1.8));
}
END_TEST

START_TEST(max_center_speed_of_the_plan)
{
    fixture_t *f = setup(0);
    ck_assert_double_eq_tol(ismpc_feasibility_max_center_speed(&f->plan, 0, 0.01), 1.0, 1e-9);
    ck_assert_double_eq_tol(ismpc_feasibility_max_center_speed(&f->plan, 1, 0.01), 1.8, 1e-9);
    teardown(f);
}
END_TEST

/* Set the DCM of @p axis to @p xu by changing the CoM velocity. */
static void set_dcm(ismpc_mpc_state_t *s, int axis, double xu, double eta)
{
    double *a = axis ? s->y : s->x;
    a[1] = eta * (xu - a[0]);
}

START_TEST(sampled_interval_matches_the_solver)
{
    const long ticks[3] = {60, 250, 433};
    int q, axis;
    for (q = 0; q < 3; q++) {
        fixture_t *f = setup(ticks[q]);
        const double eta = ismpc_params_eta(&f->sc.params);
        ismpc_mpc_result_t res;
        for (axis = 0; axis < 2; axis++) {
            double lo, hi, lo26, hi26;
            const double eps = 1e-6;
            const double probes[4] = {-eps, eps, -eps, eps};
            int k;
            ck_assert_int_eq(ismpc_mpc_solve(f->mpc, f->tick, &f->state, &f->plan, &res), ISMPC_OK);
            ck_assert_int_eq(res.qp.status, ISMPC_QP_SOLVED);
            ck_assert_int_eq(ismpc_feasibility_sampled_interval(f->mpc, axis, axis ? f->state.y[2] : f->state.x[2], &lo, &hi), ISMPC_OK);
            ck_assert(lo < hi);
            /* the continuous-time bounds (26) are close to, but not exactly, the sampled QP's */
            ck_assert_int_eq(ismpc_feasibility_bounds(&f->sc.params, &f->plan, f->tick, axis, &lo26, &hi26), ISMPC_OK);
            ck_assert_msg(fabs(lo26 - lo) < 0.01 && fabs(hi26 - hi) < 0.01, "tick %ld axis %d: [%g, %g] vs [%g, %g]",
                          f->tick, axis, lo, hi, lo26, hi26);
            ck_assert(fabs(lo26 - lo) > 1e-7 || fabs(hi26 - hi) > 1e-7);
            /* just inside each end: solved; just outside: infeasible */
            for (k = 0; k < 4; k++) {
                ismpc_mpc_state_t s = f->state;
                const double xu = (k < 2 ? lo : hi) + probes[k];
                const int inside = (k < 2) ? probes[k] > 0 : probes[k] < 0;
                set_dcm(&s, axis, xu, eta);
                ismpc_mpc_reset(f->mpc);
                ck_assert_int_eq(ismpc_mpc_solve(f->mpc, f->tick, &s, &f->plan, &res), ISMPC_OK);
                ck_assert_msg((res.qp.status == ISMPC_QP_SOLVED) == inside,
                              "tick %ld axis %d x_u = %s %+g: solver says %s", f->tick, axis,
                              k < 2 ? "lo" : "hi", probes[k], ismpc_qp_result_str(res.qp.status));
            }
        }
        teardown(f);
    }
}
END_TEST

START_TEST(interval_unsupported_cases)
{
    fixture_t *f = setup(0);
    ismpc_mpc_result_t res;
    ismpc_params_t p = f->sc.params;
    void *mem;
    ismpc_mpc_t *m;
    double lo, hi;
    char err[256];
    size_t need;
    /* footstep variables: the box picture no longer holds */
    p.beta = 1e4;
    need = ismpc_mpc_work_size(&p);
    mem = malloc(need);
    ck_assert_int_eq(ismpc_mpc_init(&m, mem, need, &p, err, sizeof err), ISMPC_OK);
    ck_assert_int_eq(ismpc_mpc_solve(m, 200, &f->state, &f->plan, &res), ISMPC_OK);
    ck_assert_int_eq(ismpc_feasibility_sampled_interval(m, 0, 0.0, &lo, &hi), ISMPC_ERR_UNSUPPORTED);
    free(mem);
    /* the standard MPC has no stability constraint */
    p.beta = INFINITY;
    p.controller = ISMPC_CONTROLLER_STANDARD;
    need = ismpc_mpc_work_size(&p);
    mem = malloc(need);
    ck_assert_int_eq(ismpc_mpc_init(&m, mem, need, &p, err, sizeof err), ISMPC_OK);
    ck_assert_int_eq(ismpc_mpc_solve(m, 200, &f->state, &f->plan, &res), ISMPC_OK);
    ck_assert_int_eq(ismpc_feasibility_sampled_interval(m, 0, 0.0, &lo, &hi), ISMPC_ERR_UNSUPPORTED);
    free(mem);
    teardown(f);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("feasibility");
    TCase *tc = tcase_create("feasibility");
    tcase_add_test(tc, width_27_of_the_continuous_bounds);
    tcase_add_test(tc, preview_condition_28);
    tcase_add_test(tc, max_center_speed_of_the_plan);
    tcase_add_test(tc, sampled_interval_matches_the_solver);
    tcase_add_test(tc, interval_unsupported_cases);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
