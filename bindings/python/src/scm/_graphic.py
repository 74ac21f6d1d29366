"""Graphics (the rendering map), display lists, and writing them as PNG,
SVG, PDF or a numpy RGBA array through the cairo backend."""
import os
from dataclasses import dataclass
from typing import (TYPE_CHECKING, Any, Dict, Iterator, List, Literal, Optional, Sequence, Tuple,
                    Union, overload)

import numpy as np
import numpy.typing as npt

from ._base import (FloatArray, Key, NoOtherKeywords, Numbers, UnknownName, Unsupported, _call,
                    _def, _in, _name_list, _out, _real, _refuse, _refusing_others, _sequence,
                    _string, _whole, ffi, lib, Unpack)
from ._core import Instance, Report, Tugger, _options, _tug

if TYPE_CHECKING:  # for the to_mesh stub only (never run: _mesh imports this module)
    from ._mesh import Mesh


__all__ = ["param", "Graphic", "DisplayList", "DisplayItem", "HAS_CAIRO"]

HAS_CAIRO = bool(lib.SCM_HAS_CAIRO)


class param:
    """A binding to configuration parameter `index` (plain numbers are
    constants; strings name a parameter of the graphic)."""

    def __init__(self, index: int) -> None:
        self.index = _whole(index, "index")

    def __repr__(self) -> str:
        return f"param({self.index})"


Number = Union[float, int, str, param]
# A paint: RGBA numbers (each a constant or a parameter) or a gradient dict.
Paint = Union[Sequence[Number], Dict[str, Any]]

_KINDS = {"translate": (lib.SCM_TRANSFORM_TRANSLATE, 2), "rotate": (lib.SCM_TRANSFORM_ROTATE, 3),
          "scale": (lib.SCM_TRANSFORM_SCALE, 4), "affine": (lib.SCM_TRANSFORM_AFFINE, 6),
          "rubber": (lib.SCM_TRANSFORM_RUBBER, 4)}
_OPS = {"M": (lib.SCM_PATH_MOVE, 1), "L": (lib.SCM_PATH_LINE, 1), "C": (lib.SCM_PATH_CURVE, 3),
        "Z": (lib.SCM_PATH_CLOSE, 0)}
_OP_LETTER = {v[0]: k for k, v in _OPS.items()}
_JOINS = {"miter": lib.SCM_JOIN_MITER, "round": lib.SCM_JOIN_ROUND, "bevel": lib.SCM_JOIN_BEVEL}
_CAPS = {"butt": lib.SCM_CAP_BUTT, "round": lib.SCM_CAP_ROUND, "square": lib.SCM_CAP_SQUARE}
_RULES = {"nonzero": lib.SCM_FILL_NONZERO, "evenodd": lib.SCM_FILL_EVEN_ODD}
_EXTENDS = {"pad": lib.SCM_EXTEND_PAD, "repeat": lib.SCM_EXTEND_REPEAT,
            "reflect": lib.SCM_EXTEND_REFLECT}
_ITEM_KINDS = {lib.SCM_ITEM_PATH: "path", lib.SCM_ITEM_GROUP_BEGIN: "group_begin",
               lib.SCM_ITEM_GROUP_END: "group_end"}
NO_GROUP = ffi.cast("size_t", -1)
# SCM_NO_MODEL and SCM_SCENE_NONE: "no index" ((size_t)-1).
NO_INDEX = int(ffi.cast("size_t", -1))


def _choice(table, value, name):
    if value not in table:
        raise ValueError(f"{name}: expected one of {list(table)}, got {value!r}")
    return table[value]


