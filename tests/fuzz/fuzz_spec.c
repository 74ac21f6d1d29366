/* fuzz_spec: the state-spec parser on the cartoon character (12 factors).
 * A spec is either refused, leaving the state exactly as it was, or
 * accepted, and then the state's own spec reads back to the same state. */
#include "fuzz_common.h"

#include "cartoon_json.h" /* the sample, as a string: no file at run time */

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);

static scm_file *scene_file(void)
{
    static scm_file *f;
    if (f == NULL)
        FUZZ_ASSERT(scm_file_load_buffer(NULL, cartoon_json, sizeof cartoon_json - 1,
                                         "cartoon.json", &f, NULL) == SCM_OK);
    return f;
}

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    scm_scene *sc = scm_file_scene(scene_file());
    char *spec = malloc(size + 1), before[8192], after[8192], again[8192];
    FUZZ_ASSERT(spec != NULL);
    memcpy(spec, data, size);
    spec[size] = '\0';
    FUZZ_ASSERT(scm_scene_get_spec(sc, before, sizeof before, NULL, NULL) == SCM_OK);
    if (scm_scene_set_spec(sc, spec, NULL) != SCM_OK) {
        FUZZ_ASSERT(scm_scene_get_spec(sc, after, sizeof after, NULL, NULL) == SCM_OK);
        FUZZ_ASSERT(strcmp(before, after) == 0); /* refused: nothing changed */
    } else {
        fuzz_check_scene_state(sc);
        FUZZ_ASSERT(scm_scene_get_spec(sc, after, sizeof after, NULL, NULL) == SCM_OK);
        FUZZ_ASSERT(scm_scene_set_spec(sc, after, NULL) == SCM_OK);
        FUZZ_ASSERT(scm_scene_get_spec(sc, again, sizeof again, NULL, NULL) == SCM_OK);
        FUZZ_ASSERT(strcmp(after, again) == 0); /* the spec reads back exactly */
        FUZZ_ASSERT(scm_scene_set_spec(sc, before, NULL) == SCM_OK);
    }
    free(spec);
    return 0;
}
