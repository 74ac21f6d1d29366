"""scm-import-svg: artists' drawings (Inkscape layers) into libscm scene files.

usage: scm-import-svg DRAWING.svg [MORE.svg ...] -o SCENE.json [--map MAP.json]
                      [--skip-unsupported] [--watch] [--max-LIMIT N ...]
       scm-import-svg --map SCENE-MAP.json -o SCENE.json   (a whole scene)

Each Inkscape layer (a top-level group with inkscape:groupmode="layer",
named by its inkscape:label; hidden layers count) is one example drawing:
one configuration of the model, at one vertex of its state space. Every
number that the layers draw -- points, colours, widths, opacities, dashes
-- becomes a parameter, so any state in between blends the drawings.

What comes through
  Paths, and every shape Inkscape writes: circle, ellipse, rect (rounded
  corners too), line, polyline, polygon, and use clones (with their
  transforms). Lines, quadratic curves and arcs become cubic curves (arcs
  cut by svgelements into pieces of at most 30 degrees: within 3e-6 of the
  radius for a circle). Every transform is applied to every shape --
  its own, its groups', its layer's, a clone's (with the clone's x and y)
  and the viewBox's, rotations and skews too -- so each lands where an SVG
  renderer draws it; coordinates are SVG user units after the viewBox (px,
  96 to the inch: a drawing in mm comes out scaled to px). A stroke's width
  is scaled by the square root of the transforms' determinant (exact for
  rotations and uniform scales: libscm's pen is round). Paint: fill and stroke
  colours with their opacities, element and group opacity (multiplied into
  each path's; overlapping paths of a half-transparent group are not
  composited as one, and an element whose opacity equals its group's counts
  it once), stroke width, line join, line cap, miter limit, fill
  rule, dash array and offset, linear and radial gradients (their stops,
  units, transforms and href chains; a radial gradient's radius scaled by
  the square root of the transforms' determinant, exact for rotations and
  uniform scales).
  Refused, naming the element and the fix, unless --skip-unsupported (which
  lists what it skipped): text ("Path > Object to Path"), images, elements
  with a filter, mask or clip path.

Which path is which across layers
  By inkscape:label (Object > Object Properties > Label), else by id, else --
  when every layer has the same number of unlabelled paths, as after
  Inkscape's "Duplicate Layer", which renames ids -- by order. A clone
  (use) is named by its own label or id, so two clones of one definition
  are two parts (a clone of a group: CLONE/PART). A layer with another
  number of paths than the first is refused with both counts and the paths
  each has; a labelled path missing from a layer, or one too many, is
  named; so is a segment that differs (each layer must draw the same path
  with the same segments: move the points, do not add any). Parameter
  names come from the labels or ids.

Tug points
  An element labelled "tug:NAME" (a small circle, say) is not drawn: its
  centre, in every layer, is the tug point NAME. Without any, each path gets
  a tug point at its first point, named after the path.

Mapping file (--map)
  Without one, the layers are the symbols of one factor "pose", a single
  simplex, so any mix of the poses interpolates. A mapping file places the
  layers at the vertices of any state space, every vertex once:
    {"factors": [{"name": "mood", "symbols": ["calm", "angry"],
                  "simplices": [["calm", "angry"]]},
                 {"name": "look", "symbols": ["left", "right"],
                  "simplices": [["left", "right"]]}],
     "layers": {"calm left": {"mood": "calm", "look": "left"},
                "calm right": {"mood": "calm", "look": "right"},
                "angry left": {"mood": "angry", "look": "left"},
                "angry right": {"mood": "angry", "look": "right"}},
     "model": "face"}

Whole scenes: a mapping file that lists "models" builds a scene of several
models, each from its own drawings (paths relative to the mapping file),
sharing the scene's factors, each with an optional placement and attachment
(as in scene files: docs/format.md); tug points (default: every model's,
named MODEL.POINT), a draw order, clips and behaviours are copied:
    {"factors": [{"name": "lean", "symbols": ["left", "right"],
                  "simplices": [["left", "right"]]},
                 {"name": "gaze", "symbols": ["ahead", "up"],
                  "simplices": [["ahead", "up"]]}],
     "models": [{"name": "body", "svg": "body.svg", "factors": ["lean"],
                 "layers": {"left": {"lean": "left"}, "right": {"lean": "right"}}},
                {"name": "head", "svg": "head.svg", "factors": ["gaze"],
                 "layers": {"ahead": {"gaze": "ahead"}, "up": {"gaze": "up"}},
                 "attach": {"parent": "body", "point": "neck"}}]}
  Then: scm-import-svg --map scene-map.json -o scene.json

Limits (each the library's own where it has one; checked on the document's
tree before anything is expanded, so a small file of clones of clones is
refused at once; a refusal names the element, the figure and the option
that raises it, and exits 1)
  --max-bytes N        each drawing read and the scene written: 64 MiB, the
                       scene reader's default (scm_file_def.max_bytes)
  --max-depth N        elements nested, counting through clones: 64
  --max-clone-depth N  clones of clones of ...: 16 (libscm graphics nest 16 deep)
  --max-elements N     elements of a drawing, every clone expanded: 65536
  --max-segments N     segments of a path, counted from its data before it is
                       parsed and again as cubics (an arc is up to 12, a Z
                       two): 4096, the scene reader's fixed limit, which no
                       option raises (a larger N is a usage error)
  --max-points N       points of a drawing's paths, clones expanded: 524288
                       (each two parameters; the reader takes 2^20 an array)
  Refused too, by element: a clone of itself, path data or points that are
  no numbers (NaN, inf), a path that does not start with a move, a
  transform that is not matrix/translate/scale/rotate/skewX/skewY of the
  right count of numbers, a length (x, y, width, r, ...) that is no finite
  number, numbers no float computes with (an arc of radius
  1e-300, a scale of 1e300 twice: nothing that is not finite is written), a
  dash array longer than libscm's 16 (an odd list counts twice), a mapping
  file with NaN or Infinity.

--watch imports again whenever a drawing or the mapping changes (with
scm-view, which reloads the scene, a live authoring loop), once the files
have not changed for 0.3 s (an editor may save in several writes); an
import that fails while a file changes under it is tried again, not
reported. Ctrl-C ends it.

Exit codes: 0 written, 1 refused (the drawing or the mapping: the message
says where), 2 usage, 3 a file that cannot be read or written.
"""
import argparse
import contextlib
import json
import math
import os
import re
import sys
import time
import xml.etree.ElementTree as ET

import svgelements as S


