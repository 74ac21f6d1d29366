"""The importer's limits, and the CPU time and peak memory scm-import-svg
takes to refuse each hostile drawing of hostile_svgs.py (issue 31 item 5:
each under a second and 100 MB). Run by scripts/test, which keeps the
figures; docs/testing.md records them. usage: svg_import_limits.py"""
import os
import pathlib
import subprocess
import sys
import tempfile

import hostile_svgs

ROOT = pathlib.Path(__file__).resolve().parents[2]
IMPORTER = ROOT / "bindings" / "python" / "src" / "scm" / "svg_import.py"
CPU_SECONDS, MEGABYTES = 1.0, 100


# The importer run as its command, reporting its own peak memory as it ends:
# /proc's VmHWM is the process's since exec, where wait4's ru_maxrss would
# count the forking parent's pages too.
RUN = """import runpy, sys
sys.argv = sys.argv[1:]
try:
    runpy.run_path(sys.argv[0], run_name="__main__")
finally:
    with open("/proc/self/status") as f, open(PEAK, "w") as out:
        out.write(next(line for line in f if line.startswith("VmHWM:")))
"""


def refuse(svg, folder):
    """One import of svg: (exit code, CPU seconds, peak MB, its stderr)."""
    out, err, peak = folder / "out.txt", folder / "err.txt", folder / "peak.txt"
    with open(out, "w") as o, open(err, "w") as e:
        proc = subprocess.Popen([sys.executable, "-c", RUN.replace("PEAK", repr(str(peak))),
                                 str(IMPORTER), str(svg), "-o", str(folder / "scene.json")],
                                stdout=o, stderr=e)
        _, status, usage = os.wait4(proc.pid, 0)  # the child's own CPU time
        proc.returncode = os.waitstatus_to_exitcode(status)
    kb = int(peak.read_text().split()[1])
    return (proc.returncode, usage.ru_utime + usage.ru_stime, kb / 1024, err.read_text())


def measure(folder):
    """Every hostile drawing, written to folder and imported."""
    folder = pathlib.Path(folder)
    figures = {}
    for case, make in hostile_svgs.HOSTILE.items():
        svg = folder / (case.replace(" ", "-") + ".svg")
        svg.write_text(make())
        figures[case] = refuse(svg, folder)
    return figures


def main():
    sys.path.insert(0, str(IMPORTER.parent))
    import svg_import
    print("svg-import limits: " + ", ".join(f"{svg_import.OPTION[k]} {v}"
                                            for k, v in svg_import.LIMITS.items()))
    failed = 0
    with tempfile.TemporaryDirectory() as folder:
        for case, (code, cpu, mb, err) in measure(folder).items():
            size = (pathlib.Path(folder) / (case.replace(" ", "-") + ".svg")).stat().st_size
            ok = code == 1 and cpu < CPU_SECONDS and mb < MEGABYTES
            failed += not ok
            print(f"svg-import {case:13s} {size:8d} bytes: exit {code}, {cpu:.2f} s CPU, "
                  f"{mb:.0f} MB{'' if ok else '  TOO MUCH'}: "
                  f"{err.strip().replace(folder + '/', '')[:110]}")
    print(f"svg-import limits: {len(hostile_svgs.HOSTILE) - failed} passed, {failed} failed "
          f"(each refusal under {CPU_SECONDS:g} s CPU and {MEGABYTES} MB)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
