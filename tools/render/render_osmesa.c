/*
 * The OSMesa backend of render.h: Mesa's software rasteriser drawing into a malloc'd buffer.
 *
 * Link with -lOSMesa -lGLU (never libGL/libOpenGL before OSMesa: the gl* calls would resolve to
 * glvnd's dispatch, which has no current context, and every image would be blank). OSMesa's
 * buffer is bottom-up (OSMESA_Y_UP); render_read_rgba() returns it top-down.
 */
#include "render.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <GL/osmesa.h>
#include <GL/gl.h>

struct render_surface {
    OSMesaContext ctx;
    unsigned char *buffer;  /* gl_width * gl_height * 4, bottom row first */
    int width, height;      /* the image */
    int supersample;
    int gl_width, gl_height;
    char renderer[128];
};

static void set_err(char *err, size_t errlen, const char *msg)
{
    if (err && errlen)
        snprintf(err, errlen, "%s", msg);
}

/* The same scene must give the same pixels: llvmpipe on one thread (its tiling and LLVM code
 * paths are otherwise picked per machine and thread count). The user's settings win. */
static void pin_rasteriser(void)
{
    setenv("GALLIUM_DRIVER", "llvmpipe", 0);
    setenv("LP_NUM_THREADS", "1", 0);
}

int render_begin(int width, int height, int supersample, render_surface_t **out, char *err,
                 size_t errlen)
{
    render_surface_t *s;
    const GLubyte *name;
    GLint max_w = 0, max_h = 0;
    *out = NULL;
    if (width < 1 || height < 1 || width > RENDER_MAX_SIZE || height > RENDER_MAX_SIZE) {
        if (err && errlen)
            snprintf(err, errlen, "image size %dx%d outside 1x1..%dx%d", width, height,
                     RENDER_MAX_SIZE, RENDER_MAX_SIZE);
        return -1;
    }
    if (supersample < 1 || supersample > RENDER_MAX_SUPERSAMPLE) {
        if (err && errlen)
            snprintf(err, errlen, "supersampling factor %d outside 1..%d", supersample,
                     RENDER_MAX_SUPERSAMPLE);
        return -1;
    }
    s = calloc(1, sizeof *s);
    if (!s) {
        set_err(err, errlen, "out of memory");
        return -1;
    }
    s->width = width;
    s->height = height;
    s->supersample = supersample;
    s->gl_width = width * supersample;
    s->gl_height = height * supersample;
    pin_rasteriser();
    s->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL);
    if (!s->ctx) {
        set_err(err, errlen, "OSMesaCreateContextExt failed (no software GL: is libosmesa6 "
                             "installed and GALLIUM_DRIVER a valid driver?)");
        free(s);
        return -1;
    }
    s->buffer = malloc((size_t)s->gl_width * (size_t)s->gl_height * 4);
    if (!s->buffer) {
        set_err(err, errlen, "out of memory for the frame buffer");
        render_end(s);
        return -1;
    }
    if (!OSMesaMakeCurrent(s->ctx, s->buffer, GL_UNSIGNED_BYTE, s->gl_width, s->gl_height)) {
        if (err && errlen)
            snprintf(err, errlen, "OSMesaMakeCurrent failed for %dx%d", s->gl_width, s->gl_height);
        render_end(s);
        return -1;
    }
    OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_w);
    OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_h);
    if (s->gl_width > max_w || s->gl_height > max_h) {
        if (err && errlen)
            snprintf(err, errlen, "drawing size %dx%d larger than OSMesa's %dx%d (reduce --size)",
                     s->gl_width, s->gl_height, (int)max_w, (int)max_h);
        render_end(s);
        return -1;
    }
    /* NULL here means the gl* symbols are not OSMesa's (libGL linked first) */
    name = glGetString(GL_RENDERER);
    if (!name) {
        set_err(err, errlen, "glGetString(GL_RENDERER) is NULL: GL calls do not reach OSMesa "
                             "(the program is linked with libGL before libOSMesa)");
        render_end(s);
        return -1;
    }
    snprintf(s->renderer, sizeof s->renderer, "%s", (const char *)name);
    glViewport(0, 0, s->gl_width, s->gl_height);
    *out = s;
    return 0;
}

void render_gl_size(const render_surface_t *s, int *gl_width, int *gl_height)
{
    *gl_width = s->gl_width;
    *gl_height = s->gl_height;
}

int render_supersample(const render_surface_t *s)
{
    return s->supersample;
}

int render_read_rgba(render_surface_t *s, unsigned char *rgba, char *err, size_t errlen)
{
    const int n = s->supersample, area = n * n;
    const size_t gl_stride = (size_t)s->gl_width * 4;
    int x, y, c, i, j;
    GLenum e;
    glFinish();
    e = glGetError();
    if (e != GL_NO_ERROR) {
        if (err && errlen)
            snprintf(err, errlen, "GL error 0x%04x while drawing", (unsigned)e);
        return -1;
    }
    for (y = 0; y < s->height; y++) {
        /* image row y (top = 0) covers GL rows counted from the top: y*n .. y*n + n-1 */
        unsigned char *dst = rgba + (size_t)y * (size_t)s->width * 4;
        for (x = 0; x < s->width; x++) {
            for (c = 0; c < 3; c++) {
                unsigned sum = 0;
                for (j = 0; j < n; j++) {
                    const int gl_row = s->gl_height - 1 - (y * n + j);
                    const unsigned char *src = s->buffer + (size_t)gl_row * gl_stride;
                    for (i = 0; i < n; i++)
                        sum += src[(size_t)(x * n + i) * 4 + (size_t)c];
                }
                dst[x * 4 + c] = (unsigned char)((sum + (unsigned)area / 2) / (unsigned)area);
            }
            dst[x * 4 + 3] = 255;
        }
    }
    return 0;
}

const char *render_renderer(const render_surface_t *s)
{
    return s->renderer;
}

void render_end(render_surface_t *s)
{
    if (!s)
        return;
    if (s->ctx)
        OSMesaDestroyContext(s->ctx);
    free(s->buffer);
    free(s);
}
