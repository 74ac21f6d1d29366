#!/usr/bin/env python3
"""api_seeds.py DIR: writes fuzz_api's seed corpus (tests/fuzz/corpus/api):
inputs that build valid spaces and models, so that the fuzzer and the normal
suite's replay start past the constructors, in every call fuzz_api decodes.
The byte layout is fuzz_api.c's; keep the two in step."""
import os
import sys

OPS = {"weights": 0, "tug": 1, "itug": 2, "move": 3, "ieval": 4, "jacobian": 5,
       "eval": 6, "zone": 7, "vertex": 8, "actual": 9, "discrete": 10, "state": 11}
NAN = 255


def num(v):
    """fuzz_api's number(): byte b is (b - 128) / 16."""
    b = int(round(v * 16 + 128))
    assert 0 <= b <= 253, v
    return b


def complex_(n, simplices):
    """n symbols (2..6), simplices as lists of symbol indices (1..4)."""
    out = [n - 2, len(simplices) - 1]
    for s in simplices:
        out.append(sum(1 << i for i in s))
    return out


def header(factors, n_params, configs, modes, salt=5, discrete=0):
    out = [len(factors) - 1, n_params - 1 + 3 * discrete]
    for n, simplices in factors:
        out += complex_(n, simplices)
    out.append(salt)
    out += [c if c == NAN else num(c) for c in configs[:8]]
    out += modes
    return out


def op(name, factor=0, goal=(0, 0, 0), row_weights=(2, 2, 2), extra=()):
    out = [OPS[name], factor]
    for g, w in zip(goal, row_weights):
        out += [num(g), w]
    return out + list(extra)


def differences(n):
    """Antisymmetric zone differences over n corners, as fuzz_api reads
    them: a diagonal entry is a byte not divisible by 8 (zero), the others
    numbers."""
    out = []
    for i in range(n * n):
        v, w = divmod(i, n)
        out.append(1 if v == w else num((w - v) / 2))
    return out


# option bytes: bit 0 options given, 1 damping, 2 internal SVD, 3 a locked
# factor (bits 5-7 choose it), 4 few iterations and no restarts
DEFAULTS, DAMPED, INTERNAL, LOCK0, LOCK1, FEW = 1, 3, 5, 9, 9 | 32, 17
# after zone data: keep it, or (a multiple of 4) clear it again
KEEP, CLEAR = 1, 0
# discrete values (then one byte an integer, read in every case): the
# zone's own, the default, cleared
ZONE_VALUE, DEFAULT_VALUE, CLEARED = 0, 1, 2
# state setters: a vertex, one simplex's weights, all dense weights, a clone
VERTEX, SIMPLEX, DENSE, CLONE = 0, 1, 2, 3

SEEDS = {
    # one triangle, two parameters (conservative, semi-conservative)
    "triangle.bin": header([(3, [[0, 1, 2]])], 2, [0, 0, 4, 0, 0, 4, 1, 1], [0, 1])
    + op("tug", goal=(2, 1, 0), extra=[0])
    + op("tug", goal=(2.5, 1.5, 0), extra=[DEFAULTS])
    + op("itug", goal=(1, 2, 0), extra=[0])
    + op("ieval") + op("eval") + op("jacobian")
    + op("zone", extra=[1, num(1), num(2), num(3), KEEP])
    + op("itug", goal=(3, 0.5, 0), extra=[INTERNAL])
    + op("weights", extra=[1, 2, 1])
    + op("vertex", goal=(1, 1, 1), extra=[1])
    + op("tug", goal=(1, 1, 0), extra=[FEW])
    + op("actual", goal=(0, 1, 2), extra=[1]) + op("actual", goal=(0, 1, 2), extra=[0])
    + op("actual", goal=(0, -1, 0))
    + op("move", extra=[2, 1]) + op("ieval"),
    # a segment times two triangles sharing an edge; three parameters, one
    # of each mode: tugs and moves cross zones, zone differences
    "two-factors.bin": header([(2, [[0, 1]]), (4, [[0, 1, 2], [1, 2, 3]])], 3,
                              [0, 1, 2, 3, 4, 5, 6, 7], [0, 1, 2], salt=9)
    + op("tug", factor=1, goal=(6, -2, 3), extra=[DEFAULTS])
    + op("itug", factor=1, goal=(-4, 5, 1), extra=[DAMPED])
    + op("move", factor=1, extra=[3, 0]) + op("ieval")
    + op("zone", extra=[2] + differences(6) + [KEEP])
    + op("itug", factor=1, goal=(2, 2, 2), extra=[LOCK0])
    + op("itug", factor=0, goal=(-3, 3, -3), extra=[LOCK1])
    + op("jacobian") + op("eval") + op("ieval")
    + op("move", factor=0, extra=[1, 0]) + op("ieval"),
    # a path a-b-c in each of three factors, one parameter: long tugs
    "chain.bin": header([(3, [[0, 1], [1, 2]])] * 3, 1, [0, 1, 2, 3, 4, 5, 6, 7], [0], salt=3)
    + op("tug", goal=(7, 0, 0), extra=[0])
    + op("tug", goal=(-7, 0, 0), extra=[DAMPED])
    + op("itug", goal=(5, 0, 0), extra=[FEW])
    + op("move", factor=2, extra=[2, 0]) + op("jacobian") + op("eval"),
    # a triangle times a segment, two integers per zone, a semi- and a
    # non-conservative parameter: discrete values set, defaulted and
    # cleared; the state by each setter; zone data set, then cleared
    "discrete.bin": header([(3, [[0, 1, 2]]), (2, [[0, 1]])], 2, [0, 1, 2, 3, 4, 5, 6, 7],
                           [1, 2], salt=7, discrete=2)
    + op("discrete", extra=[ZONE_VALUE, 130, 120])
    + op("discrete", extra=[DEFAULT_VALUE, 128, 129])
    + op("state", extra=[VERTEX, 3]) + op("discrete", extra=[CLEARED, 0, 0])
    + op("state", extra=[SIMPLEX, 0, 1, 2, 1])
    + op("state", extra=[DENSE, 4, 0, 0, 2, 2])
    + op("state", extra=[CLONE])
    + op("zone", extra=[0] + [num(v) for v in (0, 1, 2, 3, 4, 5)] + [CLEAR])
    + op("zone", extra=[1] + differences(6) + [KEEP])
    + op("itug", goal=(3, 1, 0), extra=[DEFAULTS]) + op("ieval"),
    # refusals: a NaN configuration, an unknown mode, a locked factor out
    # of range, weights off the complex, a NaN goal
    "nan.bin": header([(3, [[0, 1], [1, 2]])], 1, [NAN, 0, 0], [3])
    + op("tug", goal=(1, 0, 0), extra=[LOCK1])
    + op("weights", extra=[4, 4, 4])
    + [OPS["tug"], 0, NAN, 2, 0, 2, 0, 2, 0],
}


def main(argv):
    out = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(__file__), "corpus", "api")
    for name, data in SEEDS.items():
        with open(os.path.join(out, name), "wb") as f:
            f.write(bytes(data))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
