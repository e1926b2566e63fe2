"""What a synthetic sequence is made of: the walker, the camera, the conditions (`SequenceSpec`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from keypoints.errors import ParameterError
from keypoints.synthetic.camera import CameraSpec
from keypoints.synthetic.gait import GaitSpec, Motion
from keypoints.synthetic.rolling import circle_profile
from keypoints.synthetic.warp import Warp

_LEG_DEPTH_M = 0.09


@dataclass(frozen=True, kw_only=True)
class SequenceSpec:
    """What to generate.

    Parameters
    ----------
    duration_s, fps : float
        Length and frame rate (a warp with segments sets its own length).
    direction : int
        +1 walks left → right in the image, −1 right → left.
    foot : footdesign.FootProfile, ndarray (n, 2) or None
        The foot, or its profile points in CS-2 heel → toe (dense); None: a 0.1 m circle
        centred on the ankle.
    leg_length_m, theta_start_rad, step_s : float
        The gait (`GaitSpec`).
    motion : Motion
        Knees, double support, impact (`Motion.human()` for a person).
    warp : Warp
        Standing and backward segments, variable speed.
    camera : CameraSpec
    leg_depth_m : float
        Each leg's lateral offset from the walking line (the near leg at +, the far at −).
    noise_px : float
        SD of the jitter on every coordinate.
    foot_noise_factor, noise_tail_dof : float
        The jitter on the foot points is this much larger; Student t tails (None: Gaussian).
    dropout : float
        Probability that a walker keypoint is missing (written ``0, 0, 0``).
    frame_dropout : float
        Probability that the walker is missing from a frame.
    swap_rate : float
        Probability per frame that a run of 1–3 frames with swapped leg labels starts.
    lower_swaps : float
        Fraction of those runs that swap only the feet (ankle, heel, toes).
    swaps_at_crossing : bool
        Start swap runs only where the legs cross (mid-swing), as side views do.
    stick_m : float
        At each crossing of the ankles, the stance foot's labels (ankle, heel, toes) sit on the
        passing swing foot while the ankles are this close along the walk, then glide back over
        3 frames (`keypoints.synthetic.sticking`, as MediaPipe on the shared real clip); 0: never.
    bystander : bool
        Add a person standing near the path.
    clip_to_image : bool
        Keypoints outside the picture are missing (as a pose estimator gives them).
    shake_px, drift_px : float
        Camera shake: every keypoint of every person moves by one per-frame global jitter of
        this SD plus a slow drift of this peak (`keypoints.synthetic.recording`).
    foot_confidence : (float, float) or None
        The heel and toe points' confidence range (blurred feet: 0.1–0.4); None: 0.5–0.95 as
        every point.
    frame_step : int
        Write every ``frame_step``-th frame only (OpenPose ``--frame_step``: the file index
        jumps, the clock stays the video's).
    treadmill_m_s : float
        The ground moves backward at this speed (walking on a belt, or in place): the stance
        feet slide backward in the picture, so no rolling foot explains the ankle paths (a
        deliberately wrong input; the truth stays in the belt's frame).
    absent_points : tuple of str
        Keypoints (without the side letter, e.g. ``"SmallToe"``, ``"Heel"``) that the pose
        estimator does not give (MediaPipe converted to BODY_25 has no small toe): written
        ``0, 0, 0`` on every person.
    quantise_px : float
        Coordinates written rounded to multiples of this (a low-resolution video whose
        keypoints come on its coarse pixel grid); 0: not rounded.
    second_walker, crosser : bool
        Another person walking the same way farther from the camera, overtaking the walker,
        or the other way nearer to the camera, hiding the walker's legs for a dozen frames at
        mid-recording (`keypoints.synthetic.passers`).
    gap_frames : (int, int)
        (first frame, count): a run of frame files not written (absent files); (0, 0): none.
    name_digits : int
        The frame index in the file names is zero-padded to this many digits (OpenPose: 12);
        0: not padded (``synthetic_7_keypoints.json``).
    foot_keypoint_offsets_m : ((float, float),) * 3 or None
        Where the heel, big toe and small toe keypoints sit in the foot (`GaitSpec`;
        `foot.DETECTOR_OFFSETS_M`: where real detectors put them); None: the default.
    keypoint_scale : int
        OpenPose ``--keypoint_scale``: 0 pixels, 3 x and y in [0, 1] (divided by the picture's
        width and height), 4 in [−1, 1]; written with 6 significant digits.
    repeat_frames : int
        Each picture shown this many times (a 15 fps clip up-sampled to 30 fps: 2).
    duplicate_rate : float
        Probability that a frame repeats the previous picture, its own moment lost
        (`keypoints.synthetic.frames`).
    ghost_frames : (int, int)
        At each crossing of the ankles the far leg's labels lie on the near leg for a run of
        this many frames (shortest, longest; `sticking.ghost_far_leg`); (0, 0): never.
    pan_follow : float
        A handheld camera turning to follow the hip (`keypoints.synthetic.panning`): the
        fraction of the angle it follows (1: the hip stays centred); 0: a still camera.
    ramp_rad : float
        The ground rises this much toward +X in the world (a ramp), the walker's trunk upright
        (`body.on_ramp`); the truth is in the ramp's frame.
    noise_corr_s : float
        Correlation time of the walker's jitter (s; AR(1) per keypoint and axis,
        `keypoints.synthetic.habits`: a detector's error persists over frames); 0: white.
    hold_rate, hold_frames : float, (int, int)
        Probability per frame and keypoint that the walker's point is lost and held at its
        last value (OpenPose's tracking) for a run of ``hold_frames`` (shortest, longest).
    far_leg_confidence : (float, float) or None
        The far leg's points (knee to toes) get a confidence in this range over each of its
        stances, their coordinates unchanged (a detector unsure of the occluded leg).
    renamed : bool
        The files numbered as a user renaming unpadded names sorted as text would
        (`habits.lexicographic_names`): the file index no longer follows time.
    frame_time_jitter : float
        Variable frame timing (a phone's VFR): each frame taken at (i + u) / fps, u uniform
        in ± this many frames (`keypoints.synthetic.phone`); the files stay one per frame.
    rolling_shutter_s : float
        The sensor reads its rows top to bottom over this time (a phone: 0.02–0.033 s).
    zoom : float
        The picture scales about its centre by 1 + zoom · t / T over the clip (pinch zoom).
    layout : str
        Keypoint layout written.
    seed : int
        Random seed (noise, dropouts, swaps, people order).
    """

    duration_s: float = 3.6
    fps: float = 30.0
    direction: int = 1
    foot: Any = None
    leg_length_m: float = 0.98
    theta_start_rad: float = -0.3
    step_s: float = 0.6
    motion: Motion = Motion()
    warp: Warp = Warp()
    camera: CameraSpec = field(default_factory=CameraSpec)
    leg_depth_m: float = _LEG_DEPTH_M
    noise_px: float = 1.5
    foot_noise_factor: float = 1.0
    noise_tail_dof: float | None = None
    dropout: float = 0.02
    frame_dropout: float = 0.01
    swap_rate: float = 0.03
    lower_swaps: float = 0.0
    swaps_at_crossing: bool = False
    stick_m: float = 0.0
    bystander: bool = True
    clip_to_image: bool = False
    shake_px: float = 0.0
    drift_px: float = 0.0
    foot_confidence: tuple[float, float] | None = None
    frame_step: int = 1
    treadmill_m_s: float = 0.0
    absent_points: tuple[str, ...] = ()
    quantise_px: float = 0.0
    second_walker: bool = False
    crosser: bool = False
    gap_frames: tuple[int, int] = (0, 0)
    name_digits: int = 12
    foot_keypoint_offsets_m: tuple[tuple[float, float], ...] | None = None
    keypoint_scale: int = 0
    repeat_frames: int = 1
    duplicate_rate: float = 0.0
    ghost_frames: tuple[int, int] = (0, 0)
    pan_follow: float = 0.0
    ramp_rad: float = 0.0
    noise_corr_s: float = 0.0
    hold_rate: float = 0.0
    hold_frames: tuple[int, int] = (2, 5)
    far_leg_confidence: tuple[float, float] | None = None
    renamed: bool = False
    frame_time_jitter: float = 0.0
    rolling_shutter_s: float = 0.0
    zoom: float = 0.0
    layout: str = "BODY_25"
    seed: int = 0

    def __post_init__(self) -> None:
        """Check the recording's parameters."""
        if self.frame_step < 1:
            raise ParameterError(f"SequenceSpec.frame_step must be >= 1, got {self.frame_step}")
        if self.quantise_px < 0 or min(self.gap_frames) < 0 or self.name_digits < 0:
            raise ParameterError("SequenceSpec: quantise_px, gap_frames and name_digits "
                                 "must be >= 0")
        if self.keypoint_scale not in (0, 3, 4) or self.repeat_frames < 1:
            raise ParameterError("SequenceSpec: keypoint_scale must be 0, 3 or 4 and "
                                 "repeat_frames >= 1")
        for name in ("foot_confidence", "far_leg_confidence"):
            lo, hi = getattr(self, name) or (0.5, 0.95)
            if not 0 < lo <= hi <= 1:
                raise ParameterError(f"SequenceSpec.{name} must be (lo, hi), 0 < lo <= hi <= 1")
        if self.noise_corr_s < 0 or self.hold_rate < 0 or not 1 <= self.hold_frames[0] <= \
                self.hold_frames[1]:
            raise ParameterError("SequenceSpec: noise_corr_s and hold_rate must be >= 0, "
                                 "hold_frames (shortest, longest) >= 1")
        if not 0 <= self.frame_time_jitter < 0.5 or self.rolling_shutter_s < 0:
            raise ParameterError("SequenceSpec: frame_time_jitter must be in [0, 0.5) frames "
                                 "and rolling_shutter_s >= 0")

    def foot_used(self) -> Any:
        """Return the foot used (the default circle as points)."""
        return circle_profile(0.1) if self.foot is None else self.foot

    def gait_spec(self) -> GaitSpec:
        """Return the walker's `GaitSpec`."""
        return GaitSpec(foot=self.foot_used(), leg_length_m=self.leg_length_m,
                        theta_start_rad=self.theta_start_rad, step_s=self.step_s,
                        motion=self.motion, keypoint_offsets_m=self.foot_keypoint_offsets_m)

    def placed_segments(self) -> tuple[tuple[str, float], ...]:
        """Return the warp's segments as placed (`Warp.placed`), or one walk."""
        if not self.warp.segments:
            return (("walk", self.duration_s),)
        return self.warp.placed(self.duration_s, self._phase0(), self.step_s,
                                self.motion.double_support_s)

    def length_s(self) -> float:
        """Return the clip's length: ``duration_s``, or the placed segments' total."""
        return float(sum(d for _, d in self.placed_segments())) if self.warp.segments else \
            self.duration_s

    def _phase0(self) -> float:
        """Gait time of the first frame: before a heel strike, or mid double support (stand)."""
        if self.warp.segments and self.warp.segments[0][0] in ("stand", "turn"):
            return 0.5 * self.motion.double_support_s - self.step_s
        return -0.37 * self.step_s
