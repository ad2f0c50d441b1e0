/* Shared by recording.c, recording_csv.c and recording_live.c, not by their users. */
#ifndef RENDER_RECORDING_INTERNAL_H
#define RENDER_RECORDING_INTERNAL_H

#include <stddef.h>

/* printf into the caller's error buffer */
void recording_say(char *err, size_t errlen, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#endif
