"""Stress table (issue 9): the stress cases × seeds through ``run-pipeline --until foot``.

Run it as a script: ``python tests/benchmarks/bench_stress.py [--seeds 0 1 2 3] [--cases ...]``.
Each case is written as OpenPose JSON (`keypoints.synthetic.cases`), run through the CLI in
process (``--fps`` and ``--leg-length-m`` of the case, as a user who knows the camera and the
subject would give them) and compared with its truth. One row per case and seed:

- ``L t/f/m/e``, ``R t/f/m/e``: complete stances true / found / found matching a true one (same
  leg, both events within 0.1 s) / found matching a real stance that the truth leaves out as
  incomplete (its trailing foot outside the picture at an event: not invented) per leg;
- ``hs``, ``to``: the largest |heel-strike| and |toe-off| error in frames over matched stances;
- ``h mm``: stance ankle height RMS against the truth;
- ``foot mm``: the fitted foot's length / ankle height (truth in the header line);
- ``heel/toe end mm``: how far the fitted foot's heel and toe x pass the true ones (+: longer);
- ``plausible``: the verdict and its ``confidence`` (good / uncertain / poor), then the exit
  code and the one-line error or the warnings' heads.

Issue 9's targets: every complete stance found and none invented, events within one frame,
heights ≤ 2 mm at 1.5–2 px (≤ 4 mm at 3 px).

``--fuzz N --seed S``: N sequences drawn at random (`keypoints.synthetic.fuzz.fuzz_spec`,
seeds S … S + N − 1; one seed reproduces one sequence), each row with its drawn conditions,
the profile RMS (mm, `compare_foot`), the leg angle RMS (°) and the mean path RMS (mm), then
the rows again worst first, classified (`classify`): a foot said good far off, a plausible
one far off, a traceback,
an exit 2, stances missed or invented, heights over 4 mm, an implausible foot far off; and
the table of ``confidence`` against far off / within (`confidence_table`). ``--keep DIR``
writes the sequences and their runs there and keeps them (to judge a verdict offline).
``--full K`` also runs the first K draws through the whole pipeline (`run_full`: the gait
stage, the report; ``--strict`` adds the CLI's ``--strict``), one JSON line each: exit code,
traceback or error, the foot verdict, the gait found or its reason.

``--attribute DIR``: on such a kept campaign, per draw the stance quantities against the truth
(heights, leg-angle bias over the stances and its scatter, scale error, events, mean path, the
perspective's predicted lean) and the foot's length and profile errors, then each quantity's
and condition's Spearman correlation with the foot's errors (`stress_attribution`).
``--rejudge DIR``: on such a kept campaign, each stored foot judged again by the current
``confidence`` code, stored → new level against far off / within (`stress_attribution.rejudge`).
"""

from __future__ import annotations

import argparse
import json
import math
import tempfile
from pathlib import Path

import numpy as np
from typer.testing import CliRunner

import keypoints as kp
import keypoints.synthetic as ks
from footdesign import FootFit
from keypoints.synthetic.cases import case
from keypoints.synthetic.compare import compare, compare_foot, event_errors, height_rms_m
from keypoints.synthetic.fuzz import fuzz_spec
from keypoints.synthetic.true_stances import complete_forward_stances
from keypoints.synthetic.truth import StanceTruth
from pipeline.cli import app

STRESS_CASES = ("fps_24", "fps_25", "far", "close", "entering_leaving", "shake", "slow", "fast",
                "short_walker", "blurred_feet", "frame_step_2", "long", "turning", "turning_depth",
                "mediapipe_no_small_toe", "no_heel", "ankles_only", "low_res", "uhd_4k",
                "barrel", "second_walker", "crossing", "long_stride", "shuffle",
                "limp", "frames_missing", "unpadded_names", "treadmill",
                "coco_18", "normalised_01", "normalised_pm1", "detector_feet", "oblique_25",
                "high_camera", "fps_15", "fps_15_doubled", "stutter", "ghost_leg", "panning",
                "panning_lag", "ramp",
                "correlated_30", "correlated_60", "correlated_slow", "prosthetic",
                "running_shoe", "flat_foot", "child", "heavy_heel_strike", "toe_walking",
                "far_leg_doubt", "held_points", "renamed")
