scm_tool = executable('scm', 'scm.c',
  dependencies: [scm_dep, jansson_dep, m_dep],
  install: true)
