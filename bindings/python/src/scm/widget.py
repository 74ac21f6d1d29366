"""scm.Widget: a scene in a Jupyter notebook cell, drawn in the browser and
dragged with the mouse (or a finger), built on anywidget.

    import scm, scm.examples
    scene = scm.File(scm.examples.path("fern")).scene
    w = scm.Widget(scene)
    w                      # drag the red handles; then, in the next cell:
    scene.spec             # the state the drag left

Where the tug runs, and why: in Python, through the C library. The scene
object the notebook holds is the only copy of the state, so what the next
cell reads is what the picture shows, nothing has to be synced back or
reconciled, and no WebAssembly module is shipped into the notebook. The
front end sends each mouse position as a message; while one tug is on its
way newer positions replace each other, so a slow kernel only falls
behind by one move. The drawing code is the web player's (draw.mjs).

Changed the scene from Python? Call refresh() to redraw it.

Without a live front end (nbconvert, a notebook viewer on the web, a
headless run) the cell shows a still picture instead: the display bundle
carries the scene as PNG and SVG beside the widget view, drawn with the
widget's view at the moment it is displayed.
"""
from __future__ import annotations

import base64
import pathlib
from typing import Any, Dict, List, Optional, Sequence, Tuple

try:
    import anywidget
    import traitlets
except ImportError as e:  # an optional dependency: say how to get it
    raise ImportError("scm.Widget needs anywidget: pip install anywidget "
                      "(or pip install 'libscm[widget]')") from e

from ._base import Error, _sequence
from ._graphic import HAS_CAIRO, DisplayList
from ._scene import Scene

_HERE = pathlib.Path(__file__).resolve().parent
_OPS = {"M": 0, "L": 1, "C": 2, "Z": 3}


def _asset(name: str) -> str:
    return (_HERE / name).read_text(encoding="utf-8")


def display_items(dl: DisplayList) -> List[Dict[str, Any]]:
    """A display list as the plain objects draw.mjs paints (the same shape
    as the JavaScript binding's Scene.render().items)."""
    items: List[Dict[str, Any]] = []
    for it in dl:
        if it.kind == "group_begin":
            items.append({"kind": "begin", "opacity": it.opacity})
        elif it.kind == "group_end":
            items.append({"kind": "end"})
        else:
            items.append({
                "kind": "path", "model": -1 if it.model is None else it.model,
                "ops": [_OPS[c[0]] for c in it.commands],
                "points": [float(v) for v in it.points.ravel()],
                "fill": list(it.fill) if it.fill else None,
                "fill_gradient": _gradient(it.fill_gradient) if it.fill else None,
                "stroke": list(it.stroke) if it.stroke else None,
                "stroke_gradient": _gradient(it.stroke_gradient) if it.stroke else None,
                "width": it.stroke_width, "join": it.join, "cap": it.cap,
                "miter_limit": it.miter_limit, "fill_rule": it.fill_rule,
                "dashes": list(it.dashes), "dash_offset": it.dash_offset,
                "opacity": it.opacity})
    return items


def _gradient(g: Optional[dict]) -> Optional[dict]:
    if g is None:
        return None
    return {"kind": g["kind"], "extend": g["extend"], "points": list(g["points"]),
            "stops": [list(s) for s in g["stops"]]}


def fit_view(scene: Scene, width: int, height: int, margin: float = 0.06) -> List[float]:
    """[scale, tx, ty] that fits the pictures at every vertex of every
    factor (the others as they are) into width x height, so that dragging
    never rescales; the scene's state is put back."""
    start = scene.spec
    boxes = [scene.render().bounds]
    try:
        for f in scene.factors:
            for symbol in scene.factor_complex(f).symbols:
                scene.spec = f"{f}:{symbol}=1"
                boxes.append(scene.render().bounds)
            scene.spec = start
    finally:
        scene.spec = start
    x0 = min(b[0] for b in boxes)
    y0 = min(b[1] for b in boxes)
    x1 = max(b[2] for b in boxes)
    y1 = max(b[3] for b in boxes)
    pad = margin * min(width, height)
    s = min((width - 2 * pad) / max(x1 - x0, 1e-9), (height - 2 * pad) / max(y1 - y0, 1e-9))
    return [float(s), float(width / 2 - s * (x0 + x1) / 2), float(height / 2 - s * (y0 + y1) / 2)]


