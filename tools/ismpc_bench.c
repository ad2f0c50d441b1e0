/*
 * ismpc-bench: QP and tick times of the IS-MPC along closed-loop LIP runs, on both QP paths.
 *
 * 1. The gait generator from velocity commands (footsteps + QP build + solve + swing per tick,
 *    footstep adaptation beta 1e4, anticipative tail), closed loop on the LIP, for NAO (delta 0.01,
 *    Tc 1.0, C = 100), HRP-4 (delta 0.01, Tc 1.6, C = 160) and HRP-4 at its 200 Hz control rate
 *    (delta 0.005, C = 320): the whole tick and the QP alone, median / p99 / max in us, QP
 *    iterations, for the structured path (ismpc_qps) and the dense reference path (ismpc_qp), and
 *    the ratio dense / structured of the medians, both measured in this run.
 *    Along the structured run every QP is also expanded to dense form and solved by the dense
 *    solver (outside the timed tick): the largest difference in x and in the objective, and the
 *    largest KKT residual of the structured answer on the dense problem, are printed.
 * 2. Explicit footsteps (regular walking, fixed footsteps and beta 1e4) on both paths.
 * 3. How the structured tick grows with the control horizon: HRP-4 at 200 Hz with C = 50 .. 800.
 * 4. The slow ticks: the gait generator pushed (NAO, HRP-4 at 200 Hz) with the pullback and the
 *    soft fallback on, as ismpcd runs it; tick and QP times per kind of tick (feasible, pulled
 *    back, softened, not solved, and with --tick-budget the ticks answered by the deadline guard),
 *    on the structured path and the dense one.
 *
 * Absolute times on shared machines are noisy; compare ratios and iteration counts across runs.
 * Options: `--quick` shortens every run (a smoke test of the tool itself); `--only TEXT` runs only
 * the runs whose name contains TEXT; `--structured` leaves out the timed dense runs (the dense path
 * takes most of the time at C = 320) and `--no-check` the dense check of the structured runs;
 * `--tick-budget F` gives the ticks of section 4 a deadline F x the period after their start, as
 * ismpcd's --tick-budget does. `--dump-qp DIR` writes, along the structured runs of section 4, the
 * QP of every 40th feasible tick and of the first 10 ticks of every other kind (dense, ismpc-qp 1,
 * the softened problem on a softened tick) with DIR/index.csv (file, run, kind, qp_us,
 * iterations), for tools/ismpc_daqp_bench.py to solve them with DAQP.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc.h"
#include "ismpc_clock.h"
#include "ismpc_file.h"
#include "ismpc_qp_file.h"
#include "ismpc_stats.h"

typedef struct {
    ismpc_samples_t qp, tick, iters;
    long ticks;
    int end_state;
    /* agreement with the dense solver (structured runs with checking on) */
    long checked, status_mismatch;
    double max_dx, max_dobj, max_kkt;
} run_stats_t;

static void stats_free(run_stats_t *s)
{
    ismpc_samples_free(&s->qp);
    ismpc_samples_free(&s->tick);
    ismpc_samples_free(&s->iters);
}

/* A dense solver for the checks, sized for the scenario's largest QP. */
typedef struct {
    ismpc_qp_t *qp;
    void *mem;
    double *x, *y_eq, *y_in;
} dense_ref_t;

static int dense_ref_init(dense_ref_t *d, const ismpc_params_t *p)
{
    ismpc_qp_dims_t dims;
    ismpc_qp_settings_t qs = ismpc_qp_settings_default();
    dims.n = 2 * ismpc_params_control_ticks(p) + 2 * p->max_footsteps + 2;
    dims.meq = 2;
    dims.min = dims.n;
    qs.max_iterations = 100000;
    d->mem = malloc(ismpc_qp_work_size(&dims));
    d->x = malloc((size_t)dims.n * sizeof(double));
    d->y_eq = malloc(2 * sizeof(double));
    d->y_in = malloc((size_t)dims.min * sizeof(double));
    if (!d->mem || !d->x || !d->y_eq || !d->y_in ||
        ismpc_qp_init(&d->qp, d->mem, ismpc_qp_work_size(&dims), &dims, &qs) != ISMPC_OK)
        return -1;
    return 0;
}

