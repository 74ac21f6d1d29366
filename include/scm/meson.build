features = configuration_data()
features.set10('SCM_HAS_CAIRO', cairo_dep.found())
features.set10('SCM_HAS_LAPACKE', lapacke_dep.found())
features.set10('SCM_HAS_JSON', have_json)
features.set10('SCM_HAS_GLU', glu_dep.found())
features.set('SCM_VERSION_MAJOR', version_parts[0])
features.set('SCM_VERSION_MINOR', version_parts[1])
features.set('SCM_VERSION_MICRO', version_parts[2])
features.set_quoted('SCM_VERSION_STRING', meson.project_version())

# Generated beside the sources' layout (build/include/scm/) so that
# <scm/scm_features.h> resolves in the build tree as it does once installed.
scm_features_h = configure_file(
  input: 'scm_features.h.in',
  output: 'scm_features.h',
  configuration: features,
  install: true,
  install_dir: get_option('includedir') / 'scm')

public_headers = files(
  'scm.h',
  'scm_common.h',
  'scm_complex.h',
  'scm_space.h',
  'scm_state.h',
  'scm_model.h',
  'scm_tug.h',
  'scm_hysteresis.h',
  'scm_graphic.h',
  'scm_mesh.h',
  'scm_scene.h',
  'scm_clip.h',
  'scm_behavior.h',
)
if cairo_dep.found()
  public_headers += files('scm_cairo.h')
endif
if have_json
  public_headers += files('scm_file.h')
endif
install_headers(public_headers, subdir: 'scm')
