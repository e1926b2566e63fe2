"""Toe-off without a toe point (`keypoints.trajectory.toe_rocker`, issue 9).

Analytic cases: the generator's human foot (`FOOT_VARIANTS["human"]`, heel pivot, rounded sole,
toe rocker) rolled to a linear leg angle (`keypoints.synthetic.rolling.roll`, Eqs. 7–12), the
hip on the leg line, then a swing that leaves the toe at a known instant with the ankle
accelerating forward at 25 m/s² (the generator's first swing frames: 20–30 m/s²). End to end:
``ankles_only`` (heel and toes absent), whose toe-offs were 6–7 frames early (heel-off).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import keypoints as kp
from keypoints.errors import ParameterError
from keypoints.synthetic import generate, write_openpose
from keypoints.synthetic.cases import case, variant_foot
from keypoints.synthetic.compare import Comparison, compare
from keypoints.synthetic.rolling import roll
from keypoints.synthetic.sequence_spec import SequenceSpec
from keypoints.trajectory.toe_rocker import (
    ROLLING,
    ToeRockerParams,
    residual_sd,
    rocker_end,
    rocker_extra,
    rolling_residual,
)

PX_PER_M = 250.0
RATE_HZ = 30.0
ROLLING_SAMPLES = 17  # stance samples: heel strike … the last sample before toe-off
FIT = 10  # the footfall's samples (the ankle still low); 7 toe-rocker samples follow


def walk(offset_s: float, leg_m: float = 0.98, lift_px: float = 20.0
         ) -> tuple[np.ndarray, np.ndarray]:
    """Ankle and hip (px, forward ground frame) of a rolling stance and its first swing.

    The toe leaves ``offset_s`` after the last rolling sample (0 < offset < 1 / rate); the
    ground line the keypoints give lies ``lift_px`` above the floor (an unknown h).
    """
    dt = 1.0 / RATE_HZ
    t = np.arange(ROLLING_SAMPLES + 6) * dt
    t_off = (ROLLING_SAMPLES - 1) * dt + offset_s
    omega = 0.65 / t_off  # θ from −0.3 to 0.35 rad over the stance
    rolled = roll(variant_foot("human"), -0.3 + omega * np.minimum(t, t_off))
    ankle = np.column_stack([rolled.ankle_x_m, rolled.ankle_y_m])
    gone = np.maximum(t - t_off, 0.0)
    ankle = ankle + np.column_stack([0.15 * gone + 12.5 * gone**2, 0.25 * gone + 8.0 * gone**2])
    theta = -0.3 + omega * np.minimum(t, t_off) + 0.5 * omega * gone
    hip = ankle + leg_m * np.column_stack([np.sin(theta), np.cos(theta)])
    shift = np.array([0.0, lift_px / PX_PER_M])
    return ankle * PX_PER_M - shift, hip * PX_PER_M - shift


def test_rolling_residual_is_zero_while_the_foot_rolls() -> None:
    """Noise-free: the residual stays within 0.3 px (the trapezoid's error over a frame's
    roll) over all rolling samples, the toe rocker's included, and leaves it after."""
    ankle, hip = walk(0.5 / RATE_HZ)
    r = rolling_residual(ankle, hip, FIT)
    assert np.abs(r[:ROLLING_SAMPLES]).max() < 0.3
    assert r[ROLLING_SAMPLES + 1] > 5.0


@pytest.mark.parametrize("offset", [0.2, 0.5, 0.8])
def test_noise_free_toe_off_is_the_last_rolling_sample_or_the_next(offset: float) -> None:
    """The first swing sample is ``offset`` frames after the toe leaves: found off the path
    from ~0.5 frame on (25 m/s² × (0.5 / 30 s)² / 2 = 3.5 mm, the 0.5 px floor × 3)."""
    ankle, hip = walk(offset / RATE_HZ)
    r = rolling_residual(ankle, hip, FIT)
    extra = rocker_end(r, FIT, residual_sd(r, ankle[:, 0], FIT, 0.5), ToeRockerParams())
    assert extra is not None
    assert FIT + extra - 1 in (ROLLING_SAMPLES - 1, ROLLING_SAMPLES)


