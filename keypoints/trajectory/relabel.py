"""Left/right labels repaired from the footfalls: feet alternate, a planted foot stays put.

A first pass finds footfalls with one ground offset for both feet and a loose height (the
bridge height: the far foot sits a few cm above the near foot's line while labels are still
mixed). Along a chain of footfalls that follow each other (the next starts before the previous
ends, or within ``_CHAIN_GAP_S``) while the walker walks one way, the feet alternate: the
chain's legs are the alternation that agrees best with the estimator's labels
(sample-weighted). Feet alternate only while walking: standing, shuffling and turning may put
the same foot down twice (a pivot, a foot that slides round with the body), so a footfall
whose hip does not walk, or walks the other way, ends the chain and a footfall without
walking keeps the leg its labels vote for. A chain carried through a turn put the legs of
every stance after it on the wrong side (the generator's ``turning``: heights 52 mm off).
A stance found as two footfalls (its foot lost for a few samples: absent frames, or the link
taken off by the swing foot passing low over it) is one step of the alternation, not two
(`_steps`): counted twice, it flipped the legs of every footfall before it (the shared real
clip with a quarter of its files lost, seed 3: the first three stances on the wrong leg).
Inside each footfall the foot on the ground is known, so in every frame covered the knee,
ankle and foot keypoints are swapped where the labels say otherwise (the hips are left: in a
side view they nearly coincide, and estimators swap the lower legs).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from keypoints.nanstats import nanmedian
from keypoints.trajectory.footfalls import SIDES, Footfall
from keypoints.trajectory.legs import LegPoints

_CHAIN_GAP_S = 0.3
_LOWER = ("knee", "ankle", "contacts", "contacts_raw")


def _chains(falls: list[Footfall], rate_hz: float, travel: list[int]) -> list[list[int]]:
    """Split footfalls (in order of heel strike) into chains of consecutive walking steps.

    ``travel`` is each footfall's walking direction (±1, 0 when the hip does not walk): a
    chain holds footfalls of one direction, and a footfall without walking is a chain alone.
    """
    chains: list[list[int]] = []
    gap = int(round(_CHAIN_GAP_S * rate_hz))
    for k, f in enumerate(falls):
        last = chains[-1] if chains else []
        if (last and travel[k] != 0 and travel[last[-1]] == travel[k]
                and f.start <= max(falls[j].stop for j in last) + gap):
            last.append(k)
        else:
            chains.append([k])
    return chains


def _same_foot(before: Footfall, after: Footfall, hip_step_m: float) -> bool:
    """Whether `after` is `before`'s foot again: the hip walked on, the foot did not.

    Two footfalls that follow each other in time (`after` starts once `before` has ended)
    while the walker walks are either the next foot, one step on (its ankle as far from the
    first as the hip travelled between them: each foot is planted under the hip at its
    mid-stance), or the same foot still planted (its ankle where it was). The nearer
    hypothesis decides: the ankles' offset below half the hip's travel (``hip_step_m``, m,
    between the footfalls' median hip positions) is the same foot.
    """
    return bool(after.start >= before.stop
                and abs(after.x_m - before.x_m) < 0.5 * abs(hip_step_m))


def _steps(chain: list[int], falls: list[Footfall], hip_x_m: np.ndarray | None
           ) -> list[list[int]]:
    """Group a chain's footfalls into steps: a footfall of a foot planted already joins it.

    ``hip_x_m`` (n,) is the hip's x per sample (m, the footfalls' ground frame); without it
    every footfall is a step of its own.
    """
    steps: list[list[int]] = []
    if hip_x_m is None:
        return [[k] for k in chain]
    hip = {k: float(nanmedian(hip_x_m[falls[k].start:falls[k].stop])) for k in chain}
    for k in chain:
        home = next((s for s in reversed(steps)
                     if _same_foot(falls[s[-1]], falls[k], hip[k] - hip[s[-1]])), None)
        if home is None:
            steps.append([k])
        else:
            home.append(k)
    return steps


def alternate_legs(falls: list[Footfall], rate_hz: float, travel: list[int] | None = None,
                   hip_x_m: np.ndarray | None = None) -> list[str]:
    """Return each footfall's leg: alternating along each chain, in the labels' best phase.

    The steps of a chain alternate (`_steps`: a foot found planted twice in a row is one
    step, its footfalls' votes summed).

    Parameters
    ----------
    falls : list of Footfall
        In order of heel strike.
    rate_hz : float
        Sample rate of the track.
    travel : list of int, optional
        Per footfall the hip's walking direction along image x (±1) or 0 when it does not walk
        (see the module docstring); default: all one way.
    hip_x_m : ndarray, shape (n,), optional
        The hip's x per sample (m, in the footfalls' ``x_m`` frame): a footfall of a foot
        still planted where an earlier one of its chain sat takes that one's leg
        (`_same_foot`). Default: every footfall a step of its own.
    """
    legs = [f.leg for f in falls]
    for chain in _chains(falls, rate_hz, travel if travel is not None else [1] * len(falls)):
        steps = _steps(chain, falls, hip_x_m)
        votes = [sum(float(np.sum(falls[k].side == 1) - np.sum(falls[k].side == 0))
                     for k in step) for step in steps]
        # phase 0: even positions R; agreement = Σ ± votes
        score = sum(v if i % 2 == 0 else -v for i, v in enumerate(votes))
        first = 1 if score >= 0 else 0
        for i, step in enumerate(steps):
            for k in step:
                legs[k] = SIDES[(first + i) % 2]
    return legs


def swap_mask(falls: list[Footfall], legs: list[str], n: int) -> np.ndarray:
    """Return per frame whether the lower-leg labels are swapped (majority of covering feet)."""
    votes = np.zeros(n)
    for f, leg in zip(falls, legs, strict=True):
        wrong = f.side != SIDES.index(leg)
        votes[f.start:f.stop] += np.where(wrong, 1.0, -1.0)
    return votes > 0


def swap_lower(legs: dict[str, LegPoints], swapped: np.ndarray) -> dict[str, LegPoints]:
    """Return the legs with knee, ankle, foot points and confidences exchanged where swapped."""
    left, right = legs["L"], legs["R"]
    new_l: dict[str, object] = {}
    new_r: dict[str, object] = {}
    for name in _LOWER:
        a, b = getattr(left, name), getattr(right, name)
        m = swapped.reshape((-1,) + (1,) * (a.ndim - 1))
        new_l[name], new_r[name] = np.where(m, b, a), np.where(m, a, b)
    conf_l, conf_r = dict(left.confidence), dict(right.confidence)
    for key in set(conf_l) & set(conf_r) - {"hip"}:
        conf_l[key] = np.where(swapped, right.confidence[key], left.confidence[key])
        conf_r[key] = np.where(swapped, left.confidence[key], right.confidence[key])
    return {"L": replace(left, confidence=conf_l, **new_l),  # type: ignore[arg-type]
            "R": replace(right, confidence=conf_r, **new_r)}  # type: ignore[arg-type]
