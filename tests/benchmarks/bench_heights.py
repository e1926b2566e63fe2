"""Stance ankle height accuracy over a grid of synthetic cases × seeds (issue 9, item 3).

Run as a script (``python tests/benchmarks/bench_heights.py [--seeds 0-5] [--cases a,b]
[--cache DIR]``): for each case and seed, the sequence is generated, written as OpenPose files,
read and tracked (the ``keypoints`` stage, cached as a pickle under ``--cache`` so that a change
of the trajectory stage reruns only that stage), then ``extract_trajectories`` is compared with
the truth. The table gives, per case, the mean and max over seeds of the stance ankle height
RMS (`keypoints.synthetic.compare.height_rms_m`), and its decomposition: each stance's error
curve e(t) = ŷ − y splits into its mean (the stance's *offset*: a floor or rolling-line bias of
the whole curve) and the rest (the *within*-stance residual), RMS² = offset² + within²
(sample-weighted). The offsets split further into the legs' mean offsets (``leg``: a bias of a
whole leg's floor) and the stances' scatter about them (``scatter``).

``--fusion key=value,...`` runs the grid with other `FusionParams` defaults (e.g.
``--fusion keypoint_noise_weights=True``; `extract_trajectories` takes no fusion parameters, so
the defaults are patched for the run, in `rigid_foot` and in `stance_build`, which imports
the class by name: a benchmark-only device).

Not a pytest test (nothing asserts); ``test_bench_heights_smoke`` runs one cell under
``pytest tests/benchmarks/bench_heights.py`` so that the script cannot rot.
"""

from __future__ import annotations

import argparse
import pickle
import sys
import tempfile
import time
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any
from unittest import mock

import numpy as np

import keypoints as kp
from keypoints.synthetic import case, generate, write_openpose
from keypoints.synthetic.compare import compare
from keypoints.synthetic.truth import Truth
from keypoints.trajectory import rigid_foot, stance_build

CASES = ("noise_1.5", "noise_2", "noise_3", "everything", "everything_60fps", "sticky_feet",
         "knee_flexion", "approaching")


@dataclass(frozen=True)
class Cell:
    """One case × seed: the height RMS and its decomposition (m), stance counts, path, angle.

    ``path_m`` is the mean path's RMS against the true path, ``angle_rad`` the leg angle's RMS
    over every stance sample (`keypoints.synthetic.compare.compare`).
    """

    rms_m: float
    offset_m: float
    within_m: float
    leg_m: float
    scatter_m: float
    found: int
    true: int
    matched: int
    path_m: float = float("nan")
    angle_rad: float = float("nan")


def _tracks(name: str, seed: int, cache: Path) -> tuple[kp.KeypointTracks, Truth]:
    path = cache / f"{name}_{seed}.pkl"
    if path.exists():
        with path.open("rb") as f:
            tracks, truth = pickle.load(f)
        return tracks, truth
    spec = case(name, seed)
    seq = generate(spec)
    with tempfile.TemporaryDirectory() as tmp:
        write_openpose(seq, Path(tmp))
        tracks = kp.track_walker(kp.read_openpose(Path(tmp), fps=spec.fps), kp.CleanParams())
    with path.open("wb") as f:
        pickle.dump((tracks, seq.truth), f)
    return tracks, seq.truth


def decompose(traj: kp.StanceTrajectories, truth: Truth) -> tuple[float, ...]:
    """Return (rms, offset, within, leg, scatter) of the stance height errors (m)."""
    errs = [s.y_m - truth.sagittal(s.leg, s.t_s)[0][:, 1] for s in traj.stances]
    n = np.array([len(e) for e in errs], dtype=float)
    off = np.array([e.mean() for e in errs])
    within = np.concatenate([e - e.mean() for e in errs])
    legs = np.array([s.leg for s in traj.stances])
    leg_mean = np.array([np.average(off[legs == g], weights=n[legs == g]) for g in legs])
    total = np.concatenate(errs)

    def rms(v: np.ndarray, w: np.ndarray | None = None) -> float:
        return float(np.sqrt(np.average(v**2, weights=w)))

    return (rms(total), rms(off, n), rms(within), rms(leg_mean, n), rms(off - leg_mean, n))


