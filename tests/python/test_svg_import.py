"""scm-import-svg: Inkscape layers become example configurations; a
rendered vertex state reproduces its layer's drawing; structure mismatches
are reported by layer, path and segment."""
import json
import pathlib
import re
import subprocess
import sys

import cairosvg
import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
IMPORTER = ROOT / "bindings" / "python" / "src" / "scm" / "svg_import.py"
DATA = pathlib.Path(__file__).parent / "data"


def importer(*args):
    return subprocess.run([sys.executable, str(IMPORTER), *map(str, args)],
                          capture_output=True, text=True)


def png_pixels(data):
    """RGBA pixels of PNG bytes, through cairo (the same reader as for
    references), as floats in [0, 1] over a white background."""
    import cairocffi as cairo
    import io
    surface = cairo.ImageSurface.create_from_png(io.BytesIO(data))
    w, h = surface.get_width(), surface.get_height()
    buf = np.frombuffer(surface.get_data(), dtype=np.uint8).reshape(h, surface.get_stride())
    argb = buf[:, :4 * w].reshape(h, w, 4).astype(float) / 255
    alpha = argb[..., 3:4]
    rgb = argb[..., 2::-1]  # BGRA in memory on little-endian machines
    return rgb + (1 - alpha)  # premultiplied over white


def layer_only(svg_text, label):
    """The drawing with only the layer `label` shown."""
    def shown(match):
        tag = match.group(0)
        tag = re.sub(r'\sstyle="display:none"', "", tag)
        if f'inkscape:label="{label}"' not in tag:
            tag = re.sub(r"^<g\s", '<g style="display:none" ', tag)
        return tag
    return re.sub(r'<g\s[^>]*inkscape:groupmode="layer"[^>]*>', shown, svg_text)


def test_layers_become_configurations(tmp_path, scm_tool):
    out = tmp_path / "blob.json"
    p = importer(DATA / "blob.svg", "-o", out)
    assert p.returncode == 0, p.stderr
    scene = json.loads(out.read_text())
    assert scene["factors"] == [{"name": "pose", "symbols": ["small", "big"],
                                 "simplices": [["small", "big"]]}]
    model = scene["models"][0]
    assert len(model["vertices"]) == 2  # the hidden layer counts
    assert all(len(v) == len(model["parameters"]) for v in model["vertices"])
    items = model["graphic"]["items"]
    assert [set(i["path"]["ops"].split()) for i in items] == [{"M", "C", "Z"}] * 2
    assert "stroke" in items[0]["path"] and "stroke" not in items[1]["path"]
    subprocess.run([scm_tool, "validate", out], check=True, capture_output=True)


@pytest.mark.parametrize("label", ["small", "big"])
def test_vertex_renders_like_its_layer(tmp_path, scm_tool, label):
    out = tmp_path / "blob.json"
    assert importer(DATA / "blob.svg", "-o", out).returncode == 0
    png = tmp_path / f"{label}.png"
    subprocess.run([scm_tool, "render", out, "--state", f"pose:{label}=1", "--size",
                    "200x120", "--no-fit", "-o", png], check=True, capture_output=True)
    ours = png_pixels(png.read_bytes())
    theirs = png_pixels(cairosvg.svg2png(
        bytestring=layer_only((DATA / "blob.svg").read_text(), label).encode(),
        output_width=200, output_height=120))
    assert ours.shape == theirs.shape
    differing = (np.abs(ours - theirs).max(axis=2) > 0.1).mean()
    assert differing < 0.01, f"{differing:.2%} of the pixels differ"
    assert (np.abs(ours - 1).max(axis=2) > 0.1).mean() > 0.02  # something was drawn


def test_mismatch_is_reported_precisely(tmp_path):
    p = importer(DATA / "blob-mismatch.svg", "-o", tmp_path / "x.json")
    assert p.returncode == 1
    assert "layer 'two', path 'b'" in p.stderr and "layer 'one' ('a')" in p.stderr
    assert "segment" in p.stderr


