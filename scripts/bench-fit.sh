#!/usr/bin/env bash
# Benchmark of `rotorfault fit` (docs/performance.md, issue 17): the seed rig's two span lengths,
# started 20 % off, fitted back to its two critical speeds. Prints wall and CPU time of each of
# RUNS runs (default 5), process start-up and case loading included; target < 1 s wall.
# Usage: scripts/bench-fit.sh [RUNS]
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-5}"
cargo build --release --bin rotorfault >/dev/null 2>&1
echo "== machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%FT%TZ)"
for i in $(seq "$runs"); do
  /usr/bin/time -f "run $i: %e s wall, %U s user" target/release/rotorfault fit cases/ma2013.toml \
    --set 'shaft[0].length=0.02736' --set 'shaft[2].length=0.02736' --set 'shaft[1].length=0.012' \
    --param 'shaft[0].length,shaft[2].length=0.01:0.05' --param 'shaft[1].length=0.005:0.03' \
    --target 'critical[1]=1680±1' --target 'critical[2]=6450±1' --json >/dev/null
done
