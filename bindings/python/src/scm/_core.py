"""Complexes, state spaces, states, models, tugging and instances: the
Python layer over libscm's core (scm_complex.h to scm_hysteresis.h).
Arrays cross into C without copies (numpy buffers through
ffi.from_buffer); every object keeps alive what it depends on, so objects
can be dropped in any order. Imports _base only."""
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from ._base import (Error, FloatArray, Key, NoOtherKeywords, Numbers, Params, UnknownName, _call,
                    _check, _def, _err, _in, _name_list, _names, _out, _out_flat, _real, _refuse,
                    _refusing_others, _sequence, _whole, ffi, lib, Unpack)

if TYPE_CHECKING:  # for the stubs' annotations only (never run: _graphic imports this module)
    from ._graphic import DisplayList, Graphic

__all__ = ["Complex", "Space", "State", "Model", "Tugger", "Report", "Instance", "EvalPlan",
           "TugPlan"]


class Complex:
    """A simplicial complex: named symbols and top-level simplices (section
    2.3). Immutable."""

    def __init__(self, symbols: Sequence[str], simplices: Sequence[Sequence[str]]) -> None:
        sym, keep1 = _names(symbols, "symbols")
        simplices = [_sequence(s, f"simplices[{i}]")
                     for i, s in enumerate(_sequence(simplices, "simplices"))]
        members = [m for s in simplices for m in s]
        mem, keep2 = _names(members, "simplices")
        sizes = ffi.new("size_t[]", [len(s) for s in simplices] or [0])
        out = ffi.new("scm_complex **")
        _call(lib.scm_complex_create_named, _def("scm_complex_def"), len(symbols), sym,
              len(simplices), sizes, mem, out)
        self._ptr = ffi.gc(out[0], lib.scm_complex_destroy)

    @classmethod
    def _borrow(cls, ptr: Any) -> "Complex":
        self = cls.__new__(cls)
        self._ptr = ffi.gc(lib.scm_complex_reference(ptr), lib.scm_complex_destroy)
        return self

    @property
    def symbols(self) -> Tuple[str, ...]:
        """Symbol names, in index order."""
        return _name_list(lib.scm_complex_symbol_count, lib.scm_complex_symbol_name, self._ptr)

    @property
    def simplices(self) -> Tuple[Tuple[str, ...], ...]:
        """Top-level simplices as tuples of symbol names."""
        names = self.symbols
        out = []
        for s in range(lib.scm_complex_simplex_count(self._ptr)):
            n = ffi.new("size_t *")
            syms = lib.scm_complex_simplex_symbols(self._ptr, s, n)
            out.append(tuple(names[syms[i]] for i in range(n[0])))
        return tuple(out)

    def symbol_index(self, name: str) -> int:
        """The index of a symbol."""
        out = ffi.new("size_t *")
        _call(lib.scm_complex_symbol_index, self._ptr, name.encode(), out)
        return out[0]

    def match(self, other: "Complex") -> Optional[Tuple[Dict[str, str], bool]]:
        """A map of this complex's symbols onto other's under which every
        simplex lies inside one of other's (by names when they fit, else by
        structure), and whether it is an isomorphism; None when there is
        none. Clips play on factors that match their tracks."""
        n = len(self.symbols)
        out, iso = ffi.new("size_t[]", n), ffi.new("int *")
        err = _err()
        status = lib.scm_complex_match(self._ptr, other._ptr, out, n, iso, err)
        if status == lib.SCM_ERR_MISMATCH:
            return None
        _check(status, err)
        theirs = other.symbols
        return {s: theirs[out[i]] for i, s in enumerate(self.symbols)}, bool(iso[0])

    def locate(self, weights: Numbers, tolerance: float = 1e-9) -> int:
        """The simplex holding a point of the standard embedding."""
        w, p = _in(weights, "weights")
        out = ffi.new("size_t *")
        _call(lib.scm_complex_locate, self._ptr, p, w.size, tolerance, out)
        return out[0]

    def layout(self) -> FloatArray:
        """Where a state-space diagram draws each symbol: (symbols, 2), in
        units of an edge, spread so that no two names' label boxes overlap
        (scm_complex_layout; the same on every machine)."""
        n = len(self.symbols)
        out, p = _out(None, (n, 2), "layout")
        _call(lib.scm_complex_layout, self._ptr, p, 2 * n)
        return out

    def simplices_containing(self, face: Sequence[str]) -> List[int]:
        """Indices of the top-level simplices that contain face (symbol names)."""
        symbols = self.symbols
        face = _sequence(face, "face")
        for s in face:
            if s not in symbols:
                raise UnknownName(f"face: no symbol named '{s}'", "SCM_ERR_UNKNOWN_NAME")
        index = [symbols.index(s) for s in face]
        f = ffi.new("size_t[]", index)
        count = ffi.new("size_t *")
        _call(lib.scm_complex_simplices_containing, self._ptr, f, len(index), ffi.NULL, 0, count)
        out = ffi.new("size_t[]", max(count[0], 1))
        _call(lib.scm_complex_simplices_containing, self._ptr, f, len(index), out, count[0],
              count)
        return [out[i] for i in range(count[0])]

    def __repr__(self) -> str:
        simplices = [list(s) for s in self.simplices]
        return f"Complex(symbols={list(self.symbols)}, simplices={simplices})"


