bench_eval = executable('bench_eval', 'bench_eval.c', dependencies: scm_dep)
benchmark('eval', bench_eval)
bench_tug = executable('bench_tug', 'bench_tug.c', dependencies: [scm_dep, m_dep])
benchmark('tug', bench_tug)
# White-box: links the static library for the internal SVD.
bench_svd = executable('bench_svd', 'bench_svd.c',
  include_directories: [scm_inc, include_directories('../src')],
  link_with: scm_lib.get_static_lib(),
  dependencies: scm_deps)
benchmark('svd', bench_svd)
