"""Benchmark of ``run-pipeline`` on the bundled example (not a timed test).

Run it as a script: ``python tests/benchmarks/bench_pipeline.py [--repeat N]``. Each repetition
runs the command in a fresh process into an empty data folder (cold: every stage computed,
figures drawn), then again (fully cached), and reports wall-clock seconds and the peak resident
memory of the child processes. Targets (issue 6): cold ≤ 20 s (stretch 5 s), cached ≤ 1 s,
peak memory ≤ 500 MB.

``--force-gait`` (issue 11) times, back to back and ``--repeat`` times each, ``python -c "import
pipeline.cli"``, the fully cached run and ``run-pipeline --force gait`` on one populated folder,
with the gait stage's breakdown from its own files: ``manifest.json`` ``timings.compute_s``,
``gait.json`` ``search.seconds`` and ``slope_map.seconds``; the run minus the gait stage's
compute is the process start, imports, artifact IO and the report.
Medians are printed (the 2-core reference machine is shared: compare runs made back to back).
Target (issue 11): ``--force gait`` ≤ 3 s, stretch ≤ 1 s.

``--startup`` (issue 11, the start-up of ``--force gait``) runs ``run-pipeline --force gait``
``--repeat`` times in a fresh process whose marks are taken from the process's own start
(``/proc/self/stat``): ``pipeline.cli`` imported, ``run_study`` entered, ``pipeline.stages``
imported, ``run_stages`` entered, numba's first cache load done (its target context refreshed:
numba's registries and scipy.linalg), the search at the study slope done, the gait stage
computed, the stages done, the report written, the exit; each with the process CPU seconds,
and the numba cache loads (count, seconds); at the search's end, the number of modules loaded and
whether scipy.linalg and pydantic are among them (1/0: neither is needed there). Medians are
printed. Target (issue 11): the search done ≤ 0.8 s from the process start (stretch 0.6).

With pytest (``pytest tests/benchmarks/bench_pipeline.py -p no:cacheprovider``) the same two runs
are timed with pytest-benchmark.
"""

from __future__ import annotations

import argparse
import json
import math
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

COMMAND = [sys.executable, "-c", "from pipeline.cli import app; app()"]


def run_once(data_dir: Path, *extra: str) -> tuple[float, float]:
    """Run the command once; return (wall seconds, peak RSS MB of this child)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    start = time.perf_counter()
    subprocess.run([*COMMAND, "--data-dir", str(data_dir), "--quiet", *extra], check=True)
    seconds = time.perf_counter() - start
    peak_kb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return seconds, max(peak_kb, before) / 1024.0


def measure(repeat: int) -> list[dict[str, float]]:
    """Cold then cached runs, ``repeat`` times, each into a fresh folder."""
    rows = []
    for _ in range(repeat):
        root = Path(tempfile.mkdtemp(prefix="bench-pipeline-"))
        try:
            cold_s, cold_mb = run_once(root)
            cached_s, _ = run_once(root)
        finally:
            shutil.rmtree(root, ignore_errors=True)
        rows.append({"cold_s": cold_s, "cached_s": cached_s, "peak_mb": cold_mb})
    return rows


def wall_s(*args: str) -> float:
    """Return the wall-clock seconds of one fresh ``python`` process running ``args``."""
    start = time.perf_counter()
    subprocess.run([sys.executable, *args], check=True)
    return time.perf_counter() - start


def gait_breakdown(run_dir: Path) -> dict[str, float]:
    """The gait stage's compute and search seconds and its slope map's job seconds.

    From ``gait/manifest.json`` and ``gait.json``; ``slope_map_jobs_s`` adds up the map's jobs
    (its two directions run side by side with two workers: not a wall time).
    """
    manifest = json.loads((run_dir / "gait" / "manifest.json").read_text(encoding="utf-8"))
    gait = json.loads((run_dir / "gait" / "gait.json").read_text(encoding="utf-8"))
    return {"gait_compute_s": float(manifest["timings"]["compute_s"]),
            "search_s": float(gait["search"]["seconds"]),
            "slope_map_jobs_s": float(gait.get("slope_map", {}).get("seconds", 0.0))}


def measure_force_gait(repeat: int) -> dict[str, float]:
    """Median seconds of the import, the cached run and ``--force gait`` (with its breakdown)."""
    root = Path(tempfile.mkdtemp(prefix="bench-force-gait-"))
    rows: list[dict[str, float]] = []
    try:
        run_once(root)  # populate (cold)
        run_once(root)  # the run-level cache is written by a complete run
        for _ in range(repeat):
            row = {"import_cli_s": wall_s("-c", "import pipeline.cli"),
                   "cached_s": run_once(root)[0], "force_gait_s": run_once(root, "--force",
                                                                            "gait")[0]}
            row |= gait_breakdown(root / "example")
            rows.append(row | {"outside_gait_s": row["force_gait_s"] - row["gait_compute_s"]})
    finally:
        shutil.rmtree(root, ignore_errors=True)
    return {key: statistics.median(r[key] for r in rows) for key in rows[0]}


STARTUP_CHILD = r"""
import functools, importlib.abc, importlib.util, json, math, os, sys, time

