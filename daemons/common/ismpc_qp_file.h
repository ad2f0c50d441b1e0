/**
 * @file ismpc_qp_file.h
 * @brief Plain-text QP files: dump any ismpc_qp_problem_t and replay it as a fixture (tool side;
 *        uses stdio and malloc, unlike the library).
 *
 * Format (sections in this order; numbers are whitespace separated and may span lines; `#` at
 * the start of a token comments out the rest of the line):
 *
 *     ismpc-qp 1
 *     dims <n> <meq> <min>
 *     H    <n*n numbers, row-major>
 *     f    <n>
 *     Aeq  <meq*n, row-major>
 *     beq  <meq>
 *     A    <min*n, row-major>
 *     lb   <min>
 *     ub   <min>
 *
 * Numbers are read with strtod, so `inf`, `-inf`, `+inf` and `nan` are read (ismpc_qp_check.h
 * then says which of them the solver would reject); they are written with %.17g, so a write-read
 * round trip is exact.
 */
#ifndef ISMPC_QP_FILE_H
#define ISMPC_QP_FILE_H

#include <stddef.h>

#include "ismpc_qp.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A problem read from a file; every array of @c prob points into @c storage. */
typedef struct {
    ismpc_qp_problem_t prob; /**< the problem (arrays owned by @c storage) */
    double *storage;         /**< one malloc'd block; release with ismpc_qp_file_free() */
} ismpc_qp_file_t;

/**
 * Write @p p to @p path in the format above.
 * @param[out] err  message naming the file and what went wrong (may be NULL)
 * @return 0 (ISMPC_OK) on success; ISMPC_ERR_ARG for NULL or inconsistent arguments;
 *         ISMPC_ERR_UNSUPPORTED when the file cannot be written.
 */
int ismpc_qp_file_write(const char *path, const ismpc_qp_problem_t *p, char *err, size_t errlen);

/**
 * Read @p path into @p out (allocates; free with ismpc_qp_file_free(), also after a failure).
 * @param[out] err  "FILE:LINE: section S: what is wrong" on a format error (may be NULL)
 * @return 0 (ISMPC_OK) on success; ISMPC_ERR_PARSE for a format error; ISMPC_ERR_ARG for NULL
 *         arguments; ISMPC_ERR_MEMORY when allocation fails; ISMPC_ERR_UNSUPPORTED when the file
 *         cannot be opened or read.
 */
int ismpc_qp_file_read(const char *path, ismpc_qp_file_t *out, char *err, size_t errlen);

/** Release what ismpc_qp_file_read() allocated and clear @p f (NULL and repeated calls are fine). */
void ismpc_qp_file_free(ismpc_qp_file_t *f);

#ifdef __cplusplus
}
#endif

#endif
