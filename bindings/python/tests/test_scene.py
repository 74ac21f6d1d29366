"""Scenes, clips, behaviours and scene files through the bindings."""
import json
import math

import numpy as np
import pytest

import scm
from conftest import EXAMPLES

pytestmark = pytest.mark.skipif(not scm.HAS_JSON, reason="built without scene files")


def two_models_sharing_a_factor():
    """The paper's beach (section 2.5): a wave model and a boat model share
    the factor `waves`; the boat has its own `mood`."""
    waves = scm.Complex(["calm", "storm"], [["calm", "storm"]])
    mood = scm.Complex(["happy", "sad"], [["happy", "sad"]])
    sea = scm.Model(scm.Space([waves], names=["waves"]), ["height"])
    sea.vertices = [[0], [10]]
    boat = scm.Model(scm.Space([waves, mood], names=["waves", "mood"]), ["tilt", "y"])
    boat.vertices = [[0, 0], [0, 5], [1, 20], [1, 25]]
    g = scm.Graphic(["tilt", "y"])
    g.add_path([("M", 0, "y"), ("L", 10, "y")], stroke=(0, 0, 0, 1))
    g.add_tug_point("bow", 0, 1)
    scene = scm.Scene()
    scene.add_factor("waves", waves)
    scene.add_factor("mood", mood)
    scene.add_model("sea", sea, ["waves"])
    scene.add_model("boat", boat, ["waves", "mood"], graphic=g)
    return scene


def test_shared_factor_moves_every_model():
    scene = two_models_sharing_a_factor()
    assert scene.factors == ("waves", "mood") and scene.models == ("sea", "boat")
    scene.set_factor_weights("waves", [0.5, 0.5])
    assert np.allclose(scene.eval("sea"), [5])
    assert np.allclose(scene.eval("boat"), [0.5, 10])
    scene.spec = "waves:storm=1;mood:sad=1"
    assert np.allclose(scene.eval("sea"), [10]) and np.allclose(scene.eval("boat"), [1, 25])
    assert scene.spec == "waves:storm=1;mood:sad=1"
    simplex, w = scene.factor("mood")
    assert simplex == 0 and np.array_equal(w, [0, 1])
    assert scene.model_state("boat").weights.tolist() == [0, 1, 0, 1]


def test_scene_tug_points_and_placement():
    scene = two_models_sharing_a_factor()
    scene.add_tug_point("bow", "boat", "bow")
    scene.set_placement("boat", 100, 0)
    assert np.allclose(scene.placement("boat"), [100, 0, 0])
    assert np.allclose(scene.tug_point_position("bow"), [110, 0])
    report = scene.tug("bow", [110, 15])
    assert report.residual_after < 1e-9
    assert np.allclose(scene.eval("boat")[1], 15)
    # The sea shares `waves` and followed.
    assert np.isclose(scene.eval("sea")[0], 10 * scene.factor("waves")[1][1])
    before = scene.factor("waves")
    kept = scm.Report()
    assert scene.tug("bow", [110, 2], locked=["waves"], report=kept) is kept
    assert np.array_equal(scene.factor("waves")[1], before[1])
    assert kept.stop == "stalled" and kept.residual_after == kept.residual_before == 13  # locked
    assert scene.tug_point_model("bow") == 1
    assert scene._repr_png_().startswith(b"\x89PNG")


def test_clip_keys_sampling_and_playback():
    scene = two_models_sharing_a_factor()
    clip = scm.Clip()
    clip.add_track("waves", scene.factor_complex("waves"))
    clip.add_key("waves", 0.0, 0, [1, 0])
    clip.add_key("waves", 1.0, 0, [0, 1])
    assert clip.tracks == ("waves",) and clip.duration == 1.0 and clip.key_count(0) == 2
    t, s, w = clip.key(0, 1)
    assert (t, s) == (1.0, 0) and np.array_equal(w, [0, 1])
    assert np.allclose(clip.sample("waves", 0.25)[1], [0.75, 0.25])
    scene.play_clip(clip)
    for _ in range(5):
        scene.step(0.1)
    assert math.isclose(scene.time, 0.5)
    assert np.allclose(scene.factor("waves")[1], [0.5, 0.5])
    with pytest.raises(scm.Error):
        clip.add_key("waves", 0.5, 0, [1, 0])  # not after the last key


