#!/bin/sh
# The ABI guard: the built library against the committed baseline
# (tests/abi/libscm.abi, written by scripts/abi-baseline). abidiff's exit
# code is a bit set: 1 error, 2 usage, 4 a change, 8 an incompatible one.
# Removed or changed functions and variables fail (abidiff calls some of
# those compatible: a struct member's type, say); added ones pass and are
# listed, as a reminder to refresh the baseline in the same commit.
#   check_abi.sh ABIDIFF BASELINE LIB HEADERS_DIR BUILD_HEADERS_DIR
set -u
abidiff=$1 baseline=$2 lib=$3 headers=$4 generated=$5
report=$("$abidiff" --drop-private-types --headers-dir2 "$headers" --headers-dir2 "$generated" \
         "$baseline" "$lib" 2>&1)
rc=$?
if [ $((rc & 3)) -ne 0 ]; then
    echo "abidiff could not compare (exit $rc):" >&2
    echo "$report" >&2
    exit 1
fi
# A removed or changed function or variable (a struct it reaches that
# changed a member) breaks callers even when abidiff calls it compatible.
broken=$(printf '%s\n' "$report" | sed -n 's/.*changes summary: \([0-9]*\) Removed[^,]*, \([0-9]*\) Changed.*/\1 \2/p' |
         awk '{n += $1 + $2} END {print n + 0}')
if [ $((rc & 8)) -ne 0 ] || [ "$broken" -gt 0 ]; then
    echo "INCOMPATIBLE ABI change against $baseline:" >&2
    echo "$report" >&2
    echo "Undo it, or (a new major version: bump meson.build's version) refresh the baseline with scripts/abi-baseline." >&2
    exit 1
fi
if [ $((rc & 4)) -ne 0 ]; then
    echo "$report"
    echo "compatible ABI changes: refresh the baseline (scripts/abi-baseline) in this commit"
fi
echo "1 passed, 0 failed: no incompatible ABI change against the baseline"
