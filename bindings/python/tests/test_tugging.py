"""Tugging through the bindings: the paper's drags, options and reports,
and invariants as hypothesis properties over random complexes, models and
targets (the state stays valid, the residual never grows)."""
import copy
import gc
import pickle

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import scm
from conftest import EXAMPLES, make_s1xs2

# Complexes the properties draw from: an edge, a triangle, a chain, a ring,
# a triangle with a tail, two triangles sharing an edge.
SHAPES = [
    (["a", "b"], [["a", "b"]]),
    (["a", "b", "c"], [["a", "b", "c"]]),
    (["a", "b", "c"], [["a", "b"], ["b", "c"]]),
    (["a", "b", "c"], [["a", "b"], ["b", "c"], ["c", "a"]]),
    (["a", "b", "c", "d"], [["a", "b", "c"], ["c", "d"]]),
    (["a", "b", "c", "d"], [["a", "b", "c"], ["b", "c", "d"]]),
]


def test_paper_drags_reach_every_zone(s1xs2):
    space, model = s1xs2
    state = scm.State(space)
    tugger = scm.Tugger(space, max_rows=2)
    state.set_vertex(["o", "u"])
    zones = set()
    for target in ([1.5, 0.5], [2.0, 1.5], [2.8, 0.4], [4.0, 2.5]):
        start = model.eval(state)
        for step in range(1, 11):
            goal = start + (np.array(target) - start) * step / 10
            report = tugger.tug(state, model, ["x", "y"], goal)
        assert np.allclose(model.eval(state), target, atol=1e-6), target
        assert report.residual_after < 1e-6 and report.stop == "converged"
        zones.add(state.zone)
        state.check()
    assert zones == {0, 1, 2, 3}


def test_options_locking_and_report(s1xs2):
    space, model = s1xs2
    state = scm.State(space)
    state.set_vertex(["p", "v"])
    s2_before = state.weights[4:]
    tugger = scm.Tugger(space, 2)
    report = tugger.tug(state, model, ["x", "y"], [1.5, 2.0], locked=["S2"], svd="internal",
                        max_iterations=50)
    assert np.array_equal(state.weights[4:], s2_before)  # S2 did not move
    assert np.isclose(model.eval(state)[0], 1.5) and report.residual_before > report.residual_after
    assert isinstance(report, scm.Report) and report.steps >= 1
    with pytest.raises(ValueError, match="svd"):
        tugger.tug(state, model, ["x"], [1.0], svd="magic")
    with pytest.raises(scm.NotFinite):
        tugger.tug(state, model, ["x"], [np.inf])
    with pytest.raises(ValueError, match="goal"):
        tugger.tug(state, model, ["x", "y"], [1.0])


@st.composite
def problems(draw):
    n_factors = draw(st.integers(1, 3))
    factors = [scm.Complex(*SHAPES[draw(st.integers(0, len(SHAPES) - 1))])
               for _ in range(n_factors)]
    space = scm.Space(factors)
    n_params = draw(st.integers(1, 3))
    model = scm.Model(space, [f"p{i}" for i in range(n_params)])
    # Drawings: 0 or between 1/100 and 10 in size. Values far smaller than
    # others make the badly scaled valleys docs/design.md names as a known
    # limit (linear convergence; test_tug.c keeps one), not what this checks.
    value = st.one_of(st.just(0.0), st.floats(0.01, 10), st.floats(-10, -0.01))
    values = draw(st.lists(value, min_size=space.vertex_count * n_params,
                           max_size=space.vertex_count * n_params))
    model.vertices = np.array(values).reshape(space.vertex_count, n_params)
    start = draw(st.integers(0, space.vertex_count - 1))
    goal = draw(st.lists(st.floats(-12, 12), min_size=n_params, max_size=n_params))
    return space, model, start, np.array(goal)


def at_vertex(space, index):
    """A state at vertex `index` (factor 0 slowest)."""
    names = []
    for f in reversed(space.factors):
        names.append(f.symbols[index % len(f.symbols)])
        index //= len(f.symbols)
    state = scm.State(space)
    state.set_vertex(list(reversed(names)))
    return state


def weights_are_valid(space, state):
    w, at = state.weights, 0
    for f in space.factors:
        n = len(f.symbols)
        part = w[at:at + n]
        assert np.all(part >= 0) and abs(part.sum() - 1) < 1e-9
        f.locate(part)  # inside the complex
        at += n