def _quiet_numbers():
    """numpy silent about overflows (svgelements computes with numpy when
    it is there; without it, nothing warns)."""
    try:
        import numpy
    except ImportError:
        return contextlib.nullcontext()
    return numpy.errstate(all="ignore")

INKSCAPE = "{http://www.inkscape.org/namespaces/inkscape}"
EXIT_REFUSED, EXIT_USAGE, EXIT_IO = 1, 2, 3
MAX_DASHES = 16  # SCM_MAX_DASHES
JOINS = {"miter": "miter", "miter-clip": "miter", "arcs": "miter", "round": "round",
         "bevel": "bevel"}
CAPS = {"butt": "butt", "round": "round", "square": "square"}
FIX = {"text": "Path > Object to Path", "image": "trace it (Path > Trace Bitmap) or delete it",
       "filter": "remove the filter (Filters > Remove Filters)",
       "mask": "release the mask (Object > Mask > Release)",
       "clip-path": "release the clip (Object > Clip > Release)"}


class ImportError_(Exception):
    """A drawing that cannot become a model; the message says where."""


class ReadError(Exception):
    """A file that cannot be read."""


class Usage(Exception):
    """A command line that does not say what to do."""


def _name(text):
    """A libscm name from a label: forbidden characters become '_'."""
    out = re.sub(r"[\s,;:={}\[\]]", "_", str(text).strip())[:64]
    return out or "_"


def _label(el):
    return el.values.get(INKSCAPE + "label") or el.values.get("inkscape:label")


def _what(el, name=""):
    """An element as the artist knows it: by name, its own label or id as
    _walk found them (None: it has neither; svgelements copies a group's
    label into its children), else by its label, else its id."""
    kind = type(el).__name__.lower()
    name = (_label(el) or el.id) if name == "" else name
    return f"{kind} '{name}'" if name else f"an unnamed {kind}"


# ---- limits ----------------------------------------------------------------

# The importer's limits, each the library's own where it has one, checked on
# the document's tree before svgelements expands anything: a small file of
# clones of clones must not take the machine. Each has an option to raise it.
LIMITS = {
    "bytes": 64 << 20,     # each drawing read and the scene written (scm_file_def)
    "depth": 64,           # elements nested, through clones (SCM_MAX_FRAME_DEPTH)
    "clone_depth": 16,     # clones of clones (graphics nest at most 16 deep)
    "elements": 1 << 16,   # elements of a drawing, every clone expanded
    "segments": 4096,      # segments of a path (the scene reader's own, fixed)
    "points": 1 << 19,     # points of a drawing's paths, clones expanded: each two
                           # parameters, and the reader takes 2^20 entries an array
}
OPTION = {"bytes": "--max-bytes", "depth": "--max-depth", "clone_depth": "--max-clone-depth",
          "elements": "--max-elements", "segments": "--max-segments",
          "points": "--max-points"}
SEGMENTS_FIXED = 4096  # io_json_read.c's MAX_SEG: no option can raise it
PATH_CHARS = re.compile(r"[^0-9eE.+\-\s,MmZzLlHhVvCcSsQqTtAa]")
POINT_CHARS = re.compile(r"[^0-9eE.+\-\s,]")
# Linear expressions only: a transform's arguments are taken between its
# parentheses and counted as numbers, then what is left must be separators
# (a pattern of numbers with optional separators between them backtracks
# exponentially on a long argument that fails, as the fuzz target found).
NUM = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
TRANSFORM = re.compile(r"\s*(matrix|translate|scale|rotate|skewX|skewY)\s*\(([^()]*)\)\s*,?")
TRANSFORM_ARGS = {"matrix": (6,), "translate": (1, 2), "scale": (1, 2), "rotate": (1, 3),
                  "skewX": (1,), "skewY": (1,)}
ARITY = {"m": 2, "l": 2, "h": 1, "v": 1, "c": 6, "s": 4, "q": 4, "t": 2, "a": 7}
LOCAL = re.compile(r"^\{[^}]*\}")
XLINK_HREF = "{http://www.w3.org/1999/xlink}href"


def _refuse_limit(where, what, amount, key, limits, unit):
    raise ImportError_(f"{where}: {what} {amount} {unit}, more than the limit {limits[key]} "
                       f"({OPTION[key]} raises it)")


def _node_name(node, ancestors=()):
    """An element of the document's tree as the artist knows it; an unnamed
    one by the nearest named element around it too."""
    tag = LOCAL.sub("", str(node.tag))
    tag = "layer" if node.get(INKSCAPE + "groupmode") == "layer" else tag
    name = node.get(INKSCAPE + "label") or node.get("id")
    if name:
        return f"{tag} '{name}'"
    named = [a for a in ancestors if a.get(INKSCAPE + "label") or a.get("id")]
    return f"an unnamed {tag}" + (f" in {_node_name(named[-1])}" if named else "")


def _check_transforms(node, where):
    """Transforms of numbers only, each with its count of them (svgelements
    fails on rotate(NaN) or rotate())."""
    for attr in ("transform", "gradientTransform", "patternTransform"):
        text = node.get(attr)
        if text is None:
            continue
        at = 0
        while at < len(text) and not text[at:].isspace():
            m = TRANSFORM.match(text, at)
            count = len(NUM.findall(m.group(2))) if m else -1
            if not m or count not in TRANSFORM_ARGS[m.group(1)] or \
                    NUM.sub("", m.group(2)).strip(" \t\r\n,"):
                raise ImportError_(f"{where}: its {attr} has '{text[at:at + 24].strip()}', "
                                   "which is no transform of numbers (matrix, translate, "
                                   "scale, rotate, skewX, skewY)")
            at = m.end()


LENGTH = re.compile(r"\s*(" + NUM.pattern + r")\s*(px|mm|cm|in|pt|pc|em|ex|%)?\s*")
GEOMETRY = ("x", "y", "width", "height", "cx", "cy", "r", "rx", "ry", "x1", "y1", "x2", "y2")
# Where those are single lengths (a text's x may list one a character).
SINGLE_LENGTHS = {"svg", "rect", "circle", "ellipse", "line", "use", "image", "symbol",
                  "linearGradient", "radialGradient"}


def _check_lengths(node, where):
    """Geometry attributes that are finite lengths (svgelements fails on a
    clone at x="1e999" or x="")."""
    for attr in GEOMETRY:
        text = node.get(attr)
        if text is None or text == "auto":
            continue
        m = LENGTH.fullmatch(text)
        if not m or not math.isfinite(float(m.group(1))):
            raise ImportError_(f"{where}: its {attr} is '{text[:24]}', which is no finite length")


