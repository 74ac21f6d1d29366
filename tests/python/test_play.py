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
    assert p.returncode == 1 and "bad.script:1: no tug named 'elbow'" in p.stderr
    p = subprocess.run([player, examples / "arm.json", "--fps", "0"], capture_output=True,
                       text=True)
    assert p.returncode == 2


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
