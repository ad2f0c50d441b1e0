/**
 * @file simd_timing.h
 * @brief Step-time statistics for simd's status: a fixed ring of the last samples and their
 *        percentiles, computed without allocation.
 */
#ifndef SIMD_TIMING_H
#define SIMD_TIMING_H

/** Samples the ring keeps. */
#define SIMD_TIMING_RING 1024

/** The last SIMD_TIMING_RING step times and a scratch copy for sorting. */
typedef struct {
    double ring[SIMD_TIMING_RING];    /**< us, samples, oldest overwritten first */
    double scratch[SIMD_TIMING_RING]; /**< us, sorted copy (simd_timing_summary) */
    int next;                         /**< slot the next sample goes to */
    int count;                        /**< samples held, <= SIMD_TIMING_RING */
} simd_timing_t;

/** Forget every sample. */
void simd_timing_clear(simd_timing_t *t);

/** Add one sample (us). */
void simd_timing_add(simd_timing_t *t, double us);

/** p50, p99 and max (us) of the samples held; all 0 without samples. Sorts a copy (heapsort). */
void simd_timing_summary(simd_timing_t *t, double *p50, double *p99, double *max);

#endif
