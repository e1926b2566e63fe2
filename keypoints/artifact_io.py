"""Small helpers shared by the artifacts' save/load: JSON metadata and CSV column checks."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from keypoints.errors import ArtifactError

FLOAT_FORMAT = "%.6f"


def write_json(path: Path, data: dict[str, Any]) -> None:
    """Write a metadata dict as indented JSON (NaN written as null)."""
    clean = {k: (None if isinstance(v, float) and not math.isfinite(v) else v)
             for k, v in data.items()}
    path.write_text(json.dumps(clean, indent=2) + "\n", encoding="utf-8")


def write_csv(path: Path, columns: dict[str, Any]) -> None:
    """Write columns as ``DataFrame(columns).to_csv(index=False, float_format=FLOAT_FORMAT)``.

    The same bytes, faster: each float array is formatted at once (``FLOAT_FORMAT % v`` per
    value, NaN as an empty field, as pandas writes them) instead of through pandas' per-value
    formatter (1.1 s → 0.45 s for 75,000 rows). Other columns (ints, bools, strings, scalars
    repeated) go to pandas as they are.
    """
    table = {name: _formatted(v) if isinstance(v, np.ndarray) and v.dtype.kind == "f" else v
             for name, v in columns.items()}
    pd.DataFrame(table).to_csv(path, index=False)


def _formatted(values: np.ndarray) -> np.ndarray:
    """Return the floats as `FLOAT_FORMAT` strings (object array), NaN as ``""``."""
    out = np.char.mod(FLOAT_FORMAT, values).astype(object)
    out[np.isnan(values)] = ""
    return out


def read_json(path: Path) -> dict[str, Any]:
    """Read a metadata JSON; `ArtifactError` names the file if it is missing or broken."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise ArtifactError(f"{path}: cannot read ({type(exc).__name__})") from None
    if not isinstance(data, dict):
        raise ArtifactError(f"{path}: expected a JSON object")
    return data


def read_csv(path: Path, columns: tuple[str, ...]) -> pd.DataFrame:
    """Read a CSV and check that it has the required columns."""
    try:
        table = pd.read_csv(path)
    except (OSError, ValueError) as exc:
        raise ArtifactError(f"{path}: cannot read ({type(exc).__name__})") from None
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise ArtifactError(f"{path}: missing column(s) {', '.join(missing)}")
    return table


def check_shape(name: str, array: np.ndarray, shape: tuple[int, ...]) -> None:
    """Raise `ArtifactError` unless ``array.shape == shape`` (-1 matches any length)."""
    ok = array.ndim == len(shape) and all(s in (-1, a) for a, s in zip(array.shape, shape,
                                                                       strict=True))
    if not ok:
        raise ArtifactError(f"{name}: shape {array.shape}, expected {shape}")
