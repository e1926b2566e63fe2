"""Stance heights from a ground through every stance sample (`TrajectoryParams.stance_ground`).

Each leg's ground line is what its stance heights are measured from. The default line goes
through the heel in the first and the toes (small toe included) in the last fifth of each
footfall: ~20 points a leg on a 7-stance clip, whose per-leg offsets scatter by ±1–2 mm, and
the small toe, ~4 cm lateral of the leg, is seen off the leg's floor by perspective (a camera
0.9 m up, 6 m away: ±6 mm, the near foot's below, the far foot's above; the sign flips with the
walking direction). ``stance_ground`` fits every heel and big-toe sample of the forward
footfalls instead. Measured over seeds 0–3 (height RMS, mm): ``human_foot`` 1.98 → 1.54,
``right_to_left`` 2.77 → 1.62; over 8 cases × 4 seeds 3.54 → 3.05 — but ``everything`` seed 0
2.44 → 3.33, so it is not the default.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import keypoints as kp
from keypoints.synthetic import case, generate, write_openpose
from keypoints.synthetic.compare import compare


def _heights_mm(tmp_path: Path, name: str, seed: int) -> tuple[float, float, tuple[int, int]]:
    spec = case(name, seed)
    seq = generate(spec)
    folder = tmp_path / f"{name}_{seed}"
    write_openpose(seq, folder)
    tracks = kp.track_walker(kp.read_openpose(folder, fps=spec.fps), kp.CleanParams())
    default = kp.extract_trajectories(tracks)
    stance = kp.extract_trajectories(tracks, kp.TrajectoryParams(stance_ground=True))
    a, b = compare(default, seq.truth), compare(stance, seq.truth)
    assert b.n_found == b.n_matched == b.n_true  # the events are the default's
    assert b.heel_strike_errors == a.heel_strike_errors and b.toe_off_errors == a.toe_off_errors
    return a.height_rms_m * 1e3, b.height_rms_m * 1e3, (len(default.stances), len(stance.stances))


def test_stance_ground_lowers_the_height_error_over_seeds(tmp_path: Path) -> None:
    """Eight sequences (both walking directions, 4 seeds): the mean height RMS drops by more
    than 15 % and below the issue's 2 mm (measured 2.37 → 1.58 mm; the seeds' own scatter is
    ±0.4 mm, so a 15 % margin on an 8-sequence mean is not noise)."""
    runs = [_heights_mm(tmp_path, name, seed) for name in ("human_foot", "right_to_left")
            for seed in range(4)]
    default, stance = (np.mean([r[i] for r in runs]) for i in (0, 1))
    assert all(n == m for _, _, (n, m) in runs)
    assert stance < 0.85 * default, (default, stance)
    assert stance < 2.0


def test_stance_ground_is_off_by_default() -> None:
    assert kp.TrajectoryParams().stance_ground is False
    with pytest.raises(kp.ParameterError):
        kp.TrajectoryParams.from_dict({"stance_grnd": True})
