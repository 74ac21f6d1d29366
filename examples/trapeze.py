"""The trapeze guy (paper section 4): a ring of eight (his rotation about
the bar) crossed with a chain of five (how far his feet are from the bar:
arms bent and knees tucked, to hanging at full stretch), forty drawings,
with an open red mouth and beads of sweat where he hangs upside down or
stretched. Each drawing is turned about the bar by its place on the ring,
so between two of them he is their blend, as the paper's are. He rides on
the trapeze's bar, and a mass-spring hangs his feet from a point below it:
move the bar and he swings. make_scenes.py writes it to trapeze.json."""
import math

from drawing import INK, SKIN, ellipse, model, ribbon

TURN = [f"a{i}" for i in range(8)]
REACH = [f"d{j}" for j in range(5)]
LEOTARD = [0.85, 0.2, 0.25, 1]
SWEAT = [0.45, 0.7, 1.0, 1]
ROPE = [0.55, 0.45, 0.3, 1]


def arm_length(j):
    return 22 + 7 * j


def hang_length():
    """From the bar to his feet hanging straight, half stretched."""
    return arm_length(2) + 34 + 24 * math.cos(0.75) + 24 * math.cos(0.6)


def pose(v):
    """One drawing: seen from the side, facing +x, the bar at the origin, his
    body hanging along +y, then turned about the bar."""
    i, j = TURN.index(v["turn"]), REACH.index(v["reach"])
    a = arm_length(j)
    upside_down = i in (3, 4, 5)
    strain = upside_down or j == 4
    hip = a + 34
    tuck = (1 - j / 4) * 1.5           # knees up near the bar, straight far from it
    knee = (24 * math.sin(tuck), hip + 24 * math.cos(tuck))
    foot = (knee[0] - 24 * math.sin(0.8 * tuck), knee[1] + 24 * math.cos(0.8 * tuck))
    eye_h = 1.5 + (0.9 if strain else 0)  # wide eyes under strain
    paths = {
        "far_arm": ribbon([(-2, 0), (-1, a)], 6),
        "near_arm": ribbon([(2, 0), (3, a)], 6),
        "hands": ellipse(0, 0, 5, 3.5)[1],
        "torso": ellipse(0, a + 17, 9, 19)[1],
        "head": ellipse(0, a - 8, 8.5, 9)[1],
        "eye": ellipse(4, a - 11, 1.4, eye_h)[1],
        "mouth": ellipse(5, a - 4.5, 2.6 if upside_down else 2.2,
                         2.6 if upside_down else 0.5)[1],
        "far_leg": ribbon([(-1.5, hip), (knee[0] - 1.5, knee[1]), (foot[0] - 1.5, foot[1])],
                          [10, 8, 7]),
        "near_leg": ribbon([(1.5, hip), (knee[0] + 1.5, knee[1]), (foot[0] + 1.5, foot[1])],
                           [10, 8, 7]),
        "shoe": ellipse(foot[0] + 4 * math.cos(0.8 * tuck), foot[1] + 2, 6, 3.5)[1],
        "feet": [foot],
    }
    for k, (dx, dy) in enumerate(((-11, a - 14), (-12, a - 5), (11, a - 15))):
        paths[f"sweat{k}"] = [(dx, dy - 3), (dx + 2, dy), (dx, dy + 2.5),
                              (dx - 2, dy), (dx, dy - 3)]
    paint = {"mouth": {"fill": [0.8, 0.1, 0.15, 1] if upside_down else INK},
             **{f"sweat{k}": {"opacity": 1.0 if strain else 0.0} for k in range(3)}}
    turn = 2 * math.pi * i / 8  # drawn turned: each drawing is one of the forty
    c, sn = math.cos(turn), math.sin(turn)
    paths = {k: [(c * x - sn * y, sn * x + c * y) for x, y in pts] for k, pts in paths.items()}
    return {"paths": paths, "paint": paint}


