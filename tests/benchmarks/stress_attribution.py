"""Attribution of the fuzz draws' foot errors (issue 9): which stance quantity, which condition.

Used by ``bench_stress.py --attribute DIR`` on the folders a ``--fuzz N --seed S --keep DIR``
campaign kept. Per draw (the sequence regenerated from its seed, `fuzz_spec`), from the
stored ``trajectory`` and ``foot`` stages against the truth:

- ``height_mm``: stance ankle height RMS; ``path_mm``: mean path RMS (`compare`);
- ``angle_bias_deg``: the leg-angle error averaged over each stance, then over the stances
  (an error every stance shares, which no bootstrap over stances sees), ``angle_scatter_deg``:
  the SD of the per-stance means, ``angle_rms_deg``;
- ``scale_err_pct``: each stance's px per m against the truth's thigh + shank px per m over the
  same frames (mean over stances, %), ``scale_sd_pct`` their SD;
- ``event_frames``: mean |event error| over both events of the matched stances (frames);
- ``persp_lean_deg``: the lean the camera's geometry predicts the vertical keeps after
  `keypoints.trajectory.ground.with_vertical` (the hip's path taken as the line at camera
  height): (camera height − hip height) · tan(yaw) / distance (rad → °);
- the foot: ``length_err_pct`` (fitted / true − 1) and ``profile_mm`` (`compare_foot`).

`correlations` ranks each quantity by its Spearman correlation with the foot's length error
(absolute) and profile RMS. ``keypoint_noise_mm`` (the stances' median ``noise_sd_m``) and
``end_floor_mm`` (the larger end's keypoint-noise floor,
`footdesign.plausibility_noise.end_noise_floor_m`) are what ``confidence`` knows of the noise.

`rejudge` (``bench_stress.py --rejudge DIR``) judges a kept campaign's stored feet again with
the current ``confidence`` code (`footdesign.plausibility.assess` on the stored fit, the
trajectory's keypoint noise) and tabulates stored → new level against far off / within; the
stored level, judged again without the noise, must come back (it is counted when not).
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path
from typing import Any

import numpy as np
from scipy.stats import spearmanr

import keypoints as kp
import keypoints.synthetic as ks
from footdesign import FootFit
from footdesign.plausibility import FitEvidence, assess
from footdesign.plausibility_noise import end_noise_floor_m, stance_keypoint_noise_m
from keypoints.synthetic.compare import compare, compare_foot, event_errors
from keypoints.synthetic.fuzz import fuzz_spec

#: Stance quantities and conditions correlated with the foot's errors (`correlations`).
QUANTITIES = ("height_mm", "angle_bias_abs_deg", "angle_scatter_deg", "angle_rms_deg",
              "scale_err_abs_pct", "scale_sd_pct", "event_frames", "path_mm",
              "persp_lean_abs_deg", "keypoint_noise_mm", "end_floor_mm")
CONDITIONS = ("yaw_abs_deg", "roll_abs_deg", "cam_height_m", "distance_m", "fps", "noise_px",
              "knee_mid_deg", "leg_depth_m", "shutter_s", "h_minus_hip_m")


def _stance_scale_errors(traj: kp.StanceTrajectories, truth: ks.Truth, fps: float
                         ) -> np.ndarray:
    """Per stance: found px per m / the truth's thigh + shank px per m over its frames − 1."""
    out = []
    for s, event in zip(traj.stances, traj.info.stance_events, strict=True):
        frames = np.clip(np.round(s.t_s * fps).astype(int), 0,
                         len(truth.px_per_m_frame[s.leg]) - 1)
        out.append(event["px_per_m"] / float(np.mean(truth.px_per_m_frame[s.leg][frames])) - 1)
    return np.array(out)


def _angle_means(traj: kp.StanceTrajectories, truth: ks.Truth) -> np.ndarray:
    """Per stance: the mean leg-angle error (rad)."""
    return np.array([float(np.mean(s.leg_angle_rad - truth.leg_angle(s.leg, s.t_s)))
                     for s in traj.stances])


def predicted_lean_rad(spec: ks.SequenceSpec, truth: ks.Truth) -> float:
    """The vertical's lean left by taking the hip's path as the camera-height line (rad).

    A horizontal line at height Y in the walking plane is imaged at a slope of about
    (H − Y) · tan(yaw) / D (H the camera height, D its distance); `with_vertical` takes the
    hip's path as Y = H, so (H − hip height) · tan(yaw) / D is left (up to sign).
    """
    cam = spec.camera
    return (cam.height_m - hip_height_m(truth)) * math.tan(cam.yaw_rad) / cam.distance_m


def hip_height_m(truth: ks.Truth) -> float:
    """The true hip's mean height (m) over the complete stances' span."""
    t = np.linspace(truth.stances[0][1], truth.stances[-1][2], 200)
    return float(np.mean(truth.sagittal("L", t)[1][:, 1]))


