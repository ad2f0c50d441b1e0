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
    tu_load_scenario(&f->sc, "sim3_anticipative.scn");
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

/*
 * The bounds (26) of each tail against the exact interval of the sampled QP built with that tail,
 * along the regular walk: the ZMP held at x_z(t_k + Tc) (truncated (20)) or followed by the
 * centre's motion (anticipative, velocity form) gives width d_z; the centre tail (position form,
 * either residual) gives (27). The periodic tail (22) is refused.
 */
START_TEST(bounds_of_each_tail)
{
    typedef struct {
        int tail, form, residual;
        double width; /* 0: (27) */
    } case_t;
    const case_t cases[4] = {
        {ISMPC_TAIL_TRUNCATED, ISMPC_TAIL_FORM_POSITION, ISMPC_RESIDUAL_TRUNCATED, 0.04},
        {ISMPC_TAIL_ANTICIPATIVE, ISMPC_TAIL_FORM_VELOCITY, ISMPC_RESIDUAL_TRUNCATED, 0.04},
        {ISMPC_TAIL_ANTICIPATIVE, ISMPC_TAIL_FORM_POSITION, ISMPC_RESIDUAL_PERIODIC, 0.0},
        {ISMPC_TAIL_ANTICIPATIVE, ISMPC_TAIL_FORM_POSITION, ISMPC_RESIDUAL_TRUNCATED, 0.0},
    };
    fixture_t *f = setup(0);
    const double eta = ismpc_params_eta(&f->sc.params);
    double worst[4] = {0, 0, 0, 0}, spread = 0.0;
    static double off_lo[4][100][2], off_hi[4][100][2]; /* sampled minus continuous, per tick */
    int n_ticks = 0;
    int q, axis;
    long tick;
    for (q = 0; q < 4; q++) {
        ismpc_params_t p = f->sc.params;
        ismpc_mpc_t *m;
        ismpc_mpc_result_t res;
        char err[256];
        size_t need;
        void *mem;
        const double width = cases[q].width > 0.0 ? cases[q].width : ismpc_feasibility_width(eta, 0.04, p.Tc);
        p.tail = cases[q].tail;
        p.tail_form = cases[q].form;
        p.tail_residual = cases[q].residual;
        need = ismpc_mpc_work_size(&p);
        mem = malloc(need);
        ck_assert_int_eq(ismpc_mpc_init(&m, mem, need, &p, err, sizeof err), ISMPC_OK);
        for (tick = 120, n_ticks = 0; tick < 700; tick += 13, n_ticks++) {
            for (axis = 0; axis < 2; axis++) {
                double lo, hi, lo26, hi26;
                ck_assert_int_eq(ismpc_feasibility_bounds(&p, &f->plan, tick, axis, &lo26, &hi26), ISMPC_OK);
                ck_assert_msg(fabs(hi26 - lo26 - width) < 1e-12, "case %d tick %ld axis %d: width %.15g, "
                              "expected %.15g", q, tick, axis, hi26 - lo26, width);
                /* the sampled QP's interval from a ZMP at its region's centre */
                {
                    ismpc_region_t r;
                    double cx, cy, z;
                    ismpc_mpc_state_t s;
                    ismpc_timeline_region(&f->plan, tick, &r);
                    ismpc_timeline_center(&f->plan, &r, &cx, &cy);
                    memset(&s, 0, sizeof s);
                    s.x[0] = s.x[2] = cx;
                    s.y[0] = s.y[2] = cy;
                    z = axis ? cy : cx;
                    ck_assert_int_eq(ismpc_mpc_solve(m, tick, &s, &f->plan, &res), ISMPC_OK);
                    ck_assert_int_eq(ismpc_feasibility_sampled_interval(m, axis, z, &lo, &hi), ISMPC_OK);
                }
                off_lo[q][n_ticks][axis] = lo - lo26;
                off_hi[q][n_ticks][axis] = hi - hi26;
                if (fabs(lo - lo26) > worst[q])
                    worst[q] = fabs(lo - lo26);
                if (fabs(hi - hi26) > worst[q])
                    worst[q] = fabs(hi - hi26);
            }
        }
        free(mem);
    }
    /* the sampling offset (the box holds at the samples, the ZMP moves from x_z^k over the first
     * interval) is common to every tail: what each tail adds is the sampled QP's to the last digits */
    for (q = 0; q < 3; q++) {
        int k;
        for (k = 0; k < n_ticks; k++)
            for (axis = 0; axis < 2; axis++) {
                const double d1 = fabs(off_lo[q][k][axis] - off_lo[3][k][axis]);
                const double d2 = fabs(off_hi[q][k][axis] - off_hi[3][k][axis]);
                if (d1 > spread)
                    spread = d1;
                if (d2 > spread)
                    spread = d2;
            }
    }
    ck_assert_msg(spread < 1e-12, "the tails' bounds differ from the sampled QP's by up to %g m", spread);
    for (q = 0; q < 4; q++)
        ck_assert_msg(worst[q] < 1e-3 && worst[q] > 1e-5, "case %d: the bounds (26) are %g m off the sampled QP's",
                      q, worst[q]);
    /* (22): refused, and the runner stores no bounds for it */
    {
        ismpc_params_t p = f->sc.params;
        double lo, hi;
        p.tail = ISMPC_TAIL_PERIODIC;
        ck_assert_int_eq(ismpc_feasibility_bounds(&p, &f->plan, 200, 0, &lo, &hi), ISMPC_ERR_UNSUPPORTED);
    }
    /* a rotated region within the preview (standing on rotated feet): refused for every tail */
    {
        ismpc_footplan_t *plan = malloc(sizeof *plan);
        const ismpc_footstep_input_t in[3] = {{0.0, -0.09, 0.0, 0.0}, {0.1, 0.09, 0.3, 0.0}, {0.1, -0.09, 0.0, 1.4}};
        char err[256];
        double lo, hi;
        ck_assert_int_eq(ismpc_footplan_build(plan, in, 3, 0.01, 0.1, 1.0, 0.04, 0.04, err, sizeof err), ISMPC_OK);
        for (q = 0; q < 4; q++) {
            ismpc_params_t p = f->sc.params;
            p.tail = cases[q].tail;
            p.tail_form = cases[q].form;
            p.tail_residual = cases[q].residual;
            ck_assert_int_eq(ismpc_feasibility_bounds(&p, plan, 0, 0, &lo, &hi), ISMPC_ERR_UNSUPPORTED);
            /* once the standing region has left the preview, the bounds are back */
            ck_assert_int_eq(ismpc_feasibility_bounds(&p, plan, 150, 0, &lo, &hi), ISMPC_OK);
        }
        free(plan);
    }
    teardown(f);
}
END_TEST

