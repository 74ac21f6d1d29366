/* fuzz_load: the scene loader from bytes, then everything a host does with
 * what it loaded: save and reload (the same state), evaluate every model,
 * tug every tug point, play every clip, step, render. Any crash, hang,
 * sanitizer report or broken invariant is a bug. */
#include "fuzz_common.h"

/* The list as a GPU host meshes it: indices within the vertices, every
 * vertex finite, layers balanced, or a refusal. */
static void check_mesh(const scm_display_list *dl)
{
    scm_mesh *mesh = NULL;
    scm_mesh_options o = scm_mesh_default_options();
    size_t i, depth = 0;
    o.max_vertices = 1 << 18; /* keep runs fast */
    if (scm_display_list_fit(dl, 256, 256, 8, o.transform, NULL) != SCM_OK ||
        scm_mesh_create(NULL, &mesh, NULL) != SCM_OK)
        return;
    if (scm_mesh_build(mesh, dl, &o, NULL, NULL) == SCM_OK) {
        const float *xy = scm_mesh_xy(mesh);
        const uint32_t *idx = scm_mesh_indices(mesh);
        size_t nv = scm_mesh_vertex_count(mesh);
        FUZZ_ASSERT(scm_mesh_index_count(mesh) % 3 == 0);
        for (i = 0; i < scm_mesh_index_count(mesh); i++)
            FUZZ_ASSERT(idx[i] < nv);
        for (i = 0; i < 2 * nv; i++)
            FUZZ_ASSERT(!isnan(xy[i]));
        for (i = 0; i < scm_mesh_batch_count(mesh); i++) {
            scm_mesh_batch b = scm_mesh_batch_init();
            FUZZ_ASSERT(scm_mesh_batch_get(mesh, i, &b, NULL) == SCM_OK);
            if (b.kind == SCM_MESH_LAYER_BEGIN)
                depth++;
            else if (b.kind == SCM_MESH_LAYER_END)
                FUZZ_ASSERT(depth-- > 0);
        }
        FUZZ_ASSERT(depth == 0);
    } else {
        FUZZ_ASSERT(scm_mesh_vertex_count(mesh) == 0 && scm_mesh_batch_count(mesh) == 0);
    }
    scm_mesh_destroy(mesh);
}

static void exercise(scm_file *f)
{
    scm_scene *sc = scm_file_scene(f);
    scm_display_list *dl = NULL;
    size_t m, p, c, k;
    fuzz_check_scene_state(sc);
    for (m = 0; m < scm_scene_model_count(sc); m++) {
        size_t n = scm_model_param_count(scm_instance_model(scm_scene_model_instance(sc, m)));
        double *q = calloc(n + 1, sizeof *q);
        FUZZ_ASSERT(q != NULL);
        if (scm_scene_model_eval(sc, m, q, n, NULL) == SCM_OK)
            for (k = 0; k < n; k++)
                FUZZ_ASSERT(!isnan(q[k]));
        free(q);
    }
    for (p = 0; p < scm_scene_tug_point_count(sc) && p < 8; p++) {
        double xy[2];
        if (scm_scene_tug_point_position(sc, p, xy, NULL) == SCM_OK) {
            xy[0] += 7.5;
            xy[1] -= 3.25;
            scm_scene_tug(sc, p, xy, NULL, 0, NULL, NULL, NULL);
            fuzz_check_scene_state(sc);
        }
    }
    for (c = 0; c < scm_file_clip_count(f) && c < 4; c++)
        scm_scene_play_clip(sc, scm_file_clip(f, c), NULL, NULL, scm_scene_time(sc), 1, NULL,
                            NULL);
    for (k = 0; k < 10; k++) {
        if (scm_scene_tug_point_count(sc) > 0) {
            double goal[2] = {(double)k, -(double)k};
            scm_scene_request_tug(sc, 0, goal, NULL);
        }
        if (scm_scene_step(sc, 1.0 / 30.0, NULL) != SCM_OK)
            break;
        fuzz_check_scene_state(sc);
    }
    if (scm_display_list_create(NULL, &dl, NULL) == SCM_OK) {
        if (scm_scene_render(sc, dl, NULL) == SCM_OK)
            check_mesh(dl);
        scm_display_list_destroy(dl);
    }
}

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);

#ifdef SCM_FUZZ_LIBFUZZER
size_t LLVMFuzzerMutate(unsigned char *data, size_t size, size_t max_size);
size_t LLVMFuzzerCustomMutator(unsigned char *data, size_t size, size_t max_size,
                               unsigned int seed);

/* Byte mutations of a scene almost always break its JSON or its structure
 * (lengths follow from the complexes), so nearly every input stopped in
 * the loader. Half the mutations here change only digits, one to three of
 * them: the document mostly stays a scene, with other numbers, and goes on
 * to be tugged, stepped and rendered. The other half are libFuzzer's own. */
size_t LLVMFuzzerCustomMutator(unsigned char *data, size_t size, size_t max_size,
                               unsigned int seed)
{
    size_t digits = 0, i, k, changes = 1 + (seed >> 1) % 3;
    unsigned long rng = seed;
    if (seed % 2 == 0)
        return LLVMFuzzerMutate(data, size, max_size);
    for (i = 0; i < size; i++)
        digits += data[i] >= '0' && data[i] <= '9';
    if (digits == 0)
        return LLVMFuzzerMutate(data, size, max_size);
    for (k = 0; k < changes; k++) {
        size_t pick, seen = 0;
        rng = rng * 6364136223846793005ul + 1442695040888963407ul;
        pick = (size_t)(rng >> 33) % digits;
        for (i = 0; i < size; i++)
            if (data[i] >= '0' && data[i] <= '9' && seen++ == pick) {
                data[i] = (unsigned char)('0' + (rng >> 20) % 10);
                break;
            }
    }
    return size;
}
#endif

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    scm_file_def def = scm_file_default_def();
    scm_file *f = NULL, *again = NULL;
    memory_sink saved = {NULL, 0, 0};
    char spec_a[4096], spec_b[4096];
    def.max_items = 4096; /* big scenes are slow, not wrong: keep runs fast */
    if (scm_file_load_buffer(&def, (const char *)data, size, "fuzz", &f, NULL) != SCM_OK) {
        FUZZ_ASSERT(f == NULL);
        return 0;
    }
    /* Saving and loading again gives the same state. */
    FUZZ_ASSERT(scm_file_write(f, memory_sink_write, &saved, NULL) == SCM_OK);
    FUZZ_ASSERT(scm_file_load_buffer(NULL, saved.data, saved.len, "saved", &again, NULL) ==
                SCM_OK);
    FUZZ_ASSERT(scm_scene_get_spec(scm_file_scene(f), spec_a, sizeof spec_a, NULL, NULL) ==
                SCM_OK);
    FUZZ_ASSERT(scm_scene_get_spec(scm_file_scene(again), spec_b, sizeof spec_b, NULL, NULL) ==
                SCM_OK);
    FUZZ_ASSERT(strcmp(spec_a, spec_b) == 0);
    scm_file_destroy(again);
    free(saved.data);
    exercise(f);
    scm_file_destroy(f);
    return 0;
}
