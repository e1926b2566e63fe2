"""Stance fusion (`fuse_stances`, `fuse_stance`): a known rigid foot rolling on the ground.

The test bed: the generator's human-like foot (`keypoints.synthetic.foot.human_foot`: heel
pivot, small heel arc, rounded sole, toe rocker) rolled without slip by `footdesign.rollover`
through −0.3…0.5 rad with a non-uniform rolling speed; its heel and toe keypoints 10–15 mm
above the sole (`foot_keypoints_cs2`); the given ground line through those keypoints, so
15 mm above the real ground; a hip on a leg whose knee flexes in mid-stance; Gaussian noise in
pixels with 5 % of the keypoints at 6 × the SD (heavy tails), at 229 px/m (a 1.75 m walker
400 px tall, the middle of the issue's 300–500 px), six stances per leg. Tolerances are the
measured means and 90 % quantiles over 10 legs (60 stances) rounded up, stated at each test.
"""

from __future__ import annotations

import numpy as np
import pytest

from footdesign import rollover
from keypoints.errors import NoStanceError, ParameterError
from keypoints.synthetic.foot import foot_keypoints_cs2, human_foot
from keypoints.trajectory import rigid_pose as rp
from keypoints.trajectory.rigid_foot import (
    FusedStance,
    FusionParams,
    StanceInput,
    fuse_stance,
    fuse_stances,
)

FOOT = human_foot()
KEYPOINTS_CS2 = foot_keypoints_cs2(FOOT, (-0.3, 0.5))  # heel, big toe, small toe
GROUND_M = -0.015  # the real ground in the given frame: the line through the keypoints is above


def rolling_stance(*, seed: int, noise_px: float = 2.0, px_per_m: float = 229.0,
                   fps: float = 30.0, stance_s: float = 0.62, tail: float = 0.05,
                   slide_m: float = 0.0) -> dict:
    """One stance of FOOT rolling on y = GROUND_M, noisy keypoints and the truth (heights)."""
    rng = np.random.default_rng(seed)
    n = int(round(stance_s * fps)) + 1
    t = np.arange(n) / fps
    tau = t / t[-1]
    gamma = -0.3 + 0.8 * (tau + 0.1 * np.sin(2 * np.pi * tau) / (2 * np.pi))
    r = rollover(FOOT, gamma)
    ankle = np.column_stack([r.ankle_x_m + slide_m * tau, r.ankle_y_m])  # height above ground
    feet = ankle[:, None] + rp.rotate(KEYPOINTS_CS2, gamma)
    theta = -0.3 + 0.6 * tau
    length = 0.98 - 0.03 * np.sin(np.pi * tau)  # the knee flexes in mid-stance
    hip = ankle + length[:, None] * np.column_stack([np.sin(theta), np.cos(theta)])
    given = {"ankle": ankle, "heel": feet[:, 0], "big_toe": feet[:, 1],
             "small_toe": feet[:, 2], "hip": hip}
    noisy = {}
    for name, xy in given.items():
        sd = noise_px / px_per_m * np.where(rng.random(n) < tail, 6.0, 1.0)
        noisy[name] = xy + [0.0, GROUND_M] + sd[:, None] * rng.standard_normal(xy.shape)
    return {"t": t, "points": noisy, "ankle": ankle, "theta": theta, "gamma": gamma}


def leg(seed: int, **kwargs) -> list[dict]:
    """Six stances of one leg."""
    return [rolling_stance(seed=100 * seed + k, **kwargs) for k in range(6)]


def errors(fused: FusedStance, case: dict) -> tuple[float, float]:
    """RMS ankle-height error (m, above the real ground) and RMS leg-angle error (rad)."""
    dy = fused.ankle_xy_m[:, 1] - case["ankle"][:, 1]
    dtheta = fused.leg_angle_rad - case["theta"]
    return float(np.sqrt(np.mean(dy**2))), float(np.sqrt(np.mean(dtheta**2)))


def leg_errors(seeds: range, **kwargs) -> tuple[np.ndarray, np.ndarray, list[FusedStance]]:
    """Per-stance height (mm) and leg-angle (°) errors over several legs."""
    heights, angles, fused_all = [], [], []
    for seed in seeds:
        cases = leg(seed, **kwargs)
        fused = fuse_stances([StanceInput(c["t"], c["points"]) for c in cases])
        for f, c in zip(fused, cases, strict=True):
            h, a = errors(f, c)
            heights.append(1e3 * h)
            angles.append(np.degrees(a))
        fused_all += list(fused)
    return np.array(heights), np.array(angles), fused_all


