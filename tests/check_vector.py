#!/usr/bin/env python3
"""SVG and PDF outputs of the cairo backend parse: runs write_vector into a
temporary folder, then checks that each SVG is well-formed XML with at least
as many <path> elements as the scene has paths, and each PDF has a header,
one page, a cross-reference table and an end-of-file marker."""
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET


def main(write_vector):
    passed = failed = 0
    with tempfile.TemporaryDirectory() as out:
        listing = subprocess.run([write_vector, out], check=True, capture_output=True,
                                 text=True).stdout.split()
        scenes = dict(zip(listing[0::2], map(int, listing[1::2])))
        for name, items in scenes.items():
            svg = ET.parse(os.path.join(out, name + ".svg")).getroot()
            paths = svg.findall(".//{http://www.w3.org/2000/svg}path")
            drawn = items - 2 * name.count("paints")  # group markers draw nothing
            ok_svg = svg.tag.endswith("svg") and len(paths) >= drawn
            with open(os.path.join(out, name + ".pdf"), "rb") as f:
                pdf = f.read()
            pages = len(re.findall(rb"/Type\s*/Page[^s]", pdf))
            ok_pdf = (pdf.startswith(b"%PDF-1.") and pages == 1 and b"startxref" in pdf
                      and pdf.rstrip().endswith(b"%%EOF"))
            for ok, what in ((ok_svg, "svg"), (ok_pdf, "pdf")):
                if ok:
                    passed += 1
                else:
                    failed += 1
                    print(f"{name}.{what}: check failed (paths {len(paths)}, items {items}, "
                          f"pages {pages})")
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
