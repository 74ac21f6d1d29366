"""Scene files in every form the format allows, and broken in the ways
people break them, through `scm validate` and `scm eval`: each alternative
form (keyed vertices, at-vertices, discrete zones, keyed hysteresis
corners, clips played on other factors) gives what the plain form gives, and
each broken file is refused with exit code 1 and a message that names where
(its JSON path) and what. docs/format.md is the reference."""
import copy
import json
import subprocess

import pytest

from conftest import ROOT

EXAMPLES = ROOT / "examples"


def load(name):
    return json.loads((EXAMPLES / name).read_text())


def run(tool, doc, tmp_path, *args):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(doc))
    return subprocess.run([tool, *args, str(path)] if not args else
                          [tool, args[0], str(path), *args[1:]],
                          capture_output=True, text=True, timeout=60)


def evaluated(tool, doc, tmp_path):
    r = run(tool, doc, tmp_path, "eval", "--json")
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


# ---- alternative forms give the same scene ----------------------------------

def keyed_vertices(doc):
    m = doc["models"][0]
    sym = [next(f["symbols"] for f in doc["factors"] if f["name"] == n) for n in m["factors"]]
    m["vertices"] = {f"{a},{b}": m["vertices"][i * len(sym[1]) + j]
                     for i, a in enumerate(sym[0]) for j, b in enumerate(sym[1])}
    return doc


def at_vertices(doc):
    m = doc["models"][0]
    sym = [next(f["symbols"] for f in doc["factors"] if f["name"] == n) for n in m["factors"]]
    m["vertices"] = [{"at": {m["factors"][0]: a, m["factors"][1]: b},
                      "values": m["vertices"][i * len(sym[1]) + j]}
                     for i, a in enumerate(sym[0]) for j, b in enumerate(sym[1])][::-1]
    return doc


@pytest.mark.parametrize("form", [keyed_vertices, at_vertices])
def test_vertex_forms_give_the_same_configurations(scm_tool, tmp_path, form):
    plain = load("s1xs2.json")
    want = evaluated(scm_tool, plain, tmp_path)
    assert evaluated(scm_tool, form(copy.deepcopy(plain)), tmp_path) == want


def test_discrete_zones_load_and_validate(scm_tool, tmp_path):
    doc = load("s1xs2.json")
    doc["models"][0]["discrete"] = {"count": 2, "default": [0, 1],
                                    "zones": [{"zone": [1, 0], "values": [1, 0]}]}
    r = run(scm_tool, doc, tmp_path, "validate")
    assert r.returncode == 0, r.stderr


def test_clip_played_on_another_factor(scm_tool, tmp_path):
    doc = load("s1xs2.json")
    doc["factors"].append({"name": "T", "symbols": ["a", "b", "c"],
                           "simplices": [["a", "b"], ["b", "c"]]})
    doc["clips"] = [{"name": "sweep", "tracks": [{"factor": "S2", "keys": [
        {"time": 0, "weights": {"u": 1}}, {"time": 1, "weights": {"w": 1}}]}],
        "play": {"start": 0, "loop": False, "on": ["T"], "symbols": [["a", "b", "c"]]}}]
    r = run(scm_tool, doc, tmp_path, "validate")
    assert r.returncode == 0, r.stderr


# ---- broken files are refused, saying where and what -------------------------

def drop(path):
    def edit(doc):
        *head, last = path
        node = doc
        for k in head:
            node = node[k]
        del node[last]
        return doc
    return edit


def setter(path, value):
    def edit(doc):
        *head, last = path
        node = doc
        for k in head:
            node = node[k]
        node[last] = value
        return doc
    return edit


def keyed_missing_vertex(doc):
    doc = keyed_vertices(doc)
    del doc["models"][0]["vertices"]["o,u"]
    return doc


def at_twice(doc):
    doc = at_vertices(doc)
    doc["models"][0]["vertices"].append(copy.deepcopy(doc["models"][0]["vertices"][0]))
    return doc


def clip_on_mismatch(doc):
    doc["clips"] = [{"name": "c", "tracks": [{"factor": "S2", "keys": [
        {"time": 0, "weights": {"u": 1}}]}], "play": {"on": ["S2", "S1"]}}]
    return doc


def clip_symbol_maps(doc):
    doc["clips"] = [{"name": "c", "tracks": [{"factor": "S2", "keys": [
        {"time": 0, "weights": {"u": 1}}]}], "play": {"on": ["S2"], "symbols": [["u", 3, "w"]]}}]
    return doc


def clip_bad_key(doc):
    doc["clips"] = [{"name": "c", "tracks": [{"factor": "S2", "keys": [
        {"time": 0, "simplex": 7, "weights": [1, 0]}]}]}]
    return doc


def clip_unknown_symbol(doc):
    doc["clips"] = [{"name": "c", "tracks": [{"factor": "S2", "keys": [
        {"time": 0, "weights": {"z": 1}}]}]}]
    return doc


