#!/usr/bin/env python3
"""Draws the pictures of docs/concepts.md with the library itself: the
paper's S1 x S2 state space and the images of its zones, the
re-parameterisation of a point as a blend of its zone's corners, a tug
across a zone boundary, and the wheel's hysteresis. The pictures are
libscm graphics rendered by its cairo backend; only the captions inside
them are written by PIL. Run by scripts/gallery."""
import io
import pathlib

import numpy as np
from PIL import Image, ImageDraw

import scm

ROOT = pathlib.Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "concepts"
GREY, INK = (0.55, 0.55, 0.55, 1), (0.15, 0.15, 0.2, 1)
ZONE_COLOURS = [(0.95, 0.55, 0.3, 0.35), (0.3, 0.6, 0.9, 0.35), (0.5, 0.8, 0.4, 0.35),
                (0.8, 0.45, 0.85, 0.35)]


def paper_model():
    """The paper's S1 x S2 (section 2.3) and the twelve configurations of
    its example (examples/s1xs2.json)."""
    f = scm.File(ROOT / "examples" / "s1xs2.json")
    return f, f.scene.model("point")


def dot(g, x, y, r, fill, frame=0):
    k = 0.5523 * r
    g.add_path([("M", x + r, y), ("C", x + r, y + k, x + k, y + r, x, y + r),
                ("C", x - k, y + r, x - r, y + k, x - r, y),
                ("C", x - r, y - k, x - k, y - r, x, y - r),
                ("C", x + k, y - r, x + r, y - k, x + r, y), ("Z",)], frame=frame, fill=fill)


def polygon(g, pts, fill=None, stroke=None, width=1.0, frame=0):
    g.add_path([("M", *pts[0])] + [("L", *p) for p in pts[1:]] + [("Z",)], frame=frame,
               fill=fill, stroke=stroke, stroke_width=width, join="round")


def line(g, pts, stroke, width, frame=0):
    g.add_path([("M", *pts[0])] + [("L", *p) for p in pts[1:]], frame=frame, stroke=stroke,
               stroke_width=width, join="round", cap="round")


def hull(points):
    """The convex hull of 2D points (monotone chain)."""
    pts = sorted(map(tuple, points))
    if len(pts) < 3:
        return pts

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and ((out[-1][0] - out[-2][0]) * (p[1] - out[-2][1]) -
                                     (out[-1][1] - out[-2][1]) * (p[0] - out[-2][0])) <= 0:
                out.pop()
            out.append(p)
        return out
    return half(pts)[:-1] + half(pts[::-1])[:-1]


def zone_images(model):
    """Per zone, the outline of the configurations its states reach."""
    space = model.space
    out = []
    for z in range(space.zone_count):
        simplices = space.zone_simplices(z)
        samples = []
        rng = np.random.default_rng(z)
        for _ in range(400):
            st = scm.State(space)
            weights = []
            for f, s in enumerate(simplices):
                c = space.factors[f]
                w = np.zeros(len(c.symbols))
                corners = [c.symbols.index(x) for x in c.simplices[s]]
                w[corners] = rng.dirichlet(np.ones(len(corners)) * 0.3)
                weights.append(w)
            st.weights = np.concatenate(weights)
            samples.append(model.eval(st))
        out.append(hull(samples))
    return out


def configuration_panel(g, model, frame):
    """The zones' images and the twelve vertex configurations."""
    for k, outline in enumerate(zone_images(model)):
        polygon(g, outline, fill=ZONE_COLOURS[k], stroke=(0.4, 0.4, 0.4, 0.6), width=0.02,
                frame=frame)
    for x, y in model.vertices:
        dot(g, x, y, 0.07, GREY, frame)


def png(graphic, width, height, view):
    data = graphic.render().to_png(width=width, height=height, fit=False, view=view,
                                   background=(1, 1, 1, 1))
    return Image.open(io.BytesIO(data)).convert("RGB")


def caption(im, texts):
    draw = ImageDraw.Draw(im)
    for (x, y), text in texts:
        draw.text((x, y), text, fill=(40, 40, 50))
    return im


def state_space():
    """S1 (a triangle and an edge), S2 (a chain), and what the model makes of
    their product: four zones, twelve configurations."""
    f, model = paper_model()
    g = scm.Graphic([])
    s1 = {"o": (0, 2), "p": (1, 0), "q": (2, 2), "r": (3.5, 2)}
    s2 = {"u": (0, 0), "v": (0, 1.2), "w": (0, 2.4)}
    polygon(g, [s1["o"], s1["p"], s1["q"]], fill=(0.55, 0.7, 0.9, 0.4), stroke=INK, width=0.04)
    line(g, [s1["q"], s1["r"]], INK, 0.04)
    for name, (x, y) in s1.items():
        dot(g, x, y, 0.09, INK)
    state = 0.25 * np.array(s1["o"]) + 0.5 * np.array(s1["p"]) + 0.25 * np.array(s1["q"])
    dot(g, *state, 0.13, (0.9, 0.3, 0.1, 1))
    at2 = g.add_frame("translate", [5, 0])
    line(g, [s2["u"], s2["v"], s2["w"]], INK, 0.04, frame=at2)
    for x, y in s2.values():
        dot(g, x, y, 0.09, INK, at2)
    dot(g, 0, 3 / 7 * 0 + 4 / 7 * 1.2, 0.13, (0.9, 0.3, 0.1, 1), at2)
    conf = g.add_frame("translate", [7, 0])
    configuration_panel(g, model, conf)
    x, y = model.eval(f.scene.model_state("point"))
    dot(g, 7 + x - 7, y, 0.13, (0.9, 0.3, 0.1, 1), conf)
    im = png(g, 760, 260, (60, 0, 0, 60, 30, 40))
    names = [((60 * x + 36, 60 * y + 44), n) for n, (x, y) in s1.items()] + \
        [((60 * (x + 5) + 10, 60 * y + 34), n) for n, (x, y) in s2.items()]
    return caption(im, names + [((20, 10), "S1: o p q (a triangle), q r (an edge)"),
                        ((320, 10), "S2: u v w"),
                        ((440, 10), "configurations: 4 zones, 12 vertices"),
                        ((20, 235), "state: S1 (0.25, 0.5, 0.25, 0), S2 (3/7, 4/7, 0)"),
                        ((440, 235), "its configuration: (1, 4/7)")])


