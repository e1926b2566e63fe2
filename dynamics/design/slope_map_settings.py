"""The grid and the continuation controls of :func:`dynamics.design.slope_map`."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from dynamics.analysis.newton import FloatArray
from dynamics.analysis.search_settings import DIFFERENCES, DIRECTIONS, SearchSettings


@dataclass(frozen=True, kw_only=True)
class SlopeMapSettings:
    """The grid and the continuation of :func:`slope_map`.

    Attributes
    ----------
    slope_range_deg : tuple of float
        The slopes mapped (deg, negative downhill), either order.
    points : int
        Grid slopes over the range (≥ 2), the study slope added when inside it.
    max_halvings : int
        Times a failed continuation step is retried at half the spacing before the branch ends.
    max_jump : float
        Largest scaled distance between prediction and correction accepted.
    stall_iterations : int or None
        A continued period-1 row's Newton gives up once its residual has fallen by less than
        half over this many iterations (``SearchSettings.stall_iterations``): the rows found
        on five fitted feet fell by 12× or more over every 4 iterations, the attempts past a
        branch's end that ran 25 iterations and 330–350 map calls (the real clip
        ``sports2d_demo4`` at −1.125°) by 2–4 %. None: the search's setting.
    halve_past_spurious : bool
        Keep halving a failed continuation step past a slope where Newton converged on the
        branch to an implausible gait (False: the branch ends there). True places the end's
        "last attempt" more finely between the rows; the rows are the same.
    max_failed_steps : int or None
        A period-1 row's Newton gives up after this many failed trial steps (flight, no
        toe-off, wrong foot: its iterates are at the edge of where the map is defined, as at a
        branch's end), like a direct-search start after ``SearchSettings.start_failures``; the
        row is then halved or the branch ends. None: never (measured on the generator's
        ``human_foot``: one attempt at −0.375° spent 183 map calls and 0.58 s, 61 failed trial
        steps, before failing anyway).
    period_two : bool
        Look for the period-2 gait where the period-1 gait is flip-unstable.
    friction_coefficient, friction_normal_fraction : float
        μ and the loaded-stance threshold of the friction ratio (`dynamics.friction_report`).
    floquet_directions : {"tangent", "all"}
        The continued period-1 rows' multipliers' DG (``SearchSettings.floquet_directions``):
        the tangent directions of the section's manifold propagated, forward differences off
        it (:func:`dynamics.analysis.tangent.tangent_jacobian`), or all directions.
    floquet_differences : {"central", "forward"}
        The rows' tangent directions' difference rule (``SearchSettings.floquet_differences``):
        central (default, the study's and the search's rule) or forward (one right-hand side a
        direction: the DG step's CPU −30 %, the map's −8 %; rows' multipliers 1–4e-6 of max |λ|
        from an rtol-1e-11 reference on the bundled example's foot, against 0.2–0.7e-6).
    rtol : float or None
        Integrator tolerance of the continued rows (opt-in; None, the default: the search's
        rtol): their Newton, DG, plausibility, friction and period-2 steps, the difference
        steps following from it (√rtol), Newton's tolerance staying the search's (100 × the
        search's rtol: the rows' fixed points as converged as before). The study slope's row
        is always the search's. At 1e-8 on the pipeline's fitted feet: the map's right-hand
        sides −28 %, the same map calls, flags, events and stable ranges; multipliers within
        7e-6 (bundled example) / 2.1e-5 (``human_foot``) of max |λ| of the search-rtol rows
        (ARCHITECTURE §dynamics, "The slope map's rows at a map's tolerance").
    forward_above : float or None
        A continued row (period-1 or period-2) whose Newton starts from a DG (the trail's,
        extrapolated) with a multiplier |λ| at least this takes its tangent directions by
        forward differences, whatever ``floquet_differences`` says (:func:`rows_rule`); None:
        never. The forward rule's error in the multipliers is about 5e-5 absolute on the
        fitted feet (where the map is least smooth, near a branch's end), 1e-5 of max |λ| at
        |λ| ≥ 3 and ≤ 1e-6 on the period-2 rows (|λ| 60–240): the rows whose stability and
        flips are decided (|λ| near 1) keep the central rule.
    period_two_dg_rtol : float or None
        The integrator tolerance of a continued period-2 row's two DG steps and its normals'
        difference steps (None: the search's rtol, like the row's Newton, which stays there:
        two routes to an orbit converge alike). At 1e-8 (default) the map's right-hand sides
        −7 % on the bundled example's foot, the period-2 rows' multipliers within 2.2e-6 of
        max |λ| of an rtol-1e-11 reference (2.5e-7 at 1e-9).
    """

    slope_range_deg: tuple[float, float] = (-6.0, -0.25)
    points: int = 24
    max_halvings: int = 3
    max_jump: float = 0.5
    max_failed_steps: int | None = 8
    halve_past_spurious: bool = False
    stall_iterations: int | None = 4
    period_two: bool = True
    friction_coefficient: float = 0.5
    friction_normal_fraction: float = 0.05
    floquet_directions: str = "tangent"
    floquet_differences: str = "central"
    rtol: float | None = 1e-8
    forward_above: float | None = 3.0
    period_two_dg_rtol: float | None = 1e-8

    def __post_init__(self) -> None:
        lo, hi = sorted(self.slope_range_deg)
        if not (math.isfinite(lo) and math.isfinite(hi) and -90 < lo < hi < 90):
            raise ValueError("slope_range_deg must be two different finite slopes within ±90°")
        if self.points < 2 or self.max_halvings < 0 or self.max_jump <= 0:
            raise ValueError("need points >= 2, max_halvings >= 0, max_jump > 0")
        for name in ("max_failed_steps", "stall_iterations"):
            if getattr(self, name) is not None and getattr(self, name) < 1:
                raise ValueError(f"{name} must be None or >= 1")
        if self.floquet_directions not in DIRECTIONS:
            raise ValueError(f"floquet_directions must be one of {DIRECTIONS}")
        if self.floquet_differences not in DIFFERENCES:
            raise ValueError(f"floquet_differences must be one of {DIFFERENCES}")
        for tol in (self.rtol, self.period_two_dg_rtol):
            if tol is not None and not (math.isfinite(tol) and 0 < tol < 1e-3):
                raise ValueError("rtol and period_two_dg_rtol must be None or a finite "
                                 "tolerance in (0, 1e-3)")
        if self.forward_above is not None and not self.forward_above > 1.0:
            raise ValueError("forward_above must be None or a multiplier modulus above 1")

    def period_one_search(self, search: SearchSettings) -> SearchSettings:
        """Return the continued period-1 rows' settings: ``search`` at :attr:`rtol`.

        Newton's tolerance stays the search's (100 × its rtol unless it sets one), the
        difference steps follow from the rows' rtol; ``search`` itself when :attr:`rtol` is None.
        """
        if self.rtol is None:
            return search
        return dataclasses.replace(search, rtol=self.rtol, tol=search.newton().tol)

    def grid_deg(self, study_deg: float) -> FloatArray:
        """Return the grid slopes, increasing, with the study slope added when inside the range."""
        lo, hi = sorted(self.slope_range_deg)
        grid = np.round(np.linspace(lo, hi, self.points), 9)
        if lo <= study_deg <= hi:
            grid = np.sort(np.append(grid[~np.isclose(grid, study_deg, atol=1e-9)], study_deg))
        return grid


def rows_rule(search: SearchSettings, jacobians: Sequence[FloatArray | None],
              above: float | None) -> SearchSettings:
    """Return ``search`` with the forward rule when each DG has a multiplier |λ| ≥ ``above``.

    ``jacobians``: the last solved row's DG (or D(G∘G)) and the one extrapolated from the trail
    that the row's Newton starts from. Their eigenvalues are within a few per cent of the row's
    own where the branch is smooth, enough to tell |λ| ≥ 3 from |λ| near 1
    (:attr:`SlopeMapSettings.forward_above`); near a branch's end the extrapolation can be far
    off (measured: 3.04 predicted, 1.10 found), hence both. ``search`` as it is without a bound
    or when a DG is unknown.
    """
    if above is None or search.floquet_differences == "forward":
        return search
    for jac in jacobians:
        if jac is None or np.max(np.abs(np.linalg.eigvals(np.asarray(jac, float)))) < above:
            return search
    return dataclasses.replace(search, floquet_differences="forward")
