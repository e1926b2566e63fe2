"""Real-data variants (issue 9, item 8): transformations of a real clip's OpenPose frames that
another real clip could present, where the right answer is known from the original.

Every transformation is a pure function on the frames as read (``Frames``: one frame index and
one parsed OpenPose JSON document per file, in time order) returning new frames; nothing of the
clip is copied into the repository. `read_frames` reads a folder, `write_frames` writes one
(``<stem>_<index:012d>_keypoints.json``, the OpenPose naming), and `VARIANTS` names each
variant with the frame rate to claim and what is expected of it.

Coordinates are BODY_25 pixels (x right, y down); a keypoint written ``0, 0, 0`` is missing
and is left missing by every geometric transformation.
"""

from __future__ import annotations

import copy
import json
import math
import tarfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

Frame = tuple[int, dict]
Frames = list[Frame]

# BODY_25's left/right pairs: shoulder, elbow, wrist, hip, knee, ankle, eye, ear, big toe,
# small toe, heel
BODY_25_PAIRS = ((2, 5), (3, 6), (4, 7), (9, 12), (10, 13), (11, 14), (15, 16), (17, 18),
                 (19, 22), (20, 23), (21, 24))
SUFFIX = "_keypoints.json"
#: The shared real clip (read from outside the repository, never copied into it).
REAL = Path(__file__).resolve().parents[2].parent / "shared" / "real"
CLIP = "sports2d_demo4"


def extract_clip(root: Path, archive: Path = REAL / f"{CLIP}_keypoints.tar.gz") -> Path:
    """Extract the clip's archive under `root`; its frame folder."""
    with tarfile.open(archive) as tar:
        tar.extractall(root, filter="data")
    return root / CLIP


def read_frames(folder: Path) -> Frames:
    """Every ``*_keypoints.json`` of `folder` with its frame index (the name's last number)."""
    frames = []
    for path in folder.glob(f"*{SUFFIX}"):
        index = int(path.name[: -len(SUFFIX)].rsplit("_", 1)[-1])
        frames.append((index, json.loads(path.read_text())))
    return sorted(frames, key=lambda f: f[0])


def write_frames(frames: Frames, folder: Path, stem: str = "variant") -> Path:
    """Write `frames` as one OpenPose JSON file per frame into `folder` (created)."""
    folder.mkdir(parents=True, exist_ok=True)
    for index, doc in frames:
        (folder / f"{stem}_{index:012d}{SUFFIX}").write_text(json.dumps(doc))
    return folder


def _map_people(frames: Frames, fn: Callable[[np.ndarray], np.ndarray]) -> Frames:
    """Apply `fn` to every person's (K, 3) pose array (missing points kept at 0, 0, 0)."""
    out = []
    for index, doc in frames:
        new = copy.deepcopy(doc)
        for person in new.get("people", []):
            flat = np.asarray(person["pose_keypoints_2d"], dtype=float)
            if flat.size % 3:
                continue
            points = flat.reshape(-1, 3)
            mapped = fn(points.copy())
            mapped[points[:, 2] <= 0] = 0.0
            person["pose_keypoints_2d"] = mapped.ravel().tolist()
        out.append((index, new))
    return out


def _affine(frames: Frames, matrix: np.ndarray, offset_px: np.ndarray) -> Frames:
    """``x' = matrix @ x + offset`` on every present keypoint."""
    def fn(points: np.ndarray) -> np.ndarray:
        points[:, :2] = points[:, :2] @ matrix.T + offset_px
        return points
    return _map_people(frames, fn)


def mirror(frames: Frames, *, width_px: float) -> Frames:
    """Mirror the image horizontally (``x -> width - x``): a walk in the other direction."""
    return _affine(frames, np.diag([-1.0, 1.0]), np.array([width_px, 0.0]))


def scale(frames: Frames, *, factor: float) -> Frames:
    """Scale every coordinate by `factor` (a camera of `factor` times the resolution)."""
    return _affine(frames, factor * np.eye(2), np.zeros(2))


def shift(frames: Frames, *, dx_px: float, dy_px: float) -> Frames:
    """Translate every keypoint by (dx, dy) px."""
    return _affine(frames, np.eye(2), np.array([dx_px, dy_px]))


