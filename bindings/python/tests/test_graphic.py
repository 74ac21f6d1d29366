"""Graphics, display lists and rendering through the bindings."""
import math

import numpy as np
import pytest

import scm

pytestmark = pytest.mark.skipif(not scm.HAS_CAIRO, reason="built without cairo")

RED = (1, 0, 0, 1)


def arm():
    """A two-joint arm: upper arm rotates by `shoulder` about (100, 100),
    forearm by `elbow` about the upper arm's end, the hand a tug point."""
    g = scm.Graphic(["shoulder", "elbow"])
    upper = g.add_frame("rotate", ["shoulder", 100, 100])
    fore = g.add_frame("rotate", ["elbow", 160, 100], parent=upper)
    g.add_path([("M", 100, 100), ("L", 160, 100)], frame=upper, stroke=(0, 0, 0, 1),
               stroke_width=6, cap="round")
    g.add_path([("M", 160, 100), ("L", 210, 100)], frame=fore, stroke=(0, 0, 1, 1),
               stroke_width=4)
    g.add_tug_point("hand", 1, 1)
    g.add_tug_frame("elbow", fore)
    return g


def test_square_renders_where_the_configuration_puts_it():
    g = scm.Graphic(["x", "y"])
    moved = g.add_frame("translate", ["x", "y"])
    g.add_path([("M", 0, 0), ("L", 10, 0), ("L", 10, 10), ("L", 0, 10), ("Z",)], frame=moved,
               fill=RED)
    dl = g.render([20, 30])
    assert len(dl) == 1
    item = dl[0]
    assert item.kind == "path" and item.fill == RED and item.stroke is None
    assert np.array_equal(item.points, [[20, 30], [30, 30], [30, 40], [20, 40]])
    assert item.commands[0] == ("M", 20.0, 30.0) and item.commands[-1] == ("Z",)
    assert np.array_equal(dl.bounds, [20, 30, 30, 40])
    # One unit a pixel: the square covers pixels 20..29 x 30..39.
    rgba = dl.to_rgba(64, 64, fit=False)
    assert rgba.shape == (64, 64, 4) and rgba.dtype == np.uint8
    assert tuple(rgba[35, 25]) == (255, 0, 0, 255)
    assert rgba[10, 10, 3] == 0 and rgba[45, 25, 3] == 0
    assert (rgba[..., 3] == 255).sum() == 100
    out = np.zeros((64, 64, 4), dtype=np.uint8)
    assert dl.to_rgba(64, 64, fit=False, out=out) is out


def test_formats_and_jupyter():
    g = arm()
    dl = g.render([0.3, -0.5])
    png = dl.to_png(100, 80)
    assert png.startswith(b"\x89PNG\r\n\x1a\n")
    import struct
    assert struct.unpack(">II", png[16:24]) == (100, 80)
    svg = dl.to_svg()
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg
    assert dl.to_pdf().startswith(b"%PDF")
    assert g._repr_png_().startswith(b"\x89PNG")
    assert "<svg" in g._repr_svg_() and dl._repr_png_() == dl.to_png()


def test_save_by_extension(tmp_path):
    dl = arm().render()
    for ext, magic in (("png", b"\x89PNG"), ("svg", b"<?xml"), ("pdf", b"%PDF")):
        dl.save(tmp_path / f"arm.{ext}", width=50, height=50)
        assert (tmp_path / f"arm.{ext}").read_bytes().startswith(magic)
    with pytest.raises(ValueError, match="extension"):
        dl.save(tmp_path / "arm.bmp")


def test_tug_point_jacobian_matches_finite_differences():
    g = arm()
    rng = np.random.default_rng(7)
    for _ in range(20):
        q = rng.uniform(-3, 3, 2)
        for point in g.tug_points:
            pos, jac = g.tug_point_position(point, q, jacobian=True)
            h = 1e-6
            fd = np.column_stack([(g.tug_point_position(point, q + h * e) -
                                   g.tug_point_position(point, q - h * e)) / (2 * h)
                                  for e in np.eye(2)])
            assert np.allclose(jac, fd, atol=1e-6), point
    # The hand of the straight arm: 110 to the right of the shoulder.
    assert np.allclose(g.tug_point_position("hand", [0, 0]), [210, 100])
    assert np.allclose(g.tug_point_position("hand", [math.pi / 2, 0]), [100, 210])


def test_groups_nesting_and_order():
    child = arm()
    g = scm.Graphic(["a"])
    group, item = g.add_group(opacity=0.5)
    g.add_path([("M", 0, 0), ("L", 5, 5)], stroke=RED, group=group)
    nested = g.add_instance(child, ["a", 0], frame=g.add_frame("translate", [10, 0]))
    g.add_tug_nested("hand", nested, child.tug_point_index("hand"))
    assert g.item_count == 2 and g.tug_points == ("hand",)
    kinds = [it.kind for it in g.render([0])]
    assert kinds == ["group_begin", "path", "group_end", "path", "path"]
    reordered = [it.kind for it in g.render([0], order=[1, 0])]
    assert reordered == ["path", "path", "group_begin", "path", "group_end"]
    assert np.allclose(g.tug_point_position("hand", [0]), [220, 100])
    del child  # the nested instance keeps its own reference
    assert len(g.render([0.2])) == 5


