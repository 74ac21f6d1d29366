#!/usr/bin/env python3
"""Writes the bundled scene files (examples/*.json): the paper's S1 x S2, the
arm (section 3), the wheel and the walker (appendix A.2), the trapeze guy and
the cartoon character (section 4, cartoon.py). Run it after changing a scene
here; the JSON files are committed."""
import json
import math
import os

from cartoon import cartoon
from beach import beach
from bounce import bounce
from fern import fern
from trapeze import trapeze

HERE = os.path.dirname(os.path.abspath(__file__))


def write(name, doc):
    with open(os.path.join(HERE, name), "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")


def dot(params=("x", "y"), colour=(0.85, 0.3, 0.2, 1.0), size=4):
    """A graphic drawing a small square at (x, y), tug point 'dot'."""
    s = size
    return {
        "frames": [{"name": "at", "kind": "translate", "params": list(params)}],
        "items": [{"path": {"ops": "M L L L Z", "frame": "at",
                            "points": [[-s, -s], [s, -s], [s, s], [-s, s]],
                            "fill": list(colour)}}],
        "tug_points": [{"name": "dot", "frame": "at"}],
    }


def s1xs2():
    # x[a][b]: S1 spreads the point along x, S2 lifts it; (r, w) pulled aside.
    configs = [[0, 0], [0, 1], [0, 2], [1, 0], [1, 1], [1, 2], [2, 0], [2, 1], [2, 2],
               [3, 0], [3, 1], [4.5, 3]]
    graphic = dot(size=0.08)
    graphic["items"].insert(0, {"path": {
        "ops": "M L L L L Z", "points": [[0, 0], [3, 0], [4.5, 3], [2, 2], [0, 2]],
        "stroke": [0.5, 0.5, 0.5, 1], "width": 0.02}})
    return {
        "format": "scm-scene", "version": 1,
        "factors": [
            {"name": "S1", "symbols": ["o", "p", "q", "r"],
             "simplices": [["o", "p", "q"], ["q", "r"]],
             "state": {"o": 0.25, "p": 0.5, "q": 0.25}},
            {"name": "S2", "symbols": ["u", "v", "w"], "simplices": [["u", "v"], ["v", "w"]],
             "state": {"u": 3 / 7, "v": 4 / 7}},
        ],
        "models": [{"name": "point", "factors": ["S1", "S2"], "parameters": ["x", "y"],
                    "vertices": configs, "graphic": graphic}],
        "tug_points": [{"name": "point", "model": "point", "point": "dot"}],
    }


def arm():
    # Mirrors examples/arm_model.c: a 14-point outline split between the
    # absolute, upper-arm and forearm frames; 3 x 3 joint angles.
    outline = [(0, -18), (85, -15), (95, -15), (105, -12), (115, -12), (195, -12),
               (205, -12), (205, 12), (195, 12), (115, 12), (105, 12), (95, 15), (85, 15),
               (0, 18)]
    frames = ["root", "upper", "upper", "fore", "fore", "fore", "fore", "fore", "fore",
              "fore", "fore", "upper", "upper", "root"]
    elbows, shoulders = [0.0, 1.0, 2.0], [-0.6, 0.0, 0.6]
    names = ["shoulder", "elbow"] + [f"p{i}.{c}" for i in range(14) for c in "xy"]
    vertices = []
    for e in elbows:
        for s in shoulders:
            pts = [list(p) for p in outline]
            if e > 0:  # the crease: the inner elbow points meet
                c, sn = math.cos(e), math.sin(e)
                u = (15 - 12 * c) / sn
                upper, fore = [100 + u * c - 12 * sn, 15], [100 + u, 12]
                pts[9] = pts[10] = fore
                pts[11] = pts[12] = upper
            vertices.append([s, e] + [v for p in pts for v in p])
    graphic = {
        "frames": [
            {"name": "upper", "kind": "rotate", "params": ["shoulder", 0, 0]},
            {"name": "fore", "parent": "upper", "kind": "rotate",
             "params": ["elbow", 100, 0]},
            {"name": "hand", "parent": "fore", "kind": "translate", "params": [200, 0]},
        ],
        "items": [{"path": {
            "ops": "M L C L C L C L Z",
            "points": [[f"p{i}.x", f"p{i}.y"] for i in range(14)],
            "frames": frames,
            "fill": [0.96, 0.8, 0.66, 1], "stroke": [0.2, 0.2, 0.2, 1], "width": 2.5,
            "join": "round"}}],
        "tug_points": [{"name": "hand", "frame": "hand"}],
    }
    return {
        "format": "scm-scene", "version": 1,
        "factors": [
            {"name": "elbow", "symbols": ["e1", "e2", "e3"],
             "simplices": [["e1", "e2"], ["e2", "e3"]], "state": {"e2": 1}},
            {"name": "shoulder", "symbols": ["s1", "s2", "s3"],
             "simplices": [["s1", "s2"], ["s2", "s3"]], "state": {"s2": 1}},
        ],
        "models": [{"name": "arm", "factors": ["elbow", "shoulder"], "parameters": names,
                    "vertices": vertices, "graphic": graphic, "placement": [60, 120, 0]}],
        "tug_points": [{"name": "hand", "model": "arm", "point": "hand"}],
    }


