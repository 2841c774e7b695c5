/* spawn.h — running a tool as a child process the way the output tests need: in the work
 * folder, its stdout and stderr in work/log.txt, under a file size limit (writes past it
 * fail with EFBIG, as on a full disk, without a mount) and an optional alarm. Include after
 * <cmocka.h>. */
#ifndef FURBAKE_TEST_SPAWN_H
#define FURBAKE_TEST_SPAWN_H

#include <fcntl.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

/* Runs prog with args (NULL-terminated, at most 38) in work; fsize 0: no size limit;
 * alarm_s 0: none (a blocked open then ends as 128 + SIGALRM). Returns the exit status, or
 * 128 + the signal that ended it. */
static inline int test_run_limited(const char *prog, char *const args[], const char *work, long fsize,
                                   unsigned alarm_s)
{
    char *argv[40];
    int n = 0;
    argv[n++] = (char *)(uintptr_t)prog;
    for (; args[n - 1] && n < 39; n++)
        argv[n] = args[n - 1];
    argv[n] = NULL;
    pid_t pid = fork();
    if (pid == 0) {
        char log[4200];
        snprintf(log, sizeof log, "%s/log.txt", work);
        int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0666);
        if (fd < 0 || chdir(work) != 0)
            _exit(126);
        dup2(fd, 1);
        dup2(fd, 2);
        if (fsize > 0) {
            struct rlimit rl = {(rlim_t)fsize, (rlim_t)fsize};
            signal(SIGXFSZ, SIG_IGN);
            if (setrlimit(RLIMIT_FSIZE, &rl) != 0)
                _exit(125);
        }
        if (alarm_s)
            alarm(alarm_s);
        execv(argv[0], argv);
        _exit(127);
    }
    int st;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

#endif
