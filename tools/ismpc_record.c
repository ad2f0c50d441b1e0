/*
 * ismpc-record: records LCM traffic into an LCM log file (the format of lcm-logger, read by
 * lcm-logplayer, ismpc-replay, ismpc-plot and the test checkers) without losing messages.
 *
 * Why not lcm-logger 1.3.1: liblcm queues at most 30 messages per subscription between its
 * receive thread and the dispatching one and drops the rest, and lcm-logger never raises that
 * bound; a lockstep walk publishes ~2000 messages a second, so a few tens of milliseconds without
 * the CPU lose a burst of messages. lcm-logger also discards what it has queued when signalled.
 * Here the subscription's queue is unbounded (the messages wait in memory while the writer is
 * behind), the kernel receive buffer is raised on udpm URLs (recv_buf_size, capped by
 * net.core.rmem_max), the file is flushed every 100 ms (readers see it grow), and on
 * SIGINT/SIGTERM everything received is written before the file is closed.
 *
 * Exit: 0 done (signal or --duration); 1 usage; 2 init error (LCM unavailable, the file exists
 * without --force or cannot be created); 3 a write failed (the message is named; what was written
 * before it stays in the file).
 */
#include <errno.h>
#include <getopt.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include "ismpc_clock.h"
#include "ismpc_lcm_open.h"
#include "ismpc_number.h"
#include "ismpc_signals.h"

#define PROG "ismpc-record"
#define URL_MAX 1024
#define CHANNELS_MAX 64        /* per-channel counts kept for the first 64 channels */
#define FLUSH_S 0.1            /* file flushed this often while messages arrive */
#define DRAIN_QUIET_MS 100     /* after a signal: stop when nothing arrived for this long */
#define DRAIN_MAX_S 5.0        /* ... or after this long (publishers still running) */
#define RECV_BUF_DEFAULT 4194304

typedef struct {
    char name[LCM_MAX_CHANNEL_NAME_LENGTH + 1];
    int64_t count;
    int64_t bytes;
} channel_count_t;

typedef struct {
    lcm_eventlog_t *log;
    const char *path;
    int64_t count;
    int64_t bytes;
    int write_failed;
    channel_count_t channels[CHANNELS_MAX];
    int n_channels;
    int64_t other_count;       /* messages on channels past the first CHANNELS_MAX */
} recorder_t;

static void usage(FILE *out)
{
    fprintf(out,
            "usage: ismpc-record [-l URL] [-c REGEX] [--recv-buf BYTES] [--duration SEC] [-f] [-q]\n"
            "                    FILE\n"
            "Records the messages of every channel matching REGEX into the LCM log FILE (the\n"
            "lcm-logger format) without dropping any: unbounded subscription queue, a raised\n"
            "kernel receive buffer, everything received written before exit.\n"
            "  -l, --lcm-url URL    LCM URL (default: LCM_DEFAULT_URL, else LCM's default)\n"
            "  -c, --channels RE    channel regex (default '.*')\n"
            "      --recv-buf BYTES SO_RCVBUF asked for on udpm:// URLs without recv_buf_size\n"
            "                       (default %d; the kernel caps it at net.core.rmem_max)\n"
            "      --duration SEC   stop after SEC s (wall); default: at SIGINT/SIGTERM\n"
            "  -f, --force          overwrite FILE if it exists\n"
            "  -q, --quiet          no summary on stderr at exit\n"
            "  -h, --help           this text\n"
            "Exit: 0 done, 1 usage, 2 init error, 3 write error.\n",
            RECV_BUF_DEFAULT);
}

static channel_count_t *channel_slot(recorder_t *r, const char *channel)
{
    int i;
    for (i = 0; i < r->n_channels; ++i)
        if (!strcmp(r->channels[i].name, channel))
            return &r->channels[i];
    if (r->n_channels == CHANNELS_MAX)
        return NULL;
    snprintf(r->channels[r->n_channels].name, sizeof r->channels[0].name, "%s", channel);
    return &r->channels[r->n_channels++];
}

