"""The web player (examples/web, built by scripts/web) in a real browser:
Debian's chromium, headless, driven by Playwright, the page served from its
folder on localhost. A mouse drags the fern's tip; the canvas changes, the
state stays valid, and it equals the native library's state after the same
tug calls, bit for bit. Screenshots go to build/web-screens/ to be looked at.
"""
import functools
import http.server
import io
import math
import threading

import numpy as np
import pytest
from PIL import Image

import scm
from conftest import EXAMPLES, ROOT

playwright = pytest.importorskip("playwright.sync_api", reason="pip install playwright")
WEB = ROOT / "examples" / "web"
SCREENS = ROOT / "build" / "web-screens"
CHROMIUM = "/usr/bin/chromium"
# The flags a sandboxed, offline machine needs (no background fetches).
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic"]


@pytest.fixture(scope="module")
def server():
    if not (WEB / "libscm.wasm").exists():
        pytest.fail("examples/web/libscm.wasm is missing: run scripts/web first")

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    Quiet.extensions_map = {**Quiet.extensions_map, ".mjs": "text/javascript",
                            ".wasm": "application/wasm"}
    httpd = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), functools.partial(Quiet, directory=str(WEB)))
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}/"
    httpd.shutdown()


@pytest.fixture(scope="module")
def browser():
    with playwright.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        yield b
        b.close()


def open_page(browser, server, sample):
    page = browser.new_page(viewport={"width": 1120, "height": 640})
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("console", lambda m: m.type == "error" and "favicon" not in m.text
            and "404" not in m.text and errors.append(m.text))
    page.goto(f"{server}?sample={sample}")
    page.wait_for_function("window.scmPage && (window.scmPage.ready || window.scmPage.error)",
                           timeout=30000)
    assert page.evaluate("window.scmPage.error") is None
    return page, errors


def canvas_pixels(page):
    return np.asarray(Image.open(io.BytesIO(page.locator("#picture").screenshot())))


def state(page):
    return page.evaluate("window.scmPage.scene.state()")


def assert_valid(page):
    info = page.evaluate("window.scmPage.scene.info()")
    for f, s in zip(info["factors"], state(page)["factors"]):
        assert math.isclose(sum(s["weights"]), 1, abs_tol=1e-12), f["name"]
        assert all(w >= 0 for w in s["weights"]), f["name"]
        owner = f["simplices"][s["simplex"]]
        assert all(i in owner for i, w in enumerate(s["weights"]) if w > 0), f["name"]


def drag(page, point, goal, moves=25):
    """The mouse from the point's handle to goal (scene coordinates)."""
    index = page.evaluate(
        f"window.scmPage.scene.info().tugPoints.findIndex(p => p.name === {point!r})")
    x, y = page.evaluate(f"window.scmPage.scene.tugPointPositions()[{index}]")
    start = page.evaluate(f"window.scmPage.toClient({x}, {y})")
    end = page.evaluate(f"window.scmPage.toClient({goal[0]}, {goal[1]})")
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(*end, steps=moves)
    page.mouse.up()


def test_dragging_the_fern_follows_the_hand_as_the_native_library_does(browser, server):
    page, errors = open_page(browser, server, "fern")
    SCREENS.mkdir(parents=True, exist_ok=True)
    before = canvas_pixels(page)
    page.screenshot(path=str(SCREENS / "fern-before.png"))
    drag(page, "tip", (40, -170))
    after = canvas_pixels(page)
    page.screenshot(path=str(SCREENS / "fern-after-drag.png"))
    changed = np.any(before != after, axis=-1).mean()
    assert changed > 0.02, f"only {changed:.1%} of the canvas changed"
    assert_valid(page)
    tugs = page.evaluate("window.scmPage.tugs")
    assert len(tugs) >= 10  # one tug call per mouse move
    # The same calls through the C library natively: the same bits.
    sc = scm.File(EXAMPLES / "fern.json").scene
    for point, x, y in tugs:
        sc.tug(point, (x, y))
    assert state(page)["spec"] == sc.spec
    web = state(page)["factors"][0]["weights"]
    assert [float(w).hex() for w in web] == [float(w).hex() for w in sc.factor("growth")[1]]
    # The tip went up toward the hand: the fern unfurled from its seed.
    tip = page.evaluate("window.scmPage.scene.tugPointPositions()[0]")
    assert tip[1] < -100
    report = page.evaluate("window.scmPage.lastReport")
    assert report["stop"] == 0 and report["residualAfter"] < 1e-6
    assert "last tug (tip) -- converged: the goal reached" in status(page)
    assert errors == []


