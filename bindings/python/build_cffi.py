#!/usr/bin/env python3
"""Writes the C source of the cffi extension scm._scm_cffi (API mode, out
of line). The declarations given to cffi come from the real public headers,
run through the C preprocessor with empty stand-ins for the system headers,
so they cannot drift from them; the generated C file includes the real
headers, so the compiler checks every declaration once more.

Usage: build_cffi.py CC INCLUDE_DIR BUILD_INCLUDE_DIR OUT.c
"""
import os
import re
import subprocess
import sys

import cffi

HERE = os.path.dirname(os.path.abspath(__file__))

# C compiled into the extension: an allocator that counts, so tests can see
# that every object the bindings create is freed again, and that can fail
# the n-th allocation from now, so they can see failures handled.
EXTRA_C = r"""
#include <stdlib.h>
static long scm_py_live = 0, scm_py_total = 0, scm_py_fail_at = 0;
static void *scm_py_alloc(size_t size, void *user)
{
    (void)user;
    if (scm_py_fail_at > 0 && --scm_py_fail_at == 0)
        return NULL; /* an injected failure */
    scm_py_live++;
    scm_py_total++;
    return malloc(size);
}
static void scm_py_free(void *p, void *user) { (void)user; if (p) scm_py_live--; free(p); }
static scm_allocator scm_py_allocator_value = {scm_py_alloc, scm_py_free, NULL};
static const scm_allocator *scm_py_allocator(void) { return &scm_py_allocator_value; }
static long scm_py_live_allocations(void) { return scm_py_live; }
static long scm_py_total_allocations(void) { return scm_py_total; }
static void scm_py_fail_allocation(long n) { scm_py_fail_at = n; }
"""
EXTRA_CDEF = """
extern "Python" int scm_py_write(void *, const unsigned char *, size_t);
extern "Python" scm_status scm_py_tug_eval(void *, const scm_state *, double *, double *,
                                           size_t, size_t, scm_error *);
extern "Python" void scm_py_tug_moved(void *, const scm_state *, const scm_state *, int);
const scm_allocator *scm_py_allocator(void);
long scm_py_live_allocations(void);
long scm_py_total_allocations(void);
void scm_py_fail_allocation(long n);
"""


def declarations(cc, include, build_include, headers):
    source = "".join(f"#include <scm/{h}>\n" for h in headers)
    text = subprocess.run(
        cc.split() + ["-E", "-P", "-DSCM_API=", "-D__attribute__(x)=", "-nostdinc",
                      "-I", os.path.join(HERE, "stubs"), "-I", include, "-I", build_include,
                      "-I", os.path.join(include, "scm"), "-I", os.path.join(build_include, "scm"),
                      "-x", "c", "-"],
        input=source, capture_output=True, text=True, check=True).stdout
    # Inline helpers (scm_const, scm_param) have bodies cffi cannot take;
    # the Python layer has its own.
    text = re.sub(r"static inline[^{;]*\{(?:[^{}]|\{[^{}]*\})*\}", "", text)
    return text


def main(cc, include, build_include, out):
    features = open(os.path.join(build_include, "scm", "scm_features.h")).read()
    has = {k: f"#define SCM_HAS_{k} 1" in features for k in ("CAIRO", "JSON", "LAPACKE", "GLU")}
    headers = ["scm.h"] + (["scm_cairo.h"] if has["CAIRO"] else []) + \
              (["scm_file.h"] if has["JSON"] else [])
    ffi = cffi.FFI()
    ffi.cdef(declarations(cc, include, build_include, headers) + EXTRA_CDEF)
    ffi.cdef(f"#define SCM_HAS_CAIRO {int(has['CAIRO'])}\n"
             f"#define SCM_HAS_JSON {int(has['JSON'])}\n"
             f"#define SCM_HAS_LAPACKE {int(has['LAPACKE'])}\n"
             f"#define SCM_HAS_GLU {int(has['GLU'])}\n")
    ffi.set_source("scm._scm_cffi",
                   "".join(f"#include <scm/{h}>\n" for h in headers) + EXTRA_C)
    ffi.emit_c_code(out)


if __name__ == "__main__":
    main(*sys.argv[1:])
