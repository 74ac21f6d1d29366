scm_sources = files(
  'common.c',
  'complex_layout.c',
  'detmath.c',
  'file_output.c',
  'complex.c',
  'space.c',
  'state.c',
  'model.c',
  'model_block.c',
  'pinv.c',
  'tug.c',
  'tug_step.c',
  'tug_zone.c',
  'hysteresis.c',
  'affine.c',
  'graphic.c',
  'mesh.c', 'mesh_buffer.c', 'mesh_flatten.c', 'mesh_stroke.c',
  'graphic_frames.c',
  'scene.c', 'scene_attach.c', 'scene_clone.c', 'scene_def_0_1.c',
  'clip.c',
  'behavior.c',
)

scm_deps = [m_dep]
if lapacke_dep.found()
  scm_deps += lapacke_dep
endif
if cairo_dep.found()
  scm_sources += files('render_cairo.c')
  scm_deps += cairo_dep
endif
if glu_dep.found()
  scm_sources += files('mesh_fill.c')
  scm_deps += glu_dep
endif
scm_link_whole = []
scm_inc_private = []
if have_json
  # Scene files parse with a private copy of jansson (third_party/jansson):
  # its allocator hooks are libscm's alone, so they can be the caller's.
  # They are io_json_memory.c's from the start (the copy's memory.c calls
  # them), so that file is built into the copy: the scm tool links it too.
  json_memory_lib = static_library('scm_json_memory', 'io_json_memory.c',
    include_directories: [scm_inc, include_directories('third_party/jansson')],
    gnu_symbol_visibility: 'hidden',
    pic: true)
  subdir('third_party/jansson')
  scm_sources += files('io_json_locate.c', 'io_json_read.c', 'io_json_read_behaviors.c',
                       'io_json_read_clips.c', 'io_json_read_draw_order.c',
                       'io_json_read_factors.c', 'io_json_read_graphics.c',
                       'io_json_read_models.c', 'io_json_read_tug_points.c',
                       'io_json_read_values.c', 'io_json_write.c')
  scm_link_whole += jansson_private_lib
  scm_inc_private += jansson_inc
endif

# SCM_BUILDING_SHARED selects dllexport on Windows; elsewhere SCM_API is
# default visibility and everything else is hidden.
if is_wasm
  # WebAssembly has no shared libraries: the static one is linked into the
  # module that bindings/js loads.
  scm_lib = static_library('scm', scm_sources,
    include_directories: [scm_inc, scm_inc_private],
    dependencies: scm_deps,
    link_whole: scm_link_whole,
    gnu_symbol_visibility: 'hidden')
  scm_static_lib = scm_lib
else
  # ELF linkers version every symbol (libscm.map); others export SCM_API.
  version_script = meson.current_source_dir() / 'libscm.map'
  version_args = cc.has_link_argument('-Wl,--version-script=' + version_script) and \
    host_machine.system() != 'windows' ? ['-Wl,--version-script=' + version_script] : []
  scm_lib = both_libraries('scm', scm_sources,
    include_directories: [scm_inc, scm_inc_private],
    dependencies: scm_deps,
    link_whole: scm_link_whole,
    c_args: ['-DSCM_BUILDING_SHARED'],
    link_args: version_args,
    link_depends: 'libscm.map',
    gnu_symbol_visibility: 'hidden',
    version: meson.project_version(),
    soversion: scm_soversion,
    install: true)
  scm_static_lib = scm_lib.get_static_lib()
endif

scm_dep = declare_dependency(
  link_with: scm_lib,
  include_directories: scm_inc,
  dependencies: scm_deps)
meson.override_dependency('scm', scm_dep)

pkg = import('pkgconfig')
pkg.generate(scm_lib,
  name: 'scm',
  filebase: 'scm',
  description: 'Simplicial configuration modeling: state spaces, multilinear maps, tugging',
  # scm_cairo.h includes cairo.h: pkg-config --cflags takes cairo's flags
  # from Requires.private too, and only static links need its libraries.
  requires_private: (cairo_dep.found() ? ['cairo'] : []) + (glu_dep.found() ? ['glu'] : []),
  libraries_private: ['-lm'])

# The programs: a top-level build makes and installs them; a game that
# takes libscm as a subproject gets the library alone unless it asks
# (-Dlibscm:tools=enabled).
tools_option = get_option('tools')
if tools_option.enabled() and (not have_json or is_wasm)
  error('-Dtools=enabled needs scene files (-Djson) and a system with processes (not WASI)')
endif
build_tools = have_json and not is_wasm and \
  (tools_option.enabled() or (tools_option.auto() and not meson.is_subproject()))
if build_tools
  subdir('cli')
elif get_option('viewer').enabled()
  error('-Dviewer=enabled needs the tools (-Dtools, -Djson)')
endif
