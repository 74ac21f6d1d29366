"""A beach ball and a wooden block bouncing (paper section 2.5): each has a
factor squash - neutral - stretch with three drawings, and the same
squash-and-stretch behaviour flies and bounces both: it acts on any model
with such a factor, whatever its drawings. make_scenes.py writes it to
bounce.json."""
from drawing import INK, ellipse, model

SHAPE = ["squash", "neutral", "stretch"]
GROUND = 300
R = 30  # the ball's radius, the block's half height


def squashed(kind):
    """(width, height) scale of each drawing, and how far its centre sinks so
    that its bottom stays where the round one's is."""
    w, h = {"squash": (1.35, 0.68), "neutral": (1.0, 1.0), "stretch": (0.82, 1.28)}[kind]
    return w, h, R * (1 - h)


def ball_pose(v):
    w, h, sink = squashed(v["shape"])
    rx, ry = R * w, R * h
    paths = {"ball": ellipse(0, sink, rx, ry)[1]}
    # Three coloured gores: lens shapes from pole to pole, squashed likewise.
    for k, x in enumerate((-0.55, 0.0, 0.55)):
        top, bottom = (x * rx * 0.3, sink - ry), (x * rx * 0.3, sink + ry)
        paths[f"gore{k}"] = [top, (x * rx + 0.25 * rx, sink - ry * 0.5),
                             (x * rx + 0.25 * rx, sink + ry * 0.5), bottom,
                             (x * rx - 0.25 * rx, sink + ry * 0.5),
                             (x * rx - 0.25 * rx, sink - ry * 0.5), top]
    paths["shine"] = ellipse(-0.35 * rx, sink - 0.45 * ry, 0.18 * rx, 0.12 * ry)[1]
    return {"paths": paths}


def block_pose(v):
    w, h, sink = squashed(v["shape"])
    hw, hh = 1.1 * R * w, R * h
    paths = {"block": [(-hw, sink - hh), (hw, sink - hh), (hw, sink + hh), (-hw, sink + hh)]}
    for k, f in enumerate((-0.45, 0.05, 0.5)):  # the grain, bending with the squash
        y = sink + f * hh
        paths[f"grain{k}"] = [(-hw * 0.8, y), (-hw * 0.2, y - 4 * h), (hw * 0.3, y + 3 * h),
                              (hw * 0.8, y)]
    return {"paths": paths}


def bounce():
    ball_paths = [("ball", "M C C C C Z", "root",
                   {"fill": [1, 1, 1, 1], "stroke": INK, "width": 2})]
    for k, colour in enumerate(([0.9, 0.2, 0.2, 1], [0.2, 0.5, 0.9, 1], [0.95, 0.8, 0.15, 1])):
        ball_paths.append((f"gore{k}", "M C C Z", "root", {"fill": colour}))
    ball_paths.append(("shine", "M C C C C Z", "root", {"fill": [1, 1, 1, 0.8]}))
    block_paths = [("block", "M L L L Z", "root",
                    {"fill": [0.8, 0.58, 0.33, 1], "stroke": [0.35, 0.2, 0.08, 1], "width": 2,
                     "join": "round"})]
    for k in range(3):
        block_paths.append((f"grain{k}", "M C", "root",
                            {"stroke": [0.55, 0.35, 0.15, 1], "width": 1.5, "cap": "round"}))
    # The tops: dragged (with time paused) they squash and stretch by hand.
    ball = model("ball", [("ball_shape", SHAPE)], lambda v: ball_pose({"shape": v["ball_shape"]}),
                 paths=ball_paths, placement=[60, 120, 0],
                 tug_points=[{"name": "top", "path": 0, "point": 9}])
    block = model("block", [("block_shape", SHAPE)],
                  lambda v: block_pose({"shape": v["block_shape"]}), paths=block_paths,
                  placement=[420, 60, 0], tug_points=[{"name": "top", "path": 0, "point": 1}])
    sand = {"path": {"ops": "M L L L Z", "points": [[-40, GROUND], [540, GROUND],
                                                    [540, GROUND + 40], [-40, GROUND + 40]],
                     "fill": [0.93, 0.84, 0.6, 1], "stroke": [0.7, 0.6, 0.4, 1], "width": 2}}
    factor = lambda name: {"name": name, "symbols": SHAPE,  # noqa: E731
                           "simplices": [["squash", "neutral"], ["neutral", "stretch"]],
                           "state": {"neutral": 1}}
    same = {"kind": "squash_stretch", "ballistic": True, "ground": GROUND, "radius": R,
            "full_speed": 700, "impact_time": 0.1, "restitution": 0.8}
    return {
        "format": "scm-scene", "version": 1,
        "factors": [factor("ball_shape"), factor("block_shape"),
                    {"name": "still", "symbols": ["s"], "simplices": [["s"]]}],
        "models": [{"name": "sand", "factors": ["still"], "parameters": ["unused"],
                    "vertices": [[0]], "graphic": {"items": [sand]}}, ball, block],
        "tug_points": [{"name": "ball", "model": "ball", "point": "top"},
                       {"name": "block", "model": "block", "point": "top"}],
        # Straight up and down: the behaviour has no walls, so a sideways
        # throw would carry them off the sand of an unattended player.
        "behaviors": [dict(same, name="ball", model="ball", factor="ball_shape",
                           velocity=[0, 0]),
                      dict(same, name="block", model="block", factor="block_shape",
                           velocity=[0, -150])],
    }
