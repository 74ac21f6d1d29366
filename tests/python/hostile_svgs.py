"""Small drawings that once exhausted or crashed scm-import-svg (issue 31
items 5 and 6), by name: each must be refused in a line that names the
element, quickly and in little memory (test_svg_import.py, and
svg_import_limits.py, which prints the time and memory of each refusal)."""

HEAD = ('<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" '
        'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" width="200" height="120">')


def layer(body, label="a"):
    return f'<g inkscape:groupmode="layer" inkscape:label="{label}">{body}</g>'


def doubled_uses(levels=40):
    """Each level a group of two clones of the level below: 2^40 circles."""
    defs = '<circle id="g0" cx="5" cy="5" r="4"/>' + "".join(
        f'<g id="g{i}"><use xlink:href="#g{i - 1}"/><use xlink:href="#g{i - 1}" x="1"/></g>'
        for i in range(1, levels + 1))
    return HEAD + f"<defs>{defs}</defs>" + layer(f'<use id="top" xlink:href="#g{levels}"/>') + \
        "</svg>"


def use_chain(n=2000):
    """Each clone a clone of the one before, all in the layer."""
    body = '<circle id="u0" cx="5" cy="5" r="4"/>' + "".join(
        f'<use id="u{i}" xlink:href="#u{i - 1}" x="0.01"/>' for i in range(1, n))
    return HEAD + layer(body) + "</svg>"


def long_path(n=200000):
    """One path of n segments."""
    d = "M 0,0 " + " ".join(f"L {i % 200}.{i % 97:02d},{(i * 7) % 120}.5" for i in range(n))
    return HEAD + layer(f'<path id="long" d="{d}"/>') + "</svg>"


def self_use():
    return HEAD + layer('<use id="me" xlink:href="#me"/>') + "</svg>"


def deep_groups(n=5000):
    return HEAD + layer("<g>" * n + '<circle id="c" cx="5" cy="5" r="4"/>' + "</g>" * n) + \
        "</svg>"


def tiny_arc():
    return HEAD + layer('<path id="arc" d="M 10,10 A 1e-300 1e-300 0 0 1 20,20"/>') + "</svg>"


def huge_scale():
    return HEAD + layer('<g transform="scale(1e300)"><path id="big" transform="scale(1e300)" '
                        'd="M 0,0 L 1,1 L 1,0 Z"/></g>') + "</svg>"


def nan_path():
    return HEAD + layer('<path id="nan" d="M 0,0 L 10,NaN L 20,20 Z"/>') + "</svg>"


def long_dashes(n=100000):
    dashes = ",".join(["2"] * n)
    return HEAD + layer(f'<path id="dashed" d="M 0,0 L 100,100" style="stroke:#000;'
                        f'stroke-dasharray:{dashes}"/>') + "</svg>"


def backtracking_transform():
    """A long transform argument that fails: a pattern that backtracks
    would take years (the fuzz target found one in the importer)."""
    return HEAD + layer(f'<path id="turned" transform="rotate({"1" * 40}x)" d="M 0,0 L 1,1"/>') \
        + "</svg>"


HOSTILE = {"doubled uses": doubled_uses, "use chain": use_chain, "long path": long_path,
           "self use": self_use, "deep groups": deep_groups, "tiny arc": tiny_arc,
           "huge scale": huge_scale, "nan path": nan_path, "long dashes": long_dashes,
           "backtracking": backtracking_transform}
