/**
 * @file ismpc_status.h
 * @brief Return codes shared by every library call.
 *
 * Convention: 0 means the call did what it was asked (ISMPC_OK); anything else says why not.
 * This is the opposite of ODE's 1 = success. Solver outcomes (solved, infeasible, ...) are not
 * return codes: they are reported in each solver's info struct.
 */
#ifndef ISMPC_STATUS_H
#define ISMPC_STATUS_H

#include "ismpc_export.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Result of a library call. */
typedef enum {
    ISMPC_OK = 0,            /**< success */
    ISMPC_ERR_ARG,           /**< a NULL pointer or an argument out of its documented range */
    ISMPC_ERR_DIMS,          /**< dimensions exceed what the workspace was sized for */
    ISMPC_ERR_MEMORY,        /**< caller memory too small or misaligned */
    ISMPC_ERR_PARAM,         /**< a parameter failed validation (the message names it) */
    ISMPC_ERR_PARSE,         /**< text input could not be parsed (the message names line and key) */
    ISMPC_ERR_NUMERIC,       /**< NaN/inf in the input, or a matrix that should be positive definite is not */
    ISMPC_ERR_UNSUPPORTED    /**< the request is valid but outside what this function handles */
} ismpc_status;

/** @return a static, human-readable description of @p s (never NULL). */
ISMPC_EXPORT const char *ismpc_status_str(ismpc_status s);

#ifdef __cplusplus
}
#endif

#endif
