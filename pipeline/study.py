"""One ``run-pipeline`` invocation: resolve the input, build the stages, run, report, summarise."""

from __future__ import annotations

import gc
import json
import os
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace
from importlib.resources import files
from pathlib import Path
from typing import Any

from keypoints import is_marker_file, list_frame_files
from pipeline.cache import file_fingerprint
from pipeline.config import read_config
from pipeline.console import ConsoleReporter
from pipeline.errors import PipelineError
from pipeline.executor import default_workers, job_runner
from pipeline.fastpath import cached_summary, run_fingerprint
from pipeline.report import REPORT_NAME, write_report
from pipeline.runner import RunResult, run_stages
from pipeline.sources import (
    STAGE_NAMES,
    StageInputs,
    file_sources,
    input_sources,
    require_file,
    require_folder,
)
from pipeline.summary import summary_rows

__all__ = ["STAGE_NAMES", "RunRequest", "StudyOutcome", "bundled_example", "run_study"]


@dataclass(frozen=True, kw_only=True)
class RunRequest:
    """Everything the command line asked for (None: not given)."""

    keypoint_dir: Path | None = None
    data_dir: Path = Path("data")
    name: str | None = None
    fps_hz: float | None = None
    video: Path | None = None
    layout: str | None = None
    leg_length_m: float | None = None
    px_per_m: float | None = None
    foot_csv: Path | None = None
    config: Path | None = None
    force: str | None = None
    until: str | None = None
    strict: bool = False
    package_version: str = "0"
    design: bool = False
    workers: int | None = None
    scheduler: str | None = None


@dataclass(frozen=True)
class StudyOutcome:
    """What a run produced: its folder, stage records, summary and report (if any).

    ``result`` is None when the run was answered from the run-level cache (`pipeline.fastpath`).
    """

    run_dir: Path
    result: RunResult | None
    summary: list[tuple[str, str]]
    report: Path | None


def bundled_example() -> Path:
    """Return the folder of the bundled example sequence (package data ``pipeline/example``)."""
    return Path(str(files("pipeline").joinpath("example")))


def example_fps() -> float:
    """Return the bundled example's frame rate, recorded in its ``truth.json``."""
    truth = json.loads((bundled_example() / "truth.json").read_text(encoding="utf-8"))
    return float(truth["fps"])


def run_name(request: RunRequest) -> str:
    """Return the run's name: ``--name``, else the input folder's (or foot file's) name."""
    if request.name is not None:
        name = request.name
    elif request.foot_csv is not None:
        name = request.foot_csv.stem
    elif request.keypoint_dir is not None:
        path = request.keypoint_dir.resolve()
        name = path.stem if is_marker_file(path) else path.name
    else:
        name = "example"
    if not name or name in (".", "..") or "/" in name or os.sep in name:
        raise PipelineError(f"--name {name!r}: a run name must be a plain folder name")
    return name


def check_request(request: RunRequest) -> None:
    """Reject option combinations that cannot mean anything (`PipelineError`)."""
    if request.foot_csv is not None and request.keypoint_dir is not None:
        raise PipelineError("give either KEYPOINT_DIR or --foot FOOT.csv, not both")
    if request.leg_length_m is not None and request.px_per_m is not None:
        raise PipelineError("give either --leg-length-m or --px-per-m, not both")
    if request.keypoint_dir is not None:
        check_input_path(request.keypoint_dir)
    if request.foot_csv is not None:
        require_file(request.foot_csv, "")
    if request.video is not None:
        check_video_request(request.video, request)


def check_input_path(path: Path) -> None:
    """`PipelineError` unless ``path`` is a keypoint folder or an existing TRC / C3D file."""
    if is_marker_file(path):
        require_file(path, "")
    else:
        require_folder(path)


def check_video_request(video: Path, request: RunRequest) -> None:
    """Reject a ``--video`` with ``--foot`` or without KEYPOINT_DIR: it is that folder's source."""
    if request.foot_csv is not None:
        raise PipelineError(f"--video {video}: not used with --foot (no keypoints to draw on it)")
    if request.keypoint_dir is None:
        raise PipelineError(
            f"--video {video}: give the KEYPOINT_DIR extracted from it (the bundled example has "
            "no video)"
        )
    if is_marker_file(request.keypoint_dir):
        raise PipelineError(f"--video {video}: not used with a 3-D marker file")
    require_file(video, "--video ")


