"""Left/right labels across holes and crossings (issue 9): one stance is one step.

The shared real clip with a quarter of its files lost (`real_variants.drop_random`, seed 3)
put its first three stances on the wrong leg (two R stances in a row, a 345 mm foot): at the
crossing after the second stance both ankle labels sat on the passing swing foot for three
frames, the first pass's footfall followed them (its recent ankle x, the median of its last
five samples, moved 0.17 m) and lost the planted foot (0.216 m away, beyond
`footfalls._LINK_M`), which came back as a second footfall at the same spot. The alternation
(`relabel.alternate_legs`) counted it as a step of its own and flipped every footfall before
it. A footfall where the previous one of its chain sat, while the hip walked on, is that foot
again (`relabel._same_foot`). The real clip's case:
`test_kp_real_variants.test_a_quarter_of_the_files_lost_keeps_the_legs`.
"""

from __future__ import annotations

import numpy as np

from keypoints.trajectory.footfalls import Footfall
from keypoints.trajectory.relabel import alternate_legs

RATE = 30.0
STEP, STANCE = 12, 18  # samples: a step every 0.4 s, each stance 0.6 s
STEP_M = 0.7


def _fall(leg: str, start: int, stop: int, x_m: float) -> Footfall:
    side = np.full(stop - start, 0 if leg == "L" else 1)
    return Footfall(start=start, stop=stop, side=side, leg=leg, x_m=x_m, complete=True)


def _hip_x_m(n: int) -> np.ndarray:
    """The hip walking 0.7 m per step, over each foot at its mid-stance (9 samples in)."""
    return STEP_M / STEP * (np.arange(n) - STANCE / 2)


def test_a_stance_split_in_two_is_one_step_of_the_alternation() -> None:
    """Seven footfalls, every label right, the third stance (R at 1.4 m) found as two pieces
    with a 3-sample hole. Counted as two steps, the alternation puts the first three on the
    wrong leg (the labels' votes favour that phase: the real clip's symptom); with the hip,
    the second piece is the same foot (0.02 m from the first while the hip walked 0.61 m)."""
    falls = [_fall("R", 0, 18, 0.0), _fall("L", 12, 30, 0.7), _fall("R", 24, 31, 1.4),
             _fall("R", 34, 42, 1.42), _fall("L", 36, 54, 2.1), _fall("R", 48, 66, 2.8),
             _fall("L", 60, 78, 3.5)]
    truth = [f.leg for f in falls]
    assert alternate_legs(falls, RATE)[:3] == ["L", "R", "L"]  # every footfall a step
    assert alternate_legs(falls, RATE, hip_x_m=_hip_x_m(80)) == truth


def test_the_next_foot_is_never_the_same_foot() -> None:
    """Without double support (each footfall starts where the last ended) the next foot lies
    a step on, as far as the hip walked: the footfalls alternate; labels half wrong (the
    third and fourth swapped) do not change that."""
    falls = [_fall("LR"[k % 2], STEP * k, STEP * (k + 1), STEP_M * k) for k in range(6)]
    falls[2], falls[3] = _fall("R", 24, 36, 1.4), _fall("L", 36, 48, 2.1)
    assert alternate_legs(falls, RATE, hip_x_m=_hip_x_m(80)) == ["L", "R"] * 3


def test_a_foot_that_stays_while_the_hip_does_not_walk_is_its_own_chain() -> None:
    """Standing (no walking direction), a foot put down twice at one spot keeps its labels:
    the same-foot rule works within a chain of walking steps only."""
    falls = [_fall("R", 0, 18, 0.0), _fall("R", 20, 40, 0.01)]
    assert alternate_legs(falls, RATE, [0, 0], _hip_x_m(40)) == ["R", "R"]
