"""What a recomputed stage may start from in its own last output (`Stage.warm_start`).

The gait stage's search is the first half-second of ``--force gait`` (issue 11): from the
seeds it takes ≈ 50 map calls, from the previous run's fixed point 3 (Newton converges at once
on the same foot; on a similar one in a few iterations). A hint is only ever a starting point:
`dynamics.find_limit_cycle` checks the gait it leads to like any other and falls back to the
search from the seeds. It is read only when the previous output was made with the same
parameters (walker, slope, search settings, study): another walker's gait could lead Newton
to another branch than the search would take.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dynamics.model.state import STATE_NAMES
from pipeline.cache import canonical_json, read_manifest


def previous_fixed_point(folder: Path, params: Any) -> NDArray[np.float64] | None:
    """Return the fixed point of the gait last written to ``folder``, if it may seed this one.

    Parameters
    ----------
    folder : Path
        The gait stage's folder (``<data>/<video>/gait``).
    params : Any
        This run's gait-stage parameters (the stage's ``params``).

    Returns
    -------
    (12,) ndarray or None
        The previous ``gait.json`` fixed point (DESIGN §7 order) when its manifest records the
        same parameters and a gait was found; None otherwise (no folder, another walker or
        search, no gait, unreadable files: the search from the seeds then runs as usual).
    """
    manifest = read_manifest(folder)
    if manifest is None or canonical_json(manifest.get("params")) != canonical_json(params):
        return None
    try:
        gait = json.loads((folder / "gait.json").read_text(encoding="utf-8"))
        state = np.array([float(gait["fixed_point"][k]) for k in STATE_NAMES])
    except (OSError, ValueError, KeyError, TypeError):
        return None
    return state if gait.get("found") is True and np.all(np.isfinite(state)) else None
