/**
 * @file render.h
 * @brief The off-screen rendering surface behind ismpc-render: a GL 1.x compatibility context on
 *        an image in memory, and nothing else.
 *
 * Between render_begin() and render_end() a legacy (compatibility profile) GL context is current
 * on the calling thread; the scene draws into it with GL 1.x and GLU calls only, so that any
 * backend giving such a context can replace this one. render_osmesa.c is the OSMesa backend
 * (Mesa < 25.1); an EGL surfaceless backend (EGL_PLATFORM_SURFACELESS_MESA, a pbuffer,
 * eglBindAPI(EGL_OPENGL_API)) implements the same five calls.
 *
 * The GL framebuffer may be larger than the image (supersampling): draw into render_gl_size()
 * pixels, render_read_rgba() box-filters it down to the image size. Line widths and point sizes
 * scale with render_supersample().
 *
 * The backend pins a deterministic software rasteriser where it can (OSMesa: GALLIUM_DRIVER =
 * llvmpipe and LP_NUM_THREADS = 1 unless the environment sets them), so that the same scene gives
 * the same image on the same machine. Different Mesa versions differ by a few grey levels.
 *
 * Return values: 0 ok, -1 error with the reason in err. Not thread-safe: one surface per thread.
 */
#ifndef ISMPC_RENDER_H
#define ISMPC_RENDER_H

#include <stddef.h>

#define RENDER_MAX_SIZE 4096   /**< pixels, largest image width or height */
#define RENDER_MAX_SUPERSAMPLE 4

typedef struct render_surface render_surface_t;

/**
 * Create the context and an image of @p width x @p height pixels (1..RENDER_MAX_SIZE), drawn at
 * @p supersample (1..RENDER_MAX_SUPERSAMPLE) times that size in each direction, and make it
 * current.
 * @param[out] out  the surface (render_end() it)
 * @param[out] err  what failed (may be NULL)
 */
int render_begin(int width, int height, int supersample, render_surface_t **out, char *err,
                 size_t errlen);

/** The GL framebuffer size in pixels (image size times the supersampling factor). */
void render_gl_size(const render_surface_t *s, int *gl_width, int *gl_height);

/** @return the supersampling factor (GL pixels per image pixel, in each direction). */
int render_supersample(const render_surface_t *s);

/**
 * Finish drawing and copy the image out.
 * @param[out] rgba  [width * height * 4] bytes, 8-bit RGBA, top row first (alpha 255)
 */
int render_read_rgba(render_surface_t *s, unsigned char *rgba, char *err, size_t errlen);

/** @return GL_RENDERER of the current context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)". */
const char *render_renderer(const render_surface_t *s);

/** Release the context and the image (NULL is fine). */
void render_end(render_surface_t *s);

#endif
