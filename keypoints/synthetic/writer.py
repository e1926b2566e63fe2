"""Write a synthetic sequence as OpenPose JSON files, with ``truth.json`` beside them."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from keypoints.synthetic.camera import CameraSpec
from keypoints.synthetic.motion import Motion
from keypoints.synthetic.sequence import Sequence, SequenceSpec, generate

TRUTH_NAME = "truth.json"


def _person_json(points: np.ndarray, scaled: bool = False) -> str:
    """One OpenPose person object: pixels with 3 decimals, scaled ones with 6 digits."""
    values = ",".join(f"{v:.6g}" if scaled else f"{v:.3f}" for v in points.ravel())
    return ('{"person_id":[-1],"pose_keypoints_2d":[' + values + '],"face_keypoints_2d":[],'
            '"hand_left_keypoints_2d":[],"hand_right_keypoints_2d":[]}')


def scale_keypoints(points: np.ndarray, keypoint_scale: int,
                    image_size_px: tuple[int, int]) -> np.ndarray:
    """Scale pixel keypoints (..., 3) as OpenPose ``--keypoint_scale`` does; missing stay 0, 0, 0.

    0: pixels; 3: x / width, y / height in [0, 1]; 4: 2 x / width − 1, 2 y / height − 1.
    """
    if keypoint_scale == 0:
        return points
    out = points.astype(float)
    size = np.asarray(image_size_px, dtype=float)
    xy = out[..., :2] / size if keypoint_scale == 3 else 2.0 * out[..., :2] / size - 1.0
    out[..., :2] = np.where(out[..., 2:] > 0, xy, 0.0)
    return out


def write_openpose(sequence: Sequence, folder: Path | str, stem: str = "synthetic") -> Path:
    """Write ``<stem>_<12-digit frame>_keypoints.json`` files and ``truth.json``.

    The frame index is zero-padded to ``sequence.name_digits`` digits (OpenPose: 12; 0: not
    padded, as some converters write them).

    Parameters
    ----------
    sequence : Sequence
        From `generate`.
    folder : path
        Created if needed.
    stem : str
        The video name part of the file names.

    Returns
    -------
    Path
        The folder.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    digits, scaled = sequence.name_digits, sequence.keypoint_scale > 0
    indices = sequence.frame if sequence.file_index is None else sequence.file_index
    for index, people in zip(indices, sequence.people, strict=True):
        body = ",".join(_person_json(scale_keypoints(p, sequence.keypoint_scale,
                                                     sequence.image_size_px), scaled)
                        for p in people)
        text = '{"version":1.3,"people":[' + body + "]}"
        name = f"{stem}_{int(index):0{digits}d}_keypoints.json" if digits else \
            f"{stem}_{int(index)}_keypoints.json"
        (folder / name).write_text(text, encoding="utf-8")
    meta = {"fps": sequence.fps, "layout": sequence.layout, "frames": len(sequence.frame),
            **sequence.truth.to_json(sequence.fps)}
    (folder / TRUTH_NAME).write_text(json.dumps(meta, indent=1), encoding="utf-8")
    return folder


def example_spec(seed: int = 0) -> SequenceSpec:
    """Return the bundled example's specification: a person walking on a human-like foot.

    3.6 s at 30 fps (5 complete stances): the default human foot (`FootSpec`, paper Fig. 5),
    knee flexion and double support (`Motion.human`), camera yaw 5° and roll 1.5°, legs
    ±0.1 m off the walking line, 1.5 px heavy-tailed jitter (1.5× on the feet), swaps where
    the legs cross, dropouts and a bystander.
    """
    from keypoints.synthetic.cases import variant_foot

    return SequenceSpec(duration_s=3.6, fps=30.0, foot=variant_foot("human"), step_s=0.55,
                        motion=Motion.human(), leg_depth_m=0.1,
                        camera=CameraSpec(yaw_rad=np.radians(5.0), roll_rad=np.radians(1.5)),
                        noise_px=1.5, noise_tail_dof=3.0, foot_noise_factor=1.5,
                        swap_rate=0.2, lower_swaps=0.5, swaps_at_crossing=True, dropout=0.02,
                        frame_dropout=0.01, bystander=True, clip_to_image=True, seed=seed)


def write_example(folder: Path | str, seed: int = 0) -> Path:
    """Write the example sequence (deterministic for a seed) into ``folder``."""
    return write_openpose(generate(example_spec(seed)), folder, stem="example")
