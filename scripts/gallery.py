#!/usr/bin/env python3
"""Renders every sample scene into docs/gallery/: a few chosen states, a grid
of random reachable states (to look at every corner of a state space), and
a short animation (its clips, its behaviours or a scripted drag) as an
animated GIF through ffmpeg. Run by scripts/gallery, which installs what it
needs; docs/gallery.md shows the results."""
import io
import pathlib
import random
import shutil
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image

import scm

ROOT = pathlib.Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "gallery"
W, H = 320, 240

# name: (chosen states, animation: ("drag", point, [(dx, dy), ...]) or
# ("run", seconds) for clips and behaviours)
SAMPLES = {
    "fern": (["growth:seed=1", "growth:hook=1", "growth:u1s1=1", "growth:u3s0=1",
              "growth:u3s3=1"],
             ("drag", "tip", [(0, -60), (40, -150), (-60, -170), (60, -160)])),
    "beach": (["sun:noon=1", "sun:east=1;castle:heap=1",
               "sun:west=1;castle:towers=1;tide:high=1;weather:hazy=1",
               "sun:west=0.6,noon=0.4;weather:cloudy=1;castle:towers=1"],
              ("drag-run", "shadow", [(-140, 10), (140, 10), (0, 0)])),
    "trapeze": (["turn:a0=1;reach:d0=1", "turn:a1=1;reach:d2=1", "turn:a4=1;reach:d1=1",
                 "turn:a7=1;reach:d4=1"],
                ("script", "trapeze.script", 4)),
    "cartoon": (["-", "turn:side=1;l_shoulder:out=0.5,up=0.5;gaze:left=1;mouth:smile=1",
                 "tilt:tilt_left=1;mouth:laugh=1;r_shoulder:up=1;r_elbow:bent=1",
                 "blink:shut=1;mouth:cry=1;l_leg:kick=1;lean:bend_right=1"],
                ("drag", "r_hand", [(30, -60), (60, -120), (-20, -150), (0, 0)])),
    "bounce": (["-"], ("run", 4)),
    "arm": (["-", "elbow:e1=1;shoulder:s1=1", "elbow:e3=1;shoulder:s3=1"],
            ("drag", "hand", [(-60, -40), (-120, 40), (0, 0)])),
    "wheel": (["-"], ("drag", "rim", [(80, 0), (160, 0)])),
    "walker": (["-"], ("run", 3)),
}


def render(scene, view):
    png = scene.render().to_png(width=W, height=H, fit=False, view=view,
                                background=(1, 1, 1, 1))
    return Image.open(io.BytesIO(png)).convert("RGB")


def view_of(boxes):
    """One view for a run: the boxes joined, grown a little, centred."""
    b = np.array(boxes)
    x0, y0, x1, y1 = b[:, 0].min(), b[:, 1].min(), b[:, 2].max(), b[:, 3].max()
    s = min((W - 20) / max(x1 - x0, 1), (H - 20) / max(y1 - y0, 1)) / 1.05
    return (s, 0, 0, s, W / 2 - s * (x0 + x1) / 2, H / 2 - s * (y0 + y1) / 2)


def random_state(scene, rng):
    """A random point of every factor: a random simplex, random weights."""
    for f in scene.factors:
        c = scene.factor_complex(f)
        simplex = c.simplices[rng.randrange(len(c.simplices))]
        w = np.array([rng.random() for _ in simplex])
        dense = np.zeros(len(c.symbols))
        for s, x in zip(simplex, w / w.sum()):
            dense[c.symbols.index(s)] = x
        scene.set_factor_weights(f, dense)


def frames_of(name, animation):
    """The animation's scenes, one a frame (the same scene, moved on)."""
    f = scm.File(ROOT / "examples" / f"{name}.json")
    scene = f.scene
    kind = animation[0]
    fps = 15
    if kind == "run":
        for _ in range(int(animation[1] * fps)):
            scene.step(1 / fps)
            yield scene
    elif kind == "script":  # scm-play's script, through the player
        return
    else:  # a drag through waypoints, eased; with time running for drag-run
        point, path = animation[1], animation[2]
        start = scene.tug_point_position(point)
        here = start.copy()
        for dx, dy in path:
            goal = start + np.array([dx, dy], dtype=float)
            for k in range(1, 13):
                u = k / 12
                u = u * u * (3 - 2 * u)
                scene.tug(point, here + (goal - here) * u)
                if kind == "drag-run":
                    scene.step(1 / fps)
                yield scene
            here = goal


