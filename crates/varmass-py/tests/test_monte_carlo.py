"""Monte Carlo from Python is ``varmass mc``: the same table and statistics;
its closed forms hold; shards merge into the single run; on a Dask
``LocalCluster`` of two workers the merged table equals the local run."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import varmass
from conftest import EXAMPLES, run_cli

LN4 = math.log(4.0)


def same(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal arrays, NaN equal to NaN in float columns."""
    if a.dtype.kind == "f" and b.dtype.kind == "f":
        return np.array_equal(a, b, equal_nan=True)
    return a.dtype == b.dtype and np.array_equal(a, b)


@pytest.fixture(scope="module")
def dispersed():
    return varmass.load(EXAMPLES / "mc-tsiolkovsky.toml")


def test_the_table_and_statistics_equal_varmass_mc(cli, dispersed, tmp_path):
    out = tmp_path / "cli"
    done = run_cli(cli, "mc", str(EXAMPLES / "mc-tsiolkovsky.toml"), "--samples", "500", "--seed", "3", "--out", str(out))
    assert done.returncode == 0, done.stderr
    expected = json.loads((out / "mc_summary.json").read_text())
    mc = dispersed.monte_carlo(500, seed=3, threads=2)
    assert mc.summary["outputs"] == expected["outputs"]
    assert mc.summary["inputs"] == expected["inputs"]
    assert (mc.summary["seed"], mc.summary["samples"], mc.summary["scenario_hash"]) == (
        expected["seed"],
        expected["samples"],
        expected["scenario_hash"],
    )
    cli_table = varmass.MonteCarlo.from_folder(out)
    assert list(mc.arrays) == list(cli_table.arrays)
    for name, values in mc.arrays.items():
        assert same(values, cli_table.arrays[name]), name
    assert mc.units["burnout.v"] == "m/s"


def test_the_burnout_speed_has_its_closed_form_statistics(dispersed):
    # v_f = w ln 4 with w normal (2000, 20): mean 2000 ln 4, sd 20 ln 4 (theory (8.29)).
    n = 4000
    mc = dispersed.monte_carlo(n, seed=11)
    speed = mc.statistics("burnout.v")
    sd = 20.0 * LN4
    assert abs(speed["mean"] - 2000.0 * LN4) < 4.0 * sd / math.sqrt(n)
    assert abs(speed["sd"] - sd) < 4.0 * sd / math.sqrt(2.0 * (n - 1))
    assert mc.failures == 0 and mc.samples == n and not mc.interrupted
    assert np.allclose(mc.arrays["burnout.v"], mc.arrays["parameters.w"] * LN4, rtol=1e-9)


def test_one_and_two_threads_give_the_same_table(dispersed):
    one = dispersed.monte_carlo(300, seed=5, threads=1)
    two = dispersed.monte_carlo(300, seed=5, threads=2)
    for name in one.arrays:
        assert same(one.arrays[name], two.arrays[name]), name
    assert one.summary == two.summary


def test_merged_shards_equal_the_single_run(dispersed, tmp_path):
    single = dispersed.monte_carlo(900, seed=2, out=tmp_path / "single")
    for k in (1, 2, 3):
        dispersed.monte_carlo(900, seed=2, shard=(k, 3), out=tmp_path / f"part{k}")
    varmass._core.merge([str(tmp_path / f"part{k}") for k in (3, 1, 2)], str(tmp_path / "merged"))
    for name in ("samples.csv", "mc_summary.json"):
        assert (tmp_path / "merged" / name).read_bytes() == (tmp_path / "single" / name).read_bytes()
    assert single.samples == 900


def test_the_stop_rule_stops_at_the_first_check_below_its_target(dispersed):
    mc = dispersed.monte_carlo(100_000, seed=1, until_sem="burnout.v=2.0")
    n = mc.samples
    # Checked every 100 samples in index order: below the target at n, not at n - 100.
    assert n % 100 == 0 and 100 <= n < 100_000
    speeds = mc.arrays["burnout.v"]
    assert len(speeds) == n

    def standard_error(values):
        return float(np.std(values, ddof=1) / math.sqrt(len(values)))

    assert math.isclose(mc.statistics("burnout.v")["standard_error"], standard_error(speeds), rel_tol=1e-9)
    assert standard_error(speeds) < 2.0
    if n > 100:
        assert standard_error(speeds[: n - 100]) >= 2.0


def test_bad_monte_carlo_arguments_are_refused(dispersed):
    with pytest.raises(ValueError, match="shard"):
        dispersed.monte_carlo(10, shard=(4, 3))
    with pytest.raises(varmass.ScenarioError, match="burnout.vv"):
        dispersed.monte_carlo(10, until_sem="burnout.vv=1")
    with pytest.raises(varmass.ScenarioError, match="dispersion"):
        varmass.example("tsiolkovsky-free").monte_carlo(10)


def test_dask_on_a_local_cluster_equals_the_local_run(dispersed):
    distributed = pytest.importorskip("dask.distributed")
    import varmass.dask

    local = dispersed.monte_carlo(1200, seed=9)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        remote = varmass.dask.monte_carlo(client, dispersed, 1200, seed=9, shards=4)
    assert remote.summary == local.summary
    for name in local.arrays:
        assert same(remote.arrays[name], local.arrays[name]), name
