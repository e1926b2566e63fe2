"""The period-2 rows with two slopes in flight (`dynamics.design.period_two_rows`, issue 11).

* the lagged D(G∘G) predictor: exact on a matrix cubic two spacings out, the plain
  predictor when the last point has its DG, the newest DG across uneven spacings;
* the rows' bookkeeping with stand-in stages (no gait map): which trail each Newton sees (the
  last orbit's D(G∘G) missing once four are known before it), a row rejected after the next
  Newton was started (that Newton dropped, its map calls counted, the branch lost there, no
  row after it), a row found through intermediate slopes (the next Newton redone from it),
  and the same rows whatever the checks' timing;
* on the bundled example's fitted foot (−6° … −3°, the down direction's 12 period-2 rows):
  the rows against the sequential route (every Newton waiting for the last row's checks):
  the same flags, events and stable ranges; multipliers within 5e-6 of max |λ| (each route's
  D(G∘G) at the rows' DG tolerance 1e-8 is ≈ 2.2e-6 of max |λ| from an rtol-1e-11 reference:
  `SlopeMapSettings.period_two_dg_rtol`), orbits within 1e-6 scaled (Newton's tolerance is
  1e-7, here from other starting D(G∘G)).
"""

import random
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import dynamics.design.period_two_rows as rows_module
from dynamics import CompliantBiped, SearchSettings
from dynamics.design import SlopeMapSettings, serial_map, slope_map
from dynamics.design.branch_predictor import (
    BranchPoint,
    predict_jacobian,
    predict_lagged_jacobian,
)
from dynamics.design.period_two_branch import Attempt
from dynamics.design.period_two_rows import PeriodTwoRows
from dynamics.design.walk_point import GaitPoint
from footdesign import FootProfile

FOOT = FootProfile.from_csv(Path(__file__).parent / "data" / "foot_example_human.csv")
BIPED = CompliantBiped()


def _dg(s):
    rng = np.random.default_rng(3)
    a, b, c, d = rng.standard_normal((4, 8, 8))
    return a + b * s + c * s * s + d * s**3


def test_the_lagged_predictor_is_exact_on_cubics_two_spacings_out():
    slopes = (-3.0, -3.25, -3.5, -3.75)
    trail = [BranchPoint(s, np.full(12, s), _dg(s)) for s in slopes]
    pending = [*trail, BranchPoint(-4.0, np.full(12, -4.0), None)]
    assert predict_lagged_jacobian(pending, -4.25) == pytest.approx(_dg(-4.25), abs=1e-8)
    parabola = predict_lagged_jacobian(pending, -4.25, 3)
    assert not np.allclose(parabola, _dg(-4.25), atol=1e-3)  # the cubic term is felt
    assert np.array_equal(predict_lagged_jacobian(trail, -4.0), predict_jacobian(trail, -4.0, 3))
    uneven = [BranchPoint(s, np.full(12, s), _dg(s)) for s in (-1.0, -3.25, -3.5)]
    late = [*uneven, BranchPoint(-3.75, np.full(12, -3.75), None)]
    assert np.array_equal(predict_lagged_jacobian(late, -4.0), _dg(-3.5))
    assert predict_lagged_jacobian([BranchPoint(-3.0, np.zeros(12), None)], -3.25) is None


class _Stages:
    """Stand-ins for the two stages: orbit = the slope, D(G∘G) = the slope's parabola."""

    def __init__(self, reject=(), reroute=(), newton_fails=(), jitter=False):
        self.reject, self.reroute, self.newton_fails = reject, reroute, newton_fails
        self.jitter, self.seen = jitter, []

    def orbit(self, section, search, trail, forward_above):
        slope = round(float(np.degrees(section.walker.slope_rad)), 9)
        self.seen.append((slope, tuple(t[0] for t in trail), trail[-1][2] is None))
        section.tally["map calls"] += 2
        state = np.full(12, slope)
        return Attempt(None if slope in self.newton_fails else (state[:8], state[:8], state, None),
                       search)

    def row(self, section, search, trail, controls, mu, *, first):
        if self.jitter:
            time.sleep(random.uniform(0.0, 0.004))
        slope = round(float(np.degrees(section.walker.slope_rad)), 9)
        if slope in self.reject or (first.orbit is None and slope not in self.reroute):
            return GaitPoint.missing(slope, "period-2")
        state = np.full(12, slope + (1e-3 if slope in self.reroute else 0.0))
        return GaitPoint(slope, "period-2", True, False, 9.0, -9.0, 1.0, 1.0, 1.0, 0.1, 5,
                         state, _dg(slope))

    def cold(self, walker, foot, fixed_state, search, mu, **_):
        slope = round(float(np.degrees(walker.slope_rad)), 9)
        return GaitPoint(slope, "period-2", True, False, 9.0, -9.0, 1.0, 1.0, 1.0, 0.1, 50,
                         np.full(12, slope), _dg(slope))


SLOPES = (-3.25, -3.5, -3.75, -4.0, -4.25, -4.5, -4.75, -5.0)


