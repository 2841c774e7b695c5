/* test_untrusted.c — hostile assets, each made here in a private folder:
 * references that leave the asset's folder (glTF buffer and image URIs, OBJ
 * mtllib and map_Kd; "..", percent-encoding, absolute paths, schemes,
 * symbolic links), files that are not regular (FIFOs, devices, folders),
 * PLY headers and values that made OpenMesh allocate without bound, glTF
 * integers tinygltf would wrap, and the libraries' own stderr output.
 *
 * Layout: ROOT/asset/ holds the mesh, ROOT/outside/ a "secret" that would
 * import as a valid triangle if it were read. */
#define _DEFAULT_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bake/bake.h"
#include "bake/image.h"

static char root[PATH_MAX], asset[PATH_MAX + 16], outside[PATH_MAX + 16];

/* One triangle, 9 floats: what a "secret" file holds. */
static const float tri[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};

static void on_alarm(int sig)
{
    (void)sig;
    static const char msg[] = "test_untrusted: an import blocked or ran away (a FIFO opened, an unbounded read?)\n";
    if (write(2, msg, sizeof msg - 1) < 0) {
    }
    _exit(1);
}

static void put(const char *dir, const char *name, const void *data, size_t n)
{
    char path[PATH_MAX * 2];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, n, f), n);
    fclose(f);
}

static void put_text(const char *dir, const char *name, const char *text)
{
    put(dir, name, text, strlen(text));
}

static const char *in_asset(const char *name)
{
    static char p[PATH_MAX * 2];
    snprintf(p, sizeof p, "%s/%s", asset, name);
    return p;
}

