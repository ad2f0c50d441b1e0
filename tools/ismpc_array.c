#include "ismpc_array.h"

#include <stdlib.h>

int ismpc_array_grow(void **array, size_t *cap, size_t n, size_t elem)
{
    void *p;
    size_t new_cap;
    if (n < *cap)
        return 0;
    new_cap = *cap ? 2 * *cap : 1024;
    p = realloc(*array, new_cap * elem);
    if (!p)
        return -1;
    *array = p;
    *cap = new_cap;
    return 0;
}
