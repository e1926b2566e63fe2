"""Plain steps aim at the foot's next kink (issue 11: `kinks.predicted_landing`).

A step that would cross a kink of the support table is landed on it (`dynamics.simulation.kinks`);
plain steps (no sensitivities) first aim at the kink by the quadratic Taylor path and count a kink
within ``PLAIN_LANDED_RAD`` of a step's end as landed on, so most landings take one Runge–Kutta
step (6 right-hand sides) instead of a trial and a re-step (12). Checked: the prediction against
the analytic root of the quadratic; the end tolerance; on the bundled example's fitted foot the
step's error against an rtol-1e-12 step stays the integrator's (4.6e-9 scaled measured before and
after; asserted 2e-8 = 20 rtol), and the right-hand sides per accepted step fall below 8 (10.4
before: 543 kinks crossed, nearly every step landing; ≈ 6 after).
"""

from pathlib import Path

import numpy as np
import pytest

from dynamics import CompliantBiped, Section, gait_map
from dynamics.model.constraints import foot_arrays
from dynamics.simulation.kinks import PLAIN_LANDED_RAD, node_fraction, predicted_landing
from footdesign import FootProfile, SupportTable

GAMMA = np.linspace(-np.pi / 2, np.pi / 2, 181)  # 1° nodes
ONE_KINK = FootProfile.from_table(SupportTable.from_curvature(
    GAMMA, np.where(GAMMA < 0.0, 0.1, 0.1 + 0.05 * GAMMA), (-0.1, 0.0)))  # a kink at γ = 0
FITTED = FootProfile.from_csv(Path(__file__).parent / "data" / "foot_example_human.csv")


def _state(theta, rate, accel):
    y, f = np.zeros(9), np.zeros(9)
    y[0], f[0], f[4] = theta, rate, accel
    return y, f


@pytest.mark.parametrize(("theta", "rate", "accel"), [(-0.01, 1.0, 0.0), (-0.01, 0.5, 3.0),
                                                      (0.02, -2.0, 1.5), (-0.01, 1.5, -20.0)])
def test_the_prediction_is_the_root_of_the_taylor_path(theta, rate, accel):
    fh, fc = foot_arrays(ONE_KINK)
    node = fh[0] + 90 * fh[1]  # the kink γ = 0 as the table holds it (rounding ~1e-16)
    t = predicted_landing(False, fh, fc, _state(theta, rate, accel), 0.1)
    assert 0.0 < t < 0.1
    # on the path at t, to the rounding of its terms (|γ|, |γ̇ t| ≤ 0.02: a few 1e-17 each)
    assert theta + rate * t + 0.5 * accel * t * t == pytest.approx(node, abs=1e-14)
    gap = theta - node
    roots = np.roots([0.5 * accel, rate, gap]) if accel else np.array([-gap / rate])
    first = min(r.real for r in roots if abs(r.imag) < 1e-12 and r.real > 0)
    assert t == pytest.approx(first, rel=1e-10)  # the first time the path reaches the kink


def test_no_kink_within_reach_keeps_the_step():
    fh, fc = foot_arrays(ONE_KINK)
    assert predicted_landing(False, fh, fc, _state(-0.3, 1.0, 0.0), 0.1) == 0.1
    # a path that turns back before the kink (γ̇ = 1, γ̈ = −20: reaches −0.275 at most)
    assert predicted_landing(False, fh, fc, _state(-0.3, 1.0, -20.0), 0.1) == 0.1


def test_a_kink_just_past_the_end_counts_as_landed():
    fh, fc = foot_arrays(ONE_KINK)
    y0, f = _state(-0.01, 1.0, 0.0)
    for past, landed in ((0.1 * PLAIN_LANDED_RAD, True), (10.0 * PLAIN_LANDED_RAD, False)):
        y1 = y0.copy()
        y1[0] = past
        h = y1[0] - y0[0]
        seg = (y0, y1, f, f, h)
        plain = node_fraction(False, fh, fc, seg, (PLAIN_LANDED_RAD, PLAIN_LANDED_RAD))
        strict = node_fraction(False, fh, fc, seg, (1e-9, 0.0))
        assert strict == pytest.approx(0.01 / h, rel=1e-9)  # the crossing, on the line
        assert (plain >= 1.0) == landed


def test_plain_steps_on_a_fitted_foot_keep_their_accuracy_at_fewer_right_hand_sides(cycle):
    walker = CompliantBiped()
    section = Section(walker, FITTED)
    z = section.restrict(cycle.state)  # find_limit_cycle(walker, FITTED), shared (conftest)
    rng = np.random.default_rng(0)
    for i in range(3):
        x = section.lift(z + (0.0 if i == 0 else 1e-3) * rng.standard_normal(z.size)
                         * section.scale)
        step = gait_map(walker, FITTED, x, rtol=1e-9, record=True)
        ref = gait_map(walker, FITTED, x, rtol=1e-12)
        assert step.ok and ref.ok
        gap = np.abs(section.restrict(step.next_state - ref.next_state)) / section.scale
        assert np.max(gap) < 2e-8
        assert step.history is not None
        assert step.n_rhs < 8 * step.history.t_s.size
