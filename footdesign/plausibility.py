"""Is the fitted foot one a biomechanist would believe? (issue 9, item 7).

The foot is checked against human references scaled to the leg it is for (L, the biped's
0.98 m by default): foot length ≈ 0.29 L (Adamczyk and Kuo 2013), taken as 0.153–0.306 L
(0.15–0.30 m for L = 0.98 m); ankle height 0.051–0.122 L (0.05–0.12 m); the roll-over shape —
the centre of pressure in the leg's frame, here the contact point in CS-2 (the rigid leg is the
foot's frame) — rolling like a wheel of radius ≈ 0.3 L (Adamczyk, Collins and Kuo 2006), taken
as 0.15–0.6 L (:func:`rollover_radius_m`); the left and right feet, fitted apart, within
``side_agreement_z`` SDs of each other (the bootstrap's, scaled to each side's stances, and
``side_systematic_sd_m`` each for what all of a side's stances share); and
a fit RMS at most ``rmse_noise_ratio`` times what one free smooth path through every stance
leaves (:func:`footdesign.path_noise.free_path_noise_m`: stances that no rolling foot explains
fit worse), unless it is below ``rmse_floor_m`` (2 mm).

The scale is what a wrong ``--leg-length-m`` gets wrong, and it moves length, height and
radius together; a person running in place rolls through a few degrees and gives a foot a few
centimetres long. Each failed check is one warning line naming the value and its range.

Apart from the verdict, ``confidence`` (:mod:`footdesign.plausibility_confidence`) says how far
the data pin the foot down against issue 9's accuracy targets: a plausible foot may still be
``"uncertain"`` (its ends or profile not fixed to 4 mm / 2 mm), an implausible one is ``"poor"``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from footdesign.plausibility_confidence import (
    Confidence,
    ConfidenceInputs,
    EndEvidence,
    judge_confidence,
    side_noise_factor,
)
from footdesign.plausibility_ends import (
    end_ambiguity_m,
    end_warnings,
    fixed_length_m,
    inner_range_rad,
    pivot_spans_rad,
)
from footdesign.plausibility_noise import end_noise_floor_m
from footdesign.plausibility_records import FitEvidence, FloatArray, Plausibility
from footdesign.profile import FootProfile
from footdesign.rollover import rollover_radius_m

__all__ = ["FitEvidence", "FloatArray", "Plausibility", "PlausibilityParams", "assess",
           "confidence"]


@dataclass(frozen=True, kw_only=True)
class PlausibilityParams:
    """Human references of the plausibility check, as fractions of the leg length.

    Attributes
    ----------
    reference_leg_length_m : float
        L, the leg the foot is for (m; Table I's L_nat 0.98 m). Not the subject's
        ``--leg-length-m``: a wrong one would scale foot and reference alike.
    foot_length_min_l, foot_length_max_l : float
        Heel-to-toe length range / L.
    ankle_height_min_l, ankle_height_max_l : float
        Ankle above the sole's lowest point / L.
    rollover_radius_min_l, rollover_radius_max_l : float
        Roll-over radius range / L.
    side_agreement_z : float
        Largest L–R difference of h(γ) in combined SDs.
    side_systematic_sd_m : float
        Each side's error that its stances share, added to its bootstrap SD in the L/R
        comparison (m; 1.5 mm). A bootstrap over a leg's stances cannot see it: the leg's
        floor and its perspective are the same in all of them. Measured per leg over 8
        synthetic cases × 6 seeds at 1–3 px (`tests/benchmarks/bench_heights.py`: the legs'
        height offsets 1.0–2.4 mm RMS); without it the check called 66 of 104 runs of
        identical feet different (3–21 bootstrap SDs apart, 1.8–8.5 mm).
    rmse_noise_ratio : float
        Largest fit RMS over the free-path noise.
    rmse_floor_m : float
        A fit RMS below this is never a warning (m; 2 mm, issue 9's profile accuracy: a
        misfit below it cannot matter to the foot, however small the noise).
    end_sd_max_m : float
        A heel or toe end whose bootstrap SD exceeds this is stated as uncertain (m; 4 mm,
        issue 9's accuracy for the ends). A statement about the data, not the foot: it does
        not make the foot implausible; the same bound sets ``confidence`` (the end's 1-SD
        uncertainty of every measure, :mod:`footdesign.plausibility_confidence`).
    profile_sd_max_m : float
        A profile whose largest bootstrap SD of h(γ) exceeds this is ``"uncertain"`` (m; 2 mm,
        issue 9's profile accuracy).
    """

    reference_leg_length_m: float = 0.98
    foot_length_min_l: float = 0.153
    foot_length_max_l: float = 0.306
    ankle_height_min_l: float = 0.051
    ankle_height_max_l: float = 0.122
    rollover_radius_min_l: float = 0.15
    rollover_radius_max_l: float = 0.6
    side_agreement_z: float = 3.0
    side_systematic_sd_m: float = 0.0015
    rmse_noise_ratio: float = 2.0
    rmse_floor_m: float = 0.002
    end_sd_max_m: float = 0.004
    profile_sd_max_m: float = 0.002

    def __post_init__(self) -> None:
        """Check that the ranges are positive and ordered."""
        pairs = [(self.foot_length_min_l, self.foot_length_max_l),
                 (self.ankle_height_min_l, self.ankle_height_max_l),
                 (self.rollover_radius_min_l, self.rollover_radius_max_l)]
        if self.reference_leg_length_m <= 0.0 or any(not 0.0 <= a < b for a, b in pairs):
            raise ValueError("PlausibilityParams: need L > 0 and 0 ≤ min < max for each range")
        if (min(self.side_agreement_z, self.rmse_noise_ratio, self.end_sd_max_m,
                self.profile_sd_max_m) <= 0.0
                or min(self.rmse_floor_m, self.side_systematic_sd_m) < 0.0):
            raise ValueError("PlausibilityParams: side_agreement_z, rmse_noise_ratio, "
                             "end_sd_max_m and profile_sd_max_m must be > 0, rmse_floor_m and "
                             "side_systematic_sd_m ≥ 0")


def _range_warning(name: str, value_m: float, lo_l: float, hi_l: float, leg_m: float) -> list[str]:
    """One line when ``value_m`` is outside [lo_l, hi_l] · L."""
    lo, hi = lo_l * leg_m, hi_l * leg_m
    if lo <= value_m <= hi:
        return []
    side = "below" if value_m < lo else "above"
    return [f"{name} {value_m * 1e3:.0f} mm is {side} the human range {lo * 1e3:.0f}–"
            f"{hi * 1e3:.0f} mm ({lo_l:g}–{hi_l:g} L, L = {leg_m:g} m)"]


def assess(profile: FootProfile, evidence: FitEvidence,
           params: PlausibilityParams | None = None) -> Plausibility:
    """Measure the foot and check it against the references (see the module notes)."""
    p = params or PlausibilityParams()
    leg = p.reference_leg_length_m
    xy = profile.xy_m
    length, height = float(np.ptp(xy[:, 0])), float(-xy[:, 1].min())
    radius = rollover_radius_m(profile, evidence.gamma_rad)
    pivots = pivot_spans_rad(profile, evidence.gamma_rad)
    lines, unfixed = _length_lines(profile, evidence, length, p)
    lines += (_range_warning("ankle height", height, p.ankle_height_min_l,
                              p.ankle_height_max_l, leg)
             + _range_warning("roll-over radius", radius, p.rollover_radius_min_l,
                              p.rollover_radius_max_l, leg))
    if math.isfinite(evidence.side_gap_z) and evidence.side_gap_z > p.side_agreement_z:
        lines.append(f"left and right feet differ by {evidence.side_gap_z:.1f} SD in ankle "
                     f"height (more than {p.side_agreement_z:g})")
    ratio = evidence.rmse_m / evidence.free_noise_m if evidence.free_noise_m > 0 else math.nan
    if math.isfinite(ratio) and ratio > p.rmse_noise_ratio and evidence.rmse_m > p.rmse_floor_m:
        lines.append(f"fit RMS {evidence.rmse_m * 1e3:.1f} mm is {ratio:.1f} times the noise "
                     f"{evidence.free_noise_m * 1e3:.1f} mm (more than {p.rmse_noise_ratio:g}): "
                     "the stances do not roll one rigid foot")
    level = confidence(profile, evidence, tuple(lines), pivots, p)
    return Plausibility(foot_length_m=length, ankle_height_m=height, rollover_radius_m=radius,
                        heel_xy_m=(float(xy[0, 0]), float(xy[0, 1])),
                        toe_xy_m=(float(xy[-1, 0]), float(xy[-1, 1])),
                        plausible=not lines,
                        warnings=(tuple(lines) + unfixed
                                  + end_warnings(evidence, p.end_sd_max_m, pivots)),
                        confidence=level.level, confidence_reasons=level.reasons)


def confidence(profile: FootProfile, evidence: FitEvidence, failed: tuple[str, ...],
               pivots: tuple[tuple[float, float], tuple[float, float]],
               p: PlausibilityParams) -> Confidence:
    """Return the ``confidence`` level (:mod:`footdesign.plausibility_confidence`).

    The ends' evidence: the bootstrap SDs, the x extent beyond :func:`inner_range_rad` at each
    end (0 without ``evidence.stance``), the pivot/arc ambiguity (:func:`end_ambiguity_m`),
    the keypoint-noise floor (:func:`end_noise_floor_m`, NaN without
    ``evidence.keypoint_noise_m``), the left and right feet's gap at each end
    (``evidence.side_end_gap_m``).
    The poor bounds are a quarter of the human ranges' widths (length, ankle height) × L.
    """
    xy = profile.xy_m
    ext = (math.nan, math.nan)
    if evidence.stance is not None and evidence.gamma_rad.size:
        x_in, _ = profile.contact_point(np.array(inner_range_rad(evidence.gamma_rad,
                                                                 evidence.stance)))
        ext = (float(x_in[0] - xy[0, 0]), float(xy[-1, 0] - x_in[1]))
    floors = end_noise_floor_m(evidence.gamma_rad, evidence.keypoint_noise_m)
    ends = tuple(EndEvidence(name=name, bootstrap_sd_m=sd, extrapolated_m=max(e, 0.0),
                             ambiguity_m=end_ambiguity_m(evidence.free_noise_m, pivots, k)[1],
                             noise_floor_m=floors[k], side_gap_m=evidence.side_end_gap_m[k],
                             side_noise_factor=side_noise_factor(evidence.legs))
                 for k, (name, sd, e) in enumerate((("heel", evidence.heel_sd_m, ext[0]),
                                                    ("toe", evidence.toe_sd_m, ext[1]))))
    inputs = ConfidenceInputs(failed_checks=failed, ends=(ends[0], ends[1]),
                              profile_sd_max_m=evidence.profile_sd_max_m,
                              legs=evidence.legs, data_notes=evidence.data_notes)
    leg = p.reference_leg_length_m
    return judge_confidence(
        inputs, end_sd_max_m=p.end_sd_max_m, profile_sd_max_m=p.profile_sd_max_m,
        poor_length_sd_m=0.25 * (p.foot_length_max_l - p.foot_length_min_l) * leg,
        poor_profile_sd_m=0.25 * (p.ankle_height_max_l - p.ankle_height_min_l) * leg)


def _length_lines(profile: FootProfile, evidence: FitEvidence, length_m: float,
                  p: PlausibilityParams) -> tuple[list[str], tuple[str, ...]]:
    """Return the length check's failed line, and a statement when the data cannot fix it.

    A foot longer than the human range whose part fixed by the stances
    (:func:`fixed_length_m`) is within it is not implausible: its ends are placed by the
    stances' first and last samples alone, and that is stated instead ("length uncertain").
    Too short is judged on the whole length (an uncertain end may only lie further out).
    """
    leg = p.reference_leg_length_m
    fail = _range_warning("foot length", length_m, p.foot_length_min_l, p.foot_length_max_l, leg)
    if not fail or length_m < p.foot_length_min_l * leg or evidence.stance is None \
            or evidence.gamma_rad.size == 0:
        return fail, ()
    fixed = fixed_length_m(profile, evidence.gamma_rad, evidence.stance)
    if fixed > p.foot_length_max_l * leg:
        return _range_warning("foot length fixed by the stances", fixed, p.foot_length_min_l,
                              p.foot_length_max_l, leg), ()
    lo, hi = (math.degrees(a) for a in inner_range_rad(evidence.gamma_rad, evidence.stance))
    return [], (f"foot length uncertain: {length_m * 1e3:.0f} mm, but beyond the foot angles "
                f"every stance reaches between its first and last samples ({lo:.0f}° to "
                f"{hi:.0f}°) only those samples place the ends; the part the stances fix, "
                f"{fixed * 1e3:.0f} mm, is within the human range",)
