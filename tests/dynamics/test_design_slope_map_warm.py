"""`slope_map(..., warm_rows=)`: each period-1 row first solved from an earlier map's state there.

On Goswami's compass gait (test_design_slope_map), from 3° down to 5.5° and up to 2° on a
0.25° grid (a flip at 4.3°: period-2 rows from 4.5° on, the first searched from scratch, the
others continued): from the map's own rows (`SlopeMap.warm_rows`, read back from
``slope_map_states.csv`` as the gait stage reads them) every row's Newton takes no step, so
every row — flags, multipliers, fixed point, step, friction, a period-2 row's deferred D(G∘G)
once made — and every event is the cold map's bit for bit, for fewer map calls (one Newton
evaluation a row instead of the prediction's guess and corrections, no deferred D(G∘G) made);
rows whose earlier state is stale (moved off the fixed point) fall back to the prediction's
route, again the cold map's rows bit for bit.
"""

import dataclasses

import numpy as np
import pytest

from dynamics.design import GaitAnalysis, SlopeMapSettings, slope_map
from dynamics.design.gait_analysis import read_warm_rows
from dynamics.design.slope_map import SlopeMap, foot_sha256
from footdesign import FootProfile
from tests.dynamics.test_design_slope_map import GOSWAMI, POINT, _goswami_cycle

SETTINGS = SlopeMapSettings(slope_range_deg=(-5.5, -2.0), points=15)


@pytest.fixture(scope="module")
def cold():
    cycle = _goswami_cycle()
    assert cycle.found, cycle.reason
    return cycle, slope_map(GOSWAMI, POINT, cycle, settings=SETTINGS)


def _same_rows(a: SlopeMap, b: SlopeMap) -> None:
    assert len(a.points) == len(b.points)
    for p, q in zip(a.points, b.points, strict=True):  # every field, bit for bit
        for f in dataclasses.fields(p):
            x, y = getattr(p, f.name), getattr(q, f.name)
            if f.name == "completion":  # a deferred D(G∘G): the same bits once made
                assert (x is None) == (y is None), (p.slope_deg, f.name)
                x, y = (None, None) if x is None else (x(), y())
            if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
                np.testing.assert_array_equal(x, y)
            elif f.name != "map_calls" and not (x != x and y != y):  # NaN: a missing row's
                assert x == y, (p.slope_deg, f.name, x, y)
    assert a.events == b.events


def test_the_states_file_gives_back_the_rows_exactly(cold, tmp_path):
    _, smap = cold
    rows = smap.warm_rows()
    period_two = [r for r in rows if r[1] == "period-2"]
    assert len(rows) - len(period_two) == 14 and len(period_two) >= 3  # not the study slope's
    assert {r[3] for r in rows} <= {"central", "forward"}
    GaitAnalysis.of(_study(), smap).save(tmp_path)
    back, foot = read_warm_rows(tmp_path)
    assert foot == smap.foot_sha256 == foot_sha256(POINT) != foot_sha256(FootProfile.circle(0.3))
    assert [r[:2] for r in back] == [r[:2] for r in rows]
    for (_, _, a, ra), (_, _, b, rb) in zip(rows, back, strict=True):
        np.testing.assert_array_equal(a, b)
        assert ra == rb


def test_a_map_from_its_own_rows_is_the_same_map_for_fewer_calls(cold):
    cycle, smap = cold
    warm = slope_map(GOSWAMI, POINT, cycle, settings=SETTINGS, warm_rows=smap.warm_rows(),
                     warm_foot=smap.foot_sha256)
    deferred = [p.completion for p in warm.points if p.completion is not None]
    assert deferred and not any(d.made for d in deferred)  # no prediction needed them
    _same_rows(warm, smap)
    assert warm.map_calls < smap.map_calls
    assert warm.jacobian_calls == smap.jacobian_calls  # one DG a row either way


def test_stale_rows_fall_back_to_the_prediction(cold):
    cycle, smap = cold
    stale = [(s, branch, state + 1e-3 * np.r_[0.0, 0.0, 1.0, np.zeros(9)], rule)
             for s, branch, state, rule in smap.warm_rows()]
    warm = slope_map(GOSWAMI, POINT, cycle, settings=SETTINGS, warm_rows=stale,
                     warm_foot=smap.foot_sha256)
    _same_rows(warm, smap)
    assert warm.map_calls > smap.map_calls  # the stale starts' Newton calls are counted
    assert warm.jacobian_calls == smap.jacobian_calls  # but no DG step is spent on them


def _study():
    from dynamics import study_gait

    return study_gait(GOSWAMI, POINT, cycle=_goswami_cycle(), n_starts=1, n_steps=2)


def test_other_slopes_are_not_taken(cold):
    cycle, smap = cold
    shifted = [(s + 0.1, *rest) for s, *rest in smap.warm_rows()]
    warm = slope_map(GOSWAMI, POINT, cycle, settings=SETTINGS, warm_rows=shifted,
                     warm_foot=smap.foot_sha256)
    _same_rows(warm, smap)
    assert warm.map_calls == smap.map_calls


def test_rows_of_another_foot_are_not_taken(cold):
    cycle, smap = cold
    warm = slope_map(GOSWAMI, POINT, cycle, settings=SETTINGS, warm_rows=smap.warm_rows(),
                     warm_foot=foot_sha256(FootProfile.circle(0.3)))
    _same_rows(warm, smap)
    assert warm.map_calls == smap.map_calls  # not even tried
