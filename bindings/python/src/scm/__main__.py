"""python -m scm: the scm command (src/cli/scm.c) over the Python bindings,
with the same commands, options, output and exit codes. The C tool is the
reference; bindings/python/tests/test_cli.py checks that they agree."""
import argparse
import errno
import json
import math
import os
import re
import shutil
import stat
import subprocess
import sys

import numpy as np

from . import Error, File, InvalidArgument, IOFailure
from ._graphic import HAS_CAIRO, Graphic
from ._scm_cffi import lib

EXIT_REFUSED, EXIT_USAGE, EXIT_IO = 1, 2, 3
COMMANDS = ("validate", "info", "eval", "render", "tug", "animate")


class Usage(Exception):
    pass


def _parser():
    p = argparse.ArgumentParser(
        prog="python -m scm",
        description="Scene files (docs/format.md): check, inspect, evaluate, render, tug "
                    "and animate. The same commands, options, output and exit codes as "
                    "the scm tool (src/cli/scm.c), which is the reference: where they "
                    "differ, this one is wrong.",
        epilog="SPEC: factor:symbol=weight,symbol=weight;factor2:symbol=1 (default: the "
               "scene's own state). Exit codes: 0 success, 1 refused (reason on stderr), "
               "2 bad usage, 3 a file could not be read or written.")
    p.add_argument("command", choices=COMMANDS,
                   help="validate: check the file (warns of non-antisymmetric differences); "
                        "info: factors, models, tug points, clips; eval: every model's "
                        "configuration; render: a picture; tug: drag a tug point; animate: "
                        "play a clip or the behaviours into frames, an .svg or a video")
    p.add_argument("file", help="the scene file")
    p.add_argument("--json", action="store_true", help="info, eval, tug: print JSON")
    p.add_argument("--no-fit", action="store_true",
                   help="render: one picture unit a pixel instead of fitting the view")
    p.add_argument("--behaviors", action="store_true",
                   help="animate: run the scene's behaviours")
    p.add_argument("--no-loop", action="store_true",
                   help="animate: play the clip once (it holds its last key)")
    p.add_argument("--state", metavar="SPEC", help="start from this state (see SPEC)")
    p.add_argument("-o", "--output", metavar="OUT",
                   help="render/tug: OUT.png, .svg or .pdf; animate: a folder of PNG frames, "
                        "an .svg, or a video (.mp4, .webm, .gif) with ffmpeg")
    p.add_argument("--point", metavar="NAME", help="tug: the tug point to drag")
    p.add_argument("--animate", metavar="OUT",
                   help="tug: write the drag as an animation, a frame a move (as animate)")
    p.add_argument("--clip", metavar="NAME", help="animate: the clip to play (it loops)")
    p.add_argument("--size", default="512x512", metavar="WxH",
                   help="render, animate: picture size (default 512x512)")
    p.add_argument("--to", metavar="X,Y", help="tug: where the point goes")
    p.add_argument("--steps", default="20", metavar="N",
                   help="tug: N equal moves, one tug call each, as a mouse drags (default "
                        "20); every call ends at a local optimum, more moves follow a "
                        "curved path more closely, --steps 1 jumps")
    p.add_argument("--max-iterations", metavar="N",
                   help="tug: cap on each call's steps inside a zone (default 500)")
    p.add_argument("--seconds", type=float, metavar="S", help="animate: duration, up to 3600")
    p.add_argument("--fps", type=float, metavar="F",
                   help="animate: frames a second, 1 to 240 (at most 100000 frames)")
    return p


def _size(text):
    m = re.fullmatch(r"(\d+)x(\d+)", text)
    if not m or not (0 < int(m[1]) <= 16384 and 0 < int(m[2]) <= 16384):
        raise Usage("--size takes WxH, e.g. 640x480")
    return int(m[1]), int(m[2])


def _mode_suffix(mode):
    return "" if mode == "conservative" else f" ({mode})"