def test_record_and_replay_exactly():
    scene = two_models_sharing_a_factor()
    scene.add_oscillator("waves", period=1.0)
    recorded = scm.Clip()
    scene.record(recorded)
    states = []
    for _ in range(12):
        scene.step(1 / 24)
        states.append(scene.factor("waves")[1])
    scene.stop_recording()
    replay = two_models_sharing_a_factor()
    replay.play_clip(recorded)
    for s in states:
        replay.step(1 / 24)
        assert np.array_equal(replay.factor("waves")[1], s)


def test_behaviours_from_files_are_deterministic():
    def run():
        f = scm.File(EXAMPLES / "trapeze.json")
        sc = f.scene
        sc.set_placement("trapeze", 200, 60)  # the bar moves; the spring's anchor follows
        out = []
        for _ in range(60):
            sc.step(1 / 60)
            out.append(sc.mass(0)[0])
        return np.array(out)
    a, b = run(), run()
    assert np.array_equal(a, b)
    assert np.ptp(a[:, 0]) > 1  # the mass moved toward the anchor


def test_mass_spring_and_squash_built_in_python():
    scene = two_models_sharing_a_factor()
    scene.add_tug_point("bow", "boat", "bow")
    b = scene.add_mass_spring("bow", stiffness=30)
    pos, vel = scene.mass(b)
    assert np.allclose(pos, scene.tug_point_position("bow")) and np.allclose(vel, 0)
    scene.set_anchor(b, 10, 20)
    for _ in range(120):
        scene.step(1 / 60)
    assert scene.behavior_count == 1
    assert scene.tug_point_position("bow")[1] > 5  # pulled down toward y = 20
    shape = scm.Complex(["squash", "neutral", "stretch"],
                        [["squash", "neutral"], ["neutral", "stretch"]])
    ball = scm.Model(scm.Space([shape], names=["shape"]), ["sy"])
    ball.vertices = [[0.5], [1], [1.5]]
    s2 = scm.Scene()
    s2.add_factor("shape", shape)
    s2.add_model("ball", ball, ["shape"])
    s2.spec = "shape:neutral=1"
    s2.add_squash_stretch("ball", "shape", ground=100, ballistic=True, velocity=(0, 0))
    seen = []
    for _ in range(120):
        s2.step(1 / 60)
        seen.append(s2.eval("ball")[0])
    assert max(seen) > 1.05 and min(seen) < 0.95  # stretched falling, squashed landing
    with pytest.raises(scm.Error):
        s2.add_oscillator("shape", period=-1)


def test_file_round_trips(tmp_path):
    path = EXAMPLES / "walker.json"
    f = scm.File(path)
    text = f.dumps()
    assert scm.File.loads(text).dumps() == text  # saving a saved file: the same bytes
    f.scene.spec = "phase:p1=0.25,p2=0.75;gait:walk=1"
    f.save(tmp_path / "w.json")
    g = scm.File(tmp_path / "w.json")
    # The clip "stroll" plays on phase from time 0: at load it shows at once
    # (frame 0 does not jump), over the saved phase; the saved gait stays.
    assert g.scene.spec == "phase:p0=1;gait:walk=1"
    assert scm.File.loads(g.dumps()).scene.spec == g.scene.spec
    assert list(f.clips) == ["stroll"] and f.clip("stroll").duration == 12  # 3 cycles there, 3 back
    assert "walker" in repr(f)


