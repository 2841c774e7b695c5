/* offscreen.h — a headless OpenGL 3.3 core context (EGL, Mesa's surfaceless platform) and a
 * framebuffer to draw into and read back. Used by furview --headless and the render tests. */
#ifndef FURVIEW_OFFSCREEN_H
#define FURVIEW_OFFSCREEN_H

#include <epoxy/egl.h> /* not <EGL/egl.h>: it clashes with epoxy's */
#include <epoxy/gl.h>
#include <stddef.h>
#include <stdint.h>

typedef struct offscreen_desc {
    int width, height;
    int samples;      /* 0: single-sampled; otherwise an MSAA target resolved on read */
    int linear_float; /* RGBA16F colour (linear values, for measuring) instead of sRGB8_ALPHA8 */
} offscreen_desc;

typedef struct offscreen {
    EGLDisplay display;
    EGLContext context;
    offscreen_desc desc;
    GLuint fbo, color, depth;      /* the target (multisampled when samples > 0) */
    GLuint resolve_fbo, resolve_rb; /* single-sampled copy for reading */
} offscreen;

/* Creates the context, makes it current and creates the framebuffer. 0 or -1 with err. */
int offscreen_create(offscreen *o, const offscreen_desc *desc, char *err, size_t err_size);
/* Binds the framebuffer, sets the viewport and (sRGB targets) GL_FRAMEBUFFER_SRGB. */
void offscreen_begin(const offscreen *o);
/* Reads the picture, top row first: RGBA8 (sRGB-encoded for sRGB targets). */
void offscreen_read_rgba8(const offscreen *o, uint8_t *out);
/* Reads the picture, top row first, as float RGBA (linear for linear_float targets). */
void offscreen_read_float(const offscreen *o, float *out);
void offscreen_destroy(offscreen *o);

#endif
