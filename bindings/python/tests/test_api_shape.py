"""The public API's shape (issue 30, item 14): every parameter has a type
hint (py.typed promises them), a misspelt keyword is a TypeError naming
it and the function it was given to (and, for the functions that take
options, listing them), a string where a sequence of names belongs is
refused rather than split into letters, and mypy --strict checks a script
made of the tutorial's calls against real types."""
import inspect
import os
import pathlib
import re
import subprocess
import sys
import typing

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import scm
import scm.examples
from conftest import ROOT, make_s1xs2

try:
    import scm.widget
except ImportError:  # anywidget is optional
    pass

TUTORIAL = ROOT / "docs" / "tutorial.md"
BUILD = pathlib.Path(os.environ.get("SCM_BUILD_DIR", ROOT / "build"))


def public_functions():
    """(qualified name, function) of every public function and method of
    everything scm exports (property setters included; dunders other than
    __init__ left out)."""
    found = []
    exported = [getattr(scm, name) for name in scm.__all__ if name != "__version__"]
    if hasattr(scm, "widget"):
        exported.append(scm.widget.Widget)
    for obj in exported:
        if inspect.isfunction(obj):
            found.append((obj.__name__, obj))
        if not inspect.isclass(obj) or obj.__module__.split(".")[0] != "scm":
            continue
        for name, member in vars(obj).items():
            if name.startswith("_") and name != "__init__":
                continue
            if isinstance(member, property):
                found += [(f"{obj.__name__}.{name}.{part}", f)
                          for part, f in (("getter", member.fget), ("setter", member.fset)) if f]
                continue
            if isinstance(member, (staticmethod, classmethod)):
                member = member.__func__
            if inspect.isfunction(member):
                found.append((f"{obj.__name__}.{name}", member))
    return found


FUNCTIONS = public_functions()


def test_the_sweep_sees_the_api():
    names = {name for name, _ in FUNCTIONS}
    assert {"Scene.tug", "DisplayList.save", "Tugger.tug", "Instance.tug_points",
            "Graphic.tug_point_position", "Model.eval", "Complex.__init__",
            "State.weights.setter"} <= names
    assert len(FUNCTIONS) > 150


def forward_refs(annotation):
    """The typing.ForwardRef objects anywhere inside an annotation."""
    if isinstance(annotation, typing.ForwardRef):
        return [annotation]
    return [ref for arg in typing.get_args(annotation) for ref in forward_refs(arg)]


def test_every_annotation_resolves_to_a_real_type():
    # help() and inspect.signature show what a user reads: a real type, not
    # ForwardRef('os.PathLike[str]'); typing.get_type_hints evaluates each.
    unresolved = []
    for name, fn in FUNCTIONS:
        try:
            typing.get_type_hints(fn)
        except Exception as e:  # noqa: BLE001 (any failure is the finding)
            unresolved.append(f"{name}: get_type_hints: {e!r}")
        signature = inspect.signature(fn)
        annotations = [(p.name, p.annotation) for p in signature.parameters.values()]
        for where, annotation in annotations + [("return", signature.return_annotation)]:
            unresolved += [f"{name}({where}): {ref}" for ref in forward_refs(annotation)]
    assert unresolved == []


def test_every_public_parameter_and_result_has_a_type_hint():
    missing = []
    for name, fn in FUNCTIONS:
        signature = inspect.signature(fn)
        missing += [f"{name}({p})" for p in signature.parameters
                    if p not in ("self", "cls")
                    and signature.parameters[p].annotation is inspect.Parameter.empty]
        if signature.return_annotation is inspect.Signature.empty:
            missing.append(f"{name} -> ?")
    assert missing == []


def _keyword_names(fn):
    kinds = (inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY)
    return [n for n, p in inspect.signature(fn).parameters.items()
            if p.kind in kinds and n not in ("self", "cls")]


def _misspelt_call(fn, keyword):
    """fn called with one keyword it does not take, and None for each of its
    required positional arguments: a function with options refuses the
    keyword before it looks at anything else, any other Python before the
    body runs."""
    required = [p for name, p in inspect.signature(fn).parameters.items()
                if p.default is inspect.Parameter.empty and p.kind in (
                    inspect.Parameter.POSITIONAL_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD)]
    with pytest.raises(TypeError) as refused:
        fn(*[None] * len(required), **{keyword: 1})
    return str(refused.value)


def _takes_options(fn):
    if fn.__qualname__ in ("DisplayItem.__init__", "MeshBatch.__new__"):
        return False  # made by dataclass and NamedTuple: records the library builds
    parameters = inspect.signature(fn).parameters.values()
    return any(p.kind == inspect.Parameter.KEYWORD_ONLY for p in parameters) or \
        sum(p.default is not inspect.Parameter.empty for p in parameters) >= 4