def test_file_errors_name_the_place(tmp_path):
    with pytest.raises(scm.IOFailure, match="missing.json"):
        scm.File(tmp_path / "missing.json")
    with pytest.raises(scm.Error, match=r"bad.json:2:"):
        scm.File.loads('{"format": "scm-scene",\n "version": [}', name="bad.json")
    with pytest.raises(scm.Error, match="more than the limit 10"):
        scm.File(EXAMPLES / "arm.json", max_bytes=10)
    with pytest.raises(scm.UnknownName, match="nope"):
        scm.File(EXAMPLES / "walker.json").clip("nope")


def test_borrowed_scene_keeps_its_file_alive():
    import gc
    scene = scm.File(EXAMPLES / "arm.json").scene
    gc.collect()
    scene.tug("hand", [150, 200])
    assert len(scene.render()) > 0


def test_scene_errors():
    scene = two_models_sharing_a_factor()
    with pytest.raises(scm.UnknownName, match="wind"):
        scene.set_factor_weights("wind", [1, 0])
    with pytest.raises(scm.NotInComplex):
        scene.set_factor_weights("waves", [0.7, 0.7])
    with pytest.raises(scm.Error):
        scene.add_factor("waves", scene.factor_complex("mood"))  # duplicate name
    with pytest.raises(scm.Error):
        scene.step(0)
    with pytest.raises(scm.Error):
        scene.spec = "waves:gale=1"
    with pytest.raises(IndexError):
        scene.model(7)
    assert scene.factors == ("waves", "mood")


def test_a_playing_clip_outlives_its_python_objects():
    import gc
    source = scm.File(EXAMPLES / "walker.json")
    target = scm.File(EXAMPLES / "walker.json")
    target.scene.play_clip(source.clip("stroll"), loop=True)
    expected = source.clip("stroll").sample("phase", 0.5)[1]
    del source  # the scene holds its own reference to the clip
    gc.collect()
    for _ in range(5):
        target.scene.step(0.1)
    assert np.allclose(target.scene.factor("phase")[1], expected)
    with pytest.raises(scm.UnknownName, match="nowhere"):
        scm.Clip().key_count("nowhere")


def test_oscillators_and_clips_show_from_the_first_frame():
    doc = {"format": "scm-scene", "version": 1,
           "factors": [{"name": "ring", "symbols": ["a", "b", "c", "d"],
                        "simplices": [["a", "b"], ["b", "c"], ["c", "d"], ["d", "a"]],
                        "state": {"a": 1}}],
           "behaviors": [{"kind": "oscillator", "factor": "ring", "period": 4,
                          "phase": 0.375}]}
    f = scm.File.loads(json.dumps(doc))
    # 0.375 of the way round four edges: half way along the second, b - c.
    assert f.scene.spec == "ring:b=0.5,c=0.5"


def test_vertices_keyed_by_vertex():
    # The same S1 x S2 model written three ways: row-major, a list of
    # {"at": {factor: symbol}, "values"} in any order, and {"o,u": values}.
    doc = json.loads((EXAMPLES / "s1xs2.json").read_text())
    model = doc["models"][0]
    space = scm.File(EXAMPLES / "s1xs2.json").scene.model(0).space
    rows = model["vertices"]
    names = [space.vertex_symbols(v) for v in range(space.vertex_count)]
    factors = model["factors"]
    want = scm.File.loads(json.dumps(doc)).scene.model(0).vertices
    model["vertices"] = [{"at": dict(zip(factors, n)), "values": r}
                         for n, r in reversed(list(zip(names, rows)))]
    assert np.array_equal(scm.File.loads(json.dumps(doc)).scene.model(0).vertices, want)
    model["vertices"] = {",".join(n): r for n, r in zip(names, rows)}
    assert np.array_equal(scm.File.loads(json.dumps(doc)).scene.model(0).vertices, want)
    # A vertex left out, or given twice, is named.
    del model["vertices"]["p,v"]
    with pytest.raises(scm.InvalidArgument, match=r"vertex 'p,v' has no configuration"):
        scm.File.loads(json.dumps(doc))
    model["vertices"] = [{"at": dict(zip(factors, n)), "values": r} for n, r in zip(names, rows)]
    model["vertices"][3]["at"] = dict(zip(factors, names[0]))
    with pytest.raises(scm.InvalidArgument, match=r"vertices\[3\].*'o,u' is given twice, also "
                                                  r"at \[0\]"):
        scm.File.loads(json.dumps(doc))
    model["vertices"][3]["at"] = {factors[0]: "zz", factors[1]: "u"}
    with pytest.raises(scm.UnknownName, match="zz"):
        scm.File.loads(json.dumps(doc))


