"""scm.Mesh: display lists as triangles for GPU hosts, as numpy arrays.

Drawn the way a host with no cairo would (PIL's polygon fill, one
triangle at a time, layers composited offscreen), the samples give the
pixels the cairo backend gives, up to anti-aliasing; areas come out as
the fill rules say; errors name what is wrong."""
import math
import os

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import scm

EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "..", "..", "examples")
needs_glu = pytest.mark.skipif(not scm.HAS_GLU, reason="libscm built without GLU")


def triangle_areas(mesh):
    p = mesh.xy.astype(np.float64)[mesh.triangles]
    u, v = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    return 0.5 * np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])


def draw(mesh, width, height):
    """A host's draw, by pixel centres as a GPU samples them: batches in
    order, source over, offscreen layers composited with their opacity.
    Returns premultiplied float RGBA (height, width, 4)."""
    stack = [np.zeros((height, width, 4))]
    xy, rgba, tris = mesh.xy.astype(np.float64), mesh.rgba / 255.0, mesh.triangles
    for b in mesh.batches:
        if b.kind == "triangles":
            dst = stack[-1]
            for t in tris[b.first_index // 3:(b.first_index + b.n_indices) // 3]:
                p = xy[t]
                x0, y0 = np.floor(p.min(axis=0)).astype(int)
                x1, y1 = np.ceil(p.max(axis=0)).astype(int)
                x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, width), min(y1, height)
                if x0 >= x1 or y0 >= y1:
                    continue
                X, Y = np.meshgrid(np.arange(x0, x1) + 0.5, np.arange(y0, y1) + 0.5)
                e = [(p[(k + 1) % 3, 0] - p[k, 0]) * (Y - p[k, 1]) -
                     (p[(k + 1) % 3, 1] - p[k, 1]) * (X - p[k, 0]) for k in range(3)]
                inside = ((e[0] >= 0) & (e[1] >= 0) & (e[2] >= 0)) | \
                         ((e[0] <= 0) & (e[1] <= 0) & (e[2] <= 0))
                c = rgba[t[0]]
                src = np.array([c[0] * c[3], c[1] * c[3], c[2] * c[3], c[3]])
                region = dst[y0:y1, x0:x1]
                region[inside] = src + region[inside] * (1 - c[3])
        elif b.kind == "layer_begin" and b.offscreen:
            stack.append(np.zeros((height, width, 4)))
        elif b.kind == "layer_end" and b.offscreen:
            top = stack.pop() * b.opacity
            stack[-1] = top + stack[-1] * (1 - top[..., 3:4])
    return stack[0]


@needs_glu
@pytest.mark.skipif(not scm.HAS_CAIRO, reason="the reference is the cairo backend")
@pytest.mark.parametrize("name", ["cartoon", "trapeze", "beach", "fern"])
def test_samples_drawn_from_meshes_look_like_cairo(name):
    f = scm.File(os.path.join(EXAMPLES, name + ".json"))
    dl = f.scene.render()
    mesh = dl.to_mesh(tolerance=0.25, transform=dl.fit(512, 512))
    assert mesh.report["limited"] == 0
    want_rgba = dl.to_rgba(512, 512) / 255.0
    want = want_rgba[..., :3] * want_rgba[..., 3:] + (1 - want_rgba[..., 3:])  # on white
    got_p = draw(mesh, 512, 512)
    got = got_p[..., :3] + (1 - got_p[..., 3:])
    # anti-aliasing aside: a 3 x 3 box blur on both, then pixels far apart
    blur = lambda im: sum(np.roll(np.roll(im, dy, 0), dx, 1)
                          for dy in (-1, 0, 1) for dx in (-1, 0, 1)) / 9
    apart = (np.abs(blur(got) - blur(want)).max(axis=2) > 0.2).sum()
    inked = (want_rgba[..., 3] > 0).sum()
    assert inked > 1000
    assert apart <= 0.01 * inked, (apart, inked)  # seen: at most 6 of 54942


