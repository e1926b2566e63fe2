"""The joint fit: one convex foot rolled by every stance, robust, smoothed by cross-validation.

Every stance's samples are fitted at once (:mod:`footdesign.fit.stacked`: the foot shared, each
stance with its own ground offset and a small height offset). The alternation is that of
:func:`footdesign.fit_foot` — a bounded linear least-squares solve for the foot at fixed foot
angles, then each sample's foot angle re-assigned by projection onto its stance's model path,
then the rotation fixed by the orientation rule — with, in the first ``smoothing_iterations``:

* λ chosen by leave-one-stance-out cross-validation (:mod:`footdesign.fit.crossval`; GCV with a
  single stance), and
* the samples re-weighted by Huber's loss (:mod:`footdesign.fit.robust`),

both then frozen with the knots, so the remaining iterations descend one fixed objective.
The sole spans the foot angles reached by ``support_stances`` stances; beyond them the foot
pivots on its heel or toe (Sec. II.D): it ends where the data end.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from footdesign.fit import (
    anderson,
    basis,
    crossval,
    inverse,
    leg_tie,
    lsq,
    orientation,
    pivots,
    project,
    robust,
    smoothing,
    stacked,
)
from footdesign.fit.params import FitParams, MeasuredPath
from footdesign.fit.stance_data import (  # noqa: F401 (read_stances: joint's public name)
    StanceData,
    read_stances,
    stance_angles,
)
from footdesign.support_table import DEFAULT_CELLS, SupportTable

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
#: Roughness order of the joint fit's penalty, ∫ρ″² (linear ρ unpenalised).
ORDER = 2
#: Settled when no sample's model point moves by more than this fraction of the noise SD.
SETTLE_FRACTION = 0.05
@dataclass
class JointState:
    """The alternation's current foot angles, weights and last solve."""

    gamma_rad: FloatArray
    weights: FloatArray
    scale_m: float
    theta: FloatArray | None = None
    knots: basis.Knots | None = None
    layout: stacked.Layout | None = None
    table: SupportTable | None = None
    choice: smoothing.Choice | None = None
    frozen: bool = False
    iterations: int = 0
    converged: bool = False
    distance_m: FloatArray | None = None
    offsets_m: tuple[FloatArray, FloatArray] | None = None
    tie_sd_rad: float | None = None

    def offsets(self) -> tuple[FloatArray, FloatArray]:
        """Per-stance ground and height offsets (m), shapes (S,)."""
        assert self.offsets_m is not None
        return self.offsets_m


def initial_state(data: StanceData, params: FitParams) -> JointState:
    """Exact-inverse angles per stance, each stance rotated by the orientation rule's guess."""
    g = np.empty_like(data.x_m)
    for s in range(data.count):
        rows = data.stance == s
        g[rows] = stance_angles(data.x_m[rows], data.y_m[rows], data.leg_angle_rad[rows], params)
    sigma = max(inverse.noise_sd_m(data.x_m, data.y_m), robust.MIN_SCALE_M)
    return JointState(inverse.checked_range(g), np.ones_like(g), sigma)


def support_range(gamma_rad: FloatArray, stance: IntArray, count: int, need: int,
                  weights: FloatArray | None = None) -> FloatArray:
    """Foot angles reached by at least ``need`` stances: [k-th lowest start, k-th highest end].

    Only samples of robust weight ≥ ½ count (an outlier projected far along the path does not
    stretch the foot); a stance without such samples counts with all of its own.
    """
    lows, highs = [], []
    for s in range(count):
        mine = stance == s
        good = mine & (weights >= 0.5) if weights is not None else mine
        g = gamma_rad[good if good.any() else mine]
        lows.append(float(g.min()))
        highs.append(float(g.max()))
    k = min(need, count) - 1
    lo, hi = sorted(lows)[k], sorted(highs)[::-1][k]
    return np.array([lo, max(hi, lo + 1e-6)])


def run_joint(data: StanceData, params: FitParams) -> JointState:
    """Alternate solves and re-assignments until the foot angles settle (``max_iterations``).

    Once frozen, the alternation is Anderson-accelerated (:func:`accelerated_step`).
    """
    state = initial_state(data, params)
    history = anderson.History()
    while state.iterations < params.max_iterations and not state.converged:
        if state.frozen:
            accelerated_step(state, data, params, history)
        else:
            step(state, data, params)
    return state


def step(state: JointState, data: StanceData, params: FitParams) -> None:
    """One weighted solve, projection, re-weighting and re-orientation (``state`` in place).

    Settled when the projection moves no foot angle by more than :func:`_tolerance` (a step
    test: the bootstrap's few frozen iterations from the full fit's angles).
    """
    g = _advance(state, data, params)
    settled = np.max(np.abs(g - state.gamma_rad)) < _tolerance(data, state, params)
    if state.frozen and settled:
        state.gamma_rad, state.converged = g, True
        return
    state.gamma_rad = _mapped(state, data, g, params)


