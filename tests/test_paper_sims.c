/*
 * The paper's LIP simulations (Sec. VII-A and VII-B3) as assertions, on the shipped scenario files
 * (tests/scenarios/, geometry in gen_paper_sims.py): h_c = 0.78 m, Ts = 0.5 s split 0.4 / 0.1,
 * d_z = 0.04 m, delta = 0.01 s, fixed footsteps. Every run also checks: the predicted ZMP of every
 * solved QP lies in its region, every solution satisfies the KKT conditions, and the exact
 * feasibility interval agrees with the solver's verdict at every tick.
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc.h"
#include "ismpc_test_util.h"

#define BOUNDED 0.2 /* m: |CoM - ZMP| of a bounded gait stays far below this */

static void check_invariants(const char *name, const tu_run_t *run, int analysed)
{
    ck_assert_msg(run->max_zmp_violation < 1e-8, "%s: predicted ZMP leaves its region by %g m", name,
                  run->max_zmp_violation);
    ck_assert_msg(run->max_kkt < 1e-6, "%s: KKT residual %g", name, run->max_kkt);
    if (!analysed)
        return; /* the standard MPC has no stability constraint to analyse */
    ck_assert_msg(run->feas_disagreements == 0, "%s: feasibility analysis disagrees with the solver "
                                                "at %ld of %ld ticks", name, run->feas_disagreements,
                  run->feas_checked);
    ck_assert_msg(run->feas_checked >= run->ticks - 2, "%s: only %ld of %ld ticks checked", name,
                  run->feas_checked, run->ticks);
}

static void run_file(const char *file, tu_run_t *run)
{
    ismpc_scenario_t *sc = malloc(sizeof *sc);
    char path[256];
    ck_assert(sc != NULL);
    snprintf(path, sizeof path, "scenarios/%s.scn", file);
    tu_load_scenario(sc, path);
    tu_run(sc, run, NULL, NULL);
    check_invariants(file, run, sc->params.controller == ISMPC_CONTROLLER_ISMPC);
    free(sc);
}

static void expect_bounded(const char *file)
{
    tu_run_t run;
    run_file(file, &run);
    ck_assert_msg(run.run_state == ISMPC_RUN_DONE, "%s ended '%s' at t = %g", file,
                  ismpc_run_state_str(run.run_state), run.end_t);
    ck_assert_msg(run.max_com_minus_zmp[0] < BOUNDED && run.max_com_minus_zmp[1] < BOUNDED,
                  "%s: |CoM - ZMP| reached (%g, %g)", file, run.max_com_minus_zmp[0],
                  run.max_com_minus_zmp[1]);
}

static void expect_end(const char *file, int state)
{
    tu_run_t run;
    run_file(file, &run);
    ck_assert_msg(run.run_state == state, "%s ended '%s' at t = %g, expected '%s'", file,
                  ismpc_run_state_str(run.run_state), run.end_t, ismpc_run_state_str(state));
}

START_TEST(sim1_both_bounded_with_long_horizon)
{
    expect_bounded("sim1_ismpc_periodic");
    expect_bounded("sim1_standard");
}
END_TEST

START_TEST(sim2_standard_diverges_ismpc_bounded)
{
    expect_bounded("sim2_ismpc_periodic");
    expect_end("sim2_standard", ISMPC_RUN_DIVERGED);
}
END_TEST

START_TEST(sim2bis_high_com_standard_diverges_ismpc_bounded)
{
    expect_bounded("sim2bis_ismpc_periodic");
    expect_end("sim2bis_standard", ISMPC_RUN_DIVERGED);
}
END_TEST

START_TEST(sim3_truncated_loses_feasibility_periodic_keeps_it)
{
    expect_end("sim3_truncated", ISMPC_RUN_INFEASIBLE);
    expect_bounded("sim3_periodic");
    expect_bounded("sim3_anticipative");
}
END_TEST

START_TEST(sim4_periodic_loses_feasibility_anticipative_keeps_it)
{
    expect_end("sim4_periodic", ISMPC_RUN_INFEASIBLE);
    expect_bounded("sim4_anticipative");
}
END_TEST

/* Terminal-constraint forms on every solved iteration: (20) <=> (21) and (22) <=> (23). */
typedef struct {
    int tail;
    long checked;
    double worst;
} terminal_ctx_t;