/* The runner stores (26) where it applies to the run's tail and nothing where it does not. */
START_TEST(runner_stores_the_bounds_of_its_tail)
{
    const char *files[3] = {"sim3_truncated.scn", "sim3_periodic.scn",
                            "sim3_anticipative.scn"};
    const int expect[3] = {1, 0, 1};
    int k;
    for (k = 0; k < 3; k++) {
        ismpc_scenario_t *sc = malloc(sizeof *sc);
        ismpc_runner_settings_t rs;
        ismpc_runner_t *r;
        ismpc_runner_record_t rec;
        char err[256];
        size_t need;
        void *mem;
        long n = 0, with = 0, width_off = 0;
        tu_load_scenario(sc, files[k]);
        sc->duration = 3.0;
        memset(&rs, 0, sizeof rs);
        rs.analyse_feasibility = 1;
        need = ismpc_runner_work_size(sc);
        mem = malloc(need);
        ck_assert_int_eq(ismpc_runner_init(&r, mem, need, sc, &rs, err, sizeof err), ISMPC_OK);
        while (ismpc_runner_state(r) == ISMPC_RUN_RUNNING) {
            ck_assert_int_eq(ismpc_runner_step(r, &rec), ISMPC_OK);
            n++;
            with += rec.has_bounds26;
            if (rec.has_bounds26 && rec.t > 1.5 && fabs(rec.bounds26_hi[0] - rec.bounds26_lo[0] -
                                                        (k == 0 ? 0.04 : ismpc_feasibility_width(
                                                                     ismpc_params_eta(&sc->params), 0.04, 0.8))) > 1e-12)
                width_off++;
        }
        ck_assert_msg(with == (expect[k] ? n : 0), "%s: bounds at %ld of %ld ticks", files[k], with, n);
        ck_assert_int_eq(width_off, 0);
        free(mem);
        free(sc);
    }
}
END_TEST

/* A fresh MPC with @p p solved (iterated) at @p tick from @p s: its prediction for tick + 1. */
static ismpc_mpc_t *mpc_after(const ismpc_params_t *p, void **mem, const fixture_t *f,
                              ismpc_mpc_state_t *next)
{
    ismpc_mpc_t *m;
    ismpc_mpc_result_t res;
    char err[256];
    const size_t need = ismpc_mpc_work_size(p);
    *mem = malloc(need);
    ck_assert_int_eq(ismpc_mpc_init(&m, *mem, need, p, err, sizeof err), ISMPC_OK);
    ck_assert_int_eq(ismpc_mpc_iterate(m, f->tick, &f->state, &f->plan, NULL, next, NULL, &res), ISMPC_OK);
    ck_assert_int_eq(res.qp.status, ISMPC_QP_SOLVED);
    ck_assert_int_eq(res.pulled_back, 0);
    return m;
}

/* pullback = prediction: a state just outside the exact feasible interval of the next tick is
 * solved from the last solve's prediction instead, flagged, with the DCM it left out; beyond
 * pullback_max, without a prediction for the tick, or with pullback = none it stays infeasible;
 * a feasible state is solved as given. */
