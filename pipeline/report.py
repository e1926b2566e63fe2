"""``report.md``, the figures and ``report.json`` in the run folder, cached like a stage.

The report's key covers its version, the output hashes of every stage of the run and the
``--video`` file's fingerprint. ``report.json`` (key, files with hashes, summary rows) is written
last; a fully cached run reads the summary from it and draws nothing.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

from pipeline.cache import (
    canonical_json,
    file_fingerprint,
    file_sha256,
    read_manifest_file,
    sha256_text,
    valid_manifest_file,
    write_json_atomic,
)
from pipeline.runner import Reporter, RunResult
from pipeline.summary import markdown_table, summary_rows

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
    rows = summary_rows(result)
    tmp = Path(tempfile.mkdtemp(dir=run_dir, prefix=".report.tmp-"))
    try:
        figures, figure_keys = render_figures(result, tmp, video=video,
                                              previous=previous_figures(run_dir))
        (tmp / REPORT_NAME).write_text(render_markdown(run_dir.name, rows, figures), "utf-8")
        extra = {"fingerprint": fingerprint, "stage_keys": stage_keys,
                 "figure_keys": figure_keys}
        _publish(tmp, run_dir, {"key": key, "version": REPORT_VERSION, "summary": rows, **extra})
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    reporter.detail(f"report: written ({run_dir / REPORT_NAME})")
    return run_dir / REPORT_NAME, rows


def previous_figures(run_dir: Path) -> dict[str, str]:
    """Return the figures of the last report still intact: file name → that figure's key.

    A figure is listed when the previous ``report.json`` gave it a key and the file is still
    there with the recorded sha256 (`pipeline.figures.registry.render_figures` reuses it when
    its key is unchanged).
    """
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