class Space:
    """A state space: the cross product of complexes (its factors)."""

    def __init__(self, factors: Sequence[Complex], names: Optional[Sequence[str]] = None) -> None:
        self._factors = _sequence(factors, "factors")
        for i, f in enumerate(self._factors):
            if not isinstance(f, Complex):
                raise TypeError(f"factors[{i}]: expected an scm.Complex, got {type(f).__name__}")
        arr = ffi.new("scm_complex *[]", [f._ptr for f in self._factors])
        nm, keep = _names(names, "names") if names is not None else (ffi.NULL, None)
        out = ffi.new("scm_space **")
        _call(lib.scm_space_create, _def("scm_space_def"), len(self._factors), arr, nm, out)
        self._ptr = ffi.gc(out[0], lib.scm_space_destroy)

    @classmethod
    def _borrow(cls, ptr: Any) -> "Space":
        self = cls.__new__(cls)
        self._ptr = ffi.gc(lib.scm_space_reference(ptr), lib.scm_space_destroy)
        self._factors = [Complex._borrow(lib.scm_space_factor(ptr, i))
                         for i in range(lib.scm_space_factor_count(ptr))]
        return self

    @property
    def factors(self) -> Tuple[Complex, ...]:
        """The factors' complexes, in order."""
        return tuple(self._factors)

    @property
    def vertex_count(self) -> int:
        """Vertices of the space: the product of the factors' symbol counts."""
        return int(lib.scm_space_vertex_count(self._ptr))

    @property
    def zone_count(self) -> int:
        """Zones: one per choice of a top-level simplex in each factor."""
        return int(lib.scm_space_zone_count(self._ptr))

    @property
    def symbol_count(self) -> int:
        """Symbols of every factor: the length of a state's dense weights."""
        return int(lib.scm_space_symbol_count(self._ptr))

    @property
    def factor_names(self) -> Tuple[str, ...]:
        """The factors' names (S1, S2, ... when none were given)."""
        return _name_list(lib.scm_space_factor_count, lib.scm_space_factor_name, self._ptr)

    def factor_index(self, factor: Union[int, str]) -> int:
        """The index of a factor given by name or index."""
        if isinstance(factor, int):
            return factor
        out = ffi.new("size_t *")
        _call(lib.scm_space_factor_index, self._ptr, factor.encode(), out)
        return out[0]

    def vertex_index(self, symbols: Sequence[str]) -> int:
        """The vertex with one symbol per factor (factor 0 slowest)."""
        nm, keep = _names(symbols, "symbols")
        out = ffi.new("size_t *")
        _call(lib.scm_space_vertex_index_named, self._ptr, nm, len(symbols), out)
        return out[0]

    def vertex_symbols(self, vertex: int) -> Tuple[str, ...]:
        """The vertex's symbol in each factor."""
        n = len(self._factors)
        out = ffi.new("size_t[]", n)
        _call(lib.scm_space_vertex_symbols, self._ptr, vertex, out, n)
        return tuple(f.symbols[out[i]] for i, f in enumerate(self._factors))

    def zone_simplices(self, zone: int) -> List[int]:
        """The zone's simplex in each factor."""
        n = len(self._factors)
        out = ffi.new("size_t[]", n)
        _call(lib.scm_space_zone_simplices, self._ptr, zone, out, n)
        return [out[i] for i in range(n)]

    def zone_index(self, simplices: Sequence[int]) -> int:
        """The zone with these simplices, one a factor."""
        arr = ffi.new("size_t[]", _sequence(simplices, "simplices") or [0])
        out = ffi.new("size_t *")
        _call(lib.scm_space_zone_index, self._ptr, arr, len(simplices), out)
        return out[0]

    def symbol_offset(self, factor: Key) -> int:
        """Where the factor's symbols start in a state's dense weights."""
        f = self.factor_index(factor)
        if not 0 <= f < len(self._factors):
            raise IndexError(f"factor {f}: the space has {len(self._factors)} factors")
        return lib.scm_space_symbol_offset(self._ptr, f)

    def zone_corners(self, zone: int) -> List[int]:
        """The zone's corner vertices, in the order zone data uses."""
        n = lib.scm_space_zone_corner_count(self._ptr, zone)
        out = ffi.new("size_t[]", max(n, 1))
        _call(lib.scm_space_zone_corners, self._ptr, zone, out, n)
        return [out[i] for i in range(n)]

    def __repr__(self) -> str:
        return (f"Space({list(self.factor_names)}, {self.vertex_count} vertices, "
                f"{self.zone_count} zones)")


