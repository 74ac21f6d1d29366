"""Display lists as triangle meshes for GPU hosts (scm_mesh.h): numpy
arrays a renderer uploads as they are, and the batches that say how to
draw them."""
from typing import List, NamedTuple, Optional, Tuple

import numpy as np

from ._base import FloatArray, Numbers, _call, _check, _in, ffi, lib
from ._graphic import DisplayList, _drawn_gradient

__all__ = ["Mesh", "MeshBatch", "HAS_GLU"]

HAS_GLU = bool(lib.SCM_HAS_GLU)
_KINDS = {lib.SCM_MESH_TRIANGLES: "triangles", lib.SCM_MESH_LAYER_BEGIN: "layer_begin",
          lib.SCM_MESH_LAYER_END: "layer_end"}


def _options(tolerance, transform):
    opts = ffi.new("scm_mesh_options *", lib.scm_mesh_options_init())
    opts.tolerance = float(tolerance)
    if transform is not None:
        arr, _ = _in(transform, "transform", 6)
        for i in range(6):
            opts.transform[i] = arr[i]
    return opts


def flatten(display_list: DisplayList, index: int, tolerance: float = 0.25,
            transform: Optional[Numbers] = None) -> List[Tuple[FloatArray, bool]]:
    """Item index's path as polylines in device pixels: a list of
    ((n, 2) float64 points, closed) a subpath (scm_display_list_flatten)."""
    opts = _options(tolerance, transform)
    out = ffi.new("scm_polyline *", {"struct_size": ffi.sizeof("scm_polyline")})
    err = ffi.new("scm_error *")
    status = lib.scm_display_list_flatten(display_list._ptr, index, opts, out, err)
    if status == lib.SCM_ERR_SIZE:  # asked how much room: now give it
        xy = np.empty((out.n_points, 2))
        ends = ffi.new("size_t[]", max(out.n_subpaths, 1))
        closed = ffi.new("unsigned char[]", max(out.n_subpaths, 1))
        out.xy = ffi.cast("double *", ffi.from_buffer(xy, require_writable=True))
        out.cap_points, out.ends, out.closed = out.n_points, ends, closed
        out.cap_subpaths = out.n_subpaths
        _call(lib.scm_display_list_flatten, display_list._ptr, index, opts, out)
    else:  # a path of no points, or a refusal
        _check(status, err)
        xy, ends, closed = np.empty((0, 2)), [], []
    begins = [0] + [ends[i] for i in range(out.n_subpaths - 1)]
    return [(xy[begins[i]:ends[i]].copy(), bool(closed[i])) for i in range(out.n_subpaths)]


class MeshBatch(NamedTuple):
    """One draw step, in order. kind "triangles": draw
    indices[first_index // 3 : (first_index + n_indices) // 3] with
    source-over blending; "layer_begin": when `offscreen`, start a
    transparent offscreen layer (else drawing on directly is the same);
    "layer_end": composite the innermost layer with `opacity`."""
    kind: str
    item: int                 # the display-list item it comes from
    stroke: bool              # triangles: a stroke (else a fill)
    first_vertex: int
    n_vertices: int
    first_index: int
    n_indices: int
    opacity: float            # layers: the layer's opacity
    offscreen: bool           # layers: must be drawn offscreen
    rgba: tuple               # triangles: the paint's colour, alpha folded in
    gradient: Optional[dict]  # triangles: the gradient painted, or None


