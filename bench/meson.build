# The clock and the rest of what differs between POSIX and Windows.
os_c = files('../src/cli/os.c')
os_inc = include_directories('../src/cli')
bench_eval = executable('bench_eval', 'bench_eval.c', os_c,
  include_directories: os_inc, dependencies: scm_dep)
benchmark('eval', bench_eval)
bench_tug = executable('bench_tug', 'bench_tug.c', os_c,
  include_directories: os_inc, dependencies: [scm_dep, m_dep])
benchmark('tug', bench_tug)
# The tug cases set against numpy's A.1 (bench/reference.py tug).
bench_tug_cases = executable('bench_tug_cases', 'bench_tug_cases.c', os_c,
  include_directories: os_inc, dependencies: [scm_dep, m_dep])
benchmark('tug-cases', bench_tug_cases)
# White-box: links the static library for the internal SVD.
bench_svd = executable('bench_svd', 'bench_svd.c', os_c,
  include_directories: [scm_inc, include_directories('../src'), os_inc],
  c_args: '-DSCM_STATIC', # no dllimport on Windows: the static library
  link_with: scm_static_lib,
  dependencies: scm_deps)
benchmark('svd', bench_svd)
# Driving against a triad over the same bytes (scripts/bench adds numpy's).
bench_drive = executable('bench_drive', 'bench_drive.c', os_c,
  include_directories: [os_inc, include_directories('../src')], dependencies: scm_dep)
benchmark('drive', bench_drive)
if have_json
  bench_load = executable('bench_load', 'bench_load.c', os_c,
    include_directories: os_inc, dependencies: scm_dep)
  benchmark('load', bench_load)
endif
if have_json
  # The cartoon's frame (drag, step, render) and crowds of trapeze guys.
  bench_frame = executable('bench_frame', 'bench_frame.c', os_c,
    include_directories: os_inc, dependencies: [scm_dep, m_dep])
  benchmark('frame', bench_frame, args: [meson.project_source_root() / 'examples'])
  # Meshes of the samples for GPU hosts, against cairo drawing the same list.
  bench_mesh = executable('bench_mesh', 'bench_mesh.c', os_c,
    include_directories: os_inc, dependencies: scm_dep)
  benchmark('mesh', bench_mesh, args: [meson.project_source_root() / 'examples'])
endif
