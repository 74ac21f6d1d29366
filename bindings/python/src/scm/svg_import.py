"""scm-import-svg: artists' drawings into libscm scene files.

Each Inkscape layer of the drawings (a group with inkscape:groupmode="layer",
named by its inkscape:label) is one example configuration. Hidden layers
count; transforms on layers and groups are applied. All layers must have the
same structure: the same paths in the same order, with the same segments
once lines, quadratic curves and arcs are turned into cubic curves. Fills,
strokes (RGBA) and stroke widths become parameters too.

By default the layers are the symbols of one factor, "pose", a single
simplex, so any mix of the poses interpolates. A mapping file places layers
at vertices of any state space instead:

    {"factors": [{"name": "mood", "symbols": ["calm", "angry"],
                  "simplices": [["calm", "angry"]]}, ...],
     "layers": {"calm face": {"mood": "calm", ...}, ...}}

Usage: scm-import-svg DRAWING.svg [MORE.svg ...] -o SCENE.json [--map MAP.json]
"""
import argparse
import json
import re
import sys

import svgelements as S

INKSCAPE = "{http://www.inkscape.org/namespaces/inkscape}"


class ImportError_(Exception):
    """A drawing that cannot become a model; the message says where."""


def _name(text):
    """A libscm name from a label: forbidden characters become '_'."""
    out = re.sub(r"[\s,;:={}\[\]]", "_", text.strip())[:64]
    return out or "_"


def _layers(paths):
    layers = []
    for path in paths:
        svg = S.SVG.parse(path, reify=True, parse_display_none=True)
        for el in svg:
            if isinstance(el, S.Group) and el.values.get(INKSCAPE + "groupmode") == "layer":
                label = el.values.get(INKSCAPE + "label") or el.id or f"layer{len(layers)}"
                drawn = [e for e in el.select() if isinstance(e, S.Path) and len(e) > 0]
                layers.append((label, drawn))
    if not layers:
        raise ImportError_("no Inkscape layers (groups with inkscape:groupmode=\"layer\")")
    return layers


def _cubic(a, b):
    """A line as a cubic: control points at a third and two thirds."""
    return [a + (b - a) * (1 / 3), a + (b - a) * (2 / 3), b]


def _canonical(path):
    """(ops, points) with every drawing segment a cubic."""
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
        else:
            raise ImportError_(f"unsupported segment {type(seg).__name__}")
    return ops, [(float(p.x), float(p.y)) for p in pts]


def _rgba(color):
    if color is None or color.value is None:
        return [0.0, 0.0, 0.0, 0.0]
    return [color.red / 255, color.green / 255, color.blue / 255, color.alpha / 255]


def _width(el):
    w = getattr(el, "implicit_stroke_width", None)
    return float(w if w is not None else el.stroke_width or 0.0)


def _describe(layers):
    """Per layer, per path: ops, points, fill, stroke, width; checked alike."""
    described = []
    for label, paths in layers:
        described.append((label, [dict(zip(("ops", "points"), _canonical(p)), id=p.id,
                                       fill=_rgba(p.fill), stroke=_rgba(p.stroke), width=_width(p))
                                  for p in paths]))
    first_label, first = described[0]
    for label, paths in described[1:]:
        if len(paths) != len(first):
            raise ImportError_(f"layer '{label}' has {len(paths)} paths, layer "
                               f"'{first_label}' has {len(first)}")
        for i, (a, b) in enumerate(zip(first, paths)):
            for k, (oa, ob) in enumerate(zip(a["ops"], b["ops"])):
                if oa != ob:
                    raise ImportError_(f"layer '{label}', path {i} ({b['id']}): segment {k} is "
                                       f"{ob}, layer '{first_label}' has {oa}")
            if len(a["ops"]) != len(b["ops"]):
                raise ImportError_(f"layer '{label}', path {i} ({b['id']}): "
                                   f"{len(b['ops'])} segments, layer '{first_label}' has "
                                   f"{len(a['ops'])}")
    return described


def _space(labels, mapping):
    """Factors and, per vertex in row-major order, the layer drawn there."""
    if mapping is None:
        symbols = [_name(label) for label in labels]
        if len(set(symbols)) != len(symbols):
            raise ImportError_("two layers have the same label")
        if len(symbols) > 64:
            raise ImportError_("more than 64 layers in one simplex; give a mapping file")
        factors = [{"name": "pose", "symbols": symbols, "simplices": [symbols]}]
        return factors, list(range(len(labels)))
    factors = mapping["factors"]
    where = {}
    for label, place in mapping["layers"].items():
        if label not in labels:
            raise ImportError_(f"the mapping names layer '{label}', which no drawing has")
        key = tuple(place[f["name"]] for f in factors)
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


def build_scene(paths, mapping=None):
    """The scene (a dict, the JSON document) for the drawings at paths."""
    described = _describe(_layers(paths))
    labels = [label for label, _ in described]
    factors, order = _space(labels, mapping)
    params, items, tugs, scene_tugs = [], [], [], []
    per_layer = [[] for _ in described]
    template = described[0][1]
    for i, p in enumerate(template):
        names = []
        for k in range(len(p["points"])):
            names.append([f"path{i}.p{k}.x", f"path{i}.p{k}.y"])
        params.extend(n for xy in names for n in xy)
        fill = [f"path{i}.fill.{c}" for c in "rgba"]
        stroke = [f"path{i}.stroke.{c}" for c in "rgba"]
        width = f"path{i}.width"
        params.extend(fill + stroke + [width])
        item = {"ops": " ".join(p["ops"]), "points": names}
        if any(layer[1][i]["fill"][3] > 0 for layer in described):
            item["fill"] = fill
        if any(layer[1][i]["stroke"][3] > 0 for layer in described):
            item.update(stroke=stroke, width=width)
        items.append({"path": item})
        tugs.append({"name": f"path{i}", "path": i, "point": 0})
        scene_tugs.append({"name": f"path{i}", "model": "drawing", "point": f"path{i}"})
        for li, (_, layer_paths) in enumerate(described):
            q = layer_paths[i]
            per_layer[li].extend(v for xy in q["points"] for v in xy)
            per_layer[li].extend(q["fill"] + q["stroke"] + [q["width"]])
    return {
        "format": "scm-scene", "version": 1,
        "factors": factors,
        "models": [{"name": "drawing", "factors": [f["name"] for f in factors],
                    "parameters": params, "vertices": [per_layer[li] for li in order],
                    "graphic": {"items": items, "tug_points": tugs}}],
        "tug_points": scene_tugs,
    }


def main(argv=None):
    parser = argparse.ArgumentParser(prog="scm-import-svg", description=__doc__.split("\n\n")[0])
    parser.add_argument("drawings", nargs="+", help="SVG files (Inkscape layers)")
    parser.add_argument("-o", "--output", required=True, help="the scene file to write")
    parser.add_argument("--map", help="a mapping file placing layers at vertices")
    args = parser.parse_args(argv)
    try:
        mapping = None
        if args.map:
            with open(args.map) as f:
                mapping = json.load(f)
        scene = build_scene(args.drawings, mapping)
    except (ImportError_, OSError, ValueError, KeyError) as e:
        print(f"scm-import-svg: {e}", file=sys.stderr)
        return 1
    with open(args.output, "w") as f:
        json.dump(scene, f, indent=1)
        f.write("\n")
    print(f"{args.output}: {len(scene['models'][0]['vertices'])} configurations, "
          f"{len(scene['models'][0]['parameters'])} parameters")
    return 0


if __name__ == "__main__":
    sys.exit(main())
