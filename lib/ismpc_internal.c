#include "ismpc_internal.h"

#include <stdarg.h>
#include <stdio.h>

void ismpc_internal_msg(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    if (!err || errlen == 0)
        return;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}
