"""scm.Widget: the Python side through its message handler, and the front
end (the real widget.mjs + draw.mjs module anywidget loads) in headless
Chromium, hosted by a plain page whose model object stands in for
Jupyter's: state from GET /state, model.send() as POST /msg, answered by
the widget's own handler in this process. A mouse drags the fern's tip;
the Python scene follows. Screenshots go to build/web-screens/.
"""
import base64
import functools
import http.server
import io
import json
import threading

import numpy as np
import pytest
from PIL import Image

import scm
import scm.examples
from conftest import ROOT

pytest.importorskip("anywidget", reason="pip install anywidget")
from scm.widget import Widget, display_items  # noqa: E402

SCREENS = ROOT / "build" / "web-screens"
SYNCED = ["items", "points", "factors", "states", "spec", "view", "width", "height",
          "report", "error", "revision"]
HOST = """<!doctype html><meta charset="utf-8"><body><div id="cell"></div>
<script type="module">
import widget from './widget.mjs';
const state = await (await fetch('./state')).json();
const listeners = {};
const model = {
  get: (k) => state[k],
  on: (e, f) => (listeners[e] = listeners[e] || []).push(f),
  off: (e, f) => { listeners[e] = (listeners[e] || []).filter((g) => g !== f); },
  send: async (msg) => {
    window.sent = (window.sent || 0) + 1;
    const next = await (await fetch('./msg', { method: 'POST', body: JSON.stringify(msg) })).json();
    const changed = Object.keys(next).filter((k) => JSON.stringify(next[k]) !== JSON.stringify(state[k]));
    Object.assign(state, next);
    for (const k of changed) for (const f of listeners['change:' + k] || []) f();
  },
};
window.model = model;
widget.render({ model, el: document.getElementById('cell') });
window.ready = true;
</script>"""


def fern():
    return scm.File(scm.examples.path("fern")).scene


def test_the_python_side_tugs_and_reports():
    sc = fern()
    w = Widget(sc, width=400, height=300)
    assert w.revision == 1 and len(w.items) == len(sc.render())
    assert [p["name"] for p in w.points] == ["tip"]
    assert [f["name"] for f in w.factors] == ["growth"]
    assert np.array(w.factors[0]["layout"]).shape == (21, 2)
    w._on_message(w, {"type": "tug", "point": "tip", "x": 40.0, "y": -170.0}, [])
    assert w.revision == 2 and w.error == "" and w.report["stop"] == "converged"
    assert w.spec == sc.spec != "growth:seed=1"
    np.testing.assert_allclose(sc.tug_point_position("tip"), [40, -170], atol=1e-9)
    w._on_message(w, {"type": "tug", "point": "leaf", "x": 1, "y": 2}, [])
    assert "no tug point named 'leaf'" in w.error and w.revision == 3
    w._on_message(w, {"type": "tug", "point": "tip", "x": "nan", "y": 2}, [])
    assert w.error and w.spec == sc.spec  # refused, nothing moved
    w._on_message(w, {"type": "unknown"}, [])  # ignored
    with pytest.raises(TypeError, match="scm.Scene"):
        Widget("fern")
    with pytest.raises(ValueError, match="16 pixels"):
        Widget(sc, width=4)
    with pytest.raises(scm.UnknownName, match="'nope'"):
        Widget(sc, locked=["nope"])


def test_locked_factors_hold():
    sc = scm.File(scm.examples.path("arm")).scene
    w = Widget(sc, locked=["shoulder"])
    before = sc.factor("shoulder")[1].copy()
    x, y = sc.tug_point_position("hand")
    w.tug("hand", x - 30, y + 20)
    np.testing.assert_array_equal(sc.factor("shoulder")[1], before)


# What nbconvert and notebook viewers render, richest first (nbconvert's
# default display_data_priority); the widget view needs the live front end.
STATIC_PRIORITY = ["text/html", "application/pdf", "text/latex", "image/svg+xml", "image/png",
                   "image/jpeg", "text/markdown", "text/plain"]


def saved_output(obj):
    """The display_data output Jupyter would store in the .ipynb for obj:
    IPython's own formatter, the bundle made JSON as the kernel sends it."""
    from IPython.core.formatters import DisplayFormatter
    data, metadata = DisplayFormatter().format(obj)
    return json.loads(json.dumps({"output_type": "display_data", "data": data,
                                  "metadata": metadata}))


