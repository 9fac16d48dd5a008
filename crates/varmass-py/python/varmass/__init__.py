"""varmass: dynamics of systems of variable mass, from Python.

Rockets, chains lifted off a heap, ropes unwinding from drums, raindrops,
6-DOF rocket flights from the rail to the ground: the scenarios of the
``varmass`` command line, run by the same Rust engine, with the results as
numpy arrays.

>>> import varmass
>>> scenario = varmass.example("tsiolkovsky-vertical")
>>> result = scenario.run()
>>> result.events[-1].name, round(result.events[-1].t, 6)
('apogee', 282.62882)
>>> result.trajectory["v"].max() > 2500.0
True

``scenario.run(overrides={"parameters.w": 2100.0})`` writes values into the
file at their dotted keys (the keys of ``[[dispersion]]``) before it runs;
``scenario.monte_carlo(samples, seed=...)`` runs the file's
``[[dispersion]]`` as ``varmass mc`` does; ``varmass.dask.monte_carlo``
spreads the same samples over a Dask cluster. Bad input raises
:class:`ScenarioError` (with ``file``, ``line``, ``column``), a solve that
cannot go on raises :class:`SolveError` (with ``time`` and ``state``).
"""

from __future__ import annotations

from ._core import ScenarioError, SolveError, __version__
from ._motor import Motor, motor
from ._result import Event, Result
from ._scenario import Scenario, example, examples, load, loads
from ._monte_carlo import MonteCarlo

__all__ = [
    "Event",
    "MonteCarlo",
    "Motor",
    "Result",
    "Scenario",
    "ScenarioError",
    "SolveError",
    "__version__",
    "example",
    "examples",
    "load",
    "loads",
    "motor",
]