ROUND_4 = STRESS_CASES[-25:-12]
ROUND_5 = STRESS_CASES[-12:]


def _matches(stance: kp.Stance, true: list[tuple[float, float]]) -> bool:
    """Whether a found stance has both events within 0.1 s of one of ``true``."""
    return any(abs(stance.t_s[0] - t0) <= 0.1 and abs(stance.t_s[-1] - t1) <= 0.1
               for t0, t1 in true)


def per_leg(traj: kp.StanceTrajectories | None, truth: ks.Truth,
            edge: list[StanceTruth] | None = None) -> dict[str, tuple[int, ...]]:
    """Per leg: (true, found, matched) complete stances (events within 0.1 s).

    With ``edge`` (forward stances inside the recording that the truth leaves out as
    incomplete: cut by the picture's border, or an event hidden), a fourth count: found
    stances matching one of those, real stances and not invented ones.
    """
    out: dict[str, tuple[int, ...]] = {}
    for leg in ("L", "R"):
        true = [(t0, t1) for lg, t0, t1 in truth.stances if lg == leg]
        found = [s for s in (traj.stances if traj else []) if s.leg == leg]
        matched = sum(_matches(s, true) for s in found)
        out[leg] = (len(true), len(found), matched)
        if edge is not None:
            near = [(e.heel_strike_s, e.toe_off_s) for e in edge if e.leg == leg]
            out[leg] += (sum(not _matches(s, true) and _matches(s, near) for s in found),)
    return out


def edge_stances(spec: ks.SequenceSpec, truth: ks.Truth) -> list[StanceTruth]:
    """Forward stances inside the recording's margins that the truth does not count."""
    gait = truth.gait
    assert gait is not None  # a generated truth keeps its gait
    t = np.arange(int(round(spec.length_s() * spec.fps))) / spec.fps
    inside = complete_forward_stances(spec, gait, truth.clock_s, truth.phase_s, t)
    kept = {(e.leg, e.heel_strike_s) for e in truth.events}
    return [e for e in inside if (e.leg, e.heel_strike_s) not in kept]


def run_case(root: Path, name: str, seed: int) -> dict[str, object]:
    """Write, run and compare one case; return its row."""
    return run_spec(root, name, seed, case(name, seed))


def run_spec(root: Path, name: str, seed: int, spec: ks.SequenceSpec) -> dict[str, object]:
    """Write, run and compare one sequence; return its row."""
    sequence = ks.generate(spec)
    folder = root / f"{name}_s{seed}"
    ks.write_openpose(sequence, folder)
    data = root / "data"
    result = CliRunner().invoke(app, [str(folder), "--data-dir", str(data), "--until", "foot",
                                      "-q", "--fps", str(spec.fps),
                                      "--leg-length-m", str(spec.leg_length_m)])
    row: dict[str, object] = {"case": name, "seed": seed, "exit": result.exit_code}
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        row["error"] = f"TRACEBACK {type(result.exception).__name__}: {result.exception}"
    elif result.exit_code:
        row["error"] = result.output.strip().splitlines()[-1] if result.output.strip() else "?"
    run = data / folder.name
    traj = kp.StanceTrajectories.load(run / "trajectory") if (run / "trajectory").is_dir() \
        else None
    row["legs"] = per_leg(traj, sequence.truth, edge_stances(spec, sequence.truth))
    if traj is not None and traj.stances:
        hs, to = event_errors(traj, sequence.truth, spec.fps)
        row["hs"], row["to"] = max(map(abs, hs), default=-1), max(map(abs, to), default=-1)
        row["height_mm"] = 1e3 * height_rms_m(traj, sequence.truth)
        row.update(fuzz_scores(traj, sequence.truth))
    if (run / "foot" / "fit.json").is_file():
        fit = FootFit.load(run / "foot")
        info = fit.fit_json()
        shape = compare_foot(fit.profile, sequence.truth)
        row["profile_mm"] = 1e3 * shape.profile_rms_m
        row["foot_ends_mm"] = (1e3 * shape.heel_error_m, 1e3 * shape.toe_error_m)
        row["foot"] = (1e3 * info["foot_length_m"], 1e3 * info["ankle_height_m"])
        true = sequence.truth.to_json(spec.fps)["foot"]
        row["ends"] = (1e3 * (true["heel_xy_m"][0] - info["heel_xy_m"][0]),
                       1e3 * (info["toe_xy_m"][0] - true["toe_xy_m"][0]))
        row["true_foot"] = (1e3 * true["foot_length_m"], 1e3 * true["ankle_height_m"])
        row["plausible"] = info["plausible"]
        row["confidence"] = info.get("confidence")
        row["warnings"] = [w.split(":")[0] for w in info["warnings"]]
    return row


