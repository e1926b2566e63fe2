"""Stage ``keypoints`` with square pixels, and the walker's smoothed track in one call.

`track_square_walker` is the pipeline's ``keypoints`` stage: `track_walker`, then the pixel
aspect estimated from the walker's thigh and shank (`keypoints.aspect`); when it is
significantly ≠ 1 (beyond ``aspect_tolerance`` by ``aspect_sigmas`` SE) a warning and a
``tracks.json`` ``source_notes`` line name the estimate, and — with ``correct_aspect``, or for
a given ``pixel_aspect`` — the read keypoints' x is divided by it and the walker tracked
again. Otherwise the first track is returned as it is.
"""

from __future__ import annotations

import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np

from keypoints.aspect import estimate_pixel_aspect, stretch_x
from keypoints.params import CleanParams, FilterParams, ReadParams
from keypoints.reading.inputs import read_input
from keypoints.reading.reader import Progress, RawFrames
from keypoints.tracking.clean import track_walker
from keypoints.tracking.smoothing import smooth_tracks
from keypoints.tracking.tracks import KeypointTracks


def load_tracks(folder: Path | str, read: ReadParams | None = None,
                clean: CleanParams | None = None, filter: FilterParams | None = None, *,
                video: Path | str | None = None, progress: Progress | None = None
                ) -> KeypointTracks:
    """Read an OpenPose folder (or a TRC / C3D file) and return the walker's smoothed track.

    `read_input`, `track_walker` (the pipeline's ``keypoints`` stage), then `smooth_tracks`
    (the first step of its ``trajectory`` stage).

    Parameters
    ----------
    folder : path
        OpenPose JSON folder, or a ``.trc`` / ``.c3d`` marker file.
    read, clean, filter : ReadParams, CleanParams, FilterParams, optional
        Parameters (defaults of the issue: 0.1 confidence, 0.12 s gaps, Butterworth 6 Hz).
    video : path, optional
        Source video, for its frame rate.
    progress : callable(files_done, files_total), optional

    Returns
    -------
    KeypointTracks
        ``xy_px`` (n, K, 2) in px, low-passed; ``info.filter`` names the filter.
    """
    raw = read_input(folder, read, video=video, progress=progress)
    return smooth_tracks(track_square_walker(raw, clean), filter)


def pixel_aspect_note(tracks: KeypointTracks, params: CleanParams) -> tuple[float, str] | None:
    """Return (aspect, why) for a given aspect ≠ 1 or a significant estimate, else None.

    Parameters
    ----------
    tracks : KeypointTracks
        The walker's cleaned track (interpolated keypoints are not used).
    params : CleanParams
        ``pixel_aspect`` (given, or None: estimated), ``aspect_tolerance``, ``aspect_sigmas``.
    """
    if params.pixel_aspect is not None:
        given = params.pixel_aspect
        return None if given == 1.0 else (given, "given")
    est = estimate_pixel_aspect(tracks.xy_px, tracks.names, ~tracks.filled)
    if not est.significant(params.aspect_tolerance, params.aspect_sigmas):
        return None
    return est.aspect, (f"estimated {est.aspect:.4f} ± {est.se:.4f} from the thigh and shank "
                        f"lengths, their log-length spread {est.spread_square:.4f} → "
                        f"{est.spread_fitted:.4f}")


def track_square_walker(raw: RawFrames, params: CleanParams | None = None) -> KeypointTracks:
    """`track_walker`, with x divided by the pixel aspect when it is not 1 (stage ``keypoints``).

    Parameters
    ----------
    raw : RawFrames
        From `read_input`.
    params : CleanParams, optional

    Returns
    -------
    KeypointTracks
        `track_walker`'s own result when the pixels are square (within the SE and the
        tolerance) or the input is 3-D markers; an estimated aspect that is not 1 is only
        only warned of and noted (``info.source_notes``) when ``params.correct_aspect`` is
        False; a given aspect, or an estimated one with ``correct_aspect`` (the default),
        gives the track of the corrected keypoints, ``info.source_notes`` ending with its note
        (an estimated one's: "pixels estimated non-square: …", which the foot stage reads as
        a reason for an ``"uncertain"`` foot: x is only as right as the estimate).
    """
    params = params or CleanParams()
    tracks = track_walker(raw, params)
    found = pixel_aspect_note(tracks, params) if raw.source_kind == "openpose" else None
    if found is None:
        return tracks
    aspect, why = found
    if why != "given" and not params.correct_aspect:
        note = (f"pixels look non-square: pixel aspect {aspect:.4f} ({why}); x left as read: if "
                f"the video's pixels are not square, set pixel_aspect = {aspect:.4f} under "
                "[keypoints] in the config")
        warnings.warn(note, stacklevel=2)
        return replace(tracks, info=replace(tracks.info,
                                            source_notes=(*tracks.info.source_notes, note)))
    centre = 0.5 * float(np.nanmin(raw.points[..., 0]) + np.nanmax(raw.points[..., 0]))
    head = "non-square pixels" if why == "given" else "pixels estimated non-square"
    note = (f"{head}: pixel aspect {aspect:.4f} ({why}); x divided by it about column "
            f"{centre:.0f} px before tracking"
            + ("" if why == "given" else
               " (if the pixels are square, set pixel_aspect = 1 under [keypoints])"))
    warnings.warn(note, stacklevel=2)
    fixed = replace(raw, points=stretch_x(raw.points, 1.0 / aspect, centre),
                    source_notes=(*raw.source_notes, note))
    return track_walker(fixed, params)
