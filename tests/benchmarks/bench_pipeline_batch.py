"""Benchmark of a batch: trials per minute with 1, 2 and 4 workers (not a timed test).

Run it as a script: ``python tests/benchmarks/bench_pipeline_batch.py [--trials 8]
[--until foot] [--workers 1 2 4]``. It writes ``--trials`` synthetic walkers (3.6 s, 30 fps,
OpenPose JSON, one seed each), then for each worker count runs ``run-pipeline --batch`` in a
fresh process into an empty data folder (cold: every trial computed) and reports the wall time
and trials per minute. ``--until foot`` (the default) leaves out the gait stage (about 20 s a
trial today); ``--until none`` runs everything (``--config``: e.g. a small ``[gait]``
table). Process start-up and imports are included: they are part of what a user waits for.

With pytest (``pytest tests/benchmarks/bench_pipeline_batch.py -p no:cacheprovider``) one cold
batch of 4 trials per worker count is timed with pytest-benchmark.

``--ankles`` instead runs test_pl_batch's sheet with all eight OpenPose seeds (0-7, 2.4 s; seed 3
with a 0.9 m leg) and both TRC walkers, and prints each trial's fitted ankle height against the
truth; ``test_ankle_heights_of_eight_seeds`` asserts them within test_pl_batch's 8 mm (that test
keeps seeds 1, 3 and 5, the farthest: measured +1.5, +3.0, +2.5, +3.7, +4.8, +5.3, +4.0, +5.0 mm
for seeds 0-7, +0.4 mm for the TRC walkers).
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

COMMAND = [sys.executable, "-c", "from pipeline.cli import app; app()"]


def write_trials(root: Path, count: int) -> Path:
    """Write ``count`` synthetic walkers and their sheet; return the sheet."""
    from keypoints.synthetic import SequenceSpec, generate, write_openpose

    lines = ["path,name,fps"]
    for seed in range(count):
        write_openpose(generate(SequenceSpec(duration_s=3.6, seed=seed)), root / f"walk{seed}")
        lines.append(f"walk{seed},walk{seed},30")
    sheet = root / "trials.csv"
    sheet.write_text("\n".join(lines) + "\n")
    return sheet


def run_batch(sheet: Path, data_dir: Path, workers: int, until: str | None,
              config: str | None = None) -> tuple[float, float]:
    """Run one cold batch in a fresh process; return its wall and CPU seconds (all processes)."""
    extra = ([] if until is None else ["--until", until]) + ([] if config is None else
                                                            ["--config", config])
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run([*COMMAND, "--batch", str(sheet), "--data-dir", str(data_dir), "--quiet",
                    "--workers", str(workers), *extra], check=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    return wall, cpu


def measure(trials: int, workers: list[int], until: str | None, config: str | None = None
            ) -> list[dict[str, float]]:
    """Trials per minute for each worker count (fresh data folder each)."""
    root = Path(tempfile.mkdtemp(prefix="bench-batch-"))
    try:
        sheet = write_trials(root, trials)
        rows = []
        for count in workers:
            seconds, cpu_s = run_batch(sheet, root / f"data{count}", count, until, config)
            rows.append({"workers": count, "seconds": seconds, "cpu_s": cpu_s,
                         "trials_per_minute": 60.0 * trials / seconds})
        return rows
    finally:
        shutil.rmtree(root, ignore_errors=True)


def _batch_test_module():
    """tests/pipeline/test_pl_batch.py as a module (its trial writer)."""
    spec = importlib.util.spec_from_file_location(
        "pl_batch_trials", Path(__file__).parents[1] / "pipeline" / "test_pl_batch.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def ankle_errors(root: Path) -> dict[str, float]:
    """Fitted minus true ankle height (m) of test_pl_batch's trials with seeds 0-7, serial."""
    import pandas as pd

    lines = _batch_test_module().write_batch_trials(root, tuple(range(8)))
    (root / "trials.csv").write_text("\n".join(lines) + "\n")
    run_batch(root / "trials.csv", root / "data", 1, "foot")
    table = pd.read_csv(root / "data" / "batch.csv", keep_default_na=False)
    good = table[table["error"] == ""]
    truth = {"lab_a": 0.08, "lab_b": 0.08, "walk3": 0.1 * 0.9 / 0.98}
    return {name: float(h) - truth.get(name, 0.1)
            for name, h in zip(good["name"], good["ankle_height_m"], strict=True)}


def test_ankle_heights_of_eight_seeds(tmp_path: Path) -> None:
    """Every working trial's ankle within 8 mm of the truth (test_pl_batch's reasoning)."""
    errors = ankle_errors(tmp_path)
    assert len(errors) == 10
    assert max(abs(e) for e in errors.values()) <= 8e-3, errors


def main() -> None:
    """Print seconds and trials per minute per worker count."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=8)
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2, 4])
    parser.add_argument("--until", default="foot", help="a stage, or 'none' for all")
    parser.add_argument("--config", default=None, help="a TOML config for every trial")
    parser.add_argument("--ankles", action="store_true", help="the eight seeds' ankle heights")
    args = parser.parse_args()
    if args.ankles:
        with tempfile.TemporaryDirectory(prefix="bench-batch-") as root:
            for name, error in ankle_errors(Path(root)).items():
                print(f"{name}: ankle {1e3 * error:+.1f} mm from the truth")
        return
    until = None if args.until == "none" else args.until
    for row in measure(args.trials, args.workers, until, args.config):
        print(f"{row['workers']} worker(s): {row['seconds']:.1f} s wall, {row['cpu_s']:.1f} s "
              f"CPU, {row['trials_per_minute']:.1f} trials/min ({args.trials} trials, until "
              f"{args.until}; load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs)")


@pytest.mark.parametrize("workers", [1, 2, 4])
def test_batch_throughput(benchmark, tmp_path: Path, workers: int) -> None:
    sheet = write_trials(tmp_path, 4)
    counter = iter(range(1000))
    benchmark.pedantic(lambda: run_batch(sheet, tmp_path / f"d{next(counter)}", workers, "foot"),
                       rounds=1, iterations=1)


if __name__ == "__main__":
    main()
