/**
 * @file ismpc_lcm_open.h
 * @brief Creating the LCM instance, with the hint that udpm needs a multicast route when it fails.
 */
#ifndef ISMPC_LCM_OPEN_H
#define ISMPC_LCM_OPEN_H

#include <stddef.h>

#include <lcm/lcm.h>

#ifdef __cplusplus
extern "C" {
#endif

/** The LCM URL in use: @p given if not NULL, else $LCM_DEFAULT_URL if set and not empty, else
 *  NULL (LCM's own default). */
const char *ismpc_lcm_url(const char *given);

/**
 * lcm_create(@p url) (NULL: $LCM_DEFAULT_URL, else LCM's default).
 * @param[out] err  on failure "cannot create LCM on '<url>' (udpm needs a multicast route: ...)",
 *                  to be printed after the program's name (may be NULL)
 * @return the instance (lcm_destroy() it), NULL on failure.
 */
lcm_t *ismpc_lcm_open(const char *url, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
