/**
 * @file ismpc_file.h
 * @brief Whole text files read into memory: scenarios, configuration files, fixtures.
 *
 * Errors are "<path>: <why>": cannot open: <errno text>, not a regular file, <size> bytes, more
 * than the <max> allowed (or: larger than <max> bytes), out of memory, read error: <errno text>,
 * not a text file (contains NUL bytes).
 */
#ifndef ISMPC_FILE_H
#define ISMPC_FILE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Read the whole of @p path, any file that opens (fopen: a FIFO waits for its writer).
 * @param max_bytes  refuse a file longer than this; 0: no limit
 * @param[out] err   "<path>: <why>" (may be NULL)
 * @return the NUL-terminated text (free() it), NULL on error.
 */
char *ismpc_file_read_text(const char *path, size_t max_bytes, char *err, size_t errlen);

/**
 * Read the whole of @p path, which must be a regular file of at most @p max_bytes: it is opened
 * without blocking, so a FIFO, a device or a directory is refused at once (for files a daemon is
 * told to read, which must never stall it).
 * @param[out] err  "<path>: <why>" (may be NULL)
 * @return the NUL-terminated text (free() it), NULL on error.
 */
char *ismpc_file_read_regular(const char *path, size_t max_bytes, char *err, size_t errlen);

/**
 * The checks of ismpc_file_read_regular() without the reading: @p path opens without blocking
 * and is a regular file of at most @p max_bytes.
 * @return 0, or -1 with @p err set.
 */
int ismpc_file_check_regular(const char *path, size_t max_bytes, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
