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
