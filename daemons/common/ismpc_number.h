/**
 * @file ismpc_number.h
 * @brief Numbers from command-line and text values: the whole string must be the number.
 *
 * The callers check the range and word the message, which names their option or field.
 */
#ifndef ISMPC_NUMBER_H
#define ISMPC_NUMBER_H

#ifdef __cplusplus
extern "C" {
#endif

/**
 * A finite double spelled by the whole of @p text (strtod: leading blanks allowed, nothing after
 * it; out of range, inf and nan refused).
 * @return 0 with *@p out set, -1 otherwise (*@p out untouched).
 */
int ismpc_number_double(const char *text, double *out);

/**
 * A decimal integer spelled by the whole of @p text (strtol base 10; out of range refused).
 * @return 0 with *@p out set, -1 otherwise (*@p out untouched).
 */
int ismpc_number_long(const char *text, long *out);

#ifdef __cplusplus
}
#endif

#endif
