"""Scene-file features that the samples do not use, through the `scm` tool:
groups (their paths count in the document's path indices), nested
instances and their tug points, hysteresis corners keyed by name,
behaviours given a path or symbol names; and the ways each is written
wrong, refused with exit code 1 naming its JSON path. docs/format.md is the
reference."""
import copy
import json
import math
import subprocess

import pytest

from conftest import ROOT

EXAMPLES = ROOT / "examples"


def load(name):
    return json.loads((EXAMPLES / name).read_text())


def scm(tool, doc, tmp_path, command, *args):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(doc))
    return subprocess.run([tool, command, str(path), *args], capture_output=True, text=True,
                          timeout=60)


def ok(r):
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout) if r.stdout.startswith("{") else r.stdout


SQUARE = {"ops": "M L L L Z", "frame": "at",
          "points": [[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]]}


def with_group(doc):
    """s1xs2 with a group (opacity bound to a constant) of two paths after
    the model's two: the group's second path is document path 3."""
    g = doc["models"][0]["graphic"]
    g["items"].append({"group": {"opacity": 0.5, "paths": [
        dict(SQUARE, fill=[0, 0, 1, 1]),
        dict(SQUARE, points=[[1, 1], [1.2, 1], [1.2, 1.2], [1, 1.2]], fill=[0, 1, 0, 1])]}})
    g["tug_points"].append({"name": "corner", "path": 3, "point": 0})
    doc["tug_points"].append({"name": "corner", "model": "point", "point": "corner"})
    return doc


def test_a_group_path_is_a_tug_point_by_document_index(scm_tool, tmp_path):
    doc = with_group(load("s1xs2.json"))
    ok(scm(scm_tool, doc, tmp_path, "validate"))
    # The group's second path rides on frame `at` (x, y): its first point is
    # (x + 1, y + 1), so dragging it to (3, 2.5) puts the dot at (2, 1.5).
    r = ok(scm(scm_tool, doc, tmp_path, "tug", "--point", "corner", "--to", "3,2.5", "--json"))
    assert r["stop"] == "converged", r
    assert math.hypot(r["point"][0] - 3, r["point"][1] - 2.5) < 1e-6
    dot = ok(scm(scm_tool, doc, tmp_path, "eval", "--json", "--state",
                 ";".join(f"{f}:" + ",".join(f"{s}={w}" for s, w in v["weights"].items())
                          for f, v in r["state"].items())))
    assert dot["models"]["point"]["x"] == pytest.approx(2, abs=1e-6)
    assert dot["models"]["point"]["y"] == pytest.approx(1.5, abs=1e-6)


def test_a_group_renders(scm_tool, tmp_path):
    doc = with_group(load("s1xs2.json"))
    out = tmp_path / "group.svg"
    ok(scm(scm_tool, doc, tmp_path, "render", "-o", str(out)))
    assert out.stat().st_size > 0


def with_eye(doc):
    """A nested graphic `eye` with a tug point `pupil`, placed in the model's
    picture (item 2) with its parameter bound to the model's y."""
    doc["graphics"] = [{"name": "eye", "parameters": ["look"],
                        "frames": [{"name": "pupil", "kind": "translate",
                                    "params": ["look", 0]}],
                        "items": [{"path": dict(SQUARE, frame="pupil", fill=[0, 0, 0, 1])}],
                        "tug_points": [{"name": "pupil", "frame": "pupil"}]}]
    g = doc["models"][0]["graphic"]
    g["items"].append({"instance": {"graphic": "eye", "frame": "root", "bind": ["y"]}})
    g["tug_points"].append({"name": "pupil", "item": 2, "point": "pupil"})
    doc["tug_points"].append({"name": "pupil", "model": "point", "point": "pupil"})
    return doc


def test_a_nested_instance_tug_point_moves_the_state(scm_tool, tmp_path):
    doc = with_eye(load("s1xs2.json"))
    ok(scm(scm_tool, doc, tmp_path, "validate"))
    # The pupil sits at (y, 0): dragging it to x = 1.5 asks for y = 1.5.
    r = ok(scm(scm_tool, doc, tmp_path, "tug", "--point", "pupil", "--to", "1.5,0", "--json"))
    assert r["stop"] == "converged", r
    assert r["point"][0] == pytest.approx(1.5, abs=1e-6)


