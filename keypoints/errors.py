"""Errors raised for users' mistakes and unusable input (one-line messages)."""

from __future__ import annotations


class KeypointsError(Exception):
    """Base class of every error the `keypoints` package raises for bad input."""


class InputFolderError(KeypointsError):
    """The keypoint folder is missing, empty or holds no OpenPose-named file."""


class FrameFileError(KeypointsError):
    """A frame file is truncated or not JSON (fatal only with ``strict=True``)."""


class MarkerFileError(KeypointsError):
    """A 3-D marker file (TRC, C3D) is truncated or malformed, or lacks a marker a leg needs."""


class KeypointCountError(KeypointsError):
    """A person's keypoint array has a length that fits no layout (or not the chosen one)."""


class LayoutError(KeypointsError):
    """An unknown layout name, or a layout lacking the keypoints a step needs."""


class FrameRateError(KeypointsError):
    """The frame rate is invalid or cannot be read from the video file."""


class NoPersonError(KeypointsError):
    """No frame of the sequence contains a person."""


class NoWalkerError(KeypointsError):
    """No tracked person moves far enough to be the walker."""


class NoStanceError(KeypointsError):
    """No complete stance phase was found."""


class CameraMotionError(KeypointsError):
    """The camera moves (pans to follow the walker): the planted feet slide in the picture."""


class ParameterError(KeypointsError):
    """A parameter value is out of its valid range."""


class ArtifactError(KeypointsError):
    """An artifact's arrays are inconsistent, or its files cannot be loaded."""


class FrameOrderError(KeypointsError):
    """The frame files' numbering does not follow time (the walker jumps between neighbours)."""