def roll(frames: Frames, *, angle_rad: float, centre_px: tuple[float, float]) -> Frames:
    """Rotate the image by `angle_rad` about `centre_px` (a camera's roll)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    matrix = np.array([[c, -s], [s, c]])
    centre = np.asarray(centre_px, dtype=float)
    return _affine(frames, matrix, centre - matrix @ centre)


def scale_confidence(frames: Frames, *, factor: float) -> Frames:
    """Multiply every present keypoint's confidence by `factor` (another detector's scale)."""
    def fn(points: np.ndarray) -> np.ndarray:
        points[:, 2] *= factor
        return points
    return _map_people(frames, fn)


def swap_legs(frames: Frames) -> Frames:
    """Swap every left/right BODY_25 label in every frame."""
    def fn(points: np.ndarray) -> np.ndarray:
        for a, b in BODY_25_PAIRS:
            points[[a, b]] = points[[b, a]]
        return points
    return _map_people(frames, fn)


def renumber(frames: Frames) -> Frames:
    """Frame indices 0, 1, 2, ... in the given order."""
    return [(i, doc) for i, (_, doc) in enumerate(frames)]


def reverse_time(frames: Frames) -> Frames:
    """Play the clip backwards (renumbered from 0)."""
    return renumber(frames[::-1])


def subsample(frames: Frames, *, step: int) -> Frames:
    """Every `step`-th frame, renumbered from 0 (a camera of 1/`step` the frame rate)."""
    return renumber(frames[::step])


def duplicate(frames: Frames, *, times: int) -> Frames:
    """Each frame written `times` times in a row, renumbered (an up-converted frame rate)."""
    return renumber([f for f in frames for _ in range(times)])


def crop(frames: Frames, *, first: int, last: int) -> Frames:
    """Only the frames with ``first <= index <= last`` (indices kept)."""
    return [f for f in frames if first <= f[0] <= last]


def drop_random(frames: Frames, *, fraction: float, seed: int) -> Frames:
    """Remove `fraction` of the files at random (indices kept: gaps in the numbering)."""
    rng = np.random.default_rng(seed)
    gone = set(rng.choice(len(frames), size=round(fraction * len(frames)), replace=False))
    return [f for i, f in enumerate(frames) if i not in gone]


def truncate_person(frames: Frames, *, index: int, values: int) -> Frames:
    """Cut the first person's pose array of frame `index` to `values` numbers."""
    out = copy.deepcopy(frames)
    for i, doc in out:
        if i == index and doc.get("people"):
            doc["people"][0]["pose_keypoints_2d"] = doc["people"][0]["pose_keypoints_2d"][:values]
    return out


def add_bystander(frames: Frames, *, factor: float, dx_px: float, dy_px: float) -> Frames:
    """Put a copy of each person, scaled by `factor` and shifted, first in every frame."""
    copies = _affine(frames, factor * np.eye(2), np.array([dx_px, dy_px]))
    out = copy.deepcopy(frames)
    for (_, doc), (_, extra) in zip(out, copies, strict=True):
        doc["people"] = list(extra.get("people", [])) + list(doc.get("people", []))
    return out


def concatenate(frames: Frames, *, times: int) -> Frames:
    """The clip played `times` times in a row, renumbered (several passes)."""
    return renumber(list(frames) * times)


@dataclass(frozen=True, kw_only=True)
class Variant:
    """One real-data variant: its transformation, the frame rate to claim and what to expect.

    Attributes
    ----------
    name : str
        Short identifier.
    make : Callable[[Frames], Frames]
        The transformation of the original frames.
    fps_hz : float
        The frame rate passed as ``--fps``.
    expect : str
        The right answer, known from the original clip.
    """

    name: str
    make: Callable[[Frames], Frames]
    fps_hz: float
    expect: str


W_PX, H_PX = 1280.0, 720.0
SAME = "5 stances (3 L, 2 R) right to left, the original's foot"


def _variants() -> tuple[Variant, ...]:
    def v(name: str, make: Callable[[Frames], Frames], fps: float, expect: str = SAME
          ) -> Variant:
        return Variant(name=name, make=make, fps_hz=fps, expect=expect)
    return (
        v("original", list, 30.0),
        v("mirror", lambda f: mirror(f, width_px=W_PX), 30.0,
          "5 stances (3 L, 2 R) left to right, the original's foot"),
        v("time_reversed", reverse_time, 30.0,
          "stances from the (reversed) backward walk only, or none with a reason"),
        v("fps15", lambda f: subsample(f, step=2), 15.0),
        v("claim25", list, 25.0, "5 stances, the foot within its uncertainty"),
        v("claim24", list, 24.0, "5 stances, the foot within its uncertainty"),
        v("crop_forward", lambda f: crop(f, first=30, last=160), 30.0),
        v("crop_backward", lambda f: crop(f, first=190, last=350), 30.0,
          "no forward stance: exit 2 (or a clear statement), a message naming why"),
        v("scale2", lambda f: scale(f, factor=2.0), 30.0),
        v("scale05", lambda f: scale(f, factor=0.5), 30.0),
        v("scale025", lambda f: scale(f, factor=0.25), 30.0),
        v("scale4", lambda f: scale(f, factor=4.0), 30.0),
        v("roll2deg", lambda f: roll(f, angle_rad=math.radians(2.0),
                                     centre_px=(W_PX / 2, H_PX / 2)), 30.0),
        v("shift", lambda f: shift(f, dx_px=150.0, dy_px=-80.0), 30.0),
        v("drop10", lambda f: drop_random(f, fraction=0.10, seed=1), 30.0),
        v("drop25", lambda f: drop_random(f, fraction=0.25, seed=2), 30.0,
          "most stances kept, the foot within its uncertainty"),
        v("dup_from15", lambda f: duplicate(subsample(f, step=2), times=2), 30.0,
          "5 stances (held frames), the foot within its uncertainty"),
        v("conf03", lambda f: scale_confidence(f, factor=0.3), 30.0),
        v("truncated", lambda f: truncate_person(f, index=100, values=40), 30.0,
          "frame 100 skipped and named; 5 stances, the original's foot"),
        v("bystander", lambda f: add_bystander(f, factor=0.5, dx_px=320.0, dy_px=-100.0),
          30.0),
        v("twice", lambda f: concatenate(f, times=2), 30.0,
          "10 stances (two passes), the original's foot"),
        v("swap_lr", swap_legs, 30.0, "5 stances (2 L, 3 R: labels swapped), the same foot"),
    )


VARIANTS: tuple[Variant, ...] = _variants()
