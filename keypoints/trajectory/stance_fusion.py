"""The fusion of a clip's forward stances, leg by leg, confirmed by both legs' rolling lines.

Each depth side's stances are fused jointly into one rigid foot rolling on its ground line
(`keypoints.trajectory.rigid_foot.fuse_stances`); when the two legs' rolling lines contradict
each other (`keypoints.trajectory.leg_floors.rolling_confirmed`), every leg is fused again
without rolling, on its keypoints' own ground line (`keypoints.trajectory.stance_build`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Protocol

from keypoints.errors import NoStanceError
from keypoints.trajectory.footfalls import SIDES
from keypoints.trajectory.leg_floors import rolling_confirmed
from keypoints.trajectory.rigid_foot import FusedStance, FusionParams, StanceInput, fuse_stances


class Sided(Protocol):
    """A footfall ready to fuse: its stance samples and its depth side."""

    @property
    def stance(self) -> StanceInput:
        """The stance's samples in metres."""

    @property
    def side(self) -> str:
        """Its depth side (`keypoints.trajectory.ground.depth_side`)."""


def _fuse(group: Sequence[Sided], fusion: FusionParams) -> list[FusedStance | None]:
    """Fuse one leg's stances jointly (`fuse_stances`), or one by one if one of them fails."""
    try:
        return list(fuse_stances([p.stance for p in group], fusion))
    except NoStanceError:
        out: list[FusedStance | None] = []
        for p in group:
            try:
                out.extend(fuse_stances([p.stance], fusion))
            except NoStanceError:
                out.append(None)  # the ankle or hip seen in too few samples: not usable
        return out


def _fuse_legs(prepared: Sequence[Sided], fusion: FusionParams
               ) -> dict[int, FusedStance | None]:
    """Fuse each depth side's stances (`_fuse`), keyed by their position in ``prepared``.

    A side's stances share one ground frame (`depth_side`: a leg's own while walking one way).
    """
    fused: dict[int, FusedStance | None] = {}
    for leg in SIDES:
        group = [i for i, p in enumerate(prepared) if p.side == leg]
        fused.update(zip(group, _fuse([prepared[i] for i in group], fusion), strict=True))
    return fused


def fuse_confirmed(prepared: Sequence[Sided], fusion: FusionParams
                    ) -> dict[int, FusedStance | None]:
    """`_fuse_legs`, again without rolling when the legs' rolling lines contradict each other.

    `rolling_confirmed` with a tolerance of two ``ground_sd_m`` between the legs' lines (the
    per-leg gate's distance of a rolling line from its ground line) and one ``ground_sd_m``
    for a leg rolling alone (the prior its only check): otherwise every leg keeps its free
    rigid fits on its keypoints' ground line.
    """
    fused = _fuse_legs(prepared, fusion)
    by_leg = {leg: [f for i, f in fused.items() if prepared[i].side == leg] for leg in SIDES}
    if rolling_confirmed(by_leg, tolerance_m=2.0 * fusion.ground_sd_m,
                         lone_m=fusion.ground_sd_m):
        return fused
    return _fuse_legs(prepared, replace(fusion, rolling=False))
