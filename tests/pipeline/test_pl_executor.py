"""The job engine: the same results, in the same order, wherever the jobs run."""

import math

import pytest

from pipeline.errors import PipelineError
from pipeline.executor import JobRunner, default_workers, job_runner


def _work(n: int) -> float:
    return sum(math.sin(k * n) for k in range(2000))


ITEMS = list(range(7))
EXPECTED = [_work(n) for n in ITEMS]


def test_in_process_and_pool_agree_in_order():
    with job_runner(workers=1) as serial:
        assert serial.map(_work, ITEMS) == EXPECTED
        assert serial.description == "this process"
    with job_runner(workers=2) as pool:
        assert pool.map(_work, ITEMS) == EXPECTED
        assert pool.map(_work, []) == []
        assert pool.description == "2 worker processes"


def test_threads_give_the_same_list_and_no_process_starts_before_a_map():
    import threading

    names: set[str] = set()

    def work(n: int) -> float:
        names.add(threading.current_thread().name)
        return _work(n)

    with job_runner(workers=2) as runner:
        assert runner._pool is None  # nothing mapped yet: no process spawned (a cached run)
        assert runner.thread_map(work, ITEMS) == EXPECTED
        # in pool threads, never this one, and still no process
        assert runner._pool is None and threading.current_thread().name not in names
    names.clear()
    with job_runner(workers=1) as serial:
        assert serial.thread_map(work, ITEMS) == EXPECTED
        assert names == {threading.current_thread().name}  # one worker: in turn, here


def test_dask_local_cluster_gives_the_same_list():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client, JobRunner(scheduler=client) as runner:
        assert runner.map(_work, ITEMS) == EXPECTED


def test_bad_worker_count_and_unreachable_scheduler_are_user_errors():
    with pytest.raises(PipelineError, match="at least 1"):
        JobRunner(workers=0)
    with pytest.raises(PipelineError, match="cannot connect"), JobRunner(
        scheduler="tcp://127.0.0.1:9", connect_timeout_s=1.0
    ):
        pass
    assert default_workers() >= 1
