"""Complexes, spaces, states and models through the bindings: the paper's
examples, numpy without copies, errors that carry the library's message."""
import numpy as np
import pytest

import scm
from conftest import S1XS2_VERTICES


def test_paper_complexes(s1xs2):
    space, model = s1xs2
    s1, s2 = space.factors
    assert s1.symbols == ("o", "p", "q", "r")
    assert s1.simplices == (("o", "p", "q"), ("q", "r"))
    assert s1.simplices_containing(["q"]) == [0, 1]
    assert s1.simplices_containing(["o", "p"]) == [0]
    assert s1.locate([0, 0, 0.5, 0.5]) == 1
    assert (space.vertex_count, space.zone_count, space.symbol_count) == (12, 4, 7)
    assert space.factor_names == ("S1", "S2")
    assert space.factor_index("S2") == 1
    assert repr(space) == "Space(['S1', 'S2'], 12 vertices, 4 zones)"


def test_paper_state_evaluates_multilinearly(s1xs2):
    space, model = s1xs2
    state = scm.State(space)
    state.weights = [0.25, 0.5, 0.25, 0, 3 / 7, 4 / 7, 0]
    state.check()
    assert state.factor_simplex("S1") == 0 and state.factor_simplex("S2") == 0
    # Brute force: the sum over the zone's corners of weight products.
    w = state.weights
    expect = sum(w[a] * w[4 + b] * S1XS2_VERTICES[3 * a + b] for a in range(4) for b in range(3))
    assert np.allclose(model.eval(state), expect, atol=1e-14)
    assert np.allclose(model.eval(state), [1.0, 4 / 7])


def test_vertices_by_name_and_index(s1xs2):
    space, model = s1xs2
    assert space.vertex_index(["r", "w"]) == 11
    state = scm.State(space)
    state.set_vertex(["r", "w"])
    assert np.array_equal(model.eval(state), [4.5, 3])
    model.set_vertex(["r", "w"], [5, 5])
    assert np.array_equal(model.eval(state), [5, 5])
    assert np.array_equal(model.vertices[11], [5, 5])


def test_every_zone_reached_by_driving(s1xs2):
    space, model = s1xs2
    state = scm.State(space)
    zones = set()
    for a, b in [("o", "u"), ("q", "w"), ("r", "u"), ("r", "w")]:
        state.set_vertex([a, b])
        zones.add(state.zone)
    state.set_factor("S1", 1, [0.5, 0.5])
    state.set_factor_weights("S2", [0, 0.5, 0.5])
    zones.add(state.zone)
    assert zones == {0, 1, 2, 3}
    corners = [space.zone_corners(z) for z in range(4)]
    assert sorted(map(len, corners)) == [4, 4, 6, 6]  # triangle x edge twice, edge x edge twice


def test_out_arrays_are_filled_in_place(s1xs2):
    space, model = s1xs2
    state = scm.State(space)
    state.set_vertex(["q", "v"])
    out = np.zeros(2)
    assert model.eval(state, out=out) is out
    assert np.array_equal(out, [2, 1])
    jac = np.zeros((2, model.jacobian(state).shape[1]))
    assert model.jacobian(state, out=jac) is jac
    sub = model.eval_subset(state, ["y"])
    assert np.array_equal(sub, [1])


def test_numpy_input_is_converted_and_checked(s1xs2):
    # Arrays going in may be of any real dtype, strided, or any array-like:
    # they are copied into float64 (the caller's array is never written).
    space, model = s1xs2
    state = scm.State(space)
    for given in (np.array([1, 0, 0, 0, 1, 0, 0], dtype=np.int64),
                  np.array([1, 0, 0, 0, 1, 0, 0], dtype=np.float32),
                  np.array([1.0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0])[::2],
                  (1, 0, 0, 0, 1, 0, 0), [1, 0, 0, 0, 1, 0, 0]):
        state.weights = given
        assert np.array_equal(state.weights, [1, 0, 0, 0, 1, 0, 0])
        assert np.array_equal(model.eval(state), model.eval(state))
    tugger = scm.Tugger(space, 2)
    goal = np.array([2, 1], dtype=np.int32)
    tugger.tug(state, model, ["x", "y"], goal)
    assert np.allclose(model.eval(state), [2, 1]) and goal.dtype == np.int32
    with pytest.raises(TypeError, match="expected numbers"):
        state.weights = np.array(["1", "0", "0", "0", "1", "0", "0"])
    with pytest.raises(TypeError, match="expected numbers"):
        state.weights = np.ones(7, dtype=complex)
    with pytest.raises(ValueError, match="expected 7 numbers, got 6"):
        state.weights = np.zeros(6)
    with pytest.raises(TypeError, match="float64"):
        model.eval(state, out=np.zeros(2, dtype=np.float32))
    with pytest.raises(ValueError, match="contiguous"):
        model.eval(state, out=np.zeros(4)[::2])
    ro = np.zeros(2)
    ro.setflags(write=False)
    with pytest.raises(ValueError, match="writeable"):
        model.eval(state, out=ro)


