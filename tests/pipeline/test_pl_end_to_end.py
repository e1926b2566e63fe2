"""The whole study through the CLI on the bundled example: files of DESIGN §7, cache, reruns."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

import footdesign
import keypoints
import pipeline.stages
from dynamics import GaitStudy
from footdesign import FootFit, FootProfile
from keypoints import KeypointTracks, StanceTrajectories
from pipeline.cli import app
from pipeline.study import bundled_example

FAST = ("[gait]\nsteps = 4\nperturbed_starts = 2\nforce_steps = 2\nmorph = false\nslope = false\n"
        "slope_map_deg = [-3.5, -2.5]\nslope_map_points = 2\n")
# (a small study, the direct gait search only and a three-slope map: the full study is the
# benchmark's, the full slope map is test_the_full_slope_map_end_to_end's)
FULL_MAP = FAST.replace("slope_map_deg = [-3.5, -2.5]\nslope_map_points = 2\n", "")
STAGES = ("keypoints", "trajectory", "foot", "gait")
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def invoke(data_dir: Path, config: Path, *args: str):
    return CliRunner().invoke(app, ["--data-dir", str(data_dir), "--config", str(config), *args])


@pytest.fixture(scope="module")
def study(tmp_path_factory) -> tuple[Path, Path, object]:
    """One cold run of the example with a small gait study, shared by the read-only tests."""
    root = tmp_path_factory.mktemp("e2e")
    config = root / "fast.toml"
    config.write_text(FAST)
    result = invoke(root / "data", config)
    assert result.exit_code == 0, result.output
    return root / "data" / "example", config, result


def columns(path: Path) -> list[str]:
    return list(pd.read_csv(path, nrows=1).columns)


def test_stage_folders_have_manifests(study):
    run_dir, _, _ = study
    for stage in STAGES:
        manifest = json.loads((run_dir / stage / "manifest.json").read_text())
        assert manifest["stage"] == stage
        assert {
            "stage_version",
            "key",
            "inputs",
            "params",
            "package_version",
            "timings",
            "files",
            "output_hash",
        } <= set(manifest)
        assert manifest["files"], stage
        assert all((run_dir / stage / name).is_file() for name in manifest["files"])


def test_keypoints_and_trajectory_files(study):
    run_dir, _, _ = study
    assert {"frame", "t_s", "track", "keypoint", "x_px", "y_px", "confidence"} <= set(
        columns(run_dir / "keypoints" / "tracks.csv")
    )
    stances = pd.read_csv(run_dir / "trajectory" / "stances.csv")
    assert {"stance", "leg", "t_s", "x_m", "y_m", "leg_angle_rad"} <= set(stances.columns)
    truth = json.loads((bundled_example() / "truth.json").read_text())
    assert stances["stance"].nunique() == len(truth["stances"])  # all 5 complete stances
    assert set(stances["leg"]) == {"L", "R"}
    # the stance ankle heights of the truth (the example's legs are the robot's 0.98 m), to the
    # issue's 2 mm stance-height target
    true_y = np.concatenate([np.asarray(s["y_m"]) for s in truth["stances"]])
    assert truth["leg_length_m"] == pytest.approx(0.98)
    assert stances["y_m"].median() == pytest.approx(np.median(true_y), abs=2e-3)
    mean = pd.read_csv(run_dir / "trajectory" / "mean.csv")
    assert {"phase", "x_m", "y_m", "leg_angle_rad", "x_sd_m", "y_sd_m"} <= set(mean.columns)
    assert mean["phase"].iloc[0] == 0.0 and mean["phase"].iloc[-1] == pytest.approx(1.0)


def test_foot_files(study):
    run_dir, _, _ = study
    foot = pd.read_csv(run_dir / "foot" / "foot.csv")
    assert list(foot.columns) == ["x_m", "y_m"]
    assert (foot["y_m"] < 0).all()
    roll = pd.read_csv(run_dir / "foot" / "rollover.csv")
    assert ["gamma_rad", "ankle_x_m", "ankle_y_m", "contact_x_m", "contact_y_m", "mode"] == list(
        roll.columns[:6]
    )
    assert roll["gamma_rad"].iloc[0] == pytest.approx(-math.pi / 2)
    assert roll["gamma_rad"].iloc[-1] == pytest.approx(math.pi / 2)
    assert set(roll["mode"]) <= {"heel_pivot", "roll", "toe_pivot"}
    fit = json.loads((run_dir / "foot" / "fit.json").read_text())
    assert {
        "rmse_m",
        "max_error_m",
        "gamma_roll_start_rad",
        "gamma_roll_end_rad",
        "rotation_rad",
    } <= set(fit)
    assert 0.0 <= fit["rmse_m"] <= fit["max_error_m"] < 0.02
    assert fit["gamma_roll_start_rad"] < fit["gamma_roll_end_rad"]


def test_example_foot_is_the_dynamics_tests_fixture(study):
    # tests/dynamics/data/foot_example_human.csv is this run's foot.csv: the gait numbers the
    # README quotes for the example (flip −6.55, 0.989 m) are tested on it there. The run is
    # deterministic; 1 µm allows for BLAS rounding across machines.
    run_dir, _, _ = study
    fixture = Path(__file__).parents[1] / "dynamics" / "data" / "foot_example_human.csv"
    made = FootProfile.from_csv(run_dir / "foot" / "foot.csv")
    kept = FootProfile.from_csv(fixture)
    gamma = np.linspace(-math.pi / 2, math.pi / 2, 721)
    np.testing.assert_allclose(made.support(gamma)[0], kept.support(gamma)[0], atol=1e-6)


def test_gait_files(study):
    run_dir, _, _ = study
    gait = json.loads((run_dir / "gait" / "gait.json").read_text())
    keys = {
        "found",
        "stable",
        "fixed_point",
        "floquet_multipliers",
        "max_abs_multiplier",
        "step_length_m",
        "step_period_s",
        "speed_m_s",
        "max_friction_ratio",
        "friction_coefficient",
        "slips",
        "converged_from",
    }
    assert keys <= set(gait)
    assert isinstance(gait["found"], bool) and isinstance(gait["stable"], bool)
    assert gait["friction_coefficient"] == 0.5
    assert set(gait["fixed_point"]) >= {
        "x_A1_m",
        "y_A1_m",
        "theta_rad",
        "L1_m",
        "psi_rad",
        "L2_m",
        "theta_dot_rad_s",
        "psi_dot_rad_s",
    }
    assert ["t_s", "foot", "normal_N", "tangential_N", "ratio"] == columns(
        run_dir / "gait" / "forces.csv"
    )[:5]
    assert (run_dir / "gait" / "steps.csv").is_file()
    if gait["found"]:
        assert gait["step_length_m"] > 0 and gait["step_period_s"] > 0
        assert gait["slips"] == (gait["max_friction_ratio"] >= gait["friction_coefficient"])
        assert gait["stable"] == (gait["max_abs_multiplier"] < 1.0)
    else:
        assert gait["reason"]


def test_report_and_figures(study):
    run_dir, _, result = study
    report = (run_dir / "report.md").read_text()
    for name in ("fig4_stance.png", "fig5_foot.png", "fig6_convergence.png", "fig7_forces.png"):
        assert f"]({name})" in report
        assert (run_dir / name).read_bytes()[:8] == PNG_MAGIC
    assert "| stances used | 5 (" in report
    assert "| files |" in report
    assert "stances used" in result.stdout and "gait found" in result.stdout


def test_second_run_does_no_work(study, monkeypatch):
    run_dir, config, _ = study
    calls: list[str] = []

    def spy(owner, name: str):
        real = getattr(owner, name)

        def recorded(*args, **kwargs):
            calls.append(name)
            return real(*args, **kwargs)

        monkeypatch.setattr(owner, name, recorded)

    for owner, names in ((keypoints, ("read_input", "track_walker", "extract_trajectories")),
                         (footdesign, ("fit_foot_stances",)), (pipeline.stages, ("study_gait",))):
        for name in names:  # the stages import the first four where they run
            spy(owner, name)
    for artifact in (KeypointTracks, StanceTrajectories, FootFit, GaitStudy):
        spy(artifact, "load")
    manifests = {s: (run_dir / s / "manifest.json").read_text() for s in STAGES}
    report = (run_dir / "report.json").read_text()
    result = invoke(run_dir.parent, config, "--verbose")
    assert result.exit_code == 0, result.output
    assert calls == []  # nothing computed, nothing even loaded
    assert {s: (run_dir / s / "manifest.json").read_text() for s in STAGES} == manifests
    assert (run_dir / "report.json").read_text() == report
    for stage in STAGES:
        assert f"{stage}: cached" in result.stderr
    assert "report: cached" in result.stderr


def status_of(result) -> dict[str, str]:
    found = {}
    for line in result.stderr.splitlines():
        stage, _, what = line.partition(": ")
        if stage in STAGES and what.split(" ")[0] in ("cached", "computing", "forced"):
            found[stage] = what.split(" ")[0]
    return found


@pytest.fixture
def private_run(study, tmp_path):
    """A copy of the shared run's data folder, for tests that change it."""
    import shutil

    run_dir, config, _ = study
    shutil.copytree(run_dir.parent, tmp_path / "data")
    return tmp_path / "data", config


