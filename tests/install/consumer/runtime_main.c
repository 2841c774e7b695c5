/* A game built against the installed runtime: an EGL surfaceless OpenGL 3.3 core context, one
 * asset (argv[1], baked by the installed furbake), one motion step and one frame drawn into a
 * framebuffer; prints how many pixels the fur covers. */
#define _GNU_SOURCE /* dl_iterate_phdr, RTLD_NODELETE */
#include <dlfcn.h>
#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <furrt/furrt.h>
#include <link.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Mesa's DRI driver keeps allocations reachable only from its own globals; unloaded at exit,
 * LeakSanitizer would see them as leaks. Keep it loaded (as tools/furview/offscreen.c does). */
static int pin_dri_driver(struct dl_phdr_info *info, size_t size, void *user)
{
    (void)size;
    (void)user;
    size_t n = info->dlpi_name ? strlen(info->dlpi_name) : 0;
    if (n > 7 && strcmp(info->dlpi_name + n - 7, "_dri.so") == 0) {
        void *h = dlopen(info->dlpi_name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
        if (h)
            dlclose(h);
    }
    return 0;
}

enum { S = 64 };

int main(int argc, char **argv)
{
    if (argc < 2)
        return 2;
    EGLDisplay dpy = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, NULL, NULL) || !eglBindAPI(EGL_OPENGL_API))
        return 3;
    const EGLint ctx_attr[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_NONE};
    EGLContext ctx = eglCreateContext(dpy, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, ctx_attr);
    if (ctx == EGL_NO_CONTEXT || !eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx))
        return 3;
    dl_iterate_phdr(pin_dri_driver, NULL);
    GLuint fbo, rb[2];
    glGenFramebuffers(1, &fbo);
    glGenRenderbuffers(2, rb);
    glBindRenderbuffer(GL_RENDERBUFFER, rb[0]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, S, S);
    glBindRenderbuffer(GL_RENDERBUFFER, rb[1]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, S, S);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb[0]);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb[1]);
    glViewport(0, 0, S, S);

    furrt *rt = NULL;
    furrt_asset *a = NULL;
    furrt_motion *m = NULL;
    furrt_error err;
    if (furrt_create(NULL, &rt, &err) ||
        furrt_asset_load(rt, &(furrt_asset_desc){.path = argv[1]}, &a, &err) ||
        furrt_motion_create(rt, a, &(furrt_motion_desc){.resolution = 32}, &m, &err) ||
        furrt_motion_step(rt, m, &(furrt_motion_step_desc){.dt = 1.0f / 60.0f}, &err)) {
        fprintf(stderr, "consumer: %s\n", err.message);
        return 1;
    }
    /* orthographic, looking down -z at the unit sphere */
    furrt_draw_desc d = {.view = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -5, 1},
                         .proj = {0.7f, 0, 0, 0, 0, 0.7f, 0, 0, 0, 0, -0.2f, 0, 0, 0, -1, 1},
                         .motion = m};
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (furrt_draw(rt, a, &d, NULL))
        return 1;
    static unsigned char px[S * S * 4];
    glReadPixels(0, 0, S, S, GL_RGBA, GL_UNSIGNED_BYTE, px);
    int covered = 0;
    for (int i = 0; i < S * S; i++)
        covered += px[4 * i + 3] > 128;
    printf("runtime: covered %d of %d\n", covered, S * S);
    furrt_motion_destroy(rt, m);
    furrt_asset_destroy(rt, a);
    furrt_destroy(rt);
    eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(dpy, ctx);
    eglTerminate(dpy);
    return 0;
}
