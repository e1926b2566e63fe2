"""The tangent route's deferred full DG and its multipliers from DG V alone.

:class:`DeferredJacobian` (a full DG or D(G∘G) computed on first call only, on a section of
its own), :func:`tangent_multipliers` and :func:`orbit_multipliers` (the multipliers of a
fixed point or period-2 orbit from the tangent directions' DG alone, Sec. II.G), used by
:mod:`dynamics.analysis.tangent` (which re-exports them) and the slope map's rows.
"""

from __future__ import annotations

import dataclasses
import threading
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from dynamics.analysis.floquet import FloquetMultipliers
from dynamics.analysis.newton import FloatArray
from dynamics.analysis.section import Section


def tangent_multipliers(section: Section, dg_v: FloatArray, basis: FloatArray
                        ) -> FloquetMultipliers:
    """Multipliers at a fixed point from DG V alone: the eigenvalues of Vᵀ DG V (scaled).

    V (n, k) is the tangent basis of :func:`split_basis` (orthonormal in the scaled
    coordinates), ``dg_v`` DG V (n, k). At an exact fixed point DG maps T into itself and
    these are the nontrivial eigenvalues of the completed DG (:func:`completed_jacobian`);
    at Newton's point they differ from them by the coupling of its residual with the columns
    off T (measured on the generator's ``human_foot`` rows: ≤ 3e-7 of max |λ|, the rows'
    documented accuracy 2e-5). The structural zeros are exact, ``matrix`` None (the full DG
    is a :class:`DeferredJacobian`).
    """
    scale = section.scale
    v, x = basis / scale[:, None], dg_v / scale[:, None]
    return _multipliers(section, v.T @ x)


def orbit_multipliers(section: Section, pair: list[tuple[FloatArray, FloatArray]],
                      bases: list[tuple[FloatArray, FloatArray]]) -> FloquetMultipliers:
    """Return a period-2 orbit's multipliers from its two tangent DG steps alone.

    ``pair``: (G, DG V) of the steps from z₁ and z₂, ``bases`` their (V, N)
    (:func:`orbit_bases`): the eigenvalues of V₁ᵀ (DG₂ V₂) V₂ᵀ (DG₁ V₁) (scaled), D(G∘G)
    restricted to T at z₁ (:func:`tangent_multipliers`; on ``human_foot``'s period-2 rows
    within 5e-8 of max |λ| of :func:`orbit_jacobian`'s eigenvalues).
    """
    scale = section.scale
    v1, v2 = (b[0] / scale[:, None] for b in bases)
    x1, x2 = (p[1] / scale[:, None] for p in pair)
    return _multipliers(section, v1.T @ x2 @ v2.T @ x1)


def _multipliers(section: Section, reduced: FloatArray) -> FloquetMultipliers:
    """Return the multipliers of a (k, k) restriction of DG to T, the structural zeros exact."""
    eig = np.linalg.eigvals(reduced)
    eig = eig[np.argsort(-np.abs(eig), kind="stable")]
    return FloquetMultipliers(eig, np.zeros(section.n_structural, dtype=complex))


@dataclass
class DeferredJacobian:
    """A full DG (n, n) computed on first call only: the columns off T cost plain steps.

    The slope map's rows need the full DG (or D(G∘G)) only to predict the next row
    (Newton's starting Jacobian, the slope tangent): not when the next row is solved from an
    earlier map's state. ``compute`` runs on a section of its own (``section`` with a fresh
    tally), once, whichever thread calls first; the value is the same bits as computing it at
    once. :meth:`claim` hands the map calls it spent to one caller.
    """

    section: Section
    compute: Callable[[Section], FloatArray | None]
    _value: list[FloatArray | None] = field(default_factory=list, repr=False)
    _claimed: bool = field(default=False, repr=False)
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False)

    def __call__(self) -> FloatArray | None:
        """Return the DG, computing it the first time (None when a difference step failed)."""
        with self._lock:
            if not self._value:
                own = dataclasses.replace(self.section, failures=Counter(), tally=Counter(),
                                          memo={})
                self._value.append(self.compute(own))
                self.section = own
            return self._value[0]

    def __getstate__(self) -> dict[str, object]:
        """Pickle without the lock (a slope-map direction run in another process)."""
        state = dict(self.__dict__)
        del state["_lock"]
        return state

    def __setstate__(self, state: dict[str, object]) -> None:
        """Unpickle with a lock of its own."""
        self.__dict__.update(state)
        self._lock = threading.Lock()

    @property
    def made(self) -> bool:
        """Whether the DG has been computed (by a first call)."""
        return bool(self._value)

    def claim(self) -> Counter[str]:
        """Return the map calls spent so far not yet claimed (empty before the first call)."""
        with self._lock:
            if not self._value or self._claimed:
                return Counter()
            self._claimed = True
            return Counter(self.section.tally)