def test_clip_keys_by_symbol_and_the_default_state_as_written():
    # Keys can name their weights; the simplex is then the one that holds
    # them. A factor without a state starts at the first symbol of its first
    # simplex as written ("g", not the alphabetically first "e").
    doc = {"format": "scm-scene", "version": 1,
           "factors": [{"name": "chain", "symbols": ["e", "f", "g"],
                        "simplices": [["g", "f"], ["f", "e"]]}],
           "clips": [{"name": "c", "tracks": [{"factor": "chain", "keys": [
               {"time": 0, "weights": {"e": 0.9, "f": 0.1}},
               {"time": 1, "weights": {"f": 0.9, "e": 0.1}}]}]}]}
    f = scm.File.loads(json.dumps(doc))
    assert f.scene.spec == "chain:g=1"
    f.scene.play_clip(f.clip("c"), start=f.scene.time)
    f.scene.step(0.5)
    assert f.scene.spec == "chain:e=0.5,f=0.5"
    bad = json.loads(json.dumps(doc))
    bad["clips"][0]["tracks"][0]["keys"][0]["weights"] = {"e": 0.5, "g": 0.5}
    with pytest.raises(scm.Error, match=r"keys\[0\]\.weights.*no simplex"):
        scm.File.loads(json.dumps(bad))
    bad["clips"][0]["tracks"][0]["keys"][0]["weights"] = [0.5, 0.5]  # positional: needs simplex
    with pytest.raises(scm.InvalidArgument, match=r"keys\[0\].*simplex"):
        scm.File.loads(json.dumps(bad))


def test_sample_scenes_ship_with_the_package():
    import scm.examples
    assert {"arm", "s1xs2", "wheel", "walker", "trapeze", "cartoon"} <= set(scm.examples.names())
    for name in scm.examples.names():
        path = scm.examples.path(name)
        assert path.read_bytes() == (EXAMPLES / f"{name}.json").read_bytes()
        assert scm.File(path).scene.models  # loads, outside the repository too
    assert scm.examples.path("arm.json") == scm.examples.path("arm")
    with pytest.raises(KeyError, match="no sample scene named 'dragon'"):
        scm.examples.path("dragon")


def test_a_file_clip_plays_on_another_factor():
    doc = {"format": "scm-scene", "version": 1,
           "factors": [{"name": "a", "symbols": ["x", "y", "z"], "simplices": [["x", "y"], ["y", "z"]]},
                       {"name": "b", "symbols": ["p", "q", "r"], "simplices": [["p", "q"], ["q", "r"]]}],
           "clips": [{"name": "sweep", "tracks": [{"factor": "a", "keys": [
               {"time": 0, "weights": {"x": 1}}, {"time": 1, "weights": {"y": 1}}]}],
               "play": {"start": 0, "on": ["b"]}}]}
    f = scm.File.loads(json.dumps(doc))
    f.scene.step(0.5)
    assert f.scene.spec == "a:x=1;b:p=0.5,q=0.5"  # matched by structure, a stays
    doc["clips"][0]["play"]["symbols"] = [["r", "q", "p"]]  # x -> r, y -> q, z -> p
    f = scm.File.loads(json.dumps(doc))
    f.scene.step(0.5)
    assert f.scene.spec == "a:x=1;b:q=0.5,r=0.5"
    doc["clips"][0]["play"]["symbols"] = [["r", "q"]]
    with pytest.raises(scm.InvalidArgument, match=r"play\.symbols\[0\].*3 symbol names"):
        scm.File.loads(json.dumps(doc))
    doc["clips"][0]["play"] = {"on": ["nope"]}
    with pytest.raises(scm.Error, match="nope"):
        scm.File.loads(json.dumps(doc))