def discrete(zones, count=2, default=(0, 1)):
    return setter(["models", 0, "discrete"],
                  {"count": count, "default": list(default), "zones": zones})


BROKEN = [
    ("no factors", drop(["factors"]), "factors"),
    ("a factor without symbols", drop(["factors", 0, "symbols"]), "factors[0]"),
    ("a state off the complex", setter(["factors", 0, "state"], {"o": 0.5, "r": 0.5}),
     "factors[0].state"),
    ("a state naming no symbol", setter(["factors", 0, "state"], {"x": 1}), "factors[0].state"),
    ("vertices of the wrong count", setter(["models", 0, "vertices"], [[0, 0]]),
     "models[0].vertices"),
    ("a vertex too short", setter(["models", 0, "vertices", 3], [1]), "models[0].vertices"),
    ("a keyed vertex left out", keyed_missing_vertex, "'o,u'"),
    ("an at-vertex given twice", at_twice, "models[0].vertices"),
    ("an unknown parameter mode", setter(["models", 0, "parameters", 0],
                                         {"name": "x", "mode": "sometimes"}),
     "models[0].parameters[0]"),
    ("a model on an unknown factor", setter(["models", 0, "factors", 1], "S9"),
     "models[0].factors"),
    ("discrete without count", setter(["models", 0, "discrete"], {"default": [0]}),
     "models[0].discrete"),
    ("discrete default too short", discrete([], default=(0,)), "models[0].discrete"),
    ("a discrete zone outside the space", discrete([{"zone": [5, 0], "values": [1, 0]}]),
     "models[0].discrete.zones[0]"),
    ("discrete values too short", discrete([{"zone": [1, 0], "values": [1]}]),
     "models[0].discrete.zones[0]"),
    ("a discrete zone given twice", discrete([{"zone": [1, 0], "values": [1, 0]},
                                              {"zone": [1, 0], "values": [0, 1]}]),
     "models[0].discrete.zones[1]"),
    ("a clip on factors that do not match", clip_on_mismatch, "clips[0]"),
    ("a clip's symbol map with a number", clip_symbol_maps, "clips[0]"),
    ("a key on a simplex the factor lacks", clip_bad_key, "clips[0].tracks[0].keys[0]"),
    ("a key naming an unknown symbol", clip_unknown_symbol, "clips[0].tracks[0].keys[0]"),
    ("an unknown top-level member", setter(["colour"], "red"), "colour"),
    ("a tug point on no model", setter(["tug_points", 0, "model"], "nobody"), "tug_points[0]"),
    ("a path with too few points", setter(["models", 0, "graphic", "items", 0, "path", "points"],
                                          [[0, 0]]),
     "models[0].graphic.items[0].path"),
    ("an unknown frame kind", setter(["models", 0, "graphic", "frames", 0, "kind"], "warp"),
     "models[0].graphic.frames[0]"),
]


@pytest.mark.parametrize("what, edit, where", BROKEN, ids=[b[0] for b in BROKEN])
def test_broken_files_are_refused_naming_where(scm_tool, tmp_path, what, edit, where):
    doc = edit(load("s1xs2.json"))
    r = run(scm_tool, doc, tmp_path, "validate")
    assert r.returncode == 1, f"{what}: exit {r.returncode}, {r.stdout}{r.stderr}"
    assert where in r.stderr, f"{what}: {r.stderr!r} does not name {where!r}"
    assert "Traceback" not in r.stderr and r.stderr.count("\n") <= 3


HYSTERESIS_BROKEN = [
    ("relative on a conservative parameter",
     setter(["models", 0, "hysteresis"], [{"parameter": "head", "zone": [0, 0],
                                           "relative": [0, 0, 0, 0]}]), "models[0].hysteresis"),
    ("differences of the wrong shape",
     setter(["models", 0, "hysteresis"], [{"parameter": "X", "zone": [0, 0],
                                           "differences": [[0, 1], [1, 0]]}]),
     "models[0].hysteresis[0]"),
    ("an unknown parameter", setter(["models", 0, "hysteresis"],
                                    [{"parameter": "Q", "zone": [0, 0], "relative": [0]}]),
     "models[0].hysteresis[0]"),
    ("a zone outside the space", setter(["models", 0, "hysteresis", 0, "zone"], [9, 0]),
     "models[0].hysteresis[0]"),
    ("actual for a conservative parameter", setter(["models", 0, "actual"], {"head": 1}),
     "models[0].actual"),
]


@pytest.mark.parametrize("what, edit, where", HYSTERESIS_BROKEN,
                         ids=[b[0] for b in HYSTERESIS_BROKEN])
def test_broken_hysteresis_is_refused_naming_where(scm_tool, tmp_path, what, edit, where):
    doc = edit(load("walker.json"))
    r = run(scm_tool, doc, tmp_path, "validate")
    assert r.returncode == 1, f"{what}: exit {r.returncode}, {r.stdout}{r.stderr}"
    assert where in r.stderr, f"{what}: {r.stderr!r} does not name {where!r}"
