/* diagram_layout.h: the layout of a factor's complex in a state-space
 * diagram, shared by scm-view (diagram.c, cairo) and the web build
 * (bindings/js, Canvas2D). */
#ifndef SCM_CLI_DIAGRAM_LAYOUT_H
#define SCM_CLI_DIAGRAM_LAYOUT_H

#include <scm/scm.h>

/* Positions p[symbol] in about a unit square, by classical
 * multidimensional scaling of the symbols' distances along the complex's
 * edges (symbols sharing a simplex are 1 apart): chains come out straight,
 * rings round, a kite as a kite. The two leading eigenvectors of the
 * double-centred squared distances, by power iteration from fixed starts,
 * so the layout is the same every run and on every machine. */
void diagram_symbol_layout(const scm_complex *c, double (*p)[2]);

#endif