class Graphic:
    """A 2D vector graphic whose numbers are constants or configuration
    parameters (paper sections 2.1 and 3). `params` is the parameter count
    or their names (names can then be used in bindings and match a
    model's parameters)."""

    def __init__(self, params: Union[int, Sequence[str]] = 0) -> None:
        self.param_names = None if isinstance(params, int) else tuple(_sequence(params, "params"))
        n = params if isinstance(params, int) else len(params)
        out = ffi.new("scm_graphic **")
        _call(lib.scm_graphic_create, _def("scm_graphic_def"), n, out)
        self._ptr = ffi.gc(out[0], lib.scm_graphic_destroy)
        self.preview: Optional[np.ndarray] = None  # configuration _repr_png_ shows

    @classmethod
    def _borrow(cls, ptr: Any) -> "Graphic":
        self = cls.__new__(cls)
        self.param_names = None
        self._ptr = ffi.gc(lib.scm_graphic_reference(ptr), lib.scm_graphic_destroy)
        self.preview = None
        return self

    @property
    def param_count(self) -> int:
        """How many configuration parameters the graphic reads."""
        return int(lib.scm_graphic_param_count(self._ptr))

    @property
    def frame_count(self) -> int:
        """Frames, the root (frame 0) included."""
        return int(lib.scm_graphic_frame_count(self._ptr))

    @property
    def item_count(self) -> int:
        """Top-level items: paths, groups and instances."""
        return int(lib.scm_graphic_item_count(self._ptr))

    def _binding(self, value: Number, where: str):
        b = ffi.new("scm_binding *")
        if isinstance(value, param):
            b.param = value.index
        elif isinstance(value, str):
            if self.param_names is None or value not in self.param_names:
                raise UnknownName(f"{where}: the graphic has no parameter named '{value}'",
                                  "SCM_ERR_UNKNOWN_NAME")
            b.param = self.param_names.index(value)
        else:
            b.param, b.value = -1, float(value)
        return b[0]

    def _bindings(self, values: Sequence[Number], where: str):
        arr = ffi.new("scm_binding[]", max(len(values), 1))
        for i, v in enumerate(values):
            arr[i] = self._binding(v, f"{where}[{i}]")
        return arr

    def add_frame(self, kind: str, params: Sequence[Number], parent: Union[int, str] = 0,
                  name: Optional[str] = None) -> int:
        """A frame under parent (an index or a frame name): "translate" (tx,
        ty), "rotate" (angle, px, py), "scale" (sx, sy, px, py), "affine" (a,
        b, c, d, e, f) or "rubber" (ox, oy, angle, stretch); named when name
        is given (what Scene.attach refers to). Returns its index."""
        k, count = _choice(_KINDS, kind, "kind")
        out = ffi.new("size_t *")
        _call(lib.scm_graphic_add_frame, self._ptr, self.frame_index(parent), k,
              self._bindings(params, kind), len(params), out)
        if name is not None:
            self.name_frame(out[0], name)
        return out[0]

    def name_frame(self, frame: int, name: str) -> None:
        """Names an added frame (distinct within the graphic; frame 0 is "root")."""
        _call(lib.scm_graphic_name_frame, self._ptr, frame, name.encode())

    @property
    def frames(self) -> Tuple[Optional[str], ...]:
        """Frame names, in index order (None for an unnamed frame)."""
        return tuple(_string(lib.scm_graphic_frame_name(self._ptr, i))
                     for i in range(self.frame_count))

    def frame_index(self, frame: Union[int, str]) -> int:
        """The index of a frame given by name or index."""
        if isinstance(frame, (int, np.integer)):
            return int(frame)
        out = ffi.new("size_t *")
        _call(lib.scm_graphic_frame_index, self._ptr, frame.encode(), out)
        return out[0]

    def _gradient(self, spec: dict, where: str):
        """A scm_gradient_def from {"linear": (x1, y1, x2, y2) | "radial": (cx,
        cy, r, fx, fy, fr), "stops": [(offset, r, g, b, a), ...], "frame": i,
        "extend": "pad" | "repeat" | "reflect"}."""
        g = ffi.new("scm_gradient_def *", lib.scm_gradient_def_init())
        unknown = set(spec) - {"linear", "radial", "stops", "frame", "extend"}
        if unknown or ("linear" in spec) == ("radial" in spec):
            raise ValueError(f"{where}: a gradient is {{'linear': (x1, y1, x2, y2) or 'radial': "
                             f"(cx, cy, r, fx, fy, fr), 'stops': [(offset, r, g, b, a), ...]}}")
        kind = "linear" if "linear" in spec else "radial"
        points = spec[kind]
        if len(points) != (4 if kind == "linear" else 6):
            raise ValueError(f"{where}.{kind}: expected {4 if kind == 'linear' else 6} numbers")
        g.kind = lib.SCM_GRADIENT_LINEAR if kind == "linear" else lib.SCM_GRADIENT_RADIAL
        for i, v in enumerate(points):
            g.points[i] = self._binding(v, f"{where}.{kind}[{i}]")
        stops = spec["stops"]
        if not 1 <= len(stops) <= 16:
            raise ValueError(f"{where}.stops: {len(stops)} stops (1 to 16)")
        g.n_stops = len(stops)
        for i, stop in enumerate(stops):
            if len(stop) != 5:
                raise ValueError(f"{where}.stops[{i}]: expected (offset, r, g, b, a)")
            for k, v in enumerate(stop):
                g.stops[i][k] = self._binding(v, f"{where}.stops[{i}]")
        g.frame = self.frame_index(spec.get("frame", 0))
        g.extend = _choice(_EXTENDS, spec.get("extend", "pad"), "extend")
        return g

    @_refusing_others
    def add_path(self, commands: Sequence[tuple], frames: Optional[Sequence[int]] = None,
                 frame: int = 0, fill: Optional[Paint] = None, stroke: Optional[Paint] = None,
                 stroke_width: Number = 1.0,
                 join: str = "miter", cap: str = "butt", opacity: Number = 1.0,
                 group: Optional[int] = None, fill_rule: str = "nonzero",
                 miter_limit: Number = 10.0, dashes: Sequence[Number] = (),
                 dash_offset: Number = 0.0,
            **refused: "Unpack[NoOtherKeywords]") -> Optional[int]:
        """A path from commands ("M", x, y), ("L", x, y), ("C", x1, y1, x2,
        y2, x, y), ("Z",); fill and stroke are RGBA 4-tuples, gradients
        (a dict, see _gradient: linear or radial, stops of (offset, r, g, b,
        a), every number bindable) or None. `frames` gives each point's frame
        (else all in `frame`); fill_rule "nonzero" or "evenodd"; dashes are
        dash and gap lengths (up to 16). Returns its top-level item index,
        or None inside a group."""
        if refused:  # a keyword it does not take: say which it does
            _refuse(Graphic.add_path, refused)
        ops: List[int] = []
        coords: List[Number] = []
        for c in commands:
            op, count = _choice(_OPS, c[0], "command")
            if len(c) != 1 + 2 * count:
                raise ValueError(f"command {c[0]}: expected {2 * count} numbers, got {len(c) - 1}")
            ops.append(op)
            coords.extend(c[1:])
        d = ffi.new("scm_path_def *", lib.scm_path_def_init())
        keep = [ffi.new("scm_path_op[]", ops or [0]), self._bindings(coords, "points")]
        d.n_ops, d.ops = len(ops), keep[0]
        d.n_points, d.points = len(coords) // 2, keep[1]
        if frames is not None:
            keep.append(ffi.new("size_t[]", list(frames) or [0]))
            if len(frames) != d.n_points:
                raise ValueError(f"frames: expected {d.n_points}, got {len(frames)}")
            d.frames = keep[-1]
        d.frame = frame
        for enabled, rgba, name in ((fill, d.fill_rgba, "fill"), (stroke, d.stroke_rgba, "stroke")):
            if isinstance(enabled, dict):
                keep.append(self._gradient(enabled, name))
                setattr(d, f"{name}_gradient", keep[-1])
            elif enabled is not None:
                if len(enabled) != 4:
                    raise ValueError(f"{name}: expected RGBA (4 numbers) or a gradient")
                for i, v in enumerate(enabled):
                    rgba[i] = self._binding(v, f"{name}[{i}]")
        d.fill_rule = _choice(_RULES, fill_rule, "fill_rule")
        d.miter_limit = self._binding(miter_limit, "miter_limit")
        d.dash_offset = self._binding(dash_offset, "dash_offset")
        if dashes:
            keep.append(self._bindings(list(dashes), "dashes"))
            d.n_dashes, d.dashes = len(dashes), keep[-1]
        d.fill, d.stroke = fill is not None, stroke is not None
        d.stroke_width = self._binding(stroke_width, "stroke_width")
        d.join, d.cap = _choice(_JOINS, join, "join"), _choice(_CAPS, cap, "cap")
        d.opacity = self._binding(opacity, "opacity")
        if group is not None:
            d.group = group
        out = ffi.new("size_t *")
        _call(lib.scm_graphic_add_path, self._ptr, d, out)
        return None if out[0] == NO_GROUP else out[0]

    def add_group(self, opacity: Number = 1.0) -> Tuple[int, int]:
        """A group: returns (group index for add_path, top-level item)."""
        group, item = ffi.new("size_t *"), ffi.new("size_t *")
        _call(lib.scm_graphic_add_group, self._ptr, self._binding(opacity, "opacity"), group,
              item)
        return group[0], item[0]

    def add_instance(self, child: "Graphic", bindings: Sequence[Number] = (),
                     frame: int = 0) -> int:
        """Places child in frame, its parameters bound to bindings of this
        graphic. The C graphic keeps its own reference to child."""
        out = ffi.new("size_t *")
        _call(lib.scm_graphic_add_instance, self._ptr, frame, child._ptr,
              self._bindings(bindings, "bindings"), len(bindings), out)
        return out[0]

    def add_tug_point(self, name: str, path: int, index: int) -> int:
        """Names point `index` of document path `path` as a tug point."""
        out = ffi.new("size_t *")
        _call(lib.scm_graphic_add_tug_point, self._ptr, name.encode(), path, index, out)
        return out[0]

    def add_tug_frame(self, name: str, frame: int) -> int:
        """Names a frame's origin as a tug point."""
        out = ffi.new("size_t *")
        _call(lib.scm_graphic_add_tug_frame, self._ptr, name.encode(), frame, out)
        return out[0]

    def add_tug_nested(self, name: str, item: int, child_point: int) -> int:
        """Names a nested instance's tug point (item: its top-level item)."""
        out = ffi.new("size_t *")
        _call(lib.scm_graphic_add_tug_nested, self._ptr, name.encode(), item, child_point, out)
        return out[0]

    @property
    def tug_points(self) -> Tuple[str, ...]:
        """Tug point names, in index order."""
        return _name_list(lib.scm_graphic_tug_point_count, lib.scm_graphic_tug_point_name, self._ptr)

    def tug_point_index(self, point: Union[int, str]) -> int:
        """The index of a tug point given by name or index."""
        if isinstance(point, (int, np.integer)):
            return int(point)
        out = ffi.new("size_t *")
        _call(lib.scm_graphic_tug_point_index, self._ptr, point.encode(), out)
        return out[0]

    @overload
    def tug_point_position(self, point: Key, config: Numbers,
                           jacobian: Literal[False] = False) -> FloatArray: ...

    @overload
    def tug_point_position(self, point: Key, config: Numbers, jacobian: Literal[True]
                           ) -> Tuple[FloatArray, FloatArray]: ...

    def tug_point_position(self, point: Key, config: Numbers, jacobian: bool = False
                           ) -> Union[FloatArray,
                                      Tuple[FloatArray, FloatArray]]:
        """The point's (x, y) for config; with jacobian, also d(x, y)/d(config)
        as a (2, params) array."""
        c, cp = _in(config, "config", self.param_count)
        xy = ffi.new("double[2]")
        jac, jp = (None, ffi.NULL)
        if jacobian:
            jac, jp = _out(None, (2, self.param_count), "jacobian")
        _call(lib.scm_graphic_tug_point_position, self._ptr, self.tug_point_index(point), cp,
              c.size, xy, jp, 0 if jac is None else jac.size)
        pos = np.array([xy[0], xy[1]], dtype=np.float64)
        return pos if jac is None else (pos, jac)

    def render(self, config: Optional[Numbers] = None,
               order: Optional[Sequence[int]] = None) -> "DisplayList":
        """The display list for config (zeros if None), items in document
        order or in `order` (a permutation of the top-level items)."""
        if config is None:
            config = np.zeros(self.param_count)
        c, cp = _in(config, "config", self.param_count)
        op, n = ffi.NULL, 0
        if order is not None:
            op, n = ffi.new("int32_t[]", list(order) or [0]), len(order)
        dl = DisplayList()
        _call(lib.scm_graphic_render, self._ptr, cp, c.size, op, n, dl._ptr)
        return dl

    def _repr_png_(self) -> Optional[bytes]:
        return self.render(self.preview).to_png() if HAS_CAIRO else None

    def _repr_svg_(self) -> Optional[str]:
        return self.render(self.preview).to_svg() if HAS_CAIRO else None

    def __repr__(self) -> str:
        return (f"Graphic({self.param_count} params, {self.frame_count} frames, "
                f"{self.item_count} items, tug points {list(self.tug_points)})")