def check_video_frames(video: Path, keypoint_dir: Path) -> None:
    """Check that the video holds every frame the keypoint files name (before any stage runs).

    Raises
    ------
    PipelineError
        The video has fewer frames than the last keypoint frame index + 1, or cannot be opened.
    """
    from pipeline.figures.video_frames import frame_count  # OpenCV: only with --video

    _, index = list_frame_files(keypoint_dir)
    have, need = frame_count(video), int(index[-1]) + 1
    if have is not None and have < need:
        raise PipelineError(
            f"--video {video}: {have} frames, but the keypoint files go up to frame "
            f"{need - 1} ({need} frames)"
        )


def prepare_run_dir(data_dir: Path, name: str) -> Path:
    """Create ``data_dir / name`` and check it is writable (`PipelineError` if not)."""
    run_dir = data_dir / name
    try:
        run_dir.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise PipelineError(f"cannot create the data folder {run_dir}: {error.strerror}") from None
    if not os.access(run_dir, os.W_OK | os.X_OK):
        raise PipelineError(f"the data folder {run_dir} is not writable")
    return run_dir


def run_study(request: RunRequest, reporter: ConsoleReporter) -> StudyOutcome:
    """Run the study a request describes and print its summary.

    Raises
    ------
    PipelineError, OSError, keypoints.KeypointsError, footdesign.FootError, dynamics.DynamicsError
        User errors, reported by the CLI as one line.
    """
    with collector_paused():
        staged = _run_stages_of(request, reporter)
    if staged.cached is not None:
        return staged.cached
    request, run_dir, result = staged.request, staged.run_dir, staged.result
    assert result is not None
    report = None
    if request.until is None:
        report, rows = write_report(
            result, video=request.video, reporter=reporter, fingerprint=staged.fingerprint
        )
    else:
        rows = summary_rows(result)
    reporter.table(f"pose2foot: {run_dir}", rows)
    return StudyOutcome(run_dir=run_dir, result=result, summary=rows, report=report)


@dataclass(frozen=True)
class _Staged:
    """The stages' part of a run.

    The request as run (forced from ``gait`` after a ``--strict`` gate), its folder and
    fingerprint, and the stages' result, or the outcome the run-level cache gave (then no
    stage ran).
    """

    request: RunRequest
    run_dir: Path
    fingerprint: str | None
    result: RunResult | None = None
    cached: StudyOutcome | None = None


@contextmanager
def collector_paused() -> Iterator[None]:
    """Pause Python's cyclic garbage collector for a block (the stages), then freeze what is left.

    The stages' imports (numba, scipy, the packages) and numba's cache load allocate hundreds
    of thousands of long-lived objects: the collector walked them 550 times for nothing
    (0.14–0.19 s of a ``--force gait`` run's start, 0.3 s of a cold run's stages; the stages'
    garbage is freed by reference counting). At the end the objects left are frozen
    (`gc.freeze`: else the first collection after the block walks them all, 0.2 s) and the
    collector restored, so the report's figures (matplotlib's cycles) are collected as before:
    a cold run's peak memory is unchanged. Objects frozen by an earlier block (a batch's
    previous trial in this process) are handed back to the collector first.
    """
    enabled = gc.isenabled()
    gc.disable()
    gc.unfreeze()
    try:
        yield
    finally:
        gc.freeze()
        if enabled:
            gc.enable()


def _run_stages_of(request: RunRequest, reporter: ConsoleReporter) -> _Staged:
    """Run the stages of a request (`run_study`'s first part), or answer from the cache."""
    check_request(request)
    tables = read_config(request.config)
    inputs, overrides = study_inputs(request, tables)
    run_dir = request.data_dir / run_name(request)
    fingerprint = None
    if request.until is None:  # a complete run, forced or not, leaves the request's files
        fingerprint = run_fingerprint(fingerprint_payload(inputs, tables, overrides, request))
        cached = None if request.force is not None else cached_summary(run_dir, fingerprint)
        if cached is not None:
            return _Staged(request, run_dir, fingerprint,
                           cached=_answer_from_cache(run_dir, cached, reporter))
    if inputs.video is not None and inputs.keypoint_dir is not None:
        check_video_frames(inputs.video, inputs.keypoint_dir)
    from dynamics.model.jit import preload_cython_blas
    from pipeline.stages import build_stages  # the stage packages: only when a stage may run

    preload_cython_blas()  # before numba's first cache load, which then spares scipy.linalg

    workers = request.workers if request.workers is not None else default_workers()
    with job_runner(workers, request.scheduler) as runner:
        stages = build_stages(inputs, tables, overrides, runner.map, runner.thread_map)
        prepare_run_dir(request.data_dir, run_dir.name)
        if request.strict and inputs.foot_csv is None and request.until not in (
            "keypoints", "trajectory", "foot"
        ):
            strict_foot_gate(run_dir, stages, request, reporter)
            # the stages up to foot were just run (forced if asked): force only what follows
            request = replace(request, force=None if request.force is None else "gait")
        result = run_stages(
            run_dir,
            stages,
            force=request.force,
            until=request.until,
            reporter=reporter,
            package_version=request.package_version,
        )
    return _Staged(request, run_dir, fingerprint, result=result)


