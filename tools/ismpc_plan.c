/*
 * ismpc-plan: the offline runner. Runs a scenario on the LIP in closed loop and writes the
 * trajectory CSV, the footsteps CSV, a summary JSON on stdout, plots and QP dumps.
 *
 * Exit codes: 0 the run reached its duration; 3 it ended early (infeasible QP, QP iteration cap or
 * divergence: a valid outcome for the paper's experiments); 2 usage or input error; 1 internal
 * failure.
 */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ismpc.h"
#include "ismpc_clock.h"
#include "ismpc_file.h"
#include "ismpc_qp_file.h"
#include "ismpc_stats.h"

#ifndef ISMPC_SOURCE_DIR
#define ISMPC_SOURCE_DIR "."
#endif

typedef struct {
    const char *scenario_path;
    const char *csv_path;
    const char *footsteps_path;
    const char *plot_path;
    const char *dump_dir;
    int summary;
} options_t;

static void usage(FILE *out)
{
    fprintf(out,
            "usage: ismpc-plan SCENARIO [--csv FILE] [--footsteps FILE] [--summary] [--plot PNG]\n"
            "                  [--dump-qp DIR]\n"
            "Runs SCENARIO (key = value text, see README) on the linear inverted pendulum.\n"
            "  --csv FILE        per-tick trajectory CSV\n"
            "  --footsteps FILE  executed footsteps CSV (index,foot,x,y,theta,t_land)\n"
            "  --summary         one JSON object on stdout\n"
            "  --plot PNG        top view and x/y against time (needs the project venv)\n"
            "  --dump-qp DIR     write every tick's QP as DIR/qp_<tick>.qp (ismpc-qp 1 format)\n"
            "Exit: 0 duration reached, 3 run ended early (infeasible, iteration cap or diverged),\n"
            "2 bad input, 1 internal error.\n");
}

/* Output file written to PATH.tmp and renamed on success: nothing partial is left behind. */
typedef struct {
    FILE *f;
    char final_path[4096];
    char tmp_path[4200];
} out_file_t;

static int out_open(out_file_t *o, const char *path)
{
    snprintf(o->final_path, sizeof o->final_path, "%s", path);
    snprintf(o->tmp_path, sizeof o->tmp_path, "%s.tmp.%ld", path, (long)getpid());
    o->f = fopen(o->tmp_path, "w");
    if (!o->f) {
        fprintf(stderr, "ismpc-plan: %s: cannot write: %s\n", path, strerror(errno));
        return -1;
    }
    return 0;
}

static int out_close(out_file_t *o, int keep)
{
    int bad = ferror(o->f);
    if (fclose(o->f) != 0)
        bad = 1;
    o->f = NULL;
    if (!keep || bad) {
        remove(o->tmp_path);
        if (bad)
            fprintf(stderr, "ismpc-plan: %s: write failed\n", o->final_path);
        return bad ? -1 : 0;
    }
    if (rename(o->tmp_path, o->final_path) != 0) {
        fprintf(stderr, "ismpc-plan: %s: cannot rename into place: %s\n", o->final_path,
                strerror(errno));
        remove(o->tmp_path);
        return -1;
    }
    return 0;
}

static void write_csv_header(FILE *f)
{
    fprintf(f, "t,com_x,com_y,com_vx,com_vy,zmp_x,zmp_y,dcm_x,dcm_y,support,qp_status,"
               "qp_iterations,qp_us,com_ax,com_ay,zmp_lo_x,zmp_hi_x,zmp_lo_y,zmp_hi_y,"
               "xu_lo_x,xu_hi_x,xu_lo_y,xu_hi_y,tick_us,template_x,template_y,template_theta,"
               "com_z,b26_lo_x,b26_hi_x,b26_lo_y,b26_hi_y\n");
}