static void on_message(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    recorder_t *r = (recorder_t *)user;
    lcm_eventlog_event_t ev;
    channel_count_t *slot;

    if (r->write_failed)
        return;
    ev.eventnum = 0; /* filled in by lcm_eventlog_write_event */
    ev.timestamp = rbuf->recv_utime;
    ev.channellen = (int32_t)strlen(channel);
    ev.datalen = (int32_t)rbuf->data_size;
    ev.channel = (char *)channel;
    ev.data = rbuf->data;
    if (lcm_eventlog_write_event(r->log, &ev) != 0 || ferror(r->log->f)) {
        fprintf(stderr, PROG ": %s: writing message %lld (channel %s, %u bytes) failed: %s\n",
                r->path, (long long)r->count, channel, (unsigned)rbuf->data_size,
                strerror(errno));
        r->write_failed = 1;
        return;
    }
    r->count++;
    r->bytes += rbuf->data_size;
    slot = channel_slot(r, channel);
    if (slot) {
        slot->count++;
        slot->bytes += rbuf->data_size;
    } else {
        r->other_count++;
    }
}

/* @p url with recv_buf_size=@p bytes added when it is a udpm URL without one; @return 0, or -1
 * when the result does not fit @p out. */
static int url_with_recv_buf(const char *url, long bytes, char *out, size_t out_len)
{
    int n;
    if (!url || strncmp(url, "udpm://", 7) != 0 || strstr(url, "recv_buf_size=") || bytes <= 0)
        n = snprintf(out, out_len, "%s", url ? url : "");
    else
        n = snprintf(out, out_len, "%s%crecv_buf_size=%ld", url, strchr(url, '?') ? '&' : '?',
                     bytes);
    return (n < 0 || (size_t)n >= out_len) ? -1 : 0;
}

static int flush_log(recorder_t *r)
{
    if (fflush(r->log->f) != 0) {
        fprintf(stderr, PROG ": %s: flush failed: %s\n", r->path, strerror(errno));
        r->write_failed = 1;
        return -1;
    }
    return 0;
}

/* Datagrams the kernel dropped on this process's UDP sockets (their receive buffer was full):
 * the `drops` column of /proc/net/udp for the socket inodes among /proc/self/fd. @return the
 * count, -1 when it cannot be read (not Linux, no /proc). */
static long kernel_drops(void)
{
    unsigned long inodes[16];
    int n_inodes = 0, i;
    long drops = 0;
    char line[512];
    DIR *dir = opendir("/proc/self/fd");
    struct dirent *de;
    FILE *f;

    if (!dir)
        return -1;
    while ((de = readdir(dir)) != NULL && n_inodes < 16) {
        char path[300], target[64];
        ssize_t len;
        unsigned long ino;
        snprintf(path, sizeof path, "/proc/self/fd/%s", de->d_name);
        len = readlink(path, target, sizeof target - 1);
        if (len <= 0)
            continue;
        target[len] = '\0';
        if (sscanf(target, "socket:[%lu]", &ino) == 1)
            inodes[n_inodes++] = ino;
    }
    closedir(dir);
    f = fopen("/proc/net/udp", "r");
    if (!f)
        return -1;
    if (!fgets(line, sizeof line, f)) { /* header */
        fclose(f);
        return -1;
    }
    while (fgets(line, sizeof line, f)) {
        /* sl local rem st tx:rx tr:when retrnsmt uid timeout inode ref pointer drops */
        unsigned long ino;
        long d;
        if (sscanf(line, "%*s %*s %*s %*s %*s %*s %*s %*s %*s %lu %*s %*s %ld", &ino, &d) != 2)
            continue;
        for (i = 0; i < n_inodes; ++i)
            if (inodes[i] == ino)
                drops += d;
    }
    fclose(f);
    return drops;
}

static void summary(const recorder_t *r, double seconds, long drops)
{
    int i;
    fprintf(stderr, PROG ": %s: %lld messages, %.1f kB in %.1f s on %d channel(s)\n", r->path,
            (long long)r->count, (double)r->bytes / 1e3, seconds, r->n_channels);
    if (drops < 0)
        fprintf(stderr, PROG ": kernel receive drops: unknown (no /proc/net/udp)\n");
    else
        fprintf(stderr, PROG ": kernel receive drops: %ld datagram(s)%s\n", drops,
                drops ? " (receive buffer full: messages missing from the log)" : "");
    for (i = 0; i < r->n_channels; ++i)
        fprintf(stderr, PROG ":   %-28s %8lld messages %10.1f kB\n", r->channels[i].name,
                (long long)r->channels[i].count, (double)r->channels[i].bytes / 1e3);
    if (r->other_count)
        fprintf(stderr, PROG ":   (%lld messages on further channels)\n",
                (long long)r->other_count);
}

