"""The cartoon character (paper section 4): fourteen models sharing twelve
factors, attached to each other, so that no model's state space is bigger
than two factors and yet the eyes turn with the head and the hands with the
arms. make_scenes.py writes it to cartoon.json.

Each model is written as a pose: a function from a vertex (one symbol per
factor) to its frames' parameters and its paths' points. Every number that
is the same in all vertices becomes a constant of the graphic, every other
one a parameter with a value per vertex: the re-parameterisation of
section 3 (joint frames carry the limbs, and the outlines also change
shape between the drawings)."""
import math

from drawing import INK, LIPS, SHIRT, SKIN, TROUSERS, WHITE, chain, ellipse, fill, limb, model

# ---- the factors ---------------------------------------------------------

LEAN = ["bend_left", "upright", "bend_right"]
TURN = ["front", "three_quarter", "side"]
TILT = ["tilt_left", "level", "tilt_right"]
GAZE = ["centre", "left", "up", "right", "down"]
BLINK = ["open", "shut"]
MOUTH = ["rest", "smile", "open", "frown", "pout", "grin", "laugh", "sulk", "cry"]
SHOULDER = ["down", "out", "up"]
ELBOW = ["straight", "bent", "folded"]
LEG = ["stand", "step", "kick"]


def factors():
    gaze = {"name": "gaze", "symbols": GAZE, "state": {"centre": 1},
            "simplices": [["centre", "left", "up"], ["centre", "up", "right"],
                          ["centre", "right", "down"], ["centre", "down", "left"]]}
    # The mouth: a kite of four triangles around "rest", and a tetrahedron
    # on each of two of its edges (big smiles and big frowns).
    mouth = {"name": "mouth", "symbols": MOUTH, "state": {"rest": 1},
             "simplices": [["rest", "smile", "open"], ["rest", "open", "frown"],
                           ["rest", "frown", "pout"], ["rest", "pout", "smile"],
                           ["smile", "open", "grin", "laugh"],
                           ["frown", "pout", "sulk", "cry"]]}
    return [chain("lean", LEAN), chain("turn", TURN, "front"), chain("tilt", TILT), gaze,
            chain("blink", BLINK, "open"), mouth,
            chain("l_shoulder", SHOULDER, "down"), chain("l_elbow", ELBOW, "straight"),
            chain("r_shoulder", SHOULDER, "down"), chain("r_elbow", ELBOW, "straight"),
            chain("l_leg", LEG, "stand"), chain("r_leg", LEG, "stand")]


# ---- the models ----------------------------------------------------------

def torso():
    lean = dict(zip(LEAN, [-0.3, 0.0, 0.3]))
    half = dict(zip(TURN, [40, 32, 22]))

    def pose(v):
        hw, a = half[v["turn"]], lean[v["lean"]]
        return {"frames": {"spine": [a, 0, 0], "neck": [0, -100],
                           "l_shoulder": [-hw + 4, -92], "r_shoulder": [hw - 4, -92]},
                "paths": {"body": [(-hw, -100), (hw, -100),
                                   (hw + 6, -60), (hw - 2, -20), (hw - 6, 0),
                                   (-hw + 6, 0),
                                   (-hw + 2, -20), (-hw - 6, -60), (-hw, -100)]}}
    return model("torso", [("lean", LEAN), ("turn", TURN)], pose,
                 frames=[("spine", "root", "rotate"), ("neck", "spine", "translate"),
                         ("l_shoulder", "spine", "translate"),
                         ("r_shoulder", "spine", "translate")],
                 paths=[("body", "M L C L C Z", "spine", fill(SHIRT))],
                 tug_points=[{"name": "chest", "frame": "neck"}],
                 placement=[200, 250, 0])


def head():
    tilt = dict(zip(TILT, [-0.35, 0.0, 0.35]))
    face = dict(zip(TURN, [0, 9, 18]))
    width = dict(zip(TURN, [34, 32, 30]))

    def pose(v):
        w = width[v["turn"]]
        ops, skull = ellipse(0, -42, w, 38)
        dx = face[v["turn"]]
        return {"frames": {"skull": [tilt[v["tilt"]], 0, 0], "face": [dx, -40]},
                "paths": {"skull": skull,
                          "nose": [(0, -4), (5 + dx / 3, 6), (0, 8)],
                          "crown": [(0, -80), (0, -86)]}}
    return model("head", [("tilt", TILT), ("turn", TURN)], pose,
                 frames=[("skull", "root", "rotate"), ("face", "skull", "translate")],
                 paths=[("skull", ellipse(0, 0, 1, 1)[0], "skull", fill(SKIN)),
                        ("nose", "M L L", "face",
                         {"stroke": INK, "width": 2, "join": "round", "cap": "round"}),
                        ("crown", "M L", "skull",
                         {"stroke": INK, "width": 3, "cap": "round"})],
                 tug_points=[{"name": "crown", "path": 2, "point": 1},
                             {"name": "nose", "path": 1, "point": 1}],
                 attach={"parent": "torso", "frame": "neck"})


