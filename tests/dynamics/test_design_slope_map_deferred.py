"""A slope-map row's full DG deferred until a prediction reads it (issue 11, branch h-rows).

On the bundled example's fitted foot (tests/dynamics/data/foot_example_human.csv), Table I biped:

* a continued period-1 row with ``defer_jacobian``: the same fixed point, step and recorded DG
  step as without, ``n_structural`` map calls fewer; its full DG, made later
  (`LimitCycle.completion`), is the eager row's bit for bit and its calls are claimed once;
  its multipliers, the eigenvalues of Vᵀ DG V (`tangent_multipliers`), are those of the full DG
  within 1e-6 of max |λ| (they differ by Newton's residual, tolerance 1e-7 scaled, times the
  columns off T: measured ≤ 3e-7 on the generator's feet);
* a continued period-2 row of the map: its deferred D(G∘G) (`GaitPoint.completion`) is the
  eager checks' (`checked_period_two` without ``defer``) bit for bit, its multipliers within
  1e-6 of max |λ| of the eager ones;
* the structural zeros are exact and the multipliers sorted by decreasing modulus.
"""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from dynamics import CompliantBiped, SearchSettings, Section, find_limit_cycle
from dynamics.design import SlopeMapSettings, serial_map, slope_map
from dynamics.design.period_two_checks import checked_period_two
from footdesign import FootProfile

FOOT = FootProfile.from_csv(Path(__file__).parent / "data" / "foot_example_human.csv")
BIPED = CompliantBiped()
ROWS = SlopeMapSettings().period_one_search(SearchSettings(floquet_directions="tangent"))


def _rows(cycle, *, defer):
    near = dataclasses.replace(BIPED, slope_rad=math.radians(-3.25))
    return find_limit_cycle(near, FOOT, cycle.state, settings=ROWS,
                            jacobian=cycle.multipliers.matrix, defer_jacobian=defer)


def _close(a, b, rel):
    assert a.shape == b.shape
    assert np.max(np.abs(a - b)) <= rel * np.max(np.abs(b))


def test_a_deferred_period_one_row_is_the_eager_row_for_fewer_calls(cycle):
    eager, lazy = _rows(cycle, defer=False), _rows(cycle, defer=True)
    assert eager.found and lazy.found, (eager.reason, lazy.reason)
    np.testing.assert_array_equal(lazy.state, eager.state)
    assert (lazy.step_length_m, lazy.step_period_s) == (eager.step_length_m, eager.step_period_s)
    assert lazy.completion is not None and eager.completion is None
    assert lazy.multipliers.matrix is None and not lazy.completion.made
    n_s = Section(BIPED, FOOT).n_structural
    assert lazy.map_calls == eager.map_calls - n_s
    assert lazy.jacobian_calls == eager.jacobian_calls == 1
    np.testing.assert_array_equal(lazy.completion(), eager.multipliers.matrix)
    assert lazy.completion.claim() == {"map calls": n_s, "jacobian calls": 0}
    assert not lazy.completion.claim()  # claimed once
    _close(lazy.multipliers.nontrivial, eager.multipliers.nontrivial, 1e-6)
    assert lazy.multipliers.stable == eager.multipliers.stable
    assert np.all(lazy.multipliers.structural == 0) and lazy.multipliers.structural.size == n_s
    mods = np.abs(lazy.multipliers.nontrivial)
    assert np.all(np.diff(mods) <= 0)


@pytest.fixture(scope="module")
def period_two_rows(cycle):
    smap = slope_map(BIPED, FOOT, cycle, map_fn=serial_map,
                     settings=SlopeMapSettings(slope_range_deg=(-3.75, -3.0), points=4))
    rows = [p for p in smap.points if p.branch == "period-2" and p.completion is not None]
    assert rows, smap.events
    return rows


def test_a_deferred_period_two_row_is_the_eager_checks_bit_for_bit(period_two_rows):
    opts, search = SlopeMapSettings(), SearchSettings(floquet_directions="tangent")
    for row in period_two_rows:
        walker = dataclasses.replace(BIPED, slope_rad=math.radians(row.slope_deg))
        newton = Section(walker, FOOT, search.rtol)
        z1 = newton.restrict(row.state)
        z2 = newton(z1)  # Newton's last evaluation: G(z1) at the search's rtol
        checking = Section(walker, FOOT, opts.period_two_dg_rtol)
        assert row.rule in {"central", "forward"}
        rule = dataclasses.replace(search, floquet_differences=row.rule)
        eager = checked_period_two(checking, rule, z1, z2)
        assert eager is not None and eager.completion is None
        np.testing.assert_array_equal(row.completion(), eager.multipliers.matrix)
        lam = np.sort_complex(eager.multipliers.nontrivial)
        assert row.max_abs_multiplier == pytest.approx(eager.multipliers.max_abs, rel=1e-6)
        assert row.min_real_multiplier == pytest.approx(float(np.min(lam.real)), rel=1e-6)


def test_a_deferred_dg_pickles_made_or_not(cycle):
    """A direction may run in another process (`slope_map(..., map_fn=)`): its rows pickle."""
    import pickle

    lazy = _rows(cycle, defer=True)
    back = pickle.loads(pickle.dumps(lazy.completion))
    assert not back.made
    np.testing.assert_array_equal(back(), lazy.completion())
    again = pickle.loads(pickle.dumps(lazy.completion))
    assert again.made and again.claim() == lazy.completion.claim()
