#include "ismpc_lcm_open.h"

#include <stdio.h>
#include <stdlib.h>

const char *ismpc_lcm_url(const char *given)
{
    const char *env = getenv("LCM_DEFAULT_URL");
    if (given)
        return given;
    return env && *env ? env : NULL;
}

lcm_t *ismpc_lcm_open(const char *url, char *err, size_t errlen)
{
    lcm_t *lcm = lcm_create(url);
    if (!lcm && err && errlen) {
        const char *shown = ismpc_lcm_url(url);
        snprintf(err, errlen,
                 "cannot create LCM on %s%s%s (udpm needs a multicast route: ip route add "
                 "224.0.0.0/4 dev lo, or run inside tools/netns-run)",
                 shown ? "'" : "", shown ? shown : "the default URL", shown ? "'" : "");
    }
    return lcm;
}
