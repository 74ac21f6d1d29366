/* Starts and joins one thread. scripts/cross runs it first: some
 * emulators (Debian 12's qemu-aarch64 7.2) hang in pthread_create, and
 * then the thread test says nothing about the library. */
#include <pthread.h>

static int token;

static void *nothing(void *arg) { return arg; }

int main(void)
{
    pthread_t t;
    void *back = NULL;
    if (pthread_create(&t, NULL, nothing, &token) != 0 || pthread_join(t, &back) != 0)
        return 1;
    return back == &token ? 0 : 1;
}
