/*
 * ismpc-bench: solve and tick times along closed-loop LIP runs of regular walking.
 *
 * For NAO (delta 0.01, Tc 1.0, C = 100), HRP-4 (delta 0.01, Tc 1.6, C = 160) and HRP-4 at its
 * 200 Hz control rate (delta 0.005, C = 320), with fixed footsteps (beta = inf) and with footstep
 * variables (beta = 1e4), anticipative tail: the QP alone and the whole MPC iteration (build +
 * solve + integration), median / p99 / max in microseconds, and QP iterations. As a baseline
 * measured in the same run, every 10th QP is solved again from a cold start by a second solver
 * workspace; the ratio cold / warm of the medians is printed.
 *
 * Then the gait generator along the shipped velocity scenarios (NAO forward-backward, HRP-4 at
 * 0.1 then 0.3 m/s at 100 Hz and at 200 Hz, the latter cut to 6 s): the whole tick and the QP.
 *
 * Absolute times on shared machines are noisy; compare ratios and iteration counts across runs.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc.h"
#include "ismpc_stats.h"

typedef struct {
    const char *name;
    const char *robot;
    double delta;
    double beta;
    double step_length; /* m */
    double duration;    /* s */
} config_t;

/* Regular walking: 1 s initial double support, steps of the preset's Ts_bar with a 60/40 split. */
static void make_walk(ismpc_scenario_t *sc, const config_t *c)
{
    const ismpc_params_t *p = &sc->params;
    const double half = 0.5 * p->ell, Ts = p->Ts_bar, Tds = (1.0 - p->ss_fraction) * Ts;
    double t = p->T_init_ds + p->ss_fraction * Ts;
    int j;
    sc->footsteps[0].x = 0.0;
    sc->footsteps[0].y = -half;
    sc->footsteps[1].x = 0.0;
    sc->footsteps[1].y = half;
    sc->footsteps[0].theta = sc->footsteps[1].theta = 0.0;
    sc->footsteps[0].t = sc->footsteps[1].t = 0.0;
    for (j = 2; j < ISMPC_MAX_FOOTSTEPS && t < c->duration + p->Tp + 2.0; j++) {
        sc->footsteps[j].x = (j - 1) * c->step_length;
        sc->footsteps[j].y = (j % 2 == 0) ? -half : half;
        sc->footsteps[j].theta = 0.0;
        sc->footsteps[j].t = floor(t / p->delta + 0.5) * p->delta;
        t += Ts;
    }
    sc->n_footsteps = j;
    sc->params.T_ds = floor(Tds / p->delta + 0.5) * p->delta;
}

/* Run @p sc in closed loop and print one table row: the QP alone and the whole tick. With
 * @p cold_baseline, every 10th QP is solved again from a cold start by a second solver
 * workspace, and the ratio of the medians is printed. */
static int measure(const char *name, ismpc_scenario_t *sc, int cold_baseline)
{
    ismpc_runner_settings_t rs;
    ismpc_runner_t *r;
    ismpc_samples_t qp = {0}, tick = {0}, iters = {0}, warm = {0}, cold = {0};
    ismpc_qp_t *cold_qp = NULL;
    ismpc_qp_dims_t dims;
    ismpc_qp_settings_t qs = ismpc_qp_settings_default();
    void *mem, *cold_mem = NULL;
    double *x = NULL;
    char ratio[32] = "-";
    size_t need;
    char err[256];
    long k = 0;
    const int C = ismpc_params_control_ticks(&sc->params);

    need = ismpc_runner_work_size(sc);
    mem = malloc(need);
    rs.clock = ismpc_tool_now_us;
    rs.clock_ctx = NULL;
    rs.analyse_feasibility = 0;
    if (!mem || ismpc_runner_init(&r, mem, need, sc, &rs, err, sizeof err) != ISMPC_OK) {
        fprintf(stderr, "ismpc-bench: %s: %s\n", name, err);
        free(mem);
        return -1;
    }
    if (cold_baseline) {
        dims.n = 2 * C + 2 * sc->params.max_footsteps;
        dims.meq = 2;
        dims.min = dims.n;
        qs.warm_start = 0;
        qs.max_iterations = sc->params.qp_max_iterations;
        cold_mem = malloc(ismpc_qp_work_size(&dims));
        x = malloc((size_t)dims.n * sizeof *x);
        if (!cold_mem || !x ||
            ismpc_qp_init(&cold_qp, cold_mem, ismpc_qp_work_size(&dims), &dims, &qs) != ISMPC_OK) {
            fprintf(stderr, "ismpc-bench: %s: no memory for the cold baseline\n", name);
            free(x);
            free(cold_mem);
            free(mem);
            return -1;
        }
    }
    while (ismpc_runner_state(r) == ISMPC_RUN_RUNNING) {
        ismpc_runner_record_t rec;
        ismpc_runner_step(r, &rec);
        if (rec.mpc.qp.status != ISMPC_QP_SOLVED)
            break;
        ismpc_samples_push(&qp, rec.mpc.qp_us);
        ismpc_samples_push(&tick, rec.tick_us);
        ismpc_samples_push(&iters, rec.mpc.qp.iterations);
        if (cold_qp && k++ % 10 == 0) {
            ismpc_qp_info_t info;
            const double t0 = ismpc_tool_now_us(NULL);
            ismpc_qp_solve(cold_qp, ismpc_mpc_last_qp(ismpc_runner_mpc(r)), x, NULL, NULL, &info);
            ismpc_samples_push(&cold, ismpc_tool_now_us(NULL) - t0);
            ismpc_samples_push(&warm, rec.mpc.qp_us);
        }
    }
    if (cold_qp)
        snprintf(ratio, sizeof ratio, "%.2f",
                 ismpc_samples_percentile(&cold, 50) / ismpc_samples_percentile(&warm, 50));
    printf("%-30s %4d %6zu %8.0f %8.0f %8.0f %9.0f %8.0f %8.0f %5.0f %5.0f %8s   %s\n", name, C,
           qp.n, ismpc_samples_percentile(&qp, 50), ismpc_samples_percentile(&qp, 99),
           ismpc_samples_max(&qp), ismpc_samples_percentile(&tick, 50),
           ismpc_samples_percentile(&tick, 99), ismpc_samples_max(&tick),
           ismpc_samples_percentile(&iters, 50), ismpc_samples_max(&iters), ratio,
           ismpc_run_state_str(ismpc_runner_state(r)));
    fflush(stdout);
    ismpc_samples_free(&qp);
    ismpc_samples_free(&tick);
    ismpc_samples_free(&iters);
    ismpc_samples_free(&warm);
    ismpc_samples_free(&cold);
    free(x);
    free(cold_mem);
    free(mem);
    return 0;
}