def test_small_slope_map_files(study):
    run_dir, _, result = study
    smap = pd.read_csv(run_dir / "gait" / "slope_map.csv")
    assert {-3.5, -3.0, -2.5} <= set(smap["slope_deg"])
    assert "slope map" in result.stdout


def test_the_full_slope_map_end_to_end(private_run, tmp_path):
    """The one pipeline run of the default map ([-6, -0.25] deg, 24 slopes, -3 deg among them)."""
    data_dir, _ = private_run
    config = tmp_path / "full.toml"
    config.write_text(FULL_MAP)
    result = invoke(data_dir, config, "--verbose")
    assert result.exit_code == 0, result.output
    assert status_of(result)["gait"] == "computing"
    run_dir = data_dir / "example"
    smap = pd.read_csv(run_dir / "gait" / "slope_map.csv")
    assert list(smap.columns[:9]) == ["slope_deg", "branch", "found", "max_abs_multiplier",
                                      "stable", "step_length_m", "step_period_s", "speed_m_s",
                                      "max_friction_ratio"]
    one = smap[smap["branch"] == "period-1"]
    assert one["slope_deg"].nunique() == 24 and -3.0 in set(one["slope_deg"])
    assert one["slope_deg"].min() == -6.0 and one["slope_deg"].max() == -0.25
    gait = json.loads((run_dir / "gait" / "gait.json").read_text())
    assert gait["slope_deg"] == -3.0
    at_study = one[one["slope_deg"] == -3.0].iloc[0]
    assert at_study["max_abs_multiplier"] == pytest.approx(gait["max_abs_multiplier"], rel=1e-9)
    stable = smap[smap["stable"].astype(bool)]
    for lo, hi in gait["stable_slope_ranges_deg"]:  # each range's ends are stable rows
        assert {lo, hi} <= set(stable["slope_deg"])
    assert bool(gait["stable_slope_ranges_deg"]) == (not stable.empty)
    assert "walks stably on" in result.stdout
    assert (run_dir / "slope_map.png").read_bytes()[:8] == PNG_MAGIC


