"""The fern (paper section 4, Figure 5): twenty-one drawings on one
kite-shaped factor. The kite's tail is a chain from seed to crozier (the
fern grows from the ground, curled); its body is a triangulated 4 x 4 grid
of unfurling (rows) by swaying (columns), joined to the tail by a triangle
at the kite's bottom. Dragging the tip up from the seed grows the fern;
dragging it further unfurls it and sways it. make_scenes.py writes it to
fern.json."""
import math

from drawing import model

TAIL = ["seed", "sprout", "shoot", "hook", "crozier"]
UNFURL, SWAY = 4, 4
BODY = [f"u{u}s{s}" for u in range(UNFURL) for s in range(SWAY)]
STATIONS = 16          # points along the stem
PAIRS = range(3, 15)   # stations that carry a pair of leaflets


def factor():
    simplices = [[a, b] for a, b in zip(TAIL, TAIL[1:])]
    simplices.append(["crozier", "u0s1", "u0s2"])  # the kite's string joins its body
    for u in range(UNFURL - 1):
        for s in range(SWAY - 1):
            a, b = f"u{u}s{s}", f"u{u}s{s + 1}"
            c, d = f"u{u + 1}s{s}", f"u{u + 1}s{s + 1}"
            simplices += [[a, b, d], [a, c, d]]
    return {"name": "growth", "symbols": TAIL + BODY, "simplices": simplices,
            "state": {"seed": 1}}


def shape(symbol):
    """(grow, unfurl, sway) of a drawing."""
    if symbol in TAIL:
        return (0.08 + 0.92 * TAIL.index(symbol) / (len(TAIL) - 1), 0.0, 0.0)
    u, s = int(symbol[1]), int(symbol[3])
    return (1.0, u / (UNFURL - 1), -1 + 2 * s / (SWAY - 1))


def stem(grow, unfurl, sway):
    """Stations (x, y, tangent angle) from the ground up: the stem leans with
    the sway and curls into a crozier at its tip until it unfurls."""
    length = 30 + 190 * grow
    curl = (1 - unfurl) * (2.6 + 1.4 * grow) * math.pi  # total turning at the tip
    x = y = 0.0
    out = []
    for i in range(STATIONS):
        t = i / (STATIONS - 1)
        phi = -math.pi / 2 + 1.0 * sway * t * t + curl * t ** 3 * (1 - 0.4 * unfurl)
        out.append((x, y, phi))
        ds = length / (STATIONS - 1) * (1 - 0.55 * (1 - unfurl) * t)  # a coil tightens
        x += ds * math.cos(phi)
        y += ds * math.sin(phi)
    return out


def ribbon(stations, grow):
    """The stem as a filled ribbon: up the left side, down the right."""
    left, right = [], []
    for i, (x, y, phi) in enumerate(stations):
        t = i / (STATIONS - 1)
        w = (7 * (1 - t) + 0.0) * (0.45 + 0.55 * grow) / 2
        nx, ny = -math.sin(phi), math.cos(phi)
        left.append((x + nx * w, y + ny * w))
        right.append((x - nx * w, y - ny * w))
    return left + right[::-1]


def leaflet(base, phi, side, length, width):
    """A pointed leaflet from base, leaning toward the tip."""
    a = phi + side * (math.pi / 2 - 0.7)
    tip = (base[0] + length * math.cos(a), base[1] + length * math.sin(a))
    nx, ny = -math.sin(a), math.cos(a)
    mid = [(base[0] + f * (tip[0] - base[0]), base[1] + f * (tip[1] - base[1]))
           for f in (0.3, 0.7)]
    return [base, (mid[0][0] + nx * width, mid[0][1] + ny * width),
            (mid[1][0] + nx * width * 0.7, mid[1][1] + ny * width * 0.7), tip,
            (mid[1][0] - nx * width * 0.7, mid[1][1] - ny * width * 0.7),
            (mid[0][0] - nx * width, mid[0][1] - ny * width), base]


def mix(a, b, f):
    return [x + (y - x) * f for x, y in zip(a, b)]


YOUNG = [0.62, 0.8, 0.25, 1]   # a crozier is yellow-green
GROWN = [0.2, 0.55, 0.22, 1]   # an open frond deep green


def pose(v):
    grow, unfurl, sway = shape(v["growth"])
    st = stem(grow, unfurl, sway)
    paths = {"stem": ribbon(st, grow)}
    paint = {"stem": {"fill": mix(YOUNG, GROWN, unfurl)}}
    for i in PAIRS:
        t = i / (STATIONS - 1)
        x, y, phi = st[i]
        size = grow * (0.12 + 0.88 * unfurl) * (1 - t) ** 0.8
        for side, name in ((-1, "l"), (1, "r")):
            paths[f"{name}{i}"] = leaflet((x, y), phi, side, 6 + 58 * size, 2 + 9 * size)
            paint[f"{name}{i}"] = {"fill": mix(YOUNG, GROWN, unfurl * (0.6 + 0.4 * t))}
    seed_opacity = max(0.0, 1 - 4 * (grow - 0.08) / 0.92)
    paths["husk"] = [(-9, -2), (-9, -10), (9, -10), (9, -2)]
    paint["husk"] = {"opacity": round(seed_opacity, 6)}
    return {"paths": paths, "paint": paint}


def fern():
    leaf_paint = {"stroke": [0.12, 0.3, 0.12, 1], "width": 1.2, "join": "round",
                  "fill": GROWN}
    paths = [("ground", "M C C Z", "root", {"fill": [0.55, 0.4, 0.25, 1],
                                           "stroke": [0.35, 0.25, 0.15, 1], "width": 1.5}),
             ("husk", "M C Z", "root", {"fill": [0.45, 0.3, 0.15, 1],
                                       "stroke": [0.25, 0.15, 0.05, 1], "width": 1.2})]
    for i in PAIRS:
        paths += [(f"l{i}", "M C C Z", "root", leaf_paint),
                  (f"r{i}", "M C C Z", "root", leaf_paint)]
    paths.append(("stem", "M" + " L" * (2 * STATIONS - 1) + " Z", "root",
                  {"stroke": [0.12, 0.3, 0.12, 1], "width": 1.5, "join": "round",
                   "fill": GROWN}))

    def full_pose(v):
        p = pose(v)
        p["paths"]["ground"] = [(-60, 4), (-30, -8), (30, -8), (60, 4),
                                (40, 12), (-40, 12), (-60, 4)]
        return p
    m = model("fern", [("growth", TAIL + BODY)], full_pose, paths=paths,
              tug_points=[{"name": "tip", "path": len(paths) - 1, "point": STATIONS - 1}],
              placement=[0, 0, 0])
    return {"format": "scm-scene", "version": 1, "factors": [factor()], "models": [m],
            "tug_points": [{"name": "tip", "model": "fern", "point": "tip"}]}
