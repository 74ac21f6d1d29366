scm_tool = executable('scm', 'scm.c',
  dependencies: [scm_dep, jansson_dep, m_dep],
  install: true)
scm_play = executable('scm-play', 'scm_play.c', 'player.c',
  dependencies: [scm_dep, m_dep],
  install: true)
