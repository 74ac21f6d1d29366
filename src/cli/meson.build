# Installed under any prefix, the programs find the libscm installed with
# them: an rpath relative to their own folder ($ORIGIN/../lib/...), which
# also holds when the tree is moved or installed with --destdir. Windows
# finds the DLL beside them in bin/.
tool_rpath = ''
if host_machine.system() not in ['windows', 'cygwin']
  origin = host_machine.system() == 'darwin' ? '@loader_path' : '$ORIGIN'
  bindir = get_option('bindir')
  libdir = get_option('libdir')
  if bindir.startswith('/') or libdir.startswith('/')
    tool_rpath = get_option('prefix') / libdir
  else
    up = ''
    foreach part : bindir.split('/')
      if part not in ['', '.']
        up += '../'
      endif
    endforeach
    tool_rpath = origin / up + libdir
  endif
endif

scm_tool = executable('scm', 'scm.c', 'child.c', 'os.c',
  dependencies: [scm_dep, jansson_private_dep, m_dep],
  install: true,
  install_rpath: tool_rpath)
scm_play = executable('scm-play', 'scm_play.c', 'player.c', 'os.c',
  dependencies: [scm_dep, m_dep],
  install: true,
  install_rpath: tool_rpath)

# The viewer: a window (SDL2) drawn by cairo, where tug points are dragged.
# Without cairo (-Dcairo=disabled) it is left out and cairo is not looked
# for again.
viewer_option = get_option('viewer').require(cairo_dep.found(),
  error_message: 'scm-view draws with cairo (-Dcairo)')
sdl2_dep = dependency('sdl2', required: viewer_option)
if sdl2_dep.found()
  scm_view = executable('scm-view', 'scm_view.c', 'diagram.c', 'player.c', 'os.c',
    dependencies: [scm_dep, sdl2_dep, cairo_dep, m_dep],
    install: true,
    install_rpath: tool_rpath)
endif
