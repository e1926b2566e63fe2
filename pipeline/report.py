"""``report.md``, the figures and ``report.json`` in the run folder, cached like a stage.

The report's key covers its version, the output hashes of every stage of the run and the
``--video`` file's fingerprint. ``report.json`` (key, files with hashes, summary rows) is written
last; a fully cached run reads the summary from it and draws nothing. A report that is written
again (``--force gait``) takes the summary rows of each stage whose output and code did not change
from the last ``report.json`` (``stage_rows``: key and rows per stage) instead of loading that
stage's artifact (the keypoints and trajectory artifacts: pandas, 0.2 s).
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Any

from pipeline.cache import (
    canonical_json,
    file_fingerprint,
    file_sha256,
    read_manifest_file,
    sha256_text,
    valid_manifest_file,
    write_json_atomic,
)
from pipeline.fastpath import code_fingerprint
from pipeline.runner import Reporter, RunResult
from pipeline.summary import Row, markdown_table, stage_rows

REPORT_VERSION = "4"  # 2: instability, failed starts, period-2 row; 3: slip onset, fit convergence;
# 4: the slope map (row and figure), the design (rows and figure); report.json "figure_keys"
# (each figure's own key: a figure whose stages did not change is reused, not redrawn)
REPORT_MANIFEST = "report.json"  # also read by pipeline.fastpath
REPORT_NAME = "report.md"


def report_key(result: RunResult, video: Path | None) -> str:
    """Return the report's cache key."""
    hashes = {name: record.output_hash for name, record in result.records.items()}
    payload = {
        "version": REPORT_VERSION,
        "stages": hashes,
        "video": None if video is None else file_fingerprint(video),
    }
    return sha256_text(canonical_json(payload))


def write_report(
    result: RunResult, *, video: Path | None, reporter: Reporter, fingerprint: str | None = None
) -> tuple[Path, list[tuple[str, str]]]:
    """Write (or take from the cache) the figures, ``report.md`` and ``report.json``.

    ``fingerprint`` (`pipeline.fastpath.run_fingerprint`) is recorded so that the next identical
    run can answer from ``report.json`` alone.

    Returns
    -------
    (Path, list of (str, str))
        The report's path and the summary rows.
    """
    from pipeline.figures.registry import render_figures  # matplotlib: only when drawing

    run_dir = result.run_dir
    key = report_key(result, video)
    stage_keys = {name: record.key for name, record in result.records.items()}
    manifest = valid_manifest_file(run_dir / REPORT_MANIFEST, key)
    if manifest is not None:
        reporter.detail(f"report: cached ({run_dir / REPORT_NAME})")
        rows = [(str(a), str(b)) for a, b in manifest["summary"]]
        if manifest.get("fingerprint") != fingerprint:
            manifest.update(fingerprint=fingerprint, stage_keys=stage_keys)
            write_json_atomic(run_dir / REPORT_MANIFEST, manifest)
        return run_dir / REPORT_NAME, rows
    last = read_manifest_file(run_dir / REPORT_MANIFEST)
    keys = row_keys(result)
    per_stage = stage_rows(result, reusable_rows(last, keys))
    rows = [*(row for stage in per_stage.values() for row in stage), ("files", str(run_dir))]
    tmp = Path(tempfile.mkdtemp(dir=run_dir, prefix=".report.tmp-"))
    try:
        figures, figure_keys = render_figures(result, tmp, video=video,
                                              previous=previous_figures(run_dir, last))
        (tmp / REPORT_NAME).write_text(render_markdown(run_dir.name, rows, figures), "utf-8")
        extra = {"fingerprint": fingerprint, "stage_keys": stage_keys,
                 "figure_keys": figure_keys,
                 "stage_rows": {name: {"key": keys[name], "rows": stage}
                                for name, stage in per_stage.items()}}
        _publish(tmp, run_dir, {"key": key, "version": REPORT_VERSION, "summary": rows, **extra})
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    reporter.detail(f"report: written ({run_dir / REPORT_NAME})")
    return run_dir / REPORT_NAME, rows


def row_keys(result: RunResult) -> dict[str, str]:
    """Return each stage's summary-rows key: its output hash, the code and the report version.

    The code (`pipeline.fastpath.code_fingerprint`: the four packages' sources) is part of it:
    the rows are computed by the summary and the artifacts' classes from the stage's files.
    """
    code = code_fingerprint()
    return {name: sha256_text(canonical_json({"version": REPORT_VERSION, "stage": name,
                                              "output": record.output_hash, "code": code}))
            for name, record in result.records.items()}


def reusable_rows(last: dict[str, Any] | None, keys: dict[str, str]) -> dict[str, list[Row]]:
    """Return the last report's rows of the stages whose row key is unchanged (`row_keys`)."""
    recorded = (last or {}).get("stage_rows")
    if not isinstance(recorded, dict):
        return {}
    return {name: [(str(a), str(b)) for a, b in entry["rows"]]
            for name, entry in recorded.items()
            if isinstance(entry, dict) and name in keys and entry.get("key") == keys[name]}


def previous_figures(run_dir: Path, manifest: dict[str, Any] | None = None) -> dict[str, str]:
    """Return the figures of the last report still intact: file name → that figure's key.

    A figure is listed when the previous ``report.json`` (``manifest``; default: read from
    ``run_dir``) gave it a key and the file is still there with the recorded sha256
    (`pipeline.figures.registry.render_figures` reuses it when its key is unchanged).
    """
    if manifest is None:
        manifest = read_manifest_file(run_dir / REPORT_MANIFEST)
    if manifest is None:
        return {}
    keys, hashes = manifest.get("figure_keys") or {}, manifest.get("files") or {}
    return {name: str(key) for name, key in keys.items()
            if name in hashes and (run_dir / name).is_file()
            and file_sha256(run_dir / name) == hashes[name]}


def _publish(tmp: Path, run_dir: Path, payload: dict[str, object]) -> None:
    """Move the built files into the run folder; ``report.json`` (payload + hashes) goes last."""
    (run_dir / REPORT_MANIFEST).unlink(missing_ok=True)
    hashes = {}
    for path in sorted(tmp.iterdir()):
        hashes[path.name] = file_sha256(path)
        os.replace(path, run_dir / path.name)
    write_json_atomic(run_dir / REPORT_MANIFEST, {**payload, "files": hashes})


def render_markdown(title: str, rows: list[tuple[str, str]], figures: list[tuple[str, str]]) -> str:
    """Return the text of ``report.md``: the summary table, then each figure with its caption."""
    lines = [f"# pose2foot report: {title}", "", "## Summary", "", markdown_table(rows), ""]
    for filename, caption in figures:
        heading = " ".join(caption.split(" ")[:2]).rstrip(".")  # "Fig. 4"
        lines += [f"## {heading}", "", f"![{heading}]({filename})", "", caption, ""]
    return "\n".join(lines)
