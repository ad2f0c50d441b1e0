/**
 * @file alloc_counter.h
 * @brief Counting allocator calls in the tests that assert "no allocation per tick": malloc,
 *        calloc and realloc are interposed in a plain build; under AddressSanitizer (which owns
 *        the allocator) its malloc hooks count instead.
 *
 * Usage: alloc_counter_install() once, then alloc_count = 0; alloc_counting = 1; ... code under
 * test ...; alloc_counting = 0; and read alloc_count. Nothing that allocates by itself (a Check
 * assertion, printf) may run while counting.
 */
#ifndef ALLOC_COUNTER_H
#define ALLOC_COUNTER_H

extern volatile int alloc_counting; /**< 1: count allocator calls */
extern volatile long alloc_count;   /**< allocator calls counted */

/** Install the counter (the sanitizer hooks; nothing to do in a plain build). */
void alloc_counter_install(void);

#endif
