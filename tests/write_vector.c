/* write_vector: writes every test scene as SVG and PDF into a folder, for
 * check_vector.py to parse. Usage: write_vector DIR */
#include <stdio.h>

#include <scm/scm_cairo.h>

#include "scenes.h"
#include "support.h"

int main(int argc, char **argv)
{
    size_t i;
    if (argc != 2) {
        fprintf(stderr, "usage: write_vector DIR\n");
        return 2;
    }
    for (i = 0; i < scene_count(); i++) {
        scene s;
        scm_display_list *dl = NULL;
        scm_error err;
        char path[1024];
        scene_build(i, &s);
        if (scm_display_list_create(NULL, &dl, &err) != SCM_OK ||
            scm_graphic_render(s.graphic, s.config, s.n_config, s.n_order ? s.order : NULL,
                               s.n_order, dl, &err) != SCM_OK)
            goto fail;
        snprintf(path, sizeof path, "%s/%s.svg", argv[1], s.name);
        if (scm_cairo_write_file(dl, SCM_FORMAT_SVG, path, NULL, &err) != SCM_OK)
            goto fail;
        snprintf(path, sizeof path, "%s/%s.pdf", argv[1], s.name);
        if (scm_cairo_write_file(dl, SCM_FORMAT_PDF, path, NULL, &err) != SCM_OK)
            goto fail;
        printf("%s %zu\n", s.name, scm_display_list_count(dl));
        fflush(stdout);
        scm_display_list_destroy(dl);
        scene_free(&s);
        continue;
    fail:
        fprintf(stderr, "write_vector: %s: %s\n", s.name, err.message);
        return 1;
    }
    cairo_debug_reset_static_data(); /* cairo's caches, so leak checks see ours only */
    return 0;
}
