"""Scenarios: load, check and run them (see :class:`Scenario`)."""

from __future__ import annotations

import json
import os
from typing import Any, Mapping, Optional, Union

from . import _core
from ._result import Result

Number = Union[int, float, bool, str]
"""A value an override may take: a number, a bool, or a str (a formula)."""


class Scenario:
    """A scenario file, read and checked by varmass's reader.

    Make one with :func:`load`, :func:`loads` or :func:`example`. It is
    immutable: :meth:`run` with ``overrides`` runs a changed copy, and
    :meth:`with_overrides` returns one.
    """

    __slots__ = ("_inner",)

    def __init__(self, inner: _core.Scenario) -> None:
        self._inner = inner

    @property
    def path(self) -> str:
        """The file's path (the data files it names are found from its folder)."""
        return os.fspath(self._inner.path)

    @property
    def text(self) -> str:
        """The file's TOML text."""
        return self._inner.text

    def check(self) -> dict[str, Any]:
        """What ``varmass check`` says of it: ``name``, ``kind``,
        ``variables`` and ``quantities`` (each with its ``unit``),
        ``span_s`` and ``events``."""
        return json.loads(self._inner.describe())

    def with_overrides(self, overrides: Mapping[str, Number]) -> "Scenario":
        """A copy with ``overrides`` (dotted key -> value) written in and
        checked; raises :class:`ScenarioError` for a key that the file does
        not hold (the nearest is suggested) or a value it refuses."""
        return Scenario(self._inner.with_overrides(list(overrides.items())))

    def run(
        self,
        overrides: Optional[Mapping[str, Number]] = None,
        *,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        trajectory: bool = True,
    ) -> Result:
        """Runs it as ``varmass run`` does and returns the :class:`Result`.

        ``overrides`` maps dotted keys of the file (``"parameters.w"``,
        ``"rocket.stages[0].dry_mass"``) to new values; ``rtol`` and
        ``atol`` replace the file's tolerances; ``trajectory=False`` keeps
        only the events, the final state and the summary (faster for
        sweeps). The GIL is released while it solves; Ctrl-C raises
        ``KeyboardInterrupt``.
        """
        items = list(overrides.items()) if overrides else []
        summary, columns, rows, data = self._inner.run(items, rtol, atol, trajectory)
        return Result(json.loads(summary), columns, rows, data)

    def monte_carlo(
        self,
        samples: int,
        *,
        seed: int = 0,
        threads: Optional[int] = None,
        shard: Optional[tuple[int, int]] = None,
        until_sem: Optional[str] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        out: Union[str, os.PathLike, None] = None,
    ):
        """Runs the file's ``[[dispersion]]`` as ``varmass mc`` does and
        returns a :class:`~varmass.MonteCarlo` (the per-sample table and the
        statistics of ``mc_summary.json``).

        ``seed`` keys every sample's random stream (sample k draws the same
        values whatever the threads or shards); ``threads`` defaults to
        every core; ``shard=(k, n)`` runs the k-th of n contiguous blocks of
        the sample indices (``--shard k/n``); ``until_sem="OUTPUT=TARGET"``
        stops once OUTPUT's standard error is below TARGET (checked every
        100 samples), ``samples`` being the most; ``out`` keeps
        ``samples.csv`` and ``mc_summary.json`` in that folder (else a
        temporary one is used and removed). Ctrl-C stops claiming samples,
        lets those under way finish, and raises ``KeyboardInterrupt``.
        """
        from ._monte_carlo import run_monte_carlo

        return run_monte_carlo(
            self,
            samples,
            seed=seed,
            threads=threads,
            shard=shard,
            until_sem=until_sem,
            rtol=rtol,
            atol=atol,
            out=out,
        )

    def __repr__(self) -> str:
        return f"Scenario({self.path!r})"


def load(path: Union[str, os.PathLike]) -> Scenario:
    """Reads and checks the scenario file at ``path``."""
    return Scenario(_core.load(os.fspath(path)))


def loads(text: str, path: Union[str, os.PathLike, None] = None) -> Scenario:
    """Reads and checks a scenario from its TOML ``text``. The files it names
    are found from the folder of ``path`` (default: the working folder),
    and errors name ``path``."""
    return Scenario(_core.loads(text, None if path is None else os.fspath(path)))


def examples() -> dict[str, str]:
    """The bundled examples: name -> title."""
    return dict(_core.examples())


def example(name: str) -> Scenario:
    """The bundled example ``name`` (see :func:`examples`)."""
    return Scenario(_core.example(name))
