/**
 * @file png_write.h
 * @brief 8-bit RGBA images to PNG files (libpng), never leaving a partial file behind.
 *
 * A file is written under a temporary name next to its destination (same directory, so that the
 * rename is atomic) and renamed at the end; on any error the temporary file is removed and the
 * destination is untouched. render_png_stage() and render_png_commit() split the two steps, so
 * that a caller writing several images can keep all of them or none.
 *
 * Return values: 0 ok, -1 error with the reason, naming the file, in err.
 */
#ifndef ISMPC_PNG_WRITE_H
#define ISMPC_PNG_WRITE_H

#include <stddef.h>

#define RENDER_PNG_PATH_MAX 4096

/**
 * Write @p rgba ([width * height * 4], top row first) to @p path: temporary file, then rename.
 */
int render_png_write(const char *path, int width, int height, const unsigned char *rgba,
                     char *err, size_t errlen);

/**
 * Write the image to a new temporary file next to @p path (no file is left on error).
 * @param[out] tmp_path  [RENDER_PNG_PATH_MAX] its name, for render_png_commit() or
 *                       render_png_discard()
 */
int render_png_stage(const char *path, int width, int height, const unsigned char *rgba,
                     char *tmp_path, char *err, size_t errlen);

/** Rename a staged file @p tmp_path to @p path (on error the staged file is removed). */
int render_png_commit(const char *tmp_path, const char *path, char *err, size_t errlen);

/** Remove a staged file (an empty name is fine). */
void render_png_discard(const char *tmp_path);

#endif
