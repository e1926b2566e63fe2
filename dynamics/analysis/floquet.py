"""Floquet multipliers of a fixed point from the Jacobian of its return map.

The multipliers are the eigenvalues of DG restricted to the free coordinates of the section
(DESIGN §4). When the free coordinates have more dimensions than the section the map lands on
(e.g. the toe-off condition F_N = 0 and the trailing foot's rolling constraints fix some
coordinates of every *image*), DG has rank at most the section's dimension and the surplus
eigenvalues are structural zeros: the map forgets those directions in one step. They are split
off by count (the analytic rank deficiency), never by a magnitude threshold, and reported
separately so that a real but small multiplier is never mistaken for one.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from dynamics.analysis.newton import FloatArray

ComplexArray = np.ndarray


@dataclass(frozen=True)
class FloquetMultipliers:
    """Eigenvalues of DG on the section.

    Attributes
    ----------
    nontrivial : ndarray of complex, shape (k,)
        The multipliers that decide stability, by decreasing modulus.
    structural : ndarray of complex, shape (n - k,)
        The eigenvalues that vanish by construction (rank deficiency of DG), for the record.
    matrix : ndarray, shape (n, n), or None
        The DG they are the eigenvalues of (a continuation's next Newton starts from it).
    """

    nontrivial: ComplexArray
    structural: ComplexArray
    matrix: FloatArray | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        if self.nontrivial.ndim != 1 or self.structural.ndim != 1:
            raise ValueError("multipliers must be 1-D arrays")

    @classmethod
    def none(cls) -> FloquetMultipliers:
        """Return the empty set of multipliers (a gait that was not found)."""
        return cls(np.empty(0, complex), np.empty(0, complex))

    @property
    def max_abs(self) -> float:
        """Largest modulus of the nontrivial multipliers (0 when there are none)."""
        return float(np.max(np.abs(self.nontrivial))) if self.nontrivial.size else 0.0

    @property
    def has_flip(self) -> bool:
        """Whether a real nontrivial multiplier lies below −1 (a flip instability)."""
        z = self.nontrivial
        return bool(np.any((np.abs(z.imag) < 1e-9) & (z.real < -1.0)))

    @property
    def stable(self) -> bool:
        """All nontrivial multipliers strictly inside the unit circle."""
        return self.max_abs < 1.0

    def as_pairs(self) -> list[list[float]]:
        """Nontrivial multipliers as ``[re, im]`` pairs (the JSON form of DESIGN §7)."""
        return [[float(z.real), float(z.imag)] for z in self.nontrivial]


def floquet_multipliers(jacobian: FloatArray, *, n_structural: int = 0) -> FloquetMultipliers:
    """Split the eigenvalues of a return-map Jacobian into nontrivial and structural ones.

    Parameters
    ----------
    jacobian : ndarray, shape (n, n)
        DG on the free coordinates at the fixed point.
    n_structural : int
        How many eigenvalues vanish by construction (n minus the section's dimension); the
        ``n_structural`` eigenvalues of smallest modulus are set apart.

    Returns
    -------
    FloquetMultipliers
        Sorted by decreasing modulus within each group.
    """
    jac = np.asarray(jacobian, dtype=float)
    if jac.ndim != 2 or jac.shape[0] != jac.shape[1]:
        raise ValueError(f"jacobian must be square, got {jac.shape}")
    if not 0 <= n_structural <= jac.shape[0]:
        raise ValueError("n_structural must be between 0 and n")
    eig = np.linalg.eigvals(jac)
    eig = eig[np.argsort(-np.abs(eig), kind="stable")]
    k = jac.shape[0] - n_structural
    return FloquetMultipliers(nontrivial=eig[:k], structural=eig[k:], matrix=jac.copy())


def subspace_multipliers(dg_v: FloatArray, basis: FloatArray) -> NDArray[np.complex128]:
    """Eigenvalues of DG restricted to an invariant subspace, from DG V alone.

    When DG maps into span V (the gait map's image lies on the section's constraint manifold,
    whose tangent space at the fixed point V spans: :mod:`dynamics.analysis.section`), DG V =
    V A with A = V⁺ (DG V) (k, k), and the nonzero eigenvalues of DG are those of A: k
    propagated directions instead of n (``gait_map(..., directions=V)``).

    Parameters
    ----------
    dg_v : ndarray, shape (n, k)
        DG V on the free coordinates.
    basis : ndarray, shape (n, k)
        V, full column rank.

    Returns
    -------
    ndarray, shape (k,), complex
        Sorted by decreasing modulus.
    """
    dgv, v = np.asarray(dg_v, dtype=float), np.asarray(basis, dtype=float)
    if dgv.ndim != 2 or dgv.shape != v.shape or v.shape[1] > v.shape[0]:
        raise ValueError(f"dg_v and basis must both be (n, k), k <= n; got {dgv.shape}, "
                         f"{v.shape}")
    a = np.linalg.lstsq(v, dgv, rcond=None)[0]
    eig = np.linalg.eigvals(a)
    return np.asarray(eig[np.argsort(-np.abs(eig), kind="stable")], dtype=np.complex128)