static void dense_ref_free(dense_ref_t *d)
{
    free(d->mem);
    free(d->x);
    free(d->y_eq);
    free(d->y_in);
}

/* Solve the last QP of @p mpc with the dense solver and compare with the structured answer. */
static void check_with_dense(const ismpc_mpc_t *mpc, const ismpc_qp_info_t *mine, dense_ref_t *d,
                             run_stats_t *s)
{
    const ismpc_qp_problem_t *prob = ismpc_mpc_last_qp(mpc);
    const double *x, *y_eq, *y_in;
    ismpc_qp_info_t info;
    ismpc_qp_kkt_t kkt;
    int i;
    if (!prob || ismpc_mpc_last_solution(mpc, &x, &y_eq, &y_in) != ISMPC_OK)
        return;
    ismpc_qp_solve(d->qp, prob, d->x, d->y_eq, d->y_in, &info);
    s->checked++;
    if (info.status != mine->status) {
        s->status_mismatch++;
        return;
    }
    if (info.status != ISMPC_QP_SOLVED)
        return;
    for (i = 0; i < prob->dims.n; i++)
        if (fabs(x[i] - d->x[i]) > s->max_dx)
            s->max_dx = fabs(x[i] - d->x[i]);
    if (fabs(info.objective - mine->objective) / fmax(1.0, fabs(info.objective)) > s->max_dobj)
        s->max_dobj = fabs(info.objective - mine->objective) / fmax(1.0, fabs(info.objective));
    if (ismpc_qp_kkt_residual(prob, x, y_eq, y_in, &kkt) == ISMPC_OK && kkt.max > s->max_kkt)
        s->max_kkt = kkt.max;
}

/* Run @p sc in closed loop on @p solver; with @p check, compare every QP with the dense solver. */
static int run(const ismpc_scenario_t *sc_in, ismpc_qp_solver_t solver, int check, run_stats_t *s)
{
    static ismpc_scenario_t sc;
    ismpc_runner_settings_t rs;
    ismpc_runner_t *r;
    dense_ref_t dref;
    void *mem;
    size_t need;
    char err[256];
    memset(s, 0, sizeof *s);
    sc = *sc_in;
    sc.params.qp_solver = solver;
    need = ismpc_runner_work_size(&sc);
    mem = malloc(need);
    rs.clock = ismpc_clock_now_us;
    rs.clock_ctx = NULL;
    rs.analyse_feasibility = 0;
    if (!mem || ismpc_runner_init(&r, mem, need, &sc, &rs, err, sizeof err) != ISMPC_OK) {
        fprintf(stderr, "ismpc-bench: %s\n", err);
        free(mem);
        return -1;
    }
    if (check && dense_ref_init(&dref, &sc.params) != 0) {
        fprintf(stderr, "ismpc-bench: no memory for the dense check\n");
        free(mem);
        return -1;
    }
    while (ismpc_runner_state(r) == ISMPC_RUN_RUNNING) {
        ismpc_runner_record_t rec;
        ismpc_runner_step(r, &rec);
        s->ticks++;
        if (check)
            check_with_dense(ismpc_runner_mpc(r), &rec.mpc.qp, &dref, s);
        if (rec.mpc.qp.status != ISMPC_QP_SOLVED)
            break;
        ismpc_samples_push(&s->qp, rec.mpc.qp_us);
        ismpc_samples_push(&s->tick, rec.tick_us);
        ismpc_samples_push(&s->iters, rec.mpc.qp.iterations);
    }
    s->end_state = ismpc_runner_state(r);
    if (check)
        dense_ref_free(&dref);
    free(mem);
    return 0;
}