def accelerated_step(state: JointState, data: StanceData, params: FitParams,
                     history: anderson.History) -> None:
    """One frozen alternation x ↦ F(x), Anderson-mixed with the previous ones (in place).

    The frozen alternation contracts as slowly as ≈ 0.993 per iteration (the pivot arcs of
    :func:`_tolerance`), so it stops on the estimated distance to its fixed point,
    ‖F(x) − x‖ ρ / (1 − ρ) with ρ from the history's secants (:func:`anderson.remaining`),
    below :func:`_tolerance`, once the history is full (fewer, early secants after the freeze
    underestimated ρ: 0.70 for 0.95 on a heavy-tailed round trip); not on the step.
    """
    x = state.gamma_rad
    g = _advance(state, data, params)
    anderson.record(history, x, _mapped(state, data, g, params))
    if anderson.full(history) and anderson.remaining(history) < _tolerance(data, state, params):
        state.gamma_rad, state.converged = g, True
        return
    state.gamma_rad = np.clip(anderson.next_iterate(history), -0.5 * math.pi, 0.5 * math.pi)


def _mapped(state: JointState, data: StanceData, g: FloatArray, params: FitParams) -> FloatArray:
    """Re-orient the projected angles: F(x) of the alternation (rad, (n,))."""
    # a sample the rotation takes past ±90° stays at the table's end (its foot upright)
    return np.clip(g + _rotation(state, data, g, params), -0.5 * math.pi, 0.5 * math.pi)


def _advance(state: JointState, data: StanceData, params: FitParams) -> FloatArray:
    """Knots (unless frozen), the weighted solve, projection and re-weighting; the angles (n,)."""
    freeze = not state.frozen and state.iterations + 1 >= params.smoothing_iterations
    ridge = state.scale_m / params.height_offset_sd_m
    if freeze and params.pivot_search and data.count >= 2:
        span = support_range(state.gamma_rad, data.stance, data.count, params.support_stances,
                             state.weights)
        score_of = pivots.scorer(state.gamma_rad, (data.x_m, data.y_m), data.stance,
                                 weights=state.weights, ridge=ridge,
                                 tangent=tangents(state, data))
        state.knots = pivots.choose_edges(span, score_of, params.knot_spacing_rad)
        state.choice, state.theta = None, None
    elif not state.frozen:
        state.knots = _knots(state, data, params)
    assert state.knots is not None
    problem = stacked.build(state.knots, state.gamma_rad, (data.x_m, data.y_m), data.stance,
                            weights=state.weights, ridge=ridge)
    _solve(state, problem, data, params)
    state.iterations += 1
    g, dist = _project(state, data)
    if not state.frozen and params.loss == "huber":
        state.scale_m = robust.robust_scale_m(dist)
        state.weights = robust.huber_weights(dist, state.scale_m, params.huber_k)
    if params.leg_tie and (state.frozen or freeze):
        g, dist = _tied(state, data, g)
    state.frozen = state.frozen or freeze
    state.distance_m = dist
    return g


