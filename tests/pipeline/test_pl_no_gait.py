"""A foot the biped cannot walk on (issue 9): the run ends and says why, in gait.json and report.

A flat 0.6 m plank 0.1 m below the ankle (a convex foot, but no rolling at all): at −3° the
direct search's seeds fail their first step (the swing foot strikes early, or the stance foot
lifts off) and the reference circle's gait is rejected as spurious; no period-1 gait is found.
The run is not a failure of the user's input: exit 0, the gait stage's artifact with
``found: false`` and its ``reason``, the summary's "gait found" row "no: <that reason>", the
slope map saying it had no gait to follow, and no traceback.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from typer.testing import CliRunner

from pipeline.cli import app

FAST = ("[gait]\nsteps = 4\nperturbed_starts = 2\nforce_steps = 2\nmorph = false\nslope = false\n"
        "slope_map_deg = [-3.5, -2.5]\nslope_map_points = 2\n")


def test_a_plank_foot_gets_no_gait_and_its_reason(tmp_path: Path) -> None:
    x = np.linspace(-0.3, 0.3, 61)
    foot = tmp_path / "plank.csv"
    np.savetxt(foot, np.c_[x, np.full_like(x, -0.1)], delimiter=",", header="x_m,y_m",
               comments="")
    config = tmp_path / "fast.toml"
    config.write_text(FAST)
    result = CliRunner().invoke(app, ["--foot", str(foot), "--leg-length-m", "0.89",
                                      "--data-dir", str(tmp_path / "data"),
                                      "--config", str(config), "--name", "plank", "-q"])
    assert result.exception is None or isinstance(result.exception, SystemExit), result.output
    assert result.exit_code == 0, result.output
    run = tmp_path / "data" / "plank"
    gait = json.loads((run / "gait" / "gait.json").read_text(encoding="utf-8"))
    assert gait["found"] is False and gait["stable"] is False
    assert gait["reason"].startswith("no plausible period-1 gait")
    summary = dict(json.loads((run / "report.json").read_text(encoding="utf-8"))["summary"])
    assert summary["gait found"] == f"no: {gait['reason']}"
    assert "no gait" in summary["slope map"]
    assert (run / "report.md").is_file()
