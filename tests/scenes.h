/* scenes.h: small scenes for the rendering tests, each a graphic and a
 * configuration (and a draw order where it has one). */
#ifndef SCM_TEST_SCENES_H
#define SCM_TEST_SCENES_H

#include <scm/scm.h>

typedef struct scene {
    const char *name;
    scm_graphic *graphic;
    double config[32];
    size_t n_config;
    int32_t order[8];
    size_t n_order; /* 0: document order */
    int fit;        /* drawn fitted into the view, not in pixel units */
} scene;

/* Number of scenes, and scene i built into *s (free with scene_free). */
size_t scene_count(void);
void scene_build(size_t i, scene *s);
void scene_free(scene *s);

#endif
