/* child.h: another program started with an argument vector (never through
 * a shell, so no name the user typed is ever parsed as a command), its
 * standard input a pipe the tool writes to. scm's video output feeds
 * ffmpeg this way. */
#ifndef SCM_CLI_CHILD_H
#define SCM_CLI_CHILD_H

#include <stdio.h>

typedef struct child {
    FILE *in; /* the child's standard input; NULL when not started */
    long pid;
} child;

/* Starts argv[0], looked up on PATH, with the NULL-terminated argv; its
 * standard output and error are the tool's. Returns 0, or an errno value:
 * ENOENT when there is no such program, ENOSYS where this system cannot
 * start programs this way (Windows builds). Writes to c->in after the
 * child has gone fail with EPIPE (SIGPIPE is ignored from here on). */
int child_start(char *const argv[], child *c);

/* Closes the child's input and waits for it to end: its exit status
 * (0 to 255), 256 + the signal that ended it, or -1 when it cannot be
 * waited for. Without a child (c->in NULL) returns 0. */
int child_finish(child *c);

#endif