@pytest.mark.parametrize("name,fn", FUNCTIONS, ids=[n for n, _ in FUNCTIONS])
def test_a_misspelt_keyword_names_itself_and_the_function(name, fn):
    if any(p.kind == inspect.Parameter.VAR_KEYWORD
           for p in inspect.signature(fn).parameters.values()) and name != "Report.__init__":
        pytest.fail(f"{name} takes **kwargs: its options are not listed")
    call = fn
    if name.endswith(".__init__"):  # through the class, as a user calls it
        owner = name.split(".")[0]
        call = getattr(scm, owner) if owner != "Widget" else scm.widget.Widget
    message = _misspelt_call(call, "widht")
    function = name.replace(".getter", "").replace(".setter", "").replace(".__init__", "")
    assert "'widht'" in message and function.split(".")[-1] in message, message
    assert "_options" not in message, message
    if _takes_options(fn):  # the functions with options also list them
        assert all(k in message for k in _keyword_names(fn)), message


def test_the_functions_with_options_list_them():
    """Every function with keyword-only options or four defaults or more
    (Scene.tug, save, to_png, add_path ...) goes through _lists_keywords."""
    with_options = [name for name, fn in FUNCTIONS if _takes_options(fn)]
    assert {"Scene.tug", "Tugger.tug", "Tugger.tug_target", "Tugger.plan_tug",
            "Instance.tug", "Instance.plan_tug", "Instance.tug_points", "DisplayList.save",
            "DisplayList.to_png", "Graphic.add_path"} <= set(with_options)
    unlisted = [name for name, fn in FUNCTIONS
                if _takes_options(fn) and not hasattr(fn, "__scm_keywords__")
                and name != "Report.__init__"]
    assert unlisted == []


TUGS = [("Scene.tug", lambda sc, t, st_, m, **o: sc.tug("hand", [150, 200], **o)),
        ("Tugger.tug", lambda sc, t, st_, m, **o: t.tug(st_, m, ["x", "y"], [1, 1], **o)),
        ("Instance.tug", lambda sc, t, st_, m, **o:
            scm.Instance(m, st_).tug(t, ["x", "y"], [1, 1], **o))]


@settings(max_examples=40, deadline=None)
@given(which=st.sampled_from(TUGS),
       keyword=st.sampled_from(["max_iterations", "tolerance", "max_restarts", "damping",
                                "svd", "stationarity_tol", "max_face_moves", "svd_rtol"]),
       typo=st.sampled_from(["drop", "double", "swap", "case"]))
def test_any_misspelt_tug_option_is_refused_and_the_options_listed(which, keyword, typo):
    name, tug = which
    wrong = {"drop": keyword[:-1], "double": keyword + keyword[-1],
             "swap": keyword[1] + keyword[0] + keyword[2:], "case": keyword.upper()}[typo]
    space, model = make_s1xs2()
    scene = scm.File(scm.examples.path("arm")).scene
    before = scene.spec
    with pytest.raises(TypeError) as refused:
        tug(scene, scm.Tugger(space, 2), scm.State(space), model, **{wrong: 1})
    message = str(refused.value)
    assert f"'{wrong}'" in message and name in message and keyword in message
    assert "max_restarts" in message and "locked" in message
    assert scene.spec == before


@pytest.mark.parametrize("option,value", [("max_iterations", 2.5), ("max_iterations", "10"),
                                          ("tolerance", "1e-9"), ("max_restarts", True),
                                          ("svd", "fast"), ("damping", [1.0])])
def test_a_tug_option_of_the_wrong_kind_names_the_option(option, value):
    scene = scm.File(scm.examples.path("arm")).scene
    before = scene.spec
    with pytest.raises((TypeError, ValueError), match=option):
        scene.tug("hand", [150, 200], **{option: value})
    assert scene.spec == before


def test_tug_options_are_applied():
    scene = scm.File(scm.examples.path("arm")).scene
    default = scene.clone().tug("hand", [150, 200])
    report = scene.tug("hand", [150, 200], max_iterations=1)
    assert default.stop == "converged" and report.stop == "iteration_limit"