def status(page):
    return page.evaluate("document.getElementById('status').textContent")


def handle_at(page, point):
    """The point's handle on the screen (client pixels) and in the canvas's."""
    index = page.evaluate(
        f"window.scmPage.scene.info().tugPoints.findIndex(p => p.name === {point!r})")
    x, y = page.evaluate(f"window.scmPage.scene.tugPointPositions()[{index}]")
    client = page.evaluate(f"window.scmPage.toClient({x}, {y})")
    box = page.locator("#picture").bounding_box()
    return client, (round(client[0] - box["x"]), round(client[1] - box["y"]))


def names_drawn(page):
    return page.evaluate("window.scmPage.handleNames")


def overlapping(a, b):
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def test_the_fern_handle_reads_over_its_leaves_and_is_named(browser, server):
    page, errors = open_page(browser, server, "fern")
    drag(page, "tip", (40, -170))  # the tip among the leaves
    page.mouse.move(5, 5)  # the pointer away: the name stays, a sample of one point
    page.wait_for_function("window.scmPage.hover === null")
    pixels = canvas_pixels(page)[..., :3].astype(int)
    _, (cx, cy) = handle_at(page, "tip")
    ring = pixels[cy - 10:cy + 11, cx - 10:cx + 11]
    light = (ring.min(axis=-1) > 235).sum()
    dark = (ring.max(axis=-1) < 70).sum()
    assert light > 20 and dark > 20, f"the ring: {light} light, {dark} dark pixels"
    names = names_drawn(page)
    assert [n["name"] for n in names] == ["tip"]
    x0, y0, x1, y1 = (round(v) for v in names[0]["box"])
    tag = pixels[y0:y1, x0:x1]
    assert (tag.max(axis=-1) < 80).sum() > 10, "no text in the name's tag"
    page.screenshot(path=str(SCREENS / "fern-handle.png"))
    assert errors == []


def test_a_stop_short_of_the_goal_is_said_in_words(browser, server):
    page, errors = open_page(browser, server, "fern")
    drag(page, "tip", (4000, -4000), moves=8)  # far past the fern's reach
    assert page.evaluate("window.scmPage.lastReport.stop") == 1
    text = status(page)
    assert ("last tug (tip) -- stalled: a local optimum short of the goal "
            "(no feasible move lowers the residual); residual") in text
    assert "(1)" not in text
    page.screenshot(path=str(SCREENS / "fern-stalled.png"))
    assert errors == []


def test_every_cartoon_handle_is_named_under_the_pointer_and_grabs_itself(browser, server):
    page, errors = open_page(browser, server, "cartoon")
    points = page.evaluate("window.scmPage.scene.info().tugPoints.map(p => p.name)")
    assert len(points) == 15
    assert names_drawn(page) == []  # fifteen names would hide the face: none until pointed at
    for point in points:
        client, _ = handle_at(page, point)
        page.mouse.move(client[0] + 1, client[1] + 1)
        page.wait_for_function(f"window.scmPage.hover && window.scmPage.scene.info()"
                               f".tugPoints[window.scmPage.hover.i].name === {point!r}")
        names = names_drawn(page)
        assert [n["name"] for n in names] == [point]
        if point == "nose":
            page.screenshot(path=str(SCREENS / "cartoon-nose.png"))
    # Grabbing where a handle is drags that one.
    client, _ = handle_at(page, "nose")
    page.mouse.move(*client)
    page.mouse.down()
    page.mouse.move(client[0] + 20, client[1], steps=4)
    page.mouse.up()
    assert {t[0] for t in page.evaluate("window.scmPage.tugs")} == {"nose"}
    assert errors == []


