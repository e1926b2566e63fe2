"""Whole-pipeline QA (issue 9): each synthetic case and the real clip through ``run-pipeline``.

Run it as a script, one pipeline at a time: ``python tests/benchmarks/bench_whole_pipeline.py
--seed 0 [--cases human_foot real ...] [--out rows.jsonl]``. Each case of
`keypoints.synthetic.cases` is written as OpenPose JSON and run through the installed
``run-pipeline`` CLI in a subprocess, as a user would (``--fps``, ``--leg-length-m`` where the
case changes the leg); ``real`` is ``/work/shared/real/sports2d_demo4`` unpacked to /tmp/real
at 30 fps. One JSON row per case: exit code, wall seconds, the last output line, traceback or
Python-warning text that leaked, the summary's verdict rows and what of DESIGN §7 is missing.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import time
from pathlib import Path

import keypoints.synthetic as ks
from keypoints.synthetic.cases import CASES, base_spec, case

GAIT_KEYS = ("found", "stable", "fixed_point", "floquet_multipliers", "max_abs_multiplier",
             "step_length_m", "step_period_s", "speed_m_s", "max_friction_ratio",
             "friction_coefficient", "slips", "converged_from", "slope_deg",
             "stable_slope_ranges_deg")
FILES = ("keypoints/tracks.csv", "trajectory/stances.csv", "trajectory/mean.csv",
         "foot/foot.csv", "foot/curvature.csv", "foot/rollover.csv", "foot/fit.json",
         "gait/gait.json", "gait/slope_map.csv", "gait/forces.csv", "gait/steps.csv",
         "report.md")
LEAK = re.compile(r"Traceback|Warning:|warnings\.warn|RuntimeWarning|UserWarning")
REAL = Path("/tmp/real/sports2d_demo4")


def summary_cell(stdout: str, label: str) -> str:
    """Return the summary table's value for ``label`` (first line of it), or ''."""
    for line in stdout.splitlines():
        parts = line.split("│")
        if len(parts) >= 4 and parts[1].strip() == label:
            return parts[2].strip()
    return ""


def missing_files(run: Path) -> list[str]:
    """Return what DESIGN §7 asks of a successful run and ``run`` lacks (files, keys, figures)."""
    missing = [f for f in FILES if not (run / f).exists()]
    if "gait/gait.json" not in missing:
        gait = json.loads((run / "gait/gait.json").read_text())
        missing += [f"gait.json:{k}" for k in GAIT_KEYS if k not in gait]
        missing += [] if gait.get("found") or "reason" in gait else ["gait.json:reason"]
    if "report.md" not in missing:
        figures = re.findall(r"\]\(([^)]+\.png)\)", (run / "report.md").read_text())
        missing += [f for f in figures if not (run / f).exists()]
    return missing


def run_one(name: str, folder: Path, fps: float, leg_m: float | None, data: Path) -> dict:
    """Run one input through ``run-pipeline``; return its row."""
    cmd = ["run-pipeline", str(folder), "--data-dir", str(data), "--fps", str(fps)]
    cmd += ["--leg-length-m", str(leg_m)] if leg_m else []
    start = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False,
                          env={**os.environ, "COLUMNS": "200"})
    seconds = time.perf_counter() - start
    lines = [line.strip() for line in (proc.stdout + proc.stderr).splitlines() if line.strip()]
    return {"case": name, "exit": proc.returncode, "s": round(seconds, 1),
            "last": lines[-1] if lines else "",
            "leaks": [line for line in lines if LEAK.search(line)][:3],
            **{key: summary_cell(proc.stdout, label) for key, label in (
                ("stances", "stances used"), ("plausible", "foot plausible"),
                ("gait", "gait found"), ("stable", "stable"))},
            "missing": missing_files(data / folder.name) if proc.returncode == 0 else []}


def main() -> None:
    """Write one row per case to ``--out`` and print it."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--cases", nargs="+", default=["real", *CASES])
    parser.add_argument("--root", type=Path, default=Path("/tmp/qa"))
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()
    out = args.out or args.root / f"rows_s{args.seed}.jsonl"
    out.parent.mkdir(parents=True, exist_ok=True)
    with out.open("a") as sink:
        for name in args.cases:
            if name == "real":
                folder, fps, leg_m = REAL, 30.0, None
            else:
                spec = case(name, args.seed)
                folder = args.root / "in" / f"{name}_s{args.seed}"
                if not folder.exists():
                    ks.write_openpose(ks.generate(spec), folder)
                fps = spec.fps
                leg_m = (spec.leg_length_m if spec.leg_length_m != base_spec().leg_length_m
                         else None)
            row = run_one(name, folder, fps, leg_m, args.root / "data")
            sink.write(json.dumps(row) + "\n")
            print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
