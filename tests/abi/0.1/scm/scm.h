/* scm.h: libscm, simplicial configuration modeling.
 *
 * Include this one header. The pipeline of the paper (Ngo et al., SIGGRAPH
 * 2000, figure 2) reads left to right through the modules:
 *
 *   scm_complex.h  simplicial complexes: symbols and top-level simplices
 *   scm_space.h    state spaces: cross products of complexes, vertices, zones
 *   scm_state.h    states: per factor an owning simplex and its weights
 *   scm_model.h    the re-parameterization map: state -> configuration
 *   scm_tug.h      tugging: the inverse map, configuration change -> state
 *   scm_hysteresis.h  relative vs actual values; model instances
 *   scm_graphic.h  the rendering map: frames, paths, display lists, tug points
 *   scm_scene.h    scenes: shared factors, model instances, tugging, stepping
 *   scm_clip.h     clip motions: keyed factor states, playback, recording
 *   scm_behavior.h behaviours: oscillator, mass-spring, squash and stretch
 *
 * scm_common.h holds what they share: status codes, errors, allocators,
 * limits, and the version. scm_features.h says which optional parts
 * (SCM_HAS_CAIRO, SCM_HAS_LAPACKE, SCM_HAS_JSON) this build has; with
 * SCM_HAS_JSON, scm_file.h (scene files) is included too. scm_cairo.h (the
 * cairo backend) is included on its own, as it needs cairo's headers.
 */
#ifndef SCM_H
#define SCM_H

#include "scm_features.h"
#include "scm_common.h"
#include "scm_complex.h"
#include "scm_space.h"
#include "scm_state.h"
#include "scm_model.h"
#include "scm_tug.h"
#include "scm_hysteresis.h"
#include "scm_graphic.h"
#include "scm_scene.h"
#include "scm_clip.h"
#include "scm_behavior.h"
#if SCM_HAS_JSON
#include "scm_file.h"
#endif

#endif
