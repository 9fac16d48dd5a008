#!/bin/sh
# Peak memory of `varmass run` (issue 5): examples/ode-oscillator.toml without its events, as
# fixed-step RK4 (h = 0.01 s) over spans of 1e3 ... 1e7 steps, without `--out` (events and the
# final state only) and with `--out` (the trajectory streamed to trajectory.csv), with no plot
# and with the default plot. Peak RSS is /usr/bin/time's "Maximum resident set size" (%M, KiB).
# Scenario files and outputs go to /tmp/varmass_memory (outputs deleted after each run).
#   CARGO_TARGET_DIR=... bench/run_memory.sh [largest exponent = 7]   > bench/results/memory.txt
# (after `cargo build --profile dist -p varmass-cli`: it runs target/dist/varmass).
set -eu
REPO=$(cd "$(dirname "$0")/.." && pwd)
TOP=${1:-7}
BIN=${CARGO_TARGET_DIR:-$REPO/target}/dist/varmass
DIR=/tmp/varmass_memory
mkdir -p "$DIR"
echo "# varmass binary $BIN, HEAD $(git -C "$REPO" rev-parse --short HEAD) (check the binary was built from it), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# steps | --out | plot | peak RSS (KiB) | wall (s) | user CPU (s) | trajectory.csv (bytes, rows)"
for n in $(seq 3 "$TOP"); do
  span=$(python3 -c "print(10**$n * 0.01)")
  for plot in none default; do
    f="$DIR/osc_1e${n}_$plot.toml"
    cat > "$f" <<TOML
[scenario]
name = "oscillator, 1e$n RK4 steps"
kind = "ode"

[parameters]
k = 4.0

[ode]
variables = ["x", "v"]
units = ["m", "m/s"]
initial = [1.0, 0.0]
rhs = ["v", "-k * x"]
span = [0.0, $span]

[integrator]
method = "rk4"
step = 0.01
max_steps = 200000000
TOML
    [ "$plot" = none ] && printf '\n[output]\nplot = []\n' >> "$f"
  done
  r=$(/usr/bin/time -f "%M %e %U" "$BIN" run "$DIR/osc_1e${n}_none.toml" 2>&1 >/dev/null | tail -1)
  echo "1e$n | no | - | $r | -"
  for plot in none default; do
    rm -rf "$DIR/out"
    r=$(/usr/bin/time -f "%M %e %U" "$BIN" run "$DIR/osc_1e${n}_$plot.toml" --out "$DIR/out" 2>&1 >/dev/null | tail -1)
    echo "1e$n | yes | $plot | $r | $(stat -c %s "$DIR/out/trajectory.csv") $(wc -l < "$DIR/out/trajectory.csv")"
    rm -rf "$DIR/out"
  done
done
