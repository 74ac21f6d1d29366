"""The beach (paper sections 2.5 and 4): five factors -- the sun (a chain
of three: east, noon, west), the tide (two: low, high), the castle (three:
heap, keep, towers), the waves (four, driven back and forth by a clock) and
the weather (a triangle: clear, hazy, cloudy) -- shared by six models. The
sun, its reflection on the water and the castle's shadow depend on each
other through the factors they share, and each can be dragged: pull the
shadow round and the sun moves, pull the glint down and the tide comes in.
make_scenes.py writes it to beach.json."""
import math

from drawing import INK, ellipse, model

SUN = ["east", "noon", "west"]
TIDE = ["low", "high"]
CASTLE = ["heap", "keep", "towers"]
WAVES = ["w0", "w1", "w2", "w3"]
WEATHER = ["clear", "hazy", "cloudy"]
HORIZON = 140
CASTLE_AT = (340, 282)  # the castle's foot


def chain(name, symbols, state):
    return {"name": name, "symbols": symbols,
            "simplices": [[a, b] for a, b in zip(symbols, symbols[1:])], "state": {state: 1}}


def mix(a, b, f):
    return [x + (y - x) * f for x, y in zip(a, b)]


def sun_at(symbol):
    """(x, y, height 0 .. 1) of the sun."""
    k = SUN.index(symbol)
    return ((60, 118, 0.0), (240, 38, 1.0), (420, 118, 0.0))[k]


def shore(tide):
    return 196 if tide == "low" else 226


def cloud(cx, cy, s):
    """A cloud: three bumps on a flat base, as cubics."""
    return [(cx - 40 * s, cy), (cx - 44 * s, cy - 18 * s), (cx - 18 * s, cy - 26 * s),
            (cx - 8 * s, cy - 16 * s), (cx, cy - 34 * s), (cx + 30 * s, cy - 30 * s),
            (cx + 28 * s, cy - 14 * s), (cx + 46 * s, cy - 16 * s), (cx + 50 * s, cy),
            (cx + 40 * s, cy)]


def sky():
    def pose(v):
        x, y, h = sun_at(v["sun"])
        w = WEATHER.index(v["weather"]) / 2
        colour = mix(mix([0.98, 0.72, 0.5, 1], [0.55, 0.78, 0.96, 1], h), [0.7, 0.73, 0.78, 1],
                     w * 0.8)
        drift = 60 * (1 - w)  # clouds come in from the right with the weather
        return {"paths": {"sky": [(-20, -20), (520, -20), (520, HORIZON + 1), (-20, HORIZON + 1)],
                          "cloud0": cloud(150 + drift, 70, 0.9),
                          "cloud1": cloud(360 + drift, 45, 0.7)},
                "paint": {"sky": {"fill": colour},
                          "cloud0": {"opacity": round(0.15 + 0.85 * w, 6)},
                          "cloud1": {"opacity": round(0.1 * (w > 0) + 0.9 * w, 6)}}}
    cloud_paint = {"fill": [1, 1, 1, 1], "stroke": [0.75, 0.78, 0.82, 1], "width": 1.5}
    return model("sky", [("sun", SUN), ("weather", WEATHER)], pose,
                 paths=[("sky", "M L L L Z", "root", {"fill": [0.55, 0.78, 0.96, 1]}),
                        ("cloud0", "M C C C Z", "root", cloud_paint),
                        ("cloud1", "M C C C Z", "root", cloud_paint)],
                 tug_points=[{"name": "cloud", "path": 1, "point": 4}])


def sun():
    def pose(v):
        x, y, h = sun_at(v["sun"])
        w = WEATHER.index(v["weather"]) / 2
        r = 20 - 4 * h
        return {"frames": {"at": [x, y]},
                "paths": {"disc": ellipse(0, 0, r, r)[1]},
                "paint": {"disc": {"fill": mix([1, 0.5, 0.2, 1], [1, 0.92, 0.35, 1], h),
                                   "opacity": round(1 - 0.55 * w, 6)}}}
    return model("sun", [("sun", SUN), ("weather", WEATHER)], pose,
                 frames=[("at", "root", "translate")],
                 paths=[("disc", "M C C C C Z", "at", {"fill": [1, 0.9, 0.3, 1]})],
                 tug_points=[{"name": "sun", "frame": "at"}])


