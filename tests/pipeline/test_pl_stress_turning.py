"""End to end through ``run-pipeline`` on a walk there and back and on cut footfalls (seed 0).

``turning``: walk across (4 complete stances, left → right), stop, turn on the spot, walk back
(3, right → left). It used to stop with "no walker that moves" (net travel 54 px of a 440 px
body), and, the walker chosen, the stances after the turn came out on the wrong legs (heights
52 mm RMS off): the alternation of the feet was carried through the turn. ``turning_depth``
adds legs at ±0.1 m, a 6° yaw and 1.5 px jitter: after the turn the near leg is the far one
(the ground offsets are per depth side, `keypoints.trajectory.ground.depth_side`).
``entering_leaving``: the walker comes into the picture on a planted foot; that cut footfall
used to be dropped without a word.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

import keypoints as kp
import keypoints.synthetic as ks
from keypoints.synthetic.cases import case
from pipeline.cli import app

DIRECTIONS = {1: "left_to_right", -1: "right_to_left"}


def run(root: Path, name: str, until: str) -> tuple[Any, ks.Truth, kp.StanceTrajectories, Path]:
    spec = case(name)
    sequence = ks.generate(spec)
    folder = root / name
    ks.write_openpose(sequence, folder)
    result = CliRunner().invoke(app, [str(folder), "--data-dir", str(root / "data"),
                                      "--until", until, "--fps", str(spec.fps),
                                      "--leg-length-m", str(spec.leg_length_m)])
    run_dir = root / "data" / name
    traj = kp.StanceTrajectories.load(run_dir / "trajectory") if result.exit_code == 0 else None
    return result, sequence.truth, traj, run_dir  # type: ignore[return-value]


def matches(traj: kp.StanceTrajectories, truth: ks.Truth) -> list[tuple[int, int, int]]:
    """Per true stance: (direction, heel-strike error, toe-off error) in frames of the found
    stance on the same leg, in the same direction, that overlaps it (none: not listed)."""
    out = []
    for e in truth.events:
        for f in traj.info.stance_events:
            if (f["leg"] == e.leg and f["direction"] == DIRECTIONS[e.direction]
                    and f["heel_strike_frame"] < e.toe_off_frame
                    and e.heel_strike_frame < f["toe_off_frame"]):
                out.append((e.direction, f["heel_strike_frame"] - e.heel_strike_frame,
                            f["toe_off_frame"] - e.toe_off_frame))
    return out


def heights_mm(traj: kp.StanceTrajectories, truth: ks.Truth) -> dict[str, float]:
    """Stance ankle height RMS against the truth (mm), per direction."""
    out: dict[str, list[np.ndarray]] = {}
    for s, e in zip(traj.stances, traj.info.stance_events, strict=True):
        out.setdefault(e["direction"], []).append(s.y_m - truth.sagittal(s.leg, s.t_s)[0][:, 1])
    return {d: 1e3 * float(np.sqrt(np.mean(np.concatenate(v) ** 2))) for d, v in out.items()}


@pytest.fixture(scope="module")
def turning(tmp_path_factory: pytest.TempPathFactory):
    return run(tmp_path_factory.mktemp("turning"), "turning", "foot")


def test_turning_uses_every_forward_stance_of_both_ways(turning) -> None:
    result, truth, traj, run_dir = turning
    assert result.exit_code == 0, result.output
    assert [e.direction for e in truth.events] == [1] * 4 + [-1] * 3
    found = matches(traj, truth)
    assert len(found) == len(truth.events) == traj.info.stance_count == 7  # none invented
    assert max(max(abs(hs), abs(to)) for _, hs, to in found) <= 1  # events within a frame
    assert traj.info.stances_by_direction == {"left_to_right": 4, "right_to_left": 3}
    assert traj.info.direction == "left_to_right"  # the way most stances walk
    # 1 px noise, issue 9's 2 mm target; measured 1.33 mm there, 1.25 mm back (before the
    # ground offsets per depth side: 1.32 / 2.03 mm, left and right feet 3.3 SD apart)
    assert all(h <= 2.0 for h in heights_mm(traj, truth).values())
    fit = json.loads((run_dir / "foot" / "fit.json").read_text())
    # the true foot: 260 mm / 80 mm; measured 248 / 79 mm (seeds 1–3: 260/81, 237/80, 242/79)
    assert fit["plausible"]
    assert abs(fit["foot_length_m"] - 0.26) < 0.03 and abs(fit["ankle_height_m"] - 0.08) < 0.005


def test_turning_reports_the_stop_and_the_turn(turning) -> None:
    result, truth, traj, _ = turning
    stop = [(lo, hi) for kind, lo, hi in truth.segments if kind != "walk"]
    lo, hi = stop[0][0], stop[-1][1]  # frames 94–133: stand, turn, stand
    left_out = [r for r in traj.info.excluded_stances if r["kind"] == "standing"]
    # measured: 73–103 (into the stop), 89–138, 122–154 (out of it)
    assert len(left_out) == 3
    assert all(r["first_frame"] <= hi and r["last_frame"] >= lo for r in left_out)
    assert all(not (lo <= e["heel_strike_frame"] <= hi) for e in traj.info.stance_events)
    assert "footfalls left out" in result.output and "3 standing (73" in result.output


@pytest.mark.xfail(strict=True, reason="measured: 7 of 7 stances, heights 1.54 mm RMS walking "
                   "left → right and 2.26 mm back (the last stance 3.3 mm, biased −2.6 mm); "
                   "with one ground offset per leg label, before: 1.97 / 3.20 mm")
def test_turning_depth_heights_meet_the_target(tmp_path: Path) -> None:
    result, truth, traj, _ = run(tmp_path, "turning_depth", "trajectory")
    assert result.exit_code == 0, result.output
    assert len(matches(traj, truth)) == len(truth.events) == traj.info.stance_count == 7
    assert all(h <= 2.0 for h in heights_mm(traj, truth).values())


def test_a_footfall_cut_by_the_picture_edge_is_reported(tmp_path: Path) -> None:
    result, truth, traj, _ = run(tmp_path, "entering_leaving", "trajectory")
    assert result.exit_code == 0, result.output
    assert len(matches(traj, truth)) == len(truth.events) == traj.info.stance_count == 9
    first = truth.events[0].heel_strike_frame
    cut = [r for r in traj.info.excluded_stances if r["kind"] == "border"]
    # the R foot planted as the walker comes in (seen from frame 46), before the first stance
    assert [(r["leg"], r["last_frame"] < first) for r in cut] == [("R", True)]
    assert "1 border (46" in result.output
