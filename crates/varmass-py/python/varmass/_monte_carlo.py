"""Monte Carlo runs of a scenario's ``[[dispersion]]`` (see :class:`MonteCarlo`)."""

from __future__ import annotations


class MonteCarlo:
    """Placeholder, filled in below."""
