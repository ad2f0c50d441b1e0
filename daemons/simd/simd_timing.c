#include "simd_timing.h"

#include <string.h>

void simd_timing_clear(simd_timing_t *t)
{
    t->next = 0;
    t->count = 0;
}

void simd_timing_add(simd_timing_t *t, double us)
{
    t->ring[t->next] = us;
    t->next = (t->next + 1) % SIMD_TIMING_RING;
    if (t->count < SIMD_TIMING_RING)
        t->count++;
}

static void sift_down(double *a, int root, int n)
{
    for (;;) {
        int child = 2 * root + 1;
        double tmp;
        if (child >= n)
            return;
        if (child + 1 < n && a[child + 1] > a[child])
            child++;
        if (!(a[child] > a[root]))
            return;
        tmp = a[root];
        a[root] = a[child];
        a[child] = tmp;
        root = child;
    }
}

/* glibc's qsort may allocate a merge buffer: a heapsort keeps the status path allocation-free */
static void heapsort_doubles(double *a, int n)
{
    int i;
    for (i = n / 2 - 1; i >= 0; i--)
        sift_down(a, i, n);
    for (i = n - 1; i > 0; i--) {
        double tmp = a[0];
        a[0] = a[i];
        a[i] = tmp;
        sift_down(a, 0, i);
    }
}

/* nearest-rank percentile of a sorted array */
static double rank(const double *sorted, int n, double q)
{
    int i = (int)(q * n + 0.999999) - 1;
    if (i < 0)
        i = 0;
    if (i >= n)
        i = n - 1;
    return sorted[i];
}

void simd_timing_summary(simd_timing_t *t, double *p50, double *p99, double *max)
{
    const int n = t->count;
    if (n == 0) {
        *p50 = *p99 = *max = 0.0;
        return;
    }
    memcpy(t->scratch, t->ring, (size_t)n * sizeof t->ring[0]);
    heapsort_doubles(t->scratch, n);
    *p50 = rank(t->scratch, n, 0.50);
    *p99 = rank(t->scratch, n, 0.99);
    *max = t->scratch[n - 1];
}
