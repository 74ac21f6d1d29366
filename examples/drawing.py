"""Helpers for the sample scenes: a model written as a pose function (one
drawing per vertex of its state space), turned into a scene file's model
whose every varying number is a parameter (section 3's re-parameterisation),
and a few shapes and paints."""
import itertools
import math

SKIN = [0.98, 0.82, 0.68, 1]
SHIRT = [0.25, 0.5, 0.85, 1]
TROUSERS = [0.3, 0.3, 0.38, 1]
INK = [0.1, 0.08, 0.08, 1]
WHITE = [1, 1, 1, 1]
LIPS = [0.65, 0.15, 0.2, 1]


def chain(name, symbols, state=None):
    factor = {"name": name, "symbols": symbols,
              "simplices": [[a, b] for a, b in zip(symbols, symbols[1:])]}
    factor["state"] = {state or symbols[len(symbols) // 2]: 1}
    return factor


def ellipse(cx, cy, rx, ry):
    """Four cubics (the usual 0.5523 handles) as ops and points."""
    k = 0.5523
    pts = [(cx + rx, cy),
           (cx + rx, cy + k * ry), (cx + k * rx, cy + ry), (cx, cy + ry),
           (cx - k * rx, cy + ry), (cx - rx, cy + k * ry), (cx - rx, cy),
           (cx - rx, cy - k * ry), (cx - k * rx, cy - ry), (cx, cy - ry),
           (cx + k * rx, cy - ry), (cx + rx, cy - k * ry), (cx + rx, cy)]
    return "M C C C C Z", pts


def limb(length, width, bulge):
    """A limb segment along +x from its joint: a rounded outline."""
    w = width / 2
    return "M C L C Z", [(0, -w), (length / 2, -w - bulge), (length, -w * 0.8), (length, -w * 0.8),
                         (length, w * 0.8), (length / 2, w + bulge), (0, w), (0, w)]


def model(name, factors, pose, paths, frames=(), tug_points=(), **extra):
    """A model from a pose function. factors: [(factor name, symbols)];
    frames: [(name, parent, kind)]; paths: [(name, ops, frame(s), paint)];
    pose(vertex) -> {"frames": {name: [numbers]}, "paths": {name: [(x, y)]},
    "paint": {path: {"fill": rgba, "opacity": x, ...}}} (paint optional: what
    it gives overrides the path's paint and may change between drawings)."""
    names = [f for f, _ in factors]
    vertices = [dict(zip(names, v)) for v in itertools.product(*[s for _, s in factors])]
    poses = [pose(v) for v in vertices]
    slots = []  # (key, getter) per number of the pose

    def key_values(key, get):
        values = [get(p) for p in poses]
        if max(values) - min(values) < 1e-12:
            return round(values[0], 6)
        slots.append((key, values))
        return key

    graphic_frames = []
    for fname, parent, kind in frames:
        n = len(poses[0]["frames"][fname])
        params = [key_values(f"{fname}.{k}", lambda p, f=fname, k=k: p["frames"][f][k])
                  for k in range(n)]
        frame = {"name": fname, "kind": kind, "params": params}
        if parent != "root":
            frame["parent"] = parent
        graphic_frames.append(frame)
    items = []
    for pname, ops, frame, paint in paths:
        n = len(poses[0]["paths"][pname])
        points = [[key_values(f"{pname}.{i}.{c}",
                              lambda p, n_=pname, i=i, j=j: p["paths"][n_][i][j])
                   for j, c in enumerate("xy")] for i in range(n)]
        paint = dict(paint)
        for key, value in poses[0].get("paint", {}).get(pname, {}).items():
            if isinstance(value, (list, tuple)):  # a colour that changes
                paint[key] = [key_values(f"{pname}.{key}.{k}",
                                         lambda p, n_=pname, key=key, k=k:
                                         p["paint"][n_][key][k]) for k in range(len(value))]
            else:  # an opacity or a width that changes
                paint[key] = key_values(f"{pname}.{key}",
                                        lambda p, n_=pname, key=key: p["paint"][n_][key])
        path = {"ops": ops, "points": points, **paint}
        if isinstance(frame, list):
            path["frames"] = frame
        else:
            path["frame"] = frame
        items.append({"path": path})
    graphic = {"frames": graphic_frames, "items": items, "tug_points": list(tug_points)}
    doc = {"name": name, "factors": names, "parameters": [k for k, _ in slots],
           "vertices": [[round(values[v], 6) for _, values in slots]
                        for v in range(len(vertices))],
           "graphic": graphic}
    doc.update(extra)
    return doc


def fill(colour, stroke=INK, width=2):
    return {"fill": colour, "stroke": stroke, "width": width, "join": "round"}


def ribbon(points, width):
    """A limb drawn as a filled outline: the polyline `points` widened to
    `width` (a list, one per point, or one number), mitred at its joints,
    its ends squared off half a width beyond the end points. Always 2n
    points, so drawings of the same limb blend."""
    n = len(points)
    widths = width if isinstance(width, (list, tuple)) else [width] * n
    left, right = [], []
    for i in range(n):
        a = points[max(i - 1, 0)]
        b = points[min(i + 1, n - 1)]
        dx, dy = b[0] - a[0], b[1] - a[1]
        d = math.hypot(dx, dy) or 1.0
        nx, ny = -dy / d, dx / d
        x, y = points[i]
        if i in (0, n - 1):  # the ends: half a width further along the limb
            s = -1 if i == 0 else 1
            x, y = x + s * dx / d * widths[i] / 2, y + s * dy / d * widths[i] / 2
        h = widths[i] / 2
        left.append((x + nx * h, y + ny * h))
        right.append((x - nx * h, y - ny * h))
    return left + right[::-1]