def test_mapping_file(tmp_path):
    mapping = {"factors": [{"name": "size", "symbols": ["s", "b"], "simplices": [["s", "b"]]}],
               "layers": {"big": {"size": "b"}, "small": {"size": "s"}}}
    (tmp_path / "map.json").write_text(json.dumps(mapping))
    out = tmp_path / "blob.json"
    p = importer(DATA / "blob.svg", "-o", out, "--map", tmp_path / "map.json")
    assert p.returncode == 0, p.stderr
    scene = json.loads(out.read_text())
    assert scene["factors"] == mapping["factors"]
    bad = dict(mapping, layers={"small": {"size": "s"}})
    (tmp_path / "bad.json").write_text(json.dumps(bad))
    p = importer(DATA / "blob.svg", "-o", out, "--map", tmp_path / "bad.json")
    assert p.returncode == 1 and "no layer for the vertex ('b',)" in p.stderr


INKSCAPE_DATA = DATA / "inkscape"  # written by Inkscape itself (make.sh)


def render_and_compare(tmp_path, scm_tool, svg, label, size, drawn=0.02):
    out = tmp_path / "scene.json"
    p = importer(svg, "-o", out)
    assert p.returncode == 0, p.stderr
    png = tmp_path / f"{label}.png"
    subprocess.run([scm_tool, "render", out, "--state", f"pose:{label}=1", "--size",
                    f"{size[0]}x{size[1]}", "--no-fit", "-o", png], check=True,
                   capture_output=True)
    ours = png_pixels(png.read_bytes())
    theirs = png_pixels(cairosvg.svg2png(bytestring=layer_only(svg.read_text(), label).encode(),
                                         output_width=size[0], output_height=size[1]))
    assert ours.shape == theirs.shape
    differing = (np.abs(ours - theirs).max(axis=2) > 0.1).mean()
    assert differing < 0.01, f"{svg.name} {label}: {differing:.2%} of the pixels differ"
    assert (np.abs(ours - 1).max(axis=2) > 0.1).mean() > drawn  # something was drawn
    return json.loads(out.read_text())


@pytest.mark.parametrize("name,labels,size", [
    ("shapes", ["calm", "surprised"], (200, 120)),      # every shape kind, a use clone
    ("paint", ["one", "two"], (756, 454)),              # mm, opacity, joins, rule, dashes
    ("restacked", ["day", "night"], (200, 120)),        # the same labels in another order
    ("gradients", ["early", "late"], (200, 120)),       # linear, radial, href chains, units
])
def test_inkscape_files_render_like_their_layers(tmp_path, scm_tool, name, labels, size):
    for label in labels:
        scene = render_and_compare(tmp_path, scm_tool, INKSCAPE_DATA / f"{name}.svg", label,
                                   size)
    names = {t["name"] for t in scene["tug_points"]}
    if name == "shapes":
        assert names == {"nose"}  # marked by a tug: circle, not drawn
        params = scene["models"][0]["parameters"]
        assert "left_eye.p0.x" in params and "hat.fill.r" not in params  # by label; constants
    if name == "restacked":  # matched by label: the sun is drawn first in both
        items = scene["models"][0]["graphic"]["items"]
        assert items[0]["path"]["points"][0][0].startswith("sun.")


def test_unsupported_elements_are_refused_or_listed(tmp_path):
    p = importer(INKSCAPE_DATA / "text.svg", "-o", tmp_path / "x.json")
    assert p.returncode == 1 and "text 'title'" in p.stderr
    assert "Path > Object to Path" in p.stderr and "--skip-unsupported" in p.stderr
    assert not (tmp_path / "x.json").exists()
    p = importer(INKSCAPE_DATA / "text.svg", "-o", tmp_path / "x.json", "--skip-unsupported")
    assert p.returncode == 0, p.stderr
    assert "skipped text 'title' in layer 'a'" in p.stderr


def test_missing_and_extra_paths_are_named(tmp_path):
    p = importer(INKSCAPE_DATA / "missing.svg", "-o", tmp_path / "x.json")
    assert p.returncode == 1
    assert "layer 'b' lacks 'right eye'; has 'mole', which layer 'a' lacks" in p.stderr


