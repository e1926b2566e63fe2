"""A report written again takes the summary rows of unchanged stages from the last one (issue 11).

``--force gait`` recomputes the gait only: the keypoints, trajectory and foot rows are the last
report's (``report.json`` ``stage_rows``, keyed by each stage's output hash and the code), so
their artifacts are not loaded (the keypoints artifacts' reader imports pandas, 0.2 s).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from pipeline.report import REPORT_MANIFEST, reusable_rows, row_keys
from pipeline.runner import RunResult, Stage, StageRecord
from pipeline.summary import stage_rows


class _Artifact:
    """Stands in for a stage artifact in the summary (`pipeline.summary.ROWS` reads it)."""


def _result(tmp_path: Path, hashes: dict[str, str], loads: list[str]) -> RunResult:
    def loader(name: str):
        def load(_directory: Path) -> _Artifact:
            loads.append(name)
            raise AssertionError(f"{name} loaded")  # only a stage without known rows gets here
        return load

    stages = {name: Stage(name=name, version="1", params={}, compute=lambda *a: None,
                          load=loader(name)) for name in hashes}
    records = {name: StageRecord(name, tmp_path / name, "cached", "k", digest, 0.0)
               for name, digest in hashes.items()}
    return RunResult(run_dir=tmp_path, stages=stages, records=records)


def test_rows_of_a_stage_with_an_unchanged_key_are_reused_without_loading_it(tmp_path):
    loads: list[str] = []
    result = _result(tmp_path, {"keypoints": "k1", "trajectory": "t1"}, loads)
    keys = row_keys(result)
    last = {"stage_rows": {"keypoints": {"key": keys["keypoints"], "rows": [["frames", "94"]]},
                           "trajectory": {"key": keys["trajectory"], "rows": [["stances", "4"]]}}}
    known = reusable_rows(last, keys)
    assert stage_rows(result, known) == {"keypoints": [("frames", "94")],
                                         "trajectory": [("stances", "4")]}
    assert loads == []


def test_a_changed_output_hash_or_report_version_is_a_new_key(tmp_path, monkeypatch):
    loads: list[str] = []
    before = row_keys(_result(tmp_path, {"keypoints": "k1", "trajectory": "t1"}, loads))
    after = row_keys(_result(tmp_path, {"keypoints": "k1", "trajectory": "t2"}, loads))
    assert before["keypoints"] == after["keypoints"]
    assert before["trajectory"] != after["trajectory"]
    last = {"stage_rows": {name: {"key": key, "rows": [["a", "b"]]}
                           for name, key in before.items()}}
    assert set(reusable_rows(last, after)) == {"keypoints"}
    import pipeline.report as report

    monkeypatch.setattr(report, "REPORT_VERSION", "test")
    assert row_keys(_result(tmp_path, {"keypoints": "k1"}, loads))["keypoints"] != \
        before["keypoints"]


def test_a_report_without_rows_or_with_damaged_ones_reuses_nothing():
    keys = {"keypoints": "a"}
    assert reusable_rows(None, keys) == {}
    assert reusable_rows({"stage_rows": "x"}, keys) == {}
    assert reusable_rows({"stage_rows": {"keypoints": "x"}}, keys) == {}
    assert reusable_rows({"stage_rows": {"keypoints": {"key": "b", "rows": []}}}, keys) == {}


def test_force_gait_reuses_the_rows_and_imports_no_pandas(tmp_path, fast_config):
    """End to end: the same report.md rows, no pandas in the ``--force gait`` process."""
    command = ("import sys; from pipeline.cli import app; sys.argv = ['run-pipeline'] + "
               "sys.argv[1:]\ntry:\n    app()\nexcept SystemExit as e:\n    assert not e.code\n"
               "print('PANDAS' if 'pandas' in sys.modules else 'NO-PANDAS')")
    args = ["--data-dir", str(tmp_path), "--config", str(fast_config), "--quiet"]
    subprocess.run([sys.executable, "-c", command, *args], check=True, timeout=600,
                   capture_output=True)
    report = tmp_path / "example" / "report.md"
    first = json.loads((tmp_path / "example" / REPORT_MANIFEST).read_text())
    out = subprocess.run([sys.executable, "-c", command, *args, "--force", "gait"], check=True,
                         timeout=600, capture_output=True, text=True)
    assert out.stdout.strip().splitlines()[-1] == "NO-PANDAS"
    again = json.loads((tmp_path / "example" / REPORT_MANIFEST).read_text())
    unchanged = ("keypoints", "trajectory", "foot")
    assert [again["stage_rows"][n] for n in unchanged] == [first["stage_rows"][n]
                                                          for n in unchanged]
    head = [row for n in unchanged for row in first["stage_rows"][n]["rows"]]
    assert again["summary"][: len(head)] == head and head
    assert report.read_text().count("| quantity | value |") == 1
