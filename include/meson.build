subdir('scm')
scm_inc = include_directories('.', 'scm')
