"""Outliers (Hampel), short-gap interpolation and zero-phase low-pass filtering.

All functions work column-wise on (n, m) arrays sampled on a regular grid at ``rate_hz``;
windows and limits are given in seconds or Hz and converted here.
"""

from __future__ import annotations

import warnings

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from keypoints.errors import ParameterError
from keypoints.nanstats import nanmedian_last_axis

_MAD_TO_SD = 1.4826
_HAMPEL_COLUMNS = 8  # columns per chunk: bounds the (n, m, window) temporaries
_GRID_QUANTILE = 5.0  # percentile of a column's non-zero steps taken as its grid step


def hampel(values: np.ndarray, window_s: float, sigmas: float, rate_hz: float
           ) -> np.ndarray:
    """Flag outliers with a Hampel filter (moving median ± sigmas · 1.4826 · MAD).

    Parameters
    ----------
    values : ndarray, shape (n, m)
        Signals, NaN where missing.
    window_s : float
        Total window width in seconds (at least 3 samples).
    sigmas : float
        Threshold in robust standard deviations.
    rate_hz : float
        Sampling rate.

    Returns
    -------
    ndarray of bool, shape (n, m)
        True at the outliers. A window cut by the recording's end uses at least the
        column's median MAD (`_floored_mad`), and every window at least half the column's
        grid step (`grid_step`): keypoints on a coarse pixel grid (a 480p video) leave a
        still foot's coordinate constant over a window, MAD 0, and a 1-step wobble would be
        an outlier (`low_res`: 377 flagged, 71 off the grid).

    Notes
    -----
    The window is a time, so its sample count follows the rate (5 samples at 15–27 fps, 7 at
    30, 13 at 60), and so does the share flagged: a few samples' MAD is biased low (one of its
    deviations, the median's own, is 0) and varies, so white noise passes 3 "SDs" in 6.9 % of
    5-sample windows, 4.8 % of 7, 2.4 % of 13 (simulated). That, not motion, is why ``fps_15``
    flags 1.17 % of the walker's coordinates against 0.63 % at 30 fps (seeds 0–3, 1 px noise:
    the noise alone 6.5 % against 4.5 %, the noise-free motion 0.13 % against 0). A flagged
    sample of plain noise is interpolated from its neighbours, which costs little. Raising
    the threshold below 30 fps to flag the same share of white noise as there (3.74 robust SDs
    at 5 samples; 0.79 % flagged at 15 fps) was measured and not kept: ``fps_15`` stance
    heights 3.14 → 3.47 mm RMS (mean of seeds 0–3), one foot 333 → 427 mm; the real clip at
    15 fps (``fps15``) 268 → 218 mm, implausible; 24/25 fps claimed: 301 → 295 mm.
    """
    half = max(int(round(window_s * rate_hz / 2)), 1)
    flags = np.zeros(values.shape, dtype=bool)
    for start in range(0, values.shape[1], _HAMPEL_COLUMNS):
        cols = values[:, start:start + _HAMPEL_COLUMNS]
        padded = np.pad(cols, ((half, half), (0, 0)), constant_values=np.nan)
        windows = sliding_window_view(padded, 2 * half + 1, axis=0)  # (n, m, w)
        med = nanmedian_last_axis(windows)
        mad = _floored_mad(nanmedian_last_axis(np.abs(windows - med[..., None])), half)
        mad = np.fmax(mad, 0.5 * grid_step(cols)[None])
        with np.errstate(invalid="ignore"):
            flags[:, start:start + _HAMPEL_COLUMNS] = np.abs(cols - med) > sigmas * \
                _MAD_TO_SD * mad
    return flags


def grid_step(values: np.ndarray) -> np.ndarray:
    """Return each column's grid step (m,): the 5th percentile of its non-zero steps.

    On a continuous signal with noise that is a small fraction of the noise (the steps'
    density is flat near 0: ~0.06 σ√2); on coordinates rounded to a grid, the grid step
    (every non-zero step is a multiple of it). 0 for a column with no non-zero step.

    Parameters
    ----------
    values : ndarray, shape (n, m)
        NaN where missing.
    """
    steps = np.abs(np.diff(values, axis=0))
    out = np.zeros(values.shape[1])
    for j in range(values.shape[1]):
        col = steps[:, j]
        col = col[np.isfinite(col) & (col > 0)]
        if col.size:
            out[j] = float(np.percentile(col, _GRID_QUANTILE))
    return out


def _floored_mad(mad: np.ndarray, half: int) -> np.ndarray:
    """Raise the MAD (n, m) of the ``half`` windows at each end to the column's median MAD.

    A window cut by the recording's end holds as few as ``half + 1`` samples, whose MAD can
    be ~0 (a planted foot's x): then any sample off their median would be an outlier (the last
    frame's ankle x at 24 fps). The median is over the full windows; the others keep theirs.
    """
    n = len(mad)
    if n <= 2 * half:
        return mad
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a column never seen
        typical = np.nanmedian(mad[half:n - half], axis=0)
    out = mad.copy()
    for ends in (slice(0, half), slice(n - half, n)):
        out[ends] = np.fmax(mad[ends], typical[None])
    return out


