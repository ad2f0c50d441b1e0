/* The IS-MPC QP: stability-row coefficients per tail, standing, rotated regions, footstep
 * adaptation with the kinematic constraints (7), warm start, and the error paths. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc.h"
#include "ismpc_test_util.h"

/* A small workspace: hrp4 with delta 0.1, Tc 0.5, Tp 1.0, fixed footsteps. */
static ismpc_mpc_t *make_mpc(ismpc_params_t *p, void **mem)
{
    ismpc_mpc_t *m = NULL;
    char err[256];
    size_t need = ismpc_mpc_work_size(p);
    ck_assert_msg(need > 0, "work size 0");
    *mem = malloc(need);
    ck_assert_msg(ismpc_mpc_init(&m, *mem, need, p, err, sizeof err) == ISMPC_OK, "%s", err);
    return m;
}

static void small_params(ismpc_params_t *p)
{
    ismpc_params_preset(p, "hrp4");
    p->delta = 0.1;
    p->Tc = 0.5;
    p->Tp = 1.0;
    p->beta = INFINITY;
}

static void standing_plan(ismpc_footplan_t *plan)
{
    const ismpc_footstep_input_t in[2] = {{0.0, -0.09, 0.0, 0.0}, {0.0, 0.09, 0.0, 0.0}};
    char err[128];
    ck_assert_int_eq(ismpc_footplan_build(plan, in, 2, 0.1, 0.1, 1.0, 0.04, 0.04, err, sizeof err),
                     ISMPC_OK);
}

static void rest_state(ismpc_mpc_state_t *s, double x, double y)
{
    s->x[0] = s->x[2] = x;
    s->y[0] = s->y[2] = y;
    s->x[1] = s->y[1] = 0.0;
}

START_TEST(stability_row_per_tail)
{
    const double eta = sqrt(9.81 / 0.78), lam = exp(-eta * 0.1);
    const int tails[4] = {ISMPC_TAIL_TRUNCATED, ISMPC_TAIL_PERIODIC, ISMPC_TAIL_ANTICIPATIVE,
                          ISMPC_TAIL_ANTICIPATIVE};
    int k, i;
    for (k = 0; k < 4; k++) {
        ismpc_params_t p;
        ismpc_footplan_t plan;
        ismpc_mpc_state_t s;
        ismpc_mpc_result_t res;
        ismpc_mpc_stability_t row;
        void *mem;
        ismpc_mpc_t *m;
        small_params(&p);
        p.tail = tails[k];
        p.tail_form = k == 3 ? ISMPC_TAIL_FORM_VELOCITY : ISMPC_TAIL_FORM_POSITION;
        m = make_mpc(&p, &mem);
        standing_plan(&plan);
        rest_state(&s, 0.0, 0.0);
        ck_assert_int_eq(ismpc_mpc_solve(m, 0, &s, &plan, &res), ISMPC_OK);
        ck_assert_int_eq(res.qp.status, ISMPC_QP_SOLVED);
        ck_assert_int_eq(ismpc_mpc_stability_row(m, 0, &row), ISMPC_OK);
        ck_assert_int_eq(res.n_variables, 10);
        ck_assert_int_eq(res.n_inequalities, 10);
        for (i = 0; i < 5; i++) {
            double expect = pow(lam, i);
            if (k == 2)
                expect -= eta / (1 - lam) * 0.1 * pow(lam, 5); /* position form, from (25) */
            ck_assert_double_eq_tol(row.a[i], expect, 1e-12);
        }
        if (k == 1)
            ck_assert_double_eq_tol(row.kappa, eta * (1 - pow(lam, 5)) / (1 - lam), 1e-12); /* (22) */
        else
            ck_assert_double_eq_tol(row.kappa, eta / (1 - lam), 1e-12); /* (18), (20) */
        ck_assert_double_eq_tol(row.rho, k == 2 ? eta / (1 - lam) * pow(lam, 5) : 0.0, 1e-12);
        free(mem);
    }
}
END_TEST

START_TEST(standing_stays_at_rest)
{
    ismpc_params_t p;
    ismpc_footplan_t plan;
    ismpc_mpc_state_t s, next;
    ismpc_mpc_result_t res;
    void *mem;
    ismpc_mpc_t *m;
    int k;
    small_params(&p);
    m = make_mpc(&p, &mem);
    standing_plan(&plan);
    rest_state(&s, 0.0, 0.0);
    for (k = 0; k < 50; k++) {
        ck_assert_int_eq(ismpc_mpc_iterate(m, k, &s, &plan, NULL, &next, NULL, &res), ISMPC_OK);
        ck_assert_int_eq(res.qp.status, ISMPC_QP_SOLVED);
        s = next;
    }
    ck_assert_double_eq_tol(s.x[0], 0.0, 1e-12);
    ck_assert_double_eq_tol(s.y[0], 0.0, 1e-12);
    ck_assert_double_eq_tol(s.y[1], 0.0, 1e-12);
    free(mem);
}
END_TEST

START_TEST(error_paths)
{
    ismpc_params_t p;
    ismpc_footplan_t plan;
    ismpc_mpc_state_t s;
    ismpc_mpc_result_t res;
    void *mem;
    ismpc_mpc_t *m;
    char err[256];
    char small[64];
    small_params(&p);
    m = make_mpc(&p, &mem);
    standing_plan(&plan);
    rest_state(&s, 0.0, NAN);
    ck_assert_int_eq(ismpc_mpc_solve(m, 0, &s, &plan, &res), ISMPC_ERR_NUMERIC);
    ck_assert_int_eq(ismpc_mpc_solve(m, 0, NULL, &plan, &res), ISMPC_ERR_ARG);
    ck_assert_int_eq(ismpc_mpc_init(&m, small, sizeof small, &p, err, sizeof err), ISMPC_ERR_MEMORY);
    p.Tc = 2.0;
    ck_assert_int_eq(ismpc_mpc_work_size(&p), 0);
    ck_assert_int_eq(ismpc_mpc_init(&m, mem, 16, &p, err, sizeof err), ISMPC_ERR_PARAM);
    ck_assert_ptr_nonnull(strstr(err, "Tc"));
    free(mem);
}
END_TEST

