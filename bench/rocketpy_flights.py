#!/usr/bin/env python3
"""Shared helpers of the RocketPy reference runs of the measured flights
(bench/rocketpy_bella_lui.py, rocketpy_ndrt_2020.py, rocketpy_valetudo.py):
the weather profile CSV that varmass reads (data/weather/) turned into
RocketPy's `custom_atmosphere` (the same nodes, linear between them,
constant beyond, wind u east and v north included), the figures both sides
report, and the output files in bench/results/rocketpy/.

Every script flies RocketPy's notebook inputs (shared/data/rocketpy-flights/
<flight>/params.md) exactly as the matching examples/<flight>.toml gives
them to varmass. numpy's global RNG is seeded (0) before each flight, so the
parachute trigger noise (noise=(0, 8.3, 0.5)) is the same run to run.

Options of every script:
  --json PATH       write the figures there (default bench/results/rocketpy/<flight>_rocketpy_<version>.json)
  --no-added-mass   give every parachute a 1 mm canopy radius and height, so that
                    RocketPy's added air mass m_a = rho (2/3) pi R^2 h (which varmass
                    does not model) vanishes: isolates that term in the landing
  --full-jet-damping  replace RocketPy's nozzle gyration tensor S11 = S33/2 + c^2/4 by
                    S33/2 + c^2 (c = nozzle to centre of dry mass; the exit-plane
                    integral, RocketPy PR #1188, and varmass's exit-point model
                    (theory V.15, V.62)): isolates the jet damping's lever-arm term
  --cdm-to-cm       turn RocketPy's r_CM = com_to_cdm_function and r_NOZ = nozzle_to_cdm
                    around, so that they run from the centre of dry mass to the centre of
                    mass and to the nozzle as its equations of motion want (RocketPy
                    issue #1186 / PR #1196; varmass takes every lever arm from the
                    centre of mass): isolates that sign
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import platform
import sys
import warnings

os.environ.setdefault("MPLBACKEND", "Agg")

import numpy as np  # noqa: E402
from importlib.metadata import version as _pkg_version  # noqa: E402

from rocketpy import Environment, Flight  # noqa: E402

ROCKETPY_VERSION = _pkg_version("rocketpy")
HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
DATA = os.path.join(REPO, "data")
RESULTS = os.path.join(HERE, "results", "rocketpy")


def data(*parts: str) -> str:
    """A file of the repository's data/ folder."""
    return os.path.join(DATA, *parts)


def read_profile(path: str) -> dict[str, list[tuple[float, float]]]:
    """The weather profile's columns as RocketPy's (height ASL m, value) lists."""
    with open(path, newline="") as fh:
        rows = [r for r in fh if r.strip() and not r.lstrip().startswith("#")]
    reader = csv.DictReader(rows)
    out: dict[str, list[tuple[float, float]]] = {
        "pressure": [], "temperature": [], "wind_u": [], "wind_v": []}
    for row in reader:
        h = float(row["height_asl_m"])
        out["pressure"].append((h, float(row["pressure_pa"])))
        out["temperature"].append((h, float(row["temperature_k"])))
        out["wind_u"].append((h, float(row["wind_u_east_mps"])))
        out["wind_v"].append((h, float(row["wind_v_north_mps"])))
    return out


def profile_environment(profile_csv: str, **env_kw) -> Environment:
    """An Environment flying the weather profile CSV as a custom atmosphere."""
    env = Environment(**env_kw)
    p = read_profile(profile_csv)
    env.set_atmospheric_model(type="custom_atmosphere", pressure=p["pressure"],
                              temperature=p["temperature"], wind_u=p["wind_u"],
                              wind_v=p["wind_v"])
    return env


def parse_args(flight: str) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", default=None)
    ap.add_argument("--no-added-mass", action="store_true")
    ap.add_argument("--full-jet-damping", action="store_true")
    ap.add_argument("--cdm-to-cm", action="store_true")
    args = ap.parse_args()
    if args.json is None:
        tag = ("_no_added_mass" if args.no_added_mass else "") + (
            "_full_jet_damping" if args.full_jet_damping else "") + (
            "_cdm_to_cm" if args.cdm_to_cm else "")
        args.json = os.path.join(RESULTS, f"{flight}{tag}_rocketpy_{ROCKETPY_VERSION}.json")
    return args


def chute_kw(args: argparse.Namespace) -> dict:
    """Extra parachute arguments: none, or a 1 mm canopy (no added mass)."""
    return dict(radius=1e-3, height=1e-3) if args.no_added_mass else {}


def full_jet_damping(rocket) -> None:
    """S_noz with the whole c^2 lever-arm term (see --full-jet-damping)."""
    from rocketpy.mathutils.vector_matrix import Matrix
    s33 = 0.5 * rocket.motor.nozzle_radius**2
    s11 = 0.5 * s33 + rocket.nozzle_to_cdm**2
    rocket.nozzle_gyration_tensor = Matrix([[s11, 0, 0], [0, s11, 0], [0, 0, s33]])


def cdm_to_cm(rocket) -> None:
    """r_CM and r_NOZ from the centre of dry mass (see --cdm-to-cm)."""
    rocket.com_to_cdm_function = -1 * rocket.com_to_cdm_function
    rocket.nozzle_to_cdm = -rocket.nozzle_to_cdm