/* Regular walking with explicit footsteps, with the cold-start baseline. */
static int bench(const config_t *c)
{
    static ismpc_scenario_t sc;
    memset(&sc, 0, sizeof sc);
    ismpc_params_preset(&sc.params, c->robot);
    sc.params.delta = c->delta;
    sc.params.beta = c->beta;
    sc.duration = c->duration;
    make_walk(&sc, c);
    return measure(c->name, &sc, 1);
}

/* The gait generator along a shipped velocity scenario: the whole tick (footsteps + QP build +
 * solve + swing) and the QP alone. */
static int bench_scenario(const char *name, const char *file, double delta, double max_duration)
{
    static ismpc_scenario_t sc;
    char path[4096], err[512];
    char *text;
    snprintf(path, sizeof path, "%s/tests/scenarios/%s", ISMPC_SOURCE_DIR, file);
    text = ismpc_read_text_file(path, err, sizeof err);
    if (!text || ismpc_scenario_parse(&sc, text, path, err, sizeof err) != ISMPC_OK) {
        fprintf(stderr, "ismpc-bench: %s\n", err);
        free(text);
        return -1;
    }
    free(text);
    sc.params.delta = delta;
    if (sc.duration > max_duration)
        sc.duration = max_duration;
    return measure(name, &sc, 0);
}

int main(int argc, char **argv)
{
    static const config_t configs[] = {
        {"nao fixed footsteps", "nao", 0.01, INFINITY, 0.04, 8.0},
        {"nao beta 1e4", "nao", 0.01, 1e4, 0.04, 8.0},
        {"hrp4 fixed footsteps", "hrp4", 0.01, INFINITY, 0.12, 8.0},
        {"hrp4 beta 1e4", "hrp4", 0.01, 1e4, 0.12, 8.0},
        {"hrp4 200Hz fixed footsteps", "hrp4", 0.005, INFINITY, 0.12, 4.0},
        {"hrp4 200Hz beta 1e4", "hrp4", 0.005, 1e4, 0.12, 4.0},
    };
    size_t i;
    int quick = argc > 1 && strcmp(argv[1], "--quick") == 0;
    printf("IS-MPC on the LIP, closed loop, regular walking, anticipative tail (position form).\n"
           "Times in us (monotonic clock); 'cold/warm' = median of cold-started re-solves of the "
           "same QPs / median warm-started solve.\n\n");
    printf("%-30s %4s %6s %8s %8s %8s %9s %8s %8s %5s %5s %8s   %s\n", "run", "C", "ticks", "qp p50",
           "qp p99", "qp max", "tick p50", "tick p99", "tick max", "it50", "itmax", "cold/warm",
           "end");
    for (i = 0; i < sizeof configs / sizeof configs[0]; i++) {
        config_t c = configs[i];
        if (quick)
            c.duration = c.delta * 300;
        if (bench(&c) != 0)
            return 1;
    }
    printf("\nThe gait generator from velocity commands (footsteps + QP build + solve + swing per "
           "tick), beta 1e4:\n");
    if (bench_scenario("gait nao forward-backward", "nao_forward_backward.scn", 0.01, quick ? 3.0 : 13.0) != 0 ||
        bench_scenario("gait hrp4 vx 0.1 -> 0.3", "hrp4_speedup.scn", 0.01, quick ? 3.0 : 14.0) != 0 ||
        bench_scenario("gait hrp4 200Hz vx 0.1 -> 0.3", "hrp4_speedup.scn", 0.005, quick ? 1.5 : 6.0) != 0)
        return 1;
    return 0;
}