def _run(monkeypatch, stages, flips=None):
    monkeypatch.setattr(rows_module, "continued_orbit", stages.orbit)
    monkeypatch.setattr(rows_module, "continued_row", stages.row)
    monkeypatch.setattr(rows_module, "period_two_row", stages.cold)
    flips = flips or dict.fromkeys(SLOPES, True)
    with ThreadPoolExecutor(max_workers=1) as pool:
        rows = PeriodTwoRows(BIPED, FOOT, SlopeMapSettings(), SearchSettings(), pool,
                             ((-3.0, np.full(12, -3.0), _dg(-3.0)),), True)
        for s in SLOPES:
            rows.add(s, SimpleNamespace(multipliers=SimpleNamespace(has_flip=flips[s]),
                                        state=np.zeros(12)))
        rows.settle()
    return rows


def test_each_newton_sees_the_trail_without_the_last_dg_once_four_are_known(monkeypatch):
    stages = _Stages()
    rows = _run(monkeypatch, stages)
    assert [p.slope_deg for p in rows.points] == list(SLOPES)
    assert all(p.found for p in rows.points) and rows.events == []
    lagged = {s: late for s, _, late in stages.seen}
    assert [lagged[s] for s in SLOPES] == [False, False, False, False, True, True, True, True]
    assert all(trail[-1] == round(s + 0.25, 9) for s, trail, _ in stages.seen)
    assert rows.dropped == {}


def test_a_row_rejected_behind_the_next_newton_loses_the_branch_there(monkeypatch):
    stages = _Stages(reject=(-4.25,))
    rows = _run(monkeypatch, stages)
    assert [(p.slope_deg, p.found) for p in rows.points] == [
        (-3.25, True), (-3.5, True), (-3.75, True), (-4.0, True), (-4.25, False)]
    assert rows.events == ["period-2 branch lost between -4 and -4.25 deg"]
    assert rows.dropped["map calls"] == 2  # the Newton at -4.5, made beside -4.25's checks
    assert rows.trail == ()


def test_a_row_found_through_intermediate_slopes_restarts_the_next_newton(monkeypatch):
    stages = _Stages(reroute=(-4.25,))  # its checks reject Newton's orbit, another is found
    rows = _run(monkeypatch, stages)
    assert all(p.found for p in rows.points) and len(rows.points) == len(SLOPES)
    at = [(trail[-1], late) for s, trail, late in stages.seen if s == -4.5]
    assert at == [(-4.25, True), (-4.25, False)]  # dropped, then from -4.25's own orbit
    assert rows.dropped["map calls"] == 2


def test_no_newton_beside_a_row_whose_own_newton_failed(monkeypatch):
    stages = _Stages(newton_fails=(-4.25,))
    rows = _run(monkeypatch, stages)
    assert [p.slope_deg for p in rows.points] == list(SLOPES[:5]) and not rows.points[-1].found
    assert -4.5 not in [s for s, _, _ in stages.seen] and rows.dropped == {}


def test_a_new_flip_after_a_lost_branch_searches_again(monkeypatch):
    flips = dict.fromkeys(SLOPES, True) | {-4.5: False}
    rows = _run(monkeypatch, _Stages(reject=(-4.0,)), flips)
    assert [(p.slope_deg, p.found) for p in rows.points] == [
        (-3.25, True), (-3.5, True), (-3.75, True), (-4.0, False), (-4.75, True), (-5.0, True)]
    assert rows.events == ["period-2 branch lost between -3.75 and -4 deg"]
    assert rows.points[-2].map_calls == 50  # the cold search at the new flip
    assert rows.dropped["map calls"] == 2  # the Newton at -4.25, made beside -4's checks


def test_the_rows_do_not_depend_on_the_checks_timing(monkeypatch):
    outs = []
    for seed in range(3):
        random.seed(seed)
        rows = _run(monkeypatch, _Stages(reject=(-4.75,), jitter=True))
        outs.append(([(p.slope_deg, p.found) for p in rows.points], rows.events,
                     dict(rows.dropped)))
    assert outs[0] == outs[1] == outs[2]


@pytest.fixture(scope="module")
def routes(cycle):
    lc = cycle  # find_limit_cycle(BIPED, FOOT), shared (conftest)
    assert lc.found, lc.reason
    settings = SlopeMapSettings(slope_range_deg=(-6.0, -3.0), points=13)
    now = slope_map(BIPED, FOOT, lc, settings=settings, map_fn=serial_map)
    patch = pytest.MonkeyPatch()
    patch.setattr(rows_module, "LAG_AFTER", 10**6)
    try:
        waiting = slope_map(BIPED, FOOT, lc, settings=settings, map_fn=serial_map)
    finally:
        patch.undo()
    return now, waiting


def test_the_rows_in_flight_keep_flags_events_and_ranges(routes, same_verdicts):
    now, waiting = routes
    assert same_verdicts(waiting, now) >= 10


def test_the_rows_in_flight_agree_within_the_rows_accuracy(routes, close_rows):
    now, waiting = routes
    differ = close_rows(waiting, now, BIPED, FOOT, rel=5e-6, state_tol=1e-6)
    assert differ > 0  # the lagged D(G∘G) was taken somewhere
