#!/bin/sh
# Throughput of scenario A (1e6 solves on 1 and 2 threads, rayon) from the peer_timing example,
# tried TRIES times; each try's JSON keeps the load average seen, since on a shared 2-core
# machine another job halves the 2-thread figure. bench/report.py lists every try.
#   bench/run_throughput.sh [tries=5]
set -eu
REPO=$(cd "$(dirname "$0")/.." && pwd)
TRIES=${1:-5}
cd "$REPO"
cargo build --profile dist -p varmass --example peer_timing
BIN=${CARGO_TARGET_DIR:-$REPO/target}/dist/examples/peer_timing
for i in $(seq 1 "$TRIES"); do
  echo "== throughput try $i (load $(cut -d' ' -f1-3 /proc/loadavg))"
  "$BIN" --only throughput > "bench/results/throughput_try$i.json"
done
