"""Models riding on other models (paper section 3) through the bindings:
building a rig by hand, tugging through it, Jacobians against finite
differences, draw orders, display-item identity, behaviour anchors, and
the cartoon character of examples/cartoon.json."""
import math

import numpy as np
import pytest

import scm
from conftest import EXAMPLES

pytestmark = pytest.mark.skipif(not scm.HAS_JSON, reason="built without scene files")


def rig():
    """An upper arm (shoulder 0 .. pi/2) and a forearm (elbow 0 .. 1) riding
    on its elbow frame, built through the API."""
    sh = scm.Complex(["a", "b"], [["a", "b"]])
    el = scm.Complex(["c", "d"], [["c", "d"]])
    upper = scm.Model(scm.Space([sh], names=["sh"]), ["angle"])
    upper.vertices = [[0], [math.pi / 2]]
    lower = scm.Model(scm.Space([el], names=["el"]), ["angle"])
    lower.vertices = [[0], [1]]
    gu = scm.Graphic(["angle"])
    arm = gu.add_frame("rotate", ["angle", 0, 0], name="arm")
    elbow = gu.add_frame("translate", [100, 0], parent="arm", name="elbow")
    gu.add_path([("M", 0, 0), ("L", 100, 0)], frame=arm, stroke=(0, 0, 0, 1))
    gu.add_tug_frame("elbow", elbow)
    gl = scm.Graphic(["angle"])
    fore = gl.add_frame("rotate", ["angle", 0, 0], name="fore")
    tip = gl.add_frame("translate", [50, 0], parent=fore, name="tip")
    gl.add_path([("M", 0, 0), ("L", 50, 0)], frame=fore, stroke=(0, 0, 0, 1))
    gl.add_tug_frame("tip", tip)
    s = scm.Scene()
    s.add_factor("sh", sh)
    s.add_factor("el", el)
    s.add_model("upper", upper, ["sh"], graphic=gu)
    s.add_model("lower", lower, ["el"], graphic=gl)
    s.set_placement("upper", 10, 20)
    s.attach("lower", "upper", frame="elbow")
    s.add_tug_point("tip", "lower", "tip")
    return s


def tip_at(a, e):
    return np.array([10 + 100 * math.cos(a) + 50 * math.cos(a + e),
                     20 + 100 * math.sin(a) + 50 * math.sin(a + e)])


def test_attached_positions_and_tug():
    s = rig()
    assert s.attachment("lower") == {"parent": "upper", "frame": "elbow", "point": None,
                                     "parent_follows": True}
    assert s.attachment("upper") is None
    np.testing.assert_allclose(s.tug_point_position("tip"), tip_at(0, 0), atol=1e-12)
    report = s.tug("tip", tip_at(0.6, 0.4))
    assert report.stop == "converged"
    assert s.factor("sh")[1][1] == pytest.approx(0.6 / (math.pi / 2), abs=1e-8)
    assert s.factor("el")[1][1] == pytest.approx(0.4, abs=1e-8)
    t = s.model_transform("lower")
    np.testing.assert_allclose(t[4:], [10 + 100 * math.cos(0.6), 20 + 100 * math.sin(0.6)],
                               atol=1e-8)


def test_parent_held():
    s = rig()
    s.attach("lower", "upper", frame="elbow", parent_follows=False)
    before = s.factor("sh")[1].copy()
    report = s.tug("tip", tip_at(0.6, 0.4))
    assert report.stop != "converged"
    np.testing.assert_array_equal(s.factor("sh")[1], before)


def test_jacobian_matches_finite_differences():
    s = rig()
    s.set_factor_weights("sh", [0.3, 0.7])
    s.set_factor_weights("el", [0.6, 0.4])
    jac = s.tug_point_jacobian("tip")
    assert jac.shape == (2, 4)
    h = 1e-6
    for f, cols in (("sh", (0, 1)), ("el", (2, 3))):
        w = s.factor(f)[1].copy()
        s.set_factor_weights(f, w + [-h, h])
        plus = s.tug_point_position("tip")
        s.set_factor_weights(f, w - [-h, h])
        minus = s.tug_point_position("tip")
        s.set_factor_weights(f, w)
        np.testing.assert_allclose((plus - minus) / (2 * h), jac[:, cols[1]] - jac[:, cols[0]],
                                   rtol=1e-6, atol=1e-6)


