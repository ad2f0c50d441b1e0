/*
 * Helpers shared between library modules; not part of the public API (no ISMPC_EXPORT, so hidden
 * visibility keeps them inside the library).
 */
#ifndef ISMPC_INTERNAL_H
#define ISMPC_INTERNAL_H

#include <stddef.h>

#define ISMPC_PI 3.14159265358979323846

/* printf-style message into a caller buffer; nothing happens when err is NULL or errlen is 0. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
void ismpc_internal_msg(char *err, size_t errlen, const char *fmt, ...);

#endif
