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

static void join(char *out, const char *prefix, const char *suffix)
{
    snprintf(out, ISMPC_CHANNEL_MAX + 1, "%s%s", prefix, suffix);
}

void ismpc_channel_names(ismpc_channel_names_t *names, const char *prefix)
{
    join(names->gait_cmd, prefix, ISMPC_CHANNEL_GAIT_CMD);
    join(names->state, prefix, ISMPC_CHANNEL_STATE);
    join(names->plan, prefix, ISMPC_CHANNEL_PLAN);
    join(names->status_ismpcd, prefix, ISMPC_CHANNEL_STATUS_ISMPCD);
    join(names->status_simd, prefix, ISMPC_CHANNEL_STATUS_SIMD);
    join(names->sim_cmd, prefix, ISMPC_CHANNEL_SIM_CMD);
}
