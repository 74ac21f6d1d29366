"""Every bundled scene validates against docs/scene.schema.json, and the
schema refuses what the loader refuses for structural reasons."""
import json
import pathlib

import jsonschema
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCHEMA = json.loads((ROOT / "docs" / "scene.schema.json").read_text())


@pytest.mark.parametrize("path", sorted((ROOT / "examples").glob("*.json")),
                         ids=lambda p: p.name)
def test_examples_validate(path):
    jsonschema.validate(json.loads(path.read_text()), SCHEMA)


@pytest.mark.parametrize("change", [
    lambda d: d.update(colour=1),
    lambda d: d["models"][0].update(vertexes=[]),
    lambda d: d["factors"][0].update(name="a b"),
    lambda d: d.update(version=2),
    lambda d: d["models"][0]["parameters"].append({"name": "z", "mode": "sticky"}),
    lambda d: d["models"][0].update(attach={"parent": "x", "frame": "a", "point": "b"}),
    lambda d: d["models"][0].update(attach={"frame": "a"}),
    lambda d: d.update(draw_order={"zones": [{"zone": {"S1": -1}, "models": ["point"]}]}),
    lambda d: d.update(draw_order={"order": ["point"]}),
])
def test_schema_refuses(change):
    doc = json.loads((ROOT / "examples" / "s1xs2.json").read_text())
    change(doc)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(doc, SCHEMA)