START_TEST(pullback_to_the_prediction)
{
    fixture_t *f = setup(249);
    const double eta = ismpc_params_eta(&f->sc.params);
    ismpc_params_t p = f->sc.params;
    ismpc_mpc_state_t pred, pred2, out, next, next_ref;
    ismpc_mpc_result_t res, ref;
    ismpc_mpc_t *m, *probe;
    void *mem, *mem_probe;
    double lo, hi, gap;
    int i;
    p.pullback = ISMPC_PULLBACK_PREDICTION;
    p.pullback_max = 1.0; /* the prediction may be anywhere inside the interval */
    m = mpc_after(&p, &mem, f, &pred);
    /* the interval at tick 250, and the solution from the prediction, on the default (no pullback) */
    probe = mpc_after(&f->sc.params, &mem_probe, f, &pred2);
    ck_assert_int_eq(ismpc_mpc_iterate(probe, 250, &pred, &f->plan, NULL, &next_ref, NULL, &ref), ISMPC_OK);
    ck_assert_int_eq(ref.qp.status, ISMPC_QP_SOLVED);
    ck_assert_int_eq(ismpc_feasibility_sampled_interval(probe, 1, pred.y[2], &lo, &hi), ISMPC_OK);
    out = pred;
    set_dcm(&out, 1, hi + 5e-4, eta);
    gap = hi + 5e-4 - ismpc_lip_dcm(eta, pred.y[0], pred.y[1]);
    ck_assert(gap > 5e-4 && gap < p.pullback_max);
    /* pullback none: infeasible */
    ismpc_mpc_reset(probe);
    ck_assert_int_eq(ismpc_mpc_solve(probe, 250, &out, &f->plan, &res), ISMPC_OK);
    ck_assert_int_eq(res.qp.status, ISMPC_QP_INFEASIBLE);
    ck_assert_int_eq(res.pulled_back, 0);
    /* no prediction: a workspace that has not solved yet */
    {
        void *mem0;
        ismpc_mpc_t *m0;
        char err[256];
        const size_t need = ismpc_mpc_work_size(&p);
        mem0 = malloc(need);
        ck_assert_int_eq(ismpc_mpc_init(&m0, mem0, need, &p, err, sizeof err), ISMPC_OK);
        ck_assert_int_eq(ismpc_mpc_solve(m0, 250, &out, &f->plan, &res), ISMPC_OK);
        ck_assert_int_eq(res.qp.status, ISMPC_QP_INFEASIBLE);
        ck_assert_int_eq(res.pulled_back, 0);
        free(mem0);
    }
    /* tick 250: pulled back, the solution from the prediction, next integrated from it */
    ck_assert_int_eq(ismpc_mpc_iterate(m, 250, &out, &f->plan, NULL, &next, NULL, &res), ISMPC_OK);
    ck_assert_int_eq(res.hard_status, ISMPC_QP_INFEASIBLE);
    ck_assert_int_eq(res.qp.status, ISMPC_QP_SOLVED);
    ck_assert_int_eq(res.pulled_back, 1);
    ck_assert_int_eq(res.fallback, 0);
    ck_assert_double_eq_tol(res.pullback_dcm, gap, 1e-12);
    for (i = 0; i < 3; i++) {
        ck_assert_double_eq_tol(res.state.x[i], pred.x[i], 1e-15);
        ck_assert_double_eq_tol(res.state.y[i], pred.y[i], 1e-15);
        ck_assert_double_eq_tol(next.x[i], next_ref.x[i], 1e-9);
        ck_assert_double_eq_tol(next.y[i], next_ref.y[i], 1e-9);
    }
    ck_assert_double_eq_tol(res.zmp_velocity[1], ref.zmp_velocity[1], 1e-9);
    free(mem);
    /* pullback_max below the gap: infeasible */
    p.pullback_max = 0.5 * gap;
    m = mpc_after(&p, &mem, f, &pred);
    ck_assert_int_eq(ismpc_mpc_solve(m, 250, &out, &f->plan, &res), ISMPC_OK);
    ck_assert_int_eq(res.qp.status, ISMPC_QP_INFEASIBLE);
    ck_assert_int_eq(res.pulled_back, 0);
    /* a feasible state off the prediction: solved from it as given */
    out = pred;
    set_dcm(&out, 1, lo + 0.3 * (hi - lo), eta);
    ck_assert_int_eq(ismpc_mpc_solve(m, 250, &out, &f->plan, &res), ISMPC_OK);
    ck_assert_int_eq(res.qp.status, ISMPC_QP_SOLVED);
    ck_assert_int_eq(res.pulled_back, 0);
    ck_assert_double_eq(res.pullback_dcm, 0.0);
    for (i = 0; i < 3; i++)
        ck_assert_double_eq(res.state.y[i], out.y[i]);
    free(mem);
    free(mem_probe);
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
    tcase_add_test(tc, bounds_of_each_tail);
    tcase_add_test(tc, runner_stores_the_bounds_of_its_tail);
    tcase_add_test(tc, pullback_to_the_prediction);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
