"""A fuzz target for scm-import-svg: random drawings, made by hypothesis,
imported in this process through the command's main(). Whatever the
drawing, the import writes a scene whose every number is finite (exit 0)
or refuses it in one line (exit 1 or 3); it never raises, prints a
traceback or writes a file that is not JSON.

usage: fuzz_svg_import.py [SECONDS]   (scripts/test: 60)
Prints the examples run and the share of the importer's functions and
lines they reached, and fails if the importer's main entry points were not
all reached (drawings imported whole as well as refused).
test_svg_import.py runs the same property on a few dozen examples."""
import contextlib
import importlib.util
import io
import json
import pathlib
import random
import sys
import tempfile
import time
import traceback

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

ROOT = pathlib.Path(__file__).resolve().parents[2]
IMPORTER = ROOT / "bindings" / "python" / "src" / "scm" / "svg_import.py"
# Reached by every run that imports some drawing whole and refuses another.
ENTRY_POINTS = {"main", "build_scene", "build_model", "_read", "_check_tree", "_layers",
                "_walk", "_describe", "_canonical", "_paint", "_match", "_path_item",
                "_write"}

SPECIAL = ["0", "-0", "1e300", "-1e300", "1e-300", "1e999", "NaN", "inf", ".5", "-.5e3",
           "1.5e-7", "100000", "", "1,2"]
IDS = ["a", "b", "c", "d", "eye", "layer-x"]
LABELS = ["eye", "mouth", "tug:nose", "tug:eye", "a b", "x,y", "hat"]
ARITY = {"M": 2, "L": 2, "H": 1, "V": 1, "C": 6, "S": 4, "Q": 4, "T": 2, "A": 7, "Z": 0}
ARGS = {"translate": [2, 1], "rotate": [1, 3], "scale": [1, 2], "skewX": [1], "skewY": [1],
        "matrix": [6]}


