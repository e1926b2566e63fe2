"""Stance samples whose labels sit on the passing swing foot (`keypoints.trajectory.planted`)."""

from __future__ import annotations

import numpy as np
import pytest

from keypoints.trajectory.planted import drop_unplanted, forward_fit, smooth_noise_sd, unplanted

# a whole stance of a rigid foot rolling without slip: 20° toe-up to flat about the heel, flat,
# then flat to 30° heel-up about the big toe; ankle 80 mm up and 50 mm ahead of the heel, big
# toe 180 mm ahead (m), 24 samples
_BODY = {"heel": (0.0, 0.0), "ankle": (0.05, 0.08), "big_toe": (0.18, 0.0)}
_ANGLES = np.radians(np.concatenate([np.linspace(20.0, 0.0, 8), np.zeros(4),
                                     np.linspace(0.0, -30.0, 12)]))
_STUCK, _GLIDE = [11, 12, 13], {14: 2 / 3, 15: 1 / 3}


def _planted_foot(noise_m: float, seed: int = 0) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    c, s = np.cos(_ANGLES), np.sin(_ANGLES)
    toe = np.array(_BODY["big_toe"])
    pivot = np.where((_ANGLES < 0)[:, None], toe - np.column_stack([c, s]) * toe[0], 0.0)
    out = {}
    for key, (bx, by) in _BODY.items():
        local = np.column_stack([c * bx - s * by, s * bx + c * by])
        xy = np.where((_ANGLES < 0)[:, None], local + pivot, local)
        out[key] = xy + rng.normal(0.0, noise_m, xy.shape)
    return out


def _stuck(points: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The labels on a swing foot 150 mm ahead and 120 mm up, then gliding back."""
    out = {k: v.copy() for k, v in points.items()}
    lift = np.array([0.15, 0.12])
    for xy in out.values():
        xy[_STUCK] += lift
        for i, w in _GLIDE.items():
            xy[i] += w * lift
    return out


def test_the_rolling_foot_is_rigid_and_planted() -> None:
    p = _planted_foot(0.0)
    assert np.allclose(np.linalg.norm(p["ankle"] - p["heel"], axis=1), np.hypot(0.05, 0.08))
    assert np.allclose(np.linalg.norm(p["big_toe"] - p["heel"], axis=1), 0.18)
    lowest = np.minimum(p["heel"][:, 1], p["big_toe"][:, 1])
    assert np.allclose(lowest, 0.0, atol=1e-12) and np.all(np.diff(p["ankle"][:, 0]) >= -1e-12)


@pytest.mark.parametrize("seed", range(8))
def test_a_planted_foot_loses_nothing(seed: int) -> None:
    assert not unplanted(_planted_foot(0.003, seed), sigmas=4.0, floor_m=0.02).any()


@pytest.mark.parametrize("seed", range(8))
def test_the_stuck_and_gliding_samples_are_dropped(seed: int) -> None:
    out, dropped = drop_unplanted(_stuck(_planted_foot(0.003, seed)), sigmas=4.0, floor_m=0.02)
    gone = np.isnan(out["ankle"][:, 0])
    # stuck: 120 mm up, 40 SDs; gliding: 100 and 65 mm from the planted foot, ≥ 20 SDs
    assert np.flatnonzero(gone).tolist() == _STUCK + list(_GLIDE) and dropped == 5
    for key in ("heel", "big_toe"):
        assert np.array_equal(np.isnan(out[key][:, 0]), gone)


@pytest.mark.parametrize("seed", range(8))
def test_a_short_glide_of_the_whole_foot_is_dropped(seed: int) -> None:
    """A third gliding sample 15 mm (5 noise SDs) ahead, level: every foot label moves with it.

    Each keypoint's x against its own forward-only path, averaged over the foot (every point
    of a foot rolling forward moves forward), has half the ankle's noise: the ankle's x alone
    against the lowest point's spread caught it on 1 of these 8 seeds.
    """
    points = _stuck(_planted_foot(0.003, seed))
    for xy in points.values():
        xy[16] += np.array([0.015, 0.0])
    gone = unplanted(points, sigmas=4.0, floor_m=0.02)
    assert np.flatnonzero(gone).tolist() == [*_STUCK, *_GLIDE, 16]


def test_without_contact_points_nothing_is_dropped() -> None:
    points = _stuck(_planted_foot(0.003))
    out, dropped = drop_unplanted({"ankle": points["ankle"]}, sigmas=4.0, floor_m=0.02)
    assert dropped == 0 and np.isfinite(out["ankle"]).all()


def test_forward_fit_is_the_median_like_monotone_fit() -> None:
    x = np.linspace(0.0, 0.1, 15)
    assert np.allclose(forward_fit(x), x)
    jumped = x.copy()
    jumped[7] += 0.2  # one sample far ahead: L1 keeps the path, least squares would not
    fit = forward_fit(jumped)
    # the L1 optimum pools the jump with its successor at any level in [x8, x9]: elsewhere exact
    assert np.allclose(np.delete(fit, [7, 8]), np.delete(x, [7, 8]), atol=1e-6)
    assert x[8] - 1e-6 <= fit[8] <= x[9] + 1e-6
    assert np.mean((np.delete(fit, 7) - np.delete(x, 7)) ** 2) < 1e-5  # least squares: 3.3e-4


def test_smooth_noise_sd_recovers_white_noise_on_a_smooth_path() -> None:
    rng = np.random.default_rng(1)
    t = np.linspace(0.0, 1.0, 400)
    v = 0.05 * np.sin(2 * np.pi * t) + rng.normal(0.0, 0.003, t.size)
    # MAD-based SD of 398 correlated second differences: ~8 % standard error
    assert smooth_noise_sd(v) == pytest.approx(0.003, rel=0.25)
    assert np.isnan(smooth_noise_sd(np.array([0.0, 1.0, np.nan])))
