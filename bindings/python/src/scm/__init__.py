"""libscm for Python: simplicial configuration modeling.

Build a state space from simplicial complexes, put a configuration at each
vertex (a Model), evaluate any state (driving), drag points of the picture
and let the library find the state that follows (tugging), and render
through cairo. Scene files (docs/format.md) load with scm.File.

    >>> import scm
    >>> ring = scm.Complex(["a", "b", "c"], [["a", "b"], ["b", "c"], ["c", "a"]])
    >>> space = scm.Space([ring])
    >>> space.vertex_count
    3

See docs/tutorial.md for the paper's S1 x S2 example."""
# The modules import downward only, in the C pipeline's order (scm_complex.h
# ... scm_hysteresis.h, scm_graphic.h, scm_mesh.h, scm_scene.h):
#
#     _base -> _core -> _graphic -> _mesh -> _scene -> widget, __main__
#
# _base (errors, ffi/lib, argument helpers) imports nothing of the package;
# each module imports only from modules to its left (tests/test_layers.py
# checks it). A convenience that builds a higher layer's object lives in
# that layer and is put on the lower class there: Instance.render and
# Instance.tug_points in _graphic, DisplayList.to_mesh and .flatten in _mesh
# (annotation-only imports under TYPE_CHECKING type them in the lower one).
from ._base import (Error, InvalidArgument, InvalidComplex, IOFailure, LimitExceeded, Mismatch,
                    NoMemory, NotFinite, NotInComplex, NumericError, OutOfRange, SizeMismatch,
                    UnknownName, Unsupported, ffi as _ffi, lib as _lib, live_allocations)
from ._core import Complex, EvalPlan, Instance, Model, Report, Space, State, Tugger, TugPlan
from ._graphic import HAS_CAIRO, DisplayItem, DisplayList, Graphic, param
from ._mesh import HAS_GLU, Mesh, MeshBatch
from ._scene import HAS_JSON, Clip, File, Scene

__version__ = _ffi.string(_lib.scm_version_string()).decode()
HAS_LAPACKE = bool(_lib.SCM_HAS_LAPACKE)

__all__ = ["Complex", "Space", "State", "Model", "Tugger", "Report", "Instance", "EvalPlan",
           "TugPlan", "Graphic",
           "param", "DisplayList", "DisplayItem", "Scene", "Clip", "File", "Error",
           "InvalidArgument", "NoMemory", "SizeMismatch", "NotFinite", "UnknownName",
           "OutOfRange", "InvalidComplex", "NotInComplex", "Mismatch", "LimitExceeded",
           "Unsupported", "NumericError", "IOFailure", "live_allocations", "HAS_CAIRO",
           "HAS_JSON", "HAS_LAPACKE", "HAS_GLU", "Mesh", "MeshBatch", "Widget", "__version__"]


def __getattr__(name):
    # scm.Widget imports anywidget (an optional dependency) on first use only.
    if name == "Widget":
        from .widget import Widget
        return Widget
    raise AttributeError(f"module 'scm' has no attribute {name!r}")
