#!/usr/bin/env bash
# Whole-run benchmarks of docs/performance.md. Usage: scripts/bench.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --examples --bins
echo "== machine: $(nproc) cores, $(lscpu | sed -n 's/Model name: *//p')"
echo "== seed rig, lambda = 4, 1680 r/min, 1000 rev x 256 samples, exact (one core)"
target/release/examples/seed_run 1680 1000 | grep -E "precompute|run"
echo "== same, Newmark 2048 steps/rev, 50 rev (scale x20 for 1000 rev)"
NEWMARK_STEPS=2048 target/release/examples/seed_run 1680 50 | grep -E "run"
echo "== modal analysis of the seed rig (process included)"
/usr/bin/time -f "%e s" target/release/rotorfault modal cases/ma2013.toml --speed 1680 >/dev/null
echo "== reproduce ma2013 --quick"
/usr/bin/time -f "%e s wall" target/release/rotorfault reproduce ma2013 --quick --out "$(mktemp -d)/q" | tail -1
echo "== reproduce ma2013 (full)"
/usr/bin/time -f "%e s wall" target/release/rotorfault reproduce ma2013 --out "$(mktemp -d)/f" | tail -1
