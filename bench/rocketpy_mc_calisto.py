#!/usr/bin/env python3
"""RocketPy's MonteCarlo of Calisto, per flight: the reference of varmass's
`examples/mc-calisto.toml` (see docs/validation.md, "Monte Carlo").

The environment, motor, rocket, flight and the Stochastic* models (their
standard deviations) are those of the shared benchmark script
`rocketpy_calisto.py` (its `build_monte_carlo`, imported, not copied), with
the same seeds (each model's `_set_stochastic(1000 + i)`, numpy's global RNG
seeded 0) and `include_function_data=False`, run serially. What this script
adds: every flight's outputs and the inputs they depend on, as a CSV, and the
mean / standard deviation / count of each output with RocketPy's version, as
JSON.

Usage (from the project's root, the shared folder beside it):
    nice /work/peers-venv/bin/python bench/rocketpy_mc_calisto.py \
        --mc-n 300 --out bench/results/rocketpy_mc_calisto
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import io
import json
import math
import os
import platform
import sys
import tempfile
import time
import warnings

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_SHARED_BENCH = os.path.join(HERE, "..", "..", "shared", "bench")

# Outputs of each flight (RocketPy's Flight attribute names).
OUTPUTS = ["apogee", "apogee_time", "apogee_x", "apogee_y", "t_final", "x_impact",
           "y_impact", "impact_velocity", "out_of_rail_time", "out_of_rail_velocity",
           "max_mach_number", "max_speed"]
# Inputs written beside them (names in RocketPy's inputs log).
INPUTS = ["elevation", "inclination", "heading", "mass", "power_off_drag_factor",
          "power_on_drag_factor"]
# Inputs of the motor (the first of `motors` in the inputs log).
MOTOR_INPUTS = ["total_impulse", "grain_density", "position"]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--mc-n", type=int, default=300, help="flights")
    parser.add_argument("--out", required=True, help="folder for flights.csv, summary.json")
    parser.add_argument("--shared-bench", default=DEFAULT_SHARED_BENCH,
                        help="folder of rocketpy_calisto.py")
    args = parser.parse_args()
    warnings.filterwarnings("ignore", category=RuntimeWarning)
    warnings.filterwarnings("ignore", message="This class is still under testing")
    sys.path.insert(0, os.path.abspath(args.shared_bench))
    import numpy as np
    import rocketpy_calisto as base  # noqa: E402  (the shared script)

    env = base.build_env()
    motor = base.build_motor()
    rocket = base.build_rocket(motor)
    flight = base.fly(rocket, env)
    os.makedirs(args.out, exist_ok=True)
    started = time.perf_counter()
    cpu_started = base._cpu_now()
    with tempfile.TemporaryDirectory() as folder:
        mc, models = base.build_monte_carlo(env, motor, rocket, flight,
                                            os.path.join(folder, "mc"))
        mc.export_list = OUTPUTS
        for i, model in enumerate(models):
            model._set_stochastic(1000 + i)
        np.random.seed(0)
        with contextlib.redirect_stdout(io.StringIO()):
            mc.simulate(number_of_simulations=args.mc_n, append=False,
                        include_function_data=False)
        wall = time.perf_counter() - started
        cpu = base._cpu_now() - cpu_started
        inputs = {row["index"]: row for row in mc.inputs_log}
        outputs = {row["index"]: row for row in mc.outputs_log}
    rows = []
    for index in sorted(outputs):
        row = {"index": index}
        row.update({name: inputs[index].get(name) for name in INPUTS})
        motor_inputs = inputs[index]["motors"][0]
        row.update({f"motor_{name}": motor_inputs.get(name) for name in MOTOR_INPUTS})
        for chute in inputs[index]["parachutes"]:
            row[f"{chute['name']}_cd_s"] = chute["cd_s"]
            row[f"{chute['name']}_lag"] = chute["lag"]
        row.update({name: outputs[index][name] for name in OUTPUTS})
        # The apogee above the launch site drawn for this flight.
        row["apogee_agl"] = row["apogee"] - row["elevation"]
        row["landing_distance"] = math.hypot(row["x_impact"], row["y_impact"])
        rows.append(row)
    columns = list(rows[0].keys())
    with open(os.path.join(args.out, "flights.csv"), "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns)
        writer.writeheader()
        writer.writerows(rows)
    statistics = {}
    for name in columns[1:]:
        values = np.asarray([r[name] for r in rows], dtype=float)
        statistics[name] = {"count": int(values.size), "mean": float(values.mean()),
                            "sd": float(values.std(ddof=1))}
    summary = {
        "source": "RocketPy MonteCarlo of Calisto by bench/rocketpy_mc_calisto.py "
                  "(Stochastic* models of the shared rocketpy_calisto.py)",
        "licence": "RocketPy is MIT-licensed; these numbers are its outputs",
        "command": " ".join(["bench/rocketpy_mc_calisto.py"] + sys.argv[1:]),
        "versions": {"python": platform.python_version(),
                     "rocketpy": base.ROCKETPY_VERSION, "numpy": np.__version__},
        "flights_asked": args.mc_n,
        "flights_done": len(rows),
        "wall_s": wall,
        "cpu_s": cpu,
        "wall_per_flight_s": wall / max(len(rows), 1),
        "nominal_total_impulse_Ns": float(motor.total_impulse),
        "statistics": statistics,
    }
    with open(os.path.join(args.out, "summary.json"), "w") as handle:
        json.dump(summary, handle, indent=2)
        handle.write("\n")
    print(json.dumps({k: v for k, v in summary.items() if k != "statistics"}, indent=2))
    for name in ("apogee_agl", "x_impact", "y_impact"):
        s = statistics[name]
        print(f"{name}: mean {s['mean']:.3f} sd {s['sd']:.3f} n {s['count']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
