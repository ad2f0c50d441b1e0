/**
 * @file ismpc_signals.h
 * @brief SIGINT and SIGTERM as a request to stop: a flag the program's loops look at.
 *
 * The handlers are installed without SA_RESTART, so a blocking wait (poll, select,
 * clock_nanosleep, lcm_handle_timeout) returns early with EINTR and the loop sees the flag.
 */
#ifndef ISMPC_SIGNALS_H
#define ISMPC_SIGNALS_H

#include <signal.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Catch SIGINT and SIGTERM: each sets the stop flag. */
void ismpc_signals_catch_stop(void);

/** SIGINT and SIGTERM back to their default action (end the process). */
void ismpc_signals_default(void);

/** @return 1 once SIGINT or SIGTERM arrived (or ismpc_signals_request_stop() was called). */
int ismpc_signals_stop_requested(void);

/** Set the stop flag as a signal would: the program ends its loops the same way. */
void ismpc_signals_request_stop(void);

/** The stop flag itself, for code that is handed a flag to watch. */
const volatile sig_atomic_t *ismpc_signals_stop_flag(void);

#ifdef __cplusplus
}
#endif

#endif
