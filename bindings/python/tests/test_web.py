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
    assert errors == []


def test_behaviours_run_every_frame_and_the_trapeze_bar_can_be_dragged(browser, server):
    page, errors = open_page(browser, server, "trapeze")
    t0 = state(page)["time"]
    page.wait_for_timeout(1500)
    assert state(page)["time"] - t0 > 0.5
    assert page.evaluate("window.scmPage.frames") > 20
    points = page.evaluate("window.scmPage.scene.info().tugPoints.map(p => p.name)")
    x, y = page.evaluate("window.scmPage.scene.tugPointPositions()[0]")
    before = state(page)["spec"]
    drag(page, points[0], (x + 60, y + 10), moves=15)
    page.wait_for_timeout(300)
    assert state(page)["spec"] != before
    assert_valid(page)
    page.screenshot(path=str(SCREENS / "trapeze-swinging.png"))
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
        page.screenshot(path=str(SCREENS / f"sample-{name}.png"))
    assert errors == []
