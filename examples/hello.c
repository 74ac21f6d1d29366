/* hello.c: the README's program. Loads a scene file, drags its "hand" to
 * (150, 200) as one tug, and prints the scene's new state. */
#include <stdio.h>
#include <scm/scm.h>

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "examples/arm.json";
    const double goal[2] = {150, 200};
    scm_file *file = NULL;
    scm_scene *scene;
    scm_tug_report report = scm_tug_report_init();
    scm_error err;
    size_t hand;
    char spec[1024];
    if (scm_file_load(NULL, path, &file, &err) != SCM_OK) {
        /* scm_file_load: cannot open 'arm.json': ENOENT: no such file or directory */
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    scene = scm_file_scene(file);
    if (scm_scene_tug_point_index(scene, "hand", &hand, &err) != SCM_OK ||
        scm_scene_tug(scene, hand, goal, NULL, 0, NULL, &report, &err) != SCM_OK) {
        fprintf(stderr, "%s\n", err.message); /* no tug point named 'hand' */
        scm_file_destroy(file);
        return 1;
    }
    scm_scene_get_spec(scene, spec, sizeof spec, NULL, NULL);
    printf("%s\nresidual %.3g (%s)\n", spec, report.residual_after,
           report.stop == SCM_TUG_CONVERGED ? "reached" : "a local optimum short of it");
    scm_file_destroy(file);
    return 0;
}
