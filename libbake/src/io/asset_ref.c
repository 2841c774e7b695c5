/* asset_ref.c — resolving and reading the files a mesh refers to under the
 * rule of asset_ref.h, and reading regular files without blocking. */
#define _GNU_SOURCE /* O_CLOEXEC, O_NOCTTY, realpath */
#include "asset_ref.h"
#include "paths.h"

#include "fur/file.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

const char *bake__ref_printable(const char *ref, char *out, size_t n)
{
    size_t k = 0, len = strlen(ref);
    for (size_t i = 0; i < len && k + 1 < n; i++) {
        unsigned char ch = (unsigned char)ref[i];
        out[k++] = (ch < 0x20 || ch == 0x7f) ? '?' : (char)ch;
    }
    if (k + 1 >= n && len > k && n > 4)
        memcpy(out + n - 4, "...", 3), k = n - 1;
    out[k] = 0;
    return out;
}

void bake__refs_free(bake__refs *r)
{
    if (!r)
        return;
    free(r->root); /* realpath() allocates with malloc */
    for (uint32_t i = 0; i < r->allow_count; i++)
        free(r->allow[i]);
    memset(r, 0, sizeof *r);
}

bake_result bake__refs_init(bake__refs *r, const char *mesh_path, const bake_import_desc *desc,
                           bake_error *err)
{
    memset(r, 0, sizeof *r);
    const char *slash = strrchr(mesh_path, '/');
    char dir[PATH_MAX];
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else if (slash == mesh_path)
        snprintf(dir, sizeof dir, "/");
    else
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - mesh_path), mesh_path);
    r->root = realpath(dir, NULL);
    if (!r->root)
        return bake__error_set(err, BAKE_ERR_IO, "%s: cannot resolve its folder: %s",
                              bake__path_basename(mesh_path), strerror(errno));
    if (!desc)
        return BAKE_OK;
    if (desc->allow_outside_count > BAKE_REFS_MAX_ALLOW) {
        bake__refs_free(r);
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "more than %d allow_outside folders",
                              BAKE_REFS_MAX_ALLOW);
    }
    for (uint32_t i = 0; i < desc->allow_outside_count; i++) {
        const char *a = desc->allow_outside[i];
        struct stat st;
        char *real = a && a[0] ? realpath(a, NULL) : NULL;
        if (!real || stat(real, &st) != 0 || !S_ISDIR(st.st_mode)) {
            free(real);
            bake__refs_free(r);
            return bake__error_set(err, BAKE_ERR_ARGUMENT, "--allow-outside %s: not a folder",
                                  a ? a : "(null)");
        }
        r->allow[r->allow_count++] = real;
    }
    return BAKE_OK;
}

/* Whether path (absolute, normalised) is dir or below it. */
static int is_below(const char *path, const char *dir)
{
    size_t n = strlen(dir);
    if (n == 1 && dir[0] == '/')
        return path[0] == '/';
    return strncmp(path, dir, n) == 0 && (path[n] == 0 || path[n] == '/');
}

static int allowed(const bake__refs *r, const char *path)
{
    if (is_below(path, r->root))
        return 1;
    for (uint32_t i = 0; i < r->allow_count; i++)
        if (is_below(path, r->allow[i]))
            return 1;
    return 0;
}

/* Collapses "//", "/./" and "/x/../" in an absolute path, in place. ".."
 * above the root stays at the root. */
static void normalise(char *p)
{
    char *out = p;
    const char *s = p;
    while (*s) {
        while (*s == '/')
            s++;
        if (!*s)
            break;
        const char *e = s;
        while (*e && *e != '/')
            e++;
        size_t n = (size_t)(e - s);
        if (n == 1 && s[0] == '.') {
            /* nothing */
        } else if (n == 2 && s[0] == '.' && s[1] == '.') {
            while (out > p && *--out != '/')
                ;
        } else {
            *out++ = '/';
            memmove(out, s, n);
            out += n;
        }
        s = e;
    }
    if (out == p)
        *out++ = '/';
    *out = 0;
}

