"""The Cramér–Rao bound on the stance ankle heights, against the trajectory stage (issue 9).

Run as a script (``python tests/benchmarks/bench_height_bound.py [--cases noise_1.5,...]
[--seeds 0-5] [--cache DIR] [--check N]``; the tracks are cached like `bench_heights`). For
each case × seed the trajectory stage runs on the tracked keypoints while its rolling fits are
recorded (each leg's stances: their samples, foot-angle spline design, roughness weight λ and
noise SD); then the Fisher information of the same rolling model is evaluated at the truth
(`keypoints.synthetic.height_bound`: the model, its priors and what it takes as known).

Columns, each (rms, offset, within) over the same stance samples as the stage's, split like
`bench_heights` (a stance's offset: the mean of its error curve): ``stage`` the estimator;
``bound`` one foot for both legs (the stage levels both legs on one sole, one foot shape),
the generator's noise law (Student t, ν = 3: a Fisher information 2 / σ² per coordinate,
twice a Gaussian's of the same SD); ``gauss`` the same bound had the noise been Gaussian (the
most an estimator using the residuals' second moments, least squares, can reach on it);
``per_leg`` each leg its own foot (the stage's rolling fits alone); ``perframe`` one foot
with a free foot angle at every sample (no spline, no roughness prior). ``bias``: the RMS
height error of the model's best approximation of the noise-free keypoints (hats, spline,
samples outside the true contact). ``--check N`` instead fits the first leg's model to N
Gaussian-noised copies of its true points and compares the RMS with its bound.

Not a pytest test (nothing asserts); ``test_bench_height_bound_smoke`` runs one cell.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from unittest import mock

import numpy as np

import keypoints as kp
from keypoints.synthetic import case
from keypoints.synthetic.height_bound import (
    FootBound,
    LegRecord,
    Noise,
    model_bound,
    monte_carlo,
    true_model,
)
from keypoints.synthetic.truth import Truth
from keypoints.trajectory import rigid_foot, rigid_leg
from keypoints.trajectory.rigid_rollmodel import RollingProblem

sys.path.insert(0, str(Path(__file__).parent))
from bench_heights import _seeds, _tracks  # noqa: E402


def record_stage(tracks: kp.KeypointTracks) -> tuple[kp.StanceTrajectories, list[LegRecord]]:
    """Run `extract_trajectories` and record every rolling fit of a leg (in call order)."""
    records: list[LegRecord] = []
    calls: list[tuple[RollingProblem, ...]] = []
    fit_leg, fit_rolling = rigid_leg.fit_leg, rigid_leg.fit_rolling

    def rolling(probs: tuple[RollingProblem, ...], *a: Any, **kw: Any) -> Any:
        calls.append(probs)
        return fit_rolling(probs, *a, **kw)

    def leg(stances: list[Any], settings: Any) -> Any:
        n_before = len(calls)
        poses = fit_leg(stances, settings)
        if len(calls) > n_before:
            records.append(LegRecord(
                t_s=tuple(st.t_s for st in stances), names=stances[0].names,
                present=tuple(st.weights > 0 for st in stances), probs=calls[-1],
                methods=tuple(p.method for p in poses)))
        return poses

    with mock.patch.object(rigid_foot, "fit_leg", leg), \
            mock.patch.object(rigid_leg, "fit_rolling", rolling):
        traj = kp.extract_trajectories(tracks)
    return traj, records


def _names_consistent(rec: LegRecord) -> bool:
    """Whether every stance of the record has the leg's keypoint names (all stances alike)."""
    return all(p.points.shape[1] == len(rec.names) for p in rec.probs)


def foot_bound(items: list[tuple[LegRecord, str]], truth: Truth, noise: Noise, *,
               perframe: bool) -> FootBound:
    """`model_bound` of `true_model`."""
    return model_bound(true_model(items, truth, noise, perframe=perframe))


def _stage_errors(traj: kp.StanceTrajectories, truth: Truth, t_s: np.ndarray
                  ) -> np.ndarray | None:
    """The stage's height error (m) on the stance starting at ``t_s[0]`` (None: not reported)."""
    for s in traj.stances:
        if len(s.t_s) == len(t_s) and np.allclose(s.t_s, t_s):
            return np.asarray(s.y_m - truth.sagittal(s.leg, s.t_s)[0][:, 1])
    return None