def draw_row(keep: Path, seed: int) -> dict[str, Any] | None:
    """One kept draw's attribution row (None: no trajectory stored)."""
    run = keep / "data" / f"fuzz_s{seed}"
    if not (run / "trajectory").is_dir():
        return None
    draw = fuzz_spec(seed)
    spec, conditions = draw.spec, draw.conditions
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        truth = ks.generate(spec).truth
    traj = kp.StanceTrajectories.load(run / "trajectory")
    row: dict[str, Any] = {"seed": seed, "stances": len(traj.stances)}
    row.update(_trajectory_cells(traj, truth, spec))
    row.update(_condition_cells(spec, conditions, truth))
    if (run / "foot" / "fit.json").is_file():
        fit = FootFit.load(run / "foot")
        true_length = truth.to_json(spec.fps)["foot"]["foot_length_m"]
        row["length_err_pct"] = 100 * (fit.fit_json()["foot_length_m"] / true_length - 1)
        row["profile_mm"] = 1e3 * compare_foot(fit.profile, truth).profile_rms_m
        noise = keypoint_noise_m(traj)
        row["keypoint_noise_mm"] = 1e3 * noise
        if fit.gamma_rad is not None:
            row["end_floor_mm"] = 1e3 * max(end_noise_floor_m(fit.gamma_rad, noise))
    return row


def keypoint_noise_m(traj: kp.StanceTrajectories) -> float:
    """The stances' keypoint noise (median ``noise_sd_m``, m; NaN: none stored)."""
    return stance_keypoint_noise_m([float(e.get("noise_sd_m", math.nan))
                                    for e in traj.info.stance_events])


def judge_again(run: Path, *, with_noise: bool = True) -> tuple[str | None, str | None]:
    """A stored foot's stored ``confidence`` and the current code's on the same evidence.

    The evidence is the stored fit's (foot angles, stances, RMS, free-path noise, bootstrap
    SDs), the legs and keypoint noise of the stored trajectory (``with_noise``), the data
    notes of the stored reasons. The L/R gap is not stored: an implausible foot stays poor.
    """
    fit, traj = FootFit.load(run / "foot"), kp.StanceTrajectories.load(run / "trajectory")
    info = fit.fit_json()
    u = info["uncertainty"] or {}
    legs = tuple(s.leg for s in traj.stances)
    notes = tuple(r.removeprefix("input: ") for r in info["confidence_reasons"]
                  if r.startswith("input: "))
    assert fit.gamma_rad is not None
    evidence = FitEvidence(
        gamma_rad=fit.gamma_rad, rmse_m=info["rmse_m"],
        free_noise_m=_nan(info.get("free_noise_m")), heel_sd_m=_nan(u.get("heel_sd_m")),
        toe_sd_m=_nan(u.get("toe_sd_m")), stance=fit.stance,
        profile_sd_max_m=_nan(u.get("profile_sd_max_m")),
        legs=legs if len(legs) == info["stance_count"] else (), data_notes=notes,
        keypoint_noise_m=keypoint_noise_m(traj) if with_noise else math.nan)
    level = assess(fit.profile, evidence).confidence
    return info["confidence"], "poor" if not info["plausible"] else level


def _nan(value: float | None) -> float:
    """NaN for a missing value."""
    return math.nan if value is None else float(value)


def rejudge(keep: Path) -> dict[str, dict[str, int]]:
    """Print and return stored → new ``confidence`` by far off / within for a kept campaign."""
    table: dict[str, dict[str, int]] = {}
    for run in sorted((keep / "data").glob("fuzz_s*")):
        if not (run / "foot" / "fit.json").is_file():
            continue
        stored, again = judge_again(run, with_noise=False)
        _, new = judge_again(run, with_noise=True)
        seed = int(run.name.removeprefix("fuzz_s"))
        cells = draw_row(keep, seed) or {}
        key = f"{stored} -> {new}" + ("" if again == stored else " (not reproduced)")
        cell = table.setdefault(key, {"far off": 0, "within": 0})
        cell["far off" if far_off(cells) else "within"] += 1
        if "good" in (stored, new):
            print(f"{seed}: {key}, far off {far_off(cells)}, length "
                  f"{cells.get('length_err_pct', math.nan):+.1f} %, profile "
                  f"{cells.get('profile_mm', math.nan):.1f} mm, keypoints "
                  f"{cells.get('keypoint_noise_mm', math.nan):.1f} mm, floor "
                  f"{cells.get('end_floor_mm', math.nan):.1f} mm")
    print("# confidence stored -> new:", table)
    return table