static void terminal_hook(const ismpc_runner_t *r, const ismpc_runner_record_t *rec, void *vctx)
{
    terminal_ctx_t *ctx = vctx;
    const ismpc_mpc_t *m = ismpc_runner_mpc(r);
    const int C = ismpc_mpc_control_ticks(m);
    const double eta = sqrt(9.81 / 0.78);
    int axis;
    if (rec->mpc.qp.status != ISMPC_QP_SOLVED)
        return;
    for (axis = 0; axis < 2; axis++) {
        const double *pr = ismpc_mpc_prediction(m, axis);
        const double *st = axis ? rec->state.y : rec->state.x;
        const double xu_end = ismpc_lip_dcm(eta, pr[3 * C], pr[3 * C + 1]);
        const double xu0 = ismpc_lip_dcm(eta, st[0], st[1]);
        const double err = ctx->tail == ISMPC_TAIL_TRUNCATED
                               ? xu_end - pr[3 * C + 2]                       /* (21) */
                               : (xu_end - pr[3 * C + 2]) - (xu0 - st[2]);    /* (23) */
        if (fabs(err) > ctx->worst)
            ctx->worst = fabs(err);
    }
    ctx->checked++;
}

START_TEST(stability_constraints_equal_terminal_constraints)
{
    const char *files[2] = {"scenarios/sim3_truncated.scn", "scenarios/sim3_periodic.scn"};
    int k;
    for (k = 0; k < 2; k++) {
        ismpc_scenario_t *sc = malloc(sizeof *sc);
        terminal_ctx_t ctx = {0, 0, 0.0};
        tu_run_t run;
        tu_load_scenario(sc, files[k]);
        sc->duration = 4.0;
        ctx.tail = sc->params.tail;
        tu_run(sc, &run, terminal_hook, &ctx);
        ck_assert_msg(ctx.checked > 300, "%s: only %ld solved ticks", files[k], ctx.checked);
        ck_assert_msg(ctx.worst < 1e-9, "%s: terminal constraint off by %g m", files[k], ctx.worst);
        free(sc);
    }
}
END_TEST

/*
 * Which anticipative tail keeps recursive feasibility when (28) holds: Tc = 0.5 s, Tp = 1.5 s on
 * the regular walk. The position form (the tail at the region centre, Proposition 5's assumption)
 * does; the velocity form of (18), whose tail starts from the last planned ZMP sample, does not.
 */
START_TEST(anticipative_position_form_is_recursively_feasible)
{
    ismpc_scenario_t *sc = malloc(sizeof *sc);
    ismpc_footplan_t *plan = malloc(sizeof *plan);
    tu_run_t run;
    char err[256];
    double eta, vmax, tp_min;
    tu_load_scenario(sc, "scenarios/sim3_anticipative.scn");
    sc->params.Tc = 0.5;
    sc->params.Tp = 1.5;
    eta = ismpc_params_eta(&sc->params);
    ck_assert_int_eq(ismpc_footplan_build(plan, sc->footsteps, sc->n_footsteps, 0.01, sc->params.T_ds,
                                          sc->params.T_init_ds, 0.04, 0.04, err, sizeof err),
                     ISMPC_OK);
    /* (28) holds on both axes: the coronal centre speed 0.18 m / 0.1 s is the binding one */
    vmax = ismpc_feasibility_max_center_speed(plan, 1, 0.01);
    ck_assert_double_eq_tol(vmax, 1.8, 1e-9);
    tp_min = ismpc_feasibility_min_preview(eta, 0.04, 0.5, vmax);
    ck_assert_msg(tp_min <= 1.5 && tp_min > 1.3, "(28) needs Tp >= %g", tp_min);
    ck_assert(ismpc_feasibility_min_preview(eta, 0.04, 0.5, ismpc_feasibility_max_center_speed(plan, 0, 0.01)) <= 1.5);

    sc->params.tail_form = ISMPC_TAIL_FORM_POSITION;
    tu_run(sc, &run, NULL, NULL);
    check_invariants("position form", &run, 1);
    ck_assert_msg(run.run_state == ISMPC_RUN_DONE, "position form ended '%s' at t = %g",
                  ismpc_run_state_str(run.run_state), run.end_t);

    sc->params.tail_form = ISMPC_TAIL_FORM_VELOCITY;
    tu_run(sc, &run, NULL, NULL);
    check_invariants("velocity form", &run, 1);
    ck_assert_msg(run.run_state == ISMPC_RUN_INFEASIBLE, "velocity form ended '%s'",
                  ismpc_run_state_str(run.run_state));
    free(plan);
    free(sc);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("paper_sims");
    TCase *tc = tcase_create("paper_sims");
    tcase_add_test(tc, sim1_both_bounded_with_long_horizon);
    tcase_add_test(tc, sim2_standard_diverges_ismpc_bounded);
    tcase_add_test(tc, sim2bis_high_com_standard_diverges_ismpc_bounded);
    tcase_add_test(tc, sim3_truncated_loses_feasibility_periodic_keeps_it);
    tcase_add_test(tc, sim4_periodic_loses_feasibility_anticipative_keeps_it);
    tcase_add_test(tc, stability_constraints_equal_terminal_constraints);
    tcase_add_test(tc, anticipative_position_form_is_recursively_feasible);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
