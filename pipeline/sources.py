"""What a run reads: its input files, their hashes (the stages' sources) and the stage names.

Light on purpose (no stage package imported beyond `keypoints.is_marker_file`): the run-level
cache check (`pipeline.fastpath`) needs only this, and a fully cached run must not import
numba, scipy or matplotlib (`pipeline.stages` imports them).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from keypoints import is_marker_file
from pipeline.cache import combined_hash, file_fingerprint, file_sha256
from pipeline.errors import PipelineError

STAGE_NAMES = ("keypoints", "trajectory", "foot", "gait", "design")


@dataclass(frozen=True, kw_only=True)
class StageInputs:
    """The user's inputs: a keypoint folder or TRC / C3D file, or a foot CSV; video; config."""

    keypoint_dir: Path | None = None
    foot_csv: Path | None = None
    video: Path | None = None
    config_path: Path | None = None


def require_folder(folder: Path) -> None:
    """Raise `PipelineError` unless ``folder`` is a folder (a file is named as one)."""
    if not folder.is_dir():
        kind = "is a file, not a folder" if folder.is_file() else "no such folder"
        raise PipelineError(f"{folder}: {kind}")


def require_file(path: Path, label: str) -> None:
    """`PipelineError` unless ``path`` is a regular file (a folder or nothing is named as such)."""
    if path.is_dir():
        raise PipelineError(f"{label}{path}: is a folder, not a file")
    if not path.is_file():
        raise PipelineError(f"{label}{path}: no such file")


def folder_sources(folder: Path, video: Path | None) -> dict[str, str]:
    """Hash the OpenPose JSON files of a folder (names and contents) and the video's identity."""
    require_folder(folder)
    files = sorted(p for p in folder.iterdir() if p.suffix == ".json" and p.is_file())
    hashes = {"openpose": combined_hash({p.name: file_sha256(p) for p in files})}
    if video is not None:
        hashes["video"] = file_fingerprint(video)
    return hashes


def input_sources(path: Path, video: Path | None) -> dict[str, str]:
    """Hash the keypoints stage's input: a TRC / C3D file's bytes, or an OpenPose folder."""
    if is_marker_file(path):
        return file_sources(path, "markers")
    return folder_sources(path, video)


def file_sources(path: Path, label: str) -> dict[str, str]:
    """Hash one input file; `PipelineError` when it does not exist."""
    require_file(path, "")
    return {label: file_sha256(path)}