def test_image_space_tugging_drags_the_hand():
    g = arm()
    shoulder = scm.Complex(["s1", "s2", "s3"], [["s1", "s2"], ["s2", "s3"]])
    elbow = scm.Complex(["e1", "e2"], [["e1", "e2"]])
    space = scm.Space([shoulder, elbow])
    model = scm.Model(space, ["shoulder", "elbow"])
    model.vertices = [[-1, 0], [-1, 1.5], [0, 0], [0, 1.5], [1, 0], [1, 1.5]]
    inst, tugger = scm.Instance(model), scm.Tugger(space, 2)
    goal = g.tug_point_position("hand", [0.4, 0.7])
    for _ in range(3):
        report = inst.tug_points(tugger, g, ["hand"], goal)
    assert np.allclose(g.tug_point_position("hand", inst.eval()), goal, atol=1e-6)
    assert report.residual_after < 1e-6
    dl = inst.render(g)
    assert len(dl) == 2


def test_graphic_errors():
    g = scm.Graphic(["x"])
    with pytest.raises(ValueError, match="kind"):
        g.add_frame("shear", [1, 2])
    with pytest.raises(scm.SizeMismatch):
        g.add_frame("rotate", [1, 2])
    with pytest.raises(KeyError, match="'y'"):
        g.add_frame("translate", ["y", 0])
    with pytest.raises(scm.Error):
        g.add_frame("translate", [scm.param(5), 0])
    with pytest.raises(scm.OutOfRange):
        g.add_frame("translate", [0, 0], parent=9)
    with pytest.raises(ValueError, match="command L"):
        g.add_path([("M", 0, 0), ("L", 1)])
    with pytest.raises(scm.Error, match="move"):
        g.add_path([("L", 0, 0)])
    with pytest.raises(ValueError, match="RGBA"):
        g.add_path([("M", 0, 0)], fill=(1, 0, 0))
    with pytest.raises(scm.NotFinite):
        g.render([math.inf])
    with pytest.raises(ValueError, match="expected 1 numbers"):
        g.render([1, 2])
    with pytest.raises(scm.UnknownName, match="nowhere"):
        g.tug_point_index("nowhere")
    with pytest.raises(ValueError, match="uint8"):
        g.render([0]).to_rgba(8, 8, out=np.zeros((8, 8, 4)))
    with pytest.raises(scm.OutOfRange):
        g.render([0])[3]
    assert g.frame_count == 1 and g.item_count == 0  # refusals added nothing


def test_draw_on_a_host_cairo_context():
    cairo = pytest.importorskip("cairocffi")
    g = scm.Graphic()
    g.add_path([("M", 2, 2), ("L", 8, 2), ("L", 8, 8), ("Z",)], fill=RED)
    surface = cairo.ImageSurface(cairo.FORMAT_ARGB32, 10, 10)
    ctx = cairo.Context(surface)
    ctx.set_source_rgb(0, 0, 1)
    ctx.paint()  # the host's own drawing stays under the picture
    g.render().draw(ctx)
    surface.flush()
    pixels = np.frombuffer(surface.get_data(), dtype=np.uint8).reshape(10, 10, 4)
    assert tuple(pixels[3, 6]) == (0, 0, 255, 255)  # BGRA: red inside the triangle
    assert tuple(pixels[7, 1]) == (255, 0, 0, 255)  # blue outside
    with pytest.raises(TypeError, match="cairocffi"):
        g.render().draw(object())


def test_paint_model_fill_rule_dashes_gradients():
    g = scm.Graphic(["c"])
    ring = [("M", 5, 5), ("L", 55, 5), ("L", 55, 55), ("L", 5, 55), ("Z",),
            ("M", 20, 20), ("L", 40, 20), ("L", 40, 40), ("L", 20, 40), ("Z",)]
    g.add_path(ring, fill={"linear": (0, 0, 60, 0), "stops": [(0, 1, 0, 0, 1), (1, 0, "c", 1, 1)]},
               fill_rule="evenodd", stroke=(0, 0, 0, 1), dashes=(4, 2), dash_offset=1,
               miter_limit=4)
    item = g.render([0.5])[0]
    assert item.fill_rule == "evenodd" and item.dashes == (4.0, 2.0) and item.dash_offset == 1
    assert item.miter_limit == 4
    assert item.fill_gradient == {"kind": "linear", "extend": "pad", "points": (0, 0, 60, 0),
                                  "stops": [(0, 1, 0, 0, 1), (1, 0, 0.5, 1, 1)]}
    assert item.stroke_gradient is None
    if scm.HAS_CAIRO:
        rgba = g.render([0.5]).to_rgba(60, 60, fit=False, view=(1, 0, 0, 1, 0, 0),
                                       background=(1, 1, 1, 1))
        assert tuple(rgba[30, 30]) == (255, 255, 255, 255)  # the hole
        assert rgba[10, 8][0] > 150 and rgba[10, 8][2] < 100  # red near the left
    with pytest.raises(ValueError, match="a gradient is"):
        g.add_path(ring, fill={"stops": [(0, 1, 0, 0, 1)]})
    with pytest.raises(scm.InvalidArgument, match="the dashes are all 0"):
        g.add_path(ring, stroke=(0, 0, 0, 1), dashes=(0, 0))
    with pytest.raises(ValueError, match="fill_rule"):
        g.add_path(ring, fill=(0, 0, 0, 1), fill_rule="odd")
