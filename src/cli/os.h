/* os.h: the little the tools and benchmarks need from the operating system
 * beyond C99 (a monotonic clock, sleeping, making a folder), in one place so
 * that POSIX and Windows differ only in os.c. */
#ifndef SCM_CLI_OS_H
#define SCM_CLI_OS_H

/* Seconds on a monotonic clock (an arbitrary origin). */
double clock_now(void);
/* Sleeps until clock_now() reaches when (returns at once if it has). */
void sleep_until(double when);
/* Creates the folder path: 1 when made, 0 when it already exists, -1 on
 * failure (errno says why). */
int make_folder(const char *path);
/* A write to a closed pipe fails with EPIPE instead of killing the process
 * (POSIX's SIGPIPE; Windows has none). */
void ignore_broken_pipe(void);
/* Bytes written to stdout go out unchanged (Windows' text mode would turn
 * every 10 into 13 10 in raw frames). */
void set_stdout_binary(void);

#endif
