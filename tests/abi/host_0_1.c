/* host_0_1.c: a host as 0.1 built it, for tests/consumer_check.sh, which
 * compiles it against 0.1's headers (taken from the commit that stored
 * 0.1's ABI baseline) and runs it against the library being tested. It
 * uses every initialiser 0.1 had (by value, so their return conventions
 * must still match 0.1's struct sizes), passes 0.1-sized option structs,
 * and checks that the calls behave. Exit 0 when all did; else it names the
 * first that did not. */
#include <stdio.h>
#include <string.h>

#include <scm/scm.h>

#define FAIL(what)                                                            \
    do {                                                                      \
        fprintf(stderr, "host_0_1: %s\n", what);                              \
        return 1;                                                             \
    } while (0)

/* The defaults each 0.1 initialiser returns: struct_size is what this
 * host's header says. */
static int check_initialisers(void)
{
    scm_scene_def scene = scm_scene_default_def();
    scm_tug_options tug = scm_tug_default_options();
    scm_tug_report report = scm_tug_report_init();
    scm_tugger_def tugger = scm_tugger_default_def();
    scm_complex_def complex = scm_complex_default_def();
    if (scene.struct_size != sizeof scene || scene.allocator != NULL)
        FAIL("scm_scene_default_def: not 0.1's struct");
    if (tug.struct_size != sizeof tug || tug.max_iterations == 0)
        FAIL("scm_tug_default_options: not 0.1's struct");
    if (report.struct_size != sizeof report)
        FAIL("scm_tug_report_init: not 0.1's struct");
    if (tugger.struct_size != sizeof tugger || complex.struct_size != sizeof complex)
        FAIL("scm_tugger_default_def or scm_complex_default_def: not 0.1's struct");
    return 0;
}

/* A scene made with 0.1's def, and a tug with 0.1's options and report. */
static int check_calls(void)
{
    static const char *const symbols[] = {"a", "b"};
    static const char *const members[] = {"a", "b"};
    static const size_t sizes[] = {2};
    static const char *const params[] = {"x"};
    static const double configs[] = {0.0, 1.0};
    static const size_t rows[] = {0};
    const double goal[] = {0.75};
    scm_scene_def sdef = scm_scene_default_def();
    scm_tug_options opts = scm_tug_default_options();
    scm_tug_report report = scm_tug_report_init();
    scm_scene *scene = NULL;
    scm_complex *c = NULL;
    scm_space *space = NULL;
    scm_model *model = NULL;
    scm_state *state = NULL;
    scm_tugger *tugger = NULL;
    double x = 0;
    scm_error err;
    int ok;
    if (scm_scene_create(&sdef, &scene, &err) != SCM_OK)
        FAIL(err.message);
    scm_scene_destroy(scene);
    ok = scm_complex_create_named(NULL, 2, symbols, 1, sizes, members, &c, &err) == SCM_OK &&
         scm_space_create(NULL, 1, &c, NULL, &space, &err) == SCM_OK &&
         scm_model_create(NULL, space, 1, params, &model, &err) == SCM_OK &&
         scm_model_set_vertices(model, configs, 2, &err) == SCM_OK &&
         scm_state_create(NULL, space, &state, &err) == SCM_OK &&
         scm_tugger_create(NULL, space, 1, &tugger, &err) == SCM_OK &&
         scm_tugger_tug_params(tugger, state, model, rows, 1, goal, NULL, &opts, &report,
                               &err) == SCM_OK &&
         scm_model_eval(model, state, &x, 1, &err) == SCM_OK;
    scm_tugger_destroy(tugger);
    scm_state_destroy(state);
    scm_model_destroy(model);
    scm_space_destroy(space);
    scm_complex_destroy(c);
    if (!ok)
        FAIL(err.message);
    if (report.stop != SCM_TUG_CONVERGED || x < 0.75 - 1e-9 || x > 0.75 + 1e-9)
        FAIL("the tug with 0.1's options did not reach its goal");
    return 0;
}

int main(void)
{
    /* Built with 0.1's headers, running on a newer library. */
    if (SCM_VERSION != SCM_VERSION_ENCODE(0, 1, 0))
        FAIL("not compiled against 0.1's headers");
    if (scm_version() < SCM_VERSION_ENCODE(0, 2, 0))
        FAIL("the library is older than 0.2");
    if (check_initialisers() != 0 || check_calls() != 0)
        return 1;
    printf("host_0_1: 0.1's host ran against %s\n", scm_version_string());
    return 0;
}
