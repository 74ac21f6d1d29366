# A cross build whose host has no CMocka package builds CMocka from source
# (subprojects/cmocka.wrap); a native build uses the system's.
cmocka_dep = dependency('cmocka', required: get_option('tests'),
  allow_fallback: meson.is_cross_build())
if not cmocka_dep.found()
  # Said, never silent: a cross build without the host's CMocka tests nothing.
  warning('CMocka was not found for the host machine: the unit tests, the ' +
    'header checks and the exports check are NOT built. Install CMocka for ' +
    'this host (libcmocka-dev), let a cross build fetch it (the wrap), or set ' +
    '-Dtests=enabled to make this an error.')
  subdir_done()
endif

# On mingw GCC checks cmocka.h's printf attribute against the old msvcrt's
# formats (%zu "unknown"), though everything prints with C99's (meson.build).
test_args = host_machine.system() == 'windows' ? ['-Wno-format'] : []
support_lib = static_library('scm_test_support', 'support.c',
  c_args: test_args, dependencies: [scm_dep, cmocka_dep])
support_dep = declare_dependency(link_with: support_lib, compile_args: test_args,
  dependencies: [scm_dep, cmocka_dep, m_dep])

foreach module : ['common', 'complex', 'space', 'state', 'model', 'tug',
                 'hysteresis', 'graphic', 'scene', 'defs', 'tug_quality', 'chain']
  exe = executable('test_' + module, 'test_' + module + '.c',
    dependencies: support_dep)
  test(module, exe, suite: 'unit', timeout: 120)
endforeach

# White-box tests of internal modules link the static library, whose hidden
# symbols the shared one does not export -- and only it, with their own
# support library (on Windows a program cannot link both; SCM_STATIC drops
# the headers' dllimport).
static_args = test_args + ['-DSCM_STATIC']
support_static_lib = static_library('scm_test_support_static', 'support.c',
  c_args: static_args, include_directories: scm_inc, dependencies: cmocka_dep)
internal_dep = declare_dependency(
  link_with: [support_static_lib, scm_static_lib],
  compile_args: static_args,
  include_directories: include_directories('../src'),
  dependencies: [cmocka_dep, m_dep, scm_deps])
foreach module : ['pinv', 'detmath', 'model_block']
  exe = executable('test_' + module, 'test_' + module + '.c',
    include_directories: scm_inc,
    dependencies: internal_dep)
  test(module, exe, suite: 'unit', timeout: 120)
endforeach

# The thread rules (scm_common.h): in every build, and under TSan in
# scripts/test (build-tsan).
threads_dep = dependency('threads', required: false)
if threads_dep.found() and host_machine.system() != 'windows'
  threads_exe = executable('test_threads', 'test_threads.c',
    dependencies: [support_dep, threads_dep])
  test('threads', threads_exe, suite: 'threads', timeout: 300,
    args: [meson.project_source_root() / 'examples', meson.current_build_dir()])
  thread_probe = executable('thread_probe', 'thread_probe.c', dependencies: threads_dep)
  test('thread-probe', thread_probe, suite: 'thread-probe', timeout: 10)
endif

# The public headers compile cleanly as strict C99 and as C++.
strict_c = executable('test_headers_c', 'test_headers_c.c',
  dependencies: scm_dep,
  override_options: ['c_std=c99', 'warning_level=3', 'werror=true'])
test('headers-c99', strict_c, suite: 'abi')
if have_cpp
  strict_cpp = executable('test_headers_cpp', 'test_headers_cpp.cpp',
    dependencies: scm_dep,
    override_options: ['cpp_std=c++11', 'warning_level=3', 'werror=true'])
  test('headers-c++', strict_cpp, suite: 'abi')
endif

