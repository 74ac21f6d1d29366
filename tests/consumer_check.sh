#!/usr/bin/env bash
# Builds examples/s1xs2.c the way a user outside this tree would: against the
# installed library through pkg-config (shared and static), and from a Meson
# project that takes libscm as a subproject. Usage: consumer_check.sh BUILDDIR
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "$1" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0

meson install -C "$build" --destdir "$work/root" --quiet
pcdir=$(dirname "$(find "$work/root" -name scm.pc | head -n 1)")
export PKG_CONFIG_PATH="$pcdir" PKG_CONFIG_SYSROOT_DIR="$work/root"
# pkgconf prefixes the sysroot to variables too.
libdir=$(pkg-config --variable=libdir scm)
cp "$repo/examples/s1xs2.c" "$work/"

# shellcheck disable=SC2046
cc -std=c99 -Wall -Werror "$work/s1xs2.c" $(pkg-config --cflags --libs scm) -o "$work/shared"
LD_LIBRARY_PATH="$libdir" "$work/shared" >/dev/null
passed=$((passed + 1))
# shellcheck disable=SC2046
cc -std=c99 -Wall -Werror "$work/s1xs2.c" $(pkg-config --cflags --libs-only-L scm) \
    -Wl,-Bstatic -lscm -Wl,-Bdynamic $(pkg-config --libs-only-l --static scm | sed 's/-lscm//') \
    -o "$work/static"
"$work/static" >/dev/null
passed=$((passed + 1))

unset PKG_CONFIG_PATH PKG_CONFIG_SYSROOT_DIR # the subproject uses the system's
mkdir -p "$work/sub/subprojects"
ln -s "$repo" "$work/sub/subprojects/libscm"
cp "$repo/examples/s1xs2.c" "$work/sub/"
cat > "$work/sub/meson.build" <<'MESON'
project('consumer', 'c')
scm_dep = dependency('scm', fallback: ['libscm', 'scm_dep'])
executable('consumer', 's1xs2.c', dependencies: scm_dep)
MESON
meson setup "$work/sub/build" "$work/sub" --force-fallback-for=scm >/dev/null
meson compile -C "$work/sub/build" >"$work/sub.log" 2>&1 || { cat "$work/sub.log"; exit 1; }
"$work/sub/build/consumer" >/dev/null
# The host's `meson test` runs none of libscm's tests.
if meson test -C "$work/sub/build" --list 2>/dev/null | grep -q .; then
    echo "the subproject added tests to the host's meson test:" >&2
    meson test -C "$work/sub/build" --list >&2
    exit 1
fi
passed=$((passed + 1))
# cairo is private: a shared link of a cairo-free program does not need it.
if pkg-config --exists cairo 2>/dev/null && [ -n "$pcdir" ]; then
    PKG_CONFIG_PATH="$pcdir" PKG_CONFIG_SYSROOT_DIR="$work/root" \
        pkg-config --libs scm | grep -q -- '-lcairo' &&
        { echo "scm.pc puts cairo in Requires (it belongs in Requires.private)" >&2; exit 1; }
    passed=$((passed + 1))
fi
echo "consumers: $passed passed, 0 failed"
