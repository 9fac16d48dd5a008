"""Monte Carlo on a Dask cluster: the shards of ``varmass mc --shard K/N``
run as tasks on the workers of a ``dask.distributed`` client and are joined
by ``varmass mc-merge`` into exactly the table and summary of one local run.

>>> from dask.distributed import Client, LocalCluster
>>> import varmass, varmass.dask
>>> with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
...     mc = varmass.dask.monte_carlo(client, varmass.example("mc-tsiolkovsky"), 10_000, seed=7)

The same call runs on Slurm with dask-jobqueue's ``SLURMCluster`` or on
Kubernetes with dask-kubernetes (``docs/python.md``). Each worker needs the
``varmass`` wheel installed, and the data files a scenario names (motor and
drag tables) at the same path as on the client (a shared file system), since
a shard reads them from the scenario's folder.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any, Optional

from . import _core
from ._monte_carlo import SAMPLES_FILE, SUMMARY_FILE, MonteCarlo
from ._scenario import Scenario, loads


def _run_shard(
    text: str,
    path: str,
    samples: int,
    seed: int,
    shard: tuple[int, int],
    threads: int,
    rtol: Optional[float],
    atol: Optional[float],
) -> tuple[bytes, bytes]:
    """On a worker: one shard, returned as the bytes of its ``samples.csv``
    and ``mc_summary.json``."""
    scenario = loads(text, path)
    with tempfile.TemporaryDirectory(prefix="varmass-shard-") as folder:
        out = Path(folder) / "out"
        _core.monte_carlo(
            scenario._inner, samples, seed, os.fspath(out), threads=threads, shard=shard, rtol=rtol, atol=atol
        )
        return (out / SAMPLES_FILE).read_bytes(), (out / SUMMARY_FILE).read_bytes()


def monte_carlo(
    client: Any,
    scenario: Scenario,
    samples: int,
    seed: int = 0,
    shards: Optional[int] = None,
    *,
    threads_per_shard: int = 1,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
) -> MonteCarlo:
    """Runs ``samples`` samples of ``scenario``'s dispersion with ``seed`` as
    ``shards`` tasks on ``client``'s cluster (default: one per worker), each
    on ``threads_per_shard`` threads, and returns the merged
    :class:`~varmass.MonteCarlo`, identical to
    ``scenario.monte_carlo(samples, seed=seed)``."""
    if shards is None:
        shards = max(1, len(client.scheduler_info().get("workers", {})))
    shards = max(1, min(int(shards), int(samples)))
    futures = [
        client.submit(
            _run_shard,
            scenario.text,
            scenario.path,
            samples,
            seed,
            (k, shards),
            threads_per_shard,
            rtol,
            atol,
            pure=False,
        )
        for k in range(1, shards + 1)
    ]
    parts = client.gather(futures)
    with tempfile.TemporaryDirectory(prefix="varmass-merge-") as folder:
        dirs = []
        for k, (table, summary) in enumerate(parts, start=1):
            shard = Path(folder) / f"shard-{k}"
            shard.mkdir()
            (shard / SAMPLES_FILE).write_bytes(table)
            (shard / SUMMARY_FILE).write_bytes(summary)
            dirs.append(os.fspath(shard))
        merged = Path(folder) / "merged"
        _core.merge(dirs, os.fspath(merged))
        return MonteCarlo.from_folder(merged)
