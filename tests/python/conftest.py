"""Shared fixtures: where the build put the scm tool and the examples."""
import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def scm_tool():
    tool = pathlib.Path(os.environ.get("SCM_TOOL", ROOT / "build" / "src" / "cli" / "scm"))
    if not tool.exists():
        pytest.fail(f"the scm tool is not built at {tool} (run scripts/bootstrap)")
    return str(tool)


@pytest.fixture(scope="session")
def examples():
    return ROOT / "examples"
