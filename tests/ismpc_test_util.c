#include "ismpc_test_util.h"

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc_file.h"

#ifndef ISMPC_SCENARIO_DIR
#define ISMPC_SCENARIO_DIR "tools/scenarios"
#endif

void tu_load_scenario(ismpc_scenario_t *sc, const char *file)
{
    char path[1024], err[512];
    char *text;
    snprintf(path, sizeof path, "%s/%s", ISMPC_SCENARIO_DIR, file);
    text = ismpc_file_read_text(path, 0, err, sizeof err);
    ck_assert_msg(text != NULL, "%s", err);
    if (ismpc_scenario_parse(sc, text, path, err, sizeof err) != ISMPC_OK) {
        free(text);
        ck_abort_msg("%s", err);
    }
    free(text);
}

/* The word after "expect:" when @p line is a "# expect: END" comment (length in *len), else NULL. */
static const char *expect_word(const char *line, size_t *len)
{
    line += strspn(line, " \t");
    if (*line != '#')
        return NULL;
    line += 1 + strspn(line + 1, " \t");
    if (strncmp(line, "expect", 6) != 0)
        return NULL;
    line += 6 + strspn(line + 6, " \t");
    if (*line != ':')
        return NULL;
    line += 1 + strspn(line + 1, " \t");
    *len = strcspn(line, " \t\r\n#");
    return *len > 0 ? line : NULL;
}

int tu_scenario_expected_end(const char *file)
{
    char path[1024], err[512];
    char *text;
    const char *line, *word = NULL;
    size_t len = 0;
    int k;
    snprintf(path, sizeof path, "%s/%s", ISMPC_SCENARIO_DIR, file);
    text = ismpc_file_read_text(path, 0, err, sizeof err);
    ck_assert_msg(text != NULL, "%s", err);
    for (line = text; line && !word; line = strchr(line, '\n') ? strchr(line, '\n') + 1 : NULL)
        word = expect_word(line, &len);
    if (!word) {
        free(text);
        return ISMPC_RUN_DONE;
    }
    for (k = ISMPC_RUN_RUNNING; k <= ISMPC_RUN_ITERATION_LIMIT; k++) {
        const char *name = ismpc_run_state_str(k);
        if (strlen(name) == len && strncmp(word, name, len) == 0)
            break;
    }
    free(text);
    ck_assert_msg(k <= ISMPC_RUN_ITERATION_LIMIT, "%s: '# expect:' names no run state", path);
    return k;
}

void tu_parse_scenario(ismpc_scenario_t *sc, const char *text)
{
    char err[512];
    ck_assert_msg(ismpc_scenario_parse(sc, text, "inline", err, sizeof err) == ISMPC_OK, "%s", err);
}

void tu_run(const ismpc_scenario_t *sc, tu_run_t *out, tu_tick_hook hook, void *ctx)
{
    ismpc_runner_settings_t rs;
    ismpc_runner_t *r;
    size_t need = ismpc_runner_work_size(sc);
    void *mem = malloc(need);
    char err[256];
    int axis;
    ck_assert(mem != NULL);
    memset(out, 0, sizeof *out);
    memset(&rs, 0, sizeof rs);
    rs.analyse_feasibility = 1;
    ck_assert_msg(ismpc_runner_init(&r, mem, need, sc, &rs, err, sizeof err) == ISMPC_OK, "%s", err);
    while (ismpc_runner_state(r) == ISMPC_RUN_RUNNING) {
        ismpc_runner_record_t rec;
        ismpc_status st = ismpc_runner_step(r, &rec);
        ck_assert_msg(st == ISMPC_OK, "tick %ld: %s", rec.tick, ismpc_status_str(st));
        out->ticks++;
        out->fallbacks += rec.mpc.fallback;
        out->end_t = rec.t;
        for (axis = 0; axis < 2; axis++)
            if (fabs(rec.com_minus_zmp[axis]) > out->max_com_minus_zmp[axis])
                out->max_com_minus_zmp[axis] = fabs(rec.com_minus_zmp[axis]);
        if (rec.mpc.qp.status == ISMPC_QP_SOLVED) {
            const ismpc_mpc_t *m = ismpc_runner_mpc(r);
            const double *x, *y_eq, *y_in;
            ismpc_qp_kkt_t kkt;
            /* the solver's answer satisfies the KKT conditions of the QP it was given */
            ck_assert(ismpc_mpc_last_solution(m, &x, &y_eq, &y_in) == ISMPC_OK);
            ck_assert(ismpc_qp_kkt_residual(ismpc_mpc_last_qp(m), x, y_eq, y_in, &kkt) == ISMPC_OK);
            if (kkt.max > out->max_kkt)
                out->max_kkt = kkt.max;
            if (rec.zmp_violation > out->max_zmp_violation)
                out->max_zmp_violation = rec.zmp_violation;
        }
        if (rec.interval_verdict >= 0) {
            out->feas_checked++;
            if (rec.interval_verdict != (rec.mpc.hard_status == ISMPC_QP_SOLVED))
                out->feas_disagreements++;
        }
        if (hook)
            hook(r, &rec, ctx);
    }
    out->run_state = ismpc_runner_state(r);
    free(mem);
}

double tu_time_scale(void)
{
    return getenv("ISMPC_SANITIZED") ? 20.0 : 1.0;
}

int tu_run_suite(Suite *s)
{
    SRunner *sr = srunner_create(s);
    int failed;
    srunner_set_fork_status(sr, CK_NOFORK);
    srunner_run_all(sr, CK_VERBOSE);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
