"""`pipeline.warm_start.previous_gait`: the previous period-2 orbit beside the fixed point."""

import json

import numpy as np
import pytest

from dynamics.model.state import STATE_NAMES
from pipeline.cache import to_jsonable
from pipeline.params import GaitParams
from pipeline.warm_start import PreviousGait, previous_gait

PARAMS = {"study": GaitParams(), "search": None}


def write_gait(folder, params, period_two):
    folder.mkdir(parents=True, exist_ok=True)
    state = {name: 0.01 * i for i, name in enumerate(STATE_NAMES)}
    gait = {"found": True, "fixed_point": state, "period_two": period_two}
    (folder / "gait.json").write_text(json.dumps(gait))
    (folder / "manifest.json").write_text(json.dumps(
        {"stage": "gait", "params": to_jsonable(params), "files": {"gait.json": "x"}}))
    return np.array([state[n] for n in STATE_NAMES])


def test_the_previous_orbit_comes_with_the_fixed_point(tmp_path):
    orbit = np.arange(24.0).reshape(2, 12) / 10
    fixed = write_gait(tmp_path, PARAMS, {"found": True, "states": orbit.tolist()})
    hint = previous_gait(tmp_path, PARAMS)
    assert hint is not None
    np.testing.assert_array_equal(hint.fixed_point, fixed)
    np.testing.assert_array_equal(hint.period_two, orbit[0])


@pytest.mark.parametrize("record", [
    {}, {"found": False, "reason": "no period-2 gait near the flip"},
    {"found": True, "states": [[1.0] * 11, [1.0] * 11]}, {"found": True, "states": "x"},
    {"found": True, "states": [[float("nan")] * 12] * 2}, {"found": True},
])
def test_no_orbit_hint_where_the_record_has_none(tmp_path, record):
    fixed = write_gait(tmp_path, PARAMS, record)
    hint = previous_gait(tmp_path, PARAMS)
    assert hint is not None and hint.period_two is None
    np.testing.assert_array_equal(hint.fixed_point, fixed)


def test_no_hint_at_all_for_other_parameters(tmp_path):
    write_gait(tmp_path, {"study": GaitParams(slope_deg=-4.0), "search": None},
               {"found": True, "states": [[0.0] * 12] * 2})
    assert previous_gait(tmp_path, PARAMS) is None


def test_a_hint_holds_finite_states():
    with pytest.raises(ValueError, match="12 finite"):
        PreviousGait(np.zeros(12), np.full(12, np.nan))


def test_the_slope_map_rows_come_with_it(tmp_path):
    from dynamics.design.gait_analysis import STATES_COLUMNS, STATES_FILE

    write_gait(tmp_path, PARAMS, {})
    state = [0.1 * i + 1e-17 * i for i in range(12)]
    lines = [",".join(STATES_COLUMNS), ",".join(["-2.5", "period-1", "forward", "abc",
                                                 *(repr(x) for x in state)])]
    (tmp_path / STATES_FILE).write_text("\n".join(lines) + "\n")
    hint = previous_gait(tmp_path, PARAMS)
    assert hint is not None and len(hint.slope_map_rows) == 1 and hint.slope_map_foot == "abc"
    slope, branch, got, rule = hint.slope_map_rows[0]
    assert (slope, branch, rule) == (-2.5, "period-1", "forward")
    np.testing.assert_array_equal(got, state)
    (tmp_path / STATES_FILE).write_text("\n".join([lines[0], lines[1].replace("forward", "?")]))
    assert previous_gait(tmp_path, PARAMS).slope_map_rows == ()  # a malformed file: no rows
