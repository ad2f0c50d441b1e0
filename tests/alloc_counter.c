#include "alloc_counter.h"

#include <stddef.h>

volatile int alloc_counting;
volatile long alloc_count;

#if defined(__SANITIZE_ADDRESS__)
/* from the sanitizer runtime (sanitizer/allocator_interface.h, which gcc does not install) */
int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void *, size_t),
                                              void (*free_hook)(const volatile void *));
static void on_malloc(const volatile void *p, size_t n)
{
    (void)p;
    (void)n;
    if (alloc_counting)
        alloc_count++;
}
static void on_free(const volatile void *p)
{
    (void)p;
}
void alloc_counter_install(void)
{
    __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}
#else
extern void *__libc_malloc(size_t n);
extern void *__libc_calloc(size_t n, size_t size);
extern void *__libc_realloc(void *p, size_t n);
void *malloc(size_t n);
void *calloc(size_t n, size_t size);
void *realloc(void *p, size_t n);
void *malloc(size_t n)
{
    if (alloc_counting)
        alloc_count++;
    return __libc_malloc(n);
}
void *calloc(size_t n, size_t size)
{
    if (alloc_counting)
        alloc_count++;
    return __libc_calloc(n, size);
}
void *realloc(void *p, size_t n)
{
    if (alloc_counting)
        alloc_count++;
    return __libc_realloc(p, n);
}
void alloc_counter_install(void)
{
}
#endif
