#include "ismpc_stats.h"

#include <stdlib.h>
#include <string.h>

int ismpc_samples_push(ismpc_samples_t *s, double x)
{
    if (s->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 1024;
        double *v = realloc(s->v, cap * sizeof *v);
        if (!v)
            return -1;
        s->v = v;
        s->cap = cap;
    }
    s->v[s->n++] = x;
    return 0;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double ismpc_samples_percentile(const ismpc_samples_t *s, double q)
{
    double *tmp, r;
    size_t idx;
    if (s->n == 0)
        return 0.0;
    tmp = malloc(s->n * sizeof *tmp);
    if (!tmp)
        return 0.0;
    memcpy(tmp, s->v, s->n * sizeof *tmp);
    qsort(tmp, s->n, sizeof *tmp, cmp_double);
    idx = (size_t)(q / 100.0 * (double)s->n + 0.5);
    idx = idx == 0 ? 0 : idx - 1;
    if (idx >= s->n)
        idx = s->n - 1;
    r = tmp[idx];
    free(tmp);
    return r;
}

double ismpc_samples_max(const ismpc_samples_t *s)
{
    double m = 0.0;
    size_t i;
    for (i = 0; i < s->n; i++)
        if (i == 0 || s->v[i] > m)
            m = s->v[i];
    return m;
}

void ismpc_samples_free(ismpc_samples_t *s)
{
    free(s->v);
    s->v = NULL;
    s->n = s->cap = 0;
}
