"""How far the data pin the fitted foot down: ``fit.json`` ``confidence`` (issue 9, items 5–7).

``plausible`` asks whether the foot is one a human could have (:mod:`footdesign.plausibility`);
this asks whether the keypoints fix it to the accuracy issue 9 sets for the fit (item 5: heel
and toe ends within 4 mm, the profile within 2 mm). Three levels, each with its reasons:

- ``"good"``: every stated 1-SD uncertainty is within those targets, on enough stances;
- ``"uncertain"``: the foot is plausible, but an end's or the profile's 1-SD uncertainty is
  above its target, too few stances make the bootstrap's SDs themselves unsure, one side has a
  single stance, a measure is out of its human range within its uncertainty (near a limit,
  :func:`footdesign.plausibility_measures.check_range`), or the input is suspect in a way that
  bends the foot's geometry (non-square pixels); each reason names the quantity, its value and
  its bound;
- ``"poor"``: the foot is implausible, or the data cannot place it even within the human range:
  the 2-SD interval of its length (or of its height h(γ)) is wider than the human range of
  foot lengths (ankle heights) itself, 0.153 L (0.071 L), so that the data cannot tell a short
  foot from a long one. The input's suspect notes follow the poor reasons too (they may be
  the cause).

An end's 1-SD uncertainty adds in quadrature what each measure says about it: the stance
bootstrap's SD, raised to the least SD the keypoints' own noise allows when it is below it
(:func:`footdesign.plausibility_noise.end_noise_floor_m`: the trajectory stage has fitted one
rolling foot to each leg's stances, so the stance paths agree with one another more than the
keypoints do, and a bootstrap over them can state an end to 1 mm from keypoints 10 mm apart —
fuzz draw 2012, "good" with a foot 25 % short); the part of the length beyond the foot
angles every stance reaches between its first and last samples
(:func:`footdesign.plausibility_ends.inner_range_rad`; one sample per stance places it, and a
bootstrap over stances resamples those same samples, so it is counted whole); and half the
pivot/arc ambiguity (its reach bounds arcs within twice the path noise,
:func:`footdesign.plausibility_ends.end_ambiguity_m`: half is the 1-SD equivalent); and what
the left and right feet, fitted apart, disagree by at the end beyond their own noise, halved
(:meth:`EndEvidence.side_sd_m`). That last is an error each leg's stances share: the
trajectory stage fits one rolling foot per leg (`keypoints.trajectory.rigid_rolling`) on that
leg's own floor and perspective, so a bias of a leg's ankle-height path is in all of its
stances and the bootstrap cannot see it; an ankle height off by 2–3 mm over 10° of foot angle
moves the contact x = h sin γ + h′ cos γ by 10–40 mm (``no_heel`` seed 1: the legs' heels
31 mm apart, the foot's 36 mm off, stated within 4 mm). Two independent per-leg errors of SD σ
differ by SD σ√2 and their mean, the foot, is off by σ/√2: half the difference (its
statistical part removed) is the foot's 1-SD share of them; it makes an end uncertain, not
the foot poor (:func:`_poor_lines`). What both legs share (the method's own bias) stays unseen.
None of the bounds comes from a test sequence: 4 mm and 2 mm are the issue's targets, the
stance count is a χ² argument (:data:`MIN_STANCES`), the poor bounds the human references'.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

#: The levels of ``confidence``, best first.
LEVELS = ("good", "uncertain", "poor")

#: Fewest stances whose bootstrap SD is trusted: an SD estimated from S resamples' spread
#: has S − 1 degrees of freedom, and P(χ²ₖ < k/4) — the estimate below half the true SD —
#: is 14 % at k = 3 and 9 % at k = 4: from 5 stances it is within a factor 2 at 90 %.
MIN_STANCES = 5


@dataclass(frozen=True, kw_only=True)
class Confidence:
    """The level and why (``fit.json`` ``confidence``, ``confidence_reasons``).

    Attributes
    ----------
    level : str
        One of :data:`LEVELS`.
    reasons : tuple of str
        One line per reason for a level below ``"good"`` (quantity, value, bound).
    """

    level: str
    reasons: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        """Check the level."""
        if self.level not in LEVELS:
            raise ValueError(f"Confidence: level {self.level!r} is not one of {LEVELS}")


@dataclass(frozen=True, kw_only=True)
class EndEvidence:
    """What places one end of the foot (m; NaN: that measure is missing).

    Attributes
    ----------
    name : str
        ``"heel"`` or ``"toe"``.
    bootstrap_sd_m : float
        The stance bootstrap's SD of the end point.
    extrapolated_m : float
        x extent of the contact points beyond the foot angles every stance reaches inside
        its first and last samples.
    ambiguity_m : float
        How much further out an arc that rolls the ankle like the end's pivot puts the end.
    noise_floor_m : float
        The least SD of the end the keypoints' own noise allows
        (:func:`footdesign.plausibility_noise.end_noise_floor_m`; NaN: the noise unknown).
    side_gap_m : float
        Left foot's minus right foot's contact x at the end of the foot angles both reach,
        each side fitted alone (NaN: not compared).
    side_noise_factor : float
        The gap's statistical SD over :meth:`statistical_sd_m`, √(S (1/S_L + 1/S_R)) for S
        stances, S_L left and S_R right ones (:func:`side_noise_factor`; NaN: not compared).
    """

    name: str
    bootstrap_sd_m: float
    extrapolated_m: float
    ambiguity_m: float
    noise_floor_m: float = math.nan
    side_gap_m: float = math.nan
    side_noise_factor: float = math.nan

    def statistical_sd_m(self) -> float:
        """Return the bootstrap SD, raised to the keypoint-noise floor when below it (m).

        Both estimate the end's error from the stances' noise; the bootstrap sees only what
        the stance paths still differ by after the trajectory stage's shared foot, the floor
        what the keypoints themselves allow, so the larger holds (NaN: no bootstrap).
        """
        if not math.isfinite(self.bootstrap_sd_m):
            return math.nan
        return max(self.bootstrap_sd_m, _or_zero(self.noise_floor_m))

    def floor_rules(self) -> bool:
        """Whether the keypoint-noise floor, not the bootstrap, sets :meth:`statistical_sd_m`."""
        return math.isfinite(self.noise_floor_m) and self.noise_floor_m > self.bootstrap_sd_m

    def side_sd_m(self) -> float:
        """Return the end's 1-SD error that each leg's stances share: ½ √(D² − (k stat)²) (m).

        D is :attr:`side_gap_m`, k :attr:`side_noise_factor`, stat :meth:`statistical_sd_m`
        (k stat: what the two sides' own noise makes D; 0 when D is within it, NaN when the
        sides were not compared). See the module notes.
        """
        if not (math.isfinite(self.side_gap_m) and math.isfinite(self.side_noise_factor)):
            return math.nan
        noise = _or_zero(self.statistical_sd_m()) * self.side_noise_factor
        return 0.5 * math.sqrt(max(self.side_gap_m**2 - noise**2, 0.0))

    def sd_m(self, *, shared: bool = True) -> float:
        """Return the end's 1-SD uncertainty: √(stat² + side² + extrapolated² + (ambiguity / 2)²).

        In m; stat is :meth:`statistical_sd_m`, side :meth:`side_sd_m` (left out when not
        ``shared``); NaN when the bootstrap SD is missing (a missing side gap, extrapolation,
        ambiguity or floor counts 0).
        """
        side = _or_zero(self.side_sd_m()) if shared else 0.0
        parts = (self.statistical_sd_m(), side, _or_zero(self.extrapolated_m),
                 0.5 * _or_zero(self.ambiguity_m))
        return math.sqrt(sum(p * p for p in parts))

    def describe(self) -> str:
        """Return the parts of :meth:`sd_m` in mm."""
        stat = (f"keypoint-noise floor {_mm(self.noise_floor_m)} (the stance bootstrap's "
                f"{_mm(self.bootstrap_sd_m)} is below what the keypoints allow)"
                if self.floor_rules() else f"bootstrap {_mm(self.bootstrap_sd_m)}")
        side = (f", left–right {_mm(self.side_sd_m())} (the feet fitted apart "
                f"{_mm(abs(self.side_gap_m))} apart)" if self.side_sd_m() > 0.0 else "")
        return (f"{stat}{side}, extrapolated {_mm(_or_zero(self.extrapolated_m))}, pivot/arc "
                f"{_mm(0.5 * _or_zero(self.ambiguity_m))}")


@dataclass(frozen=True, kw_only=True)
class ConfidenceInputs:
    """What :func:`judge_confidence` weighs.

    Attributes
    ----------
    failed_checks : tuple of str
        The plausibility check's failed lines (empty: plausible).
    ends : (EndEvidence, EndEvidence)
        Heel and toe.
    profile_sd_max_m : float
        Largest bootstrap SD of h(γ) over the measured foot angles (m; NaN: no bootstrap).
    legs : tuple of str
        Each stance's leg (``"L"``/``"R"``; ``"?"`` unknown; empty: the stances unknown,
        not counted).
    data_notes : tuple of str
        Statements about the input that bend the foot's geometry (non-square pixels).
    near_limits : tuple of str
        Measures out of their human range within their uncertainty (plausible, but the data
        cannot say on which side of the limit the foot is,
        :func:`footdesign.plausibility_measures.check_range`): each a reason for
        ``"uncertain"``.
    """

    failed_checks: tuple[str, ...]
    ends: tuple[EndEvidence, EndEvidence]
    profile_sd_max_m: float
    legs: tuple[str, ...]
    data_notes: tuple[str, ...] = ()
    near_limits: tuple[str, ...] = ()


def judge_confidence(inputs: ConfidenceInputs, *, end_sd_max_m: float,
                     profile_sd_max_m: float, poor_length_sd_m: float,
                     poor_profile_sd_m: float) -> Confidence:
    """Return the level and its reasons (see the module notes; bounds in m, 1 SD)."""
    poor = [f"implausible: {line}" for line in inputs.failed_checks]
    poor += _poor_lines(inputs, poor_length_sd_m, poor_profile_sd_m)
    inputs_said = [f"input: {note}" for note in inputs.data_notes]
    if poor:  # the input's notes too: they may be the cause (non-square pixels)
        return Confidence(level="poor", reasons=(*poor, *inputs_said))
    lines = _stance_lines(inputs.legs)
    if any(not math.isfinite(e.bootstrap_sd_m) for e in inputs.ends):
        lines.append("no stance bootstrap (fewer than 2 stances): the foot's uncertainty is "
                     "unknown")
    lines += [f"{e.name} end ±{_mm(e.sd_m())} (1 SD: {e.describe()}) is more than "
              f"{_mm(end_sd_max_m)}" for e in inputs.ends
              if math.isfinite(e.sd_m()) and e.sd_m() > end_sd_max_m]
    if math.isfinite(inputs.profile_sd_max_m) and inputs.profile_sd_max_m > profile_sd_max_m:
        lines.append(f"profile ±{_mm(inputs.profile_sd_max_m)} (1 SD, largest over the "
                     f"measured foot angles) is more than {_mm(profile_sd_max_m)}")
    lines += [*inputs.near_limits, *inputs_said]
    return Confidence(level="uncertain" if lines else "good", reasons=tuple(lines))


def _poor_lines(inputs: ConfidenceInputs, length_sd_m: float, profile_sd_m: float) -> list[str]:
    """Return the lines saying the data cannot place the foot within the human range.

    The ends' SDs without their left–right share: one difference (one degree of freedom)
    may say an end is not pinned to 4 mm, but is too unsure an SD to call the foot unplaceable
    (P(χ²₁ > 4) = 4.6 %: it is over twice the true SD that often; ``mediapipe_no_small_toe``
    seed 1: heels 80 mm apart, the foot's 11 mm off).
    """
    heel, toe = (e.sd_m(shared=False) for e in inputs.ends)
    length = math.hypot(heel, toe)
    lines = []
    if math.isfinite(length) and length > length_sd_m:
        lines.append(f"foot length ±{_mm(length)} (1 SD, heel ±{_mm(heel)} and toe "
                     f"±{_mm(toe)}): its 2-SD interval is wider than the human range "
                     f"({_mm(4.0 * length_sd_m)})")
    if math.isfinite(inputs.profile_sd_max_m) and inputs.profile_sd_max_m > profile_sd_m:
        lines.append(f"profile ±{_mm(inputs.profile_sd_max_m)} (1 SD): its 2-SD interval is "
                     f"wider than the human range of ankle heights ({_mm(4.0 * profile_sd_m)})")
    return lines


def _stance_lines(legs: Sequence[str]) -> list[str]:
    """Return the lines for too few stances, or a side with fewer than two."""
    count = len(legs)
    lines = []
    if 0 < count < MIN_STANCES:
        lines.append(f"{count} stances (fewer than {MIN_STANCES}): the bootstrap's SDs may be "
                     "under half the true ones (χ², 90 %)")
    if not {"L", "R"} & set(legs):
        return lines  # sides unknown: nothing to compare
    for leg, side in (("L", "left"), ("R", "right")):
        n = legs.count(leg)
        if n < 2:
            lines.append(f"{n} {side} stance{'' if n == 1 else 's'} (fewer than 2): the "
                         "left–right check rests on " + ("it alone" if n else "nothing"))
    return lines


def side_noise_factor(legs: Sequence[str]) -> float:
    """Return √(S (1/S_L + 1/S_R)): the L−R gap's noise SD over the foot's (NaN: a side empty).

    A side fitted from S_side of the S stances has its end's statistical SD scaled by
    √(S / S_side) (the bootstrap's, as the left–right check scales it); the two add in
    quadrature in their difference.
    """
    left, right = legs.count("L"), legs.count("R")
    if not left or not right:
        return math.nan
    return math.sqrt(len(legs) * (1.0 / left + 1.0 / right))


def _or_zero(value: float) -> float:
    """Return 0 for NaN (a measure that does not apply)."""
    return value if math.isfinite(value) else 0.0


def _mm(value_m: float) -> str:
    """Format a length in mm, one decimal below 10 mm."""
    mm = value_m * 1e3
    return f"{mm:.1f} mm" if abs(mm) < 10.0 else f"{mm:.0f} mm"
