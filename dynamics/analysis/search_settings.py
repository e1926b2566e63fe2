"""Settings and bookkeeping of the period-1 gait search (:mod:`dynamics.analysis.search`)."""

from __future__ import annotations

import dataclasses
import math
from collections import Counter
from dataclasses import dataclass

from dynamics.analysis.finite_differences import default_fd_step
from dynamics.analysis.newton import FixedPointResult
from dynamics.analysis.newton_settings import NewtonSettings
from dynamics.analysis.section import Section
from dynamics.errors import DynamicsError
from dynamics.model.models import Walker
from dynamics.simulation.variational import FORWARD_STEP
from footdesign import FootProfile

JACOBIANS = ("fd", "exact", "exact-broyden")
"""The ways to compute DG (:attr:`SearchSettings.jacobian`)."""
FLOQUETS = ("exact", "richardson")
"""The ways to compute the DG of the multipliers with ``jacobian = "fd"``."""
DIRECTIONS = ("all", "tangent")
"""The directions the exact multipliers' DG propagates (`SearchSettings.floquet_directions`)."""
DIFFERENCES = ("central", "forward")
"""The variational equations' difference rules (`SearchSettings.floquet_differences`)."""
CONTINUATION_TOL = 1e-5
"""Scaled residual to which intermediate continuation points are corrected."""


