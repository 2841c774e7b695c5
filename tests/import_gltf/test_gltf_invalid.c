/* test_gltf_invalid.c — the Khronos glTF-Validator's test cases
 * (../shared/data/invalid-gltf). Every case must import or fail with an
 * error, never crash or hang (run under the ASan build too). Where the
 * validator's expected report has an error about data furbake reads, furbake
 * must fail as well. Prints how many cases agree with the validator (both
 * fail, or the validator finds no error and furbake reads the file).
 */
#include "gltf_test_util.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <dirent.h>

#include "bake/bake.h"
#include "testdata.h"

static const char *g_data;

/* Validator codes (severity 0) that are about data furbake reads, so that a
 * file with one of them at a pointer furbake reads must be refused:
 *  - the GLB container and the JSON text, read for every file;
 *  - the asset version (furbake reads 2.0 only);
 *  - buffers: tinygltf loads every buffer, used or not;
 *  - bufferViews and accessors behind the attributes furbake reads
 *    (POSITION, NORMAL, TANGENT, TEXCOORD_n, indices): bounds, strides,
 *    alignment, component types, sparse data, references;
 *  - those mesh primitive attributes themselves, and the references a
 *    primitive has to its indices and material.
 * Left out, because furbake does not read what they are about or reads it
 * unambiguously anyway: morph targets, skins and joints, animations, unused
 * objects, custom attributes (COLOR_0, _CUSTOM), POSITION min/max
 * (MESH_PRIMITIVE_POSITION_ACCESSOR_WITHOUT_BOUNDS, ACCESSOR_MIN/MAX_MISMATCH),
 * matrices (ACCESSOR_MATRIX_ALIGNMENT), a bufferView used as both index and
 * vertex data (BUFFER_VIEW_TARGET_OVERRIDE), a shared vertex bufferView
 * without byteStride (MESH_PRIMITIVE_ACCESSOR_WITHOUT_BYTESTRIDE: tightly
 * packed is still well defined), materials' texCoord counts
 * (MESH_PRIMITIVE_TOO_FEW_TEXCOORDS), empty meshes, attribute naming
 * (MESH_PRIMITIVE_INVALID_ATTRIBUTE, ..._INDEXED_SEMANTIC_CONTINUITY). */
static const char *const must_fail_codes[] = {
    /* container and JSON */
    "GLB_INVALID_MAGIC", "GLB_INVALID_VERSION", "GLB_LENGTH_TOO_SMALL", "GLB_LENGTH_MISMATCH",
    "GLB_CHUNK_LENGTH_UNALIGNED", "GLB_CHUNK_TOO_BIG", "GLB_UNEXPECTED_END_OF_CHUNK_HEADER",
    "GLB_UNEXPECTED_END_OF_CHUNK_DATA", "GLB_UNEXPECTED_END_OF_HEADER",
    "GLB_UNEXPECTED_FIRST_CHUNK", "GLB_UNEXPECTED_BIN_CHUNK", "GLB_DUPLICATE_CHUNK",
    "GLB_EMPTY_CHUNK", "INVALID_JSON",
    /* asset */
    "UNKNOWN_ASSET_MAJOR_VERSION", "ASSET_MIN_VERSION_GREATER_THAN_VERSION",
    /* buffers */
    "BUFFER_BYTE_LENGTH_MISMATCH", "BUFFER_MISSING_GLB_DATA", "BUFFER_DATA_URI_MIME_TYPE_INVALID",
    "INVALID_URI", "IO_ERROR",
    /* bufferViews and accessors */
    "BUFFER_VIEW_TOO_LONG", "BUFFER_VIEW_TOO_BIG_BYTE_STRIDE", "BUFFER_VIEW_INVALID_BYTE_STRIDE",
    "ACCESSOR_TOO_LONG", "ACCESSOR_OFFSET_ALIGNMENT", "ACCESSOR_TOTAL_OFFSET_ALIGNMENT",
    "ACCESSOR_SMALL_BYTESTRIDE", "ACCESSOR_SPARSE_COUNT_OUT_OF_RANGE", "ACCESSOR_NORMALIZED_INVALID",
    "ACCESSOR_INDEX_OOB", "ACCESSOR_SPARSE_INDEX_OOB", "ACCESSOR_SPARSE_INDICES_NON_INCREASING",
    /* mesh primitives */
    "MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT", "MESH_PRIMITIVE_ACCESSOR_UNALIGNED",
    "MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT", "MESH_PRIMITIVE_INDICES_ACCESSOR_WITH_BYTESTRIDE",
    "MESH_PRIMITIVE_INDICES_ACCESSOR_INVALID_FORMAT",
    /* generic schema codes: count only at a pointer furbake reads */
    "UNRESOLVED_REFERENCE", "UNDEFINED_PROPERTY", "TYPE_MISMATCH", "VALUE_NOT_IN_RANGE",
    "VALUE_MULTIPLE_OF", "UNSATISFIED_DEPENDENCY", "PATTERN_MISMATCH",
};