def semi_conservative(doc, relative):
    m = doc["models"][0]
    m["parameters"][0] = {"name": "x", "mode": "semi-conservative"}
    m["hysteresis"] = [{"parameter": "x", "zone": [0, 0], "relative": relative}]
    return doc


# Zone (0, 0) of S1 x S2 is {o, p, q} x {u, v}: corners first factor slowest.
CORNERS = ["o,u", "o,v", "p,u", "p,v", "q,u", "q,v"]


def test_hysteresis_corners_keyed_by_name_equal_the_list(scm_tool, tmp_path):
    values = [0, 1, 2, 3, 4, 5]
    state = ["--state", "S1:o=0.2,p=0.3,q=0.5;S2:u=0.6,v=0.4"]
    plain = semi_conservative(load("s1xs2.json"), values)
    keyed = semi_conservative(load("s1xs2.json"),
                              dict(reversed(list(zip(CORNERS, values)))))
    want = ok(scm(scm_tool, plain, tmp_path, "eval", "--json", *state))
    assert ok(scm(scm_tool, keyed, tmp_path, "eval", "--json", *state)) == want
    # lambda . relative over the six corners
    wts = [0.2 * 0.6, 0.2 * 0.4, 0.3 * 0.6, 0.3 * 0.4, 0.5 * 0.6, 0.5 * 0.4]
    assert want["models"]["point"]["x"] == pytest.approx(sum(w * v for w, v in zip(wts, values)))


def test_behaviours_with_a_path_and_symbol_names(scm_tool, tmp_path):
    doc = load("s1xs2.json")
    doc["factors"].append({"name": "shape", "symbols": ["flat", "round", "long"],
                           "simplices": [["flat", "round"], ["round", "long"]]})
    doc["models"].append({"name": "blob", "factors": ["shape"], "parameters": ["h"],
                          "vertices": [[0.5], [1], [1.5]]})
    doc["behaviors"] = [
        {"kind": "oscillator", "factor": "S1", "path": ["o", "q", "r"], "period": 3},
        {"kind": "squash_stretch", "model": "blob", "factor": "shape", "squash": "flat",
         "neutral": "round", "stretch": "long", "ballistic": True, "ground": 10}]
    ok(scm(scm_tool, doc, tmp_path, "validate"))
    frames = tmp_path / "frames"
    ok(scm(scm_tool, doc, tmp_path, "animate", "--behaviors", "--seconds", "0.5", "--fps", "4",
           "--size", "40x30", "-o", str(frames)))
    assert len(list(frames.glob("*.png"))) == 2
    wrong = copy.deepcopy(doc)
    wrong["behaviors"][1]["squash"] = "squished"
    r = scm(scm_tool, wrong, tmp_path, "validate")
    assert r.returncode == 1 and "behaviors[1]" in r.stderr, r.stderr
    wrong = copy.deepcopy(doc)
    wrong["behaviors"][0]["path"] = ["o", "r"]
    r = scm(scm_tool, wrong, tmp_path, "validate")
    assert r.returncode == 1 and "behaviors[0]" in r.stderr and "share no simplex" in r.stderr


# ---- written wrong ----------------------------------------------------------

def edit(path, value):
    def apply(doc):
        *head, last = path
        node = doc
        for k in head:
            node = node[k]
        if value is DELETE:
            del node[last]
        else:
            node[last] = value
        return doc
    return apply


DELETE = object()


def then(*edits):
    def apply(doc):
        for e in edits:
            doc = e(doc)
        return doc
    return apply