static struct {
    int quick;
    const char *only;    /* run only the runs whose name contains this (NULL: all) */
    int structured_only; /* no timed dense runs */
    int no_check;        /* no dense check of the structured runs */
    double budget;       /* section 4: a deadline this fraction of the period after each tick's
                            start (0: none) */
    const char *dump_dir; /* section 4: write some QPs of the structured runs there */
} opt;

/* --dump-qp: the index of the written QPs (NULL: not dumping). */
static FILE *dump_index;

/* ---- 4. kinds of ticks ----------------------------------------------------------------------- */

enum { KIND_FEASIBLE, KIND_PULLED, KIND_SOFT, KIND_FAILED, KIND_GUARDED, N_KINDS };
static const char *const kind_name[N_KINDS] = {"feasible", "pulled back", "softened", "not solved",
                                               "guarded"};

typedef struct {
    run_stats_t k[N_KINDS];
    long ticks;
    int end_state;
    double t_end;
} kinds_t;

static int kind_of(const ismpc_runner_record_t *rec)
{
    if (rec->mpc.deadline)
        return KIND_GUARDED;
    if (rec->mpc.qp.status != ISMPC_QP_SOLVED)
        return KIND_FAILED;
    if (rec->mpc.fallback)
        return KIND_SOFT;
    if (rec->mpc.pulled_back)
        return KIND_PULLED;
    return KIND_FEASIBLE;
}

/* Run @p sc (its pushes, pullback and fallback as set) to its end, the ticks sorted by kind; with
 * @p budget > 0 each tick gets the deadline of ismpc_mpc_set_deadline() budget x delta after its
 * start. */
static int run_kinds(const char *name, const ismpc_scenario_t *sc_in, ismpc_qp_solver_t solver,
                     double budget, kinds_t *out)
{
    static ismpc_scenario_t sc;
    ismpc_runner_settings_t rs;
    ismpc_runner_t *r;
    void *mem;
    size_t need;
    char err[256];
    memset(out, 0, sizeof *out);
    sc = *sc_in;
    sc.params.qp_solver = solver;
    need = ismpc_runner_work_size(&sc);
    mem = malloc(need);
    memset(&rs, 0, sizeof rs);
    rs.clock = ismpc_clock_now_us;
    rs.clock_ctx = NULL;
    rs.analyse_feasibility = 0;
    if (!mem || ismpc_runner_init(&r, mem, need, &sc, &rs, err, sizeof err) != ISMPC_OK) {
        fprintf(stderr, "ismpc-bench: %s\n", err);
        free(mem);
        return -1;
    }
    while (ismpc_runner_state(r) == ISMPC_RUN_RUNNING) {
        ismpc_runner_record_t rec;
        run_stats_t *k;
        /* the runner owns the MPC; the deadline is the caller's to set, as ismpcd does */
        if (budget > 0.0)
            ismpc_mpc_set_deadline((ismpc_mpc_t *)ismpc_runner_mpc(r),
                                   ismpc_clock_now_us(NULL) + budget * sc.params.delta * 1e6);
        ismpc_runner_step(r, &rec);
        out->ticks++;
        out->t_end = rec.t;
        k = &out->k[kind_of(&rec)];
        if (dump_index && solver == ISMPC_QP_SOLVER_STRUCTURED && !rec.mpc.deadline
            && (kind_of(&rec) == KIND_FEASIBLE ? k->ticks % 40 == 0 : k->ticks < 10)) {
            char path[4096], file[160], werr[256];
            const ismpc_qp_problem_t *qp = ismpc_mpc_last_qp(ismpc_runner_mpc(r));
            int c;
            snprintf(file, sizeof file, "%s_%06ld.qp", name, rec.tick);
            for (c = 0; file[c]; c++)
                if (file[c] == ' ')
                    file[c] = '_';
            snprintf(path, sizeof path, "%s/%s", opt.dump_dir, file);
            if (qp && ismpc_qp_file_write(path, qp, werr, sizeof werr) == 0)
                fprintf(dump_index, "%s,%s,%s,%.3f,%d\n", file, name, kind_name[kind_of(&rec)],
                        rec.mpc.qp_us, rec.mpc.qp.iterations);
        }
        k->ticks++;
        ismpc_samples_push(&k->qp, rec.mpc.qp_us);
        ismpc_samples_push(&k->tick, rec.tick_us);
        ismpc_samples_push(&k->iters, rec.mpc.qp.iterations);
    }
    out->end_state = ismpc_runner_state(r);
    free(mem);
    return 0;
}

