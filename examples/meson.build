s1xs2 = executable('scm-example-s1xs2', 's1xs2.c', dependencies: scm_dep)
if get_option('tests').allowed()
  test('example-s1xs2', s1xs2, suite: 'examples')
endif
