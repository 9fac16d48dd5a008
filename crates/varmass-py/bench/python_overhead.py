"""What a run costs from Python, against the same solve through the command
line's ``varmass bench`` and against SciPy's ``solve_ivp`` of the same
problem, all in one sitting.

    python crates/varmass-py/bench/python_overhead.py --cli target/release/varmass \
        --peers ../shared/bench

Prints one JSON object (CPU seconds per call, medians over batches):
- ``cli_bench_s``: ``varmass bench examples/tsiolkovsky-vertical.toml`` (the
  solve alone, the model built once);
- ``run_events_s``: ``scenario.run(trajectory=False)`` (the file read and
  checked again, the solve, the summary to JSON and back to a dict);
- ``run_trajectory_s``: ``scenario.run()`` (the same with the trajectory
  recorded and handed to numpy), and ``rows`` its length;
- ``loop_varmass_s``: a loop of ``--loop`` runs with the exhaust speed
  changed at each (``overrides``), per run;
- ``loop_scipy_s``: the same loop of SciPy's DOP853 on scenario A (the
  peer's own ``a_solve``, ``scipy_tsiolkovsky.py``), per run.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

import varmass

REPOSITORY = Path(__file__).resolve().parents[3]
EXAMPLE = REPOSITORY / "examples" / "tsiolkovsky-vertical.toml"


def per_call(fn, repeats: int, batches: int) -> float:
    """Median over batches of the CPU seconds per call."""
    for _ in range(3):
        fn(0)
    medians = []
    for b in range(batches):
        start = time.process_time()
        for i in range(repeats):
            fn(b * repeats + i)
        medians.append((time.process_time() - start) / repeats)
    return statistics.median(medians)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cli", required=True, help="the varmass binary")
    parser.add_argument("--peers", required=True, help="the folder of scipy_tsiolkovsky.py")
    parser.add_argument("--repeat", type=int, default=500)
    parser.add_argument("--batches", type=int, default=7)
    parser.add_argument("--loop", type=int, default=10_000)
    args = parser.parse_args()

    done = subprocess.run(
        [args.cli, "bench", str(EXAMPLE), "--repeat", "20000", "--batches", "7"],
        check=True,
        capture_output=True,
        text=True,
    )
    cli = json.loads(done.stdout)

    scenario = varmass.load(EXAMPLE)
    run_events = per_call(lambda i: scenario.run(trajectory=False), args.repeat, args.batches)
    run_trajectory = per_call(lambda i: scenario.run(), args.repeat, args.batches)
    rows = len(scenario.run().trajectory["t"])

    ws = [1900.0 + 200.0 * i / args.loop for i in range(args.loop)]
    start = time.process_time()
    apogees = [scenario.run({"parameters.w": w}, trajectory=False).final.state["x"] for w in ws]
    loop_varmass = (time.process_time() - start) / args.loop

    spec = importlib.util.spec_from_file_location("scipy_tsiolkovsky", Path(args.peers) / "scipy_tsiolkovsky.py")
    peer = importlib.util.module_from_spec(spec)
    sys.modules["scipy_tsiolkovsky"] = peer
    spec.loader.exec_module(peer)
    start = time.process_time()
    for _ in range(args.loop):
        peer.a_solve(with_mass=True)
    loop_scipy = (time.process_time() - start) / args.loop

    print(
        json.dumps(
            {
                "cli_bench_s": cli["cpu_s"]["median"],
                "cli_rhs_evals": cli["rhs_evals"],
                "run_events_s": run_events,
                "run_trajectory_s": run_trajectory,
                "rows": rows,
                "loop_varmass_s": loop_varmass,
                "loop_scipy_s": loop_scipy,
                "loop": args.loop,
                "apogee_spread_m": [min(apogees), max(apogees)],
            },
            indent=2,
        )
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
