"""Footfall lists tidied: border pieces of one foot merged, a footfall seen twice kept once."""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from keypoints.trajectory.footfalls import Footfall


def merge_border(falls: list[Footfall]) -> list[Footfall]:
    """Merge the border footfalls of one leg that overlap in time into one, in start order.

    A foot coming into the picture shows one keypoint after another: its ankle x unseen, every
    planted sample starts a footfall of its own (``entering_leaving``: 6 for one foot).
    """
    out: list[Footfall] = []
    for f in sorted(falls, key=lambda g: g.start):
        k = next((i for i in range(len(out) - 1, -1, -1)
                  if out[i].border and out[i].leg == f.leg), None)
        if f.border and k is not None and f.start <= out[k].stop:
            prev = out[k]
            stop = max(prev.stop, f.stop)
            out[k] = replace(prev, stop=stop, side=np.concatenate(
                [prev.side, f.side[prev.stop - f.start:]])[:stop - prev.start])
        else:
            out.append(f)
    return out


def distinct(falls: list[Footfall], *, same_m: float) -> list[Footfall]:
    """Drop a footfall that overlaps a longer one in time at the same place.

    Both labels on one foot: the same footfall seen twice. ``same_m``: ankles closer than this
    (m) are one place.
    """

    def same(a: Footfall, b: Footfall) -> bool:
        return a.start < b.stop and b.start < a.stop and abs(a.x_m - b.x_m) < same_m

    def rank(k: int) -> tuple[int, int, int]:
        return falls[k].stop - falls[k].start, -falls[k].start, -k  # longer, then earlier

    return [f for i, f in enumerate(falls)
            if not any(same(f, g) and rank(j) > rank(i) for j, g in enumerate(falls) if j != i)]
