"""Many trials at once (issue 12 item 3): batch.csv, failures in their rows, workers, Dask.

Six small trials run ``--until foot`` one after the other: three 2.4 s OpenPose walkers (seed
1, whose foot angles do not settle in the fit's 50 iterations; seed 5, whose fitted ankle is
the farthest from the truth, +5.3 mm, of the eight seeds bench_pipeline_batch.py ``--ankles``
runs; seed 3 with its own 0.9 m leg), a TRC walker, a folder without a readable frame and a
truncated TRC (the other seeds and the second, identical TRC walker: the benchmark's ``--ankles``
sheet, asserted by its ``test_ankle_heights_of_eight_seeds``). The two-worker and Dask runs
check that the table does not depend on where a trial runs: a sheet of three (an OpenPose
walker, the TRC walker and a failing trial: each kind of row) gives the serial run's rows for
those trials, byte for byte. The gait columns are read from ``gait/gait.json`` like the others
(checked on a hand-made run folder, and on two trials through the whole study, whose first
stages are the serial run's, copied: cached by content).
"""

from __future__ import annotations

import importlib.util
import json
import shutil
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from keypoints.synthetic import SequenceSpec, generate, write_openpose
from pipeline.batch import COLUMNS, trial_row
from pipeline.cli import app

_SPEC = importlib.util.spec_from_file_location(
    "kp_markers_walker", Path(__file__).parents[1] / "keypoints" / "test_kp_markers.py")
assert _SPEC is not None and _SPEC.loader is not None
walker = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(walker)

FAILING = ("empty", "cut")
WALKERS = (1, 5, 3)  # seed 3: the 0.9 m leg
SMALL = ("walk1", "lab_a", "cut")  # the two-worker and Dask sheet: one row of each kind
FULL = ("walk1", "lab_a")  # through the whole study


def run(data_dir: Path, *args: str):
    return CliRunner().invoke(app, ["--data-dir", str(data_dir), *args])


def write_batch_trials(root: Path, seeds: tuple[int, ...]) -> list[str]:
    """Write the OpenPose walkers ``seeds``, two TRC walkers and two failing trials in ``root``.

    Returns the sheet's lines (header first) in that order: walkers, ``lab_a``, ``lab_b``,
    ``empty``, ``cut``; walker 3 has a 0.9 m leg.
    """
    lines = ["path,name,fps,leg_length_m"]
    for seed in seeds:
        write_openpose(generate(SequenceSpec(duration_s=2.4, seed=seed)), root / f"walk{seed}")
        lines.append(f"walk{seed},,30,{'0.9' if seed == 3 else ''}")
    sequence = walker.walker_sequence(duration_s=2.4)
    for name in ("lab_a", "lab_b"):
        walker.write_marker_walker(root / f"{name}.trc", sequence)
        lines.append(f"{name}.trc,{name},,")
    (root / "empty").mkdir()
    (root / "empty" / f"x_{0:012d}_keypoints.json").write_text("{")
    cut = walker.write_marker_walker(root / "cut.trc", sequence)
    cut.write_bytes(cut.read_bytes()[:-3000])
    return lines + ["empty,empty,30,", "cut.trc,cut,,"]


def _named(lines: list[str], names: tuple[str, ...]) -> list[str]:
    """The header and the sheet or table lines whose first field (path or name) is in ``names``."""
    return lines[:1] + [line for line in lines[1:] if line.split(",")[0].split(".")[0] in names]


