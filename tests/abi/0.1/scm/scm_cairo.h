/* scm_cairo.h: the optional cairo backend: draws display lists on any
 * cairo_t, and writes PNG, SVG and PDF files or streams.
 *
 * Only present when libscm was built with cairo (SCM_HAS_CAIRO is 1);
 * hosts with a renderer of their own read display lists instead. */
#ifndef SCM_CAIRO_H
#define SCM_CAIRO_H

#include "scm_graphic.h"

#if !SCM_HAS_CAIRO
#error "this libscm was built without cairo (-Dcairo=disabled): scm_cairo.h is not available"
#endif

#include <cairo.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Draws the list on cr in cr's current user space (picture coordinates),
 * fills before strokes, path and group opacity applied as a whole (a
 * half-transparent path with fill and stroke shows no seam). cr's state is
 * saved and restored. SCM_ERR_IO carries cairo's own error. */
SCM_API scm_status scm_cairo_draw(const scm_display_list *list, cairo_t *cr,
                                  scm_error *err);

typedef enum scm_image_format {
    SCM_FORMAT_PNG = 0,
    SCM_FORMAT_SVG = 1,
    SCM_FORMAT_PDF = 2
} scm_image_format;

typedef struct scm_render_options {
    size_t struct_size;     /* sizeof(scm_render_options) */
    int width, height;      /* pixels (PNG, RGBA) or points (SVG, PDF); 256 x 256 */
    int fit;                /* 1 (default): scale the list's bounds into the view,
                               centred, within margin; 0: use `view` */
    double margin;          /* for fit, in output units; default 8 */
    double view[6];         /* for !fit: picture -> output affine (as in
                               scm_graphic.h); default identity */
    double background[4];   /* RGBA, default transparent */
} scm_render_options;

SCM_API scm_render_options scm_render_default_options(void);

/* cairo allocates its surfaces and contexts with malloc, not with the
 * list's allocator (cairo has no hooks); its running out of memory is
 * SCM_ERR_NO_MEMORY. */

/* Writes the list as an image of the given format to fn, or to the file at
 * path (replaced atomically, as scm_file_save does). opts may be NULL. */
SCM_API scm_status scm_cairo_write(const scm_display_list *list, scm_image_format format,
                                   const scm_render_options *opts, scm_write_fn fn,
                                   void *closure, scm_error *err);
SCM_API scm_status scm_cairo_write_file(const scm_display_list *list,
                                        scm_image_format format, const char *path,
                                        const scm_render_options *opts, scm_error *err);

/* Renders into caller memory as straight (not premultiplied) RGBA, 8 bits a
 * channel, rows top to bottom: len must be width * height * 4. */
SCM_API scm_status scm_cairo_render_rgba(const scm_display_list *list,
                                         const scm_render_options *opts,
                                         unsigned char *rgba, size_t len, scm_error *err);

#ifdef __cplusplus
}
#endif

#endif
