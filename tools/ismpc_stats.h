/**
 * @file ismpc_stats.h
 * @brief Tool-side helpers: monotonic clock, percentiles of recorded samples, reading a text file.
 */
#ifndef ISMPC_STATS_H
#define ISMPC_STATS_H

#include <stddef.h>

/** Monotonic time in microseconds (CLOCK_MONOTONIC); @p ctx is unused. */
double ismpc_tool_now_us(void *ctx);

/** Growable sample buffer (tool side: allocates). */
typedef struct {
    double *v;
    size_t n, cap;
} ismpc_samples_t;

/** Append @p x. @return 0 on success, -1 when out of memory. */
int ismpc_samples_push(ismpc_samples_t *s, double x);

/** Percentile @p q in [0, 100] (nearest rank on a sorted copy); 0 for no samples. */
double ismpc_samples_percentile(const ismpc_samples_t *s, double q);

/** Largest sample (0 for none). */
double ismpc_samples_max(const ismpc_samples_t *s);

/** Release the buffer. */
void ismpc_samples_free(ismpc_samples_t *s);

/**
 * Read a whole text file into a NUL-terminated buffer (free() it).
 * @return NULL with a message in @p err naming the path and the reason.
 */
char *ismpc_read_text_file(const char *path, char *err, size_t errlen);

#endif
