# libFuzzer targets (scripts/fuzz builds them with clang-14, ASan and UBSan,
# the library instrumented with -fsanitize=fuzzer-no-link, and runs each for
# a bounded time). They link the static library so that every line of it is
# in the fuzzer's coverage map.
fuzz_dep = declare_dependency(link_with: scm_static_lib,
  include_directories: scm_inc, compile_args: '-DSCM_STATIC',
  dependencies: [m_dep, scm_deps])
# (cartoon_json_h comes from tests/meson.build.)
foreach target : ['load', 'spec', 'api']
  executable('fuzz_' + target, 'fuzz_' + target + '.c',
    target == 'spec' ? [cartoon_json_h] : [],
    dependencies: fuzz_dep,
    # -Wno-overlength-strings: the embedded sample; SCM_FUZZ_LIBFUZZER: what
    # only a libFuzzer build has (fuzz_load's mutator)
    c_args: cc.get_supported_arguments('-Wno-overlength-strings') + ['-DSCM_FUZZ_LIBFUZZER'],
    link_args: '-fsanitize=fuzzer')
endforeach
