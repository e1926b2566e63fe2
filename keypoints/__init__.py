"""pose2foot stage 1: from OpenPose JSON of a walking video to stance-phase ankle trajectories.

Two stages, each returning a frozen artifact with ``save(directory)`` / ``load(directory)``::

    raw = read_openpose(folder, fps=None, video=None, layout=None, min_confidence=0.1,
                        strict=False, progress=None)             # RawFrames
    raw = read_input(folder_or_trc_or_c3d, ReadParams())          # the same, any input
    tracks = track_walker(raw, CleanParams())                     # KeypointTracks (tracks.csv)
    # stage "trajectory": low-pass, then ground, scale and stances
    smooth = smooth_tracks(tracks, FilterParams())                # KeypointTracks, low-passed
    traj = extract_trajectories(smooth, TrajectoryParams())       # StanceTrajectories
    traj.mean.x_m, traj.mean.y_m, traj.mean.leg_angle_rad         # input of footdesign.fit_foot

``load_tracks(folder, read=ReadParams(), clean=CleanParams(), filter=FilterParams(),
video=None, progress=None)`` returns the smoothed track in one call (read, track, smooth).
Errors for bad input derive from `KeypointsError`.
"""

from typing import TYPE_CHECKING

from footdesign.lazy import lazy_exports

if TYPE_CHECKING:
    from keypoints.errors import (
        ArtifactError,
        CameraMotionError,
        FrameFileError,
        FrameOrderError,
        FrameRateError,
        InputFolderError,
        KeypointCountError,
        KeypointsError,
        LayoutError,
        MarkerFileError,
        NoPersonError,
        NoStanceError,
        NoWalkerError,
        ParameterError,
    )
    from keypoints.params import CleanParams, FilterParams, ReadParams, TrajectoryParams
    from keypoints.reading.c3d import read_c3d
    from keypoints.reading.inputs import is_marker_file, read_input
    from keypoints.reading.layouts import Layout, all_layouts, get_layout
    from keypoints.reading.markers import MarkerData, raw_from_markers
    from keypoints.reading.reader import RawFrames, list_frame_files, read_openpose
    from keypoints.reading.suspect import SuspectCounts
    from keypoints.reading.trc import read_trc, write_trc
    from keypoints.stage import load_tracks
    from keypoints.tracking.clean import track_walker
    from keypoints.tracking.smoothing import smooth_tracks
    from keypoints.tracking.tracks import KeypointTracks, TrackInfo
    from keypoints.trajectory.extract import extract_trajectories
    from keypoints.trajectory.trajectories import (
        MeanTrajectory,
        Stance,
        StanceTrajectories,
        TrajectoryInfo,
    )

_EXPORTS = {
    "keypoints.errors": (
        "ArtifactError", "CameraMotionError", "FrameFileError", "FrameOrderError",
        "FrameRateError", "InputFolderError", "KeypointCountError", "KeypointsError", "LayoutError",
        "MarkerFileError", "NoPersonError", "NoStanceError", "NoWalkerError", "ParameterError"
    ),
    "keypoints.params": ("CleanParams", "FilterParams", "ReadParams", "TrajectoryParams"),
    "keypoints.reading.c3d": ("read_c3d",),
    "keypoints.reading.inputs": ("is_marker_file", "read_input"),
    "keypoints.reading.layouts": ("Layout", "all_layouts", "get_layout"),
    "keypoints.reading.markers": ("MarkerData", "raw_from_markers"),
    "keypoints.reading.reader": ("RawFrames", "list_frame_files", "read_openpose"),
    "keypoints.reading.suspect": ("SuspectCounts",),
    "keypoints.reading.trc": ("read_trc", "write_trc"),
    "keypoints.stage": ("load_tracks",),
    "keypoints.tracking.clean": ("track_walker",),
    "keypoints.tracking.smoothing": ("smooth_tracks",),
    "keypoints.tracking.tracks": ("KeypointTracks", "TrackInfo"),
    "keypoints.trajectory.extract": ("extract_trajectories",),
    "keypoints.trajectory.trajectories": (
        "MeanTrajectory", "Stance", "StanceTrajectories", "TrajectoryInfo"
    ),
}
"""Where each public name lives: imported on first use (PEP 562), not with the package."""

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = [
    "ArtifactError", "CameraMotionError", "CleanParams", "FilterParams", "FrameFileError",
    "FrameOrderError", "FrameRateError", "InputFolderError", "KeypointCountError",
    "KeypointTracks", "KeypointsError", "Layout", "LayoutError", "MarkerData", "MarkerFileError",
    "MeanTrajectory", "NoPersonError",
    "NoStanceError", "NoWalkerError", "ParameterError", "RawFrames", "ReadParams", "Stance",
    "StanceTrajectories", "SuspectCounts", "TrackInfo", "TrajectoryInfo", "TrajectoryParams",
    "all_layouts", "extract_trajectories", "get_layout", "is_marker_file", "list_frame_files",
    "load_tracks", "raw_from_markers", "read_c3d", "read_input", "read_openpose", "read_trc",
    "smooth_tracks", "track_walker", "write_trc",
]