def eye(name, x):
    look = dict(zip(GAZE, [(0, 0), (-4, 0), (0, -4), (4, 0), (0, 4)]))

    def pose(v):
        return {"frames": {"look": list(look[v["gaze"]])},
                "paths": {"white": ellipse(0, 0, 8, 9)[1],
                          "pupil": ellipse(0, 0, 3.5, 3.5)[1]}}
    return model(name, [("gaze", GAZE)], pose, frames=[("look", "root", "translate")],
                 paths=[("white", "M C C C C Z", "root", fill(WHITE, width=1.5)),
                        ("pupil", "M C C C C Z", "look", {"fill": INK})],
                 tug_points=[{"name": "pupil", "frame": "look"}],
                 placement=[x, -6, 0],
                 attach={"parent": "head", "frame": "face", "parent_follows": False})


def lid(name, x):
    """Shares the gaze with the eyes (part to part): the lid lifts as the
    eyes look up and droops as they look down, as well as blinking."""
    edge = dict(zip(BLINK, [(-9, -11), (8, 10)]))  # the lid's corners and middle
    follow = dict(zip(GAZE, [0, 0, -2.5, 0, 3]))    # centre, left, up, right, down

    def pose(v):
        y, mid = edge[v["blink"]]
        if v["blink"] == "open":
            y, mid = y + follow[v["gaze"]], mid + follow[v["gaze"]]
        return {"paths": {"lid": [(-10, -12), (10, -12), (10, y), (0, mid), (-10, y)]}}
    return model(name, [("blink", BLINK), ("gaze", GAZE)], pose,
                 paths=[("lid", "M L L L L Z", "root", fill(SKIN, width=1.5))],
                 tug_points=[{"name": "lid", "path": 0, "point": 3}],
                 placement=[x, -6, 0],
                 attach={"parent": "head", "frame": "face", "parent_follows": False})


def mouth():
    # Per shape: left corner, upper middle, right corner, lower middle.
    shapes = {"rest": (-12, 0, -1, 12, 0, 1), "smile": (-14, -4, 2, 14, -4, 6),
              "open": (-10, 0, -5, 10, 0, 9), "frown": (-12, 4, -2, 12, 4, 0),
              "pout": (-6, 0, -3, 6, 0, 3), "grin": (-16, -5, 0, 16, -5, 9),
              "laugh": (-14, -3, -4, 14, -3, 14), "sulk": (-10, 5, 0, 10, 5, 2),
              "cry": (-12, 6, -3, 12, 6, 8)}

    def pose(v):
        lx, ly, up, rx, ry, down = shapes[v["mouth"]]
        return {"paths": {"lips": [(lx, ly), (lx / 2, up), (rx / 2, up), (rx, ry),
                                   (rx, (ry + down) / 2), (rx / 2, down), (0, down),
                                   (lx / 2, down), (lx, (ly + down) / 2), (lx, ly)]}}
    return model("mouth", [("mouth", MOUTH)], pose,
                 paths=[("lips", "M C C C Z", "root", fill(LIPS, width=1.5))],
                 tug_points=[{"name": "corner", "path": 0, "point": 3},
                             {"name": "lip", "path": 0, "point": 6}],
                 placement=[0, 18, 0],
                 attach={"parent": "head", "frame": "face", "parent_follows": False})


def upper_arm(side):
    sign = -1 if side == "l" else 1
    angle = dict(zip(SHOULDER, [math.pi / 2 - sign * 0.25, math.pi / 2 - sign * 1.35,
                                math.pi / 2 - sign * 2.6]))
    bulge = dict(zip(SHOULDER, [3, 2, 0.5]))  # the sleeve stretches as it rises

    def pose(v):
        return {"frames": {"arm": [angle[v[side + "_shoulder"]], 0, 0], "elbow": [55, 0]},
                "paths": {"sleeve": limb(58, 20, bulge[v[side + "_shoulder"]])[1]}}
    return model(f"{side}_upper_arm", [(side + "_shoulder", SHOULDER)], pose,
                 frames=[("arm", "root", "rotate"), ("elbow", "arm", "translate")],
                 paths=[("sleeve", limb(1, 1, 0)[0], "arm", fill(SHIRT))],
                 tug_points=[{"name": "elbow", "frame": "elbow"}],
                 attach={"parent": "torso", "frame": side + "_shoulder",
                         "parent_follows": False})


def forearm(side):
    sign = -1 if side == "l" else 1
    angle = dict(zip(ELBOW, [0.0, sign * 0.9, sign * 1.9]))
    bulge = dict(zip(ELBOW, [0.5, 2, 3.5]))  # the muscle bunches as it folds

    def pose(v):
        return {"frames": {"fore": [angle[v[side + "_elbow"]], 0, 0], "wrist": [50, 0]},
                "paths": {"arm": limb(52, 14, bulge[v[side + "_elbow"]])[1]}}
    return model(f"{side}_forearm", [(side + "_elbow", ELBOW)], pose,
                 frames=[("fore", "root", "rotate"), ("wrist", "fore", "translate")],
                 paths=[("arm", limb(1, 1, 0)[0], "fore", fill(SKIN))],
                 attach={"parent": f"{side}_upper_arm", "frame": "elbow"})


