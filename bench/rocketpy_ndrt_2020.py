#!/usr/bin/env python3
"""RocketPy reference run of NDRT 2020 (Notre Dame Rocket Team, 2020-02-23)
on the inputs of examples/ndrt-2020.toml: RocketPy's notebook
(docs/examples/ndrt_2020_flight_sim.ipynb, shared/data/rocketpy-flights/
ndrt_2020/params.md) in its own coordinates (rocket "nose_to_tail", motor
"combustion_chamber_to_nozzle"), the weather profile CSV of data/weather/ as
a custom atmosphere with its wind, gravity 9.81.

Usage:  /work/peers-venv/bin/python bench/rocketpy_ndrt_2020.py [--no-added-mass] [--full-jet-damping] [--json PATH]
"""

import math
import sys

from rocketpy import Rocket, SolidMotor

import rocketpy_flights as rf

FLIGHT = "ndrt_2020"


def main() -> int:
    args = rf.parse_args(FLIGHT)
    rf.quiet()
    env = rf.profile_environment(
        rf.data("weather", "ndrt_2020_weather_profile_2020-02-23T16Z.csv"),
        gravity=9.81, latitude=41.775447, longitude=-86.572467, elevation=206)
    motor = SolidMotor(
        thrust_source=rf.data("motors", "Cesaroni_4895L1395-P.eng"),
        burn_time=3.433, dry_mass=1.848, dry_inertia=(0, 0, 0),
        center_of_dry_mass_position=-0.35, grains_center_of_mass_position=-0.35,
        grain_number=5, grain_separation=0.003, grain_density=1519.708,
        grain_outer_radius=0.033, grain_initial_inner_radius=0.015,
        grain_initial_height=0.12, nozzle_radius=0.02475, throat_radius=0.01075,
        interpolation_method="linear", nozzle_position=0,
        coordinate_system_orientation="combustion_chamber_to_nozzle")
    rocket = Rocket(radius=0.1015, mass=18.998, inertia=(73.316, 73.316, 0.15982),
                    power_off_drag=0.44, power_on_drag=0.44,
                    center_of_mass_without_motor=1.3,
                    coordinate_system_orientation="nose_to_tail")
    rocket.set_rail_buttons(1.5, 2, 45)
    rocket.add_motor(motor, position=3.391)
    rocket.add_nose(length=0.610, kind="tangent", position=0)
    rocket.add_trapezoidal_fins(4, span=0.165, root_chord=0.152, tip_chord=0.0762,
                                position=3.050, sweep_angle=13, radius=0.0775)
    rocket.add_tail(top_radius=0.1015, bottom_radius=0.0775, length=0.127, position=1.2)
    rocket.add_parachute("Drogue", cd_s=1.5 * math.pi * 0.6096**2 / 4, trigger="apogee",
                         sampling_rate=105, lag=1, noise=(0, 8.3, 0.5), **rf.chute_kw(args))
    rocket.add_parachute("Main", cd_s=2.2 * math.pi * 3.048**2 / 4, trigger=167.64,
                         sampling_rate=105, lag=1, noise=(0, 8.3, 0.5), **rf.chute_kw(args))
    f = rf.fly(rocket, env, args, rail_length=3.353, inclination=90, heading=181)
    return rf.report(FLIGHT, f, env, motor, rocket, args)


if __name__ == "__main__":
    sys.exit(main())
