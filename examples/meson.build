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
