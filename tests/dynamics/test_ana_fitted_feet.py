"""The Table I biped on feet fitted from walking data: the gaits found without a guess.

Feet (tests/dynamics/data/*.csv: the ``foot.csv`` of three FootFit artifacts, read back with
FootProfile.from_csv, whose table matches the fitted one to 4 µm):

* foot_example: the fitted foot of the earlier bundled example (a walker on a 0.1 m circle):
  nearly a 0.1 m circle around the ankle rolling over −19°..17°, with heel and toe pivots
  beyond;
* foot_example_human: the current bundled example's fitted foot (`run-pipeline` with no
  argument, its ``data/example/foot/foot.csv``: a human-like foot seen by a yawed camera), the
  numbers the README quotes for the example;
* foot_hl12, foot_hl8: human-like feet rolling over −19°..15° and −19°..17°.

The biped walks with long steps (0.8–0.95 m, |θ| up to 0.46 rad), far beyond the rolling range:
it pivots on its toe for ~0.15 s of each stance. Its piecewise-linear fitted curvature gives the
equations of motion a kink at every knot (h‴ jumps); Runge–Kutta steps across them made the
computed gait map noisy (1e-6–3e-5 of the coordinate scales at rtol 1e-9, against 1e-9 on a
circle) until the integrator landed its steps on the kinks (dynamics.simulation.kinks, issue
11): now the map's noise is ~1e-9 and Newton converges to 100·rtol as on analytic feet.

Tolerances. A residual of 4η ≤ 1e-4 of the scales moves the fixed point by about that much
(|(I − DG)⁻¹| ≤ 1 for these flip multipliers): step length and period to 1e-4 relative (the
runs vary by ~2e-6). The Floquet Jacobian's central differences at h = 1e-3 carry a noise error
≈ 3η/h ≈ 3e-2 of the scales, so the flip multiplier is checked to ±0.1 (it moved by 0.03
between Newton starts) and the small one to ±0.015.
"""

from pathlib import Path

import numpy as np
import pytest

from dynamics import CompliantBiped
from dynamics.analysis.map_noise import noise_floor
from dynamics.analysis.search import SearchLog, SearchSettings, morph_search, reference_circle
from dynamics.analysis.section import Section
from footdesign import FootProfile

DATA = Path(__file__).parent / "data"
BIPED = CompliantBiped()

# name: (step length m, step period s, flip multiplier, second multiplier, strategy prefix)
EXPECTED = {
    "foot_example": (0.825812, 1.296165, -4.565, 0.0166, "direct search"),
    "foot_example_human": (0.989239, 1.390087, -6.548, 0.0468, "direct search"),
    "foot_hl12": (0.942990, 1.384812, -6.62, 0.0397, "direct search"),
    "foot_hl8": (0.903436, 1.380059, -6.45, 0.0411, "direct search"),
}


def _foot(name):
    return FootProfile.from_csv(DATA / f"{name}.csv")


@pytest.fixture(scope="module", params=sorted(EXPECTED))
def fitted(request, cold_cycle):
    """(name, foot, its cold search): conftest's, shared with the modules that read it."""
    return request.param, _foot(request.param), cold_cycle(request.param)


def test_fitted_foot_gait_is_found_and_flip_unstable(fitted):
    name, _, lc = fitted
    length_m, period_s, flip, second, strategy = EXPECTED[name]
    assert lc.found, lc.reason
    assert lc.strategy.startswith(strategy), lc.attempts
    assert lc.step_length_m == pytest.approx(length_m, rel=1e-4)
    assert lc.step_period_s == pytest.approx(period_s, rel=1e-4)
    lam = lc.multipliers.nontrivial
    assert lam[0].real == pytest.approx(flip, abs=0.1) and abs(lam[0].imag) < 1e-9
    assert lam[1].real == pytest.approx(second, abs=0.015)
    assert np.all(np.abs(lam[2:]) < 0.01) and np.all(np.abs(lc.multipliers.structural) < 0.01)
    assert not lc.stable


def test_fitted_foot_gait_pivots_on_the_toe_and_lands_ahead(fitted):
    _, foot, lc = fitted
    lo, hi = foot.roll_range_rad
    # the leading foot strikes beyond its rolling range (on the heel pivot), and the stance
    # leg leaves the rolling range at the other end: it vaults over the toe before toe-off
    assert lc.heel_strike["stance_angle_rad"] < lo
    res = Section(BIPED, foot, 1e-9).step(lc.state, record=True)
    assert res.ok and res.history is not None and np.max(res.history.q[:, 2]) > hi + 0.1


def test_fitted_foot_fixed_point_converges_like_an_analytic_foot(fitted):
    _, foot, lc = fitted
    assert lc.residual <= 1e-7  # 100·rtol, the default Newton tolerance: no noise floor needed
    section = Section(BIPED, foot, 1e-9)
    noise, _ = noise_floor(section, section.restrict(lc.state), scale=section.scale)
    assert noise < 1e-8  # it was 1e-6–3e-5 with steps across the curvature's kinks
    res = section.step(lc.state)
    err = (section.restrict(res.next_state) - section.restrict(lc.state)) / section.scale
    assert np.max(np.abs(err)) < 1e-7  # returns to itself within Newton's tolerance


def test_foot_morph_from_the_reference_circle_reaches_the_same_gait():
    foot = _foot("foot_hl8")
    circle = reference_circle(foot)
    gamma = np.linspace(*foot.roll_range_rad, 100)
    # the least-squares circle follows the fitted foot's support function to ~1 mm
    assert np.max(np.abs(circle.support(gamma)[0] - foot.support(gamma)[0])) < 2e-3
    log = SearchLog()
    cand = morph_search(BIPED, foot, SearchSettings(), log)
    assert cand is not None, log.outcomes
    assert cand.strategy.startswith("foot-morph continuation from the reference circle (0.18")
    length_m, period_s, flip, _, _ = EXPECTED["foot_hl8"]
    assert cand.step_length_m == pytest.approx(length_m, rel=1e-4)
    assert cand.step_period_s == pytest.approx(period_s, rel=1e-4)
    assert cand.multipliers.nontrivial[0].real == pytest.approx(flip, abs=0.1)


def test_reference_circle_of_a_circle_is_itself():
    foot = FootProfile.circle(0.3, (0.04, 0.22))
    gamma = np.linspace(*foot.roll_range_rad, 100)
    np.testing.assert_allclose(reference_circle(foot).support(gamma)[0],
                               foot.support(gamma)[0], atol=1e-9)


def test_reference_circle_clipped_to_one_metre_still_lies_below_the_ankle():
    # A 0.8 m foot from a wrong --px-per-m fitted r = 1.5 m; clipping r to 1 m while keeping
    # the unclipped centre (c_y = 1.175 m) put the whole circle above the ankle and the gait
    # stage stopped with "circle: no part of the curve lies below the ankle".
    foot = FootProfile.circle(1.5, (0.24, 1.175))
    circle = reference_circle(foot)
    gamma = np.linspace(*foot.roll_range_rad, 200)
    h_circle, h_foot = circle.support(gamma)[0], foot.support(gamma)[0]
    assert circle.table.rho_m[len(circle.table.rho_m) // 2] == pytest.approx(1.0)
    assert np.all(h_circle > 0.0)  # the ankle inside the circle over the whole rolling range
    kept = 1.0 + 0.24 * np.sin(gamma) - 1.175 * np.cos(gamma)  # the old choice's h(γ)
    assert np.sqrt(np.mean((h_circle - h_foot) ** 2)) < np.sqrt(np.mean((kept - h_foot) ** 2))