int main(int argc, char **argv)
{
    static const struct option long_opts[] = {
        {"lcm-url", required_argument, 0, 'l'}, {"channels", required_argument, 0, 'c'},
        {"recv-buf", required_argument, 0, 'r'}, {"duration", required_argument, 0, 'd'},
        {"force", no_argument, 0, 'f'},          {"quiet", no_argument, 0, 'q'},
        {"help", no_argument, 0, 'h'},           {0, 0, 0, 0}};
    const char *url = NULL;
    const char *channels = ".*";
    long recv_buf = RECV_BUF_DEFAULT;
    double duration = 0.0;
    int force = 0, quiet = 0, opt;
    char full_url[URL_MAX], err[URL_MAX + 200];
    struct stat st;
    recorder_t rec;
    lcm_t *lcm;
    lcm_subscription_t *sub;
    double t0, last_flush;
    long drops;

    memset(&rec, 0, sizeof rec);
    while ((opt = getopt_long(argc, argv, "l:c:fqh", long_opts, NULL)) != -1) {
        switch (opt) {
        case 'l': url = optarg; break;
        case 'c': channels = optarg; break;
        case 'r':
            if (ismpc_number_long(optarg, &recv_buf) != 0 || recv_buf < 0) {
                fprintf(stderr, PROG ": --recv-buf '%s': not a byte count >= 0\n", optarg);
                return 1;
            }
            break;
        case 'd':
            if (ismpc_number_double(optarg, &duration) != 0 || !(duration > 0.0)) {
                fprintf(stderr, PROG ": --duration '%s': not a number of seconds > 0\n", optarg);
                return 1;
            }
            break;
        case 'f': force = 1; break;
        case 'q': quiet = 1; break;
        case 'h': usage(stdout); return 0;
        default: usage(stderr); return 1;
        }
    }
    if (optind != argc - 1) {
        fprintf(stderr, PROG ": %s\n", optind == argc ? "no FILE given" : "more than one FILE");
        usage(stderr);
        return 1;
    }
    rec.path = argv[optind];
    if (!force && stat(rec.path, &st) == 0) {
        fprintf(stderr, PROG ": %s exists (use --force to overwrite)\n", rec.path);
        return 2;
    }
    url = ismpc_lcm_url(url);
    if (url_with_recv_buf(url, recv_buf, full_url, sizeof full_url) != 0) {
        fprintf(stderr, PROG ": LCM URL longer than %d characters\n", URL_MAX - 1);
        return 1;
    }

    lcm = ismpc_lcm_open(full_url[0] ? full_url : NULL, err, sizeof err);
    if (!lcm) {
        fprintf(stderr, PROG ": %s\n", err);
        return 2;
    }
    rec.log = lcm_eventlog_create(rec.path, "w");
    if (!rec.log) {
        fprintf(stderr, PROG ": %s: cannot create: %s\n", rec.path, strerror(errno));
        lcm_destroy(lcm);
        return 2;
    }
    sub = lcm_subscribe(lcm, channels, on_message, &rec);
    if (!sub || lcm_subscription_set_queue_capacity(sub, 0) != 0) {
        fprintf(stderr, PROG ": cannot subscribe to '%s'\n", channels);
        lcm_eventlog_destroy(rec.log);
        lcm_destroy(lcm);
        return 2;
    }

    ismpc_signals_catch_stop();

    t0 = last_flush = ismpc_clock_mono_s();
    while (!ismpc_signals_stop_requested() && !rec.write_failed) {
        int rc = lcm_handle_timeout(lcm, 50);
        double now = ismpc_clock_mono_s();
        if (rc < 0) {
            if (!ismpc_signals_stop_requested()) /* a signal interrupts the wait: not an error */
                fprintf(stderr, PROG ": LCM receive error\n");
            break;
        }
        if (now - last_flush >= FLUSH_S) {
            flush_log(&rec);
            last_flush = now;
        }
        if (duration > 0.0 && now - t0 >= duration)
            break;
    }
    /* what liblcm and the kernel hold is written too: until nothing arrived for
     * DRAIN_QUIET_MS, at most DRAIN_MAX_S when publishers keep going */
    if (!rec.write_failed) {
        double drain_end = ismpc_clock_mono_s() + DRAIN_MAX_S;
        while (!rec.write_failed && ismpc_clock_mono_s() < drain_end) {
            int rc = lcm_handle_timeout(lcm, DRAIN_QUIET_MS);
            if (rc <= 0)
                break;
        }
        flush_log(&rec);
    }
    drops = kernel_drops();
    lcm_unsubscribe(lcm, sub);
    lcm_eventlog_destroy(rec.log);
    lcm_destroy(lcm);
    if (!quiet)
        summary(&rec, ismpc_clock_mono_s() - t0, drops);
    return rec.write_failed ? 3 : 0;
}
