#!/bin/sh
# The shared library exports only scm_* symbols and carries the SONAME of its
# major version: the stable-ABI promise, checked on the built binary.
set -eu
lib="$1"
soname="$2"
# A coverage build (-Db_coverage=true) links gcov's runtime, whose symbols
# (__gcov_* and its helper mangle_path) are the instrumentation's, not the
# library's interface.
bad=$(nm -D --defined-only "$lib" | awk '{print $3}' | grep -v '^scm_' |
      grep -v -e '^__gcov_' -e '^mangle_path$' || true)
if [ -n "$bad" ]; then
    echo "exported symbols outside scm_*:" >&2
    echo "$bad" >&2
    exit 1
fi
count=$(nm -D --defined-only "$lib" | awk '{print $3}' | grep -c '^scm_')
got=$(objdump -p "$lib" | awk '$1 == "SONAME" {print $2}')
if [ "$got" != "$soname" ]; then
    echo "SONAME is '$got', expected '$soname'" >&2
    exit 1
fi
echo "1 passed, 0 failed: $count scm_* symbols exported, nothing else; SONAME $got"
