/**
 * @file ismpc_realtime.h
 * @brief Real-time scheduling for the daemons' real-time mode.
 *
 * A daemon that must finish each tick within its control period asks for SCHED_FIFO before it
 * starts any thread (liblcm's receive thread included), so that every thread of the process
 * inherits it: a build or a test running beside it then no longer delays a tick. Without the
 * right to (CAP_SYS_NICE, or RLIMIT_RTPRIO) the request fails and the daemon runs on at normal
 * priority, which the caller reports as a warning.
 */
#ifndef ISMPC_REALTIME_H
#define ISMPC_REALTIME_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Switch the calling thread, and the threads it creates from now on, to SCHED_FIFO at
 * @p priority (1..99; 0 does nothing).
 * @param[out] why  on failure, the reason (strerror), for the caller's warning (may be NULL)
 * @return 0 done (or @p priority 0), -1 not permitted or invalid
 */
int ismpc_rt_enter(int priority, char *why, size_t whylen);

#ifdef __cplusplus
}
#endif

#endif
