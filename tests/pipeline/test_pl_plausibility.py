"""The foot stage's plausibility through the CLI (issue 9, item 7): keys, warnings, --strict.

The bundled example (a 0.26 m human-like foot, 0.98 m leg) gives a plausible foot; the same
frames with ``--leg-length-m 0.5`` (the scale halved: every metre of the stances half what it
should be) give a foot far too small, which the summary names and ``--strict`` makes an error
(exit 2) before the gait stage. The real clip ``../shared/real/sports2d_demo4`` (read from the
shared folder next to the repository, never copied) must give its 5 forward stances and a
plausible foot.
"""

from __future__ import annotations

import json
import tarfile
from pathlib import Path

import pytest
from typer.testing import CliRunner

from pipeline.cli import app

UNTIL_FOOT = ("--until", "foot")
PLAUSIBILITY_KEYS = ("foot_length_m", "ankle_height_m", "heel_xy_m", "toe_xy_m",
                     "rollover_radius_m", "plausible", "warnings", "uncertainty")
UNCERTAINTY_KEYS = ("method", "replicates", "heel_sd_m", "toe_sd_m", "profile_sd_max_m")
REAL = Path(__file__).resolve().parents[2] / ".." / "shared" / "real"
FAST = "[gait]\nsteps = 2\nperturbed_starts = 1\nforce_steps = 1\nperiod_two = false\n"


def invoke(*args: str):
    return CliRunner().invoke(app, list(args))


def fit_json(run: Path) -> dict:
    return json.loads((run / "foot" / "fit.json").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def example_run(tmp_path_factory) -> tuple[Path, str]:
    data = tmp_path_factory.mktemp("plausible")
    result = invoke("--data-dir", str(data), *UNTIL_FOOT)
    assert result.exit_code == 0, result.output
    return data / "example", result.output


def test_fit_json_has_the_plausibility_keys(example_run):
    info = fit_json(example_run[0])
    for key in PLAUSIBILITY_KEYS:
        assert key in info, key
    assert tuple(info["uncertainty"]) == UNCERTAINTY_KEYS
    assert info["uncertainty"]["method"] == "stance bootstrap"
    assert info["stance_count"] == 5
    # the foot.csv extent is foot_length_m
    rows = (example_run[0] / "foot" / "foot.csv").read_text().splitlines()[1:]
    xs = [float(r.split(",")[0]) for r in rows]
    assert info["foot_length_m"] == pytest.approx(max(xs) - min(xs), abs=1e-6)


def test_the_example_foot_is_plausible_and_said_so(example_run):
    run, output = example_run
    info = fit_json(run)
    assert info["plausible"] is True, info["warnings"]
    for row in ("foot length / ankle height", "roll-over radius", "foot uncertainty",
                "foot plausible"):
        assert row in output
    assert (run / "foot" / "uncertainty.csv").is_file()


def test_a_wrong_leg_length_is_a_warning(tmp_path):
    result = invoke("--data-dir", str(tmp_path), "--leg-length-m", "0.5", *UNTIL_FOOT)
    assert result.exit_code == 0, result.output
    info = fit_json(tmp_path / "example")
    assert info["plausible"] is False
    # every metre is halved: the ankle height (80 mm → 40 mm) is below the human range; the
    # length is too, unless the heel's end is poorly determined (its bootstrap SD says so)
    assert any(w.startswith(("foot length", "ankle height")) and "below" in w
               for w in info["warnings"])
    assert "foot plausible" in result.output and "no: " in result.output


def test_strict_stops_an_implausible_foot_before_the_gait(tmp_path):
    config = tmp_path / "fast.toml"
    config.write_text(FAST)
    result = invoke("--data-dir", str(tmp_path), "--config", str(config),
                    "--leg-length-m", "0.5", "--strict")
    assert result.exit_code == 2
    assert "implausible foot" in result.output and "below the human range" in result.output
    assert "Traceback" not in result.output
    assert (tmp_path / "example" / "foot" / "fit.json").is_file()
    assert not (tmp_path / "example" / "gait").exists()


@pytest.fixture(scope="module")
def real_run(tmp_path_factory) -> Path:
    archive = REAL / "sports2d_demo4_keypoints.tar.gz"
    if not archive.is_file():
        pytest.skip(f"{archive} is not there (the shared real clip)")
    root = tmp_path_factory.mktemp("real")
    with tarfile.open(archive) as tar:
        tar.extractall(root, filter="data")
    data = root / "data"
    result = invoke(str(root / "sports2d_demo4"), "--data-dir", str(data), "--fps", "30",
                    *UNTIL_FOOT)
    assert result.exit_code == 0, result.output
    return data / "sports2d_demo4"


def test_the_real_clip_gives_its_five_forward_stances(real_run):
    trajectory = json.loads((real_run / "trajectory" / "trajectory.json").read_text())
    assert trajectory["stance_count"] == 5


def test_the_real_clip_gives_a_plausible_foot(real_run):
    info = fit_json(real_run)
    assert info["plausible"] is True, info["warnings"]


def test_the_real_clip_fits_all_five_stances(real_run):
    # the second stance's last 3 samples sit on the passing swing foot (MediaPipe puts both
    # labels there: its ankle moves back 31 mm): they are cut, the rest of it is fitted
    info = fit_json(real_run)
    assert info["stance_count"] == 5
    (note,) = info["stances_left_out"]
    assert note.startswith("stance ") and " samples " in note and "left out" in note