@dataclass
class DisplayItem:
    """One entry of a display list: a path with absolute geometry and its
    paints, or the beginning or end of a group; `model` is the scene model
    it came from (None outside a scene), `nesting` the top-level items of the
    nested instances it lies in, and `path` its path in the innermost
    graphic. The paint rules are scm_graphic.h's (nonzero fill, miter limit
    10, absolute stroke widths, group opacity composited offscreen)."""
    kind: str
    path: int
    commands: List[tuple]
    points: np.ndarray
    fill: Optional[Tuple[float, float, float, float]]
    stroke: Optional[Tuple[float, float, float, float]]
    stroke_width: float
    join: str
    cap: str
    opacity: float
    model: Optional[int] = None
    nesting: Tuple[int, ...] = ()
    fill_rule: str = "nonzero"
    miter_limit: float = 10.0
    dashes: Tuple[float, ...] = ()
    dash_offset: float = 0.0
    fill_gradient: Optional[dict] = None    # {"kind", "extend", "points", "stops"}
    stroke_gradient: Optional[dict] = None


@ffi.def_extern(error=1)  # an exception in Python stops the writer
def scm_py_write(closure, data, length):
    ffi.from_handle(closure).append(bytes(ffi.buffer(data, length)))
    return 0


def _pixels(value: object, name: str) -> int:
    """A width or height: a whole number (an int, not 100.5 or "100")."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name}: expected a whole number of pixels (an int), got {value!r}")
    if not -2**31 <= value < 2**31:  # cffi's own words would not name the option
        raise ValueError(f"{name}: {value} is not in 1 to 32768")
    return int(value)


def _render_options(width: object, height: object, fit: object, margin: object,
                    view: object, background: object):
    """scm_render_options from to_png's and save's options, each checked
    here (the library checks the sizes' and margin's ranges). fit None:
    fit unless a view is given."""
    o = ffi.new("scm_render_options *", lib.scm_render_options_init())
    o.width, o.height = _pixels(width, "width"), _pixels(height, "height")
    o.margin = _real(margin, "margin")
    if fit is None:
        fit = view is None
    if not isinstance(fit, (bool, np.bool_)):
        raise TypeError(f"fit: expected True or False, got {fit!r}")
    if fit and view is not None:  # the view would be ignored without a word
        raise ValueError("fit and view: fit=True scales the bounds into the image and "
                         "ignores view; give view= alone (or fit=False) to draw through it")
    o.fit = bool(fit)
    if view is not None:
        v, _ = _in(view, "view", 6)
        for i in range(6):
            o.view[i] = v[i]
    if background is not None:
        b, _ = _in(background, "background", 4)
        for i in range(4):
            o.background[i] = b[i]
    return o


def _need_cairo():
    if not HAS_CAIRO:
        raise Unsupported("libscm was built without cairo (-Dcairo=disabled)",
                          "SCM_ERR_UNSUPPORTED")


def _drawn_gradient(g) -> Optional[dict]:
    """A display item's gradient as a dict (None for a plain colour)."""
    if g == ffi.NULL:
        return None
    linear = g.kind == lib.SCM_GRADIENT_LINEAR
    return {"kind": "linear" if linear else "radial",
            "extend": {v: k for k, v in _EXTENDS.items()}[g.extend],
            "points": tuple(g.points[i] for i in range(4 if linear else 6)),
            "stops": [tuple(g.stops[i][k] for k in range(5)) for i in range(g.n_stops)]}


