#!/bin/sh
# The shared library exports only scm_* symbols and carries the name of its
# ABI major version (the ELF SONAME, or the DLL's own name on Windows): the
# stable-ABI promise, checked on the built binary.
#   check_exports.sh LIB NAME [OBJDUMP]   (OBJDUMP: the host's, for a DLL)
set -eu
lib="$1"
soname="$2"
objdump="${3:-objdump}"
case "$lib" in
*.dll)
    symbols=$("$objdump" -p "$lib" | sed -n '/Ordinal\/Name Pointer/,/^$/p' |
              sed -n 's/^[[:space:]]*\[ *[0-9]*\] //p')
    got=$("$objdump" -p "$lib" | awk '$1 == "Name" && NF == 3 {print $3}')
    ;;
*)
    # A coverage build (-Db_coverage=true) links gcov's runtime, whose
    # symbols (__gcov_* and its helper mangle_path) are the
    # instrumentation's, not the library's interface.
    # Version nodes (SCM_0.1, type A) are not symbols; every scm_ symbol
    # must carry one when the library has any (src/libscm.map).
    versioned=$(nm -D --defined-only "$lib" | awk '$2 != "A" {print $3}' |
                grep -v -e '^__gcov_' -e '^mangle_path$' || true)
    if nm -D --defined-only "$lib" | awk '$2 == "A"' | grep -q ' SCM_'; then
        bare=$(printf '%s\n' "$versioned" | grep '^scm_' | grep -v '@@SCM_' || true)
        if [ -n "$bare" ]; then
            echo "symbols without a version (src/libscm.map):" >&2
            echo "$bare" >&2
            exit 1
        fi
    fi
    symbols=$(printf '%s\n' "$versioned" | sed 's/@.*//')
    got=$("$objdump" -p "$lib" | awk '$1 == "SONAME" {print $2}')
    ;;
esac
bad=$(printf '%s\n' "$symbols" | grep -v '^scm_' | grep -v '^$' || true)
if [ -n "$bad" ]; then
    echo "exported symbols outside scm_*:" >&2
    echo "$bad" >&2
    exit 1
fi
count=$(printf '%s\n' "$symbols" | grep -c '^scm_')
if [ "$got" != "$soname" ]; then
    echo "library name is '$got', expected '$soname'" >&2
    exit 1
fi
echo "1 passed, 0 failed: $count scm_* symbols exported, nothing else; name $got"
