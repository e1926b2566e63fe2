"""The step between the two legs' floors, from their fused ankles at equal foot angles.

`keypoints.trajectory.leg_floors`: both feet roll the same h(γ) on one floor, so at the same
foot angle the legs' fused ankle heights differ by the step between the floors their ground
lines put them on. End to end, each leg's ground line, through ~20 raw contact keypoints, is off
by ±1–2 mm, and the small toe (~4 cm lateral) is seen off the leg's floor by perspective.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import keypoints as kp
from keypoints.synthetic import case, generate, write_openpose
from keypoints.synthetic.compare import compare
from keypoints.trajectory.leg_floors import leg_floor_step_m, rolling_confirmed
from keypoints.trajectory.rigid_foot import FusedStance
from keypoints.trajectory.rigid_pose import level_gauge


def _stance(gamma: np.ndarray, floor_m: float, ground_m: float, noise_m: float,
            rng: np.random.Generator, method: str = "rigid_rolling") -> FusedStance:
    """A fused stance whose ankle rolls h(γ) = 0.09 cos γ + 0.02 sin γ above ``floor_m``."""
    y = floor_m + 0.09 * np.cos(gamma) + 0.02 * np.sin(gamma) + rng.normal(0, noise_m, gamma.size)
    n = gamma.size
    ankle = np.column_stack([np.linspace(0, 0.1, n), y - ground_m])  # above the rolling line
    return FusedStance(ankle_xy_m=ankle, hip_xy_m=ankle + [0.0, 0.9], leg_angle_rad=np.zeros(n),
                       foot_angle_rad=gamma, noise_sd_m=0.005, method=method, ground_m=ground_m)


def test_the_step_is_the_floors_difference_whatever_the_rolling_lines() -> None:
    """Four stances a leg, 1 mm noise per sample, 18 samples, the legs sampling the foot
    angles at different phases and ranges: the step back within 0.5 mm (the median of ~20
    bin differences of ~1 mm / √3 noise each), whatever the rolling lines say."""
    rng = np.random.default_rng(3)
    left = [_stance(np.linspace(-0.5, 0.6, 18) + rng.uniform(-0.03, 0.03), -0.012, g, 0.001,
                    rng) for g in (-0.02, -0.015, -0.01, -0.018)]
    right = [_stance(np.linspace(-0.45, 0.7, 17) + rng.uniform(-0.03, 0.03), -0.017, g, 0.001,
                     rng) for g in (-0.011, -0.025, -0.014, -0.02)]
    step = leg_floor_step_m(left, right)
    assert step == pytest.approx(0.005, abs=5e-4)
    assert leg_floor_step_m(right, left) == pytest.approx(-step, abs=5e-4)


def test_no_step_without_rolling_or_a_common_range() -> None:
    rng = np.random.default_rng(0)
    rolled = [_stance(np.linspace(-0.5, 0.6, 18), 0.0, -0.01, 0.001, rng)]
    free = [_stance(np.linspace(-0.5, 0.6, 18), 0.0, 0.0, 0.001, rng, method="rigid_foot")]
    apart = [_stance(np.linspace(0.45, 1.2, 18), 0.0, -0.01, 0.001, rng)]  # 0.15 rad in common
    assert leg_floor_step_m(rolled, free) is None
    assert leg_floor_step_m(rolled, [None]) is None
    assert leg_floor_step_m(rolled, apart) is None


def test_rolling_lines_confirmed_only_by_both_legs_agreeing() -> None:
    """The legs' rolling lines must agree (one sole): 9 cm apart they do not; a leg rolling
    while the other's rolling was rejected must lie within ``lone_m`` of its ground line
    (5 cm below: no; 1.5 cm: yes); a leg without foot points (ankle spline) or no rolling
    at all leaves nothing to contradict."""
    rng = np.random.default_rng(1)
    gamma = np.linspace(-0.5, 0.6, 18)

    def leg(ground_m: float, method: str = "rigid_rolling") -> list[FusedStance | None]:
        return [_stance(gamma, 0.0, ground_m, 0.001, rng, method=method), None]

    def check(by_leg: dict[str, list[FusedStance | None]]) -> bool:
        return rolling_confirmed(by_leg, tolerance_m=0.06, lone_m=0.03)

    free = leg(0.0, "rigid_foot")
    assert check({"L": leg(-0.012), "R": leg(-0.018)})
    assert not check({"L": leg(-0.052), "R": leg(0.041)})
    assert not check({"L": leg(-0.05), "R": free})
    assert check({"L": free, "R": leg(-0.015)})
    assert check({"L": free, "R": leg(0.0, "rigid_foot")})
    assert check({"L": leg(-0.05), "R": leg(0.0, "ankle_spline")})
    assert check({"L": leg(-0.05), "R": []})


def test_the_foot_angle_gauge_ignores_the_small_toe() -> None:
    """The small toe, seen raised by perspective on the far foot, leaves the gauge alone."""
    names = ("ankle", "heel", "big_toe", "small_toe")
    shape = np.array([[0.0, 0.0], [-0.05, -0.06], [0.17, -0.07], [0.14, -0.07]])
    raised = shape + [[0, 0], [0, 0], [0, 0], [0, 0.006]]
    assert level_gauge(raised, names) == pytest.approx(level_gauge(shape, names), abs=1e-12)
    assert level_gauge(shape, names) == pytest.approx(np.arctan2(-0.01, 0.22), abs=1e-12)


def test_stance_heights_over_seeds(tmp_path: Path) -> None:
    """Both walking directions, seeds 0–3, end to end: the mean stance-height RMS is below
    1.9 mm (measured 1.63 mm; 2.37 mm with one shared sole and each leg on its own ground
    line, where the small toe's perspective flips sign with the direction: right → left
    3.7 mm on seed 0); the seeds' own scatter of that mean is ~0.15 mm."""
    rms = []
    for name in ("human_foot", "right_to_left"):
        for seed in range(4):
            spec = case(name, seed)
            seq = generate(spec)
            folder = tmp_path / f"{name}{seed}"
            write_openpose(seq, folder)
            tracks = kp.track_walker(kp.read_openpose(folder, fps=spec.fps), kp.CleanParams())
            traj = kp.extract_trajectories(tracks)
            c = compare(traj, seq.truth)
            assert c.n_found == c.n_matched == c.n_true
            assert all(e["leg_floor_m"] < 0 for e in traj.info.stance_events)
            rms.append(c.height_rms_m)
    assert np.mean(rms) < 0.0019, rms