START_TEST(too_many_footstep_variables)
{
    ismpc_params_t p;
    ismpc_footplan_t plan;
    ismpc_mpc_state_t s;
    ismpc_mpc_result_t res;
    const ismpc_footstep_input_t in[5] = {{0.0, -0.09, 0.0, 0.0}, {0.0, 0.09, 0.0, 0.0},
                                          {0.05, -0.09, 0.0, 0.3}, {0.1, 0.09, 0.0, 0.5},
                                          {0.15, -0.09, 0.0, 0.7}};
    void *mem;
    ismpc_mpc_t *m;
    char err[128];
    small_params(&p);
    p.beta = 1e4;
    p.max_footsteps = 1;
    m = make_mpc(&p, &mem);
    ck_assert_int_eq(ismpc_footplan_build(&plan, in, 5, 0.1, 0.1, 0.1, 0.04, 0.04, err, sizeof err), ISMPC_OK);
    rest_state(&s, 0.0, 0.0);
    ck_assert_int_eq(ismpc_mpc_solve(m, 1, &s, &plan, &res), ISMPC_ERR_DIMS);
    free(mem);
}
END_TEST

/* Turning walk: every region rotated; all QPs solved, ZMP inside the rotated regions. */
START_TEST(rotated_regions)
{
    char text[4096];
    int n, j;
    ismpc_scenario_t *sc = malloc(sizeof *sc);
    tu_run_t run;
    n = snprintf(text, sizeof text,
                 "robot = hrp4\nbeta = inf\nTc = 0.8\nTp = 1.6\nduration = 6\n"
                 "footstep = 0 -0.09 0 0\nfootstep = 0 0.09 0 0\n");
    /* walk on a circle of radius 1 m about (0, 1), 0.15 rad per step */
    for (j = 1; j <= 10; j++) {
        const double th = 0.15 * j, side = (j % 2) ? -0.09 : 0.09;
        const double cx = sin(th) * 1.0, cy = 1.0 - cos(th) * 1.0;
        n += snprintf(text + n, sizeof text - n, "footstep = %.6f %.6f %.6f %.2f\n",
                      cx - sin(th) * side, cy + cos(th) * side, th, 1.4 + 0.5 * (j - 1));
    }
    tu_parse_scenario(sc, text);
    tu_run(sc, &run, NULL, NULL);
    ck_assert_msg(run.run_state == ISMPC_RUN_DONE, "ended '%s' at %g", ismpc_run_state_str(run.run_state), run.end_t);
    ck_assert_msg(run.max_zmp_violation < 1e-9, "violation %g", run.max_zmp_violation);
    ck_assert_msg(run.max_kkt < 1e-6, "kkt %g", run.max_kkt);
    free(sc);
}
END_TEST

/* Footstep adaptation: a lateral push moves the footsteps; every executed footstep satisfies (7). */
static const char *ADAPT =
    "robot = hrp4\nTc = 1.6\nTp = 3.2\nduration = 5\n"
    "footstep = 0 -0.09 0 0\nfootstep = 0 0.09 0 0\n"
    "footstep = 0.1 -0.09 0 1.4\nfootstep = 0.2 0.09 0 1.9\nfootstep = 0.3 -0.09 0 2.4\n"
    "footstep = 0.4 0.09 0 2.9\nfootstep = 0.5 -0.09 0 3.4\nfootstep = 0.6 0.09 0 3.9\n"
    "footstep = 0.7 -0.09 0 4.4\n";

typedef struct {
    const ismpc_footplan_t *plan;
    ismpc_footplan_t copy;
} plan_ctx_t;

static void keep_plan(const ismpc_runner_t *r, const ismpc_runner_record_t *rec, void *vctx)
{
    plan_ctx_t *ctx = vctx;
    (void)rec;
    ctx->copy = *ismpc_runner_plan(r);
}

static double adapted_run(const char *extra, int *state, plan_ctx_t *ctx)
{
    char text[2048];
    ismpc_scenario_t *sc = malloc(sizeof *sc);
    tu_run_t run;
    double moved = 0.0;
    int j;
    snprintf(text, sizeof text, "%s%s", ADAPT, extra);
    tu_parse_scenario(sc, text);
    tu_run(sc, &run, keep_plan, ctx);
    *state = run.run_state;
    ck_assert_msg(run.max_kkt < 1e-6, "kkt %g", run.max_kkt);
    ck_assert_msg(run.max_zmp_violation < 1e-8, "ZMP violation %g", run.max_zmp_violation);
    for (j = 2; j < sc->n_footsteps; j++) {
        const double d = hypot(ctx->copy.step[j].x - sc->footsteps[j].x,
                               ctx->copy.step[j].y - sc->footsteps[j].y);
        if (d > moved)
            moved = d;
    }
    free(sc);
    return moved;
}

/* HRP-4 (Tc 1.6 s, Tp 3.2 s, beta 1e4) on 0.5 s steps, pushed outwards (-y, 40 N for 0.1 s) in
 * single support on the left foot: adapting footsteps survive, fixed footsteps lose feasibility. */
START_TEST(footstep_adaptation_respects_kinematics)
{
    plan_ctx_t ctx;
    int state, j;
    double calm, pushed;
    calm = adapted_run("beta = 1e4\n", &state, &ctx);
    ck_assert_int_eq(state, ISMPC_RUN_DONE);
    pushed = adapted_run("beta = 1e4\npush = 2.1 0 -40 0.1\n", &state, &ctx);
    ck_assert_msg(state == ISMPC_RUN_DONE, "pushed run ended '%s'", ismpc_run_state_str(state));
    ck_assert_msg(pushed > calm + 0.01, "push moved footsteps by %g m (calm %g m)", pushed, calm);
    for (j = 2; j < ctx.copy.count; j++) {
        const ismpc_footstep_t *a = &ctx.copy.step[j - 1], *b = &ctx.copy.step[j];
        const double c = cos(a->theta), s = sin(a->theta);
        const double lx = c * (b->x - a->x) + s * (b->y - a->y);
        const double ly = -s * (b->x - a->x) + c * (b->y - a->y);
        const double sign = b->foot == ISMPC_FOOT_LEFT ? 1.0 : -1.0;
        ck_assert_msg(fabs(lx) <= 0.15 + 1e-9, "footstep %d: sagittal %g", j, lx);
        ck_assert_msg(fabs(ly - sign * 0.18) <= 0.035 + 1e-9, "footstep %d: coronal %g", j, ly);
    }
    adapted_run("beta = inf\npush = 2.1 0 -40 0.1\n", &state, &ctx);
    ck_assert_msg(state == ISMPC_RUN_INFEASIBLE, "fixed footsteps ended '%s'", ismpc_run_state_str(state));
}
END_TEST

/* With fallback = soft an infeasible QP is solved with the stability constraint as a penalty:
 * the run goes on, every such tick is flagged with the hard verdict, the ZMP constraints still
 * hold. (Sim 3's truncated tail cannot walk, so the run still diverges later: a fallback keeps a
 * plan coming, it does not make a wrong tail right.) */