class State:
    """A point of a space: per factor an owning simplex and its weights."""

    def __init__(self, space: Space) -> None:
        self.space = space
        out = ffi.new("scm_state **")
        _call(lib.scm_state_create, _def("scm_state_def"), space._ptr, out)
        self._ptr = ffi.gc(out[0], lib.scm_state_destroy)

    @classmethod
    def _clone(cls, ptr: Any, space: "Space") -> "State":
        self = cls.__new__(cls)
        self.space = space
        out = ffi.new("scm_state **")
        _call(lib.scm_state_clone, ptr, out)
        self._ptr = ffi.gc(out[0], lib.scm_state_destroy)
        return self

    def assign(self, other: "State") -> None:
        """Makes this state equal to other (of the same space), in place."""
        _call(lib.scm_state_copy, self._ptr, other._ptr)

    def factor_weights(self, factor: Key) -> FloatArray:
        """Dense weights of one factor (one per symbol)."""
        f = self.space.factor_index(factor)
        if not 0 <= f < len(self.space.factors):
            raise IndexError(f"factor {f}: the space has {len(self.space.factors)} factors")
        out, p = _out(None, (len(self.space.factors[f].symbols),), "weights")
        _call(lib.scm_state_factor_weights, self._ptr, f, p, out.size)
        return out

    def set_factor_named(self, factor: str, weights: Dict[str, float]) -> None:
        """Sets a factor from {symbol: weight} (the symbols of one simplex)."""
        if not isinstance(weights, dict):
            raise TypeError(f"weights: expected {{symbol: weight}}, got {type(weights).__name__}")
        nm, keep = _names(list(weights), "weights")
        w, p = _in(list(weights.values()), "weights")
        _call(lib.scm_state_set_factor_named, self._ptr, factor.encode(), len(weights), nm, p)

    def copy(self) -> "State":
        """An independent copy of this state."""
        return State._clone(self._ptr, self.space)

    @property
    def weights(self) -> FloatArray:
        """Dense weights of all factors, one after another (a copy; see
        get_weights to fill an array of yours)."""
        return self.get_weights()

    @weights.setter
    def weights(self, values: Numbers) -> None:
        w, p = _in(values, "weights", self.space.symbol_count)
        _call(lib.scm_state_set_weights, self._ptr, p, w.size)

    def get_weights(self, out: Optional[FloatArray] = None) -> FloatArray:
        """Dense weights of all factors, written into out when given."""
        out, p = _out(out, (self.space.symbol_count,), "out")
        _call(lib.scm_state_get_weights, self._ptr, p, out.size)
        return out

    def set_factor(self, factor: Key, simplex: int, weights: Numbers) -> None:
        """Sets a factor to a simplex (by index) and its weights in simplex order."""
        w, p = _in(weights, "weights")
        _call(lib.scm_state_set_factor, self._ptr, self.space.factor_index(factor), simplex, p,
              w.size)

    def set_factor_weights(self, factor: Key, weights: Numbers) -> None:
        """Sets a factor from dense weights (one per symbol)."""
        w, p = _in(weights, "weights")
        _call(lib.scm_state_set_factor_weights, self._ptr, self.space.factor_index(factor), p,
              w.size)

    def set_vertex(self, symbols: Sequence[str]) -> None:
        """Moves to the vertex with these symbols (one per factor)."""
        _call(lib.scm_state_set_vertex_index, self._ptr, self.space.vertex_index(symbols))

    def factor_simplex(self, factor: Key) -> int:
        """The index of the simplex that owns the factor's weights."""
        return lib.scm_state_factor_simplex(self._ptr, self.space.factor_index(factor))

    @property
    def zone_weight_count(self) -> int:
        """Weights of the current zone: the columns of a Jacobian."""
        return lib.scm_state_zone_weight_count(self._ptr)

    @property
    def zone(self) -> int:
        """The index of the zone the state is in."""
        return lib.scm_state_zone(self._ptr)

    def check(self) -> None:
        """Raises if the state's invariants do not hold (they always should)."""
        _call(lib.scm_state_check, self._ptr)

    def __repr__(self) -> str:
        return f"State(zone={self.zone}, weights={self.weights.tolist()})"


_MODES = {"conservative": 0, "semi-conservative": 1, "non-conservative": 2}


