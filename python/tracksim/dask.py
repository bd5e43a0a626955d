"""Ensembles on a Dask cluster: the samples split into shard tasks, gathered and merged.

>>> from dask.distributed import Client
>>> import tracksim.dask
>>> client = Client("tcp://scheduler:8786")              # doctest: +SKIP
>>> report = tracksim.dask.ensemble(client, samples=1024, seed=1)   # doctest: +SKIP

Each task runs one contiguous shard of the samples (as ``tracksim ensemble --shard I/N``) on a
worker and returns that shard's samples file text; the shards are merged here as
``tracksim ensemble merge`` merges files. The design point of a sample depends only on the seed,
N and its index, so the result equals ``tracksim ensemble`` with the same seed and N number for
number, whatever the number of shards, workers or threads.

Needs ``dask`` and ``distributed`` (``pip install "tracksim[dask]"``); every worker needs the
tracksim package installed.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, Any, Dict, Optional, Sequence, Union

import tracksim

if TYPE_CHECKING:  # pragma: no cover
    import distributed

__all__ = ["ensemble", "default_shards"]

#: Shards per worker thread by default: a few each, so a slow shard does not hold the others up.
SHARDS_PER_THREAD = 4


def _run_shard(
    index: int,
    count: int,
    samples: int,
    seed: int,
    method: str,
    course: str,
    vary: Sequence[str],
    speeds: Sequence[float],
    vehicle: Optional[tracksim.Vehicle],
    direction: Optional[str],
    threads: int,
    driver: Optional[str] = None,
    course_descriptor: Optional[str] = None,
) -> str:
    """One shard on a worker: its samples file text."""
    return tracksim.ensemble(
        samples=samples,
        seed=seed,
        method=method,
        course=course,
        vary=vary,
        speeds=speeds,
        shard=(index, count),
        threads=threads,
        vehicle=vehicle,
        direction=direction,
        driver=driver,
        course_descriptor=course_descriptor,
    )


def default_shards(client: "distributed.Client", samples: int) -> int:
    """The number of shard tasks :func:`ensemble` makes by default:
    :data:`SHARDS_PER_THREAD` per worker thread of the cluster, at most one per sample."""
    threads = sum(client.nthreads().values()) or 1
    return max(1, min(samples, SHARDS_PER_THREAD * threads))


def ensemble(
    client: "distributed.Client",
    samples: int = 256,
    seed: int = 1,
    method: str = "quasi",
    course: Union[str, tracksim.Course] = "munson",
    vary: Sequence[str] = tracksim.DEFAULT_VARY,
    speeds: Sequence[float] = tracksim.TABLE1_SPEEDS_KPH,
    *,
    vehicle: Optional[tracksim.Vehicle] = None,
    direction: Optional[str] = None,
    shards: Optional[int] = None,
    threads_per_task: int = 1,
    driver: Optional[Union[str, "os.PathLike[str]", tracksim.Driver]] = None,
    course_descriptor: Optional[Union[str, "os.PathLike[str]"]] = None,
    condition_speeds: Optional[float] = None,
) -> Dict[str, Any]:
    """:func:`tracksim.ensemble` on the workers of ``client``: ``samples`` samples (N) of design
    seed ``seed`` at each target speed in ``speeds`` (km/h), split into ``shards`` tasks
    (default :func:`default_shards`), each run with ``threads_per_task`` threads on a worker.
    ``driver`` and ``course_descriptor`` are as for :func:`tracksim.ensemble`; the workers open
    them by path, so on a cluster of several machines they must lie on a shared file system.
    ``condition_speeds`` (%, as ``--condition-speeds``) is applied when the shards are merged.

    Returns the report of ``tracksim ensemble --json`` with the same numbers as the command with
    the same seed and N; its ``timing`` holds this run's ``wall_s`` (s, submit to merge),
    ``samples_per_s``, ``shards`` and ``threads`` (the cluster's worker threads). A shard that
    fails raises its :class:`tracksim.Error` here with the command's message.
    """
    if shards is None:
        shards = default_shards(client, int(samples))
    shards = int(shards)
    if shards < 1:
        raise tracksim.InputError(f"shards must be at least 1, found {shards}")
    course_source = course.source if isinstance(course, tracksim.Course) else str(course)
    t0 = time.perf_counter()
    futures = client.map(
        _run_shard,
        range(1, shards + 1),
        count=shards,
        samples=int(samples),
        seed=int(seed),
        method=method,
        course=course_source,
        vary=list(vary),
        speeds=[float(s) for s in speeds],
        vehicle=vehicle,
        direction=direction,
        threads=int(threads_per_task),
        driver=tracksim._driver_path(driver),
        course_descriptor=tracksim._fspath(course_descriptor),
        pure=False,
    )
    texts = client.gather(futures)
    report = tracksim.ensemble_merge(texts, condition_speeds=condition_speeds)
    wall = time.perf_counter() - t0
    report["timing"] = {
        "wall_s": wall,
        "samples_per_s": int(samples) / wall,
        "shards": shards,
        "threads": sum(client.nthreads().values()),
    }
    return report
