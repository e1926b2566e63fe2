"""What the trajectory stage says about its input when it runs on (one-line warnings).

Data that the stage can use but that limit what it gives: no toe keypoints (toe-off and the
foot's front from the ankle alone), stances no walk has at the frame rate given.
"""

from __future__ import annotations

import warnings

import numpy as np

STANCE_S = (0.3, 2.0)
"""Median stance durations (s) a walk can have: 0.6–0.8 s at a usual pace, ≈ 0.45 s fast, up to
≈ 1.2 s slow (a step is 0.5–1.2 s); outside, the frame rate is likely wrong (or it is a run)."""


def warn_stance_durations(durations_s: list[float], fps: float) -> None:
    """Say when the stances' median duration is no walk's at the given frame rate."""
    median_s = float(np.median(durations_s))
    lo, hi = STANCE_S
    if not lo <= median_s <= hi:
        warnings.warn(f"the stances last {median_s:.2f} s (median) at {fps:g} fps, where a "
                      f"walk's last {lo:g}–{hi:g} s: is the frame rate right (--fps)?",
                      stacklevel=3)


def warn_without_toes(contact_names: tuple[str, ...], layout: str) -> None:
    """Say that without toe keypoints toe-off and the foot's front come from the ankle alone."""
    if not {"BigToe", "SmallToe"} & set(contact_names):
        warnings.warn(f"{layout}: no toe keypoints in the data: toe-off is placed where the "
                      "ankle leaves its rolling path (`toe_rocker`), not seen at the toe, and "
                      "the foot's front is inferred from the ankle alone (less certain)",
                      stacklevel=3)