@settings(max_examples=150, deadline=None)
@given(problems())
def test_tugging_keeps_the_state_valid_and_never_worsens(problem):
    space, model, start, goal = problem
    state = at_vertex(space, start)
    tugger = scm.Tugger(space, max_rows=3)
    before = np.sum((model.eval(state) - goal) ** 2)
    report = tugger.tug(state, model, None, goal)
    state.check()
    weights_are_valid(space, state)
    after = np.sum((model.eval(state) - goal) ** 2)
    assert after <= before + 1e-9
    assert np.isclose(np.sqrt(before), report.residual_before, atol=1e-9)
    assert np.isclose(np.sqrt(after), report.residual_after, atol=1e-9)  # a Euclidean norm


@settings(max_examples=80, deadline=None)
@given(problems())
def test_tugging_to_where_it_is_stays_put(problem):
    space, model, start, _ = problem
    state = at_vertex(space, start)
    here = model.eval(state)
    w = state.weights
    scm.Tugger(space).tug(state, model, None, here)
    assert np.allclose(model.eval(state), here, atol=1e-9)
    assert np.allclose(state.weights, w, atol=1e-9)


def steepest_probe(space, model, state, goal):
    """The steepest relative fall of the residual that moving a little weight
    from a symbol of a factor's support to any other symbol of a simplex
    holding that support finds (an independent brute-force search through
    model.eval only); positive means a descent."""
    base = np.linalg.norm(model.eval(state) - goal)
    worst = -np.inf
    for f, cx in enumerate(space.factors):
        dense = state.factor_weights(f)
        support = [cx.symbols[i] for i in np.flatnonzero(dense > 0)]
        for simplex in cx.simplices_containing(support):
            members = [cx.symbol_index(s) for s in cx.simplices[simplex]]
            for a in members:
                if dense[a] <= 0:
                    continue
                for b in members:
                    if b == a:
                        continue
                    t = min(1e-7, dense[a])
                    moved = dense.copy()
                    moved[a] -= t
                    moved[b] += t
                    probe = state.copy()
                    probe.set_factor(f, simplex, moved[members])
                    fall = base - np.linalg.norm(model.eval(probe) - goal)
                    worst = max(worst, fall / (t * (1 + np.abs(model.vertices).max())))
    return worst


@settings(max_examples=150, deadline=None)
@given(problems())
def test_every_stop_short_of_the_goal_is_a_local_optimum(problem):
    space, model, start, goal = problem
    state = at_vertex(space, start)
    report = scm.Tugger(space, max_rows=3).tug(state, model, None, goal)
    assert report.stop != "iteration_limit"
    if report.stop == "stalled":
        assert report.stationarity <= 1e-7
        assert steepest_probe(space, model, state, goal) <= 1e-6


def test_report_mirrors_the_c_struct(s1xs2):
    space, model = s1xs2
    state = scm.State(space)
    state.set_vertex(["o", "u"])
    tugger = scm.Tugger(space, 2)
    report = tugger.tug(state, model, ["x", "y"], [40.0, 40.0])  # far out of reach
    assert report.stop == "stalled" and 0 <= report.stationarity <= 1e-7
    assert report.face_moves >= 1 and report.zones_entered <= report.face_moves
    capped = scm.Tugger(space, 2).tug(scm.State(space), model, ["x", "y"], [40.0, 40.0],
                                      max_face_moves=1)
    assert capped.stop == "iteration_limit" and capped.face_moves == 1
    with pytest.raises(scm.InvalidArgument, match="stationarity_tol"):
        tugger.tug(state, model, ["x", "y"], [1.0, 1.0], stationarity_tol=2.0)
    # A stop short of the goal tries restarts elsewhere, unless told not to;
    # one that reaches nothing leaves the first stop as it was.
    assert 1 <= report.restarts <= 16
    again = scm.State(space)
    again.set_vertex(["o", "u"])
    plain = tugger.tug(again, model, ["x", "y"], [40.0, 40.0], max_restarts=0)
    assert plain.restarts == 0 and np.array_equal(again.weights, state.weights)
    assert plain.residual_after == report.residual_after


def test_the_map_gives_a_zones_relative_values():
    # The wheel's theta is semi-conservative: on the ground (zone [0, 0]) the
    # zone's relative values are 0 at L and 10 at R, so half way the map is 5
    # (the instance's actual value is another thing); in the air it is 0.
    f = scm.File(EXAMPLES / "wheel.json")
    model = f.scene.model("wheel")
    state = scm.State(model.space)
    state.set_factor("pos", 0, [0.5, 0.5])
    state.set_factor("height", 0, [0.6, 0.4])
    theta = model.param_names.index("theta")
    assert model.eval(state)[theta] == pytest.approx(5.0)
    jac = model.jacobian(state)
    assert jac[theta, 1] - jac[theta, 0] == pytest.approx(10.0)
    state.set_factor("height", 1, [0.5, 0.5])
    assert model.eval(state)[theta] == 0.0


