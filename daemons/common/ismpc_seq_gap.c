#include "ismpc_seq_gap.h"

#include <string.h>

void ismpc_seq_gap_reset(ismpc_seq_gap_t *g)
{
    memset(g, 0, sizeof *g);
}

/* The stream @p seq belongs to: the largest last seq below it within ISMPC_SEQ_GAP_MAX, or with
 * @p equal the one whose last seq is @p seq; -1 if none. */
static int find_stream(const ismpc_seq_gap_t *g, int64_t seq, int equal)
{
    int i, best = -1;
    for (i = 0; i < ISMPC_SEQ_GAP_STREAMS; i++) {
        const int64_t last = g->last[i];
        if (!g->used[i])
            continue;
        if (equal) {
            if (last == seq)
                return i;
            continue;
        }
        /* seq - last only when last >= 0 (no overflow); last + MAX only when last < 0 */
        if (last < seq && (last < 0 ? seq <= last + ISMPC_SEQ_GAP_MAX : seq - last <= ISMPC_SEQ_GAP_MAX) &&
            (best < 0 || last > g->last[best]))
            best = i;
    }
    return best;
}

/* A stream whose last seq is @p seq or just above it (within ISMPC_SEQ_GAP_LAG): -1 if none. */
static int find_ahead(const ismpc_seq_gap_t *g, int64_t seq)
{
    int i;
    for (i = 0; i < ISMPC_SEQ_GAP_STREAMS; i++)
        if (g->used[i] && g->last[i] >= seq && (seq < 0 ? g->last[i] - ISMPC_SEQ_GAP_LAG < seq
                                                        : g->last[i] < seq + ISMPC_SEQ_GAP_LAG))
            return i;
    return -1;
}

int64_t ismpc_seq_gap_accept(ismpc_seq_gap_t *g, int64_t seq)
{
    int i = find_ahead(g, seq);
    int64_t lost = 0;
    g->clock++;
    if (i >= 0) { /* a repetition, or a second publisher numbering alongside: not a loss */
        g->used[i] = g->clock;
        return 0;
    }
    i = find_stream(g, seq, 0);
    if (i >= 0) {
        lost = seq - g->last[i] - 1;
        if (lost > 0)
            lost = lost > g->unplaced ? lost - g->unplaced : 0;
        g->unplaced = 0;
    } else { /* a new stream: in a free slot or the least recently used */
        int k;
        i = 0;
        for (k = 1; k < ISMPC_SEQ_GAP_STREAMS; k++)
            if (g->used[k] < g->used[i])
                i = k;
    }
    g->last[i] = seq;
    g->used[i] = g->clock;
    return lost;
}

void ismpc_seq_gap_reject(ismpc_seq_gap_t *g, int have_seq, int64_t seq)
{
    int i;
    if (have_seq && find_stream(g, seq, 1) >= 0)
        return; /* a repetition: not one of the missing */
    if (have_seq && seq > INT64_MIN) {
        i = find_stream(g, seq - 1, 1);
        if (i >= 0) {
            g->last[i] = seq;
            g->used[i] = ++g->clock;
            return;
        }
    }
    g->unplaced++;
}