def warn_symmetric_differences(scene):
    """Warns of non-conservative differences with a symmetric part (as the
    C tool does): there even a move of length 0 adds lambda^T dx lambda."""
    warnings = 0
    for m, mname in enumerate(scene.models):
        model = scene.model(m)
        space = model.space
        for p, pname in enumerate(model.param_names):
            if model.mode(p) != "non-conservative":
                continue
            for zone in model.data_zones(p):
                dx, _ = model.zone_differences(p, zone)
                corners = space.zone_corners(zone)
                scale = float(np.abs(dx).max()) if dx.size else 0.0
                worst, wa, wb = 0.0, 0, 0
                for a in range(len(corners)):
                    for b in range(a + 1, len(corners)):
                        if abs(dx[a, b] + dx[b, a]) > worst:
                            worst, wa, wb = abs(dx[a, b] + dx[b, a]), a, b
                if worst > 1e-12 * scale:
                    va, vb = ("(" + ", ".join(space.vertex_symbols(corners[c])) + ")"
                              for c in (wa, wb))
                    print(f"scm: warning: model '{mname}', parameter '{pname}': the "
                          f"differences of the zone with corners {va} and {vb} are not "
                          f"antisymmetric (dx + dx' = {dx[wa, wb] + dx[wb, wa]:g} there): "
                          f"every move adds their symmetric part, even a move of length 0",
                          file=sys.stderr)
                    warnings += 1
    return warnings


def _behaviors(f, path):
    """Each behaviour's entry of the file, "name" None when it has none (as
    scm info: the library keeps no kind or target a caller can read)."""
    with open(path, encoding="utf-8") as src:
        entries = json.load(src).get("behaviors", [])
    if len(entries) != f.scene.behavior_count:
        print(f"scm: {path} changed while it was read (its behaviours are not the ones it "
              "was loaded with)", file=sys.stderr)
        return None
    return [dict(e, name=e.get("name")) for e in entries]


def _member(entry, key):
    v = entry[key]
    if isinstance(v, str):
        return v
    if isinstance(v, list):
        return "[" + ", ".join(f"{x:g}" for x in v) + "]"
    return f"{v:g}"


def _behavior_line(b, i):
    head = f"behaviour {b['name']}" if b["name"] is not None else f"behaviour #{i}"
    if b["kind"] == "oscillator":
        period = b.get("period", lib.scm_oscillator_default_def().period)  # the library's
        what = f"on factor {_member(b, 'factor')}, period {period:g} s"
    elif b["kind"] == "mass_spring":
        anchor = _member(b, "anchor") if "anchor" in b else "where the mass starts"
        what = f"on tug point {_member(b, 'tug_point')}, anchor {anchor}"
    else:
        what = (f"of model {_member(b, 'model')}, factor {_member(b, 'factor')}"
                + (", ballistic" if b.get("ballistic") is True else ""))
    return f"{head}: {b['kind']} {what}"


def info(f, args):
    sc = f.scene
    doc = {"factors": [], "models": [], "draw_order": sc.draw_order, "tug_points": [],
           "clips": [], "behaviors": _behaviors(f, args.file)}
    if doc["behaviors"] is None:
        return EXIT_IO
    for name in sc.factors:
        c = sc.factor_complex(name)
        doc["factors"].append({"name": name, "symbols": list(c.symbols),
                               "simplices": [list(s) for s in c.simplices]})
    for name in sc.models:
        m = sc.model(name)
        doc["models"].append({"name": name, "factors": list(m.space.factor_names),
                              "parameters": list(m.param_names),
                              "modes": [m.mode(p) for p in range(m.param_count)],
                              "attach": sc.attachment(name)})
    for i, name in enumerate(sc.tug_points):
        doc["tug_points"].append({"name": name, "model": sc.models[sc.tug_point_model(i)]})
    for name, clip in f.clips.items():
        doc["clips"].append({"name": name, "duration": clip.duration})
    if args.json:
        print(json.dumps(doc, indent=2))
        return 0
    for fa in doc["factors"]:
        print(f"factor {fa['name']}: {len(fa['symbols'])} symbols, simplices "
              f"{json.dumps(fa['simplices'], separators=(',', ':'))}")
    for mo in doc["models"]:
        params = "".join(f" {p}{_mode_suffix(m)}" for p, m in zip(mo["parameters"], mo["modes"]))
        print(f"model {mo['name']} over {json.dumps(mo['factors'], separators=(',', ':'))}:"
              f"{params}")
    for mo in doc["models"]:
        a = mo["attach"]
        if a is not None:
            where = f"point {a['point']}" if a["point"] is not None else f"frame {a['frame']}"
            print(f"model {mo['name']} rides on {a['parent']}, {where}"
                  f"{'' if a['parent_follows'] else ' (the parent does not follow)'}")
    if doc["draw_order"]:
        print("draw order: " + " ".join(doc["draw_order"]))
    for p in doc["tug_points"]:
        print(f"tug point {p['name']} on {p['model']}")
    for c in doc["clips"]:
        print(f"clip {c['name']}: {c['duration']:g} s")
    for i, b in enumerate(doc["behaviors"]):
        print(_behavior_line(b, i))
    return 0


