project('libscm', 'c',
  version: '0.2.0',
  license: 'MIT',
  meson_version: '>=1.0.0',
  default_options: ['c_std=c99', 'warning_level=3', 'buildtype=debugoptimized'])

# The ABI major version is the SONAME: bump it only when an exported
# interface changes incompatibly (which the API rules in DESIGN.md forbid).
version_parts = meson.project_version().split('.')
scm_soversion = version_parts[0]

cc = meson.get_compiler('c')
# The WebAssembly build (cross/wasm32.ini): the core, and the module that
# bindings/js loads; no programs (WASI has no processes, pipes or signals).
is_wasm = host_machine.system() == 'wasi'
have_cpp = add_languages('cpp', required: false, native: false)

m_dep = cc.find_library('m', required: false)

# The floating-point contract (README, Platforms): every target computes the
# same IEEE-754 double operations in the same order, so results are the same
# bytes everywhere. No fused multiply-adds formed behind the source's back,
# and on 32-bit x86 SSE2 arithmetic rather than the x87's 80-bit registers.
fp_args = cc.get_supported_arguments('-ffp-contract=off')
if host_machine.cpu_family() == 'x86'
  fp_args += cc.get_supported_arguments('-msse2', '-mfpmath=sse')
endif
# Vectorised loops (GCC's -O2 vectorises only loops that need no run-time
# checks): the kernels' loops over parameters are independent per
# parameter, so vectors change no operation's order and no result's bits.
fp_args += cc.get_supported_arguments('-fvect-cost-model=dynamic')
add_project_arguments(fp_args, language: have_cpp ? ['c', 'cpp'] : ['c'])
if host_machine.system() == 'windows'
  # The messages' %zu needs C99's printf family, not the old msvcrt's.
  add_project_arguments('-D__USE_MINGW_ANSI_STDIO=1', language: have_cpp ? ['c', 'cpp'] : ['c'])
  # libscm-0.dll and the programs need no libgcc_s_seh-1.dll beside them.
  add_project_link_arguments(cc.get_supported_link_arguments('-static-libgcc'),
    language: have_cpp ? ['c', 'cpp'] : ['c'])
endif

cairo_dep = dependency('cairo', required: get_option('cairo'))
# Meshes' fills: the GLU tessellator (Debian's libglu1-mesa-dev).
glu_dep = dependency('glu', required: get_option('glu'))
# Scene files parse with libscm's own copy of jansson (src/third_party), so
# every target has them, cross builds included, unless -Djson=disabled.
have_json = get_option('json').allowed()
lapacke_dep = dependency('lapacke', required: get_option('lapacke'))
if lapacke_dep.found()
  # Debian's lapacke.pc names only -llapacke; dgesvd itself lives in liblapack.
  lapack_dep = dependency('lapack', required: false)
  if not lapack_dep.found()
    lapack_dep = cc.find_library('lapack', required: get_option('lapacke'))
  endif
  lapacke_dep = declare_dependency(dependencies: [lapacke_dep, lapack_dep])
endif

# The sample scenes (examples/make_scenes.py writes them) and the trapeze's
# script (docs/play.md). tests/consumer_check.sh fails if one of
# examples/*.json is missing here.
sample_scenes = files(
  'examples/arm.json', 'examples/beach.json', 'examples/bounce.json',
  'examples/cartoon.json', 'examples/fern.json', 'examples/s1xs2.json',
  'examples/trapeze.json', 'examples/walker.json', 'examples/wheel.json',
  'examples/trapeze.script')

subdir('include')
subdir('src')
# As a subproject libscm is a library only: no tests, examples or
# benchmarks join the host project's build and `meson test`.
if is_wasm
  subdir('bindings/js')
elif not meson.is_subproject()
  if get_option('tests').allowed()
    subdir('tests')
    subdir('bench')
  endif
  subdir('examples')
endif
# The sample scenes, for C hosts and the tools (the Python package ships
# its own copy): share/libscm/examples. A subproject installs them only
# with the tools it was asked for (-Dlibscm:tools=enabled).
if build_tools or (not is_wasm and not meson.is_subproject())
  install_data(sample_scenes, install_dir: get_option('datadir') / 'libscm' / 'examples')
endif
if get_option('python').enabled()
  subdir('bindings/python')
endif