static int setup(void **state)
{
    (void)state;
    snprintf(root, sizeof root, "%s/furbake-untrusted-XXXXXX",
             getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    if (!mkdtemp(root))
        return -1;
    snprintf(asset, sizeof asset, "%s/asset", root);
    snprintf(outside, sizeof outside, "%s/outside", root);
    if (mkdir(asset, 0700) || mkdir(outside, 0700))
        return -1;
    signal(SIGALRM, on_alarm);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[PATH_MAX + 32];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", root);
    return system(cmd) == 0 ? 0 : -1;
}

/* Imports path (desc may be NULL); alarm() guards against a blocking open. */
static bake_result import(const char *path, const bake_import_desc *desc, bake_mesh **m,
                          bake_error *e)
{
    memset(e, 0, sizeof *e);
    alarm(60);
    bake_result r = bake_import(path, desc, m, e);
    alarm(0);
    printf("  %s -> %s: %s\n", strrchr(path, '/') + 1, bake_result_name(r),
           r == BAKE_OK ? "" : e->message);
    return r;
}

static void fails(const char *path, const bake_import_desc *desc, bake_result want,
                  const char *w1, const char *w2)
{
    bake_mesh *m = NULL;
    bake_error e;
    bake_result r = import(path, desc, &m, &e);
    assert_int_equal(r, want);
    assert_null(m);
    if (w1)
        assert_non_null(strstr(e.message, w1));
    if (w2)
        assert_non_null(strstr(e.message, w2));
}

static bake_mesh *ok(const char *path, const bake_import_desc *desc)
{
    bake_mesh *m = NULL;
    bake_error e;
    bake_result r = import(path, desc, &m, &e);
    if (r != BAKE_OK)
        fail_msg("%s: %s", bake_result_name(r), e.message);
    return m;
}

/* Runs the import with stderr going to a file; returns what was printed. */
static char *import_capturing_stderr(const char *path, bake_result *r)
{
    char cap[PATH_MAX * 2];
    snprintf(cap, sizeof cap, "%s/stderr.txt", root);
    fflush(stderr);
    int saved = dup(2), fd = open(cap, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    assert_true(saved >= 0 && fd >= 0);
    dup2(fd, 2);
    close(fd);
    bake_mesh *m = NULL;
    bake_error e;
    alarm(60);
    *r = bake_import(path, NULL, &m, &e);
    alarm(0);
    bake_mesh_free(m);
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    static char text[4096];
    FILE *f = fopen(cap, "rb");
    size_t n = f ? fread(text, 1, sizeof text - 1, f) : 0;
    if (f)
        fclose(f);
    text[n] = 0;
    return text;
}

/* ---- glTF ---------------------------------------------------------------- */

/* A .gltf whose one triangle is in buffer uri (36 bytes); with image_uri, a
 * base colour texture too. */
static const char *gltf(const char *name, const char *buffer_uri, const char *image_uri)
{
    char json[4096];
    char img[1024] = "";
    if (image_uri)
        snprintf(img, sizeof img,
                 ",\"materials\":[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0}}}],"
                 "\"textures\":[{\"source\":0}],\"images\":[{\"uri\":\"%s\"}]",
                 image_uri);
    snprintf(json, sizeof json,
             "{\"asset\":{\"version\":\"2.0\"},"
             "\"buffers\":[{\"uri\":\"%s\",\"byteLength\":36}],"
             "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}],"
             "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,"
             "\"type\":\"VEC3\",\"min\":[0,0,0],\"max\":[1,1,0]}],"
             "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}%s}]}]%s}",
             buffer_uri, image_uri ? ",\"material\":0" : "", img);
    put_text(asset, name, json);
    return in_asset(name);
}

static void test_gltf_buffer_outside(void **state)
{
    (void)state;
    put(outside, "secret.bin", tri, sizeof tri);
    put(asset, "ok.bin", tri, sizeof tri);
    bake_mesh *m = ok(gltf("ok.gltf", "ok.bin", NULL), NULL);
    assert_int_equal(m->triangle_count, 1);
    bake_mesh_free(m);

    fails(gltf("up.gltf", "../outside/secret.bin", NULL), NULL, BAKE_ERR_DATA,
          "\"../outside/secret.bin\"", "leads outside the asset's folder");
    fails(gltf("up2.gltf", "../outside/nothing.bin", NULL), NULL, BAKE_ERR_DATA,
          "\"../outside/nothing.bin\"", "leads outside the asset's folder");
    fails(gltf("enc.gltf", "%2e%2e/outside/secret.bin", NULL), NULL, BAKE_ERR_DATA,
          "leads outside", NULL);
    fails(gltf("deep.gltf", "sub/../../outside/secret.bin", NULL), NULL, BAKE_ERR_DATA,
          "leads outside", NULL);
    char abs[PATH_MAX * 2];
    snprintf(abs, sizeof abs, "%s/secret.bin", outside);
    fails(gltf("abs.gltf", abs, NULL), NULL, BAKE_ERR_DATA, "an absolute path", NULL);
    fails(gltf("etc.gltf", "/etc/passwd", NULL), NULL, BAKE_ERR_DATA, "an absolute path", NULL);
    char furl[PATH_MAX * 2 + 8];
    snprintf(furl, sizeof furl, "file://%s", abs);
    fails(gltf("scheme.gltf", furl, NULL), NULL, BAKE_ERR_DATA, "a URI scheme", NULL);
    fails(gltf("http.gltf", "http://example.com/x.bin", NULL), NULL, BAKE_ERR_DATA, "a URI scheme",
          NULL);

    /* a link inside the folder that leads outside: the same words whether
     * its target exists or not, and no length */
    char link[PATH_MAX * 2], target[PATH_MAX * 3];
    snprintf(link, sizeof link, "%s/l1.bin", asset);
    assert_int_equal(symlink(abs, link), 0);
    snprintf(link, sizeof link, "%s/l2.bin", asset);
    snprintf(target, sizeof target, "%s/nothing.bin", outside);
    assert_int_equal(symlink(target, link), 0);
    bake_mesh *m1 = NULL, *m2 = NULL;
    bake_error e1, e2;
    assert_int_equal(import(gltf("l1.gltf", "l1.bin", NULL), NULL, &m1, &e1), BAKE_ERR_DATA);
    assert_int_equal(import(gltf("l2.gltf", "l2.bin", NULL), NULL, &m2, &e2), BAKE_ERR_DATA);
    char *p1 = strstr(e1.message, "l1.bin"), *p2 = strstr(e2.message, "l2.bin");
    assert_non_null(p1);
    assert_non_null(p2);
    assert_string_equal(p1 + 2, p2 + 2);
    assert_null(strstr(e1.message, "36"));
    /* a link to a file inside the folder is fine */
    snprintf(link, sizeof link, "%s/l3.bin", asset);
    assert_int_equal(symlink("ok.bin", link), 0);
    m = ok(gltf("l3.gltf", "l3.bin", NULL), NULL);
    bake_mesh_free(m);
    /* a subfolder linked to the outside is outside too */
    snprintf(link, sizeof link, "%s/lsub", asset);
    assert_int_equal(symlink(outside, link), 0);
    fails(gltf("lsub.gltf", "lsub/secret.bin", NULL), NULL, BAKE_ERR_DATA, "leads outside", NULL);

    /* a sibling folder whose name extends the asset's (ROOT/asset -> ROOT/asset2) is
     * outside: the rule compares whole path components, not a prefix of the string */
    char sibling[PATH_MAX + 32];
    snprintf(sibling, sizeof sibling, "%s2", asset);
    assert_int_equal(mkdir(sibling, 0700), 0);
    put(sibling, "x.bin", tri, sizeof tri);
    fails(gltf("sib.gltf", "../asset2/x.bin", NULL), NULL, BAKE_ERR_DATA, "\"../asset2/x.bin\"",
          "leads outside");
    snprintf(link, sizeof link, "%s/lsib.bin", asset);
    snprintf(target, sizeof target, "%s/x.bin", sibling);
    assert_int_equal(symlink(target, link), 0);
    fails(gltf("lsib.gltf", "lsib.bin", NULL), NULL, BAKE_ERR_DATA, "leads outside", NULL);
    {   /* and an allowed folder does not let in its longer-named sibling either */
        char outside2[PATH_MAX + 32];
        snprintf(outside2, sizeof outside2, "%s2", outside);
        assert_int_equal(mkdir(outside2, 0700), 0);
        put(outside2, "y.bin", tri, sizeof tri);
        const char *allow1[] = {outside};
        bake_import_desc d1 = {0};
        d1.allow_outside = allow1;
        d1.allow_outside_count = 1;
        fails(gltf("sib2.gltf", "../outside2/y.bin", NULL), &d1, BAKE_ERR_DATA, "leads outside", NULL);
    }

    /* a trusted pipeline widens the rule */
    const char *allow[] = {outside};
    bake_import_desc d = {0};
    d.allow_outside = allow;
    d.allow_outside_count = 1;
    m = ok(gltf("up3.gltf", "../outside/secret.bin", NULL), &d);
    assert_int_equal(m->triangle_count, 1);
    bake_mesh_free(m);
    m = ok(gltf("abs2.gltf", abs, NULL), &d);
    bake_mesh_free(m);
    fails(gltf("etc2.gltf", "/etc/passwd", NULL), &d, BAKE_ERR_DATA, "leads outside", NULL);
    /* a folder that is not one is the caller's error */
    const char *bad[] = {"/nonexistent-furbake"};
    d.allow_outside = bad;
    fails(in_asset("ok.gltf"), &d, BAKE_ERR_ARGUMENT, "not a folder", NULL);
}

static void test_gltf_not_regular(void **state)
{
    (void)state;
    put(asset, "ok.bin", tri, sizeof tri);
    char fifo[PATH_MAX * 2];
    snprintf(fifo, sizeof fifo, "%s/fifo.bin", asset);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    fails(gltf("fifo.gltf", "fifo.bin", NULL), NULL, BAKE_ERR_DATA, "\"fifo.bin\" is a FIFO",
          "not a regular file");
    fails(gltf("dot.gltf", ".", NULL), NULL, BAKE_ERR_DATA, "\".\" is a folder", NULL);
    fails(gltf("dot2.gltf", "./", NULL), NULL, BAKE_ERR_DATA, "is a folder", NULL);
    const char *dev[] = {"/dev"};
    bake_import_desc d = {0};
    d.allow_outside = dev;
    d.allow_outside_count = 1;
    fails(gltf("zero.gltf", "/dev/zero", NULL), &d, BAKE_ERR_DATA, "is a device", NULL);
    /* images: the same rule */
    fails(gltf("ifi.gltf", "ok.bin", "fifo.bin"), NULL, BAKE_ERR_DATA, "image 0 uri", "FIFO");
    fails(gltf("izero.gltf", "ok.bin", "/dev/zero"), &d, BAKE_ERR_DATA, "image 0 uri", "device");
    fails(gltf("iabs.gltf", "ok.bin", "/dev/zero"), NULL, BAKE_ERR_DATA, "an absolute path", NULL);
    /* the mesh file itself */
    char mfifo[PATH_MAX * 2];
    snprintf(mfifo, sizeof mfifo, "%s/mesh.gltf", asset);
    assert_int_equal(mkfifo(mfifo, 0600), 0);
    fails(mfifo, NULL, BAKE_ERR_IO, "not a regular file", NULL);
}

static void test_gltf_images(void **state)
{
    (void)state;
    put(asset, "ok.bin", tri, sizeof tri);
    uint8_t px[4 * 4 * 4];
    memset(px, 200, sizeof px);
    bake_error e;
    char png[PATH_MAX * 2];
    snprintf(png, sizeof png, "%s/secret.png", outside);
    assert_int_equal(bake_image_write_png(png, 4, 4, px, &e), BAKE_OK);
    snprintf(png, sizeof png, "%s/in%%20side.png", asset);
    snprintf(png, sizeof png, "%s/in side.png", asset);
    assert_int_equal(bake_image_write_png(png, 4, 4, px, &e), BAKE_OK);

    bake_mesh *m = ok(gltf("img.gltf", "ok.bin", "in%20side.png"), NULL);
    assert_int_equal(m->image_count, 1);
    assert_int_equal(m->images[0].width, 4);
    assert_int_equal(m->file_count, 2); /* the buffer and the image: depfiles */
    bake_mesh_free(m);
    /* missing inside: not the mesh's error, the image stays undecoded */
    m = ok(gltf("img2.gltf", "ok.bin", "missing.png"), NULL);
    assert_int_equal(m->images[0].width, 0);
    bake_mesh_free(m);

    fails(gltf("iup.gltf", "ok.bin", "../outside/secret.png"), NULL, BAKE_ERR_DATA, "image 0 uri",
          "leads outside");
    fails(gltf("ihttp.gltf", "ok.bin", "https://example.com/a.png"), NULL, BAKE_ERR_DATA,
          "a URI scheme", NULL);
    /* not read when images are skipped, but still refused */
    bake_import_desc skip = {.skip_images = 1};
    fails(gltf("iup2.gltf", "ok.bin", "../outside/secret.png"), &skip, BAKE_ERR_DATA,
          "leads outside", NULL);
}

/* A truncated PNG as a data: URI: the image does not decode, the mesh does.
 * The sanitizer build exited non-zero here: OpenImageIO's PNG read callback
 * leaks 31 bytes when libpng longjmps out of a file that ends early
 * (tests/lsan.supp names it); the PNG is now refused before libpng reads it,
 * so neither the leak nor libpng's message happens. */
static void test_gltf_truncated_png_data_uri(void **state)
{
    (void)state;
    /* base64 of a PNG signature, an IHDR chunk for 4x4 RGBA, then nothing */
    const char *b64 = "iVBORw0KGgoAAAANSUhEUgAAAAQAAAAECAYAAACp8Z5+AAAAE0lEQVR4";
    char uri[256];
    snprintf(uri, sizeof uri, "data:image/png;base64,%s", b64);
    put(asset, "ok.bin", tri, sizeof tri);
    bake_result r;
    /* libpng's own "libpng error: ... hit end of file" is not printed */
    assert_string_equal(import_capturing_stderr(gltf("trunc.gltf", "ok.bin", uri), &r), "");
    assert_int_equal(r, BAKE_OK);
    bake_mesh *m = ok(in_asset("trunc.gltf"), NULL);
    assert_int_equal(m->image_count, 1);
    assert_int_equal(m->images[0].width, 0);
    bake_mesh_free(m);
}

/* tinygltf reads these as int: 2^32 wrapped to 0 (a valid accessor). */
static void test_gltf_wrapping_integers(void **state)
{
    (void)state;
#define GLTF_INT_BASE \
        "{\"asset\":{\"version\":\"2.0\"}," \
        "\"buffers\":[{\"uri\":\"data:application/octet-stream;base64," \
        "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA\",\"byteLength\":36}]," \
        "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}]," \
        "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\"," \
        "\"min\":[0,0,0],\"max\":[1,1,0]%s}]," \
        "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":%s}%s}]}]}"
    char json[2048];
    snprintf(json, sizeof json, GLTF_INT_BASE, "", "0", "");
    put_text(asset, "int0.gltf", json);
    bake_mesh *m = ok(in_asset("int0.gltf"), NULL);
    bake_mesh_free(m);

    snprintf(json, sizeof json, GLTF_INT_BASE, "", "4294967296", "");
    put_text(asset, "int1.gltf", json);
    fails(in_asset("int1.gltf"), NULL, BAKE_ERR_DATA, "attributes.POSITION is 4294967296", NULL);
    snprintf(json, sizeof json, GLTF_INT_BASE, "", "2147483648", "");
    put_text(asset, "int2.gltf", json);
    fails(in_asset("int2.gltf"), NULL, BAKE_ERR_DATA, "POSITION is 2147483648", NULL);
    snprintf(json, sizeof json, GLTF_INT_BASE, "", "0", ",\"indices\":4294967296");
    put_text(asset, "int3.gltf", json);
    fails(in_asset("int3.gltf"), NULL, BAKE_ERR_DATA, "primitives[0].indices", NULL);
    snprintf(json, sizeof json, GLTF_INT_BASE, "", "0", ",\"mode\":4294967300");
    put_text(asset, "int4.gltf", json);
    fails(in_asset("int4.gltf"), NULL, BAKE_ERR_DATA, "mode is 4294967300", NULL);
    snprintf(json, sizeof json, GLTF_INT_BASE,
             ",\"sparse\":{\"count\":1,\"indices\":{\"bufferView\":0,\"byteOffset\":4294967296,"
             "\"componentType\":5125},\"values\":{\"bufferView\":0}}",
             "0", "");
    put_text(asset, "int5.gltf", json);
    fails(in_asset("int5.gltf"), NULL, BAKE_ERR_DATA, "sparse.indices.byteOffset is 4294967296",
          NULL);
    snprintf(json, sizeof json, GLTF_INT_BASE, "", "0.5", "");
    put_text(asset, "int6.gltf", json);
    fails(in_asset("int6.gltf"), NULL, BAKE_ERR_DATA, "POSITION is 0.5", NULL);
    snprintf(json, sizeof json, GLTF_INT_BASE, "", "-1", "");
    put_text(asset, "int7.gltf", json);
    fails(in_asset("int7.gltf"), NULL, BAKE_ERR_DATA, "POSITION is -1", NULL);