static int is_must_fail_code(const char *code)
{
    for (size_t i = 0; i < sizeof must_fail_codes / sizeof *must_fail_codes; i++)
        if (strcmp(code, must_fail_codes[i]) == 0)
            return 1;
    return 0;
}

/* What furbake reads of a case, from its JSON: the accessors of read
 * attributes and indices (of every mesh: these cases have no scenes, or
 * scenes with all their meshes) and the bufferViews behind them. */
typedef struct reads {
    unsigned char accessor[256], view[256];
} reads;

static int read_attribute(const char *name)
{
    return !strcmp(name, "POSITION") || !strcmp(name, "NORMAL") || !strcmp(name, "TANGENT") ||
           (!strncmp(name, "TEXCOORD_", 9) && name[9] >= '0' && name[9] <= '3' && !name[10]);
}

static void mark_accessor(const cJSON *root, int a, reads *r)
{
    if (a < 0 || a >= 256)
        return;
    r->accessor[a] = 1;
    const cJSON *acc = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(root, "accessors"), a);
    int v = tu_int(acc, "bufferView", -1);
    const cJSON *sparse = cJSON_GetObjectItemCaseSensitive(acc, "sparse");
    int vs[3] = {v, tu_int(cJSON_GetObjectItemCaseSensitive(sparse, "indices"), "bufferView", -1),
                 tu_int(cJSON_GetObjectItemCaseSensitive(sparse, "values"), "bufferView", -1)};
    for (int k = 0; k < 3; k++)
        if (vs[k] >= 0 && vs[k] < 256)
            r->view[vs[k]] = 1;
}

static void find_reads(const cJSON *root, reads *r)
{
    memset(r, 0, sizeof *r);
    const cJSON *m, *p, *a;
    cJSON_ArrayForEach(m, cJSON_GetObjectItemCaseSensitive(root, "meshes"))
        cJSON_ArrayForEach(p, cJSON_GetObjectItemCaseSensitive(m, "primitives"))
    {
        cJSON_ArrayForEach(a, cJSON_GetObjectItemCaseSensitive(p, "attributes"))
            if (a->string && read_attribute(a->string) && cJSON_IsNumber(a))
                mark_accessor(root, (int)a->valuedouble, r);
        mark_accessor(root, tu_int(p, "indices", -1), r);
    }
}

/* Whether a report pointer ("/accessors/3/byteOffset") names data furbake
 * reads. GLB messages have none (they carry byte offsets). */
static int pointer_read(const char *ptr, const reads *r)
{
    int a, b;
    char rest[128];
    if (!ptr || !*ptr || !strcmp(ptr, "/") || !strncmp(ptr, "/asset", 6) ||
        !strncmp(ptr, "/buffers", 8))
        return 1;
    if (sscanf(ptr, "/accessors/%d", &a) == 1)
        return a >= 0 && a < 256 && r->accessor[a];
    if (sscanf(ptr, "/bufferViews/%d", &a) == 1)
        return a >= 0 && a < 256 && r->view[a];
    if (sscanf(ptr, "/meshes/%d/primitives/%d/%127s", &a, &b, rest) == 3) {
        if (!strcmp(rest, "indices") || !strcmp(rest, "material"))
            return 1;
        if (!strncmp(rest, "attributes/", 11))
            return read_attribute(rest + 11);
    }
    return 0;
}

