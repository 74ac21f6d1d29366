"""Scenes (shared factors, tug points, time), clips, behaviours and scene
files. Objects borrowed from a scene or file keep it alive."""
import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from ._base import (FloatArray, Key, NoOtherKeywords, Numbers, UnknownName, Unsupported, _call,
                    _def, _in, _name_list, _names, _out, _refuse, _refusing_others, _sequence,
                    _string, ffi, lib, Unpack)
from ._core import Complex, Model, Report, State, _options, _report_out
from ._graphic import DisplayList, Graphic, HAS_CAIRO, NO_INDEX

__all__ = ["Scene", "Clip", "File", "HAS_JSON"]

HAS_JSON = bool(lib.SCM_HAS_JSON)


def _index(index_fn, ptr, key):
    """key itself if an index, else the index of the name."""
    if isinstance(key, (int, np.integer)):
        return int(key)
    out = ffi.new("size_t *")
    _call(index_fn, ptr, key.encode(), out)
    return out[0]


class Clip:
    """Keyed factor states over time: a track per factor (section 2.6)."""

    def __init__(self) -> None:
        out = ffi.new("scm_clip **")
        _call(lib.scm_clip_create, lib.scm_py_allocator(), out)
        self._ptr = ffi.gc(out[0], lib.scm_clip_destroy)
        self._owner = None

    @classmethod
    def _borrow(cls, ptr: Any, owner: Any) -> "Clip":
        self = cls.__new__(cls)
        self._ptr, self._owner = ptr, owner
        return self

    def add_track(self, name: str, complex: Complex) -> int:
        """Adds a track (its name distinct) over a complex; returns its index."""
        out = ffi.new("size_t *")
        _call(lib.scm_clip_add_track, self._ptr, name.encode(), complex._ptr, out)
        return out[0]

    @property
    def tracks(self) -> Tuple[str, ...]:
        """Track names, in index order."""
        return _name_list(lib.scm_clip_track_count, lib.scm_clip_track_name, self._ptr)

    def track_complex(self, track: int) -> Complex:
        """The complex a track's keys live on."""
        if not 0 <= track < lib.scm_clip_track_count(self._ptr):
            raise IndexError(f"track {track}: the clip has {len(self.tracks)} tracks")
        return Complex._borrow(lib.scm_clip_track_complex(self._ptr, track))

    def _track(self, track: Key) -> int:
        if not isinstance(track, str):
            return int(track)
        if track not in self.tracks:
            raise UnknownName(f"track: the clip has no track named '{track}'",
                              "SCM_ERR_UNKNOWN_NAME")
        return self.tracks.index(track)

    def add_key(self, track: Key, time: float, simplex: int, weights: Numbers) -> None:
        """A key after the track's last: the owning simplex and its weights."""
        w, p = _in(weights, "weights")
        _call(lib.scm_clip_add_key, self._ptr, self._track(track), time, simplex, p, w.size)

    def key_count(self, track: Key) -> int:
        """How many keys a track has."""
        return lib.scm_clip_key_count(self._ptr, self._track(track))

    def _symbols(self, track):
        return lib.scm_complex_symbol_count(lib.scm_clip_track_complex(self._ptr, track))

    def key(self, track: Key, key: int) -> Tuple[float, int, FloatArray]:
        """(time, simplex, dense weights) of a key."""
        track = self._track(track)
        if not 0 <= track < lib.scm_clip_track_count(self._ptr):
            raise IndexError(f"track {track}: the clip has {len(self.tracks)} tracks")
        t, s = ffi.new("double *"), ffi.new("size_t *")
        w, p = _out(None, (self._symbols(track),), "weights")
        _call(lib.scm_clip_get_key, self._ptr, track, key, t, s, p, w.size)
        return t[0], s[0], w

    def sample(self, track: Key, t: float) -> Tuple[int, FloatArray]:
        """(simplex, dense weights) of the track at time t."""
        track = self._track(track)
        if not 0 <= track < lib.scm_clip_track_count(self._ptr):
            raise IndexError(f"track {track}: the clip has {len(self.tracks)} tracks")
        s = ffi.new("size_t *")
        w, p = _out(None, (self._symbols(track),), "weights")
        _call(lib.scm_clip_sample, self._ptr, track, t, s, p, w.size)
        return s[0], w

    @property
    def duration(self) -> float:
        """The time of the last key over all tracks (0 for an empty clip)."""
        return lib.scm_clip_duration(self._ptr)

    def __repr__(self) -> str:
        return f"Clip(tracks={list(self.tracks)}, duration={self.duration})"


