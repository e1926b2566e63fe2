"""The stage runner: cache lookup, computation, atomic commit, lazy loading of artifacts.

A run is an ordered list of `Stage` objects. For each stage the runner computes its cache key
(`pipeline.cache.stage_key`) from its parameters, the output hashes of the stages it needs and
the hashes of its user input files; a valid manifest with that key is a cache hit and costs
nothing (artifacts are loaded only when a later stage or the report needs them). Otherwise the
stage's inputs are loaded, its ``compute`` runs and its artifact is saved atomically with a
manifest (`pipeline.cache.commit_directory`).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import AbstractContextManager, contextmanager
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, Protocol

from pipeline.cache import (
    MANIFEST_NAME,
    combined_hash,
    commit_directory,
    directory_hashes,
    recover_directory,
    stage_key,
    to_jsonable,
    valid_manifest,
    write_json_atomic,
)
from pipeline.errors import PipelineError

ProgressFn = Callable[[float, float], None]
"""Progress callback: (done, total) in any unit the stage chooses."""

PREVIOUS = "previous"
"""Key of ``compute``'s inputs holding the stage's `Stage.warm_start` hint (None if none)."""


class Reporter(Protocol):
    """What the runner tells the user: details (``--verbose``) and progress bars."""

    def detail(self, message: str) -> None:
        """Report a detail shown only with ``--verbose``."""

    def progress(self, label: str) -> AbstractContextManager[ProgressFn]:
        """Return a context manager yielding a progress callback for one stage."""


class SilentReporter:
    """A reporter that reports nothing (tests, ``--quiet``)."""

    def detail(self, message: str) -> None:
        """Discard the message."""

    @contextmanager
    def progress(self, label: str) -> Iterator[ProgressFn]:
        """Yield a progress callback that does nothing."""
        yield lambda done, total: None


@dataclass(frozen=True, kw_only=True)
class Stage:
    """One stage of a run.

    Attributes
    ----------
    name : str
        The stage's name, also its sub-folder of the run directory.
    version : str
        Bumped whenever the stage's computation or files change (invalidates caches).
    params : dataclass instance
        The stage's parameters, hashed into the key.
    compute : callable
        ``compute(inputs, params, progress) -> artifact``; ``inputs`` maps the names in
        ``needs`` to their artifacts. The artifact has ``save(directory)``.
    load : callable
        ``load(directory) -> artifact``, the inverse of ``artifact.save``.
    needs : tuple of str
        Earlier stages whose artifacts ``compute`` consumes.
    sources : callable
        Returns hashes of the user's input files (e.g. the OpenPose folder) for the key.
    warm_start : callable or None
        ``warm_start(folder, params) -> hint or None``: what a recomputation may start from in
        the stage's last output, whatever its key (an earlier run, another foot): given to
        ``compute`` as ``inputs[PREVIOUS]``. A starting point only, never taken as the result.
    """

    name: str
    version: str
    params: Any
    compute: Callable[[Mapping[str, Any], Any, ProgressFn], Any]
    load: Callable[[Path], Any]
    needs: tuple[str, ...] = ()
    sources: Callable[[], dict[str, str]] = dict
    warm_start: Callable[[Path, Any], Any] | None = None


@dataclass(frozen=True)
class StageRecord:
    """What happened to one stage: ``cached`` or ``computed``, its key and output hash."""

    name: str
    folder: Path
    status: str
    key: str
    output_hash: str
    seconds: float


@dataclass
class RunResult:
    """The stages run, their records, and lazily loaded artifacts."""

    run_dir: Path
    stages: dict[str, Stage]
    records: dict[str, StageRecord] = field(default_factory=dict)
    artifacts: dict[str, Any] = field(default_factory=dict)

    def artifact(self, name: str) -> Any:
        """Return a stage's artifact, loading it from its folder on first use."""
        if name not in self.artifacts:
            self.artifacts[name] = self.stages[name].load(self.run_dir / name)
        return self.artifacts[name]

    def has(self, name: str) -> bool:
        """Return whether the stage ran (or was cached) in this run."""
        return name in self.records


