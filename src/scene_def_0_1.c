/* scene_def_0_1.c: scm_scene_default_def as 0.1 exported it, for hosts
 * built against 0.1's headers. 0.1's scm_scene_def was 16 bytes (returned
 * in registers on x86-64 and AArch64); 0.2 appended share_scratch, and a
 * 24-byte struct is returned through memory the caller provides, so the
 * 0.2 function would write through a pointer a 0.1 host never passed.
 * This file therefore does not include scm_scene.h (where the name is a
 * macro for scm_scene_def_init) and declares 0.1's struct itself;
 * scm_scene_create takes its struct_size of 16 as an older caller's (the
 * members after it keep their defaults). */
#include <string.h>

#include <scm/scm_common.h>

typedef struct scm_scene_def {
    size_t struct_size;
    const scm_allocator *allocator;
} scm_scene_def;

SCM_API scm_scene_def scm_scene_default_def(void);

scm_scene_def scm_scene_default_def(void)
{
    scm_scene_def def;
    memset(&def, 0, sizeof def);
    def.struct_size = sizeof def;
    return def;
}
