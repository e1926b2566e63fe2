"""Every user error through the CLI: one line ``error: ...`` on stderr, exit code 2."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from footdesign import FootProfile
from pipeline.cli import app, normalise_force


@pytest.fixture
def runner() -> CliRunner:
    return CliRunner()


def invoke(runner: CliRunner, tmp_path: Path, *args: str):
    return runner.invoke(app, ["--data-dir", str(tmp_path / "data"), *args])


def assert_one_line_error(result, *fragments: str) -> None:
    assert result.exit_code == 2, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("error: ")
    assert "Traceback" not in result.output
    for fragment in fragments:
        assert fragment in lines[0]


@pytest.fixture
def ellipse_csv(tmp_path: Path) -> Path:
    path = tmp_path / "ellipse.csv"
    FootProfile.ellipse(a_m=0.12, b_m=0.06, center_m=(0.03, -0.02), cells=720).to_csv(path)
    return path


def test_version(runner):
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0
    assert result.stdout.startswith("run-pipeline (pose2foot) ")


@pytest.mark.parametrize("length", ["50", "0.05"])
def test_a_leg_length_in_the_wrong_units_is_named(runner, tmp_path, length):
    """Centimetres (or millimetres, or feet) given as metres: the leg length named, not "no
    complete stance" after the stages have run on a 50 m walker."""
    result = invoke(runner, tmp_path, "--leg-length-m", length)
    assert_one_line_error(result, "subject_leg_length_m", "0.2–3.0 m", length)


def test_no_such_folder(runner, tmp_path):
    result = invoke(runner, tmp_path, str(tmp_path / "nope"))
    assert_one_line_error(result, "nope", "no such folder")
    assert not (tmp_path / "data").exists()


def test_unknown_config_key(runner, tmp_path, ellipse_csv):
    config = tmp_path / "c.toml"
    config.write_text("[gait]\nhip_mass = 80\n")
    result = invoke(runner, tmp_path, "--foot", str(ellipse_csv), "--config", str(config))
    assert_one_line_error(result, "c.toml [gait]", "unknown key 'hip_mass'")


@pytest.mark.parametrize(
    ("table", "fragment"),
    [
        ("[gait]\nhip_mass_kg = -80.0\n", "hip_mass_kg = -80.0 is out of range"),
        ("[gait]\nslope_deg = 90\n", "slope_deg = 90.0 is out of range"),
        ("[gait]\nstiffness_n_m = 0\n", "stiffness_n_m"),
        ("[trajectory]\nmin_stance_s = 0.0\n", "[trajectory]: TrajectoryParams.min_stance_s"),
        ("[trajectory]\ncutoff_hz = -1.0\n", "[trajectory]: FilterParams.cutoff_hz must be > 0"),
        ("[keypoints]\nfps = -1.0\n", "fps"),
    ],
)
def test_config_value_out_of_range(runner, tmp_path, table, fragment):
    config = tmp_path / "c.toml"
    config.write_text(table)
    folder = tmp_path / "frames"
    folder.mkdir()
    result = invoke(runner, tmp_path, str(folder), "--config", str(config))
    assert_one_line_error(result, fragment)


def test_unknown_config_table(runner, tmp_path, ellipse_csv):
    config = tmp_path / "c.toml"
    config.write_text("[dynamics]\nk = 1\n")
    result = invoke(runner, tmp_path, "--foot", str(ellipse_csv), "--config", str(config))
    assert_one_line_error(result, "unknown table or key 'dynamics'")


def test_foot_not_convex(runner, tmp_path):
    path = tmp_path / "dent.csv"
    x = np.linspace(-0.1, 0.15, 41)
    # a rocker sole (lowest under the ankle) with a 3 mm dent up into it, centred at x = 20 mm
    y = -0.08 + 1.5 * x**2 + 0.003 * np.exp(-(((x - 0.02) / 0.01) ** 2))
    path.write_text("x_m,y_m\n" + "".join(f"{a},{b}\n" for a, b in zip(x, y, strict=True)))
    result = invoke(runner, tmp_path, "--foot", str(path))
    assert_one_line_error(result, "dent.csv", "not convex", "inside the convex hull")
    # the point named lies in the dent (x within 15 mm of its centre)
    named_x_mm = float(result.stderr.split("(")[1].split(",")[0])
    assert abs(named_x_mm - 20.0) < 15.0


def test_foot_wrong_columns(runner, tmp_path):
    path = tmp_path / "cols.csv"
    path.write_text("x,y\n0,-0.1\n0.1,-0.1\n")
    assert_one_line_error(invoke(runner, tmp_path, "--foot", str(path)), "cols.csv", "x_m")


def test_foot_missing_file(runner, tmp_path):
    result = invoke(runner, tmp_path, "--foot", str(tmp_path / "none.csv"))
    assert_one_line_error(result, "none.csv", "no such file")


def test_unwritable_data_folder(runner, tmp_path, ellipse_csv):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    result = runner.invoke(app, ["--data-dir", str(blocker / "data"), "--foot", str(ellipse_csv)])
    assert_one_line_error(result, "cannot create the data folder")


def test_folder_and_foot_are_exclusive(runner, tmp_path, ellipse_csv):
    result = invoke(runner, tmp_path, str(tmp_path), "--foot", str(ellipse_csv))
    assert_one_line_error(result, "not both")


def test_stage_not_in_a_foot_run(runner, tmp_path, ellipse_csv):
    result = invoke(runner, tmp_path, "--foot", str(ellipse_csv), "--until", "trajectory")
    assert_one_line_error(result, "--until trajectory", "not a stage of this run")


def test_bad_stage_name_is_a_usage_error(runner, tmp_path):
    result = invoke(runner, tmp_path, "--until", "dynamics")
    assert result.exit_code == 2
    assert "dynamics" in result.output


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["--force"], ["--force", "all"]),
        (["--force", "foot"], ["--force", "foot"]),
        (["--force", "my_frames"], ["--force", "all", "my_frames"]),
        (["--force", "--quiet"], ["--force", "all", "--quiet"]),
        (["--force=gait"], ["--force=gait"]),
    ],
)
def test_bare_force_means_all(args, expected):
    assert normalise_force(args) == expected


def test_print_config_round_trips(runner, tmp_path):
    import tomllib

    result = runner.invoke(app, ["--print-config"])
    assert result.exit_code == 0
    tables = tomllib.loads(result.stdout)
    assert set(tables) == {"keypoints", "trajectory", "foot", "gait", "design"}
    assert tables["gait"]["hip_mass_kg"] == 80.0 and tables["gait"]["slope_deg"] == -3.0
    assert tables["gait"]["friction_coefficient"] == 0.5
    assert tables["trajectory"]["cutoff_hz"] == 6.0
    config = tmp_path / "all.toml"
    config.write_text(result.stdout)
    again = invoke(runner, tmp_path, "--config", str(config), "--until", "keypoints", "-q")
    assert again.exit_code == 0, again.output