def evaluate(f, args):
    sc = f.scene
    models = {}
    for name in sc.models:
        x = sc.eval(name)
        models[name] = dict(zip(sc.model(name).param_names, x.tolist()))
        if not args.json:
            for p, v in models[name].items():
                print(f"{name}.{p} = {v:.17g}")
    if args.json:
        print(json.dumps({"models": models}, indent=2))
    return 0


def _render_options(args):
    w, h = _size(args.size)
    return dict(width=w, height=h, margin=0.05 * min(w, h), fit=not args.no_fit,
                background=(1, 1, 1, 1))


def _drag_markers(start, to, at, s):
    """What a drag did (as the C tool draws it): a grey line from where the
    point was to the target, a red cross at the target, a blue ring where
    the point is now; size s in picture units."""
    g = Graphic([])
    grey, red, blue = (0.5, 0.5, 0.5, 0.8), (0.85, 0.1, 0.1, 1), (0.1, 0.3, 0.9, 1)
    line = dict(cap="round", join="round")
    g.add_path([("M", *start), ("L", *to)], stroke=grey, stroke_width=s / 10, **line)
    g.add_path([("M", to[0] - s / 2, to[1] - s / 2), ("L", to[0] + s / 2, to[1] + s / 2)],
               stroke=red, stroke_width=s / 6, **line)
    g.add_path([("M", to[0] - s / 2, to[1] + s / 2), ("L", to[0] + s / 2, to[1] - s / 2)],
               stroke=red, stroke_width=s / 6, **line)
    r, k, (x, y) = s / 2, 0.5523 * s / 2, at
    g.add_path([("M", x + r, y), ("C", x + r, y + k, x + k, y + r, x, y + r),
                ("C", x - k, y + r, x - r, y + k, x - r, y),
                ("C", x - r, y - k, x - k, y - r, x, y - r),
                ("C", x + k, y - r, x + r, y - k, x + r, y), ("Z",)],
               stroke=blue, stroke_width=s / 6, **line)
    return g.render()


def render_to(scene, out, args, overlay=None):
    if not HAS_CAIRO:
        print("scm: this libscm was built without cairo: cannot render", file=sys.stderr)
        return EXIT_REFUSED
    if out.rsplit(".", 1)[-1] not in ("png", "svg", "pdf"):
        raise Usage("-o takes a .png, .svg or .pdf file")
    try:
        picture = scene.render()
        if overlay is not None:
            picture.append(overlay)
        picture.save(out, **_render_options(args))
    except OSError as e:
        print(f"scm: cannot write {out}: {e.strerror}", file=sys.stderr)
        return EXIT_IO
    return 0


def _state_json(sc):
    state = {}
    for name in sc.factors:
        c = sc.factor_complex(name)
        simplex, w = sc.factor(name)
        members = c.simplices[simplex]
        state[name] = {"simplex": list(members),
                       "weights": {s: float(w[c.symbols.index(s)]) for s in members}}
    return state


def _bad_value(option, expected, got):
    return Usage(f"{option} takes {expected}, got '{got}'")


def _count(option, text, lo, hi):
    """A whole number in [lo, hi], the whole text (as the C tool's strtol)."""
    if text is None:
        return None
    if not re.fullmatch(r"\s*[+-]?\d+", text) or not lo <= int(text) <= hi:
        raise _bad_value(option, f"a whole number from {lo} to {hi}", text)
    return int(text)


