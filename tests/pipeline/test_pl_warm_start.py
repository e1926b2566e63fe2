"""`pipeline.warm_start.previous_fixed_point`: a hint only where the last gait may seed this one."""

import json
import math

import numpy as np
import pytest

from dynamics.model.state import STATE_NAMES
from pipeline.cache import to_jsonable
from pipeline.params import GaitParams
from pipeline.warm_start import previous_fixed_point

PARAMS = {"study": GaitParams(), "search": None}


def write_gait(folder, params, *, found=True, theta=-0.39):
    folder.mkdir(parents=True, exist_ok=True)
    state = {name: 0.01 * i for i, name in enumerate(STATE_NAMES)}
    state["theta_rad"] = theta
    (folder / "gait.json").write_text(json.dumps({"found": found, "fixed_point": state}))
    (folder / "manifest.json").write_text(json.dumps(
        {"stage": "gait", "params": to_jsonable(params), "files": {"gait.json": "x"}}))
    return np.array([state[n] for n in STATE_NAMES])


def test_the_same_parameters_give_the_previous_fixed_point(tmp_path):
    expected = write_gait(tmp_path / "gait", PARAMS)
    np.testing.assert_array_equal(previous_fixed_point(tmp_path / "gait", PARAMS), expected)


@pytest.mark.parametrize("change", ["slope", "found", "nan", "corrupt", "manifest", "missing"])
def test_no_hint_where_the_last_gait_cannot_seed_this_one(tmp_path, change):
    folder = tmp_path / "gait"
    other = {"study": GaitParams(slope_deg=-4.0), "search": None}
    write_gait(folder, other if change == "slope" else PARAMS, found=change != "found",
               theta=math.nan if change == "nan" else -0.39)
    if change == "corrupt":
        (folder / "gait.json").write_text('{"found": true, "fixed_point": {"x_A1_m": ')
    if change == "manifest":
        (folder / "manifest.json").write_text("not json")
    if change == "missing":
        folder = tmp_path / "nothing"
    assert previous_fixed_point(folder, PARAMS) is None
