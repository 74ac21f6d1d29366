s1xs2 = executable('scm-example-s1xs2', 's1xs2.c', dependencies: scm_dep)
if get_option('tests').allowed()
  test('example-s1xs2', s1xs2, suite: 'examples')
endif

arm = executable('scm-example-arm', 'arm.c', 'arm_model.c', dependencies: [scm_dep, m_dep])
if get_option('tests').allowed()
  test('example-arm', arm, suite: 'examples')
endif