class Drawing:
    """A random drawing from a seed that hypothesis draws (and prints when a
    drawing fails): the generator is plain Python, as hypothesis's own
    strategies, and its randoms(), for a tree this size spent three
    quarters of the time drawing."""

    def __init__(self, r):
        self.r = r

    def chance(self, one_in):
        return self.r.randrange(one_in) == 0

    def number(self, small=False):
        # A special number one time in 40: one NaN is enough to refuse a drawing.
        if self.chance(40):
            return self.r.choice(SPECIAL)
        return repr(round(self.r.uniform(0, 40) if small else self.r.uniform(-250, 250), 2))

    def numbers(self, n):
        return " ".join(self.number() for _ in range(n))

    def transform(self):
        parts = []
        for _ in range(self.r.randrange(4)):
            kind = self.r.choice(list(ARGS))
            count = self.r.choice(ARGS[kind]) if not self.chance(30) else self.r.randrange(8)
            parts.append(f"{kind}({self.numbers(count)})")
        return " ".join(parts)

    def path_data(self):
        parts = ["M " + self.numbers(2)] if not self.chance(20) else []
        for _ in range(self.r.randrange(1, 9)):
            command = self.r.choice(list(ARITY))
            command = command.lower() if self.chance(2) else command
            arity = ARITY[command.upper()]
            if not arity:
                parts.append(command)
                continue
            repeat = self.r.randrange(1, 3)
            if command.upper() == "A":
                args = " ".join(f"{self.number(True)} {self.number(True)} {self.number()} "
                                f"{self.r.choice('01')} {self.r.choice('01')} {self.numbers(2)}"
                                for _ in range(repeat))
            else:
                args = " ".join(self.numbers(arity) for _ in range(repeat))
            parts.append(f"{command} {args}")
        return " ".join(parts)

    def paint(self):
        return self.r.choice(["#3a7fd4", "none", "red", "url(#g1)", "url(#g2)", "url(#nope)",
                              "rgba(10,20,30,0.5)", "#3a7fd4", "none"])

    def style(self):
        parts = [f"fill:{self.paint()}", f"stroke:{self.paint()}"]
        if self.chance(2):
            parts.append(f"stroke-width:{self.number(True)}")
        if self.chance(3):
            dashes = [self.number(True) for _ in range(self.r.randrange(21))]
            parts.append(f"stroke-dasharray:{','.join(dashes) or 'none'}")
        if self.chance(3):
            parts.append(f"opacity:{self.r.choice(['0.5', '1', '0', '2', 'NaN'])}")
        if self.chance(3):
            parts.append(f"stroke-linejoin:{self.r.choice(['round', 'bevel', 'arcs'])}")
        return ";".join(parts)

    def attributes(self):
        out = []
        if self.chance(2):
            out.append(f'id="{self.r.choice(IDS)}"')
        if self.chance(2):
            out.append(f'inkscape:label="{self.r.choice(LABELS)}"')
        if self.chance(2):
            out.append(f'transform="{self.transform()}"')
        if self.chance(2):
            out.append(f'style="{self.style()}"')
        if self.chance(20):
            out.append(self.r.choice(['filter="url(#f)"', 'mask="url(#m)"',
                                      'clip-path="url(#c)"', 'display="none"']))
        return " ".join(out)

    def element(self, depth=0):
        a = self.attributes()

        def n(k):
            return [self.number() for _ in range(k)]
        kind = self.r.randrange(10 if depth < 3 else 8)
        if self.chance(20):
            return self.r.choice([f"<text {a}>hello</text>",
                                  '<image href="x.png" width="4" height="4"/>'])
        if kind == 0:
            return f'<path {a} d="{self.path_data()}"/>'
        if kind == 1:
            x, y, w, h = n(4)
            return f'<rect {a} x="{x}" y="{y}" width="{w}" height="{h}" rx="{self.number(True)}"/>'
        if kind == 2:
            return '<circle {} cx="{}" cy="{}" r="{}"/>'.format(a, *n(3))
        if kind == 3:
            return '<ellipse {} cx="{}" cy="{}" rx="{}" ry="{}"/>'.format(a, *n(4))
        if kind == 4:
            return '<line {} x1="{}" y1="{}" x2="{}" y2="{}"/>'.format(a, *n(4))
        if kind == 5:
            tag = self.r.choice(["polyline", "polygon"])
            return f'<{tag} {a} points="{self.numbers(2 * self.r.randrange(7))}"/>'
        if kind in (6, 7):
            return (f'<use {a} xlink:href="#{self.r.choice(IDS)}" x="{self.number()}" '
                    f'y="{self.number()}"/>')
        return f"<g {a}>" + self.elements(depth + 1, 4) + "</g>"

    def elements(self, depth, most):
        return "".join(self.element(depth) for _ in range(self.r.randrange(most + 1)))

    def gradients(self):
        def stops():
            return "".join(f'<stop offset="{self.number(True)}%" style="stop-color:#{k:02x}8040;'
                           f'stop-opacity:{self.r.choice(["1", "0.5", "NaN"])}"/>'
                           for k in range(self.r.randrange(19)))
        units = self.r.choice(["", 'gradientUnits="userSpaceOnUse"'])
        return (f'<linearGradient id="g1" xlink:href="#{self.r.choice(IDS)}" {units} '
                f'x1="{self.number()}" gradientTransform="{self.transform()}">{stops()}'
                f'</linearGradient><radialGradient id="g2" xlink:href="#g1" '
                f'r="{self.number()}">{stops()}</radialGradient>')

    def text(self):
        """An Inkscape-like drawing: defs, then layers; mostly every layer
        draws the same elements (moved by the layer's transform), so that
        whole imports happen as well as refusals; sometimes cut short."""
        body, layers = self.elements(0, 5), []
        for k in range(self.r.randrange(4) if self.chance(20) else self.r.randrange(1, 4)):
            if k and self.chance(4):
                body = self.elements(0, 5)
            t = f' transform="{self.transform()}"' if self.chance(2) else ""
            layers.append(f'<g inkscape:groupmode="layer" '
                          f'inkscape:label="{self.r.choice(LABELS)}{k}"{t}>{body}</g>')
        size = self.r.choice(['width="200" height="120"',
                              'width="50mm" height="30mm" viewBox="0 0 100 60"'])
        text = ('<svg xmlns="http://www.w3.org/2000/svg" '
                'xmlns:xlink="http://www.w3.org/1999/xlink" '
                f'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" {size}>'
                f"<defs>{self.gradients()}{self.elements(0, 3)}</defs>" + "".join(layers) +
                "</svg>")
        if self.chance(20):
            text = text[:self.r.randrange(len(text) + 1)]
        return text


def drawings():
    return st.integers(0, 2 ** 64 - 1).map(lambda seed: Drawing(random.Random(seed)).text())


