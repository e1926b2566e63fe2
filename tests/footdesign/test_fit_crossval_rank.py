"""A bootstrap replicate whose folds leave one distinct stance: the score without a LinAlgError.

The fixture is the joint problem of a fuzz draw's bootstrap replicate (5 stances drawn, four of
them copies of one original stance): leaving those four out keeps 12 rows for 22 columns, and
the normal equations' downdate lost its definiteness to rounding (`cho_factor` raised, and the
foot stage stopped with a traceback).
"""

from pathlib import Path
from types import SimpleNamespace

import numpy as np

from footdesign.fit import crossval, smoothing

DATA = Path(__file__).parent / "data" / "crossval_replicate_not_pd.npz"


def _replicate() -> tuple[SimpleNamespace, np.ndarray, np.ndarray, list[list[int]], float]:
    d = np.load(DATA)
    rows = np.split(d["rows"], np.cumsum(d["sizes"])[:-1])
    folds = [[int(s) for s in f] for f in np.split(d["folds"], np.cumsum(d["fold_sizes"])[:-1])]
    problem = SimpleNamespace(a=d["a"], b=d["b"], rows_of=rows)
    return problem, d["pen"], d["tangent"], folds, float(d["weight"])


def _score_by_svd(problem: SimpleNamespace, pen: np.ndarray, tangent: np.ndarray,
                  folds: list[list[int]], weight: float) -> float:
    """The same score, every fold by numpy's SVD least squares of its kept rows."""
    a, b = problem.a, problem.b
    total = 0.0
    for fold in folds:
        held = np.sort(np.concatenate([problem.rows_of[s] for s in fold]))
        kept = np.ones(b.shape[0], dtype=bool)
        kept[held] = False
        m = a[kept].T @ a[kept] + weight * (pen.T @ pen)
        ridge = smoothing.RIDGE * np.trace(m) / m.shape[0]
        rows = np.vstack([a[kept], np.sqrt(weight) * pen, np.sqrt(ridge) * np.eye(a.shape[1])])
        rhs = np.concatenate([b[kept], np.zeros(rows.shape[0] - kept.sum())])
        theta = np.linalg.lstsq(rows, rhs, rcond=None)[0]
        resid = b[held] - a[held] @ theta
        normal = resid[held < tangent.shape[0]] * tangent[held[held < tangent.shape[0]], 1] \
            - resid[held >= tangent.shape[0]] * tangent[held[held < tangent.shape[0]], 0]
        total += float(np.sum(normal**2))
    return total


def test_the_fixture_leaves_directions_that_only_the_ridge_fixes() -> None:
    problem, pen, _, folds, _ = _replicate()
    held = np.concatenate([problem.rows_of[s] for s in folds[0]])
    kept = np.delete(problem.a, held, axis=0)
    assert kept.shape[0] == 12
    assert np.linalg.matrix_rank(np.vstack([kept, pen])) < problem.a.shape[1]


def test_a_replicate_of_one_distinct_stance_is_scored() -> None:
    problem, pen, tangent, folds, weight = _replicate()
    score = crossval.score(problem, pen, tangent, folds=folds, weight=weight)  # type: ignore[arg-type]
    # the two directions fixed by the ridge alone have singular values ≈ 1e-7 of the largest,
    # so two least-squares solvers agree on the score to ~eps / 1e-7 ≈ 1e-8 relative, up to
    # the two ridges' definitions (the downdated trace vs the kept rows'): 1e-5 bounds both
    assert np.isfinite(score) and score > 0.0
    reference = _score_by_svd(problem, pen, tangent, folds, weight)
    assert abs(score - reference) <= 1e-5 * reference


def test_the_stacked_solve_is_the_cholesky_solve_when_both_work() -> None:
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=(50, 8)), rng.normal(size=50)
    pen = np.diff(np.eye(8), n=2, axis=0)
    m = a.T @ a + 0.3 * (pen.T @ pen)
    ridge = smoothing.RIDGE * np.trace(m) / m.shape[0]
    direct = smoothing.solve_fixed(a, b, pen, 0.3)
    stacked = smoothing.solve_stacked(a, b, pen, 0.3, ridge)
    # a condition number of ~10 for the stacked rows: 1e-12 is rounding alone
    np.testing.assert_allclose(stacked, direct, rtol=1e-12, atol=1e-12 * np.abs(direct).max())
