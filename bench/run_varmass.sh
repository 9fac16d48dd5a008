#!/bin/sh
# varmass's side of BENCHMARKS.md: the peer-style timing program (the tuned `dist` build), run RUNS times
# as separate processes, like the native peers' 3 process runs; JSON to bench/results/.
#   bench/run_varmass.sh [runs=3] [extra peer_timing options, e.g. --only a,b]
set -eu
REPO=$(cd "$(dirname "$0")/.." && pwd)
RUNS=${1:-3}
[ $# -gt 0 ] && shift
cd "$REPO"
cargo build --profile dist -p varmass --example peer_timing
BIN=${CARGO_TARGET_DIR:-$REPO/target}/dist/examples/peer_timing
mkdir -p bench/results
for i in $(seq 1 "$RUNS"); do
  echo "== varmass peer_timing run $i at $(git rev-parse --short HEAD) (load $(cut -d' ' -f1-3 /proc/loadavg))" \
    | tee "bench/results/varmass_run$i.txt"
  "$BIN" "$@" > "bench/results/varmass_run$i.json" 2>> "bench/results/varmass_run$i.txt"
done