static void print_kinds(const char *name, int C, const char *path, const kinds_t *ks)
{
    int i;
    for (i = 0; i < N_KINDS; i++) {
        const run_stats_t *s = &ks->k[i];
        char label[96];
        if (s->ticks == 0)
            continue;
        snprintf(label, sizeof label, "%s: %s", name, kind_name[i]);
        printf("%-40s %4d %-10s %6ld %8.1f %8.1f %8.1f %9.1f %8.1f %8.1f %5.0f %5.0f\n", label, C, path,
               s->ticks, ismpc_samples_percentile(&s->qp, 50), ismpc_samples_percentile(&s->qp, 99),
               ismpc_samples_max(&s->qp), ismpc_samples_percentile(&s->tick, 50),
               ismpc_samples_percentile(&s->tick, 99), ismpc_samples_max(&s->tick),
               ismpc_samples_percentile(&s->iters, 50), ismpc_samples_max(&s->iters));
    }
    printf("%-40s      %ld ticks, ended %s at t = %.3f s\n", "", ks->ticks, ismpc_run_state_str(ks->end_state),
           ks->t_end);
    fflush(stdout);
}

static void kinds_free(kinds_t *ks)
{
    int i;
    for (i = 0; i < N_KINDS; i++)
        stats_free(&ks->k[i]);
}

static void print_header(void)
{
    printf("%-28s %4s %-10s %6s %8s %8s %8s %9s %8s %8s %5s %5s  %s\n", "run", "C", "path", "ticks",
           "qp p50", "qp p99", "qp max", "tick p50", "tick p99", "tick max", "it50", "itmax", "end");
}

static void print_row(const char *name, int C, const char *path, const run_stats_t *s)
{
    printf("%-28s %4d %-10s %6ld %8.1f %8.1f %8.1f %9.1f %8.1f %8.1f %5.0f %5.0f  %s\n", name, C, path,
           s->ticks, ismpc_samples_percentile(&s->qp, 50), ismpc_samples_percentile(&s->qp, 99),
           ismpc_samples_max(&s->qp), ismpc_samples_percentile(&s->tick, 50),
           ismpc_samples_percentile(&s->tick, 99), ismpc_samples_max(&s->tick),
           ismpc_samples_percentile(&s->iters, 50), ismpc_samples_max(&s->iters),
           ismpc_run_state_str(s->end_state));
    fflush(stdout);
}


static int selected(const char *name)
{
    return opt.only == NULL || strstr(name, opt.only) != NULL;
}

static void print_check(const run_stats_t *st)
{
    printf(" %ld QPs checked against the dense solver: max |dx| %.1e, max rel. d(objective) %.1e, "
           "max KKT residual %.1e, %ld verdicts differ\n", st->checked, st->max_dx, st->max_dobj,
           st->max_kkt, st->status_mismatch);
    fflush(stdout);
}