def test_noise_free_leg_is_reproduced_and_the_ground_found():
    cases = leg(0, noise_px=1e-4, tail=0.0)
    fused = fuse_stances([StanceInput(c["t"], c["points"]) for c in cases])
    assert {f.method for f in fused} == {"rigid_rolling"}
    for f, c in zip(fused, cases, strict=True):
        height, angle = errors(f, c)
        assert height < 2e-4 and angle < 2e-4  # tabulated rolling model: 0.04 mm measured
        assert f.ground_m == pytest.approx(GROUND_M, abs=2e-4)
        offset = f.foot_angle_rad - c["gamma"]  # the gauge: a constant
        assert np.ptp(offset) < 2e-3
        assert np.all(np.diff(f.foot_angle_rad) > 0)


def test_targets_at_2px_30fps():
    """Measured over 60 stances: height 2.3 mm mean, q90 3.0; leg angle 0.46°, q90 0.73°.

    The issue's 2 mm is met at 1.5 px (next test) and at 2 px for a 500 px walker; at 2 px and
    400 px it is 2.3 mm: a shortfall, stated (per-stance foot-angle noise × the heel lever).
    """
    heights, angles, fused = leg_errors(range(10), noise_px=2.0)
    assert {f.method for f in fused} == {"rigid_rolling"}
    assert heights.mean() < 2.5 and np.quantile(heights, 0.9) < 3.4
    assert angles.mean() < 1.0 and np.quantile(angles, 0.9) < 1.0
    grounds = np.array([f.ground_m for f in fused[::6]])  # one per leg
    assert np.abs(grounds - GROUND_M).max() < 5e-3  # ±1.5 mm SD measured


def test_targets_at_1p5px_and_at_2px_for_a_500px_walker():
    """Measured: 1.5 px, 400 px: 1.75 mm (q90 2.6); 2 px, 500 px (286 px/m): 1.85 (q90 2.7)."""
    heights, angles, _ = leg_errors(range(10), noise_px=1.5)
    assert heights.mean() < 2.0 and np.quantile(heights, 0.9) < 3.0
    assert angles.mean() < 1.0
    heights, angles, _ = leg_errors(range(10), noise_px=2.0, px_per_m=286.0)
    assert heights.mean() < 2.0 and np.quantile(heights, 0.9) < 3.0
    assert angles.mean() < 1.0


def test_targets_at_3px():
    """Measured over 60 stances: height 3.1 mm mean, q90 4.3; leg angle 0.65°, q90 1.07°."""
    heights, angles, _ = leg_errors(range(10), noise_px=3.0)
    assert heights.mean() < 4.0 and np.quantile(heights, 0.9) < 5.0
    assert angles.mean() < 2.0 and np.quantile(angles, 0.9) < 2.0


@pytest.mark.parametrize("fps", [50.0, 60.0])
def test_other_frame_rates(fps):
    """Measured at 2 px: 50 fps 2.3 mm (q90 3.4), 60 fps 2.2 mm (q90 3.5); leg ≈ 0.3°."""
    heights, angles, _ = leg_errors(range(6), noise_px=2.0, fps=fps)
    assert heights.mean() < 2.6 and np.quantile(heights, 0.9) < 4.0
    assert angles.mean() < 0.6


def test_fusion_beats_the_raw_ankle_and_one_stance_alone():
    cases = leg(3)
    together = fuse_stances([StanceInput(c["t"], c["points"]) for c in cases])
    alone = [fuse_stance(c["t"], c["points"]) for c in cases]
    raw = [np.sqrt(np.mean((c["points"]["ankle"][:, 1] - GROUND_M - c["ankle"][:, 1]) ** 2))
           for c in cases]
    joint = [errors(f, c)[0] for f, c in zip(together, cases, strict=True)]
    single = [errors(f, c)[0] for f, c in zip(alone, cases, strict=True)]
    assert np.mean(joint) < 0.3 * np.mean(raw)  # the raw ankle is also 15 mm off the ground
    assert np.mean(joint) < np.mean(single)


def test_short_stances_with_missing_points():
    """8 samples a stance (0.23 s at 30 fps), 10 % of the foot keypoints missing."""
    rng = np.random.default_rng(5)
    cases = leg(4, stance_s=7 / 30)
    inputs = []
    for c in cases:
        points = {k: v.copy() for k, v in c["points"].items()}
        for name in ("ankle", "heel", "big_toe", "small_toe"):
            points[name][rng.random(len(c["t"])) < 0.1] = np.nan
        inputs.append(StanceInput(c["t"], points))
    fused = fuse_stances(inputs)
    heights = [errors(f, c)[0] for f, c in zip(fused, cases, strict=True)]
    assert all(len(f.ankle_xy_m) == 8 and np.isfinite(f.ankle_xy_m).all() for f in fused)
    assert np.mean(heights) < 7e-3  # 4.8 mm measured: 8 samples hold little of the ground


