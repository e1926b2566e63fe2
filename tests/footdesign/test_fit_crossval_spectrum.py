"""A fold that keeps copies of one stance only: its score on the whole λ grid, as by SVD.

The fixture (``data/crossval_replicate_not_pd.npz``, a fuzz draw's bootstrap replicate: five
stances drawn, four of them copies of one) has two folds. Leaving the fifth stance out keeps
the four copies: their rows lack rank (directions only the ridge fixes), the Cholesky factor of
their normal equations has a condition number ~1e7, and the spectrum of the roughness in its
metric spans 20 decades (max μ 6.9e19). One of the roughness' four null directions then came
out of ``eigh`` with μ = 1.9e3 instead of 0, and the fold's score at the grid's large λ was off
by up to a factor 2.6 (a spurious minimum where the true score is flat) — silently.

Known fault, not fixed (issue 9 campaign, s46): setting the f − rank(L) smallest μ to 0 (exact
by Sylvester's law of inertia: R⁻ᵀ LᵀL R⁻¹ is congruent to LᵀL) fixes this fixture, but on a
single stance the spectrum spans 1e16–1e22 and its smallest μ are all below ``eigh``'s
resolution f ε max μ (~1e8): that guard moved `test_fit_roundtrip`'s toe-pivot round trip past
its bound (mean toe-end error 5.1° against 6.2° without pivots; the bound is half), and zeroing
every μ under f ε max μ moved its discrepancy round trip (RMS 1.12 σ̂, bound 1.05). The cure is
a spectrum that does not go through R⁻¹ (the generalised SVD of (A, L), Hansen 1998, ch. 2).
The two tests below are strict xfails: they start to pass, and fail as xfails, when that is
done.
"""

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from footdesign.fit import crossval, smoothing

DATA = Path(__file__).parent / "data" / "crossval_replicate_not_pd.npz"


def _fixture() -> tuple[SimpleNamespace, np.ndarray, np.ndarray, list[list[int]]]:
    d = np.load(DATA)
    rows = np.split(d["rows"], np.cumsum(d["sizes"])[:-1])
    folds = [[int(s) for s in f] for f in np.split(d["folds"], np.cumsum(d["fold_sizes"])[:-1])]
    return SimpleNamespace(a=d["a"], b=d["b"], rows_of=rows), d["pen"], d["tangent"], folds


def _fold_error_by_svd(problem: SimpleNamespace, pen: np.ndarray, tangent: np.ndarray,
                       fold: list[int], weights: np.ndarray) -> np.ndarray:
    """`crossval.fold_error` from the stacked rows [A; √λ L; √ridge I], numpy's SVD, per λ."""
    held = np.sort(np.concatenate([problem.rows_of[s] for s in fold]))
    kept = np.ones(problem.b.shape[0], dtype=bool)
    kept[held] = False
    a_t, n = problem.a[kept], tangent.shape[0]
    ridge = smoothing.RIDGE * np.trace(a_t.T @ a_t) / a_t.shape[1]  # as `smoothing.factor`
    out = []
    for weight in weights:
        rows = np.vstack([a_t, np.sqrt(weight) * pen, np.sqrt(ridge) * np.eye(a_t.shape[1])])
        rhs = np.concatenate([problem.b[kept], np.zeros(rows.shape[0] - a_t.shape[0])])
        resid = problem.b[held] - problem.a[held] @ np.linalg.lstsq(rows, rhs, rcond=None)[0]
        x = held < n
        normal = resid[x] * tangent[held[x], 1] - resid[~x] * tangent[held[x], 0]
        out.append(float(np.sum(normal**2)))
    return np.array(out)


def test_the_fold_keeping_copies_of_one_stance_lacks_rank() -> None:
    problem, _, _, folds = _fixture()
    assert folds[1] == [4]
    kept = np.delete(problem.a, problem.rows_of[4], axis=0)
    m = kept.T @ kept
    m[np.diag_indices_from(m)] += smoothing.RIDGE * np.trace(m) / m.shape[0]
    assert np.linalg.cond(m) > 1e13


SPECTRUM_FAULT = pytest.mark.xfail(
    strict=True, reason="the roughness' null space gets μ ≈ 1.9e3 from eigh (not fixed)")


@SPECTRUM_FAULT
def test_each_fold_scores_as_the_svd_solve_on_the_whole_grid() -> None:
    problem, pen, tangent, folds = _fixture()
    free = np.ones(problem.a.shape[1], dtype=bool)
    weights = smoothing.weight_grid(problem.a, pen)
    for fold in folds:
        spectral = crossval.fold_error(problem, pen, free, fold,  # type: ignore[arg-type]
                                       weights=weights, tangent=tangent)
        reference = _fold_error_by_svd(problem, pen, tangent, fold, weights)
        # the folds are ill determined: on the 12-row fold two backward-stable LAPACK least
        # squares (gelsd, gelsy) disagree by up to 4e-3 at large λ; the fault was 1.6 (and
        # 0.3 already at λ = 1e-4 of the grid's top)
        np.testing.assert_allclose(spectral, reference, rtol=1e-2)


@SPECTRUM_FAULT
def test_the_roughness_null_space_is_not_shrunk() -> None:
    problem, pen, _, _ = _fixture()
    kept = np.delete(problem.a, problem.rows_of[4], axis=0)
    _, mu, _ = smoothing.factor(kept, pen)
    # the roughness rows (q, 22) leave 22 − rank(L) directions unpenalised: μ = 0 there
    assert np.sum(mu == 0.0) >= pen.shape[1] - np.linalg.matrix_rank(pen)
