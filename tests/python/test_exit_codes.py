"""Every documented exit code of the tools, each through a real cause.

scm (--help, docs/format.md): 0 success, 1 the scene or an argument was
refused, 2 bad usage, 3 a file could not be read or written -- for every
subcommand and output kind. scm-play (docs/play.md as it is): 1 a bad file,
3 input/output, 130 on SIGINT (test_play.py has 0, 2, the script's 1, 143).
scm-view (docs/view.md, --help): 0 a run, 1 a bad file, 2 usage, 3 the file
could not be read or no display. A missing file is 3 for all three tools.
scm-import-svg's codes are in its --help, tested by test_svg_import.py."""
import json
import os
import pathlib
import signal
import subprocess

import pytest


def run(tool, *args, **kw):
    return subprocess.run([str(tool), *map(str, args)], capture_output=True, text=True,
                          timeout=120, **kw)


@pytest.fixture(scope="module")
def huge(tmp_path_factory, examples):
    """s1xs2 with an outline 4e300 wide: no view fits it."""
    doc = json.loads((examples / "s1xs2.json").read_text())
    doc["models"][0]["graphic"]["items"][0]["path"]["points"] = [
        [0, 0], [3e300, 0], [4.5, 3e300], [2, 2], [-1e300, 2]]
    path = tmp_path_factory.mktemp("huge") / "huge.json"
    path.write_text(json.dumps(doc))
    return path


def one_line(p):
    return p.stderr.count("\n") == 1 and p.stderr.startswith("scm")


# ---- scm: 0 ------------------------------------------------------------------

@pytest.mark.parametrize("args", [
    ["validate", "EX/arm.json"], ["info", "EX/trapeze.json", "--json"],
    ["eval", "EX/walker.json"], ["render", "EX/arm.json", "-o", "OUT/a.pdf"],
    ["tug", "EX/arm.json", "--point", "hand", "--to", "150,200", "-o", "OUT/t.svg"],
    ["animate", "EX/walker.json", "--clip", "stroll", "--seconds", "0.5", "--fps", "4",
     "-o", "OUT/w.svg"],
    ["--help"], ["render", "--help"],
])
def test_scm_0(scm_tool, examples, tmp_path, args):
    args = [a.replace("EX", str(examples)).replace("OUT", str(tmp_path)) for a in args]
    p = run(scm_tool, *args)
    assert p.returncode == 0, p.stderr


# ---- scm: 1, refused -----------------------------------------------------------

def test_scm_1_refused(scm_tool, examples, tmp_path, huge):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "scm-scene", "version": 1, "factors": 3}')
    cases = [
        (["validate", bad], "bad.json:1:"),
        (["info", bad], "bad.json:1:"),
        (["eval", examples / "arm.json", "--state", "elbow:zz=1"], "zz"),
        (["tug", examples / "arm.json", "--point", "foot", "--to", "1,2"], "'foot'"),
        (["tug", examples / "arm.json", "--point", "hand", "--to", "1e308,-1e308"],
         "overflow"),
        (["animate", examples / "walker.json", "--clip", "amble", "--seconds", "1", "--fps",
          "4", "-o", tmp_path / "a.svg"], "amble"),
    ]
    # A scene too large to draw is refused (it was exit 3, a write failure,
    # with cairo's "invalid matrix"), whatever the output, and nothing is
    # written.
    for ext in ("png", "svg", "pdf"):
        cases.append((["render", huge, "-o", tmp_path / f"huge.{ext}"],
                      "too large or too small to fit"))
    cases.append((["animate", huge, "--behaviors", "--seconds", "0.5", "--fps", "2", "-o",
                   tmp_path / "huge-frames"], "too large or too small to fit"))
    for args, fragment in cases:
        p = run(scm_tool, *args)
        assert p.returncode == 1, (args, p.stderr)
        assert fragment in p.stderr and one_line(p), (args, p.stderr)
    assert sorted(os.listdir(tmp_path)) == ["bad.json"]


# ---- scm: 2, usage -------------------------------------------------------------

@pytest.mark.parametrize("args", [
    [], ["frobnicate", "EX/arm.json"], ["eval"], ["eval", "EX/arm.json", "--bogus"],
    ["info", "EX/arm.json", "EX/wheel.json"], ["validate", "EX/arm.json", "--state"],
    ["eval", "EX/arm.json", "--state", "elbow"], ["render", "EX/arm.json"],
    ["render", "EX/arm.json", "-o", "x.bmp"], ["render", "EX/arm.json", "--size", "0x5"],
    ["tug", "EX/arm.json", "--to", "1,2"], ["tug", "EX/arm.json", "--point", "hand"],
    ["tug", "EX/arm.json", "--point", "hand", "--to", "1,2", "--steps", "0"],
    ["tug", "EX/fern.json", "--point", "tip", "--to", "40,-170", "--animate", "drag.svg",
     "-o", "x.bmp"],  # refused before the drag's animation is written
    ["animate", "EX/walker.json", "--clip", "stroll", "--seconds", "1", "--fps", "4"],
    ["animate", "EX/walker.json", "--clip", "stroll", "--seconds", "3600", "--fps", "240",
     "-o", "x"],
])
def test_scm_2_usage(scm_tool, examples, tmp_path, args):
    args = [a.replace("EX", str(examples)) for a in args]
    p = run(scm_tool, *args, cwd=tmp_path)
    assert p.returncode == 2, (args, p.stderr)
    assert one_line(p), p.stderr
    assert os.listdir(tmp_path) == []


