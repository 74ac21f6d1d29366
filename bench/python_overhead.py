"""What the Python bindings add to a call: Model.eval(state, out=) and
Instance.eval(out=) at P = 100, Tugger.tug and Instance.tug on a triangle
-- plain, with a Report to fill (report=), and as plans (plan_eval,
plan_tug) -- each against
the same C function called straight through cffi's lib (the floor of any
cffi binding) in the same run. Prints ns a call (best of 100 short runs)
and the difference, and, as a unit that travels between machines, what an
empty Python function call costs here.

    python_overhead.py
"""
import timeit

import numpy as np

import scm
from scm._core import ffi, lib, _err


def best(call, number):
    """ns a call, the best of 100 short runs: on a shared host the quiet
    moments are short."""
    number = max(number // 20, 1)
    return min(timeit.repeat(call, number=number, repeat=100)) / number * 1e9


def row(what, api, raw):
    print(f"{what:<37} {api:9.0f} {raw:9.0f} {api - raw:9.0f}")
    return api - raw


def print_goal(added):
    """Issue 19's goal: at most 1 us added a call (over the raw cffi call
    here, which itself adds some 0.2-0.4 us over C)."""
    worst = max(added)
    print(f"goal: at most 1000 ns added a call: {'met' if worst <= 1000 else 'not met'} "
          f"(worst {worst:.0f} ns)")


def main():
    edge = scm.Complex(["a", "b"], [["a", "b"]])
    space = scm.Space([edge])
    model = scm.Model(space, [f"p{i}" for i in range(100)])
    model.vertices = np.arange(200.0).reshape(2, 100)
    state = scm.State(space)
    out = np.empty(100)
    p, err = ffi.from_buffer("double[]", out), _err()
    print(f"{'call':<37} {'python':>9} {'raw cffi':>9} {'added':>9}   (ns)")
    def raw_eval():
        lib.scm_model_eval(model._ptr, state._ptr, p, 100, err)
    plans = [row(what, best(call, 200000), best(raw_eval, 200000)) for what, call in (
        ("Model.eval(state, out=), P = 100", lambda: model.eval(state, out=out)),
        ("Model.plan_eval's plan(), P = 100", model.plan_eval(state, out)))][1:]
    inst = scm.Instance(model, state)

    def raw_instance_eval():
        lib.scm_instance_eval(inst._ptr, p, 100, err)
    plans += [row(what, best(call, 200000), best(raw_instance_eval, 200000))
              for what, call in (
        ("Instance.eval(out=), P = 100", lambda: inst.eval(out=out)),
        ("Instance.plan_eval's plan(), P = 100", inst.plan_eval(out)))][1:]

    tri = scm.Complex(["a", "b", "c"], [["a", "b", "c"]])
    space = scm.Space([tri])
    model = scm.Model(space, ["x", "y"])
    model.vertices = [[1.0, 0.0], [-0.5, 0.866], [-0.5, -0.866]]
    state, tugger = scm.State(space), scm.Tugger(space)
    state.weights = [0.4, 0.3, 0.3]
    at = model.eval(state)
    goal = at + [0.02, 0.01]
    tugger.tug(state, model, [0, 1], goal)  # there: each call below converges at once
    idx, gp = ffi.new("size_t[]", [0, 1]), ffi.from_buffer("double[]", goal)
    rep = ffi.new("scm_tug_report *", lib.scm_tug_report_init())

    def raw_tug():
        lib.scm_tugger_tug_params(tugger._ptr, state._ptr, model._ptr, idx, 2, gp, ffi.NULL,
                                  ffi.NULL, rep, err)
    kept = scm.Report()
    tug_plan = tugger.plan_tug(state, model, [0, 1], goal)
    plans += [row(what, best(call, 50000), best(raw_tug, 50000)) for what, call in (
        ("Tugger.tug, triangle, new Report", lambda: tugger.tug(state, model, [0, 1], goal)),
        ("Tugger.tug(report=), triangle",
         lambda: tugger.tug(state, model, [0, 1], goal, report=kept)),
        ("Tugger.plan_tug's plan(), triangle", tug_plan))][2:]
    inst = scm.Instance(model, state)

    def raw_instance_tug():
        lib.scm_instance_tug(inst._ptr, tugger._ptr, idx, 2, gp, ffi.NULL, ffi.NULL, rep, err)
    plans += [row(what, best(call, 50000), best(raw_instance_tug, 50000)) for what, call in (
        ("Instance.tug(report=), triangle", lambda: inst.tug(tugger, [0, 1], goal, report=kept)),
        ("Instance.plan_tug's plan(), triangle", inst.plan_tug(tugger, [0, 1], goal)))][1:]

    def nothing():
        pass
    print(f"{'an empty Python function call':<37} {best(nothing, 200000):9.0f}")
    print_goal(plans)


if __name__ == "__main__":
    main()