def reparameterisation():
    """The state's configuration as the blend of its zone's six corners:
    each line's width is the corner's weight (product of the factors')."""
    f, model = paper_model()
    g = scm.Graphic([])
    configuration_panel(g, model, 0)
    st = f.scene.model_state("point")
    x = model.eval(st)
    w1, w2 = st.weights[:4], st.weights[4:]
    space = model.space
    for v in space.zone_corners(st.zone):
        a, b = v // 3, v % 3
        weight = w1[a] * w2[b]
        if weight > 0:
            line(g, [tuple(x), tuple(model.vertices[v])], (0.9, 0.3, 0.1, 0.8),
                 0.02 + 0.25 * weight)
    dot(g, *x, 0.12, (0.9, 0.3, 0.1, 1))
    im = png(g, 380, 260, (60, 0, 0, 60, 40, 40))
    return caption(im, [((10, 10), "a point: its zone's corners, blended"),
                        ((10, 235), "line width: the corner's weight, S1's times S2's")])


def tugging():
    """Dragging the point from the paper's state to (4, 2.5): twenty tugs,
    the path through three zones (its colour says the zone)."""
    f, model = paper_model()
    g = scm.Graphic([])
    configuration_panel(g, model, 0)
    sc = f.scene
    start = sc.tug_point_position("point")
    goal = np.array([4.0, 2.5])
    trail = [(tuple(start), sc.model_state("point").zone)]
    for k in range(1, 21):
        sc.tug("point", start + (goal - start) * k / 20)
        trail.append((tuple(sc.tug_point_position("point")), sc.model_state("point").zone))
    line(g, [p for p, _ in trail], (0.2, 0.2, 0.2, 0.8), 0.03)
    for p, zone in trail:
        dot(g, *p, 0.06, ZONE_COLOURS[zone][:3] + (1,))
    cross = [(goal[0] - 0.12, goal[1] - 0.12), (goal[0] + 0.12, goal[1] + 0.12)]
    line(g, cross, (0.8, 0.1, 0.1, 1), 0.04)
    line(g, [(goal[0] - 0.12, goal[1] + 0.12), (goal[0] + 0.12, goal[1] - 0.12)],
         (0.8, 0.1, 0.1, 1), 0.04)
    zones = sorted({z for _, z in trail})
    im = png(g, 380, 260, (60, 0, 0, 60, 40, 40))
    return caption(im, [((10, 10), f"a drag to (4, 2.5): zones {zones}"),
                        ((10, 235), "each dot a tug; the walk crosses zone boundaries")])


def wheel():
    """The wheel's turn is semi-conservative: rolling on the ground turns it,
    moving in the air does not, so a loop (roll right, lift, back left in
    the air, land, roll right again) ends at the same state turned further."""
    f = scm.File(ROOT / "examples" / "wheel.json")
    sc = f.scene
    # Each step a straight path, through C on the height chain G - C - A:
    # the moves accumulate; the pictures are taken at the named steps.
    path = [("start: on the ground, left", "pos:L=1;height:G=1"),
            ("rolled right: it turned", "pos:R=1;height:G=1"),
            (None, "pos:R=1;height:C=1"), ("lifted", "pos:R=1;height:A=1"),
            ("back left, in the air", "pos:L=1;height:A=1"), (None, "pos:L=1;height:C=1"),
            ("landed: the start's state", "pos:L=1;height:G=1"),
            ("rolled right again", "pos:R=1;height:G=1")]
    steps = [step for step in path if step[0] is not None]
    frames = []
    for label, spec in path:
        target = dict(part.split(":") for part in spec.split(";"))
        for k in range(1, 11):
            for factor, weights in target.items():
                now = sc.factor(factor)[1]
                want = np.zeros_like(now)
                want[sc.factor_complex(factor).symbols.index(weights.split("=")[0])] = 1
                sc.set_factor_weights(factor, now + (want - now) * k / 10 if k < 10 else want)
        if label is not None:
            frames.append((sc.eval("wheel")[2], sc.render()))
    box = np.array([dl.bounds for _, dl in frames])
    x0, y0, x1, y1 = box[:, 0].min(), box[:, 1].min(), box[:, 2].max(), box[:, 3].max()
    s = min(170 / (x1 - x0), 150 / (y1 - y0))
    view = (s, 0, 0, s, 95 - s * (x0 + x1) / 2, 105 - s * (y0 + y1) / 2)
    strip = Image.new("RGB", (190 * len(frames), 240), "white")
    for i, ((theta, dl), (label, _)) in enumerate(zip(frames, steps)):
        data = dl.to_png(width=190, height=240, fit=False, view=view, background=(1, 1, 1, 1))
        tile = caption(Image.open(io.BytesIO(data)).convert("RGB"),
                       [((6, 8), label), ((6, 222), f"theta = {theta:.2f}")])
        strip.paste(tile, (190 * i, 0))
    return strip


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    for name, draw in (("state-space", state_space), ("reparameterisation", reparameterisation),
                       ("tugging", tugging), ("hysteresis", wheel)):
        draw().save(OUT / f"{name}.png")
        print(f"concepts: {name}.png")


if __name__ == "__main__":
    main()