# ---- scm: 3, a file ------------------------------------------------------------

@pytest.mark.parametrize("command", [["validate"], ["info"], ["eval"],
                                     ["render", "-o", "x.png"],
                                     ["tug", "--point", "hand", "--to", "1,2"],
                                     ["animate", "--behaviors", "--seconds", "1", "--fps", "2",
                                      "-o", "x.svg"]])
def test_scm_3_unreadable_scene(scm_tool, tmp_path, command):
    for scene in (tmp_path / "missing.json", tmp_path):  # none, and a folder
        p = run(scm_tool, command[0], scene, *command[1:], cwd=tmp_path)
        assert p.returncode == 3, (command, p.stderr)
        assert str(scene) in p.stderr and one_line(p)


def write_cases(examples, out):
    """Every way scm writes a file, into out (a name that ends as needed)."""
    arm, fern, walker = examples / "arm.json", examples / "fern.json", examples / "walker.json"
    tug = ["tug", arm, "--point", "hand", "--to", "150,200"]
    drag = ["tug", fern, "--point", "tip", "--to", "40,-170", "--steps", "3"]
    clip = ["animate", walker, "--clip", "stroll", "--seconds", "0.5", "--fps", "4"]
    return [
        ["render", arm, "-o", out("png")], ["render", arm, "-o", out("svg")],
        ["render", arm, "-o", out("pdf")],
        tug + ["-o", out("png")], tug + ["-o", out("svg")], tug + ["-o", out("pdf")],
        drag + ["--animate", out("svg")], drag + ["--animate", out("")],
        clip + ["-o", out("svg")], clip + ["-o", out("")],
    ]


def test_scm_3_unwritable_outputs(scm_tool, examples, tmp_path):
    missing = tmp_path / "no" / "such"
    for args in write_cases(examples, lambda ext: missing / f"x.{ext}" if ext else missing):
        p = run(scm_tool, *args)
        assert p.returncode == 3, (args, p.stderr)
        assert one_line(p), p.stderr
    assert os.listdir(tmp_path) == []


def test_scm_3_a_full_device(scm_tool, examples, tmp_path):
    # Links to /dev/full: each write fails with ENOSPC.
    frames = tmp_path / "frames"
    frames.mkdir()
    os.symlink("/dev/full", frames / "frame-00000.png")
    def out(ext):
        if not ext:
            return frames
        link = tmp_path / f"full.{ext}"
        if not link.is_symlink():
            os.symlink("/dev/full", link)
        return link
    for args in write_cases(examples, out):
        p = run(scm_tool, *args)
        assert p.returncode == 3, (args, p.stderr)


@pytest.mark.parametrize("args", [
    ["info", "EX/arm.json"], ["info", "EX/arm.json", "--json"], ["eval", "EX/arm.json"],
    ["validate", "EX/arm.json"], ["tug", "EX/arm.json", "--point", "hand", "--to", "150,200"],
    ["--help"],
])
def test_scm_3_stdout_full(scm_tool, examples, args):
    # What does not reach stdout is a failed write, not a success.
    args = [a.replace("EX", str(examples)) for a in args]
    with open("/dev/full", "w") as full:
        p = subprocess.run([scm_tool, *args], stdout=full, stderr=subprocess.PIPE, text=True,
                           timeout=60)
    assert p.returncode == 3, p.stderr
    assert "scm: writing to stdout failed: No space left on device" in p.stderr


@pytest.fixture
def small_disk(tmp_path):
    """A 64 KiB tmpfs, filled up (needs root; skipped otherwise)."""
    mnt = tmp_path / "disk"
    mnt.mkdir()
    if os.geteuid() != 0:
        pytest.skip("mounting a small tmpfs needs root")
    m = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(mnt)],
                       capture_output=True, text=True)
    if m.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {m.stderr.strip()}")
    try:
        with open(mnt / "filler", "wb", buffering=0) as f:
            with pytest.raises(OSError, match="No space left"):
                while True:
                    f.write(b"\0" * 4096)
        yield mnt
    finally:
        subprocess.run(["umount", str(mnt)], check=True)


