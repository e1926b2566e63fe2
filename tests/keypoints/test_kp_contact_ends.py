"""A stance's end samples in the air are cut, the ones on the floor kept (issue 9)."""

from __future__ import annotations

import numpy as np
import pytest

from keypoints.errors import ParameterError
from keypoints.trajectory.contact_ends import ContactEndParams, cut_ends, off_contact_ends

_M = 20  # samples of a stance at 25–30 fps


def _stance(rng: np.random.Generator, sd_m: float, first_m: float = 0.0, last_m: float = 0.0
            ) -> dict[str, np.ndarray]:
    """Heel on the floor for the first half, big toe for the second, each sd_m noise.

    The other point 30 mm up (the rocker: heel and toe never both on the floor at once);
    ``first_m`` and ``last_m`` lift the whole foot at the first and last sample.
    """
    x = np.linspace(-0.05, 0.2, _M)
    heel_y = np.where(np.arange(_M) < _M // 2, 0.0, 0.03) + rng.normal(0.0, sd_m, _M)
    toe_y = np.where(np.arange(_M) < _M // 2, 0.03, 0.0) + rng.normal(0.0, sd_m, _M)
    lift = np.zeros(_M)
    lift[0], lift[-1] = first_m, last_m
    ankle = np.column_stack([x, np.full(_M, 0.08) + lift])
    return {"ankle": ankle, "heel": np.column_stack([x - 0.05, heel_y + lift]),
            "big_toe": np.column_stack([x + 0.2, toe_y + lift])}


def test_a_foot_in_the_air_at_either_end_is_cut() -> None:
    """The heel 6 SDs above the floor at heel strike, the toe at toe-off: one sample each."""
    rng = np.random.default_rng(0)
    sd = 0.003
    assert off_contact_ends(_stance(rng, sd, first_m=6 * sd), ContactEndParams()) == (1, 0)
    assert off_contact_ends(_stance(rng, sd, last_m=6 * sd), ContactEndParams()) == (0, 1)
    assert off_contact_ends(_stance(rng, sd, 6 * sd, 6 * sd), ContactEndParams()) == (1, 1)


def test_feet_on_the_floor_are_kept_within_the_false_alarm_rate() -> None:
    """400 end samples on the floor at 3 mm noise: about 0.13 % one-sided beyond 3 SDs.

    The SD is estimated from 20 samples (its MAD of second differences scatters by ~25 %), so
    the rate is above the Gaussian 0.13 %, still below 2 %: at most 8 of 400.
    """
    rng = np.random.default_rng(1)
    cuts = sum(sum(off_contact_ends(_stance(rng, 0.003), ContactEndParams()))
               for _ in range(200))
    assert cuts <= 8


def test_noise_free_ends_within_the_floor_height_are_kept() -> None:
    """No noise: the SD is 0, and an end 3 mm up (under ``floor_m`` 5 mm) stays, 8 mm goes."""
    rng = np.random.default_rng(2)
    assert off_contact_ends(_stance(rng, 0.0, 0.003, 0.003), ContactEndParams()) == (0, 0)
    assert off_contact_ends(_stance(rng, 0.0, 0.008, 0.008), ContactEndParams()) == (1, 1)


def test_short_stances_and_ankles_only_are_left_alone() -> None:
    """Fewer than 5 samples left after the cut, or no foot keypoints: nothing cut."""
    rng = np.random.default_rng(3)
    short = {k: v[:6].copy() for k, v in _stance(rng, 0.0, 0.02, 0.0).items()}
    short["heel"][-1, 1] += 0.02  # both ends up: 4 samples would be left
    assert off_contact_ends(short, ContactEndParams()) == (0, 0)
    ankles = {"ankle": _stance(rng, 0.0, 0.02, 0.02)["ankle"]}
    assert off_contact_ends(ankles, ContactEndParams()) == (0, 0)


def test_cut_ends_and_parameters() -> None:
    """`cut_ends` slices both ends; bad parameters are a `ParameterError`."""
    assert cut_ends(np.arange(6), 1, 1).tolist() == [1, 2, 3, 4]
    assert cut_ends(np.arange(6), 0, 0).tolist() == list(range(6))
    with pytest.raises(ParameterError):
        ContactEndParams(sigmas=0.0)


def test_an_end_above_the_floor_with_its_neighbour_is_kept() -> None:
    """The two first samples 6 SDs up: the floor there is off, not the contact (nothing cut)."""
    rng = np.random.default_rng(4)
    sd = 0.003
    points = _stance(rng, sd, first_m=6 * sd)
    for key in ("ankle", "heel", "big_toe"):
        points[key][1, 1] += 6 * sd
    assert off_contact_ends(points, ContactEndParams()) == (0, 0)