typedef struct verdict {
    int validator_error; /* any severity-0 message */
    int must_fail;       /* one of them about data furbake reads */
    char why[160];
} verdict;

static verdict judge(const char *report_path, const char *case_path)
{
    verdict v = {0, 0, ""};
    size_t n = 0;
    uint8_t *rep = tu_read(report_path, &n);
    assert_non_null(rep);
    cJSON *report = cJSON_ParseWithLength((const char *)rep, n);
    assert_non_null(report);
    uint8_t *file = NULL;
    cJSON *root = tu_gltf_json(case_path, &file, NULL, NULL);
    reads r;
    if (root)
        find_reads(root, &r);
    else
        memset(&r, 0, sizeof r);
    const cJSON *msgs = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(report, "issues"), "messages");
    const cJSON *msg;
    cJSON_ArrayForEach(msg, msgs)
    {
        if (tu_int(msg, "severity", 3) != 0)
            continue;
        v.validator_error = 1;
        const char *code = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(msg, "code"));
        const char *ptr = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(msg, "pointer"));
        if (code && is_must_fail_code(code) && pointer_read(ptr, &r) && !v.must_fail) {
            v.must_fail = 1;
            snprintf(v.why, sizeof v.why, "%s at %s", code, ptr ? ptr : "(container)");
        }
    }
    cJSON_Delete(root);
    cJSON_Delete(report);
    free(file);
    free(rep);
    return v;
}

static void test_validator_cases(void **state)
{
    (void)state;
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/invalid-gltf", g_data);
    DIR *top = opendir(dir);
    assert_non_null(top);
    int cases = 0, agree = 0, must = 0;
    struct dirent *sub;
    while ((sub = readdir(top))) {
        if (sub->d_name[0] == '.')
            continue;
        char subdir[1300];
        snprintf(subdir, sizeof subdir, "%s/%s", dir, sub->d_name);
        DIR *d = opendir(subdir);
        if (!d)
            continue;
        struct dirent *f;
        while ((f = readdir(d))) {
            size_t l = strlen(f->d_name);
            const char *suffix = ".report.json";
            if (l <= strlen(suffix) || strcmp(f->d_name + l - strlen(suffix), suffix) != 0)
                continue;
            char report[1600], path[1600];
            snprintf(report, sizeof report, "%s/%s", subdir, f->d_name);
            snprintf(path, sizeof path, "%s/%.*s", subdir, (int)(l - strlen(suffix)), f->d_name);
            verdict v = judge(report, path);
            bake_mesh *m = NULL;
            bake_error err = {0};
            bake_result r = bake_import(path, NULL, &m, &err);
            if (r == BAKE_OK) {
                assert_non_null(m);
                assert_true(m->triangle_count > 0);
                for (uint64_t i = 0; i < 3ull * m->triangle_count; i++)
                    assert_true(m->indices[i] < m->vertex_count);
            } else {
                assert_null(m);
                assert_true(err.message[0] != 0);
                assert_int_equal(err.code, r);
            }
            int ok = (v.validator_error && r != BAKE_OK) || (!v.validator_error && r == BAKE_OK);
            printf("  %-5s %-44s validator %-5s furbake %-11s %s%s\n", ok ? "agree" : "-",
                   path + strlen(dir) + 1, v.validator_error ? "error" : "ok",
                   bake_result_name(r), r == BAKE_OK ? "" : err.message,
                   v.must_fail ? "" : "");
            if (v.must_fail) {
                must++;
                if (r == BAKE_OK)
                    fail_msg("%s: the validator reports %s, furbake read it", path, v.why);
            }
            agree += ok;
            cases++;
            bake_mesh_free(m);
        }
        closedir(d);
    }
    closedir(top);
    printf("  furbake agrees with the glTF validator on %d of %d cases (%d must-fail cases, all "
           "refused)\n",
           agree, cases, must);
    assert_true(cases > 0);
}

int main(void)
{
    TESTDATA_REQUIRE(data);
    g_data = data;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_validator_cases),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
