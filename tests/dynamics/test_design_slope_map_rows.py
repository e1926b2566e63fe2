"""A slope-map row's steps (issue 11, the gait stage's CPU): one recorded DG step, the rule.

On the bundled example's fitted foot (tests/dynamics/data/foot_example_human.csv), Table I biped:

* a continued period-1 row (``floquet_directions = "tangent"``) checks its fixed point and
  takes its multipliers from one recorded step with DG along the section manifold's tangent
  space, instead of a recorded plain step and then a DG step from the same point: its DG is
  `tangent_jacobian`'s bit for bit, its step length and period the plain step's bit for bit
  (the step Newton ended with), and it costs one map call less than before (the route with
  all directions, whose count is Newton's + plausibility + DG, is the yardstick: Newton's
  path is the same). A gait rejected by its period or length costs no DG step;
* `rows_rule`: the forward rule only where both the last row's DG and Newton's starting DG
  have a multiplier |λ| ≥ ``forward_above``;
* the map with the rule (default ``forward_above = 3``) against the central rule everywhere
  (``forward_above = None``) on −4° … −1.5° (11 slopes, both branches): flags, events and
  stable ranges identical; the rows' multipliers within 2e-5 of max |λ| (the forward rule's
  error, measured against rtol-1e-11 DGs over the full grid: 7.4e-6 at |λ| 3.5, ≤ 5.8e-6 at
  |λ| ≥ 4, period-2 rows 8e-7, where central is 5.9e-6 and 2.1e-7), fixed points within
  1e-6 scaled (Newton's tolerance 1e-7 with different Jacobians);
* the period-2 rows' DG steps at ``period_two_dg_rtol`` (1e-8) against the search's 1e-9.
"""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from dynamics import CompliantBiped, SearchSettings, Section, find_limit_cycle
from dynamics.analysis.tangent import tangent_jacobian
from dynamics.design import SlopeMapSettings, serial_map, slope_map
from dynamics.design.slope_map_settings import rows_rule
from dynamics.model.constraints import _packed, foot_arrays
from footdesign import FootProfile

FOOT = FootProfile.from_csv(Path(__file__).parent / "data" / "foot_example_human.csv")
BIPED = CompliantBiped()
ROWS = SlopeMapSettings().period_one_search(SearchSettings(floquet_directions="tangent"))
GRID = {"slope_range_deg": (-4.0, -1.5), "points": 11}


def _next_slope(cycle, settings):
    near = dataclasses.replace(BIPED, slope_rad=math.radians(-3.25))
    return near, find_limit_cycle(near, FOOT, cycle.state, settings=settings,
                                  jacobian=cycle.multipliers.matrix)


def test_a_row_checks_and_differentiates_its_fixed_point_in_one_step(cycle):
    near, lc = _next_slope(cycle, ROWS)
    assert lc.found, lc.reason
    assert lc.step is not None and lc.step.jacobian is not None and lc.step.history is not None
    section = Section(near, FOOT, ROWS.rtol)
    z = section.restrict(lc.state)
    out = tangent_jacobian(section, z, ROWS.newton().fd_step)
    assert out is not None and np.array_equal(lc.multipliers.matrix, out[1])
    plain = section.step(lc.state)
    assert (lc.step_length_m, lc.step_period_s) == (plain.step_length_m, plain.step_period_s)
    _, all_dirs = _next_slope(cycle, dataclasses.replace(ROWS, floquet_directions="all"))
    assert all_dirs.iterations == lc.iterations
    # Newton + plausibility + DG against Newton + one recorded DG + n_structural normals
    assert lc.map_calls == all_dirs.map_calls - 1 + section.n_structural
    assert lc.jacobian_calls == all_dirs.jacobian_calls == 1


def test_a_gait_rejected_by_its_period_costs_no_dg_step(cycle):
    _, lc = _next_slope(cycle, dataclasses.replace(ROWS, max_period=0.5))
    assert not lc.found and "spurious: step period" in lc.reason
    assert lc.jacobian_calls == 0


def test_the_forward_rule_only_where_every_dg_says_large_multipliers():
    search = SearchSettings()
    large, small = np.diag([5.0, 0.5, 0.1, 0.0]), np.diag([2.0, 0.5, 0.1, 0.0])
    assert rows_rule(search, (large, -large), 3.0).floquet_differences == "forward"
    for jacobians in ((large, small), (small, large), (None, large), (large, None)):
        assert rows_rule(search, jacobians, 3.0) is search
    assert rows_rule(search, (large, large), None) is search
    forward = dataclasses.replace(search, floquet_differences="forward")
    assert rows_rule(forward, (small, small), 3.0) is forward
    assert SlopeMapSettings().forward_above == 3.0 and SlopeMapSettings(forward_above=None)
    for bad in (1.0, 0.5, -3.0, math.nan):
        with pytest.raises(ValueError, match="forward_above"):
            SlopeMapSettings(forward_above=bad)
    assert SlopeMapSettings().period_two_dg_rtol == 1e-8
    for bad in (0.0, -1e-8, math.nan, 1e-2):
        with pytest.raises(ValueError, match="period_two_dg_rtol"):
            SlopeMapSettings(period_two_dg_rtol=bad)


