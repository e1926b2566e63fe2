"""One row of a slope map: a gait's stability, step and friction demand at one slope.

The friction ratio is the largest |F_T/F_N| over the loaded stance (`dynamics.friction_report`)
of two steps recorded from the gait's start (both feet's stances, double support included).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from dynamics.analysis.floquet import FloquetMultipliers
from dynamics.analysis.friction import friction_report
from dynamics.analysis.limit_cycle import LimitCycle
from dynamics.analysis.newton import FloatArray
from dynamics.analysis.period_two import PeriodTwo
from dynamics.analysis.search_settings import SearchSettings
from dynamics.analysis.section import Section
from dynamics.analysis.tangent import DeferredJacobian
from dynamics.model.models import Walker
from dynamics.simulation.simulate import simulate
from dynamics.simulation.step import StepResult, gait_map
from footdesign import FootProfile

BRANCHES = ("period-1", "period-2")
FRICTION_STEPS = 2
"""Steps recorded for the friction ratio of a row."""


@dataclass(frozen=True)
class GaitPoint:
    """A gait (or its absence) at one slope: a row of ``slope_map.csv``.

    Attributes
    ----------
    slope_deg : float
        Floor slope (deg, negative downhill).
    branch : str
        ``"period-1"`` or ``"period-2"``.
    found, stable : bool
        Whether the gait exists here, and whether every nontrivial |λ| < 1.
    max_abs_multiplier, min_real_multiplier : float
        Largest |λ|, and the most negative real λ (the flip indicator); NaN when not found
        (``min_real_multiplier`` +inf when no multiplier is real).
    step_length_m, step_period_s, speed_m_s : float
        Of the step (period-2: the mean of the two steps; speed over both).
    max_friction_ratio : float
        Largest |F_T/F_N| over the loaded stance.
    map_calls : int
        Gait-map steps spent on this row after its limit cycle (friction, period-2 search).
    state : ndarray, shape (12,)
        The gait's start (period-2: its first step's); NaN when not found.
    floquet_matrix : ndarray, shape (n, n), or None
        The DG (period-2: D(G∘G)) whose eigenvalues are the multipliers, when known (not a
        ``slope_map.csv`` column: the next slope's Newton starts from it).
    jacobian_calls : int
        Of ``map_calls``, the steps that also integrated the variational equations (DG).
    rule : str
        A continued period-1 row's DG difference rule (``"central"`` or ``"forward"``,
        `dynamics.design.slope_map_settings.rows_rule`; empty elsewhere): kept with its state
        (``slope_map_states.csv``) so that a warm start computes the row the same way.
    completion : DeferredJacobian or None
        A continued period-2 row's D(G∘G) when deferred (``floquet_matrix`` None then:
        `PeriodTwo.completion`).
    """

    slope_deg: float
    branch: str
    found: bool
    stable: bool
    max_abs_multiplier: float
    min_real_multiplier: float
    step_length_m: float
    step_period_s: float
    speed_m_s: float
    max_friction_ratio: float
    map_calls: int = 0
    state: FloatArray = field(default_factory=lambda: np.full(12, np.nan))
    floquet_matrix: FloatArray | None = field(default=None, compare=False, repr=False)
    jacobian_calls: int = 0
    rule: str = field(default="", compare=False)
    completion: DeferredJacobian | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        if self.branch not in BRANCHES:
            raise ValueError(f"GaitPoint.branch must be one of {BRANCHES}, got {self.branch!r}")
        if self.stable and not self.found:
            raise ValueError("GaitPoint: a gait that was not found cannot be stable")
        state = np.asarray(self.state, dtype=float)
        if state.shape != (12,):
            raise ValueError("GaitPoint.state must be a 12-vector")
        object.__setattr__(self, "state", state)

    @classmethod
    def missing(cls, slope_deg: float, branch: str) -> GaitPoint:
        """Return a row where no gait was found."""
        nan = math.nan
        return cls(slope_deg, branch, False, False, nan, nan, nan, nan, nan, nan)

    def row(self) -> dict[str, object]:
        """Return the ``slope_map.csv`` columns (DESIGN §7)."""
        return {"slope_deg": self.slope_deg, "branch": self.branch, "found": self.found,
                "max_abs_multiplier": self.max_abs_multiplier, "stable": self.stable,
                "step_length_m": self.step_length_m, "step_period_s": self.step_period_s,
                "speed_m_s": self.speed_m_s, "max_friction_ratio": self.max_friction_ratio}


def min_real(multipliers: FloquetMultipliers) -> float:
    """Return the most negative real nontrivial multiplier (+inf when none is real)."""
    lam = multipliers.nontrivial
    real = lam.real[np.abs(lam.imag) < 1e-9]
    return float(np.min(real)) if real.size else math.inf


def friction_ratio(walker: Walker, foot: FootProfile, state: FloatArray, *, rtol: float,
                   mu_fraction: tuple[float, float], first: StepResult | None = None
                   ) -> tuple[float, int]:
    """Largest loaded-stance |F_T/F_N| over two steps from ``state``, and the map calls.

    ``first``: the recorded step from ``state`` (stance foot 0) already taken, e.g. by the
    plausibility check (`LimitCycle.step`): only the second step is integrated then, and the
    forces are those of ``simulate(walker, foot, state, 2, record=True)`` bit for bit.
    """
    if first is None or first.history is None:
        sim = simulate(walker, foot, state, FRICTION_STEPS, record=True, rtol=rtol)
        if not sim.ok or sim.history is None:
            return math.nan, len(sim.steps)
        return _loaded_ratio(sim.history.t_s, sim.history.force_n, mu_fraction), len(sim.steps)
    if not first.ok:
        return math.nan, 0
    second = gait_map(walker, foot, first.next_state, record=True, stance_foot=1, rtol=rtol)
    return steps_friction_ratio((first, second), mu_fraction), 1


def steps_friction_ratio(steps: Sequence[StepResult], mu_fraction: tuple[float, float]) -> float:
    """Largest loaded-stance |F_T/F_N| over consecutive recorded steps (NaN if one failed).

    Step k's stance foot is physical foot k mod 2, as in `dynamics.simulate`: a step recorded
    with the other stance foot has its two feet's forces swapped back here.
    """
    if any(not s.ok or s.history is None for s in steps):
        return math.nan
    t_s, force_n, t0 = [], [], 0.0
    for k, step in enumerate(steps):
        assert step.history is not None
        forces = np.asarray(step.history.force_n, dtype=float)
        if step.history.first_stance_foot != k % 2:
            forces = forces[:, ::-1, :]
        t_s.append(np.asarray(step.history.t_s, dtype=float) + t0)
        force_n.append(forces)
        t0 += step.step_period_s
    return _loaded_ratio(np.concatenate(t_s), np.concatenate(force_n), mu_fraction)


def _loaded_ratio(t_s: FloatArray, force_n: FloatArray, mu_fraction: tuple[float, float]
                  ) -> float:
    """`dynamics.friction_report`'s largest ratio over the loaded stance of a force record."""
    return friction_report(np.asarray(force_n, float), t_s=np.asarray(t_s, float),
                           friction_coefficient=mu_fraction[0],
                           normal_fraction=mu_fraction[1]).max_ratio


