#!/usr/bin/env python3
"""RocketPy reference run of Bella Lui (EPFL Rocket Team, 2020-02-22) on the
inputs of examples/bella-lui.toml: RocketPy's notebook
(docs/examples/bella_lui_flight_sim.ipynb, shared/data/rocketpy-flights/
bella_lui/params.md) with the drag table given to the constructor (so the
flight uses it, see params.md's note), the weather profile CSV of
data/weather/ as a custom atmosphere with its wind, gravity 9.81.

Usage:  /work/peers-venv/bin/python bench/rocketpy_bella_lui.py [--no-added-mass] [--full-jet-damping] [--json PATH]
"""

import sys

from rocketpy import Rocket, SolidMotor

import rocketpy_flights as rf

FLIGHT = "bella_lui"


def main() -> int:
    args = rf.parse_args(FLIGHT)
    rf.quiet()
    env = rf.profile_environment(
        rf.data("weather", "bella_lui_weather_profile_2020-02-22T13Z.csv"),
        gravity=9.81, latitude=47.213476, longitude=9.003336, elevation=407)
    motor = SolidMotor(
        thrust_source=rf.data("motors", "AeroTech_K828FJ.eng"),
        burn_time=2.43, dry_mass=0.001, dry_inertia=(0, 0, 0),
        center_of_dry_mass_position=0.3, grains_center_of_mass_position=0.3,
        grain_number=3, grain_separation=0.003, grain_density=782.4,
        grain_outer_radius=0.042799, grain_initial_inner_radius=0.033147,
        grain_initial_height=0.1524, nozzle_radius=0.04445, throat_radius=0.0214376,
        interpolation_method="linear", nozzle_position=0,
        coordinate_system_orientation="nozzle_to_combustion_chamber")
    drag = rf.data("flights", "bella_lui", "bella_lui_drag_curve.csv")
    rocket = Rocket(radius=0.078, mass=18.226, inertia=(0.78267, 0.78267, 0.064244),
                    power_off_drag=drag, power_on_drag=drag,
                    center_of_mass_without_motor=0,
                    coordinate_system_orientation="tail_to_nose")
    rocket.set_rail_buttons(0.1, -0.5, 45)
    rocket.add_motor(motor, position=-1.1356)
    rocket.add_nose(length=0.242, kind="tangent", position=1.542)
    rocket.add_trapezoidal_fins(3, span=0.200, root_chord=0.280, tip_chord=0.125,
                                position=-0.75)
    rocket.add_tail(top_radius=0.078, bottom_radius=0.0675, length=0.050, position=-1.0856)
    rocket.add_parachute("Drogue", cd_s=0.785398, trigger="apogee", sampling_rate=105,
                         lag=1, noise=(0, 8.3, 0.5), **rf.chute_kw(args))
    f = rf.fly(rocket, env, args, rail_length=4.2, inclination=89, heading=45)
    return rf.report(FLIGHT, f, env, motor, rocket, args)


if __name__ == "__main__":
    sys.exit(main())
