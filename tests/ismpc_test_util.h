/* Shared helpers of the Check tests: scenario loading and closed-loop runs with invariants. */
#ifndef ISMPC_TEST_UTIL_H
#define ISMPC_TEST_UTIL_H

#include <check.h>

#include "ismpc.h"

/** Parse the shipped scenario tools/scenarios/<file> (ISMPC_SCENARIO_DIR) into @p sc; aborts the
    test on error. */
void tu_load_scenario(ismpc_scenario_t *sc, const char *file);

/** How the shipped scenario @p file is expected to end (ISMPC_RUN_*): its "# expect: END" comment
    line (END a name of ismpc_run_state_str(), tools/README.md), ISMPC_RUN_DONE without one;
    aborts the test on an unreadable file or an unknown END. */
int tu_scenario_expected_end(const char *file);

/** Parse scenario text; aborts the test on error. */
void tu_parse_scenario(ismpc_scenario_t *sc, const char *text);

/** Called after every tick with the runner and the tick's record. */
typedef void (*tu_tick_hook)(const ismpc_runner_t *r, const ismpc_runner_record_t *rec, void *ctx);

/** What a run did. */
typedef struct {
    int run_state;             /* ismpc_run_state_t at the end */
    long ticks;                /* ticks run (including a failing one) */
    double end_t;              /* s, time of the last tick */
    double max_com_minus_zmp[2];
    double max_zmp_violation;  /* of the predicted ZMP over every solved horizon */
    double max_kkt;            /* largest KKT residual of the solved QPs */
    long feas_checked;         /* ticks where the exact interval and the solver were compared */
    long feas_disagreements;
    long fallbacks;            /* ticks solved by the soft fallback */
} tu_run_t;

/** Run @p sc to its end with the feasibility analysis on; calls @p hook (may be NULL). */
void tu_run(const ismpc_scenario_t *sc, tu_run_t *out, tu_tick_hook hook, void *ctx);

/** Run @p s in this process (no fork, so sanitizers see everything); @return the exit status. */
int tu_run_suite(Suite *s);

/** Scale factor for deadlines in instrumented builds (ISMPC_SANITIZED set: 20, else 1). */
double tu_time_scale(void);

#endif