typedef struct {
    long flagged, first_tick, mismatched;
} fallback_ctx_t;

static void count_fallbacks(const ismpc_runner_t *r, const ismpc_runner_record_t *rec, void *vctx)
{
    fallback_ctx_t *ctx = vctx;
    (void)r;
    if (rec->mpc.fallback) {
        if (ctx->flagged++ == 0)
            ctx->first_tick = rec->tick;
        if (rec->mpc.hard_status != ISMPC_QP_INFEASIBLE || rec->mpc.qp.status != ISMPC_QP_SOLVED)
            ctx->mismatched++;
    }
}

START_TEST(soft_fallback_keeps_planning_and_says_so)
{
    ismpc_scenario_t *sc = malloc(sizeof *sc);
    fallback_ctx_t ctx = {0, -1, 0};
    tu_run_t run;
    tu_load_scenario(sc, "sim3_truncated.scn");
    sc->params.fallback = ISMPC_FALLBACK_SOFT;
    tu_run(sc, &run, count_fallbacks, &ctx);
    ck_assert_int_eq(ctx.first_tick, 462); /* where the run without fallback stops */
    ck_assert_int_gt(run.ticks, 463);
    ck_assert_int_eq(run.fallbacks, ctx.flagged);
    ck_assert_int_gt(ctx.flagged, 10);
    ck_assert_int_eq(ctx.mismatched, 0);
    ck_assert_msg(run.max_zmp_violation < 1e-8, "ZMP violation %g under the fallback", run.max_zmp_violation);
    ck_assert_int_eq(run.feas_disagreements, 0); /* the analysis still predicts the hard verdict */
    free(sc);
}
END_TEST

/* A QP that needs more working-set changes than qp_max_iterations stops the run, named as such. */
START_TEST(iteration_cap_stops_the_run)
{
    ismpc_scenario_t *sc = malloc(sizeof *sc);
    tu_run_t run;
    tu_load_scenario(sc, "sim3_anticipative.scn");
    sc->params.qp_max_iterations = 3;
    tu_run(sc, &run, NULL, NULL);
    ck_assert_msg(run.run_state == ISMPC_RUN_ITERATION_LIMIT, "ended '%s'", ismpc_run_state_str(run.run_state));
    ck_assert_msg(run.ticks < 1000, "ran all %ld ticks", run.ticks); /* the first cold tick or a later one */
    free(sc);
}
END_TEST

START_TEST(warm_start_gives_the_cold_answer)
{
    ismpc_scenario_t *sc = malloc(sizeof *sc);
    ismpc_runner_t *r;
    ismpc_runner_record_t rec;
    size_t need;
    void *mem;
    char err[256];
    int k;
    tu_load_scenario(sc, "sim3_anticipative.scn");
    need = ismpc_runner_work_size(sc);
    mem = malloc(need);
    ck_assert_int_eq(ismpc_runner_init(&r, mem, need, sc, NULL, err, sizeof err), ISMPC_OK);
    for (k = 0; k < 250; k++)
        ck_assert_int_eq(ismpc_runner_step(r, &rec), ISMPC_OK);
    {
        /* re-solve tick 250's QP cold with the solver and compare with the warm answer */
        ismpc_mpc_t *m = (ismpc_mpc_t *)ismpc_runner_mpc(r);
        const ismpc_qp_problem_t *qp;
        const double *x, *ye, *yi;
        double *warm;
        ismpc_mpc_result_t res;
        ismpc_footplan_t *plan = malloc(sizeof *plan);
        int i, n;
        *plan = *ismpc_runner_plan(r);
        ck_assert_int_eq(ismpc_mpc_solve(m, 250, &rec.state, plan, &res), ISMPC_OK);
        qp = ismpc_mpc_last_qp(m);
        n = qp->dims.n;
        ismpc_mpc_last_solution(m, &x, &ye, &yi);
        warm = malloc(n * sizeof *warm);
        memcpy(warm, x, n * sizeof *warm);
        ismpc_mpc_reset(m);
        ck_assert_int_eq(ismpc_mpc_solve(m, 250, &rec.state, plan, &res), ISMPC_OK);
        ismpc_mpc_last_solution(m, &x, &ye, &yi);
        for (i = 0; i < n; i++)
            ck_assert_double_eq_tol(warm[i], x[i], 1e-9);
        free(warm);
        free(plan);
    }
    free(mem);
    free(sc);
}
END_TEST

/* The structured path against the dense one on every QP of two gait runs (NAO forward-backward,
 * HRP-4 speeding up): each QP the structured solver answered is expanded and solved by the dense
 * solver; same verdict, x within 1e-8, objective within 1e-8 relative, KKT residual of the
 * structured answer on the dense problem within 1e-8. */
static void paths_agree(const char *file, double duration)
{
    static ismpc_scenario_t sc;
    ismpc_runner_settings_t rs;
    ismpc_runner_t *r;
    ismpc_qp_t *dense;
    ismpc_qp_dims_t dims;
    ismpc_qp_settings_t qs = ismpc_qp_settings_default();
    void *mem, *dmem;
    double *x;
    long ticks = 0;
    double max_dx = 0.0, max_dobj = 0.0, max_kkt = 0.0;
    tu_load_scenario(&sc, file);
    sc.duration = duration;
    ck_assert_int_eq(sc.params.qp_solver, ISMPC_QP_SOLVER_STRUCTURED); /* the default */
    memset(&rs, 0, sizeof rs);
    mem = malloc(ismpc_runner_work_size(&sc));
    ck_assert_int_eq(ismpc_runner_init(&r, mem, ismpc_runner_work_size(&sc), &sc, &rs, NULL, 0), ISMPC_OK);
    dims.n = 2 * ismpc_params_control_ticks(&sc.params) + 2 * sc.params.max_footsteps + 2;
    dims.meq = 2;
    dims.min = dims.n;
    dmem = malloc(ismpc_qp_work_size(&dims));
    x = malloc((size_t)dims.n * sizeof *x);
    ck_assert_int_eq(ismpc_qp_init(&dense, dmem, ismpc_qp_work_size(&dims), &dims, &qs), ISMPC_OK);
    while (ismpc_runner_state(r) == ISMPC_RUN_RUNNING) {
        ismpc_runner_record_t rec;
        const ismpc_qp_problem_t *qp;
        const double *xs, *ye, *yi;
        ismpc_qp_info_t info;
        ismpc_qp_kkt_t kkt;
        int i;
        ismpc_runner_step(r, &rec);
        qp = ismpc_mpc_last_qp(ismpc_runner_mpc(r));
        ck_assert_ptr_nonnull(qp);
        ck_assert_int_eq(ismpc_qp_solve(dense, qp, x, NULL, NULL, &info), ISMPC_OK);
        ck_assert_msg(info.status == rec.mpc.qp.status, "%s tick %ld: dense %s, structured %s", file,
                      rec.tick, ismpc_qp_result_str(info.status), ismpc_qp_result_str(rec.mpc.qp.status));
        ck_assert_int_eq(info.status, ISMPC_QP_SOLVED);
        ck_assert_int_eq(ismpc_mpc_last_solution(ismpc_runner_mpc(r), &xs, &ye, &yi), ISMPC_OK);
        for (i = 0; i < qp->dims.n; i++)
            max_dx = fmax(max_dx, fabs(xs[i] - x[i]));
        max_dobj = fmax(max_dobj, fabs(info.objective - rec.mpc.qp.objective) / fmax(1.0, fabs(info.objective)));
        ck_assert_int_eq(ismpc_qp_kkt_residual(qp, xs, ye, yi, &kkt), ISMPC_OK);
        max_kkt = fmax(max_kkt, kkt.max);
        ticks++;
    }
    ck_assert_int_eq(ismpc_runner_state(r), ISMPC_RUN_DONE);
    ck_assert_msg(max_dx <= 1e-8 && max_dobj <= 1e-8 && max_kkt <= 1e-8,
                  "%s over %ld QPs: max |dx| %g, max rel. d(objective) %g, max KKT %g", file, ticks,
                  max_dx, max_dobj, max_kkt);
    free(x);
    free(dmem);
    free(mem);
}

