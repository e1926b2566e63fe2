"""``run-pipeline``: the command line (typer). Thin: options → `RunRequest` → `run_study`.

Several inputs, or ``--batch trials.csv``, run as a batch (`pipeline.batch.run_batch`): one run
per trial, ``--workers N`` processes or ``--scheduler ADDRESS`` (Dask), ``data/batch.csv``.

User errors (the packages' own exception classes, `OSError`, the pipeline's `PipelineError`)
are printed as one line ``error: <message>`` on stderr with exit code 2, without a traceback.
"""

from __future__ import annotations

import atexit
import gc
import warnings
from collections.abc import Callable
from dataclasses import replace
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Annotated, Any

import typer
from typer.core import TyperCommand

from pipeline.console import ConsoleReporter
from pipeline.errors import PipelineError, describe_error, user_error_types
from pipeline.executor import default_workers
from pipeline.study import STAGE_NAMES, RunRequest, run_study

FORCE_ALL = "all"

app = typer.Typer(add_completion=False, pretty_exceptions_enable=False)


def package_version() -> str:
    """Return the installed pose2foot version (``0+unknown`` when not installed)."""
    try:
        return version("pose2foot")
    except PackageNotFoundError:
        return "0+unknown"


def normalise_force(args: list[str]) -> list[str]:
    """Give a bare ``--force`` the value ``all`` so that it can be used with or without STAGE.

    ``--force`` followed by nothing, by an option or by a word that is not a stage name (such as
    the keypoint folder) means "force every stage".
    """
    out: list[str] = []
    for i, arg in enumerate(args):
        out.append(arg)
        following = args[i + 1] if i + 1 < len(args) else None
        if arg == "--force" and following not in (*STAGE_NAMES, FORCE_ALL):
            out.append(FORCE_ALL)
    return out


class _ForceAwareCommand(TyperCommand):
    """The command, with ``--force [STAGE]`` accepting an optional value."""

    def parse_args(self, ctx: Any, args: list[str]) -> list[str]:
        """Normalise ``--force`` before the usual parsing."""
        return super().parse_args(ctx, normalise_force(list(args)))


def _print_version(value: bool) -> None:
    """Print the version and exit (eager ``--version``)."""
    if value:
        typer.echo(f"run-pipeline (pose2foot) {package_version()}")
        raise typer.Exit()


def _print_config(value: bool) -> None:
    """Print every config key with its default and exit (eager ``--print-config``)."""
    if value:
        from pipeline.config import config_template
        from pipeline.stages import table_types

        typer.echo(config_template(table_types()), nl=False)
        raise typer.Exit()


def _stage_option(value: str | None) -> str | None:
    """Validate a stage name given to ``--force`` / ``--until``."""
    if value is not None and value not in (*STAGE_NAMES, FORCE_ALL):
        raise typer.BadParameter(f"{value!r} is not one of {', '.join(STAGE_NAMES)}")
    return value


KeypointDir = Annotated[
    list[Path] | None,
    typer.Argument(
        help="OpenPose JSON folder(s) or TRC / C3D marker file(s); several: a batch. Default: "
        "the bundled example.",
        show_default=False,
    ),
]
Batch = Annotated[
    Path | None,
    typer.Option(help="CSV of trials: path, optional name, fps, leg_length_m.", dir_okay=False),
]
DataDir = Annotated[Path, typer.Option(help="Root of the run folders (data/<run name>/).")]
Name = Annotated[str | None, typer.Option(help="Run name; default: the input's name.")]
Fps = Annotated[float | None, typer.Option(help="Frame rate in Hz.", min=0.0)]
Video = Annotated[Path | None, typer.Option(help="KEYPOINT_DIR's video: fps, Fig. 4 overlay.")]
Layout = Annotated[
    str | None,
    typer.Option(help="BODY_25, COCO_18, BODY_25B, HALPE_26, COCO_17 or COCO_133."),
]
LegLength = Annotated[float | None, typer.Option(help="Subject's real leg length (hip-ankle), m.")]
PxPerM = Annotated[float | None, typer.Option(help="An explicit image scale, px/m.")]
Foot = Annotated[Path | None, typer.Option(help="Study this foot (CSV x_m, y_m); no fitting.")]
Config = Annotated[Path | None, typer.Option(help="TOML: keypoints trajectory foot gait design.")]
Force = Annotated[
    str | None,
    typer.Option(
        help="Rerun STAGE and what follows (bare: all).", metavar="[STAGE]", callback=_stage_option
    ),
]
Until = Annotated[
    str | None, typer.Option(help="Stop after STAGE.", metavar="STAGE", callback=_stage_option)
]
Strict = Annotated[bool, typer.Option(help="A corrupt frame, or an implausible foot, is fatal.")]
Design = Annotated[bool, typer.Option("--design", help="Design a foot that walks stably.")]
Workers = Annotated[
    int | None,
    typer.Option(
        help="Worker processes for a batch's trials and the design's candidates (default: CPUs).",
        min=1,
    ),
]
Scheduler = Annotated[
    str | None,
    typer.Option(help="Dask scheduler (tcp://host:8786) for a batch's trials or the design."),
]
Quiet = Annotated[bool, typer.Option("--quiet", "-q", help="Only warnings and errors.")]
Verbose = Annotated[bool, typer.Option("--verbose", "-v", help="Cache decisions and timings.")]
PrintConfig = Annotated[
    bool,
    typer.Option(
        "--print-config",
        help="Print every config key with its default.",
        callback=_print_config,
        is_eager=True,
    ),
]
Version = Annotated[
    bool,
    typer.Option("--version", help="Show the version.", callback=_print_version, is_eager=True),
]


