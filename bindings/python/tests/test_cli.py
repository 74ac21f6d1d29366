"""python -m scm mirrors the scm command, which is the reference
(src/cli/scm.c): same output, files and exit codes, for every command
both have. scm-import-svg is a console entry point of the package."""
import json
import os
import pathlib
import shutil
import subprocess
import sys

import pytest

import scm
from conftest import EXAMPLES, ROOT

TOOL = pathlib.Path(os.environ.get("SCM_TOOL", ROOT / "build" / "src" / "cli" / "scm"))
needs_tool = pytest.mark.skipif(not TOOL.exists(), reason=f"the scm tool is not built at {TOOL}")


def py(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "scm", *map(str, args)], capture_output=True,
                          text=True, cwd=cwd)


def c(*args):
    return subprocess.run([str(TOOL), *map(str, args)], capture_output=True, text=True)


@needs_tool
@pytest.mark.parametrize("args", [
    ["info", "arm.json"], ["info", "walker.json"], ["eval", "wheel.json"],
    ["eval", "s1xs2.json", "--state", "S1:o=0.25,p=0.5,q=0.25;S2:u=0.5,v=0.5"],
    ["tug", "arm.json", "--point", "hand", "--to", "150,200"],
    ["tug", "s1xs2.json", "--point", "point", "--to", "60,40", "--steps", "5"],
    ["tug", "arm.json", "--point", "hand", "--to", "1500,200"],
    ["tug", "arm.json", "--point", "hand", "--to", "150,200", "--steps", "1",
     "--max-iterations", "1"],
    ["validate", "trapeze.json"], ["info", "cartoon.json"],
    ["info", "trapeze.json"], ["info", "bounce.json"], ["info", "beach.json"],  # behaviours
    ["tug", "cartoon.json", "--point", "l_hand", "--to", "120,160"],
    ["tug", "fern.json", "--point", "tip", "--to", "40,-170", "--animate", "DRAG.svg"],
])
def test_same_text_output(args, tmp_path):
    args = [EXAMPLES / a if a.endswith(".json") else a for a in args]
    args = [tmp_path / a if a == "DRAG.svg" else a for a in args]  # both write there
    a, b = py(*args), c(*args)
    assert (a.returncode, a.stdout) == (b.returncode, b.stdout), a.stderr


@needs_tool
@pytest.mark.parametrize("args", [["info", "wheel.json", "--json"], ["eval", "arm.json", "--json"],
                                  ["info", "cartoon.json", "--json"],
                                  ["info", "trapeze.json", "--json"],
                                  ["tug", "wheel.json", "--point", "rim", "--to", "0,0", "--json"],
                                  ["tug", "arm.json", "--point", "hand", "--to", "1500,200",
                                   "--json"]])
def test_same_json_output(args):
    args = [EXAMPLES / a if a.endswith(".json") else a for a in args]
    assert json.loads(py(*args).stdout) == json.loads(c(*args).stdout)


@needs_tool
@pytest.mark.parametrize("args", [
    ["info", "missing.json"],                       # 3: cannot read
    ["eval", "arm.json", "--state", "elbow:zz=1"],  # 1: refused
    ["tug", "arm.json", "--point", "hand"],         # 2: usage
    ["tug", "arm.json", "--point", "foot", "--to", "1,2"],
    ["tug", "arm.json", "--point", "hand", "--to", "1,2,3"],
    ["tug", "arm.json", "--point", "hand", "--to", "1,2", "--steps", "2.9"],
    ["tug", "arm.json", "--point", "hand", "--to", "1,2", "--state", "elbow:e1=0.5,e1=0.5"],
    ["tug", "arm.json", "--point", "hand", "--to", "1e308,-1e308"],
    ["render", "arm.json", "-o", "x.bmp"],
    ["render", "arm.json", "--size", "0x3", "-o", "x.png"],
    ["render", "missing.json", "-o", "x.png"],
    ["validate", "missing.json"],
    ["validate", "arm.json", "--steps", "x"],
    ["eval", "missing.json", "--json"],
    ["info", "arm.json", "--state", "elbow:zz=1"],
    ["animate", "walker.json", "--clip", "nope", "--seconds", "1", "--fps", "4", "-o", "f"],
    ["animate", "walker.json", "--seconds", "1", "--fps", "4", "-o", "f"],
    ["animate", "walker.json", "--clip", "stroll", "--seconds", "1", "--fps", "0", "-o", "f"],
    ["info", "walker.json", "--fps", "500"],  # checked as parsed, for any command
    ["animate", "walker.json", "--clip", "stroll", "--seconds", "4000", "--fps", "4", "-o", "f"],
    ["animate", "missing.json", "--clip", "stroll", "--seconds", "1", "--fps", "4", "-o", "f"],
    ["frobnicate", "arm.json"],
])
def test_same_exit_codes(args, tmp_path):
    args = [EXAMPLES / a if a.endswith(".json") else a for a in args]
    args = [tmp_path / a if a in ("f", "x.png", "x.bmp") else a for a in args]  # never the repo
    a, b = py(*args, cwd=tmp_path), c(*args)
    assert a.returncode == b.returncode != 0
    assert a.stderr.startswith("scm: ") or a.returncode == 2
    if a.returncode == 2 and "--" in " ".join(map(str, args[2:])):
        assert a.stderr == b.stderr  # the same one line


