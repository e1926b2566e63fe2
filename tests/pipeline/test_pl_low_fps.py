"""A clip at 12 fps (whole-pipeline QA, issue 9): the default 6 Hz view filter is not below its
Nyquist frequency; the run stopped with ``error: [trajectory]: cutoff_hz = 6 Hz is not below the
Nyquist frequency 6 Hz`` although the stances are never low-passed. Now the default is lowered for
Fig. 4's view, with a warning; a cut-off the user sets is still checked (test_pl_end_to_end)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest
from typer.testing import CliRunner

import keypoints.synthetic as ks
from keypoints import FilterParams
from keypoints.synthetic.cases import case
from pipeline.cli import app
from pipeline.stages import view_filter


def test_view_filter_lowers_only_a_cutoff_the_rate_cannot_carry():
    six = FilterParams(cutoff_hz=6.0)
    assert view_filter(six, 12.0).cutoff_hz == pytest.approx(4.8)  # 0.8 of 6 Hz Nyquist
    assert view_filter(six, 12.5) == six  # 6 Hz < 6.25 Hz: kept
    savgol = FilterParams(cutoff_hz=6.0, filter="savgol")
    assert view_filter(savgol, 10.0) == savgol  # no cut-off to respect


def test_a_12_fps_clip_runs_with_the_default_filter(tmp_path: Path):
    spec = replace(case("human_foot"), fps=12.0, duration_s=3.0)
    folder = tmp_path / "fps12"
    ks.write_openpose(ks.generate(spec), folder)
    result = CliRunner().invoke(app, [str(folder), "--data-dir", str(tmp_path / "data"),
                                      "--fps", "12", "--until", "foot", "-q"])
    assert result.exit_code == 0, result.output
    assert ("warning: [trajectory]: Fig. 4's whole-track low-pass at 4.8 Hz, not the default "
            "6 Hz: the 12 fps clip") in result.output
    assert (tmp_path / "data" / "fps12" / "foot" / "fit.json").is_file()
