#!/bin/sh
# One sitting of BENCHMARKS.md's current set: varmass and the native peers it is compared with,
# timed back to back on a quiet machine, raw outputs into bench/results/<commit>/.
#   bench/run_sitting.sh            (after bench/run_peers.sh once built the peers in $WORK)
# Runs: peer_timing x3 (A, B, bare RHS, model, throughput) and its sweep x1; odeint and Hairer
# x2; the C bare right-hand sides; SciPy (7 x 200); varmass bench on A and B x3.
# Environment: CARGO_TARGET_DIR, WORK (default /tmp/native), VENV (default /tmp/peers),
# SHARED (default ../shared/bench beside the repository). Takes about 7 minutes.
set -eu
REPO=$(cd "$(dirname "$0")/.." && pwd)
SHARED=${SHARED:-$REPO/../shared/bench}
WORK=${WORK:-/tmp/native}
VENV=${VENV:-/tmp/peers}
T=${CARGO_TARGET_DIR:-$REPO/target}/dist
cd "$REPO"
cargo build --profile dist -p varmass --example peer_timing
cargo build --profile dist -p varmass-cli
R=$REPO/bench/results/$(git rev-parse --short HEAD)
mkdir -p "$R"
load() { cut -d' ' -f1-3 /proc/loadavg; }
stamp() { echo "== $1 at $(git -C "$REPO" rev-parse --short HEAD) $(date -u +%H:%M:%S) (load $(load))"; }
for i in 1 2 3; do
  stamp "peer_timing run $i" > "$R/varmass_run$i.txt"
  "$T/examples/peer_timing" --only a,b,rhs,model,throughput > "$R/varmass_run$i.json" 2>> "$R/varmass_run$i.txt"
done
stamp sweep > "$R/varmass_sweep.txt"
"$T/examples/peer_timing" --only sweep > "$R/varmass_sweep.json" 2>> "$R/varmass_sweep.txt"
for i in 1 2; do
  for p in odeint_bench hairer_bench; do
    stamp "$p run $i" > "$R/${p}_run$i.txt"
    "$WORK/build/$p" "$R/${p}_run$i.json" 20000 5000 7 >> "$R/${p}_run$i.txt"
  done
done
stamp rhs_bare > "$R/rhs_bare_run1.txt"
"$WORK/build/rhs_bare" "$R/rhs_bare_run1.json" 20000000 7 >> "$R/rhs_bare_run1.txt"
stamp scipy > "$R/scipy_run1.txt"
"$VENV/bin/python" "$SHARED/scipy_tsiolkovsky.py" --repeats 200 --batches 7 --json "$R/scipy_run1.json" >> "$R/scipy_run1.txt"
: > "$R/cli_bench.txt"
for i in 1 2 3; do
  stamp "varmass bench A run $i" >> "$R/cli_bench.txt"
  "$T/varmass" bench examples/tsiolkovsky-vertical.toml --repeat 20000 > "$R/cli_A_run$i.json"
  stamp "varmass bench B run $i" >> "$R/cli_bench.txt"
  "$T/varmass" bench examples/ascent-3dof.toml --repeat 5000 > "$R/cli_B_run$i.json"
done
echo "results in $R"
