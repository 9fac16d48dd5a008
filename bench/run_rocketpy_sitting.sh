#!/bin/sh
# One sitting of the 6-DOF and Monte Carlo speed figures of BENCHMARKS.md
# (issues 10 and 11): RocketPy 1.13's `Flight` and `MonteCarlo` and varmass's
# Calisto flight and 1000-flight `mc`, timed back to back in the same minutes,
# raw outputs into bench/results/<commit>/rocketpy_sitting/.
#   bench/run_rocketpy_sitting.sh [BASELINE_BENCH BASELINE_VARMASS]
# With a baseline (the calisto_flight bench binary and the varmass binary of an
# earlier commit), each varmass run is alternated with the baseline's.
# Environment: CARGO_TARGET_DIR, VENV (default /work/peers-venv, RocketPy 1.13),
# SHARED (default ../shared/bench beside the repository). About 4 minutes.
# The baseline reads this tree's examples/mc-calisto.toml.
set -eu
REPO=$(cd "$(dirname "$0")/.." && pwd)
SHARED=${SHARED:-$REPO/../shared/bench}
VENV=${VENV:-/work/peers-venv}
T=${CARGO_TARGET_DIR:-$REPO/target}
cd "$REPO"
cargo build --release -p varmass-cli
BENCH=$(cargo bench -p varmass --bench calisto_flight --no-run 2>&1 | sed -n 's/.*Executable .*(\(.*\)).*/\1/p' | tail -1)
case "$BENCH" in /*) ;; *) BENCH=$REPO/$BENCH ;; esac
R=$REPO/bench/results/$(git rev-parse --short HEAD)/rocketpy_sitting
mkdir -p "$R"
stamp() { echo "== $1 $(date -u +%H:%M:%S) (load $(cut -d' ' -f1-3 /proc/loadavg))"; }
flights() { VARMASS_CALISTO_FLIGHTS=300 "$1" --bench none 2>&1 | grep '^calisto flight'; }
mc() { /usr/bin/time -f "wall %e s user %U s sys %S s max RSS %M kB" "$@" >/dev/null 2>>"$R/mc.txt"; }
: > "$R/flight.txt"
: > "$R/mc.txt"
# Four rounds, each RocketPy's Flight twice, then varmass (and the baseline).
for i in 1 2 3 4; do
  stamp "RocketPy Flight x2, round $i" >> "$R/flight.txt"
  (cd "$SHARED" && "$VENV/bin/python" rocketpy_calisto.py --runs 2 --mc-n 0 --mc-runs 0 \
      --json "$R/rocketpy_flight_$i.json") 2>&1 | grep -E 'Flight\(\) full flight' >> "$R/flight.txt"
  stamp "varmass calisto_flight round $i" >> "$R/flight.txt"
  flights "$BENCH" >> "$R/flight.txt"
  if [ $# -ge 1 ]; then
    stamp "baseline calisto_flight round $i" >> "$R/flight.txt"
    flights "$1" >> "$R/flight.txt"
  fi
done
stamp "RocketPy MonteCarlo 20 flights" >> "$R/mc.txt"
(cd "$SHARED" && "$VENV/bin/python" rocketpy_calisto.py --runs 1 --mc-n 20 --mc-runs 1 \
    --json "$R/rocketpy_mc20.json") 2>&1 | grep -E 'monte_carlo|Flight\(\)' >> "$R/mc.txt"
for i in 1 2 3 4 5; do
  stamp "varmass mc 1000 flights, 2 threads, run $i" >> "$R/mc.txt"
  mc "$T/release/varmass" mc examples/mc-calisto.toml --samples 1000 --threads 2
  if [ $# -ge 2 ]; then
    stamp "baseline mc 1000 flights, 2 threads, run $i" >> "$R/mc.txt"
    mc "$2" mc examples/mc-calisto.toml --samples 1000 --threads 2
  fi
done
stamp "varmass mc 1000 flights, 1 thread" >> "$R/mc.txt"
mc "$T/release/varmass" mc examples/mc-calisto.toml --samples 1000 --threads 1
stamp done >> "$R/mc.txt"
echo "results in $R"