def gif(frames, path):
    with tempfile.TemporaryDirectory() as tmp:
        for i, im in enumerate(frames):
            im.save(f"{tmp}/f{i:04d}.png")
        subprocess.run(["ffmpeg", "-loglevel", "error", "-y", "-framerate", "15", "-i",
                        f"{tmp}/f%04d.png", "-vf",
                        "split[a][b];[a]palettegen=max_colors=64[p];[b][p]paletteuse",
                        "-loop", "0", str(path)], check=True)


def script_frames(name, script, seconds):
    """scm-play runs the script; its frames come back as PNGs."""
    player = ROOT / "build" / "src" / "cli" / "scm-play"
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([str(player), str(ROOT / "examples" / f"{name}.json"), "--script",
                        str(ROOT / "examples" / script), "--seconds", str(seconds), "--fps",
                        "15", "--size", f"{W}x{H}", "--frames", tmp], check=True,
                       capture_output=True)
        return [Image.open(p).convert("RGB") for p in sorted(pathlib.Path(tmp).glob("*.png"))]


def sample(name, states, animation, rng):
    scene_file = ROOT / "examples" / f"{name}.json"
    # The chosen states, in one view.
    scenes = []
    for spec in states:
        s = scm.File(scene_file).scene
        if spec != "-":
            s.spec = spec
        scenes.append(s)
    view = view_of([s.render().bounds for s in scenes])
    row = Image.new("RGB", (W * len(scenes), H), "white")
    for i, s in enumerate(scenes):
        row.paste(render(s, view), (i * W, 0))
    row.save(OUT / f"{name}.png")
    # Random reachable states.
    grid = []
    for _ in range(12):
        s = scm.File(scene_file).scene
        random_state(s, rng)
        grid.append(s)
    gview = view_of([s.render().bounds for s in grid])
    sheet = Image.new("RGB", (W * 4, H * 3), "white")
    for i, s in enumerate(grid):
        sheet.paste(render(s, gview), ((i % 4) * W, (i // 4) * H))
    sheet.save(OUT / f"{name}-random.png")
    # The animation.
    if animation[0] == "script":
        frames = script_frames(name, animation[1], animation[2])
    else:
        boxes = [s.render().bounds for s in frames_of(name, animation)]
        aview = view_of(boxes + [scenes[0].render().bounds])
        frames = [render(s, aview) for s in frames_of(name, animation)]
    gif(frames, OUT / f"{name}.gif")
    print(f"gallery: {name}: {len(states)} states, 12 random, {len(frames)} frames")


# The README's picture: one state of each of these, side by side.
BANNER = [("fern", "growth:u2s1=0.6,u2s2=0.2,u1s1=0.2"),
          ("cartoon", "turn:three_quarter=1;r_shoulder:out=0.5,up=0.5;mouth:smile=1;"
                      "gaze:right=0.6,centre=0.4"),
          ("trapeze", "turn:a1=1;reach:d3=1"),
          ("beach", "sun:west=0.7,noon=0.3;castle:towers=1;weather:hazy=0.4,clear=0.6")]


def banner():
    row = Image.new("RGB", (W * len(BANNER), H), "white")
    for i, (name, spec) in enumerate(BANNER):
        s = scm.File(ROOT / "examples" / f"{name}.json").scene
        s.spec = spec
        row.paste(render(s, view_of([s.render().bounds])), (i * W, 0))
    row.save(OUT / "samples.png")


def main():
    if shutil.which("ffmpeg") is None:
        sys.exit("gallery: needs ffmpeg (scripts/gallery installs it)")
    OUT.mkdir(parents=True, exist_ok=True)
    rng = random.Random(2000)  # the paper's year: the same pictures every run
    names = sys.argv[1:] or list(SAMPLES)
    for name in names:
        sample(name, *SAMPLES[name], rng)
    banner()


if __name__ == "__main__":
    main()
