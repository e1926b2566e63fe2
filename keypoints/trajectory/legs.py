"""The keypoints each labelled leg contributes, in the image-up pixel frame.

Image-up: X = x_px, Y = −y_px (see `keypoints.trajectory.ground`); a stance is mirrored to
forward-up only once its walking direction is known, so a clip may walk both ways.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from keypoints.nanstats import nanmean
from keypoints.reading.layouts import FOOT_PARTS, Layout
from keypoints.tracking.tracks import KeypointTracks

_UP = np.array([1.0, -1.0])
PART_KEYS = {"Hip": "hip", "Knee": "knee", "Ankle": "ankle", "Heel": "heel",
             "BigToe": "big_toe", "SmallToe": "small_toe"}
"""Layout part name → the key of `fuse_stance`'s point mappings."""
PRESENT_FRACTION = 0.1
"""A foot part counts when seen in this fraction of the frames that show an ankle: a converter
that writes no small toe (MediaPipe → BODY_25) or no heel leaves zeros the layout still names,
and an absent lowest point would make every foot look lifted."""


@dataclass(frozen=True)
class LegPoints:
    """One labelled leg's keypoints in image-up px.

    Attributes
    ----------
    hip, knee, ankle : ndarray, shape (n, 2)
        Same-side hip (the mid-hip if the layout lacks it), knee and ankle.
    contacts : ndarray, shape (n, P, 2)
        Heel, big toe, small toe — or the ankle alone when the layout has no foot points.
    contacts_raw : ndarray, shape (n, P, 2)
        The same before outlier removal: the ground is fitted through these.
    contact_names : tuple of str
        Parts in ``contacts`` (without the side letter).
    confidence : dict of str to ndarray, shape (n,)
        Confidence per part, keyed as `PART_KEYS` (``hip`` only when the layout has it).
    """

    hip: np.ndarray
    knee: np.ndarray
    ankle: np.ndarray
    contacts: np.ndarray
    contacts_raw: np.ndarray
    contact_names: tuple[str, ...]
    confidence: dict[str, np.ndarray]

    @property
    def has_feet(self) -> bool:
        """Whether the contacts are foot keypoints (not the ankle)."""
        return self.contact_names != ("Ankle",)


def mid_hip(tracks: KeypointTracks, layout: Layout) -> np.ndarray:
    """Return the hip centre (n, 2) in image px: the mean of the two hips where seen."""
    hips = np.stack([tracks.point("LHip"), tracks.point("RHip")])
    centre = nanmean(hips, axis=0)
    for name in ("MidHip", "Hip"):
        if layout.has(name):
            centre = np.where(np.isnan(centre), tracks.point(name), centre)
    return np.asarray(centre)


def present_foot_parts(tracks: KeypointTracks, layout: Layout) -> tuple[str, ...]:
    """Return the foot parts the data hold (both legs; `PRESENT_FRACTION` of the ankles).

    ``("Ankle",)`` when none is: the ankle is then the foot's contact point.
    """
    def seen(name: str) -> int:
        return int(np.isfinite(tracks.xy_raw_px[:, tracks.names.index(name), 0]).sum())

    ankles = sum(seen(leg + "Ankle") for leg in "LR" if layout.has(leg + "Ankle"))
    parts = tuple(p for p in FOOT_PARTS if all(layout.has(leg + p) for leg in "LR")
                  and sum(seen(leg + p) for leg in "LR") >= PRESENT_FRACTION * max(ankles, 1))
    return parts or ("Ankle",)


def leg_points(tracks: KeypointTracks, layout: Layout, leg: str) -> LegPoints:
    """Collect one labelled leg's keypoints (``leg`` is ``"L"`` or ``"R"``) in image-up px.

    The contacts are the foot parts the data hold (`present_foot_parts`).
    """
    hip = tracks.point(leg + "Hip") if layout.has(leg + "Hip") else mid_hip(tracks, layout)
    parts = present_foot_parts(tracks, layout)
    index = [tracks.names.index(leg + p) for p in parts]
    conf = {PART_KEYS[name]: tracks.confidence[:, tracks.names.index(leg + name)]
            for name in ("Hip", "Knee", "Ankle", *parts) if layout.has(leg + name)}
    return LegPoints(hip=hip * _UP, knee=tracks.point(leg + "Knee") * _UP,
                     ankle=tracks.point(leg + "Ankle") * _UP, contacts=tracks.xy_px[:, index] * _UP,
                     contacts_raw=tracks.xy_raw_px[:, index] * _UP, contact_names=parts,
                     confidence=conf)
