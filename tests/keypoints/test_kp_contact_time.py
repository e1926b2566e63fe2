"""Sub-frame contact instants from the swing samples next to a stance's ends (issue 9)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import keypoints as kp
from keypoints.errors import ParameterError
from keypoints.synthetic import generate, write_openpose
from keypoints.synthetic.cases import case
from keypoints.trajectory.contact_time import (
    ContactTimeParams,
    SwingSide,
    contact_instant,
    hinge_sd,
    time_cut,
)

_DT_S = 0.04  # 25 fps


def _window(tc_s: float, speed_m_s: float, *, rising: bool, n: int = 6) -> tuple[np.ndarray, ...]:
    """Six samples 40 ms apart around a contact at ``tc_s``: the point moves at ``speed_m_s``
    off the floor on the swing side and rests at 0 on the other."""
    t = np.arange(n) * _DT_S
    y = speed_m_s * np.maximum(0.0, (t - tc_s) if rising else (tc_s - t))
    return t, y


@pytest.mark.parametrize("rising", [False, True])
def test_noise_free_hinge_is_exact(rising: bool) -> None:
    """A descending (rising) point crossing the floor at 0.098 s: the instant to 1 µs."""
    t, y = _window(0.098, 0.6, rising=rising)
    found = contact_instant(t, y, 0.003, rising=rising)
    assert found is not None
    assert found.t_s == pytest.approx(0.098, abs=1e-6)
    assert found.speed_m_s == pytest.approx(0.6, rel=1e-6)
    assert found.level_m == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("rising", [False, True])
def test_noisy_instant_scatters_as_its_stated_sd(rising: bool) -> None:
    """0.6 m/s through the floor mid-window, 4 mm noise (3 px at 25 fps): 400 trials.

    The error over the stated SD: mean within ±0.25 (400 trials, the ratio's SD ~1.2: 4
    standard errors), 60–76 % of trials within 1 SD (68 % ± 4 binomial SEs of 2.3 %), at
    least 85 % within 2. The stated SD is the Jacobian's at the fit, asymptotic: with 6
    samples, a kink and the speed estimated from 3 of them, the ratio's RMS is 1.0–1.35 over
    contact instants across the window (1000 trials each; 1.2–1.3 mid-window), its tails
    heavier than Gaussian (84–97 % within 2 SDs): the bound on the RMS is 0.9–1.45. The stated
    SD is ~0.2 frame here: the brief's 0.15–0.3 frame.
    """
    rng = np.random.default_rng(5)
    t, y = _window(0.098, 0.6, rising=rising)
    z, sd = [], []
    for _ in range(400):
        found = contact_instant(t, y + rng.normal(0.0, 0.004, t.size), 0.004, rising=rising)
        assert found is not None
        z.append((found.t_s - 0.098) / found.sd_s)
        sd.append(found.sd_s / _DT_S)
    zs = np.array(z)
    assert abs(zs.mean()) < 0.25
    assert 0.9 < np.sqrt(np.mean(zs**2)) < 1.45
    assert 0.60 < np.mean(np.abs(zs) < 1.0) < 0.76
    assert np.mean(np.abs(zs) < 2.0) > 0.85
    assert 0.1 < np.median(sd) < 0.3


def test_no_instant_without_motion_or_samples() -> None:
    """A point that never leaves the floor (s ≤ 0), too few samples, unknown noise: None."""
    t = np.arange(6) * _DT_S
    assert contact_instant(t, np.zeros(6) - 0.001 * t, 0.003, rising=True) is None
    assert contact_instant(t[:3], np.zeros(3), 0.003, rising=True) is None
    assert contact_instant(t, np.ones(6), float("nan"), rising=True) is None
    assert hinge_sd(t, -1.0, 0.5, 0.003, rising=True)[0] == float("inf")  # all samples moving
    with pytest.raises(ParameterError):
        ContactTimeParams(swing_samples=1)


def _stance_and_swing(strike_s: float, off_s: float, noise_m: float, seed: int,
                      heel: bool = True) -> tuple[np.ndarray, dict[str, np.ndarray], SwingSide,
                                                  SwingSide]:
    """A 25 fps stance of samples 0.0–0.64 s, its heel (or toes only) landing at ``strike_s``
    at 0.6 m/s and its toe leaving at ``off_s`` at 0.8 m/s, three swing samples each side.

    The foot moves as one body in swing (heel and toe descend, then rise, together); in stance
    the heel rests for the first half and the toe for the second, the other end 30 mm up."""
    rng = np.random.default_rng(seed)
    t = np.arange(-3, 20) * _DT_S
    swing = 0.6 * np.maximum(0.0, strike_s - t) + 0.8 * np.maximum(0.0, t - off_s)
    heel_y = swing + np.where(t > 0.4, 0.03, 0.0)  # the rocker: one end up in stance
    toe_y = swing + np.where(t < 0.2, 0.03, 0.0)
    pts = {"heel": heel_y, "big_toe": toe_y} if heel else {"big_toe": toe_y}
    pts = {k: np.column_stack([t, v + rng.normal(0.0, noise_m, t.size)]) for k, v in pts.items()}
    side = [{k: v[rows] for k, v in pts.items()} for rows in (slice(0, 3), slice(20, 23))]
    stance = {k: v[3:20] for k, v in pts.items()}
    return (t[3:20], stance, SwingSide(t[:3], side[0]), SwingSide(t[20:], side[1]))


def test_a_known_off_contact_end_sample_is_cut() -> None:
    """The heel lands 0.6 frame after the first sample (14 mm up there), the toe leaves 0.6
    frame before the last (19 mm up): both cut at 2 mm noise; contacts 0.2 frame outside the
    ends (the samples on the floor) cut nothing; without a heel the heel strike is untested."""
    params = ContactTimeParams()
    late = 0.6 * _DT_S
    assert time_cut(*_stance_and_swing(late, 0.64 - late, 0.002, 0), params) == (1, 1)
    early = 0.2 * _DT_S
    assert time_cut(*_stance_and_swing(-early, 0.64 + early, 0.002, 1), params) == (0, 0)
    assert time_cut(*_stance_and_swing(late, 0.64 - late, 0.002, 2, heel=False),
                    params) == (0, 1)


def test_on_floor_ends_kept_within_the_false_alarm_rate() -> None:
    """Contacts exactly at the end samples, 3 mm noise, 200 stances (400 ends): contact at an
    end sample is rejected by the LR test at 2 σ one-sided 2.3 % of the time (9 expected,
    binomial SD 3): at most 16."""
    params = ContactTimeParams()
    cuts = sum(sum(time_cut(*_stance_and_swing(0.0, 0.64, 0.003, seed), params))
               for seed in range(200))
    assert cuts <= 16


def test_a_resting_side_still_descending_cuts_nothing() -> None:
    """The heel lands 0.6 frame after the first sample, but the stance's lowest point keeps
    sinking after it, 8 mm a sample (2 mm noise): the hinge's resting level lies far below the
    floor, the flat-level model does not hold there, and nothing is cut at heel strike (with a
    resting stance the same landing is cut: `test_a_known_off_contact_end_sample_is_cut`)."""
    late = 0.6 * _DT_S
    t, stance, before, after = _stance_and_swing(late, 0.64, 0.002, 3)
    sink = np.zeros_like(t)
    sink[1:4] = -0.008 * np.arange(1, 4)
    stance["heel"] = stance["heel"] + np.column_stack([np.zeros_like(t), sink])
    assert time_cut(t, stance, before, after, ContactTimeParams())[0] == 0


def test_fps_25_cut_samples_are_off_contact(tmp_path: Path) -> None:
    """Round trip on the generator's ``fps_25`` seed 2 (rigid human foot, 25 fps): every end
    sample cut lies outside its true stance, and more than the height rule's 3 are cut (5 at
    this commit)."""
    spec = case("fps_25", 2)
    seq = generate(spec)
    write_openpose(seq, tmp_path)
    tracks = kp.track_walker(kp.read_openpose(tmp_path, fps=spec.fps), kp.CleanParams())
    traj = kp.extract_trajectories(
        tracks, kp.TrajectoryParams(subject_leg_length_m=spec.leg_length_m))
    cut = 0
    for stance, row in zip(traj.stances, traj.info.stance_events, strict=True):
        true = [(t0, t1) for leg, t0, t1 in seq.truth.stances if leg == stance.leg
                and abs(t0 - stance.t_s[0]) < 0.1]
        first, last = row["off_contact_samples_cut"]
        if not true:
            continue
        t0, t1 = true[0]
        dt = 1.0 / spec.fps
        assert all(stance.t_s[0] - (i + 1) * dt < t0 for i in range(first))
        assert all(stance.t_s[-1] + (i + 1) * dt > t1 for i in range(last))
        cut += first + last
    assert cut >= 4
