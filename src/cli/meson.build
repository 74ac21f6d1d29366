scm_tool = executable('scm', 'scm.c', 'child.c', 'os.c',
  dependencies: [scm_dep, jansson_private_dep, m_dep],
  install: true)
scm_play = executable('scm-play', 'scm_play.c', 'player.c', 'os.c',
  dependencies: [scm_dep, m_dep],
  install: true)

# The viewer: a window (SDL2) drawn by cairo, where tug points are dragged.
sdl2_dep = dependency('sdl2', required: get_option('viewer'))
cairo_direct = dependency('cairo', required: get_option('viewer'))
if sdl2_dep.found() and cairo_direct.found() and cairo_dep.found()
  scm_view = executable('scm-view', 'scm_view.c', 'diagram.c', 'player.c', 'os.c',
    dependencies: [scm_dep, sdl2_dep, cairo_direct, m_dep],
    install: true)
endif