def test_tugged_parameters_are_read_at_every_call():
    """Model._params keeps index arrays per tuple of names or indices: the
    same parameters by name or index tug alike, and a list changed between
    calls tugs what it holds now."""
    c = scm.Complex(["a", "b", "c"], [["a", "b", "c"]])
    sp = scm.Space([c])
    m = scm.Model(sp, ["x", "y", "z"])
    m.vertices = [[1.0, 0.0, 5.0], [-0.5, 0.866, 6.0], [-0.5, -0.866, 7.0]]
    tg = scm.Tugger(sp)
    results = []
    for params in (["x", "y"], [0, 1], (0, 1), np.array([0, 1])):
        s = scm.State(sp)
        s.weights = [1 / 3, 1 / 3, 1 / 3]
        tg.tug(s, m, params, [0.1, 0.05])
        results.append(s.weights)
    for w in results[1:]:
        assert np.array_equal(w, results[0])
    params = [0, 1]
    s = scm.State(sp)
    s.weights = [1 / 3, 1 / 3, 1 / 3]
    tg.tug(s, m, params, [0.1, 0.05])
    params[1] = 2  # now x and z
    tg.tug(s, m, params, [0.25, 5.7])  # reached at weights 0.5, 0.3, 0.2
    assert np.allclose(m.eval(s)[[0, 2]], [0.25, 5.7], atol=1e-9)
    with pytest.raises(scm.OutOfRange):
        tg.tug(s, m, [0, 7], [0.0, 0.0])


def test_a_report_passed_in_is_filled_in_place(s1xs2):
    # report= is the per-frame path: the call fills the Report given (and
    # returns it), field for field what a fresh one would say.
    space, model = s1xs2
    reused = scm.Report()
    assert reused.stop == "converged" and reused.steps == 0 and reused.on_boundary is False
    tugger = scm.Tugger(space, 2)
    for goal in ([1.5, 0.5], [40.0, 40.0], np.array([2.0, 1.5, 9.0, 9.0])[::2]):
        a, b = scm.State(space), scm.State(space)
        fresh = tugger.tug(a, model, ["x", "y"], goal)
        kept = fresh.copy()
        assert tugger.tug(b, model, ["x", "y"], goal, report=reused) is reused
        assert reused == fresh == kept and np.array_equal(a.weights, b.weights)
        assert reused.as_dict() == {f: getattr(fresh, f) for f in scm.Report.FIELDS}
    assert reused.stop == "stalled" and kept is not fresh
    tugger.tug(scm.State(space), model, ["x", "y"], [1.5, 0.5], report=reused)
    assert reused.stop == "converged" and kept.stop == "stalled"  # the copy kept its own
    with pytest.raises(TypeError, match="report: expected a scm.Report, got dict"):
        tugger.tug(scm.State(space), model, ["x", "y"], [1.5, 0.5], report={})
    # The other tug calls take one too.
    inst = scm.Instance(model)
    assert inst.tug(tugger, ["x", "y"], [1.5, 0.5], report=reused) is reused
    assert reused.stop == "converged" and reused.residual_after < 1e-9
    target = lambda s: (model.eval(s)[:2], model.jacobian(s, ["x", "y"]))  # noqa: E731
    assert tugger.tug_target(scm.State(space), target, [2.0, 1.5], report=reused) is reused
    assert reused.residual_before > 0.1 and reused.residual_after < 1e-9


def test_a_report_is_built_from_its_fields():
    r = scm.Report(0.5, 0.25, 3, stop="stalled", restarts=2)
    assert (r.residual_before, r.residual_after, r.steps, r.stop, r.restarts) == \
        (0.5, 0.25, 3, "stalled", 2)
    assert r == scm.Report(**r.as_dict()) and r != scm.Report()
    assert repr(r).startswith("Report(residual_before=0.5, residual_after=0.25, steps=3,")
    with pytest.raises(TypeError, match="no keyword argument 'speed'"):
        scm.Report(speed=1)
    with pytest.raises(TypeError, match="at most 9 fields"):
        scm.Report(*range(10))
    with pytest.raises(ValueError, match="stop: expected one of"):
        scm.Report(stop="done")
    with pytest.raises(OverflowError, match="Report: steps = -1"):
        scm.Report(steps=-1)
    with pytest.raises(TypeError, match="Report: residual_after = 'a'"):
        scm.Report(residual_after="a")
    with pytest.raises(TypeError):
        hash(r)  # filled in place by tugs: not hashable
    for twin in (pickle.loads(pickle.dumps(r)), copy.copy(r), copy.deepcopy(r), r.copy()):
        assert twin == r and twin is not r and twin._c != r._c


