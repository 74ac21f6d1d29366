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
            tag = tag.replace("<g ", '<g style="display:none" ', 1)
        return tag
    return re.sub(r'<g [^>]*inkscape:groupmode="layer"[^>]*>', shown, svg_text)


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
    assert "layer 'two', path 0 (b)" in p.stderr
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