@app.command(cls=_ForceAwareCommand)
def main(  # noqa: PLR0917 (one parameter per command-line option)
    keypoint_dir: KeypointDir = None,
    data_dir: DataDir = Path("data"),
    name: Name = None,
    fps: Fps = None,
    video: Video = None,
    layout: Layout = None,
    leg_length_m: LegLength = None,
    px_per_m: PxPerM = None,
    foot: Foot = None,
    config: Config = None,
    force: Force = None,
    until: Until = None,
    strict: Strict = False,
    design: Design = False,
    workers: Workers = None,
    scheduler: Scheduler = None,
    quiet: Quiet = False,
    verbose: Verbose = False,
    show_version: Version = False,
    print_config: PrintConfig = False,
    batch: Batch = None,
) -> None:
    """Turn keypoints or markers of a walk into a rigid foot and study the passive biped on it."""
    quick_exit()
    inputs = keypoint_dir or []
    request = RunRequest(
        keypoint_dir=inputs[0] if len(inputs) == 1 else None, data_dir=data_dir, name=name,
        fps_hz=fps, video=video, layout=layout, leg_length_m=leg_length_m, px_per_m=px_per_m,
        foot_csv=foot, config=config, force=force, until=None if until == FORCE_ALL else until,
        strict=strict, package_version=package_version(), design=design, workers=workers,
        scheduler=scheduler,
    )  # fmt: skip
    reporter = ConsoleReporter(quiet=quiet, verbose=verbose)
    if batch is not None or len(inputs) > 1:
        execute(lambda: _batch(request, inputs=inputs, sheet=batch, reporter=reporter), reporter)
    else:
        execute(lambda: run_study(request, reporter), reporter)


def _batch(
    template: RunRequest,
    *,
    inputs: list[Path],
    sheet: Path | None,
    reporter: ConsoleReporter,
) -> None:
    """Run several trials (`pipeline.batch`) and print where the table is.

    The trials share ``--workers`` / ``--scheduler``: run in parallel, each trial runs its own
    jobs (the design's candidates) in its process.
    """
    from pipeline.batch import BATCH_CSV, read_sheet, run_batch, trial_requests

    if template.foot_csv is not None or template.video is not None:
        raise PipelineError("--foot and --video name one run, not a batch")
    requests = trial_requests(inputs, template)
    if sheet is not None:
        requests += read_sheet(sheet, template)
    workers = template.workers if template.workers is not None else default_workers()
    if workers > 1 or template.scheduler is not None:
        requests = [replace(r, workers=1, scheduler=None) for r in requests]
    rows = run_batch(requests, workers=workers, scheduler=template.scheduler, reporter=reporter)
    failed = sum(bool(row["error"]) for row in rows)
    reporter.table(
        f"pose2foot batch: {template.data_dir / BATCH_CSV}",
        [(str(row["name"]), row["error"] or f"{row['stances']} stances") for row in rows]
        + [("trials", f"{len(rows)}, {failed} failed")],
    )


def quick_exit() -> None:
    """Freeze the garbage collector when the interpreter exits (`atexit`; once per process).

    The collection ``Py_Finalize`` runs over every object left (numba's typing and code
    libraries, numpy, the artifacts) costs 0.25–0.35 s after a ``--force gait`` run; nothing a
    run leaves needs it (files are closed, worker pools shut down): frozen objects are skipped
    (`gc.freeze`), the process still exits normally (atexit handlers, flushed streams).
    """
    atexit.unregister(gc.freeze)
    atexit.register(gc.freeze)


def execute(action: Callable[[], object], reporter: ConsoleReporter) -> None:
    """Run ``action``; user errors become ``error: <message>`` and exit code 2."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("default")
            warnings.showwarning = _warning_printer(reporter)
            action()
    except user_error_types() as error:
        typer.echo(f"error: {describe_error(error)}", err=True)
        raise typer.Exit(code=2) from None


def _warning_printer(reporter: ConsoleReporter) -> Any:
    """Return a `warnings.showwarning` replacement printing one ``warning:`` line."""

    def show(message: Warning | str, category: type[Warning], *args: Any, **kwargs: Any) -> None:
        if issubclass(category, UserWarning) or reporter.verbose:
            reporter.warn(str(message))

    return show