@pytest.mark.skipif(not scm.HAS_CAIRO, reason="built without cairo")
def test_without_a_live_front_end_the_cell_shows_the_picture():
    pytest.importorskip("IPython")
    sc = fern()
    w = Widget(sc, width=400, height=300)
    output = saved_output(w)
    data = output["data"]
    assert "application/vnd.jupyter.widget-view+json" in data  # the live view is still there
    shown = next(kind for kind in STATIC_PRIORITY if kind in data)
    assert shown == "image/svg+xml" and "<svg" in data[shown]
    png = Image.open(io.BytesIO(base64.b64decode(data["image/png"]))).convert("RGBA")
    assert png.size == (400, 300)
    view = w.view_affine()
    want = Image.open(io.BytesIO(sc.render().to_png(400, 300, view=view,
                                                    background=(1, 1, 1, 1)))).convert("RGBA")
    assert np.array_equal(np.asarray(png), np.asarray(want))
    assert len(set(np.asarray(png).reshape(-1, 4)[:, :3].sum(axis=1).tolist())) > 10  # drawn
    assert "growth" in data["text/plain"]
    assert "object at 0x" not in data["text/plain"]
    # Driven from Python, the still follows the scene, in the same view.
    w.tug("tip", 40.0, -170.0)
    after = saved_output(w)["data"]["image/png"]
    assert after != data["image/png"] and w.view_affine() == view
    SCREENS.mkdir(parents=True, exist_ok=True)
    (SCREENS / "widget-still-after-tug.png").write_bytes(base64.b64decode(after))


def test_display_items_match_the_javascript_binding_shape():
    items = display_items(scm.File(scm.examples.path("beach")).scene.render())
    keys = {"kind", "model", "ops", "points", "fill", "fill_gradient", "stroke",
            "stroke_gradient", "width", "join", "cap", "miter_limit", "fill_rule", "dashes",
            "dash_offset", "opacity"}
    assert all(set(it) == keys for it in items if it["kind"] == "path")
    json.dumps(items)  # plain data, as the comm sends it


@pytest.fixture
def host():
    widget = Widget(fern(), width=480, height=360)

    class Handler(http.server.BaseHTTPRequestHandler):
        def log_message(self, *args):
            pass

        def reply(self, body, kind):
            data = body.encode()
            self.send_response(200)
            self.send_header("Content-Type", kind)
            self.send_header("Content-Length", str(len(data)))
            self.end_headers()
            self.wfile.write(data)

        def state(self):
            return json.dumps({k: getattr(widget, k) for k in SYNCED})

        def do_GET(self):
            if self.path == "/":
                self.reply(HOST, "text/html")
            elif self.path == "/widget.mjs":
                self.reply(widget._esm, "text/javascript")
            elif self.path == "/state":
                self.reply(self.state(), "application/json")
            else:
                self.send_error(404)

        def do_POST(self):
            body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
            widget._on_message(widget, body, [])
            self.reply(self.state(), "application/json")

    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    yield widget, f"http://127.0.0.1:{httpd.server_address[1]}/"
    httpd.shutdown()


def test_dragging_in_the_front_end_moves_the_python_scene(host):
    playwright = pytest.importorskip("playwright.sync_api", reason="pip install playwright")
    from test_web import ARGS, CHROMIUM
    widget, url = host
    with playwright.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        page = browser.new_page(viewport={"width": 900, "height": 520})
        errors = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(url)
        page.wait_for_function("window.ready === true")
        canvas = page.locator("canvas").first
        before = np.asarray(Image.open(io.BytesIO(canvas.screenshot())))
        box = canvas.bounding_box()
        s, tx, ty = widget.view
        tip = widget.scene.tug_point_position("tip")
        goal = (40.0, -170.0)
        to_client = lambda x, y: (box["x"] + s * x + tx, box["y"] + s * y + ty)  # noqa: E731
        page.mouse.move(*to_client(*tip))
        page.mouse.down()
        page.mouse.move(*to_client(*goal), steps=20)
        page.mouse.up()
        # The last position is sent once the one before it is answered.
        page.wait_for_function(f"window.model.get('revision') > 1 && "
                               f"Math.abs(window.model.get('points')[0].y - ({goal[1]})) < 2")
        after = np.asarray(Image.open(io.BytesIO(canvas.screenshot())))
        SCREENS.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(SCREENS / "widget-after-drag.png"))
        assert np.any(before != after, axis=-1).mean() > 0.02
        # The Python scene is where the hand went, and the page shows it.
        np.testing.assert_allclose(widget.scene.tug_point_position("tip"), goal, atol=1.5 / s)
        assert page.evaluate("window.model.get('spec')") == widget.scene.spec
        assert page.evaluate("window.sent") < 21  # moves coalesced while one was on its way
        # A refusal is shown in the cell.
        page.evaluate("window.model.send({type: 'tug', point: 'leaf', x: 0, y: 0})")
        page.wait_for_function("document.body.textContent.includes(\"no tug point named 'leaf'\")")
        assert errors == []
        browser.close()
