"""scm-play, the kiosk player: frames to PNG files or raw RGBA on stdout,
scripted input, the attract mode, and a clean stop on SIGTERM."""
import pathlib
import signal
import subprocess
import time

import pytest


@pytest.fixture(scope="session")
def player(scm_tool):
    return str(pathlib.Path(scm_tool).with_name("scm-play"))


def test_png_frames_with_a_script(player, examples, tmp_path):
    p = subprocess.run([player, examples / "trapeze.json", "--script",
                        examples / "trapeze.script", "--seconds", "2", "--fps", "15",
                        "--frames", tmp_path / "f"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert len(list((tmp_path / "f").glob("frame-*.png"))) == 30
    assert "30 frames" in p.stderr and "frames per second" in p.stderr


def test_raw_frames_attract_mode(player, examples):
    p = subprocess.run([player, examples / "arm.json", "--seconds", "1", "--fps", "10",
                        "--raw", "--size", "32x24"], capture_output=True)
    assert p.returncode == 0
    assert len(p.stdout) == 10 * 32 * 24 * 4
    first, last = p.stdout[:32 * 24 * 4], p.stdout[-32 * 24 * 4:]
    assert first != last  # the attract mode moved the arm


def test_script_errors(player, examples, tmp_path):
    bad = tmp_path / "bad.script"
    bad.write_text("0.5 tug elbow 1 2\n")
    p = subprocess.run([player, examples / "arm.json", "--script", bad], capture_output=True,
                       text=True)
    assert p.returncode == 1 and "bad.script:1: no tug point named 'elbow'" in p.stderr
    p = subprocess.run([player, examples / "arm.json", "--fps", "0"], capture_output=True,
                       text=True)
    assert p.returncode == 2


def lines(text):
    return [x for x in text.splitlines() if x.strip()]


@pytest.mark.parametrize("line, says", [
    ("0 place trapeze 100 60", "place needs 'TIME place MODEL X Y ANGLE': ANGLE missing"),
    ("0 tug hang 1 2 3", "tug takes 'TIME tug POINT X Y': '3' is one field too many"),
    ("0 tug hang 1e308 -1e308", "X 1e308 is beyond 1e+09"),
    ("0 tug hang one 2", "X 'one' is not a number"),
    ("0 place nobody 1 2 0", "no model named 'nobody'"),
    ("0 anchor 7 1 2", "no behaviour named '7' (nor one of index 7)"),
    ("0 move trapeze 1 2 0 0", "move's SECONDS 0 must be > 0"),
    ("0 jump trapeze 1 2", "unknown event 'jump'"),
    ("x tug hang 1 2", "TIME 'x' is not a number"),
    ("0 tug " + "h" * 300, "the line is longer than the limit"),
])
def test_each_script_error_names_its_culprit(player, examples, tmp_path, line, says):
    bad = tmp_path / "bad.script"
    bad.write_text("# first\n" + line + "\n")
    p = subprocess.run([player, examples / "trapeze.json", "--script", bad],
                       capture_output=True, text=True)
    assert p.returncode == 1
    assert lines(p.stderr) == [f"scm-play: {bad}:2: {says}"] or \
        (says in p.stderr and len(lines(p.stderr)) == 1), p.stderr


def test_a_script_must_end(player, examples):
    # /dev/zero never ends (it ran until killed): a device is refused at once.
    p = subprocess.run([player, examples / "trapeze.json", "--script", "/dev/zero"],
                       capture_output=True, text=True, timeout=20)
    assert p.returncode == 1
    assert lines(p.stderr) == ["scm-play: script /dev/zero is not a regular file or a pipe"]


@pytest.mark.parametrize("args, says", [
    ([], "usage: scm-play FILE"),
    (["--fps", "0"], "--fps 0 is not in [1, 240]"),
    (["--fps"], "--fps needs a value"),
    (["--seconds", "ten"], "--seconds 'ten' is not a number"),
    (["--size", "3"], "--size '3' is not WxH"),
    (["--view", "pan"], "--view 'pan' is not fixed or refit"),
    (["--bogus"], "unknown option '--bogus'"),
    (["--raw", "--frames", "d"], "--frames and --raw cannot both be given"),
    (["EX", "EX"], "a second FILE"),
])
def test_each_bad_argument_is_named(player, examples, args, says):
    args = [str(examples / "arm.json") if a == "EX" else a for a in args]
    if args and args[0] != str(examples / "arm.json") and args != []:
        args = [str(examples / "arm.json")] + args
    p = subprocess.run([player] + args, capture_output=True, text=True)
    assert p.returncode == 2 and says in p.stderr, p.stderr
    assert "frames per second" not in p.stderr


def test_a_failed_event_is_skipped_and_the_run_goes_on(player, examples, tmp_path):
    # The beach's "waves" is an oscillator: its anchor cannot move. The
    # event is said and skipped; the later one still runs; exit 4 says so.
    script = tmp_path / "run.script"
    script.write_text("0.2 anchor waves 1 2\n0.5 tug tide 100 100\n")
    p = subprocess.run([player, examples / "beach.json", "--script", script, "--seconds",
                        "1", "--fps", "10", "--raw", "--size", "16x16"], capture_output=True)
    err = p.stderr.decode()
    assert p.returncode == 4, err
    assert "script line 1 (anchor waves): skipped:" in err and "not a mass-spring" in err
    assert len(p.stdout) == 10 * 16 * 16 * 4  # every frame was still made
    assert "1 problems" in err


def test_a_failed_write_says_only_why(player, examples, tmp_path):
    # A file where the folder should be: one line, no frames-per-second.
    (tmp_path / "f").write_text("in the way")
    p = subprocess.run([player, examples / "arm.json", "--seconds", "1", "--frames",
                        tmp_path / "f"], capture_output=True, text=True)
    assert p.returncode == 3 and len(lines(p.stderr)) == 1, p.stderr
    assert "frames per second" not in p.stderr
    p = subprocess.run([player, examples / "arm.json", "--seconds", "1", "--raw"],
                       stdout=open("/dev/full", "wb"), stderr=subprocess.PIPE, text=True)
    assert p.returncode == 3 and lines(p.stderr) == [
        "scm-play: cannot write a frame to stdout: No space left on device"], p.stderr


def test_frames_folder_holds_only_this_runs_frames(player, examples, tmp_path):
    out = tmp_path / "f"
    run = [player, examples / "arm.json", "--fps", "10", "--size", "16x16", "--frames", out]
    assert subprocess.run(run + ["--seconds", "2"], capture_output=True).returncode == 0
    # What a SIGKILL during a write leaves behind, and a stranger's file.
    (out / "frame-00003.png.tmp-999-1").write_bytes(b"half a frame")
    (out / "notes.txt").write_text("mine")
    p = subprocess.run(run + ["--seconds", "1"], capture_output=True, text=True)
    assert p.returncode == 1
    assert "holds 20 frames of an earlier run; --overwrite replaces them" in p.stderr
    p = subprocess.run(run + ["--seconds", "1", "--overwrite"], capture_output=True,
                       text=True)
    assert p.returncode == 0, p.stderr
    assert "removed 20 earlier frames and 1 temporaries" in p.stderr
    names = sorted(x.name for x in out.iterdir())
    assert names == [f"frame-{i:05d}.png" for i in range(10)] + ["notes.txt"]


def test_a_move_eases_the_placement(player, examples, tmp_path):
    # The trapeze script's moves glide over their seconds: the rig's left
    # edge (the ceiling beam) moves a little each frame, not in one jump.
    import numpy as np
    script = tmp_path / "move.script"
    script.write_text("0 move trapeze 220 60 0 1\n")
    p = subprocess.run([player, examples / "trapeze.json", "--script", script, "--seconds",
                        "1.2", "--fps", "10", "--raw", "--size", "160x120"],
                       capture_output=True)
    assert p.returncode == 0, p.stderr
    frames = np.frombuffer(p.stdout, np.uint8).reshape(12, 120, 160, 4)
    lefts = [np.argwhere((f[:, :, :3] < 200).any(axis=2))[:, 1].min() for f in frames]
    steps = np.diff(lefts)
    assert lefts[-1] > lefts[0] + 20                 # it went right
    assert steps.max() <= 0.3 * (lefts[-1] - lefts[0])  # in no single jump
    assert (steps > 0).sum() >= 5


KIOSK = ["arm.json", "wheel.json", "walker.json", "trapeze.json", "bounce.json",
         "beach.json", "cartoon.json", "fern.json"]


@pytest.mark.parametrize("scene", KIOSK)
def test_kiosk_samples_stay_in_the_frame_for_ten_minutes(player, examples, scene):
    # Ten simulated minutes in attract mode: scm-play checks every frame's
    # display-list bounds against the view and says when the picture leaves.
    p = subprocess.run([player, examples / scene, "--seconds", "600", "--fps", "5"],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "3000 frames" in p.stderr
    assert "frame" in p.stderr and "leaves the frame" not in p.stderr, p.stderr
    assert "not wholly in the frame" not in p.stderr


def test_a_wandering_scene_is_said_or_followed(player, examples, tmp_path):
    # A ball thrown sideways with no walls rolls off: the fixed view says
    # when it leaves; --view refit follows it and every frame shows it.
    import json
    import numpy as np
    from PIL import Image
    scene = json.loads((examples / "bounce.json").read_text())
    scene["behaviors"][0]["velocity"] = [110, 0]
    path = tmp_path / "roll.json"
    path.write_text(json.dumps(scene))
    p = subprocess.run([player, path, "--seconds", "30", "--fps", "5"], capture_output=True,
                       text=True)
    assert p.returncode == 0
    assert "the picture leaves the frame (--view refit follows it)" in p.stderr
    assert "not wholly in the frame in" in p.stderr
    p = subprocess.run([player, path, "--seconds", "30", "--fps", "5", "--view", "refit",
                        "--size", "80x60", "--frames", tmp_path / "f"],
                       capture_output=True, text=True)
    assert p.returncode == 0 and "the view was refitted" in p.stderr, p.stderr
    assert "leaves the frame" not in p.stderr
    for png in sorted((tmp_path / "f").glob("frame-*.png")):
        ink = np.asarray(Image.open(png).convert("L")) < 250
        assert ink.any(), png.name


def test_stops_cleanly_on_sigterm(player, examples):
    p = subprocess.Popen([player, examples / "trapeze.json", "--seconds", "86400", "--fps",
                          "240", "--raw", "--size", "8x8"], stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)
    time.sleep(0.5)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=10)
    assert p.returncode == 128 + signal.SIGTERM  # a script can tell it from a normal end
    assert "stopped by a signal" in err


def test_help_script_order_pipes_and_pacing(player, examples, tmp_path):
    h = subprocess.run([player, "--help"], capture_output=True, text=True)
    assert h.returncode == 0
    for words in ("--realtime", "T tug POINT X Y", "attract mode", "--raw", "Exit codes"):
        assert words in h.stdout
    # Times going backwards are refused with the line.
    bad = tmp_path / "back.script"
    bad.write_text("1.0 tug hand 1 2\n# a comment\n0.5 tug hand 3 4\n")
    p = subprocess.run([player, examples / "arm.json", "--script", bad], capture_output=True,
                       text=True)
    assert p.returncode == 1 and "back.script:3: time 0.5 is before" in p.stderr
    # A reader that stops reading ends the run cleanly, saying so.
    p = subprocess.run(f"'{player}' '{examples / 'arm.json'}' --raw --size 16x16 --seconds 60 "
                       f"| head -c 4096 >/dev/null", shell=True, capture_output=True, text=True,
                       timeout=60)
    assert p.returncode == 0 and "the reader closed stdout" in p.stderr
    # --realtime paces the frames: half a second of frames takes that long.
    start = time.monotonic()
    p = subprocess.run([player, examples / "arm.json", "--seconds", "0.5", "--fps", "10",
                        "--realtime"], capture_output=True, text=True)
    assert p.returncode == 0 and time.monotonic() - start >= 0.4


def test_script_tugs_ease_along_the_way(player, examples, tmp_path):
    # One tug event: the hand glides there over half a second, frame by
    # frame, instead of the arm snapping at once.
    script = tmp_path / "glide.script"
    script.write_text("0 tug hand 150 200\n")
    p = subprocess.run([player, examples / "arm.json", "--script", script, "--seconds",
                        "1", "--fps", "10", "--raw", "--size", "32x32"], capture_output=True)
    assert p.returncode == 0
    frame = 32 * 32 * 4
    frames = [p.stdout[i * frame:(i + 1) * frame] for i in range(10)]
    changes = sum(a != b for a, b in zip(frames, frames[1:]))
    assert changes >= 3  # it moved over several frames, not once


@pytest.mark.parametrize("scene", ["arm.json", "wheel.json", "walker.json", "trapeze.json"])
def test_the_figure_stays_in_view(player, examples, tmp_path, scene):
    # One view for the run, fitted to a dry run of its first seconds: the
    # walker walking and the trapeze swinging stay inside every frame.
    import numpy as np
    from PIL import Image
    p = subprocess.run([player, examples / scene, "--seconds", "8", "--fps", "5", "--size",
                        "160x120", "--frames", tmp_path / "f"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    for png in sorted((tmp_path / "f").glob("frame-*.png")):
        ink = np.asarray(Image.open(png).convert("L")) < 250
        assert ink.any(), png.name
        assert not (ink[0].any() or ink[-1].any() or ink[:, 0].any() or ink[:, -1].any()), \
            png.name


@pytest.mark.parametrize("scene", ["arm.json", "beach.json", "cartoon.json", "trapeze.json"])
def test_mesh_frames_match_cairos(player, examples, scene):
    # --draw mesh is how a build without cairo draws --raw frames (the
    # triangle mesh, rasterised by the player): the same picture as
    # cairo's, less the anti-aliasing of edges.
    import numpy as np
    frames = []
    for draw in ("cairo", "mesh"):
        p = subprocess.run([player, examples / scene, "--seconds", "0.5", "--fps", "4",
                            "--raw", "--size", "320x240", "--draw", draw],
                           capture_output=True)
        assert p.returncode == 0, p.stderr
        frames.append(np.frombuffer(p.stdout, np.uint8).reshape(2, 240, 320, 4).astype(int))
    assert (frames[1][..., :3] < 200).any()   # it drew something
    # Blocks of 8 x 8 pixels: anti-aliased edges average out, a missing or
    # misplaced shape does not.
    blocks = [f.reshape(2, 30, 8, 40, 8, 4).mean(axis=(2, 4)) for f in frames]
    diff = np.abs(blocks[0] - blocks[1])
    assert diff.mean() < 1.5 and diff.max() < 48, (diff.mean(), diff.max())
    p = subprocess.run([player, examples / scene, "--frames", "x", "--draw", "mesh"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "--draw mesh is for --raw" in p.stderr


def test_mesh_frames_composite_layers(player, tmp_path):
    # A half-opaque group (an offscreen layer), then an opaque square drawn
    # after it: the layer ends where its group does, and the square is
    # drawn on the frame at full strength, as cairo draws it.
    import json
    import numpy as np

    def square(x, colour):
        return {"path": {"ops": "M L L L Z", "fill": colour,
                         "points": [[x, 0], [x + 40, 0], [x + 40, 40], [x, 40]]}}
    scene = {"format": "scm-scene", "version": 1,
             "factors": [{"name": "still", "symbols": ["s"], "simplices": [["s"]]}],
             "models": [{"name": "m", "factors": ["still"], "parameters": ["u"],
                         "vertices": [[0]], "graphic": {"items": [
                             {"group": {"opacity": 0.5, "paths": [
                                 square(0, [1, 0, 0, 1])["path"],
                                 square(20, [0, 0, 1, 1])["path"]]}},
                             square(70, [0, 0.5, 0, 1])]}}]}
    path = tmp_path / "layers.json"
    path.write_text(json.dumps(scene))
    frames = []
    for draw in ("cairo", "mesh"):
        p = subprocess.run([player, path, "--seconds", "0.1", "--fps", "10", "--raw", "--size",
                            "220x80", "--draw", draw], capture_output=True)
        assert p.returncode == 0, p.stderr
        frames.append(np.frombuffer(p.stdout, np.uint8).reshape(80, 220, 4).astype(int))
    cairo, mesh = frames
    green = (np.abs(mesh[..., :3] - [0, 128, 0]) <= 2).all(axis=2)
    assert green.sum() > 500  # the square after the group, at full strength
    inside = (np.abs(cairo - mesh).max(axis=2) <= 2)
    assert inside.mean() > 0.97, inside.mean()  # all but the edges
