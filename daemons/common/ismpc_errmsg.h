/**
 * @file ismpc_errmsg.h
 * @brief The error message of a call that reports into a caller's buffer (`char *err, size_t
 * errlen`, as ismpc_file, ismpc_qp_file, ismpc_robot_conf and the tools' checks do).
 */
#ifndef ISMPC_ERRMSG_H
#define ISMPC_ERRMSG_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__GNUC__)
#define ISMPC_ERRMSG_PRINTF __attribute__((format(printf, 3, 4)))
#else
#define ISMPC_ERRMSG_PRINTF
#endif

/**
 * printf @p fmt into @p err (at most @p errlen bytes, always terminated, truncated if longer).
 * Does nothing when @p err is NULL or @p errlen is 0: the caller did not ask for a message.
 */
void ismpc_errmsg(char *err, size_t errlen, const char *fmt, ...) ISMPC_ERRMSG_PRINTF;

#ifdef __cplusplus
}
#endif

#endif
