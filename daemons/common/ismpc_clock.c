#include "ismpc_clock.h"

double ismpc_clock_mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double ismpc_clock_mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e6 + (double)ts.tv_nsec * 1e-3;
}

double ismpc_clock_now_us(void *ctx)
{
    (void)ctx;
    return ismpc_clock_mono_us();
}

int64_t ismpc_clock_wall_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

void ismpc_clock_timespec_add_ns(struct timespec *t, long long ns)
{
    long long sum = (long long)t->tv_nsec + ns % 1000000000LL;
    t->tv_sec += (time_t)(ns / 1000000000LL);
    if (sum >= 1000000000LL) {
        sum -= 1000000000LL;
        t->tv_sec++;
    }
    t->tv_nsec = (long)sum;
}

int ismpc_clock_timespec_after(const struct timespec *a, const struct timespec *b)
{
    return a->tv_sec > b->tv_sec || (a->tv_sec == b->tv_sec && a->tv_nsec > b->tv_nsec);
}
