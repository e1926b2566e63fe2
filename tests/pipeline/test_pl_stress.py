"""End to end through ``run-pipeline`` on two of issue 9's stress cases (seed 0).

``fps_24``: a 24 fps clip whose last stance ends 3 frames before the recording does; the
Hampel filter's 3-sample end window used to reject the planted ankle's last x and the stance
was lost (7 true, 6 used). ``shake``: a camera shaking by 2 px per frame (and drifting 8 px):
the summary says so and every stance is used. The other cases and seeds: bench_stress.py.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

import keypoints.synthetic as ks
from keypoints.synthetic.cases import case
from pipeline.cli import app


def run(root: Path, name: str) -> tuple[str, dict, dict]:
    spec = case(name)
    sequence = ks.generate(spec)
    folder = root / name
    ks.write_openpose(sequence, folder)
    result = CliRunner().invoke(app, [str(folder), "--data-dir", str(root / "data"),
                                      "--until", "trajectory", "--fps", str(spec.fps)])
    assert result.exit_code == 0, result.output
    run_dir = root / "data" / name
    trajectory = json.loads((run_dir / "trajectory" / "trajectory.json").read_text())
    tracks = json.loads((run_dir / "keypoints" / "tracks.json").read_text())
    return result.output, trajectory, {"tracks": tracks, "truth": sequence.truth}


@pytest.mark.parametrize("name", ["fps_24", "shake"])
def test_every_stance_used(tmp_path: Path, name: str) -> None:
    output, trajectory, extra = run(tmp_path, name)
    truth = extra["truth"]
    assert trajectory["stance_count"] == len(truth.stances) == 7
    shake_px = extra["tracks"]["camera_shake_px"]
    if name == "shake":  # the fast part of the 2 px jitter: 2 · √(2/3) px at 30 fps
        assert 0.8 < shake_px < 2.0
        assert "camera shake" in output
    else:
        assert shake_px == 0.0 and "camera shake" not in output