def test_noisy_toe_off_within_one_frame() -> None:
    """1 px white noise on ankle and hip (the generator's base case): over 200 draws and
    toe-off offsets uniform in a frame, the toe-off sample lies within one sample of the
    true one's nearest in ≥ 96 % (measured 97.6 % over 500; the last sample in contact is
    taken, so −1 where the toe leaves in a frame's second half; −2 from the √D
    extrapolation's scatter, and this swing's 0.15 m/s velocity jump bends √D and places
    t_c early), never more than two early (a noise sample taken for the departure would be
    3–7 early) nor late."""
    rng = np.random.default_rng(0)
    errors = []
    for _ in range(200):
        offset = rng.uniform(0.0, 1.0)
        ankle, hip = walk(offset / RATE_HZ)
        ankle = ankle + rng.normal(0.0, 1.0, ankle.shape)
        hip = hip + rng.normal(0.0, 1.0, hip.shape)
        extra = rocker_extra(ankle, hip, FIT, RATE_HZ, ToeRockerParams())
        assert extra is not None
        true = ROLLING_SAMPLES - 1 + round(offset)
        errors.append(FIT + extra - 1 - true)
    errors_arr = np.array(errors)
    assert errors_arr.min() >= -2 and errors_arr.max() <= 2
    assert np.mean(np.abs(errors_arr) <= 1) >= 0.96


def test_no_departure_is_no_decision() -> None:
    """A foot that rolls throughout the searched span: None (Zeni's or the footfall's end
    decides); an ankle off the path at once: 0 samples added."""
    ankle, hip = walk(0.5 / RATE_HZ)
    r = rolling_residual(ankle, hip, FIT)
    sd = residual_sd(r, ankle[:, 0], FIT, 0.5)
    assert rocker_end(r[:ROLLING_SAMPLES], FIT, sd, ToeRockerParams()) is None
    assert rocker_end(r, ROLLING_SAMPLES, sd, ToeRockerParams()) in (0, 1)
    assert np.isnan(rolling_residual(ankle[:4], hip[:4], 4)).all()  # too few to fit h


def test_parameters_are_checked() -> None:
    with pytest.raises(ParameterError):
        ToeRockerParams(confirm=0)
    with pytest.raises(ParameterError):
        ToeRockerParams(sigmas=-1.0)


def extracted(spec: SequenceSpec, folder: Path) -> tuple[Comparison, kp.StanceTrajectories]:
    """Write, track and cut a sequence as the pipeline does; compare it with its truth."""
    seq = generate(spec)
    write_openpose(seq, folder)
    tracks = kp.track_walker(kp.read_openpose(folder, fps=spec.fps), kp.CleanParams())
    traj = kp.extract_trajectories(
        tracks, kp.TrajectoryParams(subject_leg_length_m=spec.leg_length_m))
    return compare(traj, seq.truth, tolerance_s=0.1), traj


def test_ankles_only_toe_offs_within_one_frame(tmp_path: Path) -> None:
    """``ankles_only`` seed 0: every stance matched, both events within one frame (toe-offs
    were 6–7 frames early), each toe-off decided by the rolling test, Zeni's cross-check
    (the ankle for the toe) given and within 3 frames of it."""
    c, traj = extracted(case("ankles_only"), tmp_path)
    assert c.n_found == c.n_matched == c.n_true == 7
    assert c.event_error_max_frames <= 1
    for row in traj.info.stance_events:
        assert row["toe_off_method"] == ROLLING
        assert row["zeni_toe_off_offset_frames"] is not None
        assert abs(row["zeni_toe_off_offset_frames"]) <= 3


def test_knee_flexion_without_toes(tmp_path: Path) -> None:
    """The same with knees flexing in stance and double support (``knee_flexion`` with the
    heel and toes absent, a `SequenceSpec` built here): toe-offs within one frame."""
    spec = replace(case("knee_flexion"), absent_points=("Heel", "BigToe", "SmallToe"))
    c, _ = extracted(spec, tmp_path)
    assert c.n_found == c.n_matched == c.n_true
    assert max(map(abs, c.toe_off_errors)) <= 1