def _name_sequences():
    """Calls that take a sequence of names, each given one string."""
    space, model = make_s1xs2()
    state = scm.State(space)
    tugger = scm.Tugger(space, 2)
    arm = scm.File(scm.examples.path("arm")).scene
    graphic = arm.model_graphic(0)
    calls = [
        ("Scene.tug locked", lambda s: arm.tug("hand", [150, 200], locked=s)),
        ("Tugger.tug locked", lambda s: tugger.tug(state, model, ["x", "y"], [1, 1], locked=s)),
        ("Tugger.tug params", lambda s: tugger.tug(state, model, s, [1] * len(s))),
        ("Model.eval_subset", lambda s: model.eval_subset(state, s)),
        ("Model", lambda s: scm.Model(space, s)),
        ("Complex symbols", lambda s: scm.Complex(s, [])),
        ("Complex simplex", lambda s: scm.Complex(sorted(set(s)), [s])),
        ("Space names", lambda s: scm.Space([space.factors[0]], names=s)),
        ("Space.vertex_index", lambda s: space.vertex_index(s)),
        ("State.set_vertex", lambda s: state.set_vertex(s)),
        ("Complex.simplices_containing", lambda s: space.factors[0].simplices_containing(s)),
        ("Scene.add_tug_point locked", lambda s: arm.add_tug_point("p2", 0, 0, locked=s)),
        ("Scene.add_model factors", lambda s: arm.add_model("m2", arm.model(0), s)),
        ("Scene.draw_order", lambda s: setattr(arm, "draw_order", s)),
        ("Scene.add_oscillator path", lambda s: arm.add_oscillator(0, path=s)),
        ("Instance.tug_points", lambda s: scm.Instance(arm.model(0)).tug_points(
            scm.Tugger(arm.model(0).space), graphic, s, [0.0, 0.0] * len(s))),
        ("Graphic params", lambda s: scm.Graphic(s)),
    ]
    if hasattr(scm, "widget"):
        calls.append(("Widget locked", lambda s: scm.widget.Widget(arm, locked=s)))
    return calls, arm


NAME_SEQUENCES, _ = _name_sequences()


@pytest.mark.parametrize("what", [n for n, _ in NAME_SEQUENCES])
@settings(max_examples=15, deadline=None)
@given(text=st.text(alphabet="abcdefghijklmnopqrstuvwxyz", min_size=1, max_size=8))
def test_a_string_is_not_a_sequence_of_names(what, text):
    calls, arm = _name_sequences()
    call = dict(calls)[what]
    before = arm.spec
    with pytest.raises(TypeError, match="expected a sequence of names, got the string"):
        call(text)
    assert arm.spec == before


def test_locked_given_as_a_list_still_holds():
    arm = scm.File(scm.examples.path("arm")).scene
    before = arm.factor(0)
    arm.tug("hand", [150, 200], locked=[arm.factors[0]])
    after = arm.factor(0)
    assert before[0] == after[0] and np.array_equal(before[1], after[1])


def _tutorial_script():
    blocks = re.findall(r"^```python\n(.*?)^```", TUTORIAL.read_text(), re.S | re.M)
    return "\n".join(blocks)


def _mypy(tmp_path, source):
    (tmp_path / "user.py").write_text(source)
    cache = BUILD / "mypy-cache-strict" if BUILD.exists() else tmp_path / "cache"
    return subprocess.run([sys.executable, "-m", "mypy", "--strict", "--no-error-summary",
                           "--cache-dir", str(cache), "user.py"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=600)


def test_mypy_strict_accepts_the_tutorials_calls(tmp_path):
    pytest.importorskip("mypy")
    run = _mypy(tmp_path, _tutorial_script())
    assert run.returncode == 0, run.stdout + run.stderr


MISTAKES = {  # a user's mistake, and the words mypy --strict answers it with
    'picture.save("x.png", widht=100)': 'Unexpected keyword argument "widht"',
    "picture.to_png(100.5, 100)": 'incompatible type "float"; expected "int"',
    "scene.tug(1.5, [0.0, 0.0])": 'Argument 1 to "tug" of "Scene" has incompatible type',
    'scene.tug("hand", [0.0, 0.0], max_iterations="10")': '"max_iterations" to "tug"',
    'where: str = scene.tug_point_position("hand")': "Incompatible types in assignment",
    'steps: str = scene.tug("hand", [0.0, 0.0]).steps': '(expression has type "int"',
    'model.eval(state, out=[0.0])': 'Argument "out" to "eval" of "Model"',
    'tugger.tug(state, model, ["x"], [1.0], max_restart=2)': 'did you mean "max_restarts"',
    'scene.add_tug_point("p", 0, 0, locked="growth")': None,  # a str is a Sequence[str]
}
PRELUDE = """import scm
import scm.examples

scene = scm.File(scm.examples.path("arm")).scene
picture = scene.render()
space = scm.Space([scm.Complex(["a", "b"], [["a", "b"]])])
model = scm.Model(space, ["x"])
state = scm.State(space)
tugger = scm.Tugger(space)
"""


def test_mypy_strict_checks_real_types(tmp_path):
    """Each mistake is reported on its own line: the types are the API's,
    not Any. (A string for names type-checks, Sequence[str] being what it
    is; the library refuses it at run time.)"""
    pytest.importorskip("mypy")
    lines = list(MISTAKES)
    run = _mypy(tmp_path, PRELUDE + "\n".join(lines) + "\n")
    first = PRELUDE.count("\n") + 1
    for i, line in enumerate(lines):
        said = [m for m in run.stdout.splitlines() if m.startswith(f"user.py:{first + i}:")]
        want = MISTAKES[line]
        if want is None:
            assert said == [], said
        else:
            assert any(want in m for m in said), (line, run.stdout)
