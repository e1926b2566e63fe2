"""The inputs a gait lab has, through the CLI: TRC / C3D markers, COCO_17 and COCO_133 layouts.

The marker walker is `tests/keypoints/test_kp_markers.py`'s (loaded by path: the test folders
are not packages). Runs stop after the foot (``--until foot``): the gait stage reads only the
foot, whatever the input was.
"""

from __future__ import annotations

import importlib.util
import json
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from keypoints import get_layout
from keypoints.synthetic import SequenceSpec, generate, write_openpose
from pipeline.cli import app

_SPEC = importlib.util.spec_from_file_location(
    "kp_markers_walker", Path(__file__).parents[1] / "keypoints" / "test_kp_markers.py")
assert _SPEC is not None and _SPEC.loader is not None
walker = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(walker)


def run(tmp_path: Path, *args: str):
    return CliRunner().invoke(app, ["--data-dir", str(tmp_path / "data"), *args])


def table_text(stdout: str) -> str:
    """The summary table's text with the borders out and wrapped cells joined."""
    return " ".join(re.sub(r"[│┃┌┐└┘├┤┬┴┼─]", " ", stdout).split())


def one_line_error(result, *fragments: str) -> str:
    assert result.exit_code == 2, result.output
    lines = result.stderr.strip().splitlines()
    assert lines[-1].startswith("error: ") and "Traceback" not in result.output, result.output
    for fragment in fragments:
        assert fragment in lines[-1], lines[-1]
    return lines[-1]


@pytest.fixture(scope="module")
def sequence():
    return walker.walker_sequence(duration_s=3.0)


def test_trc_runs_through_the_stages_and_is_cached(tmp_path: Path, sequence) -> None:
    path = walker.write_marker_walker(tmp_path / "trial.trc", sequence)
    first = run(tmp_path, str(path), "--until", "foot")
    assert first.exit_code == 0, first.output
    run_dir = tmp_path / "data" / "trial"
    info = json.loads((run_dir / "keypoints" / "tracks.json").read_text())
    assert info["source_kind"] == "trc" and info["fps"] == 60.0 and info["layout"] == "MARKERS"
    assert "3-D trc markers on the sagittal plane, 1000 px/m known" in table_text(first.stdout)
    assert len({*np.loadtxt(run_dir / "trajectory" / "stances.csv", delimiter=",",
                            skiprows=1, usecols=0)}) == len(sequence.truth.stances)
    manifest = (run_dir / "keypoints" / "manifest.json").read_text()
    again = run(tmp_path, str(path), "--until", "foot")
    assert again.exit_code == 0
    assert (run_dir / "keypoints" / "manifest.json").read_text() == manifest
    text = path.read_text().splitlines()
    path.write_text("\n".join(text[:-1] + [text[-1].replace("\t", "\t1", 1)]) + "\n")
    changed = run(tmp_path, str(path), "--until", "keypoints")
    assert changed.exit_code == 0
    assert (run_dir / "keypoints" / "manifest.json").read_text() != manifest  # bytes hashed


def test_c3d_in_mm_with_its_own_markers_through_the_config(tmp_path: Path, sequence) -> None:
    labels = walker.marker_set(walker.CUSTOM)
    path = walker.write_marker_walker(tmp_path / "lab.c3d", sequence, labels, units="mm")
    one_line_error(run(tmp_path, str(path), "--until", "foot"), "no marker for RHip",
                   "[keypoints] markers")
    config = tmp_path / "lab.toml"
    mapping = ", ".join(f"{k}={v}" for k, v in labels.items())
    config.write_text(f'[keypoints]\nmarkers = "{mapping}"\n')
    result = run(tmp_path, str(path), "--config", str(config), "--until", "foot")
    assert result.exit_code == 0, result.output
    info = json.loads((tmp_path / "data" / "lab" / "keypoints" / "tracks.json").read_text())
    assert info["source_kind"] == "c3d" and "in mm" in info["source_notes"][0]
    assert "RHeel=R_CALC" in info["source_notes"][1]


