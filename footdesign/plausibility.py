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

Length, height and radius are judged on the evidence (:mod:`footdesign.plausibility_measures`):
each has an SD, the stance bootstrap's (edges chosen again in every replicate,
:mod:`footdesign.fit.bootstrap`) raised to the keypoint-noise floor
(:func:`footdesign.plausibility_noise.measure_noise_floor_m`); a value outside its range is
implausible only when it is out by more than ``range_margin_sd`` (2) SDs, and within that a
plausible foot with a warning that it is near the limit ("roll-over radius 136 ± 15 mm is near
the human range's lower limit 147 mm (0.7 SD below it, ...)"), which also makes ``confidence``
at best ``"uncertain"``. Without an SD (no bootstrap, no noise estimate) the range is applied
as it is.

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
from footdesign.plausibility_measures import (
    MEASURES,
    HumanRange,
    check_range,
    foot_measures_m,
    measure_sd_m,
)
from footdesign.plausibility_noise import end_noise_floor_m, measure_noise_floor_m
from footdesign.plausibility_records import FitEvidence, FloatArray, Plausibility
from footdesign.profile import FootProfile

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
    range_margin_sd : float
        A length, ankle height or roll-over radius outside its range is implausible only when
        it is out by more than this many of its SDs; out by less, the foot is plausible with a
        warning that it is near the limit (:func:`footdesign.plausibility_measures.
        check_range`; 2: a value truly in range reads beyond it with probability ≤ 2.3 %).
    range_margin_frac : float
        ... and only while it is out by at most this fraction of the limit: beyond it the foot
        is implausible whatever its SD (0.1; the verdict is on the foot that is built).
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
    range_margin_sd: float = 2.0
    range_margin_frac: float = 0.1

    def __post_init__(self) -> None:
        """Check that the ranges are positive and ordered."""
        pairs = [(self.foot_length_min_l, self.foot_length_max_l),
                 (self.ankle_height_min_l, self.ankle_height_max_l),
                 (self.rollover_radius_min_l, self.rollover_radius_max_l)]
        if self.reference_leg_length_m <= 0.0 or any(not 0.0 <= a < b for a, b in pairs):
            raise ValueError("PlausibilityParams: need L > 0 and 0 ≤ min < max for each range")
        if (min(self.side_agreement_z, self.rmse_noise_ratio, self.end_sd_max_m,
                self.profile_sd_max_m) <= 0.0
                or min(self.rmse_floor_m, self.side_systematic_sd_m, self.range_margin_sd,
                       self.range_margin_frac) < 0.0):
            raise ValueError("PlausibilityParams: side_agreement_z, rmse_noise_ratio, "
                             "end_sd_max_m and profile_sd_max_m must be > 0, rmse_floor_m, "
                             "side_systematic_sd_m, range_margin_sd and range_margin_frac ≥ 0")


def assess(profile: FootProfile, evidence: FitEvidence,
           params: PlausibilityParams | None = None) -> Plausibility:
    """Measure the foot and check it against the references (see the module notes)."""
    p = params or PlausibilityParams()
    xy = profile.xy_m
    values = foot_measures_m(profile.table, evidence.gamma_rad, evidence.stance)
    floors = measure_noise_floor_m(evidence.gamma_rad, evidence.keypoint_noise_m)
    sds = (measure_sd_m(evidence.measure_sd_m[0], floors[0]),
           measure_sd_m(evidence.measure_sd_m[1], floors[1]),
           measure_sd_m(evidence.measure_sd_m[2], floors[2]))
    pivots = pivot_spans_rad(profile, evidence.gamma_rad)
    lines, near, unfixed = _length_lines(profile, evidence, (values[0], sds[0]), p)
    for k in (1, 2):
        failed, close = check_range(MEASURES[k], values[k], sds[k], _human_range(p, k))
        lines, near = lines + failed, near + close
    lines += _fit_lines(evidence, p)
    level = confidence(profile, evidence, tuple(lines), pivots, p, near=tuple(near))
    return Plausibility(foot_length_m=values[0], ankle_height_m=values[1],
                        rollover_radius_m=values[2],
                        heel_xy_m=(float(xy[0, 0]), float(xy[0, 1])),
                        toe_xy_m=(float(xy[-1, 0]), float(xy[-1, 1])),
                        plausible=not lines,
                        warnings=(tuple(lines) + tuple(near) + unfixed
                                  + end_warnings(evidence, p.end_sd_max_m, pivots)),
                        confidence=level.level, confidence_reasons=level.reasons,
                        measure_sd_m=sds)


def _human_range(p: PlausibilityParams, k: int) -> HumanRange:
    """Return the range of measure ``k`` (:data:`MEASURES`) for the leg of ``p``."""
    lo, hi = ((p.foot_length_min_l, p.foot_length_max_l),
              (p.ankle_height_min_l, p.ankle_height_max_l),
              (p.rollover_radius_min_l, p.rollover_radius_max_l))[k]
    return HumanRange(lo_l=lo, hi_l=hi, leg_m=p.reference_leg_length_m,
                      margin_sd=p.range_margin_sd, margin_frac=p.range_margin_frac)


def _fit_lines(evidence: FitEvidence, p: PlausibilityParams) -> list[str]:
    """Return the failed lines of the L/R agreement and fit RMS checks."""
    lines = []
    if math.isfinite(evidence.side_gap_z) and evidence.side_gap_z > p.side_agreement_z:
        lines.append(f"left and right feet differ by {evidence.side_gap_z:.1f} SD in ankle "
                     f"height (more than {p.side_agreement_z:g})")
    ratio = evidence.rmse_m / evidence.free_noise_m if evidence.free_noise_m > 0 else math.nan
    if math.isfinite(ratio) and ratio > p.rmse_noise_ratio and evidence.rmse_m > p.rmse_floor_m:
        lines.append(f"fit RMS {evidence.rmse_m * 1e3:.1f} mm is {ratio:.1f} times the noise "
                     f"{evidence.free_noise_m * 1e3:.1f} mm (more than {p.rmse_noise_ratio:g}): "
                     "the stances do not roll one rigid foot")
    return lines


def confidence(profile: FootProfile, evidence: FitEvidence, failed: tuple[str, ...],
               pivots: tuple[tuple[float, float], tuple[float, float]],
               p: PlausibilityParams, *, near: tuple[str, ...] = ()) -> Confidence:
    """Return the ``confidence`` level (:mod:`footdesign.plausibility_confidence`).

    The ends' evidence: the bootstrap SDs, the x extent beyond :func:`inner_range_rad` at each
    end (0 without ``evidence.stance``), the pivot/arc ambiguity (:func:`end_ambiguity_m`),
    the keypoint-noise floor (:func:`end_noise_floor_m`, NaN without
    ``evidence.keypoint_noise_m``), the left and right feet's gap at each end
    (``evidence.side_end_gap_m``).
    The poor bounds are a quarter of the human ranges' widths (length, ankle height) × L.
    A measure ``near`` a limit (out of its range within its uncertainty,
    :func:`footdesign.plausibility_measures.check_range`) is a reason for ``"uncertain"``:
    the data cannot say on which side of the limit the foot is.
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
                              legs=evidence.legs, data_notes=evidence.data_notes,
                              near_limits=near)
    leg = p.reference_leg_length_m
    return judge_confidence(
        inputs, end_sd_max_m=p.end_sd_max_m, profile_sd_max_m=p.profile_sd_max_m,
        poor_length_sd_m=0.25 * (p.foot_length_max_l - p.foot_length_min_l) * leg,
        poor_profile_sd_m=0.25 * (p.ankle_height_max_l - p.ankle_height_min_l) * leg)


def _length_lines(profile: FootProfile, evidence: FitEvidence, length: tuple[float, float],
                  p: PlausibilityParams) -> tuple[list[str], list[str], tuple[str, ...]]:
    """Return the length check's failed and near lines, and a statement when the data cannot fix it.

    ``length``: the foot length and its SD (m). A foot longer than the human range is judged
    on its part fixed by the stances (:func:`fixed_length_m`), with the whole length's SD (the
    ends' spread is most of it): when that part is within the range or within its
    uncertainty of it, the foot is not implausible: its ends are placed by the stances' first
    and last samples alone, and that is stated instead ("length uncertain"). Too short is
    judged on the whole length (an uncertain end may only lie further out).
    """
    rng = _human_range(p, 0)
    fail, near = check_range(MEASURES[0], length[0], length[1], rng)
    if length[0] <= rng.hi_l * rng.leg_m or evidence.stance is None \
            or evidence.gamma_rad.size == 0:
        return fail, near, ()
    fixed = fixed_length_m(profile, evidence.gamma_rad, evidence.stance)
    fail, near = check_range("foot length fixed by the stances", fixed, length[1], rng)
    if fail:
        return fail, near, ()
    lo, hi = (math.degrees(a) for a in inner_range_rad(evidence.gamma_rad, evidence.stance))
    return [], near, (f"foot length uncertain: {length[0] * 1e3:.0f} mm, but beyond the foot "
                      f"angles every stance reaches between its first and last samples ({lo:.0f}° "
                      f"to {hi:.0f}°) only those samples place the ends; the part the stances "
                      f"fix, {fixed * 1e3:.0f} mm, is within the human range"
                      + ("" if not near else " or within its uncertainty of it"),)
