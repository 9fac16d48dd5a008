#!/usr/bin/env bash
# `varmass bench` of the two bundled benchmark examples before and after a
# change, beside the plain hand-written ODEs (solve_loop a, b), in one
# sitting. Usage: bench/run_issue9.sh BASE_CHECKOUT BASE_TARGET_DIR OUT
#   BASE_CHECKOUT   a checkout of the older commit (git worktree add ...)
#   BASE_TARGET_DIR its cargo target folder
#   OUT             the results file
# The older commit is built with its own release profile (then the tuned
# one), this tree with `--profile dist` (the tuned one now).
set -euo pipefail
base=$1; base_target=$2; out=$3
here=$(cd "$(dirname "$0")/.." && pwd)
(cd "$base" && CARGO_TARGET_DIR=$base_target cargo build -q --release -p varmass-cli)
(cd "$here" && cargo build -q --profile dist -p varmass-cli && cargo build -q --profile dist -p varmass --example solve_loop)
: > "$out"
for round in 1 2 3; do
  echo "round $round load $(cut -d' ' -f1-3 /proc/loadavg)" >> "$out"
  for ex in tsiolkovsky-vertical ascent-3dof; do
    rep=20000; [ "$ex" = ascent-3dof ] && rep=5000
    echo "before $ex: $("$base_target/release/varmass" bench "$here/examples/$ex.toml" --repeat $rep)" >> "$out"
    echo "after  $ex: $("$here/target/dist/varmass" bench "$here/examples/$ex.toml" --repeat $rep)" >> "$out"
  done
  for m in a b; do
    n=200000; [ "$m" = b ] && n=50000
    s=$( { /usr/bin/time -f "%U" "$here/target/dist/examples/solve_loop" $m $n >/dev/null; } 2>&1 )
    echo "plain ODE $m: $n solves in $s s user" >> "$out"
  done
done
