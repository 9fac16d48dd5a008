#!/usr/bin/env python3
"""Calisto as RocketPy's MonteCarlo rebuilds it, every standard deviation
zero, against the rocket it was built from (docs/validation.md, "Monte
Carlo").

`build_monte_carlo` of the shared `rocketpy_calisto.py` with each
Stochastic* attribute's standard deviation set to 0 (and the positions
nominal): `StochasticRocket.create_object()` then gives the nominal rocket,
flown as the MonteCarlo flies it, beside the deterministic rocket, both with
numpy seeded 0 (the parachute trigger noise). RocketPy 1.13.0's
`StochasticRocket.create_object` adds the parachutes without their
`radius`, `height` and `porosity`, so the MonteCarlo's canopies take
RocketPy's default size (radius sqrt(cd_s / (1.4 pi)), height = radius)
instead of the 1.5 m of `rocketpy_calisto.py`, which changes the canopies'
added mass.

Usage: /work/peers-venv/bin/python bench/rocketpy_mc_nominal.py
"""

from __future__ import annotations

import os
import sys
import tempfile
import warnings

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED_BENCH = os.path.join(HERE, "..", "..", "shared", "bench")


def main() -> int:
    warnings.filterwarnings("ignore")
    sys.path.insert(0, os.path.abspath(SHARED_BENCH))
    import numpy as np
    from rocketpy import Flight
    import rocketpy_calisto as base

    env = base.build_env()
    motor = base.build_motor()
    rocket = base.build_rocket(motor)
    flight = base.fly(rocket, env)
    with tempfile.TemporaryDirectory() as folder:
        _, models = base.build_monte_carlo(env, motor, rocket, flight,
                                           os.path.join(folder, "mc"))
    for model in models:
        for key, value in list(model.__dict__.items()):
            if isinstance(value, tuple) and len(value) == 3 and callable(value[-1]):
                model.__dict__[key] = (value[0], 0.0, value[2])
    s_env, s_rocket = models[0], models[8]

    def nominal_position(position):
        if isinstance(position, tuple):
            return position[0].z if hasattr(position[0], "z") else position[0]
        return position

    s_rocket._randomize_position = nominal_position
    rebuilt = s_rocket.create_object()
    for name, built in (("deterministic rocket", rocket), ("MonteCarlo's rebuilt rocket", rebuilt)):
        np.random.seed(0)
        f = Flight(rocket=built, environment=s_env.create_object(), **base.FLIGHT_KW)
        chutes = ", ".join(f"{p.name} radius {p.radius:.3f} m height {p.height:.3f} m"
                           for p in built.parachutes)
        print(f"{name}: apogee {f.apogee - env.elevation:.3f} m at ({f.apogee_x:.2f}, "
              f"{f.apogee_y:.2f}) m; landing at {f.t_final:.3f} s, ({f.x_impact:.2f}, "
              f"{f.y_impact:.2f}) m; {chutes}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
