#!/usr/bin/env python3
"""The landing points of Calisto's Monte Carlo, varmass beside RocketPy,
with each one's 1σ, 2σ and 3σ covariance ellipses (docs/validation.md,
"Monte Carlo"; docs/mc_calisto_landing.png).

varmass's points come from the `samples.csv` of
`varmass mc examples/mc-calisto.toml --out DIR`, RocketPy's from
`bench/results/rocketpy_mc_calisto/flights.csv`. The ellipses are drawn as
varmass's `mc_landing` plot draws them: the points at Mahalanobis distance
k = 1, 2, 3 from the mean under the sample covariance.

Usage (from the project's root):
    /work/peers-venv/bin/python bench/plot_mc_landing.py DIR/samples.csv docs/mc_calisto_landing.png
"""

from __future__ import annotations

import csv
import os
import sys

os.environ.setdefault("MPLBACKEND", "Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROCKETPY = os.path.join(HERE, "results", "rocketpy_mc_calisto", "flights.csv")


def columns(path, names):
    with open(path) as handle:
        rows = list(csv.DictReader(handle))
    return [np.array([float(r[n]) for r in rows if r[n] != ""]) for n in names]


def ellipse(mean, covariance, k, count=361):
    values, vectors = np.linalg.eigh(covariance)
    t = np.linspace(0.0, 2.0 * np.pi, count)
    circle = np.stack([np.cos(t), np.sin(t)])
    points = vectors @ (k * np.sqrt(values)[:, None] * circle)
    return mean[0] + points[0], mean[1] + points[1]


def main() -> int:
    samples, out = sys.argv[1], sys.argv[2]
    ours = columns(samples, ["flight.landing.east_m", "flight.landing.north_m"])
    theirs = columns(ROCKETPY, ["x_impact", "y_impact"])
    figure, axis = plt.subplots(figsize=(8, 9))
    for name, (east, north), colour, drawn in [
            ("varmass", ours, "tab:blue", 2000),
            ("RocketPy 1.13.0 MonteCarlo", theirs, "tab:orange", 400)]:
        mean = np.array([east.mean(), north.mean()])
        covariance = np.cov(np.stack([east, north]))
        axis.scatter(east[:drawn], north[:drawn], s=5, alpha=0.35, color=colour, linewidths=0)
        for k, style in zip((1, 2, 3), ("-", "--", ":")):
            axis.plot(*ellipse(mean, covariance, k), style, color=colour, lw=1.6,
                      label=f"{name}: {k}σ" if k == 1 else f"{k}σ")
        axis.plot(*mean, "x", color=colour, ms=9, mew=2,
                  label=f"{name}: mean of {east.size} ({mean[0]:.1f}, {mean[1]:.1f}) m, "
                        f"sd {np.sqrt(covariance[0, 0]):.1f}, {np.sqrt(covariance[1, 1]):.1f} m")
    axis.plot(0, 0, "k^", ms=7, label="launch point")
    axis.set_xlabel("east [m]")
    axis.set_ylabel("north [m]")
    axis.set_xlim(-350, 350)
    axis.set_aspect("equal")
    axis.grid(alpha=0.3)
    axis.legend(loc="lower left", fontsize=8)
    axis.set_title("Calisto with RocketPy's stochastic inputs: landing points\n"
                   "(varmass's first 2000 of its samples drawn; ellipses of all)", fontsize=11)
    figure.tight_layout()
    figure.savefig(out, dpi=90)
    return 0


if __name__ == "__main__":
    sys.exit(main())
