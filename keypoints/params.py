"""Parameter dataclasses of reading, cleaning, low-pass and trajectories (frozen, kw-only).

Field names are the keys of the pipeline's TOML tables. Filter settings are in Hz and seconds,
never in samples, so they mean the same at any frame rate.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, Self

from keypoints.errors import ParameterError

#: A leg (thigh + shank) this long, in metres, or the length is a slip of units (cm, mm, feet
#: given as metres): a toddler's is ≈ 0.25 m, the tallest adults' ≈ 1.3 m, walking robots 0.2–2 m.
LEG_RANGE_M = (0.2, 3.0)


def _positive(owner: object, *names: str) -> None:
    """Raise `ParameterError` unless each named field is None or > 0."""
    for name in names:
        value = getattr(owner, name)
        if value is not None and not value > 0:
            raise ParameterError(f"{type(owner).__name__}.{name} must be > 0, got {value!r}")


class _FromDict:
    """Mixin: build from a mapping (e.g. a TOML table), rejecting unknown keys."""

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> Self:
        """Construct from a mapping; `ParameterError` names any unknown key."""
        known = {f.name for f in fields(cls)}  # type: ignore[arg-type]
        unknown = sorted(set(values) - known)
        if unknown:
            raise ParameterError(f"{cls.__name__}: unknown key(s) {', '.join(unknown)}")
        return cls(**values)


@dataclass(frozen=True, kw_only=True)
class ReadParams(_FromDict):
    """How to read the input: an OpenPose folder or a 3-D marker file (`read_input`).

    Parameters
    ----------
    fps : float or None
        Frame rate in Hz; None: from the video if one is given, else 30 with a warning (a 3-D
        marker file carries its own rate, which an explicit value overrides).
    layout : str or None
        Force a 2-D layout (``BODY_25``, ``COCO_18``, ``BODY_25B``, ``HALPE_26``,
        ``COCO_17``, ``COCO_133``); None: detect.
    min_confidence : float
        Keypoints with a lower confidence become NaN at read time.
    strict : bool
        Make an unreadable or malformed frame file fatal instead of skipping it with a warning.
    max_coordinate_px : float
        A coordinate beyond ±this is absurd (larger than any image): counted, made missing.
    max_offset_ratio : float
        A keypoint farther than this many typical keypoint distances from its person's median
        keypoint is absurd (`keypoints.reading.suspect`).
    markers : str or None
        3-D marker files only: ``"RHeel=RCAL, LHeel=LCAL, ..."``, keypoint names (``RHip``,
        ``RKnee``, ``RAnkle``, ``RHeel``, ``RBigToe``, ``RSmallToe`` and the ``L`` ones) mapped
        to the file's marker labels; overrides the default map for the keypoints named.
    """

    fps: float | None = None
    layout: str | None = None
    min_confidence: float = 0.1
    strict: bool = False
    max_coordinate_px: float = 1e6
    max_offset_ratio: float = 8.0
    markers: str | None = None

    def __post_init__(self) -> None:
        _positive(self, "fps", "max_coordinate_px", "max_offset_ratio")
        if not 0.0 <= self.min_confidence < 1.0:
            raise ParameterError(f"ReadParams.min_confidence must be in [0, 1), got "
                                 f"{self.min_confidence!r}")


@dataclass(frozen=True, kw_only=True)
class CleanParams(_FromDict):
    """Tracking, walker selection, swap correction, outliers and gaps (stage ``keypoints``).

    Parameters
    ----------
    gate_heights : float
        Assignment gate: a detection farther than this many person heights from a track's
        predicted centre cannot join it.
    max_lost_s : float
        A track not seen for longer than this is closed.
    merge_gap_s : float
        The walker's fragments separated by up to this long a loss are joined.
    min_travel_heights : float
        The walker must travel at least this many of its heights along the image x axis.
    swap_prior : float
        Cost of declaring one frame's leg labels swapped, nats (−ln of its prior probability;
        the prediction costs are in units of the sequence's own residual scale,
        `keypoints.tracking.swaps.residual_scale_px2`, so the decision is the same at any
        picture size): a tie-breaker toward the labels as read.
    partial_swap_prior : float
        Cost of a frame with only the lower (or upper) legs swapped, nats (4: a prior
        probability of 2 % per frame). On the shared real clip (σ² = 27 px²) the 100 px² it
        replaces is 3.7 nats; converted from measurements with px² priors, the clip at ×2
        keeps its stances from 2.6 nats up, the stress case ``close`` (σ² = 52–58 px²) its
        foot up to 6.8.
    hampel_window_s : float
        Total width of the Hampel window.
    hampel_sigmas : float
        Outlier threshold in robust standard deviations (1.4826 MAD).
    max_gap_s : float
        Gaps up to this long are interpolated; longer ones split the sequence.
    max_held_s : float
        Runs of held keypoints (a lost point repeated at its last value, removed by
        `keypoints.tracking.held`) up to this long are interpolated too (OpenPose holds a lost
        point 2–5 frames: 0.17 s at 30 fps).
    pixel_aspect : float or None
        Width over height of the picture's pixels as the keypoints have them (x measured = a ×
        x true; 4/3: a 4:3 picture shown 16:9); None: estimated from the walker's thigh and
        shank lengths (`keypoints.aspect`) and, when significant, x divided by it (with
        ``correct_aspect``, the default) or only warned of; 1: never estimated nor corrected.
    correct_aspect : bool
        Divide x by a significant estimated aspect (default). Left as read, 4:3 pixels shown
        16:9 put the stance ankle heights 25–39 mm off (8 of 8 such randomised walkers, each
        found significant; 0 of 51 others); corrected, 2.8–11.7 mm. The estimate also reads
        pose-dependent errors of real keypoints (1.22 ± 0.065 on the shared real clip, whose
        pixels are square): there it is not significant, and nothing is corrected. False:
        warn only.
    aspect_tolerance : float
        An estimated aspect is acted on only when a ± ``aspect_sigmas`` SE lies wholly beyond
        1 ± this (relative): real non-square pixels are 6.7 % off or more (16:15, 10:11, 4:3),
        a camera yawed 14° squeezes the walker's plane by 3 %.
    aspect_sigmas : float
        Standard errors the estimate must clear beyond the tolerance.
    """

    gate_heights: float = 0.5
    max_lost_s: float = 0.5
    merge_gap_s: float = 2.0
    min_travel_heights: float = 0.25
    swap_prior: float = 0.05
    partial_swap_prior: float = 4.0
    hampel_window_s: float = 0.2
    hampel_sigmas: float = 3.0
    max_gap_s: float = 0.12
    max_held_s: float = 0.2
    pixel_aspect: float | None = None
    aspect_tolerance: float = 0.03
    aspect_sigmas: float = 4.0
    correct_aspect: bool = True

    def __post_init__(self) -> None:
        _positive(self, "gate_heights", "max_lost_s", "merge_gap_s", "min_travel_heights",
                  "swap_prior", "partial_swap_prior", "hampel_window_s",
                  "hampel_sigmas", "max_gap_s", "max_held_s", "pixel_aspect",
                  "aspect_tolerance", "aspect_sigmas")


@dataclass(frozen=True, kw_only=True)
class FilterParams(_FromDict):
    """Zero-phase low-pass of the walker's track (`smooth_tracks`, stage ``trajectory``).

    Parameters
    ----------
    filter : str
        ``"butterworth"`` (zero-phase, `scipy.signal.sosfiltfilt`) or ``"savgol"``.
    cutoff_hz : float
        Butterworth cut-off frequency; must be below half the track's sampling rate.
    order : int
        Butterworth order.
    savgol_window_s : float
        Savitzky–Golay window width.
    savgol_polyorder : int
        Savitzky–Golay polynomial order.
    """

    filter: str = "butterworth"
    cutoff_hz: float = 6.0
    order: int = 4
    savgol_window_s: float = 0.25
    savgol_polyorder: int = 3

    def __post_init__(self) -> None:
        _positive(self, "cutoff_hz", "order", "savgol_window_s")
        if self.filter not in ("butterworth", "savgol"):
            raise ParameterError(f"FilterParams.filter must be 'butterworth' or 'savgol', got "
                                 f"{self.filter!r}")

    def describe(self) -> str:
        """Describe the filter and its settings in one line (``TrackInfo.filter``)."""
        if self.filter == "butterworth":
            return f"butterworth {self.cutoff_hz:g} Hz order {self.order}"
        return f"savgol {self.savgol_window_s:g} s order {self.savgol_polyorder}"


@dataclass(frozen=True, kw_only=True)
class TrajectoryParams(_FromDict):
    """Ground frame, scale and stance detection (stage ``trajectory``).

    Parameters
    ----------
    robot_leg_length_m : float
        Default scale: each stance's thigh + shank length maps to this (Table I L_nat).
    subject_leg_length_m : float or None
        The subject's real leg length (thigh + shank); overrides the robot's. Both within
        `LEG_RANGE_M` (0.2–3 m: another value is a slip of units).
    px_per_m : float or None
        An explicit scale; overrides both leg lengths.
    scale_per_leg : bool
        Scale (and ground offset) each leg on its own: the legs are at different depths.
    ground_bend : bool
        Let the ground line bend (a wide-angle lens, a curving walk) where the contact points
        show it beyond their scatter (`keypoints.trajectory.ground`).
    still_speed_ratio : float
        Ground fit: a foot keypoint is still when its speed is below this fraction of the
        walker's median hip speed.
    contact_height_m : float
        A foot is on the ground when its lowest contact keypoint is below this height.
    contact_speed_m_s : float
        ... and that keypoint's horizontal speed is below this (or the lower
        ``contact_speed_fraction`` bound), or below
    contact_speed_sigmas : float
        ... this many standard deviations of the speed noise (from the ankles' jitter),
        whichever is larger (real keypoints jitter by centimetres).
    contact_speed_fraction : float or None
        ... where this fraction of the walker's speed (the median of the pelvis's travel
        over 0.5 s, m/s) is lower, it replaces ``contact_speed_m_s``: a slow walker's feet
        land and lift off slower (at 0.6 m/s, 0.3 m/s is half the walk and put toe-offs 1–2
        frames late; 0.26 leaves walks from 1.15 m/s up as they were). None: never.
    bridge_height_m : float
        Between two contacts, a foot that stays this low and that slow is still on the ground
        (rocker-like soles: mid-stance heel and toe both a few cm up).
    min_stance_s : float
        Shorter contact runs are discarded.
    min_walk_speed_legs : float
        A stance is walking when the hip moves at least this many leg lengths per second
        (slower: standing; see `keypoints.trajectory.heading`).
    min_stride_legs : float
        ... and the same foot's neighbouring footfalls, where seen, lie at least this many leg
        lengths away (closer: a shuffle, not a step).
    n_phase : int
        Samples of the mean trajectory on stance phase 0..1.
    ankle_height_m : float
        Only for layouts without foot keypoints (COCO_18): the ground line then runs through
        the stance ankles, and this height is added to put y = 0 on the floor.
    footfall_ground_sigmas : float
        A footfall's own floor (the median of its lowest contact keypoint) replaces the leg's
        ground line when it departs from it by more than this many standard errors (a curved
        path or a changing depth; `keypoints.trajectory.local_ground`).
    nonrigid_sigmas : float
        A stance sample of the ankle, heel or big toe whose distances to both others depart
        from their stance medians by more than this many robust SDs (one rigid foot keeps them)
        is dropped (`keypoints.trajectory.rigid_consistency`) ...
    nonrigid_floor_m : float
        ... and by more than this distance.
    unplanted_sigmas : float
        A stance sample whose lowest contact keypoint stands above the footfall's floor, or
        whose ankle lies off the forward-only path, by more than this many noise SDs is not on
        the planted foot (labels on the passing swing foot) and its foot keypoints are dropped
        (`keypoints.trajectory.planted`) ...
    unplanted_floor_m : float
        ... and by more than this distance.
    """

    robot_leg_length_m: float = 0.98
    subject_leg_length_m: float | None = None
    px_per_m: float | None = None
    scale_per_leg: bool = True
    ground_bend: bool = True
    still_speed_ratio: float = 0.15
    contact_height_m: float = 0.02
    contact_speed_m_s: float = 0.3
    contact_speed_sigmas: float = 3.0
    contact_speed_fraction: float | None = 0.26
    bridge_height_m: float = 0.08
    min_stance_s: float = 0.2
    min_walk_speed_legs: float = 0.25
    min_stride_legs: float = 0.6
    n_phase: int = 101
    ankle_height_m: float = 0.08
    footfall_ground_sigmas: float = 3.0
    nonrigid_sigmas: float = 4.0
    nonrigid_floor_m: float = 0.01
    unplanted_sigmas: float = 4.0
    unplanted_floor_m: float = 0.02

    def __post_init__(self) -> None:
        _positive(self, "robot_leg_length_m", "subject_leg_length_m", "px_per_m",
                  "still_speed_ratio", "contact_height_m", "contact_speed_m_s",
                  "contact_speed_sigmas", "contact_speed_fraction",
                  "bridge_height_m", "min_stance_s", "min_walk_speed_legs", "min_stride_legs",
                  "footfall_ground_sigmas", "nonrigid_sigmas", "nonrigid_floor_m",
                  "unplanted_sigmas", "unplanted_floor_m")
        for name in ("robot_leg_length_m", "subject_leg_length_m"):
            value = getattr(self, name)
            if value is not None and not LEG_RANGE_M[0] <= value <= LEG_RANGE_M[1]:
                raise ParameterError(f"TrajectoryParams.{name} must be a leg's thigh + shank, "
                                     f"{LEG_RANGE_M[0]}–{LEG_RANGE_M[1]} m, got {value!r}")
        if self.n_phase < 2:
            raise ParameterError(f"TrajectoryParams.n_phase must be >= 2, got {self.n_phase}")