def wheel():
    r, width = 20.0, 200.0
    # pos: L - R (x 0..width); height: G - C - A, {G, C} on the ground.
    vertices = []
    for x in (0.0, width):
        for y in (r, r + 0.5, r + 60):
            vertices.append([x, -y, 0.0])  # y grows down: up is negative
    spoke = {"path": {"ops": "M L", "frame": "spin", "points": [[0, 0], [0, -r]],
                      "stroke": [0.1, 0.1, 0.1, 1], "width": 2}}
    rim = {"path": {"ops": "M C C C C Z", "frame": "spin",
                    "points": [[r, 0], [r, 0.5523 * r], [0.5523 * r, r], [0, r],
                               [-0.5523 * r, r], [-r, 0.5523 * r], [-r, 0],
                               [-r, -0.5523 * r], [-0.5523 * r, -r], [0, -r],
                               [0.5523 * r, -r], [r, -0.5523 * r], [r, 0]],
                    "fill": [0.95, 0.85, 0.3, 1], "stroke": [0.1, 0.1, 0.1, 1], "width": 2}}
    ground = {"path": {"ops": "M L", "points": [[-r, 0], [width + r, 0]],
                       "stroke": [0.3, 0.5, 0.2, 1], "width": 2}}
    return {
        "format": "scm-scene", "version": 1,
        "factors": [
            {"name": "pos", "symbols": ["L", "R"], "simplices": [["L", "R"]]},
            {"name": "height", "symbols": ["G", "C", "A"], "simplices": [["G", "C"], ["C", "A"]]},
        ],
        "models": [{
            "name": "wheel", "factors": ["pos", "height"],
            "parameters": ["x", "y", {"name": "theta", "mode": "semi-conservative"}],
            "vertices": vertices,
            "hysteresis": [
                # Rolling without slipping: y grows down, so a roll to the right
                # turns the wheel clockwise, by +x / r.
                {"parameter": "theta", "zone": [0, 0], "relative": [0, 0, width / r, width / r]},
                {"parameter": "theta", "zone": [0, 1], "relative": [0, 0, 0, 0]},
            ],
            "graphic": {
                "frames": [{"name": "centre", "kind": "translate", "params": ["x", "y"]},
                           {"name": "spin", "parent": "centre", "kind": "rotate",
                            "params": ["theta", 0, 0]}],
                "items": [ground, rim, spoke],
                "tug_points": [{"name": "hub", "frame": "centre"},
                               {"name": "rim", "path": 2, "point": 1}],
            },
            "placement": [20, 120, 0]}],
        "tug_points": [{"name": "hub", "model": "wheel", "point": "hub"},
                       {"name": "rim", "model": "wheel", "point": "rim", "locked": ["height"]}],
    }


