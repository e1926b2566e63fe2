"""The branch's end, sooner: `SlopeMapSettings.max_failed_steps` (a row's Newton at the edge of
the map's domain gives up) and `halve_past_spurious` (an implausible gait on the branch ends
the halving).

On the generator's `human_foot` case as the gait stage holds it (its fitted curvature table,
`data/foot_human_case_curvature.csv`), the up direction's branch ends between −0.5° and −0.25°;
one halving's attempt at −0.375° ran 14 Newton iterations, 183 map calls and 61 failed trial
steps (no toe-off) before failing anyway. With the direct search's budget (8 failed trial
steps, `SearchSettings.start_failures`) it stops after 52 calls; every row, multiplier and event
is the same.
"""

import json
from pathlib import Path

import numpy as np
import pytest

from dynamics import CompliantBiped, find_limit_cycle
from dynamics.design import SlopeMapSettings, slope_map
from footdesign import FootProfile
from footdesign.support_table import SupportTable

DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="module")
def human_case():
    table = np.loadtxt(DATA / "foot_human_case_curvature.csv", delimiter=",", skiprows=1)
    heel = json.loads((DATA / "foot_human_case.json").read_text())["heel_xy_m"]
    foot = FootProfile.from_table(SupportTable.from_curvature(table[:, 0], table[:, 1], heel))
    cycle = find_limit_cycle(CompliantBiped(), foot)
    assert cycle.found, cycle.reason
    return foot, cycle


def _with_and_without(human_case, same_verdicts, **off):
    """The up branch's end (−1° … −0.25°, no period-2 rows) with the default settings and with
    ``off``: the same verdicts and multipliers asserted; returns (default, with ``off``)."""
    foot, cycle = human_case
    settings = {"slope_range_deg": (-1.0, -0.25), "points": 4, "period_two": False}
    other = slope_map(CompliantBiped(), foot, cycle, settings=SlopeMapSettings(**settings, **off))
    kept = slope_map(CompliantBiped(), foot, cycle, settings=SlopeMapSettings(**settings))
    same_verdicts(other, kept)
    assert [(p.max_abs_multiplier, p.min_real_multiplier) for p in other.points] == \
        [(p.max_abs_multiplier, p.min_real_multiplier) for p in kept.points]
    return kept, other


def test_the_budget_changes_no_row_and_saves_the_branch_ends_calls(human_case, same_verdicts):
    kept, free = _with_and_without(human_case, same_verdicts, max_failed_steps=None)
    assert any("branch ends between -0.5 and -0.25 deg" in e for e in kept.events)
    assert kept.map_calls < free.map_calls  # 430 → 341 (the −0.375° attempt gives up sooner)


def test_the_budget_must_be_positive():
    with pytest.raises(ValueError, match="max_failed_steps"):
        SlopeMapSettings(max_failed_steps=0)


def test_an_implausible_gait_on_the_branch_ends_the_halving(human_case, same_verdicts):
    """The up branch's end on the `human_foot` case: after −0.25° fails, the halvings reach
    −0.4375°, where Newton converges on the branch to a gait whose step period exceeds the
    plausible one. Halving on past it (−0.46875° found, −0.4375° spurious again) gives the
    same rows and the same event; stopping there saves those attempts."""
    kept, finer = _with_and_without(human_case, same_verdicts, halve_past_spurious=True)
    end = [e for e in kept.events if e.startswith("branch ends")]
    assert len(end) == 1 and "last attempt at -0.4375 deg: Newton rejected: spurious: step period" \
        in end[0]
    assert end == [e for e in finer.events if e.startswith("branch ends")]
    assert kept.map_calls < finer.map_calls
