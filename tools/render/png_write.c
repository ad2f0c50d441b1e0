/*
 * PNG output through libpng, staged under a temporary name (see png_write.h).
 */
#include "png_write.h"

#include <errno.h>
#include <fcntl.h>
#include <setjmp.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <png.h>

/* libpng reports errors through a callback that must not return: it keeps the message here and
 * jumps back to render_png_stage(). */
typedef struct {
    char message[256];
} png_failure_t;

static void on_png_error(png_structp png, png_const_charp msg)
{
    png_failure_t *f = png_get_error_ptr(png);
    if (f)
        snprintf(f->message, sizeof f->message, "%s", msg);
    png_longjmp(png, 1);
}

static void on_png_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

/* Create a fresh file next to @p path; @return its descriptor, -1 with errno set. */
static int create_staging_file(const char *path, char *tmp_path)
{
    static unsigned counter = 0;
    int attempt;
    for (attempt = 0; attempt < 100; attempt++) {
        int fd;
        const int n = snprintf(tmp_path, RENDER_PNG_PATH_MAX, "%s.tmp%ld.%u", path,
                               (long)getpid(), counter++);
        if (n < 0 || n >= RENDER_PNG_PATH_MAX) {
            errno = ENAMETOOLONG;
            return -1;
        }
        /* O_EXCL: never reuse (or follow) an existing name; mode 0666 & ~umask like any file */
        fd = open(tmp_path, O_WRONLY | O_CREAT | O_EXCL, 0666);
        if (fd >= 0 || errno != EEXIST)
            return fd;
    }
    errno = EEXIST;
    return -1;
}

/* Encode into @p fp. @return 0, or -1 with libpng's message in @p f. Kept apart from the file
 * handling so that no local of the caller is live across the setjmp(). */
static int encode(FILE *fp, int width, int height, const unsigned char *rgba, png_failure_t *f)
{
    png_structp png;
    png_infop info;
    int y;
    png = png_create_write_struct(PNG_LIBPNG_VER_STRING, f, on_png_error, on_png_warning);
    if (!png) {
        snprintf(f->message, sizeof f->message, "png_create_write_struct failed");
        return -1;
    }
    info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        snprintf(f->message, sizeof f->message, "png_create_info_struct failed");
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return -1;
    }
    png_init_io(png, fp);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8, PNG_COLOR_TYPE_RGBA,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (y = 0; y < height; y++)
        png_write_row(png, rgba + (size_t)y * (size_t)width * 4);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return 0;
}

int render_png_stage(const char *path, int width, int height, const unsigned char *rgba,
                     char *tmp_path, char *err, size_t errlen)
{
    png_failure_t failure;
    FILE *fp;
    int fd, rc, close_failed;
    tmp_path[0] = '\0';
    if (width < 1 || height < 1) {
        if (err && errlen)
            snprintf(err, errlen, "%s: bad image size %dx%d", path, width, height);
        return -1;
    }
    fd = create_staging_file(path, tmp_path);
    if (fd < 0) {
        if (err && errlen)
            snprintf(err, errlen, "%s: cannot create the file: %s", path, strerror(errno));
        tmp_path[0] = '\0';
        return -1;
    }
    fp = fdopen(fd, "wb");
    if (!fp) {
        if (err && errlen)
            snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
        close(fd);
        render_png_discard(tmp_path);
        tmp_path[0] = '\0';
        return -1;
    }
    memset(&failure, 0, sizeof failure);
    rc = encode(fp, width, height, rgba, &failure);
    /* a full disk shows up at the flush or the close, not in libpng */
    if (rc == 0 && fflush(fp) != 0) {
        snprintf(failure.message, sizeof failure.message, "%s", strerror(errno));
        rc = -1;
    }
    close_failed = fclose(fp) != 0;
    if (rc == 0 && close_failed) {
        snprintf(failure.message, sizeof failure.message, "%s", strerror(errno));
        rc = -1;
    }
    if (rc != 0) {
        if (err && errlen)
            snprintf(err, errlen, "%s: cannot write the PNG: %s", path, failure.message);
        render_png_discard(tmp_path);
        tmp_path[0] = '\0';
        return -1;
    }
    return 0;
}

int render_png_commit(const char *tmp_path, const char *path, char *err, size_t errlen)
{
    if (rename(tmp_path, path) != 0) {
        if (err && errlen)
            snprintf(err, errlen, "%s: cannot rename %s to it: %s", path, tmp_path,
                     strerror(errno));
        render_png_discard(tmp_path);
        return -1;
    }
    return 0;
}

void render_png_discard(const char *tmp_path)
{
    if (tmp_path && tmp_path[0])
        unlink(tmp_path);
}

int render_png_write(const char *path, int width, int height, const unsigned char *rgba,
                     char *err, size_t errlen)
{
    char tmp[RENDER_PNG_PATH_MAX];
    if (render_png_stage(path, width, height, rgba, tmp, err, errlen) != 0)
        return -1;
    return render_png_commit(tmp, path, err, errlen);
}
