#!/usr/bin/env python3
"""reach.py TARGET EXPORT.json LIST: does a fuzz target's corpus reach the
functions the target exists for?

EXPORT.json is `llvm-cov export -format=text` of the target's coverage build
after replaying its corpus once; LIST (tests/fuzz/reach/TARGET.txt) names
the functions, one a line ('#' starts a comment). A name with a ':' is a
file's static function ("tug.c:solve"); one without matches a function of
that name in any file. Prints "functions reached k/n" (and the names
missing) and how many of the library's functions in the binary were entered;
exits 1 when a listed function was entered zero times or is not in the
binary at all (a renamed function must be renamed in the list too).

A line "> NAME" in LIST names the function that marks an input as past
the target's first stage (loaded, accepted, built), entered once by each
such input: reach.py prints how many of the inputs reached it, a figure,
not a verdict."""
import json
import os
import sys


def short_name(name):
    """clang names a static function "path/file.c:name": keep "file.c:name"."""
    if ":" in name:
        path, func = name.rsplit(":", 1)
        return os.path.basename(path) + ":" + func
    return name


def counts_by_name(export):
    """Each function's entry count, under its short name and, for a static
    one, its bare name too (summed over files)."""
    counts = {}
    library = entered = 0
    for f in export["data"][0]["functions"]:
        name = short_name(f["name"])
        names = [name]
        if ":" in name:
            names.append(name.split(":", 1)[1])
        for n in names:
            counts[n] = counts.get(n, 0) + f["count"]
        files = f.get("filenames") or [""]
        if "/src/" in files[0] and "/third_party/" not in files[0]:
            library += 1
            entered += f["count"] > 0
    return counts, library, entered


def wanted(path):
    """The listed names, and the name of the first-stage mark (or None)."""
    names = []
    mark = None
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line.startswith(">"):
                mark = line[1:].strip()
            elif line:
                names.append(line)
    return names, mark


def main(argv):
    if len(argv) != 4:
        sys.stderr.write(__doc__)
        return 2
    target, export_path, list_path = argv[1:]
    with open(export_path, encoding="utf-8") as f:
        counts, library, entered = counts_by_name(json.load(f))
    names, mark = wanted(list_path)
    missing = [n for n in names if counts.get(n, 0) == 0]
    absent = [n for n in missing if n not in counts]
    line = "fuzz %-5s functions reached %d/%d" % (target, len(names) - len(missing), len(names))
    if missing:
        line += "; missing: " + ", ".join(n + (" (not in the binary)" if n in absent else "")
                                          for n in missing)
    print(line)
    print("fuzz %-5s library functions entered: %d of the %d in the binary"
          % (target, entered, library))
    if mark:
        print("fuzz %-5s inputs reaching %s: %d of %d"
              % (target, mark, counts.get(mark, 0), counts.get("LLVMFuzzerTestOneInput", 0)))
    return 1 if missing or not names else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
