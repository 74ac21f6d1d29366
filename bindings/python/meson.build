# The Python package: a cffi extension (API mode, out of line) over the
# static library, and the pure-Python layer. Built by meson-python
# (pip install .), which sets -Dpython=enabled.
py = import('python').find_installation(pure: false)

cffi_source = custom_target('scm-cffi-source',
  input: 'build_cffi.py',
  output: '_scm_cffi.c',
  depend_files: public_headers,
  command: [py, '@INPUT@', ' '.join(cc.cmd_array()),
            meson.project_source_root() / 'include',
            meson.project_build_root() / 'include', '@OUTPUT@'])

# The static library's scm_* symbols stay inside the module, so it cannot
# clash with a libscm.so that the same process loads.
hide_static = cc.get_supported_link_arguments('-Wl,--exclude-libs,ALL')

py.extension_module('_scm_cffi', cffi_source,
  include_directories: scm_inc,
  link_with: scm_static_lib,
  dependencies: [py.dependency(), scm_deps],
  # A declaration that disagrees with the header is a compile error.
  c_args: ['-DSCM_STATIC', # the static library: no dllimport on Windows
           '-Werror=incompatible-pointer-types', '-Werror=int-conversion',
           '-Wno-unused-parameter', '-Wno-missing-field-initializers'],
  override_options: ['warning_level=1'],
  gnu_symbol_visibility: 'hidden',
  link_args: hide_static,
  install: true,
  install_tag: 'python-runtime',
  subdir: 'scm')

py.install_sources(
  'src/scm/__init__.py',
  'src/scm/__main__.py',
  'src/scm/_base.py',
  'src/scm/_core.py',
  'src/scm/_graphic.py',
  'src/scm/_mesh.py',
  'src/scm/_scene.py',
  'src/scm/svg_import.py',
  'src/scm/widget.py',
  'src/scm/widget.mjs',
  'src/scm/py.typed',
  files('../js/draw.mjs'), # the web player's painter, shared by the widget
  subdir: 'scm')

# The sample scenes ship inside the package (scm.examples.path("arm")).
py.install_sources('src/scm/examples/__init__.py', subdir: 'scm/examples')
py.install_sources(
  files(
    '../../examples/arm.json',
    '../../examples/beach.json',
    '../../examples/bounce.json',
    '../../examples/cartoon.json',
    '../../examples/fern.json',
    '../../examples/s1xs2.json',
    '../../examples/trapeze.json',
    '../../examples/walker.json',
    '../../examples/wheel.json',
  ),
  subdir: 'scm/examples')