def _pair(text):
    """Exactly two numbers X,Y (as the C tool's strtod)."""
    number = r"\s*[+-]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|inf(?:inity)?|nan)"
    m = re.fullmatch(f"({number}),({number})", text, re.IGNORECASE)
    if not m:
        raise _bad_value("--to", "X,Y (two numbers), e.g. 120,40", text)
    to = [float(m[1]), float(m[2])]
    if not all(math.isfinite(v) for v in to):
        raise _bad_value("--to", "finite numbers", text)
    return np.array(to)


def _drag(sc, args, start, options, each):
    """The drag as a mouse makes it: N equal moves, one tug call each, each(sc,
    move) before the first and after every move. (last report, steps,
    zones, restarts), or None when the moves overflow (said)."""
    to, moves = args.to_xy, args.moves
    report, steps, zones, restarts = None, 0, 0, 0
    if each:
        each(sc, 0)
    with np.errstate(over="ignore", invalid="ignore"):
        for i in range(1, moves + 1):
            goal = start + (to - start) * i / moves
            if not np.all(np.isfinite(goal)):
                print(f"scm: --to {to[0]:g},{to[1]:g} is too far from the point at "
                      f"{start[0]:g},{start[1]:g}: the drag's moves overflow", file=sys.stderr)
                return None
            report = sc.tug(args.point, goal, **options)
            steps += report.steps
            zones += report.zones_entered
            restarts += report.restarts
            if each:
                each(sc, i)
    return report, steps, zones, restarts


def tug(f, args):
    if args.point is None or args.to is None:
        raise Usage("tug needs --point NAME and --to X,Y")
    if args.output and args.output.rsplit(".", 1)[-1] not in ("png", "svg", "pdf"):
        raise Usage("-o takes a .png, .svg or .pdf file")  # before --animate writes
    sc = f.scene
    start = sc.tug_point_position(args.point)
    to, moves = args.to_xy, args.moves
    options = {} if args.max_iter is None else {"max_iterations": args.max_iter}
    if args.animate is not None:  # the same drag, drawn: a fresh copy first, for the view
        if not HAS_CAIRO:
            print("scm: this libscm was built without cairo: cannot animate", file=sys.stderr)
            return EXIT_REFUSED
        copy = File(args.file)
        if args.state is not None:
            copy.scene.spec = args.state
        boxes = []
        if _drag(copy.scene, args, start, options, lambda s, i: boxes.append(
                s.render().bounds)) is None:
            return EXIT_REFUSED
        box = None
        for b in boxes:
            box = _join(box, b)
        o = _render_options(args)
        _fixed_view(box or [0, 0, 1, 1], 1.1, o)
        fps = args.fps or 15
        try:
            sink = _Frames(args.animate, o, fps, (moves + 1) / fps, True)
        except _Refused as e:
            print(e, file=sys.stderr)
            return EXIT_REFUSED
        try:
            result = _drag(sc, args, start, options, lambda s, i: sink.write(s.render(), i))
        except Exception:
            sink.abandon()
            raise
        status = sink.close()
        if status:
            return status
        if not args.json:
            print(f"{moves + 1} frames written to {args.animate} (the drag)")
    else:
        result = _drag(sc, args, start, options, None)
    if result is None:
        return EXIT_REFUSED
    report, steps, zones, restarts = result
    at = sc.tug_point_position(args.point)
    if args.json:
        print(json.dumps({"state": _state_json(sc), "point": at.tolist(),
                          "residual": report.residual_after, "stop": report.stop,
                          "steps": steps, "zones_entered": zones, "restarts": restarts,
                          "stationarity": report.stationarity, "moves": moves}, indent=2))
    else:
        print(f"{sc.spec}\nresidual {report.residual_after:.3g} (point at {at[0]:.6g}, "
              f"{at[1]:.6g})")
        if report.stop == "stalled":
            print("stopped short: a local optimum, no move brings the point closer")
        elif report.stop == "iteration_limit":
            print("stopped short: the last move hit the iteration limit (raise "
                  "--max-iterations or --steps)")
    if not args.output:
        return 0
    if not HAS_CAIRO:
        return render_to(sc, args.output, args)
    # The picture shows the drag: where the point was, the target and where
    # it is, the view fitted to all of it.
    x0, y0, x1, y1 = sc.render().bounds  # with start and target
    x0, y0 = min(x0, start[0], to[0]), min(y0, start[1], to[1])
    x1, y1 = max(x1, start[0], to[0]), max(y1, start[1], to[1])
    size = 0.03 * math.hypot(x1 - x0, y1 - y0) or 10
    return render_to(sc, args.output, args, _drag_markers(start, to, at, size))


