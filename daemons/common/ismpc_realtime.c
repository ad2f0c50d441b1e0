/* Real-time scheduling for the daemons: see ismpc_realtime.h. */
#include "ismpc_realtime.h"

#include <errno.h>
#include <pthread.h>
#include <sched.h>
#include <stdio.h>
#include <string.h>

int ismpc_rt_enter(int priority, char *why, size_t whylen)
{
    struct sched_param sp;
    int rc;

    if (priority == 0)
        return 0;
    if (priority < 1 || priority > 99) {
        if (why)
            snprintf(why, whylen, "priority %d outside 1..99", priority);
        return -1;
    }
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = priority;
    /* the calling thread; threads created later inherit it (PTHREAD_INHERIT_SCHED) */
    rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (rc != 0) {
        if (why)
            snprintf(why, whylen, "%s", strerror(rc));
        return -1;
    }
    return 0;
}
