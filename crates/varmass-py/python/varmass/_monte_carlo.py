"""Monte Carlo runs of a scenario's ``[[dispersion]]`` (see :class:`MonteCarlo`)."""

from __future__ import annotations

import csv
import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any, Optional, Union

import numpy as np

from . import _core

if TYPE_CHECKING:  # pragma: no cover
    from ._scenario import Scenario

SAMPLES_FILE = "samples.csv"
SUMMARY_FILE = "mc_summary.json"
# Columns of text whatever their cells (empty when no sample failed); a
# drawn choice of strings is text too, found by its cells.
TEXT_COLUMNS = ("failure", "events")


def _split_header(label: str) -> tuple[str, str]:
    """``"burnout.v [m/s]"`` -> ``("burnout.v", "m/s")``."""
    if label.endswith("]") and " [" in label:
        name, unit = label[:-1].rsplit(" [", 1)
        return name, unit
    return label, ""


def _read_table(path: Path) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    """``samples.csv`` as numpy columns (float64 where every cell is a number
    or empty, empty as NaN; else str objects), and each column's unit. The
    table writes shortest round-trip digits, so the floats are the run's."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = list(reader)
    names, units = zip(*(_split_header(label) for label in header)) if header else ((), ())
    arrays: dict[str, np.ndarray] = {}
    for j, name in enumerate(names):
        cells = [row[j] if j < len(row) else "" for row in rows]
        if name in TEXT_COLUMNS or name.endswith(".stop"):
            arrays[name] = np.array(cells, dtype=object)
            continue
        try:
            values = np.array([float(c) if c != "" else np.nan for c in cells], dtype=np.float64)
            if name == "sample":
                values = values.astype(np.int64)
        except ValueError:
            values = np.array(cells, dtype=object)
        arrays[name] = values
    return arrays, dict(zip(names, units))


class MonteCarlo:
    """A finished Monte Carlo run, as ``varmass mc --out`` leaves it.

    - :attr:`summary`: ``mc_summary.json`` as a dict (``outputs[name]`` has
      ``mean``, ``sd``, ``standard_error``, ``min``, ``max`` and the
      percentiles ``p1`` … ``p99``; ``inputs`` the same for the drawn values);
    - :attr:`arrays`: the per-sample table ``samples.csv`` as numpy arrays,
      one per column (the values drawn, ``failure``, every event's time and
      state, the final state, the solver's counters); :attr:`units` the
      columns' units;
    - :attr:`table`: the same as a ``pandas.DataFrame`` (needs pandas);
    - :attr:`failures`, :attr:`interrupted`, :attr:`samples`.
    """

    def __init__(self, summary: dict[str, Any], arrays: dict[str, np.ndarray], units: dict[str, str]):
        self.summary = summary
        self.arrays = arrays
        self.units = units

    @classmethod
    def from_folder(cls, folder: Union[str, os.PathLike]) -> "MonteCarlo":
        """Reads the output folder of ``varmass mc --out`` (or ``mc-merge``)."""
        folder = Path(folder)
        summary = json.loads((folder / SUMMARY_FILE).read_text())
        arrays, units = _read_table(folder / SAMPLES_FILE)
        return cls(summary, arrays, units)

    @property
    def table(self):
        """The per-sample table as a ``pandas.DataFrame`` (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("MonteCarlo.table needs pandas: pip install pandas") from e
        return pd.DataFrame(self.arrays)

    @property
    def samples(self) -> int:
        """Samples finished (the table's rows)."""
        return int(self.summary.get("completed", len(self.arrays.get("sample", ()))))

    @property
    def failures(self) -> int:
        """Samples that failed (their reason is in the ``failure`` column)."""
        return int(self.summary.get("failed", 0))

    @property
    def interrupted(self) -> bool:
        """Whether Ctrl-C stopped the run before all its samples."""
        return bool(self.summary.get("interrupted", False))

    def statistics(self, name: str) -> dict[str, Any]:
        """The statistics of output or input ``name`` from the summary."""
        outputs = self.summary.get("outputs", {})
        if name in outputs:
            return outputs[name]
        for entry in self.summary.get("inputs", []):
            if entry.get("key") == name:
                return entry["statistics"]
        raise KeyError(f"no output or input {name!r}; the outputs are {list(outputs)}")

    def __repr__(self) -> str:
        return (
            f"MonteCarlo({self.summary.get('scenario')!r}: {self.samples} samples, "
            f"{self.failures} failed, seed {self.summary.get('seed')})"
        )


def run_monte_carlo(
    scenario: "Scenario",
    samples: int,
    *,
    seed: int = 0,
    threads: Optional[int] = None,
    shard: Optional[tuple[int, int]] = None,
    until_sem: Optional[str] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    out: Union[str, os.PathLike, None] = None,
) -> MonteCarlo:
    """``varmass mc`` on ``scenario`` (see :meth:`Scenario.monte_carlo`)."""
    keep = out is not None
    folder = Path(out) if keep else Path(tempfile.mkdtemp(prefix="varmass-mc-")) / "out"
    try:
        _, interrupted = _core.monte_carlo(
            scenario._inner,
            samples,
            seed,
            os.fspath(folder),
            threads=threads,
            shard=shard,
            until_sem=until_sem,
            rtol=rtol,
            atol=atol,
        )
        return MonteCarlo.from_folder(folder)
    finally:
        if not keep:
            shutil.rmtree(folder.parent, ignore_errors=True)