def _fixed_view(box, room, o):
    """A fixed view holding box grown `room` times (as src/cli/view.h)."""
    x0, y0, x1, y1 = box
    bw = x1 - x0 if x1 - x0 > 0 else 1
    bh = y1 - y0 if y1 - y0 > 0 else 1
    w, h, margin = o["width"], o["height"], o["margin"]
    s = min((w - 2 * margin) / (room * bw), (h - 2 * margin) / (room * bh))
    o["fit"] = False
    o["view"] = (s, 0, 0, s, w / 2 - s * (x0 + x1) / 2, h / 2 - s * (y0 + y1) / 2)


MAX_FRAMES = 100000


def _start_animation(f, args):
    """The clip animate plays (if any), on f's scene, at the --state already."""
    sc = f.scene
    if args.clip:
        sc.play_clip(f.clip(args.clip), start=sc.time, loop=not args.no_loop)


def _animation_box(args, frames):
    """The box every frame covers: the animation run on a fresh copy."""
    copy = File(args.file)
    if args.state is not None:  # as main set the file's own
        copy.scene.spec = args.state
    _start_animation(copy, args)
    box = None
    for i in range(frames):
        if i > 0:
            copy.scene.step(1 / args.fps)
        dl = copy.scene.render()
        if len(dl) == 0:
            continue
        b = dl.bounds
        box = list(b) if box is None else [min(box[0], b[0]), min(box[1], b[1]),
                                           max(box[2], b[2]), max(box[3], b[3])]
    return box or [0, 0, 1, 1]


def _frame_svg(svg, frame, fps):
    """One frame of an animated SVG: shown for 1/fps s, ids made unique."""
    body = svg[svg.index("<svg"):]
    body = re.sub(r'id="', f'id="f{frame}-', body)
    body = re.sub(r'([("])#', rf'\1#f{frame}-', body)
    return (f'<g visibility="hidden">\n<set attributeName="visibility" to="visible" '
            f'begin="{frame / fps:g}s;all.end+{frame / fps:g}s" dur="{1 / fps:g}s"/>\n'
            f"{body}</g>\n")


class _Output:
    """Where an atomic write of out lands, as scm_cairo_write_file and the
    C tool's sink do it: a temporary beside the target (ending as it does:
    ffmpeg takes the format from the extension), renamed over it when
    complete; through a symbolic link the file it points to is replaced
    (the link stays) and keeps its permissions. What is not a regular file
    (a device, a FIFO) is written in place."""

    def __init__(self, out):
        try:
            info = os.stat(out)
        except OSError:
            info = None
        self.out = out
        self.in_place = info is not None and not stat.S_ISREG(info.st_mode)
        regular = info is not None and not self.in_place
        self.mode = stat.S_IMODE(info.st_mode) if regular else None
        self.target = os.path.realpath(out) if regular else out
        root, ext = os.path.splitext(self.target)
        self.path = self.target if self.in_place else f"{root}.tmp-{os.getpid()}{ext}"

    def commit(self):
        """The finished file in place of the target."""
        if self.path == self.target:
            return
        try:
            if self.mode is not None:
                os.chmod(self.path, self.mode)
            os.replace(self.path, self.target)
        except OSError:
            self.discard()
            raise

    def discard(self):
        """What a failed write left is removed; the target is untouched."""
        if self.path != self.target:
            try:
                os.remove(self.path)
            except FileNotFoundError:
                pass


