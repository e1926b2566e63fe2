"""The stances a joint fit reads: checked, each cut to the part a rigid foot can roll.

:func:`read_stances` turns `keypoints.Stance`-like inputs into one :class:`StanceData`; a
stance whose ankle moves back beyond the noise (labels on the other foot for a few frames)
keeps its longest consistent run of samples, or is left out (:func:`usable_part`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.ndimage import median_filter

from footdesign.errors import TrajectoryError
from footdesign.fit import inverse, orientation
from footdesign.fit.params import FitParams

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

#: Fewest samples of one stance.
MIN_STANCE_SAMPLES = 4


@dataclass(frozen=True, eq=False)
class StanceData:
    """The checked samples of every stance, concatenated in time order per stance.

    Attributes
    ----------
    x_m, y_m, leg_angle_rad : (n,) arrays
        Ankle x from each stance's first sample, height (m) and leg angle (rad).
    stance : (n,) int array
        Stance of each sample, 0..S−1 in input order.
    legs : tuple of str
        Each stance's leg (``"L"``, ``"R"`` or ``"?"``).
    labels : tuple of int
        Each stance's own index (``Stance.index``; else its position).
    t_s : (n,) array
        Sample times (s; the sample number when a stance has no ``t_s``).
    """

    x_m: FloatArray
    y_m: FloatArray
    leg_angle_rad: FloatArray
    stance: IntArray
    legs: tuple[str, ...]
    labels: tuple[int, ...]
    t_s: FloatArray

    @property
    def count(self) -> int:
        """S, the number of stances."""
        return len(self.legs)

    def subset(self, pick: Sequence[int]) -> tuple[StanceData, IntArray]:
        """Return the stances ``pick`` (repeats allowed, relabelled 0..) and their rows."""
        rows = [np.flatnonzero(self.stance == s) for s in pick]
        idx = np.concatenate(rows).astype(np.intp)
        new = np.concatenate([np.full(r.size, k) for k, r in enumerate(rows)]).astype(np.intp)
        data = StanceData(self.x_m[idx], self.y_m[idx], self.leg_angle_rad[idx], new,
                          tuple(self.legs[s] for s in pick), tuple(self.labels[s] for s in pick),
                          self.t_s[idx])
        return data, idx


def read_stances(stances: Sequence[Any], params: FitParams) -> tuple[StanceData, list[str]]:
    """Check the stances (``x_m, y_m, leg_angle_rad``; optional ``leg``, ``index``, ``t_s``).

    A stance no rigid foot can roll (too few or non-finite samples, the ankle at the ground,
    or foot angles beyond ±90°) is left out; one whose running median over 5 samples moves
    backwards beyond the noise keeps its longest consistent run when that run holds
    ``partial_stance_fraction`` of its samples (:func:`usable_part`), else it is left out.
    Both are named in the returned messages.

    Raises
    ------
    TrajectoryError
        No stance left, or fewer than ``min_samples`` samples in all.
    """
    parts, kept, messages = [], [], []
    for k, s in enumerate(stances):
        name = f"stance {getattr(s, 'index', k)}"
        try:
            part, note = usable_part(s, params)
        except TrajectoryError as error:
            messages.append(f"{name} left out: {error}")
            continue
        if note:
            messages.append(f"{name}: {note}")
        parts.append(part)
        kept.append((k, s))
    if not parts:
        reason = f" ({messages[0]})" if messages else ""
        raise TrajectoryError(f"foot fit: no usable stance{reason}")
    if sum(p[0].size for p in parts) < params.min_samples:
        raise TrajectoryError(f"foot fit: fewer than {params.min_samples} samples in all")
    stance = np.concatenate([np.full(p[0].size, k) for k, p in enumerate(parts)])
    x, y, leg, t = (np.concatenate([p[i] for p in parts]) for i in range(4))
    data = StanceData(x, y, leg, stance.astype(np.intp),
                      tuple(str(getattr(s, "leg", "?")) for _, s in kept),
                      tuple(int(getattr(s, "index", k)) for k, s in kept), t)
    return data, messages


def usable_part(stance: Any, params: FitParams) -> tuple[tuple[FloatArray, ...], str]:
    """Return a stance's rollable samples ``(x_m, y_m, leg_angle_rad, t_s)`` and a note.

    The note is empty when every sample is kept, else it names the samples left out and why.

    Raises
    ------
    TrajectoryError
        The stance cannot be rolled by a rigid foot, not even a long enough part of it.
    """
    one = replace(params, min_samples=MIN_STANCE_SAMPLES)
    x, y, leg = inverse.path_arrays(stance, one)
    t = np.asarray(getattr(stance, "t_s", np.arange(x.size)), dtype=float).ravel()
    t = t if t.shape == x.shape else np.arange(x.size, dtype=float)
    # a running median: an outlier sample is the robust loss's, not a backward step
    median = median_filter(x, size=5, mode="nearest")
    sigma = inverse.noise_sd_m(x, y)
    note = ""
    try:
        inverse.check_backward(median, sigma, one)
    except TrajectoryError as error:
        run = inverse.rollable_run(median, sigma, one)
        kept = run.stop - run.start
        if kept < max(MIN_STANCE_SAMPLES, math.ceil(params.partial_stance_fraction * x.size)):
            raise
        x, y, leg, t = x[run], y[run], leg[run], t[run]
        note = (f"samples {_outside(run, median.size)} of {median.size} left out "
                f"({str(error).removeprefix('ankle path: ')})")
    inverse.checked_range(stance_angles(x, y, leg, params))
    return (x, y, leg, t), note


def _outside(run: slice, n: int) -> str:
    """Name the sample ranges outside ``run`` (e.g. ``"13–16"`` or ``"0–2, 15–16"``)."""
    spans = [(0, run.start - 1)] if run.start > 0 else []
    spans += [(run.stop, n - 1)] if run.stop < n else []
    return ", ".join(f"{a}–{b}" if b > a else f"{a}" for a, b in spans)


def stance_angles(x_m: FloatArray, y_m: FloatArray, leg_angle_rad: FloatArray,
                  params: FitParams) -> FloatArray:
    """Exact-inverse foot angles of one stance, rotated by the orientation rule's guess (rad)."""
    g = inverse.relative_angles(x_m, y_m)
    if params.orientation == "leg_angle":
        return g + orientation.leg_angle_shift(g, leg_angle_rad)
    return g + orientation.lowest_sample_shift(g, y_m)
