#!/usr/bin/env bash
# Uses libscm the way a user outside this tree does: installs BUILDDIR into
# a private prefix (meson install --destdir, the tree then used where it
# landed, as a --prefix=$HOME/.local install is), runs every installed tool
# from there without LD_LIBRARY_PATH, builds examples/s1xs2.c against it
# through pkg-config (shared and static) and a host that draws with cairo
# itself, builds it from a Meson project that takes libscm as a subproject,
# and checks what the build options leave out. Usage: consumer_check.sh
# BUILDDIR
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "$1" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
fail() { echo "consumers: $*" >&2; exit 1; }

meson install -C "$build" --destdir "$work/root" --quiet
prefix=$work/root$(meson introspect "$build" --buildoptions |
    python3 -c 'import json, sys; print({o["name"]: o["value"] for o in json.load(sys.stdin)}["prefix"])')
# The installed scm.pc, its prefix the one the files now sit under.
mkdir -p "$work/pkgconfig"
sed "s|^prefix=.*|prefix=$prefix|" "$(find "$work/root" -name scm.pc | head -n 1)" \
    >"$work/pkgconfig/scm.pc"
export PKG_CONFIG_PATH="$work/pkgconfig"
libdir=$(pkg-config --variable=libdir scm)
[ -f "$libdir/libscm.so.0" ] || fail "scm.pc's libdir $libdir holds no libscm.so.0"
cp "$repo/examples/s1xs2.c" "$work/"

# Every installed tool runs from the private prefix as installed: it finds
# the libscm installed with it (its rpath), not another one, and the sample
# scenes are in share/libscm/examples.
unset LD_LIBRARY_PATH
samples=$prefix/share/libscm/examples
# Every sample in the source tree (examples/*.json and the trapeze's script)
# is installed, and nothing else: a new sample left out of meson.build's
# list fails here.
expected_samples() { (cd "$repo/examples" && ls -- *.json trapeze.script) | sort; }
installed=$( (cd "$samples" 2>/dev/null && ls) | sort)
[ "$installed" = "$(expected_samples)" ] ||
    fail "$samples holds [$(echo $installed)], the source tree's samples are [$(echo $(expected_samples))]"
tools=0
for tool in "$prefix"/bin/*; do
    name=$(basename "$tool")
    found=$(ldd "$tool" | awk '$1 == "libscm.so.0" && $3 != "not" {print $3}')
    [ -z "$found" ] || found=$(readlink -f "$found")
    case "$found" in
        "$(readlink -f "$libdir")"/*) ;;
        *) fail "installed $name finds libscm.so.0 at '${found:-nowhere}', not in $libdir" ;;
    esac
    "$tool" --help >"$work/help.txt" 2>&1 || { cat "$work/help.txt"; fail "$name --help failed"; }
    case "$name" in
        scm) "$tool" render "$samples/arm.json" -o "$work/arm.png" >/dev/null
             [ -s "$work/arm.png" ] || fail "installed scm render wrote nothing" ;;
        scm-play) "$tool" "$samples/walker.json" --seconds 0.2 --fps 10 --size 32x24 \
                      --frames "$work/frames" 2>/dev/null
                  [ -f "$work/frames/frame-00001.png" ] || fail "installed scm-play wrote no frames" ;;
        scm-view) SDL_VIDEODRIVER=dummy "$tool" "$samples/arm.json" --seconds 0.1 \
                      >"$work/view.txt" 2>&1 || { cat "$work/view.txt"; fail "installed scm-view failed"; }
                  grep -q "^point hand " "$work/view.txt" || fail "installed scm-view printed no points" ;;
        *) fail "installed $name: no real command to run it with (add one here)" ;;
    esac
    tools=$((tools + 1))
done
[ "$tools" -ge 2 ] || fail "only $tools tools installed in $prefix/bin"
passed=$((passed + 1))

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

# A host built against 0.1 runs against this library (docs/design.md,
# "Versions and the ABI"): tests/abi/host_0_1.c compiled with 0.1's headers
# (tests/abi/0.1/scm/, copied from eaac5bc, the commit that first stored the
# ABI baseline: a checkout without history has them too), their
# scm_features.h made from 0.1's template with this build's options.
mkdir -p "$work/h01/scm"
cp "$repo"/tests/abi/0.1/scm/*.h "$work/h01/scm/"
features=$(find "$work/root" -name scm_features.h | head -n 1)
while IFS= read -r line; do
        case "$line" in
        *@SCM_HAS_*@*)
            name=$(printf '%s\n' "$line" | sed 's/.*@\(SCM_HAS_[A-Z]*\)@.*/\1/')
            value=$(awk -v n="$name" '$1 == "#define" && $2 == n {print $3}' "$features")
            printf '%s\n' "$line" | sed "s/@$name@/${value:-0}/" ;;
        *) printf '%s\n' "$line" | sed 's/@SCM_VERSION_MAJOR@/0/; s/@SCM_VERSION_MINOR@/1/;
                                       s/@SCM_VERSION_MICRO@/0/; s/@SCM_VERSION_STRING@/"0.1.0"/' ;;
        esac
    done <"$repo/tests/abi/0.1/scm/scm_features.h.in" >"$work/h01/scm/scm_features.h"