def test_errors_carry_status_and_message(s1xs2):
    space, model = s1xs2
    state = scm.State(space)
    before = state.weights
    with pytest.raises(scm.NotFinite) as e:
        state.weights = [np.nan, 1, 0, 0, 1, 0, 0]
    assert e.value.status == "SCM_ERR_NOT_FINITE" and "weight" in str(e.value)
    with pytest.raises(scm.NotInComplex) as e:
        state.weights = [0.5, 0, 0, 0.5, 1, 0, 0]
    assert isinstance(e.value, scm.Error) and isinstance(e.value, ValueError)
    assert np.array_equal(state.weights, before)  # unchanged by the refusals
    with pytest.raises(scm.UnknownName, match="'z'"):
        space.vertex_index(["z", "u"])
    with pytest.raises(scm.UnknownName, match="nope"):
        model.param_index("nope")
    with pytest.raises(scm.InvalidComplex, match="'a'"):
        scm.Complex(["a", "a"], [["a"]])
    with pytest.raises(scm.InvalidComplex):
        scm.Complex(["a", "b", "c"], [["a", "b"], ["a"]])
    with pytest.raises(scm.Error):
        scm.Model(space, ["x", "x"])
    with pytest.raises(scm.SizeMismatch):
        model.set_vertex(["o", "u"], [1, 2, 3])
    with pytest.raises(scm.OutOfRange):
        space.zone_corners(99)
    with pytest.raises(ValueError, match="mode"):
        model.set_mode("x", "sometimes")


def test_objects_outlive_what_made_them():
    """Python objects keep what they depend on: drop the builders first."""
    import gc
    def build():
        space = scm.Space([scm.Complex(["a", "b"], [["a", "b"]])])
        model = scm.Model(space, ["x"])
        model.vertices = [[1.0], [3.0]]
        return scm.Instance(model), scm.State(space)
    instance, state = build()
    gc.collect()
    state.set_factor_weights(0, [0.5, 0.5])
    instance.move(state)
    assert np.allclose(instance.eval(), [2.0])
    borrowed = instance.state
    del instance, state
    gc.collect()
    assert np.allclose(borrowed.weights, [0.5, 0.5])


def test_creation_loop_does_not_leak():
    import gc
    import tracemalloc
    def cycle():
        space, model = __import__("conftest").make_s1xs2()
        state = scm.State(space)
        inst = scm.Instance(model)
        tug = scm.Tugger(space, 2)
        inst.tug(tug, ["x", "y"], [2.5, 1.5])
        g = scm.Graphic(["x", "y"])
        g.add_path([("M", "x", "y"), ("L", 1, 1)], stroke=(0, 0, 0, 1))
        inst.render(g)
        state.copy()
    gc.collect()
    base = scm.live_allocations()
    for _ in range(30):
        cycle()
    gc.collect()
    tracemalloc.start()
    first = tracemalloc.take_snapshot()
    for _ in range(300):
        cycle()
    gc.collect()
    grown = sum(s.size_diff for s in tracemalloc.take_snapshot().compare_to(first, "filename"))
    tracemalloc.stop()
    assert scm.live_allocations() == base
    assert grown < 200_000, f"Python memory grew by {grown} bytes over 300 cycles"


def test_reprs(s1xs2):
    space, model = s1xs2
    assert "Complex(symbols=['o', 'p', 'q', 'r']" in repr(space.factors[0])
    assert repr(model).startswith("Model(['x', 'y']")
    assert "zone=" in repr(scm.State(space))
    assert repr(scm.Tugger(space)).startswith("Tugger(Space(")
    assert repr(scm.Instance(model)) == "Instance(zone=0, config=[0.0, 0.0])"


def test_extension_keeps_the_c_symbols_inside():
    """The module links libscm statically and exports only its init, so a
    host that also loads libscm.so sees no clash."""
    import ctypes
    import scm._scm_cffi as ext
    so = ctypes.CDLL(ext.__file__)
    assert hasattr(so, "PyInit__scm_cffi")
    for name in ("scm_version", "scm_complex_create_named", "scm_py_allocator"):
        with pytest.raises(AttributeError):
            getattr(so, name)
    from importlib.metadata import version
    assert scm.__version__ == version("libscm")  # the C library's and the package's agree


def test_state_weights_into_a_callers_array(s1xs2):
    space, model = s1xs2
    state = scm.State(space)
    state.set_vertex(["q", "w"])
    buf = np.full(7, -1.0)
    assert state.get_weights(out=buf) is buf
    assert np.array_equal(buf, [0, 0, 1, 0, 0, 0, 1])
    with pytest.raises(ValueError, match="expected 7 numbers"):
        state.get_weights(out=np.zeros(6))