def _process_start():
    with open("/proc/self/stat") as f:
        ticks = int(f.read().rsplit(")", 1)[1].split()[19])
    with open("/proc/uptime") as f:
        uptime = float(f.read().split()[0])
    return time.time() - (uptime - ticks / os.sysconf("SC_CLK_TCK"))

T0 = _process_start()
MARKS, LOADS = {}, []

def mark(label):
    MARKS.setdefault(label, (time.time() - T0, time.process_time()))
    if label == "search done":
        MARKS.setdefault("modules loaded at the search's end", (len(sys.modules), math.nan))
        for heavy in ("scipy.linalg", "pydantic"):
            MARKS.setdefault(f"{heavy} loaded then", (float(heavy in sys.modules), math.nan))

def wrapped(fn, before, after):
    @functools.wraps(fn)
    def run(*args, **kwargs):
        if before:
            mark(before)
        try:
            return fn(*args, **kwargs)
        finally:
            mark(after)
    return run

WRAP = {  # module: [(attribute, mark on entry, mark on return)]
    "pipeline.cli": [("run_study", "run_study entered", "run_study returned")],
    "pipeline.study": [("run_stages", "run_stages entered", "stages done"),
                       ("write_report", None, "report written")],
    "pipeline.stages": [("find_limit_cycle", None, "search done"),
                        ("analyse_gait", None, "gait computed")],
}

