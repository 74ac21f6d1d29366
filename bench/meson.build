bench_eval = executable('bench_eval', 'bench_eval.c', dependencies: scm_dep)
benchmark('eval', bench_eval)
