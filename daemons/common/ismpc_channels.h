/**
 * @file ismpc_channels.h
 * @brief Channel-name rules shared by the daemons and the LCM tools.
 */
#ifndef ISMPC_CHANNELS_H
#define ISMPC_CHANNELS_H

#include <stddef.h>

/** Longest LCM channel name (LCM_MAX_CHANNEL_NAME_LENGTH). */
#define ISMPC_CHANNEL_MAX 63

/**
 * Check a --channel-prefix: prefix + @p longest_suffix must fit ISMPC_CHANNEL_MAX, and the prefix
 * may hold letters, digits, '_', '-' and '/' only (LCM subscribes by regular expression, so no
 * metacharacters).
 * @param[out] why  what is wrong, for "--channel-prefix 'P': <why>" (may be NULL)
 * @return 0 if valid, -1 otherwise
 */
int ismpc_channel_prefix_check(const char *prefix, const char *longest_suffix, char *why, size_t whylen);

#endif