def test_cycles_are_refused_with_names():
    s = rig()
    with pytest.raises(scm.InvalidArgument, match="makes a cycle: lower -> upper"):
        s.attach("upper", "lower")
    with pytest.raises(scm.OutOfRange, match="3 frames, not 10"):
        s.attach("lower", "upper", frame=9)
    with pytest.raises(scm.UnknownName, match="no frame named 'wrist'"):
        s.attach("lower", "upper", frame="wrist")
    with pytest.raises(ValueError, match="not both"):
        s.attach("lower", "upper", frame="elbow", point="elbow")
    assert s.attachment("lower")["frame"] == "elbow"  # unchanged
    s.detach("lower")
    assert s.attachment("lower") is None
    np.testing.assert_allclose(s.tug_point_position("tip"), [50, 0], atol=1e-12)


def test_draw_order_and_identity():
    s = rig()
    assert s.draw_order == ["upper", "lower"]
    dl = s.render()
    assert [it.model for it in dl] == [0, 1]
    s.draw_order = ["lower", "upper"]
    assert [it.model for it in s.render()] == [1, 0]
    s.add_zone_draw_order({"sh": 0}, ["upper", "lower"])  # its only simplex: always
    assert s.draw_order == ["upper", "lower"]
    with pytest.raises(scm.InvalidArgument, match="appears twice"):
        s.draw_order = ["upper", "upper"]
    s.draw_order = []
    assert s.draw_order == ["upper", "lower"]
    g = scm.Graphic([])  # outside a scene an item has no model
    g.add_path([("M", 0, 0), ("L", 1, 1)], stroke=(0, 0, 0, 1))
    assert g.render()[0].model is None and g.render()[0].nesting == ()


def test_anchor_on_a_point():
    """A spring hung from another model's point follows it; the same run
    with the host moving a fixed anchor gives the same masses."""
    masses = []
    for follow in (True, False):
        sh = scm.Complex(["a", "b"], [["a", "b"]])
        reach = scm.Complex(["u", "v", "w"], [["u", "v", "w"]])
        bar = scm.Model(scm.Space([sh], names=["slide"]), ["x"])
        bar.vertices = [[0], [80]]
        gb = scm.Graphic(["x"])
        gb.add_tug_frame("bar", gb.add_frame("translate", ["x", 0]))
        guy = scm.Model(scm.Space([reach], names=["reach"]), ["x", "y"])
        guy.vertices = [[-60, 0], [60, 0], [0, 90]]
        gg = scm.Graphic(["x", "y"])
        gg.add_tug_frame("feet", gg.add_frame("translate", ["x", "y"]))
        s = scm.Scene()
        s.add_factor("slide", sh)
        s.add_factor("reach", reach)
        s.add_model("bar", bar, ["slide"], graphic=gb)
        s.add_model("guy", guy, ["reach"], graphic=gg)
        s.set_placement("bar", 100, 50)
        s.set_placement("guy", 140, 60)
        s.add_tug_point("bar", "bar", "bar")
        s.add_tug_point("feet", "guy", "feet")
        b = s.add_mass_spring("feet", anchor="bar" if follow else (100, 50))
        trace = []
        for k in range(40):
            w = 0.5 + 0.5 * math.sin(k / 8)
            s.set_factor_weights("slide", [w, 1 - w])
            if not follow:
                s.set_anchor(b, *s.tug_point_position("bar"))
            s.step(1 / 60)
            trace.append(s.mass(b)[0].copy())
        masses.append(np.array(trace))
    np.testing.assert_array_equal(masses[0], masses[1])


def test_cartoon_hand_drags_only_its_arm():
    s = scm.File(EXAMPLES / "cartoon.json").scene
    before = {f: s.factor(f)[1].copy() for f in s.factors}
    start = s.tug_point_position("r_hand")
    for k in range(1, 11):
        s.tug("r_hand", start + np.array([30, -40]) * k / 10)
    moved = {f for f in s.factors if not np.array_equal(s.factor(f)[1], before[f])}
    assert moved and moved <= {"r_shoulder", "r_elbow"}
    # The display list names every item's model, and the arm's items moved.
    dl = s.render()
    assert {it.model for it in dl} == set(range(len(s.models)))


def test_cartoon_eyes_move_together():
    s = scm.File(EXAMPLES / "cartoon.json").scene
    right = s.tug_point_position("r_pupil")
    head = s.model_transform("head")
    s.tug("l_pupil", s.tug_point_position("l_pupil") + [0, -3])
    assert s.tug_point_position("r_pupil")[1] == pytest.approx(right[1] - 3, abs=1e-6)
    np.testing.assert_array_equal(s.model_transform("head"), head)


def test_pause_clip_and_enable_behavior():
    f = scm.File(EXAMPLES / "walker.json")
    s = f.scene
    s.step(0.1)
    before = s.spec
    s.pause_clip(0)
    s.step(0.5)
    assert s.spec == before
    s.pause_clip(0, False)
    s.step(0.1)
    assert s.spec != before
    with pytest.raises(scm.OutOfRange):
        s.enable_behavior(5)