/* A URI scheme ("http:", "file:", "C:" for a Windows drive) before the first '/'. */
static int has_scheme(const char *ref)
{
    const char *p = ref;
    if (!((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z')))
        return 0;
    for (p++; *p && *p != '/'; p++) {
        if (*p == ':')
            return 1;
        if (!((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') ||
              *p == '+' || *p == '-' || *p == '.'))
            return 0;
    }
    return 0;
}

/* The text check: fills joined (absolute, normalised) from the real path of
 * base_dir and ref. */
static bake_result check_text(const bake__refs *r, const char *base_dir, const char *ref,
                              const char *file, const char *what, char *joined, size_t jn,
                              bake_error *err)
{
    char shown[160];
    bake__ref_printable(ref, shown, sizeof shown);
    if (!ref[0])
        return bake__error_set(err, BAKE_ERR_DATA, "%s: %s: empty file reference", file, what);
    if (has_scheme(ref))
        return bake__error_set(err, BAKE_ERR_DATA,
                              "%s: %s \"%s\": a URI scheme, not a file beside the asset "
                              "(furbake reads only files in the asset's folder)",
                              file, what, shown);
    const int absolute = ref[0] == '/';
    if (absolute && r->allow_count == 0)
        return bake__error_set(err, BAKE_ERR_DATA,
                              "%s: %s \"%s\": an absolute path (furbake reads only files in the "
                              "asset's folder; see --allow-outside)",
                              file, what, shown);
    char *base = NULL;
    if (!absolute) {
        base = realpath(base_dir && base_dir[0] ? base_dir : ".", NULL);
        if (!base)
            return bake__error_set(err, BAKE_ERR_IO, "%s: %s \"%s\": cannot resolve the folder: %s",
                                  file, what, shown, strerror(errno));
    }
    int n = absolute ? snprintf(joined, jn, "%s", ref) : snprintf(joined, jn, "%s/%s", base, ref);
    free(base);
    if (n < 0 || (size_t)n >= jn)
        return bake__error_set(err, BAKE_ERR_DATA, "%s: %s \"%s\": path too long", file, what,
                              shown);
    normalise(joined);
    if (!allowed(r, joined))
        return bake__error_set(err, BAKE_ERR_DATA,
                              "%s: %s \"%s\" leads outside the asset's folder (refused; see "
                              "--allow-outside)",
                              file, what, shown);
    return BAKE_OK;
}

bake_result bake__refs_check_text(const bake__refs *r, const char *base_dir, const char *ref,
                                 const char *file, const char *what, bake_error *err)
{
    char joined[PATH_MAX];
    return check_text(r, base_dir, ref, file, what, joined, sizeof joined, err);
}

/* Whether a component of path is a symbolic link (then a missing target may
 * lie outside: it is not told apart from one that does). */
static int through_link(const char *path)
{
    char buf[PATH_MAX];
    size_t n = strlen(path);
    if (n >= sizeof buf)
        return 1;
    memcpy(buf, path, n + 1);
    for (size_t i = 1; i <= n; i++) {
        if (buf[i] != '/' && buf[i] != 0)
            continue;
        char c = buf[i];
        buf[i] = 0;
        struct stat st;
        int link = lstat(buf, &st) == 0 && S_ISLNK(st.st_mode);
        buf[i] = c;
        if (link)
            return 1;
    }
    return 0;
}

static bake_result read_fd(int fd, const char *file, const char *what, const char *shown,
                           const struct stat *st, size_t max, uint8_t **data, size_t *size,
                           bake_error *err)
{
    if ((uint64_t)st->st_size > max)
        return bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: %s%s%s%s: larger than furbake reads",
                              file, what, shown ? " \"" : "", shown ? shown : "",
                              shown ? "\"" : "");
    size_t n = (size_t)st->st_size;
    uint8_t *b = bake__malloc(n + 1);
    if (!b)
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", file);
    size_t got = 0;
    while (got < n) {
        ssize_t k = read(fd, b + got, n - got);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            break;
        got += (size_t)k;
    }
    if (got != n) {
        bake_free(b);
        return bake__error_set(err, BAKE_ERR_IO, "%s: %s%s%s%s: read error (changed while read?)",
                              file, what, shown ? " \"" : "", shown ? shown : "",
                              shown ? "\"" : "");
    }
    b[n] = 0;
    *data = b;
    *size = n;
    return BAKE_OK;
}

static const char *kind_of(mode_t m)
{
    if (S_ISDIR(m))
        return "a folder";
    if (S_ISFIFO(m))
        return "a FIFO";
    if (S_ISCHR(m) || S_ISBLK(m))
        return "a device";
    if (S_ISSOCK(m))
        return "a socket";
    return "a special file";
}

bake_result bake__refs_read(const bake__refs *r, const char *base_dir, const char *ref,
                           const char *file, const char *what, size_t max, uint8_t **data,
                           size_t *size, char **dep_path, bake_error *err)
{
    *data = NULL;
    *size = 0;
    if (dep_path)
        *dep_path = NULL;
    char joined[PATH_MAX], shown[160];
    bake_result res = check_text(r, base_dir, ref, file, what, joined, sizeof joined, err);
    if (res != BAKE_OK)
        return res;
    bake__ref_printable(ref, shown, sizeof shown);
    char *real = realpath(joined, NULL);
    if (!real) {
        int e = errno;
        if (through_link(joined))
            return bake__error_set(err, BAKE_ERR_DATA,
                                  "%s: %s \"%s\": missing, or a link that leads outside the "
                                  "asset's folder (refused)",
                                  file, what, shown);
        return bake__error_set(err, BAKE_ERR_IO, "%s: %s \"%s\": %s", file, what, shown,
                              e == ENOENT || e == ENOTDIR ? "no such file" : strerror(e));
    }
    if (!allowed(r, real)) {
        free(real);
        return bake__error_set(err, BAKE_ERR_DATA,
                              "%s: %s \"%s\": missing, or a link that leads outside the asset's "
                              "folder (refused)",
                              file, what, shown);
    }
    struct stat st;
    if (stat(real, &st) == 0 && !S_ISREG(st.st_mode)) {
        free(real);
        return bake__error_set(err, BAKE_ERR_DATA, "%s: %s \"%s\" is %s, not a regular file (refused)",
                              file, what, shown, kind_of(st.st_mode));
    }
    int not_regular;
    int fd = fur_open_regular(real, &st, &not_regular);
    int e = errno;
    free(real);
    if (fd < 0) {
        if (not_regular)
            return bake__error_set(err, BAKE_ERR_DATA,
                                  "%s: %s \"%s\" is %s, not a regular file (refused)", file, what,
                                  shown, kind_of(st.st_mode));
        return bake__error_set(err, BAKE_ERR_IO, "%s: %s \"%s\": cannot open: %s", file, what,
                              shown, strerror(e));
    }
    res = read_fd(fd, file, what, shown, &st, max, data, size, err);
    close(fd);
    if (res == BAKE_OK && *size == 0) {
        bake_free(*data);
        *data = NULL;
        return bake__error_set(err, BAKE_ERR_EMPTY, "%s: %s \"%s\" is empty", file, what, shown);
    }
    if (res == BAKE_OK && dep_path) {
        size_t bl = base_dir ? strlen(base_dir) : 0, rl = strlen(ref);
        int abs = ref[0] == '/';
        char *d = bake__malloc(bl + rl + 2);
        if (!d) {
            bake_free(*data);
            *data = NULL;
            return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", file);
        }
        if (abs || bl == 0)
            memcpy(d, ref, rl + 1);
        else
            snprintf(d, bl + rl + 2, "%s%s%s", base_dir, base_dir[bl - 1] == '/' ? "" : "/", ref);
        *dep_path = d;
    }
    return res;
}

bake_result bake__read_regular_file(const char *path, const char *name, size_t max, uint8_t **data,
                                   size_t *size, bake_error *err)
{
    *data = NULL;
    *size = 0;
    struct stat st;
    int not_regular;
    int fd = fur_open_regular(path, &st, &not_regular);
    if (fd < 0) {
        if (not_regular)
            return bake__error_set(err, BAKE_ERR_IO, "%s: %s, not a regular file", name,
                                  kind_of(st.st_mode));
        return bake__error_set(err, BAKE_ERR_IO, "%s: cannot open: %s", name, strerror(errno));
    }
    bake_result r = read_fd(fd, name, "the file", NULL, &st, max, data, size, err);
    close(fd);
    if (r == BAKE_OK && *size == 0) {
        bake_free(*data);
        *data = NULL;
        return bake__error_set(err, BAKE_ERR_EMPTY, "%s: empty file", name);
    }
    return r;
}