def sea():
    def pose(v):
        y0 = shore(v["tide"])
        phase = WAVES.index(v["waves"]) * math.pi / 3
        crest = [(x, y0 + 5 * math.sin(x / 38 + phase) + 2 * math.sin(x / 17 - phase))
                 for x in range(-20, 521, 60)]
        water = [(-20, HORIZON), (520, HORIZON)] + crest[::-1]
        foam = crest
        wet = [(x, y + 3) for x, y in crest] + [(x, y + 16) for x, y in crest[::-1]]
        return {"paths": {"sand": [(-20, HORIZON), (520, HORIZON), (520, 340), (-20, 340)],
                          "wet": wet, "water": water, "foam": foam}}
    n = len(range(-20, 521, 60))
    return model("sea", [("tide", TIDE), ("waves", WAVES)], pose,
                 paths=[("sand", "M L L L Z", "root", {"fill": [0.95, 0.86, 0.62, 1]}),
                        ("wet", "M" + " L" * (2 * n - 1) + " Z", "root",
                         {"fill": [0.82, 0.72, 0.5, 1]}),
                        ("water", "M" + " L" * (n + 1) + " Z", "root",
                         {"fill": [0.2, 0.5, 0.72, 1], "join": "round"}),
                        ("foam", "M" + " L" * (n - 1), "root",
                         {"stroke": [1, 1, 1, 0.9], "width": 3, "join": "round",
                          "cap": "round"})],
                 tug_points=[{"name": "tide", "path": 3, "point": n // 2}])


def reflection():
    def pose(v):
        x, y, h = sun_at(v["sun"])
        bottom = shore(v["tide"]) - 6
        top = HORIZON + 2
        width = 6 + 16 * (1 - h)
        return {"paths": {"glitter": [(x - 3, top), (x + 3, top), (x + width, bottom),
                                      (x, bottom + 3), (x - width, bottom)]},
                "paint": {"glitter": {"fill": mix([1, 0.6, 0.3, 0.8], [1, 1, 0.8, 0.8], h)}}}
    return model("reflection", [("sun", SUN), ("tide", TIDE)], pose,
                 paths=[("glitter", "M L L L L Z", "root", {"fill": [1, 1, 0.8, 0.8]})],
                 tug_points=[{"name": "glint", "path": 0, "point": 3}])


def castle():
    def pose(v):
        k = CASTLE.index(v["castle"])
        x, y = CASTLE_AT
        keep = (0, 28, 44)[k]     # the keep's height (0: not built yet)
        side = (0, 0, 30)[k]      # the side towers'
        paths = {"mound": [(x - 46, y), (x - 40, y - 16), (x + 40, y - 16), (x + 46, y)]}
        for name, cx, half, high in (("keep", x, 16, keep), ("left", x - 30, 9, side),
                                     ("right", x + 30, 9, side)):
            top = y - 14 - high
            notch = 5 if high > 0 else 0
            paths[name] = [(cx - half, y - 14), (cx - half, top - notch), (cx - half / 3, top - notch),
                           (cx - half / 3, top), (cx + half / 3, top), (cx + half / 3, top - notch),
                           (cx + half, top - notch), (cx + half, y - 14)]
        tip = y - 14 - keep - 5
        paths["flag"] = [(x, tip), (x, tip - 14), (x + 12, tip - 10), (x, tip - 6)]
        return {"paths": paths, "paint": {"flag": {"opacity": 1.0 if k == 2 else 0.0}}}
    sand = {"fill": [0.9, 0.76, 0.45, 1], "stroke": [0.55, 0.42, 0.2, 1], "width": 1.5,
            "join": "round"}
    return model("castle", [("castle", CASTLE)], pose,
                 paths=[("mound", "M C Z", "root", sand),
                        ("left", "M L L L L L L L Z", "root", sand),
                        ("right", "M L L L L L L L Z", "root", sand),
                        ("keep", "M L L L L L L L Z", "root", sand),
                        ("flag", "M L L L", "root",
                         {"fill": [0.9, 0.2, 0.2, 1], "stroke": INK, "width": 1})],
                 tug_points=[{"name": "castle", "path": 3, "point": 3}])


def shadow():
    def pose(v):
        sx, sy, h = sun_at(v["sun"])
        k = CASTLE.index(v["castle"])
        x, y = CASTLE_AT
        height = (16, 48, 64)[k]
        away = 1 if x > sx else -1      # away from the sun
        lean = (x - sx) / 300           # and more to the side the lower it is
        length = height * (0.6 + 2.2 * (1 - h))
        tip = (x + away * length * 0.9 + lean * 20, y + 14 + length * 0.25)
        return {"paths": {"shadow": [(x - 40, y), (x + 40, y), (tip[0] + 18, tip[1]),
                                     tip, (tip[0] - 18, tip[1])]}}
    return model("shadow", [("sun", SUN), ("castle", CASTLE)], pose,
                 paths=[("shadow", "M L L L L Z", "root",
                         {"fill": [0.35, 0.3, 0.25, 0.35], "join": "round"})],
                 tug_points=[{"name": "shadow", "path": 0, "point": 3}])


def beach():
    return {
        "format": "scm-scene", "version": 1,
        "factors": [chain("sun", SUN, "noon"), chain("tide", TIDE, "low"),
                    chain("castle", CASTLE, "keep"), chain("waves", WAVES, "w0"),
                    {"name": "weather", "symbols": WEATHER,
                     "simplices": [WEATHER], "state": {"clear": 1}}],
        "models": [sky(), sun(), sea(), reflection(), shadow(), castle()],
        "tug_points": [{"name": "sun", "model": "sun", "point": "sun", "locked": ["weather"]},
                       {"name": "cloud", "model": "sky", "point": "cloud",
                        "locked": ["sun"]},
                       {"name": "glint", "model": "reflection", "point": "glint"},
                       {"name": "shadow", "model": "shadow", "point": "shadow"},
                       {"name": "castle", "model": "castle", "point": "castle"},
                       {"name": "tide", "model": "sea", "point": "tide", "locked": ["waves"]}],
        "behaviors": [{"kind": "oscillator", "name": "waves", "factor": "waves", "period": 3}],
    }