def test_scm_3_a_full_disk(scm_tool, examples, small_disk):
    # The case: scm tug -o x.svg on a full disk (reported as exit 1).
    # Every output; nothing is left behind.
    def out(ext):
        return small_disk / (f"x.{ext}" if ext else "frames")
    for args in write_cases(examples, out):
        p = run(scm_tool, *args, "--size", "800x800")
        assert p.returncode == 3, (args, p.stderr)
        assert one_line(p), p.stderr
        assert sorted(os.listdir(small_disk)) == ["filler"], args


# ---- scm-play -------------------------------------------------------------------

@pytest.fixture(scope="module")
def player(scm_tool):
    return pathlib.Path(scm_tool).with_name("scm-play")


def test_play_1_bad_file_3_input_output(player, examples, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{nope")
    p = run(player, bad, "--seconds", "0.1")
    assert p.returncode == 1 and "bad.json:1:" in p.stderr
    p = run(player, tmp_path / "missing.json", "--seconds", "0.1")
    assert p.returncode == 3 and "missing.json" in p.stderr
    p = run(player, examples / "arm.json", "--seconds", "0.1", "--script",
            tmp_path / "missing.script")
    assert p.returncode == 3 and "missing.script" in p.stderr
    p = run(player, examples / "arm.json", "--seconds", "0.1", "--fps", "10", "--frames",
            tmp_path / "no" / "such")
    assert p.returncode == 3 and "such" in p.stderr
    with open("/dev/full", "wb") as full:
        p = subprocess.run([str(player), examples / "arm.json", "--seconds", "0.1", "--fps",
                            "10", "--size", "16x16", "--raw"], stdout=full,
                           stderr=subprocess.PIPE, text=True, timeout=60)
    assert p.returncode == 3, p.stderr


def test_play_130_on_sigint(player, examples):
    p = subprocess.Popen([str(player), examples / "trapeze.json", "--seconds", "86400", "--fps",
                          "240", "--raw", "--size", "8x8"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE)
    assert len(p.stdout.read(8 * 8 * 4)) == 8 * 8 * 4  # it runs: a first frame came
    p.send_signal(signal.SIGINT)
    p.stdout.close()  # (a reader that leaves now must not change the code)
    _, err = p.communicate(timeout=30)
    assert p.returncode == 128 + signal.SIGINT, err


# ---- scm-view -------------------------------------------------------------------

@pytest.fixture(scope="module")
def viewer(scm_tool):
    exe = pathlib.Path(scm_tool).with_name("scm-view")
    if not exe.exists():
        pytest.skip("scm-view is not built (no SDL2 or cairo)")
    return exe


def test_view_0_a_run_and_3_no_display(viewer, examples):
    env = dict(os.environ, SDL_VIDEODRIVER="dummy")
    p = run(viewer, examples / "arm.json", "--seconds", "0.1", env=env)
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("point hand ")
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env["SDL_VIDEODRIVER"] = "x11"
    p = run(viewer, examples / "arm.json", "--seconds", "0.1", env=env)
    assert p.returncode == 3, p.stderr


def test_view_1_a_bad_file_and_2_usage(viewer, examples, tmp_path):
    env = dict(os.environ, SDL_VIDEODRIVER="dummy")
    bad = tmp_path / "bad.json"
    bad.write_text('{"version": 1}')
    p = run(viewer, bad, "--seconds", "0.1", env=env)
    assert p.returncode == 1, p.stderr
    assert "bad.json" in p.stderr
    for args in ([], ["--seconds", "0"], ["--size", "10x10", examples / "arm.json"],
                 ["--frobnicate", examples / "arm.json"], [examples / "arm.json", "again"]):
        p = run(viewer, *args, env=env)
        assert p.returncode == 2, (args, p.stderr)
        assert p.stderr.startswith("scm-view: ")


def test_view_3_a_file_that_cannot_be_read(viewer, tmp_path):
    folder = tmp_path / "folder.json"  # (root reads a chmod 0 file: a folder it cannot)
    folder.mkdir()
    p = run(viewer, folder, "--seconds", "0.1", env=dict(os.environ, SDL_VIDEODRIVER="dummy"))
    assert p.returncode == 3, p.stderr
    assert "folder.json" in p.stderr and "not a regular file" in p.stderr


def test_a_missing_file_is_3_for_every_tool(scm_tool, viewer, tmp_path):
    missing = tmp_path / "missing.json"
    tools = {"scm": [scm_tool, "validate", missing],
             "scm-play": [pathlib.Path(scm_tool).with_name("scm-play"), missing,
                          "--seconds", "0.1"],
             "scm-view": [viewer, missing, "--seconds", "0.1"]}
    for name, args in tools.items():
        p = run(*args, env=dict(os.environ, SDL_VIDEODRIVER="dummy"))
        assert p.returncode == 3, (name, p.stderr)
        assert p.stderr.startswith(f"{name}: ") and "missing.json" in p.stderr, p.stderr
