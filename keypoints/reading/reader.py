"""Read an OpenPose JSON folder into arrays (DESIGN §6).

One file per frame, ``<video>_<12-digit index>_keypoints.json`` (the index zero-padded or
not, as converters write it; the video part may be absent); the index comes from the name,
so gaps from ``--frame_step`` or absent files stay gaps. Missing keypoints (``0, 0, 0``) and
low-confidence ones become NaN here, once.
"""

from __future__ import annotations

import json
import math
import os
import re
import warnings
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import reduce
from pathlib import Path

import numpy as np

from keypoints.errors import FrameFileError, InputFolderError, KeypointCountError, NoPersonError
from keypoints.reading.framerate import resolve_fps
from keypoints.reading.layouts import Layout, detect_layout, get_layout
from keypoints.reading.normalised import to_pixels
from keypoints.reading.repeats import repeated_files, warn_repeated
from keypoints.reading.suspect import SuspectCounts, flag_suspect, warn_suspect

_NAME = re.compile(r"^(?:(?P<stem>.*)_)?(?P<index>\d+)_keypoints\.json$")
_KEYS = ("pose_keypoints_2d", "pose_keypoints", "body_parts")
_PROGRESS_EVERY = 100

Progress = Callable[[int, int], None]


@dataclass(frozen=True)
class RawFrames:
    """Every person of every frame, as read (not yet tracked).

    Attributes
    ----------
    frame : ndarray of int, shape (n_files,)
        Frame index of each file read, increasing.
    points : ndarray of float, shape (n_people, K, 3)
        x_px, y_px (image frame, y down) and confidence; NaN where missing.
    person_file : ndarray of int, shape (n_people,)
        Position in ``frame`` of each person's file.
    layout : Layout
        The keypoint layout.
    fps : float
        Frame rate in Hz; ``fps_source`` says where it came from.
    fps_source : str
        ``"argument"``, ``"video:<name>"`` or ``"default"``.
    skipped : tuple of str
        Names of unreadable or malformed files that were skipped.
    suspect : SuspectCounts
        Suspect keypoints (negative confidence, non-finite, absurd) made missing.
    source_kind : str
        ``"openpose"`` (2-D keypoints) or the 3-D marker file type (``"trc"``, ``"c3d"``).
    source_px_per_m : float or None
        The pseudo-pixel scale of a 3-D source (known, no perspective); None for 2-D.
    source_notes : tuple of str
        How a 3-D source was mapped (markers used, units, vertical and walking direction), or
        how normalised 2-D coordinates were put back on pixels (`keypoints.reading.normalised`).
    repeated : tuple of int
        Frame indices of the files left out because they repeat the previous file's keypoints
        exactly (a repeated picture, `keypoints.reading.repeats`).
    """

    frame: np.ndarray
    points: np.ndarray
    person_file: np.ndarray
    layout: Layout
    fps: float
    fps_source: str
    skipped: tuple[str, ...] = ()
    suspect: SuspectCounts = field(default_factory=SuspectCounts)
    source_kind: str = "openpose"
    source_px_per_m: float | None = None
    source_notes: tuple[str, ...] = ()
    repeated: tuple[int, ...] = ()

    @property
    def frame_step(self) -> int:
        """Greatest common divisor of the frame-index steps (OpenPose ``--frame_step``).

        Over the frames that hold a person: a file without one holds no sample (and repeats
        nothing that `keypoints.reading.repeats` could see), so a 15 fps video up-sampled by
        repeating its pictures, empty ones included, is sampled every second frame.
        """
        steps = np.diff(self.frame[np.unique(self.person_file)])
        return int(reduce(math.gcd, steps.tolist(), 0)) or 1


def list_frame_files(folder: Path) -> tuple[list[Path], np.ndarray]:
    """OpenPose-named files of one video in a folder, sorted by frame index.

    Parameters
    ----------
    folder : Path
        Folder of ``<video>_<index>_keypoints.json`` files.

    Returns
    -------
    files : list of Path
    index : ndarray of int, shape (n_files,)
        The frame index each file name carries (the video's frame number).

    Raises
    ------
    InputFolderError
        Not a folder, no OpenPose-named file in it, the frames of several videos, or two
        files of one frame (``v_7_`` and ``v_000000000007_``).
    """
    if not folder.is_dir():
        kind = "is a file, not a folder" if folder.is_file() else "keypoint folder not found"
        raise InputFolderError(f"{folder}: {kind}")
    matches = [(m.group("stem") or "", int(m.group("index")), e.path)
               for e in os.scandir(folder) if e.is_file() and (m := _NAME.match(e.name))]
    if not matches:
        kind = "is empty" if not any(folder.iterdir()) else "has no *_<frame>_keypoints.json"
        raise InputFolderError(f"{folder}: folder {kind}")
    stems = sorted({m[0] for m in matches})
    if len(stems) > 1:
        raise InputFolderError(f"{folder}: frames of several videos ({', '.join(stems[:3])})")
    matches.sort(key=lambda m: m[1])
    twice = [a[1] for a, b in zip(matches, matches[1:], strict=False) if a[1] == b[1]]
    if twice:
        raise InputFolderError(f"{folder}: two files for frame {twice[0]} (padded and not?)")
    return [Path(m[2]) for m in matches], np.array([m[1] for m in matches], dtype=np.int64)


