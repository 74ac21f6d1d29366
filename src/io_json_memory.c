/* io_json_memory.c: jansson's memory comes from the caller's allocator. */
#include <stdint.h>
#include <stdlib.h>

#include "io_json.h"

/* libscm parses with its own copy of jansson (src/third_party/jansson),
 * whose allocator hooks are these two functions from the start (patched
 * into its memory.c: nothing writes a process-wide pointer, so threads that
 * load and save at once share nothing). They allocate from the
 * allocator of the file being loaded or saved on this thread, and every
 * block records the allocator that made it, so it is freed by that one
 * whenever it is (a file's tree outlives its load). */
static SCM__THREAD_LOCAL const scm_allocator *json_allocator;
/* Set when an allocation failed since the allocator was set: jansson
 * reports some of those as syntax errors ("string or '}' expected"). */
static SCM__THREAD_LOCAL int json_out_of_memory;

typedef union json_block {
    const scm_allocator *allocator;
    long double align_ld;
    long long align_ll;
    void *align_p;
} json_block;

void *scm__json_block_alloc(size_t size)
{
    const scm_allocator *a = json_allocator;
    json_block *b;
    if (size > SIZE_MAX - sizeof *b)
        return NULL;
    b = a != NULL ? a->alloc(size + sizeof *b, a->user_data) : malloc(size + sizeof *b);
    if (b == NULL) {
        json_out_of_memory = 1;
        return NULL;
    }
    b->allocator = a;
    return b + 1;
}

void scm__json_block_free(void *p)
{
    json_block *b;
    if (p == NULL)
        return;
    b = (json_block *)p - 1;
    if (b->allocator != NULL)
        b->allocator->free(b, b->allocator->user_data);
    else
        free(b);
}

const scm_allocator *scm__json_use_allocator(const scm_allocator *a)
{
    const scm_allocator *before = json_allocator;
    json_allocator = a;
    json_out_of_memory = 0;
    return before;
}

int scm__json_out_of_memory(void) { return json_out_of_memory; }
