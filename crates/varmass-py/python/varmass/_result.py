"""The result of a run: events, final state, summary and trajectory."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np


@dataclass(frozen=True)
class Event:
    """One event of a run: its ``name``, time ``t`` (s), the ``state`` there
    (variable -> value) and the ``diagnostics`` there (quantity -> value;
    units in :attr:`Result.units`)."""

    name: str
    t: float
    state: dict[str, float]
    diagnostics: dict[str, float] = field(default_factory=dict)

    def __getitem__(self, name: str) -> float:
        """A state variable or diagnostic by name (``event["v"]``)."""
        if name == "t":
            return self.t
        if name in self.state:
            return self.state[name]
        return self.diagnostics[name]


def _number(value: Any) -> float:
    # The summary writes non-finite numbers as null.
    return float("nan") if value is None else float(value)


def _event(name: str, entry: dict[str, Any]) -> Event:
    return Event(
        name=name,
        t=_number(entry["t"]),
        state={k: _number(v) for k, v in entry.get("state", {}).items()},
        diagnostics={k: _number(v) for k, v in entry.get("diagnostics", {}).items()},
    )


class Result:
    """A finished run, as ``varmass run`` reports it.

    - :attr:`summary`: the summary JSON (``summary.json``) as a dict;
    - :attr:`events`: the events in time order, as :class:`Event`;
    - :attr:`final`: the final state as an :class:`Event` named by the
      stop reason (``"end_time"`` or the terminal event);
    - :attr:`trajectory`: one numpy array per column of ``trajectory.csv``
      (``t``, the state variables, the quantities, the diagnostics);
      :attr:`units` gives each column's unit;
    - :meth:`to_pandas` and :meth:`plot` when pandas or matplotlib are
      installed.
    """

    def __init__(
        self,
        summary: dict[str, Any],
        columns: list[tuple[str, str]],
        rows: int,
        data: bytes,
    ) -> None:
        self.summary: dict[str, Any] = summary
        self.events: list[Event] = [_event(e["name"], e) for e in summary.get("events", [])]
        end = summary["final"]
        self.final: Event = _event(end.get("stop", "end"), end)
        self.stop: str = end.get("stop", "")
        names = ["t"] + [name for name, _ in columns]
        self.units: dict[str, str] = {"t": "s", **{name: unit for name, unit in columns}}
        self.trajectory: dict[str, np.ndarray] = {}
        if rows:
            # Column-major f64, one contiguous read-only array per column
            # over the same buffer (no copy).
            table = np.frombuffer(data, dtype=np.float64).reshape(len(names), rows)
            self.trajectory = {name: table[i] for i, name in enumerate(names)}

    @property
    def flight(self) -> Optional[dict[str, Any]]:
        """A 6-DOF flight's report (rail exit, apogee, landing, maxima), or
        None for other kinds."""
        return self.summary.get("flight")

    @property
    def warnings(self) -> list[str]:
        """The run's warnings (a flight's negative margin, say)."""
        return list(self.summary.get("warnings", []))

    def event(self, name: str) -> Event:
        """The first event named ``name``; KeyError if there is none."""
        for event in self.events:
            if event.name == name:
                return event
        raise KeyError(f"no event {name!r}; the events are {[e.name for e in self.events]}")

    def to_pandas(self):
        """The trajectory as a ``pandas.DataFrame`` (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Result.to_pandas needs pandas: pip install pandas") from e
        return pd.DataFrame({name: np.asarray(values) for name, values in self.trajectory.items()})

    def plot(self, *names: str, ax=None):
        """Plots columns of the trajectory against ``t`` with matplotlib
        (default: the state variables), marking the events; returns the
        axes."""
        try:
            import matplotlib.pyplot as plt
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Result.plot needs matplotlib: pip install matplotlib") from e
        if not self.trajectory:
            raise ValueError("this result has no trajectory (run with trajectory=True)")
        if not names:
            names = tuple(self.final.state)
        if ax is None:
            _, ax = plt.subplots()
        t = self.trajectory["t"]
        for name in names:
            unit = self.units.get(name, "")
            ax.plot(t, self.trajectory[name], label=f"{name} [{unit}]" if unit else name)
        for event in self.events:
            ax.axvline(event.t, color="grey", linewidth=0.5, linestyle=":")
        ax.set_xlabel("t [s]")
        ax.set_title(f"{self.summary.get('scenario', '')} ({self.summary.get('kind', '')})")
        ax.legend()
        return ax

    def __repr__(self) -> str:
        events = ", ".join(f"{e.name} at {e.t:.6g} s" for e in self.events)
        rows = len(self.trajectory.get("t", ()))
        return f"Result({self.summary.get('scenario')!r}: {events or 'no events'}; stop {self.stop!r}; {rows} rows)"
