"""scm-view in a real window: an X server (Xvfb) of the test's own, the
mouse and keys driven by xdotool as a person's hand would, the state read
back from the file the viewer saves and the screenshots it takes."""
import json
import os
import pathlib
import shutil
import subprocess
import time

import pytest

needs_x = pytest.mark.skipif(shutil.which("Xvfb") is None or shutil.which("xdotool") is None,
                             reason="needs Xvfb and xdotool (scripts/bootstrap installs them)")


@pytest.fixture(scope="module")
def viewer(scm_tool):
    path = pathlib.Path(scm_tool).with_name("scm-view")
    if not path.exists():
        pytest.skip("scm-view is not built (no SDL2: meson -Dviewer=enabled says why)")
    return str(path)


@pytest.fixture(scope="module")
def display():
    for n in range(90, 140):  # a free display number
        if not pathlib.Path(f"/tmp/.X11-unix/X{n}").exists() and \
                not pathlib.Path(f"/tmp/.X{n}-lock").exists():
            break
    server = subprocess.Popen(["Xvfb", f":{n}", "-screen", "0", "1280x1024x24", "-nolisten",
                               "tcp"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    for _ in range(100):
        if pathlib.Path(f"/tmp/.X11-unix/X{n}").exists():
            break
        time.sleep(0.05)
    yield f":{n}"
    server.terminate()
    server.wait()


class Window:
    """A running scm-view and its window, driven with xdotool."""

    def __init__(self, viewer, display, scene, cwd, *args):
        self.env = dict(os.environ, DISPLAY=display)
        self.proc = subprocess.Popen([viewer, str(scene), "--size", "900x640", *args],
                                     cwd=cwd, env=self.env, stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True)
        self.points = {}
        for line in self.proc.stdout:  # "point NAME X Y", one a tug point, then the window
            name, x, y = line.split()[1:]
            self.points[name] = (int(x), int(y))
            if len(self.points) == self.expected(scene):
                break
        self.id = self.xdotool("search", "--sync", "--name", "scm-view").split()[0]
        self.xdotool("windowfocus", "--sync", self.id)

    @staticmethod
    def expected(scene):
        return len(json.loads(pathlib.Path(scene).read_text()).get("tug_points", []))

    def xdotool(self, *args):
        return subprocess.run(["xdotool", *args], env=self.env, capture_output=True,
                              text=True, timeout=20, check=True).stdout

    def key(self, name, wait=0.3):
        self.xdotool("key", name)
        time.sleep(wait)

    def move(self, x, y):
        self.xdotool("mousemove", "--window", self.id, str(int(x)), str(int(y)))

    def drag(self, start, end, steps=12):
        self.move(*start)
        time.sleep(0.1)
        self.xdotool("mousedown", "1")
        for k in range(1, steps + 1):
            self.move(start[0] + (end[0] - start[0]) * k / steps,
                      start[1] + (end[1] - start[1]) * k / steps)
            time.sleep(0.03)
        self.xdotool("mouseup", "1")
        time.sleep(0.2)

    def quit(self, key="q"):
        self.key(key, 0)
        return self.proc.wait(timeout=10)


def state_of(path):
    return {f["name"]: f.get("state") for f in json.loads(path.read_text())["factors"]}


@needs_x
def test_dragging_a_point_moves_the_state(viewer, display, examples, tmp_path):
    scene = tmp_path / "arm.json"
    shutil.copy(examples / "arm.json", scene)
    w = Window(viewer, display, scene, tmp_path)
    w.key("x")  # screenshot before
    hand = w.points["hand"]
    w.drag(hand, (hand[0] - 90, hand[1] - 110))
    w.key("x")  # and after
    w.key("s")  # save the scene with its state
    assert w.quit() == 0
    saved = tmp_path / "arm.saved.json"
    assert state_of(saved) != state_of(scene)
    before, after = (tmp_path / "scm-view-1.png").read_bytes(), \
        (tmp_path / "scm-view-2.png").read_bytes()
    assert before.startswith(b"\x89PNG") and before != after
    # The hand followed the mouse: the viewer says where it left the points.
    final = dict((line.split()[1], tuple(map(int, line.split()[2:])))
                 for line in w.proc.stdout.read().splitlines() if line.startswith("point "))
    assert abs(final["hand"][0] - (hand[0] - 90)) <= 3
    assert abs(final["hand"][1] - (hand[1] - 110)) <= 3


@needs_x
def test_a_drag_past_the_arms_reach_says_why_it_stopped(viewer, display, examples, tmp_path):
    scene = tmp_path / "arm.json"
    shutil.copy(examples / "arm.json", scene)
    w = Window(viewer, display, scene, tmp_path)
    hand = w.points["hand"]
    w.drag(hand, (8, 8))  # the window's corner, far past the arm's length
    w.key("x")  # the status line, to be looked at
    assert w.quit() == 0
    out = w.proc.stdout.read().splitlines()
    stops = [line for line in out if line.startswith("stopped ")]
    assert stops == ["stopped hand stalled: a local optimum short of the goal "
                     "(no feasible move lowers the residual)"]


@needs_x
def test_the_panel_sets_a_factor_and_locks_hold(viewer, display, examples, tmp_path):
    scene = tmp_path / "arm.json"
    shutil.copy(examples / "arm.json", scene)
    w = Window(viewer, display, scene, tmp_path)
    # The panel's first cell (elbow) spans the right 280 pixels, top half: a
    # click at its left end sets the elbow to its first symbol.
    w.move(900 - 280 + 12, 320 // 2 + 7)
    w.xdotool("click", "1")
    time.sleep(0.2)
    w.key("2")  # lock the shoulder, then drag: only the elbow may move
    hand = w.points["hand"]
    w.drag(hand, (hand[0] - 40, hand[1] - 60))
    w.key("s")
    assert w.quit() == 0
    saved = state_of(tmp_path / "arm.saved.json")
    assert saved["shoulder"] == state_of(scene)["shoulder"]
    assert saved["elbow"] != state_of(scene)["elbow"]


@needs_x
def test_reloads_when_the_file_changes(viewer, display, examples, tmp_path):
    scene = tmp_path / "arm.json"
    shutil.copy(examples / "arm.json", scene)
    w = Window(viewer, display, scene, tmp_path)
    w.key("x")
    doc = json.loads(scene.read_text())  # the artist recolours the arm
    doc["models"][0]["graphic"]["items"][0]["path"]["fill"] = [0.2, 0.5, 0.9, 1]
    time.sleep(1.1)  # a new modification time
    scene.write_text(json.dumps(doc))
    time.sleep(1.2)
    w.key("x")
    assert w.quit("Escape") == 0
    assert (tmp_path / "scm-view-1.png").read_bytes() != (tmp_path / "scm-view-2.png").read_bytes()


@needs_x
def test_record_a_drag_and_play_it_back(viewer, display, examples, tmp_path):
    scene = tmp_path / "arm.json"
    shutil.copy(examples / "arm.json", scene)
    w = Window(viewer, display, scene, tmp_path)
    w.key("r")  # record
    hand = w.points["hand"]
    w.drag(hand, (hand[0] - 90, hand[1] - 110))
    w.key("r")  # stop
    w.key("0")  # reset to the file's state
    w.key("s", 0.5)
    reset = state_of(tmp_path / "arm.saved.json")
    w.key("p", 0.8)  # play the recording back: the arm moves by itself
    w.key("s", 0.5)
    assert w.quit() == 0
    assert reset == state_of(scene)
    assert state_of(tmp_path / "arm.saved.json") != reset


@needs_x
def test_clips_pause_and_play(viewer, display, examples, tmp_path):
    w = Window(viewer, display, examples / "walker.json", tmp_path, "--save",
               str(tmp_path / "walker.saved.json"))
    saved = tmp_path / "walker.saved.json"
    w.key("c")  # pause the walk
    w.key("s", 0.5)
    first = state_of(saved)
    time.sleep(0.5)
    w.key("s", 0.5)
    assert state_of(saved) == first  # held while paused
    w.key("c", 0.6)  # play
    w.key("s", 0.5)
    assert w.quit() == 0
    assert state_of(saved) != first


@needs_x
def test_kiosk_runs_and_quits_on_a_key(viewer, display, examples, tmp_path):
    w = Window(viewer, display, examples / "trapeze.json", tmp_path, "--kiosk")
    time.sleep(1.0)
    assert w.proc.poll() is None  # still running its attract mode
    assert w.quit("Escape") == 0


def test_usage_and_bad_files(viewer, tmp_path):
    p = subprocess.run([viewer, "--help"], capture_output=True, text=True)
    assert p.returncode == 0 and "record a clip" in p.stdout and "--kiosk" in p.stdout
    assert subprocess.run([viewer], capture_output=True).returncode == 2
    assert subprocess.run([viewer, "x.json", "--size", "10x10"],
                          capture_output=True).returncode == 2
    bad = tmp_path / "bad.json"
    bad.write_text("{")
    p = subprocess.run([viewer, bad], capture_output=True, text=True,
                       env=dict(os.environ, DISPLAY=""))
    assert p.returncode == 1 and "bad.json:1:" in p.stderr


@needs_x
def test_pause_behaviours_help_and_frame_time_keys(viewer, display, examples, tmp_path):
    """Space pauses the scene, b switches the behaviours off and on, h shows
    the keys and f the frame time over the picture."""
    saved = tmp_path / "beach.saved.json"
    w = Window(viewer, display, examples / "beach.json", tmp_path, "--save", str(saved))
    w.key("b", 0.5)  # behaviours off: the waves stand still
    w.key("s", 0.5)
    first = state_of(saved)
    time.sleep(0.4)
    w.key("s", 0.5)
    assert state_of(saved) == first
    w.key("b", 0.6)  # on again: they move
    w.key("s", 0.5)
    moving = state_of(saved)
    assert moving != first
    w.key("space", 0.5)  # paused: nothing moves
    w.key("s", 0.5)
    paused = state_of(saved)
    time.sleep(0.4)
    w.key("s", 0.5)
    assert state_of(saved) == paused
    w.key("x")  # the picture without overlays
    w.key("h")
    w.key("f")
    w.key("x")  # with the help and the frame time
    w.key("space", 0.5)
    assert w.quit() == 0
    plain, overlaid = (tmp_path / "scm-view-1.png").read_bytes(), \
        (tmp_path / "scm-view-2.png").read_bytes()
    assert plain != overlaid