def fill_gaps(values: np.ndarray, max_gap: int) -> tuple[np.ndarray, np.ndarray]:
    """Linearly interpolate interior NaN runs of at most ``max_gap`` samples.

    Parameters
    ----------
    values : ndarray, shape (n, m)
    max_gap : int
        Longest run filled, in samples; longer runs stay NaN and split the signal.

    Returns
    -------
    filled : ndarray, shape (n, m)
    was_filled : ndarray of bool, shape (n, m)
    """
    out = values.copy()
    filled = np.zeros(values.shape, dtype=bool)
    index = np.arange(values.shape[0])
    for j in range(values.shape[1]):
        col = values[:, j]
        good = np.isfinite(col)
        if good.sum() < 2 or good.all():
            continue
        fill = ~good & (_run_lengths(~good) <= max_gap)
        fill &= (index > index[good][0]) & (index < index[good][-1])
        out[fill, j] = np.interp(index[fill], index[good], col[good])
        filled[fill, j] = True
    return out, filled


def _run_lengths(mask: np.ndarray) -> np.ndarray:
    """Return, at each sample, the length of the run of equal ``mask`` values it belongs to."""
    edges = np.flatnonzero(np.diff(mask.astype(np.int8))) + 1
    bounds = np.concatenate([[0], edges, [mask.size]])
    return np.repeat(np.diff(bounds), np.diff(bounds))


def finite_runs(col: np.ndarray) -> list[tuple[int, int]]:
    """Return the [start, stop) index ranges of the runs of finite values of a 1-D array."""
    return true_runs(np.isfinite(col))


def true_runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """Return the [start, stop) index ranges of the runs of True of a 1-D boolean array."""
    edges = np.diff(np.concatenate([[0], np.asarray(mask).astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1).tolist(), np.flatnonzero(edges == -1).tolist(),
                    strict=True))


def lowpass(values: np.ndarray, rate_hz: float, *, method: str = "butterworth",
            cutoff_hz: float = 6.0, order: int = 4, window_s: float = 0.25,
            polyorder: int = 3) -> np.ndarray:
    """Zero-phase low-pass of every finite run of every column.

    Butterworth through `scipy.signal.sosfiltfilt` (runs too short for the padding are padded
    as far as they allow), or Savitzky–Golay (runs shorter than the window are left as they
    are).

    Parameters
    ----------
    values : ndarray, shape (n, m)
    rate_hz : float
        Sampling rate.
    method : {"butterworth", "savgol"}
    cutoff_hz, order : float, int
        Butterworth settings; the cut-off must be below the Nyquist frequency.
    window_s, polyorder : float, int
        Savitzky–Golay settings.

    Returns
    -------
    ndarray, shape (n, m)
    """
    from scipy import signal  # lazy: ~0.4 s to import, and a cached run may never filter

    if method == "butterworth":
        if not cutoff_hz < rate_hz / 2:
            raise ParameterError(f"cutoff_hz = {cutoff_hz:g} Hz is not below the Nyquist "
                                 f"frequency {rate_hz / 2:g} Hz (half the {rate_hz:g} Hz "
                                 f"sampling rate)")
        sos = signal.butter(order, cutoff_hz, fs=rate_hz, output="sos")
        padlen = 3 * (2 * len(sos) + 1)

        def run_filter(x: np.ndarray) -> np.ndarray:
            return signal.sosfiltfilt(sos, x, axis=0, padlen=min(padlen, x.shape[0] - 1))

        min_len = 2
    else:
        window = max(int(round(window_s * rate_hz)) // 2 * 2 + 1, polyorder + 2 | 1)

        def run_filter(x: np.ndarray) -> np.ndarray:
            return signal.savgol_filter(x, window, polyorder, axis=0)

        min_len = window
    return _apply_by_runs(values, run_filter, min_len)


def _apply_by_runs(values: np.ndarray, run_filter: object, min_len: int) -> np.ndarray:
    """Apply ``run_filter`` to each finite run; columns sharing a NaN pattern go together."""
    out = values.copy()
    masks = np.isfinite(values)
    patterns: dict[bytes, list[int]] = {}
    for j in range(values.shape[1]):
        patterns.setdefault(np.packbits(masks[:, j]).tobytes(), []).append(j)
    for cols in patterns.values():
        for start, stop in finite_runs(values[:, cols[0]]):
            if stop - start >= min_len:
                out[start:stop, cols] = run_filter(values[start:stop, cols])  # type: ignore[operator]
    return out