class Model:
    """The re-parameterization map: one configuration per vertex of a space,
    multilinear in each zone (section 2.4), with hysteresis modes (A.2)."""

    def __init__(self, space: Space, params: Sequence[str], discrete: int = 0) -> None:
        self.space = space
        d = _def("scm_model_def")
        d.discrete_count = _whole(discrete, "discrete")
        nm, keep = _names(params, "params")
        out = ffi.new("scm_model **")
        _call(lib.scm_model_create, d, space._ptr, len(params), nm, out)
        self._ptr = ffi.gc(out[0], lib.scm_model_destroy)
        self._n_params = lib.scm_model_param_count(self._ptr)
        self._index_arrays: Dict[Optional[tuple], tuple] = {}

    @classmethod
    def _borrow(cls, ptr: Any) -> "Model":
        self = cls.__new__(cls)
        self._ptr = ffi.gc(lib.scm_model_reference(ptr), lib.scm_model_destroy)
        self.space = Space._borrow(lib.scm_model_space(ptr))
        self._n_params = lib.scm_model_param_count(ptr)
        self._index_arrays = {}
        return self

    # Fixed when the model is made: read once, not through C at every call.
    @property
    def param_count(self) -> int:
        """How many parameters a configuration has."""
        return self._n_params

    @property
    def param_names(self) -> Tuple[str, ...]:
        """Parameter names, in index order."""
        return _name_list(lib.scm_model_param_count, lib.scm_model_param_name, self._ptr)

    def param_index(self, param: Union[int, str]) -> int:
        """The index of a parameter given by name or index."""
        if isinstance(param, (int, np.integer)):
            return int(param)
        out = ffi.new("size_t *")
        _call(lib.scm_model_param_index, self._ptr, param.encode(), out)
        return out[0]

    def _params(self, params):
        """size_t[] of parameter indices (None: all), and their count; kept
        per tuple of indices, since a host tugs the same ones every frame."""
        if isinstance(params, (str, bytes)):  # tuple("xy") would be ("x", "y")
            _sequence(params, "params")
        try:
            key = None if params is None else tuple(params)
            hit = self._index_arrays.get(key)
        except TypeError:  # unhashable entries: looked up, not kept
            key = hit = None
        if hit is not None:
            return hit
        idx = [self.param_index(p) for p in (range(self.param_count) if params is None
                                             else params)]
        made = ffi.new("size_t[]", idx or [0]), len(idx)
        if len(self._index_arrays) < 64 and (key is not None or params is None):
            self._index_arrays[key] = made  # names and indices alike: both fixed
        return made

    @property
    def vertices(self) -> FloatArray:
        """(vertices, parameters) configurations (a copy)."""
        out, p = _out(None, (self.space.vertex_count, self.param_count), "vertices")
        _call(lib.scm_model_get_vertices, self._ptr, p, out.size)
        return out

    @vertices.setter
    def vertices(self, values: Numbers) -> None:
        v, p = _in(values, "vertices", self.space.vertex_count * self.param_count)
        _call(lib.scm_model_set_vertices, self._ptr, p, v.size)

    def set_vertex(self, symbols: Sequence[str], config: Numbers) -> None:
        """Sets the configuration of the vertex with these symbols."""
        nm, keep = _names(symbols, "symbols")
        c, p = _in(config, "config")
        _call(lib.scm_model_set_vertex_named, self._ptr, nm, len(symbols), p, c.size)

    def vertex(self, vertex: Union[int, Sequence[str]]) -> FloatArray:
        """The configuration at a vertex (index or one symbol a factor)."""
        v = vertex if isinstance(vertex, (int, np.integer)) else self.space.vertex_index(vertex)
        out, p = _out(None, (self.param_count,), "config")
        _call(lib.scm_model_get_vertex, self._ptr, v, p, out.size)
        return out

    def eval(self, state: State, out: Optional[FloatArray] = None) -> FloatArray:
        """The configuration at state (into out when given)."""
        out, p = _out_flat(out, self._n_params, "out")
        _call(lib.scm_model_eval, self._ptr, state._ptr, p, self._n_params)
        return out

    def plan_eval(self, state: State, out: Optional[FloatArray] = None) -> "EvalPlan":
        """eval(state, out=out) as a plan for a frame loop: plan() evaluates
        at the state's current point into plan.out (out, a float64
        C-contiguous array of param_count numbers, used in place; None: a
        new one). The checks and conversions are made here, once."""
        out, p = _bound(out, self._n_params, "out", True)
        return EvalPlan(lib.scm_model_eval, (self._ptr, state._ptr, p, self._n_params), out,
                        (self, state))

    def eval_subset(self, state: State, params: Params,
                    out: Optional[FloatArray] = None) -> FloatArray:
        """The configuration's params (names or indices) at state."""
        idx, n = self._params(params)
        out, p = _out(out, (n,), "out")
        _call(lib.scm_model_eval_subset, self._ptr, state._ptr, idx, n, p)
        return out

    def jacobian(self, state: State, params: Params = None,
                 out: Optional[FloatArray] = None) -> FloatArray:
        """(params, zone weights) Jacobian at state."""
        idx, n = self._params(params)
        cols = lib.scm_state_zone_weight_count(state._ptr)
        out, p = _out(out, (n, cols), "out")
        _call(lib.scm_model_jacobian, self._ptr, state._ptr, idx, n, p, out.size)
        return out

    def mode(self, param: Key) -> str:
        """The parameter's hysteresis mode: conservative, semi-conservative or non-conservative."""
        m = lib.scm_model_param_mode(self._ptr, self.param_index(param))
        return {v: k for k, v in _MODES.items()}[m]

    def set_mode(self, param: Key, mode: str) -> None:
        """Sets the parameter's hysteresis mode (appendix A.2)."""
        if mode not in _MODES:
            raise ValueError(f"mode: expected one of {list(_MODES)}, got {mode!r}")
        _call(lib.scm_model_set_param_mode, self._ptr, self.param_index(param), _MODES[mode])

    def set_zone_relative(self, param: Key, zone: int, values: Numbers) -> None:
        """Semi-conservative: the zone's relative values at its corners."""
        v, p = _in(values, "values")
        _call(lib.scm_model_set_zone_relative, self._ptr, self.param_index(param), zone, p, v.size)

    def set_zone_differences(self, param: Key, zone: int, dx: Numbers) -> None:
        """Non-conservative: the zone's corner-to-corner differences
        (corners x corners, row-major)."""
        v, p = _in(dx, "dx")
        _call(lib.scm_model_set_zone_differences, self._ptr, self.param_index(param), zone, p,
              v.size)

    def _corners(self, zone):
        return lib.scm_space_zone_corner_count(self.space._ptr, zone)

    def zone_relative(self, param: Key, zone: int) -> Tuple[FloatArray, bool]:
        """Semi-conservative data of a zone: (values at its corners, whether
        the zone has its own data rather than the vertex fallback)."""
        own = ffi.new("int *")
        out, p = _out(None, (self._corners(zone),), "values")
        _call(lib.scm_model_get_zone_relative, self._ptr, self.param_index(param), zone, p,
              out.size, own)
        return out, bool(own[0])

    def zone_differences(self, param: Key, zone: int) -> Tuple[FloatArray, bool]:
        """Non-conservative data of a zone: ((corners, corners) differences,
        whether the zone has its own data)."""
        n = self._corners(zone)
        own = ffi.new("int *")
        out, p = _out(None, (n, n), "dx")
        _call(lib.scm_model_get_zone_differences, self._ptr, self.param_index(param), zone, p,
              out.size, own)
        return out, bool(own[0])

    def clear_zone_data(self, param: Key, zone: int) -> None:
        """Makes the zone fall back on the vertex configurations again."""
        _call(lib.scm_model_clear_zone_data, self._ptr, self.param_index(param), zone)

    def data_zones(self, param: Key) -> List[int]:
        """The zones with their own hysteresis data for param."""
        count = ffi.new("size_t *")
        i = self.param_index(param)
        _call(lib.scm_model_data_zones, self._ptr, i, ffi.NULL, 0, count)
        out = ffi.new("size_t[]", max(count[0], 1))
        _call(lib.scm_model_data_zones, self._ptr, i, out, count[0], count)
        return [out[k] for k in range(count[0])]

    def zone_discrete(self, zone: int) -> List[int]:
        """The zone's discrete value: its own or the default."""
        n = self.discrete_count
        arr = ffi.new("int32_t[]", max(n, 1))
        _call(lib.scm_model_zone_discrete, self._ptr, zone, arr, n)
        return [arr[i] for i in range(n)]

    def clear_zone_discrete(self, zone: int) -> None:
        """Makes the zone's discrete value fall back on the default."""
        _call(lib.scm_model_clear_zone_discrete, self._ptr, zone)

    @property
    def discrete_count(self) -> int:
        """Integers per zone of the discrete value (a draw order, say)."""
        return lib.scm_model_discrete_count(self._ptr)

    def set_zone_discrete(self, zone: Optional[int], values: Sequence[int]) -> None:
        """The zone's discrete value (zone None: the default)."""
        values = _sequence(values, "values")
        arr = ffi.new("int32_t[]", values or [0])
        if zone is None:
            _call(lib.scm_model_set_discrete_default, self._ptr, arr, len(values))
        else:
            _call(lib.scm_model_set_zone_discrete, self._ptr, zone, arr, len(values))

    def discrete(self, state: State) -> List[int]:
        """The discrete value of the state's zone."""
        n = self.discrete_count
        arr = ffi.new("int32_t[]", max(n, 1))
        _call(lib.scm_model_discrete, self._ptr, state._ptr, arr, n)
        return [arr[i] for i in range(n)]

    def __repr__(self) -> str:
        return f"Model({list(self.param_names)} over {self.space!r})"