class DisplayList:
    """Absolute geometry and paints in draw order, from Graphic.render,
    Instance.render or Scene.render. Sequence of DisplayItem."""

    def __init__(self) -> None:
        out = ffi.new("scm_display_list **")
        _call(lib.scm_display_list_create, lib.scm_py_allocator(), out)
        self._ptr = ffi.gc(out[0], lib.scm_display_list_destroy)

    def __len__(self) -> int:
        return int(lib.scm_display_list_count(self._ptr))

    def append(self, other: "DisplayList", transform: Optional[Numbers] = None) -> "DisplayList":
        """Appends a copy of other's items, their points through transform
        (an affine a, b, c, d, e, f; None: identity): an overlay over a
        picture. Returns self."""
        t = ffi.NULL
        if transform is not None:
            arr, t = _in(transform, "transform", 6)
        _call(lib.scm_display_list_append, self._ptr, other._ptr, t)
        return self

    def __getitem__(self, index: int) -> DisplayItem:
        if index < 0:
            index += len(self)
        if index < 0:
            raise IndexError(f"index: the display list has {len(self)} items")
        it = ffi.new("scm_display_item *", lib.scm_display_item_init())
        _call(lib.scm_display_list_item, self._ptr, index, it)
        pts = np.array(ffi.unpack(it.points, 2 * it.n_points) if it.n_points else [],
                       dtype=np.float64).reshape(-1, 2)
        commands, p = [], 0
        for i in range(it.n_ops):
            letter = _OP_LETTER[it.ops[i]]
            count = _OPS[letter][1]
            commands.append((letter,) + tuple(pts[p:p + count].ravel().tolist()))
            p += count
        return DisplayItem(_ITEM_KINDS[it.kind], it.path, commands, pts,
                           tuple(it.fill_rgba) if it.fill else None,
                           tuple(it.stroke_rgba) if it.stroke else None, it.stroke_width,
                           {v: k for k, v in _JOINS.items()}[it.join],
                           {v: k for k, v in _CAPS.items()}[it.cap], it.opacity,
                           None if it.model == NO_INDEX else it.model,
                           tuple(it.nesting[i] for i in range(it.n_nesting)),
                           {v: k for k, v in _RULES.items()}[it.fill_rule], it.miter_limit,
                           tuple(it.dashes[i] for i in range(it.n_dashes)), it.dash_offset,
                           _drawn_gradient(it.fill_gradient),
                           _drawn_gradient(it.stroke_gradient))

    def __iter__(self) -> Iterator[DisplayItem]:
        return (self[i] for i in range(len(self)))

    @property
    def bounds(self) -> FloatArray:
        """x0, y0, x1, y1 of every point, grown by half the stroke width."""
        box = np.empty(4)
        _call(lib.scm_display_list_bounds, self._ptr,
              ffi.cast("double *", ffi.from_buffer(box, require_writable=True)))
        return box

    def fit(self, width: float, height: float, margin: float = 8.0) -> FloatArray:
        """The view (a, b, c, d, e, f) that scales the bounds into width x
        height less margin, centred: what to_png(fit=True) draws with, and
        a Mesh's transform."""
        view = np.empty(6)
        _call(lib.scm_display_list_fit, self._ptr, float(width), float(height), float(margin),
              ffi.cast("double *", ffi.from_buffer(view, require_writable=True)))
        return view

    if TYPE_CHECKING:  # the mesh layer's conveniences: _mesh defines them on this class
        def to_mesh(self, tolerance: float = 0.25, transform: Optional[Numbers] = None
                    ) -> "Mesh": ...

        def flatten(self, index: int, tolerance: float = 0.25,
                    transform: Optional[Numbers] = None) -> List[Tuple[FloatArray, bool]]: ...

    def _write(self, format, width, height, fit, margin, view, background) -> bytes:
        _need_cairo()
        chunks: List[bytes] = []
        handle = ffi.new_handle(chunks)
        _call(lib.scm_cairo_write, self._ptr, format,
              _render_options(width, height, fit, margin, view, background),
              lib.scm_py_write, handle)
        return b"".join(chunks)

    @_refusing_others
    def to_png(self, width: int = 256, height: int = 256, fit: Optional[bool] = None,
               margin: float = 8.0, view: Optional[Numbers] = None,
               background: Optional[Numbers] = None,
            **refused: "Unpack[NoOtherKeywords]") -> bytes:
        """PNG bytes, width x height pixels. fit (the default unless a view
        is given) scales the bounds into the image within margin; else
        `view` (an affine a, b, c, d, e, f) maps picture to pixels: give
        the same view to every frame of a drag and nothing jumps in scale
        (fit() makes one). background: RGBA (default transparent)."""
        if refused:  # a keyword it does not take: say which it does
            _refuse(DisplayList.to_png, refused)
        return self._write(lib.SCM_FORMAT_PNG, width, height, fit, margin, view, background)

    @_refusing_others
    def to_svg(self, width: int = 256, height: int = 256, fit: Optional[bool] = None,
               margin: float = 8.0, view: Optional[Numbers] = None,
               background: Optional[Numbers] = None,
            **refused: "Unpack[NoOtherKeywords]") -> str:
        """An SVG document (options as to_png, in points)."""
        if refused:  # a keyword it does not take: say which it does
            _refuse(DisplayList.to_svg, refused)
        return self._write(lib.SCM_FORMAT_SVG, width, height, fit, margin, view,
                           background).decode("utf-8")

    @_refusing_others
    def to_pdf(self, width: int = 256, height: int = 256, fit: Optional[bool] = None,
               margin: float = 8.0, view: Optional[Numbers] = None,
               background: Optional[Numbers] = None,
            **refused: "Unpack[NoOtherKeywords]") -> bytes:
        """PDF bytes (options as to_png, in points)."""
        if refused:  # a keyword it does not take: say which it does
            _refuse(DisplayList.to_pdf, refused)
        return self._write(lib.SCM_FORMAT_PDF, width, height, fit, margin, view, background)

    @_refusing_others
    def to_rgba(self, width: int = 256, height: int = 256, fit: Optional[bool] = None,
                margin: float = 8.0, view: Optional[Numbers] = None,
                background: Optional[Numbers] = None,
                out: Optional[npt.NDArray[np.uint8]] = None,
            **refused: "Unpack[NoOtherKeywords]") -> npt.NDArray[np.uint8]:
        """(height, width, 4) uint8 straight RGBA (options as to_png),
        written in place into `out` when given."""
        if refused:  # a keyword it does not take: say which it does
            _refuse(DisplayList.to_rgba, refused)
        _need_cairo()
        options = _render_options(width, height, fit, margin, view, background)
        if out is None:
            out = np.zeros((options.height, options.width, 4), dtype=np.uint8)
        elif out.dtype != np.uint8 or out.shape != (height, width, 4):
            raise ValueError(f"out: expected a uint8 array of shape {(height, width, 4)}")
        elif not out.flags.c_contiguous or not out.flags.writeable:
            raise ValueError("out: the array must be C-contiguous and writeable")
        _call(lib.scm_cairo_render_rgba, self._ptr, options,
              ffi.cast("unsigned char *", ffi.from_buffer(out, require_writable=True)), out.size)
        return out

    def draw(self, context: Any) -> None:
        """Draws on a cairocffi Context in its current user space (picture
        coordinates): how a host composes scm pictures with its own
        drawing. The context must use the same libcairo as libscm."""
        _need_cairo()
        pointer = getattr(context, "_pointer", None)
        if pointer is None:
            raise TypeError("context: expected a cairocffi.Context")
        import cairocffi
        address = int(cairocffi.ffi.cast("uintptr_t", pointer))
        _call(lib.scm_cairo_draw, self._ptr, ffi.cast("cairo_t *", address))

    @_refusing_others
    def save(self, path: Union[str, os.PathLike[str]], *, width: int = 256,
             height: int = 256, fit: Optional[bool] = None, margin: float = 8.0,
             view: Optional[Numbers] = None, background: Optional[Numbers] = None,
            **refused: "Unpack[NoOtherKeywords]") -> None:
        """Writes a PNG, SVG or PDF file, chosen by the path's extension
        (options as to_png). Everything is checked before the file is
        touched, and the file is replaced atomically (scm_cairo_write_file):
        a refusal or a failure leaves what was there as it was."""
        if refused:  # a keyword it does not take: say which it does
            _refuse(DisplayList.save, refused)
        _need_cairo()
        ext = os.fspath(path).rsplit(".", 1)[-1].lower()
        fmt = _choice({"png": lib.SCM_FORMAT_PNG, "svg": lib.SCM_FORMAT_SVG,
                       "pdf": lib.SCM_FORMAT_PDF}, ext, "extension")
        options = _render_options(width, height, fit, margin, view, background)
        _call(lib.scm_cairo_write_file, self._ptr, fmt, os.fsencode(path), options)

    def _repr_png_(self) -> Optional[bytes]:
        return self.to_png() if HAS_CAIRO else None

    def _repr_svg_(self) -> Optional[str]:
        return self.to_svg() if HAS_CAIRO else None

    def __repr__(self) -> str:
        return f"DisplayList({len(self)} items)"