/* @p com_z: the LIP's constant CoM height h_c (for ismpc-render's pictures) */
static void write_csv_row(FILE *f, const ismpc_runner_record_t *r, double com_z)
{
    const double nan_v = NAN;
    fprintf(f, "%.4f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%s,%d,%.2f,%.9g,%.9g,"
               "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.2f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
            r->t, r->state.x[0], r->state.y[0], r->state.x[1], r->state.y[1], r->state.x[2],
            r->state.y[2], r->dcm[0], r->dcm[1], r->support,
            r->mpc.fallback ? "fallback" : ismpc_qp_result_str(r->mpc.qp.status),
            r->mpc.qp.iterations, r->mpc.qp_us, r->com_acc[0], r->com_acc[1], r->zmp_lo[0],
            r->zmp_hi[0], r->zmp_lo[1], r->zmp_hi[1], r->has_interval ? r->xu_lo[0] : nan_v,
            r->has_interval ? r->xu_hi[0] : nan_v, r->has_interval ? r->xu_lo[1] : nan_v,
            r->has_interval ? r->xu_hi[1] : nan_v, r->tick_us,
            r->has_template ? r->template_pose[0] : nan_v, r->has_template ? r->template_pose[1] : nan_v,
            r->has_template ? r->template_pose[2] : nan_v, com_z,
            r->has_bounds26 ? r->bounds26_lo[0] : nan_v, r->has_bounds26 ? r->bounds26_hi[0] : nan_v,
            r->has_bounds26 ? r->bounds26_lo[1] : nan_v, r->has_bounds26 ? r->bounds26_hi[1] : nan_v);
}

static int write_footsteps(const char *path, const ismpc_footplan_t *plan, double delta)
{
    out_file_t o;
    int j;
    if (out_open(&o, path) != 0)
        return -1;
    fprintf(o.f, "index,foot,x,y,theta,t_land\n");
    for (j = 0; j < plan->count; j++) {
        const ismpc_footstep_t *s = &plan->step[j];
        fprintf(o.f, "%d,%s,%.9g,%.9g,%.9g,%.4f\n", j, s->foot == ISMPC_FOOT_LEFT ? "L" : "R", s->x,
                s->y, s->theta, (double)s->land_tick * delta);
    }
    return out_close(&o, 1);
}

static int run_plot(const char *csv, const char *foot, const char *png, const ismpc_params_t *p,
                    const char *title)
{
    const char *py = getenv("ISMPC_PYTHON");
    char venv_py[4096], script[4096], dzx[32], dzy[32];
    pid_t pid;
    int status;
    snprintf(venv_py, sizeof venv_py, "%s/.venv/bin/python", ISMPC_SOURCE_DIR);
    snprintf(script, sizeof script, "%s/tools/ismpc_plot_plan.py", ISMPC_SOURCE_DIR);
    if (!py)
        py = access(venv_py, X_OK) == 0 ? venv_py : "python3";
    snprintf(dzx, sizeof dzx, "%.17g", p->d_zx);
    snprintf(dzy, sizeof dzy, "%.17g", p->d_zy);
    fflush(stdout);
    pid = fork();
    if (pid < 0) {
        fprintf(stderr, "ismpc-plan: cannot start the plotter: %s\n", strerror(errno));
        return -1;
    }
    if (pid == 0) {
        char *argv[] = {(char *)py, script, "--traj", (char *)csv, "--footsteps", (char *)foot,
                        "--out", (char *)png, "--dzx", dzx, "--dzy", dzy, "--title",
                        (char *)title, NULL};
        /* the plotter's stdout must not mix with the summary JSON */
        if (dup2(STDERR_FILENO, STDOUT_FILENO) < 0)
            _exit(127);
        execvp(py, argv);
        fprintf(stderr, "ismpc-plan: cannot run %s: %s\n", py, strerror(errno));
        _exit(127);
    }
    if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fprintf(stderr, "ismpc-plan: plotting %s failed (python: %s)\n", png, py);
        return -1;
    }
    return 0;
}