#undef GLTF_INT_BASE
}

/* ---- OBJ ----------------------------------------------------------------- */

static const char *obj(const char *name, const char *head)
{
    char text[2048];
    snprintf(text, sizeof text, "%sv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                "usemtl m\nf 1/1 2/2 3/3\n",
             head);
    put_text(asset, name, text);
    return in_asset(name);
}

static void test_obj_references(void **state)
{
    (void)state;
    uint8_t px[4 * 4 * 4];
    memset(px, 90, sizeof px);
    bake_error e;
    char png[PATH_MAX * 2];
    snprintf(png, sizeof png, "%s/secret.png", outside);
    assert_int_equal(bake_image_write_png(png, 4, 4, px, &e), BAKE_OK);
    snprintf(png, sizeof png, "%s/tex.png", asset);
    assert_int_equal(bake_image_write_png(png, 4, 4, px, &e), BAKE_OK);
    put_text(outside, "secret.mtl", "newmtl m\nKd 0.25 0.5 0.75\n");
    put_text(asset, "ok.mtl", "newmtl m\nKd 0.25 0.5 0.75\nmap_Kd tex.png\n");

    /* read, and nothing printed by OpenMesh ("Material file ... not found!") */
    bake_result r;
    const char *printed = import_capturing_stderr(obj("ok.obj", "mtllib ok.mtl\n"), &r);
    assert_int_equal(r, BAKE_OK);
    assert_string_equal(printed, "");
    bake_mesh *m = ok(in_asset("ok.obj"), NULL);
    assert_int_equal(m->material_count, 1);
    assert_true(m->materials[0].base_color[1] == 0.5f);
    assert_int_equal(m->image_count, 1);
    assert_int_equal(m->images[0].width, 4);
    bake_mesh_free(m);

    /* a TGA (no magic: told by its name), read from memory like the rest */
    uint8_t tga[18 + 2 * 2 * 3] = {0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 2, 0, 24, 0};
    memset(tga + 18, 77, sizeof tga - 18);
    put(asset, "t.tga", tga, sizeof tga);
    put_text(asset, "tga.mtl", "newmtl m\nmap_Kd t.tga\n");
    m = ok(obj("tga.obj", "mtllib tga.mtl\n"), NULL);
    assert_int_equal(m->images[0].width, 2);
    bake_mesh_free(m);

    fails(obj("up.obj", "mtllib ../outside/secret.mtl\n"), NULL, BAKE_ERR_DATA,
          "mtllib \"../outside/secret.mtl\"", "leads outside");
    fails(obj("back.obj", "mtllib ..\\outside\\secret.mtl\n"), NULL, BAKE_ERR_DATA,
          "leads outside", NULL);
    char abs[PATH_MAX * 4];
    snprintf(abs, sizeof abs, "mtllib %s/secret.mtl\n", outside);
    fails(obj("abs.obj", abs), NULL, BAKE_ERR_DATA, "an absolute path", NULL);
    fails(obj("zero.obj", "mtllib /dev/zero\n"), NULL, BAKE_ERR_DATA, "\"/dev/zero\"",
          "an absolute path");
    const char *dev[] = {"/dev"};
    bake_import_desc d = {0};
    d.allow_outside = dev;
    d.allow_outside_count = 1;
    fails(obj("zero2.obj", "mtllib /dev/zero\n"), &d, BAKE_ERR_DATA, "is a device", NULL);
    char fifo[PATH_MAX * 2];
    snprintf(fifo, sizeof fifo, "%s/f.mtl", asset);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    fails(obj("fifo.obj", "mtllib f.mtl\n"), NULL, BAKE_ERR_DATA, "\"f.mtl\" is a FIFO", NULL);
    /* a missing .mtl inside the folder is no error (defaults) */
    m = ok(obj("nomtl.obj", "mtllib missing.mtl\n"), NULL);
    bake_mesh_free(m);

    /* map_Kd, resolved from the .mtl's folder */
    put_text(asset, "up.mtl", "newmtl m\nmap_Kd ../outside/secret.png\n");
    fails(obj("mapup.obj", "mtllib up.mtl\n"), NULL, BAKE_ERR_DATA, "up.mtl: map_Kd",
          "leads outside");
    snprintf(abs, sizeof abs, "newmtl m\nmap_Kd -s 1 1 1 %s/secret.png\n", outside);
    put_text(asset, "abs.mtl", abs);
    fails(obj("mapabs.obj", "mtllib abs.mtl\n"), NULL, BAKE_ERR_DATA, "an absolute path", NULL);
    put_text(asset, "zero.mtl", "newmtl m\nmap_Kd /dev/zero\n");
    fails(obj("mapzero.obj", "mtllib zero.mtl\n"), &d, BAKE_ERR_DATA, "is a device", NULL);
    snprintf(fifo, sizeof fifo, "%s/f.png", asset);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    put_text(asset, "fifo.mtl", "newmtl m\nmap_Kd f.png\n");
    fails(obj("mapfifo.obj", "mtllib fifo.mtl\n"), NULL, BAKE_ERR_DATA, "is a FIFO", NULL);
    bake_import_desc skip = {.skip_images = 1};
    fails(obj("mapup2.obj", "mtllib up.mtl\n"), &skip, BAKE_ERR_DATA, "leads outside", NULL);
    /* widened: read */
    const char *allow[] = {outside};
    d.allow_outside = allow;
    m = ok(obj("mapup3.obj", "mtllib up.mtl\n"), &d);
    assert_int_equal(m->images[0].width, 4);
    bake_mesh_free(m);
}

