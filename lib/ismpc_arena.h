/*
 * The bump allocator every module lays its workspace out with; not part of the public API (no
 * ISMPC_EXPORT). A module takes its pieces in one fixed order twice: once without memory, to
 * measure (its *_work_size()), and once over the caller's memory, to carve it (its *_init()).
 */
#ifndef ISMPC_ARENA_H
#define ISMPC_ARENA_H

#include <stddef.h>

/* Every piece starts on a multiple of this many bytes from a 16-byte boundary. */
#define ISMPC_ARENA_ALIGN 16u

typedef struct {
    unsigned char *base; /* the first 16-byte boundary of the caller's memory; NULL: measuring */
    size_t used;         /* bytes taken after base */
    size_t cap;          /* bytes usable after base */
    int failed;          /* a piece did not fit */
} ismpc_arena_t;

/* Start carving mem (mem_size bytes) at its first 16-byte boundary; mem NULL: measure only. */
void ismpc_arena_init(ismpc_arena_t *a, void *mem, size_t mem_size);

/*
 * The next piece of `bytes` at the next aligned offset. @return its address; NULL while measuring
 * and when it does not fit (then the arena has failed and ismpc_arena_need() is 0).
 */
void *ismpc_arena_take(ismpc_arena_t *a, size_t bytes);

/*
 * Bytes a caller must hand over for the pieces taken so far, whatever the alignment of its memory:
 * every piece padded to ISMPC_ARENA_ALIGN, plus ISMPC_ARENA_ALIGN for aligning the start.
 * @return 0 if a piece did not fit.
 */
size_t ismpc_arena_need(const ismpc_arena_t *a);

#endif