def load_importer():
    spec = importlib.util.spec_from_file_location("svg_import_fuzzed", IMPORTER)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def no_constant(name):
    raise AssertionError(f"the scene holds {name}")


OPTIONS = st.lists(st.sampled_from([["--skip-unsupported"], ["--max-elements", "20"],
                                     ["--max-segments", "8"], ["--max-points", "40"],
                                     ["--max-depth", "5"], ["--max-clone-depth", "1"],
                                     ["--max-bytes", "3000"]]), max_size=2).map(
    lambda chosen: [word for option in chosen for word in option])


def check(module, text, folder, options=(), reach=None):
    """The property, on one drawing and command line (the drawing shown
    when it fails); reach, if given, traces the import."""
    try:
        return _check(module, text, folder, options, reach)
    except AssertionError as e:
        raise AssertionError(f"{e}\n--- options {options}, the drawing:\n{text}") from None


def _check(module, text, folder, options, reach):
    svg, out = pathlib.Path(folder) / "fuzz.svg", pathlib.Path(folder) / "fuzz.json"
    svg.write_text(text)
    out.unlink(missing_ok=True)
    err = io.StringIO()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
        if reach:  # only the import traced: hypothesis's own calls would triple the time
            sys.settrace(reach.tracer)
        try:
            code = module.main([str(svg), "-o", str(out), *options])
        finally:
            sys.settrace(None)
    said = err.getvalue()
    assert "Traceback" not in said, said
    if code == 0:
        scene = json.loads(out.read_text(), parse_constant=no_constant)
        assert scene["format"] == "scm-scene"
    else:
        assert code in (1, 3), (code, said)
        assert len(said.strip().splitlines()) == 1, said  # one line, the refusal
        assert "cannot import" not in said, said  # an error nobody foresaw
        assert not out.exists()
    return code


class Reach:
    """Which of the importer's lines and functions ran (sys.settrace on
    that one file: Python 3.11 has no sys.monitoring)."""

    def __init__(self, module):
        self.file = module.__file__
        self.lines, self.functions = set(), set()
        self.all_lines, self.all_functions = set(), set()
        todo = [compile(pathlib.Path(self.file).read_text(), self.file, "exec")]
        while todo:
            code = todo.pop()
            if code.co_name != "<module>":
                self.all_functions.add(code.co_name)
            self.all_lines |= {line for _, _, line in code.co_lines() if line}
            todo += [c for c in code.co_consts if hasattr(c, "co_lines")]

    def tracer(self, frame, event, arg):
        if frame.f_code.co_filename != self.file:
            return None
        self.functions.add(frame.f_code.co_name)
        self.lines.add(frame.f_lineno)
        return self.local

    def local(self, frame, event, arg):
        if event == "line":
            self.lines.add(frame.f_lineno)
        return self.local


def run(seconds):
    module = load_importer()
    reach = Reach(module)
    counts, start = {"examples": 0, "written": 0}, time.monotonic()
    with tempfile.TemporaryDirectory() as folder:
        @settings(max_examples=50, deadline=None, database=None,
                  suppress_health_check=list(HealthCheck))
        @given(drawings(), OPTIONS)
        def one(text, options):
            counts["examples"] += 1
            counts["written"] += check(module, text, folder, options, reach) == 0

        end = time.monotonic() + seconds
        try:
            while time.monotonic() < end:
                one()
        except Exception:  # hypothesis has printed the drawing: said, and counted
            traceback.print_exc()
            print(f"fuzz svg-import: 0 passed, 1 failed (after {counts['examples']} examples)")
            return 1
    missing = sorted(ENTRY_POINTS - reach.functions)
    lines = len(reach.lines & reach.all_lines) / len(reach.all_lines)
    functions = len(reach.functions & reach.all_functions) / len(reach.all_functions)
    print(f"fuzz svg-import: {counts['examples']} examples in "
          f"{time.monotonic() - start:.0f}s "
          f"({counts['written']} imported whole, the rest refused); reached "
          f"{functions:.0%} of the importer's functions, {lines:.0%} of its lines"
          + (f"; NOT reached: {', '.join(missing)}" if missing else ""))
    failed = 1 if missing else 0
    print(f"fuzz svg-import: {1 - failed} passed, {failed} failed")
    return failed


if __name__ == "__main__":
    sys.exit(run(float(sys.argv[1]) if len(sys.argv) > 1 else 60))
