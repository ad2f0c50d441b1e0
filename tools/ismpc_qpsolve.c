/*
 * ismpc-qpsolve: solve one QP file (daemons/common/ismpc_qp_file.h format) cold, with default
 * settings.
 *
 * stdout, one item per line:
 *     status <solved|infeasible|iteration_limit|bad_input>
 *     iterations <k>
 *     objective <v>
 *     x <n numbers>
 *     time_us <t>          (ismpc_qp_solve() only, CLOCK_MONOTONIC)
 * Exit codes: 0 solved, 1 solver did not solve (the lines are still printed), 2 usage error or a
 * bad file: unreadable, malformed (FILE:LINE: section S: ...) or with data the solver would reject
 * (FILE: the matrix or vector, row, column and values at fault; see ismpc_qp_check.h), one
 * line on stderr and nothing on stdout.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc_clock.h"
#include "ismpc_qp.h"
#include "ismpc_qp_check.h"
#include "ismpc_qp_file.h"

enum { EXIT_SOLVED = 0, EXIT_NOT_SOLVED = 1, EXIT_USAGE = 2, EXIT_BAD_FILE = 2 };

static void usage(FILE *out, const char *prog)
{
    fprintf(out,
            "usage: %s [--help] FILE\n"
            "Solve the QP in FILE (format 'ismpc-qp 1', see daemons/common/ismpc_qp_file.h)\n"
            "from a cold start with the default settings and print status, iterations,\n"
            "objective, x and time_us, one per line.\n"
            "Exit status: 0 solved, 1 not solved (infeasible, iteration limit), 2 usage error\n"
            "or a bad file (unreadable, malformed, or data the solver rejects: NaN/inf, lb > ub,\n"
            "H not symmetric or not positive definite), named on stderr.\n",
            prog);
}

int main(int argc, char **argv)
{
    const char *path = NULL;
    char err[512];
    ismpc_qp_file_t file;
    ismpc_qp_settings_t settings = ismpc_qp_settings_default();
    ismpc_qp_info_t info;
    ismpc_qp_t *qp = NULL;
    double t0, t1;
    size_t size;
    void *mem;
    double *x;
    int i, rc;

    for (i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout, argv[0]);
            return EXIT_SOLVED;
        }
        if (strcmp(argv[i], "--") == 0 && i + 1 < argc && path == NULL) {
            path = argv[++i];
        } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
            fprintf(stderr, "%s: unknown option '%s'\n", argv[0], argv[i]);
            usage(stderr, argv[0]);
            return EXIT_USAGE;
        } else if (path == NULL) {
            path = argv[i];
        } else {
            fprintf(stderr, "%s: only one FILE expected\n", argv[0]);
            usage(stderr, argv[0]);
            return EXIT_USAGE;
        }
    }
    if (path == NULL) {
        usage(stderr, argv[0]);
        return EXIT_USAGE;
    }
    if (ismpc_qp_file_read(path, &file, err, sizeof(err)) != ISMPC_OK) {
        fprintf(stderr, "%s: %s\n", argv[0], err);
        return EXIT_BAD_FILE;
    }
    if (ismpc_qp_check_problem(&file.prob, err, sizeof(err)) != ISMPC_OK) {
        fprintf(stderr, "%s: %s: %s\n", argv[0], path, err);
        ismpc_qp_file_free(&file);
        return EXIT_BAD_FILE;
    }

    settings.warm_start = 0;
    size = ismpc_qp_work_size(&file.prob.dims);
    mem = size > 0 ? malloc(size) : NULL;
    x = calloc((size_t)file.prob.dims.n, sizeof(double));
    if (mem == NULL || x == NULL
        || ismpc_qp_init(&qp, mem, size, &file.prob.dims, &settings) != ISMPC_OK) {
        fprintf(stderr, "%s: %s: cannot set up a solver for dims %d %d %d\n", argv[0], path,
                file.prob.dims.n, file.prob.dims.meq, file.prob.dims.min);
        free(mem);
        free(x);
        ismpc_qp_file_free(&file);
        return EXIT_BAD_FILE;
    }

    t0 = ismpc_clock_mono_us();
    rc = ismpc_qp_solve(qp, &file.prob, x, NULL, NULL, &info);
    t1 = ismpc_clock_mono_us();
    if (rc != ISMPC_OK && rc != ISMPC_ERR_NUMERIC) {
        fprintf(stderr, "%s: %s: solver call failed: %s\n", argv[0], path, ismpc_status_str(rc));
        free(mem);
        free(x);
        ismpc_qp_file_free(&file);
        return EXIT_BAD_FILE;
    }

    if (info.status == ISMPC_QP_BAD_INPUT) {
        /* the checks above mirror the solver's (same factorisation, rounding and threshold):
         * only a solver changed without them leads here */
        fprintf(stderr, "%s: %s: the solver rejects the data as bad_input although the checks "
                "passed\n", argv[0], path);
    }
    printf("status %s\n", ismpc_qp_result_str(info.status));
    printf("iterations %d\n", info.iterations);
    printf("objective %.17g\n", info.objective);
    printf("x");
    for (i = 0; i < file.prob.dims.n; ++i) {
        printf(" %.17g", x[i]);
    }
    printf("\n");
    printf("time_us %.0f\n", t1 - t0);

    free(mem);
    free(x);
    ismpc_qp_file_free(&file);
    return info.status == ISMPC_QP_SOLVED ? EXIT_SOLVED : EXIT_NOT_SOLVED;
}
