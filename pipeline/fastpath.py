"""The run-level cache check: a fully cached run answers without importing the stages' packages.

Importing ``keypoints``, ``footdesign`` and ``dynamics`` (scipy, pandas, matplotlib) costs seconds;
a run in which nothing changed must not pay it. The run's *fingerprint* hashes everything that
determines its files: the source code of the four packages (so any code change falls back to
the stage-by-stage check), the config tables and command-line values, the input files' hashes,
the ``--video`` identity. ``report.json`` records the fingerprint and each stage's key; when they
match and every stage folder and report file is intact, the recorded summary is the answer.
"""

from __future__ import annotations

import functools
import importlib.util
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from pipeline.cache import (
    canonical_json,
    file_sha256,
    files_intact,
    read_manifest_file,
    sha256_text,
    valid_manifest,
)

PACKAGES = ("keypoints", "footdesign", "dynamics", "pipeline")
REPORT_MANIFEST = "report.json"


@functools.cache
def code_fingerprint(packages: tuple[str, ...] = PACKAGES) -> str:
    """Hash the ``.py`` files of the packages, found without importing (executing) them.

    Computed once per process (the run fingerprint and the report's row keys use it).
    """
    hashes: dict[str, str] = {}
    for package in packages:
        spec = importlib.util.find_spec(package)
        if spec is None or not spec.submodule_search_locations:
            hashes[package] = "missing"
            continue
        for location in spec.submodule_search_locations:
            root = Path(location)
            for path in sorted(root.rglob("*.py")):
                hashes[f"{package}/{path.relative_to(root).as_posix()}"] = file_sha256(path)
    return sha256_text(canonical_json(hashes))


def run_fingerprint(payload: Mapping[str, Any]) -> str:
    """Return the fingerprint of a run: its request ``payload`` plus the code fingerprint."""
    return sha256_text(canonical_json({"request": dict(payload), "code": code_fingerprint()}))


def cached_summary(run_dir: Path, fingerprint: str) -> dict[str, Any] | None:
    """Return ``report.json`` when the whole run is on disk for ``fingerprint``, else None.

    The report's files and every stage folder it names are checked (files present, sha256 as
    recorded, stage key as recorded).
    """
    report = read_manifest_file(run_dir / REPORT_MANIFEST)
    if report is None or report.get("fingerprint") != fingerprint:
        return None
    if not files_intact(run_dir, report["files"]):
        return None
    keys = report.get("stage_keys")
    if not isinstance(keys, dict) or not keys:
        return None
    for stage, key in keys.items():
        if valid_manifest(run_dir / stage, key) is None:
            return None
    return report