_STOPS = ("converged", "stalled", "iteration_limit")  # scm_tug_stop's values, in order
_SVD = {"auto": 0, "lapacke": 1, "internal": 2}
_REPORT_INIT = lib.scm_tug_report_init()


class Report:
    """What a tug did: the C scm_tug_report, field for field, read when a
    field is read. stop is "converged", "stalled" (a local optimum) or
    "iteration_limit"; face_moves counts the steps that ended on a face,
    the zone changes and the hold hops (what max_face_moves caps);
    stationarity is the steepest first-order descent left at a stop short
    of the goal (a cosine); restarts counts the solves begun again from
    other points of the space after a first stop short of the goal (at
    most max_restarts).

    A tug returns a new Report, or fills the one passed as report= (the
    per-frame path: nothing allocated); copy() keeps one. Reports compare
    equal when every field does."""

    __slots__ = ("_c",)
    FIELDS = ("residual_before", "residual_after", "steps", "zones_entered", "on_boundary",
              "stop", "face_moves", "stationarity", "restarts")

    def __init__(self, *values: Any, **fields: Any) -> None:
        """Report() is the library's initial report (what a tug then fills);
        Report(residual_before, ..., restarts), by position or name, one
        with those fields."""
        self._c = ffi.new("scm_tug_report *", _REPORT_INIT)
        if values or fields:
            self._set(values, fields)

    def _set(self, values, fields):
        if len(values) > len(self.FIELDS):
            raise TypeError(f"Report: expected at most {len(self.FIELDS)} fields, "
                            f"got {len(values)}")
        for name, value in [*zip(self.FIELDS, values), *fields.items()]:
            if name not in self.FIELDS:
                raise TypeError(f"scm.Report() has no keyword argument {name!r}; its keywords "
                                f"are {', '.join(self.FIELDS)}")
            if name == "stop":
                if value not in _STOPS:
                    raise ValueError(f"stop: expected one of {list(_STOPS)}, got {value!r}")
                value = _STOPS.index(value)
            try:
                setattr(self._c, name, value)
            except (TypeError, OverflowError) as e:  # cffi's words do not name the field
                raise type(e)(f"Report: {name} = {value!r}: {e}") from None

    @property
    def residual_before(self) -> float:
        return self._c.residual_before

    @property
    def residual_after(self) -> float:
        return self._c.residual_after

    @property
    def steps(self) -> int:
        return self._c.steps

    @property
    def zones_entered(self) -> int:
        return self._c.zones_entered

    @property
    def on_boundary(self) -> bool:
        return bool(self._c.on_boundary)

    @property
    def stop(self) -> str:
        stop = self._c.stop
        return _STOPS[stop] if 0 <= stop < len(_STOPS) else str(stop)

    @property
    def face_moves(self) -> int:
        return self._c.face_moves

    @property
    def stationarity(self) -> float:
        return self._c.stationarity

    @property
    def restarts(self) -> int:
        return self._c.restarts

    def as_dict(self) -> Dict[str, Any]:
        return {name: getattr(self, name) for name in self.FIELDS}

    def copy(self) -> "Report":
        return Report(**self.as_dict())

    def __reduce__(self):  # pickle and the copy module: the fields, not the C struct
        return Report, tuple(getattr(self, name) for name in self.FIELDS)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Report):
            return NotImplemented
        return self.as_dict() == other.as_dict()

    __hash__ = None  # type: ignore[assignment]  # filled in place: not hashable

    def __repr__(self) -> str:
        return "Report(" + ", ".join(f"{k}={v!r}" for k, v in self.as_dict().items()) + ")"


def _report_out(report: Optional[Report]) -> Report:
    """The Report a tug fills: report if given (checked), else a new one."""
    if report is None:
        return Report()
    if type(report) is not Report:
        raise TypeError(f"report: expected a scm.Report, got {type(report).__name__}")
    return report


# The tugs' keyword options: scm_tug_options's fields of the same names
# (scm_tug.h says what each does), and how each is checked.
_TUG_OPTIONS = (("max_iterations", _whole), ("tolerance", _real), ("svd_rtol", _real),
                ("damping", _real), ("max_face_moves", _whole), ("stationarity_tol", _real),
                ("max_restarts", _whole))


def _options(space: Optional["Space"], max_iterations: Optional[int], tolerance: Optional[float],
             svd_rtol: Optional[float], damping: Optional[float], svd: Optional[str],
             locked: Sequence[Key], max_face_moves: Optional[int],
             stationarity_tol: Optional[float], max_restarts: Optional[int]):
    """The scm_tug_options a tug's keyword options make, and what must
    outlive the call; (NULL, None) when every option is left at its default
    (the library's own defaults: no struct to fill, the per-frame path)."""
    if (max_iterations is None and tolerance is None and svd_rtol is None and damping is None
            and svd is None and max_face_moves is None and stationarity_tol is None
            and max_restarts is None and isinstance(locked, (tuple, list)) and not locked):
        return ffi.NULL, None
    o = ffi.new("scm_tug_options *", lib.scm_tug_options_init())
    values = (max_iterations, tolerance, svd_rtol, damping, max_face_moves, stationarity_tol,
              max_restarts)
    for (field, check), value in zip(_TUG_OPTIONS, values):
        if value is not None:
            setattr(o, field, check(value, field))
    if svd is not None:
        if svd not in _SVD:
            raise ValueError(f"svd: expected one of {list(_SVD)}, got {svd!r}")
        o.svd = _SVD[svd]
    keep = None
    factors = _sequence(locked, "locked")
    if factors:
        if space is None:
            raise ValueError("locked: this tug takes no locked factors")
        keep = ffi.new("size_t[]", [space.factor_index(f) for f in factors])
        o.locked_factors = keep
        o.n_locked_factors = len(factors)
    return o, keep


