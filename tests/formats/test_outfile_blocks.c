/* test_outfile_blocks.c — the output file's staging and block writer (fur_outfile.c,
 * fur_blocks.c): whatever order the writes come in, the file holds exactly what a plain
 * model of the writes holds (a buffer each write is copied into; the gaps zeros).
 *
 * Files of about 10 MiB, so that writes cross the held first 4 KiB, several 4 MiB blocks
 * and a last partial block: forward writes of 1 byte to 3 MiB with gaps, patches of the
 * first 4 KiB after it has filled, sequential fur_outfile_write calls; then the writes that
 * end staging (backwards past the first 4 KiB, far ahead) and a stream after staged writes.
 * Both the unnamed (O_TMPFILE) and the named way. A write past a file size limit in the
 * middle of the blocks (the block writer's thread sees it) fails the commit with EFBIG and
 * the file's name, the old file whole, no temporary file left. */
#define _DEFAULT_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "fur/fur.h"
#include "testutil.h"

static char work[1024];

#define MODEL_CAP (16u << 20)

/* The model: what the file must hold, written as the outfile is. */
typedef struct model {
    uint8_t *b;
    size_t end;
} model;

static uint64_t rng = 0x9E3779B97F4A7C15ull;
static uint32_t next_u32(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (uint32_t)(rng >> 16);
}

/* size bytes of a pattern that differs per offset and per call. */
static uint8_t *pattern(size_t size)
{
    uint8_t *p = malloc(size ? size : 1);
    assert_non_null(p);
    const uint32_t salt = next_u32();
    for (size_t i = 0; i < size; i++)
        p[i] = (uint8_t)((i * 131u + salt + (i >> 12)) ^ (i >> 20));
    return p;
}

static void put(fur_outfile *o, model *m, size_t size, size_t at)
{
    assert_true(at + size <= MODEL_CAP);
    uint8_t *p = pattern(size);
    fur_error err = {0};
    assert_int_equal(fur_outfile_pwrite(o, p, size, at, &err), FUR_OK);
    memcpy(m->b + at, p, size);
    if (at + size > m->end)
        m->end = at + size;
    free(p);
}

static void check_file(const char *path, const model *m)
{
    size_t n = 0;
    uint8_t *d = test_slurp(path, &n);
    assert_int_equal(n, m->end);
    if (memcmp(d, m->b, n) != 0)
        for (size_t i = 0; i < n; i++)
            if (d[i] != m->b[i]) {
                fprintf(stderr, "byte %zu: %u, the model has %u\n", i, d[i], m->b[i]);
                fail();
            }
    free(d);
}

static int count_temp_files(void)
{
    DIR *d = opendir(work);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strstr(e->d_name, ".tmp-"))
            n++;
    closedir(d);
    return n;
}

/* Forward writes with gaps, head patches once the head is full, then sequential writes. */
static void forward_writes(fur_outfile *o, model *m)
{
    put(o, m, 100, 0);
    put(o, m, 3000, 164);      /* a gap of 64 inside the head */
    put(o, m, 2000, 3200);     /* across the head's end */
    put(o, m, 1, 5201);
    while (m->end < (9u << 20)) {
        const uint32_t r = next_u32();
        const size_t size = r % 7 == 0 ? 1 + r % 3000 : r % 7 == 1 ? (3u << 20) - r % 5000 : 1 + r % 400000;
        put(o, m, size, m->end + next_u32() % 64);
        if (r % 5 == 0)
            put(o, m, 64, next_u32() % 4000); /* a header patched */
    }
    /* fur_outfile_write: from offset 0 on (its own position), over what is there */
    fur_error err = {0};
    uint8_t *p = pattern(700);
    assert_int_equal(fur_outfile_write(o, p, 700, &err), FUR_OK);
    memcpy(m->b, p, 700);
    free(p);
}

static void test_staged_writes_match_the_model(void **state)
{
    (void)state;
    const char *path = test_path_in(work, "staged.bin");
    for (int named = 0; named < 2; named++) {
        if (named)
            setenv("FURBAKE_OUTFILE_NAMED", "1", 1);
        model m = {calloc(MODEL_CAP, 1), 0};
        assert_non_null(m.b);
        fur_outfile *o = NULL;
        assert_int_equal(fur_outfile_open(path, &o, NULL), FUR_OK);
        forward_writes(o, &m);
        put(o, &m, 4096 * 3 + 17, m.end); /* the last block partial, not a multiple of 4096 */
        assert_int_equal(fur_outfile_commit(o, NULL), FUR_OK);
        check_file(path, &m);
        assert_int_equal(count_temp_files(), 0);
        free(m.b);
        unsetenv("FURBAKE_OUTFILE_NAMED");
    }
}