def test_the_command_never_shows_a_traceback(tmp_path):
    bad = tmp_path / "bad.svg"
    bad.write_text("<svg><g")
    p = importer(bad, "-o", tmp_path / "x.json")
    assert p.returncode == 1 and "Traceback" not in p.stderr and "bad.svg" in p.stderr
    p = importer(tmp_path / "nowhere.svg", "-o", tmp_path / "x.json")
    assert p.returncode == 3 and "Traceback" not in p.stderr and "nowhere.svg" in p.stderr
    p = importer(DATA / "blob.svg", "-o", tmp_path / "no" / "such" / "x.json")
    assert p.returncode == 3 and "cannot write" in p.stderr
    (tmp_path / "map.json").write_text("{nope")
    p = importer(DATA / "blob.svg", "-o", tmp_path / "x.json", "--map", tmp_path / "map.json")
    assert p.returncode == 1 and "map.json:1:2" in p.stderr
    assert importer("-o").returncode == 2
    p = importer("--help")
    assert p.returncode == 0 and "tug:NAME" in p.stdout and "Mapping file" in p.stdout
    assert "Object to Path" in p.stdout and "--watch" in p.stdout


def test_gradients_change_between_layers(tmp_path):
    out = tmp_path / "g.json"
    assert importer(INKSCAPE_DATA / "gradients.svg", "-o", out).returncode == 0
    items = json.loads(out.read_text())["models"][0]["graphic"]["items"]
    sky, sun = items[0]["path"]["fill"], items[1]["path"]["fill"]
    assert len(sky["linear"]) == 4 and len(sky["stops"]) == 2
    assert len(sun["radial"]) == 6 and len(sun["stops"]) == 3
    assert any(isinstance(v, str) for v in sky["linear"])  # its end points move


def test_arcs_become_cubics_within_the_stated_bound(tmp_path):
    """The help promises arcs within 3e-6 of the radius: the imported head
    (a circle of radius 40 about (60, 60) in the first layer) stays on it."""
    out = tmp_path / "s.json"
    assert importer(INKSCAPE_DATA / "shapes.svg", "-o", out).returncode == 0
    model = json.loads(out.read_text())["models"][0]
    values = dict(zip(model["parameters"], model["vertices"][0]))  # the "calm" layer
    path = model["graphic"]["items"][0]["path"]
    pts = np.array([[values.get(c, c) for c in p] for p in path["points"]], dtype=float)
    ops, k, worst = path["ops"].split(), 1, 0.0
    for op in ops[1:]:
        if op != "C":
            continue
        p0, p1, p2, p3 = pts[k - 1], pts[k], pts[k + 1], pts[k + 2]
        for t in np.linspace(0, 1, 50):
            q = ((1 - t) ** 3 * p0 + 3 * (1 - t) ** 2 * t * p1 + 3 * (1 - t) * t * t * p2 +
                 t ** 3 * p3)
            worst = max(worst, abs(np.hypot(*(q - [60, 60])) - 40))
        k += 3
    assert worst < 3e-6 * 40