def test_swapped_frames_are_outliers():
    """Two frames of a stance show the other (swing) foot: the fit hardly moves."""
    cases = leg(4)
    inputs = [StanceInput(c["t"], c["points"]) for c in cases]
    clean = fuse_stances(inputs)
    swapped = {k: v.copy() for k, v in cases[0]["points"].items()}
    for name in ("ankle", "heel", "big_toe", "small_toe"):
        swapped[name][8:10] += [0.35, 0.12]  # the swing foot, ahead and up
    fused = fuse_stances([StanceInput(cases[0]["t"], swapped), *inputs[1:]])
    before = np.array([errors(f, c)[0] for f, c in zip(clean, cases, strict=True)])
    after = np.array([errors(f, c)[0] for f, c in zip(fused, cases, strict=True)])
    assert after[0] < before[0] + 1.5e-3  # measured: 4.1 → 5.1 mm
    assert np.all(after[1:] < before[1:] + 5e-4)  # the other stances: no worse


def test_a_sliding_foot_is_not_forced_to_roll():
    """A foot sliding 40 mm over the stance is no rolling foot: the free rigid fit is kept.

    (As rolling it would need a line 65 mm below the ground line, beyond two prior SDs.)
    """
    cases = leg(6, noise_px=1.0, slide_m=0.04)
    fused = fuse_stances([StanceInput(c["t"], c["points"]) for c in cases])
    assert {f.method for f in fused} == {"rigid_foot"}
    assert all(f.ground_m == 0.0 for f in fused)


def test_ankle_only_falls_back_to_the_ankle_spline():
    case = rolling_stance(seed=1, noise_px=1.0, tail=0.0)
    fused = fuse_stance(case["t"], {k: case["points"][k] for k in ("ankle", "hip")})
    assert fused.method == "ankle_spline"
    assert np.isnan(fused.foot_angle_rad).all() and fused.ground_m == 0.0
    dy = fused.ankle_xy_m[:, 1] - GROUND_M - case["ankle"][:, 1]
    assert np.sqrt(np.mean(dy**2)) < 1.0 / 229.0  # below one pixel of noise


def test_confidences_down_weight_a_bad_keypoint():
    case = rolling_stance(seed=2, noise_px=1.0, tail=0.0)
    points = dict(case["points"])
    points["heel"] = points["heel"] + np.random.default_rng(0).normal(0, 0.05, (len(case["t"]),
                                                                             2))
    confidence = {k: np.full(len(case["t"]), 0.9) for k in points}
    confidence["heel"] = np.full(len(case["t"]), 0.01)
    weighted = fuse_stance(case["t"], points, confidence)
    plain = fuse_stance(case["t"], points)
    assert errors(weighted, case)[0] < errors(plain, case)[0]


def test_a_noisy_keypoint_is_down_weighted_by_its_own_noise():
    """A heel with 50 mm noise (15× the others'), at full confidence: weighted by its own
    residual noise in the free fits (``keypoint_noise_weights``, `rigid_leg.keypoint_precision`,
    (σ / σₖ)² ≈ 0.01 here) it costs nothing against leaving it out. Over seeds 0–3 the mean
    height error is 2.31 mm against 2.45 mm without the heel and 7.5 mm weighted like the
    others; one stance's errors differ by ±0.8 mm between fits of the same data, their mean
    over 4 by ~0.4 mm."""
    by_noise = FusionParams(keypoint_noise_weights=True)
    weighted, plain, without = [], [], []
    for seed in range(4):
        case = rolling_stance(seed=seed, noise_px=1.0, tail=0.0)
        points = dict(case["points"])
        points["heel"] = points["heel"] + np.random.default_rng(0).normal(
            0, 0.05, (len(case["t"]), 2))
        weighted.append(errors(fuse_stance(case["t"], points, params=by_noise), case)[0])
        plain.append(errors(fuse_stance(case["t"], points), case)[0])
        no_heel = {k: v for k, v in points.items() if k != "heel"}
        without.append(errors(fuse_stance(case["t"], no_heel, params=by_noise), case)[0])
    assert np.mean(weighted) < np.mean(without) + 0.0005
    assert np.mean(plain) > np.mean(weighted) + 0.002


def test_bad_inputs_are_named():
    case = rolling_stance(seed=0)
    with pytest.raises(ParameterError, match="no 'hip'"):
        fuse_stance(case["t"], {"ankle": case["points"]["ankle"]})
    with pytest.raises(ParameterError, match="strictly increasing"):
        fuse_stance(case["t"][::-1], case["points"])
    with pytest.raises(ParameterError, match=r"points_m\['heel'\] has shape \(3, 2\)"):
        fuse_stance(case["t"], dict(case["points"], heel=np.zeros((3, 2))))
    hidden = dict(case["points"], hip=np.full_like(case["points"]["hip"], np.nan))
    with pytest.raises(NoStanceError, match="the hip is seen in 0 of"):
        fuse_stance(case["t"], hidden)
    with pytest.raises(ParameterError, match="passes must be > 0"):
        FusionParams(passes=0)
    with pytest.raises(ParameterError, match="unknown key"):
        FusionParams.from_dict({"window": 3})