def _write_text(output, text):
    """text into output.path, flushed to the disk (a full disk fails here,
    not later); the temporary is removed when that fails."""
    try:
        with open(output.path, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            if not output.in_place:
                os.fsync(fh.fileno())
    except OSError:
        output.discard()
        raise


class _Frames:
    """Where an animation's frames go (as the C tool's sink): a folder of
    PNGs (each replaced atomically), an animated SVG or a video through
    ffmpeg (both written beside the target, replaced when complete)."""

    def __init__(self, out, o, fps, seconds, loop):
        self.out, self.o, self.fps, self.written = out, o, fps, 0
        self.folder = "." not in os.path.basename(out)
        self.video = self.svg = self.output = None
        self.made_folder = False
        if self.folder:
            # One folder, as the C tool's mkdir: a missing parent is a
            # failed write (exit 3), not a tree made on the way.
            try:
                os.mkdir(out)
                self.made_folder = True
            except FileExistsError:
                pass
        elif out.rsplit(".", 1)[-1] == "svg":
            self.output = _Output(out)
            begin = "0s;all.end" if loop else "0s"
            self.svg = [f'<?xml version="1.0"?>\n<svg xmlns="http://www.w3.org/2000/svg" '
                        f'xmlns:xlink="http://www.w3.org/1999/xlink" width="{o["width"]}" '
                        f'height="{o["height"]}">\n<animate id="all" attributeName="x" '
                        f'from="0" to="0" begin="{begin}" dur="{seconds:g}s"/>\n']
        else:
            if shutil.which("ffmpeg") is None:
                raise _Refused(f"scm: writing {out} needs ffmpeg, which is not installed "
                               "(write a folder of PNG frames or an .svg instead)")
            self.output = _Output(out)
            # An argument vector, no shell; "file:" so that no name is read
            # as an option ("-x.mp4") or another protocol ("pipe:x.mp4").
            self.video = subprocess.Popen(
                ["ffmpeg", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgba",
                 "-s", f"{o['width']}x{o['height']}", "-r", f"{fps:g}", "-i", "pipe:0",
                 "-pix_fmt", "yuv420p", f"file:{self.output.path}"], stdin=subprocess.PIPE)

    def write(self, dl, i):
        if self.folder:
            dl.save(os.path.join(self.out, f"frame-{i:05d}.png"), **self.o)
            self.written = i + 1
        elif self.svg is not None:
            self.svg.append(_frame_svg(dl.to_svg(**self.o), i, self.fps))
        else:
            self.video.stdin.write(dl.to_rgba(**self.o).tobytes())

    def abandon(self):
        """Nothing half-written is left behind."""
        if self.folder:
            for i in range(self.written):
                os.remove(os.path.join(self.out, f"frame-{i:05d}.png"))
            if self.made_folder:
                os.rmdir(self.out)
        elif self.video is not None:
            self.video.kill()
            self.video.wait()
            self.output.discard()

    def close(self):
        """0, or an exit status (said); a failure removes what was written."""
        try:
            if self.video is not None:
                try:
                    self.video.stdin.close()
                finally:
                    code = self.video.wait()
                if code != 0:
                    print(f"scm: ffmpeg failed writing {self.out}", file=sys.stderr)
                    self.output.discard()
                    return EXIT_IO
            elif self.svg is not None:
                _write_text(self.output, "".join(self.svg) + "</svg>\n")
            if self.output is not None:
                self.output.commit()
        except OSError as e:
            if self.output is not None:
                self.output.discard()
            print(f"scm: cannot write {self.out}: {e.strerror}", file=sys.stderr)
            return EXIT_IO
        return 0


class _Refused(Exception):
    """A refusal already worded: print it, exit 1."""


def _join(box, b):
    return list(b) if box is None else [min(box[0], b[0]), min(box[1], b[1]),
                                        max(box[2], b[2]), max(box[3], b[3])]


def animate(f, args):
    if not HAS_CAIRO:
        print("scm: this libscm was built without cairo: cannot animate", file=sys.stderr)
        return EXIT_REFUSED
    if not args.output or args.fps is None or args.seconds is None or \
            (not args.clip and not args.behaviors):  # their values were checked in _run
        raise Usage("animate needs (--clip NAME | --behaviors) --seconds S --fps F -o OUT")
    if not args.seconds * args.fps <= MAX_FRAMES:
        raise Usage(f"--seconds {args.seconds:g} x --fps {args.fps:g} is more than "
                    f"{MAX_FRAMES} frames")
    sc, out = f.scene, args.output
    frames = math.ceil(args.seconds * args.fps)
    _start_animation(f, args)
    o = _render_options(args)
    _fixed_view(_animation_box(args, frames), 1.1, o)  # one view for every frame
    try:
        sink = _Frames(out, o, args.fps, args.seconds, not args.no_loop)
    except _Refused as e:
        print(e, file=sys.stderr)
        return EXIT_REFUSED
    try:
        for i in range(frames):
            if i > 0:
                sc.step(1 / args.fps)
            sink.write(sc.render(), i)
    except Exception:
        sink.abandon()
        raise
    status = sink.close()
    if status:
        return status
    what = "behaviours" if not args.clip else "the clip once" if args.no_loop else \
        "the clip loops"
    print(f"{frames} frames written to {out} ({what})")
    return 0


class _WatchedStdout:
    """stdout, remembering its first failed write: argparse's --help
    swallows the OSError, and a print that fails mid-run is the same
    failure as the flush at the end (one message, exit 3)."""

    def __init__(self, stream):
        self.stream, self.error = stream, None

    def write(self, text):
        try:
            return self.stream.write(text)
        except OSError as e:
            self.error = self.error or e
            raise

    def flush(self):
        try:
            self.stream.flush()
        except OSError as e:
            self.error = self.error or e
            raise

    def __getattr__(self, name):
        return getattr(self.stream, name)


class _ClosedStdout:
    """What sys.stdout is None stands for: every write fails."""

    def write(self, text):
        raise OSError(errno.EBADF, os.strerror(errno.EBADF))

    def flush(self):
        pass


def main(argv=None):
    real = sys.stdout
    # Python's stdout is None when fd 1 was closed: what is printed there is
    # a failed write too, as the C tool's EBADF.
    sys.stdout = watched = _WatchedStdout(real if real is not None else _ClosedStdout())
    try:
        status = _run(argv)
        try:
            watched.flush()
        except OSError:
            pass  # watched.error has it
    finally:
        sys.stdout = real
    return _finish_output(status, watched.error)


def _finish_output(status, error):
    """What did not reach stdout (a full disk, a closed file) is a failed
    write, not a success (as the C tool): status, or EXIT_IO (said) when it
    was 0."""
    if error is None:
        return status
    print(f"scm: writing the output failed: {error.strerror}", file=sys.stderr)
    try:
        if sys.stdout is not None:
            sys.stdout.flush()
    except OSError:
        # What is still buffered cannot go anywhere: without this, Python's
        # own flush at exit fails again and changes the exit code to 120.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    return status or EXIT_IO


def _run(argv):
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:
        return EXIT_USAGE if e.code else 0
    try:
        # The command line is checked before the file is read, as the C tool does.
        args.moves = _count("--steps", args.steps, 1, 100000)
        args.max_iter = _count("--max-iterations", args.max_iterations, 1, 1000000)
        args.to_xy = _pair(args.to) if args.to is not None else None
        if args.seconds is not None and not 0 < args.seconds <= 3600:
            raise Usage("--seconds takes a duration in (0, 3600]")
        if args.fps is not None and not 1 <= args.fps <= 240:
            raise Usage("--fps takes a frame rate from 1 to 240")
    except Usage as e:
        print(f"scm: {e} (scm --help lists the options)", file=sys.stderr)
        return EXIT_USAGE
    try:
        f = File(args.file)
        if args.state is not None:
            try:
                f.scene.spec = args.state
            except InvalidArgument as e:  # malformed: usage, one line
                print(f"scm: --state: {e}", file=sys.stderr)
                return EXIT_USAGE
        if args.command == "validate":
            warnings = warn_symmetric_differences(f.scene)
            plural = "" if warnings == 1 else "s"
            print(f"{args.file}: valid" + (f" ({warnings} warning{plural})" if warnings else ""))
            return 0
        if args.command == "render":
            if not args.output:
                raise Usage("render needs -o OUT")
            return render_to(f.scene, args.output, args)
        return {"info": info, "eval": evaluate, "tug": tug, "animate": animate}[args.command](
            f, args)
    except Usage as e:
        print(f"scm: {e} (scm --help lists the options)", file=sys.stderr)
        return EXIT_USAGE
    except IOFailure as e:
        print(f"scm: {e}", file=sys.stderr)
        return EXIT_IO
    except Error as e:
        print(f"scm: {e}", file=sys.stderr)
        return EXIT_REFUSED
    except OSError as e:
        if e is not getattr(sys.stdout, "error", None):  # stdout's: said at the end
            print(f"scm: {e}", file=sys.stderr)
        return EXIT_IO


if __name__ == "__main__":
    sys.exit(main())
