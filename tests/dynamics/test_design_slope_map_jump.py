"""A period-1 chain row's calls that nothing uses (issue 11, the gait stage's CPU after the search).

On the bundled example's fitted foot (tests/dynamics/data/foot_example_human.csv), Table I biped:

* a Newton from the guess that lands farther than ``max_jump`` from it is rejected as a jump to
  another branch before its step is checked and its DG taken (`find_limit_cycle(...,
  max_jump=)`): the attempt costs Newton's calls only, no DG step and no normals, with the jump
  message the slope map gave before; a correction within ``max_jump`` is the same gait bit for
  bit as without the bound;
* the slope map takes the slope tangent's step (`slope_tangent`, one plain step) at every solved
  slope but each direction's last: nothing is predicted from it.
"""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

import dynamics.design.branch_follow as branch_follow
from dynamics import CompliantBiped, SearchSettings, Section, find_limit_cycle
from dynamics.design import SlopeMapSettings, serial_map, slope_map
from footdesign import FootProfile

FOOT = FootProfile.from_csv(Path(__file__).parent / "data" / "foot_example_human.csv")
BIPED = CompliantBiped()
ROWS = SlopeMapSettings().period_one_search(SearchSettings(floquet_directions="tangent"))
NEAR = dataclasses.replace(BIPED, slope_rad=math.radians(-3.25))


def _next(cycle, max_jump):
    return find_limit_cycle(NEAR, FOOT, cycle.state, settings=ROWS,
                            jacobian=cycle.multipliers.matrix, max_jump=max_jump)


def _moved(lc, start):
    """Scaled distance of the correction from the guess (the start's fixed point)."""
    section = Section(NEAR, FOOT, ROWS.rtol)
    return float(np.max(np.abs(section.restrict(lc.state) - section.restrict(start.state))
                        / section.scale))


def test_a_jump_is_rejected_before_the_dg_step(cycle):
    free = _next(cycle, None)
    assert free.found, free.reason
    moved = _moved(free, cycle)
    assert moved > 0.0
    jumped = _next(cycle, 0.5 * moved)
    assert not jumped.found
    assert jumped.reason == ("no plausible period-1 gait: jumped to another branch "
                             f"({moved:.2g} scaled from the prediction)")
    assert jumped.jacobian_calls == 0 and jumped.iterations == free.iterations
    # Newton's calls only: not the recorded DG step nor its n_structural normals
    n_structural = Section(NEAR, FOOT, ROWS.rtol).n_structural
    assert jumped.map_calls == free.map_calls - 1 - n_structural


def test_a_correction_within_the_bound_is_the_same_gait(cycle):
    free = _next(cycle, None)
    bounded = _next(cycle, 2.0 * _moved(free, cycle))
    assert bounded.found, bounded.reason
    assert np.array_equal(free.state, bounded.state)
    assert np.array_equal(free.multipliers.matrix, bounded.multipliers.matrix)
    assert free.map_calls == bounded.map_calls


def test_no_slope_tangent_at_a_directions_last_slope(cycle, monkeypatch):
    tangents = []

    def counted(section, state, jacobian):
        tangents.append(round(math.degrees(section.walker.slope_rad), 9))
        return tangent(section, state, jacobian)

    tangent = branch_follow.slope_tangent
    monkeypatch.setattr(branch_follow, "slope_tangent", counted)
    opts = SlopeMapSettings(slope_range_deg=(-3.5, -2.5), points=5, period_two=False)
    smap = slope_map(BIPED, FOOT, cycle, settings=opts, map_fn=serial_map)
    solved = sorted(p.slope_deg for p in smap.points if p.found)
    assert solved == pytest.approx([-3.5, -3.25, -3.0, -2.75, -2.5])
    # the study slope (−3°) is the search's row; each direction's last slope has no tangent
    assert sorted(tangents) == pytest.approx([-3.25, -2.75])
