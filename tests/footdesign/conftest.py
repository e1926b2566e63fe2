"""Fixtures shared by the foot-fit tests: the round trip several files read, fitted once."""

from __future__ import annotations

import warnings
from collections.abc import Callable

import pytest

from footdesign import FitWarning, FootFit, fit_foot_stances
from footdesign.fit.synthetic import rocker_foot, stance_set


@pytest.fixture(scope="session")
def rocker_fit() -> Callable[[int], FootFit]:
    """The default fit (30-replicate bootstrap) of ``stance_set(rocker_foot(), 1.5 mm, seed)``.

    The five-stance, 1.5 mm round trip of the rocker foot that `test_fit_stances`,
    `test_fit_targets`, `test_fit_plausibility`, `test_fit_confidence` and
    `test_fit_verdict_margin` each read, computed once per seed per session (the fit is
    deterministic: its bootstrap seed is `FitParams`'s). Its `FitWarning` lines are left
    unsaid: no test of them reads this fit. Callers must not modify the fit's arrays.
    """
    done: dict[int, FootFit] = {}

    def fit(seed: int) -> FootFit:
        if seed not in done:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", FitWarning)
                done[seed] = fit_foot_stances(stance_set(rocker_foot(), noise_m=0.0015,
                                                         seed=seed))
        return done[seed]
    return fit