def _bound(array, n: int, name: str, writable: bool):
    """array as a plan binds it: used in place, so it must be a float64
    C-contiguous numpy array of n numbers (writeable when C writes it);
    None: a new array of zeros."""
    if array is not None and (type(array) is not np.ndarray or array.dtype != np.float64):
        raise TypeError(f"{name}: a plan reads it in place at every call: expected a float64 "
                        f"numpy array, got {type(array).__name__}"
                        f"{' of ' + str(array.dtype) if isinstance(array, np.ndarray) else ''}")
    return _out(np.zeros(n) if array is None else array, (n,), name, writable)


class _Plan:
    """One call with its arguments checked and converted once; calling the
    plan makes the call again, with the same arrays in place (the library
    still checks their contents at every call)."""

    __slots__ = ("_fn", "_args", "_result", "_keep")

    def __init__(self, fn: Any, args: Tuple[Any, ...], result: Any, keep: Any) -> None:
        self._fn, self._args, self._result, self._keep = fn, args, result, keep

    def __call__(self) -> Any:
        _call(self._fn, *self._args)
        return self._result


class EvalPlan(_Plan):
    """Model.plan_eval's and Instance.plan_eval's plan: plan() writes the
    configuration at the state's (or instance's) current point into
    plan.out and returns it."""

    __slots__ = ()

    if TYPE_CHECKING:  # what plan() returns, for a type checker (the call is _Plan's)
        def __call__(self) -> FloatArray: ...

    @property
    def out(self) -> FloatArray:
        """The array plan() writes the configuration into."""
        return self._result  # type: ignore[no-any-return]


class TugPlan(_Plan):
    """Tugger.plan_tug's and Instance.plan_tug's plan: plan() tugs the
    state (or instance) toward what plan.goal holds now (write it in
    place: plan.goal[:] = mouse) and returns plan.report, filled in place."""

    __slots__ = ()

    if TYPE_CHECKING:
        def __call__(self) -> Report: ...

    @property
    def goal(self) -> FloatArray:
        """The goal plan() tugs toward: write it in place."""
        return self._keep[0]  # type: ignore[no-any-return]

    @property
    def report(self) -> Report:
        """The report plan() fills in place."""
        return self._result  # type: ignore[no-any-return]


def _tug(fn: Any, head: Tuple[Any, ...], goal: Numbers, weights: Optional[Numbers], n: int,
         options: Tuple[Any, Any], report: Optional[Report]) -> Report:
    """fn(*head, goal, row weights, options, report): the tugging calls
    (options: what _options made; NULL for the library's defaults)."""
    g, gp = _in(goal, "goal", n)
    wp = ffi.NULL
    if weights is not None:
        w, wp = _in(weights, "weights", n)
    rep = _report_out(report)
    _call(fn, *head, gp, wp, options[0], rep._c)
    return rep


class _Target:
    """A Python target of Tugger.tug_target, and the first exception its
    callbacks raised (C cannot carry it)."""

    def __init__(self, fn, moved, space):
        self.fn, self.moved, self.space = fn, moved, space
        self.error: Optional[BaseException] = None


def _c_array(pointer, shape):
    """A numpy view of C doubles (valid while C holds them)."""
    size = 8 * int(np.prod(shape))
    return np.frombuffer(ffi.buffer(pointer, size), dtype=np.float64).reshape(shape)


@ffi.def_extern(error=lib.SCM_ERR_INVALID_ARGUMENT)
def scm_py_tug_eval(user, state, values, jacobian, rows, cols, err):
    target = ffi.from_handle(user)
    try:
        vals, jac = target.fn(State._clone(state, target.space))
        vals = np.asarray(vals, dtype=np.float64)
        if vals.shape != (rows,):
            raise ValueError(f"returned {vals.size} values, expected {rows}")
        _c_array(values, (rows,))[:] = vals
        if jacobian != ffi.NULL:
            jac = np.asarray(jac, dtype=np.float64)
            if jac.shape != (rows, cols):
                raise ValueError(f"returned a Jacobian of shape {jac.shape}, "
                                 f"expected {(rows, cols)}")
            _c_array(jacobian, (rows, cols))[:] = jac
        return lib.SCM_OK
    except BaseException as e:  # noqa: B902 - handed back to Python after the C call
        target.error = target.error or e
        message = f"target: {type(e).__name__}: {e}".encode("utf-8")[:len(err.message) - 1]
        ffi.memmove(err.message, message + b"\0", len(message) + 1)
        err.status = lib.SCM_ERR_INVALID_ARGUMENT
        return lib.SCM_ERR_INVALID_ARGUMENT


@ffi.def_extern()
def scm_py_tug_moved(user, before, after, crossed):
    target = ffi.from_handle(user)
    if target.moved is None or target.error is not None:
        return
    try:
        target.moved(State._clone(before, target.space), State._clone(after, target.space),
                     bool(crossed))
    except BaseException as e:  # noqa: B902
        target.error = e


