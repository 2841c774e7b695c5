/* window.c — furview's window (GLFW): orbit, zoom, spin, shell count and toggles; a skinned
 * asset plays its clips (C / Shift+C: next / previous clip, P: pause). */
#include "view.h"

#include <epoxy/gl.h>
#include <GLFW/glfw3.h>
#include <math.h>
#include <string.h>

typedef struct window_state {
    view_options opt;      /* the command line: R resets to it */
    view_camera cam, cam0;
    furrt_draw_desc draw;
    int spinning;
    float angle;
    int dragging;
    double last_x, last_y;
    /* motion: T turns the object up at TURN_ACCEL to TURN_RATE and brakes it again */
    int motion_on, gravity_on, wind_on, turning;
    float rate; /* deg/s now */
    view_player *player;
} window_state;

enum { TURN_RATE = 180, TURN_ACCEL = 360 };
static const float window_wind[3] = {6.0f, 0.0f, 2.0f};

static void on_key(GLFWwindow *w, int key, int scancode, int action, int mods)
{
    (void)scancode;
    if (action != GLFW_PRESS && action != GLFW_REPEAT)
        return;
    window_state *s = glfwGetWindowUserPointer(w);
    uint32_t n = s->draw.shell_count ? s->draw.shell_count : FURRT_DEFAULT_SHELLS;
    switch (key) {
    case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(w, GLFW_TRUE); break;
    case GLFW_KEY_SPACE: s->spinning = !s->spinning; break;
    case GLFW_KEY_UP: s->draw.shell_count = n * 2 > FURRT_MAX_SHELLS ? FURRT_MAX_SHELLS : n * 2; break;
    case GLFW_KEY_DOWN: s->draw.shell_count = n / 2 ? n / 2 : 1; break;
    case GLFW_KEY_F: s->draw.disable_fins = !s->draw.disable_fins; break;
    case GLFW_KEY_S: s->draw.disable_shells = !s->draw.disable_shells; break;
    case GLFW_KEY_B: s->draw.disable_base = !s->draw.disable_base; break;
    case GLFW_KEY_T: s->turning = !s->turning; break;
    case GLFW_KEY_G: s->gravity_on = !s->gravity_on; break;
    case GLFW_KEY_W: s->wind_on = !s->wind_on; break;
    case GLFW_KEY_M: s->motion_on = !s->motion_on; break;
    case GLFW_KEY_C: view_player_next(s->player, mods & GLFW_MOD_SHIFT ? -1 : 1); break;
    case GLFW_KEY_P: s->player->paused = !s->player->paused; break;
    case GLFW_KEY_R:
        s->cam = s->cam0;
        s->draw = s->opt.draw;
        s->angle = 0.0f;
        s->spinning = 0;
        s->turning = 0;
        s->rate = 0.0f;
        break;
    default: break;
    }
}

static void on_button(GLFWwindow *w, int button, int action, int mods)
{
    (void)mods;
    window_state *s = glfwGetWindowUserPointer(w);
    if (button == GLFW_MOUSE_BUTTON_LEFT) {
        s->dragging = action == GLFW_PRESS;
        glfwGetCursorPos(w, &s->last_x, &s->last_y);
    }
}

static void on_cursor(GLFWwindow *w, double x, double y)
{
    window_state *s = glfwGetWindowUserPointer(w);
    if (!s->dragging)
        return;
    s->cam.yaw -= (float)(x - s->last_x) * 0.4f;
    s->cam.pitch += (float)(y - s->last_y) * 0.4f;
    s->cam.pitch = s->cam.pitch > 89.0f ? 89.0f : s->cam.pitch < -89.0f ? -89.0f : s->cam.pitch;
    s->last_x = x;
    s->last_y = y;
}

static void on_scroll(GLFWwindow *w, double dx, double dy)
{
    (void)dx;
    window_state *s = glfwGetWindowUserPointer(w);
    s->cam.distance *= powf(0.9f, (float)dy);
}

