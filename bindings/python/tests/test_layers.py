"""The package's modules import downward only, in the order __init__.py
declares (the C pipeline's): each module's imports of the package, read
with ast (at module level and inside functions), name only modules to its
left. Imports under `if TYPE_CHECKING:` are for annotations only and never
run (a type checker takes cycles), so they are left out: that is how a
lower layer names the type a higher layer's convenience returns."""
import ast
import pathlib

import pytest

import scm

PACKAGE = pathlib.Path(scm.__file__).parent

# Lowest first; a module may import only modules before it in this list.
# "_scm_cffi" is the compiled extension; "__init__" the package (scm.Error),
# which the tools above it may import.
ORDER = ["_scm_cffi", "_base", "_core", "_graphic", "_mesh", "_scene", "__init__", "widget",
         "__main__", "svg_import"]


def run_time_nodes(tree):
    """The nodes of tree, less the bodies of `if TYPE_CHECKING:`."""
    todo = [tree]
    while todo:
        node = todo.pop()
        yield node
        for child in ast.iter_child_nodes(node):
            if not (isinstance(child, ast.If) and isinstance(child.test, ast.Name)
                    and child.test.id == "TYPE_CHECKING"):
                todo.append(child)
            else:
                todo.extend(child.orelse)


def package_imports(source, module):
    """(line, imported module) for each import of the package in source."""
    found = []
    for node in run_time_nodes(ast.parse(source)):
        if isinstance(node, ast.ImportFrom):
            if node.level == 0 and (node.module or "").split(".")[0] == "scm":
                parts = (node.module or "").split(".")[1:]
                names = [parts[0]] if parts else [a.name for a in node.names]
            elif node.level == 1:
                names = [node.module.split(".")[0]] if node.module else \
                    [a.name for a in node.names]
            else:
                continue
            found.extend((node.lineno, n) for n in names)
        elif isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                if parts[0] == "scm":
                    found.append((node.lineno, parts[1] if len(parts) > 1 else "__init__"))
    return found


def upward(source, module):
    """The imports in source that go up or sideways against ORDER."""
    rank = ORDER.index(module)
    bad = []
    for line, name in package_imports(source, module):
        # `from . import X` of a package-level name (scm.Error) is the package itself
        target = name if name in ORDER else "__init__"
        if ORDER.index(target) >= rank:
            bad.append(f"{module}.py:{line} imports {name}")
    return bad


@pytest.mark.parametrize("module", [m for m in ORDER if m not in ("_scm_cffi", "__init__")])
def test_module_imports_only_lower_layers(module):
    source = (PACKAGE / f"{module}.py").read_text(encoding="utf-8")
    assert upward(source, module) == []


def test_every_module_has_a_place_in_the_order():
    modules = {p.stem for p in PACKAGE.glob("*.py")}
    assert modules <= set(ORDER), f"not in ORDER: {sorted(modules - set(ORDER))}"


def test_base_imports_nothing_of_the_package_but_the_extension():
    source = (PACKAGE / "_base.py").read_text(encoding="utf-8")
    assert {n for _, n in package_imports(source, "_base")} == {"_scm_cffi"}


@pytest.mark.parametrize("source, found", [
    ("from ._scene import Scene", ["_core.py:1 imports _scene"]),
    ("def f():\n    from ._graphic import DisplayList", ["_core.py:2 imports _graphic"]),
    ("if TYPE_CHECKING:\n    from ._mesh import Mesh", []),
    ("if TYPE_CHECKING:\n    pass\nelse:\n    from ._mesh import Mesh", ["_core.py:4 imports _mesh"]),
    ("if not TYPE_CHECKING:\n    from ._mesh import Mesh", ["_core.py:2 imports _mesh"]),
    ("from . import Error", ["_core.py:1 imports Error"]),
    ("import scm._graphic", ["_core.py:1 imports _graphic"]),
    ("from scm import _core", ["_core.py:1 imports _core"]),
    ("from ._base import Error\nimport numpy", []),
])
def test_the_check_sees_each_kind_of_import(source, found):
    # the check itself: each way of writing an upward import is caught
    assert upward(source, "_core") == found
