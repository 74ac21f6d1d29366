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
    assert p.returncode == 0
    assert "stopped by a signal" in err
