/* offscreen.c — see offscreen.h. */
#define _GNU_SOURCE /* dl_iterate_phdr, RTLD_NODELETE */
#include "offscreen.h"

#include <dlfcn.h>
#include <link.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void make_target(GLuint rb, int samples, GLenum format, int w, int h)
{
    glBindRenderbuffer(GL_RENDERBUFFER, rb);
    if (samples > 0)
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, w, h);
    else
        glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
}

/* Mesa's DRI driver keeps some allocations reachable only from its own globals. When
 * eglTerminate unloads it, leak checkers (LeakSanitizer in our sanitizer build) see them as
 * leaks in an unknown module, which no suppression can name. Pinning the loaded driver
 * (RTLD_NODELETE) keeps it, and so them, in place until exit; it costs nothing else. */
static int pin_dri_driver(struct dl_phdr_info *info, size_t size, void *user)
{
    (void)size;
    (void)user;
    const char *name = info->dlpi_name;
    size_t n = name ? strlen(name) : 0;
    if (n > 7 && strcmp(name + n - 7, "_dri.so") == 0) {
        void *h = dlopen(name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
        if (h)
            dlclose(h); /* drops our reference; NODELETE keeps the module */
    }
    return 0;
}

int offscreen_create(offscreen *o, const offscreen_desc *desc, char *err, size_t err_size)
{
    memset(o, 0, sizeof *o);
    o->desc = *desc;
    if (!epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless")) {
        snprintf(err, err_size, "EGL: the surfaceless platform (EGL_MESA_platform_surfaceless) "
                                "is not available");
        return -1;
    }
    o->display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    EGLint major = 0, minor = 0;
    if (o->display == EGL_NO_DISPLAY || !eglInitialize(o->display, &major, &minor)) {
        snprintf(err, err_size, "EGL: cannot initialise the surfaceless display (0x%x)",
                 (unsigned)eglGetError());
        return -1;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
        snprintf(err, err_size, "EGL: no desktop OpenGL");
        offscreen_destroy(o);
        return -1;
    }
    static const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                     EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    o->context = eglCreateContext(o->display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
    if (o->context == EGL_NO_CONTEXT ||
        !eglMakeCurrent(o->display, EGL_NO_SURFACE, EGL_NO_SURFACE, o->context)) {
        snprintf(err, err_size, "EGL: cannot create an OpenGL 3.3 core context (0x%x)",
                 (unsigned)eglGetError());
        offscreen_destroy(o);
        return -1;
    }
    dl_iterate_phdr(pin_dri_driver, NULL);
    int w = desc->width, h = desc->height, s = desc->samples;
    GLenum cf = desc->linear_float ? GL_RGBA16F : GL_SRGB8_ALPHA8;
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (s > max_samples) {
        snprintf(err, err_size, "GL: %d samples asked, the driver offers %d", s, max_samples);
        offscreen_destroy(o);
        return -1;
    }
    glGenFramebuffers(1, &o->fbo);
    glGenRenderbuffers(1, &o->color);
    glGenRenderbuffers(1, &o->depth);
    make_target(o->color, s, cf, w, h);
    make_target(o->depth, s, GL_DEPTH_COMPONENT24, w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, o->fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, o->color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, o->depth);
    GLenum st = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (st == GL_FRAMEBUFFER_COMPLETE && s > 0) {
        glGenFramebuffers(1, &o->resolve_fbo);
        glGenRenderbuffers(1, &o->resolve_rb);
        make_target(o->resolve_rb, 0, cf, w, h);
        glBindFramebuffer(GL_FRAMEBUFFER, o->resolve_fbo);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                  o->resolve_rb);
        st = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    }
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    if (st != GL_FRAMEBUFFER_COMPLETE) {
        snprintf(err, err_size, "GL: the framebuffer is incomplete (0x%x)", (unsigned)st);
        offscreen_destroy(o);
        return -1;
    }
    offscreen_begin(o);
    return 0;
}

void offscreen_begin(const offscreen *o)
{
    glBindFramebuffer(GL_FRAMEBUFFER, o->fbo);
    glViewport(0, 0, o->desc.width, o->desc.height);
    if (o->desc.linear_float)
        glDisable(GL_FRAMEBUFFER_SRGB);
    else
        glEnable(GL_FRAMEBUFFER_SRGB);
}

static void read_pixels(const offscreen *o, GLenum type, void *out, size_t texel)
{
    int w = o->desc.width, h = o->desc.height;
    GLuint src = o->fbo;
    if (o->resolve_fbo) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, o->fbo);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, o->resolve_fbo);
        glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        src = o->resolve_fbo;
    }
    glBindFramebuffer(GL_READ_FRAMEBUFFER, src);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, type, out);
    /* GL's row 0 is the bottom one; pictures start at the top. */
    size_t row = (size_t)w * texel;
    unsigned char *p = out, *tmp = malloc(row);
    for (int y = 0; tmp && y < h / 2; y++) {
        memcpy(tmp, p + (size_t)y * row, row);
        memcpy(p + (size_t)y * row, p + (size_t)(h - 1 - y) * row, row);
        memcpy(p + (size_t)(h - 1 - y) * row, tmp, row);
    }
    free(tmp);
    offscreen_begin(o);
}

void offscreen_read_rgba8(const offscreen *o, uint8_t *out)
{
    read_pixels(o, GL_UNSIGNED_BYTE, out, 4);
}

void offscreen_read_float(const offscreen *o, float *out)
{
    read_pixels(o, GL_FLOAT, out, 4 * sizeof(float));
}

void offscreen_destroy(offscreen *o)
{
    if (o->context != EGL_NO_CONTEXT && o->context) {
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        GLuint fbos[2] = {o->fbo, o->resolve_fbo}, rbs[3] = {o->color, o->depth, o->resolve_rb};
        glDeleteFramebuffers(2, fbos);
        glDeleteRenderbuffers(3, rbs);
        eglMakeCurrent(o->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(o->display, o->context);
    }
    if (o->display != EGL_NO_DISPLAY && o->display)
        eglTerminate(o->display);
    memset(o, 0, sizeof *o);
}
