#!/usr/bin/env bash
# The test drawings, opened and saved again by Inkscape itself (Debian's
# inkscape), so that the importer's tests read files Inkscape wrote.
set -euo pipefail
cd "$(dirname "$0")"
for f in src/*.svg; do
    inkscape "$f" --export-type=svg --export-filename="$(basename "$f")" 2>/dev/null
done