class Mesh:
    """Triangles of a display list in device pixels: `xy` (n, 2) float32,
    `rgba` (n, 4) uint8 straight colours, `triangles` (m, 3) uint32 indices
    into them, and `batches`, built through `transform` (picture -> pixels,
    an affine a, b, c, d, e, f; DisplayList.fit makes one) within
    `tolerance` pixels of the curves. The arrays are copies: they stay
    valid after the next build. Fills need GLU (HAS_GLU)."""

    def __init__(self, display_list: Optional[DisplayList] = None, tolerance: float = 0.25,
                 transform: Optional[Numbers] = None) -> None:
        out = ffi.new("scm_mesh **")
        _call(lib.scm_mesh_create, lib.scm_py_allocator(), out)
        self._ptr = ffi.gc(out[0], lib.scm_mesh_destroy)
        self._report = ffi.new("scm_mesh_report *", {"struct_size": ffi.sizeof("scm_mesh_report")})
        if display_list is not None:
            self.build(display_list, tolerance, transform)

    def build(self, display_list: DisplayList, tolerance: float = 0.25,
              transform: Optional[Numbers] = None) -> "Mesh":
        """Rebuilds from display_list (the mesh keeps its C memory: steady
        frames allocate nothing there). Returns self."""
        if not isinstance(display_list, DisplayList):
            raise TypeError("display_list: expected a scm.DisplayList")
        _call(lib.scm_mesh_build, self._ptr, display_list._ptr, _options(tolerance, transform),
              self._report)
        return self

    def _array(self, pointer, rows: int, width: int, dtype) -> np.ndarray:
        """A copy of `rows` rows of `width` C values at pointer."""
        if rows == 0:
            return np.zeros((0, width), dtype=dtype)
        size = rows * width * np.dtype(dtype).itemsize
        return np.frombuffer(ffi.buffer(pointer, size), dtype=dtype).reshape(rows, width).copy()

    @property
    def xy(self) -> np.ndarray:
        return self._array(lib.scm_mesh_xy(self._ptr), lib.scm_mesh_vertex_count(self._ptr), 2,
                           np.float32)

    @property
    def rgba(self) -> np.ndarray:
        return self._array(lib.scm_mesh_rgba(self._ptr), lib.scm_mesh_vertex_count(self._ptr),
                           4, np.uint8)

    @property
    def triangles(self) -> np.ndarray:
        return self._array(lib.scm_mesh_indices(self._ptr),
                           lib.scm_mesh_index_count(self._ptr) // 3, 3, np.uint32)

    @property
    def batches(self) -> List[MeshBatch]:
        out = []
        b = ffi.new("scm_mesh_batch *", lib.scm_mesh_batch_init())
        for i in range(lib.scm_mesh_batch_count(self._ptr)):
            _call(lib.scm_mesh_batch_get, self._ptr, i, b)
            out.append(MeshBatch(_KINDS[b.kind], b.item, bool(b.stroke), b.first_vertex,
                                 b.n_vertices, b.first_index, b.n_indices, b.opacity,
                                 bool(b.offscreen), tuple(b.rgba), _drawn_gradient(b.gradient)))
        return out

    @property
    def report(self) -> dict:
        """What the last build did: vertices, triangles, batches, layers,
        offscreen layers, curves flattened, and `limited`: curves, round
        joins and caps cut at the segment limit (the tolerance not met)."""
        r = self._report
        return {"vertices": r.n_vertices, "triangles": r.n_triangles, "batches": r.n_batches,
                "layers": r.n_layers, "offscreen_layers": r.n_offscreen_layers,
                "curves": r.n_curves, "limited": r.n_limited}

    def __len__(self) -> int:
        return lib.scm_mesh_index_count(self._ptr) // 3

    def __repr__(self) -> str:
        return (f"Mesh({len(self)} triangles, {lib.scm_mesh_vertex_count(self._ptr)} vertices, "
                f"{lib.scm_mesh_batch_count(self._ptr)} batches)")


# DisplayList.to_mesh and .flatten are this layer's conveniences (the C
# library has scm_mesh_build and scm_display_list_flatten in scm_mesh.h,
# above scm_graphic.h): defined here, so that _graphic never imports _mesh.
def _to_mesh(self: DisplayList, tolerance: float = 0.25,
             transform: Optional[Numbers] = None) -> Mesh:
    """This list as triangles (scm.Mesh) through transform (None:
    identity), within tolerance pixels of its curves."""
    return Mesh(self, tolerance, transform)


def _flatten(self: DisplayList, index: int, tolerance: float = 0.25,
             transform: Optional[Numbers] = None) -> List[Tuple[FloatArray, bool]]:
    """Item index's path as polylines through transform (None:
    identity), within tolerance of its curves: a list of ((n, 2)
    points, closed), one a subpath."""
    if index < 0:
        index += len(self)
    return flatten(self, index, tolerance, transform)


_to_mesh.__name__, _to_mesh.__qualname__ = "to_mesh", "DisplayList.to_mesh"
_flatten.__name__, _flatten.__qualname__ = "flatten", "DisplayList.flatten"
DisplayList.to_mesh = _to_mesh  # type: ignore[method-assign]
DisplayList.flatten = _flatten  # type: ignore[method-assign]