def test_gait_parameter_reruns_only_gait(private_run, tmp_path):
    data_dir, _ = private_run
    config = tmp_path / "mu.toml"
    config.write_text(FAST + "friction_coefficient = 0.45\n")
    result = invoke(data_dir, config, "--verbose")
    assert result.exit_code == 0, result.output
    assert status_of(result) == {
        "keypoints": "cached",
        "trajectory": "cached",
        "foot": "cached",
        "gait": "computing",
    }
    gait = json.loads((data_dir / "example" / "gait" / "gait.json").read_text())
    assert gait["friction_coefficient"] == 0.45


def test_filter_cutoff_reruns_from_its_stage(private_run, tmp_path):
    """The [trajectory] filter keys rerun the trajectory stage, not tracking; the stances are
    smoothed within themselves (not low-passed), so they come out the same and the foot and
    gait stages stay cached."""
    data_dir, _ = private_run
    run_dir = data_dir / "example"
    tracks_manifest = (run_dir / "keypoints" / "manifest.json").read_text()
    config = tmp_path / "cut.toml"
    config.write_text(FAST + "[trajectory]\ncutoff_hz = 5.0\n")
    result = invoke(data_dir, config, "--verbose")
    assert result.exit_code == 0, result.output
    assert status_of(result) == {
        "keypoints": "cached",
        "trajectory": "computing",
        "foot": "cached",
        "gait": "cached",
    }
    assert (run_dir / "keypoints" / "manifest.json").read_text() == tracks_manifest
    assert json.loads((run_dir / "keypoints" / "tracks.json").read_text())["filter"] == "none"
    info = json.loads((run_dir / "trajectory" / "trajectory.json").read_text())
    assert info["filter"].startswith("none; within each stance: ")  # stances not low-passed