@needs_glu
def test_arrays_are_what_a_host_uploads():
    f = scm.File(os.path.join(EXAMPLES, "cartoon.json"))
    dl = f.scene.render()
    mesh = scm.Mesh(dl, 0.25, dl.fit(512, 512))
    xy, rgba, tris = mesh.xy, mesh.rgba, mesh.triangles
    assert xy.dtype == np.float32 and xy.shape[1] == 2 and xy.flags.c_contiguous
    assert rgba.dtype == np.uint8 and rgba.shape == (len(xy), 4)
    assert tris.dtype == np.uint32 and tris.shape[1] == 3 and len(mesh) == len(tris)
    assert tris.max() < len(xy)
    assert (xy >= 0).all() and (xy <= 512).all()
    batches = mesh.batches
    r = mesh.report
    assert r["vertices"] == len(xy) and r["triangles"] == len(tris)
    assert r["batches"] == len(batches) and r["curves"] > 0
    # the batches tile the index array in order, each within its vertices
    at = 0
    for b in batches:
        if b.kind == "triangles":
            assert b.first_index == at
            at += b.n_indices
            t = tris[b.first_index // 3:(b.first_index + b.n_indices) // 3]
            assert t.min() >= b.first_vertex and t.max() < b.first_vertex + b.n_vertices
            assert b.item < len(dl)
    assert at == 3 * len(tris)
    # finer tolerance, more triangles; the old arrays are copies
    before = len(mesh)
    mesh.build(dl, 0.02, dl.fit(512, 512))
    assert len(mesh) > before and len(tris) == before


def polygon(radii):
    n = len(radii)
    return [(r * math.cos(2 * math.pi * k / n), r * math.sin(2 * math.pi * k / n))
            for k, r in enumerate(radii)]


@needs_glu
@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(1.0, 100.0), min_size=3, max_size=40))
def test_fill_area_is_the_polygon_area(radii):
    pts = polygon(radii)
    g = scm.Graphic(0)
    g.add_path([("M",) + pts[0]] + [("L",) + p for p in pts[1:]] + [("Z",)],
               fill=(0, 0, 0, 1))
    mesh = g.render().to_mesh()
    x, y = np.array(pts).T
    shoelace = 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
    assert triangle_areas(mesh).sum() == pytest.approx(shoelace, rel=1e-5, abs=1e-6)


@needs_glu
@pytest.mark.parametrize("rule,area", [("nonzero", 100 * 100), ("evenodd", 100 * 100 - 40 * 40)])
def test_fill_rules_keep_or_cut_holes(rule, area):
    g = scm.Graphic(0)
    square = lambda x0, y0, x1, y1: [("M", x0, y0), ("L", x1, y0), ("L", x1, y1), ("L", x0, y1), ("Z",)]
    g.add_path(square(0, 0, 100, 100) + square(30, 30, 70, 70), fill=(1, 0, 0, 1), fill_rule=rule)
    assert triangle_areas(g.render().to_mesh()).sum() == pytest.approx(area)


def test_a_stroke_covers_its_length_times_its_width():
    g = scm.Graphic(0)
    g.add_path([("M", 0, 0), ("L", 100, 0)], stroke=(0, 0, 0, 1), stroke_width=4)
    mesh = g.render().to_mesh()
    assert triangle_areas(mesh).sum() == pytest.approx(400)
    assert mesh.batches[0].stroke and mesh.batches[0].rgba == (0, 0, 0, 1)


def test_flatten_gives_polylines_within_the_tolerance():
    g = scm.Graphic(0)
    g.add_path([("M", 0, 0), ("C", 10, 20, 30, -20, 40, 0), ("Z",), ("M", 50, 50), ("L", 60, 50)],
               stroke=(0, 0, 0, 1))
    (curve, closed), (line, open_) = g.render().flatten(0, tolerance=0.01, transform=[2, 0, 0, 2, 5, 0])
    assert closed and not open_
    assert line.tolist() == [[105, 100], [125, 100]]
    t = np.linspace(0, 1, 500)[:, None]
    exact = 2 * (3 * (1 - t) ** 2 * t * np.array([10, 20]) + 3 * (1 - t) * t ** 2 *
                 np.array([30, -20]) + t ** 3 * np.array([40, 0])) + np.array([5, 0])
    a, b = curve[:-1], curve[1:]
    d = b - a
    u = np.clip(((exact[:, None] - a) * d).sum(-1) / (d * d).sum(-1), 0, 1)
    dist = np.linalg.norm(exact[:, None] - (a + u[..., None] * d), axis=-1).min(axis=1)
    assert dist.max() <= 0.01
    with pytest.raises(scm.InvalidArgument, match="group"):
        g2 = scm.Graphic(0)
        grp = g2.add_group(0.5)[0]
        g2.add_path([("M", 0, 0), ("L", 1, 1)], stroke=(0, 0, 0, 1), group=grp)
        g2.render().flatten(0)


def test_errors_name_what_is_wrong():
    g = scm.Graphic(0)
    g.add_path([("M", 0, 0), ("L", 100, 0)], stroke=(0, 0, 0, 1))
    dl = g.render()
    with pytest.raises(scm.InvalidArgument, match="tolerance"):
        dl.to_mesh(tolerance=0)
    with pytest.raises(scm.InvalidArgument, match="not invertible"):
        dl.to_mesh(transform=[0, 0, 0, 0, 1, 1])
    with pytest.raises(ValueError, match="transform"):
        dl.to_mesh(transform=[1, 0, 0])
    with pytest.raises(TypeError, match="display_list"):
        scm.Mesh("not a list")
    with pytest.raises(scm.InvalidArgument, match="margin"):
        dl.fit(10, 10, margin=6)
    empty = scm.Mesh()
    assert len(empty) == 0 and empty.xy.shape == (0, 2) and empty.batches == []