def _people_arrays(path: Path) -> np.ndarray:
    """Return one frame file's people as an (n_people, 3K) array (people without keypoints out).

    `FrameFileError` for a file that is not JSON, has no ``people`` list, non-numeric
    keypoints, or people whose arrays have different or non-triplet lengths (a malformed frame:
    skipped like the other unreadable ones unless ``strict``).
    """
    try:
        data = json.loads(path.read_bytes())
        found = [next(p[k] for k in _KEYS if k in p) for p in data["people"]
                 if any(k in p for k in _KEYS)]
        people = [p for p in found if len(p) > 0]
        if not people:
            return np.zeros((0, 0))
        lengths = sorted({len(p) for p in people})
        if len(lengths) == 1 and not lengths[0] % 3:
            return np.array(people, dtype=np.float64)
    except (ValueError, KeyError, TypeError, StopIteration) as exc:
        raise FrameFileError(f"{path}: not an OpenPose frame ({type(exc).__name__})") from None
    if len(lengths) > 1:
        raise FrameFileError(f"{path}: its people have different lengths "
                             f"({', '.join(map(str, lengths))} values), expected the same")
    raise FrameFileError(f"{path}: people with {lengths[0]} values, not a multiple of 3 "
                         f"(x, y, confidence)")


def _read_files(files: list[Path], strict: bool, progress: Progress | None
                ) -> tuple[list[np.ndarray], list[int], list[str]]:
    """Parse every file.

    Returns
    -------
    arrays : list of ndarray, shape (n_people_in_file, 3K)
        One per kept file (float64 at once: lists of Python floats would cost 4× the memory).
    kept : list of int
        Positions in ``files`` of the files read.
    skipped : list of str
        Names of unreadable files.
    """
    arrays: list[np.ndarray] = []
    kept: list[int] = []
    skipped: list[str] = []
    for i, path in enumerate(files):
        try:
            people = _people_arrays(path)
        except FrameFileError as exc:
            if strict:
                raise
            warnings.warn(f"skipped {exc}", stacklevel=4)
            skipped.append(path.name)
            continue
        arrays.append(people)
        kept.append(i)
        if progress is not None and (i + 1) % _PROGRESS_EVERY == 0:
            progress(i + 1, len(files))
    if progress is not None:
        progress(len(files), len(files))
    return arrays, kept, skipped


def _modal_width(arrays: list[np.ndarray]) -> int:
    """Return the most common person width (3K values) of the files with people (ties: first)."""
    widths = Counter(a.shape[1] for a in arrays if len(a))
    return widths.most_common(1)[0][0]


def _drop_odd_widths(arrays: list[np.ndarray], files: list[Path], kept: list[int],
                     strict: bool) -> tuple[list[np.ndarray], list[int], list[str]]:
    """Skip (and name) the files whose people have another length than most files.

    `KeypointCountError` instead with ``strict``.
    """
    width = _modal_width(arrays)
    keep = [i for i, a in enumerate(arrays) if not len(a) or a.shape[1] == width]
    dropped: list[str] = []
    for i in sorted(set(range(len(arrays))) - set(keep)):
        message = (f"{files[kept[i]]}: {arrays[i].shape[1]} values per person, expected "
                   f"{width} like most frames")
        if strict:
            raise KeypointCountError(message)
        warnings.warn(f"skipped {message}", stacklevel=4)
        dropped.append(files[kept[i]].name)
    return [arrays[i] for i in keep], [kept[i] for i in keep], dropped


