/* child.c: see child.h. */
#if !defined(_WIN32)
#define _POSIX_C_SOURCE 200809L /* posix_spawnp, fdopen, waitpid */
#endif
#include <errno.h>

#include "child.h"

#if defined(_WIN32)
/* Windows joins arguments into one command line that the child splits by
 * its own rules: not an argument vector. Rather than quote for them, video
 * output is refused there (the frames and the SVG need no child). */
int child_start(char *const argv[], child *c)
{
    (void)argv;
    c->in = NULL;
    c->pid = 0;
    return ENOSYS;
}

int child_finish(child *c)
{
    (void)c;
    return 0;
}

#else
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

/* posix_spawnp with SIGPIPE back to its default in the child: an ignored
 * signal stays ignored across exec, and the child (ffmpeg) expects a
 * broken pipe of its own to end it as it would end any program. */
static int spawn_with_default_sigpipe(pid_t *pid, char *const argv[],
                                      const posix_spawn_file_actions_t *actions)
{
    posix_spawnattr_t attr;
    sigset_t defaults;
    int rc = posix_spawnattr_init(&attr);
    if (rc != 0)
        return rc;
    sigemptyset(&defaults);
    sigaddset(&defaults, SIGPIPE);
    rc = posix_spawnattr_setsigdefault(&attr, &defaults);
    if (rc == 0)
        rc = posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
    if (rc == 0)
        rc = posix_spawnp(pid, argv[0], actions, &attr, argv, environ);
    posix_spawnattr_destroy(&attr);
    return rc;
}

int child_start(char *const argv[], child *c)
{
    posix_spawn_file_actions_t actions;
    pid_t pid;
    int fds[2], rc;
    c->in = NULL;
    c->pid = 0;
    /* A child that dies early must not take the tool with it. */
    signal(SIGPIPE, SIG_IGN);
    if (pipe(fds) != 0)
        return errno;
    /* The write end stays ours: a child holding it open would never see
     * the end of its input. */
    if (fcntl(fds[1], F_SETFD, FD_CLOEXEC) != 0) {
        rc = errno;
        close(fds[0]);
        close(fds[1]);
        return rc;
    }
    rc = posix_spawn_file_actions_init(&actions);
    if (rc == 0) {
        rc = posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
        if (rc == 0 && fds[0] != 0) /* (fd 0 itself when stdin was closed) */
            rc = posix_spawn_file_actions_addclose(&actions, fds[0]);
        if (rc == 0)
            rc = spawn_with_default_sigpipe(&pid, argv, &actions);
        posix_spawn_file_actions_destroy(&actions);
    }
    close(fds[0]);
    if (rc != 0) {
        close(fds[1]);
        return rc;
    }
    c->pid = (long)pid;
    c->in = fdopen(fds[1], "w");
    if (c->in == NULL) {
        rc = errno;
        close(fds[1]);
        waitpid(pid, NULL, 0); /* it reads end of input and ends */
        c->pid = 0;
        return rc;
    }
    return 0;
}

int child_finish(child *c)
{
    int status;
    pid_t got;
    if (c->in == NULL)
        return 0;
    fclose(c->in); /* (callers flush first, to see their own write errors) */
    c->in = NULL;
    do
        got = waitpid((pid_t)c->pid, &status, 0);
    while (got < 0 && errno == EINTR);
    c->pid = 0;
    if (got < 0)
        return -1;
    if (WIFEXITED(status))
        return WEXITSTATUS(status);
    return WIFSIGNALED(status) ? 256 + WTERMSIG(status) : -1;
}
#endif