def _leg_of(traj: kp.StanceTrajectories, t_s: np.ndarray) -> str | None:
    for s in traj.stances:
        if len(s.t_s) == len(t_s) and np.allclose(s.t_s, t_s):
            return str(s.leg)
    return None


@dataclass(frozen=True)
class BoundCell:
    """One case × seed: the stage's and the bounds' (rms, offset, within) on the same samples (m).

    ``bound``: one foot for both legs, the t noise; ``gauss``: the same, Gaussian noise of the
    same SD; ``per_leg``: each leg its own foot (the stage's rolling fits alone); ``perframe``:
    one foot, a free foot angle per sample. ``bias_m``: the RMS height error of the shared
    model's best approximation of the noise-free keypoints.
    """

    stances: int
    stage: tuple[float, float, float]
    bound: tuple[float, float, float]
    gauss: tuple[float, float, float]
    per_leg: tuple[float, float, float]
    perframe: tuple[float, float, float]
    bias_m: float


def _split(sample: list[np.ndarray], offset: list[float]) -> tuple[float, float, float]:
    """(rms, offset, within) from per-stance sample variances and offset variances."""
    n = np.array([len(v) for v in sample], dtype=float)
    total = float(np.mean(np.concatenate(sample)))
    off = float(np.average(offset, weights=n))
    return float(np.sqrt(total)), float(np.sqrt(off)), float(np.sqrt(max(total - off, 0.0)))


def _split_bound(b: FootBound) -> tuple[float, float, float]:
    return _split(list(b.sample_var), list(b.offset_var))


def _stage_split(errs: list[np.ndarray]) -> tuple[float, float, float]:
    return _split([e**2 for e in errs], [float(e.mean() ** 2) for e in errs])


def _noise(name: str, seed: int, truth: Truth) -> Noise:
    spec = case(name, seed)
    return Noise(sd_m=spec.noise_px / truth.px_per_m, foot_factor=spec.foot_noise_factor,
                 tail_dof=spec.noise_tail_dof)


def _final_items(traj: kp.StanceTrajectories, records: list[LegRecord]
                 ) -> list[tuple[LegRecord, str]]:
    """The recorded rolling fits whose stances the trajectory reports, with their leg."""
    items = []
    for rec in records:
        legs = {_leg_of(traj, t) for t in rec.t_s}
        if "rigid_rolling" in rec.methods and None not in legs and len(legs) == 1 and \
                _names_consistent(rec):
            items.append((rec, str(legs.pop())))
    return items


def _bounds(items: list[tuple[LegRecord, str]], truth: Truth, noise: Noise, *,
            shared: bool = True, perframe: bool = False) -> FootBound:
    """`foot_bound` of the items together (``shared``) or leg by leg, concatenated."""
    if shared:
        return foot_bound(items, truth, noise, perframe=perframe)
    parts = [foot_bound([it], truth, noise, perframe=perframe) for it in items]
    return FootBound(*(tuple(x for b in parts for x in getattr(b, f))
                       for f in ("sample_var", "offset_var", "bias")))


def bound_cell(name: str, seed: int, cache: Path) -> BoundCell:
    """The stage and the bounds on one case × seed's rolling stances (the final fits only).

    Both legs share one foot only when they have the same keypoint names.
    """
    tracks, truth = _tracks(name, seed, cache)
    traj, records = record_stage(tracks)
    items = _final_items(traj, records)
    noise = _noise(name, seed, truth)
    gauss = Noise(noise.sd_m, noise.foot_factor, None)
    shared = len({it[0].names for it in items}) == 1
    errs = [e for rec, _ in items for t in rec.t_s
            if (e := _stage_errors(traj, truth, t)) is not None]
    t_bound = _bounds(items, truth, noise, shared=shared)
    return BoundCell(
        stances=len(errs), stage=_stage_split(errs), bound=_split_bound(t_bound),
        gauss=_split_bound(_bounds(items, truth, gauss, shared=shared)),
        per_leg=_split_bound(_bounds(items, truth, noise, shared=False)),
        perframe=_split_bound(_bounds(items, truth, noise, shared=shared,
                                                perframe=True)),
        bias_m=float(np.sqrt(np.mean(np.concatenate(t_bound.bias) ** 2))))


