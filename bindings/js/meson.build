# The WebAssembly module for scm.mjs: the core (static, with its private
# jansson) and scm_js.c's calls, linked as a WASI reactor (no main;
# _initialize runs the C runtime's constructors). Only default-visibility symbols are exported: scm_js_* and
# the scm_* API they reach. Linked by a custom target because Meson 1.0 gives
# wasm-ld GNU ld's flags (--start-group, --as-needed), which it refuses.
scm_js_lib = static_library('scm_js', 'scm_js.c',
  include_directories: scm_inc,
  dependencies: jansson_private_dep,
  gnu_symbol_visibility: 'hidden')
libscm_wasm = custom_target('libscm.wasm',
  output: 'libscm.wasm',
  input: [scm_js_lib, scm_lib],
  command: [cc.cmd_array(), '-o', '@OUTPUT@', '-mexec-model=reactor',
            '-Wl,--export-dynamic', '-Wl,--strip-debug',
            # 1 MiB of stack below the data, so that an overflow traps
            # instead of overwriting the heap (lld's default is 64 KiB after it).
            '-Wl,--stack-first', '-Wl,-z,stack-size=1048576',
            '-Wl,--whole-archive', '@INPUT0@', '-Wl,--no-whole-archive', '@INPUT1@', '-lm'],
  build_by_default: true)
