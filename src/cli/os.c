/* os.c: see os.h. */
#if !defined(_WIN32)
#define _POSIX_C_SOURCE 200809L /* clock_gettime, nanosleep, mkdir */
#endif
#include <errno.h>

#include "os.h"

#if defined(_WIN32)
#include <direct.h>
#include <fcntl.h>
#include <io.h>
#include <stdio.h>
#include <windows.h>

double clock_now(void)
{
    LARGE_INTEGER count, rate;
    QueryPerformanceCounter(&count);
    QueryPerformanceFrequency(&rate);
    return (double)count.QuadPart / (double)rate.QuadPart;
}

void sleep_until(double when)
{
    double wait = when - clock_now();
    if (wait > 0)
        Sleep((DWORD)(wait * 1e3));
}

int make_folder(const char *path)
{
    if (_mkdir(path) == 0)
        return 1;
    return errno == EEXIST ? 0 : -1;
}

void ignore_broken_pipe(void) {}

void set_stdout_binary(void) { _setmode(_fileno(stdout), _O_BINARY); }

#else
#include <signal.h>
#include <sys/stat.h>
#include <time.h>

double clock_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void sleep_until(double when)
{
    double wait = when - clock_now();
    if (wait > 0) {
        struct timespec ts;
        ts.tv_sec = (time_t)wait;
        ts.tv_nsec = (long)((wait - (double)ts.tv_sec) * 1e9);
        nanosleep(&ts, NULL);
    }
}

int make_folder(const char *path)
{
    if (mkdir(path, 0777) == 0)
        return 1;
    return errno == EEXIST ? 0 : -1;
}

void ignore_broken_pipe(void) { signal(SIGPIPE, SIG_IGN); }

void set_stdout_binary(void) {} /* POSIX streams have no text mode */
#endif
