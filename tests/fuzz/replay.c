/* replay: runs a fuzz target's LLVMFuzzerTestOneInput on every file in the
 * folders given (seed corpora, and inputs that once crashed, in
 * regressions/), without libFuzzer: how the normal suite keeps them fixed.
 * Prints "replay: N inputs" and exits 0 unless an invariant aborts. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);

static int run_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    unsigned char *data = NULL;
    size_t len = 0, cap = 0, got;
    unsigned char chunk[65536];
    if (f == NULL)
        return 0;
    while ((got = fread(chunk, 1, sizeof chunk, f)) > 0) {
        if (len + got > cap) {
            unsigned char *grown = realloc(data, cap = 2 * (len + got));
            if (grown == NULL) {
                free(data);
                fclose(f);
                fprintf(stderr, "replay: out of memory reading %s\n", path);
                exit(2);
            }
            data = grown;
        }
        memcpy(data + len, chunk, got);
        len += got;
    }
    fclose(f);
    LLVMFuzzerTestOneInput(data ? data : (const unsigned char *)"", len);
    free(data);
    return 1;
}

int main(int argc, char **argv)
{
    int i, n = 0;
    for (i = 1; i < argc; i++) {
        DIR *d = opendir(argv[i]);
        struct dirent *e;
        if (d == NULL) {
            n += run_file(argv[i]);
            continue;
        }
        while ((e = readdir(d)) != NULL) {
            char path[4096];
            if (e->d_name[0] == '.')
                continue;
            snprintf(path, sizeof path, "%s/%s", argv[i], e->d_name);
            n += run_file(path);
        }
        closedir(d);
    }
    printf("replay: %d inputs\n", n);
    return n > 0 ? 0 : 1;
}