static int parse_args(int argc, char **argv, options_t *o)
{
    static const struct option longopts[] = {
        {"csv", required_argument, NULL, 'c'},       {"footsteps", required_argument, NULL, 'f'},
        {"summary", no_argument, NULL, 's'},         {"plot", required_argument, NULL, 'p'},
        {"dump-qp", required_argument, NULL, 'd'},   {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    int c;
    memset(o, 0, sizeof *o);
    while ((c = getopt_long(argc, argv, "h", longopts, NULL)) != -1) {
        switch (c) {
        case 'c': o->csv_path = optarg; break;
        case 'f': o->footsteps_path = optarg; break;
        case 's': o->summary = 1; break;
        case 'p': o->plot_path = optarg; break;
        case 'd': o->dump_dir = optarg; break;
        case 'h': usage(stdout); exit(0);
        default: usage(stderr); return -1;
        }
    }
    if (optind != argc - 1) {
        fprintf(stderr, "ismpc-plan: expected exactly one SCENARIO file\n");
        usage(stderr);
        return -1;
    }
    o->scenario_path = argv[optind];
    return 0;
}

static void print_summary(long ticks, long fallbacks, int run_state, double first_bad_t, double max_cz[2],
                          double max_dz[2], double max_viol, ismpc_samples_t *qp_us,
                          ismpc_samples_t *tick_us, ismpc_samples_t *iters, long checked,
                          long disagreements)
{
    printf("{\"ticks\": %ld, \"all_feasible\": %s, \"first_infeasible_t\": ", ticks,
           first_bad_t >= 0.0 ? "false" : "true");
    if (first_bad_t >= 0.0)
        printf("%.4f", first_bad_t);
    else
        printf("null");
    printf(", \"fallbacks\": %ld, \"end\": \"%s\",\n", fallbacks, ismpc_run_state_str(run_state));
    printf(" \"max_abs_com_minus_zmp\": {\"x\": %.6g, \"y\": %.6g}, "
           "\"max_abs_dcm_minus_zmp\": {\"x\": %.6g, \"y\": %.6g},\n",
           max_cz[0], max_cz[1], max_dz[0], max_dz[1]);
    printf(" \"max_zmp_violation\": %.3g, \"qp_us\": {\"p50\": %.1f, \"p99\": %.1f, \"max\": %.1f},\n",
           max_viol, ismpc_samples_percentile(qp_us, 50), ismpc_samples_percentile(qp_us, 99),
           ismpc_samples_max(qp_us));
    printf(" \"tick_us\": {\"p50\": %.1f, \"p99\": %.1f, \"max\": %.1f}, "
           "\"qp_iterations\": {\"p50\": %.0f, \"max\": %.0f},\n",
           ismpc_samples_percentile(tick_us, 50), ismpc_samples_percentile(tick_us, 99),
           ismpc_samples_max(tick_us), ismpc_samples_percentile(iters, 50), ismpc_samples_max(iters));
    printf(" \"feasibility_check\": {\"ticks_checked\": %ld, \"disagreements\": %ld}}\n", checked,
           disagreements);
}

int main(int argc, char **argv)
{
    options_t opt;
    char err[512];
    char *text;
    static ismpc_scenario_t sc;
    ismpc_runner_settings_t rs;
    ismpc_runner_t *runner;
    void *mem;
    size_t need;
    out_file_t csv;
    char csv_tmp[4096] = "", foot_tmp[4096] = "";
    const char *csv_path, *foot_path;
    ismpc_samples_t qp_us = {0}, tick_us = {0}, iters = {0};
    double max_cz[2] = {0, 0}, max_dz[2] = {0, 0}, max_viol = 0.0, first_bad_t = -1.0;
    long ticks = 0, checked = 0, disagreements = 0, fallbacks = 0;
    int run_state, rc = 0;

    if (parse_args(argc, argv, &opt) != 0)
        return 2;
    text = ismpc_file_read_text(opt.scenario_path, 0, err, sizeof err);
    if (!text) {
        fprintf(stderr, "ismpc-plan: %s\n", err);
        return 2;
    }
    if (ismpc_scenario_parse(&sc, text, opt.scenario_path, err, sizeof err) != ISMPC_OK) {
        fprintf(stderr, "ismpc-plan: %s\n", err);
        free(text);
        return 2;
    }
    free(text);
    if (opt.dump_dir && mkdir(opt.dump_dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "ismpc-plan: --dump-qp %s: cannot create: %s\n", opt.dump_dir,
                strerror(errno));
        return 2;
    }
    need = ismpc_runner_work_size(&sc);
    mem = malloc(need ? need : 1);
    if (!mem) {
        fprintf(stderr, "ismpc-plan: out of memory (%zu bytes)\n", need);
        return 1;
    }
    rs.clock = ismpc_clock_now_us;
    rs.clock_ctx = NULL;
    rs.analyse_feasibility = 1;
    if (ismpc_runner_init(&runner, mem, need, &sc, &rs, err, sizeof err) != ISMPC_OK) {
        fprintf(stderr, "ismpc-plan: %s: %s\n", opt.scenario_path, err);
        free(mem);
        return 2;
    }

    /* the plot needs CSVs: use temporary ones when none were asked for */
    csv_path = opt.csv_path;
    foot_path = opt.footsteps_path;
    if (opt.plot_path && !csv_path) {
        snprintf(csv_tmp, sizeof csv_tmp, "%s.traj.csv", opt.plot_path);
        csv_path = csv_tmp;
    }
    if (opt.plot_path && !foot_path) {
        snprintf(foot_tmp, sizeof foot_tmp, "%s.footsteps.csv", opt.plot_path);
        foot_path = foot_tmp;
    }
    if (csv_path && out_open(&csv, csv_path) != 0) {
        free(mem);
        return 2;
    }
    if (csv_path)
        write_csv_header(csv.f);

    while (ismpc_runner_state(runner) == ISMPC_RUN_RUNNING) {
        ismpc_runner_record_t rec;
        ismpc_status st = ismpc_runner_step(runner, &rec);
        int axis;
        ticks++;
        if (csv_path)
            write_csv_row(csv.f, &rec, sc.params.h_c);
        if (opt.dump_dir && ismpc_mpc_last_qp(ismpc_runner_mpc(runner))) {
            char path[4200];
            snprintf(path, sizeof path, "%s/qp_%06ld.qp", opt.dump_dir, rec.tick);
            if (ismpc_qp_file_write(path, ismpc_mpc_last_qp(ismpc_runner_mpc(runner)), err,
                                    sizeof err) != 0) {
                fprintf(stderr, "ismpc-plan: %s\n", err);
                rc = 2;
                break;
            }
        }
        if (st != ISMPC_OK && st != ISMPC_ERR_NUMERIC) {
            fprintf(stderr, "ismpc-plan: tick %ld: %s\n", rec.tick, ismpc_status_str(st));
            rc = 1;
            break;
        }
        fallbacks += rec.mpc.fallback;
        ismpc_samples_push(&qp_us, rec.mpc.qp_us);
        ismpc_samples_push(&tick_us, rec.tick_us);
        ismpc_samples_push(&iters, rec.mpc.qp.iterations);
        for (axis = 0; axis < 2; axis++) {
            const double cz = fabs(rec.com_minus_zmp[axis]);
            const double dz = fabs(rec.dcm[axis] - (axis ? rec.state.y[2] : rec.state.x[2]));
            if (cz > max_cz[axis])
                max_cz[axis] = cz;
            if (dz > max_dz[axis])
                max_dz[axis] = dz;
        }
        if (rec.zmp_violation > max_viol)
            max_viol = rec.zmp_violation;
        if (rec.interval_verdict >= 0) {
            /* the analysis' verdict against the solver's */
            checked++;
            if (rec.interval_verdict != (rec.mpc.hard_status == ISMPC_QP_SOLVED))
                disagreements++;
        }
        if (rec.mpc.hard_status == ISMPC_QP_INFEASIBLE && first_bad_t < 0.0)
            first_bad_t = rec.t;
    }
    run_state = ismpc_runner_state(runner);
    if (csv_path && out_close(&csv, rc == 0) != 0 && rc == 0)
        rc = 2;
    if (rc == 0 && foot_path &&
        write_footsteps(foot_path, ismpc_runner_plan(runner), sc.params.delta) != 0)
        rc = 2;
    if (rc == 0 && opt.summary)
        print_summary(ticks, fallbacks, run_state, first_bad_t, max_cz, max_dz, max_viol, &qp_us, &tick_us,
                      &iters, checked, disagreements);
    if (rc == 0 && opt.plot_path && run_plot(csv_path, foot_path, opt.plot_path, &sc.params,
                                             opt.scenario_path) != 0)
        rc = 1;
    if (csv_tmp[0])
        remove(csv_tmp);
    if (foot_tmp[0])
        remove(foot_tmp);
    ismpc_samples_free(&qp_us);
    ismpc_samples_free(&tick_us);
    ismpc_samples_free(&iters);
    free(mem);
    if (rc != 0)
        return rc;
    return run_state == ISMPC_RUN_DONE ? 0 : 3;
}
