/*
 * A running simulation's walk: every message on the bus is noted (so that a wrong prefix is
 * named in the error), states and plans of our channels are kept, until the robot time asked
 * for is reached, the bus goes quiet, or the caller's stop flag is set.
 *
 * The handler only decodes and appends; LCM's per-subscription queue (30 messages by default) is
 * raised so that a lockstep simulation, which publishes as fast as the daemons answer, loses
 * nothing while a record array grows.
 */
#include "render/recording.h"
#include "render/recording_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <lcm/lcm.h>

#include "ismpc_channels.h"
#include "ismpc_clock.h"
#include "ismpc_lcm_open.h"

#define QUEUE_CAPACITY 100000  /* messages held for the handler */
#define POLL_MS 50             /* the stop flag and the clocks are looked at this often */
#define PLAN_GRACE 0.5         /* s wall: a state's answer is awaited this long */

typedef struct {
    recording_t *rec;
    const recording_channels_t *ch;
    int oom;
} listener_t;

static void on_message(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    listener_t *l = user;
    if (!l->oom && recording_add_message(l->rec, l->ch, channel, rbuf->data,
                                         (int)rbuf->data_size) != 0)
        l->oom = 1;
}

/* The newest plan answers the newest state (lockstep: it comes just after it). */
static int answered(const recording_t *r)
{
    return r->n_plans > 0 && r->plans[r->n_plans - 1].t >= r->states[r->n_states - 1].t;
}

/* The last state reached @p until (robot time). */
static int reached(const recording_t *r, double until)
{
    return !isnan(until) && r->n_states > 0 &&
           r->states[r->n_states - 1].t >= until - RECORDING_TIME_SLACK;
}

int recording_listen(recording_t *r, const recording_channels_t *ch,
                     const recording_listen_t *how, char *err, size_t errlen)
{
    const char *url = how->lcm_url ? how->lcm_url : "LCM's default URL";
    listener_t l = {r, ch, 0};
    lcm_subscription_t *sub;
    lcm_t *lcm;
    double start, last_state;
    size_t n_before;
    int rc = -1;
    lcm = ismpc_lcm_open(how->lcm_url, err, errlen);
    if (!lcm)
        return -1;
    sub = lcm_subscribe(lcm, ".*", on_message, &l);
    if (!sub || lcm_subscription_set_queue_capacity(sub, QUEUE_CAPACITY) != 0) {
        recording_say(err, errlen, "%s: cannot subscribe", url);
        goto done;
    }
    if (how->subscribed)
        how->subscribed(how->user);
    start = last_state = ismpc_clock_mono_s();
    n_before = r->n_states;
    while (!(how->stop && *how->stop) && !reached(r, how->until)) {
        const int h = lcm_handle_timeout(lcm, POLL_MS);
        const double now = ismpc_clock_mono_s();
        if (h < 0 && !(how->stop && *how->stop)) {  /* a signal interrupts the wait */
            recording_say(err, errlen, "%s: receiving failed", url);
            goto done;
        }
        if (l.oom) {
            recording_say(err, errlen, "%s: out of memory after %zu states", url, r->n_states);
            goto done;
        }
        if (r->n_states != n_before) {
            n_before = r->n_states;
            last_state = now;
        }
        if (r->n_states == 0 && now - start > how->wait) {
            recording_say(err, errlen,
                          "%s: no state on %s" ISMPC_CHANNEL_STATE " within %g s (%ld messages on "
                          "other channels%s%s)", url, ch->prefix, how->wait, r->events,
                          r->n_seen ? ", first: " : "", r->n_seen ? r->seen[0] : "");
            goto done;
        }
        if (r->n_states > 0 && now - last_state > how->idle)
            break;  /* the simulation ended or paused */
    }
    /* the plan for the last state, so that its picture has the footsteps a log would give */
    for (start = ismpc_clock_mono_s(); ch->need_plan && r->n_states > 0 && !answered(r) && !l.oom &&
                           !(how->stop && *how->stop) && ismpc_clock_mono_s() - start < PLAN_GRACE;)
        if (lcm_handle_timeout(lcm, POLL_MS) < 0)
            break;
    if (l.oom) {
        recording_say(err, errlen, "%s: out of memory after %zu states", url, r->n_states);
        goto done;
    }
    rc = 0;
done:
    if (sub)
        lcm_unsubscribe(lcm, sub);
    lcm_destroy(lcm);
    return rc;
}