@dataclass(frozen=True, kw_only=True)
class SearchSettings:
    """How :func:`dynamics.find_limit_cycle` searches.

    Attributes
    ----------
    rtol : float
        Integrator tolerance of every map evaluation.
    tol : float or None
        Newton tolerance on the scaled residual (default 100·rtol, the map's noise floor on
        smooth feet; raised to ``noise_factor`` times the measured floor where the map is
        noisier, see :mod:`dynamics.analysis.map_noise`).
    fd_step : float or None
        Relative forward-difference step for Newton's Jacobians (default √rtol).
    floquet_fd_step : float or None
        Relative central-difference step h of the Floquet Jacobian, extrapolated from h and
        h/2 (default rtol^(1/3), the optimum for a map accurate to rtol).
    max_iterations : int
        Newton iterations per attempt.
    noise_factor : float
        A Newton residual within this multiple of the map's measured noise floor is converged.
    warmup_steps : int
        Map iterations applied to every seed before Newton.
    newton_starts : int
        Newton attempts from the best warm-up walks.
    ranked_walks : int
        Seeds are walked until this many complete a step (unless ``search_further``); Newton
        starts from them in the order of their energy balance
        (:attr:`dynamics.analysis.seeds.Walk.rate_change`).
    start_failures : int or None
        A direct-search Newton start gives up after this many failed trial steps (its iterate
        is at the edge of where the map is defined: flight, wrong foot) and the next walk is
        tried; None: never.
    stall_iterations : int or None
        Newton gives up once its residual has fallen by less than half over this many
        iterations (:attr:`dynamics.analysis.newton.NewtonSettings.stall_iterations`; the slope
        map's rows use 4, :attr:`dynamics.design.SlopeMapSettings.stall_iterations`); None:
        never.
    max_period : float
        Plausible step period, in units of π√(L/g) (a backstop: spurious gaits are caught by
        the swing leg's reversals; genuine gaits on shallow slopes take 1.5–1.7 of these).
    morph : bool
        Try foot morphing from a reference circle when nothing else found a gait.
    slope : bool
        Try slope continuation unless the direct search found a stable gait.
    slope_start_fraction : float
        Starting slope of the slope continuation, as a fraction of the walker's.
    search_further : bool
        Walk every seed before Newton (by default only until ``newton_starts`` of them complete
        a step) and, unless the direct search found a stable gait, also try slope continuation
        (by default only when the direct search found nothing); the least unstable gait is kept.
    jacobian : {"fd", "exact", "exact-broyden"}
        How DG is computed for Newton and the Floquet multipliers: ``"fd"`` (default) by
        finite differences (forward for Newton with Broyden updates, Richardson-extrapolated
        central for the multipliers); ``"exact"`` from the variational equations and event
        corrections of one step (:mod:`dynamics.simulation.monodromy`) with every Newton
        evaluation (full Newton: a limit cycle from a nearby guess in ≤ 5 map calls);
        ``"exact-broyden"`` that DG only where Newton refreshes its Jacobian, Broyden updates
        and plain steps between, one DG at the fixed point for the multipliers. A step with DG
        costs about 20 plain ones, so fd is the fastest from scratch and exact-broyden from a
        warm start (ARCHITECTURE §dynamics, "DG").
    floquet : {"exact", "richardson"}
        With ``jacobian = "fd"``: the multipliers' DG from one step with the variational
        equations (default: one map call, within 1e-7 of the Richardson one) or from
        Richardson-extrapolated central differences (4n map calls).
    floquet_directions : {"all", "tangent"}
        The exact multipliers' DG after a Newton without DG at every step: all n directions
        propagated (one map call), or only the n − n_structural of the section manifold's
        tangent space — the multipliers exactly, the columns off it by forward differences —
        (:func:`dynamics.analysis.tangent.tangent_jacobian`: 1 + n_structural map calls, about
        0.8 of the CPU; the slope map's rows).
    floquet_differences : {"central", "forward"}
        With tangent ``floquet_directions``: Df·T of the tangent directions' variational
        equations by central differences (2 right-hand sides a direction) or forward ones
        reusing each stage's f (1; `dynamics.simulation.variational.FORWARD_STEP`, their error
        controlled at the section's rtol: :func:`dynamics.analysis.tangent.tangent_rtol`).
    polish_steps : int
        Exact-DG Newton steps after a converged full-accuracy Newton
        (:mod:`dynamics.analysis.newton_polish`): the fixed point to the map's noise floor
        whatever the search's path, the multipliers from the DG at it (1 + ``polish_steps`` DG
        calls, one of them the multipliers' own); 0: none. Only where the multipliers' DG
        propagates all directions (:attr:`polishes`), and in the search and the warm start
        (:func:`dynamics.find_limit_cycle` without a ``guess``), not from a guess (a
        continuation's step: the slope map's rows).
    start_trust_growth : float
        The direct search's Newton starts (a seed's walk, typically 2–5 scaled from the gait):
        the trust radius grows by this factor after a full cut step that did as the linear
        model predicted (:attr:`dynamics.analysis.newton_settings.NewtonSettings.trust_growth`);
        1: the fixed radius of every other Newton.
    start_stale_trials : int or None
        The direct search's Newton starts: a Broyden direction is refreshed after this many
        failed trial points (:attr:`NewtonSettings.stale_trials`); None: after all 8.
    """

    rtol: float = 1e-9
    tol: float | None = None
    fd_step: float | None = None
    floquet_fd_step: float | None = None
    max_iterations: int = 25
    noise_factor: float = 4.0
    warmup_steps: int = 6
    newton_starts: int = 4
    ranked_walks: int = 6
    start_failures: int | None = 8
    stall_iterations: int | None = None
    max_period: float = 2.5
    morph: bool = True
    slope: bool = True
    slope_start_fraction: float = 0.3
    search_further: bool = False
    jacobian: str = "fd"
    floquet: str = "exact"
    floquet_directions: str = "all"
    floquet_differences: str = "central"
    polish_steps: int = 1
    start_trust_growth: float = 2.0
    start_stale_trials: int | None = 2

    def __post_init__(self) -> None:
        if self.jacobian not in JACOBIANS:
            raise DynamicsError(f"jacobian = {self.jacobian!r}: must be one of {JACOBIANS}")
        if self.floquet not in FLOQUETS:
            raise DynamicsError(f"floquet = {self.floquet!r}: must be one of {FLOQUETS}")
        if self.floquet_directions not in DIRECTIONS:
            raise DynamicsError(f"floquet_directions = {self.floquet_directions!r}: must be one "
                                f"of {DIRECTIONS}")
        if self.floquet_differences not in DIFFERENCES:
            raise DynamicsError(f"floquet_differences = {self.floquet_differences!r}: must be "
                                f"one of {DIFFERENCES}")
        if self.ranked_walks < 1:
            raise DynamicsError(f"ranked_walks = {self.ranked_walks}: must be >= 1")
        if self.start_failures is not None and self.start_failures < 1:
            raise DynamicsError(f"start_failures = {self.start_failures}: must be >= 1")
        if self.stall_iterations is not None and self.stall_iterations < 1:
            raise DynamicsError(f"stall_iterations = {self.stall_iterations}: must be >= 1")
        if self.start_trust_growth < 1:
            raise DynamicsError(f"start_trust_growth = {self.start_trust_growth}: must be >= 1")
        if self.start_stale_trials is not None and self.start_stale_trials < 1:
            raise DynamicsError(f"start_stale_trials = {self.start_stale_trials}: must be >= 1")
        if self.polish_steps < 0:
            raise DynamicsError(f"polish_steps = {self.polish_steps}: must be >= 0")

    @property
    def exact(self) -> bool:
        """Whether DG comes from the variational equations (``"exact"``, ``"exact-broyden"``)."""
        return self.jacobian != "fd"

    @property
    def exact_floquet(self) -> bool:
        """Whether the multipliers' DG comes from the variational equations (one step each)."""
        return self.exact or self.floquet == "exact"

    @property
    def every_step_dg(self) -> bool:
        """Whether every Newton evaluation carries its DG (full Newton, ``"exact"``)."""
        return self.jacobian == "exact"

    @property
    def polishes(self) -> bool:
        """Whether a converged Newton is polished with the exact DG (:attr:`polish_steps`).

        Where the multipliers come from the exact DG in all directions: the tangent route (the
        slope map's rows) and Richardson's differences keep Newton's point.
        """
        return self.polish_steps > 0 and self.exact_floquet and not self.tangent_floquet

    @property
    def tangent_floquet(self) -> bool:
        """Whether the multipliers' DG propagates the manifold's tangent directions only."""
        return self.floquet_directions != "all"

    @property
    def forward_step(self) -> float | None:
        """The tangent directions' forward-difference step (``gait_map``); None: central."""
        return FORWARD_STEP if self.floquet_differences == "forward" else None

    def floquet_step(self) -> float:
        """Relative central-difference step h of the Floquet Jacobian (also h/2, Richardson)."""
        return self.floquet_fd_step or default_fd_step(self.rtol, central=True)

    def newton(self) -> NewtonSettings:
        """Newton settings implied by the tolerances."""
        return NewtonSettings(tol=self.tol if self.tol is not None else 100.0 * self.rtol,
                              fd_step=self.fd_step or math.sqrt(self.rtol),
                              max_iterations=self.max_iterations,
                              noise_factor=self.noise_factor,
                              stall_iterations=self.stall_iterations)


