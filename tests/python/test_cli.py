"""The scm command-line tool: every subcommand on the bundled examples, the
--json shapes, exit codes and one-line errors."""
import json
import math
import pathlib
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET

import pytest


def run(tool, *args, check=True):
    p = subprocess.run([tool, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"scm {' '.join(map(str, args))}: exit {p.returncode}: {p.stderr}")
    return p


@pytest.mark.parametrize("name", ["s1xs2", "arm", "wheel", "walker"])
def test_validate_examples(scm_tool, examples, name):
    p = run(scm_tool, "validate", examples / f"{name}.json")
    assert "valid" in p.stdout


def test_info_json(scm_tool, examples):
    doc = json.loads(run(scm_tool, "info", examples / "arm.json", "--json").stdout)
    assert set(doc) >= {"factors", "models", "tug_points", "clips", "behaviors"}
    assert doc["factors"][0] == {"name": "elbow", "symbols": ["e1", "e2", "e3"],
                                 "simplices": [["e1", "e2"], ["e2", "e3"]]}
    assert doc["models"][0]["factors"] == ["elbow", "shoulder"]
    assert doc["models"][0]["parameters"][:2] == ["shoulder", "elbow"]
    assert doc["tug_points"] == [{"name": "hand", "model": "arm"}]
    walker = json.loads(run(scm_tool, "info", examples / "walker.json", "--json").stdout)
    assert walker["models"][0]["modes"][0] == "non-conservative"
    assert walker["clips"][0]["name"] == "stroll"
    assert doc["models"][0]["attach"] is None and doc["draw_order"] == ["arm"]


def test_info_shows_attachments(scm_tool, examples):
    doc = json.loads(run(scm_tool, "info", examples / "cartoon.json", "--json").stdout)
    models = {m["name"]: m for m in doc["models"]}
    assert models["l_eye"]["attach"] == {"parent": "head", "frame": "face", "point": None,
                                         "parent_follows": False}
    assert models["l_hand"]["attach"]["parent"] == "l_forearm"
    assert models["torso"]["attach"] is None
    assert doc["draw_order"][:2] == ["legs", "torso"]
    text = run(scm_tool, "info", examples / "cartoon.json").stdout
    assert "model head rides on torso, frame neck\n" in text
    assert "model l_eye rides on head, frame face (the parent does not follow)" in text


def test_info_lists_behaviours(scm_tool, examples, tmp_path):
    doc = json.loads(run(scm_tool, "info", examples / "trapeze.json", "--json").stdout)
    assert doc["behaviors"] == [{"kind": "mass_spring", "name": "swing", "tug_point": "feet",
                                 "mass": 1, "stiffness": 30, "damping": 1, "viscosity": 0.3,
                                 "anchor": "hang"}]
    text = run(scm_tool, "info", examples / "trapeze.json").stdout
    assert "behaviour swing: mass_spring on tug point feet, anchor hang\n" in text
    bounce = run(scm_tool, "info", examples / "bounce.json").stdout
    assert ("behaviour ball: squash_stretch of model ball, factor ball_shape, ballistic\n"
            "behaviour block: squash_stretch of model block, factor block_shape, ballistic\n"
            in bounce)
    assert "behaviour waves: oscillator on factor waves, period 3 s\n" in run(
        scm_tool, "info", examples / "beach.json").stdout
    # Unnamed ones by their index; defaults said; a fixed anchor as numbers.
    scene = json.loads((examples / "trapeze.json").read_text())
    del scene["behaviors"][0]["name"]
    scene["behaviors"][0]["anchor"] = [10.5, -3]
    path = tmp_path / "unnamed.json"
    path.write_text(json.dumps(scene))
    assert "behaviour #0: mass_spring on tug point feet, anchor [10.5, -3]\n" in run(
        scm_tool, "info", path).stdout
    assert json.loads(run(scm_tool, "info", path, "--json").stdout)["behaviors"][0]["name"] is None
    del scene["behaviors"][0]["anchor"]
    path.write_text(json.dumps(scene))
    assert "anchor where the mass starts\n" in run(scm_tool, "info", path).stdout
    beach = json.loads((examples / "beach.json").read_text())
    del beach["behaviors"][0]["period"]
    path.write_text(json.dumps(beach))
    assert "behaviour waves: oscillator on factor waves, period 2 s\n" in run(
        scm_tool, "info", path).stdout
    # None at all: an empty list, and no line.
    arm = run(scm_tool, "info", examples / "arm.json")
    assert "behaviour" not in arm.stdout
    assert json.loads(run(scm_tool, "info", examples / "arm.json", "--json").stdout)[
        "behaviors"] == []


def test_eval_paper_state(scm_tool, examples):
    doc = json.loads(run(scm_tool, "eval", examples / "s1xs2.json", "--json").stdout)
    assert doc == {"models": {"point": {"x": 1.0, "y": 4 / 7}}}
    doc = json.loads(run(scm_tool, "eval", examples / "s1xs2.json", "--state",
                         "S1:q=1;S2:v=1", "--json").stdout)
    assert doc["models"]["point"] == {"x": 2.0, "y": 1.0}


def test_tug_json_and_spec(scm_tool, examples, tmp_path):
    out = tmp_path / "arm.png"
    doc = json.loads(run(scm_tool, "tug", examples / "arm.json", "--point", "hand", "--to",
                         "150,200", "--steps", "10", "--json", "-o", out).stdout)
    assert doc["residual"] < 1e-9
    assert doc["point"] == pytest.approx([150, 200], abs=1e-8)
    assert set(doc["state"]) == {"elbow", "shoulder"}
    for factor in doc["state"].values():
        assert sum(factor["weights"].values()) == pytest.approx(1)
        assert set(factor["weights"]) == set(factor["simplex"])
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = run(scm_tool, "tug", examples / "arm.json", "--point", "hand", "--to",
               "150,200").stdout
    spec = text.splitlines()[0]
    again = json.loads(run(scm_tool, "eval", examples / "arm.json", "--state", spec,
                           "--json").stdout)
    assert again["models"]["arm"]["elbow"] > 1  # the spec reads back


@pytest.mark.parametrize("ext", ["png", "svg", "pdf"])
def test_render_formats(scm_tool, examples, tmp_path, ext):
    out = tmp_path / f"wheel.{ext}"
    run(scm_tool, "render", examples / "wheel.json", "--size", "300x200", "-o", out)
    data = out.read_bytes()
    if ext == "png":
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
    elif ext == "svg":
        assert ET.fromstring(data).tag.endswith("svg")
    else:
        assert data.startswith(b"%PDF-")


def test_animate_frames_and_svg(scm_tool, examples, tmp_path):
    frames = tmp_path / "frames"
    run(scm_tool, "animate", examples / "walker.json", "--clip", "stroll", "--seconds", "1",
        "--fps", "6", "-o", frames)
    assert len(list(frames.glob("frame-*.png"))) == 6
    svg = tmp_path / "walk.svg"
    run(scm_tool, "animate", examples / "walker.json", "--clip", "stroll", "--seconds", "1",
        "--fps", "4", "-o", svg)
    root = ET.parse(svg).getroot()
    assert len(root.findall("{http://www.w3.org/2000/svg}g")) == 4
    run(scm_tool, "animate", examples / "walker.json", "--behaviors", "--seconds", "0.5",
        "--fps", "4", "-o", tmp_path / "b")


@pytest.mark.parametrize("args,code,fragment", [
    (["validate", "/nonexistent.json"], 3, "cannot open"),
    (["eval", "EX/s1xs2.json", "--state", "S1:o=0.5,r=0.5"], 1, "lie in no simplex"),
    (["eval", "EX/s1xs2.json", "--state", "S7:o=1"], 1, "no factor named 'S7'"),
    (["tug", "EX/arm.json", "--point", "foot", "--to", "1,2"], 1, "no tug point named 'foot'"),
    (["tug", "EX/arm.json", "--point", "hand"], 2, "--to"),
    (["render", "EX/arm.json", "-o", "x.gif"], 2, ".png, .svg or .pdf"),
    (["frobnicate", "EX/arm.json"], 2, "unknown command"),
    (["eval", "EX/arm.json", "--bogus"], 2, "unknown option"),
    (["eval"], 2, "no scene file given"),
    (["eval", "EX/arm.json", "EX/wheel.json"], 2, "unexpected argument"),
    (["render", "EX/arm.json", "--size", "big", "-o", "x.png"], 2, "--size takes WxH"),
    (["animate", "EX/walker.json", "--clip", "stroll", "--seconds", "0", "--fps", "4",
      "-o", "x.svg"], 2, "--seconds takes a duration"),
    (["animate", "EX/walker.json", "--clip", "stroll", "--seconds", "1", "--fps", "500",
      "-o", "x.svg"], 2, "--fps takes a frame rate"),
    (["animate", "EX/walker.json", "--seconds", "1", "--fps", "4", "-o", "x.svg"], 2,
     "animate needs (--clip NAME | --behaviors)"),
    (["animate", "EX/walker.json", "--clip", "amble", "--seconds", "1", "--fps", "4",
      "-o", "x.svg"], 1, "amble"),
])
def test_errors(scm_tool, examples, tmp_path, args, code, fragment):
    args = [a.replace("EX", str(examples)) for a in args]
    p = run(scm_tool, *args, check=False)
    assert p.returncode == code
    assert fragment in p.stderr
    assert p.stderr.count("\n") >= 1


def test_no_command_is_usage(scm_tool):
    p = run(scm_tool, check=False)
    assert p.returncode == 2 and "no command" in p.stderr


def test_text_outputs(scm_tool, examples):
    """Without --json: eval prints MODEL.PARAM = value, info lists clips."""
    out = run(scm_tool, "eval", examples / "walker.json").stdout
    assert any(line.startswith("walker.head = ") for line in out.splitlines())
    info = run(scm_tool, "info", examples / "walker.json").stdout
    assert "clip stroll: " in info


def test_validate_warns_of_symmetric_differences(scm_tool, examples, tmp_path):
    """docs/format.md: a symmetric part of a zone's differences is warned
    of, naming the model, the parameter and the two corners; the file is
    still valid."""
    doc = json.loads((examples / "walker.json").read_text())
    entry = doc["models"][0]["hysteresis"][0]
    entry["differences"][2][0] = 15.0  # dx(v2, v0) = dx(v0, v2): symmetric
    path = tmp_path / "symmetric.json"
    path.write_text(json.dumps(doc))
    p = run(scm_tool, "validate", path)
    assert "warning: model 'walker', parameter 'X'" in p.stderr
    assert "(p0, walk)" in p.stderr and "(p1, walk)" in p.stderr


def test_tug_iteration_limit_is_said(scm_tool, examples):
    p = run(scm_tool, "tug", examples / "arm.json", "--point", "hand", "--to", "150,200",
            "--steps", "1", "--max-iterations", "1", "--json", check=False)
    assert json.loads(p.stdout)["stop"] == "iteration_limit"
    p = run(scm_tool, "tug", examples / "arm.json", "--point", "hand", "--to", "150,200",
            "--steps", "1", "--max-iterations", "1")
    assert "stopped short: the last move hit the iteration limit" in p.stdout


def test_invalid_file_one_line(scm_tool, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "scm-scene", "version": 1, "factors": [{"name": "S"}]}\n')
    p = run(scm_tool, "validate", bad, check=False)
    assert p.returncode == 1
    assert p.stderr.strip().count("\n") == 0
    assert "bad.json:1:" in p.stderr and "factors[0]" in p.stderr


def test_help(scm_tool):
    p = run(scm_tool, "--help")
    for command in ["validate", "info", "eval", "render", "tug", "animate"]:
        assert command in p.stdout
    assert run(scm_tool, "tug", "--help").returncode == 0


def test_tug_reports_why_it_stopped(scm_tool, examples):
    doc = json.loads(run(scm_tool, "tug", examples / "arm.json", "--point", "hand", "--to",
                         "150,200", "--json").stdout)
    assert doc["stop"] == "converged" and doc["residual"] < 1e-9
    assert doc["steps"] >= 1 and doc["zones_entered"] >= 0 and doc["moves"] == 20
    assert doc["restarts"] >= 0
    assert doc["stationarity"] == 0
    # Out of the arm's reach: a local optimum, said in JSON and in text.
    far = json.loads(run(scm_tool, "tug", examples / "arm.json", "--point", "hand", "--to",
                         "1500,200", "--json").stdout)
    assert far["stop"] == "stalled" and far["residual"] > 1000
    assert 0 <= far["stationarity"] <= 1e-7
    text = run(scm_tool, "tug", examples / "arm.json", "--point", "hand", "--to",
               "1500,200").stdout
    assert "stopped short: a local optimum" in text
    # One step inside a zone per call: the limit is said, and how to raise it.
    capped = run(scm_tool, "tug", examples / "arm.json", "--point", "hand", "--to",
                 "150,200", "--steps", "1", "--max-iterations", "1").stdout
    assert "stopped short: the last move hit the iteration limit" in capped
    assert "--max-iterations" in run(scm_tool, "--help").stdout
    assert "--steps" in run(scm_tool, "--help").stdout


@pytest.mark.parametrize("args,fragment", [
    (["--to", "1,2,3"], "--to takes X,Y (two numbers), e.g. 120,40, got '1,2,3'"),
    (["--to", "1,2xyz"], "got '1,2xyz'"),
    (["--to", "inf,2"], "--to takes finite numbers, got 'inf,2'"),
    (["--to", "1,2", "--steps", "3x"], "--steps takes a whole number from 1 to 100000, got '3x'"),
    (["--to", "1,2", "--steps", "2.9"], "got '2.9'"),
    (["--to", "1,2", "--steps", "0"], "got '0'"),
    (["--to", "1,2", "--max-iterations", "many"], "--max-iterations takes a whole number"),
    (["--to", "1,2", "--state", "elbow:e1=1;elbow:e2=1"], "factor 'elbow' is named twice"),
    (["--to", "1,2", "--state", "elbow:e1=0.5,e1=0.5"], "symbol 'e1' is named twice"),
])
def test_tug_arguments_are_strict(scm_tool, examples, args, fragment):
    p = run(scm_tool, "tug", examples / "arm.json", "--point", "hand", *args, check=False)
    assert p.returncode == 2
    assert fragment in p.stderr
    assert p.stderr.count("\n") == 1  # one line, not the usage text


def test_tug_overflow_is_named(scm_tool, examples):
    p = run(scm_tool, "tug", examples / "arm.json", "--point", "hand", "--to", "1e308,-1e308",
            check=False)
    assert p.returncode == 1
    assert "overflow" in p.stderr and "nan" not in p.stderr


def test_pipes_and_folders_are_refused_not_waited_for(scm_tool, tmp_path):
    # A FIFO nobody writes to would block the loader forever; a directory
    # has no size. Both are refused at once (exit 3), naming the path.
    import os
    fifo = tmp_path / "scene.json"
    os.mkfifo(fifo)
    for path in (fifo, tmp_path):
        p = subprocess.run([scm_tool, "validate", str(path)], capture_output=True, text=True,
                           timeout=20)
        assert p.returncode == 3
        assert "is not a regular file" in p.stderr and str(path) in p.stderr


def test_failed_writes_touch_nothing(scm_tool, examples, tmp_path):
    import os
    import stat
    # A link to a full device: the write fails, the link stays.
    full = tmp_path / "full.png"
    os.symlink("/dev/full", full)
    p = run(scm_tool, "render", examples / "arm.json", "-o", full, check=False)
    assert p.returncode != 0 and "full.png" in p.stderr
    assert os.path.islink(full) and os.readlink(full) == "/dev/full"
    # A good write replaces the file whole, keeping its permissions, and
    # writes through a link to its target; no temporary is left behind.
    out = tmp_path / "arm.png"
    out.write_bytes(b"old")
    os.chmod(out, 0o640)
    run(scm_tool, "render", examples / "arm.json", "-o", out)
    assert out.read_bytes().startswith(b"\x89PNG")
    assert stat.S_IMODE(os.stat(out).st_mode) == 0o640
    link = tmp_path / "link.png"
    os.symlink(out.name, link)
    run(scm_tool, "render", examples / "wheel.json", "-o", link)
    assert os.path.islink(link) and out.read_bytes().startswith(b"\x89PNG")
    assert sorted(os.listdir(tmp_path)) == ["arm.png", "full.png", "link.png"]


def test_animations_write_through_links_as_pictures_do(scm_tool, examples, tmp_path):
    # An animated SVG replaces the file a link points to, whole; the link
    # stays (it was replaced by a file, and a link to a device was lost),
    # and so do the file's permissions.
    import os
    import stat
    real = tmp_path / "real.svg"
    real.write_text("old")
    os.chmod(real, 0o640)
    link = tmp_path / "link.svg"
    os.symlink(real.name, link)
    run(scm_tool, "animate", examples / "walker.json", "--clip", "stroll", "--seconds", "0.5",
        "--fps", "4", "-o", link)
    assert os.path.islink(link) and os.readlink(link) == real.name
    assert real.read_text().count("<g visibility") == 2
    assert stat.S_IMODE(os.stat(real).st_mode) == 0o640
    full = tmp_path / "full.svg"
    os.symlink("/dev/full", full)
    p = run(scm_tool, "tug", examples / "fern.json", "--point", "tip", "--to", "40,-170",
            "--steps", "2", "--animate", full, check=False)
    assert p.returncode == 3 and "writing " in p.stderr and "full.svg" in p.stderr
    assert os.path.islink(full) and os.readlink(full) == "/dev/full"
    assert sorted(os.listdir(tmp_path)) == ["full.svg", "link.svg", "real.svg"]


def test_animate_fits_the_whole_animation_loops_and_caps(scm_tool, examples, tmp_path):
    # One view for every frame: the walker walks right, and its last frame
    # still sits inside the picture (the first frame's view lost it).
    import os
    import numpy as np
    from PIL import Image
    frames = tmp_path / "walk"
    p = run(scm_tool, "animate", examples / "walker.json", "--clip", "stroll", "--seconds",
            "2", "--fps", "12", "--size", "200x120", "-o", frames)
    assert "24 frames" in p.stdout and "the clip loops" in p.stdout
    for png in sorted(frames.glob("frame-*.png")):
        ink = np.argwhere(np.asarray(Image.open(png).convert("L")) < 250)
        assert ink.size and ink[:, 1].max() < 199 and ink[:, 1].min() > 0, png.name
    once = run(scm_tool, "animate", examples / "walker.json", "--clip", "stroll", "--no-loop",
               "--seconds", "0.5", "--fps", "4", "-o", tmp_path / "once.svg")
    assert "the clip once" in once.stdout
    assert 'begin="0s"' in (tmp_path / "once.svg").read_text()
    # Far too many frames: refused in one line before anything is written.
    p = run(scm_tool, "animate", examples / "walker.json", "--clip", "stroll", "--seconds",
            "3600", "--fps", "240", "-o", tmp_path / "huge", check=False)
    assert p.returncode == 2 and "more than 100000 frames" in p.stderr
    assert p.stderr.count("\n") == 1 and not (tmp_path / "huge").exists()
    # A failure half way leaves no half-written folder behind.
    blocked = tmp_path / "blocked"
    p = run(scm_tool, "animate", examples / "walker.json", "--clip", "nosuch", "--seconds",
            "1", "--fps", "4", "-o", blocked, check=False)
    assert p.returncode == 1 and not blocked.exists()
    assert sorted(os.listdir(tmp_path)) == ["once.svg", "walk"]


def test_readme_program_is_the_example_and_says_what_it_shows(scm_tool, examples, tmp_path):
    # The README's C block is examples/hello.c, whole; the error its comment
    # shows is the one it prints.
    import pathlib
    root = examples.parent
    hello = (examples / "hello.c").read_text()
    assert f"```c\n{hello}```" in (root / "README.md").read_text()
    exe = pathlib.Path(scm_tool).parents[2] / "examples" / "scm-example-hello"
    p = subprocess.run([exe, "arm.json"], cwd=tmp_path, capture_output=True, text=True)
    said = "scm_file_load: cannot open 'arm.json': ENOENT: no such file or directory"
    assert p.returncode == 1 and p.stderr == said + "\n"
    assert f"/* {said} */" in hello
    ok = subprocess.run([exe, examples / "arm.json"], capture_output=True, text=True)
    assert ok.returncode == 0 and "(reached)" in ok.stdout


@pytest.mark.parametrize("scene", ["arm.json", "wheel.json", "trapeze.json", "walker.json"])
def test_a_host_without_cairo_draws_what_cairo_draws(scm_tool, examples, tmp_path, scene):
    # examples/raster_host.c reads the display list and draws it itself
    # (flattened curves, scanline fills, strokes): its ink covers cairo's.
    import pathlib
    import numpy as np
    from PIL import Image
    build = pathlib.Path(scm_tool).parents[2]
    ppm = tmp_path / "host.ppm"
    subprocess.run([build / "examples" / "scm-example-raster-host", examples / scene, ppm,
                    "256", "256"], check=True)
    ours = np.asarray(Image.open(ppm).convert("L")) < 250
    png = tmp_path / "cairo.png"  # the same fit as the host's
    run(scm_tool, "render", examples / scene, "--size", "256x256", "-o", png)
    theirs = np.asarray(Image.open(png).convert("L")) < 250
    overlap = (ours & theirs).sum() / max((ours | theirs).sum(), 1)
    assert ours.sum() > 100 and overlap > 0.85, overlap


def test_the_drag_picture_marks_target_and_point(scm_tool, examples, tmp_path):
    # README's first command: the picture shows the drag (a red cross at the
    # target, a blue ring where the point ended), fitted to all of it.
    import numpy as np
    from PIL import Image
    for to, reached in (("150,200", True), ("1500,200", False)):
        out = tmp_path / "drag.png"
        run(scm_tool, "tug", examples / "arm.json", "--point", "hand", "--to", to, "-o", out)
        rgb = np.asarray(Image.open(out).convert("RGB")).astype(int)
        red = (rgb[..., 0] > 180) & (rgb[..., 1] < 80) & (rgb[..., 2] < 80)
        blue = (rgb[..., 2] > 180) & (rgb[..., 0] < 80) & (rgb[..., 1] < 120)
        assert red.sum() > 5 and blue.sum() > 5, to
        ry, rx = np.argwhere(red).mean(0)
        by, bx = np.argwhere(blue).mean(0)
        assert (np.hypot(rx - bx, ry - by) < 10) == reached, to


NESTED = pathlib.Path(__file__).parent / "data" / "nested_tug.json"


def nested_points(p):
    """nested_tug.json's two tug points for its model's parameter p, from
    the paper's map written out: "end" lies two graphics down (on a rubber
    sheet of the middle graphic, p bound through both instances), "tip" on
    a model riding a rubber sheet of the first; the model placed turned by
    0.9 and moved by (100, 50). A rubber sheet's axis and stretch are in
    its picture's coordinates, which the placement then turns."""
    def rot(a, x, y):
        return (math.cos(a) * x - math.sin(a) * y, math.sin(a) * x + math.cos(a) * y)

    def sheet(angle, stretch, x, y):  # R(angle) diag(stretch, 1) R(-angle)
        u, v = rot(-angle, x, y)
        return rot(angle, stretch * u, v)

    def placed(x, y):
        x, y = rot(0.9, x, y)
        return (x + 100, y + 50)

    ox, oy = rot(0.2, 20, 0)  # the middle sheet's origin, in the turned frame
    dx, dy = sheet(0.3, p, p, 5)
    end = placed(ox + dx, oy + dy)
    dx, dy = sheet(0.4, p, 1, 0)
    tip = placed(30 + dx, 0 + dy)
    return {"end": end, "tip": tip}


def spec_of(state):
    return ";".join(f"{f}:" + ",".join(f"{s}={w!r}" for s, w in v["weights"].items())
                    for f, v in state.items())


def drawn_ends(svg):
    """The end of each stroked line in an SVG the tool rendered, by colour."""
    text = svg.read_text()
    ends = {}
    for colour, d in re.findall(r'stroke:rgb\(([^)]*)\)[^>]*d="([^"]*)"', text):
        numbers = [float(x) for x in re.findall(r"-?[0-9.]+", d)]
        ends[colour] = tuple(numbers[-2:])
    return ends


@pytest.mark.parametrize("point,colour", [("end", "100%,0%,0%"), ("tip", "0%,100%,0%")])
@pytest.mark.parametrize("reachable", [True, False])
def test_tug_ends_where_the_point_is_drawn(scm_tool, tmp_path, point, colour, reachable):
    """`scm tug --json` reports the point where the scene puts it at the
    state it reports: the paper's map at that state and the rendered
    picture agree with it, whether the tug converged (a goal the point
    reaches at a = 0.2) or stopped short (a goal off its curve). They did
    not when the tug's chain composed a rubber sheet under a turned
    placement otherwise than the picture: the tug stopped on a point not
    drawn."""
    goal = nested_points(0.2 * 1 + 0.8 * 4)[point]
    if not reachable:
        goal = (goal[0] + 15, goal[1] - 10)
    doc = json.loads(run(scm_tool, "tug", NESTED, "--point", point, "--to",
                         f"{goal[0]!r},{goal[1]!r}", "--steps", "4", "--json").stdout)
    if reachable:
        assert doc["stop"] == "converged"
        assert doc["residual"] < 1e-9
        assert doc["point"] == pytest.approx(goal, abs=1e-8)
    else:
        assert doc["stop"] == "stalled"
    assert math.dist(doc["point"], goal) == pytest.approx(doc["residual"], abs=1e-9)
    spec = spec_of(doc["state"])
    models = json.loads(run(scm_tool, "eval", NESTED, "--state", spec, "--json").stdout)
    want = nested_points(models["models"]["arm"]["p"])[point]
    assert doc["point"] == pytest.approx(want, abs=1e-9)
    svg = tmp_path / "drawn.svg"
    run(scm_tool, "render", NESTED, "--state", spec, "--no-fit", "--size", "200x200", "-o", svg)
    drawn = drawn_ends(svg)[colour]
    assert drawn == pytest.approx(doc["point"], abs=0.01)  # SVG keeps 1/256


def test_tug_animates_the_drag(scm_tool, examples, tmp_path):
    p = run(scm_tool, "tug", examples / "fern.json", "--point", "tip", "--to", "40,-170",
            "--steps", "12", "--animate", tmp_path / "drag.svg")
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("13 frames written to")
    assert "growth:" in p.stdout and "residual" in p.stdout  # where the state went
    svg = (tmp_path / "drag.svg").read_text()
    assert svg.count("<g visibility") == 13 and 'begin="0s;all.end"' in svg
    p = run(scm_tool, "tug", examples / "fern.json", "--point", "tip", "--to", "40,-170",
            "--steps", "4", "--animate", tmp_path / "frames", "--json")
    assert p.returncode == 0 and json.loads(p.stdout)["stop"] == "converged"
    assert len(list((tmp_path / "frames").glob("frame-*.png"))) == 5
    p = run(scm_tool, "tug", examples / "fern.json", "--point", "tip", "--to", "40,-170",
            "--animate", tmp_path / "no" / "such" / "drag.svg", check=False)
    assert p.returncode == 3 and "cannot write" in p.stderr


def test_video_needs_ffmpeg_or_says_so(scm_tool, examples, tmp_path):
    out = tmp_path / "walk.mp4"
    p = run(scm_tool, "animate", examples / "walker.json", "--clip", "stroll", "--seconds",
            "0.5", "--fps", "4", "--size", "80x60", "-o", out, check=False)
    if shutil.which("ffmpeg") is None:
        assert p.returncode == 1 and "needs ffmpeg" in p.stderr and not out.exists()
    else:
        assert p.returncode == 0 and out.stat().st_size > 0


def test_one_frame_is_said_in_the_singular(scm_tool, examples, tmp_path):
    p = run(scm_tool, "animate", examples / "walker.json", "--clip", "stroll", "--seconds",
            "0.25", "--fps", "4", "--size", "40x30", "-o", tmp_path / "one.svg")
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("1 frame written to ")
    assert (tmp_path / "one.svg").read_text().count("<g visibility") == 1
