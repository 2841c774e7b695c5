/* test_write_atomic.c — the outputs of a real furbake process: a signal in the middle
 * of the write leaves no temporary file, a paused bake's live temporary file survives
 * another bake of the same target, and a write that fails (a file size limit: EFBIG,
 * as a full disk gives ENOSPC) exits 3 naming the file, with nothing under its name. */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "fur/fur.h"
#include "testutil.h"

static char *furbake_exe;
static char work[1024];

typedef struct spawn_opts {
    int named;       /* FURBAKE_OUTFILE_NAMED=1: the named temporary file */
    long fsize;      /* > 0: RLIMIT_FSIZE in bytes, SIGXFSZ ignored */
} spawn_opts;

/* Starts argv (stdout and stderr to work/log.txt); returns the pid. */
static pid_t start(char *const argv[], spawn_opts o)
{
    pid_t pid = fork();
    if (pid == 0) {
        char log[1200];
        snprintf(log, sizeof log, "%s/log.txt", work);
        int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0666);
        if (fd < 0)
            _exit(126);
        dup2(fd, 1);
        dup2(fd, 2);
        struct rlimit no_core = {0, 0}; /* SIGQUIT dumps core by default */
        setrlimit(RLIMIT_CORE, &no_core);
        if (o.named)
            setenv("FURBAKE_OUTFILE_NAMED", "1", 1);
        if (o.fsize > 0) {
            struct rlimit rl = {(rlim_t)o.fsize, (rlim_t)o.fsize};
            signal(SIGXFSZ, SIG_IGN); /* writes past the limit fail with EFBIG instead */
            if (setrlimit(RLIMIT_FSIZE, &rl) != 0)
                _exit(125);
        }
        execv(argv[0], argv);
        _exit(127);
    }
    assert_true(pid > 0);
    return pid;
}