class Scene:
    """Named factors shared by model instances, tug points on their
    pictures, clips and behaviours, advanced by step(dt) (sections 2.5-2.6)."""

    def __init__(self) -> None:
        out = ffi.new("scm_scene **")
        _call(lib.scm_scene_create, _def("scm_scene_def"), out)
        self._ptr = ffi.gc(out[0], lib.scm_scene_destroy)
        self._owner = None

    @classmethod
    def _borrow(cls, ptr: Any, owner: Any) -> "Scene":
        self = cls.__new__(cls)
        self._ptr, self._owner = ptr, owner
        return self

    def clone(self, share_scratch: bool = False) -> "Scene":
        """A new scene sharing this one's complexes, models and graphics (only
        read, never copied) with a copy of everything that moves: factor
        states, hysteretic values, placements, attachments, draw orders, tug
        points, clip players and behaviours in mid-motion, the time (not a
        recording in progress). Independent from then on: a crowd is one
        loaded file's scene cloned per character, a few kilobytes each.
        share_scratch puts the clone in this scene's family (or begins one):
        the family's scenes share their tugging scratch, so each costs only
        its state, and must be used from one thread at a time."""
        d = _def("scm_scene_def")
        d.share_scratch = int(share_scratch)
        out = ffi.new("scm_scene **")
        _call(lib.scm_scene_clone, self._ptr, d, out)
        copy = Scene.__new__(Scene)
        copy._ptr = ffi.gc(out[0], lib.scm_scene_destroy)
        copy._owner = None
        return copy

    # ---- factors
    def add_factor(self, name: str, complex: Complex) -> int:
        """Adds a named factor over a complex; returns its index."""
        out = ffi.new("size_t *")
        _call(lib.scm_scene_add_factor, self._ptr, name.encode(), complex._ptr, out)
        return out[0]

    @property
    def factors(self) -> Tuple[str, ...]:
        """Factor names, in index order."""
        return _name_list(lib.scm_scene_factor_count, lib.scm_scene_factor_name, self._ptr)

    def factor_index(self, factor: Union[int, str]) -> int:
        """The index of a factor given by name or index."""
        return _index(lib.scm_scene_factor_index, self._ptr, factor)

    def factor_complex(self, factor: Key) -> Complex:
        """The factor's complex."""
        f = self.factor_index(factor)
        if not 0 <= f < lib.scm_scene_factor_count(self._ptr):
            raise IndexError(f"factor {f}: the scene has {len(self.factors)} factors")
        return Complex._borrow(lib.scm_scene_factor_complex(self._ptr, f))

    def set_factor(self, factor: Key, simplex: int, weights: Numbers) -> None:
        """Sets a factor to a simplex and its weights; every model using it follows."""
        w, p = _in(weights, "weights")
        _call(lib.scm_scene_set_factor, self._ptr, self.factor_index(factor), simplex, p, w.size)

    def set_factor_weights(self, factor: Key, weights: Numbers) -> None:
        """Sets a factor from dense weights; every model using it follows."""
        w, p = _in(weights, "weights")
        _call(lib.scm_scene_set_factor_weights, self._ptr, self.factor_index(factor), p, w.size)

    def factor(self, factor: Key) -> Tuple[int, FloatArray]:
        """(owning simplex, dense weights) of a factor."""
        f = self.factor_index(factor)
        n = len(self.factor_complex(f).symbols)
        s = ffi.new("size_t *")
        w, p = _out(None, (n,), "weights")
        _call(lib.scm_scene_get_factor, self._ptr, f, s, p, n)
        return s[0], w

    @property
    def spec(self) -> str:
        """Every factor's state as text, "factor:symbol=weight,...;factor2:...",
        e.g. "S1:o=0.25,p=0.5,q=0.25;S2:v=1" (zero weights left out; the
        numbers read back exactly, with '.' whatever the locale). Setting it
        sets the named factors (symbols not named get 0)."""
        n = ffi.new("size_t *")
        _call(lib.scm_scene_get_spec, self._ptr, ffi.NULL, 0, n)
        buf = ffi.new("char[]", n[0] + 1)
        _call(lib.scm_scene_get_spec, self._ptr, buf, n[0] + 1, n)
        return ffi.string(buf).decode("utf-8")

    @spec.setter
    def spec(self, text: str) -> None:
        _call(lib.scm_scene_set_spec, self._ptr, text.encode("utf-8"))

    # ---- models
    def add_model(self, name: str, model: Model, factors: Sequence[str],
                  graphic: Optional[Graphic] = None) -> int:
        """Binds model's factors (in order) to the named scene factors."""
        nm, keep = _names(factors, "factors")
        out = ffi.new("size_t *")
        _call(lib.scm_scene_add_model, self._ptr, name.encode(), model._ptr, nm, len(factors),
              graphic._ptr if graphic is not None else ffi.NULL, out)
        return out[0]

    @property
    def models(self) -> Tuple[str, ...]:
        """Model names, in the order they were added (and are drawn)."""
        return _name_list(lib.scm_scene_model_count, lib.scm_scene_model_name, self._ptr)

    def model_index(self, model: Union[int, str]) -> int:
        """The index of a model given by name or index."""
        return _index(lib.scm_scene_model_index, self._ptr, model)

    def _model_checked(self, model: Key) -> int:
        m = self.model_index(model)
        if not 0 <= m < lib.scm_scene_model_count(self._ptr):
            raise IndexError(f"model {m}: the scene has {len(self.models)} models")
        return m

    def model(self, model: Key) -> Model:
        """The model (the scene keeps its own reference)."""
        m = self._model_checked(model)
        return Model._borrow(lib.scm_instance_model(lib.scm_scene_model_instance(self._ptr, m)))

    def model_graphic(self, model: Key) -> Optional[Graphic]:
        """The model's graphic, or None."""
        ptr = lib.scm_scene_model_graphic(self._ptr, self._model_checked(model))
        return Graphic._borrow(ptr) if ptr != ffi.NULL else None

    def model_state(self, model: Key) -> State:
        """A copy of the model's state (over its own space)."""
        m = self._model_checked(model)
        inst = lib.scm_scene_model_instance(self._ptr, m)
        return State._clone(lib.scm_instance_state(inst), self.model(m).space)

    def eval(self, model: Key, out: Optional[FloatArray] = None) -> FloatArray:
        """The model's configuration, hysteretic values included."""
        m = self._model_checked(model)
        n = lib.scm_model_param_count(lib.scm_instance_model(
            lib.scm_scene_model_instance(self._ptr, m)))
        out, p = _out(out, (n,), "out")
        _call(lib.scm_scene_model_eval, self._ptr, m, p, out.size)
        return out

    def set_placement(self, model: Key, x: float, y: float, angle: float = 0.0) -> None:
        """Rotates the model's picture by angle radians, then moves it by (x, y)
        (in the scene, or in what the model rides on)."""
        _call(lib.scm_scene_set_placement, self._ptr, self.model_index(model), x, y, angle)

    def placement(self, model: Key) -> FloatArray:
        """(x, y, angle) of the model's picture."""
        out, p = _out(None, (3,), "placement")
        _call(lib.scm_scene_get_placement, self._ptr, self.model_index(model), p)
        return out

    # ---- attachments and draw order
    def attach(self, child: Key, parent: Key, frame: Optional[Key] = None,
               point: Optional[Key] = None, parent_follows: bool = True) -> None:
        """Makes child ride on parent (section 3): on a frame of parent's
        graphic (index or name; default its root) or, given `point`, on one
        of its graphic's tug points (translation only). With parent_follows,
        dragging child's tug points may move parent's factors too."""
        c, p = self._model_checked(child), self._model_checked(parent)
        graphic = self.model_graphic(p)
        d = _def("scm_attach_def")
        if frame is not None and point is not None:
            raise ValueError("attach: give a frame or a point to ride on, not both")
        if frame is not None:
            d.frame = graphic.frame_index(frame) if graphic is not None else int(frame)
        if point is not None:
            d.tug_point = graphic.tug_point_index(point) if graphic is not None else int(point)
        d.parent_follows = int(bool(parent_follows))
        _call(lib.scm_scene_attach, self._ptr, c, p, d)

    def detach(self, child: Key) -> None:
        """child rides on nothing again (its placement is in the scene)."""
        _call(lib.scm_scene_detach, self._ptr, self._model_checked(child))

    def attachment(self, model: Key) -> Optional[Dict[str, Any]]:
        """What the model rides on: None, or {"parent", "frame" (a name or
        index, or None), "point" (likewise), "parent_follows"}."""
        m = self._model_checked(model)
        parent = ffi.new("size_t *")
        d = _def("scm_attach_def")
        _call(lib.scm_scene_model_parent, self._ptr, m, parent, d)
        if parent[0] == NO_INDEX:
            return None
        graphic = self.model_graphic(parent[0])
        frame = point = None
        if graphic is not None and d.tug_point != NO_INDEX:
            point = graphic.tug_points[d.tug_point]
        else:
            frame = graphic.frames[d.frame] if graphic is not None else "root"
            frame = d.frame if frame is None else frame
        return {"parent": self.models[parent[0]], "frame": frame, "point": point,
                "parent_follows": bool(d.parent_follows)}

    def model_transform(self, model: Key) -> FloatArray:
        """The model's world transform (a, b, c, d, e, f): its placement and
        everything it rides on."""
        out, p = _out(None, (6,), "transform")
        _call(lib.scm_scene_model_transform, self._ptr, self._model_checked(model), p)
        return out

    @property
    def draw_order(self) -> List[str]:
        """Model names in the order they are drawn now (zone orders
        included). Setting it sets the default order (every model once);
        setting [] restores the order of addition."""
        n = len(self.models)
        out = ffi.new("size_t[]", max(n, 1))
        _call(lib.scm_scene_draw_order, self._ptr, out, n)
        return [self.models[out[i]] for i in range(n)]

    @draw_order.setter
    def draw_order(self, models: Sequence[Key]) -> None:
        idx = [self.model_index(m) for m in _sequence(models, "draw_order")]
        _call(lib.scm_scene_set_draw_order, self._ptr, ffi.new("size_t[]", idx or [0]),
              len(idx))

    def add_zone_draw_order(self, zone: Dict[str, int], models: Sequence[Key]) -> None:
        """While each named factor is in the given simplex (an index), draw the
        models in this order (section 2.4's discrete value, scene-wide)."""
        if not isinstance(zone, dict):
            raise TypeError(f"zone: expected {{factor: simplex}}, got {type(zone).__name__}")
        factors = [self.factor_index(f) for f in zone]
        simplices = [int(s) for s in zone.values()]
        idx = [self.model_index(m) for m in _sequence(models, "models")]
        _call(lib.scm_scene_add_zone_draw_order, self._ptr,
              ffi.new("size_t[]", factors or [0]), ffi.new("size_t[]", simplices or [0]),
              len(factors), ffi.new("size_t[]", idx or [0]), len(idx))

    # ---- tug points
    def add_tug_point(self, name: str, model: Key, graphic_point: Key,
                      locked: Sequence[str] = ()) -> int:
        """A scene tug point on a model's graphic tug point; locked factors stay put."""
        m = self.model_index(model)
        graphic = self.model_graphic(m) if 0 <= m < len(self.models) else None
        gp = graphic.tug_point_index(graphic_point) if graphic is not None else graphic_point
        nm, keep = _names(locked, "locked")
        out = ffi.new("size_t *")
        _call(lib.scm_scene_add_tug_point, self._ptr, name.encode(), m, gp, nm, len(keep), out)
        return out[0]

    @property
    def tug_points(self) -> Tuple[str, ...]:
        """Scene tug point names, in index order."""
        return _name_list(lib.scm_scene_tug_point_count, lib.scm_scene_tug_point_name, self._ptr)

    def tug_point_index(self, point: Union[int, str]) -> int:
        """The index of a scene tug point given by name or index."""
        return _index(lib.scm_scene_tug_point_index, self._ptr, point)

    def tug_point_model(self, point: Key) -> int:
        """Index of the model whose picture carries the point."""
        out = ffi.new("size_t *")
        _call(lib.scm_scene_tug_point_model, self._ptr, self.tug_point_index(point), out)
        return out[0]

    def tug_point_position(self, point: Key) -> FloatArray:
        """The point's position in scene coordinates."""
        out, p = _out(None, (2,), "xy")
        _call(lib.scm_scene_tug_point_position, self._ptr, self.tug_point_index(point), p)
        return out

    def tug_point_jacobian(self, point: Key) -> FloatArray:
        """d(x, y)/d(weights) of the point at the current state: 2 rows, a
        column per symbol of every factor in scene order (0 outside each
        factor's owning simplex), through every model the point rides on."""
        total = sum(len(self.factor_complex(f).symbols) for f in range(len(self.factors)))
        out, p = _out(None, (2, total), "jacobian")
        _call(lib.scm_scene_tug_point_jacobian, self._ptr, self.tug_point_index(point), p,
              out.size)
        return out

    @_refusing_others
    def tug(self, point: Key, goal: Numbers, locked: Sequence[Key] = (),
            report: Optional[Report] = None, *, max_iterations: Optional[int] = None,
            tolerance: Optional[float] = None, svd_rtol: Optional[float] = None,
            damping: Optional[float] = None, svd: Optional[str] = None,
            max_face_moves: Optional[int] = None, stationarity_tol: Optional[float] = None,
            max_restarts: Optional[int] = None,
            **refused: "Unpack[NoOtherKeywords]") -> Report:
        """Tugs a point toward goal now; models sharing the factors follow.
        locked: factors (names or indices) that must not move, besides the
        point's own; report: a Report to fill instead of a new one. The
        other options as Tugger.tug's."""
        if refused:  # a keyword it does not take: say which it does
            _refuse(Scene.tug, refused)
        g, gp = _in(goal, "goal", 2)
        extra = [self.factor_index(f) for f in _sequence(locked, "locked")]
        ep = ffi.new("size_t[]", extra or [0])
        o, keep = _options(None, max_iterations, tolerance, svd_rtol, damping, svd, (),
                           max_face_moves, stationarity_tol, max_restarts)
        rep = _report_out(report)
        _call(lib.scm_scene_tug, self._ptr, self.tug_point_index(point), gp, ep, len(extra), o,
              rep._c)
        return rep

    def request_tug(self, point: Key, goal: Numbers) -> None:
        """Queues a tug for the next step (a dragged mouse)."""
        g, gp = _in(goal, "goal", 2)
        _call(lib.scm_scene_request_tug, self._ptr, self.tug_point_index(point), gp)

    # ---- time, clips, behaviours
    @property
    def time(self) -> float:
        """Seconds the scene has been stepped."""
        return lib.scm_scene_time(self._ptr)

    def step(self, dt: float) -> None:
        """Advances dt seconds: clips, behaviours, requested tugs, recording."""
        _call(lib.scm_scene_step, self._ptr, dt)

    @_refusing_others
    def play_clip(self, clip: Clip, factors: Optional[Sequence[str]] = None,
                  symbol_maps: Optional[Sequence[Optional[Dict[str, str]]]] = None,
                  start: Optional[float] = None, loop: bool = False,
            **refused: "Unpack[NoOtherKeywords]") -> int:
        """Plays clip's tracks (in order) on the named factors (None: the
        factors named like the tracks) from `start` (default now).
        symbol_maps: per track None (match by structure) or {track symbol:
        factor symbol}."""
        if refused:  # a keyword it does not take: say which it does
            _refuse(Scene.play_clip, refused)
        nm, keep = _names(factors, "factors") if factors is not None else (ffi.NULL, [])
        maps = ffi.NULL
        if symbol_maps is not None:
            if len(symbol_maps) != len(clip.tracks):
                raise ValueError(f"symbol_maps: expected {len(clip.tracks)} entries, one a track")
            rows = []
            for t, m in enumerate(symbol_maps):
                if m is None:
                    rows.append(ffi.NULL)
                    continue
                track = clip.track_complex(t).symbols
                if not isinstance(m, dict):
                    raise TypeError(f"symbol_maps[{t}]: expected None or {{track symbol: "
                                    f"factor symbol}}, got {type(m).__name__}")
                row, k = _names([m[s] for s in track], f"symbol_maps[{t}]")
                keep.extend(k)
                keep.append(row)
                rows.append(row)
            maps = ffi.new("char **[]", rows)
        out = ffi.new("size_t *")
        _call(lib.scm_scene_play_clip, self._ptr, clip._ptr, nm, maps,
              self.time if start is None else start, int(loop), out)
        return out[0]

    def stop_clip(self, player: int) -> None:
        """Stops a playback; the factors keep their states."""
        _call(lib.scm_scene_stop_clip, self._ptr, player)

    def pause_clip(self, player: int, paused: bool = True) -> None:
        """Pauses a playback (its clock stands still, it drives nothing) or
        resumes it from where it stood."""
        _call(lib.scm_scene_pause_clip, self._ptr, player, int(bool(paused)))

    def record(self, clip: Clip) -> None:
        """Records the scene into an empty clip, a key after every step and tug."""
        _call(lib.scm_scene_record, self._ptr, clip._ptr)

    def stop_recording(self) -> None:
        """Stops recording."""
        _call(lib.scm_scene_stop_recording, self._ptr)

    @_refusing_others
    def add_oscillator(self, factor: Key, period: float = 2.0, phase: float = 0.0,
                       path: Optional[Sequence[str]] = None,
                       ping_pong: Optional[bool] = None,
            **refused: "Unpack[NoOtherKeywords]") -> int:
        """Cycles a factor along a ring, a chain, or a path of symbols."""
        if refused:  # a keyword it does not take: say which it does
            _refuse(Scene.add_oscillator, refused)
        d = _def("scm_oscillator_def")
        d.period, d.phase = period, phase
        keep = None
        if path is not None:
            keep = _names(path, "path")
            d.path, d.n_path = keep[0], len(path)
        if ping_pong is not None:
            d.ping_pong = int(ping_pong)
        out = ffi.new("size_t *")
        _call(lib.scm_scene_add_oscillator, self._ptr, self.factor_index(factor), d, out)
        return out[0]

    @_refusing_others
    def add_mass_spring(self, point: Key, mass: float = 1.0, stiffness: float = 40.0,
                        damping: float = 2.0, viscosity: float = 0.5,
                        substep: float = 1 / 240,
                        anchor: Union[None, Key, Numbers] = None,
            **refused: "Unpack[NoOtherKeywords]") -> int:
        """A mass on a spring; the mass tugs the point every step (a trapeze,
        a hanging toy). anchor: None (it rests where the mass starts, for
        set_anchor to move), a scene tug point (name or index) it follows,
        or a fixed (x, y)."""
        if refused:  # a keyword it does not take: say which it does
            _refuse(Scene.add_mass_spring, refused)
        d = _def("scm_mass_spring_def")
        d.mass, d.stiffness, d.damping, d.viscosity, d.substep = \
            mass, stiffness, damping, viscosity, substep
        if isinstance(anchor, str):
            d.anchor_point = self.tug_point_index(anchor)
        elif isinstance(anchor, (int, np.integer)):
            d.anchor_point = int(anchor)
        elif anchor is not None:
            a, _ = _in(anchor, "anchor", 2)
            d.anchor_given, d.anchor[0], d.anchor[1] = 1, a[0], a[1]
        out = ffi.new("size_t *")
        _call(lib.scm_scene_add_mass_spring, self._ptr, self.tug_point_index(point), d, out)
        return out[0]

    def set_anchor(self, behavior: int, x: float, y: float) -> None:
        """Moves a mass-spring behaviour's anchor."""
        _call(lib.scm_scene_set_anchor, self._ptr, behavior, x, y)

    def mass(self, behavior: int) -> Tuple[FloatArray, FloatArray]:
        """(position, velocity) of a mass-spring behaviour's mass."""
        pos, pp = _out(None, (2,), "position")
        vel, vp = _out(None, (2,), "velocity")
        _call(lib.scm_scene_get_mass, self._ptr, behavior, pp, vp)
        return pos, vel

    @_refusing_others
    def add_squash_stretch(self, model: Key, factor: Key, squash: str = "squash",
                           neutral: str = "neutral", stretch: str = "stretch",
                           full_speed: float = 400.0, ground: Optional[float] = None,
                           radius: float = 0.0, impact_time: float = 0.2,
                           ballistic: bool = False, gravity: float = 980.0,
                           restitution: float = 0.75, velocity: Numbers = (0.0, 0.0),
                           substep: float = 1 / 240, ground_point: Optional[Key] = None,
            **refused: "Unpack[NoOtherKeywords]") -> int:
        """Stretches a factor with the model's speed (its position in the
        scene) and squashes it on impact with the ground (at y = ground, or
        the height of the scene tug point ground_point); ballistic also
        flies the model."""
        if refused:  # a keyword it does not take: say which it does
            _refuse(Scene.add_squash_stretch, refused)
        d = _def("scm_squash_def")
        keep = [ffi.new("char[]", s.encode()) for s in (squash, neutral, stretch)]
        d.squash, d.neutral, d.stretch = keep
        d.full_speed, d.radius, d.impact_time = full_speed, radius, impact_time
        if ground is not None:
            d.ground = ground
        d.ballistic, d.gravity, d.restitution, d.substep = int(ballistic), gravity, \
            restitution, substep
        if ground_point is not None:
            d.ground_point = self.tug_point_index(ground_point)
        v, _ = _in(velocity, "velocity", 2)
        d.velocity[0], d.velocity[1] = v[0], v[1]
        out = ffi.new("size_t *")
        _call(lib.scm_scene_add_squash_stretch, self._ptr, self.model_index(model),
              self.factor_index(factor), d, out)
        return out[0]

    def enable_behavior(self, behavior: int, enabled: bool = True) -> None:
        """Turns a behaviour off (it does nothing, its factors are free) or on."""
        _call(lib.scm_scene_enable_behavior, self._ptr, behavior, int(bool(enabled)))

    @property
    def behavior_count(self) -> int:
        """How many behaviours the scene runs."""
        return lib.scm_scene_behavior_count(self._ptr)

    # ---- pictures
    def render(self) -> DisplayList:
        """Every model's picture, through its world transform, in the draw
        order, in one display list (each item says its model)."""
        dl = DisplayList()
        _call(lib.scm_scene_render, self._ptr, dl._ptr)
        return dl

    def _repr_png_(self) -> Optional[bytes]:
        return self.render().to_png() if HAS_CAIRO else None

    def _repr_svg_(self) -> Optional[str]:
        return self.render().to_svg() if HAS_CAIRO else None

    def __repr__(self) -> str:
        return (f"Scene(factors={list(self.factors)}, models={list(self.models)}, "
                f"tug_points={list(self.tug_points)}, time={self.time})")