def stroll(cycles):
    """Keys of `cycles` gait cycles round the ring forward, then as many
    backward (the walker walks back to where he started), 2 s a cycle."""
    forward = [(0, [1, 0]), (0, [0, 1]), (1, [0, 1]), (2, [0, 1]), (3, [1, 0])]
    backward = [(3, [1, 0]), (3, [0, 1]), (2, [1, 0]), (1, [1, 0]), (0, [1, 0])]
    keys, t = [], 0.0
    for leg in (forward, backward):
        for _ in range(cycles):
            for k, (simplex, weights) in enumerate(leg):
                if k == 0 and keys:
                    continue  # the cycle starts where the last one ended
                keys.append({"time": t + 0.5 * k, "simplex": simplex, "weights": weights})
            t += 2.0
    return keys


def walker():
    phases, walk, crawl = 4, 60.0, 25.0
    ring = [f"p{i}" for i in range(phases)]
    simplices = [[ring[i], ring[(i + 1) % phases]] for i in range(phases)]
    # Corners of zone (edge i, the gait edge): edge symbols in index order.
    hyst = []
    for i in range(phases):
        a, b = sorted([i, (i + 1) % phases])
        corners = [(a, 0), (a, 1), (b, 0), (b, 1)]
        dx = []
        for (pa, ga) in corners:
            row = []
            for (pb, gb) in corners:
                stride = 0.5 * ((walk if ga == 0 else crawl) + (walk if gb == 0 else crawl))
                fwd = 1 if pb == (pa + 1) % phases else (-1 if pa == (pb + 1) % phases else 0)
                row.append(stride * fwd / phases)
            dx.append(row)
        hyst.append({"parameter": "X", "zone": [i, 0], "differences": dx})
    vertices = []
    for p in range(phases):
        for g in range(2):
            lift = 10 * math.sin(2 * math.pi * p / phases)
            vertices.append([0.0, -40 + (15 if g else 0) + lift])
    body = {"path": {"ops": "M L L L Z", "frame": "body",
                     "points": [[-8, "head"], [8, "head"], [8, 0], [-8, 0]],
                     "fill": [0.3, 0.4, 0.8, 1]}}
    return {
        "format": "scm-scene", "version": 1,
        "factors": [
            {"name": "phase", "symbols": ring, "simplices": simplices},
            {"name": "gait", "symbols": ["walk", "crawl"], "simplices": [["walk", "crawl"]]},
        ],
        "models": [{
            "name": "walker", "factors": ["phase", "gait"],
            "parameters": [{"name": "X", "mode": "non-conservative"}, "head"],
            "vertices": vertices, "hysteresis": hyst,
            "graphic": {"frames": [{"name": "body", "kind": "translate", "params": ["X", 0]}],
                        "items": [body],
                        "tug_points": [{"name": "head", "path": 0, "point": 0}]},
            "placement": [40, 100, 0]}],
        # The gait is locked to the head: a drag (the attract mode's circles)
        # while the stroll plays would crawl one way and walk the other, and
        # the walker would creep off along his loop.
        "tug_points": [{"name": "head", "model": "walker", "point": "head",
                        "locked": ["gait"]}],
        # A stroll there and back, vertex to vertex along the ring's edges:
        # edge i is {p_i, p_i+1}, its symbols in index order (edge 3 is
        # (p0, p3)). Three gait cycles forward, then three backward, so an
        # unattended player's walker walks on a loop and never leaves the
        # frame.
        "clips": [{"name": "stroll", "tracks": [{"factor": "phase", "keys": stroll(3)}],
            "play": {"start": 0, "loop": True}}],
    }


if __name__ == "__main__":
    write("trapeze.json", trapeze())
    write("s1xs2.json", s1xs2())
    write("arm.json", arm())
    write("wheel.json", wheel())
    write("walker.json", walker())
    write("cartoon.json", cartoon())
    write("fern.json", fern())
    write("bounce.json", bounce())
    write("beach.json", beach())
