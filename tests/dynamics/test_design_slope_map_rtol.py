"""The slope map's continued rows at a map's accuracy (``SlopeMapSettings.rtol``, issue 11).

The search's fixed point and multipliers (gait.json) stay at the search's rtol 1e-9, and so do
the period-2 rows; the continued period-1 rows integrate at ``SlopeMapSettings.rtol`` (default
1e-8), the difference steps following from it (√rtol), Newton's tolerance staying the search's
(100 × 1e-9). On the bundled example's fitted foot (tests/dynamics/data/foot_example_human.csv)
the rows at 1e-8 and at the search's 1e-9 (``rtol=None``) must give the same found/stable flags,
events and stable ranges; the numbers agree to what the two tolerances allow:

* period-2 rows: the same settings and the same trail (the study slope's orbit): identical;
* period-1 multipliers: each row's DG error grows with the tolerance (Dormand–Prince's global
  error is proportional to it). Measured against an rtol-1e-11 reference over the full grid
  (−6° to −0.25°): rows at 1e-9 within 1.8e-6 of max |λ| on this foot, 3e-6 on the pipeline's
  own fitted foot; at 1e-8 within 3e-6 / 5.6e-6 (1.4e-5 on the ``human_foot`` case's fitted
  foot). On this grid the two differ by 5.3e-7: asserted 2e-5 of max |λ|;
* fixed points: Newton stops at a scaled residual of 1e-7 on a map integrated at 1e-8 (its
  global error ~1e-8 scaled, amplified by (I − DG)⁻¹); the rows' CSV needs ~1e-6: asserted
  states within 1e-6 scaled, step lengths within 1e-6 m, periods within 1e-6 s (measured on
  this grid 6.8e-8, 2.0e-9 m, 1.3e-9 s).
"""

import math
from pathlib import Path

import numpy as np
import pytest

from dynamics import CompliantBiped, SearchSettings, Section
from dynamics.design import SlopeMapSettings, serial_map, slope_map
from footdesign import FootProfile

FOOT = FootProfile.from_csv(Path(__file__).parent / "data" / "foot_example_human.csv")
BIPED = CompliantBiped()
GRID = {"slope_range_deg": (-4.0, -1.5), "points": 11}


@pytest.fixture(scope="module")
def maps(cycle):
    # cycle: find_limit_cycle(BIPED, FOOT), shared (conftest)
    assert cycle.found, cycle.reason
    return {rtol: slope_map(BIPED, FOOT, cycle, map_fn=serial_map,
                            settings=SlopeMapSettings(**GRID, rtol=rtol))
            for rtol in (None, 1e-8)}


def test_the_rows_tolerance_is_a_maps_and_checked():
    assert SlopeMapSettings().rtol == 1e-8
    search = SearchSettings()
    rows = SlopeMapSettings().period_one_search(search)
    assert (rows.rtol, rows.newton().tol, rows.newton().fd_step) == \
        (1e-8, search.newton().tol, math.sqrt(1e-8))
    assert SlopeMapSettings(rtol=None).period_one_search(search) is search
    for bad in (0.0, -1e-8, math.nan, 1e-2):
        with pytest.raises(ValueError, match="rtol"):
            SlopeMapSettings(rtol=bad)


def test_rows_at_the_maps_tolerance_keep_flags_events_and_ranges(maps, same_verdicts):
    ref, out = maps[None], maps[1e-8]
    assert same_verdicts(ref, out) >= 2


def test_rows_at_the_maps_tolerance_agree_within_its_accuracy(maps):
    ref, out = maps[None], maps[1e-8]
    section = Section(BIPED, FOOT)
    for a, b in zip(ref.points, out.points, strict=True):
        if not a.found:
            continue
        if a.branch == "period-2":
            assert (a.max_abs_multiplier, a.step_length_m) == (b.max_abs_multiplier,
                                                                b.step_length_m)
            continue
        for name in ("max_abs_multiplier", "min_real_multiplier"):
            assert abs(getattr(a, name) - getattr(b, name)) <= 2e-5 * a.max_abs_multiplier
        gap = np.abs(section.restrict(a.state) - section.restrict(b.state)) / section.scale
        assert np.max(gap) <= 1e-6
        assert abs(a.step_length_m - b.step_length_m) <= 1e-6
        assert abs(a.step_period_s - b.step_period_s) <= 1e-6
