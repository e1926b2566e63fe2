"""Which config table binds onto which parameter dataclasses, and how (`pipeline.stages`).

Each stage's ``[name]`` table (and the command line's overrides) maps onto the packages' own
frozen parameter dataclasses (`pipeline.config.bind_table`); a mistake in a table is a
`ConfigError` naming the file and the table.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from dynamics import SearchSettings
from footdesign import FitParams, PlausibilityParams
from keypoints import CleanParams, FilterParams, ReadParams, TrajectoryParams
from pipeline.config import bind_table
from pipeline.errors import PipelineError, user_error_types
from pipeline.params import DesignParams, GaitParams


def bind_stage(
    name: str,
    types: Mapping[str, type],
    tables: Mapping[str, Any],
    overrides: Mapping[str, Any],
    config_path: Path | None,
) -> dict[str, Any]:
    """Bind the ``[name]`` table and command-line overrides onto a stage's dataclasses."""
    errors = tuple(e for e in user_error_types() if e not in (OSError, PipelineError))
    where = table_where(name, config_path)
    return bind_table(types, tables.get(name, {}), overrides.get(name, {}), where, errors)


def table_where(name: str, config_path: Path | None) -> str:
    """Return the prefix of a config table's error messages, e.g. ``study.toml [gait]``."""
    return f"{config_path} [{name}]" if config_path else f"[{name}]"


def table_types(*, foot_given: bool = False) -> dict[str, dict[str, type]]:
    """Return, per config table, the parameter dataclasses its keys go to (part → class)."""
    if foot_given:
        return {"gait": gait_parts(), "design": {"design": DesignParams}}
    return {
        "keypoints": {"read": ReadParams, "clean": CleanParams},
        "trajectory": {"filter": FilterParams, "stances": TrajectoryParams},
        "foot": {"fit": FitParams, "plausibility": PlausibilityParams},
        "gait": gait_parts(),
        "design": {"design": DesignParams},
    }  # fmt: skip


def gait_parts() -> dict[str, type]:
    """Return the ``[gait]`` table's dataclasses: study sizes and biped, search settings."""
    return {"study": GaitParams, "search": SearchSettings}
