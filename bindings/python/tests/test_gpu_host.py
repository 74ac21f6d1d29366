"""The GPU host (examples/gpu_host.c) in a real window: an X server of
the test's own (Xvfb), Mesa's software rasteriser (llvmpipe) behind SDL2's
renderer and behind OpenGL ES 2. Its screenshots, drawn from meshes only,
must match the cairo backend's picture of the same scene (anti-aliasing
aside: both blurred a little, then a budget of pixels apart), layers
included; and a tug point dragged by xdotool must follow the hand."""
import json
import os
import pathlib
import shutil
import subprocess
import time

import numpy as np
import pytest

import scm

EXAMPLES = pathlib.Path(__file__).resolve().parents[3] / "examples"
HOST = pathlib.Path(os.environ.get("SCM_BUILD_DIR", "build")) / "examples" / "scm-example-gpu-host"
SIZE = (480, 400)

pytestmark = [
    pytest.mark.skipif(not HOST.exists(), reason="the GPU host is not built (no SDL2 or GLES2)"),
    pytest.mark.skipif(shutil.which("Xvfb") is None or shutil.which("xdotool") is None,
                       reason="needs Xvfb and xdotool (scripts/bootstrap installs them)"),
    pytest.mark.skipif(not (scm.HAS_CAIRO and scm.HAS_GLU), reason="needs cairo and GLU"),
]

# Translucency of every kind the mesh puts in layers.
TRANSLUCENT = {
    "format": "scm-scene", "version": 1,
    "factors": [{"name": "F", "symbols": ["a"], "simplices": [["a"]]}],
    "models": [{"name": "m", "factors": ["F"], "parameters": ["x"], "vertices": [[0]],
                "graphic": {"items": [
                    {"path": {"ops": "M L L L", "points": [[10, 10], [200, 40], [30, 80], [220, 110]],
                              "stroke": [0, 0, 0, 0.5], "width": 20, "join": "round"}},
                    {"path": {"ops": "M L L L Z", "points": [[20, 130], [120, 130], [120, 230], [20, 230]],
                              "fill": [1, 0, 0, 1], "stroke": [0, 0, 1, 1], "width": 16, "opacity": 0.5}},
                    {"group": {"opacity": 0.4, "paths": [
                        {"ops": "M L L L Z", "points": [[140, 130], [220, 130], [220, 210], [140, 210]],
                         "fill": [0, 0.6, 0, 1]},
                        {"ops": "M L L L Z", "points": [[170, 160], [250, 160], [250, 240], [170, 240]],
                         "fill": [0, 0, 0.6, 1]}]}}]}}],
}


@pytest.fixture(scope="module")
def display():
    for n in range(140, 190):  # a free display number
        if not pathlib.Path(f"/tmp/.X11-unix/X{n}").exists() and \
                not pathlib.Path(f"/tmp/.X{n}-lock").exists():
            break
    server = subprocess.Popen(["Xvfb", f":{n}", "-screen", "0", "1280x1024x24", "-nolisten",
                               "tcp"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    for _ in range(100):
        if pathlib.Path(f"/tmp/.X11-unix/X{n}").exists():
            break
        time.sleep(0.05)
    yield dict(os.environ, DISPLAY=f":{n}", LIBGL_ALWAYS_SOFTWARE="1")
    server.terminate()
    server.wait()


def scene_path(name, tmp_path):
    if name != "translucent":
        return EXAMPLES / (name + ".json")
    path = tmp_path / "translucent.json"
    path.write_text(json.dumps(TRANSLUCENT))
    return path


def points(text):
    """The last "point NAME X Y" line of each point."""
    out = {}
    for line in text.splitlines():
        if line.startswith("point "):
            _, name, x, y = line.split()
            out[name] = (float(x), float(y))
    return out


def blur(im):
    return sum(np.roll(np.roll(im, dy, 0), dx, 1) for dy in (-1, 0, 1) for dx in (-1, 0, 1)) / 9


# gles2-short: GL ES 2's core 16-bit indices, batch by batch
@pytest.mark.parametrize("renderer", ["sdl", "gles2", "gles2-short"])
@pytest.mark.parametrize("name", ["cartoon", "trapeze", "beach", "fern", "translucent"])
def test_frames_from_meshes_match_cairo(display, renderer, name, tmp_path):
    from PIL import Image
    path = scene_path(name, tmp_path)
    shot = tmp_path / f"{name}-{renderer}.bmp"
    short = ["--short-indices"] if renderer == "gles2-short" else []
    run = subprocess.run([str(HOST), str(path), *short, "--renderer", renderer.split("-")[0], "--size",
                          f"{SIZE[0]}x{SIZE[1]}", "--still", "--frames", "3", "--screenshot",
                          str(shot)], env=display, capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    got = np.asarray(Image.open(shot).convert("RGB"), dtype=np.float64) / 255
    want_rgba = scm.File(str(path)).scene.render().to_rgba(
        SIZE[0], SIZE[1], margin=16, background=(1, 1, 1, 1)) / 255.0
    want = want_rgba[..., :3]
    Image.fromarray((np.concatenate([want, got], axis=1) * 255).astype(np.uint8)).save(
        tmp_path / f"{name}-{renderer}-pair.png")
    inked = (want.min(axis=2) < 0.99).sum()
    apart = (np.abs(blur(got) - blur(want)).max(axis=2) > 0.2).sum()
    assert inked > 1000
    assert apart <= 0.01 * inked, (apart, inked)


@pytest.mark.parametrize("renderer", ["sdl", "gles2"])
def test_a_dragged_point_follows_the_hand(display, renderer):
    proc = subprocess.Popen([str(HOST), str(EXAMPLES / "cartoon.json"), "--renderer", renderer,
                             "--size", f"{SIZE[0]}x{SIZE[1]}", "--still"], env=display,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    start = {}
    while len(start) < 15:  # the cartoon's tug points, printed before the first frame
        line = proc.stdout.readline()
        start.update(points(line))

    def xdotool(*args):
        return subprocess.run(["xdotool", *args], env=display, capture_output=True, text=True,
                              timeout=20, check=True).stdout
    win = xdotool("search", "--sync", "--name", f"gpu_host {renderer}").split()[0]
    x, y = start["l_hand"]
    goal = (x + 30, y - 40)
    xdotool("mousemove", "--window", win, str(int(x)), str(int(y)))
    time.sleep(0.2)
    xdotool("mousedown", "1")
    for k in range(1, 13):
        xdotool("mousemove", "--window", win, str(int(x + (goal[0] - x) * k / 12)),
                str(int(y + (goal[1] - y) * k / 12)))
        time.sleep(0.05)
    time.sleep(0.3)
    xdotool("mouseup", "1")
    xdotool("key", "--window", win, "Escape")
    out, err = proc.communicate(timeout=20)
    assert proc.returncode == 0, err
    end = points(out)
    moved = np.hypot(end["l_hand"][0] - x, end["l_hand"][1] - y)
    left = np.hypot(end["l_hand"][0] - goal[0], end["l_hand"][1] - goal[1])
    assert moved > 25 and left < 10, (start["l_hand"], end["l_hand"], goal)
    assert end["r_hand"] == start["r_hand"]  # the other hand stays
