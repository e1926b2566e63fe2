"""The design stage's computation and files: workers do not change the numbers; files round-trip.

A fitted human-like foot (tests/dynamics/data/foot_hl8.csv) is given as the foot artifact
(`FootFit.from_profile`: its reference path is its own rolling path over the rolling range). The
design runs once in this process and once on two spawned worker processes
(`pipeline.executor.JobRunner`): every number of ``design.json`` must be identical — each
candidate is a pure function of its job, and the runner returns results in order.
"""

import json
from pathlib import Path

import numpy as np
import pytest

from dynamics import CompliantBiped, find_limit_cycle, study_gait
from dynamics.design import FootDesign, GaitAnalysis
from footdesign import FootFit, FootProfile
from footdesign.export import outline_mm, read_dxf_outline_mm
from pipeline.executor import JobRunner
from pipeline.params import DesignParams, GaitParams
from pipeline.stages import reference_path, run_design

DATA = Path(__file__).parents[1] / "dynamics" / "data"
STUDY = GaitParams(perturbed_starts=4, steps=100, period_two=False)
# two segments, one per worker: a pooled run that returned them out of order would differ
DESIGN = DesignParams(enabled=True, anchor_radii_m=(0.3, 0.4), anchor_centres_x_m=(-0.02,),
                      segment_points=8)


@pytest.fixture(scope="module")
def inputs():
    foot = FootFit.from_profile(FootProfile.from_csv(DATA / "foot_hl8.csv"), source="test")
    walker = CompliantBiped(**STUDY.biped_kwargs())
    cycle = find_limit_cycle(walker, foot.profile)
    study = study_gait(walker, foot.profile, cycle=cycle, n_starts=1, n_steps=2,
                       period_two=False)
    return foot, GaitAnalysis.of(study, None)


def _run(inputs, map_fn):
    foot, gait = inputs
    params = {"design": DESIGN, "study": STUDY, "search": None}
    return run_design(foot, gait, params, map_fn, lambda done, total: None)


@pytest.fixture(scope="module")
def serial(inputs):
    return _run(inputs, lambda fn, items: [fn(i) for i in items])


def test_two_workers_give_the_same_design(inputs, serial, tmp_path):
    with JobRunner(workers=2) as runner:
        pooled = _run(inputs, runner.map)
    a, b = dict(serial.summary), dict(pooled.summary)
    a.pop("seconds"), b.pop("seconds")
    assert json.dumps(a, sort_keys=True, default=str) == json.dumps(b, sort_keys=True,
                                                                    default=str)
    np.testing.assert_array_equal(serial.foot.xy_m, pooled.foot.xy_m)


def test_design_files_round_trip(serial, tmp_path):
    serial.save(tmp_path)
    for name in ("foot.csv", "curvature.csv", "rollover.csv", "foot.svg", "foot.dxf", "foot.stl",
                 "gait.json", "design.json", "slope_map.csv", "paths.csv"):
        assert (tmp_path / name).is_file(), name
    info = json.loads((tmp_path / "design.json").read_text())
    for key in ("found", "path_rmse_m", "max_path_error_m", "target_max_abs_multiplier",
                "slope_deg", "evaluations", "seconds", "tradeoff"):
        assert key in info, key
    assert info["found"] == (info.get("reason") in ("", None))
    assert len(info["tradeoff"]) >= 8
    assert set(info["tradeoff"][0]) >= {"path_rmse_m", "max_abs_multiplier", "stable"}
    gait = json.loads((tmp_path / "gait.json").read_text())
    assert gait["slope_deg"] == pytest.approx(-3.0) and "stable_slope_ranges_deg" in gait
    back = FootDesign.load(tmp_path)
    assert back.summary["path_rmse_m"] == pytest.approx(serial.summary["path_rmse_m"], rel=1e-12)
    assert np.max(np.abs(back.foot.table.h_m - serial.foot.table.h_m)) < 1e-12
    assert np.max(np.hypot(*(read_dxf_outline_mm(tmp_path / "foot.dxf")
                              - outline_mm(serial.foot)).T)) <= 0.1


def test_a_given_foot_is_its_own_reference(inputs):
    foot, _ = inputs
    ref = reference_path(foot)
    lo, hi = foot.roll_range_rad
    assert ref.gamma_rad[0] == pytest.approx(lo) and ref.gamma_rad[-1] == pytest.approx(hi)