@pytest.mark.parametrize("suffix", [".trc", ".c3d"])
def test_truncated_marker_file_is_one_line_exit_2(tmp_path: Path, sequence, suffix: str) -> None:
    path = walker.write_marker_walker(tmp_path / f"cut{suffix}", sequence)
    path.write_bytes(path.read_bytes()[:-2000])
    one_line_error(run(tmp_path, str(path)), str(path), "truncated")


def test_marker_file_mistakes(tmp_path: Path, sequence) -> None:
    one_line_error(run(tmp_path, str(tmp_path / "none.trc")), "none.trc: no such file")
    path = walker.write_marker_walker(tmp_path / "t.trc", sequence)
    video = tmp_path / "t.mp4"
    video.write_bytes(b"")
    one_line_error(run(tmp_path, "--video", str(video), str(path)), "not used with a 3-D marker")
    bad = tmp_path / "bad.toml"
    bad.write_text('[keypoints]\nmarkers = "RHeel"\n')
    one_line_error(run(tmp_path, str(path), "--config", str(bad)), "not KEYPOINT=MARKER")


def _as_layout(sequence, layout: str):
    """The sequence's people re-indexed into ``layout`` by name (absent names: ``0, 0, 0``)."""
    source, target = get_layout(sequence.layout).names, get_layout(layout).names
    people = []
    for frame in sequence.people:
        out = np.zeros((len(frame), len(target), 3))
        for j, name in enumerate(target):
            if name in source:
                out[:, j] = frame[:, source.index(name)]
        people.append(out)
    return replace(sequence, people=people, layout=layout)


TINY_GAIT = ("[gait]\nsteps = 2\nperturbed_starts = 1\nforce_steps = 1\nperiod_two = false\n"
             "slope_map_deg = [-3.5, -2.5]\nslope_map_points = 2\n")


@pytest.mark.parametrize(("layout", "until"), [("COCO_17", None), ("COCO_133", "foot")])
def test_coco_layouts_are_detected_and_run_end_to_end(tmp_path: Path, layout: str,
                                                      until: str | None) -> None:
    """HALPE_26 holds every COCO body and foot point; face and hands are left missing.

    COCO_17 runs the whole study (a tiny gait study) and its report is read. The gait stage
    reads only the foot, whatever the layout, and the report's rows are the summary table's
    (`pipeline.summary`), so COCO_133 stops after the foot and its table is read.
    """
    sequence = _as_layout(generate(SequenceSpec(duration_s=3.0, layout="HALPE_26")), layout)
    folder = write_openpose(sequence, tmp_path / layout.lower())
    config = tmp_path / "tiny.toml"
    config.write_text(TINY_GAIT)
    stop = [] if until is None else ["--until", until]
    result = run(tmp_path, str(folder), "--fps", "30", "--config", str(config), *stop)
    assert result.exit_code == 0, result.output
    run_dir = tmp_path / "data" / layout.lower()
    assert json.loads((run_dir / "keypoints" / "tracks.json").read_text())["layout"] == layout
    fit = json.loads((run_dir / "foot" / "fit.json").read_text())
    assert fit["rmse_m"] < 3e-3
    no_feet = layout == "COCO_17"
    assert ("estimated from the ankle only" in table_text(result.stdout)) == no_feet
    if until is None:
        assert "found" in json.loads((run_dir / "gait" / "gait.json").read_text())
        report = (run_dir / "report.md").read_text()
        assert "| foot keypoints | none in COCO_17: heel strike and toe-off estimated" in report


def test_suspect_values_are_in_the_summary(tmp_path: Path, example_copy: Path) -> None:
    path = sorted(example_copy.glob("*_keypoints.json"))[30]
    data = json.loads(path.read_text())
    data["people"][0]["pose_keypoints_2d"][0] = 1e308
    path.write_text(json.dumps(data))
    result = run(tmp_path, str(example_copy), "--until", "keypoints")
    assert result.exit_code == 0, result.output
    assert any("suspect keypoints treated as missing in 1 frame" in line
               for line in result.stderr.splitlines() if line.startswith("warning: "))
    assert "1 absurd coordinate in 1 frame: treated as missing" in table_text(result.stdout)
