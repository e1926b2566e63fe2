"""``--force gait`` redraws only the figures of the stages that changed (issue 11, item 3).

Each figure has its own key (its stages' output hashes, the video for Fig. 4); a figure whose
key is the previous report's and whose file is intact is copied, not redrawn.
"""

import json
from pathlib import Path

import pytest

from pipeline.cache import file_sha256
from pipeline.figures import registry
from pipeline.figures.registry import FigureSpec, render_figures
from pipeline.figures.style import message_figure
from pipeline.report import REPORT_MANIFEST, previous_figures
from pipeline.runner import RunResult, StageRecord


def _result(run_dir: Path, foot_hash: str, gait_hash: str) -> RunResult:
    records = {name: StageRecord(name, run_dir / name, "cached", "key", digest, 0.0)
               for name, digest in (("foot", foot_hash), ("gait", gait_hash))}
    return RunResult(run_dir=run_dir, stages={}, records=records)


@pytest.fixture
def drawn(monkeypatch):
    calls: list[str] = []

    def spec(name, needs):
        def draw(_result, _video):
            calls.append(name)
            return message_figure(name, "a figure")
        return FigureSpec(name, f"{name} caption", needs, draw)

    monkeypatch.setattr(registry, "figure_specs",
                        lambda: [spec("foot.png", ("foot",)), spec("gait.png", ("gait",))])
    return calls


def _render(run_dir: Path, result: RunResult, previous):
    out = run_dir / f".tmp{len(list(run_dir.glob('.tmp*')))}"
    out.mkdir()
    written, keys = render_figures(result, out, video=None, previous=previous)
    for path in out.iterdir():
        path.replace(run_dir / path.name)
    return written, keys


def test_only_the_figures_of_a_changed_stage_are_redrawn(tmp_path, drawn):
    written, keys = _render(tmp_path, _result(tmp_path, "f1", "g1"), None)
    assert drawn == ["foot.png", "gait.png"] and [w[0] for w in written] == list(keys)
    before = file_sha256(tmp_path / "foot.png")
    written2, keys2 = _render(tmp_path, _result(tmp_path, "f1", "g2"), keys)
    assert drawn == ["foot.png", "gait.png", "gait.png"]  # the foot figure was copied
    assert written2 == written and keys2["foot.png"] == keys["foot.png"]
    assert keys2["gait.png"] != keys["gait.png"]
    assert file_sha256(tmp_path / "foot.png") == before


def test_previous_figures_lists_only_intact_files_with_a_key(tmp_path):
    for name in ("a.png", "b.png", "c.png"):
        (tmp_path / name).write_bytes(name.encode())
    files = {name: file_sha256(tmp_path / name) for name in ("a.png", "b.png", "c.png")}
    manifest = {"key": "k", "files": files, "figure_keys": {"a.png": "ka", "b.png": "kb"}}
    (tmp_path / REPORT_MANIFEST).write_text(json.dumps(manifest), "utf-8")
    (tmp_path / "b.png").write_bytes(b"changed since")
    assert previous_figures(tmp_path) == {"a.png": "ka"}
    (tmp_path / REPORT_MANIFEST).unlink()
    assert previous_figures(tmp_path) == {}


def _stage_folder(run_dir: Path, gait_json: dict) -> StageRecord:
    """A committed gait folder (gait.json + a CSV, its manifest) and its record."""
    from pipeline.cache import MANIFEST_NAME, combined_hash, directory_hashes

    folder = run_dir / "gait"
    folder.mkdir(exist_ok=True)
    (folder / "gait.json").write_text(json.dumps(gait_json), "utf-8")
    (folder / "steps.csv").write_text("start,step\n0,0\n", "utf-8")
    hashes = directory_hashes(folder)
    manifest = {"files": hashes, "output_hash": combined_hash(hashes)}
    (folder / MANIFEST_NAME).write_text(json.dumps(manifest), "utf-8")
    return StageRecord("gait", folder, "computed", "key", manifest["output_hash"], 0.0)


def test_a_rerun_that_differs_only_in_its_route_keeps_its_figures(tmp_path, drawn):
    # --force gait computes the same numbers again, from the previous run's orbits: gait.json's
    # "seconds", its search record and the map calls differ, and no figure draws them: the gait
    # figure is copied (before, the first forced run after a cold one redrew Figs. 6, 7 and the
    # slope map, 1.2-1.8 s); a changed number redraws it
    gait = {"found": True, "search": {"seconds": 0.62, "map_calls": 49},
            "slope_map": {"seconds": 11.0, "events": []},
            "period_two": {"found": True, "attempts": 2}}
    first = _stage_folder(tmp_path, gait)
    foot = StageRecord("foot", tmp_path / "foot", "cached", "key", "f1", 0.0)
    result = RunResult(run_dir=tmp_path, stages={}, records={"foot": foot, "gait": first})
    _, keys = _render(tmp_path, result, None)
    again = _stage_folder(tmp_path, gait | {"search": {"seconds": 0.74, "map_calls": 49},
                                            "slope_map": {"seconds": 13.8, "events": []}})
    assert again.output_hash != first.output_hash
    result.records["gait"] = again
    _, keys2 = _render(tmp_path, result, keys)
    assert keys2 == keys and drawn == ["foot.png", "gait.png"]
    warm = _stage_folder(tmp_path, gait | {"search": {"strategy": "warm start", "map_calls": 1},
                                           "slope_map": {"map_calls": 286, "events": []},
                                           "period_two": {"found": True, "attempts": 1,
                                                          "warm_start": True}})
    result.records["gait"] = warm
    _, keys_warm = _render(tmp_path, result, keys2)
    assert keys_warm["gait.png"] == keys["gait.png"] and len(drawn) == 2
    changed = _stage_folder(tmp_path, gait | {"slope_map": {"seconds": 13.8,
                                                            "events": ["a flip at -2 deg"]}})
    result.records["gait"] = changed
    _, keys3 = _render(tmp_path, result, keys2)
    assert keys3["gait.png"] != keys["gait.png"] and drawn[-1] == "gait.png" and len(drawn) == 3