def hand(side):
    """Shares the elbow factor: the wrist turns in and the hand closes as
    the arm folds."""
    sign = -1 if side == "l" else 1
    wrist = dict(zip(ELBOW, [0.0, sign * 0.3, sign * 0.6]))
    spread = dict(zip(ELBOW, [7, 5, 3]))

    def pose(v):
        s = spread[v[side + "_elbow"]]
        return {"frames": {"palm": [wrist[v[side + "_elbow"]], 0, 0]},
                "paths": {"palm": ellipse(8, 0, 9, s + 2)[1],
                          "finger": [(10, 0), (20 + s, 0)]}}
    return model(f"{side}_hand", [(side + "_elbow", ELBOW)], pose,
                 frames=[("palm", "root", "rotate")],
                 paths=[("palm", "M C C C C Z", "palm", fill(SKIN, width=1.5)),
                        ("finger", "M L", "palm",
                         {"stroke": INK, "width": 5, "cap": "round"})],
                 tug_points=[{"name": "fingertip", "path": 1, "point": 1}],
                 attach={"parent": f"{side}_forearm", "frame": "wrist"})


def legs():
    hip = dict(zip(LEG, [0.0, 0.45, 1.0]))
    knee = dict(zip(LEG, [0.0, -0.5, -0.2]))

    def pose(v):
        out = {"frames": {}, "paths": {}}
        for side, x, sign in (("l", -16, 1), ("r", 16, -1)):
            out["frames"][side + "_thigh"] = [sign * hip[v[side + "_leg"]], x, 0]
            out["frames"][side + "_shin"] = [sign * knee[v[side + "_leg"]], x, 60]
            out["paths"][side + "_thigh"] = [(x - 10, 0), (x + 10, 0), (x + 8, 62), (x - 8, 62)]
            # The shin and foot of the left leg, mirrored for the right:
            # the toes point outward.
            shin = [(-8, 58), (8, 58), (7, 110), (9, 122), (-24, 122), (-24, 114), (-7, 110)]
            out["paths"][side + "_shin"] = [(x + sign * px, py) for px, py in shin]
        return out
    frames, paths, tugs = [], [], []
    for side in ("l", "r"):
        frames += [(side + "_thigh", "root", "rotate"), (side + "_shin", side + "_thigh", "rotate")]
        paths += [(side + "_thigh", "M L L L Z", side + "_thigh", fill(TROUSERS)),
                  (side + "_shin", "M L L L L L L Z", side + "_shin", fill(TROUSERS))]
    tugs = [{"name": "l_foot", "path": 1, "point": 4}, {"name": "r_foot", "path": 3, "point": 4}]
    return model("legs", [("l_leg", LEG), ("r_leg", LEG)], pose, frames=frames, paths=paths,
                 tug_points=tugs,
                 attach={"parent": "torso", "frame": "root", "parent_follows": False})


LEFT_ARM = ["l_upper_arm", "l_forearm", "l_hand"]
RIGHT_ARM = ["r_upper_arm", "r_forearm", "r_hand"]
# Drawn back to front: the arms over the body, the face over the head.
MODELS = ["legs", "torso"] + LEFT_ARM + RIGHT_ARM + ["head", "l_eye", "r_eye", "l_lid",
                                                   "r_lid", "mouth"]


def cartoon():
    models = [torso(), head(), eye("l_eye", -13), eye("r_eye", 13), lid("l_lid", -13),
              lid("r_lid", 13), mouth()]
    for side in ("l", "r"):
        models += [upper_arm(side), forearm(side), hand(side)]
    models.append(legs())
    behind = LEFT_ARM + [m for m in MODELS if m not in LEFT_ARM]
    points = [("chest", "torso", "chest", ["turn"]), ("crown", "head", "crown", ["turn"]),
              ("nose", "head", "nose", []), ("l_pupil", "l_eye", "pupil", []),
              ("r_pupil", "r_eye", "pupil", []), ("l_lid", "l_lid", "lid", ["gaze"]),
              ("r_lid", "r_lid", "lid", ["gaze"]), ("mouth_corner", "mouth", "corner", []),
              ("lower_lip", "mouth", "lip", []), ("l_elbow", "l_upper_arm", "elbow", []),
              ("r_elbow", "r_upper_arm", "elbow", []),
              ("l_hand", "l_hand", "fingertip", []), ("r_hand", "r_hand", "fingertip", []),
              ("l_foot", "legs", "l_foot", []), ("r_foot", "legs", "r_foot", [])]
    tug_points = []
    for name, m, point, locked in points:
        tp = {"name": name, "model": m, "point": point}
        if locked:
            tp["locked"] = locked
        tug_points.append(tp)
    return {
        "format": "scm-scene", "version": 1,
        "factors": factors(),
        "models": models,
        # The left arm goes behind the body as he turns to his side.
        "draw_order": {"models": MODELS,
                       "zones": [{"zone": {"turn": 1}, "models": behind}]},
        "tug_points": tug_points,
    }