/* A write backwards past the head, one far ahead (a hole of 2 MiB), then on as before. */
static void test_writes_that_end_staging(void **state)
{
    (void)state;
    const char *path = test_path_in(work, "unstaged.bin");
    model m = {calloc(MODEL_CAP, 1), 0};
    assert_non_null(m.b);
    fur_outfile *o = NULL;
    assert_int_equal(fur_outfile_open(path, &o, NULL), FUR_OK);
    forward_writes(o, &m);
    put(o, &m, 5000, 5u << 20);      /* backwards, in a block written already */
    put(o, &m, 300, 10);             /* the head, now in the file */
    put(o, &m, 100000, m.end + (2u << 20));
    put(o, &m, 12345, m.end);
    assert_int_equal(fur_outfile_commit(o, NULL), FUR_OK);
    check_file(path, &m);
    free(m.b);

    /* staged writes, then a stream: the stream goes on after them */
    const char *text = test_path_in(work, "stream.txt");
    assert_int_equal(fur_outfile_open(text, &o, NULL), FUR_OK);
    static char big[9000];
    memset(big, 'a', sizeof big);
    assert_int_equal(fur_outfile_write(o, big, sizeof big, NULL), FUR_OK);
    FILE *f = fur_outfile_stream(o);
    assert_non_null(f);
    fprintf(f, "tail\n");
    assert_int_equal(fur_outfile_commit(o, NULL), FUR_OK);
    size_t n = 0;
    uint8_t *d = test_slurp(text, &n);
    assert_int_equal(n, sizeof big + 5);
    assert_memory_equal(d, big, sizeof big);
    assert_memory_equal(d + sizeof big, "tail\n", 5);
    free(d);
    assert_int_equal(count_temp_files(), 0);
}

/* Past a 6 MiB size limit, 10 MiB in blocks: EFBIG, named, at the latest at commit. */
static void test_failed_block_write(void **state)
{
    (void)state;
    const char *path = test_path_in(work, "limited.bin");
    assert_int_equal(fur_outfile_write_all(path, "old\n", 4, NULL), FUR_OK);
    for (int named = 0; named < 2; named++) {
        pid_t pid = fork();
        assert_true(pid >= 0);
        if (pid == 0) {
            if (named)
                setenv("FURBAKE_OUTFILE_NAMED", "1", 1);
            struct rlimit rl = {6u << 20, 6u << 20};
            signal(SIGXFSZ, SIG_IGN);
            if (setrlimit(RLIMIT_FSIZE, &rl) != 0)
                _exit(10);
            fur_outfile *o = NULL;
            fur_error err = {0};
            if (fur_outfile_open(path, &o, &err) != FUR_OK)
                _exit(11);
            uint8_t *p = calloc(1, 1u << 20);
            fur_result r = FUR_OK;
            for (int i = 0; i < 10 && r == FUR_OK; i++)
                r = fur_outfile_pwrite(o, p, 1u << 20, (uint64_t)i << 20, &err);
            if (r == FUR_OK)
                r = fur_outfile_commit(o, &err);
            else
                fur_outfile_abort(o);
            free(p);
            if (r != FUR_ERR_IO)
                _exit(12);
            if (!strstr(err.message, path) || !strstr(err.message, strerror(EFBIG)))
                _exit(13);
            _exit(0);
        }
        int st = 0;
        assert_int_equal(waitpid(pid, &st, 0), pid);
        assert_true(WIFEXITED(st));
        assert_int_equal(WEXITSTATUS(st), 0);
        size_t n = 0;
        uint8_t *d = test_slurp(path, &n);
        assert_int_equal(n, 4);
        assert_memory_equal(d, "old\n", 4);
        free(d);
        assert_int_equal(count_temp_files(), 0);
    }
}

int main(int argc, char **argv)
{
    snprintf(work, sizeof work, "%s", argc > 1 ? argv[1] : "work-outfile");
    if (test_fresh_dir(work) != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_staged_writes_match_the_model),
        cmocka_unit_test(test_writes_that_end_staging),
        cmocka_unit_test(test_failed_block_write),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
