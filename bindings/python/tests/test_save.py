"""DisplayList.save: every option is checked before the file is touched,
and the file is replaced atomically, so a refusal or a failure leaves an
existing file's bytes as they were (issue 30, item 4)."""
import math
import subprocess
import sys

import pytest
from hypothesis import given, settings, strategies as st

import scm
import scm.examples

pytestmark = pytest.mark.skipif(not scm.HAS_CAIRO, reason="built without cairo")

PRECIOUS = b"precious bytes, not an image\n"
KINDS = ("png", "svg", "pdf")
# Each a call save() must refuse, and the exception it must raise.
REFUSALS = [
    (dict(width=0), scm.InvalidArgument),
    (dict(height=0), scm.InvalidArgument),
    (dict(width=-5), scm.InvalidArgument),
    (dict(width=40000), scm.InvalidArgument),
    (dict(width=2**40), ValueError),
    (dict(width=100.5), TypeError),
    (dict(height="100"), TypeError),
    (dict(width=True), TypeError),
    (dict(margin=200), scm.InvalidArgument),
    (dict(margin=-1), scm.InvalidArgument),
    (dict(margin=math.nan), scm.InvalidArgument),
    (dict(margin="8"), TypeError),
    (dict(fit="yes"), TypeError),
    (dict(fit=True, view=(1, 0, 0, 1, 0, 0)), ValueError),
    (dict(view=(1, 0, 0)), ValueError),
    (dict(view="abcdef"), TypeError),
    (dict(background=(1, 1)), ValueError),
    (dict(widht=100), TypeError),   # misspelt: an error, not a 256 x 256 image
    (dict(colour=(1, 1, 1, 1)), TypeError),
]


@pytest.fixture(scope="module")
def picture():
    return scm.File(scm.examples.path("arm")).scene.render()


def _leftovers(folder, keep):
    return sorted(p.name for p in folder.iterdir() if p.name != keep)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("options,error", REFUSALS, ids=[repr(o) for o, _ in REFUSALS])
def test_a_refused_save_leaves_the_file_as_it_was(tmp_path, picture, kind, options, error):
    target = tmp_path / f"precious.{kind}"
    target.write_bytes(PRECIOUS)
    with pytest.raises(error) as refused:
        picture.save(target, **options)
    assert target.read_bytes() == PRECIOUS
    assert _leftovers(tmp_path, target.name) == []  # no temporary file left behind
    option, message = next(iter(options)), str(refused.value)
    # the message names the option (the library says "size 0 x 256")
    assert option in message or (option in ("width", "height") and "size" in message), message


def test_a_misspelt_option_names_itself_and_save(tmp_path, picture):
    with pytest.raises(TypeError, match="widht") as refused:
        picture.save(tmp_path / "x.png", widht=100)
    assert "save" in str(refused.value) and "_options" not in str(refused.value)
    assert not (tmp_path / "x.png").exists()


FULL_DISK = """
import resource, signal, sys
import scm, scm.examples
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a write past the limit fails (EFBIG)
resource.setrlimit(resource.RLIMIT_FSIZE, (200, 200))
try:
    scm.File(scm.examples.path("arm")).scene.render().save(sys.argv[1], width=300, height=300)
except scm.IOFailure as e:
    print("refused:", e)
"""


@pytest.mark.parametrize("kind", KINDS)
def test_a_failed_write_leaves_the_file_as_it_was(tmp_path, kind):
    """A disk that fills up halfway (a file size limit of 200 bytes, in a
    process of its own): the library's refusal, the file untouched."""
    target = tmp_path / f"precious.{kind}"
    target.write_bytes(PRECIOUS)
    run = subprocess.run([sys.executable, "-c", FULL_DISK, str(target)], capture_output=True,
                         text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("refused:") and "precious" in run.stdout, run.stdout
    assert target.read_bytes() == PRECIOUS
    assert _leftovers(tmp_path, target.name) == []


@pytest.mark.parametrize("kind", KINDS)
def test_a_save_replaces_the_file_whole(tmp_path, picture, kind):
    target = tmp_path / f"arm.{kind}"
    target.write_bytes(PRECIOUS)
    picture.save(target, width=64, height=48, background=(1, 1, 1, 1))
    made = target.read_bytes()
    assert made.startswith({"png": b"\x89PNG", "svg": b"<?xml", "pdf": b"%PDF"}[kind])
    assert _leftovers(tmp_path, target.name) == []
    if kind == "png":  # what to_png makes, byte for byte
        assert made == picture.to_png(64, 48, background=(1, 1, 1, 1))


@settings(max_examples=60, deadline=None)
@given(kind=st.sampled_from(KINDS),
       width=st.one_of(st.integers(max_value=0), st.integers(min_value=32769),
                       st.floats(allow_nan=True), st.text(max_size=4), st.none()))
def test_any_bad_width_is_refused_without_touching_the_file(tmp_path_factory, picture, kind,
                                                           width):
    folder = tmp_path_factory.mktemp("save")
    target = folder / f"precious.{kind}"
    target.write_bytes(PRECIOUS)
    with pytest.raises((TypeError, ValueError)):
        picture.save(target, width=width)
    assert target.read_bytes() == PRECIOUS and _leftovers(folder, target.name) == []


def test_to_png_names_a_fractional_size():
    dl = scm.File(scm.examples.path("arm")).scene.render()
    with pytest.raises(TypeError, match=r"width: expected a whole number of pixels .* 100\.5"):
        dl.to_png(100.5, 100)
    with pytest.raises(TypeError, match="height"):
        dl.to_rgba(100, 99.0)


def test_a_view_alone_draws_through_it():
    """view= without fit=False is no longer ignored: fit defaults to
    'unless a view is given'."""
    dl = scm.File(scm.examples.path("arm")).scene.render()
    view = (0.5, 0, 0, 0.5, 10, 20)
    assert dl.to_png(80, 60, view=view) == dl.to_png(80, 60, fit=False, view=view)
    assert dl.to_png(80, 60, view=view) != dl.to_png(80, 60)