def evaluate_cycle(walker: Walker, foot: FootProfile, lc: LimitCycle, *, search: SearchSettings,
                   mu_fraction: tuple[float, float]) -> GaitPoint:
    """Return the period-1 row of a found cycle (its friction ratio computed here).

    ``mu_fraction`` is (μ, loaded-stance fraction) of the friction ratio; the period-2 row,
    where the gait is flip-unstable, is :func:`dynamics.design.period_two_branch.period_two_row`.
    """
    slope = round(math.degrees(walker.slope_rad), 9)
    ratio, calls = friction_ratio(walker, foot, lc.state, rtol=search.rtol,
                                  mu_fraction=mu_fraction, first=lc.step)
    return GaitPoint(slope, "period-1", True, lc.stable, lc.max_abs_multiplier,
                     min_real(lc.multipliers), lc.step_length_m, lc.step_period_s,
                     lc.speed_m_s, ratio, calls, lc.state)


def period_two_gait_point(section: Section, p2: PeriodTwo, search: SearchSettings,
                          mu_fraction: tuple[float, float]) -> GaitPoint:
    """Return the ``slope_map.csv`` row of a period-2 search's outcome on ``section``.

    ``map_calls`` is the section's tally (the search's steps) plus the friction steps.
    """
    walker, foot = section.walker, section.foot
    slope = round(math.degrees(walker.slope_rad), 9)
    calls, jac = section.tally["map calls"], section.tally["jacobian calls"]
    if not p2.found:
        return dataclasses.replace(GaitPoint.missing(slope, "period-2"), map_calls=calls,
                                   jacobian_calls=jac)
    if len(p2.steps) == FRICTION_STEPS:  # the plausibility check's two steps
        ratio, more = steps_friction_ratio(p2.steps, mu_fraction), 0
    else:
        ratio, more = friction_ratio(walker, foot, p2.states[0], rtol=search.rtol,
                                     mu_fraction=mu_fraction)
    lengths, periods = np.asarray(p2.step_lengths_m), np.asarray(p2.step_periods_s)
    return GaitPoint(slope, "period-2", True, p2.stable, p2.multipliers.max_abs,
                     min_real(p2.multipliers), float(lengths.mean()), float(periods.mean()),
                     float(lengths.sum() / periods.sum()), ratio, calls + more, p2.states[0],
                     p2.multipliers.matrix, jac, completion=p2.completion)
