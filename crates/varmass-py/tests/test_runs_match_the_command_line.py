"""A run from Python is a run of ``varmass run``: the same summary and the
same trajectory, to the last digit, for the bundled examples."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

import varmass
from conftest import EXAMPLES, run_cli

# Every bundled example that `varmass run` runs as it is (the Monte Carlo
# example runs as its nominal scenario).
NAMES = sorted(varmass.examples())


@pytest.mark.parametrize("name", NAMES)
def test_the_summary_equals_the_command_lines(cli, name):
    done = run_cli(cli, "run", str(EXAMPLES / f"{name}.toml"), "--json")
    assert done.returncode == 0, done.stderr
    expected = json.loads(done.stdout)
    result = varmass.load(EXAMPLES / f"{name}.toml").run(trajectory=False)
    assert result.summary == expected


@pytest.mark.parametrize("name", ["tsiolkovsky-vertical", "chain-heap", "rigid-body-spin", "calisto"])
def test_the_trajectory_equals_trajectory_csv(cli, name, tmp_path):
    out = tmp_path / "out"
    done = run_cli(cli, "run", str(EXAMPLES / f"{name}.toml"), "--out", str(out))
    assert done.returncode == 0, done.stderr
    with open(out / "trajectory.csv", newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = [[float(x) for x in row] for row in reader]
    result = varmass.load(EXAMPLES / f"{name}.toml").run()
    names = [h.split(" [")[0] if " [" in h else h for h in header]
    assert list(result.trajectory) == names
    table = np.array(rows)
    for j, column in enumerate(names):
        got = result.trajectory[column]
        assert got.shape == (len(rows),)
        same = (got == table[:, j]) | (np.isnan(got) & np.isnan(table[:, j]))
        assert same.all(), f"{column}: first difference at row {int(np.argmin(same))}"


def test_units_name_every_column():
    result = varmass.example("tsiolkovsky-vertical").run()
    assert result.units["t"] == "s"
    assert result.units["v"] == "m/s"
    assert result.units["m"] == "kg"
    assert set(result.units) == set(result.trajectory)


def test_events_and_final_state_are_read_from_the_summary():
    result = varmass.example("tsiolkovsky-vertical").run()
    burnout = result.event("burnout")
    # Tsiolkovsky's second problem: burnout at ln 4 / alpha = 27.7259 s.
    assert math.isclose(burnout.t, math.log(4.0) / 0.05, rel_tol=1e-9)
    assert burnout["m"] == burnout.state["m"]
    assert result.final.name == result.stop == "apogee"
    assert math.isclose(result.final.state["v"], 0.0, abs_tol=1e-9)
    assert result.summary["events"][1]["state"]["x"] == result.final.state["x"]
