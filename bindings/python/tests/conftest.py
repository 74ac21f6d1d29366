"""Fixtures of the Python bindings' tests: the paper's S1 x S2 and the
repository's example scenes."""
import pathlib

import numpy as np
import pytest

import scm

ROOT = pathlib.Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples"

# S1 spreads the point along x, S2 lifts it along y, corner (r, w) aside.
S1XS2_VERTICES = np.array([[0, 0], [0, 1], [0, 2], [1, 0], [1, 1], [1, 2],
                           [2, 0], [2, 1], [2, 2], [3, 0], [3, 1], [4.5, 3]], dtype=float)


def make_s1xs2():
    s1 = scm.Complex(["o", "p", "q", "r"], [["o", "p", "q"], ["q", "r"]])
    s2 = scm.Complex(["u", "v", "w"], [["u", "v"], ["v", "w"]])
    space = scm.Space([s1, s2], names=["S1", "S2"])
    model = scm.Model(space, ["x", "y"])
    model.vertices = S1XS2_VERTICES
    return space, model


@pytest.fixture
def s1xs2():
    return make_s1xs2()