def test_the_foot_is_packed_once():
    first = foot_arrays(FOOT)
    assert foot_arrays(FOOT) is first
    fresh = _packed(FOOT.table)
    assert all(np.array_equal(a, b) for a, b in zip(first, fresh, strict=True))


@pytest.fixture(scope="module")
def maps(cycle):
    out = {above: slope_map(BIPED, FOOT, cycle, map_fn=serial_map,
                            settings=SlopeMapSettings(**GRID, forward_above=above))
           for above in (None, 3.0)}
    out["p2 at 1e-9"] = slope_map(BIPED, FOOT, cycle, map_fn=serial_map,
                                  settings=SlopeMapSettings(**GRID, period_two_dg_rtol=None))
    return out


def test_the_rule_keeps_flags_events_and_ranges(maps, same_verdicts):
    ref, out = maps[None], maps[3.0]
    assert same_verdicts(ref, out) >= 2
    assert ref.map_calls == out.map_calls and ref.jacobian_calls == out.jacobian_calls


def test_the_rule_keeps_the_rows_within_its_accuracy(maps, close_rows):
    ref, out = maps[None], maps[3.0]
    differ = close_rows(ref, out, BIPED, FOOT, rel=2e-5, state_tol=1e-6)
    assert differ > 0  # the rule was taken somewhere


def test_the_period_two_predictors_are_exact_on_cubics_and_quadratics():
    """Without a tangent (the period-2 rows): a cubic through four evenly spaced orbits and a
    parabola through the last three D(G∘G); across a gap the parabola and the linear trend."""
    from dynamics.design.branch_predictor import BranchPoint, predict_jacobian, predict_state

    rng = np.random.default_rng(5)
    coef, jac = rng.standard_normal((4, 12)), rng.standard_normal((3, 8, 8))

    def z(s):
        return coef[0] + coef[1] * s + coef[2] * s**2 + coef[3] * s**3

    def dg(s):
        return jac[0] + jac[1] * s + jac[2] * s * s

    slopes = (-1.0, -1.25, -1.5, -1.75)
    trail = [BranchPoint(s, z(s), dg(s)) for s in slopes]
    assert predict_state(trail, -2.0, 4) == pytest.approx(z(-2.0), rel=1e-10, abs=1e-10)
    assert predict_jacobian(trail, -2.0, 3) == pytest.approx(dg(-2.0), rel=1e-10, abs=1e-10)
    parabola = predict_state(trail[1:], -2.0)  # the default: three points
    assert predict_state(trail, -2.0) == pytest.approx(parabola, rel=1e-12, abs=1e-12)
    gap = [BranchPoint(s, z(s), dg(s)) for s in (-0.25, -1.25, -1.5, -1.75)]
    assert predict_state(gap, -2.0, 4) == pytest.approx(predict_state(gap, -2.0), abs=0.0)
    linear = dg(-1.75) + (dg(-1.75) - dg(-1.5)) * 1.0
    uneven = [BranchPoint(s, z(s), dg(s)) for s in (-0.5, -1.5, -1.75)]
    assert predict_jacobian(uneven, -2.0, 3) == pytest.approx(linear, rel=1e-12, abs=1e-12)


def test_the_period_two_dg_steps_at_a_maps_tolerance(maps):
    """The period-2 rows' DG steps at 1e-8 against the search's 1e-9 (their Newton at 1e-9 in
    both): the same flags and events; multipliers within 1e-5 of max |λ| (each against an
    rtol-1e-11 reference on the full grid: 2.2e-6 at 1e-8, 2.5e-7 at 1e-9), orbits within 1e-6
    scaled (Newton from other starting D(G∘G), tolerance 1e-7)."""
    ref, out = maps["p2 at 1e-9"], maps[3.0]
    assert ref.events == out.events
    assert [(p.slope_deg, p.branch, p.found, p.stable) for p in ref.points] == \
        [(p.slope_deg, p.branch, p.found, p.stable) for p in out.points]
    section = Section(BIPED, FOOT)
    for a, b in zip(ref.points, out.points, strict=True):
        if a.found and a.branch == "period-2":
            assert abs(a.max_abs_multiplier - b.max_abs_multiplier) <= 1e-5 * a.max_abs_multiplier
            gap = np.abs(section.restrict(a.state) - section.restrict(b.state)) / section.scale
            assert np.max(gap) <= 1e-6