def test_a_whole_scene_from_one_mapping(tmp_path, scm_tool):
    """Two drawings, two models sharing the scene's factors, the head riding
    on the body's tug:neck point (tests/python/data/inkscape/scene-map.json)."""
    out = tmp_path / "scene.json"
    p = importer("--map", INKSCAPE_DATA / "scene-map.json", "-o", out)
    assert p.returncode == 0, p.stderr
    scene = json.loads(out.read_text())
    assert [m["name"] for m in scene["models"]] == ["body", "head"]
    assert [f["name"] for f in scene["factors"]] == ["lean", "gaze"]
    assert scene["models"][1]["attach"] == {"parent": "body", "point": "neck"}
    assert {t["name"] for t in scene["tug_points"]} == {"body.neck", "head.chin"}
    subprocess.run([scm_tool, "validate", out], check=True, capture_output=True)
    info = json.loads(subprocess.run([scm_tool, "info", out, "--json"], check=True,
                                     capture_output=True, text=True).stdout)
    assert info["models"][1]["attach"]["point"] == "neck"
    png = tmp_path / "scene.png"  # and it draws
    subprocess.run([scm_tool, "render", out, "--state", "lean:right=1;gaze:up=1", "-o", png],
                   check=True, capture_output=True)
    assert png.read_bytes().startswith(b"\x89PNG")
    bad = json.loads((INKSCAPE_DATA / "scene-map.json").read_text())
    for m in bad["models"]:  # the mapping moves: its drawings by absolute paths
        m["svg"] = str(INKSCAPE_DATA / m["svg"])
    bad["models"][1]["factors"] = ["tilt"]
    (tmp_path / "bad.json").write_text(json.dumps(bad))
    p = importer("--map", tmp_path / "bad.json", "-o", out)
    assert p.returncode == 1 and "model 'head'" in p.stderr and "tilt" in p.stderr
    bad["models"][1]["factors"] = ["gaze"]
    bad["models"][1]["svg"] = "nowhere.svg"
    (tmp_path / "bad.json").write_text(json.dumps(bad))
    p = importer("--map", tmp_path / "bad.json", "-o", out)
    assert p.returncode == 3 and "nowhere.svg" in p.stderr
    assert importer("-o", out).returncode == 2  # neither drawings nor a scene mapping


class Lines:
    """A child's output read line by line as it comes; next_matching waits
    for the line it expects (a guard against a hang only: a minute)."""

    def __init__(self, stream):
        import queue
        import threading
        self.queue = queue.Queue()
        threading.Thread(target=self._pump, args=(stream,), daemon=True).start()

    def _pump(self, stream):
        for line in stream:
            self.queue.put(line)
        self.queue.put(None)

    def next_matching(self, text):
        import queue
        while True:
            try:
                line = self.queue.get(timeout=60)
            except queue.Empty:
                pytest.fail(f"no line with {text!r} in a minute")
            assert line is not None, f"the output ended before a line with {text!r}"
            if text in line:
                return line