def _tied(state: JointState, data: StanceData, g: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Move the projections ``g`` by the leg-angle tie (:mod:`footdesign.fit.leg_tie`).

    From the freeze on: λ, the weights and the heel and toe edges are chosen on the path
    alone (as without the tie), and σ_θ once, at the freeze, from the orthogonal projections
    (the tie never feeds its own SD). Tied from the start instead (σ_θ re-estimated each
    iteration), the 1.5 mm round trips' profile was 1.64 mm mean over seeds 0-23 against
    1.43 mm (main's early stop 1.61, the untied fixed point 1.89).
    Returns the tied angles and their samples' distances from the model ankle (rad, m).
    """
    assert state.table is not None
    if state.tie_sd_rad is None:
        s = leg_tie.path_sd_rad(state.table, g, state.scale_m)
        state.tie_sd_rad = leg_tie.tie_sd_rad(data.leg_angle_rad - g, s, data.stance,
                                              state.weights)
    d, e = state.offsets()
    xy = (data.x_m - d[data.stance], data.y_m - e[data.stance])
    tied = leg_tie.tied_angles(state.table, xy, g, data.leg_angle_rad, data.stance,
                               weights=state.weights, scale_m=state.scale_m,
                               sd_rad=state.tie_sd_rad)
    return tied, project.distances(state.table, 0.0, xy, tied)


def _knots(state: JointState, data: StanceData, params: FitParams) -> basis.Knots:
    """Knots on the supported range, fine around the previous solve's heel and toe edges."""
    edges = None
    if state.theta is not None and state.knots is not None:
        rho = state.theta[:state.knots.index.size]
        edges = state.knots.edges_rad(lsq.rolling_span(rho > 0.0))
    span = support_range(state.gamma_rad, data.stance, data.count, params.support_stances,
                             state.weights)
    return basis.Knots.covering(span, params.knot_spacing_rad, DEFAULT_CELLS, edges)


def _solve(state: JointState, problem: stacked.Problem, data: StanceData,
           params: FitParams) -> None:
    """λ (unless frozen) and the bounded solve with the sole below the ankle.

    Unlike :func:`footdesign.fit_foot`, λ is chosen on every column, the bounds ignored: with
    the previous solve's zero knots held out, a small λ that makes more knots zero would be
    chosen again on fewer columns, a cycle that ends in a polygon of long flat facets.
    """
    assert state.knots is not None
    lay, m = problem.layout, state.knots.index.size
    pen = stacked.roughness_rows(state.knots, lay, None, ORDER)
    if not state.frozen or state.choice is None:
        state.choice = _choose(problem, pen, tangents(state, data), data.stance.size)
    ends = stacked.end_rows(state.knots, lay)
    state.theta = lsq.below_ankle(problem.a, problem.b, pen, state.choice.weight, ends, m=m,
                                  rho_max_m=params.max_radius_m,
                                  rho_guess_m=None if state.table is None
                                  else state.table.rho_m[state.knots.index])
    state.layout = lay
    state.offsets_m = problem.offsets(state.theta)
    state.table = basis.table_from(state.knots, stacked.foot_theta(state.theta, lay))


def _choose(problem: stacked.Problem, pen: FloatArray, tangent: FloatArray,
            samples: int) -> smoothing.Choice:
    """Leave-one-stance-out CV with two stances or more, else GCV on the one stance."""
    free = np.ones(problem.layout.width, dtype=bool)
    if problem.layout.stances >= 2:
        return crossval.choose(problem, pen, free, tangent)
    return smoothing.choose(problem.a, problem.b, pen, rule="gcv", samples=samples,
                            target_m2=0.0)


def tangents(state: JointState, data: StanceData) -> FloatArray:
    """Return the unit tangents (n, 2) of the model path at the samples, (h, h′) / ‖·‖ (DESIGN §3).

    Before the first solve, the measured path's own (central differences per stance).
    """
    if state.table is not None:
        h, dh, _ = state.table.support(state.gamma_rad)
        t = np.column_stack([h, dh])
    else:
        t = np.zeros((data.x_m.size, 2))
        for s in range(data.count):
            rows = data.stance == s
            t[rows] = np.column_stack([np.gradient(data.x_m[rows]), np.gradient(data.y_m[rows])])
    return np.asarray(t / np.maximum(np.hypot(t[:, 0], t[:, 1]), 1e-12)[:, None])


def _project(state: JointState, data: StanceData) -> tuple[FloatArray, FloatArray]:
    """Each sample's nearest foot angle on its stance's path, and its distance (rad, m)."""
    assert state.table is not None
    d, e = state.offsets()
    xy = (data.x_m - d[data.stance], data.y_m - e[data.stance])
    g = project.project(state.table, 0.0, xy, state.gamma_rad)
    return g, project.distances(state.table, 0.0, xy, g)


def _rotation(state: JointState, data: StanceData, g: FloatArray, params: FitParams) -> float:
    """Orientation shift: the median over stances of the leg-angle match, or foot flat at 0."""
    if params.orientation == "flat_at_vertical":
        assert state.table is not None
        return orientation.flat_shift(state.table, g)
    per = [orientation.leg_angle_shift(g[data.stance == s], data.leg_angle_rad[data.stance == s])
           for s in range(data.count)]
    return float(np.median(per))


def _tolerance(data: StanceData, state: JointState, params: FitParams) -> float:
    """Settling tolerance (rad): a change moving no model point by 5 % of the noise, σ̂ / 20 y.

    The model point moves by |A′| Δγ ≥ y Δγ. A stance's samples on a heel or toe pivot slide
    along the pivot's arc with their ground offset almost freely (a nearly flat direction of
    the objective), which the alternation follows at a few per cent per iteration; changes
    below 5 % of the noise cannot matter to the foot.
    """
    return max(params.angle_tolerance_rad,
               SETTLE_FRACTION * state.scale_m / float(np.min(data.y_m)))


def aligned_path(state: JointState, data: StanceData) -> MeasuredPath:
    """Return the samples less their stance's offsets: on the foot's path at ground offset 0."""
    d, e = state.offsets()
    return MeasuredPath(data.x_m - d[data.stance], data.y_m - e[data.stance],
                        data.leg_angle_rad)


def heel_rotation_rad(state: JointState, data: StanceData) -> float:
    """Mean foot angle at heel strike over the stances (rad): the report's ``rotation_rad``."""
    first = [state.gamma_rad[np.flatnonzero(data.stance == s)[0]] for s in range(data.count)]
    return float(np.mean(first)) if first else math.nan
