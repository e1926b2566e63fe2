"""The truth's stances of a generated walk: which are walked forward and complete.

A stance is *complete* when its heel strike and toe-off lie at least ``EDGE_S`` inside the
recording, so that the foot is seen in the air on both sides (`keypoints.synthetic.sequence`).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from keypoints.synthetic.gait import Gait
from keypoints.synthetic.sequence_spec import SequenceSpec
from keypoints.synthetic.truth import StanceTruth

#: A complete stance starts and ends at least this long inside the recording (s).
EDGE_S = 0.1


def forward_stances(gait: Gait, clock: np.ndarray, phase: np.ndarray,
                    window: tuple[float, float], fps: float) -> list[StanceTruth]:
    """Complete stances walked forward (φ′ > 0 throughout) inside the window (clock times)."""
    out = []
    step, rising = gait.spec.step_s, np.diff(phase) > 0
    for k in range(int(np.floor(phase.min() / step)) - 1, int(np.ceil(phase.max() / step)) + 1):
        inside = (phase >= k * step) & (phase <= k * step + gait.stance_s)
        idx = np.flatnonzero(inside)
        for run in np.split(idx, np.flatnonzero(np.diff(idx) != 1) + 1):
            if run.size < 3 or not rising[run[0]:run[-1]].all() or run[0] == 0:
                continue
            if run[-1] + 1 >= len(phase) or phase[run[-1] + 1] <= k * step + gait.stance_s:
                continue
            t0 = float(np.interp(k * step, phase[run[0] - 1:run[-1] + 2],
                                 clock[run[0] - 1:run[-1] + 2]))
            t1 = float(np.interp(k * step + gait.stance_s, phase[run[0] - 1:run[-1] + 2],
                                 clock[run[0] - 1:run[-1] + 2]))
            if t0 >= window[0] and t1 <= window[1]:
                out.append(StanceTruth("R" if k % 2 == 0 else "L", t0, t1,
                                       int(round(t0 * fps)), int(round(t1 * fps))))
    return sorted(out, key=lambda e: e.heel_strike_s)


def complete_forward_stances(spec: SequenceSpec, gait: Gait, clock: np.ndarray,
                             phase_clock: np.ndarray, t: np.ndarray) -> list[StanceTruth]:
    """Return the complete forward stances of the recording with their image directions.

    Complete: the heel strike and the toe-off at least ``EDGE_S`` (or 1.5 frames) inside the
    recording (up to its last picture taken: a repeated one shows an earlier moment), so that
    the foot is seen in the air on both sides.
    """
    margin = max(1.5 * spec.frame_step * spec.repeat_frames / spec.fps, EDGE_S)
    last = t[-1 - (len(t) - 1) % spec.repeat_frames]  # the last picture taken, not repeated
    events = forward_stances(gait, clock, phase_clock, (margin, last - margin), spec.fps)
    turns = [b for _, b in spec.warp.turns(spec.placed_segments())]
    return [replace(e, direction=spec.direction * (-1) ** sum(b < e.heel_strike_s
                                                               for b in turns))
            for e in events]


def margin_frames(spec: SequenceSpec) -> int:
    """Frames around a stance that must be seen for it to be complete (``EDGE_S``, ≥ 2)."""
    return max(2 * spec.frame_step * spec.repeat_frames, int(np.ceil(EDGE_S * spec.fps)))