def test_plans_repeat_a_call_with_its_arrays_in_place(s1xs2):
    # A plan binds a call's arguments once; each plan() makes the call
    # again on what its arrays hold then, as the plain calls would.
    space, model = s1xs2
    state, twin = scm.State(space), scm.State(space)
    state.set_vertex(["o", "u"])
    twin.set_vertex(["o", "u"])
    tugger, plain = scm.Tugger(space, 2), scm.Tugger(space, 2)
    drag = tugger.plan_tug(state, model, ["x", "y"])
    assert drag.goal.tolist() == [0.0, 0.0] and isinstance(drag.report, scm.Report)
    look = model.plan_eval(state)
    start = model.eval(state)
    for step in range(1, 11):
        drag.goal[:] = start + (np.array([4.0, 2.5]) - start) * step / 10
        assert drag() is drag.report
        fresh = plain.tug(twin, model, ["x", "y"], drag.goal.copy())
        assert drag.report == fresh and np.array_equal(state.weights, twin.weights)
        assert look() is look.out and np.array_equal(look.out, model.eval(twin))
    assert np.allclose(look.out, [4.0, 2.5], atol=1e-6) and state.zone == twin.zone
    # The library still checks the numbers at every call: a NaN goal is
    # refused and leaves the state as it was.
    before = state.weights
    drag.goal[0] = np.nan
    with pytest.raises(scm.NotFinite):
        drag()
    assert np.array_equal(state.weights, before)


def test_plans_take_options_and_keep_what_they_use_alive():
    gc.collect()
    live = scm.live_allocations()
    space, model = make_s1xs2()
    state = scm.State(space)
    state.set_vertex(["p", "v"])
    s2_before = state.weights[4:]
    goal, out = np.array([1.5, 2.0]), np.empty(model.param_count)
    drag = scm.Tugger(space, 2).plan_tug(state, model, ["x", "y"], goal, weights=[1.0, 0.5],
                                         locked=["S2"], svd="internal", max_iterations=50)
    look = model.plan_eval(state, out)
    assert drag.goal is goal and look.out is out
    del model, space  # the plans hold the tugger, the model and the state
    gc.collect()
    drag()
    assert np.array_equal(state.weights[4:], s2_before) and look()[0] == pytest.approx(1.5)
    del drag, look, state
    gc.collect()
    assert scm.live_allocations() == live  # and let go of them with themselves


def test_plans_refuse_arrays_they_could_not_use_in_place(s1xs2):
    space, model = s1xs2
    state, tugger = scm.State(space), scm.Tugger(space, 2)
    with pytest.raises(TypeError, match="goal: a plan reads it in place at every call: "
                                        "expected a float64 numpy array, got list"):
        tugger.plan_tug(state, model, ["x", "y"], [1.0, 2.0])
    with pytest.raises(TypeError, match="of float32"):
        tugger.plan_tug(state, model, ["x", "y"], np.zeros(2, dtype=np.float32))
    with pytest.raises(ValueError, match="goal: expected 2 numbers, got 3"):
        tugger.plan_tug(state, model, ["x", "y"], np.zeros(3))
    with pytest.raises(ValueError, match="C-contiguous"):
        tugger.plan_tug(state, model, ["x", "y"], np.zeros(4)[::2])
    read_only = np.zeros(2)
    read_only.setflags(write=False)
    tugger.plan_tug(state, model, ["x", "y"], read_only)()  # a goal is only read
    read_only_out = np.zeros(model.param_count)
    read_only_out.setflags(write=False)
    with pytest.raises(ValueError, match="out: the array must be C-contiguous and writeable"):
        model.plan_eval(state, read_only_out)
    with pytest.raises(scm.UnknownName):
        tugger.plan_tug(state, model, ["nope"])
    with pytest.raises(ValueError, match="svd"):
        tugger.plan_tug(state, model, ["x"], svd="magic")