def _own_segments(node, tag, where):
    """The segments an element draws by itself (a path's counted from its
    data without parsing it), after refusing data that is no number."""
    if tag == "path":
        d = node.get("d") or ""
        bad = PATH_CHARS.search(d)
        if bad:
            raise ImportError_(f"{where}: its path data has '{d[bad.start():bad.start() + 8]}' "
                               f"at character {bad.start()}, which is no number or command")
        if d.strip() and d.strip()[0] not in "Mm":
            raise ImportError_(f"{where}: its path data starts with '{d.strip()[:8]}', not "
                               "with a move (M)")
        # At least a segment a command, and a segment takes at most as many
        # numbers as the widest command present, each number at least one
        # token: a bound from below in a few passes of str's own methods
        # (the exact count is checked again after parsing).
        counts = {c: d.count(c) for c in "MmZzLlHhVvCcSsQqTtAa"}
        commands = sum(counts.values())
        widest = max([ARITY.get(c.lower(), 0) for c, n in counts.items() if n] + [1])
        tokens = len(d.replace(",", " ").split())
        return max(commands, (tokens - commands) // widest)
    if tag in ("polyline", "polygon"):
        points = node.get("points") or ""
        bad = POINT_CHARS.search(points)
        if bad:
            raise ImportError_(f"{where}: its points have "
                               f"'{points[bad.start():bad.start() + 8]}' at character "
                               f"{bad.start()}, which is no number")
        return len(points.replace(",", " ").split()) // 2 + (tag == "polygon")
    return {"rect": 10, "circle": 5, "ellipse": 5, "line": 1}.get(tag, 0)


def _check_tree(name, root, limits):
    """Refuses a drawing past a limit, naming the element, before anything
    is expanded: one walk over the tree, each element once (a clone's
    definition is summed, not walked again), without recursion. A clone
    of something that contains it is refused too."""
    ids = {node.get("id"): node for node in root.iter() if node.get("id")}

    def kids(node):
        out = list(node)
        if LOCAL.sub("", str(node.tag)) == "use":
            ref = node.get(XLINK_HREF) or node.get("href") or ""
            if ref.startswith("#") and ref[1:] in ids:
                out.append(ids[ref[1:]])
        return out
    done, on_path = {}, set()  # id(node) -> (elements, clone depth, segments)
    stack = [(root, iter(kids(root)))]
    on_path.add(id(root))
    while stack:
        node, pending = stack[-1]
        child = next(pending, None)
        if child is not None:
            if id(child) in done:
                continue
            if id(child) in on_path:
                what = "itself" if child is node else f"{_node_name(child)}, which contains it"
                raise ImportError_(f"{name}: {_node_name(node)} clones {what} (a clone of "
                                   "itself cannot be drawn)")
            if len(stack) >= limits["depth"]:
                _refuse_limit(name, f"{_node_name(child, [a for a, _ in stack])} is nested",
                              len(stack) + 1, "depth",
                              limits, "deep (counting through clones)")
            on_path.add(id(child))
            stack.append((child, iter(kids(child))))
            continue
        stack.pop()
        on_path.discard(id(node))
        named = _node_name(node, [a for a, _ in stack])
        where = f"{name}: {named}"
        tag = LOCAL.sub("", str(node.tag))
        _check_transforms(node, where)
        if tag in SINGLE_LENGTHS:
            _check_lengths(node, where)
        own = _own_segments(node, tag, where)
        if own > limits["segments"]:
            _refuse_limit(name, f"{named} has", own, "segments", limits, "segments")
        parts = [done[id(k)] for k in kids(node)]
        elements = 1 + sum(p[0] for p in parts)
        clones = max([p[1] for p in parts] + [0]) + (tag == "use")
        segments = own + sum(p[2] for p in parts)
        if elements > limits["elements"]:
            _refuse_limit(name, f"{named} expands to", elements, "elements", limits,
                          "elements (clones expanded)")
        if clones > limits["clone_depth"]:
            _refuse_limit(name, f"{named} nests clones", clones, "clone_depth",
                          limits, "deep")
        if 3 * segments > limits["points"]:
            _refuse_limit(name, f"{named} draws about", 3 * segments, "points",
                          limits, "points (clones expanded)")
        if tag == "path" and "a" in (node.get("d") or "").lower():
            _check_arcs(where, node.get("d"))
        done[id(node)] = (elements, clones, segments)


def _check_arcs(where, d):
    """Arcs whose radii svgelements cannot compute with (a radius of 1e-300:
    its square is 0), refused by name before the whole drawing is parsed."""
    try:
        S.Path(d)
    except (ArithmeticError, ValueError) as e:
        raise ImportError_(f"{where}: its path data cannot be computed ({e}): an arc's radius "
                           "too small or too large? (0 draws a straight line)") from None


# ---- reading the layers --------------------------------------------------

def _own_opacity(el, parent_opacity):
    """svgelements copies a group's opacity into its children; a child whose
    value equals its parent's is taken to have none of its own."""
    value = float(el.values.get("opacity", 1.0) or 1.0)
    return 1.0 if value == parent_opacity else value


def _unsupported(el):
    """Why el cannot be drawn, or None."""
    if isinstance(el, S.Text):
        return "text"
    if isinstance(el, S.Image):
        return "image"
    for attr in ("filter", "mask", "clip-path"):
        value = el.values.get(attr)
        if value and value != "none":
            return attr
    return None


def _walk(el, twin, opacity, parent_opacity, parent_label, out, skipped):
    """The drawable shapes under el in document order, as (shape, opacity,
    own label, key, twin): their opacity; their own label (svgelements
    copies a group's label into its children too: a child's equal to its
    parent's is not its own); the key that names them across layers (the
    label, else the id; under a use clone, the use's: two clones of one
    definition are two parts); their twin in the parse that keeps
    transforms (for gradients)."""
    for child, child_twin in zip(el, twin):
        label = _label(child)
        label = None if label == parent_label else label
        if isinstance(child, (S.Group, S.Use)) and not isinstance(child, S.Shape):
            mine = _own_opacity(child, parent_opacity)
            inner = out if not isinstance(child, S.Use) else []
            _walk(child, child_twin, opacity * mine,
                  float(child.values.get("opacity", 1.0) or 1.0), _label(child), inner, skipped)
            if isinstance(child, S.Use):
                out += _named_by_use(inner, label, child.id)
            continue
        if not isinstance(child, (S.Shape, S.Text, S.Image)):
            continue
        why = _unsupported(child)
        if why:
            skipped.append((child, why, label or child.id))
            continue
        out.append((child, opacity * _own_opacity(child, parent_opacity), label,
                    label or child.id, child_twin))


def _named_by_use(inner, label, uid):
    """The shapes a use clone draws, named by the use's label or id: the use
    itself when it draws one shape, else USE/SHAPE."""
    own = label or uid
    if not own:
        return inner
    if len(inner) == 1:
        el, opacity, lab, key, twin = inner[0]
        return [(el, opacity, label or lab, own, twin)]
    return [(el, opacity, f"{label}/{lab or key or k}" if label else lab,
             f"{own}/{key or k}", twin) for k, (el, opacity, lab, key, twin) in enumerate(inner)]


def _read(path, limits):
    """A drawing parsed twice by svgelements (shapes reified, and not: the
    geometry and gradients), once its tree passed the limits."""
    try:
        size = os.path.getsize(path)
        if size > limits["bytes"]:
            _refuse_limit(path, "the file has", size, "bytes", limits, "bytes")
        root = ET.parse(path).getroot()
        _check_tree(path, root, limits)
        svg = S.SVG.parse(path, reify=True, parse_display_none=True)
        twin = S.SVG.parse(path, reify=False, parse_display_none=True)
    except (ET.ParseError, ValueError) as e:
        raise ImportError_(f"{path}: not a readable SVG ({e})") from None
    except ArithmeticError as e:  # past the checks: said, if not by element
        raise ImportError_(f"{path}: its numbers cannot be computed ({e})") from None
    except OSError as e:
        raise ReadError(f"cannot read {path}: {e.strerror or e}") from None
    return svg, twin, _gradient_elements(root)


def _layers(paths, skip_unsupported, limits):
    layers, skipped, gradients = [], [], {}
    for path in paths:
        svg, twin, gradients[path] = _read(path, limits)
        for el, el_twin in zip(svg, twin):
            if isinstance(el, S.Group) and el.values.get(INKSCAPE + "groupmode") == "layer":
                label = _label(el) or el.id or f"layer{len(layers)}"
                shapes, bad = [], []
                _walk(el, el_twin, _own_opacity(el, 1.0),
                      float(el.values.get("opacity", 1.0) or 1.0), _label(el), shapes, bad)
                shapes = [entry + (gradients[path],) for entry in shapes]
                skipped += [(label, _what(e, name), why) for e, why, name in bad]
                layers.append((label, shapes))
    if not layers:
        raise ImportError_("no Inkscape layers (groups with inkscape:groupmode=\"layer\")")
    if skipped and not skip_unsupported:
        label, what, why = skipped[0]
        more = f" (and {len(skipped) - 1} more)" if len(skipped) > 1 else ""
        raise ImportError_(f"layer '{label}': {what} ({why}) cannot be drawn by libscm"
                           f"{more}: {FIX[why]}, or pass --skip-unsupported")
    return layers, skipped


# ---- paths and paint ----------------------------------------------------

def _cubic(a, b):
    """A line as a cubic: control points at a third and two thirds."""
    return [a + (b - a) * (1 / 3), a + (b - a) * (2 / 3), b]


def _canonical(twin):
    """(ops, points) with every drawing segment a cubic, from the shape as
    parsed without reifying: its segments in its own coordinates and the
    matrix that places them (the viewBox's, the layers', the groups', the
    clones' and its own). Arcs become cubics before the matrix is applied:
    an affine map takes a cubic to a cubic exactly, while svgelements'
    transformed arcs are wrong under a skew."""
    path = S.Path(twin)
    matrix = S.Matrix(path.transform)
    path.transform = S.Matrix()
    ops, pts = [], []
    for seg in path:
        if isinstance(seg, S.Move):
            ops.append("M")
            pts.append(seg.end)
        elif isinstance(seg, S.Close):
            ops.append("C")
            pts.extend(_cubic(seg.start, seg.end))
            ops.append("Z")
        elif isinstance(seg, S.Line):
            ops.append("C")
            pts.extend(_cubic(seg.start, seg.end))
        elif isinstance(seg, S.QuadraticBezier):
            p0, p1, p2 = seg.start, seg.control, seg.end
            ops.append("C")
            pts.extend([p0 + (p1 - p0) * (2 / 3), p2 + (p1 - p2) * (2 / 3), p2])
        elif isinstance(seg, S.CubicBezier):
            ops.append("C")
            pts.extend([seg.control1, seg.control2, seg.end])
        elif isinstance(seg, S.Arc):
            for c in seg.as_cubic_curves():
                ops.append("C")
                pts.extend([c.control1, c.control2, c.end])
    pts = [matrix.point_in_matrix_space(p) for p in pts]
    return ops, [(float(p.x), float(p.y)) for p in pts]


def _rgba(color):
    if color is None or color.value is None:
        return [0.0, 0.0, 0.0, 0.0]
    return [color.red / 255, color.green / 255, color.blue / 255, color.alpha / 255]


def _number(value, default):
    try:
        return float(str(value).strip().rstrip("px"))
    except (TypeError, ValueError):
        return default


def _paint(el, where):
    """What a shape's style says, in absolute units (dashes scaled like the
    width by the transforms applied)."""
    width = getattr(el, "implicit_stroke_width", None)
    width = float(width if width is not None else el.stroke_width or 0.0)
    # Dash lengths are user units, as the style's stroke-width: scale them as
    # the applied transforms (viewBox, groups) scaled the width.
    raw_width = _number(el.values.get("stroke-width", 1), 1.0)
    scale = width / raw_width if raw_width > 0 and width > 0 else 1.0
    dashes = str(el.values.get("stroke-dasharray") or "none")
    entries = [] if dashes == "none" else [d for d in re.split(r"[\s,]+", dashes.strip()) if d]
    if len(entries) * (1 + len(entries) % 2) > MAX_DASHES:  # an odd list counts twice
        raise ImportError_(f"{where}: its dash array has {len(entries)} entries, libscm draws "
                           f"at most {MAX_DASHES} (an odd list counts twice)")
    dash_list = [_number(d, 0.0) * scale for d in entries]
    if len(dash_list) % 2:  # SVG repeats an odd list
        dash_list *= 2
    if dash_list and not any(dash_list):
        dash_list = []
    return {"fill": _rgba(el.fill), "stroke": _rgba(el.stroke), "width": width,
            "join": JOINS.get(str(el.values.get("stroke-linejoin", "miter")), "miter"),
            "cap": CAPS.get(str(el.values.get("stroke-linecap", "butt")), "butt"),
            "miter_limit": max(1.0, _number(el.values.get("stroke-miterlimit", 4), 4.0)),
            "fill_rule": "evenodd" if el.values.get("fill-rule") == "evenodd" else "nonzero",
            "dashes": dash_list,
            "dash_offset": _number(el.values.get("stroke-dashoffset", 0), 0.0) * scale}


# ---- gradients ---------------------------------------------------------------

SVG_NS = "{http://www.w3.org/2000/svg}"
XLINK = "{http://www.w3.org/1999/xlink}href"


def _gradient_elements(root):
    """The document's gradients by id."""
    return {g.get("id"): g for g in root.iter()
            if g.tag in (SVG_NS + "linearGradient", SVG_NS + "radialGradient") and g.get("id")}


def _style(el):
    out = dict(el.attrib)
    for part in (el.get("style") or "").split(";"):
        if ":" in part:
            k, v = part.split(":", 1)
            out[k.strip()] = v.strip()
    return out


def _fraction(value, default):
    """A length or a percentage, as a number (percentages as fractions)."""
    if value is None:
        return default
    value = str(value).strip()
    if value.endswith("%"):
        return float(value[:-1]) / 100
    return float(re.sub(r"[a-z]+$", "", value))


def _gradient(gradients, gid, twin, where):
    """A gradient paint in px: its kind, extend, points and stops, resolved
    through its href chain, its units and transforms and the shape's."""
    chain, seen = [], set()
    g = gradients.get(gid)
    while g is not None and g.get("id") not in seen:
        seen.add(g.get("id"))
        chain.append(g)
        ref = g.get(XLINK) or g.get("href")
        g = gradients.get(ref[1:]) if ref and ref.startswith("#") else None
    if not chain:
        raise ImportError_(f"{where}: its paint url(#{gid}) names no gradient")

    def attr(name, default=None):
        for link in chain:
            if link.get(name) is not None:
                return link.get(name)
        return default
    kind = "linear" if chain[0].tag == SVG_NS + "linearGradient" else "radial"
    stops = next(([s for s in link if s.tag == SVG_NS + "stop"] for link in chain
                  if any(s.tag == SVG_NS + "stop" for s in link)), [])
    if not 1 <= len(stops) <= 16:
        raise ImportError_(f"{where}: gradient '{gid}' has {len(stops)} stops (1 to 16)")
    out_stops = []
    for stop in stops:
        st = _style(stop)
        c = S.Color(st.get("stop-color", "black"))
        alpha = c.alpha / 255 * _fraction(st.get("stop-opacity"), 1.0)
        out_stops.append([_fraction(stop.get("offset"), 0.0), c.red / 255, c.green / 255,
                          c.blue / 255, alpha])
    bbox_units = attr("gradientUnits", "objectBoundingBox") != "userSpaceOnUse"
    m = S.Matrix(attr("gradientTransform", ""))
    if bbox_units:
        x0, y0, x1, y1 = twin.bbox(transformed=False) or (0, 0, 1, 1)
        m = m * S.Matrix(f"matrix({x1 - x0},0,0,{y1 - y0},{x0},{y0})")
    m = m * S.Matrix(twin.transform)

    def at(x, y):
        p = m.point_in_matrix_space((x, y))
        return [float(p.x), float(p.y)]
    scale = abs(m.a * m.d - m.b * m.c) ** 0.5
    if kind == "linear":
        points = at(_fraction(attr("x1"), 0.0), _fraction(attr("y1"), 0.0)) + \
            at(_fraction(attr("x2"), 1.0 if bbox_units else 0.0), _fraction(attr("y2"), 0.0))
    else:
        cx, cy = _fraction(attr("cx"), 0.5), _fraction(attr("cy"), 0.5)
        r = _fraction(attr("r"), 0.5)
        fx, fy = _fraction(attr("fx"), cx), _fraction(attr("fy"), cy)
        points = at(cx, cy) + [r * scale] + at(fx, fy) + [_fraction(attr("fr"), 0.0) * scale]
    return {"kind": kind, "extend": attr("spreadMethod", "pad"), "points": points,
            "stops": out_stops}


def _describe(label, shapes, limits):
    """A layer's paths (key -> description) and tug points (name -> xy)."""
    paths, tugs, order, n_points = {}, {}, [], 0
    for index, (el, opacity, name, key, twin, gradients) in enumerate(shapes):
        kind = type(el).__name__.lower()
        where = f"layer '{label}', " + (f"{kind} '{key}'" if key else f"an unnamed {kind}")
        try:
            n_points += _describe_one(where, index, el, opacity, name, key, twin, gradients,
                                      paths, tugs, order, limits)
        except (ArithmeticError, ValueError) as e:  # numbers past what floats hold
            raise ImportError_(f"{where}: its numbers cannot be computed ({e})") from None
        if n_points > limits["points"]:
            _refuse_limit(f"layer '{label}'", "draws", n_points, "points", limits,
                          f"points (at {where})")
    return [(k, paths[k]) for k in order], tugs


def _describe_one(where, index, el, opacity, name, key, twin, gradients, paths, tugs, order,
                  limits):
    """One shape of a layer into paths or tugs; the points it added."""
    if name and name.startswith("tug:"):
        # The centre of its own box, placed: exact for a circle under
        # any transform (an affine map keeps a centre of symmetry).
        x0, y0, x1, y1 = twin.bbox(transformed=False) or (0, 0, 0, 0)
        c = S.Matrix(twin.transform).point_in_matrix_space(((x0 + x1) / 2, (y0 + y1) / 2))
        tugs[_name(name[4:])] = (float(c.x), float(c.y))
        return 0
    ops, points = _canonical(twin)
    if not ops:
        return 0
    if len(ops) > limits["segments"]:  # arcs become up to 12 cubics, Z two segments
        raise ImportError_(f"{where} has {len(ops)} segments as cubics, more than the limit "
                           f"{limits['segments']} ({OPTION['segments']} raises it)")
    key = key or f"#{index}"
    if key in paths:
        raise ImportError_(f"{where}: two paths are called '{key}' (labels and "
                           "ids name paths across layers: make them unique)")
    paint = _paint(el, where)
    for which in ("fill", "stroke"):  # url(#id): a gradient of the document
        ref = re.match(r"url\(#([^)]+)\)", str(el.values.get(which) or ""))
        if ref:
            paint[which + "_gradient"] = _gradient(gradients, ref.group(1), twin, where)
            paint[which] = [0.0, 0.0, 0.0, 1.0]
    paths[key] = dict(key=key, ops=ops, points=points, opacity=opacity,
                      labelled=bool(name), **paint)
    order.append(key)
    return len(points)


def _parts(keys):
    """A layer's parts as the artist reads them: how many, and which."""
    shown = ", ".join(f"'{k}'" for k in keys[:12])
    more = f" and {len(keys) - 12} more" if len(keys) > 12 else ""
    return f"{len(keys)} path{'s' if len(keys) != 1 else ''} ({shown}{more})"


def _difference(first_label, first_keys, keys):
    """What one layer lacks and has that the first layer has and lacks."""
    missing = [k for k in first_keys if k not in keys]
    extra = [k for k in keys if k not in first_keys]
    parts = []
    if missing:
        parts.append("lacks " + ", ".join(f"'{k}'" for k in missing))
    if extra:
        parts.append("has " + ", ".join(f"'{k}'" for k in extra) +
                     f", which layer '{first_label}' lacks")
    return "; ".join(parts)


def _match(described):
    """The layers' paths in one order: by label or id where a layer's names
    are the first layer's, else by order (Inkscape renames ids when it
    duplicates a layer) -- which needs the same number of paths in every
    layer, and no labels that differ."""
    first_label, first, _ = described[0]
    first_keys = [k for k, _ in first]
    for label, paths, _ in described[1:]:
        keys = [k for k, _ in paths]
        if len(keys) != len(first_keys):
            labelled = any(p["labelled"] for _, p in first + paths)
            detail = _difference(first_label, first_keys, keys) if labelled else ""
            raise ImportError_(f"layer '{label}' has {_parts(keys)}, layer '{first_label}' has "
                               f"{_parts(first_keys)}" + (f": it {detail}" if detail else "") +
                               " (every layer draws the same parts; paths are matched by "
                               "label, then id, then order)")
    layers = [[p for _, p in first]]
    for label, paths, _ in described[1:]:
        keys = [k for k, _ in paths]
        if set(keys) == set(first_keys):
            by_key = dict(paths)
            layers.append([by_key[k] for k in first_keys])
            continue
        if any(p["labelled"] for _, p in first + paths):
            raise ImportError_(f"layer '{label}' {_difference(first_label, first_keys, keys)} "
                               "(paths are matched by label, then id, then order)")
        layers.append([p for _, p in paths])
    return layers, first_keys


def _check_structure(labels, layers):
    for li in range(1, len(layers)):
        for a, b in zip(layers[0], layers[li]):
            here = f"layer '{labels[li]}', path '{b['key']}'"
            there = f"layer '{labels[0]}'" + (f" ('{a['key']}')" if a["key"] != b["key"] else "")
            for k, (oa, ob) in enumerate(zip(a["ops"], b["ops"])):
                if oa != ob:
                    raise ImportError_(f"{here}: segment {k} is {ob}, {there} has {oa}")
            if len(a["ops"]) != len(b["ops"]):
                raise ImportError_(f"{here}: {len(b['ops'])} segments, {there} has "
                                   f"{len(a['ops'])}")
            if len(a["dashes"]) != len(b["dashes"]):
                raise ImportError_(f"{here}: {len(b['dashes'])} dashes, {there} has "
                                   f"{len(a['dashes'])}")


# ---- the state space ------------------------------------------------------

def _space(labels, mapping):
    """Factors and, per vertex in row-major order, the layer drawn there."""
    if mapping is None:
        symbols = [_name(label) for label in labels]
        if len(set(symbols)) != len(symbols):
            raise ImportError_("two layers have the same label")
        if len(symbols) > 64:
            raise ImportError_("more than 64 layers in one simplex; give a mapping file")
        return [{"name": "pose", "symbols": symbols, "simplices": [symbols]}], \
            list(range(len(labels)))
    if not isinstance(mapping, dict) or "factors" not in mapping or "layers" not in mapping:
        raise ImportError_("the mapping file needs \"factors\" and \"layers\" (see --help)")
    factors = mapping["factors"]
    where = {}
    for label, place in mapping["layers"].items():
        if label not in labels:
            raise ImportError_(f"the mapping names layer '{label}', which no drawing has")
        try:
            key = tuple(place[f["name"]] for f in factors)
        except (KeyError, TypeError):
            raise ImportError_(f"the mapping's layer '{label}' does not give a symbol for "
                               "every factor") from None
        if key in where:
            raise ImportError_(f"layers '{labels[where[key]]}' and '{label}' map to the same "
                               f"vertex {key}")
        where[key] = labels.index(label)
    order = []

    def walk(i, prefix):
        if i == len(factors):
            if tuple(prefix) not in where:
                raise ImportError_(f"no layer for the vertex {tuple(prefix)}")
            order.append(where[tuple(prefix)])
            return
        for s in factors[i]["symbols"]:
            walk(i + 1, prefix + [s])

    walk(0, [])
    return factors, order


# ---- the scene -------------------------------------------------------------

class _Params:
    """Parameters with a value per layer; a number the same in every layer
    stays a constant of the graphic. Nothing that is not finite passes."""

    def __init__(self, labels):
        self.labels = labels
        self.names, self.values = [], [[] for _ in labels]

    def add(self, name, per_layer):
        for label, v in zip(self.labels, per_layer):
            if not math.isfinite(v):
                raise ImportError_(f"layer '{label}': {name} is {v}, not a finite number (a "
                                   "transform, coordinate, width or colour out of range)")
        if max(per_layer) - min(per_layer) < 1e-12:
            return round(per_layer[0], 9)
        self.names.append(name)
        for row, v in zip(self.values, per_layer):
            row.append(v)
        return name


def _paint_item(params, name, per, which, key, labels):
    """A path's fill or stroke for the scene: RGBA parameters, or a gradient
    whose points and stops are parameters (the same kind and number of stops
    in every layer)."""
    grads = [p.get(which + "_gradient") for p in per]
    if all(g is None for g in grads):
        return [params.add(f"{name}.{c}", [p[which][k] for p in per])
                for k, c in enumerate("rgba")]
    first = next(g for g in grads if g is not None)
    for label, g in zip(labels, grads):
        if g is None or g["kind"] != first["kind"] or len(g["stops"]) != len(first["stops"]):
            raise ImportError_(f"layer '{label}', path '{key}': its {which} is not a "
                               f"{first['kind']} gradient of {len(first['stops'])} stops as in "
                               "the other layers (give every layer the same kind of paint)")
    out = {first["kind"]: [params.add(f"{name}.{k}", [g["points"][k] for g in grads])
                           for k in range(len(first["points"]))],
           "stops": [[params.add(f"{name}.stop{i}.{c}", [g["stops"][i][k] for g in grads])
                      for k, c in enumerate(["offset", "r", "g", "b", "a"])]
                     for i in range(len(first["stops"]))]}
    if first["extend"] in ("repeat", "reflect"):
        out["extend"] = first["extend"]
    return out


def build_model(paths, mapping=None, skip_unsupported=False, name="drawing", limits=None):
    """One model from the drawings at paths: (its factors, the model (a dict
    of the scene file's), what was skipped: [(layer, element, why)]).
    limits: LIMITS, or some of them raised."""
    limits = dict(LIMITS, **(limits or {}))
    # A number past what floats hold is refused by name (_Params.add):
    # numpy's warnings about it on the way would be lines nobody asked for.
    with _quiet_numbers():
        raw, skipped = _layers(paths, skip_unsupported, limits)
        described = [(label,) + _describe(label, shapes, limits) for label, shapes in raw]
    labels = [d[0] for d in described]
    layers, keys = _match([(label, paths, tugs) for label, paths, tugs in described])
    _check_structure(labels, layers)
    factors, order = _space(labels, mapping)
    params = _Params(labels)
    items, tugs = [], []
    for i, key in enumerate(keys):
        items.append({"path": _path_item(params, _name(key), [layer[i] for layer in layers],
                                         key, labels)})
    marked = sorted(set().union(*(set(t) for _, _, t in described)))
    for tug in marked:
        missing = [label for label, _, t in described if tug not in t]
        if missing:
            raise ImportError_(f"layer '{missing[0]}' lacks the tug point 'tug:{tug}' (every "
                               "layer marks the same tug points)")
        x = params.add(f"tug.{tug}.x", [t[tug][0] for _, _, t in described])
        y = params.add(f"tug.{tug}.y", [t[tug][1] for _, _, t in described])
        items.append({"path": {"ops": "M", "points": [[x, y]]}})
        tugs.append({"name": tug, "path": len(items) - 1, "point": 0})
    if not marked:  # a tug point at every path's first point
        tugs = [{"name": _name(key), "path": i, "point": 0} for i, key in enumerate(keys)]
    if not params.names:  # a model needs a parameter: the layers drew alike
        params.names.append("still")
        for row in params.values:
            row.append(0.0)
    model = {"name": name, "factors": [f["name"] for f in factors],
             "parameters": params.names, "vertices": [params.values[li] for li in order],
             "graphic": {"items": items, "tug_points": tugs}}
    return factors, model, skipped


def _path_item(params, name, per, key, labels):
    """One path of the graphic: every number that differs between the layers
    (per: the path in each layer) a parameter."""
    points = [[params.add(f"{name}.p{k}.{c}", [p["points"][k][j] for p in per])
               for j, c in enumerate("xy")] for k in range(len(per[0]["points"]))]
    item = {"ops": " ".join(per[0]["ops"]), "points": points, "join": per[0]["join"],
            "cap": per[0]["cap"], "fill_rule": per[0]["fill_rule"]}
    if any(p["fill"][3] > 0 for p in per):
        item["fill"] = _paint_item(params, f"{name}.fill", per, "fill", key, labels)
    if any(p["stroke"][3] > 0 and p["width"] > 0 for p in per):
        item["stroke"] = _paint_item(params, f"{name}.stroke", per, "stroke", key, labels)
        item["width"] = params.add(f"{name}.width", [p["width"] for p in per])
        item["miter_limit"] = params.add(f"{name}.miter_limit", [p["miter_limit"] for p in per])
        if per[0]["dashes"]:
            item["dashes"] = [params.add(f"{name}.dash{k}", [p["dashes"][k] for p in per])
                              for k in range(len(per[0]["dashes"]))]
            item["dash_offset"] = params.add(f"{name}.dash_offset",
                                             [p["dash_offset"] for p in per])
    opacity = params.add(f"{name}.opacity", [p["opacity"] for p in per])
    if opacity != 1:
        item["opacity"] = opacity
    return item


def build_scene(paths, mapping=None, skip_unsupported=False, base=".", limits=None):
    """The scene (a dict, the JSON document) and what was skipped. With a
    mapping that lists "models", each model comes from its own drawings
    (paths relative to `base`, the mapping file's folder) over the scene
    factors it names; else one model from the drawings at paths."""
    if isinstance(mapping, dict) and "models" in mapping:
        return _whole_scene(mapping, skip_unsupported, base, limits)
    name = mapping.get("model", "drawing") if isinstance(mapping, dict) else "drawing"
    factors, model, skipped = build_model(paths, mapping, skip_unsupported, name, limits)
    return {"format": "scm-scene", "version": 1, "factors": factors, "models": [model],
            "tug_points": [{"name": t["name"], "model": name, "point": t["name"]}
                           for t in model["graphic"]["tug_points"]]}, skipped


def _whole_scene(mapping, skip_unsupported, base, limits):
    """Several models sharing the mapping's factors: each from its drawings,
    with its placement and attachment; the scene's tug points, draw order
    and behaviours as the mapping gives them (by default every model's tug
    points, named MODEL.POINT)."""
    factors = {f.get("name"): f for f in mapping.get("factors", [])}
    models, skipped, points = [], [], []
    for m in mapping["models"]:
        name = m.get("name")
        where = f"the mapping's model '{name}'"
        if not name or "svg" not in m or "layers" not in m:
            raise ImportError_(f"{where}: a model needs \"name\", \"svg\" and \"layers\"")
        unknown = [f for f in m.get("factors", []) if f not in factors]
        if unknown or not m.get("factors"):
            raise ImportError_(f"{where}: its \"factors\" must name the mapping's factors "
                               f"({', '.join(unknown) or 'none given'})")
        svgs = m["svg"] if isinstance(m["svg"], list) else [m["svg"]]
        try:
            _, model, bad = build_model([os.path.join(base, p) for p in svgs],
                                        {"factors": [factors[f] for f in m["factors"]],
                                         "layers": m["layers"]}, skip_unsupported, name,
                                        limits)
        except ImportError_ as e:
            raise ImportError_(f"model '{name}': {e}") from None
        for key in ("placement", "attach"):
            if key in m:
                model[key] = m[key]
        models.append(model)
        skipped += bad
        points += [{"name": f"{name}.{t['name']}", "model": name, "point": t["name"]}
                   for t in model["graphic"]["tug_points"]]
    scene = {"format": "scm-scene", "version": 1, "factors": list(factors.values()),
             "models": models, "tug_points": mapping.get("tug_points", points)}
    for key in ("draw_order", "clips", "behaviors"):
        if key in mapping:
            scene[key] = mapping[key]
    return scene, skipped


# ---- the command ----------------------------------------------------------

def _write(path, scene, limits):
    """Atomically: a temporary file beside it, renamed over it; nothing past
    the byte limit, nothing that is not a finite number."""
    try:
        text = json.dumps(scene, indent=1, allow_nan=False) + "\n"  # ASCII: bytes = chars
    except ValueError as e:  # the checks above let no NaN through: a last guard
        raise ImportError_(f"{path}: the scene would hold a number JSON cannot ({e})") from None
    if len(text) > limits["bytes"]:
        _refuse_limit(path, "the scene would be", len(text), "bytes", limits, "bytes")
    temp = f"{path}.tmp-{os.getpid()}"
    try:
        with open(temp, "w") as f:
            f.write(text)
        os.replace(temp, path)
    except OSError as e:
        try:
            os.remove(temp)
        except OSError:
            pass
        raise ReadError(f"cannot write {path}: {e.strerror or e}") from None


def _no_constant(name):
    raise ImportError_(f"the mapping file has {name}, which is no number JSON allows")


def _limits(args):
    return {key: getattr(args, "max_" + key) for key in LIMITS}


def _attempt(args):
    """One import: (its exit code, what to say: [(stream, line)])."""
    try:
        mapping = None
        if args.map:
            try:
                with open(args.map) as f:
                    mapping = json.load(f, parse_constant=_no_constant)
            except json.JSONDecodeError as e:
                raise ImportError_(f"{args.map}:{e.lineno}:{e.colno}: {e.msg}") from None
            except OSError as e:
                raise ReadError(f"cannot read {args.map}: {e.strerror or e}") from None
        if not args.drawings and not (isinstance(mapping, dict) and "models" in mapping):
            raise Usage("give the drawings, or a mapping file that lists \"models\"")
        limits = _limits(args)
        scene, skipped = build_scene(args.drawings, mapping, args.skip_unsupported,
                                     os.path.dirname(os.path.abspath(args.map)) if args.map
                                     else ".", limits)
        _write(args.output, scene, limits)
    except Usage as e:
        return EXIT_USAGE, [(sys.stderr, f"scm-import-svg: {e}")]
    except ImportError_ as e:
        return EXIT_REFUSED, [(sys.stderr, f"scm-import-svg: {e}")]
    except ReadError as e:
        return EXIT_IO, [(sys.stderr, f"scm-import-svg: {e}")]
    except Exception as e:  # noqa: BLE001 -- never a traceback for an artist
        return EXIT_REFUSED, [(sys.stderr, f"scm-import-svg: cannot import "
                               f"{', '.join(args.drawings)}: {type(e).__name__}: {e}")]
    said = [(sys.stderr, f"scm-import-svg: skipped {what} in layer '{layer}' ({why})")
            for layer, what, why in skipped]
    for model in scene["models"]:
        said.append((sys.stdout, f"{args.output}: model {model['name']}: "
                     f"{len(model['vertices'])} configurations, {len(model['parameters'])} "
                     f"parameters, {len(model['graphic']['items'])} paths"))
    said.append((sys.stdout, f"{args.output}: tug points "
                 f"{', '.join(t['name'] for t in scene['tug_points'])}"))
    return 0, said


def _say(said):
    for stream, line in said:
        print(line, file=stream, flush=True)  # flushed: a watcher's reader waits for it


def _run(args):
    """One import; returns the exit code, having said what happened."""
    code, said = _attempt(args)
    _say(said)
    return code


def _stamp(args):
    """What a change of the watched files changes: each one's modification
    time to the nanosecond, size and inode (a save by renaming)."""
    files = list(args.drawings) + ([args.map] if args.map else [])
    try:
        with open(args.map) as f:  # a whole scene's drawings too
            base = os.path.dirname(os.path.abspath(args.map))
            for m in json.load(f).get("models", []):
                svgs = m.get("svg", [])
                files += [os.path.join(base, p) for p in (svgs if isinstance(svgs, list)
                                                          else [svgs])]
    except (OSError, TypeError, ValueError, AttributeError):
        pass
    stamps = []
    for name in files:
        try:
            st = os.stat(name)
            stamps.append((name, st.st_mtime_ns, st.st_size, st.st_ino))
        except (OSError, TypeError, ValueError):
            stamps.append((name, None))
    return stamps


WATCH_POLL = 0.1    # seconds between looks at the files
WATCH_SETTLE = 3    # looks in a row without a change before a file is read


def _watch(args, seen, stamp=_stamp, attempt=_attempt, sleep=time.sleep, say=_say):
    """Imports again whenever the files change, once they have settled (an
    editor may write a file in several steps); an import that fails while
    the files changed under it is not said but tried again once they
    settle. seen: the stamps the last import read (taken before it, so that
    a save during it counts). Ends at Ctrl-C (KeyboardInterrupt)."""
    while True:
        sleep(WATCH_POLL)
        now = stamp(args)
        if now == seen:
            continue
        quiet = 0
        while quiet < WATCH_SETTLE:
            sleep(WATCH_POLL)
            later = stamp(args)
            quiet = quiet + 1 if later == now else 0
            now = later
        code, said = attempt(args)
        seen = now
        if code != 0 and stamp(args) != now:
            continue  # read while still being written: the next round reads it whole
        say(said)


def _positive(text):
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"'{text}' is not a positive whole number")
    return value


