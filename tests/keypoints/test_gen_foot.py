"""The human-like synthetic foot: its shape parameters, its rolling and its keypoints."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from keypoints.errors import ParameterError
from keypoints.synthetic import FOOT_VARIANTS, FootSpec, human_foot, roll
from keypoints.synthetic.foot import foot_keypoints_cs2

# The ρ(γ) jumps of the spec are smeared over one table cell (π/3600 rad): the x extent moves
# by at most ½ Σ|Δρ| · cell ≈ 0.52 mm for the default radii, the heights by much less.
CELL_RAD = math.pi / 3600
LENGTH_TOL_M = 0.6e-3


@pytest.mark.parametrize("name", sorted(n for n, s in FOOT_VARIANTS.items()
                                         if not s.plantarflexion_deg))
def test_variant_has_its_length_heel_and_ankle_height(name: str) -> None:
    spec = FOOT_VARIANTS[name]
    foot = human_foot(spec)
    xy = foot.curve_xy_m()
    # the sole → toe angle falls inside a grid cell: the length is off by up to ρ_sole × cell
    tol = max(LENGTH_TOL_M, 1.01 * spec.sole_radius_m * CELL_RAD)
    assert np.ptp(xy[:, 0]) == pytest.approx(spec.length_m, abs=tol)
    assert xy[0, 0] == pytest.approx(-spec.heel_back_m, abs=1e-12)  # the heel end, heel → toe
    assert -xy[:, 1].min() == pytest.approx(spec.ankle_height_m, abs=1e-4)  # h(0)
    assert foot.support(0.0)[0] == pytest.approx(spec.ankle_height_m, abs=1e-4)
    start, end = foot.roll_range_rad
    assert start == pytest.approx(math.radians(spec.roll_start_deg), abs=1.01 * CELL_RAD)
    assert end == pytest.approx(math.radians(spec.roll_end_deg), abs=1.01 * CELL_RAD)


def test_a_plantarflexed_foot_is_the_foot_turned_toes_down() -> None:
    """Toe walking's foot: every sole point of the human foot turned 35° clockwise about the ankle.

    Tolerance: the turned foot's curvature is resampled on the 0.05° grid, so its contact
    points move by at most ρ_max × cell (0.6 m × 0.87 mrad = 0.5 mm).
    """
    spec = FOOT_VARIANTS["toe_walking"]
    turned = human_foot(spec).curve_xy_m()
    flat = human_foot(replace(spec, plantarflexion_deg=0.0)).curve_xy_m()
    a = -math.radians(spec.plantarflexion_deg)
    rotated = flat @ np.array([[math.cos(a), math.sin(a)], [-math.sin(a), math.cos(a)]])
    gaps = np.min(np.linalg.norm(rotated[:, None] - turned[None], axis=-1), axis=1)
    assert gaps.max() < 1.01 * spec.sole_radius_m * CELL_RAD + 1e-4
    start, end = human_foot(spec).roll_range_rad  # the roll range turned by −35°
    assert math.degrees(end) == pytest.approx(spec.roll_end_deg - spec.plantarflexion_deg,
                                              abs=0.06)
    assert math.degrees(start) == pytest.approx(spec.roll_start_deg - spec.plantarflexion_deg,
                                                abs=0.06)


def test_default_foot_is_shaped_like_fig5() -> None:
    foot = human_foot()
    xy = foot.curve_xy_m()
    heel, toe = xy[0], xy[-1]
    assert toe[0] > 4 * -heel[0]  # asymmetric: the ankle sits near the heel
    assert toe[1] > -0.08 + 0.02  # the toe is raised above the flat-foot ground line
    rho = foot.table.rho_m
    g = foot.table.gamma_rad
    for angle_deg, radius in ((-20.0, 0.03), (0.0, 0.6), (30.0, 0.05), (-45.0, 0.0),
                              (60.0, 0.0)):
        assert np.interp(math.radians(angle_deg), g, rho) == pytest.approx(radius, abs=1e-9)


def test_rolling_without_slip_advances_the_ankle_by_the_integral_of_h() -> None:
    foot = human_foot()
    gamma = np.linspace(-0.7, 0.8, 30001)  # heel pivot, heel arc, sole, toe rocker, toe pivot
    rolled = roll(foot, gamma)
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (rolled.ankle_y_m[1:]
                                                        + rolled.ankle_y_m[:-1])
                                                 * np.diff(gamma))])
    # trapezoid error ≤ (Δγ)² / 12 · |h′| · range ≈ 3e-11 m
    np.testing.assert_allclose(rolled.ankle_x_m - rolled.ankle_x_m[0], integral, atol=1e-9)
    # the contact point stays on the ground: ankle y = h(γ) = x_C sin γ − y_C cos γ (Eq. 12)
    c = rolled.contact_cs2_m
    np.testing.assert_allclose(c[:, 0] * np.sin(gamma) - c[:, 1] * np.cos(gamma),
                               rolled.ankle_y_m, atol=1e-12)


def test_fast_rolling_matches_footdesign_rollover() -> None:
    from footdesign import rollover

    foot = human_foot(FOOT_VARIANTS["short_heel"])
    gamma = np.linspace(-1.2, 1.2, 777)
    mine = roll(foot, gamma)
    ref = rollover(foot, np.concatenate([[0.0], gamma]))
    np.testing.assert_allclose(mine.ankle_y_m, ref.ankle_y_m[1:], atol=1e-12)
    np.testing.assert_allclose(mine.ankle_x_m, ref.ankle_x_m[1:] - ref.ankle_x_m[0], atol=1e-12)
    np.testing.assert_allclose(mine.contact_cs2_m[:, 1], ref.contact_y_m[1:], atol=1e-12)


def test_foot_keypoints_sit_at_the_heel_and_toe_tips() -> None:
    foot = human_foot()
    heel, big, small = foot_keypoints_cs2(foot, (-0.3, 0.35))
    xy = foot.curve_xy_m()
    np.testing.assert_allclose(heel, xy[0] + [0.0, 0.015], atol=1e-4)
    np.testing.assert_allclose(big, xy[-1] + [0.0, 0.010], atol=1e-4)
    assert small[0] == pytest.approx(big[0] - 0.03, abs=1e-9)


@pytest.mark.parametrize("changes", [{"length_m": -0.1}, {"roll_start_deg": 5.0},
                                     {"toe_radius_m": 0.7}, {"length_m": 0.6}])
def test_bad_foot_spec_is_refused(changes: dict[str, float]) -> None:
    with pytest.raises(ParameterError):
        FootSpec(**changes).angles_rad()