if host_machine.system() == 'linux'
  test('exports', find_program('check_exports.sh'),
    args: [scm_lib.get_shared_lib(), 'libscm.so.' + scm_soversion],
    suite: 'abi')
  # The ABI against the committed baseline (abigail-tools' abidiff; a
  # build with debug information, as buildtype debugoptimized has). The
  # baseline is the library with its cairo backend: a build without cairo
  # exports a subset of it, which is not a change of the ABI.
  abidiff = find_program('abidiff', required: false)
  if abidiff.found() and get_option('debug') and get_option('b_sanitize') == 'none' and \
     not get_option('b_coverage') and cairo_dep.found()
    test('abi-baseline', find_program('check_abi.sh'),
      args: [abidiff.full_path(), files('abi/libscm.abi'), scm_lib.get_shared_lib(),
             meson.project_source_root() / 'include' / 'scm',
             meson.project_build_root() / 'include' / 'scm'],
      suite: 'abi')
  else
    message('abi-baseline check skipped: ' + (abidiff.found() ? 'a sanitizer, coverage, no-debug or no-cairo build' : 'abidiff (abigail-tools) not found'))
  endif
elif host_machine.system() == 'windows'
  # The host's objdump (the cross file's), which reads PE export tables.
  test('exports', find_program('check_exports.sh'),
    args: [scm_lib.get_shared_lib(), 'libscm-' + scm_soversion + '.dll',
           find_program('objdump').full_path()],
    suite: 'abi')
endif

# The paper's arm: the model lives in examples/ and serves the sample too.
arm_exe = executable('test_arm', 'test_arm.c', '../examples/arm_model.c',
  include_directories: include_directories('../examples'),
  dependencies: support_dep)
test('arm', arm_exe, suite: 'unit', timeout: 120)

if cairo_dep.found()
  scenes_lib = static_library('scm_test_scenes', 'scenes.c', '../examples/arm_model.c',
    include_directories: include_directories('../examples'),
    dependencies: support_dep)
  scenes_dep = declare_dependency(link_with: scenes_lib, dependencies: support_dep)
  paint_exe = executable('test_paint', 'test_paint.c', dependencies: support_dep)
  test('paint', paint_exe, suite: 'unit')
  render_exe = executable('test_render', 'test_render.c', dependencies: scenes_dep)
  test('render', render_exe, suite: 'unit', timeout: 120,
    args: [meson.current_source_dir() / 'reference', meson.current_build_dir()])
  vector_exe = executable('write_vector', 'write_vector.c', dependencies: scenes_dep)
  python3 = find_program('python3', required: false)
  if python3.found()
    test('vector-outputs', python3, suite: 'unit',
      args: [files('check_vector.py'), vector_exe.full_path()],
      depends: vector_exe)
  endif
endif