def test_watch_imports_again_on_change(tmp_path):
    import signal
    svg = tmp_path / "blob.svg"
    svg.write_text((DATA / "blob.svg").read_text())
    out = tmp_path / "blob.json"
    proc = subprocess.Popen([sys.executable, str(IMPORTER), svg, "-o", out, "--watch"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    said, errors = Lines(proc.stdout), Lines(proc.stderr)
    try:
        said.next_matching("tug points")  # the first import
        first = out.read_text()
        svg.write_text(svg.read_text().replace("#d4553a", "#00aa00"))
        said.next_matching("tug points")  # imported again
        assert out.read_text() != first
        svg.write_text("<svg><g")  # a broken save: said, and the watch goes on
        assert "Traceback" not in errors.next_matching("not a readable SVG")
        assert proc.poll() is None
        svg.write_text((DATA / "blob.svg").read_text())
        said.next_matching("tug points")
        assert out.read_text() == first
    finally:
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=60)
    assert proc.returncode == 0


def watch_module():
    import importlib.util
    spec = importlib.util.spec_from_file_location("svg_import_under_test", IMPORTER)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_watch_waits_for_a_file_to_settle_and_retries_a_half_written_one():
    """The files' stamps as a scripted editor leaves them: a change (A to
    B), another before it settles (C), read while it is being written
    again (the read fails, the stamp moves to D: not said), then D settles
    and reads whole."""
    m = watch_module()
    script = iter(["B", "B", "C", "C", "C", "C",   # settled at C: read
                   "D",                                 # changed under the read
                   "D", "D", "D", "D",                  # settled: read again
                   "D"])                                # unchanged after it
    state = {"now": None}

    def stamp(args):
        try:
            state["now"] = next(script)
        except StopIteration:
            raise KeyboardInterrupt from None  # the script ran out: Ctrl-C
        return state["now"]
    reads, said = [], []

    def attempt(args):
        reads.append(state["now"])
        return (1, [("err", "not a readable SVG")]) if len(reads) == 1 else \
            (0, [("out", "tug points")])
    with pytest.raises(KeyboardInterrupt):
        m._watch(None, "A", stamp=stamp, attempt=attempt, sleep=lambda s: None, say=said.extend)
    assert reads == ["C", "D"] and said == [("out", "tug points")]


# Every shape under every kind of transform, in two layers that differ only
# by it (a rotation, then a rotation with a skew), must land where cairosvg
# draws it, and the two layers must stay two configurations.
SHAPES = {
    "rect": '<rect x="-25" y="-15" width="50" height="30" {a}/>',
    "rounded": '<rect x="-25" y="-15" width="50" height="30" rx="8" ry="5" {a}/>',
    "circle": '<circle cx="12" cy="4" r="18" {a}/>',
    "ellipse": '<ellipse cx="4" cy="2" rx="28" ry="12" {a}/>',
    "line": '<line x1="-28" y1="-6" x2="26" y2="10" {a}/>',
    "polyline": '<polyline points="-26,-14 24,-10 -20,4 22,16" {a}/>',
    "polygon": '<polygon points="-26,-14 24,-10 10,16 -22,12" {a}/>',
    "path": '<path d="M -24,0 A 24 12 0 0 1 24,0 Q 10,22 0,18 T -24,0 Z" {a}/>',
}
PAINT = 'style="fill:#3a7fd4;stroke:#222222;stroke-width:4;stroke-linejoin:round"'
TURNS = {"a": "rotate(30)", "b": "rotate(60) skewX(15)"}


def transformed_svg(shape, placement, turn):
    """Two layers, a and b, drawing `shape` with each layer's turn applied
    the `placement` way: on the element, an enclosing group, the layer, a
    use clone, nested all of those, or in a drawing in mm with a viewBox."""
    head = ('<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" '
            'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" {size}>')
    size = 'width="200" height="120" viewBox="0 0 200 120"'
    defs, layers = "", []
    for label in ("a", "b"):
        t = turn[label]
        el = SHAPES[shape]
        layer = f'<g inkscape:groupmode="layer" inkscape:label="{label}" id="layer-{label}"'
        if placement == "element":
            body = el.format(a=f'id="s{label}" {PAINT} transform="translate(100,60) {t}"')
        elif placement == "group":
            body = (f'<g transform="translate(100,60) {t}">' +
                    el.format(a=f'id="s{label}" {PAINT}') + "</g>")
        elif placement == "layer":
            layer += f' transform="translate(100,60) {t}"'
            body = el.format(a=f'id="s{label}" {PAINT}')
        elif placement == "use":
            defs = "<defs>" + el.format(a=f'id="def" {PAINT}') + "</defs>"
            body = (f'<use id="s{label}" xlink:href="#def" x="6" y="-4" '
                    f'transform="translate(94,64) {t}"/>')
        elif placement == "nested":  # a layer's, a group's, a use's and the definition's own
            defs = ("<defs>" + el.format(a=f'id="def" {PAINT} transform="scale(1.2)"') +
                    "</defs>")
            layer += ' transform="translate(145,100) rotate(10)"'
            body = (f'<g transform="translate(-50,-30) {t}"><g transform="rotate(-10)">'
                    f'<use id="s{label}" xlink:href="#def" x="3" y="2"/></g></g>')
        else:  # "units": mm, half the user units of px
            size = 'width="52.916667mm" height="31.75mm" viewBox="0 0 100 60"'
            layer += f' transform="translate(50,30) {t} scale(0.5)"'
            body = el.format(a=f'id="s{label}" {PAINT}')
        layers.append(layer + ">" + body + "</g>")
    return head.format(size=size) + defs + "".join(layers) + "</svg>"


@pytest.mark.parametrize("placement", ["element", "group", "layer", "use", "nested", "units"])
@pytest.mark.parametrize("shape", sorted(SHAPES))
def test_every_shape_lands_where_cairosvg_draws_it(tmp_path, scm_tool, shape, placement):
    svg = tmp_path / f"{shape}-{placement}.svg"
    svg.write_text(transformed_svg(shape, placement, TURNS))
    for label in TURNS:  # a line covers less of the picture
        scene = render_and_compare(tmp_path, scm_tool, svg, label, (200, 120),
                                   0.005 if shape == "line" else 0.02)
    model = scene["models"][0]
    assert len(model["graphic"]["items"]) == 1
    assert model["vertices"][0] != model["vertices"][1]  # two configurations


def layered_svg(layers, defs=""):
    """A drawing of Inkscape layers: [(label, body)]."""
    return ('<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" '
            'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" width="200" '
            f'height="120">{defs}' +
            "".join(f'<g inkscape:groupmode="layer" inkscape:label="{label}">{body}</g>'
                    for label, body in layers) + "</svg>")


PARTS = {"stem": "M 10,100 C 12,70 14,50 12,30", "bloom": "M 0,30 L 24,30 L 12,10 Z",
         "leaf": "M 12,60 C 30,50 40,55 44,60 Z"}


def unlabelled_layer(ids, missing=None):
    """The parts as Inkscape's Duplicate Layer leaves them: renamed ids."""
    return "".join(f'<path id="{i}" d="{d}" style="fill:#3a7;stroke:#000"/>'
                   for i, (part, d) in zip(ids, PARTS.items()) if part != missing)


@pytest.mark.parametrize("missing", ["bloom", "leaf"])
def test_a_layer_lacking_a_part_is_told_by_its_count(tmp_path, missing):
    ids = {"upright": ["stem", "bloom", "leaf"], "bent-left": ["path1", "path2", "path3"],
           "bent-right": ["path4", "path5", "path6"]}
    layers = [(label, unlabelled_layer(i, missing if label == "bent-right" else None))
              for label, i in ids.items()]
    svg = tmp_path / "flower.svg"
    svg.write_text(layered_svg(layers))
    p = importer(svg, "-o", tmp_path / "x.json")
    assert p.returncode == 1 and "Error" not in p.stderr, p.stderr
    kept = [i for i, part in zip(ids["bent-right"], PARTS) if part != missing]
    assert (f"layer 'bent-right' has 2 paths ({', '.join(repr(k) for k in kept)}), layer "
            "'upright' has 3 paths ('stem', 'bloom', 'leaf')") in p.stderr
    assert not (tmp_path / "x.json").exists()


def test_labelled_parts_lacking_are_named_with_the_counts(tmp_path):
    body = '<path inkscape:label="{0}" d="{1}"/>'
    full = "".join(body.format(k, d) for k, d in PARTS.items())
    svg = tmp_path / "flower.svg"
    svg.write_text(layered_svg([("a", full), ("b", full), ("c", body.format("stem",
                                                                           PARTS["stem"]))]))
    p = importer(svg, "-o", tmp_path / "x.json")
    assert p.returncode == 1
    assert ("layer 'c' has 1 path ('stem'), layer 'a' has 3 paths ('stem', 'bloom', 'leaf'): "
            "it lacks 'bloom', 'leaf'") in p.stderr


def test_two_clones_of_one_definition_are_two_parts(tmp_path, scm_tool):
    defs = '<defs><circle id="eye" cx="0" cy="0" r="12" style="fill:#000"/></defs>'

    def eyes(dx):
        return (f'<use xlink:href="#eye" inkscape:label="left eye" x="{60 + dx}" y="50"/>'
                f'<use xlink:href="#eye" id="right-eye" x="{120 + dx}" y="50"/>')
    svg = tmp_path / "eyes.svg"
    svg.write_text(layered_svg([("ahead", eyes(0)), ("aside", eyes(10))], defs))
    out = tmp_path / "eyes.json"
    p = importer(svg, "-o", out)
    assert p.returncode == 0, p.stderr
    scene = json.loads(out.read_text())
    assert {t["name"] for t in scene["tug_points"]} == {"left_eye", "right-eye"}
    params = scene["models"][0]["parameters"]
    assert "left_eye.p0.x" in params and "right-eye.p0.x" in params
    for label in ("ahead", "aside"):
        render_and_compare(tmp_path, scm_tool, svg, label, (200, 120))


# ---- limits and hostile drawings (issue 31 items 5 and 6) -----------------

import hostile_svgs  # noqa: E402  (beside this file)

REFUSALS = {  # what each hostile drawing's one line says
    "doubled uses": "g 'g15' expands to 131069 elements (clones expanded), more than the "
                    "limit 65536 (--max-elements raises it)",
    "use chain": "use 'u17' nests clones 17 deep, more than the limit 16 (--max-clone-depth",
    "long path": "path 'long' has 200001 segments, more than the limit 4096 (--max-segments",
    "self use": "use 'me' clones itself",
    "deep groups": "an unnamed g in layer 'a' is nested 65 deep (counting through clones), more than the "
                   "limit 64 (--max-depth",
    "tiny arc": "path 'arc': its path data cannot be computed",
    "huge scale": "layer 'a': big.p0.x is nan, not a finite number",
    "nan path": "path 'nan': its path data has 'NaN L 20' at character 11",
    "long dashes": "layer 'a', path 'dashed': its dash array has 100000 entries, libscm draws "
                   "at most 16",
    "backtracking": "path 'turned': its transform has 'rotate(11111111111111111', which is "
                    "no transform of numbers",
}


@pytest.mark.parametrize("case", sorted(REFUSALS))
def test_hostile_drawings_are_refused_in_a_line(tmp_path, case):
    svg = tmp_path / "hostile.svg"
    svg.write_text(hostile_svgs.HOSTILE[case]())
    out = tmp_path / "x.json"
    p = importer(svg, "-o", out)
    assert p.returncode == 1, p.stderr
    assert REFUSALS[case] in p.stderr, p.stderr
    assert len(p.stderr.strip().splitlines()) == 1 and "Error" not in p.stderr
    assert not out.exists()


def test_hostile_drawings_are_refused_quickly_in_little_memory(tmp_path):
    """Each under a second of CPU and 100 MB (svg_import_limits.py prints
    the figures); a loaded machine stretches wall time, not CPU time."""
    import svg_import_limits
    for case, (code, cpu, mb, _) in svg_import_limits.measure(tmp_path).items():
        assert code == 1 and cpu < 1.0 and mb < 100, (case, code, cpu, mb)


def limit_svg(tmp_path, body, defs=""):
    svg = tmp_path / "limits.svg"
    svg.write_text(layered_svg([("a", body)], defs))
    return svg


@pytest.mark.parametrize("option,value,body,said", [
    ("--max-elements", 6, "<g>" + '<circle cx="5" cy="5" r="4"/>' * 6 + "</g>",
     "an unnamed g in layer 'a' expands to 7 elements (clones expanded), more than the limit 6"),
    ("--max-depth", 4, "<g><g><g><circle id='deep' cx='5' cy='5' r='4'/></g></g></g>",
     "an unnamed g in layer 'a' is nested 5 deep (counting through clones), more than the "
     "limit 4"),
    ("--max-clone-depth", 1, '<circle id="c0" cx="5" cy="5" r="4"/><use id="c1" '
     'xlink:href="#c0" x="9"/><use id="c2" xlink:href="#c1" x="9"/>',
     "use 'c2' nests clones 2 deep, more than the limit 1"),
    ("--max-segments", 3, '<path id="zig" d="M 0,0 L 10,10 20,0 30,10"/>',
     "path 'zig' has 4 segments, more than the limit 3"),
    ("--max-segments", 5, '<path id="arc" d="M 0,0 A 10 10 0 1 1 0.1,0"/>',  # once cubics
     "layer 'a', path 'arc' has 13 segments as cubics, more than the limit 5"),
    ("--max-points", 9, '<path id="p" d="M 0,0 L 10,10 L 20,0 L 30,10 Z"/>',
     "path 'p' draws about 15 points (clones expanded), more than the limit 9"),
])
def test_each_limit_refuses_and_its_option_raises_it(tmp_path, option, value, body, said):
    svg = limit_svg(tmp_path, body)
    out = tmp_path / "x.json"
    p = importer(svg, "-o", out, option, value)
    assert p.returncode == 1 and said in p.stderr and f"({option} raises it)" in p.stderr, \
        p.stderr
    assert not out.exists()
    p = importer(svg, "-o", out, option, 1000)
    assert p.returncode == 0, p.stderr


def test_the_byte_limit_holds_for_the_drawing_and_the_scene(tmp_path):
    svg = DATA / "blob.svg"
    size = svg.stat().st_size
    out = tmp_path / "x.json"
    p = importer(svg, "-o", out, "--max-bytes", size - 1)
    assert p.returncode == 1 and f"the file has {size} bytes, more than the limit" in p.stderr
    p = importer(svg, "-o", out, "--max-bytes", size)  # read, but the scene is larger
    assert p.returncode == 1 and "the scene would be" in p.stderr and "--max-bytes" in p.stderr
    assert not out.exists()
    assert importer(svg, "-o", out, "--max-bytes", 10 * size).returncode == 0


def test_limits_take_positive_numbers_and_segments_stay_the_readers(tmp_path):
    out = tmp_path / "x.json"
    for bad in ("0", "-3", "many"):
        p = importer(DATA / "blob.svg", "-o", out, "--max-elements", bad)
        assert p.returncode == 2 and "positive whole number" in p.stderr
    p = importer(DATA / "blob.svg", "-o", out, "--max-segments", 5000)
    assert p.returncode == 2 and "at most 4096" in p.stderr


def test_a_mapping_file_with_nan_is_refused(tmp_path):
    (tmp_path / "map.json").write_text('{"factors": [], "layers": {}, "model": NaN}')
    p = importer(DATA / "blob.svg", "-o", tmp_path / "x.json", "--map", tmp_path / "map.json")
    assert p.returncode == 1 and "NaN, which is no number JSON allows" in p.stderr


def test_random_drawings_import_whole_or_are_refused_in_a_line():
    """The fuzz target's property (fuzz_svg_import.py, a minute in
    scripts/test) on a few dozen random drawings and command lines."""
    import tempfile
    from hypothesis import HealthCheck, given, settings
    import fuzz_svg_import as fuzz
    module = fuzz.load_importer()

    @settings(max_examples=40, deadline=None, suppress_health_check=list(HealthCheck))
    @given(fuzz.drawings(), fuzz.OPTIONS)
    def one(text, options):
        with tempfile.TemporaryDirectory() as folder:
            fuzz.check(module, text, folder, options)
    one()


@pytest.mark.parametrize("name,options,said", [
    ("rotate-nan", [], "circle: its transform has 'rotate(NaN)', which is no transform"),
    ("infinite-length", [], "rect 'tug:eye': its y is 'inf', which is no finite length"),
    ("numpy-warning", ["--max-segments", "8"], "path 'a b' has 14 segments as cubics"),
])
def test_what_the_fuzz_target_found_is_refused_in_a_line(tmp_path, name, options, said):
    """Drawings the fuzz target made (tests/python/data/fuzz): svgelements
    raised IndexError on the first two; numpy warned on stderr before the
    third's refusal."""
    p = importer(DATA / "fuzz" / f"{name}.svg", "-o", tmp_path / "x.json", *options)
    assert p.returncode == 1 and said in p.stderr, p.stderr
    assert len(p.stderr.strip().splitlines()) == 1, p.stderr


def test_a_skipped_text_is_named_by_its_own_id_and_its_x_list_is_no_length(tmp_path):
    """A tspan's x lists a length a character: not a length to refuse; the
    skipped text is named by its id, not by its layer's label (which
    svgelements copies into it)."""
    svg = limit_svg(tmp_path, '<text id="title" x="10" y="20"><tspan x="10 16 22" y="20">abc'
                              '</tspan></text><rect id="r" x="1" y="2" width="30" height="20"/>')
    p = importer(svg, "-o", tmp_path / "x.json", "--skip-unsupported")
    assert p.returncode == 0, p.stderr
    assert "skipped text 'title' in layer 'a' (text)" in p.stderr
    assert "text 'a'" not in p.stderr  # (svgelements gives the tspan as a text of its own)