def strict_foot_gate(
    run_dir: Path, stages: list[Any], request: RunRequest, reporter: ConsoleReporter
) -> None:
    """With ``--strict``, stop before the gait stage when the fitted foot is implausible.

    Runs (or takes from the cache) the stages up to ``foot``, then reads its verdict.

    Raises
    ------
    PipelineError
        ``fit.json`` says ``plausible: false``; the message lists its warnings.
    """
    upto = run_stages(
        run_dir,
        stages,
        force=request.force,
        until="foot",
        reporter=reporter,
        package_version=request.package_version,
    )
    verdict = upto.artifact("foot").fit_json()
    if verdict.get("plausible") is False:
        raise PipelineError(
            f"--strict: {run_dir / 'foot' / 'fit.json'}: implausible foot ("
            + "; ".join(verdict.get("warnings") or []) + "); the gait stage was not run"
        )


def study_inputs(
    request: RunRequest, tables: dict[str, dict[str, object]]
) -> tuple[StageInputs, dict[str, dict[str, object]]]:
    """Return the input files of the run and the command-line overrides of the config."""
    use_example = request.keypoint_dir is None and request.foot_csv is None
    inputs = StageInputs(
        keypoint_dir=bundled_example() if use_example else request.keypoint_dir,
        foot_csv=request.foot_csv,
        video=request.video,
        config_path=request.config,
    )
    overrides = overrides_from(request)
    if use_example and "fps" not in tables["keypoints"]:
        overrides["keypoints"].setdefault("fps", example_fps())
    return inputs, overrides


def fingerprint_payload(
    inputs: StageInputs,
    tables: dict[str, dict[str, object]],
    overrides: dict[str, dict[str, object]],
    request: RunRequest,
) -> dict[str, object]:
    """Everything besides the code that determines a complete run's files."""
    if inputs.foot_csv is not None:
        sources = file_sources(inputs.foot_csv, "foot_csv")
    else:
        assert inputs.keypoint_dir is not None
        sources = input_sources(inputs.keypoint_dir, inputs.video)
    return {
        "tables": tables,
        "overrides": overrides,
        "sources": sources,
        "video": None if inputs.video is None else file_fingerprint(inputs.video),
        "version": request.package_version,
        "mode": "foot" if inputs.foot_csv is not None else "keypoints",
    }


def _answer_from_cache(
    run_dir: Path, cached: dict[str, Any], reporter: ConsoleReporter
) -> StudyOutcome:
    """Report a run found complete on disk (`pipeline.fastpath`): no stage package imported."""
    for stage in cached["stage_keys"]:
        reporter.detail(f"{stage}: cached ({run_dir / stage})")
    reporter.detail(f"report: cached ({run_dir / REPORT_NAME})")
    rows = [(str(a), str(b)) for a, b in cached["summary"]]
    reporter.table(f"pose2foot: {run_dir}", rows)
    return StudyOutcome(run_dir=run_dir, result=None, summary=rows, report=run_dir / REPORT_NAME)


def overrides_from(request: RunRequest) -> dict[str, dict[str, object]]:
    """Return the command-line values that override the config tables, per stage table."""
    keypoints: dict[str, object] = {"fps": request.fps_hz, "layout": request.layout}
    if request.strict:
        keypoints["strict"] = True
    trajectory: dict[str, object] = {
        "subject_leg_length_m": request.leg_length_m,
        "px_per_m": request.px_per_m,
    }
    given: dict[str, dict[str, object]] = {
        "keypoints": {k: v for k, v in keypoints.items() if v is not None},
        "trajectory": {k: v for k, v in trajectory.items() if v is not None},
    }
    if request.design:
        given["design"] = {"enabled": True}
    return given
