#!/usr/bin/env python3
"""Start-up of the amesh CLI beside Gmsh and meshio on the same small file (issue 14.2).

usage: bench/bench_startup.py [AMESH] [RUNS]   (default build/release/cli/amesh, else build/dev; 30 runs)
Prints the median and minimum wall time of each command (a fresh process each run).
"""
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time


def wall(cmd, runs):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
        times.append(time.perf_counter() - start)
    return statistics.median(times) * 1000, min(times) * 1000


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    amesh = sys.argv[1] if len(sys.argv) > 1 else next(
        (p for p in (os.path.join(root, "build", b, "cli", "amesh") for b in ("release", "dev")) if os.path.exists(p)), None)
    runs = int(sys.argv[2]) if len(sys.argv) > 2 else 30
    if not amesh:
        raise SystemExit("bench_startup: no amesh built (build/release or build/dev)")
    with tempfile.TemporaryDirectory() as d:
        small = os.path.join(d, "small.msh")
        subprocess.run([amesh, "generate", "square", "--n", "4", "-o", small, "--quiet"], check=True)
        vtu = os.path.join(d, "small.vtu")
        subprocess.run([amesh, "convert", small, vtu, "--quiet"], check=True)
        rows = [("amesh formats", [amesh, "formats"]), ("amesh info small.msh", [amesh, "info", small]),
                ("amesh info small.vtu (VTK plugin)", [amesh, "info", vtu])]
        if shutil.which("gmsh"):
            rows.append(("gmsh -info small.msh", ["gmsh", "-info", small]))
        if shutil.which("meshio"):
            rows.append(("meshio info small.msh", ["meshio", "info", small]))
        rows.append(("/bin/true (process start)", ["/bin/true"]))
        print(f"{'command':40} {'median ms':>10} {'min ms':>8}   ({runs} runs each)")
        for name, cmd in rows:
            median, low = wall(cmd, runs if "amesh" in name or "true" in name else max(5, runs // 3))
            print(f"{name:40} {median:10.1f} {low:8.1f}")


if __name__ == "__main__":
    main()
