"""Hysteresis through the bindings (paper appendix A.2): a wheel on a ring
of poses gains a turn per lap; going back and forth gains nothing."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import scm

STEP = 2 * math.pi / 3


def wheel():
    ring = scm.Complex(["a", "b", "c"], [["a", "b"], ["b", "c"], ["c", "a"]])
    space = scm.Space([ring], names=["turn"])
    model = scm.Model(space, ["angle", "x"])
    model.vertices = [[0, 0], [0, 1], [0, 2]]
    model.set_mode("angle", "non-conservative")
    for zone in range(space.zone_count):
        first, second = space.zone_corners(zone)
        # Going round a -> b -> c -> a adds STEP an edge; backwards takes it.
        forward = (second - first) % 3 == 1
        d = STEP if forward else -STEP
        model.set_zone_differences("angle", zone, [0, d, -d, 0])
    return space, model


def walk(instance, state, space, path):
    """Moves the instance along ring symbols, edge by edge."""
    ring = space.factors[0]
    for a, b in zip(path, path[1:]):
        for t in (0.5, 1.0):
            w = np.zeros(3)
            w[ring.symbols.index(a)] = 1 - t
            w[ring.symbols.index(b)] += t
            state.set_factor_weights(0, w)
            instance.move(state)


def test_a_lap_adds_a_turn_and_modes_read_back():
    space, model = wheel()
    assert model.mode("angle") == "non-conservative" and model.mode("x") == "conservative"
    inst, state = scm.Instance(model), scm.State(space)
    state.set_vertex(["a"])
    inst.move(state)
    walk(inst, state, space, ["a", "b", "c", "a"])
    assert math.isclose(inst.actual("angle"), 2 * math.pi, abs_tol=1e-12)
    assert model.eval(state)[0] == 0  # the map alone has no memory
    assert math.isclose(inst.eval()[0], 2 * math.pi, abs_tol=1e-12)
    assert inst.eval()[1] == 0  # conservative: back at a
    inst.set_actual("angle", 1.0)
    assert inst.actual("angle") == 1.0
    inst.reset_actual()
    assert inst.actual("angle") == 0.0


@settings(max_examples=100, deadline=None)
@given(st.lists(st.sampled_from([1, -1]), max_size=20))
def test_angle_counts_signed_edges(moves):
    space, model = wheel()
    inst, state = scm.Instance(model), scm.State(space)
    state.set_vertex(["a"])
    inst.move(state)
    at, path = 0, ["a"]
    for m in moves:
        at = (at + m) % 3
        path.append("abc"[at])
    walk(inst, state, space, path)
    assert math.isclose(inst.actual("angle"), STEP * sum(moves), abs_tol=1e-9)
    # A conservative parameter is always the map's value.
    assert inst.eval()[1] == model.eval(state)[1]


def test_hysteresis_errors():
    space, model = wheel()
    with pytest.raises(scm.SizeMismatch):
        model.set_zone_differences("angle", 0, [0, 1, 2])
    with pytest.raises(scm.OutOfRange):
        model.set_zone_differences("angle", 7, [0, 1, -1, 0])
    with pytest.raises(scm.UnknownName):
        scm.Instance(model).actual("speed")
    with pytest.raises(scm.NotFinite):
        scm.Instance(model).set_actual("angle", math.nan)


def test_an_instance_starts_where_it_is_told():
    space, model = wheel()
    state = scm.State(space)
    state.set_factor_weights(0, [0.0, 0.5, 0.5])  # half way from b to c
    inst = scm.Instance(model, state)
    assert np.array_equal(inst.state.weights, state.weights)
    assert inst.eval() == pytest.approx(model.eval(state))  # nothing accumulated
    assert np.array_equal(scm.Instance(model).state.weights, [1.0, 0.0, 0.0])


def test_instance_plans_accumulate_as_plain_tugs_do():
    # An instance's plans drive it as its plain calls drive a twin: the
    # same states, actual values (the lap's turn) and reports, bit for bit.
    space, model = wheel()
    planned, plain = scm.Instance(model), scm.Instance(model)
    drag = planned.plan_tug(scm.Tugger(space, 1), ["x"])
    look = planned.plan_eval()
    tugger = scm.Tugger(space, 1)
    assert drag.goal.shape == (1,) and look.out.shape == (2,)
    for x in [0.6, 1.2, 1.8, 2.0, 1.0, 0.0, 0.5, 1.5, 1.9]:
        drag.goal[0] = x
        got = drag()
        want = plain.tug(tugger, ["x"], [x])
        assert got is drag.report and got == want
        assert np.array_equal(planned.state.weights, plain.state.weights)
        assert look() is look.out and np.array_equal(look.out, plain.eval())
    assert planned.actual("angle") == plain.actual("angle") != 0.0
    with pytest.raises(TypeError, match="goal: a plan reads it in place"):
        planned.plan_tug(tugger, ["x"], [1.0])
    with pytest.raises(ValueError, match="out: expected 2 numbers, got 3"):
        planned.plan_eval(np.zeros(3))
