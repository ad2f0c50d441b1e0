/**
 * @file ismpc_channels.h
 * @brief The channel names the daemons and the LCM tools use, and the rules of their prefix.
 */
#ifndef ISMPC_CHANNELS_H
#define ISMPC_CHANNELS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Longest LCM channel name (LCM_MAX_CHANNEL_NAME_LENGTH). */
#define ISMPC_CHANNEL_MAX 63

/** The prefix when none is given (--channel-prefix). */
#define ISMPC_CHANNEL_PREFIX_DEFAULT "ISMPC_"

/** The channels, after the prefix (daemons/README.md has who publishes what). @{ */
#define ISMPC_CHANNEL_GAIT_CMD "GAIT_CMD"           /**< gait_command_t, user -> ismpcd */
#define ISMPC_CHANNEL_STATE "STATE"                 /**< robot_state_t, robot -> ismpcd */
#define ISMPC_CHANNEL_PLAN "PLAN"                   /**< plan_t, ismpcd -> robot */
#define ISMPC_CHANNEL_STATUS_ISMPCD "STATUS_ISMPCD" /**< status_t of ismpcd (the longest name) */
#define ISMPC_CHANNEL_STATUS_SIMD "STATUS_SIMD"     /**< status_t of simd */
#define ISMPC_CHANNEL_SIM_CMD "SIM_CMD"             /**< sim_command_t, tools -> simd */
/** @} */

/** Every channel's full name for one prefix. */
typedef struct {
    char gait_cmd[ISMPC_CHANNEL_MAX + 1];
    char state[ISMPC_CHANNEL_MAX + 1];
    char plan[ISMPC_CHANNEL_MAX + 1];
    char status_ismpcd[ISMPC_CHANNEL_MAX + 1];
    char status_simd[ISMPC_CHANNEL_MAX + 1];
    char sim_cmd[ISMPC_CHANNEL_MAX + 1];
} ismpc_channel_names_t;

/**
 * Check a --channel-prefix: prefix + @p longest_suffix must fit ISMPC_CHANNEL_MAX, and the prefix
 * may hold letters, digits, '_', '-' and '/' only (LCM subscribes by regular expression, so no
 * metacharacters).
 * @param[out] why  what is wrong, for "--channel-prefix 'P': <why>" (may be NULL)
 * @return 0 if valid, -1 otherwise
 */
int ismpc_channel_prefix_check(const char *prefix, const char *longest_suffix, char *why, size_t whylen);

/**
 * Fill @p names with <prefix><channel> for every channel. A name longer than ISMPC_CHANNEL_MAX is
 * cut short: check the prefix first against the longest channel used.
 */
void ismpc_channel_names(ismpc_channel_names_t *names, const char *prefix);

#ifdef __cplusplus
}
#endif

#endif