def select_stages(
    stages: Sequence[Stage], force: str | None, until: str | None
) -> tuple[list[Stage], int]:
    """Cut the plan at ``until`` and find the first stage to force.

    Returns
    -------
    (list of Stage, int)
        The stages to run and the index from which they are forced (``len`` when none is).

    Raises
    ------
    PipelineError
        ``force`` or ``until`` names a stage that is not part of this run.
    """
    names = [s.name for s in stages]
    for option, value in (("--until", until), ("--force", force)):
        if value is not None and value != "all" and value not in names:
            raise PipelineError(f"{option} {value}: not a stage of this run ({', '.join(names)})")
    if until is not None:
        stages = stages[: names.index(until) + 1]
    if force is None:
        return list(stages), len(stages)
    return list(stages), 0 if force == "all" else names.index(force)


def run_stages(
    run_dir: Path,
    stages: Sequence[Stage],
    *,
    force: str | None = None,
    until: str | None = None,
    reporter: Reporter | None = None,
    package_version: str = "0",
) -> RunResult:
    """Run (or take from the cache) each stage in order.

    Parameters
    ----------
    run_dir : Path
        The run's directory; stage ``s`` lives in ``run_dir / s.name``.
    stages : sequence of Stage
        In dependency order.
    force : str or None
        Recompute this stage (``"all"``: every stage) and every later one.
    until : str or None
        Stop after this stage.
    reporter : Reporter or None
        Verbose details and progress bars; None is silent.
    package_version : str
        Recorded in each manifest.
    """
    selected, forced_from = select_stages(stages, force, until)
    result = RunResult(run_dir=run_dir, stages={s.name: s for s in selected})
    runner = _Runner(result, reporter or SilentReporter(), package_version)
    for index, stage in enumerate(selected):
        result.records[stage.name] = runner.run_one(stage, forced=index >= forced_from)
    return result


@dataclass(frozen=True)
class _Runner:
    """Runs stages into one `RunResult`."""

    result: RunResult
    reporter: Reporter
    package_version: str

    def run_one(self, stage: Stage, *, forced: bool) -> StageRecord:
        """Take one stage from the cache or compute and commit it."""
        folder = self.result.run_dir / stage.name
        recover_directory(folder)
        inputs = {name: self.result.records[name].output_hash for name in stage.needs}
        inputs.update(stage.sources())
        key = stage_key(stage.name, stage.version, stage.params, inputs)
        manifest = None if forced else valid_manifest(folder, key)
        if manifest is not None:
            self.reporter.detail(f"{stage.name}: cached ({folder})")
            return StageRecord(stage.name, folder, "cached", key, manifest["output_hash"], 0.0)
        self.reporter.detail(f"{stage.name}: {'forced' if forced else 'computing'}")
        start = time.perf_counter()
        output_hash = self.compute_and_commit(stage, key, inputs)
        seconds = time.perf_counter() - start
        self.reporter.detail(f"{stage.name}: done in {seconds:.2f} s")
        return StageRecord(stage.name, folder, "computed", key, output_hash, seconds)

    def compute_and_commit(self, stage: Stage, key: str, inputs: dict[str, str]) -> str:
        """Compute a stage's artifact, save it with its manifest atomically, return its hash."""
        started = datetime.now(UTC).isoformat(timespec="seconds")
        artifacts = {name: self.result.artifact(name) for name in stage.needs}
        if stage.warm_start is not None:
            artifacts[PREVIOUS] = stage.warm_start(self.result.run_dir / stage.name, stage.params)
        t0 = time.perf_counter()
        with self.reporter.progress(stage.name) as progress:
            artifact = stage.compute(artifacts, stage.params, progress)
        timings = {"started_utc": started, "compute_s": round(time.perf_counter() - t0, 6)}
        hashes: dict[str, str] = {}

        def write(tmp: Path) -> None:
            t1 = time.perf_counter()
            artifact.save(tmp)
            hashes.update(directory_hashes(tmp))
            timings["save_s"] = round(time.perf_counter() - t1, 6)
            manifest = {
                "stage": stage.name,
                "stage_version": stage.version,
                "key": key,
                "params": to_jsonable(stage.params),
                "inputs": inputs,
                "package_version": self.package_version,
                "timings": timings,
                "files": hashes,
                "output_hash": combined_hash(hashes),
            }
            write_json_atomic(tmp / MANIFEST_NAME, manifest)

        commit_directory(self.result.run_dir / stage.name, write)
        # Later stages read this stage's files, not the object in memory: a stage's result then
        # depends only on bytes on disk, whether its inputs were computed now or cached.
        self.result.artifacts.pop(stage.name, None)
        return combined_hash(hashes)
