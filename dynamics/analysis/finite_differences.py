"""Finite-difference Jacobians of maps that may fail (the gait map's DG).

Finite-difference step
----------------------
With a map evaluated to relative accuracy ``eps`` (the integrator's ``rtol``), a forward
difference with step ``h`` has error ~ ``h |P''| / 2 + eps / h``, minimised at
``h ~ sqrt(eps)`` (relative to the coordinate's scale); a central difference has error
~ ``h^2 |P'''| / 6 + eps / h``, minimised at ``h ~ eps^(1/3)``. :func:`default_fd_step` returns
these values; both are far below the size of the smooth region around an event-driven fixed
point, so a perturbation never changes the event sequence.

Where a perturbed point fails (the map is undefined there, e.g. a flight region next to the
fixed point), forward differences fall back to backward ones and the Richardson pair is retried
with a smaller step.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
MapFunction = Callable[[FloatArray], FloatArray | None]
"""A map z (n,) -> P(z) (n,), or ``None`` where the map is undefined (the step failed)."""


JacobianFunction = Callable[[FloatArray], "tuple[FloatArray, FloatArray] | None"]
"""A map z (n,) -> (P(z) (n,), DP(z) (n, n)), or ``None`` where it fails."""


@dataclass
class CountedMap:
    """A map that counts its evaluations and turns non-finite outputs into ``None``.

    ``refresh_fn`` (optional) returns (P(z), DP(z)) from one evaluation: Newton then takes
    its Jacobians from it instead of forward differences (:func:`refreshed_jacobian`).
    ``max_failed`` (optional) is a budget of failed evaluations: once ``failed`` reaches it,
    every further call returns ``None`` without evaluating the map (:attr:`spent`).
    """

    map_fn: MapFunction
    calls: int = 0
    refresh_fn: JacobianFunction | None = None
    failed: int = 0
    max_failed: int | None = None

    @property
    def spent(self) -> bool:
        """Whether the budget of failed evaluations is used up."""
        return self.max_failed is not None and self.failed >= self.max_failed

    def __call__(self, z: FloatArray) -> FloatArray | None:
        """Evaluate the map at ``z`` (n,); ``None`` when it fails or is not finite."""
        if self.spent:
            return None
        self.calls += 1
        out = self.map_fn(np.asarray(z, dtype=float))
        if out is None or not np.all(np.isfinite(out)):
            self.failed += 1
            return None
        return np.asarray(out, dtype=float)


def refreshed_jacobian(counted: CountedMap, z: FloatArray) -> FloatArray | None:
    """DP(z) (n, n) from ``counted.refresh_fn`` (one counted evaluation); None if it fails."""
    assert counted.refresh_fn is not None
    counted.calls += 1
    out = counted.refresh_fn(np.asarray(z, dtype=float))
    if out is None or not np.all(np.isfinite(out[1])):
        return None
    return np.asarray(out[1], dtype=float)


@dataclass
class CountedJacobianMap(CountedMap):
    """A counted map whose every evaluation also yields DP (``jacobian_fn``).

    Calling it returns P(z) like :class:`CountedMap`; :meth:`jacobian_at` returns the DP of the
    last point evaluated, :meth:`plain` evaluates ``map_fn`` alone (no DP, e.g. noise probes).
    """

    jacobian_fn: JacobianFunction | None = None
    last: tuple[bytes, FloatArray] | None = None

    def __call__(self, z: FloatArray) -> FloatArray | None:
        """P(z) (n,) from ``jacobian_fn``, remembering DP(z); ``None`` when it fails."""
        assert self.jacobian_fn is not None
        if self.spent:
            return None
        self.calls += 1
        z = np.asarray(z, dtype=float)
        out = self.jacobian_fn(z)
        if out is None or not (np.all(np.isfinite(out[0])) and np.all(np.isfinite(out[1]))):
            self.failed += 1
            return None
        self.last = (z.tobytes(), np.asarray(out[1], dtype=float))
        return np.asarray(out[0], dtype=float)

    def plain(self, z: FloatArray) -> FloatArray | None:
        """P(z) from ``map_fn`` alone (counted)."""
        return CountedMap.__call__(self, z)

    def jacobian_at(self, z: FloatArray) -> FloatArray | None:
        """DP at ``z`` if ``z`` was the last point evaluated, else ``None``."""
        if self.last is None or self.last[0] != np.asarray(z, dtype=float).tobytes():
            return None
        return self.last[1]


def default_fd_step(rtol: float, *, central: bool = False) -> float:
    """Relative finite-difference step for a map computed to relative accuracy ``rtol``.

    Parameters
    ----------
    rtol : float
        Relative accuracy of one map evaluation (integrator tolerance), > 0.
    central : bool
        Central differences (optimal ``rtol**(1/3)``) instead of forward (``sqrt(rtol)``).

    Returns
    -------
    float
        The step relative to each coordinate's scale.
    """
    if rtol <= 0.0:
        raise ValueError("rtol must be positive")
    return float(rtol ** (1.0 / 3.0) if central else np.sqrt(rtol))


def fd_jacobian(
    map_fn: MapFunction,
    x: FloatArray,
    *,
    step: float,
    scale: FloatArray | None = None,
    value: FloatArray | None = None,
    central: bool = False,
) -> tuple[FloatArray | None, int]:
    """Finite-difference Jacobian DP of a map that may fail.

    Parameters
    ----------
    map_fn : callable
        z (n,) -> P(z) (n,) or ``None``.
    x : ndarray, shape (n,)
        Where to differentiate.
    step : float
        Step relative to ``scale`` (see :func:`default_fd_step`).
    scale : ndarray, shape (n,), optional
        Typical magnitude of each coordinate (default ``max(|x|, 1)``).
    value : ndarray, shape (n,), optional
        P(x) if already known (saves one call for forward differences).
    central : bool
        Central differences (2n calls) instead of forward (n calls). A forward difference whose
        perturbed point fails is retried backwards.

    Returns
    -------
    jacobian : ndarray, shape (n, n) or None
        DP, ``None`` if some column could not be evaluated in either direction.
    calls : int
        Map evaluations used.
    """
    x = np.asarray(x, dtype=float)
    sc = coordinate_scale(x, scale)
    counted = CountedMap(map_fn)
    base = value if value is not None or central else counted(x)
    if base is None and not central:
        return None, counted.calls
    jac = np.empty((x.size, x.size))
    for j in range(x.size):
        column = _fd_column(counted, x, j, step * sc[j], base, central=central)
        if column is None:
            return None, counted.calls
        jac[:, j] = column
    return jac, counted.calls


def richardson_jacobian(
    map_fn: MapFunction, x: FloatArray, *, step: float, scale: FloatArray | None = None
) -> tuple[FloatArray | None, float, int]:
    """Central-difference Jacobian at steps h and h/2, Richardson-extrapolated.

    J = J(h/2) + (J(h/2) − J(h)) / 3 cancels the O(h²) truncation term, which matters for
    strongly curved maps (the simplest walker's DG changes by 1e-2 across a 1e-3 relative
    step); ``|J(h/2) − J(h)|`` estimates the error that remains.

    Parameters
    ----------
    map_fn : callable
        z (n,) -> P(z) (n,) or ``None``.
    x : ndarray, shape (n,)
        Where to differentiate.
    step : float
        The larger relative step h.
    scale : ndarray, shape (n,), optional
        Coordinate scales (default ``max(|x|, 1)``).

    Returns
    -------
    jacobian : ndarray, shape (n, n) or None
        The extrapolated DP (None when the map fails next to ``x``).
    error : float
        max |J(h/2) − J(h)| (scaled by ``scale``: entries of diag(1/s) J diag(s)).
    calls : int
        Map evaluations (4n when the map is defined at all the points; where a perturbed
        point fails, the pair is retried at a 4x smaller step, at most twice).
    """
    sc = coordinate_scale(np.asarray(x, dtype=float), scale)
    calls = 0
    for _ in range(3):  # next to a failure boundary (e.g. flight): retry with a 4x smaller step
        coarse, c1 = fd_jacobian(map_fn, x, step=step, scale=sc, central=True)
        fine, c2 = (None, 0) if coarse is None else fd_jacobian(
            map_fn, x, step=0.5 * step, scale=sc, central=True)
        calls += c1 + c2
        if coarse is not None and fine is not None:
            diff = (fine - coarse) * sc[None, :] / sc[:, None]
            return fine + (fine - coarse) / 3.0, float(np.max(np.abs(diff))), calls
        step *= 0.25
    return None, np.inf, calls


def _fd_column(
    map_fn: MapFunction, x: FloatArray, j: int, h: float, base: FloatArray | None, *, central: bool
) -> FloatArray | None:
    """One column of the FD Jacobian; forward, else backward, or central."""
    e = np.zeros_like(x)
    e[j] = h
    plus = map_fn(x + e)
    if central:
        minus = map_fn(x - e)
        if plus is None or minus is None:
            return None
        return (plus - minus) / (2.0 * h)
    assert base is not None
    if plus is not None:
        return (plus - base) / h
    minus = map_fn(x - e)
    return None if minus is None else (base - minus) / h


def coordinate_scale(x: FloatArray, scale: FloatArray | None) -> FloatArray:
    """Return the positive per-coordinate scale (default ``max(|x|, 1)``)."""
    if scale is None:
        return np.maximum(np.abs(x), 1.0)
    sc = np.asarray(scale, dtype=float)
    if sc.shape != x.shape or np.any(sc <= 0.0):
        raise ValueError("scale must be positive and shaped like x")
    return sc