ITEMS = ["models", 0, "graphic", "items"]
GTUGS = ["models", 0, "graphic", "tug_points"]
BROKEN = [
    ("the document is a list", lambda doc: [doc], "(document)"),
    ("factors not a list", edit(["factors"], {"S1": 1}), "factors"),
    ("a symbol that is a number", edit(["factors", 0, "symbols", 1], 7), "factors[0].symbols[1]"),
    ("a model that is a string", edit(["models", 0], "point"), "models[0]"),
    ("a vertex value that is a string", edit(["models", 0, "vertices", 0, 0], "zero"),
     "models[0].vertices[0]"),
    ("a binding to an unknown parameter",
     edit(["models", 0, "graphic", "frames", 0, "params", 0], "z"),
     "models[0].graphic.frames[0]"),
    ("a binding that is neither number nor name",
     edit(["models", 0, "graphic", "frames", 0, "params", 0], [1]),
     "models[0].graphic.frames[0]"),
    ("a frame on an unknown parent",
     edit(["models", 0, "graphic", "frames", 0, "parent"], "nowhere"),
     "models[0].graphic.frames[0]"),
    ("an unknown segment", edit(ITEMS + [0, "path", "ops"], "M L X L L Z"),
     "models[0].graphic.items[0].path"),
    ("an item of no known kind", edit(ITEMS + [0], {"circle": {"r": 1}}),
     "models[0].graphic.items[0]"),
    ("a group with an unknown member", then(with_group, edit(ITEMS + [2, "group", "blend"], 1)),
     "models[0].graphic.items[2].group"),
    ("a group whose paths are no list", then(with_group, edit(ITEMS + [2, "group", "paths"], 3)),
     "models[0].graphic.items[2].group.paths"),
    ("frames of the wrong count", edit(ITEMS + [1, "path", "frames"], ["at", "at"]),
     "models[0].graphic.items[1].path"),
    ("too many dashes", edit(ITEMS + [0, "path", "dashes"], [1] * 17),
     "models[0].graphic.items[0].path"),
    ("a tug point with neither frame, path nor item", edit(GTUGS + [0], {"name": "dot"}),
     "models[0].graphic.tug_points[0]"),
    ("a nested tug point on an item that is no instance",
     edit(GTUGS + [0], {"name": "dot", "item": 0, "point": "pupil"}),
     "models[0].graphic.tug_points[0]"),
    ("a scene tug point on a point the graphic lacks", edit(["tug_points", 0, "point"], "nose"),
     "tug_points[0]"),
    ("an instance of an unknown graphic",
     then(with_eye, edit(ITEMS + [2, "instance", "graphic"], "ear")),
     "models[0].graphic.items[2]"),
    ("two graphics of one name",
     then(with_eye, lambda doc: dict(doc, graphics=doc["graphics"] * 2)), "graphics[1]"),
    ("a graphic without parameters",
     then(with_eye, edit(["graphics", 0, "parameters"], DELETE)), "graphics[0]"),
    ("a graphic parameter that is a number",
     then(with_eye, edit(["graphics", 0, "parameters", 0], 5)), "graphics[0]"),
    ("a keyed corner outside the zone",
     lambda doc: semi_conservative(doc, {c: 0 for c in CORNERS[:5] + ["r,u"]}),
     "models[0].hysteresis[0]"),
    ("a keyed corner left out",
     lambda doc: semi_conservative(doc, {c: 0 for c in CORNERS[:5]}),
     "models[0].hysteresis[0]"),
    ("hysteresis with neither relative nor differences",
     lambda doc: semi_conservative(doc, [0] * 6) and edit(
         ["models", 0, "hysteresis", 0, "relative"], DELETE)(doc),
     "models[0].hysteresis[0]"),
    ("a behaviour of no known kind", edit(["behaviors"], [{"kind": "wobble"}]), "behaviors[0]"),
    ("a behaviour that is a string", edit(["behaviors"], ["oscillator"]), "behaviors[0]"),
    ("ballistic that is not true or false",
     edit(["behaviors"], [{"kind": "squash_stretch", "model": "point", "factor": "S2",
                           "ballistic": "yes"}]), "behaviors[0]"),
    ("a negative simplex index",
     edit(["clips"], [{"name": "c", "tracks": [{"factor": "S2", "keys": [
         {"time": 0, "simplex": -1, "weights": [1, 0]}]}]}]), "clips[0].tracks[0].keys[0]"),
    ("a clip that loops with a string",
     edit(["clips"], [{"name": "c", "tracks": [{"factor": "S2", "keys": [
         {"time": 0, "weights": {"u": 1}}]}], "play": {"loop": "always"}}]), "clips[0]"),
    ("two clips of one name",
     edit(["clips"], [{"name": "c", "tracks": [{"factor": "S2", "keys": [
         {"time": 0, "weights": {"u": 1}}]}]}] * 2), "clips[1]"),
    ("symbol maps for more tracks than there are",
     edit(["clips"], [{"name": "c", "tracks": [{"factor": "S2", "keys": [
         {"time": 0, "weights": {"u": 1}}]}], "play": {"symbols": [["u", "v", "w"]] * 2}}]),
     "clips[0]"),
    ("a key simplex that lacks the named symbol",
     edit(["clips"], [{"name": "c", "tracks": [{"factor": "S2", "keys": [
         {"time": 0, "simplex": 1, "weights": {"u": 1}}]}]}]), "clips[0].tracks[0].keys[0]"),
    ("a key simplex out of range",
     edit(["clips"], [{"name": "c", "tracks": [{"factor": "S2", "keys": [
         {"time": 0, "simplex": 5, "weights": {"u": 1}}]}]}]), "clips[0].tracks[0].keys[0]"),
    ("a draw order that is a list", edit(["draw_order"], ["point"]), "draw_order"),
    ("a draw order naming no model", edit(["draw_order"], {"models": ["point", "ghost"]}),
     "draw_order"),
    ("a draw-order zone that is no object",
     edit(["draw_order"], {"models": ["point"], "zones": [{"zone": [0], "models": ["point"]}]}),
     "draw_order.zones[0]"),
    ("a state that is a list", edit(["factors", 0, "state"], [1, 0, 0, 0]), "factors[0].state"),
    ("a keyed vertex naming one symbol",
     lambda doc: edit(["models", 0, "vertices"], {"o": [0, 0]})(doc), "models[0].vertices"),
    ("a keyed vertex naming three symbols",
     lambda doc: edit(["models", 0, "vertices"], {"o,u,v": [0, 0]})(doc), "models[0].vertices"),
    ("an at-vertex whose at is a list",
     edit(["models", 0, "vertices"], [{"at": ["o", "u"], "values": [0, 0]}]),
     "models[0].vertices[0]"),
    ("an at-vertex missing a factor",
     edit(["models", 0, "vertices"], [{"at": {"S1": "o"}, "values": [0, 0]}]),
     "models[0].vertices[0]"),
    ("actual that is a list", edit(["models", 0, "actual"], [1]), "models[0].actual"),
    ("a parameter named by a number", edit(["models", 0, "parameters", 0], {"name": 5, "mode": "conservative"}),
     "models[0].parameters[0]"),
    ("a parameter that is a number", edit(["models", 0, "parameters", 0], 5),
     "models[0].parameters[0]"),
    ("a key without weights",
     edit(["clips"], [{"name": "c", "tracks": [{"factor": "S2", "keys": [
         {"time": 0, "simplex": 0}]}]}]), "clips[0].tracks[0].keys[0]"),
    ("a symbol map that is no list",
     edit(["clips"], [{"name": "c", "tracks": [{"factor": "S2", "keys": [
         {"time": 0, "weights": {"u": 1}}]}], "play": {"symbols": ["u"]}}]), "clips[0]"),
    ("a clip name with a colon",
     edit(["clips"], [{"name": "walk:fast", "tracks": [{"factor": "S2", "keys": [
         {"time": 0, "weights": {"u": 1}}]}]}]), "clips[0].name"),
    ("a behaviour name with a space",
     edit(["behaviors"], [{"kind": "oscillator", "factor": "S2", "name": "two words"}]),
     "behaviors[0]"),
    ("a discrete zone of one simplex index for two factors",
     edit(["models", 0, "discrete"], {"count": 1, "default": [0],
                                      "zones": [{"zone": [0], "values": [1]}]}),
     "models[0].discrete.zones[0]"),
    ("an item of two kinds at once",
     lambda doc: edit(ITEMS + [0, "group"], {"paths": []})(doc), "models[0].graphic.items[0]"),
    ("a graphic that is a string",
     then(with_eye, edit(["graphics", 0], "eye")), "graphics[0]"),
    ("a draw-order zone naming no model",
     edit(["draw_order"], {"models": ["point"],
                           "zones": [{"zone": {"S1": 0}, "models": ["ghost"]}]}),
     "draw_order.zones[0]"),
]


@pytest.mark.parametrize("what, change, where", BROKEN, ids=[b[0] for b in BROKEN])
def test_written_wrong_is_refused_naming_where(scm_tool, tmp_path, what, change, where):
    doc = change(load("s1xs2.json"))
    r = scm(scm_tool, doc, tmp_path, "validate")
    assert r.returncode == 1, f"{what}: exit {r.returncode}, {r.stdout}{r.stderr}"
    assert where in r.stderr, f"{what}: {r.stderr!r} does not name {where!r}"
    assert "Traceback" not in r.stderr and r.stderr.count("\n") <= 3
