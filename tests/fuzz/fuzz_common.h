/* fuzz_common.h: what the libFuzzer targets share: invariants that, when
 * broken, stop the run as a crash (libFuzzer saves the input), and a
 * growable buffer for saving files to memory. */
#ifndef SCM_FUZZ_COMMON_H
#define SCM_FUZZ_COMMON_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <scm/scm.h>
#include <scm/scm_clip.h>
#include <scm/scm_file.h>

#include "../../src/memory_sink.h"

/* A broken invariant: say which, then crash so libFuzzer keeps the input. */
#define FUZZ_ASSERT(cond)                                                         \
    do {                                                                          \
        if (!(cond)) {                                                            \
            fprintf(stderr, "%s:%d: invariant broken: %s\n", __FILE__, __LINE__, #cond); \
            abort();                                                              \
        }                                                                         \
    } while (0)

/* Every factor of the scene is a point of its complex. */
static inline void fuzz_check_scene_state(const scm_scene *sc)
{
    size_t f;
    for (f = 0; f < scm_scene_factor_count(sc); f++) {
        const scm_complex *c = scm_scene_factor_complex(sc, f);
        size_t n = scm_complex_symbol_count(c), simplex, i;
        double *w = calloc(n + 1, sizeof *w), sum = 0;
        FUZZ_ASSERT(w != NULL);
        FUZZ_ASSERT(scm_scene_get_factor(sc, f, &simplex, w, n, NULL) == SCM_OK);
        for (i = 0; i < n; i++) {
            FUZZ_ASSERT(isfinite(w[i]) && w[i] >= 0 && w[i] <= 1);
            sum += w[i];
        }
        FUZZ_ASSERT(fabs(sum - 1) < 1e-9);
        FUZZ_ASSERT(scm_complex_locate(c, w, n, 1e-9, &simplex, NULL) == SCM_OK);
        free(w);
    }
}

#endif
