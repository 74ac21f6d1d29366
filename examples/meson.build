s1xs2 = executable('scm-example-s1xs2', 's1xs2.c', dependencies: scm_dep)
if get_option('tests').allowed()
  test('example-s1xs2', s1xs2, suite: 'examples')
endif

arm = executable('scm-example-arm', 'arm.c', 'arm_model.c', dependencies: [scm_dep, m_dep])
if get_option('tests').allowed()
  test('example-arm', arm, suite: 'examples')
endif

if have_json # the README's program: a scene file, one tug
  hello = executable('scm-example-hello', 'hello.c', dependencies: scm_dep)
  # A host that draws the display list itself, without cairo.
  raster = executable('scm-example-raster-host', 'raster_host.c',
    dependencies: [scm_dep, m_dep])
  if get_option('tests').allowed()
    test('example-raster-host', raster, suite: 'examples',
      args: [meson.project_source_root() / 'examples' / 'wheel.json',
             meson.current_build_dir() / 'wheel-raster.ppm', '200', '120'])
  endif
  if get_option('tests').allowed()
    test('example-hello', hello, suite: 'examples',
      args: [meson.project_source_root() / 'examples' / 'arm.json'])
  endif
endif

# The GPU host (SDL2's renderer or OpenGL ES 2, from meshes; no cairo):
# built when SDL2 and GLES2 are there; run under Xvfb by
# bindings/python/tests/test_gpu_host.py.
sdl2_dep = dependency('sdl2', version: '>=2.0.18', required: false)
glesv2_dep = dependency('glesv2', required: false)
if have_json and sdl2_dep.found() and glesv2_dep.found()
  gpu_host = executable('scm-example-gpu-host', 'gpu_host.c',
    dependencies: [scm_dep, sdl2_dep, glesv2_dep, m_dep])
endif
