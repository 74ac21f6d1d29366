"""docs/tutorial.md is run: its C program is compiled against the build
tree and its output checked against the printed output; its Python blocks
run in order in one namespace."""
import os
import pathlib
import re
import shutil
import subprocess

import pytest
from PIL import Image, ImageOps

import scm
from conftest import ROOT

TUTORIAL = ROOT / "docs" / "tutorial.md"
BUILD = pathlib.Path(os.environ.get("SCM_BUILD_DIR", ROOT / "build"))


def blocks(language):
    return re.findall(rf"^```{language}\n(.*?)^```", TUTORIAL.read_text(), re.S | re.M)


@pytest.mark.skipif(not (BUILD / "src" / "libscm.so").exists(),
                    reason=f"the C library is not built in {BUILD}")
@pytest.mark.skipif(not scm.HAS_CAIRO, reason="built without cairo")
def test_c_program_compiles_runs_and_prints_what_the_tutorial_says(tmp_path):
    (program,) = blocks("c")
    (expected,) = blocks("text")
    (tmp_path / "tutorial.c").write_text(program)
    shutil.copy(ROOT / "examples" / "s1xs2.json", tmp_path)  # the scene file it loads
    cairo = subprocess.run(["pkg-config", "--cflags", "--libs", "cairo"], capture_output=True,
                           text=True, check=True).stdout.split()
    cc = shutil.which("cc") or "gcc"
    subprocess.run([cc, "-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "tutorial.c",
                    "-I", ROOT / "include", "-I", BUILD / "include" / "scm", "-L", BUILD / "src",
                    f"-Wl,-rpath,{BUILD / 'src'}", "-lscm", *cairo, "-o", "tutorial"],
                   cwd=tmp_path, check=True)
    out = subprocess.run(["./tutorial"], cwd=tmp_path, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    got, want = out.stdout.splitlines(), expected.splitlines()
    assert len(got) == len(want), out.stdout
    for g, w in zip(got, want):
        prefix = w.split("...")[0]
        assert g == w if "..." not in w else g.startswith(prefix), (g, w)
    assert (tmp_path / "tutorial-c.png").read_bytes().startswith(b"\x89PNG")


@pytest.mark.skipif(not scm.HAS_CAIRO, reason="built without cairo")
def test_python_blocks_run_in_order(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)  # outside the repository: scenes come from scm.examples
    namespace = {}
    for i, code in enumerate(blocks("python")):
        exec(compile(code, f"{TUTORIAL}:python block {i + 1}", "exec"), namespace)
    printed = capsys.readouterr().out
    assert "12 vertices, 4 zones" in printed and "zone 0: x = 1.0000, y = 0.5714" in printed
    assert "SCM_ERR_NOT_IN_COMPLEX" in printed
    before, after = (tmp_path / "tutorial-py.png").read_bytes(), \
        (tmp_path / "tutorial-py-tugged.png").read_bytes()
    assert before.startswith(b"\x89PNG") and after.startswith(b"\x89PNG")
    assert before != after  # the pictures show the square move
    assert "'parent': 'head'" in printed and "drawn first: ['l_upper_arm'" in printed
    assert (tmp_path / "tutorial-cartoon.png").read_bytes().startswith(b"\x89PNG")
    assert "masses apart: 7" in printed  # seven different pushes, seven swings
    assert "drag: 8 scales fitted frame by frame, one with view=" in printed
    first, last = (Image.open(tmp_path / f"tutorial-drag-{i}.png").convert("L")
                   for i in (1, 8))
    # One view: the arm's top-left corner (its shoulder) is drawn at the
    # same pixel in both frames, while the hand has moved.
    ink = [ImageOps.invert(im).getbbox() for im in (first, last)]
    assert ink[0][:2] == ink[1][:2] and ink[0] != ink[1]
