/*
 * The walk ismpc-render draws from: records, LCM messages into records, the LCM log, the checks
 * and the lookup by time. recording_csv.c reads ismpc-plan's files, recording_live.c listens to
 * a running simulation.
 */
#include "render/recording.h"
#include "render/recording_internal.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>

#include "ismpc_array.h"
#include "ismpc_channels.h"

void recording_say(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

int recording_add_state(recording_t *r, const ismpc_robot_state_t *s)
{
    rec_state_t *d;
    if (ismpc_array_grow((void **)&r->states, &r->cap_states, r->n_states, sizeof *r->states))
        return -1;
    d = &r->states[r->n_states];
    d->t = 1e-6 * (double)s->utime;
    if (r->n_states > 0 && d->t < r->states[r->n_states - 1].t)
        r->backwards = 1;
    memcpy(d->torso_pos, s->torso_pos, sizeof d->torso_pos);
    memcpy(d->torso_quat, s->torso_quat, sizeof d->torso_quat);
    memcpy(d->com, s->com_pos, sizeof d->com);
    memcpy(d->zmp, s->zmp, sizeof d->zmp);
    d->num_joints = s->num_joints;
    memcpy(d->q, s->q, sizeof d->q);
    r->n_states++;
    return 0;
}

int recording_add_plan(recording_t *r, const ismpc_plan_t *p)
{
    rec_plan_t *d;
    int k;
    if (ismpc_array_grow((void **)&r->plans, &r->cap_plans, r->n_plans, sizeof *r->plans))
        return -1;
    d = &r->plans[r->n_plans++];
    d->t = 1e-6 * (double)p->utime;
    d->n_steps = p->num_steps;
    for (k = 0; k < p->num_steps; k++) {
        d->foot[k] = p->step_foot[k];
        d->x[k] = p->step_x[k];
        d->y[k] = p->step_y[k];
        d->theta[k] = p->step_theta[k];
    }
    return 0;
}

static void note_channel(recording_t *r, const char *channel)
{
    int i;
    for (i = 0; i < r->n_seen; i++)
        if (!strcmp(r->seen[i], channel))
            return;
    if (r->n_seen < RECORDING_MAX_SEEN)
        snprintf(r->seen[r->n_seen++], RECORDING_CHANNEL_LEN, "%s", channel);
}

static int is_channel(const char *channel, const char *prefix, const char *suffix)
{
    const size_t n = strlen(prefix);
    return !strncmp(channel, prefix, n) && !strcmp(channel + n, suffix);
}

int recording_add_message(recording_t *r, const recording_channels_t *ch, const char *channel,
                          const void *data, int len)
{
    r->events++;
    note_channel(r, channel);
    if (is_channel(channel, ch->prefix, ISMPC_CHANNEL_STATE)) {
        ismpc_robot_state_t s;
        if (ismpc_robot_state_t_decode(data, 0, len, &s) != len || s.num_joints < 0 ||
            s.num_joints > KIN_MAX_JOINTS) {
            r->undecodable++;
            return 0;
        }
        return recording_add_state(r, &s);
    }
    if (is_channel(channel, ch->prefix, ISMPC_CHANNEL_PLAN)) {
        ismpc_plan_t p;
        if (ismpc_plan_t_decode(data, 0, len, &p) != len || p.num_steps < 0 ||
            p.num_steps > RECORDING_MAX_STEPS) {
            r->undecodable++;
            return 0;
        }
        return recording_add_plan(r, &p);
    }
    return 0;
}

int recording_read_log(recording_t *r, const recording_channels_t *ch, const char *path,
                       char *err, size_t errlen)
{
    lcm_eventlog_t *log;
    lcm_eventlog_event_t *ev;
    errno = 0;
    log = lcm_eventlog_create(path, "r");
    if (!log) {
        recording_say(err, errlen, "%s: cannot open the log: %s", path,
                      errno ? strerror(errno) : "unknown error");
        return -1;
    }
    while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
        const int oom = recording_add_message(r, ch, ev->channel, ev->data, (int)ev->datalen);
        lcm_eventlog_free_event(ev);
        if (oom) {
            lcm_eventlog_destroy(log);
            recording_say(err, errlen, "%s: out of memory reading the log", path);
            return -1;
        }
    }
    lcm_eventlog_destroy(log);
    return 0;
}

static void missing(const recording_t *r, const recording_channels_t *ch, const char *source,
                    const char *what, const char *suffix, char *err, size_t errlen)
{
    size_t used;
    int i, prefix_seen = 0;
    if (r->events == 0) {
        recording_say(err, errlen, "%s: no events: an empty file, or not an LCM log", source);
        return;
    }
    recording_say(err, errlen, "%s: no %s on channel %s%s (%ld events read, channels:", source,
                  what, ch->prefix, suffix, r->events);
    for (i = 0; i < r->n_seen; i++) {
        used = strlen(err);
        recording_say(err + used, errlen - used, " %s", r->seen[i]);
        prefix_seen |= !strncmp(r->seen[i], ch->prefix, strlen(ch->prefix));
    }
    used = strlen(err);
    recording_say(err + used, errlen - used, "%s)%s", r->n_seen == RECORDING_MAX_SEEN ? " ..." : "",
                  prefix_seen ? "" : "; another --channel-prefix?");
}

static int cmp_state_time(const void *a, const void *b)
{
    const double x = ((const rec_state_t *)a)->t, y = ((const rec_state_t *)b)->t;
    return x < y ? -1 : x > y;
}

static int cmp_plan_time(const void *a, const void *b)
{
    const double x = ((const rec_plan_t *)a)->t, y = ((const rec_plan_t *)b)->t;
    return x < y ? -1 : x > y;
}

int recording_finish(recording_t *r, const recording_channels_t *ch, const char *source,
                     char *err, size_t errlen)
{
    if (r->n_states == 0) {
        missing(r, ch, source, "robot states (ismpc_robot_state_t)", ISMPC_CHANNEL_STATE, err,
                errlen);
        return -1;
    }
    if (r->n_plans == 0 && ch->need_plan) {
        missing(r, ch, source, "plans (ismpc_plan_t; --no-plan draws without footsteps)",
                ISMPC_CHANNEL_PLAN, err, errlen);
        return -1;
    }
    /* one run is in time order; sort anyway, so that a lookup by time is a search */
    qsort(r->states, r->n_states, sizeof *r->states, cmp_state_time);
    if (r->n_plans > 1)  /* qsort() wants a valid pointer even for none */
        qsort(r->plans, r->n_plans, sizeof *r->plans, cmp_plan_time);
    return 0;
}

long recording_state_at(const recording_t *r, double t)
{
    size_t lo = 0, hi = r->n_states;
    if (r->n_states == 0 || t < r->states[0].t - RECORDING_TIME_SLACK ||
        t > r->states[r->n_states - 1].t + RECORDING_TIME_SLACK)
        return -1;
    while (lo < hi) {  /* first state with time >= t */
        const size_t mid = lo + (hi - lo) / 2;
        if (r->states[mid].t < t)
            lo = mid + 1;
        else
            hi = mid;
    }
    if (lo == r->n_states)
        return (long)r->n_states - 1;
    if (lo > 0 && t - r->states[lo - 1].t <= r->states[lo].t - t)
        return (long)lo - 1;
    return (long)lo;
}

void recording_free(recording_t *r)
{
    free(r->states);
    free(r->plans);
    memset(r, 0, sizeof *r);
}