class Tugger:
    """Scratch for tugging states of a space (appendix A.1)."""

    def __init__(self, space: Space, max_rows: int = 4) -> None:
        self.space = space
        out = ffi.new("scm_tugger **")
        _call(lib.scm_tugger_create, _def("scm_tugger_def"), space._ptr, max_rows, out)
        self._ptr = ffi.gc(out[0], lib.scm_tugger_destroy)

    def __repr__(self) -> str:
        return f"Tugger({self.space!r})"

    @_refusing_others
    def tug_target(self, state: State, fn: Callable[[State], Tuple[Any, Any]], goal: Numbers,
                   weights: Optional[Numbers] = None,
                   moved: Optional[Callable[[State, State, bool], None]] = None,
                   report: Optional[Report] = None, *, max_iterations: Optional[int] = None,
            tolerance: Optional[float] = None, svd_rtol: Optional[float] = None,
            damping: Optional[float] = None, svd: Optional[str] = None,
            locked: Sequence[Key] = (), max_face_moves: Optional[int] = None,
            stationarity_tol: Optional[float] = None, max_restarts: Optional[int] = None,
            **refused: "Unpack[NoOtherKeywords]") -> Report:
        """Tugs any quantities: fn(state) returns (values, jacobian), the
        len(goal) values at state and their Jacobian with respect to the
        state's zone weights ((rows, state.zone_weight_count), columns as
        Model.jacobian lays them out). moved(before, after, crossed), if
        given, is told of every move the tug commits. An exception in fn
        ends the call, leaves the state as it was and is raised; one in
        moved is raised when the call returns (the state has moved).
        Options as Tugger.tug."""
        if refused:  # a keyword it does not take: say which it does
            _refuse(Tugger.tug_target, refused)
        g, gp = _in(goal, "goal")
        target = _Target(fn, moved, self.space)
        handle = ffi.new_handle(target)
        t = ffi.new("scm_tug_target *", lib.scm_tug_target_init())
        t.rows, t.goal, t.eval, t.user_data = g.size, gp, lib.scm_py_tug_eval, handle
        t.moved = lib.scm_py_tug_moved
        if weights is not None:
            w, wp = _in(weights, "weights", g.size)
            t.row_weights = wp
        o, keep = _options(self.space, max_iterations, tolerance, svd_rtol, damping, svd, locked,
                           max_face_moves, stationarity_tol, max_restarts)
        rep = _report_out(report)
        try:
            _call(lib.scm_tugger_tug, self._ptr, state._ptr, t, o, rep._c)
        except Error as e:
            if target.error is not None:
                raise target.error from e
            raise
        if target.error is not None:
            raise target.error
        return rep

    @_refusing_others
    def tug(self, state: State, model: Model, params: Params, goal: Numbers,
            weights: Optional[Numbers] = None, report: Optional[Report] = None,
            *, max_iterations: Optional[int] = None,
            tolerance: Optional[float] = None, svd_rtol: Optional[float] = None,
            damping: Optional[float] = None, svd: Optional[str] = None,
            locked: Sequence[Key] = (), max_face_moves: Optional[int] = None,
            stationarity_tol: Optional[float] = None, max_restarts: Optional[int] = None,
            **refused: "Unpack[NoOtherKeywords]") -> Report:
        """Moves state so that the model's params (names or indices; None:
        all) approach goal (report: a Report to fill instead of a new one).

        Options, keywords only (None: the library's default, scm_tug.h):
        max_iterations, tolerance, svd_rtol, damping, svd ("auto",
        "lapacke" or "internal"), locked (factors of the space that must
        not move, names or indices), max_face_moves, stationarity_tol,
        max_restarts. Instance's and Scene's tugs take the same."""
        if refused:  # a keyword it does not take: say which it does
            _refuse(Tugger.tug, refused)
        idx, n = model._params(params)
        options = _options(self.space, max_iterations, tolerance, svd_rtol, damping, svd,
                           locked, max_face_moves, stationarity_tol, max_restarts)
        return _tug(lib.scm_tugger_tug_params, (self._ptr, state._ptr, model._ptr, idx, n),
                    goal, weights, n, options, report)

    @_refusing_others
    def plan_tug(self, state: State, model: Model, params: Params,
                 goal: Optional[FloatArray] = None,
                 weights: Optional[Numbers] = None, report: Optional[Report] = None,
                 *, max_iterations: Optional[int] = None,
            tolerance: Optional[float] = None, svd_rtol: Optional[float] = None,
            damping: Optional[float] = None, svd: Optional[str] = None,
            locked: Sequence[Key] = (), max_face_moves: Optional[int] = None,
            stationarity_tol: Optional[float] = None, max_restarts: Optional[int] = None,
            **refused: "Unpack[NoOtherKeywords]") -> "TugPlan":
        """tug(state, model, params, goal, ...) as a plan for a frame loop:
        plan() tugs toward what plan.goal holds at that moment and returns
        plan.report, filled in place. goal (a float64 C-contiguous array of
        len(params) numbers) is read in place at every call; None: a new
        array of zeros. Parameters, weights and options (as tug's) are read
        here, once; the library checks the goal's numbers at every call."""
        if refused:  # a keyword it does not take: say which it does
            _refuse(Tugger.plan_tug, refused)
        idx, n = model._params(params)
        options = _options(self.space, max_iterations, tolerance, svd_rtol, damping, svd,
                           locked, max_face_moves, stationarity_tol, max_restarts)
        return _plan_tug(lib.scm_tugger_tug_params, (self._ptr, state._ptr, model._ptr, idx, n),
                         goal, weights, n, options, report, (idx, self, state, model))


def _plan_tug(fn: Any, head: Tuple[Any, ...], goal: Optional[FloatArray],
              weights: Optional[Numbers], n: int, options: Tuple[Any, Any],
              report: Optional[Report], keep: Tuple[Any, ...]) -> "TugPlan":
    """A plan of fn(*head, goal, row weights, options, report), the way
    _tug calls it, holding what the call's pointers point into (keep)."""
    g, gp = _bound(goal, n, "goal", False)
    w, wp = (None, ffi.NULL) if weights is None else _in(weights, "weights", n)
    rep = _report_out(report)
    return TugPlan(fn, (*head, gp, wp, options[0], rep._c), rep, (g, w, options) + keep)


