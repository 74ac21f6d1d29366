"""python -m scm's writes and exit codes, as tests/python/test_exit_codes.py
checks the scm tool's: every file goes through an atomic replace (a
refused or failed write leaves what was there, and nothing beside it),
through symbolic links, keeping the permissions; a full stdout is exit 3."""
import os
import shutil
import stat
import subprocess
import sys

import pytest

import scm
from conftest import EXAMPLES

pytestmark = pytest.mark.skipif(not scm.HAS_CAIRO, reason="built without cairo")


def py(*args, **kw):
    return subprocess.run([sys.executable, "-m", "scm", *map(str, args)], capture_output=True,
                          text=True, timeout=300, **kw)


def one_line(p):
    return p.stderr.count("\n") == 1 and p.stderr.startswith("scm")


def write_cases(out, video=False):
    """Every way python -m scm writes a file, into out (a name that ends as
    needed)."""
    arm, fern, walker = EXAMPLES / "arm.json", EXAMPLES / "fern.json", EXAMPLES / "walker.json"
    tug = ["tug", arm, "--point", "hand", "--to", "150,200"]
    drag = ["tug", fern, "--point", "tip", "--to", "40,-170", "--steps", "3"]
    clip = ["animate", walker, "--clip", "stroll", "--seconds", "0.5", "--fps", "4"]
    cases = [
        ["render", arm, "-o", out("png")], ["render", arm, "-o", out("svg")],
        ["render", arm, "-o", out("pdf")],
        tug + ["-o", out("png")], tug + ["-o", out("svg")], tug + ["-o", out("pdf")],
        drag + ["--animate", out("svg")], drag + ["--animate", out("")],
        clip + ["-o", out("svg")], clip + ["-o", out("")],
    ]
    if video and shutil.which("ffmpeg"):
        cases += [drag + ["--animate", out("mp4")], clip + ["-o", out("mp4")]]
    return cases


def test_unwritable_outputs_are_3(tmp_path):
    missing = tmp_path / "no" / "such"
    for args in write_cases(lambda ext: missing / f"x.{ext}" if ext else missing, video=True):
        p = py(*args)
        assert p.returncode == 3, (args, p.stderr)
        assert one_line(p) or str(args[-1]).endswith(".mp4"), p.stderr  # ffmpeg's own
    assert os.listdir(tmp_path) == []


def test_a_full_device_is_3(tmp_path):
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
    for args in write_cases(out):
        p = py(*args)
        assert p.returncode == 3, (args, p.stderr)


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


def test_a_full_disk_is_3_and_leaves_nothing(small_disk):
    # The case: python -m scm tug -o x.svg on a full disk. Every
    # output; nothing is left behind.
    def out(ext):
        return small_disk / (f"x.{ext}" if ext else "frames")
    for args in write_cases(out, video=True):
        p = py(*args, "--size", "800x800")
        assert p.returncode == 3, (args, p.stderr)
        assert one_line(p) or str(args[-1]).endswith(".mp4"), p.stderr  # ffmpeg's own
        assert sorted(os.listdir(small_disk)) == ["filler"], args


def test_a_failed_write_keeps_the_old_file(small_disk):
    # What was there stays whole when the new one does not fit.
    os.remove(small_disk / "filler")
    old = b"<svg>the old one</svg>\n"
    (small_disk / "x.svg").write_bytes(old)
    with open(small_disk / "filler", "wb", buffering=0) as f:
        with pytest.raises(OSError, match="No space left"):
            while True:
                f.write(b"\0" * 4096)
    for args in write_cases(lambda ext: small_disk / "x.svg"):
        if args[-1] != small_disk / "x.svg":
            continue
        p = py(*args, "--size", "800x800")
        assert p.returncode == 3, (args, p.stderr)
        assert (small_disk / "x.svg").read_bytes() == old, args
        assert sorted(os.listdir(small_disk)) == ["filler", "x.svg"], args


def test_through_a_link_keeping_the_permissions(tmp_path):
    # The animated SVG replaces the file a link points to, not the link,
    # and keeps that file's permissions (as scm_cairo_write_file).
    real = tmp_path / "real.svg"
    real.write_text("old")
    os.chmod(real, 0o640)
    link = tmp_path / "link.svg"
    os.symlink(real, link)
    p = py("animate", EXAMPLES / "walker.json", "--clip", "stroll", "--seconds", "0.5",
           "--fps", "4", "--size", "64x64", "-o", link)
    assert p.returncode == 0, p.stderr
    assert link.is_symlink() and real.read_text().startswith("<?xml")
    assert stat.S_IMODE(real.stat().st_mode) == 0o640
    assert sorted(os.listdir(tmp_path)) == ["link.svg", "real.svg"]


def test_bad_options_touch_no_file(tmp_path):
    # A refused -o is refused before the drag's animation is written.
    p = py("tug", EXAMPLES / "fern.json", "--point", "tip", "--to", "40,-170", "--steps", "3",
           "--animate", tmp_path / "drag.svg", "-o", tmp_path / "x.bmp")
    assert p.returncode == 2 and one_line(p), p.stderr
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("args", [
    ["info", "EX/arm.json"], ["info", "EX/arm.json", "--json"], ["eval", "EX/arm.json"],
    ["validate", "EX/arm.json"], ["tug", "EX/arm.json", "--point", "hand", "--to", "150,200"],
    ["--help"],
])
def test_a_full_stdout_is_3(args):
    # What does not reach stdout is a failed write, not a success.
    args = [a.replace("EX", str(EXAMPLES)) for a in args]
    with open("/dev/full", "w") as full:
        p = subprocess.run([sys.executable, "-m", "scm", *args], stdout=full,
                           stderr=subprocess.PIPE, text=True, timeout=60)
    assert p.returncode == 3, p.stderr
    assert p.stderr == "scm: writing the output failed: No space left on device\n"


def test_a_closed_stdout_is_3():
    # fd 1 closed: Python's sys.stdout is None, and what is printed there is
    # lost; the C tool says EBADF and exits 3, and so does this one.
    p = subprocess.run([sys.executable, "-m", "scm", "info", EXAMPLES / "arm.json"],
                       stderr=subprocess.PIPE, text=True, timeout=60,
                       preexec_fn=lambda: os.close(1))
    assert p.returncode == 3, p.stderr
    assert p.stderr == "scm: writing the output failed: Bad file descriptor\n"
