"""NaN-aware reductions that return NaN for all-missing slices without warning."""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np


def _quiet(func: Callable[..., Any], values: np.ndarray, axis: Any) -> Any:
    """Apply a NaN reduction with its all-NaN RuntimeWarning silenced."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return func(values, axis=axis)


def nanmedian(values: np.ndarray, axis: Any = None) -> Any:
    """`numpy.nanmedian`, NaN for an all-NaN slice, no warning."""
    return _quiet(np.nanmedian, values, axis)


def nanmean(values: np.ndarray, axis: Any = None) -> Any:
    """`numpy.nanmean`, NaN for an all-NaN slice, no warning."""
    return _quiet(np.nanmean, values, axis)


def nanmin(values: np.ndarray, axis: Any = None) -> Any:
    """`numpy.nanmin`, NaN for an all-NaN slice, no warning."""
    return _quiet(np.nanmin, values, axis)


def nanmax(values: np.ndarray, axis: Any = None) -> Any:
    """`numpy.nanmax`, NaN for an all-NaN slice, no warning."""
    return _quiet(np.nanmax, values, axis)


def nanmedian_last_axis(windows: np.ndarray) -> np.ndarray:
    """Return the median over the last axis ignoring NaN (NaN if none); sort-based, fast."""
    ordered = np.sort(windows, axis=-1)  # NaN sort last
    count = np.isfinite(windows).sum(axis=-1)
    lo = np.maximum((count - 1) // 2, 0)[..., None]
    hi = np.maximum(count // 2, 0)[..., None]
    med = 0.5 * (np.take_along_axis(ordered, lo, -1) + np.take_along_axis(ordered, hi, -1))
    return np.where(count > 0, med[..., 0], np.nan)


def small_median(values: Sequence[float]) -> float:
    """`numpy.median` of a few floats, bit for bit, without its per-call overhead.

    The middle value of the sorted ones, or the two middle ones' sum halved, as numpy
    computes it; NaN if any value is NaN (numpy's rule). For short lists in Python loops.
    """
    if any(math.isnan(v) for v in values):
        return float("nan")
    ordered = sorted(float(v) for v in values)
    half = len(ordered) // 2
    return ordered[half] if len(ordered) % 2 else (ordered[half - 1] + ordered[half]) / 2
