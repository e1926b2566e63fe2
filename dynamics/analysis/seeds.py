"""Physically built starting states of the gait search and their warm-up walks.

48 seeds (:func:`seed_states`): half inter-leg angles around a₀ = clip(0.85 |α|^(1/3), 0.1,
0.35) rad (the simplest walker's scaling θ* ∝ γ^(1/3)), stance rates ω ∝ a √(g/L) (enough to
vault over the stance foot) and swing rates spanning the published walkers (:data:`SEED_ANGLES`,
:data:`SEED_SPEEDS`, :data:`SEED_SWINGS`); the trailing foot on the ground and, for compliant
legs, the stance leg statically compressed and still shortening, the trailing leg unloaded and
extending. Every seed is *walked* a few steps through the map (:func:`walk_seeds`): the passive
dynamics carry it onto the section and toward an attracting gait, and most bad seeds fail at
once, for a few ms (their first step is the cheap test that drops them).

A walk that completes every warm-up step is being attracted to a stable gait and comes first
(Garcia's simplest walker: its long-period gait). The others are ranked by the **energy
balance of a step** (:attr:`Walk.rate_change`): how much
the stance and swing rates change over the best iterate's step (scaled, free: that step is
the walk's next one). A start walking at the slope's energy-balanced speed gets its rates
back after a step — what a passive gait does — whatever its angles, which Newton corrects
cheaply; a start far from that balance gains or loses speed and Newton from it runs into
flight or a fall. Measured (Newton from each of the first 8 walks, map calls to the gait or
failing): the walk of least rate change converges first time on the bundled example's foot
(rate change 0.11: 33 calls; the previous order's first start, the longest walk, failed after
44), ``foot_example.csv`` (0.03: 18) and ``foot_hl12.csv`` (0.02: 13).
"""

from __future__ import annotations

import math
from collections import Counter
from typing import NamedTuple

import numpy as np

from dynamics.analysis.finite_differences import FloatArray
from dynamics.analysis.scalar_root import brent_root
from dynamics.analysis.section import Section
from dynamics.model.models import CompliantBiped
from dynamics.model.state import PSI, THETA

SEED_ANGLES = (1.0, 0.8, 1.25, 1.5)
"""Half inter-leg angles of the seeds, in units of a₀."""
SEED_SPEEDS = (1.0, 1.15, 0.75, 1.3)
"""Stance rates ω of the seeds in units of a √(g/L): the simplest walker has 1.0, Goswami's
compass gait 1.29, the Table I biped's gaits on rocker feet 0.7–1."""
SEED_SWINGS = (-1.0, -0.5, -0.3)
"""Swing rates ψ̇/θ̇ of the seeds: −0.92 for the simplest walker, −0.35 for Goswami's, about
−1 for a trailing foot still rolling at toe-off (compliant legs)."""
COMPLIANT_LENGTH_RATES = (-0.45, 0.37)
"""Leg-length rates (L̇1, L̇2) / (ω·1 m/rad) of compliant seeds at toe-off: the stance leg is
still compressing after the impact and the trailing leg extends as it unloads (the rates of
the Table I biped's gaits on rocker feet)."""


class Walk(NamedTuple):
    """A seed's warm-up walk: steps completed, smallest move, seed number, best iterate.

    ``rate_change``: the largest scaled change of the stance and swing rates (θ̇, ψ̇) over the
    best iterate's step (module docstring: the walks' ranking).
    """

    steps: int
    moved: float
    seed: int
    z: FloatArray
    rate_change: float = math.inf


def seed_states(section: Section) -> list[FloatArray]:
    """Physically built guesses of the free coordinates (module docstring).

    Parameters
    ----------
    section : Section
        The walker and foot.

    Returns
    -------
    list of ndarray, shape (n_free,)
        The 48 seeds, angles outermost, then stance rates, then swing rates.
    """
    w = section.walker
    omega_unit = math.sqrt(w.gravity_m_s2 / w.leg_length_m)
    a0 = min(max(0.85 * abs(w.slope_rad) ** (1.0 / 3.0), 0.1), 0.35)
    return [_seed(section, fa * a0, ratio * fa * a0 * omega_unit, kappa)
            for fa in SEED_ANGLES for ratio in SEED_SPEEDS for kappa in SEED_SWINGS]


