#include "ismpc_channels.h"

#include <stdio.h>
#include <string.h>

int ismpc_channel_prefix_check(const char *prefix, const char *longest_suffix, char *why, size_t whylen)
{
    const size_t max = ISMPC_CHANNEL_MAX - strlen(longest_suffix);
    const char *c;
    if (strlen(prefix) > max) {
        if (why)
            snprintf(why, whylen, "longer than %zu characters (channel names are at most %d)", max,
                     ISMPC_CHANNEL_MAX);
        return -1;
    }
    for (c = prefix; *c; c++) {
        if (!((*c >= 'A' && *c <= 'Z') || (*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') ||
              *c == '_' || *c == '-' || *c == '/')) {
            if (why)
                snprintf(why, whylen, "character '%c' not allowed (letters, digits, '_', '-', '/')", *c);
            return -1;
        }
    }
    return 0;
}