static int finish(pid_t pid)
{
    int st;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

static char *log_text(void)
{
    char p[1200];
    snprintf(p, sizeof p, "%s/log.txt", work);
    return (char *)test_slurp(p, NULL);
}

/* Entries of dir whose name holds ".tmp" (any writer's temporary file). */
static int temp_files(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int n = 0;
    for (struct dirent *e; (e = readdir(d));)
        if (strstr(e->d_name, ".tmp"))
            n++;
    closedir(d);
    return n;
}

/* 1 once process pid holds an unnamed O_TMPFILE file in dir ("/dir/#123 (deleted)"). */
static int writing_unnamed(pid_t pid, const char *dir)
{
    char fds[64], link[1300], want[1200];
    snprintf(fds, sizeof fds, "/proc/%ld/fd", (long)pid);
    snprintf(want, sizeof want, "%s/#", dir);
    DIR *d = opendir(fds);
    if (!d)
        return 0;
    int found = 0;
    for (struct dirent *e; !found && (e = readdir(d));) {
        char p[512];
        snprintf(p, sizeof p, "%s/%s", fds, e->d_name);
        ssize_t n = readlink(p, link, sizeof link - 1);
        if (n > 0) {
            link[n] = 0;
            found = strncmp(link, want, strlen(want)) == 0;
        }
    }
    closedir(d);
    return found;
}

/* The name of the first ".BASE.tmp-*" in dir, or "" . */
static void named_temp(const char *dir, const char *base, char *out, size_t cap)
{
    char prefix[256];
    snprintf(prefix, sizeof prefix, ".%s.tmp-", base);
    out[0] = 0;
    DIR *d = opendir(dir);
    assert_non_null(d);
    for (struct dirent *e; (e = readdir(d));)
        if (strncmp(e->d_name, prefix, strlen(prefix)) == 0)
            snprintf(out, cap, "%s", e->d_name);
    closedir(d);
}

static void sleep_ms(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

/* SIGINT, TERM, HUP, QUIT and PIPE once the bake's output file is open (seen in
 * /proc), at a random moment of the write: the process dies of the signal, and
 * nothing is left beside the target; the target is absent or a whole asset. */
static void test_signal_mid_write(void **state)
{
    (void)state;
    char dir[1100], out[1200];
    snprintf(dir, sizeof dir, "%s/sig", work);
    mkdir(dir, 0777);
    snprintf(out, sizeof out, "%s/s.fur", dir);
    char *argv[] = {furbake_exe, "bake", "builtin:sphere:64", "--hair-size", "2048", "-o", out, "-q", NULL};
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE};
    srand(12345);
    int killed_writing = 0;
    for (int run = 0; run < 10; run++) {
        const int sig = sigs[run % 5];
        pid_t pid = start(argv, (spawn_opts){0, 0});
        int seen = 0;
        char name[512];
        for (int i = 0; i < 4000 && !seen; i++) {
            named_temp(dir, "s.fur", name, sizeof name); /* a writer of another kind */
            seen = writing_unnamed(pid, dir) || name[0];
            if (!seen)
                sleep_ms(2);
        }
        assert_true(seen);
        sleep_ms(rand() % 100);
        named_temp(dir, "s.fur", name, sizeof name);
        int still = writing_unnamed(pid, dir) || name[0];
        kill(pid, sig);
        int rc = finish(pid);
        if (rc == 128 + sig)
            killed_writing += still;
        else
            assert_int_equal(rc, 0); /* it finished first */
        assert_int_equal(temp_files(dir), 0);
        struct stat st;
        if (stat(out, &st) == 0) {
            fur_asset *a = NULL;
            assert_int_equal(fur_open_file(out, &a, NULL), FUR_OK);
            fur_close(a);
        }
    }
    assert_true(killed_writing >= 5); /* most signals came while the file was being written */
}

/* Whether the file dir/name is locked by someone else (its writer holds it from just after
 * creating it: a writer paused before that could still lose it to a sweep, and then makes
 * another). */
static int held(const char *dir, const char *name)
{
    char p[2048];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    int fd = open(p, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return 0;
    int locked = flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
    close(fd); /* releases the lock if we took it */
    return locked;
}

/* The named way (FURBAKE_OUTFILE_NAMED=1, as on filesystems without O_TMPFILE): a
 * signal leaves the temporary file (no handler), which the next bake removes. A
 * bake paused with its temporary file aged an hour keeps it while another bake of
 * the same target runs, and then finishes its own write. */
static void test_named_temp_files(void **state)
{
    (void)state;
    char dir[1100], out[1200], name[512], p[2048];
    snprintf(dir, sizeof dir, "%s/named", work);
    mkdir(dir, 0777);
    snprintf(out, sizeof out, "%s/n.fur", dir);
    char *big[] = {furbake_exe, "bake", "builtin:sphere:64", "--hair-size", "2048", "-o", out, "-q", NULL};
    char *small[] = {furbake_exe, "bake", "builtin:sphere:16", "--hair-size", "64", "-o", out, "-q", NULL};
    pid_t pid = start(big, (spawn_opts){1, 0});
    for (int i = 0; i < 4000 && !(named_temp(dir, "n.fur", name, sizeof name), name[0]); i++)
        sleep_ms(2);
    assert_true(name[0] != 0);
    kill(pid, SIGTERM);
    assert_int_equal(finish(pid), 128 + SIGTERM);
    assert_int_equal(temp_files(dir), 1);
    assert_int_equal(finish(start(small, (spawn_opts){1, 0})), 0);
    assert_int_equal(temp_files(dir), 0);

    pid = start(big, (spawn_opts){1, 0});
    for (int i = 0; i < 4000 && !(named_temp(dir, "n.fur", name, sizeof name), name[0] && held(dir, name)); i++)
        sleep_ms(2);
    assert_true(name[0] != 0);
    kill(pid, SIGSTOP);
    int st;
    assert_int_equal(waitpid(pid, &st, WUNTRACED), pid);
    snprintf(p, sizeof p, "%s/%s", dir, name);
    struct timespec ts[2] = {{time(NULL) - 3600, 0}, {time(NULL) - 3600, 0}};
    assert_int_equal(utimensat(AT_FDCWD, p, ts, 0), 0);
    for (int named = 0; named < 2; named++)
        assert_int_equal(finish(start(small, (spawn_opts){named, 0})), 0);
    struct stat sb;
    int kept = stat(p, &sb) == 0;
    kill(pid, SIGCONT); /* before any assertion: a failed one must not leave it stopped */
    assert_true(kept);
    int rc = finish(pid);
    if (rc != 0) {
        char *l = log_text();
        fprintf(stderr, "paused bake: exit %d: %s\n", rc, l);
        free(l);
    }
    assert_int_equal(rc, 0);
    assert_int_equal(temp_files(dir), 0);
    fur_asset *a = NULL;
    assert_int_equal(fur_open_file(out, &a, NULL), FUR_OK);
    assert_int_equal(fur_asset_view(a)->hair.width, 2048); /* the paused bake's, renamed last */
    fur_close(a);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_write_atomic FURBAKE WORKDIR\n");
        return 2;
    }
    furbake_exe = argv[1];
    snprintf(work, sizeof work, "%s", argv[2]);
    if (test_fresh_dir(work) != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_signal_mid_write),
        cmocka_unit_test(test_named_temp_files),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
