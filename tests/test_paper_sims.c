/*
 * The paper's LIP simulations (Sec. VII-A and VII-B3) as assertions, on the shipped scenario files
 * (tools/scenarios/, geometry in gen_paper_sims.py): h_c = 0.78 m, Ts = 0.5 s split 0.4 / 0.1,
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
    snprintf(path, sizeof path, "%s.scn", file);
    tu_load_scenario(sc, path);
    tu_run(sc, run, NULL, NULL);
    check_invariants(file, run, sc->params.controller == ISMPC_CONTROLLER_ISMPC);
    free(sc);
}

/* The file's "# expect:" line (what the report checks ismpc-plan's run against) says the same. */
static void expect_file_says(const char *file, int state)
{
    char name[256];
    int says;
    snprintf(name, sizeof name, "%s.scn", file);
    says = tu_scenario_expected_end(name);
    ck_assert_msg(says == state, "%s expects '%s', this test '%s'", name, ismpc_run_state_str(says),
                  ismpc_run_state_str(state));
}

static void expect_bounded(const char *file)
{
    tu_run_t run;
    expect_file_says(file, ISMPC_RUN_DONE);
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
    expect_file_says(file, state);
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

/* Sim 4 retraces the support points (x = 0.15, 0.30, 0.15, 0); the variant sends each foot back
 * to its own first footprint (x = 0.15, 0.30, 0, 0). The periodic tail fails in both. */
START_TEST(sim4_periodic_loses_feasibility_anticipative_keeps_it)
{
    expect_end("sim4_periodic", ISMPC_RUN_INFEASIBLE);
    expect_bounded("sim4_anticipative");
    expect_end("sim4_own_footprints_periodic", ISMPC_RUN_INFEASIBLE);
    expect_bounded("sim4_own_footprints_anticipative");
}
END_TEST

/* How far the ZMP sits from the centre of its region at t_k, in the region's own frame, as a
 * fraction of the half size (0 centre, 1 edge): largest and mean over single-support ticks. */
typedef struct {
    double max_frac, sum_frac;
    long n, beyond_half; /* single-support ticks; those farther than half the half size */
} centring_ctx_t;

static void centring_hook(const ismpc_runner_t *r, const ismpc_runner_record_t *rec, void *vctx)
{
    centring_ctx_t *ctx = vctx;
    const ismpc_footplan_t *plan = ismpc_runner_plan(r);
    ismpc_region_t reg;
    double cx, cy, c, sn, lx, ly, frac;
    ismpc_timeline_region(plan, rec->tick, &reg);
    if (reg.phase != ISMPC_PHASE_SS)
        return;
    ismpc_timeline_center(plan, &reg, &cx, &cy);
    c = cos(reg.theta);
    sn = sin(reg.theta);
    lx = c * (rec->state.x[2] - cx) + sn * (rec->state.y[2] - cy);
    ly = -sn * (rec->state.x[2] - cx) + c * (rec->state.y[2] - cy);
    frac = fabs(lx) / reg.half_x > fabs(ly) / reg.half_y ? fabs(lx) / reg.half_x : fabs(ly) / reg.half_y;
    if (frac > ctx->max_frac)
        ctx->max_frac = frac;
    ctx->sum_frac += frac;
    ctx->beyond_half += frac > 0.5;
    ctx->n++;
}

static void run_centring(const char *file, tu_run_t *run, centring_ctx_t *ctx)
{
    ismpc_scenario_t *sc = malloc(sizeof *sc);
    char path[256];
    ck_assert(sc != NULL);
    snprintf(path, sizeof path, "%s.scn", file);
    tu_load_scenario(sc, path);
    memset(ctx, 0, sizeof *ctx);
    tu_run(sc, run, centring_hook, ctx);
    check_invariants(file, run, sc->params.controller == ISMPC_CONTROLLER_ISMPC);
    free(sc);
}

/*
 * Sim 2 ter (Fig. 11): the ZMP-centring cost term (zmp_center_weight) added to both controllers
 * of Sim 2. The standard MPC still diverges, earlier than without the term; IS-MPC stays bounded
 * with the ZMP well inside its region.
 */
START_TEST(sim2ter_centring_term_standard_diverges_earlier_ismpc_bounded)
{
    tu_run_t plain, centred;
    centring_ctx_t cp, cc;
    expect_end("sim2ter_standard", ISMPC_RUN_DIVERGED);
    run_centring("sim2_standard", &plain, &cp);
    run_centring("sim2ter_standard", &centred, &cc);
    ck_assert_msg(plain.run_state == ISMPC_RUN_DIVERGED && centred.run_state == ISMPC_RUN_DIVERGED,
                  "standard MPC: '%s' without the term, '%s' with it", ismpc_run_state_str(plain.run_state),
                  ismpc_run_state_str(centred.run_state));
    ck_assert_msg(centred.end_t < plain.end_t - 0.5, "standard MPC with the term diverged at t = %g s, "
                  "without it at %g s", centred.end_t, plain.end_t);

    run_centring("sim2_ismpc_periodic", &plain, &cp);
    run_centring("sim2ter_ismpc_periodic", &centred, &cc);
    ck_assert_msg(centred.run_state == ISMPC_RUN_DONE, "IS-MPC with the term ended '%s' at t = %g",
                  ismpc_run_state_str(centred.run_state), centred.end_t);
    ck_assert_msg(centred.max_com_minus_zmp[0] < BOUNDED && centred.max_com_minus_zmp[1] < BOUNDED,
                  "IS-MPC with the term: |CoM - ZMP| reached (%g, %g)", centred.max_com_minus_zmp[0],
                  centred.max_com_minus_zmp[1]);
    /* Sim 2's IS-MPC uses its whole region (the ZMP at an edge most of single support); with the
     * term the ZMP stays well inside it (measured: mean 0.95 of the half size without, 0.06 with;
     * 674 and 3 of 680 single-support ticks beyond half of it) */
    ck_assert_msg(cp.sum_frac / cp.n > 0.8 && cc.sum_frac / cc.n < 0.15, "mean ZMP offset %g without the term, %g "
                  "with it (fractions of the half size)", cp.sum_frac / cp.n, cc.sum_frac / cc.n);
    ck_assert_msg(cc.beyond_half * 50 < cc.n, "with the term the ZMP is beyond half its half size at %ld of %ld "
                  "single-support ticks", cc.beyond_half, cc.n);
}
END_TEST

/* Widths and positions of the bounds (26) along a run, per axis. */
typedef struct {
    long n, with_bounds, dcm_outside[2];
    double width_dev_x;       /* largest |width - (27)| on x, every tick */
    double width_dev_y;       /* the same on y, single-foot regions over the control horizon */
    double max_width;         /* m, largest width on either axis where it is (27) */
    double worst_decrease;    /* m, largest decrease of either x bound from one tick to the next */
    double first_mid, last_mid; /* m, midpoint of the x range at the first and last tick */
    double prev_lo, prev_hi;
    double rise_before_step;  /* m, rise of the x midpoint over [t_first - Tp, t_first] */
    double mid_at[1000];
    double width27, Tc, t_first_land, t_last_land;
} fig12_ctx_t;

static void fig12_hook(const ismpc_runner_t *r, const ismpc_runner_record_t *rec, void *vctx)
{
    fig12_ctx_t *ctx = vctx;
    double w;
    int axis;
    (void)r;
    ctx->n++;
    if (!rec->has_bounds26)
        return;
    ctx->with_bounds++;
    for (axis = 0; axis < 2; axis++)
        if (rec->dcm[axis] < rec->bounds26_lo[axis] - 1e-9 || rec->dcm[axis] > rec->bounds26_hi[axis] + 1e-9)
            ctx->dcm_outside[axis]++;
    w = rec->bounds26_hi[0] - rec->bounds26_lo[0];
    if (fabs(w - ctx->width27) > ctx->width_dev_x)
        ctx->width_dev_x = fabs(w - ctx->width27);
    if (w > ctx->max_width)
        ctx->max_width = w;
    /* y: the regions over [t, t + Tc] are single feet and moving ones, between the initial and the
     * final double support */
    if (rec->t >= 1.0 && rec->t + ctx->Tc < ctx->t_last_land - 1e-9) {
        w = rec->bounds26_hi[1] - rec->bounds26_lo[1];
        if (fabs(w - ctx->width27) > ctx->width_dev_y)
            ctx->width_dev_y = fabs(w - ctx->width27);
        if (w > ctx->max_width)
            ctx->max_width = w;
    }
    if (ctx->with_bounds > 1) {
        if (ctx->prev_lo - rec->bounds26_lo[0] > ctx->worst_decrease)
            ctx->worst_decrease = ctx->prev_lo - rec->bounds26_lo[0];
        if (ctx->prev_hi - rec->bounds26_hi[0] > ctx->worst_decrease)
            ctx->worst_decrease = ctx->prev_hi - rec->bounds26_hi[0];
    } else {
        ctx->first_mid = 0.5 * (rec->bounds26_lo[0] + rec->bounds26_hi[0]);
    }
    ctx->prev_lo = rec->bounds26_lo[0];
    ctx->prev_hi = rec->bounds26_hi[0];
    ctx->last_mid = 0.5 * (rec->bounds26_lo[0] + rec->bounds26_hi[0]);
    if (rec->tick < 1000)
        ctx->mid_at[rec->tick] = ctx->last_mid;
}

static void run_fig12(const char *file, double Tp, tu_run_t *run, fig12_ctx_t *ctx)
{
    ismpc_scenario_t *sc = malloc(sizeof *sc);
    char path[256];
    ck_assert(sc != NULL);
    snprintf(path, sizeof path, "%s.scn", file);
    tu_load_scenario(sc, path);
    if (Tp > 0.0)
        sc->params.Tp = Tp;
    ck_assert_double_eq_tol(sc->params.Tc, 0.5, 1e-12);
    memset(ctx, 0, sizeof *ctx);
    ctx->Tc = sc->params.Tc;
    ctx->width27 = ismpc_feasibility_width(ismpc_params_eta(&sc->params), 0.04, 0.5);
    ctx->t_first_land = sc->footsteps[2].t;
    ctx->t_last_land = sc->footsteps[sc->n_footsteps - 1].t;
    tu_run(sc, run, fig12_hook, ctx);
    check_invariants(file, run, 1);
    free(sc);
}

/*
 * Fig. 12: the feasibility region (26) along a walk with Tc = 0.5 s, Tp = 1.0 s, the anticipative
 * tail with the residual truncated: its extension is constant, (27), and smaller than d_z, and it
 * shifts towards the next ZMP region as a step is approached; the DCM stays inside it.
 */
START_TEST(fig12_feasibility_region_along_a_walk)
{
    const char *files[2] = {"fig12_single_step", "fig12_steps"};
    const double end_x[2] = {0.1, 1.6};
    int k;
    for (k = 0; k < 2; k++) {
        tu_run_t run;
        fig12_ctx_t *ctx = malloc(sizeof *ctx);
        long land, from;
        run_fig12(files[k], 0.0, &run, ctx);
        ck_assert_msg(run.run_state == ISMPC_RUN_DONE, "%s ended '%s' at t = %g", files[k],
                      ismpc_run_state_str(run.run_state), run.end_t);
        ck_assert_int_eq(ctx->with_bounds, ctx->n);
        ck_assert_msg(ctx->dcm_outside[0] == 0 && ctx->dcm_outside[1] == 0, "%s: DCM outside (26) at %ld / %ld ticks",
                      files[k], ctx->dcm_outside[0], ctx->dcm_outside[1]);
        ck_assert_msg(ctx->width_dev_x < 1e-12 && ctx->width_dev_y < 1e-12, "%s: width off (27) by %g (x), %g (y)",
                      files[k], ctx->width_dev_x, ctx->width_dev_y);
        ck_assert(ctx->max_width < 0.04 * 0.85); /* (27): 0.0332 m of d_z = 0.04 m */
        /* a forward walk: the range only moves forward, from between the first feet to the last */
        ck_assert_msg(ctx->worst_decrease < 1e-12, "%s: an x bound moved back by %g m", files[k], ctx->worst_decrease);
        ck_assert_double_eq_tol(ctx->first_mid, 0.0, 1e-9);
        ck_assert_double_eq_tol(ctx->last_mid, end_x[k], 1e-6);
        /* gradually, as the first step approaches: it has started rising Tp before the touchdown */
        land = lround(ctx->t_first_land / 0.01);
        from = land - 100;
        ck_assert(ctx->mid_at[from + 10] > ctx->mid_at[from] + 1e-4);
        ck_assert(ctx->mid_at[land] > ctx->mid_at[from + 50] + 0.01);
        ck_assert(ctx->mid_at[land] < end_x[k] - 0.01 || k == 1);
        free(ctx);
    }
    /* the walk at the paper's Tp = 1.0 s, below (28): feasibility is lost in y at the first step */
    {
        tu_run_t run;
        fig12_ctx_t *ctx = malloc(sizeof *ctx);
        run_fig12("fig12_steps", 1.0, &run, ctx);
        ck_assert_msg(run.run_state == ISMPC_RUN_INFEASIBLE, "fig12_steps at Tp = 1.0 s ended '%s' at t = %g",
                      ismpc_run_state_str(run.run_state), run.end_t);
        ck_assert_double_eq_tol(run.end_t, 0.99, 1e-9);
        free(ctx);
    }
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
    const char *files[2] = {"sim3_truncated.scn", "sim3_periodic.scn"};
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
    tu_load_scenario(sc, "sim3_anticipative.scn");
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
    tcase_add_test(tc, sim2ter_centring_term_standard_diverges_earlier_ismpc_bounded);
    tcase_add_test(tc, sim2bis_high_com_standard_diverges_ismpc_bounded);
    tcase_add_test(tc, sim3_truncated_loses_feasibility_periodic_keeps_it);
    tcase_add_test(tc, sim4_periodic_loses_feasibility_anticipative_keeps_it);
    tcase_add_test(tc, fig12_feasibility_region_along_a_walk);
    tcase_add_test(tc, stability_constraints_equal_terminal_constraints);
    tcase_add_test(tc, anticipative_position_form_is_recursively_feasible);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