/* Both paths on one scenario, with the dense check along the structured run. */
static int compare_paths(const char *name, const ismpc_scenario_t *sc)
{
    run_stats_t st, de;
    const int C = ismpc_params_control_ticks(&sc->params);
    if (!selected(name))
        return 0;
    if (opt.structured_only) {
        if (run(sc, ISMPC_QP_SOLVER_STRUCTURED, !opt.no_check, &st) != 0)
            return -1;
        print_row(name, C, "structured", &st);
        if (!opt.no_check)
            print_check(&st);
        stats_free(&st);
        return 0;
    }
    if (run(sc, ISMPC_QP_SOLVER_STRUCTURED, !opt.no_check, &st) != 0
        || run(sc, ISMPC_QP_SOLVER_DENSE, 0, &de) != 0)
        return -1;
    print_row(name, C, "structured", &st);
    print_row(name, C, "dense", &de);
    printf("%-28s      dense/structured: qp p50 %.1fx, tick p50 %.1fx;", "",
           ismpc_samples_percentile(&de.qp, 50) / ismpc_samples_percentile(&st.qp, 50),
           ismpc_samples_percentile(&de.tick, 50) / ismpc_samples_percentile(&st.tick, 50));
    if (!opt.no_check)
        print_check(&st);
    else
        printf("\n");
    fflush(stdout);
    stats_free(&st);
    stats_free(&de);
    return 0;
}

static int load(ismpc_scenario_t *sc, const char *file)
{
    char path[4096], err[512];
    char *text;
    snprintf(path, sizeof path, "%s/tools/scenarios/%s", ISMPC_SOURCE_DIR, file);
    text = ismpc_file_read_text(path, 0, err, sizeof err);
    if (!text || ismpc_scenario_parse(sc, text, path, err, sizeof err) != ISMPC_OK) {
        fprintf(stderr, "ismpc-bench: %s\n", err);
        free(text);
        return -1;
    }
    free(text);
    return 0;
}

/* Regular walking with explicit footsteps: 1 s initial double support, steps of the preset's
 * Ts_bar with its single/double split. */
static void make_walk(ismpc_scenario_t *sc, const char *robot, double delta, double beta, double step,
                      double duration)
{
    ismpc_params_t *p = &sc->params;
    double half, Ts, Tds, t;
    int j;
    memset(sc, 0, sizeof *sc);
    ismpc_params_preset(p, robot);
    p->delta = delta;
    p->beta = beta;
    sc->duration = duration;
    half = 0.5 * p->ell;
    Ts = p->Ts_bar;
    Tds = (1.0 - p->ss_fraction) * Ts;
    t = p->T_init_ds + p->ss_fraction * Ts;
    sc->footsteps[0].y = -half;
    sc->footsteps[1].y = half;
    for (j = 2; j < ISMPC_MAX_FOOTSTEPS && t < duration + p->Tp + 2.0; j++) {
        sc->footsteps[j].x = (j - 1) * step;
        sc->footsteps[j].y = (j % 2 == 0) ? -half : half;
        sc->footsteps[j].t = floor(t / p->delta + 0.5) * p->delta;
        t += Ts;
    }
    sc->n_footsteps = j;
    p->T_ds = floor(Tds / p->delta + 0.5) * p->delta;
}

