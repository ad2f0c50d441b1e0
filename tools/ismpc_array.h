/**
 * @file ismpc_array.h
 * @brief Growing arrays for the tools that load whole logs (ismpc-replay, ismpc-render).
 */
#ifndef ISMPC_ARRAY_H
#define ISMPC_ARRAY_H

#include <stddef.h>

/**
 * Make room for element @p n (0-based) of @p elem bytes in *@p array of capacity *@p cap
 * elements: doubles the capacity (from 1024) when @p n reaches it.
 * @return 0 on success, -1 when out of memory (the array is left as it was).
 */
int ismpc_array_grow(void **array, size_t *cap, size_t n, size_t elem);

#endif