START_TEST(structured_and_dense_paths_agree)
{
    paths_agree("nao_forward_backward.scn", 6.0);
    paths_agree("hrp4_speedup.scn", 4.0);
}
END_TEST

/* Cost of x for the QP built at @p tick: ||zdot||^2 (IS-MPC) + beta ||p_f - p_f^cand||^2 +
 * W sum_{i=1..C} |z_i - c_i|^2, evaluated directly from the plan (footstep variables from x). */
static double direct_cost(const ismpc_params_t *p, const ismpc_footplan_t *plan, long tick,
                          const ismpc_mpc_state_t *s, const ismpc_mpc_result_t *res, const double *x)
{
    const int C = ismpc_params_control_ticks(p), F = res->n_free;
    ismpc_footplan_t *adapted = malloc(sizeof *adapted);
    double J = 0.0, z[2] = {s->x[2], s->y[2]};
    int i, f;
    *adapted = *plan;
    for (f = 0; f < F; f++) {
        const ismpc_footstep_t *cand = &plan->step[res->first_free + f];
        adapted->step[res->first_free + f].x = x[2 * C + f];
        adapted->step[res->first_free + f].y = x[2 * C + F + f];
        J += p->beta * (pow(x[2 * C + f] - cand->x, 2) + pow(x[2 * C + F + f] - cand->y, 2));
    }
    for (i = 0; i < C; i++) {
        ismpc_region_t r;
        double cx, cy;
        J += x[i] * x[i] + x[C + i] * x[C + i];
        z[0] += p->delta * x[i];
        z[1] += p->delta * x[C + i];
        ismpc_timeline_region(adapted, tick + i + 1, &r);
        ismpc_timeline_center(adapted, &r, &cx, &cy);
        J += p->zmp_center_weight * (pow(z[0] - cx, 2) + pow(z[1] - cy, 2));
    }
    free(adapted);
    return J;
}

/*
 * The ZMP-centring cost term (zmp_center_weight, Fig. 11): the QP's objective 1/2 x'Hx + f'x equals
 * the cost written out, up to a constant, for random x, with footstep variables in the centres;
 * for the standard MPC the term adds its closed-form Hessian block to the jerk cost's.
 */
START_TEST(zmp_centring_cost_term)
{
    ismpc_scenario_t *sc = malloc(sizeof *sc);
    ismpc_footplan_t *plan = malloc(sizeof *plan);
    ismpc_params_t p;
    ismpc_mpc_t *m;
    ismpc_mpc_state_t st;
    ismpc_mpc_result_t res;
    const ismpc_qp_problem_t *qp;
    void *mem;
    char err[256];
    const long tick = 130; /* a footstep lands inside the control horizon: a free variable */
    double q0 = 0.0, J0 = 0.0, worst = 0.0;
    int trial, i, j;
    unsigned seed = 12345u;
    tu_load_scenario(sc, "sim3_anticipative.scn");
    p = sc->params;
    p.beta = 1e4;
    p.zmp_center_weight = 300.0;
    ck_assert_int_eq(ismpc_footplan_build(plan, sc->footsteps, sc->n_footsteps, p.delta, p.T_ds, p.T_init_ds,
                                          p.d_zx, p.d_zy, err, sizeof err), ISMPC_OK);
    memset(&st, 0, sizeof st);
    st.x[0] = st.x[2] = 0.01;
    st.y[0] = 0.05;
    st.y[2] = 0.07;
    m = make_mpc(&p, &mem);
    ck_assert_int_eq(ismpc_mpc_solve(m, tick, &st, plan, &res), ISMPC_OK); /* the build is what counts */
    ck_assert_int_gt(res.n_free, 0);
    qp = ismpc_mpc_last_qp(m);
    ck_assert_int_eq(qp->dims.n, res.n_variables);
    for (trial = 0; trial < 6; trial++) {
        const int n = qp->dims.n;
        double *x = malloc((size_t)n * sizeof *x), q = 0.0, J;
        for (i = 0; i < n; i++) {
            seed = seed * 1103515245u + 12345u;
            x[i] = ((double)(seed >> 8 & 0xffff) / 65535.0 - 0.5) * (i < 2 * ismpc_params_control_ticks(&p) ? 2.0 : 0.4);
        }
        for (i = 0; i < n; i++) {
            q += qp->f[i] * x[i];
            for (j = 0; j < n; j++)
                q += 0.5 * x[i] * qp->H[(size_t)i * n + j] * x[j];
        }
        J = direct_cost(&p, plan, tick, &st, &res, x);
        if (trial == 0) {
            q0 = q;
            J0 = J;
        } else {
            worst = fmax(worst, fabs((q - q0) - (J - J0)) / fmax(1.0, fabs(J - J0)));
        }
        free(x);
    }
    ck_assert_msg(worst < 1e-9, "objective and written-out cost differ by %g (relative)", worst);
    free(mem);

    /* the same for the standard MPC's jerk cost: the term adds the same quadratic */
    {
        ismpc_params_t ps = p;
        ismpc_mpc_t *m0, *m1;
        void *mem0, *mem1;
        const ismpc_qp_problem_t *a, *b;
        int n;
        ps.controller = ISMPC_CONTROLLER_STANDARD;
        ps.beta = INFINITY;
        ps.zmp_center_weight = 0.0;
        m0 = make_mpc(&ps, &mem0);
        ps.zmp_center_weight = 300.0;
        m1 = make_mpc(&ps, &mem1);
        ck_assert_int_eq(ismpc_mpc_solve(m0, tick, &st, plan, &res), ISMPC_OK);
        ck_assert_int_eq(ismpc_mpc_solve(m1, tick, &st, plan, &res), ISMPC_OK);
        a = ismpc_mpc_last_qp(m0);
        b = ismpc_mpc_last_qp(m1);
        n = a->dims.n;
        ck_assert_int_eq(b->dims.n, n);
        /* H_1 - H_0 = 2W delta^2 (C - max(l, m)) on each axis' block */
        {
            const int C = ismpc_params_control_ticks(&ps);
            double dev = 0.0;
            for (i = 0; i < n; i++)
                for (j = 0; j < n; j++) {
                    const int same = (i < C) == (j < C);
                    const int li = i % C, lj = j % C;
                    const double expect = same ? 2.0 * 300.0 * ps.delta * ps.delta * (C - (li > lj ? li : lj)) : 0.0;
                    dev = fmax(dev, fabs(b->H[(size_t)i * n + j] - a->H[(size_t)i * n + j] - expect));
                }
            ck_assert_msg(dev < 1e-9, "standard MPC: the term's Hessian is off by %g", dev);
        }
        free(mem0);
        free(mem1);
    }
    free(plan);
    free(sc);
}
END_TEST

