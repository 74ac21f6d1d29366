#!/usr/bin/env python3
"""Fails when a source file or benchmark is missing from the docs' tables.

Two tables must be complete, each naming every one of these files:
  - docs/design.md's module table (the first table, "| stage | public
    header | source | test |"), and
  - the README's layout table ("| path | what |").
The files: libscm's own C (src/**/*.c, not src/third_party/, which is
jansson's) and the benchmarks (bench/*.c, bench/*.py). A file counts as
listed when a `backquoted` name in the table is its name, its path from
the repository's root or from src/, or (for a benchmark, which the README
names as a program) its name without the extension.

Usage: check_docs_tables.py [ROOT] (default: this file's repository).
Exit status 0 when both tables are complete, 1 naming each missing file,
2 when a table cannot be found.
"""
import pathlib
import re
import sys


def sources(root):
    """The files the tables must list, as paths from root."""
    found = [p for p in (root / "src").rglob("*.c")
             if "third_party" not in p.relative_to(root / "src").parts]
    found += list((root / "bench").glob("*.c"))
    found += list((root / "bench").glob("*.py"))
    return sorted(p.relative_to(root).as_posix() for p in found)


def table(text, header):
    """The lines of the markdown table whose header row starts with header."""
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if line.startswith(header):
            rows = []
            for row in lines[i:]:
                if not row.startswith("|"):
                    break
                rows.append(row)
            return "\n".join(rows)
    return None


def names(table_text):
    return set(re.findall(r"`([^`]+)`", table_text))


def listed(path, named):
    p = pathlib.PurePosixPath(path)
    candidates = {p.name, path}
    if path.startswith("src/"):
        candidates.add(path[len("src/"):])
    if p.parts[0] == "bench":
        candidates.add(p.stem)
    return bool(candidates & named)


def main(argv):
    root = pathlib.Path(argv[1] if len(argv) > 1 else pathlib.Path(__file__).resolve().parents[1])
    checks = [("docs/design.md", "| stage | public header | source |"),
              ("README.md", "| path | what |")]
    files = sources(root)
    missing_any = False
    for doc, header in checks:
        rows = table((root / doc).read_text(encoding="utf-8"), header)
        if rows is None:
            print(f"{doc}: no table starting with '{header}'", file=sys.stderr)
            return 2
        named = names(rows)
        for path in files:
            if not listed(path, named):
                print(f"{doc}: {path} is missing from the table '{header}'", file=sys.stderr)
                missing_any = True
    if missing_any:
        return 1
    print(f"{len(files)} source files and benchmarks, each in both tables")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