def _trajectory_cells(traj: kp.StanceTrajectories, truth: ks.Truth, spec: ks.SequenceSpec
                      ) -> dict[str, float]:
    """The stance quantities of one draw (`QUANTITIES`, signed ones too)."""
    means = np.degrees(_angle_means(traj, truth))
    scale = 100 * _stance_scale_errors(traj, truth, spec.fps)
    cells: dict[str, float] = {
        "angle_bias_deg": float(np.mean(means)),
        "angle_scatter_deg": float(np.std(means, ddof=1)) if len(means) > 1 else math.nan,
        "scale_err_pct": float(np.mean(scale)),
        "scale_sd_pct": float(np.std(scale, ddof=1)) if len(scale) > 1 else math.nan}
    if truth.stances:
        result = compare(traj, truth)
        hs, to = event_errors(traj, truth, spec.fps)
        cells.update(height_mm=1e3 * result.height_rms_m, path_mm=1e3 * result.path_rms_m,
                     angle_rms_deg=math.degrees(result.angle_rms_rad),
                     event_frames=float(np.mean(np.abs(hs + to))) if hs else math.nan)
    cells["angle_bias_abs_deg"] = abs(cells["angle_bias_deg"])
    cells["scale_err_abs_pct"] = abs(cells["scale_err_pct"])
    return cells


def _condition_cells(spec: ks.SequenceSpec, conditions: dict[str, Any], truth: ks.Truth
                     ) -> dict[str, float]:
    """The drawn conditions as numbers (`CONDITIONS`) and the predicted lean."""
    cam = spec.camera
    lean = math.degrees(predicted_lean_rad(spec, truth)) if truth.stances else math.nan
    hip_m = hip_height_m(truth) if truth.stances else math.nan
    return {"yaw_abs_deg": abs(math.degrees(cam.yaw_rad)),
            "roll_abs_deg": abs(math.degrees(cam.roll_rad)), "cam_height_m": cam.height_m,
            "distance_m": cam.distance_m, "fps": spec.fps, "noise_px": spec.noise_px,
            "knee_mid_deg": spec.motion.knee_mid_deg, "leg_depth_m": spec.leg_depth_m,
            "shutter_s": spec.rolling_shutter_s, "h_minus_hip_m": cam.height_m - hip_m,
            "persp_lean_deg": lean, "persp_lean_abs_deg": abs(lean),
            "foot": conditions["foot"], "anamorphic": "pixel_aspect" in conditions}


def correlations(rows: list[dict[str, Any]], target: str) -> list[tuple[str, float, int]]:
    """Spearman ρ of each quantity and condition with |``target``|, strongest first."""
    out = []
    for key in QUANTITIES + CONDITIONS:
        pairs = np.array([(abs(r[target]), r[key]) for r in rows
                          if np.isfinite(r.get(target, math.nan))
                          and np.isfinite(r.get(key, math.nan))])
        if len(pairs) > 4:
            rho = float(spearmanr(pairs[:, 0], pairs[:, 1]).statistic)
            out.append((key, rho, len(pairs)))
    return sorted(out, key=lambda c: -abs(c[1]))


def far_off(row: dict[str, Any]) -> bool:
    """Length more than 15 % off or profile RMS over 5 mm (as `bench_stress.far_off`)."""
    return abs(row.get("length_err_pct", 0.0)) > 15 or row.get("profile_mm", 0.0) > 5


def print_report(rows: list[dict[str, Any]]) -> None:
    """Print the per-draw table, the correlations and the far-off counts."""
    cols = ("seed", "stances", "foot", "length_err_pct", "profile_mm", "height_mm",
            "angle_bias_deg", "angle_scatter_deg", "persp_lean_deg", "scale_err_pct",
            "scale_sd_pct", "event_frames", "path_mm", "keypoint_noise_mm", "end_floor_mm",
            "yaw_abs_deg", "cam_height_m", "distance_m")
    print(" ".join(f"{c[:10]:>10}" for c in cols))
    for r in rows:
        print(" ".join(f"{r.get(c, math.nan):>10.2f}" if isinstance(r.get(c, math.nan), float)
                       else f"{str(r.get(c)):>10}" for c in cols))
    for target in ("length_err_pct", "profile_mm"):
        print(f"# Spearman ρ with |{target}|:")
        for key, rho, n in correlations(rows, target):
            print(f"    {key:<20} {rho:+.2f} (n = {n})")
    feet = [r for r in rows if "length_err_pct" in r]
    print(f"# far off: {sum(far_off(r) for r in feet)} of {len(feet)} feet "
          f"({len(rows)} draws with a trajectory)")
    bias, lean = (np.array([r[k] for r in rows if np.isfinite(r.get("persp_lean_deg", math.nan))])
                  for k in ("angle_bias_deg", "persp_lean_deg"))
    if len(bias) > 2:
        slope = float(np.polyfit(lean, bias, 1)[0])
        print(f"# leg-angle bias against the predicted lean: slope {slope:+.2f}, "
              f"Pearson r {float(np.corrcoef(lean, bias)[0, 1]):+.2f}")


def attribute(keep: Path) -> list[dict[str, Any]]:
    """Rows of every kept draw under ``keep`` (``data/fuzz_s<seed>``), by seed."""
    seeds = sorted(int(p.name.removeprefix("fuzz_s")) for p in (keep / "data").glob("fuzz_s*"))
    rows = [r for s in seeds if (r := draw_row(keep, s)) is not None]
    print_report(rows)
    return rows
