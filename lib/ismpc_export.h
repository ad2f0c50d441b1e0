/**
 * @file ismpc_export.h
 * @brief Symbol visibility: the library is built with hidden visibility and only declarations
 *        marked ISMPC_EXPORT leave it.
 */
#ifndef ISMPC_EXPORT_H
#define ISMPC_EXPORT_H

#if defined(__GNUC__) && defined(ISMPC_BUILDING_LIB)
#define ISMPC_EXPORT __attribute__((visibility("default")))
#else
#define ISMPC_EXPORT
#endif

#endif
