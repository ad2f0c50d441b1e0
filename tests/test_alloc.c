/*
 * The per-tick path allocates nothing: malloc/calloc/realloc are counted while the runner steps
 * (MPC build, QP solve, integration, feasibility analysis). In a plain build the allocator is
 * interposed; under AddressSanitizer its malloc hooks do the counting.
 */
#include <check.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc.h"
#include "ismpc_test_util.h"
#include "alloc_counter.h"


START_TEST(the_counter_counts)
{
    void *volatile p;
    alloc_counter_install();
    alloc_count = 0;
    alloc_counting = 1;
    p = malloc(64);
    alloc_counting = 0;
    free(p);
    ck_assert_int_eq(alloc_count, 1);
}
END_TEST

static void run_without_allocating(const char *file, const char *extra_beta)
{
    ismpc_scenario_t *sc = malloc(sizeof *sc);
    ismpc_runner_settings_t rs;
    ismpc_runner_t *r;
    ismpc_runner_record_t rec;
    size_t need;
    void *mem;
    char err[256];
    int k;
    tu_load_scenario(sc, file);
    sc->n_push = 0;
    if (extra_beta) {
        sc->params.beta = atof(extra_beta);
        sc->push[0].t = 2.0;
        sc->push[0].fx = 0.0;
        sc->push[0].fy = -20.0;
        sc->push[0].duration = 0.1;
        sc->n_push = 1;
    }
    need = ismpc_runner_work_size(sc);
    mem = malloc(need);
    memset(&rs, 0, sizeof rs);
    rs.analyse_feasibility = 1;
    ck_assert_int_eq(ismpc_runner_init(&r, mem, need, sc, &rs, err, sizeof err), ISMPC_OK);
    alloc_counter_install();
    alloc_count = 0;
    alloc_counting = 1;
    for (k = 0; k < 300 && ismpc_runner_state(r) == ISMPC_RUN_RUNNING; k++)
        ismpc_runner_step(r, &rec);
    alloc_counting = 0;
    ck_assert_int_eq(k, 300);
    ck_assert_msg(alloc_count == 0, "%s: %ld allocations in 300 ticks", file, alloc_count);
    free(mem);
    free(sc);
}

START_TEST(ticks_allocate_nothing)
{
    run_without_allocating("sim3_anticipative.scn", NULL);
    run_without_allocating("sim1_standard.scn", NULL);
    run_without_allocating("sim3_anticipative.scn", "1e4"); /* footstep variables */
    run_without_allocating("nao_forward.scn", NULL);        /* the gait generator */
}
END_TEST

static double ticking_clock_us(void *ctx)
{
    double *now = ctx;
    return (*now)++;
}

/* The deadline path too: every other tick's budget runs out mid-solve and the tick answers with
 * the shifted plan (ismpc_mpc_set_deadline()). */
START_TEST(deadline_ticks_allocate_nothing)
{
    ismpc_params_t p;
    ismpc_gait_start_t start;
    ismpc_velocity_segment_t v = {0.0, 0.1, 0.0, 0.0};
    ismpc_gait_output_t out;
    ismpc_mpc_state_t s, next;
    ismpc_gait_t *g;
    double now = 0.0;
    void *mem;
    long k;
    int shifted = 0, failed = 0;
    ck_assert_int_eq(ismpc_params_preset(&p, "nao"), ISMPC_OK);
    p.beta = 1e4;
    p.pullback = ISMPC_PULLBACK_PREDICTION;
    p.fallback = ISMPC_FALLBACK_SOFT;
    memset(&start, 0, sizeof start);
    start.left[1] = 0.5 * p.ell;
    start.right[1] = -0.5 * p.ell;
    mem = malloc(ismpc_gait_work_size(&p));
    ck_assert_int_eq(ismpc_gait_init(&g, mem, ismpc_gait_work_size(&p), &p, &start, NULL, 0), ISMPC_OK);
    ck_assert_int_eq(ismpc_gait_set_velocity(g, &v, 1), ISMPC_OK);
    ismpc_gait_set_clock(g, ticking_clock_us, &now);
    memset(&s, 0, sizeof s);
    alloc_counter_install();
    alloc_count = 0;
    alloc_counting = 1;
    for (k = 0; k < 300; k++) {
        ismpc_gait_set_deadline(g, k % 2 ? now + 3.0 : INFINITY);
        /* (no ck_assert in the counted loop: Check allocates) */
        failed += ismpc_gait_tick(g, k, &s, NULL, &next, NULL, &out) != ISMPC_OK
                  || out.mpc.qp.status != ISMPC_QP_SOLVED;
        shifted += out.mpc.deadline;
        s = next;
    }
    alloc_counting = 0;
    ck_assert_msg(alloc_count == 0, "%ld allocations in 300 ticks with deadlines", alloc_count);
    ck_assert_int_eq(failed, 0);
    ck_assert_int_gt(shifted, 50);
    free(mem);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("alloc");
    TCase *tc = tcase_create("alloc");
    tcase_add_test(tc, the_counter_counts);
    tcase_add_test(tc, ticks_allocate_nothing);
    tcase_add_test(tc, deadline_ticks_allocate_nothing);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