class Instance:
    """A model's state and the actual values of its hysteretic parameters."""

    def __init__(self, model: Model, state: Optional[State] = None) -> None:
        """Starts at `state` (default: the first vertex), its actual values
        the map's values there."""
        self.model = model
        out = ffi.new("scm_instance **")
        d = _def("scm_instance_def")
        if state is not None:
            d.state = state._ptr
        _call(lib.scm_instance_create, d, model._ptr, out)
        self._ptr = ffi.gc(out[0], lib.scm_instance_destroy)

    def __repr__(self) -> str:
        return f"Instance(zone={lib.scm_state_zone(lib.scm_instance_state(self._ptr))}, " \
               f"config={self.eval().tolist()})"

    @property
    def state(self) -> State:
        """A copy of the instance's state."""
        return State._clone(lib.scm_instance_state(self._ptr), self.model.space)

    def move(self, state: State) -> None:
        """Moves to state, accumulating hysteretic parameters along the way."""
        _call(lib.scm_instance_move, self._ptr, state._ptr)

    def eval(self, out: Optional[FloatArray] = None) -> FloatArray:
        """The configuration with the actual values of hysteretic parameters."""
        n = self.model._n_params
        out, p = _out_flat(out, n, "out")
        _call(lib.scm_instance_eval, self._ptr, p, n)
        return out

    def plan_eval(self, out: Optional[FloatArray] = None) -> "EvalPlan":
        """eval(out=out) as a plan for a frame loop, as Model.plan_eval:
        plan() writes the configuration the instance is at then into
        plan.out (out: float64, C-contiguous, used in place; None: new)."""
        n = self.model._n_params
        out, p = _bound(out, n, "out", True)
        return EvalPlan(lib.scm_instance_eval, (self._ptr, p, n), out, (self,))

    @_refusing_others
    def plan_tug(self, tugger: Tugger, params: Params,
                 goal: Optional[FloatArray] = None,
                 weights: Optional[Numbers] = None, report: Optional[Report] = None,
                 *, max_iterations: Optional[int] = None,
            tolerance: Optional[float] = None, svd_rtol: Optional[float] = None,
            damping: Optional[float] = None, svd: Optional[str] = None,
            locked: Sequence[Key] = (), max_face_moves: Optional[int] = None,
            stationarity_tol: Optional[float] = None, max_restarts: Optional[int] = None,
            **refused: "Unpack[NoOtherKeywords]") -> "TugPlan":
        """tug(tugger, params, goal, ...) as a plan, as Tugger.plan_tug:
        plan() tugs toward what plan.goal holds at that moment, accumulating
        hysteretic values, and returns plan.report, filled in place."""
        if refused:  # a keyword it does not take: say which it does
            _refuse(Instance.plan_tug, refused)
        idx, n = self.model._params(params)
        options = _options(self.model.space, max_iterations, tolerance, svd_rtol, damping, svd,
                           locked, max_face_moves, stationarity_tol, max_restarts)
        return _plan_tug(lib.scm_instance_tug, (self._ptr, tugger._ptr, idx, n), goal, weights,
                         n, options, report,
                         (idx, self, tugger))

    def actual(self, param: Key) -> float:
        """The accumulated actual value of a parameter."""
        v = ffi.new("double *")
        _call(lib.scm_instance_get_actual, self._ptr, self.model.param_index(param), v)
        return float(v[0])

    def set_actual(self, param: Key, value: float) -> None:
        """Sets the actual value of a hysteretic parameter."""
        _call(lib.scm_instance_set_actual, self._ptr, self.model.param_index(param), value)

    def reset_actual(self) -> None:
        """Resets every actual value to the map's relative value."""
        _call(lib.scm_instance_reset_actual, self._ptr)

    def jacobian(self, params: Params = None,
                 out: Optional[FloatArray] = None) -> FloatArray:
        """The Jacobian of params (actual values) with respect to the zone's weights."""
        idx, n = self.model._params(params)
        cols = lib.scm_state_zone_weight_count(lib.scm_instance_state(self._ptr))
        out, p = _out(out, (n, cols), "out")
        _call(lib.scm_instance_jacobian, self._ptr, idx, n, p, out.size)
        return out

    @_refusing_others
    def tug(self, tugger: Tugger, params: Params, goal: Numbers,
            weights: Optional[Numbers] = None, report: Optional[Report] = None,
            *, max_iterations: Optional[int] = None,
            tolerance: Optional[float] = None, svd_rtol: Optional[float] = None,
            damping: Optional[float] = None, svd: Optional[str] = None,
            locked: Sequence[Key] = (), max_face_moves: Optional[int] = None,
            stationarity_tol: Optional[float] = None, max_restarts: Optional[int] = None,
            **refused: "Unpack[NoOtherKeywords]") -> Report:
        """Tugs params toward goal, accumulating hysteretic values as it
        moves (options as Tugger.tug)."""
        if refused:  # a keyword it does not take: say which it does
            _refuse(Instance.tug, refused)
        idx, n = self.model._params(params)
        options = _options(self.model.space, max_iterations, tolerance, svd_rtol, damping, svd,
                           locked, max_face_moves, stationarity_tol, max_restarts)
        return _tug(lib.scm_instance_tug, (self._ptr, tugger._ptr, idx, n), goal, weights, n,
                    options, report)

    if TYPE_CHECKING:  # the graphic layer's calls: _graphic defines them on this class
        def tug_points(self, tugger: Tugger, graphic: "Graphic", points: Sequence[Key],
                       goals: Numbers, weights: Optional[Numbers] = None,
                       report: Optional[Report] = None, *, max_iterations: Optional[int] = None,
                       tolerance: Optional[float] = None, svd_rtol: Optional[float] = None,
                       damping: Optional[float] = None, svd: Optional[str] = None,
                       locked: Sequence[Key] = (), max_face_moves: Optional[int] = None,
                       stationarity_tol: Optional[float] = None,
                       max_restarts: Optional[int] = None,
                       **refused: "Unpack[NoOtherKeywords]") -> Report: ...

        def render(self, graphic: "Graphic") -> "DisplayList": ...
