"""TRC marker files (OpenSim / Pose2Sim / OpenCap): a documented tab-separated text format.

Five header lines (``PathFileType``; the names and values of ``DataRate, CameraRate,
NumFrames, NumMarkers, Units, ...``; ``Frame#, Time`` and the marker labels, each over three
columns; ``X1, Y1, Z1, ...``), then one row per frame. Empty cells are missing markers.
"""

from __future__ import annotations

import io
import math
from pathlib import Path

import numpy as np

from keypoints.errors import MarkerFileError
from keypoints.reading.markers import MarkerData, unit_scale

_HEADER_LINES = 5


def _header(lines: list[str], source: str) -> tuple[dict[str, str], tuple[str, ...]]:
    """Parse the header: the key/value table and the marker labels."""
    if len(lines) < _HEADER_LINES or not lines[0].startswith("PathFileType"):
        raise MarkerFileError(f"{source}: not a TRC file (no PathFileType header)")
    keys, values = lines[1].rstrip("\r\n").split("\t"), lines[2].rstrip("\r\n").split("\t")
    meta = {k.strip(): v.strip() for k, v in zip(keys, values, strict=False)}
    labels = tuple(x.strip() for x in lines[3].rstrip("\r\n").split("\t")[2:] if x.strip())
    for key in ("DataRate", "NumFrames", "NumMarkers", "Units"):
        if key not in meta:
            raise MarkerFileError(f"{source}: TRC header lacks {key}")
    if not labels or len(labels) != _int(meta["NumMarkers"], "NumMarkers", source):
        raise MarkerFileError(f"{source}: {len(labels)} marker labels, header says "
                              f"NumMarkers {meta['NumMarkers']}")
    return meta, labels


def _int(text: str, key: str, source: str) -> int:
    try:
        return int(float(text))
    except ValueError:
        raise MarkerFileError(f"{source}: TRC {key} {text!r} is not a number") from None


def _rate(text: str, source: str) -> float:
    try:
        rate = float(text)
    except ValueError:
        rate = math.nan
    if not (math.isfinite(rate) and rate > 0):
        raise MarkerFileError(f"{source}: TRC DataRate {text!r} is not a positive rate")
    return rate


def _rows(body: str, columns: int, frames: int, source: str) -> np.ndarray:
    """Return the data rows (frames, columns); `MarkerFileError` if cut short or malformed."""
    lines = [line for line in body.splitlines() if line.strip()]
    if len(lines) < frames or (lines and not body.endswith("\n")
                               and len(lines[-1].split("\t")) < columns):
        raise MarkerFileError(f"{source}: truncated TRC file ({len(lines)} of {frames} frames, "
                              "the last one perhaps cut)")
    import pandas as pd  # only when a TRC file is read: the cached run's checks do not need it

    try:
        table = pd.read_csv(io.StringIO("\n".join(lines)), sep="\t", header=None,
                            dtype=np.float64, na_values=["", "nan", "NaN"])
    except (ValueError, pd.errors.ParserError) as exc:
        raise MarkerFileError(f"{source}: TRC data not numeric ({type(exc).__name__})") from None
    if table.shape[1] < columns:
        raise MarkerFileError(f"{source}: TRC rows have {table.shape[1]} columns, expected "
                              f"{columns} (Frame#, Time and 3 per marker)")
    return table.to_numpy()[:, :columns]


def read_trc(path: Path | str) -> MarkerData:
    """Read a TRC file.

    Parameters
    ----------
    path : path

    Returns
    -------
    MarkerData
        Positions in metres (the header's ``Units``), frames numbered from the first ``Frame#``.

    Raises
    ------
    MarkerFileError
        Not a TRC file, a header inconsistent with its data, or a file cut short.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        raise MarkerFileError(f"{path}: cannot read ({exc.strerror})") from None
    lines = text.splitlines(keepends=True)
    meta, labels = _header(lines, str(path))
    frames = _int(meta["NumFrames"], "NumFrames", str(path))
    values = _rows("".join(lines[_HEADER_LINES:]), 2 + 3 * len(labels), frames, str(path))
    scale = unit_scale(meta["Units"], str(path))
    frame = values[:, 0]
    if not np.isfinite(frame).all() or np.any(np.diff(frame) <= 0):
        raise MarkerFileError(f"{path}: TRC Frame# column is not increasing")
    xyz = values[:, 2:].reshape(len(values), len(labels), 3) * scale
    return MarkerData(labels=labels, xyz_m=xyz, frame=(frame - frame[0]).astype(np.int64),
                      fps=_rate(meta["DataRate"], str(path)), kind="trc", units=meta["Units"])


def write_trc(path: Path | str, labels: tuple[str, ...], xyz: np.ndarray, *, fps: float,
              units: str = "m", first_frame: int = 1) -> Path:
    """Write marker trajectories as a TRC file (NaN: an empty cell).

    Parameters
    ----------
    path : path
    labels : tuple of str
        Marker labels, length M.
    xyz : ndarray, shape (n, M, 3)
        Positions in ``units``.
    fps : float
        Frame rate, Hz.
    units : str
        ``"m"`` or ``"mm"``.
    first_frame : int
        Number of the first frame.
    """
    path = Path(path)
    n, m, _ = xyz.shape
    head = [f"PathFileType\t4\t(X/Y/Z)\t{path.name}",
            "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\t"
            "OrigDataStartFrame\tOrigNumFrames",
            f"{fps:g}\t{fps:g}\t{n}\t{m}\t{units}\t{fps:g}\t{first_frame}\t{n}",
            "Frame#\tTime\t" + "\t".join(f"{label}\t\t" for label in labels),
            "\t\t" + "\t".join(f"X{i}\tY{i}\tZ{i}" for i in range(1, m + 1))]
    rows = []
    for i in range(n):
        cells = ["" if not np.isfinite(v) else f"{v:.6f}" for v in xyz[i].ravel()]
        rows.append("\t".join([str(first_frame + i), f"{i / fps:.6f}", *cells]))
    path.write_text("\n".join(head) + "\n\n" + "\n".join(rows) + "\n", encoding="utf-8")
    return path
