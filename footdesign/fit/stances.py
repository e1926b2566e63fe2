"""`fit_foot_stances`: the foot of every stance at once, its uncertainty and its plausibility.

The pipeline's foot stage (issue 9, items 5–7): the joint robust fit with λ by leave-one-stance-
out cross-validation (:mod:`footdesign.fit.joint`), the stance bootstrap
(:mod:`footdesign.fit.bootstrap`), the left and right feet refitted apart for their agreement,
and the check against human references (:mod:`footdesign.plausibility`).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from footdesign.errors import FitWarning
from footdesign.fit import joint, replicate
from footdesign.fit.bootstrap import FitUncertainty, stance_bootstrap
from footdesign.fit.core import single_threaded_blas
from footdesign.fit.params import FitParams
from footdesign.fit.result import FitReport, FootFit
from footdesign.path_noise import free_path_noise_m
from footdesign.plausibility import FitEvidence, PlausibilityParams, assess
from footdesign.plausibility_measures import NEAR_LIMIT
from footdesign.profile import FootProfile

#: Alternations of each side's refit (L, R) for the agreement check.
SIDE_ITERATIONS = 8

#: The left/right comparison: gap in SDs, each stance's leg, L − R contact x at the ends (m).
SideEvidence = tuple[float, tuple[str, ...], tuple[float, float]]


def fit_foot_stances(stances: Sequence[Any], params: FitParams | None = None, *,
                     plausibility: PlausibilityParams | None = None,
                     data_notes: Sequence[str] = (), keypoint_noise_m: float = math.nan,
                     **overrides: Any) -> FootFit:
    """Fit one convex foot to every stance jointly, with its uncertainty and plausibility.

    Parameters
    ----------
    stances : sequence of Stance-like
        Each with arrays ``x_m`` (m, from the stance's first sample), ``y_m`` (m, above the
        ground) and ``leg_angle_rad`` (rad) of one shape (m_s,), in time order; optional
        ``t_s`` (s), ``leg`` (``"L"``/``"R"``) and ``index`` (`keypoints.Stance`).
    params : FitParams, optional
        Fit parameters (the joint fit's: ``loss``, ``huber_k``, ``height_offset_sd_m``,
        ``support_stances``, ``bootstrap_*``; and ``orientation``, ``knot_spacing_rad``,
        ``max_iterations``, ``smoothing_iterations``, ``angle_tolerance_rad``).
    plausibility : PlausibilityParams, optional
        The human references (default: scaled to L = 0.98 m).
    data_notes : sequence of str
        Statements about the input that bend the foot's geometry (non-square pixels): each
        makes ``confidence`` at best ``"uncertain"`` (`footdesign.plausibility_confidence`).
    keypoint_noise_m : float
        The keypoints' noise SD per coordinate in the stances' metres (median stance
        ``noise_sd_m``; NaN: unknown): it floors the ends' SDs (`plausibility_noise`).
    **overrides
        Fields of :class:`FitParams` replacing those of ``params``.

    Returns
    -------
    FootFit
        ``path`` holds every sample with its stance's offsets removed (``stance`` says whose),
        with ``weights``, ``uncertainty`` and ``plausibility``.

    Raises
    ------
    TrajectoryError
        No usable stance (each unusable one is left out and named in the report).

    Warns
    -----
    FitWarning
        Stances left out; foot angles that did not settle in ``max_iterations``; a heel or toe
        end the data cannot place (bootstrap SD above ``PlausibilityParams.end_sd_max_m``).
    """
    params = replace(params or FitParams(), **overrides)
    data, left_out = joint.read_stances(stances, params)
    for line in left_out:
        warnings.warn(f"foot fit: {line}", FitWarning, stacklevel=2)
    with single_threaded_blas():
        state = joint.run_joint(data, params)
        uncertainty = stance_bootstrap(data, state, params)
        gap, end_gaps = _side_gap(data, state, uncertainty, params,
                                  plausibility or PlausibilityParams())
    if not state.converged:
        warnings.warn(f"foot fit: the foot angles did not settle in {state.iterations} "
                      "iterations (FitParams.max_iterations); the foot is the last iterate",
                      FitWarning, stacklevel=2)
    fit = _result(data, state, params, tuple(left_out), uncertainty)
    return _judged(fit, uncertainty, (gap, tuple(data.legs), end_gaps),
                   (data_notes, keypoint_noise_m), plausibility)


def _judged(fit: FootFit, uncertainty: FitUncertainty, sides: SideEvidence,
            inputs: tuple[Sequence[str], float], plausibility: PlausibilityParams | None
            ) -> FootFit:
    """Return ``fit`` with its plausibility verdict, warning of its ``uncertain`` and near lines.

    ``sides``: as :func:`_evidence`'s; ``inputs``: the data notes and the keypoint noise SD (m)
    of :func:`fit_foot_stances`, whose caller the warnings name (``stacklevel`` 3).
    """
    data_notes, keypoint_noise_m = inputs
    evidence = replace(_evidence(fit, uncertainty, sides, data_notes),
                       keypoint_noise_m=keypoint_noise_m)
    verdict = assess(fit.profile, evidence, plausibility)
    for line in verdict.warnings:  # said now: a plausible foot's summary shows no warnings
        if " uncertain: " in line or NEAR_LIMIT in line:
            warnings.warn(f"foot fit: {line}", FitWarning, stacklevel=3)
    return replace(fit, plausibility=verdict)


def _evidence(fit: FootFit, uncertainty: FitUncertainty, sides: SideEvidence,
              data_notes: Sequence[str]) -> FitEvidence:
    """Return what the plausibility check reads of a fit.

    ``sides``: the L/R gap in SDs, the legs, the L − R contact x at the common ends (m).
    """
    assert fit.report is not None and fit.gamma_rad is not None
    gap, legs, end_gaps = sides
    return FitEvidence(gamma_rad=fit.gamma_rad, rmse_m=fit.report.rmse_m,
                       free_noise_m=fit.report.free_noise_m or math.nan, side_gap_z=gap,
                       heel_sd_m=_or_nan(uncertainty.heel_sd_m),
                       toe_sd_m=_or_nan(uncertainty.toe_sd_m), stance=fit.stance,
                       profile_sd_max_m=_or_nan(uncertainty.profile_sd_max_m),
                       legs=legs, data_notes=tuple(data_notes), side_end_gap_m=end_gaps,
                       measure_sd_m=(_or_nan(uncertainty.foot_length_sd_m),
                                     _or_nan(uncertainty.ankle_height_sd_m),
                                     _or_nan(uncertainty.rollover_radius_sd_m)))


def _or_nan(value: float | None) -> float:
    """NaN for a missing SD."""
    return math.nan if value is None else float(value)


def _result(data: joint.StanceData, state: joint.JointState, params: FitParams,
            left_out: tuple[str, ...], uncertainty: FitUncertainty) -> FootFit:
    """Assemble the artifact of the full fit."""
    assert state.table is not None and state.choice is not None
    assert state.distance_m is not None
    dist = state.distance_m
    path = joint.aligned_path(state, data)
    noise = free_path_noise_m(state.gamma_rad, path.x_m, path.y_m)
    report = FitReport(
        rmse_m=float(np.sqrt(np.mean(dist**2))), max_error_m=float(dist.max()),
        rotation_rad=joint.heel_rotation_rad(state, data), orientation=params.orientation,
        smoothing="stance cross-validation" if data.count >= 2 else "gcv",
        smoothing_weight=state.choice.weight, effective_dof=state.choice.dof,
        noise_sd_m=state.scale_m, iterations=state.iterations, converged=state.converged,
        knot_spacing_rad=params.knot_spacing_rad, ground_offset_m=0.0,
        stance_count=data.count, loss=params.loss,
        downweighted_samples=int(np.sum(state.weights < 1.0)),
        free_noise_m=noise if math.isfinite(noise) else None, stances_left_out=left_out)
    return FootFit(profile=FootProfile.from_table(state.table),
                   path=path, gamma_rad=state.gamma_rad,
                   report=report, stance=data.stance, weights=state.weights,
                   uncertainty=uncertainty)


def _side_gap(data: joint.StanceData, state: joint.JointState, uncertainty: FitUncertainty,
              params: FitParams, plausibility: PlausibilityParams
              ) -> tuple[float, tuple[float, float]]:
    """Largest |h_L − h_R| / √(sd_L² + sd_R² + 2 σ²) over the foot angles both sides reached.

    And the left minus the right foot's contact x at the first and last of those angles (m;
    the ends' evidence of an error each leg's stances share,
    :meth:`footdesign.plausibility_confidence.EndEvidence.side_sd_m`).

    Each side is refitted alone from the full fit; its SD is the bootstrap's scaled to its
    stances, sd √(S / S_side), plus σ = ``plausibility.side_systematic_sd_m`` for each side:
    what a bootstrap over a side's stances cannot see because all its stances share it (the
    leg's floor, its perspective). NaN when a side has no stance or
    there is no bootstrap band (the end gaps NaN without a common range).
    """
    none = (math.nan, (math.nan, math.nan))
    sides = {leg: [s for s in range(data.count) if data.legs[s] == leg] for leg in ("L", "R")}
    if not sides["L"] or not sides["R"] or uncertainty.h_sd_m.size == 0:
        return none
    side_params = replace(params, bootstrap_iterations=SIDE_ITERATIONS)
    fits = {leg: replicate.refit(data, state, pick, side_params) for leg, pick in sides.items()}
    ranges = []
    for leg in sides:
        g = fits[leg].gamma_rad
        ranges.append((float(g.min()), float(g.max())))
    lo, hi = max(r[0] for r in ranges), min(r[1] for r in ranges)
    if hi <= lo:
        return none
    x = {leg: f.table.contact_point(np.array([lo, hi]))[0] for leg, f in fits.items()
         if f.table is not None}
    ends = (float(x["L"][0] - x["R"][0]), float(x["L"][1] - x["R"][1]))
    grid = np.linspace(lo, hi, 61)
    h = {leg: f.table.support(grid)[0] for leg, f in fits.items() if f.table is not None}
    sd = uncertainty.sd_at(grid) * np.sqrt(data.count * (1.0 / len(sides["L"])
                                                         + 1.0 / len(sides["R"])))
    sd = np.sqrt(sd**2 + 2.0 * plausibility.side_systematic_sd_m**2)
    return float(np.max(np.abs(h["L"] - h["R"]) / np.maximum(sd, 1e-9))), ends