int view_window(const view_options *opt)
{
    if (!glfwInit()) {
        fprintf(stderr, "furview: no display (GLFW cannot start); use --headless\n");
        return EXIT_FAIL;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_TRUE);
    glfwWindowHint(GLFW_SAMPLES, opt->samples ? opt->samples : 4);
    GLFWwindow *win = glfwCreateWindow(opt->width, opt->height, "furview", NULL, NULL);
    if (!win) {
        fprintf(stderr, "furview: cannot open an OpenGL 3.3 core window\n");
        glfwTerminate();
        return EXIT_FAIL;
    }
    glfwMakeContextCurrent(win);
    glfwSwapInterval(0); /* the title shows real frame rates */

    int rc = EXIT_FAIL;
    furrt *rt = NULL;
    furrt_asset *asset = NULL;
    furrt_motion *motion = NULL;
    furrt_error err;
    view_scene sc;
    int sr = view_scene_open(&sc, opt, opt->quiet, &err);
    rt = sc.rt;
    asset = sc.asset;
    if (sr) {
        rc = sr;
        goto done;
    }
    if (view_player_pose(&sc.player, 0.0))
        goto done;
    window_state s;
    memset(&s, 0, sizeof s);
    s.player = &sc.player;
    s.opt = *opt;
    s.cam = sc.cam;
    s.cam0 = s.cam;
    s.draw = opt->draw;
    s.motion_on = opt->motion.enabled;
    s.gravity_on = !opt->motion.params.no_gravity;
    s.wind_on = 1;
    if (furrt_motion_create(rt, asset,
                            &(furrt_motion_desc){.resolution = opt->motion.resolution}, &motion,
                            &err))
        goto done;
    glfwSetWindowUserPointer(win, &s);
    glfwSetKeyCallback(win, on_key);
    glfwSetMouseButtonCallback(win, on_button);
    glfwSetCursorPosCallback(win, on_cursor);
    glfwSetScrollCallback(win, on_scroll);

    const char *name = strrchr(opt->asset, '/');
    name = name ? name + 1 : opt->asset;
    double last = glfwGetTime(), title_time = last;
    int frames = 0;
    rc = EXIT_OK;
    while (!glfwWindowShouldClose(win)) {
        double now = glfwGetTime();
        float dt = (float)(now - last);
        dt = dt > 0.0f ? dt : 1e-4f;
        if (s.spinning)
            s.angle += dt * 45.0f; /* degrees per second */
        float target = s.turning ? (float)TURN_RATE : 0.0f, r0 = s.rate;
        float dr = TURN_ACCEL * dt;
        s.rate = s.rate < target ? fminf(s.rate + dr, target) : fmaxf(s.rate - dr, target);
        s.angle += 0.5f * (r0 + s.rate) * dt;
        last = now;
        int fw, fh;
        glfwGetFramebufferSize(win, &fw, &fh);
        glViewport(0, 0, fw, fh);
        glEnable(GL_FRAMEBUFFER_SRGB);
        glClearColor(opt->background[0], opt->background[1], opt->background[2], 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        furrt_draw_desc d = s.draw;
        view_camera_matrices(&s.cam, fh > 0 ? (float)fw / (float)fh : 1.0f, d.view, d.proj);
        view_model_matrix(opt, s.angle, d.model);
        d.viewport_height = (uint32_t)fh;
        if (view_player_pose(&sc.player, dt)) {
            rc = EXIT_FAIL;
            break;
        }
        d.skin = sc.player.skin;
        if (s.motion_on) {
            furrt_motion_step_desc sd = {.dt = dt, .params = opt->motion.params,
                                         .skin = sc.player.skin};
            memcpy(sd.model, d.model, sizeof sd.model);
            sd.params.no_gravity = !s.gravity_on;
            if (!s.wind_on)
                memset(sd.params.wind, 0, sizeof sd.params.wind);
            else if (sd.params.wind[0] == 0.0f && sd.params.wind[1] == 0.0f &&
                     sd.params.wind[2] == 0.0f) {
                memcpy(sd.params.wind, window_wind, sizeof window_wind);
                sd.params.wind_gust = sd.params.wind_gust > 0.0f ? sd.params.wind_gust : 0.6f;
            }
            if (furrt_motion_step(rt, motion, &sd, &err)) {
                rc = EXIT_FAIL;
                break;
            }
            d.motion = motion;
        } else {
            d.motion = NULL;
        }
        furrt_draw_stats stats;
        if (furrt_draw(rt, asset, &d, &stats)) {
            rc = EXIT_FAIL;
            break;
        }
        glfwSwapBuffers(win);
        glfwPollEvents();
        frames++;
        if (now - title_time >= 0.5) {
            char title[256];
            char motion_text[96] = "no motion", clip_text[96] = "";
            if (sc.player.skin) {
                int len;
                const char *cn = view_player_clip_name(&sc.player, &len);
                snprintf(clip_text, sizeof clip_text, " - clip %.*s%s", len > 40 ? 40 : len, cn,
                         sc.player.paused ? " (paused)" : "");
            }
            if (s.motion_on)
                snprintf(motion_text, sizeof motion_text, "turn %.0f deg/s, gravity %s, wind %s",
                         (double)s.rate, s.gravity_on ? "on" : "off", s.wind_on ? "on" : "off");
            snprintf(title, sizeof title, "furview - %s%s - %u shells%s - %s - %.0f fps", name,
                     clip_text, stats.shells, stats.fins ? " + fins" : "", motion_text,
                     (double)frames / (now - title_time));
            glfwSetWindowTitle(win, title);
            title_time = now;
            frames = 0;
        }
    }
done:
    furrt_motion_destroy(rt, motion);
    view_scene_close(&sc);
    glfwDestroyWindow(win);
    glfwTerminate();
    return rc;
}