static void test_obj_values(void **state)
{
    (void)state;
    put_text(asset, "nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    fails(in_asset("nan.obj"), NULL, BAKE_ERR_FORMAT, "line 1: 'v' value 1 ('nan') is not a number",
          NULL);
    put_text(asset, "zz.obj", "v 0 0 0\nv 1 zz 0\nv 0 1 0\nf 1 2 3\n");
    fails(in_asset("zz.obj"), NULL, BAKE_ERR_FORMAT, "line 2: 'v' value 2", NULL);
    put_text(asset, "vt.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0x10 0\nf 1 2 3\n");
    fails(in_asset("vt.obj"), NULL, BAKE_ERR_FORMAT, "line 4: 'vt'", NULL);
    put_text(asset, "short.obj", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    fails(in_asset("short.obj"), NULL, BAKE_ERR_FORMAT, "line 1: 'v' has 2 values", NULL);
    put_text(asset, "good.obj", "v 0 0 0 # c\nv 1.5e0 -0 +0\nv .0 1. 0\nf 1 2 3\n");
    bake_mesh *m = ok(in_asset("good.obj"), NULL);
    assert_true(m->positions[3] == 1.5f);
    bake_mesh_free(m);
    /* face corners OpenMesh's reader asserted on (found by the fuzzer) */
    put_text(asset, "f1.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf l]b /dev/zero\nf 1 2 3\n");
    fails(in_asset("f1.obj"), NULL, BAKE_ERR_FORMAT, "line 4: face corner 1 ('l]b')", NULL);
    const char *corners[] = {"1 2 0", "1/ 2 3", "1/2/3/4 2 3", "1 2 3x", "1///2 2 3"};
    for (size_t i = 0; i < sizeof corners / sizeof *corners; i++) {
        char text[128];
        snprintf(text, sizeof text, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf %s\n", corners[i]);
        put_text(asset, "f2.obj", text);
        fails(in_asset("f2.obj"), NULL, BAKE_ERR_FORMAT, "line 4: face corner", NULL);
    }
    put_text(asset, "f3.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
                              "f 1/1/1 2/1/1 -1/1/1\n");
    m = ok(in_asset("f3.obj"), NULL);
    assert_int_equal(m->triangle_count, 1);
    bake_mesh_free(m);
    /* lone CR line ends: read as OpenMesh would read LF ones */
    put_text(asset, "cr.obj", "v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3\r");
    m = ok(in_asset("cr.obj"), NULL);
    assert_int_equal(m->triangle_count, 1);
    bake_mesh_free(m);
    /* the mesh file itself as a FIFO */
    char fifo[PATH_MAX * 2];
    snprintf(fifo, sizeof fifo, "%s/fifo.obj", asset);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    fails(fifo, NULL, BAKE_ERR_IO, "not a regular file", NULL);
}

/* ---- PLY ----------------------------------------------------------------- */

#define ply_head "ply\nformat %s 1.0\nelement vertex %s\nproperty float x\n" \
    "property float y\nproperty float z\nelement face %s\n" \
    "property list uchar int vertex_indices\nend_header\n"

static void test_ply_bounded(void **state)
{
    (void)state;
    char text[1024];
    /* 189 bytes that asked OpenMesh for 4294967296 vertices */
    snprintf(text, sizeof text, ply_head, "ascii", "4294967296", "1");
    strcat(text, "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    put_text(asset, "huge.ply", text);
    fails(in_asset("huge.ply"), NULL, BAKE_ERR_FORMAT, "4294967296 vertex elements",
          "more than the");
    snprintf(text, sizeof text, ply_head, "ascii", "3", "4294967295");
    strcat(text, "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    put_text(asset, "hugef.ply", text);
    fails(in_asset("hugef.ply"), NULL, BAKE_ERR_FORMAT, "face elements", NULL);

    /* unparsable values: OpenMesh's ascii reader went on with garbage */
    const char *bad[] = {"nan", "zz", "inf", "0x1p3"};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        snprintf(text, sizeof text, ply_head, "ascii", "3", "1");
        char body[128];
        snprintf(body, sizeof body, "0 0 0\n1 %s 0\n0 1 0\n3 0 1 2\n", bad[i]);
        strcat(text, body);
        put_text(asset, "bad.ply", text);
        char want[64];
        snprintf(want, sizeof want, "'%s' is not a number", bad[i]);
        fails(in_asset("bad.ply"), NULL, BAKE_ERR_FORMAT, "line 11: vertex 1, property y", want);
    }
    snprintf(text, sizeof text, ply_head, "ascii", "3", "1");
    strcat(text, "0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n");
    put_text(asset, "badi.ply", text);
    fails(in_asset("badi.ply"), NULL, BAKE_ERR_FORMAT, "face 0, property vertex_indices",
          "not an integer");
    snprintf(text, sizeof text, ply_head, "ascii", "3", "1");
    strcat(text, "0 0 0\n1 0 0\n0 1 0\n200 0 1 2\n");
    put_text(asset, "badn.ply", text);
    fails(in_asset("badn.ply"), NULL, BAKE_ERR_FORMAT, "list count '200'", NULL);
    snprintf(text, sizeof text, ply_head, "ascii", "3", "1");
    strcat(text, "0 0 0\n1 0 0\n0 1 0\n3 0 1\n");
    put_text(asset, "trunc.ply", text);
    fails(in_asset("trunc.ply"), NULL, BAKE_ERR_FORMAT, "truncated", NULL);
    snprintf(text, sizeof text, ply_head, "ascii", "3", "1");
    strcat(text, "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    put_text(asset, "good.ply", text);
    bake_mesh *m = ok(in_asset("good.ply"), NULL);
    assert_int_equal(m->triangle_count, 1);
    bake_mesh_free(m);

    /* binary: counts and list lengths against the bytes */
    uint8_t bin[512];
    snprintf((char *)bin, sizeof bin, ply_head, "binary_little_endian", "3", "1");
    size_t n = strlen((char *)bin);
    memcpy(bin + n, tri, sizeof tri);
    n += sizeof tri;
    const uint8_t face[13] = {3, 0, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0};
    memcpy(bin + n, face, sizeof face);
    put(asset, "good_bin.ply", bin, n + sizeof face);
    m = ok(in_asset("good_bin.ply"), NULL);
    assert_int_equal(m->triangle_count, 1);
    bake_mesh_free(m);
    bin[n] = 255; /* a list of 255 ints in 12 bytes */
    put(asset, "list_bin.ply", bin, n + sizeof face);
    fails(in_asset("list_bin.ply"), NULL, BAKE_ERR_FORMAT, "truncated", NULL);
    snprintf((char *)bin, sizeof bin, ply_head, "binary_little_endian", "4000000000", "1");
    put_text(asset, "huge_bin.ply", (char *)bin);
    fails(in_asset("huge_bin.ply"), NULL, BAKE_ERR_FORMAT, "more than the", NULL);

    /* header lines OpenMesh's parser looped on (found by the fuzzer) */
    put_text(asset, "loop.ply", "ply\nformat ascii ent vertex 4294967indices\nend_header\n01.0\n"
                                "element vertex 3\nproperty float x\nend_header\n0\n");
    fails(in_asset("loop.ply"), NULL, BAKE_ERR_FORMAT, "line 2: malformed PLY header line", NULL);
    snprintf(text, sizeof text, ply_head, "ascii", "3 7", "1");
    put_text(asset, "el.ply", text);
    fails(in_asset("el.ply"), NULL, BAKE_ERR_FORMAT, "line 3: malformed", NULL);
    put_text(asset, "nov.ply", "ply\nformat ascii 1.0\nelement face 0\n"
                               "property list uchar int vertex_indices\nend_header\n");
    fails(in_asset("nov.ply"), NULL, BAKE_ERR_FORMAT, "first element is not 'vertex'", NULL);
    put_text(asset, "ver.ply", "ply\nformat ascii 2.0\nelement vertex 0\nend_header\n");
    fails(in_asset("ver.ply"), NULL, BAKE_ERR_UNSUPPORTED, "PLY version '2.0'", NULL);
}

/* ---- Draco ---------------------------------------------------------------- */

/* Draco's bitstream (2.2): "DRACO", version 2.2, a mesh (1), edgebreaker (1),
 * flags; the traversal type; varints: encoded vertices, faces; attribute data
 * u8; varints: symbols, split symbols; then data (zeros here). */
static size_t varint(uint8_t *o, uint32_t v)
{
    size_t n = 0;
    do {
        o[n] = (uint8_t)(v & 0x7f);
        v >>= 7;
        o[n] |= v ? 0x80 : 0;
        n++;
    } while (v);
    return n;
}

static size_t drc_edgebreaker(uint8_t *o, int metadata, uint32_t verts, uint32_t faces, uint32_t symbols,
                              size_t pad)
{
    static const uint8_t head[11] = {'D', 'R', 'A', 'C', 'O', 2, 2, 1, 1, 0, 0};
    size_t n = sizeof head;
    memcpy(o, head, n);
    if (metadata) {
        o[10] = 0x80; /* flags 0x8000 */
        /* no attribute metadata; the file's: one entry "a" = 1 byte, one sub-metadata "b" (empty) */
        static const uint8_t md[] = {0, 1, 1, 'a', 1, 42, 1, 1, 'b', 0, 0};
        memcpy(o + n, md, sizeof md);
        n += sizeof md;
    }
    o[n++] = 0; /* standard traversal */
    n += varint(o + n, verts);
    n += varint(o + n, faces);
    o[n++] = 1;
    n += varint(o + n, symbols);
    n += varint(o + n, 0);
    memset(o + n, 0, pad);
    return n + pad;
}

/* Sequential (method 0), 2.2: varints faces, points; connectivity method u8. */
static size_t drc_sequential(uint8_t *o, uint32_t faces, uint32_t points, size_t pad)
{
    static const uint8_t head[11] = {'D', 'R', 'A', 'C', 'O', 2, 2, 1, 0, 0, 0};
    size_t n = sizeof head;
    memcpy(o, head, n);
    n += varint(o + n, faces);
    n += varint(o + n, points);
    o[n++] = 1;
    memset(o + n, 0, pad);
    return n + pad;
}

#if defined(__SANITIZE_ADDRESS__)
#define UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define UNDER_ASAN 1
#endif
#endif

/* The import in a child whose address space is capped at 1 GB (the sanitizer
 * reserves more than that for itself: there the cap is left out): returns
 * the result, and the message in msg. A decoder that reserved memory from
 * the declared counts gets BAKE_ERR_NOMEM (or dies) there. */
static bake_result import_capped(const char *path, char *msg, size_t cap)
{
    int fd[2];
    assert_int_equal(pipe(fd), 0);
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        close(fd[0]);
#ifndef UNDER_ASAN
        struct rlimit rl = {1ul << 30, 1ul << 30};
        setrlimit(RLIMIT_AS, &rl);
#endif
        alarm(30);
        bake_mesh *m = NULL;
        bake_error e = {0};
        int32_t r = (int32_t)bake_import(path, NULL, &m, &e);
        bake_mesh_free(m);
        if (write(fd[1], &r, sizeof r) != sizeof r || write(fd[1], e.message, sizeof e.message) < 0)
            _exit(2);
        _exit(0);
    }
    close(fd[1]);
    int32_t r = -1;
    char buf[sizeof ((bake_error *)0)->message] = {0};
    ssize_t got = read(fd[0], &r, sizeof r);
    size_t have = 0;
    while (got == sizeof r && have < sizeof buf) {
        ssize_t k = read(fd[0], buf + have, sizeof buf - have);
        if (k <= 0)
            break;
        have += (size_t)k;
    }
    close(fd[0]);
    int st = 0;
    waitpid(pid, &st, 0);
    if (got != sizeof r || !WIFEXITED(st) || WEXITSTATUS(st) != 0)
        fail_msg("%s: the import died (status %d): it reserved memory from the declared counts?", path, st);
    buf[sizeof buf - 1] = 0;
    snprintf(msg, cap, "%s", buf);
    return (bake_result)r;
}

static void refused_capped(const char *name, const char *what)
{
    char msg[512];
    bake_result r = import_capped(in_asset(name), msg, sizeof msg);
    if (r != BAKE_ERR_FORMAT || !strstr(msg, "declares") || !strstr(msg, what))
        fail_msg("%s: %s: '%s' should refuse the declared %s", name, bake_result_name(r), msg, what);
}

/* A .drc of a hundred bytes declaring up to 2^32 faces, vertices or points:
 * Draco reserved gigabytes from the connectivity header (24 GB and 224 s for
 * 1.4e9 faces). Each count is bounded by the stream's size (256 per byte)
 * before Draco runs, also behind Draco metadata; a count at the bound passes
 * on to Draco, which refuses the data it lacks. */
static void test_draco_declared_counts(void **state)
{
    (void)state;
    uint8_t b[256];
    size_t n = drc_edgebreaker(b, 0, 1000, 0x55555555u, 0x40000000u, 60);
    put(asset, "faces.drc", b, n);
    refused_capped("faces.drc", "1431655765 faces");
    n = drc_edgebreaker(b, 0, 0xffffffffu, 3, 3, 60);
    put(asset, "verts.drc", b, n);
    refused_capped("verts.drc", "4294967295 vertices");
    n = drc_edgebreaker(b, 1, 1000, 0x55555555u, 0x40000000u, 60);
    put(asset, "meta.drc", b, n);
    refused_capped("meta.drc", "1431655765 faces");
    n = drc_sequential(b, 1, 0xffffffffu, 60);
    put(asset, "points.drc", b, n);
    refused_capped("points.drc", "4294967295 points");

    /* the same stream as a glTF primitive's KHR_draco_mesh_compression bufferView */
    n = drc_edgebreaker(b, 0, 1000, 0x55555555u, 0x40000000u, 60);
    put(asset, "faces.bin", b, n);
    char json[1024];
    snprintf(json, sizeof json,
             "{\"asset\":{\"version\":\"2.0\"},"
             "\"extensionsUsed\":[\"KHR_draco_mesh_compression\"],"
             "\"extensionsRequired\":[\"KHR_draco_mesh_compression\"],"
             "\"buffers\":[{\"uri\":\"faces.bin\",\"byteLength\":%zu}],"
             "\"bufferViews\":[{\"buffer\":0,\"byteLength\":%zu}],"
             "\"accessors\":[{\"componentType\":5126,\"count\":3,\"type\":\"VEC3\","
             "\"min\":[0,0,0],\"max\":[1,1,0]},{\"componentType\":5125,\"count\":3,\"type\":\"SCALAR\"}],"
             "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1,"
             "\"extensions\":{\"KHR_draco_mesh_compression\":{\"bufferView\":0,"
             "\"attributes\":{\"POSITION\":0}}}}]}]}",
             n, n);
    put_text(asset, "faces.gltf", json);
    refused_capped("faces.gltf", "1431655765 faces");

    /* at the bound: 100 bytes, 25,600 faces and symbols; Draco decides (it
     * finds no valid data), within the cap */
    n = drc_edgebreaker(b, 0, 100, 256 * 100, 256 * 100, 0);
    n = drc_edgebreaker(b, 0, 100, 256 * 100, 256 * 100, 100 - n);
    assert_int_equal(n, 100);
    put(asset, "edge.drc", b, n);
    char msg[512];
    bake_result r = import_capped(in_asset("edge.drc"), msg, sizeof msg);
    assert_int_not_equal(r, BAKE_OK);
    assert_int_not_equal(r, BAKE_ERR_NOMEM);
    assert_null(strstr(msg, "declares"));
}

/* ---- OFF ----------------------------------------------------------------- */

/* OpenMesh reads OFF values from the stream whatever the lines; one it cannot
 * parse left a face count uninitialised (2 GB, found by the fuzzer). */
static void test_off_values(void **state)
{
    (void)state;
    put_text(asset, "a.off", "OFF\n3 1 0\n0 0\n0 1 0 0\n0 1 0\n3 0 1 2\n");
    fails(in_asset("a.off"), NULL, BAKE_ERR_FORMAT, "line 3: vertex 0 has 2 values, 3 expected",
          NULL);
    put_text(asset, "b.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
    fails(in_asset("b.off"), NULL, BAKE_ERR_FORMAT, "line 4: 'nan' is not a number", NULL);
    put_text(asset, "c.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9999999999999999999\n");
    fails(in_asset("c.off"), NULL, BAKE_ERR_FORMAT, "line 6: '9999999999999999999' is not a vertex",
          NULL);
    put_text(asset, "d.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n2\n");
    fails(in_asset("d.off"), NULL, BAKE_ERR_FORMAT, "line 6: face 0 has 3 corners and 2 values",
          NULL);
    put_text(asset, "e.off", "OFF\n3 1 0\n0 0 0 1\n1 0 0\n0 1 0\n3 0 1 2\n");
    fails(in_asset("e.off"), NULL, BAKE_ERR_FORMAT, "vertex 0 has 4 values", NULL);
    put_text(asset, "ok.off", "OFF\n# c\n3 1 0\n\n0 0 0\n1 0 0 # c\n0 1 0\n3 0 1 2\n");
    bake_mesh *m = ok(in_asset("ok.off"), NULL);
    assert_int_equal(m->triangle_count, 1);
    bake_mesh_free(m);
    /* lone CR line ends: OpenMesh reads lines to LF only and looped (fuzzer) */
    put(asset, "cr.off", "OFF\r0\r\r0\r3 \n ", 13);
    fails(in_asset("cr.off"), NULL, BAKE_ERR_FORMAT, "no vertices and no faces", NULL);
    put_text(asset, "cr2.off", "OFF\r3 1 0\r0 0 0\r1 0 0\r0 1 0\r3 0 1 2\r");
    m = ok(in_asset("cr2.off"), NULL);
    assert_int_equal(m->triangle_count, 1);
    bake_mesh_free(m);
    put_text(asset, "ok2.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n");
    m = ok(in_asset("ok2.off"), NULL);
    bake_mesh_free(m);
}

/* bake_image_load (furbake bake --color/--length-map IMG): OpenImageIO's
 * probe blocked on a FIFO and read /dev/zero without end. */
static void test_image_load_not_regular(void **state)
{
    (void)state;
    char fifo[PATH_MAX * 2];
    snprintf(fifo, sizeof fifo, "%s/f.png", asset);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    const char *paths[] = {fifo, "/dev/zero", asset};
    for (int i = 0; i < 3; i++) {
        uint32_t w = 0, h = 0;
        uint8_t *px = NULL;
        bake_error e;
        alarm(60);
        assert_int_equal(bake_image_load(paths[i], &w, &h, &px, &e), BAKE_ERR_IO);
        alarm(0);
        assert_null(px);
        assert_non_null(strstr(e.message, "not a regular file"));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_gltf_buffer_outside, setup, teardown),
        cmocka_unit_test_setup_teardown(test_gltf_not_regular, setup, teardown),
        cmocka_unit_test_setup_teardown(test_gltf_images, setup, teardown),
        cmocka_unit_test_setup_teardown(test_gltf_truncated_png_data_uri, setup, teardown),
        cmocka_unit_test_setup_teardown(test_gltf_wrapping_integers, setup, teardown),
        cmocka_unit_test_setup_teardown(test_obj_references, setup, teardown),
        cmocka_unit_test_setup_teardown(test_obj_values, setup, teardown),
        cmocka_unit_test_setup_teardown(test_ply_bounded, setup, teardown),
        cmocka_unit_test_setup_teardown(test_off_values, setup, teardown),
        cmocka_unit_test_setup_teardown(test_draco_declared_counts, setup, teardown),
        cmocka_unit_test_setup_teardown(test_image_load_not_regular, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