class File:
    """A scene file (docs/format.md): its scene and named clips. save()
    writes the document back with the scene's current factor states."""

    def __init__(self, path: Union[str, os.PathLike[str]], max_bytes: Optional[int] = None
                 ) -> None:
        self._open(lambda d, out: _call(lib.scm_file_load, d, os.fsencode(path), out),
                   max_bytes)

    @classmethod
    def loads(cls, text: Union[str, bytes], name: str = "<string>",
              max_bytes: Optional[int] = None) -> "File":
        """Loads a scene file from a string or bytes (name is used in messages)."""
        data = text.encode("utf-8") if isinstance(text, str) else bytes(text)
        self = cls.__new__(cls)
        self._open(lambda d, out: _call(lib.scm_file_load_buffer, d, data, len(data),
                                        name.encode(), out), max_bytes)
        return self

    def _open(self, load, max_bytes):
        if not HAS_JSON:
            raise Unsupported("libscm was built without scene files (-Djson=disabled)",
                              "SCM_ERR_UNSUPPORTED")
        d = _def("scm_file_def")
        if max_bytes is not None:
            d.max_bytes = max_bytes
        out = ffi.new("scm_file **")
        load(d, out)
        self._ptr = ffi.gc(out[0], lib.scm_file_destroy)
        self.scene: Scene = Scene._borrow(lib.scm_file_scene(self._ptr), self)

    @property
    def clips(self) -> Dict[str, Clip]:
        """The file's named clips."""
        return {_string(lib.scm_file_clip_name(self._ptr, i)):
                Clip._borrow(lib.scm_file_clip(self._ptr, i), self)
                for i in range(lib.scm_file_clip_count(self._ptr))}

    def clip(self, name: str) -> Clip:
        """The clip with this name."""
        out = ffi.new("size_t *")
        _call(lib.scm_file_clip_index, self._ptr, name.encode(), out)
        return Clip._borrow(lib.scm_file_clip(self._ptr, out[0]), self)

    def dumps(self) -> str:
        """The document with the scene's current factor states."""
        chunks: List[bytes] = []
        _call(lib.scm_file_write, self._ptr, lib.scm_py_write, ffi.new_handle(chunks))
        return b"".join(chunks).decode("utf-8")

    def save(self, path: Union[str, os.PathLike[str]]) -> None:
        """Writes the document with the scene's current factor states."""
        _call(lib.scm_file_save, self._ptr, os.fsencode(path))

    def _repr_png_(self) -> Optional[bytes]:
        return self.scene._repr_png_()

    def __repr__(self) -> str:
        return f"File({self.scene!r}, clips={list(self.clips)})"
