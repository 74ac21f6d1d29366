"""The rest of the C API through the bindings: generic tug targets with
Python callbacks, complex matching, space and state queries, hysteresis
zone data, discrete values."""
import numpy as np
import pytest

import scm


def xy_target(model):
    return lambda state: (model.eval(state), model.jacobian(state))


def test_python_target_tugs_like_the_model_target(s1xs2):
    """The same tugs to rounding: the model target sums a zone's corners
    nested factor by factor (its zone block), Model.eval in corner order."""
    space, model = s1xs2
    a, b = scm.State(space), scm.State(space)
    a.set_vertex(["o", "u"])
    b.assign(a)
    tugger = scm.Tugger(space, 2)
    for goal in ([1.5, 0.5], [2.8, 0.4], [4.0, 2.5]):
        ra = tugger.tug(a, model, None, goal)
        rb = tugger.tug_target(b, xy_target(model), goal)
        assert np.allclose(a.weights, b.weights, rtol=0, atol=1e-12)
        assert (ra.stop, ra.zones_entered, ra.on_boundary) == \
            (rb.stop, rb.zones_entered, rb.on_boundary)
        assert ra.residual_before == pytest.approx(rb.residual_before, abs=1e-12)
        assert ra.residual_after == pytest.approx(rb.residual_after, abs=1e-12)


def test_moved_hears_every_move_and_zone_change(s1xs2):
    space, model = s1xs2
    state = scm.State(space)
    state.set_vertex(["o", "u"])
    moves = []
    scm.Tugger(space, 2).tug_target(state, xy_target(model), [4.0, 2.5],
                                    moved=lambda a, b, crossed: moves.append((a.zone, b.zone,
                                                                              crossed)))
    assert any(c for _, _, c in moves) and any(not c for _, _, c in moves)
    assert all((a != b) == c for a, b, c in moves)  # a crossing changes the zone
    assert moves[-1][1] == state.zone


def test_callback_errors_come_back_and_leave_the_state(s1xs2):
    space, model = s1xs2
    state = scm.State(space)
    state.set_vertex(["p", "v"])
    before = state.weights
    tugger = scm.Tugger(space, 2)

    class Boom(Exception):
        pass

    def boom(state):
        raise Boom("no")
    with pytest.raises(Boom):
        tugger.tug_target(state, boom, [1.0, 1.0])
    with pytest.raises(ValueError, match="returned 3 values, expected 2"):
        tugger.tug_target(state, lambda s: (np.zeros(3), None), [1.0, 1.0])
    with pytest.raises(ValueError, match="Jacobian of shape"):
        tugger.tug_target(state, lambda s: (model.eval(s), np.zeros((2, 1))), [3.0, 1.0])
    with pytest.raises(scm.NotFinite):
        tugger.tug_target(state, lambda s: (model.eval(s) * np.nan, model.jacobian(s)),
                          [3.0, 1.0])
    assert np.array_equal(state.weights, before)


def test_complex_match_and_symbols():
    ring = scm.Complex(["a", "b", "c"], [["a", "b"], ["b", "c"], ["c", "a"]])
    other = scm.Complex(["x", "y", "z"], [["y", "z"], ["z", "x"], ["x", "y"]])
    chain = scm.Complex(["a", "b"], [["a", "b"]])
    mapping, iso = ring.match(other)
    assert iso and sorted(mapping.values()) == ["x", "y", "z"]
    mapping, iso = chain.match(ring)
    assert mapping == {"a": "a", "b": "b"} and not iso  # by names, into a larger complex
    assert ring.match(chain) is None
    assert ring.symbol_index("c") == 2
    with pytest.raises(scm.UnknownName):
        ring.symbol_index("d")


def test_space_and_state_queries(s1xs2):
    space, model = s1xs2
    assert space.vertex_symbols(11) == ("r", "w")
    assert space.zone_simplices(space.zone_index([1, 0])) == [1, 0]
    assert space.symbol_offset("S2") == 4
    state = scm.State(space)
    state.set_factor_named("S1", {"q": 0.25, "r": 0.75})
    assert np.array_equal(state.factor_weights("S1"), [0, 0, 0.25, 0.75])
    assert state.factor_simplex("S1") == 1
    assert state.zone_weight_count == 2 + 2
    with pytest.raises(scm.NotInComplex):
        state.set_factor_named("S1", {"o": 0.5, "r": 0.5})
    with pytest.raises(scm.Mismatch):
        state.assign(scm.State(scm.Space([space.factors[0]])))
    with pytest.raises(scm.OutOfRange):
        space.vertex_symbols(12)


def test_zone_data_and_discrete_values(s1xs2):
    space, model = s1xs2
    assert np.array_equal(model.vertex(["r", "w"]), [4.5, 3])
    model.set_mode("x", "semi-conservative")
    zone = 3
    n = len(space.zone_corners(zone))
    fallback, own = model.zone_relative("x", zone)
    corners = space.zone_corners(zone)
    assert not own and np.array_equal(fallback, [model.vertex(v)[0] for v in corners])
    model.set_zone_relative("x", zone, np.arange(n, dtype=float))
    values, own = model.zone_relative("x", zone)
    assert own and np.array_equal(values, np.arange(n)) and model.data_zones("x") == [zone]
    model.clear_zone_data("x", zone)
    assert model.data_zones("x") == [] and not model.zone_relative("x", zone)[1]
    model.set_mode("y", "non-conservative")
    dx, own = model.zone_differences("y", 0)
    assert not own and dx.shape == (6, 6) and np.allclose(dx, -dx.T)
    m2 = scm.Model(space, ["x"], discrete=2)
    m2.set_zone_discrete(None, [0, 1])
    m2.set_zone_discrete(2, [1, 0])
    assert m2.zone_discrete(2) == [1, 0] and m2.zone_discrete(0) == [0, 1]
    m2.clear_zone_discrete(2)
    assert m2.zone_discrete(2) == [0, 1]