def main(argv=None):
    parser = argparse.ArgumentParser(prog="scm-import-svg",
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     description=__doc__,
                                     usage=argparse.SUPPRESS)
    parser.add_argument("drawings", nargs="*", help="SVG files (their Inkscape layers)")
    parser.add_argument("-o", "--output", required=True, help="the scene file to write")
    parser.add_argument("--map", help="a mapping file placing layers at vertices")
    parser.add_argument("--skip-unsupported", action="store_true",
                        help="leave out what cannot be drawn (listed) instead of refusing")
    parser.add_argument("--watch", action="store_true",
                        help="import again whenever a drawing or the mapping changes")
    for key, default in LIMITS.items():
        parser.add_argument(OPTION[key], dest="max_" + key, type=_positive, default=default,
                            metavar="N", help=f"limit (default {default}; see Limits)")
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:
        return EXIT_USAGE if e.code else 0
    if args.max_segments > SEGMENTS_FIXED:
        print(f"scm-import-svg: --max-segments {args.max_segments}: at most {SEGMENTS_FIXED}, "
              "the scene reader's own limit", file=sys.stderr)
        return EXIT_USAGE
    seen = _stamp(args) if args.watch else None  # before the import: a save during it counts
    status = _run(args)
    if not args.watch:
        return status
    try:
        _watch(args, seen)
    except KeyboardInterrupt:
        return 0


if __name__ == "__main__":
    sys.exit(main())