class Widget(anywidget.AnyWidget):
    """A scene drawn in a notebook cell; drag its tug points. `locked`
    names factors that drags must not move."""

    _esm = _asset("draw.mjs") + "\n" + _asset("widget.mjs")

    items: traitlets.List = traitlets.List().tag(sync=True)
    points: traitlets.List = traitlets.List().tag(sync=True)
    factors: traitlets.List = traitlets.List().tag(sync=True)
    states: traitlets.List = traitlets.List().tag(sync=True)
    spec = traitlets.Unicode("").tag(sync=True)
    view: traitlets.List = traitlets.List().tag(sync=True)
    width = traitlets.Int(640).tag(sync=True)
    height = traitlets.Int(480).tag(sync=True)
    report = traitlets.Dict().tag(sync=True)
    error = traitlets.Unicode("").tag(sync=True)
    revision = traitlets.Int(0).tag(sync=True)

    def __init__(self, scene: Scene, width: int = 640, height: int = 480,
                 locked: Sequence[str] = ()) -> None:
        if not isinstance(scene, Scene):
            raise TypeError(f"scene: expected an scm.Scene, got {type(scene).__name__}")
        for name, value in (("width", width), ("height", height)):
            if isinstance(value, bool) or not isinstance(value, int):
                raise TypeError(f"{name}: expected a whole number of pixels (an int), "
                                f"got {value!r}")
        if width < 16 or height < 16:
            raise ValueError(f"width and height: at least 16 pixels, got {width} x {height}")
        locked = _sequence(locked, "locked")
        for f in locked:
            scene.factor_index(f)  # an unknown name is refused now, not at the first drag
        super().__init__(width=width, height=height)
        self.scene = scene
        self.locked = tuple(locked)
        self.factors = [{"name": f, "symbols": list(scene.factor_complex(f).symbols),
                         "simplices": [[scene.factor_complex(f).symbols.index(s) for s in simplex]
                                       for simplex in scene.factor_complex(f).simplices],
                         "layout": scene.factor_complex(f).layout().tolist()}
                        for f in scene.factors]
        self.view = fit_view(scene, width, height)
        self.on_msg(self._on_message)
        self.refresh()

    def refresh(self) -> None:
        """Sends the scene's picture, tug points and state to the browser."""
        sc = self.scene
        with self.hold_sync():
            self.items = display_items(sc.render())
            self.points = [{"name": p, "x": float(xy[0]), "y": float(xy[1])}
                           for p in sc.tug_points for xy in [sc.tug_point_position(p)]]
            self.states = [{"simplex": int(sc.factor(f)[0]),
                            "weights": [float(w) for w in sc.factor(f)[1]]} for f in sc.factors]
            self.spec = sc.spec
            self.revision += 1

    def tug(self, point: str, x: float, y: float) -> None:
        """What a drag's move does: tug point toward (x, y), then redraw. A
        refusal is shown in the widget (and kept in `error`)."""
        try:
            r = self.scene.tug(point, (float(x), float(y)), locked=self.locked)
            self.report = {"stop": r.stop, "residual_after": r.residual_after,
                           "steps": r.steps, "zones_entered": r.zones_entered}
            self.error = ""
        except (Error, ValueError, TypeError) as e:
            self.error = str(e)
        self.refresh()

    def step(self, dt: float) -> None:
        """Advances the scene's time (behaviours, clips), then redraws."""
        self.scene.step(dt)
        self.refresh()

    def still(self) -> DisplayList:
        """What the cell shows as a still picture: the scene's display
        list (draw it with view_affine() at width x height)."""
        return self.scene.render()

    def view_affine(self) -> Tuple[float, float, float, float, float, float]:
        """The widget's view as an affine (a, b, c, d, e, f): picture to
        pixels, the same for every frame (so a drag never rescales)."""
        scale, tx, ty = self.view
        return (scale, 0.0, 0.0, scale, tx, ty)

    def _repr_mimebundle_(self, **kwargs: Any) -> Tuple[Dict[str, Any], Dict[str, Any]]:
        """The widget view (a live front end draws it), and the scene as
        PNG and SVG for everything else: Jupyter stores the whole bundle in
        the notebook and a viewer without the widget's JavaScript shows the
        richest picture it knows, where it would show only text/plain."""
        live = super()._repr_mimebundle_(**kwargs)  # anywidget: (data, metadata) or None
        bundle, metadata = (dict(live[0]), dict(live[1])) if isinstance(live, tuple) else \
            (dict(live or {}), {})
        bundle["text/plain"] = repr(self)
        if HAS_CAIRO:
            picture, view, white = self.still(), self.view_affine(), (1.0, 1.0, 1.0, 1.0)
            png = picture.to_png(self.width, self.height, view=view, background=white)
            bundle["image/png"] = base64.b64encode(png).decode("ascii")
            bundle["image/svg+xml"] = picture.to_svg(self.width, self.height, view=view,
                                                     background=white)
        return bundle, metadata

    def __repr__(self) -> str:
        return (f"scm.Widget({self.width} x {self.height}, factors {list(self.scene.factors)}, "
                f"tug points {list(self.scene.tug_points)}, spec {self.scene.spec!r})")

    def _on_message(self, _widget, content: Any, _buffers) -> None:
        if isinstance(content, dict) and content.get("type") == "tug":
            self.tug(content.get("point"), content.get("x"), content.get("y"))  # type: ignore[arg-type]