@pytest.fixture(scope="module")
def trials(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The sheet of six trials (four that work, two that fail); ``small.csv``, ``full.csv``."""
    root = tmp_path_factory.mktemp("batch")
    lines = [line for line in write_batch_trials(root, WALKERS) if not line.startswith("lab_b")]
    (root / "trials.csv").write_text("\n".join(lines) + "\n")
    (root / "small.csv").write_text("\n".join(_named(lines, SMALL)) + "\n")
    (root / "full.csv").write_text("\n".join(_named(lines, FULL)) + "\n")
    return root / "trials.csv"


@pytest.fixture(scope="module")
def serial(trials: Path) -> tuple[Path, object]:
    """The batch with one worker (in this process)."""
    data = trials.parent / "serial"
    result = run(data, "--batch", str(trials), "--until", "foot", "--workers", "1")
    assert result.exit_code == 0, result.output
    return data, result


def _same_rows_as_serial(serial, other: Path) -> None:
    """``other``'s batch.csv is the serial table's header and SMALL rows, byte for byte."""
    data, _ = serial
    mine = (other / "batch.csv").read_text().splitlines()
    assert len(mine) == 1 + len(SMALL)
    assert mine == _named((data / "batch.csv").read_text().splitlines(), SMALL)


def test_batch_table_has_a_row_per_trial_and_the_errors(serial) -> None:
    data, result = serial
    table = pd.read_csv(data / "batch.csv", keep_default_na=False)
    assert tuple(table.columns) == COLUMNS and len(table) == len(WALKERS) + 3
    assert table["name"].tolist()[:3] == [f"walk{i}" for i in WALKERS]
    failed = table[table["error"] != ""]
    assert failed["name"].tolist() == list(FAILING)
    assert "no person in any of 1 frames" in failed["error"].iloc[0]
    assert "truncated TRC file" in failed["error"].iloc[1]
    good = table[table["error"] == ""]
    assert (good["stances"].astype(int) >= 2).all()
    assert (good["fit_rmse_m"].astype(float) < 5e-3).all()
    ankle = dict(zip(good["name"], good["ankle_height_m"].astype(float), strict=True))
    # the 0.1 m circle, the TRC walkers' 80 mm ellipse, and walk3 scaled to its 0.9 m leg
    # instead of the robot's 0.98 m. 8 mm: 1.5 px (5 mm) keypoint noise at 300 px/m, and on
    # these circle walkers the fitted ankle sits 1-7 mm high (mean +4 mm; the stance fusion's
    # rolling line per leg scatters by about ±4 mm): a known bias, stated in the README
    expected = {name: 0.1 for name in ankle} | {"lab_a": 0.08, "walk3": 0.1 * 0.9 / 0.98}
    assert ankle == pytest.approx(expected, abs=8e-3)
    assert (good["gait_found"] == "").all()  # --until foot
    warned = [line for line in result.stderr.splitlines() if line.startswith("warning: ")]
    assert any(line.startswith("warning: trial cut failed:") for line in warned)
    markdown = (data / "batch.md").read_text()
    assert "![feet and ankle paths](batch.png)" in markdown
    assert markdown.count("\n| ") == len(table) + 1
    assert (data / "batch.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_two_workers_give_the_same_table(trials: Path, serial) -> None:
    other = trials.parent / "two"
    result = run(other, "--batch", str(trials.parent / "small.csv"), "--until", "foot",
                 "--workers", "2")
    assert result.exit_code == 0, result.output
    _same_rows_as_serial(serial, other)


def test_a_dask_cluster_gives_the_same_table(trials: Path, serial) -> None:
    distributed = pytest.importorskip("distributed")
    other = trials.parent / "dask"
    with distributed.LocalCluster(processes=False, n_workers=1, threads_per_worker=1,
                                  dashboard_address=None) as cluster:
        result = run(other, "--batch", str(trials.parent / "small.csv"), "--until", "foot",
                     "--scheduler", cluster.scheduler_address)
    assert result.exit_code == 0, result.output
    _same_rows_as_serial(serial, other)


def test_a_rerun_recomputes_nothing(trials: Path, serial) -> None:
    data, _ = serial
    manifests = sorted(data.glob("*/*/manifest.json"))
    before = {p: p.stat().st_mtime_ns for p in manifests}
    table = (data / "batch.csv").read_bytes()
    result = run(data, "--batch", str(trials), "--until", "foot")
    assert result.exit_code == 0, result.output
    assert {p: p.stat().st_mtime_ns for p in manifests} == before
    assert (data / "batch.csv").read_bytes() == table


def test_inputs_on_the_command_line_make_a_batch(trials: Path, tmp_path: Path) -> None:
    folders = [str(trials.parent / "walk1"), str(trials.parent / "lab_a.trc")]
    result = run(tmp_path, *folders, "--fps", "30", "--until", "trajectory")
    assert result.exit_code == 0, result.output
    table = pd.read_csv(tmp_path / "batch.csv", keep_default_na=False)
    assert table["name"].tolist() == ["walk1", "lab_a"] and (table["error"] == "").all()
    assert (tmp_path / "walk1" / "trajectory" / "manifest.json").is_file()


def _one_line_error(result, fragment: str) -> None:
    assert result.exit_code == 2, result.output
    last = result.stderr.strip().splitlines()[-1]
    assert last.startswith("error: ") and fragment in last, result.stderr


def test_batch_mistakes_are_one_line_errors(trials: Path, tmp_path: Path) -> None:
    walk = str(trials.parent / "walk1")
    _one_line_error(run(tmp_path, walk, walk), "several trials are named walk1")
    _one_line_error(run(tmp_path, walk, str(trials.parent / "walk5"), "--name", "x"),
                    "--name names one run")
    sheet = tmp_path / "bad.csv"
    sheet.write_text("folder,name\nwalk1,a\n")
    _one_line_error(run(tmp_path, "--batch", str(sheet)), "columns must be path")
    sheet.write_text(f"path,fps\n{walk},fast\n")
    _one_line_error(run(tmp_path, "--batch", str(sheet)), "line 2: fps 'fast' is not a number")
    _one_line_error(run(tmp_path, "--batch", str(tmp_path / "none.csv")), "none.csv")


def test_trial_row_reads_every_column_from_the_run_files(tmp_path: Path) -> None:
    run_dir = tmp_path / "t"
    for stage in ("trajectory", "foot", "gait"):
        (run_dir / stage).mkdir(parents=True)
    pd.DataFrame({"stance": [0, 0, 1, 2], "leg": ["L"] * 4}).to_csv(
        run_dir / "trajectory" / "stances.csv", index=False)
    pd.DataFrame({"x_m": [-0.05, 0.0, 0.2], "y_m": [-0.02, -0.08, -0.01]}).to_csv(
        run_dir / "foot" / "foot.csv", index=False)
    (run_dir / "foot" / "fit.json").write_text(json.dumps(
        {"rmse_m": 0.001, "rollover_radius_m": 0.3, "plausible": True,
         "confidence": "uncertain"}))
    gait = {"found": True, "stable": False, "max_abs_multiplier": 1.5, "step_length_m": 0.6,
            "speed_m_s": 0.7, "max_friction_ratio": 0.2}
    (run_dir / "gait" / "gait.json").write_text(json.dumps(gait))
    row = trial_row(run_dir, "t")
    assert row == {"name": "t", "stances": 3, "foot_length_m": pytest.approx(0.25),
                   "ankle_height_m": pytest.approx(0.08), "rollover_radius_m": 0.3,
                   "fit_rmse_m": 0.001, "plausible": True, "gait_found": True, "stable": False,
                   "max_abs_multiplier": 1.5, "step_length_m": 0.6, "speed_m_s": 0.7,
                   "max_friction_ratio": 0.2, "error": "",
                   "confidence": "uncertain"}
    (run_dir / "foot" / "fit.json").write_text(json.dumps({"foot_length_m": 0.27}))
    assert trial_row(run_dir, "t")["foot_length_m"] == 0.27  # the fit's own value wins


def test_gait_columns_of_a_full_batch(trials: Path, serial, tmp_path: Path) -> None:
    """Two trials through the whole study (a tiny gait study): the gait columns are gait.json's.

    Their keypoints, trajectory and foot stages are the serial run's (copied: the cache keys
    are the inputs' contents and the parameters, which the [gait] table does not change).
    """
    for name in FULL:
        shutil.copytree(serial[0] / name, tmp_path / "data" / name)
    config = tmp_path / "tiny.toml"
    config.write_text("[gait]\nsteps = 2\nperturbed_starts = 1\nforce_steps = 1\n"
                      "period_two = false\nslope_map_deg = [-3.5, -2.5]\nslope_map_points = 2\n")
    copied = {n: (tmp_path / "data" / n / "foot" / "manifest.json").read_text() for n in FULL}
    # the serial run's fps (30, the sheet's) is in walk1's keys: --fps unset would not be
    result = run(tmp_path / "data", "--batch", str(trials.parent / "full.csv"), "--config",
                 str(config))
    assert result.exit_code == 0, result.output
    assert {n: (tmp_path / "data" / n / "foot" / "manifest.json").read_text()
            for n in FULL} == copied  # taken from the cache
    table = pd.read_csv(tmp_path / "data" / "batch.csv", keep_default_na=False)
    for name, row in zip(table["name"], table.to_dict("records"), strict=True):
        gait = json.loads((tmp_path / "data" / name / "gait" / "gait.json").read_text())
        assert row["gait_found"] == gait["found"] and row["error"] == ""
        if gait["found"]:
            assert row["stable"] == gait["stable"]
            assert row["step_length_m"] == pytest.approx(gait["step_length_m"], rel=1e-8)
            assert row["max_abs_multiplier"] == pytest.approx(gait["max_abs_multiplier"],
                                                              rel=1e-8)