def guy():
    skin = {"fill": SKIN, "stroke": INK, "width": 1.5, "join": "round"}
    limb = {"stroke": INK, "width": 1.3, "join": "round"}
    paths = [("far_arm", "M L L L Z", "root", dict(limb, fill=SKIN)),
             ("far_leg", "M L L L L L Z", "root", dict(limb, fill=[0.7, 0.15, 0.2, 1])),
             ("torso", "M C C C C Z", "root", {"fill": LEOTARD, "stroke": INK, "width": 1.5}),
             ("near_leg", "M L L L L L Z", "root", dict(limb, fill=LEOTARD)),
             ("shoe", "M C C C C Z", "root", dict(limb, fill=[0.25, 0.2, 0.2, 1])),
             ("near_arm", "M L L L Z", "root", dict(limb, fill=SKIN)),
             ("head", "M C C C C Z", "root", skin),
             ("eye", "M C C C C Z", "root", {"fill": INK}),
             ("mouth", "M C C C C Z", "root", {"fill": INK}),
             ("hands", "M C C C C Z", "root", dict(limb, fill=SKIN)),
             ("feet", "M", "root", {})]
    for k in range(3):
        paths.append((f"sweat{k}", "M C L Z", "root",  # a drop: a curve, back up
                      {"fill": SWEAT, "stroke": [0.2, 0.4, 0.8, 1], "width": 0.8}))
    doc = model("guy", [("turn", TURN), ("reach", REACH)], pose,
                paths=paths,
                tug_points=[{"name": "feet", "path": 10, "point": 0}],
                attach={"parent": "trapeze", "point": "bar", "parent_follows": False})
    return doc


def trapeze():
    bar = {"path": {"ops": "M L", "frame": "bar", "points": [[-30, 0], [30, 0]],
                    "stroke": [0.4, 0.25, 0.1, 1], "width": 5, "cap": "round"}}
    # Tied to the beam at the top (it stays) and to the bar below (it
    # sways): the ropes slant with the sway instead of sliding off the beam.
    ropes = {"path": {"ops": "M L M L", "frames": ["root", "bar", "root", "bar"],
                      "points": [[-30, -71], [-30, 0], [30, -71], [30, 0]],
                      "stroke": ROPE, "width": 1.5}}
    hooks = {"path": {"ops": "M L", "frame": "root", "points": [[-45, -72], [45, -72]],
                      "stroke": [0.3, 0.3, 0.3, 1], "width": 3, "cap": "round"}}
    return {
        "format": "scm-scene", "version": 1,
        "factors": [
            {"name": "turn", "symbols": TURN,
             "simplices": [[TURN[i], TURN[(i + 1) % 8]] for i in range(8)]},
            {"name": "reach", "symbols": REACH,
             "simplices": [[REACH[i], REACH[i + 1]] for i in range(4)],
             "state": {"d2": 1}},
            {"name": "sway", "symbols": ["left", "middle", "right"],
             "simplices": [["left", "middle"], ["middle", "right"]], "state": {"middle": 1}},
        ],
        "models": [
            {"name": "trapeze", "factors": ["sway"], "parameters": ["x"],
             "vertices": [[-40], [0], [40]],
             "graphic": {"frames": [{"name": "bar", "kind": "translate", "params": ["x", 0]},
                                    {"name": "hang", "parent": "bar", "kind": "translate",
                                     "params": [0, round(hang_length(), 3)]}],
                         "items": [hooks, ropes, bar],
                         "tug_points": [{"name": "bar", "frame": "bar"},
                                        {"name": "hang", "frame": "hang"}]},
             "placement": [160, 80, 0]},
            guy()],
        "tug_points": [{"name": "feet", "model": "guy", "point": "feet"},
                       {"name": "bar", "model": "trapeze", "point": "bar"},
                       {"name": "hang", "model": "trapeze", "point": "hang"}],
        "behaviors": [{"kind": "mass_spring", "name": "swing", "tug_point": "feet", "mass": 1,
                       "stiffness": 30, "damping": 1, "viscosity": 0.3, "anchor": "hang"}],
    }
