/**
 * @file ismpc_stats.h
 * @brief Percentiles of recorded samples (tool side: allocates).
 */
#ifndef ISMPC_STATS_H
#define ISMPC_STATS_H

#include <stddef.h>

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

#endif