def run_full(root: Path, name: str, seed: int, spec: ks.SequenceSpec, *,
             strict: bool = False) -> dict[str, object]:
    """Run a written sequence (`run_spec`'s folder) through the whole pipeline; its gait row.

    The stages up to the foot come from the cache where `run_spec` ran them with the same
    options. The row: exit code, a traceback or the one-line error, the foot verdict and the
    gait found (step length, m) or its stated reason (``gait.json`` and the summary's line).
    """
    folder, data = root / f"{name}_s{seed}", root / "data"
    options = ["--strict"] if strict else []
    result = CliRunner().invoke(app, [str(folder), "--data-dir", str(data), "-q", *options,
                                      "--fps", str(spec.fps),
                                      "--leg-length-m", str(spec.leg_length_m)])
    row: dict[str, object] = {"case": name, "seed": seed, "exit": result.exit_code,
                              "strict": strict}
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        row["error"] = f"TRACEBACK {type(result.exception).__name__}: {result.exception}"
    elif result.exit_code:
        row["error"] = result.output.strip().splitlines()[-1] if result.output.strip() else "?"
    run = data / folder.name
    if (run / "foot" / "fit.json").is_file():
        info = FootFit.load(run / "foot").fit_json()
        row["plausible"], row["confidence"] = info["plausible"], info.get("confidence")
    gait = run / "gait" / "gait.json"
    if gait.is_file():
        study = json.loads(gait.read_text(encoding="utf-8"))
        row["gait"] = f"step {study['step_length_m']:.3f} m" if study["found"] \
            else f"none: {study.get('reason', '')}"
    report = run / "report.json"
    if report.is_file():
        rows = json.loads(report.read_text(encoding="utf-8"))["summary"]
        row["summary_gait"] = next((value for key, value in rows if key == "gait found"), None)
    return row


def fuzz_scores(traj: kp.StanceTrajectories, truth: ks.Truth) -> dict[str, float]:
    """Leg angle RMS (deg) and mean-path RMS (mm) against the truth (`compare`)."""
    if not truth.stances:
        return {}
    result = compare(traj, truth)
    return {"angle_deg": math.degrees(result.angle_rms_rad), "path_mm": 1e3 * result.path_rms_m}


#: Offender classes, worst first (`classify`).
CLASSES = ("good far off", "plausible far off", "traceback", "error", "stances",
           "heights > 4 mm", "foot off", "ok")


