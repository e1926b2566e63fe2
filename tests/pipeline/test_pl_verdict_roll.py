"""The real clip's verdict does not flip on a 2° camera roll (issue 9, item 7).

``../shared/real/sports2d_demo4`` (read from the shared folder next to the repository, never
copied; skipped when absent) and the same frames rolled by 2° about the image centre
(`tests/keypoints/real_variants.py`, ``roll2deg``) through ``run-pipeline --until foot``. Before
the verdict weighed its evidence the original's roll-over radius was 158 mm against the lower
limit 147 mm (0.15 L) and the rolled clip's 136 mm "implausible", a change the foot's own
stance bootstrap cannot tell from nothing. Asserted: the same verdict (plausible) on both, each
measure within 2 of its SDs of the human range (the rule), and the rolled radius within 2 SD of
the original's (the SDs of the two in quadrature).
"""

from __future__ import annotations

import json
import math

import pytest
import real_variants as rv
from typer.testing import CliRunner

from footdesign import PlausibilityParams
from pipeline.cli import app


@pytest.fixture(scope="module")
def verdicts(tmp_path_factory: pytest.TempPathFactory) -> dict[str, dict]:
    archive = rv.REAL / f"{rv.CLIP}_keypoints.tar.gz"
    if not archive.is_file():
        pytest.skip(f"{archive} is absent (the shared real clip is not in this checkout)")
    root = tmp_path_factory.mktemp("roll")
    frames = rv.read_frames(rv.extract_clip(root / "clip", archive))
    chosen = {v.name: v for v in rv.VARIANTS}
    out = {}
    for name in ("original", "roll2deg"):
        folder = rv.write_frames(chosen[name].make(frames), root / "in" / name)
        result = CliRunner().invoke(app, [str(folder), "--data-dir", str(root / "data"), "-q",
                                          "--fps", "30", "--until", "foot"])
        assert result.exit_code == 0, result.output
        out[name] = json.loads((root / "data" / name / "foot" / "fit.json").read_text())
    return out


def test_the_verdict_is_stable_under_a_2_degree_roll(verdicts):
    assert verdicts["original"]["plausible"] is True, verdicts["original"]["warnings"]
    assert verdicts["roll2deg"]["plausible"] is True, verdicts["roll2deg"]["warnings"]


@pytest.mark.parametrize("name", ["original", "roll2deg"])
def test_each_measure_is_within_its_uncertainty_of_the_range(verdicts, name):
    info, p = verdicts[name], PlausibilityParams()
    leg = p.reference_leg_length_m
    ranges = {"foot_length": (p.foot_length_min_l, p.foot_length_max_l),
              "ankle_height": (p.ankle_height_min_l, p.ankle_height_max_l),
              "rollover_radius": (p.rollover_radius_min_l, p.rollover_radius_max_l)}
    for key, (lo, hi) in ranges.items():
        value, sd = info[f"{key}_m"], info[f"{key}_sd_m"]
        assert sd is not None and 0.0 < sd < 0.1, (key, sd)  # the bootstrap ran (length ±52 mm)
        assert lo * leg - 2.0 * sd <= value <= hi * leg + 2.0 * sd, (key, value, sd)
    near = [w for w in info["warnings"] if " is near the human range's " in w]
    outside = [k for k, (lo, hi) in ranges.items() if not lo * leg <= info[f"{k}_m"] <= hi * leg]
    assert len(near) == len(outside)  # each measure outside its range is said to be near it


def test_the_roll_moves_the_radius_within_its_uncertainty(verdicts):
    a, b = verdicts["original"], verdicts["roll2deg"]
    sd = math.hypot(a["rollover_radius_sd_m"], b["rollover_radius_sd_m"])
    assert abs(a["rollover_radius_m"] - b["rollover_radius_m"]) <= 2.0 * sd