def test_behaviours_run_every_frame_and_the_trapeze_bar_can_be_dragged(browser, server):
    page, errors = open_page(browser, server, "trapeze")
    t0 = state(page)["time"]
    f0 = page.evaluate("window.scmPage.frames")
    # Twenty frames and half a second of scene time, however busy the machine.
    page.wait_for_function(f"window.scmPage.frames > {f0 + 20} && "
                           f"window.scmPage.scene.state().time > {t0 + 0.5}", timeout=60000)
    points = page.evaluate("window.scmPage.scene.info().tugPoints.map(p => p.name)")
    x, y = page.evaluate("window.scmPage.scene.tugPointPositions()[0]")
    before = state(page)["spec"]
    drag(page, points[0], (x + 60, y + 10), moves=15)
    page.wait_for_timeout(300)
    assert state(page)["spec"] != before
    assert_valid(page)
    page.screenshot(path=str(SCREENS / "trapeze-swinging.png"))
    assert errors == []


def test_the_walker_starts_where_its_file_says_and_stays_in_the_picture(browser, server):
    # The view is fitted on copies: the walker's stride (hysteretic) is not
    # moved by the fitting, and six seconds of walking stay in view.
    page, errors = open_page(browser, server, "walker")
    page.evaluate("document.getElementById('play').click()")  # hold time still
    page.select_option("#sample", "fern")
    page.wait_for_function("window.scmPage.sample === 'fern'")
    page.select_option("#sample", "walker")
    page.wait_for_function("window.scmPage.sample === 'walker'")
    assert page.evaluate("window.scmPage.scene.tugPointPositions()[0]") == [32, 60]
    page.evaluate("document.getElementById('play').click()")
    page.wait_for_function("window.scmPage.scene.state().time > 6", timeout=120000)
    pixels = canvas_pixels(page)
    assert np.any(pixels[..., :3] < 200), "the walker walked out of the picture"
    page.screenshot(path=str(SCREENS / "walker-6s.png"))
    assert errors == []


def test_every_sample_can_be_picked_and_draws(browser, server):
    page, errors = open_page(browser, server, "fern")
    names = page.evaluate("[...document.querySelectorAll('#sample option')].map(o => o.value)")
    assert sorted(names) == sorted(p.stem for p in EXAMPLES.glob("*.json"))
    for name in names:
        page.select_option("#sample", name)
        page.wait_for_function(f"window.scmPage.sample === {name!r}")
        page.wait_for_timeout(100)
        pixels = canvas_pixels(page)
        assert np.any(pixels[..., :3] < 200), f"{name}: the canvas is blank"
        assert_valid(page)
        # The handles' names: no two overlap, and a crowd is not named at all.
        names = names_drawn(page)
        count = page.evaluate("window.scmPage.scene.info().tugPoints.length")
        assert len(names) == (count if count <= 6 else 0), name
        for i, a in enumerate(names):
            assert not any(overlapping(a["box"], b["box"]) for b in names[:i]), (name, a)
        # The diagrams' names as Chromium measures them: no two overlap.
        clashes = page.evaluate("""async () => {
          const { diagramCells, diagramLabels } = await import('./draw.mjs');
          const ctx = document.getElementById('diagram').getContext('2d');
          const measure = (t, size) => { ctx.font = `${size}px sans-serif`;
                                         return ctx.measureText(t).width; };
          const factors = window.scmPage.scene.info().factors, out = [];
          const cells = diagramCells(factors.length, [0, 0, 360, 480]);
          factors.forEach((f, i) => {
            const labels = diagramLabels(f, cells[i], measure);
            labels.forEach((a, j) => labels.slice(0, j).forEach((b) => {
              if (a.box[0] < b.box[2] && b.box[0] < a.box[2] && a.box[1] < b.box[3] &&
                  b.box[1] < a.box[3]) out.push(`${f.name}: ${a.text} over ${b.text}`);
            }));
          });
          return out;
        }""")
        assert clashes == [], name
        page.screenshot(path=str(SCREENS / f"sample-{name}.png"))
    assert errors == []