def test_cutoff_above_nyquist_names_the_config_table(private_run, tmp_path):
    data_dir, _ = private_run
    config = tmp_path / "cut.toml"
    config.write_text(FAST + "[trajectory]\ncutoff_hz = 100\n")
    result = invoke(data_dir, config, "--verbose")
    assert result.exit_code == 2
    assert status_of(result) == {"keypoints": "cached", "trajectory": "computing"}
    assert result.stderr.strip().splitlines()[-1] == (
        f"error: {config} [trajectory]: cutoff_hz = 100 Hz is not below the Nyquist frequency "
        "15 Hz (half the 30 Hz sampling rate)"
    )


def test_cutoff_in_the_keypoints_table_is_an_unknown_key(tmp_path):
    config = tmp_path / "old.toml"
    config.write_text(FAST + "[keypoints]\ncutoff_hz = 5.0\n")
    result = invoke(tmp_path / "data", config)
    assert result.exit_code == 2
    line = result.stderr.strip().splitlines()[-1]
    assert line.startswith(f"error: {config} [keypoints]: unknown key 'cutoff_hz' (known: "), line
    assert not (tmp_path / "data").exists()  # found before any stage ran


def test_trajectory_parameter_reruns_from_trajectory(private_run, tmp_path):
    data_dir, _ = private_run
    config = tmp_path / "stance.toml"
    config.write_text(FAST + "[trajectory]\nn_phase = 51\n")
    result = invoke(data_dir, config, "--verbose", "--until", "trajectory")
    assert result.exit_code == 0, result.output
    assert status_of(result) == {"keypoints": "cached", "trajectory": "computing"}
    assert len(pd.read_csv(data_dir / "example" / "trajectory" / "mean.csv")) == 51


def test_force_reruns_the_stage_and_keeps_the_others(private_run):
    data_dir, config = private_run
    before = (data_dir / "example" / "foot" / "manifest.json").read_text()
    result = invoke(data_dir, config, "--verbose", "--force", "gait")
    assert result.exit_code == 0, result.output
    assert status_of(result) == {
        "keypoints": "cached",
        "trajectory": "cached",
        "foot": "cached",
        "gait": "forced",
    }
    assert (data_dir / "example" / "foot" / "manifest.json").read_text() == before


def test_a_run_after_a_forced_one_is_answered_from_the_run_cache(private_run, monkeypatch):
    data_dir, config = private_run
    result = invoke(data_dir, config, "--force", "gait")
    assert result.exit_code == 0, result.output
    assert json.loads((data_dir / "example" / "report.json").read_text())["fingerprint"]

    def no_stages(*_args, **_kwargs):
        raise AssertionError("the stages were built: the run-level cache missed")

    monkeypatch.setattr(pipeline.stages, "build_stages", no_stages)
    again = invoke(data_dir, config, "--verbose")
    assert again.exit_code == 0, again.output
    assert "report: cached" in again.stderr


def test_until_writes_no_report(tmp_path, fast_config):
    result = invoke(tmp_path / "data", fast_config, "--until", "trajectory", "--name", "part")
    assert result.exit_code == 0, result.output
    run_dir = tmp_path / "data" / "part"
    assert sorted(p.name for p in run_dir.iterdir()) == ["keypoints", "trajectory"]
    assert "stances used" in result.stdout


