# CMocka's library with Meson instead of its CMake: the config.h that its
# ConfigureChecks.cmake would write, from the same checks, then src/cmocka.c
# as a static library (nothing to ship beside the test programs).
project('cmocka', 'c', version: '1.1.5', license: 'Apache-2.0',
  default_options: ['warning_level=0', 'c_std=gnu99'])

cc = meson.get_compiler('c')
if host_machine.system() == 'windows'
  # C99's printf (%zu) rather than the old msvcrt's, as libscm's tests expect.
  add_project_arguments('-D__USE_MINGW_ANSI_STDIO=1', language: 'c')
endif
conf = configuration_data()
foreach h : ['inttypes.h', 'malloc.h', 'signal.h', 'strings.h']
  conf.set('HAVE_' + h.underscorify().to_upper(), cc.has_header(h))
endforeach
conf.set('HAVE_SIGLONGJMP', cc.has_function('siglongjmp', prefix: '#include <setjmp.h>'))
conf.set('HAVE_STRSIGNAL', cc.has_function('strsignal', prefix: '#include <string.h>'))
conf.set('HAVE_STRUCT_TIMESPEC', cc.has_type('struct timespec', prefix: '#include <time.h>'))
# mingw's time.h declares clock_gettime, but only winpthread defines it.
conf.set('HAVE_CLOCK_REALTIME', cc.has_header_symbol('time.h', 'CLOCK_REALTIME') and
  cc.has_function('clock_gettime', prefix: '#include <time.h>'))
conf.set('HAVE_GCC_THREAD_LOCAL_STORAGE', cc.compiles('__thread int tls;'))
conf.set('WORDS_SIZEOF_VOID_P', cc.sizeof('void *'))
conf.set('WORDS_BIGENDIAN', host_machine.endian() == 'big')
configure_file(output: 'config.h', configuration: conf)

cmocka_inc = include_directories('include')
cmocka_lib = static_library('cmocka', 'src/cmocka.c',
  include_directories: [cmocka_inc, include_directories('.')],
  c_args: ['-DHAVE_CONFIG_H'])
cmocka_dep = declare_dependency(link_with: cmocka_lib, include_directories: cmocka_inc)