# shellcheck disable=SC2046
cc -std=c99 -Wall -Werror -I"$work/h01" "$repo/tests/abi/host_0_1.c" \
    $(pkg-config --libs scm) -o "$work/host_0_1"
LD_LIBRARY_PATH="$libdir" "$work/host_0_1" || fail "a host built against 0.1's headers failed"
# It asks only for 0.1's symbol versions: nothing 0.1 had moved node.
if objdump -T "$work/host_0_1" | grep ' scm_' | grep -v '(SCM_0\.1)' >&2; then
    fail "a host built against 0.1 asks for symbols outside SCM_0.1 (above)"
fi
passed=$((passed + 1))

# cairo is private: a shared link of a cairo-free program does not need it,
# and a host that draws with cairo itself names it (the README's
# `pkg-config --libs scm cairo`).
if pkg-config --exists cairo 2>/dev/null && grep -q "define SCM_HAS_CAIRO 1" \
        "$(pkg-config --variable=includedir scm)/scm/scm_features.h"; then
    pkg-config --libs scm | grep -q -- '-lcairo' &&
        fail "scm.pc puts cairo in Requires (it belongs in Requires.private)"
    cat >"$work/cairo_host.c" <<'C'
/* A host that draws with cairo itself: its own surface and context, the
 * scene drawn on them by scm_cairo_draw, the ink counted. */
#include <stdio.h>

#include <scm/scm.h>
#include <scm/scm_cairo.h>

int main(int argc, char **argv)
{
    cairo_surface_t *surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 256, 256);
    cairo_t *cr = cairo_create(surface);
    scm_file *file = NULL;
    scm_display_list *list = NULL;
    scm_error err;
    long ink = 0;
    int x, y;
    int ok = argc > 1 && scm_file_load(NULL, argv[1], &file, &err) == SCM_OK &&
             scm_display_list_create(NULL, &list, &err) == SCM_OK &&
             scm_scene_render(scm_file_scene(file), list, &err) == SCM_OK &&
             scm_cairo_draw(list, cr, &err) == SCM_OK;
    cairo_surface_flush(surface);
    for (y = 0; ok && y < 256; y++)
        for (x = 0; x < 256; x++)
            ink += cairo_image_surface_get_data(surface)
                       [y * cairo_image_surface_get_stride(surface) + 4 * x + 3] != 0;
    if (!ok)
        fprintf(stderr, "%s\n", argc > 1 ? err.message : "usage: cairo_host FILE");
    scm_display_list_destroy(list);
    scm_file_destroy(file);
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
    return ok && ink > 0 ? 0 : 1;
}
C
    # shellcheck disable=SC2046
    cc -std=c99 -Wall -Werror "$work/cairo_host.c" $(pkg-config --cflags --libs scm cairo) \
        -o "$work/cairo_host"
    LD_LIBRARY_PATH="$libdir" "$work/cairo_host" "$samples/arm.json" ||
        fail "the cairo host drew nothing"
    passed=$((passed + 1))
fi

unset PKG_CONFIG_PATH # the subproject uses the system's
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
# Nor does it build or install libscm's programs unless asked.
programs() { meson introspect "$1" --targets | python3 -c 'import json, sys
print(" ".join(t["name"] for t in json.load(sys.stdin) if t["type"] == "executable"))'; }
case " $(programs "$work/sub/build") " in
    *" scm "* | *" scm-play "* | *" scm-view "*)
        fail "the subproject builds the tools: $(programs "$work/sub/build")" ;;
esac
meson setup "$work/sub/tools" "$work/sub" --force-fallback-for=scm -Dlibscm:tools=enabled \
    >/dev/null
case " $(programs "$work/sub/tools") " in
    *" scm "*) ;;
    *) fail "-Dlibscm:tools=enabled builds no scm: $(programs "$work/sub/tools")" ;;
esac
# ... and installs the samples its tools' docs use.
sub_samples=$(meson introspect "$work/sub/tools" --installed | python3 -c 'import json, os, sys
print("\n".join(sorted(os.path.basename(d) for d in json.load(sys.stdin).values()
                       if os.path.dirname(d).endswith("share/libscm/examples"))))')
[ "$sub_samples" = "$(expected_samples)" ] ||
    fail "-Dlibscm:tools=enabled installs the samples [$(echo $sub_samples)], not [$(echo $(expected_samples))]"
passed=$((passed + 1))

# What the options leave out is not built, nor looked for: no benchmarks
# without tests, no cairo probe without cairo.
meson setup "$work/lean" "$repo" -Dtests=disabled -Dcairo=disabled >"$work/lean.log" 2>&1 ||
    { cat "$work/lean.log"; fail "meson setup -Dtests=disabled -Dcairo=disabled failed"; }
lean=$(programs "$work/lean")
case " $lean " in *" bench_"*) fail "-Dtests=disabled still builds the benchmarks: $lean" ;; esac
if grep -i "dependency cairo" "$work/lean/meson-logs/meson-log.txt" | grep -qv "skipped"; then
    grep -i "dependency cairo" "$work/lean/meson-logs/meson-log.txt" >&2
    fail "-Dcairo=disabled still looks for cairo"
fi
passed=$((passed + 1))
echo "consumers: $passed passed, 0 failed"
