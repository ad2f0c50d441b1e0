/**
 * @file ismpc_seq_gap.h
 * @brief Messages lost on the way: gaps in their publishers' seq.
 *
 * Every message of ours carries a per-publisher counter (seq). A receiver that sees seq jump
 * from n to n + 1 + g knows g messages of that publisher never reached it (liblcm's queue was
 * full, or the kernel's socket buffer). Messages carry no publisher id, so publishers are told
 * apart by their numbers, as the second-publisher checks do: a seq is placed on the stream whose
 * last seq is the largest below it (at most ISMPC_SEQ_GAP_MAX below); one at or just below a
 * stream's last (within ISMPC_SEQ_GAP_LAG) is a repetition, or a second publisher numbering
 * alongside (two ismpcd answering the same states): no loss; one further below (or too far
 * above) every stream starts a new one (another sender, or one that restarted), no loss counted. ISMPC_SEQ_GAP_STREAMS streams are kept, the least recently used replaced.
 *
 * Received messages whose seq cannot be trusted (undecodable, or rejected by the receiver: a
 * garbage state may carry any number) are "unplaced": a rejected one still advances a stream
 * when it is that stream's next seq; otherwise it is counted as received, seq unknown, and the
 * next gap is reduced by that count (it may have been one of the missing). So received + lost
 * equals sent once each gap is closed by a later message; losses after the last message received
 * cannot be seen.
 */
#ifndef ISMPC_SEQ_GAP_H
#define ISMPC_SEQ_GAP_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define ISMPC_SEQ_GAP_STREAMS 4       /**< publishers told apart per channel */
#define ISMPC_SEQ_GAP_MAX (1L << 16)  /**< a larger jump is a new stream, not a loss */
#define ISMPC_SEQ_GAP_LAG 64          /**< this close behind a stream: not a new one */

/** The streams of one channel (zero-initialised or ismpc_seq_gap_reset()). */
typedef struct {
    int64_t last[ISMPC_SEQ_GAP_STREAMS]; /**< last seq of each stream */
    int64_t used[ISMPC_SEQ_GAP_STREAMS]; /**< when each was last used (0: free) */
    int64_t clock;                       /**< updates so far */
    int64_t unplaced;                    /**< received since the last gap, seq unknown */
} ismpc_seq_gap_t;

/** Forget every stream (a new epoch: the publisher numbers from 0 again). */
void ismpc_seq_gap_reset(ismpc_seq_gap_t *g);

/**
 * A message with @p seq received and accepted. @return the number of messages missing before
 * it on its stream (0: none, a duplicate, or a new stream).
 */
int64_t ismpc_seq_gap_accept(ismpc_seq_gap_t *g, int64_t seq);

/**
 * A message received and rejected (@p have_seq 0: undecodable, its seq unknown): it advances a
 * stream only if @p seq is that stream's next; else it is unplaced (see the file comment).
 */
void ismpc_seq_gap_reject(ismpc_seq_gap_t *g, int have_seq, int64_t seq);

#ifdef __cplusplus
}
#endif

#endif