_KINDS = ("stage", "bound", "gauss", "per_leg", "perframe")


def _row(name: str, seed: int, c: BoundCell) -> str:
    cols = "  ".join(" ".join(f"{1e3 * x:5.2f}" for x in getattr(c, k)) for k in _KINDS)
    return (f"{name:11s} {seed:3d} {c.stances:3d}  {cols}  {1e3 * c.bias_m:5.2f}  "
            f"{c.stage[0] / c.bound[0]:4.2f} {c.stage[0] / c.gauss[0]:4.2f}")


def _check(name: str, seed: int, cache: Path, replicates: int) -> str:
    """The first recorded leg's Gaussian bound against its Monte Carlo RMS (mm), λ 0 and 1."""
    tracks, truth = _tracks(name, seed, cache)
    traj, records = record_stage(tracks)
    items = _final_items(traj, records)[:1]
    noise = _noise(name, seed, truth)
    gauss = Noise(noise.sd_m, noise.foot_factor, None)
    out = []
    for lam in (0.0, 1.0):
        m = true_model(items, truth, gauss, perframe=False, lam_scale=lam)
        b = model_bound(m)
        rms = [np.sqrt(np.mean(np.concatenate(x))) for x in (b.sample_var, [e**2 for e in b.bias])]
        out.append(f"λ×{lam:g}: bound {1e3 * rms[0]:.2f} (bias {1e3 * rms[1]:.2f}), Monte Carlo "
                   f"{1e3 * monte_carlo(m, gauss, replicates):.2f} mm")
    return "; ".join(out)


def main(argv: list[str] | None = None) -> None:
    """Print per cell the (rms, offset, within) of the stage and the bounds (mm), then means."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="0-5")
    ap.add_argument("--cases", default="noise_1.5,noise_2,noise_3")
    ap.add_argument("--cache", default=str(Path("/tmp") / "bench_heights"))
    ap.add_argument("--check", type=int, default=0,
                    help="Monte Carlo replicates checking the bound of each cell's first leg")
    args = ap.parse_args(argv)
    cache = Path(args.cache)
    cache.mkdir(parents=True, exist_ok=True)
    if args.check:
        for name in args.cases.split(","):
            for seed in _seeds(args.seeds):
                print(f"{name} {seed}: " + _check(name, seed, cache, args.check), flush=True)
        return
    print("(rms offset within, mm)    " + "  ".join(f"{k:17s}" for k in _KINDS) +
          "  bias  stage/bound stage/gauss")
    summary = []
    for name in args.cases.split(","):
        cells = []
        for seed in _seeds(args.seeds):
            cells.append(bound_cell(name, seed, cache))
            print(_row(name, seed, cells[-1]), flush=True)
        rms = {k: 1e3 * np.sqrt(np.mean([[getattr(c, k)[i] ** 2 for i in range(3)]
                                         for c in cells], axis=0)) for k in _KINDS}
        summary.append(f"{name:11s} over seeds (rms of rms, offset, within): " + "  ".join(
            f"{k} " + "/".join(f"{x:.2f}" for x in rms[k]) for k in _KINDS) +
            f"  stage/bound {rms['stage'][0] / rms['bound'][0]:.2f}"
            f"  stage/gauss {rms['stage'][0] / rms['gauss'][0]:.2f}")
    print("\n".join(["", *summary]))


def test_bench_height_bound_smoke(tmp_path: Path) -> None:
    """One cell: the bounds in their order, the stage near the bound.

    The t noise's information is the Gaussian's doubled plus the same priors, so the Gaussian
    bound lies above it by at most √2; one foot for both legs and a spline foot angle are more
    information than a foot per leg or an angle per sample. The stage lay within 0.67–1.47 ×
    the bound on the 18 cells of noise_1.5 / 2 / 3 × seeds 0–5 (this one 0.76).
    """
    c = bound_cell("noise_2", 0, tmp_path)
    assert c.stances >= 5
    assert c.bound[0] < c.gauss[0] <= np.sqrt(2.0) * c.bound[0] + 1e-12
    assert c.bound[0] < min(c.per_leg[0], c.perframe[0])
    assert 0.5 < c.stage[0] / c.bound[0] < 2.0


if __name__ == "__main__":
    main(sys.argv[1:])
