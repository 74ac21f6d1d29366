"""The sample scenes that ship with the package, so that the tutorial and
notebooks work outside the repository:

    import scm, scm.examples
    arm = scm.File(scm.examples.path("arm"))

names() lists them; path(name) is the scene file's path (name with or
without ".json")."""
import pathlib
from typing import List

_HERE = pathlib.Path(__file__).resolve().parent


def names() -> List[str]:
    """The sample scenes' names, sorted."""
    return sorted(p.stem for p in _HERE.glob("*.json"))


def path(name: str) -> pathlib.Path:
    """The path of the sample scene `name` ("arm" or "arm.json")."""
    stem = name[:-5] if name.endswith(".json") else name
    found = _HERE / f"{stem}.json"
    if not found.is_file():
        raise KeyError(f"no sample scene named {name!r}; there are {names()}")
    return found