def _seed(section: Section, half_angle: float, omega: float, kappa: float) -> FloatArray:
    """Build a start-of-single-stance state: stance leg ahead, trailing foot on the ground.

    Compliant legs: the stance leg carries the weight (statically compressed by (M + m) g / k),
    the trailing leg is unloaded (natural length: its normal force is zero at toe-off).
    """
    w, foot = section.walker, section.foot
    if isinstance(w, CompliantBiped):
        load_m = (w.hip_mass_kg + w.leg_mass_kg) * w.gravity_m_s2 / w.stiffness_n_m
        stance, length = w.natural_length_m - load_m, w.natural_length_m
    else:
        length = stance = w.leg_length_m
    theta = -half_angle
    hip_y = foot.support_scalar(theta)[0] + stance * math.cos(theta)

    def clearance(psi: float) -> float:
        return hip_y - length * math.cos(psi) - foot.support_scalar(-psi)[0]

    psi = brent_root(clearance, -1.3, 0.0) if clearance(-1.3) * clearance(0.0) < 0 else theta
    full = np.zeros(12)
    full[[2, 3, 4, 5, 8, 10]] = theta, stance, psi, length, omega, kappa * omega
    if isinstance(w, CompliantBiped):
        full[[9, 11]] = COMPLIANT_LENGTH_RATES[0] * omega, COMPLIANT_LENGTH_RATES[1] * omega
    return section.restrict(full)


def rate_positions(section: Section) -> list[int]:
    """Positions of the stance and swing rates θ̇, ψ̇ among the free coordinates."""
    return [section.free.index(6 + THETA), section.free.index(6 + PSI)]


def warm_up(section: Section, z: FloatArray, steps: int
            ) -> tuple[FloatArray, int, float, float]:
    """Iterate the map up to ``steps`` times from ``z``.

    Returns the iterate z_i that moved least (scaled ``|G(z_i) − z_i|``, free since
    G(z_i) = z_(i+1): the best Newton start the walk offers; an iterate whose own step failed
    is never returned), the number of steps completed, that smallest move and the scaled
    change of the rates over that iterate's step (:attr:`Walk.rate_change`).
    """
    best, best_res, best_rates, done = z, math.inf, math.inf, 0
    rates = rate_positions(section)
    for _ in range(steps):
        nxt = section(z)
        if nxt is None:
            break
        moved = np.abs((nxt - z) / section.scale)
        res = float(np.max(moved))
        if res < best_res:
            best, best_res, best_rates = z, res, float(np.max(moved[rates]))
        z, done = nxt, done + 1
    return best, done, best_res, best_rates


def walk_seeds(section: Section, steps: int, *, seeds: range | None = None,
               enough: int | None = None) -> tuple[list[Walk], Counter[str], int]:
    """Warm-up walks of the seeds, best first, and the first-step failures by reason.

    Parameters
    ----------
    section : Section
        The walker and foot.
    steps : int
        Warm-up steps per seed.
    seeds : range, optional
        Which of the :func:`seed_states` to walk (default all), in order.
    enough : int, optional
        Stop once this many seeds have completed a step (default: walk them all).

    Returns
    -------
    walks : list of Walk
        The seeds that completed at least one step: those that walked all ``steps`` first
        (attracted to a stable gait), each group by least :attr:`Walk.rate_change`.
    failures : Counter
        How the other seeds' first step ended (``fell``, ``flight``, ...).
    next_seed : int
        The first seed not walked (``len(seed_states)`` when all were).
    """
    states = seed_states(section)
    order = range(len(states)) if seeds is None else seeds
    walks: list[Walk] = []
    failures, k = Counter[str](), order.start
    for k in order:
        if enough is not None and len(walks) >= enough:
            break
        seed = states[k]
        section.failures.clear()
        z, done, moved, rate_change = warm_up(section, seed, steps)
        if done == 0:
            failures[top_failure(section)] += 1
        else:
            walks.append(Walk(done, moved, k, z, rate_change))
    else:
        k = order.stop
    walks.sort(key=lambda w: (w.steps < steps, w.rate_change, -w.steps, w.moved))
    return walks, failures, k


def top_failure(section: Section) -> str:
    """Return the most frequent failure reason since the failures were last cleared."""
    common = section.failures.most_common(1)
    return common[0][0] if common else "unknown"