def cell(name: str, seed: int, cache: Path) -> Cell:
    """Run the trajectory stage on one cached case × seed and compare it with the truth."""
    tracks, truth = _tracks(name, seed, cache)
    traj = kp.extract_trajectories(tracks)
    c = compare(traj, truth, tolerance_s=0.1)
    rms, off, within, leg, scatter = decompose(traj, truth)
    return Cell(rms, off, within, leg, scatter, c.n_found, c.n_true, c.n_matched,
                c.path_rms_m, c.angle_rms_rad)


def _fusion_defaults(text: str) -> dict[str, Any]:
    """Parse ``key=value,...`` into `FusionParams` overrides (bool, int or float values)."""
    known = {f.name: f.type for f in fields(rigid_foot.FusionParams)}
    out: dict[str, Any] = {}
    for item in filter(None, text.split(",")):
        key, value = item.split("=")
        if key not in known:
            raise SystemExit(f"--fusion: unknown FusionParams field {key!r}")
        out[key] = value == "True" if value in ("True", "False") else \
            (int(value) if value.isdigit() else float(value))
    return out


def _seeds(text: str) -> list[int]:
    if "-" in text:
        lo, hi = text.split("-")
        return list(range(int(lo), int(hi) + 1))
    return [int(s) for s in text.split(",")]


def main(argv: list[str] | None = None) -> None:
    """Print the grid: per case × seed cells, then per case mean / max over the seeds (mm)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="0-5")
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--cache", default=str(Path(tempfile.gettempdir()) / "bench_heights"))
    ap.add_argument("--fusion", default="")
    args = ap.parse_args(argv)
    overrides = _fusion_defaults(args.fusion)
    original = rigid_foot.FusionParams

    def patched(**kw: Any) -> rigid_foot.FusionParams:
        return original(**{**overrides, **kw})

    # both bindings: `stance_build` imported the class by name
    with mock.patch.object(rigid_foot, "FusionParams", patched), \
            mock.patch.object(stance_build, "FusionParams", patched):
        _grid(args)


def _grid(args: argparse.Namespace) -> None:
    """Print the table for the parsed arguments."""
    cache = Path(args.cache)
    cache.mkdir(parents=True, exist_ok=True)
    print("case              seed   rms  offset within   leg scatter  found/true/matched  (mm)"
          "  path (mm)  angle (deg)")
    summary = []
    for name in args.cases.split(","):
        cells = []
        for seed in _seeds(args.seeds):
            t0 = time.perf_counter()
            c = cell(name, seed, cache)
            cells.append(c)
            print(f"{name:17s} {seed:4d} {1e3 * c.rms_m:5.2f} {1e3 * c.offset_m:6.2f} "
                  f"{1e3 * c.within_m:6.2f} {1e3 * c.leg_m:5.2f} {1e3 * c.scatter_m:6.2f}"
                  f"   {c.found:2d}/{c.true:2d}/{c.matched:2d}   {time.perf_counter() - t0:5.1f} s"
                  f"  {1e3 * c.path_m:5.2f}  {np.degrees(c.angle_rad):5.2f}", flush=True)
        r = np.array([c.rms_m for c in cells]) * 1e3
        o = np.array([c.offset_m for c in cells]) * 1e3
        w = np.array([c.within_m for c in cells]) * 1e3
        p = np.array([c.path_m for c in cells]) * 1e3
        a = np.degrees([c.angle_rad for c in cells])
        summary.append(f"{name:17s} mean {r.mean():5.2f} max {r.max():5.2f}   offset mean "
                       f"{o.mean():5.2f}  within mean {w.mean():5.2f}   path mean {p.mean():5.2f}"
                       f" max {p.max():5.2f}   angle mean {a.mean():5.2f} max {a.max():5.2f} deg")
    print("\n".join(["", *summary]))


def test_bench_heights_smoke(tmp_path: Path) -> None:
    """One cell of the grid runs and its decomposition adds up (RMS² = offset² + within²)."""
    c = cell("noise_1.5", 0, tmp_path)
    assert abs(c.rms_m**2 - c.offset_m**2 - c.within_m**2) < 1e-12
    assert abs(c.offset_m**2 - c.leg_m**2 - c.scatter_m**2) < 1e-12


if __name__ == "__main__":
    main(sys.argv[1:])