def test_zone_relative_values_keyed_by_corner():
    doc = json.loads((EXAMPLES / "wheel.json").read_text())
    hyst = doc["models"][0]["hysteresis"][0]  # zone [0, 0]: corners (L,G) (L,C) (R,G) (R,C)
    want = scm.File.loads(json.dumps(doc)).scene.model(0).zone_relative("theta", 0)[0]
    hyst["relative"] = {"R,C": 10.0, "L,G": 0, "R,G": 10.0, "L,C": 0}
    got = scm.File.loads(json.dumps(doc)).scene.model(0).zone_relative("theta", 0)[0]
    assert np.array_equal(got, want)
    del hyst["relative"]["L,C"]
    with pytest.raises(scm.InvalidArgument, match=r"hysteresis\[0\]\.relative.*'L,C' has no value"):
        scm.File.loads(json.dumps(doc))
    hyst["relative"]["L,A"] = 1
    with pytest.raises(scm.InvalidArgument, match="'L,A' is not a corner of this zone"):
        scm.File.loads(json.dumps(doc))


def _fingerprint(scene):
    """What moves, comparable: the state, every model's configuration and
    placement, the mass, the picture's points."""
    dl = scene.render()
    return (scene.spec, scene.time,
            [scene.eval(m).tobytes() for m in scene.models],
            [tuple(scene.placement(m)) for m in scene.models],
            scene.mass(0)[0].tobytes(), scene.mass(0)[1].tobytes(),
            [dl[i].points.tobytes() for i in range(len(dl))])


def test_clone_swings_like_its_source_and_apart_from_it():
    f = scm.File(EXAMPLES / "trapeze.json")
    source = f.scene
    bar = source.tug_points.index("bar")
    x, y = source.tug_point_position(bar)
    source.request_tug(bar, (x + 30, y))
    for _ in range(20):
        source.step(1 / 60)
    copy = source.clone()
    assert _fingerprint(copy) == _fingerprint(source)
    for _ in range(60):
        source.step(1 / 60)
        copy.step(1 / 60)
    assert _fingerprint(copy) == _fingerprint(source)
    x, y = copy.tug_point_position(bar)
    copy.tug(bar, (x - 50, y))
    before = _fingerprint(source)
    assert _fingerprint(copy) != before
    del f, source  # the clone outlives its source and the file
    for _ in range(10):
        copy.step(1 / 60)
    assert np.isfinite(copy.eval("guy")).all()


def test_clone_frees_everything():
    import gc
    gc.collect()
    base = scm.live_allocations()
    scene = scm.File(EXAMPLES / "trapeze.json").scene.clone()
    scene.step(1 / 60)
    gc.collect()  # the file is gone: the clone holds the models it shares
    assert scm.live_allocations() > base
    del scene
    gc.collect()
    assert scm.live_allocations() == base


def test_a_family_of_clones_moves_as_clones_of_their_own():
    source = scm.File(EXAMPLES / "trapeze.json").scene
    head = source.clone(share_scratch=True)
    family = [head] + [head.clone(share_scratch=True) for _ in range(3)]
    alone = [source.clone() for _ in range(4)]
    bar = source.tug_points.index("bar")
    for i, (a, b) in enumerate(zip(family, alone)):
        x, y = a.tug_point_position(bar)
        a.request_tug(bar, (x + 5 * i, y))
        b.request_tug(bar, (x + 5 * i, y))
    for _ in range(30):
        for a, b in zip(family, alone):
            a.step(1 / 60)
            b.step(1 / 60)
    for a, b in zip(family, alone):
        assert _fingerprint(a) == _fingerprint(b)
