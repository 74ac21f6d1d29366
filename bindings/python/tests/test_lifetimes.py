"""Object lifetimes and allocation failure: Python objects keep alive what
they depend on, so any deletion order is safe; a failed allocation raises
scm.NoMemory, leaves the objects as they were, and leaks nothing."""
import gc
import random

import numpy as np
import pytest

import scm
from scm._scm_cffi import lib
from conftest import EXAMPLES, make_s1xs2


def build_everything():
    space, model = make_s1xs2()
    objs = {"complex": space.factors[0], "space": space, "model": model,
            "state": scm.State(space), "instance": scm.Instance(model),
            "tugger": scm.Tugger(space, 2)}
    g = scm.Graphic(["x", "y"])
    g.add_path([("M", "x", "y"), ("L", 0, 0)], stroke=(0, 0, 0, 1))
    g.add_tug_point("tip", 0, 0)
    objs["graphic"] = g
    objs["list"] = g.render([1, 2])
    scene = scm.Scene()
    scene.add_factor("S1", space.factors[0])
    scene.add_factor("S2", space.factors[1])
    scene.add_model("point", model, ["S1", "S2"], graphic=g)
    objs["scene"] = scene
    clip = scm.Clip()
    clip.add_track("S1", space.factors[0])
    objs["clip"] = clip
    if scm.HAS_JSON:
        f = scm.File(EXAMPLES / "walker.json")
        objs["file_scene"], objs["file_clip"] = f.scene, f.clip("stroll")
    return objs


def use(name, obj):
    """Something each kind of object can do on its own."""
    if name == "complex":
        assert obj.symbols
    elif name == "space":
        assert obj.vertex_count == 12
    elif name == "model":
        s = scm.State(obj.space)
        obj.eval(s)
    elif name == "state":
        obj.check()
    elif name == "instance":
        obj.eval()
    elif name == "tugger":
        s = scm.State(obj.space)
        obj.tug(s, scm.Model(obj.space, ["a"]), ["a"], [0.0])
    elif name == "graphic":
        obj.tug_point_position("tip", [1, 1])
    elif name == "list":
        assert len(obj) == 1 and obj[0].points.shape == (2, 2)
    elif name in ("scene", "file_scene"):
        obj.step(0.01)
        obj.render()
    elif name in ("clip", "file_clip"):
        obj.tracks


@pytest.mark.parametrize("seed", range(12))
def test_any_deletion_order(seed):
    base = scm.live_allocations()
    objs = build_everything()
    order = list(objs)
    random.Random(seed).shuffle(order)
    while order:
        del objs[order.pop()]
        gc.collect()
        for name in objs:
            use(name, objs[name])
    gc.collect()
    assert scm.live_allocations() == base


def test_allocation_failures_raise_and_leak_nothing():
    """Fail the 1st, 2nd, ... allocation of a sequence of calls until it
    runs through: every failure is NoMemory, and nothing is left behind."""
    def work():
        space, model = make_s1xs2()
        state = scm.State(space)
        state.set_vertex(["o", "u"])
        inst = scm.Instance(model)
        scm.Tugger(space, 2)
        g = scm.Graphic(["x", "y"])
        g.add_frame("translate", ["x", "y"])
        g.add_path([("M", 0, 0), ("L", 1, 1)], stroke=(0, 0, 0, 1))
        inst.render(g)
        scene = scm.Scene()
        scene.add_factor("S1", space.factors[0])
        return model.eval(state)

    gc.collect()
    base = scm.live_allocations()
    failures = 0
    for n in range(1, 400):
        lib.scm_py_fail_allocation(n)
        try:
            result = work()
        except scm.NoMemory as e:
            failures += 1
            assert e.status == "SCM_ERR_NO_MEMORY" and str(e)
        else:
            lib.scm_py_fail_allocation(0)
            assert np.array_equal(result, [0, 0])
            break
        finally:
            lib.scm_py_fail_allocation(0)
        gc.collect()
        assert scm.live_allocations() == base, f"leak after failing allocation {n}"
    else:
        pytest.fail("the work never ran through")
    assert failures > 10  # every allocation of the work was failed once


def test_failed_allocation_leaves_the_state_unchanged():
    space, model = make_s1xs2()
    state = scm.State(space)
    state.set_vertex(["q", "v"])
    lib.scm_py_fail_allocation(1)
    try:
        with pytest.raises(scm.NoMemory):
            state.copy()
    finally:
        lib.scm_py_fail_allocation(0)
    assert np.array_equal(model.eval(state), [2, 1])
