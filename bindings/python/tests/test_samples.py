"""The sample scenes do what docs/gallery.md says they do."""
import numpy as np
import pytest

import scm
from conftest import EXAMPLES

pytestmark = pytest.mark.skipif(not scm.HAS_JSON, reason="built without scene files")
SAMPLES = ["fern", "beach", "trapeze", "cartoon", "bounce", "arm", "wheel", "walker", "s1xs2"]


def scene(name):
    return scm.File(EXAMPLES / f"{name}.json").scene


def weights(sc, factor):
    return dict(zip(sc.factor_complex(factor).symbols, sc.factor(factor)[1]))


@pytest.mark.parametrize("name", SAMPLES)
def test_every_reachable_state_draws(name):
    """Random states of every factor: the picture is finite and not empty."""
    rng = np.random.default_rng(7)
    sc = scene(name)
    for _ in range(20):
        for f in sc.factors:
            c = sc.factor_complex(f)
            simplex = c.simplices[rng.integers(len(c.simplices))]
            w = np.zeros(len(c.symbols))
            w[[c.symbols.index(s) for s in simplex]] = rng.dirichlet(np.ones(len(simplex)))
            sc.set_factor_weights(f, w)
        dl = sc.render()
        assert len(dl) > 0 and np.all(np.isfinite(dl.bounds))


@pytest.mark.parametrize("name", SAMPLES)
def test_every_tug_point_can_be_dragged(name):
    sc = scene(name)
    for p in sc.tug_points:
        start = sc.tug_point_position(p)
        report = sc.tug(p, start + [6.0, -4.0])
        assert report.stop in ("converged", "stalled")
        assert report.residual_after <= report.residual_before + 1e-9


def test_fern_is_a_kite_of_twenty_one_drawings():
    sc = scene("fern")
    c = sc.factor_complex("growth")
    assert len(c.symbols) == 21 and len(sc.model("fern").vertices) == 21
    sizes = [len(s) for s in c.simplices]
    assert sizes.count(2) == 4 and sizes.count(3) == len(sizes) - 4  # a tail, then triangles
    # Dragging the tip up from the seed grows it out of the tail into the body.
    assert weights(sc, "growth")["seed"] == 1
    start = sc.tug_point_position("tip")
    for k in range(1, 31):
        sc.tug("tip", start + np.array([40.0, -170.0]) * k / 30)
    w = weights(sc, "growth")
    assert sum(v for s, v in w.items() if s.startswith("u")) == pytest.approx(1)
    assert np.allclose(sc.tug_point_position("tip"), start + [40, -170], atol=1e-6)


def test_beach_factors_and_their_ties():
    sc = scene("beach")
    shapes = sorted((len(sc.factor_complex(f).symbols), len(sc.factor_complex(f).simplices))
                    for f in sc.factors)
    assert shapes == [(2, 1), (3, 1), (3, 2), (3, 2), (4, 3)]  # chains of 2, 3, 3, 4; a triangle
    # Pulling the castle's shadow round moves the sun.
    before = weights(sc, "sun")
    shadow = sc.tug_point_position("shadow")
    for k in range(1, 11):
        sc.tug("shadow", shadow + np.array([-120.0, 0.0]) * k / 10)
    assert weights(sc, "sun") != before
    # The waves run on their clock while the user tugs the sun.
    waves = weights(sc, "waves")
    sun = sc.tug_point_position("sun")
    for k in range(10):
        sc.request_tug("sun", sun + [3.0 * k, 0])
        sc.step(1 / 15)
    assert weights(sc, "waves") != waves


def test_trapeze_has_forty_drawings_and_swings():
    sc = scene("trapeze")
    guy = sc.model("guy")
    assert len(guy.vertices) == 40
    names = guy.param_names
    red = guy.vertices[:, names.index("mouth.fill.0")]  # the mouth's red channel
    assert set(np.round(red, 3)) == {0.1, 0.8}  # an open red mouth in some drawings
    sweat = guy.vertices[:, names.index("sweat0.opacity")]
    assert 0 < sweat.sum() < len(sweat)  # sweat in some drawings, not all
    feet = sc.mass(0)[0].copy()
    sc.set_placement("trapeze", 200, 80)  # the bar moves: he swings after it
    for _ in range(30):
        sc.step(1 / 30)
    assert np.linalg.norm(sc.mass(0)[0] - feet) > 10


def test_ball_and_block_bounce_and_squash():
    sc = scene("bounce")
    seen = {"ball_shape": set(), "block_shape": set()}
    for _ in range(240):
        sc.step(1 / 60)
        for f in seen:
            w = weights(sc, f)
            seen[f].add("squash" if w["squash"] > 0.3 else "stretch" if w["stretch"] > 0.3
                        else "neutral")
        for m in ("ball", "block"):
            assert sc.placement(m)[1] <= 300 - 30 + 1e-9  # never through the sand
    assert seen["ball_shape"] >= {"squash", "stretch"}
    assert seen["block_shape"] >= {"squash", "stretch"}
