#include "ismpc_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ismpc_errmsg.h"

#define CHUNK 65536

/* @p n bytes of @p buf are the file: a text if they hold no NUL (then terminated and returned). */
static char *as_text(const char *path, char *buf, size_t n, char *err, size_t errlen)
{
    if (memchr(buf, '\0', n)) {
        ismpc_errmsg(err, errlen, "%s: not a text file (contains NUL bytes)", path);
        free(buf);
        return NULL;
    }
    buf[n] = '\0';
    return buf;
}

char *ismpc_file_read_text(const char *path, size_t max_bytes, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    size_t n = 0, cap = 0;
    if (!f) {
        ismpc_errmsg(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    for (;;) {
        size_t got;
        if (cap - n < 4096) {
            char *nb = realloc(buf, cap + CHUNK);
            if (!nb) {
                ismpc_errmsg(err, errlen, "%s: out of memory", path);
                free(buf);
                fclose(f);
                return NULL;
            }
            buf = nb;
            cap += CHUNK;
        }
        got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (max_bytes && n > max_bytes) {
            ismpc_errmsg(err, errlen, "%s: larger than %zu bytes", path, max_bytes);
            free(buf);
            fclose(f);
            return NULL;
        }
        if (got == 0)
            break;
    }
    if (ferror(f)) {
        ismpc_errmsg(err, errlen, "%s: read error: %s", path, strerror(errno));
        free(buf);
        fclose(f);
        return NULL;
    }
    fclose(f);
    return as_text(path, buf, n, err, errlen);
}

/* Open @p path without blocking and check it is a regular file of at most @p max_bytes.
 * @return the descriptor with its size in *@p size, or -1 with @p err set. */
static int open_regular(const char *path, size_t max_bytes, size_t *size, char *err, size_t errlen)
{
    struct stat st;
    /* O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below */
    const int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY);
    if (fd < 0) {
        ismpc_errmsg(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        ismpc_errmsg(err, errlen, "%s: not a regular file", path);
        close(fd);
        return -1;
    }
    if ((unsigned long long)st.st_size > (unsigned long long)max_bytes) {
        ismpc_errmsg(err, errlen, "%s: %lld bytes, more than the %zu allowed", path,
            (long long)st.st_size, max_bytes);
        close(fd);
        return -1;
    }
    *size = (size_t)st.st_size;
    return fd;
}

int ismpc_file_check_regular(const char *path, size_t max_bytes, char *err, size_t errlen)
{
    size_t size;
    const int fd = open_regular(path, max_bytes, &size, err, errlen);
    if (fd < 0)
        return -1;
    close(fd);
    return 0;
}

char *ismpc_file_read_regular(const char *path, size_t max_bytes, char *err, size_t errlen)
{
    size_t size, got = 0;
    char *text;
    const int fd = open_regular(path, max_bytes, &size, err, errlen);
    if (fd < 0)
        return NULL;
    text = malloc(size + 1);
    if (!text) {
        ismpc_errmsg(err, errlen, "%s: out of memory", path);
        close(fd);
        return NULL;
    }
    while (got < size) {
        const ssize_t r = read(fd, text + got, size - got);
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0) {
            ismpc_errmsg(err, errlen, "%s: read error: %s", path, strerror(errno));
            free(text);
            close(fd);
            return NULL;
        }
        if (r == 0)
            break;
        got += (size_t)r;
    }
    close(fd);
    if (got != size) {
        ismpc_errmsg(err, errlen, "%s: read error: the file shrank while read", path);
        free(text);
        return NULL;
    }
    return as_text(path, text, got, err, errlen);
}