if have_json
  file_exe = executable('test_file', 'test_file.c', dependencies: support_dep)
  test('file', file_exe, suite: 'unit', args: [meson.project_source_root() / 'examples'])
  # What scripts/cross compares between targets, byte for byte: every
  # sample's results, written to outputs.txt in this folder.
  record_exe = executable('record_outputs', 'record_outputs.c', dependencies: scm_dep)
  samples = []
  foreach name : ['arm', 'beach', 'bounce', 'cartoon', 'fern', 's1xs2', 'trapeze',
                  'walker', 'wheel']
    samples += meson.project_source_root() / 'examples' / name + '.json'
  endforeach
  test('outputs', record_exe, suite: 'outputs', timeout: 120,
    args: [meson.current_build_dir() / 'outputs.txt'] + samples)
  soak_exe = executable('test_soak', 'test_soak.c', dependencies: support_dep)
  test('soak', soak_exe, suite: 'soak', timeout: 1200,
    args: [meson.project_source_root() / 'examples'])
  sweep_exe = executable('test_alloc_sweep', 'test_alloc_sweep.c', dependencies: support_dep)
  # Every allocation site in a plain build; every 23rd under sanitizers,
  # which make each of the ~40000 runs some ten times slower. The transient
  # mode, nine tenths of the time, in two shards: the sweeps run side by
  # side on two cores.
  sweep_stride = get_option('b_sanitize') == 'none' ? '1' : '23'
  foreach part : [['persistent', '0/1'], ['transient', '0/2'], ['transient', '1/2']]
    test('alloc-sweep-' + part[0] + (part[1] == '0/1' ? '' : '-' + part[1].split('/')[0]),
      sweep_exe, suite: 'unit', timeout: 900,
      args: [meson.project_source_root() / 'examples', sweep_stride, part[0], part[1]])
  endforeach
  attach_exe = executable('test_attach', 'test_attach.c', dependencies: support_dep)
  test('attach', attach_exe, suite: 'unit', timeout: 120,
    args: [meson.project_source_root() / 'examples'])
  clone_exe = executable('test_clone', 'test_clone.c', dependencies: support_dep)
  test('clone', clone_exe, suite: 'unit', timeout: 120,
    args: [meson.project_source_root() / 'examples'])
  # NULL in every pointer parameter of every public function, the calls
  # written from the headers at build time (null_args.py).
  # The same file's older-struct-size sweep: every struct_size struct a
  # function takes, at every size an older header's could have.
  null_cases_h = custom_target('test_null_args_cases.h',
    input: public_headers,
    output: ['test_null_args_cases.h', 'test_struct_size_cases.h'],
    command: [find_program('python3'), files('null_args.py'), '@OUTPUT0@', '@OUTPUT1@',
              '@INPUT@'])
  null_args_exe = executable('test_null_args', 'test_null_args.c', null_cases_h,
    dependencies: [support_dep, cairo_dep])
  test('null-args', null_args_exe, suite: 'unit', timeout: 120,
    args: [meson.project_source_root() / 'examples'])
  # scm-view's diagrams: their names never overlap (src/cli/diagram.c).
  if is_variable('scm_view')
    diagram_exe = executable('test_diagram', 'test_diagram.c', '../src/cli/diagram.c',
      include_directories: include_directories('../src/cli'),
      dependencies: [support_dep, cairo_dep])
    test('diagram', diagram_exe, suite: 'unit', timeout: 120,
      args: [meson.project_source_root() / 'examples'])
  endif
  # Meshes, against the cairo backend's pixels where there is cairo.
  mesh_exe = executable('test_mesh', 'test_mesh.c', include_directories: scm_inc,
    dependencies: internal_dep)
  test('mesh', mesh_exe, suite: 'unit', timeout: 120,
    args: [meson.project_source_root() / 'examples'])
endif

# Text is the same in any locale: run in a German one (scripts/test makes
# it with localedef into build/locale; elsewhere the test skips, saying so).
locale_exe = executable('test_locale', 'test_locale.c', dependencies: support_dep)
test('locale', locale_exe, suite: 'unit',
  env: ['LOCPATH=' + meson.project_build_root() / 'locale'])

# The fuzz targets' seed corpora and every input that once crashed a target
# (tests/fuzz/regressions/TARGET), replayed in every build without libFuzzer.
if have_json
  cartoon_json_h = custom_target('cartoon_json.h',
    input: '../examples/cartoon.json',
    output: 'cartoon_json.h',
    command: [find_program('python3'), files('fuzz/embed.py'), '@INPUT@', '@OUTPUT@',
              'cartoon_json'])
  fuzz_dir = meson.current_source_dir() / 'fuzz'
  foreach target : ['load', 'spec', 'api']
    replay = executable('replay_' + target, 'fuzz/fuzz_' + target + '.c', 'fuzz/replay.c',
      target == 'spec' ? [cartoon_json_h] : [],
      c_args: cc.get_supported_arguments('-Wno-overlength-strings'),
      dependencies: [scm_dep, m_dep])
    seeds = [fuzz_dir / 'corpus' / target, fuzz_dir / 'regressions' / target]
    if target == 'load'
      seeds += meson.project_source_root() / 'examples'
    endif
    test('fuzz-replay-' + target, replay, args: seeds, suite: 'fuzz', timeout: 120)
  endforeach
  if get_option('fuzz').enabled()
    subdir('fuzz')
  endif
endif

# The module tables of docs/design.md and the README name every source file
# and benchmark (check_docs_tables.py says which tables and why).
docs_python = find_program('python3', required: false)
if docs_python.found()
  test('docs-tables', docs_python, suite: 'docs',
    args: [files('check_docs_tables.py'), meson.project_source_root()])
endif