class Hook(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name not in WRAP and name != "numba.core.caching":
            return None
        sys.meta_path.remove(self)
        try:
            spec = importlib.util.find_spec(name)
        finally:
            sys.meta_path.insert(0, self)
        execute = spec.loader.exec_module
        def exec_module(module):
            execute(module)
            if name == "numba.core.caching":
                load = module.Cache.load_overload
                def timed(cache, *args):
                    start = time.perf_counter()
                    try:
                        return load(cache, *args)
                    finally:
                        LOADS.append(time.perf_counter() - start)
                        mark("numba's first cache load done")
                module.Cache.load_overload = timed
            for attribute, before, after in WRAP.get(name, ()):
                setattr(module, attribute, wrapped(getattr(module, attribute), before, after))
            if name == "pipeline.stages":
                mark("pipeline.stages imported")
            if name == "pipeline.cli":
                mark("pipeline.cli imported")
        spec.loader.exec_module = exec_module
        return spec

sys.meta_path.insert(0, Hook())
out = sys.argv[1]
sys.argv = ["run-pipeline", *sys.argv[2:]]
from pipeline.cli import app
try:
    app()
except SystemExit as stop:
    assert not stop.code, stop.code
mark("exit")
with open(out, "w") as f:
    json.dump({"marks": MARKS, "loads": [len(LOADS), sum(LOADS)]}, f)
"""

STARTUP_ORDER = ("pipeline.cli imported", "run_study entered", "pipeline.stages imported",
                 "run_stages entered", "numba's first cache load done", "search done",
                 "gait computed", "stages done", "report written", "exit",
                 "modules loaded at the search's end", "scipy.linalg loaded then",
                 "pydantic loaded then")


def startup_timeline(repeat: int) -> dict[str, tuple[float, float]]:
    """Median (wall s, process CPU s) from the process start of each mark of ``--force gait``.

    Also ``numba cache loads`` (count, seconds) and ``wall of the command`` (seen from here).
    """
    root = Path(tempfile.mkdtemp(prefix="bench-startup-"))
    runs: list[dict[str, tuple[float, float]]] = []
    try:
        run_once(root)  # populate (cold)
        run_once(root)  # the run-level cache and report.json's rows
        for _ in range(repeat):
            out = root / "marks.json"
            start = time.perf_counter()
            subprocess.run([sys.executable, "-c", STARTUP_CHILD, str(out), "--data-dir",
                            str(root), "--quiet", "--force", "gait"], check=True)
            wall = time.perf_counter() - start
            got = json.loads(out.read_text(encoding="utf-8"))
            row = {k: (float(v[0]), float(v[1])) for k, v in got["marks"].items()}
            row["numba cache loads"] = (float(got["loads"][0]), float(got["loads"][1]))
            runs.append(row | {"wall of the command": (wall, math.nan)})
    finally:
        shutil.rmtree(root, ignore_errors=True)
    keys = [k for k in (*STARTUP_ORDER, "numba cache loads", "wall of the command")
            if all(k in r for r in runs)]
    return {k: (statistics.median(r[k][0] for r in runs), statistics.median(r[k][1] for r in runs))
            for k in keys}


def main() -> None:
    """Print the numbers of each repetition and the best."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--force-gait", action="store_true", help="time --force gait (issue 11)")
    parser.add_argument("--startup", action="store_true",
                        help="the start-up timeline of --force gait (issue 11)")
    args = parser.parse_args()
    if args.startup:
        for label, (wall, cpu) in startup_timeline(args.repeat).items():
            if math.isnan(cpu) and label != "wall of the command":  # a count, not a time
                print(f"{label:<36} {wall:7.0f}")
            else:
                print(f"{label:<36} {wall:7.3f} s   (CPU {cpu:.3f} s)")
        return
    if args.force_gait:
        medians = measure_force_gait(args.repeat)
        print(", ".join(f"{key} {value:.2f}" for key, value in medians.items()))
        return
    rows = measure(args.repeat)
    for i, row in enumerate(rows):
        print(
            f"run {i}: cold {row['cold_s']:.2f} s, cached {row['cached_s']:.2f} s, "
            f"peak RSS {row['peak_mb']:.0f} MB"
        )
    print(
        f"best: cold {min(r['cold_s'] for r in rows):.2f} s, "
        f"cached {min(r['cached_s'] for r in rows):.2f} s, "
        f"peak RSS {max(r['peak_mb'] for r in rows):.0f} MB"
    )


def test_bench_pipeline_cold(benchmark, tmp_path):
    counter = iter(range(1_000_000))
    benchmark.pedantic(lambda: run_once(tmp_path / f"d{next(counter)}"), rounds=2, iterations=1)


def test_bench_pipeline_cached(benchmark, tmp_path):
    run_once(tmp_path)
    benchmark.pedantic(lambda: run_once(tmp_path), rounds=5, iterations=1)


def test_bench_pipeline_force_gait(benchmark, tmp_path):
    run_once(tmp_path)
    benchmark.pedantic(lambda: run_once(tmp_path, "--force", "gait"), rounds=3, iterations=1)
    benchmark.extra_info.update(gait_breakdown(tmp_path / "example"))


def test_bench_force_gait_startup_timeline(benchmark):
    timeline = benchmark.pedantic(lambda: startup_timeline(3), rounds=1, iterations=1)
    benchmark.extra_info.update({label: wall for label, (wall, _) in timeline.items()})
    assert timeline["search done"][0] < timeline["exit"][0]


if __name__ == "__main__":
    main()
