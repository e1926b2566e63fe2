"""Shared pieces of the slope-map tests: the example foot's limit cycle, two maps' verdicts,
and their rows' gaps."""

from pathlib import Path

import numpy as np
import pytest

from dynamics import CompliantBiped, Section, find_limit_cycle
from footdesign import FootProfile

EXAMPLE_FOOT_CSV = Path(__file__).parent / "data" / "foot_example_human.csv"


@pytest.fixture(scope="session")
def cold_cycle():
    """``cold_cycle(name)``: ``find_limit_cycle(CompliantBiped(), foot)`` without a guess on the
    foot ``data/<name>.csv``, searched once per session (a pure function of the walker and the
    foot: every module that reads the same cold search shares it; a LimitCycle is frozen)."""
    found = {}

    def get(name: str):
        if name not in found:
            foot = FootProfile.from_csv(EXAMPLE_FOOT_CSV.parent / f"{name}.csv")
            found[name] = find_limit_cycle(CompliantBiped(), foot)
        return found[name]

    return get


@pytest.fixture(scope="session")
def cycle(cold_cycle):
    """The Table I biped's limit cycle at −3° on the bundled example's fitted foot (searched
    once for every module that continues it to a nearby slope)."""
    lc = cold_cycle(EXAMPLE_FOOT_CSV.stem)
    assert lc.found, lc.reason
    return lc


def _same_verdicts(ref, out):
    """Assert equal events, stable ranges and (slope, branch, found, stable) rows.

    Returns the number of period-2 rows found.
    """
    assert ref.events == out.events
    assert ref.stable_ranges_deg() == out.stable_ranges_deg()
    assert [(p.slope_deg, p.branch, p.found, p.stable) for p in ref.points] == \
        [(p.slope_deg, p.branch, p.found, p.stable) for p in out.points]
    return sum(p.found and p.branch == "period-2" for p in ref.points)


def _close_rows(ref, out, walker, foot, *, rel, state_tol, branch=None):
    """Assert found rows' max |λ|, min real λ within ``rel`` of max |λ|, states (scaled) within
    ``state_tol``; only ``branch``'s rows when given. Returns how many multipliers differ."""
    section = Section(walker, foot)
    differ = 0
    for a, b in zip(ref.points, out.points, strict=True):
        if not a.found or branch not in (None, a.branch):
            continue
        for name in ("max_abs_multiplier", "min_real_multiplier"):
            gap = abs(getattr(a, name) - getattr(b, name))
            assert gap <= rel * a.max_abs_multiplier, (a.slope_deg, a.branch, name)
            differ += gap > 0
        gap = np.abs(section.restrict(a.state) - section.restrict(b.state)) / section.scale
        assert np.max(gap) <= state_tol, (a.slope_deg, a.branch)
    return differ


@pytest.fixture
def same_verdicts():
    """`_same_verdicts`: two slope maps' events, ranges and flags are equal."""
    return _same_verdicts


@pytest.fixture
def close_rows():
    """`_close_rows`: two slope maps' rows agree within tolerances."""
    return _close_rows
