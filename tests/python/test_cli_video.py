"""scm animate and scm tug --animate into a video: ffmpeg is started with an
argument vector, never through a shell. A fake ffmpeg first on PATH records
the arguments and how many bytes of frames it read, and writes the file it
was given, so no real ffmpeg is needed and any shell that ran would show
(its PWNED files)."""
import json
import os
import subprocess
import sys

import pytest

FAKE_FFMPEG = """#!{python}
import json, os, sys
mode = os.environ.get("FAKE_FFMPEG", "ok")
if mode == "gone":  # ends before reading a byte, as a crashed encoder would
    sys.exit(1)
frames = sys.stdin.buffer.read()
with open(os.environ["FAKE_FFMPEG_LOG"], "a") as log:
    log.write(json.dumps({{"argv": sys.argv[1:], "stdin": len(frames)}}) + "\\n")
target = sys.argv[-1]
with open(target[len("file:"):] if target.startswith("file:") else target, "wb") as out:
    out.write(b"fake video")
sys.exit(3 if mode == "fail" else 0)
"""

NAMES = [
    "x';touch PWNED;'.mp4",
    "Bob's walk.mp4",
    'a "quoted" name.mp4',
    "$(touch PWNED2).mp4",
    "`touch PWNED3`.webm",
    "new\nline.mp4",
    "-leading dash.mp4",
    "pipe:walk.mp4",
    "with space & semicolon; too.gif",
]