def _to_points(arrays: list[np.ndarray]) -> np.ndarray:
    """Stack the files' arrays (one width) into (n_people, K, 3)."""
    width = _modal_width(arrays)
    return np.concatenate([a for a in arrays if len(a)]).reshape(-1, width // 3, 3)


def _mask_missing(points: np.ndarray, min_confidence: float) -> None:
    """Set x, y and confidence to NaN for ``0, 0, 0`` and low-confidence keypoints, in place."""
    conf = points[..., 2]
    missing = (conf <= 0) | (conf < min_confidence)
    missing |= (points[..., 0] == 0) & (points[..., 1] == 0)
    points[missing] = np.nan


def _drop_repeated(arrays: list[np.ndarray], kept: list[int], index: np.ndarray, where: str
                   ) -> tuple[list[np.ndarray], list[int], np.ndarray]:
    """Leave out the frames whose picture repeats the previous one (`repeated_files`), said.

    Returns the arrays and file positions kept and the frame indices left out.
    """
    again = repeated_files(arrays)
    repeated = index[np.asarray(kept, dtype=np.int64)[again]]
    warn_repeated(where, repeated, len(kept))
    keep = [not r for r in again]
    return ([a for a, k in zip(arrays, keep, strict=True) if k],
            [i for i, k in zip(kept, keep, strict=True) if k], repeated)


def read_openpose(folder: Path | str, *, fps: float | None = None,
                  video: Path | str | None = None, layout: str | None = None,
                  min_confidence: float = 0.1, strict: bool = False,
                  max_coordinate_px: float = 1e6, max_offset_ratio: float = 8.0,
                  progress: Progress | None = None) -> RawFrames:
    """Read an OpenPose JSON folder.

    Parameters
    ----------
    folder : path
        Folder of ``<video>_<12-digit index>_keypoints.json`` files.
    fps : float, optional
        Frame rate in Hz. Without it, read from ``video`` with OpenCV, else 30 with a warning.
    video : path, optional
        The source video, only for its frame rate.
    layout : str, optional
        Force ``BODY_25``, ``COCO_18``, ``BODY_25B``, ``HALPE_26``, ``COCO_17`` or
        ``COCO_133``; default: detected.
    min_confidence : float
        Keypoints below this confidence become NaN.
    strict : bool
        Raise on an unreadable or malformed frame file instead of skipping it with a warning.
    max_coordinate_px, max_offset_ratio : float
        Suspect-value bounds (`keypoints.reading.suspect`): coordinates beyond ±this, keypoints
        this many typical distances away from their person's median, are made missing.
    progress : callable(files_done, files_total), optional
        Called every 100 files and at the end.

    Returns
    -------
    RawFrames
        ``skipped`` names the unreadable and malformed files, ``suspect`` counts the values
        made missing.
    """
    folder = Path(folder)
    rate, source = resolve_fps(fps, video)
    files, index = list_frame_files(folder)
    arrays, kept, skipped = _read_files(files, strict, progress)
    if not sum(len(a) for a in arrays):
        raise NoPersonError(f"{folder}: no person in any of {len(files)} frames")
    arrays, kept, odd = _drop_odd_widths(arrays, files, kept, strict)
    arrays, kept, repeated = _drop_repeated(arrays, kept, index, str(folder))
    counts = np.array([len(a) for a in arrays], dtype=np.int64)
    points = _to_points(arrays)
    del arrays
    owner = np.repeat(np.arange(len(kept)), counts)
    suspect = _mask_suspect(points, owner, max_coordinate_px, max_offset_ratio, str(folder))
    _mask_missing(points, min_confidence)
    chosen = _choose_layout(points, layout, folder)
    points, note = to_pixels(points, chosen, video)
    if note:
        warnings.warn(f"{folder}: {note}", stacklevel=2)
    position = {f.name: i for i, f in enumerate(files)}
    names = sorted([*skipped, *odd], key=position.__getitem__)
    return RawFrames(frame=index[kept], points=points, person_file=owner, layout=chosen,
                     fps=rate, fps_source=source, skipped=tuple(names), suspect=suspect,
                     repeated=tuple(int(i) for i in repeated),
                     source_notes=(note,) if note else ())


def _mask_suspect(points: np.ndarray, owner: np.ndarray, max_coordinate_px: float,
                  max_offset_ratio: float, source: str) -> SuspectCounts:
    """Set the suspect keypoints to NaN in place, warn, and return their counts."""
    suspect, counts = flag_suspect(points, owner, max_coordinate_px, max_offset_ratio)
    points[suspect] = np.nan
    warn_suspect(source, counts)
    return counts


def _choose_layout(points: np.ndarray, layout: str | None, folder: Path) -> Layout:
    """Return the forced layout (checked against the keypoint count) or the detected one."""
    if layout is None:
        return detect_layout(points, str(folder))
    chosen = get_layout(layout)
    if chosen.count != points.shape[1]:
        raise KeypointCountError(f"{folder}: {points.shape[1]} keypoints per person, layout "
                                 f"{chosen.name} has {chosen.count}")
    return chosen
