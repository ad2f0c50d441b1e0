/**
 * @file ismpc_clock.h
 * @brief The clocks the daemons and tools read: monotonic time for loops, timeouts and timings,
 *        wall time for status stamps, and absolute deadlines for clock_nanosleep().
 */
#ifndef ISMPC_CLOCK_H
#define ISMPC_CLOCK_H

#include <stdint.h>
#include <time.h>

#ifdef __cplusplus
extern "C" {
#endif

/** @return CLOCK_MONOTONIC in seconds. */
double ismpc_clock_mono_s(void);

/** @return CLOCK_MONOTONIC in microseconds. */
double ismpc_clock_mono_us(void);

/** CLOCK_MONOTONIC in microseconds, as an ismpc_clock_us_fn (ismpc_gait_set_clock(), the
 *  runner's clock); @p ctx is unused. */
double ismpc_clock_now_us(void *ctx);

/** @return CLOCK_REALTIME in microseconds since the epoch (status_t.wall_utime, command stamps). */
int64_t ismpc_clock_wall_us(void);

/** Advance @p t by @p ns >= 0 nanoseconds, keeping tv_nsec in [0, 1e9). */
void ismpc_clock_timespec_add_ns(struct timespec *t, long long ns);

/** @return 1 if @p a is later than @p b, else 0. */
int ismpc_clock_timespec_after(const struct timespec *a, const struct timespec *b);

#ifdef __cplusplus
}
#endif

#endif