def test_given_foot_skips_the_first_stages(tmp_path, fast_config, study):
    run_dir, _, _ = study
    result = invoke(
        tmp_path / "data",
        fast_config,
        "--foot",
        str(run_dir / "foot" / "foot.csv"),
        "--name",
        "given",
    )
    assert result.exit_code == 0, result.output
    given = tmp_path / "data" / "given"
    assert sorted(p.name for p in given.iterdir() if p.is_dir()) == ["foot", "gait"]
    assert (given / "fig5_foot.png").is_file() and not (given / "fig4_stance.png").exists()
    fit = json.loads((given / "foot" / "fit.json").read_text())
    assert fit["rmse_m"] is None and fit["source"].endswith("foot.csv")


def test_quiet_prints_nothing(tmp_path, fast_config):
    result = invoke(tmp_path / "data", fast_config, "--quiet", "--until", "keypoints")
    assert result.exit_code == 0
    assert result.stdout == "" and result.stderr == ""


def test_damaged_stage_file_is_recomputed_alone(private_run):
    data_dir, config = private_run
    (data_dir / "example" / "trajectory" / "mean.csv").write_text("phase\n0\n")
    result = invoke(data_dir, config, "--verbose")
    assert result.exit_code == 0, result.output
    assert status_of(result) == {
        "keypoints": "cached",
        "trajectory": "computing",
        "foot": "cached",  # the recomputed trajectory's files are identical
        "gait": "cached",
    }
    assert len(pd.read_csv(data_dir / "example" / "trajectory" / "mean.csv")) == 101


def test_video_overlay_redraws_the_report_only(private_run, tmp_path):
    import cv2
    import numpy as np

    data_dir, config = private_run
    video = tmp_path / "walk.avi"
    writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"MJPG"), 30.0, (1920, 1080))
    for _ in range(110):  # the example: 108 frames at 30 fps, 1920 × 1080 px
        writer.write(np.full((1080, 1920, 3), 90, np.uint8))
    writer.release()
    before = (data_dir / "example" / "fig4_stance.png").read_bytes()
    example = str(bundled_example())  # a --video needs its KEYPOINT_DIR; the example's 30 fps
    result = invoke(data_dir, config, example, "--fps", "30", "--verbose", "--video", str(video))
    assert result.exit_code == 0, result.output
    status = status_of(result)
    assert status["keypoints"] == "computing"  # the video is one of its inputs
    assert status["trajectory"] == status["foot"] == status["gait"] == "cached"
    assert "report: written" in result.stderr
    assert (data_dir / "example" / "fig4_stance.png").read_bytes() != before


def test_force_gait_starts_from_the_previous_fixed_point(private_run, study, tmp_path):
    """``--force gait`` with the same parameters: Newton from the last gait.json's fixed point
    (3 map calls), the same gait bit for bit and the same slope map; ``warm_start = false``
    searches from the seeds again."""
    data_dir, config = private_run
    gait_dir = data_dir / "example" / "gait"
    before = json.loads((gait_dir / "gait.json").read_text())
    assert before["search"]["strategy"].startswith("direct search")
    smap = (gait_dir / "slope_map.csv").read_bytes()
    result = invoke(data_dir, config, "--force", "gait")
    assert result.exit_code == 0, result.output
    warm = json.loads((gait_dir / "gait.json").read_text())
    assert warm["search"]["strategy"] == "warm start"
    assert warm["search"]["map_calls"] <= 5 < before["search"]["map_calls"]
    assert warm["fixed_point"] == before["fixed_point"]
    assert warm["floquet_multipliers"] == before["floquet_multipliers"]
    assert (gait_dir / "slope_map.csv").read_bytes() == smap
    cold = tmp_path / "cold.toml"
    cold.write_text(config.read_text().replace("[gait]\n", "[gait]\nwarm_start = false\n"))
    result = invoke(data_dir, cold, "--force", "gait")
    assert result.exit_code == 0, result.output
    again = json.loads((gait_dir / "gait.json").read_text())
    assert again["search"]["strategy"].startswith("direct search")
    assert again["fixed_point"] == before["fixed_point"]
