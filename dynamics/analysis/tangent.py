"""The tangent space of the section's constraint manifold: where every image of G lies.

Every image of the gait map starts single stance just after toe-off (compliant legs) or heel
strike (rigid legs), so it satisfies, besides the stance foot's rolling that
:meth:`dynamics.analysis.section.Section.lift` builds in, the conditions of that event on the
new swing foot (the trailing foot that has just left the ground):

* its lowest point is on the ground: y_A1 + L1 cos θ − L2 cos ψ − h(−ψ) = 0 (Eq. 19, y row);
* compliant legs only: it still rolls, ċ = Πᵀ q̇ = 0 on its two rows (Eq. 19 differentiated),
  and it carries no load: F_N2 = 0 of the double-stance dynamics at that state (the toe-off
  event, Sec. II.F).

These c(z) (1 or 4 functions of the free coordinates z) are closed form, so their Jacobian is
a central difference at ``CONSTRAINT_STEP`` of the coordinate scales (truncation ~1e-12,
rounding ~1e-10: no integration). The manifold M = {c = 0} has dimension n − n_structural and
DG maps into its tangent space at G(z); at a fixed point the tangent space T = null Dc(z*) is
invariant under DG and holds its nontrivial multipliers (:func:`dynamics.analysis.floquet.
subspace_multipliers`), so DG·V (k = n − n_structural propagated directions) suffices for them.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from dynamics.analysis.deferred_jacobian import (
    DeferredJacobian,
    orbit_multipliers,
    tangent_multipliers,
)
from dynamics.analysis.newton import FloatArray
from dynamics.analysis.section import Section
from dynamics.model.constraints import foot_arrays, residual_k, support4
from dynamics.model.models import body_vector, is_rigid
from dynamics.model.phases import DSP, rhs
from dynamics.simulation.step import StepResult

__all__ = ["CONSTRAINT_STEP", "FORWARD_TIGHTENING", "SENSITIVITY_TIGHTENING", "DeferredJacobian",
           "completed_jacobian", "deferred_completion", "deferred_orbit_jacobian",
           "image_constraints", "orbit_bases", "orbit_jacobian", "orbit_multipliers",
           "restricted_jacobian", "split_basis", "step_jacobian", "tangent_basis",
           "tangent_jacobian", "tangent_multipliers", "tangent_rtol", "tangent_step"]

CONSTRAINT_STEP = 1e-6
"""Central-difference step of Dc, relative to :attr:`Section.scale`."""

SENSITIVITY_TIGHTENING = 0.3
"""The tangent directions' error is controlled at this fraction of the section's rtol. With 4 of
the 8 columns the step control lets their error grow: on ``foot_example.csv`` at −2.25° the
multipliers were 7.4e-5 (of max |λ|) from an rtol-1e-11 reference, against 6.1e-6 for the full
DG; at 0.3 rtol 5.9e-6, for 6 % more CPU (on the bundled example's foot 3–5e-7 either way)."""
FORWARD_TIGHTENING = 0.3
"""The same fraction with forward differences (``SearchSettings.floquet_differences``; the slope
map's rows at |λ| ≥ 3). At rtol 1e-9 on the bundled example's foot 1.0 and 0.3 gave the same
multipliers' error (1.0–1.3e-6 of max |λ|; 31 930 against 36 550 right-hand sides); at the rows'
1e-8 the looser control lets the error grow: at −3.5° 4.8e-6 at 1.0, 4.6e-7 at 0.3 (14 288
against 15 694 right-hand sides; central 8.9e-7, 27 734), so 0.3 as for central differences."""


def image_constraints(section: Section, z: FloatArray) -> FloatArray:
    """c(z) (n_structural,) of the module docstring (m, m/s, N): zero on every image of G."""
    x = section.lift(z)
    fh, fc = foot_arrays(section.foot)
    th, l1, ps, l2 = x[2], x[3], x[4], x[5]
    clearance = x[1] + l1 * math.cos(th) - l2 * math.cos(ps) - support4(fh, fc, -ps)[0]
    if is_rigid(section.walker):
        return np.array([clearance])
    hip_x = x[0] + l1 * math.sin(th)
    refs = (x[0] - support4(fh, fc, th)[3], hip_x + l2 * math.sin(ps) - support4(fh, fc, -ps)[3])
    rates = residual_k(fh, fc, x, refs, 2)[1]
    y = np.array([th, l1, ps, l2, x[8], x[9], x[10], x[11], 0.0])
    env = (body_vector(section.walker), fh, fc, np.array([refs[0], refs[1], 0.0]))
    dy, lam = np.empty(9), np.empty(4)
    rhs(DSP, env, y, dy, lam)
    return np.array([clearance, rates[2], rates[3], lam[3]])


def split_basis(section: Section, z: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Bases of T = null Dc(z) (n, k) and of its complement (n, n_structural), k = n − n_s.

    Together orthonormal in the scaled coordinates z / :attr:`Section.scale` (the columns of
    diag(scale)⁻¹ [V N] are), the metric in which DG is conditioned; N spans the gradients of
    the constraints there.

    Parameters
    ----------
    section : Section
    z : (n,) ndarray
        Free coordinates on (or within Newton's tolerance of) the manifold.

    Returns
    -------
    tangent, normal : ndarray
        V (n, k) and N (n, n_structural), in the free coordinates.
    """
    scale = section.scale
    zs = np.asarray(z, dtype=float)
    cols = []
    for j in range(zs.size):
        dz = np.zeros(zs.size)
        dz[j] = CONSTRAINT_STEP * scale[j]
        plus, minus = image_constraints(section, zs + dz), image_constraints(section, zs - dz)
        cols.append((plus - minus) / (2.0 * CONSTRAINT_STEP))
    dc = np.column_stack(cols)  # ∂c/∂(z / scale)
    dc /= np.maximum(np.abs(dc).max(axis=1, keepdims=True), np.finfo(float).tiny)
    rows = np.linalg.svd(dc)[2] * scale[None, :]
    k = section.n_structural
    return np.asarray(rows[k:].T, dtype=float), np.asarray(rows[:k].T, dtype=float)


def tangent_basis(section: Section, z: FloatArray) -> FloatArray:
    """V (n, k): the tangent basis of :func:`split_basis`."""
    return split_basis(section, z)[0]


def tangent_jacobian(section: Section, z: FloatArray, step: float,
                     forward_step: float | None = None) -> tuple[FloatArray, FloatArray] | None:
    """G(z) and DG(z) from k = n − n_structural propagated directions and n_s differences.

    DG V is exact (variational equations along the tangent basis V of :func:`split_basis`);
    DG N, the columns off T — which matter only for points off the manifold (a Newton start,
    a slope predictor), not for the multipliers — are forward differences of plain steps
    (:func:`completed_jacobian`).

    Parameters
    ----------
    section : Section
    z : (n,) ndarray
        A fixed point (within Newton's tolerance of the manifold).
    step : float
        Relative forward-difference step along the unit normal directions (scaled).
    forward_step : float, optional
        The variational equations' forward-difference rule (``gait_map``); None: central.

    Returns
    -------
    tuple of ndarray or None
        G(z) (n,) and DG (n, n); None when a step fails or an event grazes.
    """
    res, bases = tangent_step(section, z, forward_step)
    return step_jacobian(section, z, (res, bases), step)


def tangent_step(section: Section, z: FloatArray, forward_step: float | None = None, *,
                 record: bool = False) -> tuple[StepResult, tuple[FloatArray, FloatArray]]:
    """One step from ``z`` with DG along T (recorded if asked), and the bases (V, N) at ``z``.

    The step of :func:`tangent_jacobian` (its error controlled at :func:`tangent_rtol`); a
    recorded one integrates the same steps (the plausibility check and the friction steps of
    a slope-map row read it: :func:`dynamics.analysis.candidates.candidate`).
    """
    bases = split_basis(section, z)
    res = section.steps_in_threads([section.lift(z)], record=record, jacobian=True,
                                   directions=bases[0],
                                   sensitivity_rtol=tangent_rtol(section, forward_step),
                                   forward_step=forward_step)[0]
    return res, bases


def step_jacobian(section: Section, z: FloatArray,
                  taken: tuple[StepResult, tuple[FloatArray, FloatArray]], step: float
                  ) -> tuple[FloatArray, FloatArray] | None:
    """G(z) and DG(z) of a :func:`tangent_step` already taken (``taken``: it and its bases)."""
    out = section.free_jacobian(taken[0])
    if out is None:
        return None
    dg = completed_jacobian(section, z, out, taken[1], step)
    return None if dg is None else (out[0], dg)


def tangent_rtol(section: Section, forward_step: float | None = None) -> float:
    """Return the rtol of the tangent directions' error control.

    ``SENSITIVITY_TIGHTENING`` of the section's rtol, ``FORWARD_TIGHTENING`` with a
    ``forward_step`` (forward differences).
    """
    return (SENSITIVITY_TIGHTENING if forward_step is None else FORWARD_TIGHTENING) * section.rtol


def completed_jacobian(section: Section, z: FloatArray, out: tuple[FloatArray, FloatArray],
                       bases: tuple[FloatArray, FloatArray], step: float) -> FloatArray | None:
    """DG(z) (n, n) from G(z) and DG V (``out``) and forward differences along N.

    DG N = (G(z + h N) − G(z)) / h at the relative ``step`` h (√rtol: error ~√rtol of the
    column), n_structural plain steps side by side (`Section.images`). Both parts are
    projected on the tangent space at G(z), where every image of G near z lies, so at a fixed
    point the result has exactly n_structural zero eigenvalues and its others are those of
    V⁺ DG V
    (:func:`dynamics.analysis.floquet.subspace_multipliers`). In the scaled coordinates
    ([V N] orthonormal, W the orthonormal tangent basis at G(z)):
    DG = W Wᵀ [DG V, DG N] [V N]ᵀ. None when a difference step fails.
    """
    tangent, normal = bases
    moved = section.images([z + step * n_dir for n_dir in normal.T])  # side by side
    if any(m is None for m in moved):
        return None
    cols = [out[1], *(((m - out[0]) / step)[:, None] for m in moved if m is not None)]
    scale = section.scale
    basis = np.hstack([tangent, normal]) / scale[:, None]  # orthonormal
    image = tangent_basis(section, out[0]) / scale[:, None]  # T at G(z), where DG maps
    dg_s = image @ image.T @ (np.hstack(cols) / scale[:, None]) @ basis.T
    return np.asarray(dg_s * scale[:, None] / scale[None, :], dtype=float)


def restricted_jacobian(section: Section, dg_v: FloatArray, basis: FloatArray) -> FloatArray:
    """DG restricted to T: DG P (n, n) from DG V (n, k), P the projection on T along N.

    Exact on vectors in T — such as the columns of DG at the previous point of an orbit,
    which maps into T here — and zero on the complement (scaled coordinates, [V N]
    orthonormal: DG P = (DG V) Vᵀ).
    """
    scale = section.scale
    dg_s = (dg_v / scale[:, None]) @ (basis / scale[:, None]).T
    return np.asarray(dg_s * scale[:, None] / scale[None, :], dtype=float)


def orbit_bases(section: Section, zs: list[FloatArray]) -> list[tuple[FloatArray, FloatArray]]:
    """:func:`split_basis` at each point of a period-2 orbit (the steps' ``directions``)."""
    return [split_basis(section, z) for z in zs]


def orbit_jacobian(section: Section, z1: FloatArray,
                   outs: list[tuple[FloatArray, FloatArray] | None],
                   bases: list[tuple[FloatArray, FloatArray]], step: float
                   ) -> FloatArray | None:
    """D(G∘G)(z₁) = DG(z₂) P₂ DG(z₁) of a period-2 orbit from its two tangent DG steps.

    ``outs``: (G, DG V) of the steps from z₁ and z₂ (``Section.with_jacobians`` or
    ``free_jacobian`` with ``directions`` the tangent bases ``bases`` of :func:`orbit_bases`).
    DG(z₁) maps into T at z₂, so DG(z₂) is needed on T only (:func:`restricted_jacobian`, no
    differences); DG(z₁) is completed off T (:func:`completed_jacobian`: n_structural plain
    steps), as a Newton start on G∘G needs. None when a step failed.
    """
    if outs[0] is None or outs[1] is None:
        return None
    first = completed_jacobian(section, z1, outs[0], bases[0], step)
    if first is None:
        return None
    return restricted_jacobian(section, outs[1][1], bases[1][0]) @ first


def deferred_completion(section: Section, z: FloatArray,
                        taken: tuple[StepResult, tuple[FloatArray, FloatArray]], step: float
                        ) -> DeferredJacobian:
    """DG(z) of a :func:`tangent_step` taken, completed off T when first asked for.

    :func:`step_jacobian`, or — when its difference steps fail — the full DG step
    (:meth:`Section.with_jacobian`), as the eager route does.
    """
    return DeferredJacobian(section, functools.partial(_completed_dg, z, taken, step))


def deferred_orbit_jacobian(section: Section, z1: FloatArray,
                            pair: list[tuple[FloatArray, FloatArray]],
                            bases: list[tuple[FloatArray, FloatArray]], step: float
                            ) -> DeferredJacobian:
    """D(G∘G)(z₁) of :func:`orbit_jacobian` from the orbit's two DG steps, when asked for."""
    return DeferredJacobian(section, functools.partial(_orbit_dg, z1, pair, bases, step))


def _completed_dg(z: FloatArray, taken: tuple[StepResult, tuple[FloatArray, FloatArray]],
                  step: float, own: Section) -> FloatArray | None:
    """Return the DG of :func:`deferred_completion` on the deferred object's own section."""
    out = step_jacobian(own, z, taken, step) or own.with_jacobian(z)
    return None if out is None else out[1]


def _orbit_dg(z1: FloatArray, pair: list[tuple[FloatArray, FloatArray]],
              bases: list[tuple[FloatArray, FloatArray]], step: float, own: Section
              ) -> FloatArray | None:
    """Return :func:`deferred_orbit_jacobian`'s D(G∘G) on the deferred object's section."""
    return orbit_jacobian(own, z1, list(pair), bases, step)