@needs_tool
@pytest.mark.skipif(not scm.HAS_CAIRO, reason="built without cairo")
def test_same_pictures(tmp_path):
    for ext in ("png", "svg"):
        py("render", EXAMPLES / "wheel.json", "--size", "200x120", "-o", tmp_path / f"p.{ext}")
        c("render", EXAMPLES / "wheel.json", "--size", "200x120", "-o", tmp_path / f"c.{ext}")
        assert (tmp_path / f"p.{ext}").read_bytes() == (tmp_path / f"c.{ext}").read_bytes()
    args = ["animate", EXAMPLES / "walker.json", "--clip", "stroll", "--seconds", "0.5",
            "--fps", "8", "--size", "64x64"]
    pa = py(*args, "-o", tmp_path / "pf")
    ca = c(*args, "-o", tmp_path / "cf")
    assert pa.returncode == ca.returncode == 0
    assert pa.stdout.replace(str(tmp_path / "pf"), "OUT") == \
        ca.stdout.replace(str(tmp_path / "cf"), "OUT")
    frames = sorted(p.name for p in (tmp_path / "pf").iterdir())
    assert frames == sorted(p.name for p in (tmp_path / "cf").iterdir()) and len(frames) == 4
    for name in frames:
        assert (tmp_path / "pf" / name).read_bytes() == (tmp_path / "cf" / name).read_bytes()
    py(*args, "-o", tmp_path / "p.svg")
    c(*args, "-o", tmp_path / "c.svg")
    assert (tmp_path / "p.svg").read_text() == (tmp_path / "c.svg").read_text()
    # A drag's picture, with its markers, is the same too.
    for to in ("150,200", "1500,200"):
        drag = ["tug", EXAMPLES / "arm.json", "--point", "hand", "--to", to, "--size", "160x160"]
        py(*drag, "-o", tmp_path / "pd.png")
        c(*drag, "-o", tmp_path / "cd.png")
        assert (tmp_path / "pd.png").read_bytes() == (tmp_path / "cd.png").read_bytes()


def test_help_and_import_svg_entry_point(tmp_path):
    assert py("--help").returncode == 0
    exe = shutil.which("scm-import-svg", path=os.path.dirname(sys.executable))
    assert exe is not None, "scm-import-svg is not installed next to the interpreter"
    out = tmp_path / "blob.json"
    r = subprocess.run([exe, ROOT / "tests" / "python" / "data" / "blob.svg", "-o", out],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "pose" in scm.File(out).scene.factors


@needs_tool
def test_validate_warns_of_symmetric_differences(tmp_path):
    # The walker's X differences, made symmetric in one pair: still valid,
    # with one warning naming the model, the parameter and the corners.
    doc = json.loads((EXAMPLES / "walker.json").read_text())
    dx = doc["models"][0]["hysteresis"][0]["differences"]
    dx[2][0] = -15.0 + 0.5  # dx(c, a) + dx(a, c) = 0.5
    bad = tmp_path / "walker.json"
    bad.write_text(json.dumps(doc))
    a, b = py("validate", bad), c("validate", bad)
    assert (a.returncode, a.stdout, a.stderr) == (b.returncode, b.stdout, b.stderr)
    assert a.returncode == 0 and a.stdout.endswith("valid (1 warning)\n")
    assert "model 'walker', parameter 'X'" in a.stderr and "not antisymmetric" in a.stderr
    assert "dx + dx' = 0.5" in a.stderr
    assert "warning" not in c("validate", EXAMPLES / "walker.json").stderr


@needs_tool
def test_the_commands_are_the_c_tools_and_each_is_compared():
    # The C tool's --help is the reference list; every command there is
    # python -m scm's too, and each is in this file's agreement tests.
    import scm.__main__ as main
    usage = c("--help").stdout + c("--help").stderr
    listed = {line.split()[0] for line in usage.splitlines()
              if line.startswith("  ") and not line.startswith("   ")}
    assert listed == set(main.COMMANDS)
    compared = {str(args[0]) for test in (test_same_text_output, test_same_json_output,
                                          test_same_exit_codes)
                for m in test.pytestmark if m.name == "parametrize" for args in m.args[1]}
    assert set(main.COMMANDS) <= compared
