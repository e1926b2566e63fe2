"""The slope map's predictor, its map-call accounting and its threads (issue 11).

On Goswami's compass gait (the map of test_design_slope_map.py, 23 slopes, −6° to −0.5°).

Tolerances. The tangent dz*/ds = (I − DG)⁻¹ ∂G/∂s takes ∂G/∂s from a forward difference over
δ = 0.01°, whose truncation ½ δ |G_ss| / |G_s| is ≈ 7e-4 relative here: the central difference
of fixed points solved at ±h converges to within 8.3e-4, 7.0e-4, 6.6e-4 of it as h = 0.1°, 0.05°,
0.02° (its own error O(h²) vanishing), so it is checked to 1.5e-3 at h = 0.02°. The prediction
from it is measured 48 times closer than the secant's at h = 0.25° (7.6e-5 against 3.6e-3 scaled:
the secant errs by |z″| h², the tangent by its own 7e-4): checked to be at least 10 times closer.
"""

import dataclasses
import math

import numpy as np
import pytest

from dynamics import Section, find_limit_cycle
from dynamics.design import SlopeMapSettings, serial_map, slope_map, thread_map
from dynamics.design.branch_predictor import (
    BranchPoint,
    predict_jacobian,
    predict_state,
    slope_tangent,
)
from tests.dynamics.test_design_slope_map import GOSWAMI, POINT, _goswami_cycle

SETTINGS = SlopeMapSettings(slope_range_deg=(-6.0, -0.5), points=23)


def _at(slope_deg):
    return dataclasses.replace(GOSWAMI, slope_rad=math.radians(slope_deg))


def _point(slope_deg, lc):
    section = Section(_at(slope_deg), POINT, 1e-9)
    tangent, calls = slope_tangent(section, lc.state, lc.multipliers.matrix)
    assert calls == 1 and tangent is not None
    return BranchPoint(slope_deg, lc.state, lc.multipliers.matrix, tangent)


@pytest.fixture(scope="module")
def start():
    cycle = _goswami_cycle()
    assert cycle.found, cycle.reason
    return cycle


def test_the_tangent_is_the_derivative_of_the_fixed_point(start):
    section = Section(GOSWAMI, POINT, 1e-9)
    tangent = _point(-3.0, start).tangent[list(section.free)]
    h = 0.02
    plus, minus = (find_limit_cycle(_at(-3.0 + d), POINT, start.state) for d in (h, -h))
    assert plus.found and minus.found
    central = section.restrict(plus.state - minus.state) / (2 * h)
    assert np.max(np.abs(tangent - central)) <= 1.5e-3 * np.max(np.abs(central))


def test_the_prediction_beats_the_secant_and_newton_needs_two_corrections(start):
    h = 0.25
    near = find_limit_cycle(_at(-3.0 - h), POINT, start.state)
    trail = [_point(-3.0, start), _point(-3.0 - h, near)]
    target = -3.0 - 2 * h
    exact = find_limit_cycle(_at(target), POINT, near.state)
    section = Section(GOSWAMI, POINT, 1e-9)

    def error(guess):
        return float(np.max(np.abs(section.restrict(guess - exact.state)) / section.scale))

    secant = near.state + (near.state - start.state)
    assert error(predict_state(trail, target)) * 10 <= error(secant)
    lc = find_limit_cycle(_at(target), POINT, predict_state(trail, target),
                          jacobian=predict_jacobian(trail, target))
    assert lc.found and lc.iterations <= 2
    # the guess, two corrections and the exact DG of the multipliers (no plausibility re-step
    # counted twice, no forward-difference Jacobian)
    assert lc.map_calls <= 5 and lc.jacobian_calls == 1


def test_predictions_are_exact_on_polynomials():
    slopes = (-1.0, -1.5, -2.0)
    coef = np.random.default_rng(3).standard_normal((3, 12))

    def z(s):
        return coef[0] + coef[1] * s + coef[2] * s * s

    def dz(s):
        return coef[1] + 2 * coef[2] * s

    jac = np.random.default_rng(4).standard_normal((2, 8, 8))
    quad = [BranchPoint(s, z(s), jac[0] + jac[1] * s) for s in slopes]
    assert predict_state(quad, -2.5) == pytest.approx(z(-2.5), rel=1e-12, abs=1e-12)
    assert predict_jacobian(quad, -2.5) == pytest.approx(jac[0] + jac[1] * -2.5, abs=1e-12)
    tangent = [BranchPoint(s, z(s), None, dz(s)) for s in slopes[1:]]
    assert predict_state(tangent, -2.5) == pytest.approx(z(-2.5), rel=1e-12, abs=1e-12)
    assert predict_state(quad[:1], -2.5) == pytest.approx(z(-1.0))  # one point: a constant
    # across a gap (three spacings): the secant through the last two and the last DG as it is
    secant = z(-2.0) + (z(-2.0) - z(-1.5)) * 3.0
    assert predict_state(quad, -3.5) == pytest.approx(secant, rel=1e-12, abs=1e-12)
    assert predict_jacobian(quad, -3.5) == pytest.approx(quad[-1].jacobian, abs=0.0)
    assert predict_jacobian([BranchPoint(-1.0, z(-1.0))], -2.5) is None


def test_threads_give_the_serial_map_and_each_row_one_dg(start):
    threaded = slope_map(GOSWAMI, POINT, start, settings=SETTINGS, map_fn=thread_map)
    serial = slope_map(GOSWAMI, POINT, start, settings=SETTINGS, map_fn=serial_map)
    assert [p.row() for p in threaded.points] == [p.row() for p in serial.points]
    assert all(np.array_equal(a.state, b.state, equal_nan=True)
               for a, b in zip(threaded.points, serial.points, strict=True))
    assert threaded.events == serial.events and threaded.map_calls == serial.map_calls
    # every row on this map is reached at the first attempt: the DG steps are exactly the
    # multipliers' (one a period-1 row, the study slope's included; two a period-2 orbit)
    p1 = sum(p.found for p in serial.points if p.branch == "period-1")
    p2 = sum(p.found for p in serial.points if p.branch == "period-2")
    assert serial.jacobian_calls == p1 + 2 * p2


def test_the_branch_end_says_why(cycle):
    """The bundled example's fitted foot walks up to −0.5°; past it the gait's step grows too
    slow to be plausible (or the map fails): the event names the last, most halved attempt."""
    from pathlib import Path

    from dynamics import CompliantBiped
    from footdesign import FootProfile

    foot = FootProfile.from_csv(Path(__file__).parent / "data" / "foot_example_human.csv")
    biped = CompliantBiped()  # cycle: find_limit_cycle(biped, foot), shared (conftest)
    assert cycle.found, cycle.reason
    smap = slope_map(biped, foot, cycle, settings=SlopeMapSettings(
        slope_range_deg=(-3.0, -0.25), points=12, period_two=False))
    assert smap.at(-0.5).found and not smap.at(-0.25).found
    (end,) = smap.events
    assert end.startswith("branch ends between -0.5 and -0.25 deg")
    # the last pass (3 halvings, 0.25 / 8 apart) reaches −0.4688 and fails at −0.4375 (measured:
    # "Newton rejected: spurious: step period 2.82 s > 2.48 s")
    assert "last attempt at -0.4375 deg: Newton rejected: spurious: step period " in end
