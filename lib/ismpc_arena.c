#include "ismpc_arena.h"

#include <stdint.h>

static size_t round_up(size_t v)
{
    return (v + (ISMPC_ARENA_ALIGN - 1u)) & ~(size_t)(ISMPC_ARENA_ALIGN - 1u);
}

void ismpc_arena_init(ismpc_arena_t *a, void *mem, size_t mem_size)
{
    a->used = 0;
    a->failed = 0;
    if (mem == NULL) {
        a->base = NULL;
        a->cap = (size_t)-1 / 2; /* measuring: room for any size, far from overflow */
        return;
    }
    {
        const size_t pad = (ISMPC_ARENA_ALIGN - (size_t)((uintptr_t)mem % ISMPC_ARENA_ALIGN))
                           % ISMPC_ARENA_ALIGN;
        a->base = (unsigned char *)mem + pad;
        a->cap = mem_size > pad ? mem_size - pad : 0u;
    }
}

void *ismpc_arena_take(ismpc_arena_t *a, size_t bytes)
{
    const size_t off = round_up(a->used);
    if (a->failed || off < a->used || off + bytes < off || off + bytes > a->cap) {
        a->failed = 1;
        return NULL;
    }
    a->used = off + bytes;
    return a->base != NULL ? (void *)(a->base + off) : NULL;
}

size_t ismpc_arena_need(const ismpc_arena_t *a)
{
    return a->failed ? 0u : round_up(a->used) + ISMPC_ARENA_ALIGN;
}
