#!/usr/bin/env python3
"""The rail inclination each flight of `bench/rocketpy_mc_calisto.py` flew.

RocketPy 1.13.0's MonteCarlo builds each Flight with
`rail_length=self.flight._randomize_rail_length(),
inclination=self.flight._randomize_inclination(),
heading=self.flight._randomize_heading()`, and each of these draws a whole
new dictionary of the StochasticFlight (`dict_generator`), which becomes
`last_rnd_dict`, the inputs log. So the log holds the third draw: its
heading is the one flown, its inclination is not (the second draw's is).
This script replays the StochasticFlight's generator with the seed the MC
used (`_set_stochastic(1009)`, the 10th model of `build_monte_carlo`),
checks that every replayed heading equals the logged one, and writes the
flown inclination of each flight.

Usage (from the project's root):
    /work/peers-venv/bin/python bench/rocketpy_mc_flown_inputs.py \
        bench/results/rocketpy_mc_calisto/flights.csv \
        bench/results/rocketpy_mc_calisto/flown_inclination.csv
"""

from __future__ import annotations

import csv
import os
import sys
import warnings

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED_BENCH = os.path.join(HERE, "..", "..", "shared", "bench")
FLIGHT_MODEL_SEED = 1009  # 1000 + the StochasticFlight's place in `models`


def main() -> int:
    flights_csv, out_csv = sys.argv[1], sys.argv[2]
    warnings.filterwarnings("ignore")
    sys.path.insert(0, os.path.abspath(SHARED_BENCH))
    import numpy as np  # noqa: F401
    from rocketpy.stochastic import StochasticFlight
    import rocketpy_calisto as base

    env = base.build_env()
    rocket = base.build_rocket(base.build_motor())
    flight = base.fly(rocket, env)
    model = StochasticFlight(flight=flight, inclination=1.0, heading=2.0)
    model._set_stochastic(FLIGHT_MODEL_SEED)
    rows = list(csv.DictReader(open(flights_csv)))
    out = []
    for row in sorted(rows, key=lambda r: int(r["index"])):
        model._randomize_rail_length()
        inclination = model._randomize_inclination()
        heading = model._randomize_heading()
        logged = float(row["heading"])
        if heading != logged:
            print(f"flight {row['index']}: replayed heading {heading} != logged {logged}")
            return 1
        out.append({"index": row["index"], "inclination_flown": inclination,
                    "inclination_logged": row["inclination"], "heading": heading})
    with open(out_csv, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(out[0].keys()))
        writer.writeheader()
        writer.writerows(out)
    print(f"{len(out)} flights: every replayed heading equals the logged one")
    return 0


if __name__ == "__main__":
    sys.exit(main())
