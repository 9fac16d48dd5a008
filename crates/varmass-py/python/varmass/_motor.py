"""Motor files: RASP ``.eng``, RockSim ``.rse`` and thrust CSVs."""

from __future__ import annotations

import json
import os
from typing import Any, Optional, Union

import numpy as np

from . import _core


class Motor:
    """A motor file as ``varmass motor`` reads it.

    :attr:`summary` is ``varmass motor --json`` as a dict; the figures are
    also attributes (``total_impulse_n_s``, ``average_thrust_n``,
    ``peak_thrust_n``, ``burn_time_s``, ``propellant_mass_kg``,
    ``impulse_class``, ``designation``), and the thrust curve is
    :attr:`time_s` and :attr:`thrust_n` (numpy arrays; the thrust is linear
    between the points).
    """

    def __init__(self, summary: dict[str, Any]) -> None:
        self.summary = summary
        curve = np.asarray(summary["curve"], dtype=np.float64).reshape(-1, 2)
        self.time_s: np.ndarray = curve[:, 0].copy()
        self.thrust_n: np.ndarray = curve[:, 1].copy()

    @property
    def designation(self) -> Optional[str]:
        """The motor's designation (``"K828FJ"``), if the file gives one."""
        return self.summary.get("designation")

    @property
    def impulse_class(self) -> Optional[str]:
        """The impulse class letter (``"K"``)."""
        return self.summary.get("class")

    @property
    def total_impulse_n_s(self) -> float:
        """Total impulse, N s."""
        return float(self.summary["total_impulse_n_s"])

    @property
    def average_thrust_n(self) -> float:
        """Average thrust over the burn, N."""
        return float(self.summary["average_thrust_n"])

    @property
    def peak_thrust_n(self) -> float:
        """Peak thrust, N."""
        return float(self.summary["peak_thrust_n"])

    @property
    def burn_time_s(self) -> float:
        """Burn time, s."""
        return float(self.summary["burn_time_s"])

    @property
    def propellant_mass_kg(self) -> Optional[float]:
        """Propellant mass from the file's header, kg (None if it has none)."""
        value = self.summary.get("propellant_mass_kg")
        return None if value is None else float(value)

    def plot(self, ax=None):
        """The thrust curve with matplotlib; returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots()
        ax.plot(self.time_s, self.thrust_n)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("thrust [N]")
        ax.set_title(f"{self.designation or ''} ({self.impulse_class or '?'})")
        return ax

    def __repr__(self) -> str:
        return (
            f"Motor({self.designation!r}, class {self.impulse_class}, "
            f"{self.total_impulse_n_s:.6g} N s in {self.burn_time_s:.6g} s)"
        )


def motor(path: Union[str, os.PathLike]) -> Motor:
    """Reads the motor file at ``path``; :class:`~varmass.ScenarioError` if
    it is refused (with its line)."""
    return Motor(json.loads(_core.motor(os.fspath(path))))