def variant(args: argparse.Namespace) -> str:
    parts = []
    if args.no_added_mass:
        parts.append("no added mass (1 mm canopies)")
    if args.full_jet_damping:
        parts.append("full jet damping (S11 = S33/2 + c^2)")
    if args.cdm_to_cm:
        parts.append("lever arms from the centre of dry mass (r_CM, r_NOZ turned around)")
    return ", ".join(parts) or "notebook"


def fly(rocket, env, args: argparse.Namespace | None = None, **flight_kw) -> Flight:
    if args is not None and args.cdm_to_cm:
        cdm_to_cm(rocket)
    if args is not None and args.full_jet_damping:
        full_jet_damping(rocket)
    np.random.seed(0)
    return Flight(rocket=rocket, environment=env, **flight_kw)


def summary(f: Flight, env: Environment) -> dict:
    """The figures varmass is compared on: heights above the ground, the
    centre of dry mass's (RocketPy's state)."""
    vz = np.asarray(f.vz[:, 1], dtype=float)
    tz = np.asarray(f.vz[:, 0], dtype=float)
    k = int(np.argmax(vz))
    return {
        "apogee_agl_m": float(f.apogee - env.elevation),
        "apogee_time_s": float(f.apogee_time),
        "apogee_x_m": float(f.apogee_x),
        "apogee_y_m": float(f.apogee_y),
        "out_of_rail_time_s": float(f.out_of_rail_time),
        "out_of_rail_velocity_mps": float(f.out_of_rail_velocity),
        "max_speed_mps": float(f.max_speed),
        "max_speed_time_s": float(f.max_speed_time),
        "max_vertical_speed_mps": float(vz[k]),
        "max_vertical_speed_time_s": float(tz[k]),
        "max_mach": float(f.max_mach_number),
        "t_final_s": float(f.t_final),
        "x_impact_m": float(f.x_impact),
        "y_impact_m": float(f.y_impact),
        "impact_velocity_mps": float(f.impact_velocity),
        "parachute_events": [[float(e[0]), e[1].name] for e in f.parachute_events],
        "solver_steps": int(len(f.solution) - 1),
    }


def report(flight: str, f: Flight, env: Environment, motor, rocket,
           args: argparse.Namespace) -> int:
    """Prints the figures and writes them as JSON."""
    s = summary(f, env)
    res = {
        "flight": flight,
        "variant": variant(args),
        "versions": {"python": platform.python_version(), "rocketpy": ROCKETPY_VERSION,
                     "numpy": np.__version__},
        "motor": {"total_impulse_Ns": float(motor.total_impulse),
                  "propellant_initial_mass_kg": float(motor.propellant_initial_mass),
                  "burn_out_time_s": float(motor.burn_out_time),
                  "exhaust_velocity_mps": float(motor.exhaust_velocity.get_value(0))},
        "rocket": {"total_mass_t0_kg": float(rocket.total_mass(0)),
                   "static_margin_t0": float(rocket.static_margin(0))},
        "environment": {"elevation_m": float(env.elevation),
                        "gravity_surface_mps2": float(env.gravity(env.elevation)),
                        "density_surface": float(env.density(env.elevation)),
                        "wind_u_surface": float(env.wind_velocity_x(env.elevation)),
                        "wind_v_surface": float(env.wind_velocity_y(env.elevation))},
        "flight_figures": s,
    }
    print(f"rocketpy {ROCKETPY_VERSION} numpy {np.__version__} python "
          f"{platform.python_version()}: {flight} ({res['variant']})")
    print(f"motor: {res['motor']}")
    print(f"rocket: {res['rocket']}  env: {res['environment']}")
    print(f"rail exit {s['out_of_rail_time_s']:.4f} s at {s['out_of_rail_velocity_mps']:.3f} m/s")
    print(f"apogee {s['apogee_agl_m']:.3f} m AGL at {s['apogee_time_s']:.3f} s "
          f"(x {s['apogee_x_m']:.3f}, y {s['apogee_y_m']:.3f} m)")
    print(f"max speed {s['max_speed_mps']:.3f} m/s at {s['max_speed_time_s']:.3f} s "
          f"(Mach {s['max_mach']:.4f}); max vertical speed "
          f"{s['max_vertical_speed_mps']:.3f} m/s at {s['max_vertical_speed_time_s']:.3f} s")
    print(f"landing {s['t_final_s']:.3f} s at x {s['x_impact_m']:.3f}, y {s['y_impact_m']:.3f} m, "
          f"vz {s['impact_velocity_mps']:.3f} m/s; parachutes {s['parachute_events']}; "
          f"{s['solver_steps']} steps")
    os.makedirs(os.path.dirname(args.json) or ".", exist_ok=True)
    with open(args.json, "w") as fh:
        json.dump(res, fh, indent=2)
    return 0


def quiet() -> None:
    warnings.filterwarnings("ignore", category=RuntimeWarning)
    warnings.filterwarnings("ignore", message="This class is still under testing")


if __name__ == "__main__":
    sys.exit("run rocketpy_bella_lui.py, rocketpy_ndrt_2020.py or rocketpy_valetudo.py")
