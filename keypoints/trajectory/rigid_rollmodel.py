"""The residuals and analytic Jacobian of the rolling foot fitted to a leg's stances.

Parameter vector: shared by the stances, the rolling coefficients (A, B, ρ₁…ρ_J) of
`keypoints.trajectory.rigid_rolling`, the body-frame shape (K − 1 points; the ankle is the
origin) and the mean height ȳ_g of the line the foot rolls on; then per stance the foot angle's
spline coefficients, the start x₀ and the stance's deviation e from ȳ_g (so y_g = ȳ_g + e).
Residuals, in units of the keypoint noise σ: √w·(p − a − R(γ) d) / σ for every keypoint
coordinate, √λ·Dc / σ for the foot angle's roughness, e / σ_e per stance, ȳ_g / σ_g once
(Gaussian priors about the given ground line y = 0) and ρⱼ / σ_ρ per curvature hat (a sole's
radius of curvature is a fraction of a metre: ≈ 0.3 leg lengths, Adamczyk, Collins & Kuo 2006;
the prior keeps a hat that the data barely reach from taking metres).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from itertools import accumulate

import numpy as np
from scipy import sparse

from keypoints.trajectory.rigid_pose import rotate


@dataclass(frozen=True)
class RollingProblem:
    """One stance's data and the free rigid fit that starts the rolling fit.

    Attributes
    ----------
    points, weights : ndarray, shapes (n, K, 2) and (n, K)
        Keypoints (ankle first) and prior weights (0 where missing).
    gamma_design : ndarray, shape (n, m)
        Foot-angle spline design; ``difference`` (r, m) its penalty differences, ``lam`` the
        smoothing weight chosen on the free fits.
    gamma_coef : ndarray, shape (m,)
    ankle_m : ndarray, shape (n, 2)
        The free fit's smooth ankle.
    sigma_m : float
        Keypoint noise SD.
    """

    points: np.ndarray
    weights: np.ndarray
    gamma_design: np.ndarray
    difference: np.ndarray
    lam: float
    gamma_coef: np.ndarray
    ankle_m: np.ndarray
    sigma_m: float


@dataclass(frozen=True)
class Layout:
    """Where each parameter sits in the vector (see the module docstring)."""

    nc: int
    k: int
    m: tuple[int, ...]

    @property
    def ground(self) -> int:
        """Index of ȳ_g."""
        return self.nc + 2 * (self.k - 1)

    @property
    def n_shared(self) -> int:
        """Number of shared parameters."""
        return self.ground + 1

    @cached_property
    def _starts(self) -> tuple[int, ...]:
        """Each stance block's first index, then the vector's length (summed once)."""
        return tuple(accumulate((m + 2 for m in self.m), initial=self.n_shared))

    def stance_slice(self, s: int) -> slice:
        """Stance ``s``'s block: spline coefficients, x₀, e."""
        start = self._starts[s]
        return slice(start, start + self.m[s] + 2)

    @property
    def size(self) -> int:
        """Length of the vector."""
        return self._starts[-1]

    def shared(self, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Return (coef (nc,), shape (K, 2)) of a parameter vector."""
        shape = np.vstack([np.zeros((1, 2)), v[self.nc:self.ground].reshape(self.k - 1, 2)])
        return v[:self.nc], shape

    def stance(self, v: np.ndarray, s: int) -> tuple[np.ndarray, float, float]:
        """Return (γ spline coefficients, x₀, y_g = ȳ_g + e) of stance ``s``."""
        block = v[self.stance_slice(s)]
        return block[:-2], float(block[-2]), float(v[self.ground] + block[-1])


@dataclass(frozen=True)
class Priors:
    """Prior SDs (m): ȳ_g about 0, each stance's e about 0, each ρⱼ about 0."""

    ground_sd_m: float
    step_sd_m: float
    rho_sd_m: float


def predict(v: np.ndarray, prob: RollingProblem, s: int, basis: object, lay: Layout
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return (ankle (n, 2), γ (n,), shape (K, 2)) of stance ``s``."""
    coef, shape = lay.shared(v)
    c, x0, yg = lay.stance(v, s)
    gamma = prob.gamma_design @ c
    h_cols, _, x_cols = basis.columns(gamma)  # type: ignore[attr-defined]
    return np.column_stack([x0 + x_cols @ coef, yg + h_cols @ coef]), gamma, shape


def _stance_residuals(v: np.ndarray, prob: RollingProblem, s: int, basis: object,
                      lay: Layout, *, priors: Priors) -> np.ndarray:
    """Keypoint residuals, roughness penalty and deviation prior of one stance."""
    ankle, gamma, shape = predict(v, prob, s, basis, lay)
    pred = ankle[:, None] + rotate(shape, gamma)
    r = np.sqrt(prob.weights)[..., None] * np.nan_to_num(prob.points - pred) / prob.sigma_m
    block = v[lay.stance_slice(s)]
    pen = np.sqrt(prob.lam) * (prob.difference @ block[:-2]) / prob.sigma_m
    return np.concatenate([r.ravel(), pen, [block[-1] / priors.step_sd_m]])


def residuals(v: np.ndarray, probs: tuple[RollingProblem, ...], basis: object, lay: Layout,
              priors: Priors) -> np.ndarray:
    """All stances' residuals, then the ȳ_g prior."""
    parts = [_stance_residuals(v, p, s, basis, lay, priors=priors) for s, p in enumerate(probs)]
    return np.concatenate([*parts, [v[lay.ground] / priors.ground_sd_m],
                           v[2:lay.nc] / priors.rho_sd_m])


def _pose_jacobian(v: np.ndarray, prob: RollingProblem, s: int, basis: object, lay: Layout
                   ) -> np.ndarray:
    """d(prediction)/d(parameters) of one stance, shape (n, K, 2, P)."""
    coef, shape = lay.shared(v)
    gamma = prob.gamma_design @ lay.stance(v, s)[0]
    h_cols, dh_cols, x_cols = basis.columns(gamma)  # type: ignore[attr-defined]
    n, k = prob.weights.shape
    sn, cs = np.sin(gamma)[:, None], np.cos(gamma)[:, None]
    jac = np.zeros((n, k, 2, lay.size))
    jac[:, :, 0, :lay.nc] = x_cols[:, None]
    jac[:, :, 1, :lay.nc] = h_cols[:, None]
    for j in range(1, k):  # R(γ) d: ∂/∂d_x = (cos, −sin), ∂/∂d_y = (sin, cos)
        col = lay.nc + 2 * (j - 1)
        jac[:, j, 0, col], jac[:, j, 1, col] = cs[:, 0], -sn[:, 0]
        jac[:, j, 0, col + 1], jac[:, j, 1, col + 1] = sn[:, 0], cs[:, 0]
    # ∂/∂γ: (h, h′) of the ankle (dx_A/dγ = h, dy_A/dγ = h′) plus R′(γ) d
    dgx = (h_cols @ coef)[:, None] - sn * shape[None, :, 0] + cs * shape[None, :, 1]
    dgy = (dh_cols @ coef)[:, None] - cs * shape[None, :, 0] - sn * shape[None, :, 1]
    block = lay.stance_slice(s)
    jac[:, :, 0, block.start:block.stop - 2] = dgx[..., None] * prob.gamma_design[:, None]
    jac[:, :, 1, block.start:block.stop - 2] = dgy[..., None] * prob.gamma_design[:, None]
    jac[:, :, 0, block.stop - 2] = 1.0
    jac[:, :, 1, block.stop - 1] = 1.0
    jac[:, :, 1, lay.ground] = 1.0
    return jac


def jacobian(v: np.ndarray, probs: tuple[RollingProblem, ...], basis: object, lay: Layout,
             priors: Priors) -> np.ndarray:
    """Analytic Jacobian of `residuals`."""
    rows = []
    for s, prob in enumerate(probs):
        jac = _pose_jacobian(v, prob, s, basis, lay)
        jac *= -(np.sqrt(prob.weights) / prob.sigma_m)[:, :, None, None]
        block = lay.stance_slice(s)
        pen = np.zeros((prob.difference.shape[0] + 1, lay.size))
        pen[:-1, block.start:block.stop - 2] = np.sqrt(prob.lam) * prob.difference / \
            prob.sigma_m
        pen[-1, block.stop - 1] = 1.0 / priors.step_sd_m
        rows += [jac.reshape(-1, lay.size), pen]
    last = np.zeros((1 + lay.nc - 2, lay.size))
    last[0, lay.ground] = 1.0 / priors.ground_sd_m
    last[1:, 2:lay.nc] = np.eye(lay.nc - 2) / priors.rho_sd_m
    return np.vstack([*rows, last])


def _local(v: np.ndarray, lay: Layout, s: int) -> tuple[np.ndarray, Layout, np.ndarray]:
    """Stance ``s`` alone: (vector, layout, global column of each local column)."""
    block = lay.stance_slice(s)
    cols = np.concatenate([np.arange(lay.n_shared), np.arange(block.start, block.stop)])
    return v[cols], Layout(lay.nc, lay.k, (lay.m[s],)), cols


def sparse_jacobian(v: np.ndarray, probs: tuple[RollingProblem, ...], basis: object,
                    lay: Layout, priors: Priors) -> sparse.csr_matrix:
    """`jacobian` as a CSR matrix, built stance by stance (linear in the stance count).

    Each stance's rows touch only the shared parameters and that stance's block; the values
    are those of `jacobian`. The nonzeros of all blocks, row by row, make one matrix at once
    (the arrays that stacking one CSR matrix per stance gave, without its per-block cost).
    """
    rows, cols, values, top = [], [], [], 0
    for s, prob in enumerate(probs):
        v_loc, lay_loc, where = _local(v, lay, s)
        dense = jacobian(v_loc, (prob,), basis, lay_loc, priors)[:-(lay.nc - 1)]
        r, c = dense.nonzero()
        rows.append(r + top)
        cols.append(where[c])
        values.append(dense[r, c])
        top += dense.shape[0]
    last = np.zeros((1 + lay.nc - 2, lay.size))
    last[0, lay.ground] = 1.0 / priors.ground_sd_m
    last[1:, 2:lay.nc] = np.eye(lay.nc - 2) / priors.rho_sd_m
    r, c = last.nonzero()
    rows.append(r + top)
    cols.append(c)
    values.append(last[r, c])
    return sparse.csr_matrix((np.concatenate(values), (np.concatenate(rows),
                                                       np.concatenate(cols))),
                             shape=(top + len(last), lay.size))