int main(int argc, char **argv)
{
    static ismpc_scenario_t sc;
    static const int horizons[] = {50, 100, 200, 400, 800};
    double growth_p50[5], growth_max[5];
    int quick, a;
    size_t i;

    for (a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--quick") == 0) {
            opt.quick = 1;
        } else if (strcmp(argv[a], "--structured") == 0) {
            opt.structured_only = 1;
        } else if (strcmp(argv[a], "--no-check") == 0) {
            opt.no_check = 1;
        } else if (strcmp(argv[a], "--only") == 0 && a + 1 < argc) {
            opt.only = argv[++a];
        } else if (strcmp(argv[a], "--dump-qp") == 0 && a + 1 < argc) {
            opt.dump_dir = argv[++a];
        } else if (strcmp(argv[a], "--tick-budget") == 0 && a + 1 < argc) {
            opt.budget = atof(argv[++a]);
        } else {
            fprintf(stderr, "usage: ismpc-bench [--quick] [--structured] [--no-check] [--only TEXT] "
                            "[--tick-budget F] [--dump-qp DIR]\n");
            return 2;
        }
    }
    quick = opt.quick;

    printf("IS-MPC on the LIP, closed loop, anticipative tail (position form). Times in us "
           "(monotonic clock).\n\n1. The gait generator from velocity commands, beta 1e4 "
           "(whole tick = footsteps + QP build + solve + swing):\n");
    print_header();
    if (load(&sc, "nao_forward_backward.scn") != 0)
        return 1;
    sc.duration = quick ? 2.0 : 13.0;
    if (compare_paths("gait nao fwd-bwd", &sc) != 0)
        return 1;
    if (load(&sc, "hrp4_speedup.scn") != 0)
        return 1;
    sc.duration = quick ? 2.0 : 14.0;
    if (compare_paths("gait hrp4 vx 0.1->0.3", &sc) != 0)
        return 1;
    if (load(&sc, "hrp4_speedup.scn") != 0)
        return 1;
    sc.params.delta = 0.005;
    sc.duration = quick ? 1.5 : 6.0;
    if (compare_paths("gait hrp4 200Hz vx 0.1->0.3", &sc) != 0)
        return 1;

    printf("\n2. Explicit footsteps, regular walking:\n");
    print_header();
    {
        static const struct {
            const char *name, *robot;
            double delta, beta, step, duration;
        } walks[] = {
            {"nao fixed footsteps", "nao", 0.01, INFINITY, 0.04, 8.0},
            {"nao beta 1e4", "nao", 0.01, 1e4, 0.04, 8.0},
            {"hrp4 fixed footsteps", "hrp4", 0.01, INFINITY, 0.12, 8.0},
            {"hrp4 beta 1e4", "hrp4", 0.01, 1e4, 0.12, 8.0},
            {"hrp4 200Hz fixed footsteps", "hrp4", 0.005, INFINITY, 0.12, 4.0},
            {"hrp4 200Hz beta 1e4", "hrp4", 0.005, 1e4, 0.12, 4.0},
        };
        for (i = 0; i < sizeof walks / sizeof walks[0]; i++) {
            make_walk(&sc, walks[i].robot, walks[i].delta, walks[i].beta, walks[i].step,
                      quick ? 300 * walks[i].delta : walks[i].duration);
            if (compare_paths(walks[i].name, &sc) != 0)
                return 1;
        }
    }

    printf("\n3. Growth with the control horizon: the gait generator, HRP-4 at 200 Hz, vx 0.1 -> 0.3, "
           "Tp = Tc + 1.6 s, structured path:\n");
    print_header();
    for (i = 0; i < sizeof horizons / sizeof horizons[0]; i++) {
        run_stats_t st;
        char name[64];
        growth_p50[i] = 0.0;
        if (load(&sc, "hrp4_speedup.scn") != 0)
            return 1;
        sc.params.delta = 0.005;
        sc.params.Tc = horizons[i] * 0.005;
        sc.params.Tp = sc.params.Tc + 1.6;
        sc.params.max_footsteps = 32;
        sc.duration = quick ? 1.5 : 6.0;
        snprintf(name, sizeof name, "gait hrp4 200Hz Tc %.2f s", sc.params.Tc);
        if (!selected(name))
            continue;
        if (run(&sc, ISMPC_QP_SOLVER_STRUCTURED, 0, &st) != 0)
            return 1;
        print_row(name, horizons[i], "structured", &st);
        growth_p50[i] = ismpc_samples_percentile(&st.tick, 50);
        growth_max[i] = ismpc_samples_max(&st.tick);
        stats_free(&st);
    }
    {
        /* least-squares slope of log(tick p50) against log(C) over C = 100 .. 800 */
        double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, m = 0.0;
        for (i = 1; i < sizeof horizons / sizeof horizons[0]; i++) {
            if (!(growth_p50[i] > 0.0))
                continue;
            sx += log((double)horizons[i]);
            sy += log(growth_p50[i]);
            sxx += log((double)horizons[i]) * log((double)horizons[i]);
            sxy += log((double)horizons[i]) * log(growth_p50[i]);
            m += 1.0;
        }
        if (m >= 2.0)
            printf("%-28s      median tick ~ C^%.2f (least squares, C = 100 .. 800); worst / median "
                   "tick at C = 800: %.1f\n", "", (m * sxy - sx * sy) / (m * sxx - sx * sx),
                   growth_p50[4] > 0.0 ? growth_max[4] / growth_p50[4] : 0.0);
    }

    if (opt.dump_dir) {
        char path[4096];
        snprintf(path, sizeof path, "%s/index.csv", opt.dump_dir);
        dump_index = fopen(path, "w");
        if (!dump_index) {
            fprintf(stderr, "ismpc-bench: --dump-qp: cannot write %s\n", path);
            return 1;
        }
        fprintf(dump_index, "file,run,kind,qp_us,iterations\n");
    }
    printf("\n4. The slow ticks: the gait generator pushed, pullback and soft fallback on (as in ismpcd)%s:\n",
           opt.budget > 0.0 ? ", with a deadline per tick" : "");
    if (opt.budget > 0.0)
        printf("   deadline %.2f x the period after each tick's start\n", opt.budget);
    printf("%-40s %4s %-10s %6s %8s %8s %8s %9s %8s %8s %5s %5s\n", "run: ticks", "C", "path", "ticks",
           "qp p50", "qp p99", "qp max", "tick p50", "tick p99", "tick max", "it50", "itmax");
    {
        static const struct {
            const char *name, *file;
            double delta, duration, strength;
        } pushed[] = {
            {"pushed nao", "nao_forward.scn", 0.01, 10.0, 1.5},
            {"pushed hrp4 200Hz", "hrp4_speedup.scn", 0.005, 8.0, 1.0},
        };
        int path;
        for (i = 0; i < sizeof pushed / sizeof pushed[0]; i++) {
            ismpc_params_t *p = &sc.params;
            if (!selected(pushed[i].name))
                continue;
            if (load(&sc, pushed[i].file) != 0)
                return 1;
            p->delta = pushed[i].delta;
            p->pullback = ISMPC_PULLBACK_PREDICTION;
            p->fallback = ISMPC_FALLBACK_SOFT;
            sc.duration = quick ? 3.5 : pushed[i].duration;
            /* sideways pushes (N per kg of the robot's mass): one the plan absorbs, one that makes
             * the hard QP infeasible by a little (pulled back), one by more (softened) */
            sc.n_push = 3;
            sc.push[0].t = 2.5;
            sc.push[0].fx = 0.0;
            sc.push[0].fy = 0.6 * pushed[i].strength * p->mass;
            sc.push[1].t = 4.5;
            sc.push[1].fx = 0.0;
            sc.push[1].fy = -1.4 * pushed[i].strength * p->mass;
            sc.push[2].t = 6.5;
            sc.push[2].fx = 0.0;
            sc.push[2].fy = -1.6 * pushed[i].strength * p->mass;
            sc.push[0].duration = sc.push[1].duration = sc.push[2].duration = 0.1;
            for (path = 0; path < 2; path++) {
                kinds_t ks;
                const ismpc_qp_solver_t solver = path == 0 ? ISMPC_QP_SOLVER_STRUCTURED : ISMPC_QP_SOLVER_DENSE;
                if (path == 1 && opt.structured_only)
                    continue;
                if (run_kinds(pushed[i].name, &sc, solver, opt.budget, &ks) != 0)
                    return 1;
                print_kinds(pushed[i].name, ismpc_params_control_ticks(p), path == 0 ? "structured" : "dense",
                            &ks);
                kinds_free(&ks);
            }
        }
    }
    if (dump_index)
        fclose(dump_index);
    return 0;
}