@pytest.fixture
def fake_ffmpeg(tmp_path):
    """PATH with the fake ffmpeg first; the log it appends a line to."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    ffmpeg = bin_dir / "ffmpeg"
    ffmpeg.write_text(FAKE_FFMPEG.format(python=sys.executable))
    ffmpeg.chmod(0o755)
    log = tmp_path / "ffmpeg.log"
    env = dict(os.environ, PATH=f"{bin_dir}{os.pathsep}{os.environ['PATH']}",
               FAKE_FFMPEG_LOG=str(log))
    return env, log


def calls(log):
    return [json.loads(line) for line in log.read_text().splitlines()] if log.exists() else []


def animate(scm_tool, examples, out, env, cwd, size="40x30", **extra):
    return subprocess.run([scm_tool, "animate", str(examples / "walker.json"), "--clip",
                           "stroll", "--seconds", "0.5", "--fps", "4", "--size", size,
                           "-o", out], capture_output=True, text=True, cwd=cwd,
                          env=dict(env, **extra), timeout=60)


@pytest.mark.parametrize("name", NAMES)
def test_video_names_reach_ffmpeg_whole_and_no_shell_runs(scm_tool, examples, tmp_path,
                                                          fake_ffmpeg, name):
    env, log = fake_ffmpeg
    work = tmp_path / "work"
    work.mkdir()
    p = animate(scm_tool, examples, name, env, work)
    assert p.returncode == 0, p.stderr
    assert "2 frames written to" in p.stdout
    # The video is where the name says, whole; nothing else is left.
    assert sorted(os.listdir(work)) == [name]
    assert (work / name).read_bytes() == b"fake video"
    assert not list(tmp_path.rglob("PWNED*"))
    [call] = calls(log)
    assert call["stdin"] == 2 * 40 * 30 * 4  # two raw RGBA frames
    # ffmpeg wrote a temporary beside the name, with its extension (the
    # format), behind file: so that no name reads as an option or protocol.
    target = call["argv"][-1]
    stem, ext = os.path.splitext(name)
    assert target.startswith(f"file:{stem}.tmp-") and target.endswith(ext)
    assert call["argv"][call["argv"].index("-s") + 1] == "40x30"
    assert call["argv"][call["argv"].index("-r") + 1] == "4"


def test_tug_animate_video_takes_the_same_road(scm_tool, examples, tmp_path, fake_ffmpeg):
    env, log = fake_ffmpeg
    name = "drag $(touch PWNED) 'it'.mp4"
    p = subprocess.run([scm_tool, "tug", str(examples / "fern.json"), "--point", "tip", "--to",
                        "40,-170", "--steps", "3", "--size", "32x32", "--animate", name],
                       capture_output=True, text=True, cwd=tmp_path, env=env, timeout=60)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / name).read_bytes() == b"fake video"
    assert not list(tmp_path.rglob("PWNED*"))
    [call] = calls(log)
    assert call["stdin"] == 4 * 32 * 32 * 4  # a frame before the first move, one a move


def test_ffmpeg_failing_leaves_nothing_and_exits_3(scm_tool, examples, tmp_path, fake_ffmpeg):
    env, _ = fake_ffmpeg
    (tmp_path / "old.mp4").write_bytes(b"old")
    p = animate(scm_tool, examples, "old.mp4", env, tmp_path, FAKE_FFMPEG="fail")
    assert p.returncode == 3
    assert "ffmpeg failed writing old.mp4 (exit status 3)" in p.stderr
    assert (tmp_path / "old.mp4").read_bytes() == b"old"  # untouched
    assert not list(tmp_path.glob("old.tmp-*"))


def test_ffmpeg_gone_early_is_said_not_a_crash(scm_tool, examples, tmp_path, fake_ffmpeg):
    # Frames larger than a pipe holds: scm writes into a pipe nobody reads
    # (EPIPE, not a SIGPIPE that kills it).
    env, _ = fake_ffmpeg
    p = animate(scm_tool, examples, "gone.mp4", env, tmp_path, size="200x200",
                FAKE_FFMPEG="gone")
    assert p.returncode == 3, p.stderr
    assert "ffmpeg" in p.stderr and "gone.mp4" in p.stderr
    assert p.stderr.count("\n") == 1
    assert not list(tmp_path.glob("gone*"))


def test_no_ffmpeg_on_path_is_refused(scm_tool, examples, tmp_path):
    empty = tmp_path / "empty"
    empty.mkdir()
    p = animate(scm_tool, examples, "walk.mp4", dict(os.environ, PATH=str(empty)), tmp_path)
    assert p.returncode == 1
    assert "needs ffmpeg, which is not installed" in p.stderr
    assert sorted(os.listdir(tmp_path)) == ["empty"]


def test_a_video_through_a_link_replaces_its_target(scm_tool, examples, tmp_path, fake_ffmpeg):
    env, log = fake_ffmpeg
    (tmp_path / "real.mp4").write_bytes(b"old")
    os.symlink("real.mp4", tmp_path / "link.mp4")
    p = animate(scm_tool, examples, "link.mp4", env, tmp_path)
    assert p.returncode == 0, p.stderr
    assert os.readlink(tmp_path / "link.mp4") == "real.mp4"
    assert (tmp_path / "real.mp4").read_bytes() == b"fake video"
    [call] = calls(log)
    assert call["argv"][-1].startswith(f"file:{tmp_path / 'real.tmp-'}")


@pytest.mark.skipif(not os.path.exists("/proc/self/status"), reason="reads /proc")
def test_ffmpeg_gets_sigpipe_at_its_default(scm_tool, examples, tmp_path):
    # scm ignores SIGPIPE for itself; ffmpeg must not inherit that. A shell
    # fake (Python would ignore SIGPIPE itself) records its ignored signals.
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    (bin_dir / "ffmpeg").write_text(
        '#!/bin/sh\ngrep "^SigIgn:" /proc/$$/status > "$FAKE_FFMPEG_LOG"\n'
        'cat > /dev/null\nfor last; do :; done\nprintf video > "${last#file:}"\n')
    (bin_dir / "ffmpeg").chmod(0o755)
    log = tmp_path / "sigign.txt"
    env = dict(os.environ, PATH=f"{bin_dir}{os.pathsep}{os.environ['PATH']}",
               FAKE_FFMPEG_LOG=str(log))
    p = animate(scm_tool, examples, "walk.mp4", env, tmp_path)
    assert p.returncode == 0, p.stderr
    ignored = int(log.read_text().split()[1], 16)
    assert not ignored & (1 << (13 - 1)), "ffmpeg started with SIGPIPE ignored"  # SIGPIPE is 13


@pytest.mark.parametrize("command", ["animate", "tug"])
def test_an_unknown_extension_is_refused_before_rendering(scm_tool, examples, tmp_path,
                                                          fake_ffmpeg, command):
    env, log = fake_ffmpeg
    if command == "animate":
        p = animate(scm_tool, examples, "x.xyz", env, tmp_path)
    else:
        p = subprocess.run([scm_tool, "tug", str(examples / "fern.json"), "--point", "tip",
                            "--to", "40,-170", "--steps", "3", "--animate", "x.xyz"],
                           capture_output=True, text=True, cwd=tmp_path, env=env, timeout=60)
    assert p.returncode == 2, p.stderr
    assert "x.xyz" in p.stderr and ".xyz" in p.stderr
    for accepted in (".svg", ".mp4", ".webm", ".gif", "folder of PNG frames"):
        assert accepted in p.stderr
    assert "tmp-" not in p.stderr  # the user's name, not the temporary's
    assert calls(log) == []  # ffmpeg never started
    assert sorted(os.listdir(tmp_path)) == ["bin"]
