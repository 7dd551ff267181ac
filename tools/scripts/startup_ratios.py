#!/usr/bin/env python3
"""Start-up of the aerofit program, as ratios to references measured in the
same run (absolute times on these machines vary 2-3x between days).

Usage: python3 tools/scripts/startup_ratios.py [BUILD_DIR] [--runs N]
                                               [--before OTHER_BUILD_DIR]

BUILD_DIR defaults to build (a Release build with aerofit and aerofit_bench).
For each command line: the median over N runs (default 50) of its wall time
and of its CPU time (user + system, from wait4), and both as ratios to a
plain process start (/bin/true) measured the same way, interleaved with the
commands so that the machine's load falls on all alike. With --before, the
same command lines of another build's aerofit (e.g. main's) are interleaved
with them, marked "(before)". Then `aerofit simulate datasets/paper/F1.json`
as a process against the same flight in the library (BUILD_DIR's
aerofit_bench --benchmark_filter=BM_Flight/F1, its real and CPU time), both
whole and less a plain process start. Standard library only; run from the
repository root.
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time


def measure(argv):
    """Wall and CPU seconds of one run of argv (its output discarded)."""
    start = time.perf_counter()
    with open(os.devnull, "wb") as null:
        p = subprocess.Popen(argv, stdout=null, stderr=null)
        _, status, usage = os.wait4(p.pid, 0)
    wall = time.perf_counter() - start
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        sys.exit("startup_ratios.py: %s exited with %d" % (" ".join(argv), p.returncode))
    return wall, usage.ru_utime + usage.ru_stime


def option(args, name, default):
    if name in args:
        i = args.index(name)
        value = args[i + 1]
        del args[i : i + 2]
        return value
    return default


def main():
    args = [a for a in sys.argv[1:]]
    runs = int(option(args, "--runs", 50))
    before = option(args, "--before", None)
    build = args[0] if args else "build"
    bench = os.path.join(build, "tools", "aerofit_bench")
    out = tempfile.mkdtemp(prefix="aerofit_startup_")
    flight_out = os.path.join(out, "F1.flight.json")
    cases = [("/bin/true", ["/bin/true"])]
    builds = [("", build)] + ([(" (before)", before)] if before else [])
    for mark, tree in builds:
        aerofit = os.path.join(tree, "tools", "aerofit")
        cases.append(("aerofit --version" + mark, [aerofit, "--version"]))
        cases.append(("aerofit --help" + mark, [aerofit, "--help"]))
    for mark, tree in builds:
        aerofit = os.path.join(tree, "tools", "aerofit")
        for sub in ["simulate", "static", "import", "reproduce", "fit", "plan", "invariance",
                    "track"]:
            cases.append(("aerofit %s --help%s" % (sub, mark), [aerofit, sub, "--help"]))
    for mark, tree in builds:
        aerofit = os.path.join(tree, "tools", "aerofit")
        cases.append(("aerofit simulate F1" + mark,
                      [aerofit, "simulate", "datasets/paper/F1.json", "--out", flight_out]))
        cases.append(("aerofit simulate F1 --plot" + mark,
                      [aerofit, "simulate", "datasets/paper/F1.json", "--out", flight_out,
                       "--plot", os.path.join(out, "F1.png")]))
    # What `aerofit fit` costs over aerofit-fit alone: the exec from aerofit.
    fit_program = os.path.join(build, "tools", "aerofit-fit")
    if os.path.exists(fit_program):
        cases.append(("aerofit-fit fit --help (directly)", [fit_program, "fit", "--help"]))
    # aerofit-video has every command and links all of OpenCV.
    video = os.path.join(build, "tools", "aerofit-video")
    if os.path.exists(video):
        cases.append(("aerofit-video --version (all of OpenCV)", [video, "--version"]))
    walls = {name: [] for name, _ in cases}
    cpus = {name: [] for name, _ in cases}
    for name, argv in cases:  # warm the page cache
        measure(argv)
    for _ in range(runs):
        for name, argv in cases:
            w, c = measure(argv)
            walls[name].append(w)
            cpus[name].append(c)
    ref_wall = statistics.median(walls["/bin/true"])
    ref_cpu = statistics.median(cpus["/bin/true"])
    print("median of %d runs; ratios to /bin/true (wall %.2f ms, CPU %.2f ms)" %
          (runs, ref_wall * 1e3, ref_cpu * 1e3))
    print("%-44s %9s %7s %9s %7s" % ("command", "wall ms", "ratio", "CPU ms", "ratio"))
    for name, _ in cases:
        w = statistics.median(walls[name])
        c = statistics.median(cpus[name])
        print("%-44s %9.2f %7.1f %9.2f %7.1f" % (name, w * 1e3, w / ref_wall, c * 1e3,
                                                 c / ref_cpu))
    result = subprocess.run(
        [bench, "--benchmark_filter=BM_Flight/F1$", "--benchmark_format=json",
         "--benchmark_repetitions=5", "--benchmark_report_aggregates_only=true"],
        capture_output=True, text=True, check=True)
    flight = {}
    for b in json.loads(result.stdout)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
            flight = {"wall": b["real_time"] * scale, "cpu": b["cpu_time"] * scale}
    print("F1 flight in the library (aerofit_bench BM_Flight/F1, median of 5): "
          "wall %.2f ms, CPU %.2f ms" % (flight["wall"] * 1e3, flight["cpu"] * 1e3))
    for name in walls:
        if name.startswith("aerofit simulate F1") and "--plot" not in name:
            w = statistics.median(walls[name])
            c = statistics.median(cpus[name])
            print("%s as a process over the flight in the library: wall %.2f, CPU %.2f; "
                  "less /bin/true: wall %.2f, CPU %.2f" %
                  (name, w / flight["wall"], c / flight["cpu"], (w - ref_wall) / flight["wall"],
                   (c - ref_cpu) / flight["cpu"]))

if __name__ == "__main__":
    main()
