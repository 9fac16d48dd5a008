#!/usr/bin/env python3
"""RocketPy reference run of Valetudo (Projeto Jupiter, LASC 2019) on the
inputs of examples/valetudo.toml: RocketPy's notebook
(docs/examples/valetudo_flight_sim.ipynb, shared/data/rocketpy-flights/
valetudo/params.md): the default ISA standard atmosphere, no wind,
Somigliana gravity (gravity=None), the Keron CSV thrust curve and the
RASAero drag tables of data/.

Usage:  /work/peers-venv/bin/python bench/rocketpy_valetudo.py [--no-added-mass] [--full-jet-damping] [--json PATH]
"""

import sys

from rocketpy import Environment, Rocket, SolidMotor

import rocketpy_flights as rf

FLIGHT = "valetudo"


def main() -> int:
    args = rf.parse_args(FLIGHT)
    rf.quiet()
    env = Environment(latitude=-23.363611, longitude=-48.011389, elevation=668)
    motor = SolidMotor(
        thrust_source=rf.data("motors", "keron_thrust_curve.csv"),
        burn_time=5.274, dry_mass=0.001, dry_inertia=(0, 0, 0),
        center_of_dry_mass_position=0.42, grains_center_of_mass_position=0.42,
        grain_number=6, grain_separation=0.006, grain_density=1707,
        grain_outer_radius=0.0214, grain_initial_inner_radius=0.00965,
        grain_initial_height=0.120, nozzle_radius=0.021642, throat_radius=0.008,
        interpolation_method="linear", nozzle_position=0,
        coordinate_system_orientation="nozzle_to_combustion_chamber")
    rocket = Rocket(radius=0.04045, mass=8.257, inertia=(3.675, 3.675, 0.007),
                    power_off_drag=rf.data("flights", "valetudo", "Cd_PowerOff_RASAero.csv"),
                    power_on_drag=rf.data("flights", "valetudo", "Cd_PowerOn_RASAero.csv"),
                    center_of_mass_without_motor=0,
                    coordinate_system_orientation="tail_to_nose")
    rocket.set_rail_buttons(0.224, -0.93, 30)
    rocket.add_motor(motor, position=-1.024)
    rocket.add_nose(length=0.274, kind="tangent", position=1.134)
    rocket.add_trapezoidal_fins(3, span=0.077, root_chord=0.058, tip_chord=0.018,
                                position=-0.906)
    rocket.add_parachute("Drogue", cd_s=0.349 * 1.3, trigger="apogee", sampling_rate=105,
                         lag=1, noise=(0, 8.3, 0.5), **rf.chute_kw(args))
    f = rf.fly(rocket, env, args, rail_length=5.7, inclination=84.7, heading=53)
    return rf.report(FLIGHT, f, env, motor, rocket, args)


if __name__ == "__main__":
    sys.exit(main())