def classify(row: dict[str, object]) -> str:
    """The worst thing a row shows (`CLASSES`): a believed wrong foot first.

    Far off: foot length more than 15 % from the truth or profile RMS over 5 mm; stances:
    any true complete stance not matched, or any found one matching neither a complete nor
    an edge stance (`edge_stances`).
    """
    off = far_off(row)
    legs = row["legs"]
    assert isinstance(legs, dict)
    missed_or_invented = any(t != m or f != m + e for t, f, m, *e_ in legs.values()
                             for e in [e_[0] if e_ else 0])
    checks = (off and row.get("confidence") == "good",
              off and row.get("plausible") is True, str(row.get("error", "")).startswith(
        "TRACEBACK"), bool(row["exit"]), missed_or_invented,
        float(row.get("height_mm", 0.0)) > 4.0, off)  # type: ignore[arg-type]
    return next((c for c, hit in zip(CLASSES, checks, strict=False) if hit), "ok")


def far_off(row: dict[str, object]) -> bool:
    """Foot length more than 15 % from the truth or profile RMS over 5 mm (`classify`)."""
    foot, true = row.get("foot"), row.get("true_foot")
    return isinstance(foot, tuple) and isinstance(true, tuple) and (
        abs(foot[0] / true[0] - 1) > 0.15 or float(row.get("profile_mm", 0.0)) > 5.0)  # type: ignore[arg-type]


def confidence_table(rows: list[dict[str, object]]) -> dict[str, dict[str, int]]:
    """Counts of ``fit.json`` ``confidence`` (None: no foot) by far off / within (`far_off`)."""
    table: dict[str, dict[str, int]] = {}
    for row in rows:
        cell = table.setdefault(str(row.get("confidence")), {"far off": 0, "within": 0})
        cell["far off" if far_off(row) else "within"] += 1
    return table


def severity(row: dict[str, object]) -> tuple[int, float]:
    """Sort key, worst first: class, then profile + heights (mm) + a tenth of the length error."""
    foot, true = row.get("foot"), row.get("true_foot")
    length = abs(float(foot[0]) - float(true[0])) if isinstance(foot, tuple) and \
        isinstance(true, tuple) else 0.0
    errors = float(row.get("profile_mm", 0.0)) + float(row.get("height_mm", 0.0))  # type: ignore[arg-type]
    return CLASSES.index(classify(row)), -(errors + 0.1 * length)


def fuzz_row(row: dict[str, object], conditions: dict[str, object]) -> str:
    """A campaign line: class, the usual cells, profile / angle / path, the conditions."""
    extra = (f"prof {row.get('profile_mm', math.nan):.1f} mm | ang "
             f"{row.get('angle_deg', math.nan):.2f}° | path {row.get('path_mm', math.nan):.1f} mm")
    true = row.get("true_foot")
    truth = f"true {true[0]:.0f}/{true[1]:.0f}" if isinstance(true, tuple) else ""
    drawn = " ".join(f"{k}={v}" for k, v in conditions.items())
    return f"[{classify(row)}] {format_row(row)} | {extra} | {truth}\n    {drawn}"


def run_fuzz(count: int, seed: int, out: Path | None, keep: Path | None = None, *,
             full: int = 0, strict: bool = False) -> None:
    """Run ``count`` drawn sequences (seeds ``seed`` …), print them worst first.

    With ``keep``, the sequences and their run folders are written there and kept (to
    judge a verdict on the stored artifacts later), else in a temporary folder. The first
    ``full`` draws also go through the whole pipeline (`run_full`, ``--strict`` with
    ``strict``), one more line each.
    """
    rows = []
    with tempfile.TemporaryDirectory(prefix="bench-fuzz-") as scratch:
        tmp = str(keep) if keep is not None else scratch
        for k in range(seed, seed + count):
            draw = fuzz_spec(k)
            row = run_spec(Path(tmp), "fuzz", k, draw.spec)
            rows.append((row, draw.conditions))
            print(fuzz_row(row, draw.conditions), flush=True)
            if k - seed < full:
                whole = run_full(Path(tmp), "fuzz", k, draw.spec, strict=strict)
                print("    full:", json.dumps(whole, default=str), flush=True)
                row["full"] = whole
            if out is not None:
                with out.open("a") as f:
                    f.write(json.dumps({"row": row, "conditions": draw.conditions},
                                       default=str) + "\n")
    print("\n# worst first")
    for row, conditions in sorted(rows, key=lambda rc: severity(rc[0])):
        print(fuzz_row(row, conditions))
    print("# classes:", {c: sum(classify(r) == c for r, _ in rows) for c in CLASSES})
    print("# confidence:", confidence_table([r for r, _ in rows]))