@dataclass
class SearchLog:
    """What the search tried.

    Attributes
    ----------
    lines : list of str
        Every attempt, in order (:attr:`dynamics.LimitCycle.attempts`).
    outcomes : list of str
        One summary per strategy tried (direct search, slope or foot-morph continuation):
        what a failed search's reason is made of.
    iterations : int
        Newton iterations spent.
    tally : Counter
        ``tally["map calls"]``: gait-map steps of every section made by :meth:`section`.
    """

    lines: list[str] = dataclasses.field(default_factory=list)
    outcomes: list[str] = dataclasses.field(default_factory=list)
    iterations: int = 0
    tally: Counter[str] = dataclasses.field(default_factory=Counter)

    @property
    def map_calls(self) -> int:
        """Gait-map steps taken by the sections sharing :attr:`tally`."""
        return self.tally["map calls"]

    def section(self, walker: Walker, foot: FootProfile, rtol: float) -> Section:
        """Return a section whose map evaluations this log counts."""
        return Section(walker, foot, rtol, tally=self.tally)

    def add(self, line: str, res: FixedPointResult | None = None) -> None:
        """Record one attempt (and its Newton iterations)."""
        self.lines.append(line)
        if res is not None:
            self.iterations += res.iterations

    def outcome(self, summary: str) -> None:
        """Record how one strategy ended (its attempts are logged by :meth:`add`)."""
        self.outcomes.append(summary)