# Instance.tug_points and Instance.render take a graphic, so they are this
# layer's (the C library's scm_instance_tug_points and scm_instance_render
# are in scm_graphic.h, above scm_hysteresis.h): defined here and put on the
# core's Instance, so that _core never imports _graphic.
@_refusing_others
def _tug_points(self: Instance, tugger: Tugger, graphic: Graphic, points: Sequence[Key],
                goals: Numbers, weights: Optional[Numbers] = None,
                report: Optional[Report] = None, *, max_iterations: Optional[int] = None,
                tolerance: Optional[float] = None, svd_rtol: Optional[float] = None,
                damping: Optional[float] = None, svd: Optional[str] = None,
                locked: Sequence[Key] = (), max_face_moves: Optional[int] = None,
                stationarity_tol: Optional[float] = None, max_restarts: Optional[int] = None,
                **refused: "Unpack[NoOtherKeywords]") -> Report:
    """Tugs tug points of graphic (names or indices) toward goals
    ((x, y) per point, flat): image-space tugging (options as
    Tugger.tug)."""
    if refused:  # a keyword it does not take: say which it does
        _refuse(Instance.tug_points, refused)
    idx = [graphic.tug_point_index(p) for p in _sequence(points, "points")]
    pts = ffi.new("size_t[]", idx or [0])
    options = _options(self.model.space, max_iterations, tolerance, svd_rtol, damping, svd,
                       locked, max_face_moves, stationarity_tol, max_restarts)
    return _tug(lib.scm_instance_tug_points,
                (self._ptr, tugger._ptr, graphic._ptr, pts, len(idx)), goals, weights,
                2 * len(idx), options, report)


def _render(self: Instance, graphic: Graphic) -> DisplayList:
    """The display list of graphic at the instance's configuration and zone's draw order."""
    dl = DisplayList()
    _call(lib.scm_instance_render, self._ptr, graphic._ptr, dl._ptr)
    return dl


_tug_points.__name__, _tug_points.__qualname__ = "tug_points", "Instance.tug_points"
_render.__name__, _render.__qualname__ = "render", "Instance.render"
Instance.tug_points = _tug_points  # type: ignore[method-assign]
Instance.render = _render  # type: ignore[method-assign]
