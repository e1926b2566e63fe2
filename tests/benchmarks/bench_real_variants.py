"""Real-data variants campaign (issue 9, item 8): the shared real clip transformed as other real
clips would present it, each through ``run-pipeline --until foot`` (``--full``: the whole
pipeline), one row per variant.

Run it as a script: ``python tests/benchmarks/bench_real_variants.py [--variants ...]
[--full original mirror] [--keep DIR] [--json OUT]``. The variants are those of
``tests/keypoints/real_variants.py`` (`VARIANTS`), applied to the frames of
``../shared/real/sports2d_demo4_keypoints.tar.gz`` extracted to a temporary folder. A row:
exit code (and the one-line error or ``TRACEBACK``), stances used per leg and direction, the
footfalls reported as left out per kind, foot length / ankle height (mm) with the bootstrap's
heel / toe SD (mm), plausible, confidence, and the deviation of the foot's length and height
from the original's in units of the original's length SD (heel and toe SDs in quadrature).
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import sys
import tempfile
from collections import Counter
from pathlib import Path

from typer.testing import CliRunner

from pipeline.cli import app

HERE = Path(__file__).resolve().parent


def _load_variants():  # type: ignore[no-untyped-def]
    """The generator module next to the keypoints tests (not a package)."""
    path = HERE.parent / "keypoints" / "real_variants.py"
    spec = importlib.util.spec_from_file_location("real_variants", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["real_variants"] = module
    spec.loader.exec_module(module)
    return module


rv = _load_variants()


def _outcome(result: object) -> dict[str, object]:
    row: dict[str, object] = {"exit": result.exit_code}  # type: ignore[attr-defined]
    exc = result.exception  # type: ignore[attr-defined]
    if exc is not None and not isinstance(exc, SystemExit):
        row["error"] = f"TRACEBACK {type(exc).__name__}: {exc}"
    elif result.exit_code:  # type: ignore[attr-defined]
        text = result.output.strip()  # type: ignore[attr-defined]
        row["error"] = text.splitlines()[-1] if text else "?"
    return row


def _trajectory_row(run: Path) -> dict[str, object]:
    path = run / "trajectory" / "trajectory.json"
    if not path.is_file():
        return {}
    info = json.loads(path.read_text())
    events = info["stance_events"]
    legs = Counter(e["leg"] for e in events)
    return {"stances": len(events), "L": legs["L"], "R": legs["R"],
            "direction": info["direction"],
            "stance_frames": [(e["leg"], e["heel_strike_frame"], e["toe_off_frame"])
                              for e in events],
            "left_out": dict(Counter(r["kind"] for r in info["excluded_stances"])),
            "px_per_m": info["px_per_m"]}


def _foot_row(run: Path) -> dict[str, object]:
    path = run / "foot" / "fit.json"
    if not path.is_file():
        return {}
    info = json.loads(path.read_text())
    sd = info.get("uncertainty") or {}
    def mm(key: str) -> float:  # a foot without a bootstrap has None there
        value = sd.get(key)
        return float("nan") if value is None else 1e3 * value

    return {"foot_mm": (1e3 * info["foot_length_m"], 1e3 * info["ankle_height_m"]),
            "ends_sd_mm": (mm("heel_sd_m"), mm("toe_sd_m")),
            "plausible": info["plausible"], "confidence": info.get("confidence"),
            "left_out_by_fit": len(info.get("stances_left_out", []))}


def run_variant(root: Path, frames: list, variant, *, full: bool = False  # type: ignore[no-untyped-def]
                ) -> dict[str, object]:
    """Write `variant` of `frames` under `root`, run it, and return its row."""
    folder = rv.write_frames(variant.make(frames), root / "in" / variant.name)
    data = root / "data"
    options = [] if full else ["--until", "foot"]
    result = CliRunner().invoke(app, [str(folder), "--data-dir", str(data), "-q",
                                      "--fps", str(variant.fps_hz), *options])
    row: dict[str, object] = {"variant": variant.name, **_outcome(result)}
    row["warnings"] = [line for line in result.output.splitlines()
                       if line.startswith("warning") and "foot" not in line][:4]
    run = data / variant.name
    row.update(_trajectory_row(run))
    row.update(_foot_row(run))
    if full and (run / "gait" / "gait.json").is_file():
        gait = json.loads((run / "gait" / "gait.json").read_text())
        row["gait"] = f"step {gait['step_length_m']:.3f} m" if gait["found"] \
            else f"none: {gait.get('reason', '')}"
    return row


def deviation(row: dict[str, object], base: dict[str, object]) -> str:
    """Foot length / height change against the original in units of its length SD."""
    if "foot_mm" not in row or "foot_mm" not in base:
        return ""
    heel, toe = base["ends_sd_mm"]  # type: ignore[misc]
    sd = (heel**2 + toe**2) ** 0.5
    (length, height), (b_len, b_h) = row["foot_mm"], base["foot_mm"]  # type: ignore[misc]
    return f"Δlen {length - b_len:+.0f} mm ({(length - b_len) / sd:+.2f} SD) Δh {height - b_h:+.0f}"


def format_row(row: dict[str, object], base: dict[str, object]) -> str:
    """One printed line per variant."""
    head = f"{row['variant']:<14} exit {row['exit']}"
    if "stances" in row:
        head += (f" | {row['stances']} st ({row['L']}L {row['R']}R) {row['direction']}"
                 f" | out {row['left_out']}")
    if "foot_mm" in row:
        length, height = row["foot_mm"]  # type: ignore[misc]
        heel, toe = row["ends_sd_mm"]  # type: ignore[misc]
        head += (f" | foot {length:.0f}/{height:.0f} mm ±{heel:.0f}/{toe:.0f}"
                 f" plausible={row['plausible']} {row['confidence']} | {deviation(row, base)}")
    if "error" in row:
        head += f" | {row['error']}"
    if "gait" in row:
        head += f" | gait {row['gait']}"
    return head


def main() -> None:
    """The campaign's command line."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--variants", nargs="*", default=[v.name for v in rv.VARIANTS])
    parser.add_argument("--full", nargs="*", default=[], help="variants run to the end")
    parser.add_argument("--keep", type=Path, help="keep the variants and runs here")
    parser.add_argument("--json", type=Path, help="write the rows here")
    args = parser.parse_args()
    root = args.keep or Path(tempfile.mkdtemp(prefix="real_variants_"))
    frames = rv.read_frames(rv.extract_clip(root / "clip"))
    chosen = {v.name: v for v in rv.VARIANTS}
    rows = [run_variant(root, frames, chosen[n], full=n in args.full) for n in args.variants]
    base = next((r for r in rows if r["variant"] == "original"), rows[0])
    for row in rows:
        print(format_row(row, base), flush=True)
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1, default=str))


if __name__ == "__main__":
    main()