def truth_foot(name: str) -> str:
    """The true foot's length / ankle height (mm), from the truth file's numbers."""
    sequence = ks.generate(case(name))
    info = sequence.truth.to_json(sequence.fps)["foot"]
    return f"{1e3 * info['foot_length_m']:.0f}/{1e3 * info['ankle_height_m']:.0f}"


def format_row(row: dict[str, object]) -> str:
    """One line of the table."""
    legs = row["legs"]
    assert isinstance(legs, dict)
    cells = [f"{row['case']:<16} {row['seed']}", *("/".join(map(str, legs[k])) for k in "LR")]
    cells.append(f"{row.get('hs', '-')}/{row.get('to', '-')}")
    height = row.get("height_mm", math.nan)
    cells.append(f"{height:5.2f}" if isinstance(height, float) else "  -  ")
    foot = row.get("foot")
    cells.append(f"{foot[0]:.0f}/{foot[1]:.0f}" if isinstance(foot, tuple) else "-")
    ends = row.get("ends")
    cells.append(f"{ends[0]:+.0f}/{ends[1]:+.0f}" if isinstance(ends, tuple) else "-")
    cells.append(f"{row.get('plausible', '-')}/{row.get('confidence', '-')}")
    cells.append(f"exit {row['exit']}")
    cells.append(str(row.get("error", "; ".join(row.get("warnings", []) or []))))  # type: ignore[arg-type]
    return " | ".join(cells)


def main() -> None:
    """Print the table for the chosen cases and seeds."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3])
    parser.add_argument("--cases", nargs="+", default=list(STRESS_CASES))
    parser.add_argument("--round4", action="store_true", help="the fourth round's cases only")
    parser.add_argument("--round5", action="store_true", help="the fifth round's cases only")
    parser.add_argument("--fuzz", type=int, default=0,
                        help="run this many randomly drawn sequences instead (fuzz_spec)")
    parser.add_argument("--seed", type=int, default=0, help="the first fuzz seed")
    parser.add_argument("--out", type=Path, default=None, help="append the fuzz rows as JSON")
    parser.add_argument("--keep", type=Path, default=None,
                        help="write the fuzz sequences and runs here and keep them")
    parser.add_argument("--full", type=int, default=0,
                        help="run the first FULL fuzz draws through the whole pipeline too")
    parser.add_argument("--strict", action="store_true", help="the full runs with --strict")
    parser.add_argument("--attribute", type=Path, default=None,
                        help="attribute the foot errors of a kept fuzz campaign (its --keep)")
    parser.add_argument("--rejudge", type=Path, default=None,
                        help="judge a kept campaign's feet again with the current confidence")
    args = parser.parse_args()
    if args.attribute or args.rejudge:
        from stress_attribution import attribute, rejudge  # next to this script

        if args.attribute:
            attribute(args.attribute)
        else:
            rejudge(args.rejudge)
        return
    if args.fuzz:
        run_fuzz(args.fuzz, args.seed, args.out, args.keep, full=args.full, strict=args.strict)
        return
    if args.round4 or args.round5:
        args.cases = list(ROUND_4 if args.round4 else ROUND_5)
    print("case           seed | L t/f/m | R t/f/m | hs/to fr | h mm | foot mm | heel/toe end mm "
          "| plausible | exit | error or warnings")
    with tempfile.TemporaryDirectory(prefix="bench-stress-") as tmp:
        for name in args.cases:
            print(f"# {name}: true foot {truth_foot(name)} mm", flush=True)
            for seed in args.seeds:
                print(format_row(run_case(Path(tmp), name, seed)), flush=True)


if __name__ == "__main__":
    main()
