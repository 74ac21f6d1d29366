/* diagram.h: state-space diagrams for scm-view: each factor's complex
 * flattened into a cell of the panel (symbols placed by multidimensional
 * scaling of their distances along its edges, simplices drawn as filled
 * polygons, as in the paper's Figure 5), the state as a dot, and clicks turned back into
 * the factor's state. */
#ifndef SCM_CLI_DIAGRAM_H
#define SCM_CLI_DIAGRAM_H

#include <cairo.h>

#include <scm/scm.h>

#define DIAGRAM_TITLE 18 /* pixels above a cell's diagram for the factor's name */
#define DIAGRAM_PAD 6    /* pixels between the label boxes and the cell's sides */
#define DIAGRAM_FONT 10  /* the symbols' names' largest font */

typedef struct diagram {
    size_t factor, n_symbols;
    double (*pos)[2]; /* per symbol, window pixels */
    double cell[4];   /* x, y, width, height */
    double scale;     /* window pixels per unit of scm_complex_layout */
} diagram;

/* Where a symbol's name is written: from (x, y) on the baseline in a font
 * of `size`, its ink within box (x0, y0, x1, y1). */
typedef struct diagram_label {
    double x, y, size, box[4];
} diagram_label;

typedef struct diagrams {
    diagram *d;
    size_t n;
} diagrams;

/* Lays out every factor of the scene in the panel at (x, y, w, h),
 * replacing what dg held. */
void diagrams_layout(diagrams *dg, const scm_scene *sc, double x, double y, double w,
                     double h);
void diagrams_free(diagrams *dg);
/* Places symbol i's name (its text `name`) under its dot, inside the label
 * box scm_complex_layout keeps clear (scm_complex.h), at the largest font up
 * to DIAGRAM_FONT whose ink fits: no two names overlap. cr measures the
 * text (its font face is the one drawn with); its font size is changed. */
void diagram_label_place(const diagram *d, const char *name, size_t i, cairo_t *cr,
                         diagram_label *out);
/* Draws them, the factors whose bit is set in `locked` marked locked. */
void diagrams_draw(const diagrams *dg, const scm_scene *sc, unsigned long locked, cairo_t *cr);
/* A click at (x, y): sets the factor of the cell under it to the nearest
 * point of its complex and returns the factor, or -1 outside every cell. */
int diagrams_click(const diagrams *dg, scm_scene *sc, double x, double y);
/* Sets factor f to the nearest point of its complex to (x, y). */
void diagrams_set(const diagrams *dg, scm_scene *sc, size_t f, double x, double y);

#endif
