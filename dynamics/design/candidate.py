"""One design candidate: the foot θ of a family, its warm-started limit cycle and its score.

:func:`evaluate` is a pure function of its job (a picklable `CandidateJob`), so the optimiser can
hand a batch of them to any ``map``-like runner — in process, a process pool, a Dask cluster —
and get the same numbers back in the same order.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from dynamics.analysis.limit_cycle import find_limit_cycle
from dynamics.analysis.newton import FloatArray
from dynamics.analysis.search_settings import SearchSettings
from dynamics.design.family import FootFamily
from dynamics.design.walk_point import friction_ratio
from dynamics.model.models import Walker


@dataclass(frozen=True)
class CandidateJob:
    """What one candidate evaluation needs.

    Attributes
    ----------
    walker : CompliantBiped or RigidWalker
        The body (at the design slope).
    family : FootFamily
        The feet.
    theta : ndarray, shape (n,)
        The design vector (scaled units).
    guess : ndarray, shape (12,)
        The nearest solved gait's start (the warm start).
    search : SearchSettings
        Tolerances.
    mu_fraction : tuple of float or None
        (μ, loaded fraction) to also compute the friction ratio; None to skip it.
    """

    walker: Walker
    family: FootFamily
    theta: FloatArray
    guess: FloatArray
    search: SearchSettings = field(default_factory=SearchSettings)
    mu_fraction: tuple[float, float] | None = None


@dataclass(frozen=True)
class CandidateResult:
    """A candidate's gait.

    Attributes
    ----------
    theta : ndarray, shape (n,)
        Its design vector.
    found : bool
        Whether its period-1 gait was found from the guess.
    max_abs_multiplier : float
        Largest nontrivial |λ| (NaN when not found).
    state : ndarray, shape (12,)
        The gait's start (NaN when not found).
    max_friction_ratio : float
        Loaded-stance |F_T/F_N| (NaN when not asked or not found).
    map_calls : int
        Gait-map steps spent.
    reason : str
        Why not found ("" when found).
    """

    theta: FloatArray
    found: bool
    max_abs_multiplier: float
    state: FloatArray
    max_friction_ratio: float = math.nan
    map_calls: int = 0
    reason: str = ""


def evaluate(job: CandidateJob) -> CandidateResult:
    """Solve the candidate's limit cycle from the job's guess (and its friction ratio)."""
    foot = job.family.foot(job.theta)
    lc = find_limit_cycle(job.walker, foot, job.guess, settings=job.search)
    if not lc.found:
        return CandidateResult(job.theta, False, math.nan, np.full(12, np.nan),
                               map_calls=lc.map_calls, reason=lc.reason)
    ratio, calls = math.nan, 0
    if job.mu_fraction is not None:
        ratio, calls = friction_ratio(job.walker, foot, lc.state, rtol=job.search.rtol,
                                      mu_fraction=job.mu_fraction, first=lc.step)
    return CandidateResult(job.theta, True, lc.max_abs_multiplier, lc.state, ratio,
                           lc.map_calls + calls)