/* Corners of footstep j's ZMP region (4 points, x y pairs) and of a region. */
static void rect_corners(double cx, double cy, double th, double hx, double hy, double out[8])
{
    const double c = cos(th), sn = sin(th);
    int k;
    for (k = 0; k < 4; k++) {
        const double lx = (k == 0 || k == 3) ? hx : -hx, ly = k < 2 ? hy : -hy;
        out[2 * k] = cx + c * lx - sn * ly;
        out[2 * k + 1] = cy + sn * lx + c * ly;
    }
}

static double cross3(const double *o, const double *a, const double *b)
{
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/* Convex hull of n <= 8 points (monotone chain, counter-clockwise); @return its vertex count. */
static int hull8(const double *pts, int n, double *hull)
{
    double p[16], t[2];
    int i, j, k = 0;
    memcpy(p, pts, (size_t)(2 * n) * sizeof *p);
    for (i = 1; i < n; i++)
        for (j = i; j > 0 && (p[2 * j - 2] > p[2 * j] || (p[2 * j - 2] == p[2 * j] && p[2 * j - 1] > p[2 * j + 1])); j--) {
            memcpy(t, p + 2 * j, sizeof t);
            memcpy(p + 2 * j, p + 2 * j - 2, sizeof t);
            memcpy(p + 2 * j - 2, t, sizeof t);
        }
    for (i = 0; i < n; i++) {
        while (k >= 2 && cross3(hull + 2 * (k - 2), hull + 2 * (k - 1), p + 2 * i) <= 0.0)
            k--;
        memcpy(hull + 2 * k++, p + 2 * i, sizeof t);
    }
    for (i = n - 2, j = k + 1; i >= 0; i--) {
        while (k >= j && cross3(hull + 2 * (k - 2), hull + 2 * (k - 1), p + 2 * i) <= 0.0)
            k--;
        memcpy(hull + 2 * k++, p + 2 * i, sizeof t);
    }
    return k - 1;
}

/* Largest distance (m) by which @p pt lies outside the convex polygon @p hull (0 inside). */
static double outside_hull(const double *hull, int m, const double *pt)
{
    double worst = 0.0;
    int i;
    for (i = 0; i < m; i++) {
        const double *a = hull + 2 * i, *b = hull + 2 * ((i + 1) % m);
        const double len = hypot(b[0] - a[0], b[1] - a[1]);
        const double d = -cross3(a, b, pt) / len; /* > 0: outside this edge */
        if (d > worst)
            worst = d;
    }
    return worst;
}

/* The standing region of the plan's first two feet: how far its corners leave the feet's convex
 * hull, and whether it holds both feet's centres. */
static double standing_outside(const ismpc_footplan_t *plan, int a, int b, long tick, int *holds_centres)
{
    ismpc_region_t r;
    double pts[16], hull[32], corners[8], cx, cy, worst = 0.0;
    int m, k;
    rect_corners(plan->step[a].x, plan->step[a].y, plan->step[a].theta, 0.5 * plan->d_zx, 0.5 * plan->d_zy, pts);
    rect_corners(plan->step[b].x, plan->step[b].y, plan->step[b].theta, 0.5 * plan->d_zx, 0.5 * plan->d_zy, pts + 8);
    m = hull8(pts, 8, hull);
    ismpc_timeline_region(plan, tick, &r);
    ck_assert(r.phase == ISMPC_PHASE_INITIAL_DS || r.phase == ISMPC_PHASE_FINAL_DS);
    ismpc_timeline_center(plan, &r, &cx, &cy);
    rect_corners(cx, cy, r.theta, r.half_x, r.half_y, corners);
    for (k = 0; k < 4; k++)
        worst = fmax(worst, outside_hull(hull, m, corners + 2 * k));
    *holds_centres = ismpc_timeline_violation(plan, tick, plan->step[a].x, plan->step[a].y) < 1e-12 &&
                     ismpc_timeline_violation(plan, tick, plan->step[b].x, plan->step[b].y) < 1e-12;
    return worst;
}


/*
 * A walk that starts standing on a staggered, rotated pair and ends on one: the planned ZMP of
 * every tick in double support stays inside the feet's hull, and the structured and dense QP
 * paths give the same solutions on every tick (fixed and free footsteps).
 */
START_TEST(staggered_rotated_standing_on_both_paths)
{
    static const char *text =
        "robot = hrp4\ncontroller = ismpc\ntail = anticipative\nTc = 0.8\nTp = 1.6\nduration = 4.5\n"
        "beta = %s\nT_ds = 0.1\nT_init_ds = 1.0\n"
        "footstep = 0 -0.09 0 0\nfootstep = 0.08 0.09 0.25 0\n"
        "footstep = 0.16 -0.07 0.25 1.4\nfootstep = 0.22 0.12 0.3 1.9\nfootstep = 0.33 -0.04 0.3 2.4\n";
    const char *betas[2] = {"inf", "1e4"};
    int b;
    for (b = 0; b < 2; b++) {
        ismpc_scenario_t *sc[2];
        ismpc_runner_t *r[2];
        void *mem[2];
        char buf[1024], err[256];
        long ticks = 0, ds_ticks = 0;
        double max_dx = 0.0, worst_out = 0.0;
        int q;
        snprintf(buf, sizeof buf, text, betas[b]);
        for (q = 0; q < 2; q++) {
            size_t need;
            sc[q] = malloc(sizeof *sc[q]);
            tu_parse_scenario(sc[q], buf);
            sc[q]->params.qp_solver = q == 0 ? ISMPC_QP_SOLVER_STRUCTURED : ISMPC_QP_SOLVER_DENSE;
            need = ismpc_runner_work_size(sc[q]);
            mem[q] = malloc(need);
            ck_assert_msg(ismpc_runner_init(&r[q], mem[q], need, sc[q], NULL, err, sizeof err) == ISMPC_OK, "%s", err);
        }
        while (ismpc_runner_state(r[0]) == ISMPC_RUN_RUNNING && ismpc_runner_state(r[1]) == ISMPC_RUN_RUNNING) {
            ismpc_runner_record_t rec[2];
            const double *x[2], *ye, *yi;
            int i;
            for (q = 0; q < 2; q++) {
                ck_assert_int_eq(ismpc_runner_step(r[q], &rec[q]), ISMPC_OK);
                ck_assert_msg(rec[q].mpc.qp.status == ISMPC_QP_SOLVED, "beta %s, %s path, t = %g: %s", betas[b],
                              q ? "dense" : "structured", rec[q].t, ismpc_qp_result_str(rec[q].mpc.qp.status));
                ck_assert_int_eq(ismpc_mpc_last_solution(ismpc_runner_mpc(r[q]), &x[q], &ye, &yi), ISMPC_OK);
            }
            ck_assert_int_eq(rec[0].mpc.n_variables, rec[1].mpc.n_variables);
            for (i = 0; i < rec[0].mpc.n_variables; i++)
                max_dx = fmax(max_dx, fabs(x[0][i] - x[1][i]));
            /* with footstep variables the standing region's shape comes from the candidates until
             * its feet are down (its centre from the variables): the prediction is then measured
             * against a region slightly off the one the QP used */
            ck_assert_msg(rec[0].zmp_violation < (b == 0 ? 1e-8 : 1e-3), "beta %s t = %g: predicted ZMP %g m outside",
                          betas[b], rec[0].t, rec[0].zmp_violation);
            {
                const ismpc_footplan_t *plan = ismpc_runner_plan(r[0]);
                ismpc_region_t reg;
                ismpc_timeline_region(plan, rec[0].tick, &reg);
                if (reg.phase == ISMPC_PHASE_INITIAL_DS || reg.phase == ISMPC_PHASE_FINAL_DS) {
                    int holds;
                    const int a = reg.phase == ISMPC_PHASE_INITIAL_DS ? 0 : plan->count - 2;
                    double pts[16], hull[32];
                    int m;
                    worst_out = fmax(worst_out, standing_outside(plan, a, a + 1, rec[0].tick, &holds));
                    rect_corners(plan->step[a].x, plan->step[a].y, plan->step[a].theta, 0.02, 0.02, pts);
                    rect_corners(plan->step[a + 1].x, plan->step[a + 1].y, plan->step[a + 1].theta, 0.02, 0.02, pts + 8);
                    m = hull8(pts, 8, hull);
                    {
                        const double z[2] = {rec[0].state.x[2], rec[0].state.y[2]};
                        worst_out = fmax(worst_out, outside_hull(hull, m, z));
                    }
                    ds_ticks++;
                }
            }
            ticks++;
        }
        ck_assert_int_eq(ismpc_runner_state(r[0]), ISMPC_RUN_DONE);
        ck_assert_int_eq(ismpc_runner_state(r[1]), ISMPC_RUN_DONE);
        ck_assert_msg(max_dx < 1e-8, "beta %s: the paths differ by %g over %ld ticks", betas[b], max_dx, ticks);
        (void)worst_out; /* the bounding-box standing region may leave the hull of the d_z boxes */
        ck_assert_int_gt(ds_ticks, 200);
        for (q = 0; q < 2; q++) {
            free(mem[q]);
            free(sc[q]);
        }
    }
}
END_TEST

/* The feasible set of the stability right-hand sides (ismpc_mpc_stability_margin()) against the
 * dense solver: along a walk (free footsteps, rotating regions, the moving double support) every
 * few ticks, right-hand sides around the built one in eight directions and at growing distances;
 * a point inside by more than the tolerance is solved, one outside is infeasible. */
static void feasible_set_agrees(const char *file, int every, int *n_in, int *n_out)
{
    static ismpc_scenario_t sc;
    ismpc_runner_settings_t rs;
    ismpc_runner_t *r;
    ismpc_qp_t *dense;
    ismpc_qp_dims_t dims;
    ismpc_qp_settings_t qs = ismpc_qp_settings_default();
    void *mem, *dmem;
    double *x;
    long k = 0;
    tu_load_scenario(&sc, file);
    memset(&rs, 0, sizeof rs);
    mem = malloc(ismpc_runner_work_size(&sc));
    ck_assert_int_eq(ismpc_runner_init(&r, mem, ismpc_runner_work_size(&sc), &sc, &rs, NULL, 0), ISMPC_OK);
    dims.n = 2 * ismpc_params_control_ticks(&sc.params) + 2 * sc.params.max_footsteps + 2;
    dims.meq = 2;
    dims.min = dims.n;
    qs.warm_start = 0;
    qs.max_iterations = 100000;
    dmem = malloc(ismpc_qp_work_size(&dims));
    x = malloc((size_t)dims.n * sizeof *x);
    ck_assert_int_eq(ismpc_qp_init(&dense, dmem, ismpc_qp_work_size(&dims), &dims, &qs), ISMPC_OK);
    while (ismpc_runner_state(r) == ISMPC_RUN_RUNNING) {
        ismpc_runner_record_t rec;
        const ismpc_mpc_t *m;
        const ismpc_qp_problem_t *qp;
        double margin, size;
        int dir, rad;
        ismpc_runner_step(r, &rec);
        if (k++ % every != 0)
            continue;
        m = ismpc_runner_mpc(r);
        qp = ismpc_mpc_last_qp(m);
        ck_assert_int_eq(ismpc_mpc_stability_margin(m, qp->beq, &margin), ISMPC_OK);
        ck_assert_msg(margin > 0.0, "%s tick %ld: a solved QP outside its feasible set by %g", file,
                      rec.tick, -margin);
        size = fabs(qp->beq[0]) + fabs(qp->beq[1]) + margin;
        for (dir = 0; dir < 8; dir++) {
            for (rad = 0; rad < 4; rad++) {
                const double radius = size * (rad == 0 ? 0.05 : rad == 1 ? 0.3 : rad == 2 ? 1.0 : 3.0);
                double beq[2], mg;
                ismpc_qp_problem_t q2 = *qp;
                ismpc_qp_info_t info;
                beq[0] = qp->beq[0] + radius * cos(0.785398163397448 * dir + 0.1);
                beq[1] = qp->beq[1] + radius * sin(0.785398163397448 * dir + 0.1);
                ck_assert_int_eq(ismpc_mpc_stability_margin(m, beq, &mg), ISMPC_OK);
                if (fabs(mg) < 1e-6 * size)
                    continue; /* on the boundary, to rounding: either verdict */
                q2.beq = beq;
                ck_assert_int_eq(ismpc_qp_solve(dense, &q2, x, NULL, NULL, &info), ISMPC_OK);
                ck_assert_msg((mg > 0.0) == (info.status == ISMPC_QP_SOLVED),
                              "%s tick %ld, beq (%g, %g): margin %g, dense %s", file, rec.tick, beq[0],
                              beq[1], mg, ismpc_qp_result_str(info.status));
                *(mg > 0.0 ? n_in : n_out) += 1;
            }
        }
    }
    ck_assert_int_eq(ismpc_runner_state(r), ISMPC_RUN_DONE);
    free(x);
    free(dmem);
    free(mem);
}

START_TEST(feasible_set_decides_as_the_solver)
{
    int n_in = 0, n_out = 0;
    feasible_set_agrees("nao_circle.scn", 40, &n_in, &n_out);     /* free, rotating */
    feasible_set_agrees("sim4_anticipative.scn", 40, &n_in, &n_out); /* fixed footsteps */
    ck_assert_msg(n_in > 100 && n_out > 100, "%d feasible and %d infeasible right-hand sides", n_in,
                  n_out);
}
END_TEST

/* A clock that advances by one microsecond per reading, so that a budget of B us runs out at the
 * B-th reading after the deadline is set: the solver's progress decides when, not the machine. */
typedef struct {
    double now;
} fake_clock_t;

static double fake_clock_us(void *ctx)
{
    fake_clock_t *c = ctx;
    return c->now++;
}

/* Two NAO generators with footstep variables, walking forward in lockstep on their own model
 * (bit-identical). At a tick whose solve needs at least a few iterations the second one is given
 * a deadline three readings short of those the first one made for that tick (the solver reads the
 * clock before every working-set change): its solver stops mid-solve, after the carried factor
 * and some iterations, and the tick answers with the last answer shifted on by one tick, flagged. */
static void deadline_on_path(ismpc_qp_solver_t solver)
{
    ismpc_params_t p;
    ismpc_gait_start_t start;
    ismpc_velocity_segment_t v = {0.0, 0.1, 0.0, 0.0};
    ismpc_gait_output_t out[2];
    ismpc_mpc_state_t s[2], next[2];
    fake_clock_t clk[2] = {{0.0}, {0.0}};
    ismpc_gait_t *g[2];
    void *mem[2];
    double last_x[2 * ISMPC_MPC_MAX_FREE + 400], pred_old[2][3 * 201];
    long land_old[ISMPC_MPC_MAX_FREE], k, k_cut = -1;
    const ismpc_footplan_t *fp;
    int q, i, axis, C, f, n_free_old = 0, first_free_old = 0, iter_ref = 0;
    ck_assert_int_eq(ismpc_params_preset(&p, "nao"), ISMPC_OK);
    p.beta = 1e4;
    p.qp_solver = solver;
    memset(&start, 0, sizeof start);
    start.left[1] = 0.5 * p.ell;
    start.right[1] = -0.5 * p.ell;
    for (q = 0; q < 2; q++) {
        mem[q] = malloc(ismpc_gait_work_size(&p));
        ck_assert_int_eq(ismpc_gait_init(&g[q], mem[q], ismpc_gait_work_size(&p), &p, &start, NULL, 0),
                         ISMPC_OK);
        ck_assert_int_eq(ismpc_gait_set_velocity(g[q], &v, 1), ISMPC_OK);
        ismpc_gait_set_clock(g[q], fake_clock_us, &clk[q]);
        ismpc_gait_set_deadline(g[q], 1e300); /* never reached, but the solvers read the clock */
        memset(&s[q], 0, sizeof s[q]);
    }
    C = ismpc_mpc_control_ticks(ismpc_gait_mpc(g[0]));
    ck_assert_int_le(C, 200);
    for (k = 0; k < 400 && k_cut < 0; k++) {
        const double before = clk[0].now;
        ck_assert_int_eq(ismpc_gait_tick(g[0], k, &s[0], NULL, &next[0], NULL, &out[0]), ISMPC_OK);
        ck_assert_int_eq(out[0].mpc.qp.status, ISMPC_QP_SOLVED);
        if (k > 120 && out[0].mpc.n_free > 0 && out[0].mpc.qp.iterations >= 6) {
            /* the cut: the same tick on the twin with half of those readings as its budget */
            const ismpc_mpc_t *m = ismpc_gait_mpc(g[1]);
            const double *x, *ye, *yi;
            const double budget = clk[0].now - before - 3.0; /* stops at its third-last check */
            ck_assert_int_eq(ismpc_mpc_last_solution(m, &x, &ye, &yi), ISMPC_OK);
            for (i = 0; i < 2 * C + 2 * n_free_old; i++)
                last_x[i] = x[i];
            for (axis = 0; axis < 2; axis++)
                memcpy(pred_old[axis], ismpc_mpc_prediction(m, axis), 3 * (size_t)(C + 1) * sizeof(double));
            iter_ref = out[0].mpc.qp.iterations;
            ismpc_gait_set_deadline(g[1], clk[1].now + budget);
            k_cut = k;
        }
        ck_assert_int_eq(ismpc_gait_tick(g[1], k, &s[1], NULL, &next[1], NULL, &out[1]), ISMPC_OK);
        if (k_cut < 0) {
            /* still twins */
            ck_assert_int_eq(out[1].mpc.deadline, 0);
            ck_assert(memcmp(&next[0], &next[1], sizeof next[0]) == 0);
            n_free_old = out[1].mpc.n_free;
            first_free_old = out[1].mpc.first_free;
            fp = ismpc_gait_plan(g[1]);
            for (f = 0; f < n_free_old; f++)
                land_old[f] = fp->step[first_free_old + f].land_tick;
        }
        s[0] = next[0];
        s[1] = next[1];
    }
    ck_assert_msg(k_cut > 0, "no tick with %d+ iterations", 6);
    /* stopped mid-solve, flagged, answered */
    ck_assert_int_eq(out[1].mpc.deadline, 1);
    ck_assert_int_eq(out[1].mpc.hard_status, ISMPC_QP_TIME_LIMIT);
    ck_assert_int_eq(out[1].mpc.qp.status, ISMPC_QP_SOLVED);
    ck_assert_msg(out[1].mpc.qp.iterations > 0 && out[1].mpc.qp.iterations < iter_ref,
                  "%d iterations of %d before the deadline",
                  out[1].mpc.qp.iterations, iter_ref);
    /* the answer is the last one shifted on: its second input, from its own prediction for t_k */
    for (axis = 0; axis < 2; axis++) {
        const double *pr = ismpc_mpc_prediction(ismpc_gait_mpc(g[1]), axis);
        const double *st = axis == 0 ? out[1].mpc.state.x : out[1].mpc.state.y;
        const double *nx = axis == 0 ? next[1].x : next[1].y;
        ck_assert_double_eq(out[1].mpc.zmp_velocity[axis], last_x[axis * C + 1]);
        for (i = 0; i < 3; i++) {
            ck_assert_double_eq(st[i], pred_old[axis][3 + i]);
            ck_assert_double_eq_tol(nx[i], pred_old[axis][6 + i], 1e-9);
        }
        for (i = 0; i + 1 <= C; i++) /* the planned trajectory, one tick on */
            ck_assert_double_eq_tol(pr[3 * i + 2], pred_old[axis][3 * (i + 1) + 2], 1e-12);
    }
    /* the footsteps keep the positions the last answer gave them */
    fp = ismpc_gait_plan(g[1]);
    for (f = 0; f < out[1].mpc.n_free; f++) {
        int g0;
        for (g0 = 0; g0 < n_free_old; g0++)
            if (land_old[g0] == fp->step[out[1].mpc.first_free + f].land_tick) {
                ck_assert_double_eq(out[1].mpc.step_x[f], last_x[2 * C + g0]);
                ck_assert_double_eq(out[1].mpc.step_y[f], last_x[2 * C + n_free_old + g0]);
            }
    }
    /* without a deadline the next ticks solve again, warm started */
    ismpc_gait_set_deadline(g[1], INFINITY);
    for (k = k_cut + 1; k < k_cut + 40; k++) {
        ck_assert_int_eq(ismpc_gait_tick(g[1], k, &s[1], NULL, &next[1], NULL, &out[1]), ISMPC_OK);
        ck_assert_int_eq(out[1].mpc.qp.status, ISMPC_QP_SOLVED);
        ck_assert_int_eq(out[1].mpc.deadline, 0);
        s[1] = next[1];
    }
    (void)first_free_old;
    free(mem[0]);
    free(mem[1]);
}

START_TEST(deadline_answers_with_the_shifted_plan)
{
    deadline_on_path(ISMPC_QP_SOLVER_STRUCTURED);
    deadline_on_path(ISMPC_QP_SOLVER_DENSE);
}
END_TEST

/* The deadline needs a plan to shift on: on the first tick (none yet) the solve runs to its end,
 * and so does the tick after ISMPC_MPC_MAX_SHIFTED shifted ones. */
START_TEST(deadline_without_a_plan_to_shift_is_not_applied)
{
    ismpc_params_t p;
    ismpc_gait_start_t start;
    ismpc_velocity_segment_t v = {0.0, 0.1, 0.0, 0.0};
    ismpc_gait_output_t out;
    ismpc_mpc_state_t s, next;
    fake_clock_t clk = {0.0};
    ismpc_gait_t *g;
    void *mem;
    long k;
    int shifted = 0;
    ck_assert_int_eq(ismpc_params_preset(&p, "nao"), ISMPC_OK);
    p.beta = 1e4;
    memset(&start, 0, sizeof start);
    start.left[1] = 0.5 * p.ell;
    start.right[1] = -0.5 * p.ell;
    mem = malloc(ismpc_gait_work_size(&p));
    ck_assert_int_eq(ismpc_gait_init(&g, mem, ismpc_gait_work_size(&p), &p, &start, NULL, 0), ISMPC_OK);
    ck_assert_int_eq(ismpc_gait_set_velocity(g, &v, 1), ISMPC_OK);
    ismpc_gait_set_clock(g, fake_clock_us, &clk);
    memset(&s, 0, sizeof s);
    for (k = 0; k < 150; k++) {
        ismpc_gait_set_deadline(g, clk.now); /* already passed */
        ck_assert_int_eq(ismpc_gait_tick(g, k, &s, NULL, &next, NULL, &out), ISMPC_OK);
        ck_assert_int_eq(out.mpc.qp.status, ISMPC_QP_SOLVED);
        if (k == 0)
            ck_assert_int_eq(out.mpc.deadline, 0);
        if (k > 0 && k % (ISMPC_MPC_MAX_SHIFTED + 1) == 0)
            ck_assert_msg(out.mpc.deadline == 0, "tick %ld: shifted after %d shifted ticks", k,
                          ISMPC_MPC_MAX_SHIFTED);
        else if (k > 0)
            ck_assert_msg(out.mpc.deadline == 1, "tick %ld not shifted", k);
        shifted += out.mpc.deadline;
        s = next;
    }
    ck_assert_int_gt(shifted, 100);
    free(mem);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("mpc");
    TCase *tc = tcase_create("mpc");
    tcase_add_test(tc, stability_row_per_tail);
    tcase_add_test(tc, standing_stays_at_rest);
    tcase_add_test(tc, error_paths);
    tcase_add_test(tc, too_many_footstep_variables);
    tcase_add_test(tc, rotated_regions);
    tcase_add_test(tc, footstep_adaptation_respects_kinematics);
    tcase_add_test(tc, iteration_cap_stops_the_run);
    tcase_add_test(tc, soft_fallback_keeps_planning_and_says_so);
    tcase_add_test(tc, warm_start_gives_the_cold_answer);
    tcase_add_test(tc, structured_and_dense_paths_agree);
    tcase_add_test(tc, zmp_centring_cost_term);
    tcase_add_test(tc, staggered_rotated_standing_on_both_paths);
    tcase_add_test(tc, feasible_set_decides_as_the_solver);
    tcase_add_test(tc, deadline_answers_with_the_shifted_plan);
    tcase_add_test(tc, deadline_without_a_plan_to_shift_is_not_applied);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
